//! Durability benchmarks: what the journal costs an editing session in each
//! fsync mode, and how long recovery of a 1,000,000-element store takes.
//!
//! `cargo bench -p phigs-server --bench durability` applies batches of 64
//! edits (63 polylines and the deletion of them, then a `sync`) to an actor
//! without a state directory and with one in each fsync mode, reporting
//! edits per second; the journal's directory is a temporary one, on the
//! file system of the system's temporary directory. Then it recovers a
//! store of 1,000 structures of 1,000 polylines each, once from a snapshot
//! and once from a journal of the same edits (which recovery then folds
//! into a new snapshot, included in the time).

use std::fs;
use std::path::Path;
use std::time::Duration;

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput};
use phigs_protocol::handshake::Limits;
use phigs_protocol::{Batch, Operation};
use phigs_server::actor::{Actor, Command, RenderThread};
use phigs_server::durability::{FsyncMode, StateConfig, JOURNAL_FILE, SNAPSHOT_FILE};
use phigs_server::render::{BackendChoice, Multisample};

/// Edits per batch: 63 polylines and one deletion of them.
const EDITS: u64 = 64;
const STRUCTURES: i32 = 1_000;
const ELEMENTS_PER_STRUCTURE: u32 = 1_000;

fn actor() -> Actor {
    let render = RenderThread::spawn(BackendChoice::Cpu, Multisample::Off)
        .unwrap_or_else(|error| panic!("the cpu renderer starts: {error}"));
    Actor::new(
        Limits::default(),
        render,
        (BackendChoice::Cpu, Multisample::Off),
    )
}

fn config(dir: &Path, fsync: FsyncMode) -> StateConfig {
    StateConfig {
        dir: dir.to_owned(),
        fsync,
        snapshot_every: phigs_server::durability::DEFAULT_SNAPSHOT_EVERY,
    }
}

fn polyline(n: u32) -> Operation {
    let x = n as f32 * 1e-3;
    Operation::Polyline3 {
        points: vec![[x, 0.0, 0.0], [x, 1.0, 0.0], [1.0, x, 0.0]].into(),
    }
}

fn send(actor: &mut Actor, first_seq: u64, ops: Vec<Operation>) {
    actor.handle(Command::Batch {
        session: 1,
        batch: Batch { first_seq, ops },
        atomic: false,
    });
}

fn edit_batch() -> Vec<Operation> {
    let mut ops: Vec<Operation> = (0..EDITS as u32 - 1).map(polyline).collect();
    ops.push(Operation::DeleteElementRange {
        first: 1,
        last: EDITS as i32 - 1,
    });
    ops.push(Operation::Sync);
    ops
}

fn journal_overhead(c: &mut Criterion) {
    let mut group = c.benchmark_group("journal_edits");
    group.throughput(Throughput::Elements(EDITS));
    let modes = [
        ("no_state_dir", None),
        ("never", Some(FsyncMode::Never)),
        ("batch", Some(FsyncMode::Batch)),
        ("always", Some(FsyncMode::Always)),
    ];
    for (name, mode) in modes {
        let dir =
            tempfile::tempdir().unwrap_or_else(|error| panic!("a temporary directory: {error}"));
        let mut actor = actor();
        if let Some(mode) = mode {
            actor
                .recover(config(dir.path(), mode))
                .unwrap_or_else(|error| panic!("an empty state directory: {error}"));
        }
        send(&mut actor, 0, vec![Operation::OpenStructure { id: 1 }]);
        let batch = edit_batch();
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| send(&mut actor, 1, batch.clone()));
        });
    }
    group.finish();
}

/// Builds the million-element store in an actor keeping its state in
/// `dir`, one batch per structure.
fn build_store(dir: &Path) {
    let mut actor = actor();
    let journal_only = StateConfig {
        snapshot_every: u64::MAX,
        ..config(dir, FsyncMode::Never)
    };
    actor
        .recover(journal_only)
        .unwrap_or_else(|error| panic!("an empty state directory: {error}"));
    for id in 1..=STRUCTURES {
        let mut ops = Vec::with_capacity(ELEMENTS_PER_STRUCTURE as usize + 2);
        ops.push(Operation::OpenStructure { id });
        ops.extend((0..ELEMENTS_PER_STRUCTURE).map(polyline));
        ops.push(Operation::CloseStructure);
        send(&mut actor, 0, ops);
    }
}

fn recovery(c: &mut Criterion) {
    let mut group = c.benchmark_group("recovery_1m_elements");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));

    // A journal of the million edits, with no snapshot on the way.
    let journal_dir = tempfile::tempdir().unwrap_or_else(|error| panic!("a directory: {error}"));
    build_store(journal_dir.path());
    let journal = fs::read(journal_dir.path().join(JOURNAL_FILE))
        .unwrap_or_else(|error| panic!("the journal: {error}"));
    eprintln!(
        "journal of the 1,000,000-element store: {} bytes",
        journal.len()
    );

    // The same state as a snapshot: the first recovery writes it.
    let snapshot_dir = tempfile::tempdir().unwrap_or_else(|error| panic!("a directory: {error}"));
    fs::write(snapshot_dir.path().join(JOURNAL_FILE), &journal)
        .unwrap_or_else(|error| panic!("a copy: {error}"));
    actor()
        .recover(config(snapshot_dir.path(), FsyncMode::Never))
        .unwrap_or_else(|error| panic!("recovery: {error}"));
    let snapshot_bytes = fs::metadata(snapshot_dir.path().join(SNAPSHOT_FILE))
        .map(|m| m.len())
        .unwrap_or(0);
    eprintln!("snapshot of the 1,000,000-element store: {snapshot_bytes} bytes");

    group.bench_function("from_snapshot", |b| {
        b.iter(|| {
            actor()
                .recover(config(snapshot_dir.path(), FsyncMode::Never))
                .unwrap_or_else(|error| panic!("recovery: {error}"))
        });
    });
    group.bench_function("from_journal", |b| {
        b.iter_batched(
            || {
                let dir =
                    tempfile::tempdir().unwrap_or_else(|error| panic!("a directory: {error}"));
                fs::write(dir.path().join(JOURNAL_FILE), &journal)
                    .unwrap_or_else(|error| panic!("a copy: {error}"));
                dir
            },
            |dir| {
                actor()
                    .recover(config(dir.path(), FsyncMode::Never))
                    .unwrap_or_else(|error| panic!("recovery: {error}"));
                dir
            },
            BatchSize::PerIteration,
        );
    });
    group.finish();
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    journal_overhead(&mut criterion);
    recovery(&mut criterion);
    criterion.final_summary();
}
