//! Sharing a server with other sessions: subscribing to the events of
//! their changes, the inquiries about the sessions and the whole server
//! state, snapshots of the state directory, and atomic batches.
//!
//! Events arrive with the answers a client reads: take them with
//! [`BlockingClient::take_events`] after a [`BlockingClient::sync`], or
//! wait for the next with [`BlockingClient::next_event`].

use std::ops::Range;

use phigs_protocol::{Operation, Reply, SessionInfo, Topic};

use super::BlockingClient;
use crate::client::Answer;
use crate::error::ClientError;

/// What [`BlockingClient::admin_snapshot`] wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SnapshotWritten {
    /// Operations in the snapshot.
    pub operations: u64,
    /// Its size in bytes.
    pub bytes: u64,
}

impl BlockingClient {
    /// Starts receiving the events of `topics`: changes other sessions
    /// make to structures, nodes or workstations, pick results, sessions
    /// joining and leaving.
    pub fn subscribe(&mut self, topics: &[Topic]) -> Result<(), ClientError> {
        self.queue(Operation::Subscribe {
            topics: topics.to_vec(),
        })
    }

    /// Stops receiving the events of `topics`.
    pub fn unsubscribe(&mut self, topics: &[Topic]) -> Result<(), ClientError> {
        self.queue(Operation::Unsubscribe {
            topics: topics.to_vec(),
        })
    }

    /// The whole state of the server as the operations that rebuild it on
    /// an empty server, in order.
    pub fn inquire_server_state(&mut self) -> Result<Vec<Operation>, ClientError> {
        self.inquire(
            Operation::InquireServerState,
            pick!(Reply::ServerState { operations } => operations),
        )
    }

    /// The open sessions, this one included, by identifier ascending.
    pub fn inquire_sessions(&mut self) -> Result<Vec<SessionInfo>, ClientError> {
        self.inquire(
            Operation::InquireSessions,
            pick!(Reply::Sessions { sessions } => sessions),
        )
    }

    /// Makes the server write a snapshot of its state to its state
    /// directory now (refused with `NO_STATE_DIR` when it keeps none).
    pub fn admin_snapshot(&mut self) -> Result<SnapshotWritten, ClientError> {
        self.inquire(
            Operation::AdminSnapshot,
            pick!(Reply::SnapshotWritten { operations, bytes } => SnapshotWritten {
                operations,
                bytes
            }),
        )
    }

    /// Sends what `build` sends as one atomic batch, applied all or none,
    /// and waits for it: the answers of a batch that committed (the
    /// replies of its inquiries, in order, and any warnings), or
    /// [`ClientError::Phigs`] with the error of the operation that was
    /// refused when the batch was rolled back. What was queued before is
    /// sent first, as a batch of its own.
    ///
    /// `build` queues operations with the ordinary methods
    /// (`open_structure`, `polyline3`, ...); it cannot wait for an answer
    /// (inquiries and `sync` give [`ClientError::AtomicBatchOpen`]). If it
    /// fails, nothing is sent and its error is returned.
    pub fn atomic(
        &mut self,
        build: impl FnOnce(&mut Self) -> Result<(), ClientError>,
    ) -> Result<Vec<Answer>, ClientError> {
        self.runtime.block_on(self.client.begin_atomic())?;
        if let Err(error) = build(self) {
            self.client.abandon_atomic();
            return Err(error);
        }
        let client = &mut self.client;
        self.runtime.block_on(async {
            let seqs = client.commit_atomic().await?;
            client.wait_for_atomic(seqs).await
        })
    }

    /// Sends `ops` as one atomic batch without waiting; returns their
    /// sequence numbers, whose answers [`BlockingClient::sync`] collects.
    pub fn send_atomic(
        &mut self,
        ops: impl IntoIterator<Item = Operation>,
    ) -> Result<Range<u64>, ClientError> {
        self.runtime.block_on(self.client.send_atomic(ops))
    }
}
