//! The argument checks of element operations ([`Element::validated`]).
//!
//! | element | refused when | error |
//! |---|---|---|
//! | polyline 3, polymarker 3, fill area 3 | more points than the server's limit | 9004 `LIMIT_EXCEEDED` |
//! | | a coordinate is not finite | 9005 `BAD_ARGUMENT` |
//! | polyline, polymarker, interior, edge, text colour index | index < 0 | 113 `COLR_INDX_LT_0` |
//! | general colours (PHIGS PLUS) | an indirect index < 0 | 113 `COLR_INDX_LT_0` |
//! | | an RGB component outside [0, 1] | 118 `BAD_COLR` |
//! | polyline, polymarker, text, interior, edge index | index < 1 | 100 `BUN_INDX_LT_1` |
//! | view index | index < 0 | 114 `VIEW_INDX_LT_0` |
//! | scale factors, character expansion, spacing, height, up vector | a value is not finite | 9005 `BAD_ARGUMENT` |
//! | local and global transformation 3 | an entry is not finite | 9005 `BAD_ARGUMENT` |
//! | modelling clipping volume 3 | a value is not finite, or a normal is the zero vector | 9005 `BAD_ARGUMENT` |
//! | fill area set 3 | more points, all boundaries together, than the limit | 9004 `LIMIT_EXCEEDED` |
//! | | a coordinate is not finite | 9005 `BAD_ARGUMENT` |
//! | cell array 3 | more cells than the point limit | 9004 `LIMIT_EXCEEDED` |
//! | | a corner coordinate is not finite, a dimension is 0, or not `columns * rows` colours | 9005 `BAD_ARGUMENT` |
//! | | a colour index < 0 | 113 `COLR_INDX_LT_0` |
//! | pattern size | a component is not finite or not greater than 0 | 9005 `BAD_ARGUMENT` |
//! | pattern reference point and vectors | a value is not finite | 9005 `BAD_ARGUMENT` |
//! | text 3, text | more than [`MAX_TEXT_CHARACTERS`] characters | 9004 `LIMIT_EXCEEDED` |
//! | | a coordinate of the position or a direction vector is not finite | 9005 `BAD_ARGUMENT` |
//! | text 3 | the direction vectors are zero or parallel | 9005 `BAD_ARGUMENT` |
//! | annotation text relative 3 | more than [`MAX_TEXT_CHARACTERS`] characters | 9004 `LIMIT_EXCEEDED` |
//! | | a coordinate of the reference point or the offset is not finite | 9005 `BAD_ARGUMENT` |
//! | annotation text character height, up vector | a value is not finite | 9005 `BAD_ARGUMENT` |
//! | the PHIGS PLUS elements | see [`super::plus`] | |
//!
//! Everything else is stored as given, as ISO 9592 asks: linetype, marker
//! type, edgetype, text font and interior style index values the
//! workstation lacks are replaced by its defaults at traversal, not refused
//! here (hatch style indices below 1 are workstation-dependent, so the
//! interior style index has no lower bound). ISO 9592 lists no error for a
//! character height of zero or less (traversal uses its absolute value) nor
//! for a zero character up vector, so neither is refused. A half-space with
//! a zero normal has no inside at all; PHIGS has no number for it, so it is
//! refused as a bad argument. ISO 9592's error 117 (a cell array dimension
//! below zero) cannot arise, the protocol's dimensions being unsigned; a
//! dimension of zero, which leaves no cell to draw, and a colour list of the
//! wrong length are refused as bad arguments (9005), as is a pattern size
//! that is not positive, for which PHIGS has no number. Pattern reference
//! vectors that are zero or parallel are stored: such a pattern has no
//! cells, and is drawn as tessellation says. Text direction vectors that
//! are zero or parallel span no text plane, so the text could not be drawn
//! at all; ISO 9592 gives no number for them, and they are refused as bad
//! arguments. `execute_structure` is checked by the caller
//! (cycles, the structure count), which knows the store.

use phigs_protocol::{ErrorCode, GeneralColour, HalfSpace3, Matrix4, Operation, Points3};

use super::element::Element;
use super::Refusal;
use crate::checks::{bundle_index, colour_index, finite, view_index};

/// The most characters one text primitive may hold.
pub const MAX_TEXT_CHARACTERS: usize = 65_536;

impl Element {
    /// The element that `op` creates, once its arguments pass the checks in
    /// the table above; `max_points` is the server's limit on points in one
    /// primitive.
    pub fn validated(op: &Operation, max_points: usize) -> Result<Self, Refusal> {
        check(op, max_points)?;
        Self::from_operation(op).ok_or_else(|| {
            (
                ErrorCode::BAD_ARGUMENT,
                format!("{} is not a structure element", op.name()),
            )
        })
    }
}

/// Checks the arguments of `op` as the table above says.
fn check(op: &Operation, max_points: usize) -> Result<(), Refusal> {
    match op {
        Operation::Polyline3 { points }
        | Operation::Polymarker3 { points }
        | Operation::FillArea3 { points } => geometry(points, max_points),
        Operation::SetPolylineColourIndex { index }
        | Operation::SetPolymarkerColourIndex { index }
        | Operation::SetInteriorColourIndex { index }
        | Operation::SetEdgeColourIndex { index }
        | Operation::SetTextColourIndex { index } => colour_index(*index),
        Operation::SetPolylineColour { colour }
        | Operation::SetPolymarkerColour { colour }
        | Operation::SetTextColour { colour }
        | Operation::SetInteriorColour { colour }
        | Operation::SetEdgeColour { colour } => general(*colour),
        Operation::SetPolylineIndex { index }
        | Operation::SetPolymarkerIndex { index }
        | Operation::SetTextIndex { index }
        | Operation::SetInteriorIndex { index }
        | Operation::SetEdgeIndex { index } => bundle_index(*index),
        Operation::SetViewIndex { index } => view_index(*index),
        Operation::SetLinewidthScaleFactor { scale } => finite("linewidth scale factor", *scale),
        Operation::SetMarkerSizeScaleFactor { scale } => finite("marker size scale factor", *scale),
        Operation::SetEdgewidthScaleFactor { scale } => finite("edgewidth scale factor", *scale),
        Operation::SetCharacterExpansionFactor { factor } => {
            finite("character expansion factor", *factor)
        }
        Operation::SetCharacterSpacing { spacing } => finite("character spacing", *spacing),
        Operation::SetCharacterHeight { height } => finite("character height", *height),
        Operation::SetCharacterUpVector { up } => {
            finite("character up vector x", up[0])?;
            finite("character up vector y", up[1])
        }
        Operation::SetLocalTransformation3 { matrix, .. }
        | Operation::SetGlobalTransformation3 { matrix } => finite_matrix(matrix),
        Operation::SetModellingClippingVolume3 { half_spaces, .. } => half_spaces
            .iter()
            .enumerate()
            .try_for_each(|(i, half_space)| check_half_space(i, half_space)),
        Operation::FillAreaSet3 { sets } => {
            let total = sets.iter().map(Points3::len).fold(0, usize::saturating_add);
            if total > max_points {
                return Err((
                    ErrorCode::LIMIT_EXCEEDED,
                    format!("{total} points in all is more than the {max_points} allowed (max_points_per_primitive)"),
                ));
            }
            sets.iter().try_for_each(|set| geometry(set, max_points))
        }
        Operation::CellArray3 {
            corners,
            columns,
            rows,
            colours,
        } => cell_array(corners, *columns, *rows, colours, max_points),
        Operation::SetPatternSize { width, height } => {
            for (what, value) in [("pattern width", *width), ("pattern height", *height)] {
                finite(what, value)?;
                if value <= 0.0 {
                    return Err((
                        ErrorCode::BAD_ARGUMENT,
                        format!("the {what} {value} is not greater than zero"),
                    ));
                }
            }
            Ok(())
        }
        Operation::SetPatternReferencePointAndVectors { point, vectors } => {
            let values = point.iter().chain(vectors.iter().flatten());
            if values.clone().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err((
                    ErrorCode::BAD_ARGUMENT,
                    "the pattern reference point or a vector has a value that is not finite"
                        .to_owned(),
                ))
            }
        }
        Operation::Text3 {
            origin,
            vectors,
            text,
        } => text_primitive(origin, vectors, text),
        Operation::Text { origin, text } => text_primitive(
            &[origin[0], origin[1], 0.0],
            &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            text,
        ),
        Operation::AnnotationTextRelative3 {
            reference,
            offset,
            text,
        } => {
            text_length(text)?;
            if reference.iter().chain(offset).all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err((
                    ErrorCode::BAD_ARGUMENT,
                    "the annotation reference point or offset has a value that is not finite"
                        .to_owned(),
                ))
            }
        }
        Operation::SetAnnotationTextCharacterHeight { height } => {
            finite("annotation text character height", *height)
        }
        Operation::SetAnnotationTextCharacterUpVector { up } => {
            finite("annotation text character up vector x", up[0])?;
            finite("annotation text character up vector y", up[1])
        }
        _ => super::plus::check(op, max_points),
    }
}

fn text_length(text: &str) -> Result<(), Refusal> {
    let characters = text.chars().count();
    if characters > MAX_TEXT_CHARACTERS {
        return Err((
            ErrorCode::LIMIT_EXCEEDED,
            format!("{characters} characters is more than the {MAX_TEXT_CHARACTERS} allowed"),
        ));
    }
    Ok(())
}

fn text_primitive(origin: &[f32; 3], vectors: &[[f32; 3]; 2], text: &str) -> Result<(), Refusal> {
    text_length(text)?;
    if !origin
        .iter()
        .chain(vectors.iter().flatten())
        .all(|v| v.is_finite())
    {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            "the text position or a direction vector has a value that is not finite".to_owned(),
        ));
    }
    let [first, second] = vectors.map(|v| glam::DVec3::new(v[0].into(), v[1].into(), v[2].into()));
    let spanned = first.cross(second).length();
    if spanned <= 1e-9 * first.length() * second.length() || spanned == 0.0 {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            format!(
                "the text direction vectors {:?} and {:?} are zero or parallel, so they span no text plane",
                vectors[0], vectors[1]
            ),
        ));
    }
    Ok(())
}

fn cell_array(
    corners: &[[f32; 3]; 3],
    columns: u32,
    rows: u32,
    colours: &[i32],
    max_cells: usize,
) -> Result<(), Refusal> {
    if !corners.iter().flatten().all(|c| c.is_finite()) {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            "a cell array corner has a coordinate that is not finite".to_owned(),
        ));
    }
    if columns == 0 || rows == 0 {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            format!("a {columns}x{rows} cell array has a dimension of zero"),
        ));
    }
    let cells = u64::from(columns) * u64::from(rows);
    if cells > max_cells as u64 {
        return Err((
            ErrorCode::LIMIT_EXCEEDED,
            format!(
                "{cells} cells is more than the {max_cells} allowed (max_points_per_primitive)"
            ),
        ));
    }
    if colours.len() as u64 != cells {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            format!(
                "a {columns}x{rows} cell array needs {cells} colours, not {}",
                colours.len()
            ),
        ));
    }
    colours.iter().try_for_each(|&index| colour_index(index))
}

fn geometry(points: &Points3, max: usize) -> Result<(), Refusal> {
    if points.len() > max {
        return Err((
            ErrorCode::LIMIT_EXCEEDED,
            format!(
                "{} points is more than the {max} allowed (max_points_per_primitive)",
                points.len()
            ),
        ));
    }
    if let Some(i) = points
        .0
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            format!("point {} has a coordinate that is not finite", i + 1),
        ));
    }
    Ok(())
}

/// A general colour: error 113 for an indirect index below 0, 118 for an
/// RGB component outside [0, 1].
pub(super) fn general(colour: GeneralColour) -> Result<(), Refusal> {
    match colour {
        GeneralColour::Indirect(index) => colour_index(index),
        GeneralColour::Rgb(rgb) if rgb.iter().all(|c| (0.0..=1.0).contains(c)) => Ok(()),
        GeneralColour::Rgb(rgb) => Err((
            ErrorCode::BAD_COLR,
            format!("colour {rgb:?} has a component outside [0, 1]"),
        )),
    }
}

fn finite_matrix(matrix: &Matrix4) -> Result<(), Refusal> {
    if matrix.rows.iter().flatten().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err((
            ErrorCode::BAD_ARGUMENT,
            "the matrix has an entry that is not a finite number".to_owned(),
        ))
    }
}

fn check_half_space(i: usize, half_space: &HalfSpace3) -> Result<(), Refusal> {
    let values = half_space.point.iter().chain(&half_space.normal);
    if !values.clone().all(|v| v.is_finite()) {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            format!("half-space {} has a value that is not finite", i + 1),
        ));
    }
    if half_space.normal.iter().all(|&c| c == 0.0) {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            format!("half-space {} has a zero normal vector", i + 1),
        ));
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use phigs_protocol::{
        ClipOperator, CompositionType, HorizontalAlignment, TextPath, VerticalAlignment,
    };

    use super::*;

    fn code(op: Operation) -> Option<ErrorCode> {
        Element::validated(&op, 4).err().map(|(code, _)| code)
    }

    fn cells(columns: u32, rows: u32, colours: Vec<i32>) -> Operation {
        Operation::CellArray3 {
            corners: [[0.0; 3], [1.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
            columns,
            rows,
            colours,
        }
    }

    #[test]
    fn each_check_gives_its_error_number() {
        let nan = f32::NAN;
        let cases = [
            (
                Operation::Polyline3 {
                    points: vec![[0.0; 3]; 5].into(),
                },
                Some(ErrorCode::LIMIT_EXCEEDED),
            ),
            (
                Operation::Polymarker3 {
                    points: vec![[0.0, nan, 0.0]].into(),
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                Operation::FillArea3 {
                    points: vec![[0.0; 3]; 4].into(),
                },
                None,
            ),
            (
                Operation::SetEdgeColourIndex { index: -1 },
                Some(ErrorCode::COLR_INDX_LT_0),
            ),
            (Operation::SetTextColourIndex { index: 0 }, None),
            (
                Operation::SetInteriorColour {
                    colour: GeneralColour::Indirect(-2),
                },
                Some(ErrorCode::COLR_INDX_LT_0),
            ),
            (
                Operation::SetPolylineColour {
                    colour: GeneralColour::Rgb([0.0, 1.5, 0.0]),
                },
                Some(ErrorCode::BAD_COLR),
            ),
            (
                Operation::SetEdgeColour {
                    colour: GeneralColour::Rgb([0.0, 1.0, 0.5]),
                },
                None,
            ),
            (
                Operation::SetTextIndex { index: 0 },
                Some(ErrorCode::BUN_INDX_LT_1),
            ),
            (Operation::SetEdgeIndex { index: 1 }, None),
            (
                Operation::SetViewIndex { index: -1 },
                Some(ErrorCode::VIEW_INDX_LT_0),
            ),
            (Operation::SetViewIndex { index: 0 }, None),
            (
                Operation::SetCharacterHeight {
                    height: f32::INFINITY,
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (Operation::SetCharacterHeight { height: -2.0 }, None),
            (Operation::SetCharacterUpVector { up: [0.0, 0.0] }, None),
            (Operation::SetInteriorStyleIndex { index: -3 }, None),
            (Operation::SetMarkerType { marker_type: 99 }, None),
            (
                Operation::SetLocalTransformation3 {
                    matrix: Matrix4::scaling(nan, 1.0, 1.0),
                    composition: CompositionType::Replace,
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                Operation::SetModellingClippingVolume3 {
                    operator: ClipOperator::Replace,
                    half_spaces: vec![HalfSpace3 {
                        point: [0.0; 3],
                        normal: [0.0; 3],
                    }],
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (Operation::CloseStructure, Some(ErrorCode::BAD_ARGUMENT)),
            (
                Operation::FillAreaSet3 {
                    sets: vec![vec![[0.0; 3]; 3].into(), vec![[0.0; 3]; 2].into()],
                },
                Some(ErrorCode::LIMIT_EXCEEDED),
            ),
            (
                Operation::FillAreaSet3 {
                    sets: vec![vec![[0.0; 3]; 2].into(), vec![[nan; 3]].into()],
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                Operation::FillAreaSet3 {
                    sets: vec![vec![[0.0; 3]; 2].into(), vec![[0.0; 3]; 2].into()],
                },
                None,
            ),
            (cells(2, 2, vec![1, 2, 3, 4]), None),
            (cells(2, 2, vec![1, 2, 3]), Some(ErrorCode::BAD_ARGUMENT)),
            (cells(0, 2, vec![]), Some(ErrorCode::BAD_ARGUMENT)),
            (
                cells(2, 2, vec![1, 2, -1, 4]),
                Some(ErrorCode::COLR_INDX_LT_0),
            ),
            (cells(5, 1, vec![1; 5]), Some(ErrorCode::LIMIT_EXCEEDED)),
            (
                Operation::SetPatternSize {
                    width: 0.5,
                    height: 0.0,
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                Operation::SetPatternSize {
                    width: 0.5,
                    height: 0.25,
                },
                None,
            ),
            (
                Operation::SetPatternReferencePointAndVectors {
                    point: [0.0; 3],
                    vectors: [[1.0, 0.0, 0.0], [0.0, f32::INFINITY, 0.0]],
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                Operation::SetPatternReferencePointAndVectors {
                    point: [0.0; 3],
                    vectors: [[0.0; 3], [0.0; 3]],
                },
                None,
            ),
        ];
        for (op, expected) in cases {
            assert_eq!(code(op.clone()), expected, "{op:?}");
        }
    }

    #[test]
    fn a_valid_operation_gives_the_element_it_describes() {
        let op = Operation::SetLocalTransformation3 {
            matrix: Matrix4::translation(1.0, 2.0, 3.0),
            composition: CompositionType::Preconcatenate,
        };
        let element = Element::validated(&op, 4).unwrap();
        assert_eq!(element.to_operation(), op);
        let new_elements = [
            Operation::FillAreaSet3 {
                sets: vec![
                    vec![[0.0; 3], [1.0, 0.0, 0.0]].into(),
                    vec![[0.0, 1.0, 0.0]].into(),
                ],
            },
            cells(2, 1, vec![3, 0]),
            Operation::SetPatternSize {
                width: 0.5,
                height: 0.25,
            },
            Operation::SetPatternReferencePointAndVectors {
                point: [1.0, 2.0, 3.0],
                vectors: [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            },
        ];
        for op in new_elements {
            let element = Element::validated(&op, 4).unwrap();
            assert_eq!(element.to_operation(), op);
            assert_eq!(Some(element.kind()), op.element_kind());
        }
    }

    #[test]
    fn text_is_checked_and_kept_as_given() {
        let text3 = |vectors: [[f32; 3]; 2], text: &str| Operation::Text3 {
            origin: [0.0, 1.0, 2.0],
            vectors,
            text: text.to_owned(),
        };
        let plane = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let long = "x".repeat(MAX_TEXT_CHARACTERS + 1);
        let cases = [
            (text3(plane, "Hi"), None),
            (text3(plane, &long), Some(ErrorCode::LIMIT_EXCEEDED)),
            (text3(plane, &"\u{e9}".repeat(MAX_TEXT_CHARACTERS)), None),
            (
                text3([[0.0; 3], [0.0, 1.0, 0.0]], "a"),
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                text3([[1.0, 1.0, 0.0], [-2.0, -2.0, 0.0]], "a"),
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                text3([[1.0, f32::INFINITY, 0.0], [0.0, 1.0, 0.0]], "a"),
                Some(ErrorCode::BAD_ARGUMENT),
            ),
            (
                Operation::Text {
                    origin: [f32::NAN, 0.0],
                    text: "a".to_owned(),
                },
                Some(ErrorCode::BAD_ARGUMENT),
            ),
        ];
        for (op, expected) in cases {
            assert_eq!(code(op.clone()), expected, "{}", op.name());
        }
        let annotation = |reference: [f32; 3], text: &str| Operation::AnnotationTextRelative3 {
            reference,
            offset: [0.1, 0.0, 0.0],
            text: text.to_owned(),
        };
        assert_eq!(code(annotation([0.0; 3], "a")), None);
        assert_eq!(
            code(annotation([0.0, f32::NAN, 0.0], "a")),
            Some(ErrorCode::BAD_ARGUMENT)
        );
        assert_eq!(
            code(annotation([0.0; 3], &long)),
            Some(ErrorCode::LIMIT_EXCEEDED)
        );
        assert_eq!(
            code(Operation::SetAnnotationTextCharacterHeight {
                height: f32::INFINITY
            }),
            Some(ErrorCode::BAD_ARGUMENT)
        );
        assert_eq!(
            code(Operation::SetAnnotationTextCharacterUpVector {
                up: [0.0, f32::NAN]
            }),
            Some(ErrorCode::BAD_ARGUMENT)
        );
        for op in [
            annotation([1.0, 2.0, 3.0], "note"),
            Operation::SetAnnotationTextCharacterHeight { height: -0.5 },
            Operation::SetAnnotationTextCharacterUpVector { up: [0.0, 0.0] },
            Operation::SetAnnotationTextPath {
                path: TextPath::Down,
            },
            Operation::SetAnnotationTextAlignment {
                horizontal: HorizontalAlignment::Right,
                vertical: VerticalAlignment::Bottom,
            },
            Operation::SetAnnotationStyle { style: 7 },
            text3([[0.0, 0.0, 2.0], [0.0, 1.0, 1.0]], "text 3"),
            Operation::Text {
                origin: [0.5, -1.0],
                text: "text".to_owned(),
            },
        ] {
            let element = Element::validated(&op, 4).unwrap();
            assert_eq!(element.to_operation(), op);
            assert_eq!(Some(element.kind()), op.element_kind());
        }
    }
}
