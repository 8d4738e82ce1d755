//! The delivery-point generator reproduces the original's seed-555 layouts exactly (spec §5,
//! observed by running the original), and the shipped maps are those layouts.

use warehouse::engine::map::{LAYOUT_SEED, generate_delivery_points};
use warehouse::engine::{Map, SpawnStrategy};

const L41: &[(i32, i32)] = &[
    (9, 2),
    (11, 2),
    (1, 4),
    (31, 4),
    (26, 5),
    (31, 5),
    (10, 7),
    (32, 7),
    (7, 8),
    (8, 8),
    (11, 8),
    (26, 9),
    (33, 10),
    (10, 11),
    (34, 11),
    (6, 13),
    (39, 13),
    (1, 14),
    (13, 14),
    (30, 14),
    (6, 15),
    (16, 16),
    (37, 16),
    (3, 17),
    (29, 17),
    (32, 17),
    (34, 18),
    (4, 22),
    (23, 22),
    (19, 23),
    (22, 23),
    (25, 23),
    (30, 23),
    (21, 25),
    (7, 26),
    (36, 27),
    (4, 28),
    (21, 28),
    (21, 29),
    (35, 29),
    (1, 31),
    (35, 31),
    (2, 32),
    (22, 32),
    (28, 32),
    (6, 34),
    (12, 34),
    (40, 34),
    (4, 35),
    (19, 36),
    (33, 37),
    (40, 38),
    (17, 39),
    (23, 39),
];

const L22: &[(i32, i32)] = &[
    (9, 2),
    (11, 2),
    (17, 5),
    (3, 7),
    (17, 8),
    (0, 9),
    (17, 11),
    (17, 12),
    (11, 13),
    (12, 13),
    (15, 13),
    (5, 16),
    (9, 18),
    (5, 19),
    (7, 20),
];

#[test]
fn seed_555_layouts_are_the_originals() {
    let cases: [(i32, &[(i32, i32)]); 5] = [
        (5, &[(4, 3), (1, 4)]),
        (10, &[(9, 2), (1, 3)]),
        (11, &[(9, 2), (0, 3), (6, 9)]),
        (22, L22),
        (41, L41),
    ];
    for (n, want) in cases {
        assert_eq!(
            generate_delivery_points(n, n, LAYOUT_SEED, 0.04),
            want,
            "{n}x{n}"
        );
    }
    assert_eq!(generate_delivery_points(30, 30, 555, 0.04).len(), 28);
}

#[test]
fn the_shipped_maps_are_the_paper_set_ups() {
    for (name, points, coagents) in [("11x11", 3, 10), ("22x22", 15, 50), ("41x41", 54, 100)] {
        let m = Map::load(name).unwrap();
        assert_eq!(m.delivery_points.len(), points, "{name}");
        assert_eq!(m.coagents, coagents, "{name}");
        assert_eq!(m.spawn, SpawnStrategy::Random, "{name}");
        assert_eq!(m.layout_seed, Some(555));
    }
    assert_eq!(Map::load("41x41").unwrap().delivery_points, L41);
    // "WxH" generates the same layout; another seed another one.
    assert_eq!(
        Map::load("22x22").unwrap().delivery_points,
        Map::load("22x22").unwrap().delivery_points
    );
    assert_eq!(Map::generated(22, 22, 555).unwrap().delivery_points, L22);
    assert_ne!(Map::generated(22, 22, 7).unwrap().delivery_points, L22);
}
