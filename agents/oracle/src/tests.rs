//! Crate-internal tests of S-ORACLE's pieces on the test corridor: the world model learns a
//! fixed dataset, imagination has the right shapes and stays finite, and a checkpoint played
//! by `load_agent` decides exactly as the learner that wrote it.

#[path = "../tests/common/mod.rs"]
mod corridor;

use bot_host_learners::stats::EpisodeStats;
use bot_host_learners::{Ctx, Learner};
use bot_host_nn::checkpoint::{Checkpoint, CheckpointMeta, SpecFingerprint};
use bot_host_nn::obs::{ObsDims, ObsRows};
use bot_host_policy::VecEnv;
use bot_host_policy::random::sample_legal;
use bot_host_sdk::Rng;
use serde_json::json;
use tch::{Device, nn};

use crate::ensemble::{Belief, Ensemble};
use crate::hyper::OracleHyper;
use crate::imagine::imagine;
use crate::learner::{Oracle, world_model};
use crate::replay::SeqReplay;
use crate::world_model::train::{ModelTrainer, sequence_loss};
use crate::{LearnError, Mode, load_agent};

fn hyper() -> OracleHyper {
    OracleHyper::from_overrides(&corridor::small()).unwrap()
}

/// A replay filled with `steps` vector steps of uniformly random legal play on 4 corridors.
fn random_replay(h: &OracleHyper, steps: usize) -> (SeqReplay, bot_host_sdk::EnvSpec) {
    let mut env = corridor::corridor(4, 7, 12, false);
    let spec = env.spec().clone();
    let dims = ObsDims::new(&spec);
    let mut r = SeqReplay::new(dims, 1, 4, h.buffer_size, h.seq_len + 1, 12);
    let mut rng = Rng::seed(5);
    let mut obs = ObsRows::new(dims);
    for _ in 0..steps {
        obs.clear();
        obs.push_batch(&env.batch(), 4);
        let mut a = vec![0i32; 4];
        for row in 0..4 {
            sample_legal(&[3], obs.mask_row(row), &mut rng, &mut a[row..row + 1]);
        }
        env.step(&a).unwrap();
        let dones: Vec<f32> = (0..4)
            .map(|row| f32::from(u8::from(env.done(row).0)))
            .collect();
        r.push(&obs, &a, env.rewards(), env.costs(), &dones, &dones);
    }
    (r, spec)
}

/// These tests seed libtorch's one global generator. Run in parallel they would draw from each
/// other's streams (the round trip then saw its learner and its loaded agent sample different
/// latents), so each holds this lock for its whole run.
static TORCH_RNG: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn seeded(seed: i64) -> std::sync::MutexGuard<'static, ()> {
    let guard = TORCH_RNG.lock().unwrap_or_else(|e| e.into_inner());
    tch::manual_seed(seed);
    guard
}

/// Protects the world model's training: on one fixed batch of real sequences the joint loss
/// (observation, reward, end, KL with free nats, VQ, cost) falls well below its start, with
/// the paper's optimiser (AdamW, AGC, clipping, SWA schedule) doing the updates.
#[test]
fn world_model_loss_falls_on_a_fixed_dataset() {
    let _rng = seeded(1);
    let h = hyper();
    let (replay, spec) = random_replay(&h, 300);
    let batch = replay.sample(8, h.seq_len, &mut Rng::seed(2), Device::Cpu);
    let vs = nn::VarStore::new(Device::Cpu);
    let wm = world_model(&vs, &spec, &h).unwrap();
    let swa_vs = nn::VarStore::new(Device::Cpu);
    let _swa = world_model(&swa_vs, &spec, &h).unwrap();
    let mut tr = ModelTrainer::new(&vs, &h);
    let first = sequence_loss(&wm, &batch, &h).parts;
    let mut last = first;
    for _ in 0..120 {
        let sl = sequence_loss(&wm, &batch, &h);
        tr.step(&vs, &swa_vs, &sl.loss, &h);
        tr.upkeep(&wm, &sl, &h);
        last = sl.parts;
    }
    assert!(first.total.is_finite() && last.total.is_finite());
    assert!(
        last.total < first.total - 0.5 * first.total.abs().max(1.0),
        "loss {first:?} -> {last:?}"
    );
    assert!(
        last.obs < first.obs && last.reward < first.reward,
        "{first:?} -> {last:?}"
    );
    assert!(tr.swa_n >= 1, "SWA averaged {} snapshots", tr.swa_n);
}

/// Protects imagination: every member's rollout from real posterior starts has the shapes of
/// `latent_leaps` steps over the start batch, finite rewards, discounts in [0, gamma], weights
/// in [0, 1], actions legal under the carried start masks; and one ensemble round trains
/// every member to a finite loss.
#[test]
fn imagination_has_the_right_shapes_and_stays_finite() {
    let _rng = seeded(3);
    let h = hyper();
    let (replay, spec) = random_replay(&h, 100);
    let batch = replay.sample(4, h.seq_len, &mut Rng::seed(4), Device::Cpu);
    let vs = nn::VarStore::new(Device::Cpu);
    let wm = world_model(&vs, &spec, &h).unwrap();
    let sl = sequence_loss(&wm, &batch, &h);
    let n = 4 * h.seq_len as i64;
    assert_eq!(sl.starts.h.size(), [n, h.deter]);
    let mut ens = Ensemble::new(&spec, wm.feat_dim(), &h, Device::Cpu, true).unwrap();
    let mask = &batch.obs.mask;
    let hz = h.latent_leaps as i64;
    for m in &mut ens.members {
        let t = imagine(&wm, &sl.starts, mask, m.as_mut(), &h);
        assert_eq!(t.feats.size(), [hz + 1, n, wm.feat_dim()], "{}", m.name());
        assert_eq!(t.actions.size(), [hz, n, 1]);
        for x in [&t.rewards, &t.discounts, &t.weights, &t.behaviour_logp] {
            assert_eq!(x.size(), [hz, n]);
            assert!(bool::try_from(x.isfinite().all()).unwrap(), "{}", m.name());
        }
        assert!(bool::try_from(t.feats.isfinite().all()).unwrap());
        let d_max = f64::try_from(t.discounts.max()).unwrap();
        let w_min = f64::try_from(t.weights.min()).unwrap();
        assert!(d_max <= h.gamma + 1e-6 && w_min >= 0.0);
        // Every imagined action is legal under its step's mask (the first: the real one).
        assert!(t.masks.get(0).equal(mask));
        let none = t.masks.narrow(0, 0, hz).any_dim(2, true).logical_not();
        let legal = t
            .masks
            .narrow(0, 0, hz)
            .gather(2, &t.actions, false)
            .logical_or(&none.logical_and(&t.actions.eq(0)));
        assert!(
            bool::try_from(legal.all()).unwrap(),
            "{} took a masked action",
            m.name()
        );
    }
    let (losses, reward) = ens.train(&wm, &sl.starts, mask, &h);
    assert!(reward.is_finite());
    assert!(losses.iter().all(|l| l.is_finite()), "{losses:?}");
}

fn ctx(total: u64) -> Ctx {
    Ctx {
        env_steps: 0,
        updates: 0,
        total_steps: total,
        stats: EpisodeStats::default(),
        rng: Rng::seed(1),
        device: Device::Cpu,
    }
}

/// Protects the checkpoint round trip: after some training, the agent that `load_agent`
/// rebuilds from the saved file takes exactly the learner's own decisions over several steps
/// (so the recurrent state per row is carried the same way); a checkpoint for another spec or
/// of another algorithm is refused with a clear error.
#[test]
fn loaded_agent_decides_like_the_learner_that_saved_it() {
    let _rng = seeded(7);
    let mut o = corridor::small();
    o.insert("learning_starts".into(), json!(60));
    o.insert("play_epsilon".into(), json!(0.0));
    let envs = corridor::corridors(1, 4, 7);
    let spec = envs[0].spec().clone();
    let mut learner = Oracle::new(envs, &spec, &o, 1, Device::Cpu, Mode::Concurrent, None).unwrap();
    let mut c = ctx(10_000);
    while c.updates < 3 {
        learner.iterate(&mut c).unwrap();
    }
    let dir = corridor::tmp("roundtrip");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("c.safetensors");
    let meta = |algorithm: &str| CheckpointMeta {
        algorithm: algorithm.into(),
        spec: SpecFingerprint::of(&spec),
        env_steps: c.env_steps,
        updates: c.updates,
        wall_s: 0.0,
        hyper: learner.hyper(),
        extra: json!({}),
    };
    Checkpoint::save(&path, &meta("oracle"), &learner.state()).unwrap();
    let mut agent = load_agent(&path, &spec, Device::Cpu).unwrap();

    let mut probe = corridor::corridor(6, 7, 12, false);
    let rows: Vec<usize> = (0..6).collect();
    rows.iter().for_each(|&r| agent.reset(r, r as u64));
    let mut belief = Belief::new(learner.model(), 6, Device::Cpu);
    for step in 0..8 {
        let mut obs = ObsRows::new(ObsDims::new(&spec));
        obs.push_batch(&probe.batch(), 6);
        let want = learner.play(&mut belief, &obs, Device::Cpu);
        let mut got = vec![-1i32; 6];
        agent.act(&probe.batch(), &rows, &mut got);
        assert_eq!(got, want, "step {step}: loaded agent and learner disagree");
        probe.step(&got).unwrap();
    }

    let other = corridor::spec(9, 12);
    let e = load_agent(&path, &other, Device::Cpu).err().unwrap();
    assert!(matches!(e, LearnError::SpecMismatch { .. }), "{e}");
    let ppo = dir.join("ppo.safetensors");
    Checkpoint::save(&ppo, &meta("ppo"), &learner.state()).unwrap();
    let e = load_agent(&ppo, &spec, Device::Cpu)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("ppo") && e.contains("oracle"), "{e}");
    learner.finish();
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Protects the per-cell (GridNet) path, as microRTS uses: with one MultiDiscrete choice per
/// map cell, a batch decision is legal in every branch of every row (with Psi exact and with
/// its blank-action fallback), and imagination trains the five members on it.
#[test]
fn per_cell_actions_are_legal_and_train() {
    use bot_host_policy::{Agent, Batch, PlanesRef};
    use bot_host_sdk::spec::*;
    let _rng = seeded(11);
    let (hh, ww) = (3usize, 4usize);
    let spec = EnvSpec {
        name: "grid".into(),
        players: vec![],
        planes: PlanesSpec {
            channels: 2,
            height: hh,
            width: ww,
            dtype: Dtype::F32,
            low: 0.0,
            high: 1.0,
            names: vec!["a".into(), "b".into()],
        },
        vector: VectorSpec {
            names: vec![],
            low: vec![],
            high: vec![],
        },
        action: ActionSpec {
            layout: ActionLayout::PerCell,
            nvec: vec![3, 2],
            cells: hh * ww,
            names: vec![],
        },
        max_events_per_step: 0,
        max_episode_steps: None,
        render: None,
    };
    let rows = 3;
    let l = spec.action.mask_len();
    let planes: Vec<f32> = (0..rows * 2 * hh * ww)
        .map(|i| (i % 3) as f32 / 2.0)
        .collect();
    let mut rng = Rng::seed(4);
    // Random masks with at least one legal value per branch, some branches fully masked.
    let mask: Vec<u8> = (0..rows * l).map(|_| u8::from(rng.chance(0.6))).collect();
    let batch = Batch {
        spec: &spec,
        planes: PlanesRef::F32(&planes),
        vector: &[],
        mask: &mask,
    };
    for exact in [64, 8] {
        let mut o = corridor::small();
        o.insert("psi_exact_max".into(), json!(exact));
        let h = OracleHyper::from_overrides(&o).unwrap();
        let mut agent = crate::OracleAgent::untrained(&spec, &h, Device::Cpu).unwrap();
        let mut actions = vec![-1i32; rows * spec.action.len()];
        for _ in 0..3 {
            agent.act(&batch, &[0, 1, 2], &mut actions);
        }
        for r in 0..rows {
            let m = batch.mask_row(r);
            for c in 0..hh * ww {
                for (k, (off, n)) in [(0usize, 3usize), (3, 2)].into_iter().enumerate() {
                    let v = actions[r * 2 * hh * ww + c * 2 + k] as usize;
                    let seg = &m[c * 5 + off..c * 5 + off + n];
                    let ok = if seg.contains(&1) {
                        seg[v] == 1
                    } else {
                        v == 0
                    };
                    assert!(
                        ok,
                        "row {r} cell {c} component {k}: value {v}, mask {seg:?}"
                    );
                }
            }
        }
    }
    let h = hyper();
    let vs = nn::VarStore::new(Device::Cpu);
    let wm = world_model(&vs, &spec, &h).unwrap();
    let mut ens = Ensemble::new(&spec, wm.feat_dim(), &h, Device::Cpu, true).unwrap();
    let starts = crate::world_model::RssmState::zeros(rows as i64, h.deter, h.stoch, Device::Cpu);
    let m = tch::Tensor::from_slice(&mask)
        .view([rows as i64, l as i64])
        .to_kind(tch::Kind::Bool);
    let (losses, reward) = ens.train(&wm, &starts, &m, &h);
    assert!(
        reward.is_finite() && losses.iter().all(|x| x.is_finite()),
        "{losses:?}"
    );
}

/// Protects scheme 2 with a bridge bot as the expert (ABI 2): the host slot delegates every
/// decision to the bridge's `hug_left` bot, and the traces the world model learns from hold
/// the actions that bot played (reported by the bridge in `taken`), never the delegation
/// marker the host sent.
#[test]
fn scheme2_records_the_actions_the_bridge_bot_played() {
    let _g = seeded(4);
    let env = corridor::corridor(2, 7, 12, true);
    let spec = env.spec().clone();
    let envs: Vec<Box<dyn VecEnv + Send>> = vec![Box::new(env)];
    let expert = Box::new(bot_host_policy::Delegate::new("hug_left"));
    let mut o = Oracle::new(
        envs,
        &spec,
        &corridor::small(),
        1,
        Device::Cpu,
        Mode::Expert,
        Some(expert),
    )
    .unwrap();
    let mut c = ctx(10_000);
    for _ in 0..30 {
        o.iterate(&mut c).unwrap();
    }
    assert!(c.env_steps >= 30, "{} env steps", c.env_steps);
    let mut checked = 0;
    for row in 0..2 {
        for (planes, action) in o.replay_for_tests().stored(row) {
            let pos = planes
                .iter()
                .position(|&p| p == 1)
                .expect("one-hot position");
            assert_eq!(action, [corridor::hug_left(pos)], "row {row} at cell {pos}");
            checked += 1;
        }
    }
    assert!(checked >= 30, "{checked} recorded steps");
}
