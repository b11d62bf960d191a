//! Window workstations on the actor's side.
//!
//! A window workstation is an ordinary
//! [`Workstation`](crate::workstation::Workstation) whose display surface
//! is also a window of the [`Display`] (see [`crate::window`]). The actor
//! keeps the window's picture in step with the workstation's:
//!
//! - after every batch of operations, a window whose workstation is in
//!   deferral mode ASAP is sent the picture traversal makes now, if the
//!   model has changed since it was last drawn; in the other deferral modes
//!   it is sent the workstation's kept picture when that was regenerated
//!   (`update_workstation`, `redraw_all_structures`, a change of display
//!   update state). A picture equal to the one last sent is not sent again.
//! - When the user resizes the window, the workstation's display surface
//!   takes the new size
//!   ([`Workstation::resize_surface`](crate::workstation::Workstation::resize_surface)),
//!   the window is redrawn, and the session that opened the workstation gets
//!   [`Event::WorkstationResized`].
//! - When the user closes the window, the workstation is closed and the
//!   session that opened it gets [`Event::WorkstationClosed`]; closing the
//!   workstation closes its window.
//!
//! Window events go to the opening session only: a session that ended
//! leaves its workstations open, and their events then go nowhere.

use phigs_protocol::{ErrorCode, Event, ServerMessage, Topic, WorkstationChange};

use super::apply::Failure;
use super::{Actor, SessionId};
use crate::window::{Display, Notice, WindowKey};
use crate::workstation::Picture;

/// The window of a window workstation and what it was last shown; dropping
/// it closes the window.
pub(super) struct WindowWorkstation {
    display: &'static Display,
    key: WindowKey,
    owner: SessionId,
    /// The last picture sent to the window.
    sent: Option<Picture>,
    /// The model version at which the window was last brought up to date.
    drawn_at: Option<u64>,
    /// Whether the workstation's picture was regenerated since.
    regenerated: bool,
}

impl Actor {
    /// Opens a window for workstation `id`, opened by `session`, about
    /// `width` x `height` pixels inside; its actual inside size. Error 52
    /// when there is no display or it refuses the window.
    pub(super) fn open_window(
        &mut self,
        session: SessionId,
        id: i32,
        width: u32,
        height: u32,
        title: String,
    ) -> Result<(u32, u32), Failure> {
        let refused = |error: crate::window::WindowError| {
            (
                ErrorCode::BAD_WS_TYPE,
                format!("window workstations cannot be opened here: {error}"),
            )
        };
        let (backend, multisample) = self.window_renderer;
        let display = Display::get(backend, multisample).map_err(refused)?;
        let opened = display
            .open(width, height, title, self.notices.clone())
            .map_err(refused)?;
        self.windows.insert(
            id,
            WindowWorkstation {
                display,
                key: opened.key,
                owner: session,
                sent: None,
                drawn_at: None,
                regenerated: true,
            },
        );
        Ok((opened.width, opened.height))
    }

    /// Closes workstation `id`'s window, if it has one.
    pub(super) fn close_window(&mut self, id: i32) {
        self.windows.remove(&id);
    }

    /// Records that workstation `id`'s picture was regenerated.
    pub(super) fn window_regenerated(&mut self, id: i32) {
        if let Some(window) = self.windows.get_mut(&id) {
            window.regenerated = true;
        }
    }

    /// Sends every window whose picture changed its new picture.
    pub(super) fn refresh_windows(&mut self) {
        if self.windows.is_empty() {
            return;
        }
        let version = self.model_version;
        let due: Vec<i32> = self
            .windows
            .iter()
            .filter(|(id, window)| {
                let asap = self.workstations.get(id).is_some_and(|ws| !ws.defers());
                window.regenerated || (asap && window.drawn_at != Some(version))
            })
            .map(|(&id, _)| id)
            .collect();
        for id in due {
            let Ok((mut drawer, ws)) = self.viewed(id) else {
                continue;
            };
            let picture = match ws.picture_shown() {
                Some(picture) => picture.clone(),
                None => drawer.draw(ws),
            };
            let Some(window) = self.windows.get_mut(&id) else {
                continue;
            };
            window.regenerated = false;
            window.drawn_at = Some(version);
            if window.sent.as_ref() != Some(&picture) {
                window.display.show(window.key, picture.clone());
                window.sent = Some(picture);
            }
        }
    }

    /// Applies what the user did to a window.
    pub(super) fn handle_notice(&mut self, notice: Notice) {
        let key = match notice {
            Notice::Resized { window, .. } | Notice::Closed { window } => window,
        };
        let Some((&id, window)) = self.windows.iter_mut().find(|(_, w)| w.key == key) else {
            return;
        };
        let owner = window.owner;
        self.model_version = self.model_version.wrapping_add(1);
        let event = match notice {
            Notice::Resized { width, height, .. } => {
                let pixels = u64::from(width) * u64::from(height);
                if pixels == 0 || pixels > self.limits.max_workstation_pixels {
                    tracing::warn!(
                        workstation = id,
                        width,
                        height,
                        "a window was resized beyond the workstation size limit; \
                         its workstation keeps its size"
                    );
                    return;
                }
                window.regenerated = true;
                if let Some(ws) = self.workstations.get_mut(&id) {
                    ws.resize_surface(width, height);
                }
                self.refresh_windows();
                Event::WorkstationResized {
                    workstation: id,
                    width,
                    height,
                }
            }
            Notice::Closed { .. } => {
                self.windows.remove(&id);
                self.workstations.remove(&id);
                self.render.forget(id);
                Event::WorkstationClosed { workstation: id }
            }
        };
        let change = match event {
            Event::WorkstationResized { width, height, .. } => {
                WorkstationChange::Resized { width, height }
            }
            _ => WorkstationChange::Closed,
        };
        self.send(owner, ServerMessage::Event(event));
        self.publish(None, Topic::Workstations, &|| Event::WorkstationChanged {
            by: None,
            workstation: id,
            change,
        });
    }
}

impl Drop for WindowWorkstation {
    /// Closes the window (nothing if the user closed it already), also when
    /// the actor stops.
    fn drop(&mut self) {
        self.display.close(self.key);
    }
}
