//! The messages that travel in frames after the handshake.

use serde::{Deserialize, Serialize};

use crate::error::PhigsError;
use crate::input::{PickStatus, PickStep};
use crate::operation::Operation;
use crate::reply::Reply;

/// A frame from a client.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClientMessage {
    /// Operations applied in order.
    Batch(Batch),
    /// Operations applied in order, all or none: if one is refused, every
    /// change the batch made is undone, that operation's error is sent and
    /// every other operation of the batch that expects an answer is
    /// answered with [`crate::ErrorCode::ROLLED_BACK`]. Other sessions never
    /// see part of it.
    AtomicBatch(Batch),
}

/// Operations sent together in one frame. Operation `i` has the sequence
/// number `first_seq + i`; a client numbers its requests 1, 2, 3, ... over
/// the whole connection.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Batch {
    /// Sequence number of the first operation.
    pub first_seq: u64,
    /// The operations.
    pub ops: Vec<Operation>,
}

/// A frame from the server.
// A reply with two view representations is some 300 bytes; messages are
// built once and moved into a frame encoder, so boxing it would only add an
// allocation per reply.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ServerMessage {
    /// The answer to the request with sequence number `seq`.
    Reply {
        /// Sequence number of the request.
        seq: u64,
        /// The answer.
        reply: Reply,
    },
    /// The request with sequence number `seq` was ignored.
    Error {
        /// Sequence number of the request.
        seq: u64,
        /// Why.
        error: PhigsError,
    },
    /// A whole frame was refused before any of its operations ran, because it
    /// could not be decoded. Sequence numbers it carried are lost.
    FrameRejected {
        /// Why.
        error: PhigsError,
    },
    /// Something happened that the session did not ask about directly.
    Event(Event),
}

/// Notices pushed by the server.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Event {
    /// The server is about to close this connection.
    Closing {
        /// Why.
        error: PhigsError,
    },
    /// An operator pick on a device in EVENT mode.
    Pick {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
        /// Whether something was picked.
        status: PickStatus,
        /// The pick path, in the device's path order.
        path: Vec<PickStep>,
    },
    /// The user resized a window workstation: its display surface is now
    /// `width` x `height` pixels. Sent to the session that opened it.
    WorkstationResized {
        /// Workstation identifier.
        workstation: i32,
        /// New width in pixels.
        width: u32,
        /// New height in pixels.
        height: u32,
    },
    /// The user closed a window workstation's window; the server has closed
    /// the workstation. Sent to the session that opened it.
    WorkstationClosed {
        /// Workstation identifier.
        workstation: i32,
    },
    /// Nodes were changed by another session or by keyframe playback.
    /// Sent to sessions subscribed with
    /// [`crate::Operation::SubscribeNodeEvents`], at most once per batch or
    /// playback frame.
    NodesChanged {
        /// The session that changed them; none for playback.
        by: Option<u64>,
        /// The nodes edited (set, transient, docked, created, deleted,
        /// renamed, transferred), ascending; nodes they move are not
        /// listed.
        nodes: Vec<i32>,
    },
    /// Structures were changed by another session (sent to sessions
    /// subscribed to [`Topic::Structures`] or to [`Topic::Structure`] of
    /// one of them), at most once per structure per batch.
    StructuresChanged {
        /// The session that changed them.
        by: u64,
        /// The structures created or edited (elements inserted, replaced
        /// or deleted, identifiers changed), ascending.
        changed: Vec<i32>,
        /// The structures deleted, ascending.
        deleted: Vec<i32>,
    },
    /// A workstation was changed by another session or by its window (sent
    /// to sessions subscribed to [`Topic::Workstations`]).
    WorkstationChanged {
        /// The session that changed it; none for the window's user.
        by: Option<u64>,
        /// Workstation identifier.
        workstation: i32,
        /// What happened.
        change: WorkstationChange,
    },
    /// A session opened (sent to sessions subscribed to
    /// [`Topic::Sessions`]).
    SessionJoined {
        /// The new session.
        session: u64,
        /// The name its client gave in the handshake.
        client_name: String,
    },
    /// A session ended, cleanly or not (sent to sessions subscribed to
    /// [`Topic::Sessions`]).
    SessionLeft {
        /// The session that ended.
        session: u64,
    },
    /// This session's outgoing queue was full: `coalesced` events were
    /// merged into the latest state of their objects (which follow this
    /// notice) rather than sent one by one. Replies are never dropped.
    Lagged {
        /// Events merged since the last notice.
        coalesced: u64,
    },
}

/// What happened to a workstation, in [`Event::WorkstationChanged`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WorkstationChange {
    /// Opened.
    Opened,
    /// Its picture or tables changed (posting, tables, update, redraw).
    Updated,
    /// Its display surface was resized.
    Resized {
        /// New width in pixels.
        width: u32,
        /// New height in pixels.
        height: u32,
    },
    /// Closed.
    Closed,
}

/// What a session can subscribe to with [`crate::Operation::Subscribe`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Topic {
    /// Every structure: [`Event::StructuresChanged`].
    Structures,
    /// One structure: [`Event::StructuresChanged`] when it changes.
    Structure(i32),
    /// The data hierarchy: [`Event::NodesChanged`] (the same as
    /// [`crate::Operation::SubscribeNodeEvents`]).
    Nodes,
    /// Workstations: [`Event::WorkstationChanged`].
    Workstations,
    /// Pick and input results of every session: [`Event::Pick`].
    Input,
    /// Sessions joining and leaving: [`Event::SessionJoined`],
    /// [`Event::SessionLeft`].
    Sessions,
}
