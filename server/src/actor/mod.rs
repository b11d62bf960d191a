//! The state actor: the one owner of the structure store and workstations.
//!
//! Sessions send [`Command`]s over a bounded channel; the actor applies them
//! one at a time, in arrival order, as one task of the server's tokio
//! runtime. Being a task, not a thread, lets a session's read, the actor's
//! work and the session's write run one after the other on the same worker
//! thread with no thread wake-ups in between, which is most of a `sync`
//! round trip. Every operation
//! is validated in full before anything changes, so a refused operation
//! leaves the state as it was and the session gets a [`ServerMessage::Error`]
//! with the request's sequence number. Pictures are rendered off the actor
//! by the [`RenderThread`], which answers the session directly.

mod apply;
mod archive_ops;
mod atomic;
mod durable;
mod input_ops;
mod node_display;
mod node_ops;
mod outbound;
mod playback;
mod render_thread;
mod session_ops;
mod state_export;
mod structure_ops;
mod window_ops;
mod workstation_ops;

use std::collections::{BTreeMap, BTreeSet, HashMap};

use phigs_protocol::handshake::Limits;
use phigs_protocol::{Batch, ServerMessage, Topic};
use tokio::sync::mpsc;

use crate::css::StructureStore;
use crate::render::{BackendChoice, Multisample};
use crate::window::Notice;
use crate::workstation::Workstation;

pub use durable::Recovery;
pub use outbound::{outbound, Outbound, OutboundReceiver, MAX_BATCHES_WAITING};
pub use render_thread::{RenderThread, RenderThreadError};

/// A session's identifier, unique for the server's lifetime.
pub type SessionId = u64;

/// What sessions ask of the actor.
#[derive(Debug)]
pub enum Command {
    /// A session has completed its handshake.
    Open {
        /// The new session.
        session: SessionId,
        /// Where its messages go.
        outbound: Outbound,
        /// The name its client gave in the handshake.
        client_name: String,
    },
    /// Operations from a session, applied in order.
    Batch {
        /// The sending session.
        session: SessionId,
        /// The operations.
        batch: Batch,
        /// Whether they apply all or none.
        atomic: bool,
    },
    /// The session's connection has ended; its open structure is closed.
    Close {
        /// The session that ended.
        session: SessionId,
    },
}

/// A session's PHIGS state list.
#[derive(Debug, Default)]
struct SessionState {
    outbound: Option<Outbound>,
    open_structure: Option<i32>,
    element_pointer: usize,
    edit_mode: phigs_protocol::EditMode,
    archive: archive_ops::SessionArchives,
    /// Whether the session gets `Event::NodesChanged`.
    node_events: bool,
    /// The name its client gave in the handshake.
    client_name: String,
    /// What it follows, but the nodes (`node_events`).
    topics: BTreeSet<Topic>,
    /// Operations it sent that were applied.
    operations_applied: u64,
}

/// The actor's state.
pub struct Actor {
    store: StructureStore,
    workstations: BTreeMap<i32, Workstation>,
    sessions: HashMap<SessionId, SessionState>,
    open_structures: HashMap<i32, SessionId>,
    archive_files: archive_ops::ArchiveFiles,
    /// The data hierarchy of node_3D frames, shared by every session.
    nodes: node_ops::Nodes,
    /// The keyframe animation of the hierarchy and its player.
    playback: playback::Playback,
    limits: Limits,
    render: RenderThread,
    /// Changes with every operation that may change the store or a
    /// workstation table (every one that expects no reply), so that a
    /// deferring workstation can tell cheaply that its picture is still
    /// correct.
    model_version: u64,
    /// The backend window workstations are drawn with, and its sampling.
    window_renderer: (BackendChoice, Multisample),
    /// The windows of window workstations, by workstation.
    windows: HashMap<i32, window_ops::WindowWorkstation>,
    /// Where windows report what the user did to them.
    notices: mpsc::UnboundedSender<Notice>,
    /// The other end, taken by [`Actor::run`].
    notice_receiver: Option<mpsc::UnboundedReceiver<Notice>>,
    /// The workstations the batch being applied changed, for
    /// `Event::WorkstationChanged`.
    workstation_changes: BTreeMap<i32, phigs_protocol::WorkstationChange>,
    /// While an atomic batch is applied: what it will answer once it
    /// commits.
    atomic: Option<atomic::Held>,
    /// The journal, when the server keeps its state (`--state-dir`).
    durable: Option<durable::Durable>,
}

impl Actor {
    /// An actor with an empty store that renders through `render`, and
    /// draws window workstations with a renderer of `window_renderer`'s
    /// backend and sampling (those of `render`, so that a window shows what
    /// `fetch_image` returns).
    pub fn new(
        limits: Limits,
        render: RenderThread,
        window_renderer: (BackendChoice, Multisample),
    ) -> Self {
        let (notices, notice_receiver) = mpsc::unbounded_channel();
        Self {
            store: StructureStore::default(),
            workstations: BTreeMap::new(),
            sessions: HashMap::new(),
            open_structures: HashMap::new(),
            archive_files: archive_ops::ArchiveFiles::default(),
            nodes: node_ops::Nodes::default(),
            playback: playback::Playback::default(),
            limits,
            render,
            model_version: 0,
            window_renderer,
            windows: HashMap::new(),
            notices,
            notice_receiver: Some(notice_receiver),
            durable: None,
            workstation_changes: BTreeMap::new(),
            atomic: None,
        }
    }

    /// Applies commands, and what users do to windows, until every sender
    /// of commands is gone; plays keyframe frames while the animation
    /// plays.
    pub async fn run(mut self, mut commands: mpsc::Receiver<Command>) {
        let Some(mut notices) = self.notice_receiver.take() else {
            return;
        };
        let mut frames =
            tokio::time::interval(std::time::Duration::from_secs_f64(playback::FRAME_INTERVAL));
        frames.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
        loop {
            tokio::select! {
                command = commands.recv() => match command {
                    Some(command) => self.handle(command),
                    None => break,
                },
                Some(notice) = notices.recv() => self.handle_notice(notice),
                _ = frames.tick(), if self.playback.frames_due() => self.play_frame(),
            }
        }
    }

    /// Applies one command.
    pub fn handle(&mut self, command: Command) {
        match command {
            Command::Open {
                session,
                outbound,
                client_name,
            } => self.open_session(session, outbound, client_name),
            Command::Batch {
                session,
                batch,
                atomic,
            } => {
                let applied = if atomic {
                    self.apply_atomic(session, batch)
                } else {
                    for (seq, op) in (batch.first_seq..).zip(batch.ops) {
                        self.apply(session, seq, op);
                    }
                    true
                };
                if applied {
                    self.journal_commit();
                    self.refresh_windows();
                    self.flush_events(session);
                } else {
                    self.journal_discard();
                }
                if let Some(outbound) = self
                    .sessions
                    .get(&session)
                    .and_then(|s| s.outbound.as_ref())
                {
                    outbound.batch_done();
                }
            }
            Command::Close { session } => {
                let open = self.sessions.get(&session).and_then(|s| s.open_structure);
                if open.is_some() {
                    self.journal_record(session, &phigs_protocol::Operation::CloseStructure);
                }
                self.close_session(session);
                self.journal_commit();
            }
        }
    }

    fn send(&mut self, session: SessionId, message: ServerMessage) {
        if let Some(held) = self.atomic.as_mut() {
            if held.session == session {
                held.messages.push(message);
                return;
            }
        }
        self.journal_before_reply();
        let outbound = self
            .sessions
            .get(&session)
            .and_then(|s| s.outbound.as_ref());
        if let Some(outbound) = outbound {
            outbound.send(message);
        }
    }
}
