//! `phigsd`: the Phigs daemon.

use std::path::PathBuf;

use anyhow::{bail, Context as _};
use clap::Parser;
use phigs_protocol::handshake::Limits;
use phigs_server::durability::{FsyncMode, StateConfig, DEFAULT_SNAPSHOT_EVERY};
use phigs_server::net::ListenAddr;
use phigs_server::render::{BackendChoice, Multisample};
use phigs_server::{Server, ServerConfig};

/// The Phigs retained-mode graphics server.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Where to accept connections: tcp:HOST:PORT or unix:PATH (repeatable).
    /// Default: tcp:127.0.0.1:7311.
    #[arg(long = "listen", value_name = "ADDR")]
    listen: Vec<ListenAddr>,
    /// A file holding the token clients must present. It must not be
    /// readable by group or others (mode 0600). Without a token, TCP
    /// listens on loopback addresses only.
    #[arg(long, value_name = "FILE")]
    token_file: Option<PathBuf>,
    /// Create the token file with a new random token (mode 0600) when it
    /// does not exist.
    #[arg(long, requires = "token_file")]
    create_token: bool,
    /// Renderer: auto (wgpu when an adapter exists, else cpu), wgpu or cpu.
    #[arg(long, default_value = "auto")]
    backend: BackendChoice,
    /// Samples a pixel: 1 (the default: no antialiasing, pictures the same
    /// on every backend) or 4 (4x multisampling in the rotated grid, on
    /// both backends).
    #[arg(long, default_value = "1", value_name = "SAMPLES")]
    multisample: Multisample,
    /// Log lines as human-readable text or as one JSON object a line.
    #[arg(long, default_value = "text", value_name = "FORMAT")]
    log_format: LogFormat,
    #[command(flatten)]
    limits: LimitArgs,
    #[command(flatten)]
    state: StateArgs,
}

/// Where and how the state is kept across restarts.
#[derive(clap::Args, Debug)]
#[command(next_help_heading = "Durability")]
struct StateArgs {
    /// Keep the structure store, hierarchy and workstations in DIR (a
    /// snapshot and a journal), recovered on start. Without it nothing is
    /// kept.
    #[arg(long, value_name = "DIR")]
    state_dir: Option<PathBuf>,
    /// When the journal is fsynced: always (before every reply, so a
    /// completed sync is never lost), batch (after each batch) or never
    /// (left to the OS).
    #[arg(
        long,
        default_value = "batch",
        value_name = "MODE",
        requires = "state_dir"
    )]
    fsync: FsyncMode,
    /// Journal records after which a snapshot is written and the journal
    /// started afresh.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SNAPSHOT_EVERY,
          value_parser = clap::value_parser!(u64).range(1..), requires = "state_dir")]
    snapshot_every: u64,
}

impl StateArgs {
    fn config(&self) -> Option<StateConfig> {
        Some(StateConfig {
            dir: self.state_dir.clone()?,
            fsync: self.fsync,
            snapshot_every: self.snapshot_every,
        })
    }
}

/// How log lines are written to stderr.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum LogFormat {
    /// Human-readable lines.
    Text,
    /// One JSON object a line, for log collectors.
    Json,
}

/// The resource limits, each defaulting to [`Limits::default`].
#[derive(clap::Args, Debug)]
#[command(next_help_heading = "Limits")]
struct LimitArgs {
    /// Longest frame body accepted, in bytes; a longer frame closes the
    /// connection.
    #[arg(long, value_name = "BYTES", default_value_t = Limits::default().max_frame_bytes,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_frame_bytes: u32,
    /// Most structures in the structure store.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_structures,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_structures: u32,
    /// Most elements in one structure.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_elements_per_structure,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_elements_per_structure: u32,
    /// Most points in one output primitive.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_points_per_primitive,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_points_per_primitive: u32,
    /// Most open workstations.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_workstations,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_workstations: u32,
    /// Largest workstation, in pixels (width times height).
    #[arg(long, value_name = "PIXELS", default_value_t = Limits::default().max_workstation_pixels,
          value_parser = clap::value_parser!(u64).range(1..))]
    max_workstation_pixels: u64,
    /// Deepest nesting of execute_structure that traversal follows.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_execute_depth,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_execute_depth: u32,
    /// Most nodes in the data hierarchy, WORLD included.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_nodes,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_nodes: u32,
    /// Most bytes of replies and events waiting to be sent to one session.
    #[arg(long, value_name = "BYTES", default_value_t = Limits::default().max_pending_bytes,
          value_parser = clap::value_parser!(u64).range(1..))]
    max_pending_bytes: u64,
    /// Most sessions open at once.
    #[arg(long, value_name = "N", default_value_t = Limits::default().max_sessions,
          value_parser = clap::value_parser!(u32).range(1..))]
    max_sessions: u32,
}

impl LimitArgs {
    fn limits(&self) -> Limits {
        Limits {
            max_frame_bytes: self.max_frame_bytes,
            max_structures: self.max_structures,
            max_elements_per_structure: self.max_elements_per_structure,
            max_points_per_primitive: self.max_points_per_primitive,
            max_workstations: self.max_workstations,
            max_workstation_pixels: self.max_workstation_pixels,
            max_execute_depth: self.max_execute_depth,
            max_nodes: self.max_nodes,
            max_pending_bytes: self.max_pending_bytes,
            max_sessions: self.max_sessions,
        }
    }
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    init_logging(args.log_format);
    let token = match &args.token_file {
        Some(path) => Some(token::load(path, args.create_token)?),
        None => None,
    };
    let listen = if args.listen.is_empty() {
        vec![ListenAddr::Tcp(
            ([127, 0, 0, 1], ListenAddr::DEFAULT_PORT).into(),
        )]
    } else {
        args.listen.clone()
    };
    for addr in &listen {
        if let ListenAddr::Tcp(tcp) = addr {
            if token.is_none() && !tcp.ip().is_loopback() {
                bail!("refusing to listen on {addr} without --token-file: only loopback addresses may go without a token");
            }
        }
    }
    if token.is_none() {
        tracing::warn!(
            "no --token-file: TCP listens on loopback addresses only, and any local user may connect"
        );
    }
    let runtime = tokio::runtime::Runtime::new().context("cannot start the tokio runtime")?;
    let _entered = runtime.enter();
    let server = Server::start(ServerConfig {
        backend: args.backend,
        multisample: args.multisample,
        token,
        limits: args.limits.limits(),
        state: args.state.config(),
    })?;
    runtime.block_on(serve(server, listen))
}

async fn serve(server: Server, listen: Vec<ListenAddr>) -> anyhow::Result<()> {
    let mut tasks = tokio::task::JoinSet::new();
    for addr in listen {
        match &addr {
            ListenAddr::Tcp(tcp) => {
                let listener = tokio::net::TcpListener::bind(tcp)
                    .await
                    .with_context(|| format!("cannot listen on {addr}"))?;
                tracing::info!("listening on tcp:{}", listener.local_addr()?);
                let server = server.clone();
                tasks.spawn(async move { server.serve_tcp(listener).await });
            }
            ListenAddr::Unix(path) => {
                if path.exists() {
                    std::fs::remove_file(path)
                        .with_context(|| format!("cannot remove stale socket {addr}"))?;
                }
                let listener = bind_private_socket(path)
                    .with_context(|| format!("cannot listen on {addr}"))?;
                tracing::info!("listening on {addr}");
                let server = server.clone();
                tasks.spawn(async move { server.serve_unix(listener).await });
            }
        }
    }
    tokio::select! {
        _ = tokio::signal::ctrl_c() => {
            tracing::info!("interrupted; shutting down");
            Ok(())
        }
        Some(result) = tasks.join_next() => {
            result.context("listener task failed")?.context("listener failed")
        }
    }
}

/// A Unix socket at `path` that only its owner may connect to. It is bound
/// in a new directory only the owner may enter, made mode 0600 there and
/// then moved into place, so that nobody can connect while its mode is still
/// what the umask gave it.
fn bind_private_socket(path: &std::path::Path) -> anyhow::Result<tokio::net::UnixListener> {
    use std::os::unix::fs::{DirBuilderExt as _, PermissionsExt as _};
    let parent = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => std::path::Path::new("."),
    };
    let staging = parent.join(format!(".phigsd-{}", std::process::id()));
    std::fs::DirBuilder::new()
        .mode(0o700)
        .create(&staging)
        .with_context(|| format!("cannot create {}", staging.display()))?;
    let bound = staging.join("socket");
    let result = tokio::net::UnixListener::bind(&bound)
        .map_err(anyhow::Error::from)
        .and_then(|listener| {
            std::fs::set_permissions(&bound, std::fs::Permissions::from_mode(0o600))?;
            std::fs::rename(&bound, path)?;
            Ok(listener)
        });
    let _ = std::fs::remove_file(&bound);
    let _ = std::fs::remove_dir(&staging);
    result
}

fn init_logging(format: LogFormat) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr);
    match format {
        LogFormat::Text => builder.init(),
        LogFormat::Json => builder.json().init(),
    }
}

/// The token file: read, checked to be private, or created.
mod token {
    use std::io::{Read as _, Write as _};
    use std::os::unix::fs::{OpenOptionsExt as _, PermissionsExt as _};
    use std::path::Path;

    use anyhow::{bail, Context as _};

    /// Random bytes in a created token (written as hex).
    const TOKEN_BYTES: usize = 32;

    /// The token in `path`, trimmed. When the file is missing and `create`
    /// is set, a new random token is written to it with mode 0600. A token
    /// file readable or writable by group or others is refused: anyone who
    /// can read it can connect.
    pub fn load(path: &Path, create: bool) -> anyhow::Result<String> {
        if create && !path.exists() {
            return create_new(path);
        }
        let file = std::fs::File::open(path)
            .with_context(|| format!("cannot read token file {}", path.display()))?;
        let mode = file
            .metadata()
            .with_context(|| format!("cannot read token file {}", path.display()))?
            .permissions()
            .mode();
        if mode & 0o077 != 0 {
            bail!(
                "token file {} has mode {:04o}: it must not be accessible to group or others \
                 (chmod 600 {})",
                path.display(),
                mode & 0o7777,
                path.display()
            );
        }
        let mut text = String::new();
        (&file)
            .read_to_string(&mut text)
            .with_context(|| format!("cannot read token file {}", path.display()))?;
        let token = text.trim();
        if token.is_empty() {
            bail!("token file {} is empty", path.display());
        }
        Ok(token.to_owned())
    }

    fn create_new(path: &Path) -> anyhow::Result<String> {
        let mut random = [0u8; TOKEN_BYTES];
        std::fs::File::open("/dev/urandom")
            .and_then(|mut source| source.read_exact(&mut random))
            .context("cannot read random bytes from /dev/urandom")?;
        let token: String = random.iter().map(|byte| format!("{byte:02x}")).collect();
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .mode(0o600)
            .open(path)
            .with_context(|| format!("cannot create token file {}", path.display()))?;
        writeln!(file, "{token}")
            .and_then(|()| file.sync_all())
            .with_context(|| format!("cannot write token file {}", path.display()))?;
        tracing::info!(path = %path.display(), "created a new token file (mode 0600)");
        Ok(token)
    }
}
