//! Replay traces recorded from the Python original against the engine:
//! `cargo run --release -p warehouse --example warehouse_lockstep -- FILE...` prints
//! `episodes N ticks T differences D` and then the first differences; exit status 1 when
//! there is any (2 on a bad file or no file).

use warehouse::lockstep::replay_files;

fn main() {
    let files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        eprintln!("usage: lockstep TRACE.jsonl...");
        std::process::exit(2);
    }
    match replay_files(&files) {
        Ok(r) => {
            println!("{}", r.summary());
            for d in &r.first {
                println!("{d}");
            }
            if r.differences > 0 {
                std::process::exit(1);
            }
        }
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    }
}
