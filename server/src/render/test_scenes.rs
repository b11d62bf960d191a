//! Frames shared by the renderer tests: the CPU and tessellation tests check
//! them against pixels worked out by hand, the wgpu tests check that wgpu
//! draws them as the CPU renderer does.

use std::sync::Arc;

use glam::{Mat4, Vec3};
use phigs_protocol::InteriorStyle;

use super::{tessellate, DeviceVertex, Frame, Viewport};
use crate::traverse::{ClipVolume, Colour, DrawItem, DrawList, Edge, NameSet, PathStep, Primitive};

/// Opaque red, as stored.
pub(crate) const RED: [u8; 4] = [255, 0, 0, 255];
/// Opaque blue, as stored.
pub(crate) const BLUE: [u8; 4] = [0, 0, 255, 255];
/// The background of the tessellated scenes: colour index 0, black.
pub(crate) const BLACK: [u8; 4] = [0, 0, 0, 255];

fn vertex(x: f32, y: f32, colour: [f32; 4]) -> DeviceVertex {
    DeviceVertex {
        position: [x, y],
        depth: 0.0,
        colour,
        hidden_surface: 1,
    }
}

/// Two triangles covering the rectangle (x0, y0)-(x1, y1).
fn rectangle(x0: f32, y0: f32, x1: f32, y1: f32, colour: [f32; 4]) -> Vec<DeviceVertex> {
    vec![
        vertex(x0, y0, colour),
        vertex(x1, y0, colour),
        vertex(x1, y1, colour),
        vertex(x0, y0, colour),
        vertex(x1, y1, colour),
        vertex(x0, y1, colour),
    ]
}

fn frame(width: u32, height: u32, vertices: Vec<DeviceVertex>) -> Frame {
    Frame {
        width,
        height,
        background: BLACK,
        vertices,
        hidden_surface_removal: false,
    }
}

const RED_F: [f32; 4] = [1.0, 0.0, 0.0, 1.0];
const BLUE_F: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

/// 8x8, a red rectangle (2, 2)-(6, 5): covers x 2..=5, y 2..=4.
pub(crate) fn integer_quad() -> Frame {
    frame(8, 8, rectangle(2.0, 2.0, 6.0, 5.0, RED_F))
}

/// 6x6, a rectangle (1.5, 1.5)-(4.5, 3.5) whose edges pass through pixel
/// centres: covers x 1..=3, y 1..=2.
pub(crate) fn half_pixel_quad() -> Frame {
    frame(6, 6, rectangle(1.5, 1.5, 4.5, 3.5, RED_F))
}

/// 8x8, a white triangle (0, 0), (8, 0), (0, 8) on black: its diagonal
/// edge x + y = 8 runs through the centres of the pixels with i + j = 7.
pub(crate) fn diagonal_triangle() -> Frame {
    let white = [1.0; 4];
    frame(
        8,
        8,
        vec![
            vertex(0.0, 0.0, white),
            vertex(8.0, 0.0, white),
            vertex(0.0, 8.0, white),
        ],
    )
}

/// 8x8, the square (1, 1)-(7, 7) split on its diagonal: red above it
/// (x >= y, the diagonal included), blue below.
pub(crate) fn split_square() -> Frame {
    frame(
        8,
        8,
        vec![
            vertex(1.0, 1.0, RED_F),
            vertex(7.0, 1.0, RED_F),
            vertex(7.0, 7.0, RED_F),
            vertex(1.0, 1.0, BLUE_F),
            vertex(7.0, 7.0, BLUE_F),
            vertex(1.0, 7.0, BLUE_F),
        ],
    )
}

/// 8x8, a red square (0.5, 0.5)-(4, 4) under a blue one (2.5, 2.5)-(7, 7).
pub(crate) fn overlapping_quads() -> Frame {
    let mut vertices = rectangle(0.5, 0.5, 4.0, 4.0, RED_F);
    vertices.extend(rectangle(2.5, 2.5, 7.0, 7.0, BLUE_F));
    frame(8, 8, vertices)
}

/// 8x8 with hidden surface removal: a blue square (0.5, 0.5)-(5, 5) at
/// depth 0.75, then a red one (2.5, 2.5)-(7, 7) behind it at depth 0.25,
/// then a green one (3, 1)-(7, 4) at depth 0 that takes no part in hidden
/// surface removal. Blue covers x, y 0..=4, red the rest of 2..=6 but for
/// green's x 3..=6, y 1..=3.
pub(crate) fn depth_tested_quads() -> Frame {
    let at_depth = |mut vertices: Vec<DeviceVertex>, depth: f32, hidden_surface: u32| {
        for vertex in &mut vertices {
            vertex.depth = depth;
            vertex.hidden_surface = hidden_surface;
        }
        vertices
    };
    let mut vertices = at_depth(rectangle(0.5, 0.5, 5.0, 5.0, BLUE_F), 0.75, 1);
    vertices.extend(at_depth(rectangle(2.5, 2.5, 7.0, 7.0, RED_F), 0.25, 1));
    vertices.extend(at_depth(
        rectangle(3.0, 1.0, 7.0, 4.0, [0.0, 1.0, 0.0, 1.0]),
        0.0,
        0,
    ));
    Frame {
        hidden_surface_removal: true,
        ..frame(8, 8, vertices)
    }
}

/// 4x1, red rising from 0 at x = 0 to 1 at x = 4 over opaque blue.
pub(crate) fn gradient() -> Frame {
    let left = [0.0, 0.0, 1.0, 1.0];
    let right = [1.0, 0.0, 1.0, 1.0];
    frame(
        4,
        1,
        vec![
            vertex(0.0, 0.0, left),
            vertex(4.0, 0.0, right),
            vertex(4.0, 1.0, right),
            vertex(0.0, 0.0, left),
            vertex(4.0, 1.0, right),
            vertex(0.0, 1.0, left),
        ],
    )
}

/// 8x8, a red triangle reaching `far` pixels out, its long edge on the line
/// x = y: covers the pixels with x >= y.
pub(crate) fn huge_triangle(far: f32) -> Frame {
    frame(
        8,
        8,
        vec![
            vertex(-far, -far, RED_F),
            vertex(far, -far, RED_F),
            vertex(far, far, RED_F),
        ],
    )
}

/// `size` x `size`, `count` small triangles of random shapes and colours,
/// from a fixed seed.
pub(crate) fn many_triangles(size: u32, count: usize) -> Frame {
    let mut state: u64 = 0x853c_49e6_748f_ea9b;
    let mut random = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let extent = size as f32;
    let mut vertices = Vec::with_capacity(count * 3);
    for _ in 0..count {
        let (cx, cy) = (random() * extent, random() * extent);
        let colour = [random(), random(), random(), 1.0];
        for _ in 0..3 {
            let x = cx + (random() - 0.5) * 12.0;
            let y = cy + (random() - 0.5) * 12.0;
            vertices.push(vertex(x, y, colour));
        }
    }
    frame(size, size, vertices)
}

/// A draw item with the list's first transform (identity when the list has
/// none), default view, no names, no clipping and the path 1:1.
pub(crate) fn item(primitive: Primitive, rgb: [f32; 3]) -> DrawItem {
    DrawItem {
        primitive,
        transform: 0,
        colour: Colour {
            index: Some(1),
            rgb,
        },
        view_index: 0,
        names: NameSet::default(),
        pick_id: 0,
        hlhsr_id: 0,
        highlighted: false,
        clip: ClipVolume::default(),
        element: PathStep {
            structure: 1,
            element: 1,
        },
        executed_by: DrawItem::POSTED_ROOT,
        surface: 0,
    }
}

/// Points in the z = 0 plane.
pub(crate) fn points(xy: &[(f32, f32)]) -> Arc<[Vec3]> {
    xy.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect()
}

/// `items` tessellated for a 100x100 viewport on a black background.
pub(crate) fn scene(items: Vec<DrawItem>) -> Frame {
    let list = DrawList {
        items,
        ..DrawList::default()
    };
    tessellate(
        &list,
        &Viewport {
            width: 100,
            height: 100,
        },
        [0.0, 0.0, 0.0],
    )
}

/// A red fill area in the given style.
pub(crate) fn fill(xy: &[(f32, f32)], style: InteriorStyle) -> Frame {
    scene(vec![item(
        Primitive::FillArea {
            points: points(xy),
            style,
            style_index: 1,
            pattern: None,
            edge: None,
        },
        [1.0, 0.0, 0.0],
    )])
}

/// The square world [0.25, 0.75]^2: device pixels 25..=74 when solid.
pub(crate) const SQUARE: [(f32, f32); 4] = [(0.25, 0.25), (0.75, 0.25), (0.75, 0.75), (0.25, 0.75)];

/// An L: the square world [0.2, 0.8]^2 less its top-right quarter
/// [0.5, 0.8]^2. Device: x 20..80, y 50..80 and x 20..50, y 20..50.
pub(crate) const L_SHAPE: [(f32, f32); 6] = [
    (0.2, 0.2),
    (0.8, 0.2),
    (0.8, 0.5),
    (0.5, 0.5),
    (0.5, 0.8),
    (0.2, 0.8),
];

/// A pentagram of radius 0.4 about the world centre, one point up, drawn as
/// one self-intersecting boundary.
pub(crate) fn pentagram() -> Vec<(f32, f32)> {
    (0..5)
        .map(|k| {
            let angle = std::f32::consts::FRAC_PI_2 + k as f32 * 4.0 * std::f32::consts::PI / 5.0;
            (0.5 + 0.4 * angle.cos(), 0.5 + 0.4 * angle.sin())
        })
        .collect()
}

/// A red polymarker of `marker_type` and size 7 at device (50.5, 50.5),
/// whose modelling transform scales by 5.
pub(crate) fn scaled_marker(marker_type: i32) -> Frame {
    let marker = item(
        Primitive::Polymarker {
            points: points(&[(0.505 / 5.0, 0.495 / 5.0)]),
            marker_type,
            size: 7.0,
        },
        [1.0, 0.0, 0.0],
    );
    let list = DrawList {
        items: vec![marker],
        transforms: vec![Mat4::from_scale(Vec3::splat(5.0))],
        ..DrawList::default()
    };
    tessellate(
        &list,
        &Viewport {
            width: 100,
            height: 100,
        },
        [0.0, 0.0, 0.0],
    )
}

/// A red polyline of width 1 from world (0.1, 0.495) to (0.9, 0.495):
/// device y 50.5, the centre of row 50.
pub(crate) fn row_polyline() -> Frame {
    scene(vec![item(
        Primitive::Polyline {
            points: points(&[(0.1, 0.495), (0.9, 0.495)]),
            linetype: 1,
            width: 1.0,
        },
        [1.0, 0.0, 0.0],
    )])
}

/// A wide red polyline with a sharp turn, for comparing backends.
pub(crate) fn wide_polyline() -> Frame {
    scene(vec![item(
        Primitive::Polyline {
            points: points(&[(0.1, 0.1), (0.6, 0.83), (0.9, 0.2), (0.3, 0.45)]),
            linetype: 1,
            width: 4.5,
        },
        [0.2, 0.7, 0.4],
    )])
}

/// A highlighted solid square with a wide edge, clipped to world x >= 0.4,
/// on a 160 x 100 surface (the workstation window covers x 0..100): the
/// modelling clip, edges, highlighting and the window edge in one frame.
pub(crate) fn clipped_highlighted_edges() -> Frame {
    let mut square = item(
        Primitive::FillArea {
            points: points(&[(0.2, 0.2), (1.2, 0.2), (1.2, 0.7), (0.2, 0.7)]),
            style: InteriorStyle::Solid,
            style_index: 1,
            pattern: None,
            edge: Some(Box::new(Edge {
                edgetype: 1,
                width: 5.0,
                colour: Colour {
                    index: Some(3),
                    rgb: [0.0, 1.0, 0.0],
                },
            })),
        },
        [1.0, 0.0, 0.0],
    );
    square.highlighted = true;
    square.clip = ClipVolume::from_planes(vec![glam::Vec4::new(1.0, 0.0, 0.0, -0.4)]);
    tessellate(
        &DrawList {
            items: vec![square],
            ..DrawList::default()
        },
        &Viewport {
            width: 160,
            height: 100,
        },
        [0.0, 0.0, 0.0],
    )
}

/// Every frame above, named, for comparing backends.
pub(crate) fn all() -> Vec<(String, Frame)> {
    let mut frames = vec![
        ("integer_quad".to_owned(), integer_quad()),
        ("half_pixel_quad".to_owned(), half_pixel_quad()),
        ("split_square".to_owned(), split_square()),
        ("overlapping_quads".to_owned(), overlapping_quads()),
        ("depth_tested_quads".to_owned(), depth_tested_quads()),
        ("gradient".to_owned(), gradient()),
        // GPUs clip in f32 clip space, which loses the line x = y when the
        // vertices are 1e9 pixels out; 1e7 is well beyond the guard band of
        // the CPU renderer, so it is still clipped there.
        ("huge_triangle".to_owned(), huge_triangle(1.0e7)),
        ("many_triangles".to_owned(), many_triangles(128, 2000)),
        (
            "solid_square".to_owned(),
            fill(&SQUARE, InteriorStyle::Solid),
        ),
        (
            "hollow_square".to_owned(),
            fill(&SQUARE, InteriorStyle::Hollow),
        ),
        ("solid_l".to_owned(), fill(&L_SHAPE, InteriorStyle::Solid)),
        (
            "pentagram".to_owned(),
            fill(&pentagram(), InteriorStyle::Solid),
        ),
        ("row_polyline".to_owned(), row_polyline()),
        ("wide_polyline".to_owned(), wide_polyline()),
        (
            "clipped_highlighted_edges".to_owned(),
            clipped_highlighted_edges(),
        ),
    ];
    for marker_type in 1..=5 {
        frames.push((format!("marker_{marker_type}"), scaled_marker(marker_type)));
    }
    frames
}
