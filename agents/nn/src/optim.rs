//! Adam and RMSprop written on tensors, so that their state can go into a checkpoint (tch's
//! `COptimizer` cannot save its moments), with PyTorch's update rules and global gradient-norm
//! clipping (`clip_grad_norm_`, not tch's element-wise `backward_step_clip`).
//!
//! Parameters are held in name order, so every reduction runs in the same order every run.

use std::collections::HashMap;

use tch::{Kind, Tensor, nn};

use crate::NnError;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// `torch.optim.Adam` (Kingma & Ba 2015) with bias correction.
    Adam { beta1: f64, beta2: f64, eps: f64 },
    /// `torch.optim.RMSprop` without momentum or centring: `v = a v + (1-a) g²`,
    /// `p -= lr g / (sqrt(v) + eps)`.
    RmsProp { alpha: f64, eps: f64 },
}

#[derive(Debug)]
pub struct Optimizer {
    pub rule: Rule,
    pub lr: f64,
    names: Vec<String>,
    params: Vec<Tensor>,
    /// Adam: first moments; RMSprop: unused.
    m: Vec<Tensor>,
    /// Adam: second moments; RMSprop: square averages.
    v: Vec<Tensor>,
    steps: i64,
}

impl Optimizer {
    /// Optimise every trainable variable of `vs`.
    pub fn new(vs: &nn::VarStore, rule: Rule, lr: f64) -> Optimizer {
        let mut vars: Vec<(String, Tensor)> = vs
            .variables()
            .into_iter()
            .filter(|(_, t)| t.requires_grad())
            .collect();
        vars.sort_by(|a, b| a.0.cmp(&b.0));
        let (names, params): (Vec<String>, Vec<Tensor>) = vars.into_iter().unzip();
        let zeros = |p: &Tensor| p.zeros_like().detach();
        Optimizer {
            m: params.iter().map(zeros).collect(),
            v: params.iter().map(zeros).collect(),
            rule,
            lr,
            names,
            params,
            steps: 0,
        }
    }

    pub fn adam(vs: &nn::VarStore, lr: f64, eps: f64) -> Optimizer {
        Optimizer::new(
            vs,
            Rule::Adam {
                beta1: 0.9,
                beta2: 0.999,
                eps,
            },
            lr,
        )
    }

    pub fn rmsprop(vs: &nn::VarStore, lr: f64, alpha: f64, eps: f64) -> Optimizer {
        Optimizer::new(vs, Rule::RmsProp { alpha, eps }, lr)
    }

    pub fn zero_grad(&mut self) {
        for p in &mut self.params {
            let mut g = p.grad();
            if g.defined() {
                let _ = g.detach_();
                let _ = g.zero_();
            }
        }
    }

    /// The global L2 norm of all gradients, scaled down to `max_norm` if above it (PyTorch's
    /// `clip_grad_norm_`: coefficient `max_norm / (norm + 1e-6)`). Returns the norm before.
    pub fn clip_grad_norm(&mut self, max_norm: f64) -> f64 {
        let _g = tch::no_grad_guard();
        let sq: Vec<Tensor> = self
            .params
            .iter()
            .map(Tensor::grad)
            .filter(Tensor::defined)
            .map(|g| g.square().sum(Kind::Float))
            .collect();
        if sq.is_empty() {
            return 0.0;
        }
        let norm = f64::try_from(Tensor::stack(&sq, 0).sum(Kind::Float).sqrt()).unwrap_or(f64::NAN);
        let coef = max_norm / (norm + 1e-6);
        if coef < 1.0 {
            for p in &self.params {
                let mut g = p.grad();
                if g.defined() {
                    let _ = g.g_mul_scalar_(coef);
                }
            }
        }
        norm
    }

    /// Apply one update from the current gradients.
    pub fn step(&mut self) {
        let _g = tch::no_grad_guard();
        self.steps += 1;
        let t = self.steps as f64;
        for ((p, m), v) in self.params.iter_mut().zip(&mut self.m).zip(&mut self.v) {
            let g = p.grad();
            if !g.defined() {
                continue;
            }
            match self.rule {
                Rule::Adam { beta1, beta2, eps } => {
                    let _ = m.lerp_(&g, 1.0 - beta1);
                    let _ = v.g_mul_scalar_(beta2);
                    let _ = v.addcmul_(&(&g * (1.0 - beta2)), &g);
                    let bc1 = 1.0 - beta1.powf(t);
                    let bc2 = 1.0 - beta2.powf(t);
                    let denom = v.sqrt() / bc2.sqrt() + eps;
                    let _ = p.g_add_(&(&*m / denom * (-self.lr / bc1)));
                }
                Rule::RmsProp { alpha, eps } => {
                    let _ = v.g_mul_scalar_(alpha);
                    let _ = v.addcmul_(&(&g * (1.0 - alpha)), &g);
                    let _ = p.g_add_(&(&g / (v.sqrt() + eps) * (-self.lr)));
                }
            }
        }
    }

    /// zero_grad, backward, optional norm clipping, step. Returns the gradient norm (before
    /// clipping; 0 when not clipping).
    pub fn backward_step(&mut self, loss: &Tensor, max_norm: Option<f64>) -> f64 {
        self.zero_grad();
        loss.backward();
        let norm = max_norm.map_or(0.0, |m| self.clip_grad_norm(m));
        self.step();
        norm
    }

    /// The state to checkpoint, as `(name, tensor)` pairs under `prefix`.
    pub fn state(&self, prefix: &str) -> Vec<(String, Tensor)> {
        let mut out = vec![(format!("{prefix}steps"), Tensor::from_slice(&[self.steps]))];
        for (i, n) in self.names.iter().enumerate() {
            out.push((format!("{prefix}m.{n}"), self.m[i].shallow_clone()));
            out.push((format!("{prefix}v.{n}"), self.v[i].shallow_clone()));
        }
        out
    }

    /// Restore the state written by [`Optimizer::state`] from `tensors`.
    pub fn load_state(
        &mut self,
        prefix: &str,
        tensors: &HashMap<String, Tensor>,
    ) -> Result<(), NnError> {
        let get = |k: String| {
            tensors
                .get(&k)
                .ok_or_else(|| NnError::Spec(format!("optimiser state `{k}` is missing")))
        };
        let steps = get(format!("{prefix}steps"))?;
        self.steps = i64::try_from(steps.view([-1]).get(0))?;
        let _g = tch::no_grad_guard();
        for (i, n) in self.names.iter().enumerate() {
            for (dst, k) in [(&mut self.m[i], "m"), (&mut self.v[i], "v")] {
                let src = get(format!("{prefix}{k}.{n}"))?;
                if src.size() != dst.size() {
                    return Err(NnError::Spec(format!(
                        "optimiser state `{prefix}{k}.{n}` has shape {:?}, expected {:?}",
                        src.size(),
                        dst.size()
                    )));
                }
                dst.copy_(src);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Protects the update rules: one Adam step moves each weight by -lr * sign(grad) (the
    /// bias-corrected first step), and RMSprop's first step by -lr * g / (sqrt(0.01) |g|).
    #[test]
    fn first_steps_match_pytorch() {
        let vs = nn::VarStore::new(tch::Device::Cpu);
        let w = vs.root().var("w", &[2], nn::Init::Const(1.0));
        let mut opt = Optimizer::adam(&vs, 0.1, 1e-8);
        let loss = (&w * Tensor::from_slice(&[3f32, -2.0])).sum(Kind::Float);
        opt.backward_step(&loss, None);
        let got: Vec<f32> = Vec::try_from(&w).unwrap();
        assert!(
            (got[0] - 0.9).abs() < 1e-5 && (got[1] - 1.1).abs() < 1e-5,
            "{got:?}"
        );

        let vs = nn::VarStore::new(tch::Device::Cpu);
        let w = vs.root().var("w", &[1], nn::Init::Const(1.0));
        let mut opt = Optimizer::rmsprop(&vs, 0.01, 0.99, 1e-8);
        opt.backward_step(&(&w * 4.0).sum(Kind::Float), None);
        let got = f64::try_from(&w).unwrap();
        assert!(
            (got - (1.0 - 0.01 * 4.0 / (0.01f64 * 16.0).sqrt())).abs() < 1e-5,
            "{got}"
        );
    }

    /// Protects norm clipping: the global norm is reported and brought down to the maximum.
    #[test]
    fn clips_the_global_norm() {
        let vs = nn::VarStore::new(tch::Device::Cpu);
        let a = vs.root().var("a", &[1], nn::Init::Const(0.0));
        let b = vs.root().var("b", &[1], nn::Init::Const(0.0));
        let mut opt = Optimizer::adam(&vs, 0.0, 1e-8);
        opt.zero_grad();
        (&a * 3.0 + &b * 4.0).sum(Kind::Float).backward();
        let n = opt.clip_grad_norm(1.0);
        assert!((n - 5.0).abs() < 1e-5);
        let ga = f64::try_from(a.grad()).unwrap();
        let gb = f64::try_from(b.grad()).unwrap();
        assert!(((ga * ga + gb * gb).sqrt() - 1.0).abs() < 1e-4);
    }
}
