//! What every learner of this crate trains and checkpoints the same way ([`Nets`]): its
//! variables (saved under their own names, `model.` first, which is what `load_agent` reads),
//! an optional frozen target copy (`target.`) and the optimiser's state (`optim.`); and the
//! [`Learner`] plumbing around each algorithm ([`Learn`]).

use bot_host_nn::checkpoint::{Checkpoint, var_tensors};
use bot_host_nn::{Optimizer, target};
use serde::Serialize;
use serde_json::Value;
use tch::{Tensor, nn};

use crate::LearnError;
use crate::run::{Ctx, Learner};

#[derive(Debug)]
pub struct Nets {
    pub vs: nn::VarStore,
    pub target: Option<nn::VarStore>,
    pub opt: Optimizer,
}

impl Nets {
    /// `vs` trained by `opt`, with a copy of it in `target` (frozen) if given.
    pub fn new(
        vs: nn::VarStore,
        target: Option<nn::VarStore>,
        opt: Optimizer,
    ) -> Result<Nets, LearnError> {
        let mut target = target;
        if let Some(t) = &mut target {
            target::update(t, &vs, 1.0)?;
            t.freeze();
        }
        Ok(Nets { vs, target, opt })
    }

    /// Named tensors to checkpoint.
    pub fn state(&self) -> Vec<(String, Tensor)> {
        let mut s = var_tensors(&self.vs, "");
        if let Some(t) = &self.target {
            s.extend(var_tensors(t, "target."));
        }
        s.extend(self.opt.state("optim."));
        s
    }

    /// Load what [`Nets::state`] saved.
    pub fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), LearnError> {
        ckpt.load_vars(&self.vs, "")?;
        if let Some(t) = &self.target {
            ckpt.load_vars(t, "target.")?;
        }
        self.opt.load_state("optim.", &ckpt.tensors)?;
        Ok(())
    }

    /// Move the target towards the trained variables (`tau` 1: a copy).
    pub fn update_target(&self, tau: f64) -> Result<(), LearnError> {
        if let Some(t) = &self.target {
            target::update(t, &self.vs, tau)?;
        }
        Ok(())
    }

    /// A linearly annealed learning rate: `lr` scaled by the fraction of the run ahead.
    pub fn anneal(&mut self, on: bool, lr: f64, remaining: f64) {
        if on {
            self.opt.lr = remaining * lr;
        }
    }
}

/// A model-free learner of this crate: its algorithm ([`Learn::iterate`]) and where its
/// plumbing lives; the [`Learner`] methods around it (checkpoint state and restore,
/// diagnostics, hyperparameters) are the same for all and written once, below.
/// [`plumbing!`] writes `parts` and `nets_mut` for fields named `h`, `nets` and `diag`.
pub trait Learn {
    type Hyper: Serialize;
    /// The metrics.csv columns of `diag`, in order.
    const DIAGNOSTICS: &'static [&'static str];
    /// Its hyperparameters, trained networks and diagnostics.
    fn parts(&self) -> (&Self::Hyper, &Nets, &[f64]);
    fn nets_mut(&mut self) -> &mut Nets;
    /// Collect experience and update (see [`Learner::iterate`]).
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError>;
    /// What a restore resets besides the networks.
    fn resumed(&mut self, _ckpt: &Checkpoint) {}
    /// Stop any threads of its own.
    fn finish(&mut self) {}
    /// The network being trained, for this crate's tests.
    #[cfg(test)]
    fn net(&mut self) -> crate::agent::Net<'_>;
}

impl<T: Learn> Learner for T {
    fn iterate(&mut self, ctx: &mut Ctx) -> Result<(), LearnError> {
        Learn::iterate(self, ctx)
    }

    fn state(&self) -> Vec<(String, Tensor)> {
        self.parts().1.state()
    }

    fn restore(&mut self, ckpt: &Checkpoint) -> Result<(), LearnError> {
        self.nets_mut().restore(ckpt)?;
        self.resumed(ckpt);
        Ok(())
    }

    fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        let diag = self.parts().2.iter().copied();
        T::DIAGNOSTICS.iter().copied().zip(diag).collect()
    }

    fn hyper(&self) -> Value {
        serde_json::to_value(self.parts().0).unwrap_or(Value::Null)
    }

    fn finish(&mut self) {
        Learn::finish(self)
    }

    #[cfg(test)]
    fn net(&mut self) -> crate::agent::Net<'_> {
        Learn::net(self)
    }
}

/// [`Learn::parts`] and [`Learn::nets_mut`] for a learner whose fields `h`, `nets` and `diag`
/// hold them; with `policy: FIELD` also [`Learn::net`] for its `ActorCritic` in `FIELD`.
macro_rules! plumbing {
    () => {
        fn parts(&self) -> (&Self::Hyper, &$crate::nets::Nets, &[f64]) {
            (&self.h, &self.nets, &self.diag)
        }

        fn nets_mut(&mut self) -> &mut $crate::nets::Nets {
            &mut self.nets
        }
    };
    (policy: $model:ident) => {
        $crate::nets::plumbing!();

        #[cfg(test)]
        fn net(&mut self) -> $crate::agent::Net<'_> {
            $crate::agent::Net::Policy(&self.$model)
        }
    };
}
pub(crate) use plumbing;
