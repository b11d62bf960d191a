//! Workstations: their tables, their lists of posted structures and their
//! display update state, as ISO 9592's workstation state list describes
//! them, for Phigs's offscreen workstation type (whose capabilities are the
//! workstation description table in [`description`]).
//!
//! # Reading the tables
//!
//! Traversal and tessellation read a workstation through
//! [`Workstation::colours`] and the getters: the `*_representation` methods
//! give a bundle or pattern as the workstation realises it (`None` for an
//! index the table does not define: ISO 9592 then uses entry 1),
//! [`Workstation::current_view`], [`Workstation::transform`] (the current
//! window and viewport), [`Workstation::filter`] and
//! [`Workstation::traversal_roots`]. The predefined entries are listed in
//! `bundles.rs` and `views.rs`.
//!
//! # Posting
//!
//! Display priorities are in [0, 1] (error 208 otherwise); a higher priority
//! is drawn later, equal priorities in posting order. Posting a structure
//! that is already posted changes its priority and makes it the most
//! recently posted one among equal priorities, as the PHIGS reference
//! implementation (PEX-SI) does: re-posting is unposting and posting again.
//! Posting a structure that does not exist creates it, empty (ISO 9592, as
//! the NIST tests and PEX-SI read it). Unposting a structure that is not
//! posted, or does not exist, does nothing and is no error (NIST 05.03/01).
//! Deleting a structure unposts it everywhere
//! ([`Workstation::remove_structure`]); changing a structure's identifier or
//! references moves its postings to the new identifier
//! ([`Workstation::rename_structure`], NIST 02.01.03.02/03).
//!
//! Node branches of the data hierarchy are posted in the same list
//! ([`Workstation::post_node`]): they take their place among the posted
//! structures by priority, equal priorities in posting order across
//! structures and nodes alike, and re-posting a branch is unposting and
//! posting it again. `unpost_all_structures` leaves them posted. A posting
//! names the node itself, not the application's identifier, so a deleted
//! node's posting shows nothing and never shows a node created later under
//! the same identifier ([`Workstation::retain_nodes`] drops such postings).
//!
//! # Nodes on the workstation
//!
//! A view other than view 0 may be bound to a CAMERA node
//! ([`Workstation::bind_view_camera`]): it is then drawn with the camera's
//! matrices in place of its orientation and mapping. Transient states of
//! posted figures are shown by default, in orange (1, 0.5, 0)
//! ([`Workstation::transient_display`]).
//!
//! # Display update state
//!
//! The deferral mode says when the picture is brought up to date, the
//! modification mode what may be done in between. The defaults are ASAP and
//! NIVE. In ASAP every change shows at once: requested views, window and
//! viewport become current as they are set, a fetched picture is traversed
//! afresh, and the state of visual representation is always CORRECT.
//!
//! In the other modes the workstation keeps the [`Picture`] its last
//! regeneration made, and `fetch_image` shows that picture until the next
//! regeneration: `update_workstation` with PERFORM, `redraw_all_structures`,
//! or a change of deferral mode to ASAP. Requested views, window and
//! viewport stay PENDING until then. Choices for this workstation type:
//!
//! - No input happens on an offscreen workstation, so BNIG and BNIL behave
//!   as WAIT, and ASTI ("at some time") never chooses to regenerate either.
//! - Every change to the picture is of category IRG and this workstation
//!   has no quick update or simulation: UWOR and UQUM therefore behave as
//!   NIVE (the picture changes only at a regeneration), and the state of
//!   visual representation is never SIMULATED. `update_workstation` with
//!   POSTPONE has nothing it could do without regenerating, so it does
//!   nothing.
//! - The state of visual representation is DEFERRED when a view, window or
//!   viewport is pending or the kept picture differs from what traversal of
//!   the structure store and tables makes now; otherwise CORRECT. A change
//!   that cannot show (an edit to a structure that is not posted) leaves it
//!   CORRECT.
//! - The display surface is NOTEMPTY when the picture shown was made with
//!   structures posted (the NIST reading: a correct picture with postings
//!   is not empty, even if nothing in it is visible).
//! - `redraw_all_structures` regenerates whatever its control flag: clearing
//!   an empty surface changes nothing.
//!
//! The HLHSR mode (`set_hlhsr_mode`, default NONE) has a requested and a
//! current value, as the view table does: the requested mode becomes
//! current at once in ASAP and otherwise at the next regeneration, and while
//! it differs from the current one the state of visual representation is
//! DEFERRED.
//!
//! Filters are stored as name sets: sorted, without duplicates.
//!
//! The light source and depth cue tables (PHIGS PLUS) are described in
//! `lights.rs`; their changes show at the next traversal, like the colour
//! table's.

mod bundles;
mod colour_table;
pub mod description;
mod lights;
mod pick;
mod views;

pub use bundles::{Bundles, IndexedTable};
pub use colour_table::ColourTable;
pub use lights::{DepthCueTable, LightTable};
pub use pick::{PickDevice, PickDevices, PICK_DEVICES};
pub use views::{ViewEntry, ViewTable, WorkstationTransform};

use std::collections::BTreeMap;

use phigs_protocol::{
    DeferralMode, EdgeBundle, ErrorCode, FilterKind, HlhsrMode, InteriorBundle, Limits3,
    ModificationMode, NameFilter, Pattern, PolylineBundle, PolymarkerBundle, PostedStructure,
    RelativePriority, Representation, ReturnedValues, TableKind, TextBundle, ViewRepresentation,
    VisualState,
};

use crate::checks;
use crate::hierarchy::NodeId;
use crate::traverse::DrawList;

/// Why a workstation function was refused: its error number and a message
/// for people.
pub type Refusal = (ErrorCode, String);

/// What a workstation's display surface shows: the draw list and background
/// of its last regeneration.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// What was drawn.
    pub list: DrawList,
    /// The background colour it was drawn on.
    pub background: [f32; 3],
    /// Whether no structure was posted when it was made.
    pub surface_empty: bool,
}

/// The kept picture of a deferring workstation and the model version (see
/// [`Workstation::visual_state`]) at which it was last known to be correct.
#[derive(Clone, Debug)]
struct Shown {
    picture: Picture,
    correct_at: u64,
}

/// An open workstation.
#[derive(Clone, Debug)]
pub struct Workstation {
    /// Width of the display surface in pixels.
    pub width: u32,
    /// Height of the display surface in pixels.
    pub height: u32,
    /// The colour table; index 0 is the background.
    pub colours: ColourTable,
    /// The pick devices.
    pub pick: PickDevices,
    /// The light source table.
    pub lights: LightTable,
    /// The depth cue table.
    pub depth_cues: DepthCueTable,
    bundles: Bundles,
    views: ViewTable,
    transform: WorkstationTransform,
    highlighting: NameFilter,
    invisibility: NameFilter,
    deferral: DeferralMode,
    modification: ModificationMode,
    requested_hlhsr_mode: HlhsrMode,
    current_hlhsr_mode: HlhsrMode,
    shown: Option<Shown>,
    postings: Vec<Posting>,
    next_posting: u64,
    view_cameras: BTreeMap<i32, NodeId>,
    transient_display: TransientDisplay,
}

/// What a posting shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Posted {
    /// A posted structure.
    Structure(i32),
    /// A posted node branch, by its root.
    Node(NodeId),
}

#[derive(Clone, Copy, Debug)]
struct Posting {
    posted: Posted,
    priority: f32,
    order: u64,
}

/// Whether and how a workstation shows the transient states of posted
/// figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransientDisplay {
    /// Whether transient states are shown.
    pub show: bool,
    /// The colour they are drawn in.
    pub colour: [f32; 3],
}

impl Default for TransientDisplay {
    /// Shown, in orange.
    fn default() -> Self {
        Self {
            show: true,
            colour: [1.0, 0.5, 0.0],
        }
    }
}

impl Workstation {
    /// An offscreen workstation of `width` x `height` pixels with the
    /// default tables, deferral mode ASAP and modification mode NIVE.
    pub fn offscreen(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            colours: ColourTable::default(),
            pick: PickDevices::new(width, height),
            lights: LightTable::default(),
            depth_cues: DepthCueTable::default(),
            bundles: Bundles::default(),
            views: ViewTable::default(),
            transform: WorkstationTransform::new(width, height),
            highlighting: NameFilter::default(),
            invisibility: NameFilter::default(),
            deferral: DeferralMode::Asap,
            modification: ModificationMode::Nive,
            requested_hlhsr_mode: HlhsrMode::None,
            current_hlhsr_mode: HlhsrMode::None,
            shown: None,
            postings: Vec::new(),
            next_posting: 0,
            view_cameras: BTreeMap::new(),
            transient_display: TransientDisplay::default(),
        }
    }

    // Posting.

    /// Posts `structure` with `priority` (the caller has checked it is in
    /// [0, 1]); a structure already posted gets the new priority and counts
    /// as posted last among equal priorities.
    pub fn post(&mut self, structure: i32, priority: f32) {
        self.insert_posting(Posted::Structure(structure), priority);
    }

    /// Removes `structure` from the posted list; returns whether it was there.
    pub fn unpost(&mut self, structure: i32) -> bool {
        self.remove_posting(Posted::Structure(structure))
    }

    /// Removes every posted structure from the posted list; posted node
    /// branches stay.
    pub fn unpost_all(&mut self) {
        self.postings
            .retain(|p| !matches!(p.posted, Posted::Structure(_)));
    }

    /// Posts the node branch rooted at `node` with `priority` (the caller
    /// has checked it is in [0, 1]), as [`Workstation::post`] posts a
    /// structure.
    pub fn post_node(&mut self, node: NodeId, priority: f32) {
        self.insert_posting(Posted::Node(node), priority);
    }

    /// Removes the node branch rooted at `node` from the posted list;
    /// returns whether it was there.
    pub fn unpost_node(&mut self, node: NodeId) -> bool {
        self.remove_posting(Posted::Node(node))
    }

    /// Keeps only the posted node branches and view camera bindings whose
    /// node `alive` says still exists.
    pub fn retain_nodes(&mut self, alive: impl Fn(NodeId) -> bool) {
        self.postings.retain(|p| match p.posted {
            Posted::Node(node) => alive(node),
            Posted::Structure(_) => true,
        });
        self.view_cameras.retain(|_, node| alive(*node));
    }

    /// The posted node branches in traversal order, with their priorities.
    pub fn posted_nodes(&self) -> Vec<(NodeId, f32)> {
        self.postings
            .iter()
            .filter_map(|p| match p.posted {
                Posted::Node(node) => Some((node, p.priority)),
                Posted::Structure(_) => None,
            })
            .collect()
    }

    /// Whether nothing, structure or node branch, is posted.
    pub fn nothing_posted(&self) -> bool {
        self.postings.is_empty()
    }

    /// Everything posted, structures and node branches, in traversal order.
    pub fn posted(&self) -> Vec<Posted> {
        self.postings.iter().map(|p| p.posted).collect()
    }

    fn insert_posting(&mut self, posted: Posted, priority: f32) {
        self.remove_posting(posted);
        let posting = Posting {
            posted,
            priority,
            order: self.next_posting,
        };
        self.next_posting += 1;
        let at = self
            .postings
            .partition_point(|p| (p.priority, p.order) <= (posting.priority, posting.order));
        self.postings.insert(at, posting);
    }

    fn remove_posting(&mut self, posted: Posted) -> bool {
        let before = self.postings.len();
        self.postings.retain(|p| p.posted != posted);
        before != self.postings.len()
    }

    /// What deleting `structure` from the structure store does to the
    /// workstation: the structure is unposted. Returns whether it was posted.
    pub fn remove_structure(&mut self, structure: i32) -> bool {
        self.unpost(structure)
    }

    /// What changing structure identifier `old` to `new` (or changing the
    /// references to `old` into references to `new`) does to the posted
    /// list: where `old` was posted, `new` is posted with `old`'s priority
    /// and place, unless `new` is posted already, in which case `new` keeps
    /// its own posting and `old`'s is removed.
    pub fn rename_structure(&mut self, old: i32, new: i32) {
        if old == new {
            return;
        }
        let (old, new) = (Posted::Structure(old), Posted::Structure(new));
        let Some(at) = self.postings.iter().position(|p| p.posted == old) else {
            return;
        };
        if self.postings.iter().any(|p| p.posted == new) {
            self.postings.remove(at);
        } else {
            self.postings[at].posted = new;
        }
    }

    /// The posted structures in traversal order, for
    /// `inquire_posted_structures`.
    pub fn posted_structures(&self) -> Vec<PostedStructure> {
        self.postings
            .iter()
            .filter_map(|p| match p.posted {
                Posted::Structure(structure) => Some(PostedStructure {
                    structure,
                    priority: p.priority,
                }),
                Posted::Node(_) => None,
            })
            .collect()
    }

    /// Posted structure identifiers in traversal order.
    pub fn traversal_roots(&self) -> Vec<i32> {
        self.postings
            .iter()
            .filter_map(|p| match p.posted {
                Posted::Structure(structure) => Some(structure),
                Posted::Node(_) => None,
            })
            .collect()
    }

    // Nodes on the workstation.

    /// Binds view `index` to the CAMERA node `camera` (the caller has
    /// checked it is one), or unbinds it (`None`): error 115 for an index
    /// below 1 (view 0 cannot be bound), 150 beyond the view table.
    pub fn bind_view_camera(&mut self, index: i32, camera: Option<NodeId>) -> Result<(), Refusal> {
        Self::check_bindable_view(index)?;
        match camera {
            Some(camera) => self.view_cameras.insert(index, camera),
            None => self.view_cameras.remove(&index),
        };
        Ok(())
    }

    /// Error 115 for a view index below 1, 150 beyond the view table: the
    /// views that cannot be bound to a camera.
    pub fn check_bindable_view(index: i32) -> Result<(), Refusal> {
        if index < 1 {
            return Err((
                ErrorCode::VIEW_INDX_LT_1,
                format!("view index {index} is less than one; view 0 cannot be bound to a camera"),
            ));
        }
        if usize::try_from(index).map_or(true, |i| i >= description::VIEW_TABLE_SIZE) {
            return Err((
                ErrorCode::MAX_VIEW,
                format!(
                    "view index {index} is beyond the view table, which has indices 0 to {}",
                    description::VIEW_TABLE_SIZE - 1
                ),
            ));
        }
        Ok(())
    }

    /// The CAMERA node view `index` is bound to.
    pub fn view_camera(&self, index: i32) -> Option<NodeId> {
        self.view_cameras.get(&index).copied()
    }

    /// The views bound to CAMERA nodes, by view index ascending.
    pub fn view_cameras(&self) -> impl Iterator<Item = (i32, NodeId)> + '_ {
        self.view_cameras
            .iter()
            .map(|(&index, &node)| (index, node))
    }

    /// Whether and how transient states are shown.
    pub fn transient_display(&self) -> TransientDisplay {
        self.transient_display
    }

    /// Sets whether and in which colour transient states are shown; error
    /// 118 for a colour component outside [0, 1].
    pub fn set_transient_display(&mut self, show: bool, colour: [f32; 3]) -> Result<(), Refusal> {
        if !colour.iter().all(|c| (0.0..=1.0).contains(c)) {
            return Err((
                ErrorCode::BAD_COLR,
                format!("colour {colour:?} has a component outside [0, 1]"),
            ));
        }
        self.transient_display = TransientDisplay { show, colour };
        Ok(())
    }

    // Tables, as traversal reads them.

    /// Polyline bundle `index` as realised, or `None` where it is not defined.
    pub fn polyline_representation(&self, index: i32) -> Option<PolylineBundle> {
        let bundle = self.bundles.polyline.get(index)?;
        Some(bundles::realised_polyline(bundle, &self.colours))
    }

    /// Polymarker bundle `index` as realised, or `None` where it is not
    /// defined.
    pub fn polymarker_representation(&self, index: i32) -> Option<PolymarkerBundle> {
        let bundle = self.bundles.polymarker.get(index)?;
        Some(bundles::realised_polymarker(bundle, &self.colours))
    }

    /// Text bundle `index` as realised, or `None` where it is not defined.
    pub fn text_representation(&self, index: i32) -> Option<TextBundle> {
        let bundle = self.bundles.text.get(index)?;
        Some(bundles::realised_text(bundle, &self.colours))
    }

    /// Interior bundle `index` as realised, or `None` where it is not
    /// defined.
    pub fn interior_representation(&self, index: i32) -> Option<InteriorBundle> {
        let bundle = self.bundles.interior.get(index)?;
        Some(bundles::realised_interior(
            bundle,
            &self.colours,
            &self.bundles,
        ))
    }

    /// Edge bundle `index` as realised, or `None` where it is not defined.
    pub fn edge_representation(&self, index: i32) -> Option<EdgeBundle> {
        let bundle = self.bundles.edge.get(index)?;
        Some(bundles::realised_edge(bundle, &self.colours))
    }

    /// Pattern `index` as realised, or `None` where it is not defined.
    pub fn pattern_representation(&self, index: i32) -> Option<Pattern> {
        let pattern = self.bundles.pattern.get(index)?;
        Some(bundles::realised_pattern(pattern, &self.colours))
    }

    /// The bundle tables and the pattern table, entries as set.
    pub fn bundles(&self) -> &Bundles {
        &self.bundles
    }

    /// The current representation of view `index`, or `None` beyond the view
    /// table (ISO 9592 then uses view 0).
    pub fn current_view(&self, index: i32) -> Option<&ViewRepresentation> {
        self.views.current(index)
    }

    /// The view table, requested and current entries.
    pub fn view_table(&self) -> &ViewTable {
        &self.views
    }

    /// The workstation window and viewport, requested and current.
    pub fn transform(&self) -> &WorkstationTransform {
        &self.transform
    }

    /// The highlighting or the invisibility filter.
    pub fn filter(&self, kind: FilterKind) -> &NameFilter {
        match kind {
            FilterKind::Highlighting => &self.highlighting,
            FilterKind::Invisibility => &self.invisibility,
        }
    }

    // Setting and inquiring tables.

    /// Checks and sets colour table entry `index`: error 113 below 0, 103 at
    /// or beyond [`ColourTable::CAPACITY`], 118 for a component outside
    /// [0, 1].
    pub fn set_colour(&mut self, index: i32, colour: [f32; 3]) -> Result<(), Refusal> {
        checks::colour_index(index)?;
        let slot = usize::try_from(index)
            .ok()
            .filter(|&slot| slot < ColourTable::CAPACITY)
            .ok_or_else(|| {
                (
                    ErrorCode::MAX_BUN,
                    format!(
                        "colour index {index} is beyond the colour table's {} entries",
                        ColourTable::CAPACITY
                    ),
                )
            })?;
        if !colour.iter().all(|c| (0.0..=1.0).contains(c)) {
            return Err((
                ErrorCode::BAD_COLR,
                format!("colour {colour:?} has a component outside [0, 1]"),
            ));
        }
        self.colours.set(slot, colour);
        Ok(())
    }

    /// Checks and sets entry `index` of the table `representation` belongs
    /// to (`set_representation`).
    pub fn set_representation(
        &mut self,
        index: i32,
        representation: Representation,
    ) -> Result<(), Refusal> {
        match representation {
            Representation::Polyline(bundle) => self.bundles.set_polyline(index, bundle),
            Representation::Polymarker(bundle) => self.bundles.set_polymarker(index, bundle),
            Representation::Text(bundle) => self.bundles.set_text(index, bundle),
            Representation::Interior(bundle) => self.bundles.set_interior(index, bundle),
            Representation::Edge(bundle) => self.bundles.set_edge(index, bundle),
            Representation::Pattern(pattern) => self.bundles.set_pattern(index, pattern),
            Representation::Colour(colour) => self.set_colour(index, colour),
        }
    }

    /// Entry `index` of `table`, as set or as realised
    /// (`inquire_representation`). A bundle index below 1 is error 100, a
    /// pattern index below 1 error 112, a colour index below 0 error 113. An
    /// undefined entry is error 101 for the values as set; realised, it is
    /// entry 1 realised. The view table is inquired with
    /// `inquire_view_representation`.
    pub fn representation(
        &self,
        table: TableKind,
        index: i32,
        returned: ReturnedValues,
    ) -> Result<Representation, Refusal> {
        let realised = returned == ReturnedValues::Realized;
        let (set, colours) = (&self.bundles, &self.colours);
        let entry = match table {
            TableKind::Polyline => {
                checks::bundle_index(index)?;
                set.polyline
                    .inquire(index, realised, |b| bundles::realised_polyline(b, colours))
                    .map(Representation::Polyline)
            }
            TableKind::Polymarker => {
                checks::bundle_index(index)?;
                set.polymarker
                    .inquire(index, realised, |b| {
                        bundles::realised_polymarker(b, colours)
                    })
                    .map(Representation::Polymarker)
            }
            TableKind::Text => {
                checks::bundle_index(index)?;
                set.text
                    .inquire(index, realised, |b| bundles::realised_text(b, colours))
                    .map(Representation::Text)
            }
            TableKind::Interior => {
                checks::bundle_index(index)?;
                set.interior
                    .inquire(index, realised, |b| {
                        bundles::realised_interior(b, colours, set)
                    })
                    .map(Representation::Interior)
            }
            TableKind::Edge => {
                checks::bundle_index(index)?;
                set.edge
                    .inquire(index, realised, |b| bundles::realised_edge(b, colours))
                    .map(Representation::Edge)
            }
            TableKind::Pattern => {
                bundles::pattern_index(index)?;
                set.pattern
                    .inquire(index, realised, |p| bundles::realised_pattern(p, colours))
                    .map(Representation::Pattern)
            }
            TableKind::Colour => {
                checks::colour_index(index)?;
                let shown = || realised.then(|| colours.resolve(1));
                colours
                    .entry(index)
                    .or_else(shown)
                    .map(Representation::Colour)
            }
            TableKind::View => {
                return Err((
                    ErrorCode::BAD_ARGUMENT,
                    "view table entries are inquired with inquire_view_representation".to_owned(),
                ))
            }
        };
        entry.ok_or_else(|| {
            (
                ErrorCode::REP_UNDEF,
                format!("entry {index} of the {} is not defined", table_name(table)),
            )
        })
    }

    /// The defined indices of `table`, ascending; for the view table, in
    /// view transformation input priority order, highest first (as ISO
    /// 9592's INQUIRE LIST OF VIEW INDICES returns them).
    pub fn defined_indices(&self, table: TableKind) -> Vec<i32> {
        match table {
            TableKind::Polyline => self.bundles.polyline.defined_indices(),
            TableKind::Polymarker => self.bundles.polymarker.defined_indices(),
            TableKind::Text => self.bundles.text.defined_indices(),
            TableKind::Interior => self.bundles.interior.defined_indices(),
            TableKind::Edge => self.bundles.edge.defined_indices(),
            TableKind::Pattern => self.bundles.pattern.defined_indices(),
            TableKind::Colour => self.colours.defined_indices(),
            TableKind::View => self.views.input_priority_order().to_vec(),
        }
    }

    /// Checks and requests view `index` (`set_view_representation3`); it is
    /// current at once in deferral mode ASAP, otherwise pending.
    pub fn set_view_representation(
        &mut self,
        index: i32,
        view: ViewRepresentation,
    ) -> Result<(), Refusal> {
        let immediately = !self.defers();
        self.views.set(index, view, immediately)
    }

    /// `set_view_transformation_input_priority`.
    pub fn set_view_input_priority(
        &mut self,
        index: i32,
        reference: i32,
        priority: RelativePriority,
    ) -> Result<(), Refusal> {
        self.views.set_input_priority(index, reference, priority)
    }

    /// Checks and requests the workstation window (`set_workstation_window3`).
    pub fn set_window(&mut self, window: Limits3) -> Result<(), Refusal> {
        let immediately = !self.defers();
        self.transform.set_window(window, immediately)
    }

    /// Checks and requests the workstation viewport
    /// (`set_workstation_viewport3`).
    pub fn set_viewport(&mut self, viewport: Limits3) -> Result<(), Refusal> {
        let immediately = !self.defers();
        self.transform.set_viewport(viewport, immediately)
    }

    /// The display surface is now `width` x `height` pixels (the user
    /// resized a window workstation). Whatever covered the whole old
    /// surface covers the whole new one: the workstation viewport, requested
    /// and current, and the pick devices' echo volumes; what the
    /// application set smaller stays as set.
    pub fn resize_surface(&mut self, width: u32, height: u32) {
        let old = self.transform.display_space();
        self.transform.resize_display_space(width, height);
        let new = self.transform.display_space();
        for device in 1..=PICK_DEVICES as i32 {
            if let Ok(state) = self.pick.device_mut(device) {
                if state.echo_volume == old {
                    state.echo_volume = new;
                }
            }
        }
        self.width = width;
        self.height = height;
    }

    /// Requests HLHSR mode `mode` (`set_hlhsr_mode`): current at once in
    /// ASAP, otherwise at the next regeneration.
    pub fn set_hlhsr_mode(&mut self, mode: HlhsrMode) {
        self.requested_hlhsr_mode = mode;
        if !self.defers() {
            self.current_hlhsr_mode = mode;
        }
    }

    /// The HLHSR mode last set, current or pending.
    pub fn requested_hlhsr_mode(&self) -> HlhsrMode {
        self.requested_hlhsr_mode
    }

    /// The current HLHSR mode, the one pictures are drawn with.
    pub fn current_hlhsr_mode(&self) -> HlhsrMode {
        self.current_hlhsr_mode
    }

    /// Sets the highlighting or invisibility filter.
    pub fn set_filter(&mut self, kind: FilterKind, filter: NameFilter) {
        let as_set = |mut names: Vec<u32>| {
            names.sort_unstable();
            names.dedup();
            names
        };
        let filter = NameFilter {
            inclusion: as_set(filter.inclusion),
            exclusion: as_set(filter.exclusion),
        };
        match kind {
            FilterKind::Highlighting => self.highlighting = filter,
            FilterKind::Invisibility => self.invisibility = filter,
        }
    }

    // Display update state.

    /// The deferral mode.
    pub fn deferral_mode(&self) -> DeferralMode {
        self.deferral
    }

    /// The modification mode.
    pub fn modification_mode(&self) -> ModificationMode {
        self.modification
    }

    /// Whether changes wait for a regeneration (every deferral mode but
    /// ASAP).
    pub fn defers(&self) -> bool {
        self.deferral != DeferralMode::Asap
    }

    /// The picture a deferring workstation shows; `None` in ASAP, where the
    /// picture is the structure store as it is.
    pub fn picture_shown(&self) -> Option<&Picture> {
        self.shown.as_ref().map(|shown| &shown.picture)
    }

    /// Whether the display surface is empty: nothing was posted when the
    /// picture shown was made.
    pub fn surface_empty(&self) -> bool {
        match &self.shown {
            Some(shown) => shown.picture.surface_empty,
            None => self.nothing_posted(),
        }
    }

    /// Sets the display update state. Leaving ASAP keeps the picture `draw`
    /// makes now (the picture shown until then); entering ASAP regenerates.
    /// `version` is the model version now.
    pub fn set_display_update_state(
        &mut self,
        deferral: DeferralMode,
        modification: ModificationMode,
        draw: impl FnOnce(&Self) -> Picture,
        version: u64,
    ) {
        let was_deferring = self.defers();
        self.deferral = deferral;
        self.modification = modification;
        match (was_deferring, self.defers()) {
            (false, true) => self.keep(draw(self), version),
            (true, false) => self.regenerate(draw, version),
            _ => {}
        }
    }

    /// Regenerates the picture: requested views, window and viewport become
    /// current; a deferring workstation keeps the picture `draw` makes then.
    /// `version` is the model version now.
    pub fn regenerate(&mut self, draw: impl FnOnce(&Self) -> Picture, version: u64) {
        self.views.make_requested_current();
        self.transform.make_requested_current();
        self.current_hlhsr_mode = self.requested_hlhsr_mode;
        if self.defers() {
            let picture = draw(self);
            self.keep(picture, version);
        } else {
            self.shown = None;
        }
    }

    /// The state of visual representation. `version` is the model version
    /// now: a number that changes whenever the structure store or a
    /// workstation table may have changed. While it equals the version at
    /// which the kept picture was last known correct, no traversal is
    /// needed; otherwise `draw` makes the picture as it would be now, for
    /// comparison.
    pub fn visual_state(
        &mut self,
        draw: impl FnOnce(&Self) -> Picture,
        version: u64,
    ) -> VisualState {
        if !self.defers() {
            return VisualState::Correct;
        }
        if self.views.any_pending()
            || self.transform.pending
            || self.requested_hlhsr_mode != self.current_hlhsr_mode
        {
            return VisualState::Deferred;
        }
        if self
            .shown
            .as_ref()
            .is_some_and(|shown| shown.correct_at == version)
        {
            return VisualState::Correct;
        }
        let now = draw(self);
        match &mut self.shown {
            Some(shown) if shown.picture == now => {
                shown.correct_at = version;
                VisualState::Correct
            }
            _ => VisualState::Deferred,
        }
    }

    fn keep(&mut self, picture: Picture, version: u64) {
        self.shown = Some(Shown {
            picture,
            correct_at: version,
        });
    }
}

fn table_name(table: TableKind) -> &'static str {
    match table {
        TableKind::Polyline => "polyline bundle table",
        TableKind::Polymarker => "polymarker bundle table",
        TableKind::Text => "text bundle table",
        TableKind::Interior => "interior bundle table",
        TableKind::Edge => "edge bundle table",
        TableKind::Pattern => "pattern table",
        TableKind::Colour => "colour table",
        TableKind::View => "view table",
    }
}

#[cfg(test)]
mod tests;
