//! The engine's JSON: game states (the trace format and what `getAction` sends), action
//! replies, and the unit type table's version (spec §1 "State JSON", "Action reply").
//! Slow path only: the native engine never touches JSON unless a trace is asked for.

use std::fmt::Write as _;

use serde_json::Value;

use crate::actions::{self, PlayerAction, UnitAction};
use crate::state::{Assignment, GameState, Unit};
use crate::units::UnitTypeTable;

/// Append `gs` as one line of the engine's `GameState.toJSON` (same keys, order and spacing).
pub fn write_state(gs: &GameState, out: &mut String) {
    let _ = write!(
        out,
        "{{\"time\":{},\"pgs\":{{\"width\":{},\"height\":{},\"terrain\":\"",
        gs.time, gs.width, gs.height
    );
    out.extend(gs.walls.iter().map(|&w| if w { '1' } else { '0' }));
    let _ = write!(
        out,
        "\",\"players\":[{{\"ID\":0, \"resources\":{}}},{{\"ID\":1, \"resources\":{}}}],\"units\":[",
        gs.resources[0], gs.resources[1]
    );
    for (i, u) in gs.units.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(
            out,
            "{{\"type\":\"{}\", \"ID\":{}, \"player\":{}, \"x\":{}, \"y\":{}, \"resources\":{}, \"hitpoints\":{}}}",
            gs.unit_type(u).name(),
            u.id,
            u.player,
            u.x,
            u.y,
            u.resources,
            u.hp
        );
    }
    out.push_str("]},\"actions\":[");
    for (i, a) in gs.actions.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "{{\"ID\":{}, \"time\":{}, \"action\":", a.unit, a.time);
        write_action(&gs.utt, &a.action, out);
        out.push('}');
    }
    out.push_str("]}");
}

/// One action as the engine writes it.
pub fn write_action(utt: &UnitTypeTable, a: &UnitAction, out: &mut String) {
    let _ = write!(out, "{{\"type\":{}", a.kind);
    if a.kind == actions::ATTACK {
        let _ = write!(out, ", \"x\":{},\"y\":{}", a.x, a.y);
    } else {
        if a.param != -1 {
            let _ = write!(out, ", \"parameter\":{}", a.param);
        }
        if (a.unit_type as usize) < utt.types.len() {
            let _ = write!(out, ", \"unitType\":\"{}\"", utt.get(a.unit_type).name());
        }
    }
    out.push('}');
}

/// A reply line: `[{"unitID":..,"unitAction":{..}},..]`.
pub fn write_reply(utt: &UnitTypeTable, pa: &PlayerAction, out: &mut String) {
    out.push('[');
    for (i, (id, a)) in pa.orders.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "{{\"unitID\":{id},\"unitAction\":");
        write_action(utt, a, out);
        out.push('}');
    }
    out.push(']');
}

fn int(v: &Value, key: &str, what: &str) -> Result<i64, String> {
    v.get(key)
        .and_then(Value::as_i64)
        .ok_or_else(|| format!("{what}: missing or non-integer `{key}`"))
}

fn parse_action(utt: &UnitTypeTable, v: &Value) -> Result<UnitAction, String> {
    let get = |k: &str| v.get(k).and_then(Value::as_i64).unwrap_or(-1) as i32;
    let kind = get("type");
    if !(0..=5).contains(&kind) {
        return Err(format!("action type {kind} is not 0..=5"));
    }
    let unit_type = match v.get("unitType").and_then(Value::as_str) {
        Some(n) => utt
            .by_name(n)
            .ok_or_else(|| format!("unknown unitType `{n}`"))?,
        None => actions::NO_TYPE,
    };
    Ok(UnitAction {
        kind: kind as u8,
        param: get("parameter"),
        x: get("x"),
        y: get("y"),
        unit_type,
    })
}

/// Read an engine state (one `getAction` body) into `gs`, which is resized if needed.
pub fn read_state(text: &str, utt: &UnitTypeTable, gs: &mut GameState) -> Result<(), String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("state is not JSON: {e}"))?;
    let pgs = v.get("pgs").ok_or("state lacks `pgs`")?;
    let w = int(pgs, "width", "pgs")? as i32;
    let h = int(pgs, "height", "pgs")? as i32;
    if !(1..=crate::map::MAX_SIDE).contains(&w) || !(1..=crate::map::MAX_SIDE).contains(&h) {
        return Err(format!("pgs size {w}x{h} is out of range"));
    }
    if gs.width != w || gs.height != h {
        *gs = GameState::empty(w, h, utt);
    }
    gs.utt = utt.clone();
    gs.time = int(&v, "time", "state")? as i32;
    let terrain = pgs
        .get("terrain")
        .and_then(Value::as_str)
        .ok_or("pgs lacks `terrain`")?;
    if terrain.len() != (w * h) as usize {
        return Err(format!(
            "terrain has {} cells, expected {}",
            terrain.len(),
            w * h
        ));
    }
    for (cell, c) in gs.walls.iter_mut().zip(terrain.bytes()) {
        *cell = c == b'1';
    }
    for p in pgs
        .get("players")
        .and_then(Value::as_array)
        .ok_or("pgs lacks `players`")?
    {
        let id = int(p, "ID", "player")?;
        if (0..2).contains(&id) {
            gs.resources[id as usize] = int(p, "resources", "player")? as i32;
        }
    }
    gs.clear_units();
    let mut max_id = -1;
    for u in pgs
        .get("units")
        .and_then(Value::as_array)
        .ok_or("pgs lacks `units`")?
    {
        let name = u
            .get("type")
            .and_then(Value::as_str)
            .ok_or("unit lacks `type`")?;
        let type_id = utt
            .by_name(name)
            .ok_or_else(|| format!("unknown unit type `{name}`"))?;
        let unit = Unit {
            id: int(u, "ID", "unit")?,
            type_id,
            player: int(u, "player", "unit")? as i32,
            x: int(u, "x", "unit")? as i32,
            y: int(u, "y", "unit")? as i32,
            resources: int(u, "resources", "unit")? as i32,
            hp: int(u, "hitpoints", "unit")? as i32,
        };
        if !gs.in_bounds(unit.x, unit.y) {
            return Err(format!("unit {} is off the map", unit.id));
        }
        max_id = max_id.max(unit.id);
        gs.add_unit(unit);
    }
    gs.next_id = max_id + 1;
    for a in v
        .get("actions")
        .and_then(Value::as_array)
        .ok_or("state lacks `actions`")?
    {
        let id = int(a, "ID", "action")?;
        let time = int(a, "time", "action")? as i32;
        let action = parse_action(utt, a.get("action").ok_or("action lacks `action`")?)?;
        let Some(u) = gs.unit(id).copied() else {
            continue;
        };
        let t = gs.unit_type(&u);
        let product = (action.unit_type as usize) < utt.types.len();
        let product = product.then(|| utt.get(action.unit_type));
        let cell = action
            .target_cell(u.x, u.y)
            .filter(|&(x, y)| gs.in_bounds(x, y))
            .map_or(-1, |(x, y)| y * w + x);
        gs.actions.push(Assignment {
            unit: id,
            action,
            time,
            cell,
            cost: product.map_or(0, |p| p.cost),
            player: u.player,
            eta: action.eta(t, product),
        });
    }
    Ok(())
}

/// The table version a UTT JSON describes (Base produce time 250 means version 1).
pub fn utt_version(text: &str) -> Result<u8, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("utt is not JSON: {e}"))?;
    let types = v
        .get("unitTypes")
        .and_then(Value::as_array)
        .ok_or("utt lacks `unitTypes`")?;
    let base = types
        .iter()
        .find(|t| t.get("name").and_then(Value::as_str) == Some("Base"))
        .ok_or("utt has no Base")?;
    Ok(match base.get("produceTime").and_then(Value::as_i64) {
        Some(250) => 1,
        _ => 2,
    })
}
