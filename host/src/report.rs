//! Turning episode results into the results table, the `--json` summary line and CSV rows.

use std::fmt::Write as _;
use std::time::Duration;

use serde::Serialize;

use crate::runner::{EpisodeResult, Outcome};

/// The `--json` summary line; field order is part of the CLI contract.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub episodes: usize,
    pub wins: usize,
    pub losses: usize,
    pub draws: usize,
    /// `None` (JSON `null`) when a bridge bot drives the agent's slot.
    pub mean_return: Option<f64>,
    pub mean_cost: Option<f64>,
    pub steps: u64,
}

/// Mean and sample standard deviation.
pub fn mean_std(xs: &[f64]) -> (f64, f64) {
    if xs.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = if xs.len() > 1 {
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

fn column(
    results: &[EpisodeResult],
    f: impl Fn(&EpisodeResult) -> Option<f64>,
) -> Option<Vec<f64>> {
    results.iter().map(f).collect()
}

impl Summary {
    pub fn of(results: &[EpisodeResult]) -> Summary {
        let count = |o: Outcome| results.iter().filter(|r| r.outcome == o).count();
        let mean = |v: Option<Vec<f64>>| v.filter(|v| !v.is_empty()).map(|v| mean_std(&v).0);
        Summary {
            episodes: results.len(),
            wins: count(Outcome::Win),
            losses: count(Outcome::Loss),
            draws: count(Outcome::Draw),
            mean_return: mean(column(results, |r| r.ret)),
            mean_cost: mean(column(results, |r| r.cost)),
            steps: results.iter().map(|r| r.steps).sum(),
        }
    }

    pub fn json_line(&self) -> String {
        serde_json::to_string(self).expect("summary serialises")
    }
}

/// Peak resident set size of this process in KiB (Linux `VmHWM`), if readable.
pub fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

/// The human-readable results table.
pub fn table(title: &str, results: &[EpisodeResult], elapsed: Duration) -> String {
    let s = Summary::of(results);
    let n = s.episodes.max(1) as f64;
    let pct = |k: usize| 100.0 * k as f64 / n;
    let mut t = String::new();
    let _ = writeln!(t, "{title}");
    let _ = writeln!(t, "  {:<14} {:>8} {:>8}", "", "count", "share");
    for (name, k) in [("wins", s.wins), ("losses", s.losses), ("draws", s.draws)] {
        let _ = writeln!(t, "  {name:<14} {k:>8} {:>7.1}%", pct(k));
    }
    let spread = |v: Option<Vec<f64>>| match v {
        Some(v) if !v.is_empty() => {
            let (m, sd) = mean_std(&v);
            format!("{m:>10.3} ± {sd:.3} (sd)")
        }
        _ => format!("{:>10}", "n/a (bridge bot)"),
    };
    let _ = writeln!(
        t,
        "  {:<14} {}",
        "return",
        spread(column(results, |r| r.ret))
    );
    let _ = writeln!(
        t,
        "  {:<14} {}",
        "cost",
        spread(column(results, |r| r.cost))
    );
    let lens: Vec<f64> = results.iter().map(|r| r.steps as f64).collect();
    let (ml, sl) = mean_std(&lens);
    let _ = writeln!(t, "  {:<14} {ml:>10.1} ± {sl:.1} (sd)", "episode steps");
    let secs = elapsed.as_secs_f64().max(1e-9);
    let _ = writeln!(
        t,
        "  {:<14} {:>10} in {:.2} s ({:.0} steps/s)",
        "env steps",
        s.steps,
        secs,
        s.steps as f64 / secs
    );
    if let Some(kib) = peak_rss_kib() {
        let _ = writeln!(t, "  {:<14} {:>10.1} MiB", "peak RSS", kib as f64 / 1024.0);
    }
    t
}

/// Per-episode CSV: `episode,seed,outcome,winner,return,cost,steps`.
pub fn csv(results: &[EpisodeResult]) -> String {
    let mut out = String::from("episode,seed,outcome,winner,return,cost,steps\n");
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for r in results {
        let outcome = match r.outcome {
            Outcome::Win => "win",
            Outcome::Loss => "loss",
            Outcome::Draw => "draw",
        };
        let winner = r.winner.map(|w| w.to_string()).unwrap_or_default();
        let _ = writeln!(
            out,
            "{},{},{outcome},{winner},{},{},{}",
            r.index,
            r.seed,
            opt(r.ret),
            opt(r.cost),
            r.steps
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ep(outcome: Outcome, ret: Option<f64>) -> EpisodeResult {
        EpisodeResult {
            index: 0,
            seed: 0,
            ret,
            cost: ret.map(|_| 1.0),
            steps: 10,
            outcome,
            winner: None,
        }
    }

    #[test]
    fn summary_counts_outcomes_and_keeps_the_documented_field_order() {
        let r = [
            ep(Outcome::Win, Some(1.0)),
            ep(Outcome::Loss, Some(-1.0)),
            ep(Outcome::Win, Some(3.0)),
        ];
        assert_eq!(
            Summary::of(&r).json_line(),
            r#"{"episodes":3,"wins":2,"losses":1,"draws":0,"mean_return":1.0,"mean_cost":1.0,"steps":30}"#
        );
    }

    #[test]
    fn a_bridge_driven_agent_has_no_return() {
        let s = Summary::of(&[ep(Outcome::Draw, None)]);
        assert_eq!(s.mean_return, None);
        assert!(s.json_line().contains(r#""mean_return":null"#));
    }

    #[test]
    fn sample_standard_deviation() {
        let (m, sd) = mean_std(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m, 5.0);
        assert!((sd - 2.138).abs() < 1e-3);
    }
}
