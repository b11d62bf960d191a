//! PHIGS PLUS lighting, shading, face culling and distinguishing, and depth
//! cueing (ISO/IEC 9592-4), computed on the CPU during tessellation so that
//! every backend draws the same vertex colours.
//!
//! # The reflectance model
//!
//! Lighting is done in world coordinates, where light source positions and
//! directions are given. At a surface point `P` with unit normal `N`,
//! intrinsic colour `Od` (the interior colour, or a facet or vertex colour),
//! reflectance coefficients `ka`, `kd`, `ks`, specular colour `Os` and
//! specular exponent `e`, and unit vector `V` from `P` towards the viewer,
//! the colour is, for each of red, green and blue, clamped to [0, 1]:
//!
//! ```text
//! NO_REFLECTANCE             Od
//! AMBIENT                    ka Od sum(ambient light colours)
//! AMBIENT_DIFFUSE            the above + kd Od sum(Lc a s max(0, N.L))
//! AMBIENT_DIFFUSE_SPECULAR   the above + ks Os sum(Lc a s max(0, R.V)^e)
//! ```
//!
//! summed over the active directional, positional and spot lights, where
//! `Lc` is the light's colour, `L` the unit vector from `P` towards the
//! light (the reverse of a directional light's direction of travel), `R =
//! 2 (N.L) N - L` the reflection of `L` about `N`, `a` the attenuation and
//! `s` the spot factor. A light adds nothing where `N.L <= 0` (it is behind
//! the surface), and its specular term nothing where `R.V <= 0`. This is the
//! Phong form with the reflection vector (not the half-way vector), as the
//! PEX sample implementation (`miLight.c`) computes PHIGS PLUS lighting.
//!
//! - Attenuation `a = 1 / (c1 + c2 d)` for positional and spot lights, `d`
//!   the distance from the light to `P`; 1 for directional lights, and 1
//!   where `c1 + c2 d` is not positive (no light is made infinitely bright).
//! - Spot factor `s = cos(t)^c` for spot lights, `t` the angle between the
//!   spot direction and the direction from the light to `P`, `c` the
//!   concentration, where `t` is less than the spread angle; 0 outside the
//!   cone; 1 for other lights.
//!
//! An active light index with no entry in the workstation's light source
//! table adds no light.
//!
//! # Shading, facing, culling and distinguishing
//!
//! A facet's geometric normal (from its vertices, or the facet normal
//! given) decides which way it faces: it is a back face when the normal
//! points away from the viewer, `N.V < 0` at the facet's centroid. With
//! face culling BACK_FACES back faces are not drawn, with FRONT_FACES front
//! faces are not, whatever the distinguishing mode. With face
//! distinguishing YES a back face is drawn with the back attributes (back
//! interior colour, shading method, reflectance equation and properties)
//! and lit as seen from its back: its normals are reversed. With NO every
//! facet uses the front attributes and its normals as given.
//!
//! Shading method NONE (flat) evaluates the reflectance once a facet, at its
//! centroid (the mean of its vertices) with its geometric normal and the
//! mean of its vertex colours, and draws the facet in that one colour.
//! COLOUR (Gouraud) evaluates it at each vertex with the vertex normal (the
//! geometric normal where the vertex has none) and the vertex colour, and
//! the rasterizers interpolate.
//!
//! # The viewer
//!
//! The viewer is found from the view's `npc_from_world` (mapping times
//! orientation), as the PEX sample implementation does: NPC looks along
//! -z, so the viewer is the NPC point at infinity (0, 0, 1, 0), and its
//! world form is `world_from_npc * (0, 0, 1, 0)`. For a parallel projection
//! that has `w = 0`: a constant direction towards the viewer (towards +z in
//! the view reference coordinates, along the direction of projection for an
//! oblique view). For a perspective projection it is the projection
//! reference point in world coordinates, and `V` runs from each point to
//! it. A singular view falls back to the world +z direction.
//!
//! # Depth cueing
//!
//! A depth cue entry whose mode is ALLOWED scales colours by depth: with NPC
//! depth `z` (larger nearer the viewer), back and front reference planes
//! `zb`, `zf` and back and front scale factors `sb`, `sf`, the scale is
//! `s = sb + (sf - sb) (z - zb) / (zf - zb)`, `sb` behind `zb` and `sf` in
//! front of `zf`, and the colour becomes `s colour + (1 - s) depth cue
//! colour`. SUPPRESSED leaves colours as they are. Depth cueing applies to
//! every primitive, after lighting.

use glam::{Mat4, Vec3, Vec4};
use phigs_protocol::{
    CullingMode, DepthCueMode, DistinguishingMode, LightSource, ReflectanceEquation, ShadingMethod,
};

use crate::traverse::{DrawItem, Side, Surface, Viewing};

/// Where the viewer is, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viewer {
    /// Infinitely far away in this (unit) direction: parallel projection.
    Direction(Vec3),
    /// At this point: the projection reference point of a perspective view.
    Point(Vec3),
}

impl Viewer {
    /// The viewer of a view whose world to homogeneous NPC transform is
    /// `npc_from_world` (see the module docs).
    pub fn of_view(npc_from_world: Mat4) -> Self {
        let fallback = Self::Direction(Vec3::Z);
        if npc_from_world.determinant() == 0.0 {
            return fallback;
        }
        let eye = npc_from_world.inverse() * Vec4::Z;
        if !eye.is_finite() {
            return fallback;
        }
        let direction = eye.truncate();
        if eye.w.abs() <= 1e-6 * direction.length() {
            Self::Direction(direction.normalize_or(Vec3::Z))
        } else {
            Self::Point(direction / eye.w)
        }
    }

    /// The unit vector from `point` towards the viewer.
    pub fn towards(&self, point: Vec3) -> Vec3 {
        match *self {
            Self::Direction(direction) => direction,
            Self::Point(eye) => (eye - point).normalize_or(Vec3::Z),
        }
    }
}

/// Reflectance properties with the specular colour bound to RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflectance {
    /// Ambient reflection coefficient.
    pub ambient: f32,
    /// Diffuse reflection coefficient.
    pub diffuse: f32,
    /// Specular reflection coefficient.
    pub specular: f32,
    /// Specular colour, RGB.
    pub specular_colour: [f32; 3],
    /// Specular exponent.
    pub exponent: f32,
}

impl Default for Reflectance {
    /// The traversal state list's initial properties: coefficients 1,
    /// white specular colour, exponent 0.
    fn default() -> Self {
        Self {
            ambient: 1.0,
            diffuse: 1.0,
            specular: 1.0,
            specular_colour: [1.0; 3],
            exponent: 0.0,
        }
    }
}

/// How one side of a surface is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FaceAttributes {
    /// Interior (or back interior) colour, RGB: the intrinsic colour of
    /// points that have none of their own.
    pub colour: [f32; 3],
    /// Flat or Gouraud.
    pub shading: ShadingMethod,
    /// Which terms of the reflectance model apply.
    pub equation: ReflectanceEquation,
    /// The reflectance coefficients.
    pub reflectance: Reflectance,
}

/// A depth cue table entry with its colour bound to RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthCue {
    /// Whether it cues.
    pub mode: DepthCueMode,
    /// Back and front reference planes, NPC z.
    pub reference_planes: [f32; 2],
    /// Back and front scale factors.
    pub scaling: [f32; 2],
    /// The colour blended towards, RGB.
    pub colour: [f32; 3],
}

impl DepthCue {
    /// Entry 0 of every depth cue table, and what undefined indices use:
    /// SUPPRESSED (the other values are those of the PEX sample
    /// implementation's entry 0).
    pub const SUPPRESSED: Self = Self {
        mode: DepthCueMode::Suppressed,
        reference_planes: [0.0, 1.0],
        scaling: [0.5, 1.0],
        colour: [0.0; 3],
    };

    /// `colour` cued for NPC depth `npc_z` (see the module docs).
    pub fn apply(&self, colour: [f32; 3], npc_z: f32) -> [f32; 3] {
        if self.mode == DepthCueMode::Suppressed {
            return colour;
        }
        let [back, front] = self.reference_planes;
        let [back_scale, front_scale] = self.scaling;
        let scale = if front > back {
            let t = ((npc_z - back) / (front - back)).clamp(0.0, 1.0);
            back_scale + (front_scale - back_scale) * t
        } else if npc_z >= front {
            front_scale
        } else {
            back_scale
        };
        if !scale.is_finite() {
            return colour;
        }
        std::array::from_fn(|k| {
            (scale * colour[k] + (1.0 - scale) * self.colour[k]).clamp(0.0, 1.0)
        })
    }
}

/// Which way a facet faces the viewer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Facing {
    /// Its geometric normal points towards the viewer (or across).
    Front,
    /// Its geometric normal points away from the viewer.
    Back,
}

/// A point of a surface as lighting sees it, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Position, world coordinates.
    pub world: Vec3,
    /// Vertex normal (world coordinates, any length), or `None` to use the
    /// facet's geometric normal.
    pub normal: Option<Vec3>,
    /// Intrinsic colour (a vertex or facet colour), or `None` for the
    /// interior colour of the side drawn (the back interior colour on a
    /// distinguished back face).
    pub colour: Option<[f32; 3]>,
}

/// How one facet is lit: the side drawn and its geometric normal as lit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FacetLight<'a> {
    side: &'a FaceAttributes,
    reversed: bool,
    centroid: Vec3,
    /// Unit, reversed with the side.
    geometric: Vec3,
}

impl FacetLight<'_> {
    /// The attributes of the side drawn.
    pub fn side(&self) -> &FaceAttributes {
        self.side
    }

    /// Whether the facet is a distinguished back face, lit with its
    /// normals reversed.
    pub fn reversed(&self) -> bool {
        self.reversed
    }
}

/// Shades the facets of one draw item: built once per item from the draw
/// list's viewing (light table, depth cue table, view) and the item's
/// surface attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct Shader {
    lights: Vec<LightSource>,
    viewer: Viewer,
    front: FaceAttributes,
    back: FaceAttributes,
    culling: CullingMode,
    distinguishing: DistinguishingMode,
    depth_cue: DepthCue,
}

impl Default for Shader {
    /// No light, the viewer towards +z, default attributes on both sides,
    /// nothing culled, no depth cueing.
    fn default() -> Self {
        Self::new(
            Vec::new(),
            Viewer::Direction(Vec3::Z),
            FaceAttributes::default(),
            FaceAttributes::default(),
            (CullingMode::None, DistinguishingMode::No),
            DepthCue::SUPPRESSED,
        )
    }
}

impl Shader {
    /// The shader of `item`, whose surface attributes are `surface`, of a
    /// draw list whose viewing is `viewing`, drawn with a view whose world
    /// to NPC transform is `npc_from_world`: the item's active lights that
    /// the light source table defines, its interior colour in front and
    /// back interior colour behind, and its depth cue entry.
    pub fn for_item(
        viewing: &Viewing,
        surface: &Surface,
        item: &DrawItem,
        npc_from_world: Mat4,
    ) -> Self {
        let lights = surface
            .lights
            .as_slice()
            .iter()
            .filter_map(|&index| viewing.light(i32::try_from(index).ok()?).copied())
            .collect();
        let face = |colour, side: &Side| FaceAttributes {
            colour,
            shading: side.shading,
            equation: side.equation,
            reflectance: side.reflectance,
        };
        Self::new(
            lights,
            Viewer::of_view(npc_from_world),
            face(item.colour.rgb, &surface.front),
            face(surface.back_colour.rgb, &surface.back),
            (surface.culling, surface.distinguishing),
            viewing.depth_cue(surface.depth_cue_index),
        )
    }

    /// A shader for the active `lights`, the `viewer`, the two sides'
    /// attributes, the culling and distinguishing modes and the depth cue
    /// entry in force.
    pub fn new(
        lights: Vec<LightSource>,
        viewer: Viewer,
        front: FaceAttributes,
        back: FaceAttributes,
        modes: (CullingMode, DistinguishingMode),
        depth_cue: DepthCue,
    ) -> Self {
        Self {
            lights,
            viewer,
            front,
            back,
            culling: modes.0,
            distinguishing: modes.1,
            depth_cue,
        }
    }

    /// Which way a facet with geometric normal `geometric_normal` at
    /// `centroid` faces.
    pub fn facing(&self, centroid: Vec3, geometric_normal: Vec3) -> Facing {
        if geometric_normal.dot(self.viewer.towards(centroid)) < 0.0 {
            Facing::Back
        } else {
            Facing::Front
        }
    }

    /// Whether face culling removes facets facing `facing`.
    pub fn culls(&self, facing: Facing) -> bool {
        matches!(
            (self.culling, facing),
            (CullingMode::BackFaces, Facing::Back) | (CullingMode::FrontFaces, Facing::Front)
        )
    }

    /// The attributes a facet facing `facing` is drawn with, and whether its
    /// normals are reversed for lighting.
    pub fn side(&self, facing: Facing) -> (&FaceAttributes, bool) {
        match (facing, self.distinguishing) {
            (Facing::Back, DistinguishingMode::Yes) => (&self.back, true),
            _ => (&self.front, false),
        }
    }

    /// The colours to draw a planar facet's vertices in (same order and
    /// length as `points`), or `None` when the facet is culled.
    /// `geometric_normal` is the facet's normal in world coordinates. Flat
    /// shading returns one colour repeated, Gouraud one per vertex. Depth
    /// cueing is not applied (see [`Shader::depth_cue`]).
    pub fn shade_facet(
        &self,
        points: &[SurfacePoint],
        geometric_normal: Vec3,
    ) -> Option<Vec<[f32; 3]>> {
        if points.is_empty() {
            return Some(Vec::new());
        }
        let centroid = points.iter().map(|p| p.world).sum::<Vec3>() / points.len() as f32;
        let light = self.light_facet(centroid, geometric_normal)?;
        match light.side.shading {
            ShadingMethod::None => Some(vec![self.shade_flat(&light, points); points.len()]),
            ShadingMethod::Colour => Some(
                points
                    .iter()
                    .map(|p| self.shade_vertex(&light, p))
                    .collect(),
            ),
        }
    }

    /// How a facet with its vertices' mean at `centroid` and geometric
    /// normal `geometric_normal` (world coordinates) is lit, or `None` when
    /// it is culled. [`Shader::shade_facet`] is this with
    /// [`Shader::shade_flat`] or [`Shader::shade_vertex`].
    pub fn light_facet(&self, centroid: Vec3, geometric_normal: Vec3) -> Option<FacetLight<'_>> {
        let facing = self.facing(centroid, geometric_normal);
        if self.culls(facing) {
            return None;
        }
        let (side, reversed) = self.side(facing);
        let sign = if reversed { -1.0 } else { 1.0 };
        Some(FacetLight {
            side,
            reversed,
            centroid,
            geometric: geometric_normal.normalize_or_zero() * sign,
        })
    }

    /// The one colour of a flat shaded facet lit as `light` says, whose
    /// vertices are `points`: the reflectance at its centroid with the mean
    /// of their colours.
    pub fn shade_flat(&self, light: &FacetLight, points: &[SurfacePoint]) -> [f32; 3] {
        let sum = points.iter().fold(Vec3::ZERO, |sum, p| {
            sum + Vec3::from_array(p.colour.unwrap_or(light.side.colour))
        });
        let colour = (sum / points.len() as f32).to_array();
        self.reflect(light.side, light.centroid, light.geometric, colour)
    }

    /// The Gouraud colour of the vertex `point` of a facet lit as `light`
    /// says. With a vertex normal that can be normalised, it depends on
    /// the facet only through [`FacetLight::reversed`] (the side drawn and
    /// the sign of the normal).
    pub fn shade_vertex(&self, light: &FacetLight, point: &SurfacePoint) -> [f32; 3] {
        let normal = point.normal.map_or(light.geometric, |n| {
            n.normalize_or(light.geometric) * if light.reversed { -1.0 } else { 1.0 }
        });
        let colour = point.colour.unwrap_or(light.side.colour);
        self.reflect(light.side, point.world, normal, colour)
    }

    /// Depth cueing of a colour at NPC depth `npc_z` (lines, markers, text,
    /// and every shaded colour).
    pub fn depth_cue(&self, colour: [f32; 3], npc_z: f32) -> [f32; 3] {
        self.depth_cue.apply(colour, npc_z)
    }

    /// Whether depth cueing changes colours at all.
    pub fn cues_depth(&self) -> bool {
        self.depth_cue.mode == DepthCueMode::Allowed
    }

    /// The reflectance equation of `side` at world point `point` with unit
    /// normal `normal` and intrinsic colour `colour`, clamped to [0, 1].
    pub fn reflect(
        &self,
        side: &FaceAttributes,
        point: Vec3,
        normal: Vec3,
        colour: [f32; 3],
    ) -> [f32; 3] {
        let intrinsic = Vec3::from_array(colour);
        let equation = side.equation;
        if equation == ReflectanceEquation::NoReflectance {
            return clamp(intrinsic);
        }
        let k = &side.reflectance;
        let specular_colour = Vec3::from_array(k.specular_colour);
        let view = self.viewer.towards(point);
        let mut ambient = Vec3::ZERO;
        let mut diffuse = Vec3::ZERO;
        let mut specular = Vec3::ZERO;
        let specular_too = equation == ReflectanceEquation::AmbientDiffuseSpecular;
        for light in &self.lights {
            let Some(incident) = incidence(light, point) else {
                if let LightSource::Ambient { colour } = light {
                    ambient += Vec3::from_array(*colour);
                }
                continue;
            };
            let n_dot_l = normal.dot(incident.towards_light);
            if n_dot_l <= 0.0 || incident.intensity == Vec3::ZERO {
                continue;
            }
            diffuse += incident.intensity * n_dot_l;
            if !specular_too {
                continue;
            }
            let reflected = 2.0 * n_dot_l * normal - incident.towards_light;
            let r_dot_v = reflected.normalize_or_zero().dot(view);
            if r_dot_v > 0.0 {
                specular += incident.intensity * r_dot_v.powf(k.exponent);
            }
        }
        let mut total = k.ambient * intrinsic * ambient;
        if equation != ReflectanceEquation::Ambient {
            total += k.diffuse * intrinsic * diffuse;
        }
        if specular_too {
            total += k.specular * specular_colour * specular;
        }
        clamp(total)
    }
}

/// Light arriving at a point from a directional, positional or spot light.
struct Incidence {
    /// Unit vector from the point towards the light.
    towards_light: Vec3,
    /// The light's colour times its attenuation and spot factor.
    intensity: Vec3,
}

/// How `light` arrives at `point`; `None` for ambient light.
fn incidence(light: &LightSource, point: Vec3) -> Option<Incidence> {
    let attenuated = |position: [f32; 3], [c1, c2]: [f32; 2]| {
        let to_light = Vec3::from_array(position) - point;
        let distance = to_light.length();
        let denominator = c1 + c2 * distance;
        let attenuation = if denominator > 0.0 && denominator.is_finite() {
            1.0 / denominator
        } else {
            1.0
        };
        (to_light.normalize_or_zero(), attenuation)
    };
    match *light {
        LightSource::Ambient { .. } => None,
        LightSource::Directional { colour, direction } => Some(Incidence {
            towards_light: -Vec3::from_array(direction).normalize_or_zero(),
            intensity: Vec3::from_array(colour),
        }),
        LightSource::Positional {
            colour,
            position,
            attenuation,
        } => {
            let (towards_light, attenuation) = attenuated(position, attenuation);
            Some(Incidence {
                towards_light,
                intensity: Vec3::from_array(colour) * attenuation,
            })
        }
        LightSource::Spot {
            colour,
            position,
            direction,
            concentration,
            attenuation,
            spread_angle,
        } => {
            let (towards_light, attenuation) = attenuated(position, attenuation);
            let cos_angle = Vec3::from_array(direction)
                .normalize_or_zero()
                .dot(-towards_light);
            let spot = if cos_angle > spread_angle.cos() {
                cos_angle.max(0.0).powf(concentration)
            } else {
                0.0
            };
            let intensity = Vec3::from_array(colour) * (attenuation * spot);
            Some(Incidence {
                towards_light,
                intensity: if intensity.is_finite() {
                    intensity
                } else {
                    Vec3::ZERO
                },
            })
        }
    }
}

fn clamp(colour: Vec3) -> [f32; 3] {
    let clamped = colour.clamp(Vec3::ZERO, Vec3::ONE);
    if clamped.is_finite() {
        clamped.to_array()
    } else {
        [0.0; 3]
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    const WHITE: [f32; 3] = [1.0; 3];

    fn close(a: [f32; 3], b: [f32; 3]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5)
    }

    fn side(equation: ReflectanceEquation, reflectance: Reflectance) -> FaceAttributes {
        FaceAttributes {
            colour: WHITE,
            shading: ShadingMethod::None,
            equation,
            reflectance,
        }
    }

    fn coefficients(ambient: f32, diffuse: f32, specular: f32, exponent: f32) -> Reflectance {
        Reflectance {
            ambient,
            diffuse,
            specular,
            specular_colour: WHITE,
            exponent,
        }
    }

    fn shader(lights: Vec<LightSource>, front: FaceAttributes) -> Shader {
        Shader::new(
            lights,
            Viewer::Direction(Vec3::Z),
            front,
            front,
            (CullingMode::None, DistinguishingMode::No),
            DepthCue::SUPPRESSED,
        )
    }

    fn at(point: Vec3, colour: Option<[f32; 3]>) -> SurfacePoint {
        SurfacePoint {
            world: point,
            normal: None,
            colour,
        }
    }

    fn square() -> Vec<SurfacePoint> {
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .map(|(x, y)| at(Vec3::new(x, y, 0.0), None))
            .to_vec()
    }

    #[test]
    fn no_reflectance_draws_the_intrinsic_colour() {
        let s = shader(
            vec![],
            side(
                ReflectanceEquation::NoReflectance,
                coefficients(0.0, 0.0, 0.0, 0.0),
            ),
        );
        let colours = s.shade_facet(&[at(Vec3::ZERO, Some([0.2, 0.4, 0.6]))], Vec3::Z);
        assert_eq!(colours, Some(vec![[0.2, 0.4, 0.6]]));
    }

    #[test]
    fn ambient_is_ka_times_the_sum_of_ambient_lights_times_the_colour() {
        let lights = vec![
            LightSource::Ambient {
                colour: [0.5, 0.25, 0.0],
            },
            LightSource::Ambient {
                colour: [0.25, 0.25, 1.0],
            },
            LightSource::Directional {
                colour: WHITE,
                direction: [0.0, 0.0, -1.0],
            },
        ];
        let s = shader(
            lights,
            side(
                ReflectanceEquation::Ambient,
                coefficients(0.5, 1.0, 1.0, 1.0),
            ),
        );
        let colours = s
            .shade_facet(&[at(Vec3::ZERO, Some([1.0, 1.0, 0.5]))], Vec3::Z)
            .unwrap();
        // 0.5 * (0.75, 0.5, 1.0) * (1, 1, 0.5); the directional light is not ambient.
        assert!(close(colours[0], [0.375, 0.25, 0.25]), "{colours:?}");
    }

    #[test]
    fn diffuse_follows_the_cosine_and_attenuation() {
        // Light travelling along (0, -1, -1): N.L = cos 45 degrees.
        let directional = vec![LightSource::Directional {
            colour: WHITE,
            direction: [0.0, -1.0, -1.0],
        }];
        let s = shader(
            directional,
            side(
                ReflectanceEquation::AmbientDiffuse,
                coefficients(1.0, 0.5, 0.0, 0.0),
            ),
        );
        let c = s.shade_facet(&square(), Vec3::Z).unwrap()[0];
        assert!(
            close(c, [0.5 * std::f32::consts::FRAC_1_SQRT_2; 3]),
            "{c:?}"
        );
        // A positional light 2 above the centroid, attenuation 1 / (1 + 0.5 * 2) = 0.5.
        let positional = vec![LightSource::Positional {
            colour: WHITE,
            position: [0.5, 0.5, 2.0],
            attenuation: [1.0, 0.5],
        }];
        let s = shader(
            positional,
            side(
                ReflectanceEquation::AmbientDiffuse,
                coefficients(1.0, 1.0, 0.0, 0.0),
            ),
        );
        let c = s.shade_facet(&square(), Vec3::Z).unwrap()[0];
        assert!(close(c, [0.5; 3]), "{c:?}");
        // Behind the surface: nothing.
        let c = s.shade_facet(&square(), -Vec3::Z).unwrap()[0];
        assert!(close(c, [0.0; 3]), "{c:?}");
    }

    #[test]
    fn spots_light_inside_their_cone_by_cos_to_the_concentration() {
        let spot = |spread_angle: f32| LightSource::Spot {
            colour: WHITE,
            position: [0.0, 0.0, 1.0],
            direction: [0.0, 0.0, -1.0],
            concentration: 2.0,
            attenuation: [1.0, 0.0],
            spread_angle,
        };
        let eq = side(
            ReflectanceEquation::AmbientDiffuse,
            coefficients(0.0, 1.0, 0.0, 0.0),
        );
        // The point (1, 0, 0) is 45 degrees off the axis: spot cos^2 = 0.5,
        // N.L = cos 45.
        let point = [at(Vec3::X, None)];
        let inside = shader(vec![spot(0.8)], eq)
            .shade_facet(&point, Vec3::Z)
            .unwrap()[0];
        assert!(
            close(inside, [0.5 * std::f32::consts::FRAC_1_SQRT_2; 3]),
            "{inside:?}"
        );
        let outside = shader(vec![spot(0.7)], eq)
            .shade_facet(&point, Vec3::Z)
            .unwrap()[0];
        assert!(close(outside, [0.0; 3]), "{outside:?}");
    }

    #[test]
    fn specular_uses_the_reflection_vector_and_the_specular_colour() {
        // Light straight down onto a surface seen from +z: R = V, R.V = 1.
        let lights = vec![LightSource::Directional {
            colour: WHITE,
            direction: [0.0, 0.0, -1.0],
        }];
        let mut k = coefficients(0.0, 0.0, 0.5, 10.0);
        k.specular_colour = [1.0, 0.0, 0.5];
        let s = shader(
            lights.clone(),
            side(ReflectanceEquation::AmbientDiffuseSpecular, k),
        );
        let c = s.shade_facet(&square(), Vec3::Z).unwrap()[0];
        assert!(close(c, [0.5, 0.0, 0.25]), "{c:?}");
        // Light at 45 degrees in y-z: R at 45 degrees the other way, R.V = cos 45, ^2 = 0.5.
        let tilted = vec![LightSource::Directional {
            colour: WHITE,
            direction: [0.0, 1.0, -1.0],
        }];
        let s = shader(
            tilted,
            side(
                ReflectanceEquation::AmbientDiffuseSpecular,
                coefficients(0.0, 0.0, 1.0, 2.0),
            ),
        );
        let c = s.shade_facet(&square(), Vec3::Z).unwrap()[0];
        assert!(close(c, [0.5; 3]), "{c:?}");
        // AMBIENT_DIFFUSE ignores it.
        let s = shader(lights, side(ReflectanceEquation::AmbientDiffuse, k));
        assert!(close(
            s.shade_facet(&square(), Vec3::Z).unwrap()[0],
            [0.0; 3]
        ));
    }

    #[test]
    fn sums_are_clamped_to_one() {
        let lights = vec![LightSource::Ambient {
            colour: [3.0, 0.5, 1.0],
        }];
        let s = shader(
            lights,
            side(
                ReflectanceEquation::Ambient,
                coefficients(1.0, 0.0, 0.0, 0.0),
            ),
        );
        assert_eq!(
            s.shade_facet(&square(), Vec3::Z).unwrap()[0],
            [1.0, 0.5, 1.0]
        );
    }

    #[test]
    fn gouraud_shades_each_vertex_and_flat_the_centroid() {
        // A positional light over vertex 0 with attenuation 1 / d.
        let lights = vec![LightSource::Positional {
            colour: WHITE,
            position: [0.0, 0.0, 1.0],
            attenuation: [0.0, 1.0],
        }];
        let mut front = side(
            ReflectanceEquation::AmbientDiffuse,
            coefficients(0.0, 1.0, 0.0, 0.0),
        );
        front.shading = ShadingMethod::Colour;
        let colours = shader(lights.clone(), front)
            .shade_facet(&square(), Vec3::Z)
            .unwrap();
        // Vertex 0: d = 1, N.L = 1. Vertex 2: d = sqrt 3, N.L = 1 / sqrt 3: 1/3.
        assert!(close(colours[0], [1.0; 3]));
        assert!(close(colours[2], [1.0 / 3.0; 3]), "{colours:?}");
        front.shading = ShadingMethod::None;
        let colours = shader(lights, front)
            .shade_facet(&square(), Vec3::Z)
            .unwrap();
        // Centroid (0.5, 0.5, 0): d^2 = 1.5, N.L = 1 / d, so 1 / d^2 = 2/3.
        assert_eq!(colours.len(), 4);
        assert!(
            colours.iter().all(|&c| close(c, [2.0 / 3.0; 3])),
            "{colours:?}"
        );
    }

    #[test]
    fn back_faces_are_culled_or_distinguished() {
        let lights = vec![LightSource::Ambient { colour: WHITE }];
        let front = side(
            ReflectanceEquation::Ambient,
            coefficients(1.0, 0.0, 0.0, 0.0),
        );
        let mut back = front;
        back.colour = [0.0, 1.0, 0.0];
        back.reflectance.ambient = 0.5;
        let make = |culling, distinguishing| {
            Shader::new(
                lights.clone(),
                Viewer::Direction(Vec3::Z),
                front,
                back,
                (culling, distinguishing),
                DepthCue::SUPPRESSED,
            )
        };
        let away = -Vec3::Z;
        let plain = make(CullingMode::None, DistinguishingMode::No);
        assert_eq!(plain.shade_facet(&square(), away).unwrap()[0], WHITE);
        let distinguished = make(CullingMode::None, DistinguishingMode::Yes);
        assert_eq!(
            distinguished.shade_facet(&square(), away).unwrap()[0],
            [0.0, 0.5, 0.0]
        );
        assert_eq!(
            distinguished.shade_facet(&square(), Vec3::Z).unwrap()[0],
            WHITE
        );
        let culled = make(CullingMode::BackFaces, DistinguishingMode::No);
        assert_eq!(culled.shade_facet(&square(), away), None);
        assert!(culled.shade_facet(&square(), Vec3::Z).is_some());
        let front_culled = make(CullingMode::FrontFaces, DistinguishingMode::Yes);
        assert_eq!(front_culled.shade_facet(&square(), Vec3::Z), None);
    }

    #[test]
    fn distinguished_back_faces_are_lit_from_behind() {
        let lights = vec![LightSource::Directional {
            colour: WHITE,
            direction: [0.0, 0.0, -1.0],
        }];
        let lit = side(
            ReflectanceEquation::AmbientDiffuse,
            coefficients(0.0, 1.0, 0.0, 0.0),
        );
        let s = Shader::new(
            lights,
            Viewer::Direction(Vec3::Z),
            lit,
            lit,
            (CullingMode::None, DistinguishingMode::Yes),
            DepthCue::SUPPRESSED,
        );
        assert_eq!(s.shade_facet(&square(), -Vec3::Z).unwrap()[0], WHITE);
    }

    #[test]
    fn the_viewer_comes_from_the_view() {
        assert_eq!(Viewer::of_view(Mat4::IDENTITY), Viewer::Direction(Vec3::Z));
        // A view that turns world +x into NPC +z: the viewer is towards +x.
        let rotated = Mat4::from_rotation_y(-std::f32::consts::FRAC_PI_2);
        match Viewer::of_view(rotated) {
            Viewer::Direction(d) => assert!(d.abs_diff_eq(Vec3::X, 1e-6), "{d:?}"),
            other => panic!("{other:?}"),
        }
        // Perspective with the projection reference point at z = 2: NPC w = 2 - z.
        let perspective = Mat4::from_cols(
            Vec4::X * 2.0,
            Vec4::Y * 2.0,
            Vec4::new(0.0, 0.0, 1.0, -1.0),
            Vec4::W * 2.0,
        );
        match Viewer::of_view(perspective) {
            Viewer::Point(p) => assert!(p.abs_diff_eq(Vec3::new(0.0, 0.0, 2.0), 1e-5), "{p:?}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(Viewer::of_view(Mat4::ZERO), Viewer::Direction(Vec3::Z));
    }

    #[test]
    fn depth_cueing_is_linear_between_the_planes_and_clamped_outside() {
        let cue = DepthCue {
            mode: DepthCueMode::Allowed,
            reference_planes: [0.2, 0.6],
            scaling: [0.0, 1.0],
            colour: [0.0, 0.0, 1.0],
        };
        assert_eq!(cue.apply([1.0, 0.0, 0.0], 0.6), [1.0, 0.0, 0.0]);
        assert_eq!(cue.apply([1.0, 0.0, 0.0], 0.9), [1.0, 0.0, 0.0]);
        assert_eq!(cue.apply([1.0, 0.0, 0.0], 0.1), [0.0, 0.0, 1.0]);
        assert!(close(cue.apply([1.0, 0.0, 0.0], 0.3), [0.25, 0.0, 0.75]));
        assert_eq!(DepthCue::SUPPRESSED.apply([0.5; 3], 0.0), [0.5; 3]);
        let coincident = DepthCue {
            reference_planes: [0.5, 0.5],
            ..cue
        };
        assert_eq!(coincident.apply([1.0; 3], 0.5), [1.0; 3]);
        assert_eq!(coincident.apply([1.0; 3], 0.4), [0.0, 0.0, 1.0]);
    }
}
