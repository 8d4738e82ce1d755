//! Shared tch (libtorch) plumbing for the learning agents of bot-host: which backend the
//! process runs on, device selection, thread settings.
//!
//! It owns nothing game-specific and must never know which bridge or game is being played;
//! later learners build their layers, rollout storage and checkpoints on top of it.

use serde::Serialize;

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
