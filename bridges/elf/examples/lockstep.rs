//! Lockstep check against ELF's own engine (`peer/README.md`): replays a start and random
//! choices that `elf-peer` recorded (`ELF_PEER_MAP`, `ELF_PEER_ACTIONS`) and prints the state
//! every K ticks in the format of `elf-peer`'s `ELF_PEER_TRACE`, for a line-by-line diff.
//!
//! `cargo run --release -p elf --example lockstep -- MAP SEAT0 SEAT1 EVERY K [CHOICES]`
//!
//! SEAT0/SEAT1: `simple`, `hitandrun`, or `random` (replays CHOICES); EVERY: the rule bots'
//! decision interval.
use elf::lockstep::{Player, Replay, parse_choices, trace};
use elf::mapfile;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 6 {
        eprintln!("usage: lockstep MAP SEAT0 SEAT1 EVERY K [CHOICES]");
        std::process::exit(2);
    }
    let fail = |msg: String| -> ! {
        eprintln!("lockstep: {msg}");
        std::process::exit(2);
    };
    let start = mapfile::load(&a[1]).unwrap_or_else(|e| fail(e));
    let player = |s: &str| {
        Player::from_name(s)
            .unwrap_or_else(|| fail(format!("unknown player `{s}` (simple, hitandrun, random)")))
    };
    let number = |s: &str, what: &str| {
        s.parse::<i32>()
            .ok()
            .filter(|&v| v >= 1)
            .unwrap_or_else(|| fail(format!("{what} must be a whole number >= 1, got `{s}`")))
    };
    let choices = match a.get(6) {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .unwrap_or_else(|e| fail(format!("cannot read {path}: {e}")));
            parse_choices(path, &text).unwrap_or_else(|e| fail(e))
        }
        None => Vec::new(),
    };
    let replay = Replay {
        start,
        players: [player(&a[2]), player(&a[3])],
        bot_frame_skip: number(&a[4], "EVERY"),
        choices,
    };
    print!("{}", trace(&replay, number(&a[5], "K"), i32::MAX));
}
