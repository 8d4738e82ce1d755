//! Diagnostic: `simple` vs `random` (default mask, bot every 20 ticks, random every 50, seeds
//! 0..N, sides alternating as in `tests/winrates.rs`) under the default rules, ELF's integer
//! range test (`int_range_check`) and with the stall rule off (`stall_limit = 0`).
//! `cargo run --release -p elf --example rule_variants -- [N]` (N defaults to 100).
use elf::bots::BotKind;
use elf::game::{Outcome, Rules};
use elf::matchup::{Match, MatchConfig, Seat};

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    for (name, rules) in [
        ("default", Rules::default()),
        (
            "int_range",
            Rules {
                int_range_check: true,
                ..Rules::default()
            },
        ),
        (
            "no_stall",
            Rules {
                stall_limit: 0.0,
                ..Rules::default()
            },
        ),
    ] {
        let mut t = [0; 4];
        for seed in 0..n {
            let side = (seed % 2) as usize;
            let mut m = Match::new(MatchConfig {
                seats: if side == 0 {
                    [Seat::Bot(BotKind::Simple), Seat::Bot(BotKind::Random)]
                } else {
                    [Seat::Bot(BotKind::Random), Seat::Bot(BotKind::Simple)]
                },
                rules: rules.clone(),
                ..MatchConfig::default()
            });
            m.reset(seed);
            m.play_out();
            match m.game.outcome {
                Outcome::Won(p) if p as usize == side => t[0] += 1,
                Outcome::Won(_) => t[1] += 1,
                Outcome::Timeout => t[2] += 1,
                _ => t[3] += 1,
            }
        }
        println!(
            "{name}: won {} lost {} timeout {} stalled {}",
            t[0], t[1], t[2], t[3]
        );
    }
}
