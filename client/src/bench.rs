//! `phigs bench`: a load generator for one server shared by many sessions.
//!
//! Three kinds of session run at once for a given time:
//!
//! - editors, each with a structure of its own: after filling it with
//!   [`BenchConfig::elements`] elements (alternately a polyline colour index
//!   and a two-point polyline), an editor replaces them one after another
//!   (`set_element_pointer` then the new element in REPLACE mode; one
//!   replacement is one edit), with a `sync` every
//!   [`BenchConfig::sync_every`] edits. The time each sync takes, from
//!   sending the batch it ends to its reply, is its latency;
//! - fetchers, fetching the picture of a workstation on which a structure
//!   executing every editor's structure is posted, so that each picture
//!   shows the latest edits;
//! - subscribers, following every structure's changes
//!   ([`Topic::Structures`]) and counting the events they receive.
//!
//! Every session connects before the clock starts; the structures and the
//! workstation the bench made are deleted and closed at the end.

use std::future::Future;
use std::time::{Duration, Instant};

use phigs_protocol::{EditMode, Event, ImageFormat, Operation, PhigsError, Topic, WorkstationType};
use serde::Serialize;
use tokio::sync::Barrier;
use tokio::task::JoinSet;

use crate::client::Client;
use crate::error::ClientError;

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchConfig {
    /// Editing sessions.
    pub editors: usize,
    /// Sessions fetching pictures.
    pub fetchers: usize,
    /// Sessions following structure events.
    pub subscribers: usize,
    /// How long the load runs.
    pub duration: Duration,
    /// Edits an editor sends between two syncs.
    pub sync_every: usize,
    /// Elements in each editor's structure (the edits cycle through them).
    pub elements: usize,
    /// The structure executing every editor's structure; editor `i` (from
    /// 0) edits structure `first_structure + 1 + i`.
    pub first_structure: i32,
    /// The workstation the fetchers fetch (opened only when there are
    /// fetchers).
    pub workstation: i32,
    /// Width and height of that workstation, in pixels.
    pub picture_size: u32,
}

impl Default for BenchConfig {
    fn default() -> Self {
        Self {
            editors: 4,
            fetchers: 0,
            subscribers: 0,
            duration: Duration::from_secs(10),
            sync_every: 64,
            elements: 64,
            first_structure: 900_000,
            workstation: 60,
            picture_size: 256,
        }
    }
}

/// Latency percentiles, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Latency {
    /// Median.
    pub p50: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Slowest.
    pub max: f64,
}

/// What a bench measured. Rates are per second of the measured time.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchReport {
    /// Editing sessions.
    pub editors: usize,
    /// Sessions fetching pictures.
    pub fetchers: usize,
    /// Sessions following structure events.
    pub subscribers: usize,
    /// Edits between two syncs.
    pub sync_every: usize,
    /// Seconds from the first session's start until the last one finished
    /// (at least the duration asked for: a batch begun before the end is
    /// waited for).
    pub elapsed_s: f64,
    /// Element replacements applied and acknowledged by a sync.
    pub edits: u64,
    /// Aggregate edits per second.
    pub edits_per_s: f64,
    /// Syncs completed.
    pub syncs: u64,
    /// Per-sync latency: the batch of `sync_every` edits and its sync.
    pub sync_latency_ms: Latency,
    /// Pictures fetched.
    pub pictures: u64,
    /// Pictures per second, all fetchers together.
    pub pictures_per_s: f64,
    /// Time to fetch one picture.
    pub picture_latency_ms: Latency,
    /// Events the subscribers received, all together.
    pub events: u64,
    /// Events per second, all subscribers together.
    pub events_per_s: f64,
    /// `lagged` notices among those events.
    pub lagged: u64,
    /// Operations the server refused during the run.
    pub errors: u64,
    /// The first of those refusals.
    pub first_error: Option<String>,
}

impl BenchReport {
    /// The report as a table of measures, one a line.
    pub fn table(&self) -> String {
        let mut rows = vec![
            (
                "sessions".to_owned(),
                format!(
                    "{} editing, {} fetching, {} subscribed",
                    self.editors, self.fetchers, self.subscribers
                ),
            ),
            ("elapsed".to_owned(), format!("{:.2} s", self.elapsed_s)),
            (
                "edits".to_owned(),
                format!("{} ({:.0}/s)", self.edits, self.edits_per_s),
            ),
            (
                "syncs".to_owned(),
                format!("{} (every {} edits)", self.syncs, self.sync_every),
            ),
            (
                "sync latency".to_owned(),
                latency_row(&self.sync_latency_ms),
            ),
        ];
        if self.fetchers > 0 {
            rows.push((
                "pictures".to_owned(),
                format!("{} ({:.1}/s)", self.pictures, self.pictures_per_s),
            ));
            rows.push((
                "picture latency".to_owned(),
                latency_row(&self.picture_latency_ms),
            ));
        }
        if self.subscribers > 0 {
            rows.push((
                "events".to_owned(),
                format!(
                    "{} ({:.0}/s, {} lagged)",
                    self.events, self.events_per_s, self.lagged
                ),
            ));
        }
        rows.push(("errors".to_owned(), self.errors.to_string()));
        if let Some(error) = &self.first_error {
            rows.push(("first error".to_owned(), error.clone()));
        }
        let width = rows.iter().map(|(name, _)| name.len()).max().unwrap_or(0);
        rows.iter()
            .map(|(name, value)| format!("{name:<width$}  {value}\n"))
            .collect()
    }
}

fn latency_row(latency: &Latency) -> String {
    format!(
        "p50 {:.3} ms, p90 {:.3} ms, p99 {:.3} ms, max {:.3} ms",
        latency.p50, latency.p90, latency.p99, latency.max
    )
}

/// Why a bench could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A session could not connect or lost its connection.
    #[error(transparent)]
    Client(#[from] ClientError),
    /// The server refused what the bench needs to set itself up.
    #[error("{what}: {error}")]
    Refused {
        /// What was refused.
        what: String,
        /// Why.
        error: PhigsError,
    },
    /// A session's task ended abnormally.
    #[error("a bench session failed: {0}")]
    Task(String),
    /// The configuration cannot be run.
    #[error("{0}")]
    Config(String),
}

/// Runs the bench: every session is a connection `connect` makes.
pub async fn run<C, F>(config: &BenchConfig, connect: C) -> Result<BenchReport, BenchError>
where
    C: Fn() -> F,
    F: Future<Output = Result<Client, ClientError>> + Send + 'static,
{
    check(config)?;
    let mut setup = connect().await?;
    prepare(&mut setup, config).await?;

    let sessions = config.editors + config.fetchers + config.subscribers;
    let barrier = std::sync::Arc::new(Barrier::new(sessions + 1));
    let mut tasks = JoinSet::new();
    for index in 0..config.editors {
        let structure = editor_structure(config, index);
        let (config, barrier, connecting) = (config.clone(), barrier.clone(), connect());
        tasks.spawn(async move {
            let client = connecting.await?;
            edit(client, structure, &config, &barrier).await
        });
    }
    for _ in 0..config.fetchers {
        let (config, barrier, connecting) = (config.clone(), barrier.clone(), connect());
        tasks.spawn(async move { fetch(connecting.await?, &config, &barrier).await });
    }
    for _ in 0..config.subscribers {
        let (config, barrier, connecting) = (config.clone(), barrier.clone(), connect());
        tasks.spawn(async move { follow(connecting.await?, &config, &barrier).await });
    }
    // A session that fails before the barrier would leave the others
    // waiting for it: wait for the barrier and the first failure together.
    let mut outcomes = Vec::with_capacity(sessions);
    tokio::select! {
        _ = barrier.wait() => {}
        Some(joined) = tasks.join_next() => outcomes.push(joined_outcome(joined)?),
    }
    while let Some(joined) = tasks.join_next().await {
        outcomes.push(joined_outcome(joined)?);
    }
    let started = outcomes.iter().filter_map(|o| o.started).min();
    let finished = outcomes.iter().filter_map(|o| o.finished).max();
    let elapsed = match (started, finished) {
        (Some(started), Some(finished)) => finished.duration_since(started).as_secs_f64(),
        _ => 0.0,
    }
    .max(f64::MIN_POSITIVE);
    clean_up(&mut setup, config).await?;
    Ok(report(config, &outcomes, elapsed))
}

fn check(config: &BenchConfig) -> Result<(), BenchError> {
    if config.editors == 0 {
        return Err(BenchError::Config(
            "a bench needs at least one editing session".into(),
        ));
    }
    if config.sync_every == 0 || config.elements == 0 {
        return Err(BenchError::Config(
            "edits between syncs and elements per structure must be at least 1".into(),
        ));
    }
    let last = i32::try_from(config.editors)
        .ok()
        .and_then(|n| config.first_structure.checked_add(n));
    if last.is_none() || config.first_structure < 0 {
        return Err(BenchError::Config(format!(
            "structures {} to {} + {} are not valid identifiers",
            config.first_structure, config.first_structure, config.editors
        )));
    }
    Ok(())
}

fn editor_structure(config: &BenchConfig, index: usize) -> i32 {
    // `check` made sure every editor's identifier fits.
    config.first_structure + 1 + i32::try_from(index).unwrap_or(0)
}

/// Empties the editors' structures, builds the scene structure executing
/// them and, for fetchers, opens the workstation and posts the scene.
async fn prepare(client: &mut Client, config: &BenchConfig) -> Result<(), BenchError> {
    let scene = config.first_structure;
    client.send(Operation::EmptyStructure { id: scene }).await?;
    client.send(Operation::OpenStructure { id: scene }).await?;
    for index in 0..config.editors {
        let id = editor_structure(config, index);
        client.send(Operation::EmptyStructure { id }).await?;
        client.send(Operation::ExecuteStructure { id }).await?;
    }
    client.send(Operation::CloseStructure).await?;
    if config.fetchers > 0 {
        let kind = WorkstationType::Offscreen {
            width: config.picture_size,
            height: config.picture_size,
        };
        let workstation = config.workstation;
        client
            .send(Operation::OpenWorkstation {
                id: workstation,
                kind,
            })
            .await?;
        client
            .send(Operation::PostStructure {
                workstation,
                structure: scene,
                priority: 0.5,
            })
            .await?;
    }
    refused(
        client,
        "cannot set up the bench's structures and workstation",
    )
    .await
}

/// Deletes the bench's structures and closes its workstation.
async fn clean_up(client: &mut Client, config: &BenchConfig) -> Result<(), BenchError> {
    if config.fetchers > 0 {
        let id = config.workstation;
        client.send(Operation::CloseWorkstation { id }).await?;
    }
    for index in 0..config.editors {
        let id = editor_structure(config, index);
        client.send(Operation::DeleteStructure { id }).await?;
    }
    let id = config.first_structure;
    client.send(Operation::DeleteStructure { id }).await?;
    refused(client, "cannot delete the bench's structures").await
}

/// Syncs; the first error since the last sync, if any, as a refusal.
async fn refused(client: &mut Client, what: &str) -> Result<(), BenchError> {
    match client
        .sync()
        .await?
        .into_iter()
        .find_map(|a| a.outcome.err())
    {
        Some(error) => Err(BenchError::Refused {
            what: what.to_owned(),
            error,
        }),
        None => Ok(()),
    }
}

/// What one session measured.
#[derive(Default)]
struct Outcome {
    /// When its timed run began and ended.
    started: Option<Instant>,
    finished: Option<Instant>,
    edits: u64,
    syncs: u64,
    sync_latency: Histogram,
    pictures: u64,
    picture_latency: Histogram,
    events: u64,
    lagged: u64,
    errors: u64,
    first_error: Option<String>,
}

impl Outcome {
    fn started() -> Self {
        Self {
            started: Some(Instant::now()),
            ..Self::default()
        }
    }

    fn refusals(&mut self, errors: impl Iterator<Item = PhigsError>) {
        for error in errors {
            self.errors += 1;
            self.first_error.get_or_insert_with(|| error.to_string());
        }
    }
}

fn joined_outcome(
    joined: Result<Result<Outcome, BenchError>, tokio::task::JoinError>,
) -> Result<Outcome, BenchError> {
    joined.map_err(|error| BenchError::Task(error.to_string()))?
}

/// The element of `slot` of an editor's structure at its `edit`th change.
fn element(slot: usize, edit: u64) -> Operation {
    if slot % 2 == 0 {
        let index = i32::try_from(1 + edit % 7).unwrap_or(1);
        return Operation::SetPolylineColourIndex { index };
    }
    // A short line whose end moves with every edit, inside the unit square.
    let phase = (edit % 1000) as f32 / 1000.0;
    let row = (slot % 32) as f32 / 32.0;
    let points = vec![[0.1, row, 0.0], [0.1 + 0.8 * phase, row, 0.0]];
    Operation::Polyline3 {
        points: points.into(),
    }
}

async fn edit(
    mut client: Client,
    structure: i32,
    config: &BenchConfig,
    barrier: &Barrier,
) -> Result<Outcome, BenchError> {
    client
        .send(Operation::OpenStructure { id: structure })
        .await?;
    for slot in 0..config.elements {
        client.send(element(slot, 0)).await?;
    }
    let mode = EditMode::Replace;
    client.send(Operation::SetEditMode { mode }).await?;
    refused(&mut client, &format!("cannot fill structure {structure}")).await?;

    barrier.wait().await;
    let mut outcome = Outcome::started();
    let deadline = Instant::now() + config.duration;
    let mut edit: u64 = 0;
    while Instant::now() < deadline {
        let started = Instant::now();
        for _ in 0..config.sync_every {
            let slot = (edit % config.elements as u64) as usize;
            let position = i32::try_from(slot + 1).unwrap_or(i32::MAX);
            client
                .send(Operation::SetElementPointer { position })
                .await?;
            client.send(element(slot, edit)).await?;
            edit += 1;
        }
        let answers = client.sync().await?;
        outcome.sync_latency.record(started.elapsed());
        outcome.syncs += 1;
        outcome.edits += config.sync_every as u64;
        outcome.refusals(answers.into_iter().filter_map(|a| a.outcome.err()));
    }
    client.send(Operation::CloseStructure).await?;
    let answers = client.sync().await?;
    outcome.refusals(answers.into_iter().filter_map(|a| a.outcome.err()));
    outcome.finished = Some(Instant::now());
    Ok(outcome)
}

async fn fetch(
    mut client: Client,
    config: &BenchConfig,
    barrier: &Barrier,
) -> Result<Outcome, BenchError> {
    barrier.wait().await;
    let mut outcome = Outcome::started();
    let deadline = Instant::now() + config.duration;
    while Instant::now() < deadline {
        let started = Instant::now();
        match client
            .fetch_image(config.workstation, ImageFormat::Rgba8)
            .await
        {
            Ok(_) => {
                outcome.picture_latency.record(started.elapsed());
                outcome.pictures += 1;
            }
            Err(ClientError::Phigs(error)) => outcome.refusals(std::iter::once(error)),
            Err(error) => return Err(error.into()),
        }
    }
    outcome.finished = Some(Instant::now());
    Ok(outcome)
}

async fn follow(
    mut client: Client,
    config: &BenchConfig,
    barrier: &Barrier,
) -> Result<Outcome, BenchError> {
    let topics = vec![Topic::Structures];
    client.send(Operation::Subscribe { topics }).await?;
    refused(&mut client, "cannot subscribe to structure events").await?;

    barrier.wait().await;
    let mut outcome = Outcome::started();
    let deadline = tokio::time::Instant::now() + config.duration;
    // Reading stops at the deadline, possibly in the middle of a frame:
    // the connection is not used after that.
    while let Ok(event) = tokio::time::timeout_at(deadline, client.next_event()).await {
        outcome.events += 1;
        if let Event::Lagged { .. } = event? {
            outcome.lagged += 1;
        }
    }
    outcome.finished = Some(Instant::now());
    Ok(outcome)
}

fn report(config: &BenchConfig, outcomes: &[Outcome], elapsed_s: f64) -> BenchReport {
    let mut sync_latency = Histogram::default();
    let mut picture_latency = Histogram::default();
    for outcome in outcomes {
        sync_latency.merge(&outcome.sync_latency);
        picture_latency.merge(&outcome.picture_latency);
    }
    let total = |field: fn(&Outcome) -> u64| outcomes.iter().map(field).sum::<u64>();
    let (edits, pictures, events) = (
        total(|o| o.edits),
        total(|o| o.pictures),
        total(|o| o.events),
    );
    let rate = |count: u64| count as f64 / elapsed_s;
    BenchReport {
        editors: config.editors,
        fetchers: config.fetchers,
        subscribers: config.subscribers,
        sync_every: config.sync_every,
        elapsed_s,
        edits,
        edits_per_s: rate(edits),
        syncs: total(|o| o.syncs),
        sync_latency_ms: sync_latency.latency(),
        pictures,
        pictures_per_s: rate(pictures),
        picture_latency_ms: picture_latency.latency(),
        events,
        events_per_s: rate(events),
        lagged: total(|o| o.lagged),
        errors: total(|o| o.errors),
        first_error: outcomes.iter().find_map(|o| o.first_error.clone()),
    }
}

/// Bits of a value kept below its leading one: buckets are 1/64 of a
/// power of two wide, so a percentile is within 1.6% of the true value.
const SUB_BUCKET_BITS: u32 = 6;
const SUB_BUCKETS: usize = 1 << SUB_BUCKET_BITS;

/// A histogram of durations in microseconds with logarithmic buckets:
/// constant memory however long a bench runs.
#[derive(Clone)]
struct Histogram {
    counts: Vec<u64>,
    total: u64,
    max: u64,
}

impl Default for Histogram {
    fn default() -> Self {
        Self {
            counts: vec![0; (65 - SUB_BUCKET_BITS as usize) * SUB_BUCKETS],
            total: 0,
            max: 0,
        }
    }
}

impl Histogram {
    fn record(&mut self, duration: Duration) {
        let micros = u64::try_from(duration.as_micros()).unwrap_or(u64::MAX);
        self.counts[bucket(micros)] += 1;
        self.total += 1;
        self.max = self.max.max(micros);
    }

    fn merge(&mut self, other: &Self) {
        for (count, more) in self.counts.iter_mut().zip(&other.counts) {
            *count += more;
        }
        self.total += other.total;
        self.max = self.max.max(other.max);
    }

    /// The least value at or below which a fraction `q` of the recorded
    /// values lie: the top of its bucket, capped at the largest value.
    fn quantile(&self, q: f64) -> u64 {
        let rank = ((q * self.total as f64).ceil() as u64).clamp(1, self.total.max(1));
        let mut seen = 0;
        for (index, count) in self.counts.iter().enumerate() {
            seen += count;
            if seen >= rank {
                return bucket_top(index).min(self.max);
            }
        }
        self.max
    }

    fn latency(&self) -> Latency {
        if self.total == 0 {
            return Latency::default();
        }
        let ms = |micros: u64| micros as f64 / 1000.0;
        Latency {
            p50: ms(self.quantile(0.50)),
            p90: ms(self.quantile(0.90)),
            p99: ms(self.quantile(0.99)),
            max: ms(self.max),
        }
    }
}

/// Values below [`SUB_BUCKETS`] have a bucket each; above, a power of two
/// `2^e` (`e >= SUB_BUCKET_BITS`) is split into [`SUB_BUCKETS`] buckets.
fn bucket(value: u64) -> usize {
    if value < SUB_BUCKETS as u64 {
        return value as usize;
    }
    let exponent = 63 - value.leading_zeros();
    let shift = exponent - SUB_BUCKET_BITS;
    let sub = (value >> shift) as usize - SUB_BUCKETS;
    (shift as usize + 1) * SUB_BUCKETS + sub
}

/// The largest value of bucket `index`.
fn bucket_top(index: usize) -> u64 {
    if index < SUB_BUCKETS {
        return index as u64;
    }
    let shift = (index / SUB_BUCKETS - 1) as u32;
    let sub = (index % SUB_BUCKETS + SUB_BUCKETS) as u128;
    let top = ((sub + 1) << shift) - 1;
    u64::try_from(top).unwrap_or(u64::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_cover_their_values() {
        for value in [
            0,
            1,
            63,
            64,
            65,
            127,
            128,
            1000,
            123_456,
            u64::MAX / 3,
            u64::MAX,
        ] {
            let index = bucket(value);
            assert!(bucket_top(index) >= value, "{value} above its bucket");
            if index > 0 {
                assert!(bucket_top(index - 1) < value, "{value} in a later bucket");
            }
        }
    }

    #[test]
    fn quantiles_are_within_a_bucket_of_the_truth() {
        let mut histogram = Histogram::default();
        for micros in 1..=1000 {
            histogram.record(Duration::from_micros(micros));
        }
        // 500 of the 1000 values are at most 500 us; the bucket holding 500
        // (exponent 8, 4 us wide) ends at 503.
        assert_eq!(histogram.quantile(0.5), 503);
        assert_eq!(histogram.quantile(0.99), 991);
        assert_eq!(histogram.quantile(1.0), 1000);
        let latency = histogram.latency();
        assert!(latency.p50 <= latency.p90 && latency.p90 <= latency.p99);
        assert_eq!(latency.max, 1.0);
    }

    #[test]
    fn an_empty_histogram_reports_zero() {
        assert_eq!(Histogram::default().latency(), Latency::default());
    }
}
