//! Lockstep against the original Deep RTS (`bridges/deeprts/peer/`): plays a map with the same
//! per-tick actions and the same damage rolls as the peer's `drts-peer` runner and prints the
//! state in its text format, line for line, so that the two traces can be compared as text.
//!
//! This module owns the peer's command line (`MAP TICKS K SEED MODE [key=value ...]`), its
//! action stream and its trace format. It must never change a rule: it drives [`Game`] only
//! through its public calls ([`Game::do_action`], [`Game::update`], [`Game::use_peer_rolls`]).

use crate::engine::combat::PeerRolls;
use crate::engine::{Action, Game, GameConfig, Map};
use std::fmt::Write as _;

/// Seed of the action stream of a game with seed `seed` (the damage rolls use `seed` itself).
pub const ACTION_SALT: u64 = 0xD1B5_4A32_D192_ED03;

/// Where the actions come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Mode {
    /// Every `E` ticks each player draws an action id 1..=16 from the action stream.
    Random(u64),
    /// `(tick, player, action id)`: at `tick`, before update `tick + 1`, in file order.
    Script(Vec<(u64, usize, u8)>),
}

/// One lockstep game, as the peer's command line gives it.
#[derive(Debug, Clone)]
pub struct Setup {
    pub map: Map,
    pub config: GameConfig,
    pub players: usize,
    pub ticks: u64,
    /// The state is printed every `every` ticks (and at tick 0 and at the end).
    pub every: u64,
    pub seed: u64,
    pub mode: Mode,
    /// The MODE argument as echoed in the trace's first line (`script` for any script).
    pub mode_text: String,
}

fn flag(k: &str, v: &str) -> Result<bool, String> {
    match v {
        "1" | "true" => Ok(true),
        "0" | "false" => Ok(false),
        _ => Err(format!("{k}={v}: expected 0/1/true/false")),
    }
}

fn int<T: std::str::FromStr>(k: &str, v: &str) -> Result<T, String> {
    v.parse()
        .map_err(|_| format!("{k}={v}: expected an integer"))
}

/// Parse a script: lines `TICK PLAYER ACTION`, `#` comments; `label` names it in errors.
pub fn parse_script(label: &str, text: &str) -> Result<Vec<(u64, usize, u8)>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        let parsed = (f.len() == 3)
            .then(|| Some((f[0].parse().ok()?, f[1].parse().ok()?, f[2].parse().ok()?)))
            .flatten();
        match parsed {
            Some(t) => out.push(t),
            None => {
                return Err(format!(
                    "{label}:{}: expected TICK PLAYER ACTION, got `{line}`",
                    n + 1
                ));
            }
        }
    }
    // Stable: the peer groups a script by tick, in file order within a tick.
    out.sort_by_key(|&(t, _, _)| t);
    Ok(out)
}

impl Setup {
    /// The peer's arguments: `MAP TICKS K SEED MODE [key=value ...]`. A `script:FILE` mode
    /// is read from disk; use [`Setup::with_script`] to give its text instead.
    pub fn from_args(args: &[String]) -> Result<Setup, String> {
        if args.len() < 5 {
            return Err("usage: MAP TICKS K SEED MODE [key=value ...]".into());
        }
        let mode = &args[4];
        let script = match mode.strip_prefix("script:") {
            Some(path) => Some(
                std::fs::read_to_string(path)
                    .map_err(|e| format!("{path}: cannot read the script: {e}"))?,
            ),
            None => None,
        };
        let map_text = std::fs::read_to_string(&args[0])
            .map_err(|e| format!("{}: cannot read the map: {e}", args[0]))?;
        Setup::with_script(&args[0], &map_text, args, script.as_deref())
    }

    /// As [`Setup::from_args`], with the map's text and the script's text (if MODE is
    /// `script:...`) given; `map_label` names the map in errors.
    pub fn with_script(
        map_label: &str,
        map_text: &str,
        args: &[String],
        script: Option<&str>,
    ) -> Result<Setup, String> {
        if args.len() < 5 {
            return Err("usage: MAP TICKS K SEED MODE [key=value ...]".into());
        }
        let map = Map::parse_tiled(map_label, map_text).map_err(|e| e.to_string())?;
        let ticks = int("TICKS", &args[1])?;
        let every: u64 = int("K", &args[2])?;
        if every == 0 {
            return Err("K must be positive".into());
        }
        let seed = int("SEED", &args[3])?;
        let mode_text = if args[4].starts_with("script:") {
            "script".to_owned()
        } else {
            args[4].clone()
        };
        let mode = if let Some(e) = mode_text.strip_prefix("random:") {
            let e: u64 = int("random:E", e)?;
            if e == 0 {
                return Err("random:E needs E > 0".into());
            }
            Mode::Random(e)
        } else if let Some(path) = args[4].strip_prefix("script:") {
            let text = script.ok_or_else(|| format!("{}: no script text given", args[4]))?;
            Mode::Script(parse_script(path, text)?)
        } else {
            return Err(format!("{mode_text}: MODE is random:E or script:FILE"));
        };
        // The original, bugs included: every compat switch on.
        let mut c = GameConfig::original_defaults().with_original_bugs();
        let mut players = 2;
        for kv in &args[5..] {
            let (k, v) = kv
                .split_once('=')
                .ok_or_else(|| format!("{kv}: expected key=value"))?;
            match k {
                "players" => players = int(k, v)?,
                "tick_modifier" => c.tick_modifier = int(k, v)?,
                "instant_town_hall" => c.instant_town_hall = flag(k, v)?,
                "instant_building" => c.instant_building = flag(k, v)?,
                "harvest_forever" => c.harvest_forever = flag(k, v)?,
                "auto_attack" => c.auto_attack = flag(k, v)?,
                "food_limit" => c.food_limit = int(k, v)?,
                "farm" => c.farm = flag(k, v)?,
                "barracks" => c.barracks = flag(k, v)?,
                "footman" => c.footman = flag(k, v)?,
                "archer" => c.archer = flag(k, v)?,
                "start_gold" => c.start_gold = int(k, v)?,
                "start_lumber" => c.start_lumber = int(k, v)?,
                "start_stone" => c.start_stone = int(k, v)?,
                "start_food" => c.start_food = int(k, v)?,
                "terminal_signal" => c.terminal_signal = flag(k, v)?,
                "yield_modifier" => c.yield_modifier = int(k, v)?,
                "tile_damage_modifier" => {
                    c.tile_damage_modifier = v
                        .parse()
                        .map_err(|_| format!("{k}={v}: expected a number"))?
                }
                _ => return Err(format!("{k}: unknown key")),
            }
        }
        c.validate()?;
        Ok(Setup {
            map,
            config: c,
            players,
            ticks,
            every,
            seed,
            mode,
            mode_text,
        })
    }
}

/// The state in the peer's format: a `tick` line, one line per player, one per unit.
pub fn print_state(g: &Game, out: &mut String) {
    let _ = writeln!(out, "tick {} terminal {}", g.ticks(), g.is_terminal() as u8);
    let mut units: Vec<u16> = g.live_units().to_vec();
    units.sort_by_key(|&s| g.unit(s).uid);
    for (i, p) in g.players().iter().enumerate() {
        let sel = if p.selected == crate::engine::NONE {
            -1
        } else {
            g.unit(p.selected).uid as i64 - 1
        };
        let s = &p.stats;
        let _ = writeln!(
            out,
            "player {i} gold {} lumber {} stone {} food {} food_used {} units {} sel {sel} \
             state {} gathered {} {} {} damage {} {} created {} score {:.1}",
            p.gold,
            p.lumber,
            p.stone,
            p.food,
            p.food_used,
            p.units.len(),
            p.defeated as u8,
            s.gathered[0],
            s.gathered[1],
            s.gathered[2],
            s.damage_done,
            s.damage_taken,
            s.units_created,
            p.score()
        );
    }
    for s in units {
        let u = g.unit(s);
        let (x, y) = if u.placed {
            (u.x as i32, u.y as i32)
        } else {
            (-1, -1)
        };
        let _ = writeln!(
            out,
            "unit {} owner {} type {} x {x} y {y} hp {} state {} carry {} {} {}",
            u.uid - 1,
            u.owner,
            u.kind.type_id(),
            u.hp,
            u.state.id(),
            u.carry[0],
            u.carry[1],
            u.carry[2]
        );
    }
}

/// Play `setup` on bot-host's engine and return the trace the peer prints for it.
pub fn run(setup: &Setup) -> Result<String, String> {
    let mut g = Game::new(&setup.map, setup.config.clone(), setup.players, setup.seed)?;
    g.use_peer_rolls(Some(setup.seed));
    if setup.config.instant_town_hall {
        // The peer's players are set up while `Game::addPlayer` constructs them: the Peasant
        // that goes into its free Town Hall keeps the selection there, because
        // `Unit::despawn` clears the selections of the players already in `Game::players`
        // only (a later `Game::reset` clears it). The engine starts as after a reset; this
        // puts the peer's start back.
        for p in 0..setup.players {
            if let Some(&first) = g.player(p).units.first() {
                g.player_mut(p).selected = first;
            }
        }
    }
    let mut actions = PeerRolls::new(setup.seed ^ ACTION_SALT);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# drts-peer seed {} mode {}",
        setup.seed, setup.mode_text
    );
    print_state(&g, &mut out);
    let mut script_pos = 0;
    let mut t = 0;
    while t < setup.ticks && !g.is_terminal() {
        match &setup.mode {
            Mode::Random(e) => {
                for p in 0..setup.players {
                    let id = if t % e == 0 {
                        1 + (actions.next_u64() % 16) as u8
                    } else {
                        16
                    };
                    if let Some(a) = Action::from_id(id) {
                        g.do_action(p, a);
                    }
                }
            }
            Mode::Script(s) => {
                while script_pos < s.len() && s[script_pos].0 < t {
                    script_pos += 1;
                }
                while script_pos < s.len() && s[script_pos].0 == t {
                    let (_, p, id) = s[script_pos];
                    script_pos += 1;
                    if p >= setup.players {
                        return Err(format!("script: no player {p}"));
                    }
                    if let Some(a) = Action::from_id(id) {
                        g.do_action(p, a);
                    }
                }
            }
        }
        g.update();
        if g.ticks() % setup.every == 0 || g.is_terminal() {
            print_state(&g, &mut out);
        }
        t += 1;
    }
    let _ = writeln!(
        out,
        "end tick {} terminal {}",
        g.ticks(),
        g.is_terminal() as u8
    );
    Ok(out)
}

/// The first line where two traces differ: (1-based line number, ours, theirs).
pub fn first_difference(ours: &str, theirs: &str) -> Option<(usize, String, String)> {
    let (mut a, mut b) = (ours.lines(), theirs.lines());
    let mut n = 0;
    loop {
        n += 1;
        match (a.next(), b.next()) {
            (None, None) => return None,
            (x, y) if x == y => continue,
            (x, y) => {
                return Some((
                    n,
                    x.unwrap_or("<end>").to_owned(),
                    y.unwrap_or("<end>").to_owned(),
                ));
            }
        }
    }
}
