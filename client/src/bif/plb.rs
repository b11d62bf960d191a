//! Running BIF verb files as the GPC Picture Level Benchmark does, through
//! a [`Client`]: `phigs plb`.
//!
//! [`run_verb_file`] reads a verb file and its geometry files, opens an
//! offscreen workstation (the size from `CONFIGURATION WINDOW_SIZE`, 900 x
//! 720 by default, or [`PlbOptions::size`]), then takes the file's items in
//! order (BIF-NOTES.md sections 2 and 4):
//!
//! - verb entities change the workstation's tables (views, lights, depth
//!   cue, colours, background: [`Workstation`]) or the structures known
//!   (`READ_GEOMETRY_FILE`; `CLEAR_GEOMETRY`, which deletes the structures
//!   this run sent and no other, the server's store being shared by its
//!   clients); `SLEEP`, `PAUSE` and
//!   `SPECIFY_REPORT_FILE` are skipped (the report is [`PlbReport`]);
//! - matrix entities change the matrix table at once; attribute entities,
//!   `APPLY_TO_*` and the modelling transformations set the *base state*
//!   every test starts from (one slot per attribute, last write wins,
//!   matrices captured when set; indexed colours before direct ones, so a
//!   direct colour once set wins, as in the reference); top-level
//!   `EXECUTE_`/`CALL_STRUCTURE` run the structure's matrix entities;
//!   top-level primitives are never displayed, so they are not sent;
//! - a test loop `BEGIN_TEST n ; ... END_TEST ;` sends every structure its
//!   body can reach that the server does not have yet (the *post*), then
//!   runs frames 1 to n (or [`PlbOptions::frames_limit`]). A frame runs the
//!   prefix's `DEFINE_LIGHT`/`DEFINE_VIEW_SPECIFICATION`, then walks the
//!   body in traversal order from the base state: matrix entities change
//!   the table where they are walked, `EXECUTE_STRUCTURE` walks the
//!   structure, `CALL_STRUCTURE` walks it in the caller's place, an
//!   `INVOKE_AT_FRAME` entry acts on its frames only (a first frame below 1
//!   is 1), and each `APPLY_TO_*` takes the table entry's value at that
//!   point. The body becomes the test structure (posted on the
//!   workstation); `APPLY_TO_*` elements of the geometry structures whose
//!   value changed are replaced in place. Then the workstation is updated
//!   and its picture fetched (RGBA8): a frame is done when its picture has
//!   arrived.
//!
//! Timing is the reference's (section 4.3): the stopwatch starts before
//! frame 1 and stops after the last frame's picture plus one synchronising
//! round trip, whose duration is the transport delay.
//!
//! When it returns, the workstation is still open and shows the last frame
//! of the last test.
//!
//! An entity the translation does not support (`PIXEL_MAP3`) is not drawn
//! and is named in [`PlbReport::notes`] with its position, as the
//! reference's report lists unsupported features among its exceptions; an
//! entity whose arguments are wrong stops the run with its position.
//!
//! Where this differs from the reference: a structure executed several
//! times in one frame keeps the `APPLY_TO_*` values of its last traversal
//! (PHIGS structures hold one value; the reference has the same limit), and
//! colours given by index in vertex or facet data are resolved when the
//! structure is sent.

use std::collections::{HashMap, HashSet};
use std::mem::Discriminant;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use phigs_protocol::{EditMode, Image, ImageFormat, Operation, RegenerationFlag, WorkstationType};
use serde::Serialize;

use super::ast::{self, Entity, InvokeStyle, LastFrame, Statement, TestLoop, VerbItem};
use super::translate::{
    compose, multiply, to_matrix4, Compiled, Rows, TranslateError, Translator, IDENTITY,
};
use super::workstation::Workstation;
use super::{load_verb_file, BifError, LoadedVerbFile};
use crate::{Client, ClientError};

/// The default picture size, the reference's window.
pub const DEFAULT_SIZE: (u32, u32) = (900, 720);
/// The structure identifier of the test loop's structure.
pub const TEST_STRUCTURE: i32 = i32::MAX;
/// How deep `EXECUTE_`/`CALL_STRUCTURE` may nest while walking.
pub const MAX_WALK_DEPTH: usize = 64;

/// How to run a verb file.
#[derive(Debug, Clone)]
pub struct PlbOptions {
    /// The workstation opened (and left open) for the pictures.
    pub workstation: i32,
    /// The picture size, instead of the file's `CONFIGURATION WINDOW_SIZE`.
    pub size: Option<(u32, u32)>,
    /// At most this many frames per test.
    pub frames_limit: Option<u64>,
    /// Stop after this test loop (numbered from 1 over the run), leaving
    /// its last frame shown and the rest of the file unread.
    pub last_test: Option<usize>,
}

impl Default for PlbOptions {
    fn default() -> Self {
        Self {
            workstation: 1,
            size: None,
            frames_limit: None,
            last_test: None,
        }
    }
}

/// What [`run_verb_file`] tells its caller as it goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Test loop `number` (from 1) starts `frames` frames.
    TestStarted {
        /// The test loop's number over the whole run.
        number: usize,
        /// The frames it will run.
        frames: u64,
    },
    /// Frame `frame` (from 1) of test `number` is done.
    Frame {
        /// The test loop's number.
        number: usize,
        /// The frame just shown.
        frame: u64,
        /// The frames the test runs.
        frames: u64,
    },
}

/// One test loop's figures, as the reference's report gives them.
#[derive(Debug, Clone, Serialize)]
pub struct TestReport {
    /// The test loop's number over the whole run, from 1.
    pub number: usize,
    /// The verb file and line of its `BEGIN_TEST`.
    pub source: String,
    /// The frames its `BEGIN_TEST` asks for.
    pub frames_asked: u64,
    /// The frames run.
    pub frames: u64,
    /// Stopwatch time from before frame 1 to the end of the synchronising
    /// round trip after the last frame, in seconds.
    pub elapsed_s: f64,
    /// The synchronising round trip, in seconds.
    pub transport_delay_s: f64,
    /// `frames / elapsed`.
    pub frames_per_second: f64,
    /// `elapsed / frames`, in seconds.
    pub time_per_frame_s: f64,
    /// Time to send the structures the test reaches that the server did
    /// not have, before frame 1, in seconds.
    pub post_s: f64,
    /// Elements sent during the frames (the test structure and patched
    /// `APPLY_TO_*` elements).
    pub elements_sent: u64,
    /// The last frame's picture (RGBA8).
    #[serde(skip)]
    pub last_frame: Option<Image>,
}

/// What a run measured.
#[derive(Debug, Clone, Serialize)]
pub struct PlbReport {
    /// The verb file.
    pub file: PathBuf,
    /// The picture size.
    pub width: u32,
    /// The picture height.
    pub height: u32,
    /// Time to read and parse the verb file and its geometry files, in
    /// seconds.
    pub parse_s: f64,
    /// The test loops in order.
    pub tests: Vec<TestReport>,
    /// What the reader warned about, and what the run skipped.
    pub notes: Vec<String>,
}

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum PlbError {
    /// The verb file or a geometry file could not be read.
    #[error(transparent)]
    Read(#[from] BifError),
    /// An entity could not be translated.
    #[error(transparent)]
    Translate(#[from] TranslateError),
    /// An entity's arguments cannot be run.
    #[error("{}:{line}:{column}: {entity}: {reason}", file.display())]
    Entity {
        /// The entity's keyword.
        entity: &'static str,
        /// What is wrong.
        reason: String,
        /// Its file.
        file: PathBuf,
        /// Its line.
        line: u32,
        /// Its column.
        column: u32,
    },
    /// The server refused something or the connection failed.
    #[error("server: {0}")]
    Client(#[from] ClientError),
}

fn entity_error(file: &Path, statement: &Statement, reason: impl Into<String>) -> PlbError {
    PlbError::Entity {
        entity: statement.entity.keyword(),
        reason: reason.into(),
        file: file.to_path_buf(),
        line: statement.at.line,
        column: statement.at.column,
    }
}

/// Reads `path` with its geometry files and runs it on `client` (see the
/// module docs), calling `progress` as tests start and frames finish.
pub async fn run_verb_file(
    client: &mut Client,
    path: &Path,
    options: &PlbOptions,
    progress: &mut (dyn FnMut(Progress) + Send),
) -> Result<PlbReport, PlbError> {
    let started = Instant::now();
    let loaded = load_verb_file(path)?;
    let parse_s = started.elapsed().as_secs_f64();
    let mut notes: Vec<String> = loaded
        .warnings
        .iter()
        .chain(loaded.geometry.iter().flat_map(|g| g.warnings.iter()))
        .map(ToString::to_string)
        .collect();

    let (width, height) = options.size.unwrap_or(DEFAULT_SIZE);
    let mut workstation = Workstation::new(options.workstation, width, height);
    if let Some(VerbItem::Statement(first)) = loaded.verb.items.first() {
        if let Entity::Configuration(configuration) = &first.entity {
            workstation
                .configure(configuration)
                .map_err(|reason| entity_error(&loaded.path, first, reason))?;
            if let Some(size) = options.size {
                workstation = Workstation::new(options.workstation, size.0, size.1);
                notes.push(format!(
                    "--size {}x{} overrides the file's configuration",
                    size.0, size.1
                ));
            }
        }
    }
    let (width, height) = workstation.size();
    client
        .send(Operation::OpenWorkstation {
            id: options.workstation,
            kind: WorkstationType::Offscreen { width, height },
        })
        .await?;
    for op in workstation.setup_operations() {
        client.send(op).await?;
    }
    client.sync().await?;

    let mut translator = Translator::new();
    translator.skip_unsupported();
    let mut runner = Runner {
        client,
        loaded: &loaded,
        options,
        translator,
        workstation,
        base: BaseState::default(),
        sent: HashMap::new(),
        test_elements: None,
        prefix_sent: Vec::new(),
        tests: Vec::new(),
        notes,
        elements_sent: 0,
    };
    for item in &loaded.verb.items {
        match item {
            VerbItem::Statement(statement) => runner.verb_statement(statement).await?,
            VerbItem::Test(test) => {
                runner.test(test, progress).await?;
                runner.note_skipped();
                if options.last_test == Some(runner.tests.len()) {
                    break;
                }
            }
        }
    }
    runner.note_skipped();
    Ok(PlbReport {
        file: path.to_path_buf(),
        width,
        height,
        parse_s,
        tests: runner.tests,
        notes: runner.notes,
    })
}

/// A structure as the server has it.
struct Sent {
    compiled: Compiled,
    /// The current values of its `APPLY_TO_*` elements, in the order of
    /// `compiled.apply_positions`.
    values: Vec<Operation>,
}

/// The base state: the attributes and transformations set at verb level.
#[derive(Default)]
struct BaseState {
    /// One slot per attribute entity kind, in the order first set.
    slots: Vec<Slot>,
    global: Option<Rows>,
    local: Option<Rows>,
}

/// One attribute of the base state: the elements its last setting made.
struct Slot {
    kind: Discriminant<Entity>,
    /// A colour by index, replayed before the direct colours.
    indexed: bool,
    operations: Vec<Operation>,
}

impl BaseState {
    fn set(&mut self, entity: &Entity, operations: Vec<Operation>) {
        let kind = std::mem::discriminant(entity);
        let indexed = matches!(
            entity,
            Entity::LineColourIndex(_)
                | Entity::MarkerColourIndex(_)
                | Entity::InteriorColourIndex(_)
                | Entity::BackfaceInteriorColourIndex(_)
                | Entity::EdgeColourIndex(_)
                | Entity::TextColourIndex(_)
        );
        match self.slots.iter_mut().find(|slot| slot.kind == kind) {
            Some(slot) => slot.operations = operations,
            None => self.slots.push(Slot {
                kind,
                indexed,
                operations,
            }),
        }
    }

    /// The elements a test structure starts with.
    fn operations(&self) -> Vec<Operation> {
        let mut out = Vec::new();
        if let Some(global) = &self.global {
            out.push(Operation::SetGlobalTransformation3 {
                matrix: to_matrix4(global),
            });
        }
        if let Some(local) = &self.local {
            out.push(Operation::SetLocalTransformation3 {
                matrix: to_matrix4(local),
                composition: phigs_protocol::CompositionType::Replace,
            });
        }
        for indexed_pass in [true, false] {
            for slot in self
                .slots
                .iter()
                .filter(|slot| slot.indexed == indexed_pass)
            {
                out.extend(slot.operations.iter().cloned());
            }
        }
        out
    }

    fn modelling(&self) -> Modelling {
        Modelling {
            global: self.global.unwrap_or(IDENTITY),
            local: self.local.unwrap_or(IDENTITY),
        }
    }
}

/// The modelling transformations while walking, for `GET_MATRIX3`.
#[derive(Clone, Copy)]
struct Modelling {
    global: Rows,
    local: Rows,
}

/// Where a walk puts what it meets.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Target {
    /// Into the test structure: every entity is translated.
    Test,
    /// Into a geometry structure the server has: only `APPLY_TO_*` values.
    Structure(i64),
    /// Nowhere: a top-level `EXECUTE_`/`CALL_STRUCTURE`, for its matrices.
    Discard,
}

/// One frame's walk.
struct Walk {
    frame: u64,
    last_frame: u64,
    test_elements: Vec<Operation>,
    values: HashMap<i64, Vec<Operation>>,
    modelling: Modelling,
}

struct Runner<'a> {
    client: &'a mut Client,
    loaded: &'a LoadedVerbFile,
    options: &'a PlbOptions,
    translator: Translator,
    workstation: Workstation,
    base: BaseState,
    sent: HashMap<i64, Sent>,
    /// The test structure's elements on the server; `None` when it does
    /// not exist there.
    test_elements: Option<Vec<Operation>>,
    prefix_sent: Vec<Operation>,
    tests: Vec<TestReport>,
    notes: Vec<String>,
    elements_sent: u64,
}

impl Runner<'_> {
    /// Notes each unsupported entity the translation skipped, once.
    fn note_skipped(&mut self) {
        for skipped in self.translator.take_skipped() {
            let note = format!("{skipped}: not drawn");
            if !self.notes.contains(&note) {
                self.notes.push(note);
            }
        }
    }

    async fn send(&mut self, op: Operation) -> Result<(), PlbError> {
        self.client.send(op).await?;
        Ok(())
    }

    async fn send_all(&mut self, ops: Vec<Operation>) -> Result<(), PlbError> {
        for op in ops {
            self.client.send(op).await?;
        }
        Ok(())
    }

    async fn verb_statement(&mut self, statement: &Statement) -> Result<(), PlbError> {
        let file = self.loaded.path.clone();
        let entity = &statement.entity;
        match entity {
            Entity::Configuration(_) => Ok(()),
            Entity::ReadGeometryFile(names) => {
                for name in names {
                    let geometry = self.loaded.geometry_file(name).ok_or_else(|| {
                        entity_error(&file, statement, format!("{name} was not loaded"))
                    })?;
                    self.translator.define(&geometry.path, &geometry.file);
                    for structure in &geometry.file.structures {
                        self.sent.remove(&structure.id);
                    }
                }
                Ok(())
            }
            Entity::ClearGeometry => {
                self.translator.clear_structures();
                let mut sent: Vec<i32> = self
                    .sent
                    .drain()
                    .map(|(_, sent)| sent.compiled.structure)
                    .collect();
                if self.test_elements.take().is_some() {
                    sent.push(TEST_STRUCTURE);
                }
                sent.sort_unstable();
                for id in sent {
                    self.send(Operation::DeleteStructure { id }).await?;
                }
                Ok(())
            }
            Entity::SpecifyReportFile(name) => {
                self.notes.push(format!(
                    "{}:{}: SPECIFY_REPORT_FILE \"{name}\" skipped: the report is phigs plb's",
                    file.display(),
                    statement.at.line
                ));
                Ok(())
            }
            Entity::Pause | Entity::Sleep(_) => Ok(()),
            _ => {
                if let Some(ops) = self.workstation_entity(&file, statement)? {
                    return self.send_all(ops).await;
                }
                self.base_statement(&file, statement).await
            }
        }
    }

    fn workstation_entity(
        &mut self,
        file: &Path,
        statement: &Statement,
    ) -> Result<Option<Vec<Operation>>, PlbError> {
        self.workstation
            .entity(
                &statement.entity,
                &self.translator.matrices,
                &mut self.translator.colours,
            )
            .map_err(|reason| entity_error(file, statement, reason))
    }

    /// A geometry entity at verb level.
    async fn base_statement(&mut self, file: &Path, statement: &Statement) -> Result<(), PlbError> {
        let entity = &statement.entity;
        match entity {
            Entity::ExecuteStructure(id) | Entity::CallStructure(id) => {
                let mut walk = self.new_walk(1, 1);
                let inline = matches!(entity, Entity::CallStructure(_));
                self.walk_structure(&mut walk, file, statement, *id, Target::Discard, 0, inline)
                    .await
            }
            Entity::ApplyToGlobal3(m) => {
                self.base.global = Some(self.matrix(file, statement, *m)?);
                Ok(())
            }
            Entity::GlobalTransformation3(matrix) => {
                self.base.global = Some(*matrix);
                Ok(())
            }
            Entity::ApplyToLocal3 {
                matrix,
                composition,
            } => {
                let x = self.matrix(file, statement, *matrix)?;
                let local = self.base.local.unwrap_or(IDENTITY);
                self.base.local = Some(compose(&local, &x, *composition));
                Ok(())
            }
            Entity::LocalTransformation3 {
                matrix,
                composition,
            } => {
                let local = self.base.local.unwrap_or(IDENTITY);
                self.base.local = Some(compose(&local, matrix, *composition));
                Ok(())
            }
            _ if is_primitive(entity) => Ok(()),
            _ => {
                let mut walk = self.new_walk(1, 1);
                walk.modelling = self.base.modelling();
                let mut ops = Vec::new();
                if self.matrix_statement(file, statement, &mut walk)? {
                    return Ok(());
                }
                self.translator.entity(file, statement, &mut ops)?;
                self.base.set(entity, ops);
                Ok(())
            }
        }
    }

    fn matrix(&self, file: &Path, statement: &Statement, id: i64) -> Result<Rows, PlbError> {
        self.translator
            .matrices
            .get(id)
            .copied()
            .ok_or_else(|| entity_error(file, statement, format!("matrix {id} is not in 0 to 255")))
    }

    fn new_walk(&self, frame: u64, last_frame: u64) -> Walk {
        Walk {
            frame,
            last_frame,
            test_elements: Vec::new(),
            values: HashMap::new(),
            modelling: self.base.modelling(),
        }
    }

    /// Runs `statement` if it only changes the matrix table (or reads the
    /// traversal state into it); `false` when it is another kind.
    fn matrix_statement(
        &mut self,
        file: &Path,
        statement: &Statement,
        walk: &mut Walk,
    ) -> Result<bool, PlbError> {
        let set = |runner: &mut Self, id: i64, value: Rows| {
            let entry = runner.translator.matrices.get_mut(id).ok_or_else(|| {
                entity_error(file, statement, format!("matrix {id} is not in 0 to 255"))
            })?;
            *entry = value;
            Ok::<(), PlbError>(())
        };
        match &statement.entity {
            Entity::Identity3(_)
            | Entity::Translate3(_)
            | Entity::Scale3(_)
            | Entity::Rotate3(_)
            | Entity::RotateXyz3(_)
            | Entity::Matrix3(_)
            | Entity::ConcatMatrix3(_)
            | Entity::InvertMatrix3(_)
            | Entity::PushMatrix3
            | Entity::PopMatrix3 => {
                let mut none = Vec::new();
                self.translator.entity(file, statement, &mut none)?;
            }
            Entity::ViewOrientation3(view) => {
                let value = self
                    .workstation
                    .view_orientation(view)
                    .map_err(|reason| entity_error(file, statement, reason))?;
                set(self, view.matrix, value)?;
            }
            Entity::ViewMapping3(view) => {
                let value = self
                    .workstation
                    .view_mapping(view)
                    .map_err(|reason| entity_error(file, statement, reason))?;
                set(self, view.matrix, value)?;
            }
            Entity::GetMatrix3(get) => {
                let Modelling { global, local } = walk.modelling;
                let value = match get.operand {
                    ast::TraversalMatrix::GlobalModelling => global,
                    ast::TraversalMatrix::LocalModelling => local,
                    ast::TraversalMatrix::CompositeModelling => multiply(&global, &local),
                    ast::TraversalMatrix::ViewMapping | ast::TraversalMatrix::ViewOrientation => {
                        return Err(entity_error(
                            file,
                            statement,
                            "reading the active view's matrices is not supported",
                        ))
                    }
                };
                let target = self.matrix(file, statement, get.matrix)?;
                set(self, get.matrix, compose(&target, &value, get.composition))?;
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// Walks the statements of structure `id`, which `statement` (in
    /// `file`) refers to, for `target`: in the caller's place when `inline`
    /// (`CALL_STRUCTURE`), else as an `EXECUTE_STRUCTURE` of it.
    #[allow(clippy::too_many_arguments)]
    async fn walk_structure(
        &mut self,
        walk: &mut Walk,
        file: &Path,
        statement: &Statement,
        id: i64,
        target: Target,
        depth: usize,
        inline: bool,
    ) -> Result<(), PlbError> {
        if depth >= MAX_WALK_DEPTH {
            return Err(entity_error(
                file,
                statement,
                format!("structures nest more than {MAX_WALK_DEPTH} deep (a recursion?)"),
            ));
        }
        let body = self.translator.body(id).unwrap_or_default();
        if inline {
            return Box::pin(self.walk_statements(walk, &body, target, depth + 1)).await;
        }
        let child = match target {
            Target::Discard => Target::Discard,
            Target::Test | Target::Structure(_) => {
                self.ensure_sent(id).await?;
                walk.values.insert(id, Vec::new());
                Target::Structure(id)
            }
        };
        let saved = walk.modelling;
        walk.modelling = Modelling {
            global: multiply(&saved.global, &saved.local),
            local: IDENTITY,
        };
        let walked = Box::pin(self.walk_statements(walk, &body, child, depth + 1)).await;
        walk.modelling = saved;
        walked
    }

    async fn walk_statements(
        &mut self,
        walk: &mut Walk,
        body: &[(PathBuf, Statement)],
        target: Target,
        depth: usize,
    ) -> Result<(), PlbError> {
        for (file, statement) in body {
            self.walk_statement(walk, file, statement, target, depth)
                .await?;
        }
        Ok(())
    }

    async fn walk_statement(
        &mut self,
        walk: &mut Walk,
        file: &Path,
        statement: &Statement,
        target: Target,
        depth: usize,
    ) -> Result<(), PlbError> {
        match &statement.entity {
            Entity::ExecuteStructure(id) => {
                self.execute(walk, file, statement, *id, target, depth)
                    .await
            }
            Entity::CallStructure(id) => {
                self.walk_structure(walk, file, statement, *id, target, depth, true)
                    .await
            }
            Entity::InvokeAtFrame(invocations) => {
                for invocation in invocations {
                    if !active(invocation, walk.frame, walk.last_frame) {
                        continue;
                    }
                    match invocation.style {
                        InvokeStyle::Execute => {
                            self.execute(walk, file, statement, invocation.structure, target, depth)
                                .await?
                        }
                        InvokeStyle::Call => {
                            self.walk_structure(
                                walk,
                                file,
                                statement,
                                invocation.structure,
                                target,
                                depth,
                                true,
                            )
                            .await?
                        }
                    }
                }
                Ok(())
            }
            Entity::ApplyToGlobal3(_)
            | Entity::ApplyToLocal3 { .. }
            | Entity::GlobalTransformation3(_)
            | Entity::LocalTransformation3 { .. } => {
                self.track_modelling(walk, file, statement)?;
                let mut ops = Vec::new();
                self.translator.entity(file, statement, &mut ops)?;
                let is_apply = matches!(
                    statement.entity,
                    Entity::ApplyToGlobal3(_) | Entity::ApplyToLocal3 { .. }
                );
                match target {
                    Target::Test => walk.test_elements.extend(ops),
                    Target::Structure(id) if is_apply => {
                        walk.values.entry(id).or_default().extend(ops)
                    }
                    Target::Structure(_) | Target::Discard => {}
                }
                Ok(())
            }
            _ => {
                if self.matrix_statement(file, statement, walk)? {
                    return Ok(());
                }
                if target == Target::Test {
                    self.translator
                        .entity(file, statement, &mut walk.test_elements)?;
                }
                Ok(())
            }
        }
    }

    async fn execute(
        &mut self,
        walk: &mut Walk,
        file: &Path,
        statement: &Statement,
        id: i64,
        target: Target,
        depth: usize,
    ) -> Result<(), PlbError> {
        if target == Target::Test {
            let id32 = i32::try_from(id).map_err(|_| {
                entity_error(file, statement, format!("structure {id} is out of range"))
            })?;
            walk.test_elements
                .push(Operation::ExecuteStructure { id: id32 });
        }
        self.walk_structure(walk, file, statement, id, target, depth, false)
            .await
    }

    fn track_modelling(
        &self,
        walk: &mut Walk,
        file: &Path,
        statement: &Statement,
    ) -> Result<(), PlbError> {
        let m = &mut walk.modelling;
        match &statement.entity {
            Entity::ApplyToGlobal3(id) => m.global = self.matrix(file, statement, *id)?,
            Entity::GlobalTransformation3(matrix) => m.global = *matrix,
            Entity::ApplyToLocal3 {
                matrix,
                composition,
            } => {
                let x = self.matrix(file, statement, *matrix)?;
                m.local = compose(&m.local, &x, *composition);
            }
            Entity::LocalTransformation3 {
                matrix,
                composition,
            } => m.local = compose(&m.local, matrix, *composition),
            _ => {}
        }
        Ok(())
    }

    /// Sends structure `id` if the server does not have it as defined now.
    async fn ensure_sent(&mut self, id: i64) -> Result<(), PlbError> {
        if self.sent.contains_key(&id) {
            return Ok(());
        }
        let compiled = self.translator.compile(id)?;
        let values = compiled
            .apply_positions
            .iter()
            .filter_map(|&at| compiled.operations.get(at).cloned())
            .collect();
        let structure = compiled.structure;
        self.send(Operation::EmptyStructure { id: structure })
            .await?;
        for op in &compiled.operations {
            self.client.send(op.clone()).await?;
        }
        self.sent.insert(id, Sent { compiled, values });
        Ok(())
    }

    /// Sends every structure reachable from `body` that the server does not
    /// have, with every `INVOKE_AT_FRAME` entry counted.
    async fn post_reachable(&mut self, body: &[(PathBuf, Statement)]) -> Result<(), PlbError> {
        let mut pending: Vec<(i64, bool)> = Vec::new();
        let mut seen: HashSet<i64> = HashSet::new();
        let references = |statements: &[(PathBuf, Statement)], out: &mut Vec<(i64, bool)>| {
            for (_, statement) in statements {
                match &statement.entity {
                    Entity::ExecuteStructure(id) => out.push((*id, true)),
                    Entity::CallStructure(id) => out.push((*id, false)),
                    Entity::InvokeAtFrame(list) => out.extend(
                        list.iter()
                            .map(|i| (i.structure, i.style == InvokeStyle::Execute)),
                    ),
                    _ => {}
                }
            }
        };
        references(body, &mut pending);
        while let Some((id, executed)) = pending.pop() {
            if !seen.insert(id) {
                continue;
            }
            if executed {
                self.ensure_sent(id).await?;
            }
            if let Some(child) = self.translator.body(id) {
                references(&child, &mut pending);
            }
        }
        Ok(())
    }

    async fn test(
        &mut self,
        test: &TestLoop,
        progress: &mut (dyn FnMut(Progress) + Send),
    ) -> Result<(), PlbError> {
        let file = self.loaded.path.clone();
        let number = self.tests.len() + 1;
        let frames_asked = u64::try_from(test.frames).unwrap_or(0);
        let frames = self
            .options
            .frames_limit
            .map_or(frames_asked, |limit| frames_asked.min(limit));
        let body: Vec<(PathBuf, Statement)> = test
            .body
            .iter()
            .map(|statement| (file.clone(), statement.clone()))
            .collect();

        let post_started = Instant::now();
        self.post_reachable(&body).await?;
        if self.test_elements.is_none() {
            self.send(Operation::OpenStructure { id: TEST_STRUCTURE })
                .await?;
            self.send(Operation::CloseStructure).await?;
            self.send(Operation::PostStructure {
                workstation: self.options.workstation,
                structure: TEST_STRUCTURE,
                priority: 1.0,
            })
            .await?;
            self.test_elements = Some(Vec::new());
        }
        self.client.sync().await?;
        let post_s = post_started.elapsed().as_secs_f64();

        progress(Progress::TestStarted { number, frames });
        let elements_before = self.elements_sent;
        let started = Instant::now();
        let mut last_frame = None;
        for frame in 1..=frames {
            self.prefix(&file, &test.prefix).await?;
            let mut walk = self.new_walk(frame, frames_asked);
            walk.test_elements = self.base.operations();
            self.walk_statements(&mut walk, &body, Target::Test, 0)
                .await?;
            self.update_structures(walk).await?;
            self.send(Operation::UpdateWorkstation {
                workstation: self.options.workstation,
                regeneration: RegenerationFlag::Perform,
            })
            .await?;
            let image = self
                .client
                .fetch_image(self.options.workstation, ImageFormat::Rgba8)
                .await?;
            if let Some(answer) = self
                .client
                .take_answers()
                .into_iter()
                .find_map(|answer| answer.outcome.err())
            {
                return Err(ClientError::Phigs(answer).into());
            }
            last_frame = Some(image);
            progress(Progress::Frame {
                number,
                frame,
                frames,
            });
        }
        let sync_started = Instant::now();
        self.client.sync().await?;
        let ended = Instant::now();
        let elapsed = ended
            .duration_since(started)
            .max(Duration::from_micros(100));
        let elapsed_s = elapsed.as_secs_f64();
        self.tests.push(TestReport {
            number,
            source: format!("{}:{}", file.display(), test.at.line),
            frames_asked,
            frames,
            elapsed_s,
            transport_delay_s: ended.duration_since(sync_started).as_secs_f64(),
            frames_per_second: frames as f64 / elapsed_s,
            time_per_frame_s: if frames == 0 {
                0.0
            } else {
                elapsed_s / frames as f64
            },
            post_s,
            elements_sent: self.elements_sent - elements_before,
            last_frame,
        });
        Ok(())
    }

    /// The test prefix's `DEFINE_LIGHT`/`DEFINE_VIEW_SPECIFICATION`, sent
    /// when they differ from what was sent last.
    async fn prefix(&mut self, file: &Path, prefix: &[Statement]) -> Result<(), PlbError> {
        if prefix.is_empty() {
            return Ok(());
        }
        let mut ops = Vec::new();
        for statement in prefix {
            if let Some(more) = self.workstation_entity(file, statement)? {
                ops.extend(more);
            }
        }
        if ops != self.prefix_sent {
            self.prefix_sent = ops.clone();
            self.send_all(ops).await?;
        }
        Ok(())
    }

    /// Brings the test structure and the `APPLY_TO_*` elements of the
    /// structures walked up to this frame's walk.
    async fn update_structures(&mut self, walk: Walk) -> Result<(), PlbError> {
        let old = self.test_elements.take().unwrap_or_default();
        let new = walk.test_elements;
        if old.len() == new.len() {
            let changed: Vec<(usize, Operation)> = new
                .iter()
                .enumerate()
                .filter(|(i, op)| old.get(*i) != Some(op))
                .map(|(i, op)| (i + 1, op.clone()))
                .collect();
            self.replace_elements(TEST_STRUCTURE, changed).await?;
        } else {
            self.send(Operation::EmptyStructure { id: TEST_STRUCTURE })
                .await?;
            self.send(Operation::OpenStructure { id: TEST_STRUCTURE })
                .await?;
            self.elements_sent += new.len() as u64;
            self.send_all(new.clone()).await?;
            self.send(Operation::CloseStructure).await?;
        }
        self.test_elements = Some(new);

        let mut walked: Vec<(i64, Vec<Operation>)> = walk.values.into_iter().collect();
        walked.sort_by_key(|(id, _)| *id);
        for (id, values) in walked {
            let Some(sent) = self.sent.get_mut(&id) else {
                continue;
            };
            if values.len() != sent.values.len() {
                continue;
            }
            let changed: Vec<(usize, Operation)> = values
                .iter()
                .zip(&sent.compiled.apply_positions)
                .zip(&sent.values)
                .filter(|((value, _), old)| value != old)
                .map(|((value, &at), _)| (at, value.clone()))
                .collect();
            sent.values = values;
            let structure = sent.compiled.structure;
            self.replace_elements(structure, changed).await?;
        }
        Ok(())
    }

    async fn replace_elements(
        &mut self,
        structure: i32,
        changed: Vec<(usize, Operation)>,
    ) -> Result<(), PlbError> {
        if changed.is_empty() {
            return Ok(());
        }
        self.send(Operation::OpenStructure { id: structure })
            .await?;
        self.send(Operation::SetEditMode {
            mode: EditMode::Replace,
        })
        .await?;
        self.elements_sent += changed.len() as u64;
        for (position, op) in changed {
            let position = i32::try_from(position).unwrap_or(i32::MAX);
            self.send(Operation::SetElementPointer { position }).await?;
            self.send(op).await?;
        }
        self.send(Operation::SetEditMode {
            mode: EditMode::Insert,
        })
        .await?;
        self.send(Operation::CloseStructure).await
    }
}

/// Whether an `INVOKE_AT_FRAME` entry acts on `frame` of a test of
/// `last_frame` frames.
fn active(invocation: &ast::Invocation, frame: u64, last_frame: u64) -> bool {
    let first = u64::try_from(invocation.first.max(1)).unwrap_or(1);
    let last = match invocation.last {
        LastFrame::Same => first,
        LastFrame::Frame(last) => u64::try_from(last).unwrap_or(0),
        LastFrame::End => last_frame,
    };
    (first..=last).contains(&frame)
}

/// Whether `entity` is an output primitive.
fn is_primitive(entity: &Entity) -> bool {
    matches!(
        entity,
        Entity::Marker(_)
            | Entity::Marker3(_)
            | Entity::Line(_)
            | Entity::Line3(_)
            | Entity::Polygon(_)
            | Entity::Polygon3(_)
            | Entity::FillAreaSet(_)
            | Entity::FillAreaSet3(_)
            | Entity::Triangle3(_)
            | Entity::QuadMesh3(_)
            | Entity::IndexPolygons3(_)
            | Entity::GenSphere3(_)
            | Entity::GenCircle(_)
            | Entity::GenCircle3(_)
            | Entity::Text(_)
            | Entity::Text3(_)
            | Entity::AnnotationText3(_)
            | Entity::PixelMap3(_)
            | Entity::NonUniformBsplineSurface(_)
            | Entity::NonUniformBsplineCurve(_)
    )
}

#[cfg(test)]
mod tests;
