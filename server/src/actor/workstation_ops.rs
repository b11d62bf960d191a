//! Workstations: opening and closing, posting, tables, filters, the display
//! update state, pictures and workstation inquiries.
//!
//! What each function does, and the choices made where ISO 9592 leaves
//! room, is described with the workstation model in [`crate::workstation`].
//! Here the actor supplies what a workstation cannot know by itself: the
//! structure store, traversal (a workstation's picture is the traversal of
//! its posted structures), and the model version, a number that changes
//! with every function that may change the store or a table.

use phigs_protocol::{
    DeferralMode, ErrorCode, ModificationMode, Operation, RegenerationFlag, Reply, WorkstationType,
};

use super::apply::{bad_argument, ws_not_open, Failure, Outcome};
use super::node_display;
use super::node_ops::Nodes;
use super::render_thread::RenderJob;
use super::{Actor, SessionId};
use crate::css::StructureStore;
use crate::render::Viewport;
use crate::traverse;
use crate::workstation::{Picture, Workstation};

impl Actor {
    /// Applies a workstation operation (routed here by [`Actor::apply`]).
    pub(super) fn apply_workstation(
        &mut self,
        session: SessionId,
        seq: u64,
        op: Operation,
    ) -> Result<Outcome, Failure> {
        match op {
            Operation::OpenWorkstation { id, kind } => self.open_workstation(session, id, kind),
            Operation::CloseWorkstation { id } => {
                self.workstation(id)?;
                self.workstations.remove(&id);
                self.render.forget(id);
                self.close_window(id);
                Ok(Outcome::Done)
            }
            Operation::SetColourRepresentation {
                workstation,
                index,
                colour,
            } => {
                self.workstation_mut(workstation)?
                    .set_colour(index, colour)?;
                Ok(Outcome::Done)
            }
            Operation::SetRepresentation {
                workstation,
                index,
                representation,
            } => {
                self.workstation_mut(workstation)?
                    .set_representation(index, representation)?;
                Ok(Outcome::Done)
            }
            Operation::PostStructure {
                workstation,
                structure,
                priority,
            } => self.post_structure(workstation, structure, priority),
            Operation::UnpostStructure {
                workstation,
                structure,
            } => {
                self.workstation_mut(workstation)?.unpost(structure);
                Ok(Outcome::Done)
            }
            Operation::UnpostAllStructures { workstation } => {
                self.workstation_mut(workstation)?.unpost_all();
                Ok(Outcome::Done)
            }
            Operation::UpdateWorkstation {
                workstation,
                regeneration,
            } => {
                match regeneration {
                    RegenerationFlag::Perform => self.regenerate(workstation)?,
                    RegenerationFlag::Postpone => {
                        self.workstation(workstation)?;
                    }
                }
                Ok(Outcome::Done)
            }
            Operation::RedrawAllStructures { workstation, .. } => {
                self.regenerate(workstation)?;
                Ok(Outcome::Done)
            }
            Operation::SetViewRepresentation3 {
                workstation,
                index,
                representation,
            } => {
                self.workstation_mut(workstation)?
                    .set_view_representation(index, representation)?;
                Ok(Outcome::Done)
            }
            Operation::SetViewTransformationInputPriority {
                workstation,
                index,
                reference,
                priority,
            } => {
                self.workstation_mut(workstation)?
                    .set_view_input_priority(index, reference, priority)?;
                Ok(Outcome::Done)
            }
            Operation::SetWorkstationWindow3 {
                workstation,
                window,
            } => {
                self.workstation_mut(workstation)?.set_window(window)?;
                Ok(Outcome::Done)
            }
            Operation::SetWorkstationViewport3 {
                workstation,
                viewport,
            } => {
                self.workstation_mut(workstation)?.set_viewport(viewport)?;
                Ok(Outcome::Done)
            }
            Operation::SetFilter {
                workstation,
                kind,
                filter,
            } => {
                self.workstation_mut(workstation)?.set_filter(kind, filter);
                Ok(Outcome::Done)
            }
            Operation::SetHlhsrMode { workstation, mode } => {
                self.workstation_mut(workstation)?.set_hlhsr_mode(mode);
                Ok(Outcome::Done)
            }
            Operation::SetLightSourceRepresentation {
                workstation,
                index,
                light,
            } => {
                self.workstation_mut(workstation)?
                    .lights
                    .set(index, light)?;
                Ok(Outcome::Done)
            }
            Operation::SetDepthCueRepresentation {
                workstation,
                index,
                representation,
            } => {
                self.workstation_mut(workstation)?
                    .depth_cues
                    .set(index, representation)?;
                Ok(Outcome::Done)
            }
            Operation::InquireLightSourceRepresentation { workstation, index } => {
                let light = self.workstation(workstation)?.lights.inquire(index)?;
                Ok(Outcome::Reply(Reply::LightSourceRepresentation { light }))
            }
            Operation::InquireDepthCueRepresentation { workstation, index } => {
                let representation = self.workstation(workstation)?.depth_cues.inquire(index)?;
                Ok(Outcome::Reply(Reply::DepthCueRepresentation {
                    representation,
                }))
            }
            Operation::SetDisplayUpdateState {
                workstation,
                deferral,
                modification,
            } => {
                self.set_display_update_state(workstation, deferral, modification)?;
                Ok(Outcome::Done)
            }
            Operation::InquireSetOfOpenWorkstations => {
                Ok(Outcome::Reply(Reply::WorkstationIdentifiers {
                    ids: self.workstations.keys().copied().collect(),
                }))
            }
            Operation::InquireDisplayUpdateState { workstation } => {
                self.inquire_display_update_state(workstation)
            }
            Operation::InquireWorkstationTransformation3 { workstation } => {
                let transform = *self.workstation(workstation)?.transform();
                Ok(Outcome::Reply(Reply::WorkstationTransformation {
                    workstation,
                    update_pending: transform.pending,
                    requested_window: transform.requested_window,
                    current_window: transform.current_window,
                    requested_viewport: transform.requested_viewport,
                    current_viewport: transform.current_viewport,
                }))
            }
            Operation::InquireViewRepresentation { workstation, index } => {
                let (drawer, ws) = self.viewed(workstation)?;
                let entry = *ws.view_table().inquire(index)?;
                let nodes = drawer.nodes;
                if ws.view_camera(index).is_some() {
                    nodes.refresh_cameras();
                }
                Ok(Outcome::Reply(Reply::ViewRepresentation {
                    workstation,
                    index,
                    update_pending: entry.pending,
                    current: node_display::bound_view(nodes, ws, index, entry.current),
                    requested: node_display::bound_view(nodes, ws, index, entry.requested),
                }))
            }
            Operation::InquireRepresentation {
                workstation,
                table,
                index,
                returned,
            } => {
                let representation = self
                    .workstation(workstation)?
                    .representation(table, index, returned)?;
                Ok(Outcome::Reply(Reply::Representation {
                    workstation,
                    index,
                    representation,
                }))
            }
            Operation::InquireDefinedIndices { workstation, table } => {
                let indices = self.workstation(workstation)?.defined_indices(table);
                Ok(Outcome::Reply(Reply::DefinedIndices {
                    workstation,
                    table,
                    indices,
                }))
            }
            Operation::InquireFilter { workstation, kind } => {
                let filter = self.workstation(workstation)?.filter(kind).clone();
                Ok(Outcome::Reply(Reply::Filter {
                    workstation,
                    kind,
                    filter,
                }))
            }
            Operation::InquirePostedStructures { workstation } => {
                let posted = self.workstation(workstation)?.posted_structures();
                Ok(Outcome::Reply(Reply::PostedStructures {
                    workstation,
                    posted,
                }))
            }
            Operation::FetchImage {
                workstation,
                format,
            } => {
                let (mut drawer, ws) = self.viewed(workstation)?;
                let picture = match ws.picture_shown() {
                    Some(picture) => picture.clone(),
                    None => drawer.draw(ws),
                };
                let viewport = Viewport {
                    width: ws.width,
                    height: ws.height,
                };
                let job = RenderJob {
                    list: picture.list,
                    viewport,
                    background: picture.background,
                    workstation,
                    format,
                    seq,
                    outbound: self.outbound(session)?,
                };
                self.submit_render(session, job);
                Ok(Outcome::Deferred)
            }
            Operation::InquireTraversalTrace { workstation } => {
                let (mut drawer, ws) = self.viewed(workstation)?;
                let picture = drawer.draw(ws);
                Ok(Outcome::Reply(Reply::Trace {
                    workstation,
                    text: picture.list.to_trace(),
                }))
            }
            op => Err(bad_argument(format!(
                "{} is not a workstation function",
                op.name()
            ))),
        }
    }

    /// `open_workstation`; a window workstation's window is opened last, so
    /// that nothing is opened when an argument is refused.
    fn open_workstation(
        &mut self,
        session: SessionId,
        id: i32,
        kind: WorkstationType,
    ) -> Result<Outcome, Failure> {
        if self.workstations.contains_key(&id) {
            return Err((
                ErrorCode::DUP_WS_ID,
                format!("workstation {id} is already open"),
            ));
        }
        if self.workstations.len() >= self.limits.max_workstations as usize {
            return Err((
                ErrorCode::MAX_WS,
                format!(
                    "{} workstations are open, the most this server allows (max_workstations)",
                    self.workstations.len()
                ),
            ));
        }
        let (width, height, title) = match kind {
            WorkstationType::Offscreen { width, height } => (width, height, None),
            WorkstationType::Window {
                width,
                height,
                title,
            } => (width, height, Some(title)),
        };
        let pixels = u64::from(width) * u64::from(height);
        if pixels == 0 || pixels > self.limits.max_workstation_pixels {
            return Err((
                ErrorCode::NO_OPEN_WS,
                format!(
                    "a {width}x{height} workstation is outside the allowed size \
                     (1 to {} pixels, max_workstation_pixels)",
                    self.limits.max_workstation_pixels
                ),
            ));
        }
        let (width, height) = match title {
            Some(title) => self.open_window(session, id, width, height, title)?,
            None => (width, height),
        };
        self.workstations
            .insert(id, Workstation::offscreen(width, height));
        Ok(Outcome::Done)
    }

    /// `post_structure`: a structure that does not exist is created empty.
    fn post_structure(
        &mut self,
        workstation: i32,
        structure: i32,
        priority: f32,
    ) -> Result<Outcome, Failure> {
        self.workstation(workstation)?;
        if !(0.0..=1.0).contains(&priority) {
            return Err((
                ErrorCode::BAD_DISP_PRI,
                format!("display priority {priority} is not in [0, 1]"),
            ));
        }
        let max = self.limits.max_structures as usize;
        if !self.store.contains(structure) && self.store.len() >= max {
            return Err((
                ErrorCode::LIMIT_EXCEEDED,
                format!(
                    "structure {structure} does not exist and the store already holds \
                     {max} structures, the most allowed (max_structures)"
                ),
            ));
        }
        self.store.ensure(structure);
        self.workstation_mut(workstation)?.post(structure, priority);
        Ok(Outcome::Done)
    }

    /// Open workstation `id` with what draws its pictures.
    pub(super) fn viewed(&mut self, id: i32) -> Result<(Drawer<'_>, &Workstation), Failure> {
        let none_open = self.workstations.is_empty();
        let ws = self
            .workstations
            .get(&id)
            .ok_or_else(|| ws_not_open(id, none_open))?;
        let drawer = Drawer {
            store: &self.store,
            nodes: &mut self.nodes,
            max_depth: self.limits.max_execute_depth,
        };
        Ok((drawer, ws))
    }

    /// Open workstation `id`, to change, with what draws its pictures and
    /// the model version now.
    fn drawing(&mut self, id: i32) -> Result<(Drawer<'_>, &mut Workstation, u64), Failure> {
        let none_open = self.workstations.is_empty();
        let ws = self
            .workstations
            .get_mut(&id)
            .ok_or_else(|| ws_not_open(id, none_open))?;
        let drawer = Drawer {
            store: &self.store,
            nodes: &mut self.nodes,
            max_depth: self.limits.max_execute_depth,
        };
        Ok((drawer, ws, self.model_version))
    }

    /// `update_workstation` (PERFORM) and `redraw_all_structures`.
    fn regenerate(&mut self, id: i32) -> Result<(), Failure> {
        let (mut drawer, ws, version) = self.drawing(id)?;
        ws.regenerate(|ws| drawer.draw(ws), version);
        self.window_regenerated(id);
        Ok(())
    }

    fn set_display_update_state(
        &mut self,
        id: i32,
        deferral: DeferralMode,
        modification: ModificationMode,
    ) -> Result<(), Failure> {
        let (mut drawer, ws, version) = self.drawing(id)?;
        ws.set_display_update_state(deferral, modification, |ws| drawer.draw(ws), version);
        self.window_regenerated(id);
        Ok(())
    }

    fn inquire_display_update_state(&mut self, id: i32) -> Result<Outcome, Failure> {
        let (mut drawer, ws, version) = self.drawing(id)?;
        let visual_state = ws.visual_state(|ws| drawer.draw(ws), version);
        Ok(Outcome::Reply(Reply::DisplayUpdateState {
            workstation: id,
            deferral: ws.deferral_mode(),
            modification: ws.modification_mode(),
            surface_empty: ws.surface_empty(),
            visual_state,
        }))
    }
}

/// Draws workstation pictures from the structure store and the data
/// hierarchy.
pub(super) struct Drawer<'a> {
    store: &'a StructureStore,
    /// The hierarchy: mutable because reading global transforms brings
    /// them up to date and cameras are refreshed before they are read.
    nodes: &'a mut Nodes,
    max_depth: u32,
}

impl Drawer<'_> {
    /// The picture traversal of what `ws` has posted (structures and node
    /// branches, see [`node_display`]) makes from the store, the hierarchy
    /// and the workstation's tables as they are now.
    pub(super) fn draw(&mut self, ws: &Workstation) -> Picture {
        let (roots, tables) = node_display::node_scene(self.nodes, ws);
        Picture {
            list: traverse::traverse_roots(self.store, &roots, &tables, self.max_depth),
            background: ws.colours.background(),
            surface_empty: ws.nothing_posted(),
        }
    }
}
