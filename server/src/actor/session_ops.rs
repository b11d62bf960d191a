//! Sessions watching each other: subscriptions, the events a batch causes,
//! and the inquiries about sessions and the whole server state.
//!
//! Events go to subscribed sessions other than the one that caused them,
//! at most one per object per batch: [`Actor::flush_events`] runs after
//! each batch (and not after an atomic batch that was rolled back) and
//! sends one `StructuresChanged` listing every structure the batch created,
//! changed or deleted, one `WorkstationChanged` per workstation, and the
//! batch's `NodesChanged`.

use std::collections::BTreeMap;

use phigs_protocol::{
    Event, Operation, Reply, ServerMessage, SessionInfo, Topic, WorkstationChange,
};

use super::apply::{bad_argument, Failure, Outcome};
use super::{Actor, SessionId, SessionState};

impl Actor {
    /// `subscribe`, `unsubscribe`, `inquire_sessions` and
    /// `inquire_server_state`.
    pub(super) fn apply_session(
        &mut self,
        session: SessionId,
        op: Operation,
    ) -> Result<Outcome, Failure> {
        match op {
            Operation::Subscribe { topics } => {
                let state = self.session_state(session);
                for topic in topics {
                    match topic {
                        Topic::Nodes => state.node_events = true,
                        topic => {
                            state.topics.insert(topic);
                        }
                    }
                }
                Ok(Outcome::Done)
            }
            Operation::Unsubscribe { topics } => {
                let state = self.session_state(session);
                for topic in topics {
                    match topic {
                        Topic::Nodes => state.node_events = false,
                        topic => {
                            state.topics.remove(&topic);
                        }
                    }
                }
                Ok(Outcome::Done)
            }
            Operation::InquireSessions => Ok(Outcome::Reply(Reply::Sessions {
                sessions: self.session_infos(),
            })),
            Operation::InquireServerState => Ok(Outcome::Reply(Reply::ServerState {
                operations: self.state_operations(),
            })),
            other => Err(bad_argument(format!(
                "{} is not a session operation",
                other.name()
            ))),
        }
    }

    /// Every connected session, ascending.
    fn session_infos(&self) -> Vec<SessionInfo> {
        let mut sessions: Vec<SessionInfo> = self
            .sessions
            .iter()
            .filter_map(|(&session, state)| {
                let outbound = state.outbound.as_ref()?;
                let mut topics: Vec<Topic> = state.topics.iter().copied().collect();
                if state.node_events {
                    topics.push(Topic::Nodes);
                    topics.sort_unstable();
                }
                Some(SessionInfo {
                    session,
                    client_name: state.client_name.clone(),
                    open_structure: state.open_structure,
                    operations_applied: state.operations_applied,
                    pending_bytes: outbound.pending_bytes(),
                    topics,
                })
            })
            .collect();
        sessions.sort_unstable_by_key(|info| info.session);
        sessions
    }

    /// Notes a change of workstation `id` by the batch being applied: an
    /// opening or closing outweighs later updates.
    pub(super) fn note_workstation_change(&mut self, id: i32, change: WorkstationChange) {
        let slot = self.workstation_changes.entry(id);
        match (slot, change) {
            (std::collections::btree_map::Entry::Occupied(_), WorkstationChange::Updated) => {}
            (std::collections::btree_map::Entry::Occupied(mut slot), change) => {
                slot.insert(change);
            }
            (std::collections::btree_map::Entry::Vacant(slot), change) => {
                slot.insert(change);
            }
        }
    }

    /// Sends the events of the batch `session` has just applied.
    pub(super) fn flush_events(&mut self, session: SessionId) {
        let touched = self.store.take_touched();
        if !touched.is_empty() {
            let (changed, deleted): (Vec<i32>, Vec<i32>) =
                touched.into_iter().partition(|&id| self.store.contains(id));
            self.send_structures_changed(session, &changed, &deleted);
        }
        let workstations = std::mem::take(&mut self.workstation_changes);
        for (workstation, change) in workstations {
            self.publish(Some(session), Topic::Workstations, &|| {
                Event::WorkstationChanged {
                    by: Some(session),
                    workstation,
                    change,
                }
            });
        }
        self.flush_node_edits(session);
    }

    /// Forgets what the batch being applied changed, for a rolled-back
    /// atomic batch.
    pub(super) fn discard_events(&mut self) {
        self.store.take_touched();
        self.workstation_changes.clear();
        self.nodes.edited.clear();
    }

    /// Sends `StructuresChanged`: all of it to sessions following every
    /// structure, the structures they follow to the others.
    fn send_structures_changed(&self, by: SessionId, changed: &[i32], deleted: &[i32]) {
        for (&session, state) in &self.sessions {
            if session == by || state.topics.is_empty() {
                continue;
            }
            let Some(outbound) = &state.outbound else {
                continue;
            };
            let follows = |id: &i32| {
                state.topics.contains(&Topic::Structures)
                    || state.topics.contains(&Topic::Structure(*id))
            };
            let changed: Vec<i32> = changed.iter().copied().filter(follows).collect();
            let deleted: Vec<i32> = deleted.iter().copied().filter(follows).collect();
            if changed.is_empty() && deleted.is_empty() {
                continue;
            }
            outbound.send(ServerMessage::Event(Event::StructuresChanged {
                by,
                changed,
                deleted,
            }));
        }
    }

    /// Sends the event `make` builds to every session subscribed to `topic`
    /// but `by`.
    pub(super) fn publish(&self, by: Option<SessionId>, topic: Topic, make: &dyn Fn() -> Event) {
        for (&session, state) in &self.sessions {
            if Some(session) == by || !state.topics.contains(&topic) {
                continue;
            }
            if let Some(outbound) = &state.outbound {
                outbound.send(ServerMessage::Event(make()));
            }
        }
    }

    /// Registers a session that has completed its handshake and tells the
    /// sessions following sessions.
    pub(super) fn open_session(
        &mut self,
        session: SessionId,
        outbound: super::Outbound,
        client_name: String,
    ) {
        self.publish(Some(session), Topic::Sessions, &|| Event::SessionJoined {
            session,
            client_name: client_name.clone(),
        });
        self.sessions.insert(
            session,
            SessionState {
                outbound: Some(outbound),
                client_name,
                ..SessionState::default()
            },
        );
    }

    /// Forgets a session whose connection has ended: closes its open
    /// structure and archive files, and tells the sessions following
    /// sessions.
    pub(super) fn close_session(&mut self, session: SessionId) {
        let Some(state) = self.sessions.remove(&session) else {
            return;
        };
        if let Some(id) = state.open_structure {
            self.open_structures.remove(&id);
        }
        self.archive_files.close_session(&state.archive);
        if state.outbound.is_some() {
            self.publish(None, Topic::Sessions, &|| Event::SessionLeft { session });
        }
    }
}

/// What the workstation operation `op`, if applied, does to its workstation
/// for [`Event::WorkstationChanged`]; none for inquiries and fetches.
pub(super) fn workstation_change(op: &Operation) -> Option<(i32, WorkstationChange)> {
    let updated = |id: i32| Some((id, WorkstationChange::Updated));
    match *op {
        Operation::OpenWorkstation { id, .. } => Some((id, WorkstationChange::Opened)),
        Operation::CloseWorkstation { id } => Some((id, WorkstationChange::Closed)),
        Operation::SetColourRepresentation { workstation, .. }
        | Operation::PostStructure { workstation, .. }
        | Operation::UnpostStructure { workstation, .. }
        | Operation::UpdateWorkstation { workstation, .. }
        | Operation::RedrawAllStructures { workstation, .. }
        | Operation::UnpostAllStructures { workstation }
        | Operation::SetRepresentation { workstation, .. }
        | Operation::SetViewRepresentation3 { workstation, .. }
        | Operation::SetViewTransformationInputPriority { workstation, .. }
        | Operation::SetWorkstationWindow3 { workstation, .. }
        | Operation::SetWorkstationViewport3 { workstation, .. }
        | Operation::SetFilter { workstation, .. }
        | Operation::SetDisplayUpdateState { workstation, .. }
        | Operation::SetHlhsrMode { workstation, .. }
        | Operation::SetLightSourceRepresentation { workstation, .. }
        | Operation::SetDepthCueRepresentation { workstation, .. }
        | Operation::PostNode { workstation, .. }
        | Operation::UnpostNode { workstation, .. }
        | Operation::SetNodeTransientDisplay { workstation, .. }
        | Operation::SetViewCamera { workstation, .. } => updated(workstation),
        _ => None,
    }
}

/// The session-state fields an atomic batch may change, to put back.
pub(super) type SessionSnapshot = BTreeMap<SessionId, SessionSaved>;

/// One session's saved state list (what an operation can change of it).
#[derive(Clone, Debug)]
pub(super) struct SessionSaved {
    pub(super) open_structure: Option<i32>,
    pub(super) element_pointer: usize,
    pub(super) edit_mode: phigs_protocol::EditMode,
    pub(super) node_events: bool,
    pub(super) topics: std::collections::BTreeSet<Topic>,
}
