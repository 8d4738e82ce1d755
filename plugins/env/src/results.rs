//! The results of every run, whatever drove it: one [`EpisodeRow`] per finished episode of a
//! host row, and their [`Summary`] (the `--json` line). `play`'s table and CSV, `serve`'s
//! report, the learners' evaluation and training metrics are all written from these.

use serde::Serialize;

/// How an episode ended for the row's player.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Win,
    Loss,
    Draw,
}

impl Outcome {
    /// For a row playing as `player`, given the winner the game named (`None` or -1: a draw).
    pub fn of(winner: Option<i32>, player: i32) -> Outcome {
        match winner {
            Some(w) if w == player => Outcome::Win,
            Some(w) if w >= 0 => Outcome::Loss,
            _ => Outcome::Draw,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Outcome::Win => "win",
            Outcome::Loss => "loss",
            Outcome::Draw => "draw",
        }
    }
}

/// One finished episode of one host row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EpisodeRow {
    /// The episode's number in its plan (numbered plans), or its sequence number in the env
    /// (endless plans).
    pub index: usize,
    pub seed: u64,
    /// The env of the pool and the row of the vector env that played it.
    pub env: usize,
    pub row: usize,
    /// The row's player slot (game order).
    pub player: usize,
    /// Sum of the row's rewards and safety costs over the episode.
    pub ret: f64,
    pub cost: f64,
    /// Environment steps the episode lasted.
    pub steps: u64,
    pub outcome: Outcome,
    /// The winner's player slot, if the game named one.
    pub winner: Option<i32>,
    /// Whether the episode ended by a time limit rather than by a real end.
    pub truncated: bool,
}

/// Counts and means of some episodes: the `--json` summary line. Field order is part of the
/// CLI contract.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Summary {
    pub episodes: usize,
    pub wins: usize,
    pub losses: usize,
    pub draws: usize,
    /// `None` (JSON `null`) when no episode was counted.
    pub mean_return: Option<f64>,
    pub mean_cost: Option<f64>,
    pub steps: u64,
}

impl Summary {
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a EpisodeRow>) -> Summary {
        let mut s = Summary::default();
        let (mut ret, mut cost) = (0.0, 0.0);
        for r in rows {
            s.episodes += 1;
            match r.outcome {
                Outcome::Win => s.wins += 1,
                Outcome::Loss => s.losses += 1,
                Outcome::Draw => s.draws += 1,
            }
            ret += r.ret;
            cost += r.cost;
            s.steps += r.steps;
        }
        if s.episodes > 0 {
            let n = s.episodes as f64;
            s.mean_return = Some(ret / n);
            s.mean_cost = Some(cost / n);
        }
        s
    }

    pub fn win_rate(&self) -> f64 {
        self.wins as f64 / self.episodes.max(1) as f64
    }

    /// Mean episode length in env steps (NaN without episodes).
    pub fn mean_len(&self) -> f64 {
        if self.episodes == 0 {
            f64::NAN
        } else {
            self.steps as f64 / self.episodes as f64
        }
    }

    pub fn json_line(&self) -> String {
        serde_json::to_string(self).expect("summary serialises")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ep(outcome: Outcome, ret: f64) -> EpisodeRow {
        EpisodeRow {
            index: 0,
            seed: 0,
            env: 0,
            row: 0,
            player: 0,
            ret,
            cost: 1.0,
            steps: 10,
            outcome,
            winner: None,
            truncated: false,
        }
    }

    /// Protects the `--json` contract: counts, means and the documented field order.
    #[test]
    fn summary_counts_outcomes_and_keeps_the_documented_field_order() {
        let r = [
            ep(Outcome::Win, 1.0),
            ep(Outcome::Loss, -1.0),
            ep(Outcome::Win, 3.0),
        ];
        assert_eq!(
            Summary::of(&r).json_line(),
            r#"{"episodes":3,"wins":2,"losses":1,"draws":0,"mean_return":1.0,"mean_cost":1.0,"steps":30}"#
        );
    }

    #[test]
    fn no_episodes_have_no_means() {
        let s = Summary::of(&[]);
        assert!(s.json_line().contains(r#""mean_return":null"#));
        assert_eq!(s.win_rate(), 0.0);
    }

    #[test]
    fn outcomes_follow_the_named_winner() {
        assert_eq!(Outcome::of(Some(1), 1), Outcome::Win);
        assert_eq!(Outcome::of(Some(0), 1), Outcome::Loss);
        assert_eq!(Outcome::of(Some(-1), 1), Outcome::Draw);
        assert_eq!(Outcome::of(None, 0), Outcome::Draw);
    }
}
