//! Structure management (ISO 9592 4.4.5): deleting structures and networks,
//! changing identifiers and references.
//!
//! Each function changes the store and returns [`Effects`]: what the actor
//! must do to the sessions' element pointers (see the table in
//! [`super::editing`]) and to the workstations' postings. Which structures
//! are open (and, for `change_structure_identifier`, posted) is asked of
//! the caller, since the store knows neither.
//!
//! Deleting (`delete_structure`, networks, `delete_all_structures`):
//! every `execute_structure` element referring to a deleted structure is
//! removed, and the structure is unposted from every workstation. A
//! deleted structure that is open stays, empty and unreferenced, as if it
//! had been closed, deleted and opened again (NIST PVT 02.01.02.01 and
//! 02.01.02.03). Deleting a structure that does not exist does nothing.
//! `delete_structure_network` with KEEP deletes the root and each structure
//! below it all of whose maximal ancestor paths pass through the root; one
//! that can be reached from another root without passing through it stays
//! as it is (NIST PVT 02.01.02.02 SR 7, 8).
//!
//! Changing identifiers, with original `o` and result `r` (NIST PVT
//! 02.01.03 and the PHIGS reference implementation where the tests are
//! silent):
//!
//! | case | `change_structure_identifier` | `change_structure_references` | `change_structure_identifier_and_references` |
//! |---|---|---|---|
//! | `o = r`, existing | nothing | nothing | nothing |
//! | `o` does not exist | `r` emptied, or created empty | nothing | `r` emptied, or created empty |
//! | `o` exists, `r` does not | `r` created with `o`'s elements | if `o` is executed or posted anywhere, `r` created empty | `r` created with `o`'s elements |
//! | `o` exists, `r` exists | `r`'s elements replaced by `o`'s | | `r`'s elements replaced by `o`'s |
//! | elements executing `o` | unchanged: they now execute an empty `o` | now execute `r` | now execute `r` |
//! | elements executing `r` | unchanged: they execute `o`'s old elements | unchanged | unchanged |
//! | `o` afterwards | exists, empty, if it is open, posted or still executed somewhere; else gone | exists as it was | exists, empty, if it is open; else gone |
//! | postings of `o` | stay with `o` | move to `r` with their priority; where `r` is posted already, `o`'s posting goes and `r` keeps its own | as for references |
//! | postings of `r` | stay with `r` (now showing `o`'s old elements) | stay | stay |
//! | `o` open | element pointer 0 | unchanged | element pointer 0 |
//! | `r` open | element pointer at the last element, as on reopening | unchanged | element pointer at the last element |
//!
//! The store never holds a cycle. A change that would make one is refused
//! with 9006 `CYCLIC_NETWORK` and changes nothing: renaming `o` to `r` when
//! `o` reaches `r` (the renamed elements would execute their own
//! structure), or redirecting references to `r` when `r` reaches a
//! structure that executes `o`. A change that would need more structures
//! than the server allows is refused with 9004 `LIMIT_EXCEEDED`.

use std::collections::BTreeSet;

use phigs_protocol::{ErrorCode, ReferenceFlag};

use super::{Element, Refusal, StructureStore};

/// What a management function did beyond the store, for the actor to
/// carry out on sessions and workstations.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Effects {
    /// Structures that lost elements, with the positions (from 1,
    /// ascending) the elements had, in the order the removals happened.
    pub removed: Vec<(i32, Vec<usize>)>,
    /// Structures emptied in place (an element pointer on them goes to 0).
    pub emptied: Vec<i32>,
    /// Structures given new elements (an element pointer on them goes to
    /// the last element).
    pub replaced: Vec<i32>,
    /// Structures to unpost from every workstation.
    pub unposted: Vec<i32>,
    /// Postings to move, `(from, to)`: on each workstation where `from` is
    /// posted, `to` takes its place and priority, unless `to` is posted
    /// there already, in which case `from` is just unposted.
    pub reposted: Vec<(i32, i32)>,
}

impl StructureStore {
    /// `delete_structure`.
    pub fn delete_structure(&mut self, id: i32, is_open: &dyn Fn(i32) -> bool) -> Effects {
        let mut effects = Effects::default();
        self.delete_one(id, is_open, &mut effects);
        effects
    }

    /// `delete_structure_network` with reference flag `flag`.
    pub fn delete_structure_network(
        &mut self,
        id: i32,
        flag: ReferenceFlag,
        is_open: &dyn Fn(i32) -> bool,
    ) -> Effects {
        let mut effects = Effects::default();
        let network = self.network(id);
        let doomed: Vec<i32> = match flag {
            ReferenceFlag::Delete => network.into_iter().collect(),
            ReferenceFlag::Keep => {
                let kept = self.reached_avoiding(id);
                network
                    .into_iter()
                    .filter(|s| *s == id || !kept.contains(s))
                    .collect()
            }
        };
        for structure in doomed {
            self.delete_one(structure, is_open, &mut effects);
        }
        effects
    }

    /// `delete_all_structures`.
    pub fn delete_all_structures(&mut self, is_open: &dyn Fn(i32) -> bool) -> Effects {
        let mut effects = Effects::default();
        for id in self.ids() {
            self.empty(id);
            if is_open(id) {
                effects.emptied.push(id);
            } else {
                self.structures.remove(&id);
            }
            effects.unposted.push(id);
        }
        self.referrers.clear();
        effects
    }

    /// `change_structure_identifier` from `original` to `result`; `is_open`
    /// and `is_posted` tell which structures are open in a session and
    /// posted to a workstation, `max_structures` is the server's limit.
    pub fn change_structure_identifier(
        &mut self,
        original: i32,
        result: i32,
        is_open: &dyn Fn(i32) -> bool,
        is_posted: &dyn Fn(i32) -> bool,
        max_structures: usize,
    ) -> Result<Effects, Refusal> {
        if let Some(effects) = self.change_from_nothing(original, result, max_structures)? {
            return Ok(effects);
        }
        self.refuse_renaming_into_itself(original, result)?;
        let still_executed = self.referrers(original).any(|p| p != result);
        let original_stays = is_open(original) || is_posted(original) || still_executed;
        if original_stays {
            self.room_for(result, max_structures)?;
        }
        let mut effects = Effects::default();
        self.move_contents(original, result);
        if original_stays {
            effects.emptied.push(original);
        } else {
            self.structures.remove(&original);
        }
        effects.replaced.push(result);
        Ok(effects)
    }

    /// `change_structure_references` from `original` to `result`.
    pub fn change_structure_references(
        &mut self,
        original: i32,
        result: i32,
        is_posted: &dyn Fn(i32) -> bool,
        max_structures: usize,
    ) -> Result<Effects, Refusal> {
        let mut effects = Effects::default();
        if original == result || !self.contains(original) {
            return Ok(effects);
        }
        let parents: Vec<i32> = self.referrers(original).collect();
        if parents.is_empty() && !is_posted(original) {
            return Ok(effects);
        }
        if let Some(parent) = parents.iter().find(|&&p| self.reaches(result, p)) {
            return Err((
                ErrorCode::CYCLIC_NETWORK,
                format!(
                    "structure {parent} executes {original} and is reached from {result}: \
                     executing {result} there instead would make the network cyclic"
                ),
            ));
        }
        self.room_for(result, max_structures)?;
        self.ensure(result);
        self.redirect(original, result);
        effects.reposted.push((original, result));
        Ok(effects)
    }

    /// `change_structure_identifier_and_references` from `original` to
    /// `result`.
    pub fn change_structure_identifier_and_references(
        &mut self,
        original: i32,
        result: i32,
        is_open: &dyn Fn(i32) -> bool,
        max_structures: usize,
    ) -> Result<Effects, Refusal> {
        if let Some(effects) = self.change_from_nothing(original, result, max_structures)? {
            return Ok(effects);
        }
        self.refuse_renaming_into_itself(original, result)?;
        let original_stays = is_open(original);
        if original_stays {
            self.room_for(result, max_structures)?;
        }
        let mut effects = Effects::default();
        self.move_contents(original, result);
        self.redirect(original, result);
        if original_stays {
            effects.emptied.push(original);
        } else {
            self.structures.remove(&original);
        }
        effects.replaced.push(result);
        effects.reposted.push((original, result));
        Ok(effects)
    }

    /// The cases of changing identifiers shared by both renaming functions
    /// where there is nothing to move: `original == result`, or `original`
    /// does not exist. `None` when neither holds.
    fn change_from_nothing(
        &mut self,
        original: i32,
        result: i32,
        max_structures: usize,
    ) -> Result<Option<Effects>, Refusal> {
        if original != result && self.contains(original) {
            return Ok(None);
        }
        let mut effects = Effects::default();
        if original == result && self.contains(original) {
            return Ok(Some(effects));
        }
        if self.contains(result) {
            self.empty(result);
            effects.emptied.push(result);
        } else {
            self.room_for(result, max_structures)?;
            self.ensure(result);
        }
        Ok(Some(effects))
    }

    fn refuse_renaming_into_itself(&self, original: i32, result: i32) -> Result<(), Refusal> {
        if self.reaches(original, result) {
            return Err((
                ErrorCode::CYCLIC_NETWORK,
                format!(
                    "structure {original} reaches {result}: giving {result} the elements of \
                     {original} would make {result} execute itself"
                ),
            ));
        }
        Ok(())
    }

    /// Refuses when `id` would be a new structure beyond the limit.
    fn room_for(&self, id: i32, max_structures: usize) -> Result<(), Refusal> {
        if !self.contains(id) && self.len() >= max_structures {
            return Err((
                ErrorCode::LIMIT_EXCEEDED,
                format!(
                    "the store already holds {} structures, the most allowed (max_structures)",
                    self.len()
                ),
            ));
        }
        Ok(())
    }

    /// Gives `to` (emptied or created) the elements of `from`, leaving
    /// `from` empty.
    fn move_contents(&mut self, from: i32, to: i32) {
        if !self.ensure(to) {
            self.empty(to);
        }
        let Some(source) = self.structures.get_mut(&from) else {
            return;
        };
        let elements = source.elements.take();
        let children = std::mem::take(&mut source.children);
        self.touch(from);
        for (&child, &count) in &children {
            self.unlink_referrer(from, child, count);
        }
        if let Some(target) = self.structures.get_mut(&to) {
            target.elements = elements;
        }
        for (child, count) in children {
            self.link(to, child, count);
        }
    }

    /// Makes every element executing `from` execute `to`.
    fn redirect(&mut self, from: i32, to: i32) {
        let parents: Vec<i32> = self.referrers(from).collect();
        for parent in parents {
            let Some(structure) = self.structures.get_mut(&parent) else {
                continue;
            };
            self.touched.push(parent);
            let mut count = 0;
            for element in structure.elements.iter_mut() {
                if *element == Element::ExecuteStructure(from) {
                    *element = Element::ExecuteStructure(to);
                    count += 1;
                }
            }
            self.unlink(parent, from, count);
            self.link(parent, to, count);
        }
    }

    /// Deletes one structure as `delete_structure` does.
    fn delete_one(&mut self, id: i32, is_open: &dyn Fn(i32) -> bool, effects: &mut Effects) {
        if !self.contains(id) {
            return;
        }
        let parents: Vec<i32> = self.referrers(id).collect();
        for parent in parents {
            let Some(structure) = self.structures.get_mut(&parent) else {
                continue;
            };
            let removed = structure
                .elements
                .remove_where(|e| *e == Element::ExecuteStructure(id));
            self.touched.push(parent);
            self.unlink(parent, id, u32::try_from(removed.len()).unwrap_or(u32::MAX));
            effects
                .removed
                .push((parent, removed.into_iter().map(|i| i + 1).collect()));
        }
        self.empty(id);
        if is_open(id) {
            effects.emptied.push(id);
        } else {
            self.structures.remove(&id);
        }
        effects.unposted.push(id);
    }

    /// The structures reached from a structure that nothing executes, other
    /// than `avoid`, without passing through `avoid`.
    fn reached_avoiding(&self, avoid: i32) -> BTreeSet<i32> {
        let mut reached = BTreeSet::new();
        let mut stack: Vec<i32> = self
            .structures
            .keys()
            .copied()
            .filter(|&id| id != avoid && !self.is_referenced(id))
            .collect();
        while let Some(id) = stack.pop() {
            if id == avoid || !reached.insert(id) {
                continue;
            }
            if let Some(structure) = self.structures.get(&id) {
                stack.extend(structure.children());
            }
        }
        reached
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// Builds a store from `(id, executed structures)` lists.
    fn store(network: &[(i32, &[i32])]) -> StructureStore {
        let mut store = StructureStore::default();
        for &(id, children) in network {
            store.set_contents(id, children.iter().map(|&c| Element::ExecuteStructure(c)));
        }
        store
    }

    /// Every structure with the structures its elements execute, in order.
    fn contents(store: &StructureStore) -> Vec<(i32, Vec<i32>)> {
        store
            .ids()
            .into_iter()
            .map(|id| {
                let executed = store
                    .get(id)
                    .unwrap()
                    .iter()
                    .filter_map(Element::executed_structure)
                    .collect();
                (id, executed)
            })
            .collect()
    }

    fn none(_: i32) -> bool {
        false
    }

    /// NIST PVT 02.01.02.02's network (DELCSS).
    fn nist_delete_network() -> StructureStore {
        store(&[
            (100, &[101, 102]),
            (101, &[103, 103]),
            (102, &[104, 105, 106]),
            (120, &[106]),
            (130, &[106, 107]),
            (140, &[142]),
            (104, &[109, 109]),
            (105, &[110, 114, 108]),
            (106, &[108]),
            (107, &[108, 108, 113]),
            (108, &[111]),
            (111, &[114, 115]),
        ])
    }

    #[test]
    fn deleting_a_structure_removes_its_references_and_unposts_it() {
        let mut s = store(&[(100, &[105, 110]), (105, &[]), (110, &[])]);
        let effects = s.delete_structure(105, &none);
        assert_eq!(contents(&s), vec![(100, vec![110]), (110, vec![])]);
        assert_eq!(effects.removed, vec![(100, vec![1])]);
        assert_eq!(effects.unposted, vec![105]);
        assert!(effects.emptied.is_empty());
        // Deleting what does not exist changes nothing.
        assert_eq!(s.delete_structure(25, &none), Effects::default());
    }

    #[test]
    fn deleting_an_open_structure_empties_it() {
        let mut s = store(&[(100, &[105, 110]), (105, &[]), (110, &[115, 120])]);
        let effects = s.delete_structure(100, &|id| id == 100);
        assert_eq!(
            contents(&s),
            vec![
                (100, vec![]),
                (105, vec![]),
                (110, vec![115, 120]),
                (115, vec![]),
                (120, vec![])
            ]
        );
        assert_eq!(effects.emptied, vec![100]);
        assert_eq!(effects.unposted, vec![100]);
    }

    #[test]
    fn deleting_networks_as_nist_expects() {
        // 02.01.02.02/03: DELETE from 120.
        let mut s = nist_delete_network();
        s.delete_structure_network(120, ReferenceFlag::Delete, &none);
        assert_eq!(
            contents(&s),
            vec![
                (100, vec![101, 102]),
                (101, vec![103, 103]),
                (102, vec![104, 105]),
                (103, vec![]),
                (104, vec![109, 109]),
                (105, vec![110]),
                (107, vec![113]),
                (109, vec![]),
                (110, vec![]),
                (113, vec![]),
                (130, vec![107]),
                (140, vec![142]),
                (142, vec![]),
            ]
        );
        // 02.01.02.02/06: DELETE from 106 with 108 open.
        let mut s = nist_delete_network();
        let effects = s.delete_structure_network(106, ReferenceFlag::Delete, &|id| id == 108);
        assert!(s.get(108).unwrap().is_empty());
        assert!(!s.is_referenced(108));
        assert!(s.get(120).unwrap().is_empty());
        assert!(!s.contains(106) && !s.contains(111) && !s.contains(114));
        assert_eq!(effects.emptied, vec![108]);
        assert_eq!(effects.unposted, vec![106, 108, 111, 114, 115]);
        // 02.01.02.02/09: KEEP from 100.
        let mut s = nist_delete_network();
        s.delete_structure_network(100, ReferenceFlag::Keep, &none);
        assert_eq!(
            contents(&s),
            vec![
                (106, vec![108]),
                (107, vec![108, 108, 113]),
                (108, vec![111]),
                (111, vec![114, 115]),
                (113, vec![]),
                (114, vec![]),
                (115, vec![]),
                (120, vec![106]),
                (130, vec![106, 107]),
                (140, vec![142]),
                (142, vec![]),
            ]
        );
        // 02.01.02.02/10: KEEP from 102, open: 102 stays empty, 100 loses
        // its reference, 104, 105, 109 and 110 go.
        let mut s = nist_delete_network();
        let effects = s.delete_structure_network(102, ReferenceFlag::Keep, &|id| id == 102);
        assert_eq!(contents(&s)[0], (100, vec![101]));
        assert!(s.get(102).unwrap().is_empty());
        for gone in [104, 105, 109, 110] {
            assert!(!s.contains(gone), "{gone}");
        }
        for kept in [106, 108, 111, 114, 115] {
            assert!(s.contains(kept), "{kept}");
        }
        assert_eq!(effects.removed, vec![(100, vec![2])]);
        assert_eq!(effects.emptied, vec![102]);
    }

    #[test]
    fn deleting_everything_keeps_only_open_structures_empty() {
        let mut s = nist_delete_network();
        let effects = s.delete_all_structures(&|id| id == 106);
        assert_eq!(contents(&s), vec![(106, vec![])]);
        assert_eq!(effects.emptied, vec![106]);
        assert_eq!(effects.unposted.len(), 19);
        assert!(s.referrers.is_empty());
    }

    /// The state after a change: contents, and which of `o`, `r` exist.
    fn after(s: &StructureStore) -> Vec<(i32, Vec<i32>)> {
        contents(s)
    }

    #[test]
    fn change_structure_identifier_cases() {
        // Each case: (network before, o, r, open, posted) ->
        // (network after, emptied, replaced). Structure 9 is a marker
        // child so that contents can be told apart.
        type Case = (
            &'static [(i32, &'static [i32])],
            i32,
            i32,
            Option<i32>,
            Option<i32>,
            &'static [(i32, &'static [i32])],
            &'static [i32],
            &'static [i32],
        );
        let cases: [Case; 10] = [
            // o and r do not exist: r created empty.
            (
                &[(9, &[])],
                1,
                2,
                None,
                None,
                &[(2, &[]), (9, &[])],
                &[],
                &[],
            ),
            // o does not exist, r does: r emptied, its references stay.
            (
                &[(2, &[9]), (5, &[2]), (9, &[])],
                1,
                2,
                None,
                None,
                &[(2, &[]), (5, &[2]), (9, &[])],
                &[2],
                &[],
            ),
            // o == r, existing: nothing.
            (
                &[(1, &[9]), (9, &[])],
                1,
                1,
                None,
                None,
                &[(1, &[9]), (9, &[])],
                &[],
                &[],
            ),
            // o == r, not existing: created empty.
            (
                &[(9, &[])],
                1,
                1,
                None,
                None,
                &[(1, &[]), (9, &[])],
                &[],
                &[],
            ),
            // o closed, unreferenced, unposted; r new: o gone.
            (
                &[(1, &[9]), (9, &[])],
                1,
                2,
                None,
                None,
                &[(2, &[9]), (9, &[])],
                &[],
                &[2],
            ),
            // r exists and is referenced: it gets o's elements, keeps its
            // referrers.
            (
                &[(1, &[9]), (2, &[]), (5, &[2]), (9, &[])],
                1,
                2,
                None,
                None,
                &[(2, &[9]), (5, &[2]), (9, &[])],
                &[],
                &[2],
            ),
            // o referenced: stays, empty, still referenced.
            (
                &[(1, &[9]), (5, &[1]), (9, &[])],
                1,
                2,
                None,
                None,
                &[(1, &[]), (2, &[9]), (5, &[1]), (9, &[])],
                &[1],
                &[2],
            ),
            // o posted: stays, empty.
            (
                &[(1, &[9]), (9, &[])],
                1,
                2,
                None,
                Some(1),
                &[(1, &[]), (2, &[9]), (9, &[])],
                &[1],
                &[2],
            ),
            // o open: stays, empty.
            (
                &[(1, &[9]), (9, &[])],
                1,
                2,
                Some(1),
                None,
                &[(1, &[]), (2, &[9]), (9, &[])],
                &[1],
                &[2],
            ),
            // o referenced only by r: once r's elements are replaced nobody
            // executes o, so it goes.
            (
                &[(1, &[9]), (2, &[1]), (9, &[])],
                1,
                2,
                None,
                None,
                &[(2, &[9]), (9, &[])],
                &[],
                &[2],
            ),
        ];
        for (i, (before, o, r, open, posted, expected, emptied, replaced)) in
            cases.into_iter().enumerate()
        {
            let mut s = store(before);
            let effects = s
                .change_structure_identifier(
                    o,
                    r,
                    &|id| Some(id) == open,
                    &|id| Some(id) == posted,
                    100,
                )
                .unwrap();
            let expected: Vec<(i32, Vec<i32>)> =
                expected.iter().map(|(id, c)| (*id, c.to_vec())).collect();
            assert_eq!(after(&s), expected, "case {i}");
            assert_eq!(effects.emptied, emptied, "case {i}");
            assert_eq!(effects.replaced, replaced, "case {i}");
            assert!(effects.reposted.is_empty(), "case {i}");
        }
    }

    #[test]
    fn change_structure_references_cases() {
        // (network before, o, r, posted) -> (network after, reposted)
        type Case = (
            &'static [(i32, &'static [i32])],
            i32,
            i32,
            Option<i32>,
            &'static [(i32, &'static [i32])],
            bool,
        );
        let cases: [Case; 6] = [
            // o does not exist: nothing, r not created.
            (&[(9, &[])], 1, 2, None, &[(9, &[])], false),
            // o exists, unreferenced, unposted: nothing.
            (
                &[(1, &[]), (2, &[])],
                1,
                2,
                None,
                &[(1, &[]), (2, &[])],
                false,
            ),
            // o == r: nothing.
            (
                &[(1, &[]), (5, &[1])],
                1,
                1,
                None,
                &[(1, &[]), (5, &[1])],
                false,
            ),
            // referenced o, new r: r created, references follow, o stays.
            (
                &[(1, &[]), (5, &[1, 9, 1]), (9, &[])],
                1,
                2,
                None,
                &[(1, &[]), (2, &[]), (5, &[2, 9, 2]), (9, &[])],
                true,
            ),
            // r referenced already: its references stay.
            (
                &[(1, &[]), (2, &[]), (5, &[1]), (6, &[2])],
                1,
                2,
                None,
                &[(1, &[]), (2, &[]), (5, &[2]), (6, &[2])],
                true,
            ),
            // o posted and unreferenced: r created for the posting.
            (&[(1, &[])], 1, 2, Some(1), &[(1, &[]), (2, &[])], true),
        ];
        for (i, (before, o, r, posted, expected, reposted)) in cases.into_iter().enumerate() {
            let mut s = store(before);
            let effects = s
                .change_structure_references(o, r, &|id| Some(id) == posted, 100)
                .unwrap();
            let expected: Vec<(i32, Vec<i32>)> =
                expected.iter().map(|(id, c)| (*id, c.to_vec())).collect();
            assert_eq!(after(&s), expected, "case {i}");
            assert_eq!(!effects.reposted.is_empty(), reposted, "case {i}");
            if reposted {
                assert_eq!(effects.reposted, vec![(o, r)], "case {i}");
            }
        }
    }

    #[test]
    fn change_structure_identifier_and_references_cases() {
        // (network before, o, r, open) -> (network after, emptied, replaced)
        type Case = (
            &'static [(i32, &'static [i32])],
            i32,
            i32,
            Option<i32>,
            &'static [(i32, &'static [i32])],
            &'static [i32],
            &'static [i32],
        );
        let cases: [Case; 5] = [
            // o does not exist, r does: r emptied.
            (
                &[(2, &[9]), (9, &[])],
                1,
                2,
                None,
                &[(2, &[]), (9, &[])],
                &[2],
                &[],
            ),
            // o referenced, r new: o gone, references and elements move.
            (
                &[(1, &[9]), (5, &[1]), (9, &[])],
                1,
                2,
                None,
                &[(2, &[9]), (5, &[2]), (9, &[])],
                &[],
                &[2],
            ),
            // r exists with referrers of its own: they stay, r gets o's
            // elements.
            (
                &[(1, &[9]), (2, &[]), (5, &[1]), (6, &[2]), (9, &[])],
                1,
                2,
                None,
                &[(2, &[9]), (5, &[2]), (6, &[2]), (9, &[])],
                &[],
                &[2],
            ),
            // o open: stays, empty, unreferenced.
            (
                &[(1, &[9]), (5, &[1]), (9, &[])],
                1,
                2,
                Some(1),
                &[(1, &[]), (2, &[9]), (5, &[2]), (9, &[])],
                &[1],
                &[2],
            ),
            // o == r existing: nothing.
            (
                &[(1, &[9]), (9, &[])],
                1,
                1,
                None,
                &[(1, &[9]), (9, &[])],
                &[],
                &[],
            ),
        ];
        for (i, (before, o, r, open, expected, emptied, replaced)) in cases.into_iter().enumerate()
        {
            let mut s = store(before);
            let effects = s
                .change_structure_identifier_and_references(o, r, &|id| Some(id) == open, 100)
                .unwrap();
            let expected: Vec<(i32, Vec<i32>)> =
                expected.iter().map(|(id, c)| (*id, c.to_vec())).collect();
            assert_eq!(after(&s), expected, "case {i}");
            assert_eq!(effects.emptied, emptied, "case {i}");
            assert_eq!(effects.replaced, replaced, "case {i}");
        }
    }

    #[test]
    fn changes_that_would_make_a_cycle_are_refused_unchanged() {
        let network: &[(i32, &[i32])] = &[(1, &[2]), (2, &[3]), (3, &[]), (4, &[1])];
        let mut s = store(network);
        let before = contents(&s);
        let code = |r: Result<Effects, Refusal>| r.unwrap_err().0;
        assert_eq!(
            code(s.change_structure_identifier(1, 3, &none, &none, 100)),
            ErrorCode::CYCLIC_NETWORK
        );
        assert_eq!(
            code(s.change_structure_identifier_and_references(1, 2, &none, 100)),
            ErrorCode::CYCLIC_NETWORK
        );
        // 4 executes 1: redirecting 1's references to 4 makes 4 execute
        // itself.
        assert_eq!(
            code(s.change_structure_references(1, 4, &none, 100)),
            ErrorCode::CYCLIC_NETWORK
        );
        // 2 executes 3; redirecting 3's references to 1 makes 2 execute 1,
        // which executes 2.
        assert_eq!(
            code(s.change_structure_references(3, 1, &none, 100)),
            ErrorCode::CYCLIC_NETWORK
        );
        assert_eq!(contents(&s), before);
        assert_eq!(
            code(s.change_structure_identifier(3, 7, &|_| true, &none, 4)),
            ErrorCode::LIMIT_EXCEEDED
        );
    }
}
