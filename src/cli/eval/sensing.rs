//! `redress eval sensing`: every estimate the skills make, against the simulator's truth
//! (see `eval::sensing`).

use std::path::PathBuf;

use clap::builder::RangedU64ValueParser;

use crate::catalog::Catalog;
use crate::cli::batch::{chosen_procedures, jobs, progress_bar, workers_ran};
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::eval::sensing::csv::write_sensing_csv;
use crate::eval::sensing::table::write_sensing_table;
use crate::eval::sensing::{run_sensing, specs, summarise};
use crate::output_file::write_file;

/// Arguments of `redress eval sensing`.
#[derive(Debug, clap::Args)]
pub(super) struct SensingArgs {
    /// The procedure catalog [default: $REDRESS_CATALOG, else trees/procedures.ron here,
    /// beside the binary or where it was built]
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
    /// Procedures (catalog ids), comma-separated [default: all].
    #[arg(long, value_delimiter = ',', value_name = "ID,..")]
    procedures: Vec<String>,
    /// World seeds per procedure.
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    seeds: u64,
    /// The first world seed; run i uses seed + i.
    #[arg(long, value_name = "S", default_value_t = 0)]
    seed: u64,
    /// Directory for sensing.csv (one row per estimate).
    #[arg(long, value_name = "DIR", default_value = "runs/eval-sensing")]
    out: PathBuf,
    /// Runs at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    jobs: Option<usize>,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
}

pub(super) fn sensing(args: &SensingArgs, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let c = Catalog::open(args.catalog.as_deref())?;
    let procedures = chosen_procedures(&c, &args.procedures).map_err(CliError::Usage)?;
    let ids: Vec<String> = procedures.iter().map(|p| p.id.clone()).collect();
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        writeln!(io.err, "error: cannot create {}: {e}", args.out.display())?;
        return Ok(Exit::Invalid);
    }
    let specs = specs(procedures.len(), args.seed, args.seeds);
    let jobs = jobs(args.jobs);
    let bar = progress_bar(specs.len() as u64, args.quiet, "runs");
    let records = run_sensing(&procedures, &specs, jobs, || bar.inc(1));
    bar.finish_and_clear();
    let Some(records) = workers_ran(io, jobs, records)? else {
        return Ok(Exit::Failure);
    };
    let summary = summarise(&ids, &records);
    write_sensing_table(io.out, &summary, args.seeds)?;
    let csv = args.out.join("sensing.csv");
    if let Err(e) = write_file(&csv, |w| write_sensing_csv(w, &ids, &records)) {
        writeln!(io.err, "error: cannot write {}: {e}", csv.display())?;
        return Ok(Exit::Invalid);
    }
    writeln!(io.out, "written: {}", csv.display())?;
    Ok(if summary.errors.is_empty() {
        Exit::Success
    } else {
        Exit::Failure
    })
}
