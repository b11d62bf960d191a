//! The async client.

use std::collections::BTreeSet;
use std::ops::Range;
use std::pin::Pin;

use phigs_protocol::codec::{BatchEncoder, Pushed};
use phigs_protocol::handshake::{HandshakeReply, Hello, Welcome, MAGIC};
use phigs_protocol::{
    codec, frame, io as wire, Batch, ClientMessage, ErrorCode, Event, Image, ImageFormat,
    Operation, PhigsError, PostedStructure, Reply, ServerMessage, StructureStatus,
    PROTOCOL_VERSION,
};
use tokio::io::{AsyncRead, AsyncWrite, AsyncWriteExt, BufReader, ReadHalf, WriteHalf};

use crate::addr::ServerAddr;
use crate::error::ClientError;

/// Any byte stream a client can talk over.
pub trait Stream: AsyncRead + AsyncWrite + Send {}
impl<T: AsyncRead + AsyncWrite + Send> Stream for T {}

type BoxStream = Pin<Box<dyn Stream>>;

/// Largest server frame a client accepts (a 4096x4096 RGBA image is 64 MiB).
const MAX_INCOMING_FRAME: usize = 256 << 20;

/// How a client connects.
#[derive(Clone, Debug)]
pub struct ClientOptions {
    /// The server's token, when it needs one.
    pub token: Option<String>,
    /// A name for the server's logs.
    pub client_name: String,
    /// Operations gathered into one frame before it is sent. Larger batches
    /// mean fewer frames; `sync` and inquiries always send what is queued.
    pub batch_ops: usize,
}

impl Default for ClientOptions {
    fn default() -> Self {
        Self {
            token: None,
            client_name: "phigs-client".to_owned(),
            batch_ops: 4096,
        }
    }
}

/// What the server answered to one request.
#[derive(Clone, Debug, PartialEq)]
pub struct Answer {
    /// The request's sequence number (0 for a rejected frame, whose
    /// sequence numbers are unknown).
    pub seq: u64,
    /// The reply, or why the request was ignored.
    pub outcome: Result<Reply, PhigsError>,
}

/// An async connection to a Phigs server.
pub struct Client {
    reader: BufReader<ReadHalf<BoxStream>>,
    writer: WriteHalf<BoxStream>,
    welcome: Welcome,
    batch: BatchEncoder,
    batch_ops: usize,
    next_seq: u64,
    /// Requests sent that expect a reply and have not had one.
    awaiting: BTreeSet<u64>,
    /// Answers received and not yet handed out.
    answers: Vec<Answer>,
    /// Events received and not yet handed out.
    events: Vec<Event>,
    incoming: Vec<u8>,
    /// The atomic batch being gathered, if one is (see
    /// [`Client::begin_atomic`]).
    atomic: Option<Batch>,
}

impl Client {
    /// Connects to a server over TCP or a Unix socket.
    pub async fn connect(addr: &ServerAddr, options: ClientOptions) -> Result<Self, ClientError> {
        match addr {
            ServerAddr::Tcp(host_port) => {
                let stream = tokio::net::TcpStream::connect(host_port).await?;
                stream.set_nodelay(true)?;
                Self::over_stream(stream, options).await
            }
            ServerAddr::Unix(path) => {
                let stream = tokio::net::UnixStream::connect(path).await?;
                Self::over_stream(stream, options).await
            }
        }
    }

    /// Runs the handshake over an already connected stream.
    pub async fn over_stream<S>(stream: S, options: ClientOptions) -> Result<Self, ClientError>
    where
        S: AsyncRead + AsyncWrite + Send + 'static,
    {
        let boxed: BoxStream = Box::pin(stream);
        let (reader, mut writer) = tokio::io::split(boxed);
        let mut reader = BufReader::with_capacity(64 << 10, reader);
        let hello = Hello {
            protocol_version: PROTOCOL_VERSION,
            token: options.token,
            client_name: options.client_name,
        };
        let mut out = MAGIC.to_vec();
        frame::encode_frame(&hello, &mut out)?;
        writer.write_all(&out).await?;
        writer.flush().await?;
        let reply: HandshakeReply = wire::read_message(&mut reader, MAX_INCOMING_FRAME)
            .await?
            .ok_or(ClientError::Disconnected)?;
        let welcome = match reply {
            HandshakeReply::Welcome(welcome) => welcome,
            HandshakeReply::Refused { error } => return Err(ClientError::Refused(error)),
        };
        Ok(Self {
            reader,
            writer,
            welcome,
            batch: BatchEncoder::new(1),
            batch_ops: options.batch_ops.max(1),
            next_seq: 1,
            awaiting: BTreeSet::new(),
            answers: Vec::new(),
            events: Vec::new(),
            incoming: Vec::new(),
            atomic: None,
        })
    }

    /// What the server said in the handshake: version, session, limits.
    pub fn welcome(&self) -> &Welcome {
        &self.welcome
    }

    /// Queues `op` and returns its sequence number. The operation is sent
    /// when the batch is full or at the next flush, sync or inquiry; while
    /// an atomic batch is gathered, when that batch is committed.
    pub async fn send(&mut self, op: Operation) -> Result<u64, ClientError> {
        if let Some(atomic) = self.atomic.as_mut() {
            let seq = self.next_seq;
            self.next_seq += 1;
            if op.expects_reply() {
                self.awaiting.insert(seq);
            }
            atomic.ops.push(op);
            return Ok(seq);
        }
        let max = self.welcome.limits.max_frame_bytes as usize;
        if let Pushed::Full { .. } = self.push(&op, max)? {
            self.flush().await?;
            if let Pushed::Full { frame_bytes } = self.push(&op, max)? {
                return Err(ClientError::TooLarge {
                    operation: op.name(),
                    bytes: frame_bytes,
                    max,
                });
            }
        }
        let seq = self.next_seq;
        self.next_seq += 1;
        if op.expects_reply() {
            self.awaiting.insert(seq);
        }
        if self.batch.count() as usize >= self.batch_ops {
            self.flush().await?;
        }
        Ok(seq)
    }

    fn push(&mut self, op: &Operation, max: usize) -> Result<Pushed, ClientError> {
        Ok(self
            .batch
            .push_within(op, max)
            .map_err(frame::FrameError::from)?)
    }

    /// Sends every queued operation.
    pub async fn flush(&mut self) -> Result<(), ClientError> {
        if self.batch.count() == 0 {
            return Ok(());
        }
        let batch = std::mem::replace(&mut self.batch, BatchEncoder::new(self.next_seq));
        let frame = batch.finish()?;
        self.writer.write_all(&frame).await?;
        self.writer.flush().await?;
        Ok(())
    }

    /// Starts gathering an atomic batch: the operations sent from now on
    /// are held, and [`Client::commit_atomic`] sends them in one
    /// `AtomicBatch` frame, which the server applies all or none.
    /// Operations queued before are sent first. Nothing can wait for an
    /// answer while the batch is gathered (its operations have not been
    /// sent): `sync`, inquiries and another `begin_atomic` give
    /// [`ClientError::AtomicBatchOpen`].
    pub async fn begin_atomic(&mut self) -> Result<(), ClientError> {
        if self.atomic.is_some() {
            return Err(ClientError::AtomicBatchOpen);
        }
        self.flush().await?;
        self.atomic = Some(Batch {
            first_seq: self.next_seq,
            ops: Vec::new(),
        });
        Ok(())
    }

    /// Sends the atomic batch being gathered in one frame and returns the
    /// sequence numbers of its operations (empty, and nothing sent, when it
    /// has none or none is gathered). Its answers arrive like any others;
    /// [`Client::wait_for_atomic`] waits for them.
    pub async fn commit_atomic(&mut self) -> Result<Range<u64>, ClientError> {
        let Some(batch) = self.atomic.take() else {
            return Ok(self.next_seq..self.next_seq);
        };
        let seqs = batch.first_seq..self.next_seq;
        if batch.ops.is_empty() {
            return Ok(seqs);
        }
        let mut out = Vec::new();
        let max = self.welcome.limits.max_frame_bytes as usize;
        match frame::encode_frame(&ClientMessage::AtomicBatch(batch), &mut out) {
            Ok(()) if out.len() - frame::HEADER_LEN <= max => {}
            Ok(()) => {
                self.forget(seqs);
                return Err(ClientError::TooLarge {
                    operation: "atomic_batch",
                    bytes: out.len() - frame::HEADER_LEN,
                    max,
                });
            }
            Err(error) => {
                self.forget(seqs);
                return Err(error.into());
            }
        }
        self.writer.write_all(&out).await?;
        self.writer.flush().await?;
        // The operations queued next follow the batch's.
        self.batch = BatchEncoder::new(self.next_seq);
        Ok(seqs)
    }

    /// Drops the atomic batch being gathered without sending anything; its
    /// sequence numbers are given to the next operations.
    pub fn abandon_atomic(&mut self) {
        if let Some(batch) = self.atomic.take() {
            self.forget(batch.first_seq..self.next_seq);
        }
    }

    /// Takes back the sequence numbers `seqs`, the last ones handed out,
    /// of operations that were never sent.
    fn forget(&mut self, seqs: Range<u64>) {
        for seq in seqs.clone() {
            self.awaiting.remove(&seq);
        }
        self.next_seq = seqs.start;
    }

    /// Sends `ops` as one atomic batch, after what is queued, and returns
    /// their sequence numbers without waiting for anything.
    pub async fn send_atomic(
        &mut self,
        ops: impl IntoIterator<Item = Operation>,
    ) -> Result<Range<u64>, ClientError> {
        self.begin_atomic().await?;
        for op in ops {
            self.send(op).await?;
        }
        self.commit_atomic().await
    }

    /// Sends `ops` as one atomic batch and waits until the server has
    /// applied it or rolled it back; see [`Client::wait_for_atomic`].
    pub async fn atomic(
        &mut self,
        ops: impl IntoIterator<Item = Operation>,
    ) -> Result<Vec<Answer>, ClientError> {
        let seqs = self.send_atomic(ops).await?;
        self.wait_for_atomic(seqs).await
    }

    /// Waits for every answer to the atomic batch whose operations have the
    /// sequence numbers `seqs` (sent with [`Client::commit_atomic`] or
    /// [`Client::send_atomic`]). A batch that committed gives its answers
    /// in order: the replies of its operations that expect one and any
    /// warnings. A batch that was rolled back gives
    /// [`ClientError::Phigs`] with the error of the operation that was
    /// refused (the [`ErrorCode::ROLLED_BACK`] answers of the others are
    /// taken too). Answers to other requests are kept.
    pub async fn wait_for_atomic(&mut self, seqs: Range<u64>) -> Result<Vec<Answer>, ClientError> {
        // The server answers requests in order, so once the sync after the
        // batch is answered every error of the batch has arrived; replies
        // rendered off the server's main task may still be on their way.
        let sync = self.send(Operation::Sync).await?;
        self.wait_for(sync).await??;
        while self.awaiting.range(seqs.clone()).next().is_some() {
            self.receive().await?;
        }
        let (mut answers, others) = std::mem::take(&mut self.answers)
            .into_iter()
            .partition::<Vec<_>, _>(|answer| seqs.contains(&answer.seq));
        self.answers = others;
        answers.sort_by_key(|answer| answer.seq);
        let errors = || {
            answers
                .iter()
                .filter_map(|answer| answer.outcome.as_ref().err())
        };
        let refused = errors()
            .find(|error| error.code != ErrorCode::ROLLED_BACK && !is_warning(error.code))
            .or_else(|| errors().find(|error| error.code == ErrorCode::ROLLED_BACK));
        match refused {
            Some(error) => Err(ClientError::Phigs(error.clone())),
            None => Ok(answers),
        }
    }

    /// Sends `op` and waits for its reply.
    pub async fn request(&mut self, op: Operation) -> Result<Reply, ClientError> {
        let seq = self.send(op).await?;
        Ok(self.wait_for(seq).await??)
    }

    /// Waits until the server has applied everything sent so far and every
    /// earlier request expecting a reply has had it; returns the errors
    /// (and unclaimed replies) received since the last call, in order.
    pub async fn sync(&mut self) -> Result<Vec<Answer>, ClientError> {
        let seq = self.send(Operation::Sync).await?;
        self.wait_for(seq).await??;
        while !self.awaiting.is_empty() {
            self.receive().await?;
        }
        Ok(self.take_answers())
    }

    /// Events received so far and not yet handed out, oldest first. Events
    /// arrive with the answers a client reads; `sync` reads everything the
    /// server sent before it.
    pub fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    /// The oldest event received and not yet handed out; without one,
    /// flushes and reads until the server sends an event (answers read
    /// meanwhile are kept for [`Client::sync`] and [`Client::take_answers`]).
    /// Waits for as long as the server sends none.
    pub async fn next_event(&mut self) -> Result<Event, ClientError> {
        self.flush().await?;
        while self.events.is_empty() {
            self.receive().await?;
        }
        Ok(self.events.remove(0))
    }

    /// Answers received and not yet handed out, oldest first.
    pub fn take_answers(&mut self) -> Vec<Answer> {
        let mut answers = std::mem::take(&mut self.answers);
        answers.sort_by_key(|a| a.seq);
        answers
    }

    /// Sends the inquiry `op` and takes its answer out of the reply with
    /// `pick`, which gives `None` for a reply of the wrong kind.
    pub(crate) async fn inquire<T>(
        &mut self,
        op: Operation,
        pick: impl FnOnce(Reply) -> Option<T>,
    ) -> Result<T, ClientError> {
        let function = op.name();
        let reply = self.request(op).await?;
        pick(reply).ok_or(ClientError::UnexpectedReply(function))
    }

    /// `inquire_structure_status`.
    pub async fn inquire_structure_status(
        &mut self,
        id: i32,
    ) -> Result<StructureStatus, ClientError> {
        let op = Operation::InquireStructureStatus { id };
        self.inquire(op, pick!(Reply::StructureStatus { status, .. } => status))
            .await
    }

    /// `inquire_element_pointer`.
    pub async fn inquire_element_pointer(&mut self) -> Result<u32, ClientError> {
        let op = Operation::InquireElementPointer;
        self.inquire(op, pick!(Reply::ElementPointer { position } => position))
            .await
    }

    /// `inquire_posted_structures`.
    pub async fn inquire_posted_structures(
        &mut self,
        workstation: i32,
    ) -> Result<Vec<PostedStructure>, ClientError> {
        let op = Operation::InquirePostedStructures { workstation };
        self.inquire(op, pick!(Reply::PostedStructures { posted, .. } => posted))
            .await
    }

    /// Fetches the current picture of a workstation.
    pub async fn fetch_image(
        &mut self,
        workstation: i32,
        format: ImageFormat,
    ) -> Result<Image, ClientError> {
        let op = Operation::FetchImage {
            workstation,
            format,
        };
        self.inquire(op, pick!(Reply::Image(image) => image)).await
    }

    /// Flushes, then reads until the answer to `seq` arrives.
    pub async fn wait_for(&mut self, seq: u64) -> Result<Result<Reply, PhigsError>, ClientError> {
        if self.atomic.is_some() {
            return Err(ClientError::AtomicBatchOpen);
        }
        self.flush().await?;
        loop {
            if let Some(at) = self.answers.iter().position(|a| a.seq == seq) {
                return Ok(self.answers.remove(at).outcome);
            }
            self.receive().await?;
        }
    }

    async fn receive(&mut self) -> Result<(), ClientError> {
        if !wire::read_frame_into(&mut self.reader, &mut self.incoming, MAX_INCOMING_FRAME).await? {
            return Err(ClientError::Disconnected);
        }
        let message: ServerMessage =
            codec::decode(&self.incoming).map_err(frame::FrameError::from)?;
        let answer = match message {
            ServerMessage::Reply { seq, reply } => Answer {
                seq,
                outcome: Ok(reply),
            },
            ServerMessage::Error { seq, error } => Answer {
                seq,
                outcome: Err(error),
            },
            ServerMessage::FrameRejected { error } => Answer {
                seq: 0,
                outcome: Err(error),
            },
            ServerMessage::Event(Event::Closing { error }) => {
                return Err(ClientError::Closed(error));
            }
            ServerMessage::Event(event) => {
                self.events.push(event);
                return Ok(());
            }
        };
        self.awaiting.remove(&answer.seq);
        self.answers.push(answer);
        Ok(())
    }
}

/// Whether `code` is a PHIGS warning: reported, though the function was
/// applied.
fn is_warning(code: ErrorCode) -> bool {
    [
        ErrorCode::IGNORE_STRUCTS,
        ErrorCode::AR_FULL,
        ErrorCode::AR_NO_STRUCT,
        ErrorCode::AR_NO_STRUCT_EMPTY,
    ]
    .contains(&code)
}
