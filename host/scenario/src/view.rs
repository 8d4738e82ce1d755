//! The read-only `obs` and `events` views hooks receive. They are built once per state; each
//! step the runtime copies the env's vector, events, rewards and costs (and planes, when the
//! scenario asked for them) into buffers sized at bind, so no Lua table is rebuilt per step.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use bot_host_sdk::{Dtype, EnvSpec, Event};
use mlua::{AnyUserData, Function, Integer, Lua, Table, UserData, Value};

use crate::PlanesRef;
use crate::sandbox::{Shared, kind_name, lock, parse_kind};

/// Copied planes of one env (all host slots), when the scenario reads planes.
#[derive(Debug, Default)]
pub(crate) enum PlaneBuf {
    #[default]
    Off,
    U8(Vec<u8>),
    F32(Vec<f32>),
}

/// The current step's data, read by the views' Rust functions.
#[derive(Debug, Default)]
pub(crate) struct Live {
    pub env: usize,
    pub step: u64,
    pub slots: usize,
    pub features: usize,
    pub channels: usize,
    pub height: usize,
    pub width: usize,
    pub vector: Vec<f32>,
    pub planes: PlaneBuf,
    pub events: Vec<Event>,
    pub reward: Vec<f32>,
    pub cost: Vec<f32>,
    pub vector_index: HashMap<String, usize>,
    pub plane_index: HashMap<String, usize>,
}

impl Live {
    pub(crate) fn bind(&mut self, spec: &EnvSpec, planes: bool) {
        let slots = spec.host_slots();
        let p = &spec.planes;
        self.slots = slots;
        self.features = spec.vector.len();
        (self.channels, self.height, self.width) = (p.channels, p.height, p.width);
        self.vector = Vec::with_capacity(slots * self.features);
        let plane_len = slots * p.len();
        self.planes = match (planes, p.dtype) {
            (false, _) => PlaneBuf::Off,
            (true, Dtype::U8) => PlaneBuf::U8(Vec::with_capacity(plane_len)),
            (true, Dtype::F32) => PlaneBuf::F32(Vec::with_capacity(plane_len)),
        };
        self.events = Vec::with_capacity(spec.max_events_per_step);
        self.reward = Vec::with_capacity(slots);
        self.cost = Vec::with_capacity(slots);
        let index = |names: &[String]| {
            names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.clone(), i))
                .collect()
        };
        self.vector_index = index(&spec.vector.names);
        self.plane_index = index(&p.names);
    }

    /// Copy one env's rows in; no allocation once the buffers have their bound capacity.
    pub(crate) fn load(&mut self, env: usize, step: u64, view: &crate::StepView<'_>) {
        self.env = env;
        self.step = step;
        self.vector.clear();
        self.vector.extend_from_slice(view.vector);
        self.events.clear();
        self.events.extend_from_slice(view.events);
        match (&mut self.planes, view.planes) {
            (PlaneBuf::U8(buf), PlanesRef::U8(p)) => {
                buf.clear();
                buf.extend_from_slice(p);
            }
            (PlaneBuf::F32(buf), PlanesRef::F32(p)) => {
                buf.clear();
                buf.extend_from_slice(p);
            }
            _ => {}
        }
    }

    pub(crate) fn load_outcome(&mut self, reward: &[f32], cost: &[f32]) {
        self.reward.clear();
        self.reward.extend_from_slice(reward);
        self.cost.clear();
        self.cost.extend_from_slice(cost);
    }
}

fn rt(msg: String) -> mlua::Error {
    mlua::Error::RuntimeError(msg)
}

/// `i` (1-based) as a 0-based index below `len`.
fn index(what: &str, i: Integer, len: usize) -> mlua::Result<usize> {
    if i >= 1 && (i as u64) <= len as u64 {
        Ok(i as usize - 1)
    } else if len == 0 {
        Err(rt(format!("{what}: index {i} out of range (nothing to index)")))
    } else {
        Err(rt(format!("{what}: index {i} out of range 1..{len}")))
    }
}

fn slot(what: &str, s: Option<Integer>, slots: usize) -> mlua::Result<usize> {
    index(&format!("{what}: slot"), s.unwrap_or(1), slots)
}

fn named(what: &str, map: &HashMap<String, usize>, name: &str) -> mlua::Result<usize> {
    map.get(name).copied().ok_or_else(|| {
        let mut known: Vec<&str> = map.keys().map(String::as_str).collect();
        known.sort_unstable();
        rt(format!(
            "{what}(\"{name}\"): no such name (known: {})",
            known.join(", ")
        ))
    })
}

fn plane_at(l: &Live, c: usize, y: Integer, x: Integer, s: usize) -> mlua::Result<Value> {
    let y = index("obs:plane: y", y, l.height)?;
    let x = index("obs:plane: x", x, l.width)?;
    let at = ((s * l.channels + c) * l.height + y) * l.width + x;
    match &l.planes {
        PlaneBuf::U8(p) => Ok(p.get(at).map_or(Value::Nil, |&v| Value::Integer(v as i64))),
        PlaneBuf::F32(p) => Ok(p.get(at).map_or(Value::Nil, |&v| Value::Number(v as f64))),
        PlaneBuf::Off => Err(rt(
            "obs:plane: this scenario did not ask for planes; add `planes = true` to its \
             scenario.info{...} (planes are then copied into the view on every step)"
                .into(),
        )),
    }
}

/// The views of one state and the handles to refresh them.
#[derive(Debug)]
pub(crate) struct Views {
    pub obs: Table,
    pub obs_methods: Table,
    pub events: Table,
    pub cache: Arc<Mutex<Vec<AnyUserData>>>,
}

/// One event of the current step: `e.kind`, `e.player`, `e.unit`, `e.x`, `e.y`, `e.value`,
/// `e.name`. Valid during the hook call that received it.
#[derive(Debug)]
struct EventRef {
    shared: Arc<Shared>,
    index: usize,
}

impl EventRef {
    fn get(&self) -> mlua::Result<Event> {
        lock(&self.shared.live)
            .events
            .get(self.index)
            .copied()
            .ok_or_else(|| {
                rt("event view used after its step (copy the fields you want to keep)".into())
            })
    }
}

impl UserData for EventRef {
    fn add_fields<F: mlua::UserDataFields<Self>>(f: &mut F) {
        f.add_field_method_get("kind", |_, e| Ok(e.get()?.kind));
        f.add_field_method_get("player", |_, e| Ok(e.get()?.player));
        f.add_field_method_get("unit", |_, e| Ok(e.get()?.unit));
        f.add_field_method_get("x", |_, e| Ok(e.get()?.x));
        f.add_field_method_get("y", |_, e| Ok(e.get()?.y));
        f.add_field_method_get("value", |_, e| Ok(e.get()?.value as f64));
        f.add_field_method_get("name", |_, e| Ok(kind_name(e.get()?.kind)));
    }

    fn add_methods<M: mlua::UserDataMethods<Self>>(m: &mut M) {
        m.add_meta_method(mlua::MetaMethod::ToString, |_, e, ()| {
            let e = e.get()?;
            Ok(format!(
                "event{{kind = {}, player = {}, unit = {}, x = {}, y = {}, value = {}}}",
                kind_name(e.kind),
                e.player,
                e.unit,
                e.x,
                e.y,
                e.value
            ))
        });
    }
}

/// The proxy for event `i` (0-based) of the current step, created once per index.
pub(crate) fn event_proxy(
    lua: &Lua,
    shared: &Arc<Shared>,
    cache: &Mutex<Vec<AnyUserData>>,
    i: usize,
) -> mlua::Result<AnyUserData> {
    let mut cache = lock(cache);
    while cache.len() <= i {
        let index = cache.len();
        cache.push(lua.create_userdata(EventRef {
            shared: shared.clone(),
            index,
        })?);
    }
    Ok(cache[i].clone())
}

fn matching(e: &Event, kind: u32, player: Option<i32>) -> bool {
    e.kind == kind && player.is_none_or(|p| e.player == p)
}

impl Views {
    pub(crate) fn new(lua: &Lua, shared: &Arc<Shared>, view: &Function) -> mlua::Result<Views> {
        let m = lua.create_table()?;
        let s = shared.clone();
        let f = lua.create_function(move |_, (_, i, sl): (bool, Integer, Option<Integer>)| {
            let l = lock(&s.live);
            let i = index("obs:vector", i, l.features)?;
            let sl = slot("obs:vector", sl, l.slots)?;
            Ok(l.vector.get(sl * l.features + i).map(|&v| v as f64))
        })?;
        m.raw_set("vector", f)?;
        let s = shared.clone();
        let f = lua.create_function(
            move |_, (_, name, sl): (bool, mlua::LuaString, Option<Integer>)| {
                let l = lock(&s.live);
                let i = named("obs:vector_named", &l.vector_index, &name.to_str()?)?;
                let sl = slot("obs:vector_named", sl, l.slots)?;
                Ok(l.vector.get(sl * l.features + i).map(|&v| v as f64))
            },
        )?;
        m.raw_set("vector_named", f)?;
        type PlaneArgs = (bool, Integer, Integer, Integer, Option<Integer>);
        let s = shared.clone();
        let f = lua.create_function(move |_, (_, c, y, x, sl): PlaneArgs| {
            let l = lock(&s.live);
            let c = index("obs:plane: channel", c, l.channels)?;
            let sl = slot("obs:plane", sl, l.slots)?;
            plane_at(&l, c, y, x, sl)
        })?;
        m.raw_set("plane", f)?;
        type NamedPlaneArgs = (bool, mlua::LuaString, Integer, Integer, Option<Integer>);
        let s = shared.clone();
        let f = lua.create_function(move |_, (_, name, y, x, sl): NamedPlaneArgs| {
            let l = lock(&s.live);
            let c = named("obs:plane_named", &l.plane_index, &name.to_str()?)?;
            let sl = slot("obs:plane_named", sl, l.slots)?;
            plane_at(&l, c, y, x, sl)
        })?;
        m.raw_set("plane_named", f)?;
        for (name, reward) in [("reward", true), ("cost", false)] {
            let s = shared.clone();
            let f = lua.create_function(move |_, (_, sl): (bool, Option<Integer>)| {
                let l = lock(&s.live);
                let sl = slot(if reward { "obs:reward" } else { "obs:cost" }, sl, l.slots)?;
                let row = if reward { &l.reward } else { &l.cost };
                Ok(row.get(sl).map(|&v| v as f64))
            })?;
            m.raw_set(name, f)?;
        }
        let s = shared.clone();
        let fields = lua.create_function(move |_, (_, k): (bool, Value)| {
            let l = lock(&s.live);
            Ok(match k.as_string().map(|s| s.as_bytes()).as_deref() {
                Some(b"step") => Value::Integer(l.step as i64),
                Some(b"env") => Value::Integer(l.env as i64),
                _ => Value::Nil,
            })
        })?;
        let obs: Table = view.call(("obs", &m, fields, Value::Nil))?;

        let cache = Arc::new(Mutex::new(Vec::new()));
        let em = lua.create_table()?;
        for (name, sum) in [("count", false), ("sum", true)] {
            let s = shared.clone();
            let what = if sum { "events:sum" } else { "events:count" };
            let f = lua.create_function(move |_, (_, k, p): (bool, Value, Option<i32>)| {
                let kind = parse_kind(what, &k)?;
                let l = lock(&s.live);
                let hits = l.events.iter().filter(|e| matching(e, kind, p));
                Ok(if sum {
                    Value::Number(hits.map(|e| e.value as f64).sum())
                } else {
                    Value::Integer(hits.count() as i64)
                })
            })?;
            em.raw_set(name, f)?;
        }
        let (s, c) = (shared.clone(), cache.clone());
        let at = lua.create_function(move |lua, (_, i): (bool, Value)| {
            let Value::Integer(i) = i else {
                return Ok(Value::Nil);
            };
            let n = lock(&s.live).events.len();
            if i < 1 || i as u64 > n as u64 {
                return Ok(Value::Nil);
            }
            Ok(Value::UserData(event_proxy(lua, &s, &c, i as usize - 1)?))
        })?;
        let s = shared.clone();
        let len = lua.create_function(move |_, _: bool| Ok(lock(&s.live).events.len()))?;
        let events: Table = view.call(("events", em, at, len))?;
        Ok(Views {
            obs,
            obs_methods: m,
            events,
            cache,
        })
    }

    /// Constants of the bound spec, as `obs.slot_count` and friends.
    pub(crate) fn bind(&self, spec: &EnvSpec) -> mlua::Result<()> {
        let m = &self.obs_methods;
        m.raw_set("slot_count", spec.host_slots())?;
        m.raw_set("vector_len", spec.vector.len())?;
        m.raw_set("channels", spec.planes.channels)?;
        m.raw_set("height", spec.planes.height)?;
        m.raw_set("width", spec.planes.width)?;
        Ok(())
    }
}
