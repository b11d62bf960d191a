//! The data hierarchy on a workstation, over a real connection on every
//! backend: a posted node branch shows its FIGURE nodes where their nodes
//! put them and moves with its joints; a transient state is drawn over the
//! current one in the transient colour; a view bound to a CAMERA node
//! follows the camera; a LIGHT node moved by a joint lights a surface.
//!
//! Every scene is a 64 x 64 offscreen workstation: with the default view
//! and workstation transformation, NPC (or world) (x, y) is pixel column
//! 64 x, row 64 (1 - y), a pixel sampled at its centre.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, PI};

use phigs_client::protocol::{
    ErrorCode, Image, ImageFormat, InteriorStyle, LightSource, Matrix4, NodeKindSpec, Operation,
    Points3, PostedNode, ReflectanceEquation, Reply, Transform3,
};
use phigs_client::Client;
use phigs_server::render::BackendChoice;

use crate::support::{assert_probes, backends, Daemon, Probe};
use crate::workstation_common::{ask, expect_errors, failures, open};

const RED: [u8; 3] = [255, 0, 0];
const GREEN: [u8; 3] = [0, 255, 0];
const CYAN: [u8; 3] = [0, 255, 255];
const WHITE: [u8; 3] = [255, 255, 255];
const BLACK: [u8; 3] = [0, 0, 0];
/// (1, 0.5, 0): 0.5 x 255 = 127.5, which rounds to 128.
const ORANGE: [u8; 3] = [255, 128, 0];

const JOINT: i32 = 1;
const FIGURE: i32 = 2;

/// The probes within one step: the transient colour's 127.5 rounds
/// either way.
fn fetch_probe(image: &Image, probes: &[Probe], backend: BackendChoice) {
    assert_probes(image, probes, 1, backend);
}

async fn picture(client: &mut Client) -> Image {
    client.fetch_image(1, ImageFormat::Rgba8).await.unwrap()
}

/// Structure `id`: a solid square of colour index `colour` over
/// `[low, high]^2` at z = 0, in view `view`.
fn square(id: i32, colour: i32, low: f32, high: f32, view: i32) -> Vec<Operation> {
    rectangle(id, colour, [low, low], [high, high], view)
}

/// Structure `id`: a solid rectangle of colour index `colour` from corner
/// `low` to corner `high` at z = 0, counter-clockwise, in view `view`.
fn rectangle(id: i32, colour: i32, low: [f32; 2], high: [f32; 2], view: i32) -> Vec<Operation> {
    let ([x0, y0], [x1, y1]) = (low, high);
    vec![
        Operation::OpenStructure { id },
        Operation::SetViewIndex { index: view },
        Operation::SetInteriorStyle {
            style: InteriorStyle::Solid,
        },
        Operation::SetInteriorColourIndex { index: colour },
        Operation::FillArea3 {
            points: Points3(vec![
                [x0, y0, 0.0],
                [x1, y0, 0.0],
                [x1, y1, 0.0],
                [x0, y1, 0.0],
            ]),
        },
        Operation::CloseStructure,
    ]
}

fn node(id: i32, father: i32, kind: NodeKindSpec, initial: Transform3) -> Operation {
    Operation::NodeCreate {
        id,
        father,
        name: String::new(),
        kind,
        initial,
    }
}

fn rotational() -> NodeKindSpec {
    NodeKindSpec::Joint {
        translational: false,
        limits: [-PI, PI],
    }
}

/// JOINT 1 under WORLD at (0.5, 0.5), FIGURE 2 on it at (0.25, 0) showing
/// structure 1, a red square over [-1/16, 1/16]^2 (8 pixels across) with a
/// green 1-pixel line through it at model y = 1/128.
///
/// At DOF q the figure's centre is (0.5 + 0.25 cos q, 0.5 + 0.25 sin q).
/// At q = 0: (0.75, 0.5), the square over x [0.6875, 0.8125] (columns
/// 44..=51), y [0.4375, 0.5625] (rows 28..=35); the line at world y =
/// 0.5078125, device row 64 - 32.5 = 31.5: pixel row 31.
fn leg() -> Vec<Operation> {
    let mut ops = square(1, 2, -0.0625, 0.0625, 0);
    ops.splice(
        ops.len() - 1..ops.len() - 1,
        [
            Operation::SetPolylineColourIndex { index: 3 },
            Operation::Polyline3 {
                points: Points3(vec![[-0.0625, 0.0078125, 0.0], [0.0625, 0.0078125, 0.0]]),
            },
        ],
    );
    ops.extend([
        node(
            JOINT,
            0,
            rotational(),
            Transform3::translation(0.5, 0.5, 0.0),
        ),
        node(
            FIGURE,
            JOINT,
            NodeKindSpec::Figure { structure: 1 },
            Transform3::translation(0.25, 0.0, 0.0),
        ),
    ]);
    ops
}

fn post_node(node: i32, priority: f32) -> Operation {
    Operation::PostNode {
        workstation: 1,
        node,
        priority,
    }
}

fn set_dof(id: i32, value: f64) -> Operation {
    Operation::NodeSetDof { id, value }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_posted_figure_is_drawn_where_its_node_is_and_moves_with_its_joint() {
    for backend in backends() {
        figure_follows_its_joint(backend).await;
    }
}

async fn figure_follows_its_joint(backend: BackendChoice) {
    let daemon = Daemon::start(backend);
    let mut client = daemon.client(&daemon.unix).await;
    let mut ops = vec![open(1, 64, 64)];
    ops.extend(leg());
    // Structure 4: a green square over x [0.75, 0.875], y [0.4375, 0.5625]
    // (columns 48..=55, rows 28..=35), posted at 0.8 over the branch at 0.5.
    ops.extend(rectangle(4, 3, [0.75, 0.4375], [0.875, 0.5625], 0));
    ops.extend([
        post_node(JOINT, 0.5),
        Operation::PostStructure {
            workstation: 1,
            structure: 4,
            priority: 0.8,
        },
    ]);
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (44, 32, RED, "the figure's left column, 44"),
            (46, 28, RED, "the figure's top row, 28"),
            (46, 35, RED, "the figure's bottom row, 35"),
            (43, 32, BLACK, "left of the figure"),
            (46, 36, BLACK, "below the figure"),
            (46, 31, GREEN, "the figure's own green line, row 31"),
            (
                49,
                32,
                GREEN,
                "structure 4 (priority 0.8) over the figure (0.5)",
            ),
            (32, 32, BLACK, "the joint's origin: a JOINT draws nothing"),
        ],
        backend,
    );

    // Re-posting the branch at 0.9 puts it over structure 4.
    let ops = vec![post_node(JOINT, 0.9)];
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (49, 32, RED, "the figure (0.9) over structure 4 (0.8)"),
            (
                53,
                32,
                GREEN,
                "structure 4 right of the figure, columns 52..=55",
            ),
        ],
        backend,
    );
    let posted = ask(
        &mut client,
        Operation::InquirePostedNodes { workstation: 1 },
    )
    .await;
    assert_eq!(
        posted,
        Reply::PostedNodes {
            nodes: vec![PostedNode {
                node: JOINT,
                priority: 0.9
            }]
        }
    );

    // DOF pi/2 turns the figure a quarter turn about (0.5, 0.5): its centre
    // at (0.5, 0.75), the square over columns 28..=35, rows 12..=19; the
    // line, turned to vertical at world x = 0.5 - 1/128, device 31.5:
    // column 31.
    assert_eq!(
        failures(&mut client, vec![set_dof(JOINT, FRAC_PI_2)]).await,
        vec![]
    );
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (33, 16, RED, "the turned figure at (0.5, 0.75)"),
            (28, 12, RED, "its top left pixel"),
            (35, 19, RED, "its bottom right pixel"),
            (31, 16, GREEN, "its line, now vertical in column 31"),
            (27, 16, BLACK, "left of it"),
            (46, 32, BLACK, "where it was"),
            (49, 32, GREEN, "structure 4, no longer covered"),
        ],
        backend,
    );

    // Unposting the branch removes the figure; deleting the joint after
    // posting it again drops the posting, and nothing is left drawn.
    let ops = vec![Operation::UnpostNode {
        workstation: 1,
        node: JOINT,
    }];
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(&image, &[(33, 16, BLACK, "unposted figure")], backend);
    let ops = vec![post_node(JOINT, 0.5), Operation::NodeDelete { id: JOINT }];
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (33, 16, BLACK, "figure of a deleted branch"),
            (49, 32, GREEN, "structure 4 still posted"),
        ],
        backend,
    );
    let posted = ask(
        &mut client,
        Operation::InquirePostedNodes { workstation: 1 },
    )
    .await;
    assert_eq!(posted, Reply::PostedNodes { nodes: vec![] });
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn node_display_operations_refuse_bad_arguments() {
    let daemon = Daemon::start(BackendChoice::Cpu);
    let mut client = daemon.client(&daemon.unix).await;
    let unknown = Some(ErrorCode::UNKNOWN_NODE);
    expect_errors(
        &mut client,
        vec![
            (post_node(JOINT, 0.5), Some(ErrorCode::NOT_WSOP)),
            (open(1, 64, 64), None),
            (
                Operation::PostNode {
                    workstation: 2,
                    node: 0,
                    priority: 0.5,
                },
                Some(ErrorCode::WS_NOT_OPEN),
            ),
            (post_node(0, 1.5), Some(ErrorCode::BAD_DISP_PRI)),
            (post_node(JOINT, 0.5), unknown),
            (
                Operation::UnpostNode {
                    workstation: 1,
                    node: JOINT,
                },
                unknown,
            ),
            (
                Operation::SetNodeTransientDisplay {
                    workstation: 1,
                    show: true,
                    colour: [1.0, -0.5, 0.0],
                },
                Some(ErrorCode::BAD_COLR),
            ),
            (
                Operation::SetViewCamera {
                    workstation: 1,
                    view_index: 0,
                    camera: None,
                },
                Some(ErrorCode::VIEW_INDX_LT_1),
            ),
            (
                Operation::SetViewCamera {
                    workstation: 1,
                    view_index: 1,
                    camera: Some(5),
                },
                unknown,
            ),
            (
                node(5, 0, NodeKindSpec::Neutral, Transform3::IDENTITY),
                None,
            ),
            (
                Operation::SetViewCamera {
                    workstation: 1,
                    view_index: 1,
                    camera: Some(5),
                },
                Some(ErrorCode::NOT_A_CAMERA),
            ),
            // Posting WORLD posts the whole hierarchy; unposting a branch
            // that is not posted does nothing.
            (post_node(0, 0.5), None),
            (
                Operation::UnpostNode {
                    workstation: 1,
                    node: 5,
                },
                None,
            ),
        ],
    )
    .await;
    let posted = ask(
        &mut client,
        Operation::InquirePostedNodes { workstation: 1 },
    )
    .await;
    assert_eq!(
        posted,
        Reply::PostedNodes {
            nodes: vec![PostedNode {
                node: 0,
                priority: 0.5
            }]
        }
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_transient_state_is_drawn_over_the_current_one_in_the_transient_colour() {
    for backend in backends() {
        transient_ghost(backend).await;
    }
}

async fn transient_ghost(backend: BackendChoice) {
    let daemon = Daemon::start(backend);
    let mut client = daemon.client(&daemon.unix).await;
    let mut ops = vec![open(1, 64, 64)];
    ops.extend(leg());
    // The transient DOF pi puts the figure's centre at (0.25, 0.5): the
    // square over columns 12..=19, rows 28..=35, the line (model y 1/128
    // turned to world y 0.5 - 1/128, device 31.5) in row 32.
    ops.extend([
        post_node(JOINT, 0.5),
        Operation::NodeTransientSet {
            id: JOINT,
            value: PI,
        },
    ]);
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (48, 33, RED, "the current state in its own colours"),
            (48, 31, GREEN, "the current state's green line"),
            (16, 30, ORANGE, "the transient state, orange by default"),
            (16, 32, ORANGE, "the transient state's line: orange too"),
            (12, 28, ORANGE, "the transient state's top left pixel"),
            (19, 35, ORANGE, "the transient state's bottom right pixel"),
            (11, 30, BLACK, "left of the transient state (row 30: not the line, whose square cap reaches the centre of column 11)"),
            (32, 32, BLACK, "between the two"),
        ],
        backend,
    );

    let hide = Operation::SetNodeTransientDisplay {
        workstation: 1,
        show: false,
        colour: [0.0, 1.0, 1.0],
    };
    assert_eq!(failures(&mut client, vec![hide]).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (16, 30, BLACK, "transient states hidden"),
            (48, 33, RED, "the current state still drawn"),
        ],
        backend,
    );

    let cyan = Operation::SetNodeTransientDisplay {
        workstation: 1,
        show: true,
        colour: [0.0, 1.0, 1.0],
    };
    assert_eq!(failures(&mut client, vec![cyan]).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (16, 30, CYAN, "the transient state in the colour set"),
            (16, 32, CYAN, "its line in that colour too"),
        ],
        backend,
    );

    // Validating makes the transient DOF current: one figure, in red, at
    // (0.25, 0.5).
    let validate = Operation::NodeTransientValidate { id: JOINT };
    assert_eq!(failures(&mut client, vec![validate]).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (16, 30, RED, "the validated state in its own colours"),
            (16, 32, GREEN, "with its own green line"),
            (48, 33, BLACK, "the old state is gone"),
        ],
        backend,
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_view_bound_to_a_camera_follows_the_camera() {
    for backend in backends() {
        camera_view(backend).await;
    }
}

async fn camera_view(backend: BackendChoice) {
    const CAMERA: i32 = 5;
    let daemon = Daemon::start(backend);
    let mut client = daemon.client(&daemon.unix).await;
    // Structure 1: a red square over [-1/16, 1/16]^2 in view 1, on FIGURE
    // 2 at world (3.5, 2, 10). CAMERA 5 at (3, 2, 10) with the default
    // parameters: parallel, window [-1, 1]^2, near -1, far 1, zoom 1,
    // looking down its -z.
    let mut ops = vec![open(1, 64, 64)];
    ops.extend(square(1, 2, -0.0625, 0.0625, 1));
    ops.extend([
        node(
            FIGURE,
            0,
            NodeKindSpec::Figure { structure: 1 },
            Transform3::translation(3.5, 2.0, 10.0),
        ),
        node(
            CAMERA,
            0,
            NodeKindSpec::Camera,
            Transform3::translation(3.0, 2.0, 10.0),
        ),
        post_node(FIGURE, 0.5),
    ]);
    assert_eq!(failures(&mut client, ops).await, vec![]);
    // View 1 is the default view: world (3.5, 2) is far off the picture.
    let image = picture(&mut client).await;
    fetch_probe(&image, &[(48, 32, BLACK, "unbound view 1")], backend);

    // Bound, view 1 is camera_from_world = T(-3, -2, -10), then the
    // camera's mapping: u, v in [-1, 1] onto NPC [0, 1], x' = (u + 1) / 2,
    // and view z from the back plane -1 to the front plane 1 onto [0, 1].
    // The figure's centre is at view (0.5, 0, 0), NPC (0.75, 0.5); its
    // half size 1/16 becomes 1/32: NPC x [0.71875, 0.78125] (columns
    // 46..=49), y [0.46875, 0.53125] (rows 30..=33).
    let bind = Operation::SetViewCamera {
        workstation: 1,
        view_index: 1,
        camera: Some(CAMERA),
    };
    assert_eq!(failures(&mut client, vec![bind.clone()]).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (
                46,
                30,
                RED,
                "the figure's top left pixel through the camera",
            ),
            (49, 33, RED, "its bottom right pixel"),
            (45, 32, BLACK, "left of it: half size, not 8 pixels"),
            (50, 32, BLACK, "right of it"),
            (
                32,
                32,
                BLACK,
                "the picture's centre, where the camera looks",
            ),
        ],
        backend,
    );
    let Reply::ViewRepresentation {
        current, requested, ..
    } = ask(
        &mut client,
        Operation::InquireViewRepresentation {
            workstation: 1,
            index: 1,
        },
    )
    .await
    else {
        panic!("inquire_view_representation answers a view representation");
    };
    let orientation = Matrix4::translation(-3.0, -2.0, -10.0);
    let mapping = Matrix4 {
        rows: [
            [0.5, 0.0, 0.0, 0.5],
            [0.0, 0.5, 0.0, 0.5],
            [0.0, 0.0, 0.5, 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ],
    };
    for view in [current, requested] {
        assert_matrix(&view.orientation, &orientation);
        assert_matrix(&view.mapping, &mapping);
        assert_eq!(view.clip_limits, phigs_client::protocol::Limits3::UNIT);
    }

    // The camera moved by (0.5, 0, 0): the figure is at the centre, NPC
    // x [0.46875, 0.53125], columns 30..=33.
    let move_camera = Operation::NodeSetFree {
        id: CAMERA,
        transform: Transform3::translation(0.5, 0.0, 0.0),
    };
    assert_eq!(failures(&mut client, vec![move_camera]).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[
            (
                30,
                30,
                RED,
                "the figure at the centre of the moved camera's view",
            ),
            (33, 33, RED, "its bottom right pixel"),
            (48, 32, BLACK, "where it was"),
        ],
        backend,
    );

    // Unbinding, or deleting the camera, gives view 1 back its own
    // matrices.
    let unbind = Operation::SetViewCamera {
        workstation: 1,
        view_index: 1,
        camera: None,
    };
    assert_eq!(failures(&mut client, vec![unbind]).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(&image, &[(32, 32, BLACK, "unbound again")], backend);
    let ops = vec![bind, Operation::NodeDelete { id: CAMERA }];
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[(32, 32, BLACK, "bound to a deleted camera")],
        backend,
    );
    let Reply::ViewRepresentation { current, .. } = ask(
        &mut client,
        Operation::InquireViewRepresentation {
            workstation: 1,
            index: 1,
        },
    )
    .await
    else {
        panic!("inquire_view_representation answers a view representation");
    };
    assert_eq!(current.orientation, Matrix4::IDENTITY);
}

fn assert_matrix(actual: &Matrix4, expected: &Matrix4) {
    for (a, e) in actual
        .rows
        .iter()
        .flatten()
        .zip(expected.rows.iter().flatten())
    {
        assert!((a - e).abs() < 1e-6, "{actual:?} is not {expected:?}");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_light_node_moved_by_a_joint_lights_a_surface() {
    for backend in backends() {
        light_follows_its_joint(backend).await;
    }
}

async fn light_follows_its_joint(backend: BackendChoice) {
    const LAMP: i32 = 3;
    let daemon = Daemon::start(backend);
    let mut client = daemon.client(&daemon.unix).await;
    // Structure 1, posted: a white square over [0.25, 0.75]^2 facing +z
    // (counter-clockwise), equation AMBIENT_DIFFUSE with the default
    // coefficients (kd = 1), light 1 active. Light 1: directional, white,
    // travelling along (1, 0, 0): N.L = (0, 0, 1).(-1, 0, 0) = 0, no light.
    let mut ops = vec![open(1, 64, 64)];
    ops.extend(square(1, 1, 0.25, 0.75, 0));
    ops.splice(
        ops.len() - 2..ops.len() - 2,
        [
            Operation::SetInteriorReflectanceEquation {
                equation: ReflectanceEquation::AmbientDiffuse,
            },
            Operation::SetLightSourceState {
                activate: vec![1],
                deactivate: vec![],
            },
        ],
    );
    let light = LightSource::Directional {
        colour: [1.0, 1.0, 1.0],
        direction: [1.0, 0.0, 0.0],
    };
    ops.extend([
        Operation::SetLightSourceRepresentation {
            workstation: 1,
            index: 1,
            light,
        },
        Operation::PostStructure {
            workstation: 1,
            structure: 1,
            priority: 0.5,
        },
    ]);
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[(32, 32, BLACK, "light 1 grazes the surface")],
        backend,
    );

    // JOINT 1 under WORLD turned by Ry(90 degrees) (its z along world x),
    // LIGHT 3 on it placing entry 1, LIGHT 4 placing the undefined entry 2
    // (ignored). world_from_lamp = Ry(90) Rz(q): the light's direction
    // (1, 0, 0) becomes Ry(90) (cos q, sin q, 0) = (0, sin q, -cos q), and
    // N.L = cos q: white times cos q.
    let ry90 = Transform3 {
        rows: [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    };
    let ops = vec![
        node(JOINT, 0, rotational(), ry90),
        node(
            LAMP,
            JOINT,
            NodeKindSpec::Light { light_index: 1 },
            Transform3::IDENTITY,
        ),
        node(
            4,
            JOINT,
            NodeKindSpec::Light { light_index: 2 },
            Transform3::IDENTITY,
        ),
        post_node(JOINT, 0.5),
    ];
    assert_eq!(failures(&mut client, ops).await, vec![]);
    let image = picture(&mut client).await;
    fetch_probe(
        &image,
        &[(32, 32, WHITE, "q = 0: the light straight down, N.L = 1")],
        backend,
    );

    // q = pi/3: N.L = cos(pi/3) = 0.5, 127.5 (127 or 128).
    assert_eq!(
        failures(&mut client, vec![set_dof(JOINT, FRAC_PI_3)]).await,
        vec![]
    );
    let image = picture(&mut client).await;
    let grey = [128, 128, 128];
    fetch_probe(
        &image,
        &[(32, 32, grey, "q = pi/3: half the light")],
        backend,
    );

    // q = pi/2: the light grazes the surface again.
    assert_eq!(
        failures(&mut client, vec![set_dof(JOINT, FRAC_PI_2)]).await,
        vec![]
    );
    let image = picture(&mut client).await;
    fetch_probe(&image, &[(32, 32, BLACK, "q = pi/2: no light")], backend);

    // The stored entry is unchanged.
    let stored = ask(
        &mut client,
        Operation::InquireLightSourceRepresentation {
            workstation: 1,
            index: 1,
        },
    )
    .await;
    assert_eq!(stored, Reply::LightSourceRepresentation { light });
}
