//! Socket mode (spec §1): we are the TCP server the engine's `ai.socket.SocketAI` connects to,
//! speaking its JSON (language 2) or XML (language 1): the language is detected from what the
//! engine sends (the `utt` body at every reset, then each state body) and every reply is
//! written in the language of the state it answers. A background I/O thread owns the wire and
//! the deadline: it acks the handshake, parses each `getAction` state, hands it to the bridge,
//! and if no reply comes within the budget minus a margin it answers with a safe fallback
//! (one-cycle NONE for every idle unit of ours) and counts it. Bad input is logged and never
//! crashes the server; after a closed connection it accepts the next one.
//!
//! One engine is served at a time: a second engine that connects during a game waits in the
//! listen queue (the kernel completes its TCP handshake; it gets `welcome` once the first
//! connection closes). Every line is read under [`Limits`] (`serve/lines.rs`): an over-long
//! line, or one that trickles in past its deadline, ends that connection (counted in
//! `Stats::dropped`), and a line that is not text is counted and skipped.

mod lines;

pub use lines::{Limits, LineError};

use std::io::{BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use crate::actions::PlayerAction;
use crate::protocol::{Language, json};
use crate::state::GameState;
use crate::units::UnitTypeTable;

/// What the engine side tells the bridge.
#[derive(Debug)]
pub enum FromEngine {
    /// `getAction <player>` with the parsed state; reply with the same `seq`.
    GetAction {
        seq: u64,
        player: i32,
        state: Box<GameState>,
    },
    /// `gameOver <winner>`.
    GameOver(i32),
    /// The connection closed or broke mid-game.
    Disconnected,
}

/// Counters and the log, shared with `info_json`.
#[derive(Debug, Default)]
pub struct Stats {
    pub connections: u64,
    pub games: u64,
    pub get_actions: u64,
    pub replies: u64,
    pub fallbacks: u64,
    pub late_replies: u64,
    pub bad_lines: u64,
    /// Connections ended by the server: a line over the size limit, or past its deadline.
    pub dropped: u64,
    pub log: Vec<String>,
}

impl Stats {
    pub fn log(&mut self, line: String) {
        eprintln!("microrts serve: {line}");
        if self.log.len() >= 200 {
            self.log.remove(0);
        }
        self.log.push(line);
    }
}

/// The bridge's handle on the I/O thread.
#[derive(Debug)]
pub struct Server {
    pub from_engine: Receiver<FromEngine>,
    pub replies: Sender<(u64, String)>,
    pub stats: Arc<Mutex<Stats>>,
}

impl Server {
    /// Bind `host:port` and start the I/O thread.
    pub fn start(
        host: &str,
        port: u16,
        utt: UnitTypeTable,
        margin_ms: u64,
        trace: Option<String>,
    ) -> Result<Server, String> {
        Server::start_with(host, port, utt, margin_ms, trace, Limits::default())
    }

    /// [`Server::start`] with other line limits.
    pub fn start_with(
        host: &str,
        port: u16,
        utt: UnitTypeTable,
        margin_ms: u64,
        trace: Option<String>,
        limits: Limits,
    ) -> Result<Server, String> {
        let listener = TcpListener::bind((host, port))
            .map_err(|e| format!("serve: cannot listen on {host}:{port}: {e}"))?;
        let stats = Arc::new(Mutex::new(Stats::default()));
        let (to_bridge, from_engine) = channel();
        let (replies, from_bridge) = channel();
        let io = Io {
            utt,
            margin_ms,
            limits,
            line_bytes: Vec::new(),
            trace: trace.and_then(|t| match std::fs::File::create(&t) {
                Ok(f) => Some(std::io::BufWriter::new(f)),
                Err(e) => {
                    eprintln!("microrts serve: cannot create trace {t}: {e}");
                    None
                }
            }),
            stats: stats.clone(),
            to_bridge,
            from_bridge,
            seq: 0,
            budget_ms: 100,
            language: Language::Json,
            orders: PlayerAction::default(),
            trace_line: String::new(),
        };
        std::thread::Builder::new()
            .name("microrts-serve".into())
            .spawn(move || io.run(listener))
            .map_err(|e| format!("serve: cannot start the I/O thread: {e}"))?;
        Ok(Server {
            from_engine,
            replies,
            stats,
        })
    }
}

struct Io {
    utt: UnitTypeTable,
    margin_ms: u64,
    limits: Limits,
    /// Reused by the line reader.
    line_bytes: Vec<u8>,
    trace: Option<std::io::BufWriter<std::fs::File>>,
    stats: Arc<Mutex<Stats>>,
    to_bridge: Sender<FromEngine>,
    from_bridge: Receiver<(u64, String)>,
    seq: u64,
    budget_ms: u64,
    /// The language of the current game (JSON until the engine shows otherwise).
    language: Language,
    /// Reused for translating the bridge's replies into XML.
    orders: PlayerAction,
    /// Reused for trace lines of XML states (the trace is always the JSON schema).
    trace_line: String,
}

impl Io {
    fn log(&self, line: String) {
        if let Ok(mut s) = self.stats.lock() {
            s.log(line);
        }
    }

    fn count(&self, f: impl FnOnce(&mut Stats)) {
        if let Ok(mut s) = self.stats.lock() {
            f(&mut s);
        }
    }

    fn run(mut self, listener: TcpListener) {
        loop {
            let stream = match listener.accept() {
                Ok((s, addr)) => {
                    self.log(format!("engine connected from {addr}"));
                    s
                }
                Err(e) => {
                    self.log(format!("accept failed: {e}"));
                    std::thread::sleep(Duration::from_millis(100));
                    continue;
                }
            };
            self.count(|s| s.connections += 1);
            let _ = stream.set_nodelay(true);
            // Reads wake up at least this often, so that a line's deadline is checked even
            // when its bytes stop coming.
            let _ = stream.set_read_timeout(Some(Duration::from_millis(200)));
            match self.connection(stream) {
                Ok(()) => self.log("engine closed the connection".into()),
                Err(e) => self.log(format!("connection ended: {e}")),
            }
            if self.to_bridge.send(FromEngine::Disconnected).is_err() {
                return; // the bridge is gone
            }
        }
    }

    fn connection(&mut self, stream: TcpStream) -> Result<(), String> {
        let mut out = stream.try_clone().map_err(|e| e.to_string())?;
        let mut input = BufReader::new(stream);
        let send = |out: &mut TcpStream, line: &str| -> Result<(), String> {
            out.write_all(line.as_bytes())
                .and_then(|_| out.write_all(b"\n"))
                .and_then(|_| out.flush())
                .map_err(|e| format!("write failed: {e}"))
        };
        send(&mut out, "welcome")?;
        self.language = Language::Json;
        let mut line = String::new();
        let mut body = String::new();
        let mut gs = GameState::empty(1, 1, &self.utt);
        loop {
            match self.read_line(&mut input, &mut line) {
                Ok(()) => {}
                Err(LineError::Closed { partial: 0 }) => return Ok(()),
                Err(e @ LineError::NotText { .. }) => {
                    self.count(|s| s.bad_lines += 1);
                    self.log(format!("{e}; ignored"));
                    continue;
                }
                Err(e) => return Err(e.to_string()),
            }
            let msg = line.trim();
            let mut words = msg.split_whitespace();
            match words.next() {
                Some("budget") => {
                    let t = words.next().and_then(|w| w.parse::<i64>().ok());
                    match t {
                        Some(t) if t > 0 => self.budget_ms = t as u64,
                        _ => self.log(format!(
                            "bad budget line `{msg:.80}`; keeping {} ms",
                            self.budget_ms
                        )),
                    }
                    send(&mut out, "ack")?;
                }
                Some("utt") => {
                    self.read_body(&mut input, &mut body)?;
                    let lang = self.detect(body.trim(), "utt");
                    match lang.utt_version(body.trim()) {
                        Ok(v) if v != self.utt.version => {
                            self.log(format!("engine uses unit type table v{v}"));
                            self.utt = UnitTypeTable::new(v);
                        }
                        Ok(_) => {}
                        Err(e) => {
                            self.count(|s| s.bad_lines += 1);
                            self.log(format!("bad utt body ({}: {e})", lang.name()));
                        }
                    }
                    send(&mut out, "ack")?;
                }
                Some("preGameAnalysis") => {
                    self.read_body(&mut input, &mut body)?;
                    self.detect(body.trim(), "preGameAnalysis");
                    self.count(|s| s.games += 1);
                    send(&mut out, "ack")?;
                }
                Some("getAction") => {
                    self.read_body(&mut input, &mut body)?;
                    self.detect(body.trim(), "getAction");
                    let player = words.next().and_then(|w| w.parse::<i32>().ok());
                    let reply = self.get_action(player, &body, &mut gs);
                    send(&mut out, &reply)?;
                }
                Some("gameOver") => {
                    let w = words
                        .next()
                        .and_then(|w| w.parse::<i32>().ok())
                        .unwrap_or(-1);
                    send(&mut out, "ack")?;
                    if let Some(t) = self.trace.as_mut() {
                        let _ = t.flush();
                    }
                    if self.to_bridge.send(FromEngine::GameOver(w)).is_err() {
                        return Err("the bridge is gone".into());
                    }
                }
                Some(other) => {
                    self.count(|s| s.bad_lines += 1);
                    self.log(format!("unknown engine message `{:.80}` ignored", other));
                }
                None => {}
            }
        }
    }

    /// The language of `body`, which becomes the game's language; a body in neither
    /// language (garbage) leaves the game's language as it is.
    fn detect(&mut self, body: &str, msg: &str) -> Language {
        if let Some(l) = Language::of(body)
            && l != self.language
        {
            self.log(format!(
                "engine speaks {} (seen in its `{msg}` message); replying in {}",
                l.name(),
                l.name()
            ));
            self.language = l;
        }
        self.language
    }

    /// One line under the limits; a connection the limits end is counted as dropped.
    fn read_line(
        &mut self,
        input: &mut BufReader<TcpStream>,
        line: &mut String,
    ) -> Result<(), LineError> {
        let r = lines::read_line(input, line, &mut self.line_bytes, self.limits);
        if matches!(
            r,
            Err(LineError::TooLong { .. } | LineError::TooSlow { .. })
        ) {
            self.count(|s| s.dropped += 1);
        }
        r
    }

    /// The body line of a message. A body that is not text is logged and read as empty, so
    /// the message's own handling answers it (and counts it) as a bad body.
    fn read_body(
        &mut self,
        input: &mut BufReader<TcpStream>,
        body: &mut String,
    ) -> Result<(), String> {
        match self.read_line(input, body) {
            Ok(()) => Ok(()),
            Err(LineError::Closed { .. }) => {
                Err("connection closed in the middle of a message".into())
            }
            Err(e @ LineError::NotText { .. }) => {
                self.log(format!("message body: {e}"));
                body.clear();
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    }

    /// Parse, hand to the bridge, and wait for its reply until the deadline.
    fn get_action(&mut self, player: Option<i32>, body: &str, gs: &mut GameState) -> String {
        self.count(|s| s.get_actions += 1);
        let lang = self.language;
        let Some(player) = player.filter(|p| (0..2).contains(p)) else {
            self.count(|s| s.bad_lines += 1);
            self.log(format!(
                "getAction without a valid player id; replying {}",
                lang.empty_reply()
            ));
            return lang.empty_reply().into();
        };
        if let Err(e) = lang.read_state(body.trim(), &self.utt, gs) {
            self.count(|s| s.bad_lines += 1);
            self.log(format!(
                "bad getAction state ({}: {e}); replying {}",
                lang.name(),
                lang.empty_reply()
            ));
            return lang.empty_reply().into();
        }
        if let Some(t) = self.trace.as_mut() {
            let line = match lang {
                Language::Json => body.trim(),
                Language::Xml => {
                    self.trace_line.clear();
                    json::write_state(gs, &mut self.trace_line);
                    &self.trace_line
                }
            };
            let _ = t.write_all(line.as_bytes());
            let _ = t.write_all(b"\n");
        }
        self.seq += 1;
        let seq = self.seq;
        let start = std::time::Instant::now();
        let msg = FromEngine::GetAction {
            seq,
            player,
            state: Box::new(gs.clone()),
        };
        if self.to_bridge.send(msg).is_err() {
            return self.fallback(gs, player);
        }
        let deadline = Duration::from_millis(self.budget_ms.saturating_sub(self.margin_ms).max(5));
        loop {
            let left = deadline.saturating_sub(start.elapsed());
            match self.from_bridge.recv_timeout(left) {
                Ok((s, reply)) if s == seq => return self.in_language(reply, gs, player),
                Ok(_) => self.count(|st| st.late_replies += 1),
                Err(RecvTimeoutError::Timeout) | Err(RecvTimeoutError::Disconnected) => {
                    self.count(|st| st.fallbacks += 1);
                    self.log(format!(
                        "no reply within {} ms at cycle {}; sent the fallback",
                        deadline.as_millis(),
                        gs.time
                    ));
                    return self.fallback(gs, player);
                }
            }
        }
    }

    /// The bridge writes its replies in JSON; in an XML game they are rewritten in XML.
    fn in_language(&mut self, reply: String, gs: &GameState, player: i32) -> String {
        if self.language == Language::Json {
            self.count(|st| st.replies += 1);
            return reply;
        }
        match json::read_reply(&reply, &gs.utt, &mut self.orders) {
            Ok(()) => {
                self.count(|st| st.replies += 1);
                let mut s = String::with_capacity(96 * self.orders.orders.len() + 32);
                self.language.write_reply(&gs.utt, &self.orders, &mut s);
                s
            }
            Err(e) => {
                self.count(|st| st.fallbacks += 1);
                self.log(format!(
                    "the bridge's reply at cycle {} is unreadable ({e}); sent the fallback",
                    gs.time
                ));
                self.fallback(gs, player)
            }
        }
    }

    fn fallback(&self, gs: &GameState, player: i32) -> String {
        let mut pa = PlayerAction::default();
        gs.fill_with_nones(&mut pa, player, 1);
        let mut s = String::new();
        self.language.write_reply(&gs.utt, &pa, &mut s);
        s
    }
}
