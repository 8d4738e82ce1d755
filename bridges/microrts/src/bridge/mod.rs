//! The `Bridge` adapter: a thin layer over the engine (`state`), the bots and the socket
//! server. Native mode steps `GameState` one cycle per step (with `skip_busy`, on to the next
//! cycle in which a host unit can be ordered); serve mode (option `serve`)
//! plays one game at a time inside the real engine (`served.rs`).
//!
//! A host slot with a stand-in bot (`stand_ins`) whose action row starts with
//! `ACTION_DELEGATE` is played by that bot for the whole step, as the bot would play the slot.
//! Every step reports, in `taken`, the GridNet row of what each bot played
//! ([`observation::encode`]); the `external` slot (the Java engine) stays unknown.

mod native;
mod served;

use bot_host_sdk::rng::mix_seed;
use bot_host_sdk::{
    ACTION_DELEGATE, ActionLayout, ActionSpec, Bridge, BridgeError, Config, Describe, Driver,
    Dtype, EnvOut, EnvSpec, Planes, PlanesSpec, PlayerSlot, VectorSpec,
};

use crate::actions::PlayerAction;
use crate::bots::{BEST, BOT_NAMES, Bot, BotKind};
use crate::map::{BUILTIN, Map};
use crate::observation::{self, CELL_LOGITS, CHANNELS, NVEC};
use crate::options::Options;
use crate::serve::Server;
use crate::state::GameState;

/// Event kind of a harvest (`HARVEST` done: resources picked up, `value` = amount); the
/// return to a base is `RESOURCE_GATHERED`.
pub const RESOURCE_HARVESTED: u32 = bot_host_sdk::event_kind::EVENT_BRIDGE_DEFINED;

/// One game: its state, the bots of bridge-driven slots and the reusable order buffers.
#[derive(Debug)]
struct Env {
    gs: GameState,
    bots: [Option<Bot>; 2],
    orders: [PlayerAction; 2],
    /// Per slot: a host slot that delegated this step to its stand-in bot (in `bots`).
    delegated: [bool; 2],
    done: bool,
    trace: Option<std::io::BufWriter<std::fs::File>>,
    line: String,
    /// Serve mode: the pending `getAction` seq and the player we play.
    seq: u64,
    me: i32,
}

/// The microRTS bridge.
#[derive(Debug)]
pub struct MicroRts {
    spec: EnvSpec,
    opts: Options,
    map: Map,
    drivers: Vec<Driver>,
    /// Game-order slots driven by the host, in buffer-row order.
    host_slots: Vec<usize>,
    envs: Vec<Env>,
    server: Option<Server>,
    /// Serve games whose map size differs from the spec's (played with the fallback).
    size_mismatches: u64,
    /// `skip_busy`: the all-NONE host actions of the extra cycles, and a mask buffer.
    none_actions: Vec<i32>,
    mask_scratch: Vec<u8>,
}

/// Value names of every GridNet component.
fn action_names() -> Vec<Vec<String>> {
    let dirs = || ["up", "right", "down", "left"].map(String::from).to_vec();
    let attack = (0..49)
        .map(|i| format!("dx{:+}dy{:+}", i % 7 - 3, i / 7 - 3))
        .collect();
    vec![
        ["none", "move", "harvest", "return", "produce", "attack"]
            .map(String::from)
            .to_vec(),
        dirs(),
        dirs(),
        dirs(),
        dirs(),
        crate::units::TYPE_NAMES.map(String::from).to_vec(),
        attack,
    ]
}

fn describe_maps() -> Vec<String> {
    BUILTIN.iter().map(|(n, _)| (*n).to_owned()).collect()
}

impl MicroRts {
    /// Game player driven by slot `slot` (serve: slot 0 is us, whatever id the engine gave).
    fn player_of(&self, env: &Env, slot: usize) -> i32 {
        if self.server.is_some() {
            if slot == 0 { env.me } else { 1 - env.me }
        } else {
            slot as i32
        }
    }

    fn observe(&self, e: usize, out: &mut EnvOut<'_>) {
        let env = &self.envs[e];
        let gs = &env.gs;
        let same_size = gs.width as usize == self.spec.planes.width
            && gs.height as usize == self.spec.planes.height;
        for (row, &slot) in self.host_slots.iter().enumerate() {
            let player = self.player_of(env, slot);
            let mut s = out.slot(row);
            if let Planes::U8(p) = &mut s.planes {
                if same_size {
                    observation::write_planes(gs, player, self.opts.partial_obs, p);
                } else {
                    p.fill(0);
                }
            }
            if same_size {
                observation::write_mask(gs, player, s.mask);
            } else {
                s.mask.fill(0);
                for cell in 0..s.mask.len() / CELL_LOGITS {
                    let mut off = cell * CELL_LOGITS;
                    for &n in &NVEC {
                        s.mask[off] = 1;
                        off += n as usize;
                    }
                }
            }
            let cap = self.resource_cap();
            let own = gs.resources[player as usize] as f32 / cap;
            let enemy = gs.resources[1 - player as usize] as f32 / cap;
            s.vector[0] = own.clamp(0.0, 1.0);
            s.vector[1] = enemy.clamp(0.0, 1.0);
            s.vector[2] = (gs.time as f32 / self.opts.max_cycles as f32).clamp(0.0, 1.0);
        }
    }

    fn resource_cap(&self) -> f32 {
        let patches: i32 = self.map.units.iter().map(|u| u.resources).sum();
        (self.map.resources[0] + self.map.resources[1] + patches).max(1) as f32
    }
}

impl Bridge for MicroRts {
    fn describe() -> Describe {
        Describe {
            name: "microrts".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "microRTS: native engine (unit table v2/v1, GridNet adapter) and the \
                          socket server that plays inside the real Java engine"
                .into(),
            bots: BOT_NAMES.iter().map(|s| (*s).to_owned()).collect(),
            best: BEST.into(),
            maps: describe_maps(),
            options: bot_host_sdk::options::describe(crate::options::OPTIONS),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let opts = Options::parse(config)?;
        let map = Map::load(&opts.map, &opts.utt)
            .map_err(|e| BridgeError(format!("option `map`: {e}")))?;
        let drivers = config.players.clone().unwrap_or_else(|| {
            if opts.serve.is_some() {
                vec![Driver::Host, Driver::External]
            } else {
                vec![Driver::Host, Driver::Bridge("workerrush".into())]
            }
        });
        if drivers.len() != 2 {
            return Err(BridgeError(format!(
                "players: microRTS has 2 player slots, got {}",
                drivers.len()
            )));
        }
        for d in &drivers {
            match d {
                Driver::Bridge(name) if BotKind::from_name(name).is_none() => {
                    return Err(BridgeError(format!(
                        "players: unknown bot `{name}` (known: {})",
                        BOT_NAMES.join(", ")
                    )));
                }
                Driver::External if opts.serve.is_none() => {
                    return Err(BridgeError(
                        "players: `external` needs the `serve` option (bot-host serve)".into(),
                    ));
                }
                _ => {}
            }
        }
        if opts.serve.is_some() {
            if drivers[1] != Driver::External || drivers[0] == Driver::External {
                return Err(BridgeError(
                    "serve: the line-up must be [agent, external]".into(),
                ));
            }
            if num_envs != 1 {
                return Err(BridgeError(format!(
                    "serve: exactly one env per pool (got {num_envs})"
                )));
            }
        }
        let cells = (map.width * map.height) as usize;
        let mut envs = Vec::with_capacity(num_envs);
        for i in 0..num_envs {
            // A bot for every bridge slot and every host slot with a stand-in (only those, so a
            // line-up without stand-ins draws the same streams as ever).
            let bots = [0, 1].map(|s| {
                config
                    .bot_of(&drivers, s)
                    .and_then(BotKind::from_name)
                    .map(|k| Bot::new(k, cells))
            });
            let trace = match (&opts.trace, &opts.serve) {
                (Some(t), None) => {
                    let path = if i == 0 {
                        t.clone()
                    } else {
                        format!("{t}.{i}")
                    };
                    let f = std::fs::File::create(&path)
                        .map_err(|e| BridgeError(format!("option `trace` = {path}: {e}")))?;
                    Some(std::io::BufWriter::new(f))
                }
                _ => None,
            };
            envs.push(Env {
                gs: GameState::new(&map, &opts.utt),
                bots,
                orders: [
                    PlayerAction::with_capacity(cells),
                    PlayerAction::with_capacity(cells),
                ],
                delegated: [false; 2],
                done: true,
                trace,
                line: String::with_capacity(64 * cells),
                seq: 0,
                me: 0,
            });
        }
        let players = drivers
            .iter()
            .enumerate()
            .map(|(i, d)| PlayerSlot {
                name: format!("player {i}"),
                driver: d.clone(),
            })
            .collect();
        let host_rows = drivers.iter().filter(|d| **d == Driver::Host).count();
        // With `skip_busy` a step spans many cycles, so it may carry many more events.
        let events_per_cycle = 4 * cells + 8;
        let max_events_per_step = if opts.skip_busy {
            16 * events_per_cycle
        } else {
            events_per_cycle
        };
        let spec = EnvSpec {
            name: "microrts".into(),
            players,
            planes: PlanesSpec {
                channels: CHANNELS,
                height: map.height as usize,
                width: map.width as usize,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: observation::plane_names(),
            },
            vector: VectorSpec {
                names: vec![
                    "own_resources".into(),
                    "enemy_resources".into(),
                    "cycle_fraction".into(),
                ],
                low: vec![0.0; 3],
                high: vec![1.0; 3],
            },
            action: ActionSpec {
                layout: ActionLayout::PerCell,
                nvec: NVEC.to_vec(),
                cells,
                names: action_names(),
            },
            max_events_per_step,
            max_episode_steps: Some(opts.max_cycles as u64),
            render: {
                let (width, height) = crate::render::size(map.width as usize, map.height as usize);
                Some(bot_host_sdk::RenderSpec { width, height })
            },
        };
        Ok(MicroRts {
            spec,
            opts,
            map,
            host_slots: (0..2).filter(|&i| drivers[i] == Driver::Host).collect(),
            drivers,
            envs,
            server: None,
            size_mismatches: 0,
            none_actions: vec![0; host_rows * cells * NVEC.len()],
            mask_scratch: vec![0; cells * CELL_LOGITS],
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn render(&self, env: usize, rgb: &mut [u8]) -> Result<(), BridgeError> {
        let e = self
            .envs
            .get(env)
            .ok_or_else(|| BridgeError(format!("env {env} out of range")))?;
        let (w, h) = crate::render::size(e.gs.width as usize, e.gs.height as usize);
        if rgb.len() != w * h * 3 || self.spec.render.is_none_or(|r| r.width != w) {
            // A served game on another map size than the spec's: nothing true to draw.
            return Err(BridgeError(format!(
                "render: this game is {}x{}, the pool's frames are for {}x{}",
                e.gs.width, e.gs.height, self.spec.planes.width, self.spec.planes.height
            )));
        }
        // Under partial observability the frame shows the fog of the first host slot's player.
        let fog = self.opts.partial_obs.then(|| {
            let slot = self.host_slots.first().copied().unwrap_or(0);
            self.player_of(e, slot)
        });
        crate::render::draw(&e.gs, fog, rgb);
        Ok(())
    }

    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        {
            let e = &mut self.envs[env];
            for (s, b) in e.bots.iter_mut().enumerate() {
                if let Some(b) = b {
                    b.reset(mix_seed(seed ^ (s as u64 + 1)));
                }
            }
        }
        if let Some((host, port)) = self.opts.serve.clone() {
            if self.server.is_none() {
                let s = Server::start(
                    &host,
                    port,
                    self.opts.utt.clone(),
                    self.opts.margin_ms,
                    self.opts.trace.clone(),
                )
                .map_err(BridgeError)?;
                self.server = Some(s);
            }
            if !self.serve_wait(env, out, false) {
                return Err(BridgeError("serve: the I/O thread stopped".into()));
            }
            self.envs[env].done = false;
            self.envs[env].delegated = [false; 2];
            self.observe(env, out);
            return Ok(());
        }
        let e = &mut self.envs[env];
        e.gs.reset_to(&self.map);
        e.done = false;
        e.delegated = [false; 2];
        Self::write_trace(e);
        self.observe(env, out);
        Ok(())
    }

    fn step(
        &mut self,
        env: usize,
        actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError> {
        let per_row = self.spec.action.len();
        let mut delegated = [false; 2];
        for (row, &slot) in self.host_slots.iter().enumerate() {
            // The SDK lets only a slot with a stand-in (a bot in `bots`) delegate.
            delegated[slot] = actions[row * per_row] == ACTION_DELEGATE;
        }
        self.envs[env].delegated = delegated;
        if self.server.is_some() {
            self.decide(env, actions);
            self.report_taken(env, out);
            let e = &mut self.envs[env];
            let mut reply = String::with_capacity(64 * e.orders[0].orders.len() + 2);
            crate::json::write_reply(&e.gs.utt, &e.orders[0], &mut reply);
            let seq = e.seq;
            if let Some(s) = self.server.as_ref() {
                let _ = s.replies.send((seq, reply));
            }
            if self.serve_wait(env, out, true) {
                self.observe(env, out);
            }
            return Ok(());
        }
        self.native_step(env, actions, out);
        self.observe(env, out);
        Ok(())
    }

    fn info(&self) -> serde_json::Value {
        let mut v = serde_json::json!({
            "map": self.map.name,
            "utt": self.opts.utt.version,
            "max_cycles": self.opts.max_cycles,
        });
        if let Some(s) = &self.server
            && let Ok(st) = s.stats.lock()
        {
            v["serve"] = serde_json::json!({
                "connections": st.connections,
                "get_actions": st.get_actions,
                "replies": st.replies,
                "fallbacks": st.fallbacks,
                "late_replies": st.late_replies,
                "bad_lines": st.bad_lines,
                "dropped": st.dropped,
                "size_mismatches": self.size_mismatches,
                "log": st.log,
            });
        }
        v
    }
}
