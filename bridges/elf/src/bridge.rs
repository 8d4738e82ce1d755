//! The `Bridge` adapter: options and players in, one [`Match`] per environment, rows out.
//!
//! Default line-up (no `players`): `["host", "simple"]`, a learner against `AI_SIMPLE` as in
//! ELF's training. An env step is one decision per host slot, then `frame_skip` ticks.
//! Reward is +1 / -1 at a win / loss (ELF's `last_r`) from each host slot's view, else 0.
//! A host slot with a stand-in bot (`stand_ins`) that delegates a step is played for that step
//! by the bot, at the bot's own decision interval, as if the seat were the bot's. Every step
//! reports what each bot played in `taken` ([`Match::played`]).

use bot_host_sdk::{
    ACTION_DELEGATE, ActionLayout, ActionSpec, Bridge, BridgeError, Config, Describe, Driver,
    Dtype, EnvOut, EnvSpec, Event, Planes, PlanesSpec, PlayerSlot, RenderSpec, VectorSpec,
    event_kind,
};

use crate::actions::{ACTION_NAMES, NUM_ACTIONS};
use crate::bots::{BOT_NAMES, BotKind};
use crate::game::{EventKind, NUM_PLAYERS, Outcome};
use crate::mapgen::GEN_SIZE;
use crate::matchup::{MapSource, Match, MatchConfig, Seat};
use crate::observation::{self, PLANE_HIGH, PlaneScratch, VECTOR_HIGH, VECTOR_NAMES};
use crate::options::{CostKind, ElfOptions, OPTIONS};
use crate::render;

/// Events one env step can report; extra ones are counted, not stored.
pub const MAX_EVENTS_PER_STEP: usize = 256;

#[derive(Debug, Clone)]
struct EnvState {
    m: Match,
    lost_units: [u32; NUM_PLAYERS],
    lost_hp: [i64; NUM_PLAYERS],
    masks: [[u8; NUM_ACTIONS]; NUM_PLAYERS],
    scratch: PlaneScratch,
}

#[derive(Debug, Clone, Default)]
struct Stats {
    episodes: u64,
    wins: [u64; NUM_PLAYERS],
    timeouts: u64,
    stalls: u64,
    ticks: u64,
}

/// ELF Mini-RTS pool.
#[derive(Debug)]
pub struct ElfBridge {
    spec: EnvSpec,
    opts: ElfOptions,
    host_players: Vec<u8>,
    /// Per seat: the bot of a host seat's stand-in (`stand_ins`), if the config names one.
    stand_ins: [Option<BotKind>; NUM_PLAYERS],
    /// Per seat: driven by one of the bridge's bots (its `taken` comes from the bridge).
    bot_seats: [bool; NUM_PLAYERS],
    envs: Vec<EnvState>,
    stats: Stats,
}

fn seats(config: &Config) -> Result<[Seat; NUM_PLAYERS], BridgeError> {
    let drivers = config
        .players
        .clone()
        .unwrap_or_else(|| vec![Driver::Host, Driver::Bridge("simple".into())]);
    if drivers.len() != NUM_PLAYERS {
        return Err(BridgeError(format!(
            "players: Mini-RTS has {NUM_PLAYERS} player slots, {} given",
            drivers.len()
        )));
    }
    let mut out = [Seat::Host; NUM_PLAYERS];
    for (i, d) in drivers.iter().enumerate() {
        out[i] = match d {
            Driver::Host => Seat::Host,
            Driver::Bridge(name) => Seat::Bot(BotKind::from_name(name).ok_or_else(|| {
                BridgeError(format!(
                    "players[{i}]: unknown bot `{name}` (valid: host, {})",
                    BOT_NAMES.join(", ")
                ))
            })?),
            Driver::External => {
                return Err(BridgeError(format!(
                    "players[{i}]: `external` is not supported by elf (valid: host, {})",
                    BOT_NAMES.join(", ")
                )));
            }
        };
    }
    Ok(out)
}

impl ElfBridge {
    fn write_obs(&mut self, env: usize, out: &mut EnvOut<'_>) {
        let opts = &self.opts;
        let e = &mut self.envs[env];
        for (slot, &p) in self.host_players.iter().enumerate() {
            e.m.mask(p, &mut e.masks[p as usize]);
            let mut row = out.slot(slot);
            if let Planes::F32(planes) = &mut row.planes {
                observation::write_planes(
                    &e.m.game,
                    p,
                    opts.fow,
                    opts.features,
                    &mut e.scratch,
                    planes,
                );
            }
            observation::write_vector(&e.m.game, p, opts.fow, row.vector);
            row.mask.copy_from_slice(&e.masks[p as usize]);
        }
    }
}

fn event(kind: u32, player: i32, unit: i32, x: i32, y: i32, value: f32) -> Event {
    Event {
        kind,
        player,
        unit,
        x,
        y,
        value,
    }
}

impl Bridge for ElfBridge {
    fn describe() -> Describe {
        Describe {
            name: "elf".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description:
                "ELF Mini-RTS (native): 20x20 real-time strategy with ELF's nine strategic \
                          actions and its AI_SIMPLE / AI_HIT_AND_RUN opponents"
                    .into(),
            bots: BOT_NAMES.iter().map(|s| s.to_string()).collect(),
            best: "rangerush".into(),
            maps: vec!["generated".into()],
            options: bot_host_sdk::options::describe(OPTIONS),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let opts = ElfOptions::from_config(config)?;
        let seats = seats(config)?;
        let host_players: Vec<u8> = (0..NUM_PLAYERS as u8)
            .filter(|&p| seats[p as usize] == Seat::Host)
            .collect();
        let cfg = MatchConfig {
            seats,
            frame_skip: opts.frame_skip,
            bot_frame_skip: opts.bot_frame_skip,
            cheat: opts.cheat,
            rules: opts.rules.clone(),
            map: opts.map.clone(),
            mask: opts.mask,
            backup: opts.backup,
        };
        let (w, h) = match &opts.map {
            MapSource::Generated { .. } => (GEN_SIZE as usize, GEN_SIZE as usize),
            MapSource::Fixed(s) => (s.width as usize, s.height as usize),
        };
        let proto = EnvState {
            m: Match::new(cfg),
            lost_units: [0; NUM_PLAYERS],
            lost_hp: [0; NUM_PLAYERS],
            masks: [[0; NUM_ACTIONS]; NUM_PLAYERS],
            scratch: PlaneScratch::default(),
        };
        let names = opts.features.names();
        let spec = EnvSpec {
            name: "elf".into(),
            players: seats
                .iter()
                .enumerate()
                .map(|(i, s)| PlayerSlot {
                    name: format!("player{i}"),
                    driver: match s {
                        Seat::Host => Driver::Host,
                        Seat::Bot(k) => Driver::Bridge(k.name().into()),
                    },
                })
                .collect(),
            planes: PlanesSpec {
                channels: names.len(),
                height: h,
                width: w,
                dtype: Dtype::F32,
                low: 0.0,
                high: PLANE_HIGH,
                names,
            },
            vector: VectorSpec {
                names: VECTOR_NAMES.iter().map(|s| s.to_string()).collect(),
                low: vec![0.0; VECTOR_NAMES.len()],
                high: VECTOR_HIGH.to_vec(),
            },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![NUM_ACTIONS as u32],
                cells: 1,
                names: vec![ACTION_NAMES.iter().map(|s| s.to_string()).collect()],
            },
            max_events_per_step: MAX_EVENTS_PER_STEP,
            max_episode_steps: Some(
                (opts.rules.max_tick as u64 + 1).div_ceil(opts.frame_skip as u64),
            ),
            render: Some(RenderSpec {
                width: w * render::CELL_PX,
                height: h * render::CELL_PX,
            }),
        };
        let mut stand_ins = [None; NUM_PLAYERS];
        for (p, s) in stand_ins.iter_mut().enumerate() {
            if let Some(name) = config.stand_in(p) {
                *s = Some(BotKind::from_name(name).ok_or_else(|| {
                    BridgeError(format!(
                        "stand_ins[{p}]: unknown bot `{name}` (valid: {})",
                        BOT_NAMES.join(", ")
                    ))
                })?);
            }
        }
        Ok(ElfBridge {
            spec,
            opts,
            host_players,
            stand_ins,
            bot_seats: seats.map(|s| s != Seat::Host),
            envs: vec![proto; num_envs],
            stats: Stats::default(),
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        let e = self
            .envs
            .get_mut(env)
            .ok_or_else(|| BridgeError(format!("env {env} out of range")))?;
        e.m.reset(seed);
        e.lost_units = [0; NUM_PLAYERS];
        e.lost_hp = [0; NUM_PLAYERS];
        self.write_obs(env, out);
        Ok(())
    }

    fn step(
        &mut self,
        env: usize,
        actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError> {
        let e = self
            .envs
            .get_mut(env)
            .ok_or_else(|| BridgeError(format!("env {env} out of range")))?;
        let mut chosen = [0usize; NUM_PLAYERS];
        let mut delegated = [None; NUM_PLAYERS];
        for (slot, &p) in self.host_players.iter().enumerate() {
            let a = actions.get(slot).copied().unwrap_or(0);
            if a == ACTION_DELEGATE {
                // The SDK lets only slots with a stand-in delegate.
                delegated[p as usize] = self.stand_ins[p as usize];
                continue;
            }
            let a = a.clamp(0, NUM_ACTIONS as i32 - 1) as usize;
            chosen[p as usize] = a;
            if e.masks[p as usize][a] == 0 {
                out.events.push(event(
                    event_kind::ACTION_FAILED,
                    p as i32,
                    -1,
                    -1,
                    -1,
                    a as f32,
                ));
            }
        }
        e.m.game.events.clear();
        let ticks = e.m.step_with(chosen, delegated);
        self.stats.ticks += ticks as u64;
        for (p, d) in delegated.iter().enumerate() {
            if self.bot_seats[p] || d.is_some() {
                out.taken(p)[0] = e.m.played[p] as i32;
            }
        }
        for ev in &e.m.game.events {
            let kind = match ev.kind {
                EventKind::UnitCreated => event_kind::UNIT_CREATED,
                EventKind::UnitDied => event_kind::UNIT_DIED,
                EventKind::Damage => event_kind::DAMAGE,
                EventKind::ResourceGathered => event_kind::RESOURCE_GATHERED,
                EventKind::BuildingDone => event_kind::BUILDING_DONE,
            };
            out.events.push(event(
                kind,
                ev.player as i32,
                ev.unit as i32,
                ev.x,
                ev.y,
                ev.value,
            ));
        }
        let outcome = e.m.game.outcome;
        for (slot, &p) in self.host_players.iter().enumerate() {
            let ps = &e.m.game.players[p as usize];
            let cost = match self.opts.cost {
                CostKind::UnitsLost => (ps.units_lost - e.lost_units[p as usize]) as f32,
                CostKind::HpLost => (ps.hp_lost - e.lost_hp[p as usize]) as f32 / 100.0,
                CostKind::None => 0.0,
            };
            e.lost_units[p as usize] = ps.units_lost;
            e.lost_hp[p as usize] = ps.hp_lost;
            let reward = match outcome {
                Outcome::Won(w) if w == p => 1.0,
                Outcome::Won(_) => -1.0,
                _ => 0.0,
            };
            let row = out.slot(slot);
            *row.reward = reward;
            *row.cost = cost;
        }
        if outcome != Outcome::Running {
            self.stats.episodes += 1;
            let winner = match outcome {
                Outcome::Won(w) => {
                    self.stats.wins[w as usize] += 1;
                    out.set_terminated(true);
                    w as i32
                }
                Outcome::Timeout => {
                    self.stats.timeouts += 1;
                    out.set_truncated(true);
                    -1
                }
                _ => {
                    self.stats.stalls += 1;
                    out.set_truncated(true);
                    -1
                }
            };
            out.events.push(event(
                event_kind::GAME_OVER,
                winner,
                -1,
                -1,
                -1,
                e.m.game.tick as f32,
            ));
        }
        self.write_obs(env, out);
        Ok(())
    }

    fn info(&self) -> serde_json::Value {
        serde_json::json!({
            "episodes_finished": self.stats.episodes,
            "wins_by_player": self.stats.wins,
            "timeouts": self.stats.timeouts,
            "stalls": self.stats.stalls,
            "ticks": self.stats.ticks,
            "frame_skip": self.opts.frame_skip,
            "bot_frame_skip": self.opts.bot_frame_skip,
            "map": self.opts.map_name,
        })
    }

    fn render(&self, env: usize, rgb: &mut [u8]) -> Result<(), BridgeError> {
        let e = self
            .envs
            .get(env)
            .ok_or_else(|| BridgeError(format!("env {env} out of range")))?;
        render::draw(&e.m.game, rgb).map_err(BridgeError)
    }
}
