//! Factorised Gaussian noisy linear layers (Fortunato et al. 2018, "Noisy Networks for
//! Exploration", section 3.1), as Rainbow uses them.
//!
//! `w = mu_w + sigma_w * (f(eps_out) ⊗ f(eps_in))`, `b = mu_b + sigma_b * f(eps_out)` with
//! `f(x) = sgn(x) sqrt|x|`; `mu ~ U(-1/sqrt(p), 1/sqrt(p))` and `sigma = sigma0 / sqrt(p)` for
//! `p` inputs (the paper's initialisation, sigma0 = 0.5). The noise is drawn by
//! [`NoisyLinear::reset_noise`] and held until the next call; with noise off the layer uses the
//! means only (evaluation).

use tch::{Kind, Tensor, nn};

#[derive(Debug)]
pub struct NoisyLinear {
    w_mu: Tensor,
    w_sigma: Tensor,
    b_mu: Tensor,
    b_sigma: Tensor,
    eps_in: Tensor,
    eps_out: Tensor,
    in_dim: i64,
    out_dim: i64,
    pub noise: bool,
}

fn scaled(x: Tensor) -> Tensor {
    x.sign() * x.abs().sqrt()
}

impl NoisyLinear {
    pub fn new(p: &nn::Path<'_>, in_dim: i64, out_dim: i64, sigma0: f64) -> NoisyLinear {
        let bound = 1.0 / (in_dim as f64).sqrt();
        let sigma = sigma0 / (in_dim as f64).sqrt();
        let dev = p.device();
        let mut l = NoisyLinear {
            w_mu: p.var(
                "weight_mu",
                &[out_dim, in_dim],
                nn::Init::Uniform {
                    lo: -bound,
                    up: bound,
                },
            ),
            w_sigma: p.var("weight_sigma", &[out_dim, in_dim], nn::Init::Const(sigma)),
            b_mu: p.var(
                "bias_mu",
                &[out_dim],
                nn::Init::Uniform {
                    lo: -bound,
                    up: bound,
                },
            ),
            b_sigma: p.var("bias_sigma", &[out_dim], nn::Init::Const(sigma)),
            eps_in: Tensor::zeros([in_dim], (Kind::Float, dev)),
            eps_out: Tensor::zeros([out_dim], (Kind::Float, dev)),
            in_dim,
            out_dim,
            noise: true,
        };
        l.reset_noise();
        l
    }

    /// Draw fresh factorised noise.
    pub fn reset_noise(&mut self) {
        let dev = self.w_mu.device();
        self.eps_in = scaled(Tensor::randn([self.in_dim], (Kind::Float, dev)));
        self.eps_out = scaled(Tensor::randn([self.out_dim], (Kind::Float, dev)));
    }

    pub fn forward(&self, x: &Tensor) -> Tensor {
        if self.noise {
            let w = &self.w_mu + &self.w_sigma * self.eps_out.outer(&self.eps_in);
            let b = &self.b_mu + &self.b_sigma * &self.eps_out;
            x.linear(&w, Some(&b))
        } else {
            x.linear(&self.w_mu, Some(&self.b_mu))
        }
    }
}

/// A fully connected layer, plain or noisy.
#[derive(Debug)]
pub enum Dense {
    Plain(nn::Linear),
    Noisy(NoisyLinear),
}

impl Dense {
    /// Plain layers use orthogonal weights with `gain` and zero biases (CleanRL's
    /// `layer_init`); noisy layers use the NoisyNet initialisation with `sigma0`.
    pub fn new(p: nn::Path<'_>, i: i64, o: i64, gain: f64, noisy: Option<f64>) -> Dense {
        match noisy {
            Some(sigma0) => Dense::Noisy(NoisyLinear::new(&p, i, o, sigma0)),
            None => Dense::Plain(nn::linear(p, i, o, ortho(gain))),
        }
    }

    pub fn forward(&self, x: &Tensor) -> Tensor {
        match self {
            Dense::Plain(l) => x.linear(&l.ws, l.bs.as_ref()),
            Dense::Noisy(l) => l.forward(x),
        }
    }

    pub fn reset_noise(&mut self) {
        if let Dense::Noisy(l) = self {
            l.reset_noise();
        }
    }

    pub fn set_noise(&mut self, on: bool) {
        if let Dense::Noisy(l) = self {
            l.noise = on;
        }
    }
}

/// CleanRL's `layer_init`: orthogonal weights with `gain`, zero biases.
pub fn ortho(gain: f64) -> nn::LinearConfig {
    nn::LinearConfig {
        ws_init: nn::Init::Orthogonal { gain },
        bs_init: Some(nn::Init::Const(0.0)),
        bias: true,
    }
}
