//! Node branches on workstations: posting a branch so its FIGURE nodes
//! show their structure networks and its LIGHT nodes place light sources,
//! the display of transient states, and views bound to CAMERA nodes.
//! Editing calls are pipelined (their errors come back from
//! [`BlockingClient::sync`]); the inquiry blocks.

use phigs_protocol::{Operation, PostedNode, Reply};

use super::BlockingClient;
use crate::error::ClientError;

impl BlockingClient {
    /// Posts the node branch rooted at `node` to `workstation` with
    /// `priority` in [0, 1], shared with posted structures.
    pub fn post_node(
        &mut self,
        workstation: i32,
        node: i32,
        priority: f32,
    ) -> Result<(), ClientError> {
        self.queue(Operation::PostNode {
            workstation,
            node,
            priority,
        })
    }

    /// Removes the node branch rooted at `node` from `workstation`.
    pub fn unpost_node(&mut self, workstation: i32, node: i32) -> Result<(), ClientError> {
        self.queue(Operation::UnpostNode { workstation, node })
    }

    /// The node branches posted to `workstation`, lowest priority first.
    pub fn inquire_posted_nodes(
        &mut self,
        workstation: i32,
    ) -> Result<Vec<PostedNode>, ClientError> {
        self.inquire(
            Operation::InquirePostedNodes { workstation },
            pick!(Reply::PostedNodes { nodes } => nodes),
        )
    }

    /// Whether `workstation` shows the transient state of posted figures
    /// over their current state, every primitive in the RGB `colour`.
    pub fn set_node_transient_display(
        &mut self,
        workstation: i32,
        show: bool,
        colour: [f32; 3],
    ) -> Result<(), ClientError> {
        self.queue(Operation::SetNodeTransientDisplay {
            workstation,
            show,
            colour,
        })
    }

    /// Binds view `view_index` (not 0) of `workstation` to the CAMERA node
    /// `camera`, or unbinds it with `None`: the view's orientation and
    /// mapping then follow the camera.
    pub fn set_view_camera(
        &mut self,
        workstation: i32,
        view_index: i32,
        camera: Option<i32>,
    ) -> Result<(), ClientError> {
        self.queue(Operation::SetViewCamera {
            workstation,
            view_index,
            camera,
        })
    }
}
