//! `phigs`: run Phigs scripts against a server or an embedded one.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use clap::{Parser, Subcommand};
use phigs_client::bench::{self, BenchConfig};
use phigs_client::bif::plb::{run_verb_file, PlbOptions, Progress};
use phigs_client::protocol::{ImageFormat, Operation, Reply};
use phigs_client::{inspect, script, Client, ClientOptions, ServerAddr};
use tokio::io::DuplexStream;

/// Command-line client of the Phigs graphics server.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Server to use: tcp:HOST:PORT, HOST:PORT or unix:PATH. Without it, an
    /// embedded server runs in this process.
    #[arg(long, global = true, value_name = "ADDR")]
    server: Option<ServerAddr>,
    /// A file holding the server's token.
    #[arg(long, global = true, value_name = "FILE")]
    token_file: Option<PathBuf>,
    /// Renderer of the embedded server: auto, wgpu or cpu.
    #[arg(long, global = true, default_value = "auto")]
    backend: String,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a script and print every reply and error as a JSON line.
    Run {
        /// The script, a JSON array of operations.
        script: PathBuf,
    },
    /// Run a script and write a workstation's picture as PNG.
    Render {
        /// The script, a JSON array of operations.
        script: PathBuf,
        /// Where to write the PNG.
        #[arg(long)]
        out: PathBuf,
        /// The workstation to fetch (default: the first one the script opens).
        #[arg(long)]
        workstation: Option<i32>,
    },
    /// Run a script and print the canonical trace of a workstation's draw
    /// list (one line a primitive, as conformance traces have it). Errors
    /// of the script go to standard error as JSON lines.
    Trace {
        /// The script, a JSON array of operations.
        script: PathBuf,
        /// The workstation to trace (default: the first one the script opens).
        #[arg(long)]
        workstation: Option<i32>,
    },
    /// Build and inspect the server's data hierarchy of node_3D frames.
    Node {
        #[command(subcommand)]
        command: NodeCommand,
    },
    /// Load the server with many sessions at once and report throughput
    /// and latency.
    ///
    /// Each editing session replaces the elements of a structure of its
    /// own, with a sync every --sync-every edits; fetching sessions fetch
    /// the picture of a workstation showing every edited structure;
    /// subscribed sessions follow every structure's changes. The bench's
    /// structures (from --first-structure on) and workstation are deleted
    /// and closed at the end.
    Bench(BenchArgs),
    /// Show the sessions, structures, workstations and nodes of a server,
    /// or one structure's elements.
    Inspect {
        #[command(subcommand)]
        what: Option<InspectCommand>,
    },
    /// Run a GPC Picture Level Benchmark verb file (BIF): each test loop's
    /// frames traversed and rendered on an offscreen workstation, with a
    /// progress bar per test and a final table of frames per second.
    Plb {
        /// The verb file (`*.vrb`, `tests/*.vNN`).
        file: PathBuf,
        /// Write report.json, report.md and the last frame of each test
        /// (test-NN.png) into this directory.
        #[arg(long, value_name = "DIR")]
        report: Option<PathBuf>,
        /// The picture size, instead of the file's (900x720 by default).
        #[arg(long, value_name = "WxH", value_parser = parse_size)]
        size: Option<(u32, u32)>,
        /// Run at most this many frames of each test.
        #[arg(long, value_name = "N")]
        frames_limit: Option<u64>,
    },
    /// Administer a running daemon.
    Admin {
        #[command(subcommand)]
        command: AdminCommand,
    },
}

#[derive(Subcommand, Debug)]
enum AdminCommand {
    /// Make the daemon write a snapshot of its state to its state
    /// directory now and start a new journal (the daemon must run with
    /// --state-dir).
    Snapshot,
}

#[derive(clap::Args, Debug)]
struct BenchArgs {
    /// Editing sessions.
    #[arg(long, default_value_t = 4, value_name = "N")]
    sessions: usize,
    /// Sessions fetching pictures.
    #[arg(long, default_value_t = 0, value_name = "M")]
    fetchers: usize,
    /// Sessions subscribed to structure events.
    #[arg(long, default_value_t = 0, value_name = "S")]
    subscribers: usize,
    /// How long to run, in seconds.
    #[arg(long, default_value_t = 10.0, value_name = "SECONDS")]
    duration: f64,
    /// Edits an editing session sends between two syncs.
    #[arg(long, default_value_t = 64, value_name = "K")]
    sync_every: usize,
    /// Elements in each edited structure.
    #[arg(long, default_value_t = 64, value_name = "N")]
    elements: usize,
    /// The bench's first structure identifier.
    #[arg(long, default_value_t = 900_000, value_name = "ID")]
    first_structure: i32,
    /// The workstation the fetching sessions fetch.
    #[arg(long, default_value_t = 60, value_name = "ID")]
    workstation: i32,
    /// Width and height of that workstation, in pixels.
    #[arg(long, default_value_t = 256, value_name = "PIXELS")]
    picture_size: u32,
    /// Print the report as one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand, Debug)]
enum InspectCommand {
    /// Print a structure's elements as the PHIGS element inquiries give
    /// them: number, type, size and content.
    Structure {
        /// The structure identifier.
        #[arg(allow_negative_numbers = true)]
        id: i32,
    },
}

#[derive(Subcommand, Debug)]
enum NodeCommand {
    /// Build a URDF robot's node hierarchy on the server (one node_create
    /// per node) and print the identifiers and names of the nodes made.
    ///
    /// Each URDF joint becomes a node named after it (fixed: NEUTRAL,
    /// revolute and continuous: rotational JOINT, prismatic: translational
    /// JOINT, floating: FREE) and the root link a NEUTRAL node under
    /// --father; identifiers run from --first-id on, depth first. Nothing is
    /// created if one node is refused. Without --server the nodes go to an
    /// embedded server that ends with this command, so the import is then
    /// only a check of the file.
    #[command(name = "import-urdf")]
    ImportUrdf {
        /// The URDF file.
        file: PathBuf,
        /// The node to build the robot under (0: WORLD).
        #[arg(long, default_value_t = 0, value_name = "ID")]
        father: i32,
        /// The identifier of the root link's node; the others follow.
        #[arg(
            long,
            default_value_t = 1,
            value_name = "N",
            allow_negative_numbers = true
        )]
        first_id: i32,
    },
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(error) => {
            eprintln!("phigs: {error:#}");
            ExitCode::from(2)
        }
    }
}

/// Returns whether every operation succeeded.
fn run(args: Args) -> anyhow::Result<bool> {
    let runtime = tokio::runtime::Runtime::new().context("cannot start the tokio runtime")?;
    runtime.block_on(async {
        match &args.command {
            Command::Run { script } => {
                let ops = load(script)?;
                let mut client = connect(&args).await?;
                let outcomes = script::run(&mut client, ops).await?;
                for outcome in &outcomes {
                    println!("{}", outcome.to_json());
                }
                Ok(outcomes.iter().all(|o| o.result.is_ok()))
            }
            Command::Render {
                script,
                out,
                workstation,
            } => {
                let ops = load(script)?;
                let workstation = workstation.or_else(|| first_workstation(&ops)).unwrap_or(1);
                let mut client = connect(&args).await?;
                let outcomes = script::run(&mut client, ops).await?;
                for outcome in outcomes.iter().filter(|o| o.result.is_err()) {
                    println!("{}", outcome.to_json());
                }
                let image = client.fetch_image(workstation, ImageFormat::Png).await?;
                std::fs::write(out, &image.data)
                    .with_context(|| format!("cannot write {}", out.display()))?;
                eprintln!(
                    "wrote {} ({}x{}, workstation {workstation})",
                    out.display(),
                    image.width,
                    image.height
                );
                Ok(outcomes.iter().all(|o| o.result.is_ok()))
            }
            Command::Trace {
                script,
                workstation,
            } => {
                let ops = load(script)?;
                let workstation = workstation.or_else(|| first_workstation(&ops)).unwrap_or(1);
                let mut client = connect(&args).await?;
                let outcomes = script::run(&mut client, ops).await?;
                for outcome in outcomes.iter().filter(|o| o.result.is_err()) {
                    eprintln!("{}", outcome.to_json());
                }
                let reply = client
                    .request(Operation::InquireTraversalTrace { workstation })
                    .await
                    .with_context(|| format!("cannot trace workstation {workstation}"))?;
                let Reply::Trace { text, .. } = reply else {
                    anyhow::bail!("inquire_traversal_trace was answered with {reply:?}");
                };
                print!("{text}");
                Ok(outcomes.iter().all(|o| o.result.is_ok()))
            }
            Command::Node {
                command:
                    NodeCommand::ImportUrdf {
                        file,
                        father,
                        first_id,
                    },
            } => import_urdf(&args, file, *father, *first_id).await,
            Command::Bench(bench) => run_bench(&args, bench).await,
            Command::Plb {
                file,
                report,
                size,
                frames_limit,
            } => {
                let mut client = connect(&args).await?;
                let options = PlbOptions {
                    size: *size,
                    frames_limit: *frames_limit,
                    ..PlbOptions::default()
                };
                let mut bar = ProgressBar::new();
                let result = run_verb_file(&mut client, file, &options, &mut |p| bar.show(p)).await;
                bar.finish();
                let outcome = result?;
                print!("{}", outcome.table());
                for note in &outcome.notes {
                    eprintln!("note: {note}");
                }
                if let Some(directory) = report {
                    let written = outcome.write(directory).with_context(|| {
                        format!("cannot write the report to {}", directory.display())
                    })?;
                    eprintln!("report: {} files in {}", written.len(), directory.display());
                }
                Ok(true)
            }
            Command::Inspect { what } => {
                let mut client = connect(&args).await?;
                match what {
                    None => print!("{}", inspect::overview(&mut client).await?),
                    Some(InspectCommand::Structure { id }) => {
                        let lines = inspect::structure_elements(&mut client, *id).await?;
                        print!("{}", inspect::element_table(*id, &lines));
                    }
                }
                Ok(true)
            }
            Command::Admin {
                command: AdminCommand::Snapshot,
            } => {
                let mut client = connect(&args).await?;
                match client.request(Operation::AdminSnapshot).await? {
                    Reply::SnapshotWritten { operations, bytes } => {
                        println!("snapshot written: {operations} operations, {bytes} bytes");
                        Ok(true)
                    }
                    other => anyhow::bail!("unexpected reply to admin_snapshot: {other:?}"),
                }
            }
        }
    })
}

/// `phigs node import-urdf`: translates the file first, so that a bad one
/// is refused before any server is contacted.
#[cfg(feature = "embedded")]
async fn import_urdf(args: &Args, file: &Path, father: i32, first_id: i32) -> anyhow::Result<bool> {
    use phigs_client::urdf_import;
    let text =
        std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))?;
    let import = urdf_import::plan(&text, father, first_id)
        .with_context(|| format!("cannot import {}", file.display()))?;
    let mut client = connect(args).await?;
    urdf_import::import(&mut client, &import)
        .await
        .with_context(|| format!("cannot import {}", file.display()))?;
    if args.server.is_none() {
        eprintln!(
            "checked only: the embedded server ends with this command (pass --server ADDR to keep the nodes)"
        );
    }
    println!(
        "robot {}: {} nodes under node {father}",
        import.robot,
        import.nodes.len()
    );
    let kinds: Vec<String> = import.nodes.iter().map(|n| kind_label(&n.kind)).collect();
    let kind_width = kinds.iter().map(String::len).max().unwrap_or(0).max(4);
    println!(
        "{:>11} {:>11}  {:<kind_width$}  name",
        "id", "father", "kind"
    );
    for (node, kind) in import.nodes.iter().zip(&kinds) {
        println!(
            "{:>11} {:>11}  {kind:<kind_width$}  {}",
            node.id, node.father, node.name
        );
    }
    Ok(true)
}

#[cfg(not(feature = "embedded"))]
async fn import_urdf(_: &Args, _: &Path, _: i32, _: i32) -> anyhow::Result<bool> {
    anyhow::bail!("this phigs was built without the embedded feature, which URDF import needs")
}

/// A node type as the import table shows it.
#[cfg(feature = "embedded")]
fn kind_label(kind: &phigs_client::protocol::NodeKindSpec) -> String {
    use phigs_client::protocol::NodeKindSpec;
    match kind {
        NodeKindSpec::Neutral => "neutral".to_owned(),
        NodeKindSpec::Joint {
            translational,
            limits: [lowest, highest],
        } => {
            let motion = if *translational {
                "translational"
            } else {
                "rotational"
            };
            format!("joint {motion} [{lowest}, {highest}]")
        }
        NodeKindSpec::Free { scalable: true } => "free scalable".to_owned(),
        NodeKindSpec::Free { scalable: false } => "free".to_owned(),
        other => format!("{other:?}"),
    }
}

/// `phigs bench`: every session connects as `connect` would, to the same
/// embedded server when there is no --server.
async fn run_bench(args: &Args, bench_args: &BenchArgs) -> anyhow::Result<bool> {
    let duration = std::time::Duration::try_from_secs_f64(bench_args.duration)
        .context("--duration must be a number of seconds")?;
    let config = BenchConfig {
        editors: bench_args.sessions,
        fetchers: bench_args.fetchers,
        subscribers: bench_args.subscribers,
        duration,
        sync_every: bench_args.sync_every,
        elements: bench_args.elements,
        first_structure: bench_args.first_structure,
        workstation: bench_args.workstation,
        picture_size: bench_args.picture_size,
    };
    let mut options = options(args)?;
    options.client_name = "phigs bench".to_owned();
    let report = match &args.server {
        Some(addr) => {
            let addr = addr.clone();
            bench::run(&config, move || {
                let (addr, options) = (addr.clone(), options.clone());
                async move { Client::connect(&addr, options).await }
            })
            .await?
        }
        None => {
            let connect_in_process = embedded_server(&args.backend)?;
            bench::run(&config, move || {
                let stream = connect_in_process();
                let options = options.clone();
                async move { Client::over_stream(stream, options).await }
            })
            .await?
        }
    };
    if bench_args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print!("{}", report.table());
    }
    Ok(report.errors == 0)
}

fn options(args: &Args) -> anyhow::Result<ClientOptions> {
    let token = match &args.token_file {
        Some(path) => Some(
            std::fs::read_to_string(path)
                .with_context(|| format!("cannot read token file {}", path.display()))?
                .trim()
                .to_owned(),
        ),
        None => None,
    };
    Ok(ClientOptions {
        token,
        client_name: "phigs".to_owned(),
        ..ClientOptions::default()
    })
}

async fn connect(args: &Args) -> anyhow::Result<Client> {
    let options = options(args)?;
    match &args.server {
        Some(addr) => Client::connect(addr, options)
            .await
            .with_context(|| format!("cannot connect to {addr}")),
        None => {
            let connect_in_process = embedded_server(&args.backend)?;
            Ok(Client::over_stream(connect_in_process(), options).await?)
        }
    }
}

/// Starts a server in this process, on the current tokio runtime; the
/// function returned makes a connection to it.
#[cfg(feature = "embedded")]
fn embedded_server(backend: &str) -> anyhow::Result<impl Fn() -> DuplexStream> {
    use phigs_server::{Server, ServerConfig};
    let backend = backend.parse().map_err(anyhow::Error::msg)?;
    let server = Server::start(ServerConfig {
        backend,
        ..ServerConfig::default()
    })
    .context("cannot start the embedded server")?;
    eprintln!("embedded server, renderer {}", server.renderer_name());
    Ok(move || server.connect_in_process())
}

#[cfg(not(feature = "embedded"))]
fn embedded_server(_backend: &str) -> anyhow::Result<fn() -> DuplexStream> {
    anyhow::bail!("this phigs was built without the embedded server: pass --server ADDR")
}

/// `WxH` as a picture size.
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (width, height) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("{text:?} is not WxH"))?;
    let dimension = |part: &str| {
        part.parse::<u32>()
            .ok()
            .filter(|&value| value > 0)
            .ok_or_else(|| format!("{part:?} is not a positive whole number of pixels"))
    };
    Ok((dimension(width)?, dimension(height)?))
}

/// One line on standard error per test, redrawn in place as frames finish
/// when standard error is a terminal.
struct ProgressBar {
    terminal: bool,
    open: bool,
}

impl ProgressBar {
    const WIDTH: u64 = 30;

    fn new() -> Self {
        Self {
            terminal: std::io::stderr().is_terminal(),
            open: false,
        }
    }

    fn show(&mut self, progress: Progress) {
        match progress {
            Progress::TestStarted { number, frames } => {
                self.finish();
                if !self.terminal {
                    eprintln!("test {number}: {frames} frames");
                }
                self.open = true;
            }
            Progress::Frame {
                number,
                frame,
                frames,
            } if self.terminal => {
                let filled = (frame * Self::WIDTH)
                    .checked_div(frames)
                    .unwrap_or(Self::WIDTH);
                let bar: String = (0..Self::WIDTH)
                    .map(|i| if i < filled { '#' } else { '.' })
                    .collect();
                eprint!("\rtest {number}: [{bar}] {frame}/{frames} frames");
            }
            Progress::Frame { .. } => {}
        }
    }

    fn finish(&mut self) {
        if self.open && self.terminal {
            eprintln!();
        }
        self.open = false;
    }
}

fn load(path: &Path) -> anyhow::Result<Vec<Operation>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    script::parse(&text).with_context(|| format!("in {}", path.display()))
}

fn first_workstation(ops: &[Operation]) -> Option<i32> {
    ops.iter().find_map(|op| match op {
        Operation::OpenWorkstation { id, .. } => Some(*id),
        _ => None,
    })
}
