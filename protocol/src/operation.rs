//! The operation enum: every function a client can call.

use serde::{Deserialize, Serialize};

use crate::attributes::{
    Aspect, AspectSource, EdgeFlag, GeneralColour, HorizontalAlignment, Representation,
    ReturnedValues, TableKind, TextPath, TextPrecision, VerticalAlignment,
};
use crate::input::{EchoSwitch, OperatingMode, PickStatus, PickStep};
use crate::node::{CameraSpec, NodeKindSpec, Transform3};
use crate::plus::{
    CullingMode, CurveApproximation, DepthCueRepresentation, DistinguishingMode, FacetData,
    FillAreaSetData, LightSource, PolylineShadingMethod, ReflectanceEquation,
    ReflectanceProperties, ShadingMethod, SurfaceApproximation, VertexData,
};
use crate::structure::{
    ConflictResolution, EditMode, ElementKind, ElementRef, FilterKind, NameFilter, PathOrder,
    ReferenceFlag, SearchDirection,
};
use crate::types::{Matrix4, Points3};
use crate::viewing::{
    ClipIndicator, ClipOperator, DeferralMode, HalfSpace3, HlhsrMode, Limits3, ModificationMode,
    RelativePriority, ViewRepresentation,
};

/// One PHIGS function call.
///
/// Variant names are the PHIGS C-binding function names in snake_case
/// (`popen_struct` is `open_structure`, `ppolyline3` is `polyline3`). In JSON
/// an operation with arguments is an object with one key,
/// `{"open_structure": {"id": 1}}`, and one without is a plain string,
/// `"close_structure"`.
///
/// Output primitives, attribute settings, transformations and
/// `execute_structure` are *structure elements*: they are inserted into the
/// open structure at its element pointer. The other functions act at once.
///
/// The order of variants is part of the wire format: add new variants at the
/// end only.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Operation {
    /// Open a workstation with identifier `id`, `popen_ws`.
    OpenWorkstation {
        /// Workstation identifier chosen by the application.
        id: i32,
        /// What kind of workstation to open.
        kind: WorkstationType,
    },
    /// Close a workstation, `pclose_ws`. Its postings are removed.
    CloseWorkstation {
        /// Workstation identifier.
        id: i32,
    },
    /// Open a structure for editing, `popen_struct`; it is created empty if
    /// it does not exist. The element pointer is set to its last element.
    OpenStructure {
        /// Structure identifier.
        id: i32,
    },
    /// Close the open structure, `pclose_struct`.
    CloseStructure,
    /// Polyline element, `ppolyline3`.
    Polyline3 {
        /// Vertices in modelling coordinates.
        points: Points3,
    },
    /// Polymarker element, `ppolymarker3`.
    Polymarker3 {
        /// Marker positions in modelling coordinates.
        points: Points3,
    },
    /// Fill area element, `pfill_area3`.
    FillArea3 {
        /// Boundary vertices in modelling coordinates; the area closes itself.
        points: Points3,
    },
    /// Polyline colour index element, `pset_line_colr_ind`.
    SetPolylineColourIndex {
        /// Index into the workstation colour table.
        index: i32,
    },
    /// Linewidth scale factor element, `pset_linewidth`. Width 1.0 is one
    /// device pixel.
    SetLinewidthScaleFactor {
        /// Scale factor applied to the nominal linewidth.
        scale: f32,
    },
    /// Polymarker colour index element, `pset_marker_colr_ind`.
    SetPolymarkerColourIndex {
        /// Index into the workstation colour table.
        index: i32,
    },
    /// Marker type element, `pset_marker_type`: 1 dot, 2 plus, 3 asterisk,
    /// 4 circle, 5 diagonal cross.
    SetMarkerType {
        /// The marker type.
        marker_type: i32,
    },
    /// Marker size scale factor element, `pset_marker_size`. The nominal
    /// marker is 7 device pixels across.
    SetMarkerSizeScaleFactor {
        /// Scale factor applied to the nominal marker size.
        scale: f32,
    },
    /// Interior colour index element, `pset_int_colr_ind`.
    SetInteriorColourIndex {
        /// Index into the workstation colour table.
        index: i32,
    },
    /// Interior style element, `pset_int_style`.
    SetInteriorStyle {
        /// The interior style.
        style: InteriorStyle,
    },
    /// Set an entry of a workstation's colour table, `pset_colr_rep`.
    SetColourRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// Colour table index, 0 or more.
        index: i32,
        /// Red, green, blue, each in [0, 1].
        colour: [f32; 3],
    },
    /// Local modelling transformation element, `pset_local_tran3`.
    SetLocalTransformation3 {
        /// The transformation.
        matrix: Matrix4,
        /// How it combines with the current local transformation.
        composition: CompositionType,
    },
    /// Execute structure element, `pexec_struct`: traverse structure `id`
    /// here, then restore the traversal state.
    ExecuteStructure {
        /// Identifier of the structure to execute.
        id: i32,
    },
    /// Post a structure to a workstation, `ppost_struct`.
    PostStructure {
        /// Workstation identifier.
        workstation: i32,
        /// Structure identifier.
        structure: i32,
        /// Display priority in [0, 1]; higher is drawn on top.
        priority: f32,
    },
    /// Remove a structure from a workstation's posted list, `punpost_struct`.
    UnpostStructure {
        /// Workstation identifier.
        workstation: i32,
        /// Structure identifier.
        structure: i32,
    },
    /// Bring the picture of a workstation up to date, `pupd_ws`.
    UpdateWorkstation {
        /// Workstation identifier.
        workstation: i32,
        /// Whether a pending regeneration is performed now.
        #[serde(default)]
        regeneration: RegenerationFlag,
    },
    /// Clear the display surface and redraw every posted structure,
    /// `predraw_all_structs`.
    RedrawAllStructures {
        /// Workstation identifier.
        workstation: i32,
        /// Whether the display surface is cleared only when not empty.
        #[serde(default)]
        control: ControlFlag,
    },
    /// Ask for a reply once every earlier request of this session has been
    /// applied. The reply is [`crate::Reply::Synced`].
    Sync,
    /// `pinq_struct_status`: reply [`crate::Reply::StructureStatus`].
    InquireStructureStatus {
        /// Structure identifier.
        id: i32,
    },
    /// `pinq_elem_ptr`: reply [`crate::Reply::ElementPointer`].
    InquireElementPointer,
    /// `pinq_posted_structs`: reply [`crate::Reply::PostedStructures`].
    InquirePostedStructures {
        /// Workstation identifier.
        workstation: i32,
    },
    /// Fetch the current picture of an offscreen workstation: reply
    /// [`crate::Reply::Image`].
    FetchImage {
        /// Workstation identifier.
        workstation: i32,
        /// How the pixels are encoded.
        #[serde(default)]
        format: ImageFormat,
    },

    // Structure editing (ISO 9592 4.4.4).
    /// `pset_edit_mode`.
    SetEditMode {
        /// Insert or replace.
        mode: EditMode,
    },
    /// `pset_elem_ptr`: clamped to [0, number of elements].
    SetElementPointer {
        /// The new element pointer.
        position: i32,
    },
    /// `poffset_elem_ptr`: clamped to [0, number of elements].
    OffsetElementPointer {
        /// Added to the element pointer.
        offset: i32,
    },
    /// `pset_elem_ptr_label`: move forward to the next label element.
    SetElementPointerAtLabel {
        /// The label to find after the pointer.
        label: i32,
    },
    /// Label element, `plabel`.
    Label {
        /// The label.
        label: i32,
    },
    /// `pdel_elem`: delete the element at the pointer.
    DeleteElement,
    /// `pdel_elem_range`: delete the elements between two positions,
    /// inclusive.
    DeleteElementRange {
        /// One end of the range.
        first: i32,
        /// The other end.
        last: i32,
    },
    /// `pdel_elems_labels`: delete the elements strictly between two labels.
    DeleteElementsBetweenLabels {
        /// The first label, searched forward from the pointer.
        first: i32,
        /// The second label, searched forward from the first.
        second: i32,
    },
    /// `pcopy_all_elems_struct`: insert a copy of another structure's
    /// elements at the pointer.
    CopyAllElementsFromStructure {
        /// The structure to copy from.
        id: i32,
    },
    /// `pempty_struct`.
    EmptyStructure {
        /// The structure to empty.
        id: i32,
    },
    /// Application data element, `pappl_data`: opaque bytes.
    ApplicationData {
        /// The data.
        #[serde(with = "serde_bytes")]
        data: Vec<u8>,
    },

    // Structure management (ISO 9592 4.4.5).
    /// `pdel_struct`.
    DeleteStructure {
        /// The structure to delete.
        id: i32,
    },
    /// `pdel_struct_net`.
    DeleteStructureNetwork {
        /// The root of the network.
        id: i32,
        /// What to do with structures referenced from outside the network.
        references: ReferenceFlag,
    },
    /// `pdel_all_structs`.
    DeleteAllStructures,
    /// `pchange_struct_id`.
    ChangeStructureIdentifier {
        /// The structure to rename.
        original: i32,
        /// Its new identifier.
        result: i32,
    },
    /// `pchange_struct_refs`.
    ChangeStructureReferences {
        /// The structure whose references change.
        original: i32,
        /// What they refer to instead.
        result: i32,
    },
    /// `pchange_struct_id_refs`.
    ChangeStructureIdentifierAndReferences {
        /// The structure to rename.
        original: i32,
        /// Its new identifier.
        result: i32,
    },

    // Structure inquiries.
    /// `pinq_struct_ids`: reply [`crate::Reply::StructureIdentifiers`].
    InquireStructureIdentifiers,
    /// `pinq_open_struct`: reply [`crate::Reply::OpenStructure`].
    InquireOpenStructure,
    /// `pinq_edit_mode`: reply [`crate::Reply::EditMode`].
    InquireEditMode,
    /// `pinq_cur_elem_type_size`: reply [`crate::Reply::ElementTypeAndSize`].
    InquireCurrentElementTypeAndSize,
    /// `pinq_cur_elem_content`: reply [`crate::Reply::ElementContent`].
    InquireCurrentElementContent,
    /// `pinq_elem_type_size`: reply [`crate::Reply::ElementTypeAndSize`].
    InquireElementTypeAndSize {
        /// Structure identifier.
        structure: i32,
        /// Element position, from 1.
        element: i32,
    },
    /// `pinq_elem_content`: reply [`crate::Reply::ElementContent`].
    InquireElementContent {
        /// Structure identifier.
        structure: i32,
        /// Element position, from 1.
        element: i32,
    },
    /// `pinq_paths_ances`: reply [`crate::Reply::Paths`].
    InquirePathsToAncestors {
        /// The structure whose ancestors are listed.
        structure: i32,
        /// Which part of a path longer than `depth` is kept.
        order: PathOrder,
        /// Longest path returned (0: whole paths).
        depth: i32,
    },
    /// `pinq_paths_descs`: reply [`crate::Reply::Paths`].
    InquirePathsToDescendants {
        /// The structure whose descendants are listed.
        structure: i32,
        /// Which part of a path longer than `depth` is kept.
        order: PathOrder,
        /// Longest path returned (0: whole paths).
        depth: i32,
    },
    /// `pelem_search`: reply [`crate::Reply::ElementSearch`].
    ElementSearch {
        /// Structure to search.
        structure: i32,
        /// Position to start at (clamped to the structure).
        start: i32,
        /// Direction.
        direction: SearchDirection,
        /// Kinds that match.
        include: Vec<ElementKind>,
        /// Kinds that never match.
        exclude: Vec<ElementKind>,
    },
    /// `pincr_spa_search3`: reply [`crate::Reply::SpatialSearch`].
    IncrementalSpatialSearch3 {
        /// Search reference point in world coordinates.
        reference: [f32; 3],
        /// Greatest distance from the reference point.
        distance: f32,
        /// Where the last search stopped (empty: from the start of the first
        /// structure of the path).
        start_path: Vec<ElementRef>,
        /// Whether modelling clipping applies.
        clipping: ClipIndicator,
        /// Index in the start path above which the search does not climb.
        ceiling: i32,
        /// Primitives whose name set passes this filter are found.
        normal: NameFilter,
        /// Primitives whose name set passes this filter are not found.
        inverted: NameFilter,
    },

    // Archive files (ISO 9592 4.4.6).
    /// `popen_ar_file`.
    OpenArchiveFile {
        /// Archive file identifier chosen by the application.
        id: i32,
        /// File path on the server.
        path: String,
    },
    /// `pclose_ar_file`.
    CloseArchiveFile {
        /// Archive file identifier.
        id: i32,
    },
    /// `par_structs`.
    ArchiveStructures {
        /// Archive file identifier.
        archive: i32,
        /// Structures to archive.
        ids: Vec<i32>,
    },
    /// `par_struct_nets`.
    ArchiveStructureNetworks {
        /// Archive file identifier.
        archive: i32,
        /// Roots of the networks.
        ids: Vec<i32>,
    },
    /// `par_all_structs`.
    ArchiveAllStructures {
        /// Archive file identifier.
        archive: i32,
    },
    /// `pret_structs`.
    RetrieveStructures {
        /// Archive file identifier.
        archive: i32,
        /// Structures to retrieve.
        ids: Vec<i32>,
    },
    /// `pret_struct_nets`.
    RetrieveStructureNetworks {
        /// Archive file identifier.
        archive: i32,
        /// Roots of the networks.
        ids: Vec<i32>,
    },
    /// `pret_all_structs`.
    RetrieveAllStructures {
        /// Archive file identifier.
        archive: i32,
    },
    /// `pret_paths_ances`: reply [`crate::Reply::Paths`].
    RetrievePathsToAncestors {
        /// Archive file identifier.
        archive: i32,
        /// The structure whose ancestors are listed.
        structure: i32,
        /// Which part of a path longer than `depth` is kept.
        order: PathOrder,
        /// Longest path returned (0: whole paths).
        depth: i32,
    },
    /// `pret_paths_descs`: reply [`crate::Reply::Paths`].
    RetrievePathsToDescendants {
        /// Archive file identifier.
        archive: i32,
        /// The structure whose descendants are listed.
        structure: i32,
        /// Which part of a path longer than `depth` is kept.
        order: PathOrder,
        /// Longest path returned (0: whole paths).
        depth: i32,
    },
    /// `pret_struct_ids`: reply [`crate::Reply::StructureIdentifiers`].
    RetrieveStructureIdentifiers {
        /// Archive file identifier.
        archive: i32,
    },
    /// `pdel_structs_ar`.
    DeleteStructuresFromArchive {
        /// Archive file identifier.
        archive: i32,
        /// Structures to delete from the file.
        ids: Vec<i32>,
    },
    /// `pdel_struct_nets_ar`.
    DeleteStructureNetworksFromArchive {
        /// Archive file identifier.
        archive: i32,
        /// Roots of the networks.
        ids: Vec<i32>,
    },
    /// `pdel_all_structs_ar`.
    DeleteAllStructuresFromArchive {
        /// Archive file identifier.
        archive: i32,
    },
    /// `pset_conf_res`.
    SetConflictResolution {
        /// Resolution when archiving.
        archival: ConflictResolution,
        /// Resolution when retrieving.
        retrieval: ConflictResolution,
    },
    /// `pinq_conf_res`: reply [`crate::Reply::ConflictResolution`].
    InquireConflictResolution,

    // Attributes: individual values, bundles, names, identifiers.
    /// `pset_linetype`: 1 solid, 2 dashed, 3 dotted, 4 dash-dotted.
    SetLinetype {
        /// The linetype.
        linetype: i32,
    },
    /// `pset_line_colr` (PHIGS PLUS general colour).
    SetPolylineColour {
        /// The colour.
        colour: GeneralColour,
    },
    /// `pset_marker_colr` (PHIGS PLUS general colour).
    SetPolymarkerColour {
        /// The colour.
        colour: GeneralColour,
    },
    /// `pset_text_font`.
    SetTextFont {
        /// The font.
        font: i32,
    },
    /// `pset_text_prec`.
    SetTextPrecision {
        /// The precision.
        precision: TextPrecision,
    },
    /// `pset_char_expan`.
    SetCharacterExpansionFactor {
        /// The factor.
        factor: f32,
    },
    /// `pset_char_space`.
    SetCharacterSpacing {
        /// The spacing, a fraction of the character height.
        spacing: f32,
    },
    /// `pset_text_colr_ind`.
    SetTextColourIndex {
        /// Index into the workstation colour table.
        index: i32,
    },
    /// `pset_text_colr` (PHIGS PLUS general colour).
    SetTextColour {
        /// The colour.
        colour: GeneralColour,
    },
    /// `pset_char_ht`.
    SetCharacterHeight {
        /// The height in modelling coordinates.
        height: f32,
    },
    /// `pset_char_up_vec`.
    SetCharacterUpVector {
        /// The up vector.
        up: [f32; 2],
    },
    /// `pset_text_path`.
    SetTextPath {
        /// The path.
        path: TextPath,
    },
    /// `pset_text_align`.
    SetTextAlignment {
        /// Horizontal alignment.
        horizontal: HorizontalAlignment,
        /// Vertical alignment.
        vertical: VerticalAlignment,
    },
    /// `pset_int_style_ind`.
    SetInteriorStyleIndex {
        /// Pattern or hatch index.
        index: i32,
    },
    /// `pset_int_colr` (PHIGS PLUS general colour).
    SetInteriorColour {
        /// The colour.
        colour: GeneralColour,
    },
    /// `pset_edge_flag`.
    SetEdgeFlag {
        /// On or off.
        flag: EdgeFlag,
    },
    /// `pset_edgetype`.
    SetEdgetype {
        /// The edgetype.
        edgetype: i32,
    },
    /// `pset_edgewidth`.
    SetEdgewidthScaleFactor {
        /// The scale factor.
        scale: f32,
    },
    /// `pset_edge_colr_ind`.
    SetEdgeColourIndex {
        /// Index into the workstation colour table.
        index: i32,
    },
    /// `pset_edge_colr` (PHIGS PLUS general colour).
    SetEdgeColour {
        /// The colour.
        colour: GeneralColour,
    },
    /// `pset_indiv_asf`.
    SetIndividualAsf {
        /// The aspect.
        attribute: Aspect,
        /// Bundled or individual.
        source: AspectSource,
    },
    /// `pset_line_ind`.
    SetPolylineIndex {
        /// Polyline bundle index, 1 or more.
        index: i32,
    },
    /// `pset_marker_ind`.
    SetPolymarkerIndex {
        /// Polymarker bundle index, 1 or more.
        index: i32,
    },
    /// `pset_text_ind`.
    SetTextIndex {
        /// Text bundle index, 1 or more.
        index: i32,
    },
    /// `pset_int_ind`.
    SetInteriorIndex {
        /// Interior bundle index, 1 or more.
        index: i32,
    },
    /// `pset_edge_ind`.
    SetEdgeIndex {
        /// Edge bundle index, 1 or more.
        index: i32,
    },
    /// `padd_names_set`.
    AddNamesToSet {
        /// Names to add.
        names: Vec<u32>,
    },
    /// `premove_names_set`.
    RemoveNamesFromSet {
        /// Names to remove.
        names: Vec<u32>,
    },
    /// `pset_view_ind`.
    SetViewIndex {
        /// View table index, 0 or more.
        index: i32,
    },
    /// `pset_hlhsr_id`.
    SetHlhsrIdentifier {
        /// The identifier.
        id: i32,
    },
    /// `pset_pick_id`.
    SetPickIdentifier {
        /// The identifier.
        id: i32,
    },
    /// `pset_global_tran3`.
    SetGlobalTransformation3 {
        /// The new global modelling transformation.
        matrix: Matrix4,
    },
    /// `pset_model_clip_vol3`.
    SetModellingClippingVolume3 {
        /// Replace or intersect.
        operator: ClipOperator,
        /// Half-spaces in modelling coordinates.
        half_spaces: Vec<HalfSpace3>,
    },
    /// `pset_model_clip_ind`.
    SetModellingClippingIndicator {
        /// Clip or not.
        indicator: ClipIndicator,
    },
    /// `prestore_model_clip_vol`: back to the volume inherited at the start
    /// of the structure.
    RestoreModellingClippingVolume,

    // Workstation tables, filters and update state.
    /// `punpost_all_structs`.
    UnpostAllStructures {
        /// Workstation identifier.
        workstation: i32,
    },
    /// `pset_line_rep`, `pset_marker_rep`, `pset_text_rep`, `pset_int_rep`,
    /// `pset_edge_rep`, `pset_pat_rep`: set one bundle or pattern entry.
    SetRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// Table index, 1 or more.
        index: i32,
        /// The entry; its variant names the table.
        representation: Representation,
    },
    /// `pset_view_rep3`; view 0 cannot be changed.
    SetViewRepresentation3 {
        /// Workstation identifier.
        workstation: i32,
        /// View index, 1 or more.
        index: i32,
        /// The view.
        representation: ViewRepresentation,
    },
    /// `pset_view_tran_in_pri`.
    SetViewTransformationInputPriority {
        /// Workstation identifier.
        workstation: i32,
        /// The view whose priority changes.
        index: i32,
        /// The view it is placed next to.
        reference: i32,
        /// Above or below the reference view.
        priority: RelativePriority,
    },
    /// `pset_ws_win3`: the part of NPC shown.
    SetWorkstationWindow3 {
        /// Workstation identifier.
        workstation: i32,
        /// The window, within the unit cube.
        window: Limits3,
    },
    /// `pset_ws_vp3`: where on the display surface, in device coordinates
    /// (pixels, y up, z in [0, 1]).
    SetWorkstationViewport3 {
        /// Workstation identifier.
        workstation: i32,
        /// The viewport.
        viewport: Limits3,
    },
    /// `pset_highl_filter` and `pset_invis_filter`.
    SetFilter {
        /// Workstation identifier.
        workstation: i32,
        /// Which filter.
        kind: FilterKind,
        /// The filter.
        filter: NameFilter,
    },
    /// `pset_disp_upd_st`.
    SetDisplayUpdateState {
        /// Workstation identifier.
        workstation: i32,
        /// When pictures are brought up to date.
        deferral: DeferralMode,
        /// What may be done in between.
        modification: ModificationMode,
    },

    // Workstation inquiries.
    /// `pinq_open_wss`: reply [`crate::Reply::WorkstationIdentifiers`].
    InquireSetOfOpenWorkstations,
    /// `pinq_disp_upd_st`: reply [`crate::Reply::DisplayUpdateState`].
    InquireDisplayUpdateState {
        /// Workstation identifier.
        workstation: i32,
    },
    /// `pinq_ws_tran3`: reply [`crate::Reply::WorkstationTransformation`].
    InquireWorkstationTransformation3 {
        /// Workstation identifier.
        workstation: i32,
    },
    /// `pinq_view_rep`: reply [`crate::Reply::ViewRepresentation`].
    InquireViewRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// View index.
        index: i32,
    },
    /// `pinq_line_rep` and the other bundle, pattern and colour table
    /// inquiries: reply [`crate::Reply::Representation`].
    InquireRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// Which table.
        table: TableKind,
        /// Table index.
        index: i32,
        /// The values as set or as realised.
        #[serde(default)]
        returned: ReturnedValues,
    },
    /// `pinq_list_line_inds` and the other defined-index inquiries: reply
    /// [`crate::Reply::DefinedIndices`].
    InquireDefinedIndices {
        /// Workstation identifier.
        workstation: i32,
        /// Which table.
        table: TableKind,
    },
    /// `pinq_highl_filter` and `pinq_invis_filter`: reply
    /// [`crate::Reply::Filter`].
    InquireFilter {
        /// Workstation identifier.
        workstation: i32,
        /// Which filter.
        kind: FilterKind,
    },
    /// The canonical text form of a workstation's draw list, as traversal
    /// makes it now: reply [`crate::Reply::Trace`].
    InquireTraversalTrace {
        /// Workstation identifier.
        workstation: i32,
    },

    // Output primitives and area attributes (ISO 9592 4.5).
    /// Fill area set element, `pfill_area_set3`: several boundaries filled
    /// together with the even-odd rule, so inner boundaries make holes.
    FillAreaSet3 {
        /// The boundaries, each closing itself.
        sets: Vec<Points3>,
    },
    /// Cell array element, `pcell_array3`: a grid of colour indices mapped
    /// onto the parallelogram spanned by `corners` P, Q, R (P the corner of
    /// the first cell of the first row, Q the opposite corner, R the corner
    /// where the first row ends).
    CellArray3 {
        /// The corners P, Q and R in modelling coordinates.
        corners: [[f32; 3]; 3],
        /// Cells in a row.
        columns: u32,
        /// Rows.
        rows: u32,
        /// `columns * rows` colour indices, row by row.
        colours: Vec<i32>,
    },
    /// Pattern size element, `pset_pat_size`.
    SetPatternSize {
        /// Width of one pattern repetition in modelling coordinates.
        width: f32,
        /// Height of one pattern repetition.
        height: f32,
    },
    /// Pattern reference point and vectors element,
    /// `pset_pat_ref_point_vecs`.
    SetPatternReferencePointAndVectors {
        /// Where a pattern repetition starts.
        point: [f32; 3],
        /// The directions of the pattern's rows and columns.
        vectors: [[f32; 3]; 2],
    },

    // Pick input (ISO 9592 4.10).
    /// `pinit_pick3`.
    InitializePick3 {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number, 1 or more.
        device: i32,
        /// Initial status.
        status: PickStatus,
        /// Initial pick path.
        path: Vec<PickStep>,
        /// Echo volume in device coordinates.
        echo_volume: Limits3,
        /// Order of returned pick paths.
        order: PathOrder,
    },
    /// `pset_pick_mode`.
    SetPickMode {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
        /// Request, sample or event.
        mode: OperatingMode,
        /// Whether the pick is echoed.
        echo: EchoSwitch,
    },
    /// `pset_pick_filter`: which name sets are detectable.
    SetPickFilter {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
        /// The filter.
        filter: NameFilter,
    },
    /// `preq_pick`, with the operator's action given by the request: pick
    /// at `point`. Reply [`crate::Reply::Pick`].
    RequestPick3 {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
        /// Device coordinates (pixels, y up) of the pick.
        point: [f32; 2],
        /// Half the side of the square aperture, in pixels.
        aperture: f32,
        /// Longest pick path returned (0: whole path).
        depth: i32,
    },
    /// `psample_pick` at the device's current position `point`. Reply
    /// [`crate::Reply::Pick`].
    SamplePick3 {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
        /// Device coordinates (pixels, y up).
        point: [f32; 2],
        /// Half the side of the square aperture, in pixels.
        aperture: f32,
        /// Longest pick path returned (0: whole path).
        depth: i32,
    },
    /// An operator pick at `point` on a device in EVENT mode: the result is
    /// sent as [`crate::Event::Pick`] to the session that set the mode.
    /// Offscreen workstations have no pointer; this is how a client drives
    /// their pick devices.
    PickInput {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
        /// Device coordinates (pixels, y up).
        point: [f32; 2],
        /// Half the side of the square aperture, in pixels.
        aperture: f32,
    },
    /// `pinq_pick_st3`: reply [`crate::Reply::PickDeviceState`].
    InquirePickDeviceState {
        /// Workstation identifier.
        workstation: i32,
        /// Pick device number.
        device: i32,
    },
    /// Text element, `ptext3`: `text` drawn at `origin` in the text plane
    /// that `vectors` span (the first gives the plane's x direction, the
    /// second lies in the plane on its positive-y side).
    Text3 {
        /// The text position in modelling coordinates.
        origin: [f32; 3],
        /// The text direction vectors.
        vectors: [[f32; 3]; 2],
        /// The characters.
        text: String,
    },
    /// Text element, `ptext`: [`Operation::Text3`] at `(x, y, 0)` in the
    /// z = 0 plane, direction vectors (1, 0, 0) and (0, 1, 0).
    Text {
        /// The text position in modelling coordinates.
        origin: [f32; 2],
        /// The characters.
        text: String,
    },
    /// Annotation text element, `panno_text_rel3`: `text` drawn facing the
    /// viewer, in the NPC x-y plane, at the reference point (in NPC) moved
    /// by `offset`.
    AnnotationTextRelative3 {
        /// The reference point in modelling coordinates.
        reference: [f32; 3],
        /// The annotation offset in NPC.
        offset: [f32; 3],
        /// The characters.
        text: String,
    },
    /// `pset_anno_char_ht`.
    SetAnnotationTextCharacterHeight {
        /// The height in NPC.
        height: f32,
    },
    /// `pset_anno_char_up_vec`.
    SetAnnotationTextCharacterUpVector {
        /// The up vector.
        up: [f32; 2],
    },
    /// `pset_anno_path`.
    SetAnnotationTextPath {
        /// The path.
        path: TextPath,
    },
    /// `pset_anno_align`.
    SetAnnotationTextAlignment {
        /// Horizontal alignment.
        horizontal: HorizontalAlignment,
        /// Vertical alignment.
        vertical: VerticalAlignment,
    },
    /// `pset_anno_style`: 1 unconnected, 2 lead line (a line from the
    /// reference point to the annotation point).
    SetAnnotationStyle {
        /// The annotation style.
        style: i32,
    },
    /// `pset_hlhsr_mode`: the workstation's hidden line and hidden surface
    /// removal mode (a workstation function, not an element).
    SetHlhsrMode {
        /// Workstation identifier.
        workstation: i32,
        /// The requested HLHSR mode.
        mode: HlhsrMode,
    },

    // PHIGS PLUS (ISO/IEC 9592-4).
    /// Polyline set with data element, `ppolyline_set3_data`: unconnected
    /// polylines with optional per-vertex colours (normals are ignored).
    PolylineSet3Data {
        /// The polylines.
        polylines: Vec<VertexData>,
    },
    /// Fill area with data element, `pfill_area3_data`.
    FillArea3Data {
        /// RGB colour of the facet.
        facet_colour: Option<[f32; 3]>,
        /// Normal of the facet.
        facet_normal: Option<[f32; 3]>,
        /// The boundary; the area closes itself.
        vertices: VertexData,
    },
    /// Fill area set with data element, `pfill_area_set3_data`.
    FillAreaSet3Data {
        /// RGB colour of the facet.
        facet_colour: Option<[f32; 3]>,
        /// Normal of the facet.
        facet_normal: Option<[f32; 3]>,
        /// The boundaries, filled together even-odd.
        boundaries: Vec<VertexData>,
    },
    /// Set of fill area sets with data element,
    /// `pset_of_fill_area_set3_data`.
    SetOfFillAreaSet3Data {
        /// The fill area sets.
        sets: Vec<FillAreaSetData>,
    },
    /// Triangle strip with data element, `ptri_strip3_data`: `n` vertices
    /// make `n - 2` triangles.
    TriangleStrip3Data {
        /// Per-triangle data, `n - 2` of each given.
        #[serde(default)]
        facets: FacetData,
        /// The vertices.
        vertices: VertexData,
    },
    /// Quadrilateral mesh with data element, `pquad_mesh3_data`.
    QuadrilateralMesh3Data {
        /// Vertices along a row of the grid, 2 or more.
        columns: u32,
        /// Rows of the grid, 2 or more.
        rows: u32,
        /// Per-cell data, `(columns - 1) * (rows - 1)` of each given, row
        /// by row.
        #[serde(default)]
        facets: FacetData,
        /// The `columns * rows` vertices, row by row.
        vertices: VertexData,
    },
    /// Non-uniform B-spline curve element, `pnuni_bsp_curv`.
    NonUniformBSplineCurve {
        /// The order (degree + 1), 1 to 10.
        order: u32,
        /// The knots, non-decreasing, `control_points + order` of them.
        knots: Vec<f32>,
        /// The control points in modelling coordinates.
        control_points: Points3,
        /// One weight per control point, each above 0, for a rational
        /// curve; none for a polynomial one.
        weights: Option<Vec<f32>>,
        /// The part of the parameter range drawn, `[t_min, t_max]`.
        parameter_range: [f32; 2],
    },
    /// Non-uniform B-spline surface element, `pnuni_bsp_surf`.
    NonUniformBSplineSurface {
        /// The order along u, 1 to 10.
        u_order: u32,
        /// The order along v, 1 to 10.
        v_order: u32,
        /// The u knots, `columns + u_order` of them.
        u_knots: Vec<f32>,
        /// The v knots, `rows + v_order` of them.
        v_knots: Vec<f32>,
        /// Control points along u.
        columns: u32,
        /// Control points along v.
        rows: u32,
        /// The `columns * rows` control points, row by row (u varies
        /// fastest).
        control_points: Points3,
        /// One weight per control point for a rational surface.
        weights: Option<Vec<f32>>,
    },
    /// Curve approximation criteria element, `pset_curve_approx`.
    SetCurveApproximationCriteria {
        /// The criteria type.
        kind: CurveApproximation,
        /// Its value, above 0.
        value: f32,
    },
    /// Surface approximation criteria element, `pset_surf_approx`.
    SetSurfaceApproximationCriteria {
        /// The criteria type.
        kind: SurfaceApproximation,
        /// The value along u, above 0.
        u: f32,
        /// The value along v, above 0.
        v: f32,
    },
    /// Polyline shading method element, `pset_line_shad_meth`.
    SetPolylineShadingMethod {
        /// The method.
        method: PolylineShadingMethod,
    },
    /// Interior shading method element, `pset_int_shad_meth`.
    SetInteriorShadingMethod {
        /// The method.
        method: ShadingMethod,
    },
    /// Back interior shading method element, `pset_back_int_shad_meth`.
    SetBackInteriorShadingMethod {
        /// The method.
        method: ShadingMethod,
    },
    /// Reflectance properties element, `pset_refl_props`.
    SetReflectanceProperties {
        /// The properties.
        properties: ReflectanceProperties,
    },
    /// Back reflectance properties element, `pset_back_refl_props`.
    SetBackReflectanceProperties {
        /// The properties.
        properties: ReflectanceProperties,
    },
    /// Interior reflectance equation element, `pset_refl_eqn`.
    SetInteriorReflectanceEquation {
        /// The equation.
        equation: ReflectanceEquation,
    },
    /// Back interior reflectance equation element, `pset_back_refl_eqn`.
    SetBackInteriorReflectanceEquation {
        /// The equation.
        equation: ReflectanceEquation,
    },
    /// Back interior style element, `pset_back_int_style`.
    SetBackInteriorStyle {
        /// The interior style.
        style: InteriorStyle,
    },
    /// Back interior colour element, `pset_back_int_colr`.
    SetBackInteriorColour {
        /// The colour.
        colour: GeneralColour,
    },
    /// Light source state element, `pset_light_src_state`.
    SetLightSourceState {
        /// Light source indices switched on, each 1 or more.
        activate: Vec<i32>,
        /// Light source indices switched off, each 1 or more.
        deactivate: Vec<i32>,
    },
    /// Face culling mode element, `pset_face_cull_mode`.
    SetFaceCullingMode {
        /// The mode.
        mode: CullingMode,
    },
    /// Face distinguishing mode element, `pset_face_disting_mode`.
    SetFaceDistinguishingMode {
        /// The mode.
        mode: DistinguishingMode,
    },
    /// Depth cue index element, `pset_dcue_ind`.
    SetDepthCueIndex {
        /// Index into the workstation depth cue table, 0 or more.
        index: i32,
    },
    /// Set an entry of a workstation's light source table,
    /// `pset_light_src_rep` (a workstation function).
    SetLightSourceRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// Light source index, 1 or more.
        index: i32,
        /// The light source.
        light: LightSource,
    },
    /// Set an entry of a workstation's depth cue table, `pset_dcue_rep` (a
    /// workstation function).
    SetDepthCueRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// Depth cue index, 1 or more (entry 0 cannot be changed).
        index: i32,
        /// The entry.
        representation: DepthCueRepresentation,
    },
    /// `pinq_light_src_rep`: reply
    /// [`crate::Reply::LightSourceRepresentation`].
    InquireLightSourceRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// Light source index.
        index: i32,
    },
    /// `pinq_dcue_rep`: reply [`crate::Reply::DepthCueRepresentation`].
    InquireDepthCueRepresentation {
        /// Workstation identifier.
        workstation: i32,
        /// Depth cue index.
        index: i32,
    },
    /// Create a node_3D under `father`, placed by the constant initial
    /// transform `father_from_node`.
    NodeCreate {
        /// Node identifier chosen by the application (not 0, not in use).
        id: i32,
        /// The father node (0 for WORLD); not a terminal node.
        father: i32,
        /// The node's name: empty for none, otherwise unique.
        name: String,
        /// The node's type and datum.
        kind: NodeKindSpec,
        /// The constant initial transform, `father_from_node`.
        initial: Transform3,
    },
    /// Delete a node and its whole branch.
    NodeDelete {
        /// Node identifier (not WORLD).
        id: i32,
    },
    /// Rename a node (an empty name makes it anonymous).
    NodeRename {
        /// Node identifier (not WORLD).
        id: i32,
        /// The new name, unique unless empty.
        name: String,
    },
    /// Set the DOF of a JOINT node (refused outside its limits).
    NodeSetDof {
        /// A JOINT node.
        id: i32,
        /// The DOF: radians for a rotational joint.
        value: f64,
    },
    /// Set the DOFs of several JOINT nodes at once: all or none.
    NodeSetDofs {
        /// JOINT nodes.
        ids: Vec<i32>,
        /// One DOF per node.
        values: Vec<f64>,
    },
    /// Set the variable transform of a FREE or CAMERA node.
    NodeSetFree {
        /// A FREE or CAMERA node.
        id: i32,
        /// The variable transform after the initial one (rigid unless the
        /// node is a scalable FREE).
        transform: Transform3,
    },
    /// Give a JOINT node a transient DOF beside its current one.
    NodeTransientSet {
        /// A JOINT node.
        id: i32,
        /// The transient DOF, within the limits.
        value: f64,
    },
    /// Make a node's transient value current.
    NodeTransientValidate {
        /// A node holding a transient value.
        id: i32,
    },
    /// Drop a node's transient value.
    NodeTransientDiscard {
        /// A node holding a transient value.
        id: i32,
    },
    /// Make a node of a child hierarchy of WORLD its dock (root of motion).
    NodeDock {
        /// The new dock (not WORLD).
        id: i32,
    },
    /// Undock a docked node.
    NodeUndock {
        /// A dock.
        id: i32,
    },
    /// Move a branch under a new father, keeping its world situation.
    NodeTransfer {
        /// The branch's root (not WORLD).
        id: i32,
        /// The new father: not in the branch, not a terminal node.
        new_father: i32,
    },
    /// Reply [`crate::Reply::NodeTransform`] with `a_from_b`, the
    /// transform from node `b`'s frame to node `a`'s.
    NodeRelativeTransform {
        /// The destination frame's node.
        a: i32,
        /// The source frame's node.
        b: i32,
    },
    /// Reply [`crate::Reply::NodeTransform`] with the node's global
    /// transform, `world_from_node`.
    InquireNodeGlobalTransform {
        /// Node identifier.
        id: i32,
    },
    /// Move the JOINT DOFs of the chain ending at `end` so that `end`
    /// reaches `target`; reply [`crate::Reply::IkResult`]. The hierarchy
    /// keeps the last configuration, converged or not.
    NodeSolveIk {
        /// The chain's end node.
        end: i32,
        /// The wanted `world_from_end` (its rotation ignored if
        /// `position_only`).
        target: Transform3,
        /// Whether only the position is constrained.
        position_only: bool,
        /// The most iterations to take.
        max_iterations: u32,
    },
    /// Reply [`crate::Reply::Node`]: the node's name, father, children,
    /// type and DOF.
    InquireNode {
        /// Node identifier.
        id: i32,
    },
    /// Create a terminal node under `father` that shares the typed datum
    /// (FIGURE structure network, LIGHT index or terminal bytes) of the
    /// terminal node `shared`, placed on its own by `initial`.
    NodeShare {
        /// Node identifier chosen by the application (not 0, not in use).
        id: i32,
        /// The father node; not a terminal node.
        father: i32,
        /// The node's name: empty for none, otherwise unique.
        name: String,
        /// A terminal node whose datum the new node shares.
        shared: i32,
        /// The constant initial transform, `father_from_node`.
        initial: Transform3,
    },
    /// Give a FREE node a transient variable transform beside its current
    /// one.
    NodeTransientSetFree {
        /// A FREE node.
        id: i32,
        /// The transient variable transform (rigid unless the node may
        /// scale).
        transform: Transform3,
    },
    /// Set a CAMERA node's projection and lookat mode.
    NodeSetCamera {
        /// A CAMERA node.
        id: i32,
        /// Its parameters.
        camera: CameraSpec,
    },
    /// End a memorisation step: every JOINT and FREE node's value becomes
    /// its previous one (its two previous values are kept).
    NodeEndStep,
    /// Reply [`crate::Reply::NodeState`]: the node's transforms, transient
    /// value, dock, sharing, camera and memorised values.
    InquireNodeState {
        /// Node identifier.
        id: i32,
    },
    /// Reply [`crate::Reply::NodeDerivatives`]: a JOINT's first and second
    /// DOF derivatives by finite differences over its memorised values.
    InquireNodeDerivatives {
        /// A JOINT node.
        id: i32,
        /// The time one memorisation step stands for, positive.
        time_step: f64,
    },
    /// Set (or, with [`crate::KeyframeTrack::None`], remove) a node's
    /// keyframe track.
    NodeKeyframesSet {
        /// A JOINT (DOF track) or FREE (transform track) node.
        id: i32,
        /// The track.
        track: crate::KeyframeTrack,
    },
    /// Play the keyframe tracks from the current animation time at `rate`
    /// animation seconds per second (0 pauses), looping over the tracks'
    /// time range if `looped`. The server applies the poses as time passes
    /// and sends [`crate::Event::NodesChanged`].
    NodePlay {
        /// Animation seconds per wall-clock second, finite.
        rate: f64,
        /// Whether to loop over the tracks' time range.
        looped: bool,
    },
    /// Set the animation time and apply every track's pose at it now
    /// (playing goes on from there).
    NodeSeek {
        /// Animation time, seconds, finite.
        time: f64,
    },
    /// Reply [`crate::Reply::NodeAnimation`]: the animation time, rate and
    /// tracks' time range.
    InquireNodeAnimation,
    /// Start or stop receiving [`crate::Event::NodesChanged`] for nodes
    /// changed by other sessions and by playback.
    SubscribeNodeEvents {
        /// Whether to receive them.
        enabled: bool,
    },
    /// Post a node branch to a workstation: every FIGURE node in it
    /// displays its structure network in the node's frame, and every LIGHT
    /// node places its light source entry.
    PostNode {
        /// Workstation identifier.
        workstation: i32,
        /// The branch's root node.
        node: i32,
        /// Display priority in [0, 1], shared with posted structures.
        priority: f32,
    },
    /// Remove a node branch from a workstation.
    UnpostNode {
        /// Workstation identifier.
        workstation: i32,
        /// A posted branch root.
        node: i32,
    },
    /// Reply [`crate::Reply::PostedNodes`]: the workstation's posted node
    /// branches in priority order.
    InquirePostedNodes {
        /// Workstation identifier.
        workstation: i32,
    },
    /// Whether a workstation shows the transient state of posted figures
    /// beside their current state, and in which colour.
    SetNodeTransientDisplay {
        /// Workstation identifier.
        workstation: i32,
        /// Whether transient states are shown.
        show: bool,
        /// The colour every primitive of a transient state is drawn in.
        colour: [f32; 3],
    },
    /// Bind a workstation view to a CAMERA node (or unbind it): the view's
    /// orientation and mapping then follow the camera.
    SetViewCamera {
        /// Workstation identifier.
        workstation: i32,
        /// View index (not 0).
        view_index: i32,
        /// The CAMERA node, or none to unbind.
        camera: Option<i32>,
    },
    /// Start receiving the events of `topics` (see [`crate::Topic`]).
    /// Events tell what changed and by which session, never this
    /// session's own changes.
    Subscribe {
        /// What to follow.
        topics: Vec<crate::Topic>,
    },
    /// Stop receiving the events of `topics`.
    Unsubscribe {
        /// What to stop following.
        topics: Vec<crate::Topic>,
    },
    /// Reply [`crate::Reply::ServerState`]: the whole current state as the
    /// operations that rebuild it, for a late joiner.
    InquireServerState,
    /// Reply [`crate::Reply::Sessions`]: the open sessions.
    InquireSessions,
    /// Write a snapshot of the state to the state directory now and start
    /// a new journal; reply [`crate::Reply::SnapshotWritten`]. Refused with
    /// [`crate::ErrorCode::NO_STATE_DIR`] when the server keeps no state.
    AdminSnapshot,
}

impl Operation {
    /// The operation's name as it appears in scripts and error reports.
    pub fn name(&self) -> &'static str {
        match self {
            Self::OpenWorkstation { .. } => "open_workstation",
            Self::CloseWorkstation { .. } => "close_workstation",
            Self::OpenStructure { .. } => "open_structure",
            Self::CloseStructure => "close_structure",
            Self::Polyline3 { .. } => "polyline3",
            Self::Polymarker3 { .. } => "polymarker3",
            Self::FillArea3 { .. } => "fill_area3",
            Self::SetPolylineColourIndex { .. } => "set_polyline_colour_index",
            Self::SetLinewidthScaleFactor { .. } => "set_linewidth_scale_factor",
            Self::SetPolymarkerColourIndex { .. } => "set_polymarker_colour_index",
            Self::SetMarkerType { .. } => "set_marker_type",
            Self::SetMarkerSizeScaleFactor { .. } => "set_marker_size_scale_factor",
            Self::SetInteriorColourIndex { .. } => "set_interior_colour_index",
            Self::SetInteriorStyle { .. } => "set_interior_style",
            Self::SetColourRepresentation { .. } => "set_colour_representation",
            Self::SetLocalTransformation3 { .. } => "set_local_transformation3",
            Self::ExecuteStructure { .. } => "execute_structure",
            Self::PostStructure { .. } => "post_structure",
            Self::UnpostStructure { .. } => "unpost_structure",
            Self::UpdateWorkstation { .. } => "update_workstation",
            Self::RedrawAllStructures { .. } => "redraw_all_structures",
            Self::Sync => "sync",
            Self::InquireStructureStatus { .. } => "inquire_structure_status",
            Self::InquireElementPointer => "inquire_element_pointer",
            Self::InquirePostedStructures { .. } => "inquire_posted_structures",
            Self::FetchImage { .. } => "fetch_image",
            Self::SetEditMode { .. } => "set_edit_mode",
            Self::SetElementPointer { .. } => "set_element_pointer",
            Self::OffsetElementPointer { .. } => "offset_element_pointer",
            Self::SetElementPointerAtLabel { .. } => "set_element_pointer_at_label",
            Self::Label { .. } => "label",
            Self::DeleteElement => "delete_element",
            Self::DeleteElementRange { .. } => "delete_element_range",
            Self::DeleteElementsBetweenLabels { .. } => "delete_elements_between_labels",
            Self::CopyAllElementsFromStructure { .. } => "copy_all_elements_from_structure",
            Self::EmptyStructure { .. } => "empty_structure",
            Self::ApplicationData { .. } => "application_data",
            Self::DeleteStructure { .. } => "delete_structure",
            Self::DeleteStructureNetwork { .. } => "delete_structure_network",
            Self::DeleteAllStructures => "delete_all_structures",
            Self::ChangeStructureIdentifier { .. } => "change_structure_identifier",
            Self::ChangeStructureReferences { .. } => "change_structure_references",
            Self::ChangeStructureIdentifierAndReferences { .. } => {
                "change_structure_identifier_and_references"
            }
            Self::InquireStructureIdentifiers => "inquire_structure_identifiers",
            Self::InquireOpenStructure => "inquire_open_structure",
            Self::InquireEditMode => "inquire_edit_mode",
            Self::InquireCurrentElementTypeAndSize => "inquire_current_element_type_and_size",
            Self::InquireCurrentElementContent => "inquire_current_element_content",
            Self::InquireElementTypeAndSize { .. } => "inquire_element_type_and_size",
            Self::InquireElementContent { .. } => "inquire_element_content",
            Self::InquirePathsToAncestors { .. } => "inquire_paths_to_ancestors",
            Self::InquirePathsToDescendants { .. } => "inquire_paths_to_descendants",
            Self::ElementSearch { .. } => "element_search",
            Self::IncrementalSpatialSearch3 { .. } => "incremental_spatial_search3",
            Self::OpenArchiveFile { .. } => "open_archive_file",
            Self::CloseArchiveFile { .. } => "close_archive_file",
            Self::ArchiveStructures { .. } => "archive_structures",
            Self::ArchiveStructureNetworks { .. } => "archive_structure_networks",
            Self::ArchiveAllStructures { .. } => "archive_all_structures",
            Self::RetrieveStructures { .. } => "retrieve_structures",
            Self::RetrieveStructureNetworks { .. } => "retrieve_structure_networks",
            Self::RetrieveAllStructures { .. } => "retrieve_all_structures",
            Self::RetrievePathsToAncestors { .. } => "retrieve_paths_to_ancestors",
            Self::RetrievePathsToDescendants { .. } => "retrieve_paths_to_descendants",
            Self::RetrieveStructureIdentifiers { .. } => "retrieve_structure_identifiers",
            Self::DeleteStructuresFromArchive { .. } => "delete_structures_from_archive",
            Self::DeleteStructureNetworksFromArchive { .. } => {
                "delete_structure_networks_from_archive"
            }
            Self::DeleteAllStructuresFromArchive { .. } => "delete_all_structures_from_archive",
            Self::SetConflictResolution { .. } => "set_conflict_resolution",
            Self::InquireConflictResolution => "inquire_conflict_resolution",
            Self::SetLinetype { .. } => "set_linetype",
            Self::SetPolylineColour { .. } => "set_polyline_colour",
            Self::SetPolymarkerColour { .. } => "set_polymarker_colour",
            Self::SetTextFont { .. } => "set_text_font",
            Self::SetTextPrecision { .. } => "set_text_precision",
            Self::SetCharacterExpansionFactor { .. } => "set_character_expansion_factor",
            Self::SetCharacterSpacing { .. } => "set_character_spacing",
            Self::SetTextColourIndex { .. } => "set_text_colour_index",
            Self::SetTextColour { .. } => "set_text_colour",
            Self::SetCharacterHeight { .. } => "set_character_height",
            Self::SetCharacterUpVector { .. } => "set_character_up_vector",
            Self::SetTextPath { .. } => "set_text_path",
            Self::SetTextAlignment { .. } => "set_text_alignment",
            Self::SetInteriorStyleIndex { .. } => "set_interior_style_index",
            Self::SetInteriorColour { .. } => "set_interior_colour",
            Self::SetEdgeFlag { .. } => "set_edge_flag",
            Self::SetEdgetype { .. } => "set_edgetype",
            Self::SetEdgewidthScaleFactor { .. } => "set_edgewidth_scale_factor",
            Self::SetEdgeColourIndex { .. } => "set_edge_colour_index",
            Self::SetEdgeColour { .. } => "set_edge_colour",
            Self::SetIndividualAsf { .. } => "set_individual_asf",
            Self::SetPolylineIndex { .. } => "set_polyline_index",
            Self::SetPolymarkerIndex { .. } => "set_polymarker_index",
            Self::SetTextIndex { .. } => "set_text_index",
            Self::SetInteriorIndex { .. } => "set_interior_index",
            Self::SetEdgeIndex { .. } => "set_edge_index",
            Self::AddNamesToSet { .. } => "add_names_to_set",
            Self::RemoveNamesFromSet { .. } => "remove_names_from_set",
            Self::SetViewIndex { .. } => "set_view_index",
            Self::SetHlhsrIdentifier { .. } => "set_hlhsr_identifier",
            Self::SetPickIdentifier { .. } => "set_pick_identifier",
            Self::SetGlobalTransformation3 { .. } => "set_global_transformation3",
            Self::SetModellingClippingVolume3 { .. } => "set_modelling_clipping_volume3",
            Self::SetModellingClippingIndicator { .. } => "set_modelling_clipping_indicator",
            Self::RestoreModellingClippingVolume => "restore_modelling_clipping_volume",
            Self::UnpostAllStructures { .. } => "unpost_all_structures",
            Self::SetRepresentation { .. } => "set_representation",
            Self::SetViewRepresentation3 { .. } => "set_view_representation3",
            Self::SetViewTransformationInputPriority { .. } => {
                "set_view_transformation_input_priority"
            }
            Self::SetWorkstationWindow3 { .. } => "set_workstation_window3",
            Self::SetWorkstationViewport3 { .. } => "set_workstation_viewport3",
            Self::SetFilter { .. } => "set_filter",
            Self::SetDisplayUpdateState { .. } => "set_display_update_state",
            Self::InquireSetOfOpenWorkstations => "inquire_set_of_open_workstations",
            Self::InquireDisplayUpdateState { .. } => "inquire_display_update_state",
            Self::InquireWorkstationTransformation3 { .. } => "inquire_workstation_transformation3",
            Self::InquireViewRepresentation { .. } => "inquire_view_representation",
            Self::InquireRepresentation { .. } => "inquire_representation",
            Self::InquireDefinedIndices { .. } => "inquire_defined_indices",
            Self::InquireFilter { .. } => "inquire_filter",
            Self::InquireTraversalTrace { .. } => "inquire_traversal_trace",
            Self::FillAreaSet3 { .. } => "fill_area_set3",
            Self::CellArray3 { .. } => "cell_array3",
            Self::SetPatternSize { .. } => "set_pattern_size",
            Self::SetPatternReferencePointAndVectors { .. } => {
                "set_pattern_reference_point_and_vectors"
            }
            Self::InitializePick3 { .. } => "initialize_pick3",
            Self::SetPickMode { .. } => "set_pick_mode",
            Self::SetPickFilter { .. } => "set_pick_filter",
            Self::RequestPick3 { .. } => "request_pick3",
            Self::SamplePick3 { .. } => "sample_pick3",
            Self::PickInput { .. } => "pick_input",
            Self::InquirePickDeviceState { .. } => "inquire_pick_device_state",
            Self::Text3 { .. } => "text3",
            Self::Text { .. } => "text",
            Self::AnnotationTextRelative3 { .. } => "annotation_text_relative3",
            Self::SetAnnotationTextCharacterHeight { .. } => "set_annotation_text_character_height",
            Self::SetAnnotationTextCharacterUpVector { .. } => {
                "set_annotation_text_character_up_vector"
            }
            Self::SetAnnotationTextPath { .. } => "set_annotation_text_path",
            Self::SetAnnotationTextAlignment { .. } => "set_annotation_text_alignment",
            Self::SetAnnotationStyle { .. } => "set_annotation_style",
            Self::SetHlhsrMode { .. } => "set_hlhsr_mode",
            Self::PolylineSet3Data { .. } => "polyline_set3_data",
            Self::FillArea3Data { .. } => "fill_area3_data",
            Self::FillAreaSet3Data { .. } => "fill_area_set3_data",
            Self::SetOfFillAreaSet3Data { .. } => "set_of_fill_area_set3_data",
            Self::TriangleStrip3Data { .. } => "triangle_strip3_data",
            Self::QuadrilateralMesh3Data { .. } => "quadrilateral_mesh3_data",
            Self::NonUniformBSplineCurve { .. } => "non_uniform_b_spline_curve",
            Self::NonUniformBSplineSurface { .. } => "non_uniform_b_spline_surface",
            Self::SetCurveApproximationCriteria { .. } => "set_curve_approximation_criteria",
            Self::SetSurfaceApproximationCriteria { .. } => "set_surface_approximation_criteria",
            Self::SetPolylineShadingMethod { .. } => "set_polyline_shading_method",
            Self::SetInteriorShadingMethod { .. } => "set_interior_shading_method",
            Self::SetBackInteriorShadingMethod { .. } => "set_back_interior_shading_method",
            Self::SetReflectanceProperties { .. } => "set_reflectance_properties",
            Self::SetBackReflectanceProperties { .. } => "set_back_reflectance_properties",
            Self::SetInteriorReflectanceEquation { .. } => "set_interior_reflectance_equation",
            Self::SetBackInteriorReflectanceEquation { .. } => {
                "set_back_interior_reflectance_equation"
            }
            Self::SetBackInteriorStyle { .. } => "set_back_interior_style",
            Self::SetBackInteriorColour { .. } => "set_back_interior_colour",
            Self::SetLightSourceState { .. } => "set_light_source_state",
            Self::SetFaceCullingMode { .. } => "set_face_culling_mode",
            Self::SetFaceDistinguishingMode { .. } => "set_face_distinguishing_mode",
            Self::SetDepthCueIndex { .. } => "set_depth_cue_index",
            Self::SetLightSourceRepresentation { .. } => "set_light_source_representation",
            Self::SetDepthCueRepresentation { .. } => "set_depth_cue_representation",
            Self::InquireLightSourceRepresentation { .. } => "inquire_light_source_representation",
            Self::InquireDepthCueRepresentation { .. } => "inquire_depth_cue_representation",
            Self::NodeCreate { .. } => "node_create",
            Self::NodeDelete { .. } => "node_delete",
            Self::NodeRename { .. } => "node_rename",
            Self::NodeSetDof { .. } => "node_set_dof",
            Self::NodeSetDofs { .. } => "node_set_dofs",
            Self::NodeSetFree { .. } => "node_set_free",
            Self::NodeTransientSet { .. } => "node_transient_set",
            Self::NodeTransientValidate { .. } => "node_transient_validate",
            Self::NodeTransientDiscard { .. } => "node_transient_discard",
            Self::NodeDock { .. } => "node_dock",
            Self::NodeUndock { .. } => "node_undock",
            Self::NodeTransfer { .. } => "node_transfer",
            Self::NodeRelativeTransform { .. } => "node_relative_transform",
            Self::InquireNodeGlobalTransform { .. } => "inquire_node_global_transform",
            Self::NodeSolveIk { .. } => "node_solve_ik",
            Self::InquireNode { .. } => "inquire_node",
            Self::NodeShare { .. } => "node_share",
            Self::NodeTransientSetFree { .. } => "node_transient_set_free",
            Self::NodeSetCamera { .. } => "node_set_camera",
            Self::NodeEndStep => "node_end_step",
            Self::InquireNodeState { .. } => "inquire_node_state",
            Self::InquireNodeDerivatives { .. } => "inquire_node_derivatives",
            Self::NodeKeyframesSet { .. } => "node_keyframes_set",
            Self::NodePlay { .. } => "node_play",
            Self::NodeSeek { .. } => "node_seek",
            Self::InquireNodeAnimation => "inquire_node_animation",
            Self::SubscribeNodeEvents { .. } => "subscribe_node_events",
            Self::PostNode { .. } => "post_node",
            Self::UnpostNode { .. } => "unpost_node",
            Self::InquirePostedNodes { .. } => "inquire_posted_nodes",
            Self::SetNodeTransientDisplay { .. } => "set_node_transient_display",
            Self::SetViewCamera { .. } => "set_view_camera",
            Self::Subscribe { .. } => "subscribe",
            Self::Unsubscribe { .. } => "unsubscribe",
            Self::InquireServerState => "inquire_server_state",
            Self::InquireSessions => "inquire_sessions",
            Self::AdminSnapshot => "admin_snapshot",
        }
    }

    /// Whether the server always answers this operation with a reply
    /// (inquiries, `sync`, image fetches). Other operations are answered
    /// only when they fail.
    pub fn expects_reply(&self) -> bool {
        matches!(
            self,
            Self::Sync
                | Self::InquireStructureStatus { .. }
                | Self::InquireElementPointer
                | Self::InquirePostedStructures { .. }
                | Self::FetchImage { .. }
                | Self::InquireStructureIdentifiers
                | Self::InquireOpenStructure
                | Self::InquireEditMode
                | Self::InquireCurrentElementTypeAndSize
                | Self::InquireCurrentElementContent
                | Self::InquireElementTypeAndSize { .. }
                | Self::InquireElementContent { .. }
                | Self::InquirePathsToAncestors { .. }
                | Self::InquirePathsToDescendants { .. }
                | Self::ElementSearch { .. }
                | Self::IncrementalSpatialSearch3 { .. }
                | Self::RetrievePathsToAncestors { .. }
                | Self::RetrievePathsToDescendants { .. }
                | Self::RetrieveStructureIdentifiers { .. }
                | Self::InquireConflictResolution
                | Self::InquireSetOfOpenWorkstations
                | Self::InquireDisplayUpdateState { .. }
                | Self::InquireWorkstationTransformation3 { .. }
                | Self::InquireViewRepresentation { .. }
                | Self::InquireRepresentation { .. }
                | Self::InquireDefinedIndices { .. }
                | Self::InquireFilter { .. }
                | Self::InquireTraversalTrace { .. }
                | Self::RequestPick3 { .. }
                | Self::SamplePick3 { .. }
                | Self::InquirePickDeviceState { .. }
                | Self::InquireLightSourceRepresentation { .. }
                | Self::InquireDepthCueRepresentation { .. }
                | Self::NodeRelativeTransform { .. }
                | Self::InquireNodeGlobalTransform { .. }
                | Self::NodeSolveIk { .. }
                | Self::InquireNode { .. }
                | Self::InquireNodeState { .. }
                | Self::InquireNodeDerivatives { .. }
                | Self::InquireNodeAnimation
                | Self::InquirePostedNodes { .. }
                | Self::InquireServerState
                | Self::InquireSessions
                | Self::AdminSnapshot
        )
    }

    /// The kind of structure element this operation creates, if it is one:
    /// such operations are inserted at the element pointer of the open
    /// structure.
    pub fn element_kind(&self) -> Option<ElementKind> {
        let kind = match self {
            Self::Polyline3 { .. } => ElementKind::Polyline3,
            Self::Polymarker3 { .. } => ElementKind::Polymarker3,
            Self::FillArea3 { .. } => ElementKind::FillArea3,
            Self::SetPolylineColourIndex { .. } => ElementKind::SetPolylineColourIndex,
            Self::SetLinewidthScaleFactor { .. } => ElementKind::SetLinewidthScaleFactor,
            Self::SetPolymarkerColourIndex { .. } => ElementKind::SetPolymarkerColourIndex,
            Self::SetMarkerType { .. } => ElementKind::SetMarkerType,
            Self::SetMarkerSizeScaleFactor { .. } => ElementKind::SetMarkerSizeScaleFactor,
            Self::SetInteriorColourIndex { .. } => ElementKind::SetInteriorColourIndex,
            Self::SetInteriorStyle { .. } => ElementKind::SetInteriorStyle,
            Self::SetLocalTransformation3 { .. } => ElementKind::SetLocalTransformation3,
            Self::ExecuteStructure { .. } => ElementKind::ExecuteStructure,
            Self::Label { .. } => ElementKind::Label,
            Self::ApplicationData { .. } => ElementKind::ApplicationData,
            Self::SetLinetype { .. } => ElementKind::SetLinetype,
            Self::SetPolylineColour { .. } => ElementKind::SetPolylineColour,
            Self::SetPolymarkerColour { .. } => ElementKind::SetPolymarkerColour,
            Self::SetTextFont { .. } => ElementKind::SetTextFont,
            Self::SetTextPrecision { .. } => ElementKind::SetTextPrecision,
            Self::SetCharacterExpansionFactor { .. } => ElementKind::SetCharacterExpansionFactor,
            Self::SetCharacterSpacing { .. } => ElementKind::SetCharacterSpacing,
            Self::SetTextColourIndex { .. } => ElementKind::SetTextColourIndex,
            Self::SetTextColour { .. } => ElementKind::SetTextColour,
            Self::SetCharacterHeight { .. } => ElementKind::SetCharacterHeight,
            Self::SetCharacterUpVector { .. } => ElementKind::SetCharacterUpVector,
            Self::SetTextPath { .. } => ElementKind::SetTextPath,
            Self::SetTextAlignment { .. } => ElementKind::SetTextAlignment,
            Self::SetInteriorStyleIndex { .. } => ElementKind::SetInteriorStyleIndex,
            Self::SetInteriorColour { .. } => ElementKind::SetInteriorColour,
            Self::SetEdgeFlag { .. } => ElementKind::SetEdgeFlag,
            Self::SetEdgetype { .. } => ElementKind::SetEdgetype,
            Self::SetEdgewidthScaleFactor { .. } => ElementKind::SetEdgewidthScaleFactor,
            Self::SetEdgeColourIndex { .. } => ElementKind::SetEdgeColourIndex,
            Self::SetEdgeColour { .. } => ElementKind::SetEdgeColour,
            Self::SetIndividualAsf { .. } => ElementKind::SetIndividualAsf,
            Self::SetPolylineIndex { .. } => ElementKind::SetPolylineIndex,
            Self::SetPolymarkerIndex { .. } => ElementKind::SetPolymarkerIndex,
            Self::SetTextIndex { .. } => ElementKind::SetTextIndex,
            Self::SetInteriorIndex { .. } => ElementKind::SetInteriorIndex,
            Self::SetEdgeIndex { .. } => ElementKind::SetEdgeIndex,
            Self::AddNamesToSet { .. } => ElementKind::AddNamesToSet,
            Self::RemoveNamesFromSet { .. } => ElementKind::RemoveNamesFromSet,
            Self::SetViewIndex { .. } => ElementKind::SetViewIndex,
            Self::SetHlhsrIdentifier { .. } => ElementKind::SetHlhsrIdentifier,
            Self::SetPickIdentifier { .. } => ElementKind::SetPickIdentifier,
            Self::SetGlobalTransformation3 { .. } => ElementKind::SetGlobalTransformation3,
            Self::SetModellingClippingVolume3 { .. } => ElementKind::SetModellingClippingVolume3,
            Self::SetModellingClippingIndicator { .. } => {
                ElementKind::SetModellingClippingIndicator
            }
            Self::RestoreModellingClippingVolume => ElementKind::RestoreModellingClippingVolume,
            Self::FillAreaSet3 { .. } => ElementKind::FillAreaSet3,
            Self::CellArray3 { .. } => ElementKind::CellArray3,
            Self::SetPatternSize { .. } => ElementKind::SetPatternSize,
            Self::SetPatternReferencePointAndVectors { .. } => {
                ElementKind::SetPatternReferencePointAndVectors
            }
            Self::Text3 { .. } => ElementKind::Text3,
            Self::Text { .. } => ElementKind::Text,
            Self::AnnotationTextRelative3 { .. } => ElementKind::AnnotationTextRelative3,
            Self::SetAnnotationTextCharacterHeight { .. } => {
                ElementKind::SetAnnotationTextCharacterHeight
            }
            Self::SetAnnotationTextCharacterUpVector { .. } => {
                ElementKind::SetAnnotationTextCharacterUpVector
            }
            Self::SetAnnotationTextPath { .. } => ElementKind::SetAnnotationTextPath,
            Self::SetAnnotationTextAlignment { .. } => ElementKind::SetAnnotationTextAlignment,
            Self::SetAnnotationStyle { .. } => ElementKind::SetAnnotationStyle,
            Self::PolylineSet3Data { .. } => ElementKind::PolylineSet3Data,
            Self::FillArea3Data { .. } => ElementKind::FillArea3Data,
            Self::FillAreaSet3Data { .. } => ElementKind::FillAreaSet3Data,
            Self::SetOfFillAreaSet3Data { .. } => ElementKind::SetOfFillAreaSet3Data,
            Self::TriangleStrip3Data { .. } => ElementKind::TriangleStrip3Data,
            Self::QuadrilateralMesh3Data { .. } => ElementKind::QuadrilateralMesh3Data,
            Self::NonUniformBSplineCurve { .. } => ElementKind::NonUniformBSplineCurve,
            Self::NonUniformBSplineSurface { .. } => ElementKind::NonUniformBSplineSurface,
            Self::SetCurveApproximationCriteria { .. } => {
                ElementKind::SetCurveApproximationCriteria
            }
            Self::SetSurfaceApproximationCriteria { .. } => {
                ElementKind::SetSurfaceApproximationCriteria
            }
            Self::SetPolylineShadingMethod { .. } => ElementKind::SetPolylineShadingMethod,
            Self::SetInteriorShadingMethod { .. } => ElementKind::SetInteriorShadingMethod,
            Self::SetBackInteriorShadingMethod { .. } => ElementKind::SetBackInteriorShadingMethod,
            Self::SetReflectanceProperties { .. } => ElementKind::SetReflectanceProperties,
            Self::SetBackReflectanceProperties { .. } => ElementKind::SetBackReflectanceProperties,
            Self::SetInteriorReflectanceEquation { .. } => {
                ElementKind::SetInteriorReflectanceEquation
            }
            Self::SetBackInteriorReflectanceEquation { .. } => {
                ElementKind::SetBackInteriorReflectanceEquation
            }
            Self::SetBackInteriorStyle { .. } => ElementKind::SetBackInteriorStyle,
            Self::SetBackInteriorColour { .. } => ElementKind::SetBackInteriorColour,
            Self::SetLightSourceState { .. } => ElementKind::SetLightSourceState,
            Self::SetFaceCullingMode { .. } => ElementKind::SetFaceCullingMode,
            Self::SetFaceDistinguishingMode { .. } => ElementKind::SetFaceDistinguishingMode,
            Self::SetDepthCueIndex { .. } => ElementKind::SetDepthCueIndex,
            _ => return None,
        };
        Some(kind)
    }
}

/// The kind of a workstation, chosen when it is opened.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WorkstationType {
    /// Renders into an image of `width` x `height` pixels that clients fetch
    /// with [`Operation::FetchImage`].
    Offscreen {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// A window on the server's display, its inside `width` x `height`
    /// pixels at first, redrawn whenever the picture changes. The user may
    /// resize it ([`crate::Event::WorkstationResized`]) or close it
    /// ([`crate::Event::WorkstationClosed`]); [`Operation::FetchImage`]
    /// still returns the picture at the window's size.
    Window {
        /// Width of the inside of the window, in pixels.
        width: u32,
        /// Height of the inside of the window, in pixels.
        height: u32,
        /// The window's title.
        title: String,
    },
}

/// PHIGS interior styles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InteriorStyle {
    /// Only the boundary is drawn, in the interior colour (the default).
    #[default]
    Hollow,
    /// Filled with the interior colour.
    Solid,
    /// Filled with a pattern.
    Pattern,
    /// Filled with a hatch.
    Hatch,
    /// Nothing is drawn.
    Empty,
}

/// How a new local transformation `M` combines with the current one `L`.
///
/// As in ISO 9592 and its implementations (Open PHIGS, PEXlib, DEC PHIGS),
/// with column vectors and composite = global x local: preconcatenation
/// puts `M` first in the order points are transformed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CompositionType {
    /// `L' = L M`: the new matrix applies to points before the current one.
    Preconcatenate,
    /// `L' = M L`: the new matrix applies to points after the current one.
    Postconcatenate,
    /// `L' = M`.
    Replace,
}

/// The regeneration flag of `update_workstation`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegenerationFlag {
    /// Regenerate the picture now if it is out of date (the default).
    #[default]
    Perform,
    /// Leave the picture as it is.
    Postpone,
}

/// The control flag of `redraw_all_structures`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlFlag {
    /// Clear the display surface only when it is not empty.
    Conditionally,
    /// Always clear the display surface (the default).
    #[default]
    Always,
}

/// The pixel encoding of a fetched image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImageFormat {
    /// A PNG file, 8-bit RGBA.
    #[default]
    Png,
    /// Raw 8-bit RGBA, rows top to bottom, no padding.
    Rgba8,
}
