//! Property tests: every message survives encode then decode, and JSON.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use phigs_protocol::handshake::{HandshakeReply, Hello, Limits, Welcome};
use phigs_protocol::PickStep;
use phigs_protocol::{
    codec, Batch, ClientMessage, CompositionType, ControlFlag, EdgeBundle, ElementKind, ElementRef,
    ErrorCode, Event, GeneralColour, HalfSpace3, Image, ImageFormat, InteriorBundle, InteriorStyle,
    Limits3, Matrix4, NameFilter, Operation, Pattern, PhigsError, Points3, PolylineBundle,
    PolymarkerBundle, PostedStructure, RegenerationFlag, Reply, Representation, ServerMessage,
    SessionInfo, StructureStatus, TextBundle, Topic, ViewRepresentation, WorkstationChange,
    WorkstationType,
};
use phigs_protocol::{
    CameraLookat, CameraProjection, CameraSpec, DofKey, FreeKey, KeyframeTrack, NodeKindSpec,
    PostedNode, TcbSpec, Transform3, TransientSpec,
};
use phigs_protocol::{
    DepthCueRepresentation, FacetData, FillAreaSetData, LightSource, ReflectanceProperties,
    VertexData,
};
use proptest::collection::vec;
use proptest::num::f32 as pf32;
use proptest::prelude::*;
use proptest::sample::select;

/// Any finite float: normal, subnormal or zero, of either sign.
fn finite() -> impl Strategy<Value = f32> + Clone {
    pf32::POSITIVE | pf32::NEGATIVE | pf32::NORMAL | pf32::SUBNORMAL | pf32::ZERO
}

/// Any float at all, NaN payloads and infinities included.
fn any_bits() -> impl Strategy<Value = f32> + Clone {
    any::<u32>().prop_map(f32::from_bits)
}

fn points(f: impl Strategy<Value = f32> + Clone) -> impl Strategy<Value = Points3> {
    vec([f.clone(), f.clone(), f], 0..20).prop_map(Points3)
}

fn matrix(f: impl Strategy<Value = f32> + Clone) -> impl Strategy<Value = Matrix4> {
    let row = [f.clone(), f.clone(), f.clone(), f];
    [row.clone(), row.clone(), row.clone(), row].prop_map(|rows| Matrix4 { rows })
}

fn interior_style() -> impl Strategy<Value = InteriorStyle> {
    prop_oneof![
        Just(InteriorStyle::Hollow),
        Just(InteriorStyle::Solid),
        Just(InteriorStyle::Pattern),
        Just(InteriorStyle::Hatch),
        Just(InteriorStyle::Empty),
    ]
}

fn composition() -> impl Strategy<Value = CompositionType> {
    prop_oneof![
        Just(CompositionType::Preconcatenate),
        Just(CompositionType::Postconcatenate),
        Just(CompositionType::Replace),
    ]
}

fn image_format() -> impl Strategy<Value = ImageFormat> {
    prop_oneof![Just(ImageFormat::Png), Just(ImageFormat::Rgba8)]
}

/// Every `Operation` variant, with floats drawn from `f`.
fn operation(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Operation> {
    prop_oneof![
        output_and_control_operation(f.clone()),
        editing_operation(),
        structure_inquiry_operation(f.clone()),
        archive_operation(),
        attribute_operation(f.clone()),
        workstation_operation(f.clone()),
        area_operation(f.clone()),
        pick_operation(f.clone()),
        plus_primitive_operation(f.clone()),
        plus_attribute_operation(f.clone()),
        node_operation(),
        node_control_operation(),
        node_display_operation(f),
        session_operation(),
    ]
    .boxed()
}

/// Any subscription topic.
fn topic() -> impl Strategy<Value = Topic> {
    prop_oneof![
        Just(Topic::Structures),
        any::<i32>().prop_map(Topic::Structure),
        Just(Topic::Nodes),
        Just(Topic::Workstations),
        Just(Topic::Input),
        Just(Topic::Sessions),
    ]
}

/// The operations of sessions and durability (200 to 204).
fn session_operation() -> BoxedStrategy<Operation> {
    prop_oneof![
        vec(topic(), 0..6).prop_map(|topics| Operation::Subscribe { topics }),
        vec(topic(), 0..6).prop_map(|topics| Operation::Unsubscribe { topics }),
        Just(Operation::InquireServerState),
        Just(Operation::InquireSessions),
        Just(Operation::AdminSnapshot),
    ]
    .boxed()
}

/// Replies to the session and durability operations; the server state
/// holds operations with floats from `f`.
fn session_reply(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Reply> {
    let session = (
        any::<u64>(),
        ".{0,12}",
        proptest::option::of(any::<i32>()),
        any::<(u64, u64)>(),
        vec(topic(), 0..4),
    )
        .prop_map(
            |(
                session,
                client_name,
                open_structure,
                (operations_applied, pending_bytes),
                topics,
            )| {
                SessionInfo {
                    session,
                    client_name,
                    open_structure,
                    operations_applied,
                    pending_bytes,
                    topics,
                }
            },
        );
    prop_oneof![
        vec(output_and_control_operation(f), 0..6)
            .prop_map(|operations| Reply::ServerState { operations }),
        vec(session, 0..4).prop_map(|sessions| Reply::Sessions { sessions }),
        any::<(u64, u64)>()
            .prop_map(|(operations, bytes)| Reply::SnapshotWritten { operations, bytes }),
    ]
    .boxed()
}

/// Any workstation change.
fn workstation_change() -> impl Strategy<Value = WorkstationChange> {
    prop_oneof![
        Just(WorkstationChange::Opened),
        Just(WorkstationChange::Updated),
        any::<(u32, u32)>()
            .prop_map(|(width, height)| WorkstationChange::Resized { width, height }),
        Just(WorkstationChange::Closed),
    ]
}

/// The events of sessions, structures and workstations, and the lag notice.
fn session_event() -> BoxedStrategy<Event> {
    prop_oneof![
        (
            any::<u64>(),
            vec(any::<i32>(), 0..8),
            vec(any::<i32>(), 0..8)
        )
            .prop_map(|(by, changed, deleted)| Event::StructuresChanged {
                by,
                changed,
                deleted
            }),
        (
            proptest::option::of(any::<u64>()),
            any::<i32>(),
            workstation_change()
        )
            .prop_map(|(by, workstation, change)| Event::WorkstationChanged {
                by,
                workstation,
                change
            }),
        (any::<u64>(), ".{0,12}").prop_map(|(session, client_name)| Event::SessionJoined {
            session,
            client_name
        }),
        any::<u64>().prop_map(|session| Event::SessionLeft { session }),
        any::<u64>().prop_map(|coalesced| Event::Lagged { coalesced }),
    ]
    .boxed()
}

/// A double that survives JSON exactly (a multiple of 1/1024).
fn node_double() -> impl Strategy<Value = f64> + Clone {
    (-1_000_000i32..1_000_000).prop_map(|n| f64::from(n) / 1024.0)
}

fn transform3() -> impl Strategy<Value = Transform3> {
    vec(node_double(), 16).prop_map(|v| {
        let mut rows = [[0.0; 4]; 4];
        for (i, x) in v.into_iter().enumerate() {
            rows[i / 4][i % 4] = x;
        }
        Transform3 { rows }
    })
}

fn node_kind() -> impl Strategy<Value = NodeKindSpec> {
    prop_oneof![
        Just(NodeKindSpec::Neutral),
        (any::<bool>(), node_double(), node_double()).prop_map(|(translational, a, b)| {
            NodeKindSpec::Joint {
                translational,
                limits: [a, b],
            }
        }),
        any::<bool>().prop_map(|scalable| NodeKindSpec::Free { scalable }),
        any::<i32>().prop_map(|structure| NodeKindSpec::Figure { structure }),
        Just(NodeKindSpec::Camera),
        any::<i32>().prop_map(|light_index| NodeKindSpec::Light { light_index }),
        (any::<u32>(), vec(any::<u8>(), 0..20))
            .prop_map(|(type_id, data)| NodeKindSpec::Terminal { type_id, data }),
    ]
}

/// The data-hierarchy operations.
fn node_operation() -> BoxedStrategy<Operation> {
    prop_oneof![
        (any::<(i32, i32)>(), "[a-z]{0,8}", node_kind(), transform3()).prop_map(
            |((id, father), name, kind, initial)| Operation::NodeCreate {
                id,
                father,
                name,
                kind,
                initial,
            }
        ),
        any::<i32>().prop_map(|id| Operation::NodeDelete { id }),
        (any::<i32>(), "[a-z]{0,8}").prop_map(|(id, name)| Operation::NodeRename { id, name }),
        (any::<i32>(), node_double()).prop_map(|(id, value)| Operation::NodeSetDof { id, value }),
        (vec(any::<i32>(), 0..8), vec(node_double(), 0..8))
            .prop_map(|(ids, values)| Operation::NodeSetDofs { ids, values }),
        (any::<i32>(), transform3())
            .prop_map(|(id, transform)| Operation::NodeSetFree { id, transform }),
        (any::<i32>(), node_double())
            .prop_map(|(id, value)| Operation::NodeTransientSet { id, value }),
        any::<i32>().prop_map(|id| Operation::NodeTransientValidate { id }),
        any::<i32>().prop_map(|id| Operation::NodeTransientDiscard { id }),
        any::<i32>().prop_map(|id| Operation::NodeDock { id }),
        any::<i32>().prop_map(|id| Operation::NodeUndock { id }),
        any::<(i32, i32)>().prop_map(|(id, new_father)| Operation::NodeTransfer { id, new_father }),
        any::<(i32, i32)>().prop_map(|(a, b)| Operation::NodeRelativeTransform { a, b }),
        any::<i32>().prop_map(|id| Operation::InquireNodeGlobalTransform { id }),
        (any::<i32>(), transform3(), any::<bool>(), any::<u32>()).prop_map(
            |(end, target, position_only, max_iterations)| Operation::NodeSolveIk {
                end,
                target,
                position_only,
                max_iterations,
            }
        ),
        any::<i32>().prop_map(|id| Operation::InquireNode { id }),
    ]
    .boxed()
}

fn camera_spec() -> impl Strategy<Value = CameraSpec> {
    let projection = prop_oneof![
        [node_double(), node_double(), node_double(), node_double()]
            .prop_map(|window| CameraProjection::Parallel { window }),
        (node_double(), node_double()).prop_map(|(field_of_view, aspect)| {
            CameraProjection::Perspective {
                field_of_view,
                aspect,
            }
        }),
    ];
    let lookat = prop_oneof![
        Just(CameraLookat::Default),
        (any::<i32>(), [node_double(), node_double(), node_double()])
            .prop_map(|(view_node, up)| CameraLookat::To { view_node, up }),
        (any::<i32>(), node_double(), node_double()).prop_map(|(view_node, azimuth, elevation)| {
            CameraLookat::From {
                view_node,
                azimuth,
                elevation,
            }
        }),
        (any::<i32>(), node_double(), node_double(), node_double()).prop_map(
            |(view_node, azimuth, elevation, radius)| CameraLookat::Bubble {
                view_node,
                azimuth,
                elevation,
                radius,
            }
        ),
    ];
    (
        projection,
        node_double(),
        node_double(),
        node_double(),
        lookat,
    )
        .prop_map(|(projection, near, far, zoom, lookat)| CameraSpec {
            projection,
            near,
            far,
            zoom,
            lookat,
        })
}

fn tcb() -> impl Strategy<Value = TcbSpec> {
    (node_double(), node_double(), node_double()).prop_map(|(tension, continuity, bias)| TcbSpec {
        tension,
        continuity,
        bias,
    })
}

fn keyframe_track() -> impl Strategy<Value = KeyframeTrack> {
    prop_oneof![
        vec(
            (node_double(), node_double(), tcb()).prop_map(|(time, value, tcb)| DofKey {
                time,
                value,
                tcb
            }),
            0..6
        )
        .prop_map(|keys| KeyframeTrack::Dof { keys }),
        vec(
            (node_double(), transform3(), tcb()).prop_map(|(time, transform, tcb)| FreeKey {
                time,
                transform,
                tcb
            }),
            0..3
        )
        .prop_map(|keys| KeyframeTrack::Free { keys }),
        Just(KeyframeTrack::None),
    ]
}

fn transient_spec() -> impl Strategy<Value = TransientSpec> {
    prop_oneof![
        node_double().prop_map(TransientSpec::Dof),
        transform3().prop_map(TransientSpec::Transform),
    ]
}

/// The node operations of sharing, FREE transients, cameras,
/// memorisation, keyframes and events (184 to 194).
fn node_control_operation() -> BoxedStrategy<Operation> {
    prop_oneof![
        (
            any::<(i32, i32)>(),
            "[a-z]{0,8}",
            any::<i32>(),
            transform3()
        )
            .prop_map(
                |((id, father), name, shared, initial)| Operation::NodeShare {
                    id,
                    father,
                    name,
                    shared,
                    initial,
                }
            ),
        (any::<i32>(), transform3())
            .prop_map(|(id, transform)| Operation::NodeTransientSetFree { id, transform }),
        (any::<i32>(), camera_spec())
            .prop_map(|(id, camera)| Operation::NodeSetCamera { id, camera }),
        Just(Operation::NodeEndStep),
        any::<i32>().prop_map(|id| Operation::InquireNodeState { id }),
        (any::<i32>(), node_double())
            .prop_map(|(id, time_step)| Operation::InquireNodeDerivatives { id, time_step }),
        (any::<i32>(), keyframe_track())
            .prop_map(|(id, track)| Operation::NodeKeyframesSet { id, track }),
        (node_double(), any::<bool>())
            .prop_map(|(rate, looped)| Operation::NodePlay { rate, looped }),
        node_double().prop_map(|time| Operation::NodeSeek { time }),
        Just(Operation::InquireNodeAnimation),
        any::<bool>().prop_map(|enabled| Operation::SubscribeNodeEvents { enabled }),
    ]
    .boxed()
}

/// The node operations of workstations (195 to 199), with floats from `f`.
fn node_display_operation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> BoxedStrategy<Operation> {
    prop_oneof![
        (any::<(i32, i32)>(), f.clone()).prop_map(|((workstation, node), priority)| {
            Operation::PostNode {
                workstation,
                node,
                priority,
            }
        }),
        any::<(i32, i32)>()
            .prop_map(|(workstation, node)| Operation::UnpostNode { workstation, node }),
        any::<i32>().prop_map(|workstation| Operation::InquirePostedNodes { workstation }),
        (any::<i32>(), any::<bool>(), rgb(f)).prop_map(|(workstation, show, colour)| {
            Operation::SetNodeTransientDisplay {
                workstation,
                show,
                colour,
            }
        }),
        (any::<(i32, i32)>(), proptest::option::of(any::<i32>())).prop_map(
            |((workstation, view_index), camera)| {
                Operation::SetViewCamera {
                    workstation,
                    view_index,
                    camera,
                }
            }
        ),
    ]
    .boxed()
}

/// Replies to the node state, animation and posted-node inquiries, with
/// floats from `f`.
fn node_state_reply(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Reply> {
    prop_oneof![
        (
            (
                transform3(),
                proptest::option::of(transform3()),
                proptest::option::of(transient_spec()),
                proptest::option::of(any::<i32>()),
            ),
            (
                vec(any::<i32>(), 0..5),
                proptest::option::of(camera_spec()),
                proptest::option::of([node_double(), node_double(), node_double()]),
                any::<bool>(),
            )
        )
            .prop_map(
                |(
                    (initial, variable, transient, dock),
                    (sharing, camera, dof_history, has_track),
                )| Reply::NodeState {
                    initial,
                    variable,
                    transient,
                    dock,
                    sharing,
                    camera,
                    dof_history,
                    has_track,
                }
            ),
        (node_double(), node_double())
            .prop_map(|(first, second)| Reply::NodeDerivatives { first, second }),
        (
            node_double(),
            node_double(),
            any::<bool>(),
            proptest::option::of([node_double(), node_double()]),
            vec(any::<i32>(), 0..5)
        )
            .prop_map(|(time, rate, looped, range, tracks)| Reply::NodeAnimation {
                time,
                rate,
                looped,
                range,
                tracks,
            }),
        vec(
            (any::<i32>(), f).prop_map(|(node, priority)| PostedNode { node, priority }),
            0..6
        )
        .prop_map(|nodes| Reply::PostedNodes { nodes }),
    ]
    .boxed()
}

/// Replies to the node inquiries.
fn node_reply() -> BoxedStrategy<Reply> {
    prop_oneof![
        transform3().prop_map(|transform| Reply::NodeTransform { transform }),
        (any::<bool>(), any::<u32>(), node_double(), node_double()).prop_map(
            |(converged, iterations, position_error, orientation_error)| Reply::IkResult {
                converged,
                iterations,
                position_error,
                orientation_error,
            }
        ),
        (
            "[a-z]{0,8}",
            proptest::option::of(any::<i32>()),
            vec(any::<i32>(), 0..5),
            node_kind(),
            proptest::option::of(node_double()),
        )
            .prop_map(|(name, father, children, kind, dof)| Reply::Node {
                name,
                father,
                children,
                kind,
                dof,
            }),
    ]
    .boxed()
}

/// The operations of protocol version 1's first release: output
/// primitives, a few attributes, posting, and the first inquiries.
fn output_and_control_operation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> BoxedStrategy<Operation> {
    prop_oneof![
        (any::<i32>(), workstation_type())
            .prop_map(|(id, kind)| Operation::OpenWorkstation { id, kind }),
        any::<i32>().prop_map(|id| Operation::CloseWorkstation { id }),
        any::<i32>().prop_map(|id| Operation::OpenStructure { id }),
        Just(Operation::CloseStructure),
        points(f.clone()).prop_map(|points| Operation::Polyline3 { points }),
        points(f.clone()).prop_map(|points| Operation::Polymarker3 { points }),
        points(f.clone()).prop_map(|points| Operation::FillArea3 { points }),
        any::<i32>().prop_map(|index| Operation::SetPolylineColourIndex { index }),
        f.clone()
            .prop_map(|scale| Operation::SetLinewidthScaleFactor { scale }),
        any::<i32>().prop_map(|index| Operation::SetPolymarkerColourIndex { index }),
        any::<i32>().prop_map(|marker_type| Operation::SetMarkerType { marker_type }),
        f.clone()
            .prop_map(|scale| Operation::SetMarkerSizeScaleFactor { scale }),
        any::<i32>().prop_map(|index| Operation::SetInteriorColourIndex { index }),
        interior_style().prop_map(|style| Operation::SetInteriorStyle { style }),
        (
            any::<i32>(),
            any::<i32>(),
            [f.clone(), f.clone(), f.clone()]
        )
            .prop_map(
                |(workstation, index, colour)| Operation::SetColourRepresentation {
                    workstation,
                    index,
                    colour,
                }
            ),
        (matrix(f.clone()), composition()).prop_map(|(matrix, composition)| {
            Operation::SetLocalTransformation3 {
                matrix,
                composition,
            }
        }),
        any::<i32>().prop_map(|id| Operation::ExecuteStructure { id }),
        (any::<i32>(), any::<i32>(), f).prop_map(|(workstation, structure, priority)| {
            Operation::PostStructure {
                workstation,
                structure,
                priority,
            }
        }),
        (any::<i32>(), any::<i32>()).prop_map(|(workstation, structure)| {
            Operation::UnpostStructure {
                workstation,
                structure,
            }
        }),
        (
            any::<i32>(),
            prop_oneof![
                Just(RegenerationFlag::Perform),
                Just(RegenerationFlag::Postpone)
            ]
        )
            .prop_map(|(workstation, regeneration)| Operation::UpdateWorkstation {
                workstation,
                regeneration,
            }),
        (
            any::<i32>(),
            prop_oneof![Just(ControlFlag::Conditionally), Just(ControlFlag::Always)]
        )
            .prop_map(|(workstation, control)| Operation::RedrawAllStructures {
                workstation,
                control,
            }),
        Just(Operation::Sync),
        any::<i32>().prop_map(|id| Operation::InquireStructureStatus { id }),
        Just(Operation::InquireElementPointer),
        any::<i32>().prop_map(|workstation| Operation::InquirePostedStructures { workstation }),
        (any::<i32>(), image_format()).prop_map(|(workstation, format)| Operation::FetchImage {
            workstation,
            format,
        }),
    ]
    .boxed()
}

fn element_kinds() -> impl Strategy<Value = Vec<ElementKind>> {
    vec(select(common::ELEMENT_KINDS), 0..5)
}

fn element_ref() -> impl Strategy<Value = ElementRef> {
    (any::<i32>(), any::<i32>()).prop_map(|(structure, element)| ElementRef { structure, element })
}

fn path() -> impl Strategy<Value = Vec<ElementRef>> {
    vec(element_ref(), 0..6)
}

fn ids() -> impl Strategy<Value = Vec<i32>> {
    vec(any::<i32>(), 0..8)
}

fn name_filter() -> impl Strategy<Value = NameFilter> {
    (vec(any::<u32>(), 0..6), vec(any::<u32>(), 0..6)).prop_map(|(inclusion, exclusion)| {
        NameFilter {
            inclusion,
            exclusion,
        }
    })
}

fn general_colour(f: impl Strategy<Value = f32> + Clone) -> impl Strategy<Value = GeneralColour> {
    prop_oneof![
        any::<i32>().prop_map(GeneralColour::Indirect),
        [f.clone(), f.clone(), f].prop_map(GeneralColour::Rgb),
    ]
}

fn limits3(f: impl Strategy<Value = f32> + Clone) -> impl Strategy<Value = Limits3> {
    [f.clone(), f.clone(), f.clone(), f.clone(), f.clone(), f].prop_map(
        |[x_min, x_max, y_min, y_max, z_min, z_max]| Limits3 {
            x_min,
            x_max,
            y_min,
            y_max,
            z_min,
            z_max,
        },
    )
}

fn view_representation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = ViewRepresentation> {
    (
        matrix(f.clone()),
        matrix(f.clone()),
        limits3(f),
        select(common::CLIP_INDICATORS),
        select(common::CLIP_INDICATORS),
        select(common::CLIP_INDICATORS),
    )
        .prop_map(
            |(orientation, mapping, clip_limits, xy_clip, back_clip, front_clip)| {
                ViewRepresentation {
                    orientation,
                    mapping,
                    clip_limits,
                    xy_clip,
                    back_clip,
                    front_clip,
                }
            },
        )
}

fn representation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = Representation> {
    prop_oneof![
        (any::<i32>(), f.clone(), general_colour(f.clone())).prop_map(
            |(linetype, width, colour)| Representation::Polyline(PolylineBundle {
                linetype,
                width,
                colour
            })
        ),
        (any::<i32>(), f.clone(), general_colour(f.clone())).prop_map(
            |(marker_type, size, colour)| Representation::Polymarker(PolymarkerBundle {
                marker_type,
                size,
                colour
            })
        ),
        (
            any::<i32>(),
            select(common::TEXT_PRECISIONS),
            f.clone(),
            f.clone(),
            general_colour(f.clone())
        )
            .prop_map(|(font, precision, expansion, spacing, colour)| {
                Representation::Text(TextBundle {
                    font,
                    precision,
                    expansion,
                    spacing,
                    colour,
                })
            }),
        (interior_style(), any::<i32>(), general_colour(f.clone())).prop_map(
            |(style, style_index, colour)| Representation::Interior(InteriorBundle {
                style,
                style_index,
                colour
            })
        ),
        (
            select(common::EDGE_FLAGS),
            any::<i32>(),
            f.clone(),
            general_colour(f.clone())
        )
            .prop_map(|(flag, edgetype, width, colour)| {
                Representation::Edge(EdgeBundle {
                    flag,
                    edgetype,
                    width,
                    colour,
                })
            }),
        (any::<u32>(), any::<u32>(), vec(any::<i32>(), 0..16)).prop_map(
            |(width, height, colours)| Representation::Pattern(Pattern {
                width,
                height,
                colours
            })
        ),
        [f.clone(), f.clone(), f].prop_map(Representation::Colour),
    ]
}

/// Structure editing and management (ISO 9592 4.4.4, 4.4.5).
fn editing_operation() -> BoxedStrategy<Operation> {
    prop_oneof![
        select(common::EDIT_MODES).prop_map(|mode| Operation::SetEditMode { mode }),
        any::<i32>().prop_map(|position| Operation::SetElementPointer { position }),
        any::<i32>().prop_map(|offset| Operation::OffsetElementPointer { offset }),
        any::<i32>().prop_map(|label| Operation::SetElementPointerAtLabel { label }),
        any::<i32>().prop_map(|label| Operation::Label { label }),
        Just(Operation::DeleteElement),
        (any::<i32>(), any::<i32>())
            .prop_map(|(first, last)| Operation::DeleteElementRange { first, last }),
        (any::<i32>(), any::<i32>())
            .prop_map(|(first, second)| Operation::DeleteElementsBetweenLabels { first, second }),
        any::<i32>().prop_map(|id| Operation::CopyAllElementsFromStructure { id }),
        any::<i32>().prop_map(|id| Operation::EmptyStructure { id }),
        vec(any::<u8>(), 0..64).prop_map(|data| Operation::ApplicationData { data }),
        any::<i32>().prop_map(|id| Operation::DeleteStructure { id }),
        (any::<i32>(), select(common::REFERENCE_FLAGS))
            .prop_map(|(id, references)| Operation::DeleteStructureNetwork { id, references }),
        Just(Operation::DeleteAllStructures),
        (any::<i32>(), any::<i32>()).prop_map(|(original, result)| {
            Operation::ChangeStructureIdentifier { original, result }
        }),
        (any::<i32>(), any::<i32>()).prop_map(|(original, result)| {
            Operation::ChangeStructureReferences { original, result }
        }),
        (any::<i32>(), any::<i32>()).prop_map(|(original, result)| {
            Operation::ChangeStructureIdentifierAndReferences { original, result }
        }),
    ]
    .boxed()
}

/// Structure inquiries and searches.
fn structure_inquiry_operation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> BoxedStrategy<Operation> {
    prop_oneof![
        Just(Operation::InquireStructureIdentifiers),
        Just(Operation::InquireOpenStructure),
        Just(Operation::InquireEditMode),
        Just(Operation::InquireCurrentElementTypeAndSize),
        Just(Operation::InquireCurrentElementContent),
        (any::<i32>(), any::<i32>()).prop_map(|(structure, element)| {
            Operation::InquireElementTypeAndSize { structure, element }
        }),
        (any::<i32>(), any::<i32>()).prop_map(|(structure, element)| {
            Operation::InquireElementContent { structure, element }
        }),
        (any::<i32>(), select(common::PATH_ORDERS), any::<i32>()).prop_map(
            |(structure, order, depth)| {
                Operation::InquirePathsToAncestors {
                    structure,
                    order,
                    depth,
                }
            }
        ),
        (any::<i32>(), select(common::PATH_ORDERS), any::<i32>()).prop_map(
            |(structure, order, depth)| {
                Operation::InquirePathsToDescendants {
                    structure,
                    order,
                    depth,
                }
            }
        ),
        (
            any::<i32>(),
            any::<i32>(),
            select(common::SEARCH_DIRECTIONS),
            element_kinds(),
            element_kinds()
        )
            .prop_map(|(structure, start, direction, include, exclude)| {
                Operation::ElementSearch {
                    structure,
                    start,
                    direction,
                    include,
                    exclude,
                }
            }),
        (
            [f.clone(), f.clone(), f.clone()],
            f,
            path(),
            select(common::CLIP_INDICATORS),
            any::<i32>(),
            name_filter(),
            name_filter()
        )
            .prop_map(
                |(reference, distance, start_path, clipping, ceiling, normal, inverted)| {
                    Operation::IncrementalSpatialSearch3 {
                        reference,
                        distance,
                        start_path,
                        clipping,
                        ceiling,
                        normal,
                        inverted,
                    }
                }
            ),
    ]
    .boxed()
}

/// Archive files (ISO 9592 4.4.6).
fn archive_operation() -> BoxedStrategy<Operation> {
    prop_oneof![
        (any::<i32>(), ".{0,30}").prop_map(|(id, path)| Operation::OpenArchiveFile { id, path }),
        any::<i32>().prop_map(|id| Operation::CloseArchiveFile { id }),
        (any::<i32>(), ids())
            .prop_map(|(archive, ids)| Operation::ArchiveStructures { archive, ids }),
        (any::<i32>(), ids())
            .prop_map(|(archive, ids)| Operation::ArchiveStructureNetworks { archive, ids }),
        any::<i32>().prop_map(|archive| Operation::ArchiveAllStructures { archive }),
        (any::<i32>(), ids())
            .prop_map(|(archive, ids)| Operation::RetrieveStructures { archive, ids }),
        (any::<i32>(), ids())
            .prop_map(|(archive, ids)| Operation::RetrieveStructureNetworks { archive, ids }),
        any::<i32>().prop_map(|archive| Operation::RetrieveAllStructures { archive }),
        (
            any::<i32>(),
            any::<i32>(),
            select(common::PATH_ORDERS),
            any::<i32>()
        )
            .prop_map(|(archive, structure, order, depth)| {
                Operation::RetrievePathsToAncestors {
                    archive,
                    structure,
                    order,
                    depth,
                }
            }),
        (
            any::<i32>(),
            any::<i32>(),
            select(common::PATH_ORDERS),
            any::<i32>()
        )
            .prop_map(|(archive, structure, order, depth)| {
                Operation::RetrievePathsToDescendants {
                    archive,
                    structure,
                    order,
                    depth,
                }
            }),
        any::<i32>().prop_map(|archive| Operation::RetrieveStructureIdentifiers { archive }),
        (any::<i32>(), ids())
            .prop_map(|(archive, ids)| Operation::DeleteStructuresFromArchive { archive, ids }),
        (any::<i32>(), ids()).prop_map(|(archive, ids)| {
            Operation::DeleteStructureNetworksFromArchive { archive, ids }
        }),
        any::<i32>().prop_map(|archive| Operation::DeleteAllStructuresFromArchive { archive }),
        (
            select(common::CONFLICT_RESOLUTIONS),
            select(common::CONFLICT_RESOLUTIONS)
        )
            .prop_map(|(archival, retrieval)| {
                Operation::SetConflictResolution {
                    archival,
                    retrieval,
                }
            }),
        Just(Operation::InquireConflictResolution),
    ]
    .boxed()
}

/// Attribute elements: individual values, bundle indices, names,
/// identifiers, global transformation and modelling clipping.
fn attribute_operation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> BoxedStrategy<Operation> {
    prop_oneof![
        any::<i32>().prop_map(|linetype| Operation::SetLinetype { linetype }),
        general_colour(f.clone()).prop_map(|colour| Operation::SetPolylineColour { colour }),
        general_colour(f.clone()).prop_map(|colour| Operation::SetPolymarkerColour { colour }),
        any::<i32>().prop_map(|font| Operation::SetTextFont { font }),
        select(common::TEXT_PRECISIONS)
            .prop_map(|precision| Operation::SetTextPrecision { precision }),
        f.clone()
            .prop_map(|factor| Operation::SetCharacterExpansionFactor { factor }),
        f.clone()
            .prop_map(|spacing| Operation::SetCharacterSpacing { spacing }),
        any::<i32>().prop_map(|index| Operation::SetTextColourIndex { index }),
        general_colour(f.clone()).prop_map(|colour| Operation::SetTextColour { colour }),
        f.clone()
            .prop_map(|height| Operation::SetCharacterHeight { height }),
        [f.clone(), f.clone()].prop_map(|up| Operation::SetCharacterUpVector { up }),
        select(common::TEXT_PATHS).prop_map(|path| Operation::SetTextPath { path }),
        (
            select(common::HORIZONTAL_ALIGNMENTS),
            select(common::VERTICAL_ALIGNMENTS)
        )
            .prop_map(|(horizontal, vertical)| Operation::SetTextAlignment {
                horizontal,
                vertical
            }),
        any::<i32>().prop_map(|index| Operation::SetInteriorStyleIndex { index }),
        general_colour(f.clone()).prop_map(|colour| Operation::SetInteriorColour { colour }),
        select(common::EDGE_FLAGS).prop_map(|flag| Operation::SetEdgeFlag { flag }),
        any::<i32>().prop_map(|edgetype| Operation::SetEdgetype { edgetype }),
        f.clone()
            .prop_map(|scale| Operation::SetEdgewidthScaleFactor { scale }),
        any::<i32>().prop_map(|index| Operation::SetEdgeColourIndex { index }),
        general_colour(f.clone()).prop_map(|colour| Operation::SetEdgeColour { colour }),
        (select(common::ASPECTS), select(common::ASPECT_SOURCES))
            .prop_map(|(attribute, source)| Operation::SetIndividualAsf { attribute, source }),
        any::<i32>().prop_map(|index| Operation::SetPolylineIndex { index }),
        any::<i32>().prop_map(|index| Operation::SetPolymarkerIndex { index }),
        any::<i32>().prop_map(|index| Operation::SetTextIndex { index }),
        any::<i32>().prop_map(|index| Operation::SetInteriorIndex { index }),
        any::<i32>().prop_map(|index| Operation::SetEdgeIndex { index }),
        vec(any::<u32>(), 0..8).prop_map(|names| Operation::AddNamesToSet { names }),
        vec(any::<u32>(), 0..8).prop_map(|names| Operation::RemoveNamesFromSet { names }),
        any::<i32>().prop_map(|index| Operation::SetViewIndex { index }),
        any::<i32>().prop_map(|id| Operation::SetHlhsrIdentifier { id }),
        any::<i32>().prop_map(|id| Operation::SetPickIdentifier { id }),
        matrix(f.clone()).prop_map(|matrix| Operation::SetGlobalTransformation3 { matrix }),
        (
            select(common::CLIP_OPERATORS),
            vec(
                ([f.clone(), f.clone(), f.clone()], [f.clone(), f.clone(), f])
                    .prop_map(|(point, normal)| HalfSpace3 { point, normal }),
                0..4
            )
        )
            .prop_map(
                |(operator, half_spaces)| Operation::SetModellingClippingVolume3 {
                    operator,
                    half_spaces
                }
            ),
        select(common::CLIP_INDICATORS)
            .prop_map(|indicator| Operation::SetModellingClippingIndicator { indicator }),
        Just(Operation::RestoreModellingClippingVolume),
    ]
    .boxed()
}

/// Workstation tables, filters, update state and workstation inquiries.
fn workstation_operation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> BoxedStrategy<Operation> {
    prop_oneof![
        any::<i32>().prop_map(|workstation| Operation::UnpostAllStructures { workstation }),
        (any::<i32>(), any::<i32>(), representation(f.clone())).prop_map(
            |(workstation, index, representation)| Operation::SetRepresentation {
                workstation,
                index,
                representation
            }
        ),
        (any::<i32>(), any::<i32>(), view_representation(f.clone())).prop_map(
            |(workstation, index, representation)| Operation::SetViewRepresentation3 {
                workstation,
                index,
                representation
            }
        ),
        (
            any::<i32>(),
            any::<i32>(),
            any::<i32>(),
            select(common::RELATIVE_PRIORITIES)
        )
            .prop_map(|(workstation, index, reference, priority)| {
                Operation::SetViewTransformationInputPriority {
                    workstation,
                    index,
                    reference,
                    priority,
                }
            }),
        (any::<i32>(), limits3(f.clone())).prop_map(|(workstation, window)| {
            Operation::SetWorkstationWindow3 {
                workstation,
                window,
            }
        }),
        (any::<i32>(), limits3(f)).prop_map(|(workstation, viewport)| {
            Operation::SetWorkstationViewport3 {
                workstation,
                viewport,
            }
        }),
        (any::<i32>(), select(common::FILTER_KINDS), name_filter()).prop_map(
            |(workstation, kind, filter)| {
                Operation::SetFilter {
                    workstation,
                    kind,
                    filter,
                }
            }
        ),
        (
            any::<i32>(),
            select(common::DEFERRAL_MODES),
            select(common::MODIFICATION_MODES)
        )
            .prop_map(|(workstation, deferral, modification)| {
                Operation::SetDisplayUpdateState {
                    workstation,
                    deferral,
                    modification,
                }
            }),
        Just(Operation::InquireSetOfOpenWorkstations),
        any::<i32>().prop_map(|workstation| Operation::InquireDisplayUpdateState { workstation }),
        any::<i32>()
            .prop_map(|workstation| Operation::InquireWorkstationTransformation3 { workstation }),
        (any::<i32>(), any::<i32>()).prop_map(|(workstation, index)| {
            Operation::InquireViewRepresentation { workstation, index }
        }),
        (
            any::<i32>(),
            select(common::TABLE_KINDS),
            any::<i32>(),
            select(common::RETURNED_VALUES)
        )
            .prop_map(|(workstation, table, index, returned)| {
                Operation::InquireRepresentation {
                    workstation,
                    table,
                    index,
                    returned,
                }
            }),
        (any::<i32>(), select(common::TABLE_KINDS)).prop_map(|(workstation, table)| {
            Operation::InquireDefinedIndices { workstation, table }
        }),
        (any::<i32>(), select(common::FILTER_KINDS))
            .prop_map(|(workstation, kind)| Operation::InquireFilter { workstation, kind }),
        any::<i32>().prop_map(|workstation| Operation::InquireTraversalTrace { workstation }),
    ]
    .boxed()
}

/// Fill area sets, cell arrays and pattern attributes.
fn area_operation(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Operation> {
    let point = || [f.clone(), f.clone(), f.clone()];
    prop_oneof![
        vec(points(f.clone()), 0..4).prop_map(|sets| Operation::FillAreaSet3 { sets }),
        (
            [point(), point(), point()],
            any::<u32>(),
            any::<u32>(),
            ids()
        )
            .prop_map(|(corners, columns, rows, colours)| Operation::CellArray3 {
                corners,
                columns,
                rows,
                colours,
            }),
        (f.clone(), f.clone())
            .prop_map(|(width, height)| Operation::SetPatternSize { width, height }),
        (point(), [point(), point()]).prop_map(|(point, vectors)| {
            Operation::SetPatternReferencePointAndVectors { point, vectors }
        }),
        (point(), [point(), point()], ".*").prop_map(|(origin, vectors, text)| {
            Operation::Text3 {
                origin,
                vectors,
                text,
            }
        }),
        ([f.clone(), f.clone()], ".*").prop_map(|(origin, text)| Operation::Text { origin, text }),
        (point(), point(), ".*").prop_map(|(reference, offset, text)| {
            Operation::AnnotationTextRelative3 {
                reference,
                offset,
                text,
            }
        }),
        f.clone()
            .prop_map(|height| Operation::SetAnnotationTextCharacterHeight { height }),
        [f.clone(), f.clone()].prop_map(|up| Operation::SetAnnotationTextCharacterUpVector { up }),
        select(common::TEXT_PATHS).prop_map(|path| Operation::SetAnnotationTextPath { path }),
        (
            select(common::HORIZONTAL_ALIGNMENTS),
            select(common::VERTICAL_ALIGNMENTS)
        )
            .prop_map(|(horizontal, vertical)| {
                Operation::SetAnnotationTextAlignment {
                    horizontal,
                    vertical,
                }
            }),
        any::<i32>().prop_map(|style| Operation::SetAnnotationStyle { style }),
        (
            any::<i32>(),
            select(
                &[
                    phigs_protocol::HlhsrMode::None,
                    phigs_protocol::HlhsrMode::ZBuffer
                ][..]
            )
        )
            .prop_map(|(workstation, mode)| Operation::SetHlhsrMode { workstation, mode }),
    ]
    .boxed()
}

fn pick_path() -> impl Strategy<Value = Vec<PickStep>> {
    vec(
        (any::<i32>(), any::<i32>(), any::<i32>()).prop_map(|(structure, pick_id, element)| {
            PickStep {
                structure,
                pick_id,
                element,
            }
        }),
        0..6,
    )
}

/// Pick input.
fn pick_operation(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Operation> {
    prop_oneof![
        (
            any::<(i32, i32)>(),
            select(common::PICK_STATUSES),
            pick_path(),
            limits3(f.clone()),
            select(common::PATH_ORDERS)
        )
            .prop_map(
                |((workstation, device), status, path, echo_volume, order)| {
                    Operation::InitializePick3 {
                        workstation,
                        device,
                        status,
                        path,
                        echo_volume,
                        order,
                    }
                }
            ),
        (
            any::<(i32, i32)>(),
            select(common::OPERATING_MODES),
            select(common::ECHO_SWITCHES)
        )
            .prop_map(
                |((workstation, device), mode, echo)| Operation::SetPickMode {
                    workstation,
                    device,
                    mode,
                    echo,
                }
            ),
        (any::<(i32, i32)>(), name_filter()).prop_map(|((workstation, device), filter)| {
            Operation::SetPickFilter {
                workstation,
                device,
                filter,
            }
        }),
        (
            any::<(i32, i32)>(),
            [f.clone(), f.clone()],
            f.clone(),
            any::<i32>()
        )
            .prop_map(|((workstation, device), point, aperture, depth)| {
                Operation::RequestPick3 {
                    workstation,
                    device,
                    point,
                    aperture,
                    depth,
                }
            }),
        (
            any::<(i32, i32)>(),
            [f.clone(), f.clone()],
            f.clone(),
            any::<i32>()
        )
            .prop_map(|((workstation, device), point, aperture, depth)| {
                Operation::SamplePick3 {
                    workstation,
                    device,
                    point,
                    aperture,
                    depth,
                }
            }),
        (any::<(i32, i32)>(), [f.clone(), f.clone()], f).prop_map(
            |((workstation, device), point, aperture)| Operation::PickInput {
                workstation,
                device,
                point,
                aperture,
            }
        ),
        any::<(i32, i32)>().prop_map(|(workstation, device)| {
            Operation::InquirePickDeviceState {
                workstation,
                device,
            }
        }),
    ]
    .boxed()
}

/// Replies to pick requests and inquiries.
fn pick_reply(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Reply> {
    prop_oneof![
        (select(common::PICK_STATUSES), pick_path())
            .prop_map(|(status, path)| Reply::Pick { status, path }),
        (
            any::<(i32, i32)>(),
            select(common::OPERATING_MODES),
            select(common::ECHO_SWITCHES),
            name_filter(),
            select(common::PICK_STATUSES),
            pick_path(),
            limits3(f),
            select(common::PATH_ORDERS)
        )
            .prop_map(
                |((workstation, device), mode, echo, filter, status, path, echo_volume, order)| {
                    Reply::PickDeviceState {
                        workstation,
                        device,
                        mode,
                        echo,
                        filter,
                        status,
                        path,
                        echo_volume,
                        order,
                    }
                }
            ),
    ]
    .boxed()
}

fn rgb(f: impl Strategy<Value = f32> + Clone) -> impl Strategy<Value = [f32; 3]> {
    [f.clone(), f.clone(), f]
}

fn vertex_data(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = VertexData> {
    (
        points(f.clone()),
        proptest::option::of(points(f.clone())),
        proptest::option::of(points(f)),
    )
        .prop_map(|(positions, colours, normals)| VertexData {
            positions,
            colours,
            normals,
        })
}

fn facet_data(f: impl Strategy<Value = f32> + Clone + 'static) -> impl Strategy<Value = FacetData> {
    (
        proptest::option::of(points(f.clone())),
        proptest::option::of(points(f)),
    )
        .prop_map(|(colours, normals)| FacetData { colours, normals })
}

fn fill_area_set_data(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = FillAreaSetData> {
    (
        proptest::option::of(rgb(f.clone())),
        proptest::option::of(rgb(f.clone())),
        vec(vertex_data(f), 0..3),
    )
        .prop_map(|(facet_colour, facet_normal, boundaries)| FillAreaSetData {
            facet_colour,
            facet_normal,
            boundaries,
        })
}

fn reflectance_properties(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = ReflectanceProperties> {
    (
        [f.clone(), f.clone(), f.clone()],
        general_colour(f.clone()),
        [f.clone(), f],
    )
        .prop_map(
            |([ambient, diffuse, specular], specular_colour, [specular_exponent, transparency])| {
                ReflectanceProperties {
                    ambient,
                    diffuse,
                    specular,
                    specular_colour,
                    specular_exponent,
                    transparency,
                }
            },
        )
}

fn light_source(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = LightSource> {
    prop_oneof![
        rgb(f.clone()).prop_map(|colour| LightSource::Ambient { colour }),
        (rgb(f.clone()), rgb(f.clone()))
            .prop_map(|(colour, direction)| LightSource::Directional { colour, direction }),
        (rgb(f.clone()), rgb(f.clone()), [f.clone(), f.clone()]).prop_map(
            |(colour, position, attenuation)| LightSource::Positional {
                colour,
                position,
                attenuation,
            }
        ),
        (
            rgb(f.clone()),
            rgb(f.clone()),
            rgb(f.clone()),
            [f.clone(), f.clone(), f.clone(), f]
        )
            .prop_map(
                |(colour, position, direction, [concentration, a, b, spread_angle])| {
                    LightSource::Spot {
                        colour,
                        position,
                        direction,
                        concentration,
                        attenuation: [a, b],
                        spread_angle,
                    }
                }
            ),
    ]
}

fn depth_cue_representation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = DepthCueRepresentation> {
    (
        select(common::DEPTH_CUE_MODES),
        [f.clone(), f.clone(), f.clone(), f.clone()],
        general_colour(f),
    )
        .prop_map(|(mode, [b, fr, sb, sf], colour)| DepthCueRepresentation {
            mode,
            reference_planes: [b, fr],
            scaling: [sb, sf],
            colour,
        })
}

/// PHIGS PLUS output primitives: with data, and NURBS.
fn plus_primitive_operation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> BoxedStrategy<Operation> {
    let weights = || proptest::option::of(vec(f.clone(), 0..6));
    prop_oneof![
        vec(vertex_data(f.clone()), 0..3)
            .prop_map(|polylines| Operation::PolylineSet3Data { polylines }),
        (
            proptest::option::of(rgb(f.clone())),
            proptest::option::of(rgb(f.clone())),
            vertex_data(f.clone())
        )
            .prop_map(|(facet_colour, facet_normal, vertices)| {
                Operation::FillArea3Data {
                    facet_colour,
                    facet_normal,
                    vertices,
                }
            }),
        (
            proptest::option::of(rgb(f.clone())),
            proptest::option::of(rgb(f.clone())),
            vec(vertex_data(f.clone()), 0..3)
        )
            .prop_map(|(facet_colour, facet_normal, boundaries)| {
                Operation::FillAreaSet3Data {
                    facet_colour,
                    facet_normal,
                    boundaries,
                }
            }),
        vec(fill_area_set_data(f.clone()), 0..3)
            .prop_map(|sets| Operation::SetOfFillAreaSet3Data { sets }),
        (facet_data(f.clone()), vertex_data(f.clone()))
            .prop_map(|(facets, vertices)| Operation::TriangleStrip3Data { facets, vertices }),
        (
            any::<u32>(),
            any::<u32>(),
            facet_data(f.clone()),
            vertex_data(f.clone())
        )
            .prop_map(|(columns, rows, facets, vertices)| {
                Operation::QuadrilateralMesh3Data {
                    columns,
                    rows,
                    facets,
                    vertices,
                }
            }),
        (
            any::<u32>(),
            vec(f.clone(), 0..8),
            points(f.clone()),
            weights(),
            [f.clone(), f.clone()]
        )
            .prop_map(|(order, knots, control_points, weights, parameter_range)| {
                Operation::NonUniformBSplineCurve {
                    order,
                    knots,
                    control_points,
                    weights,
                    parameter_range,
                }
            }),
        (
            any::<(u32, u32, u32, u32)>(),
            vec(f.clone(), 0..8),
            vec(f.clone(), 0..8),
            points(f.clone()),
            weights()
        )
            .prop_map(
                |((u_order, v_order, columns, rows), u_knots, v_knots, control_points, weights)| {
                    Operation::NonUniformBSplineSurface {
                        u_order,
                        v_order,
                        u_knots,
                        v_knots,
                        columns,
                        rows,
                        control_points,
                        weights,
                    }
                }
            ),
    ]
    .boxed()
}

/// PHIGS PLUS attributes and workstation functions.
fn plus_attribute_operation(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> BoxedStrategy<Operation> {
    prop_oneof![
        (select(common::CURVE_APPROXIMATIONS), f.clone())
            .prop_map(|(kind, value)| Operation::SetCurveApproximationCriteria { kind, value }),
        (select(common::SURFACE_APPROXIMATIONS), f.clone(), f.clone())
            .prop_map(|(kind, u, v)| Operation::SetSurfaceApproximationCriteria { kind, u, v }),
        select(common::POLYLINE_SHADING_METHODS)
            .prop_map(|method| Operation::SetPolylineShadingMethod { method }),
        select(common::SHADING_METHODS)
            .prop_map(|method| Operation::SetInteriorShadingMethod { method }),
        select(common::SHADING_METHODS)
            .prop_map(|method| Operation::SetBackInteriorShadingMethod { method }),
        reflectance_properties(f.clone())
            .prop_map(|properties| Operation::SetReflectanceProperties { properties }),
        reflectance_properties(f.clone())
            .prop_map(|properties| Operation::SetBackReflectanceProperties { properties }),
        select(common::REFLECTANCE_EQUATIONS)
            .prop_map(|equation| Operation::SetInteriorReflectanceEquation { equation }),
        select(common::REFLECTANCE_EQUATIONS)
            .prop_map(|equation| Operation::SetBackInteriorReflectanceEquation { equation }),
        interior_style().prop_map(|style| Operation::SetBackInteriorStyle { style }),
        general_colour(f.clone()).prop_map(|colour| Operation::SetBackInteriorColour { colour }),
        (ids(), ids()).prop_map(|(activate, deactivate)| Operation::SetLightSourceState {
            activate,
            deactivate
        }),
        select(common::CULLING_MODES).prop_map(|mode| Operation::SetFaceCullingMode { mode }),
        select(common::DISTINGUISHING_MODES)
            .prop_map(|mode| Operation::SetFaceDistinguishingMode { mode }),
        any::<i32>().prop_map(|index| Operation::SetDepthCueIndex { index }),
        (any::<(i32, i32)>(), light_source(f.clone())).prop_map(|((workstation, index), light)| {
            Operation::SetLightSourceRepresentation {
                workstation,
                index,
                light,
            }
        }),
        (any::<(i32, i32)>(), depth_cue_representation(f)).prop_map(
            |((workstation, index), representation)| Operation::SetDepthCueRepresentation {
                workstation,
                index,
                representation,
            }
        ),
        any::<(i32, i32)>().prop_map(|(workstation, index)| {
            Operation::InquireLightSourceRepresentation { workstation, index }
        }),
        any::<(i32, i32)>().prop_map(|(workstation, index)| {
            Operation::InquireDepthCueRepresentation { workstation, index }
        }),
    ]
    .boxed()
}

/// Replies to the PHIGS PLUS inquiries.
fn plus_reply(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Reply> {
    prop_oneof![
        light_source(f.clone()).prop_map(|light| Reply::LightSourceRepresentation { light }),
        depth_cue_representation(f)
            .prop_map(|representation| Reply::DepthCueRepresentation { representation }),
    ]
    .boxed()
}

fn batch(f: impl Strategy<Value = f32> + Clone + 'static) -> impl Strategy<Value = Batch> {
    (any::<u64>(), vec(operation(f), 0..30)).prop_map(|(first_seq, ops)| Batch { first_seq, ops })
}

fn workstation_type() -> impl Strategy<Value = WorkstationType> {
    prop_oneof![
        (any::<u32>(), any::<u32>())
            .prop_map(|(width, height)| WorkstationType::Offscreen { width, height }),
        (any::<u32>(), any::<u32>(), ".{0,40}").prop_map(|(width, height, title)| {
            WorkstationType::Window {
                width,
                height,
                title,
            }
        }),
    ]
}

fn phigs_error() -> impl Strategy<Value = PhigsError> {
    (any::<i32>(), "[a-z_0-9]{0,30}", ".{0,40}").prop_map(|(code, function, message)| PhigsError {
        code: ErrorCode(code),
        function,
        message,
    })
}

fn reply(f: impl Strategy<Value = f32> + Clone + 'static) -> impl Strategy<Value = Reply> {
    prop_oneof![
        first_reply(f.clone()),
        structure_reply(f.clone()),
        workstation_reply(f.clone()),
        pick_reply(f.clone()),
        plus_reply(f.clone()),
        node_reply(),
        node_state_reply(f.clone()),
        session_reply(f),
    ]
}

/// The replies of protocol version 1's first release.
fn first_reply(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Reply> {
    prop_oneof![
        Just(Reply::Synced),
        (
            any::<i32>(),
            prop_oneof![
                Just(StructureStatus::NonExistent),
                Just(StructureStatus::Empty),
                Just(StructureStatus::NotEmpty)
            ]
        )
            .prop_map(|(id, status)| Reply::StructureStatus { id, status }),
        any::<u32>().prop_map(|position| Reply::ElementPointer { position }),
        (
            any::<i32>(),
            vec(
                (any::<i32>(), f).prop_map(|(structure, priority)| PostedStructure {
                    structure,
                    priority
                }),
                0..10
            )
        )
            .prop_map(|(workstation, posted)| Reply::PostedStructures {
                workstation,
                posted
            }),
        (
            any::<i32>(),
            any::<u32>(),
            any::<u32>(),
            image_format(),
            vec(any::<u8>(), 0..200)
        )
            .prop_map(|(workstation, width, height, format, data)| {
                Reply::Image(Image {
                    workstation,
                    width,
                    height,
                    format,
                    data,
                })
            }),
    ]
    .boxed()
}

/// Replies to structure and archive inquiries.
fn structure_reply(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Reply> {
    prop_oneof![
        ids().prop_map(|ids| Reply::StructureIdentifiers { ids }),
        proptest::option::of(any::<i32>()).prop_map(|id| Reply::OpenStructure { id }),
        select(common::EDIT_MODES).prop_map(|mode| Reply::EditMode { mode }),
        (select(common::ELEMENT_KINDS), any::<u32>())
            .prop_map(|(kind, size)| Reply::ElementTypeAndSize { kind, size }),
        proptest::option::of(operation(f)).prop_map(|element| Reply::ElementContent { element }),
        vec(path(), 0..4).prop_map(|paths| Reply::Paths { paths }),
        proptest::option::of(any::<i32>()).prop_map(|found| Reply::ElementSearch { found }),
        path().prop_map(|path| Reply::SpatialSearch { path }),
        (
            select(common::CONFLICT_RESOLUTIONS),
            select(common::CONFLICT_RESOLUTIONS)
        )
            .prop_map(|(archival, retrieval)| {
                Reply::ConflictResolution {
                    archival,
                    retrieval,
                }
            }),
    ]
    .boxed()
}

/// Replies to workstation inquiries.
fn workstation_reply(f: impl Strategy<Value = f32> + Clone + 'static) -> BoxedStrategy<Reply> {
    prop_oneof![
        ids().prop_map(|ids| Reply::WorkstationIdentifiers { ids }),
        (
            any::<i32>(),
            select(common::DEFERRAL_MODES),
            select(common::MODIFICATION_MODES),
            any::<bool>(),
            select(common::VISUAL_STATES)
        )
            .prop_map(
                |(workstation, deferral, modification, surface_empty, visual_state)| {
                    Reply::DisplayUpdateState {
                        workstation,
                        deferral,
                        modification,
                        surface_empty,
                        visual_state,
                    }
                }
            ),
        (
            any::<i32>(),
            any::<bool>(),
            limits3(f.clone()),
            limits3(f.clone()),
            limits3(f.clone()),
            limits3(f.clone())
        )
            .prop_map(
                |(
                    workstation,
                    update_pending,
                    requested_window,
                    current_window,
                    requested_viewport,
                    current_viewport,
                )| Reply::WorkstationTransformation {
                    workstation,
                    update_pending,
                    requested_window,
                    current_window,
                    requested_viewport,
                    current_viewport,
                }
            ),
        (
            any::<i32>(),
            any::<i32>(),
            any::<bool>(),
            view_representation(f.clone()),
            view_representation(f.clone())
        )
            .prop_map(|(workstation, index, update_pending, current, requested)| {
                Reply::ViewRepresentation {
                    workstation,
                    index,
                    update_pending,
                    current,
                    requested,
                }
            }),
        (any::<i32>(), any::<i32>(), representation(f)).prop_map(
            |(workstation, index, representation)| Reply::Representation {
                workstation,
                index,
                representation
            }
        ),
        (any::<i32>(), select(common::TABLE_KINDS), ids()).prop_map(
            |(workstation, table, indices)| {
                Reply::DefinedIndices {
                    workstation,
                    table,
                    indices,
                }
            }
        ),
        (any::<i32>(), select(common::FILTER_KINDS), name_filter()).prop_map(
            |(workstation, kind, filter)| {
                Reply::Filter {
                    workstation,
                    kind,
                    filter,
                }
            }
        ),
        (any::<i32>(), ".{0,60}")
            .prop_map(|(workstation, text)| Reply::Trace { workstation, text }),
    ]
    .boxed()
}

fn server_message(
    f: impl Strategy<Value = f32> + Clone + 'static,
) -> impl Strategy<Value = ServerMessage> {
    prop_oneof![
        (any::<u64>(), reply(f)).prop_map(|(seq, reply)| ServerMessage::Reply { seq, reply }),
        (any::<u64>(), phigs_error()).prop_map(|(seq, error)| ServerMessage::Error { seq, error }),
        phigs_error().prop_map(|error| ServerMessage::FrameRejected { error }),
        phigs_error().prop_map(|error| ServerMessage::Event(Event::Closing { error })),
        (
            any::<(i32, i32)>(),
            select(common::PICK_STATUSES),
            pick_path()
        )
            .prop_map(
                |((workstation, device), status, path)| ServerMessage::Event(Event::Pick {
                    workstation,
                    device,
                    status,
                    path,
                })
            ),
        (any::<i32>(), any::<u32>(), any::<u32>()).prop_map(|(workstation, width, height)| {
            ServerMessage::Event(Event::WorkstationResized {
                workstation,
                width,
                height,
            })
        }),
        any::<i32>()
            .prop_map(|workstation| ServerMessage::Event(Event::WorkstationClosed { workstation })),
        (proptest::option::of(any::<u64>()), vec(any::<i32>(), 0..8))
            .prop_map(|(by, nodes)| ServerMessage::Event(Event::NodesChanged { by, nodes })),
        session_event().prop_map(ServerMessage::Event),
    ]
}

fn limits() -> impl Strategy<Value = Limits> {
    (
        any::<u32>(),
        any::<u32>(),
        any::<u32>(),
        any::<u32>(),
        any::<u32>(),
        any::<u64>(),
        any::<u32>(),
        any::<u32>(),
        any::<u64>(),
        any::<u32>(),
    )
        .prop_map(|(a, b, c, d, e, f, g, h, i, j)| Limits {
            max_frame_bytes: a,
            max_structures: b,
            max_elements_per_structure: c,
            max_points_per_primitive: d,
            max_workstations: e,
            max_workstation_pixels: f,
            max_execute_depth: g,
            max_nodes: h,
            max_pending_bytes: i,
            max_sessions: j,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn operation_round_trips(op in operation(finite())) {
        let bytes = codec::encode(&op).unwrap();
        let back: Operation = codec::decode(&bytes).unwrap();
        prop_assert_eq!(back, op);
    }

    /// Any float bits, NaN included, come back bit for bit: decoding and
    /// re-encoding gives the same bytes.
    #[test]
    fn operation_round_trips_bitwise(op in operation(any_bits())) {
        let bytes = codec::encode(&op).unwrap();
        let back: Operation = codec::decode(&bytes).unwrap();
        prop_assert_eq!(back.name(), op.name());
        prop_assert_eq!(codec::encode(&back).unwrap(), bytes);
    }

    #[test]
    fn client_message_round_trips(batch in batch(finite()), atomic in any::<bool>()) {
        let message = if atomic {
            ClientMessage::AtomicBatch(batch)
        } else {
            ClientMessage::Batch(batch)
        };
        let bytes = codec::encode(&message).unwrap();
        let back: ClientMessage = codec::decode(&bytes).unwrap();
        prop_assert_eq!(back, message);
    }

    /// An atomic batch is the plain batch's bytes with variant index 1 in
    /// place of 0.
    #[test]
    fn an_atomic_batch_differs_from_a_batch_only_in_its_index(batch in batch(finite())) {
        let plain = codec::encode(&ClientMessage::Batch(batch.clone())).unwrap();
        let atomic = codec::encode(&ClientMessage::AtomicBatch(batch)).unwrap();
        prop_assert_eq!(&plain[..4], &0u32.to_le_bytes()[..]);
        prop_assert_eq!(&atomic[..4], &1u32.to_le_bytes()[..]);
        prop_assert_eq!(&plain[4..], &atomic[4..]);
    }

    #[test]
    fn batch_round_trips_bitwise(batch in batch(any_bits())) {
        let bytes = codec::encode(&batch).unwrap();
        let back: Batch = codec::decode(&bytes).unwrap();
        prop_assert_eq!(back.first_seq, batch.first_seq);
        prop_assert_eq!(back.ops.len(), batch.ops.len());
        prop_assert_eq!(codec::encode(&back).unwrap(), bytes);
    }

    #[test]
    fn server_message_round_trips(message in server_message(finite())) {
        let bytes = codec::encode(&message).unwrap();
        let back: ServerMessage = codec::decode(&bytes).unwrap();
        prop_assert_eq!(back, message);
    }

    #[test]
    fn server_message_round_trips_bitwise(message in server_message(any_bits())) {
        let bytes = codec::encode(&message).unwrap();
        let back: ServerMessage = codec::decode(&bytes).unwrap();
        prop_assert_eq!(codec::encode(&back).unwrap(), bytes);
    }

    #[test]
    fn handshake_round_trips(
        protocol_version in any::<u32>(),
        token in proptest::option::of(".{0,20}"),
        client_name in ".{0,20}",
        server_version in ".{0,10}",
        session_id in any::<u64>(),
        limits in limits(),
        refused in phigs_error(),
    ) {
        let hello = Hello { protocol_version, token, client_name };
        let back: Hello = codec::decode(&codec::encode(&hello).unwrap()).unwrap();
        prop_assert_eq!(back, hello);
        let welcome = HandshakeReply::Welcome(Welcome {
            server_version,
            protocol_version,
            session_id,
            limits,
        });
        let back: HandshakeReply = codec::decode(&codec::encode(&welcome).unwrap()).unwrap();
        prop_assert_eq!(back, welcome);
        let refused = HandshakeReply::Refused { error: refused };
        let back: HandshakeReply = codec::decode(&codec::encode(&refused).unwrap()).unwrap();
        prop_assert_eq!(back, refused);
    }

    #[test]
    fn operation_round_trips_through_json(op in operation(finite())) {
        let text = serde_json::to_string(&op).unwrap();
        let back: Operation = serde_json::from_str(&text).unwrap();
        prop_assert_eq!(back, op);
    }

    #[test]
    fn batch_round_trips_through_json(batch in batch(finite())) {
        let text = serde_json::to_string(&batch).unwrap();
        let back: Batch = serde_json::from_str(&text).unwrap();
        prop_assert_eq!(back, batch);
    }

    #[test]
    fn session_replies_and_events_round_trip_through_json(
        reply in session_reply(finite()),
        event in session_event(),
    ) {
        let text = serde_json::to_string(&reply).unwrap();
        let back: Reply = serde_json::from_str(&text).unwrap();
        prop_assert_eq!(back, reply);
        let text = serde_json::to_string(&event).unwrap();
        let back: Event = serde_json::from_str(&text).unwrap();
        prop_assert_eq!(back, event);
    }

    /// Decoding never panics, whatever the bytes.
    #[test]
    fn arbitrary_bytes_never_panic(bytes in vec(any::<u8>(), 0..300)) {
        let _ = codec::decode::<ClientMessage>(&bytes);
        let _ = codec::decode::<ServerMessage>(&bytes);
        let _ = codec::decode::<Hello>(&bytes);
        let _ = codec::decode::<HandshakeReply>(&bytes);
    }

    /// A valid batch with one byte changed or cut short decodes to an error
    /// or to some message, never a panic; cut short, it is always an error.
    #[test]
    fn damaged_batches_never_panic(
        batch in batch(finite()),
        at in any::<prop::sample::Index>(),
        byte in any::<u8>(),
    ) {
        let bytes = codec::encode(&ClientMessage::Batch(batch)).unwrap();
        let i = at.index(bytes.len());
        let mut changed = bytes.clone();
        changed[i] = byte;
        let _ = codec::decode::<ClientMessage>(&changed);
        prop_assert!(codec::decode::<ClientMessage>(&bytes[..i]).is_err());
    }
}
