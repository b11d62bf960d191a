//! `phigsd --state-dir`: the state survives restarts, and a damaged
//! journal tail is cut off where the damage starts.

use std::fs::{self, OpenOptions};
use std::path::Path;

use phigs_client::protocol::{
    EditMode, NodeKindSpec, Operation, Reply, ReturnedValues, TableKind, Transform3,
};
use phigs_client::Client;
use phigs_server::durability::{JOURNAL_FILE, SNAPSHOT_FILE};
use phigs_server::render::BackendChoice;

use crate::support::Daemon;

/// A daemon keeping its state in `dir`, fsyncing as `fsync` says.
pub fn kept_daemon(dir: &Path, fsync: &str) -> Daemon {
    let dir = dir.to_owned();
    let fsync = fsync.to_owned();
    Daemon::start_with(BackendChoice::Cpu, move |command| {
        command
            .arg("--state-dir")
            .arg(&dir)
            .arg("--fsync")
            .arg(&fsync);
    })
}

/// A polyline whose first point says which edit it was.
pub fn numbered_polyline(n: u32) -> Operation {
    Operation::Polyline3 {
        points: vec![[n as f32, 0.0, 0.0], [n as f32, 1.0, 0.0]].into(),
    }
}

/// The elements of structure `id`, opening and closing it.
pub async fn elements(client: &mut Client, id: i32) -> Vec<Operation> {
    client.send(Operation::OpenStructure { id }).await.unwrap();
    let count = match client
        .request(Operation::InquireElementPointer)
        .await
        .unwrap()
    {
        Reply::ElementPointer { position } => position,
        other => panic!("element pointer: {other:?}"),
    };
    let mut found = Vec::new();
    for element in 1..=count as i32 {
        let reply = client
            .request(Operation::InquireElementContent {
                structure: id,
                element,
            })
            .await
            .unwrap();
        match reply {
            Reply::ElementContent {
                element: Some(op), ..
            } => found.push(op),
            other => panic!("element {element} of {id}: {other:?}"),
        }
    }
    client.send(Operation::CloseStructure).await.unwrap();
    client.sync().await.unwrap();
    found
}

async fn structure_ids(client: &mut Client) -> Vec<i32> {
    match client
        .request(Operation::InquireStructureIdentifiers)
        .await
        .unwrap()
    {
        Reply::StructureIdentifiers { ids } => ids,
        other => panic!("structure identifiers: {other:?}"),
    }
}

const IDENTITY: Transform3 = Transform3 {
    rows: [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ],
};

async fn build_state(client: &mut Client) {
    let ops = vec![
        Operation::OpenStructure { id: 2 },
        numbered_polyline(20),
        Operation::CloseStructure,
        Operation::OpenStructure { id: 1 },
        numbered_polyline(10),
        Operation::ExecuteStructure { id: 2 },
        Operation::CloseStructure,
        Operation::OpenWorkstation {
            id: 1,
            kind: phigs_client::protocol::WorkstationType::Offscreen {
                width: 32,
                height: 32,
            },
        },
        Operation::SetColourRepresentation {
            workstation: 1,
            index: 9,
            colour: [0.25, 0.5, 0.75],
        },
        Operation::PostStructure {
            workstation: 1,
            structure: 1,
            priority: 0.5,
        },
        Operation::NodeCreate {
            id: 5,
            father: 0,
            name: "arm".into(),
            kind: NodeKindSpec::Joint {
                translational: false,
                limits: [-1.0, 1.0],
            },
            initial: IDENTITY,
        },
        Operation::NodeSetDof { id: 5, value: 0.5 },
    ];
    for op in ops {
        client.send(op).await.unwrap();
    }
    let answers = client.sync().await.unwrap();
    assert!(answers.is_empty(), "{answers:?}");
}

async fn check_state(client: &mut Client) {
    assert!(structure_ids(client).await.starts_with(&[1, 2]));
    assert_eq!(
        elements(client, 1).await,
        vec![numbered_polyline(10), Operation::ExecuteStructure { id: 2 }]
    );
    assert_eq!(elements(client, 2).await, vec![numbered_polyline(20)]);
    let colour = client
        .request(Operation::InquireRepresentation {
            workstation: 1,
            table: TableKind::Colour,
            index: 9,
            returned: ReturnedValues::Set,
        })
        .await
        .unwrap();
    match colour {
        Reply::Representation { representation, .. } => assert_eq!(
            representation,
            phigs_client::protocol::Representation::Colour([0.25, 0.5, 0.75])
        ),
        other => panic!("colour 9: {other:?}"),
    }
    let posted = client
        .request(Operation::InquirePostedStructures { workstation: 1 })
        .await
        .unwrap();
    assert!(format!("{posted:?}").contains("structure: 1"), "{posted:?}");
    match client
        .request(Operation::InquireNode { id: 5 })
        .await
        .unwrap()
    {
        Reply::Node { name, dof, .. } => {
            assert_eq!(name, "arm");
            assert_eq!(dof, Some(0.5));
        }
        other => panic!("node 5: {other:?}"),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn restart_keeps_structures_hierarchy_and_workstation_tables() {
    let state = tempfile::tempdir().unwrap();
    {
        let daemon = kept_daemon(state.path(), "batch");
        let mut client = daemon.client(&daemon.unix).await;
        build_state(&mut client).await;
        check_state(&mut client).await;
    }
    // Recovered from the journal alone, which the recovery then folds into
    // a snapshot; a second restart recovers from that snapshot.
    for _ in 0..2 {
        let daemon = kept_daemon(state.path(), "batch");
        let mut client = daemon.client(&daemon.unix).await;
        check_state(&mut client).await;
    }
    assert!(state.path().join(SNAPSHOT_FILE).exists());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn admin_snapshot_then_journal_both_recover() {
    let state = tempfile::tempdir().unwrap();
    {
        let daemon = kept_daemon(state.path(), "always");
        let mut client = daemon.client(&daemon.unix).await;
        build_state(&mut client).await;
        // A structure left open across the snapshot: the edits after it
        // go on at the element pointer the snapshot kept.
        for op in [
            Operation::OpenStructure { id: 3 },
            numbered_polyline(1),
            numbered_polyline(3),
            Operation::SetElementPointer { position: 1 },
            Operation::SetEditMode {
                mode: EditMode::Insert,
            },
        ] {
            client.send(op).await.unwrap();
        }
        match client.request(Operation::AdminSnapshot).await.unwrap() {
            Reply::SnapshotWritten { operations, bytes } => {
                assert!(operations > 10, "{operations} operations");
                assert!(bytes > 24, "{bytes} bytes");
            }
            other => panic!("snapshot: {other:?}"),
        }
        client.send(numbered_polyline(2)).await.unwrap();
        client.send(Operation::CloseStructure).await.unwrap();
        client.sync().await.unwrap();
    }
    let daemon = kept_daemon(state.path(), "always");
    let mut client = daemon.client(&daemon.unix).await;
    check_state(&mut client).await;
    assert_eq!(
        elements(&mut client, 3).await,
        vec![
            numbered_polyline(1),
            numbered_polyline(2),
            numbered_polyline(3)
        ]
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn admin_snapshot_without_a_state_dir_is_refused() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = daemon.client(&daemon.unix).await;
    let error = client.request(Operation::AdminSnapshot).await.unwrap_err();
    assert!(error.to_string().contains("9010"), "{error}");
}

/// Writes structure 1 with `edits` numbered polylines, each batch its own
/// journal record, and stops the daemon.
async fn journal_of(state: &Path, edits: u32) {
    let daemon = kept_daemon(state, "always");
    let mut client = daemon.client(&daemon.unix).await;
    client
        .send(Operation::OpenStructure { id: 1 })
        .await
        .unwrap();
    for n in 1..=edits {
        client.send(numbered_polyline(n)).await.unwrap();
    }
    client.send(Operation::CloseStructure).await.unwrap();
    client.sync().await.unwrap();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_truncated_journal_tail_is_ignored() {
    let state = tempfile::tempdir().unwrap();
    journal_of(state.path(), 5).await;
    let journal = state.path().join(JOURNAL_FILE);
    let whole = fs::metadata(&journal).unwrap().len();
    // The close_structure record is the last one; cut into the one before
    // it, the fifth polyline, by 3 bytes past its end.
    let file = OpenOptions::new().write(true).open(&journal).unwrap();
    let close_record = 8 + 8 + 4; // header, session, variant index
    file.set_len(whole - close_record - 3).unwrap();
    drop(file);
    let daemon = kept_daemon(state.path(), "always");
    let mut client = daemon.client(&daemon.unix).await;
    let expected: Vec<Operation> = (1..=4).map(numbered_polyline).collect();
    assert_eq!(elements(&mut client, 1).await, expected);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_corrupt_record_stops_the_replay_there() {
    let state = tempfile::tempdir().unwrap();
    journal_of(state.path(), 5).await;
    let journal = state.path().join(JOURNAL_FILE);
    let mut bytes = fs::read(&journal).unwrap();
    // Records: open_structure, then the polylines, each the same size.
    let header = 16;
    let first = 8 + u32::from_le_bytes(bytes[header..header + 4].try_into().unwrap()) as usize;
    let polyline = 8 + u32::from_le_bytes(
        bytes[header + first..header + first + 4]
            .try_into()
            .unwrap(),
    ) as usize;
    // Flip a byte inside the third polyline's payload.
    let third = header + first + 2 * polyline;
    bytes[third + polyline - 2] ^= 0x55;
    fs::write(&journal, &bytes).unwrap();
    let daemon = kept_daemon(state.path(), "always");
    let mut client = daemon.client(&daemon.unix).await;
    let expected: Vec<Operation> = (1..=2).map(numbered_polyline).collect();
    assert_eq!(elements(&mut client, 1).await, expected);
}
