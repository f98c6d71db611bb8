//! The `helirig` command line: parses the arguments, dispatches to the verb (`cmd/<verb>.rs`,
//! one file each) and maps the outcome to an exit code.

use clap::Parser;
use std::process::ExitCode;

mod cli;
mod cmd;

use cli::UsageError;
use cmd::{Cli, Command};

/// Exit code for a bad configuration or bad arguments (clap uses 2 for bad flags too).
const EXIT_USAGE: u8 = 2;
/// Exit code of a run ended by Ctrl-C (128 + SIGINT), as shells report it.
const EXIT_INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => exit_code(&err),
    }
}

fn dispatch(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Model(args) => cmd::model::run(&args),
        Command::Design(args) => cmd::design::run(&args),
        Command::Run(args) => cmd::run::run(&args),
        Command::Replay(args) => cmd::replay::run(&args),
        Command::Swap(args) => cmd::swap::run(&args),
        Command::Compare(args) => cmd::compare::run(&args),
        Command::Margins(args) => cmd::margins::run(&args),
        Command::Robust(args) => cmd::robust::run(&args),
        Command::Bench(args) => cmd::bench::run(&args),
        Command::Clean => cmd::clean::run(),
        Command::Node(args) => cmd::node::run(&args),
        Command::Bridge(args) => cmd::bridge::run(&args),
        Command::WireLayout => cmd::wire_layout::run(),
        Command::RingNode(args) => cmd::ring_node::run(&args),
        Command::LinkFloor(args) => cmd::link_floor::run(&args),
        Command::Busy => {
            scheduling::load::burn();
            Ok(())
        }
    }
}

/// The exit code of a failed verb: 130 for an interrupted run, the bridged node's own code, 2
/// for the user's input (a bad file or flag, which clap also answers with 2), 1 otherwise.
fn exit_code(err: &anyhow::Error) -> ExitCode {
    if err.is::<cmd::run::Interrupted>() {
        return ExitCode::from(EXIT_INTERRUPTED);
    }
    if let Some(cmd::bridge::ExitWith(code)) = err.downcast_ref() {
        return ExitCode::from(u8::try_from(*code).unwrap_or(1));
    }
    eprintln!("error: {err:#}");
    let usage = err.chain().any(|e| {
        // Model and scenario files share one error type.
        e.is::<plant::source::ConfigFileError>()
            || e.is::<UsageError>()
            || e.downcast_ref::<viz::VizError>()
                .is_some_and(viz::VizError::is_user_error)
            || e.downcast_ref::<scenario::SetupError>()
                .is_some_and(scenario::SetupError::is_user_error)
            || e.downcast_ref::<supervisor::launch::LaunchError>()
                .is_some_and(supervisor::launch::LaunchError::is_user_error)
            || e.downcast_ref::<study::compare::CompareError>()
                .is_some_and(study::compare::CompareError::is_user_error)
            || e.is::<study::compare::shard::ShardError>()
            || e.downcast_ref::<robust::RobustError>()
                .is_some_and(robust::RobustError::is_user_error)
    });
    ExitCode::from(if usage { EXIT_USAGE } else { 1 })
}
