//! Reader unit tests: one or more per entity family, and malformed input
//! with the exact line and column of the error.

use std::path::Path;

use super::ast::*;
use super::*;

fn geometry(body: &str) -> Vec<Entity> {
    let source = format!("begin_structure 1;\n{body}\nend_structure;\n");
    match parse_geometry_file(Path::new("test.geo"), source.as_bytes()) {
        Ok((file, _)) => file
            .structures
            .into_iter()
            .flat_map(|structure| structure.body)
            .map(|statement| statement.entity)
            .collect(),
        Err(error) => panic!("{error}"),
    }
}

fn one(body: &str) -> Entity {
    let mut entities = geometry(body);
    assert_eq!(entities.len(), 1, "{entities:?}");
    entities.remove(0)
}

fn verb(source: &str) -> VerbFile {
    match parse_verb_file(Path::new("test.vrb"), source.as_bytes()) {
        Ok((file, _)) => file,
        Err(error) => panic!("{error}"),
    }
}

fn verb_statement(source: &str) -> Entity {
    match verb(source).items.into_iter().next() {
        Some(VerbItem::Statement(statement)) => statement.entity,
        other => panic!("{other:?}"),
    }
}

fn geometry_error(source: &str) -> BifError {
    match parse_geometry_file(Path::new("bad.geo"), source.as_bytes()) {
        Ok(file) => panic!("parsed: {file:?}"),
        Err(error) => error,
    }
}

fn verb_error(source: &str) -> BifError {
    match parse_verb_file(Path::new("bad.vrb"), source.as_bytes()) {
        Ok(file) => panic!("parsed: {file:?}"),
        Err(error) => error,
    }
}

fn at(error: &BifError) -> (u32, u32) {
    (error.line(), error.column())
}

#[test]
fn structures_and_references() {
    let source = "% lib %\nBegin_Structure 5;\n  Execute_structure 6;\n  CALL_STRUCTURE 7 ;\n  label 3;\nEnd_Structure % 5 %;\nbegin_structure 5; end_structure;";
    let file = match parse_geometry_file(Path::new("s.geo"), source.as_bytes()) {
        Ok((file, _)) => file,
        Err(error) => panic!("{error}"),
    };
    assert_eq!(file.structures.len(), 2);
    assert_eq!(file.structures[0].id, 5);
    assert_eq!(file.structures[0].at, Position { line: 2, column: 1 });
    let entities: Vec<_> = file.structures[0]
        .body
        .iter()
        .map(|s| s.entity.clone())
        .collect();
    assert_eq!(
        entities,
        vec![
            Entity::ExecuteStructure(6),
            Entity::CallStructure(7),
            Entity::Label(3)
        ]
    );
    assert_eq!(
        file.structures[0].body[1].at,
        Position { line: 4, column: 3 }
    );
}

#[test]
fn primitives_with_optional_data() {
    assert_eq!(
        one("marker 1 2 3 4;"),
        Entity::Marker(vec![[1.0, 2.0], [3.0, 4.0]])
    );
    assert_eq!(
        one("line 0 0 .5 1.;"),
        Entity::Line(vec![[0.0, 0.0], [0.5, 1.0]])
    );
    let Entity::Polygon3(polygon) = one(
        "polygon3 0 0 0 1 0 0 0 1 0 facet_normals { 0 0 1 } vertex_colors { 1 0 0 0 1 0 0 0 1 };",
    ) else {
        panic!("not a polygon3");
    };
    assert_eq!(polygon.points.len(), 3);
    assert_eq!(polygon.data.facet_normals, Some(vec![[0.0, 0.0, 1.0]]));
    assert_eq!(polygon.data.vertex_colours.as_ref().map(Vec::len), Some(3));
    let Entity::FillAreaSet3(set) =
        one("fill_area_set3 { 0 0 0 1 0 0 0 1 0 } { .1 .1 0 .2 .1 0 .1 .2 0 } vertex_color_indices { { 1 2 3 } { 4 5 6 } } facet_colors { 1 1 0 };")
    else {
        panic!("not a fill area set 3");
    };
    assert_eq!(set.contours.len(), 2);
    assert_eq!(
        set.data.vertex_colour_indices,
        Some(vec![vec![1, 2, 3], vec![4, 5, 6]])
    );
    assert_eq!(set.data.facet_colour, Some([1.0, 1.0, 0.0]));
    let Entity::QuadMesh3(mesh) =
        one("quad_mesh3 2 2 0 0 0 1 0 0 0 1 0 1 1 0 facet_color_indices { 3 };")
    else {
        panic!("not a quad mesh");
    };
    assert_eq!((mesh.rows, mesh.columns, mesh.points.len()), (2, 2, 4));
    let Entity::IndexPolygons3(index) =
        one("index_polygons3 0 0 0 1 0 0 0 1 0 facet_connectivity { { 0 1 2 } } edge_visibility { { 1 0 1 } };")
    else {
        panic!("not index polygons");
    };
    assert_eq!(index.facets, vec![vec![0, 1, 2]]);
    assert_eq!(index.data.edge_visibility, Some(vec![vec![1, 0, 1]]));
    let Entity::Line3(line) = one("line3 0 0 0 1 1 1 vertex_colors { 1 0 0 0 0 1 };") else {
        panic!("not a line3");
    };
    assert_eq!(
        line.data.vertex_colours,
        Some(vec![[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    );
    assert!(matches!(
        one("triangle3 0 0 0 1 0 0 0 1 0;"),
        Entity::Triangle3(_)
    ));
    assert!(matches!(
        one("non_uniform_bspline_surface non_rational 2 2 2 2 -1 -1 0 1 -1 0 -1 1 0 1 1 0;"),
        Entity::NonUniformBsplineSurface(NurbsSurface { u_count: 2, .. })
    ));
}

#[test]
fn a_repeated_optional_group_is_a_warning_and_ignored() {
    let source = "begin_structure 1;\npolygon3 0 0 0 1 0 0 0 1 0 facet_colors { 1 0 0 } facet_colors { 0 1 0 };\nend_structure;";
    let Ok((file, warnings)) = parse_geometry_file(Path::new("w.geo"), source.as_bytes()) else {
        panic!("did not parse");
    };
    assert_eq!(warnings.len(), 1);
    assert_eq!(
        warnings[0].at,
        Position {
            line: 2,
            column: 51
        }
    );
    let Entity::Polygon3(polygon) = &file.structures[0].body[0].entity else {
        panic!("not a polygon3");
    };
    assert_eq!(polygon.data.facet_colours, Some(vec![[1.0, 0.0, 0.0]]));
}

#[test]
fn generated_spheres_and_circles() {
    assert_eq!(
        one("gen_sphere3 10 8 exact radius { 2.5 } center { 1 2 3 };"),
        Entity::GenSphere3(GenSphere3 {
            longitudes: 10,
            latitudes: 8,
            exact: true,
            centre: Some([1.0, 2.0, 3.0]),
            radius: Some(2.5),
            scale_factors: None,
        })
    );
    assert_eq!(
        one("gen_circle 12 center { .5 .5 };"),
        Entity::GenCircle(GenCircle {
            vertices: 12,
            exact: false,
            centre: Some([0.5, 0.5]),
            radius: None,
        })
    );
    assert!(matches!(
        one("gen_circle3 6 normal { 0 1 0 };"),
        Entity::GenCircle3(GenCircle3 {
            normal: Some([0.0, 1.0, 0.0]),
            ..
        })
    ));
}

#[test]
fn attributes_colours_and_surface_properties() {
    let entities = geometry(
        "interior_style solid; interior_color 1 0 .5; interior_color_index 3; edge_flag ENABLE;\n\
         line_type 1; marker_size 2; hlhs_removal hlhs_enable; light_state activate_list { 1 2 } deactivate_list { };\n\
         surface_properties .2 .8 .5 1 1 1 10 1; backface_processing 1 2; depthcue_index 1;",
    );
    assert_eq!(
        entities,
        vec![
            Entity::InteriorStyle(InteriorStyle::Solid),
            Entity::InteriorColour([1.0, 0.0, 0.5]),
            Entity::InteriorColourIndex(3),
            Entity::EdgeFlag(true),
            Entity::LineType(1),
            Entity::MarkerSize(2.0),
            Entity::HlhsRemoval(true),
            Entity::LightState(LightState {
                activate: vec![1, 2],
                deactivate: vec![],
            }),
            Entity::SurfaceProperties(SurfaceProperties {
                ambient: 0.2,
                diffuse: 0.8,
                specular: 0.5,
                specular_colour: [1.0, 1.0, 1.0],
                exponent: 10.0,
                transparency: 1.0,
            }),
            Entity::BackfaceProcessing {
                identify: 1,
                cull: 2
            },
            Entity::DepthCueIndex(1),
        ]
    );
    assert_eq!(
        verb_statement("define_color 2 1 0 0 3 0 1 0;"),
        Entity::DefineColour(vec![
            ColourDefinition {
                index: 2,
                colour: [1.0, 0.0, 0.0],
            },
            ColourDefinition {
                index: 3,
                colour: [0.0, 1.0, 0.0],
            },
        ])
    );
    assert_eq!(
        verb_statement("background_color .1 .2 .3;"),
        Entity::BackgroundColour([0.1, 0.2, 0.3])
    );
}

#[test]
fn text_entities() {
    assert_eq!(
        one("text3 -450 -450 0 'It''s' text_direction { 1 0 0 0 1 0 };"),
        Entity::Text3(Text3 {
            position: [-450.0, -450.0, 0.0],
            text: "It's".to_owned(),
            direction: Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
        })
    );
    assert_eq!(
        geometry("text 1 2 \"a\"; text_path 2; text_align 2 3; char_height 30; text_prec stroke;"),
        vec![
            Entity::Text(Text {
                position: [1.0, 2.0],
                text: "a".to_owned(),
            }),
            Entity::TextPath(2),
            Entity::TextAlign {
                horizontal: 2,
                vertical: 3,
            },
            Entity::CharHeight(30.0),
            Entity::TextPrecision(TextPrecision::Stroke),
        ]
    );
}

#[test]
fn matrix_entities() {
    let entities = geometry(
        "identity3 1; translate3 2 1 2 3 preconcat; rotate3 3 90 z_axis replace; rotate_xyz3 4 10 20 30 postconcat;\n\
         matrix3 5 {1 0 0 4} {0 1 0 5} {0 0 1 6} {0 0 0 1} replace; concat_matrix3 21 11 preconcat;\n\
         push_matrix3; pop_matrix3; apply_to_global3 11; apply_to_local3 14 replace; get_matrix3 7 composite_modelling replace;",
    );
    assert_eq!(entities.len(), 11);
    assert_eq!(entities[0], Entity::Identity3(1));
    assert_eq!(
        entities[1],
        Entity::Translate3(MatrixOperation {
            matrix: 2,
            operand: [1.0, 2.0, 3.0],
            composition: Composition::Preconcat,
        })
    );
    assert_eq!(
        entities[2],
        Entity::Rotate3(MatrixOperation {
            matrix: 3,
            operand: AxisRotation {
                degrees: 90.0,
                axis: Axis::Z,
            },
            composition: Composition::Replace,
        })
    );
    let Entity::Matrix3(matrix) = &entities[4] else {
        panic!("not a matrix3");
    };
    assert_eq!(matrix.operand[0], [1.0, 0.0, 0.0, 4.0]);
    assert_eq!(
        entities[5],
        Entity::ConcatMatrix3(ConcatMatrix3 {
            operand: 21,
            target: 11,
            composition: Composition::Preconcat,
        })
    );
    assert_eq!(
        entities[9],
        Entity::ApplyToLocal3 {
            matrix: 14,
            composition: Composition::Replace,
        }
    );
}

#[test]
fn view_entities() {
    assert!(matches!(
        one("view_orientation3 1 0 0 0 0 0 1 0 1 0;"),
        Entity::ViewOrientation3(ViewOrientation3 {
            matrix: 1,
            view_up: [0.0, 1.0, 0.0],
            ..
        })
    ));
    assert_eq!(
        one("view_mapping3 2 -1 1 -1 1 perspective 0 0 5 1 -1 match_view_area { 0 1 0 1 grow };"),
        Entity::ViewMapping3(ViewMapping3 {
            matrix: 2,
            window: [-1.0, 1.0, -1.0, 1.0],
            projection: Projection::Perspective,
            projection_reference_point: [0.0, 0.0, 5.0],
            front: 1.0,
            back: -1.0,
            match_view_area: Some(MatchViewArea {
                area: [0.0, 1.0, 0.0, 1.0],
                mode: AspectMatch::Grow,
            }),
        })
    );
    assert_eq!(
        verb_statement("Default_view_specification 1 500 parallel;"),
        Entity::DefaultViewSpecification(DefaultViewSpecification {
            view: 1,
            radius: 500.0,
            projection: Projection::Parallel,
        })
    );
    assert!(matches!(
        verb_statement("define_view_specification 1 1 2 xy_clip no_front_clip back_clip 0 1 0 1;"),
        Entity::DefineViewSpecification(DefineViewSpecification {
            xy_clip: true,
            front_clip: false,
            ..
        })
    ));
    assert_eq!(one("active_view 1;"), Entity::ActiveView(1));
}

#[test]
fn lights_and_depth_cue() {
    assert_eq!(
        verb_statement(
            "define_light 3 1 1 1 spot_light { 0 0 500 0 0 -1 1 32 1 0 } ld_transform { 4 };"
        ),
        Entity::DefineLight(DefineLight {
            light: 3,
            colour: [1.0, 1.0, 1.0],
            light_type: LightType::Spot {
                position: [0.0, 0.0, 500.0],
                direction: [0.0, 0.0, -1.0],
                concentration: 1.0,
                spread_degrees: 32.0,
                attenuation: [1.0, 0.0],
            },
            transform: Some(4),
        })
    );
    assert!(matches!(
        verb_statement("define_light 1 1 1 1;"),
        Entity::DefineLight(DefineLight {
            light_type: LightType::Ambient,
            transform: None,
            ..
        })
    ));
    assert_eq!(
        verb_statement("define_depthcue 1 enable { 0.5 0.04 1 0 0 0 0 };"),
        Entity::DefineDepthCue(DefineDepthCue {
            index: 1,
            enabled: Some(DepthCue {
                front_plane: 0.5,
                back_plane: 0.04,
                front_scale: 1.0,
                back_scale: 0.0,
                colour: [0.0, 0.0, 0.0],
            }),
        })
    );
    assert_eq!(
        verb_statement("define_depthcue 2 disable;"),
        Entity::DefineDepthCue(DefineDepthCue {
            index: 2,
            enabled: None
        })
    );
}

#[test]
fn test_loops_with_invoke_at_frame() {
    let file = verb(
        "configuration rgb window_size 640 480;\nread_geometry_file \"a.geo\" \"b.geo\";\n\
         begin_test 30;\n define_light 1 1 1 1;\n execute_structure 1;\n invoke_at_frame 2 call 0 to 89 3 execute 5 4 call 6 to end;\nend_test;",
    );
    assert_eq!(file.items.len(), 3);
    assert!(matches!(
        &file.items[0],
        VerbItem::Statement(Statement {
            entity: Entity::Configuration(Configuration {
                window_size: Some([640, 480]),
                ..
            }),
            ..
        })
    ));
    let VerbItem::Test(test) = &file.items[2] else {
        panic!("not a test loop");
    };
    assert_eq!(test.frames, 30);
    assert_eq!(test.at, Position { line: 3, column: 1 });
    assert_eq!(test.prefix.len(), 1);
    assert_eq!(test.body.len(), 2);
    assert_eq!(
        test.body[1].entity,
        Entity::InvokeAtFrame(vec![
            Invocation {
                structure: 2,
                style: InvokeStyle::Call,
                first: 0,
                last: LastFrame::Frame(89),
            },
            Invocation {
                structure: 3,
                style: InvokeStyle::Execute,
                first: 5,
                last: LastFrame::Same,
            },
            Invocation {
                structure: 4,
                style: InvokeStyle::Call,
                first: 6,
                last: LastFrame::End,
            },
        ])
    );
}

#[test]
fn unterminated_brace_group_is_an_error_at_its_brace() {
    let error = geometry_error("begin_structure 1;\n polygon3 0 0 0 vertex_colors {\n 1 0 0\n");
    assert_eq!(error.kind, BifErrorKind::UnterminatedGroup);
    assert_eq!(at(&error), (2, 31));
    assert_eq!(error.file, Path::new("bad.geo"));
    // A `;` inside a group is where the reader stops.
    let error = geometry_error("begin_structure 1;\nlight_state activate_list { 1 2 ; deactivate_list { };\nend_structure;");
    assert!(
        matches!(error.kind, BifErrorKind::Unexpected { .. }),
        "{error}"
    );
    assert_eq!(at(&error), (2, 33));
}

#[test]
fn unterminated_list_entity_and_structure() {
    // A coordinate list running into the end of the file.
    let error = geometry_error("begin_structure 1;\nline 0 0 1 1");
    assert_eq!(at(&error), (2, 13));
    assert!(error.to_string().contains("end of file"), "{error}");
    // A structure never ended: reported at its BEGIN_STRUCTURE.
    let error = geometry_error("\n  begin_structure 4;\n  line 0 0 1 1;\n");
    assert_eq!(
        error.kind,
        BifErrorKind::Unended {
            what: "structure 4".to_owned(),
        }
    );
    assert_eq!(at(&error), (2, 3));
    let error = verb_error("begin_test 1;\n execute_structure 1;\n");
    assert_eq!(at(&error), (1, 1));
}

#[test]
fn unterminated_comment_and_string() {
    let error = geometry_error("begin_structure 1; % never\nclosed\n");
    assert_eq!(error.kind, BifErrorKind::UnterminatedComment);
    assert_eq!(at(&error), (1, 20));
    let error = geometry_error("begin_structure 1;\n\ttext 0 0 \"open\n");
    assert_eq!(error.kind, BifErrorKind::UnterminatedString);
    assert_eq!(at(&error), (2, 11));
}

#[test]
fn wrong_argument_counts() {
    // Too few: the `;` comes where the third colour component should.
    let error = geometry_error("begin_structure 1;\nline_color 1 1;\nend_structure;");
    assert_eq!(at(&error), (2, 15));
    assert!(error.to_string().contains("a number (colour)"), "{error}");
    // Too many.
    let error = geometry_error("begin_structure 1;\nline_color 1 1 1 1;\nend_structure;");
    assert_eq!(at(&error), (2, 18));
    // A coordinate list that is not a whole number of points.
    let error = geometry_error("begin_structure 1;\nmarker3 0 0 0 1 1;\nend_structure;");
    assert!(
        matches!(
            error.kind,
            BifErrorKind::BadCount {
                entity: "MARKER3",
                ..
            }
        ),
        "{error}"
    );
    assert_eq!(at(&error), (2, 9));
    // A matrix row of three numbers.
    let error = geometry_error("begin_structure 1;\nmatrix3 1 {1 0 0 0} {0 1 0} {0 0 1 0} {0 0 0 1} replace;\nend_structure;");
    assert!(
        matches!(
            error.kind,
            BifErrorKind::BadCount {
                entity: "MATRIX3",
                ..
            }
        ),
        "{error}"
    );
    assert_eq!(at(&error), (2, 21));
}

#[test]
fn an_integer_slot_refuses_a_real() {
    let error = geometry_error("begin_structure 1;\n  execute_structure 1.0;\nend_structure;");
    assert_eq!(
        error.kind,
        BifErrorKind::IntegerExpected {
            found: "1.0".to_owned(),
        }
    );
    assert_eq!(at(&error), (2, 21));
    let error = geometry_error("begin_structure 2.;");
    assert_eq!(at(&error), (1, 17));
}

#[test]
fn an_unknown_entity_is_named() {
    let error = geometry_error("begin_structure 1;\n  Gen_Cylinder3 10 10;\nend_structure;");
    assert_eq!(
        error.kind,
        BifErrorKind::UnknownEntity {
            word: "Gen_Cylinder3".to_owned(),
        }
    );
    assert_eq!(at(&error), (2, 3));
    assert_eq!(
        error.to_string(),
        "bad.geo:2:3: unknown entity `Gen_Cylinder3`"
    );
}

#[test]
fn entities_out_of_place() {
    let error = verb_error("line 0 0 1 1;\nconfiguration rgb;");
    assert!(
        matches!(
            error.kind,
            BifErrorKind::Misplaced {
                entity: "CONFIGURATION",
                ..
            }
        ),
        "{error}"
    );
    assert_eq!(at(&error), (2, 1));
    let error = verb_error("begin_structure 1;");
    assert_eq!(at(&error), (1, 1));
    let error = geometry_error("begin_structure 1;\n define_light 1 1 1 1;\nend_structure;");
    assert!(
        matches!(
            error.kind,
            BifErrorKind::Misplaced {
                entity: "DEFINE_LIGHT",
                ..
            }
        ),
        "{error}"
    );
    assert_eq!(at(&error), (2, 2));
    let error = verb_error("invoke_at_frame 1 call 1;");
    assert_eq!(at(&error), (1, 1));
}

#[test]
fn loader_resolves_includes_and_refuses_cycles() {
    let directory = std::env::temp_dir().join(format!("phigs-bif-loader-{}", std::process::id()));
    let sub = directory.join("sub");
    assert!(std::fs::create_dir_all(&sub).is_ok());
    let verb_path = directory.join("main.vrb");
    let written = std::fs::write(
        &verb_path,
        "read_geometry_file \"sub/part.geo\";\nbegin_test 1; execute_structure 1; end_test;",
    )
    .and_then(|()| {
        std::fs::write(
            sub.join("part.geo"),
            "begin_structure 1; line 0 0 1 1; end_structure;",
        )
    });
    assert!(written.is_ok());
    let loaded = load_verb_file(&verb_path);
    let Ok(loaded) = loaded else {
        panic!("{loaded:?}");
    };
    assert_eq!(loaded.geometry.len(), 1);
    assert!(loaded.geometry_file("sub/part.geo").is_some());
    // A verb file naming itself.
    let cycle_path = directory.join("cycle.vrb");
    assert!(std::fs::write(&cycle_path, "\n read_geometry_file \"cycle.vrb\";").is_ok());
    let error = load_verb_file(&cycle_path);
    assert!(
        matches!(
            &error,
            Err(BifError {
                kind: BifErrorKind::IncludeCycle { .. },
                at: Position { line: 2, column: 2 },
                ..
            })
        ),
        "{error:?}"
    );
    // A missing file: an error at the READ_GEOMETRY_FILE naming it.
    let missing_path = directory.join("missing.vrb");
    assert!(std::fs::write(&missing_path, "read_geometry_file \"nowhere.geo\";").is_ok());
    let error = load_verb_file(&missing_path);
    assert!(
        matches!(
            &error,
            Err(BifError {
                kind: BifErrorKind::Io { .. },
                at: Position { line: 1, column: 1 },
                ..
            })
        ),
        "{error:?}"
    );
    let _ = std::fs::remove_dir_all(&directory);
}
