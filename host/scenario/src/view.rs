//! The read-only `obs` and `events` views hooks receive. They are built once per state
//! (`views.lua`, over the Rust accessors here); each step the runtime copies the env's vector,
//! events, rewards and costs (and planes, when the scenario asked for them) into buffers sized
//! at bind, so no Lua table is rebuilt per step and no string crosses into Rust.

use std::collections::HashMap;
use std::sync::Arc;

use bot_host_sdk::{Dtype, EnvSpec, Event};
use mlua::chunk::ChunkMode;
use mlua::{Function, Integer, Lua, Table, Value};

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
        Err(rt(format!(
            "{what}: index {i} out of range (nothing to index)"
        )))
    } else {
        Err(rt(format!("{what}: index {i} out of range 1..{len}")))
    }
}

fn slot(what: &str, s: Option<Integer>, slots: usize) -> mlua::Result<usize> {
    let s = s.unwrap_or(1);
    if s >= 1 && (s as u64) <= slots as u64 {
        return Ok(s as usize - 1);
    }
    index(&format!("{what}: slot"), s, slots)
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

/// The views of one state.
#[derive(Debug)]
pub(crate) struct Views {
    pub obs: Table,
    pub events: Table,
    bind: Function,
    /// `dispatch(handler, i)`: run an `on_event` handler on event `i` (1-based).
    pub dispatch: Function,
}

fn matching(e: &Event, kind: u32, player: Option<i32>) -> bool {
    e.kind == kind && player.is_none_or(|p| e.player == p)
}

fn event_at(s: &Shared, i: Integer) -> mlua::Result<Event> {
    let l = lock(&s.live);
    let e = usize::try_from(i)
        .ok()
        .and_then(|i| l.events.get(i.checked_sub(1)?));
    e.copied().ok_or_else(|| {
        rt("event view used after its step (copy the fields you want to keep)".into())
    })
}

/// The Rust side of the views: accessors taking integers, for `views.lua`.
fn accessors(lua: &Lua, shared: &Arc<Shared>) -> mlua::Result<Table> {
    let r = lua.create_table()?;
    let s = shared.clone();
    let f = lua.create_function(move |_, (_, i, sl): (bool, Integer, Option<Integer>)| {
        let l = lock(&s.live);
        let i = index("obs:vector", i, l.features)?;
        let sl = slot("obs:vector", sl, l.slots)?;
        Ok(l.vector.get(sl * l.features + i).map(|&v| v as f64))
    })?;
    r.raw_set("vector", f)?;
    type PlaneArgs = (bool, Integer, Integer, Integer, Option<Integer>);
    let s = shared.clone();
    let f = lua.create_function(move |_, (_, c, y, x, sl): PlaneArgs| {
        let l = lock(&s.live);
        let c = index("obs:plane: channel", c, l.channels)?;
        let sl = slot("obs:plane", sl, l.slots)?;
        plane_at(&l, c, y, x, sl)
    })?;
    r.raw_set("plane", f)?;
    let s = shared.clone();
    let f = lua.create_function(move |_, (what, planes, name): (String, bool, String)| {
        let l = lock(&s.live);
        let map = if planes {
            &l.plane_index
        } else {
            &l.vector_index
        };
        named(&what, map, &name).map(|_| ())
    })?;
    r.raw_set("unknown", f)?;
    for (name, reward) in [("reward", true), ("cost", false)] {
        let s = shared.clone();
        let f = lua.create_function(move |_, (_, sl): (bool, Option<Integer>)| {
            let l = lock(&s.live);
            let sl = slot(if reward { "obs:reward" } else { "obs:cost" }, sl, l.slots)?;
            let row = if reward { &l.reward } else { &l.cost };
            Ok(row.get(sl).map(|&v| v as f64))
        })?;
        r.raw_set(name, f)?;
    }
    let s = shared.clone();
    r.raw_set(
        "step",
        lua.create_function(move |_, ()| Ok(lock(&s.live).step))?,
    )?;
    let s = shared.clone();
    r.raw_set(
        "env",
        lua.create_function(move |_, ()| Ok(lock(&s.live).env))?,
    )?;
    type Field = fn(&Event) -> Value;
    let fields: [(&str, Field); 6] = [
        ("kind", |e| Value::Integer(e.kind as i64)),
        ("player", |e| Value::Integer(e.player as i64)),
        ("unit", |e| Value::Integer(e.unit as i64)),
        ("x", |e| Value::Integer(e.x as i64)),
        ("y", |e| Value::Integer(e.y as i64)),
        ("value", |e| Value::Number(e.value as f64)),
    ];
    for (name, field) in fields {
        let s = shared.clone();
        let f = lua.create_function(move |_, i: Integer| Ok(field(&event_at(&s, i)?)))?;
        r.raw_set(name, f)?;
    }
    let s = shared.clone();
    let f = lua.create_function(move |_, i: Integer| Ok(kind_name(event_at(&s, i)?.kind)))?;
    r.raw_set("name", f)?;
    let s = shared.clone();
    let f = lua.create_function(move |_, i: Integer| {
        let e = event_at(&s, i)?;
        Ok(format!(
            "event{{kind = {}, player = {}, unit = {}, x = {}, y = {}, value = {}}}",
            kind_name(e.kind),
            e.player,
            e.unit,
            e.x,
            e.y,
            e.value
        ))
    })?;
    r.raw_set("describe", f)?;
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
        r.raw_set(name, f)?;
    }
    let s = shared.clone();
    r.raw_set(
        "len",
        lua.create_function(move |_, _: bool| Ok(lock(&s.live).events.len()))?,
    )?;
    Ok(r)
}

impl Views {
    pub(crate) fn new(lua: &Lua, shared: &Arc<Shared>, view: &Function) -> mlua::Result<Views> {
        let r = accessors(lua, shared)?;
        let chunk = lua
            .load(include_str!("views.lua"))
            .set_name("=views")
            .set_mode(ChunkMode::Text);
        let (obs, events, bind, dispatch) = chunk.call((r, view))?;
        Ok(Views {
            obs,
            events,
            bind,
            dispatch,
        })
    }

    /// Constants of the bound spec (`obs.slot_count` and friends) and the name indices.
    pub(crate) fn bind(&self, lua: &Lua, spec: &EnvSpec) -> mlua::Result<()> {
        let c = lua.create_table()?;
        c.raw_set("slot_count", spec.host_slots())?;
        c.raw_set("vector_len", spec.vector.len())?;
        c.raw_set("channels", spec.planes.channels)?;
        c.raw_set("height", spec.planes.height)?;
        c.raw_set("width", spec.planes.width)?;
        let index = |names: &[String]| -> mlua::Result<Table> {
            let t = lua.create_table()?;
            for (i, n) in names.iter().enumerate() {
                t.raw_set(n.as_str(), i + 1)?;
            }
            Ok(t)
        };
        self.bind
            .call::<()>((c, index(&spec.vector.names)?, index(&spec.planes.names)?))
    }
}
