//! Win rates of the built-in players over fixed seeds (docs/games.md §3.5): 100 games per pairing,
//! seeds 0..100, the two sides swapped every other game (a few seconds: the workspace builds
//! this crate optimised in the test profile too). Each test prints its tally; the README
//! reports the figures.
//!
//! The reference is ELF's own engine, measured with `peer/` (`measure.sh`, 2 500 games per
//! pairing, seeds 1..=2500, the ELF version whose resource fields give no sight):
//! `hitandrun` beats `simple` in 80.4% (both every tick), `simple` beats a uniform random
//! player in 82.1% and `hitandrun` beats it in 79.1% (bots every 20 ticks, random every 50).
//! This engine plays the same games tick for tick under ELF's rules (`lockstep.rs`; ELF's
//! integer range test is the `int_range_check` option), so over 100 games its rates must lie
//! within 10 points of those (2.5 standard errors).
//!
//! The issue also asks for `hitandrun` vs `simple` in 68–88% and both bots over 80% against
//! `random`. ELF's own `hitandrun` does not reach 80% against a uniform random player, so that
//! last point is not asserted; the README and the notes give the figures.

use elf::bots::BotKind;
use elf::game::{Outcome, Rules};
use elf::matchup::{MaskKind, Match, MatchConfig, Seat, Tally, series};

/// Games per pairing: 100, or `ELF_GAMES` (e.g. 500 for the README's longer figures).
fn games() -> u64 {
    std::env::var("ELF_GAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or(100)
}

fn play(a: BotKind, b: BotKind, bot_frame_skip: i32, mask: MaskKind) -> Tally {
    play_by(a, b, bot_frame_skip, mask, Rules::default())
}

fn play_by(a: BotKind, b: BotKind, bot_frame_skip: i32, mask: MaskKind, rules: Rules) -> Tally {
    let int = rules.int_range_check;
    let cfg = MatchConfig {
        bot_frame_skip,
        mask,
        rules,
        ..MatchConfig::default()
    };
    let t = series(a, b, &cfg, games());
    println!(
        "{} vs {} (bot_frame_skip {bot_frame_skip}, mask {mask:?}, int_range_check {int}): \
         {:.0}% won, {t:?}",
        a.name(),
        b.name(),
        100.0 * t.rate()
    );
    t
}

/// ELF's rates (see the module doc).
const ELF_HITANDRUN_VS_SIMPLE: f64 = 0.804;
const ELF_SIMPLE_VS_UNIFORM: f64 = 0.821;
const ELF_HITANDRUN_VS_UNIFORM: f64 = 0.791;
/// `rangerush`'s long-run rates (see [`rangerush_beats_every_other_bot`]).
const RANGERUSH_VS_RANDOM: f64 = 0.864;
const RANGERUSH_VS_HITANDRUN: f64 = 0.597;
const RANGERUSH_VS_SIMPLE: f64 = 0.871;
/// Allowed distance from a long-run rate over 100 games.
const BAND: f64 = 0.10;

/// `t`'s rate lies within [`BAND`] of the long-run `reference`.
fn near(t: &Tally, reference: f64) {
    assert!(
        (t.rate() - reference).abs() <= BAND,
        "{:.2} won, long-run {reference:.3}: {t:?}",
        t.rate()
    );
}

/// `hitandrun` beats `simple` when both act every tick, in the band.
#[test]
fn hitandrun_beats_simple() {
    let t = play(BotKind::HitAndRun, BotKind::Simple, 1, MaskKind::Effective);
    assert!((0.68..=0.88).contains(&t.rate()), "{t:?}");
}

/// With ELF's rules exactly (its integer range test, `int_range_check`) and `random` uniform
/// over ELF's nine actions (`mask = all`, as an untrained ELF policy and `elf-peer`'s random
/// player are), the three rates are ELF's.
#[test]
fn rates_are_elfs() {
    let elf = |a, b, bot_frame_skip| {
        let rules = Rules {
            int_range_check: true,
            ..Rules::default()
        };
        play_by(a, b, bot_frame_skip, MaskKind::All, rules)
    };
    let t = elf(BotKind::HitAndRun, BotKind::Simple, 1);
    near(&t, ELF_HITANDRUN_VS_SIMPLE);
    let t = elf(BotKind::Simple, BotKind::Random, 20);
    near(&t, ELF_SIMPLE_VS_UNIFORM);
    let t = elf(BotKind::HitAndRun, BotKind::Random, 20);
    near(&t, ELF_HITANDRUN_VS_UNIFORM);
}

/// With the default rules (the real distance in the range test) and uniform `random`: about
/// 2 points below ELF for both bots (79.9% and 77.6% over 2 500 games).
#[test]
fn rule_based_bots_beat_uniform_random() {
    bots_beat_random(MaskKind::All, 0.776, 0.799);
}

/// The default `random` draws from the "effective" mask (a bot-host addition, so ELF has no
/// figure for it). Over 2 500 games (`ELF_GAMES=2500`) it loses 81.2% to `hitandrun` and
/// 77.8% to `simple`; 100 games must stay within 10 points of that.
#[test]
fn rule_based_bots_beat_random() {
    bots_beat_random(MaskKind::Effective, 0.812, 0.778);
}

/// Both bots (every 20 ticks) against `random` drawing from `mask`, each near its long-run
/// rate.
fn bots_beat_random(mask: MaskKind, hitandrun_rate: f64, simple_rate: f64) {
    near(
        &play(BotKind::HitAndRun, BotKind::Random, 20, mask),
        hitandrun_rate,
    );
    near(
        &play(BotKind::Simple, BotKind::Random, 20, mask),
        simple_rate,
    );
}

/// `rangerush` (a bot-host addition, the `best`) is stronger than ELF's two bots: it beats
/// `random`, `hitandrun` and `simple` (every 20 ticks, default rules and mask), each near its
/// long-run rate over 2 500 games (`ELF_GAMES=2500`).
#[test]
fn rangerush_beats_every_other_bot() {
    for (opponent, rate) in [
        (BotKind::Random, RANGERUSH_VS_RANDOM),
        (BotKind::HitAndRun, RANGERUSH_VS_HITANDRUN),
        (BotKind::Simple, RANGERUSH_VS_SIMPLE),
    ] {
        let t = play(BotKind::RangeRush, opponent, 20, MaskKind::Effective);
        near(&t, rate);
        assert!(t.rate() > 0.5, "{t:?}");
    }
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
