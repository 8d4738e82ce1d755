//! Helpers shared by the integration tests: small scripted worlds (rules as data) and pools.
#![allow(dead_code)]

use warehouse::engine::{
    Action, Compat, Config, Control, Script, Source, SpawnStrategy, State, World,
};

/// A `w x h` world with `points` as delivery points and one taxi per entry of `spawns` (taxi 0
/// the learner), deployed on those cells with `orders` handed out in taxi order at reset (and
/// later, as taxis ask); `tweak` adjusts the config first.
pub fn scripted(
    w: i32,
    h: i32,
    points: &[(i32, i32)],
    spawns: &[(i32, i32)],
    orders: &[(i32, i32, i32, i32)],
    tweak: impl FnOnce(&mut Config),
) -> World {
    let mut cfg = Config {
        width: w,
        height: h,
        delivery_points: points.to_vec(),
        spawn: SpawnStrategy::Random,
        taxis: spawns.len(),
        tps: 1,
        control: Control::Constant,
        respawn: false,
        wait_if_blocked: false,
        sensor_walls: false,
        compat: Compat::NONE,
    };
    tweak(&mut cfg);
    let mut world = World::new(cfg).expect("config");
    world
        .reset_with(Source::Script(Script::new(
            spawns.to_vec(),
            orders.to_vec(),
        )))
        .expect("reset");
    world
}

/// Give taxi 0 `a`, then tick.
pub fn step(world: &mut World, a: Action) {
    world.act(0, a);
    world.tick();
}

/// Taxi `i`'s cell (None off the grid) and state.
pub fn at(world: &World, i: usize) -> (Option<(i32, i32)>, State) {
    let t = world.taxi(i);
    (t.cell(), t.state)
}
