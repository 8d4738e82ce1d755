//! Native mode's side of the bridge: every non-external slot's orders for a cycle (GridNet
//! decode or a built-in bot), issuing both players' orders, one engine cycle, and its events,
//! costs, rewards and trace line.

use std::io::Write;

use bot_host_sdk::{Driver, EnvOut, Event, event_kind};

use super::{Env, MicroRts};
use crate::observation::{self, CELL_LOGITS, NVEC};
use crate::options::CostKind;
use crate::state::EngineEvent;

impl MicroRts {
    pub(super) fn write_trace(env: &mut Env) {
        if let Some(t) = env.trace.as_mut() {
            env.line.clear();
            crate::json::write_state(&env.gs, &mut env.line);
            env.line.push('\n');
            let _ = t.write_all(env.line.as_bytes());
        }
    }

    /// Orders of every non-external slot for this cycle, into `env.orders`: a host slot's
    /// decoded row, or its stand-in bot's orders when it delegated; a bot slot's bot's orders.
    pub(super) fn decide(&mut self, e: usize, actions: &[i32]) {
        let per_row = self.spec.action.len();
        let mut row = 0;
        for slot in 0..self.drivers.len() {
            let player = self.player_of(&self.envs[e], slot);
            let env = &mut self.envs[e];
            match &self.drivers[slot] {
                Driver::Host if env.delegated[slot] => {
                    row += 1;
                    if let Some(bot) = env.bots[slot].as_mut() {
                        bot.act(&env.gs, player, &mut env.orders[slot]);
                    }
                }
                Driver::Host => {
                    let a = &actions[row * per_row..(row + 1) * per_row];
                    row += 1;
                    let pa = &mut env.orders[slot];
                    if env.gs.width as usize * env.gs.height as usize == self.spec.action.cells {
                        observation::decode(&env.gs, player, a, pa);
                    } else {
                        pa.clear();
                        env.gs.fill_with_nones(pa, player, 1);
                    }
                }
                Driver::Bridge(_) => {
                    if let Some(bot) = env.bots[slot].as_mut() {
                        bot.act(&env.gs, player, &mut env.orders[slot]);
                    }
                }
                Driver::External => env.orders[slot].clear(),
            }
        }
    }

    /// One step in native mode: one cycle with the host's `actions`, then, with `skip_busy`,
    /// more cycles with host orders of NONE (the bots still decide) until a host unit can be
    /// given something else or the game ends. Events and costs add up over the cycles. A
    /// line-up without host slots (bots only) keeps one cycle per step.
    ///
    /// A delegating host slot's stand-in plays every cycle of the step, as in its own slot;
    /// `taken` reports the orders of the step's first cycle, the one the host's row is for.
    pub(super) fn native_step(&mut self, e: usize, actions: &[i32], out: &mut EnvOut<'_>) {
        self.native_cycle(e, actions, out, true);
        if !self.opts.skip_busy || self.host_slots.is_empty() {
            return;
        }
        let none = std::mem::take(&mut self.none_actions);
        while !self.envs[e].done && !self.host_has_choice(e) {
            self.native_cycle(e, &none, out, false);
        }
        self.none_actions = none;
    }

    /// Write into `taken` the GridNet row of the orders `decide` gave every slot played by a
    /// bot (a bot slot, or a host slot that delegated). A served game whose map size differs
    /// from the spec's has no host encoding on the spec's grid: its row says NONE everywhere,
    /// as a host agent's row is ignored there.
    pub(super) fn report_taken(&self, e: usize, out: &mut EnvOut<'_>) {
        let env = &self.envs[e];
        let fits = env.gs.width as usize * env.gs.height as usize == self.spec.action.cells;
        for slot in 0..self.drivers.len() {
            let by_bot = matches!(self.drivers[slot], Driver::Bridge(_)) || env.delegated[slot];
            if !by_bot {
                continue;
            }
            let row = out.taken(slot);
            if fits {
                observation::encode(&env.gs, &env.orders[slot], row);
            } else {
                row.fill(0);
            }
        }
    }

    /// Whether a host slot's mask allows some cell more than NONE now.
    fn host_has_choice(&mut self, e: usize) -> bool {
        let mut mask = std::mem::take(&mut self.mask_scratch);
        let choice = self.host_slots.iter().any(|&slot| {
            let player = self.player_of(&self.envs[e], slot);
            observation::write_mask(&self.envs[e].gs, player, &mut mask);
            mask.chunks_exact(CELL_LOGITS)
                .any(|cell| cell[1..NVEC[0] as usize].contains(&1))
        });
        self.mask_scratch = mask;
        choice
    }

    /// One engine cycle with the orders of `decide`, its events, costs and rewards.
    /// `report`: write what the bots decided into `taken` (the step's first cycle).
    fn native_cycle(&mut self, e: usize, actions: &[i32], out: &mut EnvOut<'_>, report: bool) {
        self.decide(e, actions);
        if report {
            self.report_taken(e, out);
        }
        let slots = &self.host_slots;
        let cost_kind = self.opts.cost;
        let max_cycles = self.opts.max_cycles;
        let env = &mut self.envs[e];
        for p in 0..2 {
            let pa = std::mem::take(&mut env.orders[p]);
            env.gs.issue_safe(&pa);
            env.orders[p] = pa;
        }
        let over = env.gs.cycle();
        for ev in &env.gs.events {
            let (kind, player, unit, value) = match *ev {
                EngineEvent::Created { player, type_id } => {
                    let k = if type_id == crate::units::BASE || type_id == crate::units::BARRACKS {
                        event_kind::BUILDING_DONE
                    } else {
                        event_kind::UNIT_CREATED
                    };
                    (k, player, type_id as i32, 1.0)
                }
                EngineEvent::Died { player, type_id } => {
                    (event_kind::UNIT_DIED, player, type_id as i32, 1.0)
                }
                EngineEvent::Damage { victim, amount, .. } => {
                    (event_kind::DAMAGE, victim, -1, amount as f32)
                }
                EngineEvent::Gathered { player, amount } => {
                    (event_kind::RESOURCE_GATHERED, player, -1, amount as f32)
                }
                EngineEvent::Harvested { player, amount } => {
                    (super::RESOURCE_HARVESTED, player, -1, amount as f32)
                }
            };
            out.events.push(Event {
                kind,
                player,
                unit,
                x: -1,
                y: -1,
                value,
            });
            for (row, &slot) in slots.iter().enumerate() {
                let mine = player == slot as i32;
                let c = match (cost_kind, ev) {
                    (CostKind::UnitLost, EngineEvent::Died { .. }) if mine => 1.0,
                    (CostKind::HpLost, EngineEvent::Damage { .. }) if mine => value,
                    _ => 0.0,
                };
                *out.slot(row).cost += c;
            }
        }
        let timeout = env.gs.time >= max_cycles;
        if over || timeout {
            let w = env.gs.winner();
            env.done = true;
            out.set_terminated(true);
            out.events.push(Event {
                kind: event_kind::GAME_OVER,
                player: w,
                unit: -1,
                x: -1,
                y: -1,
                value: 0.0,
            });
            for (row, &slot) in slots.iter().enumerate() {
                *out.slot(row).reward = match w {
                    -1 => 0.0,
                    w if w == slot as i32 => 1.0,
                    _ => -1.0,
                };
            }
            if let Some(t) = env.trace.as_mut() {
                let _ = t.flush();
            }
        } else {
            Self::write_trace(env);
        }
    }
}
