//! `phigs node import-urdf` against a real server (one started in this
//! process, listening on TCP, as `phigsd` does): the KUKA iiwa's URDF (in
//! `tests/data/kinematics/`) becomes nodes whose global transforms match
//! Pinocchio's forward kinematics for every reference configuration, and
//! imports that cannot be done are refused with a clear message and leave
//! the server's hierarchy as it was.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::process::Output;

use phigs_client::protocol::{ErrorCode, NodeKindSpec, Transform3};
use phigs_client::urdf_import::{self, UrdfImport};
use phigs_client::ClientError;
use serde_json::Value;

mod support;
use support::TestServer;

fn data_path(file: &str) -> String {
    format!(
        "{}/tests/data/kinematics/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

const IIWA: &str = "urdf/kuka_iiwa.urdf";

/// Runs `phigs --server ADDR node import-urdf FILE ARGS...`.
fn import(server: &TestServer, file: &str, args: &[&str]) -> Output {
    server.phigs(&[&["node", "import-urdf", file], args].concat())
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data_path("kuka_iiwa.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn iiwa_plan(father: i32, first_id: i32) -> UrdfImport {
    let text = std::fs::read_to_string(data_path(IIWA)).unwrap();
    urdf_import::plan(&text, father, first_id).unwrap()
}

fn numbers(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

/// The `(id, father, name)` rows of the table `phigs` printed.
fn table(stdout: &[u8]) -> Vec<(i32, i32, String)> {
    let text = String::from_utf8(stdout.to_vec()).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("robot lbr_iiwa: 8 nodes"));
    let header: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
    assert_eq!(header, ["id", "father", "kind", "name"]);
    lines
        .map(|line| {
            let words: Vec<&str> = line.split_whitespace().collect();
            (
                words[0].parse().unwrap(),
                words[1].parse().unwrap(),
                words[words.len() - 1].to_owned(),
            )
        })
        .collect()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn imported_iiwa_links_are_where_the_reference_puts_them() {
    let server = TestServer::tcp();
    let output = import(&server, &data_path(IIWA), &["--first-id", "100"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let plan = iiwa_plan(0, 100);
    let expected: Vec<(i32, i32, String)> = plan
        .nodes
        .iter()
        .map(|n| (n.id, n.father, n.name.clone()))
        .collect();
    assert_eq!(table(&output.stdout), expected);
    // The root link under WORLD, then one JOINT per URDF joint, each the
    // son of the one before (every iiwa axis is +z, so no link frames).
    assert_eq!(expected[0], (100, 0, "lbr_iiwa_link_0".to_owned()));
    for (k, row) in expected.iter().enumerate().skip(1) {
        let k = k as i32;
        assert_eq!(*row, (100 + k, 99 + k, format!("lbr_iiwa_joint_{k}")));
    }

    let reference = reference();
    let mut phigs = server.client();
    let root = phigs.inquire_node(100).unwrap();
    assert_eq!(
        (root.name.as_str(), root.father),
        ("lbr_iiwa_link_0", Some(0))
    );
    assert_eq!(root.kind, NodeKindSpec::Neutral);
    for joint in reference["joints"].as_array().unwrap() {
        let id = plan.joints[joint["name"].as_str().unwrap()];
        assert_eq!(
            phigs.inquire_node(id).unwrap().kind,
            NodeKindSpec::Joint {
                translational: false,
                limits: [
                    joint["lower"].as_f64().unwrap(),
                    joint["upper"].as_f64().unwrap()
                ],
            }
        );
    }
    let joints: Vec<i32> = reference["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|name| plan.joints[name.as_str().unwrap()])
        .collect();
    let cases = std::iter::once(&reference["zero_case"])
        .chain(reference["fk_cases"].as_array().unwrap())
        .collect::<Vec<_>>();
    assert_eq!(cases.len(), 21);
    let mut worst = 0.0_f64;
    for case in cases {
        phigs
            .node_set_dofs(joints.clone(), numbers(&case["q"]))
            .unwrap();
        let poses = case["link_poses"].as_object().unwrap();
        assert_eq!(poses.len(), 8);
        for (link, pose) in poses {
            let world_from_link = phigs
                .inquire_node_global_transform(plan.links[link])
                .unwrap();
            for (r, row) in pose.as_array().unwrap().iter().enumerate() {
                for (c, expected) in numbers(row).into_iter().enumerate() {
                    let difference = (world_from_link.rows[r][c] - expected).abs();
                    assert!(
                        difference < 1e-9,
                        "case {}, {link}: entry ({r}, {c}) is {}, expected {expected}",
                        case["id"],
                        world_from_link.rows[r][c]
                    );
                    worst = worst.max(difference);
                }
            }
        }
    }
    assert_eq!(phigs.sync().unwrap(), vec![]);
    eprintln!("largest pose difference over 21 configurations: {worst:e}");
}

#[test]
fn imports_that_cannot_be_done_are_refused_and_change_nothing() {
    let server = TestServer::tcp();
    let iiwa = data_path(IIWA);
    let mut phigs = server.client();
    phigs
        .node_create(
            50,
            0,
            "lbr_iiwa_joint_3",
            NodeKindSpec::Neutral,
            Transform3::IDENTITY,
        )
        .unwrap();
    assert_eq!(phigs.sync().unwrap(), vec![]);

    // Identifiers 47 to 54 include node 50's.
    let output = import(&server, &iiwa, &["--first-id", "47"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(output.stdout.is_empty());
    assert!(
        stderr(&output)
            .contains("node identifier 50 is already in use (by node \"lbr_iiwa_joint_3\")"),
        "{}",
        stderr(&output)
    );

    // Free identifiers, but node 50 has the name of the fourth node: the
    // server creates 200 to 202, refuses 203 (and so its sons), and the
    // three created are deleted again.
    let output = import(&server, &iiwa, &["--first-id", "200"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("the server refused node 203 (\"lbr_iiwa_joint_3\")"),
        "{}",
        stderr(&output)
    );
    assert!(stderr(&output).contains("nothing was imported"));

    let output = import(&server, &iiwa, &["--father", "999", "--first-id", "300"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("cannot import under node 999"),
        "{}",
        stderr(&output)
    );

    let output = import(&server, &data_path("urdf/missing.urdf"), &[]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("cannot read"),
        "{}",
        stderr(&output)
    );

    let output = import(&server, &data_path("README.md"), &[]);
    assert_eq!(output.status.code(), Some(2));
    assert!(
        stderr(&output).contains("URDF is not well-formed XML"),
        "{}",
        stderr(&output)
    );

    for id in (47..55)
        .filter(|&id| id != 50)
        .chain(200..208)
        .chain(300..308)
    {
        match phigs.inquire_node(id) {
            Err(ClientError::Phigs(error)) => assert_eq!(error.code, ErrorCode::UNKNOWN_NODE),
            other => panic!("node {id} should not exist: {other:?}"),
        }
    }
    assert_eq!(phigs.inquire_node(0).unwrap().children, [50]);

    // With the name free again, the same import goes through.
    phigs.node_delete(50).unwrap();
    assert_eq!(phigs.sync().unwrap(), vec![]);
    assert!(import(&server, &iiwa, &["--first-id", "200"])
        .status
        .success());
    let last = phigs.inquire_node(207).unwrap();
    assert_eq!(
        (last.name.as_str(), last.father),
        ("lbr_iiwa_joint_7", Some(206))
    );
}
