//! `validate`: check a scenario without a game (for `bot-host check --scenario FILE`).

use std::path::Path;

use bot_host_sdk::{Dtype, EnvSpec, Event};

use crate::{
    BridgeSetup, Limits, OnError, PlanesRef, Scenario, ScenarioError, ScenarioInfo, StepOutcome,
    StepView,
};

/// What [`validate`] found.
#[derive(Debug, Clone)]
pub struct Validation {
    pub info: ScenarioInfo,
    /// The setup after `on_init`.
    pub setup: BridgeSetup,
    /// The hooks the scenario defines, e.g. `["on_init", "reward", "on_event(LIFE_LOST)"]`.
    pub hooks: Vec<String>,
    /// Per host slot: the shaping `reward` and `cost` added on a zeroed step.
    pub reward: Vec<f32>,
    pub cost: Vec<f32>,
    pub terminated: bool,
    pub truncated: bool,
    /// What the scenario printed.
    pub log: Vec<String>,
}

/// Load `path`, call `on_init` with `setup`, ask `spec_for` for the pool's spec (the caller
/// may create a real pool from the configured setup, or build a spec by hand), bind one env,
/// reset it with seed 0 and run one step against a zeroed view: zero planes and vector, zero
/// bridge rewards and costs, and one event (fields -1/0) per kind an `on_event` handler
/// listens to, so that every hook runs once. Any error stops the check (limits as given,
/// but always [`OnError::Stop`]).
pub fn validate(
    path: &Path,
    limits: Limits,
    setup: BridgeSetup,
    spec_for: impl FnOnce(&ScenarioInfo, &BridgeSetup) -> Result<EnvSpec, String>,
) -> Result<Validation, ScenarioError> {
    let limits = Limits {
        on_error: OnError::Stop,
        ..limits
    };
    let mut s = Scenario::load(path, limits)?;
    let mut setup = setup;
    s.configure(&mut setup)?;
    let spec =
        spec_for(&s.info, &setup).map_err(|m| s.error("bind", crate::ErrorKind::Binding, m))?;
    s.bind(&spec, 1)?;
    s.on_reset(0, 0)?;
    let slots = spec.host_slots();
    let plane_len = slots * spec.planes.len();
    let (u8s, f32s);
    let planes = match spec.planes.dtype {
        Dtype::U8 => {
            u8s = vec![0u8; plane_len];
            PlanesRef::U8(&u8s)
        }
        Dtype::F32 => {
            f32s = vec![0f32; plane_len];
            PlanesRef::F32(&f32s)
        }
    };
    let vector = vec![0f32; slots * spec.vector.len()];
    let mut kinds: Vec<u32> = s.hooks.handlers.iter().map(|h| h.kind).collect();
    kinds.sort_unstable();
    kinds.dedup();
    let events: Vec<Event> = kinds
        .iter()
        .map(|&kind| Event {
            kind,
            player: -1,
            unit: -1,
            x: -1,
            y: -1,
            value: 0.0,
        })
        .collect();
    let (mut reward, mut cost) = (vec![0f32; slots], vec![0f32; slots]);
    let (mut terminated, mut truncated) = (0u8, 0u8);
    s.after_step(
        0,
        StepView {
            planes,
            vector: &vector,
            events: &events,
            step: 1,
        },
        StepOutcome {
            reward: &mut reward,
            cost: &mut cost,
            terminated: &mut terminated,
            truncated: &mut truncated,
        },
    )?;
    Ok(Validation {
        info: s.info.clone(),
        setup,
        hooks: s.hook_names(),
        reward,
        cost,
        terminated: terminated != 0,
        truncated: truncated != 0,
        log: s.take_log(),
    })
}
