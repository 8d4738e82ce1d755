//! Win rates of the built-in players over fixed seeds (games.md §3.5): 100 games per pairing,
//! seeds 0..100, the two sides swapped every other game (a few seconds: the workspace builds
//! this crate optimised in the test profile too). The bands asserted are the measured figures
//! with some slack; the README reports the figures themselves.

use elf::bots::BotKind;
use elf::game::Outcome;
use elf::matchup::{Match, MatchConfig, Seat};

const GAMES: u64 = 100;

#[derive(Debug, Default)]
struct Tally {
    wins: u32,
    losses: u32,
    timeouts: u32,
    stalls: u32,
}

impl Tally {
    fn rate(&self) -> f64 {
        self.wins as f64 / GAMES as f64
    }
}

fn play(a: BotKind, b: BotKind, bot_frame_skip: i32) -> Tally {
    let mut matches = [0usize, 1].map(|side| {
        Match::new(MatchConfig {
            seats: if side == 0 {
                [Seat::Bot(a), Seat::Bot(b)]
            } else {
                [Seat::Bot(b), Seat::Bot(a)]
            },
            bot_frame_skip,
            ..MatchConfig::default()
        })
    });
    let mut t = Tally::default();
    for seed in 0..GAMES {
        let side = (seed % 2) as usize;
        let m = &mut matches[side];
        m.reset(seed);
        m.play_out();
        match m.game.outcome {
            Outcome::Won(p) if p as usize == side => t.wins += 1,
            Outcome::Won(_) => t.losses += 1,
            Outcome::Timeout => t.timeouts += 1,
            Outcome::Stalled => t.stalls += 1,
            Outcome::Running => unreachable!("play_out runs to the end"),
        }
    }
    println!(
        "{} vs {} (bot_frame_skip {bot_frame_skip}): {t:?}",
        a.name(),
        b.name()
    );
    t
}

/// `hitandrun` beats `simple` when both act every tick (ELF: 78% over 500 games).
#[test]
fn hitandrun_beats_simple() {
    let t = play(BotKind::HitAndRun, BotKind::Simple, 1);
    assert!((0.68..=0.88).contains(&t.rate()), "{t:?}");
}

/// `random` decides every 50 ticks (the learner's frame skip), the bot every 20.
#[test]
fn rule_based_bots_beat_random() {
    let simple = play(BotKind::Simple, BotKind::Random, 20);
    let hitandrun = play(BotKind::HitAndRun, BotKind::Random, 20);
    assert!(simple.rate() >= 0.65, "simple vs random: {simple:?}");
    assert!(
        hitandrun.rate() >= 0.75,
        "hitandrun vs random: {hitandrun:?}"
    );
    assert!(simple.wins > 4 * simple.losses, "{simple:?}");
    assert!(hitandrun.wins > 4 * hitandrun.losses, "{hitandrun:?}");
}

/// Without the cheat the bots only know what they see (and guess the enemy corner): most games
/// are still decided.
#[test]
fn bots_play_without_cheating() {
    let mut m = Match::new(MatchConfig {
        seats: [Seat::Bot(BotKind::HitAndRun), Seat::Bot(BotKind::Simple)],
        cheat: false,
        ..MatchConfig::default()
    });
    let mut decided = 0;
    for seed in 0..10 {
        m.reset(seed);
        m.play_out();
        decided += u32::from(matches!(m.game.outcome, Outcome::Won(_)));
    }
    println!("no cheat: {decided} of 10 decided");
    assert!(decided >= 5, "{decided} of 10");
}
