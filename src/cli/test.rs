//! `redress test`: run the tree tests (`*.test.ron`) under the paths given, in parallel
//! with a progress bar, print the summary, and write JUnit and JSON for CI.

use std::path::PathBuf;
use std::time::Instant;

use clap::builder::RangedU64ValueParser;

use crate::catalog;
use crate::cli::batch::{jobs, progress_bar, workers_ran};
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::eval::common::junit::write_junit;
use crate::output_file::{write_file, write_json};
use crate::treetest::json::tests_json;
use crate::treetest::junit::{DOCUMENT, tests_junit};
use crate::treetest::{Options, Totals, load, run_plan, write_summary};

/// Arguments of `redress test`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Test files, or folders searched recursively for `*.test.ron` [default: the
    /// catalog's folder, `trees/` where `redress run` finds the catalog].
    #[arg(value_name = "PATHS")]
    paths: Vec<PathBuf>,
    /// The catalog `procedure:` ids are looked up in, for a test file that names none
    /// [default: as `redress run` finds it].
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
    /// Where each case's recording is written (`DIR/<file>/<test>-seed<N>.mcap`; a file
    /// there already is kept, and the new one numbered).
    #[arg(long, value_name = "DIR", default_value = "runs/tests")]
    recordings: PathBuf,
    /// Write one JUnit test case per test and seed to FILE.
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Write the results as JSON to FILE.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Cases run at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N", value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    jobs: Option<usize>,
    /// Do not show the progress bar.
    #[arg(long, short)]
    quiet: bool,
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let catalog = catalog::find(args.catalog.as_deref()).map_err(crate::Error::from)?;
    let paths = if args.paths.is_empty() {
        vec![catalog::folder(&catalog)]
    } else {
        args.paths.clone()
    };
    let plan = match load(&paths, &catalog) {
        Ok(p) => p,
        Err(e) => {
            write!(io.err, "{}", io.renderer.render_report(&e.report))?;
            writeln!(io.err, "error: {e}")?;
            return Ok(Exit::Invalid);
        }
    };
    // Before the cases: a folder that cannot be made should not cost a whole run.
    if let Err(e) = std::fs::create_dir_all(&args.recordings) {
        writeln!(
            io.err,
            "error: cannot create {}: {e}",
            args.recordings.display()
        )?;
        return Ok(Exit::Invalid);
    }
    let jobs = jobs(args.jobs);
    let options = Options {
        recordings: args.recordings.clone(),
        jobs,
        command: std::env::args().collect::<Vec<_>>().join(" "),
    };
    let cases = plan.cases().len();
    let bar = progress_bar(cases as u64, args.quiet, "cases");
    let started = Instant::now();
    let results = run_plan(&plan, &options, || bar.inc(1));
    let wall = started.elapsed();
    bar.finish_and_clear();
    let Some(results) = workers_ran(io, jobs, results)? else {
        return Ok(Exit::Failure);
    };
    write_summary(io.out, &results, Some(wall))?;
    writeln!(io.out, "recordings: {}", args.recordings.display())?;
    if let Some(path) = &args.junit {
        write_file(path, |w| write_junit(w, DOCUMENT, &tests_junit(&results)))
            .map_err(|e| write_error(path, e))?;
        writeln!(io.out, "JUnit: {}", path.display())?;
    }
    if let Some(path) = &args.json {
        write_json(path, &tests_json(&results)).map_err(|e| write_error(path, e))?;
        writeln!(io.out, "JSON: {}", path.display())?;
    }
    Ok(if Totals::of(&results).all_passed() {
        Exit::Success
    } else {
        Exit::Failure
    })
}

fn write_error(path: &std::path::Path, source: std::io::Error) -> CliError {
    CliError::Lib(crate::Error::Write {
        path: path.display().to_string(),
        source,
    })
}
