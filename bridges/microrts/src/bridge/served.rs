//! Serve mode's side of the bridge: waiting for the engine's next `getAction`, and turning
//! `gameOver` and closed connections into the end of an episode.

use bot_host_sdk::{EnvOut, Event, event_kind};

use super::MicroRts;
use crate::serve::FromEngine;

impl MicroRts {
    /// Block until the engine asks for an action (Ok(true)) or the game ends (Ok(false)).
    pub(super) fn serve_wait(&mut self, e: usize, out: &mut EnvOut<'_>, in_game: bool) -> bool {
        loop {
            let Some(server) = self.server.as_ref() else {
                return false;
            };
            let msg = match server.from_engine.recv() {
                Ok(m) => m,
                Err(_) => return false,
            };
            match msg {
                FromEngine::GetAction { seq, player, state } => {
                    let (w, h) = (state.width as usize, state.height as usize);
                    let fits = w == self.spec.planes.width && h == self.spec.planes.height;
                    if !fits && !in_game && !self.host_slots.is_empty() {
                        self.size_mismatches += 1;
                    }
                    let env = &mut self.envs[e];
                    let env_cells = (env.gs.width * env.gs.height) as usize;
                    env.gs = *state;
                    if env_cells != w * h {
                        for b in env.bots.iter_mut().flatten() {
                            b.paths = crate::bots::path::PathFinder::new(w * h);
                        }
                    }
                    env.seq = seq;
                    env.me = player;
                    return true;
                }
                FromEngine::GameOver(w) => {
                    if !in_game {
                        continue;
                    }
                    let me = self.envs[e].me;
                    let slot = match w {
                        -1 => -1,
                        w if w == me => 0,
                        _ => 1,
                    };
                    out.events.push(Event {
                        kind: event_kind::GAME_OVER,
                        player: slot,
                        unit: -1,
                        x: -1,
                        y: -1,
                        value: 0.0,
                    });
                    out.set_terminated(true);
                    for (row, &s) in self.host_slots.iter().enumerate() {
                        *out.slot(row).reward = match slot {
                            -1 => 0.0,
                            x if x == s as i32 => 1.0,
                            _ => -1.0,
                        };
                    }
                    self.envs[e].done = true;
                    return false;
                }
                FromEngine::Disconnected => {
                    if !in_game {
                        continue;
                    }
                    if let Some(s) = self.server.as_ref()
                        && let Ok(mut st) = s.stats.lock()
                    {
                        st.log("engine disconnected mid-game; episode truncated".into());
                    }
                    out.set_truncated(true);
                    self.envs[e].done = true;
                    return false;
                }
            }
        }
    }
}
