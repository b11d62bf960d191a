//! The executor against an embedded server (CPU renderer): frames, the
//! matrix table walked per frame, `APPLY_TO_*` patched in place,
//! `INVOKE_AT_FRAME` ranges and the base state, each checked in the
//! pictures or the structures the server holds.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use phigs_protocol::{Operation, Reply};
use phigs_server::render::BackendChoice;
use phigs_server::{Server, ServerConfig};

use super::*;
use crate::ClientOptions;

/// A directory of BIF files for one test, removed at the end.
struct Files(PathBuf);

impl Files {
    fn new(name: &str, files: &[(&str, &str)]) -> Self {
        let dir = std::env::temp_dir().join(format!("phigs-plb-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for (file, text) in files {
            std::fs::write(dir.join(file), text).unwrap();
        }
        Self(dir)
    }

    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }
}

impl Drop for Files {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// What a run leaves: its result, and the client, server and runtime to
/// look at the server afterwards.
type Ran = (
    Result<PlbReport, PlbError>,
    Client,
    Server,
    tokio::runtime::Runtime,
);

fn run(verb: &Path, options: PlbOptions) -> Ran {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let (result, client, server) = runtime.block_on(async {
        let server = Server::start(ServerConfig {
            backend: BackendChoice::Cpu,
            ..ServerConfig::default()
        })
        .unwrap();
        let mut client = Client::over_stream(server.connect_in_process(), ClientOptions::default())
            .await
            .unwrap();
        let mut frames = Vec::new();
        let result = run_verb_file(&mut client, verb, &options, &mut |p| frames.push(p)).await;
        (result, client, server)
    });
    (result, client, server, runtime)
}

fn rgb(image: &Image, x: u32, y: u32) -> [u8; 3] {
    let at = ((y * image.width + x) * 4) as usize;
    [image.data[at], image.data[at + 1], image.data[at + 2]]
}

/// A solid square of side 100 centred on the origin, in structure 1.
const SQUARE: &str = "
BEGIN_STRUCTURE 1;
  INTERIOR_STYLE SOLID;
  INTERIOR_COLOR 1 0 0;
  POLYGON3 -50 -50 0  50 -50 0  50 50 0  -50 50 0;
END_STRUCTURE;
";

#[test]
fn each_frame_walks_the_matrix_table_and_the_last_frame_stays() {
    // 200 x 160 picture, DEFAULT_VIEW 1 500: world x in [-625, 625] over
    // 200 pixels (0.16 px per unit), y in [-500, 500] over 160 pixels.
    // T[11] starts at a translation by -400 in x and moves +200 a frame
    // after it is applied: frames 1, 2, 3 draw the square centred at
    // x = -400, -200, 0, i.e. pixel 100 + 0.16 x = 36, 68, 100.
    let files = Files::new(
        "frames",
        &[
            ("square.geo", SQUARE),
            (
                "move.vrb",
                "READ_GEOMETRY_FILE \"square.geo\";
                 DEFAULT_VIEW_SPECIFICATION 1 500 PARALLEL;
                 ACTIVE_VIEW 1;
                 IDENTITY3 11;
                 TRANSLATE3 11 -400 0 0 REPLACE;
                 TRANSLATE3 21 200 0 0 REPLACE;
                 BEGIN_TEST 3;
                   APPLY_TO_GLOBAL3 11;
                   EXECUTE_STRUCTURE 1;
                   CONCAT_MATRIX3 21 11 POSTCONCAT;
                 END_TEST;",
            ),
        ],
    );
    let options = PlbOptions {
        size: Some((200, 160)),
        ..PlbOptions::default()
    };
    let (report, mut client, _server, runtime) = run(&files.path("move.vrb"), options);
    let report = report.unwrap();
    assert_eq!(report.tests.len(), 1);
    let test = &report.tests[0];
    assert_eq!((test.frames_asked, test.frames), (3, 3));
    assert!(test.frames_per_second > 0.0);
    let last = test.last_frame.as_ref().unwrap();
    assert_eq!((last.width, last.height), (200, 160));
    assert_eq!(
        rgb(last, 100, 80),
        [255, 0, 0],
        "frame 3: square at the centre"
    );
    assert_eq!(
        rgb(last, 36, 80),
        [0, 0, 0],
        "frame 1's place is clear again"
    );
    // The table went on moving after the last APPLY: T[11] is at +200.
    let picture = runtime
        .block_on(client.fetch_image(1, ImageFormat::Rgba8))
        .unwrap();
    assert_eq!(
        picture.data, last.data,
        "the workstation still shows frame 3"
    );
}

#[test]
fn apply_to_elements_of_executed_structures_are_patched_per_frame() {
    // Structure 2 takes its local transformation from T[5] when walked;
    // the test body changes T[5] before executing it, differently on each
    // frame (invoked structures 10 and 11 on frames 1 and 2 to END).
    let files = Files::new(
        "patch",
        &[
            (
                "parts.geo",
                "BEGIN_STRUCTURE 2;
                   APPLY_TO_LOCAL3 5 REPLACE;
                   POLYGON3 0 0 0  1 0 0  1 1 0;
                 END_STRUCTURE;
                 BEGIN_STRUCTURE 10; TRANSLATE3 5 10 0 0 REPLACE; END_STRUCTURE;
                 BEGIN_STRUCTURE 11; SCALE3 5 2 2 2 REPLACE; END_STRUCTURE;",
            ),
            (
                "patch.vrb",
                "READ_GEOMETRY_FILE \"parts.geo\";
                 BEGIN_TEST 2;
                   INVOKE_AT_FRAME 10 CALL 0 TO 1 11 CALL 2 TO END;
                   EXECUTE_STRUCTURE 2;
                 END_TEST;",
            ),
        ],
    );
    let (report, mut client, _server, runtime) =
        run(&files.path("patch.vrb"), PlbOptions::default());
    let report = report.unwrap();
    assert_eq!(report.tests[0].frames, 2);
    let reply = runtime
        .block_on(client.request(Operation::InquireElementContent {
            structure: 2,
            element: 1,
        }))
        .unwrap();
    let Reply::ElementContent {
        element: Some(element),
    } = reply
    else {
        panic!("{reply:?}")
    };
    let expected = Operation::SetLocalTransformation3 {
        matrix: to_matrix4(&super::super::translate::scaling([2.0, 2.0, 2.0])),
        composition: phigs_protocol::CompositionType::Replace,
    };
    assert_eq!(element, expected, "frame 2's value of T[5]");
    // The test structure's one element (EXECUTE_STRUCTURE 2) on frame 1;
    // structure 2 was sent before frame 1 with T[5] all zeros, so its
    // APPLY_TO_LOCAL3 is patched on frame 1 (the translation) and on
    // frame 2 (the scale).
    assert_eq!(report.tests[0].elements_sent, 1 + 1 + 1);
}

#[test]
fn verb_level_direct_colour_beats_a_later_index_and_tests_start_from_the_base() {
    // At verb level INTERIOR_COLOR (direct, green) then
    // INTERIOR_COLOR_INDEX 2 (red): the base state replays the index slot
    // first, so green wins. Inside test 1 the index applies in order (red
    // after green's base); test 2 starts from the base again (green).
    let files = Files::new(
        "base",
        &[
            (
                "square.geo",
                SQUARE.replace("INTERIOR_COLOR 1 0 0;", "").as_str(),
            ),
            (
                "base.vrb",
                "READ_GEOMETRY_FILE \"square.geo\";
                 DEFAULT_VIEW_SPECIFICATION 1 500 PARALLEL;
                 ACTIVE_VIEW 1;
                 INTERIOR_COLOR 0 1 0;
                 INTERIOR_COLOR_INDEX 2;
                 BEGIN_TEST 1; INTERIOR_COLOR_INDEX 4; EXECUTE_STRUCTURE 1; END_TEST;
                 BEGIN_TEST 1; EXECUTE_STRUCTURE 1; END_TEST;",
            ),
        ],
    );
    let options = PlbOptions {
        size: Some((200, 160)),
        ..PlbOptions::default()
    };
    let (report, _client, _server, _runtime) = run(&files.path("base.vrb"), options);
    let report = report.unwrap();
    let first = report.tests[0].last_frame.as_ref().unwrap();
    let second = report.tests[1].last_frame.as_ref().unwrap();
    assert_eq!(rgb(first, 100, 80), [0, 0, 255], "BIF index 4 is blue");
    assert_eq!(
        rgb(second, 100, 80),
        [0, 255, 0],
        "the base state's direct green"
    );
}

#[test]
fn frames_limit_and_invocation_ranges() {
    let invocation = |first, last| ast::Invocation {
        structure: 1,
        style: InvokeStyle::Execute,
        first,
        last,
    };
    assert!(active(&invocation(0, LastFrame::Frame(89)), 1, 100));
    assert!(!active(&invocation(0, LastFrame::Frame(89)), 90, 100));
    assert!(active(&invocation(5, LastFrame::Same), 5, 100));
    assert!(!active(&invocation(5, LastFrame::Same), 6, 100));
    assert!(active(&invocation(100, LastFrame::End), 100, 100));
    assert!(!active(&invocation(100, LastFrame::End), 99, 100));

    let files = Files::new(
        "limit",
        &[
            ("square.geo", SQUARE),
            (
                "limit.vrb",
                "READ_GEOMETRY_FILE \"square.geo\";
                 BEGIN_TEST 50; EXECUTE_STRUCTURE 1; END_TEST;
                 BEGIN_TEST 2; EXECUTE_STRUCTURE 1; END_TEST;",
            ),
        ],
    );
    let options = PlbOptions {
        size: Some((64, 64)),
        frames_limit: Some(4),
        last_test: Some(1),
        ..PlbOptions::default()
    };
    let (report, _client, _server, _runtime) = run(&files.path("limit.vrb"), options);
    let report = report.unwrap();
    assert_eq!(report.tests.len(), 1, "the run stops after test 1");
    let test = &report.tests[0];
    assert_eq!((test.frames_asked, test.frames), (50, 4));
}

#[test]
fn errors_name_the_entity_and_its_place() {
    let files = Files::new(
        "errors",
        &[
            (
                "bad.vrb",
                "BEGIN_TEST 1;\n  APPLY_TO_GLOBAL3 300;\nEND_TEST;",
            ),
            ("missing.vrb", "READ_GEOMETRY_FILE \"nowhere.geo\";"),
        ],
    );
    let (result, _client, _server, _runtime) = run(&files.path("bad.vrb"), PlbOptions::default());
    let message = result.unwrap_err().to_string();
    assert!(message.contains("bad.vrb:2:3"), "{message}");
    assert!(message.contains("APPLY_TO_GLOBAL3"), "{message}");
    let (result, _client, _server, _runtime) =
        run(&files.path("missing.vrb"), PlbOptions::default());
    assert!(matches!(result, Err(PlbError::Read(_))), "{result:?}");
}

#[test]
fn unsupported_entities_are_not_drawn_and_named_in_the_notes() {
    // objects/simple.vrb reads pix.geo, whose structure starts with a
    // PIXEL_MAP3 (line 2, column 1), which Phigs does not translate.
    let verb = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gpc/objects/simple.vrb");
    let options = PlbOptions {
        size: Some((90, 72)),
        frames_limit: Some(1),
        ..PlbOptions::default()
    };
    let (report, _client, _server, _runtime) = run(&verb, options);
    let report = report.unwrap();
    assert!(!report.tests.is_empty());
    let skipped: Vec<&String> = report
        .notes
        .iter()
        .filter(|note| note.contains("PIXEL_MAP3"))
        .collect();
    assert_eq!(skipped.len(), 1, "{:?}", report.notes);
    assert!(skipped[0].contains("pix.geo:2:1"), "{}", skipped[0]);
}

#[test]
fn clear_geometry_deletes_the_structures_of_the_run_only() {
    let files = Files::new(
        "clear",
        &[
            ("square.geo", SQUARE),
            (
                "clear.vrb",
                "READ_GEOMETRY_FILE \"square.geo\";
                 BEGIN_TEST 1; EXECUTE_STRUCTURE 1; END_TEST;
                 CLEAR_GEOMETRY;",
            ),
        ],
    );
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let identifiers = runtime.block_on(async {
        let server = Server::start(ServerConfig {
            backend: BackendChoice::Cpu,
            ..ServerConfig::default()
        })
        .unwrap();
        let connect = || Client::over_stream(server.connect_in_process(), ClientOptions::default());
        let mut other = connect().await.unwrap();
        other
            .send(Operation::OpenStructure { id: 500 })
            .await
            .unwrap();
        other.send(Operation::CloseStructure).await.unwrap();
        other.sync().await.unwrap();
        let mut client = connect().await.unwrap();
        run_verb_file(
            &mut client,
            &files.path("clear.vrb"),
            &PlbOptions::default(),
            &mut |_| {},
        )
        .await
        .unwrap();
        match client
            .request(Operation::InquireStructureIdentifiers)
            .await
            .unwrap()
        {
            Reply::StructureIdentifiers { ids } => ids,
            other => panic!("{other:?}"),
        }
    });
    assert_eq!(identifiers, [500], "another client's structure stays");
}
