//! The `redress` command.

fn main() -> std::process::ExitCode {
    redress::cli::main()
}
