//! Lockstep replays against ELF's own engine (`peer/README.md`).
//!
//! `elf-peer` (a runner over ELF's C++ source) can write a game's start as a map file, its
//! random player's choices, and its state every K ticks. [`trace`] plays the same start here,
//! with the same choices, and prints the state in the same format, so the two texts can be
//! compared line by line: one differing position or hit point is a rule that differs.
//!
//! ELF's generator runs in ticks 0..=2 and its players first see the start at tick 3, so the
//! replay starts at tick 3. ELF's range test truncates the squared distance to an integer
//! (`int_range_check`). Everything else is the default game.

use std::fmt::Write;

use crate::bots::BotKind;
use crate::game::{Outcome, Rules};
use crate::mapgen::MapSpec;
use crate::matchup::{MapSource, Match, MatchConfig, Seat};

/// Who plays a seat in a replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Player {
    Bot(BotKind),
    /// Replays the recorded choices for this seat (`elf-peer`'s random player).
    Recorded,
}

impl Player {
    pub fn from_name(name: &str) -> Option<Player> {
        match name {
            "random" => Some(Player::Recorded),
            _ => BotKind::from_name(name)
                .filter(|k| matches!(k, BotKind::Simple | BotKind::HitAndRun))
                .map(Player::Bot),
        }
    }
}

/// One recorded choice: tick, seat, action.
pub type Choice = (i32, u8, usize);

/// A recorded game to replay.
#[derive(Debug, Clone)]
pub struct Replay {
    pub start: MapSpec,
    pub players: [Player; 2],
    /// Decision interval of the rule-based bots.
    pub bot_frame_skip: i32,
    /// The recorded choices, in tick order.
    pub choices: Vec<Choice>,
}

/// Parse `elf-peer`'s choices file (`ELF_PEER_ACTIONS`): one `tick seat action` line each.
pub fn parse_choices(name: &str, text: &str) -> Result<Vec<Choice>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let bad = |what: &str| format!("choices file `{name}`, line {}: {what}", n + 1);
        let [tick, seat, action] = fields[..] else {
            return Err(bad("want `tick seat action`"));
        };
        let tick: i32 = tick.parse().map_err(|_| bad("tick is not a number"))?;
        let seat: u8 = match seat {
            "0" => 0,
            "1" => 1,
            _ => return Err(bad("seat must be 0 or 1")),
        };
        let action: usize = action
            .parse()
            .ok()
            .filter(|&a| a < crate::actions::NUM_ACTIONS)
            .ok_or_else(|| bad("action must be 0..=8"))?;
        if out.last().is_some_and(|&(t, _, _)| t > tick) {
            return Err(bad("ticks must not decrease"));
        }
        out.push((tick, seat, action));
    }
    Ok(out)
}

/// Play `replay` from tick 3 until the game ends or passes `until`, writing the state every
/// `every` ticks (before that tick's decisions), then the tick after the last one played and
/// the winner (-1 for none), in `elf-peer`'s trace format.
pub fn trace(replay: &Replay, every: i32, until: i32) -> String {
    let seat = |p: Player| match p {
        Player::Bot(kind) => Seat::Bot(kind),
        Player::Recorded => Seat::Host,
    };
    let mut m = Match::new(MatchConfig {
        seats: replay.players.map(seat),
        bot_frame_skip: replay.bot_frame_skip,
        rules: Rules {
            int_range_check: true,
            ..Rules::default()
        },
        map: MapSource::Fixed(replay.start.clone()),
        ..MatchConfig::default()
    });
    m.reset(0);
    m.game.tick = 3;
    let every = every.max(1);
    let mut out = String::new();
    let mut next = 0;
    while !m.game.is_over() && m.game.tick <= until {
        let t = m.game.tick;
        if (t - 3) % every == 0 {
            write_state(&m, &mut out);
        }
        // Choices before tick 3 found no units in ELF and are skipped.
        let mut host = [None; 2];
        while let Some(&(at, p, action)) = replay.choices.get(next)
            && at <= t
        {
            if at == t && replay.players[p as usize] == Player::Recorded {
                host[p as usize] = Some(action);
            }
            next += 1;
        }
        m.tick_with(host);
    }
    let winner = match m.game.outcome {
        Outcome::Won(p) => i32::from(p),
        _ => -1,
    };
    let _ = writeln!(out, "end tick {} winner {winner}", m.game.tick);
    out
}

fn write_state(m: &Match, out: &mut String) {
    let g = &m.game;
    let r = [g.players[0].resource, g.players[1].resource];
    // Writing to a String cannot fail.
    let _ = writeln!(out, "tick {} res {} {}", g.tick, r[0], r[1]);
    for u in g.units() {
        let _ = writeln!(
            out,
            "  {} p{} {} {:.3} {:.3} hp {}",
            u.id & 0xff_ffff,
            u.player,
            u.ty.name(),
            u.pos.x,
            u.pos.y,
            u.hp
        );
    }
}
