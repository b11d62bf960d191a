//! The actor's side of durability (see [`crate::durability`]): which
//! applied operations are journaled, the journal calls of a batch, the
//! snapshot and the recovery on start.
//!
//! Every applied operation that changes the state is journaled: editing
//! and control operations, the session-state ones (`open_structure`,
//! `set_element_pointer`, `set_edit_mode`, ...) and `node_solve_ik`, which
//! leaves the hierarchy at its last configuration. Not journaled: pure
//! inquiries, `fetch_image`, subscriptions, `node_play` (playback resumes
//! paused), the archive operations (archive files are outside the state;
//! a retrieval instead writes a snapshot at the end of the batch) and
//! `admin_snapshot` itself. A session that ends with a structure open has
//! a `close_structure` journaled for it. Without a state directory every
//! call is a no-op.

use std::io;

use phigs_protocol::{ErrorCode, Operation, Reply};

use super::apply::{Failure, Outcome};
use super::{archive_ops, Actor, Command, SessionId};
use crate::durability::{self, FsyncMode, Journal, Mark, StateConfig};

/// The session the snapshot's state operations are applied as.
const SNAPSHOT_SESSION: SessionId = 0;

/// The journal of an actor that keeps its state.
#[derive(Debug)]
pub(super) struct Durable {
    journal: Journal,
    /// Whether the batch being applied changed the state in a way the
    /// journal cannot replay, so that it ends with a snapshot.
    snapshot_wanted: bool,
}

/// What [`Actor::journal_record`] did, for [`Actor::journal_refused`] to
/// undo.
#[derive(Clone, Copy, Debug)]
pub(super) struct JournalMark(Option<(Mark, bool)>);

/// How an applied operation is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Keeping {
    /// As a journal record.
    Record,
    /// By a snapshot at the end of the batch.
    Snapshot,
    /// Not at all: it changes nothing that survives the daemon.
    Nothing,
}

fn keeping(op: &Operation) -> Keeping {
    match op {
        Operation::RetrieveStructures { .. }
        | Operation::RetrieveStructureNetworks { .. }
        | Operation::RetrieveAllStructures { .. } => Keeping::Snapshot,
        op if archive_ops::changes_archive_state_only(op) => Keeping::Nothing,
        Operation::Subscribe { .. }
        | Operation::Unsubscribe { .. }
        | Operation::SubscribeNodeEvents { .. }
        | Operation::NodePlay { .. } => Keeping::Nothing,
        Operation::NodeSolveIk { .. } => Keeping::Record,
        op if op.expects_reply() => Keeping::Nothing,
        _ => Keeping::Record,
    }
}

/// What a recovery found in the state directory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Recovery {
    /// Records of the snapshot applied.
    pub snapshot_records: usize,
    /// Records of the journal replayed.
    pub journal_records: usize,
}

impl Actor {
    /// Recovers the state kept in `config.dir` (the snapshot, then the
    /// journal up to its first bad record) into this actor, which must be
    /// new, and keeps the state there from now on.
    pub fn recover(&mut self, config: StateConfig) -> io::Result<Recovery> {
        let stored = durability::load(&config.dir)?;
        let recovery = Recovery {
            snapshot_records: stored.snapshot.len(),
            journal_records: stored.journal.len(),
        };
        let mut sessions = std::collections::BTreeSet::new();
        for (seq, (session, op)) in (0..).zip(stored.snapshot.into_iter().chain(stored.journal)) {
            sessions.insert(session);
            self.apply(session, seq, op);
        }
        for session in sessions {
            self.handle(Command::Close { session });
        }
        self.nodes.edited.clear();
        let journal_records = recovery.journal_records as u64;
        let mut journal = Journal::open(config, stored.generation, journal_records)?;
        if journal_records > 0 {
            let records = self.snapshot_records();
            journal.snapshot(&records)?;
        }
        self.durable = Some(Durable {
            journal,
            snapshot_wanted: false,
        });
        Ok(recovery)
    }

    /// Buffers the record of `op`, about to be applied by `session`, if it
    /// is one the journal keeps.
    pub(super) fn journal_record(&mut self, session: SessionId, op: &Operation) -> JournalMark {
        let Some(durable) = &mut self.durable else {
            return JournalMark(None);
        };
        let wanted = durable.snapshot_wanted;
        match keeping(op) {
            Keeping::Record => JournalMark(Some((durable.journal.record(session, op), wanted))),
            Keeping::Snapshot => {
                durable.snapshot_wanted = true;
                JournalMark(None)
            }
            Keeping::Nothing => JournalMark(None),
        }
    }

    /// Takes back the record of an operation that was refused.
    pub(super) fn journal_refused(&mut self, mark: JournalMark) {
        if let (Some(durable), JournalMark(Some((mark, wanted)))) = (&mut self.durable, mark) {
            durable.journal.take_back(mark);
            durable.snapshot_wanted = wanted;
        }
    }

    /// The end of a batch: writes its records, fsyncs them unless the mode
    /// is `never`, and writes a snapshot when one is due.
    pub(super) fn journal_commit(&mut self) {
        let Some(durable) = &mut self.durable else {
            return;
        };
        let written =
            durable
                .journal
                .write_pending()
                .and_then(|()| match durable.journal.fsync_mode() {
                    FsyncMode::Never => Ok(()),
                    FsyncMode::Always | FsyncMode::Batch => durable.journal.sync(),
                });
        if let Err(error) = written {
            tracing::error!(%error, "journal write failed");
        }
        if durable.snapshot_wanted || durable.journal.snapshot_due() {
            if let Err(error) = self.write_snapshot() {
                tracing::error!(%error, "snapshot failed");
            }
        }
    }

    /// A rolled-back batch: drops its records.
    pub(super) fn journal_discard(&mut self) {
        if let Some(durable) = &mut self.durable {
            durable.journal.discard();
            durable.snapshot_wanted = false;
        }
    }

    /// Before a reply leaves the actor: with `--fsync always`, writes and
    /// fsyncs every record so far, so that the reply covers them.
    pub(super) fn journal_before_reply(&mut self) {
        let Some(durable) = &mut self.durable else {
            return;
        };
        if durable.journal.fsync_mode() != FsyncMode::Always {
            return;
        }
        let written = durable
            .journal
            .write_pending()
            .and_then(|()| durable.journal.sync());
        if let Err(error) = written {
            tracing::error!(%error, "journal write failed");
        }
    }

    /// `admin_snapshot`: writes a snapshot now.
    pub(super) fn admin_snapshot(&mut self) -> Result<Outcome, Failure> {
        if self.durable.is_none() {
            return Err((
                ErrorCode::NO_STATE_DIR,
                "the server keeps no state: it was started without --state-dir".to_owned(),
            ));
        }
        let (operations, bytes) = self.write_snapshot().map_err(|error| {
            (
                ErrorCode::BAD_ARGUMENT,
                format!("the snapshot could not be written: {error}"),
            )
        })?;
        Ok(Outcome::Reply(Reply::SnapshotWritten { operations, bytes }))
    }

    /// Writes a snapshot of the state and starts a new journal; returns the
    /// snapshot's records and bytes.
    fn write_snapshot(&mut self) -> io::Result<(u64, u64)> {
        let records = self.snapshot_records();
        let Some(durable) = &mut self.durable else {
            return Ok((0, 0));
        };
        // Records of the batch so far are in the snapshot.
        let bytes = durable.journal.snapshot(&records)?;
        durable.snapshot_wanted = false;
        tracing::info!(records = records.len(), bytes, "snapshot written");
        Ok((records.len() as u64, bytes))
    }

    /// The snapshot's records: the state operations as session 0, then the
    /// state list of every session that has a structure open, so that the
    /// journal's next records apply as they did.
    fn snapshot_records(&mut self) -> Vec<(u64, Operation)> {
        let mut records: Vec<(u64, Operation)> = self
            .state_operations()
            .into_iter()
            .map(|op| (SNAPSHOT_SESSION, op))
            .collect();
        let mut open: Vec<(SessionId, i32, phigs_protocol::EditMode, usize)> = self
            .sessions
            .iter()
            .filter_map(|(&session, state)| {
                let id = state.open_structure?;
                Some((session, id, state.edit_mode, state.element_pointer))
            })
            .collect();
        open.sort_unstable_by_key(|(session, ..)| *session);
        for (session, id, mode, pointer) in open {
            records.push((session, Operation::OpenStructure { id }));
            records.push((session, Operation::SetEditMode { mode }));
            records.push((
                session,
                Operation::SetElementPointer {
                    position: i32::try_from(pointer).unwrap_or(i32::MAX),
                },
            ));
        }
        records
    }
}
