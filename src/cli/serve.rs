//! `redress serve`: the clinician's console, a local web app, running procedures in the
//! simulator or, with `--hal`, on the robot a HAL configuration names.

use std::net::SocketAddr;
use std::path::PathBuf;

use hal_drivers::config::HalConfig;

use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::console::robot::ConsoleRobot;
use crate::console::{Config, serve};

/// Arguments of `redress serve`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Address to listen on; the loopback interface unless told otherwise.
    #[arg(long, default_value = "127.0.0.1:8080")]
    addr: SocketAddr,
    /// Folder of the console's database (`console.sqlite3`) and recordings.
    #[arg(long, value_name = "DIR", default_value = "console-data")]
    data: PathBuf,
    /// The procedure catalog [default: the one `redress run` finds].
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
    /// Simulated seconds per wall second of the runs it starts (1: real time, to watch;
    /// more for tests and demonstrations), 0.1–1000 [default: 1]
    #[arg(long, value_parser = speed)]
    speed: Option<f64>,
    /// A HAL configuration file, read and checked once at startup: `backend: Sim` runs
    /// the simulator as without it, `backend: Real` the drivers it lists, each run once
    /// the preflight of `redress check` has passed (the README's "Running on a real
    /// robot"); a real robot runs one procedure at a time, in real time (no --speed).
    #[arg(long, value_name = "FILE")]
    hal: Option<PathBuf>,
}

fn speed(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.1..=1000.0).contains(&v) => Ok(v),
        _ => Err(format!("a speed of 0.1–1000, found '{s}'")),
    }
}

/// The robot of `--hal` (located errors in the file as `redress run --hal` reports
/// them), else the simulator.
fn robot(args: &Args) -> Result<ConsoleRobot, CliError> {
    let Some(path) = &args.hal else {
        return Ok(ConsoleRobot::default());
    };
    let robot = ConsoleRobot::new(HalConfig::load(path)?, path);
    if robot.is_real() && args.speed.is_some() {
        return Err(CliError::Usage(
            "--speed is for the simulator; this HAL configuration is a real robot, which moves in real time".into(),
        ));
    }
    Ok(robot)
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let robot = robot(args)?;
    let config = Config {
        addr: args.addr,
        data: args.data.clone(),
        catalog: args.catalog.clone(),
        speed: args.speed.unwrap_or(1.0),
        robot: robot.clone(),
    };
    let out = &mut *io.out;
    let listening = |addr: SocketAddr| {
        // Printed for people, and for tests that start the server on port 0; a closed
        // standard output does not stop the server.
        let _ = writeln!(
            out,
            "console: http://{addr}/ (data in {})",
            args.data.display()
        );
        if args.hal.is_some() {
            let _ = writeln!(out, "robot: {}", robot.label());
        }
        let _ = out.flush();
    };
    serve(&config, listening).map_err(|e| CliError::Usage(e.to_string()))?;
    Ok(Exit::Success)
}
