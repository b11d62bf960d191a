//! What the CLI tests share: a real server started in the test's process
//! (listening on TCP or a Unix socket, as `phigsd` does), running on its
//! own runtime until it is dropped, and the `phigs` binary run against it.
#![allow(dead_code, clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

use phigs_client::{BlockingClient, ClientOptions, ServerAddr};
use phigs_server::render::BackendChoice;
use phigs_server::{Server, ServerConfig};
use tokio::runtime::Runtime;

/// An in-process server with the CPU renderer.
pub struct TestServer {
    _runtime: Runtime,
    /// Its address as `phigs --server` takes it.
    pub addr: String,
    socket: Option<PathBuf>,
}

impl TestServer {
    /// A server on an ephemeral loopback TCP port.
    pub fn tcp() -> Self {
        let runtime = runtime();
        let port = runtime.block_on(async {
            let server = server();
            let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
            let port = listener.local_addr().unwrap().port();
            tokio::spawn(async move { server.serve_tcp(listener).await });
            port
        });
        Self {
            _runtime: runtime,
            addr: format!("tcp:127.0.0.1:{port}"),
            socket: None,
        }
    }

    /// A server on a Unix socket in the temporary directory, named after
    /// the process and `name` (removed when the server is dropped).
    pub fn unix(name: &str) -> Self {
        let runtime = runtime();
        let socket =
            std::env::temp_dir().join(format!("phigs-cli-{}-{name}.sock", std::process::id()));
        let _ = std::fs::remove_file(&socket);
        runtime.block_on(async {
            let server = server();
            let listener = tokio::net::UnixListener::bind(&socket).unwrap();
            tokio::spawn(async move { server.serve_unix(listener).await });
        });
        Self {
            _runtime: runtime,
            addr: format!("unix:{}", socket.display()),
            socket: Some(socket),
        }
    }

    /// Runs `phigs --server ADDR ARGS...`.
    pub fn phigs(&self, args: &[&str]) -> Output {
        phigs(&[&["--server", self.addr.as_str()], args].concat())
    }

    /// A client of this server named `client_name`.
    pub fn client_named(&self, client_name: &str) -> BlockingClient {
        let addr: ServerAddr = self.addr.parse().unwrap();
        let options = ClientOptions {
            client_name: client_name.to_owned(),
            ..ClientOptions::default()
        };
        BlockingClient::connect(&addr, options).unwrap()
    }

    /// A client of this server with the default options.
    pub fn client(&self) -> BlockingClient {
        let addr: ServerAddr = self.addr.parse().unwrap();
        BlockingClient::connect(&addr, ClientOptions::default()).unwrap()
    }
}

impl Drop for TestServer {
    fn drop(&mut self) {
        if let Some(socket) = &self.socket {
            let _ = std::fs::remove_file(socket);
        }
    }
}

/// Runs the `phigs` binary with `args`.
pub fn phigs(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_phigs"))
        .args(args)
        .output()
        .unwrap()
}

fn runtime() -> Runtime {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap()
}

fn server() -> Server {
    Server::start(ServerConfig {
        backend: BackendChoice::Cpu,
        ..ServerConfig::default()
    })
    .unwrap()
}
