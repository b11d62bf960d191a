//! What the traversal state list does to the picture, over a real
//! connection on every backend: views, the workstation window, modelling
//! and view clipping, highlighting and invisibility, edges.
//!
//! Every scene is a 100 x 100 offscreen workstation; with the default view
//! and workstation transformation world (x, y) is pixel
//! (100 x, 100 (1 - y)).

use phigs_client::protocol::{
    ClipIndicator, ClipOperator, EdgeFlag, FilterKind, GeneralColour, HalfSpace3, Image,
    ImageFormat, InteriorStyle, Limits3, Matrix4, NameFilter, Operation, Points3,
    ViewRepresentation,
};
use phigs_server::render::BackendChoice;

use crate::support::{assert_probes, backends, Daemon, Probe};
use crate::workstation_common::{failures, open};

const RED: [u8; 3] = [255, 0, 0];
const CYAN: [u8; 3] = [0, 255, 255];
const BLUE: [u8; 3] = [0, 0, 255];
const BLACK: [u8; 3] = [0, 0, 0];

/// Opens workstation 1, draws `elements` into structure 1, posts it, runs
/// `after` and fetches the picture.
async fn picture(backend: BackendChoice, elements: Vec<Operation>, after: Vec<Operation>) -> Image {
    network_picture(backend, vec![(1, elements)], after).await
}

/// Opens workstation 1, fills the `structures` in order, posts structure 1,
/// runs `after` and fetches the picture.
async fn network_picture(
    backend: BackendChoice,
    structures: Vec<(i32, Vec<Operation>)>,
    after: Vec<Operation>,
) -> Image {
    let daemon = Daemon::start(backend);
    let mut client = daemon.client(&daemon.unix).await;
    let mut ops = vec![open(1, 100, 100)];
    for (id, elements) in structures {
        ops.push(Operation::OpenStructure { id });
        ops.extend(elements);
        ops.push(Operation::CloseStructure);
    }
    ops.push(Operation::PostStructure {
        workstation: 1,
        structure: 1,
        priority: 0.5,
    });
    ops.extend(after);
    assert_eq!(failures(&mut client, ops).await, vec![]);
    client.fetch_image(1, ImageFormat::Rgba8).await.unwrap()
}

fn probe(image: &Image, probes: &[Probe], backend: BackendChoice) {
    assert_probes(image, probes, 0, backend);
}

fn square(low: f32, high: f32) -> Operation {
    Operation::FillArea3 {
        points: Points3(vec![
            [low, low, 0.0],
            [high, low, 0.0],
            [high, high, 0.0],
            [low, high, 0.0],
        ]),
    }
}

/// A solid red square world [0.25, 0.75]^2: pixels 25..=74 in x and y.
fn red_square() -> Vec<Operation> {
    vec![
        Operation::SetInteriorStyle {
            style: InteriorStyle::Solid,
        },
        Operation::SetInteriorColourIndex { index: 2 },
        square(0.25, 0.75),
    ]
}

fn set_view(index: i32, representation: ViewRepresentation) -> Operation {
    Operation::SetViewRepresentation3 {
        workstation: 1,
        index,
        representation,
    }
}

fn with_view(index: i32, mut elements: Vec<Operation>) -> Vec<Operation> {
    elements.insert(0, Operation::SetViewIndex { index });
    elements
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_parallel_view_maps_the_picture() {
    // View 1 maps world to NPC by halving: the square is NPC
    // [0.125, 0.375]^2, pixels x 12.5..37.5 and rows 62.5..87.5.
    let halving = ViewRepresentation {
        mapping: Matrix4::scaling(0.5, 0.5, 1.0),
        ..ViewRepresentation::DEFAULT
    };
    for backend in backends() {
        let image = picture(
            backend,
            with_view(1, red_square()),
            vec![set_view(1, halving)],
        )
        .await;
        probe(
            &image,
            &[
                (13, 63, RED, "lower left of the mapped square"),
                (36, 86, RED, "upper right of the mapped square"),
                (50, 50, BLACK, "where view 0 would draw"),
                (38, 75, BLACK, "right of the mapped square"),
            ],
            backend,
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_perspective_view_shrinks_with_distance() {
    // The orientation moves world z = 0 to view z = -2; the mapping divides
    // by the distance: x = 0.5 + 0.5 u / -n, likewise y, z = 1 / -n. The
    // square becomes NPC [0.5625, 0.6875]^2, pixels x 56.25..68.75, rows
    // 31.25..43.75.
    let perspective = ViewRepresentation {
        orientation: Matrix4::translation(0.0, 0.0, -2.0),
        mapping: Matrix4 {
            rows: [
                [0.5, 0.0, -0.5, 0.0],
                [0.0, 0.5, -0.5, 0.0],
                [0.0, 0.0, 0.0, 1.0],
                [0.0, 0.0, -1.0, 0.0],
            ],
        },
        ..ViewRepresentation::DEFAULT
    };
    for backend in backends() {
        let image = picture(
            backend,
            with_view(2, red_square()),
            vec![set_view(2, perspective)],
        )
        .await;
        probe(
            &image,
            &[
                (57, 32, RED, "top left of the projected square"),
                (67, 42, RED, "bottom right of the projected square"),
                (55, 37, BLACK, "left of it"),
                (62, 45, BLACK, "below it"),
                (30, 50, BLACK, "where view 0 would draw"),
            ],
            backend,
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_undefined_view_index_draws_with_view_zero() {
    for backend in backends() {
        // The view table has 32 entries: 40 is beyond it.
        let image = picture(backend, with_view(40, red_square()), vec![]).await;
        probe(&image, &[(50, 50, RED, "the unmapped square")], backend);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn view_clipping_follows_its_indicator() {
    let mut limited = ViewRepresentation::DEFAULT;
    limited.clip_limits.x_max = 0.5;
    let mut unclipped = limited;
    unclipped.xy_clip = ClipIndicator::NoClip;
    for backend in backends() {
        let image = picture(
            backend,
            with_view(1, red_square()),
            vec![set_view(1, limited)],
        )
        .await;
        probe(
            &image,
            &[
                (49, 50, RED, "inside the clip limits"),
                (50, 50, BLACK, "beyond x = 0.5"),
            ],
            backend,
        );
        let image = picture(
            backend,
            with_view(1, red_square()),
            vec![set_view(1, unclipped)],
        )
        .await;
        probe(&image, &[(60, 50, RED, "no xy clipping")], backend);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_workstation_window_is_shown_in_the_viewport() {
    // Window NPC [0, 0.5]^2 on the whole 100 x 100 surface: scale 200. The
    // square's visible part [0.25, 0.5]^2 fills pixels x 50..100, rows
    // 0..50; the rest is outside the window.
    let window = Operation::SetWorkstationWindow3 {
        workstation: 1,
        window: Limits3 {
            x_max: 0.5,
            y_max: 0.5,
            ..Limits3::UNIT
        },
    };
    for backend in backends() {
        let image = picture(backend, red_square(), vec![window.clone()]).await;
        probe(
            &image,
            &[
                (50, 49, RED, "the square's corner at the window centre"),
                (99, 0, RED, "the window's top right corner"),
                (49, 49, BLACK, "left of the square"),
                (75, 50, BLACK, "below the square"),
            ],
            backend,
        );
    }
}

fn clip_volume(operator: ClipOperator, point: [f32; 3], normal: [f32; 3]) -> Operation {
    Operation::SetModellingClippingVolume3 {
        operator,
        half_spaces: vec![HalfSpace3 { point, normal }],
    }
}

fn clip_indicator(indicator: ClipIndicator) -> Operation {
    Operation::SetModellingClippingIndicator { indicator }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn modelling_clipping_replace_intersect_and_restore() {
    // Structure 1 clips to x >= 0.5 and executes structure 2, which
    // intersects that with y >= 0.5, draws the red square, restores the
    // volume it inherited (x >= 0.5) and draws a blue square
    // [0.55, 0.7] x [0.3, 0.45]. Back in structure 1 the indicator goes off
    // and a red square [0.05, 0.15]^2 is drawn whole.
    let mut child = vec![clip_volume(
        ClipOperator::Intersect,
        [0.0, 0.5, 0.0],
        [0.0, 1.0, 0.0],
    )];
    child.extend(red_square());
    child.push(Operation::RestoreModellingClippingVolume);
    child.push(Operation::SetInteriorColourIndex { index: 4 });
    child.push(Operation::FillArea3 {
        points: Points3(vec![
            [0.55, 0.3, 0.0],
            [0.7, 0.3, 0.0],
            [0.7, 0.45, 0.0],
            [0.55, 0.45, 0.0],
        ]),
    });
    let parent = vec![
        clip_indicator(ClipIndicator::Clip),
        clip_volume(ClipOperator::Replace, [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]),
        Operation::ExecuteStructure { id: 2 },
        clip_indicator(ClipIndicator::NoClip),
        Operation::SetInteriorStyle {
            style: InteriorStyle::Solid,
        },
        Operation::SetInteriorColourIndex { index: 2 },
        square(0.05, 0.15),
    ];
    for backend in backends() {
        let structures = vec![(2, child.clone()), (1, parent.clone())];
        let image = network_picture(backend, structures, vec![]).await;
        probe(
            &image,
            &[
                (60, 40, RED, "the red square's top right quarter"),
                (40, 40, BLACK, "its top left quarter, x < 0.5"),
                (52, 52, BLACK, "its bottom right quarter, y < 0.5"),
                (
                    60,
                    60,
                    BLUE,
                    "the blue square: after the restore y < 0.5 is drawn",
                ),
                (10, 90, RED, "the parent's square with NOCLIP"),
            ],
            backend,
        );
    }
}

fn names(names: &[u32]) -> Operation {
    Operation::AddNamesToSet {
        names: names.to_vec(),
    }
}

fn filter(kind: FilterKind, inclusion: &[u32], exclusion: &[u32]) -> Operation {
    Operation::SetFilter {
        workstation: 1,
        kind,
        filter: NameFilter {
            inclusion: inclusion.to_vec(),
            exclusion: exclusion.to_vec(),
        },
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn filters_highlight_and_hide_by_name() {
    // Left square [0.05, 0.35]^2 with no names; middle [0.35, 0.65]^2 in
    // set {1}; right [0.65, 0.95]^2 in set {1, 2}. Highlighting selects
    // {1} but not 3; invisibility selects {2}.
    let mut elements = vec![
        Operation::SetInteriorStyle {
            style: InteriorStyle::Solid,
        },
        Operation::SetInteriorColourIndex { index: 2 },
        square(0.05, 0.35),
        names(&[1]),
        square(0.35, 0.65),
        names(&[2]),
        square(0.65, 0.95),
    ];
    // A fourth, thin polyline in {1, 3} across the bottom: not highlighted.
    elements.push(names(&[3]));
    elements.push(Operation::RemoveNamesFromSet { names: vec![2] });
    elements.push(Operation::SetPolylineColour {
        colour: GeneralColour::Rgb([1.0, 0.0, 0.0]),
    });
    elements.push(Operation::Polyline3 {
        points: Points3(vec![[0.0, 0.025, 0.0], [1.0, 0.025, 0.0]]),
    });
    let after = vec![
        filter(FilterKind::Highlighting, &[1], &[3]),
        filter(FilterKind::Invisibility, &[2], &[]),
    ];
    for backend in backends() {
        let image = picture(backend, elements.clone(), after.clone()).await;
        probe(
            &image,
            &[
                (20, 80, RED, "no names: drawn as it is"),
                (50, 50, CYAN, "highlighted: red inverted"),
                (80, 20, BLACK, "invisible"),
                (50, 97, RED, "names {1, 3}: excluded from highlighting"),
            ],
            backend,
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn edges_are_drawn_when_the_edge_flag_is_on() {
    let mut elements = red_square();
    elements.insert(0, Operation::SetEdgeFlag { flag: EdgeFlag::On });
    elements.insert(0, Operation::SetEdgeColourIndex { index: 4 });
    elements.insert(0, Operation::SetEdgewidthScaleFactor { scale: 3.0 });
    for backend in backends() {
        let image = picture(backend, elements.clone(), vec![]).await;
        // The left edge at x = 25, 3 pixels wide: x 23.5..26.5.
        probe(
            &image,
            &[
                (22, 50, BLACK, "outside the edge"),
                (24, 50, BLUE, "the left edge"),
                (50, 24, BLUE, "the top edge"),
                (50, 50, RED, "the interior"),
            ],
            backend,
        );
    }
}
