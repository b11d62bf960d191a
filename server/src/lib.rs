//! The Phigs server.
//!
//! One [`actor`] thread owns the central structure store ([`css`]) and the
//! workstations ([`workstation`]) and applies every client operation in
//! arrival order; sessions ([`net`]) only decode frames and forward them.
//! Traversal ([`traverse`]) turns the posted structures of a workstation
//! into a [`traverse::DrawList`], and the renderers ([`render`]) turn draw
//! lists into pictures on a thread of their own, off the actor. The windows
//! of window workstations live on another ([`window`]).
//! The data hierarchy of node_3D frames ([`hierarchy`]: DITs, incremental
//! global update, transient states, docking) lives beside the store.
//!
//! [`Server`] starts all of it; the `phigsd` binary adds listeners and flags.

pub mod actor;
mod checks;
mod crc32;
pub mod css;
pub mod durability;
pub mod hierarchy;
pub mod net;
pub mod render;
mod server;
pub mod traverse;
pub mod window;
pub mod workstation;

pub use server::{Server, ServerConfig, StartError};
