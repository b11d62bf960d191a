//! The PHIGS PLUS primitives with data (`TRIANGLE3`, `QUAD_MESH3`,
//! `INDEX_POLYGONS3`) and the generated ones (`GEN_SPHERE3`,
//! `GEN_CIRCLE`, `GEN_CIRCLE3`), as [`super`]'s module docs describe.

use phigs_protocol::{FacetData, FillAreaSetData, Operation, Points3, VertexData};

use super::MAX_GENERATED_VERTICES;
use crate::bif::ast::{self, Colour, Point3};
use crate::bif::translate::{point3, points3, Place, TranslateError, Translator};

impl Translator {
    /// `TRIANGLE3`: a triangle strip with data.
    pub(super) fn triangle_strip(
        &self,
        place: Place<'_>,
        strip: &ast::Facets3,
    ) -> Result<Operation, TranslateError> {
        let data = &strip.data;
        let [vertex_colours, facet_colours] = self.vertex_and_facet_colours(place, data)?;
        let vertices = strip.points.len();
        if vertices < 3 {
            return Err(place.invalid(format!("{vertices} vertices make no triangle")));
        }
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

    /// `INDEX_POLYGONS3`: a set of fill area sets with data, one
    /// single-contour set a facet.
    pub(super) fn index_polygons(
        &self,
        place: Place<'_>,
        polygons: &ast::IndexPolygons3,
    ) -> Result<Operation, TranslateError> {
        let data = &polygons.data;
        let [vertex_colours, facet_colours] = self.vertex_and_facet_colours(place, data)?;
        let vertices = polygons.points.len();
        let facets = polygons.facets.len();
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

    /// `QUAD_MESH3`: a quadrilateral mesh with data, transposed.
    pub(super) fn quad_mesh(
        &self,
        place: Place<'_>,
        mesh: &ast::QuadMesh3,
    ) -> Result<Operation, TranslateError> {
        let data = &mesh.data;
        let [vertex_colours, facet_colours] = self.vertex_and_facet_colours(place, data)?;
        bif_mesh(
            place,
            (mesh.rows, mesh.columns),
            &mesh.points,
            vertex_colours.as_deref(),
            data.vertex_normals.as_deref(),
            facet_colours.as_deref(),
            data.facet_normals.as_deref(),
        )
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
fn bif_mesh(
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

/// `GEN_SPHERE3`: a quadrilateral mesh with vertex and facet normals.
pub(super) fn gen_sphere(
    place: Place<'_>,
    sphere: &ast::GenSphere3,
) -> Result<Operation, TranslateError> {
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
    bif_mesh(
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

/// `GEN_CIRCLE`: a fill area set of one contour in the plane z = 0.
pub(super) fn gen_circle(
    place: Place<'_>,
    circle: &ast::GenCircle,
) -> Result<Operation, TranslateError> {
    let [x, y] = circle.centre.unwrap_or([0.0, 0.0]);
    let ring = circle_points(
        place,
        circle.vertices,
        circle.radius,
        [x, y, 0.0],
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    )?;
    Ok(Operation::FillAreaSet3 {
        sets: vec![points3(&ring)],
    })
}

/// `GEN_CIRCLE3`: a fill area set with data of one contour.
pub(super) fn gen_circle3(
    place: Place<'_>,
    circle: &ast::GenCircle3,
) -> Result<Operation, TranslateError> {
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
