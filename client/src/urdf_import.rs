//! URDF import over the protocol: a robot description becomes the
//! `node_create` operations that build its node_3D hierarchy on a server,
//! as `phigs node import-urdf` sends them.
//!
//! The description is translated by the server crate's importer
//! ([`phigs_server::hierarchy::urdf`]) into a local hierarchy, which is then
//! walked depth first (children in creation order) from the root link's
//! node: node `first_id` is the root link, under `father`, and each later
//! node takes the next identifier, with the name, type and initial
//! transform the importer gave it. [`import`] checks the identifiers are
//! free first and, if the server refuses one node, deletes the ones it
//! created, so a failed import leaves the server's hierarchy as it was.

use std::collections::BTreeMap;

use phigs_protocol::{ErrorCode, NodeKindSpec, Operation, PhigsError, Transform3};
use phigs_server::hierarchy::urdf::{hierarchy_from_urdf, UrdfError};
use phigs_server::hierarchy::{Hierarchy, JointKind, NodeId, NodeKind};

use crate::client::Client;
use crate::error::ClientError;

/// One node of an import, as it is created on the server.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedNode {
    /// The node identifier it gets.
    pub id: i32,
    /// Its father's identifier.
    pub father: i32,
    /// Its name (the URDF joint's, or the link's for the root and for link
    /// frames of joints whose axis is not +z).
    pub name: String,
    /// Its type.
    pub kind: NodeKindSpec,
    /// Its constant initial transform, `father_from_node`.
    pub initial: Transform3,
}

impl ImportedNode {
    /// The `node_create` that makes it.
    pub fn operation(&self) -> Operation {
        Operation::NodeCreate {
            id: self.id,
            father: self.father,
            name: self.name.clone(),
            kind: self.kind.clone(),
            initial: self.initial,
        }
    }
}

/// A URDF robot translated into nodes to create.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfImport {
    /// The robot's name attribute.
    pub robot: String,
    /// The nodes, depth first from the root link's node.
    pub nodes: Vec<ImportedNode>,
    /// The node identifier of every URDF link's frame.
    pub links: BTreeMap<String, i32>,
    /// The node identifier of every URDF joint.
    pub joints: BTreeMap<String, i32>,
    /// The JOINT nodes of the movable URDF joints, in document order (the
    /// usual order of a configuration vector).
    pub movable_joints: Vec<i32>,
}

/// Why an import failed.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The description is not a URDF this import can represent.
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// The identifiers `first_id..` would overflow or include WORLD's 0.
    #[error("node identifiers {first_id} to {first_id}+{count} do not fit: they must be nonzero 32-bit integers")]
    IdentifiersOutOfRange {
        /// The first identifier asked for.
        first_id: i32,
        /// How many nodes the robot needs.
        count: usize,
    },
    /// A node identifier the import needs is taken.
    #[error(
        "node identifier {id} is already in use (by node \"{name}\"); choose another --first-id"
    )]
    IdInUse {
        /// The identifier.
        id: i32,
        /// The name of the node holding it.
        name: String,
    },
    /// The father node does not exist or cannot have children.
    #[error("cannot import under node {father}: {reason}")]
    BadFather {
        /// The father asked for.
        father: i32,
        /// Why it cannot be the father.
        reason: String,
    },
    /// The server refused a node; the nodes created before it were
    /// deleted again.
    #[error("the server refused node {id} (\"{name}\"): {error}; nothing was imported")]
    Refused {
        /// The node's identifier.
        id: i32,
        /// Its name.
        name: String,
        /// The server's error.
        error: PhigsError,
    },
    /// The connection failed.
    #[error(transparent)]
    Client(#[from] ClientError),
}

/// Translates the URDF `text` into the nodes that build it under `father`,
/// with identifiers from `first_id` on.
pub fn plan(text: &str, father: i32, first_id: i32) -> Result<UrdfImport, ImportError> {
    let (hierarchy, urdf) = hierarchy_from_urdf(text)?;
    let order = depth_first(&hierarchy, urdf.root);
    let out_of_range = || ImportError::IdentifiersOutOfRange {
        first_id,
        count: order.len(),
    };
    let count = i32::try_from(order.len()).map_err(|_| out_of_range())?;
    let last_id = first_id.checked_add(count - 1).ok_or_else(out_of_range)?;
    if first_id <= 0 && last_id >= 0 {
        return Err(out_of_range());
    }
    let ids: BTreeMap<NodeId, i32> = order.iter().copied().zip(first_id..).collect();
    let id_of = |node: &NodeId| ids.get(node).copied();
    let mut nodes = Vec::with_capacity(order.len());
    for node in &order {
        let father_id = match hierarchy.father(*node).map_err(UrdfError::from)? {
            Some(parent) if parent != NodeId::WORLD => id_of(&parent).unwrap_or(father),
            _ => father,
        };
        let direct = hierarchy.initial(*node).map_err(UrdfError::from)?.direct;
        nodes.push(ImportedNode {
            id: id_of(node).unwrap_or(first_id),
            father: father_id,
            name: hierarchy.name(*node).map_err(UrdfError::from)?.to_owned(),
            kind: kind_spec(hierarchy.kind(*node).map_err(UrdfError::from)?),
            initial: Transform3 {
                rows: direct.transpose().to_cols_array_2d(),
            },
        });
    }
    let named = |map: &std::collections::HashMap<String, NodeId>| -> BTreeMap<String, i32> {
        map.iter()
            .filter_map(|(name, node)| Some((name.clone(), id_of(node)?)))
            .collect()
    };
    Ok(UrdfImport {
        links: named(&urdf.links),
        joints: named(&urdf.joints),
        movable_joints: urdf.movable_joints.iter().filter_map(id_of).collect(),
        robot: urdf.robot,
        nodes,
    })
}

/// Creates the nodes of `import` on the server `client` talks to: all of
/// them, or (when the server refuses one) none.
pub async fn import(client: &mut Client, import: &UrdfImport) -> Result<(), ImportError> {
    let Some(first) = import.nodes.first() else {
        return Ok(());
    };
    check_father(client, first.father).await?;
    for node in &import.nodes {
        match client.request(Operation::InquireNode { id: node.id }).await {
            Ok(phigs_protocol::Reply::Node { name, .. }) => {
                return Err(ImportError::IdInUse { id: node.id, name })
            }
            Err(ClientError::Phigs(error)) if error.code == ErrorCode::UNKNOWN_NODE => {}
            Ok(_) => return Err(ClientError::UnexpectedReply("inquire_node").into()),
            Err(error) => return Err(error.into()),
        }
    }
    let mut sequence_numbers = Vec::with_capacity(import.nodes.len());
    for node in &import.nodes {
        sequence_numbers.push(client.send(node.operation()).await?);
    }
    let answers = client.sync().await?;
    let refused = |seq: u64| {
        answers
            .iter()
            .find(|answer| answer.seq == seq)
            .and_then(|answer| answer.outcome.as_ref().err())
    };
    let Some((node, error)) = import
        .nodes
        .iter()
        .zip(&sequence_numbers)
        .find_map(|(node, &seq)| refused(seq).map(|error| (node, error.clone())))
    else {
        return Ok(());
    };
    for (created, _) in import
        .nodes
        .iter()
        .zip(&sequence_numbers)
        .filter(|(_, &seq)| refused(seq).is_none())
        .rev()
    {
        client
            .send(Operation::NodeDelete { id: created.id })
            .await?;
    }
    client.sync().await?;
    Err(ImportError::Refused {
        id: node.id,
        name: node.name.clone(),
        error,
    })
}

/// Checks `father` exists and may have children.
async fn check_father(client: &mut Client, father: i32) -> Result<(), ImportError> {
    let bad = |reason: String| ImportError::BadFather { father, reason };
    match client.request(Operation::InquireNode { id: father }).await {
        Ok(phigs_protocol::Reply::Node { kind, .. }) => match kind {
            NodeKindSpec::Neutral | NodeKindSpec::Joint { .. } | NodeKindSpec::Free { .. } => {
                Ok(())
            }
            _ => Err(bad(
                "it is a terminal node, which has no children".to_owned()
            )),
        },
        Ok(_) => Err(ClientError::UnexpectedReply("inquire_node").into()),
        Err(ClientError::Phigs(error)) => Err(bad(error.message)),
        Err(error) => Err(error.into()),
    }
}

/// The branch rooted at `root`, depth first, children in creation order.
fn depth_first(hierarchy: &Hierarchy, root: NodeId) -> Vec<NodeId> {
    let mut order = Vec::new();
    let mut stack = vec![root];
    while let Some(node) = stack.pop() {
        order.push(node);
        if let Ok(children) = hierarchy.children(node) {
            stack.extend(children.iter().rev());
        }
    }
    order
}

/// The wire form of a node type.
fn kind_spec(kind: &NodeKind) -> NodeKindSpec {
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    const TWO_LINK: &str = r#"<robot name="arm">
      <link name="base"/><link name="upper"/><link name="lower"/><link name="tool"/>
      <joint name="shoulder" type="revolute">
        <parent link="base"/><child link="upper"/>
        <origin xyz="0 0 1"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1"/>
      </joint>
      <joint name="elbow" type="prismatic">
        <parent link="upper"/><child link="lower"/>
        <origin xyz="1 0 0"/><axis xyz="0 0 1"/>
        <limit lower="0" upper="0.5"/>
      </joint>
      <joint name="flange" type="fixed">
        <parent link="base"/><child link="tool"/>
        <origin xyz="0 2 0"/>
      </joint>
    </robot>"#;

    #[test]
    fn nodes_come_depth_first_with_consecutive_identifiers() {
        let import = plan(TWO_LINK, 7, 100).unwrap();
        assert_eq!(import.robot, "arm");
        let rows: Vec<(i32, i32, &str)> = import
            .nodes
            .iter()
            .map(|n| (n.id, n.father, n.name.as_str()))
            .collect();
        // Brother joints come in document order: base's sons are
        // shoulder (with its son elbow), then flange.
        assert_eq!(
            rows,
            [
                (100, 7, "base"),
                (101, 100, "shoulder"),
                (102, 101, "elbow"),
                (103, 100, "flange"),
            ]
        );
        assert_eq!(import.nodes[0].kind, NodeKindSpec::Neutral);
        assert_eq!(
            import.nodes[1].kind,
            NodeKindSpec::Joint {
                translational: false,
                limits: [-1.0, 1.0]
            }
        );
        assert_eq!(
            import.nodes[2].kind,
            NodeKindSpec::Joint {
                translational: true,
                limits: [0.0, 0.5]
            }
        );
        assert_eq!(import.nodes[3].kind, NodeKindSpec::Neutral);
        assert_eq!(import.nodes[0].initial, Transform3::IDENTITY);
        assert_eq!(
            import.nodes[1].initial,
            Transform3::translation(0.0, 0.0, 1.0)
        );
        assert_eq!(
            import.nodes[3].initial,
            Transform3::translation(0.0, 2.0, 0.0)
        );
        assert_eq!(import.links["tool"], 103);
        assert_eq!(import.links["lower"], 102);
        assert_eq!(import.joints["elbow"], 102);
        assert_eq!(import.movable_joints, [101, 102]);
        assert_eq!(
            import.nodes[2].operation(),
            Operation::NodeCreate {
                id: 102,
                father: 101,
                name: "elbow".into(),
                kind: import.nodes[2].kind.clone(),
                initial: Transform3::translation(1.0, 0.0, 0.0),
            }
        );
    }

    #[test]
    fn identifiers_must_not_overflow_or_cross_world() {
        assert!(matches!(
            plan(TWO_LINK, 0, i32::MAX - 2),
            Err(ImportError::IdentifiersOutOfRange { count: 4, .. })
        ));
        assert!(matches!(
            plan(TWO_LINK, 0, -2),
            Err(ImportError::IdentifiersOutOfRange { .. })
        ));
        assert_eq!(plan(TWO_LINK, 0, -4).unwrap().nodes[3].id, -1);
    }

    #[test]
    fn a_bad_description_is_refused_with_the_importers_reason() {
        let error = plan("<robot name='x'><link name='a'/><joint", 0, 1).unwrap_err();
        assert!(matches!(error, ImportError::Urdf(UrdfError::Xml(_))));
        let error = plan("<robot name='x'/>", 0, 1).unwrap_err();
        assert_eq!(error.to_string(), "URDF robot has no link");
    }
}
