//! The draw list: what traversal hands to the renderers.
//!
//! Each [`DrawItem`] is one visible output primitive with every attribute
//! resolved for the workstation it was traversed for (aspect source flags
//! applied, bundles looked up, colours bound through the colour table), its
//! composite modelling transform, its modelling clipping volume, and where
//! it came from. The list also carries the workstation's [`Viewing`]: the
//! view representations its items use and the workstation transformation,
//! so that tessellation needs nothing else. Renderers consume draw lists;
//! nothing else walks the structure store.
//!
//! # The trace format
//!
//! [`DrawList::to_trace`] gives the canonical text form used by conformance
//! traces: one line an item, in drawing order, each line ending in `\n`.
//! Every float is written with exactly 4 decimals (`-0.0000` is written
//! `0.0000`), fields are separated by one space and always appear, in this
//! order:
//!
//! ```text
//! polyline3 linetype=L width=W COMMON
//! polymarker3 type=T size=S COMMON
//! fill_area3 style=STYLE style_index=I EDGE COMMON
//! fill_area_set3 style=STYLE style_index=I EDGE boundaries=[N,...] COMMON
//! cell_array3 dimensions=CxR cells=[C,...] COMMON
//! annotation_text_relative3 offset=(X,Y,Z) style=A font=F precision=P height=H up=(X,Y) expansion=E spacing=S path=PATH alignment=(HORIZONTAL,VERTICAL) characters=N strokes=K COMMON
//! text3 font=F precision=P height=H up=(X,Y) expansion=E spacing=S path=PATH alignment=(HORIZONTAL,VERTICAL) characters=N strokes=K COMMON
//! ```
//!
//! - `width` and `size` are device pixels;
//! - `STYLE` is `hollow`, `solid`, `pattern`, `hatch` or `empty`;
//! - `EDGE` is `edge=off`, or `edge=on edgetype=E edgewidth=W
//!   edge_colour=C edge_rgb=(R,G,B)`;
//! - `boundaries` gives the number of vertices of each boundary of a fill
//!   area set, in order (`world` lists them all, one boundary after the
//!   other);
//! - `dimensions` is a cell array's columns and rows, `cells` its colour
//!   indices row by row, and its `colour` the first cell's; its `world` is
//!   the corners P, Q and R;
//! - text (`text3` and `text` alike) gives its bound text attributes, as
//!   set (`PATH`, `HORIZONTAL` and `VERTICAL` in lower case, NORMAL not
//!   resolved), its number of characters and of glyph strokes; its
//!   `world` is every stroke's vertices, one stroke after the other;
//! - annotation text gives its NPC offset and annotation style, then the
//!   fields of text with the annotation text's height (NPC), up vector,
//!   path and alignment; its `world` is the reference point;
//! - `COMMON` is `colour=C rgb=(R,G,B) view=V names={N,...} pick=P hlhsr=H
//!   highlight=on|off clip=CLIP path=S:E/S:E/... world=[(X,Y,Z)...]`.
//!
//! A colour `C` is the colour index, or `direct` for a colour given as RGB;
//! `rgb` is the colour it is drawn in, before highlighting. `names` lists the
//! name set ascending (`{}` when empty). `CLIP` is `none`, or the world
//! coordinate half-spaces the item is clipped to, `[(A,B,C,D)...]`, each
//! keeping the points with `A x + B y + C z + D >= 0`, with `(A, B, C)` a
//! unit vector. `path` is the pick path from the posted root, `structure:element`
//! pairs with elements counted from 1. `world` is the vertices in world
//! coordinates (the composite modelling transform applied, with the
//! homogeneous divide).
//!
//! After `world`, a line lists the PHIGS PLUS surface attributes that
//! differ from the traversal state list's initial values, each as ` name=value`
//! and in this order (so a picture that uses none of them traces as before):
//! `shading=flat|gouraud`, `equation=none|ambient|ambient_diffuse|ambient_diffuse_specular`,
//! `reflectance=(KA,KD,KS,(R,G,B),E)` (coefficients, specular colour, exponent),
//! the same three prefixed `back_` for the back face, `back_style=STYLE`,
//! `back_colour=C back_rgb=(R,G,B)`, `lights={I,...}` (the active light sources),
//! `culling=back_faces|front_faces`, `distinguishing=yes`, `depth_cue=I`.
//! Last, an item drawn in one colour throughout (a FIGURE node's transient
//! state, [`Surface::recolour`]) ends its line with ` recolour=(R,G,B)`.

use std::fmt::Write as _;
use std::sync::Arc;

use glam::{Mat4, Vec3};
use phigs_protocol::{
    CurveApproximation, HlhsrMode, InteriorStyle, LightSource, Limits3, PolylineShadingMethod,
    ViewRepresentation,
};

use super::plus::{FacetSet, SurfaceCriteria};
use super::state::{ClipVolume, NameSet};
use super::surface::Surface;
use crate::css::plus::{NurbsCurve, NurbsSurface};
use crate::css::Boundaries;
use crate::render::lighting::DepthCue;
use crate::render::text::{Annotation, TextAttributes};

/// The primitives of one workstation's picture, in drawing order (later
/// items are drawn over earlier ones), and the viewing they are drawn with.
///
/// Items share what many of them have in common through the list's tables:
/// the composite modelling transforms ([`DrawItem::transform`] indexes
/// `transforms`), the surface attributes ([`DrawItem::surface`] indexes
/// `surfaces`) and the `execute_structure` chains of their pick paths
/// ([`DrawItem::executed_by`] indexes `executions`). An index beyond its
/// table reads as identity and as a posted root.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DrawList {
    /// The items, in drawing order.
    pub items: Vec<DrawItem>,
    /// Composite modelling transforms (global times local) of the items.
    pub transforms: Vec<Mat4>,
    /// The `execute_structure` elements the items were reached through.
    pub executions: Vec<Execution>,
    /// The PHIGS PLUS surface attributes of the items
    /// ([`DrawItem::surface`] indexes it); an index beyond it reads as the
    /// initial attributes.
    pub surfaces: Vec<Surface>,
    /// The workstation's views and workstation transformation.
    pub viewing: Viewing,
}

/// An `execute_structure` element a traversal went through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Execution {
    /// The element.
    pub step: PathStep,
    /// The pick identifier in force at the element.
    pub pick_id: i32,
    /// The execution its structure was reached through, or
    /// [`DrawItem::POSTED_ROOT`] when its structure is a posted root.
    pub executed_by: u32,
}

/// What a workstation's viewing does to the items of a draw list.
#[derive(Clone, Debug, PartialEq)]
pub struct Viewing {
    /// The view representations the items use, by view index, ascending.
    /// An index not listed is drawn with view 0's default representation.
    pub views: Vec<(i32, ViewRepresentation)>,
    /// The workstation window, in NPC.
    pub window: Limits3,
    /// The workstation viewport in device coordinates (pixels, y up, z in
    /// [0, 1]); `None` is the whole display surface.
    pub viewport: Option<Limits3>,
    /// The workstation's current HLHSR mode.
    pub hlhsr_mode: HlhsrMode,
    /// The defined entries of the workstation's light source table, by
    /// index, ascending.
    pub lights: Vec<(i32, LightSource)>,
    /// The defined entries of the workstation's depth cue table, colours
    /// bound, by index, ascending; an index not listed draws with
    /// [`DepthCue::SUPPRESSED`].
    pub depth_cues: Vec<(i32, DepthCue)>,
}

impl Default for Viewing {
    /// The defaults of a new workstation: the unit cube as window, the whole
    /// display surface as viewport, only the default view.
    fn default() -> Self {
        Self {
            views: Vec::new(),
            window: Limits3::UNIT,
            viewport: None,
            hlhsr_mode: HlhsrMode::None,
            lights: Vec::new(),
            depth_cues: Vec::new(),
        }
    }
}

impl Viewing {
    /// The view representation of view `index`.
    pub fn view(&self, index: i32) -> ViewRepresentation {
        self.views
            .binary_search_by_key(&index, |(i, _)| *i)
            .map(|at| self.views[at].1)
            .unwrap_or(ViewRepresentation::DEFAULT)
    }

    /// Light source `index`, if the table defines it.
    pub fn light(&self, index: i32) -> Option<&LightSource> {
        self.lights
            .binary_search_by_key(&index, |(i, _)| *i)
            .ok()
            .map(|at| &self.lights[at].1)
    }

    /// The depth cue entry depth cue index `index` draws with.
    pub fn depth_cue(&self, index: i32) -> DepthCue {
        self.depth_cues
            .binary_search_by_key(&index, |(i, _)| *i)
            .map(|at| self.depth_cues[at].1)
            .unwrap_or(DepthCue::SUPPRESSED)
    }
}

/// One output primitive ready to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawItem {
    /// The primitive, its geometry in modelling coordinates and its
    /// geometric attributes.
    pub primitive: Primitive,
    /// Its composite modelling transform: an index into
    /// [`DrawList::transforms`].
    pub transform: u32,
    /// The primitive's colour: polyline, polymarker or interior colour.
    pub colour: Colour,
    /// The view table index it is drawn with (an index the workstation does
    /// not define has become 0).
    pub view_index: i32,
    /// The pick identifier in force.
    pub pick_id: i32,
    /// The HLHSR identifier in force.
    pub hlhsr_id: i32,
    /// Whether the highlighting filter selects the item.
    pub highlighted: bool,
    /// The name set in force.
    pub names: NameSet,
    /// The modelling clipping volume the item is clipped to, in world
    /// coordinates; unbounded when the clipping indicator is NOCLIP.
    pub clip: ClipVolume,
    /// The structure and element the item was generated from.
    pub element: PathStep,
    /// The `execute_structure` its structure was reached through: an index
    /// into [`DrawList::executions`], or [`DrawItem::POSTED_ROOT`].
    pub executed_by: u32,
    /// Its PHIGS PLUS surface attributes (shading, reflectance, back
    /// faces, lights, culling, depth cue): an index into
    /// [`DrawList::surfaces`].
    pub surface: u32,
}

/// One step of a pick path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathStep {
    /// Structure identifier.
    pub structure: i32,
    /// Element position in that structure, from 1.
    pub element: u32,
}

/// A colour as PHIGS binds it: the index the structure or bundle named, if
/// it named one, and the red/green/blue it is drawn in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Colour {
    /// The colour index, or `None` for a colour given directly as RGB.
    pub index: Option<i32>,
    /// Red, green and blue in [0, 1].
    pub rgb: [f32; 3],
}

/// The edge of a fill area, drawn when the edge flag is ON.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// Edgetype: 1 solid, 2 dashed, 3 dotted, 4 dash-dotted.
    pub edgetype: i32,
    /// Width in device pixels (the edgewidth scale factor times 1 pixel).
    pub width: f32,
    /// Edge colour.
    pub colour: Colour,
}

/// An output primitive with its geometric attributes.
#[derive(Clone, Debug, PartialEq)]
pub enum Primitive {
    /// A connected sequence of line segments.
    Polyline {
        /// Vertices in modelling coordinates.
        points: Arc<[Vec3]>,
        /// Linetype: 1 solid, 2 dashed, 3 dotted, 4 dash-dotted.
        linetype: i32,
        /// Width in device pixels (the linewidth scale factor times 1 pixel).
        width: f32,
    },
    /// Markers centred on points.
    Polymarker {
        /// Marker positions in modelling coordinates.
        points: Arc<[Vec3]>,
        /// Marker type, 1 to 5.
        marker_type: i32,
        /// Marker size in device pixels (the size scale factor times 7).
        size: f32,
    },
    /// A closed polygon.
    FillArea {
        /// Boundary vertices in modelling coordinates.
        points: Arc<[Vec3]>,
        /// How the interior is drawn.
        style: InteriorStyle,
        /// The pattern or hatch index.
        style_index: i32,
        /// The pattern, when the style is PATTERN.
        pattern: Option<Box<PatternFill>>,
        /// The edge, or `None` when the edge flag is OFF.
        edge: Option<Box<Edge>>,
    },
    /// Several closed polygons filled together with the even-odd rule.
    FillAreaSet {
        /// The boundaries in modelling coordinates.
        boundaries: Arc<Boundaries>,
        /// How the interior is drawn.
        style: InteriorStyle,
        /// The pattern or hatch index.
        style_index: i32,
        /// The pattern, when the style is PATTERN.
        pattern: Option<Box<PatternFill>>,
        /// The edge of every boundary, or `None` when the edge flag is OFF.
        edge: Option<Box<Edge>>,
    },
    /// A grid of coloured cells on a parallelogram.
    CellArray {
        /// P, Q and R in modelling coordinates: P the corner of the first
        /// cell of the first row, Q the opposite corner, R where the first
        /// row ends.
        corners: Arc<[Vec3]>,
        /// Cells in a row.
        columns: u32,
        /// Rows.
        rows: u32,
        /// The cells' colours, row by row (behind one thin pointer, which
        /// keeps every primitive small).
        colours: Arc<Vec<Colour>>,
    },
    /// Text: its glyph strokes, laid out by
    /// [`render::text`](crate::render::text), drawn as 1-pixel polylines.
    Text {
        /// The glyph strokes in modelling coordinates, each an open
        /// polyline.
        strokes: Arc<Boundaries>,
        /// The text attributes the strokes were laid out with.
        attributes: Box<TextAttributes>,
        /// The number of characters.
        characters: usize,
    },
    /// Annotation text: glyph strokes in NPC about the annotation point,
    /// the reference point moved by the offset.
    AnnotationText {
        /// The reference point in modelling coordinates (one point).
        reference: Arc<[Vec3]>,
        /// The glyph strokes in NPC relative to the annotation point, in
        /// the x-y plane, each an open polyline.
        strokes: Arc<Boundaries>,
        /// The offset, style and text attributes.
        annotation: Box<Annotation>,
    },
    /// PHIGS PLUS polyline set 3 with data: unconnected polylines whose
    /// vertices may have colours of their own.
    PolylineSet {
        /// The polylines' vertices in modelling coordinates, one polyline
        /// after the other.
        lines: Arc<Boundaries>,
        /// The RGB colour of every vertex (as many as `lines.points`), when
        /// every polyline gives vertex colours.
        colours: Option<Arc<[[f32; 3]]>>,
        /// Linetype: 1 solid, 2 dashed, 3 dotted, 4 dash-dotted.
        linetype: i32,
        /// Width in device pixels.
        width: f32,
        /// NONE: each segment in its first vertex's colour; COLOUR: vertex
        /// colours interpolated along each segment.
        shading: PolylineShadingMethod,
    },
    /// The PHIGS PLUS area primitives with data: fill area, fill area set,
    /// set of fill area sets, triangle strip and quadrilateral mesh 3.
    Facets {
        /// The facets, their data and every vertex.
        facets: Arc<FacetSet>,
        /// How the interior is drawn.
        style: InteriorStyle,
        /// The pattern or hatch index.
        style_index: i32,
        /// The pattern, when the style is PATTERN.
        pattern: Option<Box<PatternFill>>,
        /// The edge, or `None` when the edge flag is OFF.
        edge: Option<Box<Edge>>,
    },
    /// A PHIGS PLUS non-uniform B-spline curve, drawn as a polyline.
    NurbsCurve {
        /// The curve.
        curve: Arc<NurbsCurve>,
        /// Its control points in modelling coordinates.
        control_points: Arc<[Vec3]>,
        /// The curve approximation criteria type in force.
        approximation: CurveApproximation,
        /// Its value.
        approximation_value: f32,
        /// Linetype.
        linetype: i32,
        /// Width in device pixels.
        width: f32,
    },
    /// A PHIGS PLUS non-uniform B-spline surface, drawn as facets.
    NurbsSurface {
        /// The surface.
        surface: Arc<NurbsSurface>,
        /// Its control points in modelling coordinates.
        control_points: Arc<[Vec3]>,
        /// The surface approximation criteria in force.
        approximation: Box<SurfaceCriteria>,
        /// How the interior is drawn: HOLLOW, SOLID or EMPTY.
        style: InteriorStyle,
    },
}

impl Primitive {
    /// Whether this is a PHIGS PLUS primitive (see [`super::plus`]).
    pub fn is_plus(&self) -> bool {
        matches!(
            self,
            Self::PolylineSet { .. }
                | Self::Facets { .. }
                | Self::NurbsCurve { .. }
                | Self::NurbsSurface { .. }
        )
    }
}

/// A pattern laid over an area: one repetition of it is the parallelogram
/// at `origin` spanned by `origin` to `width_end` and `origin` to
/// `height_end`, in modelling coordinates, divided into `columns` x `rows`
/// cells; the first row of `colours` is the one farthest from `origin`
/// along the height (rows run from the top), and the pattern repeats over
/// the whole plane.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternFill {
    /// The pattern reference point.
    pub origin: Vec3,
    /// The reference point moved by the pattern width along the first
    /// pattern reference vector.
    pub width_end: Vec3,
    /// The reference point moved by the pattern height along the second
    /// pattern reference vector.
    pub height_end: Vec3,
    /// Cells in a row.
    pub columns: u32,
    /// Rows.
    pub rows: u32,
    /// `columns * rows` colours, row by row from the top.
    pub colours: Arc<[Colour]>,
}

impl Primitive {
    /// The vertices in modelling coordinates.
    pub fn points(&self) -> &Arc<[Vec3]> {
        match self {
            Self::Polyline { points, .. }
            | Self::Polymarker { points, .. }
            | Self::FillArea { points, .. } => points,
            Self::FillAreaSet { boundaries, .. } => &boundaries.points,
            Self::Text { strokes, .. } => &strokes.points,
            Self::AnnotationText { reference, .. } => reference,
            Self::CellArray { corners, .. } => corners,
            Self::PolylineSet { lines, .. } => &lines.points,
            Self::Facets { facets, .. } => &facets.points,
            Self::NurbsCurve { control_points, .. } | Self::NurbsSurface { control_points, .. } => {
                control_points
            }
        }
    }
}

impl DrawItem {
    /// [`DrawItem::executed_by`] of an item of a posted root.
    pub const POSTED_ROOT: u32 = u32::MAX;
}

impl DrawList {
    /// The surface attributes of `item`.
    pub fn surface(&self, item: &DrawItem) -> Surface {
        self.surfaces
            .get(item.surface as usize)
            .cloned()
            .unwrap_or_default()
    }

    /// The composite modelling transform of `item`.
    pub fn world_from_model(&self, item: &DrawItem) -> Mat4 {
        self.transforms
            .get(item.transform as usize)
            .copied()
            .unwrap_or(Mat4::IDENTITY)
    }

    /// Modelling point `point` of `item` in world coordinates: the
    /// composite modelling transform with the homogeneous divide.
    pub fn to_world(&self, item: &DrawItem, point: Vec3) -> Vec3 {
        self.world_from_model(item).project_point3(point)
    }

    /// The pick path of `item`: from the posted root down to the primitive,
    /// as (structure, element) steps, elements counted from 1.
    pub fn path(&self, item: &DrawItem) -> Vec<PathStep> {
        let mut path = vec![item.element];
        let mut executed_by = item.executed_by;
        // A chain goes through each execution at most once.
        while path.len() <= self.executions.len() {
            let Some(execution) = self.executions.get(executed_by as usize) else {
                break;
            };
            path.push(execution.step);
            executed_by = execution.executed_by;
        }
        path.reverse();
        path
    }

    /// The canonical text form: one line an item (see the module docs).
    pub fn to_trace(&self) -> String {
        let mut out = String::new();
        for item in &self.items {
            self.write_trace(item, &mut out);
            out.push('\n');
        }
        out
    }

    fn write_trace(&self, item: &DrawItem, out: &mut String) {
        match &item.primitive {
            primitive if super::plus::write_trace(primitive, out) => {}
            Primitive::Polyline {
                linetype, width, ..
            } => {
                let _ = write!(out, "polyline3 linetype={linetype} width={}", num(*width));
            }
            Primitive::Polymarker {
                marker_type, size, ..
            } => {
                let _ = write!(out, "polymarker3 type={marker_type} size={}", num(*size));
            }
            Primitive::FillArea {
                style,
                style_index,
                edge,
                ..
            } => {
                out.push_str("fill_area3");
                write_area(out, *style, *style_index, edge.as_deref());
            }
            Primitive::FillAreaSet {
                boundaries,
                style,
                style_index,
                edge,
                ..
            } => {
                out.push_str("fill_area_set3");
                write_area(out, *style, *style_index, edge.as_deref());
                out.push_str(" boundaries=[");
                for (i, boundary) in boundaries.iter().enumerate() {
                    let comma = if i > 0 { "," } else { "" };
                    let _ = write!(out, "{comma}{}", boundary.len());
                }
                out.push(']');
            }
            Primitive::Text {
                strokes,
                attributes,
                characters,
            } => {
                let _ = write!(
                    out,
                    "text3 {} characters={characters} strokes={}",
                    attributes.trace(),
                    strokes.ends.len()
                );
            }
            Primitive::AnnotationText {
                strokes,
                annotation,
                ..
            } => {
                let offset = annotation.offset;
                let _ = write!(
                    out,
                    "annotation_text_relative3 offset=({},{},{}) style={} {} characters={} \
                     strokes={}",
                    num(offset.x),
                    num(offset.y),
                    num(offset.z),
                    annotation.style,
                    annotation.attributes.trace(),
                    annotation.characters,
                    strokes.ends.len()
                );
            }
            Primitive::CellArray {
                columns,
                rows,
                colours,
                ..
            } => {
                let _ = write!(out, "cell_array3 dimensions={columns}x{rows} cells=[");
                for (i, colour) in colours.iter().enumerate() {
                    let comma = if i > 0 { "," } else { "" };
                    match colour.index {
                        Some(index) => {
                            let _ = write!(out, "{comma}{index}");
                        }
                        None => {
                            let _ = write!(out, "{comma}direct");
                        }
                    }
                }
                out.push(']');
            }
            Primitive::PolylineSet { .. }
            | Primitive::Facets { .. }
            | Primitive::NurbsCurve { .. }
            | Primitive::NurbsSurface { .. } => {}
        }
        out.push_str(" colour=");
        write_colour(out, &item.colour, "rgb");
        let _ = write!(out, " view={} names={{", item.view_index);
        for (i, name) in item.names.as_slice().iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{name}");
        }
        let _ = write!(
            out,
            "}} pick={} hlhsr={} highlight={} clip=",
            item.pick_id,
            item.hlhsr_id,
            if item.highlighted { "on" } else { "off" }
        );
        if item.clip.is_unbounded() {
            out.push_str("none");
        } else {
            out.push('[');
            for plane in item.clip.planes() {
                let _ = write!(
                    out,
                    "({},{},{},{})",
                    num(plane.x),
                    num(plane.y),
                    num(plane.z),
                    num(plane.w)
                );
            }
            out.push(']');
        }
        out.push_str(" path=");
        for (i, step) in self.path(item).iter().enumerate() {
            if i > 0 {
                out.push('/');
            }
            let _ = write!(out, "{}:{}", step.structure, step.element);
        }
        out.push_str(" world=[");
        let world_from_model = self.world_from_model(item);
        for p in item.primitive.points().iter() {
            let w = world_from_model.project_point3(*p);
            let _ = write!(out, "({},{},{})", num(w.x), num(w.y), num(w.z));
        }
        out.push(']');
        if let Some(surface) = self.surfaces.get(item.surface as usize) {
            surface.write_trace(out);
        }
    }
}

/// The interior style, style index and edge fields of a fill area line.
pub(super) fn write_area(
    out: &mut String,
    style: InteriorStyle,
    style_index: i32,
    edge: Option<&Edge>,
) {
    let _ = write!(
        out,
        " style={} style_index={style_index}",
        style_name(style)
    );
    match edge {
        None => out.push_str(" edge=off"),
        Some(edge) => {
            let _ = write!(
                out,
                " edge=on edgetype={} edgewidth={} edge_colour=",
                edge.edgetype,
                num(edge.width)
            );
            write_colour(out, &edge.colour, "edge_rgb");
        }
    }
}

pub(super) fn write_colour(out: &mut String, colour: &Colour, rgb_field: &str) {
    match colour.index {
        Some(index) => {
            let _ = write!(out, "{index}");
        }
        None => out.push_str("direct"),
    }
    let [r, g, b] = colour.rgb;
    let _ = write!(out, " {rgb_field}=({},{},{})", num(r), num(g), num(b));
}

pub(super) fn style_name(style: InteriorStyle) -> &'static str {
    match style {
        InteriorStyle::Hollow => "hollow",
        InteriorStyle::Solid => "solid",
        InteriorStyle::Pattern => "pattern",
        InteriorStyle::Hatch => "hatch",
        InteriorStyle::Empty => "empty",
    }
}

/// Fixed float formatting for traces: 4 decimals, no negative zero.
pub(super) fn num(v: f32) -> String {
    let s = format!("{v:.4}");
    if s == "-0.0000" {
        "0.0000".to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::*;

    fn item(primitive: Primitive) -> DrawItem {
        DrawItem {
            primitive,
            transform: 0,
            colour: Colour {
                index: Some(2),
                rgb: [1.0, 0.0, 0.0],
            },
            view_index: 0,
            pick_id: 0,
            hlhsr_id: 0,
            highlighted: false,
            names: NameSet::default(),
            clip: ClipVolume::default(),
            element: PathStep {
                structure: 2,
                element: 1,
            },
            executed_by: 0,
            surface: 0,
        }
    }

    /// `items` translated by (0.5, -0.25, 0), reached through element 3 of
    /// structure 1.
    fn list(items: Vec<DrawItem>) -> DrawList {
        DrawList {
            items,
            transforms: vec![Mat4::from_translation(Vec3::new(0.5, -0.25, 0.0))],
            executions: vec![Execution {
                step: PathStep {
                    structure: 1,
                    element: 3,
                },
                pick_id: 0,
                executed_by: DrawItem::POSTED_ROOT,
            }],
            surfaces: Vec::new(),
            viewing: Viewing::default(),
        }
    }

    #[test]
    fn trace_has_one_fixed_format_line_per_item() {
        let points: Arc<[Vec3]> = vec![Vec3::ZERO, Vec3::new(0.0, 0.25, -0.0)].into();
        let mut fill = item(Primitive::FillArea {
            points: Arc::clone(&points),
            style: InteriorStyle::Solid,
            style_index: 4,
            pattern: None,
            edge: Some(Box::new(Edge {
                edgetype: 2,
                width: 3.0,
                colour: Colour {
                    index: None,
                    rgb: [0.25, 0.5, 1.0],
                },
            })),
        });
        fill.view_index = 3;
        fill.names = [7, 2].into_iter().collect();
        fill.pick_id = 5;
        fill.hlhsr_id = 6;
        fill.highlighted = true;
        fill.clip = ClipVolume::from_planes(vec![Vec4::new(1.0, 0.0, 0.0, -0.5)]);
        let list = list(vec![
            item(Primitive::Polyline {
                points,
                linetype: 1,
                width: 2.0,
            }),
            fill,
        ]);
        assert_eq!(
            list.to_trace(),
            "polyline3 linetype=1 width=2.0000 colour=2 rgb=(1.0000,0.0000,0.0000) view=0 \
             names={} pick=0 hlhsr=0 highlight=off clip=none \
             path=1:3/2:1 world=[(0.5000,-0.2500,0.0000)(0.5000,0.0000,0.0000)]\n\
             fill_area3 style=solid style_index=4 edge=on edgetype=2 edgewidth=3.0000 \
             edge_colour=direct edge_rgb=(0.2500,0.5000,1.0000) \
             colour=2 rgb=(1.0000,0.0000,0.0000) view=3 \
             names={2,7} pick=5 hlhsr=6 highlight=on clip=[(1.0000,0.0000,0.0000,-0.5000)] \
             path=1:3/2:1 world=[(0.5000,-0.2500,0.0000)(0.5000,0.0000,0.0000)]\n"
        );
    }

    #[test]
    fn markers_and_edgeless_fills_trace_their_own_fields() {
        let points: Arc<[Vec3]> = vec![Vec3::new(0.25, 0.5, 0.0)].into();
        let list = list(vec![
            item(Primitive::Polymarker {
                points: Arc::clone(&points),
                marker_type: 4,
                size: 10.5,
            }),
            item(Primitive::FillArea {
                points,
                style: InteriorStyle::Hollow,
                style_index: 1,
                pattern: None,
                edge: None,
            }),
        ]);
        let trace = list.to_trace();
        let lines: Vec<&str> = trace.lines().collect();
        assert!(lines[0].starts_with("polymarker3 type=4 size=10.5000 colour=2 "));
        assert!(lines[1].starts_with("fill_area3 style=hollow style_index=1 edge=off colour=2 "));
        assert!(lines[1].ends_with("world=[(0.7500,0.2500,0.0000)]"));
    }

    #[test]
    fn paths_follow_the_execution_chain_and_bad_indices_read_as_roots() {
        let step = |structure, element| PathStep { structure, element };
        let mut list = list(vec![item(Primitive::Polymarker {
            points: vec![Vec3::ZERO].into(),
            marker_type: 1,
            size: 1.0,
        })]);
        list.executions.push(Execution {
            step: step(2, 4),
            pick_id: 0,
            executed_by: 0,
        });
        list.items[0].element = step(3, 7);
        list.items[0].executed_by = 1;
        assert_eq!(
            list.path(&list.items[0]),
            vec![step(1, 3), step(2, 4), step(3, 7)]
        );
        list.items[0].executed_by = 9;
        list.items[0].transform = 5;
        assert_eq!(list.path(&list.items[0]), vec![step(3, 7)]);
        assert_eq!(list.world_from_model(&list.items[0]), Mat4::IDENTITY);
        // A cycle, which traversal never makes, still ends.
        list.executions[0].executed_by = 1;
        list.items[0].executed_by = 1;
        assert_eq!(list.path(&list.items[0]).len(), 3);
    }

    #[test]
    fn views_not_listed_are_the_default_view() {
        let mut special = ViewRepresentation::DEFAULT;
        special.clip_limits.x_max = 0.5;
        let viewing = Viewing {
            views: vec![(0, ViewRepresentation::DEFAULT), (2, special)],
            ..Viewing::default()
        };
        assert_eq!(viewing.view(2), special);
        assert_eq!(viewing.view(1), ViewRepresentation::DEFAULT);
        assert_eq!(viewing.view(9), ViewRepresentation::DEFAULT);
    }
}
