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
}
