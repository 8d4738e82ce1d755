//! Where each episode's seed comes from.
//!
//! - [`Episodes::Endless`]: env `e`'s first episode starts from `episode_seed(seed, e)` and each
//!   next one from `mix_seed` of the previous seed (the chain a bridge's own auto-reset follows),
//!   so a learner's run is the same whether the pool or the `PoolEnv` resets it.
//! - [`Episodes::Numbered`]: episodes `0..count`, each from `episode_seed(seed, index)`,
//!   claimed in order by whichever env is free, from a counter that several pools (one per
//!   worker thread) may share. An env goes idle once the count is reached. Each episode's result
//!   depends only on its index, never on the thread or env that played it.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use bot_host_sdk::rng::mix_seed;

/// The seed of episode (or env) `index` of a run seeded with `seed`.
pub fn episode_seed(seed: u64, index: usize) -> u64 {
    mix_seed(seed ^ mix_seed(index as u64))
}

/// Numbered episodes `0..count` of a run, handed out in order.
#[derive(Debug)]
pub struct EpisodeCounter {
    seed: u64,
    first: usize,
    count: usize,
    next: AtomicUsize,
    stopped: AtomicBool,
}

impl EpisodeCounter {
    pub fn new(seed: u64, count: usize) -> Arc<EpisodeCounter> {
        EpisodeCounter::range(seed, 0..count)
    }

    /// Episodes `range.start..range.end` of a run seeded with `seed` (a part of a run).
    pub fn range(seed: u64, range: std::ops::Range<usize>) -> Arc<EpisodeCounter> {
        Arc::new(EpisodeCounter {
            seed,
            first: range.start,
            count: range.end,
            next: AtomicUsize::new(range.start),
            stopped: AtomicBool::new(false),
        })
    }

    /// The next episode's index and seed, or `None` when all have been handed out.
    pub fn claim(&self) -> Option<(usize, u64)> {
        if self.stopped.load(Ordering::SeqCst) || self.exhausted() {
            return None;
        }
        let i = self.next.fetch_add(1, Ordering::SeqCst);
        (i < self.count && !self.stopped.load(Ordering::SeqCst))
            .then(|| (i, episode_seed(self.seed, i)))
    }

    /// Whether every episode has been handed out.
    pub fn exhausted(&self) -> bool {
        self.stopped.load(Ordering::SeqCst) || self.next.load(Ordering::SeqCst) >= self.count
    }

    /// Hand out nothing more (other workers stop at their next claim).
    pub fn stop(&self) {
        self.stopped.store(true, Ordering::SeqCst);
    }

    /// The first episode's index.
    pub fn first(&self) -> usize {
        self.first
    }

    /// One past the last episode's index.
    pub fn end(&self) -> usize {
        self.count
    }
}

/// A run's episode plan.
#[derive(Debug, Clone)]
pub enum Episodes {
    Endless { seed: u64 },
    Numbered(Arc<EpisodeCounter>),
}

impl Episodes {
    /// `count` numbered episodes from `seed`, for one pool.
    pub fn numbered(seed: u64, count: usize) -> Episodes {
        Episodes::Numbered(EpisodeCounter::new(seed, count))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Protects the plan's contract: indices in order, each with its own seed, then nothing.
    #[test]
    fn a_counter_hands_out_each_episode_once_in_order() {
        let c = EpisodeCounter::range(5, 2..4);
        assert_eq!(c.claim(), Some((2, episode_seed(5, 2))));
        assert_eq!(c.claim(), Some((3, episode_seed(5, 3))));
        assert!(c.exhausted());
        assert_eq!(c.claim(), None);
        assert_eq!(c.claim(), None);
    }

    /// `serve` without `--games` plays "forever" (`usize::MAX` episodes): stopping it after an
    /// error must still stop every worker.
    #[test]
    fn stop_ends_even_an_unbounded_plan() {
        let c = EpisodeCounter::new(0, usize::MAX);
        assert!(c.claim().is_some());
        c.stop();
        assert!(c.exhausted());
        assert_eq!(c.claim(), None);
    }
}
