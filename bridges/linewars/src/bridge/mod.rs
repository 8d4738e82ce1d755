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
    ACTION_DELEGATE, ActionLayout, ActionSpec, Bridge, BridgeError, Config, Describe, Dtype,
    EnvOut, EnvSpec, Event, Planes, PlanesSpec, PlayerSlot, RenderSpec, VectorSpec, event_kind,
    rng::mix_seed,
};

use crate::bots::{BOT_NAMES, Bot};
use crate::engine::map::NAMED_MAPS;
use crate::engine::observation::{self, CHANNELS, FEATURES, PLANE_NAMES, VECTOR_NAMES};
use crate::engine::{ActionResult, ActionSet, Command, EventKind, Game, GameEvent, render};

/// Bridge-defined event kind: a tower decayed away (HEAD rules).
pub const EVENT_TOWER_LOST: u32 = event_kind::EVENT_BRIDGE_DEFINED;

/// Who drives one slot of one env.
#[derive(Debug, Clone)]
enum Driver {
    /// A host agent reading action row `row`; `stand_in` plays the steps it delegates.
    Host {
        row: usize,
        stand_in: Option<Bot>,
    },
    Bot(Bot),
}

#[derive(Debug, Clone)]
struct Env {
    game: Game,
    drivers: [Driver; 2],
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

/// The action a host agent would send for a slot whose bot carried out `did` (its first order
/// of the step) in action set `set`.
///
/// Bots decide at another level than a host agent: the expert acts on its own tick schedule
/// (every 10 ticks, so not at all in most `head` steps and several times in a step of more
/// than 10 ticks), and builds at a site of its own rather than at the cursor. The report is the
/// host action with the same effect, as far as one exists: a unit bought is that unit's buy
/// action; a tower built is the build action of that tower type (a host's would build at its
/// cursor: the site has no host encoding); a step with no order is the no-op, which `seed12`
/// lacks, so there it is the build of the non-existent tower 3, which never changes anything.
fn host_action(set: ActionSet, did: Option<Command>) -> i32 {
    let noop = set
        .index_of(Command::NoOp)
        .or_else(|| set.index_of(Command::BuildTower(3)))
        .unwrap_or(0);
    did.and_then(|c| set.index_of(c)).unwrap_or(noop) as i32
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
            options: bot_host_sdk::options::describe(OPTIONS),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let settings = Settings::from_config(config)?;
        let spec = Self::make_spec(&settings);
        let mut host_players = Vec::new();
        let mut drivers = Vec::with_capacity(2);
        for (p, slot) in settings.slots.iter().enumerate() {
            drivers.push(match slot {
                SlotKind::Host => {
                    host_players.push(p);
                    // The SDK has checked the name against `describe().bots`.
                    let stand_in = match config.stand_in(p) {
                        None => None,
                        Some(name) => Some(Bot::by_name(name).ok_or_else(|| {
                            BridgeError(format!(
                                "stand_ins: unknown bot `{name}` for player {p} (valid: {})",
                                BOT_NAMES.join(", ")
                            ))
                        })?),
                    };
                    Driver::Host {
                        row: host_players.len() - 1,
                        stand_in,
                    }
                }
                SlotKind::Bot(name) => Driver::Bot(Bot::by_name(name).unwrap_or(Bot::Idle)),
            });
        }
        let drivers: [Driver; 2] = drivers
            .try_into()
            .map_err(|_| BridgeError::new("linewars has exactly 2 player slots"))?;
        let env = Env {
            game: Game::new(settings.game.clone()),
            drivers,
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
            match d {
                Driver::Bot(b)
                | Driver::Host {
                    stand_in: Some(b), ..
                } => b.reset(),
                Driver::Host { stand_in: None, .. } => {}
            }
        }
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
        // Per player: whether a bot plays this step (its own slot, or a delegating host slot's
        // stand-in), and the first order it carried out.
        let mut by_bot = [false; 2];
        for (p, d) in e.drivers.iter().enumerate() {
            by_bot[p] = match d {
                Driver::Bot(_) => true,
                Driver::Host { row, stand_in } if actions[*row] == ACTION_DELEGATE => {
                    if stand_in.is_none() {
                        return Err(BridgeError(format!(
                            "env {env}: player {p} delegated its action but has no stand-in bot"
                        )));
                    }
                    true
                }
                Driver::Host { .. } => false,
            };
        }
        let mut played: [Option<Command>; 2] = [None; 2];
        let game = &mut e.game;
        game.events.clear();
        let lost_before = [game.player(0).health_lost, game.player(1).health_lost];
        let mut shaping = [0.0f32; 2];
        for t in 0..self.settings.frame_skip {
            if game.is_over() {
                break;
            }
            for (p, d) in e.drivers.iter_mut().enumerate() {
                let bot = match d {
                    Driver::Host {
                        stand_in: Some(b), ..
                    } if by_bot[p] => b,
                    Driver::Host { row, .. } => {
                        if t == 0 {
                            let a = actions[*row] as usize;
                            let r = game.apply(p, set.command(a));
                            shaping[p] += r.shaping();
                            if r == ActionResult::Failed {
                                let ev = GameEvent::new(EventKind::ActionFailed, p).value(a as f32);
                                game.log_event(ev);
                            }
                        }
                        continue;
                    }
                    Driver::Bot(b) => b,
                };
                let did = bot.maybe_act(game, p);
                played[p] = played[p].or(did);
            }
            game.tick();
        }
        for p in 0..2 {
            if by_bot[p] {
                out.taken(p)[0] = host_action(set, played[p]);
            }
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
