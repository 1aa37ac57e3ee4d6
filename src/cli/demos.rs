//! `redress demos record`: demonstrations of tape initial detachment by the scripted
//! experts in the simulator, written to an MCAP file; `redress demos export --lerobot` and
//! `import --lerobot`: the same demonstrations as a LeRobot dataset and back.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::builder::RangedU64ValueParser;
use skills::detach::scratch::PolicyKind;

use crate::cli::batch::{jobs, progress_bar, workers_ran};
use crate::cli::error::CliError;
use crate::cli::eval::ScenarioArg;
use crate::cli::io::{Exit, Io};
use crate::demos::{DemoPlan, record, write_episodes};

/// Arguments of `redress demos`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Demos,
}

#[derive(Debug, clap::Subcommand)]
enum Demos {
    /// Record demonstrations of the scripted expert scratching a tape's end loose.
    Record(RecordArgs),
    /// Write a demonstration file as a LeRobot dataset (needs the `lerobot` feature).
    Export(ExportArgs),
    /// Read a LeRobot dataset back into a demonstration file (needs the `lerobot` feature).
    Import(ImportArgs),
}

/// Arguments of `redress demos export`.
#[derive(Debug, clap::Args)]
struct ExportArgs {
    /// The demonstration file (MCAP, from `redress demos record`).
    #[arg(long, value_name = "FILE")]
    demos: PathBuf,
    /// The dataset folder to write (new, or empty).
    #[arg(long, value_name = "DIR")]
    lerobot: PathBuf,
}

/// Arguments of `redress demos import`.
#[derive(Debug, clap::Args)]
struct ImportArgs {
    /// The LeRobot dataset folder to read.
    #[arg(long, value_name = "DIR")]
    lerobot: PathBuf,
    /// The demonstration file to write (MCAP; must not exist).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
}

/// Which expert demonstrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ExpertArg {
    /// With force feedback: regulates the pressing force (the FF-IL data).
    Ff,
    /// Without: presses to a depth chosen by eye (the NF-IL data).
    Nf,
}

/// Arguments of `redress demos record`.
#[derive(Debug, clap::Args)]
struct RecordArgs {
    /// The expert.
    #[arg(long, value_enum)]
    expert: ExpertArg,
    /// Scenarios, taken in turn by the episodes.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "SCENARIO,..", default_values_t = [ScenarioArg::Phantom])]
    scenarios: Vec<ScenarioArg>,
    /// Number of episodes.
    #[arg(long, value_name = "N", default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..))]
    episodes: u32,
    /// Episode i's world and operator use seed + i.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// The MCAP file to write.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Episodes recorded at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    jobs: Option<usize>,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    match &args.command {
        Demos::Record(a) => run_record(a, io),
        Demos::Export(a) => super::lerobot::export(&a.demos, &a.lerobot, io),
        Demos::Import(a) => super::lerobot::import(&a.lerobot, &a.out, io),
    }
}

fn run_record(a: &RecordArgs, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let expert = match a.expert {
        ExpertArg::Ff => PolicyKind::ExpertFf,
        ExpertArg::Nf => PolicyKind::ExpertNf,
    };
    let plan = DemoPlan {
        expert,
        scenarios: a.scenarios.iter().map(|s| (*s).into()).collect(),
        episodes: a.episodes,
        seed: a.seed,
    };
    if let Some(dir) = a.out.parent().filter(|d| !d.as_os_str().is_empty())
        && let Err(e) = std::fs::create_dir_all(dir)
    {
        writeln!(io.err, "error: cannot create {}: {e}", dir.display())?;
        return Ok(Exit::Invalid);
    }
    let jobs = jobs(a.jobs);
    let bar = progress_bar(u64::from(a.episodes), a.quiet, "episodes");
    let episodes = record(&plan, jobs, || bar.inc(1));
    bar.finish_and_clear();
    let Some(episodes) = workers_ran(io, jobs, episodes)? else {
        return Ok(Exit::Failure);
    };
    let episodes = match episodes {
        Ok(e) => e,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            return Ok(Exit::Failure);
        }
    };
    let scenarios: Vec<&str> = plan.scenarios.iter().map(|s| s.name()).collect();
    let meta = BTreeMap::from([
        ("expert".to_string(), expert.name().to_string()),
        ("scenarios".to_string(), scenarios.join(",")),
        ("episodes".to_string(), a.episodes.to_string()),
        ("seed".to_string(), a.seed.to_string()),
        (
            "command".to_string(),
            format!(
                "redress demos record --expert {} --scenarios {} --episodes {} --seed {}",
                expert.name().trim_start_matches("expert_"),
                scenarios.join(","),
                a.episodes,
                a.seed
            ),
        ),
    ]);
    if let Err(e) = write_episodes(&a.out, &episodes, &meta) {
        writeln!(io.err, "error: {e}")?;
        return Ok(Exit::Invalid);
    }
    let steps: usize = episodes.iter().map(|e| e.steps.len()).sum();
    let erl: Vec<f64> = episodes.iter().map(|e| e.erl_mm).collect();
    let s = crate::eval::common::stats::Summary::of(&erl);
    writeln!(
        io.out,
        "{} episodes, {steps} steps, ERL {} mm: {}",
        episodes.len(),
        s.map_or("-".into(), |s| s.display(1)),
        a.out.display()
    )?;
    Ok(Exit::Success)
}
