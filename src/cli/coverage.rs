//! `redress coverage`: which nodes, children, recovery branches and failure codes a set
//! of recorded runs exercised, per tree.

use std::path::PathBuf;

use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::coverage::{self, html, text};
use crate::output_file::{refuse_existing, write_new_file};

/// Arguments of `redress coverage`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Run recordings (`.mcap` files written by `redress run`); recordings of one tree
    /// (the same tree of the same file versions) add up, others are reported each.
    #[arg(value_name = "RECORDINGS", required = true)]
    recordings: Vec<PathBuf>,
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
    let cov = coverage::from_recordings(&args.recordings).map_err(crate::Error::from)?;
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
