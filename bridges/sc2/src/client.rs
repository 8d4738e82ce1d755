//! The SC2 API client: one websocket to `ws://HOST:PORT/sc2api`, one binary `Request` per
//! message, answered by one `Response` in order (docs/sc2.md §1.1).
//!
//! Every request carries an id (field 97) that the answer must echo, and waits at most the
//! configured timeout; the game's `status` (field 99) is tracked from every answer. A dropped
//! connection, a malformed frame, an unexpected answer or a silent server becomes a
//! [`BridgeError`] naming the server address and the request; after one the client is broken
//! and refuses further requests instead of guessing where the stream stands.

use std::time::{Duration, Instant};

use bot_host_sdk::BridgeError;
use futures_util::{SinkExt, StreamExt};
use prost::Message as _;
use tokio::net::TcpStream;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::tungstenite::protocol::WebSocketConfig;
use tokio_tungstenite::{MaybeTlsStream, WebSocketStream};

use crate::proto::{Request, Response, Status, request, response};

/// Observations and `game_info` on big maps exceed tungstenite's defaults (docs/sc2.md §3).
const MAX_MESSAGE: usize = 512 << 20;

/// A connected SC2 API client.
#[derive(Debug)]
pub struct Client {
    ws: WebSocketStream<MaybeTlsStream<TcpStream>>,
    url: String,
    next_id: u32,
    status: Option<Status>,
    timeout: Duration,
    broken: Option<String>,
    encode_buf: Vec<u8>,
}

/// The name of a request, for error messages.
pub fn request_name(r: &request::Request) -> &'static str {
    use request::Request as R;
    match r {
        R::CreateGame(_) => "create_game",
        R::JoinGame(_) => "join_game",
        R::RestartGame(_) => "restart_game",
        R::StartReplay(_) => "start_replay",
        R::LeaveGame(_) => "leave_game",
        R::QuickSave(_) => "quick_save",
        R::QuickLoad(_) => "quick_load",
        R::Quit(_) => "quit",
        R::GameInfo(_) => "game_info",
        R::Observation(_) => "observation",
        R::Action(_) => "action",
        R::ObsAction(_) => "obs_action",
        R::Step(_) => "step",
        R::Data(_) => "data",
        R::Query(_) => "query",
        R::SaveReplay(_) => "save_replay",
        R::MapCommand(_) => "map_command",
        R::ReplayInfo(_) => "replay_info",
        R::AvailableMaps(_) => "available_maps",
        R::SaveMap(_) => "save_map",
        R::Ping(_) => "ping",
        R::Debug(_) => "debug",
    }
}

/// The websocket URL of a `HOST:PORT` address.
pub fn url_of(addr: &str) -> String {
    format!("ws://{addr}/sc2api")
}

impl Client {
    /// One connection attempt, bounded by `timeout`.
    pub async fn connect(addr: &str, timeout: Duration) -> Result<Client, BridgeError> {
        let url = url_of(addr);
        let config = WebSocketConfig::default()
            .max_message_size(Some(MAX_MESSAGE))
            .max_frame_size(Some(MAX_MESSAGE));
        let attempt =
            tokio_tungstenite::connect_async_with_config(url.as_str(), Some(config), true);
        match tokio::time::timeout(timeout, attempt).await {
            Ok(Ok((ws, _))) => Ok(Client {
                ws,
                url,
                next_id: 1,
                status: None,
                timeout,
                broken: None,
                encode_buf: Vec::with_capacity(4096),
            }),
            Ok(Err(e)) => Err(BridgeError(format!(
                "sc2 server {url}: cannot connect: {e}"
            ))),
            Err(_) => Err(BridgeError(format!(
                "sc2 server {url}: connecting timed out after {} ms",
                timeout.as_millis()
            ))),
        }
    }

    /// Connect, retrying with a doubling backoff (0.25 s up to 2 s) until `total` has passed:
    /// a freshly launched game takes seconds before it listens (docs/sc2.md §5.6).
    pub async fn connect_retry(
        addr: &str,
        timeout: Duration,
        total: Duration,
        mut still_alive: impl FnMut() -> Result<(), BridgeError>,
    ) -> Result<Client, BridgeError> {
        let start = Instant::now();
        let mut wait = Duration::from_millis(250);
        loop {
            match Client::connect(addr, timeout).await {
                Ok(c) => return Ok(c),
                Err(e) if start.elapsed() + wait >= total => {
                    return Err(BridgeError(format!(
                        "{e} (gave up after {} s of retries)",
                        start.elapsed().as_secs()
                    )));
                }
                Err(_) => {
                    still_alive()?;
                    tokio::time::sleep(wait).await;
                    wait = (wait * 2).min(Duration::from_secs(2));
                }
            }
        }
    }

    pub fn url(&self) -> &str {
        &self.url
    }

    /// The status the game reported in its last answer.
    pub fn status(&self) -> Option<Status> {
        self.status
    }

    pub fn set_timeout(&mut self, timeout: Duration) {
        self.timeout = timeout;
    }

    /// Send one request and wait for its answer; an answer carrying only `error` strings (the
    /// game's refusal, e.g. a request in the wrong state) is an error naming the request.
    pub async fn request(
        &mut self,
        req: request::Request,
    ) -> Result<response::Response, BridgeError> {
        let what = request_name(&req);
        if let Some(why) = &self.broken {
            return Err(BridgeError(format!(
                "sc2 server {}: request `{what}` not sent: the connection broke earlier ({why})",
                self.url
            )));
        }
        let id = self.next_id;
        self.next_id = self.next_id.wrapping_add(1).max(1);
        match self.exchange(id, req).await {
            Ok(r) => Ok(r),
            Err(e) => {
                if !e.refused {
                    self.broken = Some(e.message.clone());
                }
                Err(BridgeError(format!(
                    "sc2 server {}: request `{what}` (id {id}): {}",
                    self.url, e.message
                )))
            }
        }
    }

    async fn exchange(
        &mut self,
        id: u32,
        req: request::Request,
    ) -> Result<response::Response, Failure> {
        let timeout = self.timeout;
        let deadline = tokio::time::Instant::now() + timeout;
        let msg = Request {
            id: Some(id),
            request: Some(req),
        };
        self.encode_buf.clear();
        msg.encode(&mut self.encode_buf)
            .map_err(|e| Failure::broken(format!("cannot encode: {e}")))?;
        let frame = Message::Binary(self.encode_buf.clone().into());
        match tokio::time::timeout_at(deadline, self.ws.send(frame)).await {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                return Err(Failure::broken(format!(
                    "connection lost while sending: {e}"
                )));
            }
            Err(_) => {
                return Err(Failure::broken(format!(
                    "timed out after {} ms while sending",
                    timeout.as_millis()
                )));
            }
        }
        loop {
            let next = match tokio::time::timeout_at(deadline, self.ws.next()).await {
                Err(_) => {
                    return Err(Failure::broken(format!(
                        "no answer within {} ms (option timeout_ms); the server is silent or hung",
                        timeout.as_millis()
                    )));
                }
                Ok(None) => {
                    return Err(Failure::broken(
                        "the server closed the connection (did SC2 crash?)".into(),
                    ));
                }
                Ok(Some(Err(e))) => {
                    return Err(Failure::broken(format!("connection failed: {e}")));
                }
                Ok(Some(Ok(m))) => m,
            };
            let bytes = match next {
                Message::Binary(b) => b,
                Message::Ping(_) | Message::Pong(_) => continue,
                Message::Close(c) => {
                    return Err(Failure::broken(format!(
                        "the server closed the connection ({})",
                        c.map(|c| format!("code {}: {}", c.code, c.reason))
                            .unwrap_or_else(|| "no reason given".into())
                    )));
                }
                Message::Text(t) => {
                    return Err(Failure::broken(format!(
                        "malformed frame: a text message ({} bytes) where a binary Response was expected",
                        t.len()
                    )));
                }
                Message::Frame(_) => {
                    return Err(Failure::broken("malformed frame: a raw frame".into()));
                }
            };
            let resp = Response::decode(bytes.as_ref()).map_err(|e| {
                Failure::broken(format!(
                    "malformed frame: {} bytes that are not a Response: {e}",
                    bytes.len()
                ))
            })?;
            if let Some(s) = resp.status.and_then(|s| Status::try_from(s).ok()) {
                self.status = Some(s);
            }
            if let Some(got) = resp.id
                && got != id
            {
                return Err(Failure::broken(format!(
                    "the answer carries id {got}, not {id}: the stream is out of order"
                )));
            }
            return match resp.response {
                Some(r) => Ok(r),
                None if !resp.error.is_empty() => Err(Failure {
                    refused: true,
                    message: format!(
                        "refused by the game (status {}): {}",
                        self.status.map_or("unknown", |s| s.as_str_name()),
                        resp.error.join("; ")
                    ),
                }),
                None => Err(Failure::broken(
                    "the answer has no response payload and no error".into(),
                )),
            };
        }
    }

    /// Close the websocket politely; errors are ignored (the game may already be gone).
    pub async fn close(&mut self) {
        let _ = tokio::time::timeout(Duration::from_millis(500), self.ws.close(None)).await;
    }
}

/// Why one exchange failed; `refused` means the game answered with errors and the stream is
/// still in step.
struct Failure {
    refused: bool,
    message: String,
}

impl Failure {
    fn broken(message: String) -> Failure {
        Failure {
            refused: false,
            message,
        }
    }
}
