//! A game whose every step pays 1 and which never ends on its own: each episode is cut after
//! `limit` steps, as truncated (a time limit, the default) or, with `terminal: true`, as
//! terminated. The observation never changes, so a learner cannot tell how close the cut is:
//! its value of the one state is `1 / (1 - gamma)` if it bootstraps across truncations, and
//! the mean of `(1 - gamma^k) / (1 - gamma)` over `k = 1..=limit` if it treats them as ends.
//! Both actions are legal and do the same. A line-up of two `host` players gives two runners
//! per game, each paid 1 per step.
#![allow(dead_code)]

use bot_host_policy::DirectVecEnv;
use bot_host_sdk::spec::*;
use bot_host_sdk::{Bridge, BridgeError, Config, Describe, EnvOut, Event, Planes, event_kind};

pub struct Treadmill {
    spec: EnvSpec,
    slots: usize,
    limit: u32,
    terminal: bool,
    t: Vec<u32>,
}

fn observe(out: &mut EnvOut<'_>, slots: usize) {
    for slot in 0..slots {
        let mut s = out.slot(slot);
        if let Planes::U8(planes) = &mut s.planes {
            planes.fill(1);
        }
        s.vector[0] = 0.5;
        s.mask.fill(1);
    }
}

impl Bridge for Treadmill {
    fn describe() -> Describe {
        Describe {
            name: "treadmill".into(),
            version: "0".into(),
            description: "test treadmill".into(),
            bots: vec![],
            best: String::new(),
            maps: vec![],
            options: Default::default(),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        config.check_known_options(&["limit", "terminal"])?;
        let limit: u32 = config.option("limit", 3)?;
        let terminal: bool = config.option("terminal", false)?;
        let slots = config.players.as_ref().map_or(1, |p| p.len().max(1));
        let spec = EnvSpec {
            name: "treadmill".into(),
            players: (0..slots)
                .map(|i| PlayerSlot {
                    name: format!("runner{i}"),
                    driver: SlotDriver::Host,
                })
                .collect(),
            planes: PlanesSpec {
                channels: 1,
                height: 1,
                width: 1,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: vec!["floor".into()],
            },
            vector: VectorSpec {
                names: vec!["constant".into()],
                low: vec![0.0],
                high: vec![1.0],
            },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec: vec![2],
                cells: 1,
                names: vec![],
            },
            max_events_per_step: 1,
            max_episode_steps: Some(u64::from(limit)),
            render: None,
        };
        Ok(Treadmill {
            spec,
            slots,
            limit,
            terminal,
            t: vec![0; num_envs],
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, _seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        self.t[env] = 0;
        observe(out, self.slots);
        Ok(())
    }

    fn step(&mut self, env: usize, _: &[i32], out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        self.t[env] += 1;
        out.reward.fill(1.0);
        if self.t[env] >= self.limit {
            if self.terminal {
                out.set_terminated(true);
            } else {
                out.set_truncated(true);
            }
            out.events.push(Event {
                kind: event_kind::GAME_OVER,
                player: -1,
                ..Event::default()
            });
        }
        observe(out, self.slots);
        Ok(())
    }
}

/// `workers` boxed treadmills of `envs` envs each.
pub fn treadmills(
    workers: usize,
    envs: usize,
    terminal: bool,
) -> Vec<Box<dyn bot_host_policy::VecEnv + Send>> {
    (0..workers)
        .map(|_| {
            let env = DirectVecEnv::<Treadmill>::new(
                &["host"],
                serde_json::json!({"terminal": terminal}),
                envs,
            )
            .unwrap();
            Box::new(env) as Box<dyn bot_host_policy::VecEnv + Send>
        })
        .collect()
}
