//! The central structure store (CSS): structures and their elements.
//!
//! The store knows nothing of sessions: the element pointer and edit mode
//! live in each session's state list ([`crate::actor`]), and every editing
//! method here takes the position to edit at. Methods either apply fully or
//! return an error and change nothing.
//!
//! - [`Structure`] holds its elements in a [`ChunkedVec`], so inserting,
//!   replacing and deleting at any position costs O(log n), not O(n).
//! - The store keeps the structure network as an index in both directions
//!   (the structures each structure executes, and the structures executing
//!   it, with counts), so cycle checks, deletion and ancestor inquiries walk
//!   the network without scanning elements.
//! - [`editing`] holds where each editing function leaves the element
//!   pointer (as pure functions, with the table of rules), [`management`]
//!   deleting and renaming structures, [`inquiry`] element search and
//!   structure paths, [`spatial`] incremental spatial search, and
//!   [`Element::validated`] the argument checks of every element.

pub mod archive;
pub mod editing;
mod element;
pub mod inquiry;
pub mod management;
pub mod paths;
pub mod plus;
mod sequence;
pub mod spatial;
mod validate;

use std::collections::{BTreeMap, BTreeSet, HashMap};

use phigs_protocol::ErrorCode;

pub(crate) use element::mat4;
pub use element::{AnnotationText, Boundaries, CellArray, Element, TextString};
pub use sequence::{ChunkedVec, Iter, CHUNK_CAPACITY};

/// Why the store refused an operation: the PHIGS error number and a message
/// for people.
pub type Refusal = (ErrorCode, String);

/// A structure: an ordered list of elements, positions numbered from 1.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Structure {
    elements: ChunkedVec<Element>,
    /// The structures this one executes, with how many of its elements
    /// execute each.
    children: BTreeMap<i32, u32>,
}

impl Structure {
    /// The number of elements.
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// Whether the structure has no elements.
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// The element at `position` (from 1; 0 and positions past the end have
    /// none).
    pub fn get(&self, position: usize) -> Option<&Element> {
        position
            .checked_sub(1)
            .and_then(|index| self.elements.get(index))
    }

    /// The elements in order.
    pub fn iter(&self) -> Iter<'_, Element> {
        self.elements.iter()
    }

    /// The elements at positions `first..=last` (from 1, clamped), in order;
    /// the iterator runs both ways.
    pub fn range(&self, first: usize, last: usize) -> Iter<'_, Element> {
        self.elements
            .iter_range(first.saturating_sub(1), last.min(self.len()))
    }

    /// The structures this one executes, ascending, each once.
    pub fn children(&self) -> impl Iterator<Item = i32> + '_ {
        self.children.keys().copied()
    }

    /// Whether the structure has an element executing `child`.
    pub fn executes(&self, child: i32) -> bool {
        self.children.contains_key(&child)
    }
}

/// All structures of the server, by identifier.
#[derive(Clone, Debug, Default)]
pub struct StructureStore {
    structures: HashMap<i32, Structure>,
    /// For each executed structure, the structures executing it, with how
    /// many of their elements do.
    referrers: HashMap<i32, BTreeMap<i32, u32>>,
    /// The structures created, changed or deleted since the last
    /// [`StructureStore::take_touched`], possibly repeated.
    touched: Vec<i32>,
}

impl StructureStore {
    /// The structure `id`, if it exists.
    pub fn get(&self, id: i32) -> Option<&Structure> {
        self.structures.get(&id)
    }

    /// Whether structure `id` exists.
    pub fn contains(&self, id: i32) -> bool {
        self.structures.contains_key(&id)
    }

    /// The number of structures.
    pub fn len(&self) -> usize {
        self.structures.len()
    }

    /// Whether the store has no structures.
    pub fn is_empty(&self) -> bool {
        self.structures.is_empty()
    }

    /// Every structure identifier, ascending.
    pub fn ids(&self) -> Vec<i32> {
        let mut ids: Vec<i32> = self.structures.keys().copied().collect();
        ids.sort_unstable();
        ids
    }

    /// The structures that execute `id`, ascending, each once.
    pub fn referrers(&self, id: i32) -> impl Iterator<Item = i32> + '_ {
        self.referrers
            .get(&id)
            .into_iter()
            .flat_map(|parents| parents.keys().copied())
    }

    /// Whether any structure executes `id`.
    pub fn is_referenced(&self, id: i32) -> bool {
        self.referrers.get(&id).is_some_and(|p| !p.is_empty())
    }

    /// Creates structure `id` empty if it does not exist yet; returns whether
    /// it was created.
    pub fn ensure(&mut self, id: i32) -> bool {
        if self.structures.contains_key(&id) {
            return false;
        }
        self.structures.insert(id, Structure::default());
        self.touch(id);
        true
    }

    /// The structures created, changed or deleted since the last call,
    /// ascending, each once; a structure that no longer exists was deleted.
    pub fn take_touched(&mut self) -> Vec<i32> {
        let mut touched = std::mem::take(&mut self.touched);
        touched.sort_unstable();
        touched.dedup();
        touched
    }

    fn touch(&mut self, id: i32) {
        if self.touched.last() != Some(&id) {
            self.touched.push(id);
        }
    }

    /// Inserts `element` after position `after` (0 inserts first; clamped)
    /// of structure `id`. Returns the position of the new element, or `None`
    /// (and no change) when the structure does not exist. An executed
    /// structure must exist already (see [`StructureStore::ensure`]).
    pub fn insert_after(&mut self, id: i32, after: usize, element: Element) -> Option<usize> {
        let structure = self.structures.get_mut(&id)?;
        let at = after.min(structure.len());
        let child = element.executed_structure();
        structure.elements.insert(at, element);
        self.touch(id);
        if let Some(child) = child {
            self.link(id, child, 1);
        }
        Some(at + 1)
    }

    /// Inserts `elements` after position `after` (clamped) of structure
    /// `id`; returns the position of the last one inserted (`after` when
    /// there are none), or `None` when the structure does not exist.
    pub fn insert_many_after(
        &mut self,
        id: i32,
        after: usize,
        elements: Vec<Element>,
    ) -> Option<usize> {
        let structure = self.structures.get_mut(&id)?;
        let at = after.min(structure.len());
        let count = elements.len();
        let children: Vec<i32> = elements
            .iter()
            .filter_map(Element::executed_structure)
            .collect();
        structure.elements.insert_many(at, elements);
        self.touch(id);
        for child in children {
            self.link(id, child, 1);
        }
        Some(at + count)
    }

    /// Replaces the element at `position` (from 1) of structure `id` and
    /// returns the old one; `None` (and no change) when there is no element
    /// there.
    pub fn replace_at(&mut self, id: i32, position: usize, element: Element) -> Option<Element> {
        let structure = self.structures.get_mut(&id)?;
        let index = position.checked_sub(1)?;
        let child = element.executed_structure();
        let old = structure.elements.replace(index, element).ok()?;
        self.touch(id);
        if let Some(child) = old.executed_structure() {
            self.unlink(id, child, 1);
        }
        if let Some(child) = child {
            self.link(id, child, 1);
        }
        Some(old)
    }

    /// Deletes the elements at positions `first..=last` (from 1, clamped) of
    /// structure `id`; returns how many were deleted.
    pub fn delete_range(&mut self, id: i32, first: usize, last: usize) -> usize {
        let Some(structure) = self.structures.get_mut(&id) else {
            return 0;
        };
        let removed = structure
            .elements
            .remove_range(first.max(1) - 1, last.min(structure.len()));
        if !removed.is_empty() {
            self.touch(id);
        }
        for child in removed.iter().filter_map(Element::executed_structure) {
            self.unlink(id, child, 1);
        }
        removed.len()
    }

    /// Deletes every element of structure `id`; returns whether it exists.
    pub fn empty(&mut self, id: i32) -> bool {
        let Some(structure) = self.structures.get_mut(&id) else {
            return false;
        };
        structure.elements.clear();
        let children = std::mem::take(&mut structure.children);
        self.touch(id);
        for (child, count) in children {
            self.unlink_referrer(id, child, count);
        }
        true
    }

    /// Makes `elements` the whole content of structure `id`, creating it if
    /// needed. Structures they execute are created empty where missing.
    /// Nothing checks for cycles: see [`StructureStore::reaches`].
    pub fn set_contents(&mut self, id: i32, elements: impl IntoIterator<Item = Element>) {
        self.ensure(id);
        self.empty(id);
        let elements: Vec<Element> = elements.into_iter().collect();
        for child in elements.iter().filter_map(Element::executed_structure) {
            self.ensure(child);
        }
        self.insert_many_after(id, 0, elements);
    }

    /// Whether `target` can be reached from `from` through
    /// `execute_structure` elements (a structure reaches itself).
    pub fn reaches(&self, from: i32, target: i32) -> bool {
        let mut stack = vec![from];
        let mut seen = BTreeSet::new();
        while let Some(id) = stack.pop() {
            if id == target {
                return true;
            }
            if !seen.insert(id) {
                continue;
            }
            if let Some(s) = self.structures.get(&id) {
                stack.extend(s.children());
            }
        }
        false
    }

    /// Structure `id` and every structure it reaches, ascending; empty when
    /// `id` does not exist.
    pub fn network(&self, id: i32) -> BTreeSet<i32> {
        let mut network = BTreeSet::new();
        if !self.contains(id) {
            return network;
        }
        let mut stack = vec![id];
        while let Some(next) = stack.pop() {
            if network.insert(next) {
                if let Some(s) = self.structures.get(&next) {
                    stack.extend(s.children());
                }
            }
        }
        network
    }

    fn link(&mut self, parent: i32, child: i32, count: u32) {
        if let Some(structure) = self.structures.get_mut(&parent) {
            *structure.children.entry(child).or_default() += count;
        }
        *self
            .referrers
            .entry(child)
            .or_default()
            .entry(parent)
            .or_default() += count;
    }

    fn unlink(&mut self, parent: i32, child: i32, count: u32) {
        if let Some(structure) = self.structures.get_mut(&parent) {
            decrement(&mut structure.children, child, count);
        }
        self.unlink_referrer(parent, child, count);
    }

    fn unlink_referrer(&mut self, parent: i32, child: i32, count: u32) {
        if let Some(parents) = self.referrers.get_mut(&child) {
            decrement(parents, parent, count);
            if parents.is_empty() {
                self.referrers.remove(&child);
            }
        }
    }
}

fn decrement(counts: &mut BTreeMap<i32, u32>, key: i32, by: u32) {
    if let Some(count) = counts.get_mut(&key) {
        *count = count.saturating_sub(by);
        if *count == 0 {
            counts.remove(&key);
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn kinds(store: &StructureStore, id: i32) -> Vec<Element> {
        store.get(id).unwrap().iter().cloned().collect()
    }

    #[test]
    fn insert_after_positions_elements() {
        let mut store = StructureStore::default();
        assert!(store.ensure(1));
        assert!(!store.ensure(1));
        assert_eq!(store.insert_after(1, 0, Element::MarkerType(1)), Some(1));
        assert_eq!(store.insert_after(1, 1, Element::MarkerType(2)), Some(2));
        assert_eq!(store.insert_after(1, 0, Element::MarkerType(3)), Some(1));
        assert_eq!(
            kinds(&store, 1),
            vec![
                Element::MarkerType(3),
                Element::MarkerType(1),
                Element::MarkerType(2)
            ]
        );
        assert_eq!(store.insert_after(2, 0, Element::MarkerType(1)), None);
    }

    #[test]
    fn reaches_follows_execute_elements() {
        let mut store = StructureStore::default();
        store.ensure(1);
        store.ensure(2);
        store.ensure(3);
        store.insert_after(1, 0, Element::ExecuteStructure(2));
        store.insert_after(2, 0, Element::ExecuteStructure(3));
        assert!(store.reaches(1, 3));
        assert!(store.reaches(3, 3));
        assert!(!store.reaches(3, 1));
        assert_eq!(store.network(1), BTreeSet::from([1, 2, 3]));
    }

    #[test]
    fn the_network_index_follows_every_edit() {
        let mut store = StructureStore::default();
        for id in 1..=3 {
            store.ensure(id);
        }
        store.insert_after(1, 0, Element::ExecuteStructure(2));
        store.insert_after(1, 1, Element::ExecuteStructure(2));
        store.insert_after(1, 2, Element::ExecuteStructure(3));
        assert_eq!(store.referrers(2).collect::<Vec<_>>(), vec![1]);
        assert_eq!(store.referrers[&2][&1], 2);
        // Replacing one of the two executes of 2 keeps 1 a referrer of 2.
        store.replace_at(1, 1, Element::Label(7));
        assert_eq!(store.referrers[&2][&1], 1);
        store.delete_range(1, 2, 2);
        assert!(!store.is_referenced(2));
        assert!(store.get(1).unwrap().executes(3));
        store.empty(1);
        assert!(!store.is_referenced(3));
        assert!(store.referrers.is_empty());
        assert!(store.get(1).unwrap().children.is_empty());
    }

    #[test]
    fn set_contents_creates_missing_children() {
        let mut store = StructureStore::default();
        store.set_contents(5, vec![Element::ExecuteStructure(6), Element::Label(1)]);
        assert!(store.contains(6));
        assert_eq!(store.referrers(6).collect::<Vec<_>>(), vec![5]);
        store.set_contents(5, vec![Element::Label(2)]);
        assert!(!store.is_referenced(6));
        assert_eq!(kinds(&store, 5), vec![Element::Label(2)]);
    }

    #[test]
    fn positions_count_from_one() {
        let mut store = StructureStore::default();
        store.set_contents(1, (1..=5).map(Element::Label));
        let structure = store.get(1).unwrap();
        assert_eq!(structure.get(0), None);
        assert_eq!(structure.get(1), Some(&Element::Label(1)));
        assert_eq!(structure.get(6), None);
        let middle: Vec<_> = structure.range(2, 4).cloned().collect();
        assert_eq!(
            middle,
            vec![Element::Label(2), Element::Label(3), Element::Label(4)]
        );
    }
}
