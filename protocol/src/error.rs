//! PHIGS error numbers and the error report a session receives.

use serde::{Deserialize, Serialize};

/// An error number. Numbers below 1000 are those of ISO 9592 and its C
/// binding (`PE_*` in `phigs.h`); Phigs adds protocol-level numbers from
/// 9000 up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ErrorCode(pub i32);

impl ErrorCode {
    /// `PE_NOT_WSOP`: the function requires state (PHOP, WSOP, *, *), an open workstation.
    pub const NOT_WSOP: Self = Self(3);
    /// `PE_NOT_CL`: the function requires state (PHOP, WSCL, STCL, ARCL).
    pub const NOT_CL: Self = Self(4);
    /// `PE_NOT_STOP`: the function requires state (PHOP, *, STOP, *), that
    /// is an open structure.
    pub const NOT_STOP: Self = Self(5);
    /// `PE_NOT_STCL`: the function requires state (PHOP, *, STCL, *), that
    /// is no open structure.
    pub const NOT_STCL: Self = Self(6);
    /// `PE_NOT_AROP`: the function requires state (PHOP, *, *, AROP), an open archive file.
    pub const NOT_AROP: Self = Self(7);
    /// `PE_BAD_WS_TYPE`: the workstation type is not recognised.
    pub const BAD_WS_TYPE: Self = Self(52);
    /// `PE_DUP_WS_ID`: the workstation identifier is already in use.
    pub const DUP_WS_ID: Self = Self(53);
    /// `PE_WS_NOT_OPEN`: the specified workstation is not open.
    pub const WS_NOT_OPEN: Self = Self(54);
    /// `PE_NO_OPEN_WS`: the workstation cannot be opened for an
    /// implementation-dependent reason (a size of zero or over the limit).
    pub const NO_OPEN_WS: Self = Self(55);
    /// `PE_WS_NO_OUTPUT`: the workstation has no output capability.
    pub const WS_NO_OUTPUT: Self = Self(59);
    /// `PE_MAX_WS`: opening the workstation would exceed the maximum number
    /// of open workstations.
    pub const MAX_WS: Self = Self(63);
    /// `PE_BUN_INDX_LT_1`: the bundle index is less than one.
    pub const BUN_INDX_LT_1: Self = Self(100);
    /// `PE_REP_UNDEF`: the representation has not been defined.
    pub const REP_UNDEF: Self = Self(101);
    /// `PE_MAX_BUN`: setting this table entry would exceed the maximum
    /// number of entries of the workstation table.
    pub const MAX_BUN: Self = Self(103);
    /// `PE_BAD_LINETYPE`: the linetype is not available.
    pub const BAD_LINETYPE: Self = Self(104);
    /// `PE_BAD_MARKERTYPE`: the marker type is not available.
    pub const BAD_MARKERTYPE: Self = Self(105);
    /// `PE_BAD_FONT`: the font is not available for the precision.
    pub const BAD_FONT: Self = Self(106);
    /// `PE_BAD_EDGETYPE`: the edgetype is not available.
    pub const BAD_EDGETYPE: Self = Self(107);
    /// `PE_BAD_INT_STYLE`: the interior style is not available.
    pub const BAD_INT_STYLE: Self = Self(108);
    /// `PE_PAT_INDX_LT_1`: the pattern index is less than one.
    pub const PAT_INDX_LT_1: Self = Self(112);
    /// `PE_COLR_INDX_LT_0`: the colour index is less than zero.
    pub const COLR_INDX_LT_0: Self = Self(113);
    /// `PE_VIEW_INDX_LT_0`: the view index is less than zero.
    pub const VIEW_INDX_LT_0: Self = Self(114);
    /// `PE_VIEW_INDX_LT_1`: the view index is less than one (view 0 cannot be changed).
    pub const VIEW_INDX_LT_1: Self = Self(115);
    /// `PE_BAD_PAT_DIM`: a dimension of the pattern is less than one.
    pub const BAD_PAT_DIM: Self = Self(116);
    /// `PE_BAD_COLR`: a component of the colour is out of range.
    pub const BAD_COLR: Self = Self(118);
    /// `PE_DCUE_INDX_LT_0` (PHIGS PLUS): the depth cue index is less than zero.
    pub const DCUE_INDX_LT_0: Self = Self(119);
    /// `PE_DCUE_INDX_LT_1` (PHIGS PLUS): the depth cue index is less than one: entry 0 cannot be changed.
    pub const DCUE_INDX_LT_1: Self = Self(120);
    /// `PE_LTSRC_INDX_LT_1` (PHIGS PLUS): the light source index is less than one.
    pub const LTSRC_INDX_LT_1: Self = Self(129);
    /// `PE_BAD_REF_PLANES` (PHIGS PLUS): invalid depth cue reference planes: back above front.
    pub const BAD_REF_PLANES: Self = Self(130);
    /// `PE_BAD_LTANGLE` (PHIGS PLUS): the spot light spread angle is out of range ([0, pi]).
    pub const BAD_LTANGLE: Self = Self(132);
    /// `PE_ENTRY_LT_1` (PHIGS PLUS): an entry of the activation or deactivation list is less than one.
    pub const ENTRY_LT_1: Self = Self(133);
    /// `PE_DUP_ENTRY` (PHIGS PLUS): the same entry is in both the activation and the deactivation list.
    pub const DUP_ENTRY: Self = Self(135);
    /// `PE_BAD_COLR_RANGE` (PHIGS PLUS): a component of a general colour
    /// specification is out of range.
    pub const BAD_COLR_RANGE: Self = Self(136);
    /// `PE_BAD_DATA` (PHIGS PLUS): one or more fields of the data are inconsistent.
    pub const BAD_DATA: Self = Self(138);
    /// `PE_MAX_VIEW`: the view table entry would exceed the table's size.
    pub const MAX_VIEW: Self = Self(150);
    /// `PE_INVALID_WINDOW`: XMIN >= XMAX, YMIN >= YMAX or ZMIN > ZMAX.
    pub const INVALID_WINDOW: Self = Self(151);
    /// `PE_INVALID_VIEWPORT`: XMIN >= XMAX, YMIN >= YMAX or ZMIN > ZMAX.
    pub const INVALID_VIEWPORT: Self = Self(152);
    /// `PE_INVALID_CLIP`: invalid view clipping limits.
    pub const INVALID_CLIP: Self = Self(153);
    /// `PE_BAD_CLIP`: the view clipping limits are not within NPC.
    pub const BAD_CLIP: Self = Self(154);
    /// `PE_BAD_PROJ_VIEWPORT`: the projection viewport is not within NPC.
    pub const BAD_PROJ_VIEWPORT: Self = Self(155);
    /// `PE_BAD_WS_WINDOW`: the workstation window is not within NPC.
    pub const BAD_WS_WINDOW: Self = Self(156);
    /// `PE_BAD_WS_VIEWPORT`: the workstation viewport is not within the display space.
    pub const BAD_WS_VIEWPORT: Self = Self(157);
    /// `PE_BAD_PLANES`: front and back planes are equal with a zero-depth projection viewport.
    pub const BAD_PLANES: Self = Self(158);
    /// `PE_BAD_VPN`: the view plane normal has length zero.
    pub const BAD_VPN: Self = Self(159);
    /// `PE_BAD_VUP`: the view up vector has length zero.
    pub const BAD_VUP: Self = Self(160);
    /// `PE_BAD_VUP_VPN`: the view up and view plane normal are parallel.
    pub const BAD_VUP_VPN: Self = Self(161);
    /// `PE_BAD_PRP`: the projection reference point is between the front and back planes.
    pub const BAD_PRP: Self = Self(162);
    /// `PE_PRP_VIEW_PLANE`: the projection reference point is on the view plane.
    pub const PRP_VIEW_PLANE: Self = Self(163);
    /// `PE_FRONT_BACK`: the back plane is in front of the front plane.
    pub const FRONT_BACK: Self = Self(164);
    /// `PE_IGNORE_STRUCTS`: a warning, structures that do not exist were ignored.
    pub const IGNORE_STRUCTS: Self = Self(200);
    /// `PE_BAD_STRUCT`: the specified structure does not exist.
    pub const BAD_STRUCT: Self = Self(201);
    /// `PE_BAD_ELEMENT`: the specified element does not exist.
    pub const BAD_ELEMENT: Self = Self(202);
    /// `PE_BAD_PATH`: the starting path was not found in the structure store.
    pub const BAD_PATH: Self = Self(203);
    /// `PE_BAD_CEILING_INDX`: the search ceiling index is out of range.
    pub const BAD_CEILING_INDX: Self = Self(204);
    /// `PE_NO_LABEL`: the label is not between the element pointer and the end of the structure.
    pub const NO_LABEL: Self = Self(205);
    /// `PE_NO_LABELS`: one or both labels are not between the element pointer and the end.
    pub const NO_LABELS: Self = Self(206);
    /// `PE_BAD_PATH_DEPTH`: the path depth is less than zero.
    pub const BAD_PATH_DEPTH: Self = Self(207);
    /// `PE_BAD_DIPS_PRI`: the display priority is out of range.
    pub const BAD_DISP_PRI: Self = Self(208);
    /// `PE_NO_DEVICE`: the specified input device is not available on the workstation.
    pub const NO_DEVICE: Self = Self(250);
    /// `PE_NOT_REQUEST`: the function requires the input device to be in REQUEST mode.
    pub const NOT_REQUEST: Self = Self(251);
    /// `PE_NOT_SAMPLE`: the function requires the input device to be in SAMPLE mode.
    pub const NOT_SAMPLE: Self = Self(252);
    /// `PE_INVALID_ECHO`: the echo area or volume is invalid (a minimum not below its maximum).
    pub const INVALID_ECHO: Self = Self(254);
    /// `PE_ECHO_OUTSIDE`: a boundary of the echo area or volume is outside the display surface.
    pub const ECHO_OUTSIDE: Self = Self(255);
    /// `PE_BAD_DATA_REC`: a field of the input device data record is in error.
    pub const BAD_DATA_REC: Self = Self(260);
    /// `PE_BAD_INIT_VALUE`: the initial value is invalid.
    pub const BAD_INIT_VALUE: Self = Self(261);
    /// `PE_AR_CANT_OPEN`: the archive file cannot be opened.
    pub const AR_CANT_OPEN: Self = Self(400);
    /// `PE_MAX_AR`: opening the archive file would exceed the number of open archive files.
    pub const MAX_AR: Self = Self(401);
    /// `PE_DUP_AR_ID`: the archive file identifier is already in use.
    pub const DUP_AR_ID: Self = Self(402);
    /// `PE_BAD_AR`: the file is not a Phigs archive file (or it is damaged).
    pub const BAD_AR: Self = Self(403);
    /// `PE_AR_NOT_OPEN`: the archive file is not open.
    pub const AR_NOT_OPEN: Self = Self(404);
    /// `PE_NAME_CONFLICT`: a name conflict with conflict resolution ABANDON.
    pub const NAME_CONFLICT: Self = Self(405);
    /// `PE_AR_FULL`: a warning, the archive file is full.
    pub const AR_FULL: Self = Self(406);
    /// `PE_AR_NO_STRUCT`: a warning, some structures are not in the archive file.
    pub const AR_NO_STRUCT: Self = Self(407);
    /// `PE_AR_NO_STRUCT_EMPTY`: a warning, some structures are not in the archive file; empty ones were created.
    pub const AR_NO_STRUCT_EMPTY: Self = Self(408);
    /// `PE_ORDER_LT_1` (PHIGS PLUS): the order is less than one.
    pub const ORDER_LT_1: Self = Self(500);
    /// `PE_CTL_POINTS` (PHIGS PLUS): not enough control points for the order.
    pub const CTL_POINTS: Self = Self(501);
    /// `PE_BAD_ORDER` (PHIGS PLUS): the order is inconsistent with the number of knots and control points.
    pub const BAD_ORDER: Self = Self(502);
    /// `PE_BAD_KNOTS` (PHIGS PLUS): the knot sequence is not non-decreasing.
    pub const BAD_KNOTS: Self = Self(503);
    /// `PE_BAD_VERT_INDX` (PHIGS PLUS): a vertex index is out of range.
    pub const BAD_VERT_INDX: Self = Self(504);
    /// `PE_BAD_PARAM_RANGE` (PHIGS PLUS): the parameter range is inconsistent with the knots.
    pub const BAD_PARAM_RANGE: Self = Self(506);
    /// `PE_OFLOW_CSS`: storage overflow in the structure store.
    pub const OFLOW_CSS: Self = Self(901);
    /// `PE_IO_ERROR_READ`: an input/output error while reading.
    pub const IO_ERROR_READ: Self = Self(902);
    /// `PE_IO_ERROR_WRITE`: an input/output error while writing.
    pub const IO_ERROR_WRITE: Self = Self(903);
    /// `PE_ARITHMETIC_ERROR`: an arithmetic error.
    pub const ARITHMETIC_ERROR: Self = Self(908);
    /// Phigs: the request frame could not be decoded (unknown operation,
    /// truncated body, bad value); the whole frame was ignored.
    pub const MALFORMED_REQUEST: Self = Self(9001);
    /// Phigs: a frame was longer than the negotiated maximum; the connection
    /// is closed.
    pub const FRAME_TOO_LARGE: Self = Self(9002);
    /// Phigs: the handshake was refused (bad magic, version or token).
    pub const HANDSHAKE_REFUSED: Self = Self(9003);
    /// Phigs: a server resource limit would be exceeded.
    pub const LIMIT_EXCEEDED: Self = Self(9004);
    /// Phigs: an argument is invalid where PHIGS has no number for it (for
    /// example a non-finite coordinate).
    pub const BAD_ARGUMENT: Self = Self(9005);
    /// Phigs: the operation would make the structure network cyclic.
    pub const CYCLIC_NETWORK: Self = Self(9006);
    /// Phigs: the renderer failed to produce a picture.
    pub const RENDER_FAILED: Self = Self(9007);
    /// Phigs: the structure is open in another session.
    pub const STRUCTURE_OPEN_ELSEWHERE: Self = Self(9008);
    /// Phigs: no node has this identifier.
    pub const UNKNOWN_NODE: Self = Self(9101);
    /// Phigs: the node identifier is already in use.
    pub const NODE_ID_IN_USE: Self = Self(9102);
    /// Phigs: another node has this name.
    pub const NODE_NAME_IN_USE: Self = Self(9103);
    /// Phigs: the node is not a JOINT.
    pub const NOT_A_JOINT: Self = Self(9104);
    /// Phigs: the node is neither FREE nor CAMERA (it has no variable transform).
    pub const NOT_A_FREE_NODE: Self = Self(9105);
    /// Phigs: the DOF is outside the joint's limits.
    pub const OUTSIDE_LIMITS: Self = Self(9106);
    /// Phigs: the WORLD node cannot be edited, moved or docked.
    pub const WORLD_INVARIANT: Self = Self(9107);
    /// Phigs: the new father is in the transferred branch.
    pub const NODE_CYCLE: Self = Self(9108);
    /// Phigs: terminal nodes have no children.
    pub const TERMINAL_HAS_NO_CHILDREN: Self = Self(9109);
    /// Phigs: the node holds no transient value.
    pub const NOT_TRANSIENT: Self = Self(9110);
    /// Phigs: a dock is in the way, or the node is not docked.
    pub const DOCK_CONFLICT: Self = Self(9111);
    /// Phigs: no JOINT moves the end node of an inverse-kinematics solve.
    pub const NO_JOINTS: Self = Self(9112);
    /// Phigs: the node is not a CAMERA node.
    pub const NOT_A_CAMERA: Self = Self(9113);
    /// Phigs: the operation was in an atomic batch that another operation
    /// of failed; nothing of the batch was applied.
    pub const ROLLED_BACK: Self = Self(9009);
    /// Phigs: the server keeps no state directory (`--state-dir`), so there
    /// is nothing to snapshot.
    pub const NO_STATE_DIR: Self = Self(9010);
}

impl std::fmt::Display for ErrorCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// An error reported to a session: the function was ignored.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[error("error {code} in {function}: {message}")]
pub struct PhigsError {
    /// The error number.
    pub code: ErrorCode,
    /// The name of the function that failed ([`crate::Operation::name`]).
    pub function: String,
    /// What went wrong, for people.
    pub message: String,
}

impl PhigsError {
    /// An error of `function` with `code` and `message`.
    pub fn new(code: ErrorCode, function: &str, message: impl Into<String>) -> Self {
        Self {
            code,
            function: function.to_owned(),
            message: message.into(),
        }
    }
}
