//! Running one case on one backend and checking what came back.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context as _};
use phigs_client::bif::plb::{run_verb_file, PlbOptions};
use phigs_client::script::{self, Outcome};
use phigs_client::{Client, ClientOptions};
use phigs_protocol::{ImageFormat, Operation, Reply};
use phigs_server::{Server, ServerConfig};
use tokio::runtime::Runtime;

use crate::case::{normalise_line_endings, Contents, Expectations, Kind, Probe};
use crate::expected::Expected;
use crate::picture::Picture;
use crate::plb::{Variant, PLB_WORKSTATION};
use crate::{trace, Backend};

/// The longest one case may take on one backend, server start included.
const CASE_TIMEOUT: Duration = Duration::from_secs(60);

/// The longest one grid variant may take on one backend: a whole verb file
/// on a 900x720 workstation.
const PLB_TIMEOUT: Duration = Duration::from_secs(180);

/// The result of one case on one backend.
pub(crate) struct Check {
    /// The backend it ran on.
    pub backend: Backend,
    /// The picture fetched after the script, if the run got that far.
    pub picture: Option<Picture>,
    /// Everything that was wrong, for people; empty when the check passed.
    pub failures: Vec<String>,
    /// Pixels to mark in the diff picture: failing probes and pixels out of
    /// tolerance against the reference or the other backend.
    pub marks: Vec<(u32, u32)>,
    /// The pictures the script fetched part way through that the case
    /// probes, in script order.
    pub earlier: Vec<EarlierPicture>,
    /// The workstation's traversal trace after the script, when the case
    /// has a `trace.txt`.
    pub trace: Option<String>,
    /// Wall time of the run, server start included.
    pub elapsed: Duration,
}

/// A picture fetched by a `fetch_image` operation of the script.
pub(crate) struct EarlierPicture {
    /// The position of the `fetch_image` in the script.
    pub index: usize,
    /// The picture.
    pub picture: Picture,
    /// Pixels to mark in its diff picture.
    pub marks: Vec<(u32, u32)>,
}

impl Check {
    /// A check with nothing found wrong yet.
    pub fn new(backend: Backend) -> Self {
        Self {
            backend,
            picture: None,
            failures: Vec::new(),
            marks: Vec::new(),
            earlier: Vec::new(),
            trace: None,
            elapsed: Duration::ZERO,
        }
    }

    /// A check that failed before anything ran.
    pub fn failed(backend: Backend, failure: String) -> Self {
        let mut check = Self::new(backend);
        check.failures.push(failure);
        check
    }

    /// Whether nothing was wrong.
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

/// Runs one case on a fresh server on `backend` (see [`run_script`] and
/// [`run_plb`]). Returns the check and the server's renderer name, when it
/// started.
pub(crate) fn run(runtime: &Runtime, backend: Backend, kind: &Kind) -> (Check, Option<String>) {
    let started = Instant::now();
    let mut check = Check::new(backend);
    let entered = runtime.enter();
    let server = match Server::start(ServerConfig {
        backend: backend.choice(),
        ..ServerConfig::default()
    }) {
        Ok(server) => server,
        Err(error) => {
            check
                .failures
                .push(format!("the {backend} server did not start: {error}"));
            check.elapsed = started.elapsed();
            return (check, None);
        }
    };
    drop(entered);
    let renderer = server.renderer_name().to_owned();
    match kind {
        Kind::Script(contents) => run_script(runtime, &server, contents, &mut check),
        Kind::Plb(variant) => run_plb(runtime, &server, variant, &mut check),
    }
    drop(server);
    check.elapsed = started.elapsed();
    (check, Some(renderer))
}

/// Runs the case's script on a new connection to `server`, fetches the
/// picture (and the trace, when the case has a `trace.txt`) and checks
/// errors, probes, the pictures the script fetched itself, the expected
/// picture, the reference and the trace.
fn run_script(runtime: &Runtime, server: &Server, contents: &Contents, check: &mut Check) {
    let workstation = contents.expectations.workstation;
    let session = runtime.block_on(async {
        tokio::time::timeout(
            CASE_TIMEOUT,
            session(
                server,
                contents.script.clone(),
                workstation,
                contents.trace.is_some(),
            ),
        )
        .await
        .unwrap_or_else(|_| bail!("the case took longer than {CASE_TIMEOUT:?}"))
    });
    match session {
        Ok(Session {
            outcomes,
            picture,
            trace,
        }) => {
            check_errors(&contents.script, &outcomes, &contents.expectations, check);
            check_fetches(&outcomes, &contents.expectations, check);
            check_probes(
                &picture,
                &contents.expectations.probes,
                "",
                &mut check.failures,
                &mut check.marks,
            );
            if let Some(expected) = &contents.expected {
                compare_expected(&picture, expected, &mut check.failures, &mut check.marks);
            }
            if let Some(reference) = &contents.reference {
                compare(
                    &picture,
                    reference,
                    "reference.png",
                    &mut check.failures,
                    &mut check.marks,
                );
            }
            if let (Some(expected), Some(actual)) = (&contents.trace, &trace) {
                if let Some(mismatch) = trace::mismatch(expected, actual) {
                    check.failures.push(mismatch);
                }
            }
            check.picture = Some(picture);
            check.trace = trace;
        }
        Err(error) => check.failures.push(format!("{error:#}")),
    }
}

/// Runs the variant's verb file on a new connection to `server` with the
/// BIF executor, fetches the picture of workstation [`PLB_WORKSTATION`]
/// and checks the variant's probes. An executor error fails the check with
/// its message.
fn run_plb(runtime: &Runtime, server: &Server, variant: &Variant, check: &mut Check) {
    let picture = runtime.block_on(async {
        tokio::time::timeout(PLB_TIMEOUT, plb_session(server, variant))
            .await
            .unwrap_or_else(|_| bail!("the verb file took longer than {PLB_TIMEOUT:?}"))
    });
    match picture {
        Ok(picture) => {
            check_probes(
                &picture,
                &variant.probes,
                "",
                &mut check.failures,
                &mut check.marks,
            );
            check.picture = Some(picture);
        }
        Err(error) => check.failures.push(format!("{error:#}")),
    }
}

async fn plb_session(server: &Server, variant: &Variant) -> anyhow::Result<Picture> {
    let stream = server.connect_in_process();
    let mut client = Client::over_stream(stream, ClientOptions::default())
        .await
        .context("the handshake failed")?;
    let options = PlbOptions {
        workstation: PLB_WORKSTATION,
        ..PlbOptions::default()
    };
    run_verb_file(&mut client, &variant.verb, &options, &mut |_| {})
        .await
        .map_err(|error| anyhow!("{} did not run: {error}", variant.verb.display()))?;
    let image = client
        .fetch_image(PLB_WORKSTATION, ImageFormat::Rgba8)
        .await
        .with_context(|| format!("fetching the picture of workstation {PLB_WORKSTATION} failed"))?;
    Picture::new(image.width, image.height, image.data).context("the fetched picture is malformed")
}

/// Compares `picture` with `other` (named `name` in messages), adding a
/// failure and marks where they do not agree.
pub(crate) fn compare(
    picture: &Picture,
    other: &Picture,
    name: &str,
    failures: &mut Vec<String>,
    marks: &mut Vec<(u32, u32)>,
) {
    match picture.difference(other) {
        Ok(difference) if difference.agrees() => {}
        Ok(difference) => {
            failures.push(format!("differs from {name}: {}", difference.describe()));
            marks.extend(difference.pixels);
        }
        Err(error) => failures.push(format!("cannot be compared with {name}: {error:#}")),
    }
}

/// Compares `picture` with the case's `expected.json`, adding a failure
/// and marks (the failing pixels) where it does not match.
pub(crate) fn compare_expected(
    picture: &Picture,
    expected: &Expected,
    failures: &mut Vec<String>,
    marks: &mut Vec<(u32, u32)>,
) {
    match expected.compare(picture) {
        Ok(comparison) if comparison.matches(expected) => {}
        Ok(comparison) => {
            failures.push(format!(
                "does not match expected.json: {}",
                comparison.describe(expected)
            ));
            marks.extend(comparison.failing);
        }
        Err(error) => failures.push(format!("cannot be compared with expected.json: {error:#}")),
    }
}

/// What one run of a case's script brought back.
struct Session {
    outcomes: Vec<Outcome>,
    picture: Picture,
    trace: Option<String>,
}

async fn session(
    server: &Server,
    script: Vec<Operation>,
    workstation: i32,
    with_trace: bool,
) -> anyhow::Result<Session> {
    let stream = server.connect_in_process();
    let mut client = Client::over_stream(stream, ClientOptions::default())
        .await
        .context("the handshake failed")?;
    let outcomes = script::run(&mut client, script)
        .await
        .context("the script did not run to its end")?;
    let image = client
        .fetch_image(workstation, ImageFormat::Rgba8)
        .await
        .with_context(|| format!("fetching the picture of workstation {workstation} failed"))?;
    let picture = Picture::new(image.width, image.height, image.data)
        .context("the fetched picture is malformed")?;
    let trace = if with_trace {
        let reply = client
            .request(Operation::InquireTraversalTrace { workstation })
            .await
            .with_context(|| format!("tracing workstation {workstation} failed"))?;
        match reply {
            Reply::Trace { text, .. } => Some(normalise_line_endings(&text)),
            other => bail!("inquire_traversal_trace was answered with {other:?}"),
        }
    } else {
        None
    };
    Ok(Session {
        outcomes,
        picture,
        trace,
    })
}

/// Checks the probes of the pictures the script fetched itself.
fn check_fetches(outcomes: &[Outcome], expectations: &Expectations, check: &mut Check) {
    for fetch in &expectations.fetches {
        let at = format!("at fetch_image {}: ", fetch.index);
        let image = outcomes
            .iter()
            .find(|outcome| outcome.index == Some(fetch.index))
            .map(|outcome| &outcome.result);
        let picture = match image {
            Some(Ok(Reply::Image(image))) => {
                Picture::new(image.width, image.height, image.data.clone())
            }
            Some(Ok(other)) => Err(anyhow::anyhow!("it was answered with {other:?}")),
            Some(Err(_)) => continue, // check_errors reports the failure.
            None => Err(anyhow::anyhow!("it got no answer")),
        };
        let picture = match picture {
            Ok(picture) => picture,
            Err(error) => {
                check
                    .failures
                    .push(format!("{at}no picture to probe: {error:#}"));
                continue;
            }
        };
        let mut marks = Vec::new();
        check_probes(
            &picture,
            &fetch.probes,
            &at,
            &mut check.failures,
            &mut marks,
        );
        check.earlier.push(EarlierPicture {
            index: fetch.index,
            picture,
            marks,
        });
    }
}

fn check_errors(
    script: &[Operation],
    outcomes: &[Outcome],
    expectations: &Expectations,
    check: &mut Check,
) {
    let mut expected: BTreeMap<usize, i32> = expectations
        .expected_errors
        .iter()
        .map(|e| (e.index, e.code))
        .collect();
    for outcome in outcomes {
        let Err(error) = &outcome.result else {
            continue;
        };
        let Some(index) = outcome.index else {
            check
                .failures
                .push(format!("a frame was rejected: {error}"));
            continue;
        };
        match expected.remove(&index) {
            Some(code) if code == error.code.0 => {}
            Some(code) => check.failures.push(format!(
                "operation {index} ({}) failed with error {}, expected error {code}: {}",
                outcome.operation, error.code, error.message
            )),
            None => check.failures.push(format!(
                "operation {index} ({}) failed unexpectedly: {error}",
                outcome.operation
            )),
        }
    }
    for (index, code) in expected {
        let name = script.get(index).map_or("?", Operation::name);
        check.failures.push(format!(
            "operation {index} ({name}) succeeded, expected error {code}"
        ));
    }
}

/// Checks `probes` of `picture`, adding failures (each starting with
/// `prefix`) and marks.
fn check_probes(
    picture: &Picture,
    probes: &[Probe],
    prefix: &str,
    failures: &mut Vec<String>,
    marks: &mut Vec<(u32, u32)>,
) {
    for probe in probes {
        let Some(rgba) = picture.pixel(probe.x, probe.y) else {
            failures.push(format!(
                "{prefix}probe ({}, {}) is outside the {}x{} picture",
                probe.x, probe.y, picture.width, picture.height
            ));
            continue;
        };
        let got = [rgba[0], rgba[1], rgba[2]];
        let off = got
            .iter()
            .zip(probe.rgb)
            .map(|(g, e)| g.abs_diff(e))
            .max()
            .unwrap_or(0);
        if off > probe.tolerance {
            failures.push(format!(
                "{prefix}probe ({}, {}) is {got:?}, expected {:?} within {}: {}",
                probe.x, probe.y, probe.rgb, probe.tolerance, probe.why
            ));
            marks.push((probe.x, probe.y));
        }
    }
}
