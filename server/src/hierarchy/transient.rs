//! Transient transformations (section 4.4.2.6): a JOINT, FREE or CAMERA
//! may hold a transient variable value beside its current one; every node
//! it influences (its subtree, or the whole docked hierarchy when it is on
//! a dock path) then has a transient global DIT. Nodes it does not
//! influence have their current global DIT as transient one, so a
//! workstation can draw the current state and the transient one together.
//! Validating makes the transient value current (memorised like any set);
//! discarding drops it.
//!
//! The transient globals are recomputed, for the influenced subtrees only,
//! at the first transient read after any change.

use std::collections::HashMap;

use glam::DMat4;

use super::dit::AffineDit;
use super::update::{compose, Value};
use super::{Dit, Hierarchy, HierarchyError, NodeId, DOCK_PATH, GLOBAL_RIGID};

/// A transient variable value (an argument, never stored as such).
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TransientValue {
    /// A JOINT's DOF (within its limits).
    Dof(f64),
    /// The variable DIT of a FREE or CAMERA node.
    Variable(Dit),
}

/// The transient values and the transient globals they imply.
#[derive(Clone, Debug, Default)]
pub(crate) struct TransientState {
    values: HashMap<u32, Value>,
    globals: HashMap<u32, (AffineDit, bool)>,
    /// The globals need recomputing.
    pub(crate) stale: bool,
}

impl TransientState {
    /// Forgets a deleted node.
    pub(crate) fn forget(&mut self, index: u32) {
        self.values.remove(&index);
        self.stale = true;
    }
}

impl Hierarchy {
    /// Gives a JOINT (`Dof`) or a FREE or CAMERA node (`Variable`) a
    /// transient value, checked as [`Hierarchy::set_dof`] and
    /// [`Hierarchy::set_free`] check current ones; it replaces the node's
    /// previous transient value.
    pub fn transient_set(
        &mut self,
        node: NodeId,
        value: TransientValue,
    ) -> Result<(), HierarchyError> {
        let value = match value {
            TransientValue::Dof(q) => {
                self.checked_dof(node, q).map_err(|e| match e {
                    HierarchyError::NotAJoint if self.free(node).is_ok() => {
                        HierarchyError::TransientMismatch
                    }
                    e => e,
                })?;
                Value::Dof(q)
            }
            TransientValue::Variable(dit) => {
                let (_, variable, rigid) = self.checked_free(node, &dit).map_err(|e| match e {
                    HierarchyError::NotFree if self.dof(node).is_ok() => {
                        HierarchyError::TransientMismatch
                    }
                    e => e,
                })?;
                Value::Variable(variable, rigid)
            }
        };
        self.transient.values.insert(node.index, value);
        self.transient.stale = true;
        Ok(())
    }

    /// Makes the node's transient value its current value.
    pub fn transient_validate(&mut self, node: NodeId) -> Result<(), HierarchyError> {
        let index = self.index(node)?;
        let value = self
            .transient
            .values
            .remove(&index)
            .ok_or(HierarchyError::NotTransient)?;
        match value {
            Value::Dof(q) => self.write_dof(index, q),
            Value::Variable(variable, rigid) => self.write_free(index, variable, rigid),
        }
        self.transient.stale = true;
        Ok(())
    }

    /// Drops the node's transient value.
    pub fn transient_discard(&mut self, node: NodeId) -> Result<(), HierarchyError> {
        let index = self.index(node)?;
        self.transient
            .values
            .remove(&index)
            .ok_or(HierarchyError::NotTransient)?;
        self.transient.stale = true;
        Ok(())
    }

    /// The transient value the node holds, if any.
    pub fn transient_value(&self, node: NodeId) -> Result<Option<TransientValue>, HierarchyError> {
        let index = self.index(node)?;
        Ok(self.transient.values.get(&index).map(|value| match *value {
            Value::Dof(q) => TransientValue::Dof(q),
            Value::Variable(variable, _) => TransientValue::Variable(variable.to_dit()),
        }))
    }

    /// The nodes holding a transient value.
    pub fn transient_nodes(&self) -> Vec<NodeId> {
        let mut nodes: Vec<NodeId> = self
            .transient
            .values
            .keys()
            .map(|&index| self.id_of(index))
            .collect();
        nodes.sort_unstable();
        nodes
    }

    /// Whether a transient value influences the node (whether its transient
    /// global DIT may differ from its current one).
    pub fn transient_influenced(&mut self, id: NodeId) -> Result<bool, HierarchyError> {
        let index = self.index(id)?;
        self.refresh_transient();
        Ok(self.transient.globals.contains_key(&index))
    }

    /// The node's transient global DIT (its current one when no transient
    /// value influences it).
    pub fn transient_global(&mut self, id: NodeId) -> Result<Dit, HierarchyError> {
        let index = self.index(id)?;
        self.refresh_transient();
        Ok(self.transient_or_current(index).0.to_dit())
    }

    /// The node's transient `world_from_node`.
    pub fn transient_world_from_node(&mut self, id: NodeId) -> Result<DMat4, HierarchyError> {
        Ok(self.transient_global(id)?.direct)
    }

    fn transient_or_current(&self, index: u32) -> (AffineDit, bool) {
        match self.transient.globals.get(&index) {
            Some(&global) => global,
            None => (
                self.global[index as usize],
                self.flags[index as usize] & GLOBAL_RIGID != 0,
            ),
        }
    }

    /// Recomputes the transient globals of the influenced subtrees if
    /// anything changed since they were computed.
    fn refresh_transient(&mut self) {
        self.update();
        if !self.transient.stale {
            return;
        }
        self.transient.globals.clear();
        let mut starts: Vec<u32> = self
            .transient
            .values
            .keys()
            .map(|&index| self.motion_root(index))
            .collect();
        starts.sort_unstable_by_key(|&index| self.depth[index as usize]);
        let mut stack = Vec::new();
        for start in starts {
            if self.transient.globals.contains_key(&start) {
                continue;
            }
            stack.push(start);
            while let Some(index) = stack.pop() {
                let global = self.transient_global_of(index);
                self.transient.globals.insert(index, global);
                stack.extend(self.slots[index as usize].children.iter().map(|c| c.index));
            }
        }
        self.transient.stale = false;
    }

    /// The transient global of a node whose father's is known.
    fn transient_global_of(&self, index: u32) -> (AffineDit, bool) {
        let local = |n: u32| self.local(n, self.transient.values.get(&n).copied());
        let global_of = |n: u32| self.transient_or_current(n);
        if self.flags[index as usize] & DOCK_PATH != 0 {
            return self.docked_global(index, &global_of, &local);
        }
        let (father, father_rigid) = global_of(self.father[index as usize]);
        let (local_dit, local_rigid) = local(index);
        compose(&father, father_rigid, local_dit.direct, local_rigid, || {
            local_dit.inverse
        })
    }
}
