//! Test plugin for the host's bad-plugin handling: a one-cell counting game that is valid in
//! every way except where its `fail` option tells it to misbehave.
//!
//! `{"options": {"fail": "create-error" | "create-panic" | "step-error" | "step-panic" |
//! "reset-panic" | "step-segfault" | "step-abort", "after": N}}`: the named call errors,
//! panics, dies of SIGSEGV or aborts the process on its `N`th use (default 0).
//! It must never be shipped as a real bridge.

use bot_host_sdk::{
    ActionLayout, ActionSpec, Bridge, BridgeError, Config, Describe, Driver, Dtype, EnvOut,
    EnvSpec, Planes, PlanesSpec, PlayerSlot, VectorSpec,
};

#[derive(Debug)]
pub struct Faulty {
    spec: EnvSpec,
    fail: String,
    after: u64,
    steps: u64,
    counters: Vec<u32>,
}

impl Faulty {
    fn trip(&mut self, what: &str) -> Result<(), BridgeError> {
        if self.fail == format!("{what}-error") && self.steps >= self.after {
            return Err(BridgeError(format!("{what} failed on purpose (testkit)")));
        }
        if self.fail == format!("{what}-panic") && self.steps >= self.after {
            panic!("{what} panicked on purpose (testkit)");
        }
        if self.fail == format!("{what}-abort") && self.steps >= self.after {
            std::process::abort();
        }
        if self.fail == format!("{what}-segfault") && self.steps >= self.after {
            // SAFETY: raise(3) has no memory-safety preconditions; delivering SIGSEGV to this
            // thread, as a wild pointer in a broken bridge would, is this mode's purpose.
            unsafe { libc::raise(libc::SIGSEGV) };
        }
        Ok(())
    }

    fn observe(&self, env: usize, out: &mut EnvOut<'_>) {
        if let Planes::U8(p) = &mut out.planes {
            p[0] = (self.counters[env] % 2) as u8;
        }
        out.vector[0] = self.counters[env] as f32;
        out.mask.fill(1);
    }
}

impl Bridge for Faulty {
    fn describe() -> Describe {
        Describe {
            name: "faulty".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            description: "test plugin that fails on purpose".into(),
            bots: vec![],
            best: "random".into(),
            maps: vec![],
            options: Default::default(),
        }
    }

    fn create(config: &Config, num_envs: usize) -> Result<Self, BridgeError> {
        let fail: String = config.option("fail", String::new())?;
        let after: u64 = config.option("after", 0)?;
        if fail == "create-error" {
            return Err(BridgeError::new("create failed on purpose (testkit)"));
        }
        if fail == "create-panic" {
            panic!("create panicked on purpose (testkit)");
        }
        let players = config.players.clone().unwrap_or_else(|| vec![Driver::Host]);
        Ok(Faulty {
            spec: EnvSpec {
                name: "faulty".into(),
                players: players
                    .into_iter()
                    .enumerate()
                    .map(|(i, driver)| PlayerSlot {
                        name: format!("p{i}"),
                        driver,
                    })
                    .collect(),
                planes: PlanesSpec {
                    channels: 1,
                    height: 1,
                    width: 1,
                    dtype: Dtype::U8,
                    low: 0.0,
                    high: 1.0,
                    names: vec!["parity".into()],
                },
                vector: VectorSpec {
                    names: vec!["count".into()],
                    low: vec![0.0],
                    high: vec![10.0],
                },
                action: ActionSpec {
                    layout: ActionLayout::Global,
                    nvec: vec![2],
                    cells: 1,
                    names: vec![],
                },
                max_events_per_step: 1,
                max_episode_steps: Some(10),
                render: None,
            },
            fail,
            after,
            steps: 0,
            counters: vec![0; num_envs],
        })
    }

    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, env: usize, _seed: u64, out: &mut EnvOut<'_>) -> Result<(), BridgeError> {
        self.trip("reset")?;
        self.counters[env] = 0;
        self.observe(env, out);
        Ok(())
    }

    fn step(
        &mut self,
        env: usize,
        _actions: &[i32],
        out: &mut EnvOut<'_>,
    ) -> Result<(), BridgeError> {
        self.trip("step")?;
        self.steps += 1;
        self.counters[env] += 1;
        out.set_truncated(self.counters[env] >= 10);
        self.observe(env, out);
        Ok(())
    }
}

bot_host_sdk::export_bridge!(Faulty);
