//! Masked categorical distributions over a MultiDiscrete action (global or per cell).
//!
//! Illegal logits are replaced by [`MASKED_LOGIT`] before the softmax (Huang & Ontañón 2020,
//! "A Closer Look at Invalid Action Masking", as CleanRL's `CategoricalMasked` does), so their
//! probability is exactly 0 in f32 and they carry no gradient. A branch with no legal value
//! falls back to value 0, as `bot_host_policy::random::sample_legal` does. Sampling happens on
//! the host from the probabilities with a seeded [`Rng`], walking legal entries only, so the
//! sampled action is legal by construction and play is reproducible on any device.

use bot_host_sdk::Rng;
use tch::{Kind, Tensor};

use crate::space::ActionSpace;

/// The logit given to illegal actions (CleanRL uses -1e8 too).
pub const MASKED_LOGIT: f64 = -1e8;

/// Per-branch masked log-probabilities of a batch.
#[derive(Debug)]
pub struct MaskedCategorical {
    /// Per component: `[B, cells, n_i]` log-probabilities.
    logp: Vec<Tensor>,
    /// Per component: `[B, cells, n_i]` legality.
    legal: Vec<Tensor>,
    batch: i64,
    cells: i64,
}

impl MaskedCategorical {
    /// `logits` `[B, L]` float, `mask` `[B, L]` bool (true = legal), `L = space.logits_len()`.
    pub fn new(logits: &Tensor, mask: &Tensor, space: &ActionSpace) -> MaskedCategorical {
        let b = logits.size()[0];
        let cells = space.cells as i64;
        let s = space.logits_per_cell();
        let lg = logits.view([b, cells, s]);
        let mk = mask.view([b, cells, s]);
        let mut logp = Vec::with_capacity(space.components());
        let mut legal = Vec::with_capacity(space.components());
        for (&n, &o) in space.nvec.iter().zip(&space.offsets) {
            let m = mk.narrow(2, o, n);
            let none = m.any_dim(2, true).logical_not();
            let first = Tensor::arange(n, (Kind::Int64, m.device())).eq(0);
            let m = m.logical_or(&none.logical_and(&first));
            let l = lg
                .narrow(2, o, n)
                .masked_fill(&m.logical_not(), MASKED_LOGIT);
            logp.push(l.log_softmax(-1, Kind::Float));
            legal.push(m);
        }
        MaskedCategorical {
            logp,
            legal,
            batch: b,
            cells,
        }
    }

    /// Log-probability of whole action rows `[B, cells * components]` (i64): the sum over
    /// branches. Returns `[B]`.
    pub fn log_prob(&self, actions: &Tensor) -> Tensor {
        let a = actions.view([self.batch, self.cells, self.logp.len() as i64]);
        let mut total = Tensor::zeros([self.batch], (Kind::Float, actions.device()));
        for (i, lp) in self.logp.iter().enumerate() {
            let ai = a.narrow(2, i as i64, 1);
            total += lp
                .gather(2, &ai, false)
                .squeeze_dim(2)
                .sum_dim_intlist(1, false, Kind::Float);
        }
        total
    }

    /// Entropy of the whole action `[B]`: the sum of the branch entropies, masked entries
    /// contributing 0.
    pub fn entropy(&self) -> Tensor {
        let mut total = Tensor::zeros([self.batch], (Kind::Float, self.logp[0].device()));
        for (lp, m) in self.logp.iter().zip(&self.legal) {
            let plogp = (lp.exp() * lp).where_self(m, &lp.zeros_like());
            total -= plogp.sum_dim_intlist([1, 2].as_slice(), false, Kind::Float);
        }
        total
    }

    /// Probabilities `[B, L]` in the logits' layout (for host-side sampling).
    pub fn probs(&self) -> Tensor {
        let p: Vec<Tensor> = self.logp.iter().map(Tensor::exp).collect();
        Tensor::cat(&p, 2).view([self.batch, -1])
    }

    /// The most likely legal value of every branch, `[B, cells * components]` i64.
    pub fn mode(&self) -> Tensor {
        let m: Vec<Tensor> = self.logp.iter().map(|lp| lp.argmax(2, true)).collect();
        Tensor::cat(&m, 2).view([self.batch, -1])
    }
}

/// Sample one action row from `probs` (one row of [`MaskedCategorical::probs`]), drawing each
/// branch among the values `mask` marks legal in proportion to their probability. A branch
/// with no legal value gets 0; a legal value is never skipped for lack of probability mass
/// (if every legal probability underflowed to 0, the draw is uniform among legal values).
pub fn sample_row(probs: &[f32], mask: &[u8], space: &ActionSpace, rng: &mut Rng, out: &mut [i32]) {
    for (slot, (off, n)) in out.iter_mut().zip(space.branches()) {
        let p = &probs[off..off + n];
        let m = &mask[off..off + n];
        *slot = draw(p, m, rng);
    }
}

fn draw(p: &[f32], m: &[u8], rng: &mut Rng) -> i32 {
    let legal = m.iter().filter(|&&x| x != 0).count();
    if legal == 0 {
        return 0;
    }
    let mass: f64 = p
        .iter()
        .zip(m)
        .filter(|(_, m)| **m != 0)
        .map(|(&q, _)| f64::from(q.max(0.0)))
        .sum();
    let u = rng.unit();
    if !(mass > 0.0 && mass.is_finite()) {
        let k = ((u * legal as f64) as usize).min(legal - 1);
        return m
            .iter()
            .enumerate()
            .filter(|(_, m)| **m != 0)
            .nth(k)
            .map_or(0, |(i, _)| i as i32);
    }
    let target = u * mass;
    let mut acc = 0.0;
    let mut last = 0;
    for (i, (&q, &ok)) in p.iter().zip(m).enumerate() {
        if ok == 0 {
            continue;
        }
        last = i;
        acc += f64::from(q.max(0.0));
        if acc > target {
            return i as i32;
        }
    }
    last as i32
}

/// The legal value of highest score of every branch of one row (greedy Q or policy mode on the
/// host); 0 for a branch with no legal value.
pub fn argmax_row(scores: &[f32], mask: &[u8], space: &ActionSpace, out: &mut [i32]) {
    for (slot, (off, n)) in out.iter_mut().zip(space.branches()) {
        let mut best: Option<(usize, f32)> = None;
        for i in 0..n {
            if mask[off + i] != 0 && best.is_none_or(|(_, b)| scores[off + i] > b) {
                best = Some((i, scores[off + i]));
            }
        }
        *slot = best.map_or(0, |(i, _)| i as i32);
    }
}

/// For every branch, the legal value of highest score (value 0 when none is legal), on the
/// device: `scores` `[B, L]`, `mask` `[B, L]` bool. Returns the chosen values `[B, K]` and
/// their flat logit indices `[B, K]` (i64), `K = cells * components`.
pub fn branch_argmax(scores: &Tensor, mask: &Tensor, space: &ActionSpace) -> (Tensor, Tensor) {
    let b = scores.size()[0];
    let cells = space.cells as i64;
    let s = space.logits_per_cell();
    let sc = scores.view([b, cells, s]);
    let mk = mask.view([b, cells, s]);
    let mut values = Vec::with_capacity(space.components());
    for (&n, &o) in space.nvec.iter().zip(&space.offsets) {
        let m = mk.narrow(2, o, n);
        let best = sc
            .narrow(2, o, n)
            .masked_fill(&m.logical_not(), f64::NEG_INFINITY)
            .argmax(2, true);
        let none = m.any_dim(2, true).logical_not();
        values.push(best.masked_fill(&none, 0));
    }
    let values = Tensor::cat(&values, 2).view([b, -1]);
    (
        values.shallow_clone(),
        &values + branch_offsets(space, scores.device()),
    )
}

/// The flat logit offset of every branch `[K]` (i64): add a branch's value to index its logit.
pub fn branch_offsets(space: &ActionSpace, device: tch::Device) -> Tensor {
    let off: Vec<i64> = space.branches().map(|(o, _)| o as i64).collect();
    Tensor::from_slice(&off).to_device(device)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bot_host_sdk::spec::*;

    fn space(nvec: Vec<u32>, layout: ActionLayout, h: usize, w: usize) -> ActionSpace {
        let spec = EnvSpec {
            name: "t".into(),
            players: vec![],
            planes: PlanesSpec {
                channels: 1,
                height: h,
                width: w,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: vec!["p".into()],
            },
            vector: VectorSpec {
                names: vec![],
                low: vec![],
                high: vec![],
            },
            action: ActionSpec {
                cells: if layout == ActionLayout::PerCell {
                    h * w
                } else {
                    1
                },
                layout,
                nvec,
                names: vec![],
            },
            max_events_per_step: 0,
            max_episode_steps: None,
            render: None,
        };
        ActionSpace::new(&spec).unwrap()
    }

    /// Protects the core masking promise: illegal logits get zero probability, so neither the
    /// tensor mode nor host sampling ever picks them, even when their raw logit is the largest.
    #[test]
    fn masked_values_have_zero_probability_and_are_never_sampled() {
        let sp = space(vec![3, 2], ActionLayout::PerCell, 1, 2);
        // Two cells x (3 + 2) logits; the masked ones have by far the highest raw logits.
        let logits = Tensor::from_slice(&[9f32, 0., 0., 0., 9., 0., 9., 0., 9., 9.]).view([1, 10]);
        let mask_u8 = [0u8, 1, 1, 1, 0, 1, 0, 1, 0, 0];
        let mask = Tensor::from_slice(&mask_u8)
            .view([1, 10])
            .to_kind(Kind::Bool);
        let d = MaskedCategorical::new(&logits, &mask, &sp);
        let probs: Vec<f32> = Vec::try_from(d.probs().view([-1])).unwrap();
        for (i, (&p, &m)) in probs.iter().zip(&mask_u8).enumerate() {
            if m == 0 && i != 8 {
                assert_eq!(p, 0.0, "masked logit {i} has probability {p}");
            }
        }
        // Cell 1, component 1 has no legal value: falls back to value 0 (logit 8).
        assert!((probs[8] - 1.0).abs() < 1e-6);
        let mode: Vec<i64> = Vec::try_from(d.mode().view([-1])).unwrap();
        assert_eq!(mode, vec![1, 0, 0, 0]);
        let mut rng = Rng::seed(3);
        let mut out = [0i32; 4];
        for _ in 0..500 {
            sample_row(&probs, &mask_u8, &sp, &mut rng, &mut out);
            assert!(out[0] != 0, "masked value drawn: {out:?}");
            assert_eq!(out[1], 0);
            assert_ne!(out[2], 1, "masked value drawn: {out:?}");
            assert_eq!(out[3], 0, "a branch with no legal value falls back to 0");
        }
    }

    /// Protects log_prob/entropy: they must equal the hand-computed masked softmax values.
    #[test]
    fn log_prob_and_entropy_match_the_masked_softmax() {
        let sp = space(vec![3], ActionLayout::Global, 1, 1);
        let logits = Tensor::from_slice(&[1f32, 2., 3.]).view([1, 3]);
        let mask = Tensor::from_slice(&[1u8, 0, 1])
            .view([1, 3])
            .to_kind(Kind::Bool);
        let d = MaskedCategorical::new(&logits, &mask, &sp);
        let z = 1f64.exp() + 3f64.exp();
        let (p0, p2) = (1f64.exp() / z, 3f64.exp() / z);
        let lp = f64::try_from(d.log_prob(&Tensor::from_slice(&[2i64]).view([1, 1]))).unwrap();
        assert!((lp - p2.ln()).abs() < 1e-5);
        let h = f64::try_from(d.entropy()).unwrap();
        assert!(
            (h + p0 * p0.ln() + p2 * p2.ln()).abs() < 1e-5,
            "entropy {h}"
        );
    }

    /// Protects the host-side draw: frequencies follow the probabilities of legal values.
    #[test]
    fn host_sampling_follows_the_probabilities() {
        let sp = space(vec![4], ActionLayout::Global, 1, 1);
        let probs = [0.1f32, 0.0, 0.6, 0.3];
        let mask = [1u8, 0, 1, 1];
        let mut rng = Rng::seed(11);
        let mut counts = [0u32; 4];
        let mut out = [0i32; 1];
        for _ in 0..10_000 {
            sample_row(&probs, &mask, &sp, &mut rng, &mut out);
            counts[out[0] as usize] += 1;
        }
        assert_eq!(counts[1], 0);
        assert!((counts[2] as f64 / 1e4 - 0.6).abs() < 0.03, "{counts:?}");
        let mut g = [0i32; 1];
        argmax_row(&[5.0, 9.0, 1.0, 2.0], &mask, &sp, &mut g);
        assert_eq!(g, [0], "argmax skips the masked best value");
    }
}
