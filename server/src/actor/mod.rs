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
mod input_ops;
mod node_display;
mod node_ops;
mod playback;
mod render_thread;
mod structure_ops;
mod window_ops;
mod workstation_ops;

use std::collections::{BTreeMap, HashMap};

use phigs_protocol::handshake::Limits;
use phigs_protocol::{Batch, ServerMessage};
use tokio::sync::mpsc;

use crate::css::StructureStore;
use crate::render::{BackendChoice, Multisample};
use crate::window::Notice;
use crate::workstation::Workstation;

pub use render_thread::{RenderThread, RenderThreadError};

/// A session's identifier, unique for the server's lifetime.
pub type SessionId = u64;

/// Where the actor and the render thread send a session's messages.
pub type Outbound = mpsc::UnboundedSender<ServerMessage>;

/// What sessions ask of the actor.
#[derive(Debug)]
pub enum Command {
    /// A session has completed its handshake.
    Open {
        /// The new session.
        session: SessionId,
        /// Where its messages go.
        outbound: Outbound,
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
            Command::Open { session, outbound } => {
                self.sessions.insert(
                    session,
                    SessionState {
                        outbound: Some(outbound),
                        ..SessionState::default()
                    },
                );
            }
            Command::Batch { session, batch, .. } => {
                for (seq, op) in (batch.first_seq..).zip(batch.ops) {
                    self.apply(session, seq, op);
                }
                self.refresh_windows();
                self.flush_node_edits(session);
            }
            Command::Close { session } => {
                if let Some(state) = self.sessions.remove(&session) {
                    if let Some(id) = state.open_structure {
                        self.open_structures.remove(&id);
                    }
                    self.archive_files.close_session(&state.archive);
                }
            }
        }
    }

    fn send(&self, session: SessionId, message: ServerMessage) {
        let outbound = self
            .sessions
            .get(&session)
            .and_then(|s| s.outbound.as_ref());
        if let Some(outbound) = outbound {
            // A closed receiver means the connection is going away; the
            // message has nobody left to read it.
            let _ = outbound.send(message);
        }
    }
}
