//! One module per subcommand; `run` dispatches.

mod check;
mod list;
mod play;
mod serve;

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::bail;

use crate::cli::{Cli, Command};
use crate::plugin::{Plugin, SearchPath, find_plugin};

pub use check::check_plugin;

pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    let search = SearchPath::new(&cli.plugin_dirs);
    match cli.command {
        Some(Command::List) => list::run(&search),
        Some(Command::Check(args)) => check::run(&search, &args),
        Some(Command::Play(args)) => play::run(&search, &args),
        Some(Command::Serve(args)) => serve::run(&search, &args),
        None => bail!("nothing to do: give a subcommand, or --plugin P to play (see --help)"),
    }
}

/// Find and load `--plugin`.
pub fn load(spec: &str, search: &SearchPath) -> anyhow::Result<Arc<Plugin>> {
    let path = find_plugin(spec, search)?;
    Ok(Plugin::load(&path)?)
}
