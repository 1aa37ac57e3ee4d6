//! `redress eval faults`: every injected fault in every catalog procedure, as a table of
//! outcomes (see `eval::faults`).

use std::path::PathBuf;

use rayon::prelude::*;

use super::eval::{jobs, progress_bar};
use super::{Exit, Io};
use crate::CliError;
use crate::catalog::{self, Catalog};
use crate::eval::csv::quote;
use crate::eval::faults::{Cell, Verdict, cases, run_case};

/// Arguments of `redress eval faults`.
#[derive(Debug, clap::Args)]
pub struct FaultsArgs {
    /// The procedure catalog.
    #[arg(long, value_name = "FILE", default_value = catalog::DEFAULT_PATH)]
    catalog: PathBuf,
    /// Procedures (catalog ids), comma-separated: the table's columns [default: all].
    #[arg(long, value_delimiter = ',', value_name = "ID,..")]
    procedures: Vec<String>,
    /// Fault cases, comma-separated: the table's rows [default: all].
    #[arg(long, value_delimiter = ',', value_name = "FAULT,..")]
    faults: Vec<String>,
    /// Seed of every run.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Directory for faults.csv and each run's recording (recordings/).
    #[arg(long, value_name = "DIR", default_value = "runs/eval-faults")]
    out: PathBuf,
    /// Runs at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N")]
    jobs: Option<usize>,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
}

pub(super) fn faults(args: &FaultsArgs, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let c = Catalog::load(&args.catalog)?;
    let procedures: Vec<_> = if args.procedures.is_empty() {
        c.procedures.clone()
    } else {
        let mut out = Vec::new();
        for id in &args.procedures {
            match c.find(id) {
                Some(p) => out.push(p.clone()),
                None => {
                    return Err(CliError::Usage(format!(
                        "no procedure `{id}` in {}; it has {}",
                        c.path.display(),
                        c.ids().join(", ")
                    )));
                }
            }
        }
        out
    };
    let all = cases();
    let chosen: Vec<_> = if args.faults.is_empty() {
        all.clone()
    } else {
        let mut out = Vec::new();
        for id in &args.faults {
            match all.iter().find(|c| c.id == id) {
                Some(c) => out.push(*c),
                None => {
                    let ids: Vec<_> = all.iter().map(|c| c.id).collect();
                    return Err(CliError::Usage(format!(
                        "no fault case `{id}`; the cases are {}",
                        ids.join(", ")
                    )));
                }
            }
        }
        out
    };
    let dir = args.out.join("recordings");
    std::fs::create_dir_all(&dir)?;
    let work: Vec<_> = chosen
        .iter()
        .flat_map(|case| procedures.iter().map(move |p| (case, p)))
        .collect();
    let bar = progress_bar(work.len() as u64, args.quiet, "runs");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs(args.jobs).max(1))
        .build()
        .map_err(|e| CliError::Usage(format!("cannot start the worker threads: {e}")))?;
    let started = std::time::Instant::now();
    let results: Vec<Result<Cell, String>> = pool.install(|| {
        work.par_iter()
            .map(|(case, p)| {
                let file = dir.join(format!("{}-{}.mcap", p.id, case.id));
                let r = run_case(p, case, args.seed, &file).map_err(|e| e.to_string());
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    let wall = started.elapsed();
    let mut cells = Vec::new();
    for r in results {
        match r {
            Ok(c) => cells.push(c),
            Err(e) => {
                writeln!(io.err, "error: a run could not be set up: {e}")?;
                return Ok(Exit::Failure);
            }
        }
    }
    print_table(io, &chosen, &procedures, &cells)?;
    let sim: f64 = cells.iter().map(|c| c.sim_s).sum();
    writeln!(
        io.out,
        "{} runs, {:.0} s simulated in {:.1} s wall ({:.0}× real time); recordings in {}",
        cells.len(),
        sim,
        wall.as_secs_f64(),
        sim / wall.as_secs_f64().max(1e-9),
        dir.display()
    )?;
    let csv = args.out.join("faults.csv");
    write_csv(&csv, &cells)?;
    writeln!(io.out, "table: {}", csv.display())?;
    Ok(if cells.iter().all(|c| c.verdict.passes()) {
        Exit::Success
    } else {
        Exit::Failure
    })
}

fn print_table(
    io: &mut Io<'_>,
    cases: &[crate::eval::faults::FaultCase],
    procedures: &[crate::catalog::Procedure],
    cells: &[Cell],
) -> std::io::Result<()> {
    let out = &mut *io.out;
    let w = 30;
    write!(out, "{:<20}", "fault")?;
    for p in procedures {
        write!(out, "| {:<w$}", p.id)?;
    }
    writeln!(out)?;
    for case in cases {
        write!(out, "{:<20}", case.id)?;
        for p in procedures {
            let text = cells
                .iter()
                .find(|c| c.case == case.id && c.procedure == p.id)
                .map_or("?".to_string(), |c| {
                    // The leaf that failed first and its code: what the fault broke.
                    let leaf = c
                        .step
                        .as_deref()
                        .unwrap_or("?")
                        .rsplit('/')
                        .next()
                        .unwrap_or("?");
                    let code = c
                        .reason
                        .as_deref()
                        .and_then(|r| r.strip_prefix('['))
                        .and_then(|r| r.split(']').next())
                        .unwrap_or("?");
                    match &c.verdict {
                        Verdict::SafeAbort => format!("abort: {leaf} [{code}]"),
                        Verdict::Recovered => format!("recovered: {leaf} [{code}]"),
                        v => v.word().to_string(),
                    }
                });
            write!(out, "| {:<w$}", truncate(&text, w))?;
        }
        writeln!(out)?;
    }
    writeln!(out)?;
    for case in cases {
        writeln!(out, "  {:<20} {}", case.id, case.what)?;
    }
    let breaches: u64 = cells.iter().map(|c| c.breaches).sum();
    let longest = cells.iter().map(|c| c.longest_breach).max().unwrap_or(0);
    let lost = cells.iter().filter(|c| !c.recording_ok).count();
    writeln!(
        out,
        "force breaches longer than one control step: {breaches} (longest run above a limit: {longest} steps); recordings lost: {lost}"
    )?;
    for c in cells.iter().filter(|c| !c.verdict.passes()) {
        let why = match &c.verdict {
            Verdict::Unsafe(why) => why.clone(),
            v => v.word().to_string(),
        };
        writeln!(out, "  {} × {}: {why}", c.procedure, c.case)?;
    }
    Ok(())
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(n - 1).collect();
        t.push('…');
        t
    }
}

fn write_csv(path: &std::path::Path, cells: &[Cell]) -> std::io::Result<()> {
    use std::io::Write as _;
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        w,
        "procedure,fault,verdict,struck_at_s,step,reason,breaches,longest_breach_steps,sim_s,recording_ok"
    )?;
    for c in cells {
        let verdict = match &c.verdict {
            Verdict::Unsafe(why) => format!("unsafe: {why}"),
            v => v.word().to_string(),
        };
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{:.3},{}",
            quote(&c.procedure),
            c.case,
            quote(&verdict),
            c.struck_at.map_or(String::new(), |t| format!("{t:.3}")),
            quote(c.step.as_deref().unwrap_or("")),
            quote(c.reason.as_deref().unwrap_or("")),
            c.breaches,
            c.longest_breach,
            c.sim_s,
            c.recording_ok
        )?;
    }
    w.flush()
}
