//! One SC2 game session: launch-or-attach, create/join, the observe-act-step loop and the end
//! (docs/sc2.md §1.5 and §1.6).
//!
//! Ladder mode connects to the proxy, never launches the game and never sends `create_game`;
//! before joining it sends only `ping` and `join_game`, and it never sends `leave_game` or `quit`
//! (the proxy counts those as a surrender).

use std::time::Duration;

use bot_host_sdk::BridgeError;

use crate::actions::NotArmy;
use crate::client::Client;
use crate::launch::{self, Process};
use crate::observation::Area;
use crate::proto::{
    Attribute, InterfaceOptions, LocalMap, Observation, PlayerSetup, PlayerType, PortSet,
    RequestAction, RequestCreateGame, RequestData, RequestGameInfo, RequestJoinGame,
    RequestLeaveGame, RequestObservation, RequestPing, RequestQuit, RequestSaveReplay, RequestStep,
    ResponseObservation, Size2Di, SpatialCameraSetup, Status, request, request_create_game,
    request_join_game, response, response_create_game, response_join_game,
};
use crate::settings::{Interface, Settings, Source};

/// What the version handshake said (`ResponsePing`).
#[derive(Debug, Clone, Default)]
pub struct Version {
    pub game_version: String,
    pub data_version: String,
    pub base_build: u32,
}

/// A connected game and what the session learnt at its start.
#[derive(Debug)]
pub struct Session {
    pub client: Client,
    pub process: Option<Process>,
    pub version: Version,
    pub player_id: u32,
    pub area: Area,
    pub not_army: NotArmy,
    pub last_loop: u32,
    pub games: u64,
}

/// How a finished game ended, from our side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Victory,
    Defeat,
    Tie,
    Undecided,
}

fn unexpected(client: &Client, what: &str) -> BridgeError {
    BridgeError(format!(
        "sc2 server {}: request `{what}` got an answer of another kind",
        client.url()
    ))
}

/// Launch or attach, then `ping` (docs/sc2.md §1.5 steps 1-2).
pub async fn open(s: &Settings) -> Result<Session, BridgeError> {
    let timeout = Duration::from_millis(s.timeout_ms);
    let (client, process) = match &s.source {
        Source::Connect(addr) => (Client::connect(addr, timeout).await?, None),
        Source::Ladder {
            server, game_port, ..
        } => (
            Client::connect(&format!("{server}:{game_port}"), timeout).await?,
            None,
        ),
        Source::Launch => {
            let install = launch::find(s.base_build)?;
            let port = launch::free_port()?;
            let mut p = launch::start(&install, port, s.data_version.as_deref())?;
            let addr = format!("127.0.0.1:{port}");
            let c = Client::connect_retry(
                &addr,
                timeout,
                Duration::from_secs(s.launch_timeout_s),
                || p.check_alive(),
            )
            .await?;
            (c, Some(p))
        }
    };
    let mut session = Session {
        client,
        process,
        version: Version::default(),
        player_id: 0,
        area: Area {
            x0: 0.0,
            y0: 0.0,
            x1: 64.0,
            y1: 64.0,
        },
        not_army: NotArmy::default(),
        last_loop: 0,
        games: 0,
    };
    let c = &mut session.client;
    match c.request(request::Request::Ping(RequestPing {})).await? {
        response::Response::Ping(p) => {
            session.version = Version {
                game_version: p.game_version.unwrap_or_default(),
                data_version: p.data_version.unwrap_or_default(),
                base_build: p.base_build.unwrap_or(0),
            };
        }
        _ => return Err(unexpected(c, "ping")),
    }
    // A configured data version that the game does not report is a loud failure (docs/sc2.md §2.3).
    if let Some(want) = &s.data_version
        && !session.version.data_version.eq_ignore_ascii_case(want)
    {
        bot_host_sdk::bridge_bail!(
            "sc2 server {}: option data_version={want}, but the game reports data version `{}` \
             (game {}, base build {})",
            session.client.url(),
            session.version.data_version,
            session.version.game_version,
            session.version.base_build
        );
    }
    Ok(session)
}

fn interface(s: &Settings) -> InterfaceOptions {
    let r = s.resolution as i32;
    let size = Size2Di {
        x: Some(r),
        y: Some(r),
    };
    InterfaceOptions {
        raw: Some(true),
        score: Some(true),
        feature_layer: (s.interface == Interface::Features).then_some(SpatialCameraSetup {
            width: Some(s.camera_width),
            resolution: Some(size),
            minimap_resolution: Some(size),
            crop_to_playable_area: Some(false),
            allow_cheating_layers: Some(false),
        }),
        ..Default::default()
    }
}

impl Session {
    /// Start a game: create (not in ladder mode) and join it, then read `game_info` and `data`
    /// and take the first observation (docs/sc2.md §1.5 steps 3-5).
    pub async fn start_game(
        &mut self,
        s: &Settings,
        seed: u64,
    ) -> Result<ResponseObservation, BridgeError> {
        let ladder = matches!(s.source, Source::Ladder { .. });
        if ladder && self.games > 0 {
            bot_host_sdk::bridge_bail!(
                "ladder mode plays exactly the one game the ladder created; it cannot be reset"
            );
        }
        if !ladder {
            if self.client.status() == Some(Status::InGame) {
                self.client
                    .request(request::Request::LeaveGame(RequestLeaveGame {}))
                    .await?;
            }
            let mut players = vec![PlayerSetup {
                r#type: Some(PlayerType::Participant as i32),
                race: Some(s.race as i32),
                ..Default::default()
            }];
            if s.computer {
                players.push(PlayerSetup {
                    r#type: Some(PlayerType::Computer as i32),
                    race: Some(s.enemy_race as i32),
                    difficulty: Some(s.difficulty as i32),
                    ai_build: Some(s.ai_build as i32),
                    ..Default::default()
                });
            }
            let create = RequestCreateGame {
                player_setup: players,
                disable_fog: Some(s.disable_fog),
                random_seed: Some((seed & 0x7fff_ffff) as u32),
                realtime: Some(s.realtime),
                map: Some(request_create_game::Map::LocalMap(LocalMap {
                    map_path: Some(s.map_path.clone()),
                    map_data: None,
                })),
            };
            match self
                .client
                .request(request::Request::CreateGame(create))
                .await?
            {
                response::Response::CreateGame(r) if r.error.is_some() => {
                    let code = r.error.unwrap_or(0);
                    let name = response_create_game::Error::try_from(code)
                        .map_or("unknown error", |e| e.as_str_name());
                    bot_host_sdk::bridge_bail!(
                        "sc2 server {}: create_game for map `{}` failed: {name} ({code}) {}",
                        self.client.url(),
                        s.map_path,
                        r.error_details.unwrap_or_default()
                    )
                }
                response::Response::CreateGame(_) => {}
                _ => return Err(unexpected(&self.client, "create_game")),
            }
        }
        let mut join = RequestJoinGame {
            participation: Some(request_join_game::Participation::Race(s.race as i32)),
            options: Some(interface(s)),
            ..Default::default()
        };
        if let Source::Ladder { start_port, .. } = s.source {
            // Ports from StartPort as the ladder helpers derive them (docs/sc2.md §1.6).
            let p = start_port as i32;
            join.shared_port = Some(p + 1);
            join.server_ports = Some(PortSet {
                game_port: Some(p + 2),
                base_port: Some(p + 3),
            });
            join.client_ports = vec![PortSet {
                game_port: Some(p + 4),
                base_port: Some(p + 5),
            }];
        }
        match self
            .client
            .request(request::Request::JoinGame(join))
            .await?
        {
            response::Response::JoinGame(r) if r.error.is_some() => {
                let code = r.error.unwrap_or(0);
                let name = response_join_game::Error::try_from(code)
                    .map_or("unknown error", |e| e.as_str_name());
                bot_host_sdk::bridge_bail!(
                    "sc2 server {}: join_game failed: {name} ({code}) {}",
                    self.client.url(),
                    r.error_details.unwrap_or_default()
                )
            }
            response::Response::JoinGame(r) => self.player_id = r.player_id.unwrap_or(1),
            _ => return Err(unexpected(&self.client, "join_game")),
        }
        match self
            .client
            .request(request::Request::GameInfo(RequestGameInfo {}))
            .await?
        {
            response::Response::GameInfo(g) => self.area = Area::of_game(&g),
            _ => return Err(unexpected(&self.client, "game_info")),
        }
        let data = RequestData {
            ability_id: Some(false),
            unit_type_id: Some(true),
            upgrade_id: Some(false),
            buff_id: Some(false),
            effect_id: Some(false),
        };
        match self.client.request(request::Request::Data(data)).await? {
            response::Response::Data(d) => {
                let mut flags = Vec::new();
                for u in &d.units {
                    let id = u.unit_id.unwrap_or(0) as usize;
                    if id >= flags.len() {
                        flags.resize(id + 1, false);
                    }
                    let structure = u.attributes.contains(&(Attribute::Structure as i32));
                    // SCV, Probe, Drone, MULE are workers, not army.
                    flags[id] = structure || matches!(id, 45 | 84 | 104 | 268);
                }
                self.not_army = NotArmy(flags);
            }
            _ => return Err(unexpected(&self.client, "data")),
        }
        self.games += 1;
        self.last_loop = 0;
        let obs = self.observe(s, None).await?;
        self.last_loop = obs
            .observation
            .as_ref()
            .and_then(|o| o.game_loop)
            .unwrap_or(0);
        Ok(obs)
    }

    /// `observation`, optionally waiting for `game_loop` (realtime pacing).
    pub async fn observe(
        &mut self,
        s: &Settings,
        game_loop: Option<u32>,
    ) -> Result<ResponseObservation, BridgeError> {
        let req = RequestObservation {
            disable_fog: Some(s.disable_fog),
            game_loop,
        };
        match self
            .client
            .request(request::Request::Observation(req))
            .await?
        {
            response::Response::Observation(o) => Ok(o),
            _ => Err(unexpected(&self.client, "observation")),
        }
    }

    /// Send `actions` (skipped when empty), advance `step_mul` loops (or, in realtime, wait
    /// for the loop `step_mul` later) and observe.
    pub async fn advance(
        &mut self,
        s: &Settings,
        actions: Vec<crate::proto::Action>,
    ) -> Result<(ResponseObservation, u32), BridgeError> {
        let mut failed = 0;
        // A realtime game can end between two observations: then there is nothing to act on,
        // and the final observation (with `player_result`) is all that is left to fetch.
        if !actions.is_empty() && self.client.status() != Some(Status::Ended) {
            match self
                .client
                .request(request::Request::Action(RequestAction { actions }))
                .await
            {
                Ok(response::Response::Action(r)) => {
                    failed = r.result.iter().filter(|&&x| x != 1).count() as u32;
                }
                Ok(_) => return Err(unexpected(&self.client, "action")),
                Err(_) if self.client.status() == Some(Status::Ended) => {
                    return Ok((self.observe(s, None).await?, 0));
                }
                Err(e) => return Err(e),
            }
        }
        if s.realtime && self.client.status() == Some(Status::Ended) {
            return Ok((self.observe(s, None).await?, failed));
        }
        let target = self.last_loop.saturating_add(s.step_mul);
        let obs = if s.realtime {
            self.observe(s, Some(target)).await?
        } else {
            match self
                .client
                .request(request::Request::Step(RequestStep {
                    count: Some(s.step_mul),
                }))
                .await?
            {
                response::Response::Step(_) => {}
                _ => return Err(unexpected(&self.client, "step")),
            }
            self.observe(s, None).await?
        };
        self.last_loop = obs
            .observation
            .as_ref()
            .and_then(|o| o.game_loop)
            .unwrap_or(target);
        Ok((obs, failed))
    }

    /// Our result when the game is over (`player_result` present or status `ended`).
    pub fn outcome(&self, obs: &ResponseObservation) -> Option<Outcome> {
        let ended = self.client.status() == Some(Status::Ended);
        if obs.player_result.is_empty() && !ended {
            return None;
        }
        let mine = obs
            .player_result
            .iter()
            .find(|r| r.player_id == Some(self.player_id))
            .and_then(|r| r.result);
        Some(match mine {
            Some(1) => Outcome::Victory,
            Some(2) => Outcome::Defeat,
            Some(3) => Outcome::Tie,
            _ => Outcome::Undecided,
        })
    }

    /// After a game: save the replay if asked (not in ladder mode).
    pub async fn finish(&mut self, s: &Settings) -> Result<(), BridgeError> {
        if matches!(s.source, Source::Ladder { .. }) {
            return Ok(());
        }
        if let Some(path) = &s.save_replay {
            match self
                .client
                .request(request::Request::SaveReplay(RequestSaveReplay {}))
                .await?
            {
                response::Response::SaveReplay(r) => {
                    let bytes = r.data.unwrap_or_default();
                    let file = format!("{path}.{}.SC2Replay", self.games);
                    std::fs::write(&file, bytes)
                        .map_err(|e| BridgeError(format!("save_replay {file}: {e}")))?;
                }
                _ => return Err(unexpected(&self.client, "save_replay")),
            }
        }
        Ok(())
    }

    /// Leave a local game; quit a game we launched (it is also killed when dropped). An
    /// attached game (--connect) is left running for its owner.
    pub async fn close(&mut self, s: &Settings) {
        if !matches!(s.source, Source::Ladder { .. }) {
            let short = Duration::from_millis(s.timeout_ms.min(2000));
            self.client.set_timeout(short);
            if self.client.status() == Some(Status::InGame) {
                let _ = self
                    .client
                    .request(request::Request::LeaveGame(RequestLeaveGame {}))
                    .await;
            }
            if self.process.is_some() {
                let _ = self
                    .client
                    .request(request::Request::Quit(RequestQuit {}))
                    .await;
            }
        }
        self.client.close().await;
    }
}

/// The observation inside a response (an empty one when the game sent none).
pub fn observation_of(r: &ResponseObservation) -> &Observation {
    static EMPTY: std::sync::OnceLock<Observation> = std::sync::OnceLock::new();
    r.observation
        .as_ref()
        .unwrap_or_else(|| EMPTY.get_or_init(Observation::default))
}
