//! Games recorded from ELF's own C++ engine, replayed here tick for tick (`peer/README.md`).
//!
//! Each `tests/elf_traces/NAME.trace` holds what `elf-peer` printed while playing: the state
//! every 100 ticks (resources; every unit's id, owner, type, position to 3 decimals and hit
//! points) and the tick the game ended with its winner. `NAME.map` is the start ELF generated
//! and `NAME.choices` its random player's choices. This engine must print the same text.
//! Each game once told a rule apart (its name says which); `peer/record.sh` records them.

use std::fs;
use std::path::Path;

use elf::lockstep::{Player, Replay, parse_choices, trace};
use elf::mapfile;

/// The header `record.sh` writes: `# seats SEAT0 SEAT1 bot_every N trace K seed S`.
fn header(name: &str, line: &str) -> ([Player; 2], i32, i32) {
    let f: Vec<&str> = line.split_whitespace().collect();
    let ok = f.len() == 10 && f[0] == "#" && f[1] == "seats" && f[4] == "bot_every";
    assert!(ok && f[6] == "trace", "{name}: bad header `{line}`");
    let player = |s: &str| Player::from_name(s).unwrap_or_else(|| panic!("{name}: `{s}`"));
    let number = |s: &str| s.parse().unwrap_or_else(|_| panic!("{name}: `{s}`"));
    ([player(f[2]), player(f[3])], number(f[5]), number(f[7]))
}

fn replay(name: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/elf_traces");
    let recorded = fs::read_to_string(dir.join(format!("{name}.trace"))).unwrap();
    let (first, expected) = recorded.split_once('\n').unwrap();
    let (players, bot_frame_skip, every) = header(name, first);
    let start = mapfile::load(dir.join(format!("{name}.map")).to_str().unwrap()).unwrap();
    let choices_path = dir.join(format!("{name}.choices"));
    let choices = match fs::read_to_string(&choices_path) {
        Ok(text) => parse_choices(name, &text).unwrap(),
        Err(_) => Vec::new(),
    };
    let ours = trace(
        &Replay {
            start,
            players,
            bot_frame_skip,
            choices,
        },
        every,
        i32::MAX,
    );
    if ours != expected {
        let at = ours
            .lines()
            .zip(expected.lines())
            .position(|(a, b)| a != b)
            .unwrap_or_else(|| ours.lines().count().min(expected.lines().count()));
        let tick = expected
            .lines()
            .take(at + 1)
            .filter(|l| l.starts_with("tick") || l.starts_with("end"))
            .last()
            .unwrap_or("");
        panic!(
            "{name}: differs from ELF at line {} (in `{tick}`):\n  ELF:  {}\n  ours: {}",
            at + 2,
            expected.lines().nth(at).unwrap_or("<end>"),
            ours.lines().nth(at).unwrap_or("<end>")
        );
    }
}

/// Cells are found by `(int)(x + 0.5)` with a double 0.5: a point at y = 0.49999997 stays
/// in row 0, which changes a straight-line test near a base.
#[test]
fn cell_rounding() {
    replay("cell_rounding");
}

/// The path cache answers every unit of the player for 10 ticks, keyed by start and target cell.
#[test]
fn shared_path_cache() {
    replay("shared_path_cache");
}

/// A counter-attack issued in tick t first runs in t + 1 with t's cooldowns.
#[test]
fn counter_attack_tick() {
    replay("counter_attack_tick");
}

/// ELF's search reaches a target in the map's last column from the first column of the row
/// below, through its unchecked `y * width + x`.
#[test]
fn search_wraps_at_edge() {
    replay("search_wraps_at_edge");
}

/// A unit more than half a cell beyond the map edge only meets units out there.
#[test]
fn locality_border() {
    replay("locality_border");
}

/// A unit hit by a bullet whose shooter died counter-attacks nobody, which ends its
/// other counter-attack of that tick.
#[test]
fn attack_on_nobody() {
    replay("attack_on_nobody");
}

/// Resource fields give no sight (`// Hide resources` in the ELF version bot-host follows).
#[test]
fn resource_sight() {
    replay("resource_sight");
}

/// `simple` against ELF's random choices, every 50 ticks.
#[test]
fn simple_vs_random() {
    replay("simple_vs_random");
}

/// `hitandrun` against ELF's random choices, in the other seat.
#[test]
fn random_vs_hitandrun() {
    replay("random_vs_hitandrun");
}

/// A bad choices file is an error naming the file and line.
#[test]
fn bad_choices_are_errors() {
    for (text, want) in [
        ("50 0 3\n", ""),
        ("50 2 3\n", "line 1: seat must be 0 or 1"),
        ("50 0 9\n", "line 1: action must be 0..=8"),
        ("x 0 1\n", "line 1: tick is not a number"),
        ("100 0 1\n50 0 1\n", "line 2: ticks must not decrease"),
        ("50 0\n", "line 1: want `tick seat action`"),
    ] {
        match parse_choices("c.txt", text) {
            Ok(v) => assert!(want.is_empty() && v == vec![(50, 0, 3)], "{text:?}"),
            Err(e) => {
                assert!(e.contains("`c.txt`") && e.contains(want), "{text:?}: {e}");
            }
        }
    }
}
