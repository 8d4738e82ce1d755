//! Borrowed views of one environment's rows of the host's output buffers.

use crate::Event;

/// The observation planes of all host slots of one env.
#[derive(Debug)]
pub enum Planes<'a> {
    U8(&'a mut [u8]),
    F32(&'a mut [f32]),
}

/// Appends events to one env's slice of the event buffer, counting any that do not fit.
#[derive(Debug)]
pub struct EventSink<'a> {
    pub(crate) buf: &'a mut [Event],
    pub(crate) count: &'a mut u32,
}

impl EventSink<'_> {
    pub fn push(&mut self, event: Event) {
        let i = *self.count as usize;
        if let Some(slot) = self.buf.get_mut(i) {
            *slot = event;
        }
        *self.count = self.count.saturating_add(1);
    }

    /// Events pushed in this call, including any that did not fit.
    pub fn len(&self) -> usize {
        *self.count as usize
    }

    pub fn is_empty(&self) -> bool {
        *self.count == 0
    }

    /// The events that fit.
    pub fn as_slice(&self) -> &[Event] {
        &self.buf[..(*self.count as usize).min(self.buf.len())]
    }
}

/// One env's rows: per host slot observation, mask, reward and cost; per env flags and events;
/// per player slot the action it played (`taken`, steps only).
#[derive(Debug)]
pub struct EnvOut<'a> {
    pub(crate) players: usize,
    pub(crate) action_len: usize,
    /// `players * action_len`; empty during resets.
    pub(crate) taken: &'a mut [i32],
    pub(crate) host_slots: usize,
    pub planes: Planes<'a>,
    pub vector: &'a mut [f32],
    pub mask: &'a mut [u8],
    pub reward: &'a mut [f32],
    pub cost: &'a mut [f32],
    pub terminated: &'a mut u8,
    pub truncated: &'a mut u8,
    pub events: EventSink<'a>,
}

/// One host slot's rows of an [`EnvOut`].
#[derive(Debug)]
pub struct SlotOut<'b> {
    pub planes: Planes<'b>,
    pub vector: &'b mut [f32],
    pub mask: &'b mut [u8],
    pub reward: &'b mut f32,
    pub cost: &'b mut f32,
}

impl EnvOut<'_> {
    pub fn host_slots(&self) -> usize {
        self.host_slots
    }

    /// The rows of host slot `slot` (`0..host_slots`).
    pub fn slot(&mut self, slot: usize) -> SlotOut<'_> {
        let n = self.host_slots;
        let part = |len: usize| (len / n) * slot..(len / n) * (slot + 1);
        let planes = match &mut self.planes {
            Planes::U8(p) => {
                let r = part(p.len());
                Planes::U8(&mut p[r])
            }
            Planes::F32(p) => {
                let r = part(p.len());
                Planes::F32(&mut p[r])
            }
        };
        let v = part(self.vector.len());
        let m = part(self.mask.len());
        SlotOut {
            planes,
            vector: &mut self.vector[v],
            mask: &mut self.mask[m],
            reward: &mut self.reward[slot],
            cost: &mut self.cost[slot],
        }
    }

    /// Where a step reports the action player slot `player` (game order) played this step, in
    /// the host's encoding: a bridge writes it for every slot one of its bots drove (its own
    /// slots, and host slots that delegated to their stand-in). Host rows that sent an action
    /// are filled in by the SDK before the step.
    ///
    /// # Panics
    /// During a reset (nothing is played then), or for a player out of range.
    #[inline]
    pub fn taken(&mut self, player: usize) -> &mut [i32] {
        assert!(
            !self.taken.is_empty(),
            "EnvOut::taken: only a step reports played actions"
        );
        assert!(
            player < self.players,
            "EnvOut::taken: player {player} out of range"
        );
        let a = self.action_len;
        &mut self.taken[player * a..(player + 1) * a]
    }

    #[inline]
    pub fn set_terminated(&mut self, value: bool) {
        *self.terminated = value as u8;
    }

    #[inline]
    pub fn set_truncated(&mut self, value: bool) {
        *self.truncated = value as u8;
    }

    #[inline]
    pub fn is_done(&self) -> bool {
        *self.terminated != 0 || *self.truncated != 0
    }
}
