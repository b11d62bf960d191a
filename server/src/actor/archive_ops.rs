//! Archive files (ISO 9592 4.4.6): opening and closing them, archiving
//! structures into them, retrieving structures and paths from them,
//! deleting structures from them, and the conflict resolution flags.
//!
//! The file content and format live in [`crate::css::archive`]; this module
//! is what the archive functions do with it. The choices, where ISO 9592
//! leaves room, follow the NIST PHIGS validation tests (module 03):
//!
//! - **Per session.** The open archive files and the two conflict
//!   resolution flags are part of the PHIGS state list, and every session has
//!   its own state list: archive file identifiers are a session's own, and
//!   each session's flags start at the ISO defaults, archival UPDATE and
//!   retrieval ABANDON (NIST 03.02/01). A session may have 16 archive files
//!   open (error 401 beyond). When a session ends its files are closed.
//! - **One content per file.** Sessions (or identifiers of one session) that
//!   open the same file, by canonical path, share one content, so nobody's
//!   archival overwrites another's with a stale copy. A path is one on the
//!   server, relative to the daemon's working directory.
//! - **Opening** a file that does not exist creates it as an empty archive;
//!   an existing empty (0-byte) file is taken as a new archive too. Any
//!   other existing file must be a valid archive file (error 403 otherwise,
//!   with what is wrong); one that cannot be read or created is error 400.
//! - **Writing.** Every function that changes an archive writes the whole
//!   file at once, atomically (a new file renamed over the old one, flushed
//!   to disk). If that fails the function changes nothing and reports
//!   error 903; closing only lets go of the file.
//! - **Archival** of each selected structure S (NIST 03.03 SR4-SR8): S not
//!   in the store is skipped with warning 200; S not in the file is copied;
//!   S in the file is kept under MAINTAIN, replaced under UPDATE, and under
//!   ABANDON the whole function is refused with error 405. The networks of
//!   `archive_structure_networks` are the roots and all their descendants
//!   in the store.
//! - **Retrieval** of each selected structure S (NIST 03.03 SR12-SR17): S in
//!   the store is kept under MAINTAIN, refused under ABANDON (error 405,
//!   nothing retrieved, even when S is not in the file), and replaced under
//!   UPDATE. S not in the file is retrieved as an empty structure, with
//!   warning 408. The networks of `retrieve_structure_networks` are the
//!   roots and their descendants *in the file*: a reference to a structure
//!   that is not in the file is not part of the network.
//! - Retrieval is **all or nothing**: conflicts, limits and the resulting
//!   network are checked before the store changes. A structure that a
//!   retrieved one executes and that does not exist is created empty, as
//!   `execute_structure` does (SR19). A retrieval that would make the
//!   network cyclic is refused (error 9006), as is one that would replace
//!   a structure another session has open (error 9008). The session's own
//!   open structure is replaced and stays open, with the element pointer at
//!   its last element (SR18).
//! - **Deletion** from an archive: a selected structure not in the file is
//!   skipped with warning 407; the networks are the roots and their
//!   descendants in the file.
//! - **Paths** in an archive follow the rules of [`crate::css::archive::paths`]
//!   (NIST 03.04/03, 03.04/04). A structure that the file executes but does
//!   not hold counts as an empty one; one the file does not know at all is
//!   error 201, a negative depth error 207.
//! - Functions that need an open archive file report error 7 when the
//!   session has none open and error 404 when the identifier is not one of
//!   its open files. Warnings (200, 407, 408) are reported like errors, with
//!   the function applied.

use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use phigs_protocol::{ConflictResolution, ErrorCode, Operation, PathOrder, Reply};

use super::apply::{bad_argument, Failure, Outcome};
use super::{Actor, SessionId};
use crate::checks;
use crate::css::archive::{Archive, PathRequest, ReadError};
use crate::css::Element;

/// Most archive files one session may have open at once.
const MAX_OPEN_ARCHIVE_FILES: usize = 16;

/// The archive part of a session's PHIGS state list.
#[derive(Debug)]
pub(super) struct SessionArchives {
    /// Open archive files: identifier to canonical path.
    open: BTreeMap<i32, PathBuf>,
    archival: ConflictResolution,
    retrieval: ConflictResolution,
}

impl Default for SessionArchives {
    fn default() -> Self {
        Self {
            open: BTreeMap::new(),
            archival: ConflictResolution::Update,
            retrieval: ConflictResolution::Abandon,
        }
    }
}

/// The archive files open in any session, by canonical path.
#[derive(Debug, Default)]
pub(super) struct ArchiveFiles {
    files: HashMap<PathBuf, OpenFile>,
}

#[derive(Debug)]
struct OpenFile {
    archive: Archive,
    /// How many session identifiers name this file.
    openers: usize,
}

impl ArchiveFiles {
    /// Lets go of every archive file of a session that has ended.
    pub(super) fn close_session(&mut self, archives: &SessionArchives) {
        for path in archives.open.values() {
            self.release(path);
        }
    }

    /// The open file at `path`, which the session knows as archive file
    /// `id`.
    fn get(&self, path: &Path, id: i32) -> Result<&OpenFile, Failure> {
        self.files.get(path).ok_or_else(|| archive_not_open(id))
    }

    fn get_mut(&mut self, path: &Path, id: i32) -> Result<&mut OpenFile, Failure> {
        self.files.get_mut(path).ok_or_else(|| archive_not_open(id))
    }

    fn release(&mut self, path: &Path) {
        if let Some(file) = self.files.get_mut(path) {
            file.openers = file.openers.saturating_sub(1);
            if file.openers == 0 {
                self.files.remove(path);
            }
        }
    }
}

/// Which structures an archive function applies to.
enum Selection {
    /// The structures listed.
    Listed(Vec<i32>),
    /// The networks of the roots listed.
    Networks(Vec<i32>),
    /// Every structure.
    All,
}

impl Actor {
    /// Applies an archive operation (routed here by [`Actor::apply`]).
    pub(super) fn apply_archive(
        &mut self,
        session: SessionId,
        op: Operation,
    ) -> Result<Outcome, Failure> {
        use Selection::{All, Listed, Networks};
        match op {
            Operation::OpenArchiveFile { id, path } => self.open_archive_file(session, id, &path),
            Operation::CloseArchiveFile { id } => {
                let path = self.archive_path(session, id)?;
                self.session_state(session).archive.open.remove(&id);
                self.archive_files.release(&path);
                Ok(Outcome::Done)
            }
            Operation::ArchiveStructures { archive, ids } => {
                self.archive_structures(session, archive, Listed(ids))
            }
            Operation::ArchiveStructureNetworks { archive, ids } => {
                self.archive_structures(session, archive, Networks(ids))
            }
            Operation::ArchiveAllStructures { archive } => {
                self.archive_structures(session, archive, All)
            }
            Operation::RetrieveStructures { archive, ids } => {
                self.retrieve_structures(session, archive, Listed(ids))
            }
            Operation::RetrieveStructureNetworks { archive, ids } => {
                self.retrieve_structures(session, archive, Networks(ids))
            }
            Operation::RetrieveAllStructures { archive } => {
                self.retrieve_structures(session, archive, All)
            }
            Operation::RetrievePathsToAncestors {
                archive,
                structure,
                order,
                depth,
            } => self.retrieve_paths(session, archive, structure, order, depth, Direction::Up),
            Operation::RetrievePathsToDescendants {
                archive,
                structure,
                order,
                depth,
            } => self.retrieve_paths(session, archive, structure, order, depth, Direction::Down),
            Operation::RetrieveStructureIdentifiers { archive } => {
                let ids = self.archive(session, archive)?.ids().collect();
                Ok(Outcome::Reply(Reply::StructureIdentifiers { ids }))
            }
            Operation::DeleteStructuresFromArchive { archive, ids } => {
                self.delete_from_archive(session, archive, Listed(ids))
            }
            Operation::DeleteStructureNetworksFromArchive { archive, ids } => {
                self.delete_from_archive(session, archive, Networks(ids))
            }
            Operation::DeleteAllStructuresFromArchive { archive } => {
                self.delete_from_archive(session, archive, All)
            }
            Operation::SetConflictResolution {
                archival,
                retrieval,
            } => {
                let flags = &mut self.session_state(session).archive;
                flags.archival = archival;
                flags.retrieval = retrieval;
                Ok(Outcome::Done)
            }
            Operation::InquireConflictResolution => {
                let flags = &self.session_state(session).archive;
                Ok(Outcome::Reply(Reply::ConflictResolution {
                    archival: flags.archival,
                    retrieval: flags.retrieval,
                }))
            }
            op => Err(bad_argument(format!(
                "{} is not an archive function",
                op.name()
            ))),
        }
    }

    fn open_archive_file(
        &mut self,
        session: SessionId,
        id: i32,
        path: &str,
    ) -> Result<Outcome, Failure> {
        let open = &self.session_state(session).archive.open;
        if let Some(in_use) = open.get(&id) {
            return Err((
                ErrorCode::DUP_AR_ID,
                format!(
                    "archive file identifier {id} is already in use for {}",
                    in_use.display()
                ),
            ));
        }
        if open.len() >= MAX_OPEN_ARCHIVE_FILES {
            return Err((
                ErrorCode::MAX_AR,
                format!(
                    "{MAX_OPEN_ARCHIVE_FILES} archive files are open, the most a session may have; \
                     close one first"
                ),
            ));
        }
        let cannot_open = |e: io::Error| {
            (
                ErrorCode::AR_CANT_OPEN,
                format!("archive file {path:?} cannot be opened: {e}"),
            )
        };
        let canonical = canonical_path(path).map_err(cannot_open)?;
        if let Some(file) = self.archive_files.files.get_mut(&canonical) {
            file.openers += 1;
        } else {
            let max_points = self.limits.max_points_per_primitive as usize;
            let archive = read_or_create(&canonical, max_points).map_err(|e| match e {
                ReadError::Io(e) => cannot_open(e),
                ReadError::Damaged(damage) => (
                    ErrorCode::BAD_AR,
                    format!("{path:?} is not a usable Phigs archive file: {damage}"),
                ),
            })?;
            self.archive_files.files.insert(
                canonical.clone(),
                OpenFile {
                    archive,
                    openers: 1,
                },
            );
        }
        self.session_state(session)
            .archive
            .open
            .insert(id, canonical);
        Ok(Outcome::Done)
    }

    fn archive_structures(
        &mut self,
        session: SessionId,
        archive_id: i32,
        selection: Selection,
    ) -> Result<Outcome, Failure> {
        let path = self.archive_path(session, archive_id)?;
        let resolution = self.session_state(session).archive.archival;
        let (selected, missing): (Vec<i32>, Vec<i32>) = match selection {
            Selection::Listed(ids) => distinct(ids)
                .into_iter()
                .partition(|&id| self.store.contains(id)),
            Selection::Networks(roots) => {
                let (roots, missing): (Vec<i32>, Vec<i32>) = distinct(roots)
                    .into_iter()
                    .partition(|&id| self.store.contains(id));
                let networks: BTreeSet<i32> = roots
                    .iter()
                    .flat_map(|&root| self.store.network(root))
                    .collect();
                (networks.into_iter().collect(), missing)
            }
            Selection::All => (self.store.ids(), Vec::new()),
        };
        let file = self.archive_files.get_mut(&path, archive_id)?;
        if resolution == ConflictResolution::Abandon {
            let conflicts: Vec<i32> = selected
                .iter()
                .copied()
                .filter(|&id| file.archive.contains(id))
                .collect();
            if !conflicts.is_empty() {
                return Err((
                    ErrorCode::NAME_CONFLICT,
                    format!(
                        "{} already in archive file {archive_id} and the archival conflict \
                         resolution is ABANDON; nothing was archived",
                        structures_are(&conflicts)
                    ),
                ));
            }
        }
        let mut undo = Vec::new();
        for id in selected {
            if resolution == ConflictResolution::Maintain && file.archive.contains(id) {
                continue;
            }
            let elements = self
                .store
                .get(id)
                .map(|s| s.iter().cloned().collect())
                .unwrap_or_default();
            undo.push((id, file.archive.insert(id, elements)));
        }
        save(file, &path, archive_id, undo)?;
        if missing.is_empty() {
            Ok(Outcome::Done)
        } else {
            Ok(Outcome::Warning((
                ErrorCode::IGNORE_STRUCTS,
                format!(
                    "{} not exist and {} not archived",
                    structures_do(&missing),
                    if missing.len() == 1 { "was" } else { "were" }
                ),
            )))
        }
    }

    fn retrieve_structures(
        &mut self,
        session: SessionId,
        archive_id: i32,
        selection: Selection,
    ) -> Result<Outcome, Failure> {
        let path = self.archive_path(session, archive_id)?;
        let resolution = self.session_state(session).archive.retrieval;
        let archive = &self.archive_files.get(&path, archive_id)?.archive;
        let selected: Vec<i32> = match selection {
            Selection::Listed(ids) => distinct(ids),
            Selection::Networks(roots) => archive.network(&distinct(roots)).into_iter().collect(),
            Selection::All => archive.ids().collect(),
        };
        let mut plan = Vec::new();
        let mut conflicts = Vec::new();
        let mut not_archived = Vec::new();
        for id in selected {
            if self.store.contains(id) {
                match resolution {
                    ConflictResolution::Maintain => continue,
                    ConflictResolution::Abandon => {
                        conflicts.push(id);
                        continue;
                    }
                    ConflictResolution::Update => {}
                }
            }
            let elements = match archive.get(id) {
                Some(elements) => elements.to_vec(),
                None => {
                    not_archived.push(id);
                    Vec::new()
                }
            };
            plan.push((id, elements));
        }
        if !conflicts.is_empty() {
            return Err((
                ErrorCode::NAME_CONFLICT,
                format!(
                    "{} already in the structure store and the retrieval conflict resolution is \
                     ABANDON; nothing was retrieved",
                    structures_are(&conflicts)
                ),
            ));
        }
        self.check_retrieval(session, &plan)?;
        let replaced_open = self
            .session_state(session)
            .open_structure
            .filter(|open| plan.iter().any(|(id, _)| id == open));
        for (id, elements) in plan {
            self.store.set_contents(id, elements);
        }
        if let Some(open) = replaced_open {
            let len = self.store.get(open).map_or(0, |s| s.len());
            self.session_state(session).element_pointer = len;
        }
        if not_archived.is_empty() {
            Ok(Outcome::Done)
        } else {
            Ok(Outcome::Warning((
                ErrorCode::AR_NO_STRUCT_EMPTY,
                format!(
                    "{} not exist in archive file {archive_id}; empty structures were \
                     retrieved in their place",
                    structures_do(&not_archived)
                ),
            )))
        }
    }

    /// Checks that retrieving `plan` (structures and their new contents)
    /// keeps the store within its limits and acyclic and touches no
    /// structure that another session has open.
    fn check_retrieval(
        &self,
        session: SessionId,
        plan: &[(i32, Vec<Element>)],
    ) -> Result<(), Failure> {
        let max_elements = self.limits.max_elements_per_structure as usize;
        for (id, elements) in plan {
            if let Some(&holder) = self.open_structures.get(id) {
                if holder != session {
                    return Err((
                        ErrorCode::STRUCTURE_OPEN_ELSEWHERE,
                        format!(
                            "structure {id} would be replaced but is open in session {holder}; \
                             nothing was retrieved"
                        ),
                    ));
                }
            }
            if elements.len() > max_elements {
                return Err((
                    ErrorCode::LIMIT_EXCEEDED,
                    format!(
                        "structure {id} has {} elements in the archive, more than the {max_elements} \
                         allowed (max_elements_per_structure); nothing was retrieved",
                        elements.len()
                    ),
                ));
            }
        }
        let created: BTreeSet<i32> = plan
            .iter()
            .flat_map(|(id, elements)| {
                std::iter::once(*id).chain(elements.iter().filter_map(Element::executed_structure))
            })
            .filter(|id| !self.store.contains(*id))
            .collect();
        let max_structures = self.limits.max_structures as usize;
        if self.store.len() + created.len() > max_structures {
            return Err((
                ErrorCode::LIMIT_EXCEEDED,
                format!(
                    "retrieving would make {} structures, more than the {max_structures} allowed \
                     (max_structures); nothing was retrieved",
                    self.store.len() + created.len()
                ),
            ));
        }
        let new_children: HashMap<i32, Vec<i32>> = plan
            .iter()
            .map(|(id, elements)| {
                let children: BTreeSet<i32> = elements
                    .iter()
                    .filter_map(Element::executed_structure)
                    .collect();
                (*id, children.into_iter().collect())
            })
            .collect();
        let children = |id: i32| -> Vec<i32> {
            match new_children.get(&id) {
                Some(children) => children.clone(),
                None => self
                    .store
                    .get(id)
                    .map(|s| s.children().collect())
                    .unwrap_or_default(),
            }
        };
        if let Some((from, to)) = find_cycle(plan.iter().map(|(id, _)| *id), children) {
            return Err((
                ErrorCode::CYCLIC_NETWORK,
                format!(
                    "after retrieval structure {from} would execute structure {to}, which \
                     executes it: the structure network would be cyclic; nothing was retrieved"
                ),
            ));
        }
        Ok(())
    }

    fn delete_from_archive(
        &mut self,
        session: SessionId,
        archive_id: i32,
        selection: Selection,
    ) -> Result<Outcome, Failure> {
        let path = self.archive_path(session, archive_id)?;
        let file = self.archive_files.get_mut(&path, archive_id)?;
        let (deleted, missing): (Vec<i32>, Vec<i32>) = match selection {
            Selection::Listed(ids) => distinct(ids)
                .into_iter()
                .partition(|&id| file.archive.contains(id)),
            Selection::Networks(roots) => {
                let (roots, missing): (Vec<i32>, Vec<i32>) = distinct(roots)
                    .into_iter()
                    .partition(|&id| file.archive.contains(id));
                (file.archive.network(&roots).into_iter().collect(), missing)
            }
            Selection::All => (file.archive.ids().collect(), Vec::new()),
        };
        let undo = deleted
            .into_iter()
            .map(|id| (id, file.archive.remove(id)))
            .collect();
        save(file, &path, archive_id, undo)?;
        if missing.is_empty() {
            Ok(Outcome::Done)
        } else {
            Ok(Outcome::Warning((
                ErrorCode::AR_NO_STRUCT,
                format!(
                    "{} not exist in archive file {archive_id} and {} not deleted",
                    structures_do(&missing),
                    if missing.len() == 1 { "was" } else { "were" }
                ),
            )))
        }
    }

    fn retrieve_paths(
        &mut self,
        session: SessionId,
        archive_id: i32,
        structure: i32,
        order: PathOrder,
        depth: i32,
        direction: Direction,
    ) -> Result<Outcome, Failure> {
        let path = self.archive_path(session, archive_id)?;
        let depth = checks::path_depth(depth)?;
        let archive = &self.archive_files.get(&path, archive_id)?.archive;
        if !archive.knows(structure) {
            return Err((
                ErrorCode::BAD_STRUCT,
                format!("structure {structure} is not in archive file {archive_id}"),
            ));
        }
        let request = PathRequest {
            order,
            depth,
            max_entries: self.limits.max_frame_bytes as usize / 8,
        };
        let paths = match direction {
            Direction::Up => archive.paths_to_ancestors(structure, request),
            Direction::Down => archive.paths_to_descendants(structure, request),
        }
        .map_err(|e| {
            (
                ErrorCode::LIMIT_EXCEEDED,
                format!("{e}, more than a reply may carry; ask for a smaller path depth"),
            )
        })?;
        Ok(Outcome::Reply(Reply::Paths { paths }))
    }

    /// The canonical path of the session's archive file `id`: error 7 when
    /// the session has no archive file open, 404 when `id` is not one.
    fn archive_path(&mut self, session: SessionId, id: i32) -> Result<PathBuf, Failure> {
        let open = &self.session_state(session).archive.open;
        if open.is_empty() {
            return Err((
                ErrorCode::NOT_AROP,
                "no archive file is open; call open_archive_file first".to_owned(),
            ));
        }
        open.get(&id).cloned().ok_or_else(|| archive_not_open(id))
    }

    fn archive(&mut self, session: SessionId, id: i32) -> Result<&Archive, Failure> {
        let path = self.archive_path(session, id)?;
        Ok(&self.archive_files.get(&path, id)?.archive)
    }
}

/// Which way paths go from the structure asked about.
enum Direction {
    /// To its ancestors.
    Up,
    /// To its descendants.
    Down,
}

/// Writes `file`'s archive to `path` after the changes that `undo` can take
/// back (each structure with what it held before); when the write fails,
/// takes them back and reports error 903.
fn save(
    file: &mut OpenFile,
    path: &Path,
    archive_id: i32,
    undo: Vec<(i32, Option<Vec<Element>>)>,
) -> Result<(), Failure> {
    if undo.is_empty() {
        return Ok(());
    }
    let Err(error) = file.archive.write(path) else {
        return Ok(());
    };
    for (id, before) in undo.into_iter().rev() {
        match before {
            Some(elements) => file.archive.insert(id, elements),
            None => file.archive.remove(id),
        };
    }
    Err((
        ErrorCode::IO_ERROR_WRITE,
        format!(
            "archive file {archive_id} ({}) cannot be written: {error}; it is unchanged",
            path.display()
        ),
    ))
}

/// Reads the archive file at `path` (primitives of at most `max_points`
/// points), or creates it empty when there is no file there or the file is
/// empty.
fn read_or_create(path: &Path, max_points: usize) -> Result<Archive, ReadError> {
    let is_empty_file = fs::metadata(path).is_ok_and(|m| m.is_file() && m.len() == 0);
    if !is_empty_file {
        match Archive::read(path, max_points) {
            Err(ReadError::Io(e)) if e.kind() == io::ErrorKind::NotFound => {}
            read => return read,
        }
    }
    let archive = Archive::default();
    archive.write(path)?;
    Ok(archive)
}

/// `path` made absolute with every link resolved; for a file that does not
/// exist yet, its directory's canonical path and its name.
fn canonical_path(path: &str) -> io::Result<PathBuf> {
    if path.is_empty() {
        return Err(io::Error::other("the path is empty"));
    }
    let path = Path::new(path);
    match fs::canonicalize(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            let name = path
                .file_name()
                .ok_or_else(|| io::Error::other("the path does not name a file"))?;
            let directory = match path.parent() {
                Some(parent) if !parent.as_os_str().is_empty() => parent,
                _ => Path::new("."),
            };
            Ok(fs::canonicalize(directory)?.join(name))
        }
        canonical => canonical,
    }
}

/// A structure reached again while its own descendants are being followed:
/// the `(from, to)` reference that closes a cycle, if the network reachable
/// from `starts` through `children` has one.
fn find_cycle(
    starts: impl Iterator<Item = i32>,
    children: impl Fn(i32) -> Vec<i32>,
) -> Option<(i32, i32)> {
    // Structures on the current path map to false, finished ones to true.
    let mut finished: HashMap<i32, bool> = HashMap::new();
    for start in starts {
        if finished.contains_key(&start) {
            continue;
        }
        finished.insert(start, false);
        let mut stack = vec![(start, children(start), 0)];
        while let Some(top) = stack.len().checked_sub(1) {
            let (id, ref links, next) = stack[top];
            let Some(&child) = links.get(next) else {
                finished.insert(id, true);
                stack.pop();
                continue;
            };
            stack[top].2 += 1;
            match finished.get(&child) {
                Some(false) => return Some((id, child)),
                Some(true) => {}
                None => {
                    finished.insert(child, false);
                    stack.push((child, children(child), 0));
                }
            }
        }
    }
    None
}

fn archive_not_open(id: i32) -> Failure {
    (
        ErrorCode::AR_NOT_OPEN,
        format!("archive file {id} is not open"),
    )
}

/// `ids` without repeats, in their first order.
fn distinct(ids: Vec<i32>) -> Vec<i32> {
    let mut seen = HashSet::new();
    ids.into_iter().filter(|id| seen.insert(*id)).collect()
}

/// "structure 4 is" or "structures 4, 5 and 6 are".
fn structures_are(ids: &[i32]) -> String {
    format!(
        "{} {}",
        structures(ids),
        if ids.len() == 1 { "is" } else { "are" }
    )
}

/// "structure 4 does" or "structures 4, 5 and 6 do".
fn structures_do(ids: &[i32]) -> String {
    format!(
        "{} {}",
        structures(ids),
        if ids.len() == 1 { "does" } else { "do" }
    )
}

/// "structure 4", "structures 4, 5 and 6", or the first ten and a count.
fn structures(ids: &[i32]) -> String {
    const SHOWN: usize = 10;
    let names: Vec<String> = ids.iter().take(SHOWN).map(i32::to_string).collect();
    match (ids.len(), names.split_last()) {
        (1, _) => format!("structure {}", names.join("")),
        (n, _) if n > SHOWN => format!("structures {} and {} more", names.join(", "), n - SHOWN),
        (_, Some((last, rest))) => format!("structures {} and {last}", rest.join(", ")),
        (_, None) => "no structures".to_owned(),
    }
}

/// Whether `op` changes only archive files or the session's archive state
/// (open files, conflict resolution), never the structure store: what an
/// atomic batch cannot undo and what the journal does not replay.
pub(super) fn changes_archive_state_only(op: &Operation) -> bool {
    matches!(
        op,
        Operation::OpenArchiveFile { .. }
            | Operation::CloseArchiveFile { .. }
            | Operation::ArchiveStructures { .. }
            | Operation::ArchiveStructureNetworks { .. }
            | Operation::ArchiveAllStructures { .. }
            | Operation::DeleteStructuresFromArchive { .. }
            | Operation::DeleteStructureNetworksFromArchive { .. }
            | Operation::DeleteAllStructuresFromArchive { .. }
            | Operation::SetConflictResolution { .. }
    )
}
