//! The data hierarchy's operations: the actor owns one [`Hierarchy`] per
//! server, shared by every session, and the application's node
//! identifiers (`i32`s, 0 for WORLD) for its nodes.
//!
//! Editing operations answer nothing unless they fail; a refused one
//! changes nothing (the hierarchy checks everything before it changes
//! anything) and carries the Phigs node error numbers (9101 to 9112), or
//! 9005 for arguments that are not finite or transforms that are not what
//! the node needs. Inquiries answer [`Reply::NodeTransform`],
//! [`Reply::IkResult`] and [`Reply::Node`].
//!
//! Choices of protocol version 1:
//!
//! - `node_transient_set` gives JOINT nodes only a transient DOF.
//! - `node_transfer` to a terminal new father is refused (9109) rather than
//!   inserting a NEUTRAL node the application would have no identifier
//!   for.
//! - A transform from the wire whose rotation block is orthonormal gets the
//!   exact rigid inverse; any other gets the general inverse, and the
//!   hierarchy refuses it unless the node may scale.
//! - `node_solve_ik` takes at most [`MAX_IK_ITERATIONS`] iterations, so one
//!   solve cannot hold the actor for long.

use std::collections::HashMap;
use std::sync::Arc;

use glam::DMat4;
use phigs_protocol::{
    CameraSpec, ErrorCode, NodeKindSpec, Operation, Reply, Transform3, WORLD_NODE,
};

use super::apply::{bad_argument, Failure, Outcome};
use super::{Actor, SessionId};
use crate::hierarchy::ik::{IkError, IkOptions, IkSolver, IkTarget};
use crate::hierarchy::{Dit, Hierarchy, HierarchyError, JointKind, NodeId, NodeKind};

/// The most iterations one `node_solve_ik` may ask for.
pub(super) const MAX_IK_ITERATIONS: u32 = 10_000;

/// The hierarchy and the application's identifiers of its nodes.
#[derive(Debug)]
pub(super) struct Nodes {
    pub(super) hierarchy: Hierarchy,
    pub(super) by_id: HashMap<i32, NodeId>,
    pub(super) ids: HashMap<NodeId, i32>,
    /// The parameters `node_set_camera` gave CAMERA nodes.
    pub(super) cameras: HashMap<NodeId, CameraSpec>,
}

impl Default for Nodes {
    fn default() -> Self {
        Nodes {
            hierarchy: Hierarchy::new(),
            by_id: HashMap::from([(WORLD_NODE, NodeId::WORLD)]),
            ids: HashMap::from([(NodeId::WORLD, WORLD_NODE)]),
            cameras: HashMap::new(),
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
        let _ = session;
        let nodes = &mut self.nodes;
        match op {
            Operation::NodeCreate {
                id,
                father,
                name,
                kind,
                initial,
            } => {
                if nodes.by_id.contains_key(&id) {
                    return Err((
                        ErrorCode::NODE_ID_IN_USE,
                        format!("node identifier {id} is in use"),
                    ));
                }
                let father = nodes.node(father)?;
                let node = nodes
                    .hierarchy
                    .create(father, &name, node_kind(kind), dit(&initial))
                    .map_err(failure)?;
                nodes.by_id.insert(id, node);
                nodes.ids.insert(node, id);
            }
            Operation::NodeDelete { id } => {
                let node = nodes.node(id)?;
                let branch = nodes.branch_ids(node);
                nodes.hierarchy.delete(node).map_err(failure)?;
                for node in branch {
                    if let Some(id) = nodes.ids.remove(&node) {
                        nodes.by_id.remove(&id);
                    }
                }
            }
            Operation::NodeRename { id, name } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.rename(node, &name).map_err(failure)?;
            }
            Operation::NodeSetDof { id, value } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.set_dof(node, value).map_err(failure)?;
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
            }
            Operation::NodeSetFree { id, transform } => {
                let node = nodes.node(id)?;
                nodes
                    .hierarchy
                    .set_free(node, dit(&transform))
                    .map_err(failure)?;
            }
            Operation::NodeTransientSet { id, value } => {
                let node = nodes.node(id)?;
                nodes
                    .hierarchy
                    .transient_set(node, crate::hierarchy::TransientValue::Dof(value))
                    .map_err(failure)?;
            }
            Operation::NodeTransientValidate { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.transient_validate(node).map_err(failure)?;
            }
            Operation::NodeTransientDiscard { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.transient_discard(node).map_err(failure)?;
            }
            Operation::NodeDock { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.dock(node).map_err(failure)?;
            }
            Operation::NodeUndock { id } => {
                let node = nodes.node(id)?;
                nodes.hierarchy.undock(node).map_err(failure)?;
            }
            Operation::NodeTransfer { id, new_father } => {
                let node = nodes.node(id)?;
                let father = nodes.node(new_father)?;
                if nodes.hierarchy.kind(father).map_err(failure)?.is_terminal() {
                    return Err(failure(HierarchyError::TerminalHasNoChildren));
                }
                nodes.hierarchy.transfer(node, father).map_err(failure)?;
            }
            Operation::NodeRelativeTransform { a, b } => {
                let a = nodes.node(a)?;
                let b = nodes.node(b)?;
                let a_from_b = nodes.hierarchy.a_from_b(a, b).map_err(failure)?;
                return Ok(Outcome::Reply(Reply::NodeTransform {
                    transform: transform3(&a_from_b),
                }));
            }
            Operation::InquireNodeGlobalTransform { id } => {
                let node = nodes.node(id)?;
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
                let report = IkSolver::new(&nodes.hierarchy, end)
                    .and_then(|mut solver| solver.solve(&mut nodes.hierarchy, &target, &options))
                    .map_err(ik_failure)?;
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
                let children = hierarchy
                    .children(node)
                    .map_err(failure)?
                    .iter()
                    .filter_map(|child| nodes.ids.get(child).copied())
                    .collect();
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
fn node_kind_spec(kind: &NodeKind) -> NodeKindSpec {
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
fn transform3(m: &DMat4) -> Transform3 {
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

    #[test]
    fn refusals_carry_the_node_numbers() {
        assert_eq!(
            failure(HierarchyError::OutsideLimits).0,
            ErrorCode::OUTSIDE_LIMITS
        );
        assert_eq!(ik_failure(IkError::NoJoints).0, ErrorCode::NO_JOINTS);
    }
}
