//! `bot-host view DIR`: serve the replay viewer (see `crate::viewer`).

use std::process::ExitCode;

use crate::cli::ViewArgs;
use crate::plugin::SearchPath;
use crate::viewer::{Library, serve};

pub fn run(search: SearchPath, args: &ViewArgs) -> anyhow::Result<ExitCode> {
    let lib = Library::new(&args.dir, search, args.scale as usize)?;
    let n = lib.names().len();
    serve(&lib, &args.host, args.port, |addr| {
        eprintln!(
            "viewer: http://{addr}/ ({n} replays in {}; Ctrl-C to stop)",
            args.dir.display()
        );
    })?;
    Ok(ExitCode::SUCCESS)
}
