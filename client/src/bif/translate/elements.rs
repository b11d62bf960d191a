//! Translation of the BIF primitives and attributes beyond the plain
//! PHIGS ones (BIF-NOTES.md sections 3.3 and 3.4): the PHIGS PLUS "with
//! data" primitives, the generated spheres and circles, NURBS, annotation
//! text, and the shading, lighting, face, text path and alignment,
//! annotation, HLHSR, depth cue, light state, approximation and view
//! attributes. [`Translator::element`] is where the main translation hands
//! every entity it does not translate itself; what is none of these is
//! [`TranslateError::Unsupported`] (`PIXEL_MAP3`: the protocol's cell array
//! takes colour indices, not the pixel values and pixel functions of a BIF
//! pixel map, and the reference does not draw pixel maps either).
//!
//! Decisions:
//!
//! - Colours given by index in vertex or facet data are resolved to RGB
//!   through [`Translator::colours`] **when translated** (the PHIGS PLUS
//!   data of the protocol is RGB only): a later `DEFINE_COLOR` of the index
//!   does not change a primitive already translated. When both a colour
//!   group and an index group are given, the indices win, as index data
//!   switches the reference's primitive to indirect colour.
//! - Data groups must hold exactly one entry per vertex or facet; a group
//!   of another length is [`TranslateError::Invalid`] with both counts (the
//!   reference pads a short list by repeating its last entry and warns; a
//!   short list is a defect in the data, and padding would draw something
//!   the file does not say).
//! - `EDGE_VISIBILITY` is invalid: the protocol's fill area sets with data
//!   carry no per-edge flags.
//! - `QUAD_MESH3 rows cols` reaches the server transposed: mesh columns =
//!   BIF rows, mesh rows = BIF columns, vertex (BIF row r, column c) at mesh
//!   row c, column r, facets likewise. The server's cell runs (row, col),
//!   (row, col + 1), (row + 1, col + 1), (row + 1, col), so its geometric
//!   normal is d(col) x d(row); BIF's is d(row) x d(col) (BIF-NOTES.md 3.3:
//!   (P[r+1][c] - P[r][c]) x (P[r][c+1] - P[r][c]), so that generated
//!   spheres face outward). Transposed, each cell runs BIF's way round; the
//!   cells, and so the picture, are the same.
//! - `GEN_SPHERE3` is a `QUAD_MESH3` of (nlong + 1) rows (meridians, the
//!   last one the first again) by (nlat + 2) columns (north pole to south
//!   pole); its vertex normals are the surface normals at the vertices and
//!   its facet normals those at the middle of each cell's parameter range,
//!   both outward (for scale factors S, the unit sphere's normal mapped by
//!   S^-1). `nlong` and `nlat` are the tessellation; `EXACT` is ignored, as
//!   the reference ignores it. A radius or a scale factor of 0 or less is
//!   invalid.
//! - `GEN_CIRCLE3`'s vertices run counter-clockwise about its normal, from
//!   the direction in the plane nearest the first of +x, +y, +z that is not
//!   along the normal (for the default normal +z, from +x, as `GEN_CIRCLE`);
//!   every vertex normal and the facet normal are the unit normal (the
//!   reference adds the centre to them, a defect not copied).
//! - NURBS: `RATIONAL` control points are homogeneous (w x, w y, w z, w),
//!   as PHIGS PLUS takes them; each becomes the point (x, y, z) with weight
//!   w (above 0). Consecutive control points step along u: u order, u count
//!   and `UKNOTS` go with the fast direction. Missing knots are clamped
//!   uniform (order times 0, evenly spaced interior knots, order times 1).
//!   A curve is drawn over its whole parameter range. `TRIMLOOP` is
//!   invalid: the protocol's surface has no trim curves.
//! - `INTERIOR_SHADING` 1 is flat, 2 (Gouraud), 3 (dot) and 4 (Phong) are
//!   colour interpolation, the only smooth method the server has; front
//!   and back alike. `INTERIOR_LIGHTING` 0 and 1 are no reflectance.
//! - `SURFACE_PROPERTIES`/`BACKFACE_PROPERTIES`: BIF's last value is an
//!   opacity (1 opaque); the protocol's is a transmission coefficient (0
//!   opaque), so transparency = 1 - opacity. The specular colour is RGB.
//! - `TEXT_FONT` is always font 1, as the reference emits.
//! - Approximation criteria types are PHIGS PLUS's: 1 workstation
//!   dependent, 2 constant parametric between knots, 5 chordal size in
//!   device coordinates; the others have no counterpart and are invalid.
//!   `TRIMCURVE_APPROXIMATION_CRITERIA` governs trim curves only, which the
//!   translation refuses, so it makes no element.
//! - `LIGHT_STATE` ids outside 1 to 8 are light 1, as `DEFINE_LIGHT` takes
//!   them; `ACTIVE_VIEW` outside 0 to [`VIEW_TABLE_SIZE`] - 1 is view 1;
//!   `DEPTHCUE_INDEX` outside 1 to 20 is 0.

use phigs_protocol::{
    CullingMode, CurveApproximation, DistinguishingMode, FacetData, FillAreaSetData, GeneralColour,
    HorizontalAlignment, Operation, Points3, ReflectanceEquation, ReflectanceProperties,
    ShadingMethod, SurfaceApproximation, TextPath, VertexData, VerticalAlignment,
};

use super::{point3, points3, Place, TranslateError, Translator};
use crate::bif::ast::{self, Colour, Entity, Point3, Rationality};

/// The most vertices a generated sphere or circle may have.
pub const MAX_GENERATED_VERTICES: usize = 1 << 20;
/// The view indices `ACTIVE_VIEW` may name: 0 to this less one (the view
/// table of a Phigs workstation).
pub const VIEW_TABLE_SIZE: i64 = 32;
/// The light ids `LIGHT_STATE` and `DEFINE_LIGHT` may name: 1 to this.
pub const LIGHT_TABLE_SIZE: i64 = 8;
/// The depth cue indices `DEPTHCUE_INDEX` may name: 1 to this (else 0).
pub const DEPTH_CUE_TABLE_SIZE: i64 = 20;

impl Translator {
    /// Appends the elements of `place`'s entity when it is one of those
    /// this module translates (see the module docs); any other is
    /// unsupported.
    pub(super) fn element(
        &self,
        place: Place<'_>,
        out: &mut Vec<Operation>,
    ) -> Result<(), TranslateError> {
        let operation = match &place.statement.entity {
            // Primitives.
            Entity::Triangle3(strip) => self.triangle_strip(place, strip)?,
            Entity::QuadMesh3(mesh) => {
                let data = &mesh.data;
                no_edge_visibility(place, data.edge_visibility.is_some())?;
                quad_mesh(
                    place,
                    (mesh.rows, mesh.columns),
                    &mesh.points,
                    self.data_colours(
                        place,
                        data.vertex_colours.as_ref(),
                        data.vertex_colour_indices.as_ref(),
                    )?
                    .as_deref(),
                    data.vertex_normals.as_deref(),
                    self.data_colours(
                        place,
                        data.facet_colours.as_ref(),
                        data.facet_colour_indices.as_ref(),
                    )?
                    .as_deref(),
                    data.facet_normals.as_deref(),
                )?
            }
            Entity::IndexPolygons3(polygons) => self.index_polygons(place, polygons)?,
            Entity::GenSphere3(sphere) => gen_sphere(place, sphere)?,
            Entity::GenCircle(circle) => {
                let [x, y] = circle.centre.unwrap_or([0.0, 0.0]);
                let ring = circle_points(
                    place,
                    circle.vertices,
                    circle.radius,
                    [x, y, 0.0],
                    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                )?;
                Operation::FillAreaSet3 {
                    sets: vec![points3(&ring)],
                }
            }
            Entity::GenCircle3(circle) => gen_circle3(place, circle)?,
            Entity::AnnotationText3(text) => Operation::AnnotationTextRelative3 {
                reference: point3(&text.reference),
                offset: point3(&text.offset),
                text: text.text.clone(),
            },
            Entity::NonUniformBsplineSurface(surface) => nurbs_surface(place, surface)?,
            Entity::NonUniformBsplineCurve(curve) => nurbs_curve(place, curve)?,

            // Shading, lighting and faces: front and back.
            Entity::InteriorShading(method) => {
                let method = match method {
                    1 => ShadingMethod::None,
                    2..=4 => ShadingMethod::Colour,
                    _ => {
                        return Err(place.invalid(format!(
                            "interior shading {method} is not 1 (flat), 2 (Gouraud), 3 (dot) or 4 (Phong)"
                        )))
                    }
                };
                out.push(Operation::SetInteriorShadingMethod { method });
                Operation::SetBackInteriorShadingMethod { method }
            }
            Entity::InteriorLighting(equation) => {
                let equation = match equation {
                    0 | 1 => ReflectanceEquation::NoReflectance,
                    2 => ReflectanceEquation::Ambient,
                    3 => ReflectanceEquation::AmbientDiffuse,
                    4 => ReflectanceEquation::AmbientDiffuseSpecular,
                    _ => {
                        return Err(place.invalid(format!(
                            "interior lighting {equation} is not 0 or 1 (none), 2 (ambient), 3 (diffuse) or 4 (specular)"
                        )))
                    }
                };
                out.push(Operation::SetInteriorReflectanceEquation { equation });
                Operation::SetBackInteriorReflectanceEquation { equation }
            }
            Entity::SurfaceProperties(properties) => Operation::SetReflectanceProperties {
                properties: reflectance(properties),
            },
            Entity::BackfaceProperties(properties) => Operation::SetBackReflectanceProperties {
                properties: reflectance(properties),
            },
            Entity::BackfaceProcessing { identify, cull } => {
                let distinguishing = match identify {
                    0 => DistinguishingMode::No,
                    1 => DistinguishingMode::Yes,
                    _ => {
                        return Err(place.invalid(format!(
                            "backface identification {identify} is not 0 (ignore) or 1 (identify)"
                        )))
                    }
                };
                let culling = match cull {
                    0 => CullingMode::None,
                    1 => CullingMode::BackFaces,
                    2 => CullingMode::FrontFaces,
                    _ => {
                        return Err(place.invalid(format!(
                            "culling {cull} is not 0 (none), 1 (back faces) or 2 (front faces)"
                        )))
                    }
                };
                out.push(Operation::SetFaceDistinguishingMode {
                    mode: distinguishing,
                });
                Operation::SetFaceCullingMode { mode: culling }
            }

            // Text and annotation text.
            Entity::TextFont(_) => Operation::SetTextFont { font: 1 },
            Entity::TextPath(path) => {
                let path = match path {
                    1 => TextPath::Right,
                    2 => TextPath::Left,
                    3 => TextPath::Up,
                    4 => TextPath::Down,
                    _ => {
                        return Err(place.invalid(format!(
                            "text path {path} is not 1 (right), 2 (left), 3 (up) or 4 (down)"
                        )))
                    }
                };
                out.push(Operation::SetTextPath { path });
                Operation::SetAnnotationTextPath { path }
            }
            Entity::TextAlign {
                horizontal,
                vertical,
            } => {
                let horizontal = match horizontal {
                    0 => HorizontalAlignment::Normal,
                    1 => HorizontalAlignment::Left,
                    2 => HorizontalAlignment::Centre,
                    3 => HorizontalAlignment::Right,
                    _ => {
                        return Err(place.invalid(format!(
                            "horizontal alignment {horizontal} is not 0 (normal), 1 (left), 2 (centre) or 3 (right)"
                        )))
                    }
                };
                let vertical = match vertical {
                    0 => VerticalAlignment::Normal,
                    1 => VerticalAlignment::Top,
                    2 => VerticalAlignment::Cap,
                    3 => VerticalAlignment::Half,
                    4 => VerticalAlignment::Base,
                    5 => VerticalAlignment::Bottom,
                    _ => {
                        return Err(place.invalid(format!(
                            "vertical alignment {vertical} is not 0 (normal), 1 (top), 2 (cap), 3 (half), 4 (base) or 5 (bottom)"
                        )))
                    }
                };
                out.push(Operation::SetTextAlignment {
                    horizontal,
                    vertical,
                });
                Operation::SetAnnotationTextAlignment {
                    horizontal,
                    vertical,
                }
            }
            Entity::AnnotationCharHeight(height) => Operation::SetAnnotationTextCharacterHeight {
                height: *height as f32,
            },
            Entity::AnnotationCharUpVector(up) => Operation::SetAnnotationTextCharacterUpVector {
                up: [up[0] as f32, up[1] as f32],
            },
            Entity::AnnotationStyle(style) => Operation::SetAnnotationStyle {
                style: place.int(*style)?,
            },

            // Hidden surfaces, depth cue, lights, views.
            Entity::HlhsRemoval(on) => Operation::SetHlhsrIdentifier { id: i32::from(*on) },
            Entity::DepthCueIndex(index) => Operation::SetDepthCueIndex {
                index: if (1..=DEPTH_CUE_TABLE_SIZE).contains(index) {
                    place.int(*index)?
                } else {
                    0
                },
            },
            Entity::LightState(state) => {
                let lights = |ids: &[i64]| -> Vec<i32> {
                    ids.iter()
                        .map(|&id| {
                            i32::try_from(id)
                                .ok()
                                .filter(|id| (1..=LIGHT_TABLE_SIZE as i32).contains(id))
                                .unwrap_or(1)
                        })
                        .collect()
                };
                let (activate, deactivate) = (lights(&state.activate), lights(&state.deactivate));
                if let Some(both) = activate.iter().find(|id| deactivate.contains(id)) {
                    return Err(
                        place.invalid(format!("light {both} is both activated and deactivated"))
                    );
                }
                Operation::SetLightSourceState {
                    activate,
                    deactivate,
                }
            }
            Entity::ActiveView(view) => Operation::SetViewIndex {
                index: if (0..VIEW_TABLE_SIZE).contains(view) {
                    place.int(*view)?
                } else {
                    1
                },
            },

            // Approximation criteria.
            Entity::CurveApproximationCriteria(kind, value) => {
                Operation::SetCurveApproximationCriteria {
                    kind: match kind {
                        1 => CurveApproximation::WorkstationDependent,
                        2 => CurveApproximation::ConstantParametricBetweenKnots,
                        5 => CurveApproximation::ChordalSizeDevice,
                        _ => return Err(place.invalid(approximation_type(*kind))),
                    },
                    value: *value as f32,
                }
            }
            Entity::SurfaceApproximationCriteria(kind, [u, v]) => {
                Operation::SetSurfaceApproximationCriteria {
                    kind: match kind {
                        1 => SurfaceApproximation::WorkstationDependent,
                        2 => SurfaceApproximation::ConstantParametricBetweenKnots,
                        5 => SurfaceApproximation::ChordalSizeDevice,
                        _ => return Err(place.invalid(approximation_type(*kind))),
                    },
                    u: *u as f32,
                    v: *v as f32,
                }
            }
            Entity::TrimCurveApproximationCriteria(..) => return Ok(()),

            _ => return Err(place.unsupported()),
        };
        out.push(operation);
        Ok(())
    }

    /// The RGB colours of BIF colour indices, from the colour table as it
    /// is now.
    pub(super) fn indexed_colours(
        &self,
        place: Place<'_>,
        indices: &[i64],
    ) -> Result<Vec<Colour>, TranslateError> {
        indices
            .iter()
            .map(|&index| self.indexed_colour(place, index))
            .collect()
    }

    /// The RGB colour of one BIF colour index, from the colour table as it
    /// is now.
    pub(super) fn indexed_colour(
        &self,
        place: Place<'_>,
        index: i64,
    ) -> Result<Colour, TranslateError> {
        self.colours
            .get(index)
            .map(|rgb| rgb.map(f64::from))
            .ok_or_else(|| place.invalid(format!("colour index {index} is out of range")))
    }

    /// The per-contour colours of `FILL_AREA_SET3`'s vertex data, given
    /// directly or by index (the indices win when both are given).
    pub(super) fn contour_colours(
        &self,
        place: Place<'_>,
        direct: Option<&Vec<Vec<Colour>>>,
        indices: Option<&Vec<Vec<i64>>>,
    ) -> Result<Option<Vec<Vec<Colour>>>, TranslateError> {
        match indices {
            Some(contours) => contours
                .iter()
                .map(|indices| self.indexed_colours(place, indices))
                .collect::<Result<_, _>>()
                .map(Some),
            None => Ok(direct.cloned()),
        }
    }

    /// The colours of a data group given directly or by index (the indices
    /// win when both are given).
    pub(super) fn data_colours(
        &self,
        place: Place<'_>,
        direct: Option<&Vec<Colour>>,
        indices: Option<&Vec<i64>>,
    ) -> Result<Option<Vec<Colour>>, TranslateError> {
        match indices {
            Some(indices) => self.indexed_colours(place, indices).map(Some),
            None => Ok(direct.cloned()),
        }
    }

    fn triangle_strip(
        &self,
        place: Place<'_>,
        strip: &ast::Facets3,
    ) -> Result<Operation, TranslateError> {
        let data = &strip.data;
        no_edge_visibility(place, data.edge_visibility.is_some())?;
        let vertices = strip.points.len();
        if vertices < 3 {
            return Err(place.invalid(format!("{vertices} vertices make no triangle")));
        }
        let vertex_colours = self.data_colours(
            place,
            data.vertex_colours.as_ref(),
            data.vertex_colour_indices.as_ref(),
        )?;
        let facet_colours = self.data_colours(
            place,
            data.facet_colours.as_ref(),
            data.facet_colour_indices.as_ref(),
        )?;
        let facets = vertices - 2;
        Ok(Operation::TriangleStrip3Data {
            facets: FacetData {
                colours: counted(
                    place,
                    "facet colours",
                    facet_colours.as_deref(),
                    facets,
                    "facets",
                )?,
                normals: counted(
                    place,
                    "facet normals",
                    data.facet_normals.as_deref(),
                    facets,
                    "facets",
                )?,
            },
            vertices: VertexData {
                positions: points3(&strip.points),
                colours: counted(
                    place,
                    "vertex colours",
                    vertex_colours.as_deref(),
                    vertices,
                    "vertices",
                )?,
                normals: counted(
                    place,
                    "vertex normals",
                    data.vertex_normals.as_deref(),
                    vertices,
                    "vertices",
                )?,
            },
        })
    }

    fn index_polygons(
        &self,
        place: Place<'_>,
        polygons: &ast::IndexPolygons3,
    ) -> Result<Operation, TranslateError> {
        let data = &polygons.data;
        no_edge_visibility(place, data.edge_visibility.is_some())?;
        let vertices = polygons.points.len();
        let facets = polygons.facets.len();
        let vertex_colours = self.data_colours(
            place,
            data.vertex_colours.as_ref(),
            data.vertex_colour_indices.as_ref(),
        )?;
        let vertex_colours = counted(
            place,
            "vertex colours",
            vertex_colours.as_deref(),
            vertices,
            "vertices",
        )?;
        let vertex_normals = counted(
            place,
            "vertex normals",
            data.vertex_normals.as_deref(),
            vertices,
            "vertices",
        )?;
        let facet_colours = self.data_colours(
            place,
            data.facet_colours.as_ref(),
            data.facet_colour_indices.as_ref(),
        )?;
        let facet_colours = counted(
            place,
            "facet colours",
            facet_colours.as_deref(),
            facets,
            "facets",
        )?;
        let facet_normals = counted(
            place,
            "facet normals",
            data.facet_normals.as_deref(),
            facets,
            "facets",
        )?;
        let sets = polygons
            .facets
            .iter()
            .enumerate()
            .map(|(f, connectivity)| {
                let indices = connectivity
                    .iter()
                    .map(|&v| {
                        usize::try_from(v)
                            .ok()
                            .filter(|&v| v < vertices)
                            .ok_or_else(|| {
                                place.invalid(format!(
                                "facet {} names vertex {v}, not one of the {vertices} (0-based)",
                                f + 1
                            ))
                            })
                    })
                    .collect::<Result<Vec<usize>, _>>()?;
                let pick = |list: &Option<Points3>| {
                    list.as_ref()
                        .map(|list| Points3(indices.iter().map(|&v| list.0[v]).collect()))
                };
                Ok(FillAreaSetData {
                    facet_colour: facet_colours.as_ref().map(|c| c.0[f]),
                    facet_normal: facet_normals.as_ref().map(|n| n.0[f]),
                    boundaries: vec![VertexData {
                        positions: Points3(
                            indices
                                .iter()
                                .map(|&v| point3(&polygons.points[v]))
                                .collect(),
                        ),
                        colours: pick(&vertex_colours),
                        normals: pick(&vertex_normals),
                    }],
                })
            })
            .collect::<Result<_, TranslateError>>()?;
        Ok(Operation::SetOfFillAreaSet3Data { sets })
    }
}

/// Refuses `EDGE_VISIBILITY` when it is `given` (see the module docs).
pub(super) fn no_edge_visibility(place: Place<'_>, given: bool) -> Result<(), TranslateError> {
    if given {
        Err(place.invalid(
            "EDGE_VISIBILITY cannot be carried: the protocol's fill areas with data have no per-edge flags",
        ))
    } else {
        Ok(())
    }
}

/// `list` as f32 triples, if given, when it holds `expected` entries.
fn counted(
    place: Place<'_>,
    what: &str,
    list: Option<&[[f64; 3]]>,
    expected: usize,
    of: &str,
) -> Result<Option<Points3>, TranslateError> {
    match list {
        Some(list) if list.len() != expected => {
            Err(place.invalid(format!("{} {what} for {expected} {of}", list.len())))
        }
        Some(list) => Ok(Some(points3(list))),
        None => Ok(None),
    }
}

/// `items`, a `rows` x `columns` grid row by row, column by column.
fn transposed<T: Copy>(items: &[T], rows: usize, columns: usize) -> Vec<T> {
    (0..columns)
        .flat_map(|column| (0..rows).map(move |row| items[row * columns + column]))
        .collect()
}

/// A BIF quadrilateral mesh of `rows` x `columns` vertices as the server's
/// mesh (transposed: see the module docs).
fn quad_mesh(
    place: Place<'_>,
    (rows, columns): (i64, i64),
    points: &[Point3],
    vertex_colours: Option<&[Colour]>,
    vertex_normals: Option<&[Point3]>,
    facet_colours: Option<&[Colour]>,
    facet_normals: Option<&[Point3]>,
) -> Result<Operation, TranslateError> {
    let size = |n: i64| u32::try_from(n).ok().filter(|&n| n >= 2);
    let (Some(mesh_columns), Some(mesh_rows)) = (size(rows), size(columns)) else {
        return Err(place.invalid(format!(
            "a {rows} x {columns} mesh needs 2 or more rows and columns"
        )));
    };
    let (rows, columns) = (mesh_columns as usize, mesh_rows as usize);
    if rows.checked_mul(columns) != Some(points.len()) {
        return Err(place.invalid(format!(
            "{} vertices for a {rows} x {columns} mesh",
            points.len()
        )));
    }
    let facets = (rows - 1) * (columns - 1);
    let vertex_list = |what, list| {
        counted(place, what, list, points.len(), "vertices")
            .map(|list| list.map(|l| Points3(transposed(&l.0, rows, columns))))
    };
    let facet_list = |what, list| {
        counted(place, what, list, facets, "facets")
            .map(|list| list.map(|l| Points3(transposed(&l.0, rows - 1, columns - 1))))
    };
    Ok(Operation::QuadrilateralMesh3Data {
        columns: mesh_columns,
        rows: mesh_rows,
        facets: FacetData {
            colours: facet_list("facet colours", facet_colours)?,
            normals: facet_list("facet normals", facet_normals)?,
        },
        vertices: VertexData {
            positions: Points3(transposed(&points3(points).0, rows, columns)),
            colours: vertex_list("vertex colours", vertex_colours)?,
            normals: vertex_list("vertex normals", vertex_normals)?,
        },
    })
}

fn scaled(v: Point3, s: f64) -> Point3 {
    v.map(|c| c * s)
}

fn sum(a: Point3, b: Point3) -> Point3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn dot(a: Point3, b: Point3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: Point3, b: Point3) -> Point3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `v` scaled to length 1 (the zero vector stays as it is).
fn unit(v: Point3) -> Point3 {
    let length = dot(v, v).sqrt();
    if length > 0.0 {
        scaled(v, 1.0 / length)
    } else {
        v
    }
}

/// The radius of a generated primitive: 1 by default, above 0.
fn radius(place: Place<'_>, radius: Option<f64>) -> Result<f64, TranslateError> {
    match radius.unwrap_or(1.0) {
        r if r > 0.0 && r.is_finite() => Ok(r),
        r => Err(place.invalid(format!("radius {r} is not above 0"))),
    }
}

fn gen_sphere(place: Place<'_>, sphere: &ast::GenSphere3) -> Result<Operation, TranslateError> {
    use std::f64::consts::PI;
    let (longitudes, latitudes) = (sphere.longitudes, sphere.latitudes);
    let grid = usize::try_from(longitudes)
        .ok()
        .zip(usize::try_from(latitudes).ok())
        .filter(|&(longitudes, _)| longitudes >= 1)
        .and_then(|(longitudes, latitudes)| {
            let (rows, columns) = (longitudes.checked_add(1)?, latitudes.checked_add(2)?);
            rows.checked_mul(columns)
                .filter(|&n| n <= MAX_GENERATED_VERTICES)
                .map(|_| (rows, columns))
        });
    let Some((rows, columns)) = grid else {
        return Err(place.invalid(format!(
            "{longitudes} meridians and {latitudes} latitudes make no sphere of at most \
             {MAX_GENERATED_VERTICES} vertices (1 or more meridians, 0 or more latitudes)"
        )));
    };
    let radius = radius(place, sphere.radius)?;
    let scale = sphere.scale_factors.unwrap_or([1.0; 3]);
    if let Some(s) = scale.iter().find(|s| **s == 0.0 || !s.is_finite()) {
        return Err(place.invalid(format!(
            "scale factor {s} leaves the sphere no surface normal"
        )));
    }
    let centre = sphere.centre.unwrap_or([0.0; 3]);
    let meridians = (rows - 1) as f64;
    let steps = (columns - 1) as f64;
    // The unit sphere's point at longitude index `r`, latitude index `c`
    // (fractional for a cell's middle); the last meridian is the first.
    let direction = |r: f64, c: f64| {
        let longitude = if r == meridians {
            0.0
        } else {
            2.0 * PI * r / meridians
        };
        let latitude = PI * c / steps;
        let (sin_lat, cos_lat) = latitude.sin_cos();
        let (sin_long, cos_long) = longitude.sin_cos();
        [cos_long * sin_lat, cos_lat, sin_long * sin_lat]
    };
    let normal = |u: Point3| unit([u[0] / scale[0], u[1] / scale[1], u[2] / scale[2]]);
    let mut points = Vec::with_capacity(rows * columns);
    let mut vertex_normals = Vec::with_capacity(rows * columns);
    for r in 0..rows {
        for c in 0..columns {
            let u = direction(r as f64, c as f64);
            let on_surface = [u[0] * scale[0], u[1] * scale[1], u[2] * scale[2]];
            points.push(sum(centre, scaled(on_surface, radius)));
            vertex_normals.push(normal(u));
        }
    }
    let facet_normals: Vec<Point3> = (0..rows - 1)
        .flat_map(|r| (0..columns - 1).map(move |c| (r, c)))
        .map(|(r, c)| normal(direction(r as f64 + 0.5, c as f64 + 0.5)))
        .collect();
    quad_mesh(
        place,
        (rows as i64, columns as i64),
        &points,
        None,
        Some(&vertex_normals),
        None,
        Some(&facet_normals),
    )
}

/// The `n` vertices of a circle about `centre` in the plane spanned by
/// the unit vectors `axes`, counter-clockwise from the first.
fn circle_points(
    place: Place<'_>,
    n: i64,
    radius_given: Option<f64>,
    centre: Point3,
    axes: [Point3; 2],
) -> Result<Vec<Point3>, TranslateError> {
    let n = usize::try_from(n)
        .ok()
        .filter(|n| (3..=MAX_GENERATED_VERTICES).contains(n))
        .ok_or_else(|| {
            place.invalid(format!(
                "a circle of {n} vertices is not 3 to {MAX_GENERATED_VERTICES} vertices"
            ))
        })?;
    let radius = radius(place, radius_given)?;
    Ok((0..n)
        .map(|k| {
            let (sin, cos) = (2.0 * std::f64::consts::PI * k as f64 / n as f64).sin_cos();
            sum(
                centre,
                sum(scaled(axes[0], radius * cos), scaled(axes[1], radius * sin)),
            )
        })
        .collect())
}

fn gen_circle3(place: Place<'_>, circle: &ast::GenCircle3) -> Result<Operation, TranslateError> {
    let normal = circle.normal.unwrap_or([0.0, 0.0, 1.0]);
    if dot(normal, normal) == 0.0 || !normal.iter().all(|c| c.is_finite()) {
        return Err(place.invalid(format!("normal {normal:?} has no direction")));
    }
    let normal = unit(normal);
    // The first axis not along the normal, made perpendicular to it.
    let axis = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
        .into_iter()
        .map(|axis| sum(axis, scaled(normal, -dot(axis, normal))))
        .find(|in_plane| dot(*in_plane, *in_plane) > 1e-12)
        .map(unit)
        .unwrap_or([1.0, 0.0, 0.0]);
    let axes = [axis, cross(normal, axis)];
    let ring = circle_points(
        place,
        circle.vertices,
        circle.radius,
        circle.centre.unwrap_or([0.0; 3]),
        axes,
    )?;
    let normal = point3(&normal);
    Ok(Operation::FillAreaSet3Data {
        facet_colour: None,
        facet_normal: Some(normal),
        boundaries: vec![VertexData {
            positions: points3(&ring),
            colours: None,
            normals: Some(Points3(vec![normal; ring.len()])),
        }],
    })
}

fn reflectance(properties: &ast::SurfaceProperties) -> ReflectanceProperties {
    ReflectanceProperties {
        ambient: properties.ambient as f32,
        diffuse: properties.diffuse as f32,
        specular: properties.specular as f32,
        specular_colour: GeneralColour::Rgb(point3(&properties.specular_colour)),
        specular_exponent: properties.exponent as f32,
        transparency: (1.0 - properties.transparency) as f32,
    }
}

fn approximation_type(kind: i64) -> String {
    format!(
        "approximation type {kind} is not 1 (workstation dependent), 2 (constant parametric \
         between knots) or 5 (chordal size in device coordinates)"
    )
}

/// A NURBS order and its control point count, as the protocol's numbers.
fn order_and_count(
    place: Place<'_>,
    what: &str,
    order: i64,
    count: i64,
) -> Result<(u32, u32), TranslateError> {
    let order_u32 = u32::try_from(order).ok().filter(|&k| k >= 1);
    let count_u32 = u32::try_from(count).ok().filter(|&n| n >= 1);
    match (order_u32, count_u32) {
        (Some(k), Some(n)) if k <= n => Ok((k, n)),
        _ => Err(place.invalid(format!(
            "{what}: order {order} with {count} control points (1 or more points, \
             at least as many as the order)"
        ))),
    }
}

/// The knots of `count` control points of `order`: those given (exactly
/// `count + order`), or clamped uniform.
fn knots(
    place: Place<'_>,
    what: &str,
    given: Option<&Vec<f64>>,
    order: u32,
    count: u32,
) -> Result<Vec<f32>, TranslateError> {
    let expected = (order + count) as usize;
    match given {
        Some(knots) if knots.len() != expected => Err(place.invalid(format!(
            "{} {what} for {count} control points of order {order} (needs {expected})",
            knots.len()
        ))),
        Some(knots) => Ok(knots.iter().map(|&k| k as f32).collect()),
        None => {
            let spans = (count - order + 1) as f32;
            let interior = (1..=count - order).map(|i| i as f32 / spans);
            Ok(std::iter::repeat_n(0.0, order as usize)
                .chain(interior)
                .chain(std::iter::repeat_n(1.0, order as usize))
                .collect())
        }
    }
}

/// Control point numbers as points and, when rational (homogeneous
/// w x, w y, w z, w), weights.
fn control_points(
    place: Place<'_>,
    rationality: Rationality,
    numbers: &[f64],
    count: usize,
) -> Result<(Points3, Option<Vec<f32>>), TranslateError> {
    let size = match rationality {
        Rationality::Rational => 4,
        Rationality::NonRational => 3,
    };
    if numbers.len() != count * size {
        return Err(place.invalid(format!(
            "{} control point numbers for {count} points of {size}",
            numbers.len()
        )));
    }
    match rationality {
        Rationality::NonRational => Ok((
            Points3(
                numbers
                    .chunks_exact(3)
                    .map(|p| [p[0] as f32, p[1] as f32, p[2] as f32])
                    .collect(),
            ),
            None,
        )),
        Rationality::Rational => {
            let mut points = Vec::with_capacity(count);
            let mut weights = Vec::with_capacity(count);
            for (i, p) in numbers.chunks_exact(4).enumerate() {
                let w = p[3];
                if w <= 0.0 || !w.is_finite() {
                    return Err(place.invalid(format!(
                        "control point {} has weight {w}, not above 0",
                        i + 1
                    )));
                }
                points.push([(p[0] / w) as f32, (p[1] / w) as f32, (p[2] / w) as f32]);
                weights.push(w as f32);
            }
            Ok((Points3(points), Some(weights)))
        }
    }
}

fn nurbs_surface(
    place: Place<'_>,
    surface: &ast::NurbsSurface,
) -> Result<Operation, TranslateError> {
    if !surface.trim_loops.is_empty() {
        return Err(place.invalid(
            "TRIMLOOP cannot be carried: the protocol's NURBS surface has no trim curves",
        ));
    }
    let (u_order, columns) = order_and_count(place, "u", surface.u_order, surface.u_count)?;
    let (v_order, rows) = order_and_count(place, "v", surface.v_order, surface.v_count)?;
    let count = (columns as usize)
        .checked_mul(rows as usize)
        .unwrap_or(usize::MAX);
    let (control_points, weights) =
        control_points(place, surface.rationality, &surface.control, count)?;
    Ok(Operation::NonUniformBSplineSurface {
        u_order,
        v_order,
        u_knots: knots(place, "UKNOTS", surface.u_knots.as_ref(), u_order, columns)?,
        v_knots: knots(place, "VKNOTS", surface.v_knots.as_ref(), v_order, rows)?,
        columns,
        rows,
        control_points,
        weights,
    })
}

fn nurbs_curve(place: Place<'_>, curve: &ast::NurbsCurve) -> Result<Operation, TranslateError> {
    let size = match curve.rationality {
        Rationality::Rational => 4,
        Rationality::NonRational => 3,
    };
    if curve.control.len() % size != 0 {
        return Err(place.invalid(format!(
            "{} control point numbers are not points of {size}",
            curve.control.len()
        )));
    }
    let count = curve.control.len() / size;
    let (order, count_u32) = order_and_count(place, "curve", curve.order, count as i64)?;
    let (control_points, weights) =
        control_points(place, curve.rationality, &curve.control, count)?;
    let knots = knots(place, "KNOTS", curve.knots.as_ref(), order, count_u32)?;
    let parameter_range = [knots[order as usize - 1], knots[count]];
    Ok(Operation::NonUniformBSplineCurve {
        order,
        knots,
        control_points,
        weights,
        parameter_range,
    })
}
