//! Properties over random map sizes, rule sets, action sets and seeds: legal actions never
//! fail, masks always offer a move, observations stay within the spec's bounds.

use bot_host_sdk::{DirectPool, Rng, event_kind};
use linewars::{LineWars, random_legal_actions};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn random_legal_play_is_always_valid(
        w in 4i64..40,
        h in 2i64..20,
        head in any::<bool>(),
        compat in any::<bool>(),
        actions in 0usize..3,
        seed in any::<u64>(),
    ) {
        let config = format!(
            r#"{{"players": ["host", "host"], "options": {{"width": {w}, "height": {h}, "rules": "{}", "compat_2017": {compat}, "actions": "{}", "tick_limit": 3000, "frame_skip": 5}}}}"#,
            if head { "head" } else { "2017" },
            ["dlw13", "seed12", "head12"][actions],
        );
        let mut p = DirectPool::<LineWars>::new(&config, 1).unwrap();
        p.reset(&[0], &[seed]).unwrap();
        let spec = p.spec().clone();
        let m = spec.action.mask_len();
        let mut rng = Rng::seed(seed);
        let mut a = [0i32; 2];
        for _ in 0..spec.max_episode_steps.unwrap() {
            prop_assert!(p.planes_u8.iter().all(|&v| v <= 1));
            prop_assert!(p.vector.iter().all(|v| (0.0..=1.0).contains(v)));
            for row in 0..2 {
                let mask = &p.mask[row * m..(row + 1) * m];
                prop_assert!(mask.contains(&1));
                random_legal_actions(mask, &spec.action.nvec, &mut rng, &mut a[row..row + 1]);
            }
            p.step(&[0], &a).unwrap();
            // Orders are applied player 1 first, so player 2's legal build can find the cell
            // just taken; with the compat queue bug a queued purchase reports a failure.
            for e in p.env_events(0).iter().filter(|e| e.kind == event_kind::ACTION_FAILED) {
                let name = &spec.action.names[0][e.value as usize];
                let explained = (e.player == 1 && name.starts_with("build_"))
                    || (compat && name.starts_with("buy_"));
                prop_assert!(explained, "player {} failed a legal {}", e.player, name);
            }
            if p.terminated[0] != 0 {
                break;
            }
        }
        prop_assert_eq!(p.terminated[0], 1);
    }
}
