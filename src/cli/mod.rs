//! The `redress` command line: argument definitions and dispatch, one module per subcommand.

mod demos;
mod eval;
mod eval_faults;
mod eval_stress;
mod eval_tid;
mod graph;
mod inspect;
mod nodes;
mod plan;
mod procedures;
mod run;
mod train;
mod validate;

use std::ffi::OsString;
use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

use bt_core::Tree;
use bt_core::syntax::FsProvider;
use clap::{Parser, Subcommand};

use crate::diagnostics::Renderer;
use crate::{CliError, Robot, registry};

/// Behaviour-tree tasks for robotic wound redressing.
#[derive(Debug, Parser)]
#[command(name = "redress", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Check tree files and report every error and warning in them.
    Validate(validate::Args),
    /// List every node type a tree file can use, with its ports.
    Nodes(nodes::Args),
    /// Draw a tree as a Graphviz dot or Mermaid graph.
    Graph(graph::Args),
    /// Run a procedure (by catalog id) or a tree file against the simulated robot.
    Run(run::Args),
    /// List the procedures a clinician can choose from, by wound site.
    Procedures(procedures::Args),
    /// Preview one strip of tape: the placement plan, its residuals and reachability.
    Plan(plan::Args),
    /// Run batches of simulated trials and report them as the paper's tables.
    Eval(eval::Args),
    /// Record demonstrations for the learned policies.
    Demos(demos::Args),
    /// Train a learned policy from demonstrations.
    Train(train::Args),
    /// Print a run's timeline and summary from its recording.
    Inspect(inspect::Args),
}

/// Output for people or for tools, as `--format` of `nodes` and `validate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// Plain text.
    Text,
    /// JSON.
    Json,
}

/// How the process ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// The command did its job: files valid, tree succeeded.
    Success,
    /// The tree failed or did not finish in time.
    Failure,
    /// The input was unusable: unreadable or invalid file, bad arguments.
    Invalid,
}

impl From<Exit> for ExitCode {
    fn from(e: Exit) -> Self {
        ExitCode::from(match e {
            Exit::Success => 0,
            Exit::Failure => 1,
            Exit::Invalid => 2,
        })
    }
}

/// Where a command writes: results to `out`, diagnostics and progress to `err`.
pub(crate) struct Io<'a> {
    /// Results (summaries, graphs, JSON).
    pub(crate) out: &'a mut dyn Write,
    /// Diagnostics.
    pub(crate) err: &'a mut dyn Write,
    /// How diagnostics look.
    pub(crate) renderer: &'a Renderer,
}

/// Run the command line of this process.
pub fn main() -> ExitCode {
    run_args(std::env::args_os())
}

/// Run a command line (the first item is the program name).
pub fn run_args<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help and version to stdout with code 0, errors to stderr with 2.
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    let renderer = Renderer::for_stderr();
    let (mut out, mut err) = (io::stdout().lock(), io::stderr());
    let mut io = Io {
        out: &mut out,
        err: &mut err,
        renderer: &renderer,
    };
    let result = dispatch(cli.command, &mut io).and_then(|exit| {
        io.out.flush()?;
        Ok(exit)
    });
    match result {
        Ok(exit) => exit.into(),
        Err(e) => {
            let _ = io.out.flush();
            let broken_pipe = Some(io::ErrorKind::BrokenPipe);
            // A failing stderr leaves nowhere to report to, so its write errors are ignored.
            let _ = match &e {
                CliError::Load(load) => write!(io.err, "{}", renderer.render_report(&load.report)),
                // The reader went away (`redress nodes | head`): saying so would only be noise.
                CliError::Output(w) if Some(w.kind()) == broken_pipe => Ok(()),
                CliError::Json(j) if j.io_error_kind() == broken_pipe => Ok(()),
                other => writeln!(io.err, "error: {other}"),
            };
            Exit::Invalid.into()
        }
    }
}

fn dispatch(command: Command, io: &mut Io<'_>) -> Result<Exit, CliError> {
    match command {
        Command::Validate(a) => validate::run(&a, io),
        Command::Nodes(a) => nodes::run(&a, io),
        Command::Graph(a) => graph::run(&a, io),
        Command::Run(a) => run::run(&a, io),
        Command::Procedures(a) => procedures::run(&a, io),
        Command::Plan(a) => plan::run(&a, io),
        Command::Eval(a) => eval::run(&a, io),
        Command::Demos(a) => demos::run(&a, io),
        Command::Train(a) => train::run(&a, io),
        Command::Inspect(a) => inspect::run(&a, io),
    }
}

/// Load tree `tree` (or the file's main) for running or drawing; warnings go to `io.err`.
fn load_tree(path: &Path, tree: Option<&str>, io: &mut Io<'_>) -> Result<Tree<Robot>, CliError> {
    load_tree_and_files(path, tree, io).map(|(t, _)| t)
}

/// (path, text) of a tree file and every file it includes.
type TreeFiles = Vec<(String, String)>;

/// [`load_tree`], with the files it read.
fn load_tree_and_files(
    path: &Path,
    tree: Option<&str>,
    io: &mut Io<'_>,
) -> Result<(Tree<Robot>, TreeFiles), CliError> {
    let loaded = bt_core::load(&registry(), &FsProvider, path, tree)?;
    write!(io.err, "{}", io.renderer.render_report(&loaded.report))?;
    let files = loaded
        .report
        .sources
        .iter()
        .map(|(_, f)| (f.path.display().to_string(), f.text.clone()))
        .collect();
    Ok((loaded.tree, files))
}
