//! The data hierarchy on workstations: posting node branches
//! (`post_node`, `unpost_node`, `inquire_posted_nodes`), the transient
//! display (`set_node_transient_display`) and views bound to CAMERA nodes
//! (`set_view_camera`), and what drawing a workstation takes from the
//! hierarchy ([`node_scene`]).
//!
//! A posted branch draws, in its place among the posted structures, every
//! FIGURE node in it (depth first, children in creation order): the
//! figure's structure network traversed as if it were posted, every
//! composite modelling transform premultiplied by the node's
//! `world_from_node`. When the workstation shows transient states, each
//! figure a transient value influences is drawn once more at its transient
//! `world_from_node`, entirely in the transient colour, after every figure
//! of the branch in its current state. Each LIGHT node in a posted branch
//! places its light table entry: the entry's position and direction are
//! read in the LIGHT node's frame (the stored entry is unchanged; later
//! LIGHT nodes win for the same index; an undefined entry is ignored).
//!
//! A view bound to a CAMERA is drawn, and inquired, with orientation
//! matrix the camera's `camera_from_world` and mapping matrix its
//! parameters' `npc_from_view`; its clip limits and indicators stay the
//! view representation's. A binding whose camera was deleted draws the
//! view representation as it is.
//!
//! Checks, in this order: the workstation (3 when none is open, 54), the
//! display priority (208), the view index (115 below 1, 150 beyond the
//! table), the node (9101), that it is a CAMERA (9113), the transient
//! colour (118). Unposting a branch that is not posted does nothing.

use std::collections::BTreeMap;

use glam::{DMat4, Mat4};
use phigs_protocol::{
    DepthCueRepresentation, EdgeBundle, ErrorCode, HlhsrMode, InteriorBundle, LightSource, Limits3,
    Matrix4, NameFilter, Operation, Pattern, PolylineBundle, PolymarkerBundle, PostedNode, Reply,
    TextBundle, ViewRepresentation,
};

use super::apply::{bad_argument, Failure, Outcome};
use super::node_ops::{camera_parameters, Nodes};
use super::Actor;
use crate::hierarchy::{NodeId, NodeKind, PlacedLight};
use crate::traverse::{Root, WorkstationTables};
use crate::workstation::{Posted, Workstation};

impl Actor {
    /// Applies a node display operation (routed here by [`Actor::apply`]).
    pub(super) fn apply_node_display(&mut self, op: Operation) -> Result<Outcome, Failure> {
        match op {
            Operation::PostNode {
                workstation,
                node,
                priority,
            } => {
                self.workstation(workstation)?;
                if !(0.0..=1.0).contains(&priority) {
                    return Err((
                        ErrorCode::BAD_DISP_PRI,
                        format!("display priority {priority} is not in [0, 1]"),
                    ));
                }
                let node = self.nodes.node(node)?;
                let ws = self.live_workstation(workstation)?;
                ws.post_node(node, priority);
            }
            Operation::UnpostNode { workstation, node } => {
                self.workstation(workstation)?;
                let node = self.nodes.node(node)?;
                self.live_workstation(workstation)?.unpost_node(node);
            }
            Operation::InquirePostedNodes { workstation } => {
                let ws = self.workstation(workstation)?;
                let nodes = ws
                    .posted_nodes()
                    .into_iter()
                    .filter_map(|(node, priority)| {
                        let id = *self.nodes.ids.get(&node)?;
                        Some(PostedNode { node: id, priority })
                    })
                    .collect();
                return Ok(Outcome::Reply(Reply::PostedNodes { nodes }));
            }
            Operation::SetNodeTransientDisplay {
                workstation,
                show,
                colour,
            } => {
                self.workstation_mut(workstation)?
                    .set_transient_display(show, colour)?;
            }
            Operation::SetViewCamera {
                workstation,
                view_index,
                camera,
            } => {
                self.workstation(workstation)?;
                Workstation::check_bindable_view(view_index)?;
                let camera = match camera {
                    Some(id) => Some(self.camera(id)?),
                    None => None,
                };
                self.live_workstation(workstation)?
                    .bind_view_camera(view_index, camera)?;
            }
            op => {
                return Err(bad_argument(format!(
                    "{} is not a node display operation",
                    op.name()
                )))
            }
        }
        Ok(Outcome::Done)
    }

    /// Open workstation `id`, its postings and bindings of deleted nodes
    /// dropped.
    fn live_workstation(&mut self, id: i32) -> Result<&mut Workstation, Failure> {
        let hierarchy = &self.nodes.hierarchy;
        let none_open = self.workstations.is_empty();
        let ws = self
            .workstations
            .get_mut(&id)
            .ok_or_else(|| super::apply::ws_not_open(id, none_open))?;
        ws.retain_nodes(|node| hierarchy.kind(node).is_ok());
        Ok(ws)
    }

    /// The CAMERA node the application calls `id`: 9101 when there is no
    /// such node, 9113 when it is not a CAMERA.
    fn camera(&self, id: i32) -> Result<NodeId, Failure> {
        let node = self.nodes.node(id)?;
        match self.nodes.hierarchy.kind(node) {
            Ok(NodeKind::Camera) => Ok(node),
            _ => Err((
                ErrorCode::NOT_A_CAMERA,
                format!("node {id} is not a CAMERA node"),
            )),
        }
    }
}

/// The orientation (`camera_from_world`) and mapping (`npc_from_view`)
/// matrices of the CAMERA node `camera` (cameras refreshed by the caller);
/// `None` when it no longer exists or its view mapping cannot be made.
pub(super) fn camera_matrices(nodes: &mut Nodes, camera: NodeId) -> Option<(Matrix4, Matrix4)> {
    if !matches!(nodes.hierarchy.kind(camera), Ok(NodeKind::Camera)) {
        return None;
    }
    let camera_from_world = nodes.hierarchy.global(camera).ok()?.inverse;
    let parameters = camera_parameters(&nodes.camera_spec(camera)).ok()?;
    let npc_from_view = parameters.view_mapping().npc_from_view().ok()?;
    Some((matrix4(&camera_from_world), matrix4(&npc_from_view)))
}

/// `view` with the matrices of the camera `ws` binds view `index` to, if
/// it binds it to one that exists (cameras refreshed by the caller).
pub(super) fn bound_view(
    nodes: &mut Nodes,
    ws: &Workstation,
    index: i32,
    view: ViewRepresentation,
) -> ViewRepresentation {
    let matrices = ws
        .view_camera(index)
        .and_then(|camera| camera_matrices(nodes, camera));
    match matrices {
        Some((orientation, mapping)) => ViewRepresentation {
            orientation,
            mapping,
            ..view
        },
        None => view,
    }
}

/// What `ws` draws, in drawing order, and the tables it is drawn with:
/// its posted structures and the FIGURE nodes of its posted branches
/// (transient states after each branch, when shown), and its tables with
/// camera-bound views and LIGHT-placed light sources. Refreshes the
/// cameras first.
pub(super) fn node_scene<'a>(
    nodes: &mut Nodes,
    ws: &'a Workstation,
) -> (Vec<Root>, NodeTables<'a>) {
    let posted = ws.posted();
    let mut roots = Vec::with_capacity(posted.len());
    let mut placed_lights = Vec::new();
    let transient = ws.transient_display();
    let mut views = Vec::new();
    if posted.iter().any(|p| matches!(p, Posted::Node(_))) || ws.view_cameras().next().is_some() {
        nodes.refresh_cameras();
    }
    for posted in posted {
        let node = match posted {
            Posted::Structure(structure) => {
                roots.push(Root::posted(structure));
                continue;
            }
            Posted::Node(node) => node,
        };
        let (Ok(figures), Ok(lights)) = (
            nodes.hierarchy.branch_figures(node),
            nodes.hierarchy.branch_lights(node),
        ) else {
            continue;
        };
        roots.extend(figures.iter().map(|figure| Root {
            structure: figure.structure,
            world_from_root: figure.world_from_node.as_mat4(),
            recolour: None,
        }));
        if transient.show {
            roots.extend(figures.iter().filter_map(|figure| {
                Some(Root {
                    structure: figure.structure,
                    world_from_root: figure.transient_world_from_node?.as_mat4(),
                    recolour: Some(transient.colour),
                })
            }));
        }
        placed_lights.extend(lights);
    }
    for (index, camera) in ws.view_cameras() {
        let (Some(view), Some((orientation, mapping))) =
            (ws.current_view(index), camera_matrices(nodes, camera))
        else {
            continue;
        };
        views.push((
            index,
            ViewRepresentation {
                orientation,
                mapping,
                ..*view
            },
        ));
    }
    let lights = (!placed_lights.is_empty()).then(|| place_lights(ws, &placed_lights));
    (roots, NodeTables { ws, views, lights })
}

/// The workstation's light sources with the entries LIGHT nodes place
/// moved into the world from the nodes' frames.
fn place_lights(ws: &Workstation, placed: &[PlacedLight]) -> Vec<(i32, LightSource)> {
    let mut lights: BTreeMap<i32, LightSource> = ws.lights.defined().collect();
    for placement in placed {
        let Some(stored) = ws.lights.get(placement.light_index) else {
            continue;
        };
        let world_from_light = placement.world_from_node.as_mat4();
        lights.insert(
            placement.light_index,
            light_in_world(stored, &world_from_light),
        );
    }
    lights.into_iter().collect()
}

/// `light`, its position and direction read in the frame
/// `world_from_light` takes into the world.
fn light_in_world(light: &LightSource, world_from_light: &Mat4) -> LightSource {
    let point = |p: [f32; 3]| world_from_light.transform_point3(p.into()).to_array();
    let vector = |v: [f32; 3]| world_from_light.transform_vector3(v.into()).to_array();
    match *light {
        LightSource::Ambient { colour } => LightSource::Ambient { colour },
        LightSource::Directional { colour, direction } => LightSource::Directional {
            colour,
            direction: vector(direction),
        },
        LightSource::Positional {
            colour,
            position,
            attenuation,
        } => LightSource::Positional {
            colour,
            position: point(position),
            attenuation,
        },
        LightSource::Spot {
            colour,
            position,
            direction,
            concentration,
            attenuation,
            spread_angle,
        } => LightSource::Spot {
            colour,
            position: point(position),
            direction: vector(direction),
            concentration,
            attenuation,
            spread_angle,
        },
    }
}

/// A double precision matrix as a wire matrix, row by row.
fn matrix4(m: &DMat4) -> Matrix4 {
    let rows = m.transpose().to_cols_array_2d();
    Matrix4 {
        rows: rows.map(|row| row.map(|v| v as f32)),
    }
}

/// A workstation's tables with the views bound to cameras and the light
/// sources LIGHT nodes place; everything else is the workstation's.
pub(super) struct NodeTables<'a> {
    ws: &'a Workstation,
    /// The current representations of the camera-bound views.
    views: Vec<(i32, ViewRepresentation)>,
    /// The light sources, when LIGHT nodes place some.
    lights: Option<Vec<(i32, LightSource)>>,
}

impl WorkstationTables for NodeTables<'_> {
    fn colour(&self, index: i32) -> [f32; 3] {
        self.ws.colour(index)
    }

    fn polyline_bundle(&self, index: i32) -> Option<PolylineBundle> {
        self.ws.polyline_bundle(index)
    }

    fn polymarker_bundle(&self, index: i32) -> Option<PolymarkerBundle> {
        self.ws.polymarker_bundle(index)
    }

    fn text_bundle(&self, index: i32) -> Option<TextBundle> {
        self.ws.text_bundle(index)
    }

    fn interior_bundle(&self, index: i32) -> Option<InteriorBundle> {
        self.ws.interior_bundle(index)
    }

    fn edge_bundle(&self, index: i32) -> Option<EdgeBundle> {
        self.ws.edge_bundle(index)
    }

    fn pattern(&self, index: i32) -> Option<Pattern> {
        WorkstationTables::pattern(self.ws, index)
    }

    fn view(&self, index: i32) -> Option<ViewRepresentation> {
        match self.views.iter().find(|(i, _)| *i == index) {
            Some((_, view)) => Some(*view),
            None => self.ws.view(index),
        }
    }

    fn highlighting_filter(&self) -> &NameFilter {
        self.ws.highlighting_filter()
    }

    fn invisibility_filter(&self) -> &NameFilter {
        self.ws.invisibility_filter()
    }

    fn workstation_window(&self) -> Limits3 {
        self.ws.workstation_window()
    }

    fn workstation_viewport(&self) -> Option<Limits3> {
        self.ws.workstation_viewport()
    }

    fn hlhsr_mode(&self) -> HlhsrMode {
        self.ws.hlhsr_mode()
    }

    fn light_sources(&self) -> Vec<(i32, LightSource)> {
        match &self.lights {
            Some(lights) => lights.clone(),
            None => self.ws.light_sources(),
        }
    }

    fn depth_cues(&self) -> Vec<(i32, DepthCueRepresentation)> {
        self.ws.depth_cues()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use glam::{DVec3, Vec3};

    use super::*;
    use crate::hierarchy::NodeId;

    fn placed(light_index: i32, world_from_node: DMat4) -> PlacedLight {
        PlacedLight {
            node: NodeId::WORLD,
            light_index,
            world_from_node,
        }
    }

    fn near(a: [f32; 3], b: [f32; 3]) -> bool {
        (Vec3::from(a) - Vec3::from(b)).abs().max_element() < 1e-6
    }

    #[test]
    fn light_positions_and_directions_are_read_in_the_light_nodes_frame() {
        // T(0, 2, 0) Rz(90): points (x, y, z) -> (-y, x + 2, z),
        // directions (x, y, z) -> (-y, x, z).
        let world_from_light = (DMat4::from_translation(DVec3::new(0.0, 2.0, 0.0))
            * DMat4::from_rotation_z(std::f64::consts::FRAC_PI_2))
        .as_mat4();
        let spot = LightSource::Spot {
            colour: [1.0, 0.0, 0.0],
            position: [1.0, 0.0, 0.0],
            direction: [1.0, 0.0, 0.0],
            concentration: 2.0,
            attenuation: [1.0, 0.0],
            spread_angle: 0.5,
        };
        let LightSource::Spot {
            position,
            direction,
            colour,
            concentration,
            ..
        } = light_in_world(&spot, &world_from_light)
        else {
            panic!("a spot light stays a spot light");
        };
        // The position (1, 0, 0) turns to (0, 1, 0), then moves to (0, 3, 0);
        // the direction only turns.
        assert!(near(position, [0.0, 3.0, 0.0]), "{position:?}");
        assert!(near(direction, [0.0, 1.0, 0.0]), "{direction:?}");
        assert_eq!((colour, concentration), ([1.0, 0.0, 0.0], 2.0));
        let ambient = LightSource::Ambient { colour: [0.5; 3] };
        assert_eq!(light_in_world(&ambient, &world_from_light), ambient);
    }

    #[test]
    fn later_light_nodes_win_and_undefined_entries_are_ignored() {
        let mut ws = Workstation::offscreen(8, 8);
        let light = LightSource::Positional {
            colour: [1.0; 3],
            position: [0.0, 0.0, 1.0],
            attenuation: [1.0, 0.0],
        };
        ws.lights.set(2, light).unwrap();
        let up = |z: f64| DMat4::from_translation(DVec3::new(0.0, 0.0, z));
        let lights = place_lights(
            &ws,
            &[placed(2, up(5.0)), placed(2, up(1.0)), placed(3, up(7.0))],
        );
        // Entry 1 (predefined ambient) as it is; entry 2 placed by the
        // last LIGHT node from the stored entry: (0, 0, 1) + (0, 0, 1);
        // entry 3 undefined, so not made.
        assert_eq!(lights.len(), 2);
        assert_eq!(lights[0], (1, crate::workstation::LightTable::PREDEFINED));
        let (index, LightSource::Positional { position, .. }) = lights[1] else {
            panic!("entry 2 stays positional");
        };
        assert_eq!(index, 2);
        assert!(near(position, [0.0, 0.0, 2.0]), "{position:?}");
        // The table itself is unchanged.
        assert_eq!(ws.lights.get(2), Some(&light));
    }

    #[test]
    fn wire_matrices_are_row_by_row() {
        let m = matrix4(&DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0)));
        assert_eq!(m, Matrix4::translation(1.0, 2.0, 3.0));
    }
}
