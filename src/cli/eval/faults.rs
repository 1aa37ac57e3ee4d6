//! `redress eval faults`: every injected fault in every catalog procedure, as a table of
//! outcomes (see `eval::faults`).

use std::path::PathBuf;

use crate::catalog::Catalog;
use crate::cli::batch::{chosen_procedures, jobs, progress_bar, workers_ran};
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::eval::common::junit::write_junit;
use crate::eval::faults::csv::write_faults_csv;
use crate::eval::faults::json::faults_json;
use crate::eval::faults::junit::faults_junit;
use crate::eval::faults::table::write_faults_table;
use crate::eval::faults::{Verdict, cases, run_cases};
use crate::output_file::{write_file, write_json};

/// Arguments of `redress eval faults`.
#[derive(Debug, clap::Args)]
pub struct FaultsArgs {
    /// The procedure catalog [default: $REDRESS_CATALOG, else trees/procedures.ron here,
    /// beside the binary or where it was built]
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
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
    /// Run one cell only, PROCEDURE/FAULT (e.g. `hip/ft_spike`): its run, recorded.
    #[arg(long, value_name = "PROCEDURE/FAULT", conflicts_with_all = ["procedures", "faults"])]
    case: Option<String>,
    /// Exit with 1 when the share of cells in which the procedure recovered (completed
    /// despite its fault) is below RATE (0–1).
    #[arg(long, value_name = "RATE", value_parser = super::gate::rate)]
    min_success: Option<f64>,
    /// Write every cell and the counts as JSON to FILE.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Write one JUnit test case per cell to FILE.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
}

pub(super) fn faults(args: &FaultsArgs, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let c = Catalog::open(args.catalog.as_deref())?;
    let (procedure_ids, fault_ids) = match &args.case {
        Some(case) => match case.split_once('/') {
            Some((p, f)) => (vec![p.to_string()], vec![f.to_string()]),
            None => {
                return Err(CliError::Usage(format!(
                    "--case is PROCEDURE/FAULT (e.g. hip/ft_spike), found {case:?}"
                )));
            }
        },
        None => (args.procedures.clone(), args.faults.clone()),
    };
    let procedures = match chosen_procedures(&c, &procedure_ids) {
        Ok(p) => p,
        Err(e) => return Err(CliError::Usage(e)),
    };
    let all = cases();
    let chosen: Vec<_> = if fault_ids.is_empty() {
        all.clone()
    } else {
        let mut out = Vec::new();
        for id in &fault_ids {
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
    let bar = progress_bar((chosen.len() * procedures.len()) as u64, args.quiet, "runs");
    let jobs = jobs(args.jobs);
    let started = std::time::Instant::now();
    let results = run_cases(&procedures, &chosen, args.seed, &dir, jobs, || bar.inc(1));
    bar.finish_and_clear();
    let wall = started.elapsed();
    let Some(results) = workers_ran(io, jobs, results)? else {
        return Ok(Exit::Failure);
    };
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
    write_faults_table(io.out, &chosen, &procedures, &cells)?;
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
    write_file(&csv, |w| write_faults_csv(w, &cells))?;
    writeln!(io.out, "table: {}", csv.display())?;
    let ids: Vec<String> = procedures.iter().map(|p| p.id.clone()).collect();
    if let Some(path) = &args.json {
        let doc = faults_json(&cells, args.seed, args.min_success);
        write_json(path, &doc)?;
        writeln!(io.out, "summary: {}", path.display())?;
    }
    if let Some(path) = &args.junit {
        write_file(path, |w| {
            write_junit(w, "redress eval faults", &faults_junit(&ids, &cells))
        })?;
        writeln!(io.out, "JUnit: {}", path.display())?;
    }
    if let Some(min) = args.min_success {
        let recovered = cells
            .iter()
            .filter(|c| c.verdict == Verdict::Recovered)
            .count();
        let got = recovered as f64 / cells.len().max(1) as f64;
        if got < min {
            writeln!(
                io.err,
                "error: the procedure recovered in {recovered} of {} cells ({:.1} %), below the {:.1} % asked for (--min-success {min})",
                cells.len(),
                100.0 * got,
                100.0 * min
            )?;
            return Ok(Exit::Failure);
        }
    }
    Ok(if cells.iter().all(|c| c.verdict.passes()) {
        Exit::Success
    } else {
        Exit::Failure
    })
}
