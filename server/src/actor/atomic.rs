//! Atomic batches: every operation applies, or none does.
//!
//! Before an atomic batch the actor saves a savepoint: clones of the
//! structure store, the workstations, the data hierarchy, the animation,
//! the open-structure table and the state lists of the sessions. A clone
//! of the store copies each structure's element list, but an element's
//! bulk data (points, lists, blobs) is shared through `Arc`, so the cost
//! is a few words per element and per structure, paid once per atomic
//! batch, with no cost on the path of ordinary batches. While the batch
//! runs, what it answers (replies, errors, warnings, pictures to render)
//! is held. If an operation is refused, the savepoint is put back, that
//! operation's error is sent and every other operation of the batch that
//! expects an answer gets [`ErrorCode::ROLLED_BACK`]; nothing of it is
//! sent to other sessions and no window is refreshed. Otherwise the held
//! answers are sent once the batch has committed.
//!
//! What cannot be put back is refused inside an atomic batch (so the batch
//! rolls back): archive file operations that open, close or write files,
//! opening or closing a window workstation, and `admin_snapshot`.

use std::collections::{BTreeMap, HashMap};

use phigs_protocol::{Batch, ErrorCode, Operation, PhigsError, ServerMessage, WorkstationType};

use super::render_thread::RenderJob;
use super::session_ops::{SessionSaved, SessionSnapshot};
use super::{archive_ops, node_ops, playback, Actor, SessionId};
use crate::css::StructureStore;
use crate::workstation::Workstation;

/// What an atomic batch being applied will answer once it commits.
pub(super) struct Held {
    /// The session applying it.
    pub(super) session: SessionId,
    /// Its replies, errors and warnings, in order.
    pub(super) messages: Vec<ServerMessage>,
    /// Its pictures to render.
    pub(super) renders: Vec<RenderJob>,
}

/// The state an atomic batch may change, as it was before the batch.
struct Savepoint {
    store: StructureStore,
    workstations: BTreeMap<i32, Workstation>,
    nodes: node_ops::Nodes,
    playback: playback::Playback,
    open_structures: HashMap<i32, SessionId>,
    sessions: SessionSnapshot,
}

impl Actor {
    /// Applies `batch` all or none; returns whether it committed.
    pub(super) fn apply_atomic(&mut self, session: SessionId, batch: Batch) -> bool {
        let savepoint = self.savepoint();
        self.atomic = Some(Held {
            session,
            messages: Vec::new(),
            renders: Vec::new(),
        });
        let mut failed = None;
        let mut expecting = Vec::new();
        for (seq, op) in (batch.first_seq..).zip(batch.ops) {
            if failed.is_some() {
                if op.expects_reply() {
                    expecting.push((seq, op.name()));
                }
                continue;
            }
            let name = op.name();
            if op.expects_reply() {
                expecting.push((seq, name));
            }
            if let Some(why) = self.irreversible(&op) {
                let error = PhigsError::new(ErrorCode::BAD_ARGUMENT, name, why);
                failed = Some(ServerMessage::Error { seq, error });
            } else if !self.apply(session, seq, op) {
                failed = self.atomic.as_mut().and_then(|held| held.messages.pop());
            }
        }
        let held = self.atomic.take();
        match (failed, held) {
            (None, Some(held)) => {
                for message in held.messages {
                    self.send(session, message);
                }
                for job in held.renders {
                    self.render.submit(job);
                }
                true
            }
            (failed, _) => {
                self.restore(savepoint);
                self.journal_discard();
                self.discard_events();
                let failed_seq = match &failed {
                    Some(ServerMessage::Error { seq, .. }) => Some(*seq),
                    _ => None,
                };
                let because = failed_seq.map_or_else(
                    || "an operation of the atomic batch was refused".to_owned(),
                    |seq| format!("operation {seq} of the atomic batch was refused"),
                );
                let mut answers: Vec<(u64, ServerMessage)> = expecting
                    .into_iter()
                    .filter(|&(seq, _)| Some(seq) != failed_seq)
                    .map(|(seq, name)| {
                        let error = PhigsError::new(
                            ErrorCode::ROLLED_BACK,
                            name,
                            format!("not applied: {because}"),
                        );
                        (seq, ServerMessage::Error { seq, error })
                    })
                    .collect();
                if let (Some(seq), Some(message)) = (failed_seq, failed) {
                    answers.push((seq, message));
                }
                answers.sort_by_key(|&(seq, _)| seq);
                for (_, message) in answers {
                    self.send(session, message);
                }
                false
            }
        }
    }

    /// Hands `job` to the render thread, or holds it while `session`
    /// applies an atomic batch.
    pub(super) fn submit_render(&mut self, session: SessionId, job: RenderJob) {
        match self.atomic.as_mut() {
            Some(held) if held.session == session => held.renders.push(job),
            _ => self.render.submit(job),
        }
    }

    /// Why `op` cannot be part of an atomic batch, if it cannot.
    fn irreversible(&self, op: &Operation) -> Option<String> {
        let refused = match op {
            op if archive_ops::changes_archive_state_only(op) => true,
            Operation::AdminSnapshot => true,
            Operation::OpenWorkstation { kind, .. } => {
                matches!(kind, WorkstationType::Window { .. })
            }
            Operation::CloseWorkstation { id } => self.windows.contains_key(id),
            _ => false,
        };
        refused.then(|| {
            format!(
                "{} cannot be undone, so an atomic batch may not contain it",
                op.name()
            )
        })
    }

    fn savepoint(&self) -> Savepoint {
        Savepoint {
            store: self.store.clone(),
            workstations: self.workstations.clone(),
            nodes: self.nodes.clone(),
            playback: self.playback.clone(),
            open_structures: self.open_structures.clone(),
            sessions: self
                .sessions
                .iter()
                .map(|(&id, state)| {
                    let saved = SessionSaved {
                        open_structure: state.open_structure,
                        element_pointer: state.element_pointer,
                        edit_mode: state.edit_mode,
                        node_events: state.node_events,
                        topics: state.topics.clone(),
                    };
                    (id, saved)
                })
                .collect(),
        }
    }

    fn restore(&mut self, savepoint: Savepoint) {
        self.store = savepoint.store;
        self.workstations = savepoint.workstations;
        self.nodes = savepoint.nodes;
        self.playback = savepoint.playback;
        self.open_structures = savepoint.open_structures;
        for (id, saved) in savepoint.sessions {
            if let Some(state) = self.sessions.get_mut(&id) {
                state.open_structure = saved.open_structure;
                state.element_pointer = saved.element_pointer;
                state.edit_mode = saved.edit_mode;
                state.node_events = saved.node_events;
                state.topics = saved.topics;
            }
        }
        self.model_version = self.model_version.wrapping_add(1);
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use phigs_protocol::handshake::Limits;

    use super::*;
    use crate::actor::{outbound, Command, RenderThread};
    use crate::render::{BackendChoice, Multisample};

    #[tokio::test]
    async fn a_refused_operation_rolls_the_batch_back() {
        let choice = (BackendChoice::Cpu, Multisample::Off);
        let render = RenderThread::spawn(choice.0, choice.1).unwrap();
        let mut actor = Actor::new(Limits::default(), render, choice);
        let (tx, rx) = outbound(1 << 20);
        actor.handle(Command::Open {
            session: 1,
            outbound: tx,
            client_name: "test".to_owned(),
        });
        let ops = vec![
            Operation::OpenStructure { id: 1 },
            Operation::InquireOpenStructure,
            Operation::AdminSnapshot,
        ];
        actor.handle(Command::Batch {
            session: 1,
            batch: Batch { first_seq: 1, ops },
            atomic: true,
        });
        assert!(actor.store.is_empty());
        let mut buf = Vec::new();
        assert!(rx.take(&mut buf).await);
        let mut messages = Vec::new();
        let mut bytes = &buf[..];
        while let [a, b, c, d, rest @ ..] = bytes {
            let len = u32::from_le_bytes([*a, *b, *c, *d]) as usize;
            let message: ServerMessage = phigs_protocol::codec::decode(&rest[..len]).unwrap();
            messages.push(message);
            bytes = &rest[len..];
        }
        let codes: Vec<(u64, ErrorCode)> = messages
            .iter()
            .map(|message| match message {
                ServerMessage::Error { seq, error } => (*seq, error.code),
                other => panic!("only errors: {other:?}"),
            })
            .collect();
        assert_eq!(
            codes,
            vec![(2, ErrorCode::ROLLED_BACK), (3, ErrorCode::BAD_ARGUMENT)]
        );
        assert_eq!(actor.session_state(1).open_structure, None);
        assert!(actor.open_structures.is_empty());
    }
}
