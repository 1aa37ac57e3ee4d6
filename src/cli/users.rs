//! `redress users add NAME --role ROLE --password-stdin`: the console's users.

use std::io::BufRead;
use std::path::PathBuf;

use crate::cli::error::CliError;
use crate::cli::io::{Exit, Io};
use crate::console::auth::hash_password;
use crate::console::database_path;
use crate::console::db::{Db, Role};

/// Arguments of `redress users`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, clap::Subcommand)]
enum Command {
    /// Add a user; the password is the first line of standard input.
    Add {
        /// Login name (1–64 letters, digits, '.', '-', '_').
        name: String,
        /// What the user may do.
        #[arg(long, value_enum)]
        role: Role,
        /// Read the password from standard input (required: never on the command line).
        #[arg(long, required = true)]
        password_stdin: bool,
        /// The console's data folder.
        #[arg(long, value_name = "DIR", default_value = "console-data")]
        data: PathBuf,
    },
}

pub(super) fn run(args: &Args, io: &mut Io<'_>) -> Result<Exit, CliError> {
    let Command::Add {
        name, role, data, ..
    } = &args.command;
    if name.is_empty()
        || name.len() > 64
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || ".-_".contains(c))
    {
        return Err(CliError::Usage(format!(
            "user name '{name}': 1–64 letters, digits, '.', '-' or '_'"
        )));
    }
    let mut password = String::new();
    std::io::stdin().lock().read_line(&mut password)?;
    let password = password.trim_end_matches(['\r', '\n']);
    if password.chars().count() < 8 {
        return Err(CliError::Usage(
            "the password (standard input) must be at least 8 characters".into(),
        ));
    }
    let err = |e: crate::console::ConsoleError| CliError::Usage(e.to_string());
    std::fs::create_dir_all(data)?;
    let db = Db::open(&database_path(data)).map_err(err)?;
    let hash = hash_password(password).map_err(err)?;
    db.add_user(name, *role, &hash).map_err(err)?;
    db.audit(None, "user.add", &format!("{name} ({})", role.as_str()))
        .map_err(err)?;
    writeln!(
        io.out,
        "added {name} ({}) to {}",
        role.as_str(),
        database_path(data).display()
    )?;
    Ok(Exit::Success)
}
