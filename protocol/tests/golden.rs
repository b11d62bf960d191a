//! Exact wire bytes of representative messages.
//!
//! Every expected byte string below was worked out by hand from the layout
//! rules of `PROTOCOL.md` (u32 variant indices in declaration order, fields
//! in declaration order, fixed-width little-endian integers, `u64` lengths,
//! points as a 12-byte-per-point blob, matrices as 16 floats row by row).
//! They are deliberately *not* produced by the encoder: a reordered variant,
//! a reordered field or a changed integer width makes these tests fail.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

mod common;

use phigs_protocol::handshake::{HandshakeReply, Hello, Limits, Welcome, MAGIC};
use phigs_protocol::{
    codec, frame, Aspect, AspectSource, Batch, ClientMessage, ClipIndicator, ClipOperator,
    CompositionType, ConflictResolution, ControlFlag, DeferralMode, EdgeBundle, EdgeFlag, EditMode,
    ElementKind, ElementRef, ErrorCode, Event, FilterKind, GeneralColour, HalfSpace3,
    HorizontalAlignment, Image, ImageFormat, InteriorBundle, InteriorStyle, Limits3, Matrix4,
    ModificationMode, NameFilter, Operation, PathOrder, Pattern, PhigsError, Points3,
    PolylineBundle, PolymarkerBundle, PostedStructure, ReferenceFlag, RegenerationFlag,
    RelativePriority, Reply, Representation, ReturnedValues, SearchDirection, ServerMessage,
    SessionInfo, StructureStatus, TableKind, TextBundle, TextPath, TextPrecision, Topic,
    VerticalAlignment, ViewRepresentation, VisualState, WorkstationChange, WorkstationType,
};
use phigs_protocol::{
    CameraLookat, CameraProjection, CameraSpec, DofKey, FreeKey, KeyframeTrack, NodeKindSpec,
    PostedNode, TcbSpec, Transform3, TransientSpec,
};
use phigs_protocol::{
    CullingMode, CurveApproximation, DepthCueMode, DepthCueRepresentation, DistinguishingMode,
    FacetData, FillAreaSetData, LightSource, PolylineShadingMethod, ReflectanceEquation,
    ReflectanceProperties, ShadingMethod, SurfaceApproximation, VertexData,
};
use phigs_protocol::{EchoSwitch, OperatingMode, PickStatus, PickStep};

/// Bytes from whitespace-separated hex (`"01 00 0a00"`).
fn hex(s: &str) -> Vec<u8> {
    let digits: String = s.split_whitespace().collect();
    assert!(digits.len() % 2 == 0, "odd number of hex digits in {s:?}");
    (0..digits.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&digits[i..i + 2], 16).unwrap())
        .collect()
}

/// Bytes from hex with annotations: on each line, the hex words up to the
/// first word that is not an even run of hex digits.
fn annotated_hex(s: &str) -> Vec<u8> {
    let words: Vec<&str> = s
        .lines()
        .flat_map(|line| {
            line.split_whitespace()
                .take_while(|w| w.len() % 2 == 0 && w.chars().all(|c| c.is_ascii_hexdigit()))
        })
        .collect();
    hex(&words.join(" "))
}

/// `u64` length of `s`, then its bytes, as a `String` is encoded.
fn string(s: &str) -> Vec<u8> {
    let mut out = (s.len() as u64).to_le_bytes().to_vec();
    out.extend_from_slice(s.as_bytes());
    out
}

fn to_hex(bytes: &[u8]) -> String {
    bytes
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

#[track_caller]
fn assert_bytes<T: serde::Serialize>(value: &T, expected: &[u8]) {
    let got = codec::encode(value).unwrap();
    assert_eq!(
        to_hex(&got),
        to_hex(expected),
        "wire bytes differ for {}",
        std::any::type_name::<T>()
    );
}

/// The variant index of every operation. The match has no wildcard, so a
/// new variant does not compile until it is given a golden entry here.
fn operation_index(op: &Operation) -> u32 {
    match op {
        Operation::OpenWorkstation { .. } => 0,
        Operation::CloseWorkstation { .. } => 1,
        Operation::OpenStructure { .. } => 2,
        Operation::CloseStructure => 3,
        Operation::Polyline3 { .. } => 4,
        Operation::Polymarker3 { .. } => 5,
        Operation::FillArea3 { .. } => 6,
        Operation::SetPolylineColourIndex { .. } => 7,
        Operation::SetLinewidthScaleFactor { .. } => 8,
        Operation::SetPolymarkerColourIndex { .. } => 9,
        Operation::SetMarkerType { .. } => 10,
        Operation::SetMarkerSizeScaleFactor { .. } => 11,
        Operation::SetInteriorColourIndex { .. } => 12,
        Operation::SetInteriorStyle { .. } => 13,
        Operation::SetColourRepresentation { .. } => 14,
        Operation::SetLocalTransformation3 { .. } => 15,
        Operation::ExecuteStructure { .. } => 16,
        Operation::PostStructure { .. } => 17,
        Operation::UnpostStructure { .. } => 18,
        Operation::UpdateWorkstation { .. } => 19,
        Operation::RedrawAllStructures { .. } => 20,
        Operation::Sync => 21,
        Operation::InquireStructureStatus { .. } => 22,
        Operation::InquireElementPointer => 23,
        Operation::InquirePostedStructures { .. } => 24,
        Operation::FetchImage { .. } => 25,
        Operation::SetEditMode { .. } => 26,
        Operation::SetElementPointer { .. } => 27,
        Operation::OffsetElementPointer { .. } => 28,
        Operation::SetElementPointerAtLabel { .. } => 29,
        Operation::Label { .. } => 30,
        Operation::DeleteElement => 31,
        Operation::DeleteElementRange { .. } => 32,
        Operation::DeleteElementsBetweenLabels { .. } => 33,
        Operation::CopyAllElementsFromStructure { .. } => 34,
        Operation::EmptyStructure { .. } => 35,
        Operation::ApplicationData { .. } => 36,
        Operation::DeleteStructure { .. } => 37,
        Operation::DeleteStructureNetwork { .. } => 38,
        Operation::DeleteAllStructures => 39,
        Operation::ChangeStructureIdentifier { .. } => 40,
        Operation::ChangeStructureReferences { .. } => 41,
        Operation::ChangeStructureIdentifierAndReferences { .. } => 42,
        Operation::InquireStructureIdentifiers => 43,
        Operation::InquireOpenStructure => 44,
        Operation::InquireEditMode => 45,
        Operation::InquireCurrentElementTypeAndSize => 46,
        Operation::InquireCurrentElementContent => 47,
        Operation::InquireElementTypeAndSize { .. } => 48,
        Operation::InquireElementContent { .. } => 49,
        Operation::InquirePathsToAncestors { .. } => 50,
        Operation::InquirePathsToDescendants { .. } => 51,
        Operation::ElementSearch { .. } => 52,
        Operation::IncrementalSpatialSearch3 { .. } => 53,
        Operation::OpenArchiveFile { .. } => 54,
        Operation::CloseArchiveFile { .. } => 55,
        Operation::ArchiveStructures { .. } => 56,
        Operation::ArchiveStructureNetworks { .. } => 57,
        Operation::ArchiveAllStructures { .. } => 58,
        Operation::RetrieveStructures { .. } => 59,
        Operation::RetrieveStructureNetworks { .. } => 60,
        Operation::RetrieveAllStructures { .. } => 61,
        Operation::RetrievePathsToAncestors { .. } => 62,
        Operation::RetrievePathsToDescendants { .. } => 63,
        Operation::RetrieveStructureIdentifiers { .. } => 64,
        Operation::DeleteStructuresFromArchive { .. } => 65,
        Operation::DeleteStructureNetworksFromArchive { .. } => 66,
        Operation::DeleteAllStructuresFromArchive { .. } => 67,
        Operation::SetConflictResolution { .. } => 68,
        Operation::InquireConflictResolution => 69,
        Operation::SetLinetype { .. } => 70,
        Operation::SetPolylineColour { .. } => 71,
        Operation::SetPolymarkerColour { .. } => 72,
        Operation::SetTextFont { .. } => 73,
        Operation::SetTextPrecision { .. } => 74,
        Operation::SetCharacterExpansionFactor { .. } => 75,
        Operation::SetCharacterSpacing { .. } => 76,
        Operation::SetTextColourIndex { .. } => 77,
        Operation::SetTextColour { .. } => 78,
        Operation::SetCharacterHeight { .. } => 79,
        Operation::SetCharacterUpVector { .. } => 80,
        Operation::SetTextPath { .. } => 81,
        Operation::SetTextAlignment { .. } => 82,
        Operation::SetInteriorStyleIndex { .. } => 83,
        Operation::SetInteriorColour { .. } => 84,
        Operation::SetEdgeFlag { .. } => 85,
        Operation::SetEdgetype { .. } => 86,
        Operation::SetEdgewidthScaleFactor { .. } => 87,
        Operation::SetEdgeColourIndex { .. } => 88,
        Operation::SetEdgeColour { .. } => 89,
        Operation::SetIndividualAsf { .. } => 90,
        Operation::SetPolylineIndex { .. } => 91,
        Operation::SetPolymarkerIndex { .. } => 92,
        Operation::SetTextIndex { .. } => 93,
        Operation::SetInteriorIndex { .. } => 94,
        Operation::SetEdgeIndex { .. } => 95,
        Operation::AddNamesToSet { .. } => 96,
        Operation::RemoveNamesFromSet { .. } => 97,
        Operation::SetViewIndex { .. } => 98,
        Operation::SetHlhsrIdentifier { .. } => 99,
        Operation::SetPickIdentifier { .. } => 100,
        Operation::SetGlobalTransformation3 { .. } => 101,
        Operation::SetModellingClippingVolume3 { .. } => 102,
        Operation::SetModellingClippingIndicator { .. } => 103,
        Operation::RestoreModellingClippingVolume => 104,
        Operation::UnpostAllStructures { .. } => 105,
        Operation::SetRepresentation { .. } => 106,
        Operation::SetViewRepresentation3 { .. } => 107,
        Operation::SetViewTransformationInputPriority { .. } => 108,
        Operation::SetWorkstationWindow3 { .. } => 109,
        Operation::SetWorkstationViewport3 { .. } => 110,
        Operation::SetFilter { .. } => 111,
        Operation::SetDisplayUpdateState { .. } => 112,
        Operation::InquireSetOfOpenWorkstations => 113,
        Operation::InquireDisplayUpdateState { .. } => 114,
        Operation::InquireWorkstationTransformation3 { .. } => 115,
        Operation::InquireViewRepresentation { .. } => 116,
        Operation::InquireRepresentation { .. } => 117,
        Operation::InquireDefinedIndices { .. } => 118,
        Operation::InquireFilter { .. } => 119,
        Operation::InquireTraversalTrace { .. } => 120,
        Operation::FillAreaSet3 { .. } => 121,
        Operation::CellArray3 { .. } => 122,
        Operation::SetPatternSize { .. } => 123,
        Operation::SetPatternReferencePointAndVectors { .. } => 124,
        Operation::InitializePick3 { .. } => 125,
        Operation::SetPickMode { .. } => 126,
        Operation::SetPickFilter { .. } => 127,
        Operation::RequestPick3 { .. } => 128,
        Operation::SamplePick3 { .. } => 129,
        Operation::PickInput { .. } => 130,
        Operation::InquirePickDeviceState { .. } => 131,
        Operation::Text3 { .. } => 132,
        Operation::Text { .. } => 133,
        Operation::AnnotationTextRelative3 { .. } => 134,
        Operation::SetAnnotationTextCharacterHeight { .. } => 135,
        Operation::SetAnnotationTextCharacterUpVector { .. } => 136,
        Operation::SetAnnotationTextPath { .. } => 137,
        Operation::SetAnnotationTextAlignment { .. } => 138,
        Operation::SetAnnotationStyle { .. } => 139,
        Operation::SetHlhsrMode { .. } => 140,
        Operation::PolylineSet3Data { .. } => 141,
        Operation::FillArea3Data { .. } => 142,
        Operation::FillAreaSet3Data { .. } => 143,
        Operation::SetOfFillAreaSet3Data { .. } => 144,
        Operation::TriangleStrip3Data { .. } => 145,
        Operation::QuadrilateralMesh3Data { .. } => 146,
        Operation::NonUniformBSplineCurve { .. } => 147,
        Operation::NonUniformBSplineSurface { .. } => 148,
        Operation::SetCurveApproximationCriteria { .. } => 149,
        Operation::SetSurfaceApproximationCriteria { .. } => 150,
        Operation::SetPolylineShadingMethod { .. } => 151,
        Operation::SetInteriorShadingMethod { .. } => 152,
        Operation::SetBackInteriorShadingMethod { .. } => 153,
        Operation::SetReflectanceProperties { .. } => 154,
        Operation::SetBackReflectanceProperties { .. } => 155,
        Operation::SetInteriorReflectanceEquation { .. } => 156,
        Operation::SetBackInteriorReflectanceEquation { .. } => 157,
        Operation::SetBackInteriorStyle { .. } => 158,
        Operation::SetBackInteriorColour { .. } => 159,
        Operation::SetLightSourceState { .. } => 160,
        Operation::SetFaceCullingMode { .. } => 161,
        Operation::SetFaceDistinguishingMode { .. } => 162,
        Operation::SetDepthCueIndex { .. } => 163,
        Operation::SetLightSourceRepresentation { .. } => 164,
        Operation::SetDepthCueRepresentation { .. } => 165,
        Operation::InquireLightSourceRepresentation { .. } => 166,
        Operation::InquireDepthCueRepresentation { .. } => 167,
        Operation::NodeCreate { .. } => 168,
        Operation::NodeDelete { .. } => 169,
        Operation::NodeRename { .. } => 170,
        Operation::NodeSetDof { .. } => 171,
        Operation::NodeSetDofs { .. } => 172,
        Operation::NodeSetFree { .. } => 173,
        Operation::NodeTransientSet { .. } => 174,
        Operation::NodeTransientValidate { .. } => 175,
        Operation::NodeTransientDiscard { .. } => 176,
        Operation::NodeDock { .. } => 177,
        Operation::NodeUndock { .. } => 178,
        Operation::NodeTransfer { .. } => 179,
        Operation::NodeRelativeTransform { .. } => 180,
        Operation::InquireNodeGlobalTransform { .. } => 181,
        Operation::NodeSolveIk { .. } => 182,
        Operation::InquireNode { .. } => 183,
        Operation::NodeShare { .. } => 184,
        Operation::NodeTransientSetFree { .. } => 185,
        Operation::NodeSetCamera { .. } => 186,
        Operation::NodeEndStep => 187,
        Operation::InquireNodeState { .. } => 188,
        Operation::InquireNodeDerivatives { .. } => 189,
        Operation::NodeKeyframesSet { .. } => 190,
        Operation::NodePlay { .. } => 191,
        Operation::NodeSeek { .. } => 192,
        Operation::InquireNodeAnimation => 193,
        Operation::SubscribeNodeEvents { .. } => 194,
        Operation::PostNode { .. } => 195,
        Operation::UnpostNode { .. } => 196,
        Operation::InquirePostedNodes { .. } => 197,
        Operation::SetNodeTransientDisplay { .. } => 198,
        Operation::SetViewCamera { .. } => 199,
        Operation::Subscribe { .. } => 200,
        Operation::Unsubscribe { .. } => 201,
        Operation::InquireServerState => 202,
        Operation::InquireSessions => 203,
        Operation::AdminSnapshot => 204,
    }
}

/// `Limits3::UNIT`: x, y and z from 0 to 1.
const UNIT_LIMITS_HEX: &str = "00000000 0000803f 00000000 0000803f 00000000 0000803f";

const IDENTITY_HEX: &str = "0000803f 00000000 00000000 00000000
                            00000000 0000803f 00000000 00000000
                            00000000 00000000 0000803f 00000000
                            00000000 00000000 00000000 0000803f";

/// `Transform3::IDENTITY`: 16 `f64`s row by row (1.0 is `3ff0...`).
const IDENTITY64_HEX: &str = "000000000000f03f 0000000000000000 0000000000000000 0000000000000000
                              0000000000000000 000000000000f03f 0000000000000000 0000000000000000
                              0000000000000000 0000000000000000 000000000000f03f 0000000000000000
                              0000000000000000 0000000000000000 0000000000000000 000000000000f03f";

/// `Transform3::translation(1.0, 0.0, 0.0)`: the identity with 1.0 ending
/// the first row.
const TRANSLATION_X64_HEX: &str = "000000000000f03f 0000000000000000 0000000000000000 000000000000f03f
                                   0000000000000000 000000000000f03f 0000000000000000 0000000000000000
                                   0000000000000000 0000000000000000 000000000000f03f 0000000000000000
                                   0000000000000000 0000000000000000 0000000000000000 000000000000f03f";

/// One example of every operation with its hand-derived encoding.
fn every_operation() -> Vec<(Operation, Vec<u8>)> {
    vec![
        (
            Operation::OpenWorkstation {
                id: 1,
                kind: WorkstationType::Offscreen {
                    width: 640,
                    height: 480,
                },
            },
            // index 0, id 1, WorkstationType 0 (offscreen), 640 = 0x280, 480 = 0x1e0
            hex("00000000 01000000 00000000 80020000 e0010000"),
        ),
        (
            Operation::CloseWorkstation { id: 1 },
            hex("01000000 01000000"),
        ),
        (Operation::OpenStructure { id: 2 }, hex("02000000 02000000")),
        (Operation::CloseStructure, hex("03000000")),
        (
            Operation::Polyline3 {
                points: Points3(vec![[1.0, 2.0, 3.0]]),
            },
            // blob of 12 bytes; 1.0 = 0x3f800000, 2.0 = 0x40000000, 3.0 = 0x40400000
            hex("04000000 0c00000000000000 0000803f 00000040 00004040"),
        ),
        (
            Operation::Polymarker3 {
                points: Points3(vec![]),
            },
            hex("05000000 0000000000000000"),
        ),
        (
            Operation::FillArea3 {
                points: Points3(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
            },
            hex("06000000 2400000000000000
                 00000000 00000000 00000000
                 0000803f 00000000 00000000
                 00000000 0000803f 00000000"),
        ),
        (
            Operation::SetPolylineColourIndex { index: -1 },
            hex("07000000 ffffffff"),
        ),
        (
            Operation::SetLinewidthScaleFactor { scale: 2.0 },
            hex("08000000 00000040"),
        ),
        (
            Operation::SetPolymarkerColourIndex { index: 5 },
            hex("09000000 05000000"),
        ),
        (
            Operation::SetMarkerType { marker_type: 3 },
            hex("0a000000 03000000"),
        ),
        (
            // 1.5 = 0x3fc00000
            Operation::SetMarkerSizeScaleFactor { scale: 1.5 },
            hex("0b000000 0000c03f"),
        ),
        (
            Operation::SetInteriorColourIndex { index: 258 },
            hex("0c000000 02010000"),
        ),
        (
            Operation::SetInteriorStyle {
                style: InteriorStyle::Empty,
            },
            hex("0d000000 04000000"),
        ),
        (
            Operation::SetColourRepresentation {
                workstation: 1,
                index: 2,
                colour: [1.0, 0.5, 0.25],
            },
            // colour is a fixed array: three floats, no length; 0.25 = 0x3e800000
            hex("0e000000 01000000 02000000 0000803f 0000003f 0000803e"),
        ),
        (
            Operation::SetLocalTransformation3 {
                matrix: Matrix4::IDENTITY,
                composition: CompositionType::Replace,
            },
            [hex("0f000000"), hex(IDENTITY_HEX), hex("02000000")].concat(),
        ),
        (
            Operation::ExecuteStructure { id: 9 },
            hex("10000000 09000000"),
        ),
        (
            Operation::PostStructure {
                workstation: 1,
                structure: 2,
                priority: 1.0,
            },
            hex("11000000 01000000 02000000 0000803f"),
        ),
        (
            Operation::UnpostStructure {
                workstation: 1,
                structure: 2,
            },
            hex("12000000 01000000 02000000"),
        ),
        (
            Operation::UpdateWorkstation {
                workstation: 1,
                regeneration: RegenerationFlag::Postpone,
            },
            hex("13000000 01000000 01000000"),
        ),
        (
            Operation::RedrawAllStructures {
                workstation: 1,
                control: ControlFlag::Conditionally,
            },
            hex("14000000 01000000 00000000"),
        ),
        (Operation::Sync, hex("15000000")),
        (
            Operation::InquireStructureStatus { id: 3 },
            hex("16000000 03000000"),
        ),
        (Operation::InquireElementPointer, hex("17000000")),
        (
            Operation::InquirePostedStructures { workstation: 1 },
            hex("18000000 01000000"),
        ),
        (
            Operation::FetchImage {
                workstation: 1,
                format: ImageFormat::Rgba8,
            },
            hex("19000000 01000000 01000000"),
        ),
        // Structure editing.
        (
            Operation::SetEditMode {
                mode: EditMode::Replace,
            },
            hex("1a000000 01000000"),
        ),
        (
            Operation::SetElementPointer { position: 3 },
            hex("1b000000 03000000"),
        ),
        (
            Operation::OffsetElementPointer { offset: -2 },
            hex("1c000000 feffffff"),
        ),
        (
            Operation::SetElementPointerAtLabel { label: 7 },
            hex("1d000000 07000000"),
        ),
        (Operation::Label { label: 256 }, hex("1e000000 00010000")),
        (Operation::DeleteElement, hex("1f000000")),
        (
            Operation::DeleteElementRange { first: 2, last: 5 },
            hex("20000000 02000000 05000000"),
        ),
        (
            Operation::DeleteElementsBetweenLabels {
                first: 1,
                second: 2,
            },
            hex("21000000 01000000 02000000"),
        ),
        (
            Operation::CopyAllElementsFromStructure { id: 4 },
            hex("22000000 04000000"),
        ),
        (
            Operation::EmptyStructure { id: 4 },
            hex("23000000 04000000"),
        ),
        (
            Operation::ApplicationData {
                data: vec![0xde, 0xad, 0xbe],
            },
            // a byte blob: u64 length 3, then the bytes
            hex("24000000 0300000000000000 deadbe"),
        ),
        // Structure management.
        (
            Operation::DeleteStructure { id: 9 },
            hex("25000000 09000000"),
        ),
        (
            Operation::DeleteStructureNetwork {
                id: 9,
                references: ReferenceFlag::Keep,
            },
            hex("26000000 09000000 01000000"),
        ),
        (Operation::DeleteAllStructures, hex("27000000")),
        (
            Operation::ChangeStructureIdentifier {
                original: 1,
                result: 2,
            },
            hex("28000000 01000000 02000000"),
        ),
        (
            Operation::ChangeStructureReferences {
                original: 3,
                result: 4,
            },
            hex("29000000 03000000 04000000"),
        ),
        (
            Operation::ChangeStructureIdentifierAndReferences {
                original: 5,
                result: 6,
            },
            hex("2a000000 05000000 06000000"),
        ),
        // Structure inquiries.
        (Operation::InquireStructureIdentifiers, hex("2b000000")),
        (Operation::InquireOpenStructure, hex("2c000000")),
        (Operation::InquireEditMode, hex("2d000000")),
        (Operation::InquireCurrentElementTypeAndSize, hex("2e000000")),
        (Operation::InquireCurrentElementContent, hex("2f000000")),
        (
            Operation::InquireElementTypeAndSize {
                structure: 1,
                element: 2,
            },
            hex("30000000 01000000 02000000"),
        ),
        (
            Operation::InquireElementContent {
                structure: 1,
                element: 3,
            },
            hex("31000000 01000000 03000000"),
        ),
        (
            Operation::InquirePathsToAncestors {
                structure: 5,
                order: PathOrder::BottomFirst,
                depth: 0,
            },
            hex("32000000 05000000 01000000 00000000"),
        ),
        (
            Operation::InquirePathsToDescendants {
                structure: 5,
                order: PathOrder::TopFirst,
                depth: 2,
            },
            hex("33000000 05000000 00000000 02000000"),
        ),
        (
            Operation::ElementSearch {
                structure: 1,
                start: 0,
                direction: SearchDirection::Backward,
                include: vec![ElementKind::All],
                exclude: vec![ElementKind::Label, ElementKind::ExecuteStructure],
            },
            // two Vec<ElementKind>: u64 count, then u32 indices (all 0,
            // label 14, execute_structure 13)
            hex("34000000 01000000 00000000 01000000
                 0100000000000000 00000000
                 0200000000000000 0e000000 0d000000"),
        ),
        (
            Operation::IncrementalSpatialSearch3 {
                reference: [0.5, 0.5, 0.0],
                distance: 0.25,
                start_path: vec![ElementRef {
                    structure: 1,
                    element: 2,
                }],
                clipping: ClipIndicator::NoClip,
                ceiling: 1,
                normal: NameFilter {
                    inclusion: vec![3],
                    exclusion: vec![],
                },
                inverted: NameFilter::default(),
            },
            annotated_hex(
                "35000000 0000003f 0000003f 00000000   reference
                 0000803e                              distance 0.25
                 0100000000000000 01000000 02000000    start_path: one (1, 2)
                 01000000                              no_clip
                 01000000                              ceiling 1
                 0100000000000000 03000000 0000000000000000   normal: [3], []
                 0000000000000000 0000000000000000",
            ),
        ),
        // Archive files.
        (
            Operation::OpenArchiveFile {
                id: 1,
                path: "a.phar".to_owned(),
            },
            [hex("36000000 01000000"), string("a.phar")].concat(),
        ),
        (
            Operation::CloseArchiveFile { id: 1 },
            hex("37000000 01000000"),
        ),
        (
            Operation::ArchiveStructures {
                archive: 1,
                ids: vec![2, 3],
            },
            hex("38000000 01000000 0200000000000000 02000000 03000000"),
        ),
        (
            Operation::ArchiveStructureNetworks {
                archive: 1,
                ids: vec![4],
            },
            hex("39000000 01000000 0100000000000000 04000000"),
        ),
        (
            Operation::ArchiveAllStructures { archive: 1 },
            hex("3a000000 01000000"),
        ),
        (
            Operation::RetrieveStructures {
                archive: 1,
                ids: vec![],
            },
            hex("3b000000 01000000 0000000000000000"),
        ),
        (
            Operation::RetrieveStructureNetworks {
                archive: 1,
                ids: vec![2],
            },
            hex("3c000000 01000000 0100000000000000 02000000"),
        ),
        (
            Operation::RetrieveAllStructures { archive: 1 },
            hex("3d000000 01000000"),
        ),
        (
            Operation::RetrievePathsToAncestors {
                archive: 1,
                structure: 2,
                order: PathOrder::TopFirst,
                depth: 3,
            },
            hex("3e000000 01000000 02000000 00000000 03000000"),
        ),
        (
            Operation::RetrievePathsToDescendants {
                archive: 1,
                structure: 2,
                order: PathOrder::BottomFirst,
                depth: 0,
            },
            hex("3f000000 01000000 02000000 01000000 00000000"),
        ),
        (
            Operation::RetrieveStructureIdentifiers { archive: 1 },
            hex("40000000 01000000"),
        ),
        (
            Operation::DeleteStructuresFromArchive {
                archive: 1,
                ids: vec![5],
            },
            hex("41000000 01000000 0100000000000000 05000000"),
        ),
        (
            Operation::DeleteStructureNetworksFromArchive {
                archive: 1,
                ids: vec![5, 6],
            },
            hex("42000000 01000000 0200000000000000 05000000 06000000"),
        ),
        (
            Operation::DeleteAllStructuresFromArchive { archive: 1 },
            hex("43000000 01000000"),
        ),
        (
            Operation::SetConflictResolution {
                archival: ConflictResolution::Update,
                retrieval: ConflictResolution::Abandon,
            },
            hex("44000000 02000000 01000000"),
        ),
        (Operation::InquireConflictResolution, hex("45000000")),
        // Attributes.
        (
            Operation::SetLinetype { linetype: 2 },
            hex("46000000 02000000"),
        ),
        (
            Operation::SetPolylineColour {
                colour: GeneralColour::Indirect(3),
            },
            // GeneralColour 0 (indirect), then the i32 index
            hex("47000000 00000000 03000000"),
        ),
        (
            Operation::SetPolymarkerColour {
                colour: GeneralColour::Rgb([1.0, 0.0, 0.5]),
            },
            // GeneralColour 1 (rgb), then three floats, no length
            hex("48000000 01000000 0000803f 00000000 0000003f"),
        ),
        (Operation::SetTextFont { font: 1 }, hex("49000000 01000000")),
        (
            Operation::SetTextPrecision {
                precision: TextPrecision::Stroke,
            },
            hex("4a000000 02000000"),
        ),
        (
            Operation::SetCharacterExpansionFactor { factor: 1.5 },
            hex("4b000000 0000c03f"),
        ),
        (
            // -0.25 = 0xbe800000
            Operation::SetCharacterSpacing { spacing: -0.25 },
            hex("4c000000 000080be"),
        ),
        (
            Operation::SetTextColourIndex { index: 4 },
            hex("4d000000 04000000"),
        ),
        (
            Operation::SetTextColour {
                colour: GeneralColour::Indirect(0),
            },
            hex("4e000000 00000000 00000000"),
        ),
        (
            Operation::SetCharacterHeight { height: 0.5 },
            hex("4f000000 0000003f"),
        ),
        (
            Operation::SetCharacterUpVector { up: [0.0, 1.0] },
            hex("50000000 00000000 0000803f"),
        ),
        (
            Operation::SetTextPath {
                path: TextPath::Down,
            },
            hex("51000000 03000000"),
        ),
        (
            Operation::SetTextAlignment {
                horizontal: HorizontalAlignment::Centre,
                vertical: VerticalAlignment::Half,
            },
            hex("52000000 02000000 03000000"),
        ),
        (
            Operation::SetInteriorStyleIndex { index: 2 },
            hex("53000000 02000000"),
        ),
        (
            Operation::SetInteriorColour {
                colour: GeneralColour::Rgb([0.0, 0.25, 1.0]),
            },
            hex("54000000 01000000 00000000 0000803e 0000803f"),
        ),
        (
            Operation::SetEdgeFlag { flag: EdgeFlag::On },
            hex("55000000 01000000"),
        ),
        (
            Operation::SetEdgetype { edgetype: 3 },
            hex("56000000 03000000"),
        ),
        (
            Operation::SetEdgewidthScaleFactor { scale: 2.0 },
            hex("57000000 00000040"),
        ),
        (
            Operation::SetEdgeColourIndex { index: 6 },
            hex("58000000 06000000"),
        ),
        (
            Operation::SetEdgeColour {
                colour: GeneralColour::Indirect(7),
            },
            hex("59000000 00000000 07000000"),
        ),
        (
            Operation::SetIndividualAsf {
                attribute: Aspect::EdgeColour,
                source: AspectSource::Bundled,
            },
            // edge_colour is Aspect 17 = 0x11
            hex("5a000000 11000000 00000000"),
        ),
        (
            Operation::SetPolylineIndex { index: 1 },
            hex("5b000000 01000000"),
        ),
        (
            Operation::SetPolymarkerIndex { index: 2 },
            hex("5c000000 02000000"),
        ),
        (
            Operation::SetTextIndex { index: 3 },
            hex("5d000000 03000000"),
        ),
        (
            Operation::SetInteriorIndex { index: 4 },
            hex("5e000000 04000000"),
        ),
        (
            Operation::SetEdgeIndex { index: 5 },
            hex("5f000000 05000000"),
        ),
        (
            Operation::AddNamesToSet {
                names: vec![1, 2, 300],
            },
            // 300 = 0x12c
            hex("60000000 0300000000000000 01000000 02000000 2c010000"),
        ),
        (
            Operation::RemoveNamesFromSet { names: vec![2] },
            hex("61000000 0100000000000000 02000000"),
        ),
        (
            Operation::SetViewIndex { index: 1 },
            hex("62000000 01000000"),
        ),
        (
            Operation::SetHlhsrIdentifier { id: 1 },
            hex("63000000 01000000"),
        ),
        (
            Operation::SetPickIdentifier { id: 42 },
            hex("64000000 2a000000"),
        ),
        (
            Operation::SetGlobalTransformation3 {
                matrix: Matrix4::IDENTITY,
            },
            [hex("65000000"), hex(IDENTITY_HEX)].concat(),
        ),
        (
            Operation::SetModellingClippingVolume3 {
                operator: ClipOperator::Intersect,
                half_spaces: vec![HalfSpace3 {
                    point: [0.0, 0.0, 0.5],
                    normal: [0.0, 0.0, -1.0],
                }],
            },
            annotated_hex(
                "66000000 01000000 0100000000000000
                 00000000 00000000 0000003f   point
                 00000000 00000000 000080bf   normal",
            ),
        ),
        (
            Operation::SetModellingClippingIndicator {
                indicator: ClipIndicator::Clip,
            },
            hex("67000000 00000000"),
        ),
        (Operation::RestoreModellingClippingVolume, hex("68000000")),
        // Workstation tables, filters and update state.
        (
            Operation::UnpostAllStructures { workstation: 1 },
            hex("69000000 01000000"),
        ),
        (
            Operation::SetRepresentation {
                workstation: 1,
                index: 2,
                representation: Representation::Polyline(PolylineBundle {
                    linetype: 2,
                    width: 1.5,
                    colour: GeneralColour::Indirect(3),
                }),
            },
            // Representation 0 (polyline), then the bundle's fields
            hex("6a000000 01000000 02000000 00000000 02000000 0000c03f 00000000 03000000"),
        ),
        (
            Operation::SetViewRepresentation3 {
                workstation: 1,
                index: 1,
                representation: ViewRepresentation {
                    back_clip: ClipIndicator::NoClip,
                    ..ViewRepresentation::DEFAULT
                },
            },
            [
                hex("6b000000 01000000 01000000"),
                hex(IDENTITY_HEX),
                hex(IDENTITY_HEX),
                hex(UNIT_LIMITS_HEX),
                hex("00000000 01000000 00000000"),
            ]
            .concat(),
        ),
        (
            Operation::SetViewTransformationInputPriority {
                workstation: 1,
                index: 2,
                reference: 1,
                priority: RelativePriority::Lower,
            },
            hex("6c000000 01000000 02000000 01000000 01000000"),
        ),
        (
            Operation::SetWorkstationWindow3 {
                workstation: 1,
                window: Limits3 {
                    x_max: 0.5,
                    y_max: 0.5,
                    ..Limits3::UNIT
                },
            },
            // x_min x_max y_min y_max z_min z_max
            hex("6d000000 01000000 00000000 0000003f 00000000 0000003f 00000000 0000803f"),
        ),
        (
            Operation::SetWorkstationViewport3 {
                workstation: 1,
                viewport: Limits3 {
                    x_max: 100.0,
                    y_max: 100.0,
                    ..Limits3::UNIT
                },
            },
            // 100.0 = 0x42c80000
            hex("6e000000 01000000 00000000 0000c842 00000000 0000c842 00000000 0000803f"),
        ),
        (
            Operation::SetFilter {
                workstation: 1,
                kind: FilterKind::Invisibility,
                filter: NameFilter {
                    inclusion: vec![1],
                    exclusion: vec![2, 3],
                },
            },
            hex("6f000000 01000000 01000000
                 0100000000000000 01000000
                 0200000000000000 02000000 03000000"),
        ),
        (
            Operation::SetDisplayUpdateState {
                workstation: 1,
                deferral: DeferralMode::Wait,
                modification: ModificationMode::Uqum,
            },
            hex("70000000 01000000 04000000 02000000"),
        ),
        // Workstation inquiries.
        (Operation::InquireSetOfOpenWorkstations, hex("71000000")),
        (
            Operation::InquireDisplayUpdateState { workstation: 1 },
            hex("72000000 01000000"),
        ),
        (
            Operation::InquireWorkstationTransformation3 { workstation: 1 },
            hex("73000000 01000000"),
        ),
        (
            Operation::InquireViewRepresentation {
                workstation: 1,
                index: 2,
            },
            hex("74000000 01000000 02000000"),
        ),
        (
            Operation::InquireRepresentation {
                workstation: 1,
                table: TableKind::Edge,
                index: 1,
                returned: ReturnedValues::Realized,
            },
            hex("75000000 01000000 04000000 01000000 01000000"),
        ),
        (
            Operation::InquireDefinedIndices {
                workstation: 1,
                table: TableKind::View,
            },
            hex("76000000 01000000 07000000"),
        ),
        (
            Operation::InquireFilter {
                workstation: 1,
                kind: FilterKind::Highlighting,
            },
            hex("77000000 01000000 00000000"),
        ),
        (
            Operation::InquireTraversalTrace { workstation: 1 },
            hex("78000000 01000000"),
        ),
        // Fill area sets, cell arrays and pattern attributes.
        (
            Operation::FillAreaSet3 {
                sets: vec![Points3(vec![[1.0, 2.0, 3.0]]), Points3(vec![])],
            },
            // u64 count 2, then each boundary as a blob
            hex("79000000 0200000000000000
                 0c00000000000000 0000803f 00000040 00004040
                 0000000000000000"),
        ),
        (
            Operation::CellArray3 {
                corners: [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
                columns: 2,
                rows: 1,
                colours: vec![1, -1],
            },
            // nine floats (no length: a fixed array), u32 columns and rows,
            // then the Vec<i32>
            hex("7a000000 00000000 00000000 00000000
                 0000803f 0000803f 00000000 0000803f 00000000 00000000
                 02000000 01000000 0200000000000000 01000000 ffffffff"),
        ),
        (
            Operation::SetPatternSize {
                width: 2.0,
                height: 0.5,
            },
            hex("7b000000 00000040 0000003f"),
        ),
        (
            Operation::SetPatternReferencePointAndVectors {
                point: [1.0, 2.0, 3.0],
                vectors: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            },
            hex("7c000000 0000803f 00000040 00004040
                 0000803f 00000000 00000000 00000000 0000803f 00000000"),
        ),
        // Pick input.
        (
            Operation::InitializePick3 {
                workstation: 1,
                device: 1,
                status: PickStatus::NoPick,
                path: vec![PickStep {
                    structure: 5,
                    pick_id: -1,
                    element: 2,
                }],
                echo_volume: Limits3::UNIT,
                order: PathOrder::BottomFirst,
            },
            // status 1 (NOPICK), one step (structure, pick id, element), the
            // echo volume, order 1 (bottom first)
            [
                hex("7d000000 01000000 01000000 01000000
                     0100000000000000 05000000 ffffffff 02000000"),
                hex(UNIT_LIMITS_HEX),
                hex("01000000"),
            ]
            .concat(),
        ),
        (
            Operation::SetPickMode {
                workstation: 1,
                device: 2,
                mode: OperatingMode::Event,
                echo: EchoSwitch::NoEcho,
            },
            hex("7e000000 01000000 02000000 02000000 01000000"),
        ),
        (
            Operation::SetPickFilter {
                workstation: 1,
                device: 1,
                filter: NameFilter {
                    inclusion: vec![1],
                    exclusion: vec![],
                },
            },
            hex("7f000000 01000000 01000000 0100000000000000 01000000 0000000000000000"),
        ),
        (
            Operation::RequestPick3 {
                workstation: 1,
                device: 1,
                point: [10.0, 20.5],
                aperture: 2.0,
                depth: 0,
            },
            // 10.0 = 0x41200000, 20.5 = 0x41a40000
            hex("80000000 01000000 01000000 00002041 0000a441 00000040 00000000"),
        ),
        (
            Operation::SamplePick3 {
                workstation: 1,
                device: 2,
                point: [0.0, 1.0],
                aperture: 0.0,
                depth: 3,
            },
            hex("81000000 01000000 02000000 00000000 0000803f 00000000 03000000"),
        ),
        (
            Operation::PickInput {
                workstation: 1,
                device: 1,
                point: [1.0, 2.0],
                aperture: 0.5,
            },
            hex("82000000 01000000 01000000 0000803f 00000040 0000003f"),
        ),
        (
            Operation::InquirePickDeviceState {
                workstation: 1,
                device: 1,
            },
            hex("83000000 01000000 01000000"),
        ),
        (
            Operation::Text3 {
                origin: [1.0, 2.0, 0.0],
                vectors: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                text: "Hi".to_owned(),
            },
            // three floats, six floats, then the String: u64 length 2 and
            // the bytes 'H' 'i'
            hex("84000000 0000803f 00000040 00000000
                 0000803f 00000000 00000000 00000000 0000803f 00000000
                 0200000000000000 4869"),
        ),
        (
            Operation::Text {
                origin: [0.5, -1.0],
                text: "A".to_owned(),
            },
            hex("85000000 0000003f 000080bf 0100000000000000 41"),
        ),
        (
            Operation::AnnotationTextRelative3 {
                reference: [0.0, 1.0, 0.0],
                offset: [0.5, 0.0, 0.0],
                text: "A".to_owned(),
            },
            hex("86000000 00000000 0000803f 00000000
                 0000003f 00000000 00000000 0100000000000000 41"),
        ),
        (
            Operation::SetAnnotationTextCharacterHeight { height: 0.5 },
            hex("87000000 0000003f"),
        ),
        (
            Operation::SetAnnotationTextCharacterUpVector { up: [-1.0, 0.0] },
            hex("88000000 000080bf 00000000"),
        ),
        (
            Operation::SetAnnotationTextPath { path: TextPath::Up },
            hex("89000000 02000000"),
        ),
        (
            Operation::SetAnnotationTextAlignment {
                horizontal: HorizontalAlignment::Centre,
                vertical: VerticalAlignment::Half,
            },
            hex("8a000000 02000000 03000000"),
        ),
        (
            Operation::SetAnnotationStyle { style: 2 },
            hex("8b000000 02000000"),
        ),
        (
            Operation::SetHlhsrMode {
                workstation: 1,
                mode: phigs_protocol::HlhsrMode::ZBuffer,
            },
            // index 140, workstation 1, ZBUFFER the second variant
            hex("8c000000 01000000 01000000"),
        ),
        (
            Operation::PolylineSet3Data {
                polylines: vec![VertexData {
                    positions: Points3(vec![[1.0, 2.0, 3.0]]),
                    colours: Some(Points3(vec![[0.0, 0.5, 1.0]])),
                    normals: None,
                }],
            },
            annotated_hex(
                "8d000000                            index 141
                 0100000000000000                    one polyline
                 0c00000000000000 0000803f 00000040 00004040   positions: 12-byte blob
                 01 0c00000000000000 00000000 0000003f 0000803f   colours: some, (0, 0.5, 1)
                 00                                  normals: none",
            ),
        ),
        (
            Operation::FillArea3Data {
                facet_colour: Some([1.0, 0.0, 0.0]),
                facet_normal: None,
                vertices: VertexData {
                    positions: Points3(vec![[0.0, 0.0, 0.0]]),
                    colours: None,
                    normals: Some(Points3(vec![[0.0, 0.0, 1.0]])),
                },
            },
            annotated_hex(
                "8e000000                            index 142
                 01 0000803f 00000000 00000000       facet colour: some, red
                 00                                  facet normal: none
                 0c00000000000000 00000000 00000000 00000000   positions
                 00                                  colours: none
                 01 0c00000000000000 00000000 00000000 0000803f   normals: some, +z",
            ),
        ),
        (
            Operation::FillAreaSet3Data {
                facet_colour: None,
                facet_normal: Some([0.0, 0.0, 1.0]),
                boundaries: vec![VertexData {
                    positions: Points3(vec![[1.0, 2.0, 3.0]]),
                    colours: None,
                    normals: None,
                }],
            },
            annotated_hex(
                "8f000000                            index 143
                 00                                  facet colour: none
                 01 00000000 00000000 0000803f       facet normal: some, +z
                 0100000000000000                    one boundary
                 0c00000000000000 0000803f 00000040 00004040   its positions
                 00 00                               no colours, no normals",
            ),
        ),
        (
            Operation::SetOfFillAreaSet3Data {
                sets: vec![FillAreaSetData {
                    facet_colour: None,
                    facet_normal: None,
                    boundaries: vec![],
                }],
            },
            annotated_hex(
                "90000000                            index 144
                 0100000000000000                    one set
                 00 00                               no facet colour, no facet normal
                 0000000000000000                    no boundaries",
            ),
        ),
        (
            Operation::TriangleStrip3Data {
                facets: FacetData {
                    colours: Some(Points3(vec![[0.0, 1.0, 0.0]])),
                    normals: None,
                },
                vertices: VertexData {
                    positions: Points3(vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
                    colours: None,
                    normals: None,
                },
            },
            annotated_hex(
                "91000000                            index 145
                 01 0c00000000000000 00000000 0000803f 00000000   facet colours: some, one green
                 00                                  facet normals: none
                 2400000000000000                    positions: 36-byte blob
                 00000000 00000000 00000000
                 0000803f 00000000 00000000
                 00000000 0000803f 00000000
                 00 00                               no vertex colours, no normals",
            ),
        ),
        (
            Operation::QuadrilateralMesh3Data {
                columns: 2,
                rows: 2,
                facets: FacetData::default(),
                vertices: VertexData {
                    positions: Points3(vec![
                        [0.0, 0.0, 0.0],
                        [1.0, 0.0, 0.0],
                        [0.0, 1.0, 0.0],
                        [1.0, 1.0, 0.0],
                    ]),
                    colours: None,
                    normals: None,
                },
            },
            annotated_hex(
                "92000000 02000000 02000000          index 146, 2 columns, 2 rows
                 00 00                               no facet colours, no facet normals
                 3000000000000000                    positions: 48-byte blob
                 00000000 00000000 00000000
                 0000803f 00000000 00000000
                 00000000 0000803f 00000000
                 0000803f 0000803f 00000000
                 00 00                               no vertex colours, no normals",
            ),
        ),
        (
            Operation::NonUniformBSplineCurve {
                order: 2,
                knots: vec![0.0, 0.0, 1.0, 1.0],
                control_points: Points3(vec![[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]),
                weights: Some(vec![1.0, 0.5]),
                parameter_range: [0.0, 1.0],
            },
            annotated_hex(
                "93000000 02000000                   index 147, order 2
                 0400000000000000 00000000 00000000 0000803f 0000803f   four knots (a Vec of f32)
                 1800000000000000                    control points: 24-byte blob
                 00000000 00000000 00000000
                 0000803f 0000803f 00000000
                 01 0200000000000000 0000803f 0000003f   weights: some, two
                 00000000 0000803f                   parameter range 0 to 1",
            ),
        ),
        (
            Operation::NonUniformBSplineSurface {
                u_order: 1,
                v_order: 1,
                u_knots: vec![0.0, 1.0],
                v_knots: vec![0.0, 1.0],
                columns: 1,
                rows: 1,
                control_points: Points3(vec![[1.0, 2.0, 3.0]]),
                weights: None,
            },
            annotated_hex(
                "94000000 01000000 01000000          index 148, u order 1, v order 1
                 0200000000000000 00000000 0000803f  u knots
                 0200000000000000 00000000 0000803f  v knots
                 01000000 01000000                   1 column, 1 row
                 0c00000000000000 0000803f 00000040 00004040   control points
                 00                                  weights: none",
            ),
        ),
        (
            Operation::SetCurveApproximationCriteria {
                kind: CurveApproximation::ConstantParametricBetweenKnots,
                value: 8.0,
            },
            // 8.0 = 0x41000000
            hex("95000000 01000000 00000041"),
        ),
        (
            Operation::SetSurfaceApproximationCriteria {
                kind: SurfaceApproximation::ChordalSizeDevice,
                u: 2.0,
                v: 4.0,
            },
            // 4.0 = 0x40800000
            hex("96000000 02000000 00000040 00008040"),
        ),
        (
            Operation::SetPolylineShadingMethod {
                method: PolylineShadingMethod::Colour,
            },
            hex("97000000 01000000"),
        ),
        (
            Operation::SetInteriorShadingMethod {
                method: ShadingMethod::Colour,
            },
            hex("98000000 01000000"),
        ),
        (
            Operation::SetBackInteriorShadingMethod {
                method: ShadingMethod::None,
            },
            hex("99000000 00000000"),
        ),
        (
            Operation::SetReflectanceProperties {
                properties: ReflectanceProperties {
                    ambient: 0.5,
                    diffuse: 0.75,
                    specular: 0.25,
                    specular_colour: GeneralColour::Indirect(1),
                    specular_exponent: 10.0,
                    transparency: 0.0,
                },
            },
            // 0.75 = 0x3f400000, 0.25 = 0x3e800000, 10.0 = 0x41200000; the
            // general colour is its variant 0 (indirect) and the index
            hex("9a000000 0000003f 0000403f 0000803e 00000000 01000000 00002041 00000000"),
        ),
        (
            Operation::SetBackReflectanceProperties {
                properties: ReflectanceProperties::DEFAULT,
            },
            // 1, 1, 1, RGB (variant 1) white, exponent 0, transparency 0
            hex("9b000000 0000803f 0000803f 0000803f
                 01000000 0000803f 0000803f 0000803f 00000000 00000000"),
        ),
        (
            Operation::SetInteriorReflectanceEquation {
                equation: ReflectanceEquation::AmbientDiffuseSpecular,
            },
            hex("9c000000 03000000"),
        ),
        (
            Operation::SetBackInteriorReflectanceEquation {
                equation: ReflectanceEquation::Ambient,
            },
            hex("9d000000 01000000"),
        ),
        (
            Operation::SetBackInteriorStyle {
                style: InteriorStyle::Solid,
            },
            hex("9e000000 01000000"),
        ),
        (
            Operation::SetBackInteriorColour {
                colour: GeneralColour::Indirect(2),
            },
            hex("9f000000 00000000 02000000"),
        ),
        (
            Operation::SetLightSourceState {
                activate: vec![1, 2],
                deactivate: vec![3],
            },
            hex("a0000000 0200000000000000 01000000 02000000 0100000000000000 03000000"),
        ),
        (
            Operation::SetFaceCullingMode {
                mode: CullingMode::BackFaces,
            },
            hex("a1000000 01000000"),
        ),
        (
            Operation::SetFaceDistinguishingMode {
                mode: DistinguishingMode::Yes,
            },
            hex("a2000000 01000000"),
        ),
        (
            Operation::SetDepthCueIndex { index: 1 },
            hex("a3000000 01000000"),
        ),
        (
            Operation::SetLightSourceRepresentation {
                workstation: 1,
                index: 2,
                light: LightSource::Directional {
                    colour: [1.0, 1.0, 1.0],
                    direction: [0.0, 0.0, -1.0],
                },
            },
            // index 164, workstation 1, light 2, LightSource variant 1
            // (directional), colour, direction
            hex("a4000000 01000000 02000000 01000000
                 0000803f 0000803f 0000803f 00000000 00000000 000080bf"),
        ),
        (
            Operation::SetDepthCueRepresentation {
                workstation: 1,
                index: 1,
                representation: DepthCueRepresentation {
                    mode: DepthCueMode::Allowed,
                    reference_planes: [0.0, 1.0],
                    scaling: [0.25, 1.0],
                    colour: GeneralColour::Rgb([0.0, 0.0, 0.0]),
                },
            },
            // mode 1 (allowed), planes, scaling, colour variant 1 (RGB) black
            hex(
                "a5000000 01000000 01000000 01000000 00000000 0000803f 0000803e 0000803f
                 01000000 00000000 00000000 00000000",
            ),
        ),
        (
            Operation::InquireLightSourceRepresentation {
                workstation: 1,
                index: 2,
            },
            hex("a6000000 01000000 02000000"),
        ),
        (
            Operation::InquireDepthCueRepresentation {
                workstation: 1,
                index: 0,
            },
            hex("a7000000 01000000 00000000"),
        ),
        (
            Operation::NodeCreate {
                id: 1,
                father: 0,
                name: "arm".into(),
                kind: NodeKindSpec::Joint {
                    translational: false,
                    limits: [-1.0, 1.0],
                },
                initial: Transform3::translation(1.0, 0.0, 0.0),
            },
            // index 168, id 1, father 0, name "arm", NodeKindSpec 1 (joint):
            // translational false (one byte), limits -1.0 and 1.0; then the
            // 16 f64s of the initial transform, row by row, with the
            // translation 1.0 ending the first row
            [
                hex("a8000000 01000000 00000000"),
                string("arm"),
                hex("01000000 00 000000000000f0bf 000000000000f03f
                     000000000000f03f 0000000000000000 0000000000000000 000000000000f03f
                     0000000000000000 000000000000f03f 0000000000000000 0000000000000000
                     0000000000000000 0000000000000000 000000000000f03f 0000000000000000
                     0000000000000000 0000000000000000 0000000000000000 000000000000f03f"),
            ]
            .concat(),
        ),
        (Operation::NodeDelete { id: 1 }, hex("a9000000 01000000")),
        (
            Operation::NodeRename {
                id: 1,
                name: "b".into(),
            },
            [hex("aa000000 01000000"), string("b")].concat(),
        ),
        (
            Operation::NodeSetDof { id: 1, value: 0.5 },
            hex("ab000000 01000000 000000000000e03f"),
        ),
        (
            Operation::NodeSetDofs {
                ids: vec![1, 2],
                values: vec![0.5, -1.0],
            },
            hex("ac000000 0200000000000000 01000000 02000000
                 0200000000000000 000000000000e03f 000000000000f0bf"),
        ),
        (
            Operation::NodeSetFree {
                id: 3,
                transform: Transform3::IDENTITY,
            },
            [hex("ad000000 03000000"), hex(IDENTITY64_HEX)].concat(),
        ),
        (
            Operation::NodeTransientSet { id: 1, value: 2.0 },
            hex("ae000000 01000000 0000000000000040"),
        ),
        (
            Operation::NodeTransientValidate { id: 1 },
            hex("af000000 01000000"),
        ),
        (
            Operation::NodeTransientDiscard { id: 1 },
            hex("b0000000 01000000"),
        ),
        (Operation::NodeDock { id: 2 }, hex("b1000000 02000000")),
        (Operation::NodeUndock { id: 2 }, hex("b2000000 02000000")),
        (
            Operation::NodeTransfer {
                id: 2,
                new_father: 0,
            },
            hex("b3000000 02000000 00000000"),
        ),
        (
            Operation::NodeRelativeTransform { a: 1, b: 2 },
            hex("b4000000 01000000 02000000"),
        ),
        (
            Operation::InquireNodeGlobalTransform { id: 2 },
            hex("b5000000 02000000"),
        ),
        (
            Operation::NodeSolveIk {
                end: 2,
                target: Transform3::translation(1.0, 1.0, 0.0),
                position_only: true,
                max_iterations: 100,
            },
            // end 2, the target (translation 1.0 ending rows 0 and 1),
            // position_only true (one byte), max_iterations 100
            hex("b6000000 02000000
                 000000000000f03f 0000000000000000 0000000000000000 000000000000f03f
                 0000000000000000 000000000000f03f 0000000000000000 000000000000f03f
                 0000000000000000 0000000000000000 000000000000f03f 0000000000000000
                 0000000000000000 0000000000000000 0000000000000000 000000000000f03f
                 01 64000000"),
        ),
        (Operation::InquireNode { id: 2 }, hex("b7000000 02000000")),
        (
            Operation::NodeShare {
                id: 5,
                father: 1,
                name: "leg2".into(),
                shared: 4,
                initial: Transform3::translation(1.0, 0.0, 0.0),
            },
            // index 184, id 5, father 1, name "leg2" (6c 65 67 32), shared 4,
            // then the initial transform with 1.0 ending the first row
            [
                hex("b8000000 05000000 01000000"),
                string("leg2"),
                hex("04000000"),
                hex(TRANSLATION_X64_HEX),
            ]
            .concat(),
        ),
        (
            Operation::NodeTransientSetFree {
                id: 3,
                transform: Transform3::IDENTITY,
            },
            [hex("b9000000 03000000"), hex(IDENTITY64_HEX)].concat(),
        ),
        (
            Operation::NodeSetCamera {
                id: 6,
                camera: CameraSpec {
                    projection: CameraProjection::Perspective {
                        field_of_view: 1.0,
                        aspect: 2.0,
                    },
                    near: 0.5,
                    far: 10.0,
                    zoom: 1.0,
                    lookat: CameraLookat::To {
                        view_node: 2,
                        up: [0.0, 1.0, 0.0],
                    },
                },
            },
            // index 186, id 6; CameraSpec: projection 1 (perspective) with
            // field_of_view 1.0 and aspect 2.0 (0x4000...), near 0.5
            // (0x3fe0...), far 10.0 (0x4024...), zoom 1.0, lookat 1 (to):
            // view_node 2, up (0, 1, 0)
            annotated_hex(
                "ba000000 node_set_camera
                 06000000 id
                 01000000 perspective
                 000000000000f03f field_of_view
                 0000000000000040 aspect
                 000000000000e03f near
                 0000000000002440 far
                 000000000000f03f zoom
                 01000000 to
                 02000000 view_node
                 0000000000000000 000000000000f03f 0000000000000000 up",
            ),
        ),
        (Operation::NodeEndStep, hex("bb000000")),
        (
            Operation::InquireNodeState { id: 2 },
            hex("bc000000 02000000"),
        ),
        (
            Operation::InquireNodeDerivatives {
                id: 1,
                time_step: 0.5,
            },
            hex("bd000000 01000000 000000000000e03f"),
        ),
        (
            Operation::NodeKeyframesSet {
                id: 1,
                track: KeyframeTrack::Dof {
                    keys: vec![
                        DofKey {
                            time: 0.0,
                            value: 0.5,
                            tcb: TcbSpec::default(),
                        },
                        DofKey {
                            time: 1.0,
                            value: -1.0,
                            tcb: TcbSpec {
                                tension: 0.5,
                                continuity: 0.0,
                                bias: -1.0,
                            },
                        },
                    ],
                },
            },
            // index 190, id 1, KeyframeTrack 0 (dof), two keys, each time,
            // value, then tension, continuity and bias
            annotated_hex(
                "be000000 node_keyframes_set
                 01000000 id
                 00000000 dof
                 0200000000000000 two keys
                 0000000000000000 time 0
                 000000000000e03f value 0.5
                 0000000000000000 0000000000000000 0000000000000000 tcb 0 0 0
                 000000000000f03f time 1
                 000000000000f0bf value -1
                 000000000000e03f 0000000000000000 000000000000f0bf tcb 0.5 0 -1",
            ),
        ),
        (
            Operation::NodePlay {
                rate: 2.0,
                looped: true,
            },
            hex("bf000000 0000000000000040 01"),
        ),
        (
            Operation::NodeSeek { time: 1.5 },
            // 1.5 = 0x3ff8000000000000
            hex("c0000000 000000000000f83f"),
        ),
        (Operation::InquireNodeAnimation, hex("c1000000")),
        (
            Operation::SubscribeNodeEvents { enabled: true },
            hex("c2000000 01"),
        ),
        (
            Operation::PostNode {
                workstation: 1,
                node: 2,
                priority: 0.5,
            },
            // the priority is an f32: 0.5 = 0x3f000000
            hex("c3000000 01000000 02000000 0000003f"),
        ),
        (
            Operation::UnpostNode {
                workstation: 1,
                node: 2,
            },
            hex("c4000000 01000000 02000000"),
        ),
        (
            Operation::InquirePostedNodes { workstation: 1 },
            hex("c5000000 01000000"),
        ),
        (
            Operation::SetNodeTransientDisplay {
                workstation: 1,
                show: true,
                colour: [1.0, 0.5, 0.0],
            },
            // show true (one byte), then the colour as three f32s
            hex("c6000000 01000000 01 0000803f 0000003f 00000000"),
        ),
        (
            Operation::SetViewCamera {
                workstation: 1,
                view_index: 2,
                camera: Some(6),
            },
            // camera Some (tag 01) 6
            hex("c7000000 01000000 02000000 01 06000000"),
        ),
        (
            Operation::Subscribe {
                topics: vec![Topic::Structure(7), Topic::Nodes, Topic::Sessions],
            },
            // index 200 = 0xc8, three topics: Topic 1 (structure) with its
            // i32, Topic 2 (nodes), Topic 5 (sessions)
            annotated_hex(
                "c8000000 subscribe
                 0300000000000000 three topics
                 01000000 07000000 structure 7
                 02000000 nodes
                 05000000 sessions",
            ),
        ),
        (
            Operation::Unsubscribe {
                topics: vec![Topic::Structures, Topic::Workstations, Topic::Input],
            },
            // index 201 = 0xc9: Topic 0 (structures), 3 (workstations), 4
            // (input)
            hex("c9000000 0300000000000000 00000000 03000000 04000000"),
        ),
        (Operation::InquireServerState, hex("ca000000")),
        (Operation::InquireSessions, hex("cb000000")),
        (Operation::AdminSnapshot, hex("cc000000")),
    ]
}

/// The camera, keyframe and transient types of operations 184-199: each
/// enum is its u32 variant index, then its fields.
#[test]
fn camera_keyframe_and_transient_types_encode_as_index_then_fields() {
    let projections = [
        (
            CameraProjection::Parallel {
                window: [-1.0, 1.0, -0.5, 0.5],
            },
            hex("00000000 000000000000f0bf 000000000000f03f 000000000000e0bf 000000000000e03f"),
        ),
        (
            CameraProjection::Perspective {
                field_of_view: 0.5,
                aspect: 1.0,
            },
            hex("01000000 000000000000e03f 000000000000f03f"),
        ),
    ];
    for (projection, expected) in &projections {
        assert_bytes(projection, expected);
        assert_eq!(
            &codec::decode::<CameraProjection>(expected).unwrap(),
            projection
        );
    }
    let lookats = [
        (CameraLookat::Default, hex("00000000")),
        (
            CameraLookat::To {
                view_node: 3,
                up: [0.0, 0.0, 1.0],
            },
            hex("01000000 03000000 0000000000000000 0000000000000000 000000000000f03f"),
        ),
        (
            CameraLookat::From {
                view_node: 3,
                azimuth: 0.5,
                elevation: -0.5,
            },
            hex("02000000 03000000 000000000000e03f 000000000000e0bf"),
        ),
        (
            CameraLookat::Bubble {
                view_node: 3,
                azimuth: 0.0,
                elevation: 0.5,
                radius: 4.0,
            },
            // radius 4.0 = 0x4010000000000000
            hex("03000000 03000000 0000000000000000 000000000000e03f 0000000000001040"),
        ),
    ];
    for (lookat, expected) in &lookats {
        assert_bytes(lookat, expected);
        assert_eq!(&codec::decode::<CameraLookat>(expected).unwrap(), lookat);
    }
    let tracks = [
        (
            KeyframeTrack::Free {
                keys: vec![FreeKey {
                    time: 2.0,
                    transform: Transform3::IDENTITY,
                    tcb: TcbSpec {
                        tension: 0.0,
                        continuity: -1.0,
                        bias: 0.0,
                    },
                }],
            },
            // 1 (free), one key: time 2.0, the 16 f64s, tension, continuity, bias
            [
                hex("01000000 0100000000000000 0000000000000040"),
                hex(IDENTITY64_HEX),
                hex("0000000000000000 000000000000f0bf 0000000000000000"),
            ]
            .concat(),
        ),
        (KeyframeTrack::None, hex("02000000")),
    ];
    for (track, expected) in &tracks {
        assert_bytes(track, expected);
        assert_eq!(&codec::decode::<KeyframeTrack>(expected).unwrap(), track);
    }
    // Newtype variants: the index, then the one field.
    let transients = [
        (TransientSpec::Dof(-1.0), hex("00000000 000000000000f0bf")),
        (
            TransientSpec::Transform(Transform3::IDENTITY),
            [hex("01000000"), hex(IDENTITY64_HEX)].concat(),
        ),
    ];
    for (transient, expected) in &transients {
        assert_bytes(transient, expected);
        assert_eq!(
            &codec::decode::<TransientSpec>(expected).unwrap(),
            transient
        );
    }
    // A struct: node i32, priority f32 (0.25 = 0x3e800000).
    let posted = PostedNode {
        node: 9,
        priority: 0.25,
    };
    assert_bytes(&posted, &hex("09000000 0000803e"));
    // An unbound view: camera None is the tag 00 alone.
    assert_bytes(
        &Operation::SetViewCamera {
            workstation: 1,
            view_index: 2,
            camera: None,
        },
        &hex("c7000000 01000000 02000000 00"),
    );
}

/// Each `NodeKindSpec` is its u32 variant index, then its fields.
#[test]
fn node_kinds_encode_as_index_then_fields() {
    let cases = [
        (NodeKindSpec::Neutral, hex("00000000")),
        (
            NodeKindSpec::Joint {
                translational: true,
                limits: [0.0, 2.0],
            },
            hex("01000000 01 0000000000000000 0000000000000040"),
        ),
        (NodeKindSpec::Free { scalable: true }, hex("02000000 01")),
        (
            NodeKindSpec::Figure { structure: 7 },
            hex("03000000 07000000"),
        ),
        (NodeKindSpec::Camera, hex("04000000")),
        (
            NodeKindSpec::Light { light_index: 2 },
            hex("05000000 02000000"),
        ),
        (
            NodeKindSpec::Terminal {
                type_id: 9,
                data: vec![0xab, 0xcd],
            },
            hex("06000000 09000000 0200000000000000 abcd"),
        ),
    ];
    for (kind, expected) in &cases {
        assert_bytes(kind, expected);
        assert_eq!(&codec::decode::<NodeKindSpec>(expected).unwrap(), kind);
    }
}

#[test]
fn every_operation_has_its_hand_derived_bytes() {
    let table = every_operation();
    let mut indices: Vec<u32> = table.iter().map(|(op, _)| operation_index(op)).collect();
    indices.sort_unstable();
    assert_eq!(
        indices,
        (0..205).collect::<Vec<_>>(),
        "one example per variant"
    );
    for (op, expected) in &table {
        assert_eq!(
            expected[..4],
            operation_index(op).to_le_bytes(),
            "{} starts with its index",
            op.name()
        );
        assert_bytes(op, expected);
        let back: Operation = codec::decode(expected).unwrap();
        assert_eq!(&back, op, "{} decodes from its golden bytes", op.name());
    }
}

#[test]
fn small_enums_encode_as_their_declaration_index() {
    for (v, i) in [
        (InteriorStyle::Hollow, 0u32),
        (InteriorStyle::Solid, 1),
        (InteriorStyle::Pattern, 2),
        (InteriorStyle::Hatch, 3),
        (InteriorStyle::Empty, 4),
    ] {
        assert_bytes(&v, &i.to_le_bytes());
    }
    for (v, i) in [
        (CompositionType::Preconcatenate, 0u32),
        (CompositionType::Postconcatenate, 1),
        (CompositionType::Replace, 2),
    ] {
        assert_bytes(&v, &i.to_le_bytes());
    }
    assert_bytes(&RegenerationFlag::Perform, &hex("00000000"));
    assert_bytes(&RegenerationFlag::Postpone, &hex("01000000"));
    assert_bytes(&ControlFlag::Conditionally, &hex("00000000"));
    assert_bytes(&ControlFlag::Always, &hex("01000000"));
    assert_bytes(&ImageFormat::Png, &hex("00000000"));
    assert_bytes(&ImageFormat::Rgba8, &hex("01000000"));
    assert_bytes(&StructureStatus::NonExistent, &hex("00000000"));
    assert_bytes(&StructureStatus::Empty, &hex("01000000"));
    assert_bytes(&StructureStatus::NotEmpty, &hex("02000000"));
}

/// Each of `variants`, given in declaration order, encodes as its position.
#[track_caller]
fn assert_declaration_indices<T: serde::Serialize + std::fmt::Debug>(variants: &[T]) {
    for (i, v) in variants.iter().enumerate() {
        let expected = (i as u32).to_le_bytes();
        assert_eq!(codec::encode(v).unwrap(), expected, "{v:?} is variant {i}");
    }
}

#[test]
fn structure_enums_encode_as_their_declaration_index() {
    assert_declaration_indices(common::EDIT_MODES);
    assert_declaration_indices(common::REFERENCE_FLAGS);
    assert_declaration_indices(common::PATH_ORDERS);
    assert_declaration_indices(common::SEARCH_DIRECTIONS);
    assert_declaration_indices(common::CONFLICT_RESOLUTIONS);
    assert_declaration_indices(common::FILTER_KINDS);
    assert_declaration_indices(common::ELEMENT_KINDS);
    // Spot checks of the lists, in hex.
    assert_bytes(&ElementKind::Polyline3, &hex("02000000"));
    assert_bytes(
        &ElementKind::RestoreModellingClippingVolume,
        &hex("32000000"),
    );
    assert_bytes(&ElementKind::Text, &hex("38000000"));
    assert_bytes(&ElementKind::SetAnnotationStyle, &hex("3e000000"));
    assert_bytes(&ConflictResolution::Update, &hex("02000000"));
}

#[test]
fn attribute_enums_encode_as_their_declaration_index() {
    assert_declaration_indices(common::TEXT_PRECISIONS);
    assert_declaration_indices(common::TEXT_PATHS);
    assert_declaration_indices(common::HORIZONTAL_ALIGNMENTS);
    assert_declaration_indices(common::VERTICAL_ALIGNMENTS);
    assert_declaration_indices(common::EDGE_FLAGS);
    assert_declaration_indices(common::ASPECTS);
    assert_declaration_indices(common::ASPECT_SOURCES);
    assert_declaration_indices(common::TABLE_KINDS);
    assert_declaration_indices(common::RETURNED_VALUES);
    assert_bytes(&Aspect::EdgeColour, &hex("11000000"));
    assert_bytes(&TableKind::View, &hex("07000000"));
    // Enums with data: the index, then the payload.
    assert_bytes(&GeneralColour::Indirect(-1), &hex("00000000 ffffffff"));
    assert_bytes(
        &GeneralColour::Rgb([0.5, 1.0, 0.0]),
        &hex("01000000 0000003f 0000803f 00000000"),
    );
}

#[test]
fn viewing_enums_encode_as_their_declaration_index() {
    assert_declaration_indices(common::CLIP_INDICATORS);
    assert_declaration_indices(common::RELATIVE_PRIORITIES);
    assert_declaration_indices(common::CLIP_OPERATORS);
    assert_declaration_indices(common::DEFERRAL_MODES);
    assert_declaration_indices(common::MODIFICATION_MODES);
    assert_declaration_indices(common::VISUAL_STATES);
    assert_bytes(&DeferralMode::Wait, &hex("04000000"));
}

#[test]
fn every_representation_variant() {
    let cases = [
        (
            Representation::Polyline(PolylineBundle {
                linetype: 1,
                width: 2.0,
                colour: GeneralColour::Rgb([1.0, 0.0, 0.0]),
            }),
            hex("00000000 01000000 00000040 01000000 0000803f 00000000 00000000"),
        ),
        (
            Representation::Polymarker(PolymarkerBundle {
                marker_type: 4,
                size: 1.5,
                colour: GeneralColour::Indirect(2),
            }),
            hex("01000000 04000000 0000c03f 00000000 02000000"),
        ),
        (
            Representation::Text(TextBundle {
                font: 1,
                precision: TextPrecision::Char,
                expansion: 1.0,
                spacing: 0.0,
                colour: GeneralColour::Indirect(1),
            }),
            hex("02000000 01000000 01000000 0000803f 00000000 00000000 01000000"),
        ),
        (
            Representation::Interior(InteriorBundle {
                style: InteriorStyle::Hatch,
                style_index: -3,
                colour: GeneralColour::Indirect(5),
            }),
            hex("03000000 03000000 fdffffff 00000000 05000000"),
        ),
        (
            Representation::Edge(EdgeBundle {
                flag: EdgeFlag::On,
                edgetype: 2,
                width: 0.5,
                colour: GeneralColour::Indirect(4),
            }),
            hex("04000000 01000000 02000000 0000003f 00000000 04000000"),
        ),
        (
            Representation::Pattern(Pattern {
                width: 2,
                height: 1,
                colours: vec![1, 0],
            }),
            // width, height, then the Vec<i32> of colour indices
            hex("05000000 02000000 01000000 0200000000000000 01000000 00000000"),
        ),
        (
            Representation::Colour([0.0, 0.5, 1.0]),
            hex("06000000 00000000 0000003f 0000803f"),
        ),
    ];
    for (representation, expected) in &cases {
        assert_bytes(representation, expected);
        assert_eq!(
            &codec::decode::<Representation>(expected).unwrap(),
            representation
        );
    }
}

#[test]
fn matrix_is_sixteen_floats_row_by_row() {
    // translation(2, 3, 4): the translation is the last column, so it is the
    // 4th, 8th and 12th float.
    let expected = hex("0000803f 00000000 00000000 00000040
                        00000000 0000803f 00000000 00004040
                        00000000 00000000 0000803f 00008040
                        00000000 00000000 00000000 0000803f");
    assert_bytes(&Matrix4::translation(2.0, 3.0, 4.0), &expected);
    assert_bytes(&Matrix4::IDENTITY, &hex(IDENTITY_HEX));
}

#[test]
fn batch_of_several_operations() {
    let message = ClientMessage::Batch(Batch {
        first_seq: 10,
        ops: vec![
            Operation::OpenStructure { id: 7 },
            Operation::SetPolylineColourIndex { index: 3 },
            Operation::Polyline3 {
                points: Points3(vec![[1.0, 2.0, 3.0], [-1.0, 0.5, 0.0]]),
            },
            Operation::SetLocalTransformation3 {
                matrix: Matrix4::translation(2.0, 3.0, 4.0),
                composition: CompositionType::Postconcatenate,
            },
            Operation::SetInteriorStyle {
                style: InteriorStyle::Solid,
            },
            Operation::PostStructure {
                workstation: 1,
                structure: 7,
                priority: 0.5,
            },
            Operation::CloseStructure,
            Operation::Sync,
        ],
    });
    let expected = annotated_hex(
        "00000000                       ClientMessage 0: batch
         0a00000000000000               first_seq 10
         0800000000000000               8 operations
         02000000 07000000              open_structure id 7
         07000000 03000000              set_polyline_colour_index 3
         04000000 1800000000000000      polyline3, blob of 24 bytes
           0000803f 00000040 00004040   (1, 2, 3)
           000080bf 0000003f 00000000   (-1, 0.5, 0)
         0f000000                       set_local_transformation3
           0000803f 00000000 00000000 00000040
           00000000 0000803f 00000000 00004040
           00000000 00000000 0000803f 00008040
           00000000 00000000 00000000 0000803f
           01000000                     postconcatenate
         0d000000 01000000              set_interior_style solid
         11000000 01000000 07000000 0000003f   post_structure 1 7 0.5
         03000000                       close_structure
         15000000                       sync",
    );
    assert_eq!(
        expected.len(),
        4 + 8 + 8 + 8 + 8 + 12 + 24 + 4 + 64 + 4 + 8 + 16 + 4 + 4
    );
    assert_bytes(&message, &expected);
    assert_eq!(codec::decode::<ClientMessage>(&expected).unwrap(), message);
}

#[test]
fn points3_of_n_points_is_8_plus_12n_bytes() {
    for n in [0usize, 1, 2, 3, 10, 100, 1000] {
        let points: Vec<[f32; 3]> = (0..n).map(|i| [i as f32, -(i as f32), 0.25]).collect();
        let op = Operation::Polymarker3 {
            points: Points3(points.clone()),
        };
        let bytes = codec::encode(&op).unwrap();
        assert_eq!(bytes.len(), 4 + 8 + 12 * n, "{n} points");
        assert_eq!(bytes[4..12], ((12 * n) as u64).to_le_bytes(), "byte length");
        for (i, p) in points.iter().enumerate() {
            let at = 12 + 12 * i;
            for (k, c) in p.iter().enumerate() {
                assert_eq!(bytes[at + 4 * k..at + 4 * k + 4], c.to_le_bytes());
            }
        }
        // Inside a batch the blob adds exactly the same bytes.
        let empty = codec::encode(&Batch {
            first_seq: 1,
            ops: vec![],
        })
        .unwrap();
        let one = codec::encode(&Batch {
            first_seq: 1,
            ops: vec![op],
        })
        .unwrap();
        assert_eq!(one.len() - empty.len(), 4 + 8 + 12 * n);
    }
}

/// One example or two of every reply, in a server frame body, with its
/// hand-derived encoding.
fn every_reply() -> Vec<(ServerMessage, Vec<u8>)> {
    vec![
        (
            ServerMessage::Reply {
                seq: 1,
                reply: Reply::Synced,
            },
            // ServerMessage 0: reply, seq u64, Reply 0: synced
            hex("00000000 0100000000000000 00000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 2,
                reply: Reply::StructureStatus {
                    id: 5,
                    status: StructureStatus::NotEmpty,
                },
            },
            hex("00000000 0200000000000000 01000000 05000000 02000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 3,
                reply: Reply::ElementPointer { position: 4 },
            },
            hex("00000000 0300000000000000 02000000 04000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 4,
                reply: Reply::PostedStructures {
                    workstation: 1,
                    posted: vec![
                        PostedStructure {
                            structure: 2,
                            priority: 0.5,
                        },
                        PostedStructure {
                            structure: 3,
                            priority: 1.0,
                        },
                    ],
                },
            },
            // Vec: u64 count 2, then (i32, f32) pairs
            hex("00000000 0400000000000000 03000000 01000000
                 0200000000000000 02000000 0000003f 03000000 0000803f"),
        ),
        (
            ServerMessage::Reply {
                seq: 5,
                reply: Reply::Image(Image {
                    workstation: 1,
                    width: 2,
                    height: 1,
                    format: ImageFormat::Rgba8,
                    data: vec![1, 2, 3, 4, 5, 6, 7, 8],
                }),
            },
            // Reply 4: image (newtype: just the struct), blob u64 8 + bytes
            hex(
                "00000000 0500000000000000 04000000 01000000 02000000 01000000
                 01000000 0800000000000000 0102030405060708",
            ),
        ),
        (
            ServerMessage::Reply {
                seq: 6,
                reply: Reply::StructureIdentifiers { ids: vec![1, 3] },
            },
            hex("00000000 0600000000000000 05000000 0200000000000000 01000000 03000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 7,
                reply: Reply::OpenStructure { id: Some(4) },
            },
            // Option: tag 01, then the i32
            hex("00000000 0700000000000000 06000000 01 04000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 7,
                reply: Reply::OpenStructure { id: None },
            },
            hex("00000000 0700000000000000 06000000 00"),
        ),
        (
            ServerMessage::Reply {
                seq: 8,
                reply: Reply::EditMode {
                    mode: EditMode::Insert,
                },
            },
            hex("00000000 0800000000000000 07000000 00000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 9,
                reply: Reply::ElementTypeAndSize {
                    kind: ElementKind::Polyline3,
                    size: 32,
                },
            },
            hex("00000000 0900000000000000 08000000 02000000 20000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 10,
                reply: Reply::ElementContent {
                    element: Some(Operation::Label { label: 5 }),
                },
            },
            // Some, then the operation as in a batch: label is Operation 30
            hex("00000000 0a00000000000000 09000000 01 1e000000 05000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 10,
                reply: Reply::ElementContent { element: None },
            },
            hex("00000000 0a00000000000000 09000000 00"),
        ),
        (
            ServerMessage::Reply {
                seq: 11,
                reply: Reply::Paths {
                    paths: vec![
                        vec![
                            ElementRef {
                                structure: 1,
                                element: 2,
                            },
                            ElementRef {
                                structure: 3,
                                element: 0,
                            },
                        ],
                        vec![],
                    ],
                },
            },
            annotated_hex(
                "00000000 0b00000000000000 0a000000
                 0200000000000000                    two paths
                 0200000000000000 01000000 02000000 03000000 00000000
                 0000000000000000                    an empty path",
            ),
        ),
        (
            ServerMessage::Reply {
                seq: 12,
                reply: Reply::ElementSearch { found: Some(3) },
            },
            hex("00000000 0c00000000000000 0b000000 01 03000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 13,
                reply: Reply::SpatialSearch {
                    path: vec![ElementRef {
                        structure: 1,
                        element: 4,
                    }],
                },
            },
            hex("00000000 0d00000000000000 0c000000 0100000000000000 01000000 04000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 14,
                reply: Reply::ConflictResolution {
                    archival: ConflictResolution::Maintain,
                    retrieval: ConflictResolution::Update,
                },
            },
            hex("00000000 0e00000000000000 0d000000 00000000 02000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 15,
                reply: Reply::WorkstationIdentifiers { ids: vec![1] },
            },
            hex("00000000 0f00000000000000 0e000000 0100000000000000 01000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 16,
                reply: Reply::DisplayUpdateState {
                    workstation: 1,
                    deferral: DeferralMode::Asap,
                    modification: ModificationMode::Nive,
                    surface_empty: true,
                    visual_state: VisualState::Deferred,
                },
            },
            // surface_empty is a one-byte bool
            hex("00000000 1000000000000000 0f000000 01000000 00000000 00000000 01 01000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 17,
                reply: Reply::WorkstationTransformation {
                    workstation: 1,
                    update_pending: false,
                    requested_window: Limits3::UNIT,
                    current_window: Limits3::UNIT,
                    requested_viewport: Limits3 {
                        x_max: 64.0,
                        y_max: 48.0,
                        ..Limits3::UNIT
                    },
                    current_viewport: Limits3 {
                        x_max: 64.0,
                        y_max: 48.0,
                        ..Limits3::UNIT
                    },
                },
            },
            // 64.0 = 0x42800000, 48.0 = 0x42400000
            [
                hex("00000000 1100000000000000 10000000 01000000 00"),
                hex(UNIT_LIMITS_HEX),
                hex(UNIT_LIMITS_HEX),
                hex("00000000 00008042 00000000 00004042 00000000 0000803f"),
                hex("00000000 00008042 00000000 00004042 00000000 0000803f"),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 18,
                reply: Reply::ViewRepresentation {
                    workstation: 1,
                    index: 0,
                    update_pending: false,
                    current: ViewRepresentation::DEFAULT,
                    requested: ViewRepresentation::DEFAULT,
                },
            },
            [
                hex("00000000 1200000000000000 11000000 01000000 00000000 00"),
                default_view_hex(),
                default_view_hex(),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 19,
                reply: Reply::Representation {
                    workstation: 1,
                    index: 1,
                    representation: Representation::Colour([1.0, 1.0, 1.0]),
                },
            },
            // Representation 6 (colour), then three floats
            hex("00000000 1300000000000000 12000000 01000000 01000000
                 06000000 0000803f 0000803f 0000803f"),
        ),
        (
            ServerMessage::Reply {
                seq: 20,
                reply: Reply::DefinedIndices {
                    workstation: 1,
                    table: TableKind::Colour,
                    indices: vec![0, 1],
                },
            },
            hex("00000000 1400000000000000 13000000 01000000 06000000
                 0200000000000000 00000000 01000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 21,
                reply: Reply::Filter {
                    workstation: 1,
                    kind: FilterKind::Highlighting,
                    filter: NameFilter {
                        inclusion: vec![],
                        exclusion: vec![9],
                    },
                },
            },
            hex("00000000 1500000000000000 14000000 01000000 00000000
                 0000000000000000 0100000000000000 09000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 22,
                reply: Reply::Trace {
                    workstation: 1,
                    text: "ok\n".to_owned(),
                },
            },
            [
                hex("00000000 1600000000000000 15000000 01000000"),
                string("ok\n"),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 23,
                reply: Reply::Pick {
                    status: PickStatus::Ok,
                    path: vec![
                        PickStep {
                            structure: 1,
                            pick_id: 0,
                            element: 3,
                        },
                        PickStep {
                            structure: 2,
                            pick_id: 7,
                            element: 1,
                        },
                    ],
                },
            },
            // status 0 (OK), two steps
            hex("00000000 1700000000000000 16000000 00000000
                 0200000000000000 01000000 00000000 03000000 02000000 07000000 01000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 24,
                reply: Reply::PickDeviceState {
                    workstation: 1,
                    device: 2,
                    mode: OperatingMode::Sample,
                    echo: EchoSwitch::Echo,
                    filter: NameFilter {
                        inclusion: vec![],
                        exclusion: vec![4],
                    },
                    status: PickStatus::NoPick,
                    path: vec![],
                    echo_volume: Limits3::UNIT,
                    order: PathOrder::TopFirst,
                },
            },
            // mode 1 (sample), echo 0, the filter, status 1 (NOPICK), no
            // steps, the echo volume, order 0 (top first)
            [
                hex(
                    "00000000 1800000000000000 17000000 01000000 02000000 01000000 00000000
                     0000000000000000 0100000000000000 04000000
                     01000000 0000000000000000",
                ),
                hex(UNIT_LIMITS_HEX),
                hex("00000000"),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 25,
                reply: Reply::LightSourceRepresentation {
                    light: LightSource::Spot {
                        colour: [1.0, 0.0, 0.0],
                        position: [0.0, 0.0, 1.0],
                        direction: [0.0, 0.0, -1.0],
                        concentration: 2.0,
                        attenuation: [1.0, 0.0],
                        spread_angle: 0.5,
                    },
                },
            },
            // Reply 24, LightSource variant 3 (spot): colour, position,
            // direction, concentration, attenuation, spread angle
            hex("00000000 1900000000000000 18000000 03000000
                 0000803f 00000000 00000000 00000000 00000000 0000803f
                 00000000 00000000 000080bf 00000040 0000803f 00000000 0000003f"),
        ),
        (
            ServerMessage::Reply {
                seq: 26,
                reply: Reply::DepthCueRepresentation {
                    representation: DepthCueRepresentation {
                        mode: DepthCueMode::Suppressed,
                        reference_planes: [0.0, 1.0],
                        scaling: [1.0, 1.0],
                        colour: GeneralColour::Indirect(0),
                    },
                },
            },
            // Reply 25: mode 0 (suppressed), planes, scaling, colour index 0
            hex(
                "00000000 1a00000000000000 19000000 00000000 00000000 0000803f
                 0000803f 0000803f 00000000 00000000",
            ),
        ),
        (
            ServerMessage::Reply {
                seq: 27,
                reply: Reply::NodeTransform {
                    transform: Transform3::IDENTITY,
                },
            },
            // Reply 26, then the 16 f64s row by row
            [
                hex("00000000 1b00000000000000 1a000000"),
                hex(IDENTITY64_HEX),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 28,
                reply: Reply::IkResult {
                    converged: true,
                    iterations: 3,
                    position_error: 0.5,
                    orientation_error: 0.0,
                },
            },
            // Reply 27: converged true (one byte), iterations 3, the errors
            hex("00000000 1c00000000000000 1b000000 01 03000000
                 000000000000e03f 0000000000000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 29,
                reply: Reply::Node {
                    name: "elbow".into(),
                    father: Some(1),
                    children: vec![3],
                    kind: NodeKindSpec::Joint {
                        translational: false,
                        limits: [-1.0, 1.0],
                    },
                    dof: Some(0.5),
                },
            },
            // Reply 28: name, father Some (tag 1) 1, one child 3, kind 1
            // (joint) false -1.0 1.0, dof Some (tag 1) 0.5
            [
                hex("00000000 1d00000000000000 1c000000"),
                string("elbow"),
                hex("01 01000000 0100000000000000 03000000
                     01000000 00 000000000000f0bf 000000000000f03f
                     01 000000000000e03f"),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 30,
                reply: Reply::NodeState {
                    initial: Transform3::IDENTITY,
                    variable: Some(Transform3::translation(0.0, 0.0, 0.5)),
                    transient: Some(TransientSpec::Dof(0.25)),
                    dock: None,
                    sharing: vec![],
                    camera: None,
                    dof_history: Some([0.5, 0.25, 0.0]),
                    has_track: true,
                },
            },
            // Reply 29, a translational JOINT at DOF 0.5: the initial
            // transform, variable Some (tag 1) with 0.5 ending the third row,
            // transient Some: TransientSpec 0 (dof) 0.25 (0x3fd0...), dock
            // None, no sharing nodes, camera None, dof_history Some: the
            // three f64s, has_track true
            [
                hex("00000000 1e00000000000000 1d000000"),
                hex(IDENTITY64_HEX),
                annotated_hex(
                    "01 variable
                     000000000000f03f 0000000000000000 0000000000000000 0000000000000000
                     0000000000000000 000000000000f03f 0000000000000000 0000000000000000
                     0000000000000000 0000000000000000 000000000000f03f 000000000000e03f
                     0000000000000000 0000000000000000 0000000000000000 000000000000f03f
                     01 transient
                     00000000 dof
                     000000000000d03f 0.25
                     00 dock
                     0000000000000000 sharing
                     00 camera
                     01 dof_history
                     000000000000e03f 000000000000d03f 0000000000000000 now and back
                     01 has_track",
                ),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 31,
                reply: Reply::NodeState {
                    initial: Transform3::translation(1.0, 0.0, 0.0),
                    variable: None,
                    transient: None,
                    dock: Some(1),
                    sharing: vec![4, 5],
                    camera: None,
                    dof_history: None,
                    has_track: false,
                },
            },
            // Reply 29, a FIGURE sharing its structure with node 4: variable
            // and transient None, dock Some 1, sharing [4, 5], camera and
            // dof_history None, has_track false
            [
                hex("00000000 1f00000000000000 1d000000"),
                hex(TRANSLATION_X64_HEX),
                hex("00 00 01 01000000 0200000000000000 04000000 05000000 00 00 00"),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 32,
                reply: Reply::NodeState {
                    initial: Transform3::IDENTITY,
                    variable: Some(Transform3::IDENTITY),
                    transient: None,
                    dock: None,
                    sharing: vec![6],
                    camera: Some(CameraSpec {
                        projection: CameraProjection::Parallel {
                            window: [-1.0, 1.0, -1.0, 1.0],
                        },
                        near: -1.0,
                        far: 1.0,
                        zoom: 1.0,
                        lookat: CameraLookat::Default,
                    }),
                    dof_history: None,
                    has_track: false,
                },
            },
            // Reply 29, a CAMERA with the default parameters: camera Some,
            // CameraProjection 0 (parallel) window -1 1 -1 1, near -1, far 1,
            // zoom 1, CameraLookat 0 (default)
            [
                hex("00000000 2000000000000000 1d000000"),
                hex(IDENTITY64_HEX),
                hex("01"),
                hex(IDENTITY64_HEX),
                annotated_hex(
                    "00 transient
                     00 dock
                     0100000000000000 06000000 sharing
                     01 camera
                     00000000 parallel
                     000000000000f0bf 000000000000f03f 000000000000f0bf 000000000000f03f window
                     000000000000f0bf near
                     000000000000f03f far
                     000000000000f03f zoom
                     00000000 default
                     00 dof_history
                     00 has_track",
                ),
            ]
            .concat(),
        ),
        (
            ServerMessage::Reply {
                seq: 33,
                reply: Reply::NodeDerivatives {
                    first: 0.5,
                    second: -1.0,
                },
            },
            // Reply 30, seq 33 = 0x21
            hex("00000000 2100000000000000 1e000000 000000000000e03f 000000000000f0bf"),
        ),
        (
            ServerMessage::Reply {
                seq: 34,
                reply: Reply::NodeAnimation {
                    time: 1.5,
                    rate: 1.0,
                    looped: false,
                    range: Some([0.0, 2.0]),
                    tracks: vec![1, 2],
                },
            },
            // Reply 31: time 1.5, rate 1.0, looped false, range Some 0 2,
            // tracks [1, 2]
            hex(
                "00000000 2200000000000000 1f000000 000000000000f83f 000000000000f03f
                 00 01 0000000000000000 0000000000000040
                 0200000000000000 01000000 02000000",
            ),
        ),
        (
            ServerMessage::Reply {
                seq: 35,
                reply: Reply::NodeAnimation {
                    time: 0.0,
                    rate: 0.0,
                    looped: true,
                    range: None,
                    tracks: vec![],
                },
            },
            // Reply 31 without tracks: range None (tag 00 alone), no tracks
            hex(
                "00000000 2300000000000000 1f000000 0000000000000000 0000000000000000
                 01 00 0000000000000000",
            ),
        ),
        (
            ServerMessage::Reply {
                seq: 36,
                reply: Reply::PostedNodes {
                    nodes: vec![
                        PostedNode {
                            node: 1,
                            priority: 0.5,
                        },
                        PostedNode {
                            node: 7,
                            priority: 1.0,
                        },
                    ],
                },
            },
            // Reply 32: two PostedNodes, each node i32 then priority f32
            hex("00000000 2400000000000000 20000000 0200000000000000
                 01000000 0000003f 07000000 0000803f"),
        ),
        (
            ServerMessage::Reply {
                seq: 37,
                reply: Reply::ServerState {
                    operations: vec![
                        Operation::OpenStructure { id: 1 },
                        Operation::Label { label: 5 },
                        Operation::CloseStructure,
                    ],
                },
            },
            // Reply 33, seq 37 = 0x25: three operations, each its index
            // then its fields as in a batch (open_structure 2, label 30 =
            // 0x1e, close_structure 3)
            annotated_hex(
                "00000000 2500000000000000 21000000 server_state
                 0300000000000000 three operations
                 02000000 01000000 open_structure 1
                 1e000000 05000000 label 5
                 03000000 close_structure",
            ),
        ),
        (
            ServerMessage::Reply {
                seq: 38,
                reply: Reply::ServerState { operations: vec![] },
            },
            // Reply 33 of an empty server: no operations
            hex("00000000 2600000000000000 21000000 0000000000000000"),
        ),
        (
            ServerMessage::Reply {
                seq: 39,
                reply: Reply::Sessions {
                    sessions: vec![
                        SessionInfo {
                            session: 2,
                            client_name: "ed".to_owned(),
                            open_structure: Some(4),
                            operations_applied: 300,
                            pending_bytes: 65536,
                            topics: vec![Topic::Structure(4), Topic::Sessions],
                        },
                        SessionInfo {
                            session: 5,
                            client_name: String::new(),
                            open_structure: None,
                            operations_applied: 0,
                            pending_bytes: 0,
                            topics: vec![],
                        },
                    ],
                },
            },
            // Reply 34, seq 39 = 0x27, two SessionInfos: session u64,
            // client_name ("ed" = 65 64), open_structure Some 4,
            // operations_applied 300 = 0x12c, pending_bytes 65536 =
            // 0x10000, topics [structure 4, sessions]; then session 5 with
            // an empty name, no open structure, zero counts, no topics
            annotated_hex(
                "00000000 2700000000000000 22000000 sessions
                 0200000000000000 two sessions
                 0200000000000000 session 2
                 0200000000000000 6564 name
                 01 04000000 open_structure
                 2c01000000000000 operations_applied
                 0000010000000000 pending_bytes
                 0200000000000000 01000000 04000000 05000000 topics
                 0500000000000000 session 5
                 0000000000000000 name
                 00 no open structure
                 0000000000000000 0000000000000000 no operations, nothing pending
                 0000000000000000 no topics",
            ),
        ),
        (
            ServerMessage::Reply {
                seq: 40,
                reply: Reply::SnapshotWritten {
                    operations: 1000,
                    bytes: 1 << 20,
                },
            },
            // Reply 35, seq 40 = 0x28: operations 1000 = 0x3e8, bytes
            // 2^20 = 0x100000
            hex("00000000 2800000000000000 23000000 e803000000000000 0000100000000000"),
        ),
    ]
}

#[test]
fn every_reply_variant() {
    let cases = every_reply();
    let mut indices: Vec<u32> = cases
        .iter()
        .filter_map(|(message, _)| match message {
            ServerMessage::Reply { reply, .. } => Some(reply_index(reply)),
            _ => None,
        })
        .collect();
    indices.dedup();
    assert_eq!(indices, (0..36).collect::<Vec<_>>(), "every reply variant");
    for (message, expected) in &cases {
        // ServerMessage 0 (reply), the u64 seq, then the Reply index.
        if let ServerMessage::Reply { reply, .. } = message {
            assert_eq!(expected[12..16], reply_index(reply).to_le_bytes());
        }
        assert_bytes(message, expected);
        assert_eq!(&codec::decode::<ServerMessage>(expected).unwrap(), message);
    }
}

/// The variant index of every reply. The match has no wildcard, so a new
/// variant does not compile until it is given a golden entry.
fn reply_index(reply: &Reply) -> u32 {
    match reply {
        Reply::Synced => 0,
        Reply::StructureStatus { .. } => 1,
        Reply::ElementPointer { .. } => 2,
        Reply::PostedStructures { .. } => 3,
        Reply::Image(_) => 4,
        Reply::StructureIdentifiers { .. } => 5,
        Reply::OpenStructure { .. } => 6,
        Reply::EditMode { .. } => 7,
        Reply::ElementTypeAndSize { .. } => 8,
        Reply::ElementContent { .. } => 9,
        Reply::Paths { .. } => 10,
        Reply::ElementSearch { .. } => 11,
        Reply::SpatialSearch { .. } => 12,
        Reply::ConflictResolution { .. } => 13,
        Reply::WorkstationIdentifiers { .. } => 14,
        Reply::DisplayUpdateState { .. } => 15,
        Reply::WorkstationTransformation { .. } => 16,
        Reply::ViewRepresentation { .. } => 17,
        Reply::Representation { .. } => 18,
        Reply::DefinedIndices { .. } => 19,
        Reply::Filter { .. } => 20,
        Reply::Trace { .. } => 21,
        Reply::Pick { .. } => 22,
        Reply::PickDeviceState { .. } => 23,
        Reply::LightSourceRepresentation { .. } => 24,
        Reply::DepthCueRepresentation { .. } => 25,
        Reply::NodeTransform { .. } => 26,
        Reply::IkResult { .. } => 27,
        Reply::Node { .. } => 28,
        Reply::NodeState { .. } => 29,
        Reply::NodeDerivatives { .. } => 30,
        Reply::NodeAnimation { .. } => 31,
        Reply::PostedNodes { .. } => 32,
        Reply::ServerState { .. } => 33,
        Reply::Sessions { .. } => 34,
        Reply::SnapshotWritten { .. } => 35,
    }
}

/// `ViewRepresentation::DEFAULT`: two identity matrices, the unit cube,
/// then clip (0) for xy, back and front.
fn default_view_hex() -> Vec<u8> {
    [
        hex(IDENTITY_HEX),
        hex(IDENTITY_HEX),
        hex(UNIT_LIMITS_HEX),
        hex("00000000 00000000 00000000"),
    ]
    .concat()
}

#[test]
fn server_error_frame_rejected_and_event() {
    let error = ServerMessage::Error {
        seq: 6,
        error: PhigsError::new(ErrorCode::BAD_STRUCT, "execute_structure", "no"),
    };
    // ServerMessage 1: error, seq 6, code 201 = 0xc9, two strings
    let expected = [
        hex("01000000 0600000000000000 c9000000"),
        hex("1100000000000000"),
        b"execute_structure".to_vec(),
        hex("0200000000000000 6e6f"),
    ]
    .concat();
    assert_bytes(&error, &expected);
    assert_eq!(codec::decode::<ServerMessage>(&expected).unwrap(), error);

    let rejected = ServerMessage::FrameRejected {
        error: PhigsError::new(ErrorCode::MALFORMED_REQUEST, "frame", "x"),
    };
    // ServerMessage 2, code 9001 = 0x2329
    let expected = [hex("02000000 29230000"), string("frame"), string("x")].concat();
    assert_bytes(&rejected, &expected);

    let closing = ServerMessage::Event(Event::Closing {
        error: PhigsError::new(ErrorCode::FRAME_TOO_LARGE, "frame", ""),
    });
    // ServerMessage 3: event (newtype), Event 0: closing, code 9002 = 0x232a
    let expected = [
        hex("03000000 00000000 2a230000"),
        string("frame"),
        hex("0000000000000000"),
    ]
    .concat();
    assert_bytes(&closing, &expected);

    let pick = ServerMessage::Event(Event::Pick {
        workstation: 1,
        device: 2,
        status: PickStatus::Ok,
        path: vec![PickStep {
            structure: 1,
            pick_id: 0,
            element: 1,
        }],
    });
    // ServerMessage 3: event, Event 1: pick, workstation, device, status 0
    // (OK), one step
    let expected = hex("03000000 01000000 01000000 02000000 00000000
                        0100000000000000 01000000 00000000 01000000");
    assert_bytes(&pick, &expected);
    assert_eq!(codec::decode::<ServerMessage>(&expected).unwrap(), pick);
}

#[test]
fn plus_enums_encode_as_their_declaration_index() {
    assert_declaration_indices(common::SHADING_METHODS);
    assert_declaration_indices(common::REFLECTANCE_EQUATIONS);
    assert_declaration_indices(common::CULLING_MODES);
    assert_declaration_indices(common::DISTINGUISHING_MODES);
    assert_declaration_indices(common::DEPTH_CUE_MODES);
    assert_declaration_indices(common::CURVE_APPROXIMATIONS);
    assert_declaration_indices(common::SURFACE_APPROXIMATIONS);
    assert_declaration_indices(common::POLYLINE_SHADING_METHODS);
    assert_bytes(&ElementKind::PolylineSet3Data, &hex("3f000000"));
    assert_bytes(&ElementKind::SetDepthCueIndex, &hex("55000000"));
    assert_bytes(
        &LightSource::Ambient {
            colour: [0.5, 0.5, 0.5],
        },
        &hex("00000000 0000003f 0000003f 0000003f"),
    );
    assert_bytes(
        &LightSource::Positional {
            colour: [1.0, 1.0, 1.0],
            position: [0.0, 2.0, 0.0],
            attenuation: [1.0, 0.5],
        },
        &hex("02000000 0000803f 0000803f 0000803f 00000000 00000040 00000000 0000803f 0000003f"),
    );
}

#[test]
fn input_enums_encode_as_their_declaration_index() {
    assert_declaration_indices(common::OPERATING_MODES);
    assert_declaration_indices(common::ECHO_SWITCHES);
    assert_declaration_indices(common::PICK_STATUSES);
    assert_bytes(&OperatingMode::Event, &hex("02000000"));
    assert_bytes(&PickStatus::NoPick, &hex("01000000"));
}

/// `(ErrorCode::NAME, n, "NAME")` for each `NAME = n`.
macro_rules! error_codes {
    ($($name:ident = $n:literal),* $(,)?) => {
        [$((ErrorCode::$name, $n, stringify!($name))),*]
    };
}

#[test]
fn error_codes_are_the_documented_numbers() {
    let doc = include_str!("../PROTOCOL.md");
    let codes = error_codes![
        NOT_WSOP = 3,
        NOT_CL = 4,
        NOT_STOP = 5,
        NOT_STCL = 6,
        NOT_AROP = 7,
        BAD_WS_TYPE = 52,
        DUP_WS_ID = 53,
        WS_NOT_OPEN = 54,
        NO_OPEN_WS = 55,
        WS_NO_OUTPUT = 59,
        MAX_WS = 63,
        BUN_INDX_LT_1 = 100,
        REP_UNDEF = 101,
        MAX_BUN = 103,
        BAD_LINETYPE = 104,
        BAD_MARKERTYPE = 105,
        BAD_FONT = 106,
        BAD_EDGETYPE = 107,
        BAD_INT_STYLE = 108,
        PAT_INDX_LT_1 = 112,
        COLR_INDX_LT_0 = 113,
        VIEW_INDX_LT_0 = 114,
        VIEW_INDX_LT_1 = 115,
        BAD_PAT_DIM = 116,
        BAD_COLR = 118,
        DCUE_INDX_LT_0 = 119,
        DCUE_INDX_LT_1 = 120,
        LTSRC_INDX_LT_1 = 129,
        BAD_REF_PLANES = 130,
        BAD_LTANGLE = 132,
        ENTRY_LT_1 = 133,
        DUP_ENTRY = 135,
        BAD_COLR_RANGE = 136,
        BAD_DATA = 138,
        MAX_VIEW = 150,
        INVALID_WINDOW = 151,
        INVALID_VIEWPORT = 152,
        INVALID_CLIP = 153,
        BAD_CLIP = 154,
        BAD_PROJ_VIEWPORT = 155,
        BAD_WS_WINDOW = 156,
        BAD_WS_VIEWPORT = 157,
        BAD_PLANES = 158,
        BAD_VPN = 159,
        BAD_VUP = 160,
        BAD_VUP_VPN = 161,
        BAD_PRP = 162,
        PRP_VIEW_PLANE = 163,
        FRONT_BACK = 164,
        IGNORE_STRUCTS = 200,
        BAD_STRUCT = 201,
        BAD_ELEMENT = 202,
        BAD_PATH = 203,
        BAD_CEILING_INDX = 204,
        NO_LABEL = 205,
        NO_LABELS = 206,
        BAD_PATH_DEPTH = 207,
        BAD_DISP_PRI = 208,
        NO_DEVICE = 250,
        NOT_REQUEST = 251,
        NOT_SAMPLE = 252,
        INVALID_ECHO = 254,
        ECHO_OUTSIDE = 255,
        BAD_DATA_REC = 260,
        BAD_INIT_VALUE = 261,
        AR_CANT_OPEN = 400,
        MAX_AR = 401,
        DUP_AR_ID = 402,
        BAD_AR = 403,
        AR_NOT_OPEN = 404,
        NAME_CONFLICT = 405,
        AR_FULL = 406,
        AR_NO_STRUCT = 407,
        AR_NO_STRUCT_EMPTY = 408,
        ORDER_LT_1 = 500,
        CTL_POINTS = 501,
        BAD_ORDER = 502,
        BAD_KNOTS = 503,
        BAD_VERT_INDX = 504,
        BAD_PARAM_RANGE = 506,
        OFLOW_CSS = 901,
        IO_ERROR_READ = 902,
        IO_ERROR_WRITE = 903,
        ARITHMETIC_ERROR = 908,
        MALFORMED_REQUEST = 9001,
        FRAME_TOO_LARGE = 9002,
        HANDSHAKE_REFUSED = 9003,
        LIMIT_EXCEEDED = 9004,
        BAD_ARGUMENT = 9005,
        CYCLIC_NETWORK = 9006,
        RENDER_FAILED = 9007,
        STRUCTURE_OPEN_ELSEWHERE = 9008,
        UNKNOWN_NODE = 9101,
        NODE_ID_IN_USE = 9102,
        NODE_NAME_IN_USE = 9103,
        NOT_A_JOINT = 9104,
        NOT_A_FREE_NODE = 9105,
        OUTSIDE_LIMITS = 9106,
        WORLD_INVARIANT = 9107,
        NODE_CYCLE = 9108,
        TERMINAL_HAS_NO_CHILDREN = 9109,
        NOT_TRANSIENT = 9110,
        DOCK_CONFLICT = 9111,
        NO_JOINTS = 9112,
        NOT_A_CAMERA = 9113,
        ROLLED_BACK = 9009,
        NO_STATE_DIR = 9010,
    ];
    // Every constant of error.rs is in the list above.
    let source = include_str!("../src/error.rs");
    let declared: Vec<&str> = source
        .lines()
        .filter_map(|line| line.trim().strip_prefix("pub const "))
        .filter_map(|rest| rest.split(':').next())
        .collect();
    let listed: Vec<&str> = codes.iter().map(|(_, _, name)| *name).collect();
    assert_eq!(declared, listed, "error.rs and this list differ");
    for (code, n, name) in codes {
        assert_eq!(code.0, n);
        // An ErrorCode is its i32 on the wire, nothing more.
        assert_bytes(&code, &i32::to_le_bytes(n));
        // Section 9 of PROTOCOL.md has its row.
        let row = format!("| {n} | `{name}` |");
        assert!(doc.contains(&row), "PROTOCOL.md lacks the row {row}");
    }
}

#[test]
fn hello() {
    assert_eq!(MAGIC, *b"PHIGS\0\r\n");
    assert_eq!(MAGIC, hex("50 48 49 47 53 00 0d 0a")[..]);
    let without_token = Hello {
        protocol_version: 1,
        token: None,
        client_name: "t".to_owned(),
    };
    // u32 version, Option tag 00, String (u64 length + bytes)
    assert_bytes(&without_token, &hex("01000000 00 0100000000000000 74"));
    let with_token = Hello {
        protocol_version: 1,
        token: Some("ab".to_owned()),
        client_name: "t".to_owned(),
    };
    assert_bytes(
        &with_token,
        &hex("01000000 01 0200000000000000 6162 0100000000000000 74"),
    );
}

#[test]
fn handshake_reply_welcome_with_default_limits() {
    let welcome = HandshakeReply::Welcome(Welcome {
        server_version: "1.2".to_owned(),
        protocol_version: 1,
        session_id: 42,
        limits: Limits::default(),
    });
    let expected = [
        hex("00000000"),
        string("1.2"),
        hex("01000000 2a00000000000000"),
        // Limits: 16 MiB, 1e6, 1e7, 1e6, 64, 4096*4096 (u64), 256
        hex("00000001 40420f00 80969800 40420f00 40000000 0000000100000000 00010000"),
        // max_nodes 1e6, max_pending_bytes 64 MiB = 0x4000000 (u64),
        // max_sessions 256
        hex("40420f00 0000000400000000 00010000"),
    ]
    .concat();
    assert_bytes(&welcome, &expected);
    assert_eq!(codec::decode::<HandshakeReply>(&expected).unwrap(), welcome);
    assert_eq!(codec::encode(&Limits::default()).unwrap().len(), 48);
    assert_eq!(
        Limits::default(),
        Limits {
            max_frame_bytes: 16 * 1024 * 1024,
            max_structures: 1_000_000,
            max_elements_per_structure: 10_000_000,
            max_points_per_primitive: 1_000_000,
            max_workstations: 64,
            max_workstation_pixels: 4096 * 4096,
            max_execute_depth: 256,
            max_nodes: 1_000_000,
            max_pending_bytes: 64 * 1024 * 1024,
            max_sessions: 256,
        }
    );
}

#[test]
fn handshake_reply_refused() {
    let refused = HandshakeReply::Refused {
        error: PhigsError::new(ErrorCode::HANDSHAKE_REFUSED, "handshake", "no"),
    };
    // code 9003 = 0x232b
    let expected = [hex("01000000 2b230000"), string("handshake"), string("no")].concat();
    assert_bytes(&refused, &expected);
}

#[test]
fn a_whole_frame_is_length_then_body() {
    let mut out = Vec::new();
    frame::encode_frame(
        &ServerMessage::Reply {
            seq: 4,
            reply: Reply::Synced,
        },
        &mut out,
    )
    .unwrap();
    assert_eq!(
        to_hex(&out),
        to_hex(&hex("10000000 00000000 0400000000000000 00000000"))
    );
}

/// The hex dumps in `PROTOCOL.md` section 10 are what the crate encodes.
#[test]
fn protocol_md_examples_match_the_encoder() {
    let doc = include_str!("../PROTOCOL.md");
    let doc: String = doc.split_whitespace().collect::<Vec<_>>().join(" ");
    let frames: Vec<(&str, Vec<u8>)> = vec![
        (
            "hello",
            frame_bytes(&Hello {
                protocol_version: 1,
                token: Some("s3cret".to_owned()),
                client_name: "demo".to_owned(),
            }),
        ),
        (
            "welcome",
            frame_bytes(&HandshakeReply::Welcome(Welcome {
                server_version: "0.1.0".to_owned(),
                protocol_version: 1,
                session_id: 7,
                limits: Limits::default(),
            })),
        ),
        (
            "batch",
            frame_bytes(&ClientMessage::Batch(Batch {
                first_seq: 1,
                ops: vec![
                    Operation::OpenStructure { id: 1 },
                    Operation::Polyline3 {
                        points: Points3(vec![[0.0, 0.0, 0.0], [1.0, 0.5, -2.0]]),
                    },
                    Operation::CloseStructure,
                ],
            })),
        ),
        (
            "sync batch",
            frame_bytes(&ClientMessage::Batch(Batch {
                first_seq: 4,
                ops: vec![Operation::Sync],
            })),
        ),
        (
            "synced reply",
            frame_bytes(&ServerMessage::Reply {
                seq: 4,
                reply: Reply::Synced,
            }),
        ),
        (
            "inquiry batch",
            frame_bytes(&ClientMessage::Batch(Batch {
                first_seq: 5,
                ops: vec![
                    Operation::OpenStructure { id: 1 },
                    Operation::SetPolylineColour {
                        colour: GeneralColour::Rgb([1.0, 0.0, 0.0]),
                    },
                    Operation::InquireOpenStructure,
                ],
            })),
        ),
        (
            "open structure reply",
            frame_bytes(&ServerMessage::Reply {
                seq: 7,
                reply: Reply::OpenStructure { id: Some(1) },
            }),
        ),
        (
            "atomic batch",
            frame_bytes(&ClientMessage::AtomicBatch(Batch {
                first_seq: 8,
                ops: vec![
                    Operation::OpenStructure { id: 2 },
                    Operation::ExecuteStructure { id: 2 },
                    Operation::InquireOpenStructure,
                ],
            })),
        ),
        (
            "error",
            frame_bytes(&ServerMessage::Error {
                seq: 2,
                error: PhigsError::new(ErrorCode::NOT_STOP, "polyline3", "no open structure"),
            }),
        ),
    ];
    for (what, bytes) in frames {
        let dump = to_hex(&bytes);
        assert!(
            doc.contains(&dump),
            "PROTOCOL.md lacks the {what} frame as encoded: {dump}"
        );
    }
}

fn frame_bytes<T: serde::Serialize>(value: &T) -> Vec<u8> {
    let mut out = Vec::new();
    frame::encode_frame(value, &mut out).unwrap();
    out
}

/// Section 6 of `PROTOCOL.md` has a row for every operation, at its index.
#[test]
fn protocol_md_lists_every_operation_at_its_index() {
    let doc = include_str!("../PROTOCOL.md");
    for (op, _) in every_operation() {
        let row = format!("| {} | `{}` |", operation_index(&op), op.name());
        assert!(doc.contains(&row), "PROTOCOL.md lacks the row {row}");
    }
}

/// Section 7 of `PROTOCOL.md` has a row for every reply, at its index, with
/// its JSON name.
#[test]
fn protocol_md_lists_every_reply_at_its_index() {
    let doc = include_str!("../PROTOCOL.md");
    for (message, _) in every_reply() {
        let ServerMessage::Reply { reply, .. } = message else {
            continue;
        };
        let name = match serde_json::to_value(&reply).unwrap() {
            serde_json::Value::String(name) => name,
            serde_json::Value::Object(fields) => fields.keys().next().unwrap().clone(),
            other => panic!("unexpected JSON form {other}"),
        };
        let row = format!("| {} | `", reply_index(&reply));
        let line = doc
            .lines()
            .find(|line| line.starts_with(&row) && line.contains(&format!("(`{name}`)")));
        assert!(line.is_some(), "PROTOCOL.md lacks the reply row of {name}");
    }
}

#[test]
fn window_workstation_type_and_window_events() {
    let open = Operation::OpenWorkstation {
        id: 3,
        kind: WorkstationType::Window {
            width: 640,
            height: 480,
            title: "PHIGS".to_owned(),
        },
    };
    // index 0, id 3, WorkstationType 1 (window), 640 = 0x280, 480 = 0x1e0,
    // title: u64 length 5, then "PHIGS" = 50 48 49 47 53
    let expected = annotated_hex(
        "00000000 open_workstation
         03000000 id
         01000000 window
         80020000 width
         e0010000 height
         0500000000000000 title length
         5048494753 PHIGS",
    );
    assert_bytes(&open, &expected);
    assert_eq!(codec::decode::<Operation>(&expected).unwrap(), open);

    let resized = ServerMessage::Event(Event::WorkstationResized {
        workstation: 1,
        width: 800,
        height: 600,
    });
    // ServerMessage 3: event, Event 2: workstation_resized, 800 = 0x320,
    // 600 = 0x258
    let expected = hex("03000000 02000000 01000000 20030000 58020000");
    assert_bytes(&resized, &expected);
    assert_eq!(codec::decode::<ServerMessage>(&expected).unwrap(), resized);

    let closed = ServerMessage::Event(Event::WorkstationClosed { workstation: 7 });
    // ServerMessage 3: event, Event 3: workstation_closed
    let expected = hex("03000000 03000000 07000000");
    assert_bytes(&closed, &expected);
    assert_eq!(codec::decode::<ServerMessage>(&expected).unwrap(), closed);
}

#[test]
fn nodes_changed_events() {
    let edited = ServerMessage::Event(Event::NodesChanged {
        by: Some(7),
        nodes: vec![1, 3],
    });
    // ServerMessage 3: event, Event 4: nodes_changed, by Some (tag 01) the
    // u64 session 7, two nodes 1 and 3
    let expected = annotated_hex(
        "03000000 event
         04000000 nodes_changed
         01 0700000000000000 by
         0200000000000000 01000000 03000000 nodes",
    );
    assert_bytes(&edited, &expected);
    assert_eq!(codec::decode::<ServerMessage>(&expected).unwrap(), edited);

    let played = ServerMessage::Event(Event::NodesChanged {
        by: None,
        nodes: vec![2],
    });
    // by None (playback): the tag 00 alone
    let expected = hex("03000000 04000000 00 0100000000000000 02000000");
    assert_bytes(&played, &expected);
    assert_eq!(codec::decode::<ServerMessage>(&expected).unwrap(), played);
}

#[test]
fn an_atomic_batch_is_client_message_1() {
    let message = ClientMessage::AtomicBatch(Batch {
        first_seq: 8,
        ops: vec![
            Operation::OpenStructure { id: 2 },
            Operation::InquireOpenStructure,
            Operation::CloseStructure,
        ],
    });
    // ClientMessage 1, then a Batch exactly as in ClientMessage 0
    let expected = annotated_hex(
        "01000000 atomic_batch
         0800000000000000 first_seq 8
         0300000000000000 three operations
         02000000 02000000 open_structure 2
         2c000000 inquire_open_structure
         03000000 close_structure",
    );
    assert_bytes(&message, &expected);
    assert_eq!(codec::decode::<ClientMessage>(&expected).unwrap(), message);
}

#[test]
fn topics_and_workstation_changes_encode_as_index_then_fields() {
    for (topic, expected) in [
        (Topic::Structures, hex("00000000")),
        // Topic 1 with the structure identifier -2 = 0xfffffffe
        (Topic::Structure(-2), hex("01000000 feffffff")),
        (Topic::Nodes, hex("02000000")),
        (Topic::Workstations, hex("03000000")),
        (Topic::Input, hex("04000000")),
        (Topic::Sessions, hex("05000000")),
    ] {
        assert_bytes(&topic, &expected);
        assert_eq!(codec::decode::<Topic>(&expected).unwrap(), topic);
    }
    for (change, expected) in [
        (WorkstationChange::Opened, hex("00000000")),
        (WorkstationChange::Updated, hex("01000000")),
        // 1024 = 0x400, 768 = 0x300
        (
            WorkstationChange::Resized {
                width: 1024,
                height: 768,
            },
            hex("02000000 00040000 00030000"),
        ),
        (WorkstationChange::Closed, hex("03000000")),
    ] {
        assert_bytes(&change, &expected);
        assert_eq!(
            codec::decode::<WorkstationChange>(&expected).unwrap(),
            change
        );
    }
    assert!(codec::decode::<Topic>(&hex("06000000")).is_err());
    assert!(codec::decode::<WorkstationChange>(&hex("04000000")).is_err());
}

#[test]
fn session_structure_workstation_and_lag_events() {
    let events = [
        (
            Event::StructuresChanged {
                by: 3,
                changed: vec![1, 2],
                deleted: vec![9],
            },
            // Event 5: by u64 (no option: another session always caused
            // it), changed [1, 2], deleted [9]
            annotated_hex(
                "03000000 event
                 05000000 structures_changed
                 0300000000000000 by
                 0200000000000000 01000000 02000000 changed
                 0100000000000000 09000000 deleted",
            ),
        ),
        (
            Event::WorkstationChanged {
                by: Some(3),
                workstation: 1,
                change: WorkstationChange::Resized {
                    width: 800,
                    height: 600,
                },
            },
            // Event 6: by Some (tag 01) 3, workstation 1, WorkstationChange
            // 2 (resized) 800 = 0x320, 600 = 0x258
            hex("03000000 06000000 01 0300000000000000 01000000 02000000 20030000 58020000"),
        ),
        (
            Event::WorkstationChanged {
                by: None,
                workstation: 2,
                change: WorkstationChange::Closed,
            },
            // by None (the window's user): the tag 00 alone; change 3
            hex("03000000 06000000 00 02000000 03000000"),
        ),
        (
            Event::SessionJoined {
                session: 4,
                client_name: "viewer".to_owned(),
            },
            // Event 7: session 4, "viewer" = 76 69 65 77 65 72
            hex("03000000 07000000 0400000000000000 0600000000000000 766965776572"),
        ),
        (
            Event::SessionLeft { session: 4 },
            // Event 8
            hex("03000000 08000000 0400000000000000"),
        ),
        (
            Event::Lagged { coalesced: 513 },
            // Event 9: coalesced 513 = 0x201
            hex("03000000 09000000 0102000000000000"),
        ),
    ];
    for (event, expected) in events {
        let message = ServerMessage::Event(event);
        assert_bytes(&message, &expected);
        assert_eq!(codec::decode::<ServerMessage>(&expected).unwrap(), message);
    }
    // Event 10 does not exist.
    assert!(codec::decode::<ServerMessage>(&hex("03000000 0a000000")).is_err());
}
