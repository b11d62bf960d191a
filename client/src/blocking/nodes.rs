//! The data hierarchy: node_3D frames under the invariant WORLD node (node
//! 0), their DOFs and variable transforms, transient values, docking,
//! transfer, sharing, relative and global transforms, inverse kinematics,
//! cameras, memorisation, keyframe playback and node events.
//! Editing calls are pipelined (their errors come back from
//! [`BlockingClient::sync`]); inquiries and IK solves block.
//!
//! A session that called [`BlockingClient::subscribe_node_events`] receives
//! [`Event::NodesChanged`] for nodes other sessions or playback change:
//! read them with [`BlockingClient::take_events`] after a
//! [`BlockingClient::sync`], or wait for one with
//! [`BlockingClient::next_event`].

use phigs_protocol::{
    CameraSpec, Event, KeyframeTrack, NodeKindSpec, Operation, Reply, Transform3, TransientSpec,
};

use super::BlockingClient;
use crate::error::ClientError;

/// The outcome of [`BlockingClient::node_solve_ik`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOutcome {
    /// Whether the target was reached within the server's tolerances.
    pub converged: bool,
    /// Iterations taken.
    pub iterations: u32,
    /// Remaining distance to the target position.
    pub position_error: f64,
    /// Remaining rotation angle to the target orientation (0 when only the
    /// position was constrained).
    pub orientation_error: f64,
}

/// What [`BlockingClient::inquire_node`] answers.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeInfo {
    /// The node's name (empty: anonymous).
    pub name: String,
    /// Its father; none for WORLD.
    pub father: Option<i32>,
    /// Its children, in creation order.
    pub children: Vec<i32>,
    /// Its type and datum.
    pub kind: NodeKindSpec,
    /// A JOINT's current DOF.
    pub dof: Option<f64>,
}

/// What [`BlockingClient::inquire_node_state`] answers.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeState {
    /// The constant initial transform, `father_from_node`.
    pub initial: Transform3,
    /// The current variable transform after the initial one: a JOINT's
    /// motion at its DOF, a FREE's or CAMERA's variable transform.
    pub variable: Option<Transform3>,
    /// The transient value the node holds.
    pub transient: Option<TransientSpec>,
    /// The dock of the node's hierarchy.
    pub dock: Option<i32>,
    /// The terminal nodes sharing this node's datum, itself among them, in
    /// creation order (empty for skeleton nodes).
    pub sharing: Vec<i32>,
    /// A CAMERA's parameters, once set.
    pub camera: Option<CameraSpec>,
    /// A JOINT's DOF now, one and two memorisation steps back.
    pub dof_history: Option<[f64; 3]>,
    /// Whether the node has a keyframe track.
    pub has_track: bool,
}

/// What [`BlockingClient::inquire_node_derivatives`] answers: a JOINT's DOF
/// derivatives by finite differences over its memorised values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeDerivatives {
    /// First derivative, per unit time.
    pub first: f64,
    /// Second derivative, per unit time squared.
    pub second: f64,
}

/// What [`BlockingClient::inquire_node_animation`] answers.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeAnimation {
    /// The animation time now, seconds.
    pub time: f64,
    /// Animation seconds per wall-clock second (0 when paused).
    pub rate: f64,
    /// Whether playing loops over the tracks' time range.
    pub looped: bool,
    /// The earliest and latest key time of every track; none without
    /// tracks.
    pub range: Option<[f64; 2]>,
    /// The nodes with a track, ascending.
    pub tracks: Vec<i32>,
}

impl BlockingClient {
    /// Creates node `id` under `father` (0: WORLD), placed by the constant
    /// `father_from_node` transform `initial`.
    pub fn node_create(
        &mut self,
        id: i32,
        father: i32,
        name: &str,
        kind: NodeKindSpec,
        initial: Transform3,
    ) -> Result<(), ClientError> {
        self.queue(Operation::NodeCreate {
            id,
            father,
            name: name.to_owned(),
            kind,
            initial,
        })
    }

    /// Deletes a node and its whole branch.
    pub fn node_delete(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::NodeDelete { id })
    }

    /// Renames a node (empty: anonymous).
    pub fn node_rename(&mut self, id: i32, name: &str) -> Result<(), ClientError> {
        self.queue(Operation::NodeRename {
            id,
            name: name.to_owned(),
        })
    }

    /// Sets the DOF of a JOINT.
    pub fn node_set_dof(&mut self, id: i32, value: f64) -> Result<(), ClientError> {
        self.queue(Operation::NodeSetDof { id, value })
    }

    /// Sets the DOFs of several JOINTs in one message: all or none.
    pub fn node_set_dofs(&mut self, ids: Vec<i32>, values: Vec<f64>) -> Result<(), ClientError> {
        self.queue(Operation::NodeSetDofs { ids, values })
    }

    /// Sets the variable transform of a FREE or CAMERA node.
    pub fn node_set_free(&mut self, id: i32, transform: Transform3) -> Result<(), ClientError> {
        self.queue(Operation::NodeSetFree { id, transform })
    }

    /// Gives a JOINT a transient DOF beside its current one.
    pub fn node_transient_set(&mut self, id: i32, value: f64) -> Result<(), ClientError> {
        self.queue(Operation::NodeTransientSet { id, value })
    }

    /// Makes a node's transient value current.
    pub fn node_transient_validate(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::NodeTransientValidate { id })
    }

    /// Drops a node's transient value.
    pub fn node_transient_discard(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::NodeTransientDiscard { id })
    }

    /// Makes a node the dock of its child hierarchy of WORLD.
    pub fn node_dock(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::NodeDock { id })
    }

    /// Undocks a dock.
    pub fn node_undock(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::NodeUndock { id })
    }

    /// Moves a branch under `new_father`, keeping its world situation.
    pub fn node_transfer(&mut self, id: i32, new_father: i32) -> Result<(), ClientError> {
        self.queue(Operation::NodeTransfer { id, new_father })
    }

    /// `a_from_b`: the transform from node `b`'s frame to node `a`'s.
    pub fn node_relative_transform(&mut self, a: i32, b: i32) -> Result<Transform3, ClientError> {
        self.inquire(
            Operation::NodeRelativeTransform { a, b },
            pick!(Reply::NodeTransform { transform } => transform),
        )
    }

    /// The node's `world_from_node`.
    pub fn inquire_node_global_transform(&mut self, id: i32) -> Result<Transform3, ClientError> {
        self.inquire(
            Operation::InquireNodeGlobalTransform { id },
            pick!(Reply::NodeTransform { transform } => transform),
        )
    }

    /// The node's name, father, children, type and DOF.
    pub fn inquire_node(&mut self, id: i32) -> Result<NodeInfo, ClientError> {
        self.inquire(
            Operation::InquireNode { id },
            pick!(Reply::Node {
                name,
                father,
                children,
                kind,
                dof,
            } => NodeInfo {
                name,
                father,
                children,
                kind,
                dof,
            }),
        )
    }

    /// Moves the DOFs of the chain ending at `end` towards `target`
    /// (`world_from_end`; only its translation if `position_only`).
    pub fn node_solve_ik(
        &mut self,
        end: i32,
        target: Transform3,
        position_only: bool,
        max_iterations: u32,
    ) -> Result<IkOutcome, ClientError> {
        let op = Operation::NodeSolveIk {
            end,
            target,
            position_only,
            max_iterations,
        };
        self.inquire(
            op,
            pick!(Reply::IkResult {
                converged,
                iterations,
                position_error,
                orientation_error,
            } => IkOutcome {
                converged,
                iterations,
                position_error,
                orientation_error,
            }),
        )
    }

    /// Creates the terminal node `id` under `father`, sharing the datum
    /// (FIGURE structure network, LIGHT index or terminal bytes) of the
    /// terminal node `shared`, placed on its own by `initial`
    /// (`father_from_node`).
    pub fn node_share(
        &mut self,
        id: i32,
        father: i32,
        name: &str,
        shared: i32,
        initial: Transform3,
    ) -> Result<(), ClientError> {
        self.queue(Operation::NodeShare {
            id,
            father,
            name: name.to_owned(),
            shared,
            initial,
        })
    }

    /// Gives a FREE node a transient variable transform beside its current
    /// one.
    pub fn node_transient_set_free(
        &mut self,
        id: i32,
        transform: Transform3,
    ) -> Result<(), ClientError> {
        self.queue(Operation::NodeTransientSetFree { id, transform })
    }

    /// Sets a CAMERA node's projection and lookat mode.
    pub fn node_set_camera(&mut self, id: i32, camera: CameraSpec) -> Result<(), ClientError> {
        self.queue(Operation::NodeSetCamera { id, camera })
    }

    /// Ends a memorisation step: every JOINT's and FREE's value becomes its
    /// previous one.
    pub fn node_end_step(&mut self) -> Result<(), ClientError> {
        self.queue(Operation::NodeEndStep)
    }

    /// The node's transforms, transient value, dock, sharing, camera and
    /// memorised DOFs.
    pub fn inquire_node_state(&mut self, id: i32) -> Result<NodeState, ClientError> {
        self.inquire(
            Operation::InquireNodeState { id },
            pick!(Reply::NodeState {
                initial,
                variable,
                transient,
                dock,
                sharing,
                camera,
                dof_history,
                has_track,
            } => NodeState {
                initial,
                variable,
                transient,
                dock,
                sharing,
                camera,
                dof_history,
                has_track,
            }),
        )
    }

    /// A JOINT's DOF derivatives, one memorisation step standing for
    /// `time_step`.
    pub fn inquire_node_derivatives(
        &mut self,
        id: i32,
        time_step: f64,
    ) -> Result<NodeDerivatives, ClientError> {
        self.inquire(
            Operation::InquireNodeDerivatives { id, time_step },
            pick!(Reply::NodeDerivatives { first, second } => NodeDerivatives { first, second }),
        )
    }

    /// Sets a node's keyframe track ([`KeyframeTrack::None`] removes it).
    pub fn node_keyframes_set(&mut self, id: i32, track: KeyframeTrack) -> Result<(), ClientError> {
        self.queue(Operation::NodeKeyframesSet { id, track })
    }

    /// Plays the keyframe tracks from the current animation time at `rate`
    /// animation seconds per second (0 pauses), looping if `looped`.
    pub fn node_play(&mut self, rate: f64, looped: bool) -> Result<(), ClientError> {
        self.queue(Operation::NodePlay { rate, looped })
    }

    /// Sets the animation time and applies every track's pose at it now.
    pub fn node_seek(&mut self, time: f64) -> Result<(), ClientError> {
        self.queue(Operation::NodeSeek { time })
    }

    /// The animation time, rate, looping, the tracks' time range and the
    /// nodes with a track.
    pub fn inquire_node_animation(&mut self) -> Result<NodeAnimation, ClientError> {
        self.inquire(
            Operation::InquireNodeAnimation,
            pick!(Reply::NodeAnimation {
                time,
                rate,
                looped,
                range,
                tracks,
            } => NodeAnimation {
                time,
                rate,
                looped,
                range,
                tracks,
            }),
        )
    }

    /// Starts (or stops) receiving [`Event::NodesChanged`] for nodes other
    /// sessions and playback change.
    pub fn subscribe_node_events(&mut self, enabled: bool) -> Result<(), ClientError> {
        self.queue(Operation::SubscribeNodeEvents { enabled })
    }

    /// The oldest event received and not yet handed out; without one, sends
    /// what is queued and waits until the server sends an event. Answers
    /// that arrive meanwhile are kept for [`BlockingClient::sync`].
    pub fn next_event(&mut self) -> Result<Event, ClientError> {
        self.runtime.block_on(self.client.next_event())
    }
}
