//! Durability: the state directory of `phigsd --state-dir DIR`, a snapshot
//! plus an append-only journal of applied operations.
//!
//! # Files
//!
//! - `snapshot.bin`: the header `PHIGSSNP`, the generation (u64 LE) and the
//!   number of records (u64 LE), then records: the operations that rebuild
//!   the whole state on an empty server (`Actor::state_operations`, applied
//!   as session 0), followed by the state lists of the sessions that were
//!   open when it was written (open structure, edit mode, element
//!   pointer), so that the journal's records go on from there. It is
//!   written to `snapshot.tmp`, fsynced, renamed over `snapshot.bin` and
//!   the directory fsynced: a snapshot is either the old one or the new
//!   one, never half of one.
//! - `journal.bin`: the header `PHIGSJNL` and the generation (u64 LE), then
//!   one record per applied operation that changes the state, in applied
//!   order. A new snapshot starts a new journal of the next generation; a
//!   journal whose generation is not the snapshot's (the daemon stopped
//!   between writing the two) is already in the snapshot and is ignored.
//!
//! Records are `[len u32 LE][crc32 u32 LE][payload]`, the payload being
//! the protocol's bincode of `(session u64, Operation)` ([`records`]).
//!
//! # Recovery
//!
//! On start the snapshot's records are applied, then the journal's, each
//! as the session that applied it (pseudo-sessions, closed at the end so
//! that open structures close). Replay stops at the first record that is
//! cut short or does not check; the journal is truncated there and the
//! loss is logged. A snapshot that does not read back whole is an error:
//! the daemon refuses to start rather than lose state silently. After a
//! recovery that replayed journal records a new snapshot is written, so
//! that each run's journal starts empty.
//!
//! # Fsync modes
//!
//! - `always`: the journal is written and fsynced before any reply leaves
//!   the actor, so a completed `sync` covers every earlier edit;
//! - `batch` (the default): written and fsynced once after each batch;
//! - `never`: written after each batch, flushed when the OS sees fit.
//!
//! # What is not recoverable
//!
//! - Window workstations are reopened as windows, which fails on a server
//!   without a display; their tables are then lost.
//! - Keyframe playback resumes paused, at the pose of the last seek or of
//!   the last journaled edit (the frames playback applied are not
//!   journaled, and neither is `node_play`).
//! - Archive files are outside the state: opening, writing and closing
//!   them is not journaled. Retrieving structures from one changes the
//!   store, so it writes a new snapshot at the end of the batch.
//! - Subscriptions, and whatever else belongs only to a session's
//!   connection, end with the daemon.
//! - A snapshot restores pending (requested but not yet current) views,
//!   workstation windows and viewports and HLHSR modes of a deferring
//!   workstation as current ones.

pub mod records;

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write as _};
use std::path::{Path, PathBuf};

use phigs_protocol::Operation;

use records::{encode_record, Next, RecordReader};

/// The snapshot file's name in the state directory.
pub const SNAPSHOT_FILE: &str = "snapshot.bin";
/// The journal file's name in the state directory.
pub const JOURNAL_FILE: &str = "journal.bin";
const SNAPSHOT_TMP: &str = "snapshot.tmp";
const JOURNAL_TMP: &str = "journal.tmp";
const SNAPSHOT_MAGIC: &[u8; 8] = b"PHIGSSNP";
const JOURNAL_MAGIC: &[u8; 8] = b"PHIGSJNL";
const SNAPSHOT_HEADER: usize = 24;
const JOURNAL_HEADER: usize = 16;

/// Journal records after which a snapshot is written unless configured
/// otherwise.
pub const DEFAULT_SNAPSHOT_EVERY: u64 = 100_000;

/// When the journal is fsynced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum FsyncMode {
    /// Before any reply leaves the actor.
    Always,
    /// Once after each batch.
    #[default]
    Batch,
    /// When the OS sees fit.
    Never,
}

/// How a server keeps its state.
#[derive(Clone, Debug)]
pub struct StateConfig {
    /// The state directory; created if missing.
    pub dir: PathBuf,
    /// When the journal is fsynced.
    pub fsync: FsyncMode,
    /// Journal records after which a snapshot is written.
    pub snapshot_every: u64,
}

/// What a state directory held, read for recovery.
#[derive(Debug, Default)]
pub struct Stored {
    /// The snapshot's generation (0 without a snapshot).
    pub generation: u64,
    /// The snapshot's records.
    pub snapshot: Vec<(u64, Operation)>,
    /// The journal's whole records, in order.
    pub journal: Vec<(u64, Operation)>,
}

/// Reads the state directory `dir` (creating it if missing): the snapshot,
/// then the journal up to its first bad record, where the journal is
/// truncated.
pub fn load(dir: &Path) -> io::Result<Stored> {
    fs::create_dir_all(dir)?;
    let mut stored = Stored::default();
    match fs::read(dir.join(SNAPSHOT_FILE)) {
        Ok(bytes) => read_snapshot(&bytes, &mut stored)?,
        Err(error) if error.kind() == io::ErrorKind::NotFound => {}
        Err(error) => return Err(error),
    }
    let journal_path = dir.join(JOURNAL_FILE);
    let bytes = match fs::read(&journal_path) {
        Ok(bytes) => bytes,
        Err(error) if error.kind() == io::ErrorKind::NotFound => return Ok(stored),
        Err(error) => return Err(error),
    };
    let Some(generation) = journal_generation(&bytes) else {
        tracing::warn!(path = %journal_path.display(), "journal header unreadable: journal ignored");
        return Ok(stored);
    };
    if generation != stored.generation {
        tracing::info!(
            journal = generation,
            snapshot = stored.generation,
            "journal older than the snapshot: already in it, ignored"
        );
        return Ok(stored);
    }
    let mut reader = RecordReader::new(&bytes[JOURNAL_HEADER..]);
    loop {
        match reader.next_record() {
            Next::Record { session, op } => stored.journal.push((session, op)),
            Next::End => break,
            Next::Bad { offset, reason } => {
                let keep = JOURNAL_HEADER + offset;
                tracing::warn!(
                    path = %journal_path.display(),
                    records = stored.journal.len(),
                    offset = keep,
                    lost_bytes = bytes.len() - keep,
                    %reason,
                    "journal ends in a bad record: truncated there"
                );
                let file = OpenOptions::new().write(true).open(&journal_path)?;
                file.set_len(keep as u64)?;
                file.sync_all()?;
                break;
            }
        }
    }
    Ok(stored)
}

fn read_snapshot(bytes: &[u8], stored: &mut Stored) -> io::Result<()> {
    let corrupt = |what: String| io::Error::new(io::ErrorKind::InvalidData, what);
    if bytes.len() < SNAPSHOT_HEADER || &bytes[..8] != SNAPSHOT_MAGIC {
        return Err(corrupt("snapshot.bin is not a Phigs snapshot".to_owned()));
    }
    let word = |at: usize| {
        let mut le = [0; 8];
        le.copy_from_slice(&bytes[at..at + 8]);
        u64::from_le_bytes(le)
    };
    stored.generation = word(8);
    let count = word(16);
    let mut reader = RecordReader::new(&bytes[SNAPSHOT_HEADER..]);
    loop {
        match reader.next_record() {
            Next::Record { session, op } => stored.snapshot.push((session, op)),
            Next::End => break,
            Next::Bad { offset, reason } => {
                return Err(corrupt(format!(
                    "snapshot.bin is corrupt at byte {}: {reason}",
                    SNAPSHOT_HEADER + offset
                )))
            }
        }
    }
    if stored.snapshot.len() as u64 != count {
        return Err(corrupt(format!(
            "snapshot.bin holds {} records of the {count} its header announces",
            stored.snapshot.len()
        )));
    }
    Ok(())
}

fn journal_generation(bytes: &[u8]) -> Option<u64> {
    if bytes.len() < JOURNAL_HEADER || &bytes[..8] != JOURNAL_MAGIC {
        return None;
    }
    let mut le = [0; 8];
    le.copy_from_slice(&bytes[8..16]);
    Some(u64::from_le_bytes(le))
}

/// The open journal of a running server, and the records of the batch
/// being applied.
#[derive(Debug)]
pub struct Journal {
    config: StateConfig,
    generation: u64,
    file: File,
    /// Records in the journal file.
    records: u64,
    /// Encoded records not yet written.
    pending: Vec<u8>,
    pending_records: u64,
    /// Whether records were written since the last fsync.
    unsynced: bool,
}

/// Where the pending records stood before one was added, to take it back.
#[derive(Clone, Copy, Debug)]
pub struct Mark {
    bytes: usize,
    records: u64,
}

impl Journal {
    /// Opens the journal of generation `generation` in `config.dir`, which
    /// [`load`] has read and which holds `records` records: appended to
    /// when its generation is `generation`, started afresh otherwise.
    pub fn open(config: StateConfig, generation: u64, records: u64) -> io::Result<Self> {
        let path = config.dir.join(JOURNAL_FILE);
        let current = fs::read(&path)
            .ok()
            .and_then(|bytes| journal_generation(&bytes))
            == Some(generation);
        if !current {
            start_journal(&config.dir, generation)?;
        }
        let file = OpenOptions::new().append(true).open(&path)?;
        Ok(Self {
            config,
            generation,
            file,
            records: if current { records } else { 0 },
            pending: Vec::new(),
            pending_records: 0,
            unsynced: false,
        })
    }

    /// When the journal is fsynced.
    pub fn fsync_mode(&self) -> FsyncMode {
        self.config.fsync
    }

    /// Buffers the record of `op` applied by `session`; the returned mark
    /// takes it back ([`Journal::take_back`]).
    pub fn record(&mut self, session: u64, op: &Operation) -> Mark {
        let mark = Mark {
            bytes: self.pending.len(),
            records: self.pending_records,
        };
        match encode_record(session, op, &mut self.pending) {
            Ok(()) => self.pending_records += 1,
            Err(error) => tracing::error!(%error, op = op.name(), "operation not journaled"),
        }
        mark
    }

    /// Drops the records buffered since `mark`.
    pub fn take_back(&mut self, mark: Mark) {
        // Records already written (a reply went out in between) stay: a
        // refused operation is refused again when replayed.
        if mark.bytes <= self.pending.len() {
            self.pending.truncate(mark.bytes);
            self.pending_records = mark.records;
        }
    }

    /// Drops every buffered record.
    pub fn discard(&mut self) {
        self.pending.clear();
        self.pending_records = 0;
    }

    /// Writes the buffered records to the journal file.
    pub fn write_pending(&mut self) -> io::Result<()> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let result = self.file.write_all(&self.pending);
        self.records += self.pending_records;
        self.discard();
        self.unsynced = true;
        result
    }

    /// Fsyncs the journal file if records were written since the last
    /// fsync.
    pub fn sync(&mut self) -> io::Result<()> {
        if self.unsynced {
            self.file.sync_data()?;
            self.unsynced = false;
        }
        Ok(())
    }

    /// Whether the journal holds enough records for a snapshot.
    pub fn snapshot_due(&self) -> bool {
        self.records >= self.config.snapshot_every
    }

    /// Writes a snapshot of `records` and starts a new, empty journal of
    /// the next generation; the buffered records, which the snapshot
    /// covers, are dropped. Returns the snapshot's size in bytes.
    pub fn snapshot(&mut self, records: &[(u64, Operation)]) -> io::Result<u64> {
        let generation = self.generation + 1;
        let mut bytes = Vec::with_capacity(SNAPSHOT_HEADER + 64 * records.len());
        bytes.extend_from_slice(SNAPSHOT_MAGIC);
        bytes.extend_from_slice(&generation.to_le_bytes());
        bytes.extend_from_slice(&(records.len() as u64).to_le_bytes());
        for (session, op) in records {
            encode_record(*session, op, &mut bytes).map_err(io::Error::other)?;
        }
        let dir = &self.config.dir;
        write_durably(dir, SNAPSHOT_TMP, SNAPSHOT_FILE, &bytes)?;
        start_journal(dir, generation)?;
        self.file = OpenOptions::new()
            .append(true)
            .open(dir.join(JOURNAL_FILE))?;
        self.generation = generation;
        self.records = 0;
        self.unsynced = false;
        self.discard();
        Ok(bytes.len() as u64)
    }
}

/// Replaces `dir/journal.bin` by an empty journal of `generation`.
fn start_journal(dir: &Path, generation: u64) -> io::Result<()> {
    let mut header = Vec::with_capacity(JOURNAL_HEADER);
    header.extend_from_slice(JOURNAL_MAGIC);
    header.extend_from_slice(&generation.to_le_bytes());
    write_durably(dir, JOURNAL_TMP, JOURNAL_FILE, &header)
}

/// Writes `bytes` to `dir/tmp`, fsyncs it, renames it to `dir/name` and
/// fsyncs the directory.
fn write_durably(dir: &Path, tmp: &str, name: &str, bytes: &[u8]) -> io::Result<()> {
    let tmp = dir.join(tmp);
    let mut file = File::create(&tmp)?;
    file.write_all(bytes)?;
    file.sync_all()?;
    drop(file);
    fs::rename(&tmp, dir.join(name))?;
    File::open(dir)?.sync_all()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn config(dir: &Path) -> StateConfig {
        StateConfig {
            dir: dir.to_owned(),
            fsync: FsyncMode::Batch,
            snapshot_every: 10,
        }
    }

    #[test]
    fn written_records_load_back() {
        let dir = tempfile::tempdir().unwrap();
        let stored = load(dir.path()).unwrap();
        let mut journal = Journal::open(config(dir.path()), stored.generation, 0).unwrap();
        journal.record(1, &Operation::OpenStructure { id: 4 });
        let refused = journal.record(1, &Operation::DeleteElement);
        journal.take_back(refused);
        journal.record(1, &Operation::CloseStructure);
        journal.write_pending().unwrap();
        journal.record(2, &Operation::DeleteAllStructures);
        journal.discard();
        journal.sync().unwrap();
        let stored = load(dir.path()).unwrap();
        assert_eq!(
            stored.journal,
            vec![
                (1, Operation::OpenStructure { id: 4 }),
                (1, Operation::CloseStructure)
            ]
        );
        assert!(stored.snapshot.is_empty());
    }

    #[test]
    fn a_snapshot_starts_a_new_journal() {
        let dir = tempfile::tempdir().unwrap();
        let mut journal = Journal::open(config(dir.path()), 0, 0).unwrap();
        journal.record(1, &Operation::OpenStructure { id: 4 });
        journal.write_pending().unwrap();
        let state = vec![
            (0, Operation::OpenStructure { id: 9 }),
            (0, Operation::CloseStructure),
        ];
        assert!(journal.snapshot(&state).unwrap() > SNAPSHOT_HEADER as u64);
        journal.record(5, &Operation::EmptyStructure { id: 9 });
        journal.write_pending().unwrap();
        let stored = load(dir.path()).unwrap();
        assert_eq!(stored.generation, 1);
        assert_eq!(stored.snapshot, state);
        assert_eq!(
            stored.journal,
            vec![(5, Operation::EmptyStructure { id: 9 })]
        );
        assert!(!dir.path().join(SNAPSHOT_TMP).exists());
    }

    #[test]
    fn a_journal_older_than_the_snapshot_is_ignored() {
        let dir = tempfile::tempdir().unwrap();
        let mut journal = Journal::open(config(dir.path()), 0, 0).unwrap();
        journal.record(1, &Operation::OpenStructure { id: 4 });
        journal.write_pending().unwrap();
        let old_journal = fs::read(dir.path().join(JOURNAL_FILE)).unwrap();
        journal.snapshot(&[]).unwrap();
        // As if the daemon stopped after renaming the snapshot but before
        // starting the new journal.
        fs::write(dir.path().join(JOURNAL_FILE), old_journal).unwrap();
        let stored = load(dir.path()).unwrap();
        assert_eq!(stored.generation, 1);
        assert!(stored.journal.is_empty());
    }

    #[test]
    fn a_torn_tail_is_truncated_away() {
        let dir = tempfile::tempdir().unwrap();
        let mut journal = Journal::open(config(dir.path()), 0, 0).unwrap();
        journal.record(1, &Operation::OpenStructure { id: 4 });
        journal.write_pending().unwrap();
        let whole = fs::metadata(dir.path().join(JOURNAL_FILE)).unwrap().len();
        journal.record(1, &Operation::CloseStructure);
        journal.write_pending().unwrap();
        drop(journal);
        let path = dir.path().join(JOURNAL_FILE);
        let file = OpenOptions::new().write(true).open(&path).unwrap();
        file.set_len(whole + 5).unwrap();
        let stored = load(dir.path()).unwrap();
        assert_eq!(
            stored.journal,
            vec![(1, Operation::OpenStructure { id: 4 })]
        );
        assert_eq!(fs::metadata(&path).unwrap().len(), whole);
        // Appending goes on after the last whole record.
        let mut journal = Journal::open(config(dir.path()), 0, 1).unwrap();
        journal.record(1, &Operation::CloseStructure);
        journal.write_pending().unwrap();
        assert_eq!(load(dir.path()).unwrap().journal.len(), 2);
    }

    #[test]
    fn a_corrupt_snapshot_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let mut journal = Journal::open(config(dir.path()), 0, 0).unwrap();
        journal
            .snapshot(&[(0, Operation::OpenStructure { id: 9 })])
            .unwrap();
        let path = dir.path().join(SNAPSHOT_FILE);
        let mut bytes = fs::read(&path).unwrap();
        let last = bytes.len() - 1;
        bytes[last] ^= 1;
        fs::write(&path, bytes).unwrap();
        assert_eq!(
            load(dir.path()).unwrap_err().kind(),
            io::ErrorKind::InvalidData
        );
    }

    #[test]
    fn snapshots_fall_due_after_the_configured_records() {
        let dir = tempfile::tempdir().unwrap();
        let mut journal = Journal::open(config(dir.path()), 0, 0).unwrap();
        for _ in 0..9 {
            journal.record(1, &Operation::CloseStructure);
        }
        journal.write_pending().unwrap();
        assert!(!journal.snapshot_due());
        journal.record(1, &Operation::CloseStructure);
        journal.write_pending().unwrap();
        assert!(journal.snapshot_due());
    }
}
