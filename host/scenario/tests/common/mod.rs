//! Shared test helpers: scenario files in fresh folders, a realistic spec, one env's rows.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use bot_host_scenario::{Limits, PlanesRef, Scenario, ScenarioError, StepOutcome, StepView};
use bot_host_sdk::{
    ActionLayout, ActionSpec, Dtype, EnvSpec, Event, PlanesSpec, PlayerSlot, VectorSpec,
    spec::SlotDriver,
};

/// A fresh, empty folder for one test.
pub fn folder(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "bot-host-scenario-{}-{tag}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Write `name` with `source` into a fresh folder; returns the file's path.
pub fn write(name: &str, source: &str) -> PathBuf {
    let path = folder(name.trim_end_matches(".lua")).join(name);
    std::fs::write(&path, source).unwrap();
    path
}

/// `scenario.info` for the test bridge, then `body`.
pub fn scenario(body: &str) -> String {
    format!("scenario.info{{name = \"test\", bridge = \"testbridge\", api = 1}}\n{body}")
}

pub fn load(body: &str) -> Result<Scenario, ScenarioError> {
    Scenario::load(&write("s.lua", &scenario(body)), Limits::default())
}

/// A spec like Deep Line Wars 30x11: 18 u8 planes, 20 features, host vs a bridge bot.
pub fn spec_with(host_slots: usize) -> EnvSpec {
    let mut players = vec![
        PlayerSlot {
            name: "player1".into(),
            driver: SlotDriver::Host,
        },
        PlayerSlot {
            name: "player2".into(),
            driver: SlotDriver::Bridge("expert".into()),
        },
    ];
    if host_slots == 2 {
        players[1].driver = SlotDriver::Host;
    }
    let mut names: Vec<String> = (1..=20).map(|i| format!("f{i}")).collect();
    names[2] = "gold".into();
    EnvSpec {
        name: "testbridge".into(),
        players,
        planes: PlanesSpec {
            channels: 18,
            height: 11,
            width: 30,
            dtype: Dtype::U8,
            low: 0.0,
            high: 1.0,
            names: (0..18).map(|c| format!("p{c}")).collect(),
        },
        vector: VectorSpec {
            low: vec![0.0; 20],
            high: vec![1.0; 20],
            names,
        },
        action: ActionSpec {
            layout: ActionLayout::Global,
            nvec: vec![13],
            cells: 1,
            names: vec![],
        },
        max_events_per_step: 64,
        max_episode_steps: Some(600),
        render: None,
    }
}

pub fn spec() -> EnvSpec {
    spec_with(1)
}

pub fn event(kind: u32, player: i32, value: f32) -> Event {
    Event {
        kind,
        player,
        unit: 3,
        x: 4,
        y: 5,
        value,
    }
}

/// One env's rows for `spec`, with the bridge's reward and cost.
#[derive(Debug, Clone)]
pub struct Rows {
    pub planes: Vec<u8>,
    pub vector: Vec<f32>,
    pub events: Vec<Event>,
    pub reward: Vec<f32>,
    pub cost: Vec<f32>,
    pub terminated: u8,
    pub truncated: u8,
    pub step: u64,
}

impl Rows {
    pub fn new(spec: &EnvSpec) -> Rows {
        let slots = spec.host_slots();
        Rows {
            planes: vec![0; slots * spec.planes.len()],
            vector: (0..slots * spec.vector.len()).map(|i| i as f32).collect(),
            events: Vec::new(),
            reward: vec![0.0; slots],
            cost: vec![0.0; slots],
            terminated: 0,
            truncated: 0,
            step: 1,
        }
    }

    pub fn step(&mut self, s: &mut Scenario, env: usize) -> Result<(), ScenarioError> {
        s.after_step(
            env,
            StepView {
                planes: PlanesRef::U8(&self.planes),
                vector: &self.vector,
                events: &self.events,
                step: self.step,
            },
            StepOutcome {
                reward: &mut self.reward,
                cost: &mut self.cost,
                terminated: &mut self.terminated,
                truncated: &mut self.truncated,
            },
        )
    }
}

/// Load, bind to one env of `spec()`, reset with seed 1.
pub fn ready(body: &str) -> Scenario {
    let mut s = load(body).unwrap_or_else(|e| panic!("{e}"));
    s.bind(&spec(), 1).unwrap();
    s.on_reset(0, 1).unwrap();
    s
}

/// The error of running `body` as the top level of a scenario, as text.
pub fn load_error(body: &str) -> String {
    match load(body) {
        Ok(_) => panic!("expected an error from:\n{body}"),
        Err(e) => e.to_string(),
    }
}

/// The error of running `code` inside a `reward` hook on one step, as text.
pub fn hook_error(code: &str) -> String {
    let mut s = ready(&format!("function reward(obs, events)\n{code}\nend"));
    let mut rows = Rows::new(&spec());
    match rows.step(&mut s, 0) {
        Ok(()) => panic!("expected an error from:\n{code}"),
        Err(e) => e.to_string(),
    }
}

pub fn assert_has(haystack: &str, needle: &str) {
    assert!(
        haystack.contains(needle),
        "expected {needle:?} in:\n{haystack}"
    );
}
