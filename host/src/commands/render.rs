//! `bot-host render FILE --out game.gif`: re-simulate a replay and draw its states with the
//! bridge's own renderer.

use std::process::ExitCode;

use anyhow::{Context, bail};
use bot_host_replay::{Mismatch, resimulate_with};
use bot_host_sdk::RawPool;

use crate::cli::RenderArgs;
use crate::frames::{FrameSink, upscale};
use crate::plugin::SearchPath;

pub fn run(search: &SearchPath, args: &RenderArgs) -> anyhow::Result<ExitCode> {
    let (replay, mut pool) = super::replay::open(search, args.plugin.as_deref(), &args.file)?;
    if pool.spec().render.is_none() {
        bail!(
            "{}: the {} bridge does not render",
            args.file.display(),
            replay.head.bridge
        );
    }
    let last = replay.steps.len();
    let (first, end) = args.frames.unwrap_or((0, None));
    let end = end.unwrap_or(last + 1).min(last + 1);
    if first > last {
        bail!(
            "--frames: the game has {last} steps (states 0 to {last}), it does not reach state {first}"
        );
    }
    let every = args.every as usize;
    let chosen =
        |t: usize| t >= first && t < end && ((t - first).is_multiple_of(every) || t + 1 == end);
    let count = (first..end).filter(|&t| chosen(t)).count();
    let mut sink = FrameSink::for_path(&args.out, count, args.fps)?;
    let scale = args.scale as usize;
    resimulate_with(&mut pool, &replay, |t, pool| {
        if !chosen(t) {
            return Ok(());
        }
        let frame = pool.render(0)?.expect("the spec renders");
        sink.push(t, &upscale(&frame, scale))
            .map_err(|e| Mismatch::Observer(format!("{e:#}")))
    })
    .with_context(|| format!("{}: re-simulation", args.file.display()))?;
    sink.finish()?;
    eprintln!(
        "{}: {count} frames of states {first}..{} (of {last} steps) drawn to {}",
        args.file.display(),
        end - 1,
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
