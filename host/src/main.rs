//! `bot-host`: see `bot-host --help`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = bot_host::cli::Cli::from_env();
    match bot_host::commands::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
