//! Connection set-up: magic bytes, then a [`Hello`] frame from the client
//! and a [`HandshakeReply`] frame from the server.

use serde::{Deserialize, Serialize};

use crate::error::PhigsError;

/// The 8 bytes a client sends first, before any frame.
pub const MAGIC: [u8; 8] = *b"PHIGS\0\r\n";

/// The client's first frame.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Hello {
    /// The protocol version the client speaks ([`crate::PROTOCOL_VERSION`]).
    pub protocol_version: u32,
    /// The shared secret, when the server requires one.
    pub token: Option<String>,
    /// A name for logs, such as the program name.
    pub client_name: String,
}

/// The server's answer to [`Hello`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HandshakeReply {
    /// The session is open.
    Welcome(Welcome),
    /// The connection is refused and will be closed.
    Refused {
        /// Why; deliberately vague for a wrong token.
        error: PhigsError,
    },
}

/// What a client learns when its session opens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Welcome {
    /// The server's software version, for logs.
    pub server_version: String,
    /// The protocol version both sides now speak.
    pub protocol_version: u32,
    /// This session's identifier, unique for the server's lifetime.
    pub session_id: u64,
    /// The limits the server enforces.
    pub limits: Limits,
}

/// Resource limits a server enforces. Hitting one gives an error; the
/// request is ignored and nothing else is affected.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Limits {
    /// Longest frame body the server accepts, in bytes.
    pub max_frame_bytes: u32,
    /// Most structures in the structure store.
    pub max_structures: u32,
    /// Most elements in one structure.
    pub max_elements_per_structure: u32,
    /// Most points in one output primitive.
    pub max_points_per_primitive: u32,
    /// Most open workstations.
    pub max_workstations: u32,
    /// Largest workstation, in pixels (width times height).
    pub max_workstation_pixels: u64,
    /// Deepest nesting of `execute_structure` that traversal follows.
    pub max_execute_depth: u32,
    /// Most nodes in the data hierarchy, WORLD included.
    pub max_nodes: u32,
    /// Most bytes of replies and events waiting to be sent to one session:
    /// past it the server stops reading the session's requests until its
    /// client catches up, and coalesces its events.
    pub max_pending_bytes: u64,
    /// Most sessions open at once.
    pub max_sessions: u32,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_frame_bytes: 16 << 20,
            max_structures: 1_000_000,
            max_elements_per_structure: 10_000_000,
            max_points_per_primitive: 1_000_000,
            max_workstations: 64,
            max_workstation_pixels: 4096 * 4096,
            max_execute_depth: 256,
            max_nodes: 1_000_000,
            max_pending_bytes: 64 << 20,
            max_sessions: 256,
        }
    }
}
