//! `redress serve`: the clinician's console, a local web app.

use std::net::SocketAddr;
use std::path::PathBuf;

use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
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
    /// more for tests and demonstrations), 0.1–1000.
    #[arg(long, default_value_t = 1.0, value_parser = speed)]
    speed: f64,
}

fn speed(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if (0.1..=1000.0).contains(&v) => Ok(v),
        _ => Err(format!("a speed of 0.1–1000, found '{s}'")),
    }
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let config = Config {
        addr: args.addr,
        data: args.data.clone(),
        catalog: args.catalog.clone(),
        speed: args.speed,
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
        let _ = out.flush();
    };
    serve(&config, listening).map_err(|e| CliError::Usage(e.to_string()))?;
    Ok(Exit::Success)
}
