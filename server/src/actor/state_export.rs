//! The whole state as operations: [`Actor::state_operations`] lists the
//! operations that rebuild, on an empty server, the structure store, the
//! data hierarchy, the workstations and their tables, and the keyframe
//! animation. It is the content of a snapshot and the reply of
//! `inquire_server_state`.
//!
//! The order is one a fresh server accepts: structures (opened, filled
//! and closed one by one, in identifier order; an `execute_structure` of
//! one not yet listed creates it, empty, and its own turn fills it), then
//! the hierarchy (every node in a walk from WORLD, fathers before sons and
//! brothers in their order, then DOFs, FREE transforms, camera parameters,
//! transient values and docks), then the workstations, then the
//! animation. A workstation lists its tables with deferral ASAP, so the
//! current entries become current, then its display update state, then,
//! while it defers, the requested entries that are still pending.
//!
//! What it does not restore: the picture a deferring workstation keeps
//! (the next regeneration makes it), the memorised values of the
//! hierarchy (its memorisation starts afresh from the current values), the
//! session that set a pick device to EVENT mode (the session applying the
//! operations) and the playback's running clock (the animation is
//! restored paused at its current time).

use glam::{DMat4, DVec3};
use phigs_protocol::{
    DeferralMode, EditMode, FilterKind, ModificationMode, Operation, RelativePriority,
    ReturnedValues, TableKind, WorkstationType, WORLD_NODE,
};

use super::node_ops::{node_kind_spec, transform3};
use super::Actor;
use crate::hierarchy::{JointKind, NodeId, NodeKind, TransientValue};
use crate::workstation::{Posted, Workstation, PICK_DEVICES};

/// The bundle and pattern tables, listed by `set_representation`.
const BUNDLE_TABLES: [TableKind; 6] = [
    TableKind::Polyline,
    TableKind::Polymarker,
    TableKind::Text,
    TableKind::Interior,
    TableKind::Edge,
    TableKind::Pattern,
];

impl Actor {
    /// The operations that rebuild the whole current state on an empty
    /// server, applied in order by one session.
    pub fn state_operations(&mut self) -> Vec<Operation> {
        let mut ops = vec![Operation::SetEditMode {
            mode: EditMode::Insert,
        }];
        self.export_structures(&mut ops);
        self.export_hierarchy(&mut ops);
        let ids: Vec<i32> = self.workstations.keys().copied().collect();
        for id in ids {
            self.export_workstation(id, &mut ops);
        }
        self.export_animation(&mut ops);
        ops
    }

    fn export_structures(&self, ops: &mut Vec<Operation>) {
        for id in self.store.ids() {
            let Some(structure) = self.store.get(id) else {
                continue;
            };
            ops.reserve(structure.len() + 2);
            ops.push(Operation::OpenStructure { id });
            ops.extend(structure.iter().map(|element| element.to_operation()));
            ops.push(Operation::CloseStructure);
        }
    }

    /// The application's identifier of `node` (0 for WORLD).
    fn node_number(&self, node: NodeId) -> i32 {
        if node == NodeId::WORLD {
            WORLD_NODE
        } else {
            self.nodes.ids.get(&node).copied().unwrap_or(WORLD_NODE)
        }
    }

    fn export_hierarchy(&mut self, ops: &mut Vec<Operation>) {
        self.nodes.refresh_cameras();
        let docked_roots: Vec<NodeId> = self
            .nodes
            .hierarchy
            .docks()
            .into_iter()
            .map(|(root, _)| root)
            .collect();
        let mut walk = Vec::new();
        let mut stack = vec![NodeId::WORLD];
        while let Some(node) = stack.pop() {
            if node != NodeId::WORLD {
                walk.push(node);
            }
            if let Ok(children) = self.nodes.hierarchy.children(node) {
                stack.extend(children.iter().rev());
            }
        }
        for &node in &walk {
            let hierarchy = &mut self.nodes.hierarchy;
            let (Ok(name), Ok(kind), Ok(Some(father)), Ok(initial)) = (
                hierarchy.name(node).map(str::to_owned),
                hierarchy.kind(node).cloned(),
                hierarchy.father(node),
                hierarchy.initial(node),
            ) else {
                continue;
            };
            let father_from_node = if docked_roots.contains(&node) {
                // A docked root is placed by its dock, not by its initial
                // DIT: rebuild it with the initial DIT that puts it where
                // the dock has it now, so that docking again pins the dock
                // where it is.
                self.undocked_initial(node, &kind).unwrap_or(initial.direct)
            } else {
                initial.direct
            };
            ops.push(Operation::NodeCreate {
                id: self.node_number(node),
                father: self.node_number(father),
                name,
                kind: node_kind_spec(&kind),
                initial: transform3(&father_from_node),
            });
        }
        for &node in &walk {
            let id = self.node_number(node);
            let hierarchy = &self.nodes.hierarchy;
            match hierarchy.kind(node) {
                Ok(NodeKind::Joint { .. }) => {
                    if let Ok(value) = hierarchy.dof(node) {
                        ops.push(Operation::NodeSetDof { id, value });
                    }
                }
                Ok(NodeKind::Free { .. } | NodeKind::Camera) => {
                    if let Ok(free) = hierarchy.free(node) {
                        ops.push(Operation::NodeSetFree {
                            id,
                            transform: transform3(&free.direct),
                        });
                    }
                }
                _ => {}
            }
        }
        let mut cameras: Vec<(i32, phigs_protocol::CameraSpec)> = self
            .nodes
            .cameras
            .iter()
            .map(|(&node, spec)| (self.node_number(node), *spec))
            .collect();
        cameras.sort_by_key(|(id, _)| *id);
        ops.extend(
            cameras
                .into_iter()
                .map(|(id, camera)| Operation::NodeSetCamera { id, camera }),
        );
        let mut transients: Vec<(i32, TransientValue)> = self
            .nodes
            .hierarchy
            .transient_nodes()
            .into_iter()
            .filter_map(|node| {
                let value = self.nodes.hierarchy.transient_value(node).ok()??;
                Some((self.node_number(node), value))
            })
            .collect();
        transients.sort_by_key(|(id, _)| *id);
        for (id, value) in transients {
            ops.push(match value {
                TransientValue::Dof(value) => Operation::NodeTransientSet { id, value },
                TransientValue::Variable(variable) => Operation::NodeTransientSetFree {
                    id,
                    transform: transform3(&variable.direct),
                },
            });
        }
        let mut docks: Vec<i32> = self
            .nodes
            .hierarchy
            .docks()
            .into_iter()
            .map(|(_, dock)| self.node_number(dock))
            .collect();
        docks.sort_unstable();
        ops.extend(docks.into_iter().map(|id| Operation::NodeDock { id }));
    }

    /// The initial DIT that places the docked root `node` where it is now,
    /// given its current motion.
    fn undocked_initial(&mut self, node: NodeId, kind: &NodeKind) -> Option<DMat4> {
        let hierarchy = &mut self.nodes.hierarchy;
        let motion_inverse = match kind {
            NodeKind::Joint { kind, .. } => {
                let q = hierarchy.dof(node).ok()?;
                match kind {
                    JointKind::Rotational => DMat4::from_rotation_z(-q),
                    JointKind::Translational => DMat4::from_translation(DVec3::Z * -q),
                }
            }
            NodeKind::Free { .. } | NodeKind::Camera => hierarchy.free(node).ok()?.inverse,
            _ => DMat4::IDENTITY,
        };
        let world_from_node = hierarchy.world_from_node(node).ok()?;
        Some(world_from_node * motion_inverse)
    }

    fn export_workstation(&self, id: i32, ops: &mut Vec<Operation>) {
        let Some(ws) = self.workstations.get(&id) else {
            return;
        };
        let kind = match self.windows.contains_key(&id) {
            true => WorkstationType::Window {
                width: ws.width,
                height: ws.height,
                title: format!("Phigs workstation {id}"),
            },
            false => WorkstationType::Offscreen {
                width: ws.width,
                height: ws.height,
            },
        };
        ops.push(Operation::OpenWorkstation { id, kind });
        export_tables(id, ws, ops);
        self.export_postings(id, ws, ops);
        let mut bindings: Vec<(i32, NodeId)> = ws.view_cameras().collect();
        bindings.sort_unstable_by_key(|(index, _)| *index);
        ops.extend(
            bindings
                .into_iter()
                .map(|(view_index, camera)| Operation::SetViewCamera {
                    workstation: id,
                    view_index,
                    camera: Some(self.node_number(camera)),
                }),
        );
        let transient = ws.transient_display();
        ops.push(Operation::SetNodeTransientDisplay {
            workstation: id,
            show: transient.show,
            colour: transient.colour,
        });
        export_update_state(id, ws, ops);
    }

    fn export_postings(&self, id: i32, ws: &Workstation, ops: &mut Vec<Operation>) {
        let structures = ws.posted_structures();
        let nodes = ws.posted_nodes();
        for posted in ws.posted() {
            match posted {
                Posted::Structure(structure) => {
                    if let Some(entry) = structures.iter().find(|p| p.structure == structure) {
                        ops.push(Operation::PostStructure {
                            workstation: id,
                            structure,
                            priority: entry.priority,
                        });
                    }
                }
                Posted::Node(node) => {
                    let Some(&(_, priority)) = nodes.iter().find(|(n, _)| *n == node) else {
                        continue;
                    };
                    if self.nodes.ids.contains_key(&node) {
                        ops.push(Operation::PostNode {
                            workstation: id,
                            node: self.node_number(node),
                            priority,
                        });
                    }
                }
            }
        }
    }

    fn export_animation(&self, ops: &mut Vec<Operation>) {
        let mut tracks: Vec<(i32, phigs_protocol::KeyframeTrack)> = self
            .playback
            .specs()
            .filter_map(|(node, track)| Some((*self.nodes.ids.get(node)?, track.clone())))
            .collect();
        if tracks.is_empty() {
            return;
        }
        tracks.sort_by_key(|(id, _)| *id);
        ops.extend(
            tracks
                .into_iter()
                .map(|(id, track)| Operation::NodeKeyframesSet { id, track }),
        );
        ops.push(Operation::NodePlay {
            rate: 0.0,
            looped: self.playback.looped(),
        });
        ops.push(Operation::NodeSeek {
            time: self.playback.time(self.playback.wall()),
        });
        // The seek posed the animated nodes; their current values, which
        // edits since may have changed, come again after it.
        let animated: Vec<NodeId> = self.playback.nodes().collect();
        for node in animated {
            let id = self.node_number(node);
            let hierarchy = &self.nodes.hierarchy;
            match hierarchy.kind(node) {
                Ok(NodeKind::Joint { .. }) => {
                    if let Ok(value) = hierarchy.dof(node) {
                        ops.push(Operation::NodeSetDof { id, value });
                    }
                }
                Ok(NodeKind::Free { .. }) => {
                    if let Ok(free) = hierarchy.free(node) {
                        ops.push(Operation::NodeSetFree {
                            id,
                            transform: transform3(&free.direct),
                        });
                    }
                }
                _ => {}
            }
        }
    }
}

/// The colour, bundle, pattern, light source and depth cue tables, the
/// current views, window, viewport and HLHSR mode, the filters and the pick
/// devices of workstation `id`.
fn export_tables(id: i32, ws: &Workstation, ops: &mut Vec<Operation>) {
    for index in ws.defined_indices(TableKind::Colour) {
        if let Some(colour) = ws.colours.entry(index) {
            ops.push(Operation::SetColourRepresentation {
                workstation: id,
                index,
                colour,
            });
        }
    }
    for table in BUNDLE_TABLES {
        for index in ws.defined_indices(table) {
            if let Ok(representation) = ws.representation(table, index, ReturnedValues::Set) {
                ops.push(Operation::SetRepresentation {
                    workstation: id,
                    index,
                    representation,
                });
            }
        }
    }
    for (index, light) in ws.lights.defined() {
        ops.push(Operation::SetLightSourceRepresentation {
            workstation: id,
            index,
            light,
        });
    }
    for (index, representation) in ws.depth_cues.defined() {
        if index != 0 {
            ops.push(Operation::SetDepthCueRepresentation {
                workstation: id,
                index,
                representation,
            });
        }
    }
    let priority = ws.defined_indices(TableKind::View);
    for &index in &priority {
        if let (true, Some(entry)) = (index != 0, ws.view_table().get(index)) {
            ops.push(Operation::SetViewRepresentation3 {
                workstation: id,
                index,
                representation: entry.current,
            });
        }
    }
    for pair in priority.windows(2) {
        ops.push(Operation::SetViewTransformationInputPriority {
            workstation: id,
            index: pair[1],
            reference: pair[0],
            priority: RelativePriority::Lower,
        });
    }
    let transform = ws.transform();
    ops.push(Operation::SetWorkstationWindow3 {
        workstation: id,
        window: transform.current_window,
    });
    ops.push(Operation::SetWorkstationViewport3 {
        workstation: id,
        viewport: transform.current_viewport,
    });
    ops.push(Operation::SetHlhsrMode {
        workstation: id,
        mode: ws.current_hlhsr_mode(),
    });
    for kind in [FilterKind::Highlighting, FilterKind::Invisibility] {
        ops.push(Operation::SetFilter {
            workstation: id,
            kind,
            filter: ws.filter(kind).clone(),
        });
    }
    for device in 1..=PICK_DEVICES as i32 {
        let Ok(pick) = ws.pick.device(device) else {
            continue;
        };
        ops.push(Operation::InitializePick3 {
            workstation: id,
            device,
            status: pick.status,
            path: pick.path.clone(),
            echo_volume: pick.echo_volume,
            order: pick.order,
        });
        ops.push(Operation::SetPickFilter {
            workstation: id,
            device,
            filter: pick.filter.clone(),
        });
        ops.push(Operation::SetPickMode {
            workstation: id,
            device,
            mode: pick.mode,
            echo: pick.echo,
        });
    }
}

/// The display update state of workstation `id`, then, while it defers,
/// the requests still pending.
fn export_update_state(id: i32, ws: &Workstation, ops: &mut Vec<Operation>) {
    let deferral = ws.deferral_mode();
    let modification = ws.modification_mode();
    if (deferral, modification) == (DeferralMode::default(), ModificationMode::default()) {
        return;
    }
    ops.push(Operation::SetDisplayUpdateState {
        workstation: id,
        deferral,
        modification,
    });
    for index in ws.defined_indices(TableKind::View) {
        if let Some(entry) = ws.view_table().get(index).filter(|e| e.pending) {
            ops.push(Operation::SetViewRepresentation3 {
                workstation: id,
                index,
                representation: entry.requested,
            });
        }
    }
    let transform = ws.transform();
    if transform.pending {
        ops.push(Operation::SetWorkstationWindow3 {
            workstation: id,
            window: transform.requested_window,
        });
        ops.push(Operation::SetWorkstationViewport3 {
            workstation: id,
            viewport: transform.requested_viewport,
        });
    }
    if ws.requested_hlhsr_mode() != ws.current_hlhsr_mode() {
        ops.push(Operation::SetHlhsrMode {
            workstation: id,
            mode: ws.requested_hlhsr_mode(),
        });
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use phigs_protocol::handshake::Limits;
    use phigs_protocol::Operation;

    use crate::actor::{Actor, RenderThread};
    use crate::hierarchy::NodeId;
    use crate::render::{BackendChoice, Multisample};

    fn actor() -> Actor {
        let render = RenderThread::spawn(BackendChoice::Cpu, Multisample::Off).unwrap();
        Actor::new(
            Limits::default(),
            render,
            (BackendChoice::Cpu, Multisample::Off),
        )
    }

    /// A state touching every part the export lists.
    fn varied_state() -> Vec<Operation> {
        let identity = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
        let script = format!(
            r#"[
            {{"open_structure": {{"id": 2}}}},
            {{"set_local_transformation3": {{"matrix": [[2,0,0,0],[0,2,0,0],[0,0,1,0],[0,0,0,1]], "composition": "replace"}}}},
            {{"fill_area3": {{"points": [[0.1,0.1,0],[0.4,0.1,0],[0.4,0.4,0]]}}}},
            "close_structure",
            {{"open_structure": {{"id": 1}}}},
            {{"label": {{"label": 7}}}},
            {{"set_polyline_colour_index": {{"index": 2}}}},
            {{"polyline3": {{"points": [[0.1,0.9,0],[0.9,0.9,0]]}}}},
            {{"execute_structure": {{"id": 2}}}},
            {{"execute_structure": {{"id": 5}}}},
            "close_structure",
            {{"node_create": {{"id": 10, "father": 0, "name": "base", "kind": "neutral", "initial": [[1,0,0,0.5],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}}}},
            {{"node_create": {{"id": 11, "father": 10, "name": "", "kind": {{"joint": {{"translational": false, "limits": [-3, 3]}}}}, "initial": {identity}}}}},
            {{"node_create": {{"id": 12, "father": 11, "name": "hand", "kind": {{"free": {{"scalable": false}}}}, "initial": [[1,0,0,0],[0,1,0,1],[0,0,1,0],[0,0,0,1]]}}}},
            {{"node_create": {{"id": 13, "father": 12, "name": "", "kind": {{"figure": {{"structure": 1}}}}, "initial": {identity}}}}},
            {{"node_create": {{"id": 14, "father": 10, "name": "", "kind": {{"figure": {{"structure": 1}}}}, "initial": {identity}}}}},
            {{"node_create": {{"id": 20, "father": 0, "name": "eye", "kind": "camera", "initial": {identity}}}}},
            {{"node_create": {{"id": 21, "father": 0, "name": "lamp", "kind": {{"light": {{"light_index": 2}}}}, "initial": {identity}}}}},
            {{"node_set_dof": {{"id": 11, "value": 0.25}}}},
            {{"node_set_free": {{"id": 12, "transform": [[1,0,0,0.25],[0,1,0,0],[0,0,1,0.5],[0,0,0,1]]}}}},
            {{"node_set_camera": {{"id": 20, "camera": {{"projection": {{"parallel": {{"window": [-1, 1, -1, 1]}}}}, "near": 0, "far": 10, "zoom": 1, "lookat": {{"bubble": {{"view_node": 10, "azimuth": 0, "elevation": 0, "radius": 5}}}}}}}}}},
            {{"node_dock": {{"id": 12}}}},
            {{"node_set_dof": {{"id": 11, "value": -0.5}}}},
            {{"node_transient_set": {{"id": 11, "value": 1.0}}}},
            {{"node_keyframes_set": {{"id": 11, "track": {{"dof": {{"keys": [{{"time": 0, "value": 0, "tcb": {{"tension": 0, "continuity": 0, "bias": 0}}}}, {{"time": 4, "value": 0.5, "tcb": {{"tension": 0, "continuity": 0, "bias": 0}}}}]}}}}}}}},
            {{"node_seek": {{"time": 1}}}},
            {{"node_set_dof": {{"id": 11, "value": 0.75}}}},
            {{"open_workstation": {{"id": 1, "kind": {{"offscreen": {{"width": 64, "height": 48}}}}}}}},
            {{"set_colour_representation": {{"workstation": 1, "index": 9, "colour": [0.2, 0.4, 0.6]}}}},
            {{"set_representation": {{"workstation": 1, "index": 4, "representation": {{"edge": {{"flag": "on", "edgetype": 1, "width": 3, "colour": {{"indirect": 6}}}}}}}}}},
            {{"set_depth_cue_representation": {{"workstation": 1, "index": 1, "representation": {{"mode": "allowed", "reference_planes": [0.4, 0.6], "scaling": [0.2, 0.8], "colour": {{"indirect": 0}}}}}}}},
            {{"set_light_source_representation": {{"workstation": 1, "index": 2, "light": {{"ambient": {{"colour": [1, 0.66, 0.66]}}}}}}}},
            {{"set_view_representation3": {{"workstation": 1, "index": 3, "representation": {{"orientation": {identity}, "mapping": [[0.5,0,0,0],[0,0.5,0,0],[0,0,1,0],[0,0,0,1]], "clip_limits": {{"x_min": 0, "x_max": 1, "y_min": 0, "y_max": 1, "z_min": 0, "z_max": 1}}, "xy_clip": "clip", "back_clip": "clip", "front_clip": "clip"}}}}}},
            {{"set_view_transformation_input_priority": {{"workstation": 1, "index": 3, "reference": 0, "priority": "higher"}}}},
            {{"set_workstation_window3": {{"workstation": 1, "window": {{"x_min": 0, "x_max": 1, "y_min": 0, "y_max": 0.75, "z_min": 0, "z_max": 1}}}}}},
            {{"set_hlhsr_mode": {{"workstation": 1, "mode": "z_buffer"}}}},
            {{"set_filter": {{"workstation": 1, "kind": "highlighting", "filter": {{"inclusion": [1], "exclusion": []}}}}}},
            {{"post_structure": {{"workstation": 1, "structure": 1, "priority": 0.5}}}},
            {{"post_node": {{"workstation": 1, "node": 10, "priority": 0.5}}}},
            {{"post_structure": {{"workstation": 1, "structure": 2, "priority": 0.25}}}},
            {{"set_view_camera": {{"workstation": 1, "view_index": 1, "camera": 20}}}},
            {{"set_node_transient_display": {{"workstation": 1, "show": false, "colour": [1.0, 0.5, 0.0]}}}},
            {{"set_display_update_state": {{"workstation": 1, "deferral": "wait", "modification": "nive"}}}},
            {{"set_workstation_viewport3": {{"workstation": 1, "viewport": {{"x_min": 0, "x_max": 32, "y_min": 0, "y_max": 48, "z_min": 0, "z_max": 1}}}}}},
            {{"open_workstation": {{"id": 4, "kind": {{"offscreen": {{"width": 16, "height": 16}}}}}}}},
            {{"open_structure": {{"id": 3}}}},
            {{"polyline3": {{"points": [[0,0,0],[1,1,0]]}}}},
            {{"polyline3": {{"points": [[0,1,0],[1,0,0]]}}}},
            {{"set_element_pointer": {{"position": 1}}}}
        ]"#
        );
        serde_json::from_str(&script).unwrap()
    }

    fn apply_all(actor: &mut Actor, session: u64, ops: Vec<Operation>) {
        for (seq, op) in (1..).zip(ops) {
            let name = op.name();
            assert!(actor.apply(session, seq, op), "{name} was refused");
        }
    }

    /// Every node by identifier: its name, its father's identifier and
    /// `world_from_node`.
    fn node_summary(actor: &mut Actor) -> Vec<(i32, String, i32, [f64; 16])> {
        let mut ids: Vec<(i32, NodeId)> = actor.nodes.by_id.iter().map(|(&i, &n)| (i, n)).collect();
        ids.sort_unstable();
        ids.into_iter()
            .map(|(id, node)| {
                let hierarchy = &mut actor.nodes.hierarchy;
                let world_from_node = hierarchy.world_from_node(node).unwrap();
                let name = hierarchy.name(node).unwrap().to_owned();
                let father = hierarchy.father(node).unwrap();
                let father = father.map_or(-1, |f| actor.nodes.ids.get(&f).copied().unwrap_or(0));
                (id, name, father, world_from_node.to_cols_array())
            })
            .collect()
    }

    #[test]
    fn exported_state_rebuilds_the_same_state() {
        let mut original = actor();
        apply_all(&mut original, 1, varied_state());
        let exported = original.state_operations();

        let mut rebuilt = actor();
        apply_all(&mut rebuilt, 0, exported.clone());
        assert_eq!(rebuilt.state_operations(), exported);

        assert_eq!(rebuilt.store.ids(), original.store.ids());
        for id in original.store.ids() {
            let elements = |actor: &Actor| -> Vec<crate::css::Element> {
                actor.store.get(id).unwrap().iter().cloned().collect()
            };
            assert_eq!(elements(&rebuilt), elements(&original), "structure {id}");
        }
        let (a, b) = (node_summary(&mut original), node_summary(&mut rebuilt));
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert_eq!((x.0, &x.1, x.2), (y.0, &y.1, y.2));
            for (p, q) in x.3.iter().zip(&y.3) {
                assert!(
                    (p - q).abs() < 1e-12,
                    "node {}: {:?} against {:?}",
                    x.0,
                    x.3,
                    y.3
                );
            }
        }
        let posted = |actor: &Actor| actor.workstations[&1].posted();
        assert_eq!(posted(&rebuilt), posted(&original));
        assert_eq!(
            rebuilt.workstations[&1].transform().current_viewport,
            original.workstations[&1].transform().current_viewport
        );
        assert!(rebuilt.workstations[&1].transform().pending);
    }

    #[test]
    fn an_empty_server_exports_only_the_edit_mode() {
        assert_eq!(
            actor().state_operations(),
            vec![Operation::SetEditMode {
                mode: phigs_protocol::EditMode::Insert
            }]
        );
    }
}
