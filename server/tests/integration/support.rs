//! Shared test support: a real `phigsd` process, backends, probes.

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

use phigs_client::protocol::{Image, ImageFormat};
use phigs_client::{Client, ClientOptions, ServerAddr};
use phigs_server::render::BackendChoice;

/// The backends to test here: cpu always, wgpu when an adapter exists. With
/// `PHIGS_REQUIRE_GPU=1` a missing adapter fails the test instead.
pub fn backends() -> Vec<BackendChoice> {
    let mut backends = vec![BackendChoice::Cpu];
    if phigs_server::render::wgpu_available() {
        backends.push(BackendChoice::Wgpu);
    } else if std::env::var("PHIGS_REQUIRE_GPU").as_deref() == Ok("1") {
        panic!("PHIGS_REQUIRE_GPU=1 but no wgpu adapter is available");
    } else {
        eprintln!("wgpu: skipped (no adapter)");
    }
    backends
}

/// A `phigsd` child process listening on an ephemeral TCP port and on a Unix
/// socket in a temporary directory; killed on drop.
pub struct Daemon {
    child: Child,
    pub tcp: ServerAddr,
    pub unix: ServerAddr,
    _dir: tempfile::TempDir,
}

impl Daemon {
    pub fn start(backend: BackendChoice) -> Self {
        Self::start_with(backend, |_| {})
    }

    /// [`Daemon::start`], with `configure` changing the command first (its
    /// environment, say).
    pub fn start_with(backend: BackendChoice, configure: impl FnOnce(&mut Command)) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let socket: PathBuf = dir.path().join("phigs.sock");
        let mut command = Command::new(env!("CARGO_BIN_EXE_phigsd"));
        command
            .arg("--listen")
            .arg("tcp:127.0.0.1:0")
            .arg("--listen")
            .arg(format!("unix:{}", socket.display()))
            .arg("--backend")
            .arg(backend.to_string())
            .env("RUST_LOG", "info")
            .env("NO_COLOR", "1")
            .stderr(Stdio::piped());
        configure(&mut command);
        let mut child = command.spawn().expect("phigsd starts");
        let stderr = child.stderr.take().unwrap();
        let mut lines = BufReader::new(stderr).lines();
        let (mut tcp, mut unix) = (None, None);
        while tcp.is_none() || unix.is_none() {
            let line = lines
                .next()
                .expect("phigsd exited before listening")
                .unwrap();
            if let Some(rest) = line.split("listening on ").nth(1) {
                let addr: String = rest
                    .chars()
                    .take_while(|c| !c.is_whitespace() && *c != '\u{1b}')
                    .collect();
                if addr.starts_with("tcp:") {
                    tcp = Some(addr.parse().unwrap());
                } else {
                    unix = Some(addr.parse().unwrap());
                }
            }
        }
        // Keep draining stderr so the daemon never blocks on a full pipe.
        std::thread::spawn(move || lines.for_each(drop));
        Self {
            child,
            tcp: tcp.unwrap(),
            unix: unix.unwrap(),
            _dir: dir,
        }
    }

    pub fn tcp_port(&self) -> String {
        match &self.tcp {
            ServerAddr::Tcp(host_port) => host_port.clone(),
            ServerAddr::Unix(_) => unreachable!(),
        }
    }

    pub async fn client(&self, addr: &ServerAddr) -> Client {
        Client::connect(addr, ClientOptions::default())
            .await
            .unwrap()
    }
}

impl Drop for Daemon {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A pixel expectation: column, row, colour and what the pixel shows.
pub type Probe<'a> = (u32, u32, [u8; 3], &'a str);

/// Asserts that each probe's pixel is within `tolerance` steps of its
/// colour in every channel; `on` names the run (a backend, an address) in
/// the failure message.
pub fn assert_probes(image: &Image, probes: &[Probe], tolerance: u8, on: impl std::fmt::Display) {
    for &(x, y, expected, what) in probes {
        let got = rgb_at(image, x, y);
        let close = got
            .iter()
            .zip(expected)
            .all(|(&g, e)| g.abs_diff(e) <= tolerance);
        assert!(
            close,
            "{what} at ({x}, {y}) on {on}: {got:?}, not {expected:?}"
        );
    }
}

/// The pixel at (x, y) of an RGBA8 image, as RGB.
pub fn rgb_at(image: &Image, x: u32, y: u32) -> [u8; 3] {
    assert_eq!(image.format, ImageFormat::Rgba8);
    let at = ((y * image.width + x) * 4) as usize;
    [image.data[at], image.data[at + 1], image.data[at + 2]]
}
