//! SIGKILL of `phigsd --fsync always` during a flood of edits: every edit
//! a completed `sync` acknowledged is there after the restart, in order,
//! and nothing else is.

use std::time::{Duration, Instant};

use phigs_client::protocol::Operation;

use crate::durability_restart::{elements, kept_daemon, numbered_polyline};

/// Edits between two syncs.
const EDITS_PER_SYNC: u32 = 7;

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigkill_during_a_flood_loses_no_acknowledged_edit() {
    let state = tempfile::tempdir().unwrap();
    let daemon = kept_daemon(state.path(), "always");
    let mut client = daemon.client(&daemon.unix).await;
    client
        .send(Operation::OpenStructure { id: 1 })
        .await
        .unwrap();
    client.sync().await.unwrap();
    let started = Instant::now();
    let mut sent = 0;
    let mut acknowledged = 0;
    let mut daemon = Some(daemon);
    loop {
        for _ in 0..EDITS_PER_SYNC {
            sent += 1;
            if client.send(numbered_polyline(sent)).await.is_err() {
                break;
            }
        }
        if started.elapsed() > Duration::from_millis(600) && daemon.is_some() {
            // Killed with its edits in flight: some sent, not all synced.
            drop(daemon.take());
        }
        match client.sync().await {
            Ok(answers) => {
                assert!(answers.is_empty(), "{answers:?}");
                acknowledged = sent;
            }
            Err(_) => break,
        }
    }
    assert!(acknowledged > 0, "nothing was acknowledged before the kill");
    let daemon = kept_daemon(state.path(), "always");
    let mut client = daemon.client(&daemon.unix).await;
    let found = elements(&mut client, 1).await;
    eprintln!(
        "{sent} edits sent, {acknowledged} acknowledged, {} recovered",
        found.len()
    );
    assert!(
        found.len() as u32 >= acknowledged,
        "{} elements recovered, {acknowledged} acknowledged",
        found.len()
    );
    assert!(found.len() as u32 <= sent);
    let expected: Vec<Operation> = (1..=found.len() as u32).map(numbered_polyline).collect();
    assert_eq!(
        found, expected,
        "the recovered edits are not the sent ones in order"
    );
}
