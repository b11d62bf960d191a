//! `phigs inspect` against a real server (one started in this process,
//! listening on TCP, as `phigsd` does): it lists what another client
//! created (its session, structures with their element counts, a
//! workstation with its type and postings, nodes as a tree) and prints a
//! structure's elements as the element inquiries give them.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::process::Output;

use phigs_client::protocol::{NodeKindSpec, Transform3};
use phigs_client::BlockingClient;

mod support;
use support::TestServer;

/// Runs `phigs --server ADDR inspect ARGS...`.
fn inspect(server: &TestServer, args: &[&str]) -> Output {
    server.phigs(&[&["inspect"], args].concat())
}

/// A client named `modeller` that built a small scene and still holds
/// structure 2 open: structure 1 with three elements posted to
/// offscreen workstation 5, an empty structure 2, and nodes 1 (a
/// rotational joint "hip" under WORLD) and 2 (a figure of structure 1
/// under it).
fn modeller(server: &TestServer) -> BlockingClient {
    let mut client = server.client_named("modeller");
    client.open_workstation(5, 64, 64).unwrap();
    client.open_structure(1).unwrap();
    client.set_polyline_colour_index(2).unwrap();
    client
        .polyline3(&[[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
        .unwrap();
    client.label(7).unwrap();
    client.close_structure().unwrap();
    client.post_structure(5, 1, 0.25).unwrap();
    let joint = NodeKindSpec::Joint {
        translational: false,
        limits: [-1.0, 1.0],
    };
    client
        .node_create(1, 0, "hip", joint, Transform3::IDENTITY)
        .unwrap();
    let figure = NodeKindSpec::Figure { structure: 1 };
    client
        .node_create(2, 1, "", figure, Transform3::IDENTITY)
        .unwrap();
    client.open_structure(2).unwrap();
    assert_eq!(client.sync().unwrap(), []);
    client
}

fn stdout(output: &Output) -> String {
    assert!(
        output.status.success(),
        "phigs inspect failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout.clone()).unwrap()
}

/// The lines of `text` after the line starting with `heading`, up to the
/// next line that is not indented, each split into words.
fn section(text: &str, heading: &str) -> Vec<Vec<String>> {
    text.lines()
        .skip_while(|line| !line.starts_with(heading))
        .skip(1)
        .take_while(|line| line.starts_with(' '))
        .map(|line| line.split_whitespace().map(str::to_owned).collect())
        .collect()
}

#[test]
fn the_overview_lists_what_a_client_created() {
    let server = TestServer::tcp();
    let _modeller = modeller(&server);
    let text = stdout(&inspect(&server, &[]));

    assert!(text.contains("\nstructures: 2\n"), "{text}");
    let structures = section(&text, "structures:");
    assert_eq!(structures[0], ["structure", "elements"]);
    assert_eq!(structures[1..], [["1", "3"], ["2", "0"]], "{text}");

    assert!(text.contains("\nworkstations: 1\n"), "{text}");
    let workstations = section(&text, "workstations:");
    assert_eq!(
        workstations[1],
        ["5", "offscreen", "64x64", "structure", "1", "(0.25)"],
        "{text}"
    );

    // WORLD, the joint under it and the figure under the joint, indented
    // two more spaces a generation.
    assert!(text.contains("\nnodes: 3\n"), "{text}");
    let nodes: Vec<&str> = text
        .lines()
        .skip_while(|line| !line.starts_with("nodes:"))
        .skip(1)
        .collect();
    assert_eq!(
        nodes,
        [
            "  0 neutral \"WORLD\"",
            "    1 joint rotational \"hip\" dof 0",
            "      2 figure (structure 1)",
        ],
        "{text}"
    );

    // The modeller's session and this inspecting one; the modeller holds
    // structure 2 open.
    let sessions = section(&text, "sessions:");
    assert_eq!(sessions[0][..3], ["session", "client", "open"], "{text}");
    let modeller = sessions
        .iter()
        .find(|words| words[1] == "modeller")
        .unwrap_or_else(|| panic!("no modeller session in {text}"));
    assert_eq!(modeller[2], "2", "{text}");
    assert!(sessions.iter().any(|words| words[1] == "phigs"), "{text}");
}

#[test]
fn a_structure_prints_its_elements_as_the_inquiries_give_them() {
    let server = TestServer::tcp();
    let _modeller = modeller(&server);
    let text = stdout(&inspect(&server, &["structure", "1"]));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "structure 1: 3 elements");
    let words = |line: &str| -> Vec<String> {
        line.split_whitespace().take(2).map(str::to_owned).collect()
    };
    assert_eq!(words(lines[1]), ["element", "type"]);
    assert_eq!(words(lines[2]), ["1", "set_polyline_colour_index"]);
    assert!(
        lines[2].ends_with(r#"{"set_polyline_colour_index":{"index":2}}"#),
        "{text}"
    );
    assert_eq!(words(lines[3]), ["2", "polyline3"]);
    assert!(lines[3].contains("[[0.0,0.0,0.0],[1.0,1.0,0.0]]"), "{text}");
    assert_eq!(words(lines[4]), ["3", "label"]);
    assert!(lines[4].ends_with(r#"{"label":{"label":7}}"#), "{text}");
    assert_eq!(lines.len(), 5);

    let empty = stdout(&inspect(&server, &["structure", "2"]));
    assert_eq!(empty, "structure 2: 0 elements\n");
}

#[test]
fn a_missing_structure_is_refused_with_error_201() {
    let server = TestServer::tcp();
    let output = inspect(&server, &["structure", "99"]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("201"), "{stderr}");
}
