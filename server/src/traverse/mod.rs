//! Traversal: the posted structures of a workstation to a [`DrawList`].
//!
//! Posted structures are traversed in priority order, lowest first, equal
//! priorities in posting order, so later items draw over earlier ones. The
//! traversal state list ([`TraversalState`]) starts at the PHIGS defaults
//! for every posted root. A root may also be a structure network placed in
//! the world ([`Root`]: a FIGURE node of a posted node branch), whose
//! composite modelling transforms are then the placement times those the
//! network sets up as if it were posted, and whose items may be drawn in
//! one colour throughout ([`Surface::recolour`]: a transient state).
//! `execute_structure` gives the child a copy of the
//! state with its global transform set to the parent's composite transform
//! and its local transform to identity, traverses the child, and goes on
//! with the parent's own state: nothing set inside a child leaks back to its
//! parent.
//!
//! Each output primitive is bound for the workstation
//! ([`WorkstationTables`]) when it is traversed:
//!
//! - every aspect whose aspect source flag is BUNDLED takes its value from
//!   the workstation bundle at the current bundle index, an undefined index
//!   using bundle 1 (and, should a workstation lack bundle 1, the PHIGS
//!   default values); INDIVIDUAL aspects take the individual attribute;
//! - colour indices are bound through the colour table (an undefined index
//!   gives entry 1), RGB colours are used as they are;
//! - a view index the workstation does not define becomes view 0;
//! - a primitive whose name set meets the invisibility filter's inclusion
//!   set and misses its exclusion set is invisible: it is left out of the
//!   draw list (so it is neither drawn nor pickable). The highlighting
//!   filter, tested the same way, sets [`DrawItem::highlighted`];
//! - the modelling clipping volume is attached when the clipping indicator
//!   is CLIP; tessellation does the clipping (and draws highlighting, see
//!   [`render::tessellate`](crate::render::tessellate)).
//!
//! Cost: the state is copied for each `execute_structure` (a few hundred
//! bytes; its name set and clipping volume are shared, not copied), items
//! share their composite transforms and the `execute_structure` part of
//! their pick paths through the list's tables, and the list is sized by a
//! counting pass before it is filled, so that it is never copied as it
//! grows. `benches/traverse.rs` measures elements per second.

mod draw_list;
pub mod pick;
mod plus;
mod state;
mod surface;
mod tables;

use crate::workstation::description::{
    realised_size, EDGEWIDTHS, LINEWIDTHS, MARKER_SIZES, NOMINAL_EDGEWIDTH, NOMINAL_LINEWIDTH,
    NOMINAL_MARKER_SIZE,
};
use std::sync::Arc;

use glam::Mat4;
use phigs_protocol::{
    Aspect, EdgeBundle, EdgeFlag, GeneralColour, InteriorBundle, InteriorStyle, NameFilter,
    PolylineBundle, PolymarkerBundle, TextBundle, TextPrecision,
};

use crate::css::{AnnotationText, Boundaries, Element, StructureStore, TextString};
use crate::render::lighting::DepthCue;
use crate::render::text::{self, Annotation, TextAttributes};

pub use draw_list::{
    Colour, DrawItem, DrawList, Edge, Execution, PathStep, PatternFill, Primitive, Viewing,
};
pub use plus::{FacetSet, FacetShape, SurfaceCriteria};
pub use state::{
    AnnotationState, AspectSources, ClipVolume, EdgeState, InteriorState, NameSet, PatternState,
    PolylineState, PolymarkerState, TextState, TraversalState,
};
pub use surface::{Side, Surface, SurfaceState};
pub use tables::WorkstationTables;

/// One root of a traversal: a structure network, where it is placed in
/// the world and the colour it is drawn in, if one colour throughout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// The root structure.
    pub structure: i32,
    /// Premultiplies every composite modelling transform the network sets
    /// up (identity for a posted structure).
    pub world_from_root: Mat4,
    /// The colour every primitive of the network is drawn in, when set
    /// (see [`Surface::recolour`]).
    pub recolour: Option<[f32; 3]>,
}

impl Root {
    /// A posted structure: in place, in its own colours.
    pub fn posted(structure: i32) -> Self {
        Self {
            structure,
            world_from_root: Mat4::IDENTITY,
            recolour: None,
        }
    }
}

/// Traverses the posted structures `roots` (already in drawing order) for
/// the workstation whose tables are `tables` and returns their draw list.
///
/// `execute_structure` nesting deeper than `max_depth` is not followed (it
/// cannot be cyclic, since the store refuses cycles; the bound keeps the
/// traverser's stack use fixed).
pub fn traverse<T: WorkstationTables + ?Sized>(
    store: &StructureStore,
    roots: &[i32],
    tables: &T,
    max_depth: u32,
) -> DrawList {
    let roots: Vec<Root> = roots.iter().map(|&root| Root::posted(root)).collect();
    traverse_roots(store, &roots, tables, max_depth)
}

/// [`traverse`] for roots that may be placed and recoloured.
pub fn traverse_roots<T: WorkstationTables + ?Sized>(
    store: &StructureStore,
    roots: &[Root],
    tables: &T,
    max_depth: u32,
) -> DrawList {
    let mut traverser = Traverser {
        store,
        tables,
        max_depth,
        list: DrawList::default(),
        views_used: vec![0],
        last_view: (0, 0),
        recolour: None,
    };
    // Sizing the list first saves copying it as it grows, which costs more
    // than counting.
    let primitives = roots
        .iter()
        .map(|root| count_primitives(store, root.structure, max_depth))
        .fold(0usize, usize::saturating_add);
    traverser.list.items.reserve(primitives);
    for root in roots {
        traverser.recolour = root.recolour;
        let state = TraversalState::placed(root.world_from_root);
        traverser.structure(root.structure, state, DrawItem::POSTED_ROOT, 0);
    }
    let Traverser {
        mut list,
        mut views_used,
        ..
    } = traverser;
    views_used.sort_unstable();
    let views = views_used
        .into_iter()
        .filter_map(|index| tables.view(index).map(|view| (index, view)))
        .collect();
    list.viewing = Viewing {
        views,
        window: tables.workstation_window(),
        viewport: tables.workstation_viewport(),
        hlhsr_mode: tables.hlhsr_mode(),
        lights: tables.light_sources(),
        depth_cues: tables
            .depth_cues()
            .into_iter()
            .map(|(index, cue)| {
                let colour = match cue.colour {
                    GeneralColour::Indirect(i) => tables.colour(i),
                    GeneralColour::Rgb(rgb) => rgb,
                };
                let bound = DepthCue {
                    mode: cue.mode,
                    reference_planes: cue.reference_planes,
                    scaling: cue.scaling,
                    colour,
                };
                (index, bound)
            })
            .collect(),
    };
    list
}

/// Copies one aspect from a workstation bundle into the aspects being bound.
type TakeAspect<B> = fn(&mut B, &B);

/// How one primitive kind's aspects are bound: which aspects its bundle
/// holds, and the bundle used where a workstation lacks bundle 1.
struct BundledAspects<B: 'static> {
    aspects: &'static [(Aspect, TakeAspect<B>)],
    default: B,
}

impl<B: Copy> BundledAspects<B> {
    /// `individual` with each aspect whose source flag is BUNDLED taken from
    /// bundle `index` instead (bundle 1 where `index` is undefined, ISO
    /// 9592); the bundle is looked up only when some aspect needs it.
    fn bind(
        &self,
        sources: AspectSources,
        mut individual: B,
        index: i32,
        lookup: impl Fn(i32) -> Option<B>,
    ) -> B {
        let mut bundle = None;
        for &(aspect, take) in self.aspects {
            if sources.is_bundled(aspect) {
                let bundle = bundle.get_or_insert_with(|| {
                    lookup(index).or_else(|| lookup(1)).unwrap_or(self.default)
                });
                take(&mut individual, bundle);
            }
        }
        individual
    }
}

const POLYLINE: BundledAspects<PolylineBundle> = BundledAspects {
    aspects: &[
        (Aspect::Linetype, |to, from| to.linetype = from.linetype),
        (Aspect::LinewidthScaleFactor, |to, from| {
            to.width = from.width
        }),
        (Aspect::PolylineColour, |to, from| to.colour = from.colour),
    ],
    default: PolylineBundle {
        linetype: 1,
        width: 1.0,
        colour: GeneralColour::Indirect(1),
    },
};
const POLYMARKER: BundledAspects<PolymarkerBundle> = BundledAspects {
    aspects: &[
        (Aspect::MarkerType, |to, from| {
            to.marker_type = from.marker_type
        }),
        (Aspect::MarkerSizeScaleFactor, |to, from| {
            to.size = from.size
        }),
        (Aspect::PolymarkerColour, |to, from| to.colour = from.colour),
    ],
    default: PolymarkerBundle {
        marker_type: 3,
        size: 1.0,
        colour: GeneralColour::Indirect(1),
    },
};
const TEXT: BundledAspects<TextBundle> = BundledAspects {
    aspects: &[
        (Aspect::TextFont, |to, from| to.font = from.font),
        (Aspect::TextPrecision, |to, from| {
            to.precision = from.precision
        }),
        (Aspect::CharacterExpansionFactor, |to, from| {
            to.expansion = from.expansion
        }),
        (Aspect::CharacterSpacing, |to, from| {
            to.spacing = from.spacing
        }),
        (Aspect::TextColour, |to, from| to.colour = from.colour),
    ],
    default: TextBundle {
        font: 1,
        precision: TextPrecision::String,
        expansion: 1.0,
        spacing: 0.0,
        colour: GeneralColour::Indirect(1),
    },
};
const INTERIOR: BundledAspects<InteriorBundle> = BundledAspects {
    aspects: &[
        (Aspect::InteriorStyle, |to, from| to.style = from.style),
        (Aspect::InteriorStyleIndex, |to, from| {
            to.style_index = from.style_index
        }),
        (Aspect::InteriorColour, |to, from| to.colour = from.colour),
    ],
    default: InteriorBundle {
        style: InteriorStyle::Hollow,
        style_index: 1,
        colour: GeneralColour::Indirect(1),
    },
};
const EDGE: BundledAspects<EdgeBundle> = BundledAspects {
    aspects: &[
        (Aspect::EdgeFlag, |to, from| to.flag = from.flag),
        (Aspect::Edgetype, |to, from| to.edgetype = from.edgetype),
        (Aspect::EdgewidthScaleFactor, |to, from| {
            to.width = from.width
        }),
        (Aspect::EdgeColour, |to, from| to.colour = from.colour),
    ],
    default: EdgeBundle {
        flag: EdgeFlag::Off,
        edgetype: 1,
        width: 1.0,
        colour: GeneralColour::Indirect(1),
    },
};

struct Traverser<'a, T: ?Sized> {
    store: &'a StructureStore,
    tables: &'a T,
    max_depth: u32,
    list: DrawList,
    /// The view indices the items use, each once.
    views_used: Vec<i32>,
    /// The last view index looked up and the index it resolved to.
    last_view: (i32, i32),
    /// The recolour of the root being traversed.
    recolour: Option<[f32; 3]>,
}

impl<T: WorkstationTables + ?Sized> Traverser<'_, T> {
    fn structure(&mut self, id: i32, mut state: TraversalState, executed_by: u32, depth: u32) {
        let Some(structure) = self.store.get(id) else {
            return;
        };
        let mut element = 0u32;
        for content in structure.iter() {
            element = element.saturating_add(1);
            let step = PathStep {
                structure: id,
                element,
            };
            match content {
                Element::ExecuteStructure(child) if depth < self.max_depth => {
                    let execution =
                        u32::try_from(self.list.executions.len()).unwrap_or(DrawItem::POSTED_ROOT);
                    self.list.executions.push(Execution {
                        step,
                        pick_id: state.pick_id,
                        executed_by,
                    });
                    self.structure(*child, state.for_child(), execution, depth + 1);
                }
                Element::ExecuteStructure(child) => {
                    tracing::warn!(child, depth, "execute_structure nesting limit reached");
                }
                Element::Polyline3(points) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    let (bundle, colour) = self.polyline(&state);
                    let primitive = Primitive::Polyline {
                        points: Arc::clone(points),
                        linetype: bundle.linetype,
                        width: realised_size(bundle.width, NOMINAL_LINEWIDTH, &LINEWIDTHS),
                    };
                    self.emit(&state, primitive, colour, highlighted, executed_by, step);
                }
                Element::Polymarker3(points) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    let (bundle, colour) = self.polymarker(&state);
                    let primitive = Primitive::Polymarker {
                        points: Arc::clone(points),
                        marker_type: bundle.marker_type,
                        size: realised_size(bundle.size, NOMINAL_MARKER_SIZE, &MARKER_SIZES),
                    };
                    self.emit(&state, primitive, colour, highlighted, executed_by, step);
                }
                Element::FillArea3(points) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    let (interior, colour) = self.interior(&state);
                    let primitive = Primitive::FillArea {
                        points: Arc::clone(points),
                        style: interior.style,
                        style_index: interior.style_index,
                        pattern: self.pattern(&state, &interior),
                        edge: self.edge(&state),
                    };
                    self.emit(&state, primitive, colour, highlighted, executed_by, step);
                }
                Element::FillAreaSet3(boundaries) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    let (interior, colour) = self.interior(&state);
                    let primitive = Primitive::FillAreaSet {
                        boundaries: Arc::clone(boundaries),
                        style: interior.style,
                        style_index: interior.style_index,
                        pattern: self.pattern(&state, &interior),
                        edge: self.edge(&state),
                    };
                    self.emit(&state, primitive, colour, highlighted, executed_by, step);
                }
                Element::CellArray3(cells) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    let colours: Vec<Colour> = cells
                        .colours
                        .iter()
                        .map(|&index| self.colour(GeneralColour::Indirect(index)))
                        .collect();
                    let Some(&first) = colours.first() else {
                        continue;
                    };
                    let primitive = Primitive::CellArray {
                        corners: Arc::clone(&cells.corners),
                        columns: cells.columns,
                        rows: cells.rows,
                        colours: Arc::new(colours),
                    };
                    self.emit(&state, primitive, first, highlighted, executed_by, step);
                }
                Element::Text3(text) | Element::Text(text) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    let (primitive, colour) = self.text(&state, text);
                    self.emit(&state, primitive, colour, highlighted, executed_by, step);
                }
                Element::AnnotationTextRelative3(annotation) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    let (primitive, colour) = self.annotation_text(&state, annotation);
                    self.emit(&state, primitive, colour, highlighted, executed_by, step);
                }
                plus if plus::is_plus_primitive(plus) => {
                    let Some(highlighted) = self.visibility(&state) else {
                        continue;
                    };
                    if let Some((primitive, colour)) = self.plus_primitive(&state, plus) {
                        self.emit(&state, primitive, colour, highlighted, executed_by, step);
                    }
                }
                attribute => state.apply(attribute),
            }
        }
    }

    /// `None` when the invisibility filter hides the current name set,
    /// otherwise whether the highlighting filter selects it.
    fn visibility(&self, state: &TraversalState) -> Option<bool> {
        if state.names.is_empty() {
            return Some(false);
        }
        if selects(self.tables.invisibility_filter(), &state.names) {
            return None;
        }
        Some(selects(self.tables.highlighting_filter(), &state.names))
    }

    fn emit(
        &mut self,
        state: &TraversalState,
        primitive: Primitive,
        colour: Colour,
        highlighted: bool,
        executed_by: u32,
        element: PathStep,
    ) {
        let view_index = self.view_index(state.view_index);
        let world_from_model = state.world_from_model();
        if self.list.transforms.last() != Some(&world_from_model) {
            self.list.transforms.push(world_from_model);
        }
        let transform = u32::try_from(self.list.transforms.len() - 1).unwrap_or(u32::MAX);
        let mut surface = Surface::bind(&state.surface, |colour| self.colour(colour));
        surface.recolour = self.recolour;
        if self.list.surfaces.last() != Some(&surface) {
            self.list.surfaces.push(surface);
        }
        let surface = u32::try_from(self.list.surfaces.len() - 1).unwrap_or(u32::MAX);
        self.list.items.push(DrawItem {
            primitive,
            transform,
            colour,
            view_index,
            pick_id: state.pick_id,
            hlhsr_id: state.hlhsr_id,
            highlighted,
            names: state.names.clone(),
            clip: state.active_clip_volume(),
            element,
            executed_by,
            surface,
        });
    }

    /// The view index drawn with: `index`, or 0 when the workstation does
    /// not define it.
    fn view_index(&mut self, index: i32) -> i32 {
        if self.last_view.0 == index {
            return self.last_view.1;
        }
        let resolved = if index == 0 || self.tables.view(index).is_some() {
            index
        } else {
            0
        };
        if !self.views_used.contains(&resolved) {
            self.views_used.push(resolved);
        }
        self.last_view = (index, resolved);
        resolved
    }

    fn colour(&self, colour: GeneralColour) -> Colour {
        match colour {
            GeneralColour::Indirect(index) => Colour {
                index: Some(index),
                rgb: self.tables.colour(index),
            },
            GeneralColour::Rgb(rgb) => Colour { index: None, rgb },
        }
    }

    /// The polyline aspects (linewidth still a scale factor) and the bound
    /// colour.
    fn polyline(&self, state: &TraversalState) -> (PolylineBundle, Colour) {
        let individual = &state.polyline;
        let individual_aspects = PolylineBundle {
            linetype: individual.linetype,
            width: individual.linewidth_scale,
            colour: individual.colour,
        };
        let aspects = POLYLINE.bind(
            state.aspect_sources,
            individual_aspects,
            individual.index,
            |i| self.tables.polyline_bundle(i),
        );
        (aspects, self.colour(aspects.colour))
    }

    /// The polymarker aspects (size still a scale factor) and the bound
    /// colour.
    fn polymarker(&self, state: &TraversalState) -> (PolymarkerBundle, Colour) {
        let individual = &state.polymarker;
        let individual_aspects = PolymarkerBundle {
            marker_type: individual.marker_type,
            size: individual.size_scale,
            colour: individual.colour,
        };
        let aspects = POLYMARKER.bind(
            state.aspect_sources,
            individual_aspects,
            individual.index,
            |i| self.tables.polymarker_bundle(i),
        );
        (aspects, self.colour(aspects.colour))
    }

    /// The interior aspects and the bound interior colour.
    fn interior(&self, state: &TraversalState) -> (InteriorBundle, Colour) {
        let individual = &state.interior;
        let individual_aspects = InteriorBundle {
            style: individual.style,
            style_index: individual.style_index,
            colour: individual.colour,
        };
        let aspects = INTERIOR.bind(
            state.aspect_sources,
            individual_aspects,
            individual.index,
            |i| self.tables.interior_bundle(i),
        );
        (aspects, self.colour(aspects.colour))
    }

    /// The pattern a fill area with `interior` is drawn with: `None` unless
    /// its style is PATTERN; an undefined pattern index uses pattern 1.
    fn pattern(
        &self,
        state: &TraversalState,
        interior: &InteriorBundle,
    ) -> Option<Box<PatternFill>> {
        if interior.style != InteriorStyle::Pattern {
            return None;
        }
        let pattern = self
            .tables
            .pattern(interior.style_index)
            .or_else(|| self.tables.pattern(1))?;
        let placement = &state.pattern;
        let [width, height] = placement.size;
        let [first, second] = placement.vectors;
        let origin = placement.reference_point;
        Some(Box::new(PatternFill {
            origin,
            width_end: origin + first.normalize_or_zero() * width,
            height_end: origin + second.normalize_or_zero() * height,
            columns: pattern.width,
            rows: pattern.height,
            colours: pattern
                .colours
                .iter()
                .map(|&index| self.colour(GeneralColour::Indirect(index)))
                .collect(),
        }))
    }

    /// The text primitive of `text`, laid out with the bound text
    /// attributes, and its bound colour.
    fn text(&self, state: &TraversalState, text: &TextString) -> (Primitive, Colour) {
        let individual = &state.text;
        let aspects = self.text_aspects(state);
        let attributes = TextAttributes {
            font: aspects.font,
            precision: aspects.precision,
            height: individual.height,
            up: individual.up,
            expansion: aspects.expansion,
            spacing: aspects.spacing,
            path: individual.path,
            horizontal: individual.horizontal_alignment,
            vertical: individual.vertical_alignment,
        };
        let primitive = Primitive::Text {
            strokes: Arc::new(text::layout(text, &attributes)),
            attributes: Box::new(attributes),
            characters: text.text.chars().count(),
        };
        (primitive, self.colour(aspects.colour))
    }

    /// The annotation text primitive of `annotation`: the text aspects
    /// bound as for text, with the annotation text's own height, up vector,
    /// path and alignment; and its bound colour.
    fn annotation_text(
        &self,
        state: &TraversalState,
        annotation: &AnnotationText,
    ) -> (Primitive, Colour) {
        let geometric = &state.annotation;
        let aspects = self.text_aspects(state);
        let attributes = TextAttributes {
            font: aspects.font,
            precision: aspects.precision,
            height: geometric.height,
            up: geometric.up,
            expansion: aspects.expansion,
            spacing: aspects.spacing,
            path: geometric.path,
            horizontal: geometric.horizontal_alignment,
            vertical: geometric.vertical_alignment,
        };
        let strokes = text::text_local_strokes(&annotation.text, &attributes);
        let primitive = Primitive::AnnotationText {
            reference: Arc::new([annotation.reference]),
            strokes: Arc::new(Boundaries::new(strokes.into_iter().map(|stroke| {
                stroke
                    .into_iter()
                    .map(|p| p.extend(0.0))
                    .collect::<Vec<_>>()
            }))),
            annotation: Box::new(Annotation {
                offset: annotation.offset,
                style: geometric.style,
                attributes,
                characters: annotation.text.chars().count(),
            }),
        };
        (primitive, self.colour(aspects.colour))
    }

    /// The text aspects, bound through the text bundle.
    fn text_aspects(&self, state: &TraversalState) -> TextBundle {
        let individual = &state.text;
        let individual_aspects = TextBundle {
            font: individual.font,
            precision: individual.precision,
            expansion: individual.expansion,
            spacing: individual.spacing,
            colour: individual.colour,
        };
        TEXT.bind(
            state.aspect_sources,
            individual_aspects,
            individual.index,
            |i| self.tables.text_bundle(i),
        )
    }

    /// The bound edge, or `None` when the edge flag is OFF.
    fn edge(&self, state: &TraversalState) -> Option<Box<Edge>> {
        let individual = &state.edge;
        let individual_aspects = EdgeBundle {
            flag: individual.flag,
            edgetype: individual.edgetype,
            width: individual.width_scale,
            colour: individual.colour,
        };
        let aspects = EDGE.bind(
            state.aspect_sources,
            individual_aspects,
            individual.index,
            |i| self.tables.edge_bundle(i),
        );
        (aspects.flag == EdgeFlag::On).then(|| {
            Box::new(Edge {
                edgetype: aspects.edgetype,
                width: realised_size(aspects.width, NOMINAL_EDGEWIDTH, &EDGEWIDTHS),
                colour: self.colour(aspects.colour),
            })
        })
    }
}

/// The number of output primitives a traversal of structure `id` meets
/// (visible or not), `execute_structure` followed `max_depth` deep.
fn count_primitives(store: &StructureStore, id: i32, max_depth: u32) -> usize {
    let Some(structure) = store.get(id) else {
        return 0;
    };
    structure
        .iter()
        .map(|element| match element {
            Element::Polyline3(_)
            | Element::Polymarker3(_)
            | Element::FillArea3(_)
            | Element::FillAreaSet3(_)
            | Element::CellArray3(_)
            | Element::Text3(_)
            | Element::Text(_)
            | Element::AnnotationTextRelative3(_) => 1,
            element if plus::is_plus_primitive(element) => 1,
            Element::ExecuteStructure(child) if max_depth > 0 => {
                count_primitives(store, *child, max_depth - 1)
            }
            _ => 0,
        })
        .fold(0, usize::saturating_add)
}

/// Whether `filter` selects `names`: they meet its inclusion set and miss
/// its exclusion set.
fn selects(filter: &NameFilter, names: &NameSet) -> bool {
    names.meets(&filter.inclusion) && !names.meets(&filter.exclusion)
}

#[cfg(test)]
mod tests;
