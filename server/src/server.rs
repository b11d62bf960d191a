//! [`Server`]: the actor, the render thread and the sessions, started
//! together.

use std::io;
use std::sync::atomic::{AtomicU64, AtomicUsize};
use std::sync::Arc;

use phigs_protocol::handshake::Limits;
use tokio::io::{AsyncRead, AsyncWrite, DuplexStream};
use tokio::net::{TcpListener, UnixListener};
use tokio::sync::mpsc;
use tracing::Instrument as _;

use crate::actor::{Actor, Command, RenderThread, RenderThreadError};
use crate::durability::StateConfig;
use crate::net::{serve_connection, SessionConfig};
use crate::render::{BackendChoice, Multisample};

/// Commands queued for the actor before senders wait: a session flooding the
/// actor is slowed down here, which in turn stops it reading its socket.
const COMMAND_QUEUE: usize = 1024;
/// Buffer of each direction of an in-process connection, in bytes.
const IN_PROCESS_BUFFER: usize = 1 << 20;

/// How a server is set up.
#[derive(Clone, Debug)]
pub struct ServerConfig {
    /// Resource limits, announced to every client.
    pub limits: Limits,
    /// Which renderer to use.
    pub backend: BackendChoice,
    /// How many samples the renderer takes of each pixel (off by default,
    /// for pictures that are the same on every backend).
    pub multisample: Multisample,
    /// The token clients must present in their hello, if any.
    pub token: Option<String>,
    /// Where and how the server keeps its state across restarts
    /// (`--state-dir`); none keeps nothing.
    pub state: Option<StateConfig>,
}

impl Default for ServerConfig {
    fn default() -> Self {
        Self {
            limits: Limits::default(),
            backend: BackendChoice::Auto,
            multisample: Multisample::Off,
            token: None,
            state: None,
        }
    }
}

/// Why a server could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The render thread or its renderer could not start.
    #[error(transparent)]
    Render(#[from] RenderThreadError),
    /// The state directory could not be read or written.
    #[error("state directory: {0}")]
    State(#[source] io::Error),
    /// There was no tokio runtime to run the actor on.
    #[error("a server must be started from within a tokio runtime")]
    NoRuntime,
}

/// A running server. Cloning gives another handle to the same server; it
/// stops when the last handle and the last connection are gone.
#[derive(Clone)]
pub struct Server {
    commands: mpsc::Sender<Command>,
    sessions: Arc<SessionConfig>,
    renderer: Arc<str>,
}

impl Server {
    /// Starts the render thread and the actor, which runs as a task of the
    /// current tokio runtime: call it from within one (`Runtime::enter` or an
    /// async context).
    pub fn start(config: ServerConfig) -> Result<Self, StartError> {
        let runtime = tokio::runtime::Handle::try_current().map_err(|_| StartError::NoRuntime)?;
        let render = RenderThread::spawn(config.backend, config.multisample)?;
        let renderer: Arc<str> = render.name().into();
        tracing::info!(renderer = %renderer, "renderer ready");
        let (commands, receiver) = mpsc::channel(COMMAND_QUEUE);
        let mut actor = Actor::new(config.limits, render, (config.backend, config.multisample));
        if let Some(state) = config.state {
            let dir = state.dir.display().to_string();
            let recovery = actor.recover(state).map_err(StartError::State)?;
            tracing::info!(
                %dir,
                snapshot_records = recovery.snapshot_records,
                journal_records = recovery.journal_records,
                "state recovered"
            );
        }
        runtime.spawn(actor.run(receiver));
        Ok(Self {
            commands,
            sessions: Arc::new(SessionConfig {
                limits: config.limits,
                token: config.token,
                next_session: AtomicU64::new(1),
                live_sessions: AtomicUsize::new(0),
            }),
            renderer,
        })
    }

    /// The renderer in use, with its adapter.
    pub fn renderer_name(&self) -> &str {
        &self.renderer
    }

    /// The limits this server enforces.
    pub fn limits(&self) -> Limits {
        self.sessions.limits
    }

    /// Serves one connection on a task of the current tokio runtime.
    pub fn serve_stream<S>(&self, stream: S)
    where
        S: AsyncRead + AsyncWrite + Send + 'static,
    {
        // Every log line of the connection carries its session id, once the
        // handshake has assigned one.
        let span = tracing::info_span!("session", session = tracing::field::Empty);
        tokio::spawn(
            serve_connection(stream, Arc::clone(&self.sessions), self.commands.clone())
                .instrument(span),
        );
    }

    /// Connects in-process: the returned stream speaks the same protocol as
    /// a socket, through the same session code. Needs a tokio runtime.
    pub fn connect_in_process(&self) -> DuplexStream {
        let (client, server) = tokio::io::duplex(IN_PROCESS_BUFFER);
        self.serve_stream(server);
        client
    }

    /// Accepts TCP connections until the listener fails.
    pub async fn serve_tcp(&self, listener: TcpListener) -> io::Result<()> {
        loop {
            let (stream, peer) = listener.accept().await?;
            stream.set_nodelay(true)?;
            tracing::debug!(%peer, "tcp connection");
            self.serve_stream(stream);
        }
    }

    /// Accepts Unix socket connections until the listener fails.
    pub async fn serve_unix(&self, listener: UnixListener) -> io::Result<()> {
        loop {
            let (stream, _) = listener.accept().await?;
            self.serve_stream(stream);
        }
    }
}
