//! The `Bridge` adapter: options and player line-up to a pool of engine games, one decision per
//! player then `frame_skip` ticks per step, scenario verdicts, events, observations and masks
//! written into the host's rows. Nothing here allocates per step.

mod events;
mod setup;

use bot_host_sdk::rng::mix_seed;
use bot_host_sdk::{
    ACTION_DELEGATE, Bridge, BridgeError, Config, Describe, Driver, EnvOut, EnvSpec, Event, Planes,
    Rng, event_kind,
};

use crate::bots::{BOT_NAMES, Bot};
use crate::engine::{Action, ActionSet, Game, MAX_PLAYERS, Map};
use crate::observation::{self, TILE_PIXELS};
use crate::options::{self, OPTIONS, Settings};
use crate::scenario::{ScenarioKind, TIME_LIMIT_ROUTES, Tracker, walker_tile};

/// Lava maze, every step: `value` = env steps of the lava-free shortest route from the walker's
/// tile (`x`, `y`) to the gold, −1 when it has none (on lava, or dead); `player` 0.
pub const ROUTE_TO_GOLD: u32 = event_kind::EVENT_BRIDGE_DEFINED;

/// Capacity of the per-step event list.
pub(crate) const MAX_EVENTS: usize = 64;

/// The bridge: a pool of Deep RTS games of one scenario.
#[derive(Debug)]
pub struct DeepRts {
    spec: EnvSpec,
    settings: Settings,
    /// For each host row, its player (game order).
    host_players: Vec<usize>,
    /// Per player: whether a host agent drives it (a bot may still stand in for it).
    is_host: Vec<bool>,
    envs: Vec<Env>,
}

#[derive(Debug)]
struct Env {
    game: Game,
    /// Per player: `Some` when a built-in bot drives it, or stands in for its host slot
    /// (`Config::bot_of`).
    bots: Vec<Option<Bot>>,
    tracker: Tracker,
    steps: u64,
    /// This episode's truncation step.
    limit: u64,
    over: bool,
    winner: i32,
    returns: [f64; 2],
    costs: [f64; 2],
    episodes: u64,
}

impl DeepRts {
    /// The engine game of env `env` (tests and tools).
    pub fn game(&self, env: usize) -> &Game {
        &self.envs[env].game
    }

    /// Mutable access to env `env`'s game (tests and custom setups between steps).
    pub fn game_mut(&mut self, env: usize) -> &mut Game {
        &mut self.envs[env].game
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    fn observe(&mut self, env: usize, out: &mut EnvOut<'_>) {
        let e = &mut self.envs[env];
        let set = self.settings.actions;
        if set == ActionSet::Seed13 {
            for p in 0..e.game.players().len() {
                e.game.ensure_selection(p);
            }
        }
        let progress = e.steps as f32 / e.limit as f32;
        for (row, &p) in self.host_players.iter().enumerate() {
            let mut s = out.slot(row);
            if let Planes::F32(planes) = &mut s.planes {
                observation::write_planes(&e.game, p, self.settings.planes, planes);
            }
            observation::write_vector(&e.game, p, progress, s.vector);
            let mut any = false;
            for (m, &a) in s.mask.iter_mut().zip(set.actions()) {
                let legal = e.game.is_legal(p, a);
                *m = legal as u8;
                any |= legal;
            }
            if !any {
                s.mask.fill(1);
            }
        }
    }
}

/// The action-set index a host agent would send for player `p` to play `a` now, in the order
/// the step applies actions (earlier players' actions already done).
///
/// Every action of the `16` set, and every action of `seed13` other than the three it lacks, is
/// its own index. A bot may still choose NoAction, PreviousUnit or NextUnit under `seed13`
/// (the `rules` bot steers its selection with them). None of the 13 gives a unit an order
/// that these leave alone, so they are reported as an index that does nothing now: the first
/// action that is illegal at this point (an illegal action is a no-op, and the host's would
/// only add an `ACTION_FAILED` event). The selection change of PreviousUnit/NextUnit has no
/// `seed13` encoding at all. In the rare state where all 13 would act, no index does
/// nothing; index 0 (MoveLeft) is reported then.
fn host_index(game: &Game, p: usize, a: Action, set: ActionSet) -> i32 {
    let i = set.index_of(a).unwrap_or_else(|| {
        let acts = set.actions();
        acts.iter().position(|&x| !game.is_legal(p, x)).unwrap_or(0)
    });
    i as i32
}

impl Bridge for DeepRts {
    fn describe() -> Describe {
        Describe {
            name: "deeprts".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "Native Deep RTS: gold collect, lava maze and 1v1 scenarios; 16 \
                          selection-based actions (or the seed's 13); players: gold_collect and \
                          lava_maze [host], one_v_one [host, rules] by default"
                .into(),
            bots: BOT_NAMES.iter().map(|s| (*s).to_owned()).collect(),
            best: "rules".into(),
            maps: Map::builtin_names(),
            options: bot_host_sdk::options::describe(OPTIONS),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let settings = options::settings(config)?;
        let kind = settings.rules.kind;
        let players = config
            .players
            .clone()
            .unwrap_or_else(|| setup::default_players(kind));
        setup::check_players(kind, &players)?;
        debug_assert!(players.len() <= MAX_PLAYERS);
        let map = &settings.map;
        let tiles = map.tiles.len();
        // Each env gets its own freshly built game and bots: a clone would keep only the
        // lengths of the preallocated buffers, not their capacity, and allocate while playing.
        // Bots own their random streams, so a stand-in changes no other slot's play.
        let make_env = || -> Result<Env, BridgeError> {
            let bots = (0..players.len())
                .map(|p| match config.bot_of(&players, p) {
                    None => Ok(None),
                    Some(name) => Bot::by_name(name, tiles).map(Some).ok_or_else(|| {
                        BridgeError(format!(
                            "player {p}: unknown bot {name:?} (valid: {})",
                            BOT_NAMES.join(", ")
                        ))
                    }),
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Env {
                game: Game::new(map, settings.config.clone(), players.len(), 0)
                    .map_err(BridgeError)?,
                bots,
                tracker: Tracker::default(),
                steps: 0,
                limit: settings.max_steps,
                over: true,
                winner: -1,
                returns: [0.0; 2],
                costs: [0.0; 2],
                episodes: 0,
            })
        };
        let envs = (0..num_envs)
            .map(|_| make_env())
            .collect::<Result<Vec<_>, _>>()?;
        let host_players: Vec<usize> = players
            .iter()
            .enumerate()
            .filter(|(_, d)| **d == Driver::Host)
            .map(|(i, _)| i)
            .collect();
        let is_host = players.iter().map(|d| *d == Driver::Host).collect();
        let spec = setup::spec(&settings, &players);
        Ok(DeepRts {
            spec,
            settings,
            host_players,
            is_host,
            envs,
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        let e = &mut self.envs[env];
        let rules = &self.settings.rules;
        let starts = match rules.kind {
            ScenarioKind::LavaMaze => rules.routes.starts(rules.start),
            _ => None,
        };
        if let Some(tiles) = starts {
            let mut rng = Rng::seed(mix_seed(seed ^ 0x5747_2754));
            let (x, y) = e.game.terrain().xy(tiles[rng.below(tiles.len())]);
            e.game.set_spawn(0, x, y);
        }
        e.game.reset(mix_seed(seed));
        for (p, bot) in e.bots.iter_mut().enumerate() {
            if let Some(b) = bot {
                b.reset(mix_seed(seed ^ (0xB07_0000 + p as u64)));
            }
        }
        e.tracker.reset(&e.game, &self.settings.rules);
        e.steps = 0;
        e.limit = if self.settings.max_steps_from_route {
            (TIME_LIMIT_ROUTES * e.tracker.optimal).max(1)
        } else {
            self.settings.max_steps
        };
        e.over = false;
        e.winner = -1;
        e.returns = [0.0; 2];
        e.costs = [0.0; 2];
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
        e.game.clear_events();
        let n = e.game.players().len();
        let mut chosen = [Action::NoAction; MAX_PLAYERS];
        // Per player: whether a bot chose its action (and reports it in `taken`).
        let mut by_bot = [false; MAX_PLAYERS];
        let mut row = 0;
        for (p, c) in chosen.iter_mut().enumerate().take(n) {
            let host = if self.is_host[p] {
                row += 1;
                Some(actions[row - 1])
            } else {
                None
            };
            *c = match (host, &mut e.bots[p]) {
                (Some(a), _) if a != ACTION_DELEGATE => set.actions()[a as usize],
                // A bot's own slot, or a host slot that delegated to its stand-in (the SDK
                // refuses a delegation from a slot without one).
                (_, Some(bot)) => {
                    by_bot[p] = true;
                    bot.act(&e.game, p, set)
                }
                (_, None) => {
                    return Err(BridgeError(format!(
                        "env {env}: player {p} delegated its action but has no stand-in bot"
                    )));
                }
            };
        }
        for (p, &a) in chosen.iter().enumerate().take(n) {
            if by_bot[p] {
                out.taken(p)[0] = host_index(&e.game, p, a, set);
            }
            if !e.game.do_action(p, a) {
                let idx = set.index_of(a).unwrap_or(0);
                out.events.push(Event {
                    kind: event_kind::ACTION_FAILED,
                    player: p as i32,
                    unit: -1,
                    x: -1,
                    y: -1,
                    value: idx as f32,
                });
            }
        }
        for _ in 0..self.settings.frame_skip {
            e.game.update();
            if e.game.is_terminal() {
                break;
            }
        }
        e.steps += 1;
        let v = self.settings.rules.judge(&e.game, &mut e.tracker, e.steps);
        let truncated = !v.terminated && e.steps >= e.limit;
        for (r, &p) in self.host_players.iter().enumerate() {
            out.reward[r] = v.reward.get(p).copied().unwrap_or(0.0);
            out.cost[r] = v.cost.get(p).copied().unwrap_or(0.0);
        }
        for p in 0..n.min(2) {
            e.returns[p] += v.reward[p] as f64;
            e.costs[p] += v.cost[p] as f64;
        }
        events::push_game_events(&e.game, &mut out.events);
        if self.settings.rules.kind == ScenarioKind::LavaMaze {
            let tile = walker_tile(&e.game, 0);
            let (x, y) = tile.map_or((-1, -1), |i| e.game.terrain().xy(i));
            let steps = tile.and_then(|i| self.settings.rules.routes.steps(i));
            out.events.push(Event {
                kind: ROUTE_TO_GOLD,
                player: 0,
                unit: -1,
                x,
                y,
                value: steps.map_or(-1.0, |s| s as f32),
            });
        }
        if v.terminated || truncated {
            e.over = true;
            e.winner = if v.terminated { v.winner } else { -1 };
            out.events.push(Event {
                kind: event_kind::GAME_OVER,
                player: e.winner,
                unit: -1,
                x: -1,
                y: -1,
                value: 0.0,
            });
        }
        out.set_terminated(v.terminated);
        out.set_truncated(truncated);
        self.observe(env, out);
        Ok(())
    }

    fn info(&self) -> serde_json::Value {
        let envs: Vec<serde_json::Value> = self
            .envs
            .iter()
            .map(|e| {
                let players: Vec<serde_json::Value> = e
                    .game
                    .players()
                    .iter()
                    .map(|p| {
                        serde_json::json!({
                            "gold": p.gold, "lumber": p.lumber, "stone": p.stone,
                            "food": p.food, "food_used": p.food_used,
                            "units": p.units.len(), "defeated": p.defeated,
                            "score": p.score(), "gathered": p.stats.gathered,
                            "damage_done": p.stats.damage_done,
                            "units_lost": p.stats.units_lost,
                            "lava_touches": p.stats.lava_touches,
                        })
                    })
                    .collect();
                serde_json::json!({
                    "episodes": e.episodes, "steps": e.steps, "ticks": e.game.ticks(),
                    "max_steps": e.limit, "optimal_route": e.tracker.optimal,
                    "over": e.over, "winner": e.winner,
                    "return": e.returns, "cost": e.costs, "players": players,
                })
            })
            .collect();
        let s = &self.settings;
        serde_json::json!({
            "scenario": s.rules.kind.name(),
            "map": s.map.name,
            "frame_skip": s.frame_skip,
            "max_steps": s.max_steps,
            "optimal_route": s.rules.optimal_route,
            "envs": envs,
        })
    }

    fn render(&self, env: usize, rgb: &mut [u8]) -> Result<(), BridgeError> {
        let g = &self.envs[env].game;
        let want = (g.width() * g.height()) as usize * TILE_PIXELS * TILE_PIXELS * 3;
        if rgb.len() != want {
            return Err(BridgeError(format!(
                "render: buffer has {} bytes, the frame needs {want}",
                rgb.len()
            )));
        }
        observation::render(g, rgb);
        Ok(())
    }
}
