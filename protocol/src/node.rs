//! Types of the data-hierarchy operations: node_3D frames under the
//! invariant WORLD node (node identifier 0), their types, and the rigid
//! transforms between frames in double precision.

use serde::{Deserialize, Serialize};

/// The node identifier of the invariant WORLD node. Other node identifiers
/// are chosen by the application, like structure identifiers.
pub const WORLD_NODE: i32 = 0;

/// A 4x4 affine transform in double precision, 16 `f64`s row by row, for
/// column vectors (`p_a = a_from_b * p_b`, the translation in the last
/// column). The hierarchy's transforms are rigid unless a scalable FREE
/// node says otherwise. In JSON it is an array of four rows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Transform3 {
    /// The rows of the matrix.
    pub rows: [[f64; 4]; 4],
}

impl Transform3 {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        rows: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    };

    /// A translation by `(x, y, z)`.
    pub fn translation(x: f64, y: f64, z: f64) -> Self {
        let mut t = Self::IDENTITY;
        t.rows[0][3] = x;
        t.rows[1][3] = y;
        t.rows[2][3] = z;
        t
    }

    /// The translation part (the last column).
    pub fn translation_part(&self) -> [f64; 3] {
        [self.rows[0][3], self.rows[1][3], self.rows[2][3]]
    }
}

impl Default for Transform3 {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// The type of a node_3D and the datum it carries. NEUTRAL, JOINT and FREE
/// nodes may have children; the others are leaves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NodeKindSpec {
    /// An intermediate frame.
    Neutral,
    /// One degree of freedom about (rotational, radians) or along
    /// (translational) the local z axis after the initial transform.
    Joint {
        /// Whether the DOF is a translation rather than a rotation.
        translational: bool,
        /// The lowest and highest DOF (infinite for none); the DOF starts
        /// at the value of this range nearest 0.
        limits: [f64; 2],
    },
    /// An arbitrary variable transform after the initial one.
    Free {
        /// Whether the variable transform may scale.
        scalable: bool,
    },
    /// Displays a structure network in the node's frame.
    Figure {
        /// The structure identifier.
        structure: i32,
    },
    /// A camera (its variable transform is rigid).
    Camera,
    /// A light source of the workstation light table.
    Light {
        /// The light table index.
        light_index: i32,
    },
    /// An application-defined terminal type with opaque bytes.
    Terminal {
        /// The application's type number.
        type_id: u32,
        /// The datum.
        #[serde(with = "serde_bytes")]
        data: Vec<u8>,
    },
}

/// A camera node's projection.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CameraProjection {
    /// Parallel to the viewing direction (the camera's -z), showing
    /// `window` of the camera's xy plane at zoom 1.
    Parallel {
        /// `[u_min, u_max, v_min, v_max]` in camera units.
        window: [f64; 4],
    },
    /// Towards the camera's origin.
    Perspective {
        /// The vertical field of view at zoom 1, in radians, in (0, π).
        field_of_view: f64,
        /// Width over height of the window, positive.
        aspect: f64,
    },
}

/// How a camera node's frame is set: its own frame, or relative to a view
/// node (the chapter's four lookat modes).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CameraLookat {
    /// The camera node's own frame (looking down its -z, y up).
    Default,
    /// From the camera node's origin towards the view node's origin.
    To {
        /// The view node.
        view_node: i32,
        /// The reference up vector, in world coordinates.
        up: [f64; 3],
    },
    /// From the view node's origin, turned by two polar angles.
    From {
        /// The view node.
        view_node: i32,
        /// Turn about the view node's y axis, radians.
        azimuth: f64,
        /// Tilt above the view node's xz plane, radians.
        elevation: f64,
    },
    /// On a sphere around the view node's origin, looking at it.
    Bubble {
        /// The view node.
        view_node: i32,
        /// Position about the view node's y axis, radians.
        azimuth: f64,
        /// Height above the view node's xz plane, radians.
        elevation: f64,
        /// The sphere's radius, positive.
        radius: f64,
    },
}

/// A camera node's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraSpec {
    /// The projection.
    pub projection: CameraProjection,
    /// The near distance along the viewing direction (positive for a
    /// perspective camera), less than `far`.
    pub near: f64,
    /// The far distance along the viewing direction.
    pub far: f64,
    /// The zoom, positive: 2 shows half the width and height.
    pub zoom: f64,
    /// How the camera's frame is set.
    pub lookat: CameraLookat,
}

/// The Kochanek-Bartels shape parameters of one key, each in [-1, 1];
/// all zero is the Catmull-Rom spline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TcbSpec {
    /// 1 flattens the curve at the key, -1 slackens it.
    pub tension: f64,
    /// 0 keeps the velocity continuous; -1 makes a corner.
    pub continuity: f64,
    /// +1 follows the previous chord, -1 the next one.
    pub bias: f64,
}

/// One key of a JOINT's DOF track.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DofKey {
    /// The key time, seconds of animation time.
    pub time: f64,
    /// The DOF at `time`.
    pub value: f64,
    /// How the curve passes through the key.
    #[serde(default)]
    pub tcb: TcbSpec,
}

/// One key of a FREE node's transform track.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FreeKey {
    /// The key time, seconds of animation time.
    pub time: f64,
    /// The variable transform at `time` (translation, rotation and, for a
    /// scalable FREE, scale along the node's axes).
    pub transform: Transform3,
    /// How the curve passes through the key.
    #[serde(default)]
    pub tcb: TcbSpec,
}

/// A keyframe track of one node; keys in increasing time order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KeyframeTrack {
    /// The DOF of a JOINT node.
    Dof {
        /// At least one key.
        keys: Vec<DofKey>,
    },
    /// The variable transform of a FREE node.
    Free {
        /// At least one key.
        keys: Vec<FreeKey>,
    },
    /// No track: removes the node's track.
    None,
}

/// A node's transient value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TransientSpec {
    /// A JOINT's transient DOF.
    Dof(f64),
    /// A FREE node's transient variable transform.
    Transform(Transform3),
}

/// A node branch posted to a workstation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PostedNode {
    /// The branch's root node.
    pub node: i32,
    /// Its display priority, in [0, 1], shared with posted structures.
    pub priority: f32,
}
