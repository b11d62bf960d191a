//! The typed BIF entities the reader produces: one [`Entity`] variant per
//! BIF entity (the payload types below hold their arguments and optional
//! groups), the files they sit in ([`VerbFile`], [`GeometryFile`]), and
//! structures and test loops.
//!
//! Values are kept as written: colour indices and enumerations are the
//! BIF values (not yet shifted to PHIGS's), colours are triples in the
//! configured colour model, matrices are rows in column-vector layout, angles
//! in degrees. Meaning is the translation's business (BIF-NOTES.md section 3).

use super::error::Position;

/// A direct colour: three components in the configured colour model.
pub type Colour = [f64; 3];
/// A 2D point (x, y).
pub type Point2 = [f64; 2];
/// A 3D point or vector (x, y, z).
pub type Point3 = [f64; 3];
/// A 4x4 matrix as four rows in column-vector layout (translation in the
/// fourth entry of the first three rows, as PHIGS writes it).
pub type Matrix4 = [[f64; 4]; 4];

/// One entity with the position of its first token.
#[derive(Debug, Clone, PartialEq)]
pub struct Statement {
    /// Where the entity's keyword is.
    pub at: Position,
    /// The entity.
    pub entity: Entity,
}

/// A verb file: top-level verb and immediate-mode geometry entities and test loops.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VerbFile {
    /// The file's items in order.
    pub items: Vec<VerbItem>,
}

/// One item of a verb file.
#[derive(Debug, Clone, PartialEq)]
pub enum VerbItem {
    /// A verb entity, or a geometry entity executed once in immediate mode.
    Statement(Statement),
    /// `BEGIN_TEST n ; ... END_TEST ;`
    Test(TestLoop),
}

/// `BEGIN_TEST frames ; [prefix] body END_TEST ;`
#[derive(Debug, Clone, PartialEq)]
pub struct TestLoop {
    /// Where `BEGIN_TEST` is.
    pub at: Position,
    /// The number of frames.
    pub frames: i64,
    /// The leading `DEFINE_LIGHT` and `DEFINE_VIEW_SPECIFICATION` entities,
    /// re-executed every frame.
    pub prefix: Vec<Statement>,
    /// The geometry entities and `INVOKE_AT_FRAME` lists run every frame.
    pub body: Vec<Statement>,
}

/// A geometry file: structure definitions only.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GeometryFile {
    /// The `BEGIN_STRUCTURE` blocks in order (an id may occur twice: the
    /// second block appends).
    pub structures: Vec<Structure>,
}

/// `BEGIN_STRUCTURE id ; ... END_STRUCTURE ;`
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// Where `BEGIN_STRUCTURE` is.
    pub at: Position,
    /// The structure's number.
    pub id: i64,
    /// The geometry entities in order.
    pub body: Vec<Statement>,
}

/// How a matrix entity composes its operand X into its target T.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Composition {
    /// `PRECONCAT`: T := T X (X acts on points first).
    Preconcat,
    /// `POSTCONCAT`: T := X T (X acts last).
    Postconcat,
    /// `REPLACE`: T := X.
    Replace,
}

/// A coordinate axis of `ROTATE3`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// `X_AXIS`
    X,
    /// `Y_AXIS`
    Y,
    /// `Z_AXIS`
    Z,
}

/// `INTERIOR_STYLE` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InteriorStyle {
    /// `HOLLOW`
    Hollow,
    /// `SOLID`
    Solid,
    /// `PATTERN`
    Pattern,
    /// `EMPTY`
    Empty,
}

/// `TEXT_PREC` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextPrecision {
    /// `STRING`
    String,
    /// `CHAR`
    Char,
    /// `STROKE`
    Stroke,
}

/// Parallel or perspective projection.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// `PARALLEL`
    Parallel,
    /// `PERSPECTIVE`
    Perspective,
}

/// The traversal matrix `GET_MATRIX3` reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TraversalMatrix {
    /// `VIEW_MAPPING`
    ViewMapping,
    /// `VIEW_ORIENTATION`
    ViewOrientation,
    /// `GLOBAL_MODELLING`
    GlobalModelling,
    /// `LOCAL_MODELLING`
    LocalModelling,
    /// `COMPOSITE_MODELLING`
    CompositeModelling,
}

/// How `MATCH_VIEW_AREA` corrects a view window to the view area's aspect.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AspectMatch {
    /// `ADJUST_X`
    AdjustX,
    /// `ADJUST_Y`
    AdjustY,
    /// `GROW`
    Grow,
    /// `SHRINK`
    Shrink,
}

/// The `MATCH_VIEW_AREA { xmin xmax ymin ymax mode }` group of `VIEW_MAPPING3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatchViewArea {
    /// The view area, in whole-window units: xmin, xmax, ymin, ymax.
    pub area: [f64; 4],
    /// How the window is corrected.
    pub mode: AspectMatch,
}

/// Rational or non-rational B-spline control points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rationality {
    /// `RATIONAL`: four numbers (x y z w) a point.
    Rational,
    /// `NON_RATIONAL`: three numbers a point.
    NonRational,
}

/// `EXECUTE` or `CALL` semantics of an `INVOKE_AT_FRAME` entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InvokeStyle {
    /// `EXECUTE`: like `EXECUTE_STRUCTURE`.
    Execute,
    /// `CALL`: like `CALL_STRUCTURE`.
    Call,
}

/// The last frame of an `INVOKE_AT_FRAME` entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LastFrame {
    /// No `TO`: the first frame only.
    Same,
    /// `TO n`
    Frame(i64),
    /// `TO END`: the test's last frame.
    End,
}

/// One `INVOKE_AT_FRAME` entry: `structure style first [TO last | TO END]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Invocation {
    /// The structure invoked.
    pub structure: i64,
    /// Execute or call.
    pub style: InvokeStyle,
    /// The first frame.
    pub first: i64,
    /// The last frame.
    pub last: LastFrame,
}

/// The optional data groups of `POLYGON3`, `TRIANGLE3`, `QUAD_MESH3` and
/// `INDEX_POLYGONS3` (and, without normals and facet data, `LINE3`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VertexData {
    /// `VERTEX_COLORS { r g b ... }`, one per vertex.
    pub vertex_colours: Option<Vec<Colour>>,
    /// `VERTEX_COLOR_INDICES { i ... }`, one per vertex.
    pub vertex_colour_indices: Option<Vec<i64>>,
    /// `VERTEX_NORMALS { x y z ... }`, one per vertex.
    pub vertex_normals: Option<Vec<Point3>>,
    /// `FACET_COLORS { r g b ... }`, one per facet.
    pub facet_colours: Option<Vec<Colour>>,
    /// `FACET_COLOR_INDICES { i ... }`, one per facet.
    pub facet_colour_indices: Option<Vec<i64>>,
    /// `FACET_NORMALS { x y z ... }`, one per facet.
    pub facet_normals: Option<Vec<Point3>>,
    /// `EDGE_VISIBILITY { { f ... } ... }` (`INDEX_POLYGONS3` only): per
    /// facet, one 0/1 flag per edge.
    pub edge_visibility: Option<Vec<Vec<i64>>>,
}

/// The optional data groups of `FILL_AREA_SET3`: vertex data per contour,
/// facet data once.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ContourData {
    /// `VERTEX_COLORS { { r g b ... } ... }`, per contour.
    pub vertex_colours: Option<Vec<Vec<Colour>>>,
    /// `VERTEX_COLOR_INDICES { { i ... } ... }`, per contour.
    pub vertex_colour_indices: Option<Vec<Vec<i64>>>,
    /// `VERTEX_NORMALS { { x y z ... } ... }`, per contour.
    pub vertex_normals: Option<Vec<Vec<Point3>>>,
    /// `FACET_COLORS { r g b }`
    pub facet_colour: Option<Colour>,
    /// `FACET_COLOR_INDICES { i }`
    pub facet_colour_index: Option<i64>,
    /// `FACET_NORMALS { x y z }`
    pub facet_normal: Option<Point3>,
    /// `EDGE_VISIBILITY { { f ... } ... }`, per contour one flag per edge.
    pub edge_visibility: Option<Vec<Vec<i64>>>,
}

/// `LINE3 x y z ... [VERTEX_COLORS {...}] [VERTEX_COLOR_INDICES {...}] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct Line3 {
    /// The vertices.
    pub points: Vec<Point3>,
    /// Vertex colours or colour indices (the other groups stay `None`).
    pub data: VertexData,
}

/// `POLYGON3`, `TRIANGLE3`: vertices and optional data.
#[derive(Debug, Clone, PartialEq)]
pub struct Facets3 {
    /// The vertices.
    pub points: Vec<Point3>,
    /// The optional data groups.
    pub data: VertexData,
}

/// `FILL_AREA_SET3 { x y z ... } ... [data] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct FillAreaSet3 {
    /// The contours.
    pub contours: Vec<Vec<Point3>>,
    /// The optional data groups.
    pub data: ContourData,
}

/// `QUAD_MESH3 rows cols x y z ... [data] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct QuadMesh3 {
    /// Rows of vertices.
    pub rows: i64,
    /// Vertices per row.
    pub columns: i64,
    /// `rows * columns` vertices, row by row.
    pub points: Vec<Point3>,
    /// The optional data groups.
    pub data: VertexData,
}

/// `INDEX_POLYGONS3 x y z ... FACET_CONNECTIVITY { { v ... } ... } [data] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct IndexPolygons3 {
    /// The vertices.
    pub points: Vec<Point3>,
    /// Per facet, 0-based vertex indices.
    pub facets: Vec<Vec<i64>>,
    /// The optional data groups (edge visibility included).
    pub data: VertexData,
}

/// `GEN_SPHERE3 nlong nlat [EXACT] [CENTER {x y z}] [RADIUS {r}] [SCALE_FACTORS {sx sy sz}] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct GenSphere3 {
    /// Meridians.
    pub longitudes: i64,
    /// Latitude rings between the poles.
    pub latitudes: i64,
    /// `EXACT` was given.
    pub exact: bool,
    /// `CENTER`
    pub centre: Option<Point3>,
    /// `RADIUS`
    pub radius: Option<f64>,
    /// `SCALE_FACTORS`
    pub scale_factors: Option<Point3>,
}

/// `GEN_CIRCLE n [EXACT] [CENTER {x y}] [RADIUS {r}] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct GenCircle {
    /// Vertices.
    pub vertices: i64,
    /// `EXACT` was given.
    pub exact: bool,
    /// `CENTER`
    pub centre: Option<Point2>,
    /// `RADIUS`
    pub radius: Option<f64>,
}

/// `GEN_CIRCLE3 n [EXACT] [CENTER {x y z}] [RADIUS {r}] [NORMAL {x y z}] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct GenCircle3 {
    /// Vertices.
    pub vertices: i64,
    /// `EXACT` was given.
    pub exact: bool,
    /// `CENTER`
    pub centre: Option<Point3>,
    /// `RADIUS`
    pub radius: Option<f64>,
    /// `NORMAL`
    pub normal: Option<Point3>,
}

/// `TEXT x y "s" ;`
#[derive(Debug, Clone, PartialEq)]
pub struct Text {
    /// The text position.
    pub position: Point2,
    /// The string.
    pub text: String,
}

/// `TEXT3 x y z "s" [TEXT_DIRECTION { bx by bz ux uy uz }] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct Text3 {
    /// The text position.
    pub position: Point3,
    /// The string.
    pub text: String,
    /// `TEXT_DIRECTION`: the baseline and up direction vectors.
    pub direction: Option<[Point3; 2]>,
}

/// `ANNOTATION_TEXT3 x y z dx dy dz "s" ;`
#[derive(Debug, Clone, PartialEq)]
pub struct AnnotationText3 {
    /// The reference point in modelling coordinates.
    pub reference: Point3,
    /// The annotation offset in NPC.
    pub offset: Point3,
    /// The string.
    pub text: String,
}

/// The pixel function of `PIXEL_MAP3`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelFunction {
    /// `ADD`
    Add,
    /// `AND`
    And,
    /// `CLEAR`
    Clear,
    /// `INVERT`
    Invert,
    /// `NAND`
    Nand,
    /// `NOOP`
    Noop,
    /// `NOR`
    Nor,
    /// `OR`
    Or,
    /// `REPLACE` (the default)
    Replace,
    /// `SET`
    Set,
    /// `SUBTRACT_DEST`
    SubtractDest,
    /// `SUBTRACT_SOURCE`
    SubtractSource,
    /// `XOR`
    Xor,
}

/// How `PIXEL_MAP3` values are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelData {
    /// `PIXEL_VALUES`: r g b a pixel.
    PixelValues,
    /// `INTENSITY_VALUES`: one value a pixel.
    IntensityValues,
    /// `PIXEL_VALUE_SEGMENTS`: run-length coded r g b values.
    PixelValueSegments,
    /// `INTENSITY_VALUE_SEGMENTS`: run-length coded intensities.
    IntensityValueSegments,
}

/// `PIXEL_MAP3 x y z cols rows [pf] type { i ... } [PSEUDO_COLOR { r g b ... }] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct PixelMap3 {
    /// The upper left corner.
    pub corner: Point3,
    /// Pixels a row.
    pub columns: i64,
    /// Rows.
    pub rows: i64,
    /// The pixel function (`REPLACE` when not given).
    pub function: PixelFunction,
    /// How the values are coded.
    pub data: PixelData,
    /// The values.
    pub values: Vec<i64>,
    /// `PSEUDO_COLOR`: the palette the first value of a pixel indexes.
    pub palette: Option<Vec<Colour>>,
}

/// `TRIMCURVE { RATIONAL|NON_RATIONAL order r ... [KNOTS { r ... }] }`
#[derive(Debug, Clone, PartialEq)]
pub struct TrimCurve {
    /// Rational or not.
    pub rationality: Rationality,
    /// The curve order.
    pub order: i64,
    /// The (u, v[, w]) control point numbers, flat.
    pub control: Vec<f64>,
    /// `KNOTS`
    pub knots: Option<Vec<f64>>,
}

/// `NON_UNIFORM_BSPLINE_SURFACE RATIONAL|NON_RATIONAL uorder vorder nu nv r ... [UKNOTS {}] [VKNOTS {}] [TRIMLOOP {...}] ... ;`
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsSurface {
    /// Rational or not.
    pub rationality: Rationality,
    /// Order in u.
    pub u_order: i64,
    /// Order in v.
    pub v_order: i64,
    /// Control points in u.
    pub u_count: i64,
    /// Control points in v.
    pub v_count: i64,
    /// The control point numbers, flat (4 a point when rational, else 3).
    pub control: Vec<f64>,
    /// `UKNOTS`
    pub u_knots: Option<Vec<f64>>,
    /// `VKNOTS`
    pub v_knots: Option<Vec<f64>>,
    /// `TRIMLOOP` groups, each a list of trim curves.
    pub trim_loops: Vec<Vec<TrimCurve>>,
}

/// `NON_UNIFORM_BSPLINE_CURVE RATIONAL|NON_RATIONAL order r ... [KNOTS { r ... }] ;`
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsCurve {
    /// Rational or not.
    pub rationality: Rationality,
    /// The order.
    pub order: i64,
    /// The control point numbers, flat (4 a point when rational, else 3).
    pub control: Vec<f64>,
    /// `KNOTS`
    pub knots: Option<Vec<f64>>,
}

/// `SURFACE_PROPERTIES` / `BACKFACE_PROPERTIES ka kd ks sr sg sb exp tr ;`
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceProperties {
    /// Ambient coefficient.
    pub ambient: f64,
    /// Diffuse coefficient.
    pub diffuse: f64,
    /// Specular coefficient.
    pub specular: f64,
    /// Specular colour.
    pub specular_colour: Colour,
    /// Specular exponent.
    pub exponent: f64,
    /// Transparency (really opacity: 1 opaque).
    pub transparency: f64,
}

/// A matrix-table entity composing an operand into one entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatrixOperation<T> {
    /// The target entry (0-255).
    pub matrix: i64,
    /// The operand's arguments.
    pub operand: T,
    /// How the operand is composed into the entry.
    pub composition: Composition,
}

/// `ROTATE3 m angle axis op`'s operand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisRotation {
    /// Degrees, right-handed.
    pub degrees: f64,
    /// The axis.
    pub axis: Axis,
}

/// `CONCAT_MATRIX3 a b op ;`: T[b] composed with T[a].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConcatMatrix3 {
    /// The operand entry (first id).
    pub operand: i64,
    /// The target entry (second id).
    pub target: i64,
    /// The composition.
    pub composition: Composition,
}

/// `VIEW_ORIENTATION3 m vrp vpn vup ;`
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewOrientation3 {
    /// The matrix entry replaced.
    pub matrix: i64,
    /// View reference point.
    pub view_reference_point: Point3,
    /// View plane normal.
    pub view_plane_normal: Point3,
    /// View up vector.
    pub view_up: Point3,
}

/// `VIEW_MAPPING3 m umin umax vmin vmax PARALLEL|PERSPECTIVE prp front back [MATCH_VIEW_AREA {...}] ;`
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewMapping3 {
    /// The matrix entry replaced.
    pub matrix: i64,
    /// The view window: umin, umax, vmin, vmax.
    pub window: [f64; 4],
    /// The projection type.
    pub projection: Projection,
    /// The projection reference point.
    pub projection_reference_point: Point3,
    /// Front clipping plane distance.
    pub front: f64,
    /// Back clipping plane distance.
    pub back: f64,
    /// `MATCH_VIEW_AREA`
    pub match_view_area: Option<MatchViewArea>,
}

/// `DEFINE_VIEW_SPECIFICATION v mo mm XY_CLIP|NO_XY_CLIP FRONT_CLIP|NO_FRONT_CLIP BACK_CLIP|NO_BACK_CLIP xmin xmax ymin ymax ;`
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefineViewSpecification {
    /// The view index.
    pub view: i64,
    /// The matrix entry holding the orientation.
    pub orientation_matrix: i64,
    /// The matrix entry holding the mapping.
    pub mapping_matrix: i64,
    /// `XY_CLIP`
    pub xy_clip: bool,
    /// `FRONT_CLIP`
    pub front_clip: bool,
    /// `BACK_CLIP`
    pub back_clip: bool,
    /// The view area, whole-window units: xmin, xmax, ymin, ymax.
    pub area: [f64; 4],
}

/// `DEFAULT_VIEW_SPECIFICATION v r PARALLEL|PERSPECTIVE ;`
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultViewSpecification {
    /// The view index.
    pub view: i64,
    /// The half size of the window.
    pub radius: f64,
    /// The projection type.
    pub projection: Projection,
}

/// The light source type of `DEFINE_LIGHT`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightType {
    /// `AMBIENT_LIGHT` (also when no type is given).
    Ambient,
    /// `DIRECTIONAL_LIGHT { dx dy dz }`
    Directional {
        /// Direction of travel.
        direction: Point3,
    },
    /// `POSITIONAL_LIGHT { x y z c1 c2 }`
    Positional {
        /// Position.
        position: Point3,
        /// Attenuation coefficients.
        attenuation: [f64; 2],
    },
    /// `SPOT_LIGHT { x y z dx dy dz conc spread c1 c2 }`
    Spot {
        /// Position.
        position: Point3,
        /// Direction of travel.
        direction: Point3,
        /// Concentration exponent.
        concentration: f64,
        /// Spread angle in degrees.
        spread_degrees: f64,
        /// Attenuation coefficients.
        attenuation: [f64; 2],
    },
}

/// `DEFINE_LIGHT n r g b [type] [LD_TRANSFORM { m }] ;`
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefineLight {
    /// The light index.
    pub light: i64,
    /// The light colour.
    pub colour: Colour,
    /// The light type.
    pub light_type: LightType,
    /// `LD_TRANSFORM { m }`: the matrix entry transforming position and direction.
    pub transform: Option<i64>,
}

/// The reference planes, scale factors and colour of an enabled depth cue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthCue {
    /// The front reference plane (NPC z).
    pub front_plane: f64,
    /// The back reference plane (NPC z).
    pub back_plane: f64,
    /// Scale factor at the front plane.
    pub front_scale: f64,
    /// Scale factor at the back plane.
    pub back_scale: f64,
    /// Blend colour.
    pub colour: Colour,
}

/// `DEFINE_DEPTHCUE n DISABLE ;` or `DEFINE_DEPTHCUE n ENABLE { front back fscale bscale r g b } ;`
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefineDepthCue {
    /// The depth cue index.
    pub index: i64,
    /// `None` for `DISABLE`.
    pub enabled: Option<DepthCue>,
}

/// One `i r g b` entry of `DEFINE_COLOR`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColourDefinition {
    /// The BIF colour index.
    pub index: i64,
    /// The colour.
    pub colour: Colour,
}

/// `LIGHT_STATE ACTIVATE_LIST { i ... } DEACTIVATE_LIST { i ... } ;`
#[derive(Debug, Clone, PartialEq)]
pub struct LightState {
    /// Lights switched on.
    pub activate: Vec<i64>,
    /// Lights switched off.
    pub deactivate: Vec<i64>,
}

/// The colour model of `CONFIGURATION`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColourModel {
    /// `RGB`
    Rgb,
    /// `CIE`
    Cie,
    /// `HSV`
    Hsv,
    /// `HLS`
    Hls,
}

/// `CONFIGURATION [model] [DOUBLE_BUFFER|SINGLE_BUFFER] [TRUE_COLOR|PSEUDO_COLOR] [WINDOW_SIZE w h] ;`
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Configuration {
    /// The colour model, if given.
    pub colour_model: Option<ColourModel>,
    /// `Some(true)` for `DOUBLE_BUFFER`, `Some(false)` for `SINGLE_BUFFER`.
    pub double_buffer: Option<bool>,
    /// `Some(true)` for `TRUE_COLOR`, `Some(false)` for `PSEUDO_COLOR`.
    pub true_colour: Option<bool>,
    /// `WINDOW_SIZE w h`
    pub window_size: Option<[i64; 2]>,
}

/// Every BIF entity the reader supports, with its arguments. The variant
/// names follow the BIF keywords (`LINE_COLOR` is [`Entity::LineColour`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Entity {
    // Structures.
    /// `EXECUTE_STRUCTURE i ;`
    ExecuteStructure(i64),
    /// `CALL_STRUCTURE i ;`
    CallStructure(i64),
    /// `LABEL i ;` (parsed and ignored by the reference).
    Label(i64),

    // Output primitives.
    /// `MARKER x y ... ;`
    Marker(Vec<Point2>),
    /// `MARKER3 x y z ... ;`
    Marker3(Vec<Point3>),
    /// `LINE x y ... ;`
    Line(Vec<Point2>),
    /// `LINE3 ...`
    Line3(Line3),
    /// `POLYGON x y ... ;`
    Polygon(Vec<Point2>),
    /// `POLYGON3 ...`
    Polygon3(Facets3),
    /// `FILL_AREA_SET { x y ... } ... ;`
    FillAreaSet(Vec<Vec<Point2>>),
    /// `FILL_AREA_SET3 ...`
    FillAreaSet3(FillAreaSet3),
    /// `TRIANGLE3 ...`
    Triangle3(Facets3),
    /// `QUAD_MESH3 ...`
    QuadMesh3(QuadMesh3),
    /// `INDEX_POLYGONS3 ...`
    IndexPolygons3(IndexPolygons3),
    /// `GEN_SPHERE3 ...`
    GenSphere3(GenSphere3),
    /// `GEN_CIRCLE ...`
    GenCircle(GenCircle),
    /// `GEN_CIRCLE3 ...`
    GenCircle3(GenCircle3),
    /// `TEXT x y "s" ;`
    Text(Text),
    /// `TEXT3 ...`
    Text3(Text3),
    /// `ANNOTATION_TEXT3 ...`
    AnnotationText3(AnnotationText3),
    /// `PIXEL_MAP3 ...`
    PixelMap3(PixelMap3),
    /// `NON_UNIFORM_BSPLINE_SURFACE ...`
    NonUniformBsplineSurface(NurbsSurface),
    /// `NON_UNIFORM_BSPLINE_CURVE ...`
    NonUniformBsplineCurve(NurbsCurve),

    // Primitive attributes.
    /// `MARKER_TYPE i ;`
    MarkerType(i64),
    /// `MARKER_SIZE r ;`
    MarkerSize(f64),
    /// `MARKER_COLOR r g b ;`
    MarkerColour(Colour),
    /// `MARKER_COLOR_INDEX i ;`
    MarkerColourIndex(i64),
    /// `LINE_TYPE i ;`
    LineType(i64),
    /// `LINE_WIDTH r ;`
    LineWidth(f64),
    /// `LINE_COLOR r g b ;`
    LineColour(Colour),
    /// `LINE_COLOR_INDEX i ;`
    LineColourIndex(i64),
    /// `LINE_SHADING i ;`
    LineShading(i64),
    /// `INTERIOR_STYLE style ;`
    InteriorStyle(InteriorStyle),
    /// `INTERIOR_PATTERN_INDEX i ;`
    InteriorPatternIndex(i64),
    /// `INTERIOR_COLOR r g b ;`
    InteriorColour(Colour),
    /// `INTERIOR_COLOR_INDEX i ;`
    InteriorColourIndex(i64),
    /// `BACKFACE_INTERIOR_COLOR r g b ;`
    BackfaceInteriorColour(Colour),
    /// `BACKFACE_INTERIOR_COLOR_INDEX i ;`
    BackfaceInteriorColourIndex(i64),
    /// `INTERIOR_SHADING i ;`
    InteriorShading(i64),
    /// `INTERIOR_LIGHTING i ;`
    InteriorLighting(i64),
    /// `SURFACE_PROPERTIES ka kd ks sr sg sb exp tr ;`
    SurfaceProperties(SurfaceProperties),
    /// `BACKFACE_PROPERTIES ka kd ks sr sg sb exp tr ;`
    BackfaceProperties(SurfaceProperties),
    /// `BACKFACE_PROCESSING identify cull ;`
    BackfaceProcessing {
        /// Face distinguishing: 0 off, 1 on.
        identify: i64,
        /// Culling: 0 none, 1 back faces, 2 front faces.
        cull: i64,
    },
    /// `EDGE_FLAG ENABLE|DISABLE ;`
    EdgeFlag(bool),
    /// `EDGE_TYPE i ;`
    EdgeType(i64),
    /// `EDGE_WIDTH r ;`
    EdgeWidth(f64),
    /// `EDGE_COLOR r g b ;`
    EdgeColour(Colour),
    /// `EDGE_COLOR_INDEX i ;`
    EdgeColourIndex(i64),
    /// `TEXT_FONT i ;`
    TextFont(i64),
    /// `TEXT_PREC STRING|CHAR|STROKE ;`
    TextPrecision(TextPrecision),
    /// `TEXT_COLOR r g b ;`
    TextColour(Colour),
    /// `TEXT_COLOR_INDEX i ;`
    TextColourIndex(i64),
    /// `TEXT_PATH i ;` (1 right, 2 left, 3 up, 4 down)
    TextPath(i64),
    /// `TEXT_ALIGN h v ;`
    TextAlign {
        /// Horizontal alignment.
        horizontal: i64,
        /// Vertical alignment.
        vertical: i64,
    },
    /// `CHAR_HEIGHT r ;`
    CharHeight(f64),
    /// `CHAR_EXP r ;`
    CharExpansion(f64),
    /// `CHAR_SPACE r ;`
    CharSpacing(f64),
    /// `CHAR_UP_VECTOR x y ;`
    CharUpVector(Point2),
    /// `ANNO_TEXT_CHAR_HEIGHT r ;`
    AnnotationCharHeight(f64),
    /// `ANNO_TEXT_CHAR_UP_VECTOR x y ;`
    AnnotationCharUpVector(Point2),
    /// `ANNO_TEXT_STYLE i ;`
    AnnotationStyle(i64),
    /// `HLHS_REMOVAL HLHS_ENABLE|HLHS_DISABLE ;`
    HlhsRemoval(bool),
    /// `DEPTHCUE_INDEX i ;`
    DepthCueIndex(i64),
    /// `LIGHT_STATE ...`
    LightState(LightState),
    /// `CURVE_APPROXIMATION_CRITERIA i r ;`
    CurveApproximationCriteria(i64, f64),
    /// `TRIMCURVE_APPROXIMATION_CRITERIA i r ;`
    TrimCurveApproximationCriteria(i64, f64),
    /// `SURFACE_APPROXIMATION_CRITERIA i r r ;`
    SurfaceApproximationCriteria(i64, [f64; 2]),

    // Matrix entities.
    /// `IDENTITY3 m ;`
    Identity3(i64),
    /// `TRANSLATE3 m tx ty tz op ;`
    Translate3(MatrixOperation<Point3>),
    /// `SCALE3 m sx sy sz op ;`
    Scale3(MatrixOperation<Point3>),
    /// `ROTATE3 m angle axis op ;`
    Rotate3(MatrixOperation<AxisRotation>),
    /// `ROTATE_XYZ3 m ax ay az op ;` (degrees)
    RotateXyz3(MatrixOperation<Point3>),
    /// `MATRIX3 m {row} {row} {row} {row} op ;`
    Matrix3(MatrixOperation<Matrix4>),
    /// `CONCAT_MATRIX3 a b op ;`
    ConcatMatrix3(ConcatMatrix3),
    /// `INVERT_MATRIX3 m ;`
    InvertMatrix3(i64),
    /// `GET_MATRIX3 m which op ;`
    GetMatrix3(MatrixOperation<TraversalMatrix>),
    /// `PUSH_MATRIX3 ;`
    PushMatrix3,
    /// `POP_MATRIX3 ;`
    PopMatrix3,
    /// `APPLY_TO_GLOBAL3 m ;`
    ApplyToGlobal3(i64),
    /// `APPLY_TO_LOCAL3 m op ;`
    ApplyToLocal3 {
        /// The matrix entry.
        matrix: i64,
        /// The composition into the local transform.
        composition: Composition,
    },
    /// `GLOBAL_TRANSFORMATION3 {row} {row} {row} {row} ;`
    GlobalTransformation3(Matrix4),
    /// `LOCAL_TRANSFORMATION3 {row} {row} {row} {row} op ;`
    LocalTransformation3 {
        /// The matrix.
        matrix: Matrix4,
        /// The composition into the local transform.
        composition: Composition,
    },

    // Views.
    /// `VIEW_ORIENTATION3 ...`
    ViewOrientation3(ViewOrientation3),
    /// `VIEW_MAPPING3 ...`
    ViewMapping3(ViewMapping3),
    /// `DEFINE_VIEW_SPECIFICATION ...`
    DefineViewSpecification(DefineViewSpecification),
    /// `DEFAULT_VIEW_SPECIFICATION ...`
    DefaultViewSpecification(DefaultViewSpecification),
    /// `ACTIVE_VIEW v ;`
    ActiveView(i64),

    // Lights, depth cue, colours.
    /// `DEFINE_LIGHT ...`
    DefineLight(DefineLight),
    /// `DEFINE_DEPTHCUE ...`
    DefineDepthCue(DefineDepthCue),
    /// `DEFINE_COLOR i r g b [i r g b ...] ;`
    DefineColour(Vec<ColourDefinition>),
    /// `BACKGROUND_COLOR r g b ;`
    BackgroundColour(Colour),
    /// `BACKGROUND_COLOR_INDEX i ;`
    BackgroundColourIndex(i64),

    // Verb and test-loop entities.
    /// `CONFIGURATION ...`
    Configuration(Configuration),
    /// `READ_GEOMETRY_FILE "f" ... ;` (names as written)
    ReadGeometryFile(Vec<String>),
    /// `CLEAR_GEOMETRY ;`
    ClearGeometry,
    /// `SPECIFY_REPORT_FILE "s" ;`
    SpecifyReportFile(String),
    /// `PAUSE ;`
    Pause,
    /// `SLEEP i ;` (seconds)
    Sleep(i64),
    /// `INVOKE_AT_FRAME [entry ...] ;`
    InvokeAtFrame(Vec<Invocation>),
}

/// Where an entity may stand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EntityClass {
    /// Primitives, attributes, matrix and view entities, structure
    /// references: in structures, test loops and (immediate) verb files.
    Geometry,
    /// Verb entities: only at the top level of a verb file (and
    /// `DEFINE_LIGHT`/`DEFINE_VIEW_SPECIFICATION` in a test loop's prefix).
    Verb,
    /// `INVOKE_AT_FRAME`: only in a test loop.
    TestLoop,
}

impl Entity {
    /// The entity's BIF keyword, upper case with underscores.
    pub fn keyword(&self) -> &'static str {
        match self {
            Entity::ExecuteStructure(_) => "EXECUTE_STRUCTURE",
            Entity::CallStructure(_) => "CALL_STRUCTURE",
            Entity::Label(_) => "LABEL",
            Entity::Marker(_) => "MARKER",
            Entity::Marker3(_) => "MARKER3",
            Entity::Line(_) => "LINE",
            Entity::Line3(_) => "LINE3",
            Entity::Polygon(_) => "POLYGON",
            Entity::Polygon3(_) => "POLYGON3",
            Entity::FillAreaSet(_) => "FILL_AREA_SET",
            Entity::FillAreaSet3(_) => "FILL_AREA_SET3",
            Entity::Triangle3(_) => "TRIANGLE3",
            Entity::QuadMesh3(_) => "QUAD_MESH3",
            Entity::IndexPolygons3(_) => "INDEX_POLYGONS3",
            Entity::GenSphere3(_) => "GEN_SPHERE3",
            Entity::GenCircle(_) => "GEN_CIRCLE",
            Entity::GenCircle3(_) => "GEN_CIRCLE3",
            Entity::Text(_) => "TEXT",
            Entity::Text3(_) => "TEXT3",
            Entity::AnnotationText3(_) => "ANNOTATION_TEXT3",
            Entity::PixelMap3(_) => "PIXEL_MAP3",
            Entity::NonUniformBsplineSurface(_) => "NON_UNIFORM_BSPLINE_SURFACE",
            Entity::NonUniformBsplineCurve(_) => "NON_UNIFORM_BSPLINE_CURVE",
            Entity::MarkerType(_) => "MARKER_TYPE",
            Entity::MarkerSize(_) => "MARKER_SIZE",
            Entity::MarkerColour(_) => "MARKER_COLOR",
            Entity::MarkerColourIndex(_) => "MARKER_COLOR_INDEX",
            Entity::LineType(_) => "LINE_TYPE",
            Entity::LineWidth(_) => "LINE_WIDTH",
            Entity::LineColour(_) => "LINE_COLOR",
            Entity::LineColourIndex(_) => "LINE_COLOR_INDEX",
            Entity::LineShading(_) => "LINE_SHADING",
            Entity::InteriorStyle(_) => "INTERIOR_STYLE",
            Entity::InteriorPatternIndex(_) => "INTERIOR_PATTERN_INDEX",
            Entity::InteriorColour(_) => "INTERIOR_COLOR",
            Entity::InteriorColourIndex(_) => "INTERIOR_COLOR_INDEX",
            Entity::BackfaceInteriorColour(_) => "BACKFACE_INTERIOR_COLOR",
            Entity::BackfaceInteriorColourIndex(_) => "BACKFACE_INTERIOR_COLOR_INDEX",
            Entity::InteriorShading(_) => "INTERIOR_SHADING",
            Entity::InteriorLighting(_) => "INTERIOR_LIGHTING",
            Entity::SurfaceProperties(_) => "SURFACE_PROPERTIES",
            Entity::BackfaceProperties(_) => "BACKFACE_PROPERTIES",
            Entity::BackfaceProcessing { .. } => "BACKFACE_PROCESSING",
            Entity::EdgeFlag(_) => "EDGE_FLAG",
            Entity::EdgeType(_) => "EDGE_TYPE",
            Entity::EdgeWidth(_) => "EDGE_WIDTH",
            Entity::EdgeColour(_) => "EDGE_COLOR",
            Entity::EdgeColourIndex(_) => "EDGE_COLOR_INDEX",
            Entity::TextFont(_) => "TEXT_FONT",
            Entity::TextPrecision(_) => "TEXT_PREC",
            Entity::TextColour(_) => "TEXT_COLOR",
            Entity::TextColourIndex(_) => "TEXT_COLOR_INDEX",
            Entity::TextPath(_) => "TEXT_PATH",
            Entity::TextAlign { .. } => "TEXT_ALIGN",
            Entity::CharHeight(_) => "CHAR_HEIGHT",
            Entity::CharExpansion(_) => "CHAR_EXP",
            Entity::CharSpacing(_) => "CHAR_SPACE",
            Entity::CharUpVector(_) => "CHAR_UP_VECTOR",
            Entity::AnnotationCharHeight(_) => "ANNO_TEXT_CHAR_HEIGHT",
            Entity::AnnotationCharUpVector(_) => "ANNO_TEXT_CHAR_UP_VECTOR",
            Entity::AnnotationStyle(_) => "ANNO_TEXT_STYLE",
            Entity::HlhsRemoval(_) => "HLHS_REMOVAL",
            Entity::DepthCueIndex(_) => "DEPTHCUE_INDEX",
            Entity::LightState(_) => "LIGHT_STATE",
            Entity::CurveApproximationCriteria(..) => "CURVE_APPROXIMATION_CRITERIA",
            Entity::TrimCurveApproximationCriteria(..) => "TRIMCURVE_APPROXIMATION_CRITERIA",
            Entity::SurfaceApproximationCriteria(..) => "SURFACE_APPROXIMATION_CRITERIA",
            Entity::Identity3(_) => "IDENTITY3",
            Entity::Translate3(_) => "TRANSLATE3",
            Entity::Scale3(_) => "SCALE3",
            Entity::Rotate3(_) => "ROTATE3",
            Entity::RotateXyz3(_) => "ROTATE_XYZ3",
            Entity::Matrix3(_) => "MATRIX3",
            Entity::ConcatMatrix3(_) => "CONCAT_MATRIX3",
            Entity::InvertMatrix3(_) => "INVERT_MATRIX3",
            Entity::GetMatrix3(_) => "GET_MATRIX3",
            Entity::PushMatrix3 => "PUSH_MATRIX3",
            Entity::PopMatrix3 => "POP_MATRIX3",
            Entity::ApplyToGlobal3(_) => "APPLY_TO_GLOBAL3",
            Entity::ApplyToLocal3 { .. } => "APPLY_TO_LOCAL3",
            Entity::GlobalTransformation3(_) => "GLOBAL_TRANSFORMATION3",
            Entity::LocalTransformation3 { .. } => "LOCAL_TRANSFORMATION3",
            Entity::ViewOrientation3(_) => "VIEW_ORIENTATION3",
            Entity::ViewMapping3(_) => "VIEW_MAPPING3",
            Entity::DefineViewSpecification(_) => "DEFINE_VIEW_SPECIFICATION",
            Entity::DefaultViewSpecification(_) => "DEFAULT_VIEW_SPECIFICATION",
            Entity::ActiveView(_) => "ACTIVE_VIEW",
            Entity::DefineLight(_) => "DEFINE_LIGHT",
            Entity::DefineDepthCue(_) => "DEFINE_DEPTHCUE",
            Entity::DefineColour(_) => "DEFINE_COLOR",
            Entity::BackgroundColour(_) => "BACKGROUND_COLOR",
            Entity::BackgroundColourIndex(_) => "BACKGROUND_COLOR_INDEX",
            Entity::Configuration(_) => "CONFIGURATION",
            Entity::ReadGeometryFile(_) => "READ_GEOMETRY_FILE",
            Entity::ClearGeometry => "CLEAR_GEOMETRY",
            Entity::SpecifyReportFile(_) => "SPECIFY_REPORT_FILE",
            Entity::Pause => "PAUSE",
            Entity::Sleep(_) => "SLEEP",
            Entity::InvokeAtFrame(_) => "INVOKE_AT_FRAME",
        }
    }

    /// Where the entity may stand.
    pub fn class(&self) -> EntityClass {
        match self {
            Entity::DefineViewSpecification(_)
            | Entity::DefaultViewSpecification(_)
            | Entity::DefineLight(_)
            | Entity::DefineDepthCue(_)
            | Entity::DefineColour(_)
            | Entity::BackgroundColour(_)
            | Entity::BackgroundColourIndex(_)
            | Entity::Configuration(_)
            | Entity::ReadGeometryFile(_)
            | Entity::ClearGeometry
            | Entity::SpecifyReportFile(_)
            | Entity::Pause
            | Entity::Sleep(_) => EntityClass::Verb,
            Entity::InvokeAtFrame(_) => EntityClass::TestLoop,
            _ => EntityClass::Geometry,
        }
    }
}
