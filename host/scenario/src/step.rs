//! One environment step through the scenario: `on_event` handlers, `on_tick`, then `reward`,
//! `cost` and `terminate`, each applied only when it returns normally.

use bot_host_sdk::Dtype;
use mlua::Value;

use crate::error::ErrorKind;
use crate::hooks::{invoke, invoke_via, origin};
use crate::sandbox::lock;
use crate::{PlanesRef, Scenario, ScenarioError, StepOutcome, StepView};

/// Add what `reward`/`cost` returned to the env's per-slot row: a number goes to slot 1, a
/// table `{[slot] = value}` to each slot it names, nil changes nothing. All or nothing.
fn apply(v: &Value, row: &mut [f32], hook: &str) -> Result<(), String> {
    let finite = |x: f64| {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!(
                "`{hook}` returned {x}, which is not a finite number"
            ))
        }
    };
    let number = |x: &Value| match x {
        Value::Integer(i) => Ok(*i as f64),
        Value::Number(n) => finite(*n),
        other => Err(format!(
            "`{hook}` returned a table with a {} in it; per-slot values must be numbers",
            other.type_name()
        )),
    };
    match v {
        Value::Nil => Ok(()),
        Value::Integer(_) | Value::Number(_) => {
            let x = number(v)?;
            // With no host slot (bots or the outside world play every seat) there is no
            // agent row to shape: the term is checked, then has nothing to be added to.
            if let Some(first) = row.first_mut() {
                *first += x as f32;
            }
            Ok(())
        }
        Value::Table(t) => {
            let slots = row.len();
            let slot = |k: &Value| match k {
                Value::Integer(i) if *i >= 1 && (*i as u64) <= slots as u64 => Ok(*i as usize - 1),
                other => Err(format!(
                    "`{hook}` returned a table with key {}; keys are host slots 1..{}",
                    other
                        .to_string()
                        .unwrap_or_else(|_| other.type_name().to_owned()),
                    slots
                )),
            };
            for pair in t.pairs::<Value, Value>() {
                let (k, x) = pair.map_err(|e| e.to_string())?;
                slot(&k)?;
                number(&x)?;
            }
            for pair in t.pairs::<Value, Value>() {
                let (k, x) = pair.map_err(|e| e.to_string())?;
                row[slot(&k)?] += number(&x)? as f32;
            }
            Ok(())
        }
        other => Err(format!(
            "`{hook}` must return a number (added to host slot 1), a table of numbers per host \
             slot, or nil; it returned a {}",
            other.type_name()
        )),
    }
}

fn flag(v: &Value, which: &str) -> Result<bool, String> {
    match v {
        Value::Nil => Ok(false),
        Value::Boolean(b) => Ok(*b),
        other => Err(format!(
            "`terminate` must return booleans (terminated, truncated); {which} is a {}",
            other.type_name()
        )),
    }
}

impl Scenario {
    /// Run the per-step hooks of `env` over its rows (`view`, all host slots) and apply what
    /// they return to `out`. Costs nothing when the scenario has no per-step hook.
    pub fn after_step(
        &mut self,
        env: usize,
        view: StepView<'_>,
        out: StepOutcome<'_>,
    ) -> Result<(), ScenarioError> {
        if !self.hooks.per_step() {
            return Ok(());
        }
        let b = self.check_env("after_step", env)?;
        let plane_len = b.slots * b.spec.planes.len();
        let (planes_len, dtype) = match view.planes {
            PlanesRef::U8(p) => (p.len(), Dtype::U8),
            PlanesRef::F32(p) => (p.len(), Dtype::F32),
        };
        let sizes_ok = view.vector.len() == b.slots * b.features
            && out.reward.len() == b.slots
            && out.cost.len() == b.slots
            && (!self.info.planes || (planes_len == plane_len && dtype == b.spec.planes.dtype));
        if !sizes_ok {
            let msg = format!(
                "the step rows do not fit the bound spec: vector {} (want {}), reward {} and \
                 cost {} (want {}), planes {} {dtype:?} (want {} {:?})",
                view.vector.len(),
                b.slots * b.features,
                out.reward.len(),
                out.cost.len(),
                b.slots,
                planes_len,
                plane_len,
                b.spec.planes.dtype
            );
            return Err(self.error("after_step", ErrorKind::Binding, msg));
        }
        let shared = self.sandbox.shared.clone();
        {
            let mut live = lock(&shared.live);
            live.load(env, view.step, &view);
            live.load_outcome(out.reward, out.cost);
        }
        shared.set_env(Some(env));
        let r = self.run_hooks(&view, out);
        shared.set_env(None);
        self.hooks.absorb(&shared);
        r
    }

    fn run_hooks(
        &mut self,
        view: &StepView<'_>,
        out: StepOutcome<'_>,
    ) -> Result<(), ScenarioError> {
        let shared = self.sandbox.shared.clone();
        let mem = self.limits.memory_bytes;
        if !self.hooks.handlers.is_empty() {
            for (i, event) in view.events.iter().enumerate() {
                for h in 0..self.hooks.handlers.len() {
                    let handler = &self.hooks.handlers[h];
                    let Some(hook) = handler.hook.as_ref().filter(|_| handler.kind == event.kind)
                    else {
                        continue;
                    };
                    let dispatch = &self.views.dispatch;
                    let args = (&hook.func, i + 1);
                    let r = invoke_via::<()>(&shared, mem, dispatch, hook, &handler.label, args);
                    if let Err(e) = r {
                        self.fail(e, |hs| hs.handlers[h].hook = None)?;
                    }
                }
            }
        }
        let both = (&self.views.obs, &self.views.events);
        let r = self
            .hooks
            .on_tick
            .as_ref()
            .map(|hook| invoke::<()>(&shared, mem, hook, "on_tick", both));
        if let Some(Err(e)) = r {
            self.fail(e, |h| h.on_tick = None)?;
        }
        let StepOutcome {
            reward,
            cost,
            terminated,
            truncated,
        } = out;
        for (name, row) in [("reward", reward), ("cost", cost)] {
            let hooks = &self.hooks;
            let hook = if name == "reward" {
                &hooks.reward
            } else {
                &hooks.cost
            };
            let Some(hook) = hook else { continue };
            let args = (&self.views.obs, &self.views.events);
            let r = invoke::<Value>(&shared, mem, hook, name, args).and_then(|v| {
                apply(&v, row, name)
                    .map_err(|m| origin(&shared, mem, name, hook.line).error(ErrorKind::Api, m))
            });
            if let Err(e) = r {
                self.fail(e, |h| match name {
                    "reward" => h.reward = None,
                    _ => h.cost = None,
                })?;
            }
        }
        let Some(hook) = &self.hooks.terminate else {
            return Ok(());
        };
        let both = (&self.views.obs, &self.views.events);
        let r =
            invoke::<(Value, Value)>(&shared, mem, hook, "terminate", both).and_then(|(a, b)| {
                let err = |m| origin(&shared, mem, "terminate", hook.line).error(ErrorKind::Api, m);
                Ok((
                    flag(&a, "the first value").map_err(err)?,
                    flag(&b, "the second value").map_err(err)?,
                ))
            });
        match r {
            Ok((end, cut)) => {
                if end {
                    *terminated = 1;
                }
                if cut {
                    *truncated = 1;
                }
                Ok(())
            }
            Err(e) => self.fail(e, |h| h.terminate = None),
        }
    }
}
