//! The Phigs conformance runner.
//!
//! A *case* is a directory `cases/<name>/` holding:
//!
//! - `case.json`: a script, the JSON form of a list of
//!   [`Operation`](phigs_protocol::Operation)s (see [`phigs_client::script`]).
//!   It opens its own offscreen workstation and builds, posts and edits
//!   structures; it may contain operations that fail.
//! - `probes.json`: `description`, the `workstation` whose picture is
//!   checked, `probes` (pixels `x`, `y` from the top-left corner with the
//!   expected `rgb`, a `tolerance` and the hand-worked reason `why`),
//!   optionally `expected_errors` (`index` in the script and error `code`)
//!   and optionally `fetches`: probes of pictures the script fetches itself
//!   part way through, each `{"index": N, "probes": [...]}` naming a
//!   `fetch_image` operation of the script with format `rgba8`.
//! - optionally `expected.json`, a picture of the whole workstation
//!   described by hand as shapes in frame pixels, which the runner paints
//!   itself (see `expected.rs`: rectangles, even-odd polygons, discs,
//!   rings and single pixels, each tested at pixel centres).
//! - optionally `reference.png`, a reviewed picture of the whole workstation.
//! - optionally `trace.txt`, the expected canonical traversal trace of the
//!   workstation after the script (the text form of its draw list,
//!   `inquire_traversal_trace`), written by hand.
//!
//! A directory may instead (or as well) hold `plb.json`, a GPC Picture
//! Level Benchmark visual test grid (see `src/plb.rs`): each of its
//! variants, a verb file of `client/tests/data/gpc/tests/`, is a case of
//! its own named `<directory>/<verb file>`, run with the BIF executor on
//! workstation 1 and checked with the variant's probe set (and, for wgpu,
//! against the CPU picture). An executor error fails the check.
//!
//! # The contract
//!
//! [`run`] loads every case under a directory, sorted by name, and checks
//! each on every selected backend ([`Backend`]): the CPU renderer always, and
//! wgpu when [`wgpu_available`]. With
//! no wgpu adapter the wgpu checks are skipped (the runner says so), unless
//! wgpu is required ([`RunOptions::require_gpu`], set by
//! `PHIGS_REQUIRE_GPU=1`), when each of them fails.
//!
//! Each case runs on a fresh embedded server per backend (structure
//! identifiers are global to a server, so every case starts from an empty
//! store), over a new in-process connection: the script is sent pipelined,
//! then the picture of the case's workstation is fetched as RGBA8 and, when
//! the case has a `trace.txt`, its trace is inquired. A check of one case on
//! one backend passes when all of these hold:
//!
//! 1. `case.json`, `probes.json` and `trace.txt` load;
//! 2. exactly the operations listed in `expected_errors` fail, each with its
//!    error number, and no other operation or frame fails;
//! 3. every probe's red, green and blue are each within the probe's
//!    `tolerance` (the largest absolute channel difference) of its `rgb`,
//!    in the final picture and in the pictures `fetches` names;
//! 4. the picture matches `expected.json`, if there is one: at most its
//!    `max_failing` pixels (default 0.5% of the picture, rounded down)
//!    differ from the painted picture by more than its `threshold`
//!    (default 8) in red, green or blue; and it agrees with
//!    `reference.png`, if there is one;
//! 5. the trace equals `trace.txt` exactly, once both have their line
//!    endings normalised to `\n`, if there is one; a mismatch is reported
//!    as a line diff;
//! 6. for wgpu, when the CPU renderer also ran: the picture, and each
//!    picture `fetches` names, agrees with the CPU one.
//!
//! Two pictures *agree* when they have the same size and at least 99.5% of
//! their pixels differ by at most 1 in every channel (red, green, blue and
//! alpha).
//!
//! The runner prints one line per case and backend, then exactly
//! `N passed, N failed` counting those checks, and writes a report
//! directory: `<case>/<backend>.png` for every picture,
//! `<case>/<backend>-at-<N>.png` for the picture of the script's
//! `fetch_image` N, `<case>/<backend>-diff.png` and
//! `<case>/<backend>-at-<N>-diff.png` (the picture dimmed, failing probes
//! and disagreeing pixels in red) for every failing check,
//! `<case>/expected.png` (the painted `expected.json`) and
//! `<case>/<backend>-expected-diff.png` (black where the picture matches,
//! the channel differences where it does not) when it does not match,
//! `<case>/<backend>-trace.txt` (the server's trace) for cases with a
//! `trace.txt`, and `index.html` over all cases.

mod case;
mod check;
mod expected;
mod picture;
mod plb;
mod report;
mod trace;

use std::fmt;
use std::path::PathBuf;

use anyhow::{ensure, Context as _};
use phigs_server::render::{wgpu_available, BackendChoice};

use crate::check::Check;
use crate::picture::Picture;
use crate::report::Report;

/// A renderer backend the cases run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// The CPU rasterizer, always available.
    Cpu,
    /// wgpu, on whatever adapter it finds.
    Wgpu,
}

impl Backend {
    fn choice(self) -> BackendChoice {
        match self {
            Self::Cpu => BackendChoice::Cpu,
            Self::Wgpu => BackendChoice::Wgpu,
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Cpu => "cpu",
            Self::Wgpu => "wgpu",
        })
    }
}

/// Which backends to check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BackendSelection {
    /// The CPU renderer only.
    Cpu,
    /// wgpu only; missing wgpu is a failure.
    Wgpu,
    /// The CPU renderer, and wgpu when it has an adapter.
    All,
}

/// What [`run`] does.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The directory holding one directory per case.
    pub cases_dir: PathBuf,
    /// The GPC `tests/` directory that the verb files of `plb.json` cases
    /// are relative to.
    pub gpc_tests_dir: PathBuf,
    /// Where the report is written.
    pub report_dir: PathBuf,
    /// The backends to check.
    pub backends: BackendSelection,
    /// Only cases whose name contains this.
    pub filter: Option<String>,
    /// Whether a missing wgpu adapter fails the wgpu checks instead of
    /// skipping them.
    pub require_gpu: bool,
}

impl RunOptions {
    /// All cases of `cases_dir` on all backends, reporting to `report_dir`,
    /// with the GPC verb files of the client crate's test data
    /// (`client/tests/data/gpc/tests`); wgpu is required when the
    /// environment has `PHIGS_REQUIRE_GPU=1`.
    pub fn new(cases_dir: PathBuf, report_dir: PathBuf) -> Self {
        Self {
            cases_dir,
            gpc_tests_dir: PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../client/tests/data/gpc/tests"
            )),
            report_dir,
            backends: BackendSelection::All,
            filter: None,
            require_gpu: std::env::var_os("PHIGS_REQUIRE_GPU").is_some_and(|v| v == "1"),
        }
    }
}

/// The counts of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Summary {
    /// Case-backend checks that passed.
    pub passed: usize,
    /// Case-backend checks that failed.
    pub failed: usize,
}

impl Summary {
    /// Whether nothing failed.
    pub fn success(&self) -> bool {
        self.failed == 0
    }
}

/// How a selected backend stands.
enum Plan {
    /// Run the cases on it.
    Run(Backend),
    /// Fail every case on it, for this reason.
    Fail(Backend, String),
}

/// Runs the cases as the [crate documentation](crate) describes, printing a
/// line per case and backend and the summary line. An error means the run
/// itself could not be made (no cases, an unwritable report), not that a
/// case failed: that is in the [`Summary`].
pub fn run(options: &RunOptions) -> anyhow::Result<Summary> {
    let cases = case::load_all(
        &options.cases_dir,
        &options.gpc_tests_dir,
        options.filter.as_deref(),
    )?;
    ensure!(
        !cases.is_empty(),
        "no cases in {}{}",
        options.cases_dir.display(),
        options
            .filter
            .as_ref()
            .map(|f| format!(" match {f:?}"))
            .unwrap_or_default()
    );
    let plans = plan(options);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("cannot start the tokio runtime")?;
    let mut report = Report::create(&options.report_dir)?;
    let mut summary = Summary::default();
    let mut announced: Vec<Backend> = Vec::new();
    for case in &cases {
        let mut checks: Vec<Check> = Vec::new();
        for plan in &plans {
            let check = match (plan, &case.contents) {
                (Plan::Fail(backend, reason), _) => Check::failed(*backend, reason.clone()),
                (Plan::Run(backend), Err(error)) => {
                    Check::failed(*backend, format!("the case does not load: {error:#}"))
                }
                (Plan::Run(backend), Ok(contents)) => {
                    let (check, renderer) = check::run(&runtime, *backend, contents);
                    if let Some(renderer) = renderer.filter(|_| !announced.contains(backend)) {
                        println!("{backend}: renderer {renderer}");
                        report.renderer(format!("{backend}: {renderer}"));
                        announced.push(*backend);
                    }
                    check
                }
            };
            checks.push(check);
        }
        cross_check(&mut checks);
        for check in &checks {
            print_check(&case.name, check);
            if check.passed() {
                summary.passed += 1;
            } else {
                summary.failed += 1;
            }
        }
        report.add(case, &checks)?;
    }
    let index = report.finish(&summary)?;
    println!("report: {}", index.display());
    println!("{} passed, {} failed", summary.passed, summary.failed);
    Ok(summary)
}

/// The backends to check and how each stands.
fn plan(options: &RunOptions) -> Vec<Plan> {
    let mut plans = Vec::new();
    if options.backends != BackendSelection::Wgpu {
        plans.push(Plan::Run(Backend::Cpu));
    }
    if options.backends != BackendSelection::Cpu {
        let required = options.require_gpu || options.backends == BackendSelection::Wgpu;
        if wgpu_available() {
            plans.push(Plan::Run(Backend::Wgpu));
        } else if required {
            println!("wgpu: no adapter, but wgpu is required: its checks fail");
            plans.push(Plan::Fail(
                Backend::Wgpu,
                "no wgpu adapter is available, and wgpu is required".to_owned(),
            ));
        } else {
            println!("wgpu: skipped (no adapter)");
        }
    }
    plans
}

/// Fails the wgpu check where its picture, or a picture the script fetched
/// part way through, does not agree with the CPU one.
fn cross_check(checks: &mut [Check]) {
    let Some(cpu) = checks.iter().find(|c| c.backend == Backend::Cpu) else {
        return;
    };
    let cpu_picture = cpu.picture.clone();
    let cpu_earlier: Vec<(usize, Picture)> = cpu
        .earlier
        .iter()
        .map(|earlier| (earlier.index, earlier.picture.clone()))
        .collect();
    for check in checks.iter_mut().filter(|c| c.backend == Backend::Wgpu) {
        if let (Some(picture), Some(cpu)) = (&check.picture, &cpu_picture) {
            check::compare(
                picture,
                cpu,
                "the cpu picture",
                &mut check.failures,
                &mut check.marks,
            );
        }
        for earlier in &mut check.earlier {
            let Some((_, cpu)) = cpu_earlier.iter().find(|(i, _)| *i == earlier.index) else {
                continue;
            };
            check::compare(
                &earlier.picture,
                cpu,
                &format!("the cpu picture of fetch_image {}", earlier.index),
                &mut check.failures,
                &mut earlier.marks,
            );
        }
    }
}

fn print_check(case: &str, check: &Check) {
    let status = if check.passed() { "ok  " } else { "FAIL" };
    println!(
        "{status} {:<4} {case} ({} ms)",
        check.backend,
        check.elapsed.as_millis()
    );
    for failure in &check.failures {
        println!("       - {}", failure.replace('\n', "\n         "));
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::check::EarlierPicture;

    fn check(backend: Backend, rgba: [u8; 4]) -> Check {
        let mut check = Check::new(backend);
        check.picture = Some(Picture::new(2, 1, [rgba, rgba].concat()).unwrap());
        check
    }

    #[test]
    fn wgpu_fails_where_it_disagrees_with_cpu() {
        let mut checks = [
            check(Backend::Cpu, [0, 0, 0, 255]),
            check(Backend::Wgpu, [1, 0, 0, 255]),
        ];
        cross_check(&mut checks);
        assert!(checks.iter().all(Check::passed));

        let mut checks = [
            check(Backend::Cpu, [0, 0, 0, 255]),
            check(Backend::Wgpu, [2, 0, 0, 255]),
        ];
        cross_check(&mut checks);
        assert!(checks[0].passed());
        assert!(!checks[1].passed());
        assert_eq!(checks[1].marks, [(0, 0), (1, 0)]);
        assert!(checks[1].picture.is_some());
    }

    #[test]
    fn wgpu_fails_where_an_earlier_picture_disagrees_with_cpu() {
        let earlier = |rgba: [u8; 4]| EarlierPicture {
            index: 3,
            picture: Picture::new(1, 1, rgba.to_vec()).unwrap(),
            marks: Vec::new(),
        };
        let mut checks = [
            check(Backend::Cpu, [0, 0, 0, 255]),
            check(Backend::Wgpu, [0, 0, 0, 255]),
        ];
        checks[0].earlier.push(earlier([0, 0, 0, 255]));
        checks[1].earlier.push(earlier([9, 0, 0, 255]));
        cross_check(&mut checks);
        assert!(checks[0].passed());
        assert_eq!(checks[1].failures.len(), 1);
        assert!(checks[1].failures[0].contains("fetch_image 3"));
        assert_eq!(checks[1].earlier[0].marks, [(0, 0)]);
        assert!(checks[1].marks.is_empty());
    }
}
