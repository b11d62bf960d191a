//! A session's outgoing queue, counted in encoded bytes.
//!
//! The actor and the render thread put messages in with [`Outbound::send`],
//! which never blocks; the session's writer task takes them out, already
//! encoded as frames, with [`OutboundReceiver::take`]. Replies and errors
//! are always queued. Events are queued while the session's pending bytes
//! (queued plus being written) stay within the limit; past it they are
//! coalesced into the latest state of each object they are about, and once
//! the writer has brought the pending bytes below half the limit an
//! [`Event::Lagged`] is queued, followed by the coalesced events. The
//! session's read loop waits in [`Outbound::ready_for_requests`] while the
//! pending bytes are over the limit (so a client that does not read its
//! answers stops being read: TCP backpressure) or while it already has
//! [`MAX_BATCHES_WAITING`] batches waiting for the actor (so one session
//! cannot fill the actor's queue and starve the others).

use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use phigs_protocol::{frame, Event, ServerMessage, WorkstationChange};
use tokio::sync::Notify;

/// Batches a session may have waiting for the actor at once.
pub const MAX_BATCHES_WAITING: usize = 2;
/// Capacity a drained buffer keeps; a larger one is given back.
const KEPT_CAPACITY: usize = 1 << 20;

/// Where the actor and the render thread send a session's messages.
/// Cloning gives another sender to the same queue; the writer ends once
/// every sender is gone and the queue is written.
pub struct Outbound {
    shared: Arc<Shared>,
}

/// The writer's end of a session's queue.
pub struct OutboundReceiver {
    shared: Arc<Shared>,
}

struct Shared {
    state: Mutex<State>,
    /// Wakes the writer: bytes queued, or the last sender gone.
    writer: Notify,
    /// Wakes the read loop: bytes written, a batch done, the writer gone.
    reader: Notify,
    /// `max_pending_bytes`.
    limit: u64,
}

#[derive(Default)]
struct State {
    /// Encoded frames not yet taken by the writer.
    queued: Vec<u8>,
    /// Bytes the writer has taken and not yet reported written.
    writing: u64,
    senders: usize,
    /// The writer is gone: nothing more is queued.
    closed: bool,
    /// The events coalesced since the queue went over the limit.
    lag: Option<Coalesced>,
    batches_waiting: usize,
}

impl State {
    fn pending(&self) -> u64 {
        self.queued.len() as u64 + self.writing
    }

    fn push(&mut self, message: &ServerMessage) {
        if let Err(error) = frame::encode_frame(message, &mut self.queued) {
            tracing::error!(%error, "cannot encode a message");
        }
    }

    /// Queues the notice and the coalesced events, if lagging and below
    /// half the limit.
    fn flush_lag_below(&mut self, limit: u64) -> bool {
        if self.pending() >= limit / 2 {
            return false;
        }
        let Some(lag) = self.lag.take() else {
            return false;
        };
        self.push(&ServerMessage::Event(Event::Lagged {
            coalesced: lag.count,
        }));
        for event in lag.into_events() {
            self.push(&ServerMessage::Event(event));
        }
        true
    }
}

/// A new queue whose events are coalesced past `max_pending_bytes`.
pub fn outbound(max_pending_bytes: u64) -> (Outbound, OutboundReceiver) {
    let shared = Arc::new(Shared {
        state: Mutex::new(State {
            senders: 1,
            ..State::default()
        }),
        writer: Notify::new(),
        reader: Notify::new(),
        limit: max_pending_bytes,
    });
    (
        Outbound {
            shared: Arc::clone(&shared),
        },
        OutboundReceiver { shared },
    )
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl Outbound {
    /// Queues `message`; an event past the limit is coalesced instead.
    /// Never blocks; a message for a session whose writer is gone is
    /// dropped, having nobody left to read it.
    pub fn send(&self, message: ServerMessage) {
        let mut state = self.shared.lock();
        if state.closed {
            return;
        }
        match message {
            ServerMessage::Event(event) if Coalesced::takes(&event) => {
                if let Some(lag) = state.lag.as_mut() {
                    lag.merge(event);
                    return;
                }
                let before = state.queued.len();
                state.push(&ServerMessage::Event(event.clone()));
                if state.pending() > self.shared.limit {
                    state.queued.truncate(before);
                    let mut lag = Coalesced::default();
                    lag.merge(event);
                    state.lag = Some(lag);
                    state.flush_lag_below(self.shared.limit);
                }
            }
            message => state.push(&message),
        }
        drop(state);
        self.shared.writer.notify_one();
    }

    /// Bytes queued or being written to the session.
    pub fn pending_bytes(&self) -> u64 {
        self.shared.lock().pending()
    }

    /// Counts a batch the session hands to the actor.
    pub fn batch_queued(&self) {
        self.shared.lock().batches_waiting += 1;
    }

    /// Counts a batch the actor has finished.
    pub fn batch_done(&self) {
        let mut state = self.shared.lock();
        state.batches_waiting = state.batches_waiting.saturating_sub(1);
        drop(state);
        self.shared.reader.notify_waiters();
    }

    /// Waits until the session may hand the actor another batch: its
    /// pending bytes within the limit and fewer than
    /// [`MAX_BATCHES_WAITING`] batches waiting. Returns at once once the
    /// writer is gone.
    pub async fn ready_for_requests(&self) {
        loop {
            let notified = self.shared.reader.notified();
            tokio::pin!(notified);
            notified.as_mut().enable();
            {
                let state = self.shared.lock();
                if state.closed
                    || (state.pending() <= self.shared.limit
                        && state.batches_waiting < MAX_BATCHES_WAITING)
                {
                    return;
                }
            }
            notified.await;
        }
    }
}

impl Clone for Outbound {
    fn clone(&self) -> Self {
        self.shared.lock().senders += 1;
        Self {
            shared: Arc::clone(&self.shared),
        }
    }
}

impl Drop for Outbound {
    fn drop(&mut self) {
        let mut state = self.shared.lock();
        state.senders -= 1;
        let last = state.senders == 0;
        drop(state);
        if last {
            self.shared.writer.notify_one();
        }
    }
}

impl std::fmt::Debug for Outbound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Outbound")
            .field("pending_bytes", &self.pending_bytes())
            .finish()
    }
}

impl OutboundReceiver {
    /// Waits for queued frames and moves them into `buf` (cleared first);
    /// false once every sender is gone and nothing is left. Call
    /// [`OutboundReceiver::written`] once they are written.
    pub async fn take(&self, buf: &mut Vec<u8>) -> bool {
        buf.clear();
        if buf.capacity() > KEPT_CAPACITY {
            *buf = Vec::new();
        }
        loop {
            {
                let mut state = self.shared.lock();
                if !state.queued.is_empty() {
                    std::mem::swap(&mut state.queued, buf);
                    state.writing = buf.len() as u64;
                    return true;
                }
                if state.senders == 0 {
                    return false;
                }
            }
            self.shared.writer.notified().await;
        }
    }

    /// Reports the frames last taken written: their bytes are no longer
    /// pending, and coalesced events follow a lag notice once the pending
    /// bytes are below half the limit.
    pub fn written(&self) {
        let mut state = self.shared.lock();
        state.writing = 0;
        let flushed = state.flush_lag_below(self.shared.limit);
        drop(state);
        if flushed {
            self.shared.writer.notify_one();
        }
        self.shared.reader.notify_waiters();
    }
}

impl Drop for OutboundReceiver {
    fn drop(&mut self) {
        let mut state = self.shared.lock();
        state.closed = true;
        state.queued = Vec::new();
        state.lag = None;
        drop(state);
        self.shared.reader.notify_waiters();
    }
}

/// Events merged into the latest state of their objects.
#[derive(Default)]
struct Coalesced {
    /// Events merged.
    count: u64,
    /// Per structure: who changed it last, and whether it is deleted.
    structures: BTreeMap<i32, (u64, bool)>,
    /// Per workstation: who changed it last, and the change.
    workstations: BTreeMap<i32, (Option<u64>, WorkstationChange)>,
    /// Nodes changed, by who changed them.
    nodes: BTreeMap<Option<u64>, BTreeSet<i32>>,
    /// Sessions joining and leaving, and picks, in order.
    in_order: Vec<Event>,
}

impl Coalesced {
    /// Whether `event` may be coalesced (a notice that a connection closes
    /// or that its own window changed may not).
    fn takes(event: &Event) -> bool {
        matches!(
            event,
            Event::NodesChanged { .. }
                | Event::StructuresChanged { .. }
                | Event::WorkstationChanged { .. }
                | Event::SessionJoined { .. }
                | Event::SessionLeft { .. }
                | Event::Pick { .. }
        )
    }

    fn merge(&mut self, event: Event) {
        self.count += 1;
        match event {
            Event::StructuresChanged {
                by,
                changed,
                deleted,
            } => {
                for id in changed {
                    self.structures.insert(id, (by, false));
                }
                for id in deleted {
                    self.structures.insert(id, (by, true));
                }
            }
            Event::WorkstationChanged {
                by,
                workstation,
                change,
            } => {
                let merged = match (self.workstations.get(&workstation), change) {
                    (Some(&(_, kept @ WorkstationChange::Opened)), WorkstationChange::Updated) => {
                        kept
                    }
                    (_, change) => change,
                };
                self.workstations.insert(workstation, (by, merged));
            }
            Event::NodesChanged { by, nodes } => {
                self.nodes.entry(by).or_default().extend(nodes);
            }
            other => self.in_order.push(other),
        }
    }

    /// The latest state: sessions and picks in order, then structures by
    /// who changed them, workstations and nodes.
    fn into_events(self) -> Vec<Event> {
        let mut events = self.in_order;
        let mut by_session: BTreeMap<u64, (Vec<i32>, Vec<i32>)> = BTreeMap::new();
        for (id, (by, deleted)) in self.structures {
            let (changed, gone) = by_session.entry(by).or_default();
            if deleted {
                gone.push(id);
            } else {
                changed.push(id);
            }
        }
        events.extend(by_session.into_iter().map(|(by, (changed, deleted))| {
            Event::StructuresChanged {
                by,
                changed,
                deleted,
            }
        }));
        events.extend(
            self.workstations
                .into_iter()
                .map(|(workstation, (by, change))| Event::WorkstationChanged {
                    by,
                    workstation,
                    change,
                }),
        );
        events.extend(
            self.nodes
                .into_iter()
                .map(|(by, nodes)| Event::NodesChanged {
                    by,
                    nodes: nodes.into_iter().collect(),
                }),
        );
        events
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use phigs_protocol::{codec, Reply};

    fn decode_all(mut bytes: &[u8]) -> Vec<ServerMessage> {
        let mut messages = Vec::new();
        while !bytes.is_empty() {
            let len = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as usize;
            messages.push(codec::decode(&bytes[4..4 + len]).expect("a frame the queue encoded"));
            bytes = &bytes[4 + len..];
        }
        messages
    }

    fn changed(by: u64, id: i32) -> ServerMessage {
        ServerMessage::Event(Event::StructuresChanged {
            by,
            changed: vec![id],
            deleted: vec![],
        })
    }

    fn reply(seq: u64) -> ServerMessage {
        ServerMessage::Reply {
            seq,
            reply: Reply::Synced,
        }
    }

    #[tokio::test]
    async fn replies_pass_the_limit_events_coalesce_and_follow_a_lag_notice() {
        let one_event = {
            let mut buf = Vec::new();
            frame::encode_frame(&changed(1, 1), &mut buf).unwrap();
            buf.len() as u64
        };
        let (tx, rx) = outbound(3 * one_event);
        for id in [1, 2, 3] {
            tx.send(changed(1, id));
        }
        // Over the limit: these three coalesce into the latest state of 2
        // and 4; the replies are queued regardless.
        tx.send(changed(1, 4));
        tx.send(reply(7));
        tx.send(changed(2, 2));
        tx.send(ServerMessage::Event(Event::StructuresChanged {
            by: 2,
            changed: vec![],
            deleted: vec![4],
        }));
        tx.send(reply(8));
        assert!(tx.pending_bytes() > 3 * one_event);

        let mut buf = Vec::new();
        assert!(rx.take(&mut buf).await);
        let first = decode_all(&buf);
        assert_eq!(
            first,
            vec![
                changed(1, 1),
                changed(1, 2),
                changed(1, 3),
                reply(7),
                reply(8)
            ]
        );
        rx.written();
        assert!(rx.take(&mut buf).await);
        assert_eq!(
            decode_all(&buf),
            vec![
                ServerMessage::Event(Event::Lagged { coalesced: 3 }),
                ServerMessage::Event(Event::StructuresChanged {
                    by: 2,
                    changed: vec![2],
                    deleted: vec![4],
                }),
            ]
        );
        rx.written();
        drop(tx);
        assert!(!rx.take(&mut buf).await, "the writer ends with its senders");
    }

    #[tokio::test]
    async fn the_reader_waits_while_over_the_limit_or_two_batches_wait() {
        let (tx, rx) = outbound(8);
        tx.send(reply(1));
        let waiting = tokio::time::timeout(
            std::time::Duration::from_millis(20),
            tx.ready_for_requests(),
        );
        assert!(waiting.await.is_err(), "over the limit: wait");
        let mut buf = Vec::new();
        assert!(rx.take(&mut buf).await);
        rx.written();
        tx.ready_for_requests().await;

        tx.batch_queued();
        tx.batch_queued();
        let waiting = tokio::time::timeout(
            std::time::Duration::from_millis(20),
            tx.ready_for_requests(),
        );
        assert!(waiting.await.is_err(), "two batches waiting: wait");
        tx.batch_done();
        tx.ready_for_requests().await;
    }

    #[test]
    fn nothing_is_queued_once_the_writer_is_gone() {
        let (tx, rx) = outbound(1 << 20);
        drop(rx);
        tx.send(reply(1));
        assert_eq!(tx.pending_bytes(), 0);
    }

    #[test]
    fn an_opened_workstation_stays_opened_when_later_updated() {
        let mut lag = Coalesced::default();
        for change in [WorkstationChange::Opened, WorkstationChange::Updated] {
            lag.merge(Event::WorkstationChanged {
                by: Some(1),
                workstation: 3,
                change,
            });
        }
        lag.merge(Event::NodesChanged {
            by: None,
            nodes: vec![5, 2],
        });
        lag.merge(Event::NodesChanged {
            by: None,
            nodes: vec![2, 9],
        });
        assert_eq!(lag.count, 4);
        assert_eq!(
            lag.into_events(),
            vec![
                Event::WorkstationChanged {
                    by: Some(1),
                    workstation: 3,
                    change: WorkstationChange::Opened,
                },
                Event::NodesChanged {
                    by: None,
                    nodes: vec![2, 5, 9],
                },
            ]
        );
    }
}
