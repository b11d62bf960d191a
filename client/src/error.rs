//! Client errors.

use phigs_protocol::frame::FrameError;
use phigs_protocol::PhigsError;

/// Why a client call failed.
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    /// The connection could not be made or broke.
    #[error("connection error: {0}")]
    Io(#[from] std::io::Error),
    /// A frame could not be read, written or decoded.
    #[error("protocol error: {0}")]
    Frame(#[from] FrameError),
    /// The server refused the handshake.
    #[error("server refused the connection: {0}")]
    Refused(PhigsError),
    /// The server closed the connection, saying why.
    #[error("server closed the connection: {0}")]
    Closed(PhigsError),
    /// The server closed the connection without a word.
    #[error("server closed the connection")]
    Disconnected,
    /// The server ignored the request.
    #[error(transparent)]
    Phigs(#[from] PhigsError),
    /// The server answered with a reply of the wrong kind.
    #[error("unexpected reply to {0}")]
    UnexpectedReply(&'static str),
    /// The call would wait for an answer, or start another atomic batch,
    /// while an atomic batch is being gathered and nothing of it is sent.
    #[error("an atomic batch is being gathered: nothing can wait for an answer or start another atomic batch until it is committed")]
    AtomicBatchOpen,
    /// One operation alone is larger than the server's frame limit.
    #[error("{operation} needs a {bytes}-byte frame; the server accepts at most {max}")]
    TooLarge {
        /// The operation's name.
        operation: &'static str,
        /// Bytes it needs.
        bytes: usize,
        /// The server's maximum.
        max: usize,
    },
}
