//! Networks derived from an `EnvSpec`: a conv encoder for the planes, an MLP for the vector,
//! then an actor-critic ([`ActorCritic`]) or a Q network ([`QNetwork`]) with global or
//! per-cell (GridNet) heads.
//!
//! Encoder: 3x3 convolutions with padding 1 and ReLU; for a global action the first keeps the
//! resolution and the others halve it (stride 2), for a per-cell action all keep it so every
//! cell has its own feature vector. The feature map is average-pooled down to at most
//! `max_side x max_side` and flattened, and the vector's MLP embedding is appended. Inputs are
//! normalised by the spec's bounds on the device. Initialisation follows CleanRL's
//! `layer_init` (orthogonal, gain sqrt 2, zero bias; policy head 0.01, value head 1).

use bot_host_sdk::EnvSpec;
use serde::{Deserialize, Serialize};
use tch::{Kind, Tensor, nn};

use crate::NnError;
use crate::noisy::{Dense, ortho};
use crate::obs::Obs;
use crate::space::ActionSpace;

/// Sizes of the default network (overridable per run as hyperparameters).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NetConfig {
    /// Output channels of each 3x3 conv layer.
    pub net_channels: Vec<i64>,
    /// Width of the vector MLP's one hidden layer.
    pub net_vector_hidden: i64,
    /// Width of the fully connected layer after the encoder.
    pub net_hidden: i64,
    /// The conv feature map is average-pooled to at most this many cells per side.
    pub net_max_side: i64,
}

impl Default for NetConfig {
    fn default() -> Self {
        NetConfig {
            net_channels: vec![32, 64],
            net_vector_hidden: 64,
            net_hidden: 256,
            net_max_side: 8,
        }
    }
}

/// Encoder output: flat features `[B, flat_dim]` and, for per-cell layouts, per-cell features
/// `[B, cells, cell_dim]`.
#[derive(Debug)]
pub struct Encoded {
    pub flat: Tensor,
    pub cells: Option<Tensor>,
}

#[derive(Debug)]
pub struct Encoder {
    convs: Vec<nn::Conv2D>,
    pool: Option<[i64; 2]>,
    vec_fc: Option<nn::Linear>,
    plane_lo: f64,
    plane_inv: f64,
    vec_lo: Tensor,
    vec_inv: Tensor,
    pub flat_dim: i64,
    pub cell_dim: i64,
    per_cell: bool,
}

fn bounds(lo: f32, hi: f32) -> (f64, f64) {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        (f64::from(lo), 1.0 / f64::from(hi - lo))
    } else {
        (0.0, 1.0)
    }
}

impl Encoder {
    pub fn new(p: &nn::Path<'_>, spec: &EnvSpec, cfg: &NetConfig) -> Result<Encoder, NnError> {
        let space = ActionSpace::new(spec)?;
        let ps = &spec.planes;
        let has_planes = !ps.is_empty();
        let nvec = spec.vector.len() as i64;
        if !has_planes && nvec == 0 {
            return Err(NnError::Spec(format!(
                "env `{}` has neither planes nor a vector to observe",
                spec.name
            )));
        }
        if space.per_cell && !has_planes {
            return Err(NnError::Spec(format!(
                "env `{}`: a per-cell action needs observation planes",
                spec.name
            )));
        }
        let sqrt2 = 2f64.sqrt();
        let (mut h, mut w) = (ps.height as i64, ps.width as i64);
        let mut convs = Vec::new();
        let mut ch = ps.channels as i64;
        if has_planes {
            for (i, &out) in cfg.net_channels.iter().enumerate() {
                let stride = if i == 0 || space.per_cell { 1 } else { 2 };
                let cc = nn::ConvConfig {
                    stride,
                    padding: 1,
                    ..Default::default()
                };
                let mut conv = nn::conv2d(p / format!("conv{i}"), ch, out, 3, cc);
                // tch's `Init::Orthogonal` as a `ws_init` returns the flattened 2-D matrix, so
                // re-initialise in place, which keeps the 4-D shape.
                conv.ws.init(nn::Init::Orthogonal { gain: sqrt2 });
                convs.push(conv);
                ch = out;
                if stride == 2 {
                    h = (h + 1) / 2;
                    w = (w + 1) / 2;
                }
            }
        }
        let side = cfg.net_max_side.max(1);
        let pool = (h > side || w > side).then(|| [h.min(side), w.min(side)]);
        let [ph, pw] = pool.unwrap_or([h, w]);
        let conv_flat = if has_planes { ch * ph * pw } else { 0 };
        let vh = cfg.net_vector_hidden;
        let vec_fc = (nvec > 0).then(|| nn::linear(p / "vec_fc", nvec, vh, ortho(sqrt2)));
        let vdim = if nvec > 0 { vh } else { 0 };
        let (plane_lo, plane_inv) = bounds(ps.low, ps.high);
        let (lo, inv): (Vec<f32>, Vec<f32>) = (0..nvec as usize)
            .map(|i| {
                let (l, s) = bounds(spec.vector.low[i], spec.vector.high[i]);
                (l as f32, s as f32)
            })
            .unzip();
        let dev = p.device();
        Ok(Encoder {
            convs,
            pool,
            vec_fc,
            plane_lo,
            plane_inv,
            vec_lo: Tensor::from_slice(&lo).to_device(dev),
            vec_inv: Tensor::from_slice(&inv).to_device(dev),
            flat_dim: conv_flat + vdim,
            cell_dim: if space.per_cell { ch + vdim } else { 0 },
            per_cell: space.per_cell,
        })
    }

    pub fn forward(&self, obs: &Obs) -> Encoded {
        let b = obs.rows();
        let mut flat = Vec::with_capacity(2);
        let mut fmap = None;
        if !self.convs.is_empty() {
            let mut x = (obs.planes.to_kind(Kind::Float) - self.plane_lo) * self.plane_inv;
            for c in &self.convs {
                x = x.apply(c).relu();
            }
            let pooled = match self.pool {
                Some(s) => x.adaptive_avg_pool2d(s),
                None => x.shallow_clone(),
            };
            flat.push(pooled.flatten(1, -1));
            fmap = Some(x);
        }
        let emb = self.vec_fc.as_ref().map(|fc| {
            let v = (&obs.vector - &self.vec_lo) * &self.vec_inv;
            v.apply(fc).relu()
        });
        if let Some(e) = &emb {
            flat.push(e.shallow_clone());
        }
        let cells = match (self.per_cell, fmap) {
            (true, Some(x)) => {
                let c = x.size()[1];
                let cells = x.permute([0, 2, 3, 1]).reshape([b, -1, c]);
                Some(match &emb {
                    Some(e) => {
                        let hw = cells.size()[1];
                        let e = e.unsqueeze(1).expand([b, hw, e.size()[1]], false);
                        Tensor::cat(&[cells, e], 2)
                    }
                    None => cells,
                })
            }
            _ => None,
        };
        Encoded {
            flat: Tensor::cat(&flat, 1),
            cells,
        }
    }
}

/// Policy logits and a state value from one shared encoder (CleanRL's `Agent`).
#[derive(Debug)]
pub struct ActorCritic {
    pub enc: Encoder,
    body: nn::Linear,
    pi: nn::Linear,
    v: nn::Linear,
    pub space: ActionSpace,
}

impl ActorCritic {
    pub fn new(p: &nn::Path<'_>, spec: &EnvSpec, cfg: &NetConfig) -> Result<ActorCritic, NnError> {
        let space = ActionSpace::new(spec)?;
        let enc = Encoder::new(&(p / "enc"), spec, cfg)?;
        let hid = cfg.net_hidden;
        let body = nn::linear(p / "body", enc.flat_dim, hid, ortho(2f64.sqrt()));
        let pi = if space.per_cell {
            nn::linear(p / "pi", enc.cell_dim, space.logits_per_cell(), ortho(0.01))
        } else {
            nn::linear(p / "pi", hid, space.logits_len() as i64, ortho(0.01))
        };
        let v = nn::linear(p / "v", hid, 1, ortho(1.0));
        Ok(ActorCritic {
            enc,
            body,
            pi,
            v,
            space,
        })
    }

    /// `(logits [B, L], value [B])`.
    pub fn forward(&self, obs: &Obs) -> (Tensor, Tensor) {
        let e = self.enc.forward(obs);
        let h = e.flat.apply(&self.body).relu();
        let value = h.apply(&self.v).squeeze_dim(1);
        let logits = match &e.cells {
            Some(c) => c.apply(&self.pi).view([obs.rows(), -1]),
            None => h.apply(&self.pi),
        };
        (logits, value)
    }
}

/// How a [`QNetwork`] is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QConfig {
    /// Separate value and advantage streams (Wang et al. 2016), per branch.
    pub dueling: bool,
    /// NoisyNet layers with this sigma0 in the streams (Fortunato et al. 2018).
    pub noisy_sigma0: Option<f64>,
    /// Atoms of the return distribution (C51, Bellemare et al. 2017); 1 for plain Q values.
    pub atoms: i64,
}

/// Q values (or return-distribution logits) for every value of every branch: `[B, L, atoms]`.
/// A MultiDiscrete action gets one Q head per branch (action branching, Tavakoli et al. 2018);
/// a single Discrete component is the usual DQN head.
#[derive(Debug)]
pub struct QNetwork {
    pub enc: Encoder,
    adv_fc: Dense,
    adv_out: Dense,
    value: Option<(Dense, Dense)>,
    pub space: ActionSpace,
    pub atoms: i64,
}

impl QNetwork {
    pub fn new(
        p: &nn::Path<'_>,
        spec: &EnvSpec,
        cfg: &NetConfig,
        q: QConfig,
    ) -> Result<QNetwork, NnError> {
        let space = ActionSpace::new(spec)?;
        let enc = Encoder::new(&(p / "enc"), spec, cfg)?;
        let hid = cfg.net_hidden;
        let n = q.noisy_sigma0;
        let sqrt2 = 2f64.sqrt();
        let (a_in, a_out) = if space.per_cell {
            (enc.cell_dim, space.logits_per_cell() * q.atoms)
        } else {
            (enc.flat_dim, space.logits_len() as i64 * q.atoms)
        };
        let adv_fc = Dense::new(p / "adv_fc", a_in, hid, sqrt2, n);
        let adv_out = Dense::new(p / "adv_out", hid, a_out, 1.0, n);
        let value = q.dueling.then(|| {
            (
                Dense::new(p / "val_fc", enc.flat_dim, hid, sqrt2, n),
                Dense::new(p / "val_out", hid, q.atoms, 1.0, n),
            )
        });
        Ok(QNetwork {
            enc,
            adv_fc,
            adv_out,
            value,
            space,
            atoms: q.atoms,
        })
    }

    pub fn forward(&self, obs: &Obs) -> Tensor {
        let b = obs.rows();
        let e = self.enc.forward(obs);
        let cells = self.space.cells as i64;
        let s = self.space.logits_per_cell();
        let input = e.cells.as_ref().unwrap_or(&e.flat);
        let a = self.adv_out.forward(&self.adv_fc.forward(input).relu());
        let a = a.view([b, cells, s, self.atoms]);
        let q = match &self.value {
            None => a,
            Some((fc, out)) => {
                let v = out
                    .forward(&fc.forward(&e.flat).relu())
                    .view([b, 1, 1, self.atoms]);
                let parts: Vec<Tensor> = self
                    .space
                    .nvec
                    .iter()
                    .zip(&self.space.offsets)
                    .map(|(&n, &o)| {
                        let seg = a.narrow(2, o, n);
                        &seg - seg.mean_dim(2, true, Kind::Float) + &v
                    })
                    .collect();
                Tensor::cat(&parts, 2)
            }
        };
        q.view([b, cells * s, self.atoms])
    }

    fn layers(&mut self) -> Vec<&mut Dense> {
        let mut l = vec![&mut self.adv_fc, &mut self.adv_out];
        if let Some((a, b)) = &mut self.value {
            l.push(a);
            l.push(b);
        }
        l
    }

    /// Draw fresh noise in every noisy layer.
    pub fn reset_noise(&mut self) {
        self.layers().into_iter().for_each(Dense::reset_noise);
    }

    /// Noise on (training) or off (evaluation: the means only).
    pub fn set_noise(&mut self, on: bool) {
        self.layers().into_iter().for_each(|l| l.set_noise(on));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obs::{ObsDims, ObsRows};
    use bot_host_sdk::spec::*;

    pub(crate) fn spec(layout: ActionLayout, vector: usize) -> EnvSpec {
        let (h, w) = (5, 20);
        EnvSpec {
            name: "t".into(),
            players: vec![],
            planes: PlanesSpec {
                channels: 3,
                height: h,
                width: w,
                dtype: Dtype::U8,
                low: 0.0,
                high: 1.0,
                names: vec!["a".into(), "b".into(), "c".into()],
            },
            vector: VectorSpec {
                names: vec!["v".into(); vector],
                low: vec![0.0; vector],
                high: vec![10.0; vector],
            },
            action: ActionSpec {
                cells: if layout == ActionLayout::PerCell {
                    h * w
                } else {
                    1
                },
                layout,
                nvec: vec![4, 2],
                names: vec![],
            },
            max_events_per_step: 0,
            max_episode_steps: None,
            render: None,
        }
    }

    fn obs(spec: &EnvSpec, rows: usize) -> Obs {
        let d = ObsDims::new(spec);
        let mut o = ObsRows::new(d);
        o.planes_u8 = vec![1; d.plane_len() * rows];
        o.vector = vec![5.0; d.vector * rows];
        o.mask = vec![1; d.mask * rows];
        o.rows = rows;
        o.to_tensors(tch::Device::Cpu)
    }

    /// Protects the spec-derived shapes: global and per-cell heads give one logit (or Q value
    /// distribution) per mask entry, with and without a vector, pooled past `max_side`.
    #[test]
    fn heads_match_the_mask_layout() {
        for layout in [ActionLayout::Global, ActionLayout::PerCell] {
            for vector in [0, 3] {
                let s = spec(layout, vector);
                let vs = nn::VarStore::new(tch::Device::Cpu);
                let cfg = NetConfig {
                    net_channels: vec![4, 8],
                    net_hidden: 16,
                    net_vector_hidden: 8,
                    net_max_side: 4,
                };
                let ac = ActorCritic::new(&vs.root(), &s, &cfg).unwrap();
                let (logits, v) = ac.forward(&obs(&s, 2));
                assert_eq!(logits.size(), [2, s.action.mask_len() as i64]);
                assert_eq!(v.size(), [2]);
                let q = QConfig {
                    dueling: true,
                    noisy_sigma0: Some(0.5),
                    atoms: 3,
                };
                let qn = QNetwork::new(&(vs.root() / "q"), &s, &cfg, q).unwrap();
                assert_eq!(
                    qn.forward(&obs(&s, 2)).size(),
                    [2, s.action.mask_len() as i64, 3]
                );
            }
        }
    }
}
