//! [`ActionSpace`]: the flat action layout of an `EnvSpec`.
//!
//! An action row is `cells * nvec.len()` values laid out cell by cell; its mask (and a
//! network's logits) is `cells * sum(nvec)` entries, also cell by cell. Each (cell, component)
//! pair is one *branch*: an independent categorical choice among `nvec[component]` values.

use bot_host_sdk::{ActionLayout, EnvSpec};

use crate::NnError;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ActionSpace {
    /// Values of each component.
    pub nvec: Vec<i64>,
    /// 1 for a global layout, `height * width` per cell.
    pub cells: usize,
    pub per_cell: bool,
    /// Offset of each component inside one cell's logits.
    pub offsets: Vec<i64>,
}

impl ActionSpace {
    pub fn new(spec: &EnvSpec) -> Result<ActionSpace, NnError> {
        let a = &spec.action;
        if a.nvec.is_empty() || a.nvec.contains(&0) {
            return Err(NnError::Spec(format!(
                "env `{}`: action nvec {:?} must be non-empty with every component > 0",
                spec.name, a.nvec
            )));
        }
        let per_cell = a.layout == ActionLayout::PerCell;
        let want = if per_cell {
            spec.planes.height * spec.planes.width
        } else {
            1
        };
        if a.cells != want || want == 0 {
            return Err(NnError::Spec(format!(
                "env `{}`: action layout {:?} has {} cells; expected {want} (planes {}x{})",
                spec.name, a.layout, a.cells, spec.planes.height, spec.planes.width
            )));
        }
        let nvec: Vec<i64> = a.nvec.iter().map(|&n| i64::from(n)).collect();
        let offsets = nvec
            .iter()
            .scan(0, |acc, &n| {
                let o = *acc;
                *acc += n;
                Some(o)
            })
            .collect();
        Ok(ActionSpace {
            nvec,
            cells: a.cells,
            per_cell,
            offsets,
        })
    }

    pub fn components(&self) -> usize {
        self.nvec.len()
    }

    /// Values per action row.
    pub fn action_len(&self) -> usize {
        self.cells * self.nvec.len()
    }

    /// Logits (and mask bytes) of one cell.
    pub fn logits_per_cell(&self) -> i64 {
        self.nvec.iter().sum()
    }

    /// Logits (and mask bytes) per row.
    pub fn logits_len(&self) -> usize {
        self.cells * self.logits_per_cell() as usize
    }

    /// `(logit offset, size)` of every branch of a row, in action-row order.
    pub fn branches(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let per_cell = self.logits_per_cell() as usize;
        (0..self.cells).flat_map(move |c| {
            self.nvec
                .iter()
                .zip(&self.offsets)
                .map(move |(&n, &o)| (c * per_cell + o as usize, n as usize))
        })
    }
}
