//! Tessellation: draw lists to frames of device-space triangles.
//!
//! The coordinate chain (matrices named `a_from_b`, see
//! [`viewing`](super::viewing) for the maths):
//!
//! - model to world by the item's composite modelling transform
//!   (`world_from_model`), with the homogeneous
//!   divide, as in draw-list traces;
//! - modelling clipping, in world coordinates, against the item's clip
//!   volume (when its clipping indicator was CLIP);
//! - world to homogeneous NPC by the item's view (`npc_from_world`, the
//!   view's mapping times its orientation), clipping there to the view clip
//!   limits as the view's indicators say and always to the workstation
//!   window, then the divide by `w`;
//! - NPC to device pixels by the workstation transformation
//!   (`device_from_npc`): the window mapped isotropically to the lower left
//!   of the viewport, device y up turned into frame y down. Triangles are
//!   cut to where the window lands on the surface, so wide lines and markers
//!   near its edge stop there too.
//!
//! Clipping follows the primitive: a polyline keeps the pieces inside (it
//! may fall into several); a fill area is cut to the part inside; a marker
//! is drawn whole or not at all, by whether its position is inside. Clipping
//! works on the geometry, before lines are widened: the square cap of a
//! wide piece reaches half its width past a modelling or view clipping cut
//! (the workstation window's edge cuts it exactly, as it cuts everything).
//!
//! Primitives:
//!
//! - Polylines: each segment is a quad `width` pixels wide (at least 1)
//!   centred on the segment and extended by half the width at both ends
//!   (square caps, so joins have no gaps). Zero-length segments and lines of
//!   fewer than 2 points draw nothing. Linetypes other than solid are drawn
//!   as the dashes [`linetype`](super::linetype) lays along the line, in
//!   device pixels scaled by the width, the pattern's phase running on across
//!   vertices; a dash has no caps at its ends, but is joined as a solid line
//!   at the vertices it runs round.
//! - Polymarkers, `size` pixels across, never scaled by the modelling
//!   transform (only the centre is transformed): 1 dot, one pixel-sized
//!   square whatever the size; 2 plus, a horizontal and a vertical bar `size`
//!   long and 1 pixel wide; 3 asterisk, the plus and the cross; 4 circle, a
//!   ring 1 pixel thick whose outside diameter is `size`; 5 cross, two bars
//!   1 pixel wide on the diagonals of the square of side `size`. Any other
//!   type draws as 3, as PHIGS prescribes for unavailable marker types.
//! - Fill areas and fill area sets: each boundary is clipped and projected
//!   to device space, then the area is drawn by interior style. The
//!   boundaries of a set are filled together with the even-odd rule, so an
//!   inner boundary makes a hole (concave and self-intersecting boundaries
//!   work too; a boundary of fewer than 3 points adds nothing). SOLID fills
//!   the area. HOLLOW draws the closed boundary of each clipped boundary as a
//!   1-pixel polyline (with 2 points, the one line it has), as GKS and PHIGS
//!   draw it. PATTERN cuts the fill into the cells of the pattern, each in
//!   its colour: the pattern box (the pattern reference point and the two
//!   points the pattern size away along the reference vectors) is carried
//!   through the transforms as three points, which makes the device lattice
//!   the cells repeat on (exact for parallel views; under perspective the
//!   lattice is the one at the reference point). A fill that would be cut
//!   into more than 65,536 cells, or whose cells have no area in device
//!   space, is filled solid in the pattern's first colour instead; a
//!   workstation without the pattern draws HOLLOW. HATCH draws the
//!   [`hatch`](super::hatch) lines of the style index, 1 pixel wide, 8
//!   pixels apart on a fixed device grid, cut to the area even-odd. EMPTY
//!   draws nothing. With the edge flag ON, each boundary is then drawn over
//!   the interior as a closed polyline of the edge width in the edge colour
//!   and edgetype (the dash pattern starting again on each boundary); only
//!   the original boundaries are edges, not the cuts clipping makes.
//! - Cell arrays: the parallelogram P, R, Q (R where the first row ends, Q
//!   opposite P) is divided into `columns` x `rows` cells, the first row
//!   along P-R; each cell is clipped as a fill area and filled in its
//!   colour.
//!
//! Highlighting: a highlighted item is drawn in the inverse of its colours
//! (each of red, green and blue `c` becomes `1 - c`), interior and edge
//! alike. The inverse always differs from the colour except for a grey of
//! exactly 0.5, and it is the same on every backend because it is done
//! here.
//!
//! PHIGS PLUS surfaces ([`lighting`](super::lighting)): a fill area or
//! fill area set faces the viewer or not by its geometric normal (Newell's
//! normal of its first boundary, counter-clockwise about it); face culling
//! removes it whole (edges too); a distinguished back face is drawn with
//! the back interior style and colour. A SOLID interior is lit by the
//! facing side's reflectance equation: flat at the centroid, or Gouraud
//! at every tessellated vertex (lit at the world point under it on the
//! area's plane). Hollow, hatch and pattern interiors, edges, lines,
//! markers and text are not lit. Depth cueing applies to every vertex of
//! every primitive, from its NPC depth (device depth mapped back through
//! the workstation transformation), after lighting and before
//! highlighting's inversion.
//!
//! Recolouring: an item whose surface has a
//! [`recolour`](crate::traverse::Surface::recolour) (a FIGURE node's
//! transient state) has every vertex of every triangle it makes in that
//! colour, whatever lighting, depth cueing, highlighting, vertex, facet,
//! pattern or cell colours would have made it.
//!
//! Colours are the items' RGB with alpha 1 (pattern cells and cell array
//! cells have their own). Geometry with non-finite
//! coordinates is dropped: a marker, a segment, or a whole fill area.
//!
//! Depth, for hidden surface removal (HLHSR mode ZBUFFER), is device z:
//! NPC z after the view, mapped by the workstation transformation from the
//! window's z range to the viewport's (by default both [0, 1]), larger
//! nearer the viewer, clamped to [0, 1]. Every piece of geometry gets an
//! affine depth over device x and y, evaluated at each triangle vertex: a
//! fill area (its interior, hatch lines and cells) the plane through its
//! clipped boundaries (a planar polygon stays planar through the divide by
//! `w`, so this is exact); a solid line segment, its edges and text strokes
//! the depth along the segment (constant across its width); a dashed line
//! the plane through its points (exact for planar lines); a marker the
//! depth of its position. An area seen edge-on gets the depth along its
//! longest extent in x and y.
//!
//! HLHSR identifier (`set_hlhsr_identifier`): 1 (HLHSR_ID_ON) makes an
//! item's triangles take part in hidden surface removal; 0 (HLHSR_ID_OFF,
//! the default of the traversal state list) and every other value do not,
//! so a ZBUFFER workstation z-buffers only the primitives drawn with the
//! identifier ON, as OpenPHIGS (after the PHIGS sample implementation)
//! does. An OFF primitive neither tests nor writes depth (OpenPHIGS still
//! writes it).

use std::collections::HashMap;
use std::ops::{Add, Mul, Sub};

use glam::{Mat2, Mat4, Vec2, Vec3, Vec4};
use lyon_tessellation::geometry_builder::{BuffersBuilder, VertexBuffers};
use lyon_tessellation::math::{point, Point};
use lyon_tessellation::path::Path;
use lyon_tessellation::{FillOptions, FillRule, FillTessellator, FillVertex};
use phigs_protocol::{HlhsrMode, InteriorStyle, ReflectanceEquation, ShadingMethod};

use super::clip::{self, Plane, Rect};
use super::lighting::{FaceAttributes, Facing, Shader};
use super::viewing::{ViewTransform, WorkstationTransform};
use super::{channel_to_u8, DeviceVertex, Frame, Viewport};
use super::{hatch, linetype};
use crate::traverse::{Colour, DrawItem, DrawList, Edge, PatternFill, Primitive, Surface, Viewing};

mod facets;

/// Flattening tolerance of the fill tessellator, in pixels.
const FILL_TOLERANCE: f32 = 0.05;
/// At most this many pattern cells are drawn in one fill area; beyond, it
/// is filled solid in the pattern's first colour.
const MAX_PATTERN_CELLS: f32 = 65_536.0;
/// Pattern cells smaller than this, in square pixels, count as no area.
const MIN_CELL_AREA: f32 = 1e-6;
/// Circle markers have at least this many segments.
const MIN_CIRCLE_SEGMENTS: usize = 16;
/// Circle markers have at most this many segments, however big.
const MAX_CIRCLE_SEGMENTS: usize = 1024;

/// Tessellates `list` for a picture of `viewport`'s size, cleared to
/// `background` (the workstation's colour index 0): a one-off frame. The
/// [`TessellationCache`](super::TessellationCache) makes frames of the same
/// per-item triangles and keeps them between frames.
pub fn tessellate(list: &DrawList, viewport: &Viewport, background: [f32; 3]) -> Frame {
    let mut items = ItemTessellator::new(list, viewport);
    let mut vertices = Vec::new();
    for item in &list.items {
        items.item_into(item, list.world_from_model(item), &mut vertices);
    }
    Frame {
        width: viewport.width,
        height: viewport.height,
        background: background_rgba(background),
        vertices,
        hidden_surface_removal: list.viewing.hlhsr_mode == HlhsrMode::ZBuffer,
    }
}

/// The workstation's background colour as RGBA8, opaque.
pub(super) fn background_rgba(background: [f32; 3]) -> [u8; 4] {
    [
        channel_to_u8(background[0]),
        channel_to_u8(background[1]),
        channel_to_u8(background[2]),
        255,
    ]
}

/// Tessellates the items of one draw list one at a time: what an item
/// tessellates to depends only on the item, its composite modelling
/// transform, the rest of the list other than its items (the workstation's
/// viewing) and the surface size, never on the items before it.
pub(super) struct ItemTessellator<'a> {
    viewing: &'a Viewing,
    /// The list's surface attributes, which its items index.
    surfaces: &'a [Surface],
    /// `None` when the workstation window maps to nothing: nothing is drawn.
    workstation: Option<WorkstationTransform>,
    views: HashMap<i32, ViewTransform>,
    out: Triangles,
}

impl<'a> ItemTessellator<'a> {
    /// A tessellator for the items of `list` (which it does not read), for
    /// a surface of `viewport`'s size.
    pub(super) fn new(list: &'a DrawList, viewport: &Viewport) -> Self {
        let viewing = &list.viewing;
        let workstation = WorkstationTransform::new(
            &viewing.window,
            viewing.viewport.as_ref(),
            viewport.width,
            viewport.height,
        );
        let mut out = Triangles::default();
        if let Some(workstation) = &workstation {
            if !workstation.window_covers(viewport.width, viewport.height) {
                out.scissor = Some(workstation.window_in_device);
            }
        }
        Self {
            viewing,
            surfaces: &list.surfaces,
            workstation,
            views: HashMap::new(),
            out,
        }
    }

    /// The triangles of `item`, drawn with the composite modelling
    /// transform `world_from_model`.
    pub(super) fn item(&mut self, item: &DrawItem, world_from_model: Mat4) -> Vec<DeviceVertex> {
        let mut vertices = Vec::new();
        self.item_into(item, world_from_model, &mut vertices);
        vertices
    }

    /// Appends the triangles of `item` to `vertices`.
    fn item_into(
        &mut self,
        item: &DrawItem,
        world_from_model: Mat4,
        vertices: &mut Vec<DeviceVertex>,
    ) {
        let Some(workstation) = &self.workstation else {
            return;
        };
        let viewing = self.viewing;
        let view = self
            .views
            .entry(item.view_index)
            .or_insert_with(|| ViewTransform::new(&viewing.view(item.view_index), &viewing.window));
        let projection = Projection {
            world_planes: item
                .clip
                .planes()
                .iter()
                .map(|&plane| Plane::linear(plane))
                .collect(),
            view,
            workstation,
        };
        std::mem::swap(vertices, &mut self.out.vertices);
        let first_vertex = self.out.vertices.len();
        self.out.depth = DepthPlane::default();
        let initial = Surface::default();
        let surface = self.surfaces.get(item.surface as usize).unwrap_or(&initial);
        self.out.shader = Shader::for_item(viewing, surface, item, view.npc_from_world);
        self.out.back_style = surface.back_style;
        self.out.npc_z_scale = {
            let device_from_npc = workstation.device_from_npc;
            (device_from_npc.z_axis.z, device_from_npc.w_axis.z)
        };
        self.out.item(item, world_from_model, &projection);
        self.out.area_shading = None;
        if let Some([r, g, b]) = surface.recolour {
            for vertex in &mut self.out.vertices[first_vertex..] {
                vertex.colour = [r, g, b, 1.0];
            }
        }
        std::mem::swap(vertices, &mut self.out.vertices);
    }
}

/// How one item's world coordinates become device pixels, with clipping.
struct Projection<'a> {
    /// The modelling clipping volume, in world coordinates.
    world_planes: Vec<Plane>,
    view: &'a ViewTransform,
    workstation: &'a WorkstationTransform,
}

impl Projection<'_> {
    fn to_npc(&self, world: Vec4) -> Vec4 {
        self.view.npc_from_world * world
    }

    fn to_device(&self, npc: Vec4) -> Vec2 {
        self.to_device3(npc).truncate()
    }

    /// Device x and y with depth: device z.
    fn to_device3(&self, npc: Vec4) -> Vec3 {
        self.workstation
            .device_from_npc
            .transform_point3(npc.truncate() / npc.w)
    }

    /// The visible pieces of the polyline through `world` points.
    fn polyline(&self, world: &[Vec4]) -> Vec<Vec<Vec3>> {
        let mut pieces = Vec::new();
        for run in clip::clip_polyline(world, &self.world_planes) {
            let npc: Vec<Vec4> = run.iter().map(|&p| self.to_npc(p)).collect();
            for piece in clip::clip_polyline(&npc, &self.view.planes) {
                pieces.push(piece.iter().map(|&p| self.to_device3(p)).collect());
            }
        }
        pieces
    }

    /// The visible part of the polygon with `world` corners.
    fn polygon(&self, world: &[Vec4]) -> Vec<Vec3> {
        let inside = clip::clip_polygon(world, &self.world_planes);
        let npc: Vec<Vec4> = inside.iter().map(|&p| self.to_npc(p)).collect();
        clip::clip_polygon(&npc, &self.view.planes)
            .iter()
            .map(|&p| self.to_device3(p))
            .collect()
    }

    /// Where the world point lands, with its depth, if it is inside every
    /// clipping volume.
    fn point(&self, world: Vec4) -> Option<Vec3> {
        if !clip::contains(&self.world_planes, world) {
            return None;
        }
        let npc = self.to_npc(world);
        clip::contains(&self.view.planes, npc).then(|| self.to_device3(npc))
    }
}

/// Device x and y of points with depth.
fn flat(points: &[Vec3]) -> Vec<Vec2> {
    points.iter().map(|p| p.truncate()).collect()
}

/// Depth as an affine function of device x and y.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct DepthPlane {
    gradient: Vec2,
    offset: f32,
}

impl DepthPlane {
    fn constant(depth: f32) -> Self {
        Self {
            gradient: Vec2::ZERO,
            offset: depth,
        }
    }

    /// The plane through the points of `rings` (each a closed boundary, or
    /// a line): Newell's normal about their centroid; for points in a line
    /// in x and y (or seen edge-on), the depth along the line from the
    /// first point to the one furthest from it.
    fn fit(rings: &[Vec<Vec3>]) -> Self {
        let count = rings.iter().map(Vec::len).sum::<usize>();
        let Some(&first) = rings.iter().flatten().next() else {
            return Self::default();
        };
        if rings.iter().flatten().all(|p| p.z == first.z) {
            return Self::constant(first.z);
        }
        let centroid = rings.iter().flatten().copied().sum::<Vec3>() / count as f32;
        let mut normal = Vec3::ZERO;
        for ring in rings {
            for (k, &p) in ring.iter().enumerate() {
                let q = ring[(k + 1) % ring.len()];
                normal += (p - centroid).cross(q - centroid);
            }
        }
        if normal.is_finite() && normal.z.abs() > 1e-3 * normal.length() {
            let gradient = -normal.truncate() / normal.z;
            return Self {
                gradient,
                offset: centroid.z - gradient.dot(centroid.truncate()),
            };
        }
        let furthest = rings
            .iter()
            .flatten()
            .copied()
            .max_by(|a, b| {
                let (da, db) = (
                    a.truncate().distance_squared(first.truncate()),
                    b.truncate().distance_squared(first.truncate()),
                );
                da.total_cmp(&db)
            })
            .unwrap_or(first);
        let along = furthest.truncate() - first.truncate();
        let length_squared = along.length_squared();
        if length_squared > 0.0 && length_squared.is_finite() {
            let gradient = along * ((furthest.z - first.z) / length_squared);
            Self {
                gradient,
                offset: first.z - gradient.dot(first.truncate()),
            }
        } else {
            Self::constant(centroid.z)
        }
    }

    /// The depth of the plane at device point `p`, not clamped.
    fn unclamped(&self, p: Vec2) -> f32 {
        self.gradient.dot(p) + self.offset
    }

    /// The depth at device point `p`, clamped to [0, 1]; 0 when not finite.
    fn at(&self, p: Vec2) -> f32 {
        let depth = self.gradient.dot(p) + self.offset;
        if depth.is_finite() {
            depth.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// What a fill area's interior is drawn with.
struct Interior<'a> {
    style: InteriorStyle,
    style_index: i32,
    pattern: Option<&'a PatternFill>,
}

impl<'a> Interior<'a> {
    /// The interior of an area primitive with these attributes.
    fn new(style: InteriorStyle, style_index: i32, pattern: &'a Option<Box<PatternFill>>) -> Self {
        Self {
            style,
            style_index,
            pattern: pattern.as_deref(),
        }
    }
}

/// A pattern's cells in device space: the cell `(i, j)` (column `i`, row
/// `j` from the pattern reference point) is the parallelogram `origin + u
/// across + v up` for `u` in `[i, i + 1]` and `v` in `[j, j + 1]`.
struct Lattice {
    origin: Vec2,
    /// Maps a device point less `origin` to its (u, v).
    cell_from_device: Mat2,
}

impl Lattice {
    /// The lattice of `pattern` for an item drawn with `world_from_model`.
    /// The pattern box's corners are carried through the transforms as
    /// points, unclipped; `None` when the cells have no area in device
    /// space.
    fn new(pattern: &PatternFill, world_from_model: Mat4, projection: &Projection) -> Option<Self> {
        let device = |p: Vec3| {
            let world = world_from_model.project_point3(p).extend(1.0);
            projection.to_device(projection.to_npc(world))
        };
        let origin = device(pattern.origin);
        let across = (device(pattern.width_end) - origin) / pattern.columns.max(1) as f32;
        let up = (device(pattern.height_end) - origin) / pattern.rows.max(1) as f32;
        let device_from_cell = Mat2::from_cols(across, up);
        let determinant = device_from_cell.determinant();
        (origin.is_finite() && determinant.is_finite() && determinant.abs() > MIN_CELL_AREA).then(
            || Self {
                origin,
                cell_from_device: device_from_cell.inverse(),
            },
        )
    }

    fn cell_coordinates(&self, device: Vec2) -> Vec2 {
        self.cell_from_device * (device - self.origin)
    }

    /// The first and last cell (i, j) the triangle may touch.
    fn cell_range(&self, triangle: &[Vec2; 3]) -> ([f32; 2], [f32; 2]) {
        let uv = triangle.map(|p| self.cell_coordinates(p));
        let low = uv[0].min(uv[1]).min(uv[2]).floor();
        let high = uv[0].max(uv[1]).max(uv[2]).floor();
        if !(low.is_finite() && high.is_finite()) {
            return ([0.0, 0.0], [f32::INFINITY, f32::INFINITY]);
        }
        (low.to_array(), high.to_array())
    }
}

/// The part of the triangle (device points with their cell coordinates)
/// inside cell `(i, j)`, as device points.
fn clip_to_cell(corners: &[(Vec2, Vec2); 3], i: f32, j: f32) -> Vec<Vec2> {
    let mut polygon: Vec<(Vec2, Vec2)> = corners.to_vec();
    // Each side of the cell: keep the points where `side(uv) >= 0`.
    let sides: [&dyn Fn(Vec2) -> f32; 4] = [
        &|uv| uv.x - i,
        &|uv| i + 1.0 - uv.x,
        &|uv| uv.y - j,
        &|uv| j + 1.0 - uv.y,
    ];
    for side in sides {
        polygon = clip_to_side(&polygon, |&(_, uv)| side(uv));
        if polygon.is_empty() {
            break;
        }
    }
    polygon.into_iter().map(|(device, _)| device).collect()
}

/// One Sutherland-Hodgman step: the part of the polygon `points` where
/// `distance` is not negative. Each point carries two values, both
/// interpolated where an edge crosses the side.
fn clip_to_side<A, B>(points: &[(A, B)], distance: impl Fn(&(A, B)) -> f32) -> Vec<(A, B)>
where
    A: Copy + Add<Output = A> + Sub<Output = A> + Mul<f32, Output = A>,
    B: Copy + Add<Output = B> + Sub<Output = B> + Mul<f32, Output = B>,
{
    let mut kept = Vec::with_capacity(points.len() + 1);
    for (k, current) in points.iter().enumerate() {
        let next = &points[(k + 1) % points.len()];
        let (dc, dn) = (distance(current), distance(next));
        if dc >= 0.0 {
            kept.push(*current);
        }
        if (dc >= 0.0) != (dn >= 0.0) {
            let t = dc / (dc - dn);
            kept.push((
                current.0 + (next.0 - current.0) * t,
                current.1 + (next.1 - current.1) * t,
            ));
        }
    }
    kept
}

/// The triangles made so far, and the colour of those to come.
#[derive(Default)]
struct Triangles {
    vertices: Vec<DeviceVertex>,
    colour: [f32; 4],
    /// The depth of the triangles to come.
    depth: DepthPlane,
    /// Whether the triangles to come take part in hidden surface removal.
    hidden_surface: u32,
    fill: FillTessellator,
    /// Where triangles are cut to, when the workstation window does not
    /// cover the whole surface.
    scissor: Option<Rect>,
    /// Whether the triangles to come are drawn in the inverse colour.
    highlighted: bool,
    /// The lighting, culling and depth cueing of the item being drawn.
    shader: Shader,
    /// The back interior style of the item being drawn.
    back_style: InteriorStyle,
    /// Device depth as `scale * npc_z + offset`, for depth cueing.
    npc_z_scale: (f32, f32),
    /// Gouraud lighting across the area being filled, when it has one.
    area_shading: Option<AreaShading>,
}

/// Gouraud lighting across a fill area: each vertex lit at the world point
/// under it, on the area's plane.
#[derive(Clone, Copy)]
struct AreaShading {
    /// Device pixels with device depth to world coordinates.
    world_from_device: Mat4,
    /// The facet's side drawn.
    side: FaceAttributes,
    /// Its normal as lit (reversed for a distinguished back face).
    normal: Vec3,
}

impl Triangles {
    fn item(&mut self, item: &DrawItem, world_from_model: Mat4, projection: &Projection) {
        let world: Vec<Vec4> = item
            .primitive
            .points()
            .iter()
            .map(|&p| world_from_model.project_point3(p).extend(1.0))
            .collect();
        self.set_colour(&item.colour, item.highlighted);
        self.hidden_surface = u32::from(item.hlhsr_id == 1);
        match &item.primitive {
            Primitive::Polyline {
                linetype, width, ..
            } => {
                for piece in projection.polyline(&world) {
                    self.styled_polyline(&piece, *linetype, width.max(1.0));
                }
            }
            Primitive::Polymarker {
                marker_type, size, ..
            } => {
                for centre in world.iter().filter_map(|&p| projection.point(p)) {
                    self.depth = DepthPlane::constant(centre.z);
                    self.marker(centre.truncate(), *marker_type, size.max(0.0));
                }
            }
            Primitive::FillArea {
                style,
                style_index,
                pattern,
                edge,
                ..
            } => {
                let interior = Interior::new(*style, *style_index, pattern);
                self.area(
                    &[&world],
                    &interior,
                    edge.as_deref(),
                    item,
                    world_from_model,
                    projection,
                );
            }
            Primitive::FillAreaSet {
                boundaries,
                style,
                style_index,
                pattern,
                edge,
            } => {
                let starts = std::iter::once(0).chain(boundaries.ends.iter().copied());
                let rings: Vec<&[Vec4]> = starts
                    .zip(boundaries.ends.iter().copied())
                    .filter_map(|(start, end)| world.get(start..end))
                    .collect();
                let interior = Interior::new(*style, *style_index, pattern);
                self.area(
                    &rings,
                    &interior,
                    edge.as_deref(),
                    item,
                    world_from_model,
                    projection,
                );
            }
            Primitive::Text { strokes, .. } => {
                let starts = std::iter::once(0).chain(strokes.ends.iter().copied());
                for stroke in starts
                    .zip(strokes.ends.iter().copied())
                    .filter_map(|(start, end)| world.get(start..end))
                {
                    for piece in projection.polyline(stroke) {
                        self.polyline(&piece, 1.0);
                    }
                }
            }
            Primitive::AnnotationText {
                strokes,
                annotation,
                ..
            } => {
                if let Some(&reference) = world.first() {
                    let (offset, style) = (annotation.offset, annotation.style);
                    self.annotation_text(reference, offset, strokes, style, projection);
                }
            }
            Primitive::CellArray {
                columns,
                rows,
                colours,
                ..
            } => self.cell_array(
                &world,
                *columns,
                *rows,
                colours,
                item.highlighted,
                projection,
            ),
            Primitive::PolylineSet {
                lines,
                colours,
                linetype,
                width,
                shading,
            } => self.polyline_set(
                lines,
                colours.as_deref(),
                (*linetype, *width, *shading),
                world_from_model,
                projection,
            ),
            Primitive::Facets {
                facets,
                style,
                style_index,
                pattern,
                edge,
            } => {
                let interior = Interior::new(*style, *style_index, pattern);
                self.facets(
                    &facets.shape,
                    &interior,
                    edge.as_deref(),
                    item,
                    world_from_model,
                    projection,
                );
            }
            Primitive::NurbsCurve {
                curve,
                approximation,
                approximation_value,
                linetype,
                width,
                ..
            } => self.nurbs_curve(
                curve,
                (*approximation, *approximation_value),
                (*linetype, *width),
                world_from_model,
                projection,
            ),
            Primitive::NurbsSurface {
                surface,
                approximation,
                style,
                ..
            } => self.nurbs_surface(
                surface,
                approximation,
                *style,
                item,
                world_from_model,
                projection,
            ),
        }
    }

    /// Annotation text at the world point `reference`, as
    /// [`render::text`](super::text) describes: nothing when the reference
    /// point is clipped; otherwise the strokes (NPC, about the annotation
    /// point) and, for style 2, the lead line, clipped to the view.
    fn annotation_text(
        &mut self,
        reference: Vec4,
        offset: Vec3,
        strokes: &crate::css::Boundaries,
        style: i32,
        projection: &Projection,
    ) {
        if projection.point(reference).is_none() {
            return;
        }
        let npc = projection.to_npc(reference);
        let reference = npc.truncate() / npc.w;
        self.depth = DepthPlane::constant(projection.to_device3(npc).z);
        let anchor = reference + offset;
        let lines = strokes.iter().map(|stroke| {
            stroke
                .iter()
                .map(|&p| (anchor + p).extend(1.0))
                .collect::<Vec<_>>()
        });
        let lead = (style == 2).then(|| vec![reference.extend(1.0), anchor.extend(1.0)]);
        for line in lead.into_iter().chain(lines) {
            for piece in clip::clip_polyline(&line, &projection.view.planes) {
                let device: Vec<Vec2> = piece.iter().map(|&p| projection.to_device(p)).collect();
                self.flat_polyline(&device, 1.0);
            }
        }
    }

    /// A fill area or fill area set with the boundaries `rings` (world
    /// coordinates): its interior, then its edges.
    fn area(
        &mut self,
        rings: &[&[Vec4]],
        interior: &Interior,
        edge: Option<&Edge>,
        item: &DrawItem,
        world_from_model: Mat4,
        projection: &Projection,
    ) {
        let Some(style) = self.face(rings, interior.style, projection) else {
            return;
        };
        // The clipped boundaries in device space, with the area's depth
        // made the depth of the triangles to come.
        let mut device_rings = || -> Vec<Vec<Vec2>> {
            let rings: Vec<Vec<Vec3>> = rings
                .iter()
                .map(|ring| projection.polygon(ring))
                .filter(|ring| ring.len() >= 3)
                .collect();
            self.depth = DepthPlane::fit(&rings);
            rings.iter().map(|ring| flat(ring)).collect()
        };
        match (style, interior.pattern) {
            (InteriorStyle::Solid, _) => {
                let rings = device_rings();
                self.solid(&rings);
                self.area_shading = None;
            }
            (InteriorStyle::Pattern, Some(pattern)) => {
                let rings = device_rings();
                let lattice = Lattice::new(pattern, world_from_model, projection);
                self.pattern(&rings, pattern, lattice, item.highlighted);
            }
            (InteriorStyle::Hatch, _) => {
                let rings = device_rings();
                if rings.iter().flatten().all(|p| p.is_finite()) {
                    for [a, b] in hatch::hatch_segments(&rings, interior.style_index) {
                        self.bar(a, b, 1.0, 0.0);
                    }
                }
            }
            (InteriorStyle::Empty, _) => {}
            // HOLLOW, and PATTERN where the workstation has no pattern.
            (_, _) => {
                for ring in rings {
                    if ring.len() >= 3 {
                        self.hollow(&projection.polygon(ring));
                    } else {
                        for piece in projection.polyline(ring) {
                            self.polyline(&piece, 1.0);
                        }
                    }
                }
            }
        }
        if let Some(edge) = edge {
            self.set_colour(&edge.colour, item.highlighted);
            for ring in rings {
                let mut boundary = ring.to_vec();
                if boundary.len() >= 3 {
                    boundary.push(boundary[0]);
                }
                for piece in projection.polyline(&boundary) {
                    self.styled_polyline(&piece, edge.edgetype, edge.width.max(1.0));
                }
            }
        }
    }

    /// Face culling, distinguishing and lighting of a fill area with the
    /// boundaries `rings` (world coordinates), interior style `style` in
    /// front: `None` when the area is culled, otherwise the interior style
    /// of the side it shows. Makes that side's colour, lit when the style
    /// is SOLID, the colour of the triangles to come (or, for Gouraud
    /// shading, lights each vertex where it lands on the area's plane).
    /// The geometric normal is Newell's normal of the first boundary of 3
    /// or more points, whose vertices in order run counter-clockwise about
    /// it; an area with no normal faces the viewer.
    fn face(
        &mut self,
        rings: &[&[Vec4]],
        style: InteriorStyle,
        projection: &Projection,
    ) -> Option<InteriorStyle> {
        let Some(ring) = rings.iter().find(|ring| ring.len() >= 3) else {
            return Some(style);
        };
        let points: Vec<Vec3> = ring.iter().map(|p| p.truncate()).collect();
        let centroid = points.iter().copied().sum::<Vec3>() / points.len() as f32;
        let normal = points
            .iter()
            .zip(points.iter().cycle().skip(1))
            .fold(Vec3::ZERO, |sum, (&p, &q)| {
                sum + (p - centroid).cross(q - centroid)
            })
            .normalize_or_zero();
        let facing = if normal == Vec3::ZERO {
            Facing::Front
        } else {
            self.shader.facing(centroid, normal)
        };
        if self.shader.culls(facing) {
            return None;
        }
        let (side, reversed) = self.shader.side(facing);
        let side = *side;
        let style = if reversed { self.back_style } else { style };
        let [r, g, b] = side.colour;
        self.colour = [r, g, b, 1.0];
        if style != InteriorStyle::Solid
            || side.equation == ReflectanceEquation::NoReflectance
            || normal == Vec3::ZERO
        {
            return Some(style);
        }
        let lit_normal = if reversed { -normal } else { normal };
        match side.shading {
            ShadingMethod::None => {
                let [r, g, b] = self
                    .shader
                    .reflect(&side, centroid, lit_normal, side.colour);
                self.colour = [r, g, b, 1.0];
            }
            ShadingMethod::Colour => {
                let device_from_world =
                    projection.workstation.device_from_npc * projection.view.npc_from_world;
                let world_from_device = device_from_world.inverse();
                self.area_shading = (device_from_world.determinant() != 0.0
                    && world_from_device.is_finite())
                .then_some(AreaShading {
                    world_from_device,
                    side,
                    normal: lit_normal,
                });
            }
        }
        Some(style)
    }

    /// A cell array with corners P, Q, R (world coordinates): each cell a
    /// parallelogram of its colour, clipped as a fill area is.
    fn cell_array(
        &mut self,
        corners: &[Vec4],
        columns: u32,
        rows: u32,
        colours: &[Colour],
        highlighted: bool,
        projection: &Projection,
    ) {
        let &[p, q, r] = corners else {
            return;
        };
        if columns == 0 || rows == 0 {
            return;
        }
        let across = (r - p) / columns as f32;
        let down = (q - r) / rows as f32;
        for (cell, colour) in colours.iter().enumerate() {
            let (column, row) = (
                (cell as u32 % columns) as f32,
                (cell as u32 / columns) as f32,
            );
            if row >= rows as f32 {
                break;
            }
            let corner = p + across * column + down * row;
            let quad = [
                corner,
                corner + across,
                corner + across + down,
                corner + down,
            ];
            let polygon = projection.polygon(&quad);
            if polygon.iter().all(|c| c.is_finite()) {
                self.depth = DepthPlane::fit(std::slice::from_ref(&polygon));
                let polygon = flat(&polygon);
                self.set_colour(colour, highlighted);
                for k in 1..polygon.len().saturating_sub(1) {
                    self.triangle([polygon[0], polygon[k], polygon[k + 1]]);
                }
            }
        }
    }

    /// Makes `colour` the colour of the triangles to come, inverted when
    /// `highlighted`.
    fn set_colour(&mut self, colour: &Colour, highlighted: bool) {
        let [r, g, b] = colour.rgb;
        self.colour = [r, g, b, 1.0];
        self.highlighted = highlighted;
    }

    /// The colour of a vertex at device point `c` with device depth
    /// `depth`: the colour of the triangles to come (lit there when the
    /// area is Gouraud shaded), depth cued, inverted when highlighted.
    fn vertex_colour(&self, c: Vec2, depth: f32) -> [f32; 4] {
        let [r, g, b, a] = self.colour;
        let mut rgb = [r, g, b];
        if let Some(shading) = &self.area_shading {
            let world = shading
                .world_from_device
                .project_point3(c.extend(self.depth.unclamped(c)));
            if world.is_finite() {
                rgb = self
                    .shader
                    .reflect(&shading.side, world, shading.normal, rgb);
            }
        }
        if self.shader.cues_depth() {
            let (scale, offset) = self.npc_z_scale;
            let npc_z = if scale != 0.0 {
                (depth - offset) / scale
            } else {
                f32::INFINITY
            };
            rgb = self.shader.depth_cue(rgb, npc_z);
        }
        if self.highlighted {
            rgb = rgb.map(|c| 1.0 - c.clamp(0.0, 1.0));
        }
        [rgb[0], rgb[1], rgb[2], a]
    }

    fn triangle(&mut self, corners: [Vec2; 3]) {
        if !corners.iter().all(|c| c.is_finite()) {
            return;
        }
        let (depth, hidden_surface) = (self.depth, self.hidden_surface);
        let varies = self.area_shading.is_some() || self.shader.cues_depth();
        let constant = self.vertex_colour(corners[0], depth.at(corners[0]));
        let vertex = |c: Vec2| {
            let z = depth.at(c);
            DeviceVertex {
                position: c.to_array(),
                depth: z,
                colour: if varies {
                    self.vertex_colour(c, z)
                } else {
                    constant
                },
                hidden_surface,
            }
        };
        let mut made = Vec::with_capacity(9);
        match self.scissor {
            Some(rect) if !corners.iter().all(|&c| rect.contains(c)) => {
                let polygon = rect.clip_triangle(corners);
                for k in 1..polygon.len().saturating_sub(1) {
                    made.extend([polygon[0], polygon[k], polygon[k + 1]].map(vertex));
                }
            }
            _ => made.extend(corners.map(vertex)),
        }
        self.vertices.extend(made);
    }

    /// The quadrilateral a, b, c, d, in order around it.
    fn quad(&mut self, [a, b, c, d]: [Vec2; 4]) {
        self.triangle([a, b, c]);
        self.triangle([a, c, d]);
    }

    /// A bar `width` wide centred on the segment p0-p1, extended by `extend`
    /// at both ends. Nothing for a zero-length segment.
    fn bar(&mut self, p0: Vec2, p1: Vec2, width: f32, extend: f32) {
        self.bar_extended(p0, p1, width, extend, extend);
    }

    /// A bar `width` wide centred on the segment p0-p1, extended by `start`
    /// before p0 and by `end` after p1.
    fn bar_extended(&mut self, p0: Vec2, p1: Vec2, width: f32, start: f32, end: f32) {
        let length = p0.distance(p1);
        if !length.is_finite() || length <= 0.0 {
            return;
        }
        let along = (p1 - p0) / length;
        let across = along.perp() * (width / 2.0);
        let (a, b) = (p0 - along * start, p1 + along * end);
        self.quad([a + across, b + across, b - across, a - across]);
    }

    /// A solid polyline through device points with depth, each segment at
    /// the depth along it.
    fn polyline(&mut self, points: &[Vec3], width: f32) {
        for segment in points.windows(2) {
            self.depth = DepthPlane::fit(&[segment.to_vec()]);
            self.bar(
                segment[0].truncate(),
                segment[1].truncate(),
                width,
                width / 2.0,
            );
        }
    }

    /// A solid polyline through device points, at the depth of the
    /// triangles to come.
    fn flat_polyline(&mut self, points: &[Vec2], width: f32) {
        for segment in points.windows(2) {
            self.bar(segment[0], segment[1], width, width / 2.0);
        }
    }

    /// A polyline of `linetype`: solid as [`Self::polyline`], or its
    /// dashes, each without caps but joined at the vertices it runs round,
    /// at the depth of the plane through its points.
    fn styled_polyline(&mut self, points: &[Vec3], linetype: i32, width: f32) {
        let Some(pattern) = linetype::dash_pattern(linetype) else {
            self.polyline(points, width);
            return;
        };
        self.depth = DepthPlane::fit(&[points.to_vec()]);
        for dash in linetype::dashes(&flat(points), pattern, width) {
            let last = dash.len().saturating_sub(2);
            for (k, segment) in dash.windows(2).enumerate() {
                let start = if k > 0 { width / 2.0 } else { 0.0 };
                let end = if k < last { width / 2.0 } else { 0.0 };
                self.bar_extended(segment[0], segment[1], width, start, end);
            }
        }
    }

    fn marker(&mut self, centre: Vec2, marker_type: i32, size: f32) {
        if !centre.is_finite() {
            return;
        }
        let half = size / 2.0;
        match marker_type {
            1 => {
                let (lo, hi) = (centre - 0.5, centre + 0.5);
                self.quad([lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)]);
            }
            2 => self.plus(centre, half),
            4 => self.ring(centre, half),
            5 => self.cross(centre, half),
            // 3, and every unknown type.
            _ => {
                self.plus(centre, half);
                self.cross(centre, half);
            }
        }
    }

    fn plus(&mut self, centre: Vec2, half: f32) {
        self.bar(centre - Vec2::X * half, centre + Vec2::X * half, 1.0, 0.0);
        self.bar(centre - Vec2::Y * half, centre + Vec2::Y * half, 1.0, 0.0);
    }

    fn cross(&mut self, centre: Vec2, half: f32) {
        self.bar(centre - half, centre + half, 1.0, 0.0);
        let corner = Vec2::new(half, -half);
        self.bar(centre - corner, centre + corner, 1.0, 0.0);
    }

    /// A ring 1 pixel thick inside the circle of radius `outer`.
    fn ring(&mut self, centre: Vec2, outer: f32) {
        let inner = (outer - 1.0).max(0.0);
        // Segments about 2 pixels long on the outside.
        let segments = ((std::f32::consts::PI * outer).ceil() as usize)
            .clamp(MIN_CIRCLE_SEGMENTS, MAX_CIRCLE_SEGMENTS);
        let on_circle = |k: usize, radius: f32| {
            let angle = k as f32 * std::f32::consts::TAU / segments as f32;
            centre + Vec2::from_angle(angle) * radius
        };
        for k in 0..segments {
            self.quad([
                on_circle(k, outer),
                on_circle(k + 1, outer),
                on_circle(k + 1, inner),
                on_circle(k, inner),
            ]);
        }
    }

    /// The triangles of the area bounded by `rings` (device pixels) by the
    /// even-odd rule; none when a point is not finite.
    fn fill_triangles(&mut self, rings: &[Vec<Vec2>]) -> Vec<[Vec2; 3]> {
        let finite = rings.iter().flatten().all(|p| p.is_finite());
        if !finite || rings.is_empty() {
            return Vec::new();
        }
        let mut path = Path::builder();
        for ring in rings {
            let mut corners = ring.iter().map(|p| point(p.x, p.y));
            if let Some(first) = corners.next() {
                path.begin(first);
                for corner in corners {
                    path.line_to(corner);
                }
                path.end(true);
            }
        }
        let path = path.build();
        let mut buffers: VertexBuffers<Point, u32> = VertexBuffers::new();
        let options = FillOptions::tolerance(FILL_TOLERANCE).with_fill_rule(FillRule::EvenOdd);
        let result = self.fill.tessellate_path(
            &path,
            &options,
            &mut BuffersBuilder::new(&mut buffers, |v: FillVertex| v.position()),
        );
        if let Err(error) = result {
            tracing::warn!(%error, "a fill area could not be tessellated and is not drawn");
            return Vec::new();
        }
        let corner = |i: u32| {
            let p = buffers
                .vertices
                .get(i as usize)
                .copied()
                .unwrap_or(point(0.0, 0.0));
            Vec2::new(p.x, p.y)
        };
        buffers
            .indices
            .chunks_exact(3)
            .map(|t| [corner(t[0]), corner(t[1]), corner(t[2])])
            .collect()
    }

    fn solid(&mut self, rings: &[Vec<Vec2>]) {
        for triangle in self.fill_triangles(rings) {
            self.triangle(triangle);
        }
    }

    /// The area bounded by `rings` filled with `pattern` laid on `lattice`:
    /// each fill triangle cut into the pattern cells it covers. A lattice
    /// with no area, or a fill that would need more than
    /// [`MAX_PATTERN_CELLS`] cells, is filled solid in the pattern's first
    /// colour instead.
    fn pattern(
        &mut self,
        rings: &[Vec<Vec2>],
        pattern: &PatternFill,
        lattice: Option<Lattice>,
        highlighted: bool,
    ) {
        let triangles = self.fill_triangles(rings);
        let cells = |t: &[Vec2; 3], lattice: &Lattice| lattice.cell_range(t);
        let within_budget = lattice.as_ref().filter(|lattice| {
            let total = triangles.iter().map(|t| {
                let ([i0, j0], [i1, j1]) = cells(t, lattice);
                (i1 - i0 + 1.0) * (j1 - j0 + 1.0)
            });
            total.fold(0.0, |sum, n| sum + n) <= MAX_PATTERN_CELLS
        });
        let Some(lattice) = within_budget else {
            if let Some(first) = pattern.colours.first() {
                self.set_colour(first, highlighted);
                for triangle in triangles {
                    self.triangle(triangle);
                }
            }
            return;
        };
        let (columns, rows) = (pattern.columns.max(1) as i64, pattern.rows.max(1) as i64);
        for triangle in &triangles {
            let ([i0, j0], [i1, j1]) = cells(triangle, lattice);
            let (i0, j0, i1, j1) = (i0 as i64, j0 as i64, i1 as i64, j1 as i64);
            let corners = triangle.map(|p| (p, lattice.cell_coordinates(p)));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let piece = clip_to_cell(&corners, i as f32, j as f32);
                    if piece.len() < 3 {
                        continue;
                    }
                    let row = rows - 1 - j.rem_euclid(rows);
                    let cell = row * columns + i.rem_euclid(columns);
                    let Some(colour) = pattern.colours.get(cell as usize) else {
                        continue;
                    };
                    self.set_colour(colour, highlighted);
                    for k in 1..piece.len() - 1 {
                        self.triangle([piece[0], piece[k], piece[k + 1]]);
                    }
                }
            }
        }
    }

    /// The closed boundary `points` as a 1-pixel polyline.
    fn hollow(&mut self, points: &[Vec3]) {
        self.polyline(points, 1.0);
        if points.len() >= 3 {
            if let (Some(&last), Some(&first)) = (points.last(), points.first()) {
                self.polyline(&[last, first], 1.0);
            }
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::css::Boundaries;
    use crate::render::test_scenes::{self, item, points, scene, BLACK, L_SHAPE, RED, SQUARE};
    use crate::render::{CpuRenderer, Renderer, RgbaImage};
    use crate::traverse::{ClipVolume, Viewing};
    use phigs_protocol::{ClipIndicator, Limits3, Matrix4, ViewRepresentation};
    use std::sync::Arc;

    fn render(frame: &Frame) -> RgbaImage {
        CpuRenderer::new().render(frame).unwrap()
    }

    /// The pixels that are not the background, as (x, y), row by row.
    fn drawn(frame: &Frame) -> Vec<(u32, u32)> {
        let image = render(frame);
        (0..image.height)
            .flat_map(|y| (0..image.width).map(move |x| (x, y)))
            .filter(|&(x, y)| image.pixel(x, y) != BLACK)
            .collect()
    }

    fn grid(
        xs: std::ops::RangeInclusive<u32>,
        ys: std::ops::RangeInclusive<u32>,
    ) -> Vec<(u32, u32)> {
        ys.flat_map(|y| xs.clone().map(move |x| (x, y))).collect()
    }

    fn sorted(mut pixels: Vec<(u32, u32)>) -> Vec<(u32, u32)> {
        pixels.sort_by_key(|&(x, y)| (y, x));
        pixels.dedup();
        pixels
    }

    #[test]
    fn frame_has_the_viewport_size_and_background() {
        let frame = tessellate(
            &DrawList::default(),
            &Viewport {
                width: 30,
                height: 20,
            },
            [0.0, 0.5, 1.0],
        );
        assert_eq!((frame.width, frame.height), (30, 20));
        assert_eq!(frame.background, [0, 128, 255, 255]);
        assert!(frame.vertices.is_empty());
    }

    #[test]
    fn npc_maps_to_device_with_y_down() {
        let frame = test_scenes::fill(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)], InteriorStyle::Solid);
        let mut corners: Vec<[f32; 2]> = frame.vertices.iter().map(|v| v.position).collect();
        corners.sort_by(|a, b| a.partial_cmp(b).unwrap());
        corners.dedup();
        assert_eq!(corners, [[0.0, 0.0], [0.0, 100.0], [100.0, 100.0]]);
        assert!(frame
            .vertices
            .iter()
            .all(|v| v.colour == [1.0, 0.0, 0.0, 1.0]));
    }

    #[test]
    fn solid_square_covers_its_pixels() {
        let frame = test_scenes::fill(&SQUARE, InteriorStyle::Solid);
        assert_eq!(drawn(&frame), grid(25..=74, 25..=74));
        assert_eq!(render(&frame).pixel(25, 25), RED);
    }

    #[test]
    fn concave_fill_leaves_its_notch_empty() {
        let frame = test_scenes::fill(&L_SHAPE, InteriorStyle::Solid);
        let expected = sorted([grid(20..=49, 20..=49), grid(20..=79, 50..=79)].concat());
        assert_eq!(drawn(&frame), expected);
    }

    #[test]
    fn pentagram_is_filled_even_odd() {
        let image = render(&test_scenes::fill(
            &test_scenes::pentagram(),
            InteriorStyle::Solid,
        ));
        // The inner pentagon, of radius 40 cos 72 / cos 36 = 15.3 px about
        // (50, 50), is crossed twice by the boundary: empty.
        assert_eq!(image.pixel(49, 49), BLACK);
        assert_eq!(image.pixel(52, 45), BLACK);
        // The top point reaches (50, 10): filled between there and the
        // inner pentagon.
        assert_eq!(image.pixel(49, 25), RED);
        assert_eq!(image.pixel(49, 12), RED);
        assert_eq!(image.pixel(49, 8), BLACK);
        // The lower right point, at 50 + 40 (cos -54, -sin -54) = (73.5, 82.4).
        assert_eq!(image.pixel(68, 74), RED);
        assert_eq!(image.pixel(90, 90), BLACK);
    }

    #[test]
    fn hollow_fill_draws_its_closed_boundary() {
        // Each side is a 1 px line on a pixel boundary, so it covers the
        // pixels before it (centres on its top or left edge): the ring of
        // pixels 24..=74 one pixel thick.
        let ring = sorted(
            (24..=74)
                .flat_map(|i| [(i, 24), (i, 74), (24, i), (74, i)])
                .collect(),
        );
        assert_eq!(ring.len(), 200);
        assert_eq!(
            drawn(&test_scenes::fill(&SQUARE, InteriorStyle::Hollow)),
            ring
        );
    }

    #[test]
    fn empty_fill_draws_nothing() {
        assert!(test_scenes::fill(&SQUARE, InteriorStyle::Empty)
            .vertices
            .is_empty());
    }

    #[test]
    fn short_fill_areas() {
        let two = [(0.25, 0.25), (0.75, 0.25)];
        assert!(test_scenes::fill(&two, InteriorStyle::Solid)
            .vertices
            .is_empty());
        // Hollow draws the one line it has: y = 75, x 24.5..75.5.
        assert_eq!(
            drawn(&test_scenes::fill(&two, InteriorStyle::Hollow)),
            grid(24..=74, 74..=74)
        );
        assert!(test_scenes::fill(&two[..1], InteriorStyle::Hollow)
            .vertices
            .is_empty());
    }

    #[test]
    fn fill_with_a_non_finite_point_draws_nothing() {
        let bad = [(0.25, 0.25), (f32::NAN, 0.25), (0.75, 0.75)];
        assert!(test_scenes::fill(&bad, InteriorStyle::Solid)
            .vertices
            .is_empty());
    }

    #[test]
    fn one_pixel_polyline_on_a_row_centre_covers_that_row() {
        // x 10..90 extended by 0.5 at both ends: centres 9.5 (a left edge,
        // covered) to 89.5; 90.5 is on the right edge, not covered.
        assert_eq!(drawn(&test_scenes::row_polyline()), grid(9..=89, 50..=50));
    }

    #[test]
    fn polyline_joins_have_no_gaps() {
        // Down from (20.5, 20.5) to (20.5, 60.5), then right to (60.5, 60.5),
        // 3 px wide: x 19..22 and y 19..62, then x 19..62 and y 59..62.
        let frame = scene(vec![item(
            Primitive::Polyline {
                points: points(&[(0.205, 0.795), (0.205, 0.395), (0.605, 0.395)]),
                linetype: 1,
                width: 3.0,
            },
            [1.0, 0.0, 0.0],
        )]);
        let expected = sorted([grid(19..=21, 19..=61), grid(19..=61, 59..=61)].concat());
        assert_eq!(drawn(&frame), expected);
    }

    #[test]
    fn polyline_width_is_at_least_one_pixel_and_zero_segments_vanish() {
        let line = |xy: &[(f32, f32)], width: f32| {
            scene(vec![item(
                Primitive::Polyline {
                    points: points(xy),
                    linetype: 1,
                    width,
                },
                [1.0, 0.0, 0.0],
            )])
        };
        assert_eq!(
            drawn(&line(&[(0.1, 0.495), (0.9, 0.495)], 0.1)),
            grid(9..=89, 50..=50)
        );
        assert!(line(&[(0.5, 0.5), (0.5, 0.5)], 3.0).vertices.is_empty());
        assert!(line(&[(0.5, 0.5)], 3.0).vertices.is_empty());
    }

    /// The pixels of marker `marker_type`, size 7 at (50.5, 50.5), relative
    /// to pixel (50, 50).
    fn marker_pixels(marker_type: i32) -> Vec<(i32, i32)> {
        drawn(&test_scenes::scaled_marker(marker_type))
            .into_iter()
            .map(|(x, y)| (x as i32 - 50, y as i32 - 50))
            .collect()
    }

    fn relative(mut pixels: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
        pixels.sort_by_key(|&(x, y)| (y, x));
        pixels.dedup();
        pixels
    }

    fn plus() -> Vec<(i32, i32)> {
        (-3..=3).flat_map(|k| [(k, 0), (0, k)]).collect()
    }

    fn cross() -> Vec<(i32, i32)> {
        (-3..=3).flat_map(|k| [(k, k), (k, -k)]).collect()
    }

    #[test]
    fn dot_marker_is_one_pixel() {
        assert_eq!(marker_pixels(1), [(0, 0)]);
    }

    #[test]
    fn plus_marker_is_unscaled_by_the_modelling_transform() {
        // Bars 7 px long, 1 px wide: 13 pixels, not the 35 px a scaled
        // marker would span.
        assert_eq!(marker_pixels(2), relative(plus()));
    }

    #[test]
    fn cross_marker_spans_the_square_of_its_size() {
        assert_eq!(marker_pixels(5), relative(cross()));
    }

    #[test]
    fn asterisk_is_plus_and_cross_and_unknown_types_draw_it() {
        let asterisk = relative([plus(), cross()].concat());
        assert_eq!(asterisk.len(), 25);
        assert_eq!(marker_pixels(3), asterisk);
        assert_eq!(marker_pixels(0), asterisk);
        assert_eq!(marker_pixels(9), asterisk);
    }

    #[test]
    fn circle_marker_is_a_ring() {
        // Radii 2.5 to 3.5: the centres 3 (4 pixels), sqrt 8 (4) and
        // sqrt 10 (8) away; sqrt 5 and sqrt 13 are outside the ring.
        let ring = relative(
            [(3, 0), (2, 2), (3, 1), (1, 3)]
                .into_iter()
                .flat_map(|(x, y)| [(x, y), (-y, x), (-x, -y), (y, -x)])
                .collect(),
        );
        assert_eq!(ring.len(), 16);
        assert_eq!(marker_pixels(4), ring);
    }

    #[test]
    fn circle_has_at_least_16_segments() {
        let frame = test_scenes::scaled_marker(4);
        assert_eq!(frame.vertices.len(), 16 * 6);
    }

    #[test]
    fn markers_at_each_point_in_the_item_colour() {
        let frame = scene(vec![item(
            Primitive::Polymarker {
                points: points(&[(0.105, 0.895), (0.505, 0.495), (f32::NAN, 0.5)]),
                marker_type: 1,
                size: 20.0,
            },
            [0.0, 1.0, 0.0],
        )]);
        assert_eq!(drawn(&frame), [(10, 10), (50, 50)]);
        assert_eq!(render(&frame).pixel(10, 10), [0, 255, 0, 255]);
    }

    #[test]
    fn later_items_are_drawn_over_earlier_ones() {
        let frame = scene(vec![
            item(
                Primitive::FillArea {
                    points: points(&SQUARE),
                    style: InteriorStyle::Solid,
                    style_index: 1,
                    pattern: None,
                    edge: None,
                },
                [1.0, 0.0, 0.0],
            ),
            item(
                Primitive::Polyline {
                    points: points(&[(0.1, 0.495), (0.9, 0.495)]),
                    linetype: 1,
                    width: 1.0,
                },
                [0.0, 0.0, 1.0],
            ),
        ]);
        let image = render(&frame);
        assert_eq!(image.pixel(50, 50), [0, 0, 255, 255]);
        assert_eq!(image.pixel(50, 49), RED);
    }

    const BLUE: [u8; 4] = [0, 0, 255, 255];
    const CYAN: [u8; 4] = [0, 255, 255, 255];

    /// A solid square from (lo, lo) to (hi, hi) at height `z`, with HLHSR
    /// identifier `hlhsr_id`.
    fn square_at(lo: f32, hi: f32, z: f32, rgb: [f32; 3], hlhsr_id: i32) -> DrawItem {
        let corners = [(lo, lo), (hi, lo), (hi, hi), (lo, hi)];
        let mut square = item(
            Primitive::FillArea {
                points: corners.iter().map(|&(x, y)| Vec3::new(x, y, z)).collect(),
                style: InteriorStyle::Solid,
                style_index: 1,
                pattern: None,
                edge: None,
            },
            rgb,
        );
        square.hlhsr_id = hlhsr_id;
        square
    }

    /// A near red square (0.1..0.6, z 0.8) and a far blue one (0.4..0.9,
    /// z 0.2), in `order`, drawn in HLHSR `mode`: the colour of pixel
    /// (50, 50), in both.
    fn overlap_pixel(mode: HlhsrMode, near_first: bool, far_hlhsr_id: i32) -> [u8; 4] {
        let near = square_at(0.1, 0.6, 0.8, [1.0, 0.0, 0.0], 1);
        let far = square_at(0.4, 0.9, 0.2, [0.0, 0.0, 1.0], far_hlhsr_id);
        let items = if near_first {
            vec![near, far]
        } else {
            vec![far, near]
        };
        let viewing = Viewing {
            hlhsr_mode: mode,
            ..Viewing::default()
        };
        render(&scene_with(items, viewing, 100, 100)).pixel(50, 50)
    }

    #[test]
    fn z_buffering_keeps_the_nearer_square_in_either_order() {
        assert_eq!(overlap_pixel(HlhsrMode::ZBuffer, true, 1), RED);
        assert_eq!(overlap_pixel(HlhsrMode::ZBuffer, false, 1), RED);
    }

    #[test]
    fn without_hlhsr_the_later_square_wins() {
        assert_eq!(overlap_pixel(HlhsrMode::None, true, 1), BLUE);
        assert_eq!(overlap_pixel(HlhsrMode::None, false, 1), RED);
    }

    #[test]
    fn an_hlhsr_identifier_off_square_is_drawn_over_regardless() {
        assert_eq!(overlap_pixel(HlhsrMode::ZBuffer, true, 0), BLUE);
    }

    #[test]
    fn vertices_carry_npc_depth_and_the_hlhsr_identifier() {
        let viewing = Viewing {
            hlhsr_mode: HlhsrMode::ZBuffer,
            ..Viewing::default()
        };
        let frame = scene_with(
            vec![
                square_at(0.1, 0.6, 0.75, [1.0, 0.0, 0.0], 1),
                square_at(0.4, 0.9, 0.25, [0.0, 0.0, 1.0], 0),
            ],
            viewing,
            100,
            100,
        );
        assert!(frame.hidden_surface_removal);
        // Each square is two triangles.
        assert_eq!(frame.vertices.len(), 12);
        for (k, vertex) in frame.vertices.iter().enumerate() {
            let expected = if k < 6 { (0.75, 1) } else { (0.25, 0) };
            assert_eq!(
                (vertex.depth, vertex.hidden_surface),
                expected,
                "vertex {k}"
            );
        }
        let painted = scene_with(vec![solid_square()], Viewing::default(), 100, 100);
        assert!(!painted.hidden_surface_removal);
    }

    #[test]
    fn a_tilted_area_and_a_line_get_the_depth_along_them() {
        // A square rising from z = 0 at x = 0.2 to z = 1 at x = 0.6, and a
        // polyline from (0.2, 0.8, 0) to (0.6, 0.8, 1): device x 20..60, so
        // depth is (x - 20) / 40 at every vertex.
        let tilted = item(
            Primitive::FillArea {
                points: [(0.2, 0.0), (0.6, 1.0), (0.6, 1.0), (0.2, 0.0)]
                    .iter()
                    .zip([0.2, 0.2, 0.6, 0.6])
                    .map(|(&(x, z), y)| Vec3::new(x, y, z))
                    .collect(),
                style: InteriorStyle::Solid,
                style_index: 1,
                pattern: None,
                edge: None,
            },
            [1.0, 0.0, 0.0],
        );
        let line = item(
            Primitive::Polyline {
                points: [Vec3::new(0.2, 0.8, 0.0), Vec3::new(0.6, 0.8, 1.0)]
                    .into_iter()
                    .collect(),
                linetype: 1,
                width: 1.0,
            },
            [0.0, 0.0, 1.0],
        );
        let frame = scene_with(vec![tilted, line], Viewing::default(), 100, 100);
        assert!(!frame.vertices.is_empty());
        for vertex in &frame.vertices {
            let x = vertex.position[0];
            let expected = ((x - 20.0) / 40.0).clamp(0.0, 1.0);
            assert!(
                (vertex.depth - expected).abs() < 1e-5,
                "depth {} at x {x}",
                vertex.depth
            );
        }
    }

    /// `items` drawn with `viewing` on a `width` x `height` surface.
    fn scene_with(items: Vec<DrawItem>, viewing: Viewing, width: u32, height: u32) -> Frame {
        tessellate(
            &DrawList {
                items,
                viewing,
                ..DrawList::default()
            },
            &Viewport { width, height },
            [0.0, 0.0, 0.0],
        )
    }

    fn solid_square() -> DrawItem {
        item(
            Primitive::FillArea {
                points: points(&SQUARE),
                style: InteriorStyle::Solid,
                style_index: 1,
                pattern: None,
                edge: None,
            },
            [1.0, 0.0, 0.0],
        )
    }

    fn matrix(rows: [[f32; 4]; 4]) -> Matrix4 {
        Matrix4 { rows }
    }

    /// A view that is the default but for `change`.
    fn view(change: impl FnOnce(&mut ViewRepresentation)) -> Viewing {
        let mut representation = ViewRepresentation::DEFAULT;
        change(&mut representation);
        Viewing {
            views: vec![(1, representation)],
            ..Viewing::default()
        }
    }

    fn in_view_1(mut item: DrawItem) -> DrawItem {
        item.view_index = 1;
        item
    }

    #[test]
    fn a_parallel_view_maps_the_square() {
        // Mapping: NPC = world / 2, so the square 0.25..0.75 is NPC
        // 0.125..0.375: pixels x 12.5..37.5, y 62.5..87.5 (y down).
        let viewing = view(|v| v.mapping = Matrix4::scaling(0.5, 0.5, 1.0));
        let frame = scene_with(vec![in_view_1(solid_square())], viewing.clone(), 100, 100);
        assert_eq!(drawn(&frame), grid(12..=36, 62..=86));
        // The same item in view 0 is not mapped.
        let frame = scene_with(vec![solid_square()], viewing, 100, 100);
        assert_eq!(drawn(&frame), grid(25..=74, 25..=74));
    }

    #[test]
    fn a_perspective_view_divides_by_depth() {
        // The orientation puts world z = 0 at n = -2; the mapping is
        // x = 0.5 + 0.5 u / -n, y likewise, z = 1 / -n. The square's x
        // 0.25..0.75 becomes 0.5625..0.6875: pixels 56.25..68.75, and y
        // likewise rows 100 - 68.75 = 31.25 to 43.75.
        let viewing = view(|v| {
            v.orientation = Matrix4::translation(0.0, 0.0, -2.0);
            v.mapping = matrix([
                [0.5, 0.0, -0.5, 0.0],
                [0.0, 0.5, -0.5, 0.0],
                [0.0, 0.0, 0.0, 1.0],
                [0.0, 0.0, -1.0, 0.0],
            ]);
        });
        let frame = scene_with(vec![in_view_1(solid_square())], viewing, 100, 100);
        assert_eq!(drawn(&frame), grid(56..=68, 31..=43));
    }

    #[test]
    fn view_clip_limits_clip_when_the_indicator_says_so() {
        let clipped = view(|v| v.clip_limits.x_max = 0.5);
        let frame = scene_with(vec![in_view_1(solid_square())], clipped, 100, 100);
        assert_eq!(drawn(&frame), grid(25..=49, 25..=74));
        let unclipped = view(|v| {
            v.clip_limits.x_max = 0.5;
            v.xy_clip = ClipIndicator::NoClip;
        });
        let frame = scene_with(vec![in_view_1(solid_square())], unclipped, 100, 100);
        assert_eq!(drawn(&frame), grid(25..=74, 25..=74));
        // Back clipping at z_min = 0.5 removes the square at z = 0.
        let behind = view(|v| v.clip_limits.z_min = 0.5);
        let frame = scene_with(vec![in_view_1(solid_square())], behind, 100, 100);
        assert!(frame.vertices.is_empty());
    }

    fn clipped(mut item: DrawItem, planes: Vec<Vec4>) -> DrawItem {
        item.clip = ClipVolume::from_planes(planes);
        item
    }

    /// World x >= 0.5.
    fn right_half() -> Vec<Vec4> {
        vec![Vec4::new(1.0, 0.0, 0.0, -0.5)]
    }

    #[test]
    fn modelling_clipping_cuts_fill_areas() {
        let frame = scene(vec![clipped(solid_square(), right_half())]);
        assert_eq!(drawn(&frame), grid(50..=74, 25..=74));
    }

    #[test]
    fn modelling_clipping_splits_polylines() {
        // Out along row 50 and back along row 70, clipped to x <= 0.5: two
        // pieces ending at x = 50 (their caps reach 50.5, not covering pixel
        // 50).
        let line = item(
            Primitive::Polyline {
                points: points(&[(0.1, 0.495), (0.9, 0.495), (0.9, 0.295), (0.1, 0.295)]),
                linetype: 1,
                width: 1.0,
            },
            [1.0, 0.0, 0.0],
        );
        let frame = scene(vec![clipped(line, vec![Vec4::new(-1.0, 0.0, 0.0, 0.5)])]);
        let expected = sorted([grid(9..=49, 50..=50), grid(9..=49, 70..=70)].concat());
        assert_eq!(drawn(&frame), expected);
    }

    #[test]
    fn modelling_clipping_keeps_or_removes_whole_markers() {
        let markers = item(
            Primitive::Polymarker {
                points: points(&[(0.255, 0.495), (0.755, 0.495)]),
                marker_type: 2,
                size: 7.0,
            },
            [1.0, 0.0, 0.0],
        );
        // The marker at x = 75.5 is kept whole, the one at 25.5 is gone.
        let frame = scene(vec![clipped(markers, right_half())]);
        let plus: Vec<(u32, u32)> = (72..=78)
            .map(|x| (x, 50))
            .chain((47..=53).map(|y| (75, y)))
            .collect();
        assert_eq!(drawn(&frame), sorted(plus));
    }

    #[test]
    fn the_unit_window_fills_the_lower_left_square_of_a_wide_surface() {
        // 200 x 100: the window maps to pixels x 0..100.
        let line = item(
            Primitive::Polyline {
                points: points(&[(0.5, 0.495), (1.5, 0.495)]),
                linetype: 1,
                width: 1.0,
            },
            [1.0, 0.0, 0.0],
        );
        let frame = scene_with(vec![solid_square(), line], Viewing::default(), 200, 100);
        let expected = sorted([grid(25..=74, 25..=74), grid(49..=99, 50..=50)].concat());
        assert_eq!(drawn(&frame), expected);
    }

    #[test]
    fn wide_lines_stop_at_the_window_edge() {
        // 9 px wide up to x = 99.9 of a 200 x 100 surface: the cap would
        // reach 104.4, the window ends at 100.
        let line = item(
            Primitive::Polyline {
                points: points(&[(0.5, 0.495), (0.999, 0.495)]),
                linetype: 1,
                width: 9.0,
            },
            [1.0, 0.0, 0.0],
        );
        let frame = scene_with(vec![line], Viewing::default(), 200, 100);
        let image = render(&frame);
        assert_eq!(image.pixel(99, 50), RED);
        assert_eq!(image.pixel(100, 50), BLACK);
        assert_eq!(image.pixel(99, 46), RED);
        assert_eq!(image.pixel(99, 55), BLACK);
    }

    #[test]
    fn window_and_viewport_place_the_picture() {
        // Viewport x 10..90, y 20..60 (device, y up), the unit window: scale
        // min(80, 40) = 40, so NPC 0.25..0.75 is device x 20..40, y 30..50,
        // that is pixel rows 100 - 50 = 50 to 70.
        let viewing = Viewing {
            viewport: Some(Limits3 {
                x_min: 10.0,
                x_max: 90.0,
                y_min: 20.0,
                y_max: 60.0,
                z_min: 0.0,
                z_max: 1.0,
            }),
            ..Viewing::default()
        };
        let frame = scene_with(vec![solid_square()], viewing.clone(), 100, 100);
        assert_eq!(drawn(&frame), grid(20..=39, 50..=69));
        // A window of NPC x 0.5..1, y 0.5..1 shows the square's top right
        // quarter, 0.5..0.75, twice as big: scale min(80 / 0.5, 40 / 0.5) =
        // 80, device x 10..30, y 20..40, rows 60..80.
        let zoomed = Viewing {
            window: Limits3 {
                x_min: 0.5,
                y_min: 0.5,
                ..Limits3::UNIT
            },
            ..viewing
        };
        let frame = scene_with(vec![solid_square()], zoomed, 100, 100);
        assert_eq!(drawn(&frame), grid(10..=29, 60..=79));
    }

    #[test]
    fn highlighted_items_are_drawn_in_the_inverse_colour() {
        let mut square = solid_square();
        square.highlighted = true;
        let image = render(&scene(vec![square]));
        assert_eq!(image.pixel(50, 50), CYAN);
    }

    fn edged_square(width: f32) -> DrawItem {
        item(
            Primitive::FillArea {
                points: points(&SQUARE),
                style: InteriorStyle::Solid,
                style_index: 1,
                pattern: None,
                edge: Some(Box::new(Edge {
                    edgetype: 1,
                    width,
                    colour: Colour {
                        index: Some(4),
                        rgb: [0.0, 0.0, 1.0],
                    },
                })),
            },
            [1.0, 0.0, 0.0],
        )
    }

    #[test]
    fn edges_are_drawn_over_the_interior() {
        // The left edge at x = 25, 3 px wide: x 23.5..26.5, pixels 23..=25.
        let image = render(&scene(vec![edged_square(3.0)]));
        assert_eq!(image.pixel(22, 50), BLACK);
        for x in 23..=25 {
            assert_eq!(image.pixel(x, 50), BLUE, "x = {x}");
        }
        assert_eq!(image.pixel(26, 50), RED);
        assert_eq!(image.pixel(50, 50), RED);
        // The top edge, rows 23..=25, and the corner closed by the cap.
        assert_eq!(image.pixel(50, 24), BLUE);
        assert_eq!(image.pixel(23, 23), BLUE);
        assert_eq!(image.pixel(76, 76), BLACK);
        assert_eq!(image.pixel(75, 75), BLUE);
    }

    #[test]
    fn highlighting_inverts_the_edge_colour_too() {
        let mut square = edged_square(3.0);
        square.highlighted = true;
        let image = render(&scene(vec![square]));
        assert_eq!(image.pixel(24, 50), [255, 255, 0, 255]);
        assert_eq!(image.pixel(50, 50), CYAN);
    }

    #[test]
    fn clipping_cuts_are_not_edges() {
        // Clipped to x >= 0.5: the cut at x = 50 has no edge; the top edge
        // runs from the cut to the right.
        let image = render(&scene(vec![clipped(edged_square(3.0), right_half())]));
        assert_eq!(image.pixel(50, 50), RED);
        assert_eq!(image.pixel(49, 50), BLACK);
        assert_eq!(image.pixel(60, 24), BLUE);
        assert_eq!(image.pixel(45, 24), BLACK);
    }

    fn rgb(rgb: [f32; 3]) -> Colour {
        Colour { index: None, rgb }
    }

    /// A red polyline of `linetype`, width 1, through device x `xs` on the
    /// centre of row 50.
    fn styled_line(linetype: i32, xs: &[f32]) -> Frame {
        let xy: Vec<(f32, f32)> = xs.iter().map(|&x| (x / 100.0, 0.495)).collect();
        scene(vec![item(
            Primitive::Polyline {
                points: points(&xy),
                linetype,
                width: 1.0,
            },
            [1.0, 0.0, 0.0],
        )])
    }

    fn row_50(spans: &[std::ops::RangeInclusive<u32>]) -> Vec<(u32, u32)> {
        sorted(
            spans
                .iter()
                .flat_map(|xs| grid(xs.clone(), 50..=50))
                .collect(),
        )
    }

    #[test]
    fn dashes_keep_their_phase_across_a_vertex() {
        // Dashed, 8 on and 4 off, from x 10 through a vertex at 15 to 30:
        // dashes 10..18 and 22..30 (pixels 10..=17, 22..=29). Restarting
        // at the vertex would light 15..23 instead.
        let frame = styled_line(2, &[10.0, 15.0, 30.0]);
        assert_eq!(drawn(&frame), row_50(&[10..=17, 22..=29]));
    }

    #[test]
    fn dotted_and_dash_dotted_lines() {
        // Dotted, 1 on and 3 off, x 10..30: dots at 10, 14, 18, 22, 26.
        let dots = row_50(&[10..=10, 14..=14, 18..=18, 22..=22, 26..=26]);
        assert_eq!(drawn(&styled_line(3, &[10.0, 30.0])), dots);
        // Dash-dotted, 8, 3, 1, 3, x 10..40: 10..18, 21..22, 25..33, 36..37.
        let dash_dots = row_50(&[10..=17, 21..=21, 25..=32, 36..=36]);
        assert_eq!(drawn(&styled_line(4, &[10.0, 40.0])), dash_dots);
    }

    fn square_ring(lo: f32, hi: f32) -> Vec<Vec3> {
        [(lo, lo), (hi, lo), (hi, hi), (lo, hi)]
            .iter()
            .map(|&(x, y)| Vec3::new(x, y, 0.0))
            .collect()
    }

    /// The square 0.25..0.75 with the hole 0.4..0.6, in `style`.
    fn square_with_hole(style: InteriorStyle, edge: Option<Box<Edge>>) -> DrawItem {
        item(
            Primitive::FillAreaSet {
                boundaries: Arc::new(Boundaries::new([
                    square_ring(0.25, 0.75),
                    square_ring(0.4, 0.6),
                ])),
                style,
                style_index: 1,
                pattern: None,
                edge,
            },
            [1.0, 0.0, 0.0],
        )
    }

    #[test]
    fn an_inner_boundary_makes_a_hole() {
        // Pixels 25..=74 less the hole's 40..=59.
        let frame = scene(vec![square_with_hole(InteriorStyle::Solid, None)]);
        let hole = grid(40..=59, 40..=59);
        let expected: Vec<(u32, u32)> = grid(25..=74, 25..=74)
            .into_iter()
            .filter(|p| !hole.contains(p))
            .collect();
        assert_eq!(drawn(&frame), expected);
    }

    #[test]
    fn hollow_sets_draw_every_boundary_and_edges_go_round_each() {
        let image = render(&scene(vec![square_with_hole(InteriorStyle::Hollow, None)]));
        // The outer ring at columns 24 and 74, the inner at 39 and 59.
        for x in [24, 39, 59, 74] {
            assert_eq!(image.pixel(x, 50), RED, "x = {x}");
        }
        assert_eq!(image.pixel(30, 50), BLACK);
        assert_eq!(image.pixel(50, 50), BLACK);
        let edge = Edge {
            edgetype: 1,
            width: 3.0,
            colour: rgb([0.0, 0.0, 1.0]),
        };
        let edged = square_with_hole(InteriorStyle::Solid, Some(Box::new(edge)));
        let image = render(&scene(vec![edged]));
        // The inner left edge at x = 40, 3 px wide: columns 38..=40.
        assert_eq!(image.pixel(37, 50), RED);
        assert_eq!(image.pixel(39, 50), BLUE);
        assert_eq!(image.pixel(41, 50), BLACK);
    }

    #[test]
    fn dashed_edges_carry_the_phase_round_the_corners() {
        // The square's first side runs along device y = 75 (row 74) from
        // x 25 to 75: dashes 25..33, 37..45, ... 73..75, that last going on
        // 6 px up the right side (column 74) to y = 69; a gap to 65, a dash
        // to 57.
        let mut square = edged_square(1.0);
        if let Primitive::FillArea {
            edge: Some(edge), ..
        } = &mut square.primitive
        {
            edge.edgetype = 2;
        }
        let image = render(&scene(vec![square]));
        assert_eq!(image.pixel(32, 74), BLUE);
        assert_eq!(image.pixel(33, 74), RED);
        assert_eq!(image.pixel(36, 74), RED);
        assert_eq!(image.pixel(37, 74), BLUE);
        assert_eq!(image.pixel(74, 70), BLUE);
        assert_eq!(image.pixel(74, 67), RED);
        assert_eq!(image.pixel(74, 60), BLUE);
    }

    const GREEN: [u8; 4] = [0, 255, 0, 255];
    const WHITE: [u8; 4] = [255, 255, 255, 255];

    /// A 2x2 pattern, cells 5 px, from the square's lower left corner:
    /// rows from the top red, green; blue, white.
    fn pattern_fill(cell: f32) -> PatternFill {
        PatternFill {
            origin: Vec3::new(0.25, 0.25, 0.0),
            width_end: Vec3::new(0.25 + 2.0 * cell, 0.25, 0.0),
            height_end: Vec3::new(0.25, 0.25 + 2.0 * cell, 0.0),
            columns: 2,
            rows: 2,
            colours: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0; 3]]
                .map(rgb)
                .into(),
        }
    }

    fn patterned_square(pattern: PatternFill) -> Frame {
        scene(vec![item(
            Primitive::FillArea {
                points: points(&SQUARE),
                style: InteriorStyle::Pattern,
                style_index: 1,
                pattern: Some(Box::new(pattern)),
                edge: None,
            },
            [1.0, 1.0, 0.0],
        )])
    }

    #[test]
    fn pattern_cells_repeat_from_the_reference_point() {
        // The pattern box's corner is device (25, 75); cells 5 px square,
        // cell (i, j) at x 25 + 5i.., rows 75 - 5(j + 1)..75 - 5j. The
        // bottom pattern row (j even) is blue, white; the top (j odd) red,
        // green.
        let image = render(&patterned_square(pattern_fill(0.05)));
        assert_eq!(image.pixel(27, 72), BLUE);
        assert_eq!(image.pixel(32, 72), WHITE);
        assert_eq!(image.pixel(27, 67), RED);
        assert_eq!(image.pixel(32, 67), GREEN);
        assert_eq!(image.pixel(37, 72), BLUE);
        assert_eq!(image.pixel(37, 62), BLUE);
        assert_eq!(image.pixel(72, 27), GREEN);
        assert_eq!(image.pixel(50, 80), BLACK);
    }

    #[test]
    fn too_many_pattern_cells_fill_in_the_first_colour() {
        // Cells of 0.01 px: far more than 65,536 over the square.
        let image = render(&patterned_square(pattern_fill(0.0001)));
        assert_eq!(image.pixel(50, 50), RED);
        assert_eq!(image.pixel(25, 25), RED);
        // A pattern with no area is filled the same way.
        let mut flat = pattern_fill(0.05);
        flat.height_end = flat.origin;
        assert_eq!(render(&patterned_square(flat)).pixel(50, 50), RED);
    }

    fn hatched_square(style_index: i32) -> Frame {
        scene(vec![item(
            Primitive::FillArea {
                points: points(&SQUARE),
                style: InteriorStyle::Hatch,
                style_index,
                pattern: None,
                edge: None,
            },
            [1.0, 0.0, 0.0],
        )])
    }

    #[test]
    fn hatch_lines_are_eight_pixels_apart_inside_the_area() {
        // Style 1: rows 32, 40, ..., 72 across the square's 25..=74.
        let rows = (32..=72)
            .step_by(8)
            .flat_map(|y| grid(25..=74, y..=y))
            .collect();
        assert_eq!(drawn(&hatched_square(1)), sorted(rows));
        let columns = (32..=72)
            .step_by(8)
            .flat_map(|x| grid(x..=x, 25..=74))
            .collect();
        assert_eq!(drawn(&hatched_square(2)), sorted(columns));
        // Style 3: pixels with x + y a multiple of 8; style 6 adds x - y.
        let image = render(&hatched_square(3));
        assert_eq!(image.pixel(40, 40), RED);
        assert_eq!(image.pixel(41, 40), BLACK);
        assert_eq!(image.pixel(45, 43), RED);
        let image = render(&hatched_square(6));
        assert_eq!(image.pixel(45, 43), RED);
        assert_eq!(image.pixel(43, 35), RED);
        assert_eq!(image.pixel(44, 35), BLACK);
    }

    #[test]
    fn a_cell_array_puts_each_colour_in_its_cell() {
        // P top left, R top right, Q bottom right: the first row is the
        // top one.
        let cells = item(
            Primitive::CellArray {
                corners: points(&[(0.25, 0.75), (0.75, 0.25), (0.75, 0.75)]),
                columns: 2,
                rows: 2,
                colours: Arc::new(
                    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0; 3]]
                        .map(rgb)
                        .to_vec(),
                ),
            },
            [1.0, 0.0, 0.0],
        );
        let frame = scene(vec![cells]);
        let image = render(&frame);
        assert_eq!(image.pixel(37, 37), RED);
        assert_eq!(image.pixel(62, 37), GREEN);
        assert_eq!(image.pixel(37, 62), BLUE);
        assert_eq!(image.pixel(62, 62), WHITE);
        assert_eq!(drawn(&frame), grid(25..=74, 25..=74));
    }

    #[test]
    fn a_recoloured_item_is_drawn_in_its_recolour_throughout() {
        const ORANGE_F: [f32; 3] = [1.0, 0.5, 0.0];
        // 0.5 x 255 = 127.5 rounds to 128.
        const ORANGE: [u8; 4] = [255, 128, 0, 255];
        // A highlighted red square with a blue edge, a cell array of four
        // colours and a marker: every vertex of each in orange.
        let mut square = edged_square(3.0);
        square.highlighted = true;
        let cells = item(
            Primitive::CellArray {
                corners: points(&[(0.0, 0.2), (0.2, 0.0), (0.2, 0.2)]),
                columns: 2,
                rows: 2,
                colours: Arc::new(
                    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0; 3]]
                        .map(rgb)
                        .to_vec(),
                ),
            },
            [1.0, 0.0, 0.0],
        );
        let marker = item(
            Primitive::Polymarker {
                points: points(&[(0.905, 0.905)]),
                marker_type: 2,
                size: 5.0,
            },
            [0.0, 1.0, 0.0],
        );
        let list = DrawList {
            items: vec![square, cells, marker],
            surfaces: vec![Surface {
                recolour: Some(ORANGE_F),
                ..Surface::default()
            }],
            ..DrawList::default()
        };
        let frame = tessellate(
            &list,
            &Viewport {
                width: 100,
                height: 100,
            },
            [0.0; 3],
        );
        assert!(!frame.vertices.is_empty());
        assert!(frame
            .vertices
            .iter()
            .all(|v| v.colour == [1.0, 0.5, 0.0, 1.0]));
        let image = render(&frame);
        // Interior (50, 50), left edge (24, 50), cells at (5, 95) and
        // (15, 85) (world (0.055, 0.045) and (0.155, 0.145)), marker centre
        // device (90.5, 90.5): pixel (90, 9).
        for (x, y) in [(50, 50), (24, 50), (5, 95), (15, 85), (90, 9)] {
            assert_eq!(image.pixel(x, y), ORANGE, "pixel ({x}, {y})");
        }

        // Beside it, an item without a recolour keeps its own colours.
        let frame = scene(vec![solid_square()]);
        assert!(frame
            .vertices
            .iter()
            .all(|v| v.colour == [1.0, 0.0, 0.0, 1.0]));
    }
}
