//! The blocking PHIGS-style API: each method sends the operation of its
//! PHIGS function and decodes the reply it expects.
//!
//! Most tests talk to a stand-in server (`connect`) that records what it
//! receives and answers inquiries with replies chosen by the test, so the
//! client's mapping is checked exactly; the last ones talk to the real
//! server, in process, over the same protocol path.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::sync::mpsc;

use phigs_client::protocol::handshake::{HandshakeReply, Hello, Limits, Welcome};
use phigs_client::protocol::io::{read_message, write_message};
use phigs_client::protocol::{
    Aspect, AspectSource, Batch, ClientMessage, ClipIndicator, ClipOperator, ConflictResolution,
    DeferralMode, EdgeBundle, EdgeFlag, EditMode, ElementKind, ElementRef, ErrorCode, FilterKind,
    GeneralColour, HalfSpace3, HorizontalAlignment, InteriorBundle, InteriorStyle, Limits3,
    Matrix4, ModificationMode, NameFilter, Operation, PathOrder, Pattern, PhigsError,
    PolylineBundle, PolymarkerBundle, ReferenceFlag, RelativePriority, Reply, Representation,
    ReturnedValues, SearchDirection, ServerMessage, TableKind, TextBundle, TextPath, TextPrecision,
    VerticalAlignment, ViewRepresentation, VisualState, PROTOCOL_VERSION,
};
use phigs_client::protocol::{
    CameraLookat, CameraProjection, CameraSpec, DofKey, Event, KeyframeTrack, PostedNode, TcbSpec,
    Transform3, TransientSpec,
};
use phigs_client::protocol::{SessionInfo, Topic};
use phigs_client::util::{
    evaluate_view_mapping_matrix3, evaluate_view_orientation_matrix3, ProjectionType, ViewMapping3,
};
use phigs_client::{
    Answer, BlockingClient, Client, ClientError, ClientOptions, DisplayUpdateState, NodeAnimation,
    NodeDerivatives, NodeState, SnapshotWritten, ViewTableEntry, WorkstationTransformation3,
};
use tokio::io::{AsyncReadExt, AsyncWriteExt, BufReader, DuplexStream};

/// What the stand-in server answers to an operation: a reply or an error,
/// or nothing (an operation applied that expects no reply).
type Responder = dyn Fn(&Operation) -> Option<Result<Reply, PhigsError>> + Send;

/// The far end of a stand-in connection: the operations it received, and
/// the atomic batches among them.
struct Peer {
    received: mpsc::Receiver<Operation>,
    atomic: mpsc::Receiver<Batch>,
}

impl Peer {
    /// Syncs `phigs`, checks nothing failed, and returns every operation
    /// received since the last call, `sync` excluded.
    fn sent(&self, phigs: &mut BlockingClient) -> Vec<Operation> {
        assert_eq!(phigs.sync().unwrap(), vec![]);
        self.received.try_iter().collect()
    }
}

/// A blocking client connected to a stand-in server that answers every
/// inquiry with `answer`.
fn connect(
    answer: impl Fn(&Operation) -> Result<Reply, PhigsError> + Send + 'static,
) -> (BlockingClient, Peer) {
    connect_with_events(Vec::new(), answer)
}

/// As [`connect`], the stand-in sending `events` right after the handshake.
fn connect_with_events(
    events: Vec<Event>,
    answer: impl Fn(&Operation) -> Result<Reply, PhigsError> + Send + 'static,
) -> (BlockingClient, Peer) {
    connect_responding(events, move |op| op.expects_reply().then(|| answer(op)))
}

/// A blocking client connected to a stand-in server that answers every
/// operation with `respond`, sending `events` right after the handshake.
/// The stand-in applies atomic batches as the server does: after the first
/// refused operation, the others are not applied, and every operation of
/// the batch that expects a reply, other than the refused one, gets
/// `ROLLED_BACK`.
fn connect_responding(
    events: Vec<Event>,
    respond: impl Fn(&Operation) -> Option<Result<Reply, PhigsError>> + Send + 'static,
) -> (BlockingClient, Peer) {
    let (client_end, server_end) = tokio::io::duplex(1 << 20);
    let (record, received) = mpsc::channel();
    let (record_atomic, atomic) = mpsc::channel();
    std::thread::spawn(move || {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap();
        runtime.block_on(stand_in_server(
            server_end,
            events,
            (record, record_atomic),
            Box::new(respond),
        ));
    });
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let client = runtime
        .block_on(Client::over_stream(client_end, ClientOptions::default()))
        .unwrap();
    (
        BlockingClient::from_async(runtime, client),
        Peer { received, atomic },
    )
}

async fn stand_in_server(
    stream: DuplexStream,
    events: Vec<Event>,
    (record, record_atomic): (mpsc::Sender<Operation>, mpsc::Sender<Batch>),
    respond: Box<Responder>,
) {
    const MAX: usize = 1 << 20;
    let (reader, mut writer) = tokio::io::split(stream);
    let mut reader = BufReader::new(reader);
    let mut magic = [0u8; 8];
    reader.read_exact(&mut magic).await.unwrap();
    let _: Hello = read_message(&mut reader, MAX).await.unwrap().unwrap();
    let welcome = HandshakeReply::Welcome(Welcome {
        server_version: "stand-in".to_owned(),
        protocol_version: PROTOCOL_VERSION,
        session_id: 1,
        limits: Limits::default(),
    });
    write_message(&mut writer, &welcome).await.unwrap();
    for event in events {
        write_message(&mut writer, &ServerMessage::Event(event))
            .await
            .unwrap();
    }
    while let Ok(Some(message)) = read_message(&mut reader, MAX).await {
        let (batch, atomic) = match message {
            ClientMessage::Batch(batch) => (batch, false),
            ClientMessage::AtomicBatch(batch) => {
                record_atomic.send(batch.clone()).unwrap();
                (batch, true)
            }
        };
        let ops: Vec<(u64, Operation)> = (batch.first_seq..).zip(batch.ops).collect();
        let mut answers = Vec::new();
        let mut refused = None;
        for (seq, op) in &ops {
            let outcome = match op {
                Operation::Sync => Some(Ok(Reply::Synced)),
                op => respond(op),
            };
            if let Some(outcome) = outcome {
                if atomic && outcome.is_err() {
                    refused = Some((*seq, outcome));
                    break;
                }
                answers.push((*seq, outcome));
            }
        }
        if let Some((refused_seq, refusal)) = refused {
            answers = ops
                .iter()
                .filter(|(seq, op)| *seq != refused_seq && op.expects_reply())
                .map(|(seq, op)| {
                    let error = PhigsError::new(ErrorCode::ROLLED_BACK, op.name(), "not applied");
                    (*seq, Err(error))
                })
                .chain([(refused_seq, refusal)])
                .collect();
            answers.sort_by_key(|(seq, _)| *seq);
        }
        for (_, op) in ops {
            if op != Operation::Sync {
                record.send(op).unwrap();
            }
        }
        let answers = answers.into_iter().map(|(seq, outcome)| match outcome {
            Ok(reply) => ServerMessage::Reply { seq, reply },
            Err(error) => ServerMessage::Error { seq, error },
        });
        for message in answers {
            write_message(&mut writer, &message).await.unwrap();
        }
        writer.flush().await.unwrap();
    }
}

/// For tests that send no inquiries.
fn no_inquiries(op: &Operation) -> Result<Reply, PhigsError> {
    panic!("unexpected inquiry {op:?}")
}

#[test]
fn structure_editing_and_management_send_their_operations() {
    let (mut phigs, peer) = connect(no_inquiries);
    phigs.set_edit_mode(EditMode::Replace).unwrap();
    phigs.set_element_pointer(3).unwrap();
    phigs.offset_element_pointer(-1).unwrap();
    phigs.set_element_pointer_at_label(7).unwrap();
    phigs.label(7).unwrap();
    phigs.delete_element().unwrap();
    phigs.delete_element_range(2, 5).unwrap();
    phigs.delete_elements_between_labels(1, 2).unwrap();
    phigs.copy_all_elements_from_structure(4).unwrap();
    phigs.empty_structure(4).unwrap();
    phigs.application_data(&[1, 2, 3]).unwrap();
    phigs.delete_structure(5).unwrap();
    phigs
        .delete_structure_network(6, ReferenceFlag::Keep)
        .unwrap();
    phigs.delete_all_structures().unwrap();
    phigs.change_structure_identifier(1, 2).unwrap();
    phigs.change_structure_references(3, 4).unwrap();
    phigs
        .change_structure_identifier_and_references(5, 6)
        .unwrap();
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::SetEditMode {
                mode: EditMode::Replace
            },
            Operation::SetElementPointer { position: 3 },
            Operation::OffsetElementPointer { offset: -1 },
            Operation::SetElementPointerAtLabel { label: 7 },
            Operation::Label { label: 7 },
            Operation::DeleteElement,
            Operation::DeleteElementRange { first: 2, last: 5 },
            Operation::DeleteElementsBetweenLabels {
                first: 1,
                second: 2
            },
            Operation::CopyAllElementsFromStructure { id: 4 },
            Operation::EmptyStructure { id: 4 },
            Operation::ApplicationData {
                data: vec![1, 2, 3]
            },
            Operation::DeleteStructure { id: 5 },
            Operation::DeleteStructureNetwork {
                id: 6,
                references: ReferenceFlag::Keep
            },
            Operation::DeleteAllStructures,
            Operation::ChangeStructureIdentifier {
                original: 1,
                result: 2
            },
            Operation::ChangeStructureReferences {
                original: 3,
                result: 4
            },
            Operation::ChangeStructureIdentifierAndReferences {
                original: 5,
                result: 6
            },
        ]
    );
}

#[test]
fn structure_inquiries_decode_their_replies() {
    let path = vec![
        ElementRef {
            structure: 1,
            element: 2,
        },
        ElementRef {
            structure: 3,
            element: 0,
        },
    ];
    let paths = vec![path.clone()];
    let (mut phigs, peer) = connect({
        let (path, paths) = (path.clone(), paths.clone());
        move |op| {
            Ok(match op {
                Operation::InquireStructureIdentifiers => {
                    Reply::StructureIdentifiers { ids: vec![1, 3] }
                }
                Operation::InquireOpenStructure => Reply::OpenStructure { id: Some(3) },
                Operation::InquireEditMode => Reply::EditMode {
                    mode: EditMode::Replace,
                },
                Operation::InquireCurrentElementTypeAndSize
                | Operation::InquireElementTypeAndSize { .. } => Reply::ElementTypeAndSize {
                    kind: ElementKind::Label,
                    size: 4,
                },
                Operation::InquireCurrentElementContent => Reply::ElementContent { element: None },
                Operation::InquireElementContent { .. } => Reply::ElementContent {
                    element: Some(Operation::Label { label: 9 }),
                },
                Operation::InquirePathsToAncestors { .. }
                | Operation::InquirePathsToDescendants { .. } => Reply::Paths {
                    paths: paths.clone(),
                },
                Operation::ElementSearch { .. } => Reply::ElementSearch { found: Some(4) },
                Operation::IncrementalSpatialSearch3 { .. } => {
                    Reply::SpatialSearch { path: path.clone() }
                }
                other => panic!("unexpected {other:?}"),
            })
        }
    });
    assert_eq!(phigs.inquire_structure_identifiers().unwrap(), [1, 3]);
    assert_eq!(phigs.inquire_open_structure().unwrap(), Some(3));
    assert_eq!(phigs.inquire_edit_mode().unwrap(), EditMode::Replace);
    assert_eq!(
        phigs.inquire_current_element_type_and_size().unwrap(),
        (ElementKind::Label, 4)
    );
    assert_eq!(phigs.inquire_current_element_content().unwrap(), None);
    assert_eq!(
        phigs.inquire_element_type_and_size(1, 2).unwrap(),
        (ElementKind::Label, 4)
    );
    assert_eq!(
        phigs.inquire_element_content(1, 2).unwrap(),
        Some(Operation::Label { label: 9 })
    );
    assert_eq!(
        phigs
            .inquire_paths_to_ancestors(3, PathOrder::TopFirst, 0)
            .unwrap(),
        paths
    );
    assert_eq!(
        phigs
            .inquire_paths_to_descendants(1, PathOrder::BottomFirst, 2)
            .unwrap(),
        paths
    );
    let include = [ElementKind::Polyline3];
    let exclude = [ElementKind::Label];
    assert_eq!(
        phigs
            .element_search(1, 0, SearchDirection::Forward, &include, &exclude)
            .unwrap(),
        Some(4)
    );
    let everything = NameFilter {
        inclusion: vec![1],
        exclusion: vec![],
    };
    assert_eq!(
        phigs
            .incremental_spatial_search3(
                [0.5, 0.5, 0.0],
                0.1,
                &[],
                ClipIndicator::NoClip,
                1,
                &everything,
                &NameFilter::default(),
            )
            .unwrap(),
        path
    );
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::InquireStructureIdentifiers,
            Operation::InquireOpenStructure,
            Operation::InquireEditMode,
            Operation::InquireCurrentElementTypeAndSize,
            Operation::InquireCurrentElementContent,
            Operation::InquireElementTypeAndSize {
                structure: 1,
                element: 2
            },
            Operation::InquireElementContent {
                structure: 1,
                element: 2
            },
            Operation::InquirePathsToAncestors {
                structure: 3,
                order: PathOrder::TopFirst,
                depth: 0
            },
            Operation::InquirePathsToDescendants {
                structure: 1,
                order: PathOrder::BottomFirst,
                depth: 2
            },
            Operation::ElementSearch {
                structure: 1,
                start: 0,
                direction: SearchDirection::Forward,
                include: vec![ElementKind::Polyline3],
                exclude: vec![ElementKind::Label]
            },
            Operation::IncrementalSpatialSearch3 {
                reference: [0.5, 0.5, 0.0],
                distance: 0.1,
                start_path: vec![],
                clipping: ClipIndicator::NoClip,
                ceiling: 1,
                normal: everything,
                inverted: NameFilter::default()
            },
        ]
    );
}

#[test]
fn archive_functions_send_their_operations_and_decode_their_replies() {
    let paths = vec![vec![ElementRef {
        structure: 2,
        element: 1,
    }]];
    let (mut phigs, peer) = connect({
        let paths = paths.clone();
        move |op| {
            Ok(match op {
                Operation::RetrievePathsToAncestors { .. }
                | Operation::RetrievePathsToDescendants { .. } => Reply::Paths {
                    paths: paths.clone(),
                },
                Operation::RetrieveStructureIdentifiers { .. } => {
                    Reply::StructureIdentifiers { ids: vec![2, 5] }
                }
                Operation::InquireConflictResolution => Reply::ConflictResolution {
                    archival: ConflictResolution::Maintain,
                    retrieval: ConflictResolution::Update,
                },
                other => panic!("unexpected {other:?}"),
            })
        }
    });
    phigs.open_archive_file(1, "robot.phar").unwrap();
    phigs.archive_structures(1, &[2, 3]).unwrap();
    phigs.archive_structure_networks(1, &[4]).unwrap();
    phigs.archive_all_structures(1).unwrap();
    phigs.retrieve_structures(1, &[2]).unwrap();
    phigs.retrieve_structure_networks(1, &[]).unwrap();
    phigs.retrieve_all_structures(1).unwrap();
    assert_eq!(
        phigs
            .retrieve_paths_to_ancestors(1, 2, PathOrder::TopFirst, 0)
            .unwrap(),
        paths
    );
    assert_eq!(
        phigs
            .retrieve_paths_to_descendants(1, 2, PathOrder::BottomFirst, 1)
            .unwrap(),
        paths
    );
    assert_eq!(phigs.retrieve_structure_identifiers(1).unwrap(), [2, 5]);
    phigs.delete_structures_from_archive(1, &[5]).unwrap();
    phigs
        .delete_structure_networks_from_archive(1, &[6])
        .unwrap();
    phigs.delete_all_structures_from_archive(1).unwrap();
    phigs
        .set_conflict_resolution(ConflictResolution::Update, ConflictResolution::Abandon)
        .unwrap();
    assert_eq!(
        phigs.inquire_conflict_resolution().unwrap(),
        (ConflictResolution::Maintain, ConflictResolution::Update)
    );
    phigs.close_archive_file(1).unwrap();
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::OpenArchiveFile {
                id: 1,
                path: "robot.phar".to_owned()
            },
            Operation::ArchiveStructures {
                archive: 1,
                ids: vec![2, 3]
            },
            Operation::ArchiveStructureNetworks {
                archive: 1,
                ids: vec![4]
            },
            Operation::ArchiveAllStructures { archive: 1 },
            Operation::RetrieveStructures {
                archive: 1,
                ids: vec![2]
            },
            Operation::RetrieveStructureNetworks {
                archive: 1,
                ids: vec![]
            },
            Operation::RetrieveAllStructures { archive: 1 },
            Operation::RetrievePathsToAncestors {
                archive: 1,
                structure: 2,
                order: PathOrder::TopFirst,
                depth: 0
            },
            Operation::RetrievePathsToDescendants {
                archive: 1,
                structure: 2,
                order: PathOrder::BottomFirst,
                depth: 1
            },
            Operation::RetrieveStructureIdentifiers { archive: 1 },
            Operation::DeleteStructuresFromArchive {
                archive: 1,
                ids: vec![5]
            },
            Operation::DeleteStructureNetworksFromArchive {
                archive: 1,
                ids: vec![6]
            },
            Operation::DeleteAllStructuresFromArchive { archive: 1 },
            Operation::SetConflictResolution {
                archival: ConflictResolution::Update,
                retrieval: ConflictResolution::Abandon
            },
            Operation::InquireConflictResolution,
            Operation::CloseArchiveFile { id: 1 },
        ]
    );
}

#[test]
fn attribute_functions_send_their_elements() {
    let (mut phigs, peer) = connect(no_inquiries);
    let red = GeneralColour::Rgb([1.0, 0.0, 0.0]);
    let half_space = HalfSpace3 {
        point: [0.0, 0.0, 0.5],
        normal: [0.0, 0.0, -1.0],
    };
    phigs.set_linetype(2).unwrap();
    phigs.set_polyline_colour(red).unwrap();
    phigs
        .set_polymarker_colour(GeneralColour::Indirect(3))
        .unwrap();
    phigs.set_text_font(1).unwrap();
    phigs.set_text_precision(TextPrecision::Stroke).unwrap();
    phigs.set_character_expansion_factor(1.5).unwrap();
    phigs.set_character_spacing(0.25).unwrap();
    phigs.set_text_colour_index(4).unwrap();
    phigs.set_text_colour(red).unwrap();
    phigs.set_character_height(0.1).unwrap();
    phigs.set_character_up_vector([0.0, 1.0]).unwrap();
    phigs.set_text_path(TextPath::Up).unwrap();
    phigs
        .set_text_alignment(HorizontalAlignment::Centre, VerticalAlignment::Half)
        .unwrap();
    phigs.set_interior_style_index(2).unwrap();
    phigs.set_interior_colour(red).unwrap();
    phigs.set_edge_flag(EdgeFlag::On).unwrap();
    phigs.set_edgetype(3).unwrap();
    phigs.set_edgewidth_scale_factor(2.0).unwrap();
    phigs.set_edge_colour_index(5).unwrap();
    phigs.set_edge_colour(red).unwrap();
    phigs
        .set_individual_asf(Aspect::EdgeColour, AspectSource::Bundled)
        .unwrap();
    phigs.set_polyline_index(1).unwrap();
    phigs.set_polymarker_index(2).unwrap();
    phigs.set_text_index(3).unwrap();
    phigs.set_interior_index(4).unwrap();
    phigs.set_edge_index(5).unwrap();
    phigs.add_names_to_set(&[1, 2]).unwrap();
    phigs.remove_names_from_set(&[2]).unwrap();
    phigs.set_view_index(1).unwrap();
    phigs.set_hlhsr_identifier(1).unwrap();
    phigs.set_pick_identifier(42).unwrap();
    phigs
        .set_global_transformation3(Matrix4::translation(1.0, 2.0, 3.0))
        .unwrap();
    phigs
        .set_modelling_clipping_volume3(ClipOperator::Intersect, &[half_space])
        .unwrap();
    phigs
        .set_modelling_clipping_indicator(ClipIndicator::Clip)
        .unwrap();
    phigs.restore_modelling_clipping_volume().unwrap();
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::SetLinetype { linetype: 2 },
            Operation::SetPolylineColour { colour: red },
            Operation::SetPolymarkerColour {
                colour: GeneralColour::Indirect(3)
            },
            Operation::SetTextFont { font: 1 },
            Operation::SetTextPrecision {
                precision: TextPrecision::Stroke
            },
            Operation::SetCharacterExpansionFactor { factor: 1.5 },
            Operation::SetCharacterSpacing { spacing: 0.25 },
            Operation::SetTextColourIndex { index: 4 },
            Operation::SetTextColour { colour: red },
            Operation::SetCharacterHeight { height: 0.1 },
            Operation::SetCharacterUpVector { up: [0.0, 1.0] },
            Operation::SetTextPath { path: TextPath::Up },
            Operation::SetTextAlignment {
                horizontal: HorizontalAlignment::Centre,
                vertical: VerticalAlignment::Half
            },
            Operation::SetInteriorStyleIndex { index: 2 },
            Operation::SetInteriorColour { colour: red },
            Operation::SetEdgeFlag { flag: EdgeFlag::On },
            Operation::SetEdgetype { edgetype: 3 },
            Operation::SetEdgewidthScaleFactor { scale: 2.0 },
            Operation::SetEdgeColourIndex { index: 5 },
            Operation::SetEdgeColour { colour: red },
            Operation::SetIndividualAsf {
                attribute: Aspect::EdgeColour,
                source: AspectSource::Bundled
            },
            Operation::SetPolylineIndex { index: 1 },
            Operation::SetPolymarkerIndex { index: 2 },
            Operation::SetTextIndex { index: 3 },
            Operation::SetInteriorIndex { index: 4 },
            Operation::SetEdgeIndex { index: 5 },
            Operation::AddNamesToSet { names: vec![1, 2] },
            Operation::RemoveNamesFromSet { names: vec![2] },
            Operation::SetViewIndex { index: 1 },
            Operation::SetHlhsrIdentifier { id: 1 },
            Operation::SetPickIdentifier { id: 42 },
            Operation::SetGlobalTransformation3 {
                matrix: Matrix4::translation(1.0, 2.0, 3.0)
            },
            Operation::SetModellingClippingVolume3 {
                operator: ClipOperator::Intersect,
                half_spaces: vec![half_space]
            },
            Operation::SetModellingClippingIndicator {
                indicator: ClipIndicator::Clip
            },
            Operation::RestoreModellingClippingVolume,
        ]
    );
}

fn polyline_bundle() -> PolylineBundle {
    PolylineBundle {
        linetype: 2,
        width: 1.5,
        colour: GeneralColour::Indirect(3),
    }
}

fn polymarker_bundle() -> PolymarkerBundle {
    PolymarkerBundle {
        marker_type: 4,
        size: 2.0,
        colour: GeneralColour::Indirect(1),
    }
}

fn text_bundle() -> TextBundle {
    TextBundle {
        font: 1,
        precision: TextPrecision::Char,
        expansion: 1.0,
        spacing: 0.0,
        colour: GeneralColour::Indirect(1),
    }
}

fn interior_bundle() -> InteriorBundle {
    InteriorBundle {
        style: InteriorStyle::Solid,
        style_index: 1,
        colour: GeneralColour::Rgb([0.0, 1.0, 0.0]),
    }
}

fn edge_bundle() -> EdgeBundle {
    EdgeBundle {
        flag: EdgeFlag::On,
        edgetype: 1,
        width: 1.0,
        colour: GeneralColour::Indirect(2),
    }
}

fn pattern() -> Pattern {
    Pattern {
        width: 2,
        height: 1,
        colours: vec![1, 0],
    }
}

#[test]
fn table_functions_name_their_table() {
    let (mut phigs, peer) = connect(|op| {
        let Operation::InquireRepresentation { table, index, .. } = op else {
            panic!("unexpected {op:?}");
        };
        let representation = match table {
            TableKind::Polyline => Representation::Polyline(polyline_bundle()),
            TableKind::Polymarker => Representation::Polymarker(polymarker_bundle()),
            TableKind::Text => Representation::Text(text_bundle()),
            TableKind::Interior => Representation::Interior(interior_bundle()),
            TableKind::Edge => Representation::Edge(edge_bundle()),
            TableKind::Pattern => Representation::Pattern(pattern()),
            TableKind::Colour => Representation::Colour([0.5, 0.5, 1.0]),
            TableKind::View => panic!("views have their own inquiry"),
        };
        Ok(Reply::Representation {
            workstation: 1,
            index: *index,
            representation,
        })
    });
    phigs
        .set_polyline_representation(1, 2, &polyline_bundle())
        .unwrap();
    phigs
        .set_polymarker_representation(1, 2, &polymarker_bundle())
        .unwrap();
    phigs.set_text_representation(1, 2, &text_bundle()).unwrap();
    phigs
        .set_interior_representation(1, 2, &interior_bundle())
        .unwrap();
    phigs.set_edge_representation(1, 2, &edge_bundle()).unwrap();
    phigs.set_pattern_representation(1, 2, &pattern()).unwrap();
    let set = |representation| Operation::SetRepresentation {
        workstation: 1,
        index: 2,
        representation,
    };
    assert_eq!(
        peer.sent(&mut phigs),
        [
            set(Representation::Polyline(polyline_bundle())),
            set(Representation::Polymarker(polymarker_bundle())),
            set(Representation::Text(text_bundle())),
            set(Representation::Interior(interior_bundle())),
            set(Representation::Edge(edge_bundle())),
            set(Representation::Pattern(pattern())),
        ]
    );

    let set_values = ReturnedValues::Set;
    assert_eq!(
        phigs
            .inquire_polyline_representation(1, 2, set_values)
            .unwrap(),
        polyline_bundle()
    );
    assert_eq!(
        phigs
            .inquire_polymarker_representation(1, 2, set_values)
            .unwrap(),
        polymarker_bundle()
    );
    assert_eq!(
        phigs.inquire_text_representation(1, 2, set_values).unwrap(),
        text_bundle()
    );
    assert_eq!(
        phigs
            .inquire_interior_representation(1, 2, set_values)
            .unwrap(),
        interior_bundle()
    );
    assert_eq!(
        phigs.inquire_edge_representation(1, 2, set_values).unwrap(),
        edge_bundle()
    );
    assert_eq!(
        phigs
            .inquire_pattern_representation(1, 2, set_values)
            .unwrap(),
        pattern()
    );
    assert_eq!(
        phigs
            .inquire_colour_representation(1, 2, ReturnedValues::Realized)
            .unwrap(),
        [0.5, 0.5, 1.0]
    );
    let inquired = |table, returned| Operation::InquireRepresentation {
        workstation: 1,
        table,
        index: 2,
        returned,
    };
    assert_eq!(
        peer.sent(&mut phigs),
        [
            inquired(TableKind::Polyline, set_values),
            inquired(TableKind::Polymarker, set_values),
            inquired(TableKind::Text, set_values),
            inquired(TableKind::Interior, set_values),
            inquired(TableKind::Edge, set_values),
            inquired(TableKind::Pattern, set_values),
            inquired(TableKind::Colour, ReturnedValues::Realized),
        ]
    );
}

#[test]
fn an_entry_of_another_table_is_an_unexpected_reply() {
    let (mut phigs, _peer) = connect(|_| {
        Ok(Reply::Representation {
            workstation: 1,
            index: 1,
            representation: Representation::Colour([1.0, 1.0, 1.0]),
        })
    });
    let answer = phigs.inquire_polyline_representation(1, 1, ReturnedValues::Set);
    assert!(
        matches!(
            answer,
            Err(ClientError::UnexpectedReply("inquire_representation"))
        ),
        "{answer:?}"
    );
}

#[test]
fn workstation_functions_send_their_operations_and_decode_their_replies() {
    let view = ViewRepresentation {
        xy_clip: ClipIndicator::NoClip,
        ..ViewRepresentation::DEFAULT
    };
    let window = Limits3 {
        x_max: 0.5,
        ..Limits3::UNIT
    };
    let viewport = Limits3 {
        x_max: 640.0,
        y_max: 480.0,
        ..Limits3::UNIT
    };
    let filter = NameFilter {
        inclusion: vec![1],
        exclusion: vec![2],
    };
    let (mut phigs, peer) = connect({
        let filter = filter.clone();
        move |op| {
            Ok(match *op {
                Operation::InquireSetOfOpenWorkstations => {
                    Reply::WorkstationIdentifiers { ids: vec![1, 2] }
                }
                Operation::InquireDisplayUpdateState { workstation } => Reply::DisplayUpdateState {
                    workstation,
                    deferral: DeferralMode::Wait,
                    modification: ModificationMode::Uqum,
                    surface_empty: true,
                    visual_state: VisualState::Deferred,
                },
                Operation::InquireWorkstationTransformation3 { workstation } => {
                    Reply::WorkstationTransformation {
                        workstation,
                        update_pending: true,
                        requested_window: window,
                        current_window: Limits3::UNIT,
                        requested_viewport: viewport,
                        current_viewport: Limits3::UNIT,
                    }
                }
                Operation::InquireViewRepresentation { workstation, index } => {
                    Reply::ViewRepresentation {
                        workstation,
                        index,
                        update_pending: false,
                        current: view,
                        requested: ViewRepresentation::DEFAULT,
                    }
                }
                Operation::InquireDefinedIndices { workstation, table } => Reply::DefinedIndices {
                    workstation,
                    table,
                    indices: vec![table as i32],
                },
                Operation::InquireFilter { workstation, kind } => Reply::Filter {
                    workstation,
                    kind,
                    filter: filter.clone(),
                },
                Operation::InquireTraversalTrace { .. } => Reply::Trace {
                    workstation: 1,
                    text: "polyline3\n".to_owned(),
                },
                ref other => panic!("unexpected {other:?}"),
            })
        }
    });
    phigs.unpost_all_structures(1).unwrap();
    phigs.set_view_representation3(1, 1, &view).unwrap();
    phigs
        .set_view_transformation_input_priority(1, 1, 0, RelativePriority::Higher)
        .unwrap();
    phigs.set_workstation_window3(1, window).unwrap();
    phigs.set_workstation_viewport3(1, viewport).unwrap();
    phigs.set_highlighting_filter(1, &[1], &[2]).unwrap();
    phigs.set_invisibility_filter(1, &[3], &[]).unwrap();
    phigs
        .set_display_update_state(1, DeferralMode::Wait, ModificationMode::Uqum)
        .unwrap();
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::UnpostAllStructures { workstation: 1 },
            Operation::SetViewRepresentation3 {
                workstation: 1,
                index: 1,
                representation: view
            },
            Operation::SetViewTransformationInputPriority {
                workstation: 1,
                index: 1,
                reference: 0,
                priority: RelativePriority::Higher
            },
            Operation::SetWorkstationWindow3 {
                workstation: 1,
                window
            },
            Operation::SetWorkstationViewport3 {
                workstation: 1,
                viewport
            },
            Operation::SetFilter {
                workstation: 1,
                kind: FilterKind::Highlighting,
                filter: filter.clone()
            },
            Operation::SetFilter {
                workstation: 1,
                kind: FilterKind::Invisibility,
                filter: NameFilter {
                    inclusion: vec![3],
                    exclusion: vec![]
                }
            },
            Operation::SetDisplayUpdateState {
                workstation: 1,
                deferral: DeferralMode::Wait,
                modification: ModificationMode::Uqum
            },
        ]
    );

    assert_eq!(phigs.inquire_set_of_open_workstations().unwrap(), [1, 2]);
    assert_eq!(
        phigs.inquire_display_update_state(1).unwrap(),
        DisplayUpdateState {
            deferral: DeferralMode::Wait,
            modification: ModificationMode::Uqum,
            surface_empty: true,
            visual_state: VisualState::Deferred,
        }
    );
    assert_eq!(
        phigs.inquire_workstation_transformation3(1).unwrap(),
        WorkstationTransformation3 {
            update_pending: true,
            requested_window: window,
            current_window: Limits3::UNIT,
            requested_viewport: viewport,
            current_viewport: Limits3::UNIT,
        }
    );
    assert_eq!(
        phigs.inquire_view_representation(1, 1).unwrap(),
        ViewTableEntry {
            update_pending: false,
            current: view,
            requested: ViewRepresentation::DEFAULT,
        }
    );
    // The stand-in answers each table with its own index as the one entry.
    assert_eq!(phigs.inquire_list_of_polyline_indices(1).unwrap(), [0]);
    assert_eq!(phigs.inquire_list_of_polymarker_indices(1).unwrap(), [1]);
    assert_eq!(phigs.inquire_list_of_text_indices(1).unwrap(), [2]);
    assert_eq!(phigs.inquire_list_of_interior_indices(1).unwrap(), [3]);
    assert_eq!(phigs.inquire_list_of_edge_indices(1).unwrap(), [4]);
    assert_eq!(phigs.inquire_list_of_pattern_indices(1).unwrap(), [5]);
    assert_eq!(phigs.inquire_list_of_colour_indices(1).unwrap(), [6]);
    assert_eq!(phigs.inquire_list_of_view_indices(1).unwrap(), [7]);
    assert_eq!(phigs.inquire_highlighting_filter(1).unwrap(), filter);
    assert_eq!(phigs.inquire_invisibility_filter(2).unwrap(), filter);
    assert_eq!(phigs.inquire_traversal_trace(1).unwrap(), "polyline3\n");
    let tables = [
        TableKind::Polyline,
        TableKind::Polymarker,
        TableKind::Text,
        TableKind::Interior,
        TableKind::Edge,
        TableKind::Pattern,
        TableKind::Colour,
        TableKind::View,
    ];
    let expected: Vec<Operation> = [
        Operation::InquireSetOfOpenWorkstations,
        Operation::InquireDisplayUpdateState { workstation: 1 },
        Operation::InquireWorkstationTransformation3 { workstation: 1 },
        Operation::InquireViewRepresentation {
            workstation: 1,
            index: 1,
        },
    ]
    .into_iter()
    .chain(tables.map(|table| Operation::InquireDefinedIndices {
        workstation: 1,
        table,
    }))
    .chain([
        Operation::InquireFilter {
            workstation: 1,
            kind: FilterKind::Highlighting,
        },
        Operation::InquireFilter {
            workstation: 2,
            kind: FilterKind::Invisibility,
        },
        Operation::InquireTraversalTrace { workstation: 1 },
    ])
    .collect();
    assert_eq!(peer.sent(&mut phigs), expected);
}

#[test]
fn a_refused_inquiry_is_the_servers_error() {
    let (mut phigs, _peer) = connect(|op| {
        Err(PhigsError::new(
            ErrorCode::WS_NOT_OPEN,
            op.name(),
            "workstation 9 is not open",
        ))
    });
    match phigs.inquire_display_update_state(9) {
        Err(ClientError::Phigs(error)) => {
            assert_eq!(error.code, ErrorCode::WS_NOT_OPEN);
            assert_eq!(error.function, "inquire_display_update_state");
        }
        other => panic!("{other:?}"),
    }
}

/// The camera of the node tests: perspective, looking at node 2.
fn camera_spec() -> CameraSpec {
    CameraSpec {
        projection: CameraProjection::Perspective {
            field_of_view: 0.8,
            aspect: 1.0,
        },
        near: 0.5,
        far: 20.0,
        zoom: 1.0,
        lookat: CameraLookat::To {
            view_node: 2,
            up: [0.0, 1.0, 0.0],
        },
    }
}

#[test]
fn node_functions_send_their_operations() {
    let (mut phigs, peer) = connect(no_inquiries);
    let track = KeyframeTrack::Dof {
        keys: vec![DofKey {
            time: 1.0,
            value: 0.5,
            tcb: TcbSpec::default(),
        }],
    };
    let shift = Transform3::translation(1.0, 0.0, 0.0);
    phigs.node_share(5, 1, "leg2", 4, shift).unwrap();
    phigs.node_transient_set_free(3, shift).unwrap();
    phigs.node_set_camera(6, camera_spec()).unwrap();
    phigs.node_end_step().unwrap();
    phigs.node_keyframes_set(1, track.clone()).unwrap();
    phigs.node_play(2.0, true).unwrap();
    phigs.node_seek(0.5).unwrap();
    phigs.subscribe_node_events(true).unwrap();
    phigs.post_node(1, 5, 0.5).unwrap();
    phigs.unpost_node(1, 5).unwrap();
    phigs
        .set_node_transient_display(1, false, [0.0, 1.0, 0.0])
        .unwrap();
    phigs.set_view_camera(1, 2, Some(6)).unwrap();
    phigs.set_view_camera(1, 2, None).unwrap();
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::NodeShare {
                id: 5,
                father: 1,
                name: "leg2".to_owned(),
                shared: 4,
                initial: shift,
            },
            Operation::NodeTransientSetFree {
                id: 3,
                transform: shift
            },
            Operation::NodeSetCamera {
                id: 6,
                camera: camera_spec()
            },
            Operation::NodeEndStep,
            Operation::NodeKeyframesSet { id: 1, track },
            Operation::NodePlay {
                rate: 2.0,
                looped: true
            },
            Operation::NodeSeek { time: 0.5 },
            Operation::SubscribeNodeEvents { enabled: true },
            Operation::PostNode {
                workstation: 1,
                node: 5,
                priority: 0.5
            },
            Operation::UnpostNode {
                workstation: 1,
                node: 5
            },
            Operation::SetNodeTransientDisplay {
                workstation: 1,
                show: false,
                colour: [0.0, 1.0, 0.0]
            },
            Operation::SetViewCamera {
                workstation: 1,
                view_index: 2,
                camera: Some(6)
            },
            Operation::SetViewCamera {
                workstation: 1,
                view_index: 2,
                camera: None
            },
        ]
    );
}

#[test]
fn node_inquiries_decode_their_replies() {
    let (mut phigs, peer) = connect(|op| {
        Ok(match op {
            Operation::InquireNodeState { id: 6 } => Reply::NodeState {
                initial: Transform3::translation(0.0, 0.0, 5.0),
                variable: Some(Transform3::IDENTITY),
                transient: None,
                dock: Some(1),
                sharing: vec![6],
                camera: Some(camera_spec()),
                dof_history: None,
                has_track: false,
            },
            Operation::InquireNodeState { id: 1 } => Reply::NodeState {
                initial: Transform3::IDENTITY,
                variable: Some(Transform3::IDENTITY),
                transient: Some(TransientSpec::Dof(0.25)),
                dock: None,
                sharing: vec![],
                camera: None,
                dof_history: Some([0.5, 0.25, 0.0]),
                has_track: true,
            },
            Operation::InquireNodeDerivatives { id: 1, .. } => Reply::NodeDerivatives {
                first: 0.5,
                second: 0.0,
            },
            Operation::InquireNodeAnimation => Reply::NodeAnimation {
                time: 1.5,
                rate: 0.0,
                looped: false,
                range: Some([0.0, 2.0]),
                tracks: vec![1, 3],
            },
            Operation::InquirePostedNodes { workstation: 1 } => Reply::PostedNodes {
                nodes: vec![PostedNode {
                    node: 5,
                    priority: 0.5,
                }],
            },
            other => panic!("unexpected inquiry {other:?}"),
        })
    });
    assert_eq!(
        phigs.inquire_node_state(6).unwrap(),
        NodeState {
            initial: Transform3::translation(0.0, 0.0, 5.0),
            variable: Some(Transform3::IDENTITY),
            transient: None,
            dock: Some(1),
            sharing: vec![6],
            camera: Some(camera_spec()),
            dof_history: None,
            has_track: false,
        }
    );
    let joint = phigs.inquire_node_state(1).unwrap();
    assert_eq!(joint.transient, Some(TransientSpec::Dof(0.25)));
    assert_eq!(joint.dof_history, Some([0.5, 0.25, 0.0]));
    assert!(joint.has_track);
    assert_eq!(
        phigs.inquire_node_derivatives(1, 0.5).unwrap(),
        NodeDerivatives {
            first: 0.5,
            second: 0.0
        }
    );
    assert_eq!(
        phigs.inquire_node_animation().unwrap(),
        NodeAnimation {
            time: 1.5,
            rate: 0.0,
            looped: false,
            range: Some([0.0, 2.0]),
            tracks: vec![1, 3],
        }
    );
    assert_eq!(
        phigs.inquire_posted_nodes(1).unwrap(),
        [PostedNode {
            node: 5,
            priority: 0.5
        }]
    );
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::InquireNodeState { id: 6 },
            Operation::InquireNodeState { id: 1 },
            Operation::InquireNodeDerivatives {
                id: 1,
                time_step: 0.5
            },
            Operation::InquireNodeAnimation,
            Operation::InquirePostedNodes { workstation: 1 },
        ]
    );
}

#[test]
fn a_reply_of_another_kind_to_a_node_inquiry_is_unexpected() {
    let (mut phigs, _peer) = connect(|_| Ok(Reply::Synced));
    match phigs.inquire_node_animation() {
        Err(ClientError::UnexpectedReply(function)) => {
            assert_eq!(function, "inquire_node_animation");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn node_events_are_waited_for_or_taken() {
    let edited = Event::NodesChanged {
        by: Some(2),
        nodes: vec![1, 3],
    };
    let played = Event::NodesChanged {
        by: None,
        nodes: vec![4],
    };
    let (mut phigs, _peer) =
        connect_with_events(vec![edited.clone(), played.clone()], no_inquiries);
    phigs.subscribe_node_events(true).unwrap();
    // Nothing has been read yet: next_event reads until the first event.
    assert_eq!(phigs.next_event().unwrap(), edited);
    // The second comes in with the sync, which reads everything before
    // its reply.
    assert_eq!(phigs.sync().unwrap(), vec![]);
    assert_eq!(phigs.take_events(), [played]);
    assert_eq!(phigs.take_events(), []);
}

/// A blocking client of a real server started in process, CPU renderer.
fn real_server() -> BlockingClient {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let client = runtime.block_on(async {
        let server = phigs_server::Server::start(phigs_server::ServerConfig {
            backend: phigs_server::render::BackendChoice::Cpu,
            ..phigs_server::ServerConfig::default()
        })
        .unwrap();
        Client::over_stream(server.connect_in_process(), ClientOptions::default())
            .await
            .unwrap()
    });
    BlockingClient::from_async(runtime, client)
}

#[test]
fn structure_editing_against_the_real_server() {
    let mut phigs = real_server();
    phigs.open_structure(1).unwrap();
    for label in [10, 20, 30] {
        phigs.label(label).unwrap();
    }
    phigs.set_element_pointer(0).unwrap();
    phigs.set_element_pointer_at_label(20).unwrap();
    assert_eq!(phigs.inquire_element_pointer().unwrap(), 2);
    // Replacing the label at the pointer, 20.
    phigs.set_edit_mode(EditMode::Replace).unwrap();
    phigs.label(25).unwrap();
    assert_eq!(phigs.inquire_edit_mode().unwrap(), EditMode::Replace);
    assert_eq!(phigs.inquire_open_structure().unwrap(), Some(1));
    assert_eq!(
        phigs.inquire_current_element_content().unwrap(),
        Some(Operation::Label { label: 25 })
    );
    // Labels 10 and 25 go; 30 is left.
    phigs.delete_element_range(1, 2).unwrap();
    assert_eq!(
        phigs.inquire_element_content(1, 1).unwrap(),
        Some(Operation::Label { label: 30 })
    );
    phigs.close_structure().unwrap();
    assert_eq!(phigs.inquire_open_structure().unwrap(), None);
    assert_eq!(phigs.inquire_structure_identifiers().unwrap(), [1]);
    assert_eq!(phigs.sync().unwrap(), vec![]);
}

#[test]
fn a_view_from_the_utilities_round_trips_through_the_real_server() {
    let mut phigs = real_server();
    phigs.open_workstation(1, 64, 64).unwrap();
    let orientation =
        evaluate_view_orientation_matrix3([0.0; 3], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]).unwrap();
    let mapping = evaluate_view_mapping_matrix3(&ViewMapping3 {
        projection_type: ProjectionType::Perspective,
        projection_reference_point: [0.5, 0.5, 4.0],
        ..ViewMapping3::DEFAULT
    })
    .unwrap();
    let view = ViewRepresentation {
        orientation,
        mapping,
        ..ViewRepresentation::DEFAULT
    };
    phigs.set_view_representation3(1, 1, &view).unwrap();
    let entry = phigs.inquire_view_representation(1, 1).unwrap();
    assert_eq!(entry.requested, view);
    phigs
        .set_polyline_representation(1, 1, &polyline_bundle())
        .unwrap();
    assert_eq!(
        phigs
            .inquire_polyline_representation(1, 1, ReturnedValues::Set)
            .unwrap(),
        polyline_bundle()
    );
    assert_eq!(phigs.sync().unwrap(), vec![]);
}

#[test]
fn pick_functions_against_the_real_server() {
    use phigs_client::protocol::{EchoSwitch, Event, OperatingMode, PickStatus, PickStep};
    let mut phigs = real_server();
    phigs.open_workstation(1, 100, 100).unwrap();
    phigs.open_structure(1).unwrap();
    phigs.add_names_to_set(&[3]).unwrap();
    phigs.set_pick_identifier(7).unwrap();
    phigs.set_interior_style(InteriorStyle::Solid).unwrap();
    // Device 10..50 x 10..50 on the 100 x 100 surface.
    phigs
        .fill_area3(&[
            [0.1, 0.1, 0.0],
            [0.5, 0.1, 0.0],
            [0.5, 0.5, 0.0],
            [0.1, 0.5, 0.0],
        ])
        .unwrap();
    phigs.close_structure().unwrap();
    phigs.post_structure(1, 1, 0.0).unwrap();
    phigs.set_pick_filter(1, 1, &[3], &[]).unwrap();
    let picked = vec![PickStep {
        structure: 1,
        pick_id: 7,
        element: 4,
    }];
    assert_eq!(
        phigs.request_pick3(1, 1, [30.0, 30.0], 0.0, 0).unwrap(),
        (PickStatus::Ok, picked.clone())
    );
    assert_eq!(
        phigs.request_pick3(1, 1, [70.0, 30.0], 2.0, 0).unwrap(),
        (PickStatus::NoPick, vec![])
    );
    phigs
        .initialize_pick3(
            1,
            1,
            PickStatus::NoPick,
            &[],
            Limits3 {
                x_max: 100.0,
                y_max: 100.0,
                ..Limits3::UNIT
            },
            PathOrder::BottomFirst,
        )
        .unwrap();
    phigs
        .set_pick_mode(1, 1, OperatingMode::Sample, EchoSwitch::NoEcho)
        .unwrap();
    assert_eq!(
        phigs.sample_pick3(1, 1, [49.0, 11.0], 0.0, 1).unwrap(),
        (PickStatus::Ok, picked.clone())
    );
    let state = phigs.inquire_pick_device_state(1, 1).unwrap();
    assert_eq!(state.mode, OperatingMode::Sample);
    assert_eq!(state.echo, EchoSwitch::NoEcho);
    assert_eq!(state.order, PathOrder::BottomFirst);
    assert_eq!(state.filter.inclusion, [3]);
    phigs
        .set_pick_mode(1, 1, OperatingMode::Event, EchoSwitch::Echo)
        .unwrap();
    phigs.pick_input(1, 1, [20.0, 20.0], 0.0).unwrap();
    assert_eq!(phigs.sync().unwrap(), vec![]);
    assert_eq!(
        phigs.take_events(),
        vec![Event::Pick {
            workstation: 1,
            device: 1,
            status: PickStatus::Ok,
            path: picked,
        }]
    );
    match phigs.sample_pick3(1, 1, [20.0, 20.0], 0.0, 0) {
        Err(ClientError::Phigs(error)) => assert_eq!(error.code, ErrorCode::NOT_SAMPLE),
        other => panic!("sample_pick3 in EVENT mode: {other:?}"),
    }
}

/// Two blocking clients of one real server, which runs on a runtime of its
/// own (returned: the server lives as long as it).
fn two_real_clients() -> (tokio::runtime::Runtime, BlockingClient, BlockingClient) {
    let server_runtime = tokio::runtime::Runtime::new().unwrap();
    let streams = {
        let _inside = server_runtime.enter();
        let server = phigs_server::Server::start(phigs_server::ServerConfig {
            backend: phigs_server::render::BackendChoice::Cpu,
            ..phigs_server::ServerConfig::default()
        })
        .unwrap();
        [server.connect_in_process(), server.connect_in_process()]
    };
    let [first, second] = streams.map(|stream| {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .unwrap();
        let client = runtime
            .block_on(Client::over_stream(stream, ClientOptions::default()))
            .unwrap();
        BlockingClient::from_async(runtime, client)
    });
    (server_runtime, first, second)
}

#[test]
fn node_display_and_events_against_the_real_server() {
    use phigs_client::protocol::NodeKindSpec;
    let (_server, mut editor, mut watcher) = two_real_clients();
    watcher.subscribe_node_events(true).unwrap();
    assert_eq!(watcher.sync().unwrap(), vec![]);
    let shift = Transform3::translation(1.0, 0.0, 0.0);
    editor.open_workstation(1, 32, 32).unwrap();
    editor.open_structure(1).unwrap();
    editor.close_structure().unwrap();
    let joint = NodeKindSpec::Joint {
        translational: false,
        limits: [-1.0, 1.0],
    };
    editor
        .node_create(2, 0, "hip", joint, Transform3::IDENTITY)
        .unwrap();
    let figure = NodeKindSpec::Figure { structure: 1 };
    editor.node_create(3, 2, "leg", figure, shift).unwrap();
    editor
        .node_share(4, 2, "other_leg", 3, Transform3::IDENTITY)
        .unwrap();
    editor
        .node_create(5, 0, "eye", NodeKindSpec::Camera, Transform3::IDENTITY)
        .unwrap();
    editor.post_node(1, 2, 0.5).unwrap();
    assert_eq!(editor.sync().unwrap(), vec![]);
    assert_eq!(
        editor.inquire_posted_nodes(1).unwrap(),
        [PostedNode {
            node: 2,
            priority: 0.5
        }]
    );
    // Node 4 shares node 3's structure: both are listed, in creation order.
    assert_eq!(editor.inquire_node_state(4).unwrap().sharing, [3, 4]);
    // A FIGURE is not a CAMERA, and view 0 cannot be bound.
    editor.set_view_camera(1, 1, Some(3)).unwrap();
    editor.set_view_camera(1, 0, Some(5)).unwrap();
    let codes: Vec<ErrorCode> = editor
        .sync()
        .unwrap()
        .into_iter()
        .map(|answer| answer.outcome.unwrap_err().code)
        .collect();
    assert_eq!(codes, [ErrorCode::NOT_A_CAMERA, ErrorCode::VIEW_INDX_LT_1]);
    editor.set_view_camera(1, 1, Some(5)).unwrap();
    editor.node_set_dof(2, 0.5).unwrap();
    assert_eq!(editor.sync().unwrap(), vec![]);
    // The watcher saw one notice per editing batch of the editor: the
    // nodes it created, then the joint it turned.
    let by = Some(editor.as_async().welcome().session_id);
    assert_eq!(watcher.sync().unwrap(), vec![]);
    assert_eq!(
        watcher.take_events(),
        [
            Event::NodesChanged {
                by,
                nodes: vec![2, 3, 4, 5]
            },
            Event::NodesChanged { by, nodes: vec![2] },
        ]
    );
    // The editor itself gets none.
    assert_eq!(editor.take_events(), []);
}

#[test]
fn an_atomic_batch_is_one_frame_and_returns_its_answers() {
    let (mut phigs, peer) = connect(|op| match op {
        Operation::InquireOpenStructure => Ok(Reply::OpenStructure { id: Some(1) }),
        other => panic!("unexpected inquiry {other:?}"),
    });
    // Queued before the atomic batch: sent first, in a batch of its own.
    phigs.label(9).unwrap();
    let answers = phigs
        .atomic(|c| {
            c.open_structure(1)?;
            c.polyline3(&[[0.0; 3], [1.0, 1.0, 0.0]])?;
            c.send(Operation::InquireOpenStructure)?;
            c.close_structure()
        })
        .unwrap();
    // Seq 1 is the label; the batch has seqs 2 to 5, the inquiry 4.
    assert_eq!(
        answers,
        [Answer {
            seq: 4,
            outcome: Ok(Reply::OpenStructure { id: Some(1) })
        }]
    );
    let batch_ops = vec![
        Operation::OpenStructure { id: 1 },
        Operation::Polyline3 {
            points: [[0.0; 3], [1.0, 1.0, 0.0]][..].into(),
        },
        Operation::InquireOpenStructure,
        Operation::CloseStructure,
    ];
    assert_eq!(
        peer.atomic.try_iter().collect::<Vec<_>>(),
        [Batch {
            first_seq: 2,
            ops: batch_ops.clone()
        }]
    );
    let mut everything = vec![Operation::Label { label: 9 }];
    everything.extend(batch_ops);
    assert_eq!(peer.sent(&mut phigs), everything);
    // Numbering goes on after the batch, its sync (seq 6) and that of
    // `sent` (7).
    assert_eq!(phigs.send(Operation::Label { label: 1 }).unwrap(), 8);
}

#[test]
fn a_refused_atomic_batch_gives_the_refused_operations_error() {
    let refusal = PhigsError::new(ErrorCode::BAD_ARGUMENT, "label", "thirteen");
    let refused = refusal.clone();
    let (mut phigs, peer) = connect_responding(Vec::new(), move |op| match op {
        Operation::Label { label: 13 } => Some(Err(refused.clone())),
        Operation::InquireEditMode => Some(Ok(Reply::EditMode {
            mode: EditMode::Insert,
        })),
        Operation::InquireElementPointer => Some(Ok(Reply::ElementPointer { position: 2 })),
        _ => None,
    });
    let outcome = phigs.atomic(|c| {
        c.send(Operation::InquireEditMode)?;
        c.label(12)?;
        c.label(13)?;
        c.send(Operation::InquireElementPointer)?;
        Ok(())
    });
    match outcome {
        Err(ClientError::Phigs(error)) => assert_eq!(error, refusal),
        other => panic!("expected the label's error, got {other:?}"),
    }
    assert_eq!(peer.atomic.try_iter().count(), 1);
    // The ROLLED_BACK answers of the two inquiries were taken with it.
    assert_eq!(peer.sent(&mut phigs).len(), 4);
    assert_eq!(phigs.sync().unwrap(), vec![]);
    // The stand-in answers inquiries again once the batch is over.
    assert_eq!(phigs.inquire_element_pointer().unwrap(), 2);
}

#[test]
fn a_warning_does_not_refuse_an_atomic_batch() {
    let warning = PhigsError::new(ErrorCode::IGNORE_STRUCTS, "post_structure", "ignored");
    let given = warning.clone();
    // The stand-in sees an error and stops, as it would for a refusal; the
    // client tells the warning apart and reports the batch as committed.
    let (mut phigs, _peer) = connect_responding(Vec::new(), move |op| match op {
        Operation::DeleteStructure { id: 4 } => Some(Err(given.clone())),
        _ => None,
    });
    phigs.send(Operation::DeleteStructure { id: 5 }).unwrap();
    let answers = phigs
        .atomic(|c| c.send(Operation::DeleteStructure { id: 4 }).map(drop))
        .unwrap();
    assert_eq!(
        answers,
        [Answer {
            seq: 2,
            outcome: Err(warning)
        }]
    );
}

#[test]
fn nothing_waits_inside_an_atomic_batch_and_an_abandoned_one_sends_nothing() {
    let (mut phigs, peer) = connect(no_inquiries);
    for attempt in 0..3 {
        let outcome = phigs.atomic(|c| {
            c.open_structure(1)?;
            match attempt {
                0 => c.inquire_open_structure().map(drop),
                1 => c.sync().map(drop),
                _ => c.atomic(|_| Ok(())).map(drop),
            }
        });
        assert!(
            matches!(outcome, Err(ClientError::AtomicBatchOpen)),
            "{attempt}: {outcome:?}"
        );
    }
    // A failure of the closure's own is returned as it is.
    let outcome = phigs.atomic(|c| {
        c.label(1)?;
        Err(ClientError::UnexpectedReply("test"))
    });
    assert!(matches!(outcome, Err(ClientError::UnexpectedReply("test"))));
    // An empty batch sends nothing.
    assert_eq!(phigs.atomic(|_| Ok(())).unwrap(), vec![]);
    assert_eq!(peer.sent(&mut phigs), vec![]);
    assert_eq!(peer.atomic.try_iter().count(), 0);
    // Nothing was numbered: the abandoned batches gave their numbers back
    // (seq 1 is the sync of the empty batch, 2 that of `sent`).
    assert_eq!(phigs.send(Operation::Label { label: 1 }).unwrap(), 3);
    // send_atomic sends without waiting; sync collects what it caused.
    assert_eq!(
        phigs
            .send_atomic([Operation::Label { label: 2 }, Operation::Label { label: 3 }])
            .unwrap(),
        4..6
    );
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::Label { label: 1 },
            Operation::Label { label: 2 },
            Operation::Label { label: 3 }
        ]
    );
    assert_eq!(
        peer.atomic.try_iter().collect::<Vec<_>>(),
        [Batch {
            first_seq: 4,
            ops: vec![Operation::Label { label: 2 }, Operation::Label { label: 3 }]
        }]
    );
}

#[test]
fn session_functions_send_their_operations_and_decode_their_replies() {
    let sessions = vec![SessionInfo {
        session: 1,
        client_name: "phigs-client".to_owned(),
        open_structure: Some(3),
        operations_applied: 12,
        pending_bytes: 0,
        topics: vec![Topic::Structure(3)],
    }];
    let listed = sessions.clone();
    let (mut phigs, peer) = connect(move |op| match op {
        Operation::InquireServerState => Ok(Reply::ServerState {
            operations: vec![
                Operation::OpenStructure { id: 3 },
                Operation::CloseStructure,
            ],
        }),
        Operation::InquireSessions => Ok(Reply::Sessions {
            sessions: listed.clone(),
        }),
        Operation::AdminSnapshot => Ok(Reply::SnapshotWritten {
            operations: 2,
            bytes: 40,
        }),
        other => panic!("unexpected inquiry {other:?}"),
    });
    phigs
        .subscribe(&[Topic::Structures, Topic::Structure(3), Topic::Sessions])
        .unwrap();
    phigs.unsubscribe(&[Topic::Structures]).unwrap();
    assert_eq!(
        phigs.inquire_server_state().unwrap(),
        [
            Operation::OpenStructure { id: 3 },
            Operation::CloseStructure
        ]
    );
    assert_eq!(phigs.inquire_sessions().unwrap(), sessions);
    assert_eq!(
        phigs.admin_snapshot().unwrap(),
        SnapshotWritten {
            operations: 2,
            bytes: 40
        }
    );
    assert_eq!(
        peer.sent(&mut phigs),
        [
            Operation::Subscribe {
                topics: vec![Topic::Structures, Topic::Structure(3), Topic::Sessions]
            },
            Operation::Unsubscribe {
                topics: vec![Topic::Structures]
            },
            Operation::InquireServerState,
            Operation::InquireSessions,
            Operation::AdminSnapshot,
        ]
    );
}

#[test]
fn a_snapshot_without_a_state_directory_is_refused() {
    let (mut phigs, _peer) = connect(|op| match op {
        Operation::AdminSnapshot => Err(PhigsError::new(
            ErrorCode::NO_STATE_DIR,
            "admin_snapshot",
            "no --state-dir",
        )),
        Operation::InquireSessions => Ok(Reply::Synced),
        other => panic!("unexpected inquiry {other:?}"),
    });
    match phigs.admin_snapshot() {
        Err(ClientError::Phigs(error)) => assert_eq!(error.code, ErrorCode::NO_STATE_DIR),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        phigs.inquire_sessions(),
        Err(ClientError::UnexpectedReply("inquire_sessions"))
    ));
}

#[test]
fn session_events_are_taken_like_any_other() {
    let joined = Event::SessionJoined {
        session: 2,
        client_name: "viewer".to_owned(),
    };
    let changed = Event::StructuresChanged {
        by: 2,
        changed: vec![1],
        deleted: vec![],
    };
    let lagged = Event::Lagged { coalesced: 3 };
    let (mut phigs, _peer) = connect_with_events(
        vec![joined.clone(), lagged.clone(), changed.clone()],
        no_inquiries,
    );
    phigs.subscribe(&[Topic::Sessions]).unwrap();
    assert_eq!(phigs.next_event().unwrap(), joined);
    assert_eq!(phigs.sync().unwrap(), vec![]);
    assert_eq!(phigs.take_events(), [lagged, changed]);
}

#[test]
fn atomic_batches_and_subscriptions_against_the_real_server() {
    let (_server, mut editor, mut watcher) = two_real_clients();
    watcher
        .subscribe(&[Topic::Structures, Topic::Sessions])
        .unwrap();
    assert_eq!(watcher.sync().unwrap(), vec![]);
    let editor_id = editor.as_async().welcome().session_id;
    let watcher_id = watcher.as_async().welcome().session_id;
    // A structure executing itself makes the network cyclic: the batch is
    // undone, structure 1 was never created and nothing is open.
    let outcome = editor.atomic(|c| {
        c.open_structure(1)?;
        c.label(5)?;
        c.execute_structure(1)?;
        c.send(Operation::InquireOpenStructure).map(drop)
    });
    match outcome {
        Err(ClientError::Phigs(error)) => {
            assert_eq!(error.code, ErrorCode::CYCLIC_NETWORK, "{error}")
        }
        other => panic!("expected CYCLIC_NETWORK, got {other:?}"),
    }
    assert_eq!(editor.inquire_open_structure().unwrap(), None);
    assert_eq!(
        editor.inquire_structure_identifiers().unwrap(),
        Vec::<i32>::new()
    );
    // The same without the cycle commits; its inquiry sees the batch's
    // own state.
    let answers = editor
        .atomic(|c| {
            c.open_structure(1)?;
            c.label(5)?;
            c.send(Operation::InquireOpenStructure)?;
            c.close_structure()
        })
        .unwrap();
    assert_eq!(answers.len(), 1);
    assert_eq!(answers[0].outcome, Ok(Reply::OpenStructure { id: Some(1) }));
    assert_eq!(
        editor.inquire_element_content(1, 1).unwrap(),
        Some(Operation::Label { label: 5 })
    );
    // The watcher heard of the committed batch only.
    assert_eq!(watcher.sync().unwrap(), vec![]);
    assert_eq!(
        watcher.take_events(),
        [Event::StructuresChanged {
            by: editor_id,
            changed: vec![1],
            deleted: vec![],
        }]
    );
    let sessions = watcher.inquire_sessions().unwrap();
    let ids: Vec<u64> = sessions.iter().map(|s| s.session).collect();
    let mut expected = vec![editor_id, watcher_id];
    expected.sort_unstable();
    assert_eq!(ids, expected);
    let me = sessions.iter().find(|s| s.session == watcher_id).unwrap();
    assert_eq!(me.open_structure, None);
    assert!(me.topics.contains(&Topic::Structures), "{me:?}");
    assert!(me.topics.contains(&Topic::Sessions), "{me:?}");
    // Without --state-dir there is nothing to snapshot.
    match editor.admin_snapshot() {
        Err(ClientError::Phigs(error)) => assert_eq!(error.code, ErrorCode::NO_STATE_DIR),
        other => panic!("{other:?}"),
    }
}
