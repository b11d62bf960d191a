//! Tests of the translation, each from BIF text through the real reader,
//! with the expected operations worked out by hand from BIF-NOTES.md.

use std::collections::BTreeMap;
use std::path::Path;

use phigs_protocol::{
    CompositionType, CullingMode, CurveApproximation, DistinguishingMode, EdgeFlag, FacetData,
    FillAreaSetData, GeneralColour, HorizontalAlignment, InteriorStyle, Matrix4, Operation,
    Points3, PolylineShadingMethod, ReflectanceEquation, ReflectanceProperties, ShadingMethod,
    SurfaceApproximation, TextPath, TextPrecision, VertexData, VerticalAlignment,
};

use super::{TranslateError, Translator};
use crate::bif::{parse_geometry_file, GeometryFile};

const FILE: &str = "test.geo";

fn parse(source: &str) -> GeometryFile {
    match parse_geometry_file(Path::new(FILE), source.as_bytes()) {
        Ok((file, _)) => file,
        Err(error) => panic!("the test text does not parse: {error}"),
    }
}

/// Translates every structure of `source` with one translator.
fn translate(source: &str) -> Result<Vec<Vec<Operation>>, TranslateError> {
    let file = parse(source);
    let mut translator = Translator::new();
    translator.define(Path::new(FILE), &file);
    file.structures
        .iter()
        .map(|structure| translator.structure(Path::new(FILE), structure))
        .collect()
}

/// The elements of the one structure of `body` (open and close checked).
fn elements(body: &str) -> Vec<Operation> {
    let source = format!("BEGIN_STRUCTURE 1;\n{body}\nEND_STRUCTURE;\n");
    let mut structures = match translate(&source) {
        Ok(structures) => structures,
        Err(error) => panic!("translation failed: {error}"),
    };
    assert_eq!(structures.len(), 1);
    let mut operations = structures.remove(0);
    assert_eq!(
        operations.first(),
        Some(&Operation::OpenStructure { id: 1 })
    );
    assert_eq!(operations.last(), Some(&Operation::CloseStructure));
    operations.pop();
    operations.remove(0);
    operations
}

fn points(list: &[[f32; 3]]) -> Points3 {
    Points3(list.to_vec())
}

fn local(rows: [[f32; 4]; 4], composition: CompositionType) -> Operation {
    Operation::SetLocalTransformation3 {
        matrix: Matrix4 { rows },
        composition,
    }
}

/// The matrix of a transformation element, for comparing with a tolerance.
fn matrix_of(operation: &Operation) -> [[f32; 4]; 4] {
    match operation {
        Operation::SetLocalTransformation3 { matrix, .. }
        | Operation::SetGlobalTransformation3 { matrix } => matrix.rows,
        other => panic!("not a transformation: {other:?}"),
    }
}

fn assert_close(actual: [[f32; 4]; 4], expected: [[f32; 4]; 4]) {
    for (a, e) in actual.iter().flatten().zip(expected.iter().flatten()) {
        assert!((a - e).abs() < 1e-6, "{actual:?} is not {expected:?}");
    }
}

#[test]
fn lines_become_polylines_and_a_coloured_line_a_polyline_set() {
    let operations = elements(
        "LINE3 0 0 0  1 2 3;\n\
         LINE 1 2  3 4;\n\
         LINE3 0 0 0  1 0 0 VERTEX_COLORS { 1 0 0  0 1 0 };",
    );
    assert_eq!(
        operations,
        vec![
            Operation::Polyline3 {
                points: points(&[[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]),
            },
            Operation::Polyline3 {
                points: points(&[[1.0, 2.0, 0.0], [3.0, 4.0, 0.0]]),
            },
            Operation::PolylineSet3Data {
                polylines: vec![VertexData {
                    positions: points(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
                    colours: Some(points(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])),
                    normals: None,
                }],
            },
        ]
    );
}

#[test]
fn markers_become_polymarkers() {
    let operations = elements("MARKER3 1 2 3  4 5 6;\nMARKER 0.5 0.25;");
    assert_eq!(
        operations,
        vec![
            Operation::Polymarker3 {
                points: points(&[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]),
            },
            Operation::Polymarker3 {
                points: points(&[[0.5, 0.25, 0.0]]),
            },
        ]
    );
}

#[test]
fn polygons_become_one_facet_fill_area_sets() {
    let operations = elements(
        "POLYGON3 0 0 0  1 0 0  0 1 0 FACET_NORMALS { 0 0 1 };\n\
         POLYGON 0 0  2 0  2 2;",
    );
    assert_eq!(
        operations,
        vec![
            Operation::FillAreaSet3Data {
                facet_colour: None,
                facet_normal: Some([0.0, 0.0, 1.0]),
                boundaries: vec![VertexData {
                    positions: points(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
                    colours: None,
                    normals: None,
                }],
            },
            Operation::FillAreaSet3 {
                sets: vec![points(&[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0]])],
            },
        ]
    );
}

#[test]
fn fill_area_set3_keeps_its_contours_and_their_colours() {
    let operations = elements(
        "FILL_AREA_SET3 { 0 0 0  4 0 0  4 4 0 } { 1 1 0  2 1 0  2 2 0 }\n\
         VERTEX_COLORS { { 1 0 0  1 0 0  1 0 0 } { 0 0 1  0 0 1  0 0 1 } }\n\
         FACET_COLORS { 0 1 0 };",
    );
    let red = [1.0, 0.0, 0.0];
    let blue = [0.0, 0.0, 1.0];
    assert_eq!(
        operations,
        vec![Operation::FillAreaSet3Data {
            facet_colour: Some([0.0, 1.0, 0.0]),
            facet_normal: None,
            boundaries: vec![
                VertexData {
                    positions: points(&[[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [4.0, 4.0, 0.0]]),
                    colours: Some(points(&[red, red, red])),
                    normals: None,
                },
                VertexData {
                    positions: points(&[[1.0, 1.0, 0.0], [2.0, 1.0, 0.0], [2.0, 2.0, 0.0]]),
                    colours: Some(points(&[blue, blue, blue])),
                    normals: None,
                },
            ],
        }]
    );
    // Two vertex colours for a three-vertex contour is refused, at the entity.
    let error = translate(
        "BEGIN_STRUCTURE 1;\nFILL_AREA_SET3 { 0 0 0  4 0 0  4 4 0 }\n\
         VERTEX_COLORS { { 1 0 0  1 0 0 } };\nEND_STRUCTURE;",
    );
    assert!(
        matches!(
            &error,
            Err(TranslateError::Invalid {
                entity: "FILL_AREA_SET3",
                line: 2,
                column: 1,
                ..
            })
        ),
        "{error:?}"
    );
}

#[test]
fn text_takes_default_or_given_direction_vectors() {
    let operations = elements(
        "TEXT 1 2 \"ab\";\n\
         TEXT3 1 2 3 \"cd\";\n\
         TEXT3 0 0 0 \"ef\" TEXT_DIRECTION { 0 0 -1  0 1 0 };",
    );
    assert_eq!(
        operations,
        vec![
            Operation::Text {
                origin: [1.0, 2.0],
                text: "ab".to_string(),
            },
            Operation::Text3 {
                origin: [1.0, 2.0, 3.0],
                vectors: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                text: "cd".to_string(),
            },
            Operation::Text3 {
                origin: [0.0, 0.0, 0.0],
                vectors: [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0]],
                text: "ef".to_string(),
            },
        ]
    );
}

#[test]
fn colours_are_direct_and_indices_shift_by_one() {
    let operations = elements(
        "LINE_COLOR 1 0 0;\nLINE_COLOR_INDEX 2;\n\
         MARKER_COLOR 0 1 0;\nMARKER_COLOR_INDEX 0;\n\
         INTERIOR_COLOR 0 0 1;\nINTERIOR_COLOR_INDEX 5;\n\
         BACKFACE_INTERIOR_COLOR 1 1 0;\nBACKFACE_INTERIOR_COLOR_INDEX 3;\n\
         EDGE_COLOR 0 1 1;\nEDGE_COLOR_INDEX 1;\n\
         TEXT_COLOR 1 0 1;\nTEXT_COLOR_INDEX 7;",
    );
    let rgb = |r, g, b| GeneralColour::Rgb([r, g, b]);
    assert_eq!(
        operations,
        vec![
            Operation::SetPolylineColour {
                colour: rgb(1.0, 0.0, 0.0)
            },
            Operation::SetPolylineColourIndex { index: 3 },
            Operation::SetPolymarkerColour {
                colour: rgb(0.0, 1.0, 0.0)
            },
            Operation::SetPolymarkerColourIndex { index: 1 },
            Operation::SetInteriorColour {
                colour: rgb(0.0, 0.0, 1.0)
            },
            Operation::SetInteriorColourIndex { index: 6 },
            Operation::SetBackInteriorColour {
                colour: rgb(1.0, 1.0, 0.0)
            },
            Operation::SetBackInteriorColour {
                colour: GeneralColour::Indirect(4)
            },
            Operation::SetEdgeColour {
                colour: rgb(0.0, 1.0, 1.0)
            },
            Operation::SetEdgeColourIndex { index: 2 },
            Operation::SetTextColour {
                colour: rgb(1.0, 0.0, 1.0)
            },
            Operation::SetTextColourIndex { index: 8 },
        ]
    );
}

#[test]
fn styles_and_sizes_map_their_enumerations() {
    let operations = elements(
        "LINE_TYPE 1;\nLINE_WIDTH 2.5;\nLINE_SHADING 1;\n\
         MARKER_TYPE 3;\nMARKER_SIZE 0.5;\n\
         INTERIOR_STYLE SOLID;\nINTERIOR_PATTERN_INDEX 2;\n\
         EDGE_FLAG ENABLE;\nEDGE_TYPE 2;\nEDGE_WIDTH 3;\n\
         TEXT_PREC STROKE;\nCHAR_HEIGHT 0.05;\nCHAR_EXP 2;\nCHAR_SPACE 0.25;\n\
         CHAR_UP_VECTOR -1 0;",
    );
    assert_eq!(
        operations,
        vec![
            Operation::SetLinetype { linetype: 2 },
            Operation::SetLinewidthScaleFactor { scale: 2.5 },
            Operation::SetPolylineShadingMethod {
                method: PolylineShadingMethod::Colour
            },
            Operation::SetMarkerType { marker_type: 4 },
            Operation::SetMarkerSizeScaleFactor { scale: 0.5 },
            Operation::SetInteriorStyle {
                style: InteriorStyle::Solid
            },
            Operation::SetBackInteriorStyle {
                style: InteriorStyle::Solid
            },
            Operation::SetInteriorStyleIndex { index: 2 },
            Operation::SetEdgeFlag { flag: EdgeFlag::On },
            Operation::SetEdgetype { edgetype: 3 },
            Operation::SetEdgewidthScaleFactor { scale: 3.0 },
            Operation::SetTextPrecision {
                precision: TextPrecision::Stroke
            },
            Operation::SetCharacterHeight { height: 0.05 },
            Operation::SetCharacterExpansionFactor { factor: 2.0 },
            Operation::SetCharacterSpacing { spacing: 0.25 },
            Operation::SetCharacterUpVector { up: [-1.0, 0.0] },
        ]
    );
}

#[test]
fn execute_references_call_inlines_and_label_stays() {
    let structures = translate(
        "BEGIN_STRUCTURE 2;\nLINE_COLOR_INDEX 1;\nMARKER3 0 0 0;\nEND_STRUCTURE;\n\
         BEGIN_STRUCTURE 1;\nEXECUTE_STRUCTURE 2;\nCALL_STRUCTURE 2;\nLABEL 7;\n\
         CALL_STRUCTURE 9;\nEND_STRUCTURE;\n",
    );
    let marker = Operation::Polymarker3 {
        points: points(&[[0.0, 0.0, 0.0]]),
    };
    assert_eq!(
        structures,
        Ok(vec![
            vec![
                Operation::OpenStructure { id: 2 },
                Operation::SetPolylineColourIndex { index: 2 },
                marker.clone(),
                Operation::CloseStructure,
            ],
            vec![
                Operation::OpenStructure { id: 1 },
                Operation::ExecuteStructure { id: 2 },
                // CALL_STRUCTURE 2: structure 2's elements, inline.
                Operation::SetPolylineColourIndex { index: 2 },
                marker,
                Operation::Label { label: 7 },
                // CALL_STRUCTURE 9: an undefined structure is empty.
                Operation::CloseStructure,
            ],
        ])
    );
    // A structure that calls itself is refused, not followed for ever.
    let recursive = translate("BEGIN_STRUCTURE 3;\nCALL_STRUCTURE 3;\nEND_STRUCTURE;\n");
    assert!(
        matches!(
            &recursive,
            Err(TranslateError::Invalid {
                entity: "CALL_STRUCTURE",
                line: 2,
                column: 1,
                ..
            })
        ),
        "{recursive:?}"
    );
}

#[test]
fn matrix_entities_compose_in_the_table_and_apply_as_transformations() {
    let operations = elements(
        "TRANSLATE3 1 1 2 3 REPLACE;\n\
         APPLY_TO_LOCAL3 1 REPLACE;\n\
         SCALE3 1 2 2 2 PRECONCAT;\n\
         APPLY_TO_LOCAL3 1 PRECONCAT;\n\
         TRANSLATE3 2 1 2 3 REPLACE;\n\
         SCALE3 2 2 2 2 POSTCONCAT;\n\
         APPLY_TO_GLOBAL3 2;\n\
         ROTATE3 3 90 Z_AXIS REPLACE;\n\
         APPLY_TO_LOCAL3 3 POSTCONCAT;\n\
         ROTATE_XYZ3 4 90 90 0 REPLACE;\n\
         APPLY_TO_LOCAL3 4 REPLACE;\n\
         MATRIX3 5 {1 0 0 7} {0 1 0 8} {0 0 1 9} {0 0 0 1} REPLACE;\n\
         CONCAT_MATRIX3 5 6 REPLACE;\n\
         APPLY_TO_GLOBAL3 6;\n\
         APPLY_TO_LOCAL3 7 REPLACE;\n\
         IDENTITY3 7;\n\
         LOCAL_TRANSFORMATION3 {2 0 0 0} {0 3 0 0} {0 0 4 0} {0 0 0 1} POSTCONCAT;",
    );
    assert_eq!(operations.len(), 8);
    // T[1] := translate(1, 2, 3).
    assert_eq!(
        operations[0],
        local(
            [
                [1.0, 0.0, 0.0, 1.0],
                [0.0, 1.0, 0.0, 2.0],
                [0.0, 0.0, 1.0, 3.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
            CompositionType::Replace,
        )
    );
    // T[1] := T[1] S: the scale acts first, the translation stays.
    assert_eq!(
        operations[1],
        local(
            [
                [2.0, 0.0, 0.0, 1.0],
                [0.0, 2.0, 0.0, 2.0],
                [0.0, 0.0, 2.0, 3.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
            CompositionType::Preconcatenate,
        )
    );
    // T[2] := S T[2]: the scale acts last and doubles the translation.
    assert_eq!(
        operations[2],
        Operation::SetGlobalTransformation3 {
            matrix: Matrix4 {
                rows: [
                    [2.0, 0.0, 0.0, 2.0],
                    [0.0, 2.0, 0.0, 4.0],
                    [0.0, 0.0, 2.0, 6.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            },
        }
    );
    // Z by 90 degrees turns +x to +y: first column (0, 1, 0).
    assert!(matches!(
        operations[3],
        Operation::SetLocalTransformation3 {
            composition: CompositionType::Postconcatenate,
            ..
        }
    ));
    assert_close(
        matrix_of(&operations[3]),
        [
            [0.0, -1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // Ry(90) Rx(90): +x stays under X, then Y turns it to -z; +y goes to +z
    // under X, then to +x; +z goes to -y under X and stays under Y.
    assert_close(
        matrix_of(&operations[4]),
        [
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 0.0],
            [-1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    );
    // CONCAT_MATRIX3 5 6 REPLACE copies T[5] into T[6].
    assert_eq!(
        operations[5],
        Operation::SetGlobalTransformation3 {
            matrix: Matrix4 {
                rows: [
                    [1.0, 0.0, 0.0, 7.0],
                    [0.0, 1.0, 0.0, 8.0],
                    [0.0, 0.0, 1.0, 9.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            },
        }
    );
    // The table starts zero-filled, not identity; IDENTITY3 makes no element.
    assert_eq!(
        operations[6],
        local([[0.0; 4]; 4], CompositionType::Replace)
    );
    assert_eq!(
        operations[7],
        local(
            [
                [2.0, 0.0, 0.0, 0.0],
                [0.0, 3.0, 0.0, 0.0],
                [0.0, 0.0, 4.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
            ],
            CompositionType::Postconcatenate,
        )
    );
}

#[test]
fn matrix_ids_and_the_stack_are_checked() {
    let out_of_range =
        translate("BEGIN_STRUCTURE 1;\n  TRANSLATE3 256 1 2 3 REPLACE;\nEND_STRUCTURE;");
    assert!(
        matches!(
            &out_of_range,
            Err(TranslateError::Invalid {
                entity: "TRANSLATE3",
                line: 2,
                column: 3,
                ..
            })
        ),
        "{out_of_range:?}"
    );
    let underflow = translate("BEGIN_STRUCTURE 1;\nPOP_MATRIX3;\nEND_STRUCTURE;");
    assert!(
        matches!(
            &underflow,
            Err(TranslateError::Invalid {
                entity: "POP_MATRIX3",
                ..
            })
        ),
        "{underflow:?}"
    );
    // PUSH keeps T[0]; POP brings it back after a change.
    let operations = elements(
        "TRANSLATE3 0 1 0 0 REPLACE;\nPUSH_MATRIX3;\nSCALE3 0 5 5 5 REPLACE;\n\
         POP_MATRIX3;\nAPPLY_TO_GLOBAL3 0;",
    );
    assert_eq!(
        operations,
        vec![Operation::SetGlobalTransformation3 {
            matrix: Matrix4 {
                rows: [
                    [1.0, 0.0, 0.0, 1.0],
                    [0.0, 1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            },
        }]
    );
}

#[test]
fn an_entity_not_translated_is_unsupported_with_its_position() {
    let result = translate(
        "BEGIN_STRUCTURE 1;\nLINE3 0 0 0 1 1 1;\n  PIXEL_MAP3 0 0 0 1 1 INTENSITY_VALUES { 255 };\nEND_STRUCTURE;",
    );
    assert_eq!(
        result,
        Err(TranslateError::Unsupported {
            entity: "PIXEL_MAP3",
            file: FILE.into(),
            line: 3,
            column: 3,
        })
    );
    if let Err(error) = result {
        assert_eq!(
            error.to_string(),
            "test.geo:3:3: PIXEL_MAP3 is not supported by the translation"
        );
    }
}

/// The name of an operation's kind, for counting.
fn kind(operation: &Operation) -> String {
    let debug = format!("{operation:?}");
    debug
        .split(|c: char| !c.is_alphanumeric())
        .next()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn cube_geo_translates_to_six_coloured_polygons() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gpc/objects/cube.geo");
    let source = match std::fs::read(&path) {
        Ok(source) => source,
        Err(error) => panic!("{}: {error}", path.display()),
    };
    let file = match parse_geometry_file(&path, &source) {
        Ok((file, _)) => file,
        Err(error) => panic!("{error}"),
    };
    let mut translator = Translator::new();
    let mut counts = BTreeMap::new();
    let mut indices = Vec::new();
    for structure in &file.structures {
        let operations = match translator.structure(&path, structure) {
            Ok(operations) => operations,
            Err(error) => panic!("{error}"),
        };
        for operation in &operations {
            *counts.entry(kind(operation)).or_insert(0) += 1;
            if let Operation::SetInteriorColourIndex { index } = operation {
                indices.push(*index);
            }
        }
    }
    // One structure (1): six faces, each an INTERIOR_COLOR_INDEX and a
    // four-vertex POLYGON3.
    let expected: BTreeMap<String, i32> = [
        ("CloseStructure", 1),
        ("FillAreaSet3Data", 6),
        ("OpenStructure", 1),
        ("SetInteriorColourIndex", 6),
    ]
    .into_iter()
    .map(|(k, n)| (k.to_string(), n))
    .collect();
    assert_eq!(counts, expected);
    // BIF indices 2 6 3 4 5 7, each one more in PHIGS.
    assert_eq!(indices, vec![3, 7, 4, 5, 6, 8]);
}

// The elements of `elements.rs`.

/// The elements of `body` translated by `translator` (open and close
/// dropped).
fn elements_with(translator: &mut Translator, body: &str) -> Vec<Operation> {
    let source = format!("BEGIN_STRUCTURE 1;\n{body}\nEND_STRUCTURE;\n");
    let file = parse(&source);
    let mut operations = match translator.structure(Path::new(FILE), &file.structures[0]) {
        Ok(operations) => operations,
        Err(error) => panic!("translation failed: {error}"),
    };
    operations.pop();
    operations.remove(0);
    operations
}

/// The error translating `body` gives.
fn error(body: &str) -> TranslateError {
    match translate(&format!("BEGIN_STRUCTURE 1;\n{body}\nEND_STRUCTURE;\n")) {
        Ok(operations) => panic!("{body} translated to {operations:?}"),
        Err(error) => error,
    }
}

fn invalid(entity: &'static str, reason: &str, line: u32, column: u32) -> TranslateError {
    TranslateError::Invalid {
        entity,
        reason: reason.to_string(),
        file: FILE.into(),
        line,
        column,
    }
}

fn assert_points_close(actual: &Points3, expected: &[[f32; 3]]) {
    assert_eq!(
        actual.len(),
        expected.len(),
        "{actual:?} is not {expected:?}"
    );
    for (a, e) in actual.0.iter().flatten().zip(expected.iter().flatten()) {
        assert!((a - e).abs() < 1e-6, "{actual:?} is not {expected:?}");
    }
}

/// The Newell normal of a ring of points (counter-clockwise about it).
fn newell(ring: &[[f32; 3]]) -> [f32; 3] {
    let mut n = [0.0; 3];
    for (i, a) in ring.iter().enumerate() {
        let b = ring[(i + 1) % ring.len()];
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    n
}

#[test]
fn triangle3_becomes_a_triangle_strip_with_its_facet_data() {
    // 4 vertices make 4 - 2 = 2 triangles: 2 facet colours, 4 normals.
    let operations = elements(
        "TRIANGLE3 0 0 0  1 0 0  0 1 0  1 1 0
            FACET_COLORS { 1 0 0  0 0 1 }
            VERTEX_NORMALS { 0 0 1  0 0 1  0 0 1  0 0 1 };",
    );
    assert_eq!(
        operations,
        vec![Operation::TriangleStrip3Data {
            facets: FacetData {
                colours: Some(points(&[[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])),
                normals: None,
            },
            vertices: VertexData {
                positions: points(&[
                    [0.0, 0.0, 0.0],
                    [1.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0],
                    [1.0, 1.0, 0.0]
                ]),
                colours: None,
                normals: Some(points(&[[0.0, 0.0, 1.0]; 4])),
            },
        }]
    );
    // Three facet colours for the two triangles are refused, with the
    // counts and the entity's position.
    assert_eq!(
        error("TRIANGLE3 0 0 0 1 0 0 0 1 0 1 1 0 FACET_COLORS { 1 0 0 0 1 0 0 0 1 };"),
        invalid("TRIANGLE3", "3 facet colours for 2 facets", 2, 1)
    );
    assert_eq!(
        error("TRIANGLE3 0 0 0 1 0 0;"),
        invalid("TRIANGLE3", "2 vertices make no triangle", 2, 1)
    );
}

#[test]
fn quad_mesh3_reaches_the_server_transposed_so_its_cells_turn_the_bif_way() {
    // backface.d21's second mesh, the square x -70..35, y -35..70, which
    // the DOC shows front facing. BIF rows: P[0] = (-70,70) (35,70),
    // P[1] = (-70,-35) (35,-35); BIF's normal (P[1][0] - P[0][0]) x
    // (P[0][1] - P[0][0]) = (0,-105,0) x (105,0,0) = (0,0,+11025): front.
    let operations = elements(
        "QUAD_MESH3 2 2  -70 70 0  35 70 0  -70 -35 0  35 -35 0
            VERTEX_COLORS { 1 0 0  0 1 0  0 0 1  1 1 1 }
            FACET_COLORS { 1 1 0 };",
    );
    // Transposed: mesh row 0 is BIF column 0 (P[0][0], P[1][0]), mesh
    // row 1 BIF column 1 (P[0][1], P[1][1]); the colours go with them.
    let Some(Operation::QuadrilateralMesh3Data {
        columns,
        rows,
        facets,
        vertices,
    }) = operations.first()
    else {
        panic!("not a mesh: {operations:?}");
    };
    assert_eq!((*columns, *rows), (2, 2));
    assert_eq!(
        vertices.positions,
        points(&[
            [-70.0, 70.0, 0.0],
            [-70.0, -35.0, 0.0],
            [35.0, 70.0, 0.0],
            [35.0, -35.0, 0.0]
        ])
    );
    assert_eq!(
        vertices.colours,
        Some(points(&[
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 1.0]
        ]))
    );
    assert_eq!(facets.colours, Some(points(&[[1.0, 1.0, 0.0]])));
    // The server's cell ring (row, col) (row, col+1) (row+1, col+1)
    // (row+1, col): (-70,70) (-70,-35) (35,-35) (35,70), counter-clockwise
    // seen from +z: Newell's normal is +z, as BIF's rule says.
    let v = &vertices.positions.0;
    let ring = [v[0], v[1], v[3], v[2]];
    assert!(newell(&ring)[2] > 0.0, "{ring:?}");
    assert_eq!(
        error("QUAD_MESH3 2 2 0 0 0 1 0 0 0 1 0;"),
        invalid("QUAD_MESH3", "3 vertices for a 2 x 2 mesh", 2, 1)
    );
    assert_eq!(
        error("QUAD_MESH3 1 2 0 0 0 1 0 0;"),
        invalid(
            "QUAD_MESH3",
            "a 1 x 2 mesh needs 2 or more rows and columns",
            2,
            1
        )
    );
}

#[test]
fn index_polygons3_resolves_colour_indices_through_the_colour_table() {
    let mut translator = Translator::new();
    // BIF index 9 is defined; 2 and 4 keep their defaults (red, blue).
    if let Err(reason) = translator.colours.set(9, [0.25, 0.5, 0.75]) {
        panic!("{reason}");
    }
    let operations = elements_with(
        &mut translator,
        "INDEX_POLYGONS3 0 0 0  1 0 0  1 1 0  0 1 0
            FACET_CONNECTIVITY { { 0 1 2 } { 0 2 3 } }
            VERTEX_COLOR_INDICES { 2 4 9 2 }
            FACET_NORMALS { 0 0 1  0 0 -1 };",
    );
    let red = [1.0, 0.0, 0.0];
    let blue = [0.0, 0.0, 1.0];
    let defined = [0.25, 0.5, 0.75];
    assert_eq!(
        operations,
        vec![Operation::SetOfFillAreaSet3Data {
            sets: vec![
                FillAreaSetData {
                    facet_colour: None,
                    facet_normal: Some([0.0, 0.0, 1.0]),
                    boundaries: vec![VertexData {
                        positions: points(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]),
                        colours: Some(points(&[red, blue, defined])),
                        normals: None,
                    }],
                },
                FillAreaSetData {
                    facet_colour: None,
                    facet_normal: Some([0.0, 0.0, -1.0]),
                    boundaries: vec![VertexData {
                        positions: points(&[[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]),
                        colours: Some(points(&[red, defined, red])),
                        normals: None,
                    }],
                },
            ],
        }]
    );
    assert_eq!(
        error("INDEX_POLYGONS3 0 0 0 1 0 0 1 1 0 FACET_CONNECTIVITY { { 0 1 3 } };"),
        invalid(
            "INDEX_POLYGONS3",
            "facet 1 names vertex 3, not one of the 3 (0-based)",
            2,
            1
        )
    );
    assert_eq!(
        error(
            "INDEX_POLYGONS3 0 0 0 1 0 0 1 1 0 FACET_CONNECTIVITY { { 0 1 2 } } \
             EDGE_VISIBILITY { { 1 0 1 } };"
        ),
        invalid(
            "INDEX_POLYGONS3",
            "EDGE_VISIBILITY cannot be carried: the protocol's fill areas with data have no per-edge flags",
            2,
            1
        )
    );
}

#[test]
fn colour_indices_in_line3_polygon3_and_fill_area_set3_data_become_rgb() {
    // Defaults: BIF 3 green, 5 cyan, 6 magenta, 7 yellow.
    let operations = elements(
        "LINE3 0 0 0 1 1 1 VERTEX_COLOR_INDICES { 3 5 };
         POLYGON3 0 0 0 1 0 0 0 1 0 FACET_COLOR_INDICES { 6 };
         FILL_AREA_SET3 { 0 0 0 1 0 0 0 1 0 } VERTEX_COLOR_INDICES { { 7 3 5 } }
            FACET_COLOR_INDICES { 3 };",
    );
    let positions = points(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    assert_eq!(
        operations,
        vec![
            Operation::PolylineSet3Data {
                polylines: vec![VertexData {
                    positions: points(&[[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]),
                    colours: Some(points(&[[0.0, 1.0, 0.0], [0.0, 1.0, 1.0]])),
                    normals: None,
                }],
            },
            Operation::FillAreaSet3Data {
                facet_colour: Some([1.0, 0.0, 1.0]),
                facet_normal: None,
                boundaries: vec![VertexData {
                    positions: positions.clone(),
                    colours: None,
                    normals: None,
                }],
            },
            Operation::FillAreaSet3Data {
                facet_colour: Some([0.0, 1.0, 0.0]),
                facet_normal: None,
                boundaries: vec![VertexData {
                    positions,
                    colours: Some(points(&[[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 1.0]])),
                    normals: None,
                }],
            },
        ]
    );
    assert_eq!(
        error("LINE3 0 0 0 1 1 1 VERTEX_COLOR_INDICES { 3 255 };"),
        invalid("LINE3", "colour index 255 is out of range", 2, 1)
    );
}

#[test]
fn gen_sphere3_2_1_is_a_3_by_3_mesh_facing_outward() {
    // nlong 2, nlat 1: meridians at longitude 0, pi and 0 again (3 BIF
    // rows), latitudes 0, pi/2, pi (3 BIF columns). Point (long p, lat t)
    // = (cos p sin t, cos t, sin p sin t): row 0 (0,1,0) (1,0,0) (0,-1,0),
    // row 1 (0,1,0) (-1,0,0) (0,-1,0), row 2 = row 0. The vertex normals
    // are the same unit vectors. Facet (r, c) at the middle of its range:
    // (0,0) p = pi/2, t = pi/4: (0, s, s) with s = sqrt(1/2); (0,1) t =
    // 3pi/4: (0, -s, s); (1,0) p = 3pi/2: (0, s, -s); (1,1) (0, -s, -s).
    let operations = elements("GEN_SPHERE3 2 1;");
    let Some(Operation::QuadrilateralMesh3Data {
        columns,
        rows,
        facets,
        vertices,
    }) = operations.first()
    else {
        panic!("not a mesh: {operations:?}");
    };
    assert_eq!((*columns, *rows), (3, 3));
    // Transposed: mesh row j is BIF column j across the three meridians.
    let (n, e, w, s) = (
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
    );
    let grid = [n, n, n, e, w, e, s, s, s];
    assert_points_close(&vertices.positions, &grid);
    let Some(normals) = &vertices.normals else {
        panic!("no vertex normals");
    };
    assert_points_close(normals, &grid);
    // Mesh cell (row j, column i) is BIF facet (i, j).
    let h = 0.5f32.sqrt();
    let Some(facet_normals) = &facets.normals else {
        panic!("no facet normals");
    };
    assert_points_close(
        facet_normals,
        &[[0.0, h, h], [0.0, h, -h], [0.0, -h, h], [0.0, -h, -h]],
    );
    // Each cell's ring turns the way its facet normal points (outward):
    // cell (0, 0) is (0,1,0) (0,1,0) (-1,0,0) (1,0,0), whose Newell normal
    // is (0, 0, 2) and has a positive dot product with (0, h, h).
    let v = &vertices.positions.0;
    let ring = [v[0], v[1], v[4], v[3]];
    let normal = newell(&ring);
    assert!(normal[1] * h + normal[2] * h > 0.0, "{normal:?}");

    // Centre, radius and scale factors: the north pole of a sphere of
    // radius 2 scaled by (1, 3, 1) about (1, 1, 1) is (1, 1 + 6, 1); the
    // normal at the equator point of longitude 0 is (1, 0, 0) still.
    let operations =
        elements("GEN_SPHERE3 4 1 CENTER { 1 1 1 } RADIUS { 2 } SCALE_FACTORS { 1 3 1 };");
    let Some(Operation::QuadrilateralMesh3Data { vertices, .. }) = operations.first() else {
        panic!("not a mesh: {operations:?}");
    };
    assert_points_close(
        &Points3(vertices.positions.0[..1].to_vec()),
        &[[1.0, 7.0, 1.0]],
    );
    // Mesh row 1 (BIF column 1, the equator) starts with meridian 0.
    assert_points_close(
        &Points3(vertices.positions.0[5..6].to_vec()),
        &[[3.0, 1.0, 1.0]],
    );
    assert_eq!(
        error("GEN_SPHERE3 4 2 RADIUS { 0 };"),
        invalid("GEN_SPHERE3", "radius 0 is not above 0", 2, 1)
    );
}

#[test]
fn gen_circles_are_polygons_counter_clockwise_about_their_normal() {
    // 4 vertices at angles 0, 90, 180, 270 degrees, radius 2 about (1, 1).
    let operations = elements("GEN_CIRCLE 4 CENTER { 1 1 } RADIUS { 2 };");
    let Some(Operation::FillAreaSet3 { sets }) = operations.first() else {
        panic!("not a fill area set: {operations:?}");
    };
    assert_eq!(sets.len(), 1);
    assert_points_close(
        &sets[0],
        &[
            [3.0, 1.0, 0.0],
            [1.0, 3.0, 0.0],
            [-1.0, 1.0, 0.0],
            [1.0, -1.0, 0.0],
        ],
    );
    // NORMAL +x: +x is along it, so the first axis is +y and the second
    // x cross y = +z: (0,1,0) (0,0,1) (0,-1,0) (0,0,-1), plus the centre.
    let operations = elements("GEN_CIRCLE3 4 CENTER { 5 0 0 } NORMAL { 2 0 0 };");
    let Some(Operation::FillAreaSet3Data {
        facet_colour: None,
        facet_normal: Some(normal),
        boundaries,
    }) = operations.first()
    else {
        panic!("not a fill area set with data: {operations:?}");
    };
    assert_eq!(*normal, [1.0, 0.0, 0.0]);
    assert_eq!(boundaries.len(), 1);
    assert_points_close(
        &boundaries[0].positions,
        &[
            [5.0, 1.0, 0.0],
            [5.0, 0.0, 1.0],
            [5.0, -1.0, 0.0],
            [5.0, 0.0, -1.0],
        ],
    );
    assert_eq!(boundaries[0].normals, Some(points(&[[1.0, 0.0, 0.0]; 4])));
    assert!(newell(&boundaries[0].positions.0)[0] > 0.0);
    assert_eq!(
        error("GEN_CIRCLE 2;"),
        invalid(
            "GEN_CIRCLE",
            "a circle of 2 vertices is not 3 to 1048576 vertices",
            2,
            1
        )
    );
    assert_eq!(
        error("GEN_CIRCLE3 8 NORMAL { 0 0 0 };"),
        invalid(
            "GEN_CIRCLE3",
            "normal [0.0, 0.0, 0.0] has no direction",
            2,
            1
        )
    );
}

#[test]
fn nurbs_take_clamped_uniform_knots_and_homogeneous_rational_points() {
    let operations = elements(
        "NON_UNIFORM_BSPLINE_SURFACE NON_RATIONAL 2 2 2 2
            70 35 0  70 -70 0  -35 35 0  -35 -70 0 ;
         NON_UNIFORM_BSPLINE_SURFACE RATIONAL 2 2 2 2
            2 2 0 2  4 2 0 2  2 4 0 2  4 4 0 2 UKNOTS { 0 0 2 2 } ;",
    );
    assert_eq!(
        operations,
        vec![
            Operation::NonUniformBSplineSurface {
                u_order: 2,
                v_order: 2,
                u_knots: vec![0.0, 0.0, 1.0, 1.0],
                v_knots: vec![0.0, 0.0, 1.0, 1.0],
                columns: 2,
                rows: 2,
                control_points: points(&[
                    [70.0, 35.0, 0.0],
                    [70.0, -70.0, 0.0],
                    [-35.0, 35.0, 0.0],
                    [-35.0, -70.0, 0.0]
                ]),
                weights: None,
            },
            Operation::NonUniformBSplineSurface {
                u_order: 2,
                v_order: 2,
                u_knots: vec![0.0, 0.0, 2.0, 2.0],
                v_knots: vec![0.0, 0.0, 1.0, 1.0],
                columns: 2,
                rows: 2,
                control_points: points(&[
                    [1.0, 1.0, 0.0],
                    [2.0, 1.0, 0.0],
                    [1.0, 2.0, 0.0],
                    [2.0, 2.0, 0.0]
                ]),
                weights: Some(vec![2.0; 4]),
            },
        ]
    );
    // `u_order v_order slow fast`: u order 3 along the 3 points of a row
    // (knots 0 0 0 1 1 1), v order 2 along the 2 rows (0 0 1 1).
    let operations = elements(
        "NON_UNIFORM_BSPLINE_SURFACE NON_RATIONAL 3 2 2 3
            0 0 0  1 0 0  2 0 0  0 1 0  1 1 0  2 1 0 ;",
    );
    assert_eq!(
        operations,
        vec![Operation::NonUniformBSplineSurface {
            u_order: 3,
            v_order: 2,
            u_knots: vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            v_knots: vec![0.0, 0.0, 1.0, 1.0],
            columns: 3,
            rows: 2,
            control_points: points(&[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [2.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
                [2.0, 1.0, 0.0]
            ]),
            weights: None,
        }]
    );
    // Order 3 with 4 points: 7 knots, 0 0 0, one interior knot at 1/2,
    // 1 1 1; drawn over [knot 3, knot 5] = [0, 1].
    let operations = elements("NON_UNIFORM_BSPLINE_CURVE NON_RATIONAL 3 0 0 0 1 0 0 1 1 0 0 1 0 ;");
    assert_eq!(
        operations,
        vec![Operation::NonUniformBSplineCurve {
            order: 3,
            knots: vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0],
            control_points: points(&[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0]
            ]),
            weights: None,
            parameter_range: [0.0, 1.0],
        }]
    );
    assert_eq!(
        error(
            "NON_UNIFORM_BSPLINE_SURFACE NON_RATIONAL 2 2 2 2 0 0 0 1 0 0 0 1 0 1 1 0
                TRIMLOOP { TRIMCURVE { NON_RATIONAL 2 0 0 1 1 } } ;"
        ),
        invalid(
            "NON_UNIFORM_BSPLINE_SURFACE",
            "TRIMLOOP cannot be carried: the protocol's NURBS surface has no trim curves",
            2,
            1
        )
    );
    assert_eq!(
        error("NON_UNIFORM_BSPLINE_CURVE NON_RATIONAL 3 0 0 0 1 0 0 KNOTS { 0 1 } ;"),
        invalid(
            "NON_UNIFORM_BSPLINE_CURVE",
            "curve: order 3 with 2 control points (1 or more points, at least as many as the order)",
            2,
            1
        )
    );
}

#[test]
fn annotation_text_and_the_text_attributes_set_both_text_and_annotation() {
    let operations = elements(
        "ANNOTATION_TEXT3 1 2 3 0.1 0.2 0 \"note\";
         TEXT_FONT 3;
         TEXT_PATH 3;
         TEXT_ALIGN 2 3;
         ANNO_TEXT_CHAR_HEIGHT 0.05;
         ANNO_TEXT_CHAR_UP_VECTOR -1 0;
         ANNO_TEXT_STYLE 2;",
    );
    assert_eq!(
        operations,
        vec![
            Operation::AnnotationTextRelative3 {
                reference: [1.0, 2.0, 3.0],
                offset: [0.1, 0.2, 0.0],
                text: "note".to_string(),
            },
            Operation::SetTextFont { font: 1 },
            Operation::SetTextPath { path: TextPath::Up },
            Operation::SetAnnotationTextPath { path: TextPath::Up },
            Operation::SetTextAlignment {
                horizontal: HorizontalAlignment::Centre,
                vertical: VerticalAlignment::Half,
            },
            Operation::SetAnnotationTextAlignment {
                horizontal: HorizontalAlignment::Centre,
                vertical: VerticalAlignment::Half,
            },
            Operation::SetAnnotationTextCharacterHeight { height: 0.05 },
            Operation::SetAnnotationTextCharacterUpVector { up: [-1.0, 0.0] },
            Operation::SetAnnotationStyle { style: 2 },
        ]
    );
    assert_eq!(
        error("TEXT_PATH 0;"),
        invalid(
            "TEXT_PATH",
            "text path 0 is not 1 (right), 2 (left), 3 (up) or 4 (down)",
            2,
            1
        )
    );
}

#[test]
fn shading_lighting_and_faces_set_front_and_back() {
    let operations = elements(
        "INTERIOR_SHADING 1;
         INTERIOR_SHADING 4;
         INTERIOR_LIGHTING 0;
         INTERIOR_LIGHTING 3;
         SURFACE_PROPERTIES 0.25 0.5 0.75 1 0 0 8 0.25;
         BACKFACE_PROPERTIES 1 0 0 0 0 1 0 1;
         BACKFACE_PROCESSING 1 2;",
    );
    assert_eq!(
        operations,
        vec![
            Operation::SetInteriorShadingMethod {
                method: ShadingMethod::None
            },
            Operation::SetBackInteriorShadingMethod {
                method: ShadingMethod::None
            },
            Operation::SetInteriorShadingMethod {
                method: ShadingMethod::Colour
            },
            Operation::SetBackInteriorShadingMethod {
                method: ShadingMethod::Colour
            },
            Operation::SetInteriorReflectanceEquation {
                equation: ReflectanceEquation::NoReflectance
            },
            Operation::SetBackInteriorReflectanceEquation {
                equation: ReflectanceEquation::NoReflectance
            },
            Operation::SetInteriorReflectanceEquation {
                equation: ReflectanceEquation::AmbientDiffuse
            },
            Operation::SetBackInteriorReflectanceEquation {
                equation: ReflectanceEquation::AmbientDiffuse
            },
            // Opacity 0.25: transmission 1 - 0.25 = 0.75.
            Operation::SetReflectanceProperties {
                properties: ReflectanceProperties {
                    ambient: 0.25,
                    diffuse: 0.5,
                    specular: 0.75,
                    specular_colour: GeneralColour::Rgb([1.0, 0.0, 0.0]),
                    specular_exponent: 8.0,
                    transparency: 0.75,
                },
            },
            Operation::SetBackReflectanceProperties {
                properties: ReflectanceProperties {
                    ambient: 1.0,
                    diffuse: 0.0,
                    specular: 0.0,
                    specular_colour: GeneralColour::Rgb([0.0, 0.0, 1.0]),
                    specular_exponent: 0.0,
                    transparency: 0.0,
                },
            },
            Operation::SetFaceDistinguishingMode {
                mode: DistinguishingMode::Yes
            },
            Operation::SetFaceCullingMode {
                mode: CullingMode::FrontFaces
            },
        ]
    );
    assert_eq!(
        error("INTERIOR_LIGHTING 5;"),
        invalid(
            "INTERIOR_LIGHTING",
            "interior lighting 5 is not 0 or 1 (none), 2 (ambient), 3 (diffuse) or 4 (specular)",
            2,
            1
        )
    );
    assert_eq!(
        error("BACKFACE_PROCESSING 0 3;"),
        invalid(
            "BACKFACE_PROCESSING",
            "culling 3 is not 0 (none), 1 (back faces) or 2 (front faces)",
            2,
            1
        )
    );
}

#[test]
fn hlhsr_depth_cue_lights_views_and_approximation_map_their_ranges() {
    let operations = elements(
        "HLHS_REMOVAL HLHS_ENABLE;
         HLHS_REMOVAL HLHS_DISABLE;
         DEPTHCUE_INDEX 20;
         DEPTHCUE_INDEX 21;
         DEPTHCUE_INDEX -1;
         LIGHT_STATE ACTIVATE_LIST { 2 9 } DEACTIVATE_LIST { 3 };
         LIGHT_STATE ACTIVATE_LIST { } DEACTIVATE_LIST { };
         ACTIVE_VIEW 0;
         ACTIVE_VIEW 31;
         ACTIVE_VIEW 32;
         ACTIVE_VIEW -1;
         CURVE_APPROXIMATION_CRITERIA 5 2.5;
         SURFACE_APPROXIMATION_CRITERIA 2 4 8;
         SURFACE_APPROXIMATION_CRITERIA 1 1 1;
         TRIMCURVE_APPROXIMATION_CRITERIA 2 3;",
    );
    assert_eq!(
        operations,
        vec![
            Operation::SetHlhsrIdentifier { id: 1 },
            Operation::SetHlhsrIdentifier { id: 0 },
            Operation::SetDepthCueIndex { index: 20 },
            Operation::SetDepthCueIndex { index: 0 },
            Operation::SetDepthCueIndex { index: 0 },
            // Light 9 is outside 1 to 8: light 1, as DEFINE_LIGHT takes it.
            Operation::SetLightSourceState {
                activate: vec![2, 1],
                deactivate: vec![3],
            },
            Operation::SetLightSourceState {
                activate: vec![],
                deactivate: vec![],
            },
            Operation::SetViewIndex { index: 0 },
            Operation::SetViewIndex { index: 31 },
            Operation::SetViewIndex { index: 1 },
            Operation::SetViewIndex { index: 1 },
            Operation::SetCurveApproximationCriteria {
                kind: CurveApproximation::ChordalSizeDevice,
                value: 2.5,
            },
            Operation::SetSurfaceApproximationCriteria {
                kind: SurfaceApproximation::ConstantParametricBetweenKnots,
                u: 4.0,
                v: 8.0,
            },
            Operation::SetSurfaceApproximationCriteria {
                kind: SurfaceApproximation::WorkstationDependent,
                u: 1.0,
                v: 1.0,
            },
        ]
    );
    assert_eq!(
        error("LIGHT_STATE ACTIVATE_LIST { 2 } DEACTIVATE_LIST { 2 };"),
        invalid(
            "LIGHT_STATE",
            "light 2 is both activated and deactivated",
            2,
            1
        )
    );
    assert_eq!(
        error("SURFACE_APPROXIMATION_CRITERIA 3 1 1;"),
        invalid(
            "SURFACE_APPROXIMATION_CRITERIA",
            "approximation type 3 is not 1 (workstation dependent), 2 (constant parametric \
             between knots) or 5 (chordal size in device coordinates)",
            2,
            1
        )
    );
}

#[test]
fn every_objects_geometry_file_translates_but_the_pixel_map() {
    let directory = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gpc/objects");
    let mut names: Vec<_> = match std::fs::read_dir(&directory) {
        Ok(entries) => entries
            .filter_map(|entry| entry.ok().map(|e| e.path()))
            .filter(|path| path.extension().is_some_and(|e| e == "geo" || e == "bif"))
            .collect(),
        Err(error) => panic!("{}: {error}", directory.display()),
    };
    names.sort();
    assert!(names.len() >= 17, "{names:?}");
    for path in &names {
        let source = match std::fs::read(path) {
            Ok(source) => source,
            Err(error) => panic!("{}: {error}", path.display()),
        };
        let file = match parse_geometry_file(path, &source) {
            Ok((file, _)) => file,
            Err(error) => panic!("{error}"),
        };
        let mut translator = Translator::new();
        translator.define(path, &file);
        let result: Result<Vec<_>, _> = file
            .structures
            .iter()
            .map(|structure| translator.structure(path, structure))
            .collect();
        if path.ends_with("pix.geo") {
            match result {
                Err(TranslateError::Unsupported {
                    entity: "PIXEL_MAP3",
                    line,
                    ..
                }) => assert!(line > 1),
                other => panic!("pix.geo: {other:?}"),
            }
        } else if let Err(error) = result {
            panic!("{error}");
        }
    }
}

#[test]
fn every_tests_grid_geometry_file_translates() {
    let directory = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gpc/tests");
    let mut names: Vec<_> = match std::fs::read_dir(&directory) {
        Ok(entries) => entries
            .filter_map(|entry| entry.ok().map(|e| e.path()))
            .filter(|path| {
                path.extension()
                    .and_then(|e| e.to_str())
                    .is_some_and(|e| e.starts_with('d') && e[1..].parse::<u32>().is_ok())
            })
            .collect(),
        Err(error) => panic!("{}: {error}", directory.display()),
    };
    names.sort();
    assert!(names.len() >= 36, "{names:?}");
    for path in &names {
        let source = match std::fs::read(path) {
            Ok(source) => source,
            Err(error) => panic!("{}: {error}", path.display()),
        };
        let file = match parse_geometry_file(path, &source) {
            Ok((file, _)) => file,
            Err(error) => panic!("{error}"),
        };
        let mut translator = Translator::new();
        translator.define(path, &file);
        for structure in &file.structures {
            if let Err(error) = translator.structure(path, structure) {
                panic!("{error}");
            }
        }
    }
}
