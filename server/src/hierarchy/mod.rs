//! The data hierarchy of section 4.4 of the reference chapter (Boulic and
//! Renault, "3D Hierarchies for Animation"): node_3D frames under an
//! invariant WORLD node, each with a constant initial DIT to its father, an
//! optional variable DIT (JOINT, FREE, CAMERA) and a global DIT to WORLD.
//!
//! The nodes live in an arena ([`Hierarchy`]): compact hot arrays (father,
//! depth, flags, initial transforms, motion and global DITs) beside cold
//! records (name, type, children). The inverse of a rigid initial DIT is
//! its rigid inverse, computed when needed; only the few initial DITs that
//! scale keep theirs. Setting a variable only marks the node; the global
//! DITs of the marked nodes' subtrees are recomputed before the next read
//! ([`Hierarchy::update`]), so the cost follows the changed subtree, not
//! the tree. Relative transforms come from two global DITs, without a
//! walk ([`Hierarchy::a_from_b`]).
//!
//! Beside the update: memorisation of the two previous values of every
//! variable over explicit steps ([`Hierarchy::end_step`]), transient
//! variable DITs ([`Hierarchy::transient_set`]), editing (delete, rename,
//! transfer), docking of a child hierarchy of WORLD or of a branch
//! ([`Hierarchy::dock`], [`Hierarchy::dock_branch`]), and sharing of
//! terminal data and of sub-hierarchies ([`Hierarchy::sharing`],
//! [`Hierarchy::instance_global`]).

pub mod camera;
mod display;
mod dit;
mod dock;
mod edit;
pub mod ik;
pub mod jacobian;
pub mod keyframes;
mod memory;
mod node;
#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod proptests;
#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests;
mod transient;
mod update;
#[cfg(feature = "urdf")]
pub mod urdf;

use std::collections::HashMap;

pub use display::{PlacedFigure, PlacedLight};
pub use dit::Dit;
pub use node::{JointKind, NodeId, NodeKind};
pub use transient::TransientValue;

use dit::{rigid_inverse, AffineDit};
use dock::Dock;
use glam::DAffine3;
use node::{History, Motion, SharedDatum, Slot, VariableDit};

/// Why a hierarchy operation was refused (a refused operation changes
/// nothing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum HierarchyError {
    /// No such node (never created, or deleted).
    #[error("no such node")]
    UnknownNode,
    /// A DOF operation on a node that is not a JOINT.
    #[error("the node is not a JOINT")]
    NotAJoint,
    /// A variable DIT for a node that is neither FREE nor CAMERA.
    #[error("the node has no variable DIT")]
    NotFree,
    /// A child asked of a terminal node.
    #[error("terminal nodes have no children")]
    TerminalHasNoChildren,
    /// A DOF value outside the joint's limits (values are refused, not
    /// clamped).
    #[error("the value is outside the joint limits")]
    OutsideLimits,
    /// Joint limits that are NaN or not in increasing order.
    #[error("invalid joint limits")]
    InvalidLimits,
    /// A value that is not finite.
    #[error("the value is not finite")]
    NotFinite,
    /// The WORLD node cannot be edited, moved or docked.
    #[error("the WORLD node is invariant")]
    WorldIsInvariant,
    /// A transfer under the node's own branch.
    #[error("the new father is in the transferred branch")]
    Cycle,
    /// A name another node has.
    #[error("the name is taken")]
    DuplicateName,
    /// A DIT whose parts are not finite, not affine or not inverse of each
    /// other, or a scaled DIT for a node that must stay rigid.
    #[error("invalid DIT")]
    InvalidTransform,
    /// Two slices of different lengths.
    #[error("the lists have different lengths")]
    LengthMismatch,
    /// A time step that is not positive and finite.
    #[error("invalid time step")]
    InvalidTimeStep,
    /// More steps back than are memorised (two).
    #[error("only two steps back are memorised")]
    HistoryTooDeep,
    /// A transient operation on a node that holds no transient value.
    #[error("the node holds no transient value")]
    NotTransient,
    /// A transient value of the wrong type for the node.
    #[error("the transient value does not fit the node")]
    TransientMismatch,
    /// A transfer of a branch holding a dock, or a dock path crossing
    /// another one.
    #[error("a dock is in the way")]
    Docked,
    /// Undocking a node that is not a dock.
    #[error("the node is not docked")]
    NotDocked,
    /// Sharing the datum of a node that has none to share.
    #[error("the node has no datum to share")]
    NotShareable,
}

/// `flags` bits.
const DIRTY: u8 = 1;
/// The initial DIT is rigid.
const INITIAL_RIGID: u8 = 2;
/// The global DIT is rigid (its inverse is the transposed direct).
const GLOBAL_RIGID: u8 = 4;
/// The node is on the path from a dock up to its hierarchy's root.
const DOCK_PATH: u8 = 8;
/// The node is the root of a docked hierarchy or branch.
const DOCK_ROOT: u8 = 16;

/// The father of WORLD and of free slots.
const NO_FATHER: u32 = u32::MAX;

/// A data hierarchy: the WORLD node and the node_3D frames under it.
#[derive(Clone, Debug)]
pub struct Hierarchy {
    slots: Vec<Slot>,
    father: Vec<u32>,
    depth: Vec<u32>,
    flags: Vec<u8>,
    /// The direct initial DITs; their inverses are the rigid inverses, or,
    /// for the few that are not rigid, kept in `initial_inverses`.
    initial: Vec<DAffine3>,
    initial_inverses: HashMap<u32, DAffine3>,
    motion: Vec<Motion>,
    global: Vec<AffineDit>,
    spare_slots: Vec<u32>,
    variables: Vec<VariableDit>,
    spare_variables: Vec<u32>,
    names: HashMap<Box<str>, NodeId>,
    shares: HashMap<SharedDatum, Vec<NodeId>>,
    /// Marked nodes whose subtrees the next update recomputes.
    marked: Vec<u32>,
    /// Scratch stack of the update walks.
    stack: Vec<u32>,
    /// The current step of the memorisation.
    step: u64,
    docks: Vec<Dock>,
    transient: transient::TransientState,
}

impl Default for Hierarchy {
    fn default() -> Self {
        Hierarchy::new()
    }
}

impl Hierarchy {
    /// A hierarchy holding only WORLD (named "WORLD").
    pub fn new() -> Self {
        let mut names = HashMap::new();
        names.insert(Box::from("WORLD"), NodeId::WORLD);
        Hierarchy {
            slots: vec![Slot {
                generation: 0,
                alive: true,
                name: Box::from("WORLD"),
                kind: NodeKind::Neutral,
                children: Vec::new(),
            }],
            father: vec![NO_FATHER],
            depth: vec![0],
            flags: vec![INITIAL_RIGID | GLOBAL_RIGID],
            initial: vec![DAffine3::IDENTITY],
            initial_inverses: HashMap::new(),
            motion: vec![Motion::Fixed],
            global: vec![AffineDit::IDENTITY],
            spare_slots: Vec::new(),
            variables: Vec::new(),
            spare_variables: Vec::new(),
            names,
            shares: HashMap::new(),
            marked: Vec::new(),
            stack: Vec::new(),
            step: 0,
            docks: Vec::new(),
            transient: transient::TransientState::default(),
        }
    }

    /// Creates a node under `father`, placed by the constant initial DIT
    /// `father_from_node_initial`. An empty name leaves the node anonymous
    /// (not found by [`Hierarchy::node`]); other names must be unique. A
    /// JOINT starts at the value of its limits nearest 0; a FREE or CAMERA
    /// starts with the identity variable DIT.
    pub fn create(
        &mut self,
        father: NodeId,
        name: &str,
        kind: NodeKind,
        father_from_node_initial: Dit,
    ) -> Result<NodeId, HierarchyError> {
        let father_index = self.index(father)?;
        if self.slots[father_index as usize].kind.is_terminal() {
            return Err(HierarchyError::TerminalHasNoChildren);
        }
        if !name.is_empty() && self.names.contains_key(name) {
            return Err(HierarchyError::DuplicateName);
        }
        let initial = AffineDit::checked(&father_from_node_initial)
            .ok_or(HierarchyError::InvalidTransform)?;
        let motion = match &kind {
            NodeKind::Joint { kind, limits } => {
                let [lowest, highest] = *limits;
                if lowest.is_nan() || highest.is_nan() || lowest > highest {
                    return Err(HierarchyError::InvalidLimits);
                }
                joint_motion(*kind, 0.0_f64.clamp(lowest, highest), self.step)
            }
            NodeKind::Free { .. } | NodeKind::Camera => Motion::Variable(u32::MAX),
            _ => Motion::Fixed,
        };
        Ok(self.insert(father_index, name, kind, initial, motion))
    }

    /// Creates a terminal node under `father` that shares the typed datum
    /// of the terminal node `shared` (section 4.4.3.2) while being placed
    /// on its own by `father_from_node_initial`.
    pub fn share(
        &mut self,
        father: NodeId,
        name: &str,
        shared: NodeId,
        father_from_node_initial: Dit,
    ) -> Result<NodeId, HierarchyError> {
        let kind = self.kind(shared)?;
        if SharedDatum::of(kind).is_none() {
            return Err(HierarchyError::NotShareable);
        }
        let kind = kind.clone();
        self.create(father, name, kind, father_from_node_initial)
    }

    /// Stores a checked node; `Motion::Variable` gets its table entry here.
    fn insert(
        &mut self,
        father: u32,
        name: &str,
        kind: NodeKind,
        initial: AffineDit,
        motion: Motion,
    ) -> NodeId {
        let motion = match motion {
            Motion::Variable(_) => {
                let variable = VariableDit {
                    value: AffineDit::IDENTITY,
                    rigid: true,
                    history: History::new(AffineDit::IDENTITY, self.step),
                };
                let index = match self.spare_variables.pop() {
                    Some(index) => {
                        self.variables[index as usize] = variable;
                        index
                    }
                    None => {
                        self.variables.push(variable);
                        (self.variables.len() - 1) as u32
                    }
                };
                Motion::Variable(index)
            }
            other => other,
        };
        let depth = self.depth[father as usize] + 1;
        let datum = SharedDatum::of(&kind);
        let slot = |generation| Slot {
            generation,
            alive: true,
            name: Box::from(name),
            kind,
            children: Vec::new(),
        };
        let id = match self.spare_slots.pop() {
            Some(index) => {
                let i = index as usize;
                let generation = self.slots[i].generation;
                self.slots[i] = slot(generation);
                self.father[i] = father;
                self.depth[i] = depth;
                self.flags[i] = 0;
                self.motion[i] = motion;
                NodeId { index, generation }
            }
            None => {
                self.slots.push(slot(0));
                self.father.push(father);
                self.depth.push(depth);
                self.flags.push(0);
                self.initial.push(DAffine3::IDENTITY);
                self.motion.push(motion);
                self.global.push(AffineDit::IDENTITY);
                NodeId {
                    index: (self.slots.len() - 1) as u32,
                    generation: 0,
                }
            }
        };
        self.set_initial(id.index, initial);
        self.slots[father as usize].children.push(id);
        if !name.is_empty() {
            self.names.insert(Box::from(name), id);
        }
        if let Some(datum) = datum {
            self.shares.entry(datum).or_default().push(id);
        }
        self.mark(id.index);
        id
    }

    /// The node called `name`.
    pub fn node(&self, name: &str) -> Option<NodeId> {
        self.names.get(name).copied()
    }

    /// The node's name (empty for an anonymous node).
    pub fn name(&self, id: NodeId) -> Result<&str, HierarchyError> {
        Ok(&self.slot(id)?.name)
    }

    /// The node's father; `None` for WORLD.
    pub fn father(&self, id: NodeId) -> Result<Option<NodeId>, HierarchyError> {
        let index = self.index(id)?;
        Ok(match self.father[index as usize] {
            NO_FATHER => None,
            father => Some(self.id_of(father)),
        })
    }

    /// The node's children, in creation order.
    pub fn children(&self, id: NodeId) -> Result<&[NodeId], HierarchyError> {
        Ok(&self.slot(id)?.children)
    }

    /// The node's type and datum.
    pub fn kind(&self, id: NodeId) -> Result<&NodeKind, HierarchyError> {
        Ok(&self.slot(id)?.kind)
    }

    /// The node's constant initial DIT to its father.
    pub fn initial(&self, id: NodeId) -> Result<Dit, HierarchyError> {
        let index = self.index(id)?;
        Ok(self.initial_dit(index).to_dit())
    }

    /// How many nodes the hierarchy holds, WORLD included.
    pub fn len(&self) -> usize {
        self.slots.len() - self.spare_slots.len()
    }

    /// Whether the hierarchy holds only WORLD.
    pub fn is_empty(&self) -> bool {
        self.len() == 1
    }

    /// Sets the DOF of a JOINT. A value outside the limits is refused
    /// ([`HierarchyError::OutsideLimits`]), not clamped.
    pub fn set_dof(&mut self, joint: NodeId, value: f64) -> Result<(), HierarchyError> {
        let index = self.checked_dof(joint, value)?;
        self.write_dof(index, value);
        Ok(())
    }

    /// Sets the DOFs of several JOINTs (a whole pose in one call): all of
    /// them or, if one is refused, none.
    pub fn set_dofs(&mut self, joints: &[NodeId], values: &[f64]) -> Result<(), HierarchyError> {
        if joints.len() != values.len() {
            return Err(HierarchyError::LengthMismatch);
        }
        for (&joint, &value) in joints.iter().zip(values) {
            self.checked_dof(joint, value)?;
        }
        for (&joint, &value) in joints.iter().zip(values) {
            self.write_dof(joint.index, value);
        }
        Ok(())
    }

    /// The current DOF of a JOINT.
    pub fn dof(&self, joint: NodeId) -> Result<f64, HierarchyError> {
        let index = self.index(joint)?;
        match self.motion[index as usize] {
            Motion::Rotational { q, .. } | Motion::Translational { q, .. } => Ok(q),
            _ => Err(HierarchyError::NotAJoint),
        }
    }

    /// The lowest and highest DOF of a JOINT.
    pub fn limits(&self, joint: NodeId) -> Result<[f64; 2], HierarchyError> {
        match self.kind(joint)? {
            NodeKind::Joint { limits, .. } => Ok(*limits),
            _ => Err(HierarchyError::NotAJoint),
        }
    }

    /// Sets the variable DIT of a FREE or CAMERA node
    /// (`father_from_node = initial.direct * variable.direct`). It must be
    /// rigid unless the node is a scalable FREE.
    pub fn set_free(
        &mut self,
        free: NodeId,
        father_from_node_variable: Dit,
    ) -> Result<(), HierarchyError> {
        let (index, variable, rigid) = self.checked_free(free, &father_from_node_variable)?;
        self.write_free(index, variable, rigid);
        Ok(())
    }

    /// The current variable DIT of a FREE or CAMERA node.
    pub fn free(&self, free: NodeId) -> Result<Dit, HierarchyError> {
        let index = self.index(free)?;
        match self.motion[index as usize] {
            Motion::Variable(v) => Ok(self.variables[v as usize].value.to_dit()),
            _ => Err(HierarchyError::NotFree),
        }
    }

    /// Checks a DOF value for a joint; returns the joint's index.
    fn checked_dof(&self, joint: NodeId, value: f64) -> Result<u32, HierarchyError> {
        let [lowest, highest] = self.limits(joint)?;
        if !value.is_finite() {
            return Err(HierarchyError::NotFinite);
        }
        if value < lowest || value > highest {
            return Err(HierarchyError::OutsideLimits);
        }
        Ok(joint.index)
    }

    /// Writes a checked DOF, memorising the previous value.
    fn write_dof(&mut self, index: u32, value: f64) {
        let step = self.step;
        match &mut self.motion[index as usize] {
            Motion::Rotational {
                q,
                cos,
                sin,
                history,
            } => {
                history.before_set(*q, step);
                (*sin, *cos) = value.sin_cos();
                *q = value;
            }
            Motion::Translational { q, history } => {
                history.before_set(*q, step);
                *q = value;
            }
            _ => return,
        }
        self.mark(index);
    }

    /// Checks a variable DIT for a node; returns the node's index, the
    /// checked DIT and whether it is rigid.
    fn checked_free(
        &self,
        free: NodeId,
        dit: &Dit,
    ) -> Result<(u32, AffineDit, bool), HierarchyError> {
        let scalable = match self.kind(free)? {
            NodeKind::Free { scalable } => *scalable,
            NodeKind::Camera => false,
            _ => return Err(HierarchyError::NotFree),
        };
        let variable = AffineDit::checked(dit).ok_or(HierarchyError::InvalidTransform)?;
        let rigid = variable.is_rigid();
        if !rigid && !scalable {
            return Err(HierarchyError::InvalidTransform);
        }
        Ok((free.index, variable, rigid))
    }

    /// Writes a checked variable DIT, memorising the previous one.
    fn write_free(&mut self, index: u32, value: AffineDit, rigid: bool) {
        let Motion::Variable(v) = self.motion[index as usize] else {
            return;
        };
        let step = self.step;
        let variable = &mut self.variables[v as usize];
        variable.history.before_set(variable.value, step);
        variable.value = value;
        variable.rigid = rigid;
        self.mark(index);
    }

    /// Marks a node whose local DIT changed: the next update recomputes
    /// its subtree, or, on the path from a dock up to its root, the whole
    /// docked hierarchy.
    fn mark(&mut self, index: u32) {
        let start = self.motion_root(index);
        // A node whose father is marked is recomputed with the father.
        if self.flags[self.father[start as usize] as usize] & DIRTY == 0 {
            self.mark_subtree(start);
        }
        self.transient.stale = true;
    }

    /// A node's initial DIT.
    fn initial_dit(&self, index: u32) -> AffineDit {
        let direct = self.initial[index as usize];
        let inverse = if self.flags[index as usize] & INITIAL_RIGID != 0 {
            rigid_inverse(&direct)
        } else {
            // Every initial DIT that is not rigid has its inverse kept.
            self.initial_inverses
                .get(&index)
                .copied()
                .unwrap_or_else(|| rigid_inverse(&direct))
        };
        AffineDit { direct, inverse }
    }

    /// Sets a node's initial DIT.
    fn set_initial(&mut self, index: u32, initial: AffineDit) {
        self.initial[index as usize] = initial.direct;
        if initial.is_rigid() {
            self.flags[index as usize] |= INITIAL_RIGID;
            self.initial_inverses.remove(&index);
        } else {
            self.flags[index as usize] &= !INITIAL_RIGID;
            self.initial_inverses.insert(index, initial.inverse);
        }
    }

    /// The arena index of a live node.
    fn index(&self, id: NodeId) -> Result<u32, HierarchyError> {
        match self.slots.get(id.index as usize) {
            Some(slot) if slot.alive && slot.generation == id.generation => Ok(id.index),
            _ => Err(HierarchyError::UnknownNode),
        }
    }

    fn slot(&self, id: NodeId) -> Result<&Slot, HierarchyError> {
        let index = self.index(id)?;
        Ok(&self.slots[index as usize])
    }

    /// The identifier of a live arena index.
    fn id_of(&self, index: u32) -> NodeId {
        NodeId {
            index,
            generation: self.slots[index as usize].generation,
        }
    }

    /// Where a change of the node's local DIT starts to move things: the
    /// node, or the root of the docked hierarchy or branch on whose dock
    /// path it is.
    fn motion_root(&self, mut index: u32) -> u32 {
        if self.flags[index as usize] & DOCK_PATH != 0 {
            while self.flags[index as usize] & DOCK_ROOT == 0 {
                index = self.father[index as usize];
            }
        }
        index
    }

    /// The child of WORLD above (or at) a node other than WORLD.
    fn root_of(&self, mut index: u32) -> u32 {
        while self.father[index as usize] != 0 && self.father[index as usize] != NO_FATHER {
            index = self.father[index as usize];
        }
        index
    }
}

/// The motion of a new JOINT at `q`.
fn joint_motion(kind: JointKind, q: f64, step: u64) -> Motion {
    let history = History::new(q, step);
    match kind {
        JointKind::Rotational => {
            let (sin, cos) = q.sin_cos();
            Motion::Rotational {
                q,
                cos,
                sin,
                history,
            }
        }
        JointKind::Translational => Motion::Translational { q, history },
    }
}
