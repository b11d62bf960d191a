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
//!   w (above 0). Consecutive control points step along u, the protocol's
//!   columns: u order and `UKNOTS` go with the fast direction, whose count
//!   is the **second** of the two (`tests/dst.d11`: `3 9` with 9 points a
//!   row, 12 `UKNOTS` for order 3 and 6 `VKNOTS`). Missing knots are clamped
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

use phigs_protocol::Operation;

use super::{point3, Place, TranslateError, Translator};
use crate::bif::ast::{Colour, Entity, VertexData};

mod attributes;
mod nurbs;
mod primitives;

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
            Entity::Triangle3(strip) => self.triangle_strip(place, strip)?,
            Entity::QuadMesh3(mesh) => self.quad_mesh(place, mesh)?,
            Entity::IndexPolygons3(polygons) => self.index_polygons(place, polygons)?,
            Entity::GenSphere3(sphere) => primitives::gen_sphere(place, sphere)?,
            Entity::GenCircle(circle) => primitives::gen_circle(place, circle)?,
            Entity::GenCircle3(circle) => primitives::gen_circle3(place, circle)?,
            Entity::AnnotationText3(text) => Operation::AnnotationTextRelative3 {
                reference: point3(&text.reference),
                offset: point3(&text.offset),
                text: text.text.clone(),
            },
            Entity::NonUniformBsplineSurface(surface) => nurbs::surface(place, surface)?,
            Entity::NonUniformBsplineCurve(curve) => nurbs::curve(place, curve)?,
            entity => return attributes::attribute(place, entity, out),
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

    /// The vertex and the facet colours of the data groups `data` (each
    /// given directly or by index), once `EDGE_VISIBILITY` is refused.
    pub(super) fn vertex_and_facet_colours(
        &self,
        place: Place<'_>,
        data: &VertexData,
    ) -> Result<[Option<Vec<Colour>>; 2], TranslateError> {
        no_edge_visibility(place, data.edge_visibility.is_some())?;
        let vertex = self.data_colours(
            place,
            data.vertex_colours.as_ref(),
            data.vertex_colour_indices.as_ref(),
        )?;
        let facet = self.data_colours(
            place,
            data.facet_colours.as_ref(),
            data.facet_colour_indices.as_ref(),
        )?;
        Ok([vertex, facet])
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
