//! Replays as users run them (`play --record DIR`, then `bot-host replay`), for every native
//! bridge: each recorded episode re-simulates to its recorded end, and a file that was
//! changed (a byte, an action with its checksum fixed, the bridge version) is refused with a
//! message that says why.

use std::path::{Path, PathBuf};

use bot_host_replay::Replay;
use bot_host_tests::{run, scratch, stderr, stdout};

/// The native bridges and a line-up each records quickly.
const BRIDGES: [(&str, &[&str]); 5] = [
    ("linewars", &["--opponent", "expert"]),
    ("deeprts", &[]),
    ("elf", &[]),
    ("microrts", &[]),
    ("warehouse", &[]),
];

fn record(plugin: &str, extra: &[&str], dir: &Path) -> Vec<PathBuf> {
    let d = dir.to_str().unwrap();
    let mut args = vec![
        "play",
        "--plugin",
        plugin,
        "--agent",
        "random",
        "--episodes",
        "2",
        "--seed",
        "4",
        "--json",
        "--record",
        d,
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{plugin}: {}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("recorded 2 replays in {d}")),
        "{plugin}: {}",
        stderr(&o)
    );
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert_eq!(files.len(), 2, "{plugin}: one file per episode");
    files
}

fn replay(args: &[&str]) -> (bool, String) {
    let o = run(&[&["replay"], args].concat());
    (o.status.success(), stdout(&o) + &stderr(&o))
}

#[test]
fn every_native_bridge_replays_what_it_recorded() {
    for (plugin, extra) in BRIDGES {
        let dir = scratch(&format!("replay-{plugin}"));
        let files = record(plugin, extra, &dir);
        let (ok, out) = replay(&[dir.to_str().unwrap()]);
        assert!(ok, "{plugin}: {out}");
        assert!(out.contains("2 of 2 replays verified"), "{plugin}: {out}");
        let r = Replay::read(&files[0]).unwrap();
        assert_eq!(r.head.bridge, plugin);
        assert!(!r.steps.is_empty());
        assert!(
            r.end.terminated || r.end.truncated,
            "{plugin}: ran to its end"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn changed_replays_are_refused_with_the_reason() {
    for (plugin, extra) in BRIDGES {
        let dir = scratch(&format!("tamper-{plugin}"));
        let files = record(plugin, extra, &dir);
        let file = files[0].to_str().unwrap();
        let original = Replay::read(&files[0]).unwrap();

        // What player slot 0 played on step 1, changed, the checksum made good again.
        let mut r = original.clone();
        let at = r.head.host_slots * r.head.action_len;
        r.steps[0][at] += 1;
        r.write(&files[0]).unwrap();
        let (ok, out) = replay(&[file]);
        assert!(!ok, "{plugin}: {out}");
        assert!(
            out.contains("step 1: player slot 0 played"),
            "{plugin}: {out}"
        );

        // Another bridge version.
        let mut r = original.clone();
        r.head.bridge_version = "0.0.0-old".into();
        r.write(&files[0]).unwrap();
        let (ok, out) = replay(&[file]);
        assert!(
            !ok && out.contains("replays play only on the bridge version"),
            "{out}"
        );

        // One byte changed on disk.
        original.write(&files[0]).unwrap();
        let mut bytes = std::fs::read(&files[0]).unwrap();
        let mid = bytes.len() / 2;
        bytes[mid] = if bytes[mid] == b'1' { b'2' } else { b'1' };
        std::fs::write(&files[0], bytes).unwrap();
        let (ok, out) = replay(&[file]);
        assert!(
            !ok && out.contains("damaged: its checksum says"),
            "{plugin}: {out}"
        );

        // The untouched file still verifies beside the refused one, and the exit says so.
        let (ok, out) = replay(&[file, files[1].to_str().unwrap()]);
        assert!(
            !ok && out.contains("1 of 2 replays verified"),
            "{plugin}: {out}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn a_replay_is_refused_by_another_bridge_and_a_missing_file_by_name() {
    let dir = scratch("replay-other");
    let files = record("elf", &[], &dir);
    let (ok, out) = replay(&["--plugin", "linewars", files[0].to_str().unwrap()]);
    assert!(
        !ok && out.contains("recorded with the `elf` bridge, this plugin is `linewars`"),
        "{out}"
    );
    let (ok, out) = replay(&["/nonexistent/x.replay"]);
    assert!(!ok && out.contains("/nonexistent/x.replay"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A GIF's (width, height, frames), decoded.
fn gif_frames(path: &Path) -> (u16, u16, usize) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let (w, h) = (d.width(), d.height());
    let mut n = 0;
    while d.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    (w, h, n)
}

/// A PNG's (width, height), decoded.
fn png_size(path: &Path) -> (u32, u32) {
    let d = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

/// `bot-host render FILE --out OUT FLAGS...`.
fn render(file: &str, out: &Path, flags: &[&str]) -> std::process::Output {
    run(&[&["render", file, "--out", out.to_str().unwrap()], flags].concat())
}

#[test]
fn every_native_bridge_renders_a_replay_as_gif_and_png() {
    for (plugin, extra) in BRIDGES {
        let dir = scratch(&format!("render-{plugin}"));
        let files = record(plugin, extra, &dir);
        let file = files[0].to_str().unwrap();
        let steps = Replay::read(&files[0]).unwrap().steps.len();
        let gif = dir.join("game.gif");
        let o = render(file, &gif, &["--every", "25"]);
        assert!(o.status.success(), "{plugin}: {}", stderr(&o));
        let (w, h, frames) = gif_frames(&gif);
        let expected = steps / 25 + 1 + usize::from(!steps.is_multiple_of(25));
        assert_eq!(frames, expected, "{plugin}");
        // One state as one PNG, at scale 1 half the GIF's default scale 2.
        let png = dir.join("state.png");
        let o = render(file, &png, &["--frames", "1", "--scale", "1"]);
        assert!(o.status.success(), "{plugin}: {}", stderr(&o));
        let half = (u32::from(w) / 2, u32::from(h) / 2);
        assert_eq!(png_size(&png), half, "{plugin}");
        // A range of PNGs, one file per state.
        let o = render(file, &png, &["--frames", "0..2"]);
        assert!(o.status.success(), "{plugin}: {}", stderr(&o));
        assert!(dir.join("state-000000.png").is_file() && dir.join("state-000001.png").is_file());
        // A range past the game's end is refused by the flag.
        let o = render(file, &png, &["--frames", "999999"]);
        let refused = !o.status.success() && stderr(&o).contains("--frames: the game has");
        assert!(refused, "{}", stderr(&o));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
