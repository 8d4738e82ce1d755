//! Built-in bots that play the agent's slot from the bridge's own planes and mask.
//!
//! `scripted` picks the baseline for the map (docs/sc2.md §2.5 "A typical MoveToBeacon
//! script"): MoveToBeacon selects the army and moves to the centroid of the neutral (beacon)
//! pixels; CollectMineralShards selects the two Marines in turn and sends each to the nearest
//! shard that is closer to it than to the other Marine; any other map selects the army and
//! attacks the centroid of the enemy pixels. `random` is uniform over legal functions and
//! coordinates, seeded per episode.

use bot_host_sdk::Rng;

use crate::actions::{ATTACK_SCREEN, FUNCTIONS, MOVE_SCREEN, NO_OP, SELECT_ARMY, SELECT_POINT};
use crate::maps::MiniGame;
use crate::observation::{CH_ENEMY, CH_NEUTRAL, CH_SELECTED, CH_SELF};

/// Bot names, as `describe().bots` lists them (plus `external` for the game's own side).
pub const BOTS: &[&str] = &["scripted", "random", "noop"];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Scripted,
    Random,
    Noop,
}

impl Kind {
    pub fn from_name(name: &str) -> Option<Kind> {
        match name {
            "scripted" => Some(Kind::Scripted),
            "random" => Some(Kind::Random),
            "noop" => Some(Kind::Noop),
            _ => None,
        }
    }
}

/// Per-episode bot state.
#[derive(Debug, Clone)]
pub struct Bot {
    pub kind: Kind,
    rng: Rng,
    turn: u64,
}

/// Centroid of the set pixels of channel `ch`, if any.
fn centroid(planes: &[u8], r: usize, ch: usize) -> Option<(i32, i32)> {
    let plane = &planes[ch * r * r..(ch + 1) * r * r];
    let (mut sx, mut sy, mut n) = (0usize, 0usize, 0usize);
    for (i, _) in plane.iter().enumerate().filter(|(_, v)| **v != 0) {
        sx += i % r;
        sy += i / r;
        n += 1;
    }
    (n > 0).then(|| ((sx / n) as i32, (sy / n) as i32))
}

fn pixels(planes: &[u8], r: usize, ch: usize) -> impl Iterator<Item = (i32, i32)> + '_ {
    planes[ch * r * r..(ch + 1) * r * r]
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0)
        .map(move |(i, _)| ((i % r) as i32, (i / r) as i32))
}

/// The centre of the blob around pixel `p`: the mean of the pixels within two cells of it.
fn blob_centre(pixels: &[(i32, i32)], p: (i32, i32)) -> (i32, i32) {
    let blob = pixels.iter().filter(|&&q| d2(q, p) <= 8);
    let (n, sx, sy) = blob.fold((0, 0, 0), |(n, x, y), q| (n + 1, x + q.0, y + q.1));
    (sx / n.max(1), sy / n.max(1))
}

fn d2(a: (i32, i32), b: (i32, i32)) -> i32 {
    (a.0 - b.0).pow(2) + (a.1 - b.1).pow(2)
}

impl Bot {
    pub fn new(kind: Kind, seed: u64) -> Bot {
        Bot {
            kind,
            rng: Rng::seed(bot_host_sdk::rng::mix_seed(seed ^ 0x5C2_B07)),
            turn: 0,
        }
    }

    /// Choose `out = [function, x, y, x2, y2]` from the planes and the function mask.
    pub fn act(
        &mut self,
        map: Option<MiniGame>,
        planes: &[u8],
        r: usize,
        fmask: &[u8],
        out: &mut [i32],
    ) {
        out.fill(0);
        self.turn += 1;
        match self.kind {
            Kind::Noop => {}
            Kind::Random => {
                let fmask = &fmask[..FUNCTIONS.len()];
                let legal = fmask.iter().filter(|&&m| m != 0).count();
                let k = self.rng.below(legal.max(1));
                if let Some((f, _)) = fmask.iter().enumerate().filter(|(_, m)| **m != 0).nth(k) {
                    out[0] = f as i32;
                }
                for o in &mut out[1..] {
                    *o = self.rng.below(r) as i32;
                }
            }
            Kind::Scripted => match map {
                Some(MiniGame::MoveToBeacon) => {
                    self.go_to(planes, r, fmask, out, CH_NEUTRAL, MOVE_SCREEN);
                }
                Some(MiniGame::CollectMineralShards) => self.shards(planes, r, fmask, out),
                _ => self.go_to(planes, r, fmask, out, CH_ENEMY, ATTACK_SCREEN),
            },
        }
    }

    fn set(out: &mut [i32], f: i32, p: (i32, i32)) {
        out[0] = f;
        out[1] = p.0;
        out[2] = p.1;
        out[3] = p.0;
        out[4] = p.1;
    }

    /// Select the army when nothing is selected, then `func` to the centroid of channel `ch`.
    fn go_to(&self, planes: &[u8], r: usize, fmask: &[u8], out: &mut [i32], ch: usize, func: i32) {
        let selected = centroid(planes, r, CH_SELECTED).is_some();
        if (!selected || fmask[func as usize] == 0) && fmask[SELECT_ARMY as usize] != 0 {
            out[0] = SELECT_ARMY;
        } else if let Some(target) = centroid(planes, r, ch)
            && fmask[func as usize] != 0
        {
            Bot::set(out, func, target);
        } else {
            out[0] = NO_OP;
        }
    }

    /// Two Marines: on odd turns select one (alternating the leftmost and rightmost own
    /// pixel), on even turns send it to its nearest shard not nearer the other Marine.
    fn shards(&self, planes: &[u8], r: usize, fmask: &[u8], out: &mut [i32]) {
        let own: Vec<(i32, i32)> = pixels(planes, r, CH_SELF).collect();
        if own.is_empty() {
            return;
        }
        if self.turn % 2 == 1 {
            let pick = if (self.turn / 2).is_multiple_of(2) {
                own.iter().min_by_key(|p| (p.0, p.1))
            } else {
                own.iter().max_by_key(|p| (p.0, p.1))
            };
            if let Some(&edge) = pick {
                Bot::set(out, SELECT_POINT, blob_centre(&own, edge));
            }
            return;
        }
        let Some(me) = centroid(planes, r, CH_SELECTED) else {
            return;
        };
        if fmask[MOVE_SCREEN as usize] == 0 {
            return;
        }
        let other = own.iter().copied().max_by_key(|&p| d2(p, me)).unwrap_or(me);
        let shards: Vec<(i32, i32)> = pixels(planes, r, CH_NEUTRAL).collect();
        let mine = shards
            .iter()
            .copied()
            .filter(|&s| d2(s, me) <= d2(s, other) || d2(me, other) < 4)
            .min_by_key(|&s| d2(s, me))
            .or_else(|| shards.iter().copied().min_by_key(|&s| d2(s, me)));
        if let Some(t) = mine {
            Bot::set(out, MOVE_SCREEN, blob_centre(&shards, t));
        }
    }
}
