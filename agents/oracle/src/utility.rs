//! Risk-aware action choice (seed eq. 20 to 22 and 30; docs/oracle.md "Acting"): the
//! risk-directed exploration signal `Psi(s,a) = w H - (1-w) E[R(s,a)] / max_a |E[R(s,a)]|`, the
//! utility `U(s,a) = rho (1 - Psi(s,a)) + (1 - rho) pi(a|s)`, each member's choice by `U`, and
//! the majority vote of the five members.
//!
//! Everything is per logit `[B, L]` and per branch (one (cell, component) choice): a
//! MultiDiscrete action is chosen, normalised and voted branch by branch. Illegal values never
//! count: maxima run over legal values, choices are legal argmaxes.
//!
//! - `H(s,a)` is the entropy of the prior over the next latent after taking `a` (one RSSM step
//!   per logit, the action input holding that value alone), exactly when the action has at most
//!   `psi_exact_max` logits; above that it is the prior entropy after a blank action, the same
//!   for every value. Like the reward term it is divided by its largest magnitude over the
//!   branch's legal values (the paper leaves H's scale open; this keeps both terms in [-1, 1]).
//! - A normaliser below 1e-8 makes its term 0 (no information, rather than a division by 0);
//!   the reward's normaliser is at least `psi_reward_floor` (see [`crate::hyper`]).
//! - Vote tie-break (deterministic): among values with the most votes, the one of highest mean
//!   utility over the five members; if that ties too, the lowest value.

use bot_host_nn::ActionSpace;
use bot_host_nn::dist::{branch_argmax, branch_offsets};
use tch::{Kind, Tensor};

use crate::world_model::{RssmState, WorldModel};

/// Each logit's branch maximum of `|x|` over legal values `[B, L]`.
pub fn branch_max_abs(x: &Tensor, mask: &Tensor, space: &ActionSpace) -> Tensor {
    let b = x.size()[0];
    let (cells, s) = (space.cells as i64, space.logits_per_cell());
    let xv = x.view([b, cells, s]);
    let mv = mask.view([b, cells, s]);
    let parts: Vec<Tensor> = space
        .nvec
        .iter()
        .zip(&space.offsets)
        .map(|(&n, &o)| {
            let m = mv.narrow(2, o, n);
            let a = xv.narrow(2, o, n).abs().masked_fill(&m.logical_not(), 0.0);
            a.amax([2].as_slice(), true).expand([b, cells, n], false)
        })
        .collect();
    Tensor::cat(&parts, 2).view([b, -1])
}

/// `x / max(max_legal |x|, floor)` per branch, 0 where that maximum is below 1e-8.
fn normalise(x: &Tensor, mask: &Tensor, space: &ActionSpace, floor: f64) -> Tensor {
    let m = branch_max_abs(x, mask, space);
    let ok = m.gt(1e-8);
    (x / m.clamp_min(floor.max(1e-8))).where_self(&ok, &x.zeros_like())
}

/// `Psi` per logit from the per-logit entropy and expected reward `[B, L]`; the reward's
/// normaliser is at least `reward_floor` (0 gives the paper's plain maximum).
pub fn psi(
    entropy: &Tensor,
    exp_reward: &Tensor,
    mask: &Tensor,
    space: &ActionSpace,
    w: f64,
    reward_floor: f64,
) -> Tensor {
    normalise(entropy, mask, space, 0.0) * w
        - normalise(exp_reward, mask, space, reward_floor) * (1.0 - w)
}

/// `U = rho (1 - Psi) + (1 - rho) pi` per logit.
pub fn utility(psi: &Tensor, pi: &Tensor, rho: f64) -> Tensor {
    (1.0 - psi) * rho + pi * (1.0 - rho)
}

/// The legal value of highest utility of every branch `[B, K]` (i64).
pub fn choose(u: &Tensor, mask: &Tensor, space: &ActionSpace) -> Tensor {
    branch_argmax(u, mask, space).0
}

/// Every member's choice by utility at once: `utilities` `[M, B, L]` give `[M, B, K]`.
pub fn choose_all(utilities: &Tensor, mask: &Tensor, space: &ActionSpace) -> Tensor {
    let s = utilities.size();
    let (m, b) = (s[0], s[1]);
    let u = utilities.reshape([m * b, -1]);
    choose(&u, &mask.repeat([m, 1]), space).view([m, b, -1])
}

/// The majority vote of the members' choices `[M, B, K]` per branch, ties broken by the mean
/// of the members' utilities `[M, B, L]`, then by the lowest value. Returns `[B, K]`.
pub fn vote(choices: &Tensor, utilities: &Tensor, mask: &Tensor, space: &ActionSpace) -> Tensor {
    let s = choices.size();
    let (m, b, k) = (s[0], s[1], s[2]);
    let off = branch_offsets(space, mask.device());
    let idx = (choices + off).permute([1, 0, 2]).reshape([b, m * k]);
    let mut counts = mask.zeros_like().to_kind(Kind::Float);
    let _ = counts.scatter_add_(1, &idx, &idx.ones_like().to_kind(Kind::Float));
    let mean_u = utilities.mean_dim(0, false, Kind::Float);
    let score = counts * 1e3 + mean_u.clamp(-100.0, 100.0);
    branch_argmax(&score, mask, space).0
}

/// The inputs of `Psi` for a batch in model state `state` with features `feat`: the entropy
/// of the next-latent prior per logit and the expected reward per logit, `[B, L]` each.
pub fn psi_inputs(
    wm: &WorldModel,
    state: &RssmState,
    feat: &Tensor,
    exact_max: usize,
) -> (Tensor, Tensor) {
    let l = wm.space.logits_len() as i64;
    let b = feat.size()[0];
    let (reward, _) = wm.reward_logits(feat);
    let dev = feat.device();
    let entropy = if l as usize <= exact_max {
        let idx = Tensor::arange(b, (Kind::Int64, dev)).repeat_interleave_self_int(l, 0, None);
        let rep = state.select(&idx);
        let eye = Tensor::eye(l, (Kind::Float, dev)).repeat([b, 1]);
        let (_, _, prior) = wm.transition(&rep, &eye);
        prior.entropy().view([b, l])
    } else {
        let blank = Tensor::zeros([b, l], (Kind::Float, dev));
        let (_, _, prior) = wm.transition(state, &blank);
        prior.entropy().unsqueeze(1).expand([b, l], false)
    };
    (entropy, reward)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bot_host_sdk::spec::*;

    pub(crate) fn space(nvec: Vec<u32>) -> ActionSpace {
        let spec = EnvSpec {
            name: "t".into(),
            players: vec![],
            planes: PlanesSpec {
                channels: 0,
                height: 0,
                width: 0,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: vec![],
            },
            vector: VectorSpec {
                names: vec!["v".into()],
                low: vec![0.0],
                high: vec![1.0],
            },
            action: ActionSpec {
                layout: ActionLayout::Global,
                nvec,
                cells: 1,
                names: vec![],
            },
            max_events_per_step: 0,
            max_episode_steps: None,
            render: None,
        };
        ActionSpace::new(&spec).unwrap()
    }

    fn t(v: &[f32]) -> Tensor {
        Tensor::from_slice(v).view([1, -1])
    }

    fn mask(v: &[u8]) -> Tensor {
        Tensor::from_slice(v).view([1, -1]).to_kind(Kind::Bool)
    }

    fn vals(x: &Tensor) -> Vec<f32> {
        Vec::try_from(x.view([-1]).to_kind(Kind::Float)).unwrap()
    }

    /// Protects eq. 20 and 22 on hand-made inputs: the normalisers run over legal values of
    /// each branch only, rho = 0 gives exactly pi, rho = 1 exactly 1 - Psi.
    #[test]
    fn psi_and_utility_follow_the_equations() {
        let sp = space(vec![3, 2]);
        let m = mask(&[1, 1, 0, 1, 1]);
        // Entropies; expected rewards (the masked 100 must not enter the normaliser).
        let h = t(&[1.0, 2.0, 50.0, -4.0, 2.0]);
        let r = t(&[2.0, -1.0, 100.0, 0.0, 0.0]);
        let p = psi(&h, &r, &m, &sp, 0.6, 0.0);
        let want = [
            0.6 * 0.5 - 0.4 * 1.0,
            0.6 * 1.0 + 0.4 * 0.5,
            0.6 * 25.0 - 0.4 * 50.0,
            -0.6,
            0.6 * 0.5,
        ];
        for (g, w) in vals(&p).iter().zip(want) {
            assert!((g - w as f32).abs() < 1e-5, "{:?} vs {want:?}", vals(&p));
        }
        let pi = t(&[0.2, 0.8, 0.0, 0.5, 0.5]);
        assert_eq!(vals(&utility(&p, &pi, 0.0)), vals(&pi));
        let one_minus: Vec<f32> = vals(&p).iter().map(|x| 1.0 - x).collect();
        assert_eq!(vals(&utility(&p, &pi, 1.0)), one_minus);
        // A reward floor above the largest |E[R]| divides by the floor instead.
        let floored = psi(&h, &r, &m, &sp, 0.6, 4.0);
        assert!((vals(&floored)[0] - (0.6 * 0.5 - 0.4 * 0.5) as f32).abs() < 1e-5);
        // Branch 0's choice by U at rho = 1: the legal value of lowest Psi (value 0).
        let c = choose(&utility(&p, &pi, 1.0), &m, &sp);
        assert_eq!(Vec::<i64>::try_from(c.view([-1])).unwrap()[0], 0);
    }

    /// Protects the vote: the majority wins per branch, a tie goes to the value of higher mean
    /// utility, a full tie to the lowest value, and an illegal value never wins.
    #[test]
    fn vote_majority_and_deterministic_ties() {
        let sp = space(vec![3, 2]);
        let m = mask(&[1, 1, 1, 1, 1]);
        let c = |a: i64, b: i64| Tensor::from_slice(&[a, b]).view([1, 2]);
        let flat = t(&[0.0; 5]);
        let u_hi2 = t(&[0.0, 0.0, 1.0, 0.0, 0.0]);
        // Branch 0: votes 2,2,1,1,0 -> tie between 1 and 2, broken by utility (2 higher).
        // Branch 1: votes 1,1,1,0,0 -> 1 wins.
        let ch = [c(2, 1), c(2, 1), c(1, 1), c(1, 0), c(0, 0)];
        let us = [
            u_hi2.shallow_clone(),
            flat.shallow_clone(),
            flat.shallow_clone(),
            flat.shallow_clone(),
            flat.shallow_clone(),
        ];
        let (ch, us) = (Tensor::stack(&ch, 0), Tensor::stack(&us, 0));
        let v = vote(&ch, &us, &m, &sp);
        assert_eq!(Vec::<i64>::try_from(v.view([-1])).unwrap(), vec![2, 1]);
        let flats = Tensor::stack(&[(); 5].map(|_| flat.shallow_clone()), 0);
        let v = vote(&ch, &flats, &m, &sp);
        assert_eq!(
            Vec::<i64>::try_from(v.view([-1])).unwrap(),
            vec![1, 1],
            "full tie: lowest value"
        );
        // Value 2 of branch 0 illegal: even with the votes it cannot win.
        let m2 = mask(&[1, 1, 0, 1, 1]);
        let ch = Tensor::stack(&[c(2, 0), c(2, 0), c(2, 0), c(1, 0), c(0, 0)], 0);
        let v = vote(&ch, &flats, &m2, &sp);
        // Every member's choice at once equals the choices one by one.
        let us = Tensor::stack(&[u_hi2.shallow_clone(), flat.shallow_clone()], 0);
        let all = choose_all(&us, &m2, &sp);
        assert!(all.get(0).equal(&choose(&u_hi2, &m2, &sp)));
        assert!(all.get(1).equal(&choose(&flat, &m2, &sp)));
        assert_eq!(Vec::<i64>::try_from(v.view([-1])).unwrap(), vec![0, 0]);
    }
}
