use phigs_protocol::{GeneralColour, InteriorStyle, Matrix4};

use super::*;

fn code<T>(result: Result<T, Refusal>) -> Option<ErrorCode> {
    result.err().map(|e| e.0)
}

/// A stand-in for traversal: the picture depends on the background colour
/// and on whether anything is posted.
fn draw(ws: &Workstation) -> Picture {
    Picture {
        list: DrawList::default(),
        background: ws.colours.background(),
        surface_empty: ws.traversal_roots().is_empty(),
    }
}

#[test]
fn postings_are_ordered_by_priority_then_posting_order() {
    let mut ws = Workstation::offscreen(8, 8);
    ws.post(1, 0.5);
    ws.post(2, 0.2);
    ws.post(3, 0.5);
    ws.post(4, 0.9);
    assert_eq!(ws.traversal_roots(), vec![2, 1, 3, 4]);
    // Re-posting with the same priority makes 1 the most recent of the 0.5s.
    ws.post(1, 0.5);
    assert_eq!(ws.traversal_roots(), vec![2, 3, 1, 4]);
    ws.post(4, 0.0);
    assert_eq!(ws.traversal_roots(), vec![4, 2, 3, 1]);
    assert!(ws.unpost(3));
    assert!(!ws.unpost(3));
    assert_eq!(ws.traversal_roots(), vec![4, 2, 1]);
    ws.unpost_all();
    assert!(ws.posted_structures().is_empty());
}

#[test]
fn renaming_moves_postings_as_nist_reads_change_structure_references() {
    let posted = |ws: &Workstation| -> Vec<(i32, f32)> {
        ws.posted_structures()
            .iter()
            .map(|p| (p.structure, p.priority))
            .collect()
    };
    let mut ws = Workstation::offscreen(8, 8);
    // Original posted, result not: the result takes the original's posting.
    ws.post(108, 0.42);
    ws.post(7, 0.9);
    ws.rename_structure(108, 104);
    assert_eq!(posted(&ws), vec![(104, 0.42), (7, 0.9)]);
    // Both posted: the result keeps its own priority, the original goes.
    ws.post(108, 0.1);
    ws.rename_structure(108, 104);
    assert_eq!(posted(&ws), vec![(104, 0.42), (7, 0.9)]);
    // Original not posted: nothing changes.
    ws.rename_structure(55, 7);
    assert_eq!(posted(&ws), vec![(104, 0.42), (7, 0.9)]);
    assert!(ws.remove_structure(7));
    assert_eq!(posted(&ws), vec![(104, 0.42)]);
}

#[test]
fn inquiring_set_and_realised_values() {
    let mut ws = Workstation::offscreen(8, 8);
    let wide = PolylineBundle {
        linetype: 4,
        width: 0.5,
        colour: GeneralColour::Indirect(20),
    };
    assert_eq!(
        ws.set_representation(9, Representation::Polyline(wide)),
        Ok(())
    );
    let set = ws.representation(TableKind::Polyline, 9, ReturnedValues::Set);
    assert_eq!(set, Ok(Representation::Polyline(wide)));
    // Realised: 0.5 pixels is below the thinnest line; colour 20 is not
    // defined and is realised as colour 1.
    let realised = ws.representation(TableKind::Polyline, 9, ReturnedValues::Realized);
    assert_eq!(
        realised,
        Ok(Representation::Polyline(PolylineBundle {
            linetype: 4,
            width: 1.0,
            colour: GeneralColour::Indirect(1),
        }))
    );
    assert_eq!(
        ws.polyline_representation(9),
        Some(PolylineBundle {
            linetype: 4,
            width: 1.0,
            colour: GeneralColour::Indirect(1),
        })
    );
    assert_eq!(ws.polyline_representation(10), None);
    // Undefined: 101 as set; bundle 1 realised.
    assert_eq!(
        code(ws.representation(TableKind::Polyline, 10, ReturnedValues::Set)),
        Some(ErrorCode::REP_UNDEF)
    );
    assert_eq!(
        ws.representation(TableKind::Polyline, 10, ReturnedValues::Realized),
        Ok(Representation::Polyline(PolylineBundle {
            linetype: 1,
            width: 1.0,
            colour: GeneralColour::Indirect(1),
        }))
    );
    assert_eq!(
        code(ws.representation(TableKind::Edge, 0, ReturnedValues::Realized)),
        Some(ErrorCode::BUN_INDX_LT_1)
    );
    assert_eq!(
        code(ws.representation(TableKind::Pattern, 0, ReturnedValues::Set)),
        Some(ErrorCode::PAT_INDX_LT_1)
    );
    assert_eq!(
        code(ws.representation(TableKind::Colour, -1, ReturnedValues::Set)),
        Some(ErrorCode::COLR_INDX_LT_0)
    );
    assert_eq!(
        code(ws.representation(TableKind::Colour, 8, ReturnedValues::Set)),
        Some(ErrorCode::REP_UNDEF)
    );
    assert_eq!(
        ws.representation(TableKind::Colour, 8, ReturnedValues::Realized),
        Ok(Representation::Colour([1.0, 1.0, 1.0]))
    );
    assert_eq!(
        ws.defined_indices(TableKind::Polyline),
        vec![1, 2, 3, 4, 5, 9]
    );
}

#[test]
fn colour_entries_are_checked() {
    let mut ws = Workstation::offscreen(8, 8);
    assert_eq!(
        code(ws.set_colour(-1, [0.5; 3])),
        Some(ErrorCode::COLR_INDX_LT_0)
    );
    assert_eq!(code(ws.set_colour(256, [0.5; 3])), Some(ErrorCode::MAX_BUN));
    assert_eq!(
        code(ws.set_colour(2, [0.0, 1.01, 0.5])),
        Some(ErrorCode::BAD_COLR)
    );
    assert_eq!(
        code(ws.set_representation(2, Representation::Colour([-0.5, 0.0, 1.0]))),
        Some(ErrorCode::BAD_COLR)
    );
    assert_eq!(ws.colours.entry(2), Some([1.0, 0.0, 0.0]));
    assert_eq!(
        ws.set_representation(255, Representation::Colour([0.25, 0.5, 0.75])),
        Ok(())
    );
    assert_eq!(ws.colours.entry(255), Some([0.25, 0.5, 0.75]));
}

#[test]
fn pattern_and_interior_realisation() {
    let mut ws = Workstation::offscreen(8, 8);
    let pattern = Pattern {
        width: 1,
        height: 2,
        colours: vec![3, 99],
    };
    assert_eq!(
        ws.set_representation(4, Representation::Pattern(pattern.clone())),
        Ok(())
    );
    assert_eq!(
        ws.pattern_representation(4),
        Some(Pattern {
            colours: vec![3, 1],
            ..pattern
        })
    );
    let interior = InteriorBundle {
        style: InteriorStyle::Pattern,
        style_index: 8,
        colour: GeneralColour::Indirect(6),
    };
    assert_eq!(
        ws.set_representation(6, Representation::Interior(interior)),
        Ok(())
    );
    assert_eq!(
        ws.interior_representation(6),
        Some(InteriorBundle {
            style_index: 1,
            ..interior
        })
    );
}

#[test]
fn filters_are_name_sets() {
    let mut ws = Workstation::offscreen(8, 8);
    ws.set_filter(
        FilterKind::Invisibility,
        NameFilter {
            inclusion: vec![5, 1, 5, 3],
            exclusion: vec![2, 2],
        },
    );
    assert_eq!(
        ws.filter(FilterKind::Invisibility),
        &NameFilter {
            inclusion: vec![1, 3, 5],
            exclusion: vec![2],
        }
    );
    assert_eq!(ws.filter(FilterKind::Highlighting), &NameFilter::default());
}

#[test]
fn asap_shows_every_change_at_once() {
    let mut ws = Workstation::offscreen(8, 8);
    assert!(ws.surface_empty());
    assert_eq!(ws.visual_state(draw, 0), VisualState::Correct);
    ws.post(1, 0.5);
    assert!(!ws.surface_empty());
    let view = ViewRepresentation {
        orientation: Matrix4::scaling(2.0, 2.0, 1.0),
        ..ViewRepresentation::DEFAULT
    };
    assert_eq!(ws.set_view_representation(1, view), Ok(()));
    assert_eq!(ws.current_view(1), Some(&view));
    assert_eq!(ws.visual_state(draw, 1), VisualState::Correct);
    assert_eq!(ws.picture_shown(), None);
}

#[test]
fn wait_keeps_the_old_picture_until_an_update() {
    let mut ws = Workstation::offscreen(8, 8);
    ws.set_display_update_state(DeferralMode::Wait, ModificationMode::Nive, draw, 0);
    assert_eq!(ws.deferral_mode(), DeferralMode::Wait);
    assert_eq!(ws.visual_state(draw, 0), VisualState::Correct);
    // A post does not show: the surface stays empty, the picture is stale.
    ws.post(1, 0.5);
    assert!(ws.surface_empty());
    assert_eq!(ws.visual_state(draw, 1), VisualState::Deferred);
    ws.regenerate(draw, 1);
    assert!(!ws.surface_empty());
    assert_eq!(ws.visual_state(draw, 1), VisualState::Correct);
    // A colour change, then its undoing: correct again without an update.
    assert_eq!(ws.set_colour(0, [0.0, 0.0, 1.0]), Ok(()));
    assert_eq!(ws.visual_state(draw, 2), VisualState::Deferred);
    assert_eq!(
        ws.picture_shown().map(|p| p.background),
        Some([0.0, 0.0, 0.0])
    );
    assert_eq!(ws.set_colour(0, [0.0, 0.0, 0.0]), Ok(()));
    assert_eq!(ws.visual_state(draw, 3), VisualState::Correct);
}

#[test]
fn requested_views_and_window_wait_for_the_update() {
    let mut ws = Workstation::offscreen(100, 50);
    ws.set_display_update_state(DeferralMode::Bnig, ModificationMode::Uqum, draw, 0);
    let view = ViewRepresentation {
        mapping: Matrix4::translation(0.5, 0.0, 0.0),
        ..ViewRepresentation::DEFAULT
    };
    assert_eq!(ws.set_view_representation(2, view), Ok(()));
    let window = Limits3 {
        x_max: 0.5,
        ..Limits3::UNIT
    };
    assert_eq!(ws.set_window(window), Ok(()));
    assert_eq!(ws.current_view(2), Some(&ViewRepresentation::DEFAULT));
    assert_eq!(ws.view_table().get(2).map(|e| e.pending), Some(true));
    assert_eq!(ws.transform().current_window, Limits3::UNIT);
    assert_eq!(ws.transform().requested_window, window);
    assert_eq!(ws.visual_state(draw, 0), VisualState::Deferred);
    // Back to ASAP: the pending values become current.
    ws.set_display_update_state(DeferralMode::Asap, ModificationMode::Nive, draw, 0);
    assert_eq!(ws.current_view(2), Some(&view));
    assert_eq!(ws.transform().current_window, window);
    assert!(!ws.transform().pending);
    assert_eq!(ws.visual_state(draw, 0), VisualState::Correct);
}

#[test]
fn the_hlhsr_mode_is_current_at_once_in_asap_and_otherwise_at_the_update() {
    let mut ws = Workstation::offscreen(100, 50);
    assert_eq!(ws.current_hlhsr_mode(), HlhsrMode::None);
    ws.set_hlhsr_mode(HlhsrMode::ZBuffer);
    assert_eq!(ws.current_hlhsr_mode(), HlhsrMode::ZBuffer);
    assert_eq!(ws.visual_state(draw, 0), VisualState::Correct);

    ws.set_display_update_state(DeferralMode::Wait, ModificationMode::Nive, draw, 0);
    ws.set_hlhsr_mode(HlhsrMode::None);
    assert_eq!(ws.current_hlhsr_mode(), HlhsrMode::ZBuffer);
    assert_eq!(ws.visual_state(draw, 0), VisualState::Deferred);
    ws.regenerate(draw, 0);
    assert_eq!(ws.current_hlhsr_mode(), HlhsrMode::None);
    assert_eq!(ws.visual_state(draw, 0), VisualState::Correct);
}

#[test]
fn a_resized_surface_takes_what_covered_the_whole_old_one() {
    let whole = |width: f32, height: f32| Limits3 {
        x_max: width,
        y_max: height,
        ..Limits3::UNIT
    };
    let mut ws = Workstation::offscreen(200, 100);
    let part = Limits3 {
        x_min: 10.0,
        x_max: 50.0,
        ..whole(200.0, 100.0)
    };
    // Deferring, so the requested viewport stays pending and apart from the
    // current one, which is still the whole surface.
    ws.set_display_update_state(DeferralMode::Wait, ModificationMode::Nive, draw, 0);
    assert_eq!(code(ws.set_viewport(part)), None);
    if let Ok(device) = ws.pick.device_mut(2) {
        device.echo_volume = part;
    }
    let echo = |ws: &Workstation, device| ws.pick.device(device).ok().map(|d| d.echo_volume);
    ws.resize_surface(300, 150);
    assert_eq!((ws.width, ws.height), (300, 150));
    let transform = ws.transform();
    assert_eq!(transform.display_space(), whole(300.0, 150.0));
    assert_eq!(transform.current_viewport, whole(300.0, 150.0));
    assert_eq!(transform.requested_viewport, part);
    assert_eq!(echo(&ws, 1), Some(whole(300.0, 150.0)));
    assert_eq!(echo(&ws, 2), Some(part));
    // The new display space bounds viewports from now on.
    assert_eq!(
        code(ws.set_viewport(whole(300.0, 150.0))),
        None,
        "the whole new surface is a valid viewport"
    );
    assert_eq!(
        code(ws.set_viewport(whole(301.0, 150.0))),
        Some(ErrorCode::BAD_WS_VIEWPORT)
    );
}

/// A node identifier for posting tests (the workstation never looks nodes
/// up).
fn node(index: u32) -> NodeId {
    NodeId {
        index,
        generation: 0,
    }
}

#[test]
fn node_branches_share_the_posted_list_with_structures() {
    let mut ws = Workstation::offscreen(8, 8);
    ws.post(1, 0.5);
    ws.post_node(node(7), 0.5);
    ws.post(2, 0.2);
    ws.post_node(node(8), 0.9);
    use Posted::{Node, Structure};
    assert_eq!(
        ws.posted(),
        vec![Structure(2), Structure(1), Node(node(7)), Node(node(8))]
    );
    // Re-posting the branch at 0.5 makes it the most recent 0.5 again;
    // re-posting structure 1 then puts it after the branch.
    ws.post_node(node(7), 0.5);
    ws.post(1, 0.5);
    assert_eq!(
        ws.posted(),
        vec![Structure(2), Node(node(7)), Structure(1), Node(node(8))]
    );
    assert_eq!(ws.posted_nodes(), vec![(node(7), 0.5), (node(8), 0.9)]);
    assert_eq!(ws.traversal_roots(), vec![2, 1]);
    assert_eq!(ws.posted_structures().len(), 2);
    // Unposting all structures leaves the branches; they keep the surface
    // from being empty.
    ws.unpost_all();
    assert_eq!(ws.posted(), vec![Node(node(7)), Node(node(8))]);
    assert!(!ws.surface_empty());
    assert!(ws.unpost_node(node(7)));
    assert!(!ws.unpost_node(node(7)));
    assert!(!ws.unpost(7));
    assert_eq!(ws.posted(), vec![Node(node(8))]);
}

#[test]
fn postings_and_bindings_of_deleted_nodes_are_dropped() {
    let mut ws = Workstation::offscreen(8, 8);
    ws.post_node(node(1), 0.5);
    ws.post_node(node(2), 0.5);
    ws.post(3, 0.5);
    assert_eq!(ws.bind_view_camera(1, Some(node(4))), Ok(()));
    assert_eq!(ws.bind_view_camera(2, Some(node(5))), Ok(()));
    ws.retain_nodes(|n| n != node(1) && n != node(4));
    assert_eq!(
        ws.posted(),
        vec![Posted::Node(node(2)), Posted::Structure(3)]
    );
    assert_eq!(ws.view_camera(1), None);
    assert_eq!(ws.view_cameras().collect::<Vec<_>>(), vec![(2, node(5))]);
}

#[test]
fn view_camera_bindings_are_checked() {
    let mut ws = Workstation::offscreen(8, 8);
    assert_eq!(
        code(ws.bind_view_camera(0, Some(node(1)))),
        Some(ErrorCode::VIEW_INDX_LT_1)
    );
    assert_eq!(
        code(ws.bind_view_camera(-2, None)),
        Some(ErrorCode::VIEW_INDX_LT_1)
    );
    assert_eq!(
        code(ws.bind_view_camera(32, Some(node(1)))),
        Some(ErrorCode::MAX_VIEW)
    );
    assert_eq!(ws.bind_view_camera(31, Some(node(1))), Ok(()));
    assert_eq!(ws.view_camera(31), Some(node(1)));
    assert_eq!(ws.bind_view_camera(31, None), Ok(()));
    assert_eq!(ws.view_camera(31), None);
}

#[test]
fn transient_states_show_in_orange_until_set_otherwise() {
    let mut ws = Workstation::offscreen(8, 8);
    assert_eq!(
        ws.transient_display(),
        TransientDisplay {
            show: true,
            colour: [1.0, 0.5, 0.0]
        }
    );
    assert_eq!(
        code(ws.set_transient_display(false, [0.0, 1.5, 0.0])),
        Some(ErrorCode::BAD_COLR)
    );
    assert_eq!(
        code(ws.set_transient_display(true, [f32::NAN, 0.0, 0.0])),
        Some(ErrorCode::BAD_COLR)
    );
    assert!(ws.transient_display().show);
    assert_eq!(ws.set_transient_display(false, [0.0, 1.0, 1.0]), Ok(()));
    assert_eq!(
        ws.transient_display(),
        TransientDisplay {
            show: false,
            colour: [0.0, 1.0, 1.0]
        }
    );
}
