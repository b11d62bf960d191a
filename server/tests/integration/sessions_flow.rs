//! Backpressure and fairness: a subscriber that does not read is coalesced,
//! not disconnected, and slows nobody; a flooding session does not starve
//! another.

use std::collections::BTreeSet;
use std::time::{Duration, Instant};

use phigs_client::protocol::{Event, Operation, Topic};
use phigs_server::render::BackendChoice;

use crate::sessions_sharing::polyline;
use crate::support::Daemon;

/// Structures each editing batch touches.
const STRUCTURES: i32 = 100;

#[tokio::test]
async fn a_slow_subscriber_gets_lagged_and_coalesced_events_and_slows_nobody() {
    let daemon = Daemon::start_with(BackendChoice::Cpu, |command| {
        command.arg("--max-pending-bytes").arg("4096");
    });
    let mut slow = daemon.client(&daemon.unix).await;
    slow.send(Operation::Subscribe {
        topics: vec![Topic::Structures],
    })
    .await
    .unwrap();
    slow.sync().await.unwrap();

    // Each batch changes every structure: one event of some 420 bytes,
    // 800 kB in all, more than the socket buffers hold, so the subscriber's
    // queue passes its 4 kB limit.
    let mut editor = daemon.client(&daemon.unix).await;
    let batches = 2000;
    let started = Instant::now();
    for _ in 0..batches {
        for id in 1..=STRUCTURES {
            editor.send(Operation::OpenStructure { id }).await.unwrap();
            editor.send(polyline(0.5)).await.unwrap();
            editor.send(Operation::CloseStructure).await.unwrap();
        }
        editor.flush().await.unwrap();
    }
    assert!(editor.sync().await.unwrap().is_empty());
    let editing = started.elapsed();
    let started = Instant::now();
    editor.sync().await.unwrap();
    assert!(
        started.elapsed() < Duration::from_secs(1),
        "the editor's syncs complete while the subscriber is behind"
    );
    assert!(editing < Duration::from_secs(120), "{editing:?}");

    // The subscriber reads at last: still connected, with fewer events
    // than batches, and a lag notice followed by the latest state: every
    // structure changed.
    slow.sync().await.unwrap();
    let events = slow.take_events();
    let lagged = events
        .iter()
        .rposition(|event| matches!(event, Event::Lagged { .. }))
        .expect("a lag notice");
    let Event::Lagged { coalesced } = events[lagged] else {
        unreachable!()
    };
    assert!(coalesced > 0);
    let changes = events
        .iter()
        .filter(|event| matches!(event, Event::StructuresChanged { .. }))
        .count();
    assert!(changes < batches, "{changes} events for {batches} batches");
    let after: BTreeSet<i32> = events[lagged + 1..]
        .iter()
        .flat_map(|event| match event {
            Event::StructuresChanged { changed, .. } => changed.clone(),
            _ => Vec::new(),
        })
        .collect();
    assert_eq!(after, (1..=STRUCTURES).collect::<BTreeSet<i32>>());
    assert!(slow.sync().await.unwrap().is_empty());
}

#[tokio::test]
async fn a_flooding_session_does_not_starve_another() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut flooder = daemon.client(&daemon.unix).await;
    let mut other = daemon.client(&daemon.unix).await;
    let flood = tokio::spawn(async move {
        flooder
            .send(Operation::OpenStructure { id: 1 })
            .await
            .unwrap();
        for _ in 0..400 {
            for _ in 0..2000 {
                flooder.send(polyline(0.5)).await.unwrap();
            }
            flooder.flush().await.unwrap();
        }
        flooder.sync().await.unwrap();
        Instant::now()
    });
    // Let the flood fill the actor's way first.
    tokio::time::sleep(Duration::from_millis(200)).await;
    let mut slowest = Duration::ZERO;
    for _ in 0..20 {
        let started = Instant::now();
        other.sync().await.unwrap();
        slowest = slowest.max(started.elapsed());
    }
    let done = Instant::now();
    let flood_done = flood.await.unwrap();
    assert!(
        done < flood_done,
        "the other session's syncs complete while the flood goes on"
    );
    assert!(slowest < Duration::from_secs(1), "slowest sync {slowest:?}");
}
