//! `redress coverage`: which nodes, children, recovery branches and failure codes a set
//! of recorded runs exercised, per tree.

use std::path::PathBuf;

use crate::catalog;
use crate::cli::batch::{jobs, progress_bar, workers_ran};
use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::coverage::{self, html, text};
use crate::output_file::{refuse_existing, write_new_file};
use crate::treetest::{Options, Totals, load, run_plan};

/// Arguments of `redress coverage`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run recordings (`.mcap` files written by `redress run` or `redress test`);
    /// recordings of one tree (the same tree of the same file versions) add up, others are
    /// reported each. With `--from-tests`: tree-test files or folders [default: the
    /// catalog's folder, `trees/` where `redress run` finds the catalog].
    #[arg(value_name = "RECORDINGS", required_unless_present = "from_tests")]
    recordings: Vec<PathBuf>,
    /// Run the tree tests (`*.test.ron`) under the paths given, as `redress test` does,
    /// and report the coverage of the runs they record (and of those alone).
    #[arg(long)]
    from_tests: bool,
    /// With `--from-tests`: where the tests' recordings go (a file there is kept, the new
    /// one numbered).
    #[arg(
        long,
        value_name = "DIR",
        default_value = "runs/tests",
        requires = "from_tests"
    )]
    test_recordings: PathBuf,
    /// With `--from-tests`: cases run at once [default: the number of CPUs].
    #[arg(long, short, value_name = "N", requires = "from_tests")]
    jobs: Option<usize>,
    /// Also write the whole coverage (every node, child, recovery branch and failure
    /// code) as JSON to FILE, which must not exist.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Also write an HTML page with each tree drawn coloured by coverage to FILE, which
    /// must not exist.
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// How many of the least-covered places to list per tree.
    #[arg(long, value_name = "N", default_value_t = 5)]
    least: usize,
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    if let (Some(a), Some(b)) = (&args.json, &args.html)
        && a == b
    {
        return Err(CliError::Usage(format!(
            "--json and --html both name {}: give each its own file",
            a.display()
        )));
    }
    // Before any recording is read: a refused output should not cost a long read.
    for out in args.json.iter().chain(&args.html) {
        refuse_existing(out)?;
    }
    let recordings = if args.from_tests {
        match run_tests(args, io)? {
            Some(r) => r,
            None => return Ok(Exit::Invalid),
        }
    } else {
        args.recordings.clone()
    };
    let cov = coverage::from_recordings(&recordings).map_err(crate::Error::from)?;
    text::write(&cov, args.least, io.out)?;
    if let Some(path) = &args.json {
        write_new_file(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &cov).map_err(std::io::Error::other)?;
            writeln!(w)
        })?;
        writeln!(io.err, "coverage JSON: {}", path.display())?;
    }
    if let Some(path) = &args.html {
        write_new_file(path, |w| html::write(&cov, w))?;
        writeln!(io.err, "coverage page: {}", path.display())?;
    }
    Ok(Exit::Success)
}

/// Run the tree tests `args` names and return their recordings (`None`: the tests are
/// invalid, and said so). Tests that fail still count: coverage is of what ran.
fn run_tests(args: &Args, io: &mut Io<'_>) -> Result<Option<Vec<PathBuf>>, CliError> {
    let catalog = catalog::find(None).unwrap_or_else(|_| catalog::DEFAULT_PATH.into());
    let paths = if args.recordings.is_empty() {
        vec![catalog::folder(&catalog)]
    } else {
        args.recordings.clone()
    };
    let plan = match load(&paths, &catalog) {
        Ok(p) => p,
        Err(e) => {
            write!(io.err, "{}", io.renderer.render_report(&e.report))?;
            writeln!(io.err, "error: {e}")?;
            return Ok(None);
        }
    };
    let jobs = jobs(args.jobs);
    let options = Options {
        recordings: args.test_recordings.clone(),
        jobs,
        command: std::env::args().collect::<Vec<_>>().join(" "),
    };
    let bar = progress_bar(plan.cases().len() as u64, false, "cases");
    let results = run_plan(&plan, &options, || bar.inc(1));
    bar.finish_and_clear();
    let Some(results) = workers_ran(io, jobs, results)? else {
        return Ok(None);
    };
    let t = Totals::of(&results);
    writeln!(
        io.err,
        "tree tests: {} of {} cases passed; recordings in {}",
        t.passed,
        t.cases,
        args.test_recordings.display()
    )?;
    Ok(Some(
        results
            .iter()
            .filter_map(|r| r.result.as_ref().ok().map(|j| j.recording.clone()))
            .collect(),
    ))
}
