//! The `Bridge` adapter: a thin layer that turns host actions into engine commands, runs the
//! built-in bots and the tick loop, and writes observations, masks, rewards, costs and events.
//!
//! One environment step: at the first tick of the step every host slot's action is applied,
//! then `frame_skip` ticks are played (default 10: the 2017 original let every agent act once
//! per 10 ticks). At each tick boundary the players act in game order, player 1 first, as the
//! original's `ai_update` does; built-in bots act whenever `ticks % 10 == 0`. The game ends on
//! health or at the tick limit, both decided by the rules (terminated, never truncated).

mod options;

pub use options::{CostMode, OPTIONS, RewardMode, Settings, SlotKind};

use bot_host_sdk::{
    ActionLayout, ActionSpec, Bridge, BridgeError, Config, Describe, Dtype, EnvOut, EnvSpec, Event,
    Planes, PlanesSpec, PlayerSlot, RenderSpec, VectorSpec, event_kind, rng::mix_seed,
};

use crate::bots::{BOT_NAMES, Bot};
use crate::engine::map::NAMED_MAPS;
use crate::engine::observation::{self, CHANNELS, FEATURES, PLANE_NAMES, VECTOR_NAMES};
use crate::engine::{ActionResult, EventKind, Game, GameEvent, render};

/// Bridge-defined event kind: a tower decayed away (HEAD rules).
pub const EVENT_TOWER_LOST: u32 = event_kind::EVENT_BRIDGE_DEFINED;

/// Who drives one slot of one env.
#[derive(Debug, Clone)]
enum Driver {
    /// A host agent reading action row `row`.
    Host(usize),
    Bot(Bot),
}

#[derive(Debug, Clone)]
struct Env {
    game: Game,
    drivers: [Driver; 2],
    started: bool,
    done: bool,
    episodes: u64,
}

/// A pool of Deep Line Wars games.
#[derive(Debug)]
pub struct LineWars {
    settings: Settings,
    spec: EnvSpec,
    envs: Vec<Env>,
    /// Game-order player of each host row.
    host_players: Vec<usize>,
}

impl LineWars {
    /// The parsed settings of this pool.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The engine state of env `env` (tests, tools).
    pub fn game(&self, env: usize) -> &Game {
        &self.envs[env].game
    }

    fn make_spec(s: &Settings) -> EnvSpec {
        let (w, h) = (s.game.map.width as usize, s.game.map.height as usize);
        let players = s
            .slots
            .iter()
            .enumerate()
            .map(|(i, k)| PlayerSlot {
                name: format!("player{}", i + 1),
                driver: match k {
                    SlotKind::Host => bot_host_sdk::Driver::Host,
                    SlotKind::Bot(b) => bot_host_sdk::Driver::Bridge(b.clone()),
                },
            })
            .collect();
        let r = &s.game.rules;
        let max_episode_steps = s.game.effective_tick_limit().map(|l| {
            let ticks = l.saturating_sub(r.first_decision_tick) as u64;
            ticks.div_ceil(s.frame_skip as u64)
        });
        EnvSpec {
            name: "linewars".into(),
            players,
            planes: PlanesSpec {
                channels: CHANNELS,
                height: h,
                width: w,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: PLANE_NAMES.iter().map(|n| (*n).to_owned()).collect(),
            },
            vector: VectorSpec {
                names: VECTOR_NAMES.iter().map(|n| (*n).to_owned()).collect(),
                low: vec![0.0; FEATURES],
                high: vec![1.0; FEATURES],
            },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![s.actions.len() as u32],
                cells: 1,
                names: vec![s.actions.names()],
            },
            max_events_per_step: s.game.event_capacity,
            max_episode_steps,
            render: Some(RenderSpec {
                width: w * s.render_scale,
                height: h * s.render_scale,
            }),
        }
    }

    fn observe(&self, env: usize, out: &mut EnvOut<'_>) {
        let game = &self.envs[env].game;
        for (row, &p) in self.host_players.iter().enumerate() {
            let mut slot = out.slot(row);
            if let Planes::U8(planes) = &mut slot.planes {
                observation::write_planes(game, p, planes);
            }
            observation::write_vector(game, p, slot.vector);
            self.settings.actions.mask(game, p, slot.mask);
        }
    }
}

fn sdk_event(e: &GameEvent) -> Event {
    let kind = match e.kind {
        EventKind::UnitCreated => event_kind::UNIT_CREATED,
        EventKind::UnitDied => event_kind::UNIT_DIED,
        EventKind::LifeLost => event_kind::LIFE_LOST,
        EventKind::TowerBuilt => event_kind::BUILDING_DONE,
        EventKind::TowerLost => EVENT_TOWER_LOST,
        EventKind::IncomePaid => event_kind::RESOURCE_GATHERED,
        EventKind::ActionFailed => event_kind::ACTION_FAILED,
        EventKind::GameOver => event_kind::GAME_OVER,
    };
    Event {
        kind,
        player: e.player,
        unit: e.unit,
        x: e.x,
        y: e.y,
        value: e.value,
    }
}

impl Bridge for LineWars {
    fn describe() -> Describe {
        Describe {
            name: "linewars".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Deep Line Wars (CAIR, 2017), native: two players send units down a lane \
                          and build towers; rules \"2017\" (paper era) or \"head\""
                .into(),
            bots: BOT_NAMES.iter().map(|b| (*b).to_owned()).collect(),
            best: "expert".into(),
            maps: NAMED_MAPS.iter().map(|(n, _, _)| (*n).to_owned()).collect(),
            options: OPTIONS
                .iter()
                .map(|(k, v)| ((*k).to_owned(), serde_json::Value::String((*v).to_owned())))
                .collect(),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let settings = Settings::from_config(config)?;
        let spec = Self::make_spec(&settings);
        let mut host_players = Vec::new();
        let drivers: [Driver; 2] = std::array::from_fn(|p| match &settings.slots[p] {
            SlotKind::Host => {
                host_players.push(p);
                Driver::Host(host_players.len() - 1)
            }
            SlotKind::Bot(name) => Driver::Bot(Bot::by_name(name).unwrap_or(Bot::Idle)),
        });
        let env = Env {
            game: Game::new(settings.game.clone()),
            drivers,
            started: false,
            done: false,
            episodes: 0,
        };
        Ok(LineWars {
            envs: vec![env; num_envs],
            spec,
            settings,
            host_players,
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        let e = &mut self.envs[env];
        e.game.reset(mix_seed(seed));
        e.game.events.clear();
        for d in &mut e.drivers {
            if let Driver::Bot(b) = d {
                b.reset();
            }
        }
        e.started = true;
        e.done = false;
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
        let set = self.settings.actions;
        let e = &mut self.envs[env];
        if !e.started {
            return Err(BridgeError(format!(
                "env {env}: not reset yet; reset it first"
            )));
        }
        if e.done {
            return Err(BridgeError(format!(
                "env {env}: episode is over; reset it first"
            )));
        }
        let game = &mut e.game;
        game.events.clear();
        let lost_before = [game.player(0).health_lost, game.player(1).health_lost];
        let mut shaping = [0.0f32; 2];
        for t in 0..self.settings.frame_skip {
            if game.is_over() {
                break;
            }
            for (p, d) in e.drivers.iter_mut().enumerate() {
                match d {
                    Driver::Host(row) if t == 0 => {
                        let a = actions[*row] as usize;
                        let r = game.apply(p, set.command(a));
                        shaping[p] += r.shaping();
                        if r == ActionResult::Failed {
                            let ev = GameEvent::new(EventKind::ActionFailed, p).value(a as f32);
                            game.log_event(ev);
                        }
                    }
                    Driver::Host(_) => {}
                    Driver::Bot(b) => b.maybe_act(game, p),
                }
            }
            game.tick();
        }
        let outcome = game.outcome();
        for (row, &p) in self.host_players.iter().enumerate() {
            out.reward[row] = match (outcome, self.settings.reward) {
                (Some(o), _) => {
                    if o.winner == p {
                        1.0
                    } else {
                        -1.0
                    }
                }
                (None, RewardMode::Shaped) => shaping[p],
                (None, RewardMode::Terminal) => 0.0,
            };
            out.cost[row] = match self.settings.cost {
                CostMode::HealthLost => (game.player(p).health_lost - lost_before[p]) as f32,
                CostMode::None => 0.0,
            };
        }
        for ev in game.events.events() {
            out.events.push(sdk_event(ev));
        }
        for _ in 0..game.events.dropped() {
            out.events.push(Event::default());
        }
        if outcome.is_some() {
            e.done = true;
            out.set_terminated(true);
        }
        self.observe(env, out);
        Ok(())
    }

    fn info(&self) -> serde_json::Value {
        let envs: Vec<serde_json::Value> = self
            .envs
            .iter()
            .map(|e| {
                let g = &e.game;
                serde_json::json!({
                    "episodes": e.episodes,
                    "ticks": g.ticks(),
                    "health": [g.player(0).health, g.player(1).health],
                    "gold": [g.player(0).gold, g.player(1).gold],
                    "income": [g.player(0).income, g.player(1).income],
                    "units_sent": [g.player(0).units_sent, g.player(1).units_sent],
                    "kills": [g.player(0).kills, g.player(1).kills],
                    "towers": [g.player(0).towers.len(), g.player(1).towers.len()],
                    "winner": g.outcome().map(|o| o.winner),
                    "by_tick_limit": g.outcome().map(|o| o.by_tick_limit),
                })
            })
            .collect();
        serde_json::json!({
            "rules": self.settings.game.rules.set.name(),
            "compat": format!("{:?}", self.settings.game.rules.compat),
            "envs": envs,
        })
    }

    fn render(&self, env: usize, rgb: &mut [u8]) -> Result<(), BridgeError> {
        let game = &self.envs[env].game;
        let need = render::frame_len(game, self.settings.render_scale);
        if rgb.len() != need {
            return Err(BridgeError(format!(
                "render: buffer has {} bytes, the frame needs {need}",
                rgb.len()
            )));
        }
        render::render(game, self.settings.render_scale, rgb);
        Ok(())
    }
}
