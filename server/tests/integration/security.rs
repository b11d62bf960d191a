//! Tokens, socket and token file modes, and every resource limit: each
//! refusal is clear, reveals nothing, and the server keeps serving others.

use std::io::{BufRead, BufReader};
use std::os::unix::fs::PermissionsExt as _;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use phigs_client::protocol::handshake::{HandshakeReply, Hello, Limits, MAGIC};
use phigs_client::protocol::{
    frame, io as wire, ErrorCode, Event, ImageFormat, Operation, PhigsError, ServerMessage,
    PROTOCOL_VERSION,
};
use phigs_client::{Client, ClientOptions, ServerAddr};
use phigs_server::render::BackendChoice;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

use crate::support::{rgb_at, Daemon};

const MAX: usize = 1 << 30;

fn mode_of(path: &Path) -> u32 {
    std::fs::metadata(path).unwrap().permissions().mode() & 0o777
}

/// The operations of a JSON script.
fn script(text: &str) -> Vec<Operation> {
    phigs_client::script::parse(text).unwrap()
}

/// Sends `ops` and returns the errors they got.
async fn refusals(client: &mut Client, ops: Vec<Operation>) -> Vec<PhigsError> {
    for op in ops {
        client.send(op).await.unwrap();
    }
    client
        .sync()
        .await
        .unwrap()
        .into_iter()
        .filter_map(|answer| answer.outcome.err())
        .collect()
}

/// The one error of `errors`, checked to have `code` and to name `limit`.
fn assert_refused(errors: &[PhigsError], code: ErrorCode, limit: &str) {
    match errors {
        [error] => {
            assert_eq!(error.code, code, "{error}");
            assert!(error.message.contains(limit), "{error}");
        }
        _ => panic!("expected one error naming {limit}, got {errors:?}"),
    }
}

/// Runs `phigsd` with `args` and expects it to exit with an error on
/// stderr, which it returns.
fn phigsd_fails(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_phigsd"))
        .args(args)
        .args(["--backend", "cpu"])
        .env("NO_COLOR", "1")
        .env("RUST_BACKTRACE", "0")
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(!output.status.success(), "phigsd {args:?} started");
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// What the server answers to a raw hello carrying `token`.
async fn handshake_with(port: &str, token: Option<&str>) -> (HandshakeReply, TcpStream) {
    let mut stream = TcpStream::connect(port).await.unwrap();
    let mut hello = MAGIC.to_vec();
    frame::encode_frame(
        &Hello {
            protocol_version: PROTOCOL_VERSION,
            token: token.map(str::to_owned),
            client_name: "intruder".into(),
        },
        &mut hello,
    )
    .unwrap();
    stream.write_all(&hello).await.unwrap();
    let reply = wire::read_message(&mut stream, MAX).await.unwrap().unwrap();
    (reply, stream)
}

async fn closed(stream: &mut TcpStream) -> bool {
    let mut rest = Vec::new();
    matches!(
        tokio::time::timeout(Duration::from_secs(10), stream.read_to_end(&mut rest)).await,
        Ok(Ok(_))
    )
}

/// A daemon whose token file it created itself, with the token.
fn daemon_with_created_token(dir: &Path) -> (Daemon, String) {
    let token_file = dir.join("token");
    let daemon = Daemon::start_with(BackendChoice::Cpu, |command| {
        command
            .arg("--token-file")
            .arg(&token_file)
            .arg("--create-token");
    });
    let token = std::fs::read_to_string(&token_file).unwrap();
    (daemon, token.trim().to_owned())
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn created_token_file_and_unix_socket_are_private() {
    let dir = tempfile::tempdir().unwrap();
    let (daemon, token) = daemon_with_created_token(dir.path());
    assert_eq!(mode_of(&dir.path().join("token")), 0o600);
    // 32 random bytes in hex.
    assert_eq!(token.len(), 64, "{token:?}");
    assert!(token.chars().all(|c| c.is_ascii_hexdigit()), "{token:?}");
    let ServerAddr::Unix(socket) = &daemon.unix else {
        unreachable!()
    };
    assert_eq!(mode_of(socket), 0o600);
    for addr in [&daemon.tcp, &daemon.unix] {
        let options = ClientOptions {
            token: Some(token.clone()),
            ..ClientOptions::default()
        };
        let mut client = Client::connect(addr, options).await.unwrap();
        assert!(client.sync().await.unwrap().is_empty());
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_existing_token_file_is_kept_when_asked_to_create_one() {
    let dir = tempfile::tempdir().unwrap();
    let token_file = dir.path().join("token");
    std::fs::write(&token_file, "kept-token\n").unwrap();
    std::fs::set_permissions(&token_file, std::fs::Permissions::from_mode(0o600)).unwrap();
    let daemon = Daemon::start_with(BackendChoice::Cpu, |command| {
        command
            .arg("--token-file")
            .arg(&token_file)
            .arg("--create-token");
    });
    assert_eq!(
        std::fs::read_to_string(&token_file).unwrap(),
        "kept-token\n"
    );
    let options = ClientOptions {
        token: Some("kept-token".into()),
        ..ClientOptions::default()
    };
    let mut client = Client::connect(&daemon.tcp, options).await.unwrap();
    assert!(client.sync().await.unwrap().is_empty());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn wrong_or_missing_token_is_refused_revealing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (daemon, token) = daemon_with_created_token(dir.path());
    let port = daemon.tcp_port();
    let mut wrong_prefix = token.clone();
    wrong_prefix.replace_range(..1, if token.starts_with('0') { "1" } else { "0" });
    let mut messages = Vec::new();
    for given in [None, Some(""), Some("guess"), Some(wrong_prefix.as_str())] {
        let (reply, mut stream) = handshake_with(&port, given).await;
        match reply {
            HandshakeReply::Refused { error } => {
                assert_eq!(error.code, ErrorCode::HANDSHAKE_REFUSED);
                assert!(!error.message.contains(&token), "{error}");
                messages.push(format!("{}|{}", error.function, error.message));
            }
            HandshakeReply::Welcome(welcome) => panic!("token {given:?} welcomed: {welcome:?}"),
        }
        assert!(closed(&mut stream).await, "token {given:?}: left open");
    }
    // The same words whatever was wrong: no hint of the token's length or
    // whether one was expected.
    assert!(messages.iter().all(|m| m == &messages[0]), "{messages:?}");
    assert_eq!(messages[0], "handshake|authentication failed");
    let (reply, _stream) = handshake_with(&port, Some(&token)).await;
    assert!(matches!(reply, HandshakeReply::Welcome(_)), "{reply:?}");
}

#[test]
fn a_token_file_others_can_read_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let token_file = dir.path().join("token");
    std::fs::write(&token_file, "secret\n").unwrap();
    std::fs::set_permissions(&token_file, std::fs::Permissions::from_mode(0o644)).unwrap();
    let path = token_file.to_str().unwrap();
    let stderr = phigsd_fails(&["--listen", "tcp:127.0.0.1:0", "--token-file", path]);
    assert!(stderr.contains("mode 0644"), "{stderr}");
    assert!(stderr.contains("chmod 600"), "{stderr}");
    assert!(!stderr.contains("secret"), "{stderr}");
}

#[test]
fn an_empty_or_missing_token_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing");
    let stderr = phigsd_fails(&["--token-file", missing.to_str().unwrap()]);
    assert!(stderr.contains("cannot read token file"), "{stderr}");
    assert!(!missing.exists());
    let empty = dir.path().join("empty");
    std::fs::write(&empty, "\n").unwrap();
    std::fs::set_permissions(&empty, std::fs::Permissions::from_mode(0o600)).unwrap();
    let stderr = phigsd_fails(&["--token-file", empty.to_str().unwrap()]);
    assert!(stderr.contains("is empty"), "{stderr}");
}

#[test]
fn no_token_on_a_tcp_address_beyond_loopback_is_refused() {
    let stderr = phigsd_fails(&["--listen", "tcp:0.0.0.0:0"]);
    assert!(stderr.contains("without --token-file"), "{stderr}");
}

#[test]
fn without_a_token_the_daemon_says_it_listens_on_loopback_only() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_phigsd"))
        .args(["--listen", "tcp:127.0.0.1:0", "--backend", "cpu"])
        .env("RUST_LOG", "info")
        .env("NO_COLOR", "1")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let mut before_listening = Vec::new();
    for line in BufReader::new(stderr).lines() {
        let line = line.unwrap();
        if line.contains("listening on") {
            break;
        }
        before_listening.push(line);
    }
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        before_listening
            .iter()
            .any(|l| l.contains("WARN") && l.contains("loopback addresses only")),
        "{before_listening:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn json_logs_are_one_object_a_line_with_the_session_id() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_phigsd"))
        .args(["--listen", "tcp:127.0.0.1:0", "--backend", "cpu"])
        .args(["--log-format", "json"])
        .env("RUST_LOG", "debug")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let (lines_tx, mut lines) = tokio::sync::mpsc::unbounded_channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if lines_tx.send(line).is_err() {
                return;
            }
        }
    });
    let mut seen = Vec::new();
    let addr = loop {
        let line = tokio::time::timeout(Duration::from_secs(30), lines.recv())
            .await
            .unwrap()
            .expect("phigsd exited before listening");
        seen.push(line.clone());
        if let Some(rest) = line.split("listening on ").nth(1) {
            let addr: String = rest.chars().take_while(|c| *c != '"').collect();
            break addr;
        }
    };
    let client = Client::connect(&addr.parse().unwrap(), ClientOptions::default())
        .await
        .unwrap();
    let session = client.welcome().session_id;
    drop(client);
    let ended = loop {
        let line = tokio::time::timeout(Duration::from_secs(30), lines.recv())
            .await
            .unwrap()
            .expect("phigsd exited");
        seen.push(line.clone());
        if line.contains("session ended") {
            break line;
        }
    };
    let _ = child.kill();
    let _ = child.wait();
    for line in &seen {
        let value: serde_json::Value = serde_json::from_str(line).unwrap();
        assert!(value["level"].is_string(), "{line}");
        assert!(value["fields"]["message"].is_string(), "{line}");
    }
    let ended: serde_json::Value = serde_json::from_str(&ended).unwrap();
    assert_eq!(ended["span"]["name"], "session", "{ended}");
    assert_eq!(ended["span"]["session"], session, "{ended}");
}

/// Limits small enough to reach in a test; `phigsd` gets them as flags.
const LIMIT_FLAGS: [(&str, u64); 7] = [
    ("--max-frame-bytes", 4096),
    ("--max-structures", 4),
    ("--max-elements-per-structure", 3),
    ("--max-points-per-primitive", 4),
    ("--max-workstations", 2),
    ("--max-workstation-pixels", 1024),
    ("--max-execute-depth", 1),
];

fn daemon_with_small_limits() -> Daemon {
    Daemon::start_with(BackendChoice::Cpu, |command| {
        for (flag, value) in LIMIT_FLAGS {
            command.arg(flag).arg(value.to_string());
        }
    })
}

/// A client that draws a red square on workstation 7 using every limit to
/// the full (3 elements, 4 points), and checks later it is still there.
async fn witness(daemon: &Daemon) -> Client {
    let mut client = daemon.client(&daemon.unix).await;
    let errors = refusals(
        &mut client,
        script(
            r#"[
        {"open_workstation": {"id": 7, "kind": {"offscreen": {"width": 16, "height": 16}}}},
        {"open_structure": {"id": 70}},
        {"set_interior_style": {"style": "solid"}},
        {"set_interior_colour_index": {"index": 2}},
        {"fill_area3": {"points": [[0.25, 0.25, 0], [0.75, 0.25, 0], [0.75, 0.75, 0], [0.25, 0.75, 0]]}},
        "close_structure",
        {"post_structure": {"workstation": 7, "structure": 70, "priority": 1.0}}
    ]"#,
        ),
    )
    .await;
    assert!(errors.is_empty(), "{errors:?}");
    client
}

async fn witness_still_works(client: &mut Client) {
    let image = client.fetch_image(7, ImageFormat::Rgba8).await.unwrap();
    // The square [0.25, 0.75]^2 covers pixels 4..=11 of 16.
    assert_eq!(rgb_at(&image, 8, 8), [255, 0, 0]);
    assert_eq!(rgb_at(&image, 1, 1), [0, 0, 0]);
    assert!(client.sync().await.unwrap().is_empty());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn limits_given_as_flags_are_announced() {
    let daemon = daemon_with_small_limits();
    let client = daemon.client(&daemon.tcp).await;
    let limits = client.welcome().limits;
    assert_eq!(
        limits,
        Limits {
            max_frame_bytes: 4096,
            max_structures: 4,
            max_elements_per_structure: 3,
            max_points_per_primitive: 4,
            max_workstations: 2,
            max_workstation_pixels: 1024,
            max_execute_depth: 1,
            ..Limits::default()
        }
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn each_limit_exceeded_is_refused_and_others_carry_on() {
    let daemon = daemon_with_small_limits();
    let mut witness = witness(&daemon).await;
    let mut client = daemon.client(&daemon.tcp).await;

    // Structures 70 (the witness's), 1, 2 and 3 are the 4 allowed.
    let errors = refusals(
        &mut client,
        script(
            r#"[{"open_structure": {"id": 1}}, "close_structure",
                {"open_structure": {"id": 2}}, "close_structure",
                {"open_structure": {"id": 3}}, "close_structure",
                {"open_structure": {"id": 4}}]"#,
        ),
    )
    .await;
    assert_refused(&errors, ErrorCode::LIMIT_EXCEEDED, "max_structures");
    // execute_structure creates the structure it names when it is missing.
    let errors = refusals(
        &mut client,
        script(r#"[{"open_structure": {"id": 1}}, {"execute_structure": {"id": 5}}]"#),
    )
    .await;
    assert_refused(&errors, ErrorCode::LIMIT_EXCEEDED, "max_structures");

    // Structure 1 is open and empty: 3 elements fit, a fourth does not, and
    // a polyline of 5 points is refused before it counts.
    let errors = refusals(
        &mut client,
        script(
            r#"[{"polyline3": {"points": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,0]]}},
                {"set_polyline_colour_index": {"index": 1}},
                {"set_polyline_colour_index": {"index": 2}},
                {"set_polyline_colour_index": {"index": 3}}]"#,
        ),
    )
    .await;
    assert_refused(
        &errors,
        ErrorCode::LIMIT_EXCEEDED,
        "max_points_per_primitive",
    );
    let errors = refusals(
        &mut client,
        script(r#"[{"set_polyline_colour_index": {"index": 4}}, "close_structure"]"#),
    )
    .await;
    assert_refused(
        &errors,
        ErrorCode::LIMIT_EXCEEDED,
        "max_elements_per_structure",
    );
    let status = client.inquire_structure_status(1).await.unwrap();
    assert_eq!(status, phigs_client::protocol::StructureStatus::NotEmpty);

    // Workstations: ISO 9592 has its own errors for these, 55 (cannot be
    // opened: the size) and 63 (too many open).
    let errors = refusals(
        &mut client,
        script(
            r#"[{"open_workstation": {"id": 8, "kind": {"offscreen": {"width": 33, "height": 32}}}}]"#,
        ),
    )
    .await;
    assert_refused(&errors, ErrorCode::NO_OPEN_WS, "max_workstation_pixels");
    let errors = refusals(
        &mut client,
        script(
            r#"[{"open_workstation": {"id": 8, "kind": {"offscreen": {"width": 32, "height": 32}}}},
                {"open_workstation": {"id": 9, "kind": {"offscreen": {"width": 1, "height": 1}}}}]"#,
        ),
    )
    .await;
    assert_refused(&errors, ErrorCode::MAX_WS, "max_workstations");

    // A frame over the limit closes that connection only, with a notice.
    let (reply, mut raw) = handshake_with(&daemon.tcp_port(), None).await;
    assert!(matches!(reply, HandshakeReply::Welcome(_)), "{reply:?}");
    raw.write_all(&4097u32.to_le_bytes()).await.unwrap();
    let notice: ServerMessage = wire::read_message(&mut raw, MAX).await.unwrap().unwrap();
    match notice {
        ServerMessage::Event(Event::Closing { error }) => {
            assert_eq!(error.code, ErrorCode::FRAME_TOO_LARGE);
            assert!(error.message.contains("4096"), "{error}");
        }
        other => panic!("expected a closing notice, got {other:?}"),
    }
    assert!(closed(&mut raw).await);

    witness_still_works(&mut witness).await;
    assert!(client.sync().await.unwrap().is_empty());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn traversal_follows_execute_structure_only_to_the_depth_limit() {
    let daemon = daemon_with_small_limits();
    let mut client = daemon.client(&daemon.unix).await;
    // Root 10 (depth 0) executes 11 (depth 1, drawn: the left half red),
    // which executes 12 (depth 2, past the limit of 1: its right half green
    // is not drawn).
    let errors = refusals(
        &mut client,
        script(
            r#"[
        {"open_workstation": {"id": 1, "kind": {"offscreen": {"width": 16, "height": 16}}}},
        {"open_structure": {"id": 12}},
        {"set_interior_style": {"style": "solid"}},
        {"set_interior_colour_index": {"index": 3}},
        {"fill_area3": {"points": [[0.5, 0, 0], [1, 0, 0], [1, 1, 0], [0.5, 1, 0]]}},
        "close_structure",
        {"open_structure": {"id": 11}},
        {"set_interior_style": {"style": "solid"}},
        {"fill_area3": {"points": [[0, 0, 0], [0.5, 0, 0], [0.5, 1, 0], [0, 1, 0]]}},
        {"execute_structure": {"id": 12}},
        "close_structure",
        {"open_structure": {"id": 10}},
        {"set_interior_colour_index": {"index": 2}},
        {"execute_structure": {"id": 11}},
        "close_structure",
        {"post_structure": {"workstation": 1, "structure": 10, "priority": 1.0}}
    ]"#,
        ),
    )
    .await;
    assert!(errors.is_empty(), "{errors:?}");
    let image = client.fetch_image(1, ImageFormat::Rgba8).await.unwrap();
    // Column 4 is in the left half (x = 4.5/16), column 12 in the right.
    assert_eq!(rgb_at(&image, 4, 8), [255, 0, 0]);
    assert_eq!(rgb_at(&image, 12, 8), [0, 0, 0]);
    assert!(client.sync().await.unwrap().is_empty());
}
