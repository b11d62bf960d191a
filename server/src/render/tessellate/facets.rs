//! Tessellation of the PHIGS PLUS primitives: facets with per-vertex
//! colours and normals, polylines with vertex colours, and NURBS curves
//! and surfaces (sampled by [`nurbs`](crate::render::nurbs)).
//!
//! Every area primitive goes through one function, [`Triangles::facet`]: a
//! planar facet of one or more boundaries (filled together even-odd), each
//! vertex with an optional colour and normal, the facet with an optional
//! colour and normal. A fill area 3 with data is one facet, a fill area set
//! one facet of several boundaries, a set of fill area sets one facet per
//! set, a triangle strip of `n` vertices the `n - 2` triangles `(i, i + 1,
//! i + 2)`, a quadrilateral mesh one facet per cell (its four corners in
//! order round it), a NURBS surface one facet per cell of its sample grid.
//!
//! Colours (the intrinsic colour lighting starts from):
//!
//! - Gouraud (interior shading method COLOUR): each vertex its vertex
//!   colour; without vertex colours the facet colour; without either, the
//!   interior colour. Colours are interpolated across the facet: linearly
//!   over each triangle (and clipping cuts interpolate them too).
//! - Flat (NONE): the facet in one colour: its facet colour, else its
//!   first vertex's colour, else the interior colour.
//!
//! The facet's geometric normal is its facet normal (transformed to world
//! coordinates by the inverse transpose of the composite modelling
//! transform) when given, else Newell's normal of its first boundary, whose
//! vertices run counter-clockwise about it. Lighting, face culling and
//! distinguishing and depth cueing are those of the item's
//! [`Shader`](crate::render::lighting::Shader): the colours above are what
//! [`Shader::shade_facet`](crate::render::lighting::Shader::shade_facet)
//! lights, with the vertex normals when given.
//!
//! Interior styles: SOLID fills; HOLLOW draws each clipped boundary as a
//! 1-pixel closed line in the facet's (interpolated) colours; EMPTY draws
//! nothing; PATTERN and HATCH draw as a fill area of the same boundaries
//! does (in the interior colour, the pattern or hatch over it). With the
//! edge flag ON, each facet's boundaries are drawn as closed lines of the
//! edge attributes (the edges of a strip or mesh are every triangle's or
//! cell's sides).
//!
//! Polyline sets with data: each polyline in its vertex colours, or the
//! polyline colour without them. With polyline shading method NONE each
//! segment is drawn in the colour of its first vertex; with COLOUR the
//! colours are interpolated along it (PHIGS PLUS; Open PHIGS documents the
//! same). Dashed linetypes keep their phase along each polyline; a dash
//! piece takes the colours of the points of the line it covers.
//!
//! NURBS curves are drawn as polylines through their samples, in the
//! polyline colour; NURBS surfaces as facets of their sample grid (vertex
//! normals from the grid's differences), in the interior colour, HOLLOW
//! drawing the surface's four boundary curves.

use std::cell::Cell;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use lyon_tessellation::geometry_builder::{BuffersBuilder, VertexBuffers};
use lyon_tessellation::math::point;
use lyon_tessellation::path::Path;
use lyon_tessellation::{FillOptions, FillRule, FillTessellator, FillVertex};
use phigs_protocol::{
    CurveApproximation, FillAreaSetData, InteriorStyle, PolylineShadingMethod, ShadingMethod,
    SurfaceApproximation, VertexData,
};

use super::{clip_to_side, flat, DepthPlane, Interior, Projection, Triangles, FILL_TOLERANCE};
use crate::css::plus::{NurbsCurve, NurbsSurface};
use crate::css::Boundaries;
use crate::render::clip::{self, Plane};
use crate::render::lighting::{FacetLight, Facing, SurfacePoint};
use crate::render::{linetype, nurbs};
use crate::traverse::{DrawItem, Edge, FacetShape, SurfaceCriteria};

/// One vertex of a facet, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
struct FacetVertex {
    world: Vec3,
    colour: Option<[f32; 3]>,
    normal: Option<Vec3>,
}

/// A point with a colour, as clipping carries it.
type Coloured = (Vec4, Vec3);

/// The composite modelling transform and its normal transform.
struct ModelToWorld {
    world_from_model: Mat4,
    normal_from_model: Mat3,
}

impl ModelToWorld {
    fn new(world_from_model: Mat4) -> Self {
        Self {
            world_from_model,
            normal_from_model: Mat3::from_mat4(world_from_model).inverse().transpose(),
        }
    }

    fn point(&self, p: [f32; 3]) -> Vec3 {
        self.world_from_model.project_point3(Vec3::from_array(p))
    }

    fn normal(&self, n: [f32; 3]) -> Option<Vec3> {
        let n = self.normal_from_model * Vec3::from_array(n);
        (n.is_finite() && n != Vec3::ZERO).then_some(n)
    }

    fn vertex(&self, data: &VertexData, i: usize) -> Option<FacetVertex> {
        let position = *data.positions.0.get(i)?;
        Some(FacetVertex {
            world: self.point(position),
            colour: data.colours.as_ref().and_then(|c| c.0.get(i)).copied(),
            normal: data
                .normals
                .as_ref()
                .and_then(|n| n.0.get(i))
                .and_then(|&n| self.normal(n)),
        })
    }

    fn ring(&self, data: &VertexData) -> Vec<FacetVertex> {
        (0..data.positions.len())
            .filter_map(|i| self.vertex(data, i))
            .collect()
    }
}

/// The Newell normal of `ring`, not normalised.
fn newell(ring: &[Vec3]) -> Vec3 {
    if ring.is_empty() {
        return Vec3::ZERO;
    }
    let centroid = ring.iter().copied().sum::<Vec3>() / ring.len() as f32;
    ring.iter()
        .zip(ring.iter().cycle().skip(1))
        .fold(Vec3::ZERO, |sum, (&p, &q)| {
            sum + (p - centroid).cross(q - centroid)
        })
}

/// Sutherland-Hodgman clipping of a polygon whose points carry colours.
fn clip_coloured_polygon(points: &[Coloured], planes: &[Plane]) -> Vec<Coloured> {
    let mut polygon = points.to_vec();
    for plane in planes {
        if polygon.is_empty() {
            break;
        }
        polygon = clip_to_side(&polygon, |&(h, _)| plane.distance(h));
    }
    polygon
}

/// The triangles lyon's fill tessellator makes of `rings` (device points
/// with colours) filled even-odd, each corner with its colour; none when
/// it fails.
fn lyon_fill(fill: &mut FillTessellator, rings: &[Vec<(Vec3, Vec3)>]) -> Vec<[(Vec2, Vec3); 3]> {
    let mut path = Path::builder_with_attributes(3);
    for ring in rings {
        let mut corners = ring.iter();
        if let Some((p, c)) = corners.next() {
            path.begin(point(p.x, p.y), &c.to_array());
            for (p, c) in corners {
                path.line_to(point(p.x, p.y), &c.to_array());
            }
            path.end(true);
        }
    }
    let path = path.build();
    let mut buffers: VertexBuffers<(Vec2, Vec3), u32> = VertexBuffers::new();
    let options = FillOptions::tolerance(FILL_TOLERANCE).with_fill_rule(FillRule::EvenOdd);
    let result = fill.tessellate_path(
        &path,
        &options,
        &mut BuffersBuilder::new(&mut buffers, |mut v: FillVertex| {
            let p = v.position();
            let c = v.interpolated_attributes();
            let colour = Vec3::new(
                c.first().copied().unwrap_or(0.0),
                c.get(1).copied().unwrap_or(0.0),
                c.get(2).copied().unwrap_or(0.0),
            );
            (Vec2::new(p.x, p.y), colour)
        }),
    );
    if let Err(error) = result {
        tracing::warn!(%error, "a facet could not be tessellated and is not drawn");
        return Vec::new();
    }
    let corner = |i: u32| {
        buffers
            .vertices
            .get(i as usize)
            .copied()
            .unwrap_or((Vec2::ZERO, Vec3::ZERO))
    };
    buffers
        .indices
        .chunks_exact(3)
        .map(|t| [corner(t[0]), corner(t[1]), corner(t[2])])
        .collect()
}

/// The two triangles lyon's fill tessellator makes of `ring` when it is a
/// strictly convex quadrilateral, not nearly degenerate, in device
/// coordinates: indices of its corners, in lyon's order, so that such a
/// quadrilateral (a mesh cell, most often) is filled exactly as lyon fills
/// it without a sweep. `None` for any other ring, which lyon fills.
///
/// Lyon sweeps the corners in order of y, then x. The diagonal joins the
/// first corner's neighbours when the opposite corner comes last, else
/// the first corner and the opposite one; the corners of each triangle
/// come in the order its monotone tessellator emits them (the test
/// `convex_quads_split_as_lyon_does` checks the table against lyon).
fn convex_quad_split(ring: &[(Vec3, Vec3)]) -> Option<[[usize; 3]; 2]> {
    let &[a, b, c, d] = ring else {
        return None;
    };
    let corners = [a, b, c, d].map(|(p, _)| p.truncate());
    let turns: [f32; 4] = std::array::from_fn(|k| {
        let (p, q, r) = (corners[k], corners[(k + 1) % 4], corners[(k + 2) % 4]);
        let (along, next) = (q - p, r - q);
        let turn = along.perp_dot(next);
        // Nearly straight corners (and short edges) are left to lyon.
        if turn.abs() > 1e-3 * along.length() * next.length() && along.length_squared() > 1e-6 {
            turn
        } else {
            f32::NAN
        }
    });
    // Thin quadrilaterals (a corner within a pixel of the line of an edge
    // it is not on) are left to lyon, which drops slivers of them.
    let thin = (0..4).any(|k| {
        let (p, q) = (corners[k], corners[(k + 1) % 4]);
        let length = p.distance(q);
        [2, 3]
            .iter()
            .any(|&j| (q - p).perp_dot(corners[(k + j) % 4] - p).abs() < length)
    });
    if thin {
        return None;
    }
    let counter_clockwise = if turns.iter().all(|&t| t > 0.0) {
        true
    } else if turns.iter().all(|&t| t < 0.0) {
        false
    } else {
        return None;
    };
    let mut order = [0, 1, 2, 3];
    order.sort_by(|&i, &j| {
        let (p, q) = (corners[i], corners[j]);
        p.y.partial_cmp(&q.y)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(p.x.partial_cmp(&q.x).unwrap_or(std::cmp::Ordering::Equal))
    });
    // Corners from the first swept: 0 first, 1 after it round the ring,
    // 2 opposite, 3 before it.
    let first = order[0];
    let from_first = order.map(|k| (k + 4 - first) % 4);
    let split = match (counter_clockwise, from_first) {
        (false, [0, 1, 2, 3]) => [[0, 1, 2], [0, 2, 3]],
        (false, [0, 1, 3, 2]) => [[0, 1, 3], [3, 1, 2]],
        (false, [0, 3, 1, 2]) => [[3, 0, 1], [3, 1, 2]],
        (false, [0, 3, 2, 1]) => [[3, 0, 2], [2, 0, 1]],
        (true, [0, 1, 2, 3]) => [[1, 0, 2], [2, 0, 3]],
        (true, [0, 1, 3, 2]) => [[1, 0, 3], [1, 3, 2]],
        (true, [0, 3, 1, 2]) => [[0, 3, 1], [1, 3, 2]],
        (true, [0, 3, 2, 1]) => [[0, 3, 2], [0, 2, 1]],
        _ => return None,
    };
    Some(split.map(|triangle| triangle.map(|k| (k + first) % 4)))
}

/// The parameter range `[t0, t1]` of the segment a-b inside every plane,
/// if any.
fn clip_segment(a: Vec4, b: Vec4, planes: &[Plane], range: [f32; 2]) -> Option<[f32; 2]> {
    let [mut t0, mut t1] = range;
    for plane in planes {
        let (da, db) = (plane.distance(a), plane.distance(b));
        if da < 0.0 && db < 0.0 {
            return None;
        }
        if da < 0.0 {
            t0 = t0.max(da / (da - db));
        } else if db < 0.0 {
            t1 = t1.min(da / (da - db));
        }
    }
    (t0 <= t1).then_some([t0, t1])
}

impl Projection<'_> {
    /// The visible runs of the polyline through world points with colours:
    /// device points (with depth) and their colours.
    fn coloured_polyline(&self, points: &[(Vec3, Vec3)]) -> Vec<Vec<(Vec3, Vec3)>> {
        let mut runs: Vec<Vec<(Vec3, Vec3)>> = Vec::new();
        let mut open = false;
        for pair in points.windows(2) {
            let (a, b) = (pair[0].0.extend(1.0), pair[1].0.extend(1.0));
            let world = clip_segment(a, b, &self.world_planes, [0.0, 1.0]);
            let (na, nb) = (self.to_npc(a), self.to_npc(b));
            let Some([t0, t1]) = world.and_then(|r| clip_segment(na, nb, &self.view.planes, r))
            else {
                open = false;
                continue;
            };
            let at = |t: f32| {
                let npc = na + (nb - na) * t;
                (
                    self.to_device3(npc),
                    pair[0].1 + (pair[1].1 - pair[0].1) * t,
                )
            };
            if !(open && t0 == 0.0) {
                runs.push(vec![at(t0)]);
            }
            if let Some(run) = runs.last_mut() {
                run.push(at(t1));
            }
            open = t1 == 1.0;
        }
        runs.retain(|run| run.len() >= 2 && run.iter().all(|(p, _)| p.is_finite()));
        runs
    }

    /// The visible part of the polygon with world corners and colours, in
    /// device coordinates (with depth).
    fn coloured_polygon(&self, ring: &[(Vec3, Vec3)]) -> Vec<(Vec3, Vec3)> {
        let inside = |&(p, _): &(Vec3, Vec3)| {
            let world = p.extend(1.0);
            clip::contains(&self.world_planes, world)
                && clip::contains(&self.view.planes, self.to_npc(world))
        };
        if ring.iter().all(inside) {
            return ring
                .iter()
                .map(|&(p, c)| (self.to_device3(self.to_npc(p.extend(1.0))), c))
                .collect();
        }
        let world: Vec<Coloured> = ring.iter().map(|&(p, c)| (p.extend(1.0), c)).collect();
        let inside = clip_coloured_polygon(&world, &self.world_planes);
        let npc: Vec<Coloured> = inside.iter().map(|&(p, c)| (self.to_npc(p), c)).collect();
        clip_coloured_polygon(&npc, &self.view.planes)
            .into_iter()
            .map(|(p, c)| (self.to_device3(p), c))
            .collect()
    }

    /// Whether the world `points` are all outside one modelling clipping
    /// plane, or, all inside those, all outside one view clipping plane:
    /// then clipping leaves nothing of a polygon or polyline through them.
    /// (Where modelling clipping cuts corners off, the view planes are not
    /// tried: they clip the new corners, not these.)
    fn wholly_outside(&self, points: impl Iterator<Item = Vec3> + Clone) -> bool {
        let outside = |plane: &Plane, p: Vec4| !clip::contains(std::slice::from_ref(plane), p);
        let world = points.map(|p| p.extend(1.0));
        if self
            .world_planes
            .iter()
            .any(|plane| world.clone().all(|p| outside(plane, p)))
        {
            return true;
        }
        world.clone().all(|p| clip::contains(&self.world_planes, p))
            && self
                .view
                .planes
                .iter()
                .any(|plane| world.clone().all(|p| outside(plane, self.to_npc(p))))
    }

    /// Device point of a modelling point, unclipped.
    fn device_of(&self, world_from_model: Mat4, p: [f32; 3]) -> Vec2 {
        let world = world_from_model.project_point3(Vec3::from_array(p));
        self.to_device(self.to_npc(world.extend(1.0)))
    }
}

/// The device length of the polyline through `points`; 0 when not finite.
fn device_length(points: &[Vec2]) -> f32 {
    let length: f32 = points.windows(2).map(|p| p[0].distance(p[1])).sum();
    if length.is_finite() {
        length
    } else {
        0.0
    }
}

impl Triangles {
    /// A PHIGS PLUS area primitive: its facets, each through
    /// [`Triangles::facet`].
    pub(super) fn facets(
        &mut self,
        shape: &FacetShape,
        interior: &Interior,
        edge: Option<&Edge>,
        item: &DrawItem,
        world_from_model: Mat4,
        projection: &Projection,
    ) {
        let model = ModelToWorld::new(world_from_model);
        let set = |this: &mut Self, set: &FillAreaSetData| {
            let rings: Vec<Vec<FacetVertex>> =
                set.boundaries.iter().map(|b| model.ring(b)).collect();
            let rings: Vec<&[FacetVertex]> = rings.iter().map(Vec::as_slice).collect();
            let facet = Facet {
                rings: &rings,
                colour: set.facet_colour,
                normal: set.facet_normal.and_then(|n| model.normal(n)),
                shared: None,
            };
            this.facet(&facet, interior, edge, item, world_from_model, projection);
        };
        match shape {
            FacetShape::FillArea(data) | FacetShape::FillAreaSet(data) => set(self, data),
            FacetShape::SetOfFillAreaSets(sets) => {
                for data in sets.iter() {
                    set(self, data);
                }
            }
            FacetShape::TriangleStrip(strip) => {
                let vertices = model.ring(&strip.vertices);
                let lit = SharedLighting::new(vertices.len());
                for i in 0..vertices.len().saturating_sub(2) {
                    // Odd triangles are turned round, so that every
                    // triangle of the strip runs the way its first does.
                    let corners = if i % 2 == 0 {
                        [i, i + 1, i + 2]
                    } else {
                        [i + 1, i, i + 2]
                    };
                    let ring = corners.map(|k| vertices[k]);
                    let facet = Facet {
                        rings: &[&ring],
                        colour: strip
                            .facets
                            .colours
                            .as_ref()
                            .and_then(|c| c.0.get(i))
                            .copied(),
                        normal: strip
                            .facets
                            .normals
                            .as_ref()
                            .and_then(|n| n.0.get(i))
                            .and_then(|&n| model.normal(n)),
                        shared: Some((&corners, &lit)),
                    };
                    self.facet(&facet, interior, edge, item, world_from_model, projection);
                }
            }
            FacetShape::QuadMesh(mesh) => {
                let vertices = model.ring(&mesh.vertices);
                let (columns, rows) = (mesh.columns as usize, mesh.rows as usize);
                if vertices.len() != columns * rows {
                    return;
                }
                let lit = SharedLighting::new(vertices.len());
                for row in 0..rows.saturating_sub(1) {
                    for column in 0..columns.saturating_sub(1) {
                        let cell = row * (columns - 1) + column;
                        let index = |r: usize, c: usize| r * columns + c;
                        let corners = [
                            index(row, column),
                            index(row, column + 1),
                            index(row + 1, column + 1),
                            index(row + 1, column),
                        ];
                        let ring = corners.map(|k| vertices[k]);
                        let facet = Facet {
                            rings: &[&ring],
                            colour: mesh
                                .facets
                                .colours
                                .as_ref()
                                .and_then(|c| c.0.get(cell))
                                .copied(),
                            normal: mesh
                                .facets
                                .normals
                                .as_ref()
                                .and_then(|n| n.0.get(cell))
                                .and_then(|&n| model.normal(n)),
                            shared: Some((&corners, &lit)),
                        };
                        self.facet(&facet, interior, edge, item, world_from_model, projection);
                    }
                }
            }
        }
    }

    /// One planar facet (see the module docs).
    fn facet(
        &mut self,
        facet: &Facet,
        interior: &Interior,
        edge: Option<&Edge>,
        item: &DrawItem,
        world_from_model: Mat4,
        projection: &Projection,
    ) {
        let nonempty: Vec<&[FacetVertex]>;
        let rings = if facet.rings.iter().all(|ring| !ring.is_empty()) {
            facet.rings
        } else {
            nonempty = facet
                .rings
                .iter()
                .copied()
                .filter(|ring| !ring.is_empty())
                .collect();
            &nonempty
        };
        let Some(first) = rings.iter().find(|ring| ring.len() >= 3) else {
            return;
        };
        if matches!(
            interior.style,
            InteriorStyle::Pattern | InteriorStyle::Hatch
        ) {
            let world: Vec<Vec<Vec4>> = rings
                .iter()
                .map(|ring| ring.iter().map(|v| v.world.extend(1.0)).collect())
                .collect();
            let world: Vec<&[Vec4]> = world.iter().map(Vec::as_slice).collect();
            self.area(&world, interior, edge, item, world_from_model, projection);
            return;
        }
        let positions: Vec<Vec3> = first.iter().map(|v| v.world).collect();
        let normal = facet
            .normal
            .unwrap_or_else(|| newell(&positions))
            .normalize_or_zero();
        let centroid = positions.iter().copied().sum::<Vec3>() / positions.len() as f32;
        let facing = if normal == Vec3::ZERO {
            Facing::Front
        } else {
            self.shader.facing(centroid, normal)
        };
        if self.shader.culls(facing) {
            return;
        }
        let (side, reversed) = self.shader.side(facing);
        let shading = side.shading;
        let style = if reversed {
            self.back_style
        } else {
            interior.style
        };
        let lit_normal = if normal == Vec3::ZERO {
            Vec3::Z
        } else {
            normal
        };
        let flat_colour = facet
            .colour
            .or_else(|| first.first().and_then(|v| v.colour));
        let vertices = || rings.iter().flat_map(|ring| ring.iter());
        let centroid = vertices().map(|v| v.world).sum::<Vec3>() / vertices().count() as f32;
        let Some(light) = self.shader.light_facet(centroid, lit_normal) else {
            return;
        };
        if projection.wholly_outside(vertices().map(|v| v.world)) {
            if !matches!(style, InteriorStyle::Empty | InteriorStyle::Hollow) {
                // The depth that filling nothing leaves.
                self.depth = DepthPlane::fit(&[]);
            }
        } else {
            let colours = self.lit_colours(facet, rings, (shading, flat_colour), &light);
            self.facet_interior(rings, colours, style, projection);
        }
        if let Some(edge) = edge {
            self.set_colour(&edge.colour, item.highlighted);
            for ring in rings {
                let mut boundary: Vec<Vec4> = ring.iter().map(|v| v.world.extend(1.0)).collect();
                if boundary.len() >= 3 {
                    boundary.push(boundary[0]);
                }
                for piece in projection.polyline(&boundary) {
                    self.styled_polyline(&piece, edge.edgetype, edge.width.max(1.0));
                }
            }
        }
    }

    /// The interior of a facet whose boundaries `rings` have vertices lit
    /// in `colours` (in order), drawn in `style` (not PATTERN or HATCH).
    fn facet_interior(
        &mut self,
        rings: &[&[FacetVertex]],
        colours: Vec<Vec3>,
        style: InteriorStyle,
        projection: &Projection,
    ) {
        let mut colours = colours.into_iter();
        let coloured: Vec<Vec<(Vec3, Vec3)>> = rings
            .iter()
            .map(|ring| {
                ring.iter()
                    .map(|v| (v.world, colours.next().unwrap_or(Vec3::ONE)))
                    .collect()
            })
            .collect();
        match style {
            InteriorStyle::Empty => {}
            InteriorStyle::Hollow => {
                for ring in &coloured {
                    let mut closed = ring.clone();
                    if closed.len() >= 3 {
                        closed.push(closed[0]);
                    }
                    for run in projection.coloured_polyline(&closed) {
                        self.coloured_line(&run, 1, 1.0, true);
                    }
                }
            }
            _ => {
                let device: Vec<Vec<(Vec3, Vec3)>> = coloured
                    .iter()
                    .map(|ring| projection.coloured_polygon(ring))
                    .filter(|ring| ring.len() >= 3)
                    .collect();
                let depth_rings: Vec<Vec<Vec3>> = device
                    .iter()
                    .map(|ring| ring.iter().map(|&(p, _)| p).collect())
                    .collect();
                self.depth = DepthPlane::fit(&depth_rings);
                self.coloured_fill(&device);
            }
        }
    }

    /// The colours of the vertices of `rings` (the facet's boundaries, none
    /// empty), in order, lit as `light` says:
    /// [`Shader::shade_facet`](crate::render::lighting::Shader::shade_facet)
    /// of its vertices with their intrinsic colours for `shading` (the flat
    /// colour the facet's, else its first vertex's), a mesh's vertices lit
    /// once for all the cells that share them.
    fn lit_colours(
        &self,
        facet: &Facet,
        rings: &[&[FacetVertex]],
        (shading, flat_colour): (ShadingMethod, Option<[f32; 3]>),
        light: &FacetLight,
    ) -> Vec<Vec3> {
        let vertices = || rings.iter().flat_map(|ring| ring.iter());
        let count = vertices().count();
        let point = |v: &FacetVertex| SurfacePoint {
            world: v.world,
            normal: v.normal,
            colour: match shading {
                ShadingMethod::Colour => v.colour.or(facet.colour),
                ShadingMethod::None => flat_colour,
            },
        };
        if light.side().shading == ShadingMethod::None {
            let points: Vec<SurfacePoint> = vertices().map(point).collect();
            let colour = Vec3::from_array(self.shader.shade_flat(light, &points));
            return vec![colour; count];
        }
        // A vertex lit the same in every cell: its own normal, and its own
        // colour or the side's.
        let shareable = |v: &FacetVertex| {
            v.normal.is_some_and(|n| n.try_normalize().is_some())
                && shading == ShadingMethod::Colour
                && (v.colour.is_some() || facet.colour.is_none())
        };
        let side = usize::from(light.reversed());
        vertices()
            .enumerate()
            .map(|(k, v)| {
                let shared = facet
                    .shared
                    .filter(|_| shareable(v))
                    .and_then(|(corners, lit)| lit.lit.get(*corners.get(k)?));
                let Some(slot) = shared else {
                    return self.shader.shade_vertex(light, &point(v));
                };
                let mut colours = slot.get();
                let colour = *colours[side]
                    .get_or_insert_with(|| self.shader.shade_vertex(light, &point(v)));
                slot.set(colours);
                colour
            })
            .map(Vec3::from_array)
            .collect()
    }

    /// Fills `rings` (device points with colours) even-odd with
    /// [`Triangles::coloured_triangle`]s, each corner in its colour.
    fn coloured_fill(&mut self, rings: &[Vec<(Vec3, Vec3)>]) {
        if !rings
            .iter()
            .flatten()
            .all(|(p, c)| p.is_finite() && c.is_finite())
        {
            return;
        }
        if let [ring] = rings {
            let corner = |k: usize| (ring[k].0.truncate(), ring[k].1);
            if ring.len() == 3 {
                self.coloured_triangle([0, 1, 2].map(corner));
                return;
            }
            if let Some(split) = convex_quad_split(ring) {
                for triangle in split {
                    self.coloured_triangle(triangle.map(corner));
                }
                return;
            }
        }
        for triangle in lyon_fill(&mut self.fill, rings) {
            self.coloured_triangle(triangle);
        }
    }

    /// A triangle whose corners have their own colours, at the depth of
    /// the triangles to come; colours are interpolated linearly inside it
    /// (and where the scissor cuts it), then depth cued and highlighted as
    /// every colour is.
    fn coloured_triangle(&mut self, corners: [(Vec2, Vec3); 3]) {
        let positions = corners.map(|(p, _)| p);
        if !positions.iter().all(|p| p.is_finite()) {
            return;
        }
        let [a, b, c] = positions;
        let area = (b - a).perp_dot(c - a);
        let colour_at = |p: Vec2| {
            if area == 0.0 || !area.is_finite() {
                return corners[0].1;
            }
            let wb = (p - a).perp_dot(c - a) / area;
            let wc = (b - a).perp_dot(p - a) / area;
            corners[0].1 * (1.0 - wb - wc) + corners[1].1 * wb + corners[2].1 * wc
        };
        let saved = self.colour;
        let vertex = |this: &mut Self, p: Vec2| {
            let [r, g, b] = colour_at(p).to_array();
            this.colour = [r, g, b, 1.0];
            let z = this.depth.at(p);
            let vertex = super::DeviceVertex {
                position: p.to_array(),
                depth: z,
                colour: this.vertex_colour(p, z),
                hidden_surface: this.hidden_surface,
            };
            this.vertices.push(vertex);
        };
        match self.scissor {
            Some(rect) if !positions.iter().all(|&p| rect.contains(p)) => {
                let polygon = rect.clip_triangle(positions);
                for k in 1..polygon.len().saturating_sub(1) {
                    for p in [polygon[0], polygon[k], polygon[k + 1]] {
                        vertex(self, p);
                    }
                }
            }
            _ => {
                for p in positions {
                    vertex(self, p);
                }
            }
        }
        self.colour = saved;
    }

    /// A visible run of a line (device points with depth and colours),
    /// `width` pixels wide in `linetype`; `interpolate` says whether colours
    /// vary along each segment or each segment takes its first point's.
    fn coloured_line(
        &mut self,
        run: &[(Vec3, Vec3)],
        linetype: i32,
        width: f32,
        interpolate: bool,
    ) {
        let colour_of = |k: usize, t: f32| {
            let (from, to) = (run[k].1, run[(k + 1).min(run.len() - 1)].1);
            if interpolate {
                from + (to - from) * t
            } else {
                from
            }
        };
        let points: Vec<Vec3> = run.iter().map(|&(p, _)| p).collect();
        let Some(pattern) = linetype::dash_pattern(linetype) else {
            for (k, segment) in points.windows(2).enumerate() {
                self.depth = DepthPlane::fit(&[segment.to_vec()]);
                let (p0, p1) = (segment[0].truncate(), segment[1].truncate());
                self.coloured_bar(p0, p1, width, [colour_of(k, 0.0), colour_of(k, 1.0)]);
            }
            return;
        };
        // Where a device point lies along the run: its segment and the
        // fraction of the way along it.
        let device = flat(&points);
        let locate = |p: Vec2| {
            let mut best = (0, 0.0, f32::INFINITY);
            for (k, segment) in device.windows(2).enumerate() {
                let along = segment[1] - segment[0];
                let length_squared = along.length_squared();
                let t = if length_squared > 0.0 {
                    ((p - segment[0]).dot(along) / length_squared).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let distance = p.distance_squared(segment[0] + along * t);
                if distance < best.2 {
                    best = (k, t, distance);
                }
            }
            colour_of(best.0, best.1)
        };
        self.depth = DepthPlane::fit(std::slice::from_ref(&points));
        for dash in linetype::dashes(&device, pattern, width) {
            for segment in dash.windows(2) {
                let colours = [locate(segment[0]), locate(segment[1])];
                self.coloured_bar(segment[0], segment[1], width, colours);
            }
        }
    }

    /// A bar `width` wide on the segment p0-p1 with square caps, its ends
    /// in `colours`.
    fn coloured_bar(&mut self, p0: Vec2, p1: Vec2, width: f32, colours: [Vec3; 2]) {
        let length = p0.distance(p1);
        if !length.is_finite() || length <= 0.0 {
            return;
        }
        let along = (p1 - p0) / length;
        let across = along.perp() * (width / 2.0);
        let (a, b) = (p0 - along * (width / 2.0), p1 + along * (width / 2.0));
        let [c0, c1] = colours;
        self.coloured_triangle([(a + across, c0), (b + across, c1), (b - across, c1)]);
        self.coloured_triangle([(a + across, c0), (b - across, c1), (a - across, c0)]);
    }

    /// A polyline set with data: each polyline clipped and drawn in its
    /// vertex colours (or the item's colour).
    pub(super) fn polyline_set(
        &mut self,
        lines: &Boundaries,
        colours: Option<&[[f32; 3]]>,
        (linetype, width, shading): (i32, f32, PolylineShadingMethod),
        world_from_model: Mat4,
        projection: &Projection,
    ) {
        let [r, g, b, _] = self.colour;
        let base = Vec3::new(r, g, b);
        let mut start = 0;
        for line in lines.iter() {
            let points: Vec<(Vec3, Vec3)> = line
                .iter()
                .enumerate()
                .map(|(k, &p)| {
                    let colour = colours
                        .and_then(|c| c.get(start + k))
                        .map_or(base, |&c| Vec3::from_array(c));
                    (world_from_model.project_point3(p), colour)
                })
                .collect();
            start += line.len();
            let interpolate = shading == PolylineShadingMethod::Colour;
            for run in projection.coloured_polyline(&points) {
                self.coloured_line(&run, linetype, width.max(1.0), interpolate);
            }
        }
    }

    /// A NURBS curve, sampled as its approximation criteria say, drawn as
    /// a polyline in the item's colour.
    pub(super) fn nurbs_curve(
        &mut self,
        curve: &NurbsCurve,
        (kind, value): (CurveApproximation, f32),
        (linetype, width): (i32, f32),
        world_from_model: Mat4,
        projection: &Projection,
    ) {
        let order = curve.order as usize;
        let points = nurbs::homogeneous(&curve.control_points.0, curve.weights.as_deref());
        let steps = match kind {
            CurveApproximation::ConstantParametricBetweenKnots => nurbs::Steps::PerSpan(value),
            CurveApproximation::ChordalSizeDevice => nurbs::Steps::Chordal(value),
            CurveApproximation::WorkstationDependent => {
                nurbs::Steps::Chordal(nurbs::WORKSTATION_CHORDAL_SIZE)
            }
        };
        let span_length = |span: usize| {
            let device: Vec<Vec2> = (span + 1 - order..=span)
                .filter_map(|i| curve.control_points.0.get(i))
                .map(|&p| projection.device_of(world_from_model, p))
                .collect();
            device_length(&device)
        };
        let samples = nurbs::samples(
            order,
            &curve.knots,
            curve.parameter_range,
            steps,
            span_length,
        );
        let world: Vec<Vec4> = samples
            .iter()
            .filter_map(|&t| nurbs::curve_point(order, &curve.knots, &points, t))
            .filter_map(nurbs::project)
            .map(|p| world_from_model.project_point3(p).extend(1.0))
            .collect();
        for piece in projection.polyline(&world) {
            self.styled_polyline(&piece, linetype, width.max(1.0));
        }
    }

    /// A NURBS surface, sampled on a grid as its approximation criteria
    /// say, drawn as facets in the interior colour (HOLLOW: its four
    /// boundary curves).
    pub(super) fn nurbs_surface(
        &mut self,
        surface: &NurbsSurface,
        criteria: &SurfaceCriteria,
        style: InteriorStyle,
        item: &DrawItem,
        world_from_model: Mat4,
        projection: &Projection,
    ) {
        let orders = surface.orders.map(|k| k as usize);
        let (columns, rows) = (surface.columns as usize, surface.rows as usize);
        let points = nurbs::homogeneous(&surface.control_points.0, surface.weights.as_deref());
        let knots = [surface.u_knots.as_slice(), surface.v_knots.as_slice()];
        let control = |column: usize, row: usize| {
            surface
                .control_points
                .0
                .get(row * columns + column)
                .map(|&p| projection.device_of(world_from_model, p))
        };
        // The longest device length of a span's control polygon along u
        // (over every row), or along v (over every column).
        let u_length = |span: usize| {
            (0..rows)
                .map(|row| {
                    let device: Vec<Vec2> = (span + 1 - orders[0]..=span)
                        .filter_map(|c| control(c, row))
                        .collect();
                    device_length(&device)
                })
                .fold(0.0, f32::max)
        };
        let v_length = |span: usize| {
            (0..columns)
                .map(|column| {
                    let device: Vec<Vec2> = (span + 1 - orders[1]..=span)
                        .filter_map(|r| control(column, r))
                        .collect();
                    device_length(&device)
                })
                .fold(0.0, f32::max)
        };
        let steps = |value: f32| match criteria.kind {
            SurfaceApproximation::ConstantParametricBetweenKnots => nurbs::Steps::PerSpan(value),
            SurfaceApproximation::ChordalSizeDevice => nurbs::Steps::Chordal(value),
            SurfaceApproximation::WorkstationDependent => {
                nurbs::Steps::Chordal(nurbs::WORKSTATION_CHORDAL_SIZE * 4.0)
            }
        };
        let range =
            |k: usize, order: usize, count: usize| [knots[k].get(order - 1), knots[k].get(count)];
        let ([Some(&u0), Some(&u1)], [Some(&v0), Some(&v1)]) =
            (range(0, orders[0], columns), range(1, orders[1], rows))
        else {
            return;
        };
        let us = nurbs::samples(
            orders[0],
            knots[0],
            [u0, u1],
            steps(criteria.values[0]),
            u_length,
        );
        let vs = nurbs::samples(
            orders[1],
            knots[1],
            [v0, v1],
            steps(criteria.values[1]),
            v_length,
        );
        // Keep the grid within bounds: at most MAX_STEPS samples in all
        // along each direction, and a million grid points.
        let limit = (1_000_000 / us.len().max(1)).max(2);
        let vs: Vec<f32> = if vs.len() > limit {
            (0..limit)
                .map(|i| v0 + (v1 - v0) * i as f32 / (limit - 1) as f32)
                .collect()
        } else {
            vs
        };
        let grid: Vec<Option<Vec3>> = vs
            .iter()
            .flat_map(|&v| us.iter().map(move |&u| [u, v]))
            .map(|uv| {
                nurbs::surface_point(orders, knots, columns, &points, uv)
                    .and_then(nurbs::project)
                    .map(|p| world_from_model.project_point3(p))
            })
            .collect();
        let (nu, nv) = (us.len(), vs.len());
        let at = |i: usize, j: usize| grid.get(j * nu + i).copied().flatten();
        if style == InteriorStyle::Hollow {
            let boundaries: [Vec<Option<Vec3>>; 4] = [
                (0..nu).map(|i| at(i, 0)).collect(),
                (0..nv).map(|j| at(nu - 1, j)).collect(),
                (0..nu).rev().map(|i| at(i, nv - 1)).collect(),
                (0..nv).rev().map(|j| at(0, j)).collect(),
            ];
            for boundary in boundaries {
                let world: Vec<Vec4> = boundary
                    .into_iter()
                    .flatten()
                    .map(|p| p.extend(1.0))
                    .collect();
                for piece in projection.polyline(&world) {
                    self.polyline(&piece, 1.0);
                }
            }
            return;
        }
        let normal_at = |i: usize, j: usize| {
            let du = at((i + 1).min(nu - 1), j)? - at(i.saturating_sub(1), j)?;
            let dv = at(i, (j + 1).min(nv - 1))? - at(i, j.saturating_sub(1))?;
            let n = du.cross(dv);
            (n.is_finite() && n != Vec3::ZERO).then_some(n)
        };
        let vertex = |i: usize, j: usize| {
            Some(FacetVertex {
                world: at(i, j)?,
                colour: None,
                normal: normal_at(i, j),
            })
        };
        let interior = Interior {
            style,
            style_index: 1,
            pattern: None,
        };
        for j in 0..nv.saturating_sub(1) {
            for i in 0..nu.saturating_sub(1) {
                let corners = [
                    vertex(i, j),
                    vertex(i + 1, j),
                    vertex(i + 1, j + 1),
                    vertex(i, j + 1),
                ];
                let ring: Vec<FacetVertex> = corners.into_iter().flatten().collect();
                if ring.len() < 3 {
                    continue;
                }
                let facet = Facet {
                    rings: &[&ring],
                    colour: None,
                    normal: None,
                    shared: None,
                };
                self.facet(&facet, &interior, None, item, world_from_model, projection);
            }
        }
    }
}

/// A planar facet: its boundaries and its own colour and normal.
struct Facet<'a> {
    rings: &'a [&'a [FacetVertex]],
    colour: Option<[f32; 3]>,
    /// World coordinates.
    normal: Option<Vec3>,
    /// For a cell of a mesh (one boundary): where its corners are among
    /// the mesh's vertices, and the mesh's lit vertex colours.
    shared: Option<(&'a [usize], &'a SharedLighting)>,
}

/// The Gouraud colours of a mesh's vertices, each lit once for every cell
/// that shares it. A vertex with its own normal and a colour that is not
/// the cell's is lit the same in every cell that is drawn with the same
/// side ([`Shader::shade_vertex`](crate::render::lighting::Shader::shade_vertex)).
struct SharedLighting {
    /// Per vertex: its colour lit on a front face (or an undistinguished
    /// back face), and on a distinguished back face.
    lit: Vec<Cell<[Option<[f32; 3]>; 2]>>,
}

impl SharedLighting {
    fn new(vertices: usize) -> Self {
        Self {
            lit: vec![Cell::new([None; 2]); vertices],
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn clipping_a_coloured_polygon_interpolates_its_colours() {
        // The square 0..2 x 0..2, red on the left, blue on the right,
        // clipped to x <= 1: the new corners at x = 1 are the average.
        let red = Vec3::X;
        let blue = Vec3::Z;
        let square = [
            (Vec4::new(0.0, 0.0, 0.0, 1.0), red),
            (Vec4::new(2.0, 0.0, 0.0, 1.0), blue),
            (Vec4::new(2.0, 2.0, 0.0, 1.0), blue),
            (Vec4::new(0.0, 2.0, 0.0, 1.0), red),
        ];
        let keep_left = Plane::linear(Vec4::new(-1.0, 0.0, 0.0, 1.0));
        let clipped = clip_coloured_polygon(&square, &[keep_left]);
        assert_eq!(clipped.len(), 4);
        for (p, c) in clipped {
            if p.x == 1.0 {
                assert_eq!(c, Vec3::new(0.5, 0.0, 0.5));
            } else {
                assert_eq!(c, red);
            }
        }
    }

    #[test]
    fn convex_quads_split_as_lyon_does() {
        let mut seed = 7_u64;
        let mut random = move || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 40) as f32 / (1_u64 << 24) as f32
        };
        let mut fill = FillTessellator::new();
        let mut split = 0;
        for case in 0..40_000 {
            // Corners round an ellipse either way, or anywhere on a small
            // integer grid (ties in x and y, straight corners, crossings).
            let quad: Vec<Vec3> = if case % 2 == 0 {
                let mut angles: Vec<f32> = (0..4).map(|_| random() * 6.3).collect();
                angles.sort_by(f32::total_cmp);
                if random() < 0.5 {
                    angles.reverse();
                }
                let (x, y) = (random() * 900.0, random() * 700.0);
                let (rx, ry) = (0.01 + random() * 30.0, 0.01 + random() * 30.0);
                angles
                    .iter()
                    .map(|a| Vec3::new(x + rx * a.cos(), y + ry * a.sin(), 0.5))
                    .collect()
            } else {
                (0..4)
                    .map(|_| Vec3::new((random() * 4.0).floor(), (random() * 4.0).floor(), 0.5))
                    .collect()
            };
            let ring: Vec<(Vec3, Vec3)> = quad
                .into_iter()
                .map(|p| (p, Vec3::new(random(), random(), random())))
                .collect();
            let Some(triangles) = convex_quad_split(&ring) else {
                continue;
            };
            split += 1;
            let ours = triangles.map(|t| t.map(|k| (ring[k].0.truncate(), ring[k].1)));
            let theirs = lyon_fill(&mut fill, std::slice::from_ref(&ring));
            let bits = |t: &[(Vec2, Vec3); 3]| t.map(|(p, c)| (p.to_array(), c.to_array()));
            assert_eq!(
                theirs.iter().map(bits).collect::<Vec<_>>(),
                ours.iter().map(bits).collect::<Vec<_>>(),
                "{ring:?}"
            );
        }
        assert!(split > 10_000, "only {split} quadrilaterals split");
    }

    #[test]
    fn segments_are_clipped_to_a_parameter_range() {
        let keep_left = Plane::linear(Vec4::new(-1.0, 0.0, 0.0, 1.0));
        let a = Vec4::new(0.0, 0.0, 0.0, 1.0);
        let b = Vec4::new(4.0, 0.0, 0.0, 1.0);
        assert_eq!(
            clip_segment(a, b, &[keep_left], [0.0, 1.0]),
            Some([0.0, 0.25])
        );
        assert_eq!(clip_segment(b, b, &[keep_left], [0.0, 1.0]), None);
    }

    #[test]
    fn newell_normals_follow_the_winding() {
        let ccw = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        assert!(newell(&ccw).normalize().abs_diff_eq(Vec3::Z, 1e-6));
        let cw: Vec<Vec3> = ccw.iter().rev().copied().collect();
        assert!(newell(&cw).normalize().abs_diff_eq(-Vec3::Z, 1e-6));
    }
}
