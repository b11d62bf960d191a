//! Tests of the translation, each from BIF text through the real reader,
//! with the expected operations worked out by hand from BIF-NOTES.md.

use std::collections::BTreeMap;
use std::path::Path;

use phigs_protocol::{
    CompositionType, EdgeFlag, GeneralColour, InteriorStyle, Matrix4, Operation, Points3,
    PolylineShadingMethod, TextPrecision, VertexData,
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
        "BEGIN_STRUCTURE 1;\nLINE3 0 0 0 1 1 1;\n  TRIANGLE3 0 0 0 1 0 0 0 1 0;\nEND_STRUCTURE;",
    );
    assert_eq!(
        result,
        Err(TranslateError::Unsupported {
            entity: "TRIANGLE3",
            file: FILE.into(),
            line: 3,
            column: 3,
        })
    );
    if let Err(error) = result {
        assert_eq!(
            error.to_string(),
            "test.geo:3:3: TRIANGLE3 is not supported by the translation"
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
