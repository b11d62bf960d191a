//! Replies to inquiries, `sync` and image fetches.

use serde::{Deserialize, Serialize};

use crate::attributes::{Representation, TableKind};
use crate::input::{EchoSwitch, OperatingMode, PickStatus, PickStep};
use crate::node::{CameraSpec, NodeKindSpec, PostedNode, Transform3, TransientSpec};
use crate::operation::{ImageFormat, Operation};
use crate::plus::{DepthCueRepresentation, LightSource};
use crate::structure::{
    ConflictResolution, EditMode, ElementKind, ElementRef, FilterKind, NameFilter, PathOrder,
};
use crate::viewing::{DeferralMode, Limits3, ModificationMode, ViewRepresentation, VisualState};

/// The answer to an operation that expects one
/// ([`crate::Operation::expects_reply`]).
// A node state with its transforms and camera is some 560 bytes; replies
// are built once and moved into a frame encoder, as `ServerMessage`s are.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reply {
    /// Every earlier request of the session has been applied.
    Synced,
    /// The status of a structure.
    StructureStatus {
        /// Structure identifier asked about.
        id: i32,
        /// Its status.
        status: StructureStatus,
    },
    /// The element pointer of the open structure.
    ElementPointer {
        /// The element pointer: 0 before the first element, `n` at element `n`.
        position: u32,
    },
    /// The structures posted to a workstation, in traversal order.
    PostedStructures {
        /// Workstation identifier asked about.
        workstation: i32,
        /// The postings, lowest priority first.
        posted: Vec<PostedStructure>,
    },
    /// The picture of a workstation.
    Image(Image),
    /// Structure identifiers, ascending.
    StructureIdentifiers {
        /// The identifiers.
        ids: Vec<i32>,
    },
    /// The session's open structure.
    OpenStructure {
        /// Its identifier, or `None` when no structure is open.
        id: Option<i32>,
    },
    /// The session's edit mode.
    EditMode {
        /// Insert or replace.
        mode: EditMode,
    },
    /// The type and size of an element.
    ElementTypeAndSize {
        /// Its kind; [`ElementKind::Nil`] at position 0.
        kind: ElementKind,
        /// Bytes of its data record on the wire.
        size: u32,
    },
    /// The content of an element, as the operation that recreates it.
    ElementContent {
        /// The element; `None` at position 0.
        element: Option<Operation>,
    },
    /// Structure paths, each listed from the top down.
    Paths {
        /// The paths.
        paths: Vec<Vec<ElementRef>>,
    },
    /// The result of `element_search`.
    ElementSearch {
        /// Position of the element found, or `None` (status failure).
        found: Option<i32>,
    },
    /// The result of `incremental_spatial_search3`.
    SpatialSearch {
        /// The path to the primitive found; empty when none was.
        path: Vec<ElementRef>,
    },
    /// The conflict resolution flags.
    ConflictResolution {
        /// When archiving.
        archival: ConflictResolution,
        /// When retrieving.
        retrieval: ConflictResolution,
    },
    /// Open workstation identifiers, ascending.
    WorkstationIdentifiers {
        /// The identifiers.
        ids: Vec<i32>,
    },
    /// A workstation's display update state.
    DisplayUpdateState {
        /// Workstation identifier.
        workstation: i32,
        /// Deferral mode.
        deferral: DeferralMode,
        /// Modification mode.
        modification: ModificationMode,
        /// Whether the display surface is empty.
        surface_empty: bool,
        /// Whether the picture shows the structure store as it is.
        visual_state: VisualState,
    },
    /// A workstation's window and viewport.
    WorkstationTransformation {
        /// Workstation identifier.
        workstation: i32,
        /// Whether a requested change waits for an update.
        update_pending: bool,
        /// The window asked for.
        requested_window: Limits3,
        /// The window in use.
        current_window: Limits3,
        /// The viewport asked for.
        requested_viewport: Limits3,
        /// The viewport in use.
        current_viewport: Limits3,
    },
    /// A view table entry.
    ViewRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// View index.
        index: i32,
        /// Whether a requested change waits for an update.
        update_pending: bool,
        /// The view in use.
        current: ViewRepresentation,
        /// The view asked for.
        requested: ViewRepresentation,
    },
    /// A table entry.
    Representation {
        /// Workstation identifier.
        workstation: i32,
        /// Table index.
        index: i32,
        /// The entry.
        representation: Representation,
    },
    /// The defined indices of a table, ascending.
    DefinedIndices {
        /// Workstation identifier.
        workstation: i32,
        /// Which table.
        table: TableKind,
        /// The indices.
        indices: Vec<i32>,
    },
    /// A name-set filter.
    Filter {
        /// Workstation identifier.
        workstation: i32,
        /// Which filter.
        kind: FilterKind,
        /// The filter.
        filter: NameFilter,
    },
    /// The canonical text form of a workstation's draw list.
    Trace {
        /// Workstation identifier.
        workstation: i32,
        /// One line per draw item.
        text: String,
    },
    /// The result of a request or sample pick.
    Pick {
        /// Whether something was picked.
        status: PickStatus,
        /// The pick path, in the device's path order.
        path: Vec<PickStep>,
    },
    /// The state of a pick device.
    PickDeviceState {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
        /// Operating mode.
        mode: OperatingMode,
        /// Echo switch.
        echo: EchoSwitch,
        /// The pick filter.
        filter: NameFilter,
        /// Initial status.
        status: PickStatus,
        /// Initial pick path.
        path: Vec<PickStep>,
        /// Echo volume.
        echo_volume: Limits3,
        /// Order of returned paths.
        order: PathOrder,
    },
    /// An entry of a workstation's light source table.
    LightSourceRepresentation {
        /// The light source.
        light: LightSource,
    },
    /// An entry of a workstation's depth cue table.
    DepthCueRepresentation {
        /// The entry.
        representation: DepthCueRepresentation,
    },
    /// A transform between node frames (`a_from_b`, or `world_from_node`).
    NodeTransform {
        /// The transform.
        transform: Transform3,
    },
    /// The outcome of an inverse-kinematics solve.
    IkResult {
        /// Whether the target was reached within the tolerances.
        converged: bool,
        /// Iterations taken.
        iterations: u32,
        /// Remaining distance to the target position.
        position_error: f64,
        /// Remaining rotation angle to the target orientation (0 if only
        /// the position was constrained).
        orientation_error: f64,
    },
    /// A node of the data hierarchy.
    Node {
        /// Its name (empty: anonymous).
        name: String,
        /// Its father's identifier; none for WORLD.
        father: Option<i32>,
        /// Its children's identifiers, in creation order.
        children: Vec<i32>,
        /// Its type and datum.
        kind: NodeKindSpec,
        /// The current DOF of a JOINT; none for other types.
        dof: Option<f64>,
    },
    /// A node's transforms and state beyond [`Reply::Node`].
    NodeState {
        /// The constant initial transform, `father_from_node`.
        initial: Transform3,
        /// The current variable transform after the initial one: a JOINT's
        /// motion at its DOF, a FREE's or CAMERA's variable transform; none
        /// for other types.
        variable: Option<Transform3>,
        /// The transient value the node holds, if any.
        transient: Option<TransientSpec>,
        /// The dock of the node's hierarchy, if it has one.
        dock: Option<i32>,
        /// The terminal nodes sharing this node's datum (itself among
        /// them), in creation order; empty for skeleton nodes.
        sharing: Vec<i32>,
        /// A CAMERA node's parameters, once set.
        camera: Option<CameraSpec>,
        /// A JOINT's DOF now, one and two memorisation steps back.
        dof_history: Option<[f64; 3]>,
        /// Whether the node has a keyframe track.
        has_track: bool,
    },
    /// A JOINT's DOF derivatives by finite differences.
    NodeDerivatives {
        /// First derivative (per unit time).
        first: f64,
        /// Second derivative.
        second: f64,
    },
    /// The keyframe animation's state.
    NodeAnimation {
        /// The animation time now, seconds.
        time: f64,
        /// Animation seconds per wall-clock second (0 when paused).
        rate: f64,
        /// Whether it loops over the tracks' time range.
        looped: bool,
        /// The earliest and latest key time of every track; none without
        /// tracks.
        range: Option<[f64; 2]>,
        /// The nodes with a track, ascending.
        tracks: Vec<i32>,
    },
    /// The node branches posted to a workstation, in priority order.
    PostedNodes {
        /// The posted branches.
        nodes: Vec<PostedNode>,
    },
    /// The whole state of the server as the operations that rebuild it on
    /// an empty server, in order: workstations and their tables,
    /// structures and their elements, postings, the data hierarchy.
    ServerState {
        /// The operations.
        operations: Vec<Operation>,
    },
    /// The open sessions, by identifier ascending.
    Sessions {
        /// One entry per session.
        sessions: Vec<SessionInfo>,
    },
    /// A snapshot was written.
    SnapshotWritten {
        /// Operations in the snapshot.
        operations: u64,
        /// Its size in bytes.
        bytes: u64,
    },
}

/// One open session, in [`Reply::Sessions`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionInfo {
    /// Its identifier.
    pub session: u64,
    /// The name its client gave in the handshake.
    pub client_name: String,
    /// The structure it has open.
    pub open_structure: Option<i32>,
    /// Operations it has sent that were applied.
    pub operations_applied: u64,
    /// Bytes waiting to be sent to it.
    pub pending_bytes: u64,
    /// What it follows.
    pub topics: Vec<crate::Topic>,
}

/// PHIGS structure status.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StructureStatus {
    /// No structure has this identifier.
    NonExistent,
    /// The structure exists and has no elements.
    Empty,
    /// The structure exists and has elements.
    NotEmpty,
}

/// One entry of a workstation's list of posted structures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PostedStructure {
    /// Structure identifier.
    pub structure: i32,
    /// Display priority.
    pub priority: f32,
}

/// A picture fetched from a workstation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Image {
    /// Workstation identifier.
    pub workstation: i32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// How `data` is encoded.
    pub format: ImageFormat,
    /// The encoded pixels.
    #[serde(with = "serde_bytes")]
    pub data: Vec<u8>,
}
