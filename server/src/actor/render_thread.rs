//! The render thread: draw lists in, pictures out, off the actor.
//!
//! The thread keeps a [`TessellationCache`] for each workstation it has
//! drawn, so that a fetch after an edit tessellates (and, on the GPU,
//! uploads) only what the edit changed; closing the workstation drops its
//! cache and the segments the renderer keeps for it.

use std::collections::HashMap;
use std::sync::mpsc as std_mpsc;

use phigs_protocol::{ErrorCode, Image, ImageFormat, PhigsError, Reply, ServerMessage};

use super::Outbound;
use crate::render::{
    self, BackendChoice, Multisample, RenderError, Renderer, TessellationCache, Viewport,
};
use crate::traverse::DrawList;

/// Why the render thread could not start.
#[derive(Debug, thiserror::Error)]
pub enum RenderThreadError {
    /// The operating system refused the thread.
    #[error("cannot start the render thread: {0}")]
    Spawn(std::io::Error),
    /// The thread ended before reporting its renderer.
    #[error("the render thread stopped while creating its renderer")]
    Died,
    /// The renderer could not be created.
    #[error(transparent)]
    Renderer(#[from] RenderError),
}

/// A picture to render and where to send it.
pub struct RenderJob {
    /// What to draw.
    pub list: DrawList,
    /// The workstation's size.
    pub viewport: Viewport,
    /// The workstation's background colour.
    pub background: [f32; 3],
    /// The workstation it is for.
    pub workstation: i32,
    /// How to encode the picture.
    pub format: ImageFormat,
    /// Sequence number of the request.
    pub seq: u64,
    /// The requesting session.
    pub outbound: Outbound,
}

/// What the render thread is asked to do.
enum Message {
    /// Draw a picture.
    Render(Box<RenderJob>),
    /// Drop what is kept for a workstation that was closed.
    Forget(i32),
}

/// A handle to the thread that owns the renderer.
pub struct RenderThread {
    jobs: std_mpsc::Sender<Message>,
    thread: Option<std::thread::JoinHandle<()>>,
    name: String,
}

impl RenderThread {
    /// Creates the renderer for `choice`, sampling as `multisample` says, on
    /// a new thread.
    pub fn spawn(
        choice: BackendChoice,
        multisample: Multisample,
    ) -> Result<Self, RenderThreadError> {
        let (jobs, receiver) = std_mpsc::channel::<Message>();
        let (ready_tx, ready_rx) = std_mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("phigs-render".into())
            .spawn(move || match render::create_renderer(choice, multisample) {
                Ok(mut renderer) => {
                    let _ = ready_tx.send(Ok(renderer.name()));
                    let mut caches: HashMap<i32, TessellationCache> = HashMap::new();
                    while let Ok(message) = receiver.recv() {
                        match message {
                            Message::Render(job) => {
                                let cache = caches.entry(job.workstation).or_default();
                                run_job(renderer.as_mut(), cache, *job);
                            }
                            Message::Forget(workstation) => {
                                if let Some(mut cache) = caches.remove(&workstation) {
                                    renderer.release_segments(&cache.clear());
                                }
                            }
                        }
                    }
                }
                Err(e) => {
                    let _ = ready_tx.send(Err(e));
                }
            })
            .map_err(RenderThreadError::Spawn)?;
        let name = ready_rx.recv().map_err(|_| RenderThreadError::Died)??;
        Ok(Self {
            jobs,
            thread: Some(thread),
            name,
        })
    }

    /// The renderer's name, with its adapter.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Queues a job; the thread answers the session itself.
    pub fn submit(&self, job: RenderJob) {
        if let Err(std_mpsc::SendError(Message::Render(job))) =
            self.jobs.send(Message::Render(Box::new(job)))
        {
            let error = PhigsError::new(
                ErrorCode::RENDER_FAILED,
                "fetch_image",
                "the render thread has stopped",
            );
            job.outbound.send(ServerMessage::Error {
                seq: job.seq,
                error,
            });
        }
    }
}

impl RenderThread {
    /// Drops what the thread keeps for `workstation` (its tessellation cache
    /// and the renderer's segments), after the jobs queued before.
    pub fn forget(&self, workstation: i32) {
        // A stopped thread keeps nothing.
        let _ = self.jobs.send(Message::Forget(workstation));
    }
}

impl Drop for RenderThread {
    /// Closes the job queue and waits for the thread to destroy its renderer:
    /// a GPU device still being torn down on another thread when the process
    /// exits crashes the Vulkan driver.
    fn drop(&mut self) {
        drop(std::mem::replace(&mut self.jobs, std_mpsc::channel().0));
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn run_job(renderer: &mut dyn Renderer, cache: &mut TessellationCache, job: RenderJob) {
    let frame = cache.frame(job.list, &job.viewport, job.background);
    let result = renderer.render_segments(&frame).and_then(|image| {
        let data = match job.format {
            ImageFormat::Png => image.to_png()?,
            ImageFormat::Rgba8 => image.pixels,
        };
        Ok(Image {
            workstation: job.workstation,
            width: image.width,
            height: image.height,
            format: job.format,
            data,
        })
    });
    let message = match result {
        Ok(image) => ServerMessage::Reply {
            seq: job.seq,
            reply: Reply::Image(image),
        },
        Err(e) => ServerMessage::Error {
            seq: job.seq,
            error: PhigsError::new(ErrorCode::RENDER_FAILED, "fetch_image", e.to_string()),
        },
    };
    job.outbound.send(message);
}
