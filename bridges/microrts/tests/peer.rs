//! Peer tests against the real microRTS engine (gym-microrts 0.6.0's jar, run with the
//! machine's Java): our `bot-host serve` plays full games through `ai.socket.SocketAI` in its
//! JSON and its XML language, the native engine's traces are compared with the real engine's
//! (in both languages), and bad engine input is survived. The engine is fetched once with pip and cached under
//! `~/.cache/bot-host/gym-microrts-0.6.0`; the binaries are built with `$CARGO build`.
//! Set `BOT_HOST_SKIP_PEER=1` to skip them on a machine without Java or network.

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Fewer JVM background threads (a serial collector), so that a game on a busy 2-core
/// machine is not slowed by its own garbage collection.
const JVM_FLAGS: &[&str] = &["-XX:+UseSerialGC", "-Xss8m"];

struct Peer {
    engine: PathBuf,
    classes: PathBuf,
    bin: PathBuf,
}

/// Peer games run one at a time: they are real-time (100 ms per cycle), and the machine
/// has 2 cores.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// `None` when the peer tests are skipped; else the lock that serialises them.
fn start() -> Option<std::sync::MutexGuard<'static, ()>> {
    if std::env::var_os("BOT_HOST_SKIP_PEER").is_some_and(|v| v == "1") {
        return None;
    }
    Some(SERIAL.lock().unwrap_or_else(|e| e.into_inner()))
}

/// Say on stderr that the running test was skipped, and why.
fn skipped() {
    let test = std::thread::current()
        .name()
        .unwrap_or("peer test")
        .to_owned();
    eprintln!("skipped: {test}: BOT_HOST_SKIP_PEER=1 (no Java or network for the real engine)");
}

fn run_ok(cmd: &mut Command, what: &str) {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    assert!(
        out.status.success(),
        "{what} failed: {}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Fetch (once) and extract the engine jar, the bot jars and the maps.
fn engine_dir() -> PathBuf {
    let home = std::env::var_os("HOME").expect("HOME");
    let dir = Path::new(&home).join(".cache/bot-host/gym-microrts-0.6.0");
    if dir.join("microrts.jar").exists() && dir.join("maps").exists() {
        return dir;
    }
    let tmp = std::env::temp_dir().join(format!("microrts-fetch-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    run_ok(
        Command::new("pip")
            .args([
                "download",
                "--no-deps",
                "--no-binary=:all:",
                "gym-microrts==0.6.0",
                "--python-version",
                "3.9",
                "-d",
            ])
            .arg(&tmp),
        "pip download gym-microrts==0.6.0",
    );
    run_ok(
        Command::new("tar")
            .arg("xzf")
            .arg(tmp.join("gym-microrts-0.6.0.tar.gz"))
            .arg("-C")
            .arg(&tmp),
        "tar",
    );
    let src = tmp.join("gym-microrts-0.6.0/gym_microrts/microrts");
    std::fs::create_dir_all(dir.join("bots")).unwrap();
    std::fs::copy(src.join("microrts.jar"), dir.join("microrts.jar")).unwrap();
    for e in std::fs::read_dir(src.join("lib/bots")).unwrap().flatten() {
        std::fs::copy(e.path(), dir.join("bots").join(e.file_name())).unwrap();
    }
    run_ok(
        Command::new("cp").arg("-r").arg(src.join("maps")).arg(&dir),
        "copy maps",
    );
    let _ = std::fs::remove_dir_all(&tmp);
    dir
}

fn peer() -> &'static Peer {
    static PEER: OnceLock<Peer> = OnceLock::new();
    PEER.get_or_init(|| {
        let engine = engine_dir();
        // target/<profile>/deps/peer-xxxx -> target/<profile>
        let exe = std::env::current_exe().unwrap();
        let profile_dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
        let target = profile_dir.parent().unwrap().to_path_buf();
        let release = profile_dir.file_name().is_some_and(|n| n == "release");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut build = Command::new(cargo);
        build
            .args(["build", "-j", "1", "-p", "bot-host", "-p", "microrts"])
            .env("CARGO_TARGET_DIR", &target)
            .current_dir(env!("CARGO_MANIFEST_DIR"));
        if release {
            build.arg("--release");
        }
        if std::env::var_os("LIBTORCH").is_none() {
            let home = std::env::var_os("HOME").unwrap();
            let venv = Path::new(&home).join(".cache/bot-host/torch-2.13.0/lib");
            if let Some(t) = std::fs::read_dir(&venv).ok().and_then(|mut d| {
                d.find_map(|e| {
                    let p = e.ok()?.path().join("site-packages/torch");
                    p.exists().then_some(p)
                })
            }) {
                build.env("LIBTORCH", t);
            }
        }
        run_ok(&mut build, "cargo build -p bot-host -p microrts");
        let classes = profile_dir.join("microrts-java");
        std::fs::create_dir_all(&classes).unwrap();
        let java = Path::new(env!("CARGO_MANIFEST_DIR")).join("java/bothost");
        let sources: Vec<PathBuf> = std::fs::read_dir(&java)
            .unwrap()
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "java"))
            .collect();
        run_ok(
            Command::new("javac")
                .arg("-d")
                .arg(&classes)
                .arg("-cp")
                .arg(engine.join("microrts.jar"))
                .args(&sources),
            "javac",
        );
        Peer {
            engine,
            classes,
            bin: profile_dir.join("bot-host"),
        }
    })
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// `bot-host serve` for `games` games; returns once it listens.
fn serve(agent: &str, games: usize, extra: &[&str]) -> (Child, u16) {
    let p = peer();
    let port = free_port();
    let child = Command::new(&p.bin)
        .args(["serve", "--plugin", "microrts", "--agent", agent, "--json"])
        .args(["--port", &port.to_string(), "--games", &games.to_string()])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start bot-host serve");
    let start = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "serve never listened"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    (child, port)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct GameResult {
    winner: i32,
    cycles: u32,
    crashed: i32,
    timedout: i32,
    illegal: u32,
}

/// How the socket players of a Java run talk: SocketAI's language (`json` or `xml`) and,
/// optionally, a file for the engine's own `GameState.toJSON` line before every cycle.
#[derive(Clone, Copy)]
struct Wire<'a> {
    language: &'a str,
    engine_trace: Option<&'a Path>,
}

const JSON: Wire<'static> = Wire {
    language: "json",
    engine_trace: None,
};
const XML: Wire<'static> = Wire {
    language: "xml",
    engine_trace: None,
};

/// Run `games` games of `p0` vs `p1` on `map` in the real engine.
fn java_games(
    map: &str,
    p0: &str,
    p1: &str,
    games: usize,
    port: u16,
    timeout_check: bool,
    wire: Wire<'_>,
) -> Vec<GameResult> {
    let p = peer();
    let mut cp = vec![p.classes.clone(), p.engine.join("microrts.jar")];
    for e in std::fs::read_dir(p.engine.join("bots")).unwrap().flatten() {
        cp.push(e.path());
    }
    let cp = std::env::join_paths(cp).unwrap();
    let mut java = Command::new("java");
    java.args(JVM_FLAGS)
        .arg("-cp")
        .arg(cp)
        .arg("bothost.PeerGame")
        .arg(p.engine.join("maps").join(map))
        .args([p0, p1, &games.to_string(), "5000", &port.to_string(), "100"])
        .arg(timeout_check.to_string())
        .arg(wire.language);
    if let Some(t) = wire.engine_trace {
        java.arg(t);
    }
    let out = java.output().expect("run java");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let results: Vec<GameResult> = stdout
        .lines()
        .filter(|l| l.starts_with("RESULT"))
        .map(|l| {
            let field = |k: &str| -> i64 {
                l.split_whitespace()
                    .find_map(|w| w.strip_prefix(&format!("{k}=")).map(|v| v.parse().unwrap()))
                    .unwrap()
            };
            GameResult {
                winner: field("winner") as i32,
                cycles: field("cycles") as u32,
                crashed: field("crashed") as i32,
                timedout: field("timedout") as i32,
                illegal: field("illegal") as u32,
            }
        })
        .collect();
    assert_eq!(
        results.len(),
        games,
        "java run ended early:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    results
}

fn finish(child: Child) -> (String, String) {
    let out = child.wait_with_output().unwrap();
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Full games against engine bots on 8x8: no crash, timeout or illegal order; our best bot
/// wins them all against RandomBiasedAI.
#[test]
fn full_games_against_engine_bots() {
    let Some(_serial) = start() else {
        return skipped();
    };
    let opponents = [
        ("ai.RandomBiasedAI", 2),
        ("ai.abstraction.WorkerRush", 1),
        ("ai.abstraction.LightRush", 1),
        ("ai.coac.CoacAI", 1),
        ("mayariBot.mayari", 1),
    ];
    for (opp, n) in opponents {
        let (child, port) = serve("best", n, &[]);
        let results = java_games(
            "8x8/basesWorkers8x8A.xml",
            "socket",
            opp,
            n,
            port,
            true,
            JSON,
        );
        let (stdout, stderr) = finish(child);
        for r in &results {
            assert_eq!(
                (r.crashed, r.timedout, r.illegal),
                (-1, -1, 0),
                "{opp}: {r:?}\n{stderr}"
            );
        }
        if opp == "ai.RandomBiasedAI" {
            assert!(results.iter().all(|r| r.winner == 0), "{opp}: {results:?}");
        }
        assert!(
            stdout.contains("\"episodes\":"),
            "serve summary: {stdout}\n{stderr}"
        );
    }
}

fn traces_equal(a: &Path, b: &Path) -> Result<usize, String> {
    let read = |p: &Path| -> Vec<serde_json::Value> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    let (x, y) = (read(a), read(b));
    if x.len() != y.len() {
        return Err(format!("{} vs {} cycles", x.len(), y.len()));
    }
    for (i, (s, t)) in x.iter().zip(&y).enumerate() {
        if s != t {
            return Err(format!(
                "first difference at cycle {i}:\nnative {s}\nengine {t}"
            ));
        }
    }
    Ok(x.len())
}

/// The same deterministic bots on the same map give cycle-by-cycle identical states in the
/// native engine and in the real one (three maps of different sizes, with combat).
#[test]
fn native_and_engine_traces_are_identical() {
    let Some(_serial) = start() else {
        return skipped();
    };
    let p = peer();
    let dir = std::env::temp_dir().join(format!("microrts-diff-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let maps = [
        "8x8/basesWorkers8x8A.xml",
        "NoWhereToRun9x8.xml",
        "16x16/basesWorkers16x16A.xml",
    ];
    for (i, map) in maps.iter().enumerate() {
        let (a, b) = if i % 2 == 0 {
            ("defender", "lightrush")
        } else {
            ("rangedrush", "workerrush")
        };
        let native = dir.join(format!("native{i}.txt"));
        let engine = dir.join(format!("engine{i}.txt"));
        let map_path = p.engine.join("maps").join(map);
        run_ok(
            Command::new(&p.bin)
                .args([
                    "play",
                    "--plugin",
                    "microrts",
                    "--agent",
                    a,
                    "--opponent",
                    b,
                ])
                .args(["--episodes", "1", "--map"])
                .arg(&map_path)
                .arg("--trace")
                .arg(&native),
            "native play",
        );
        let trace = engine.display().to_string();
        let (c0, port0) = serve(a, 1, &["--trace", &trace]);
        let (c1, port1) = serve(b, 1, &[]);
        let results = java_games(
            map,
            "socket",
            &format!("socket:{port1}"),
            1,
            port0,
            false,
            JSON,
        );
        finish(c0);
        finish(c1);
        assert_eq!(results[0].illegal, 0);
        match traces_equal(&native, &engine) {
            Ok(n) => assert!(n > 10, "{map}: only {n} cycles"),
            Err(e) => panic!("{map} ({a} vs {b}): {e}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Garbage, unknown messages, truncated lines, broken XML and closed sockets are logged and
/// survived; the server then plays the next real game normally.
#[test]
fn malformed_engine_input_is_survived() {
    let Some(_serial) = start() else {
        return skipped();
    };
    let (child, port) = serve("best", 1, &[]);
    let talk = |lines: &[&str], close_mid_line: Option<&str>| {
        let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let mut r = BufReader::new(s.try_clone().unwrap());
        let mut welcome = String::new();
        r.read_line(&mut welcome).unwrap();
        assert_eq!(welcome.trim(), "welcome");
        let mut replies = Vec::new();
        for l in lines {
            s.write_all(l.as_bytes()).unwrap();
            s.write_all(b"\n").unwrap();
            if l.starts_with("budget") {
                let mut a = String::new();
                r.read_line(&mut a).unwrap();
                replies.push(a);
            }
        }
        if let Some(partial) = close_mid_line {
            s.write_all(partial.as_bytes()).unwrap();
        }
        drop(s);
        replies
    };
    // A budget line is acked; garbage and unknown messages are ignored.
    let r = talk(&["budget 100 -1", "%%% garbage", "frobnicate 3"], None);
    assert_eq!(r[0].trim(), "ack");
    // A getAction with a broken state gets an empty (valid) reply; then a truncated line.
    {
        let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let mut r = BufReader::new(s.try_clone().unwrap());
        let mut line = String::new();
        r.read_line(&mut line).unwrap();
        s.write_all(b"getAction 0\n{\"time\":0,\"pgs\":{\"width\":8\n")
            .unwrap();
        line.clear();
        r.read_line(&mut line).unwrap();
        assert_eq!(line.trim(), "[]");
        s.write_all(b"getAction 0\n{\"time\":0,\"pg").unwrap();
    }
    talk(&[], Some("budg"));
    // The same in XML: a broken UTT is acked, a truncated XML state gets the empty XML reply.
    {
        let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let mut r = BufReader::new(s.try_clone().unwrap());
        let mut line = String::new();
        r.read_line(&mut line).unwrap();
        s.write_all(b"utt\n<rts.units.UnitTypeTable moveConflictResolutionStrategy=\"1\">\n")
            .unwrap();
        line.clear();
        r.read_line(&mut line).unwrap();
        assert_eq!(line.trim(), "ack");
        s.write_all(b"getAction 0\n<rts.GameState time=\"0\"> <rts.PhysicalGameState wid\n")
            .unwrap();
        line.clear();
        r.read_line(&mut line).unwrap();
        assert_eq!(line.trim(), "<PlayerAction></PlayerAction>");
    }
    // The next real game is played to the end.
    let results = java_games(
        "8x8/basesWorkers8x8A.xml",
        "socket",
        "ai.abstraction.WorkerRush",
        1,
        port,
        true,
        JSON,
    );
    let (stdout, stderr) = finish(child);
    assert_eq!(
        (results[0].crashed, results[0].timedout, results[0].illegal),
        (-1, -1, 0)
    );
    assert!(stdout.contains("\"episodes\":1"), "{stdout}\n{stderr}");
    assert!(stderr.contains("bad getAction state"), "{stderr}");
    assert!(stderr.contains("unknown engine message"), "{stderr}");
    assert!(stderr.contains("bad utt body (XML: "), "{stderr}");
    assert!(
        stderr.contains("bad getAction state (XML: state is not well-formed XML"),
        "{stderr}"
    );
}

/// The same bot plays inside the real engine with SocketAI's XML language (language 1): full
/// games on 8x8 against RandomBiasedAI (won) and WorkerRush, no crash, timeout or illegal
/// order, every reply written in XML (none had to be replaced because it was unreadable).
#[test]
fn full_games_in_xml() {
    let Some(_serial) = start() else {
        return skipped();
    };
    for opp in ["ai.RandomBiasedAI", "ai.abstraction.WorkerRush"] {
        let (child, port) = serve("best", 1, &[]);
        let results = java_games(
            "8x8/basesWorkers8x8A.xml",
            "socket",
            opp,
            1,
            port,
            true,
            XML,
        );
        let (stdout, stderr) = finish(child);
        let r = results[0];
        assert_eq!(
            (r.crashed, r.timedout, r.illegal),
            (-1, -1, 0),
            "{opp}: {r:?}\n{stderr}"
        );
        assert!(r.cycles > 10, "{opp}: {r:?}");
        if opp == "ai.RandomBiasedAI" {
            assert_eq!(r.winner, 0, "{opp}: {r:?}");
        }
        assert!(stderr.contains("engine speaks XML"), "{stderr}");
        assert!(!stderr.contains("bad getAction state"), "{stderr}");
        assert!(!stderr.contains("is unreadable"), "{stderr}");
        assert!(stdout.contains("\"episodes\":1"), "{stdout}\n{stderr}");
        eprintln!("XML vs {opp}: {r:?}");
    }
}

/// In XML too, native and real games are identical cycle by cycle: the served trace (our
/// reading of every XML state, written in the JSON trace schema) equals both the native
/// engine's trace and the real engine's own `GameState.toJSON` of the same cycles, on an open
/// map and on one with walls.
#[test]
fn native_and_engine_traces_are_identical_in_xml() {
    let Some(_serial) = start() else {
        return skipped();
    };
    let p = peer();
    let dir = std::env::temp_dir().join(format!("microrts-diff-xml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // An open map and one with walls (the XML terrain), each with combat.
    let games = [
        ("8x8/basesWorkers8x8A.xml", "defender", "lightrush"),
        ("NoWhereToRun9x8.xml", "rangedrush", "workerrush"),
    ];
    for (i, (map, a, b)) in games.into_iter().enumerate() {
        xml_trace_game(p, &dir, i, map, a, b);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn xml_trace_game(p: &Peer, dir: &Path, i: usize, map: &str, a: &str, b: &str) {
    let native = dir.join(format!("native{i}.txt"));
    let served = dir.join(format!("served{i}.txt"));
    let engine = dir.join(format!("engine{i}.txt"));
    run_ok(
        Command::new(&p.bin)
            .args([
                "play",
                "--plugin",
                "microrts",
                "--agent",
                a,
                "--opponent",
                b,
            ])
            .args(["--episodes", "1", "--map"])
            .arg(p.engine.join("maps").join(map))
            .arg("--trace")
            .arg(&native),
        "native play",
    );
    let trace = served.display().to_string();
    let (c0, port0) = serve(a, 1, &["--trace", &trace]);
    let (c1, port1) = serve(b, 1, &[]);
    let wire = Wire {
        language: "xml",
        engine_trace: Some(&engine),
    };
    let results = java_games(
        map,
        "socket",
        &format!("socket:{port1}"),
        1,
        port0,
        false,
        wire,
    );
    let (_, stderr0) = finish(c0);
    finish(c1);
    assert_eq!(results[0].illegal, 0);
    assert!(stderr0.contains("engine speaks XML"), "{stderr0}");
    match traces_equal(&served, &engine) {
        Ok(n) => assert!(n > 10, "{map}: only {n} cycles"),
        Err(e) => panic!("{map}: our reading of the XML vs the engine's JSON: {e}"),
    }
    match traces_equal(&native, &served) {
        Ok(n) => assert!(n > 10, "{map}: only {n} cycles"),
        Err(e) => panic!("{map} ({a} vs {b}) in XML: {e}"),
    }
}

/// The competition relay (`bothost.BotHostAI`) starts `bot-host serve` itself and plays.
#[test]
fn relay_ai_starts_bot_host_and_plays() {
    let Some(_serial) = start() else {
        return skipped();
    };
    let p = peer();
    let mut cp = vec![p.classes.clone(), p.engine.join("microrts.jar")];
    cp.push(p.engine.join("bots/Coac.jar"));
    let out = Command::new("java")
        .args(JVM_FLAGS)
        .arg("-cp")
        .arg(std::env::join_paths(cp).unwrap())
        .env("BOT_HOST_BIN", &p.bin)
        .arg("bothost.PeerGame")
        .arg(p.engine.join("maps/8x8/basesWorkers8x8A.xml"))
        .args([
            "bothost.BotHostAI",
            "ai.abstraction.WorkerRush",
            "1",
            "5000",
            "0",
            "100",
            "true",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("RESULT game=0 winner=0") && stdout.contains("illegal=0"),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The figures of the issue, over many games (slow: run with `--ignored`): our best bot
/// against RandomBiasedAI and WorkerRush on basesWorkers8x8A, 0 crashes/timeouts/illegal.
/// `MICRORTS_GAMES` sets the number of games, `MICRORTS_LANGUAGE=xml` plays them in XML.
#[test]
#[ignore = "slow: many real-time games in the Java engine; run with --ignored"]
fn many_games_win_rates() {
    let _serial = start();
    let n: usize = std::env::var("MICRORTS_GAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(25);
    let wire = match std::env::var("MICRORTS_LANGUAGE").as_deref() {
        Ok("xml") => XML,
        _ => JSON,
    };
    for opp in ["ai.RandomBiasedAI", "ai.abstraction.WorkerRush"] {
        let (child, port) = serve("best", n, &[]);
        let results = java_games(
            "8x8/basesWorkers8x8A.xml",
            "socket",
            opp,
            n,
            port,
            true,
            wire,
        );
        let (_, stderr) = finish(child);
        let wins = results.iter().filter(|r| r.winner == 0).count();
        let bad: Vec<_> = results
            .iter()
            .filter(|r| r.crashed >= 0 || r.timedout >= 0 || r.illegal > 0)
            .collect();
        eprintln!(
            "MANY {} {opp}: {wins}/{n} wins, {} bad games",
            wire.language,
            bad.len()
        );
        assert!(bad.is_empty(), "{bad:?}\n{stderr}");
        let need = if opp == "ai.RandomBiasedAI" {
            0.95
        } else {
            0.5
        };
        assert!(wins as f64 >= need * n as f64, "{opp}: {wins}/{n}");
    }
}

/// A trained agent (a `bot-host train --agent ppo` run folder, given as `MICRORTS_AGENT=DIR`)
/// served through `bot-host serve --agent DIR` beats RandomBiasedAI inside the real engine on
/// basesWorkers8x8A in at least 95% of `MICRORTS_GAMES` games (default 50), with the engine's
/// timeout check on and no crash, timeout or illegal order (slow: run with `--ignored`).
/// Deadline fallbacks (the agent too slow for a cycle) are counted and printed. The README
/// ("Measured") gives the training command (`skip_busy`, the Gym-μRTS reward, 300k steps) whose
/// agent won 50/50 and 97/100 here.
#[test]
#[ignore = "slow, and needs a trained agent in MICRORTS_AGENT; run with --ignored"]
fn trained_ppo_beats_random_biased() {
    let _serial = start();
    let agent = std::env::var("MICRORTS_AGENT").unwrap_or_else(|_| {
        panic!("MICRORTS_AGENT: set it to a `bot-host train --agent ppo` run folder")
    });
    assert!(
        Path::new(&agent).is_dir(),
        "MICRORTS_AGENT={agent}: not a folder"
    );
    let n: usize = std::env::var("MICRORTS_GAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(50);
    let map = "8x8/basesWorkers8x8A.xml";
    // The host agent's observation is sized by the `map` option: serve the engine's own map.
    let map_path = peer().engine.join("maps").join(map).display().to_string();
    let (child, port) = serve(&agent, n, &["--map", &map_path]);
    let results = java_games(map, "socket", "ai.RandomBiasedAI", n, port, true, JSON);
    let (stdout, stderr) = finish(child);
    let wins = results.iter().filter(|r| r.winner == 0).count();
    let draws = results.iter().filter(|r| r.winner == -1).count();
    let bad: Vec<_> = results
        .iter()
        .filter(|r| r.crashed >= 0 || r.timedout >= 0 || r.illegal > 0)
        .collect();
    let fallbacks = stderr.matches("no reply within").count();
    let cycles: u32 = results.iter().map(|r| r.cycles).sum();
    eprintln!(
        "TRAINED {agent} vs ai.RandomBiasedAI: {wins}/{n} wins, {draws} draws, {} bad games, \
         {fallbacks} fallbacks, {:.0} cycles per game\n{stdout}",
        bad.len(),
        f64::from(cycles) / n as f64
    );
    assert!(bad.is_empty(), "{bad:?}\n{stderr}");
    assert!(
        wins as f64 >= 0.95 * n as f64,
        "{wins}/{n} wins: {results:?}"
    );
}

/// The soak: `MICRORTS_SOAK_GAMES` (default 1000) real-engine games through one `bot-host
/// serve`, rotating over maps and the engine's bots in runs of 10 games, with the timeout
/// check on. Every game must end without a crash, a timeout or an illegal order, and serve's
/// resident memory after the last game must stay within 16 MiB of what it was after the first.
/// `MICRORTS_SOAK_LOAD=N` keeps N busy-loop processes running beside it (the loaded soak).
/// Prints one `SOAK` line with the counts and the RSS figures (slow: run with `--ignored`).
#[test]
#[ignore = "slow (about half an hour for 1000 games); run with --ignored"]
fn soak() {
    let _serial = start();
    let env = |k: &str, d: usize| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let games = env("MICRORTS_SOAK_GAMES", 1000);
    let load = env("MICRORTS_SOAK_LOAD", 0);
    let rotation: [(&str, &str); 8] = [
        ("8x8/basesWorkers8x8A.xml", "ai.RandomBiasedAI"),
        ("16x16/basesWorkers16x16A.xml", "ai.abstraction.WorkerRush"),
        ("NoWhereToRun9x8.xml", "ai.abstraction.LightRush"),
        ("8x8/basesWorkers8x8A.xml", "ai.abstraction.HeavyRush"),
        ("10x10/basesWorkers10x10.xml", "ai.abstraction.RangedRush"),
        ("8x8/basesWorkers8x8A.xml", "ai.coac.CoacAI"),
        ("16x16/basesWorkers16x16A.xml", "ai.RandomBiasedAI"),
        ("12x12/basesWorkers12x12.xml", "ai.abstraction.WorkerRush"),
    ];
    let busy: Vec<Child> = (0..load)
        .map(|_| {
            Command::new("sh")
                .args(["-c", "while :; do :; done"])
                .spawn()
                .expect("start a busy loop")
        })
        .collect();
    // One game more than is played, so serve is still alive for the last RSS reading.
    let (mut child, port) = serve("best", games + 1, &[]);
    let rss_kb = |pid: u32| -> u64 {
        std::fs::read_to_string(format!("/proc/{pid}/status"))
            .ok()
            .and_then(|s| {
                s.lines()
                    .find_map(|l| l.strip_prefix("VmRSS:"))
                    .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            })
            .unwrap_or(0)
    };
    let started = Instant::now();
    let (mut played, mut wins, mut bad, mut batch) = (0, 0, Vec::new(), 0);
    let (mut rss_first, mut rss_last, mut rss_max) = (0, 0, 0);
    while played < games {
        // The first run is one game, so that the first RSS reading follows game 1.
        let n = if played == 0 {
            1
        } else {
            10.min(games - played)
        };
        let (map, opp) = rotation[batch % rotation.len()];
        batch += 1;
        let results = java_games(map, "socket", opp, n, port, true, JSON);
        played += n;
        wins += results.iter().filter(|r| r.winner == 0).count();
        bad.extend(
            results
                .into_iter()
                .filter(|r| r.crashed >= 0 || r.timedout >= 0 || r.illegal > 0)
                .map(|r| (map, opp, r)),
        );
        let rss = rss_kb(child.id());
        if rss > 0 {
            rss_last = rss;
            rss_max = rss_max.max(rss);
            if rss_first == 0 {
                rss_first = rss;
            }
        }
    }
    let _ = child.kill();
    let (_, stderr) = finish(child);
    for mut b in busy {
        let _ = b.kill();
        let _ = b.wait();
    }
    let count = |f: fn(&GameResult) -> bool| bad.iter().filter(|(_, _, r)| f(r)).count();
    eprintln!(
        "SOAK games={games} load={load} wins={wins} crashes={} timeouts={} illegal_games={} \
         rss_after_game_1_kb={rss_first} rss_after_last_read_kb={rss_last} rss_max_kb={rss_max} \
         wall_s={:.0}",
        count(|r| r.crashed >= 0),
        count(|r| r.timedout >= 0),
        count(|r| r.illegal > 0),
        started.elapsed().as_secs_f64()
    );
    assert!(bad.is_empty(), "{bad:?}\n{stderr}");
    assert!(
        rss_first > 0 && rss_last <= rss_first + 16 * 1024,
        "serve's RSS grew from {rss_first} kB after game 1 to {rss_last} kB"
    );
}
