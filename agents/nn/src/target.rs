//! Target networks: a second `VarStore` built by the same code, kept frozen and refreshed from
//! the online one by name (never by insertion order).

use tch::nn::VarStore;

use crate::NnError;

/// `target = tau * online + (1 - tau) * target` for every variable, matched by name; `tau = 1`
/// is DQN's hard copy (CleanRL's `tau` hyperparameter).
pub fn update(target: &VarStore, online: &VarStore, tau: f64) -> Result<(), NnError> {
    let _g = tch::no_grad_guard();
    let src = online.variables();
    for (name, mut dst) in target.variables() {
        let s = src
            .get(&name)
            .ok_or_else(|| NnError::Spec(format!("target network: `{name}` has no online twin")))?;
        if tau >= 1.0 {
            dst.copy_(s);
        } else {
            let _ = dst.lerp_(s, tau);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use tch::{Device, nn};

    /// Protects the by-name copy: a hard update makes the target equal, a soft one moves it
    /// by tau of the way.
    #[test]
    fn hard_and_soft_updates() {
        let online = VarStore::new(Device::Cpu);
        let a = online.root().var("a", &[2], nn::Init::Const(2.0));
        let mut target = VarStore::new(Device::Cpu);
        let t = target.root().var("a", &[2], nn::Init::Const(0.0));
        target.freeze();
        update(&target, &online, 0.25).unwrap();
        assert_eq!(Vec::<f32>::try_from(&t).unwrap(), vec![0.5, 0.5]);
        update(&target, &online, 1.0).unwrap();
        assert!(t.equal(&a));
    }
}
