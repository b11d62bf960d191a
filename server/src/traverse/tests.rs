//! Unit tests of the traverser: attributes, bundles, inheritance,
//! transforms, clipping volumes, views and filters.

use std::collections::HashMap;

use glam::{Mat4, Vec3, Vec4};
use phigs_protocol::{
    AspectSource, ClipIndicator, ClipOperator, CompositionType, HalfSpace3, HorizontalAlignment,
    InteriorStyle, Limits3, Matrix4, Pattern, TextPath, TextPrecision, VerticalAlignment,
    ViewRepresentation,
};

use super::*;
use crate::workstation::ColourTable;

/// Workstation tables a test sets up as it likes.
#[derive(Default)]
struct Tables {
    colours: ColourTable,
    polyline: HashMap<i32, PolylineBundle>,
    polymarker: HashMap<i32, PolymarkerBundle>,
    interior: HashMap<i32, InteriorBundle>,
    edge: HashMap<i32, EdgeBundle>,
    views: HashMap<i32, ViewRepresentation>,
    patterns: HashMap<i32, Pattern>,
    highlighting: NameFilter,
    invisibility: NameFilter,
}

impl WorkstationTables for Tables {
    fn colour(&self, index: i32) -> [f32; 3] {
        self.colours.resolve(index)
    }
    fn polyline_bundle(&self, index: i32) -> Option<PolylineBundle> {
        self.polyline.get(&index).copied()
    }
    fn polymarker_bundle(&self, index: i32) -> Option<PolymarkerBundle> {
        self.polymarker.get(&index).copied()
    }
    fn interior_bundle(&self, index: i32) -> Option<InteriorBundle> {
        self.interior.get(&index).copied()
    }
    fn edge_bundle(&self, index: i32) -> Option<EdgeBundle> {
        self.edge.get(&index).copied()
    }
    fn pattern(&self, index: i32) -> Option<Pattern> {
        self.patterns.get(&index).cloned()
    }
    fn view(&self, index: i32) -> Option<ViewRepresentation> {
        self.views.get(&index).copied()
    }
    fn highlighting_filter(&self) -> &NameFilter {
        &self.highlighting
    }
    fn invisibility_filter(&self) -> &NameFilter {
        &self.invisibility
    }
    fn workstation_window(&self) -> Limits3 {
        Limits3::UNIT
    }
    fn workstation_viewport(&self) -> Option<Limits3> {
        None
    }
}

fn line() -> Element {
    Element::Polyline3(vec![Vec3::ZERO, Vec3::X].into())
}

fn marker() -> Element {
    Element::Polymarker3(vec![Vec3::X].into())
}

fn fill() -> Element {
    Element::FillArea3(vec![Vec3::ZERO, Vec3::X, Vec3::Y].into())
}

fn store_with(structures: &[(i32, Vec<Element>)]) -> StructureStore {
    let mut store = StructureStore::default();
    for (id, elements) in structures {
        store.ensure(*id);
        for (i, element) in elements.iter().enumerate() {
            store.insert_after(*id, i, element.clone());
        }
    }
    store
}

fn run(store: &StructureStore, roots: &[i32]) -> DrawList {
    traverse(store, roots, &Tables::default(), 16)
}

/// The items of structure 1 holding `elements`, on `tables`.
fn items_of(elements: Vec<Element>, tables: &Tables) -> Vec<DrawItem> {
    traverse(&store_with(&[(1, elements)]), &[1], tables, 16).items
}

/// The composite modelling transform of the one item structure 1 makes.
fn world_of_only_item(elements: Vec<Element>) -> Mat4 {
    let list = traverse(&store_with(&[(1, elements)]), &[1], &Tables::default(), 16);
    assert_eq!(list.items.len(), 1);
    list.world_from_model(&list.items[0])
}

fn only_item(elements: Vec<Element>) -> DrawItem {
    let mut items = items_of(elements, &Tables::default());
    assert_eq!(items.len(), 1);
    items.remove(0)
}

fn indexed(index: i32, rgb: [f32; 3]) -> Colour {
    Colour {
        index: Some(index),
        rgb,
    }
}

const WHITE: [f32; 3] = [1.0, 1.0, 1.0];
const RED: [f32; 3] = [1.0, 0.0, 0.0];
const GREEN: [f32; 3] = [0.0, 1.0, 0.0];
const BLUE: [f32; 3] = [0.0, 0.0, 1.0];
const YELLOW: [f32; 3] = [1.0, 1.0, 0.0];

#[test]
fn primitives_start_with_the_phigs_defaults() {
    let items = items_of(vec![line(), marker(), fill()], &Tables::default());
    let Primitive::Polyline {
        linetype, width, ..
    } = &items[0].primitive
    else {
        panic!("not a polyline: {:?}", items[0].primitive);
    };
    assert_eq!((*linetype, *width), (1, 1.0));
    let Primitive::Polymarker {
        marker_type, size, ..
    } = &items[1].primitive
    else {
        panic!("not a polymarker: {:?}", items[1].primitive);
    };
    assert_eq!((*marker_type, *size), (3, 7.0));
    let Primitive::FillArea {
        style,
        style_index,
        edge,
        ..
    } = &items[2].primitive
    else {
        panic!("not a fill area: {:?}", items[2].primitive);
    };
    assert_eq!(
        (*style, *style_index, edge.is_none()),
        (InteriorStyle::Hollow, 1, true)
    );
    for item in &items {
        assert_eq!(item.colour, indexed(1, WHITE));
        assert_eq!(item.transform, 0);
        assert_eq!(
            (
                item.view_index,
                item.pick_id,
                item.hlhsr_id,
                item.highlighted
            ),
            (0, 0, 0, false)
        );
        assert!(item.names.is_empty());
        assert!(item.clip.is_unbounded());
    }
}

#[test]
fn the_state_list_starts_at_the_iso_defaults() {
    let state = TraversalState::default();
    assert_eq!(state.polyline.index, 1);
    assert_eq!(state.polymarker.index, 1);
    assert_eq!(state.text.font, 1);
    assert_eq!(state.text.precision, TextPrecision::String);
    assert_eq!((state.text.expansion, state.text.spacing), (1.0, 0.0));
    assert_eq!(state.text.colour, GeneralColour::Indirect(1));
    assert_eq!((state.text.height, state.text.up), (0.01, [0.0, 1.0]));
    assert_eq!(state.text.path, TextPath::Right);
    assert_eq!(state.text.index, 1);
    assert_eq!(state.interior.index, 1);
    assert_eq!(state.edge.index, 1);
    assert_eq!(state.edge.flag, EdgeFlag::Off);
    assert_eq!(state.clip_indicator, ClipIndicator::NoClip);
    assert!(state.clip_volume().is_unbounded());
    for aspect in ALL_ASPECTS {
        assert_eq!(
            state.aspect_sources.source(aspect),
            AspectSource::Individual
        );
    }
}

const ALL_ASPECTS: [Aspect; 18] = [
    Aspect::Linetype,
    Aspect::LinewidthScaleFactor,
    Aspect::PolylineColour,
    Aspect::MarkerType,
    Aspect::MarkerSizeScaleFactor,
    Aspect::PolymarkerColour,
    Aspect::TextFont,
    Aspect::TextPrecision,
    Aspect::CharacterExpansionFactor,
    Aspect::CharacterSpacing,
    Aspect::TextColour,
    Aspect::InteriorStyle,
    Aspect::InteriorStyleIndex,
    Aspect::InteriorColour,
    Aspect::EdgeFlag,
    Aspect::Edgetype,
    Aspect::EdgewidthScaleFactor,
    Aspect::EdgeColour,
];

#[test]
fn each_aspect_source_flag_is_its_own() {
    let mut sources = AspectSources::default();
    for (i, aspect) in ALL_ASPECTS.into_iter().enumerate() {
        sources.set(aspect, AspectSource::Bundled);
        for (j, other) in ALL_ASPECTS.into_iter().enumerate() {
            assert_eq!(
                sources.is_bundled(other),
                j <= i,
                "{aspect:?} then {other:?}"
            );
        }
    }
    sources.set(Aspect::TextFont, AspectSource::Individual);
    assert_eq!(sources.source(Aspect::TextFont), AspectSource::Individual);
    assert_eq!(sources.source(Aspect::TextPrecision), AspectSource::Bundled);
}

#[test]
fn polyline_attributes_reach_the_item() {
    let item = only_item(vec![
        Element::Linetype(2),
        Element::LinewidthScaleFactor(2.5),
        Element::PolylineColourIndex(3),
        line(),
    ]);
    assert!(matches!(
        item.primitive,
        Primitive::Polyline {
            linetype: 2,
            width: 2.5,
            ..
        }
    ));
    assert_eq!(item.colour, indexed(3, GREEN));
    let item = only_item(vec![
        Element::PolylineColour(GeneralColour::Rgb([0.25, 0.5, 0.75])),
        line(),
    ]);
    assert_eq!(
        item.colour,
        Colour {
            index: None,
            rgb: [0.25, 0.5, 0.75]
        }
    );
}

#[test]
fn polymarker_attributes_reach_the_item() {
    let item = only_item(vec![
        Element::MarkerType(4),
        Element::MarkerSizeScaleFactor(2.0),
        Element::PolymarkerColourIndex(4),
        marker(),
    ]);
    assert!(matches!(
        item.primitive,
        Primitive::Polymarker {
            marker_type: 4,
            size: 14.0,
            ..
        }
    ));
    assert_eq!(item.colour, indexed(4, BLUE));
    let item = only_item(vec![
        Element::PolymarkerColour(GeneralColour::Indirect(2)),
        marker(),
    ]);
    assert_eq!(item.colour, indexed(2, RED));
}

#[test]
fn interior_and_edge_attributes_reach_the_item() {
    let item = only_item(vec![
        Element::InteriorStyle(InteriorStyle::Hatch),
        Element::InteriorStyleIndex(-3),
        Element::InteriorColourIndex(5),
        Element::EdgeFlag(EdgeFlag::On),
        Element::Edgetype(3),
        Element::EdgewidthScaleFactor(4.0),
        Element::EdgeColourIndex(2),
        fill(),
    ]);
    assert_eq!(item.colour, indexed(5, YELLOW));
    assert_eq!(
        item.primitive,
        Primitive::FillArea {
            points: vec![Vec3::ZERO, Vec3::X, Vec3::Y].into(),
            style: InteriorStyle::Hatch,
            style_index: -3,
            pattern: None,
            edge: Some(Box::new(Edge {
                edgetype: 3,
                width: 4.0,
                colour: indexed(2, RED),
            })),
        }
    );
    let item = only_item(vec![
        Element::InteriorColour(GeneralColour::Rgb([0.5, 0.0, 0.5])),
        Element::EdgeColour(GeneralColour::Rgb([0.0, 0.5, 0.0])),
        Element::EdgeFlag(EdgeFlag::On),
        fill(),
    ]);
    assert_eq!(item.colour.rgb, [0.5, 0.0, 0.5]);
    let Primitive::FillArea {
        edge: Some(edge), ..
    } = item.primitive
    else {
        panic!("no edge");
    };
    assert_eq!(
        edge.colour,
        Colour {
            index: None,
            rgb: [0.0, 0.5, 0.0]
        }
    );
}

#[test]
fn text_attributes_are_kept_in_the_state() {
    let mut state = TraversalState::default();
    for element in [
        Element::TextFont(-2),
        Element::TextPrecision(TextPrecision::Stroke),
        Element::CharacterExpansionFactor(1.5),
        Element::CharacterSpacing(0.25),
        Element::TextColourIndex(3),
        Element::CharacterHeight(0.05),
        Element::CharacterUpVector([1.0, 1.0]),
        Element::TextPath(TextPath::Down),
        Element::TextAlignment(HorizontalAlignment::Centre, VerticalAlignment::Half),
        Element::TextIndex(4),
    ] {
        state.apply(&element);
    }
    let text = state.text;
    assert_eq!(text.font, -2);
    assert_eq!(text.precision, TextPrecision::Stroke);
    assert_eq!((text.expansion, text.spacing), (1.5, 0.25));
    assert_eq!(text.colour, GeneralColour::Indirect(3));
    assert_eq!((text.height, text.up), (0.05, [1.0, 1.0]));
    assert_eq!(text.path, TextPath::Down);
    assert_eq!(
        (text.horizontal_alignment, text.vertical_alignment),
        (HorizontalAlignment::Centre, VerticalAlignment::Half)
    );
    assert_eq!(text.index, 4);
    state.apply(&Element::TextColour(GeneralColour::Rgb([0.0, 0.0, 0.5])));
    assert_eq!(state.text.colour, GeneralColour::Rgb([0.0, 0.0, 0.5]));
}

#[test]
fn identifiers_and_indices_reach_the_item() {
    let tables = Tables {
        views: HashMap::from([(2, ViewRepresentation::DEFAULT)]),
        ..Tables::default()
    };
    let items = items_of(
        vec![
            Element::ViewIndex(2),
            Element::PickIdentifier(7),
            Element::HlhsrIdentifier(1),
            Element::AddNamesToSet(vec![5, 3, 9, 3].into()),
            line(),
            Element::RemoveNamesFromSet(vec![9, 4].into()),
            line(),
            Element::Label(3),
            Element::ApplicationData(vec![1, 2].into()),
            Element::PolylineIndex(6),
            line(),
        ],
        &tables,
    );
    assert_eq!(
        (items[0].view_index, items[0].pick_id, items[0].hlhsr_id),
        (2, 7, 1)
    );
    assert_eq!(items[0].names.as_slice(), &[3, 5, 9]);
    assert_eq!(items[1].names.as_slice(), &[3, 5]);
    // Labels, application data and an index with individual aspects change
    // nothing drawn.
    assert_eq!(items[2].primitive, items[1].primitive);
    assert_eq!(items[2].colour, items[1].colour);
}

fn polyline_bundle(linetype: i32, width: f32, colour: i32) -> PolylineBundle {
    PolylineBundle {
        linetype,
        width,
        colour: GeneralColour::Indirect(colour),
    }
}

fn polyline_aspects(item: &DrawItem) -> (i32, f32, Option<i32>) {
    let Primitive::Polyline {
        linetype, width, ..
    } = item.primitive
    else {
        panic!("not a polyline");
    };
    (linetype, width, item.colour.index)
}

#[test]
fn bundled_polyline_aspects_come_from_the_bundle_one_by_one() {
    let tables = Tables {
        polyline: HashMap::from([
            (1, polyline_bundle(3, 5.0, 4)),
            (2, polyline_bundle(2, 3.0, 2)),
        ]),
        ..Tables::default()
    };
    let bundled = |aspect| Element::IndividualAsf(aspect, AspectSource::Bundled);
    let items = items_of(
        vec![
            Element::PolylineIndex(2),
            Element::Linetype(4),
            Element::LinewidthScaleFactor(2.0),
            Element::PolylineColourIndex(3),
            line(),
            bundled(Aspect::Linetype),
            line(),
            bundled(Aspect::LinewidthScaleFactor),
            line(),
            bundled(Aspect::PolylineColour),
            line(),
            // An undefined bundle index uses bundle 1.
            Element::PolylineIndex(9),
            line(),
            Element::IndividualAsf(Aspect::Linetype, AspectSource::Individual),
            line(),
        ],
        &tables,
    );
    let aspects: Vec<_> = items.iter().map(polyline_aspects).collect();
    assert_eq!(
        aspects,
        vec![
            (4, 2.0, Some(3)),
            (2, 2.0, Some(3)),
            (2, 3.0, Some(3)),
            (2, 3.0, Some(2)),
            (3, 5.0, Some(4)),
            (4, 5.0, Some(4)),
        ]
    );
    assert_eq!(items[3].colour.rgb, RED);
}

#[test]
fn bundled_polymarker_aspects_come_from_the_bundle() {
    let tables = Tables {
        polymarker: HashMap::from([(
            3,
            PolymarkerBundle {
                marker_type: 5,
                size: 3.0,
                colour: GeneralColour::Rgb([0.0, 0.25, 0.5]),
            },
        )]),
        ..Tables::default()
    };
    let mut elements = vec![Element::PolymarkerIndex(3), Element::MarkerType(2)];
    elements.extend(
        [
            Aspect::MarkerType,
            Aspect::MarkerSizeScaleFactor,
            Aspect::PolymarkerColour,
        ]
        .map(|aspect| Element::IndividualAsf(aspect, AspectSource::Bundled)),
    );
    elements.push(marker());
    let items = items_of(elements, &tables);
    assert!(matches!(
        items[0].primitive,
        Primitive::Polymarker {
            marker_type: 5,
            size: 21.0,
            ..
        }
    ));
    assert_eq!(
        items[0].colour,
        Colour {
            index: None,
            rgb: [0.0, 0.25, 0.5]
        }
    );
}

#[test]
fn bundled_interior_and_edge_aspects_come_from_their_bundles() {
    let tables = Tables {
        interior: HashMap::from([(
            1,
            InteriorBundle {
                style: InteriorStyle::Solid,
                style_index: 2,
                colour: GeneralColour::Indirect(6),
            },
        )]),
        edge: HashMap::from([(
            2,
            EdgeBundle {
                flag: EdgeFlag::On,
                edgetype: 4,
                width: 2.0,
                colour: GeneralColour::Indirect(3),
            },
        )]),
        ..Tables::default()
    };
    let mut elements = vec![Element::InteriorIndex(8), Element::EdgeIndex(2)];
    elements.extend(
        [
            Aspect::InteriorStyle,
            Aspect::InteriorStyleIndex,
            Aspect::InteriorColour,
            Aspect::EdgeFlag,
            Aspect::Edgetype,
            Aspect::EdgewidthScaleFactor,
            Aspect::EdgeColour,
        ]
        .map(|aspect| Element::IndividualAsf(aspect, AspectSource::Bundled)),
    );
    elements.push(fill());
    // Only the edge flag from the bundle: the other edge aspects individual.
    elements.push(Element::IndividualAsf(
        Aspect::EdgeColour,
        AspectSource::Individual,
    ));
    elements.push(fill());
    let items = items_of(elements, &tables);
    assert_eq!(items[0].colour, indexed(6, [0.0, 1.0, 1.0]));
    let edges: Vec<_> = items
        .iter()
        .map(|item| match &item.primitive {
            Primitive::FillArea {
                style,
                style_index,
                edge,
                ..
            } => (*style, *style_index, edge.as_deref().copied()),
            other => panic!("not a fill area: {other:?}"),
        })
        .collect();
    assert_eq!(
        edges,
        vec![
            (
                InteriorStyle::Solid,
                2,
                Some(Edge {
                    edgetype: 4,
                    width: 2.0,
                    colour: indexed(3, GREEN),
                })
            ),
            (
                InteriorStyle::Solid,
                2,
                Some(Edge {
                    edgetype: 4,
                    width: 2.0,
                    colour: indexed(1, WHITE),
                })
            ),
        ]
    );
}

#[test]
fn a_workstation_without_bundle_one_uses_the_phigs_defaults() {
    let items = items_of(
        vec![
            Element::Linetype(3),
            Element::IndividualAsf(Aspect::Linetype, AspectSource::Bundled),
            Element::IndividualAsf(Aspect::EdgeFlag, AspectSource::Bundled),
            Element::EdgeFlag(EdgeFlag::On),
            line(),
            fill(),
        ],
        &Tables::default(),
    );
    assert_eq!(polyline_aspects(&items[0]).0, 1);
    assert!(matches!(
        items[1].primitive,
        Primitive::FillArea { edge: None, .. }
    ));
}

#[test]
fn colours_are_bound_through_the_colour_table() {
    let mut tables = Tables::default();
    tables.colours.set(2, [0.5, 0.25, 0.0]);
    tables.colours.set(1, [0.0, 0.0, 0.5]);
    let items = items_of(
        vec![
            Element::PolylineColourIndex(2),
            line(),
            // Undefined: entry 1's colour, the index kept as given.
            Element::PolylineColourIndex(200),
            line(),
        ],
        &tables,
    );
    assert_eq!(items[0].colour, indexed(2, [0.5, 0.25, 0.0]));
    assert_eq!(items[1].colour, indexed(200, [0.0, 0.0, 0.5]));
}

/// One attribute class: the element the parent sets, the one the child sets,
/// the primitive that shows it, and what an item shows of it.
struct Class {
    name: &'static str,
    parent: Vec<Element>,
    child: Vec<Element>,
    primitive: fn() -> Element,
    probe: fn(&DrawList, &DrawItem) -> String,
}

fn classes() -> Vec<Class> {
    let bundled = |aspect| Element::IndividualAsf(aspect, AspectSource::Bundled);
    let half_space = |x: f32| {
        Element::ModellingClippingVolume3(
            ClipOperator::Replace,
            vec![HalfSpace3 {
                point: [x, 0.0, 0.0],
                normal: [1.0, 0.0, 0.0],
            }]
            .into(),
        )
    };
    vec![
        Class {
            name: "polyline",
            parent: vec![Element::Linetype(2), Element::PolylineColourIndex(2)],
            child: vec![Element::Linetype(3), Element::PolylineColourIndex(3)],
            primitive: line,
            probe: |_, item| format!("{:?} {:?}", polyline_aspects(item), item.colour),
        },
        Class {
            name: "polymarker",
            parent: vec![Element::MarkerType(1), Element::MarkerSizeScaleFactor(2.0)],
            child: vec![Element::MarkerType(5), Element::MarkerSizeScaleFactor(3.0)],
            primitive: marker,
            probe: |_, item| format!("{:?}", item.primitive),
        },
        Class {
            name: "interior",
            parent: vec![Element::InteriorStyle(InteriorStyle::Solid)],
            child: vec![Element::InteriorStyle(InteriorStyle::Empty)],
            primitive: fill,
            probe: |_, item| format!("{:?}", item.primitive),
        },
        Class {
            name: "edge",
            parent: vec![Element::EdgeFlag(EdgeFlag::On), Element::EdgeColourIndex(2)],
            child: vec![
                Element::EdgeColourIndex(4),
                Element::EdgewidthScaleFactor(3.0),
            ],
            primitive: fill,
            probe: |_, item| format!("{:?}", item.primitive),
        },
        Class {
            name: "aspect source flags",
            parent: vec![Element::Linetype(2)],
            child: vec![bundled(Aspect::Linetype)],
            primitive: line,
            probe: |_, item| format!("{:?}", polyline_aspects(item)),
        },
        Class {
            name: "bundle index",
            parent: vec![bundled(Aspect::Linetype), Element::PolylineIndex(2)],
            child: vec![Element::PolylineIndex(3)],
            primitive: line,
            probe: |_, item| format!("{:?}", polyline_aspects(item)),
        },
        Class {
            name: "name set",
            parent: vec![Element::AddNamesToSet(vec![1, 2].into())],
            child: vec![
                Element::RemoveNamesFromSet(vec![1].into()),
                Element::AddNamesToSet(vec![3].into()),
            ],
            primitive: line,
            probe: |_, item| format!("{:?}", item.names.as_slice()),
        },
        Class {
            name: "view index",
            parent: vec![Element::ViewIndex(1)],
            child: vec![Element::ViewIndex(2)],
            primitive: line,
            probe: |_, item| item.view_index.to_string(),
        },
        Class {
            name: "identifiers",
            parent: vec![Element::PickIdentifier(4), Element::HlhsrIdentifier(1)],
            child: vec![Element::PickIdentifier(5), Element::HlhsrIdentifier(0)],
            primitive: line,
            probe: |_, item| format!("{} {}", item.pick_id, item.hlhsr_id),
        },
        Class {
            name: "modelling clipping",
            parent: vec![
                half_space(0.25),
                Element::ModellingClippingIndicator(ClipIndicator::Clip),
            ],
            child: vec![
                half_space(0.5),
                Element::ModellingClippingIndicator(ClipIndicator::NoClip),
            ],
            primitive: line,
            probe: |_, item| format!("{:?}", item.clip.planes()),
        },
        Class {
            name: "global transform",
            parent: vec![Element::GlobalTransformation3(Box::new(
                Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0)),
            ))],
            child: vec![Element::GlobalTransformation3(Box::new(Mat4::from_scale(
                Vec3::splat(2.0),
            )))],
            primitive: line,
            probe: |list, item| format!("{:?}", list.world_from_model(item)),
        },
    ]
}

#[test]
fn every_attribute_class_is_inherited_and_does_not_leak_back() {
    let tables = Tables {
        polyline: HashMap::from([
            (1, polyline_bundle(1, 1.0, 1)),
            (2, polyline_bundle(2, 2.0, 2)),
            (3, polyline_bundle(3, 3.0, 3)),
        ]),
        views: HashMap::from([
            (1, ViewRepresentation::DEFAULT),
            (2, ViewRepresentation::DEFAULT),
        ]),
        ..Tables::default()
    };
    for class in classes() {
        let primitive = class.primitive;
        // Parent: set, execute, draw. Child: draw (inherited), set, draw.
        let mut parent = class.parent.clone();
        parent.push(Element::ExecuteStructure(2));
        parent.push(primitive());
        let mut child = vec![primitive()];
        child.extend(class.child.clone());
        child.push(primitive());
        // Reference pictures: the parent's settings alone, the child's on top.
        let mut parent_only = class.parent.clone();
        parent_only.push(primitive());
        let mut both = class.parent.clone();
        both.extend(class.child.clone());
        both.push(primitive());
        let store = store_with(&[(1, parent), (2, child), (3, parent_only), (4, both)]);
        let probe = |root| {
            let list = traverse(&store, &[root], &tables, 16);
            list.items
                .iter()
                .map(|item| (class.probe)(&list, item))
                .collect::<Vec<_>>()
        };
        let (network, parent_only, both) = (probe(1), probe(3), probe(4));
        assert_ne!(
            parent_only, both,
            "{}: the child's setting shows",
            class.name
        );
        assert_eq!(
            network,
            vec![
                parent_only[0].clone(),
                both[0].clone(),
                parent_only[0].clone()
            ],
            "{}",
            class.name
        );
    }
}

#[test]
fn attributes_set_in_a_child_do_not_leak_back() {
    let store = store_with(&[
        (
            1,
            vec![
                Element::PolylineColourIndex(2),
                Element::ExecuteStructure(2),
                line(),
            ],
        ),
        (2, vec![line(), Element::PolylineColourIndex(3), line()]),
    ]);
    let list = run(&store, &[1]);
    let colours: Vec<Option<i32>> = list.items.iter().map(|i| i.colour.index).collect();
    // The child inherits 2, sets 3, and the parent is back to 2.
    assert_eq!(colours, vec![Some(2), Some(3), Some(2)]);
    let paths: Vec<Vec<(i32, u32)>> = list
        .items
        .iter()
        .map(|i| {
            list.path(i)
                .iter()
                .map(|s| (s.structure, s.element))
                .collect()
        })
        .collect();
    assert_eq!(
        paths,
        vec![vec![(1, 2), (2, 1)], vec![(1, 2), (2, 3)], vec![(1, 3)]]
    );
}

#[test]
fn sibling_executions_get_their_own_paths() {
    let store = store_with(&[
        (
            1,
            vec![Element::ExecuteStructure(2), Element::ExecuteStructure(2)],
        ),
        (2, vec![Element::ExecuteStructure(3)]),
        (3, vec![marker()]),
    ]);
    let list = run(&store, &[1]);
    let paths: Vec<Vec<(i32, u32)>> = list
        .items
        .iter()
        .map(|i| {
            list.path(i)
                .iter()
                .map(|s| (s.structure, s.element))
                .collect()
        })
        .collect();
    assert_eq!(
        paths,
        vec![vec![(1, 1), (2, 1), (3, 1)], vec![(1, 2), (2, 1), (3, 1)]]
    );
}

#[test]
fn a_child_starts_with_the_parents_composite_as_global() {
    let translate = Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0));
    let scale = Mat4::from_scale(Vec3::splat(2.0));
    let store = store_with(&[
        (
            1,
            vec![
                Element::LocalTransformation3(Box::new(translate), CompositionType::Replace),
                Element::ExecuteStructure(2),
                line(),
            ],
        ),
        (
            2,
            vec![
                Element::LocalTransformation3(Box::new(scale), CompositionType::Replace),
                line(),
            ],
        ),
    ]);
    let list = run(&store, &[1]);
    let end = |i: usize| {
        list.world_from_model(&list.items[i])
            .transform_point3(Vec3::X)
    };
    // In the child: translate(scale(p)); the child's replace does not
    // discard the inherited global transform.
    assert_eq!(end(0), Vec3::new(2.5, 0.0, 0.0));
    // Back in the parent the local transform is its own again.
    assert_eq!(end(1), Vec3::new(1.5, 0.0, 0.0));
}

#[test]
fn composite_is_global_times_local() {
    let global = Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0));
    let local = Mat4::from_scale(Vec3::new(3.0, 1.0, 1.0));
    let item = |elements| world_of_only_item(elements).transform_point3(Vec3::X);
    // Local first, then global: (1, 0, 0) -> (3, 0, 0) -> (3, 1, 0), in
    // whichever order the two are set.
    let expected = Vec3::new(3.0, 1.0, 0.0);
    assert_eq!(
        item(vec![
            Element::GlobalTransformation3(Box::new(global)),
            Element::LocalTransformation3(Box::new(local), CompositionType::Replace),
            line(),
        ]),
        expected
    );
    assert_eq!(
        item(vec![
            Element::LocalTransformation3(Box::new(local), CompositionType::Replace),
            Element::GlobalTransformation3(Box::new(global)),
            line(),
        ]),
        expected
    );
}

#[test]
fn a_childs_global_transformation_replaces_the_inherited_one() {
    let store = store_with(&[
        (
            1,
            vec![
                Element::LocalTransformation3(
                    Box::new(Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0))),
                    CompositionType::Replace,
                ),
                Element::ExecuteStructure(2),
            ],
        ),
        (
            2,
            vec![
                Element::GlobalTransformation3(Box::new(Mat4::from_scale(Vec3::splat(2.0)))),
                line(),
            ],
        ),
    ]);
    let list = run(&store, &[1]);
    // (1, 0, 0) scaled by 2 only: the parent's translation is gone.
    assert_eq!(
        list.world_from_model(&list.items[0])
            .transform_point3(Vec3::X),
        Vec3::new(2.0, 0.0, 0.0)
    );
}

#[test]
fn preconcatenate_and_postconcatenate_order_differently() {
    let translate = Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0));
    let scale = Mat4::from_scale(Vec3::splat(3.0));
    let end = |composition| {
        world_of_only_item(vec![
            Element::LocalTransformation3(Box::new(translate), CompositionType::Replace),
            Element::LocalTransformation3(Box::new(scale), composition),
            line(),
        ])
        .transform_point3(Vec3::X)
    };
    // Preconcatenate: L' = T S, the scale applies first.
    assert_eq!(
        end(CompositionType::Preconcatenate),
        Vec3::new(4.0, 0.0, 0.0)
    );
    // Postconcatenate: L' = S T, the scale applies after the translation.
    assert_eq!(
        end(CompositionType::Postconcatenate),
        Vec3::new(6.0, 0.0, 0.0)
    );
}

fn half_space(point: [f32; 3], normal: [f32; 3]) -> HalfSpace3 {
    HalfSpace3 { point, normal }
}

fn clip_volume(operator: ClipOperator, half_spaces: Vec<HalfSpace3>) -> Element {
    Element::ModellingClippingVolume3(operator, half_spaces.into())
}

fn clip_on() -> Element {
    Element::ModellingClippingIndicator(ClipIndicator::Clip)
}

fn assert_planes(item: &DrawItem, expected: &[Vec4]) {
    let planes = item.clip.planes();
    assert_eq!(planes.len(), expected.len(), "{planes:?}");
    for (plane, expected) in planes.iter().zip(expected) {
        assert!(
            (*plane - *expected).abs().max_element() < 1e-6,
            "{plane} is not {expected}"
        );
    }
}

#[test]
fn half_spaces_are_stored_in_world_coordinates() {
    let items = items_of(
        vec![
            clip_on(),
            // x >= 0.5 in modelling coordinates translated by 0.25: x >= 0.75.
            Element::LocalTransformation3(
                Box::new(Mat4::from_translation(Vec3::new(0.25, 0.0, 0.0))),
                CompositionType::Replace,
            ),
            clip_volume(
                ClipOperator::Replace,
                vec![half_space([0.5, 0.0, 0.0], [1.0, 0.0, 0.0])],
            ),
            // A later transform does not move the volume.
            Element::LocalTransformation3(
                Box::new(Mat4::from_scale(Vec3::splat(2.0))),
                CompositionType::Replace,
            ),
            line(),
            // x >= 0.25 scaled by 2, normal of length 4: x >= 0.5, unit normal.
            clip_volume(
                ClipOperator::Replace,
                vec![half_space([0.25, 0.0, 0.0], [4.0, 0.0, 0.0])],
            ),
            line(),
            // Rotated a quarter turn about z: x >= 0.5 becomes y >= 0.5.
            Element::LocalTransformation3(
                Box::new(Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2)),
                CompositionType::Replace,
            ),
            clip_volume(
                ClipOperator::Replace,
                vec![half_space([0.5, 0.0, 0.0], [1.0, 0.0, 0.0])],
            ),
            line(),
        ],
        &Tables::default(),
    );
    assert_planes(&items[0], &[Vec4::new(1.0, 0.0, 0.0, -0.75)]);
    assert_planes(&items[1], &[Vec4::new(1.0, 0.0, 0.0, -0.5)]);
    assert_planes(&items[2], &[Vec4::new(0.0, 1.0, 0.0, -0.5)]);
    assert!(items[2].clip.contains(Vec3::new(-3.0, 0.6, 0.0)));
    assert!(!items[2].clip.contains(Vec3::new(5.0, 0.4, 0.0)));
}

#[test]
fn replace_intersect_and_the_indicator() {
    let x_half = half_space([0.5, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let y_half = half_space([0.0, 0.25, 0.0], [0.0, -1.0, 0.0]);
    let items = items_of(
        vec![
            clip_volume(ClipOperator::Replace, vec![x_half]),
            // The indicator is NOCLIP by default: nothing clipped yet.
            line(),
            clip_on(),
            line(),
            clip_volume(ClipOperator::Intersect, vec![y_half]),
            line(),
            clip_volume(ClipOperator::Replace, vec![y_half]),
            line(),
            // Replace with no half-spaces: all of world coordinates.
            clip_volume(ClipOperator::Replace, vec![]),
            line(),
            clip_volume(ClipOperator::Intersect, vec![x_half]),
            Element::ModellingClippingIndicator(ClipIndicator::NoClip),
            line(),
        ],
        &Tables::default(),
    );
    let x_plane = Vec4::new(1.0, 0.0, 0.0, -0.5);
    let y_plane = Vec4::new(0.0, -1.0, 0.0, 0.25);
    assert!(items[0].clip.is_unbounded());
    assert_planes(&items[1], &[x_plane]);
    assert_planes(&items[2], &[x_plane, y_plane]);
    assert_planes(&items[3], &[y_plane]);
    assert!(items[4].clip.is_unbounded());
    assert!(items[5].clip.is_unbounded());
}

#[test]
fn restore_goes_back_to_the_volume_the_structure_inherited() {
    let x_half = half_space([0.5, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let y_half = half_space([0.0, 0.5, 0.0], [0.0, 1.0, 0.0]);
    let store = store_with(&[
        (
            1,
            vec![
                clip_on(),
                clip_volume(ClipOperator::Replace, vec![x_half]),
                Element::ExecuteStructure(2),
                line(),
                // At the root the inherited volume is all of world coordinates.
                Element::RestoreModellingClippingVolume,
                line(),
            ],
        ),
        (
            2,
            vec![
                clip_volume(ClipOperator::Intersect, vec![y_half]),
                line(),
                clip_volume(ClipOperator::Replace, vec![y_half]),
                Element::RestoreModellingClippingVolume,
                line(),
            ],
        ),
    ]);
    let items = run(&store, &[1]).items;
    let x_plane = Vec4::new(1.0, 0.0, 0.0, -0.5);
    let y_plane = Vec4::new(0.0, 1.0, 0.0, -0.5);
    assert_planes(&items[0], &[x_plane, y_plane]);
    assert_planes(&items[1], &[x_plane]);
    assert_planes(&items[2], &[x_plane]);
    assert!(items[3].clip.is_unbounded());
}

#[test]
fn a_half_space_under_a_singular_transform_is_left_out() {
    let item = only_item(vec![
        clip_on(),
        Element::LocalTransformation3(
            Box::new(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))),
            CompositionType::Replace,
        ),
        clip_volume(
            ClipOperator::Replace,
            vec![half_space([0.5, 0.0, 0.0], [1.0, 0.0, 0.0])],
        ),
        line(),
    ]);
    assert!(item.clip.is_unbounded());
}

#[test]
fn undefined_view_indices_draw_with_view_zero() {
    let mut mapped = ViewRepresentation::DEFAULT;
    mapped.mapping = Matrix4::scaling(0.5, 0.5, 1.0);
    let tables = Tables {
        views: HashMap::from([(3, mapped)]),
        ..Tables::default()
    };
    let list = traverse(
        &store_with(&[(
            1,
            vec![
                Element::ViewIndex(3),
                line(),
                Element::ViewIndex(4),
                line(),
                Element::ViewIndex(3),
                line(),
            ],
        )]),
        &[1],
        &tables,
        16,
    );
    let views: Vec<i32> = list.items.iter().map(|i| i.view_index).collect();
    assert_eq!(views, vec![3, 0, 3]);
    // The draw list carries the views it uses that the workstation defines.
    assert_eq!(list.viewing.views, vec![(3, mapped)]);
    assert_eq!(list.viewing.view(3), mapped);
    assert_eq!(list.viewing.view(0), ViewRepresentation::DEFAULT);
}

#[test]
fn the_invisibility_filter_leaves_primitives_out() {
    let tables = Tables {
        invisibility: NameFilter {
            inclusion: vec![2, 8],
            exclusion: vec![5],
        },
        ..Tables::default()
    };
    let items = items_of(
        vec![
            // No names: not selected.
            Element::PickIdentifier(1),
            line(),
            // {1}: misses the inclusion set.
            Element::AddNamesToSet(vec![1].into()),
            Element::PickIdentifier(2),
            line(),
            // {1, 2}: meets the inclusion set, misses the exclusion set.
            Element::AddNamesToSet(vec![2].into()),
            Element::PickIdentifier(3),
            line(),
            marker(),
            fill(),
            // {1, 2, 5}: meets the exclusion set.
            Element::AddNamesToSet(vec![5].into()),
            Element::PickIdentifier(4),
            line(),
        ],
        &tables,
    );
    let picks: Vec<i32> = items.iter().map(|i| i.pick_id).collect();
    assert_eq!(picks, vec![1, 2, 4]);
}

#[test]
fn the_highlighting_filter_marks_primitives() {
    let tables = Tables {
        highlighting: NameFilter {
            inclusion: vec![3],
            exclusion: vec![4],
        },
        invisibility: NameFilter {
            inclusion: vec![9],
            exclusion: vec![],
        },
        ..Tables::default()
    };
    let items = items_of(
        vec![
            line(),
            Element::AddNamesToSet(vec![3].into()),
            line(),
            marker(),
            fill(),
            Element::AddNamesToSet(vec![4].into()),
            line(),
            Element::RemoveNamesFromSet(vec![4].into()),
            // Invisible wins over highlighted.
            Element::AddNamesToSet(vec![9].into()),
            line(),
        ],
        &tables,
    );
    let highlighted: Vec<bool> = items.iter().map(|i| i.highlighted).collect();
    assert_eq!(highlighted, vec![false, true, true, true, false]);
}

#[test]
fn nesting_beyond_the_limit_is_not_followed() {
    let store = store_with(&[
        (1, vec![Element::ExecuteStructure(2)]),
        (2, vec![Element::ExecuteStructure(3), line()]),
        (3, vec![line()]),
    ]);
    assert_eq!(traverse(&store, &[1], &Tables::default(), 2).items.len(), 2);
    assert_eq!(traverse(&store, &[1], &Tables::default(), 1).items.len(), 1);
}

#[test]
fn posted_roots_each_start_from_the_defaults() {
    let store = store_with(&[
        (1, vec![Element::PolylineColourIndex(2), line()]),
        (2, vec![line()]),
    ]);
    let colours: Vec<Option<i32>> = run(&store, &[1, 2])
        .items
        .iter()
        .map(|i| i.colour.index)
        .collect();
    assert_eq!(colours, vec![Some(2), Some(1)]);
}

#[test]
fn the_trace_of_a_traversal() {
    let store = store_with(&[
        (
            1,
            vec![
                Element::AddNamesToSet(vec![4].into()),
                Element::LocalTransformation3(
                    Box::new(Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0))),
                    CompositionType::Replace,
                ),
                Element::ExecuteStructure(2),
            ],
        ),
        (
            2,
            vec![
                Element::InteriorStyle(InteriorStyle::Solid),
                Element::InteriorColourIndex(3),
                clip_on(),
                clip_volume(
                    ClipOperator::Replace,
                    vec![half_space([0.0, 0.5, 0.0], [0.0, 2.0, 0.0])],
                ),
                fill(),
            ],
        ),
    ]);
    assert_eq!(
        run(&store, &[1]).to_trace(),
        "fill_area3 style=solid style_index=1 edge=off colour=3 rgb=(0.0000,1.0000,0.0000) \
         view=0 names={4} pick=0 hlhsr=0 highlight=off clip=[(0.0000,1.0000,0.0000,-0.5000)] \
         path=1:3/2:5 world=[(0.5000,0.0000,0.0000)(1.5000,0.0000,0.0000)(0.5000,1.0000,0.0000)]\n"
    );
}

#[test]
fn a_draw_item_is_small() {
    // The draw list of a big store is mostly items: their size is most of
    // the traversal's memory traffic. (A fill area's pattern, boxed, took
    // it from 120 to 128 bytes.)
    assert!(std::mem::size_of::<DrawItem>() <= 128);
}

#[test]
fn fill_area_sets_and_cell_arrays_are_drawn_with_their_attributes() {
    let boundaries = Arc::new(crate::css::Boundaries::new([
        vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        vec![Vec3::new(0.1, 0.1, 0.0), Vec3::new(0.2, 0.1, 0.0)],
    ]));
    let cells = Arc::new(crate::css::CellArray {
        corners: vec![Vec3::Y, Vec3::X, Vec3::ONE].into(),
        columns: 2,
        rows: 1,
        colours: vec![2, 99].into(),
    });
    let store = store_with(&[(
        1,
        vec![
            Element::InteriorStyle(InteriorStyle::Hatch),
            Element::InteriorStyleIndex(3),
            Element::InteriorColourIndex(4),
            Element::EdgeFlag(EdgeFlag::On),
            Element::Edgetype(2),
            Element::FillAreaSet3(Arc::clone(&boundaries)),
            Element::CellArray3(cells),
        ],
    )]);
    let list = run(&store, &[1]);
    let Primitive::FillAreaSet {
        boundaries: drawn,
        style,
        style_index,
        pattern,
        edge,
    } = &list.items[0].primitive
    else {
        panic!("not a fill area set: {:?}", list.items[0].primitive);
    };
    assert!(Arc::ptr_eq(drawn, &boundaries));
    assert_eq!(
        (*style, *style_index, pattern.is_none()),
        (InteriorStyle::Hatch, 3, true)
    );
    assert_eq!(edge.as_deref().map(|e| e.edgetype), Some(2));
    assert_eq!(list.items[0].colour, indexed(4, BLUE));
    // Colour 99 is undefined: entry 1's colour. The item's colour is the
    // first cell's.
    let Primitive::CellArray { colours, .. } = &list.items[1].primitive else {
        panic!("not a cell array: {:?}", list.items[1].primitive);
    };
    assert_eq!(**colours, [indexed(2, RED), indexed(99, WHITE)]);
    assert_eq!(list.items[1].colour, indexed(2, RED));
    let trace = list.to_trace();
    let lines: Vec<&str> = trace.lines().collect();
    assert!(lines[0].starts_with(
        "fill_area_set3 style=hatch style_index=3 edge=on edgetype=2 edgewidth=1.0000 \
         edge_colour=1 edge_rgb=(1.0000,1.0000,1.0000) boundaries=[3,2] colour=4 "
    ));
    assert!(lines[0].ends_with(
        "world=[(0.0000,0.0000,0.0000)(1.0000,0.0000,0.0000)(0.0000,1.0000,0.0000)\
         (0.1000,0.1000,0.0000)(0.2000,0.1000,0.0000)]"
    ));
    assert!(lines[1].starts_with("cell_array3 dimensions=2x1 cells=[2,99] colour=2 "));
    assert!(lines[1]
        .ends_with("world=[(0.0000,1.0000,0.0000)(1.0000,0.0000,0.0000)(1.0000,1.0000,1.0000)]"));
}

#[test]
fn patterns_are_placed_by_the_pattern_attributes() {
    let mut tables = Tables::default();
    tables.patterns.insert(
        1,
        Pattern {
            width: 2,
            height: 1,
            colours: vec![3, 4],
        },
    );
    // Defaults: size (1, 1) at the origin along x and y; pattern index 7
    // is undefined, so pattern 1 is used.
    let items = items_of(
        vec![
            Element::InteriorStyle(InteriorStyle::Pattern),
            Element::InteriorStyleIndex(7),
            fill(),
            Element::PatternSize(0.5, 0.25),
            Element::PatternReferencePointAndVectors(Box::new([
                Vec3::new(1.0, 2.0, 3.0),
                Vec3::new(0.0, 2.0, 0.0),
                Vec3::new(0.0, 0.0, -3.0),
            ])),
            fill(),
        ],
        &tables,
    );
    let pattern_of = |item: &DrawItem| match &item.primitive {
        Primitive::FillArea {
            pattern: Some(pattern),
            ..
        } => (**pattern).clone(),
        other => panic!("no pattern: {other:?}"),
    };
    let first = pattern_of(&items[0]);
    assert_eq!(
        (first.origin, first.width_end, first.height_end),
        (Vec3::ZERO, Vec3::X, Vec3::Y)
    );
    assert_eq!((first.columns, first.rows), (2, 1));
    assert_eq!(*first.colours, [indexed(3, GREEN), indexed(4, BLUE)]);
    // The vectors give directions only: the size is measured along them.
    let second = pattern_of(&items[1]);
    assert_eq!(second.origin, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(second.width_end, Vec3::new(1.0, 2.5, 3.0));
    assert_eq!(second.height_end, Vec3::new(1.0, 2.0, 2.75));
    // Without a pattern table the interior has no pattern (drawn hollow).
    let item = only_item(vec![Element::InteriorStyle(InteriorStyle::Pattern), fill()]);
    assert!(matches!(
        item.primitive,
        Primitive::FillArea { pattern: None, .. }
    ));
}

#[test]
fn pattern_attributes_start_at_the_phigs_defaults() {
    let state = TraversalState::default();
    assert_eq!(state.pattern.size, [1.0, 1.0]);
    assert_eq!(state.pattern.reference_point, Vec3::ZERO);
    assert_eq!(state.pattern.vectors, [Vec3::X, Vec3::Y]);
}

#[test]
fn a_placed_root_premultiplies_what_its_network_sets_up() {
    // Structure 1 sets a global transform (scale 2) and a local one
    // (translate x by 1), draws, then executes 2, which draws at its
    // parent's composite. Placed by T(0, 5, 0) and recoloured.
    let scale = Mat4::from_scale(Vec3::splat(2.0));
    let translate = Mat4::from_translation(Vec3::X);
    let store = store_with(&[
        (
            1,
            vec![
                Element::GlobalTransformation3(Box::new(scale)),
                Element::LocalTransformation3(Box::new(translate), CompositionType::Replace),
                clip_volume(
                    ClipOperator::Replace,
                    vec![half_space([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])],
                ),
                clip_on(),
                line(),
                Element::ExecuteStructure(2),
            ],
        ),
        (2, vec![marker()]),
    ]);
    let world_from_root = Mat4::from_translation(Vec3::new(0.0, 5.0, 0.0));
    let roots = [
        Root::posted(1),
        Root {
            structure: 1,
            world_from_root,
            recolour: Some([1.0, 0.5, 0.0]),
        },
    ];
    let list = traverse_roots(&store, &roots, &Tables::default(), 16);
    assert_eq!(list.items.len(), 4);
    let composite = scale * translate;
    for (item, placement, recolour) in [
        (&list.items[0], Mat4::IDENTITY, None),
        (&list.items[1], Mat4::IDENTITY, None),
        (&list.items[2], world_from_root, Some([1.0, 0.5, 0.0])),
        (&list.items[3], world_from_root, Some([1.0, 0.5, 0.0])),
    ] {
        assert_eq!(list.world_from_model(item), placement * composite);
        assert_eq!(list.surface(item).recolour, recolour);
    }
    // The line at model (0, 0, 0): world (2, 0, 0), placed (2, 5, 0).
    let placed_origin = list
        .world_from_model(&list.items[2])
        .transform_point3(Vec3::ZERO);
    assert_eq!(placed_origin, Vec3::new(2.0, 5.0, 0.0));
    // The clipping plane x >= 0 in modelling coordinates is x >= 2 in the
    // world, placed or not (the placement moves along y): (1, 0, 0, -2).
    assert_planes(&list.items[0], &[Vec4::new(1.0, 0.0, 0.0, -2.0)]);
    assert_planes(&list.items[2], &[Vec4::new(1.0, 0.0, 0.0, -2.0)]);
    // Only the recoloured items say so in the trace.
    let trace = list.to_trace();
    let lines: Vec<&str> = trace.lines().collect();
    assert!(!lines[0].contains("recolour"));
    assert!(lines[2].ends_with(" recolour=(1.0000,0.5000,0.0000)"));
}
