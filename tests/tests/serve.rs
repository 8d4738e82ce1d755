//! `bot-host serve` as a user runs it, against a hostile client: it listens on 127.0.0.1
//! unless told otherwise, and a client sending a 1 GB line without a newline neither grows
//! its memory nor stops it from welcoming the next engine.

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::process::Stdio;
use std::time::{Duration, Instant};

use bot_host_tests::bot_host;

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// `VmRSS` or `VmHWM` of process `pid`, in KiB.
fn status_kib(pid: u32, field: &str) -> u64 {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    s.lines()
        .find(|l| l.starts_with(field))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no {field} in /proc/{pid}/status"))
}

fn welcome(port: u16) -> (TcpStream, BufReader<TcpStream>) {
    let s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let mut r = BufReader::new(s.try_clone().unwrap());
    let mut l = String::new();
    r.read_line(&mut l).unwrap();
    assert_eq!(l.trim(), "welcome");
    (s, r)
}

#[test]
fn serve_listens_on_loopback_and_survives_a_1_gb_line() {
    let port = free_port();
    let mut child = bot_host()
        .args([
            "serve", "--plugin", "microrts", "--agent", "uniform", "--port",
        ])
        .arg(port.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let pid = child.id();
    let t0 = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "serve never listened"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    // The listening socket is bound to 127.0.0.1 (0100007F in /proc/net/tcp), not 0.0.0.0.
    let tcp = std::fs::read_to_string("/proc/net/tcp").unwrap();
    let local = format!("0100007F:{port:04X}");
    let listening: Vec<&str> = tcp
        .lines()
        .filter(|l| l.split_whitespace().nth(3) == Some("0A"))
        .filter_map(|l| l.split_whitespace().nth(1))
        .filter(|a| a.ends_with(&format!(":{port:04X}")))
        .collect();
    assert_eq!(listening, vec![local.as_str()], "{tcp}");
    // That first probe connection was served and closed; now the hostile one.
    let (mut w, _r) = welcome(port);
    let before = status_kib(pid, "VmRSS:");
    let chunk = vec![b'x'; 1 << 20];
    let mut sent = 0usize;
    while sent < 1 << 30 {
        match w.write(&chunk) {
            Ok(n) => sent += n,
            Err(_) => break,
        }
    }
    assert!(sent < 1 << 30, "serve read the whole 1 GB line");
    drop(w);
    // The next engine is welcomed, and the peak memory stayed within the line limit's reach.
    let (_w2, _r2) = welcome(port);
    let peak = status_kib(pid, "VmHWM:");
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        peak < before + 128 * 1024,
        "peak RSS {peak} KiB, {before} KiB before a {sent}-byte line"
    );
}
