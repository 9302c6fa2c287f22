//! The `glidefish` command. Parses arguments, calls the library, renders results.
//! No numerics live here.

mod cli;
mod commands;
mod error;
mod render;

use clap::Parser;

fn main() {
    let args = cli::Cli::parse();
    let code = match commands::dispatch(args) {
        Ok(()) => 0,
        Err(e) => {
            e.report();
            e.exit_code()
        }
    };
    std::process::exit(code);
}
