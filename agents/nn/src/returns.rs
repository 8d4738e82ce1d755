//! Return estimators on host arrays laid out step-major (`[T][N]`, index `t * n + i`).
//!
//! `dones[t * n + i]` says that row `i`'s episode ended on step `t` (the transition out of
//! observation `t`), so nothing is carried across it, truncated or terminated: the next
//! observation is already the next episode's. A truncated step still bootstraps: the caller
//! has added `gamma V(final observation)` to its reward (`learners::onpolicy`), which is
//! exactly the target `r + gamma V(s_final)` of a step that did not end the return.

/// Generalised advantage estimation (Schulman et al. 2016), CleanRL's loop:
/// `delta_t = r_t + gamma V_{t+1} (1 - d_t) - V_t`,
/// `A_t = delta_t + gamma lambda (1 - d_t) A_{t+1}`; returns `(advantages, returns = A + V)`.
pub fn gae(
    rewards: &[f32],
    values: &[f32],
    dones: &[f32],
    last_values: &[f32],
    gamma: f32,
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
            let live = 1.0 - dones[k];
            let delta = rewards[k] + gamma * next_v * live - values[k];
            last[i] = delta + gamma * lambda * live * last[i];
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
}
