//! The traversal state list: every attribute, transform and clipping value
//! in force at one point of a traversal (ISO 9592 4.5 and PHIGS PLUS).
//!
//! [`TraversalState::default`] is the state every posted root starts with,
//! ISO 9592's initial values:
//!
//! | entry | initial value |
//! |---|---|
//! | polyline index, linetype | 1, 1 (solid) |
//! | linewidth scale factor | 1.0 |
//! | polyline colour | index 1 |
//! | polymarker index, marker type | 1, 3 (asterisk) |
//! | marker size scale factor | 1.0 |
//! | polymarker colour | index 1 |
//! | text index, text font, text precision | 1, 1, STRING |
//! | character expansion factor, character spacing | 1.0, 0.0 |
//! | text colour | index 1 |
//! | character height, character up vector | 0.01, (0, 1) |
//! | text path, text alignment | RIGHT, (NORMAL, NORMAL) |
//! | annotation text character height, up vector | 0.01, (0, 1) |
//! | annotation text path, alignment, annotation style | RIGHT, (NORMAL, NORMAL), 1 (unconnected) |
//! | interior index, interior style, interior style index | 1, HOLLOW, 1 |
//! | interior colour | index 1 |
//! | edge index, edge flag, edgetype | 1, OFF, 1 (solid) |
//! | edgewidth scale factor | 1.0 |
//! | edge colour | index 1 |
//! | pattern size | (1, 1) |
//! | pattern reference point, pattern reference vectors | (0, 0, 0), (1, 0, 0) and (0, 1, 0) |
//! | the 18 aspect source flags | INDIVIDUAL |
//! | name set | empty |
//! | view index, HLHSR identifier, pick identifier | 0, 0, 0 |
//! | local and global modelling transforms | identity |
//! | modelling clipping volume | all of world coordinates (no half-spaces) |
//! | modelling clipping indicator | NOCLIP |
//! | curve approximation criteria (PHIGS PLUS) | WORKSTATION_DEPENDENT, 1.0 |
//! | surface approximation criteria (PHIGS PLUS) | WORKSTATION_DEPENDENT, (1.0, 1.0) |
//! | polyline shading method (PHIGS PLUS) | NONE |
//! | shading, reflectance, back-face, light, culling and depth cue attributes (PHIGS PLUS) | see [`SurfaceState`] |
//!
//! Modelling clipping half-spaces are kept in world coordinates: each is
//! transformed by the composite modelling transform in force when its
//! `set_modelling_clipping_volume3` element is traversed, so later changes
//! of the transforms do not move it. A half-space whose composite transform
//! is singular has no world-coordinate form and is left out of the volume.

use std::sync::Arc;

use glam::{Mat4, Vec3, Vec4};
use phigs_protocol::{
    Aspect, AspectSource, ClipIndicator, ClipOperator, CompositionType, CurveApproximation,
    EdgeFlag, GeneralColour, HalfSpace3, HorizontalAlignment, InteriorStyle, PolylineShadingMethod,
    SurfaceApproximation, TextPath, TextPrecision, VerticalAlignment,
};

use super::surface::SurfaceState;
use crate::css::Element;

/// The attributes and transforms in force at one point of a traversal.
/// [`Default`] gives the PHIGS initial values (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct TraversalState {
    /// Polyline attributes.
    pub polyline: PolylineState,
    /// Polymarker attributes.
    pub polymarker: PolymarkerState,
    /// Text attributes.
    pub text: TextState,
    /// Annotation text attributes.
    pub annotation: AnnotationState,
    /// Interior (fill area) attributes.
    pub interior: InteriorState,
    /// Edge attributes.
    pub edge: EdgeState,
    /// Where interior style PATTERN puts the pattern.
    pub pattern: PatternState,
    /// The 18 aspect source flags.
    pub aspect_sources: AspectSources,
    /// The current name set, for filters and picking.
    pub names: NameSet,
    /// View table index.
    pub view_index: i32,
    /// Hidden line and hidden surface removal identifier.
    pub hlhsr_id: i32,
    /// Pick identifier.
    pub pick_id: i32,
    /// Modelling clipping indicator.
    pub clip_indicator: ClipIndicator,
    /// Curve approximation criteria type and value (PHIGS PLUS).
    pub curve_approximation: (CurveApproximation, f32),
    /// Surface approximation criteria type and u, v values (PHIGS PLUS).
    pub surface_approximation: (SurfaceApproximation, [f32; 2]),
    /// Polyline shading method (PHIGS PLUS).
    pub polyline_shading: PolylineShadingMethod,
    /// The PHIGS PLUS surface attributes: shading, reflectance, back
    /// faces, light source state, culling, distinguishing, depth cue index
    /// (initial values in [`SurfaceState`]).
    pub surface: SurfaceState,
    local: Mat4,
    global: Mat4,
    /// Where the traversal root's network is placed in the world (a FIGURE
    /// node's `world_from_node`; identity for a posted structure).
    world_from_root: Mat4,
    world_from_model: Mat4,
    clip_volume: ClipVolume,
    inherited_clip_volume: ClipVolume,
}

/// Individual polyline attributes and the polyline bundle index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolylineState {
    /// Linetype: 1 solid, 2 dashed, 3 dotted, 4 dash-dotted.
    pub linetype: i32,
    /// Linewidth scale factor.
    pub linewidth_scale: f32,
    /// Polyline colour.
    pub colour: GeneralColour,
    /// Polyline bundle index.
    pub index: i32,
}

/// Individual polymarker attributes and the polymarker bundle index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolymarkerState {
    /// Marker type, 1 to 5.
    pub marker_type: i32,
    /// Marker size scale factor.
    pub size_scale: f32,
    /// Polymarker colour.
    pub colour: GeneralColour,
    /// Polymarker bundle index.
    pub index: i32,
}

/// Individual text attributes, the geometric text attributes and the text
/// bundle index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextState {
    /// Text font.
    pub font: i32,
    /// Text precision.
    pub precision: TextPrecision,
    /// Character expansion factor.
    pub expansion: f32,
    /// Character spacing, as a fraction of the character height.
    pub spacing: f32,
    /// Text colour.
    pub colour: GeneralColour,
    /// Character height in modelling coordinates.
    pub height: f32,
    /// Character up vector.
    pub up: [f32; 2],
    /// Text path.
    pub path: TextPath,
    /// Horizontal text alignment.
    pub horizontal_alignment: HorizontalAlignment,
    /// Vertical text alignment.
    pub vertical_alignment: VerticalAlignment,
    /// Text bundle index.
    pub index: i32,
}

/// The geometric annotation text attributes and the annotation style.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnnotationState {
    /// Annotation text character height in NPC.
    pub height: f32,
    /// Annotation text character up vector.
    pub up: [f32; 2],
    /// Annotation text path.
    pub path: TextPath,
    /// Horizontal annotation text alignment.
    pub horizontal_alignment: HorizontalAlignment,
    /// Vertical annotation text alignment.
    pub vertical_alignment: VerticalAlignment,
    /// Annotation style: 1 unconnected, 2 lead line.
    pub style: i32,
}

/// Individual interior attributes and the interior bundle index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InteriorState {
    /// Interior style.
    pub style: InteriorStyle,
    /// Interior style index: the pattern or hatch index.
    pub style_index: i32,
    /// Interior colour.
    pub colour: GeneralColour,
    /// Interior bundle index.
    pub index: i32,
}

/// The pattern size, reference point and reference vectors, in modelling
/// coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternState {
    /// Width and height of one repetition of the pattern.
    pub size: [f32; 2],
    /// Where a repetition of the pattern starts.
    pub reference_point: Vec3,
    /// The directions of the pattern's width and of its height.
    pub vectors: [Vec3; 2],
}

/// Individual edge attributes and the edge bundle index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeState {
    /// Edge flag.
    pub flag: EdgeFlag,
    /// Edgetype: 1 solid, 2 dashed, 3 dotted, 4 dash-dotted.
    pub edgetype: i32,
    /// Edgewidth scale factor.
    pub width_scale: f32,
    /// Edge colour.
    pub colour: GeneralColour,
    /// Edge bundle index.
    pub index: i32,
}

/// The 18 aspect source flags, one bit each: set means BUNDLED.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AspectSources {
    bundled: u32,
}

impl AspectSources {
    /// Where `aspect` takes its value from.
    pub fn source(self, aspect: Aspect) -> AspectSource {
        if self.is_bundled(aspect) {
            AspectSource::Bundled
        } else {
            AspectSource::Individual
        }
    }

    /// Whether `aspect` takes its value from the bundle.
    pub fn is_bundled(self, aspect: Aspect) -> bool {
        self.bundled & Self::bit(aspect) != 0
    }

    /// Sets where `aspect` takes its value from.
    pub fn set(&mut self, aspect: Aspect, source: AspectSource) {
        match source {
            AspectSource::Bundled => self.bundled |= Self::bit(aspect),
            AspectSource::Individual => self.bundled &= !Self::bit(aspect),
        }
    }

    fn bit(aspect: Aspect) -> u32 {
        let position = match aspect {
            Aspect::Linetype => 0,
            Aspect::LinewidthScaleFactor => 1,
            Aspect::PolylineColour => 2,
            Aspect::MarkerType => 3,
            Aspect::MarkerSizeScaleFactor => 4,
            Aspect::PolymarkerColour => 5,
            Aspect::TextFont => 6,
            Aspect::TextPrecision => 7,
            Aspect::CharacterExpansionFactor => 8,
            Aspect::CharacterSpacing => 9,
            Aspect::TextColour => 10,
            Aspect::InteriorStyle => 11,
            Aspect::InteriorStyleIndex => 12,
            Aspect::InteriorColour => 13,
            Aspect::EdgeFlag => 14,
            Aspect::Edgetype => 15,
            Aspect::EdgewidthScaleFactor => 16,
            Aspect::EdgeColour => 17,
        };
        1 << position
    }
}

/// A set of names: ascending, each once. The empty set allocates nothing.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NameSet {
    names: Option<Arc<[u32]>>,
}

impl NameSet {
    /// The names, ascending.
    pub fn as_slice(&self) -> &[u32] {
        self.names.as_deref().unwrap_or(&[])
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.names.is_none()
    }

    /// Whether `name` is in the set.
    pub fn contains(&self, name: u32) -> bool {
        self.as_slice().binary_search(&name).is_ok()
    }

    /// Whether at least one of `names` is in the set.
    pub fn meets(&self, names: &[u32]) -> bool {
        !self.is_empty() && names.iter().any(|&name| self.contains(name))
    }

    /// Adds `names` to the set.
    pub fn add(&mut self, names: &[u32]) {
        if names.iter().all(|&name| self.contains(name)) {
            return;
        }
        let mut all: Vec<u32> = self.as_slice().iter().chain(names).copied().collect();
        all.sort_unstable();
        all.dedup();
        self.names = Some(all.into());
    }

    /// Removes `names` from the set.
    pub fn remove(&mut self, names: &[u32]) {
        if !names.iter().any(|&name| self.contains(name)) {
            return;
        }
        let kept: Vec<u32> = self
            .as_slice()
            .iter()
            .copied()
            .filter(|name| !names.contains(name))
            .collect();
        self.names = if kept.is_empty() {
            None
        } else {
            Some(kept.into())
        };
    }
}

impl FromIterator<u32> for NameSet {
    fn from_iter<I: IntoIterator<Item = u32>>(names: I) -> Self {
        let mut set = Self::default();
        set.add(&names.into_iter().collect::<Vec<_>>());
        set
    }
}

/// A modelling clipping volume: the intersection of half-spaces of world
/// coordinates. Each plane `(a, b, c, d)` keeps the points with
/// `a x + b y + c z + d >= 0`, and `(a, b, c)` has length 1. No planes is
/// all of world coordinates; the empty volume allocates nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClipVolume {
    planes: Option<Arc<[Vec4]>>,
}

impl ClipVolume {
    /// The planes.
    pub fn planes(&self) -> &[Vec4] {
        self.planes.as_deref().unwrap_or(&[])
    }

    /// Whether the volume is all of world coordinates (has no planes).
    pub fn is_unbounded(&self) -> bool {
        self.planes.is_none()
    }

    /// The volume of `planes`, already in world coordinates with unit
    /// normals.
    pub fn from_planes(planes: Vec<Vec4>) -> Self {
        Self {
            planes: if planes.is_empty() {
                None
            } else {
                Some(planes.into())
            },
        }
    }

    /// Whether world point `point` is inside the volume (on a boundary
    /// counts as inside).
    pub fn contains(&self, point: Vec3) -> bool {
        self.planes()
            .iter()
            .all(|plane| plane.dot(point.extend(1.0)) >= 0.0)
    }

    /// This volume intersected with `other`.
    fn intersect(&self, other: Self) -> Self {
        if self.is_unbounded() {
            return other;
        }
        if other.is_unbounded() {
            return self.clone();
        }
        Self::from_planes([self.planes(), other.planes()].concat())
    }

    /// `half_spaces` in modelling coordinates, transformed to world
    /// coordinates by `world_from_model`.
    fn from_half_spaces(half_spaces: &[HalfSpace3], world_from_model: Mat4) -> Self {
        // A plane as a row vector p transforms to p * inverse(M), that is
        // inverse(M)^T p as a column.
        let determinant = world_from_model.determinant();
        let plane_transform = world_from_model.inverse().transpose();
        if determinant == 0.0 || !determinant.is_finite() || !plane_transform.is_finite() {
            return Self::default();
        }
        let planes = half_spaces
            .iter()
            .filter_map(|half_space| {
                let normal = Vec3::from_array(half_space.normal);
                let point = Vec3::from_array(half_space.point);
                let world = plane_transform * normal.extend(-normal.dot(point));
                let length = world.truncate().length();
                (length.is_finite() && length > 0.0 && world.w.is_finite()).then(|| world / length)
            })
            .collect();
        Self::from_planes(planes)
    }
}

impl Default for TraversalState {
    fn default() -> Self {
        let one = GeneralColour::Indirect(1);
        Self {
            polyline: PolylineState {
                linetype: 1,
                linewidth_scale: 1.0,
                colour: one,
                index: 1,
            },
            polymarker: PolymarkerState {
                marker_type: 3,
                size_scale: 1.0,
                colour: one,
                index: 1,
            },
            text: TextState {
                font: 1,
                precision: TextPrecision::String,
                expansion: 1.0,
                spacing: 0.0,
                colour: one,
                height: 0.01,
                up: [0.0, 1.0],
                path: TextPath::Right,
                horizontal_alignment: HorizontalAlignment::Normal,
                vertical_alignment: VerticalAlignment::Normal,
                index: 1,
            },
            annotation: AnnotationState {
                height: 0.01,
                up: [0.0, 1.0],
                path: TextPath::Right,
                horizontal_alignment: HorizontalAlignment::Normal,
                vertical_alignment: VerticalAlignment::Normal,
                style: 1,
            },
            interior: InteriorState {
                style: InteriorStyle::Hollow,
                style_index: 1,
                colour: one,
                index: 1,
            },
            edge: EdgeState {
                flag: EdgeFlag::Off,
                edgetype: 1,
                width_scale: 1.0,
                colour: one,
                index: 1,
            },
            pattern: PatternState {
                size: [1.0, 1.0],
                reference_point: Vec3::ZERO,
                vectors: [Vec3::X, Vec3::Y],
            },
            aspect_sources: AspectSources::default(),
            names: NameSet::default(),
            view_index: 0,
            hlhsr_id: 0,
            pick_id: 0,
            clip_indicator: ClipIndicator::NoClip,
            curve_approximation: (CurveApproximation::WorkstationDependent, 1.0),
            surface_approximation: (SurfaceApproximation::WorkstationDependent, [1.0, 1.0]),
            polyline_shading: PolylineShadingMethod::None,
            surface: SurfaceState::default(),
            local: Mat4::IDENTITY,
            global: Mat4::IDENTITY,
            world_from_root: Mat4::IDENTITY,
            world_from_model: Mat4::IDENTITY,
            clip_volume: ClipVolume::default(),
            inherited_clip_volume: ClipVolume::default(),
        }
    }
}

impl TraversalState {
    /// The state a root whose network is placed by `world_from_root` starts
    /// with: the initial values, the composite modelling transform being
    /// `world_from_root` times the one the network sets up.
    pub fn placed(world_from_root: Mat4) -> Self {
        Self {
            world_from_root,
            world_from_model: world_from_root,
            ..Self::default()
        }
    }

    /// The composite modelling transform: the root's placement times global
    /// times local.
    pub fn world_from_model(&self) -> Mat4 {
        self.world_from_model
    }

    /// The local modelling transform.
    pub fn local(&self) -> Mat4 {
        self.local
    }

    /// The global modelling transform.
    pub fn global(&self) -> Mat4 {
        self.global
    }

    /// The current modelling clipping volume, in world coordinates.
    pub fn clip_volume(&self) -> &ClipVolume {
        &self.clip_volume
    }

    /// The volume that primitives are clipped to now: the modelling
    /// clipping volume when the indicator is CLIP, otherwise none.
    pub fn active_clip_volume(&self) -> ClipVolume {
        match self.clip_indicator {
            ClipIndicator::Clip => self.clip_volume.clone(),
            ClipIndicator::NoClip => ClipVolume::default(),
        }
    }

    /// The state a child structure starts with under `execute_structure`:
    /// everything inherited, but the global transform is the parent's
    /// composite, the local transform is identity, and the volume that
    /// `restore_modelling_clipping_volume` goes back to is the current one.
    pub fn for_child(&self) -> Self {
        Self {
            global: self.composite(),
            local: Mat4::IDENTITY,
            inherited_clip_volume: self.clip_volume.clone(),
            ..self.clone()
        }
    }

    /// Applies one element. Attribute, transform and clipping elements
    /// change the state; output primitives, `execute_structure` (which the
    /// traverser follows), labels and application data leave it as it is.
    pub fn apply(&mut self, element: &Element) {
        match element {
            Element::Polyline3(_)
            | Element::Polymarker3(_)
            | Element::FillArea3(_)
            | Element::FillAreaSet3(_)
            | Element::CellArray3(_)
            | Element::Text3(_)
            | Element::Text(_)
            | Element::AnnotationTextRelative3(_)
            | Element::PolylineSet3Data(_)
            | Element::FillArea3Data(_)
            | Element::FillAreaSet3Data(_)
            | Element::SetOfFillAreaSet3Data(_)
            | Element::TriangleStrip3Data(_)
            | Element::QuadrilateralMesh3Data(_)
            | Element::NonUniformBSplineCurve(_)
            | Element::NonUniformBSplineSurface(_)
            | Element::ExecuteStructure(_)
            | Element::Label(_)
            | Element::ApplicationData(_) => {}
            Element::PolylineColourIndex(i) => self.polyline.colour = GeneralColour::Indirect(*i),
            Element::PolylineColour(colour) => self.polyline.colour = *colour,
            Element::LinewidthScaleFactor(s) => self.polyline.linewidth_scale = *s,
            Element::Linetype(t) => self.polyline.linetype = *t,
            Element::PolylineIndex(i) => self.polyline.index = *i,
            Element::PolymarkerColourIndex(i) => {
                self.polymarker.colour = GeneralColour::Indirect(*i);
            }
            Element::PolymarkerColour(colour) => self.polymarker.colour = *colour,
            Element::MarkerType(t) => self.polymarker.marker_type = *t,
            Element::MarkerSizeScaleFactor(s) => self.polymarker.size_scale = *s,
            Element::PolymarkerIndex(i) => self.polymarker.index = *i,
            Element::TextFont(font) => self.text.font = *font,
            Element::TextPrecision(precision) => self.text.precision = *precision,
            Element::CharacterExpansionFactor(f) => self.text.expansion = *f,
            Element::CharacterSpacing(s) => self.text.spacing = *s,
            Element::TextColourIndex(i) => self.text.colour = GeneralColour::Indirect(*i),
            Element::TextColour(colour) => self.text.colour = *colour,
            Element::CharacterHeight(h) => self.text.height = *h,
            Element::CharacterUpVector(up) => self.text.up = *up,
            Element::TextPath(path) => self.text.path = *path,
            Element::TextAlignment(horizontal, vertical) => {
                self.text.horizontal_alignment = *horizontal;
                self.text.vertical_alignment = *vertical;
            }
            Element::TextIndex(i) => self.text.index = *i,
            Element::AnnotationCharacterHeight(height) => self.annotation.height = *height,
            Element::AnnotationCharacterUpVector(up) => self.annotation.up = *up,
            Element::AnnotationTextPath(path) => self.annotation.path = *path,
            Element::AnnotationTextAlignment(horizontal, vertical) => {
                self.annotation.horizontal_alignment = *horizontal;
                self.annotation.vertical_alignment = *vertical;
            }
            Element::AnnotationStyle(style) => self.annotation.style = *style,
            Element::InteriorColourIndex(i) => self.interior.colour = GeneralColour::Indirect(*i),
            Element::InteriorColour(colour) => self.interior.colour = *colour,
            Element::InteriorStyle(s) => self.interior.style = *s,
            Element::InteriorStyleIndex(i) => self.interior.style_index = *i,
            Element::InteriorIndex(i) => self.interior.index = *i,
            Element::EdgeFlag(flag) => self.edge.flag = *flag,
            Element::Edgetype(t) => self.edge.edgetype = *t,
            Element::EdgewidthScaleFactor(s) => self.edge.width_scale = *s,
            Element::EdgeColourIndex(i) => self.edge.colour = GeneralColour::Indirect(*i),
            Element::EdgeColour(colour) => self.edge.colour = *colour,
            Element::EdgeIndex(i) => self.edge.index = *i,
            Element::PatternSize(width, height) => self.pattern.size = [*width, *height],
            Element::PatternReferencePointAndVectors(values) => {
                let [point, first, second] = **values;
                self.pattern.reference_point = point;
                self.pattern.vectors = [first, second];
            }
            Element::IndividualAsf(aspect, source) => self.aspect_sources.set(*aspect, *source),
            Element::AddNamesToSet(names) => self.names.add(names),
            Element::RemoveNamesFromSet(names) => self.names.remove(names),
            Element::ViewIndex(i) => self.view_index = *i,
            Element::HlhsrIdentifier(id) => self.hlhsr_id = *id,
            Element::PickIdentifier(id) => self.pick_id = *id,
            Element::LocalTransformation3(matrix, composition) => {
                self.local = match composition {
                    CompositionType::Preconcatenate => self.local * **matrix,
                    CompositionType::Postconcatenate => **matrix * self.local,
                    CompositionType::Replace => **matrix,
                };
                self.world_from_model = self.placed_composite();
            }
            Element::GlobalTransformation3(matrix) => {
                self.global = **matrix;
                self.world_from_model = self.placed_composite();
            }
            Element::ModellingClippingVolume3(operator, half_spaces) => {
                let volume = ClipVolume::from_half_spaces(half_spaces, self.world_from_model);
                self.clip_volume = match operator {
                    ClipOperator::Replace => volume,
                    ClipOperator::Intersect => self.clip_volume.intersect(volume),
                };
            }
            Element::ModellingClippingIndicator(indicator) => self.clip_indicator = *indicator,
            Element::RestoreModellingClippingVolume => {
                self.clip_volume = self.inherited_clip_volume.clone();
            }
            Element::CurveApproximationCriteria(kind, value) => {
                self.curve_approximation = (*kind, *value);
            }
            Element::SurfaceApproximationCriteria(kind, values) => {
                self.surface_approximation = (*kind, *values);
            }
            Element::PolylineShadingMethod(method) => self.polyline_shading = *method,
            Element::InteriorShadingMethod(method) => self.surface.shading = *method,
            Element::BackInteriorShadingMethod(method) => self.surface.back_shading = *method,
            Element::ReflectanceProperties(properties) => {
                self.surface.reflectance = **properties;
            }
            Element::BackReflectanceProperties(properties) => {
                self.surface.back_reflectance = **properties;
            }
            Element::InteriorReflectanceEquation(equation) => self.surface.equation = *equation,
            Element::BackInteriorReflectanceEquation(equation) => {
                self.surface.back_equation = *equation;
            }
            Element::BackInteriorStyle(style) => self.surface.back_style = *style,
            Element::BackInteriorColour(colour) => self.surface.back_colour = *colour,
            Element::LightSourceState(switches) => {
                self.surface
                    .switch_lights(&switches.activate, &switches.deactivate);
            }
            Element::FaceCullingMode(mode) => self.surface.culling = *mode,
            Element::FaceDistinguishingMode(mode) => self.surface.distinguishing = *mode,
            Element::DepthCueIndex(index) => self.surface.depth_cue_index = *index,
        }
    }

    /// Global times local: the composite the network itself sets up.
    fn composite(&self) -> Mat4 {
        self.global * self.local
    }

    /// The composite placed by the root's placement.
    fn placed_composite(&self) -> Mat4 {
        if self.world_from_root == Mat4::IDENTITY {
            self.composite()
        } else {
            self.world_from_root * self.composite()
        }
    }
}
