//! The data hierarchy's operations: the actor owns one [`Hierarchy`] per
//! server, shared by every session, and the application's node
//! identifiers (`i32`s, 0 for WORLD) for its nodes, the parameters of its
//! CAMERA nodes, and the nodes each batch edited (for
//! `Event::NodesChanged`; the keyframe operations are in `playback.rs`).
//!
//! Editing operations answer nothing unless they fail; a refused one
//! changes nothing (the hierarchy checks everything before it changes
//! anything) and carries the Phigs node error numbers (9101 to 9113), the
//! view error numbers of ISO 9592 for camera parameters (151 to 164, see
//! [`CameraError::code`]), or 9005 for arguments that are not finite or
//! transforms that are not what the node needs. Inquiries answer
//! [`Reply::NodeTransform`], [`Reply::IkResult`], [`Reply::Node`],
//! [`Reply::NodeState`] and [`Reply::NodeDerivatives`].
//!
//! Choices of protocol version 1:
//!
//! - `node_transient_set` gives JOINT nodes only a transient DOF;
//!   `node_transient_set_free` gives FREE and CAMERA nodes a transient
//!   variable transform (a JOINT: 9105).
//! - `node_transfer` to a terminal new father is refused (9109) rather than
//!   inserting a NEUTRAL node the application would have no identifier
//!   for.
//! - A transform from the wire whose rotation block is orthonormal gets the
//!   exact rigid inverse; any other gets the general inverse, and the
//!   hierarchy refuses it unless the node may scale.
//! - `node_solve_ik` takes at most [`MAX_IK_ITERATIONS`] iterations, so one
//!   solve cannot hold the actor for long.
//! - `node_share` shares the datum of a terminal node other than a CAMERA
//!   (FIGURE, LIGHT, application types); anything else is refused (9005).
//! - A CAMERA without `node_set_camera` keeps the variable transform
//!   `node_set_free` gives it and has the parameters [`DEFAULT_CAMERA`]. A
//!   camera with parameters has its variable transform recomputed from its
//!   lookat mode before every read of a pose ([`Nodes::refresh_cameras`]),
//!   so `node_set_free` on it lasts until the next read. `node_set_camera`
//!   refuses a view node that does not exist (9101) or is the camera
//!   itself (9005), and a lookat that cannot be made now (the view node at
//!   the camera: 159; the up vector along the viewing direction: 161);
//!   later, a view node that is gone or such a lookat leaves the camera
//!   where it was.
//! - `node_end_step` moves nothing, so it sends no event; the events list
//!   the nodes an operation names (for IK the chain's joints, for
//!   `node_delete` the whole branch, for `node_seek` the animated nodes).

use std::collections::HashMap;
use std::sync::Arc;

use glam::{DMat4, DVec3};
use phigs_protocol::{
    CameraLookat, CameraProjection, CameraSpec, ErrorCode, NodeKindSpec, Operation, Reply,
    Transform3, TransientSpec, WORLD_NODE,
};

use super::apply::{bad_argument, Failure, Outcome};
use super::{Actor, SessionId};
use crate::hierarchy::camera::{
    CameraError, CameraParameters, CameraPose, LookatMode, Projection, Window,
};
use crate::hierarchy::ik::{IkError, IkOptions, IkSolver, IkTarget};
use crate::hierarchy::{
    Dit, Hierarchy, HierarchyError, JointKind, NodeId, NodeKind, TransientValue,
};

/// The most iterations one `node_solve_ik` may ask for.
pub(super) const MAX_IK_ITERATIONS: u32 = 10_000;

/// The hierarchy and the application's identifiers of its nodes.
#[derive(Clone, Debug)]
pub(super) struct Nodes {
    pub(super) hierarchy: Hierarchy,
    pub(super) by_id: HashMap<i32, NodeId>,
    pub(super) ids: HashMap<NodeId, i32>,
    /// The parameters `node_set_camera` gave CAMERA nodes.
    pub(super) cameras: HashMap<NodeId, CameraSpec>,
    /// The nodes edited in the batch being applied, for
    /// `Event::NodesChanged`.
    pub(super) edited: Vec<i32>,
}

impl Default for Nodes {
    fn default() -> Self {
        Nodes {
            hierarchy: Hierarchy::new(),
            by_id: HashMap::from([(WORLD_NODE, NodeId::WORLD)]),
            ids: HashMap::from([(NodeId::WORLD, WORLD_NODE)]),
            cameras: HashMap::new(),
            edited: Vec::new(),
        }
    }
}

impl Nodes {
    /// The node the application calls `id`.
    pub(super) fn node(&self, id: i32) -> Result<NodeId, Failure> {
        self.by_id
            .get(&id)
            .copied()
            .ok_or_else(|| (ErrorCode::UNKNOWN_NODE, format!("node {id} does not exist")))
    }

    /// Recomputes the variable DIT of every CAMERA node that
    /// `node_set_camera` gave parameters, from its lookat mode: the camera
    /// frame from [`CameraPose::lookat`] (with the camera node's frame
    /// before its variable DIT and the view node's global DIT), made
    /// relative to the camera node's base frame. A camera whose view node
    /// no longer exists, or whose pose cannot be made now (the view node at
    /// the camera, the up vector along the viewing direction, a base frame
    /// that scales), stays where it was. Every reader of camera poses calls
    /// this first.
    pub(super) fn refresh_cameras(&mut self) {
        let Nodes {
            hierarchy,
            by_id,
            cameras,
            ..
        } = self;
        for (&camera, spec) in cameras.iter() {
            let (mode, view_node) = lookat_mode(&spec.lookat);
            let view_node = match view_node {
                Some(id) => match by_id.get(&id) {
                    Some(&node) => Some(node),
                    None => continue,
                },
                None => None,
            };
            if let Some(variable) = camera_variable(hierarchy, camera, &mode, view_node) {
                let unchanged = hierarchy
                    .free(camera)
                    .is_ok_and(|current| current.direct == variable.direct);
                if !unchanged {
                    // Refused only for a base frame that scales: the camera
                    // then stays where it was.
                    let _ = hierarchy.set_free(camera, variable);
                }
            }
        }
    }

    /// The parameters of a CAMERA node: those `node_set_camera` gave it,
    /// or the default (a parallel camera showing [-1, 1]^2 between -1 and
    /// 1, zoom 1, in its own frame).
    pub(super) fn camera_spec(&self, node: NodeId) -> CameraSpec {
        self.cameras.get(&node).copied().unwrap_or(DEFAULT_CAMERA)
    }

    /// Refuses a node identifier that is in use (WORLD's among them).
    fn check_free_id(&self, id: i32) -> Result<(), Failure> {
        if self.by_id.contains_key(&id) {
            return Err((
                ErrorCode::NODE_ID_IN_USE,
                format!("node identifier {id} is in use"),
            ));
        }
        Ok(())
    }

    /// Refuses a new node when the hierarchy holds `max_nodes` already.
    fn check_room(&self, max_nodes: usize) -> Result<(), Failure> {
        if self.hierarchy.len() >= max_nodes {
            return Err((
                ErrorCode::LIMIT_EXCEEDED,
                format!(
                    "the hierarchy already holds {} nodes, the most allowed (max_nodes)",
                    self.hierarchy.len()
                ),
            ));
        }
        Ok(())
    }

    /// Gives a new node the application's identifier `id`.
    fn name_node(&mut self, id: i32, node: NodeId) {
        self.by_id.insert(id, node);
        self.ids.insert(node, id);
        self.edited.push(id);
    }

    /// The application's identifiers of `nodes`, in their order.
    fn ids_of(&self, nodes: &[NodeId]) -> Vec<i32> {
        nodes
            .iter()
            .filter_map(|node| self.ids.get(node).copied())
            .collect()
    }

    /// The `inquire_node_state` reply for `node` (cameras refreshed).
    fn state(&mut self, node: NodeId, has_track: bool) -> Result<Reply, Failure> {
        let hierarchy = &mut self.hierarchy;
        let initial = transform3(&hierarchy.initial(node).map_err(failure)?.direct);
        let variable = match *hierarchy.kind(node).map_err(failure)? {
            NodeKind::Joint { kind, .. } => {
                let q = hierarchy.dof(node).map_err(failure)?;
                Some(match kind {
                    JointKind::Rotational => DMat4::from_rotation_z(q),
                    JointKind::Translational => DMat4::from_translation(DVec3::new(0.0, 0.0, q)),
                })
            }
            NodeKind::Free { .. } | NodeKind::Camera => {
                Some(hierarchy.free(node).map_err(failure)?.direct)
            }
            _ => None,
        };
        let transient =
            hierarchy
                .transient_value(node)
                .map_err(failure)?
                .map(|value| match value {
                    TransientValue::Dof(q) => TransientSpec::Dof(q),
                    TransientValue::Variable(variable) => {
                        TransientSpec::Transform(transform3(&variable.direct))
                    }
                });
        let dock = hierarchy
            .dock_of(node)
            .map_err(failure)?
            .and_then(|dock| self.ids.get(&dock).copied());
        let sharing = match self.hierarchy.sharing(node) {
            Ok(sharing) => self.ids_of(sharing),
            Err(HierarchyError::NotShareable) => Vec::new(),
            Err(error) => return Err(failure(error)),
        };
        Ok(Reply::NodeState {
            initial,
            variable: variable.as_ref().map(transform3),
            transient,
            dock,
            sharing,
            camera: self.cameras.get(&node).copied(),
            dof_history: self.hierarchy.dof_history(node).ok(),
            has_track,
        })
    }

    /// The nodes of the branch rooted at `root`, `root` first.
    fn branch_ids(&self, root: NodeId) -> Vec<NodeId> {
        let mut branch = Vec::new();
        let mut stack = vec![root];
        while let Some(node) = stack.pop() {
            if let Ok(children) = self.hierarchy.children(node) {
                stack.extend_from_slice(children);
            }
            branch.push(node);
        }
        branch
    }
}

impl Actor {
    /// Applies a node operation.
    pub(super) fn apply_node(
        &mut self,
        session: SessionId,
        op: Operation,
    ) -> Result<Outcome, Failure> {
        if matches!(
            op,
            Operation::NodeKeyframesSet { .. }
                | Operation::NodePlay { .. }
                | Operation::NodeSeek { .. }
                | Operation::InquireNodeAnimation
                | Operation::SubscribeNodeEvents { .. }
        ) {
            return self.apply_playback(session, op);
        }
        let max_nodes = self.limits.max_nodes as usize;
        let nodes = &mut self.nodes;
        match op {
            Operation::NodeCreate {
                id,
                father,
                name,
                kind,
                initial,
            } => {
                nodes.check_free_id(id)?;
                nodes.check_room(max_nodes)?;
                let father = nodes.node(father)?;
                let node = nodes
                    .hierarchy
                    .create(father, &name, node_kind(kind), dit(&initial))
                    .map_err(failure)?;
                nodes.name_node(id, node);
            }
            Operation::NodeShare {
                id,
                father,
                name,
                shared,
                initial,
            } => {
                nodes.check_free_id(id)?;
                nodes.check_room(max_nodes)?;
                let father = nodes.node(father)?;
                let shared = nodes.node(shared)?;
                let node = nodes
                    .hierarchy
                    .share(father, &name, shared, dit(&initial))
                    .map_err(failure)?;
                nodes.name_node(id, node);
            }
            Operation::NodeDelete { id } => {
                let node = nodes.node(id)?;
                let branch = nodes.branch_ids(node);
                nodes.hierarchy.delete(node).map_err(failure)?;
                let wall = self.playback.wall();
                for node in branch {
                    if let Some(id) = nodes.ids.remove(&node) {
                        nodes.by_id.remove(&id);
                        nodes.edited.push(id);
                    }
                    nodes.cameras.remove(&node);
                    self.playback.forget(node, wall);
                }
            }
            Operation::NodeRename { id, name } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.rename(node, &name).map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeSetDof { id, value } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.set_dof(node, value).map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeSetDofs { ids, values } => {
                let joints = ids
                    .iter()
                    .map(|&id| nodes.node(id))
                    .collect::<Result<Vec<_>, _>>()?;
                nodes
                    .hierarchy
                    .set_dofs(&joints, &values)
                    .map_err(failure)?;
                nodes.edited.extend(ids);
            }
            Operation::NodeSetFree { id, transform } => {
                let node = nodes.node(id)?;
                nodes
                    .hierarchy
                    .set_free(node, dit(&transform))
                    .map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeTransientSet { id, value } => {
                let node = nodes.node(id)?;
                nodes
                    .hierarchy
                    .transient_set(node, TransientValue::Dof(value))
                    .map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeTransientSetFree { id, transform } => {
                let node = nodes.node(id)?;
                nodes
                    .hierarchy
                    .transient_set(node, TransientValue::Variable(dit(&transform)))
                    .map_err(|error| match error {
                        HierarchyError::TransientMismatch => failure(HierarchyError::NotFree),
                        error => failure(error),
                    })?;
                nodes.edited.push(id);
            }
            Operation::NodeTransientValidate { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.transient_validate(node).map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeTransientDiscard { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.transient_discard(node).map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeDock { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.dock(node).map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeUndock { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.undock(node).map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeTransfer { id, new_father } => {
                let node = nodes.node(id)?;
                let father = nodes.node(new_father)?;
                if nodes.hierarchy.kind(father).map_err(failure)?.is_terminal() {
                    return Err(failure(HierarchyError::TerminalHasNoChildren));
                }
                nodes.hierarchy.transfer(node, father).map_err(failure)?;
                nodes.edited.push(id);
            }
            Operation::NodeSetCamera { id, camera } => {
                let node = nodes.node(id)?;
                if *nodes.hierarchy.kind(node).map_err(failure)? != NodeKind::Camera {
                    return Err((
                        ErrorCode::NOT_A_CAMERA,
                        format!("node {id} is not a CAMERA"),
                    ));
                }
                camera_parameters(&camera).map_err(camera_failure)?;
                let (mode, view_node) = lookat_mode(&camera.lookat);
                let view_node = view_node.map(|view| nodes.node(view)).transpose()?;
                if view_node == Some(node) {
                    return Err(bad_argument("a camera cannot be its own view node"));
                }
                let (variable, _) = camera_pose(&mut nodes.hierarchy, node, &mode, view_node)?;
                nodes.hierarchy.set_free(node, variable).map_err(failure)?;
                nodes.cameras.insert(node, camera);
                nodes.edited.push(id);
            }
            Operation::NodeEndStep => nodes.hierarchy.end_step(),
            Operation::NodeRelativeTransform { a, b } => {
                let a = nodes.node(a)?;
                let b = nodes.node(b)?;
                nodes.refresh_cameras();
                let a_from_b = nodes.hierarchy.a_from_b(a, b).map_err(failure)?;
                return Ok(Outcome::Reply(Reply::NodeTransform {
                    transform: transform3(&a_from_b),
                }));
            }
            Operation::InquireNodeGlobalTransform { id } => {
                let node = nodes.node(id)?;
                nodes.refresh_cameras();
                let world_from_node = nodes.hierarchy.world_from_node(node).map_err(failure)?;
                return Ok(Outcome::Reply(Reply::NodeTransform {
                    transform: transform3(&world_from_node),
                }));
            }
            Operation::NodeSolveIk {
                end,
                target,
                position_only,
                max_iterations,
            } => {
                let end = nodes.node(end)?;
                if max_iterations > MAX_IK_ITERATIONS {
                    return Err(bad_argument(format!(
                        "at most {MAX_IK_ITERATIONS} iterations, not {max_iterations}"
                    )));
                }
                let world_from_target = matrix(&target);
                let target = if position_only {
                    IkTarget {
                        position: Some(world_from_target.w_axis.truncate()),
                        orientation: None,
                    }
                } else if Dit::is_rigid_matrix(&world_from_target) {
                    IkTarget::pose(world_from_target)
                } else {
                    return Err(bad_argument("the IK target is not a rigid transform"));
                };
                let options = IkOptions {
                    max_iterations,
                    ..IkOptions::default()
                };
                nodes.refresh_cameras();
                let mut solver = IkSolver::new(&nodes.hierarchy, end).map_err(ik_failure)?;
                let report = solver
                    .solve(&mut nodes.hierarchy, &target, &options)
                    .map_err(ik_failure)?;
                let joints = solver.chain().joints();
                nodes
                    .edited
                    .extend(joints.iter().filter_map(|joint| nodes.ids.get(joint)));
                // The DOFs moved: pictures of the hierarchy are out of date.
                self.model_version = self.model_version.wrapping_add(1);
                return Ok(Outcome::Reply(Reply::IkResult {
                    converged: report.converged,
                    iterations: report.iterations,
                    position_error: report.position_error,
                    orientation_error: report.orientation_error,
                }));
            }
            Operation::InquireNode { id } => {
                let node = nodes.node(id)?;
                let hierarchy = &nodes.hierarchy;
                let name = hierarchy.name(node).map_err(failure)?.to_owned();
                let father = hierarchy
                    .father(node)
                    .map_err(failure)?
                    .and_then(|father| nodes.ids.get(&father).copied());
                let children = nodes.ids_of(hierarchy.children(node).map_err(failure)?);
                let kind = node_kind_spec(hierarchy.kind(node).map_err(failure)?);
                let dof = hierarchy.dof(node).ok();
                return Ok(Outcome::Reply(Reply::Node {
                    name,
                    father,
                    children,
                    kind,
                    dof,
                }));
            }
            Operation::InquireNodeState { id } => {
                let node = nodes.node(id)?;
                nodes.refresh_cameras();
                let has_track = self.playback.has_track(node);
                return nodes.state(node, has_track).map(Outcome::Reply);
            }
            Operation::InquireNodeDerivatives { id, time_step } => {
                let node = nodes.node(id)?;
                let (first, second) = nodes
                    .hierarchy
                    .dof_derivatives(node, time_step)
                    .map_err(failure)?;
                return Ok(Outcome::Reply(Reply::NodeDerivatives { first, second }));
            }
            other => {
                return Err(bad_argument(format!(
                    "{} is not a node operation",
                    other.name()
                )))
            }
        }
        Ok(Outcome::Done)
    }
}

/// The parameters of a CAMERA node that `node_set_camera` has not set.
pub(super) const DEFAULT_CAMERA: CameraSpec = CameraSpec {
    projection: CameraProjection::Parallel {
        window: [-1.0, 1.0, -1.0, 1.0],
    },
    near: -1.0,
    far: 1.0,
    zoom: 1.0,
    lookat: CameraLookat::Default,
};

/// The checked camera parameters of a wire camera specification (its
/// projection, near and far distances and zoom; the lookat mode apart).
pub(super) fn camera_parameters(spec: &CameraSpec) -> Result<CameraParameters, CameraError> {
    let projection = match spec.projection {
        CameraProjection::Parallel {
            window: [u_min, u_max, v_min, v_max],
        } => Projection::Parallel {
            window: Window {
                u_min,
                u_max,
                v_min,
                v_max,
            },
        },
        CameraProjection::Perspective {
            field_of_view,
            aspect,
        } => Projection::Perspective {
            field_of_view,
            aspect,
        },
    };
    CameraParameters::new(projection, spec.near, spec.far, spec.zoom)
}

/// The hierarchy's form of a wire lookat mode, and the application's
/// identifier of its view node (none for the default mode).
fn lookat_mode(lookat: &CameraLookat) -> (LookatMode, Option<i32>) {
    match *lookat {
        CameraLookat::Default => (LookatMode::Default, None),
        CameraLookat::To { view_node, up } => (
            LookatMode::To {
                up: DVec3::from_array(up),
            },
            Some(view_node),
        ),
        CameraLookat::From {
            view_node,
            azimuth,
            elevation,
        } => (LookatMode::From { azimuth, elevation }, Some(view_node)),
        CameraLookat::Bubble {
            view_node,
            azimuth,
            elevation,
            radius,
        } => (
            LookatMode::Bubble {
                azimuth,
                elevation,
                radius,
            },
            Some(view_node),
        ),
    }
}

/// The variable DIT that puts `camera` where `mode` says, relative to its
/// base frame (its father's global DIT times its initial DIT); `None` where
/// the pose cannot be made.
fn camera_variable(
    hierarchy: &mut Hierarchy,
    camera: NodeId,
    mode: &LookatMode,
    view_node: Option<NodeId>,
) -> Option<Dit> {
    camera_pose(hierarchy, camera, mode, view_node)
        .ok()
        .map(|(variable, _)| variable)
}

/// The camera's variable DIT for `mode` (relative to its base frame) and
/// its pose in world coordinates, or why the lookat cannot be made.
fn camera_pose(
    hierarchy: &mut Hierarchy,
    camera: NodeId,
    mode: &LookatMode,
    view_node: Option<NodeId>,
) -> Result<(Dit, CameraPose), Failure> {
    let father = hierarchy
        .father(camera)
        .map_err(failure)?
        .unwrap_or(NodeId::WORLD);
    let world_from_base = hierarchy
        .global(father)
        .map_err(failure)?
        .then(&hierarchy.initial(camera).map_err(failure)?);
    let world_from_view_node = match view_node {
        Some(node) => hierarchy.world_from_node(node).map_err(failure)?,
        None => DMat4::IDENTITY,
    };
    let pose = CameraPose::lookat(mode, world_from_base.direct, world_from_view_node)
        .map_err(camera_failure)?;
    let (base_from_camera, _) = pose.relative_to(world_from_base.inverse, world_from_base.direct);
    Ok((Dit::from_matrix(base_from_camera), pose))
}

/// The error number and message of refused camera parameters.
fn camera_failure(error: CameraError) -> Failure {
    (error.code(), error.to_string())
}

/// The hierarchy's form of a node type.
fn node_kind(spec: NodeKindSpec) -> NodeKind {
    match spec {
        NodeKindSpec::Neutral => NodeKind::Neutral,
        NodeKindSpec::Joint {
            translational,
            limits,
        } => NodeKind::Joint {
            kind: if translational {
                JointKind::Translational
            } else {
                JointKind::Rotational
            },
            limits,
        },
        NodeKindSpec::Free { scalable } => NodeKind::Free { scalable },
        NodeKindSpec::Figure { structure } => NodeKind::Figure { structure },
        NodeKindSpec::Camera => NodeKind::Camera,
        NodeKindSpec::Light { light_index } => NodeKind::Light { light_index },
        NodeKindSpec::Terminal { type_id, data } => NodeKind::Terminal {
            type_id,
            data: Arc::from(data),
        },
    }
}

/// The wire form of a node type.
pub(super) fn node_kind_spec(kind: &NodeKind) -> NodeKindSpec {
    match kind {
        NodeKind::Neutral => NodeKindSpec::Neutral,
        NodeKind::Joint { kind, limits } => NodeKindSpec::Joint {
            translational: *kind == JointKind::Translational,
            limits: *limits,
        },
        NodeKind::Free { scalable } => NodeKindSpec::Free {
            scalable: *scalable,
        },
        NodeKind::Figure { structure } => NodeKindSpec::Figure {
            structure: *structure,
        },
        NodeKind::Camera => NodeKindSpec::Camera,
        NodeKind::Light { light_index } => NodeKindSpec::Light {
            light_index: *light_index,
        },
        NodeKind::Terminal { type_id, data } => NodeKindSpec::Terminal {
            type_id: *type_id,
            data: data.to_vec(),
        },
    }
}

/// The matrix of a wire transform (rows on the wire, columns in glam).
fn matrix(transform: &Transform3) -> DMat4 {
    DMat4::from_cols_array_2d(&transform.rows).transpose()
}

/// The wire form of a matrix.
pub(super) fn transform3(m: &DMat4) -> Transform3 {
    Transform3 {
        rows: m.transpose().to_cols_array_2d(),
    }
}

/// The DIT of a wire transform: the exact rigid inverse where it is rigid,
/// otherwise the general inverse (which the hierarchy checks).
fn dit(transform: &Transform3) -> Dit {
    Dit::from_matrix(matrix(transform))
}

/// The error number and message of a refusal of the hierarchy.
fn failure(error: HierarchyError) -> Failure {
    let code = match error {
        HierarchyError::UnknownNode => ErrorCode::UNKNOWN_NODE,
        HierarchyError::NotAJoint | HierarchyError::TransientMismatch => ErrorCode::NOT_A_JOINT,
        HierarchyError::NotFree => ErrorCode::NOT_A_FREE_NODE,
        HierarchyError::TerminalHasNoChildren => ErrorCode::TERMINAL_HAS_NO_CHILDREN,
        HierarchyError::OutsideLimits => ErrorCode::OUTSIDE_LIMITS,
        HierarchyError::WorldIsInvariant => ErrorCode::WORLD_INVARIANT,
        HierarchyError::Cycle => ErrorCode::NODE_CYCLE,
        HierarchyError::DuplicateName => ErrorCode::NODE_NAME_IN_USE,
        HierarchyError::NotTransient => ErrorCode::NOT_TRANSIENT,
        HierarchyError::Docked | HierarchyError::NotDocked => ErrorCode::DOCK_CONFLICT,
        HierarchyError::InvalidLimits
        | HierarchyError::NotFinite
        | HierarchyError::InvalidTransform
        | HierarchyError::LengthMismatch
        | HierarchyError::InvalidTimeStep
        | HierarchyError::HistoryTooDeep
        | HierarchyError::NotShareable => ErrorCode::BAD_ARGUMENT,
    };
    (code, error.to_string())
}

/// The error number and message of a refused IK solve.
fn ik_failure(error: IkError) -> Failure {
    match error {
        IkError::Hierarchy(error) => failure(error),
        IkError::NoJoints => (ErrorCode::NO_JOINTS, error.to_string()),
        other => bad_argument(other.to_string()),
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use glam::DVec3;

    use super::*;

    #[test]
    fn wire_transforms_are_rows() {
        let t = Transform3::translation(1.0, 2.0, 3.0);
        let m = matrix(&t);
        assert_eq!(m.w_axis.truncate(), DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(transform3(&m), t);
    }

    #[test]
    fn rigid_transforms_get_the_exact_inverse() {
        // A quarter turn about z then a translation by (1, 0, 0).
        let t = Transform3 {
            rows: [
                [0.0, -1.0, 0.0, 1.0],
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
        };
        let d = dit(&t);
        // node_from_father: R^T and -R^T t = (0, 1, 0).
        assert_eq!(d.inverse.w_axis.truncate(), DVec3::new(0.0, 1.0, 0.0));
        assert_eq!(d.inverse.x_axis.truncate(), DVec3::new(0.0, -1.0, 0.0));
    }

    #[test]
    fn a_scaling_is_not_rigid() {
        let mut t = Transform3::IDENTITY;
        t.rows[0][0] = 2.0;
        assert!(!Dit::is_rigid_matrix(&matrix(&t)));
        let d = dit(&t);
        assert_eq!(d.inverse.x_axis.x, 0.5);
    }

    /// A hierarchy with a CAMERA (id 1) at (0, 0, 5) under WORLD and a
    /// FREE view node (id 2) at the origin.
    fn camera_and_view() -> (Nodes, NodeId, NodeId) {
        let mut nodes = Nodes::default();
        let camera = nodes
            .hierarchy
            .create(
                NodeId::WORLD,
                "camera",
                NodeKind::Camera,
                dit(&Transform3::translation(0.0, 0.0, 5.0)),
            )
            .unwrap();
        let view = nodes
            .hierarchy
            .create(
                NodeId::WORLD,
                "view",
                NodeKind::Free { scalable: false },
                Dit::IDENTITY,
            )
            .unwrap();
        for (id, node) in [(1, camera), (2, view)] {
            nodes.by_id.insert(id, node);
            nodes.ids.insert(node, id);
        }
        (nodes, camera, view)
    }

    #[test]
    fn a_camera_without_parameters_has_the_default_ones() {
        let (nodes, camera, _) = camera_and_view();
        assert_eq!(nodes.camera_spec(camera), DEFAULT_CAMERA);
        let parameters = camera_parameters(&DEFAULT_CAMERA).unwrap();
        assert_eq!(
            parameters.projection(),
            Projection::Parallel {
                window: Window {
                    u_min: -1.0,
                    u_max: 1.0,
                    v_min: -1.0,
                    v_max: 1.0
                }
            }
        );
        assert_eq!((parameters.near(), parameters.far()), (-1.0, 1.0));
    }

    #[test]
    fn refreshed_cameras_follow_their_view_node() {
        let (mut nodes, camera, view) = camera_and_view();
        nodes.cameras.insert(
            camera,
            CameraSpec {
                lookat: CameraLookat::Bubble {
                    view_node: 2,
                    azimuth: 0.0,
                    elevation: 0.0,
                    radius: 3.0,
                },
                ..DEFAULT_CAMERA
            },
        );
        nodes.refresh_cameras();
        // Bubble at (0, 0): on the view node's +z axis, 3 away, looking
        // back at it with the view node's axes.
        let at = |nodes: &mut Nodes| {
            nodes
                .hierarchy
                .world_from_node(camera)
                .unwrap()
                .w_axis
                .truncate()
        };
        assert_eq!(at(&mut nodes), DVec3::new(0.0, 0.0, 3.0));
        // The view node moves to (1, 2, 0): the camera to (1, 2, 3).
        nodes
            .hierarchy
            .set_free(view, dit(&Transform3::translation(1.0, 2.0, 0.0)))
            .unwrap();
        nodes.refresh_cameras();
        assert_eq!(at(&mut nodes), DVec3::new(1.0, 2.0, 3.0));
        // Without its view node the camera stays where it was.
        nodes.by_id.remove(&2);
        nodes.hierarchy.delete(view).unwrap();
        nodes.refresh_cameras();
        assert_eq!(at(&mut nodes), DVec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn refusals_carry_the_node_numbers() {
        assert_eq!(
            failure(HierarchyError::OutsideLimits).0,
            ErrorCode::OUTSIDE_LIMITS
        );
        assert_eq!(ik_failure(IkError::NoJoints).0, ErrorCode::NO_JOINTS);
    }
}
