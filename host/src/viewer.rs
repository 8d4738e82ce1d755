//! `bot-host view DIR`: a local web viewer of the replays in a folder. One page (embedded in
//! the binary) lists them and plays one on a canvas with play, pause, step and a scrubber,
//! and charts over time the learner seat's vector features (resources and the like, named by
//! the bridge's spec), each player's units made and lost and resources gathered (counted from
//! the bridge's UNIT_CREATED, UNIT_DIED and RESOURCE_GATHERED events), and the return.
//!
//! The server re-simulates a replay the first time it is asked for it (so what it shows is
//! verified, as `bot-host replay` verifies), keeps its frames as PNGs in memory, and answers:
//! `/` the page, `/api/replays` the list, `/api/replay/NAME` one replay's facts and series,
//! `/api/replay/NAME/frame/T` the PNG of state T. Only names from the folder's listing are
//! served; anything else is a 404. It binds 127.0.0.1 unless told otherwise, answers GET
//! only, and never reads a request body.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use anyhow::{Context, bail};
use bot_host_replay::{Mismatch, Replay, resimulate_with};
use bot_host_sdk::{RawPool, event_kind};

use crate::frames::{png_bytes, upscale};
use crate::plugin::SearchPath;

const PAGE: &str = include_str!("../viewer/index.html");

/// A replay re-simulated and drawn: its frames and the series the page charts.
#[derive(Debug)]
pub struct Drawn {
    pub summary: serde_json::Value,
    pub frames: Vec<Vec<u8>>,
}

/// The folder's replays and what has been drawn of them.
#[derive(Debug)]
pub struct Library {
    dir: PathBuf,
    search: SearchPath,
    scale: usize,
    drawn: Mutex<HashMap<String, Arc<Drawn>>>,
}

impl Library {
    pub fn new(dir: &Path, search: SearchPath, scale: usize) -> anyhow::Result<Library> {
        if !dir.is_dir() {
            bail!("{}: not a folder of replays", dir.display());
        }
        Ok(Library {
            dir: dir.to_owned(),
            search,
            scale,
            drawn: Mutex::new(HashMap::new()),
        })
    }

    /// The `*.replay` files in the folder, by name, sorted (listed anew each call, so replays
    /// recorded while the viewer runs appear).
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.dir)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok())
            .filter_map(|e| e.file_name().into_string().ok())
            .filter(|n| n.ends_with(".replay") && !n.starts_with('.'))
            .collect();
        names.sort();
        names
    }

    /// The list the page shows: name, bridge, seed, steps and winner of each replay.
    pub fn listing(&self) -> serde_json::Value {
        let rows: Vec<serde_json::Value> = self
            .names()
            .into_iter()
            .map(|name| match Replay::read(&self.dir.join(&name)) {
                Ok(r) => serde_json::json!({
                    "name": name,
                    "bridge": r.head.bridge,
                    "seed": format!("{:#x}", r.head.seed),
                    "steps": r.steps.len(),
                    "winner": r.end.winner,
                }),
                Err(e) => serde_json::json!({"name": name, "error": e.to_string()}),
            })
            .collect();
        serde_json::Value::Array(rows)
    }

    /// Replay `name`, re-simulated and drawn (once; later calls share the result).
    pub fn drawn(&self, name: &str) -> anyhow::Result<Arc<Drawn>> {
        // Every frame request lands here: a drawn replay is answered without listing the folder.
        if let Some(d) = self.drawn.lock().expect("not poisoned").get(name) {
            return Ok(Arc::clone(d));
        }
        if !self.names().iter().any(|n| n == name) {
            bail!("no replay {name:?} in {}", self.dir.display());
        }
        let d = Arc::new(self.draw(name)?);
        self.drawn
            .lock()
            .expect("not poisoned")
            .insert(name.to_owned(), Arc::clone(&d));
        Ok(d)
    }

    fn draw(&self, name: &str) -> anyhow::Result<Drawn> {
        let (replay, mut pool) =
            crate::commands::replay::open(&self.search, None, &self.dir.join(name))?;
        if pool.spec().render.is_none() {
            bail!("{name}: the {} bridge does not render", replay.head.bridge);
        }
        let mut names = pool.spec().vector.names.clone();
        let features = names.len();
        // Per player, from the bridge's events: units made and lost, resources brought in.
        let players = pool.spec().players.len();
        const COUNTED: [(u32, &str); 3] = [
            (event_kind::UNIT_CREATED, "units made"),
            (event_kind::UNIT_DIED, "units lost"),
            (event_kind::RESOURCE_GATHERED, "resources gathered"),
        ];
        for p in 0..players {
            for (_, what) in COUNTED {
                names.push(format!("p{p} {what}"));
            }
        }
        let mut counts = vec![0.0f32; players * COUNTED.len()];
        let mut frames = Vec::with_capacity(replay.steps.len() + 1);
        let mut series: Vec<Vec<f32>> = vec![Vec::new(); names.len()];
        let mut returns = Vec::with_capacity(replay.steps.len() + 1);
        let mut ret = 0.0f64;
        let scale = self.scale;
        resimulate_with(&mut pool, &replay, |t, pool| {
            let frame = pool.render(0)?.expect("the spec renders");
            frames.push(png_bytes(&upscale(&frame, scale)));
            if t > 0 {
                for e in pool.buffers().env_events(0) {
                    let k = COUNTED.iter().position(|(kind, _)| *kind == e.kind);
                    let p = usize::try_from(e.player).ok().filter(|&p| p < players);
                    if let (Some(k), Some(p)) = (k, p) {
                        let amount = if e.kind == event_kind::RESOURCE_GATHERED {
                            e.value
                        } else {
                            1.0
                        };
                        counts[p * COUNTED.len() + k] += amount;
                    }
                }
            }
            for (s, c) in series[features..].iter_mut().zip(&counts) {
                s.push(*c);
            }
            if pool.spec().host_slots() > 0 {
                let row = pool.batch().vector_row(0).to_vec();
                for (s, v) in series.iter_mut().zip(row) {
                    s.push(v);
                }
                if t > 0 {
                    ret += f64::from(pool.buffers().reward[0]);
                }
            }
            returns.push(ret);
            Ok::<(), Mismatch>(())
        })
        .with_context(|| format!("{name}: re-simulation"))?;
        // Event counts that stayed 0 (a bridge that does not send that event) are left out.
        let kept: Vec<usize> = (0..names.len())
            .filter(|&i| i < features || series[i].iter().any(|v| *v != 0.0))
            .collect();
        let names: Vec<String> = kept.iter().map(|&i| names[i].clone()).collect();
        let series: Vec<Vec<f32>> = kept
            .iter()
            .map(|&i| std::mem::take(&mut series[i]))
            .collect();
        let summary = serde_json::json!({
            "name": name,
            "bridge": replay.head.bridge,
            "bridge_version": replay.head.bridge_version,
            "seed": format!("{:#x}", replay.head.seed),
            "steps": replay.steps.len(),
            "winner": replay.end.winner,
            "series": {
                "names": names,
                "values": series,
                "return": returns,
            },
        });
        Ok(Drawn { summary, frames })
    }
}

/// What one request gets: status, content type, body.
pub fn answer(lib: &Library, url: &str) -> (u16, &'static str, Vec<u8>) {
    let path = url.split('?').next().unwrap_or("");
    let json = |v: serde_json::Value| (200, "application/json", v.to_string().into_bytes());
    let not_found = |what: String| (404, "text/plain; charset=utf-8", what.into_bytes());
    match path
        .trim_end_matches('/')
        .split('/')
        .collect::<Vec<_>>()
        .as_slice()
    {
        [""] => (200, "text/html; charset=utf-8", PAGE.as_bytes().to_vec()),
        ["", "api", "replays"] => json(lib.listing()),
        ["", "api", "replay", name] => match lib.drawn(name) {
            Ok(d) => json(d.summary.clone()),
            Err(e) => not_found(format!("{e:#}")),
        },
        ["", "api", "replay", name, "frame", t] => {
            let Ok(t) = t.parse::<usize>() else {
                return not_found(format!("frame {t:?} is not a step number"));
            };
            match lib.drawn(name) {
                Ok(d) => match d.frames.get(t) {
                    Some(png) => (200, "image/png", png.clone()),
                    None => not_found(format!("{name} has states 0 to {}", d.frames.len() - 1)),
                },
                Err(e) => not_found(format!("{e:#}")),
            }
        }
        _ => not_found(format!("no page {path}")),
    }
}

/// Serve `lib` on `host:port` until the process is stopped; `on_ready` gets the address
/// actually bound (port 0 picks a free one).
pub fn serve(
    lib: &Library,
    host: &str,
    port: u16,
    on_ready: impl FnOnce(&str),
) -> anyhow::Result<()> {
    let server = tiny_http::Server::http((host, port))
        .map_err(|e| anyhow::anyhow!("--host {host} --port {port}: cannot listen: {e}"))?;
    let addr = server
        .server_addr()
        .to_ip()
        .map_or_else(|| format!("{host}:{port}"), |a| a.to_string());
    on_ready(&addr);
    for request in server.incoming_requests() {
        let (status, kind, body) = if *request.method() != tiny_http::Method::Get {
            (405, "text/plain; charset=utf-8", b"GET only".to_vec())
        } else {
            answer(lib, request.url())
        };
        if status != 200 {
            eprintln!("view: {} {} -> {status}", request.method(), request.url());
        }
        let header = tiny_http::Header::from_bytes(&b"Content-Type"[..], kind.as_bytes())
            .expect("a valid header");
        let response = tiny_http::Response::from_data(body)
            .with_status_code(status)
            .with_header(header);
        if let Err(e) = request.respond(response) {
            eprintln!("view: a client went away: {e}");
        }
    }
    Ok(())
}
