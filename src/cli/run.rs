//! `redress run`: run a procedure of the catalog, or any tree file, in the simulator or on
//! a real robot (`--hal`, after the preflight of `redress check` has passed), with live
//! progress, a final report and a recording.

use std::path::{Path, PathBuf};
use std::time::Duration;

use bt_core::Status;
use bt_core::duration::parse_duration;
use hal_drivers::config::{Backend, HalConfig};
use sim_hal::Scenario;

use crate::catalog::{Catalog, Procedure};
use crate::cli::check;
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::cli::procedure_arg::{find_procedure, site};
use crate::cli::site_arg::SiteArg;
use crate::cli::tree_load::load_tree_printing_warnings;
use crate::preflight;
use crate::record::default_path;
use crate::run::tick_loop;
use crate::run::{Finish, LoadedTree, Recording, Run, Settings, Telemetry, World};

/// Arguments of `redress run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A procedure's id from the catalog (`redress procedures`), or a tree file.
    target: String,
    /// The procedure catalog that ids are looked up in [default: $REDRESS_CATALOG, else
    /// trees/procedures.ron here, beside the binary or where it was built]
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
    /// Tree to run (default: the file's main).
    #[arg(long, value_name = "NAME")]
    tree: Option<String>,
    /// A scenario file (site, tissue, noise, faults, seed) for the simulator, run as
    /// written; a procedure brings its own (which the procedure sizes to its dressing), and
    /// a tree file may name one (`world: ".."`), which this overrides.
    #[arg(long, value_name = "FILE", conflicts_with = "site")]
    scenario: Option<PathBuf>,
    /// Wound site of the default scenario, for a tree file run without `--scenario` (its
    /// own `world` is then not used).
    #[arg(long, value_enum)]
    site: Option<SiteArg>,
    /// Seed of the simulation (default 0, or the scenario file's seed).
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Robot time between two ticks, e.g. `10ms`; the simulator steps 1 ms at a time.
    #[arg(long, value_name = "DURATION", default_value = "10ms", value_parser = tick_period)]
    tick: Duration,
    /// Give up (and halt the tree) when it is still running after this long, e.g. `10min`.
    #[arg(long, value_name = "DURATION", default_value = "900s", value_parser = parse_duration)]
    max_time: Duration,
    /// Pace the simulation so that it runs no faster than real time.
    #[arg(long)]
    realtime: bool,
    /// A HAL configuration file: `backend: Sim` runs the simulator, `backend: Real` the
    /// drivers it lists (the README's "Running on a real robot").
    #[arg(long, value_name = "FILE")]
    hal: Option<PathBuf>,
    /// Where to write the run's recording (MCAP; default `runs/<tree>-<seed>.mcap`).
    #[arg(long, value_name = "PATH", conflicts_with = "no_record")]
    record: Option<PathBuf>,
    /// Do not record the run.
    #[arg(long)]
    no_record: bool,
    /// Also write the report as JSON (numbers as numbers) to FILE.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Fragile skin: cap every force limit at 20 N (the catalog's, if lower), the
    /// procedure's limits brought down to it (procedures only).
    #[arg(long)]
    fragile_skin: bool,
    /// Do not print log lines and transitions while running.
    #[arg(long, short)]
    quiet: bool,
    /// Approve every `Confirm` gate without asking (CI). Without it a gate is asked at
    /// the terminal when standard input is one, and approved automatically (logged and
    /// recorded as such) when it is not.
    #[arg(long, short = 'y')]
    yes: bool,
}

/// A tick period: a duration greater than zero (zero would never let time pass).
fn tick_period(s: &str) -> Result<Duration, String> {
    match parse_duration(s)? {
        d if d.is_zero() => Err("the tick period must be greater than zero".into()),
        d => Ok(d),
    }
}

/// What `target` names: a tree file, or a procedure of the catalog.
enum Target {
    File(PathBuf),
    Procedure(Box<Procedure>),
}

impl Args {
    /// A tree file when the target is a file (or looks like one), else the catalog's
    /// procedure of that id.
    fn target(&self) -> Result<Target, CliError> {
        let path = Path::new(&self.target);
        if path.is_file() || self.target.ends_with(".ron") || self.target.contains('/') {
            return Ok(Target::File(path.to_path_buf()));
        }
        let catalog = Catalog::open(self.catalog.as_deref())?;
        let p = find_procedure(&catalog, &self.target)?;
        if self.site.is_some() {
            return Err(CliError::Usage(format!(
                "--site is for tree files: procedure `{}` is for the {:?}",
                p.id, p.site
            )));
        }
        Ok(Target::Procedure(Box::new(p)))
    }

    /// The scenario to simulate: `--scenario`, the procedure's, the tree file's `world`,
    /// or the site's default; `--seed` wins. Also the file it came from, if any.
    fn scenario(
        &self,
        procedure: Option<&Procedure>,
        tree_world: Option<&Path>,
    ) -> Result<(Scenario, Option<PathBuf>), CliError> {
        let file = self
            .scenario
            .clone()
            .or_else(|| procedure.map(|p| p.scenario.clone()))
            .or_else(|| {
                tree_world
                    .filter(|_| self.site.is_none())
                    .map(Path::to_path_buf)
            });
        let mut s = match &file {
            Some(path) => Scenario::load(path)?,
            None => Scenario::new(self.site.unwrap_or(SiteArg::Leg).into(), 0),
        };
        // A procedure sizes its own world; a world given with --scenario runs as written
        // (a stress trial's world file, say, has its drawn sizes already).
        if let Some(p) = procedure.filter(|_| self.scenario.is_none()) {
            p.apply_to_scenario(&mut s);
        }
        if let Some(seed) = self.seed {
            s.seed = seed;
        }
        Ok((s, file))
    }
}

/// The HAL configuration of `--hal`, when it is a real robot's (a `backend: Sim` one
/// runs the simulator as without it); refused with the simulator's options.
fn real_config(args: &Args, procedure: Option<&Procedure>) -> Result<Option<HalConfig>, CliError> {
    let Some(path) = &args.hal else {
        return Ok(None);
    };
    let c = HalConfig::load(path)?;
    if c.backend != Backend::Real {
        return Ok(None);
    }
    if args.scenario.is_some() || args.realtime || procedure.is_some() && args.seed.is_some() {
        return Err(CliError::Usage(
            "--scenario, --seed and --realtime are for the simulator; this HAL configuration is a real robot".into(),
        ));
    }
    Ok(Some(c))
}

/// The robot a run acts on: the drivers of a real HAL configuration, else the simulator.
fn world(
    args: &Args,
    procedure: Option<&Procedure>,
    real: Option<&HalConfig>,
    tree_world: Option<&Path>,
) -> Result<World, CliError> {
    if let (Some(c), Some(path)) = (real, &args.hal) {
        return Ok(World::real(c, path, site(procedure, args.site).region())?);
    }
    let (scenario, file) = args.scenario(procedure, tree_world)?;
    Ok(World::simulated(scenario, file.as_deref())?)
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let mut target = args.target()?;
    match &mut target {
        Target::Procedure(p) if args.fragile_skin => p.parameters = p.parameters.fragile_skin(),
        Target::File(_) if args.fragile_skin => {
            return Err(CliError::Usage(
                "--fragile-skin is for catalog procedures: their force limits are brought down to the ceiling".into(),
            ));
        }
        _ => {}
    }
    let (file, procedure) = match &target {
        Target::File(f) => (f.clone(), None),
        Target::Procedure(p) => (p.tree.clone(), Some(p.as_ref())),
    };
    let loaded = load_tree_printing_warnings(&file, args.tree.as_deref(), io)?;
    let tree_world = loaded.world().map(Path::to_path_buf);
    let LoadedTree {
        mut tree, files, ..
    } = loaded;
    if let Some(p) = procedure {
        p.apply_to_tree(&mut tree)?;
    }
    let real = real_config(args, procedure)?;
    if let Some(c) = &real {
        // Nothing moves before every device the tree uses is there, healthy and
        // streaming: the robot is opened only once the preflight has passed.
        let target = preflight::Target::tree(
            tree.nodes(),
            procedure,
            tree.name(),
            Some(&file),
            site(procedure, args.site).region(),
            args.fragile_skin,
        );
        // On stderr with the run's progress: stdout is the run's report.
        if !check::gate(c, &target, io.err)?.passed {
            writeln!(
                io.err,
                "error: the preflight failed: the robot was not started"
            )?;
            return Ok(Exit::Invalid);
        }
    }
    let mut world = world(args, procedure, real.as_ref(), tree_world.as_deref())?;
    // A tree file run in the default world, which may lack what it acts on.
    let default_world = procedure.is_none()
        && tree_world.is_none()
        && args.scenario.is_none()
        && world.seed.is_some();
    if let Some(c) = procedure.and_then(|p| p.parameters.force_ceiling_n) {
        world.set_ceiling(c)?;
    }
    // Ticks shorter than one control step would tick the tree again with no robot time
    // passed: the tree would see a frozen world.
    let period = world.robot().control_period();
    if args.tick < period {
        writeln!(
            io.err,
            "error: --tick {} is shorter than the robot's {} control step",
            bt_core::duration::format_duration(args.tick),
            bt_core::duration::format_duration(period)
        )?;
        return Ok(Exit::Invalid);
    }
    let id = procedure.map(|p| p.id.clone());
    let mut run = Run::new(Settings {
        tick: args.tick,
        max_time: args.max_time,
        realtime: args.realtime,
    })
    .live(!args.quiet)
    .operator(crate::run::operator::for_command_line(args.yes));
    if let Some(id) = &id {
        run = run.procedure(id);
    }
    if !args.no_record {
        let path = args
            .record
            .clone()
            .unwrap_or_else(|| default_path(id.as_deref().unwrap_or(tree.name()), world.seed));
        run = run.record(Recording {
            path,
            command: std::env::args().collect::<Vec<_>>().join(" "),
            files,
        });
    }
    tick_loop::catch_interrupts().map_err(CliError::Usage)?;
    let ran = run.execute(&mut tree, &mut world)?;
    ran.report.render(io.out, Some(ran.outcome.wall))?;
    if default_world && !matches!(ran.outcome.finish, Finish::Done(Status::Success)) {
        writeln!(
            io.err,
            "hint: the tree ran in the simulator's default world, the bare {:?}; give it the \
             world it needs with --scenario FILE, or name one in the tree file: \
             TreeFile(world: \"scenarios/x.ron\", ..)",
            site(None, args.site)
        )?;
    }
    if let Some(path) = &args.json {
        crate::output_file::write_json(path, &ran.report)?;
        writeln!(io.out, "report: {}", path.display())?;
    }
    if let Some((path, bytes)) = &ran.recorded {
        writeln!(
            io.out,
            "recording: {} ({:.1} MB; `redress inspect {}`)",
            path.display(),
            *bytes as f64 / 1e6,
            path.display()
        )?;
    }
    Ok(exit(
        &ran.outcome.finish,
        ran.outcome.interrupted,
        &ran.telemetry,
    ))
}

/// The exit code: 0 only for a tree that succeeded with no safety fault left.
fn exit(finish: &Finish, interrupted: bool, t: &Telemetry) -> Exit {
    match finish {
        // A tree that forced its way past a safety stop did not succeed: the robot is
        // stopped and waits for a person.
        Finish::Done(Status::Success) if t.safety_fault.is_none() && !interrupted => Exit::Success,
        Finish::Done(_) | Finish::StillRunning | Finish::Backend(_) => Exit::Failure,
    }
}
