//! `redress eval stress`: every catalog procedure, many times, each in a randomized world
//! (see `eval::stress`); one trial again with `--trial`, a part of the batch with
//! `--shard`, and the outputs `redress eval merge` also writes.

use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::builder::RangedU64ValueParser;

use crate::catalog::Catalog;
use crate::cli::batch::{chosen_procedures, jobs, progress_bar, save, workers_ran};
use crate::cli::error::CliError;
use crate::cli::eval::gate::GateArgs;
use crate::cli::io::{Exit, Io};
use crate::eval::common::junit::write_junit;
use crate::eval::stress::csv::write_stress_csv;
use crate::eval::stress::json::stress_json;
use crate::eval::stress::junit::stress_junit;
use crate::eval::stress::plot::stress_svg;
use crate::eval::stress::shard::shard_path;
use crate::eval::stress::summary::summarise;
use crate::eval::stress::table::{Batch, write_stress_table};
use crate::eval::stress::{
    Keep, Ranges, Shard, ShardFile, StressRecord, Verdict, run_all, specs, stress_trial,
};
use crate::output_file::{write_file, write_json};

/// Arguments of `redress eval stress`.
#[derive(Debug, clap::Args)]
pub(super) struct StressArgs {
    /// Trials in all; trial i runs procedure i mod (number of procedures).
    #[arg(long, value_name = "N", default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    trials: u64,
    /// Procedures (catalog ids), comma-separated [default: all, in the catalog's order].
    #[arg(long, value_delimiter = ',', value_name = "ID,..")]
    procedures: Vec<String>,
    /// The procedure catalog [default: $REDRESS_CATALOG, else trees/procedures.ron here,
    /// beside the binary or where it was built]
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
    /// Master seed: trial i's world and parameters are drawn from it and i alone.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Directory for stress.csv (one row per trial), stress.svg (the chart), worlds/ (the
    /// drawn world of every failed trial) and failures/.
    #[arg(long, value_name = "DIR", default_value = "runs/eval-stress")]
    out: PathBuf,
    /// Trials run at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    jobs: Option<usize>,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// Keep an MCAP recording of every trial that did not succeed, in DIR/failures/.
    #[arg(long)]
    record_failures: bool,
    /// Run only trial N of the batch (0-based, as the CSV's index), recorded and with its
    /// world written, whatever its outcome.
    #[arg(long, value_name = "N", conflicts_with = "shard")]
    trial: Option<u64>,
    /// Run only shard K of N (the trials whose index is K − 1 modulo N) and write its
    /// records to DIR/stress-shard-K-of-N.json for `redress eval merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    #[command(flatten)]
    gate: GateArgs,
}

pub(super) fn stress(args: &StressArgs, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let c = Catalog::open(args.catalog.as_deref())?;
    let procedures = match chosen_procedures(&c, &args.procedures) {
        Ok(p) => p,
        Err(e) => {
            writeln!(io.err, "error: {e}")?;
            return Ok(Exit::Invalid);
        }
    };
    if let Some(n) = args.trial.filter(|&n| n >= args.trials) {
        writeln!(
            io.err,
            "error: --trial {n}: the batch has trials 0–{} (--trials {})",
            args.trials - 1,
            args.trials
        )?;
        return Ok(Exit::Invalid);
    }
    let ids: Vec<String> = procedures.iter().map(|p| p.id.clone()).collect();
    // Each procedure's world once, to draw around: one that does not load would fail all
    // of its trials the same way, so say so before running any.
    let mut bases = Vec::with_capacity(procedures.len());
    for p in &procedures {
        match p.world(None) {
            Ok(s) => bases.push(s),
            Err(e) => {
                writeln!(
                    io.err,
                    "error: procedure {}: its world cannot be set up: {e}",
                    p.id
                )?;
                return Ok(Exit::Failure);
            }
        }
    }
    let failures = args.out.join("failures");
    let worlds = args.out.join("worlds");
    let one = args.trial.is_some();
    // Before the trials: a directory that cannot be made should not cost a whole run.
    for dir in [&args.out, &worlds]
        .into_iter()
        .chain((args.record_failures || one).then_some(&failures))
    {
        if let Err(e) = fs::create_dir_all(dir) {
            writeln!(io.err, "error: cannot create {}: {e}", dir.display())?;
            return Ok(Exit::Invalid);
        }
    }
    let ranges = Ranges::DEFAULT;
    let shard = args.shard.unwrap_or(Shard::ALL);
    let mut specs = shard.select(specs(&ranges, args.seed, args.trials, &bases));
    if let Some(n) = args.trial {
        specs.retain(|s| s.index == n);
    }
    let jobs = jobs(args.jobs);
    let keep = Keep {
        worlds: Some(&worlds),
        recordings: (args.record_failures || one).then_some(failures.as_path()),
        always: one,
    };
    let bar = progress_bar(specs.len() as u64, args.quiet, "trials");
    let started = Instant::now();
    let records = run_all(
        &specs,
        jobs,
        || bar.inc(1),
        |spec| stress_trial(&procedures[spec.procedure], spec, keep),
    );
    let wall = started.elapsed();
    bar.finish_and_clear();
    let Some(records) = workers_ran(io, jobs, records)? else {
        return Ok(Exit::Failure);
    };
    if one {
        return say_trial(io, &ids, &records);
    }
    if args.shard.is_some() {
        let file = ShardFile {
            evaluation: "stress".into(),
            seed: args.seed,
            trials: args.trials,
            procedures: ids.clone(),
            shard,
            wall_s: wall.as_secs_f64(),
            jobs,
            records: records.clone(),
        };
        let path = shard_path(&args.out, shard);
        write_file(&path, |w| {
            serde_json::to_writer(&mut *w, &file).map_err(std::io::Error::other)
        })?;
        writeln!(io.out, "shard {}/{}: {}", shard.k, shard.n, path.display())?;
    }
    let outputs = Outputs {
        out: &args.out,
        recordings: args.record_failures.then_some(failures.as_path()),
        json: args.gate.json.as_deref(),
        junit: args.gate.junit.as_deref(),
        min_success: args.gate.min_success,
    };
    let batch = Batch {
        seed: args.seed,
        ranges: &ranges,
        jobs,
        wall,
    };
    report(io, &batch, &ids, &records, &outputs)
}

/// Where a batch's outputs go, and its gate.
pub(super) struct Outputs<'a> {
    /// stress.csv, stress.svg.
    pub out: &'a Path,
    /// Where failed trials were recorded, when they were.
    pub recordings: Option<&'a Path>,
    /// The JSON summary.
    pub json: Option<&'a Path>,
    /// The JUnit file.
    pub junit: Option<&'a Path>,
    /// The least share of successes that passes.
    pub min_success: Option<f64>,
}

/// Print and write everything a batch reports (a whole run, or the merge of its shards);
/// the exit code: 1 for a trial that could not run or a success rate below the gate.
pub(super) fn report(
    io: &mut Io<'_>,
    batch: &Batch<'_>,
    ids: &[String],
    records: &[StressRecord],
    o: &Outputs<'_>,
) -> Result<Exit, CliError> {
    let summary = summarise(ids, records);
    write_stress_table(io.out, batch, &summary)?;
    let csv = o.out.join("stress.csv");
    let svg = o.out.join("stress.svg");
    let chart = stress_svg(&summary);
    if let Some(exit) = save(io, &csv, |w| write_stress_csv(w, ids, records), &svg, chart)? {
        return Ok(exit);
    }
    if let Some(dir) = o.recordings {
        let recorded = records
            .iter()
            .filter(|r| r.result.as_ref().is_ok_and(|o| o.recording.is_some()))
            .count();
        writeln!(
            io.out,
            "recordings of the {recorded} failed trials: {}",
            dir.display()
        )?;
    }
    let kept = records
        .iter()
        .filter(|r| r.result.as_ref().is_ok_and(|o| o.world.is_some()))
        .count();
    if kept > 0 {
        writeln!(
            io.out,
            "worlds of the {kept} failed trials (run one with `redress run <procedure> --scenario FILE`): {}",
            o.out.join("worlds").display()
        )?;
    }
    if let Some(path) = o.json {
        let doc = stress_json(&summary, batch.seed, o.min_success);
        write_json(path, &doc)?;
        writeln!(io.out, "summary: {}", path.display())?;
    }
    if let Some(path) = o.junit {
        write_file(path, |w| {
            write_junit(w, "redress eval stress", &stress_junit(ids, records))
        })?;
        writeln!(io.out, "JUnit: {}", path.display())?;
    }
    let errors = records.iter().filter(|r| r.result.is_err()).count();
    if errors > 0 {
        writeln!(
            io.err,
            "error: {errors} of {} trials could not run:",
            records.len()
        )?;
        for (index, id, why) in &summary.errors {
            writeln!(io.err, "  trial {index} ({id}): {why}")?;
        }
        return Ok(Exit::Failure);
    }
    let (_, ran, ok) = summary.totals();
    if let Some(min) = o.min_success {
        let got = if ran > 0 { ok as f64 / ran as f64 } else { 0.0 };
        if got < min {
            writeln!(
                io.err,
                "error: {ok} of {ran} trials succeeded ({:.1} %), below the {:.1} % asked for (--min-success {min})",
                100.0 * got,
                100.0 * min
            )?;
            return Ok(Exit::Failure);
        }
    }
    Ok(Exit::Success)
}

/// What `--trial` prints: the one trial's outcome and how to run it again.
fn say_trial(io: &mut Io<'_>, ids: &[String], records: &[StressRecord]) -> Result<Exit, CliError> {
    let Some(r) = records.first() else {
        return Ok(Exit::Failure);
    };
    let id = ids.get(r.spec.procedure).map_or("?", String::as_str);
    match &r.result {
        Ok(o) => {
            writeln!(
                io.out,
                "trial {} ({id}, world seed {}): {}{}",
                r.spec.index,
                r.spec.draw.seed,
                o.verdict.word(),
                match (&o.step, &o.code) {
                    (Some(s), Some(c)) =>
                        format!(" in {s} [{c}]: {}", o.message.as_deref().unwrap_or("")),
                    _ => String::new(),
                }
            )?;
            writeln!(
                io.out,
                "simulated {:.1} s; peak skin force {:.2} N; breaches {}",
                o.sim_time_s, o.peak_skin_force_n, o.breaches
            )?;
            if let Some(w) = &o.world {
                writeln!(
                    io.out,
                    "world: {} (`redress run {id} --scenario {}`)",
                    w.display(),
                    w.display()
                )?;
            }
            if let Some(rec) = &o.recording {
                writeln!(io.out, "recording: {}", rec.display())?;
            }
            Ok(if o.verdict == Verdict::Success {
                Exit::Success
            } else {
                Exit::Failure
            })
        }
        Err(e) => {
            writeln!(io.err, "error: trial {} could not run: {e}", r.spec.index)?;
            Ok(Exit::Failure)
        }
    }
}

/// Wall time of a merged batch: the shards' together.
pub(super) fn wall_of(s: f64) -> Duration {
    Duration::from_secs_f64(s.max(0.0))
}
