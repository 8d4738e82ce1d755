//! The rules as data: a small scripted world, a list of actions, the state expected after
//! them (spec sections in brackets). Each test names the rule it protects.

mod common;

use common::{at, scripted, step};
use warehouse::engine::observe::{sensors, state0, state1};
use warehouse::engine::{
    Action::{self, *},
    Cause, Compat, Control, Event, Order, Rewards, State, World,
};

const P: &[(i32, i32)] = &[(4, 4)];

/// [§8, §9] A first press after spawn moves at once; a different direction while IDLE only
/// turns (one tick without motion); the next press moves; NOOP keeps the heading.
#[test]
fn a_turn_costs_one_tick_and_noop_keeps_the_heading() {
    let mut w = scripted(6, 6, P, &[(2, 2)], &[(5, 5, 4, 4)], |_| {});
    let expected = [
        (Right, (3, 2)),
        (Down, (3, 2)),
        (Down, (3, 3)),
        (Noop, (3, 3)),
        (Down, (3, 4)),
        (Left, (3, 4)),
        (Left, (2, 4)),
    ];
    for (k, (a, cell)) in expected.into_iter().enumerate() {
        step(&mut w, a);
        assert_eq!(at(&w, 0), (Some(cell), State::Idle), "press {k}: {a:?}");
    }
    assert_eq!(w.taxi(0).heading, Some(Left));
    assert_eq!(w.taxi(0).total_actions, 7);
}

/// [§10] Driving out of the grid destroys the mover: off the grid, DESTROYED, order gone,
/// heading and thrust cleared; Reward0 pays -10 and ends the learner's episode.
#[test]
fn a_wall_crash_destroys_the_mover() {
    let mut w = scripted(5, 5, P, &[(0, 2)], &[(3, 3, 4, 4)], |_| {});
    step(&mut w, Left);
    assert_eq!(at(&w, 0), (None, State::Destroyed));
    let t = w.taxi(0);
    assert_eq!((t.task, t.heading, t.thrust), (None, None, 0.0));
    assert_eq!(
        w.events(),
        [Event::Crash {
            taxi: 0,
            cause: Cause::Wall,
            x: 0,
            y: 2
        }]
    );
    assert_eq!(Rewards::REWARD0.of(t.state), (-10.0, true));
    // Down taxis ignore actions and stay off the grid: DESTROYED becomes INACTIVE.
    step(&mut w, Right);
    assert_eq!(at(&w, 0), (None, State::Inactive));
    assert_eq!(Rewards::REWARD0.of(State::Inactive), (0.0, true));
}

/// [§10] Moving into an occupied cell destroys both. Updates are sequential: the learner
/// (first) driving into co-agent 1 leaves the co-agent INACTIVE after the tick (its own update
/// came later), the learner DESTROYED; events name the occupant first, then the mover.
#[test]
fn ramming_destroys_both_and_a_later_victim_is_already_inactive() {
    // Co-agent 1 stands on its pickup (2, 2) and would not move this tick.
    let mut w = scripted(
        5,
        5,
        P,
        &[(1, 2), (2, 2)],
        &[(4, 2, 4, 4), (2, 3, 4, 4)],
        |_| {},
    );
    step(&mut w, Right);
    assert_eq!(at(&w, 0), (None, State::Destroyed));
    assert_eq!(at(&w, 1), (None, State::Inactive));
    assert_eq!(
        w.events(),
        [
            Event::Crash {
                taxi: 1,
                cause: Cause::RammedBy(0),
                x: 2,
                y: 2
            },
            Event::Crash {
                taxi: 0,
                cause: Cause::Rammed(1),
                x: 2,
                y: 2
            },
        ]
    );
    assert!(w.any_down());
}

/// [§10] Head-on: the learner moves first into the gap, then the co-agent drives into the
/// learner's new cell: both destroyed, the learner "hit by agent", both DESTROYED after the
/// tick (the co-agent was the mover, the learner's update had passed).
#[test]
fn head_on_the_second_mover_hits_the_first_ones_new_cell() {
    let mut w = scripted(
        6,
        5,
        P,
        &[(1, 2), (3, 2)],
        &[(5, 2, 4, 4), (0, 2, 4, 4)],
        |_| {},
    );
    step(&mut w, Right);
    assert_eq!(at(&w, 0), (None, State::Destroyed));
    assert_eq!(at(&w, 1), (None, State::Destroyed));
    assert_eq!(
        w.events()[0],
        Event::Crash {
            taxi: 0,
            cause: Cause::RammedBy(1),
            x: 2,
            y: 2
        }
    );
    // A cell vacated earlier in the tick is free: a chase in the same direction never crashes.
    let mut w = scripted(
        6,
        5,
        P,
        &[(2, 2), (1, 2)],
        &[(5, 2, 4, 4), (5, 2, 4, 4)],
        |_| {},
    );
    for _ in 0..3 {
        step(&mut w, Right);
    }
    assert_eq!(at(&w, 0), (Some((5, 2)), State::Pickup));
    assert_eq!(at(&w, 1), (Some((4, 2)), State::Idle));
}

/// [§11, §12, §9] A Manhattan co-agent corrects x first, then y; it picks up on arrival
/// (PICKUP for one tick), then a turn right after the pickup is ignored once (not IDLE), then
/// it turns, moves, delivers (DELIVERY; no order for one tick), and asks for a new order.
#[test]
fn manhattan_goes_x_first_and_pickup_delivery_timing_follows_the_rules() {
    let orders = [(0, 4, 4, 4), (3, 2, 3, 4), (1, 1, 4, 4)];
    let mut w = scripted(6, 6, P, &[(0, 0), (1, 4)], &orders, |_| {});
    let expected = [
        ((2, 4), State::Idle),     // RIGHT (first press moves)
        ((3, 4), State::Idle),     // RIGHT: x aligned now
        ((3, 4), State::Idle),     // UP: a turn
        ((3, 3), State::Idle),     // UP
        ((3, 2), State::Pickup),   // UP: at the pickup
        ((3, 2), State::Idle),     // DOWN ignored (state PICKUP), then cleared
        ((3, 2), State::Idle),     // DOWN: the turn
        ((3, 3), State::Idle),     // DOWN
        ((3, 4), State::Delivery), // DOWN: delivered, no order
        ((3, 4), State::Idle),     // NOOP (no order); the new order comes after the update
    ];
    for (k, (cell, state)) in expected.into_iter().enumerate() {
        step(&mut w, Noop);
        assert_eq!(at(&w, 1), (Some(cell), state), "tick {}", k + 1);
        if k == 8 {
            assert_eq!(w.taxi(1).task, None);
            assert_eq!(w.taxi(1).total_deliveries, 1);
        }
    }
    assert_eq!(w.taxi(1).task, Some(Order::new(1, 1, 4, 4)));
    assert_eq!(w.events(), [Event::Order { taxi: 1 }]);
    assert_eq!(
        (w.taxi(1).total_pickups, w.taxi(1).total_deliveries),
        (1, 1)
    );
}

/// [§9, BUG-10] At tps = 10 a press adds 0.1 progress: ten additions sum to
/// 0.9999999999999999, so the first cell needs 11 presses, then one every 10.
#[test]
fn at_tps_10_the_first_cell_needs_11_presses() {
    let mut w = scripted(8, 5, P, &[(0, 2)], &[(7, 4, 4, 4)], |c| c.tps = 10);
    let mut moves = Vec::new();
    for press in 1..=31 {
        let before = w.taxi(0).x;
        step(&mut w, Right);
        if w.taxi(0).x != before {
            moves.push(press);
        }
    }
    assert_eq!(moves, [11, 21, 31]);
}

/// [§9] constant_acceleration at tps = 1: thrust 0.33 per press, -0.25 per tick; presses 3
/// and 5 move; after NOOP the taxi coasts (MOVING) one more cell until the thrust is 0.
#[test]
fn constant_acceleration_moves_on_presses_3_and_5_then_coasts() {
    let mut w = scripted(10, 5, P, &[(0, 2)], &[(9, 4, 4, 4)], |c| {
        c.control = Control::ConstantAcceleration
    });
    let mut xs = Vec::new();
    for _ in 0..5 {
        step(&mut w, Right);
        xs.push(w.taxi(0).x);
    }
    assert_eq!(xs, [0, 0, 1, 1, 2]);
    assert_eq!(w.taxi(0).state, State::Moving);
    let mut coast = Vec::new();
    while w.taxi(0).state == State::Moving {
        step(&mut w, Noop);
        coast.push(w.taxi(0).x);
    }
    assert_eq!(
        *coast.last().unwrap(),
        3,
        "one more cell while coasting: {coast:?}"
    );
    assert_eq!(w.taxi(0).thrust, 0.0);
    // While MOVING a different direction is ignored: no brake, no turn.
    let mut w = scripted(10, 5, P, &[(0, 2)], &[(9, 4, 4, 4)], |c| {
        c.control = Control::ConstantAcceleration
    });
    step(&mut w, Right);
    step(&mut w, Down);
    assert_eq!(w.taxi(0).heading, Some(Right));
}

/// [BUG-18] A taxi spawned on its own pickup that only presses NOOP: corrected, PICKUP lasts
/// one tick (+1 once); compat keeps it PICKUP, and Reward0 pays +1 every tick.
#[test]
fn the_pickup_exploit_is_fixed_by_default_and_kept_under_compat() {
    for (compat, want) in [
        (Compat::NONE, [1.0, -0.00001, -0.00001, -0.00001, -0.00001]),
        (Compat::ALL, [1.0; 5]),
    ] {
        let mut w = scripted(5, 5, P, &[(2, 3)], &[(2, 3, 4, 4)], |c| c.compat = compat);
        let mut got = [0.0; 5];
        for r in &mut got {
            step(&mut w, Noop);
            *r = Rewards::REWARD0.of(w.taxi(0).state).0;
        }
        assert_eq!(got, want, "{compat:?}");
        assert_eq!(w.taxi(0).total_pickups, 1);
    }
}

/// [§14, BUG-5] Proximity sensors: nearest taxi at distance 1 or 2 per direction, else -1.
/// The original wraps negative coordinates (x = -1 reads column W-1): under compat a taxi at
/// x = 10 is "left, distance 1" of one at x = 0; corrected, outside the grid is empty, or a
/// wall with `sensor_walls`.
#[test]
fn sensors_see_two_cells_and_wrap_only_under_compat() {
    let spawns = [(0, 4), (10, 4), (0, 6), (2, 4)];
    let orders = [(5, 5, 9, 2); 4];
    let build = |compat: Compat, walls: bool| {
        scripted(11, 11, &[(9, 2)], &spawns, &orders, |c| {
            c.compat = compat;
            c.sensor_walls = walls;
        })
    };
    assert_eq!(
        sensors(&build(Compat::NONE, false), 0),
        [-1.0, 2.0, -1.0, 2.0]
    );
    assert_eq!(
        sensors(&build(Compat::ALL, false), 0),
        [1.0, 2.0, -1.0, 2.0]
    );
    assert_eq!(
        sensors(&build(Compat::NONE, true), 0),
        [1.0, 2.0, -1.0, 2.0]
    );
    // Past the right edge the original reads "empty" (IndexError caught).
    assert_eq!(
        sensors(&build(Compat::ALL, false), 1),
        [-1.0, -1.0, -1.0, -1.0]
    );
}

/// [§14] State0 of the spec's recorded sample: taxi at (0, 4) on 11x11, pickup (6, 2).
#[test]
fn state0_matches_the_recorded_sample() {
    let w = scripted(11, 11, &[(9, 2)], &[(0, 4)], &[(6, 2, 9, 2)], |_| {});
    let s = state0(&w, 0);
    let want = [
        0.0,
        4.0 / 11.0,
        6.0 / 11.0,
        2.0 / 11.0,
        -0.1,
        1.0,
        0.0,
        1.0,
        4.0 / 11.0,
        7.0 / 11.0,
        0.0,
        0.0,
    ];
    assert_eq!(s, want);
    assert_eq!(state1(&w, 0)[12..], [-1.0; 4]);
}

/// [§21, BUG-14] With respawn, destroyed co-agents come back at the end of the tick on a free
/// cell, IDLE, with a fresh order; without it they stay off the grid until reset.
#[test]
fn respawn_brings_destroyed_coagents_back_at_the_end_of_the_tick() {
    for respawn in [false, true] {
        let mut cfg =
            warehouse::engine::Config::new(&warehouse::engine::Map::load("11x11").unwrap(), 11);
        cfg.respawn = respawn;
        let mut w = World::new(cfg).unwrap();
        w.reset(3).unwrap();
        let mut crashed = false;
        for _ in 0..200 {
            step(&mut w, Noop);
            if w.taxi(0).state.is_down() {
                break;
            }
            let down = w.taxis()[1..].iter().filter(|t| t.state.is_down()).count();
            crashed |= w.events().iter().any(|e| matches!(e, Event::Crash { .. }));
            if respawn {
                assert_eq!(down, 0, "every co-agent is back after the tick");
                for t in &w.taxis()[1..] {
                    assert!(t.task.is_some() || t.state == State::Delivery);
                }
            }
        }
        assert!(crashed, "co-agents crash into each other within 200 ticks");
        if !respawn {
            assert!(w.on_grid() < 11);
        }
    }
}

/// [BUG-7] A reset hands out fresh orders by default; compat keeps every taxi's order,
/// picked-up progress included.
#[test]
fn reset_clears_orders_unless_compat() {
    for (compat, kept) in [(Compat::NONE, false), (Compat::ALL, true)] {
        let mut w = scripted(5, 5, P, &[(2, 2)], &[(2, 2, 4, 4)], |c| c.compat = compat);
        step(&mut w, Noop);
        assert_eq!(w.taxi(0).task.map(|o| o.picked_up), Some(true));
        w.reset(1).unwrap();
        assert_eq!(
            w.taxi(0).task.is_some_and(|o| o.picked_up),
            kept,
            "{compat:?}"
        );
        assert_eq!(w.taxi(0).total_pickups, 0, "stats are zeroed at spawn");
    }
}

/// [§12, §21] With coagent_wait_if_blocked, a co-agent waits in front of an occupied cell
/// instead of ramming it, and side-steps after 3 blocked ticks.
#[test]
fn waiting_coagents_do_not_ram_and_side_step() {
    let spawns = [(2, 2), (4, 2)];
    let orders = [(2, 2, 4, 4), (0, 2, 4, 4)];
    let mut w = scripted(7, 5, P, &spawns, &orders, |c| c.wait_if_blocked = true);
    // The learner stands still at (2, 2); the co-agent approaches from the right.
    let mut cells = Vec::new();
    for _ in 0..8 {
        step(&mut w, Noop);
        assert!(!w.taxi(0).state.is_down(), "{:?}", w.events());
        cells.push(w.taxi(1).cell().unwrap());
    }
    assert_eq!(cells[0], (3, 2));
    assert!(cells[1..4].iter().all(|&c| c == (3, 2)), "{cells:?}");
    assert!(cells.iter().any(|c| c.1 != 2), "it side-stepped: {cells:?}");
    // Without the option the same co-agent drives into the learner.
    let mut w = scripted(7, 5, P, &spawns, &orders, |_| {});
    step(&mut w, Noop);
    step(&mut w, Noop);
    assert_eq!(at(&w, 0), (None, State::Destroyed));
}

/// [§8, BUG-1] The action set is 0..=4; anything else is not an action.
#[test]
fn the_action_set_is_five_actions() {
    assert_eq!(Action::from_index(4), Some(Noop));
    assert_eq!(Action::from_index(5), None);
    assert_eq!(Action::from_index(-1), None);
}
