//! The robot demo over real sockets on every backend.

use phigs_client::protocol::{ImageFormat, StructureStatus};
use phigs_client::{script, ServerAddr};

use crate::support::{assert_probes, backends, Daemon, Probe};

const ROBOT: &str = include_str!("../../../client/examples/robot.json");

const BLUE: [u8; 3] = [0, 0, 255];
const RED: [u8; 3] = [255, 0, 0];
const GREEN: [u8; 3] = [0, 255, 0];
const YELLOW: [u8; 3] = [255, 255, 0];
const BLACK: [u8; 3] = [0, 0, 0];

/// Probes of the robot on its 128x128 workstation; device pixel of world
/// (x, y) is (x * 128, (1 - y) * 128).
const ROBOT_PROBES: &[Probe] = &[
    // Body [0.4, 0.6] x [0.3, 0.7]: world (0.5, 0.5) is pixel (64, 64).
    (64, 64, BLUE, "body"),
    // Head [0.45, 0.55] x [0.72, 0.8]: world (0.5, 0.76) is pixel (64, 30).
    (64, 30, YELLOW, "head"),
    // Left arm: the arm box [0, 0.2] x [-0.03, 0.03], rotated by 180 degrees
    // and moved to the shoulder (0.4, 0.65), covers [0.2, 0.4] x [0.62, 0.68];
    // world (0.3, 0.65) is pixel (38, 44).
    (38, 44, RED, "left arm"),
    // Right arm: rotated by 90 degrees at (0.6, 0.65), it covers
    // [0.57, 0.63] x [0.65, 0.85]; world (0.6, 0.78) is pixel (76, 28).
    (76, 28, GREEN, "right arm"),
    // The right arm is drawn after the body and covers its top right corner:
    // world (0.58, 0.68) is pixel (74, 40).
    (74, 40, GREEN, "right arm over the body"),
    // Where an unrotated right arm would be: world (0.7, 0.65), pixel (89, 44).
    (89, 44, BLACK, "background right of the body"),
    (12, 115, BLACK, "background bottom left"),
];

async fn render_robot(daemon: &Daemon, addr: &ServerAddr) {
    let mut client = daemon.client(addr).await;
    let outcomes = script::run(&mut client, script::parse(ROBOT).unwrap())
        .await
        .unwrap();
    assert!(outcomes.is_empty(), "robot script failed: {outcomes:?}");
    assert_eq!(
        client.inquire_structure_status(2).await.unwrap(),
        StructureStatus::NotEmpty
    );
    let image = client.fetch_image(1, ImageFormat::Rgba8).await.unwrap();
    assert_eq!((image.width, image.height), (128, 128));
    assert_probes(&image, ROBOT_PROBES, 0, addr);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn robot_renders_over_tcp_and_unix_on_every_backend() {
    for backend in backends() {
        let daemon = Daemon::start(backend);
        render_robot(&daemon, &daemon.tcp).await;
        let daemon = Daemon::start(backend);
        render_robot(&daemon, &daemon.unix).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn png_fetch_decodes_to_the_same_picture() {
    let daemon = Daemon::start(phigs_server::render::BackendChoice::Cpu);
    let mut client = daemon.client(&daemon.unix).await;
    let outcomes = script::run(&mut client, script::parse(ROBOT).unwrap())
        .await
        .unwrap();
    assert!(outcomes.is_empty());
    let raw = client.fetch_image(1, ImageFormat::Rgba8).await.unwrap();
    let png = client.fetch_image(1, ImageFormat::Png).await.unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(png.data));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!((info.width, info.height), (128, 128));
    assert_eq!(info.color_type, png::ColorType::Rgba);
    assert_eq!(&pixels[..info.buffer_size()], raw.data.as_slice());
}
