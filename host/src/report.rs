//! Writing episode rows as the results table and the per-episode CSV; the `--json` line is
//! [`Summary::json_line`]. Every command that reports episodes writes them from the one
//! results type, [`EpisodeRow`] and its [`Summary`].

use std::fmt::Write as _;
use std::time::Duration;

use bot_host_env::{EpisodeRow, Summary};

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

/// Peak resident set size of this process in KiB (Linux `VmHWM`), if readable.
pub fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

/// The human-readable results table.
pub fn table(title: &str, results: &[EpisodeRow], elapsed: Duration) -> String {
    let s = Summary::of(results);
    let n = s.episodes.max(1) as f64;
    let pct = |k: usize| 100.0 * k as f64 / n;
    let mut t = String::new();
    let _ = writeln!(t, "{title}");
    let _ = writeln!(t, "  {:<14} {:>8} {:>8}", "", "count", "share");
    for (name, k) in [("wins", s.wins), ("losses", s.losses), ("draws", s.draws)] {
        let _ = writeln!(t, "  {name:<14} {k:>8} {:>7.1}%", pct(k));
    }
    let spread = |v: Vec<f64>| {
        if v.is_empty() {
            format!("{:>10}", "n/a")
        } else {
            let (m, sd) = mean_std(&v);
            format!("{m:>10.3} ± {sd:.3} (sd)")
        }
    };
    let column = |f: fn(&EpisodeRow) -> f64| results.iter().map(f).collect::<Vec<f64>>();
    let _ = writeln!(t, "  {:<14} {}", "return", spread(column(|r| r.ret)));
    let _ = writeln!(t, "  {:<14} {}", "cost", spread(column(|r| r.cost)));
    let (ml, sl) = mean_std(&column(|r| r.steps as f64));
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
pub fn csv(results: &[EpisodeRow]) -> String {
    let mut out = String::from("episode,seed,outcome,winner,return,cost,steps\n");
    for r in results {
        let winner = r.winner.map(|w| w.to_string()).unwrap_or_default();
        let _ = writeln!(
            out,
            "{},{},{},{winner},{},{},{}",
            r.index,
            r.seed,
            r.outcome.name(),
            r.ret,
            r.cost,
            r.steps
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use bot_host_env::Outcome;

    fn ep(index: usize, outcome: Outcome, ret: f64) -> EpisodeRow {
        EpisodeRow {
            index,
            seed: 7,
            env: 0,
            row: 0,
            player: 0,
            ret,
            cost: 1.0,
            steps: 10,
            outcome,
            winner: Some(0),
            truncated: false,
        }
    }

    /// Protects the `--csv` contract: header and one line per episode, in the documented order.
    #[test]
    fn csv_has_one_line_per_episode_in_the_documented_columns() {
        let r = [ep(0, Outcome::Win, 1.5), ep(1, Outcome::Loss, -1.0)];
        assert_eq!(
            csv(&r),
            "episode,seed,outcome,winner,return,cost,steps\n0,7,win,0,1.5,1,10\n1,7,loss,0,-1,1,10\n"
        );
    }

    #[test]
    fn the_table_counts_outcomes() {
        let r = [ep(0, Outcome::Win, 1.0), ep(1, Outcome::Win, 3.0)];
        let t = table("t", &r, Duration::from_secs(1));
        assert!(t.contains("wins                  2   100.0%"), "{t}");
        assert!(t.contains("return              2.000 ± 1.414 (sd)"), "{t}");
    }

    #[test]
    fn sample_standard_deviation() {
        let (m, sd) = mean_std(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m, 5.0);
        assert!((sd - 2.138).abs() < 1e-3);
    }
}
