//! The `redress` command line: argument definitions and dispatch, one module per subcommand.

mod batch;
mod check;
mod coverage;
mod demos;
pub mod diagnostics;
mod error;
mod eval;
mod graph;
mod inspect;
mod io;
mod lerobot;
mod nodes;
mod plan;
mod procedure_arg;
mod procedures;
mod run;
mod serve;
mod site_arg;
mod test;
mod train;
mod tree_load;
mod users;
mod validate;

use std::ffi::OsString;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use diagnostics::Renderer;
pub use error::CliError;
pub use io::Exit;
use io::Io;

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
    /// Run a procedure (by catalog id) or a tree file in the simulator, or on a real
    /// robot with `--hal`.
    Run(run::Args),
    /// Check a real robot before it runs: devices configured, healthy, streaming at
    /// their rate and calibrated, force limits set; exits 0 when all pass, 2 otherwise.
    Check(check::Args),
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
    /// Report which nodes, branches, recoveries and failure codes recorded runs exercised.
    Coverage(coverage::Args),
    /// Run the tree tests (`*.test.ron`) and report which expectations held.
    Test(test::Args),
    /// Serve the clinician's console, a local web app (patients, preview, live runs), its
    /// runs in the simulator or, with `--hal`, on a real robot.
    Serve(serve::Args),
    /// Manage the console's users.
    Users(users::Args),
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
    let (mut out, mut err) = (std::io::stdout().lock(), std::io::stderr());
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
            let broken_pipe = Some(std::io::ErrorKind::BrokenPipe);
            // A failing stderr leaves nowhere to report to, so its write errors are ignored.
            let _ = match &e {
                CliError::Lib(crate::Error::Load(load)) => {
                    write!(io.err, "{}", renderer.render_report(&load.report))
                }
                // The reader went away (`redress nodes | head`): saying so would only be noise.
                CliError::Output(w) if Some(w.kind()) == broken_pipe => Ok(()),
                CliError::Lib(crate::Error::Json(j)) if j.io_error_kind() == broken_pipe => Ok(()),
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
        Command::Check(a) => check::run(&a, io),
        Command::Procedures(a) => procedures::run(&a, io),
        Command::Plan(a) => plan::run(&a, io),
        Command::Eval(a) => eval::run(&a, io),
        Command::Demos(a) => demos::run(&a, io),
        Command::Train(a) => train::run(&a, io),
        Command::Inspect(a) => inspect::run(&a, io),
        Command::Coverage(a) => coverage::run(&a, io),
        Command::Test(a) => test::run(&a, io),
        Command::Serve(a) => serve::run(&a, io),
        Command::Users(a) => users::run(&a, io),
    }
}
