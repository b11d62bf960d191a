//! Structures and their elements: opening, editing, management and
//! structure inquiries (ISO 9592 4.4.4 to 4.4.6).
//!
//! The store ([`crate::css`]) does the work and keeps the rules (where the
//! element pointer goes: [`crate::css::editing`]; deleting and renaming:
//! [`crate::css::management`]; searches: [`crate::css::inquiry`] and
//! [`crate::css::spatial`]). This module checks the PHIGS operating state
//! (an open structure where the function needs one, error 5), the server's
//! limits, and carries the effects of a change over to the sessions'
//! element pointers and the workstations' postings. Any session's open
//! structure may be changed by another session's management function: its
//! element pointer follows the rules of [`crate::css::editing`].

use std::collections::BTreeMap;

use phigs_protocol::{codec, ElementKind, ErrorCode, Operation, Reply, StructureStatus};

use super::apply::{no_open_structure, structure_missing, Failure, Outcome};
use super::{Actor, SessionId};
use crate::css::editing::{self, Placement};
use crate::css::management::Effects;
use crate::css::spatial::SpatialSearch;
use crate::css::Element;
use crate::workstation::Workstation;

impl Actor {
    /// Applies a structure operation (routed here by [`Actor::apply`]).
    pub(super) fn apply_structure(
        &mut self,
        session: SessionId,
        op: Operation,
    ) -> Result<Outcome, Failure> {
        if op.element_kind().is_some() {
            return self.element(session, &op);
        }
        match op {
            Operation::OpenStructure { id } => self.open_structure(session, id),
            Operation::CloseStructure => {
                let state = self.session_state(session);
                let id = state.open_structure.take().ok_or_else(no_open_structure)?;
                self.open_structures.remove(&id);
                Ok(Outcome::Done)
            }
            Operation::SetEditMode { mode } => {
                self.session_state(session).edit_mode = mode;
                Ok(Outcome::Done)
            }
            Operation::SetElementPointer { position } => {
                let (_, len) = self.open(session)?;
                self.session_state(session).element_pointer = editing::set_pointer(position, len);
                Ok(Outcome::Done)
            }
            Operation::OffsetElementPointer { offset } => {
                let (_, len) = self.open(session)?;
                let state = self.session_state(session);
                state.element_pointer = editing::offset_pointer(state.element_pointer, offset, len);
                Ok(Outcome::Done)
            }
            Operation::SetElementPointerAtLabel { label } => {
                let (open, _) = self.open(session)?;
                let pointer = self.pointer(session);
                let found = self
                    .structure(open)?
                    .find_label(pointer, label)
                    .ok_or_else(|| {
                        (
                            ErrorCode::NO_LABEL,
                            format!(
                                "no label {label} follows element {pointer} of structure {open}"
                            ),
                        )
                    })?;
                self.session_state(session).element_pointer = found;
                Ok(Outcome::Done)
            }
            Operation::DeleteElement => {
                let (open, _) = self.open(session)?;
                let pointer = self.pointer(session);
                if pointer > 0 {
                    self.store.delete_range(open, pointer, pointer);
                    self.session_state(session).element_pointer = pointer - 1;
                }
                Ok(Outcome::Done)
            }
            Operation::DeleteElementRange { first, last } => {
                let (open, len) = self.open(session)?;
                let (range, pointer) = editing::delete_range(first, last, len);
                if let Some((low, high)) = range {
                    self.store.delete_range(open, low, high);
                }
                self.session_state(session).element_pointer = pointer;
                Ok(Outcome::Done)
            }
            Operation::DeleteElementsBetweenLabels { first, second } => {
                self.delete_between_labels(session, first, second)
            }
            Operation::CopyAllElementsFromStructure { id } => self.copy_all_elements(session, id),
            Operation::EmptyStructure { id } => {
                self.room_for_structure(id)?;
                if !self.store.ensure(id) {
                    self.store.empty(id);
                }
                self.carry_out(Effects {
                    emptied: vec![id],
                    ..Effects::default()
                });
                Ok(Outcome::Done)
            }
            Operation::DeleteStructure { id } => {
                let open = &self.open_structures;
                let effects = self.store.delete_structure(id, &|s| open.contains_key(&s));
                self.carry_out(effects);
                Ok(Outcome::Done)
            }
            Operation::DeleteStructureNetwork { id, references } => {
                let open = &self.open_structures;
                let effects = self
                    .store
                    .delete_structure_network(id, references, &|s| open.contains_key(&s));
                self.carry_out(effects);
                Ok(Outcome::Done)
            }
            Operation::DeleteAllStructures => {
                let open = &self.open_structures;
                let effects = self.store.delete_all_structures(&|s| open.contains_key(&s));
                self.carry_out(effects);
                Ok(Outcome::Done)
            }
            Operation::ChangeStructureIdentifier { original, result } => {
                let (open, workstations) = (&self.open_structures, &self.workstations);
                let effects = self.store.change_structure_identifier(
                    original,
                    result,
                    &|s| open.contains_key(&s),
                    &|s| is_posted(workstations, s),
                    self.limits.max_structures as usize,
                )?;
                self.carry_out(effects);
                Ok(Outcome::Done)
            }
            Operation::ChangeStructureReferences { original, result } => {
                let workstations = &self.workstations;
                let effects = self.store.change_structure_references(
                    original,
                    result,
                    &|s| is_posted(workstations, s),
                    self.limits.max_structures as usize,
                )?;
                self.carry_out(effects);
                Ok(Outcome::Done)
            }
            Operation::ChangeStructureIdentifierAndReferences { original, result } => {
                let open = &self.open_structures;
                let effects = self.store.change_structure_identifier_and_references(
                    original,
                    result,
                    &|s| open.contains_key(&s),
                    self.limits.max_structures as usize,
                )?;
                self.carry_out(effects);
                Ok(Outcome::Done)
            }
            Operation::InquireStructureStatus { id } => {
                let status = match self.store.get(id) {
                    None => StructureStatus::NonExistent,
                    Some(s) if s.is_empty() => StructureStatus::Empty,
                    Some(_) => StructureStatus::NotEmpty,
                };
                Ok(Outcome::Reply(Reply::StructureStatus { id, status }))
            }
            Operation::InquireElementPointer => {
                self.open(session)?;
                let position = u32::try_from(self.pointer(session)).unwrap_or(u32::MAX);
                Ok(Outcome::Reply(Reply::ElementPointer { position }))
            }
            Operation::InquireStructureIdentifiers => {
                Ok(Outcome::Reply(Reply::StructureIdentifiers {
                    ids: self.store.ids(),
                }))
            }
            Operation::InquireOpenStructure => Ok(Outcome::Reply(Reply::OpenStructure {
                id: self.session_state(session).open_structure,
            })),
            Operation::InquireEditMode => Ok(Outcome::Reply(Reply::EditMode {
                mode: self.session_state(session).edit_mode,
            })),
            Operation::InquireCurrentElementTypeAndSize => {
                let (open, _) = self.open(session)?;
                let pointer = self.pointer(session);
                let element = self.structure(open)?.get(pointer);
                Ok(Outcome::Reply(type_and_size(element)))
            }
            Operation::InquireCurrentElementContent => {
                let (open, _) = self.open(session)?;
                let pointer = self.pointer(session);
                let element = self.structure(open)?.get(pointer);
                Ok(Outcome::Reply(Reply::ElementContent {
                    element: element.map(Element::to_operation),
                }))
            }
            Operation::InquireElementTypeAndSize { structure, element } => {
                let found = self.element_at(structure, element)?;
                Ok(Outcome::Reply(type_and_size(found)))
            }
            Operation::InquireElementContent { structure, element } => {
                let found = self.element_at(structure, element)?;
                Ok(Outcome::Reply(Reply::ElementContent {
                    element: found.map(Element::to_operation),
                }))
            }
            Operation::InquirePathsToAncestors {
                structure,
                order,
                depth,
            } => {
                let paths = self.store.paths_to_ancestors(
                    structure,
                    order,
                    depth,
                    self.max_reply_pairs(),
                )?;
                Ok(Outcome::Reply(Reply::Paths { paths }))
            }
            Operation::InquirePathsToDescendants {
                structure,
                order,
                depth,
            } => {
                let paths = self.store.paths_to_descendants(
                    structure,
                    order,
                    depth,
                    self.max_reply_pairs(),
                )?;
                Ok(Outcome::Reply(Reply::Paths { paths }))
            }
            Operation::ElementSearch {
                structure,
                start,
                direction,
                include,
                exclude,
            } => {
                let found = self
                    .store
                    .element_search(structure, start, direction, &include, &exclude)?;
                Ok(Outcome::Reply(Reply::ElementSearch {
                    found: found.map(|p| i32::try_from(p).unwrap_or(i32::MAX)),
                }))
            }
            Operation::IncrementalSpatialSearch3 {
                reference,
                distance,
                start_path,
                clipping,
                ceiling,
                normal,
                inverted,
            } => {
                let path = self.store.incremental_spatial_search(&SpatialSearch {
                    reference,
                    distance,
                    start_path: &start_path,
                    clipping,
                    ceiling,
                    normal: &normal,
                    inverted: &inverted,
                    max_depth: self.limits.max_execute_depth,
                })?;
                Ok(Outcome::Reply(Reply::SpatialSearch { path }))
            }
            op => Err((
                ErrorCode::BAD_ARGUMENT,
                format!("{} is not a structure function", op.name()),
            )),
        }
    }

    fn open_structure(&mut self, session: SessionId, id: i32) -> Result<Outcome, Failure> {
        if let Some(open) = self.session_state(session).open_structure {
            return Err((
                ErrorCode::NOT_STCL,
                format!("structure {open} is already open; close it first"),
            ));
        }
        if let Some(holder) = self.open_structures.get(&id) {
            return Err((
                ErrorCode::STRUCTURE_OPEN_ELSEWHERE,
                format!("structure {id} is open in session {holder}"),
            ));
        }
        self.room_for_structure(id)?;
        self.store.ensure(id);
        let len = self.store.get(id).map_or(0, |s| s.len());
        let state = self.session_state(session);
        state.open_structure = Some(id);
        state.element_pointer = len;
        self.open_structures.insert(id, session);
        Ok(Outcome::Done)
    }

    /// Validates an element operation and enters it at the element pointer
    /// as the edit mode says.
    fn element(&mut self, session: SessionId, op: &Operation) -> Result<Outcome, Failure> {
        let (open, len) = self.open(session)?;
        let element = Element::validated(op, self.limits.max_points_per_primitive as usize)?;
        let state = self.session_state(session);
        let placement = Placement::of(state.edit_mode, state.element_pointer);
        if placement.grows() {
            self.room_for_elements(open, len, 1)?;
        }
        if let Some(child) = element.executed_structure() {
            self.refuse_cycle(child, open)?;
            self.room_for_structure(child)?;
            self.store.ensure(child);
        }
        match placement {
            Placement::InsertAfter(after) => {
                self.store
                    .insert_after(open, after, element)
                    .ok_or_else(|| structure_missing(open))?;
            }
            Placement::Replace(position) => {
                self.store
                    .replace_at(open, position, element)
                    .ok_or_else(|| structure_missing(open))?;
            }
        }
        self.session_state(session).element_pointer = placement.pointer_after();
        Ok(Outcome::Done)
    }

    fn delete_between_labels(
        &mut self,
        session: SessionId,
        first: i32,
        second: i32,
    ) -> Result<Outcome, Failure> {
        let (open, _) = self.open(session)?;
        let pointer = self.pointer(session);
        let structure = self.structure(open)?;
        let missing = |label: i32, after: usize| {
            (
                ErrorCode::NO_LABELS,
                format!("no label {label} follows element {after} of structure {open}"),
            )
        };
        let at_first = structure
            .find_label(pointer, first)
            .ok_or_else(|| missing(first, pointer))?;
        let at_second = structure
            .find_label(at_first, second)
            .ok_or_else(|| missing(second, at_first))?;
        if at_second > at_first + 1 {
            self.store.delete_range(open, at_first + 1, at_second - 1);
        }
        self.session_state(session).element_pointer = at_first;
        Ok(Outcome::Done)
    }

    fn copy_all_elements(&mut self, session: SessionId, id: i32) -> Result<Outcome, Failure> {
        let (open, len) = self.open(session)?;
        let source = self.structure(id)?;
        let copies: Vec<Element> = source.iter().cloned().collect();
        if id != open && self.store.reaches(id, open) {
            return Err((
                ErrorCode::CYCLIC_NETWORK,
                format!(
                    "structure {id} reaches structure {open}: copying its elements into {open} \
                     would make the network cyclic"
                ),
            ));
        }
        self.room_for_elements(open, len, copies.len())?;
        let pointer = self.pointer(session);
        let last = self
            .store
            .insert_many_after(open, pointer, copies)
            .ok_or_else(|| structure_missing(open))?;
        self.session_state(session).element_pointer = last;
        Ok(Outcome::Done)
    }

    /// Moves the element pointers of the sessions holding changed
    /// structures open, and the postings of the workstations, as a
    /// management function's effects say.
    fn carry_out(&mut self, effects: Effects) {
        let Effects {
            removed,
            emptied,
            replaced,
            unposted,
            reposted,
        } = effects;
        for (id, positions) in removed {
            if let Some(state) = self.holder(id) {
                state.element_pointer =
                    editing::pointer_after_removal(state.element_pointer, &positions);
            }
        }
        for id in emptied {
            if let Some(state) = self.holder(id) {
                state.element_pointer = 0;
            }
        }
        for id in replaced {
            let len = self.store.get(id).map_or(0, |s| s.len());
            if let Some(state) = self.holder(id) {
                state.element_pointer = len;
            }
        }
        for ws in self.workstations.values_mut() {
            for &id in &unposted {
                ws.remove_structure(id);
            }
            for &(from, to) in &reposted {
                ws.rename_structure(from, to);
            }
        }
    }

    /// The state list of the session holding structure `id` open.
    fn holder(&mut self, id: i32) -> Option<&mut super::SessionState> {
        let session = *self.open_structures.get(&id)?;
        self.sessions.get_mut(&session)
    }

    /// The session's open structure and its length (error 5 when none is
    /// open). An element pointer past the end, which no function here
    /// leaves, is brought back to the last element.
    fn open(&mut self, session: SessionId) -> Result<(i32, usize), Failure> {
        let open = self
            .session_state(session)
            .open_structure
            .ok_or_else(no_open_structure)?;
        let len = self.structure(open)?.len();
        let state = self.session_state(session);
        state.element_pointer = state.element_pointer.min(len);
        Ok((open, len))
    }

    fn pointer(&mut self, session: SessionId) -> usize {
        self.session_state(session).element_pointer
    }

    fn structure(&self, id: i32) -> Result<&crate::css::Structure, Failure> {
        self.store.get(id).ok_or_else(|| structure_missing(id))
    }

    /// Element `position` of structure `id` for the element inquiries:
    /// `None` at 0, error 202 outside the structure.
    fn element_at(&self, id: i32, position: i32) -> Result<Option<&Element>, Failure> {
        let structure = self.structure(id)?;
        usize::try_from(position)
            .ok()
            .filter(|&p| p <= structure.len())
            .map(|p| structure.get(p))
            .ok_or_else(|| {
                (
                    ErrorCode::BAD_ELEMENT,
                    format!(
                        "structure {id} has no element {position}; it has {}",
                        structure.len()
                    ),
                )
            })
    }

    fn refuse_cycle(&self, child: i32, open: i32) -> Result<(), Failure> {
        if self.store.reaches(child, open) {
            return Err((
                ErrorCode::CYCLIC_NETWORK,
                format!(
                    "executing structure {child} from structure {open} would make the \
                     structure network cyclic"
                ),
            ));
        }
        Ok(())
    }

    /// The most (structure, element) pairs a path reply may carry: what
    /// fits in a frame, at 8 bytes a pair.
    fn max_reply_pairs(&self) -> usize {
        self.limits.max_frame_bytes as usize / 8
    }

    fn room_for_elements(&self, id: i32, len: usize, more: usize) -> Result<(), Failure> {
        let max = self.limits.max_elements_per_structure as usize;
        if len.saturating_add(more) > max {
            return Err((
                ErrorCode::LIMIT_EXCEEDED,
                format!(
                    "structure {id} has {len} elements; {more} more would pass the {max} allowed \
                     (max_elements_per_structure)"
                ),
            ));
        }
        Ok(())
    }

    fn room_for_structure(&self, id: i32) -> Result<(), Failure> {
        if !self.store.contains(id) && self.store.len() >= self.limits.max_structures as usize {
            return Err((
                ErrorCode::LIMIT_EXCEEDED,
                format!(
                    "the store already holds {} structures, the most allowed (max_structures)",
                    self.store.len()
                ),
            ));
        }
        Ok(())
    }
}

/// The reply to the element type and size inquiries: NIL and 0 where there
/// is no element (position 0), else the kind and the bytes of the element's
/// operation on the wire.
fn type_and_size(element: Option<&Element>) -> Reply {
    match element {
        None => Reply::ElementTypeAndSize {
            kind: ElementKind::Nil,
            size: 0,
        },
        Some(element) => Reply::ElementTypeAndSize {
            kind: element.kind(),
            size: codec::encode(&element.to_operation())
                .map_or(0, |bytes| u32::try_from(bytes.len()).unwrap_or(u32::MAX)),
        },
    }
}

/// Whether structure `id` is posted to any of `workstations`.
fn is_posted(workstations: &BTreeMap<i32, Workstation>, id: i32) -> bool {
    workstations
        .values()
        .any(|ws| ws.traversal_roots().contains(&id))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_zero_is_nil_of_size_zero() {
        assert_eq!(
            type_and_size(None),
            Reply::ElementTypeAndSize {
                kind: ElementKind::Nil,
                size: 0
            }
        );
        let Reply::ElementTypeAndSize { kind, size } = type_and_size(Some(&Element::Label(3)))
        else {
            unreachable!("type_and_size always answers ElementTypeAndSize");
        };
        assert_eq!(kind, ElementKind::Label);
        // The operation's variant tag and its label, four bytes each.
        assert_eq!(size, 8);
    }
}
