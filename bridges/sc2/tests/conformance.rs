//! The shared conformance suite on the SC2 bridge, against the Python test server (genuine
//! SC2 API bytes from Blizzard's `s2clientprotocol`). A server takes one client, so every pool
//! the suite asks for gets its own server and holds one env (`Settings::max_envs`); the checks
//! that need two envs in one pool say they were skipped.

mod common;

use bot_host_conformance::{Settings, check};
use bot_host_sdk::{
    Describe, DirectPool, EnvSpec, Frame, PoolBuffers, PoolError, PoolFactory, RawPool,
};
use common::TestServer;
use sc2::Sc2;

/// An SC2 pool connected to a test server of its own, which lives as long as the pool.
struct Served {
    pool: DirectPool<Sc2>,
    _server: TestServer,
}

impl RawPool for Served {
    fn spec(&self) -> &EnvSpec {
        RawPool::spec(&self.pool)
    }
    fn num_envs(&self) -> usize {
        RawPool::num_envs(&self.pool)
    }
    fn reset(&mut self, ids: &[u32], seeds: &[u64]) -> Result<(), PoolError> {
        RawPool::reset(&mut self.pool, ids, seeds)
    }
    fn step(&mut self, ids: &[u32], actions: &[i32]) -> Result<(), PoolError> {
        RawPool::step(&mut self.pool, ids, actions)
    }
    fn buffers(&self) -> &PoolBuffers {
        RawPool::buffers(&self.pool)
    }
    fn buffers_mut(&mut self) -> &mut PoolBuffers {
        RawPool::buffers_mut(&mut self.pool)
    }
    fn info(&mut self) -> Result<serde_json::Value, PoolError> {
        RawPool::info(&mut self.pool)
    }
    fn render(&mut self, env: usize) -> Result<Option<Frame>, PoolError> {
        RawPool::render(&mut self.pool, env)
    }
}

/// Makes each pool against a fresh test server (`connect` is filled in here).
struct TestServers {
    describe: Describe,
}

impl PoolFactory for TestServers {
    type Pool = Served;

    fn describe(&self) -> &Describe {
        &self.describe
    }

    fn origin(&self) -> String {
        "sc2 (in-process, against the SC2 test server)".into()
    }

    fn create(&self, config: &serde_json::Value, num_envs: usize) -> Result<Served, PoolError> {
        let server = TestServer::start(&["--game-loops", "240"]);
        let mut config = config.clone();
        config["options"]["connect"] = server.addr().into();
        config["options"]["timeout_ms"] = 5000.into();
        let pool = DirectPool::<Sc2>::new(&config.to_string(), num_envs)
            .map_err(|e| PoolError::new("sc2", "create", e.0))?;
        Ok(Served {
            pool,
            _server: server,
        })
    }
}

/// Protects the bridge's contract through the suite every bridge passes: description and
/// options, spec, bounds and masks over random play, same seed → same trajectory in a second
/// pool (a second server), refused bad actions and delegation without a stand-in, every bot
/// as a stand-in reporting legal actions, create/destroy.
#[test]
fn the_sc2_bridge_passes_the_conformance_suite_against_the_test_server() {
    let factory = TestServers {
        describe: <Sc2 as bot_host_sdk::Bridge>::describe(),
    };
    let settings = Settings {
        steps: 60,
        max_envs: Some(1),
        ..Settings::default()
    };
    let report = check(&factory, &settings);
    eprint!("{}", report.render());
    report.assert_passed();
}
