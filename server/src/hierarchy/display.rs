//! What a workstation draws of a posted node branch: the FIGURE nodes of
//! the branch, each with the structure network it displays and where it
//! puts it, and the LIGHT nodes, each with the light table entry it places.
//!
//! A branch is walked depth first from its root, children in creation
//! order, the root first: the order figures are drawn in and in which later
//! LIGHT nodes win over earlier ones for the same light table entry.

use glam::DMat4;

use super::{Hierarchy, HierarchyError, NodeId, NodeKind};

/// A FIGURE node of a branch, placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedFigure {
    /// The FIGURE node.
    pub node: NodeId,
    /// The structure network it displays.
    pub structure: i32,
    /// Its current global transform.
    pub world_from_node: DMat4,
    /// Its transient global transform, when a transient value influences
    /// it.
    pub transient_world_from_node: Option<DMat4>,
}

/// A LIGHT node of a branch, placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedLight {
    /// The LIGHT node.
    pub node: NodeId,
    /// The light table entry it places.
    pub light_index: i32,
    /// Its current global transform.
    pub world_from_node: DMat4,
}

impl Hierarchy {
    /// The nodes of the branch rooted at `root`: `root` first, then depth
    /// first, children in creation order.
    pub fn branch_nodes(&self, root: NodeId) -> Result<Vec<NodeId>, HierarchyError> {
        self.index(root)?;
        let mut branch = Vec::new();
        let mut stack = vec![root];
        while let Some(node) = stack.pop() {
            branch.push(node);
            stack.extend(self.slot(node)?.children.iter().rev());
        }
        Ok(branch)
    }

    /// The FIGURE nodes of the branch rooted at `root`, in branch order
    /// (see [`Hierarchy::branch_nodes`]), placed.
    pub fn branch_figures(&mut self, root: NodeId) -> Result<Vec<PlacedFigure>, HierarchyError> {
        let mut figures = Vec::new();
        for node in self.branch_nodes(root)? {
            let NodeKind::Figure { structure } = *self.kind(node)? else {
                continue;
            };
            let transient_world_from_node = if self.transient_influenced(node)? {
                Some(self.transient_world_from_node(node)?)
            } else {
                None
            };
            figures.push(PlacedFigure {
                node,
                structure,
                world_from_node: self.world_from_node(node)?,
                transient_world_from_node,
            });
        }
        Ok(figures)
    }

    /// The LIGHT nodes of the branch rooted at `root`, in branch order,
    /// placed.
    pub fn branch_lights(&mut self, root: NodeId) -> Result<Vec<PlacedLight>, HierarchyError> {
        let mut lights = Vec::new();
        for node in self.branch_nodes(root)? {
            let NodeKind::Light { light_index } = *self.kind(node)? else {
                continue;
            };
            lights.push(PlacedLight {
                node,
                light_index,
                world_from_node: self.world_from_node(node)?,
            });
        }
        Ok(lights)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use glam::{DQuat, DVec3};

    use super::super::{Dit, JointKind, TransientValue};
    use super::*;

    fn translation(x: f64, y: f64, z: f64) -> Dit {
        Dit::rigid(DQuat::IDENTITY, DVec3::new(x, y, z))
    }

    /// WORLD - hip (JOINT about z at (1, 0, 0)) - thigh (FIGURE 10 at
    /// (0, 2, 0) from the hip), knee (JOINT at (0, 2, 0)) - shin (FIGURE 20
    /// at (0, 1, 0) from the knee) and lamp (LIGHT 3 at (0, 1, 0)); and a
    /// second FIGURE 30 straight under WORLD.
    struct Leg {
        h: Hierarchy,
        hip: NodeId,
        thigh: NodeId,
        knee: NodeId,
        shin: NodeId,
        lamp: NodeId,
    }

    fn leg() -> Leg {
        let joint = NodeKind::Joint {
            kind: JointKind::Rotational,
            limits: [-4.0, 4.0],
        };
        let mut h = Hierarchy::new();
        let hip = h
            .create(
                NodeId::WORLD,
                "hip",
                joint.clone(),
                translation(1.0, 0.0, 0.0),
            )
            .unwrap();
        let thigh = h
            .create(
                hip,
                "thigh",
                NodeKind::Figure { structure: 10 },
                translation(0.0, 2.0, 0.0),
            )
            .unwrap();
        let knee = h
            .create(hip, "knee", joint, translation(0.0, 2.0, 0.0))
            .unwrap();
        let shin = h
            .create(
                knee,
                "shin",
                NodeKind::Figure { structure: 20 },
                translation(0.0, 1.0, 0.0),
            )
            .unwrap();
        let lamp = h
            .create(
                knee,
                "lamp",
                NodeKind::Light { light_index: 3 },
                translation(0.0, 1.0, 0.0),
            )
            .unwrap();
        h.create(
            NodeId::WORLD,
            "other",
            NodeKind::Figure { structure: 30 },
            Dit::IDENTITY,
        )
        .unwrap();
        Leg {
            h,
            hip,
            thigh,
            knee,
            shin,
            lamp,
        }
    }

    fn origin(m: DMat4) -> DVec3 {
        m.transform_point3(DVec3::ZERO)
    }

    fn assert_near(actual: DVec3, expected: DVec3) {
        assert!(
            actual.abs_diff_eq(expected, 1e-12),
            "{actual:?} != {expected:?}"
        );
    }

    #[test]
    fn a_branch_is_walked_depth_first_in_creation_order() {
        let leg = leg();
        assert_eq!(
            leg.h.branch_nodes(leg.hip).unwrap(),
            vec![leg.hip, leg.thigh, leg.knee, leg.shin, leg.lamp]
        );
        assert_eq!(leg.h.branch_nodes(leg.shin).unwrap(), vec![leg.shin]);
    }

    #[test]
    fn figures_of_a_branch_are_placed_by_their_nodes() {
        let mut leg = leg();
        let figures = leg.h.branch_figures(leg.hip).unwrap();
        let structures: Vec<i32> = figures.iter().map(|f| f.structure).collect();
        assert_eq!(structures, vec![10, 20]);
        // At DOF 0 everything is translation: thigh (1, 2, 0), shin (1, 3, 0).
        assert_near(
            origin(figures[0].world_from_node),
            DVec3::new(1.0, 2.0, 0.0),
        );
        assert_near(
            origin(figures[1].world_from_node),
            DVec3::new(1.0, 3.0, 0.0),
        );
        assert!(figures
            .iter()
            .all(|f| f.transient_world_from_node.is_none()));

        // The knee at +90 degrees about z turns the shin's (0, 1, 0) offset
        // into (-1, 0, 0): the shin is at (1, 2, 0) + (-1, 0, 0) = (0, 2, 0).
        leg.h
            .set_dof(leg.knee, std::f64::consts::FRAC_PI_2)
            .unwrap();
        let figures = leg.h.branch_figures(leg.hip).unwrap();
        assert_near(
            origin(figures[0].world_from_node),
            DVec3::new(1.0, 2.0, 0.0),
        );
        assert_near(
            origin(figures[1].world_from_node),
            DVec3::new(0.0, 2.0, 0.0),
        );
    }

    #[test]
    fn a_transient_value_places_the_figures_it_influences_twice() {
        let mut leg = leg();
        leg.h
            .transient_set(leg.knee, TransientValue::Dof(-std::f64::consts::FRAC_PI_2))
            .unwrap();
        let figures = leg.h.branch_figures(leg.hip).unwrap();
        // The thigh is above the knee: not influenced.
        assert_eq!(figures[0].transient_world_from_node, None);
        // The shin stays at (1, 3, 0) now; transiently the knee at -90
        // degrees turns (0, 1, 0) into (1, 0, 0): (1, 2, 0) + (1, 0, 0).
        assert_near(
            origin(figures[1].world_from_node),
            DVec3::new(1.0, 3.0, 0.0),
        );
        let transient = figures[1].transient_world_from_node.unwrap();
        assert_near(origin(transient), DVec3::new(2.0, 2.0, 0.0));

        leg.h.transient_discard(leg.knee).unwrap();
        let figures = leg.h.branch_figures(leg.hip).unwrap();
        assert_eq!(figures[1].transient_world_from_node, None);
    }

    #[test]
    fn lights_of_a_branch_follow_their_joints() {
        let mut leg = leg();
        leg.h.set_dof(leg.hip, std::f64::consts::PI).unwrap();
        let lights = leg.h.branch_lights(leg.hip).unwrap();
        assert_eq!(lights.len(), 1);
        assert_eq!((lights[0].node, lights[0].light_index), (leg.lamp, 3));
        // The hip at 180 degrees turns the lamp's (0, 3, 0) below it into
        // (0, -3, 0): at (1, -3, 0).
        assert_near(
            origin(lights[0].world_from_node),
            DVec3::new(1.0, -3.0, 0.0),
        );
        assert!(leg.h.branch_lights(leg.thigh).unwrap().is_empty());
    }

    #[test]
    fn a_deleted_root_is_an_unknown_node() {
        let mut leg = leg();
        leg.h.delete(leg.knee).unwrap();
        assert_eq!(
            leg.h.branch_nodes(leg.shin),
            Err(HierarchyError::UnknownNode)
        );
        assert_eq!(
            leg.h.branch_figures(leg.knee),
            Err(HierarchyError::UnknownNode)
        );
        assert_eq!(leg.h.branch_figures(leg.hip).unwrap().len(), 1);
    }
}
