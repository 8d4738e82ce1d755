//! metrics.csv: one row per evaluation (the run's figures, then the algorithm's diagnostics),
//! kept in memory and rewritten atomically at every row, so the file is always whole; and
//! curves.svg, its charts (`bot_host_plots::training_curves`), redrawn with every row.

use std::path::{Path, PathBuf};

use bot_host_nn::checkpoint::write_atomic;

use crate::LearnError;
use crate::run::Progress;

/// metrics.csv, kept in memory and rewritten atomically at every row, with curves.svg.
pub(crate) struct Metrics {
    path: PathBuf,
    curves: PathBuf,
    lines: Vec<String>,
}

const COLUMNS: &str = "env_steps,wall_s,steps_per_s,updates,episodes,mean_return,win_rate,\
    mean_cost,cumulative_cost,cost_rate,safety_violations_per_10k,cpu_s,kwh,kg_co2eq";

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6}")
    } else {
        String::new()
    }
}

impl Metrics {
    pub(crate) fn open(
        dir: &Path,
        diag: &[&str],
        resumed_at: Option<u64>,
    ) -> Result<Metrics, LearnError> {
        let path = dir.join("metrics.csv");
        let mut header = COLUMNS.to_owned();
        diag.iter().for_each(|d| {
            header.push(',');
            header.push_str(d);
        });
        let mut lines = vec![header];
        if let Some(step) = resumed_at {
            // Keep the rows up to the checkpoint; later ones belong to the part being redone.
            let old = std::fs::read_to_string(&path).unwrap_or_default();
            lines.extend(
                old.lines()
                    .skip(1)
                    .filter(|l| {
                        l.split(',')
                            .next()
                            .and_then(|s| s.parse::<u64>().ok())
                            .is_some_and(|s| s <= step)
                    })
                    .map(str::to_owned),
            );
        }
        let curves = dir.join("curves.svg");
        let m = Metrics {
            path,
            curves,
            lines,
        };
        m.write()?;
        Ok(m)
    }

    pub(crate) fn push(&mut self, p: &Progress, diag: &[(&str, f64)]) -> Result<(), LearnError> {
        let mut row = format!("{},{}", p.env_steps, num(p.wall_s));
        let figures = [
            num(p.steps_per_s),
            p.updates.to_string(),
            p.episodes.to_string(),
            num(p.mean_return),
            num(p.win_rate),
            num(p.mean_cost),
            num(p.cumulative_cost),
            num(p.cost_rate),
            num(p.safety_violations_per_10k),
            num(p.cpu_s),
            // Energy needs more digits than six decimals: a short run uses micro-kWh.
            format!("{:.9}", p.kwh),
            format!("{:.9}", p.kg_co2eq),
        ];
        for f in figures {
            row.push(',');
            row.push_str(&f);
        }
        for (_, v) in diag {
            row.push(',');
            row.push_str(&num(*v));
        }
        self.lines.push(row);
        self.write()
    }

    fn write(&self) -> Result<(), LearnError> {
        let mut text = self.lines.join("\n");
        text.push('\n');
        write_atomic(&self.path, text.as_bytes())?;
        let svg = bot_host_plots::training_curves(&text)
            .map_err(|e| LearnError::run(&self.path, e.to_string()))?;
        Ok(write_atomic(&self.curves, svg.as_bytes())?)
    }
}
