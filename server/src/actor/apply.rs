//! Applying one operation: validate everything, then change the state.
//!
//! [`Actor::apply`] routes each operation to the part of the actor that
//! owns it: structures and their elements (`structure_ops.rs`), archive
//! files (`archive_ops.rs`), workstations (`workstation_ops.rs`), input
//! (`input_ops.rs`), the data hierarchy (`node_ops.rs`) and its display on
//! workstations (`node_display.rs`). Every function validates all of its
//! arguments before it changes anything.

use phigs_protocol::{ErrorCode, Operation, PhigsError, Reply, ServerMessage};

use super::{session_ops, Actor, SessionId};
use crate::workstation::Workstation;

/// Why an operation was ignored: its error number and a message for people.
pub(super) type Failure = (ErrorCode, String);

/// What a successfully applied operation answers.
// A short-lived return value, moved once: boxing the reply would cost an
// allocation per inquiry for nothing.
#[allow(clippy::large_enum_variant)]
pub(super) enum Outcome {
    /// Nothing: editing and control functions.
    Done,
    /// An immediate reply.
    Reply(Reply),
    /// The render thread will answer.
    Deferred,
    /// Applied, with a PHIGS warning (an error number and a message) for
    /// the session.
    Warning(Failure),
}

impl Actor {
    /// Applies `op` for `session` and reports its reply or error; returns
    /// whether it was applied (with or without a warning).
    pub(super) fn apply(&mut self, session: SessionId, seq: u64, op: Operation) -> bool {
        let name = op.name();
        let workstation_change = if op.expects_reply() {
            None
        } else {
            self.model_version = self.model_version.wrapping_add(1);
            session_ops::workstation_change(&op)
        };
        let journaled = self.journal_record(session, &op);
        let outcome = self.try_apply(session, seq, op);
        let applied = outcome.is_ok();
        if !applied {
            self.journal_refused(journaled);
        }
        if applied {
            self.session_state(session).operations_applied += 1;
            if let Some((id, change)) = workstation_change {
                self.note_workstation_change(id, change);
            }
        }
        match outcome {
            Ok(Outcome::Done | Outcome::Deferred) => {}
            Ok(Outcome::Reply(reply)) => self.send(session, ServerMessage::Reply { seq, reply }),
            Ok(Outcome::Warning((code, message))) | Err((code, message)) => {
                let error = PhigsError::new(code, name, message);
                self.send(session, ServerMessage::Error { seq, error });
            }
        }
        applied
    }

    fn try_apply(
        &mut self,
        session: SessionId,
        seq: u64,
        op: Operation,
    ) -> Result<Outcome, Failure> {
        match op {
            Operation::Sync => Ok(Outcome::Reply(Reply::Synced)),
            op @ (Operation::OpenStructure { .. }
            | Operation::CloseStructure
            | Operation::Polyline3 { .. }
            | Operation::Polymarker3 { .. }
            | Operation::FillArea3 { .. }
            | Operation::SetPolylineColourIndex { .. }
            | Operation::SetLinewidthScaleFactor { .. }
            | Operation::SetPolymarkerColourIndex { .. }
            | Operation::SetMarkerType { .. }
            | Operation::SetMarkerSizeScaleFactor { .. }
            | Operation::SetInteriorColourIndex { .. }
            | Operation::SetInteriorStyle { .. }
            | Operation::SetLocalTransformation3 { .. }
            | Operation::ExecuteStructure { .. }
            | Operation::InquireStructureStatus { .. }
            | Operation::InquireElementPointer
            | Operation::SetEditMode { .. }
            | Operation::SetElementPointer { .. }
            | Operation::OffsetElementPointer { .. }
            | Operation::SetElementPointerAtLabel { .. }
            | Operation::Label { .. }
            | Operation::DeleteElement
            | Operation::DeleteElementRange { .. }
            | Operation::DeleteElementsBetweenLabels { .. }
            | Operation::CopyAllElementsFromStructure { .. }
            | Operation::EmptyStructure { .. }
            | Operation::ApplicationData { .. }
            | Operation::DeleteStructure { .. }
            | Operation::DeleteStructureNetwork { .. }
            | Operation::DeleteAllStructures
            | Operation::ChangeStructureIdentifier { .. }
            | Operation::ChangeStructureReferences { .. }
            | Operation::ChangeStructureIdentifierAndReferences { .. }
            | Operation::InquireStructureIdentifiers
            | Operation::InquireOpenStructure
            | Operation::InquireEditMode
            | Operation::InquireCurrentElementTypeAndSize
            | Operation::InquireCurrentElementContent
            | Operation::InquireElementTypeAndSize { .. }
            | Operation::InquireElementContent { .. }
            | Operation::InquirePathsToAncestors { .. }
            | Operation::InquirePathsToDescendants { .. }
            | Operation::ElementSearch { .. }
            | Operation::IncrementalSpatialSearch3 { .. }
            | Operation::SetLinetype { .. }
            | Operation::SetPolylineColour { .. }
            | Operation::SetPolymarkerColour { .. }
            | Operation::SetTextFont { .. }
            | Operation::SetTextPrecision { .. }
            | Operation::SetCharacterExpansionFactor { .. }
            | Operation::SetCharacterSpacing { .. }
            | Operation::SetTextColourIndex { .. }
            | Operation::SetTextColour { .. }
            | Operation::SetCharacterHeight { .. }
            | Operation::SetCharacterUpVector { .. }
            | Operation::SetTextPath { .. }
            | Operation::SetTextAlignment { .. }
            | Operation::SetInteriorStyleIndex { .. }
            | Operation::SetInteriorColour { .. }
            | Operation::SetEdgeFlag { .. }
            | Operation::SetEdgetype { .. }
            | Operation::SetEdgewidthScaleFactor { .. }
            | Operation::SetEdgeColourIndex { .. }
            | Operation::SetEdgeColour { .. }
            | Operation::SetIndividualAsf { .. }
            | Operation::SetPolylineIndex { .. }
            | Operation::SetPolymarkerIndex { .. }
            | Operation::SetTextIndex { .. }
            | Operation::SetInteriorIndex { .. }
            | Operation::SetEdgeIndex { .. }
            | Operation::AddNamesToSet { .. }
            | Operation::RemoveNamesFromSet { .. }
            | Operation::SetViewIndex { .. }
            | Operation::SetHlhsrIdentifier { .. }
            | Operation::SetPickIdentifier { .. }
            | Operation::SetGlobalTransformation3 { .. }
            | Operation::SetModellingClippingVolume3 { .. }
            | Operation::SetModellingClippingIndicator { .. }
            | Operation::RestoreModellingClippingVolume) => self.apply_structure(session, op),
            op @ (Operation::OpenArchiveFile { .. }
            | Operation::CloseArchiveFile { .. }
            | Operation::ArchiveStructures { .. }
            | Operation::ArchiveStructureNetworks { .. }
            | Operation::ArchiveAllStructures { .. }
            | Operation::RetrieveStructures { .. }
            | Operation::RetrieveStructureNetworks { .. }
            | Operation::RetrieveAllStructures { .. }
            | Operation::RetrievePathsToAncestors { .. }
            | Operation::RetrievePathsToDescendants { .. }
            | Operation::RetrieveStructureIdentifiers { .. }
            | Operation::DeleteStructuresFromArchive { .. }
            | Operation::DeleteStructureNetworksFromArchive { .. }
            | Operation::DeleteAllStructuresFromArchive { .. }
            | Operation::SetConflictResolution { .. }
            | Operation::InquireConflictResolution) => self.apply_archive(session, op),
            op @ (Operation::OpenWorkstation { .. }
            | Operation::CloseWorkstation { .. }
            | Operation::SetColourRepresentation { .. }
            | Operation::PostStructure { .. }
            | Operation::UnpostStructure { .. }
            | Operation::UpdateWorkstation { .. }
            | Operation::RedrawAllStructures { .. }
            | Operation::InquirePostedStructures { .. }
            | Operation::FetchImage { .. }
            | Operation::UnpostAllStructures { .. }
            | Operation::SetRepresentation { .. }
            | Operation::SetViewRepresentation3 { .. }
            | Operation::SetViewTransformationInputPriority { .. }
            | Operation::SetWorkstationWindow3 { .. }
            | Operation::SetWorkstationViewport3 { .. }
            | Operation::SetFilter { .. }
            | Operation::SetDisplayUpdateState { .. }
            | Operation::SetHlhsrMode { .. }
            | Operation::InquireSetOfOpenWorkstations
            | Operation::InquireDisplayUpdateState { .. }
            | Operation::InquireWorkstationTransformation3 { .. }
            | Operation::InquireViewRepresentation { .. }
            | Operation::InquireRepresentation { .. }
            | Operation::InquireDefinedIndices { .. }
            | Operation::InquireFilter { .. }
            | Operation::InquireTraversalTrace { .. }) => self.apply_workstation(session, seq, op),
            op @ (Operation::FillAreaSet3 { .. }
            | Operation::CellArray3 { .. }
            | Operation::SetPatternSize { .. }
            | Operation::SetPatternReferencePointAndVectors { .. }
            | Operation::Text3 { .. }
            | Operation::Text { .. }
            | Operation::AnnotationTextRelative3 { .. }
            | Operation::SetAnnotationTextCharacterHeight { .. }
            | Operation::SetAnnotationTextCharacterUpVector { .. }
            | Operation::SetAnnotationTextPath { .. }
            | Operation::SetAnnotationTextAlignment { .. }
            | Operation::SetAnnotationStyle { .. }
            | Operation::PolylineSet3Data { .. }
            | Operation::FillArea3Data { .. }
            | Operation::FillAreaSet3Data { .. }
            | Operation::SetOfFillAreaSet3Data { .. }
            | Operation::TriangleStrip3Data { .. }
            | Operation::QuadrilateralMesh3Data { .. }
            | Operation::NonUniformBSplineCurve { .. }
            | Operation::NonUniformBSplineSurface { .. }
            | Operation::SetCurveApproximationCriteria { .. }
            | Operation::SetSurfaceApproximationCriteria { .. }
            | Operation::SetPolylineShadingMethod { .. }
            | Operation::SetInteriorShadingMethod { .. }
            | Operation::SetBackInteriorShadingMethod { .. }
            | Operation::SetReflectanceProperties { .. }
            | Operation::SetBackReflectanceProperties { .. }
            | Operation::SetInteriorReflectanceEquation { .. }
            | Operation::SetBackInteriorReflectanceEquation { .. }
            | Operation::SetBackInteriorStyle { .. }
            | Operation::SetBackInteriorColour { .. }
            | Operation::SetLightSourceState { .. }
            | Operation::SetFaceCullingMode { .. }
            | Operation::SetFaceDistinguishingMode { .. }
            | Operation::SetDepthCueIndex { .. }) => self.apply_structure(session, op),
            op @ (Operation::SetLightSourceRepresentation { .. }
            | Operation::SetDepthCueRepresentation { .. }
            | Operation::InquireLightSourceRepresentation { .. }
            | Operation::InquireDepthCueRepresentation { .. }) => {
                self.apply_workstation(session, seq, op)
            }
            op @ (Operation::InitializePick3 { .. }
            | Operation::SetPickMode { .. }
            | Operation::SetPickFilter { .. }
            | Operation::RequestPick3 { .. }
            | Operation::SamplePick3 { .. }
            | Operation::PickInput { .. }
            | Operation::InquirePickDeviceState { .. }) => self.apply_input(session, op),
            op @ (Operation::NodeCreate { .. }
            | Operation::NodeDelete { .. }
            | Operation::NodeRename { .. }
            | Operation::NodeSetDof { .. }
            | Operation::NodeSetDofs { .. }
            | Operation::NodeSetFree { .. }
            | Operation::NodeTransientSet { .. }
            | Operation::NodeTransientValidate { .. }
            | Operation::NodeTransientDiscard { .. }
            | Operation::NodeDock { .. }
            | Operation::NodeUndock { .. }
            | Operation::NodeTransfer { .. }
            | Operation::NodeRelativeTransform { .. }
            | Operation::InquireNodeGlobalTransform { .. }
            | Operation::NodeSolveIk { .. }
            | Operation::InquireNode { .. }
            | Operation::NodeShare { .. }
            | Operation::NodeTransientSetFree { .. }
            | Operation::NodeSetCamera { .. }
            | Operation::NodeEndStep
            | Operation::InquireNodeState { .. }
            | Operation::InquireNodeDerivatives { .. }
            | Operation::NodeKeyframesSet { .. }
            | Operation::NodePlay { .. }
            | Operation::NodeSeek { .. }
            | Operation::InquireNodeAnimation
            | Operation::SubscribeNodeEvents { .. }) => self.apply_node(session, op),
            op @ (Operation::PostNode { .. }
            | Operation::UnpostNode { .. }
            | Operation::InquirePostedNodes { .. }
            | Operation::SetNodeTransientDisplay { .. }
            | Operation::SetViewCamera { .. }) => self.apply_node_display(op),
            op @ (Operation::Subscribe { .. }
            | Operation::Unsubscribe { .. }
            | Operation::InquireServerState
            | Operation::InquireSessions) => self.apply_session(session, op),
            Operation::AdminSnapshot => self.admin_snapshot(),
        }
    }

    /// Open workstation `id`: error 3 when no workstation is open (ISO
    /// 9592's state check comes first), 54 when `id` is not.
    pub(super) fn workstation(&self, id: i32) -> Result<&Workstation, Failure> {
        let none_open = self.workstations.is_empty();
        self.workstations
            .get(&id)
            .ok_or_else(|| ws_not_open(id, none_open))
    }

    /// [`Actor::workstation`], to change it.
    pub(super) fn workstation_mut(&mut self, id: i32) -> Result<&mut Workstation, Failure> {
        let none_open = self.workstations.is_empty();
        self.workstations
            .get_mut(&id)
            .ok_or_else(|| ws_not_open(id, none_open))
    }

    pub(super) fn session_state(&mut self, session: SessionId) -> &mut super::SessionState {
        self.sessions.entry(session).or_default()
    }

    pub(super) fn outbound(&self, session: SessionId) -> Result<super::Outbound, Failure> {
        self.sessions
            .get(&session)
            .and_then(|s| s.outbound.clone())
            .ok_or_else(|| bad_argument("the session has no connection to answer on"))
    }
}

pub(super) fn no_open_structure() -> Failure {
    (
        ErrorCode::NOT_STOP,
        "no structure is open; call open_structure first".to_owned(),
    )
}

pub(super) fn structure_missing(id: i32) -> Failure {
    (
        ErrorCode::BAD_STRUCT,
        format!("structure {id} does not exist"),
    )
}

/// Error 3 when no workstation is open at all (`none_open`), otherwise 54.
pub(super) fn ws_not_open(id: i32, none_open: bool) -> Failure {
    if none_open {
        (
            ErrorCode::NOT_WSOP,
            format!("workstation {id} is not open: no workstation is open"),
        )
    } else {
        (
            ErrorCode::WS_NOT_OPEN,
            format!("workstation {id} is not open"),
        )
    }
}

pub(super) fn bad_argument(message: impl Into<String>) -> Failure {
    (ErrorCode::BAD_ARGUMENT, message.into())
}
