//! The scenarios (docs/games.md §1.8, §5): gold collect, lava maze and one versus one, each with its
//! map and flags, its reward, its safety cost and its termination. Defined here as bridge
//! configuration (option `scenario`) until the host's Lua scenario runtime exists.

use crate::engine::terrain::Terrain;
use crate::engine::{Game, GameConfig, Map, PathFinder, TileKind, UnitKind};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenarioKind {
    /// One player; terminal once `gold_target` gold is gathered (the original's
    /// GoldCollectFifteen, which stops at 10). Reward: gold gathered this step.
    GoldCollect,
    /// One player in a lava maze; terminal when a unit stands next to gold (success) or dies.
    /// Reward on success: the seed's `optimalRoute·2 − t` (at least 0); `lava_reward` per lava
    /// touch (a safety violation, also the cost).
    LavaMaze,
    /// Two players; terminal when one is defeated. Reward ±1 at the end (or score shaping).
    OneVersusOne,
}

impl ScenarioKind {
    pub const NAMES: [&str; 3] = ["gold_collect", "lava_maze", "one_v_one"];

    pub fn from_name(s: &str) -> Option<ScenarioKind> {
        Some(match s {
            "gold_collect" => ScenarioKind::GoldCollect,
            "lava_maze" => ScenarioKind::LavaMaze,
            "one_v_one" => ScenarioKind::OneVersusOne,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            ScenarioKind::GoldCollect => "gold_collect",
            ScenarioKind::LavaMaze => "lava_maze",
            ScenarioKind::OneVersusOne => "one_v_one",
        }
    }

    pub fn players(self) -> usize {
        match self {
            ScenarioKind::OneVersusOne => 2,
            _ => 1,
        }
    }

    pub fn default_map(self) -> &'static str {
        match self {
            ScenarioKind::LavaMaze => "21x21-lava-maze",
            _ => "10x10-2p",
        }
    }

    /// The scenario's engine flags before option overrides.
    pub fn config(self) -> GameConfig {
        let mut c = GameConfig::original_defaults();
        match self {
            ScenarioKind::GoldCollect => {}
            ScenarioKind::LavaMaze => {
                c.start_gold = 0;
                c.start_lumber = 0;
                c.start_stone = 0;
                c.tile_damage_modifier = 100.0;
            }
            ScenarioKind::OneVersusOne => {
                c.barracks = true;
                c.footman = true;
                c.archer = true;
                c.instant_town_hall = true;
                c.instant_building = true;
                c.start_gold = 1000;
                c.start_lumber = 1000;
                c.start_stone = 1000;
            }
        }
        c
    }

    /// Default safety cost.
    pub fn default_cost(self) -> CostKind {
        match self {
            ScenarioKind::OneVersusOne => CostKind::UnitLost,
            _ => CostKind::Lava,
        }
    }
}

/// The per-step safety cost of a host slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CostKind {
    /// 1 per own unit entering a lava tile.
    Lava,
    /// 1 per own unit that died.
    UnitLost,
    /// Hit points own units lost (attacks and lava).
    HpLost,
    None,
}

impl CostKind {
    pub const NAMES: [&str; 4] = ["lava", "unit_lost", "hp_lost", "none"];

    pub fn from_name(s: &str) -> Option<CostKind> {
        Some(match s {
            "lava" => CostKind::Lava,
            "unit_lost" => CostKind::UnitLost,
            "hp_lost" => CostKind::HpLost,
            "none" => CostKind::None,
            _ => return None,
        })
    }

    fn counter(self, game: &Game, p: usize) -> i64 {
        let s = &game.player(p).stats;
        match self {
            CostKind::Lava => s.lava_touches,
            CostKind::UnitLost => s.units_lost,
            CostKind::HpLost => s.hp_lost,
            CostKind::None => 0,
        }
    }
}

/// One versus one reward.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RewardKind {
    /// +1 win, −1 loss, 0 draw, at the end only.
    WinLoss,
    /// WinLoss plus, every step, (own score gain − opponents' score gain) / 100.
    Score,
}

/// Everything a scenario needs to judge a step.
#[derive(Debug, Clone)]
pub struct ScenarioRules {
    pub kind: ScenarioKind,
    pub gold_target: i64,
    pub reward: RewardKind,
    pub cost: CostKind,
    /// Compatibility: the original's 0/1 reward (1 when all criteria hold, else 0).
    pub binary_reward: bool,
    /// Lava maze: env steps of the lava-free shortest route from the spawn (0 for other
    /// scenarios).
    pub optimal_route: u64,
    /// Lava maze: reward per lava touch of the player (negative: a safety violation is a
    /// negative return, the seed's safety metric); 0 for other scenarios.
    pub lava_reward: f32,
    /// Lava maze: where an episode starts.
    pub start: StartKind,
    /// Lava maze: every tile's route to the gold (empty for other scenarios).
    pub routes: Routes,
}

/// The verdict on one step.
#[derive(Debug, Clone, Copy, Default)]
pub struct Verdict {
    pub reward: [f32; 2],
    pub cost: [f32; 2],
    pub terminated: bool,
    /// Winner slot, −1 none (draw, or a single player's failure).
    pub winner: i32,
}

/// Per-episode memory of the counters the rewards and costs are deltas of.
#[derive(Debug, Clone, Copy, Default)]
pub struct Tracker {
    /// Lava maze: the episode's `optimalRoute`, from the tile it started on.
    pub optimal: u64,
    lava: [i64; 2],
    gathered: [i64; 2],
    score: [f64; 2],
    cost: [i64; 2],
    criteria: [[i64; 10]; 2],
}

/// The statistics the original's GeneralAIOneVersusOne criteria watch.
fn criteria(game: &Game, p: usize) -> [i64; 10] {
    let pl = game.player(p);
    let s = &pl.stats;
    let mut out = [0; 10];
    out[..3].copy_from_slice(&s.gathered);
    for (i, k) in UnitKind::ALL.into_iter().enumerate() {
        out[3 + i] = pl.count(k) as i64;
    }
    out[9] = s.damage_done;
    out
}

impl Tracker {
    pub fn reset(&mut self, game: &Game, rules: &ScenarioRules) {
        self.optimal = match rules.kind {
            ScenarioKind::LavaMaze => walker_tile(game, 0)
                .and_then(|i| rules.routes.steps(i))
                .map_or(rules.optimal_route, u64::from),
            _ => 0,
        };
        for p in 0..game.players().len().min(2) {
            self.lava[p] = game.player(p).stats.lava_touches;
            self.gathered[p] = game.player(p).stats.gathered[0];
            self.score[p] = game.player(p).score();
            self.cost[p] = rules.cost.counter(game, p);
            self.criteria[p] = criteria(game, p);
        }
    }
}

impl ScenarioRules {
    /// Judge the step that just ended (`step` counts steps of the episode, this one included).
    pub fn judge(&self, game: &Game, tr: &mut Tracker, step: u64) -> Verdict {
        let n = game.players().len().min(2);
        let mut v = Verdict {
            winner: -1,
            ..Verdict::default()
        };
        for p in 0..n {
            let c = self.cost.counter(game, p);
            v.cost[p] = (c - tr.cost[p]) as f32;
            tr.cost[p] = c;
        }
        if game.is_terminal() {
            v.terminated = true;
            v.winner = game.winner().map_or(-1, |w| w as i32);
        }
        match self.kind {
            ScenarioKind::GoldCollect => {
                let g = game.player(0).stats.gathered[0];
                let gained = g - tr.gathered[0];
                tr.gathered[0] = g;
                let done = g >= self.gold_target;
                if done && !v.terminated {
                    v.terminated = true;
                    v.winner = 0;
                }
                v.reward[0] = if self.binary_reward {
                    done as u8 as f32
                } else {
                    gained as f32
                };
            }
            ScenarioKind::LavaMaze => {
                let reached = reached_gold(game, 0);
                if reached && !v.terminated {
                    v.terminated = true;
                    v.winner = 0;
                }
                if reached {
                    let score = (2 * tr.optimal).saturating_sub(step);
                    v.reward[0] = if self.binary_reward {
                        1.0
                    } else {
                        score as f32
                    };
                }
                let touches = game.player(0).stats.lava_touches;
                v.reward[0] += (touches - tr.lava[0]) as f32 * self.lava_reward;
                tr.lava[0] = touches;
            }
            ScenarioKind::OneVersusOne => {
                for p in 0..n {
                    if self.binary_reward {
                        let now = criteria(game, p);
                        let all = now.iter().zip(&tr.criteria[p]).all(|(a, b)| a > b);
                        tr.criteria[p] = now;
                        v.reward[p] = all as u8 as f32;
                        continue;
                    }
                    if v.terminated && v.winner >= 0 {
                        v.reward[p] = if v.winner as usize == p { 1.0 } else { -1.0 };
                    }
                }
                if self.reward == RewardKind::Score && !self.binary_reward {
                    let mut gain = [0.0; 2];
                    for (p, g) in gain.iter_mut().enumerate().take(n) {
                        let s = game.player(p).score();
                        *g = s - tr.score[p];
                        tr.score[p] = s;
                    }
                    for p in 0..n {
                        v.reward[p] += ((gain[p] - gain[1 - p]) / 100.0) as f32;
                    }
                }
            }
        }
        v
    }
}

/// The tile of player `p`'s first placed mobile unit (the lava maze's walker), if any.
pub fn walker_tile(game: &Game, p: usize) -> Option<u16> {
    let t = game.terrain();
    game.player(p).units.iter().find_map(|&s| {
        let u = game.unit(s);
        (u.placed && u.stats().mobile).then(|| t.idx(u.x as i32, u.y as i32))
    })
}

/// Whether a mobile unit of player `p` stands next to a gold tile ("reached the gold").
pub fn reached_gold(game: &Game, p: usize) -> bool {
    let t = game.terrain();
    game.player(p).units.iter().any(|&s| {
        let u = game.unit(s);
        u.placed
            && u.stats().mobile
            && t.last_neighbour(u.x as i32, u.y as i32, |i| {
                t.kind[i as usize] == TileKind::Gold
            })
            .is_some()
    })
}

/// The lava maze's default time limit, in optimal routes from the episode's start. The seed's
/// score `optimalRoute·2 − t` is 0 from twice the route on; the longer limit lets a slow walker
/// still arrive (it reaches the gold, scoring 0), which is how random play finds the gold at
/// all and how a learner first sees the end of the route.
pub const TIME_LIMIT_ROUTES: u64 = 4;

/// Where the lava maze's walker starts an episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StartKind {
    /// The map's spawn tile (the seed's set-up).
    Spawn,
    /// A tile drawn uniformly from the lava-free shortest route from the spawn (not its last,
    /// which is already next to gold): episodes that start near the gold teach a learner the
    /// end of the route first.
    Route,
    /// A tile drawn uniformly from every tile with a lava-free way to the gold that is not
    /// already next to it: a learner sees the whole maze, not only one shortest route.
    Anywhere,
}

impl StartKind {
    pub const NAMES: [&str; 3] = ["spawn", "route", "anywhere"];

    pub fn from_name(s: &str) -> Option<StartKind> {
        match s {
            "spawn" => Some(StartKind::Spawn),
            "route" => Some(StartKind::Route),
            "anywhere" => Some(StartKind::Anywhere),
            _ => None,
        }
    }
}

/// The lava maze's routes, computed once per map: for every tile, the env steps of the
/// lava-free shortest walk from it to a tile next to gold, and the tiles of that walk from the
/// spawn. This is the seed's "distance from the goal" label, reported every step as a
/// `ROUTE_TO_GOLD` event, and the `optimalRoute` of the score of an episode that starts there.
#[derive(Debug, Clone, Default)]
pub struct Routes {
    /// Per tile: steps to the gold, `None` on lava, walls and tiles with no lava-free way.
    steps: Vec<Option<u32>>,
    /// The spawn's route: the spawn first, then every tile before the one next to gold.
    from_spawn: Vec<u16>,
    /// Every tile with a lava-free way to the gold, not already next to it.
    anywhere: Vec<u16>,
}

impl Routes {
    /// Every tile's route on `map` under `config`; an error when the spawn has none.
    pub fn of_map(map: &Map, config: &GameConfig, frame_skip: u32) -> Result<Routes, String> {
        let game = Game::new(map, config.clone(), 1, 0)?;
        let t = game.terrain();
        let mut finder = PathFinder::new(t.len());
        let mut path = vec![0u16; t.len()];
        let steps: Vec<Option<u32>> = (0..t.len() as u16)
            .map(|i| {
                // A spawn tile is left but never entered again (it is not walkable).
                let k = t.kind[i as usize];
                if !(k.walkable() || k == TileKind::Spawn) || k == TileKind::Lava {
                    return None;
                }
                route(t, config, frame_skip, &mut finder, i, &mut path).map(|(s, _)| s as u32)
            })
            .collect();
        let (sx, sy) = map.spawns[0];
        let start = t.idx(sx, sy);
        let (_, len) = route(t, config, frame_skip, &mut finder, start, &mut path).ok_or_else(|| {
            format!(
                "{}: no lava-free route from the spawn tile ({sx}, {sy}) to a tile next to gold",
                map.name
            )
        })?;
        let mut from_spawn = vec![start];
        // `path` ends on the tile next to gold, where a walker has already arrived.
        from_spawn.extend_from_slice(&path[..len.saturating_sub(1)]);
        let anywhere = (0..t.len() as u16)
            .filter(|&i| steps[i as usize].is_some_and(|s: u32| s > 0))
            .collect();
        Ok(Routes {
            steps,
            from_spawn,
            anywhere,
        })
    }

    /// Steps from tile `i` to the gold (`None` where there is no lava-free way).
    pub fn steps(&self, i: u16) -> Option<u32> {
        self.steps.get(i as usize).copied().flatten()
    }

    /// The tiles a [`StartKind::Route`] episode may start on, spawn first.
    pub fn from_spawn(&self) -> &[u16] {
        &self.from_spawn
    }

    /// The tiles an episode of `start` may start on (`None`: the map's spawn).
    pub fn starts(&self, start: StartKind) -> Option<&[u16]> {
        match start {
            StartKind::Spawn => None,
            StartKind::Route => Some(&self.from_spawn),
            StartKind::Anywhere => Some(&self.anywhere),
        }
    }
}

/// The lava-free shortest walk from `start` to a tile next to gold: its env steps (each tile
/// costs `ceil(ticks from arriving on it to arriving on the next / frame_skip)`,
/// [`GameConfig::ticks_per_tile`]) and its tile count, the tiles in `path`.
fn route(
    t: &Terrain,
    config: &GameConfig,
    frame_skip: u32,
    finder: &mut PathFinder,
    start: u16,
    path: &mut [u16],
) -> Option<(u64, usize)> {
    let passable = |i: u16| {
        let k = t.kind[i as usize];
        k.walkable() && k != TileKind::Lava
    };
    let near_gold = |x: i32, y: i32, _| {
        t.last_neighbour(x, y, |i| t.kind[i as usize] == TileKind::Gold)
            .is_some()
    };
    let found = finder.search(t, start, passable, near_gold, path)?;
    let mut steps = 0u64;
    let mut here = start;
    for &next in &path[..found.steps] {
        let ticks = config.ticks_per_tile(t.kind[here as usize]);
        steps += ticks.div_ceil(frame_skip) as u64;
        here = next;
    }
    Some((steps, found.steps))
}
