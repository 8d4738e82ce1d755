//! The socket server against hostile and broken peers (no Java): an over-long line, a client
//! that sends a byte at a time, binary garbage, and a second engine that connects during a
//! game. Each ends at most its own connection, is counted, and the next engine is served.

use std::io::{BufRead, BufReader, ErrorKind, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::time::{Duration, Instant};

use microrts::serve::{FromEngine, Limits, Server};
use microrts::units::UnitTypeTable;

const STATE: &str = r#"{"time":3,"pgs":{"width":4,"height":4,"terrain":"0000000000000000","players":[{"ID":0, "resources":5},{"ID":1, "resources":5}],"units":[{"type":"Base", "ID":1, "player":0, "x":0, "y":0, "resources":0, "hitpoints":10},{"type":"Worker", "ID":2, "player":0, "x":1, "y":0, "resources":0, "hitpoints":1}]},"actions":[]}"#;

fn port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn start(limits: Limits) -> (Server, u16) {
    let p = port();
    let server =
        Server::start_with("127.0.0.1", p, UnitTypeTable::new(2), 15, None, limits).unwrap();
    (server, p)
}

fn limits(max_line: usize, deadline_ms: u64) -> Limits {
    Limits {
        max_line,
        line_deadline: Duration::from_millis(deadline_ms),
    }
}

fn connect(p: u16) -> (TcpStream, BufReader<TcpStream>) {
    let s = TcpStream::connect(("127.0.0.1", p)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    (s.try_clone().unwrap(), BufReader::new(s))
}

fn line(r: &mut impl BufRead) -> String {
    let mut s = String::new();
    r.read_line(&mut s).unwrap();
    s.trim().to_owned()
}

/// Waits until the server closed `r`'s connection (a read returns 0 or the connection resets).
fn closed_by_server(r: &mut BufReader<TcpStream>) -> bool {
    let mut buf = [0u8; 256];
    loop {
        match r.read(&mut buf) {
            Ok(0) => return true,
            Ok(_) => continue,
            Err(e) if e.kind() == ErrorKind::ConnectionReset => return true,
            Err(_) => return false,
        }
    }
}

/// A full game cycle on a fresh connection: welcome, one getAction handed to the bridge and
/// its reply sent back.
fn serves_a_game(server: &Server, p: u16) {
    let (mut w, mut r) = connect(p);
    assert_eq!(line(&mut r), "welcome");
    w.write_all(format!("getAction 0\n{STATE}\n").as_bytes())
        .unwrap();
    // The end of the connection before may still be on its way to the bridge.
    let seq = loop {
        match server.from_engine.recv_timeout(Duration::from_secs(20)) {
            Ok(FromEngine::GetAction { seq, .. }) => break seq,
            Ok(FromEngine::Disconnected) => continue,
            other => panic!("expected a getAction, got {other:?}"),
        }
    };
    server.replies.send((seq, "[]".into())).unwrap();
    assert_eq!(line(&mut r), "[]");
}

#[test]
fn a_line_over_the_size_limit_ends_only_that_connection() {
    let (server, p) = start(limits(1 << 20, 10_000));
    let (mut w, mut r) = connect(p);
    assert_eq!(line(&mut r), "welcome");
    // 64 MiB without a newline; the server stops reading after 1 MiB, so the writes fail
    // once the socket buffers are full and the server has closed it.
    let chunk = vec![b'x'; 1 << 16];
    let mut sent = 0usize;
    while sent < 64 << 20 {
        match w.write(&chunk) {
            Ok(n) => sent += n,
            Err(_) => break,
        }
    }
    assert!(sent < 64 << 20, "the server read all {sent} bytes");
    assert!(closed_by_server(&mut r));
    serves_a_game(&server, p);
    let st = server.stats.lock().unwrap();
    assert_eq!((st.connections, st.dropped), (2, 1));
    assert!(
        st.log
            .iter()
            .any(|l| l.contains("longer than 1048576 bytes")),
        "{:?}",
        st.log
    );
}

#[test]
fn a_client_sending_a_byte_at_a_time_times_out() {
    let (server, p) = start(limits(1 << 20, 500));
    let (mut w, mut r) = connect(p);
    assert_eq!(line(&mut r), "welcome");
    let started = Instant::now();
    // One byte every 100 ms of a line that would take seconds; the server hangs up after
    // 500 ms from the first byte, and the writes (or the read) see it.
    for &b in format!("getAction 0\n{STATE}\n").as_bytes().iter().skip(12) {
        if w.write_all(&[b]).is_err() {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
        if started.elapsed() > Duration::from_secs(3) {
            break;
        }
    }
    assert!(closed_by_server(&mut r));
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{:?}",
        started.elapsed()
    );
    serves_a_game(&server, p);
    let st = server.stats.lock().unwrap();
    assert_eq!(st.dropped, 1);
    assert!(
        st.log.iter().any(|l| l.contains("still unfinished")),
        "{:?}",
        st.log
    );
}

#[test]
fn tcp_garbage_is_logged_and_counted_and_the_next_game_is_served() {
    let (server, p) = start(Limits::default());
    let (mut w, mut r) = connect(p);
    assert_eq!(line(&mut r), "welcome");
    w.write_all(b"\xff\xfe\x00\x01 binary\n\x00\x00\x00\n%%% not a message\n")
        .unwrap();
    // The connection survives garbage lines: a message after them is still answered.
    w.write_all(b"budget 100 0\n").unwrap();
    assert_eq!(line(&mut r), "ack");
    // Then garbage without a newline and a close.
    w.write_all(b"\x13\x37 cut").unwrap();
    drop((w, r));
    serves_a_game(&server, p);
    let st = server.stats.lock().unwrap();
    // Two lines that are not text, one unknown message (the NUL line is text: unknown too).
    assert_eq!(st.bad_lines, 3, "{:?}", st.log);
    assert_eq!((st.connections, st.dropped), (2, 0));
    assert!(
        st.log.iter().any(|l| l.contains("not UTF-8")),
        "{:?}",
        st.log
    );
}

/// One engine at a time: a second one that connects during a game is queued, and welcomed
/// when the first one leaves.
#[test]
fn a_second_engine_waits_for_the_first_game_to_end() {
    let (server, p) = start(Limits::default());
    let (w1, mut r1) = connect(p);
    assert_eq!(line(&mut r1), "welcome");
    let (_w2, mut r2) = connect(p);
    r2.get_ref()
        .set_read_timeout(Some(Duration::from_millis(500)))
        .unwrap();
    let mut s = String::new();
    let e = r2.read_line(&mut s).unwrap_err();
    assert!(
        matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut),
        "{e}"
    );
    assert!(s.is_empty(), "{s}");
    drop((w1, r1));
    r2.get_ref()
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    assert_eq!(line(&mut r2), "welcome");
    assert_eq!(server.stats.lock().unwrap().connections, 2);
}
