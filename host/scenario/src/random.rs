//! Deterministic `math.random`/`math.randomseed`: one seeded generator per env (reseeded by
//! every `on_reset`), one for the state itself (the file's top level, `on_init`). Lua 5.4's own
//! generator is seeded from the clock, so the sandbox replaces both functions.

use std::sync::Arc;

use bot_host_sdk::Rng;
use bot_host_sdk::rng::mix_seed;
use mlua::{Integer, Lua, Table, Value};

use crate::sandbox::{Shared, lock};

/// Keeps scenario draws apart from the bridge's own use of the same episode seed.
const SALT: u64 = 0x5C3E_4A51_0B07_1D2F;

#[derive(Debug)]
pub(crate) struct Rngs {
    state: Rng,
    envs: Vec<Rng>,
}

impl Rngs {
    pub(crate) fn new() -> Rngs {
        Rngs {
            state: Rng::seed(mix_seed(SALT)),
            envs: Vec::new(),
        }
    }

    /// One generator per env, each from its index until the env's first reset.
    pub(crate) fn bind(&mut self, num_envs: usize) {
        self.envs = (0..num_envs)
            .map(|e| Rng::seed(mix_seed(SALT ^ mix_seed(e as u64))))
            .collect();
    }

    pub(crate) fn reseed_env(&mut self, env: usize, seed: u64) {
        if let Some(rng) = self.envs.get_mut(env) {
            *rng = Rng::seed(mix_seed(seed ^ SALT));
        }
    }

    /// The generator of `env` (see [`Shared::current_env`]); the state's own one otherwise.
    fn of(&mut self, env: usize) -> &mut Rng {
        match self.envs.get_mut(env) {
            Some(rng) => rng,
            None => &mut self.state,
        }
    }

    /// Carry the generators' positions over to a reloaded state.
    pub(crate) fn copy_from(&mut self, other: &Rngs) {
        self.state = other.state.clone();
        self.envs = other.envs.clone();
    }
}

/// Uniform in `lo..=hi` over the whole `i64` range.
fn int_in(rng: &mut Rng, lo: i64, hi: i64) -> i64 {
    let span = hi.wrapping_sub(lo) as u64;
    if span == u64::MAX {
        return rng.next_u64() as i64;
    }
    let n = span + 1;
    let zone = u64::MAX - (u64::MAX - n + 1) % n;
    loop {
        let v = rng.next_u64();
        if v <= zone {
            return lo.wrapping_add((v % n) as i64);
        }
    }
}

fn empty(arg: usize) -> mlua::Error {
    mlua::Error::RuntimeError(format!(
        "bad argument #{arg} to 'random' (interval is empty)"
    ))
}

/// Replace `math.random` and `math.randomseed` in the real `math` table.
pub(crate) fn install(lua: &Lua, math: &Table, shared: &Arc<Shared>) -> mlua::Result<()> {
    let s = shared.clone();
    let random = lua.create_function(move |_, (m, n): (Option<Integer>, Option<Integer>)| {
        let mut rngs = lock(&s.rngs);
        let rng = rngs.of(s.current_env());
        Ok(match (m, n) {
            (None, _) => Value::Number(rng.unit()),
            (Some(0), None) => Value::Integer(rng.next_u64() as i64),
            (Some(m), None) if m < 1 => return Err(empty(1)),
            (Some(m), None) => Value::Integer(int_in(rng, 1, m)),
            (Some(m), Some(n)) if m > n => return Err(empty(2)),
            (Some(m), Some(n)) => Value::Integer(int_in(rng, m, n)),
        })
    })?;
    let s = shared.clone();
    let randomseed = lua.create_function(move |_, seed: Value| {
        let bits = match seed {
            Value::Integer(i) => i as u64,
            Value::Number(n) => n.to_bits(),
            _ => {
                return Err(mlua::Error::RuntimeError(
                    "math.randomseed needs a number: scenarios are deterministic (no clock)".into(),
                ));
            }
        };
        let mut rngs = lock(&s.rngs);
        *rngs.of(s.current_env()) = Rng::seed(mix_seed(bits ^ SALT));
        Ok(())
    })?;
    math.raw_set("random", random)?;
    math.raw_set("randomseed", randomseed)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_draws_stay_in_range() {
        let mut rng = Rng::seed(1);
        for _ in 0..1000 {
            let v = int_in(&mut rng, -3, 4);
            assert!((-3..=4).contains(&v));
        }
        assert_eq!(int_in(&mut rng, 7, 7), 7);
        let _ = int_in(&mut rng, i64::MIN, i64::MAX);
    }
}
