//! `redress eval`: batches of independent simulated trials reduced to the paper's tables.

use std::fs::{self, File};
use std::io::{BufWriter, IsTerminal, Write};
use std::num::NonZero;
use std::path::{Path, PathBuf};

use clap::builder::{PossibleValue, RangedU64ValueParser};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::run::SiteArg;
use super::{Exit, Io};
use crate::CliError;
use crate::eval::csv::write_csv;
use crate::eval::plot::placement_svg;
use crate::eval::summary::cells;
use crate::eval::table::write_report;
use crate::eval::{Plan, Strategy, TrialRecord, TrialSpec, placement_trial, run_trials};

/// Arguments of `redress eval`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Evaluation,
}

#[derive(Debug, clap::Subcommand)]
enum Evaluation {
    /// Tape placement, the paper's Table II: coverage and maximum removal force (mean ±
    /// std) per site and strategy. Exits with 1 when a trial could not run at all.
    Placement(PlacementArgs),
    /// Tape initial detachment, the paper's Table I: effective removal length and force
    /// (mean ± std) per scenario and policy, and ERL after each attempt.
    Tid(super::eval_tid::TidArgs),
    /// Faults × procedures: every injected fault in every catalog procedure, judged
    /// recovered, safe abort, or unsafe. Exits with 1 unless every cell is recovered or a
    /// safe abort.
    Faults(super::eval_faults::FaultsArgs),
    /// Every procedure in randomized worlds: success rate, failure reasons and peak skin
    /// force per phase. Exits with 1 when a trial could not run at all.
    Stress(super::eval_stress::StressArgs),
}

/// Arguments of `redress eval placement`.
#[derive(Debug, clap::Args)]
struct PlacementArgs {
    /// Wound sites, comma-separated: the table's column groups, in this order.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        value_name = "SITE,..",
        default_values_t = [SiteArg::Leg, SiteArg::Hip, SiteArg::Sole, SiteArg::Heel],
    )]
    sites: Vec<SiteArg>,
    /// Placement strategies, comma-separated: the table's rows, in this order.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        value_name = "STRATEGY,..",
        default_values_t = Strategy::ALL,
    )]
    strategies: Vec<Strategy>,
    /// Trials per (site, strategy) cell.
    #[arg(long, value_name = "N", default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    trials: u32,
    /// Seed of trial 0; trial i uses seed + i, the same in every cell, so that every
    /// strategy meets the same scanned surfaces.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Directory for placement.csv (one row per trial) and placement.svg (the chart).
    #[arg(long, value_name = "DIR", default_value = "runs/eval-placement")]
    out: PathBuf,
    /// Trials run at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    jobs: Option<usize>,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
}

impl clap::ValueEnum for Strategy {
    fn value_variants<'a>() -> &'a [Self] {
        &Strategy::ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        let help = match self {
            Strategy::Baseline => "Constant force along the initial skin normal",
            Strategy::Position => "Planned paths, position control",
            Strategy::Impedance => "Planned paths, impedance control",
            Strategy::ImpedanceResidual => {
                "Planned paths, impedance control and a residual along the tension"
            }
        };
        Some(PossibleValue::new(self.name()).help(help))
    }
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    match &args.command {
        Evaluation::Placement(a) => placement(a, io),
        Evaluation::Tid(a) => super::eval_tid::tid(a, io),
        Evaluation::Faults(a) => super::eval_faults::faults(a, io),
        Evaluation::Stress(a) => super::eval_stress::stress(a, io),
    }
}

/// The first value that occurs twice in `items`.
pub(super) fn duplicate<T: PartialEq>(items: &[T]) -> Option<&T> {
    items
        .iter()
        .enumerate()
        .find(|(i, x)| items[..*i].contains(x))
        .map(|(_, x)| x)
}

fn placement(args: &PlacementArgs, io: &mut Io<'_>) -> Result<Exit, CliError> {
    // A repeated name would run its trials twice and print the same column or row twice.
    if let Some(s) = duplicate(&args.sites) {
        let name = clap::ValueEnum::to_possible_value(s).map(|v| v.get_name().to_owned());
        writeln!(
            io.err,
            "error: --sites names {} more than once",
            name.unwrap_or_default()
        )?;
        return Ok(Exit::Invalid);
    }
    if let Some(s) = duplicate(&args.strategies) {
        writeln!(io.err, "error: --strategies names {s} more than once")?;
        return Ok(Exit::Invalid);
    }
    let plan = Plan {
        sites: args.sites.iter().map(|s| (*s).into()).collect(),
        strategies: args.strategies.clone(),
        trials: args.trials,
        seed: args.seed,
    };
    let jobs = jobs(args.jobs);
    // Before the trials: a directory that cannot be made should not cost a whole run.
    if let Err(e) = fs::create_dir_all(&args.out) {
        writeln!(io.err, "error: cannot create {}: {e}", args.out.display())?;
        return Ok(Exit::Invalid);
    }
    let bar = progress_bar(plan.len() as u64, args.quiet, "trials");
    let records = run_trials(&plan.specs(), jobs, || bar.inc(1), placement_trial);
    bar.finish_and_clear();
    let Some(records) = workers_ran(io, jobs, records)? else {
        return Ok(Exit::Failure);
    };
    let cells = cells(&plan, &records);
    write_report(io.out, &plan, &cells)?;
    let csv_path = args.out.join("placement.csv");
    let svg_path = args.out.join("placement.svg");
    if let Some(exit) = save(
        io,
        &csv_path,
        |w| write_csv(w, &records),
        &svg_path,
        placement_svg(&plan, &cells),
    )? {
        return Ok(exit);
    }
    Ok(if report_errors(&records, io)? {
        Exit::Failure
    } else {
        Exit::Success
    })
}

/// Write an evaluation's CSV, then its chart, and say where they are; the exit code when
/// one could not be written. The CSV goes first: it holds every measurement, and the
/// chart could still fail.
pub(super) fn save(
    io: &mut Io<'_>,
    csv: &Path,
    write_csv: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    svg: &Path,
    chart: Result<String, crate::eval::plot::PlotError>,
) -> Result<Option<Exit>, CliError> {
    if let Err(e) = write_file(csv, write_csv) {
        writeln!(io.err, "error: cannot write {}: {e}", csv.display())?;
        return Ok(Some(Exit::Invalid));
    }
    let text = match chart {
        Ok(text) => text,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            return Ok(Some(Exit::Failure));
        }
    };
    if let Err(e) = fs::write(svg, text) {
        writeln!(io.err, "error: cannot write {}: {e}", svg.display())?;
        return Ok(Some(Exit::Invalid));
    }
    writeln!(io.out, "written: {} {}", csv.display(), svg.display())?;
    Ok(None)
}

/// The trials' records, or `None` once it is said on stderr that the `jobs` worker
/// threads would not start.
pub(super) fn workers_ran<T>(
    io: &mut Io<'_>,
    jobs: usize,
    records: Result<Vec<T>, rayon::ThreadPoolBuildError>,
) -> std::io::Result<Option<Vec<T>>> {
    match records {
        Ok(r) => Ok(Some(r)),
        Err(e) => {
            writeln!(io.err, "error: cannot start {jobs} worker threads: {e}")?;
            Ok(None)
        }
    }
}

/// Worker threads: `--jobs`, or one per CPU.
pub(super) fn jobs(arg: Option<usize>) -> usize {
    arg.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, NonZero::get))
}

fn write_file(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let mut w = BufWriter::new(File::create(path)?);
    write(&mut w)?;
    w.flush()
}

/// One progress bar on stderr, or a hidden one with `--quiet` or when stderr is no
/// terminal (a log file would fill with redraws).
pub(super) fn progress_bar(total: u64, quiet: bool, unit: &str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let style = ProgressStyle::with_template(&format!(
        "{{elapsed_precise}} [{{wide_bar}}] {{pos}}/{{len}} {unit}, eta {{eta}}"
    ))
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr()).with_style(style)
}

/// Say on stderr which trials produced no result, one line per distinct reason (a
/// missing piece fails every trial the same way); whether there were any.
fn report_errors(records: &[TrialRecord], io: &mut Io<'_>) -> std::io::Result<bool> {
    let mut reasons: Vec<(String, usize, &TrialSpec)> = Vec::new();
    for r in records {
        if let Err(e) = &r.result {
            let text = e.to_string();
            match reasons.iter_mut().find(|(t, _, _)| *t == text) {
                Some((_, n, _)) => *n += 1,
                None => reasons.push((text, 1, &r.spec)),
            }
        }
    }
    if reasons.is_empty() {
        return Ok(false);
    }
    let total: usize = reasons.iter().map(|(_, n, _)| n).sum();
    writeln!(
        io.err,
        "error: {total} of {} trials produced no result:",
        records.len()
    )?;
    for (text, n, first) in &reasons {
        writeln!(
            io.err,
            "  {n}× {text} (first: {}, {}, trial {}, seed {})",
            crate::eval::site::site_key(first.site),
            first.strategy,
            first.trial,
            first.seed
        )?;
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::site::{ALL_SITES, site_key};

    #[test]
    fn site_names_agree_with_the_run_command() {
        for arg in [SiteArg::Leg, SiteArg::Hip, SiteArg::Sole, SiteArg::Heel] {
            let name = clap::ValueEnum::to_possible_value(&arg).unwrap();
            assert_eq!(name.get_name(), site_key(arg.into()));
        }
        assert_eq!(ALL_SITES.len(), 4);
    }

    #[test]
    fn duplicates_are_found() {
        assert_eq!(duplicate(&[1, 2, 3]), None);
        assert_eq!(duplicate(&[1, 2, 1, 2]), Some(&1));
    }
}
