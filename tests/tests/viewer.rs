//! The replay viewer in a real browser (Debian's headless `chromium`; `BOT_HOST_CHROMIUM`
//! names another binary): `bot-host view DIR` serves recorded microRTS games, the page plays
//! one up to a state and scrubs to another, and the board in the browser's screenshot is,
//! pixel for pixel, what `bot-host render` draws for that state.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use bot_host_tests::{bot_host, run, scratch, stderr};

fn chromium() -> String {
    let name = std::env::var("BOT_HOST_CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let found = Command::new(&name)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        found,
        "the viewer test needs a headless Chromium: `apt-get install chromium` (what .ci/test \
         does), or BOT_HOST_CHROMIUM=/path/to/chrome"
    );
    name
}

/// `bot-host view DIR --port 0`, and the URL it printed.
struct Viewer {
    child: Child,
    url: String,
}

impl Viewer {
    fn start(dir: &Path) -> Viewer {
        let mut child = bot_host()
            .args(["view", dir.to_str().unwrap(), "--port", "0", "--scale", "2"])
            .stderr(Stdio::piped())
            .spawn()
            .expect("bot-host view starts");
        let mut line = String::new();
        BufReader::new(child.stderr.as_mut().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://127.0.0.1:"))
            .unwrap_or_else(|| panic!("no URL in {line:?}"))
            .to_owned();
        Viewer { child, url }
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Headless Chromium on `url` with `args`, in a profile of its own (two instances sharing
/// one wait on each other's lock), killed if it has not finished within two minutes.
fn browser(args: &[&str], url: &str) -> std::process::Output {
    static RUNS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = RUNS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let profile =
        std::env::temp_dir().join(format!("bot-host-chromium-{}-{n}", std::process::id()));
    let mut child = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--force-device-scale-factor=1",
            "--window-size=900,800",
            "--virtual-time-budget=30000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium runs");
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut out = Vec::new();
        std::io::Read::read_to_end(&mut stdout, &mut out).ok();
        out
    });
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish {url} within 120 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    };
    let _ = std::fs::remove_dir_all(&profile);
    std::process::Output {
        status,
        stdout: reader.join().unwrap(),
        stderr: Vec::new(),
    }
}

/// RGB pixels and width of a PNG file.
fn rgb(path: &Path) -> (Vec<[u8; 3]>, usize) {
    let mut d = png::Decoder::new(BufReader::new(std::fs::File::open(path).unwrap()));
    d.set_transformations(png::Transformations::normalize_to_color8());
    let mut r = d.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    let n = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(n)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    (px, info.width as usize)
}

/// The screenshot's top-left corner (where the page puts the board) against the frame.
fn board_matches(shot: &Path, frame: &Path) -> Result<(), String> {
    let (s, sw) = rgb(shot);
    let (f, fw) = rgb(frame);
    let fh = f.len() / fw;
    let wrong = (0..fh)
        .flat_map(|y| (0..fw).map(move |x| (x, y)))
        .filter(|&(x, y)| s[y * sw + x] != f[y * fw + x])
        .count();
    if wrong == 0 {
        Ok(())
    } else {
        Err(format!("{wrong} of {} board pixels differ", fw * fh))
    }
}

fn render(replay: &Path, t: usize, out: &Path) {
    let o = run(&[
        "render",
        replay.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--frames",
        &t.to_string(),
        "--scale",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn the_viewer_plays_and_scrubs_a_microrts_replay_in_a_real_browser() {
    let dir = scratch("viewer");
    let replays = dir.join("replays");
    let o = run(&[
        "play",
        "--plugin",
        "microrts",
        "--agent",
        "random",
        "--opponent",
        "workerrush",
        "--episodes",
        "2",
        "--seed",
        "5",
        "--json",
        "--record",
        replays.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&replays)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let replay = &files[0];
    let name = replay.file_name().unwrap().to_str().unwrap();
    let viewer = Viewer::start(&replays);

    // The list names both games.
    let o = browser(&["--dump-dom"], &viewer.url);
    let dom = String::from_utf8_lossy(&o.stdout);
    for f in &files {
        let n = f.file_name().unwrap().to_str().unwrap();
        assert!(dom.contains(n), "{n} listed in:\n{dom}");
    }

    // Play from the start up to state 60: the page stops there and shows that state.
    let play = format!("{}?replay={name}&play=1&until=60", viewer.url);
    let o = browser(&["--dump-dom"], &play);
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(dom.contains(r#"data-frame="60""#), "{dom}");
    let shot = dir.join("played.png");
    browser(&[&format!("--screenshot={}", shot.display())], &play);
    let frame = dir.join("frame60.png");
    render(replay, 60, &frame);
    board_matches(&shot, &frame).unwrap();
    assert!(
        board_matches(&shot, &{
            let other = dir.join("frame0.png");
            render(replay, 0, &other);
            other
        })
        .is_err(),
        "state 60 is not the first state"
    );

    // Scrub straight to state 200.
    let scrub = format!("{}?replay={name}&t=200", viewer.url);
    let shot = dir.join("scrubbed.png");
    browser(&[&format!("--screenshot={}", shot.display())], &scrub);
    let frame = dir.join("frame200.png");
    render(replay, 200, &frame);
    board_matches(&shot, &frame).unwrap();

    // A name outside the folder's listing is refused.
    let o = browser(
        &["--dump-dom"],
        &format!("{}api/replay/..%2Fx.replay", viewer.url),
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("no replay"));
    drop(viewer);
    std::fs::remove_dir_all(&dir).unwrap();
}
