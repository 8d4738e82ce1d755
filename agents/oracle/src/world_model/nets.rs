//! The world model's parts (seed section 5.2, Figures 4 to 6): the observation encoder (three
//! 3x3 ELU convolutions for planes, an MLP for the vector), the Gaussian decoder (a dense layer
//! to a coarse map, upsampling and two transposed convolutions to a mean and log-std per plane
//! element, a dense head for the vector), the VQ codebook (section 5.3, eq. 27, straight-through)
//! and small MLP heads.
//!
//! Observations are normalised to `[0, 1]` by the spec's bounds on the device (unbounded
//! features pass through), and the decoder reconstructs the normalised values.

use bot_host_nn::obs::Obs;
use bot_host_sdk::EnvSpec;
use tch::{Kind, Tensor, nn, nn::Module};

/// `(low, 1 / (high - low))`, or the identity for unbounded values.
fn bounds(lo: f32, hi: f32) -> (f64, f64) {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (f64::from(lo), 1.0 / f64::from(hi - lo))
    } else {
        (0.0, 1.0)
    }
}

/// Normalised observation tensors: planes `[B, C, H, W]` (empty when the spec has none) and
/// vector `[B, F]`.
#[derive(Debug)]
pub struct Normaliser {
    plane_lo: f64,
    plane_inv: f64,
    vec_lo: Tensor,
    vec_inv: Tensor,
}

impl Normaliser {
    pub fn new(spec: &EnvSpec, device: tch::Device) -> Normaliser {
        let (plane_lo, plane_inv) = bounds(spec.planes.low, spec.planes.high);
        let (lo, inv): (Vec<f32>, Vec<f32>) = (0..spec.vector.len())
            .map(|i| {
                let (l, s) = bounds(spec.vector.low[i], spec.vector.high[i]);
                (l as f32, s as f32)
            })
            .unzip();
        Normaliser {
            plane_lo,
            plane_inv,
            vec_lo: Tensor::from_slice(&lo).to_device(device),
            vec_inv: Tensor::from_slice(&inv).to_device(device),
        }
    }

    pub fn planes(&self, obs: &Obs) -> Tensor {
        (obs.planes.to_kind(Kind::Float) - self.plane_lo) * self.plane_inv
    }

    pub fn vector(&self, obs: &Obs) -> Tensor {
        (&obs.vector - &self.vec_lo) * &self.vec_inv
    }
}

/// A two-layer ELU MLP `in -> width -> out`.
pub fn mlp(p: nn::Path<'_>, input: i64, width: i64, out: i64) -> nn::Sequential {
    nn::seq()
        .add(nn::linear(&p / "fc0", input, width, Default::default()))
        .add_fn(|x| x.elu())
        .add(nn::linear(&p / "fc1", width, out, Default::default()))
}

/// The cell count a conv map is pooled to before flattening (at most 8 x 8).
const MAX_SIDE: i64 = 8;

#[derive(Debug)]
pub struct ObsEncoder {
    convs: Vec<nn::Conv2D>,
    pool: Option<[i64; 2]>,
    fc: nn::Linear,
    has_planes: bool,
    has_vector: bool,
}

impl ObsEncoder {
    /// `embed` wide output.
    pub fn new(p: &nn::Path<'_>, spec: &EnvSpec, channels: &[i64], embed: i64) -> ObsEncoder {
        let ps = &spec.planes;
        let has_planes = !ps.is_empty();
        let (mut h, mut w, mut ch) = (ps.height as i64, ps.width as i64, ps.channels as i64);
        let mut convs = Vec::new();
        if has_planes {
            for (i, &out) in channels.iter().enumerate() {
                let stride = if i == 0 { 1 } else { 2 };
                let cfg = nn::ConvConfig {
                    stride,
                    padding: 1,
                    ..Default::default()
                };
                convs.push(nn::conv2d(p / format!("conv{i}"), ch, out, 3, cfg));
                ch = out;
                if stride == 2 {
                    h = (h + 1) / 2;
                    w = (w + 1) / 2;
                }
            }
        }
        let pool = (h > MAX_SIDE || w > MAX_SIDE).then(|| [h.min(MAX_SIDE), w.min(MAX_SIDE)]);
        let [ph, pw] = pool.unwrap_or([h, w]);
        let conv_flat = if has_planes { ch * ph * pw } else { 0 };
        let nvec = spec.vector.len() as i64;
        let fc = nn::linear(p / "fc", conv_flat + nvec, embed, Default::default());
        ObsEncoder {
            convs,
            pool,
            fc,
            has_planes,
            has_vector: nvec > 0,
        }
    }

    /// `x` `[B, embed]` from normalised planes and vector.
    pub fn forward(&self, planes: &Tensor, vector: &Tensor) -> Tensor {
        let mut parts = Vec::with_capacity(2);
        if self.has_planes {
            let mut x = planes.shallow_clone();
            for c in &self.convs {
                x = x.apply(c).elu();
            }
            if let Some(s) = self.pool {
                x = x.adaptive_avg_pool2d(s);
            }
            parts.push(x.flatten(1, -1));
        }
        if self.has_vector {
            parts.push(vector.shallow_clone());
        }
        Tensor::cat(&parts, 1).apply(&self.fc).elu()
    }
}

/// Mean and log-std of every normalised observation element.
#[derive(Debug)]
pub struct Decoded {
    /// `[B, C, H, W]` each (empty without planes).
    pub planes_mean: Option<Tensor>,
    pub planes_logstd: Option<Tensor>,
    /// `[B, F]` each (absent without a vector).
    pub vector_mean: Option<Tensor>,
    pub vector_logstd: Option<Tensor>,
}

#[derive(Debug)]
pub struct ObsDecoder {
    fc: nn::Linear,
    coarse: [i64; 3],
    full: [i64; 2],
    deconvs: Vec<nn::ConvTranspose2D>,
    vec_head: Option<nn::Sequential>,
    channels: i64,
    /// Log-std bounds of every element: `[ln(obs_min_std), 2]`.
    logstd_min: f64,
}

/// The largest log-std the decoder may predict (std e^2, far wider than any normalised input).
const LOGSTD_MAX: f64 = 2.0;

impl ObsDecoder {
    pub fn new(
        p: &nn::Path<'_>,
        spec: &EnvSpec,
        feat: i64,
        width: i64,
        c0: i64,
        min_std: f64,
    ) -> ObsDecoder {
        let ps = &spec.planes;
        let (h, w, c) = (ps.height as i64, ps.width as i64, ps.channels as i64);
        let has_planes = !ps.is_empty();
        let coarse = [c0, h.clamp(1, MAX_SIDE), w.clamp(1, MAX_SIDE)];
        let fc_out = if has_planes {
            coarse.iter().product()
        } else {
            0
        };
        let fc = nn::linear(p / "fc", feat, fc_out.max(1), Default::default());
        let cfg = nn::ConvTransposeConfig {
            padding: 1,
            ..Default::default()
        };
        let deconvs = if has_planes {
            vec![
                nn::conv_transpose2d(p / "deconv0", c0, c0, 3, cfg),
                nn::conv_transpose2d(p / "deconv1", c0, 2 * c, 3, cfg),
            ]
        } else {
            Vec::new()
        };
        let nv = spec.vector.len() as i64;
        let vec_head = (nv > 0).then(|| mlp(p / "vec", feat, width, 2 * nv));
        ObsDecoder {
            fc,
            coarse,
            full: [h, w],
            deconvs,
            vec_head,
            channels: c,
            logstd_min: min_std.ln(),
        }
    }

    pub fn forward(&self, feat: &Tensor) -> Decoded {
        let b = feat.size()[0];
        let (mut pm, mut ps) = (None, None);
        if !self.deconvs.is_empty() {
            let [c0, ch, cw] = self.coarse;
            let mut x = feat.apply(&self.fc).elu().view([b, c0, ch, cw]);
            if [ch, cw] != self.full {
                x = x.upsample_nearest2d(self.full, None, None);
            }
            x = x.apply(&self.deconvs[0]).elu().apply(&self.deconvs[1]);
            let parts = x.split(self.channels, 1);
            pm = Some(parts[0].shallow_clone());
            ps = Some(parts[1].clamp(self.logstd_min, LOGSTD_MAX));
        }
        let (mut vm, mut vs) = (None, None);
        if let Some(head) = &self.vec_head {
            let y = head.forward(feat);
            let parts = y.chunk(2, 1);
            vm = Some(parts[0].shallow_clone());
            vs = Some(parts[1].clamp(self.logstd_min, LOGSTD_MAX));
        }
        Decoded {
            planes_mean: pm,
            planes_logstd: ps,
            vector_mean: vm,
            vector_logstd: vs,
        }
    }
}

/// One LSTM layer stepped one time step at a time with libtorch's fused `lstm_cell` (PyTorch's
/// `nn.LSTMCell`: gates i, f, g, o; parameter names and uniform(+-1/sqrt(hidden)) init as
/// PyTorch's). Stepping the cell directly costs a fraction of tch's `nn::LSTM::step`, which
/// runs the whole-sequence kernel for a single step.
#[derive(Debug)]
pub struct LstmCell {
    w_ih: Tensor,
    w_hh: Tensor,
    b_ih: Tensor,
    b_hh: Tensor,
}

impl LstmCell {
    pub fn new(p: &nn::Path<'_>, input: i64, hidden: i64) -> LstmCell {
        let k = 1.0 / (hidden as f64).sqrt();
        let init = nn::Init::Uniform { lo: -k, up: k };
        LstmCell {
            w_ih: p.var("weight_ih", &[4 * hidden, input], init),
            w_hh: p.var("weight_hh", &[4 * hidden, hidden], init),
            b_ih: p.var("bias_ih", &[4 * hidden], init),
            b_hh: p.var("bias_hh", &[4 * hidden], init),
        }
    }

    /// `(h', c')` `[B, hidden]` each from `x` `[B, input]` and `(h, c)`.
    pub fn step(&self, x: &Tensor, h: &Tensor, c: &Tensor) -> (Tensor, Tensor) {
        x.lstm_cell(
            &[h, c],
            &self.w_ih,
            &self.w_hh,
            Some(&self.b_ih),
            Some(&self.b_hh),
        )
    }
}

/// Gaussian negative log-likelihood per element (without the constant), `x` against a mean
/// and log-std.
pub fn gauss_nll(x: &Tensor, mean: &Tensor, logstd: &Tensor) -> Tensor {
    ((x - mean) * (-logstd).exp()).square() * 0.5 + logstd
}

/// The learned codebook of K latent vectors (VQ-VAE, van den Oord et al. 2017).
#[derive(Debug)]
pub struct Codebook {
    pub entries: Tensor,
}

impl Codebook {
    pub fn new(p: &nn::Path<'_>, k: i64, dim: i64) -> Codebook {
        let bound = 1.0 / k as f64;
        Codebook {
            entries: p.var(
                "entries",
                &[k, dim],
                nn::Init::Uniform {
                    lo: -bound,
                    up: bound,
                },
            ),
        }
    }

    /// The nearest entry of every row of `z_e` `[B, D]`, passed straight through (the forward
    /// value is the entry, the gradient goes to `z_e`), and the VQ loss per row
    /// `||sg[z_e] - e||^2 + beta ||z_e - sg[e]||^2` (mean over dimensions), and the index of
    /// the entry of every row `[B]`.
    pub fn quantize(&self, z_e: &Tensor, beta: f64) -> (Tensor, Tensor, Tensor) {
        let e = &self.entries;
        let d = z_e.square().sum_dim_intlist(1, true, Kind::Float) - z_e.matmul(&e.tr()) * 2.0
            + e.square()
                .sum_dim_intlist(1, false, Kind::Float)
                .unsqueeze(0);
        let idx = d.argmin(1, false);
        let q = e.index_select(0, &idx);
        let codebook_loss = (z_e.detach() - &q).square().mean_dim(1, false, Kind::Float);
        let commit = (z_e - q.detach()).square().mean_dim(1, false, Kind::Float);
        let st = z_e + (&q - z_e).detach();
        (st, codebook_loss + commit * beta, idx)
    }

    /// Codebook upkeep (ours; the paper trains the codebook by eq. 27 alone): entries not
    /// chosen for `restart_after` updates, and at the first call all of them, move to latents
    /// drawn from `z_e` `[N, D]`. Under Adam an entry moves about one learning rate per
    /// update, far slower than the latents drift early in training, so without this the
    /// codebook falls behind, every latent snaps to the same few entries and the model state
    /// loses the observation (dead codes; restarts as in Dhariwal et al. 2020, Jukebox).
    /// `age` holds the updates since each entry was last chosen (empty before the first call).
    pub fn upkeep(&self, z_e: &Tensor, idx: &Tensor, age: &mut Vec<u64>, restart_after: u64) {
        let _g = tch::no_grad_guard();
        let k = self.entries.size()[0];
        let n = z_e.size()[0];
        if n == 0 {
            return;
        }
        let first = age.is_empty();
        if first {
            age.resize(k as usize, 0);
        }
        let used: Vec<i64> =
            Vec::try_from(idx.bincount::<Tensor>(None, k).to_device(tch::Device::Cpu))
                .unwrap_or_default();
        let mut dead = Vec::new();
        for (i, a) in age.iter_mut().enumerate() {
            *a = if used.get(i).copied().unwrap_or(0) > 0 {
                0
            } else {
                *a + 1
            };
            if first || (restart_after > 0 && *a > restart_after) {
                dead.push(i as i64);
                *a = 0;
            }
        }
        if dead.is_empty() {
            return;
        }
        let dev = z_e.device();
        let dead = Tensor::from_slice(&dead).to_device(dev);
        let pick = Tensor::randint(n, [dead.size()[0]], (tch::Kind::Int64, dev));
        let mut e = self.entries.shallow_clone();
        let _ = e.index_copy_(0, &dead, &z_e.index_select(0, &pick));
    }
}
