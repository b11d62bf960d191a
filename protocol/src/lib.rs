//! The Phigs wire protocol.
//!
//! This crate is the contract between Phigs clients and the server `phigsd`:
//!
//! - [`Operation`]: every PHIGS function a client can call, named after the
//!   PHIGS C binding in snake_case. Its serde form is the wire format (through
//!   [`codec`]) *and* the JSON script format run by `phigs run` and the
//!   conformance cases, so one definition serves wire, files and tests.
//! - [`ClientMessage`] and [`ServerMessage`]: what travels in frames after
//!   the [`handshake`]. Requests carry sequence numbers; editing functions
//!   get no reply unless they fail, inquiries and `sync` always do.
//! - [`frame`]: a little-endian `u32` length followed by a body encoded by
//!   [`codec`], with a hard maximum frame size.
//! - [`ErrorCode`] and [`PhigsError`]: PHIGS error numbers (ISO 9592) and the
//!   few protocol-level codes Phigs adds.
//!
//! The core has no I/O runtime. The optional `tokio` feature adds
//! [`io`], async helpers that read and write frames on any tokio stream.
//!
//! `PROTOCOL.md` beside this crate describes the bytes, for clients written
//! in other languages.

mod attributes;
pub mod codec;
mod error;
pub mod frame;
pub mod handshake;
mod input;
#[cfg(feature = "tokio")]
pub mod io;
mod message;
mod node;
mod operation;
mod plus;
mod reply;
mod structure;
mod types;
mod viewing;

pub use attributes::{
    Aspect, AspectSource, EdgeBundle, EdgeFlag, GeneralColour, HorizontalAlignment, InteriorBundle,
    Pattern, PolylineBundle, PolymarkerBundle, Representation, ReturnedValues, TableKind,
    TextBundle, TextPath, TextPrecision, VerticalAlignment,
};
pub use error::{ErrorCode, PhigsError};
pub use input::{EchoSwitch, OperatingMode, PickStatus, PickStep};
pub use message::{Batch, ClientMessage, Event, ServerMessage, Topic, WorkstationChange};
pub use node::{
    CameraLookat, CameraProjection, CameraSpec, DofKey, FreeKey, KeyframeTrack, NodeKindSpec,
    PostedNode, TcbSpec, Transform3, TransientSpec, WORLD_NODE,
};
pub use operation::{
    CompositionType, ControlFlag, ImageFormat, InteriorStyle, Operation, RegenerationFlag,
    WorkstationType,
};
pub use plus::{
    CullingMode, CurveApproximation, DepthCueMode, DepthCueRepresentation, DistinguishingMode,
    FacetData, FillAreaSetData, LightSource, PolylineShadingMethod, ReflectanceEquation,
    ReflectanceProperties, ShadingMethod, SurfaceApproximation, VertexData,
};
pub use reply::{Image, PostedStructure, Reply, SessionInfo, StructureStatus};
pub use structure::{
    ConflictResolution, EditMode, ElementKind, ElementRef, FilterKind, NameFilter, PathOrder,
    ReferenceFlag, SearchDirection,
};
pub use types::{Matrix4, Points3};
pub use viewing::{
    ClipIndicator, ClipOperator, DeferralMode, HalfSpace3, HlhsrMode, Limits3, ModificationMode,
    RelativePriority, ViewRepresentation, VisualState,
};

/// The protocol version this crate speaks. A server refuses a client whose
/// [`handshake::Hello::protocol_version`] differs.
pub const PROTOCOL_VERSION: u32 = 1;
