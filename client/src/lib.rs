//! Phigs clients.
//!
//! - [`Client`]: the async (tokio) client. Editing functions are pipelined:
//!   [`Client::send`] queues an operation and returns at once; errors come
//!   back asynchronously and [`Client::sync`] collects them. Inquiries wait
//!   for their reply.
//! - [`BlockingClient`]: the same with a PHIGS-style blocking API,
//!   `open_structure(1)`, `polyline3(&points)`, `post_structure(1, 1, 0.5)`.
//! - [`script`]: running JSON scripts of operations, as `phigs run` does.
//! - [`bif`]: the reader of BIF files, the GPC Picture Level Benchmark's
//!   verb and geometry files, to typed entities.
//! - [`bench`]: the load generator of `phigs bench` (many editing,
//!   fetching and subscribed sessions at once).
//! - [`inspect`]: what `phigs inspect` shows of a running server.
//! - [`util`]: the PHIGS utility functions, pure maths: building and
//!   composing transformation matrices, evaluating view orientation and
//!   view mapping matrices.
//! - `urdf_import` (with the `embedded` feature): a URDF robot as the
//!   `node_create` operations that build it, as `phigs node import-urdf`
//!   sends them.
//!
//! The client speaks the protocol over TCP, a Unix socket or any byte
//! stream (the `phigs` binary's embedded mode hands it an in-process
//! stream); only the `embedded` feature's URDF translation links server
//! code, and it runs on the client's side.

/// A closure that takes the expected reply apart:
/// `pick!(Reply::EditMode { mode } => mode)` gives `Some(mode)` for that
/// variant and `None` for any other.
macro_rules! pick {
    ($pattern:pat => $value:expr) => {
        |reply: phigs_protocol::Reply| match reply {
            $pattern => Some($value),
            _ => None,
        }
    };
}

mod addr;
pub mod bench;
pub mod bif;
mod blocking;
mod client;
mod error;
mod inquiry;
pub mod inspect;
pub mod script;
#[cfg(feature = "embedded")]
pub mod urdf_import;
pub mod util;

pub use addr::ServerAddr;
pub use blocking::{
    BlockingClient, IkOutcome, NodeAnimation, NodeDerivatives, NodeInfo, NodeState, SnapshotWritten,
};
pub use client::{Answer, Client, ClientOptions};
pub use error::ClientError;
pub use inquiry::{
    DisplayUpdateState, PickDeviceState, ViewTableEntry, WorkstationTransformation3,
};
pub use phigs_protocol as protocol;
