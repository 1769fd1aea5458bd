//! `vfm`: parse the command line, run it, map errors to a message and an exit code: 1 for an error,
//! 2 for a usage error (clap's), 3 when a goal was not reached or a path not completed.

mod cli;

use clap::{CommandFactory, FromArgMatches};

fn main() -> std::process::ExitCode {
    // Negative numbers are values everywhere (`--duration-s -1` is answered "must be > 0", not
    // "unexpected argument").
    let command = allow_negative_numbers(cli::Cli::command());
    let cli = match cli::Cli::from_arg_matches(&command.get_matches()) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    match cli::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            match error.downcast_ref::<cli::NotReached>() {
                Some(_) => std::process::ExitCode::from(cli::NotReached::EXIT_CODE),
                None => std::process::ExitCode::FAILURE,
            }
        }
    }
}

fn allow_negative_numbers(command: clap::Command) -> clap::Command {
    command
        .allow_negative_numbers(true)
        .mut_subcommands(allow_negative_numbers)
}
