//! Where a GPC Picture Level Benchmark frame's time goes: traversal,
//! tessellation (the frame the wgpu backend uploads) and rasterization.
//!
//! `cargo bench -p phigs-server --bench plb_frame`. Each scene is the first
//! frame of one test loop of a GPC benchmark verb file
//! (`client/tests/data/gpc/benchmarks/`) at the files' default 900x720:
//! `mm_crambin.vrb` tests 2 (vector model), 4 (ball and stick) and 6 (solid
//! model), and `pc_board.vrb` test 2.
//!
//! An in-process server (CPU backend) runs the verb file up to that test's
//! first frame (`phigs_client::bif::plb::run_verb_file`); the bench then
//! takes the server's whole state (`inquire_server_state`) and rebuilds the
//! structure store and workstation 1 (the tables, window, viewport, HLHSR
//! mode and postings that make its picture) locally. Before timing it
//! checks the rebuild: its CPU picture must be identical, byte for byte, to
//! the picture the server shows, and not empty. Per scene it prints the draw items,
//! triangles and vertex bytes of the frame, then times:
//!
//! - `traverse`: the posted structures to a draw list, with the execute
//!   depth bound the server enforces;
//! - `tessellate`: the draw list to a frame (device-space triangles);
//! - `raster_cpu`: the frame to an image on the CPU renderer;
//! - `raster_wgpu`: the same on the wgpu renderer (upload, draw and read
//!   back), skipped with a note when wgpu finds no adapter.
//!
//! A frame's share of each stage is its median over the sum of the three
//! (traversal, tessellation, one raster backend). Draw lists, frames and
//! images are dropped untimed.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{Criterion, Throughput};
use phigs_client::bif::plb::{run_verb_file, PlbOptions};
use phigs_client::protocol::{ImageFormat, Operation, Reply, WorkstationType};
use phigs_client::{Client, ClientOptions};
use phigs_server::css::{Element, StructureStore};
use phigs_server::render::{
    self, tessellate, CpuRenderer, DeviceVertex, Renderer, Viewport, WgpuRenderer,
};
use phigs_server::traverse::{self, DrawList};
use phigs_server::workstation::Workstation;
use phigs_server::{Server, ServerConfig};

/// The workstation the PLB executor draws on.
const WORKSTATION: i32 = 1;

/// One timed frame: a test loop of a verb file.
struct Scene {
    name: &'static str,
    /// Relative to `client/tests/data/gpc/`.
    file: &'static str,
    /// The test loop, numbered from 1 over the file.
    test: usize,
}

const SCENES: [Scene; 4] = [
    Scene {
        name: "mm vector",
        file: "benchmarks/mm/mm_crambin.vrb",
        test: 2,
    },
    Scene {
        name: "mm ball and stick",
        file: "benchmarks/mm/mm_crambin.vrb",
        test: 4,
    },
    Scene {
        name: "mm solid",
        file: "benchmarks/mm/mm_crambin.vrb",
        test: 6,
    },
    Scene {
        name: "pc board",
        file: "benchmarks/pc_board/pc_board.vrb",
        test: 2,
    },
];

/// What the server holds after a test's first frame: its state as
/// operations, the picture it shows, and its execute depth bound.
struct Held {
    state: Vec<Operation>,
    picture: Vec<u8>,
    max_depth: u32,
}

fn gpc_data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../client/tests/data/gpc")
}

/// Runs `scene`'s verb file on a fresh in-process server up to the first
/// frame of its test and takes the server's state and picture.
fn run_scene(scene: &Scene) -> Held {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    runtime.block_on(async {
        let server = Server::start(ServerConfig {
            backend: render::BackendChoice::Cpu,
            ..ServerConfig::default()
        })
        .unwrap();
        let mut client = Client::over_stream(server.connect_in_process(), ClientOptions::default())
            .await
            .unwrap();
        let options = PlbOptions {
            workstation: WORKSTATION,
            last_test: Some(scene.test),
            frames_limit: Some(1),
            ..PlbOptions::default()
        };
        run_verb_file(
            &mut client,
            &gpc_data().join(scene.file),
            &options,
            &mut |_| {},
        )
        .await
        .unwrap_or_else(|error| panic!("{}: {error}", scene.name));
        let Reply::ServerState { operations } =
            client.request(Operation::InquireServerState).await.unwrap()
        else {
            panic!("inquire_server_state gave another reply");
        };
        let image = client
            .fetch_image(WORKSTATION, ImageFormat::Rgba8)
            .await
            .unwrap();
        Held {
            state: operations,
            picture: image.data,
            max_depth: server.limits().max_execute_depth,
        }
    })
}

/// The structure store and workstation [`WORKSTATION`] that `state` (an
/// `inquire_server_state` reply) describes, as far as they make its
/// picture: pick devices and node display are left out, and so are the
/// requests a deferring workstation has pending.
fn rebuild(state: Vec<Operation>) -> (StructureStore, Workstation) {
    let mut store = StructureStore::default();
    let mut workstation = None;
    let mut open: Option<(i32, Vec<Element>)> = None;
    let mut deferring = false;
    for op in state {
        if let Some((id, elements)) = &mut open {
            if let Operation::CloseStructure = op {
                store.set_contents(*id, std::mem::take(elements));
                open = None;
            } else {
                let element = Element::from_operation(&op)
                    .unwrap_or_else(|| panic!("{} inside a structure", op.name()));
                elements.push(element);
            }
            continue;
        }
        match op {
            Operation::OpenStructure { id } => open = Some((id, Vec::new())),
            Operation::OpenWorkstation {
                id: WORKSTATION,
                kind: WorkstationType::Offscreen { width, height },
            } => workstation = Some(Workstation::offscreen(width, height)),
            Operation::OpenWorkstation { id, kind } => {
                panic!("the PLB opens offscreen workstation {WORKSTATION}, not {id} {kind:?}")
            }
            Operation::SetDisplayUpdateState { .. } => deferring = true,
            op => {
                if let (Some(ws), false) = (&mut workstation, deferring) {
                    apply(ws, op);
                }
            }
        }
    }
    (store, workstation.expect("the state opens workstation 1"))
}

/// Applies to `ws` a workstation operation of the state that changes its
/// picture; other operations change nothing.
fn apply(ws: &mut Workstation, op: Operation) {
    match op {
        Operation::SetColourRepresentation { index, colour, .. } => {
            ws.set_colour(index, colour).unwrap();
        }
        Operation::SetRepresentation {
            index,
            representation,
            ..
        } => ws.set_representation(index, representation).unwrap(),
        Operation::SetLightSourceRepresentation { index, light, .. } => {
            ws.lights.set(index, light).unwrap();
        }
        Operation::SetDepthCueRepresentation {
            index,
            representation,
            ..
        } => ws.depth_cues.set(index, representation).unwrap(),
        Operation::SetViewRepresentation3 {
            index,
            representation,
            ..
        } => ws.set_view_representation(index, representation).unwrap(),
        Operation::SetWorkstationWindow3 { window, .. } => ws.set_window(window).unwrap(),
        Operation::SetWorkstationViewport3 { viewport, .. } => ws.set_viewport(viewport).unwrap(),
        Operation::SetHlhsrMode { mode, .. } => ws.set_hlhsr_mode(mode),
        Operation::SetFilter { kind, filter, .. } => ws.set_filter(kind, filter),
        Operation::PostStructure {
            structure,
            priority,
            ..
        } => ws.post(structure, priority),
        _ => {}
    }
}

fn bench_scene(
    criterion: &mut Criterion,
    scene: &Scene,
    wgpu: &mut Option<WgpuRenderer>,
    cpu: &mut CpuRenderer,
) {
    let held = run_scene(scene);
    let (store, workstation) = rebuild(held.state);
    let roots = workstation.traversal_roots();
    let viewport = Viewport {
        width: workstation.width,
        height: workstation.height,
    };
    let background = workstation.colours.background();
    let draw = || -> DrawList { traverse::traverse(&store, &roots, &workstation, held.max_depth) };
    let list = draw();
    let frame = tessellate(&list, &viewport, background);
    let image = cpu.render(&frame).unwrap();
    assert!(
        image.pixels == held.picture,
        "{}: the rebuilt state draws another picture than the server's",
        scene.name
    );
    let drawn = image
        .pixels
        .chunks_exact(4)
        .filter(|pixel| *pixel != frame.background)
        .count();
    assert!(drawn > 0, "{}: the picture is empty", scene.name);
    let triangles = frame.vertices.len() / 3;
    let bytes = frame.vertices.len() * std::mem::size_of::<DeviceVertex>();
    eprintln!(
        "{} ({} test {}): {} draw items, {triangles} triangles, {bytes} vertex bytes ({:.1} MiB) a frame, {drawn} pixels drawn",
        scene.name,
        scene.file,
        scene.test,
        list.items.len(),
        bytes as f64 / (1024.0 * 1024.0),
    );

    let mut group = criterion.benchmark_group(scene.name);
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
    group.throughput(Throughput::Elements(triangles as u64));
    group.bench_function("traverse", |b| b.iter_with_large_drop(draw));
    group.bench_function("tessellate", |b| {
        b.iter_with_large_drop(|| tessellate(&list, &viewport, background));
    });
    group.bench_function("raster_cpu", |b| {
        b.iter_with_large_drop(|| cpu.render(&frame).unwrap());
    });
    if let Some(renderer) = wgpu {
        group.bench_function("raster_wgpu", |b| {
            b.iter_with_large_drop(|| renderer.render(&frame).unwrap());
        });
    }
    group.finish();
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    let mut wgpu = if render::wgpu_available() {
        let renderer = WgpuRenderer::new().unwrap();
        eprintln!("wgpu renderer: {}", renderer.name());
        Some(renderer)
    } else {
        eprintln!("raster_wgpu skipped: wgpu finds no adapter");
        None
    };
    let mut cpu = CpuRenderer::new();
    for scene in &SCENES {
        bench_scene(&mut criterion, scene, &mut wgpu, &mut cpu);
    }
    criterion.final_summary();
}
