//! Keyframe playback of the data hierarchy: the actor's one animation (a
//! Kochanek-Bartels track per JOINT or FREE node) and its
//! [`keyframes::Player`], the operations that set tracks, play, seek and
//! inquire them, the playback frames the actor's run loop asks for 60 times
//! a second while playing, and the [`Event::NodesChanged`] notices sent to
//! subscribed sessions.
//!
//! - A DOF track's samples are clamped into the joint's limits (keys may
//!   lie outside them, and a spline may overshoot); a FREE track's samples
//!   are the node's variable transform, rigid unless the node may scale.
//! - `node_play` with a rate other than 0 plays, with 0 pauses. Playing
//!   without a loop stops, holding the last pose, once the animation time
//!   has passed the tracks' time range in the direction of play; with a
//!   loop it wraps over that range (no loop while the range is a single
//!   instant). The loop follows the range as tracks are set.
//! - Wall time is the actor's own clock (seconds since it started).
//!
//! [`keyframes::Player`]: crate::hierarchy::keyframes::Player

use std::collections::BTreeMap;
use std::time::Instant;

use glam::{DMat4, DQuat, DVec3};
use phigs_protocol::{ErrorCode, Event, KeyframeTrack, Reply, ServerMessage, TcbSpec, Transform3};

use super::apply::{bad_argument, Failure, Outcome};
use super::node_ops::Nodes;
use super::{Actor, SessionId};
use crate::hierarchy::keyframes::{
    self, FreeTrack, FreeTransform, Key, KeyframeError, Player, Sample, ScalarTrack, Tcb, Track,
};
use crate::hierarchy::{Dit, NodeId, NodeKind};

/// The seconds between two playback frames.
pub(super) const FRAME_INTERVAL: f64 = 1.0 / 60.0;

/// Largest difference allowed between a scalable FREE key's transform and
/// the scale, rotation and translation read from it.
const DECOMPOSITION_TOLERANCE: f64 = 1e-9;

/// The animation: tracks by node and the player that maps wall time to
/// animation time.
#[derive(Clone, Debug)]
pub(super) struct Playback {
    tracks: BTreeMap<NodeId, Track>,
    /// The tracks as the application gave them, for the state export.
    specs: BTreeMap<NodeId, KeyframeTrack>,
    player: Player,
    looped: bool,
    epoch: Instant,
}

impl Default for Playback {
    fn default() -> Self {
        Playback {
            tracks: BTreeMap::new(),
            specs: BTreeMap::new(),
            player: Player::new(0.0, 0.0)
                .unwrap_or_else(|_| unreachable!("time 0 and rate 0 are finite")),
            looped: false,
            epoch: Instant::now(),
        }
    }
}

impl Playback {
    /// Seconds since the actor started.
    pub(super) fn wall(&self) -> f64 {
        self.epoch.elapsed().as_secs_f64()
    }

    /// Whether playback frames are due: playing, with tracks to apply.
    pub(super) fn frames_due(&self) -> bool {
        self.player.is_playing() && !self.tracks.is_empty()
    }

    /// Whether `node` has a track.
    pub(super) fn has_track(&self, node: NodeId) -> bool {
        self.tracks.contains_key(&node)
    }

    /// Sets (`Some`) or removes (`None`) the track of `node`.
    pub(super) fn set_track(&mut self, node: NodeId, track: Option<Track>, wall: f64) {
        match track {
            Some(track) => {
                self.tracks.insert(node, track);
            }
            None => {
                self.tracks.remove(&node);
            }
        }
        self.follow_range(wall);
    }

    /// Keeps the track of `node` as the application gave it.
    pub(super) fn keep_spec(&mut self, node: NodeId, spec: KeyframeTrack) {
        if spec == KeyframeTrack::None {
            self.specs.remove(&node);
        } else {
            self.specs.insert(node, spec);
        }
    }

    /// The tracks as the application gave them, by node.
    pub(super) fn specs(&self) -> impl Iterator<Item = (&NodeId, &KeyframeTrack)> {
        self.specs.iter()
    }

    /// Forgets the track of a deleted node.
    pub(super) fn forget(&mut self, node: NodeId, wall: f64) {
        self.specs.remove(&node);
        if self.tracks.remove(&node).is_some() {
            self.follow_range(wall);
        }
    }

    /// The earliest and latest key time of every track.
    pub(super) fn range(&self) -> Option<(f64, f64)> {
        keyframes::time_range(self.tracks.values())
    }

    /// The loop the player wraps over: the range, when looping over one
    /// that is more than an instant.
    fn loop_range(&self) -> Option<(f64, f64)> {
        self.range()
            .filter(|&(start, end)| self.looped && end > start)
    }

    fn follow_range(&mut self, wall: f64) {
        // A loop from the range always ends after it starts.
        let _ = self.player.set_loop(self.loop_range(), wall);
    }

    /// Plays at `rate` (0 pauses), looping over the range if `looped`.
    pub(super) fn play(&mut self, rate: f64, looped: bool, wall: f64) -> Result<(), KeyframeError> {
        if !rate.is_finite() {
            return Err(KeyframeError::PlayerNotFinite { what: "rate" });
        }
        self.looped = looped;
        self.follow_range(wall);
        self.player.set_rate(rate, wall)?;
        if rate == 0.0 {
            self.player.pause(wall)
        } else {
            self.player.play(wall)
        }
    }

    /// Moves the animation time to `time`.
    pub(super) fn seek(&mut self, time: f64, wall: f64) -> Result<(), KeyframeError> {
        self.player.seek(time, wall)
    }

    /// The animation time at `wall`.
    pub(super) fn time(&self, wall: f64) -> f64 {
        self.player.time(wall)
    }

    /// The rate: 0 when paused.
    pub(super) fn rate(&self) -> f64 {
        if self.player.is_playing() {
            self.player.rate()
        } else {
            0.0
        }
    }

    /// Whether playing loops.
    pub(super) fn looped(&self) -> bool {
        self.looped
    }

    /// The animation time of the frame at `wall`; playing without a loop
    /// stops at the end of the range it has passed.
    pub(super) fn frame_time(&mut self, wall: f64) -> f64 {
        let time = self.player.time(wall);
        if self.loop_range().is_some() {
            return time;
        }
        let Some((start, end)) = self.range() else {
            return time;
        };
        let rate = self.player.rate();
        let stop_at = if rate > 0.0 && time >= end {
            Some(end)
        } else if rate < 0.0 && time <= start {
            Some(start)
        } else {
            None
        };
        match stop_at {
            Some(stop) => {
                // Both are finite: the player's time and a key time.
                let _ = self.player.seek(stop, wall);
                let _ = self.player.pause(wall);
                stop
            }
            None => time,
        }
    }

    /// Every track's node and sample at `time`.
    pub(super) fn samples(&self, time: f64) -> impl Iterator<Item = (NodeId, Sample)> + '_ {
        self.tracks
            .iter()
            .map(move |(&node, track)| (node, track.sample(time)))
    }

    /// The nodes with a track, in node order.
    pub(super) fn nodes(&self) -> impl Iterator<Item = NodeId> + '_ {
        self.tracks.keys().copied()
    }
}

impl Nodes {
    /// Applies every sample of `playback` at `time` (DOFs clamped into the
    /// joints' limits); returns the application's identifiers of the
    /// animated nodes, ascending.
    pub(super) fn apply_samples(&mut self, playback: &Playback, time: f64) -> Vec<i32> {
        let mut animated = Vec::new();
        for (node, sample) in playback.samples(time) {
            let applied = match sample {
                Sample::Scalar(value) => self
                    .hierarchy
                    .limits(node)
                    .and_then(|[low, high]| self.hierarchy.set_dof(node, value.clamp(low, high))),
                Sample::Free(transform) => {
                    let scalable = matches!(
                        self.hierarchy.kind(node),
                        Ok(NodeKind::Free { scalable: true })
                    );
                    let variable = if scalable {
                        Dit::scaled(transform.rotation, transform.translation, transform.scale)
                    } else {
                        Dit::rigid(transform.rotation, transform.translation)
                    };
                    self.hierarchy.set_free(node, variable)
                }
            };
            // Tracks are checked against their node's type when set and
            // forgotten with the node, and samples of finite keys are
            // finite: a refusal here changes nothing and is not the
            // application's doing.
            if applied.is_ok() {
                if let Some(&id) = self.ids.get(&node) {
                    animated.push(id);
                }
            }
        }
        animated.sort_unstable();
        animated
    }
}

impl Actor {
    /// Applies the playback operations (`node_keyframes_set`, `node_play`,
    /// `node_seek`, `inquire_node_animation`) and `subscribe_node_events`.
    pub(super) fn apply_playback(
        &mut self,
        session: SessionId,
        op: phigs_protocol::Operation,
    ) -> Result<Outcome, Failure> {
        use phigs_protocol::Operation;
        let wall = self.playback.wall();
        match op {
            Operation::NodeKeyframesSet { id, track } => {
                let node = self.nodes.node(id)?;
                let kind = self
                    .nodes
                    .hierarchy
                    .kind(node)
                    .map_err(|e| (ErrorCode::UNKNOWN_NODE, e.to_string()))?;
                let parsed = track_of(kind, &track)?;
                self.playback.set_track(node, parsed, wall);
                self.playback.keep_spec(node, track);
                self.nodes.edited.push(id);
            }
            Operation::NodePlay { rate, looped } => {
                self.playback
                    .play(rate, looped, wall)
                    .map_err(|e| bad_argument(e.to_string()))?;
            }
            Operation::NodeSeek { time } => {
                self.playback
                    .seek(time, wall)
                    .map_err(|e| bad_argument(e.to_string()))?;
                let time = self.playback.time(wall);
                let animated = self.nodes.apply_samples(&self.playback, time);
                self.nodes.edited.extend(animated);
            }
            Operation::InquireNodeAnimation => {
                let mut tracks: Vec<i32> = self
                    .playback
                    .nodes()
                    .filter_map(|node| self.nodes.ids.get(&node).copied())
                    .collect();
                tracks.sort_unstable();
                return Ok(Outcome::Reply(Reply::NodeAnimation {
                    time: self.playback.time(wall),
                    rate: self.playback.rate(),
                    looped: self.playback.looped(),
                    range: self.playback.range().map(|(start, end)| [start, end]),
                    tracks,
                }));
            }
            Operation::SubscribeNodeEvents { enabled } => {
                self.session_state(session).node_events = enabled;
            }
            other => {
                return Err(bad_argument(format!(
                    "{} is not a playback operation",
                    other.name()
                )))
            }
        }
        Ok(Outcome::Done)
    }

    /// One playback frame: applies the poses at the animation time now,
    /// redraws what shows them and tells subscribed sessions.
    pub(super) fn play_frame(&mut self) {
        let wall = self.playback.wall();
        let time = self.playback.frame_time(wall);
        let animated = self.nodes.apply_samples(&self.playback, time);
        if animated.is_empty() {
            return;
        }
        self.model_version = self.model_version.wrapping_add(1);
        self.refresh_windows();
        self.send_nodes_changed(None, animated);
    }

    /// Tells subscribed sessions about the nodes `session` edited in the
    /// batch just applied (none for an empty list).
    pub(super) fn flush_node_edits(&mut self, session: SessionId) {
        if self.nodes.edited.is_empty() {
            return;
        }
        let mut nodes = std::mem::take(&mut self.nodes.edited);
        nodes.sort_unstable();
        nodes.dedup();
        self.send_nodes_changed(Some(session), nodes);
    }

    /// Sends `Event::NodesChanged` to every subscribed session but `by`.
    fn send_nodes_changed(&self, by: Option<SessionId>, nodes: Vec<i32>) {
        for (&session, state) in &self.sessions {
            if !state.node_events || Some(session) == by {
                continue;
            }
            if let Some(outbound) = &state.outbound {
                outbound.send(ServerMessage::Event(Event::NodesChanged {
                    by,
                    nodes: nodes.clone(),
                }));
            }
        }
    }
}

/// The checked track of a node of type `kind` (`None` removes it): DOF
/// tracks for JOINTs (9104 otherwise), transform tracks for FREE nodes
/// (9105 otherwise), keys refused with 9005.
fn track_of(kind: &NodeKind, track: &KeyframeTrack) -> Result<Option<Track>, Failure> {
    match track {
        KeyframeTrack::None => Ok(None),
        KeyframeTrack::Dof { keys } => {
            if !matches!(kind, NodeKind::Joint { .. }) {
                return Err((
                    ErrorCode::NOT_A_JOINT,
                    "a DOF track needs a JOINT node".to_owned(),
                ));
            }
            let keys: Vec<Key<f64>> = keys
                .iter()
                .map(|key| Key {
                    time: key.time,
                    value: key.value,
                    tcb: tcb(&key.tcb),
                })
                .collect();
            ScalarTrack::new(&keys)
                .map(|track| Some(Track::Scalar(track)))
                .map_err(|e| bad_argument(e.to_string()))
        }
        KeyframeTrack::Free { keys } => {
            let NodeKind::Free { scalable } = *kind else {
                return Err((
                    ErrorCode::NOT_A_FREE_NODE,
                    "a transform track needs a FREE node".to_owned(),
                ));
            };
            let keys = keys
                .iter()
                .enumerate()
                .map(|(index, key)| {
                    Ok(Key {
                        time: key.time,
                        value: free_transform(&key.transform, scalable).ok_or_else(|| {
                            bad_argument(format!(
                                "key {index}'s transform is not {}",
                                if scalable {
                                    "a scale, rotation and translation"
                                } else {
                                    "rigid"
                                }
                            ))
                        })?,
                        tcb: tcb(&key.tcb),
                    })
                })
                .collect::<Result<Vec<_>, Failure>>()?;
            FreeTrack::new(&keys)
                .map(|track| Some(Track::Free(track)))
                .map_err(|e| bad_argument(e.to_string()))
        }
    }
}

/// The keyframe form of wire shape parameters.
fn tcb(spec: &TcbSpec) -> Tcb {
    Tcb {
        tension: spec.tension,
        continuity: spec.continuity,
        bias: spec.bias,
    }
}

/// The scale, rotation and translation of a FREE key's transform: a rigid
/// one for a rigid FREE; for a scalable one, any transform that is a scale
/// along the node's axes, then a rotation, then a translation. `None` for
/// anything else.
fn free_transform(transform: &Transform3, scalable: bool) -> Option<FreeTransform> {
    let m = DMat4::from_cols_array_2d(&transform.rows).transpose();
    if !scalable {
        return Dit::is_rigid_matrix(&m)
            .then(|| FreeTransform::rigid(DQuat::from_mat4(&m).normalize(), m.w_axis.truncate()));
    }
    if !m.is_finite() || m.row(3) != glam::DVec4::new(0.0, 0.0, 0.0, 1.0) {
        return None;
    }
    let (scale, rotation, translation) = m.to_scale_rotation_translation();
    let rebuilt = DMat4::from_scale_rotation_translation(scale, rotation, translation);
    let fits =
        (0..4).all(|c| (rebuilt.col(c) - m.col(c)).abs().max_element() <= DECOMPOSITION_TOLERANCE);
    (fits && scale.cmpne(DVec3::ZERO).all() && rotation.is_finite()).then_some(FreeTransform {
        translation,
        rotation,
        scale,
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use phigs_protocol::{DofKey, FreeKey};

    use super::*;

    fn dof_keys(keys: &[(f64, f64)]) -> KeyframeTrack {
        KeyframeTrack::Dof {
            keys: keys
                .iter()
                .map(|&(time, value)| DofKey {
                    time,
                    value,
                    tcb: TcbSpec::default(),
                })
                .collect(),
        }
    }

    fn joint() -> NodeKind {
        NodeKind::Joint {
            kind: crate::hierarchy::JointKind::Rotational,
            limits: [-1.0, 1.0],
        }
    }

    fn playback_with(track: KeyframeTrack) -> (Playback, NodeId) {
        let mut playback = Playback::default();
        playback.set_track(NodeId::WORLD, track_of(&joint(), &track).unwrap(), 0.0);
        (playback, NodeId::WORLD)
    }

    #[test]
    fn tracks_must_fit_their_node() {
        let keys = dof_keys(&[(0.0, 0.0)]);
        assert_eq!(
            track_of(&NodeKind::Free { scalable: false }, &keys)
                .unwrap_err()
                .0,
            ErrorCode::NOT_A_JOINT
        );
        let free = KeyframeTrack::Free {
            keys: vec![FreeKey {
                time: 0.0,
                transform: Transform3::IDENTITY,
                tcb: TcbSpec::default(),
            }],
        };
        assert_eq!(
            track_of(&joint(), &free).unwrap_err().0,
            ErrorCode::NOT_A_FREE_NODE
        );
        assert_eq!(
            track_of(&joint(), &dof_keys(&[(1.0, 0.0), (0.0, 0.0)]))
                .unwrap_err()
                .0,
            ErrorCode::BAD_ARGUMENT
        );
        assert_eq!(
            track_of(&joint(), &dof_keys(&[])).unwrap_err().0,
            ErrorCode::BAD_ARGUMENT
        );
        assert!(track_of(&joint(), &KeyframeTrack::None).unwrap().is_none());
    }

    #[test]
    fn a_rigid_free_key_must_be_rigid() {
        let mut scaled = Transform3::IDENTITY;
        scaled.rows[0][0] = 2.0;
        assert!(free_transform(&scaled, false).is_none());
        let decomposed = free_transform(&scaled, true).unwrap();
        assert_eq!(decomposed.scale, DVec3::new(2.0, 1.0, 1.0));
        // A shear is no scale, rotation and translation.
        let mut sheared = Transform3::IDENTITY;
        sheared.rows[0][1] = 0.5;
        assert!(free_transform(&sheared, true).is_none());
        let moved = free_transform(&Transform3::translation(1.0, 2.0, 3.0), false).unwrap();
        assert_eq!(moved.translation, DVec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn playing_without_a_loop_stops_at_the_end() {
        let (mut playback, _) = playback_with(dof_keys(&[(0.0, 0.0), (2.0, 1.0)]));
        playback.play(1.0, false, 10.0).unwrap();
        assert!(playback.frames_due());
        assert_eq!(playback.frame_time(11.5), 1.5);
        // 3 s after the start the time (3) has passed the end (2).
        assert_eq!(playback.frame_time(13.0), 2.0);
        assert!(!playback.frames_due());
        assert_eq!(playback.time(20.0), 2.0);
        assert_eq!(playback.rate(), 0.0);
    }

    #[test]
    fn playing_with_a_loop_wraps_over_the_range() {
        let (mut playback, _) = playback_with(dof_keys(&[(0.0, 0.0), (2.0, 1.0)]));
        playback.play(2.0, true, 0.0).unwrap();
        // 1.5 s at rate 2: time 3, wrapped into [0, 2): 1.
        assert_eq!(playback.frame_time(1.5), 1.0);
        assert!(playback.frames_due());
        assert_eq!(playback.rate(), 2.0);
        playback.play(0.0, true, 1.5).unwrap();
        assert!(!playback.frames_due());
        assert_eq!(playback.time(5.0), 1.0);
    }

    #[test]
    fn refused_settings_change_nothing() {
        let (mut playback, _) = playback_with(dof_keys(&[(0.0, 0.0), (2.0, 1.0)]));
        playback.seek(1.0, 0.0).unwrap();
        assert!(playback.play(f64::NAN, true, 0.0).is_err());
        assert!(playback.seek(f64::INFINITY, 0.0).is_err());
        assert!(!playback.looped());
        assert_eq!(playback.time(3.0), 1.0);
    }

    #[test]
    fn samples_follow_the_track() {
        let (playback, node) = playback_with(dof_keys(&[(0.0, 0.0), (2.0, 1.0)]));
        // Two Catmull-Rom keys: the end tangents are half the chord, 0.5
        // each; at s = 1/2, h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8, so
        // 0 + 0.5/8 + 1/2 - 0.5/8 = 0.5.
        let samples: Vec<_> = playback.samples(1.0).collect();
        assert_eq!(samples, vec![(node, Sample::Scalar(0.5))]);
        assert_eq!(playback.range(), Some((0.0, 2.0)));
    }
}
