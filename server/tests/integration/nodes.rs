//! The data hierarchy over a real connection: node operations pipelined
//! like structure edits, global and relative transforms, refusals that
//! change nothing, transient DOFs, inverse kinematics, and one hierarchy
//! shared by every session.
//!
//! The arm, in the xy plane, every joint rotational about its local z:
//!
//! ```text
//! WORLD
//!  1 shoulder  joint, limits [-pi, pi], initial identity
//!   2 elbow    joint, limits [-pi, pi], initial translation (1, 0, 0)
//!    3 hand    neutral,                 initial translation (1, 0, 0)
//! ```
//!
//! so `world_from_hand = Rz(q1) T(1,0,0) Rz(q2) T(1,0,0)`: the hand is at
//! `(cos q1 + cos(q1 + q2), sin q1 + sin(q1 + q2), 0)`, turned by
//! `q1 + q2`.

use std::f64::consts::{FRAC_PI_2, PI};

use phigs_client::protocol::{
    CameraLookat, CameraProjection, CameraSpec, DofKey, ErrorCode, Event, FreeKey, KeyframeTrack,
    NodeKindSpec, Operation, Reply, TcbSpec, Transform3, TransientSpec,
};
use phigs_client::{BlockingClient, ClientError, ClientOptions, NodeInfo};
use phigs_server::render::BackendChoice;

use crate::support::Daemon;

const SHOULDER: i32 = 1;
const ELBOW: i32 = 2;
const HAND: i32 = 3;

fn joint() -> NodeKindSpec {
    NodeKindSpec::Joint {
        translational: false,
        limits: [-PI, PI],
    }
}

fn connect(daemon: &Daemon) -> BlockingClient {
    BlockingClient::connect(&daemon.tcp, ClientOptions::default()).unwrap()
}

fn build_arm(client: &mut BlockingClient) {
    client
        .node_create(SHOULDER, 0, "shoulder", joint(), Transform3::IDENTITY)
        .unwrap();
    client
        .node_create(
            ELBOW,
            SHOULDER,
            "elbow",
            joint(),
            Transform3::translation(1.0, 0.0, 0.0),
        )
        .unwrap();
    client
        .node_create(
            HAND,
            ELBOW,
            "hand",
            NodeKindSpec::Neutral,
            Transform3::translation(1.0, 0.0, 0.0),
        )
        .unwrap();
}

/// The error numbers of everything since the last sync.
fn sync_errors(client: &mut BlockingClient) -> Vec<ErrorCode> {
    client
        .sync()
        .unwrap()
        .into_iter()
        .filter_map(|answer| answer.outcome.err().map(|e| e.code))
        .collect()
}

fn assert_transform(actual: &Transform3, expected: [[f64; 4]; 4]) {
    for (r, row) in expected.iter().enumerate() {
        for (c, e) in row.iter().enumerate() {
            let a = actual.rows[r][c];
            assert!(
                (a - e).abs() < 1e-12,
                "entry ({r}, {c}) is {a}, expected {e}: {actual:?}"
            );
        }
    }
}

/// A pure translation to `(x, y, z)`.
fn at(x: f64, y: f64, z: f64) -> [[f64; 4]; 4] {
    Transform3::translation(x, y, z).rows
}

#[test]
fn nodes_two_joint_arm_poses_global_and_relative() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    build_arm(&mut client);
    // q1 = pi/2, q2 = -pi/2: the elbow at (0, 1, 0), the hand at
    // (0 + 1, 1 + 0, 0) = (1, 1, 0), turned by 0.
    client
        .node_set_dofs(vec![SHOULDER, ELBOW], vec![FRAC_PI_2, -FRAC_PI_2])
        .unwrap();
    assert_eq!(sync_errors(&mut client), vec![]);
    let world_from_hand = client.inquire_node_global_transform(HAND).unwrap();
    assert_transform(&world_from_hand, at(1.0, 1.0, 0.0));
    let world_from_elbow = client.inquire_node_global_transform(ELBOW).unwrap();
    assert_transform(&world_from_elbow, at(0.0, 1.0, 0.0));
    let elbow = client.inquire_node(ELBOW).unwrap();
    assert_eq!(
        elbow,
        NodeInfo {
            name: "elbow".into(),
            father: Some(SHOULDER),
            children: vec![HAND],
            kind: joint(),
            dof: Some(-FRAC_PI_2),
        }
    );
    let world = client.inquire_node(0).unwrap();
    assert_eq!(
        (world.name.as_str(), world.father, world.children, world.dof),
        ("WORLD", None, vec![SHOULDER], None)
    );
    // shoulder_from_hand = Rz(-pi/2) * world_from_hand: the rotation
    // Rz(-pi/2) (rows (0 1 0), (-1 0 0)) and the position
    // Rz(-pi/2) (1, 1, 0) = (1, -1, 0).
    let shoulder_from_hand = client.node_relative_transform(SHOULDER, HAND).unwrap();
    assert_transform(
        &shoulder_from_hand,
        [
            [0.0, 1.0, 0.0, 1.0],
            [-1.0, 0.0, 0.0, -1.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // One DOF at a time, pipelined: q2 = 0 puts the hand at (0, 2, 0).
    client.node_set_dof(ELBOW, 0.0).unwrap();
    let world_from_hand = client.inquire_node_global_transform(HAND).unwrap();
    assert_transform(
        &world_from_hand,
        [
            [0.0, -1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 2.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
}

#[test]
fn nodes_refusals_carry_their_numbers_and_change_nothing() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    build_arm(&mut client);
    client
        .node_set_dofs(vec![SHOULDER, ELBOW], vec![FRAC_PI_2, -FRAC_PI_2])
        .unwrap();
    assert_eq!(sync_errors(&mut client), vec![]);
    client.node_set_dof(ELBOW, 4.0).unwrap();
    client.node_set_dof(99, 0.0).unwrap();
    // All or none: the shoulder's 0 is not applied with the elbow's 4.
    client
        .node_set_dofs(vec![SHOULDER, ELBOW], vec![0.0, 4.0])
        .unwrap();
    client
        .node_create(SHOULDER, 0, "again", joint(), Transform3::IDENTITY)
        .unwrap();
    client
        .node_create(
            4,
            HAND,
            "shoulder",
            NodeKindSpec::Neutral,
            Transform3::IDENTITY,
        )
        .unwrap();
    client.node_set_dof(HAND, 0.0).unwrap();
    client.node_delete(0).unwrap();
    client.node_transfer(SHOULDER, HAND).unwrap();
    client.node_transient_validate(SHOULDER).unwrap();
    assert_eq!(
        sync_errors(&mut client),
        vec![
            ErrorCode::OUTSIDE_LIMITS,
            ErrorCode::UNKNOWN_NODE,
            ErrorCode::OUTSIDE_LIMITS,
            ErrorCode::NODE_ID_IN_USE,
            ErrorCode::NODE_NAME_IN_USE,
            ErrorCode::NOT_A_JOINT,
            ErrorCode::WORLD_INVARIANT,
            ErrorCode::NODE_CYCLE,
            ErrorCode::NOT_TRANSIENT,
        ]
    );
    let world_from_hand = client.inquire_node_global_transform(HAND).unwrap();
    assert_transform(&world_from_hand, at(1.0, 1.0, 0.0));
    match client.inquire_node_global_transform(4) {
        Err(ClientError::Phigs(e)) => assert_eq!(e.code, ErrorCode::UNKNOWN_NODE),
        other => panic!("node 4 was not created, yet {other:?}"),
    }
    match client.node_solve_ik(0, Transform3::IDENTITY, true, 10) {
        Err(ClientError::Phigs(e)) => assert_eq!(e.code, ErrorCode::NO_JOINTS),
        other => panic!("WORLD has no chain, yet {other:?}"),
    }
}

#[test]
fn nodes_transient_dof_set_discard_validate() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    build_arm(&mut client);
    client
        .node_set_dofs(vec![SHOULDER, ELBOW], vec![FRAC_PI_2, -FRAC_PI_2])
        .unwrap();
    // A transient shoulder at 0 leaves the current state as it was.
    client.node_transient_set(SHOULDER, 0.0).unwrap();
    let world_from_hand = client.inquire_node_global_transform(HAND).unwrap();
    assert_transform(&world_from_hand, at(1.0, 1.0, 0.0));
    client.node_transient_discard(SHOULDER).unwrap();
    let world_from_hand = client.inquire_node_global_transform(HAND).unwrap();
    assert_transform(&world_from_hand, at(1.0, 1.0, 0.0));
    // Validated, q1 = 0 with q2 = -pi/2: the elbow at (1, 0, 0), the hand
    // at (1, 0, 0) + Rz(-pi/2) (1, 0, 0) = (1, -1, 0), turned by -pi/2.
    client.node_transient_set(SHOULDER, 0.0).unwrap();
    client.node_transient_validate(SHOULDER).unwrap();
    let world_from_hand = client.inquire_node_global_transform(HAND).unwrap();
    assert_transform(
        &world_from_hand,
        [
            [0.0, 1.0, 0.0, 1.0],
            [-1.0, 0.0, 0.0, -1.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // Nothing is transient any more; a transient outside the limits is
    // refused.
    client.node_transient_discard(SHOULDER).unwrap();
    client.node_transient_set(ELBOW, 4.0).unwrap();
    assert_eq!(
        sync_errors(&mut client),
        vec![ErrorCode::NOT_TRANSIENT, ErrorCode::OUTSIDE_LIMITS]
    );
}

#[test]
fn nodes_ik_reaches_a_planar_target() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    // With limits [-pi, pi]: the joint-limit secondary task runs beside the
    // target, and must not pull the solution away from it.
    build_arm(&mut client);
    // From the straight arm (hand at (2, 0, 0)), (1, 1, 0) is reachable:
    // q1 = 0, q2 = pi/2 (or q1 = pi/2, q2 = -pi/2) puts the hand there.
    let report = client
        .node_solve_ik(HAND, Transform3::translation(1.0, 1.0, 0.0), true, 200)
        .unwrap();
    assert!(report.converged, "{report:?}");
    assert!(report.position_error <= 1e-6, "{report:?}");
    assert_eq!(report.orientation_error, 0.0);
    let hand = client.inquire_node_global_transform(HAND).unwrap();
    let [x, y, z] = hand.translation_part();
    assert!(
        (x - 1.0).abs() <= 1e-6 && (y - 1.0).abs() <= 1e-6 && z.abs() <= 1e-12,
        "hand at ({x}, {y}, {z})"
    );
    // Both links are 1 long: the elbow is at distance 1 from the shoulder
    // and from the hand.
    let elbow = client.inquire_node_global_transform(ELBOW).unwrap();
    let [ex, ey, _] = elbow.translation_part();
    assert!((ex.hypot(ey) - 1.0).abs() < 1e-12);
    assert!(((x - ex).hypot(y - ey) - 1.0).abs() < 1e-12);
}

#[test]
fn nodes_a_second_client_sees_the_same_hierarchy() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut first = connect(&daemon);
    let mut second = connect(&daemon);
    build_arm(&mut first);
    first
        .node_set_dofs(vec![SHOULDER, ELBOW], vec![FRAC_PI_2, -FRAC_PI_2])
        .unwrap();
    assert_eq!(sync_errors(&mut first), vec![]);
    let seen = second.inquire_node_global_transform(HAND).unwrap();
    assert_transform(&seen, at(1.0, 1.0, 0.0));
    // The second client's edit is the first's too: q1 = 0, q2 = 0 puts
    // the hand at (2, 0, 0).
    second
        .node_set_dofs(vec![SHOULDER, ELBOW], vec![0.0, 0.0])
        .unwrap();
    assert_eq!(sync_errors(&mut second), vec![]);
    let seen = first.inquire_node_global_transform(HAND).unwrap();
    assert_transform(&seen, at(2.0, 0.0, 0.0));
    // Deleting the elbow's branch frees its identifiers for either client.
    second.node_delete(ELBOW).unwrap();
    assert_eq!(sync_errors(&mut second), vec![]);
    first
        .node_create(
            HAND,
            SHOULDER,
            "",
            NodeKindSpec::Neutral,
            Transform3::IDENTITY,
        )
        .unwrap();
    assert_eq!(sync_errors(&mut first), vec![]);
    let seen = second.inquire_node_global_transform(HAND).unwrap();
    assert_transform(&seen, at(0.0, 0.0, 0.0));
    assert_eq!(second.inquire_node(SHOULDER).unwrap().children, vec![HAND]);
}

// ---------------------------------------------------------------------------
// Operations 184-194: sharing, FREE transients, cameras, memorisation,
// keyframes, playback and node events. They go through `send` and the
// answers of `sync`, so these tests need nothing of the client beyond that.

/// Queues `op` and returns its answer: the reply, or the error number.
fn ask(client: &mut BlockingClient, op: Operation) -> Result<Reply, ErrorCode> {
    let seq = client.send(op).unwrap();
    let answers = client.sync().unwrap();
    answers
        .into_iter()
        .find(|answer| answer.seq == seq)
        .map(|answer| answer.outcome.map_err(|e| e.code))
        .unwrap_or_else(|| panic!("no answer to request {seq}"))
}

/// The `inquire_node_state` reply of a node.
fn state(client: &mut BlockingClient, id: i32) -> Reply {
    ask(client, Operation::InquireNodeState { id }).unwrap()
}

fn global(client: &mut BlockingClient, id: i32) -> Transform3 {
    client.inquire_node_global_transform(id).unwrap()
}

fn dof(client: &mut BlockingClient, id: i32) -> f64 {
    client.inquire_node(id).unwrap().dof.unwrap()
}

fn assert_close(actual: f64, expected: f64) {
    assert!(
        (actual - expected).abs() < 1e-12,
        "{actual} is not {expected}"
    );
}

fn free(scalable: bool) -> NodeKindSpec {
    NodeKindSpec::Free { scalable }
}

fn dof_track(keys: &[(f64, f64, TcbSpec)]) -> KeyframeTrack {
    KeyframeTrack::Dof {
        keys: keys
            .iter()
            .map(|&(time, value, tcb)| DofKey { time, value, tcb })
            .collect(),
    }
}

const CATMULL_ROM: TcbSpec = TcbSpec {
    tension: 0.0,
    continuity: 0.0,
    bias: 0.0,
};

/// The NodesChanged events among `events`.
fn nodes_changed(events: Vec<Event>) -> Vec<(Option<u64>, Vec<i32>)> {
    events
        .into_iter()
        .filter_map(|event| match event {
            Event::NodesChanged { by, nodes } => Some((by, nodes)),
            _ => None,
        })
        .collect()
}

#[test]
fn nodes_share_a_figure_placed_apart() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    let figure = NodeKindSpec::Figure { structure: 7 };
    client
        .node_create(30, 0, "figure", figure.clone(), Transform3::IDENTITY)
        .unwrap();
    client
        .send(Operation::NodeShare {
            id: 31,
            father: 0,
            name: "copy".into(),
            shared: 30,
            initial: Transform3::translation(1.0, 0.0, 0.0),
        })
        .unwrap();
    assert_eq!(sync_errors(&mut client), vec![]);
    // The copy shows structure 7 too, at its own place.
    assert_eq!(client.inquire_node(31).unwrap().kind, figure);
    assert_transform(&global(&mut client, 31), at(1.0, 0.0, 0.0));
    assert_transform(&global(&mut client, 30), at(0.0, 0.0, 0.0));
    for id in [30, 31] {
        let Reply::NodeState { sharing, .. } = state(&mut client, id) else {
            panic!("not a node state");
        };
        assert_eq!(sharing, vec![30, 31]);
    }
    // Refusals: a skeleton node has no datum to share (9005), the
    // identifier is taken (9102), the shared node does not exist (9101),
    // a terminal father has no children (9109).
    build_arm(&mut client);
    let share = |id, father, shared| Operation::NodeShare {
        id,
        father,
        name: String::new(),
        shared,
        initial: Transform3::IDENTITY,
    };
    client.send(share(32, 0, SHOULDER)).unwrap();
    client.send(share(31, 0, 30)).unwrap();
    client.send(share(32, 0, 9999)).unwrap();
    client.send(share(32, 30, 30)).unwrap();
    assert_eq!(
        sync_errors(&mut client),
        vec![
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::NODE_ID_IN_USE,
            ErrorCode::UNKNOWN_NODE,
            ErrorCode::TERMINAL_HAS_NO_CHILDREN,
        ]
    );
    let Reply::NodeState { sharing, .. } = state(&mut client, 30) else {
        panic!("not a node state");
    };
    assert_eq!(sharing, vec![30, 31]);
}

#[test]
fn nodes_free_transient_set_validate_discard() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    // A rigid FREE body at the origin with a tip 2 up its z axis.
    client
        .node_create(40, 0, "body", free(false), Transform3::IDENTITY)
        .unwrap();
    client
        .node_create(
            41,
            40,
            "tip",
            NodeKindSpec::Neutral,
            Transform3::translation(0.0, 0.0, 2.0),
        )
        .unwrap();
    let transient = Transform3::translation(1.0, 0.0, 0.0);
    client
        .send(Operation::NodeTransientSetFree {
            id: 40,
            transform: transient,
        })
        .unwrap();
    assert_eq!(sync_errors(&mut client), vec![]);
    // The current state is unchanged; the state shows the transient value.
    assert_transform(&global(&mut client, 41), at(0.0, 0.0, 2.0));
    let Reply::NodeState {
        transient: held,
        variable,
        ..
    } = state(&mut client, 40)
    else {
        panic!("not a node state");
    };
    assert_eq!(held, Some(TransientSpec::Transform(transient)));
    assert_eq!(variable, Some(Transform3::IDENTITY));
    client.node_transient_discard(40).unwrap();
    let Reply::NodeState {
        transient: held, ..
    } = state(&mut client, 40)
    else {
        panic!("not a node state");
    };
    assert_eq!(held, None);
    assert_transform(&global(&mut client, 41), at(0.0, 0.0, 2.0));
    // Validated: the tip at (1, 0, 0) + (0, 0, 2).
    client
        .send(Operation::NodeTransientSetFree {
            id: 40,
            transform: transient,
        })
        .unwrap();
    client.node_transient_validate(40).unwrap();
    assert_transform(&global(&mut client, 41), at(1.0, 0.0, 2.0));
    // Refusals: a JOINT takes no transient transform (9105), a rigid FREE
    // no scaled one (9005), an unknown node (9101).
    build_arm(&mut client);
    let mut scaled = Transform3::IDENTITY;
    scaled.rows[0][0] = 2.0;
    for (id, transform) in [(SHOULDER, transient), (40, scaled), (9999, transient)] {
        client
            .send(Operation::NodeTransientSetFree { id, transform })
            .unwrap();
    }
    assert_eq!(
        sync_errors(&mut client),
        vec![
            ErrorCode::NOT_A_FREE_NODE,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::UNKNOWN_NODE,
        ]
    );
    let Reply::NodeState {
        transient: held, ..
    } = state(&mut client, 40)
    else {
        panic!("not a node state");
    };
    assert_eq!(held, None);
}

const CAMERA: i32 = 20;
const VIEW: i32 = 21;

fn parallel_camera(lookat: CameraLookat) -> CameraSpec {
    CameraSpec {
        projection: CameraProjection::Parallel {
            window: [-2.0, 2.0, -1.0, 1.0],
        },
        near: 1.0,
        far: 10.0,
        zoom: 1.0,
        lookat,
    }
}

#[test]
fn nodes_camera_looks_at_a_moving_view_node() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    // The camera 5 up the world z axis; the view node a FREE at the origin.
    client
        .node_create(
            CAMERA,
            0,
            "camera",
            NodeKindSpec::Camera,
            Transform3::translation(0.0, 0.0, 5.0),
        )
        .unwrap();
    client
        .node_create(VIEW, 0, "view", free(false), Transform3::IDENTITY)
        .unwrap();
    // Before node_set_camera: no parameters, the camera's own frame.
    let Reply::NodeState { camera, .. } = state(&mut client, CAMERA) else {
        panic!("not a node state");
    };
    assert_eq!(camera, None);
    assert_transform(&global(&mut client, CAMERA), at(0.0, 0.0, 5.0));
    let spec = parallel_camera(CameraLookat::To {
        view_node: VIEW,
        up: [0.0, 1.0, 0.0],
    });
    client
        .send(Operation::NodeSetCamera {
            id: CAMERA,
            camera: spec,
        })
        .unwrap();
    assert_eq!(sync_errors(&mut client), vec![]);
    // Eye (0, 0, 5), target (0, 0, 0): n = eye - target = (0, 0, 1),
    // u = up x n = (0, 1, 0) x (0, 0, 1) = (1, 0, 0), v = n x u =
    // (0, 1, 0): the camera frame is the world's axes at (0, 0, 5).
    assert_transform(&global(&mut client, CAMERA), at(0.0, 0.0, 5.0));
    let Reply::NodeState { camera, .. } = state(&mut client, CAMERA) else {
        panic!("not a node state");
    };
    assert_eq!(camera, Some(spec));
    // The view node moves to (5, 0, 5): n = (0, 0, 5) - (5, 0, 5) =
    // (-5, 0, 0), normalised (-1, 0, 0); u = (0, 1, 0) x (-1, 0, 0) =
    // (0, 0, 1); v = n x u = (-1, 0, 0) x (0, 0, 1) = (0, 1, 0). The
    // columns of world_from_camera are u, v, n and the eye: the camera's
    // -z, (1, 0, 0), points from the eye at the view node.
    client
        .node_set_free(VIEW, Transform3::translation(5.0, 0.0, 5.0))
        .unwrap();
    let turned = [
        [0.0, 0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 5.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    assert_transform(&global(&mut client, CAMERA), turned);
    // The variable transform is that rotation alone, the initial one
    // being the translation to (0, 0, 5).
    let Reply::NodeState { variable, .. } = state(&mut client, CAMERA) else {
        panic!("not a node state");
    };
    let mut rotation = turned;
    rotation[2][3] = 0.0;
    assert_transform(&variable.unwrap(), rotation);
    // A deleted view node leaves the camera where it was.
    client.node_delete(VIEW).unwrap();
    assert_transform(&global(&mut client, CAMERA), turned);
}

#[test]
fn nodes_camera_refusals_change_nothing() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    client
        .node_create(
            CAMERA,
            0,
            "camera",
            NodeKindSpec::Camera,
            Transform3::translation(0.0, 0.0, 5.0),
        )
        .unwrap();
    client
        .node_create(VIEW, 0, "view", free(false), Transform3::IDENTITY)
        .unwrap();
    // A view node at the eye: (0, 0, 5).
    client
        .node_create(
            22,
            0,
            "at the eye",
            NodeKindSpec::Neutral,
            Transform3::translation(0.0, 0.0, 5.0),
        )
        .unwrap();
    let to = |view_node, up| CameraLookat::To { view_node, up };
    let mut zoomless = parallel_camera(CameraLookat::Default);
    zoomless.zoom = 0.0;
    let mut flat = parallel_camera(CameraLookat::Default);
    flat.far = flat.near;
    let perspective_behind = CameraSpec {
        projection: CameraProjection::Perspective {
            field_of_view: 1.0,
            aspect: 1.0,
        },
        near: -1.0,
        far: 10.0,
        zoom: 1.0,
        lookat: CameraLookat::Default,
    };
    let cases = [
        (VIEW, parallel_camera(CameraLookat::Default)),
        (9999, parallel_camera(CameraLookat::Default)),
        (CAMERA, zoomless),
        (CAMERA, flat),
        (CAMERA, perspective_behind),
        (CAMERA, parallel_camera(to(9999, [0.0, 1.0, 0.0]))),
        (CAMERA, parallel_camera(to(CAMERA, [0.0, 1.0, 0.0]))),
        (CAMERA, parallel_camera(to(22, [0.0, 1.0, 0.0]))),
        (CAMERA, parallel_camera(to(VIEW, [0.0, 0.0, 0.0]))),
        (CAMERA, parallel_camera(to(VIEW, [0.0, 0.0, 1.0]))),
    ];
    for (id, camera) in cases {
        client
            .send(Operation::NodeSetCamera { id, camera })
            .unwrap();
    }
    assert_eq!(
        sync_errors(&mut client),
        vec![
            ErrorCode::NOT_A_CAMERA,
            ErrorCode::UNKNOWN_NODE,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::BAD_PLANES,
            ErrorCode::BAD_PRP,
            ErrorCode::UNKNOWN_NODE,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::BAD_VPN,
            ErrorCode::BAD_VUP,
            ErrorCode::BAD_VUP_VPN,
        ]
    );
    let Reply::NodeState { camera, .. } = state(&mut client, CAMERA) else {
        panic!("not a node state");
    };
    assert_eq!(camera, None);
    assert_transform(&global(&mut client, CAMERA), at(0.0, 0.0, 5.0));
}

#[test]
fn nodes_memorised_steps_and_derivatives() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    build_arm(&mut client);
    // Three steps: q1 = 0.1, then 0.3, then 0.6.
    client.node_set_dof(SHOULDER, 0.1).unwrap();
    client.send(Operation::NodeEndStep).unwrap();
    client.node_set_dof(SHOULDER, 0.3).unwrap();
    client.send(Operation::NodeEndStep).unwrap();
    client.node_set_dof(SHOULDER, 0.6).unwrap();
    assert_eq!(sync_errors(&mut client), vec![]);
    let Reply::NodeState {
        dof_history,
        variable,
        ..
    } = state(&mut client, SHOULDER)
    else {
        panic!("not a node state");
    };
    assert_eq!(dof_history, Some([0.6, 0.3, 0.1]));
    // A rotational joint's variable transform is Rz(0.6).
    let (s, c) = 0.6_f64.sin_cos();
    assert_transform(
        &variable.unwrap(),
        [
            [c, -s, 0.0, 0.0],
            [s, c, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // Over steps of 0.5 s: first (0.6 - 0.3) / 0.5 = 0.6, second
    // (0.6 - 2 * 0.3 + 0.1) / 0.25 = 0.4.
    let Reply::NodeDerivatives { first, second } = ask(
        &mut client,
        Operation::InquireNodeDerivatives {
            id: SHOULDER,
            time_step: 0.5,
        },
    )
    .unwrap() else {
        panic!("not derivatives");
    };
    assert_close(first, 0.6);
    assert_close(second, 0.4);
    // The elbow never moved: its history is 0, 0, 0 and its derivatives 0.
    let Reply::NodeState { dof_history, .. } = state(&mut client, ELBOW) else {
        panic!("not a node state");
    };
    assert_eq!(dof_history, Some([0.0, 0.0, 0.0]));
    // Refusals: a time step that is not positive (9005), a node that is
    // not a JOINT (9104), an unknown node (9101).
    let refusals = [
        (SHOULDER, 0.0, ErrorCode::BAD_ARGUMENT),
        (HAND, 0.5, ErrorCode::NOT_A_JOINT),
        (9999, 0.5, ErrorCode::UNKNOWN_NODE),
    ];
    for (id, time_step, code) in refusals {
        let op = Operation::InquireNodeDerivatives { id, time_step };
        assert_eq!(ask(&mut client, op), Err(code));
    }
    assert_eq!(
        ask(&mut client, Operation::InquireNodeState { id: 9999 }),
        Err(ErrorCode::UNKNOWN_NODE)
    );
}

#[test]
fn nodes_keyframes_seek_to_a_time() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    build_arm(&mut client);
    // The shoulder's keys: 0 at 0 s (tension 0.5), 1 at 1 s, 0 at 2 s.
    let eased = TcbSpec {
        tension: 0.5,
        ..CATMULL_ROM
    };
    client
        .send(Operation::NodeKeyframesSet {
            id: SHOULDER,
            track: dof_track(&[
                (0.0, 0.0, eased),
                (1.0, 1.0, CATMULL_ROM),
                (2.0, 0.0, CATMULL_ROM),
            ]),
        })
        .unwrap();
    client.send(Operation::NodeSeek { time: 0.5 }).unwrap();
    assert_eq!(sync_errors(&mut client), vec![]);
    // Segment 0 -> 1 at s = 0.5: h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8.
    // Key 0 (first, so its back chord is 0): D+_0 = (1 - T)(1 + C)(1 - B)/2
    // * fwd = 0.5 * 1 / 2 * 1 = 0.25. Key 1 (Catmull-Rom, equal spacing):
    // D-_1 = (back + fwd) / 2 = (1 + (-1)) / 2 = 0. So
    // q = 0 / 2 + 0.25 / 8 + 1 / 2 - 0 / 8 = 0.53125.
    assert_close(dof(&mut client, SHOULDER), 0.53125);
    // At 1.5 s: D+_1 = 0, key 2 (last, its fwd chord 0): D-_2 = back / 2 =
    // -0.5; q = 1 / 2 + 0 + 0 - (-0.5) / 8 = 0.5625.
    client.send(Operation::NodeSeek { time: 1.5 }).unwrap();
    assert_close(dof(&mut client, SHOULDER), 0.5625);
    let Reply::NodeState { has_track, .. } = state(&mut client, SHOULDER) else {
        panic!("not a node state");
    };
    assert!(has_track);
    assert_eq!(
        ask(&mut client, Operation::InquireNodeAnimation).unwrap(),
        Reply::NodeAnimation {
            time: 1.5,
            rate: 0.0,
            looped: false,
            range: Some([0.0, 2.0]),
            tracks: vec![SHOULDER],
        }
    );
    // A key outside the joint's limits is clamped when applied: a joint
    // with limits [0, 0.5] keyed to 1 at 1 s sits at 0.5 there.
    client
        .node_create(
            5,
            0,
            "narrow",
            NodeKindSpec::Joint {
                translational: false,
                limits: [0.0, 0.5],
            },
            Transform3::IDENTITY,
        )
        .unwrap();
    client
        .send(Operation::NodeKeyframesSet {
            id: 5,
            track: dof_track(&[(0.0, 0.0, CATMULL_ROM), (1.0, 1.0, CATMULL_ROM)]),
        })
        .unwrap();
    client.send(Operation::NodeSeek { time: 1.0 }).unwrap();
    assert_close(dof(&mut client, 5), 0.5);
    // A FREE node's track: translations keyed 0 at 0 s and (2, 0, 0) at
    // 2 s, Catmull-Rom: at 1 s, end tangents half the chord, (1, 0, 0)
    // each; x = 0 / 2 + 1 / 8 + 2 / 2 - 1 / 8 = 1.
    client
        .node_create(40, 0, "body", free(false), Transform3::IDENTITY)
        .unwrap();
    let free_key = |time, x| FreeKey {
        time,
        transform: Transform3::translation(x, 0.0, 0.0),
        tcb: CATMULL_ROM,
    };
    client
        .send(Operation::NodeKeyframesSet {
            id: 40,
            track: KeyframeTrack::Free {
                keys: vec![free_key(0.0, 0.0), free_key(2.0, 2.0)],
            },
        })
        .unwrap();
    client.send(Operation::NodeSeek { time: 1.0 }).unwrap();
    assert_transform(&global(&mut client, 40), at(1.0, 0.0, 0.0));
    // Removing a track.
    client
        .send(Operation::NodeKeyframesSet {
            id: 5,
            track: KeyframeTrack::None,
        })
        .unwrap();
    let Reply::NodeAnimation { tracks, .. } =
        ask(&mut client, Operation::InquireNodeAnimation).unwrap()
    else {
        panic!("not the animation");
    };
    assert_eq!(tracks, vec![SHOULDER, 40]);
}

#[test]
fn nodes_keyframe_refusals_change_nothing() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = connect(&daemon);
    build_arm(&mut client);
    client
        .node_create(40, 0, "body", free(false), Transform3::IDENTITY)
        .unwrap();
    let one_key = dof_track(&[(0.0, 0.3, CATMULL_ROM)]);
    let mut scaled = Transform3::IDENTITY;
    scaled.rows[0][0] = 2.0;
    let set = |id, track| Operation::NodeKeyframesSet { id, track };
    let wild = TcbSpec {
        tension: 2.0,
        ..CATMULL_ROM
    };
    let ops = [
        set(9999, one_key.clone()),
        set(40, one_key.clone()),
        set(
            SHOULDER,
            KeyframeTrack::Free {
                keys: vec![FreeKey {
                    time: 0.0,
                    transform: Transform3::IDENTITY,
                    tcb: CATMULL_ROM,
                }],
            },
        ),
        set(SHOULDER, dof_track(&[])),
        set(
            SHOULDER,
            dof_track(&[(1.0, 0.0, CATMULL_ROM), (0.0, 0.0, CATMULL_ROM)]),
        ),
        set(SHOULDER, dof_track(&[(0.0, 0.0, wild)])),
        set(
            40,
            KeyframeTrack::Free {
                keys: vec![FreeKey {
                    time: 0.0,
                    transform: scaled,
                    tcb: CATMULL_ROM,
                }],
            },
        ),
        Operation::NodePlay {
            rate: f64::NAN,
            looped: false,
        },
        Operation::NodeSeek {
            time: f64::INFINITY,
        },
    ];
    for op in ops {
        client.send(op).unwrap();
    }
    assert_eq!(
        sync_errors(&mut client),
        vec![
            ErrorCode::UNKNOWN_NODE,
            ErrorCode::NOT_A_JOINT,
            ErrorCode::NOT_A_FREE_NODE,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::BAD_ARGUMENT,
            ErrorCode::BAD_ARGUMENT,
        ]
    );
    assert_eq!(
        ask(&mut client, Operation::InquireNodeAnimation).unwrap(),
        Reply::NodeAnimation {
            time: 0.0,
            rate: 0.0,
            looped: false,
            range: None,
            tracks: vec![],
        }
    );
}

#[test]
fn nodes_playback_moves_joints_and_tells_subscribers() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut player = connect(&daemon);
    let mut watcher = connect(&daemon);
    watcher
        .send(Operation::SubscribeNodeEvents { enabled: true })
        .unwrap();
    assert_eq!(sync_errors(&mut watcher), vec![]);
    build_arm(&mut player);
    player
        .send(Operation::NodeKeyframesSet {
            id: SHOULDER,
            track: dof_track(&[(0.0, 0.0, CATMULL_ROM), (1.0, 1.0, CATMULL_ROM)]),
        })
        .unwrap();
    // At 4 animation seconds a second, the 1 s track ends after 0.25 s.
    player
        .send(Operation::NodePlay {
            rate: 4.0,
            looped: false,
        })
        .unwrap();
    assert_eq!(sync_errors(&mut player), vec![]);
    std::thread::sleep(std::time::Duration::from_millis(600));
    assert_eq!(sync_errors(&mut watcher), vec![]);
    let events = nodes_changed(watcher.take_events());
    // First the player's batch (by the player: the arm's nodes), then
    // playback frames (by nobody), each listing the animated shoulder.
    let (edits, frames): (Vec<_>, Vec<_>) = events.iter().partition(|(by, _)| by.is_some());
    assert!(!edits.is_empty(), "{events:?}");
    assert!(edits
        .iter()
        .all(|(_, nodes)| nodes.iter().all(|id| [SHOULDER, ELBOW, HAND].contains(id))));
    assert!(frames.len() >= 2, "{events:?}");
    assert!(frames.iter().all(|(_, nodes)| nodes == &vec![SHOULDER]));
    // Playing stopped at the end, holding the last key: q1 = 1.
    assert_eq!(
        ask(&mut player, Operation::InquireNodeAnimation).unwrap(),
        Reply::NodeAnimation {
            time: 1.0,
            rate: 0.0,
            looped: false,
            range: Some([0.0, 1.0]),
            tracks: vec![SHOULDER],
        }
    );
    assert_close(dof(&mut player, SHOULDER), 1.0);
    // Nothing more arrives once it has stopped; the player, not
    // subscribed, got no events at all.
    std::thread::sleep(std::time::Duration::from_millis(100));
    assert_eq!(sync_errors(&mut watcher), vec![]);
    assert_eq!(nodes_changed(watcher.take_events()), vec![]);
    assert_eq!(nodes_changed(player.take_events()), vec![]);
    // Looping at rate 1 goes on; rate 0 pauses it.
    player
        .send(Operation::NodePlay {
            rate: 1.0,
            looped: true,
        })
        .unwrap();
    assert_eq!(sync_errors(&mut player), vec![]);
    std::thread::sleep(std::time::Duration::from_millis(100));
    let Reply::NodeAnimation {
        rate, looped, time, ..
    } = ask(&mut player, Operation::InquireNodeAnimation).unwrap()
    else {
        panic!("not the animation");
    };
    assert_eq!((rate, looped), (1.0, true));
    assert!((0.0..1.0).contains(&time), "time {time}");
    player
        .send(Operation::NodePlay {
            rate: 0.0,
            looped: true,
        })
        .unwrap();
    let Reply::NodeAnimation { rate, .. } =
        ask(&mut player, Operation::InquireNodeAnimation).unwrap()
    else {
        panic!("not the animation");
    };
    assert_eq!(rate, 0.0);
}

#[test]
fn nodes_events_reach_other_subscribed_sessions_only() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut editor = connect(&daemon);
    let mut subscribed = connect(&daemon);
    let mut unsubscribed = connect(&daemon);
    for client in [&mut editor, &mut subscribed] {
        client
            .send(Operation::SubscribeNodeEvents { enabled: true })
            .unwrap();
        assert_eq!(sync_errors(client), vec![]);
    }
    // One batch: three nodes created, two DOFs set, one refused edit.
    build_arm(&mut editor);
    editor
        .node_set_dofs(vec![SHOULDER, ELBOW], vec![FRAC_PI_2, -FRAC_PI_2])
        .unwrap();
    editor.node_set_dof(ELBOW, 4.0).unwrap();
    assert_eq!(sync_errors(&mut editor), vec![ErrorCode::OUTSIDE_LIMITS]);
    assert_eq!(sync_errors(&mut subscribed), vec![]);
    let events = nodes_changed(subscribed.take_events());
    assert!(!events.is_empty());
    assert!(events.iter().all(|(by, _)| by.is_some()));
    let mut seen: Vec<i32> = events.iter().flat_map(|(_, nodes)| nodes.clone()).collect();
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(seen, vec![SHOULDER, ELBOW, HAND]);
    for (_, nodes) in &events {
        let mut sorted = nodes.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(nodes, &sorted, "ascending and deduplicated");
    }
    assert_eq!(sync_errors(&mut unsubscribed), vec![]);
    assert_eq!(nodes_changed(unsubscribed.take_events()), vec![]);
    assert_eq!(nodes_changed(editor.take_events()), vec![]);
    // An IK solve lists the chain's joints; a deletion the whole branch.
    editor
        .node_solve_ik(HAND, Transform3::translation(2.0, 0.0, 0.0), true, 100)
        .unwrap();
    assert_eq!(sync_errors(&mut subscribed), vec![]);
    let events = nodes_changed(subscribed.take_events());
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0].1, vec![SHOULDER, ELBOW]);
    editor.node_delete(ELBOW).unwrap();
    assert_eq!(sync_errors(&mut editor), vec![]);
    assert_eq!(sync_errors(&mut subscribed), vec![]);
    let events = nodes_changed(subscribed.take_events());
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0].1, vec![ELBOW, HAND]);
    // Inquiries and refused edits send nothing; nor do edits once the
    // subscriber has unsubscribed. The subscriber's own edits reach the
    // editor, which is subscribed too.
    editor.inquire_node(SHOULDER).unwrap();
    editor.node_set_dof(9999, 0.0).unwrap();
    assert_eq!(sync_errors(&mut editor), vec![ErrorCode::UNKNOWN_NODE]);
    subscribed
        .send(Operation::SubscribeNodeEvents { enabled: false })
        .unwrap();
    subscribed.node_set_dof(SHOULDER, 0.0).unwrap();
    assert_eq!(sync_errors(&mut subscribed), vec![]);
    editor.node_set_dof(SHOULDER, 0.5).unwrap();
    assert_eq!(sync_errors(&mut editor), vec![]);
    assert_eq!(sync_errors(&mut subscribed), vec![]);
    assert_eq!(nodes_changed(subscribed.take_events()), vec![]);
    let events = nodes_changed(editor.take_events());
    assert_eq!(events.len(), 1, "{events:?}");
    assert_eq!(events[0].1, vec![SHOULDER]);
    assert!(events[0].0.is_some());
}
