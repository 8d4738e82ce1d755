//! Return estimators on host arrays laid out step-major (`[T][N]`, index `t * n + i`).
//!
//! `dones[t * n + i]` says that row `i`'s episode ended on step `t` (the transition out of
//! observation `t`), so nothing is carried across it, truncated or terminated: the next
//! observation is already the next episode's. A truncated step still bootstraps: the caller
//! has added `gamma V(final observation)` to its reward (`learners::onpolicy`), which is
//! exactly the target `r + gamma V(s_final)` of a step that did not end the return.

use tch::{Kind, Tensor};

use crate::to_host;

/// Generalised advantage estimation (Schulman et al. 2016), CleanRL's loop:
/// `delta_t = r_t + gamma V_{t+1} (1 - d_t) - V_t`,
/// `A_t = delta_t + gamma lambda (1 - d_t) A_{t+1}`; returns `(advantages, returns = A + V)`.
/// It is [`gae_discounted`] with the discounts `gamma (1 - d_t)`.
pub fn gae(
    rewards: &[f32],
    values: &[f32],
    dones: &[f32],
    last_values: &[f32],
    gamma: f32,
    lambda: f32,
) -> (Vec<f32>, Vec<f32>) {
    let discounts: Vec<f32> = dones.iter().map(|d| gamma * (1.0 - d)).collect();
    gae_discounted(rewards, &discounts, values, last_values, lambda)
}

/// GAE with a discount per step (`gamma` times the chance the episode goes on, 0 where it
/// ended): `delta_t = r_t + disc_t V_{t+1} - V_t`, `A_t = delta_t + disc_t lambda A_{t+1}`;
/// returns `(advantages, returns = A + V)`.
pub fn gae_discounted(
    rewards: &[f32],
    discounts: &[f32],
    values: &[f32],
    last_values: &[f32],
    lambda: f32,
) -> (Vec<f32>, Vec<f32>) {
    let n = last_values.len();
    let t_len = rewards.len() / n.max(1);
    let mut adv = vec![0.0; rewards.len()];
    let mut last = vec![0.0f32; n];
    for t in (0..t_len).rev() {
        for i in 0..n {
            let k = t * n + i;
            let next_v = if t + 1 == t_len {
                last_values[i]
            } else {
                values[k + n]
            };
            let delta = rewards[k] + discounts[k] * next_v - values[k];
            last[i] = delta + discounts[k] * lambda * last[i];
            adv[k] = last[i];
        }
    }
    let ret = adv.iter().zip(values).map(|(a, v)| a + v).collect();
    (adv, ret)
}

/// V-trace targets (Espeholt et al. 2018, eq. 1 and section 4.2; torchbeast's
/// `vtrace.from_importance_weights`): returns `(vs, pg_advantages)`.
///
/// `log_rhos = log pi(a|x) - log mu(a|x)` of the actions taken; `discounts = gamma (1 - d_t)`;
/// `rho_t = min(rho_bar, e^log_rho)`, `c_t = min(c_bar, e^log_rho)`;
/// `v_s = V(x_s) + sum_t gamma^{t-s} (prod_{i<t} c_i) rho_t delta_t` computed backwards, and
/// `A_s = min(pg_rho_bar, rho_s) (r_s + gamma v_{s+1} - V(x_s))`.
#[allow(clippy::too_many_arguments)]
pub fn vtrace(
    log_rhos: &[f32],
    discounts: &[f32],
    rewards: &[f32],
    values: &[f32],
    bootstrap: &[f32],
    rho_bar: f32,
    c_bar: f32,
    pg_rho_bar: f32,
) -> (Vec<f32>, Vec<f32>) {
    let n = bootstrap.len();
    let t_len = rewards.len() / n.max(1);
    let mut vs = vec![0.0; rewards.len()];
    let mut acc = vec![0.0f32; n];
    let next = |arr: &[f32], k: usize, t: usize, i: usize| {
        if t + 1 == t_len {
            bootstrap[i]
        } else {
            arr[k + n]
        }
    };
    for t in (0..t_len).rev() {
        for (i, acc) in acc.iter_mut().enumerate() {
            let k = t * n + i;
            let rho = log_rhos[k].exp();
            let delta =
                rho.min(rho_bar) * (rewards[k] + discounts[k] * next(values, k, t, i) - values[k]);
            *acc = delta + discounts[k] * rho.min(c_bar) * *acc;
            vs[k] = *acc + values[k];
        }
    }
    let mut pg = vec![0.0; rewards.len()];
    for t in 0..t_len {
        for i in 0..n {
            let k = t * n + i;
            let rho = log_rhos[k].exp().min(pg_rho_bar);
            pg[k] = rho * (rewards[k] + discounts[k] * next(&vs, k, t, i) - values[k]);
        }
    }
    (vs, pg)
}

/// `[H, N]` f32 on the host, split from `[H + 1, N]` values: `(values of steps, bootstrap)`.
fn host_steps(values: &Tensor) -> (Vec<f32>, Vec<f32>) {
    let mut v = to_host(values);
    let n = values.size().get(1).copied().unwrap_or(1) as usize;
    let last = v.split_off(v.len() - n.min(v.len()));
    (v, last)
}

fn like(data: &[f32], shape: &Tensor) -> Tensor {
    Tensor::from_slice(data)
        .view(shape.size().as_slice())
        .to_device(shape.device())
}

/// [`gae_discounted`] on tensors: `rewards` and `discounts` `[H, N]`, `values` `[H + 1, N]`
/// (the last step bootstraps); returns `(advantages, returns)` `[H, N]` on their device.
pub fn gae_tensors(
    rewards: &Tensor,
    discounts: &Tensor,
    values: &Tensor,
    lambda: f32,
) -> (Tensor, Tensor) {
    let _g = tch::no_grad_guard();
    let (v, last) = host_steps(values);
    let (adv, ret) = gae_discounted(&to_host(rewards), &to_host(discounts), &v, &last, lambda);
    (like(&adv, rewards), like(&ret, rewards))
}

/// [`vtrace`] on tensors: `log_rhos`, `discounts` and `rewards` `[H, N]`, `values` `[H + 1, N]`
/// (the last step bootstraps); returns `(vs, pg_advantages)` `[H, N]` on their device.
pub fn vtrace_tensors(
    log_rhos: &Tensor,
    discounts: &Tensor,
    rewards: &Tensor,
    values: &Tensor,
    rho_bar: f32,
    c_bar: f32,
) -> (Tensor, Tensor) {
    let _g = tch::no_grad_guard();
    let (v, last) = host_steps(values);
    let (vs, pg) = vtrace(
        &to_host(log_rhos),
        &to_host(discounts),
        &to_host(rewards),
        &v,
        &last,
        rho_bar,
        c_bar,
        rho_bar,
    );
    (like(&vs, rewards), like(&pg, rewards))
}

/// C51's projection (Bellemare et al. 2017, Algorithm 1): the distribution `p` `[B, K, atoms]`
/// on the support `z_j = v_min + j dz` moved to `r + discount z_j` (`rewards`, `discounts`
/// `[B]`), clamped to `[v_min, v_max]`, and split between the atoms below and above
/// (`l = floor(b)`, `u = ceil(b)`, `b = (Tz - v_min) / dz`) in proportion to closeness. A
/// target landing exactly on atom `j` (`l == u`) keeps all its mass on `j`. Returns `m`
/// `[B, K, atoms]`, each row summing to the row of `p`'s sum (1 for distributions).
pub fn c51_project(
    p: &Tensor,
    rewards: &Tensor,
    discounts: &Tensor,
    v_min: f64,
    v_max: f64,
) -> Tensor {
    let size = p.size();
    let (b, k, atoms) = (size[0], size[1], size[2]);
    let device = p.device();
    let z = Tensor::linspace(v_min, v_max, atoms, (Kind::Float, device));
    let tz = (rewards.unsqueeze(1) + discounts.unsqueeze(1) * z.unsqueeze(0)).clamp(v_min, v_max);
    let dz = (v_max - v_min) / (atoms - 1) as f64;
    // Clamped again: rounding may put b a hair outside [0, atoms - 1].
    let pos = ((tz - v_min) / dz)
        .clamp(0.0, (atoms - 1) as f64)
        .unsqueeze(1)
        .expand([b, k, atoms], false);
    let l = pos.floor();
    let u = pos.ceil();
    let wl = (&u - &pos) + l.eq_tensor(&u).to_kind(Kind::Float);
    let wu = &pos - &l;
    let base = (Tensor::arange(b * k, (Kind::Int64, device)) * atoms).view([b, k, 1]);
    let mut m = Tensor::zeros([b * k * atoms], (Kind::Float, device));
    let li = (l.to_kind(Kind::Int64) + &base).view([-1]);
    let ui = (u.to_kind(Kind::Int64) + &base).view([-1]);
    let _ = m.index_add_(0, &li, &(p * wl).view([-1]));
    let _ = m.index_add_(0, &ui, &(p * wu).view([-1]));
    m.view([b, k, atoms])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Protects GAE's episode boundaries: with lambda = 1 the return is the discounted sum of
    /// rewards up to the episode's end, bootstrapped only where the episode goes on.
    #[test]
    fn gae_with_lambda_one_is_the_discounted_return() {
        // One row, 3 steps; the episode ends on step 1, then a new one runs past the rollout.
        let r = [1.0, 2.0, 4.0];
        let v = [0.5, 0.25, 0.125];
        let d = [0.0, 1.0, 0.0];
        let (adv, ret) = gae(&r, &v, &d, &[10.0], 0.5, 1.0);
        assert_eq!(ret, vec![1.0 + 0.5 * 2.0, 2.0, 4.0 + 0.5 * 10.0]);
        assert_eq!(adv[0], ret[0] - 0.5);
        // lambda = 0 is the one-step TD error.
        let (adv0, _) = gae(&r, &v, &d, &[10.0], 0.5, 0.0);
        assert_eq!(adv0[0], 1.0 + 0.5 * 0.25 - 0.5);
    }

    /// Protects V-trace: on-policy (all ratios 1) it is the n-step bootstrapped return, and
    /// truncated ratios cut the off-policy correction.
    #[test]
    fn vtrace_on_policy_is_the_n_step_return() {
        let r = [1.0, 0.0, 1.0, 2.0];
        let v = [0.1, 0.2, 0.3, 0.4];
        let disc = [0.9, 0.9, 0.0, 0.9];
        let (vs, pg) = vtrace(&[0.0; 4], &disc, &r, &v, &[1.0, 2.0], 1.0, 1.0, 1.0);
        let (_, ret) = gae(&r, &v, &[0.0, 0.0, 1.0, 0.0], &[1.0, 2.0], 0.9, 1.0);
        for (a, b) in vs.iter().zip(&ret) {
            assert!((a - b).abs() < 1e-6, "{vs:?} vs {ret:?}");
        }
        // pg advantage at t=0, row 0: r + gamma * vs_1 - V.
        assert!((pg[0] - (1.0 + 0.9 * vs[2] - 0.1)).abs() < 1e-6);
        // A ratio of e^5 is truncated to rho_bar = 1, so it changes nothing here.
        let (vs2, _) = vtrace(&[5.0; 4], &disc, &r, &v, &[1.0, 2.0], 1.0, 1.0, 1.0);
        assert_eq!(vs, vs2);
        // A ratio of e^-1 shrinks the correction towards V.
        let (vs3, _) = vtrace(&[-1.0; 4], &disc, &r, &v, &[1.0, 2.0], 1.0, 1.0, 1.0);
        assert!((vs3[2] - 0.3).abs() < (vs[2] - 0.3).abs());
    }

    fn host(t: Tensor) -> Vec<f32> {
        Vec::<f32>::try_from(t.view([-1])).unwrap()
    }

    /// Protects C51's projection on the support {-1, 0, 1}: a target exactly on an atom puts
    /// all its mass there (also on the support's edges), one between atoms splits it in
    /// proportion to closeness, and one outside the support is clamped onto its edge.
    #[test]
    fn c51_projection_exact_hits_between_atoms_and_clamping() {
        let one = |r: f32, d: f32, p: [f32; 3]| {
            let p = Tensor::from_slice(&p).view([1, 1, 3]);
            host(c51_project(
                &p,
                &Tensor::from_slice(&[r]),
                &Tensor::from_slice(&[d]),
                -1.0,
                1.0,
            ))
        };
        let close = |got: Vec<f32>, want: [f32; 3]| {
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-6, "got {got:?}, want {want:?}");
            }
        };
        // Exact hits: an ended episode (d = 0) with reward 0, -1 or 1 lands on one atom.
        close(one(0.0, 0.0, [0.2, 0.3, 0.5]), [0.0, 1.0, 0.0]);
        close(one(-1.0, 0.0, [0.2, 0.3, 0.5]), [1.0, 0.0, 0.0]);
        close(one(1.0, 0.0, [0.2, 0.3, 0.5]), [0.0, 0.0, 1.0]);
        // The identity move (r = 0, d = 1): every atom hits itself.
        close(one(0.0, 1.0, [0.2, 0.3, 0.5]), [0.2, 0.3, 0.5]);
        // Between atoms: 0.25 is a quarter of the way from 0 to 1.
        close(one(0.25, 0.0, [0.2, 0.3, 0.5]), [0.0, 0.75, 0.25]);
        // 0.5 + 0.5 z = {0, 0.5, 1}: atom 0 -> 0; atom 1 -> half 0, half 1; atom 2 -> 1.
        close(one(0.5, 0.5, [0.2, 0.4, 0.4]), [0.0, 0.4, 0.6]);
        // Outside the support: 1 + z = {0, 1, 2} is clamped to {0, 1, 1}; -5 to -1.
        close(one(1.0, 1.0, [0.5, 0.3, 0.2]), [0.0, 0.5, 0.5]);
        close(one(-5.0, 1.0, [0.5, 0.3, 0.2]), [1.0, 0.0, 0.0]);
    }

    /// Protects the tensor forms: they are the host estimators on `[H, N]` tensors whose
    /// last value row bootstraps.
    #[test]
    fn tensor_forms_match_the_host_estimators() {
        let r = [1.0f32, 0.0, 1.0, 2.0];
        let disc = [0.9f32, 0.9, 0.0, 0.9];
        let v = [0.1f32, 0.2, 0.3, 0.4, 1.0, 2.0];
        let t = |x: &[f32], rows: i64| Tensor::from_slice(x).view([rows, 2]);
        let (adv, ret) = gae_tensors(&t(&r, 2), &t(&disc, 2), &t(&v, 3), 0.95);
        let (want_adv, want_ret) = gae_discounted(&r, &disc, &v[..4], &v[4..], 0.95);
        assert_eq!(host(adv), want_adv);
        assert_eq!(host(ret), want_ret);
        let lr = [0.1f32, -0.2, 0.0, 0.3];
        let (vs, pg) = vtrace_tensors(&t(&lr, 2), &t(&disc, 2), &t(&r, 2), &t(&v, 3), 1.0, 1.0);
        let (want_vs, want_pg) = vtrace(&lr, &disc, &r, &v[..4], &v[4..], 1.0, 1.0, 1.0);
        assert_eq!(host(vs), want_vs);
        assert_eq!(host(pg), want_pg);
    }
}
