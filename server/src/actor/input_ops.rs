//! Input devices: pick (ISO 9592 4.10).
//!
//! Each workstation has the pick devices of
//! [`crate::workstation::PickDevices`]. The pick functions check, in this
//! order: the workstation (error 3 when none is open, 54 when this one is
//! not), the device (250), the device's mode, then the arguments. A pick
//! uses the picture the workstation shows: the kept picture of a deferring
//! workstation, otherwise a traversal of the structure store as it is now;
//! hit testing and pick paths are [`crate::traverse::pick`]'s.
//!
//! Choices where ISO 9592 leaves room:
//!
//! - `initialize_pick3` needs the device in REQUEST mode (251, as ISO
//!   says). Its echo volume must be finite (9005), have each minimum below
//!   its maximum (z may be equal: 254) and lie on the display surface, z in
//!   [0, 1] (255). An initial status OK needs a non-empty path, and every
//!   element position of the path must be 1 or more (261); the path is not
//!   looked up in the structure store.
//! - `request_pick3` needs REQUEST mode (251) and `sample_pick3` SAMPLE
//!   mode (252). Their point and aperture must be finite and the aperture
//!   not negative (9005); a negative depth is error 207, as for structure
//!   paths. Offscreen workstations have no operator, so a request is
//!   satisfied at once at the point it gives.
//! - `pick_input` is the operator's pick on a device in EVENT mode; on a
//!   device in any other mode it is refused with 9005 (ISO has no number
//!   for it). Its result goes, as [`Event::Pick`] with the whole path in
//!   the device's order, to the session that set EVENT mode, whichever
//!   session sent the pick.
//! - Echo is recorded and reported; an offscreen workstation has nothing to
//!   echo on.

use glam::Vec2;
use phigs_protocol::{
    ErrorCode, Event, Limits3, OperatingMode, Operation, PickStatus, PickStep, Reply, ServerMessage,
};

use super::apply::{Failure, Outcome};
use super::workstation_ops::Drawer;
use super::{Actor, SessionId};
use crate::checks;
use crate::render::Viewport;
use crate::traverse::{pick, DrawList};
use crate::workstation::{PickDevice, Workstation};

impl Actor {
    /// Applies a pick operation (routed here by [`Actor::apply`]).
    pub(super) fn apply_input(
        &mut self,
        session: SessionId,
        op: Operation,
    ) -> Result<Outcome, Failure> {
        match op {
            Operation::InitializePick3 {
                workstation,
                device,
                status,
                path,
                echo_volume,
                order,
            } => {
                let ws = self.workstation_mut(workstation)?;
                let (width, height) = (ws.width, ws.height);
                let state = ws.pick.device_mut(device)?;
                require_mode(state, device, OperatingMode::Request)?;
                check_echo_volume(&echo_volume, width, height)?;
                check_initial_path(status, &path)?;
                state.status = status;
                state.path = path;
                state.echo_volume = echo_volume;
                state.order = order;
                Ok(Outcome::Done)
            }
            Operation::SetPickMode {
                workstation,
                device,
                mode,
                echo,
            } => {
                let state = self.workstation_mut(workstation)?.pick.device_mut(device)?;
                state.set_mode(mode, echo, session);
                Ok(Outcome::Done)
            }
            Operation::SetPickFilter {
                workstation,
                device,
                filter,
            } => {
                let state = self.workstation_mut(workstation)?.pick.device_mut(device)?;
                state.set_filter(filter);
                Ok(Outcome::Done)
            }
            Operation::RequestPick3 {
                workstation,
                device,
                point,
                aperture,
                depth,
            } => self.pick_reply(
                workstation,
                device,
                OperatingMode::Request,
                point,
                aperture,
                depth,
            ),
            Operation::SamplePick3 {
                workstation,
                device,
                point,
                aperture,
                depth,
            } => self.pick_reply(
                workstation,
                device,
                OperatingMode::Sample,
                point,
                aperture,
                depth,
            ),
            Operation::PickInput {
                workstation,
                device,
                point,
                aperture,
            } => {
                let (mut drawer, ws) = self.viewed(workstation)?;
                let state = ws.pick.device(device)?;
                require_mode(state, device, OperatingMode::Event)?;
                let receiver = state.event_session;
                let (status, path) = pick_at(&mut drawer, ws, state, point, aperture, 0)?;
                let event = Event::Pick {
                    workstation,
                    device,
                    status,
                    path,
                };
                for (&other, follower) in &self.sessions {
                    let follows = follower.topics.contains(&phigs_protocol::Topic::Input);
                    if follows && other != session && Some(other) != receiver {
                        if let Some(outbound) = &follower.outbound {
                            outbound.send(ServerMessage::Event(event.clone()));
                        }
                    }
                }
                if let Some(receiver) = receiver {
                    self.send(receiver, ServerMessage::Event(event));
                }
                Ok(Outcome::Done)
            }
            Operation::InquirePickDeviceState {
                workstation,
                device,
            } => {
                let state = self.workstation(workstation)?.pick.device(device)?;
                Ok(Outcome::Reply(Reply::PickDeviceState {
                    workstation,
                    device,
                    mode: state.mode,
                    echo: state.echo,
                    filter: state.filter.clone(),
                    status: state.status,
                    path: state.path.clone(),
                    echo_volume: state.echo_volume,
                    order: state.order,
                }))
            }
            other => Err((
                ErrorCode::BAD_ARGUMENT,
                format!("{} is not a pick function", other.name()),
            )),
        }
    }

    /// A request or sample pick on a device that must be in `mode`.
    fn pick_reply(
        &mut self,
        workstation: i32,
        device: i32,
        mode: OperatingMode,
        point: [f32; 2],
        aperture: f32,
        depth: i32,
    ) -> Result<Outcome, Failure> {
        let (mut drawer, ws) = self.viewed(workstation)?;
        let state = ws.pick.device(device)?;
        require_mode(state, device, mode)?;
        let depth = checks::path_depth(depth)?;
        let (status, path) = pick_at(&mut drawer, ws, state, point, aperture, depth)?;
        Ok(Outcome::Reply(Reply::Pick { status, path }))
    }
}

/// What `state`, a pick device of `ws`, picks at `point` with `aperture`:
/// the status and the path in the device's order, cut to `depth` (0:
/// whole). The picture picked in is the one `ws` shows, drawn by `drawer`
/// unless `ws` keeps one.
fn pick_at(
    drawer: &mut Drawer<'_>,
    ws: &Workstation,
    state: &PickDevice,
    point: [f32; 2],
    aperture: f32,
    depth: usize,
) -> Result<(PickStatus, Vec<PickStep>), Failure> {
    checks::finite("pick point x", point[0])?;
    checks::finite("pick point y", point[1])?;
    checks::finite("pick aperture", aperture)?;
    if aperture < 0.0 {
        return Err((
            ErrorCode::BAD_ARGUMENT,
            format!("the pick aperture {aperture} is negative"),
        ));
    }
    let traversed;
    let list: &DrawList = match ws.picture_shown() {
        Some(picture) => &picture.list,
        None => {
            traversed = drawer.draw(ws).list;
            &traversed
        }
    };
    let surface = Viewport {
        width: ws.width,
        height: ws.height,
    };
    let at = pick::PickPoint {
        point: Vec2::from(point),
        aperture,
    };
    Ok(match pick::pick(list, &surface, at, &state.filter) {
        Some(item) => {
            let path = pick::arrange(pick::pick_path(list, item), state.order, depth);
            (PickStatus::Ok, path)
        }
        None => (PickStatus::NoPick, Vec::new()),
    })
}

/// Error 251 or 252 unless `state`, device number `device`, is in `mode`;
/// 9005 when EVENT mode is needed (ISO numbers no such error).
fn require_mode(state: &PickDevice, device: i32, mode: OperatingMode) -> Result<(), Failure> {
    if state.mode == mode {
        return Ok(());
    }
    let code = match mode {
        OperatingMode::Request => ErrorCode::NOT_REQUEST,
        OperatingMode::Sample => ErrorCode::NOT_SAMPLE,
        OperatingMode::Event => ErrorCode::BAD_ARGUMENT,
    };
    Err((
        code,
        format!(
            "pick device {device} is in {} mode; this function needs {} mode",
            mode_name(state.mode),
            mode_name(mode)
        ),
    ))
}

fn mode_name(mode: OperatingMode) -> &'static str {
    match mode {
        OperatingMode::Request => "REQUEST",
        OperatingMode::Sample => "SAMPLE",
        OperatingMode::Event => "EVENT",
    }
}

/// Errors 9005, 254 and 255 for an echo volume that is not finite, is
/// empty, or leaves the `width` x `height` display surface.
fn check_echo_volume(volume: &Limits3, width: u32, height: u32) -> Result<(), Failure> {
    let bounds = [
        ("x", volume.x_min, volume.x_max, width as f32),
        ("y", volume.y_min, volume.y_max, height as f32),
        ("z", volume.z_min, volume.z_max, 1.0),
    ];
    for (axis, min, max, _) in bounds {
        checks::finite(&format!("echo volume's least {axis}"), min)?;
        checks::finite(&format!("echo volume's greatest {axis}"), max)?;
    }
    for (axis, min, max, _) in bounds {
        if min > max || (min == max && axis != "z") {
            return Err((
                ErrorCode::INVALID_ECHO,
                format!("the echo volume's least {axis} {min} is not below its greatest {max}"),
            ));
        }
    }
    for (axis, min, max, limit) in bounds {
        if min < 0.0 || max > limit {
            return Err((
                ErrorCode::ECHO_OUTSIDE,
                format!(
                    "the echo volume's {axis} range {min} to {max} leaves the device's 0 to {limit}"
                ),
            ));
        }
    }
    Ok(())
}

/// Error 261 for an initial pick path that cannot be a pick.
fn check_initial_path(status: PickStatus, path: &[PickStep]) -> Result<(), Failure> {
    if status == PickStatus::Ok && path.is_empty() {
        return Err((
            ErrorCode::BAD_INIT_VALUE,
            "an initial status OK needs a pick path".to_owned(),
        ));
    }
    match path.iter().find(|step| step.element < 1) {
        Some(step) => Err((
            ErrorCode::BAD_INIT_VALUE,
            format!(
                "the initial pick path's element position {} in structure {} is less than one",
                step.element, step.structure
            ),
        )),
        None => Ok(()),
    }
}
