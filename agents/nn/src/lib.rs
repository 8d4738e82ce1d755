//! Shared tch (libtorch) building blocks for the learning agents of bot-host.
//!
//! It owns: which backend the process runs on ([`Backend`]); the action layout of an `EnvSpec`
//! ([`space`]); observation rows and their tensors ([`obs`]); networks derived from the spec, a
//! conv encoder for planes, an MLP for the vector, global and per-cell (GridNet) heads, dueling,
//! distributional and noisy Q heads ([`net`], [`noisy`]); masked categorical distributions
//! ([`dist`]); optimisers whose state can be saved, with gradient-norm clipping ([`optim`]);
//! target-network updates ([`target`]); GAE and V-trace returns and C51's projection
//! ([`returns`]); uniform
//! and prioritised replay with n-step accumulation ([`replay`]); and checkpoints, safetensors
//! with JSON metadata written atomically and validated on read ([`checkpoint`]).
//!
//! It sees only an `EnvSpec` and rows of numbers: it must never know which bridge or game is
//! being played, and it must never panic on a file or spec from outside (it returns [`NnError`]).

pub mod checkpoint;
pub mod dist;
pub mod net;
pub mod noisy;
pub mod obs;
pub mod optim;
pub mod replay;
pub mod returns;
pub mod safetensors;
pub mod space;
pub mod target;

pub use checkpoint::{Checkpoint, CheckpointMeta, SpecFingerprint};
pub use dist::MaskedCategorical;
pub use net::{ActorCritic, Encoder, NetConfig, QConfig, QNetwork};
pub use obs::{Obs, ObsRows};
pub use optim::Optimizer;
pub use space::ActionSpace;

/// What the building blocks refuse, with the input named.
#[derive(Debug, thiserror::Error)]
pub enum NnError {
    #[error("{0}")]
    Spec(String),
    #[error("checkpoint {path}: {what}")]
    Checkpoint { path: String, what: String },
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("libtorch: {0}")]
    Torch(#[from] tch::TchError),
}

use serde::Serialize;

/// A tensor's values on the host as f32, in row-major order (i64 actions convert exactly
/// below 2^24). Every learner reads actions, values and probabilities back this way.
pub fn to_host(t: &tch::Tensor) -> Vec<f32> {
    let t = t
        .detach()
        .to_device(tch::Device::Cpu)
        .to_kind(tch::Kind::Float)
        .contiguous();
    let n = t.numel();
    let mut v = vec![0f32; n];
    t.copy_data(&mut v, n);
    v
}

/// The linked libtorch and what it can use in this process.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Backend {
    /// libtorch's own version string, e.g. `2.13.0+cu130`.
    pub libtorch: String,
    /// The folder libtorch was linked from at build time.
    pub libtorch_lib: String,
    /// Whether the CUDA half of libtorch is linked in (not dropped by `--as-needed`).
    pub cuda_linked: bool,
    /// Visible CUDA devices (0 on a CPU-only machine).
    pub cuda_devices: usize,
    pub cudnn: bool,
    /// Intra-op threads libtorch will use.
    pub threads: i32,
}

impl Backend {
    /// Probe the linked libtorch. Cheap; safe to call on machines without a GPU.
    pub fn probe() -> Backend {
        Backend {
            libtorch: env!("BOT_HOST_LIBTORCH_VERSION").to_owned(),
            libtorch_lib: env!("BOT_HOST_LIBTORCH_LIB").to_owned(),
            cuda_linked: libtorch_cuda_mapped(),
            cuda_devices: tch::Cuda::device_count().max(0) as usize,
            cudnn: tch::Cuda::cudnn_is_available(),
            threads: tch::get_num_threads(),
        }
    }

    /// The device a learner should use by default: the first GPU if any, else the CPU.
    pub fn default_device(&self) -> tch::Device {
        if self.cuda_devices > 0 {
            tch::Device::Cuda(0)
        } else {
            tch::Device::Cpu
        }
    }

    /// `cuda:0` or `cpu`.
    pub fn device_name(&self) -> String {
        match self.default_device() {
            tch::Device::Cuda(i) => format!("cuda:{i}"),
            _ => "cpu".to_owned(),
        }
    }
}

/// Whether libtorch's CUDA library is mapped into this process: the proof that the link
/// flags kept it (with `--as-needed` it silently drops out and everything runs on the CPU).
fn libtorch_cuda_mapped() -> bool {
    std::fs::read_to_string("/proc/self/maps").is_ok_and(|m| m.contains("libtorch_cuda.so"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probe_reports_the_pinned_libtorch_and_computes_on_its_device() {
        let b = Backend::probe();
        assert!(
            b.libtorch.starts_with("2.13.0"),
            "tch 0.26 needs libtorch 2.13.0, linked {}",
            b.libtorch
        );
        let x = tch::Tensor::from_slice(&[1.0f32, 2.0, 3.0]).to_device(b.default_device());
        let s = f64::try_from((&x * &x).sum(tch::Kind::Float)).unwrap();
        assert_eq!(s, 14.0);
    }
}
