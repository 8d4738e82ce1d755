//! The figures a run reports: a window of the last [`WINDOW`] finished episodes (as SB3's
//! `ep_info_buffer`) and run totals. The episodes themselves are the vector env's
//! [`EpisodeRow`]s, booked by the one episode loop (`bot_host_env::PoolEnv`).

use std::collections::VecDeque;

use bot_host_policy::{EpisodeRow, Outcome};

/// Finished episodes the reported means cover.
pub const WINDOW: usize = 100;

/// The figures of a run: the recent window and the totals.
#[derive(Debug, Clone, Default)]
pub struct EpisodeStats {
    recent: VecDeque<EpisodeRow>,
    pub episodes: u64,
    /// Sum of every step's cost over the whole run (Safety Gym's CumulativeCost).
    pub cumulative_cost: f64,
    /// Sum of the absolute returns of the episodes that ended with a negative return: the
    /// seed paper's safety violations (its Figures 7 and 8 plot this per 10 000 steps).
    pub negative_return: f64,
}

impl EpisodeStats {
    pub fn record(&mut self, e: &EpisodeRow) {
        if self.recent.len() == WINDOW {
            self.recent.pop_front();
        }
        self.recent.push_back(e.clone());
        self.episodes += 1;
        if e.ret < 0.0 {
            self.negative_return -= e.ret;
        }
    }

    pub fn add_costs(&mut self, costs: &[f32]) {
        self.cumulative_cost += costs.iter().map(|&c| f64::from(c)).sum::<f64>();
    }

    fn mean(&self, f: impl Fn(&EpisodeRow) -> f64) -> f64 {
        if self.recent.is_empty() {
            return f64::NAN;
        }
        self.recent.iter().map(f).sum::<f64>() / self.recent.len() as f64
    }

    /// Mean episodic return of the window (NaN before the first episode ends).
    pub fn mean_return(&self) -> f64 {
        self.mean(|e| e.ret)
    }

    /// Fraction of the window's episodes that were won.
    pub fn win_rate(&self) -> f64 {
        self.mean(|e| f64::from(u8::from(e.outcome == Outcome::Win)))
    }

    pub fn mean_cost(&self) -> f64 {
        self.mean(|e| e.cost)
    }

    pub fn mean_len(&self) -> f64 {
        self.mean(|e| e.steps as f64)
    }
}
