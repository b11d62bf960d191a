//! The JSON script form of operations (serde_json on the same enum).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use phigs_protocol::{
    Aspect, AspectSource, Batch, ClipIndicator, ClipOperator, CompositionType, ConflictResolution,
    ControlFlag, DeferralMode, EditMode, ElementKind, ElementRef, FilterKind, GeneralColour,
    HalfSpace3, HorizontalAlignment, ImageFormat, InteriorStyle, Limits3, Matrix4,
    ModificationMode, NameFilter, Operation, PathOrder, Pattern, Points3, PolylineBundle,
    ReferenceFlag, RegenerationFlag, Reply, Representation, ReturnedValues, SearchDirection,
    ServerMessage, TableKind, VerticalAlignment, ViewRepresentation, WorkstationType,
};

fn parse(text: &str) -> Operation {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn parse_err(text: &str) -> String {
    match serde_json::from_str::<Operation>(text) {
        Ok(op) => panic!("{text} parsed as {op:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn operation_with_fields_is_a_one_key_object() {
    assert_eq!(
        parse(r#"{"open_structure": {"id": 1}}"#),
        Operation::OpenStructure { id: 1 }
    );
    assert_eq!(
        parse(r#"{"post_structure": {"workstation": 1, "structure": 7, "priority": 0.5}}"#),
        Operation::PostStructure {
            workstation: 1,
            structure: 7,
            priority: 0.5
        }
    );
    // Fields may come in any order.
    assert_eq!(
        parse(r#"{"post_structure": {"priority": 1, "structure": 2, "workstation": 3}}"#),
        Operation::PostStructure {
            workstation: 3,
            structure: 2,
            priority: 1.0
        }
    );
}

#[test]
fn operation_without_fields_is_a_string() {
    assert_eq!(parse(r#""close_structure""#), Operation::CloseStructure);
    assert_eq!(parse(r#""sync""#), Operation::Sync);
    assert_eq!(
        parse(r#""inquire_element_pointer""#),
        Operation::InquireElementPointer
    );
    assert_eq!(
        serde_json::to_string(&Operation::CloseStructure).unwrap(),
        r#""close_structure""#
    );
}

#[test]
fn points_are_nested_arrays() {
    let op = parse(r#"{"polyline3": {"points": [[0, 0, 0], [1, 0.5, -2]]}}"#);
    assert_eq!(
        op,
        Operation::Polyline3 {
            points: Points3(vec![[0.0, 0.0, 0.0], [1.0, 0.5, -2.0]])
        }
    );
    assert_eq!(
        serde_json::to_string(&op).unwrap(),
        r#"{"polyline3":{"points":[[0.0,0.0,0.0],[1.0,0.5,-2.0]]}}"#
    );
    assert_eq!(
        parse(r#"{"fill_area3": {"points": []}}"#),
        Operation::FillArea3 {
            points: Points3(vec![])
        }
    );
}

#[test]
fn matrix_is_four_rows_of_four() {
    let op = parse(
        r#"{"set_local_transformation3": {
            "matrix": [[1, 0, 0, 2], [0, 1, 0, 3], [0, 0, 1, 0], [0, 0, 0, 1]],
            "composition": "replace"}}"#,
    );
    assert_eq!(
        op,
        Operation::SetLocalTransformation3 {
            matrix: Matrix4::translation(2.0, 3.0, 0.0),
            composition: CompositionType::Replace
        }
    );
}

#[test]
fn nested_enums_and_colours() {
    assert_eq!(
        parse(
            r#"{"open_workstation": {"id": 1, "kind": {"offscreen": {"width": 640, "height": 480}}}}"#
        ),
        Operation::OpenWorkstation {
            id: 1,
            kind: WorkstationType::Offscreen {
                width: 640,
                height: 480
            }
        }
    );
    assert_eq!(
        parse(
            r#"{"open_workstation": {"id": 2, "kind": {"window": {"width": 320, "height": 200, "title": "robot"}}}}"#
        ),
        Operation::OpenWorkstation {
            id: 2,
            kind: WorkstationType::Window {
                width: 320,
                height: 200,
                title: "robot".to_owned()
            }
        }
    );
    assert_eq!(
        parse(r#"{"set_interior_style": {"style": "solid"}}"#),
        Operation::SetInteriorStyle {
            style: InteriorStyle::Solid
        }
    );
    assert_eq!(
        parse(
            r#"{"set_colour_representation": {"workstation": 1, "index": 2, "colour": [1, 0.5, 0]}}"#
        ),
        Operation::SetColourRepresentation {
            workstation: 1,
            index: 2,
            colour: [1.0, 0.5, 0.0]
        }
    );
}

#[test]
fn defaulted_fields_may_be_omitted() {
    assert_eq!(
        parse(r#"{"update_workstation": {"workstation": 1}}"#),
        Operation::UpdateWorkstation {
            workstation: 1,
            regeneration: RegenerationFlag::Perform
        }
    );
    assert_eq!(
        parse(r#"{"redraw_all_structures": {"workstation": 1}}"#),
        Operation::RedrawAllStructures {
            workstation: 1,
            control: ControlFlag::Always
        }
    );
    assert_eq!(
        parse(r#"{"fetch_image": {"workstation": 1}}"#),
        Operation::FetchImage {
            workstation: 1,
            format: ImageFormat::Png
        }
    );
    assert_eq!(
        parse(r#"{"fetch_image": {"workstation": 1, "format": "rgba8"}}"#),
        Operation::FetchImage {
            workstation: 1,
            format: ImageFormat::Rgba8
        }
    );
}

#[test]
fn unknown_operation_is_named() {
    let e = parse_err(r#"{"polyline": {"points": []}}"#);
    assert!(e.contains("unknown variant `polyline`"), "{e}");
    // The message lists what would have been accepted.
    assert!(e.contains("`polyline3`"), "{e}");
    let e = parse_err(r#""close_structures""#);
    assert!(e.contains("unknown variant `close_structures`"), "{e}");
}

#[test]
fn missing_field_is_named() {
    let e = parse_err(r#"{"open_structure": {}}"#);
    assert!(e.contains("missing field `id`"), "{e}");
    let e = parse_err(r#"{"post_structure": {"workstation": 1, "structure": 2}}"#);
    assert!(e.contains("missing field `priority`"), "{e}");
}

#[test]
fn wrong_types_are_named() {
    let e = parse_err(r#"{"open_structure": {"id": "one"}}"#);
    assert!(
        e.contains(r#"invalid type: string "one", expected i32"#),
        "{e}"
    );
    let e = parse_err(r#"{"open_structure": {"id": 1.5}}"#);
    assert!(e.contains("invalid type: floating point `1.5`"), "{e}");
    let e = parse_err(r#"{"open_structure": {"id": 3000000000}}"#);
    assert!(e.contains("3000000000"), "{e}");
    assert!(e.contains("i32"), "{e}");
    let e = parse_err(r#"{"set_interior_style": {"style": "filled"}}"#);
    assert!(e.contains("unknown variant `filled`"), "{e}");
    assert!(e.contains("`solid`"), "{e}");
}

#[test]
fn malformed_points_are_refused() {
    let e = parse_err(r#"{"polyline3": {"points": [[0, 0]]}}"#);
    assert!(e.contains("invalid length 2"), "{e}");
    let e = parse_err(r#"{"polyline3": {"points": [[0, 0, 0, 0]]}}"#);
    assert!(
        e.contains("trailing") || e.contains("invalid length"),
        "{e}"
    );
    let e = parse_err(r#"{"polyline3": {"points": [0, 0, 0]}}"#);
    assert!(e.contains("invalid type: integer `0`"), "{e}");
    // The blob form is for the binary wire only.
    let e = parse_err(r#"{"polyline3": {"points": "AAAA"}}"#);
    assert!(e.contains("invalid type: string"), "{e}");
}

#[test]
fn syntax_errors_give_a_position() {
    let err = serde_json::from_str::<Operation>("{\"open_structure\": {\"id\": 1}").unwrap_err();
    assert!(err.is_eof(), "{err}");
    let err =
        serde_json::from_str::<Operation>("{\"open_structure\":\n {\"id\": 1,}}").unwrap_err();
    assert!(err.is_syntax(), "{err}");
    assert_eq!(err.line(), 2, "{err}");
    assert!(err.to_string().contains("line 2"), "{err}");
}

#[test]
fn the_example_script_of_protocol_md_parses() {
    let doc = include_str!("../PROTOCOL.md");
    let start = doc.find("```json\n").expect("a json block") + "```json\n".len();
    let block = &doc[start..];
    let block = &block[..block.find("```").unwrap()];
    let ops: Vec<Operation> = block.lines().map(parse).collect();
    let names: Vec<&str> = ops.iter().map(Operation::name).collect();
    assert_eq!(
        names,
        [
            "open_workstation",
            "open_structure",
            "set_polyline_colour_index",
            "polyline3",
            "set_local_transformation3",
            "close_structure",
            "post_structure",
            "update_workstation",
            "fetch_image"
        ]
    );
    assert_eq!(
        ops[3],
        Operation::Polyline3 {
            points: Points3(vec![[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
        }
    );
}

#[test]
fn batches_and_server_messages_have_json_forms_too() {
    let batch: Batch = serde_json::from_str(
        r#"{"first_seq": 1, "ops": [{"open_structure": {"id": 1}}, "close_structure"]}"#,
    )
    .unwrap();
    assert_eq!(
        batch,
        Batch {
            first_seq: 1,
            ops: vec![
                Operation::OpenStructure { id: 1 },
                Operation::CloseStructure
            ]
        }
    );
    let synced = ServerMessage::Reply {
        seq: 4,
        reply: Reply::Synced,
    };
    assert_eq!(
        serde_json::to_string(&synced).unwrap(),
        r#"{"reply":{"seq":4,"reply":"synced"}}"#
    );
}

#[test]
fn structure_editing_functions() {
    assert_eq!(
        parse(r#"{"set_edit_mode": {"mode": "replace"}}"#),
        Operation::SetEditMode {
            mode: EditMode::Replace
        }
    );
    assert_eq!(
        parse(r#"{"set_element_pointer": {"position": 3}}"#),
        Operation::SetElementPointer { position: 3 }
    );
    assert_eq!(parse(r#""delete_element""#), Operation::DeleteElement);
    assert_eq!(
        parse(r#"{"delete_element_range": {"first": 2, "last": 5}}"#),
        Operation::DeleteElementRange { first: 2, last: 5 }
    );
    assert_eq!(
        parse(r#"{"label": {"label": 10}}"#),
        Operation::Label { label: 10 }
    );
    // Application data is an array of byte values in JSON.
    assert_eq!(
        parse(r#"{"application_data": {"data": [1, 2, 255]}}"#),
        Operation::ApplicationData {
            data: vec![1, 2, 255]
        }
    );
    assert_eq!(
        parse(r#"{"delete_structure_network": {"id": 1, "references": "keep"}}"#),
        Operation::DeleteStructureNetwork {
            id: 1,
            references: ReferenceFlag::Keep
        }
    );
    assert_eq!(
        parse(
            r#"{"inquire_paths_to_ancestors": {"structure": 4, "order": "top_first", "depth": 0}}"#
        ),
        Operation::InquirePathsToAncestors {
            structure: 4,
            order: PathOrder::TopFirst,
            depth: 0
        }
    );
    assert_eq!(
        parse(
            r#"{"element_search": {"structure": 1, "start": 0, "direction": "forward",
                "include": ["polyline3", "fill_area3"], "exclude": []}}"#
        ),
        Operation::ElementSearch {
            structure: 1,
            start: 0,
            direction: SearchDirection::Forward,
            include: vec![ElementKind::Polyline3, ElementKind::FillArea3],
            exclude: vec![]
        }
    );
}

#[test]
fn archive_functions() {
    assert_eq!(
        parse(r#"{"open_archive_file": {"id": 1, "path": "/tmp/robot.phar"}}"#),
        Operation::OpenArchiveFile {
            id: 1,
            path: "/tmp/robot.phar".to_owned()
        }
    );
    assert_eq!(
        parse(r#"{"archive_structures": {"archive": 1, "ids": [1, 2]}}"#),
        Operation::ArchiveStructures {
            archive: 1,
            ids: vec![1, 2]
        }
    );
    assert_eq!(
        parse(r#"{"set_conflict_resolution": {"archival": "update", "retrieval": "abandon"}}"#),
        Operation::SetConflictResolution {
            archival: ConflictResolution::Update,
            retrieval: ConflictResolution::Abandon
        }
    );
}

#[test]
fn general_colours_are_indirect_or_rgb() {
    assert_eq!(
        parse(r#"{"set_polyline_colour": {"colour": {"indirect": 3}}}"#),
        Operation::SetPolylineColour {
            colour: GeneralColour::Indirect(3)
        }
    );
    assert_eq!(
        parse(r#"{"set_interior_colour": {"colour": {"rgb": [1, 0, 0]}}}"#),
        Operation::SetInteriorColour {
            colour: GeneralColour::Rgb([1.0, 0.0, 0.0])
        }
    );
    assert_eq!(
        serde_json::to_string(&GeneralColour::Rgb([1.0, 0.5, 0.0])).unwrap(),
        r#"{"rgb":[1.0,0.5,0.0]}"#
    );
    let e = parse_err(r#"{"set_text_colour": {"colour": {"index": 3}}}"#);
    assert!(e.contains("unknown variant `index`"), "{e}");
    assert!(e.contains("`indirect`"), "{e}");
}

#[test]
fn attribute_functions() {
    assert_eq!(
        parse(r#"{"set_text_alignment": {"horizontal": "centre", "vertical": "half"}}"#),
        Operation::SetTextAlignment {
            horizontal: HorizontalAlignment::Centre,
            vertical: VerticalAlignment::Half
        }
    );
    assert_eq!(
        parse(r#"{"set_individual_asf": {"attribute": "edge_colour", "source": "bundled"}}"#),
        Operation::SetIndividualAsf {
            attribute: Aspect::EdgeColour,
            source: AspectSource::Bundled
        }
    );
    assert_eq!(
        parse(r#"{"add_names_to_set": {"names": [1, 7]}}"#),
        Operation::AddNamesToSet { names: vec![1, 7] }
    );
    assert_eq!(
        parse(
            r#"{"set_modelling_clipping_volume3": {"operator": "intersect",
                "half_spaces": [{"point": [0, 0, 0.5], "normal": [0, 0, -1]}]}}"#
        ),
        Operation::SetModellingClippingVolume3 {
            operator: ClipOperator::Intersect,
            half_spaces: vec![HalfSpace3 {
                point: [0.0, 0.0, 0.5],
                normal: [0.0, 0.0, -1.0]
            }]
        }
    );
    assert_eq!(
        parse(r#""restore_modelling_clipping_volume""#),
        Operation::RestoreModellingClippingVolume
    );
}

#[test]
fn bundle_representations_name_their_table() {
    assert_eq!(
        parse(
            r#"{"set_representation": {"workstation": 1, "index": 2, "representation":
                {"polyline": {"linetype": 2, "width": 1.5, "colour": {"indirect": 3}}}}}"#
        ),
        Operation::SetRepresentation {
            workstation: 1,
            index: 2,
            representation: Representation::Polyline(PolylineBundle {
                linetype: 2,
                width: 1.5,
                colour: GeneralColour::Indirect(3)
            })
        }
    );
    assert_eq!(
        parse(
            r#"{"set_representation": {"workstation": 1, "index": 1, "representation":
                {"pattern": {"width": 2, "height": 1, "colours": [1, 0]}}}}"#
        ),
        Operation::SetRepresentation {
            workstation: 1,
            index: 1,
            representation: Representation::Pattern(Pattern {
                width: 2,
                height: 1,
                colours: vec![1, 0]
            })
        }
    );
    // `returned` defaults to the values as set.
    assert_eq!(
        parse(r#"{"inquire_representation": {"workstation": 1, "table": "polyline", "index": 2}}"#),
        Operation::InquireRepresentation {
            workstation: 1,
            table: TableKind::Polyline,
            index: 2,
            returned: ReturnedValues::Set
        }
    );
}

#[test]
fn view_representation_and_workstation_transformation() {
    let op = parse(
        r#"{"set_view_representation3": {"workstation": 1, "index": 1, "representation": {
            "orientation": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
            "mapping": [[0.5, 0, 0, 0.25], [0, 0.5, 0, 0.25], [0, 0, 1, 0], [0, 0, 0, 1]],
            "clip_limits": {"x_min": 0.25, "x_max": 0.75, "y_min": 0.25, "y_max": 0.75,
                            "z_min": 0, "z_max": 1},
            "xy_clip": "clip", "back_clip": "no_clip", "front_clip": "clip"}}}"#,
    );
    let mut mapping = Matrix4::scaling(0.5, 0.5, 1.0);
    mapping.rows[0][3] = 0.25;
    mapping.rows[1][3] = 0.25;
    assert_eq!(
        op,
        Operation::SetViewRepresentation3 {
            workstation: 1,
            index: 1,
            representation: ViewRepresentation {
                orientation: Matrix4::IDENTITY,
                mapping,
                clip_limits: Limits3 {
                    x_min: 0.25,
                    x_max: 0.75,
                    y_min: 0.25,
                    y_max: 0.75,
                    z_min: 0.0,
                    z_max: 1.0
                },
                xy_clip: ClipIndicator::Clip,
                back_clip: ClipIndicator::NoClip,
                front_clip: ClipIndicator::Clip
            }
        }
    );
    assert_eq!(
        parse(
            r#"{"set_workstation_window3": {"workstation": 1, "window":
                {"x_min": 0, "x_max": 0.5, "y_min": 0, "y_max": 0.5, "z_min": 0, "z_max": 1}}}"#
        ),
        Operation::SetWorkstationWindow3 {
            workstation: 1,
            window: Limits3 {
                x_max: 0.5,
                y_max: 0.5,
                ..Limits3::UNIT
            }
        }
    );
    assert_eq!(
        parse(
            r#"{"set_filter": {"workstation": 1, "kind": "highlighting",
                "filter": {"inclusion": [1], "exclusion": []}}}"#
        ),
        Operation::SetFilter {
            workstation: 1,
            kind: FilterKind::Highlighting,
            filter: NameFilter {
                inclusion: vec![1],
                exclusion: vec![]
            }
        }
    );
    assert_eq!(
        parse(
            r#"{"set_display_update_state": {"workstation": 1, "deferral": "wait", "modification": "uqum"}}"#
        ),
        Operation::SetDisplayUpdateState {
            workstation: 1,
            deferral: DeferralMode::Wait,
            modification: ModificationMode::Uqum
        }
    );
}

#[test]
fn new_replies_have_json_forms() {
    assert_eq!(
        serde_json::to_string(&Reply::OpenStructure { id: None }).unwrap(),
        r#"{"open_structure":{"id":null}}"#
    );
    assert_eq!(
        serde_json::to_string(&Reply::ElementContent {
            element: Some(Operation::Label { label: 5 })
        })
        .unwrap(),
        r#"{"element_content":{"element":{"label":{"label":5}}}}"#
    );
    assert_eq!(
        serde_json::to_string(&Reply::Paths {
            paths: vec![vec![ElementRef {
                structure: 1,
                element: 2
            }]]
        })
        .unwrap(),
        r#"{"paths":{"paths":[[{"structure":1,"element":2}]]}}"#
    );
    assert_eq!(
        serde_json::to_string(&Reply::EditMode {
            mode: EditMode::Insert
        })
        .unwrap(),
        r#"{"edit_mode":{"mode":"insert"}}"#
    );
}

#[test]
fn plus_primitives_omit_absent_data() {
    use phigs_protocol::{FacetData, VertexData};
    // Absent colours and normals may be left out (they read as null).
    assert_eq!(
        parse(
            r#"{"fill_area3_data": {"facet_colour": [1, 0, 0],
                "vertices": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}}}"#
        ),
        Operation::FillArea3Data {
            facet_colour: Some([1.0, 0.0, 0.0]),
            facet_normal: None,
            vertices: VertexData {
                positions: Points3(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
                colours: None,
                normals: None,
            },
        }
    );
    assert_eq!(
        parse(
            r#"{"triangle_strip3_data": {"facets": {"colours": [[0, 1, 0]]},
                "vertices": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                             "colours": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}}"#
        ),
        Operation::TriangleStrip3Data {
            facets: FacetData {
                colours: Some(Points3(vec![[0.0, 1.0, 0.0]])),
                normals: None,
            },
            vertices: VertexData {
                positions: Points3(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
                colours: Some(Points3(vec![
                    [1.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0],
                    [0.0, 0.0, 1.0]
                ])),
                normals: None,
            },
        }
    );
    assert_eq!(
        parse(
            r#"{"non_uniform_b_spline_curve": {"order": 2, "knots": [0, 0, 1, 1],
                "control_points": [[0, 0, 0], [1, 1, 0]], "parameter_range": [0, 1]}}"#
        ),
        Operation::NonUniformBSplineCurve {
            order: 2,
            knots: vec![0.0, 0.0, 1.0, 1.0],
            control_points: Points3(vec![[0.0; 3], [1.0, 1.0, 0.0]]),
            weights: None,
            parameter_range: [0.0, 1.0],
        }
    );
    assert_eq!(
        parse(r#"{"set_interior_shading_method": {"method": "colour"}}"#),
        Operation::SetInteriorShadingMethod {
            method: phigs_protocol::ShadingMethod::Colour
        }
    );
}

#[test]
fn node_operations_in_scripts() {
    assert_eq!(
        parse(
            r#"{"node_create": {"id": 1, "father": 0, "name": "shoulder",
                "kind": {"joint": {"translational": false, "limits": [-1.5, 1.5]}},
                "initial": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]}}"#
        ),
        Operation::NodeCreate {
            id: 1,
            father: 0,
            name: "shoulder".into(),
            kind: phigs_protocol::NodeKindSpec::Joint {
                translational: false,
                limits: [-1.5, 1.5],
            },
            initial: phigs_protocol::Transform3::translation(0.0, 0.0, 0.5),
        }
    );
    assert_eq!(
        parse(
            r#"{"node_create": {"id": 2, "father": 1, "name": "", "kind": "neutral",
                "initial": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}"#
        ),
        Operation::NodeCreate {
            id: 2,
            father: 1,
            name: String::new(),
            kind: phigs_protocol::NodeKindSpec::Neutral,
            initial: phigs_protocol::Transform3::IDENTITY,
        }
    );
    assert_eq!(
        parse(r#"{"node_set_dofs": {"ids": [1, 2], "values": [0.5, -0.25]}}"#),
        Operation::NodeSetDofs {
            ids: vec![1, 2],
            values: vec![0.5, -0.25],
        }
    );
    assert_eq!(
        serde_json::to_string(&Reply::IkResult {
            converged: true,
            iterations: 4,
            position_error: 0.0,
            orientation_error: 0.0,
        })
        .unwrap(),
        r#"{"ik_result":{"converged":true,"iterations":4,"position_error":0.0,"orientation_error":0.0}}"#
    );
}

/// The camera and keyframe examples of `PROTOCOL.md` section 11, as
/// written there, and what they parse to.
#[test]
fn camera_and_keyframe_examples_of_protocol_md_parse() {
    use phigs_protocol::{
        CameraLookat, CameraProjection, CameraSpec, DofKey, KeyframeTrack, TcbSpec,
    };
    let doc = include_str!("../PROTOCOL.md");
    let camera = r#"{"node_set_camera": {"id": 6, "camera": {"projection": {"perspective": {"field_of_view": 0.8, "aspect": 1}}, "near": 0.5, "far": 20, "zoom": 1, "lookat": {"to": {"view_node": 2, "up": [0, 1, 0]}}}}}"#;
    let track = r#"{"node_keyframes_set": {"id": 1, "track": {"dof": {"keys": [{"time": 0, "value": 0}, {"time": 2, "value": 1.5, "tcb": {"tension": 0.5, "continuity": 0, "bias": 0}}]}}}}"#;
    for example in [camera, track] {
        assert!(doc.contains(example), "PROTOCOL.md lacks {example}");
    }
    assert_eq!(
        parse(camera),
        Operation::NodeSetCamera {
            id: 6,
            camera: CameraSpec {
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
            },
        }
    );
    // The first key's tcb is omitted: all 0, the Catmull-Rom spline.
    assert_eq!(
        parse(track),
        Operation::NodeKeyframesSet {
            id: 1,
            track: KeyframeTrack::Dof {
                keys: vec![
                    DofKey {
                        time: 0.0,
                        value: 0.0,
                        tcb: TcbSpec::default(),
                    },
                    DofKey {
                        time: 2.0,
                        value: 1.5,
                        tcb: TcbSpec {
                            tension: 0.5,
                            continuity: 0.0,
                            bias: 0.0,
                        },
                    },
                ],
            },
        }
    );
    assert_eq!(
        parse(r#"{"node_keyframes_set": {"id": 1, "track": "none"}}"#),
        Operation::NodeKeyframesSet {
            id: 1,
            track: KeyframeTrack::None,
        }
    );
}

#[test]
fn camera_lookat_modes_and_free_tracks_in_scripts() {
    use phigs_protocol::{
        CameraLookat, CameraProjection, FreeKey, KeyframeTrack, TcbSpec, Transform3,
    };
    assert_eq!(
        parse(
            r#"{"node_set_camera": {"id": 3, "camera": {
                "projection": {"parallel": {"window": [-2, 2, -1, 1]}},
                "near": -1, "far": 1, "zoom": 2, "lookat": "default"}}}"#
        ),
        Operation::NodeSetCamera {
            id: 3,
            camera: phigs_protocol::CameraSpec {
                projection: CameraProjection::Parallel {
                    window: [-2.0, 2.0, -1.0, 1.0],
                },
                near: -1.0,
                far: 1.0,
                zoom: 2.0,
                lookat: CameraLookat::Default,
            },
        }
    );
    let lookat: CameraLookat =
        serde_json::from_str(r#"{"from": {"view_node": 2, "azimuth": 0.5, "elevation": 0.25}}"#)
            .unwrap();
    assert_eq!(
        lookat,
        CameraLookat::From {
            view_node: 2,
            azimuth: 0.5,
            elevation: 0.25,
        }
    );
    let lookat: CameraLookat = serde_json::from_str(
        r#"{"bubble": {"view_node": 2, "azimuth": 0, "elevation": 0.5, "radius": 3}}"#,
    )
    .unwrap();
    assert_eq!(
        lookat,
        CameraLookat::Bubble {
            view_node: 2,
            azimuth: 0.0,
            elevation: 0.5,
            radius: 3.0,
        }
    );
    assert_eq!(
        parse(
            r#"{"node_keyframes_set": {"id": 4, "track": {"free": {"keys": [{"time": 1,
                "transform": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]}]}}}}"#
        ),
        Operation::NodeKeyframesSet {
            id: 4,
            track: KeyframeTrack::Free {
                keys: vec![FreeKey {
                    time: 1.0,
                    transform: Transform3::translation(0.0, 0.0, 0.5),
                    tcb: TcbSpec::default(),
                }],
            },
        }
    );
    // A transient transform of a FREE node, and a play at half speed.
    assert_eq!(
        parse(
            r#"{"node_transient_set_free": {"id": 4,
                "transform": [[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}"#
        ),
        Operation::NodeTransientSetFree {
            id: 4,
            transform: Transform3::translation(1.0, 0.0, 0.0),
        }
    );
    assert_eq!(
        parse(r#"{"node_play": {"rate": 0.5, "looped": true}}"#),
        Operation::NodePlay {
            rate: 0.5,
            looped: true,
        }
    );
    assert_eq!(parse(r#""node_end_step""#), Operation::NodeEndStep);
    assert_eq!(
        parse(r#""inquire_node_animation""#),
        Operation::InquireNodeAnimation
    );
}

#[test]
fn node_display_operations_in_scripts() {
    assert_eq!(
        parse(r#"{"post_node": {"workstation": 1, "node": 2, "priority": 0.5}}"#),
        Operation::PostNode {
            workstation: 1,
            node: 2,
            priority: 0.5,
        }
    );
    assert_eq!(
        parse(
            r#"{"set_node_transient_display": {"workstation": 1, "show": true,
                "colour": [1, 0.5, 0]}}"#
        ),
        Operation::SetNodeTransientDisplay {
            workstation: 1,
            show: true,
            colour: [1.0, 0.5, 0.0],
        }
    );
    assert_eq!(
        parse(r#"{"set_view_camera": {"workstation": 1, "view_index": 1, "camera": 6}}"#),
        Operation::SetViewCamera {
            workstation: 1,
            view_index: 1,
            camera: Some(6),
        }
    );
    // Unbinding: camera null.
    assert_eq!(
        parse(r#"{"set_view_camera": {"workstation": 1, "view_index": 1, "camera": null}}"#),
        Operation::SetViewCamera {
            workstation: 1,
            view_index: 1,
            camera: None,
        }
    );
}

#[test]
fn node_replies_and_events_have_json_forms() {
    use phigs_protocol::{Event, PostedNode, TransientSpec};
    assert_eq!(
        serde_json::to_string(&Reply::PostedNodes {
            nodes: vec![PostedNode {
                node: 2,
                priority: 0.5
            }]
        })
        .unwrap(),
        r#"{"posted_nodes":{"nodes":[{"node":2,"priority":0.5}]}}"#
    );
    assert_eq!(
        serde_json::to_string(&TransientSpec::Dof(0.25)).unwrap(),
        r#"{"dof":0.25}"#
    );
    assert_eq!(
        serde_json::to_string(&Event::NodesChanged {
            by: None,
            nodes: vec![1, 2]
        })
        .unwrap(),
        r#"{"nodes_changed":{"by":null,"nodes":[1,2]}}"#
    );
}

#[test]
fn session_operations_in_scripts() {
    use phigs_protocol::Topic;
    // A topic without data is its name; one structure is a one-key object.
    assert_eq!(
        parse(
            r#"{"subscribe": {"topics": ["structures", {"structure": 4}, "nodes", "sessions"]}}"#
        ),
        Operation::Subscribe {
            topics: vec![
                Topic::Structures,
                Topic::Structure(4),
                Topic::Nodes,
                Topic::Sessions
            ]
        }
    );
    assert_eq!(
        parse(r#"{"unsubscribe": {"topics": ["workstations", "input"]}}"#),
        Operation::Unsubscribe {
            topics: vec![Topic::Workstations, Topic::Input]
        }
    );
    assert_eq!(
        serde_json::to_string(&Operation::Subscribe {
            topics: vec![Topic::Structure(-1)]
        })
        .unwrap(),
        r#"{"subscribe":{"topics":[{"structure":-1}]}}"#
    );
    for (text, op) in [
        (r#""inquire_server_state""#, Operation::InquireServerState),
        (r#""inquire_sessions""#, Operation::InquireSessions),
        (r#""admin_snapshot""#, Operation::AdminSnapshot),
    ] {
        assert_eq!(parse(text), op);
        assert_eq!(serde_json::to_string(&op).unwrap(), text);
    }
    assert!(parse_err(r#"{"subscribe": {"topics": ["everything"]}}"#).contains("everything"));
    assert!(parse_err(r#"{"subscribe": {}}"#).contains("topics"));
}

#[test]
fn session_replies_and_events_have_json_forms() {
    use phigs_protocol::{ClientMessage, Event, SessionInfo, Topic, WorkstationChange};
    assert_eq!(
        serde_json::to_string(&ClientMessage::AtomicBatch(Batch {
            first_seq: 3,
            ops: vec![Operation::CloseStructure]
        }))
        .unwrap(),
        r#"{"atomic_batch":{"first_seq":3,"ops":["close_structure"]}}"#
    );
    assert_eq!(
        serde_json::to_string(&Reply::ServerState {
            operations: vec![
                Operation::OpenStructure { id: 1 },
                Operation::CloseStructure
            ]
        })
        .unwrap(),
        r#"{"server_state":{"operations":[{"open_structure":{"id":1}},"close_structure"]}}"#
    );
    assert_eq!(
        serde_json::to_string(&Reply::Sessions {
            sessions: vec![SessionInfo {
                session: 2,
                client_name: "viewer".to_owned(),
                open_structure: None,
                operations_applied: 7,
                pending_bytes: 0,
                topics: vec![Topic::Structure(3)],
            }]
        })
        .unwrap(),
        concat!(
            r#"{"sessions":{"sessions":[{"session":2,"client_name":"viewer","#,
            r#""open_structure":null,"operations_applied":7,"pending_bytes":0,"#,
            r#""topics":[{"structure":3}]}]}}"#
        )
    );
    assert_eq!(
        serde_json::to_string(&Reply::SnapshotWritten {
            operations: 12,
            bytes: 345
        })
        .unwrap(),
        r#"{"snapshot_written":{"operations":12,"bytes":345}}"#
    );
    for (event, text) in [
        (
            Event::StructuresChanged {
                by: 2,
                changed: vec![1],
                deleted: vec![],
            },
            r#"{"structures_changed":{"by":2,"changed":[1],"deleted":[]}}"#,
        ),
        (
            Event::WorkstationChanged {
                by: Some(2),
                workstation: 1,
                change: WorkstationChange::Updated,
            },
            r#"{"workstation_changed":{"by":2,"workstation":1,"change":"updated"}}"#,
        ),
        (
            Event::WorkstationChanged {
                by: None,
                workstation: 1,
                change: WorkstationChange::Resized {
                    width: 8,
                    height: 6,
                },
            },
            r#"{"workstation_changed":{"by":null,"workstation":1,"change":{"resized":{"width":8,"height":6}}}}"#,
        ),
        (
            Event::SessionJoined {
                session: 3,
                client_name: "ed".to_owned(),
            },
            r#"{"session_joined":{"session":3,"client_name":"ed"}}"#,
        ),
        (
            Event::SessionLeft { session: 3 },
            r#"{"session_left":{"session":3}}"#,
        ),
        (
            Event::Lagged { coalesced: 40 },
            r#"{"lagged":{"coalesced":40}}"#,
        ),
    ] {
        assert_eq!(serde_json::to_string(&event).unwrap(), text);
        assert_eq!(serde_json::from_str::<Event>(text).unwrap(), event);
    }
}
