//! URDF import: builds a node_3D hierarchy from a robot description.
//!
//! A URDF robot is a tree of links joined by joints. Each joint becomes one
//! node named after the joint, child of its parent link's node, whose
//! initial DIT is the joint's `<origin>` (`R = Rz(yaw) Ry(pitch) Rx(roll)`):
//! `fixed` -> NEUTRAL, `revolute` -> rotational JOINT with the URDF limits,
//! `continuous` -> rotational JOINT without limits, `prismatic` ->
//! translational JOINT, `floating` -> FREE. The child link's frame is the
//! joint node's frame after its motion, so
//! `world_from_child = world_from_parent * origin * motion(q)`.
//!
//! node_3D joints move about or along their local z axis. A joint whose
//! axis is not +z gets the rotation `origin_from_aligned` (taking z onto the
//! axis) appended to its initial DIT, and the link frame becomes a NEUTRAL
//! child named after the link with the inverse alignment as initial DIT:
//! `origin * align * motion_z(q) * align^-1 = origin * motion_axis(q)`
//! exactly. With a +z axis (or a fixed joint) the link shares the joint's
//! node. The root link is a NEUTRAL node under the given father.
//!
//! The description is parsed and checked whole before the hierarchy is
//! touched, so a malformed URDF changes nothing.

use std::collections::HashMap;

use glam::{DQuat, DVec3, EulerRot};

use super::{Dit, Hierarchy, HierarchyError, JointKind, NodeId, NodeKind};

/// Why a URDF could not be imported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UrdfError {
    /// The text is not well-formed XML.
    #[error("URDF is not well-formed XML: {0}")]
    Xml(String),
    /// The document element is not `<robot>`.
    #[error("URDF document element is <{0}>, expected <robot>")]
    NotARobot(String),
    /// An element lacks an attribute or child element the URDF requires.
    #[error("line {line}: <{element}> has no {attribute}")]
    Missing {
        /// The element (with the name of its link or joint where known).
        element: String,
        /// The missing attribute or child element.
        attribute: &'static str,
        /// Line of the element in the document (1-based).
        line: u32,
    },
    /// An attribute is not the number or vector the URDF expects.
    #[error("line {line}: <{element}> attribute {attribute}=\"{value}\" is not {expected}")]
    BadValue {
        /// The element (with the name of its link or joint where known).
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// Its text.
        value: String,
        /// What it should have been.
        expected: &'static str,
        /// Line of the element in the document (1-based).
        line: u32,
    },
    /// A joint has a type this import cannot represent.
    #[error("joint {joint}: unknown or unsupported joint type \"{kind}\" (expected fixed, revolute, continuous, prismatic or floating)")]
    UnknownJointType {
        /// The joint.
        joint: String,
        /// Its `type` attribute.
        kind: String,
    },
    /// A joint's lower limit is above its upper limit.
    #[error("joint {joint}: lower limit {lower} is above upper limit {upper}")]
    InvertedLimits {
        /// The joint.
        joint: String,
        /// Its lower limit.
        lower: f64,
        /// Its upper limit.
        upper: f64,
    },
    /// Two links or two joints have the same name.
    #[error("{0} is defined twice")]
    Duplicate(String),
    /// A joint names a link that does not exist.
    #[error("joint {joint}: unknown link {link}")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The link it names.
        link: String,
    },
    /// A link is the child of two joints (the links do not form a tree).
    #[error("link {0} is the child of more than one joint")]
    MultipleParents(String),
    /// The robot has no link.
    #[error("URDF robot has no link")]
    NoLinks,
    /// Every link is some joint's child: the joints form a cycle.
    #[error("URDF has no root link: its joints form a cycle")]
    NoRoot,
    /// More than one link is no joint's child.
    #[error("URDF has several root links: {0:?}")]
    MultipleRoots(Vec<String>),
    /// Links not reachable from the root: they sit on a cycle of joints.
    #[error("URDF joints form a cycle through links {0:?}")]
    Cycle(Vec<String>),
    /// A node of this name already exists in the hierarchy.
    #[error("a node named {0} already exists in the hierarchy")]
    NameTaken(String),
    /// The hierarchy refused a node.
    #[error("hierarchy: {0}")]
    Hierarchy(#[from] HierarchyError),
}

/// The nodes an import created, by URDF name.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfNodes {
    /// The robot's name attribute.
    pub robot: String,
    /// The node of the root link.
    pub root: NodeId,
    /// Every link's frame node.
    pub links: HashMap<String, NodeId>,
    /// Every joint's node.
    pub joints: HashMap<String, NodeId>,
    /// The JOINT nodes of the revolute, continuous and prismatic joints, in
    /// document order (the usual order of a configuration vector).
    pub movable_joints: Vec<NodeId>,
}

impl UrdfNodes {
    /// The node of the link called `name`.
    pub fn link(&self, name: &str) -> Option<NodeId> {
        self.links.get(name).copied()
    }

    /// The node of the joint called `name`.
    pub fn joint(&self, name: &str) -> Option<NodeId> {
        self.joints.get(name).copied()
    }
}

/// Builds a fresh hierarchy whose WORLD is the URDF root link's frame.
pub fn hierarchy_from_urdf(text: &str) -> Result<(Hierarchy, UrdfNodes), UrdfError> {
    let mut hierarchy = Hierarchy::new();
    let nodes = import_urdf(&mut hierarchy, NodeId::WORLD, text)?;
    Ok((hierarchy, nodes))
}

/// Imports the robot described by `text` under `father`; the root link's
/// node coincides with `father`'s frame. Either every node is created or,
/// on error, none is.
pub fn import_urdf(
    hierarchy: &mut Hierarchy,
    father: NodeId,
    text: &str,
) -> Result<UrdfNodes, UrdfError> {
    let robot = parse(text)?;
    let plan = plan(&robot)?;
    hierarchy.kind(father)?;
    if let Some(taken) = plan
        .node_names()
        .find(|name| hierarchy.node(name).is_some())
    {
        return Err(UrdfError::NameTaken(taken.to_owned()));
    }
    build(hierarchy, father, robot.name, &plan).inspect_err(|_| {
        // The names were free, so a node of the root link's name is ours.
        if let Some(root) = hierarchy.node(&plan.root_link) {
            let _ = hierarchy.delete(root);
        }
    })
}

#[derive(Debug)]
struct Robot {
    name: String,
    links: Vec<String>,
    joints: Vec<Joint>,
}

#[derive(Debug)]
struct Joint {
    name: String,
    kind: UrdfJointKind,
    parent: String,
    child: String,
    origin_rotation: DQuat,
    origin_translation: DVec3,
    axis: DVec3,
}

#[derive(Debug, Clone, Copy)]
enum UrdfJointKind {
    Fixed,
    Revolute { lower: f64, upper: f64 },
    Continuous,
    Prismatic { lower: f64, upper: f64 },
    Floating,
}

fn parse(text: &str) -> Result<Robot, UrdfError> {
    let document = roxmltree::Document::parse(text).map_err(|e| UrdfError::Xml(e.to_string()))?;
    let root = document.root_element();
    if root.tag_name().name() != "robot" {
        return Err(UrdfError::NotARobot(root.tag_name().name().to_owned()));
    }
    let line = |node: roxmltree::Node| document.text_pos_at(node.range().start).row;
    let name = root.attribute("name").unwrap_or_default().to_owned();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for element in root.children().filter(|n| n.is_element()) {
        match element.tag_name().name() {
            "link" => {
                let name = element.attribute("name").ok_or(UrdfError::Missing {
                    element: "link".into(),
                    attribute: "name",
                    line: line(element),
                })?;
                links.push(name.to_owned());
            }
            "joint" => joints.push(parse_joint(element, &line)?),
            _ => {}
        }
    }
    Ok(Robot {
        name,
        links,
        joints,
    })
}

fn parse_joint(
    element: roxmltree::Node,
    line: &dyn Fn(roxmltree::Node) -> u32,
) -> Result<Joint, UrdfError> {
    let missing = |node: roxmltree::Node, element: String, attribute| UrdfError::Missing {
        element,
        attribute,
        line: line(node),
    };
    let name = element
        .attribute("name")
        .ok_or_else(|| missing(element, "joint".into(), "name"))?
        .to_owned();
    let label = format!("joint name=\"{name}\"");
    let kind_text = element
        .attribute("type")
        .ok_or_else(|| missing(element, label.clone(), "type"))?;
    let child_element = |tag: &str| element.children().find(|n| n.has_tag_name(tag));
    let link_of = |tag: &'static str| -> Result<String, UrdfError> {
        let node = child_element(tag).ok_or_else(|| missing(element, label.clone(), tag))?;
        node.attribute("link")
            .map(str::to_owned)
            .ok_or_else(|| missing(node, format!("{tag} of {label}"), "link"))
    };
    let parent = link_of("parent")?;
    let child = link_of("child")?;
    let number = |node: roxmltree::Node, attribute: &'static str, default: f64| {
        node.attribute(attribute).map_or(Ok(default), |value| {
            value
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| UrdfError::BadValue {
                    element: format!("{} of {label}", node.tag_name().name()),
                    attribute,
                    value: value.to_owned(),
                    expected: "a finite number",
                    line: line(node),
                })
        })
    };
    let vector = |node: roxmltree::Node, attribute: &'static str, default: DVec3| {
        node.attribute(attribute).map_or(Ok(default), |value| {
            parse_vector(value).ok_or_else(|| UrdfError::BadValue {
                element: format!("{} of {label}", node.tag_name().name()),
                attribute,
                value: value.to_owned(),
                expected: "three finite numbers",
                line: line(node),
            })
        })
    };
    let (origin_translation, origin_rotation) = match child_element("origin") {
        Some(origin) => {
            let rpy = vector(origin, "rpy", DVec3::ZERO)?;
            (
                vector(origin, "xyz", DVec3::ZERO)?,
                DQuat::from_euler(EulerRot::ZYX, rpy.z, rpy.y, rpy.x),
            )
        }
        None => (DVec3::ZERO, DQuat::IDENTITY),
    };
    let axis = match child_element("axis") {
        Some(axis_element) => {
            let axis = vector(axis_element, "xyz", DVec3::X)?;
            axis.try_normalize().ok_or_else(|| UrdfError::BadValue {
                element: format!("axis of {label}"),
                attribute: "xyz",
                value: axis_element.attribute("xyz").unwrap_or_default().to_owned(),
                expected: "a non-zero vector",
                line: line(axis_element),
            })?
        }
        None => DVec3::X,
    };
    let limits = || -> Result<(f64, f64), UrdfError> {
        let limit =
            child_element("limit").ok_or_else(|| missing(element, label.clone(), "limit"))?;
        let (lower, upper) = (number(limit, "lower", 0.0)?, number(limit, "upper", 0.0)?);
        if lower > upper {
            return Err(UrdfError::InvertedLimits {
                joint: name.clone(),
                lower,
                upper,
            });
        }
        Ok((lower, upper))
    };
    let kind = match kind_text {
        "fixed" => UrdfJointKind::Fixed,
        "revolute" => {
            let (lower, upper) = limits()?;
            UrdfJointKind::Revolute { lower, upper }
        }
        "continuous" => UrdfJointKind::Continuous,
        "prismatic" => {
            let (lower, upper) = limits()?;
            UrdfJointKind::Prismatic { lower, upper }
        }
        "floating" => UrdfJointKind::Floating,
        other => {
            return Err(UrdfError::UnknownJointType {
                joint: name,
                kind: other.to_owned(),
            })
        }
    };
    Ok(Joint {
        name,
        kind,
        parent,
        child,
        origin_rotation,
        origin_translation,
        axis,
    })
}

fn parse_vector(text: &str) -> Option<DVec3> {
    let mut parts = text.split_whitespace().map(str::parse::<f64>);
    let mut next = || parts.next()?.ok().filter(|v| v.is_finite());
    let vector = DVec3::new(next()?, next()?, next()?);
    parts.next().is_none().then_some(vector)
}

/// One node to create (plus, for a non-z axis, its link frame child), in
/// an order where every parent link is created before its child joints.
struct Step {
    name: String,
    parent_link: String,
    child_link: String,
    /// Index of the joint in `Robot::joints`.
    joint: usize,
    kind: NodeKind,
    father_from_node_initial: Dit,
    /// Name of the NEUTRAL link-frame child, for a joint axis other than +z.
    link_frame: Option<String>,
    link_frame_initial: Dit,
}

struct Plan {
    root_link: String,
    steps: Vec<Step>,
}

impl Plan {
    /// The name of every node the plan creates.
    fn node_names(&self) -> impl Iterator<Item = &str> {
        std::iter::once(self.root_link.as_str()).chain(
            self.steps.iter().flat_map(|step| {
                std::iter::once(step.name.as_str()).chain(step.link_frame.as_deref())
            }),
        )
    }
}

fn plan(robot: &Robot) -> Result<Plan, UrdfError> {
    let mut link_index = HashMap::new();
    for (index, link) in robot.links.iter().enumerate() {
        if link_index.insert(link.as_str(), index).is_some() {
            return Err(UrdfError::Duplicate(format!("link {link}")));
        }
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    let mut joint_names = HashMap::new();
    for (index, joint) in robot.joints.iter().enumerate() {
        if joint_names.insert(joint.name.as_str(), index).is_some() {
            return Err(UrdfError::Duplicate(format!("joint {}", joint.name)));
        }
        let find = |link: &str| {
            link_index
                .get(link)
                .copied()
                .ok_or_else(|| UrdfError::UnknownLink {
                    joint: joint.name.clone(),
                    link: link.to_owned(),
                })
        };
        let (parent, child) = (find(&joint.parent)?, find(&joint.child)?);
        if parent_joint[child].replace(index).is_some() {
            return Err(UrdfError::MultipleParents(joint.child.clone()));
        }
        child_joints[parent].push(index);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&link| parent_joint[link].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] if robot.links.is_empty() => return Err(UrdfError::NoLinks),
        [] => return Err(UrdfError::NoRoot),
        [root] => *root,
        _ => {
            return Err(UrdfError::MultipleRoots(
                roots.iter().map(|&l| robot.links[l].clone()).collect(),
            ))
        }
    };
    let mut reached = vec![false; robot.links.len()];
    reached[root] = true;
    let mut steps = Vec::with_capacity(robot.joints.len());
    let mut pending = vec![root];
    while let Some(link) = pending.pop() {
        // Brother joints are created in document order; their links are
        // visited depth first in that order too.
        for &joint_index in &child_joints[link] {
            let joint = &robot.joints[joint_index];
            reached[link_index[joint.child.as_str()]] = true;
            steps.push(step(joint_index, joint));
        }
        for &joint_index in child_joints[link].iter().rev() {
            pending.push(link_index[robot.joints[joint_index].child.as_str()]);
        }
    }
    let unreached: Vec<String> = (0..robot.links.len())
        .filter(|&link| !reached[link])
        .map(|link| robot.links[link].clone())
        .collect();
    if !unreached.is_empty() {
        return Err(UrdfError::Cycle(unreached));
    }
    let plan = Plan {
        root_link: robot.links[root].clone(),
        steps,
    };
    let mut names = std::collections::HashSet::new();
    if let Some(twice) = plan.node_names().find(|name| !names.insert(*name)) {
        return Err(UrdfError::Duplicate(format!("node name {twice}")));
    }
    Ok(plan)
}

fn step(joint_index: usize, joint: &Joint) -> Step {
    let (kind, moves) = match joint.kind {
        UrdfJointKind::Fixed => (NodeKind::Neutral, false),
        UrdfJointKind::Revolute { lower, upper } => (
            NodeKind::Joint {
                kind: JointKind::Rotational,
                limits: [lower, upper],
            },
            true,
        ),
        UrdfJointKind::Continuous => (
            NodeKind::Joint {
                kind: JointKind::Rotational,
                limits: [f64::NEG_INFINITY, f64::INFINITY],
            },
            true,
        ),
        UrdfJointKind::Prismatic { lower, upper } => (
            NodeKind::Joint {
                kind: JointKind::Translational,
                limits: [lower, upper],
            },
            true,
        ),
        UrdfJointKind::Floating => (NodeKind::Free { scalable: false }, false),
    };
    let origin = Dit::rigid(joint.origin_rotation, joint.origin_translation);
    if !moves || joint.axis == DVec3::Z {
        return Step {
            name: joint.name.clone(),
            parent_link: joint.parent.clone(),
            child_link: joint.child.clone(),
            joint: joint_index,
            kind,
            father_from_node_initial: origin,
            link_frame: None,
            link_frame_initial: Dit::IDENTITY,
        };
    }
    let origin_from_aligned = DQuat::from_rotation_arc(DVec3::Z, joint.axis);
    Step {
        name: joint.name.clone(),
        parent_link: joint.parent.clone(),
        child_link: joint.child.clone(),
        joint: joint_index,
        kind,
        father_from_node_initial: origin.then(&Dit::rigid(origin_from_aligned, DVec3::ZERO)),
        link_frame: Some(joint.child.clone()),
        link_frame_initial: Dit::rigid(origin_from_aligned.conjugate(), DVec3::ZERO),
    }
}

fn build(
    hierarchy: &mut Hierarchy,
    father: NodeId,
    robot: String,
    plan: &Plan,
) -> Result<UrdfNodes, UrdfError> {
    let root = hierarchy.create(father, &plan.root_link, NodeKind::Neutral, Dit::IDENTITY)?;
    let mut links = HashMap::from([(plan.root_link.clone(), root)]);
    let mut joints = HashMap::with_capacity(plan.steps.len());
    let mut movable = Vec::new();
    for step in &plan.steps {
        let parent = links
            .get(&step.parent_link)
            .copied()
            .ok_or(HierarchyError::UnknownNode)?;
        let is_joint = matches!(step.kind, NodeKind::Joint { .. });
        let node = hierarchy.create(
            parent,
            &step.name,
            step.kind.clone(),
            step.father_from_node_initial,
        )?;
        let link = match &step.link_frame {
            Some(name) => {
                hierarchy.create(node, name, NodeKind::Neutral, step.link_frame_initial)?
            }
            None => node,
        };
        joints.insert(step.name.clone(), node);
        links.insert(step.child_link.clone(), link);
        if is_joint {
            movable.push((step.joint, node));
        }
    }
    movable.sort_unstable_by_key(|&(joint_index, _)| joint_index);
    Ok(UrdfNodes {
        robot,
        root,
        links,
        joints,
        movable_joints: movable.into_iter().map(|(_, node)| node).collect(),
    })
}
