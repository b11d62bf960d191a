//! Tests of the workstation tables, each from BIF text through the real
//! reader, with the expected matrices, pixels and operations worked out by
//! hand from BIF-NOTES.md sections 2.2, 2.5, 3.6, 3.7 and 5.2.

use std::path::Path;

use phigs_protocol::{
    ClipIndicator, DepthCueMode, DepthCueRepresentation, GeneralColour, HlhsrMode, LightSource,
    Limits3, Operation, ViewRepresentation,
};

use super::Workstation;
use crate::bif::ast::{Configuration, Entity};
use crate::bif::colours::ColourTable;
use crate::bif::translate::{MatrixTable, Rows};
use crate::bif::{parse_verb_file, VerbItem};

/// The entities of verb-file text, in order.
fn entities(source: &str) -> Vec<Entity> {
    match parse_verb_file(Path::new("test.vrb"), source.as_bytes()) {
        Ok((file, _)) => file
            .items
            .into_iter()
            .map(|item| match item {
                VerbItem::Statement(statement) => statement.entity,
                VerbItem::Test(test) => panic!("unexpected test loop {test:?}"),
            })
            .collect(),
        Err(error) => panic!("the test text does not parse: {error}"),
    }
}

fn one(source: &str) -> Entity {
    let mut all = entities(source);
    assert_eq!(all.len(), 1, "{all:?}");
    all.remove(0)
}

/// The operations of `source`'s one entity on `workstation`.
fn operations(
    workstation: &mut Workstation,
    matrices: &MatrixTable,
    colours: &mut ColourTable,
    source: &str,
) -> Result<Vec<Operation>, String> {
    workstation
        .entity(&one(source), matrices, colours)?
        .ok_or_else(|| format!("{source} gave no operations"))
}

/// The view representation of the one SetViewRepresentation3 in `ops`.
fn view(ops: &[Operation]) -> (i32, ViewRepresentation) {
    match ops {
        [Operation::SetViewRepresentation3 {
            workstation: 1,
            index,
            representation,
        }] => (*index, *representation),
        other => panic!("not one view representation: {other:?}"),
    }
}

fn assert_rows_near(got: &Rows, expected: &Rows) {
    for (got_row, expected_row) in got.iter().zip(expected) {
        for (g, e) in got_row.iter().zip(expected_row) {
            assert!((g - e).abs() < 1e-6, "{got:?} is not {expected:?}");
        }
    }
}

fn assert_near(got: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (got - expected).abs() <= tolerance,
        "{what}: got {got}, expected {expected}"
    );
}

/// `world` through `view` into NPC, with the homogeneous divide.
fn npc_from_world(view: &ViewRepresentation, world: [f64; 3]) -> [f64; 3] {
    let apply = |m: &[[f32; 4]; 4], p: [f64; 4]| {
        [0, 1, 2, 3].map(|i| (0..4).map(|k| f64::from(m[i][k]) * p[k]).sum::<f64>())
    };
    let view_point = apply(&view.orientation.rows, [world[0], world[1], world[2], 1.0]);
    let h = apply(&view.mapping.rows, view_point);
    [h[0] / h[3], h[1] / h[3], h[2] / h[3]]
}

/// The workstation transformation of the window and viewport in `setup`,
/// as ISO 9592 maps them (one scale for x and y, the smaller that fits, the
/// lower left corners together), then y turned down: NPC to frame pixels.
fn device_from_npc(setup: &[Operation], height: f64) -> impl Fn([f64; 3]) -> [f64; 2] {
    let window = setup.iter().find_map(|op| match op {
        Operation::SetWorkstationWindow3 { window, .. } => Some(*window),
        _ => None,
    });
    let viewport = setup.iter().find_map(|op| match op {
        Operation::SetWorkstationViewport3 { viewport, .. } => Some(*viewport),
        _ => None,
    });
    let (Some(w), Some(v)) = (window, viewport) else {
        panic!("no workstation window and viewport in {setup:?}");
    };
    let f = f64::from;
    let scale = ((f(v.x_max) - f(v.x_min)) / (f(w.x_max) - f(w.x_min)))
        .min((f(v.y_max) - f(v.y_min)) / (f(w.y_max) - f(w.y_min)));
    move |npc| {
        let x = f(v.x_min) + (npc[0] - f(w.x_min)) * scale;
        let y = f(v.y_min) + (npc[1] - f(w.y_min)) * scale;
        [x, height - y]
    }
}

fn limits(x_max: f32, y_max: f32) -> Limits3 {
    Limits3 {
        x_max,
        y_max,
        ..Limits3::UNIT
    }
}

#[test]
fn size_aspect_and_configuration() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    assert_eq!(workstation.id(), 1);
    assert_eq!(workstation.size(), (900, 720));
    assert_eq!(workstation.aspect(), 1.25);

    // The data's configurations: RGB, either buffer mode, true or pseudo colour.
    for source in [
        "CONFIGURATION RGB DOUBLE_BUFFER PSEUDO_COLOR ;",
        "CONFIGURATION RGB SINGLE_BUFFER TRUE_COLOR ;",
    ] {
        let Entity::Configuration(configuration) = one(source) else {
            panic!("{source} is no CONFIGURATION");
        };
        workstation.configure(&configuration)?;
        assert_eq!(workstation.size(), (900, 720));
    }
    let Entity::Configuration(configuration) = one("CONFIGURATION WINDOW_SIZE 720 900 ;") else {
        panic!("no CONFIGURATION");
    };
    workstation.configure(&configuration)?;
    assert_eq!(workstation.size(), (720, 900));
    assert_eq!(workstation.aspect(), 0.8);

    // Refusals name the option and change nothing.
    let Entity::Configuration(hsv) = one("CONFIGURATION HSV WINDOW_SIZE 10 10 ;") else {
        panic!("no CONFIGURATION");
    };
    let refusal = workstation.configure(&hsv).err().unwrap_or_default();
    assert!(refusal.contains("HSV"), "{refusal}");
    assert_eq!(workstation.size(), (720, 900));
    let zero = Configuration {
        window_size: Some([0, 720]),
        ..Configuration::default()
    };
    let refusal = workstation.configure(&zero).err().unwrap_or_default();
    assert!(refusal.contains("WINDOW_SIZE 0 720"), "{refusal}");
    assert_eq!(workstation.size(), (720, 900));
    Ok(())
}

#[test]
fn setup_window_viewport_hlhsr_and_colour_table() {
    let setup = Workstation::new(1, 900, 720).setup_operations();
    let colour = |index, colour| Operation::SetColourRepresentation {
        workstation: 1,
        index,
        colour,
    };
    assert_eq!(
        setup,
        vec![
            // a = 1.25: NPC [0, 1] x [0, 1 / 1.25 = 0.8].
            Operation::SetWorkstationWindow3 {
                workstation: 1,
                window: limits(1.0, 0.8),
            },
            Operation::SetWorkstationViewport3 {
                workstation: 1,
                viewport: limits(900.0, 720.0),
            },
            Operation::SetHlhsrMode {
                workstation: 1,
                mode: HlhsrMode::ZBuffer,
            },
            colour(0, [0.0, 0.0, 0.0]),
            // BIF index i is PHIGS i + 1: black, white, red, green, blue,
            // cyan, magenta, yellow.
            colour(1, [0.0, 0.0, 0.0]),
            colour(2, [1.0, 1.0, 1.0]),
            colour(3, [1.0, 0.0, 0.0]),
            colour(4, [0.0, 1.0, 0.0]),
            colour(5, [0.0, 0.0, 1.0]),
            colour(6, [0.0, 1.0, 1.0]),
            colour(7, [1.0, 0.0, 1.0]),
            colour(8, [1.0, 1.0, 0.0]),
        ]
    );
    // a = 720 / 900 = 0.8 < 1: NPC [0, 0.8] x [0, 1].
    let tall = Workstation::new(3, 720, 900).setup_operations();
    assert_eq!(
        tall[..2],
        [
            Operation::SetWorkstationWindow3 {
                workstation: 3,
                window: limits(0.8, 1.0),
            },
            Operation::SetWorkstationViewport3 {
                workstation: 3,
                viewport: limits(720.0, 900.0),
            },
        ]
    );
}

/// BIF-NOTES 5.2: with 900x720 and `DEFAULT_VIEW_SPECIFICATION 1 500`,
/// world (x, y, 0) lands at pixel x = 450 + 0.72 x, y = 360 - 0.72 y. The
/// window [-500, 500]^2 grows to u in [-625, 625] (width 1000 x 1.25); it
/// maps onto NPC [0, 1] x [0, 0.8], which the workstation transformation
/// scales by 900 onto the 900x720 viewport: 900 / 1250 = 0.72 pixels per
/// world unit, and the origin lands at the middle (450, 360).
#[test]
fn default_parallel_view_lands_where_the_notes_say() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    let pixel = device_from_npc(&workstation.setup_operations(), 720.0);
    let ops = operations(
        &mut workstation,
        &MatrixTable::default(),
        &mut ColourTable::default(),
        "DEFAULT_VIEW_SPECIFICATION 1 500 PARALLEL ;",
    )?;
    let (index, view) = view(&ops);
    assert_eq!(index, 1);
    assert_eq!(view.clip_limits, limits(1.0, 0.8));
    assert_eq!(
        [view.xy_clip, view.back_clip, view.front_clip],
        [ClipIndicator::Clip; 3]
    );
    for (world, expected) in [
        ([0.0, 0.0, 0.0], [450.0, 360.0]),
        ([625.0, 500.0, 0.0], [900.0, 0.0]),
        ([-625.0, -500.0, 0.0], [0.0, 720.0]),
        // 450 + 72 = 522, 360 + 144 = 504.
        ([100.0, -200.0, 0.0], [522.0, 504.0]),
        // Parallel along z: depth does not move a point.
        ([100.0, -200.0, 300.0], [522.0, 504.0]),
    ] {
        let got = pixel(npc_from_world(&view, world));
        assert_near(got[0], expected[0], 1e-3, &format!("x of {world:?}"));
        assert_near(got[1], expected[1], 1e-3, &format!("y of {world:?}"));
    }
    // Depth: back plane -1000 is NPC z 0, front plane +1000 is 1 (nearest),
    // linear between.
    for (z, npc_z) in [(-1000.0, 0.0), (0.0, 0.5), (500.0, 0.75), (1000.0, 1.0)] {
        let got = npc_from_world(&view, [0.0, 0.0, z])[2];
        assert_near(got, npc_z, 1e-6, &format!("NPC z of world z {z}"));
    }
    Ok(())
}

/// In PERSPECTIVE the PRP is (0, 0, 2.13 x 500 = 1065): a point at depth z
/// projects onto the view plane scaled by 1065 / (1065 - z) about the axis.
#[test]
fn default_perspective_view_scales_by_depth() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    let pixel = device_from_npc(&workstation.setup_operations(), 720.0);
    let ops = operations(
        &mut workstation,
        &MatrixTable::default(),
        &mut ColourTable::default(),
        "DEFAULT_VIEW_SPECIFICATION 2 500 PERSPECTIVE ;",
    )?;
    let (index, view) = view(&ops);
    assert_eq!(index, 2);
    for (world, expected) in [
        ([0.0, 0.0, 0.0], [450.0, 360.0]),
        ([625.0, 500.0, 0.0], [900.0, 0.0]),
        ([100.0, -200.0, 0.0], [522.0, 504.0]),
        // z = 465: scale 1065 / 600 = 1.775, so (177.5, 88.75) on the view
        // plane: x = 450 + 0.72 x 177.5 = 577.8, y = 360 - 0.72 x 88.75 = 296.1.
        ([100.0, 50.0, 465.0], [577.8, 296.1]),
        // z = -1065: scale 1/2, (-300, 200) -> (-150, 100): x = 342, y = 288.
        ([-300.0, 200.0, -1065.0], [342.0, 288.0]),
    ] {
        let got = pixel(npc_from_world(&view, world));
        assert_near(got[0], expected[0], 1e-3, &format!("x of {world:?}"));
        assert_near(got[1], expected[1], 1e-3, &format!("y of {world:?}"));
    }
    for (z, npc_z) in [(-1000.0, 0.0), (1000.0, 1.0)] {
        let got = npc_from_world(&view, [0.0, 0.0, z])[2];
        assert_near(got, npc_z, 1e-5, &format!("NPC z of world z {z}"));
    }
    Ok(())
}

#[test]
fn view_orientation_matrices() -> Result<(), String> {
    let workstation = Workstation::new(1, 900, 720);
    let orient = |source: &str| match one(source) {
        Entity::ViewOrientation3(v) => workstation.view_orientation(&v),
        other => panic!("{other:?}"),
    };
    // Axes unchanged, the VRP moved to the origin.
    assert_rows_near(
        &orient("VIEW_ORIENTATION3 5 1 2 3 0 0 1 0 1 0 ;")?,
        &[
            [1.0, 0.0, 0.0, -1.0],
            [0.0, 1.0, 0.0, -2.0],
            [0.0, 0.0, 1.0, -3.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // VPN +x, VUP +y: n = x, u = VUP x VPN = (0, 1, 0) x (1, 0, 0) = (0, 0, -1),
    // v = n x u = (1, 0, 0) x (0, 0, -1) = (0, 1, 0).
    assert_rows_near(
        &orient("VIEW_ORIENTATION3 5 0 0 0 1 0 0 0 1 0 ;")?,
        &[
            [0.0, 0.0, -1.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // VUP parallel to VPN: PHIGS error 161.
    let refusal = orient("VIEW_ORIENTATION3 5 0 0 0 0 0 1 0 0 2 ;")
        .err()
        .unwrap_or_default();
    assert!(refusal.contains("161"), "{refusal}");
    Ok(())
}

/// Window [-1, 1]^2, parallel from (0, 0, 10) (no shear: the window's
/// centre is straight below), front 1, back -1, onto the unit cube.
#[test]
fn view_mapping_corrects_the_window_to_the_aspect() -> Result<(), String> {
    let workstation = Workstation::new(1, 900, 720);
    let map = |source: &str| match one(source) {
        Entity::ViewMapping3(v) => workstation.view_mapping(&v),
        other => panic!("{other:?}"),
    };
    // No MATCH_VIEW_AREA: GROW to a = 1.25, the width 2 x 1.25 = 2.5:
    // x = (u + 1.25) / 2.5, y = (v + 1) / 2, z = (n + 1) / 2.
    assert_rows_near(
        &map("VIEW_MAPPING3 6 -1 1 -1 1 PARALLEL 0 0 10 1 -1 ;")?,
        &[
            [0.4, 0.0, 0.0, 0.5],
            [0.0, 0.5, 0.0, 0.5],
            [0.0, 0.0, 0.5, 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // View area 0.5 x 1: A = 1.25 x 0.5 = 0.625; ADJUST_Y: height 2 / 0.625
    // = 3.2, y = (v + 1.6) / 3.2.
    assert_rows_near(
        &map("VIEW_MAPPING3 6 -1 1 -1 1 PARALLEL 0 0 10 1 -1 \
             MATCH_VIEW_AREA { 0 0.5 0 1 ADJUST_Y } ;")?,
        &[
            [0.5, 0.0, 0.0, 0.5],
            [0.0, 0.3125, 0.0, 0.5],
            [0.0, 0.0, 0.5, 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // ADJUST_X on [-1, 1] x [-2, 2]: width 4 x 1.25 = 5: x = (u + 2.5) / 5.
    assert_rows_near(
        &map("VIEW_MAPPING3 6 -1 1 -2 2 PARALLEL 0 0 10 1 -1 \
             MATCH_VIEW_AREA { 0 1 0 1 ADJUST_X } ;")?,
        &[
            [0.2, 0.0, 0.0, 0.5],
            [0.0, 0.25, 0.0, 0.5],
            [0.0, 0.0, 0.5, 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // SHRINK on [-2, 2] x [-1, 1] (aspect 2 > 1.25): the width shrinks to
    // 2 x 1.25 = 2.5, as in the first case.
    assert_rows_near(
        &map("VIEW_MAPPING3 6 -2 2 -1 1 PARALLEL 0 0 10 1 -1 \
             MATCH_VIEW_AREA { 0 1 0 1 SHRINK } ;")?,
        &[
            [0.4, 0.0, 0.0, 0.5],
            [0.0, 0.5, 0.0, 0.5],
            [0.0, 0.0, 0.5, 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // GROW on the same window grows the height instead: 4 / 1.25 = 3.2.
    assert_rows_near(
        &map("VIEW_MAPPING3 6 -2 2 -1 1 PARALLEL 0 0 10 1 -1 \
             MATCH_VIEW_AREA { 0 1 0 1 GROW } ;")?,
        &[
            [0.25, 0.0, 0.0, 0.5],
            [0.0, 0.3125, 0.0, 0.5],
            [0.0, 0.0, 0.5, 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // The back plane in front of the front one: PHIGS error 164.
    let refusal = map("VIEW_MAPPING3 6 -1 1 -1 1 PARALLEL 0 0 10 -1 1 ;")
        .err()
        .unwrap_or_default();
    assert!(refusal.contains("164"), "{refusal}");
    Ok(())
}

/// `DEFINE_VIEW_SPECIFICATION`: the view area [0.5, 1] x [0, 1] of a
/// 900x720 window is NPC [0.5, 1] x [0, 0.8]; the mapping is T[4] followed
/// by x' = 0.5 x + 0.5, y' = 0.8 y.
#[test]
fn define_view_specification_fits_the_mapping_to_the_view_area() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    let mut matrices = MatrixTable::default();
    let unit_mapping = [
        [0.4, 0.0, 0.0, 0.5],
        [0.0, 0.5, 0.0, 0.5],
        [0.0, 0.0, 0.5, 0.5],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let orientation = [
        [1.0, 0.0, 0.0, -1.0],
        [0.0, 1.0, 0.0, -2.0],
        [0.0, 0.0, 1.0, -3.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    for (id, value) in [(3, orientation), (4, unit_mapping)] {
        if let Some(entry) = matrices.get_mut(id) {
            *entry = value;
        }
    }
    let mut colours = ColourTable::default();
    let source = "DEFINE_VIEW_SPECIFICATION 7 3 4 NO_XY_CLIP FRONT_CLIP NO_BACK_CLIP 0.5 1 0 1 ;";
    let (index, representation) = view(&operations(
        &mut workstation,
        &matrices,
        &mut colours,
        source,
    )?);
    assert_eq!(index, 7);
    assert_rows_near(
        &representation.orientation.rows.map(|r| r.map(f64::from)),
        &orientation,
    );
    // Row 1: 0.5 x (0.4, 0, 0, 0.5) + (0, 0, 0, 0.5) = (0.2, 0, 0, 0.75);
    // row 2: 0.8 x (0, 0.5, 0, 0.5) = (0, 0.4, 0, 0.4).
    assert_rows_near(
        &representation.mapping.rows.map(|r| r.map(f64::from)),
        &[
            [0.2, 0.0, 0.0, 0.75],
            [0.0, 0.4, 0.0, 0.4],
            [0.0, 0.0, 0.5, 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    assert_eq!(
        representation.clip_limits,
        Limits3 {
            x_min: 0.5,
            x_max: 1.0,
            y_min: 0.0,
            y_max: 0.8,
            z_min: 0.0,
            z_max: 1.0,
        }
    );
    assert_eq!(representation.xy_clip, ClipIndicator::NoClip);
    assert_eq!(representation.front_clip, ClipIndicator::Clip);
    assert_eq!(representation.back_clip, ClipIndicator::NoClip);

    // A view index outside 1 to 31 becomes 1, as in the reference.
    for view_index in [0, 40] {
        let source = format!(
            "DEFINE_VIEW_SPECIFICATION {view_index} 3 4 XY_CLIP FRONT_CLIP BACK_CLIP 0 1 0 1 ;"
        );
        let (index, _) = view(&operations(
            &mut workstation,
            &matrices,
            &mut colours,
            &source,
        )?);
        assert_eq!(index, 1, "{source}");
    }
    // On a 720x900 window (a = 0.8) the view area's x is scaled by 0.8.
    let mut tall = Workstation::new(1, 720, 900);
    let (_, representation) = view(&operations(
        &mut tall,
        &matrices,
        &mut colours,
        "DEFINE_VIEW_SPECIFICATION 2 3 4 XY_CLIP FRONT_CLIP BACK_CLIP 0.5 1 0 0.5 ;",
    )?);
    assert_eq!(
        representation.clip_limits,
        Limits3 {
            x_min: 0.4,
            x_max: 0.8,
            y_min: 0.0,
            y_max: 0.5,
            z_min: 0.0,
            z_max: 1.0,
        }
    );

    // Refused: a matrix id outside the table, a view area outside 0..1.
    for source in [
        "DEFINE_VIEW_SPECIFICATION 2 3 300 XY_CLIP FRONT_CLIP BACK_CLIP 0 1 0 1 ;",
        "DEFINE_VIEW_SPECIFICATION 2 3 4 XY_CLIP FRONT_CLIP BACK_CLIP 0 1.5 0 1 ;",
        "DEFINE_VIEW_SPECIFICATION 2 3 4 XY_CLIP FRONT_CLIP BACK_CLIP 0.6 0.4 0 1 ;",
    ] {
        assert!(
            operations(&mut workstation, &matrices, &mut colours, source).is_err(),
            "{source}"
        );
    }
    Ok(())
}

#[test]
fn define_light_types_transform_and_spread() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    let mut matrices = MatrixTable::default();
    // T[7] = translate (10, 0, 0) after a 90 degree turn about z.
    if let Some(entry) = matrices.get_mut(7) {
        *entry = [
            [0.0, -1.0, 0.0, 10.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
    }
    let mut colours = ColourTable::default();
    let mut light = |source: &str| -> Result<(i32, LightSource), String> {
        match operations(&mut workstation, &matrices, &mut colours, source)?.as_slice() {
            [Operation::SetLightSourceRepresentation {
                workstation: 1,
                index,
                light,
            }] => Ok((*index, *light)),
            other => panic!("{other:?}"),
        }
    };
    // No type: ambient. Index 9 is outside 1 to 8: light 1.
    assert_eq!(
        light("DEFINE_LIGHT 9 0.3 0.3 0.4 ;")?,
        (
            1,
            LightSource::Ambient {
                colour: [0.3, 0.3, 0.4]
            }
        )
    );
    assert_eq!(
        light("DEFINE_LIGHT 3 1 1 1 DIRECTIONAL_LIGHT { -1 0 0 } ;")?,
        (
            3,
            LightSource::Directional {
                colour: [1.0, 1.0, 1.0],
                direction: [-1.0, 0.0, 0.0],
            }
        )
    );
    // Position (1, 0, 0) turns to (0, 1, 0) and moves to (10, 1, 0).
    assert_eq!(
        light("DEFINE_LIGHT 2 0.5 1 0.5 POSITIONAL_LIGHT { 1 0 0 1 0.25 } LD_TRANSFORM { 7 } ;")?,
        (
            2,
            LightSource::Positional {
                colour: [0.5, 1.0, 0.5],
                position: [10.0, 1.0, 0.0],
                attenuation: [1.0, 0.25],
            }
        )
    );
    // Position (0, 0, 5) -> (10, 0, 5); direction (1, 0, 0) turns to
    // (0, 1, 0) and is not translated; 32 degrees = 32 pi / 180 = 0.558505 rad.
    let (index, spot) = light(
        "DEFINE_LIGHT 4 1 0.5 0.5 SPOT_LIGHT { 0 0 5 1 0 0 2 32 1 0.5 } LD_TRANSFORM { 7 } ;",
    )?;
    assert_eq!(index, 4);
    let LightSource::Spot {
        colour,
        position,
        direction,
        concentration,
        attenuation,
        spread_angle,
    } = spot
    else {
        panic!("{spot:?}");
    };
    assert_eq!(colour, [1.0, 0.5, 0.5]);
    assert_eq!(position, [10.0, 0.0, 5.0]);
    assert_eq!(direction, [0.0, 1.0, 0.0]);
    assert_eq!(concentration, 2.0);
    assert_eq!(attenuation, [1.0, 0.5]);
    assert_near(f64::from(spread_angle), 0.558_505_4, 1e-6, "spread");

    for source in [
        "DEFINE_LIGHT 4 1 1 1 SPOT_LIGHT { 0 0 5 1 0 0 2 200 1 0 } ;",
        "DEFINE_LIGHT 4 1.5 1 1 ;",
        "DEFINE_LIGHT 4 1 1 1 DIRECTIONAL_LIGHT { 0 0 1 } LD_TRANSFORM { 300 } ;",
    ] {
        assert!(light(source).is_err(), "{source}");
    }
    Ok(())
}

#[test]
fn define_depth_cue() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    let matrices = MatrixTable::default();
    let mut colours = ColourTable::default();
    let mut cue = |source: &str| operations(&mut workstation, &matrices, &mut colours, source);
    // tests/depthcue.v01: front plane 0.5, back 0.04, front scale 1, back 0.
    assert_eq!(
        cue("DEFINE_DEPTHCUE 1 ENABLE { 0.5 0.04 1 0 0.1 0.1 0.3 } ;")?,
        vec![Operation::SetDepthCueRepresentation {
            workstation: 1,
            index: 1,
            representation: DepthCueRepresentation {
                mode: DepthCueMode::Allowed,
                reference_planes: [0.04, 0.5],
                scaling: [0.0, 1.0],
                colour: GeneralColour::Rgb([0.1, 0.1, 0.3]),
            },
        }]
    );
    assert_eq!(
        cue("DEFINE_DEPTHCUE 15 DISABLE ;")?,
        vec![Operation::SetDepthCueRepresentation {
            workstation: 1,
            index: 15,
            representation: DepthCueRepresentation {
                mode: DepthCueMode::Suppressed,
                reference_planes: [0.0, 1.0],
                scaling: [1.0, 1.0],
                colour: GeneralColour::Rgb([0.0, 0.0, 0.0]),
            },
        }]
    );
    for source in [
        "DEFINE_DEPTHCUE 0 DISABLE ;",
        "DEFINE_DEPTHCUE 16 DISABLE ;",
        // The back plane in front of the front one.
        "DEFINE_DEPTHCUE 1 ENABLE { 0.04 0.5 1 0 0 0 0 } ;",
        "DEFINE_DEPTHCUE 1 ENABLE { 0.5 0.04 1.5 0 0 0 0 } ;",
        "DEFINE_DEPTHCUE 1 ENABLE { 0.5 0.04 1 0 0 0 2 } ;",
    ] {
        assert!(cue(source).is_err(), "{source}");
    }
    Ok(())
}

#[test]
fn colours_and_the_linked_background() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    let matrices = MatrixTable::default();
    let mut colours = ColourTable::default();
    let colour = |index, colour| Operation::SetColourRepresentation {
        workstation: 1,
        index,
        colour,
    };
    let mut run = |colours: &mut ColourTable, source: &str| {
        operations(&mut workstation, &matrices, colours, source)
    };
    // BIF index i is PHIGS index i + 1.
    assert_eq!(
        run(&mut colours, "DEFINE_COLOR 16 0.3 0.3 0.8 2 0 0.5 0 ;")?,
        vec![colour(17, [0.3, 0.3, 0.8]), colour(3, [0.0, 0.5, 0.0])]
    );
    assert_eq!(colours.get(16), Some([0.3, 0.3, 0.8]));
    assert_eq!(colours.get(2), Some([0.0, 0.5, 0.0]));
    assert_eq!(
        run(&mut colours, "BACKGROUND_COLOR_INDEX 16 ;")?,
        vec![colour(0, [0.3, 0.3, 0.8])]
    );
    // Linked: redefining BIF 16 sends the background again.
    assert_eq!(
        run(&mut colours, "DEFINE_COLOR 16 1 0 0 ;")?,
        vec![colour(17, [1.0, 0.0, 0.0]), colour(0, [1.0, 0.0, 0.0])]
    );
    assert_eq!(
        run(&mut colours, "DEFINE_COLOR 3 0 0 0.5 ;")?,
        vec![colour(4, [0.0, 0.0, 0.5])]
    );
    // BACKGROUND_COLOR unlinks.
    assert_eq!(
        run(&mut colours, "BACKGROUND_COLOR 0.1 0.1 0.3 ;")?,
        vec![colour(0, [0.1, 0.1, 0.3])]
    );
    assert_eq!(
        run(&mut colours, "DEFINE_COLOR 16 0 1 0 ;")?,
        vec![colour(17, [0.0, 1.0, 0.0])]
    );
    // An index never defined is white; the last BIF index is 254 (PHIGS 255).
    assert_eq!(
        run(&mut colours, "BACKGROUND_COLOR_INDEX 40 ;")?,
        vec![colour(0, [1.0, 1.0, 1.0])]
    );
    assert_eq!(
        run(&mut colours, "DEFINE_COLOR 254 0.5 0.5 0.5 ;")?,
        vec![colour(255, [0.5, 0.5, 0.5])]
    );

    // Refusals change nothing: the first entry of a bad list is not defined.
    let before = colours.clone();
    for source in [
        "DEFINE_COLOR 5 0 0 0 255 1 1 1 ;",
        "DEFINE_COLOR 5 0 0 0 6 1 2 1 ;",
        "BACKGROUND_COLOR_INDEX 255 ;",
        "BACKGROUND_COLOR 0 0 -1 ;",
    ] {
        assert!(run(&mut colours, source).is_err(), "{source}");
    }
    assert_eq!(colours, before);
    // The background is still linked to BIF 40 after the refused ones.
    assert_eq!(
        run(&mut colours, "DEFINE_COLOR 40 0 0 1 ;")?,
        vec![colour(41, [0.0, 0.0, 1.0]), colour(0, [0.0, 0.0, 1.0])]
    );
    Ok(())
}

#[test]
fn other_entities_are_not_workstation_entities() -> Result<(), String> {
    let mut workstation = Workstation::new(1, 900, 720);
    let matrices = MatrixTable::default();
    let mut colours = ColourTable::default();
    for source in [
        "LABEL 3 ;",
        "VIEW_ORIENTATION3 5 0 0 0 0 0 1 0 1 0 ;",
        "ACTIVE_VIEW 1 ;",
        "SLEEP 5 ;",
    ] {
        assert_eq!(
            workstation.entity(&one(source), &matrices, &mut colours)?,
            None,
            "{source}"
        );
    }
    Ok(())
}
