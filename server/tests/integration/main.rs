//! Integration tests of the server: one binary, topic-named modules.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod archive;
mod bad_input;
mod durability_crash;
mod durability_restart;
mod end_to_end;
mod hierarchy_kinematics;
mod invariants;
mod nodes;
mod nodes_display;
mod pick;
mod security;
mod sessions_flow;
mod sessions_sharing;
mod structure_editing;
mod structure_inquiry;
mod structure_management;
mod structure_support;
mod support;
mod traversal_picture;
mod traversal_trace;
mod window;
mod workstation_common;
mod workstation_hlhsr;
mod workstation_posting;
mod workstation_tables;
mod workstation_update;
mod workstation_views;
mod wrong_state;
