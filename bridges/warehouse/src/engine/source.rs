//! Where a world's randomness comes from: spawn cells and orders are drawn from a [`Source`],
//! either one seeded generator (PCG, the workspace's `rand_pcg`) or a [`Script`] of recorded
//! spawn cells and orders consumed in sequence, so that an episode recorded from the Python
//! original replays exactly.
//!
//! A script never panics when it runs dry: it hands out a placeholder order and counts the
//! shortfall, which the replay reports as a difference.

use std::collections::VecDeque;

use rand::{Rng as _, SeedableRng};
use rand_pcg::Pcg64Mcg;

use super::Order;

/// Uniform in `0..n` (`n > 0`) by Lemire's multiply-shift with rejection: exact and branch-light.
#[inline]
pub fn below(rng: &mut Pcg64Mcg, n: usize) -> usize {
    debug_assert!(n > 0);
    let n = n as u64;
    loop {
        let m = (rng.next_u64() as u128) * (n as u128);
        let lo = m as u64;
        if lo >= n || lo >= n.wrapping_neg() % n {
            return (m >> 64) as usize;
        }
    }
}

/// An order drawn by a source (the same as [`Order`], not yet picked up).
pub type OrderDraw = (i32, i32, i32, i32);

/// Recorded spawn cells and orders, consumed front to back.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Script {
    pub spawns: VecDeque<(i32, i32)>,
    pub orders: VecDeque<OrderDraw>,
    /// Orders asked for after the script ran dry.
    pub missing_orders: usize,
}

impl Script {
    pub fn new(spawns: Vec<(i32, i32)>, orders: Vec<OrderDraw>) -> Script {
        Script {
            spawns: spawns.into(),
            orders: orders.into(),
            missing_orders: 0,
        }
    }

    pub fn next_spawn(&mut self) -> Option<(i32, i32)> {
        self.spawns.pop_front()
    }

    /// Queue more orders (the next tick's recorded ones).
    pub fn push_orders(&mut self, orders: impl IntoIterator<Item = OrderDraw>) {
        self.orders.extend(orders);
    }
}

/// The source of spawn cells and orders.
#[derive(Debug, Clone)]
pub enum Source {
    Seeded(Pcg64Mcg),
    Script(Script),
}

impl Source {
    pub fn seeded(seed: u64) -> Source {
        Source::Seeded(Pcg64Mcg::seed_from_u64(seed))
    }

    /// Restart from `seed` (a script becomes a seeded source).
    pub fn reseed(&mut self, seed: u64) {
        match self {
            Source::Seeded(r) => *r = Pcg64Mcg::seed_from_u64(seed),
            Source::Script(_) => *self = Source::seeded(seed),
        }
    }

    pub fn script_mut(&mut self) -> Option<&mut Script> {
        match self {
            Source::Script(s) => Some(s),
            Source::Seeded(_) => None,
        }
    }

    /// A fresh order (`OrderGenerator.add_task`, §6): pickup x uniform in 0..W, y uniform in
    /// 2..H, delivery uniform over `points`.
    #[inline]
    pub fn order(&mut self, width: i32, height: i32, points: &[(i32, i32)]) -> Order {
        match self {
            Source::Seeded(rng) => {
                let x0 = below(rng, width as usize) as i32;
                let y0 = 2 + below(rng, (height - 2) as usize) as i32;
                let (x1, y1) = points[below(rng, points.len())];
                Order::new(x0, y0, x1, y1)
            }
            Source::Script(s) => match s.orders.pop_front() {
                Some((x0, y0, x1, y1)) => Order::new(x0, y0, x1, y1),
                None => {
                    s.missing_orders += 1;
                    let (x1, y1) = points[0];
                    Order::new(0, 2, x1, y1)
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Protects the seeded draws: in range, every value reachable, same seed same stream.
    #[test]
    fn below_is_in_range_and_reproducible() {
        let mut a = Pcg64Mcg::seed_from_u64(9);
        let mut b = Pcg64Mcg::seed_from_u64(9);
        let mut seen = [0u32; 7];
        for _ in 0..7000 {
            let v = below(&mut a, 7);
            assert_eq!(v, below(&mut b, 7));
            seen[v] += 1;
        }
        assert!(seen.iter().all(|&c| c > 800), "{seen:?}");
    }

    /// A script that runs dry counts it instead of panicking.
    #[test]
    fn a_dry_script_counts_missing_orders() {
        let mut s = Source::Script(Script::new(vec![], vec![(1, 2, 3, 4)]));
        assert_eq!(s.order(5, 5, &[(0, 4)]), Order::new(1, 2, 3, 4));
        let _ = s.order(5, 5, &[(0, 4)]);
        assert_eq!(s.script_mut().unwrap().missing_orders, 1);
    }
}
