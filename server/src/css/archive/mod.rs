//! PHIGS archive files: structures kept outside the structure store.
//!
//! An [`Archive`] is the content of one archive file: structures by
//! identifier, each a list of elements, with the network queries the
//! archive functions need (descendants, paths to ancestors and
//! descendants). [`Archive::read`] loads and checks a file;
//! [`Archive::write`] replaces a file safely: it writes a new file beside
//! the old one, flushes it to disk and renames it over the old one, so a
//! crash leaves either the old or the new file, never a mix.
//!
//! The format ([`mod@format`], specified byte by byte in
//! `docs/archive-format.md`) is versioned and checksummed; a file that is
//! not an archive or is damaged in any way is refused whole, before anything
//! is taken from it.
//!
//! What the archive functions do with an archive (conflict resolution,
//! warnings, which session holds which file) is the actor's business
//! (`actor/archive_ops.rs`); this module knows nothing of sessions.

pub mod format;

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{self, File};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use phigs_protocol::ElementRef;

use super::paths;
pub use super::paths::{PathRequest, TooManyPaths};
pub use format::Damage;

use super::Element;

/// Why an archive file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be read at all.
    #[error("{0}")]
    Io(#[from] io::Error),
    /// The file was read but is not a valid archive.
    #[error("{0}")]
    Damaged(#[from] Damage),
}

/// The structures of one archive file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Archive {
    structures: BTreeMap<i32, Vec<Element>>,
}

impl Archive {
    /// The archive in `bytes`, the whole content of an archive file. Its
    /// elements must pass the checks of a client's (with at most
    /// `max_points` points in a primitive).
    pub fn from_bytes(bytes: &[u8], max_points: usize) -> Result<Self, Damage> {
        Ok(Self {
            structures: format::decode(bytes, max_points)?,
        })
    }

    /// The bytes of the archive file that holds this archive.
    pub fn to_bytes(&self) -> Result<Vec<u8>, format::EncodeError> {
        format::encode(&self.structures)
    }

    /// Reads and checks the archive file at `path`. Only a regular file is
    /// read, and only as far as its header shows it to be an archive of the
    /// length the header records; `max_points` is as for
    /// [`Archive::from_bytes`].
    pub fn read(path: &Path, max_points: usize) -> Result<Self, ReadError> {
        let metadata = fs::metadata(path)?;
        if !metadata.is_file() {
            return Err(io::Error::other("it is not a regular file").into());
        }
        let mut file = File::open(path)?;
        let mut bytes = Vec::new();
        Read::by_ref(&mut file)
            .take(format::HEADER_LEN as u64)
            .read_to_end(&mut bytes)?;
        let header = format::decode_header(&bytes)?;
        let length = metadata.len();
        if header.file_len != length {
            return Err(Damage::LengthMismatch {
                recorded: header.file_len,
                actual: length,
            }
            .into());
        }
        file.read_to_end(&mut bytes)?;
        Ok(Self::from_bytes(&bytes, max_points)?)
    }

    /// Replaces the file at `path` with this archive, atomically: the bytes
    /// go to a new file in the same directory, which is flushed to disk and
    /// renamed over `path`; the directory is then flushed too. A file that
    /// is replaced keeps its permissions.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        let bytes = self.to_bytes().map_err(io::Error::other)?;
        write_atomically(path, &bytes)
    }

    /// Whether structure `id` is in the archive.
    pub fn contains(&self, id: i32) -> bool {
        self.structures.contains_key(&id)
    }

    /// The elements of structure `id`, if it is in the archive.
    pub fn get(&self, id: i32) -> Option<&[Element]> {
        self.structures.get(&id).map(Vec::as_slice)
    }

    /// The identifiers of the archived structures, ascending.
    pub fn ids(&self) -> impl Iterator<Item = i32> + '_ {
        self.structures.keys().copied()
    }

    /// The number of archived structures.
    pub fn len(&self) -> usize {
        self.structures.len()
    }

    /// Whether the archive holds no structure.
    pub fn is_empty(&self) -> bool {
        self.structures.is_empty()
    }

    /// Stores structure `id` with `elements`; returns what was stored
    /// under `id` before.
    pub fn insert(&mut self, id: i32, elements: Vec<Element>) -> Option<Vec<Element>> {
        self.structures.insert(id, elements)
    }

    /// Removes structure `id`; returns its elements.
    pub fn remove(&mut self, id: i32) -> Option<Vec<Element>> {
        self.structures.remove(&id)
    }

    /// The `(position, executed structure)` pairs of structure `id`'s
    /// `execute_structure` elements, in element order; none for a
    /// structure that is not archived.
    pub fn references(&self, id: i32) -> Vec<(i32, i32)> {
        self.get(id)
            .unwrap_or_default()
            .iter()
            .enumerate()
            .filter_map(|(index, element)| {
                let child = element.executed_structure()?;
                Some((i32::try_from(index + 1).ok()?, child))
            })
            .collect()
    }

    /// `roots` and every archived structure they execute, directly or
    /// not. A root is included even when it is not archived; a reference
    /// to a structure that is not archived is not followed (the structure
    /// is not part of the network in the file).
    pub fn network(&self, roots: &[i32]) -> BTreeSet<i32> {
        let mut network = BTreeSet::new();
        let mut to_visit = roots.to_vec();
        while let Some(id) = to_visit.pop() {
            if network.insert(id) {
                to_visit.extend(
                    self.references(id)
                        .into_iter()
                        .map(|(_, child)| child)
                        .filter(|&child| self.contains(child)),
                );
            }
        }
        network
    }

    /// Whether structure `id` is archived or executed by an archived
    /// structure: a structure the archive's network knows.
    pub fn knows(&self, id: i32) -> bool {
        self.contains(id)
            || self
                .structures
                .values()
                .flatten()
                .any(|element| element.executed_structure() == Some(id))
    }

    /// The paths in the archive from structure `id` down to structures that
    /// execute nothing ([`crate::css::paths`] has the rules).
    pub fn paths_to_descendants(
        &self,
        id: i32,
        request: PathRequest,
    ) -> Result<Vec<Vec<ElementRef>>, TooManyPaths> {
        paths::paths_to_descendants(id, |s| self.references(s), request)
    }

    /// The paths in the archive from structures that nothing executes down
    /// to structure `id` ([`crate::css::paths`] has the rules).
    pub fn paths_to_ancestors(
        &self,
        id: i32,
        request: PathRequest,
    ) -> Result<Vec<Vec<ElementRef>>, TooManyPaths> {
        let mut parents: BTreeMap<i32, Vec<(i32, i32)>> = BTreeMap::new();
        for parent in self.ids() {
            for (position, child) in self.references(parent) {
                parents.entry(child).or_default().push((parent, position));
            }
        }
        paths::paths_to_ancestors(
            id,
            |s| parents.get(&s).cloned().unwrap_or_default(),
            request,
        )
    }
}

/// Distinguishes the temporary files of concurrent writes of one process.
static TEMPORARY_FILES: AtomicU64 = AtomicU64::new(0);

fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::other("the path does not name a file"))?;
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut temporary_name = std::ffi::OsString::from(".");
    temporary_name.push(name);
    temporary_name.push(format!(
        ".{}-{}.tmp",
        std::process::id(),
        TEMPORARY_FILES.fetch_add(1, Ordering::Relaxed)
    ));
    let temporary = directory.join(temporary_name);
    let written = (|| {
        let mut file = File::options()
            .write(true)
            .create_new(true)
            .open(&temporary)?;
        file.write_all(bytes)?;
        if let Ok(existing) = fs::metadata(path) {
            file.set_permissions(existing.permissions())?;
        }
        file.sync_all()?;
        drop(file);
        fs::rename(&temporary, path)
    })();
    if let Err(error) = written {
        // The temporary file is of no use to anyone; a failure to remove it
        // changes nothing about the error to report.
        let _ = fs::remove_file(&temporary);
        return Err(error);
    }
    // The new file is in place; flushing the directory makes the rename
    // itself durable. Where the file system cannot flush a directory the
    // rename has still happened, so that is not a failure of the write.
    if let Ok(directory) = File::open(&directory) {
        let _ = directory.sync_all();
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use std::sync::Arc;

    use glam::{Mat4, Vec3};
    use phigs_protocol::{CompositionType, PathOrder};

    use super::format::HEADER_LEN;
    use super::*;
    use crate::crc32::crc32;

    fn decode(bytes: &[u8]) -> Result<Archive, Damage> {
        Archive::from_bytes(bytes, 1000)
    }

    fn read(path: &Path) -> Result<Archive, ReadError> {
        Archive::read(path, 1000)
    }

    fn sample() -> Archive {
        let mut archive = Archive::default();
        archive.insert(
            3,
            vec![
                Element::Label(1),
                Element::Polyline3(Arc::from([
                    Vec3::new(0.0, 0.5, -1.0),
                    Vec3::new(1.0, 2.5e-7, 3.3e22),
                ])),
                Element::LocalTransformation3(
                    Box::new(Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0))),
                    CompositionType::Postconcatenate,
                ),
                Element::ApplicationData(Arc::from(&b"opaque"[..])),
                Element::ExecuteStructure(-8),
            ],
        );
        archive.insert(-8, vec![]);
        archive.insert(40, vec![Element::AddNamesToSet(Arc::from([2u32, 3, 5]))]);
        archive
    }

    /// Structure 7 holding `set_polyline_colour_index 3`, structure 9
    /// executing 7: the bytes worked out from `docs/archive-format.md`.
    fn small_file() -> Vec<u8> {
        let mut bytes = Vec::new();
        bytes.extend_from_slice(&[0x89, b'P', b'H', b'A', b'R', 0x0D, 0x0A, 0x1A]);
        bytes.extend_from_slice(&[1, 0, 0, 0]); // format version 1, flags 0
        bytes.extend_from_slice(&[1, 0, 0, 0]); // protocol version 1
        bytes.extend_from_slice(&[2, 0, 0, 0]); // two structures
        bytes.extend_from_slice(&[96, 0, 0, 0, 0, 0, 0, 0]); // file length
        let header_crc = crc32(&bytes);
        bytes.extend_from_slice(&header_crc.to_le_bytes());
        for (id, operation) in [
            (7u8, [7u8, 0, 0, 0, 3, 0, 0, 0]),
            (9, [16, 0, 0, 0, 7, 0, 0, 0]),
        ] {
            let start = bytes.len();
            bytes.extend_from_slice(&[20, 0, 0, 0, 0, 0, 0, 0]); // body length
            bytes.extend_from_slice(&[id, 0, 0, 0, 1, 0, 0, 0]); // id, one element
            bytes.extend_from_slice(&[8, 0, 0, 0]); // its length
            bytes.extend_from_slice(&operation);
            let record_crc = crc32(&bytes[start..]);
            bytes.extend_from_slice(&record_crc.to_le_bytes());
        }
        bytes
    }

    fn small_archive() -> Archive {
        let mut archive = Archive::default();
        archive.insert(7, vec![Element::PolylineColourIndex(3)]);
        archive.insert(9, vec![Element::ExecuteStructure(7)]);
        archive
    }

    fn reseal_header(bytes: &mut [u8]) {
        let crc = crc32(&bytes[..28]);
        bytes[28..32].copy_from_slice(&crc.to_le_bytes());
    }

    /// A record with a correct checksum around `body`.
    fn record(body: &[u8]) -> Vec<u8> {
        let mut out = (body.len() as u64).to_le_bytes().to_vec();
        out.extend_from_slice(body);
        let crc = crc32(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        out
    }

    /// A file with a correct header around `records`.
    fn file_of(count: u32, records: &[Vec<u8>]) -> Vec<u8> {
        let mut bytes = small_file()[..HEADER_LEN].to_vec();
        for r in records {
            bytes.extend_from_slice(r);
        }
        let len = bytes.len() as u64;
        bytes[16..20].copy_from_slice(&count.to_le_bytes());
        bytes[20..28].copy_from_slice(&len.to_le_bytes());
        reseal_header(&mut bytes);
        bytes
    }

    #[test]
    fn the_bytes_are_those_the_format_document_gives() {
        assert_eq!(small_archive().to_bytes().unwrap(), small_file());
        assert_eq!(decode(&small_file()).unwrap(), small_archive());
    }

    #[test]
    fn every_element_survives_a_round_trip() {
        let archive = sample();
        let decoded = decode(&archive.to_bytes().unwrap()).unwrap();
        assert_eq!(decoded, archive);
        assert_eq!(
            decode(&Archive::default().to_bytes().unwrap()).unwrap(),
            Archive::default()
        );
    }

    #[test]
    fn any_changed_byte_is_refused() {
        let bytes = sample().to_bytes().unwrap();
        for at in 0..bytes.len() {
            for flip in [0x01, 0x80, 0xFF] {
                let mut damaged = bytes.clone();
                damaged[at] ^= flip;
                assert!(
                    decode(&damaged).is_err(),
                    "byte {at} xor {flip:#x} was accepted"
                );
            }
        }
    }

    #[test]
    fn truncated_and_extended_files_are_refused() {
        let bytes = sample().to_bytes().unwrap();
        for len in 0..bytes.len() {
            assert!(decode(&bytes[..len]).is_err(), "{len} bytes were accepted");
        }
        assert!(matches!(
            decode(&bytes[..20]),
            Err(Damage::Truncated {
                part: "the header",
                ..
            })
        ));
        assert_eq!(
            decode(&bytes[..bytes.len() - 1]),
            Err(Damage::LengthMismatch {
                recorded: bytes.len() as u64,
                actual: bytes.len() as u64 - 1
            })
        );
        let mut longer = bytes.clone();
        longer.push(0);
        assert_eq!(
            decode(&longer),
            Err(Damage::LengthMismatch {
                recorded: bytes.len() as u64,
                actual: bytes.len() as u64 + 1
            })
        );
    }

    #[test]
    fn each_kind_of_damage_is_named() {
        let good = small_file();
        let damaged = |at: usize, value: u8| {
            let mut bytes = good.clone();
            bytes[at] = value;
            decode(&bytes)
        };
        assert_eq!(damaged(1, b'Q'), Err(Damage::NotAnArchive));
        assert_eq!(decode(b"hello, world"), Err(Damage::NotAnArchive));
        assert_eq!(
            decode(b""),
            Err(Damage::Truncated {
                part: "the header",
                offset: 0,
                needed: 32,
                length: 0
            })
        );
        assert_eq!(damaged(8, 2), Err(Damage::UnsupportedVersion { found: 2 }));
        assert_eq!(damaged(16, 3), Err(Damage::HeaderChecksum));
        assert_eq!(damaged(29, good[29] ^ 1), Err(Damage::HeaderChecksum));
        assert_eq!(
            damaged(HEADER_LEN + 13, 4),
            Err(Damage::RecordChecksum {
                index: 0,
                offset: 32
            })
        );
        assert_eq!(
            damaged(HEADER_LEN + 32 + 31, good[HEADER_LEN + 32 + 31] ^ 1),
            Err(Damage::RecordChecksum {
                index: 1,
                offset: 64
            })
        );

        let mut newer = good.clone();
        newer[12] = 2;
        reseal_header(&mut newer);
        assert_eq!(decode(&newer), Err(Damage::NewerProtocol { found: 2 }));

        let mut flagged = good.clone();
        flagged[10] = 1;
        reseal_header(&mut flagged);
        assert_eq!(decode(&flagged), Err(Damage::UnknownFlags { found: 1 }));

        let mut fewer = good.clone();
        fewer[16] = 1;
        reseal_header(&mut fewer);
        assert_eq!(
            decode(&fewer),
            Err(Damage::TrailingBytes {
                extra: 32,
                count: 1
            })
        );
    }

    #[test]
    fn well_sealed_nonsense_is_refused() {
        let element = |op: [u8; 8]| {
            let mut e = 8u32.to_le_bytes().to_vec();
            e.extend_from_slice(&op);
            e
        };
        let body = |id: i32, count: u32, elements: &[u8]| {
            let mut b = id.to_le_bytes().to_vec();
            b.extend_from_slice(&count.to_le_bytes());
            b.extend_from_slice(elements);
            b
        };
        let label = element([30, 0, 0, 0, 5, 0, 0, 0]);
        assert_eq!(
            decode(&file_of(1, &[record(&body(4, 1, &label))]))
                .unwrap()
                .get(4),
            Some(&[Element::Label(5)][..])
        );
        assert_eq!(
            decode(&file_of(
                2,
                &[record(&body(4, 0, &[])), record(&body(4, 0, &[]))]
            )),
            Err(Damage::RecordOrder {
                index: 1,
                structure: 4,
                previous: 4
            })
        );
        assert_eq!(
            decode(&file_of(
                2,
                &[record(&body(5, 0, &[])), record(&body(4, 0, &[]))]
            )),
            Err(Damage::RecordOrder {
                index: 1,
                structure: 4,
                previous: 5
            })
        );
        assert_eq!(
            decode(&file_of(1, &[record(&[1, 2, 3])])),
            Err(Damage::ShortRecord { index: 0, len: 3 })
        );
        // `sync` (index 21) is an operation but not an element.
        let sync = [8, 0, 0, 0, 21, 0, 0, 0];
        assert!(matches!(
            decode(&file_of(1, &[record(&body(4, 1, &sync[..4]))])),
            Err(Damage::BadRecord {
                index: 0,
                structure: 4,
                ..
            })
        ));
        let not_an_element = {
            let mut e = 4u32.to_le_bytes().to_vec();
            e.extend_from_slice(&21u32.to_le_bytes());
            e
        };
        let Err(Damage::BadRecord { reason, .. }) =
            decode(&file_of(1, &[record(&body(4, 1, &not_an_element))]))
        else {
            panic!("sync was taken for an element");
        };
        assert!(reason.contains("sync"), "{reason}");
        let mut unknown = 4u32.to_le_bytes().to_vec();
        unknown.extend_from_slice(&99_999u32.to_le_bytes());
        assert!(matches!(
            decode(&file_of(1, &[record(&body(4, 1, &unknown))])),
            Err(Damage::BadRecord { structure: 4, .. })
        ));
        assert!(matches!(
            decode(&file_of(1, &[record(&body(4, 2, &label))])),
            Err(Damage::BadRecord { structure: 4, .. })
        ));
        let mut extra = label.clone();
        extra.push(0);
        assert!(matches!(
            decode(&file_of(1, &[record(&body(4, 1, &extra))])),
            Err(Damage::BadRecord { structure: 4, .. })
        ));
    }

    #[test]
    fn elements_are_checked_as_a_client_s_would_be() {
        let mut archive = Archive::default();
        let points = [Vec3::ZERO, Vec3::X, Vec3::Y];
        archive.insert(1, vec![Element::Polymarker3(Arc::from(points))]);
        let bytes = archive.to_bytes().unwrap();
        assert_eq!(Archive::from_bytes(&bytes, 3).unwrap(), archive);
        assert!(matches!(
            Archive::from_bytes(&bytes, 2),
            Err(Damage::BadRecord { structure: 1, .. })
        ));
        let mut negative = Archive::default();
        negative.insert(2, vec![Element::PolylineColourIndex(-1)]);
        let Err(Damage::BadRecord { reason, .. }) = decode(&negative.to_bytes().unwrap()) else {
            panic!("a negative colour index was accepted");
        };
        assert!(reason.contains("less than zero"), "{reason}");
    }

    #[test]
    fn files_are_replaced_whole_and_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scene.phar");
        sample().write(&path).unwrap();
        assert_eq!(read(&path).unwrap(), sample());
        small_archive().write(&path).unwrap();
        assert_eq!(fs::read(&path).unwrap(), small_file());
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("scene.phar")]);
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("private.phar");
        small_archive().write(&path).unwrap();
        fs::set_permissions(&path, fs::Permissions::from_mode(0o600)).unwrap();
        sample().write(&path).unwrap();
        assert_eq!(
            fs::metadata(&path).unwrap().permissions().mode() & 0o777,
            0o600
        );
    }

    #[test]
    fn reading_refuses_what_is_not_an_archive_file() {
        let dir = tempfile::tempdir().unwrap();
        assert!(matches!(read(dir.path()), Err(ReadError::Io(_))));
        assert!(matches!(
            read(&dir.path().join("missing")),
            Err(ReadError::Io(e)) if e.kind() == io::ErrorKind::NotFound
        ));
        let text = dir.path().join("notes.txt");
        fs::write(&text, "not an archive\n").unwrap();
        assert!(matches!(
            read(&text),
            Err(ReadError::Damaged(Damage::NotAnArchive))
        ));
        let cut = dir.path().join("cut.phar");
        fs::write(&cut, &small_file()[..70]).unwrap();
        assert!(matches!(
            read(&cut),
            Err(ReadError::Damaged(Damage::LengthMismatch {
                recorded: 96,
                actual: 70
            }))
        ));
    }

    #[test]
    fn networks_follow_archived_references_only() {
        let mut archive = Archive::default();
        archive.insert(
            1,
            vec![Element::ExecuteStructure(2), Element::ExecuteStructure(5)],
        );
        archive.insert(2, vec![Element::Label(0), Element::ExecuteStructure(3)]);
        archive.insert(3, vec![]);
        archive.insert(4, vec![Element::ExecuteStructure(3)]);
        assert_eq!(archive.network(&[1]), BTreeSet::from([1, 2, 3]));
        assert_eq!(archive.network(&[4, 9]), BTreeSet::from([3, 4, 9]));
        assert_eq!(archive.references(2), vec![(2, 3)]);
        assert!(archive.knows(5) && archive.knows(4) && !archive.knows(6));
        let request = PathRequest {
            order: PathOrder::TopFirst,
            depth: 0,
            max_entries: 100,
        };
        let path = |v: &[(i32, i32)]| {
            v.iter()
                .map(|&(structure, element)| ElementRef { structure, element })
                .collect::<Vec<_>>()
        };
        assert_eq!(
            archive.paths_to_descendants(1, request).unwrap(),
            vec![path(&[(1, 1), (2, 2), (3, 0)]), path(&[(1, 2), (5, 0)])]
        );
        assert_eq!(
            archive.paths_to_ancestors(3, request).unwrap(),
            vec![path(&[(1, 1), (2, 2), (3, 0)]), path(&[(4, 1), (3, 0)])]
        );
    }
}
