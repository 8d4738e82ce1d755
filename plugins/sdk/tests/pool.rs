//! The SDK's pool core, driven in-process: argument checks, per-step zeroing, the refusal to
//! step a finished episode, same-step auto-reset, and event overflow counting. The plugin path
//! runs the same core, so these hold through the ABI too.

use bot_host_sdk::{
    ActionLayout, ActionSpec, Bridge, BridgeError, Config, Describe, DirectPool, Driver, Dtype,
    EnvOut, EnvSpec, Event, Planes, PlanesSpec, PlayerSlot, VectorSpec, event_kind,
};

/// Counts to `length`; action 1 adds a reward of 1 and pushes `events` events per step.
#[derive(Debug)]
struct Counter {
    spec: EnvSpec,
    length: u32,
    events: u32,
    count: Vec<u32>,
    seeds: Vec<u64>,
}

impl Bridge for Counter {
    fn describe() -> Describe {
        Describe {
            name: "counter".into(),
            version: "0".into(),
            description: String::new(),
            bots: vec![],
            best: "random".into(),
            maps: vec![],
            options: Default::default(),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        config.check_known_options(&["length", "events"])?;
        Ok(Counter {
            spec: EnvSpec {
                name: "counter".into(),
                players: vec![PlayerSlot {
                    name: "p0".into(),
                    driver: Driver::Host,
                }],
                planes: PlanesSpec {
                    channels: 1,
                    height: 1,
                    width: 2,
                    dtype: Dtype::U8,
                    low: 0.0,
                    high: 255.0,
                    names: vec!["count".into()],
                },
                vector: VectorSpec {
                    names: vec!["seed_low".into()],
                    low: vec![0.0],
                    high: vec![1e9],
                },
                action: ActionSpec {
                    layout: ActionLayout::Global,
                    nvec: vec![2],
                    cells: 1,
                    names: vec![],
                },
                max_events_per_step: 2,
                max_episode_steps: None,
                render: None,
            },
            length: config.option("length", 3)?,
            events: config.option("events", 0)?,
            count: vec![0; num_envs],
            seeds: vec![0; num_envs],
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        self.count[env] = 0;
        self.seeds[env] = seed;
        self.observe(env, out);
        Ok(())
    }

    fn step(
        &mut self,
        env: usize,
        actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError> {
        self.count[env] += 1;
        *out.slot(0).reward = actions[0] as f32;
        for i in 0..self.events {
            out.events.push(Event {
                kind: event_kind::DAMAGE,
                player: 0,
                unit: i as i32,
                ..Event::default()
            });
        }
        out.set_terminated(self.count[env] >= self.length);
        self.observe(env, out);
        Ok(())
    }
}

impl Counter {
    fn observe(&self, env: usize, out: &mut EnvOut<'_>) {
        if let Planes::U8(p) = &mut out.planes {
            p[0] = self.count[env] as u8;
            p[1] = 7;
        }
        out.vector[0] = (self.seeds[env] % 1000) as f32;
        out.mask.fill(1);
    }
}

fn pool(config: &str, envs: usize) -> DirectPool<Counter> {
    DirectPool::<Counter>::new(config, envs).unwrap()
}

#[test]
fn rewards_are_zeroed_each_step_and_rows_are_per_env() {
    let mut p = pool("", 2);
    p.reset(&[0, 1], &[10, 20]).unwrap();
    assert_eq!(p.vector, [10.0, 20.0]);
    p.step(&[0, 1], &[1, 0]).unwrap();
    assert_eq!(p.reward, [1.0, 0.0]);
    p.step(&[1], &[1, 0]).unwrap();
    assert_eq!(p.reward, [1.0, 0.0], "env 0 untouched when not stepped");
    assert_eq!(p.planes_u8, [1, 7, 2, 7]);
}

#[test]
fn a_finished_episode_must_be_reset_before_it_steps_again() {
    let mut p = pool(r#"{"options":{"length":1}}"#, 1);
    let e = p.step(&[0], &[0]).unwrap_err();
    assert!(e.0.contains("no episode in progress"), "{e}");
    p.reset(&[0], &[1]).unwrap();
    p.step(&[0], &[0]).unwrap();
    assert_eq!(p.terminated, [1]);
    let e = p.step(&[0], &[0]).unwrap_err();
    assert!(
        e.0.contains("env 0") && e.0.contains("reset it first"),
        "{e}"
    );
    p.reset(&[0], &[2]).unwrap();
    p.step(&[0], &[1]).unwrap();
}

#[test]
fn auto_reset_keeps_the_last_steps_reward_and_flags_and_shows_the_next_episode() {
    let mut p = pool(r#"{"auto_reset":true,"options":{"length":2}}"#, 1);
    p.reset(&[0], &[5]).unwrap();
    p.step(&[0], &[1]).unwrap();
    p.step(&[0], &[1]).unwrap();
    assert_eq!(
        (p.terminated[0], p.reward[0]),
        (1, 1.0),
        "the terminal step's own values"
    );
    assert_eq!(
        p.planes_u8[0], 0,
        "the observation is the new episode's first"
    );
    assert_ne!(p.vector[0], 5.0, "the new episode has a new seed");
    p.step(&[0], &[0]).unwrap();
    assert_eq!((p.terminated[0], p.planes_u8[0]), (0, 1));
}

#[test]
fn out_of_range_actions_and_ids_are_refused_by_name() {
    let mut p = pool("", 2);
    p.reset(&[0, 1], &[1, 2]).unwrap();
    let e = p.step(&[0], &[2, 0]).unwrap_err();
    assert!(
        e.0.contains("action value 2") && e.0.contains("0..2"),
        "{e}"
    );
    let e = p.step(&[0], &[-2, 0]).unwrap_err();
    assert!(e.0.contains("action value -2"), "{e}");
    let e = p.step(&[0], &[-1, 0]).unwrap_err();
    assert!(e.0.contains("names no stand-in bot for player 0"), "{e}");
    let e = p.step(&[5], &[0, 0]).unwrap_err();
    assert!(e.0.contains("env id 5 out of range"), "{e}");
    let e = p.step(&[0], &[0]).unwrap_err();
    assert!(
        e.0.contains("buffer `actions` has 1 elements, the pool needs 2"),
        "{e}"
    );
    let e = p.reset(&[0, 1], &[1]).unwrap_err();
    assert!(e.0.contains("1 seeds for 2 env ids"), "{e}");
}

#[test]
fn events_beyond_capacity_are_counted_not_written() {
    let mut p = pool(r#"{"options":{"events":5}}"#, 1);
    p.reset(&[0], &[1]).unwrap();
    p.step(&[0], &[0]).unwrap();
    assert_eq!(p.event_counts[0], 5, "all events counted");
    assert_eq!(p.env_events(0).len(), 2, "only the capacity written");
    assert_eq!(p.env_events(0)[1].unit, 1);
}

#[test]
fn bad_configs_name_what_is_wrong() {
    let e = DirectPool::<Counter>::new("{not json", 1).unwrap_err();
    assert!(e.0.starts_with("config JSON:"), "{e}");
    let e = DirectPool::<Counter>::new(r#"{"options":{"speed":3}}"#, 1).unwrap_err();
    assert!(
        e.0.contains("unknown option `speed`") && e.0.contains("length, events"),
        "{e}"
    );
    let e = DirectPool::<Counter>::new(r#"{"options":{"length":"long"}}"#, 1).unwrap_err();
    assert!(e.0.contains("option `length`"), "{e}");
    let e = DirectPool::<Counter>::new(r#"{"colour":1}"#, 1).unwrap_err();
    assert!(e.0.contains("unknown field `colour`"), "{e}");
    let e = DirectPool::<Counter>::new("", 0).unwrap_err();
    assert!(e.0.contains("at least 1"), "{e}");
}
