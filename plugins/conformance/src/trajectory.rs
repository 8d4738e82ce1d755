//! Random play through a [`PoolEnv`], digested per episode, with the bounds and legality checks
//! of every observation, mask and reported action on the way.

use bot_host_env::{Episodes, PoolEnv, VecEnv};
use bot_host_sdk::rng::{mix_seed, sample_legal};
use bot_host_sdk::spec::SlotDriver;
use bot_host_sdk::{ACTION_DELEGATE, PlanesRef, PoolBuffers, RawPool, Rng};

/// Digests of the episodes a run played, by episode (in the plan's order).
#[derive(Debug, Clone, Default)]
pub struct Digests {
    pub by_episode: Vec<u64>,
    /// Vector steps of envs that were playing, summed.
    pub steps: u64,
    pub ended: usize,
    /// An env whose episode ended (its pool refuses to step it until a reset).
    pub done_env: Option<usize>,
    /// The first action a bridge bot reported out of range, if any.
    pub bad_taken: Option<String>,
}

const FNV_START: u64 = 0xcbf2_9ce4_8422_2325;

fn fnv(h: &mut u64, bytes: &[u8]) {
    for &b in bytes {
        *h ^= u64::from(b);
        *h = h.wrapping_mul(0x100_0000_01b3);
    }
}

/// Fold env `env`'s outputs of the last call into `h`.
fn digest_env<P: RawPool>(pool: &P, env: usize, h: &mut u64) {
    let spec = pool.spec();
    let s = spec.host_slots();
    let b = pool.buffers();
    let rows = |len: usize| env * s * len..(env + 1) * s * len;
    let pl = spec.planes.len();
    match pool.batch().planes {
        PlanesRef::U8(p) => fnv(h, &p[rows(pl)]),
        PlanesRef::F32(p) => p[rows(pl)]
            .iter()
            .for_each(|x| fnv(h, &x.to_bits().to_le_bytes())),
    }
    for x in &b.vector[rows(spec.vector.len())] {
        fnv(h, &x.to_bits().to_le_bytes());
    }
    fnv(h, &b.mask[rows(spec.action.mask_len())]);
    for x in b.reward[rows(1)].iter().chain(&b.cost[rows(1)]) {
        fnv(h, &x.to_bits().to_le_bytes());
    }
    fnv(h, &[b.terminated[env], b.truncated[env]]);
    for e in b.env_events(env) {
        fnv(h, &e.kind.to_le_bytes());
        for v in [e.player, e.unit, e.x, e.y] {
            fnv(h, &v.to_le_bytes());
        }
        fnv(h, &e.value.to_bits().to_le_bytes());
    }
    for p in 0..spec.players.len() {
        for a in b.taken(env, p) {
            fnv(h, &a.to_le_bytes());
        }
    }
}

/// Bounds, mask shape and legality of env `env`'s rows.
fn validate<P: RawPool>(pool: &P, env: usize) -> Result<(), String> {
    let spec = pool.spec();
    let s = spec.host_slots();
    let b = pool.buffers();
    let (lo, hi) = (spec.planes.low, spec.planes.high);
    let pl = spec.planes.len();
    for row in env * s..(env + 1) * s {
        let bad_plane = match pool.batch().planes {
            PlanesRef::U8(p) => p[row * pl..(row + 1) * pl]
                .iter()
                .map(|&x| f32::from(x))
                .enumerate()
                .find(|&(_, x)| !(lo..=hi).contains(&x)),
            PlanesRef::F32(p) => p[row * pl..(row + 1) * pl]
                .iter()
                .copied()
                .enumerate()
                .find(|&(_, x)| !(lo..=hi).contains(&x)),
        };
        if let Some((i, x)) = bad_plane {
            return Err(format!(
                "env {env} row {row}: plane value {x} at {i} outside {lo}..{hi}"
            ));
        }
        let f = spec.vector.len();
        for (i, &x) in b.vector[row * f..(row + 1) * f].iter().enumerate() {
            if !(spec.vector.low[i]..=spec.vector.high[i]).contains(&x) {
                return Err(format!(
                    "env {env} row {row}: vector `{}` = {x} outside {}..{}",
                    spec.vector.names[i], spec.vector.low[i], spec.vector.high[i]
                ));
            }
        }
        let m = spec.action.mask_len();
        let mask = &b.mask[row * m..(row + 1) * m];
        let mut off = 0;
        for c in 0..spec.action.cells {
            for (k, &n) in spec.action.nvec.iter().enumerate() {
                let n = n as usize;
                if mask[off..off + n].iter().all(|&x| x == 0) {
                    return Err(format!(
                        "env {env} row {row}: cell {c} component {k} has no legal value"
                    ));
                }
                if let Some(&x) = mask[off..off + n].iter().find(|&&x| x > 1) {
                    return Err(format!("env {env} row {row}: mask byte {x} is not 0/1"));
                }
                off += n;
            }
        }
        if !b.reward[row].is_finite() || !b.cost[row].is_finite() {
            return Err(format!(
                "env {env} row {row}: non-finite reward {} or cost {}",
                b.reward[row], b.cost[row]
            ));
        }
    }
    if b.terminated[env] > 1 || b.truncated[env] > 1 {
        return Err(format!("env {env}: flags must be 0/1"));
    }
    Ok(())
}

/// The first out-of-range action a bridge-driven slot of env `env` reported.
fn bad_bot_action(spec: &bot_host_sdk::EnvSpec, b: &PoolBuffers, env: usize) -> Option<String> {
    let nvec = &spec.action.nvec;
    for (p, slot) in spec.players.iter().enumerate() {
        let SlotDriver::Bridge(bot) = &slot.driver else {
            continue;
        };
        let row = b.taken(env, p);
        if let Some((i, &a)) = row
            .iter()
            .enumerate()
            .find(|&(i, &a)| a < 0 || a as u32 >= nvec[i % nvec.len()])
        {
            return Some(format!(
                "bot `{bot}` (player {p}) reported value {a} at position {i} of the action it \
                 played (nvec {nvec:?}; -1 means it reported nothing)"
            ));
        }
    }
    None
}

/// Legal random actions for every row of `pool`, from a fixed stream.
pub fn random_actions<P: RawPool>(pool: &P, salt: u64) -> Vec<i32> {
    let spec = pool.spec();
    let len = spec.action.len();
    let mut actions = vec![0i32; pool.action_buffer_len()];
    let mut rng = Rng::seed(mix_seed(0x5EED ^ salt));
    let batch = pool.batch();
    for (row, out) in actions.chunks_mut(len.max(1)).enumerate() {
        sample_legal(&spec.action.nvec, batch.mask_row(row), &mut rng, out);
    }
    actions
}

/// One generator per row, reseeded from each episode's seed.
struct RowRngs(Vec<Rng>);

impl RowRngs {
    fn restart<P: RawPool>(&mut self, env: &PoolEnv<P>) {
        let slots = env.spec().host_slots().max(1);
        for s in env.started() {
            self.0[s.row] = Rng::seed(mix_seed(s.seed ^ (s.row % slots) as u64));
        }
    }
}

/// Play `plan` with random legal actions for up to `steps` vector steps, digesting each
/// episode; `check` validates every output on the way.
pub fn run<P: RawPool>(
    env: &mut PoolEnv<P>,
    plan: Episodes,
    steps: u64,
    check: bool,
) -> Result<Digests, String> {
    play(env, plan, steps, check, None)
}

/// As [`run`], with host slot `delegating` handing every decision to its stand-in bot; the
/// bot's reported actions must be legal values.
pub fn run_delegating<P: RawPool>(
    env: &mut PoolEnv<P>,
    plan: Episodes,
    steps: u64,
    delegating: usize,
) -> Result<Digests, String> {
    play(env, plan, steps, true, Some(delegating))
}

fn play<P: RawPool>(
    env: &mut PoolEnv<P>,
    plan: Episodes,
    steps: u64,
    check: bool,
    delegating: Option<usize>,
) -> Result<Digests, String> {
    let first = match &plan {
        Episodes::Numbered(c) => c.first(),
        Episodes::Endless { .. } => 0,
    };
    env.start(plan).map_err(|e| e.to_string())?;
    let spec = env.spec().clone();
    let slots = spec.host_slots().max(1);
    let len = spec.action.len();
    let n = env.num_envs();
    let mut rngs = RowRngs((0..env.rows()).map(|_| Rng::seed(0)).collect());
    rngs.restart(env);
    let mut episode_of: Vec<Option<usize>> = vec![None; n];
    let mut digests: Vec<u64> = Vec::new();
    let mut out = Digests::default();
    let begin = |env: &PoolEnv<P>, episode_of: &mut Vec<Option<usize>>, digests: &mut Vec<u64>| {
        for s in env.started().iter().filter(|s| s.row % slots == 0) {
            let e = env.env_of(s.row);
            let k = s.index.saturating_sub(first);
            if digests.len() <= k {
                digests.resize(k + 1, FNV_START);
            }
            episode_of[e] = Some(k);
        }
    };
    begin(env, &mut episode_of, &mut digests);
    for (e, episode) in episode_of.iter().enumerate().take(n) {
        if let Some(k) = *episode {
            digest_env(env.pool(), e, &mut digests[k]);
            if check {
                validate(env.pool(), e).map_err(|m| format!("after reset: {m}"))?;
            }
        }
    }
    let mut actions = vec![0i32; env.rows() * len];
    for _ in 0..steps {
        let live: Vec<usize> = env.live_rows().to_vec();
        if live.is_empty() {
            break;
        }
        let batch = env.batch();
        for &row in &live {
            let a = &mut actions[row * len..(row + 1) * len];
            if delegating == Some(row % slots) {
                a.fill(0);
                a[0] = ACTION_DELEGATE;
            } else {
                sample_legal(&spec.action.nvec, batch.mask_row(row), &mut rngs.0[row], a);
            }
        }
        let stepped: Vec<usize> = live
            .iter()
            .filter(|r| *r % slots == 0)
            .map(|r| r / slots)
            .collect();
        env.step(&actions)
            .map_err(|e| format!("a legal action was refused: {e}"))?;
        out.steps += stepped.len() as u64;
        for &e in &stepped {
            if let Some(k) = episode_of[e] {
                digest_env(env.pool(), e, &mut digests[k]);
            }
            if check {
                validate(env.pool(), e)?;
            }
            if out.bad_taken.is_none() {
                out.bad_taken = bad_bot_action(&spec, env.pool().buffers(), e);
            }
        }
        if let Some(d) = delegating {
            for &row in live.iter().filter(|r| *r % slots == d) {
                let t = env.taken(row);
                let nvec = &spec.action.nvec;
                if let Some((i, &a)) = t
                    .iter()
                    .enumerate()
                    .find(|&(i, &a)| a < 0 || a as u32 >= nvec[i % nvec.len()])
                {
                    return Err(format!(
                        "row {row}: the stand-in reported value {a} at position {i}"
                    ));
                }
            }
        }
        for f in env.finished().iter().filter(|f| f.row % slots == 0) {
            out.ended += 1;
            out.done_env.get_or_insert(f.env);
            episode_of[f.env] = None;
        }
        rngs.restart(env);
        begin(env, &mut episode_of, &mut digests);
    }
    out.by_episode = digests;
    Ok(out)
}
