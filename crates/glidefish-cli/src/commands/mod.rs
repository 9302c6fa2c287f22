//! One module per subcommand.

pub mod args;
pub mod bifurcations;
pub mod continue_;
pub mod control;
pub mod datafile;
pub mod ensemble;
pub mod ensemble_run;
pub mod glide;
pub mod heading;
pub mod identify;
pub mod log;
pub mod lti;
pub mod mission;
pub mod reproduce;
pub mod sagittal;
pub mod scenario;
pub mod simulate;
pub mod spiral;
pub mod steady;
pub mod sweep;
pub mod track;
pub mod vehicle;

use crate::cli::{Cli, Command};
use crate::error::{CliError, CliResult};

pub fn dispatch(cli: Cli) -> CliResult {
    // --threads, else RAYON_NUM_THREADS (which rayon would read itself), at most four per core
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let env = std::env::var("RAYON_NUM_THREADS").ok().and_then(|v| v.trim().parse::<u64>().ok()).filter(|&n| n > 0);
    let own = cli.command.threads();
    if own.is_none() && cli.threads.is_some() {
        return Err(CliError::bad(
            "--threads: this command runs on one thread; --threads applies to sweep, newton-region, basin, heading sweep, bifurcations and reproduce",
        ));
    }
    let requested = own.flatten().or(cli.threads).map(u64::from).or(env);
    if let Some(n) = requested {
        let threads = crate::cli::worker_threads(n.min(u16::MAX as u64) as u16, cores);
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build_global()
            .map_err(|e| CliError::failed(format!("--threads {n}: cannot start the worker threads: {e}")))?;
    }
    // --figure-width: every figure of this run is drawn at it
    if let Some(w) = cli.command.figure_width() {
        crate::render::style::choose_width(w);
    }
    match cli.command {
        Command::Vehicle(cmd) => vehicle::run(cmd),
        Command::Simulate(args) => simulate::run(args),
        Command::Glide(args) => glide::run(args),
        Command::Spiral(args) => spiral::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Sweep(cmd) => sweep::run(cmd),
        Command::Continue(cmd) => continue_::run(cmd),
        Command::Lti(cmd) => lti::run(cmd),
        Command::NewtonRegion(a) => ensemble::run_newton_region(a),
        Command::Basin(a) => ensemble::run_basin(a),
        Command::Sagittal(cmd) => sagittal::run(cmd),
        Command::Heading(cmd) => heading::run(cmd),
        Command::Track(cmd) => track::run(cmd),
        Command::Identify(args) => identify::run(args),
        Command::Log(cmd) => log::run(cmd),
        Command::Bifurcations(cmd) => bifurcations::run(cmd),
        Command::Control(cmd) => control::run(cmd),
        Command::Mission(cmd) => mission::run(cmd),
    }
}
