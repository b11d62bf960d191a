//! The blocking client with a PHIGS-style API: one method per PHIGS
//! function, named after it (`set_edit_mode`, `delete_element_range`,
//! `set_polyline_representation`). The methods of the functions added
//! with structure editing, archiving, attributes, workstation tables, the
//! data hierarchy and its display, and sharing a server with other
//! sessions live in the submodules, one per subject.

mod archive;
mod attributes;
mod input;
mod node_display;
mod nodes;
mod plus;
mod sessions;
mod structures;
mod workstations;

use phigs_protocol::{
    CompositionType, ControlFlag, Image, ImageFormat, InteriorStyle, Matrix4, Operation,
    PostedStructure, RegenerationFlag, Reply, StructureStatus, WorkstationType,
};
use tokio::runtime::Runtime;

pub use nodes::{IkOutcome, NodeAnimation, NodeDerivatives, NodeInfo, NodeState};
pub use sessions::SnapshotWritten;

use crate::addr::ServerAddr;
use crate::client::{Answer, Client, ClientOptions};
use crate::error::ClientError;

/// A blocking connection to a Phigs server, one method per PHIGS function.
///
/// Output and attribute functions are pipelined as in the async [`Client`]:
/// they return once queued, and [`BlockingClient::sync`] returns the errors
/// they caused. Inquiries block until answered.
pub struct BlockingClient {
    runtime: Runtime,
    client: Client,
}

impl BlockingClient {
    /// Connects over TCP or a Unix socket.
    pub fn connect(addr: &ServerAddr, options: ClientOptions) -> Result<Self, ClientError> {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()?;
        let client = runtime.block_on(Client::connect(addr, options))?;
        Ok(Self { runtime, client })
    }

    /// Wraps an async client and the runtime it was made on.
    pub fn from_async(runtime: Runtime, client: Client) -> Self {
        Self { runtime, client }
    }

    /// The async client underneath.
    pub fn as_async(&mut self) -> &mut Client {
        &mut self.client
    }

    /// Queues any operation.
    pub fn send(&mut self, op: Operation) -> Result<u64, ClientError> {
        self.runtime.block_on(self.client.send(op))
    }

    /// Sends queued operations without waiting for anything.
    pub fn flush(&mut self) -> Result<(), ClientError> {
        self.runtime.block_on(self.client.flush())
    }

    /// Waits until everything sent has been applied; returns the errors.
    pub fn sync(&mut self) -> Result<Vec<Answer>, ClientError> {
        self.runtime.block_on(self.client.sync())
    }

    fn queue(&mut self, op: Operation) -> Result<(), ClientError> {
        self.send(op).map(drop)
    }

    /// Sends the inquiry `op`, waits for its reply and takes the answer out
    /// of it with `pick` (see the `pick!` macro).
    fn inquire<T>(
        &mut self,
        op: Operation,
        pick: impl FnOnce(Reply) -> Option<T>,
    ) -> Result<T, ClientError> {
        self.runtime.block_on(self.client.inquire(op, pick))
    }

    /// `popen_ws` of an offscreen workstation of `width` x `height` pixels.
    pub fn open_workstation(
        &mut self,
        id: i32,
        width: u32,
        height: u32,
    ) -> Result<(), ClientError> {
        let kind = WorkstationType::Offscreen { width, height };
        self.queue(Operation::OpenWorkstation { id, kind })
    }

    /// `pclose_ws`.
    pub fn close_workstation(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::CloseWorkstation { id })
    }

    /// `popen_struct`.
    pub fn open_structure(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::OpenStructure { id })
    }

    /// `pclose_struct`.
    pub fn close_structure(&mut self) -> Result<(), ClientError> {
        self.queue(Operation::CloseStructure)
    }

    /// `ppolyline3`.
    pub fn polyline3(&mut self, points: &[[f32; 3]]) -> Result<(), ClientError> {
        self.queue(Operation::Polyline3 {
            points: points.into(),
        })
    }

    /// `ppolymarker3`.
    pub fn polymarker3(&mut self, points: &[[f32; 3]]) -> Result<(), ClientError> {
        self.queue(Operation::Polymarker3 {
            points: points.into(),
        })
    }

    /// `pfill_area3`.
    pub fn fill_area3(&mut self, points: &[[f32; 3]]) -> Result<(), ClientError> {
        self.queue(Operation::FillArea3 {
            points: points.into(),
        })
    }

    /// `pset_line_colr_ind`.
    pub fn set_polyline_colour_index(&mut self, index: i32) -> Result<(), ClientError> {
        self.queue(Operation::SetPolylineColourIndex { index })
    }

    /// `pset_linewidth`.
    pub fn set_linewidth_scale_factor(&mut self, scale: f32) -> Result<(), ClientError> {
        self.queue(Operation::SetLinewidthScaleFactor { scale })
    }

    /// `pset_marker_colr_ind`.
    pub fn set_polymarker_colour_index(&mut self, index: i32) -> Result<(), ClientError> {
        self.queue(Operation::SetPolymarkerColourIndex { index })
    }

    /// `pset_marker_type`.
    pub fn set_marker_type(&mut self, marker_type: i32) -> Result<(), ClientError> {
        self.queue(Operation::SetMarkerType { marker_type })
    }

    /// `pset_marker_size`.
    pub fn set_marker_size_scale_factor(&mut self, scale: f32) -> Result<(), ClientError> {
        self.queue(Operation::SetMarkerSizeScaleFactor { scale })
    }

    /// `pset_int_colr_ind`.
    pub fn set_interior_colour_index(&mut self, index: i32) -> Result<(), ClientError> {
        self.queue(Operation::SetInteriorColourIndex { index })
    }

    /// `pset_int_style`.
    pub fn set_interior_style(&mut self, style: InteriorStyle) -> Result<(), ClientError> {
        self.queue(Operation::SetInteriorStyle { style })
    }

    /// `pset_colr_rep`.
    pub fn set_colour_representation(
        &mut self,
        workstation: i32,
        index: i32,
        colour: [f32; 3],
    ) -> Result<(), ClientError> {
        self.queue(Operation::SetColourRepresentation {
            workstation,
            index,
            colour,
        })
    }

    /// `pset_local_tran3`.
    pub fn set_local_transformation3(
        &mut self,
        matrix: Matrix4,
        composition: CompositionType,
    ) -> Result<(), ClientError> {
        self.queue(Operation::SetLocalTransformation3 {
            matrix,
            composition,
        })
    }

    /// `pexec_struct`.
    pub fn execute_structure(&mut self, id: i32) -> Result<(), ClientError> {
        self.queue(Operation::ExecuteStructure { id })
    }

    /// `ppost_struct`.
    pub fn post_structure(
        &mut self,
        workstation: i32,
        structure: i32,
        priority: f32,
    ) -> Result<(), ClientError> {
        self.queue(Operation::PostStructure {
            workstation,
            structure,
            priority,
        })
    }

    /// `punpost_struct`.
    pub fn unpost_structure(
        &mut self,
        workstation: i32,
        structure: i32,
    ) -> Result<(), ClientError> {
        self.queue(Operation::UnpostStructure {
            workstation,
            structure,
        })
    }

    /// `pupd_ws` with regeneration performed.
    pub fn update_workstation(&mut self, workstation: i32) -> Result<(), ClientError> {
        self.queue(Operation::UpdateWorkstation {
            workstation,
            regeneration: RegenerationFlag::Perform,
        })
    }

    /// `predraw_all_structs`, always clearing.
    pub fn redraw_all_structures(&mut self, workstation: i32) -> Result<(), ClientError> {
        self.queue(Operation::RedrawAllStructures {
            workstation,
            control: ControlFlag::Always,
        })
    }

    /// `pinq_struct_status`.
    pub fn inquire_structure_status(&mut self, id: i32) -> Result<StructureStatus, ClientError> {
        self.runtime
            .block_on(self.client.inquire_structure_status(id))
    }

    /// `pinq_elem_ptr`.
    pub fn inquire_element_pointer(&mut self) -> Result<u32, ClientError> {
        self.runtime.block_on(self.client.inquire_element_pointer())
    }

    /// `pinq_posted_structs`.
    pub fn inquire_posted_structures(
        &mut self,
        workstation: i32,
    ) -> Result<Vec<PostedStructure>, ClientError> {
        self.runtime
            .block_on(self.client.inquire_posted_structures(workstation))
    }

    /// The current picture of an offscreen workstation.
    pub fn fetch_image(
        &mut self,
        workstation: i32,
        format: ImageFormat,
    ) -> Result<Image, ClientError> {
        self.runtime
            .block_on(self.client.fetch_image(workstation, format))
    }
}
