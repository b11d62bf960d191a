//! `phigs bench` against a real server (one started in this process,
//! listening on a Unix socket or TCP, as `phigsd` does) and against its
//! own embedded server: the report's numbers are consistent with each
//! other and with the run asked for, and the bench leaves nothing behind.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::process::Output;

use serde_json::Value;

mod support;
use support::{phigs, TestServer};

/// Runs `phigs --server ADDR bench ARGS...`.
fn bench(server: &TestServer, args: &[&str]) -> Output {
    server.phigs(&[&["bench"], args].concat())
}

fn report(output: &Output) -> Value {
    assert!(
        output.status.success(),
        "phigs bench failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap()
}

fn number(report: &Value, field: &str) -> f64 {
    report[field]
        .as_f64()
        .unwrap_or_else(|| panic!("{field} missing from {report}"))
}

/// The percentiles of `field` are ordered and positive.
fn assert_ordered(report: &Value, field: &str) {
    let latency = &report[field];
    let p: Vec<f64> = ["p50", "p90", "p99", "max"]
        .iter()
        .map(|q| latency[q].as_f64().unwrap())
        .collect();
    assert!(p[0] > 0.0, "{field}: {latency}");
    assert!(
        p[0] <= p[1] && p[1] <= p[2] && p[2] <= p[3],
        "{field} not ordered: {latency}"
    );
}

#[test]
fn two_editing_sessions_report_consistent_figures_and_leave_nothing() {
    let server = TestServer::unix("editors");
    let output = bench(
        &server,
        &[
            "--sessions",
            "2",
            "--duration",
            "1",
            "--sync-every",
            "16",
            "--json",
        ],
    );
    let report = report(&output);
    assert_eq!(report["editors"], 2);
    assert_eq!(report["errors"], 0, "{report}");
    let (edits, syncs) = (number(&report, "edits"), number(&report, "syncs"));
    assert!(edits > 0.0, "{report}");
    // Every sync ends a batch of exactly 16 edits.
    assert_eq!(edits, 16.0 * syncs, "{report}");
    let elapsed = number(&report, "elapsed_s");
    assert!((1.0..30.0).contains(&elapsed), "{report}");
    let rate = number(&report, "edits_per_s");
    assert!((rate - edits / elapsed).abs() <= 1e-6 * rate, "{report}");
    assert_ordered(&report, "sync_latency_ms");
    // No sync can have taken longer than the whole run.
    assert!(number(&report["sync_latency_ms"], "max") <= elapsed * 1000.0);
    assert_eq!(report["pictures"], 0);
    assert_eq!(report["events"], 0);

    let mut client = server.client();
    assert_eq!(client.inquire_structure_identifiers().unwrap(), [0; 0]);
    assert_eq!(client.inquire_set_of_open_workstations().unwrap(), [0; 0]);
}

#[test]
fn fetching_sessions_fetch_pictures_of_the_edits() {
    let server = TestServer::unix("fetchers");
    let output = bench(
        &server,
        &[
            "--sessions",
            "1",
            "--fetchers",
            "1",
            "--picture-size",
            "64",
            "--duration",
            "1",
            "--json",
        ],
    );
    let report = report(&output);
    assert_eq!(report["errors"], 0, "{report}");
    assert!(number(&report, "edits") > 0.0, "{report}");
    assert!(number(&report, "pictures") > 0.0, "{report}");
    assert_ordered(&report, "picture_latency_ms");
    let mut client = server.client();
    assert_eq!(client.inquire_set_of_open_workstations().unwrap(), [0; 0]);
}

#[test]
fn subscribed_sessions_receive_the_editors_changes() {
    let server = TestServer::unix("subscribers");
    let output = bench(
        &server,
        &[
            "--sessions",
            "2",
            "--subscribers",
            "2",
            "--duration",
            "1",
            "--json",
        ],
    );
    let report = report(&output);
    assert_eq!(report["errors"], 0, "{report}");
    let (syncs, events) = (number(&report, "syncs"), number(&report, "events"));
    assert!(events > 0.0, "{report}");
    // At most one event per batch: each editor's timed batch (its edits
    // and its sync) changes one structure and is seen by each of the two
    // subscribers; besides those, each editor's filling and closing batch
    // and the clean-up may be.
    assert!(events <= 2.0 * (syncs + 2.0 * 2.0 + 1.0), "{report}");
}

#[test]
fn the_embedded_server_prints_a_table() {
    let output = phigs(&[
        "--backend",
        "cpu",
        "bench",
        "--sessions",
        "1",
        "--duration",
        "0.3",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let table = String::from_utf8(output.stdout).unwrap();
    let names: Vec<&str> = table
        .lines()
        .map(|line| line.split("  ").next().unwrap().trim())
        .collect();
    assert_eq!(
        names,
        [
            "sessions",
            "elapsed",
            "edits",
            "syncs",
            "sync latency",
            "errors"
        ]
    );
    assert!(
        table.contains("1 editing, 0 fetching, 0 subscribed"),
        "{table}"
    );
}

#[test]
fn a_bench_without_editors_is_refused() {
    let output = phigs(&["--backend", "cpu", "bench", "--sessions", "0"]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("at least one editing session"), "{stderr}");
}
