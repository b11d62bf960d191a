//! Translation of parsed BIF structures to the Phigs operations that build
//! them: `BEGIN_STRUCTURE n ; ... END_STRUCTURE ;` becomes
//! [`Operation::OpenStructure`], one or more element operations per entity,
//! and [`Operation::CloseStructure`] (BIF-NOTES.md section 3).
//!
//! What this module translates itself:
//!
//! - primitives: `LINE`/`LINE3` (with `VERTEX_COLORS` a one-polyline
//!   [`Operation::PolylineSet3Data`]), `MARKER`/`MARKER3`, `POLYGON`,
//!   `FILL_AREA_SET`, `POLYGON3` and `FILL_AREA_SET3` (fill area set with
//!   data, one facet), `TEXT`/`TEXT3`;
//! - the direct and indexed colours of lines, markers, interiors, back
//!   interiors, edges and text (BIF index `i` is PHIGS index `i + 1`;
//!   colour triples are taken as RGB);
//! - line type, width and shading, marker type and size, interior style
//!   (front and back) and pattern index, edge flag, type and width;
//! - `EXECUTE_STRUCTURE`, `CALL_STRUCTURE` (the callee's entities inlined,
//!   as the reference does, from the structures made known with
//!   [`Translator::define`]; an unknown one is empty), `LABEL`;
//! - the matrix table ([`MatrixTable`]: `IDENTITY3`, `TRANSLATE3`,
//!   `SCALE3`, `ROTATE3`, `ROTATE_XYZ3`, `MATRIX3`, `CONCAT_MATRIX3`,
//!   `INVERT_MATRIX3`, `PUSH_MATRIX3`, `POP_MATRIX3`), which produce no
//!   element, and `APPLY_TO_LOCAL3`, `APPLY_TO_GLOBAL3`,
//!   `LOCAL_TRANSFORMATION3`, `GLOBAL_TRANSFORMATION3`, which do.
//!
//! Every other entity goes to `elements` (the PHIGS PLUS primitives,
//! generated spheres and circles, NURBS, annotation text, shading,
//! lighting, face, text, HLHSR, depth cue and view attributes; its module
//! docs give its decisions); what it does not translate either (only
//! `PIXEL_MAP3`) is [`TranslateError::Unsupported`]: nothing is silently
//! dropped. The view and traversal-state matrix entities
//! (`VIEW_ORIENTATION3`, `VIEW_MAPPING3`, `GET_MATRIX3`) need the
//! workstation or the traversal and are run by the executor
//! ([`super::plb`]).
//!
//! `APPLY_TO_*` take the table entry's value **when translated**. BIF reads
//! it when the element is traversed: [`Translator::compile`] records where
//! they stand so that the executor can replace them as each frame's walk
//! finds their values.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use phigs_protocol::{
    CompositionType, EdgeFlag, GeneralColour, InteriorStyle, Matrix4, Operation, Points3,
    PolylineShadingMethod, TextPrecision, VertexData,
};

use super::ast::{self, Axis, Composition, Entity, Statement, Structure};
use super::colours::ColourTable;
use super::GeometryFile;

/// How many entries the matrix table has (ids 0 to 255).
pub const MATRIX_TABLE_SIZE: usize = 256;
/// How deep the `PUSH_MATRIX3` stack goes.
pub const MATRIX_STACK_DEPTH: usize = 64;
/// How deep `CALL_STRUCTURE` inclusions may nest (a deeper one is taken
/// for a recursion).
pub const MAX_CALL_DEPTH: usize = 64;

/// Why an entity could not be translated. Every error names the file, the
/// line and the column of the entity.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TranslateError {
    /// The translation does not handle this entity (yet).
    #[error("{}:{line}:{column}: {entity} is not supported by the translation", file.display())]
    Unsupported {
        /// The entity's BIF keyword.
        entity: &'static str,
        /// The file it stands in.
        file: PathBuf,
        /// Its line, from 1.
        line: u32,
        /// Its column, from 1.
        column: u32,
    },
    /// The entity's arguments cannot be translated (an id out of range,
    /// data counts that do not match, a stack overflow).
    #[error("{}:{line}:{column}: {entity}: {reason}", file.display())]
    Invalid {
        /// The entity's BIF keyword.
        entity: &'static str,
        /// What is wrong.
        reason: String,
        /// The file it stands in.
        file: PathBuf,
        /// Its line, from 1.
        line: u32,
        /// Its column, from 1.
        column: u32,
    },
}

/// A 4x4 matrix in column-vector layout (p' = M p), f64 while composing.
pub type Rows = [[f64; 4]; 4];

/// The identity matrix.
pub const IDENTITY: Rows = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// The product `a b` (b acts on points first).
pub fn multiply(a: &Rows, b: &Rows) -> Rows {
    let mut product = [[0.0; 4]; 4];
    for (i, row) in product.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    product
}

/// `target` composed with `operand`: REPLACE gives `operand`, PRECONCAT
/// `target operand`, POSTCONCAT `operand target`.
pub fn compose(target: &Rows, operand: &Rows, composition: Composition) -> Rows {
    match composition {
        Composition::Replace => *operand,
        Composition::Preconcat => multiply(target, operand),
        Composition::Postconcat => multiply(operand, target),
    }
}

/// The translation by `t`.
pub fn translation(t: [f64; 3]) -> Rows {
    let mut m = IDENTITY;
    m[0][3] = t[0];
    m[1][3] = t[1];
    m[2][3] = t[2];
    m
}

/// The scale by `s`.
pub fn scaling(s: [f64; 3]) -> Rows {
    let mut m = IDENTITY;
    m[0][0] = s[0];
    m[1][1] = s[1];
    m[2][2] = s[2];
    m
}

/// The right-handed rotation by `degrees` about `axis`.
pub fn rotation(degrees: f64, axis: Axis) -> Rows {
    let (s, c) = degrees.to_radians().sin_cos();
    let mut m = IDENTITY;
    let (a, b) = match axis {
        Axis::X => (1, 2),
        Axis::Y => (2, 0),
        Axis::Z => (0, 1),
    };
    m[a][a] = c;
    m[a][b] = -s;
    m[b][a] = s;
    m[b][b] = c;
    m
}

/// `ROTATE_XYZ3`'s matrix: Rz(az) Ry(ay) Rx(ax), X applied first.
pub fn rotation_xyz(degrees: [f64; 3]) -> Rows {
    let x = rotation(degrees[0], Axis::X);
    let y = rotation(degrees[1], Axis::Y);
    let z = rotation(degrees[2], Axis::Z);
    multiply(&z, &multiply(&y, &x))
}

/// The inverse of `m`, or `None` when it is singular (Gauss-Jordan with
/// partial pivoting).
pub fn invert(m: &Rows) -> Option<Rows> {
    let mut a = *m;
    let mut inverse = IDENTITY;
    for column in 0..4 {
        let pivot =
            (column..4).max_by(|&i, &j| a[i][column].abs().total_cmp(&a[j][column].abs()))?;
        if a[pivot][column].abs() < 1e-12 {
            return None;
        }
        a.swap(column, pivot);
        inverse.swap(column, pivot);
        let scale = a[column][column];
        for k in 0..4 {
            a[column][k] /= scale;
            inverse[column][k] /= scale;
        }
        for row in 0..4 {
            if row != column {
                let factor = a[row][column];
                for k in 0..4 {
                    a[row][k] -= factor * a[column][k];
                    inverse[row][k] -= factor * inverse[column][k];
                }
            }
        }
    }
    Some(inverse)
}

/// The f32 [`Matrix4`] of `rows`.
pub fn to_matrix4(rows: &Rows) -> Matrix4 {
    Matrix4 {
        rows: rows.map(|row| row.map(|value| value as f32)),
    }
}

/// The BIF matrix table (BIF-NOTES.md sections 2.5 and 3.5): 256 entries,
/// zero-filled at the start, and the stack of entry 0.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixTable {
    entries: Vec<Rows>,
    stack: Vec<Rows>,
}

impl Default for MatrixTable {
    fn default() -> Self {
        Self {
            entries: vec![[[0.0; 4]; 4]; MATRIX_TABLE_SIZE],
            stack: Vec::new(),
        }
    }
}

impl MatrixTable {
    /// Entry `id`, if there is one.
    pub fn get(&self, id: i64) -> Option<&Rows> {
        usize::try_from(id).ok().and_then(|i| self.entries.get(i))
    }

    /// Entry `id` to change, if there is one.
    pub fn get_mut(&mut self, id: i64) -> Option<&mut Rows> {
        usize::try_from(id)
            .ok()
            .and_then(|i| self.entries.get_mut(i))
    }
}

/// Translates BIF structures, keeping the matrix table and the structures
/// `CALL_STRUCTURE` may include across calls.
#[derive(Debug, Clone, Default)]
pub struct Translator {
    /// The matrix table.
    pub matrices: MatrixTable,
    /// The colour table, for colours given by index in vertex and facet
    /// data.
    pub colours: ColourTable,
    structures: HashMap<i64, Arc<Vec<(PathBuf, Statement)>>>,
    /// Where the `APPLY_TO_*` elements of the structure being compiled
    /// stand in its operations.
    apply_positions: Vec<usize>,
    /// Whether an unsupported entity is skipped (and kept in `skipped`)
    /// rather than an error.
    skip_unsupported: bool,
    skipped: Vec<TranslateError>,
}

/// A structure translated for a server: its operations (open, elements,
/// close, so an element's position is its index) and the positions of the
/// elements whose value comes from the matrix table when traversed
/// (`APPLY_TO_*`, including those of structures it calls), in traversal
/// order.
#[derive(Debug, Clone, PartialEq)]
pub struct Compiled {
    /// The structure's identifier on the server.
    pub structure: i32,
    /// `OpenStructure`, the elements, `CloseStructure`.
    pub operations: Vec<Operation>,
    /// Indices into `operations` of the `APPLY_TO_*` elements.
    pub apply_positions: Vec<usize>,
}

/// Where the entity being translated is, for errors.
#[derive(Clone, Copy)]
struct Place<'a> {
    file: &'a Path,
    statement: &'a Statement,
}

impl Place<'_> {
    fn invalid(&self, reason: impl Into<String>) -> TranslateError {
        TranslateError::Invalid {
            entity: self.statement.entity.keyword(),
            reason: reason.into(),
            file: self.file.to_path_buf(),
            line: self.statement.at.line,
            column: self.statement.at.column,
        }
    }

    fn unsupported(&self) -> TranslateError {
        TranslateError::Unsupported {
            entity: self.statement.entity.keyword(),
            file: self.file.to_path_buf(),
            line: self.statement.at.line,
            column: self.statement.at.column,
        }
    }

    fn int(&self, value: i64) -> Result<i32, TranslateError> {
        i32::try_from(value).map_err(|_| self.invalid(format!("{value} is out of range")))
    }

    /// A BIF 0-based index or enumeration as PHIGS's, one more.
    fn shifted(&self, value: i64) -> Result<i32, TranslateError> {
        value
            .checked_add(1)
            .and_then(|v| i32::try_from(v).ok())
            .ok_or_else(|| self.invalid(format!("{value} is out of range")))
    }

    fn matrix(&self, table: &MatrixTable, id: i64) -> Result<Rows, TranslateError> {
        table
            .get(id)
            .copied()
            .ok_or_else(|| self.invalid(format!("matrix {id} is not in 0 to 255")))
    }
}

fn point2(p: &ast::Point2) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, 0.0]
}

fn point3(p: &ast::Point3) -> [f32; 3] {
    p.map(|v| v as f32)
}

fn points2(points: &[ast::Point2]) -> Points3 {
    Points3(points.iter().map(point2).collect())
}

fn points3(points: &[ast::Point3]) -> Points3 {
    Points3(points.iter().map(point3).collect())
}

fn rgb(colour: &ast::Colour) -> GeneralColour {
    GeneralColour::Rgb(point3(colour))
}

fn composition(composition: Composition) -> CompositionType {
    match composition {
        Composition::Replace => CompositionType::Replace,
        Composition::Preconcat => CompositionType::Preconcatenate,
        Composition::Postconcat => CompositionType::Postconcatenate,
    }
}

fn interior_style(style: ast::InteriorStyle) -> InteriorStyle {
    match style {
        ast::InteriorStyle::Hollow => InteriorStyle::Hollow,
        ast::InteriorStyle::Solid => InteriorStyle::Solid,
        ast::InteriorStyle::Pattern => InteriorStyle::Pattern,
        ast::InteriorStyle::Empty => InteriorStyle::Empty,
    }
}

/// One contour's vertex data: positions, and the colours and normals that
/// are given, each one a vertex.
fn vertex_data(
    place: Place<'_>,
    points: &[ast::Point3],
    colours: Option<&Vec<ast::Colour>>,
    normals: Option<&Vec<ast::Point3>>,
) -> Result<VertexData, TranslateError> {
    let per_vertex = |what: &str, data: Option<&Vec<[f64; 3]>>| match data {
        Some(data) if data.len() != points.len() => Err(place.invalid(format!(
            "{} {what} for {} vertices",
            data.len(),
            points.len()
        ))),
        Some(data) => Ok(Some(points3(data))),
        None => Ok(None),
    };
    Ok(VertexData {
        positions: points3(points),
        colours: per_vertex("vertex colours", colours)?,
        normals: per_vertex("vertex normals", normals)?,
    })
}

/// The one facet value of `POLYGON3`'s facet data.
fn single_facet(
    place: Place<'_>,
    what: &str,
    data: Option<&Vec<[f64; 3]>>,
) -> Result<Option<[f32; 3]>, TranslateError> {
    match data.map(Vec::as_slice) {
        None => Ok(None),
        Some([one]) => Ok(Some(point3(one))),
        Some(more) => Err(place.invalid(format!("{} {what} for 1 facet", more.len()))),
    }
}

impl Translator {
    /// A translator with a zero-filled matrix table and no structures known.
    pub fn new() -> Self {
        Self::default()
    }

    /// Makes the structures of `geometry` (read from `file`) known to
    /// `CALL_STRUCTURE`; a structure defined again is appended to.
    pub fn define(&mut self, file: &Path, geometry: &GeometryFile) {
        for structure in &geometry.structures {
            Arc::make_mut(self.structures.entry(structure.id).or_default()).extend(
                structure
                    .body
                    .iter()
                    .map(|statement| (file.to_path_buf(), statement.clone())),
            );
        }
    }

    /// The statements of structure `id` as [`Translator::define`] made them
    /// known, each with its file; `None` for a structure never defined.
    pub fn body(&self, id: i64) -> Option<Arc<Vec<(PathBuf, Statement)>>> {
        self.structures.get(&id).cloned()
    }

    /// Forgets every structure (`CLEAR_GEOMETRY`).
    pub fn clear_structures(&mut self) {
        self.structures.clear();
    }

    /// Translates structure `id` as defined so far (an undefined one is
    /// empty) without changing the matrix table: the `APPLY_TO_*` elements
    /// take the values they would have if it were traversed now, and their
    /// positions are recorded so that a traversal can patch them.
    pub fn compile(&mut self, id: i64) -> Result<Compiled, TranslateError> {
        let body = self.structures.get(&id).cloned().unwrap_or_default();
        let structure_id = i32::try_from(id).map_err(|_| TranslateError::Invalid {
            entity: "EXECUTE_STRUCTURE",
            reason: format!("structure {id} is out of range"),
            file: body.first().map(|(f, _)| f.clone()).unwrap_or_default(),
            line: body.first().map_or(0, |(_, s)| s.at.line),
            column: body.first().map_or(0, |(_, s)| s.at.column),
        })?;
        let saved = self.matrices.clone();
        self.apply_positions.clear();
        let mut operations = vec![Operation::OpenStructure { id: structure_id }];
        let translated = body
            .iter()
            .try_for_each(|(file, statement)| self.statement(file, statement, &mut operations, 0));
        self.matrices = saved;
        translated?;
        operations.push(Operation::CloseStructure);
        Ok(Compiled {
            structure: structure_id,
            operations,
            apply_positions: std::mem::take(&mut self.apply_positions),
        })
    }

    /// The operations that build `structure` (which stands in `file`):
    /// open, the elements, close. The matrix table changes as its entities
    /// say.
    pub fn structure(
        &mut self,
        file: &Path,
        structure: &Structure,
    ) -> Result<Vec<Operation>, TranslateError> {
        let id = i32::try_from(structure.id).map_err(|_| TranslateError::Invalid {
            entity: "BEGIN_STRUCTURE",
            reason: format!("structure {} is out of range", structure.id),
            file: file.to_path_buf(),
            line: structure.at.line,
            column: structure.at.column,
        })?;
        let mut operations = vec![Operation::OpenStructure { id }];
        for statement in &structure.body {
            self.statement(file, statement, &mut operations, 0)?;
        }
        operations.push(Operation::CloseStructure);
        Ok(operations)
    }

    /// Appends the element operations of one entity to `out`.
    pub fn entity(
        &mut self,
        file: &Path,
        statement: &Statement,
        out: &mut Vec<Operation>,
    ) -> Result<(), TranslateError> {
        self.statement(file, statement, out, 0)
    }

    /// Makes unsupported entities skipped rather than errors, as the
    /// reference's report counts them among its exceptions; each one
    /// skipped is kept for [`Translator::take_skipped`].
    pub fn skip_unsupported(&mut self) {
        self.skip_unsupported = true;
    }

    /// The unsupported entities skipped since the last call.
    pub fn take_skipped(&mut self) -> Vec<TranslateError> {
        std::mem::take(&mut self.skipped)
    }

    fn statement(
        &mut self,
        file: &Path,
        statement: &Statement,
        out: &mut Vec<Operation>,
        depth: usize,
    ) -> Result<(), TranslateError> {
        match self.translate_statement(file, statement, out, depth) {
            Err(unsupported @ TranslateError::Unsupported { .. }) if self.skip_unsupported => {
                self.skipped.push(unsupported);
                Ok(())
            }
            result => result,
        }
    }

    fn translate_statement(
        &mut self,
        file: &Path,
        statement: &Statement,
        out: &mut Vec<Operation>,
        depth: usize,
    ) -> Result<(), TranslateError> {
        let place = Place { file, statement };
        let operation = match &statement.entity {
            // Structures.
            Entity::ExecuteStructure(id) => Operation::ExecuteStructure {
                id: place.int(*id)?,
            },
            Entity::CallStructure(id) => {
                if depth >= MAX_CALL_DEPTH {
                    return Err(place.invalid(format!(
                        "calls nest more than {MAX_CALL_DEPTH} deep (a recursion?)"
                    )));
                }
                let body = self.structures.get(id).cloned().unwrap_or_default();
                for (callee_file, callee) in body.iter() {
                    self.statement(callee_file, callee, out, depth + 1)?;
                }
                return Ok(());
            }
            Entity::Label(label) => Operation::Label {
                label: place.int(*label)?,
            },

            // Primitives.
            Entity::Line(points) => Operation::Polyline3 {
                points: points2(points),
            },
            Entity::Line3(line) => {
                let colours = self.data_colours(
                    place,
                    line.data.vertex_colours.as_ref(),
                    line.data.vertex_colour_indices.as_ref(),
                )?;
                match &colours {
                    None => Operation::Polyline3 {
                        points: points3(&line.points),
                    },
                    Some(colours) => Operation::PolylineSet3Data {
                        polylines: vec![vertex_data(place, &line.points, Some(colours), None)?],
                    },
                }
            }
            Entity::Marker(points) => Operation::Polymarker3 {
                points: points2(points),
            },
            Entity::Marker3(points) => Operation::Polymarker3 {
                points: points3(points),
            },
            Entity::Polygon(points) => Operation::FillAreaSet3 {
                sets: vec![points2(points)],
            },
            Entity::FillAreaSet(contours) => Operation::FillAreaSet3 {
                sets: contours.iter().map(|contour| points2(contour)).collect(),
            },
            Entity::Polygon3(polygon) => {
                let data = &polygon.data;
                let [vertex_colours, facet_colours] = self.vertex_and_facet_colours(place, data)?;
                Operation::FillAreaSet3Data {
                    facet_colour: single_facet(place, "facet colours", facet_colours.as_ref())?,
                    facet_normal: single_facet(
                        place,
                        "facet normals",
                        data.facet_normals.as_ref(),
                    )?,
                    boundaries: vec![vertex_data(
                        place,
                        &polygon.points,
                        vertex_colours.as_ref(),
                        data.vertex_normals.as_ref(),
                    )?],
                }
            }
            Entity::FillAreaSet3(set) => {
                let data = &set.data;
                elements::no_edge_visibility(place, data.edge_visibility.is_some())?;
                let vertex_colours = self.contour_colours(
                    place,
                    data.vertex_colours.as_ref(),
                    data.vertex_colour_indices.as_ref(),
                )?;
                let facet_colour = match data.facet_colour_index {
                    Some(index) => Some(self.indexed_colour(place, index)?),
                    None => data.facet_colour,
                };
                let per_contour = |what: &str, groups: Option<&Vec<Vec<[f64; 3]>>>| match groups {
                    Some(groups) if groups.len() != set.contours.len() => {
                        Err(place.invalid(format!(
                            "{} {what} groups for {} contours",
                            groups.len(),
                            set.contours.len()
                        )))
                    }
                    _ => Ok(()),
                };
                per_contour("vertex colour", vertex_colours.as_ref())?;
                per_contour("vertex normal", data.vertex_normals.as_ref())?;
                let boundaries = set
                    .contours
                    .iter()
                    .enumerate()
                    .map(|(i, contour)| {
                        vertex_data(
                            place,
                            contour,
                            vertex_colours.as_ref().and_then(|c| c.get(i)),
                            data.vertex_normals.as_ref().and_then(|n| n.get(i)),
                        )
                    })
                    .collect::<Result<_, _>>()?;
                Operation::FillAreaSet3Data {
                    facet_colour: facet_colour.as_ref().map(point3),
                    facet_normal: data.facet_normal.as_ref().map(point3),
                    boundaries,
                }
            }
            Entity::Text(text) => Operation::Text {
                origin: [text.position[0] as f32, text.position[1] as f32],
                text: text.text.clone(),
            },
            Entity::Text3(text) => {
                let [base, up] = text.direction.unwrap_or([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
                Operation::Text3 {
                    origin: point3(&text.position),
                    vectors: [point3(&base), point3(&up)],
                    text: text.text.clone(),
                }
            }

            // Colours.
            Entity::LineColour(c) => Operation::SetPolylineColour { colour: rgb(c) },
            Entity::LineColourIndex(i) => Operation::SetPolylineColourIndex {
                index: place.shifted(*i)?,
            },
            Entity::MarkerColour(c) => Operation::SetPolymarkerColour { colour: rgb(c) },
            Entity::MarkerColourIndex(i) => Operation::SetPolymarkerColourIndex {
                index: place.shifted(*i)?,
            },
            Entity::InteriorColour(c) => Operation::SetInteriorColour { colour: rgb(c) },
            Entity::InteriorColourIndex(i) => Operation::SetInteriorColourIndex {
                index: place.shifted(*i)?,
            },
            Entity::BackfaceInteriorColour(c) => {
                Operation::SetBackInteriorColour { colour: rgb(c) }
            }
            Entity::BackfaceInteriorColourIndex(i) => Operation::SetBackInteriorColour {
                colour: GeneralColour::Indirect(place.shifted(*i)?),
            },
            Entity::EdgeColour(c) => Operation::SetEdgeColour { colour: rgb(c) },
            Entity::EdgeColourIndex(i) => Operation::SetEdgeColourIndex {
                index: place.shifted(*i)?,
            },
            Entity::TextColour(c) => Operation::SetTextColour { colour: rgb(c) },
            Entity::TextColourIndex(i) => Operation::SetTextColourIndex {
                index: place.shifted(*i)?,
            },

            // Styles and sizes.
            Entity::LineType(t) => Operation::SetLinetype {
                linetype: place.shifted(*t)?,
            },
            Entity::LineWidth(w) => Operation::SetLinewidthScaleFactor { scale: *w as f32 },
            Entity::LineShading(s) => Operation::SetPolylineShadingMethod {
                method: match s {
                    0 => PolylineShadingMethod::None,
                    1 => PolylineShadingMethod::Colour,
                    _ => return Err(place.invalid(format!("line shading {s} is not 0 or 1"))),
                },
            },
            Entity::MarkerType(t) => Operation::SetMarkerType {
                marker_type: place.shifted(*t)?,
            },
            Entity::MarkerSize(s) => Operation::SetMarkerSizeScaleFactor { scale: *s as f32 },
            Entity::InteriorStyle(style) => {
                out.push(Operation::SetInteriorStyle {
                    style: interior_style(*style),
                });
                Operation::SetBackInteriorStyle {
                    style: interior_style(*style),
                }
            }
            Entity::InteriorPatternIndex(i) => Operation::SetInteriorStyleIndex {
                index: place.int(*i)?,
            },
            Entity::EdgeFlag(on) => Operation::SetEdgeFlag {
                flag: if *on { EdgeFlag::On } else { EdgeFlag::Off },
            },
            Entity::EdgeType(t) => Operation::SetEdgetype {
                edgetype: place.shifted(*t)?,
            },
            Entity::EdgeWidth(w) => Operation::SetEdgewidthScaleFactor { scale: *w as f32 },
            Entity::TextPrecision(p) => Operation::SetTextPrecision {
                precision: match p {
                    ast::TextPrecision::String => TextPrecision::String,
                    ast::TextPrecision::Char => TextPrecision::Char,
                    ast::TextPrecision::Stroke => TextPrecision::Stroke,
                },
            },
            Entity::CharHeight(h) => Operation::SetCharacterHeight { height: *h as f32 },
            Entity::CharExpansion(f) => {
                Operation::SetCharacterExpansionFactor { factor: *f as f32 }
            }
            Entity::CharSpacing(s) => Operation::SetCharacterSpacing { spacing: *s as f32 },
            Entity::CharUpVector(up) => Operation::SetCharacterUpVector {
                up: [up[0] as f32, up[1] as f32],
            },

            // The matrix table: no element.
            Entity::Identity3(m) => {
                self.set_matrix(place, *m, |_| IDENTITY)?;
                return Ok(());
            }
            Entity::Translate3(op) => {
                self.compose_into(place, op.matrix, &translation(op.operand), op.composition)?;
                return Ok(());
            }
            Entity::Scale3(op) => {
                self.compose_into(place, op.matrix, &scaling(op.operand), op.composition)?;
                return Ok(());
            }
            Entity::Rotate3(op) => {
                let x = rotation(op.operand.degrees, op.operand.axis);
                self.compose_into(place, op.matrix, &x, op.composition)?;
                return Ok(());
            }
            Entity::RotateXyz3(op) => {
                self.compose_into(place, op.matrix, &rotation_xyz(op.operand), op.composition)?;
                return Ok(());
            }
            Entity::Matrix3(op) => {
                self.compose_into(place, op.matrix, &op.operand, op.composition)?;
                return Ok(());
            }
            Entity::ConcatMatrix3(concat) => {
                let x = place.matrix(&self.matrices, concat.operand)?;
                self.compose_into(place, concat.target, &x, concat.composition)?;
                return Ok(());
            }
            Entity::PushMatrix3 => {
                if self.matrices.stack.len() >= MATRIX_STACK_DEPTH {
                    return Err(place.invalid(format!(
                        "the matrix stack holds {MATRIX_STACK_DEPTH} already"
                    )));
                }
                let top = self.matrices.entries[0];
                self.matrices.stack.push(top);
                return Ok(());
            }
            Entity::PopMatrix3 => {
                let top = self
                    .matrices
                    .stack
                    .pop()
                    .ok_or_else(|| place.invalid("the matrix stack is empty"))?;
                self.matrices.entries[0] = top;
                return Ok(());
            }

            // Modelling transformations.
            Entity::ApplyToLocal3 {
                matrix,
                composition: c,
            } => {
                self.apply_positions.push(out.len());
                Operation::SetLocalTransformation3 {
                    matrix: to_matrix4(&place.matrix(&self.matrices, *matrix)?),
                    composition: composition(*c),
                }
            }
            Entity::ApplyToGlobal3(matrix) => {
                self.apply_positions.push(out.len());
                Operation::SetGlobalTransformation3 {
                    matrix: to_matrix4(&place.matrix(&self.matrices, *matrix)?),
                }
            }
            Entity::InvertMatrix3(m) => {
                let inverse = invert(&place.matrix(&self.matrices, *m)?)
                    .ok_or_else(|| place.invalid(format!("matrix {m} is singular")))?;
                self.set_matrix(place, *m, |_| inverse)?;
                return Ok(());
            }
            Entity::LocalTransformation3 {
                matrix,
                composition: c,
            } => Operation::SetLocalTransformation3 {
                matrix: to_matrix4(matrix),
                composition: composition(*c),
            },
            Entity::GlobalTransformation3(matrix) => Operation::SetGlobalTransformation3 {
                matrix: to_matrix4(matrix),
            },

            _ => return self.element(place, out),
        };
        out.push(operation);
        Ok(())
    }

    fn set_matrix(
        &mut self,
        place: Place<'_>,
        id: i64,
        value: impl FnOnce(&Rows) -> Rows,
    ) -> Result<(), TranslateError> {
        let entry = self
            .matrices
            .get_mut(id)
            .ok_or_else(|| place.invalid(format!("matrix {id} is not in 0 to 255")))?;
        *entry = value(entry);
        Ok(())
    }

    fn compose_into(
        &mut self,
        place: Place<'_>,
        id: i64,
        operand: &Rows,
        composition: Composition,
    ) -> Result<(), TranslateError> {
        self.set_matrix(place, id, |target| compose(target, operand, composition))
    }
}

/// The operations that build `structure` (standing in `file`), with a fresh
/// matrix table and no structures known to `CALL_STRUCTURE`.
pub fn translate_structure(
    file: &Path,
    structure: &Structure,
) -> Result<Vec<Operation>, TranslateError> {
    Translator::new().structure(file, structure)
}

mod elements;

#[cfg(test)]
mod tests;
