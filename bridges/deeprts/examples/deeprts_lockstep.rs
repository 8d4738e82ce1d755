//! Prints bot-host's trace of one lockstep game, in the format of the original's peer runner
//! (`bridges/deeprts/peer/`), with the same arguments:
//!
//! `cargo run --release -p deeprts --example deeprts_lockstep -- MAP TICKS K SEED MODE [key=value ...]`
//!
//! With `--compare PEER_TRACE` first, it prints nothing but the first differing line, if any,
//! and exits 1 when there is one.

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut compare = None;
    if args.first().map(String::as_str) == Some("--compare") && args.len() > 1 {
        compare = Some(args[1].clone());
        args.drain(..2);
    }
    let trace = deeprts::lockstep::Setup::from_args(&args).and_then(|s| deeprts::lockstep::run(&s));
    let trace = match trace {
        Ok(t) => t,
        Err(e) => {
            eprintln!("lockstep: {e}");
            std::process::exit(2);
        }
    };
    match compare {
        None => print!("{trace}"),
        Some(path) => {
            let theirs = match std::fs::read_to_string(&path) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("lockstep: {path}: {e}");
                    std::process::exit(2);
                }
            };
            if let Some((n, a, b)) = deeprts::lockstep::first_difference(&trace, &theirs) {
                println!("line {n}\n  ours:   {a}\n  theirs: {b}");
                std::process::exit(1);
            }
        }
    }
}
