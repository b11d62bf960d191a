//! Keyframe tracks (chapter section 4.5.3.1): a degree of freedom, or a
//! FREE node's transform, given by a few key values at key times and
//! interpolated between them by Kochanek-Bartels splines (Kochanek and
//! Bartels, "Interpolating splines with local tension, continuity, and bias
//! control", SIGGRAPH 1984), plus a [`Player`] that maps wall time to track
//! time. Pure data and maths: nothing here owns a clock or a thread.
//!
//! The interpolation, for keys `P_i` at times `t_i`:
//!
//! - Between keys `i` and `i + 1` the curve is the cubic Hermite segment
//!   `P(s) = h00(s) P_i + h10(s) D⁺_i + h01(s) P_{i+1} + h11(s) D⁻_{i+1}`
//!   with `s = (t - t_i) / (t_{i+1} - t_i)`, `h00 = 2s³ - 3s² + 1`,
//!   `h10 = s³ - 2s² + s`, `h01 = -2s³ + 3s²`, `h11 = s³ - s²`. Tangents are
//!   per segment (per unit of `s`), not per unit of time.
//! - With `(T, C, B)` the tension, continuity and bias of key `i`, and the
//!   chords `back = P_i - P_{i-1}` and `fwd = P_{i+1} - P_i`, the outgoing
//!   tangent is `D⁺_i = (1-T)(1+C)(1+B)/2 back + (1-T)(1-C)(1-B)/2 fwd` and
//!   the incoming one `D⁻_i = (1-T)(1-C)(1+B)/2 back + (1-T)(1+C)(1-B)/2 fwd`.
//!   `(0, 0, 0)` is the Catmull-Rom spline, tension 1 makes both tangents
//!   zero, continuity other than 0 makes them differ (a corner at -1), bias
//!   weights the previous (+1) or the next (-1) chord.
//! - Keys need not be evenly spaced. The formulas above assume intervals of
//!   equal length; for intervals `N⁻ = t_i - t_{i-1}` and
//!   `N⁺ = t_{i+1} - t_i` the tangents are adjusted as in section 4 of the
//!   paper: `D⁻_i` is multiplied by `2 N⁻ / (N⁻ + N⁺)` and `D⁺_i` by
//!   `2 N⁺ / (N⁻ + N⁺)`. The velocity in time then has no jump at a key when
//!   its continuity is 0: Catmull-Rom's becomes
//!   `(P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})` from both sides.
//! - The first and the last key have only one neighbour: the missing key is
//!   taken to be a copy of the end key at the same spacing as the existing
//!   neighbour, so its chord is zero and no time adjustment applies. Under
//!   Catmull-Rom the end tangent is half the end chord.
//! - Before the first key the track holds the first value, after the last
//!   the last; a NaN time reads as before the first key. At a key's time the
//!   sample is that key's value exactly.
//!
//! A FREE track interpolates translation and scale as vectors with the
//! formulas above and the rotation by quaternions, in the slerp-based
//! Bézier form of the same spline (Shoemake, "Animating rotation with
//! quaternion curves", SIGGRAPH 1985): chords are the rotation vectors
//! `log(q_{i-1}⁻¹ q_i)` and `log(q_i⁻¹ q_{i+1})` (the shorter way round),
//! combined into tangents `D⁺_i`, `D⁻_i` exactly as above; the segment from
//! `q_i` to `q_{i+1}` is the cubic Bézier curve with inner control points
//! `q_i exp(D⁺_i / 3)` and `q_{i+1} exp(-D⁻_{i+1} / 3)` (the quaternion
//! form of the Hermite-to-Bézier relation), evaluated by De Casteljau's
//! construction with slerp. For rotations about one fixed axis this is the
//! scalar spline of the angle, exactly. This form was chosen over squad
//! because it keeps the Hermite meaning of the tangents (squad's inner
//! quadrangle points are a different, symmetric approximation) and needs
//! nothing beyond slerp.

use std::ops::{Add, Mul, Sub};

use glam::{DQuat, DVec3};

/// Why a track, a key or a player setting is refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KeyframeError {
    /// A track needs at least one key.
    #[error("a track needs at least one key")]
    NoKeys,
    /// Key times must increase strictly.
    #[error("key {index} is at time {time}, not after the previous key's time {previous}")]
    TimesNotIncreasing {
        /// The key that is not after its predecessor.
        index: usize,
        /// The predecessor's time.
        previous: f64,
        /// This key's time.
        time: f64,
    },
    /// A key's time, value or parameters are not finite numbers.
    #[error("key {index} has a number that is not finite")]
    NotFinite {
        /// The offending key.
        index: usize,
    },
    /// Tension, continuity and bias must lie in [-1, 1].
    #[error("key {index} has a tension, continuity or bias outside [-1, 1]")]
    TcbOutOfRange {
        /// The offending key.
        index: usize,
    },
    /// A rotation key is the zero quaternion, which is no rotation.
    #[error("key {index} has a zero quaternion as its rotation")]
    ZeroRotation {
        /// The offending key.
        index: usize,
    },
    /// A player's rate, time or loop bounds are not finite.
    #[error("the player's {what} is not a finite number")]
    PlayerNotFinite {
        /// Which setting.
        what: &'static str,
    },
    /// A loop must end after it starts.
    #[error("the loop [{start}, {end}] does not end after it starts")]
    EmptyLoop {
        /// Loop start.
        start: f64,
        /// Loop end.
        end: f64,
    },
}

/// The Kochanek-Bartels shape parameters of one key, each in [-1, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tcb {
    /// 1 flattens the curve at the key (zero tangents), -1 slackens it.
    pub tension: f64,
    /// 0 keeps the velocity continuous; -1 makes a corner.
    pub continuity: f64,
    /// +1 follows the previous chord, -1 the next one.
    pub bias: f64,
}

impl Tcb {
    /// `(0, 0, 0)`: the Catmull-Rom spline.
    pub const CATMULL_ROM: Self = Self {
        tension: 0.0,
        continuity: 0.0,
        bias: 0.0,
    };

    fn is_finite(&self) -> bool {
        self.tension.is_finite() && self.continuity.is_finite() && self.bias.is_finite()
    }

    fn in_range(&self) -> bool {
        [self.tension, self.continuity, self.bias]
            .iter()
            .all(|p| (-1.0..=1.0).contains(p))
    }

    /// The tangents at a key from its chords, `back` and `fwd`, each
    /// already scaled by its time adjustment factor.
    fn tangents<V: Vector>(&self, back: V, back_scale: f64, fwd: V, fwd_scale: f64) -> Tangents<V> {
        let Tcb {
            tension: t,
            continuity: c,
            bias: b,
        } = *self;
        let k = (1.0 - t) / 2.0;
        let outgoing =
            (back * ((1.0 + c) * (1.0 + b) * k) + fwd * ((1.0 - c) * (1.0 - b) * k)) * fwd_scale;
        let incoming =
            (back * ((1.0 - c) * (1.0 + b) * k) + fwd * ((1.0 + c) * (1.0 - b) * k)) * back_scale;
        Tangents { incoming, outgoing }
    }
}

/// One key: a value at a time, with its shape parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key<V> {
    /// The key time.
    pub time: f64,
    /// The value the track has at `time`.
    pub value: V,
    /// How the curve passes through the key.
    pub tcb: Tcb,
}

impl<V> Key<V> {
    /// A Catmull-Rom key.
    pub fn new(time: f64, value: V) -> Self {
        Self {
            time,
            value,
            tcb: Tcb::CATMULL_ROM,
        }
    }
}

/// The tangents of a key after time adjustment, per unit of the segment
/// parameter `s`: `incoming` ends the segment before the key, `outgoing`
/// starts the one after it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangents<V> {
    /// The tangent arriving at the key.
    pub incoming: V,
    /// The tangent leaving the key.
    pub outgoing: V,
}

/// What the tangent formulas need of a value: a vector space over `f64`.
trait Vector: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {}

impl<V: Copy + Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>> Vector for V {}

/// Where a time falls among the key times.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    /// At key `i`, or clamped to it.
    Key(usize),
    /// Within segment `i` (from key `i` to key `i + 1`), at parameter `s`
    /// strictly between 0 and 1.
    Segment(usize, f64),
}

fn place(times: &[f64], t: f64) -> Place {
    let last = times.len() - 1;
    if t.is_nan() || t <= times[0] {
        return Place::Key(0);
    }
    if t >= times[last] {
        return Place::Key(last);
    }
    // The first key after t; 1 <= after <= last since times[0] < t < times[last].
    let after = times.partition_point(|&key| key <= t);
    let before = after - 1;
    if times[before] == t {
        return Place::Key(before);
    }
    let s = (t - times[before]) / (times[after] - times[before]);
    Place::Segment(before, s)
}

/// Checks key times (finite, strictly increasing) and the shape parameters.
fn check_keys<V>(keys: &[Key<V>], value_finite: impl Fn(&V) -> bool) -> Result<(), KeyframeError> {
    if keys.is_empty() {
        return Err(KeyframeError::NoKeys);
    }
    for (index, key) in keys.iter().enumerate() {
        if !key.time.is_finite() || !key.tcb.is_finite() || !value_finite(&key.value) {
            return Err(KeyframeError::NotFinite { index });
        }
        if !key.tcb.in_range() {
            return Err(KeyframeError::TcbOutOfRange { index });
        }
        if index > 0 {
            let previous = keys[index - 1].time;
            if key.time <= previous {
                return Err(KeyframeError::TimesNotIncreasing {
                    index,
                    previous,
                    time: key.time,
                });
            }
        }
    }
    Ok(())
}

/// The time-adjusted tangents of every key, from the chords between keys
/// (`chords[i]` goes from key `i` to key `i + 1`).
fn all_tangents<V: Vector>(times: &[f64], tcbs: &[Tcb], chords: &[V], zero: V) -> Vec<Tangents<V>> {
    let n = times.len();
    (0..n)
        .map(|i| {
            let back = if i > 0 { chords[i - 1] } else { zero };
            let fwd = if i + 1 < n { chords[i] } else { zero };
            let (back_scale, fwd_scale) = if i > 0 && i + 1 < n {
                let before = times[i] - times[i - 1];
                let after = times[i + 1] - times[i];
                let sum = before + after;
                (2.0 * before / sum, 2.0 * after / sum)
            } else {
                (1.0, 1.0)
            };
            tcbs[i].tangents(back, back_scale, fwd, fwd_scale)
        })
        .collect()
}

/// The Hermite basis at `s`: the weights of `P_i`, `D⁺_i`, `P_{i+1}`, `D⁻_{i+1}`.
fn hermite(s: f64) -> [f64; 4] {
    let s2 = s * s;
    let s3 = s2 * s;
    [
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    ]
}

fn hermite_segment<V: Vector>(p0: V, d0: V, p1: V, d1: V, s: f64) -> V {
    let [h00, h10, h01, h11] = hermite(s);
    p0 * h00 + d0 * h10 + p1 * h01 + d1 * h11
}

/// The keys' times and shape parameters, split out.
fn times_and_tcbs<V>(keys: &[Key<V>]) -> (Vec<f64>, Vec<Tcb>) {
    keys.iter().map(|key| (key.time, key.tcb)).unzip()
}

/// A Kochanek-Bartels track of one scalar, such as a JOINT's degree of
/// freedom.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarTrack {
    times: Vec<f64>,
    values: Vec<f64>,
    tangents: Vec<Tangents<f64>>,
}

impl ScalarTrack {
    /// A track through `keys`, which must be non-empty, finite, strictly
    /// increasing in time and have their shape parameters in [-1, 1].
    pub fn new(keys: &[Key<f64>]) -> Result<Self, KeyframeError> {
        check_keys(keys, |value| value.is_finite())?;
        let (times, tcbs) = times_and_tcbs(keys);
        let values: Vec<f64> = keys.iter().map(|key| key.value).collect();
        let chords: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
        let tangents = all_tangents(&times, &tcbs, &chords, 0.0);
        Ok(Self {
            times,
            values,
            tangents,
        })
    }

    /// The key times, in increasing order.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The tangents of key `index`, or `None` beyond the keys.
    pub fn tangents(&self, index: usize) -> Option<Tangents<f64>> {
        self.tangents.get(index).copied()
    }

    /// The value at time `t`.
    pub fn sample(&self, t: f64) -> f64 {
        match place(&self.times, t) {
            Place::Key(i) => self.values[i],
            Place::Segment(i, s) => hermite_segment(
                self.values[i],
                self.tangents[i].outgoing,
                self.values[i + 1],
                self.tangents[i + 1].incoming,
                s,
            ),
        }
    }
}

/// A FREE node's variable transform: scale, then rotation, then
/// translation (`father_from_node = T R S`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeTransform {
    /// The translation.
    pub translation: DVec3,
    /// The rotation, a unit quaternion.
    pub rotation: DQuat,
    /// The scale along the node's axes; `DVec3::ONE` for a rigid FREE.
    pub scale: DVec3,
}

impl FreeTransform {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        translation: DVec3::ZERO,
        rotation: DQuat::IDENTITY,
        scale: DVec3::ONE,
    };

    /// A rigid transform.
    pub fn rigid(rotation: DQuat, translation: DVec3) -> Self {
        Self {
            translation,
            rotation,
            scale: DVec3::ONE,
        }
    }
}

/// The rotation vector (axis times angle, radians) of the unit quaternion
/// `q`, taken the shorter way round.
fn rotation_log(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let v = q.xyz();
    let sine = v.length();
    if sine == 0.0 {
        return DVec3::ZERO;
    }
    v * (2.0 * sine.atan2(q.w) / sine)
}

/// The unit quaternion of the rotation vector `v`.
fn rotation_exp(v: DVec3) -> DQuat {
    let angle = v.length();
    if angle == 0.0 {
        return DQuat::IDENTITY;
    }
    let half = angle / 2.0;
    let axis = v * (half.sin() / angle);
    DQuat::from_xyzw(axis.x, axis.y, axis.z, half.cos())
}

/// Spherical interpolation from `a` (at 0) to `b` (at 1) the shorter way.
fn slerp(a: DQuat, b: DQuat, s: f64) -> DQuat {
    a * rotation_exp(rotation_log(a.conjugate() * b) * s)
}

/// A Kochanek-Bartels track of a FREE node's transform (see the module
/// documentation for the rotation).
#[derive(Clone, Debug, PartialEq)]
pub struct FreeTrack {
    times: Vec<f64>,
    values: Vec<FreeTransform>,
    translation_tangents: Vec<Tangents<DVec3>>,
    scale_tangents: Vec<Tangents<DVec3>>,
    /// The two inner Bézier control points of each segment's rotation.
    rotation_controls: Vec<[DQuat; 2]>,
}

impl FreeTrack {
    /// A track through `keys`, checked as for [`ScalarTrack::new`]; rotations
    /// must be non-zero quaternions. They are normalised, and each negated
    /// where needed to lie in the same hemisphere as the one before (a
    /// quaternion and its negation are the same rotation).
    pub fn new(keys: &[Key<FreeTransform>]) -> Result<Self, KeyframeError> {
        check_keys(keys, |value| {
            value.translation.is_finite() && value.rotation.is_finite() && value.scale.is_finite()
        })?;
        let mut values = Vec::with_capacity(keys.len());
        for (index, key) in keys.iter().enumerate() {
            let length = key.value.rotation.length();
            if length == 0.0 {
                return Err(KeyframeError::ZeroRotation { index });
            }
            if !length.is_finite() {
                return Err(KeyframeError::NotFinite { index });
            }
            let mut rotation = key.value.rotation / length;
            if let Some(previous) = values.last().map(|v: &FreeTransform| v.rotation) {
                if previous.dot(rotation) < 0.0 {
                    rotation = -rotation;
                }
            }
            values.push(FreeTransform {
                rotation,
                ..key.value
            });
        }
        let (times, tcbs) = times_and_tcbs(keys);
        let chords = |part: fn(&FreeTransform) -> DVec3| -> Vec<DVec3> {
            values
                .windows(2)
                .map(|w| part(&w[1]) - part(&w[0]))
                .collect()
        };
        let translation_tangents =
            all_tangents(&times, &tcbs, &chords(|v| v.translation), DVec3::ZERO);
        let scale_tangents = all_tangents(&times, &tcbs, &chords(|v| v.scale), DVec3::ZERO);
        let rotation_chords: Vec<DVec3> = values
            .windows(2)
            .map(|w| rotation_log(w[0].rotation.conjugate() * w[1].rotation))
            .collect();
        let rotation_tangents = all_tangents(&times, &tcbs, &rotation_chords, DVec3::ZERO);
        let rotation_controls = values
            .windows(2)
            .zip(rotation_tangents.windows(2))
            .map(|(v, d)| {
                [
                    v[0].rotation * rotation_exp(d[0].outgoing / 3.0),
                    v[1].rotation * rotation_exp(-d[1].incoming / 3.0),
                ]
            })
            .collect();
        Ok(Self {
            times,
            values,
            translation_tangents,
            scale_tangents,
            rotation_controls,
        })
    }

    /// The key times, in increasing order.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The transform at time `t`.
    pub fn sample(&self, t: f64) -> FreeTransform {
        let (i, s) = match place(&self.times, t) {
            Place::Key(i) => return self.values[i],
            Place::Segment(i, s) => (i, s),
        };
        let (from, to) = (&self.values[i], &self.values[i + 1]);
        let vector = |tangents: &[Tangents<DVec3>], part: fn(&FreeTransform) -> DVec3| {
            hermite_segment(
                part(from),
                tangents[i].outgoing,
                part(to),
                tangents[i + 1].incoming,
                s,
            )
        };
        let [a, b] = self.rotation_controls[i];
        let level1 = [
            slerp(from.rotation, a, s),
            slerp(a, b, s),
            slerp(b, to.rotation, s),
        ];
        let level2 = [
            slerp(level1[0], level1[1], s),
            slerp(level1[1], level1[2], s),
        ];
        FreeTransform {
            translation: vector(&self.translation_tangents, |v| v.translation),
            rotation: slerp(level2[0], level2[1], s).normalize(),
            scale: vector(&self.scale_tangents, |v| v.scale),
        }
    }
}

/// A track of either kind.
#[derive(Clone, Debug, PartialEq)]
pub enum Track {
    /// One degree of freedom.
    Scalar(ScalarTrack),
    /// A FREE transform.
    Free(FreeTrack),
}

/// A track's value at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sample {
    /// A degree of freedom's value.
    Scalar(f64),
    /// A FREE transform.
    Free(FreeTransform),
}

impl Track {
    /// The value at time `t`.
    pub fn sample(&self, t: f64) -> Sample {
        match self {
            Track::Scalar(track) => Sample::Scalar(track.sample(t)),
            Track::Free(track) => Sample::Free(track.sample(t)),
        }
    }

    /// The key times, in increasing order.
    pub fn times(&self) -> &[f64] {
        match self {
            Track::Scalar(track) => track.times(),
            Track::Free(track) => track.times(),
        }
    }
}

/// The earliest first key and the latest last key of `tracks`, or `None`
/// without tracks.
pub fn time_range<'a>(tracks: impl IntoIterator<Item = &'a Track>) -> Option<(f64, f64)> {
    tracks.into_iter().fold(None, |range, track| {
        // Every track has at least one key (its constructors refuse none).
        let times = track.times();
        let (first, last) = (times[0], times[times.len() - 1]);
        Some(range.map_or((first, last), |(start, end): (f64, f64)| {
            (start.min(first), end.max(last))
        }))
    })
}

/// Many tracks, each driving a target (for instance a node id).
#[derive(Clone, Debug, PartialEq)]
pub struct Animation<Target> {
    tracks: Vec<(Target, Track)>,
}

impl<Target> Default for Animation<Target> {
    fn default() -> Self {
        Self { tracks: Vec::new() }
    }
}

impl<Target: Copy> Animation<Target> {
    /// An animation with no tracks.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `track` for `target`.
    pub fn add(&mut self, target: Target, track: Track) {
        self.tracks.push((target, track));
    }

    /// The tracks and their targets, in the order added.
    pub fn tracks(&self) -> &[(Target, Track)] {
        &self.tracks
    }

    /// The earliest first key and the latest last key of all the tracks,
    /// or `None` without tracks.
    pub fn time_range(&self) -> Option<(f64, f64)> {
        time_range(self.tracks.iter().map(|(_, track)| track))
    }

    /// Every track's value at time `t`, with its target, in the order added.
    pub fn sample_all(&self, t: f64) -> Vec<(Target, Sample)> {
        let mut out = Vec::with_capacity(self.tracks.len());
        self.sample_all_into(t, &mut out);
        out
    }

    /// [`sample_all`](Self::sample_all) into `out`, which is cleared first.
    pub fn sample_all_into(&self, t: f64, out: &mut Vec<(Target, Sample)>) {
        out.clear();
        out.extend(
            self.tracks
                .iter()
                .map(|(target, track)| (*target, track.sample(t))),
        );
    }
}

/// Maps wall time (seconds, from the caller's clock) to track time: while
/// playing, track time advances at `rate` track seconds per wall second
/// (negative plays backwards, 0 holds); paused, it stays where it is.
/// `seek` scrubs to a track time. With a loop set, track time wraps into
/// `[start, end)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Player {
    rate: f64,
    playing: bool,
    /// Track time (before wrapping) at `anchor_wall`.
    anchor_track: f64,
    anchor_wall: f64,
    looped: Option<(f64, f64)>,
}

fn finite(value: f64, what: &'static str) -> Result<f64, KeyframeError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(KeyframeError::PlayerNotFinite { what })
    }
}

impl Player {
    /// A paused player at track time `start`, playing at `rate` once started.
    pub fn new(start: f64, rate: f64) -> Result<Self, KeyframeError> {
        Ok(Self {
            rate: finite(rate, "rate")?,
            playing: false,
            anchor_track: finite(start, "track time")?,
            anchor_wall: 0.0,
            looped: None,
        })
    }

    /// Whether the player is playing.
    pub fn is_playing(&self) -> bool {
        self.playing
    }

    /// The rate in track seconds per wall second.
    pub fn rate(&self) -> f64 {
        self.rate
    }

    fn unwrapped(&self, wall: f64) -> f64 {
        if self.playing {
            self.anchor_track + (wall - self.anchor_wall) * self.rate
        } else {
            self.anchor_track
        }
    }

    fn wrap(&self, track: f64) -> f64 {
        match self.looped {
            Some((start, end)) => start + (track - start).rem_euclid(end - start),
            None => track,
        }
    }

    /// Restarts the mapping at `wall` from the present track time.
    fn reanchor(&mut self, wall: f64) {
        self.anchor_track = self.wrap(self.unwrapped(wall));
        self.anchor_wall = wall;
    }

    /// The track time at wall time `wall`.
    pub fn time(&self, wall: f64) -> f64 {
        self.wrap(self.unwrapped(wall))
    }

    /// Starts (or resumes) playing at wall time `wall`.
    pub fn play(&mut self, wall: f64) -> Result<(), KeyframeError> {
        let wall = finite(wall, "wall time")?;
        self.reanchor(wall);
        self.playing = true;
        Ok(())
    }

    /// Pauses at wall time `wall`, holding the track time reached.
    pub fn pause(&mut self, wall: f64) -> Result<(), KeyframeError> {
        let wall = finite(wall, "wall time")?;
        self.reanchor(wall);
        self.playing = false;
        Ok(())
    }

    /// Scrubs: the track time becomes `track` at wall time `wall`, and
    /// playing (if it is) goes on from there.
    pub fn seek(&mut self, track: f64, wall: f64) -> Result<(), KeyframeError> {
        let track = finite(track, "track time")?;
        let wall = finite(wall, "wall time")?;
        self.anchor_track = self.wrap(track);
        self.anchor_wall = wall;
        Ok(())
    }

    /// Changes the rate from wall time `wall` on; the track time does not
    /// jump.
    pub fn set_rate(&mut self, rate: f64, wall: f64) -> Result<(), KeyframeError> {
        let rate = finite(rate, "rate")?;
        let wall = finite(wall, "wall time")?;
        self.reanchor(wall);
        self.rate = rate;
        Ok(())
    }

    /// Loops track time over `[start, end)` (`None`: no loop) from wall
    /// time `wall` on; the present track time is wrapped into the loop.
    pub fn set_loop(&mut self, looped: Option<(f64, f64)>, wall: f64) -> Result<(), KeyframeError> {
        let wall = finite(wall, "wall time")?;
        if let Some((start, end)) = looped {
            finite(start, "loop start")?;
            finite(end, "loop end")?;
            if end <= start {
                return Err(KeyframeError::EmptyLoop { start, end });
            }
        }
        self.reanchor(wall);
        self.looped = looped;
        self.anchor_track = self.wrap(self.anchor_track);
        Ok(())
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use std::f64::consts::FRAC_PI_2;

    use super::*;

    fn close(actual: f64, expected: f64) {
        assert!(
            (actual - expected).abs() < 1e-12,
            "{actual} is not {expected}"
        );
    }

    /// Catmull-Rom keys at times 0, 1, 2, 3.
    fn track(values: [f64; 4]) -> ScalarTrack {
        let keys: Vec<_> = (0..4).map(|i| Key::new(i as f64, values[i])).collect();
        ScalarTrack::new(&keys).unwrap()
    }

    fn shaped(values: [f64; 4], index: usize, tcb: Tcb) -> ScalarTrack {
        let mut keys: Vec<_> = (0..4).map(|i| Key::new(i as f64, values[i])).collect();
        keys[index].tcb = tcb;
        ScalarTrack::new(&keys).unwrap()
    }

    #[test]
    fn catmull_rom_at_one_and_a_half() {
        // Segment 1 -> 2 of 0, 1, 0, 1: D+_1 = (P2 - P0) / 2 = 0 and
        // D-_2 = (P3 - P1) / 2 = 0, so at s = 1/2 the value is
        // h00 P1 + h01 P2 = 1/2 * 1 + 1/2 * 0 = 0.5. The Catmull-Rom matrix
        // form gives 1 - 3 s^2 + 2 s^3 on this segment: 0.5 at s = 1/2 and
        // 1 - 3/16 + 2/64 = 0.84375 at s = 1/4.
        let track = track([0.0, 1.0, 0.0, 1.0]);
        close(track.sample(1.5), 0.5);
        close(track.sample(1.25), 0.84375);
    }

    #[test]
    fn catmull_rom_with_non_zero_tangents() {
        // 0, 1, 3, 2: D+_1 = (3 - 0) / 2 = 1.5, D-_2 = (2 - 1) / 2 = 0.5; at
        // s = 1/2, h = (1/2, 1/8, 1/2, -1/8):
        // 0.5 + 0.1875 + 1.5 - 0.0625 = 2.125, which the matrix form
        // (2 P1 + (P2 - P0) s + (2P0 - 5P1 + 4P2 - P3) s^2
        //  + (-P0 + 3P1 - 3P2 + P3) s^3) / 2 = (2 + 1.5 + 1.25 - 0.5) / 2
        // agrees with.
        let track = track([0.0, 1.0, 3.0, 2.0]);
        close(track.sample(1.5), 2.125);
        let tangents = track.tangents(1).unwrap();
        close(tangents.incoming, 1.5);
        close(tangents.outgoing, 1.5);
    }

    #[test]
    fn end_keys_copy_themselves_as_the_missing_neighbour() {
        // Segment 0 -> 1 of 0, 1, 0, 1: D+_0 = (P1 - P0) / 2 = 0.5 (the
        // missing key before 0 is a copy of key 0), D-_1 = (P2 - P0) / 2 = 0;
        // at s = 1/2: 0 + 0.5 / 8 + 0.5 * 1 - 0 = 0.5625.
        let track = track([0.0, 1.0, 0.0, 1.0]);
        close(track.sample(0.5), 0.5625);
        close(track.tangents(0).unwrap().outgoing, 0.5);
        close(track.tangents(3).unwrap().incoming, 0.5);
    }

    #[test]
    fn tension_one_makes_zero_tangents() {
        let tense = Tcb {
            tension: 1.0,
            ..Tcb::CATMULL_ROM
        };
        let track = shaped([0.0, 1.0, 3.0, 2.0], 1, tense);
        assert_eq!(
            track.tangents(1),
            Some(Tangents {
                incoming: 0.0,
                outgoing: 0.0
            })
        );
        // Segment 1 -> 2 at s = 1/4: D+_1 = 0, D-_2 = 0.5; h = (0.84375,
        // 0.140625, 0.15625, -0.046875): 0.84375 + 0.46875 - 0.0234375.
        close(track.sample(1.25), 1.2890625);
    }

    #[test]
    fn continuity_splits_the_tangents() {
        // Key 1 of 0, 1, 3, 2 with C = 1/2; back = 1, fwd = 2:
        // D+ = (1.5)(1)/2 * 1 + (0.5)(1)/2 * 2 = 0.75 + 0.5 = 1.25,
        // D- = (0.5)(1)/2 * 1 + (1.5)(1)/2 * 2 = 0.25 + 1.5 = 1.75.
        let track = shaped(
            [0.0, 1.0, 3.0, 2.0],
            1,
            Tcb {
                continuity: 0.5,
                ..Tcb::CATMULL_ROM
            },
        );
        let tangents = track.tangents(1).unwrap();
        close(tangents.outgoing, 1.25);
        close(tangents.incoming, 1.75);
        // A corner at C = -1: each tangent is its own chord.
        let corner = shaped(
            [0.0, 1.0, 3.0, 2.0],
            1,
            Tcb {
                continuity: -1.0,
                ..Tcb::CATMULL_ROM
            },
        );
        let tangents = corner.tangents(1).unwrap();
        close(tangents.incoming, 1.0);
        close(tangents.outgoing, 2.0);
    }

    #[test]
    fn bias_weights_one_chord() {
        // Key 1 of 0, 1, 3, 2 with B = 1/2: both tangents are
        // (1.5)/2 * 1 + (0.5)/2 * 2 = 1.25; B = 1 takes the previous chord, 1,
        // and B = -1 the next one, 2.
        for (bias, expected) in [(0.5, 1.25), (1.0, 1.0), (-1.0, 2.0)] {
            let track = shaped(
                [0.0, 1.0, 3.0, 2.0],
                1,
                Tcb {
                    bias,
                    ..Tcb::CATMULL_ROM
                },
            );
            let tangents = track.tangents(1).unwrap();
            close(tangents.incoming, expected);
            close(tangents.outgoing, expected);
        }
    }

    #[test]
    fn uneven_spacing_adjusts_tangents() {
        // Keys 0, 1, 5 at times 0, 1, 3: the even-spacing tangent at key 1 is
        // (5 - 0) / 2 = 2.5; N- = 1, N+ = 2, so D- = 2.5 * 2/3 = 5/3 and
        // D+ = 2.5 * 4/3 = 10/3: 5/3 per unit of time on both sides, the
        // chord slope (5 - 0) / 3.
        let keys = [Key::new(0.0, 0.0), Key::new(1.0, 1.0), Key::new(3.0, 5.0)];
        let track = ScalarTrack::new(&keys).unwrap();
        let tangents = track.tangents(1).unwrap();
        close(tangents.incoming, 5.0 / 3.0);
        close(tangents.outgoing, 10.0 / 3.0);
        // Segment 1 -> 2 at t = 2 (s = 1/2): D-_2 = (5 - 1) / 2 = 2;
        // 1/2 + (10/3) / 8 + 5/2 - 2/8 = 19/6.
        close(track.sample(2.0), 19.0 / 6.0);
        // The velocity has no jump at key 1.
        let h = 1e-6;
        let before = (track.sample(1.0) - track.sample(1.0 - h)) / h;
        let after = (track.sample(1.0 + h) - track.sample(1.0)) / h;
        assert!((before - 5.0 / 3.0).abs() < 1e-4, "{before}");
        assert!((after - 5.0 / 3.0).abs() < 1e-4, "{after}");
    }

    #[test]
    fn sampling_clamps_outside_the_keys() {
        let track = track([4.0, 1.0, 0.0, 7.0]);
        assert_eq!(track.sample(-10.0), 4.0);
        assert_eq!(track.sample(f64::NEG_INFINITY), 4.0);
        assert_eq!(track.sample(f64::NAN), 4.0);
        assert_eq!(track.sample(3.5), 7.0);
        assert_eq!(track.sample(f64::INFINITY), 7.0);
        assert_eq!(track.sample(2.0), 0.0);
    }

    #[test]
    fn one_key_is_constant() {
        let track = ScalarTrack::new(&[Key::new(2.0, 0.25)]).unwrap();
        assert_eq!(track.sample(0.0), 0.25);
        assert_eq!(track.sample(2.0), 0.25);
        assert_eq!(track.sample(9.0), 0.25);
    }

    #[test]
    fn bad_keys_are_refused() {
        assert_eq!(ScalarTrack::new(&[]), Err(KeyframeError::NoKeys));
        assert_eq!(
            ScalarTrack::new(&[Key::new(0.0, 0.0), Key::new(1.0, 0.0), Key::new(1.0, 2.0)]),
            Err(KeyframeError::TimesNotIncreasing {
                index: 2,
                previous: 1.0,
                time: 1.0
            })
        );
        assert!(matches!(
            ScalarTrack::new(&[Key::new(1.0, 0.0), Key::new(0.5, 0.0)]),
            Err(KeyframeError::TimesNotIncreasing { index: 1, .. })
        ));
        assert_eq!(
            ScalarTrack::new(&[Key::new(0.0, 0.0), Key::new(f64::NAN, 0.0)]),
            Err(KeyframeError::NotFinite { index: 1 })
        );
        assert_eq!(
            ScalarTrack::new(&[Key::new(0.0, f64::INFINITY)]),
            Err(KeyframeError::NotFinite { index: 0 })
        );
        let mut key = Key::new(0.0, 0.0);
        key.tcb.bias = 1.5;
        assert_eq!(
            ScalarTrack::new(&[key]),
            Err(KeyframeError::TcbOutOfRange { index: 0 })
        );
        let zero = Key::new(
            0.0,
            FreeTransform {
                rotation: DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0),
                ..FreeTransform::IDENTITY
            },
        );
        assert_eq!(
            FreeTrack::new(&[zero]),
            Err(KeyframeError::ZeroRotation { index: 0 })
        );
        let huge = Key::new(
            0.0,
            FreeTransform {
                rotation: DQuat::from_xyzw(1e200, 0.0, 0.0, 1e200),
                ..FreeTransform::IDENTITY
            },
        );
        assert_eq!(
            FreeTrack::new(&[Key::new(-1.0, FreeTransform::IDENTITY), huge]),
            Err(KeyframeError::NotFinite { index: 1 })
        );
    }

    fn about_z(angle: f64, translation: DVec3) -> FreeTransform {
        FreeTransform::rigid(DQuat::from_rotation_z(angle), translation)
    }

    fn angle_about_z(q: DQuat) -> f64 {
        let q = if q.w < 0.0 { -q } else { q };
        assert!(q.x.abs() < 1e-12 && q.y.abs() < 1e-12, "{q:?}");
        2.0 * q.z.atan2(q.w)
    }

    #[test]
    fn free_track_about_one_axis_is_the_scalar_spline() {
        // Angles 0, 1, 3, 2 (radians, about z) and translations along x by
        // the same numbers: both follow the scalar curve, 2.125 at t = 1.5
        // and 0.5625 at t = 0.5 (see the tests above for the arithmetic).
        let values = [0.0, 1.0, 3.0, 2.0];
        let keys: Vec<_> = (0..4)
            .map(|i| Key::new(i as f64, about_z(values[i], DVec3::X * values[i])))
            .collect();
        let track = FreeTrack::new(&keys).unwrap();
        let scalar = self::track(values);
        for t in [0.5, 1.5, 1.25, 2.75] {
            let sample = track.sample(t);
            assert!((angle_about_z(sample.rotation) - scalar.sample(t)).abs() < 1e-12);
            assert!((sample.translation - DVec3::X * scalar.sample(t)).length() < 1e-12);
            assert_eq!(sample.scale, DVec3::ONE);
        }
        close(angle_about_z(track.sample(1.5).rotation), 2.125);
    }

    #[test]
    fn tense_rotation_eases_along_the_great_circle() {
        // Two keys with tension 1: zero tangents, control points at the keys,
        // so the Bézier weights are 0, 0, 1, 1 and the rotation is
        // slerp(q0, q1, 3 s^2 - 2 s^3): at s = 1/4, 3/16 - 2/64 = 0.15625 of
        // the 90 degrees about x.
        let tense = Tcb {
            tension: 1.0,
            ..Tcb::CATMULL_ROM
        };
        let keys = [
            Key {
                tcb: tense,
                ..Key::new(0.0, FreeTransform::IDENTITY)
            },
            Key {
                tcb: tense,
                ..Key::new(
                    4.0,
                    FreeTransform::rigid(DQuat::from_rotation_x(FRAC_PI_2), DVec3::ZERO),
                )
            },
        ];
        let track = FreeTrack::new(&keys).unwrap();
        let expected = DQuat::from_rotation_x(FRAC_PI_2 * 0.15625);
        let sample = track.sample(1.0).rotation;
        assert!(sample.dot(expected).abs() > 1.0 - 1e-15, "{sample:?}");
    }

    #[test]
    fn free_track_passes_through_general_keys_and_stays_unit() {
        let keys = [
            Key::new(0.0, FreeTransform::IDENTITY),
            Key::new(
                0.5,
                FreeTransform {
                    translation: DVec3::new(1.0, 2.0, 3.0),
                    rotation: DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.2, 2.0),
                    scale: DVec3::new(1.0, 2.0, 0.5),
                },
            ),
            Key::new(
                2.0,
                FreeTransform::rigid(-DQuat::from_rotation_y(2.5), DVec3::Y),
            ),
        ];
        let track = FreeTrack::new(&keys).unwrap();
        for key in &keys {
            let sample = track.sample(key.time);
            assert_eq!(sample.translation, key.value.translation);
            assert_eq!(sample.scale, key.value.scale);
            assert!(sample.rotation.dot(key.value.rotation).abs() > 1.0 - 1e-15);
        }
        let mut previous = track.sample(0.0).rotation;
        for step in 1..=200 {
            let rotation = track.sample(step as f64 * 0.01).rotation;
            assert!((rotation.length() - 1.0).abs() < 1e-12);
            // Small steps in time are small steps in rotation.
            assert!(previous.dot(rotation) > 0.99, "step {step}");
            previous = rotation;
        }
    }

    #[test]
    fn sample_all_reads_every_track() {
        let mut animation = Animation::new();
        animation.add(7_u32, Track::Scalar(track([0.0, 1.0, 3.0, 2.0])));
        let free = FreeTrack::new(&[
            Key::new(-1.0, about_z(0.0, DVec3::ZERO)),
            Key::new(1.0, about_z(1.0, DVec3::Z)),
        ])
        .unwrap();
        animation.add(9, Track::Free(free));
        assert_eq!(animation.time_range(), Some((-1.0, 3.0)));
        let samples = animation.sample_all(1.5);
        assert_eq!(samples.len(), 2);
        assert_eq!(samples[0].0, 7);
        assert!(matches!(samples[0].1, Sample::Scalar(v) if (v - 2.125).abs() < 1e-12));
        assert_eq!(samples[1], (9, Sample::Free(about_z(1.0, DVec3::Z))));
        assert_eq!(Animation::<u32>::new().time_range(), None);
    }

    #[test]
    fn player_maps_wall_time_and_scrubs() {
        let mut player = Player::new(1.0, 2.0).unwrap();
        assert!(!player.is_playing());
        assert_eq!(player.time(50.0), 1.0);
        player.play(10.0).unwrap();
        // 2 track seconds per wall second from track 1 at wall 10.
        assert_eq!(player.time(10.5), 2.0);
        player.pause(11.0).unwrap();
        assert_eq!(player.time(99.0), 3.0);
        player.seek(0.25, 20.0).unwrap();
        assert_eq!(player.time(30.0), 0.25);
        player.play(30.0).unwrap();
        player.set_rate(-1.0, 31.0).unwrap();
        // 2.25 at wall 31, then backwards.
        assert_eq!(player.time(31.0), 2.25);
        assert_eq!(player.time(33.0), 0.25);
        player.seek(5.0, 40.0).unwrap();
        assert_eq!(player.time(41.0), 4.0);
        assert_eq!(player.rate(), -1.0);
    }

    #[test]
    fn player_loops() {
        let mut player = Player::new(0.0, 1.0).unwrap();
        player.set_loop(Some((1.0, 3.0)), 0.0).unwrap();
        // Track time 0 wraps to 2 (0 - 1 = -1, mod 2 = 1, plus 1).
        assert_eq!(player.time(0.0), 2.0);
        player.play(0.0).unwrap();
        assert_eq!(player.time(0.5), 2.5);
        assert_eq!(player.time(1.5), 1.5);
        assert_eq!(player.time(4.25), 2.25);
        player.set_loop(None, 4.25).unwrap();
        assert_eq!(player.time(5.25), 3.25);
    }

    #[test]
    fn player_refuses_bad_numbers_and_changes_nothing() {
        assert!(Player::new(f64::NAN, 1.0).is_err());
        assert!(Player::new(0.0, f64::INFINITY).is_err());
        let mut player = Player::new(0.0, 1.0).unwrap();
        let before = player;
        assert!(player.seek(f64::NAN, 0.0).is_err());
        assert!(player.play(f64::INFINITY).is_err());
        assert!(player.set_rate(f64::NAN, 0.0).is_err());
        assert_eq!(
            player.set_loop(Some((2.0, 2.0)), 0.0),
            Err(KeyframeError::EmptyLoop {
                start: 2.0,
                end: 2.0
            })
        );
        assert!(player.set_loop(Some((0.0, f64::NAN)), 0.0).is_err());
        assert_eq!(player, before);
    }

    mod properties {
        use proptest::prelude::*;

        use super::*;

        fn tcb() -> impl Strategy<Value = Tcb> {
            (-1.0..=1.0, -1.0..=1.0, -1.0..=1.0).prop_map(|(tension, continuity, bias)| Tcb {
                tension,
                continuity,
                bias,
            })
        }

        /// Strictly increasing times from a start and positive gaps.
        fn times(count: usize) -> impl Strategy<Value = Vec<f64>> {
            (-50.0..50.0, proptest::collection::vec(0.01..5.0, count)).prop_map(
                |(start, gaps): (f64, Vec<f64>)| {
                    gaps.iter()
                        .scan(start, |time, gap| {
                            let now = *time;
                            *time += gap;
                            Some(now)
                        })
                        .collect()
                },
            )
        }

        fn scalar_keys() -> impl Strategy<Value = Vec<Key<f64>>> {
            (1usize..9).prop_flat_map(|count| {
                (
                    times(count),
                    proptest::collection::vec((-100.0..100.0, tcb()), count),
                )
                    .prop_map(|(times, values)| {
                        times
                            .into_iter()
                            .zip(values)
                            .map(|(time, (value, tcb))| Key { time, value, tcb })
                            .collect()
                    })
            })
        }

        fn free_value() -> impl Strategy<Value = FreeTransform> {
            (
                proptest::array::uniform3(-10.0..10.0),
                proptest::array::uniform4(-1.0..1.0),
                proptest::array::uniform3(0.1..3.0),
            )
                .prop_filter("a rotation needs a non-zero quaternion", |(_, q, _)| {
                    q.iter().map(|c| c * c).sum::<f64>() > 1e-3
                })
                .prop_map(|(translation, q, scale)| FreeTransform {
                    translation: DVec3::from(translation),
                    rotation: DQuat::from_array(q),
                    scale: DVec3::from(scale),
                })
        }

        fn free_keys() -> impl Strategy<Value = Vec<Key<FreeTransform>>> {
            (1usize..7).prop_flat_map(|count| {
                (
                    times(count),
                    proptest::collection::vec((free_value(), tcb()), count),
                )
                    .prop_map(|(times, values)| {
                        times
                            .into_iter()
                            .zip(values)
                            .map(|(time, (value, tcb))| Key { time, value, tcb })
                            .collect()
                    })
            })
        }

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]

            #[test]
            fn scalar_tracks_pass_through_every_key(keys in scalar_keys(), s in 0.0..1.0) {
                let track = ScalarTrack::new(&keys).unwrap();
                for key in &keys {
                    prop_assert_eq!(track.sample(key.time), key.value);
                }
                let first = keys[0];
                let last = keys[keys.len() - 1];
                prop_assert_eq!(track.sample(first.time - 1.0), first.value);
                prop_assert_eq!(track.sample(last.time + 1.0), last.value);
                let between = first.time + s * (last.time - first.time);
                prop_assert!(track.sample(between).is_finite());
            }

            #[test]
            fn free_tracks_pass_through_every_key(keys in free_keys(), s in 0.0..1.0) {
                let track = FreeTrack::new(&keys).unwrap();
                for key in &keys {
                    let sample = track.sample(key.time);
                    prop_assert_eq!(sample.translation, key.value.translation);
                    prop_assert_eq!(sample.scale, key.value.scale);
                    let rotation = key.value.rotation.normalize();
                    prop_assert!(sample.rotation.dot(rotation).abs() > 1.0 - 1e-12);
                }
                let first = keys[0].time;
                let last = keys[keys.len() - 1].time;
                let sample = track.sample(first + s * (last - first));
                prop_assert!(sample.translation.is_finite() && sample.scale.is_finite());
                prop_assert!((sample.rotation.length() - 1.0).abs() < 1e-12);
            }
        }
    }
}
