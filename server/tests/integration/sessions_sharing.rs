//! Sessions sharing one server: editors and a follower, a client killed in
//! the middle of a batch, a held structure, atomic batches.

use std::collections::BTreeMap;
use std::time::Duration;

use phigs_client::protocol::handshake::{HandshakeReply, Hello, MAGIC};
use phigs_client::protocol::{
    frame, io as wire, Batch, ClientMessage, ErrorCode, Event, Operation, Reply, ServerMessage,
    Topic, WorkstationType, PROTOCOL_VERSION,
};
use phigs_client::{Client, ClientError, ServerAddr};
use phigs_server::render::BackendChoice;
use tokio::io::AsyncWriteExt;

use crate::support::Daemon;

/// The structures of a server, as the structure part of its
/// `inquire_server_state`: identifier to element operations.
pub type StructureView = BTreeMap<i32, Vec<Operation>>;

pub fn polyline(x: f32) -> Operation {
    Operation::Polyline3 {
        points: vec![[x, 0.0, 0.0], [x, 1.0, 0.0]].into(),
    }
}

/// The structure part of the server state `client` inquires.
pub async fn store_view(client: &mut Client) -> StructureView {
    let Reply::ServerState { operations } =
        client.request(Operation::InquireServerState).await.unwrap()
    else {
        panic!("inquire_server_state answers with the server state");
    };
    let mut view = StructureView::new();
    let mut open = None;
    for op in operations {
        match op {
            Operation::OpenStructure { id } => {
                view.entry(id).or_default();
                open = Some(id);
            }
            Operation::CloseStructure => open = None,
            op => {
                if let Some(id) = open {
                    view.entry(id).or_default().push(op);
                }
            }
        }
    }
    view
}

/// The elements of structure `id`, by `inquire_element_content`.
async fn fetch_structure(client: &mut Client, id: i32) -> Vec<Operation> {
    let mut elements = Vec::new();
    for position in 1.. {
        let op = Operation::InquireElementContent {
            structure: id,
            element: position,
        };
        match client.request(op).await {
            Ok(Reply::ElementContent {
                element: Some(element),
            }) => elements.push(element),
            _ => break,
        }
    }
    elements
}

/// Applies the events `follower` has received to `view`, fetching the
/// contents of the changed structures; returns the sessions named as
/// their authors.
async fn follow(follower: &mut Client, view: &mut StructureView) -> Vec<u64> {
    follower.sync().await.unwrap();
    let mut authors = Vec::new();
    for event in follower.take_events() {
        if let Event::StructuresChanged {
            by,
            changed,
            deleted,
        } = event
        {
            authors.push(by);
            for id in deleted {
                view.remove(&id);
            }
            for id in changed {
                let elements = fetch_structure(follower, id).await;
                view.insert(id, elements);
            }
        }
    }
    authors
}

#[tokio::test]
async fn a_follower_of_two_editors_ends_with_the_store() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut first = daemon.client(&daemon.unix).await;
    let mut second = daemon.client(&daemon.tcp).await;
    let mut follower = daemon.client(&daemon.unix).await;
    let editors = [first.welcome().session_id, second.welcome().session_id];

    // Something exists before the follower joins: it learns it from the
    // server state.
    for op in [
        Operation::OpenStructure { id: 30 },
        polyline(0.3),
        Operation::CloseStructure,
    ] {
        first.send(op).await.unwrap();
    }
    first.sync().await.unwrap();
    let mut view = store_view(&mut follower).await;
    follower
        .send(Operation::Subscribe {
            topics: vec![Topic::Structures],
        })
        .await
        .unwrap();
    follower.sync().await.unwrap();

    for round in 0..4 {
        let (a, b) = (10 + round % 2, 20 + round % 2);
        let first_edits = async {
            for op in [
                Operation::OpenStructure { id: a },
                polyline(round as f32),
                Operation::ExecuteStructure { id: 30 },
                Operation::CloseStructure,
            ] {
                first.send(op).await.unwrap();
            }
            first.sync().await.unwrap()
        };
        let second_edits = async {
            for op in [
                Operation::OpenStructure { id: b },
                polyline(round as f32 + 0.5),
                Operation::DeleteElement,
                polyline(round as f32 + 0.25),
                Operation::CloseStructure,
            ] {
                second.send(op).await.unwrap();
            }
            second.sync().await.unwrap()
        };
        let (first_errors, second_errors) = tokio::join!(first_edits, second_edits);
        assert!(first_errors.is_empty() && second_errors.is_empty());
        for by in follow(&mut follower, &mut view).await {
            assert!(editors.contains(&by), "events name the editor: {by}");
        }
    }
    second
        .send(Operation::DeleteStructure { id: 21 })
        .await
        .unwrap();
    first
        .send(Operation::EmptyStructure { id: 30 })
        .await
        .unwrap();
    second.sync().await.unwrap();
    first.sync().await.unwrap();
    follow(&mut follower, &mut view).await;

    let store = store_view(&mut first).await;
    assert_eq!(view, store);
    assert!(!store.contains_key(&21) && store[&30].is_empty() && store[&10].len() == 4);
}

/// A session connected by hand, to write frames as a client never would.
async fn raw_session(addr: &ServerAddr) -> tokio::net::UnixStream {
    let ServerAddr::Unix(path) = addr else {
        panic!("a Unix socket address");
    };
    let mut stream = tokio::net::UnixStream::connect(path).await.unwrap();
    stream.write_all(&MAGIC).await.unwrap();
    let hello = Hello {
        protocol_version: PROTOCOL_VERSION,
        token: None,
        client_name: "raw".to_owned(),
    };
    wire::write_message(&mut stream, &hello).await.unwrap();
    let reply: HandshakeReply = wire::read_message(&mut stream, 1 << 20)
        .await
        .unwrap()
        .unwrap();
    assert!(matches!(reply, HandshakeReply::Welcome(_)));
    stream
}

fn batch_frame(first_seq: u64, ops: Vec<Operation>) -> Vec<u8> {
    let mut out = Vec::new();
    frame::encode_frame(&ClientMessage::Batch(Batch { first_seq, ops }), &mut out).unwrap();
    out
}

#[tokio::test]
async fn a_client_killed_mid_batch_loses_nothing_complete_and_lets_go_of_its_structure() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut raw = raw_session(&daemon.unix).await;
    raw.write_all(&batch_frame(
        1,
        vec![
            Operation::OpenStructure { id: 5 },
            polyline(0.1),
            Operation::Sync,
        ],
    ))
    .await
    .unwrap();
    let synced: ServerMessage = wire::read_message(&mut raw, 1 << 20)
        .await
        .unwrap()
        .unwrap();
    assert_eq!(
        synced,
        ServerMessage::Reply {
            seq: 3,
            reply: Reply::Synced
        }
    );
    raw.write_all(&batch_frame(4, vec![polyline(0.2), polyline(0.3)]))
        .await
        .unwrap();
    // Then the start of a frame that never ends: a header announcing 1000
    // bytes and a few of them.
    let partial = batch_frame(6, vec![polyline(0.4)]);
    let mut torn = 1000u32.to_le_bytes().to_vec();
    torn.extend_from_slice(&partial[4..20]);
    raw.write_all(&torn).await.unwrap();
    drop(raw);

    let mut other = daemon.client(&daemon.tcp).await;
    let deadline = tokio::time::Instant::now() + Duration::from_secs(10);
    loop {
        other
            .send(Operation::OpenStructure { id: 5 })
            .await
            .unwrap();
        let answers = other.sync().await.unwrap();
        if answers.is_empty() {
            break;
        }
        assert_eq!(
            answers[0].outcome.as_ref().unwrap_err().code,
            ErrorCode::STRUCTURE_OPEN_ELSEWHERE
        );
        assert!(
            tokio::time::Instant::now() < deadline,
            "structure 5 stays open"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    other.send(Operation::CloseStructure).await.unwrap();
    other.sync().await.unwrap();
    let store = store_view(&mut other).await;
    assert_eq!(
        store[&5],
        vec![polyline(0.1), polyline(0.2), polyline(0.3)],
        "every complete operation applied, the partial frame dropped whole"
    );
}

#[tokio::test]
async fn a_held_structure_is_refused_naming_its_holder() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut holder = daemon.client(&daemon.unix).await;
    let mut other = daemon.client(&daemon.unix).await;
    holder
        .send(Operation::OpenStructure { id: 7 })
        .await
        .unwrap();
    holder.sync().await.unwrap();
    other
        .send(Operation::OpenStructure { id: 7 })
        .await
        .unwrap();
    let answers = other.sync().await.unwrap();
    let error = answers[0].outcome.as_ref().unwrap_err();
    assert_eq!(error.code, ErrorCode::STRUCTURE_OPEN_ELSEWHERE);
    let holder_id = holder.welcome().session_id;
    assert!(
        error.message.contains(&format!("session {holder_id}")),
        "{}",
        error.message
    );
}

#[tokio::test]
async fn a_failing_atomic_batch_changes_nothing_and_nobody_hears_of_it() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut editor = daemon.client(&daemon.unix).await;
    let mut watcher = daemon.client(&daemon.unix).await;
    for op in [
        Operation::OpenStructure { id: 1 },
        polyline(0.1),
        Operation::CloseStructure,
        Operation::OpenStructure { id: 2 },
        polyline(0.2),
        Operation::CloseStructure,
        Operation::OpenWorkstation {
            id: 1,
            kind: WorkstationType::Offscreen {
                width: 32,
                height: 32,
            },
        },
    ] {
        editor.send(op).await.unwrap();
    }
    editor.sync().await.unwrap();
    watcher
        .send(Operation::Subscribe {
            topics: vec![Topic::Structures, Topic::Workstations],
        })
        .await
        .unwrap();
    watcher.sync().await.unwrap();
    let before = store_view(&mut editor).await;

    let seqs = editor
        .send_atomic([
            Operation::OpenStructure { id: 1 },
            polyline(0.5),
            Operation::InquireElementPointer,
            Operation::EmptyStructure { id: 2 },
            Operation::DeleteStructure { id: 3 },
            Operation::PostStructure {
                workstation: 1,
                structure: 1,
                priority: 0.5,
            },
            // Refused: workstation 9 is not open.
            Operation::PostStructure {
                workstation: 9,
                structure: 1,
                priority: 0.5,
            },
            Operation::InquireOpenStructure,
        ])
        .await
        .unwrap();
    let answers = editor.sync().await.unwrap();
    let codes: Vec<(u64, ErrorCode)> = answers
        .iter()
        .map(|a| (a.seq, a.outcome.as_ref().unwrap_err().code))
        .collect();
    let at = |i: u64| seqs.start + i;
    assert_eq!(
        codes,
        vec![
            (at(2), ErrorCode::ROLLED_BACK),
            (at(6), ErrorCode::WS_NOT_OPEN),
            (at(7), ErrorCode::ROLLED_BACK),
        ]
    );
    assert_eq!(store_view(&mut editor).await, before);
    let open = editor
        .request(Operation::InquireOpenStructure)
        .await
        .unwrap();
    assert_eq!(open, Reply::OpenStructure { id: None });
    let posted = editor
        .request(Operation::InquirePostedStructures { workstation: 1 })
        .await
        .unwrap();
    assert_eq!(
        posted,
        Reply::PostedStructures {
            workstation: 1,
            posted: vec![]
        }
    );
    watcher.sync().await.unwrap();
    assert_eq!(watcher.take_events(), vec![], "nothing of it is seen");

    // The same batch without the refused operation commits, in one event
    // per object.
    let answers = editor
        .atomic([
            Operation::OpenStructure { id: 1 },
            polyline(0.5),
            Operation::CloseStructure,
            Operation::EmptyStructure { id: 2 },
            Operation::PostStructure {
                workstation: 1,
                structure: 1,
                priority: 0.5,
            },
        ])
        .await
        .unwrap();
    assert!(answers.is_empty());
    watcher.sync().await.unwrap();
    let by = editor.welcome().session_id;
    assert_eq!(
        watcher.take_events(),
        vec![
            Event::StructuresChanged {
                by,
                changed: vec![1, 2],
                deleted: vec![],
            },
            Event::WorkstationChanged {
                by: Some(by),
                workstation: 1,
                change: phigs_client::protocol::WorkstationChange::Updated,
            },
        ]
    );
}

#[tokio::test]
async fn an_atomic_batch_may_not_hold_what_cannot_be_undone() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut editor = daemon.client(&daemon.unix).await;
    let result = editor
        .atomic([Operation::OpenStructure { id: 1 }, Operation::AdminSnapshot])
        .await;
    let Err(ClientError::Phigs(error)) = result else {
        panic!("refused: {result:?}");
    };
    assert_eq!(error.code, ErrorCode::BAD_ARGUMENT);
    assert!(store_view(&mut editor).await.is_empty());
}
