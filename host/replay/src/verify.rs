//! [`resimulate`]: play a replay again on a fresh pool and require the same game.

use bot_host_sdk::{PoolError, RawPool, event_kind};

use crate::format::{Replay, obs_hash, spec_hash};

/// What a replay that re-simulated exactly ended on.
#[derive(Debug, Clone, PartialEq)]
pub struct Verified {
    pub steps: usize,
    pub winner: Option<i32>,
    pub bridge_return: Vec<f64>,
    pub final_hash: String,
}

/// How a re-simulation parted from its replay (steps count from 1).
#[derive(Debug, thiserror::Error)]
pub enum Mismatch {
    #[error(
        "recorded with {bridge} {recorded}, this plugin is {bridge} {found}: replays play only on the bridge version that wrote them"
    )]
    Version {
        bridge: String,
        recorded: String,
        found: String,
    },
    #[error("recorded with the `{recorded}` bridge, this plugin is `{found}`")]
    Bridge { recorded: String, found: String },
    #[error(
        "the pool's observation and action spec differs from the recorded one (spec hash {found}, the replay says {recorded})"
    )]
    Spec { recorded: String, found: String },
    #[error("the first observation differs (hash {found}, the replay says {recorded})")]
    Start { recorded: String, found: String },
    #[error("step {step}: player slot {player} played {found:?}, the replay says {recorded:?}")]
    Action {
        step: usize,
        player: usize,
        recorded: Vec<i32>,
        found: Vec<i32>,
    },
    #[error("step {step}: the episode ended there, the replay goes on to step {total}")]
    EndedEarly { step: usize, total: usize },
    #[error("the end differs: {what}")]
    End { what: String },
    #[error(transparent)]
    Pool(#[from] PoolError),
    /// What the caller's `on_state` refused (see [`resimulate_with`]).
    #[error("{0}")]
    Observer(String),
}

/// Refuse a replay written by another bridge, or another version of it.
pub fn check_bridge(replay: &Replay, name: &str, version: &str) -> Result<(), Mismatch> {
    if replay.head.bridge != name {
        return Err(Mismatch::Bridge {
            recorded: replay.head.bridge.clone(),
            found: name.to_owned(),
        });
    }
    if replay.head.bridge_version != version {
        return Err(Mismatch::Version {
            bridge: name.to_owned(),
            recorded: replay.head.bridge_version.clone(),
            found: version.to_owned(),
        });
    }
    Ok(())
}

/// Re-simulate `replay` in env 0 of `pool`, a fresh pool created from `replay.config`: reset
/// with its seed, send its host rows step by step, and require every player slot's action,
/// the first and last observations, the bridge's flags, winner and returns to be the recorded
/// ones.
pub fn resimulate<P: RawPool>(pool: &mut P, replay: &Replay) -> Result<Verified, Mismatch> {
    resimulate_with(pool, replay, |_, _| Ok(()))
}

/// [`resimulate`], calling `on_state(t, pool)` at every state the game passes through,
/// once the actions that led there have been checked: `t = 0` after the reset, `t` after step `t` (e.g. to render
/// frames). An error of `on_state` ends the re-simulation with it.
pub fn resimulate_with<P: RawPool>(
    pool: &mut P,
    replay: &Replay,
    mut on_state: impl FnMut(usize, &mut P) -> Result<(), Mismatch>,
) -> Result<Verified, Mismatch> {
    let found = spec_hash(pool.spec());
    if found != replay.head.spec_hash {
        return Err(Mismatch::Spec {
            recorded: replay.head.spec_hash.clone(),
            found,
        });
    }
    pool.reset(&[0], &[replay.head.seed])?;
    let start = obs_hash(pool.spec(), pool.buffers(), 0);
    if start != replay.head.start_hash {
        return Err(Mismatch::Start {
            recorded: replay.head.start_hash.clone(),
            found: start,
        });
    }
    on_state(0, pool)?;
    let (slots, len) = (replay.head.host_slots, replay.head.action_len);
    let mut actions = vec![0i32; pool.action_buffer_len()];
    let mut bridge_return = vec![0.0f64; slots];
    let mut winner = None;
    let total = replay.steps.len();
    for i in 0..total {
        let (sent, played) = replay.step(i);
        actions[..slots * len].copy_from_slice(sent);
        pool.step(&[0], &actions)?;
        let b = pool.buffers();
        for player in 0..replay.head.players {
            let found = b.taken(0, player);
            let recorded = &played[player * len..(player + 1) * len];
            if found != recorded {
                return Err(Mismatch::Action {
                    step: i + 1,
                    player,
                    recorded: recorded.to_vec(),
                    found: found.to_vec(),
                });
            }
        }
        for (s, r) in bridge_return.iter_mut().enumerate() {
            *r += f64::from(b.reward[s]);
        }
        if let Some(e) = b
            .env_events(0)
            .iter()
            .find(|e| e.kind == event_kind::GAME_OVER)
        {
            winner = Some(e.player);
        }
        if b.is_done(0) && i + 1 < total {
            return Err(Mismatch::EndedEarly { step: i + 1, total });
        }
        on_state(i + 1, pool)?;
    }
    let b = pool.buffers();
    let flags = (b.terminated[0] != 0, b.truncated[0] != 0);
    let end = &replay.end;
    let mut differs = Vec::new();
    if total > 0 && flags != (end.terminated, end.truncated) {
        differs.push(format!(
            "terminated/truncated {flags:?}, the replay says {:?}",
            (end.terminated, end.truncated)
        ));
    }
    if winner != end.winner {
        differs.push(format!(
            "winner {winner:?}, the replay says {:?}",
            end.winner
        ));
    }
    if bridge_return != end.bridge_return {
        differs.push(format!(
            "bridge returns {bridge_return:?}, the replay says {:?}",
            end.bridge_return
        ));
    }
    let final_hash = obs_hash(pool.spec(), b, 0);
    if final_hash != end.final_hash {
        differs.push(format!(
            "final observation hash {final_hash}, the replay says {}",
            end.final_hash
        ));
    }
    if !differs.is_empty() {
        return Err(Mismatch::End {
            what: differs.join("; "),
        });
    }
    Ok(Verified {
        steps: total,
        winner,
        bridge_return,
        final_hash,
    })
}
