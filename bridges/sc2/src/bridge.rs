//! The `Bridge` impl: a thin adapter from the SDK's pool calls to [`Session`]s, run on a
//! current-thread tokio runtime the pool owns (`block_on` in `reset` and `step`).
//!
//! Line-up (game order): slot 0 is ours (`host`, or one of [`BOTS`]), slot 1 is the game's
//! side: the built-in AI (`race`/`enemy_race`/`difficulty`/`ai_build`) or the ladder opponent.
//! It is named `external`; the host's default opponent `random` is read as the same (the
//! computer's race is `enemy_race`, default random). Missing line-up = [host, external].
//!
//! A host slot 0 with a stand-in bot (`stand_ins`) is played by it on every step whose action
//! row starts with `ACTION_DELEGATE`. The bots choose the host's own `[function, x, y, x2, y2]`
//! row, so `taken` reports exactly what they chose; the game's side stays unknown.

use bot_host_sdk::{
    ACTION_DELEGATE, ActionLayout, ActionSpec, BridgeError, Config, Describe, Driver, Dtype,
    EnvOut, EnvSpec, Event, Planes, PlanesSpec, PlayerSlot, VectorSpec, event_kind,
};

use crate::actions::{self, FUNCTIONS};
use crate::bots::{BOTS, Bot, Kind};
use crate::game::{self, Outcome, Session};
use crate::observation::{self, PLANES, VECTOR};
use crate::proto::ResponseObservation;
use crate::settings::{Interface, Settings, Source};

const MAX_EVENTS: usize = 16;

/// One environment: its game session and the state the adapter keeps between steps.
#[derive(Debug)]
struct Env {
    session: Option<Session>,
    planes: Vec<u8>,
    fmask: [u8; 6],
    last: ResponseObservation,
    last_score: i32,
    last_army: u32,
    steps: u64,
    done: bool,
    bot: Option<Bot>,
    selection: Vec<u64>,
    decision: [i32; 5],
}

/// The SC2 bridge's pool.
#[derive(Debug)]
pub struct Sc2 {
    spec: EnvSpec,
    settings: Settings,
    rt: tokio::runtime::Runtime,
    envs: Vec<Env>,
    /// The bot of slot 0: its own driver, or the host slot's stand-in.
    agent_bot: Option<Kind>,
    /// Slot 0 is the host's, and `agent_bot` its stand-in.
    stand_in: bool,
}

fn lineup(players: Option<&[Driver]>) -> Result<(Vec<PlayerSlot>, Option<Kind>), BridgeError> {
    let default = [Driver::Host, Driver::External];
    let players = players.unwrap_or(&default);
    if players.len() != 2 {
        bot_host_sdk::bridge_bail!(
            "sc2 has 2 player slots (ours, then the game's side `external`), got {} ({:?})",
            players.len(),
            players
        );
    }
    let agent = match &players[0] {
        Driver::Host => None,
        Driver::Bridge(b) => Some(Kind::from_name(b).ok_or_else(|| {
            BridgeError(format!(
                "player slot 0: unknown bot `{b}` (known: {}, or host)",
                BOTS.join(", ")
            ))
        })?),
        Driver::External => bot_host_sdk::bridge_bail!(
            "player slot 0 is our player: it needs `host` or a bot ({}), not `external`",
            BOTS.join(", ")
        ),
    };
    match &players[1] {
        Driver::External => {}
        Driver::Bridge(b) if b == "random" => {}
        other => bot_host_sdk::bridge_bail!(
            "player slot 1 is the game's side (built-in AI or ladder opponent): it must be \
             `external` (or the host's default opponent `random`), not {other:?}; pass --opponent external"
        ),
    }
    let slots = vec![
        PlayerSlot {
            name: "sc2_agent".into(),
            driver: players[0].clone(),
        },
        PlayerSlot {
            name: "sc2_opponent".into(),
            driver: Driver::External,
        },
    ];
    Ok((slots, agent))
}

impl bot_host_sdk::Bridge for Sc2 {
    fn describe() -> Describe {
        let mut bots: Vec<String> = BOTS.iter().map(|s| (*s).to_owned()).collect();
        bots.push("external".into());
        Describe {
            name: "sc2".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "StarCraft II through Blizzard's SC2 API: launch or --connect, \
                          local games vs the built-in AI, AI Arena ladder mode, PySC2 feature \
                          layers and mini-games"
                .into(),
            bots,
            best: "scripted".into(),
            maps: crate::maps::MiniGame::ALL
                .iter()
                .map(|m| m.name().to_owned())
                .collect(),
            options: bot_host_sdk::options::describe(crate::settings::OPTIONS),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let settings = Settings::from_config(config)?;
        if num_envs != 1 && settings.source != Source::Launch {
            bot_host_sdk::bridge_bail!(
                "a pool of {num_envs} envs: an SC2 server accepts one client, so --connect and \
                 ladder mode take exactly 1 env"
            );
        }
        let (players, own_bot) = lineup(config.players.as_deref())?;
        // Only a configured stand-in is built, so other line-ups draw the same streams.
        let stand_in = match config.stand_in(0) {
            None => None,
            Some(name) => Some(Kind::from_name(name).ok_or_else(|| {
                BridgeError(format!(
                    "stand_ins[0]: `{name}` cannot play our slot (known: {})",
                    BOTS.join(", ")
                ))
            })?),
        };
        let agent_bot = own_bot.or(stand_in);
        let r = settings.resolution;
        let spec = EnvSpec {
            name: "sc2".into(),
            players,
            planes: PlanesSpec {
                channels: PLANES.len(),
                height: r,
                width: r,
                dtype: Dtype::U8,
                low: 0.0,
                high: 255.0,
                names: PLANES.iter().map(|s| (*s).to_owned()).collect(),
            },
            vector: VectorSpec {
                names: VECTOR.iter().map(|v| v.0.to_owned()).collect(),
                low: VECTOR.iter().map(|v| v.1).collect(),
                high: VECTOR.iter().map(|v| v.2).collect(),
            },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![
                    FUNCTIONS.len() as u32,
                    r as u32,
                    r as u32,
                    r as u32,
                    r as u32,
                ],
                cells: 1,
                // Function names; the four screen coordinates are plain numbers.
                names: vec![
                    FUNCTIONS.iter().map(|s| (*s).to_owned()).collect(),
                    Vec::new(),
                    Vec::new(),
                    Vec::new(),
                    Vec::new(),
                ],
            },
            max_events_per_step: MAX_EVENTS,
            max_episode_steps: settings.max_steps,
            render: None,
        };
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| BridgeError(format!("cannot start the tokio runtime: {e}")))?;
        let envs = (0..num_envs)
            .map(|_| Env {
                session: None,
                planes: vec![0; PLANES.len() * r * r],
                fmask: [1, 0, 0, 0, 1, 1],
                last: ResponseObservation::default(),
                last_score: 0,
                last_army: 0,
                steps: 0,
                done: true,
                bot: None,
                selection: Vec::new(),
                decision: [0; 5],
            })
            .collect();
        Ok(Sc2 {
            spec,
            settings,
            rt,
            envs,
            agent_bot,
            stand_in: stand_in.is_some(),
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        let s = &self.settings;
        let e = &mut self.envs[env];
        e.done = true;
        let result = self.rt.block_on(async {
            if e.session.is_none() {
                e.session = Some(game::open(s).await?);
            }
            let session = e.session.as_mut().expect("opened above");
            session.start_game(s, seed).await
        });
        let obs = match result {
            Ok(o) => o,
            Err(err) => {
                e.session = None;
                return Err(BridgeError(format!("env {env}: reset: {err}")));
            }
        };
        e.steps = 0;
        e.done = false;
        e.selection.clear();
        e.bot = self.agent_bot.map(|k| Bot::new(k, seed));
        let o = game::observation_of(&obs);
        e.last_score = o.score.as_ref().and_then(|x| x.score).unwrap_or(0);
        e.last_army = o.player_common.and_then(|p| p.army_count).unwrap_or(0);
        e.last = obs;
        absorb(s, e, out, 0);
        Ok(())
    }

    fn step(
        &mut self,
        env: usize,
        actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError> {
        let s = &self.settings;
        let r = s.resolution;
        let e = &mut self.envs[env];
        // The SDK refuses to step a finished episode, but not one whose last step failed
        // (its session is gone): that one is refused here.
        if e.done {
            bot_host_sdk::bridge_bail!(
                "env {env}: no game in progress (its last step failed); reset it first"
            );
        }
        let delegated = self.stand_in && actions[0] == ACTION_DELEGATE;
        match &mut e.bot {
            Some(bot) if delegated || !self.stand_in => {
                bot.act(s.mini_game, &e.planes, r, &e.fmask, &mut e.decision);
                out.taken(0).copy_from_slice(&e.decision);
            }
            _ => e.decision.copy_from_slice(&actions[..5]),
        }
        let o = game::observation_of(&e.last);
        let session = e.session.as_mut().expect("a live episode has a session");
        let action = match s.interface {
            Interface::Features => actions::features_action(&e.decision, o),
            Interface::Raw => actions::raw_action(
                &e.decision,
                r,
                &session.area,
                o,
                &session.not_army,
                &mut e.selection,
            ),
        };
        let result = self
            .rt
            .block_on(session.advance(s, action.into_iter().collect()));
        let (obs, failed) = match result {
            Ok(x) => x,
            Err(err) => {
                e.done = true;
                e.session = None;
                return Err(BridgeError(format!("env {env}: step: {err}")));
            }
        };
        e.last = obs;
        e.steps += 1;
        if failed > 0 {
            out.events.push(Event {
                kind: event_kind::ACTION_FAILED,
                player: 0,
                unit: -1,
                x: -1,
                y: -1,
                value: e.decision[0] as f32,
            });
        }
        absorb(s, e, out, 0);
        let outcome = e.session.as_ref().and_then(|x| x.outcome(&e.last));
        if let Some(outcome) = outcome {
            e.done = true;
            let winner = match outcome {
                Outcome::Victory => 0,
                Outcome::Defeat => 1,
                Outcome::Tie | Outcome::Undecided => -1,
            };
            out.events.push(Event {
                kind: event_kind::GAME_OVER,
                player: winner,
                unit: -1,
                x: -1,
                y: -1,
                value: e.last_score as f32,
            });
            if s.mini_game.is_none() && out.host_slots() > 0 {
                *out.slot(0).reward += match outcome {
                    Outcome::Victory => 1.0,
                    Outcome::Defeat => -1.0,
                    _ => 0.0,
                };
            }
            if outcome == Outcome::Undecided {
                out.set_truncated(true);
            } else {
                out.set_terminated(true);
            }
            let session = e.session.as_mut().expect("checked above");
            if let Err(err) = self.rt.block_on(session.finish(s)) {
                return Err(BridgeError(format!("env {env}: after the game: {err}")));
            }
        } else if s.max_steps.is_some_and(|m| e.steps >= m) {
            e.done = true;
            out.set_truncated(true);
        }
        Ok(())
    }

    fn info(&self) -> serde_json::Value {
        let envs: Vec<serde_json::Value> = self
            .envs
            .iter()
            .map(|e| match &e.session {
                None => serde_json::json!({ "connected": false }),
                Some(s) => serde_json::json!({
                    "connected": true,
                    "url": s.client.url(),
                    "status": s.client.status().map(|x| x.as_str_name()),
                    "game_version": s.version.game_version,
                    "data_version": s.version.data_version,
                    "base_build": s.version.base_build,
                    "player_id": s.player_id,
                    "games": s.games,
                    "game_loop": s.last_loop,
                }),
            })
            .collect();
        serde_json::json!({ "envs": envs })
    }
}

/// Write the observation, mask, vector, reward, cost and events of `e.last` into `out`.
fn absorb(s: &Settings, e: &mut Env, out: &mut EnvOut<'_>, slot: usize) {
    let r = s.resolution;
    let o = game::observation_of(&e.last);
    match s.interface {
        Interface::Features => {
            observation::features(&mut e.planes, r, o);
            actions::features_mask(&mut e.fmask, o);
        }
        Interface::Raw => {
            actions::prune_selection(&mut e.selection, o);
            let area = e
                .session
                .as_ref()
                .map(|x| x.area)
                .unwrap_or(observation::Area {
                    x0: 0.0,
                    y0: 0.0,
                    x1: 64.0,
                    y1: 64.0,
                });
            observation::raw(&mut e.planes, r, &area, o, &e.selection);
            let not_army = e.session.as_ref().map(|x| &x.not_army);
            let has_army = o.raw_data.iter().flat_map(|x| x.units.iter()).any(|u| {
                u.alliance == Some(1)
                    && not_army.is_none_or(|n| n.is_army(u.unit_type.unwrap_or(0)))
            });
            actions::raw_mask(&mut e.fmask, has_army, !e.selection.is_empty());
        }
    }
    let score = o
        .score
        .as_ref()
        .and_then(|x| x.score)
        .unwrap_or(e.last_score);
    let army = o.player_common.and_then(|p| p.army_count).unwrap_or(0);
    if let Some(raw) = &o.raw_data
        && let Some(ev) = &raw.event
    {
        for &tag in ev.dead_units.iter().take(MAX_EVENTS / 2) {
            out.events.push(Event {
                kind: event_kind::UNIT_DIED,
                player: -1,
                unit: (tag & 0x7fff_ffff) as i32,
                x: -1,
                y: -1,
                value: 0.0,
            });
        }
    }
    if out.host_slots() > slot {
        let mut row = out.slot(slot);
        if let Planes::U8(p) = &mut row.planes {
            p.copy_from_slice(&e.planes);
        }
        observation::vector(row.vector, o, &e.planes, r);
        row.mask.fill(1);
        row.mask[..FUNCTIONS.len()].copy_from_slice(&e.fmask);
        if s.mini_game.is_some() {
            *row.reward = (score - e.last_score) as f32;
        }
        *row.cost = e.last_army.saturating_sub(army) as f32;
    }
    e.last_score = score;
    e.last_army = army;
}

impl Drop for Sc2 {
    fn drop(&mut self) {
        let s = &self.settings;
        for e in &mut self.envs {
            if let Some(mut session) = e.session.take() {
                self.rt.block_on(session.close(s));
            }
        }
    }
}
