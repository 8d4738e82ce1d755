//! The SC2 client against a hostile server, without the Python test server: a frame whose
//! header claims more than the client's limit (512 MiB) is refused at the header, before any
//! payload is buffered, with an error naming the server and the request; the connection is
//! then known broken and the next request says so without waiting.

use std::time::{Duration, Instant};

use futures_util::StreamExt;
use sc2::client::Client;
use sc2::proto::{RequestPing, request::Request};
use tokio::io::AsyncWriteExt;

#[tokio::test]
async fn a_frame_over_the_size_limit_is_refused_at_its_header() {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let server = tokio::spawn(async move {
        let (tcp, _) = listener.accept().await.unwrap();
        let mut ws = tokio_tungstenite::accept_async(tcp).await.unwrap();
        let _ping = ws.next().await;
        // A final binary frame claiming 1 GiB (64-bit extended length), then silence.
        let mut header = vec![0x82u8, 127];
        header.extend_from_slice(&(1u64 << 30).to_be_bytes());
        ws.get_mut().write_all(&header).await.unwrap();
        ws.get_mut().flush().await.unwrap();
        tokio::time::sleep(Duration::from_secs(60)).await;
    });
    let mut client = Client::connect(&addr, Duration::from_secs(10))
        .await
        .unwrap();
    let started = Instant::now();
    let e = client
        .request(Request::Ping(RequestPing {}))
        .await
        .unwrap_err()
        .to_string();
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "refused at the header, not after a timeout: {e}"
    );
    assert!(
        e.contains(&addr) && e.contains("request `ping`") && e.contains("connection failed"),
        "{e}"
    );
    assert!(
        e.to_lowercase().contains("too long") || e.to_lowercase().contains("size"),
        "the error names the size limit: {e}"
    );
    let again = client
        .request(Request::Ping(RequestPing {}))
        .await
        .unwrap_err()
        .to_string();
    assert!(again.contains("the connection broke earlier"), "{again}");
    eprintln!("{e}");
    server.abort();
}
