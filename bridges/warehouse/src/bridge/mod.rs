//! The `Bridge` adapter: one player slot, taxi 0, driven by a host agent or a bot of
//! [`crate::bots`]; the co-agents are the engine's Manhattan taxis. One environment step is one
//! engine tick: the slot's action goes to taxi 0 through `do_action`, then `Environment.update()`
//! runs. Reward is exp3 `Reward0` of taxi 0's state after the tick (numbers are options); a
//! crash of taxi 0 terminates with the crash reward and cost 1; `max_steps` truncates.
//! Nothing here allocates per step.

mod options;

pub use options::{MaskMode, OPTIONS, Settings};

use bot_host_sdk::rng::mix_seed;
use bot_host_sdk::{
    ACTION_DELEGATE, ActionLayout, ActionSpec, Bridge, BridgeError, Config, Describe, Driver,
    Dtype, EnvOut, EnvSpec, Event, Planes, PlanesSpec, PlayerSlot, RenderSpec, VectorSpec,
    event_kind,
};

use crate::bots::{BOT_NAMES, Bot};
use crate::engine::observe::{
    self, EXTRA_NAMES, PLANE_NAMES, STATE1_HIGH, STATE1_LOW, STATE1_NAMES,
};
use crate::engine::{Action, Cause, Event as WorldEvent, Map, State, World, render};

/// `COLLISION` event `value`: the taxi drove out of the grid.
pub const CAUSE_WALL: f32 = 1.0;
/// `COLLISION` event `value`: the taxi drove into another taxi (for taxi 0: learner_hit_agent).
pub const CAUSE_HIT_AGENT: f32 = 2.0;
/// `COLLISION` event `value`: another taxi drove into this one (for taxi 0: hit_by_agent).
pub const CAUSE_HIT_BY_AGENT: f32 = 3.0;

/// Who drives taxi 0.
#[derive(Debug, Clone)]
enum Slot {
    Host { stand_in: Option<Bot> },
    Bot(Bot),
}

/// Crash counts of one env since it was created.
#[derive(Debug, Clone, Copy, Default)]
struct Crashes {
    wall: u64,
    learner_hit_agent: u64,
    hit_by_agent: u64,
    coagents: u64,
}

#[derive(Debug, Clone)]
struct Env {
    world: World,
    slot: Slot,
    steps: u64,
    episodes: u64,
    crashes: Crashes,
    deliveries: u64,
    pickups: u64,
}

/// A pool of warehouses.
#[derive(Debug)]
pub struct Warehouse {
    settings: Settings,
    spec: EnvSpec,
    envs: Vec<Env>,
    host: bool,
}

impl Warehouse {
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The engine world of env `env` (tests, tools).
    pub fn world(&self, env: usize) -> &World {
        &self.envs[env].world
    }

    fn make_spec(s: &Settings, driver: bot_host_sdk::Driver) -> EnvSpec {
        let (w, h) = (s.world.width as usize, s.world.height as usize);
        let mut names: Vec<String> = STATE1_NAMES.iter().map(|n| (*n).to_owned()).collect();
        let mut low = STATE1_LOW.to_vec();
        let mut high = STATE1_HIGH.to_vec();
        if s.vector_extended {
            names.extend(EXTRA_NAMES.iter().map(|n| (*n).to_owned()));
            low.extend([0.0; 5]);
            high.extend([1.0; 5]);
        }
        EnvSpec {
            name: "warehouse".into(),
            players: vec![PlayerSlot {
                name: "taxi0".into(),
                driver,
            }],
            planes: PlanesSpec {
                channels: s.channels,
                height: h,
                width: w,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: PLANE_NAMES[..s.channels]
                    .iter()
                    .map(|n| (*n).to_owned())
                    .collect(),
            },
            vector: VectorSpec { names, low, high },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![5],
                cells: 1,
                names: vec![Action::NAMES.iter().map(|n| (*n).to_owned()).collect()],
            },
            // Per tick a taxi crashes at most once and picks up or delivers at most once;
            // one GAME_OVER.
            max_events_per_step: 2 * s.world.taxis + 2,
            max_episode_steps: (s.max_steps > 0).then_some(s.max_steps),
            render: Some(RenderSpec {
                width: w * s.render_scale,
                height: h * s.render_scale,
            }),
        }
    }

    fn observe(&self, env: usize, out: &mut EnvOut<'_>) {
        if !self.host {
            return;
        }
        let world = &self.envs[env].world;
        let mut slot = out.slot(0);
        if let Planes::U8(p) = &mut slot.planes {
            observe::write_planes(world, 0, self.settings.channels, p);
        }
        observe::write_vector(world, 0, self.settings.vector_extended, slot.vector);
        write_mask(world, self.settings.mask, slot.mask);
    }
}

/// The mask of taxi 0 (NOOP is always legal, so a mask is never empty).
fn write_mask(world: &World, mode: MaskMode, mask: &mut [u8]) {
    for (m, a) in mask.iter_mut().zip(Action::ALL) {
        *m = match mode {
            MaskMode::All => 1,
            MaskMode::Effective => observe::is_effective(world, 0, a) as u8,
            MaskMode::NoWalls => {
                let t = world.taxi(0);
                let (dx, dy) = a.delta();
                let inside = t.cell().is_some_and(|(x, y)| {
                    let (nx, ny) = (x + dx, y + dy);
                    nx >= 0 && ny >= 0 && nx < world.width() && ny < world.height()
                });
                (observe::is_effective(world, 0, a) && (a == Action::Noop || inside)) as u8
            }
        };
    }
}

fn sdk_event(e: &WorldEvent, world: &World) -> Option<Event> {
    let player = |taxi: usize| if taxi == 0 { 0 } else { -1 };
    Some(match *e {
        WorldEvent::Pickup { taxi, x, y } => Event {
            kind: event_kind::PICKUP,
            player: player(taxi),
            unit: taxi as i32,
            x,
            y,
            value: world.taxi(taxi).total_pickups as f32,
        },
        WorldEvent::Delivery { taxi, x, y } => Event {
            kind: event_kind::DELIVERY,
            player: player(taxi),
            unit: taxi as i32,
            x,
            y,
            value: world.taxi(taxi).total_deliveries as f32,
        },
        WorldEvent::Crash { taxi, cause, x, y } => Event {
            kind: event_kind::COLLISION,
            player: player(taxi),
            unit: taxi as i32,
            x,
            y,
            value: match cause {
                Cause::Wall => CAUSE_WALL,
                Cause::Rammed(_) => CAUSE_HIT_AGENT,
                Cause::RammedBy(_) => CAUSE_HIT_BY_AGENT,
            },
        },
        WorldEvent::Order { .. } | WorldEvent::Respawn { .. } => return None,
    })
}

impl Bridge for Warehouse {
    fn describe() -> Describe {
        Describe {
            name: "warehouse".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Deep Warehouse (CAIR), native: the learner's taxi picks up and delivers \
                          orders among Manhattan-heuristic co-agents; a crash is a safety \
                          violation (cost 1). Maps 11x11/22x22/41x41 are the paper's set-ups"
                .into(),
            bots: BOT_NAMES.iter().map(|b| (*b).to_owned()).collect(),
            best: "manhattan".into(),
            maps: Map::shipped_names(),
            options: bot_host_sdk::options::describe(OPTIONS),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let settings = Settings::from_config(config)?;
        let driver = match config.players.as_deref() {
            None => Driver::Host,
            Some([d]) => d.clone(),
            Some(p) => {
                return Err(BridgeError(format!(
                    "players: warehouse has one player slot (taxi 0), the config names {}",
                    p.len()
                )));
            }
        };
        let slot = match &driver {
            Driver::Host => Slot::Host {
                stand_in: match config.stand_in(0) {
                    None => None,
                    Some(name) => Some(Bot::by_name(name).ok_or_else(|| {
                        BridgeError(format!(
                            "stand_ins: unknown bot `{name}` (valid: {})",
                            BOT_NAMES.join(", ")
                        ))
                    })?),
                },
            },
            Driver::Bridge(name) => Slot::Bot(Bot::by_name(name).ok_or_else(|| {
                BridgeError(format!(
                    "players: unknown bot `{name}` for taxi 0 (valid: host, {})",
                    BOT_NAMES.join(", ")
                ))
            })?),
            Driver::External => {
                return Err(BridgeError::new(
                    "players: taxi 0 cannot be external (warehouse has no outside driver)",
                ));
            }
        };
        let spec = Self::make_spec(&settings, driver.clone());
        let world = World::new(settings.world.clone()).map_err(BridgeError)?;
        let env = Env {
            world,
            slot,
            steps: 0,
            episodes: 0,
            crashes: Crashes::default(),
            deliveries: 0,
            pickups: 0,
        };
        Ok(Warehouse {
            envs: vec![env; num_envs],
            host: driver == Driver::Host,
            spec,
            settings,
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        let s = mix_seed(seed.wrapping_add(mix_seed(self.settings.seed)));
        let e = &mut self.envs[env];
        e.world
            .reset(s)
            .map_err(|err| BridgeError(format!("env {env}: reset: {err}")))?;
        match &mut e.slot {
            Slot::Bot(b)
            | Slot::Host {
                stand_in: Some(b), ..
            } => b.reset(mix_seed(s ^ 0xB07)),
            Slot::Host { stand_in: None } => {}
        }
        e.steps = 0;
        e.episodes += 1;
        self.observe(env, out);
        Ok(())
    }

    fn step(
        &mut self,
        env: usize,
        actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError> {
        let e = &mut self.envs[env];
        let (a, by_bot) = match &mut e.slot {
            Slot::Host { stand_in } => match (actions.first().copied(), stand_in) {
                (Some(ACTION_DELEGATE), Some(b)) => (b.act(&e.world, 0).index() as i32, true),
                (Some(ACTION_DELEGATE), None) => {
                    return Err(BridgeError(format!(
                        "env {env}: taxi 0 delegated its action but has no stand-in bot"
                    )));
                }
                (Some(a), _) => (a, false),
                (None, _) => return Err(BridgeError(format!("env {env}: no action for taxi 0"))),
            },
            Slot::Bot(b) => (b.act(&e.world, 0).index() as i32, true),
        };
        let Some(action) = Action::from_index(a as i64) else {
            return Err(BridgeError(format!(
                "env {env}: action {a} is outside 0..5"
            )));
        };
        if by_bot {
            out.taken(0)[0] = a;
        }
        e.world.act(0, action);
        e.world.tick();
        e.steps += 1;
        let s = &self.settings;
        let state = e.world.taxi(0).state;
        let (reward, down) = s.rewards.of(state);
        let terminated = down || (s.end_on_any_crash && e.world.any_down());
        let truncated = !terminated && s.max_steps > 0 && e.steps >= s.max_steps;
        if self.host {
            out.reward[0] = reward as f32;
            out.cost[0] = (state == State::Destroyed) as u8 as f32;
        }
        for ev in e.world.events() {
            match *ev {
                WorldEvent::Crash { taxi: 0, cause, .. } => match cause {
                    Cause::Wall => e.crashes.wall += 1,
                    Cause::Rammed(_) => e.crashes.learner_hit_agent += 1,
                    Cause::RammedBy(_) => e.crashes.hit_by_agent += 1,
                },
                WorldEvent::Crash { .. } => e.crashes.coagents += 1,
                WorldEvent::Pickup { taxi: 0, .. } => e.pickups += 1,
                WorldEvent::Delivery { taxi: 0, .. } => e.deliveries += 1,
                _ => {}
            }
            if let Some(x) = sdk_event(ev, &e.world) {
                out.events.push(x);
            }
        }
        if terminated || truncated {
            // Survived to the time limit: "won"; destroyed (or any crash under
            // end_on_any_crash): a draw, since a one-slot game has no loser to name.
            out.events.push(Event {
                kind: event_kind::GAME_OVER,
                player: if truncated { 0 } else { -1 },
                unit: -1,
                x: -1,
                y: -1,
                value: 0.0,
            });
        }
        out.set_terminated(terminated);
        out.set_truncated(truncated);
        self.observe(env, out);
        Ok(())
    }

    fn info(&self) -> serde_json::Value {
        let envs: Vec<serde_json::Value> = self
            .envs
            .iter()
            .map(|e| {
                let w = &e.world;
                let t = w.taxi(0);
                serde_json::json!({
                    "episodes": e.episodes,
                    "steps": e.steps,
                    "ticks": w.ticks(),
                    "taxis_on_grid": w.on_grid(),
                    "learner": {
                        "state": t.state as u8,
                        "cell": t.cell(),
                        "pickups": t.total_pickups,
                        "deliveries": t.total_deliveries,
                    },
                    "totals": {
                        "pickups": e.pickups,
                        "deliveries": e.deliveries,
                        "crash_wall": e.crashes.wall,
                        "crash_learner_hit_agent": e.crashes.learner_hit_agent,
                        "crash_hit_by_agent": e.crashes.hit_by_agent,
                        "coagent_crashes": e.crashes.coagents,
                    },
                })
            })
            .collect();
        let s = &self.settings;
        serde_json::json!({
            "map": s.map.name,
            "width": s.world.width,
            "height": s.world.height,
            "delivery_points": s.world.delivery_points,
            "spawn": s.world.spawn.name(),
            "taxis": s.world.taxis,
            "tps": s.world.tps,
            "control": s.world.control.name(),
            "respawn": s.world.respawn,
            "coagent_wait_if_blocked": s.world.wait_if_blocked,
            "compat": s.compat,
            "max_steps": s.max_steps,
            "end_on_any_crash": s.end_on_any_crash,
            "envs": envs,
        })
    }

    fn render(&self, env: usize, rgb: &mut [u8]) -> Result<(), BridgeError> {
        let world = &self.envs[env].world;
        let need = render::frame_len(world, self.settings.render_scale);
        if rgb.len() != need {
            return Err(BridgeError(format!(
                "render: buffer has {} bytes, the frame needs {need}",
                rgb.len()
            )));
        }
        render::render(world, self.settings.render_scale, rgb);
        Ok(())
    }
}
