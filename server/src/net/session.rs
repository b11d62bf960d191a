//! One client connection: handshake, frame reader, writer task.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

use phigs_protocol::handshake::{HandshakeReply, Hello, Limits, Welcome, MAGIC};
use phigs_protocol::{
    codec, frame, io as wire, ClientMessage, ErrorCode, Event, PhigsError, ServerMessage,
    PROTOCOL_VERSION,
};
use tokio::io::{AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt};
use tokio::sync::mpsc;

use crate::actor::{outbound, Command, Outbound, OutboundReceiver, SessionId};

/// Longest a client may take to send its magic bytes and hello.
const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(10);
/// Largest hello frame accepted.
const MAX_HELLO_BYTES: usize = 64 << 10;

/// What every session of a server shares.
#[derive(Debug)]
pub struct SessionConfig {
    /// The limits announced in the handshake and enforced on frames.
    pub limits: Limits,
    /// The token clients must present, if any.
    pub token: Option<String>,
    /// The source of session identifiers.
    pub next_session: AtomicU64,
    /// Sessions past their handshake and not yet ended, at most
    /// `limits.max_sessions`.
    pub live_sessions: AtomicUsize,
}

/// A place among the `max_sessions` sessions, given back when dropped.
struct SessionSlot(Arc<SessionConfig>);

impl SessionSlot {
    /// Takes a place, if one is free.
    fn take(config: &Arc<SessionConfig>) -> Option<Self> {
        let max = config.limits.max_sessions as usize;
        config
            .live_sessions
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |n| {
                (n < max).then_some(n + 1)
            })
            .ok()
            .map(|_| Self(Arc::clone(config)))
    }
}

impl Drop for SessionSlot {
    fn drop(&mut self) {
        self.0.live_sessions.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Serves one connection until it closes.
pub(crate) async fn serve_connection<S>(
    stream: S,
    config: Arc<SessionConfig>,
    commands: mpsc::Sender<Command>,
) where
    S: AsyncRead + AsyncWrite + Send + 'static,
{
    let (mut reader, mut writer) = tokio::io::split(stream);
    let (session, client_name, _slot) = match tokio::time::timeout(
        HANDSHAKE_TIMEOUT,
        handshake(&mut reader, &mut writer, &config),
    )
    .await
    {
        Ok(Ok(opened)) => opened,
        Ok(Err(error)) => {
            tracing::info!(%error, "handshake refused");
            let reply = HandshakeReply::Refused { error };
            let _ = wire::write_message(&mut writer, &reply).await;
            let _ = writer.shutdown().await;
            return;
        }
        Err(_) => {
            tracing::info!("handshake timed out");
            return;
        }
    };
    tracing::Span::current().record("session", session);

    let (outbound, outbound_rx) = outbound(config.limits.max_pending_bytes);
    let writer_task = tokio::spawn(write_loop(writer, outbound_rx));
    let opened = Command::Open {
        session,
        outbound: outbound.clone(),
        client_name,
    };
    if commands.send(opened).await.is_ok() {
        read_loop(&mut reader, session, &config, &commands, &outbound).await;
        let _ = commands.send(Command::Close { session }).await;
    }
    drop(outbound);
    let _ = writer_task.await;
    tracing::debug!(session, "session ended");
}

/// Runs the handshake; the new session's identifier, its client's name and
/// its place among the sessions.
async fn handshake<R, W>(
    reader: &mut R,
    writer: &mut W,
    config: &Arc<SessionConfig>,
) -> Result<(SessionId, String, SessionSlot), PhigsError>
where
    R: AsyncRead + Unpin,
    W: AsyncWrite + Unpin,
{
    let refuse =
        |message: &str| PhigsError::new(ErrorCode::HANDSHAKE_REFUSED, "handshake", message);
    let mut magic = [0u8; MAGIC.len()];
    reader
        .read_exact(&mut magic)
        .await
        .map_err(|_| refuse("connection closed before the magic bytes"))?;
    if magic != MAGIC {
        return Err(refuse("bad magic bytes: this is not a Phigs client"));
    }
    let hello: Hello = wire::read_message(reader, MAX_HELLO_BYTES)
        .await
        .map_err(|e| refuse(&format!("bad hello frame: {e}")))?
        .ok_or_else(|| refuse("connection closed before the hello frame"))?;
    if hello.protocol_version != PROTOCOL_VERSION {
        return Err(refuse(&format!(
            "protocol version {} is not supported; this server speaks {PROTOCOL_VERSION}",
            hello.protocol_version
        )));
    }
    if let Some(expected) = &config.token {
        let given = hello.token.as_deref().unwrap_or("");
        if !constant_time_eq(given.as_bytes(), expected.as_bytes()) {
            return Err(refuse("authentication failed"));
        }
    }
    let slot = SessionSlot::take(config).ok_or_else(|| {
        PhigsError::new(
            ErrorCode::LIMIT_EXCEEDED,
            "handshake",
            format!(
                "the server already has {} sessions, the most it allows (max_sessions)",
                config.limits.max_sessions
            ),
        )
    })?;
    let session = config.next_session.fetch_add(1, Ordering::Relaxed);
    let welcome = HandshakeReply::Welcome(Welcome {
        server_version: env!("CARGO_PKG_VERSION").to_owned(),
        protocol_version: PROTOCOL_VERSION,
        session_id: session,
        limits: config.limits,
    });
    wire::write_message(writer, &welcome)
        .await
        .map_err(|e| refuse(&format!("cannot send the welcome: {e}")))?;
    writer
        .flush()
        .await
        .map_err(|e| refuse(&format!("cannot send the welcome: {e}")))?;
    tracing::debug!(session, client = %hello.client_name, "session opened");
    Ok((session, hello.client_name, slot))
}

async fn read_loop<R: AsyncRead + Unpin>(
    reader: &mut R,
    session: SessionId,
    config: &SessionConfig,
    commands: &mpsc::Sender<Command>,
    outbound: &Outbound,
) {
    let max = config.limits.max_frame_bytes as usize;
    let mut reader = tokio::io::BufReader::with_capacity(64 << 10, reader);
    let mut body = Vec::new();
    loop {
        // Backpressure and fairness: no more requests while the client is
        // not reading its answers, or while this session already has its
        // share of batches waiting for the actor.
        outbound.ready_for_requests().await;
        match wire::read_frame_into(&mut reader, &mut body, max).await {
            Ok(false) => return,
            Ok(true) => {}
            Err(frame::FrameError::TooLarge { len, max }) => {
                let error = PhigsError::new(
                    ErrorCode::FRAME_TOO_LARGE,
                    "frame",
                    format!("frame of {len} bytes exceeds the maximum of {max} bytes"),
                );
                outbound.send(ServerMessage::Event(Event::Closing { error }));
                return;
            }
            Err(error) => {
                tracing::info!(session, %error, "connection dropped");
                return;
            }
        }
        match codec::decode::<ClientMessage>(&body) {
            Ok(message) => {
                let (batch, atomic) = match message {
                    ClientMessage::Batch(batch) => (batch, false),
                    ClientMessage::AtomicBatch(batch) => (batch, true),
                };
                let command = Command::Batch {
                    session,
                    batch,
                    atomic,
                };
                outbound.batch_queued();
                if commands.send(command).await.is_err() {
                    return;
                }
            }
            Err(e) => {
                let error = PhigsError::new(
                    ErrorCode::MALFORMED_REQUEST,
                    "frame",
                    format!("frame ignored: {e}"),
                );
                outbound.send(ServerMessage::FrameRejected { error });
            }
        }
    }
}

async fn write_loop<W: AsyncWrite + Unpin>(mut writer: W, messages: OutboundReceiver) {
    let mut buf = Vec::new();
    while messages.take(&mut buf).await {
        if writer.write_all(&buf).await.is_err() || writer.flush().await.is_err() {
            return;
        }
        messages.written();
    }
    let _ = writer.shutdown().await;
}

fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}
