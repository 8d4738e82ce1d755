//! Engine events to the host's compact event rows (`value`, `unit` as documented in the README).

use bot_host_sdk::{Event, EventSink, event_kind};

use crate::engine::{Game, GameEvent};

pub(super) fn to_event(e: &GameEvent) -> Event {
    let (kind, player, unit, x, y, value) = match *e {
        GameEvent::UnitCreated { player, kind, x, y } => (
            event_kind::UNIT_CREATED,
            player,
            kind.type_id() as i32,
            x,
            y,
            0.0,
        ),
        GameEvent::UnitDied { player, kind, x, y } => (
            event_kind::UNIT_DIED,
            player,
            kind.type_id() as i32,
            x,
            y,
            0.0,
        ),
        GameEvent::Damage {
            player,
            kind,
            x,
            y,
            amount,
        } => (
            event_kind::DAMAGE,
            player,
            kind.type_id() as i32,
            x,
            y,
            amount as f32,
        ),
        GameEvent::ResourceGathered {
            player,
            resource,
            x,
            y,
            amount,
        } => (
            event_kind::RESOURCE_GATHERED,
            player,
            resource as i32,
            x,
            y,
            amount as f32,
        ),
        GameEvent::BuildingDone { player, kind, x, y } => (
            event_kind::BUILDING_DONE,
            player,
            kind.type_id() as i32,
            x,
            y,
            0.0,
        ),
        GameEvent::HazardTouched { player, kind, x, y } => (
            event_kind::HAZARD_TOUCHED,
            player,
            kind.type_id() as i32,
            x,
            y,
            1.0,
        ),
    };
    Event {
        kind,
        player: player as i32,
        unit,
        x: x as i32,
        y: y as i32,
        value,
    }
}

pub(super) fn push_game_events(game: &Game, sink: &mut EventSink<'_>) {
    for e in game.events().as_slice() {
        sink.push(to_event(e));
    }
}
