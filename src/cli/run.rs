//! `redress run`: tick a tree to completion and say how it ended.

use std::path::PathBuf;
use std::time::Duration;

use bt_core::duration::{format_duration, parse_duration};
use bt_core::{Status, Tree};

use super::{Exit, Io, load_tree};
use crate::CliError;
use crate::World;
use crate::clock::{Pacer, Realtime, Simulated};
use crate::progress::Progress;
use crate::runner::{self, Finish, Outcome};

/// Arguments of `redress run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The tree file.
    file: PathBuf,
    /// Tree to run (default: the file's main).
    #[arg(long, value_name = "NAME")]
    tree: Option<String>,
    /// Time between two ticks, e.g. `10ms`.
    #[arg(long, value_name = "DURATION", default_value = "10ms", value_parser = tick_period)]
    tick: Duration,
    /// Give up (and halt the tree) when it is still running after this long, e.g. `10min`.
    #[arg(long, value_name = "DURATION", default_value = "600s", value_parser = parse_duration)]
    max_time: Duration,
    /// Use the machine's clock and sleep between ticks instead of simulating time.
    #[arg(long)]
    realtime: bool,
    /// Do not print log lines and leaf transitions while running.
    #[arg(long, short)]
    quiet: bool,
}

/// A tick period: a duration greater than zero (zero would never let simulated time pass).
fn tick_period(s: &str) -> Result<Duration, String> {
    match parse_duration(s)? {
        d if d.is_zero() => Err("the tick period must be greater than zero".into()),
        d => Ok(d),
    }
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let mut tree = load_tree(&args.file, args.tree.as_deref(), io)?;
    if !args.quiet {
        let progress = Progress::stderr(tree.nodes());
        tree.add_observer(Box::new(progress));
    }
    let mut pacer: Box<dyn Pacer> = if args.realtime {
        Box::new(Realtime::new(args.tick))
    } else {
        Box::new(Simulated::new(args.tick))
    };
    let outcome = runner::run(&mut tree, &mut World, pacer.as_mut(), args.max_time);
    summarise(&tree, &outcome, pacer.is_realtime(), io)?;
    Ok(match outcome.finish {
        Finish::Done(Status::Success) => Exit::Success,
        Finish::Done(_) | Finish::StillRunning => Exit::Failure,
    })
}

fn summarise(
    tree: &Tree<World>,
    o: &Outcome,
    realtime: bool,
    io: &mut Io<'_>,
) -> std::io::Result<()> {
    let out = &mut *io.out;
    let time = if realtime {
        "elapsed time"
    } else {
        "simulated time"
    };
    match o.finish {
        Finish::Done(s) => writeln!(out, "result: {s}")?,
        Finish::StillRunning => writeln!(
            out,
            "result: still running after {} (halted)",
            format_duration(o.elapsed)
        )?,
    }
    writeln!(out, "tree: {}", tree.name())?;
    writeln!(out, "ticks: {}", o.ticks)?;
    writeln!(out, "{time}: {:.3}s", o.elapsed.as_secs_f64())?;
    if o.finish == Finish::Done(Status::Failure) {
        match tree.failure() {
            Some(f) => {
                writeln!(out, "failed node: {}", f.path)?;
                if let Some(n) = tree.nodes().get(f.node.index()) {
                    writeln!(out, "  written at: {}", n.location)?;
                }
                writeln!(out, "reason: [{}] {}", f.reason.code, f.reason.message)?;
            }
            None => writeln!(out, "reason: unknown (no node recorded a failure)")?,
        }
    }
    Ok(())
}
