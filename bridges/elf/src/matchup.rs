//! A game with its two seats: who decides for each player and when (docs/games.md §3.5).
//!
//! A host seat decides once per [`Match::step`], at the first of its `frame_skip` ticks;
//! the rule bots (`simple`, `hitandrun`, `rangerush`) decide every `bot_frame_skip` ticks,
//! `random` every `frame_skip` ticks (tick % N == 0, as ELF's `NeedAct`). Within a tick the
//! players decide in game order.

use bot_host_sdk::Rng;
use bot_host_sdk::rng::mix_seed;

use crate::actions::{IDLE, RuleActor, single};
use crate::bots::{self, BotKind};
use crate::game::{Game, NUM_PLAYERS, Outcome, Rules};
use crate::mapgen::{GEN_SIZE, MapSpec};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seat {
    Host,
    Bot(BotKind),
}

#[derive(Debug, Clone, PartialEq)]
pub enum MapSource {
    /// ELF's seeded generation.
    Generated {
        starting_units: bool,
    },
    Fixed(MapSpec),
}

#[derive(Debug, Clone, PartialEq)]
pub struct MatchConfig {
    pub seats: [Seat; NUM_PLAYERS],
    /// Ticks per host decision (and the `random` bot's decision interval).
    pub frame_skip: i32,
    /// Decision interval of the rule bots (`simple`, `hitandrun`, `rangerush`).
    pub bot_frame_skip: i32,
    /// The rule actor sees every enemy unit and knows the enemy base (ELF's partial cheat).
    pub cheat: bool,
    pub rules: Rules,
    pub map: MapSource,
    /// Which actions count as legal (for the host's mask and the `random` bot).
    pub mask: MaskKind,
    /// ELF's training curriculum for the host seats (`MixedAI`); `None` = off.
    pub backup: Option<Backup>,
}

/// ELF's `MixedAI` (`game_MC/mixed_ai.h`): before each game a tick is drawn uniformly from
/// `0..=round(latest_start)`, and a rule-based bot plays the host seats until that tick; the
/// learner then takes over. `latest_start` is multiplied by `decay` after every game, and the
/// first game starts with the learner at once (ELF's threshold starts at 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Backup {
    pub bot: BotKind,
    pub latest_start: f32,
    pub decay: f32,
}

/// How the action mask is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaskKind {
    /// An action is legal when it would give at least one order that `idle` would not.
    Effective,
    /// All nine actions are always legal (ELF has no mask).
    All,
}

impl Default for MatchConfig {
    fn default() -> Self {
        MatchConfig {
            seats: [Seat::Host, Seat::Bot(BotKind::Simple)],
            frame_skip: 50,
            bot_frame_skip: 20,
            cheat: true,
            rules: Rules::default(),
            map: MapSource::Generated {
                starting_units: true,
            },
            mask: MaskKind::Effective,
            backup: None,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Match {
    pub cfg: MatchConfig,
    pub game: Game,
    pub actor: RuleActor,
    rngs: [Rng; NUM_PLAYERS],
    /// The last action each random bot chose (for inspection).
    pub last_random: [Option<usize>; NUM_PLAYERS],
    /// Per seat, what the bot playing it (its own, or a host seat's stand-in) played in the
    /// last [`Match::step_with`], in the host's encoding ([`bots::host_action`]): its first
    /// decision of the step, or [`IDLE`] when it made none in that step.
    pub played: [usize; NUM_PLAYERS],
    /// Per seat: the bot has decided in the current step (its first decision is `played`).
    decided: [bool; NUM_PLAYERS],
    /// The backup's current `latest_start` (decayed after every game) and the games reset.
    latest_start: f32,
    games: u64,
    /// The tick up to which the backup plays the host seats in this game (0: none).
    pub backup_until: i32,
}

impl Match {
    pub fn new(mut cfg: MatchConfig) -> Self {
        cfg.frame_skip = cfg.frame_skip.max(1);
        cfg.bot_frame_skip = cfg.bot_frame_skip.max(1);
        // No cheating means players do not know all either: attacks into the fog drop.
        cfg.rules.know_all = cfg.rules.know_all && cfg.cheat;
        let (w, h) = match &cfg.map {
            MapSource::Generated { .. } => (GEN_SIZE, GEN_SIZE),
            MapSource::Fixed(s) => (s.width, s.height),
        };
        Match {
            game: Game::new(w, h, cfg.rules.clone()),
            actor: RuleActor::default(),
            rngs: [Rng::seed(0), Rng::seed(0)],
            last_random: [None; NUM_PLAYERS],
            played: [IDLE; NUM_PLAYERS],
            decided: [false; NUM_PLAYERS],
            latest_start: cfg.backup.map_or(0.0, |b| b.latest_start),
            games: 0,
            backup_until: 0,
            cfg,
        }
    }

    /// Start a new game from `seed`.
    pub fn reset(&mut self, seed: u64) {
        let mut map_rng = Rng::seed(seed);
        match &self.cfg.map {
            MapSource::Generated { starting_units } => {
                self.game.generate(&mut map_rng, *starting_units)
            }
            MapSource::Fixed(spec) => self.game.setup(spec),
        }
        for (p, r) in self.rngs.iter_mut().enumerate() {
            *r = Rng::seed(mix_seed(seed ^ (0xB07 + p as u64)));
        }
        self.last_random = [None; NUM_PLAYERS];
        self.backup_until = 0;
        if let Some(b) = self.cfg.backup {
            if self.games > 0 {
                self.latest_start *= b.decay;
                let top = (self.latest_start + 0.5) as usize;
                let mut rng = Rng::seed(mix_seed(seed ^ 0xBAC0B));
                self.backup_until = rng.below(top + 1) as i32;
            }
            // The backup plays the host seats until then (see `decide`).
            while self.game.tick < self.backup_until && !self.game.is_over() {
                self.tick();
            }
        }
        self.games += 1;
    }

    /// The bot playing the host seats now: the backup before `backup_until`.
    fn backup_bot(&self) -> Option<BotKind> {
        self.cfg
            .backup
            .filter(|_| self.game.tick < self.backup_until)
            .map(|b| b.bot)
    }

    fn bot_interval(&self, kind: BotKind) -> i32 {
        match kind {
            BotKind::Random => self.cfg.frame_skip,
            _ => self.cfg.bot_frame_skip,
        }
    }

    /// Decisions of one tick: `host_actions[p]` for host seats (None = no decision now);
    /// a host seat with a `stand_ins[p]` bot is played by that bot instead, as if it were
    /// the seat's own.
    fn decide(
        &mut self,
        host_actions: [Option<usize>; NUM_PLAYERS],
        stand_ins: [Option<BotKind>; NUM_PLAYERS],
    ) {
        let cheat = self.cfg.cheat;
        let backup = self.backup_bot();
        for (p, host_action) in host_actions.into_iter().enumerate() {
            // Who decides for seat `p` now: a bot (a host seat's backup decides at the host's
            // interval, as ELF gives it the learner's; its stand-in at the bot's own) or the
            // host's action.
            let bot = match (self.cfg.seats[p], backup, stand_ins[p]) {
                (Seat::Host, Some(b), _) => Some((b, self.cfg.frame_skip)),
                (Seat::Host, None, Some(kind)) => Some((kind, self.bot_interval(kind))),
                (Seat::Host, None, None) => {
                    if let Some(a) = host_action {
                        bots::act(&mut self.game, &mut self.actor, p as u8, cheat, &single(a));
                    }
                    None
                }
                (Seat::Bot(kind), _, _) => Some((kind, self.bot_interval(kind))),
            };
            if let Some((kind, every)) = bot
                && self.game.tick % every == 0
            {
                let played = bots::bot_decide(
                    kind,
                    &mut self.game,
                    &mut self.actor,
                    p as u8,
                    cheat,
                    self.cfg.mask == MaskKind::All,
                    &mut self.rngs[p],
                );
                if kind == BotKind::Random {
                    self.last_random[p] = Some(played);
                }
                if !self.decided[p] {
                    self.decided[p] = true;
                    self.played[p] = played;
                }
            }
        }
    }

    /// The mask of `player`'s nine actions now.
    pub fn mask(&mut self, player: u8, out: &mut [u8]) {
        match self.cfg.mask {
            MaskKind::All => out.fill(1),
            MaskKind::Effective => {
                self.actor.gather_info(&self.game, player, self.cfg.cheat);
                self.actor.effective_mask(&self.game, out);
            }
        }
    }

    /// One tick with bot decisions only.
    pub fn tick(&mut self) {
        self.tick_with([None; NUM_PLAYERS]);
    }

    /// One tick in which the host seats with `Some(action)` decide, in seat order with the
    /// bots (a replay of another engine's choices, for instance).
    pub fn tick_with(&mut self, host_actions: [Option<usize>; NUM_PLAYERS]) {
        if self.game.is_over() {
            return;
        }
        self.decide(host_actions, [None; NUM_PLAYERS]);
        self.game.run_tick();
    }

    /// One environment step: host decisions now, then up to `frame_skip` ticks.
    /// `actions[p]` is read for host seats only. Returns the ticks run.
    pub fn step(&mut self, actions: [usize; NUM_PLAYERS]) -> i32 {
        self.step_with(actions, [None; NUM_PLAYERS])
    }

    /// As [`Match::step`], with the host seats that have a `stand_ins[p]` bot played by it for
    /// this step (their `actions[p]` is not read). Fills [`Match::played`].
    pub fn step_with(
        &mut self,
        actions: [usize; NUM_PLAYERS],
        stand_ins: [Option<BotKind>; NUM_PLAYERS],
    ) -> i32 {
        self.played = [IDLE; NUM_PLAYERS];
        self.decided = [false; NUM_PLAYERS];
        let mut n = 0;
        while n < self.cfg.frame_skip && !self.game.is_over() {
            let mut host = [None; NUM_PLAYERS];
            if n == 0 {
                for p in 0..NUM_PLAYERS {
                    if self.cfg.seats[p] == Seat::Host && stand_ins[p].is_none() {
                        host[p] = Some(actions[p]);
                    }
                }
            }
            self.decide(host, stand_ins);
            self.game.run_tick();
            n += 1;
        }
        n
    }

    /// Play bots against each other to the end; returns the ticks played.
    pub fn play_out(&mut self) -> i32 {
        let start = self.game.tick;
        while !self.game.is_over() {
            self.tick();
        }
        self.game.tick - start
    }
}

/// The results of a series of games, from one bot's side.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    pub wins: u32,
    pub losses: u32,
    pub timeouts: u32,
    pub stalls: u32,
}

impl Tally {
    pub fn games(&self) -> u32 {
        self.wins + self.losses + self.timeouts + self.stalls
    }

    /// Wins over all games (timeouts and stalled games count as not won, as in ELF's stats).
    pub fn rate(&self) -> f64 {
        f64::from(self.wins) / f64::from(self.games().max(1))
    }

    fn add(&mut self, outcome: Outcome, side: usize) {
        match outcome {
            Outcome::Won(p) if p as usize == side => self.wins += 1,
            Outcome::Won(_) => self.losses += 1,
            Outcome::Timeout => self.timeouts += 1,
            Outcome::Stalled => self.stalls += 1,
            Outcome::Running => unreachable!("a series plays every game to its end"),
        }
    }
}

/// The seats of `bot` against `opponent` with `bot` playing player `side`.
pub fn seats(bot: BotKind, opponent: BotKind, side: usize) -> [Seat; NUM_PLAYERS] {
    if side == 0 {
        [Seat::Bot(bot), Seat::Bot(opponent)]
    } else {
        [Seat::Bot(opponent), Seat::Bot(bot)]
    }
}

/// `bot` against `opponent` on seeds `0..games`, sides swapped every other game (`bot` plays
/// player `seed % 2`); `cfg.seats` is ignored. Returns `bot`'s tally.
pub fn series(bot: BotKind, opponent: BotKind, cfg: &MatchConfig, games: u64) -> Tally {
    let mut matches = [0, 1].map(|side| {
        Match::new(MatchConfig {
            seats: seats(bot, opponent, side),
            ..cfg.clone()
        })
    });
    let mut t = Tally::default();
    for seed in 0..games {
        let side = (seed % 2) as usize;
        let m = &mut matches[side];
        m.reset(seed);
        m.play_out();
        t.add(m.game.outcome, side);
    }
    t
}
