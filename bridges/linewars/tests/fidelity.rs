//! Fidelity against the 2017 Python original: our expert against a random player, with the
//! 2017 rules and every 2017 quirk on (`compat_2017`), 30x11, 6000-tick limit, one random
//! decision per environment step (10 ticks, the original's agent cadence), 100 games with the
//! expert as player 1 and 100 as player 2. Seeded and deterministic; fast in release.
//!
//! The project lead measured the Python original on this machine: expert wins 80/100 as
//! player 1 and 65/100 as player 2. The original's random player (`rl/rnd/Main.py`) draws
//! `randint(0, 12)`: uniform over all 13 actions, legal or not, so that is what reproduces it:
//! ours wins 71 and 67 (74.1 % and 68.0 % over 1000 games each), inside the +-10 band.
//!
//! Against the host's `random` agent (uniform over the *legal* actions) the expert wins only
//! 37 and 36 (34.2 % and 32.4 % over 1000 games): a random player that never wastes an order
//! sends about twice as many units. The original has no mask, so that figure has no
//! counterpart there; the band is asserted for the faithful (unmasked) random player only, and
//! the masked figures are guarded as a regression range.

mod common;
use common::{HostPolicy, play, wins};

fn config(expert_first: bool) -> String {
    let players = if expert_first {
        r#"["expert", "host"]"#
    } else {
        r#"["host", "expert"]"#
    };
    format!(
        r#"{{"players": {players}, "options": {{"rules": "2017", "compat_2017": true, "map": "30x11", "tick_limit": 6000}}}}"#
    )
}

/// Expert wins as player 1 and as player 2 over `seeds`.
fn expert_wins(seeds: &[u64], policy: HostPolicy) -> (usize, usize) {
    let as_p1 = play(&config(true), seeds, policy);
    let as_p2 = play(&config(false), seeds, policy);
    (wins(&as_p1, 0), wins(&as_p2, 1))
}

#[test]
fn expert_vs_the_originals_random_player_matches_the_2017_figures() {
    let seeds: Vec<u64> = (0..100).collect();
    let (p1, p2) = expert_wins(&seeds, HostPolicy::UnmaskedRandom);
    assert!(
        (70..=90).contains(&p1),
        "expert as player 1 won {p1}/100 (original: 80)"
    );
    assert!(
        (55..=75).contains(&p2),
        "expert as player 2 won {p2}/100 (original: 65)"
    );
}

#[test]
fn expert_vs_the_hosts_masked_random_agent() {
    let seeds: Vec<u64> = (0..100).collect();
    let (m1, m2) = expert_wins(&seeds, HostPolicy::MaskedRandom);
    let (u1, u2) = expert_wins(&seeds, HostPolicy::UnmaskedRandom);
    // Measured 37 and 36; a regression range, not a fidelity claim (see the file comment).
    assert!(
        (25..=50).contains(&m1),
        "expert as player 1 won {m1}/100 against masked random"
    );
    assert!(
        (25..=50).contains(&m2),
        "expert as player 2 won {m2}/100 against masked random"
    );
    assert!(
        m1 < u1 && m2 < u2,
        "a masked random player is the stronger one"
    );
}

/// The same measurement over 1000 games per seat (`--ignored`, about a minute in release).
#[test]
#[ignore = "about a minute in release; run with --release --ignored"]
fn expert_vs_random_over_1000_games() {
    let seeds: Vec<u64> = (1000..2000).collect();
    let (u1, u2) = expert_wins(&seeds, HostPolicy::UnmaskedRandom);
    let (m1, m2) = expert_wins(&seeds, HostPolicy::MaskedRandom);
    eprintln!("unmasked: expert {u1}/1000 as P1, {u2}/1000 as P2");
    eprintln!("masked:   expert {m1}/1000 as P1, {m2}/1000 as P2");
    assert!((700..=900).contains(&u1) && (550..=750).contains(&u2));
    assert!(m1 < u1 && m2 < u2);
}
