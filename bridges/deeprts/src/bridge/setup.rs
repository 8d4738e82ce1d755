//! Setting a pool up: the default line-up, checking the configured one, and the `EnvSpec`.

use bot_host_sdk::{
    ActionLayout, ActionSpec, BridgeError, Driver, Dtype, EnvSpec, PlanesSpec, PlayerSlot,
    RenderSpec, VectorSpec,
};

use crate::bots::BOT_NAMES;
use crate::observation::{TILE_PIXELS, VECTOR_NAMES};
use crate::options::Settings;
use crate::scenario::ScenarioKind;

use super::MAX_EVENTS;

/// gold_collect and lava_maze: `[host]`; one_v_one: `[host, rules]`.
pub(super) fn default_players(kind: ScenarioKind) -> Vec<Driver> {
    match kind {
        ScenarioKind::OneVersusOne => vec![Driver::Host, Driver::Bridge("rules".into())],
        _ => vec![Driver::Host],
    }
}

/// The configured line-up must have the scenario's slot count and only known drivers.
pub(super) fn check_players(kind: ScenarioKind, players: &[Driver]) -> Result<(), BridgeError> {
    if players.len() != kind.players() {
        return Err(BridgeError(format!(
            "players: scenario {} has {} player slot(s), the config names {}",
            kind.name(),
            kind.players(),
            players.len()
        )));
    }
    for d in players {
        match d {
            Driver::Host => {}
            Driver::Bridge(name) if BOT_NAMES.contains(&name.as_str()) => {}
            Driver::Bridge(name) => {
                return Err(BridgeError(format!(
                    "players: unknown bot {name:?} (valid: host, {})",
                    BOT_NAMES.join(", ")
                )));
            }
            Driver::External => {
                return Err(BridgeError(
                    "players: deeprts has no external driver (valid: host, random, rules)".into(),
                ));
            }
        }
    }
    Ok(())
}

/// The pool's spec: planes and vector of the chosen layout, `Discrete(16)` (or 13) with names.
pub(super) fn spec(settings: &Settings, players: &[Driver]) -> EnvSpec {
    let map = &settings.map;
    let (low, high) = settings.planes.bounds();
    let set = settings.actions;
    EnvSpec {
        name: "deeprts".into(),
        players: players
            .iter()
            .enumerate()
            .map(|(i, d)| PlayerSlot {
                name: format!("p{i}"),
                driver: d.clone(),
            })
            .collect(),
        planes: PlanesSpec {
            channels: settings.planes.channels(),
            height: map.height as usize,
            width: map.width as usize,
            dtype: Dtype::F32,
            low,
            high,
            names: settings.planes.names(),
        },
        vector: VectorSpec {
            names: VECTOR_NAMES.iter().map(|s| (*s).to_owned()).collect(),
            low: vec![0.0; VECTOR_NAMES.len()],
            high: vec![1.0; VECTOR_NAMES.len()],
        },
        action: ActionSpec {
            layout: ActionLayout::Global,
            nvec: vec![set.len() as u32],
            cells: 1,
            names: vec![set.actions().iter().map(|a| a.name().to_owned()).collect()],
        },
        max_events_per_step: MAX_EVENTS,
        max_episode_steps: Some(settings.max_steps),
        render: Some(RenderSpec {
            width: map.width as usize * TILE_PIXELS,
            height: map.height as usize * TILE_PIXELS,
        }),
    }
}
