//! `redress eval tid`: the paper's Table I in simulation.

use std::fs;
use std::path::PathBuf;
use std::time::Duration;

use clap::builder::RangedU64ValueParser;
use skills::detach::scratch::PolicyKind;

use crate::cli::batch::{duplicate, jobs, progress_bar, save, workers_ran};
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::eval::tid::csv::write_tid_csv;
use crate::eval::tid::plot::attempts_svg;
use crate::eval::tid::summary::tid_cells;
use crate::eval::tid::table::write_tid_table;
use crate::eval::tid::{TidPlan, TidScenario, TidSettings, run_tid};

/// A TID scenario on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ScenarioArg {
    /// A strip on a silicone skin phantom.
    Phantom,
    /// A strip on human skin (out of distribution for phantom-trained policies).
    Skin,
    /// A tape roll of radius 20 mm.
    Roll20,
    /// A tape roll of radius 25 mm.
    Roll25,
}

impl From<ScenarioArg> for TidScenario {
    fn from(s: ScenarioArg) -> Self {
        match s {
            ScenarioArg::Phantom => TidScenario::Phantom,
            ScenarioArg::Skin => TidScenario::Skin,
            ScenarioArg::Roll20 => TidScenario::Roll20,
            ScenarioArg::Roll25 => TidScenario::Roll25,
        }
    }
}

/// A scratch policy on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
enum MethodArg {
    /// The motion-planning baseline.
    Mp,
    /// Ridge-regression baseline fitted to demonstrations without force feedback.
    NfRidge,
    /// Ridge-regression baseline fitted to force-feedback demonstrations.
    FfRidge,
    /// ACT trained on demonstrations without force feedback.
    NfAct,
    /// ACT trained on force-feedback demonstrations.
    FfAct,
    /// The scripted expert without force feedback.
    ExpertNf,
    /// The scripted expert with force feedback.
    ExpertFf,
}

impl From<MethodArg> for PolicyKind {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Mp => PolicyKind::Mp,
            MethodArg::NfRidge => PolicyKind::NfRidge,
            MethodArg::FfRidge => PolicyKind::FfRidge,
            MethodArg::NfAct => PolicyKind::NfAct,
            MethodArg::FfAct => PolicyKind::FfAct,
            MethodArg::ExpertNf => PolicyKind::ExpertNf,
            MethodArg::ExpertFf => PolicyKind::ExpertFf,
        }
    }
}

/// Arguments of `redress eval tid`.
#[derive(Debug, clap::Args)]
pub(super) struct TidArgs {
    /// Scenarios, comma-separated: the table's column groups.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "SCENARIO,..",
          default_values_t = [ScenarioArg::Phantom, ScenarioArg::Skin, ScenarioArg::Roll20, ScenarioArg::Roll25])]
    scenarios: Vec<ScenarioArg>,
    /// Policies, comma-separated: the table's rows.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "METHOD,..",
          default_values_t = [MethodArg::Mp, MethodArg::NfRidge, MethodArg::FfRidge, MethodArg::NfAct, MethodArg::FfAct])]
    methods: Vec<MethodArg>,
    /// Trials per (scenario, method) cell.
    #[arg(long, value_name = "N", default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    trials: u32,
    /// Attempts per trial, on the same tape.
    #[arg(long, value_name = "N", default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=20))]
    attempts: u32,
    /// Seed of trial 0; trial i uses seed + i in every cell.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Directory of the learned policies, `<method>_<phantom|roll>.safetensors`.
    #[arg(long, value_name = "DIR", default_value = "trees/policies")]
    models: PathBuf,
    /// Force limit of every attempt, N.
    #[arg(long, value_name = "N", default_value_t = 10.0)]
    force_limit: f64,
    /// Directory for tid.csv and tid_attempts.svg.
    #[arg(long, value_name = "DIR", default_value = "runs/eval-tid")]
    out: PathBuf,
    /// Trials run at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    jobs: Option<usize>,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
}

pub(super) fn tid(args: &TidArgs, io: &mut Io<'_>) -> Result<Exit, CliError> {
    if duplicate(&args.scenarios).is_some() || duplicate(&args.methods).is_some() {
        writeln!(
            io.err,
            "error: --scenarios and --methods name each one once"
        )?;
        return Ok(Exit::Invalid);
    }
    if !(args.force_limit.is_finite() && args.force_limit > 0.0) {
        writeln!(io.err, "error: --force-limit must be above 0 N")?;
        return Ok(Exit::Invalid);
    }
    let plan = TidPlan {
        scenarios: args.scenarios.iter().map(|s| (*s).into()).collect(),
        methods: args.methods.iter().map(|m| (*m).into()).collect(),
        trials: args.trials,
        attempts: args.attempts,
        seed: args.seed,
    };
    // Missing models fail every trial the same way: say so before running any.
    for &m in plan.methods.iter().filter(|m| m.learned()) {
        for &s in &plan.scenarios {
            let p = crate::eval::tid::spec::model_path(&args.models, m, s);
            if !p.is_file() {
                writeln!(
                    io.err,
                    "error: {} has no model for {}: {} does not exist (see `redress train tid`)",
                    m.name(),
                    s.name(),
                    p.display()
                )?;
                return Ok(Exit::Invalid);
            }
        }
    }
    if let Err(e) = fs::create_dir_all(&args.out) {
        writeln!(io.err, "error: cannot create {}: {e}", args.out.display())?;
        return Ok(Exit::Invalid);
    }
    let settings = TidSettings {
        models: args.models.clone(),
        force_limit: args.force_limit,
        duration: Duration::from_secs(10),
        operator: None,
    };
    let jobs = jobs(args.jobs);
    let total = plan.specs().len() as u64;
    let bar = progress_bar(total, args.quiet, "trials");
    let records = run_tid(&plan, &settings, jobs, || bar.inc(1));
    bar.finish_and_clear();
    let Some(records) = workers_ran(io, jobs, records)? else {
        return Ok(Exit::Failure);
    };
    let cells = tid_cells(&plan, &records);
    write_tid_table(io.out, &plan, &cells)?;
    let csv = args.out.join("tid.csv");
    let svg = args.out.join("tid_attempts.svg");
    let chart = attempts_svg(&plan, &cells);
    if let Some(exit) = save(io, &csv, |w| write_tid_csv(w, &records), &svg, chart)? {
        return Ok(exit);
    }
    let errors: Vec<String> = records
        .iter()
        .filter_map(|r| r.result.as_ref().err().map(|e| e.to_string()))
        .collect();
    if let Some(first) = errors.first() {
        writeln!(
            io.err,
            "error: {} of {} trials did not run (first: {first})",
            errors.len(),
            records.len()
        )?;
        return Ok(Exit::Failure);
    }
    Ok(Exit::Success)
}
