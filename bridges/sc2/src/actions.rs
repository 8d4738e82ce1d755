//! The compact action space for mini-games: `MultiDiscrete([6, R, R, R, R])` =
//! (function, x, y, x2, y2), after PySC2's `FUNCTIONS` (docs/sc2.md §2.5): `no_op`,
//! `select_army`, `Move_screen`, `Attack_screen`, `select_point` (at x, y) and `select_rect`
//! ((x, y)-(x2, y2)). The coordinates not used by a function are ignored.
//!
//! Feature-layer interface: the functions become `ActionUI.select_army` and `ActionSpatial`
//! commands on screen coordinates. Raw interface: the bridge keeps the selection itself (tags)
//! and the functions become `ActionRawUnitCommand`s at the world point of the grid cell.
//! Masks: `select_army` needs an army, move and attack need the ability among those available
//! to the selection (features) or a non-empty selection (raw); the rest are always legal.

use crate::observation::Area;
use crate::proto::{
    Action, ActionRaw, ActionRawUnitCommand, ActionSelectArmy, ActionSpatial,
    ActionSpatialUnitCommand, ActionSpatialUnitSelectionPoint, ActionSpatialUnitSelectionRect,
    ActionUi, Observation, Point2D, PointI, RectangleI, action_raw, action_raw_unit_command,
    action_spatial, action_spatial_unit_command, action_spatial_unit_selection_point, action_ui,
};

pub const NO_OP: i32 = 0;
pub const SELECT_ARMY: i32 = 1;
pub const MOVE_SCREEN: i32 = 2;
pub const ATTACK_SCREEN: i32 = 3;
pub const SELECT_POINT: i32 = 4;
pub const SELECT_RECT: i32 = 5;
pub const FUNCTIONS: &[&str] = &[
    "no_op",
    "select_army",
    "Move_screen",
    "Attack_screen",
    "select_point",
    "select_rect",
];

/// Ability ids: the specific and the general form of Move and Attack (stableid.json).
pub const MOVE: i32 = 16;
pub const MOVE_GENERAL: i32 = 3794;
pub const ATTACK: i32 = 23;
pub const ATTACK_GENERAL: i32 = 3674;

/// The ability to send for move/attack given what the game offers (general form preferred).
pub fn offered(obs: &Observation, ids: [i32; 2]) -> Option<i32> {
    obs.abilities
        .iter()
        .filter_map(|a| a.ability_id)
        .find(|id| ids.contains(id))
}

/// The function mask of the feature-layer interface (one byte per function).
pub fn features_mask(mask: &mut [u8], obs: &Observation) {
    let army = obs.player_common.and_then(|p| p.army_count).unwrap_or(0);
    mask[NO_OP as usize] = 1;
    mask[SELECT_ARMY as usize] = (army > 0) as u8;
    mask[MOVE_SCREEN as usize] = offered(obs, [MOVE_GENERAL, MOVE]).is_some() as u8;
    mask[ATTACK_SCREEN as usize] = offered(obs, [ATTACK_GENERAL, ATTACK]).is_some() as u8;
    mask[SELECT_POINT as usize] = 1;
    mask[SELECT_RECT as usize] = 1;
}

/// The function mask of the raw interface.
pub fn raw_mask(mask: &mut [u8], has_army: bool, has_selection: bool) {
    mask[NO_OP as usize] = 1;
    mask[SELECT_ARMY as usize] = has_army as u8;
    mask[MOVE_SCREEN as usize] = has_selection as u8;
    mask[ATTACK_SCREEN as usize] = has_selection as u8;
    mask[SELECT_POINT as usize] = 1;
    mask[SELECT_RECT as usize] = 1;
}

fn point(x: i32, y: i32) -> PointI {
    PointI {
        x: Some(x),
        y: Some(y),
    }
}

/// The feature-layer `Action` of a decision, or None for `no_op`.
pub fn features_action(a: &[i32], obs: &Observation) -> Option<Action> {
    let (f, x, y, x2, y2) = (a[0], a[1], a[2], a[3], a[4]);
    let spatial = |action| Action {
        action_feature_layer: Some(ActionSpatial {
            action: Some(action),
        }),
        ..Default::default()
    };
    let command = |ability| {
        spatial(action_spatial::Action::UnitCommand(
            ActionSpatialUnitCommand {
                ability_id: Some(ability),
                queue_command: Some(false),
                target: Some(action_spatial_unit_command::Target::TargetScreenCoord(
                    point(x, y),
                )),
            },
        ))
    };
    match f {
        SELECT_ARMY => Some(Action {
            action_ui: Some(ActionUi {
                action: Some(action_ui::Action::SelectArmy(ActionSelectArmy {
                    selection_add: Some(false),
                })),
            }),
            ..Default::default()
        }),
        MOVE_SCREEN => Some(command(offered(obs, [MOVE_GENERAL, MOVE]).unwrap_or(MOVE))),
        ATTACK_SCREEN => Some(command(
            offered(obs, [ATTACK_GENERAL, ATTACK]).unwrap_or(ATTACK),
        )),
        SELECT_POINT => Some(spatial(action_spatial::Action::UnitSelectionPoint(
            ActionSpatialUnitSelectionPoint {
                selection_screen_coord: Some(point(x, y)),
                r#type: Some(action_spatial_unit_selection_point::Type::Select as i32),
            },
        ))),
        SELECT_RECT => Some(spatial(action_spatial::Action::UnitSelectionRect(
            ActionSpatialUnitSelectionRect {
                selection_screen_coord: vec![RectangleI {
                    p0: Some(point(x.min(x2), y.min(y2))),
                    p1: Some(point(x.max(x2), y.max(y2))),
                }],
                selection_add: Some(false),
            },
        ))),
        _ => None,
    }
}

/// Structure and worker flags of unit types, from `ResponseData` (not army for select_army).
#[derive(Debug, Default, Clone)]
pub struct NotArmy(pub Vec<bool>);

impl NotArmy {
    pub fn is_army(&self, unit_type: u32) -> bool {
        !self.0.get(unit_type as usize).copied().unwrap_or(false)
    }
}

/// The raw-interface realisation: updates `selection` for the select functions and returns
/// the unit command for move/attack (None when nothing is to be sent).
pub fn raw_action(
    a: &[i32],
    r: usize,
    area: &Area,
    obs: &Observation,
    not_army: &NotArmy,
    selection: &mut Vec<u64>,
) -> Option<Action> {
    let (f, x, y, x2, y2) = (
        a[0],
        a[1] as usize,
        a[2] as usize,
        a[3] as usize,
        a[4] as usize,
    );
    let own = obs
        .raw_data
        .iter()
        .flat_map(|raw| raw.units.iter())
        .filter(|u| u.alliance == Some(1));
    match f {
        SELECT_ARMY => {
            selection.clear();
            selection.extend(
                own.filter(|u| not_army.is_army(u.unit_type.unwrap_or(0)))
                    .filter_map(|u| u.tag),
            );
            None
        }
        SELECT_POINT => {
            selection.clear();
            let (wx, wy) = area.world(r, x, y);
            let best = own
                .filter_map(|u| {
                    let p = u.pos?;
                    let d = (p.x? - wx).powi(2) + (p.y? - wy).powi(2);
                    let reach = u.radius.unwrap_or(0.5) + (area.x1 - area.x0) / r as f32;
                    (d <= reach * reach).then_some((d, u.tag?))
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            selection.extend(best.map(|b| b.1));
            None
        }
        SELECT_RECT => {
            selection.clear();
            let (gx0, gx1) = (x.min(x2), x.max(x2));
            let (gy0, gy1) = (y.min(y2), y.max(y2));
            selection.extend(
                own.filter(|u| {
                    u.pos.is_some_and(|p| {
                        let (cx, cy) = area.cell(r, p.x.unwrap_or(0.0), p.y.unwrap_or(0.0));
                        (gx0..=gx1).contains(&cx) && (gy0..=gy1).contains(&cy)
                    })
                })
                .filter_map(|u| u.tag),
            );
            None
        }
        MOVE_SCREEN | ATTACK_SCREEN if !selection.is_empty() => {
            let (wx, wy) = area.world(r, x, y);
            Some(Action {
                action_raw: Some(ActionRaw {
                    action: Some(action_raw::Action::UnitCommand(ActionRawUnitCommand {
                        ability_id: Some(if f == MOVE_SCREEN { MOVE } else { ATTACK }),
                        unit_tags: selection.clone(),
                        queue_command: Some(false),
                        target: Some(action_raw_unit_command::Target::TargetWorldSpacePos(
                            Point2D {
                                x: Some(wx),
                                y: Some(wy),
                            },
                        )),
                    })),
                }),
                ..Default::default()
            })
        }
        _ => None,
    }
}

/// Drop tags of units that are no longer ours and visible.
pub fn prune_selection(selection: &mut Vec<u64>, obs: &Observation) {
    let own = |t: &u64| {
        obs.raw_data
            .iter()
            .flat_map(|raw| raw.units.iter())
            .any(|u| u.alliance == Some(1) && u.tag == Some(*t))
    };
    selection.retain(own);
}
