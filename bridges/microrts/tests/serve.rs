//! The socket server without Java: a scripted fake engine checks the handshake, the deadline
//! fallback (a bridge that never answers still gets one-cycle NONEs sent for its idle units,
//! and never an order for a busy or enemy unit) and that late replies are dropped.

use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::time::Duration;

use microrts::serve::{FromEngine, Server};
use microrts::units::UnitTypeTable;

const STATE: &str = r#"{"time":3,"pgs":{"width":4,"height":4,"terrain":"0000000000000000","players":[{"ID":0, "resources":5},{"ID":1, "resources":5}],"units":[{"type":"Base", "ID":1, "player":0, "x":0, "y":0, "resources":0, "hitpoints":10},{"type":"Worker", "ID":2, "player":0, "x":1, "y":0, "resources":0, "hitpoints":1},{"type":"Worker", "ID":3, "player":0, "x":1, "y":1, "resources":0, "hitpoints":1},{"type":"Worker", "ID":4, "player":1, "x":3, "y":3, "resources":0, "hitpoints":1}]},"actions":[{"ID":3, "time":1, "action":{"type":1, "parameter":2}}]}"#;

fn port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn line(r: &mut impl BufRead) -> String {
    let mut s = String::new();
    r.read_line(&mut s).unwrap();
    s.trim().to_owned()
}

#[test]
fn a_silent_bridge_gets_the_fallback_for_idle_own_units_only() {
    let p = port();
    let server = Server::start("127.0.0.1", p, UnitTypeTable::new(2), 15, None).unwrap();
    let s = TcpStream::connect(("127.0.0.1", p)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(20))).unwrap();
    let mut w = s.try_clone().unwrap();
    let mut r = BufReader::new(s);
    assert_eq!(line(&mut r), "welcome");
    w.write_all(b"budget 40 -1\n").unwrap();
    assert_eq!(line(&mut r), "ack");
    w.write_all(format!("getAction 0\n{STATE}\n").as_bytes())
        .unwrap();
    let FromEngine::GetAction { seq, player, state } = server.from_engine.recv().unwrap() else {
        panic!("expected a getAction");
    };
    assert_eq!((player, state.time, state.units.len()), (0, 3, 4));
    // The bridge stays silent: the fallback arrives, NONE(1) for the base and the idle worker,
    // nothing for the busy worker 3 or the enemy worker 4.
    let reply: serde_json::Value = serde_json::from_str(&line(&mut r)).unwrap();
    let ids: Vec<i64> = reply
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["unitID"].as_i64().unwrap())
        .collect();
    assert_eq!(ids, vec![1, 2]);
    for o in reply.as_array().unwrap() {
        assert_eq!(
            o["unitAction"],
            serde_json::json!({"type":0, "parameter":1})
        );
    }
    // A reply for the old request is dropped; the next request is answered by the bridge.
    server.replies.send((seq, "[\"late\"]".into())).unwrap();
    w.write_all(format!("getAction 0\n{STATE}\n").as_bytes())
        .unwrap();
    let FromEngine::GetAction { seq: seq2, .. } = server.from_engine.recv().unwrap() else {
        panic!("expected a getAction");
    };
    server.replies.send((seq2, "[]".into())).unwrap();
    assert_eq!(line(&mut r), "[]");
    w.write_all(b"gameOver 1\n").unwrap();
    assert_eq!(line(&mut r), "ack");
    assert!(matches!(
        server.from_engine.recv().unwrap(),
        FromEngine::GameOver(1)
    ));
    let st = server.stats.lock().unwrap();
    assert_eq!((st.fallbacks, st.replies, st.late_replies), (1, 1, 1));
}
