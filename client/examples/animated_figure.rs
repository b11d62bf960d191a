//! The articulated figure of Boulic and Renault's chapter on 3D
//! hierarchies, built as node_3D frames on a Phigs server, animated by
//! keyframes and inverse kinematics, and rendered to PNG frames.
//!
//! First a leg alone: hip, knee and ankle JOINTs with limits, each segment
//! a FIGURE node showing a box structure in its joint's frame. Its
//! keyframes (one DOF track per joint) are played by seeking the server's
//! animation time frame by frame; then `node_solve_ik` puts its heel on a
//! target moving along an arc. Then a whole body: a FREE pelvis, a spine,
//! a neck and head, two arms and two legs, walking by keyframes (the
//! pelvis by a FREE transform track), reaching for a target with its right
//! hand and stepping onto a block with its right foot by IK.
//!
//! The figure stands in the xy plane of the default view (world [0, 1]²
//! fills the picture, y up), facing +x; every joint turns about its z
//! axis, the viewing direction, so the motion shows in the picture. The
//! far (left) limbs are drawn first, in darker colours.
//!
//! ```sh
//! cargo run --example animated_figure -- frames/                  # embedded server
//! cargo run --example animated_figure -- --server tcp:127.0.0.1:7311 frames/
//! ```
//!
//! It writes `frames/frame_000.png`, `frame_001.png`, ... and prints what
//! each IK solve reached.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context as _};
use clap::Parser;
use phigs_client::protocol::{
    DofKey, FreeKey, ImageFormat, InteriorStyle, KeyframeTrack, NodeKindSpec, TcbSpec, Transform3,
};
use phigs_client::{BlockingClient, ClientOptions, ServerAddr};

/// Renders the chapter's articulated figure, animated, to PNG frames.
#[derive(Parser, Debug)]
struct Args {
    /// Folder to write frame_NNN.png into (created if missing).
    out_dir: PathBuf,
    /// Server to use (tcp:HOST:PORT or unix:PATH); without it, an embedded
    /// server runs in this process.
    #[arg(long, value_name = "ADDR")]
    server: Option<ServerAddr>,
    /// Renderer of the embedded server: auto, wgpu or cpu.
    #[arg(long, default_value = "auto")]
    backend: String,
    /// Width and height of the frames, in pixels.
    #[arg(long, default_value_t = 320)]
    size: u32,
}

const WORKSTATION: i32 = 1;

// Colour table entries this demo defines.
const BACKGROUND: i32 = 0;
const OUTLINE: i32 = 1;
const FAR_LIMB: i32 = 8;
const NEAR_LIMB: i32 = 9;
const TRUNK: i32 = 10;
const SKIN: i32 = 11;
const GROUND: i32 = 12;
const TARGET: i32 = 13;

/// The height of the floor's surface, world units.
const FLOOR: f64 = 0.03;
/// The world z of the figures' middle plane: the default view shows world
/// z in [0, 1] (its clipping limits), and the limbs lie in front of and
/// behind this plane.
const DEPTH: f64 = 0.5;

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("cannot create {}", args.out_dir.display()))?;
    let mut phigs = connect(&args)?;
    let mut demo = Demo {
        phigs: &mut phigs,
        out_dir: &args.out_dir,
        frame: 0,
        next_structure: 1,
    };
    demo.run(args.size)?;
    println!("wrote {} frames to {}", demo.frame, args.out_dir.display());
    Ok(())
}

fn connect(args: &Args) -> anyhow::Result<BlockingClient> {
    let options = ClientOptions {
        client_name: "animated_figure".to_owned(),
        ..ClientOptions::default()
    };
    if let Some(addr) = &args.server {
        return BlockingClient::connect(addr, options)
            .with_context(|| format!("cannot connect to {addr}"));
    }
    let backend = args.backend.parse().map_err(anyhow::Error::msg)?;
    let runtime = tokio::runtime::Runtime::new().context("cannot start the tokio runtime")?;
    let client = runtime.block_on(async {
        let server = phigs_server::Server::start(phigs_server::ServerConfig {
            backend,
            ..phigs_server::ServerConfig::default()
        })
        .context("cannot start the embedded server")?;
        eprintln!("embedded server, renderer {}", server.renderer_name());
        anyhow::Ok(phigs_client::Client::over_stream(server.connect_in_process(), options).await?)
    })?;
    Ok(BlockingClient::from_async(runtime, client))
}

/// A rotational JOINT with limits.
fn joint(lowest: f64, highest: f64) -> NodeKindSpec {
    NodeKindSpec::Joint {
        translational: false,
        limits: [lowest, highest],
    }
}

/// A DOF track through `(time, value)` keys, Catmull-Rom shaped.
fn dof_track(keys: impl IntoIterator<Item = (f64, f64)>) -> KeyframeTrack {
    KeyframeTrack::Dof {
        keys: keys
            .into_iter()
            .map(|(time, value)| DofKey {
                time,
                value,
                tcb: TcbSpec::default(),
            })
            .collect(),
    }
}

/// Keys every eighth of a one-second cycle over `cycles` cycles, from a
/// table of eight values per cycle started `shift` eighths in.
fn cyclic_keys(table: [f64; 8], shift: usize, cycles: usize) -> Vec<(f64, f64)> {
    (0..=8 * cycles)
        .map(|k| (k as f64 / 8.0, table[(k + shift) % 8]))
        .collect()
}

/// The joints of a leg.
struct Leg {
    hip: i32,
    knee: i32,
    ankle: i32,
    /// A NEUTRAL node under the heel, the end of the leg's IK chain.
    heel: i32,
}

/// The joints of an arm.
struct Arm {
    shoulder: i32,
    elbow: i32,
    /// A NEUTRAL node at the palm, the end of the arm's IK chain.
    hand: i32,
}

/// Segment lengths and widths of a leg, world units.
#[derive(Clone, Copy)]
struct LegSize {
    thigh: f64,
    shin: f64,
    /// From the ankle down to the sole.
    heel: f64,
    /// From the ankle forward to the toes.
    toes: f64,
    width: f64,
}

const BODY_LEG: LegSize = LegSize {
    thigh: 0.2,
    shin: 0.19,
    heel: 0.03,
    toes: 0.07,
    width: 0.045,
};

struct Demo<'a> {
    phigs: &'a mut BlockingClient,
    out_dir: &'a Path,
    frame: usize,
    next_structure: i32,
}

impl Demo<'_> {
    fn run(&mut self, size: u32) -> anyhow::Result<()> {
        self.phigs.open_workstation(WORKSTATION, size, size)?;
        for (index, colour) in [
            (BACKGROUND, [0.10, 0.11, 0.15]),
            (OUTLINE, [0.92, 0.92, 0.88]),
            (FAR_LIMB, [0.22, 0.36, 0.62]),
            (NEAR_LIMB, [0.35, 0.62, 0.95]),
            (TRUNK, [0.90, 0.62, 0.20]),
            (SKIN, [0.94, 0.78, 0.64]),
            (GROUND, [0.30, 0.30, 0.33]),
            (TARGET, [0.95, 0.20, 0.25]),
        ] {
            self.phigs
                .set_colour_representation(WORKSTATION, index, colour)?;
        }
        let floor = self.rectangle(-0.1, 0.0, 1.1, FLOOR, GROUND, false)?;
        self.phigs.post_structure(WORKSTATION, floor, 0.0)?;
        let target = self.target()?;
        self.the_leg_alone(target)?;
        self.the_whole_body(target)?;
        self.check()
    }

    /// Fails with the server's errors, if it reported any.
    fn check(&mut self) -> anyhow::Result<()> {
        let answers = self.phigs.sync()?;
        let errors: Vec<String> = answers
            .iter()
            .filter_map(|answer| answer.outcome.as_ref().err())
            .map(ToString::to_string)
            .collect();
        if !errors.is_empty() {
            bail!("the server refused:\n  {}", errors.join("\n  "));
        }
        Ok(())
    }

    /// Fetches the picture and writes the next frame.
    fn snap(&mut self) -> anyhow::Result<()> {
        self.check()?;
        let image = self.phigs.fetch_image(WORKSTATION, ImageFormat::Png)?;
        let path = self.out_dir.join(format!("frame_{:03}.png", self.frame));
        std::fs::write(&path, &image.data)
            .with_context(|| format!("cannot write {}", path.display()))?;
        self.frame += 1;
        Ok(())
    }

    fn structure(&mut self) -> i32 {
        self.next_structure += 1;
        self.next_structure - 1
    }

    /// A structure drawing the rectangle `[x0, x1] x [y0, y1]` filled in
    /// `colour`, outlined, and with a joint marker at the origin if `pivot`.
    fn rectangle(
        &mut self,
        x0: f64,
        y0: f64,
        x1: f64,
        y1: f64,
        colour: i32,
        pivot: bool,
    ) -> anyhow::Result<i32> {
        let corners = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        self.outline_structure(&corners, colour, pivot)
    }

    fn outline_structure(
        &mut self,
        corners: &[[f64; 2]],
        colour: i32,
        pivot: bool,
    ) -> anyhow::Result<i32> {
        let id = self.structure();
        let points: Vec<[f32; 3]> = corners
            .iter()
            .map(|&[x, y]| [x as f32, y as f32, 0.0])
            .collect();
        let phigs = &mut *self.phigs;
        phigs.open_structure(id)?;
        phigs.set_interior_style(InteriorStyle::Solid)?;
        phigs.set_interior_colour_index(colour)?;
        phigs.fill_area3(&points)?;
        phigs.set_polyline_colour_index(OUTLINE)?;
        let mut closed = points.clone();
        closed.push(points[0]);
        phigs.polyline3(&closed)?;
        if pivot {
            phigs.set_marker_type(4)?;
            phigs.set_polymarker_colour_index(OUTLINE)?;
            phigs.polymarker3(&[[0.0, 0.0, 0.0]])?;
        }
        phigs.close_structure()?;
        Ok(id)
    }

    /// A segment hanging `length` down the node's -y axis (up for a
    /// negative length), `width` wide.
    fn segment(&mut self, length: f64, width: f64, colour: i32) -> anyhow::Result<i32> {
        self.rectangle(-width / 2.0, 0.0, width / 2.0, -length, colour, true)
    }

    fn node(
        &mut self,
        id: i32,
        father: i32,
        name: &str,
        kind: NodeKindSpec,
        at: [f64; 3],
    ) -> anyhow::Result<i32> {
        let [x, y, z] = at;
        self.phigs
            .node_create(id, father, name, kind, Transform3::translation(x, y, z))?;
        Ok(id)
    }

    fn figure(&mut self, id: i32, father: i32, structure: i32) -> anyhow::Result<i32> {
        self.node(id, father, "", NodeKindSpec::Figure { structure }, [0.0; 3])
    }

    /// A leg under `father`, hip at `at`: nodes `first` to `first + 6`.
    fn leg(
        &mut self,
        first: i32,
        father: i32,
        name: &str,
        at: [f64; 3],
        size: LegSize,
        colour: i32,
    ) -> anyhow::Result<Leg> {
        let thigh = self.segment(size.thigh, size.width, colour)?;
        let shin = self.segment(size.shin, size.width * 0.85, colour)?;
        let foot = self.rectangle(-size.width * 0.5, 0.0, size.toes, -size.heel, colour, true)?;
        // Hip flexion swings the foot forward (+x): positive about z.
        let hip = self.node(first, father, &format!("{name}_hip"), joint(-0.8, 2.1), at)?;
        self.figure(first + 1, hip, thigh)?;
        // The knee only bends backwards.
        let knee = self.node(
            first + 2,
            hip,
            &format!("{name}_knee"),
            joint(-2.4, 0.0),
            [0.0, -size.thigh, 0.0],
        )?;
        self.figure(first + 3, knee, shin)?;
        let ankle = self.node(
            first + 4,
            knee,
            &format!("{name}_ankle"),
            joint(-0.6, 0.8),
            [0.0, -size.shin, 0.0],
        )?;
        self.figure(first + 5, ankle, foot)?;
        let heel = self.node(
            first + 6,
            ankle,
            &format!("{name}_heel"),
            NodeKindSpec::Neutral,
            [0.0, -size.heel, 0.0],
        )?;
        Ok(Leg {
            hip,
            knee,
            ankle,
            heel,
        })
    }

    /// An arm under `father`, shoulder at `at`: nodes `first` to
    /// `first + 5`.
    fn arm(
        &mut self,
        first: i32,
        father: i32,
        name: &str,
        at: [f64; 3],
        colour: i32,
    ) -> anyhow::Result<Arm> {
        let upper = self.segment(0.14, 0.035, colour)?;
        let fore = self.segment(0.12, 0.03, colour)?;
        let palm = self.rectangle(-0.015, 0.0, 0.015, -0.035, SKIN, false)?;
        let shoulder = self.node(
            first,
            father,
            &format!("{name}_shoulder"),
            joint(-1.2, 3.0),
            at,
        )?;
        self.figure(first + 1, shoulder, upper)?;
        // The elbow only bends forwards.
        let elbow = self.node(
            first + 2,
            shoulder,
            &format!("{name}_elbow"),
            joint(0.0, 2.5),
            [0.0, -0.14, 0.0],
        )?;
        self.figure(first + 3, elbow, fore)?;
        let hand = self.node(
            first + 4,
            elbow,
            &format!("{name}_hand"),
            NodeKindSpec::Neutral,
            [0.0, -0.12, 0.0],
        )?;
        self.figure(first + 5, hand, palm)?;
        Ok(Arm {
            shoulder,
            elbow,
            hand,
        })
    }

    /// The IK target: a FREE node (moved with `node_set_free`) showing a
    /// red cross, posted on its own. Returns the FREE node.
    fn target(&mut self) -> anyhow::Result<i32> {
        let id = self.structure();
        let phigs = &mut *self.phigs;
        phigs.open_structure(id)?;
        phigs.set_polyline_colour_index(TARGET)?;
        phigs.set_linewidth_scale_factor(2.0)?;
        let r = 0.02_f32;
        phigs.polyline3(&[[-r, -r, 0.0], [r, r, 0.0]])?;
        phigs.polyline3(&[[-r, r, 0.0], [r, -r, 0.0]])?;
        phigs.close_structure()?;
        let target = self.node(
            900,
            0,
            "target",
            NodeKindSpec::Free { scalable: false },
            [0.0; 3],
        )?;
        self.figure(901, target, id)?;
        Ok(target)
    }

    /// Moves the target to `(x, y)` and solves the chain ending at `end`
    /// onto it; prints what the solve reached. Every joint turns about a
    /// world z axis, so the target takes the end's own depth z.
    fn reach(&mut self, target: i32, end: i32, what: &str, x: f64, y: f64) -> anyhow::Result<()> {
        let [_, _, z] = self
            .phigs
            .inquire_node_global_transform(end)?
            .translation_part();
        let world_from_target = Transform3::translation(x, y, z);
        self.phigs.node_set_free(target, world_from_target)?;
        let outcome = self
            .phigs
            .node_solve_ik(end, world_from_target, true, 200)?;
        println!(
            "frame {:3}: {what} to ({x:.3}, {y:.3}): {} after {} iterations, {:.1e} away",
            self.frame,
            if outcome.converged {
                "reached"
            } else {
                "not reached"
            },
            outcome.iterations,
            outcome.position_error
        );
        Ok(())
    }

    fn post(&mut self, node: i32, priority: f32) -> anyhow::Result<()> {
        Ok(self.phigs.post_node(WORKSTATION, node, priority)?)
    }

    fn unpost(&mut self, node: i32) -> anyhow::Result<()> {
        Ok(self.phigs.unpost_node(WORKSTATION, node)?)
    }

    fn keyframes(&mut self, id: i32, track: KeyframeTrack) -> anyhow::Result<()> {
        Ok(self.phigs.node_keyframes_set(id, track)?)
    }

    fn seek(&mut self, time: f64) -> anyhow::Result<()> {
        Ok(self.phigs.node_seek(time)?)
    }

    /// The chapter's leg: a kick by keyframes, then the heel following a
    /// target by IK.
    fn the_leg_alone(&mut self, target: i32) -> anyhow::Result<()> {
        let size = LegSize {
            thigh: 0.3,
            shin: 0.28,
            heel: 0.05,
            toes: 0.12,
            width: 0.07,
        };
        let base = self.node(
            100,
            0,
            "leg_base",
            NodeKindSpec::Neutral,
            [0.35, 0.72, DEPTH],
        )?;
        let pelvis = self.rectangle(-0.1, -0.04, 0.1, 0.06, TRUNK, false)?;
        self.figure(101, base, pelvis)?;
        let leg = self.leg(102, base, "leg", [0.0; 3], size, NEAR_LIMB)?;
        self.post(base, 0.5)?;

        let kick = [
            (leg.hip, [0.0, 0.5, 1.3, 0.3, 0.0]),
            (leg.knee, [0.0, -1.6, -0.2, -0.9, 0.0]),
            (leg.ankle, [0.0, 0.5, -0.4, 0.2, 0.0]),
        ];
        for (joint, values) in kick {
            let keys = values.iter().enumerate().map(|(k, &v)| (k as f64 * 0.5, v));
            self.keyframes(joint, dof_track(keys))?;
        }
        const KICK_FRAMES: usize = 16;
        for i in 0..=KICK_FRAMES {
            self.seek(2.0 * i as f64 / KICK_FRAMES as f64)?;
            self.snap()?;
        }
        for joint in [leg.hip, leg.knee, leg.ankle] {
            self.keyframes(joint, KeyframeTrack::None)?;
        }

        // The heel follows the target along an arc in front of the hip,
        // from a slightly bent knee (a straight one is a singularity).
        self.phigs
            .node_set_dofs(vec![leg.hip, leg.knee, leg.ankle], vec![0.2, -0.3, 0.1])?;
        self.post(target, 1.0)?;
        const REACH_FRAMES: usize = 12;
        for i in 0..=REACH_FRAMES {
            let angle = -1.4 + 1.1 * i as f64 / REACH_FRAMES as f64;
            let (x, y) = (0.35 + 0.55 * angle.cos(), 0.72 + 0.55 * angle.sin());
            self.reach(target, leg.heel, "heel", x, y)?;
            self.snap()?;
        }
        self.unpost(target)?;
        self.unpost(base)?;
        self.phigs.node_delete(base)?;
        self.check()
    }

    /// The whole body: a walk by keyframes, the right hand reaching for the
    /// target, the right foot stepping onto a block.
    fn the_whole_body(&mut self, target: i32) -> anyhow::Result<()> {
        let standing = FLOOR + BODY_LEG.heel + BODY_LEG.shin + BODY_LEG.thigh + 0.02;
        let pelvis = self.node(
            200,
            0,
            "pelvis",
            NodeKindSpec::Free { scalable: false },
            [0.0, 0.0, 0.0],
        )?;
        self.phigs
            .node_set_free(pelvis, Transform3::translation(START_X, standing, DEPTH))?;
        // Children in drawing order: far limbs, trunk, near limbs.
        let left_leg = self.leg(210, pelvis, "left", [0.0, -0.02, -0.05], BODY_LEG, FAR_LIMB)?;
        let hips = self.rectangle(-0.05, -0.04, 0.05, 0.04, TRUNK, false)?;
        self.figure(201, pelvis, hips)?;
        let spine = self.node(202, pelvis, "spine", joint(-0.5, 0.5), [0.0, 0.03, 0.0])?;
        let left_arm = self.arm(230, spine, "left", [0.0, 0.21, -0.06], FAR_LIMB)?;
        let torso = self.rectangle(-0.045, 0.0, 0.045, 0.24, TRUNK, true)?;
        self.figure(203, spine, torso)?;
        let neck = self.node(204, spine, "neck", joint(-0.6, 0.6), [0.0, 0.24, 0.0])?;
        let head_outline: Vec<[f64; 2]> = (0..10)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 10.0;
                [0.045 * a.cos(), 0.065 + 0.055 * a.sin()]
            })
            .collect();
        let head = self.outline_structure(&head_outline, SKIN, true)?;
        self.figure(205, neck, head)?;
        let right_arm = self.arm(240, spine, "right", [0.0, 0.21, 0.06], NEAR_LIMB)?;
        let right_leg = self.leg(
            220,
            pelvis,
            "right",
            [0.0, -0.02, 0.05],
            BODY_LEG,
            NEAR_LIMB,
        )?;
        self.post(pelvis, 0.5)?;

        // A walk: two one-second cycles, the legs half a cycle apart, each
        // arm swinging with the opposite leg, the pelvis moving forwards
        // and bobbing twice a cycle.
        const CYCLES: usize = 2;
        const START_X: f64 = 0.12;
        const SPEED: f64 = 0.3;
        let hip = [0.2, 0.15, 0.03, -0.08, -0.18, -0.12, 0.03, 0.16];
        let knee = [-0.05, -0.15, -0.1, -0.05, -0.35, -0.9, -1.0, -0.45];
        let ankle = [0.1, 0.0, -0.1, -0.2, -0.35, 0.05, 0.25, 0.2];
        let shoulder = [-0.3, -0.2, 0.0, 0.2, 0.3, 0.2, 0.0, -0.2];
        let elbow = [0.2, 0.25, 0.35, 0.5, 0.6, 0.5, 0.35, 0.25];
        for (joint, table, shift) in [
            (right_leg.hip, hip, 0),
            (right_leg.knee, knee, 0),
            (right_leg.ankle, ankle, 0),
            (left_leg.hip, hip, 4),
            (left_leg.knee, knee, 4),
            (left_leg.ankle, ankle, 4),
            (right_arm.shoulder, shoulder, 0),
            (right_arm.elbow, elbow, 0),
            (left_arm.shoulder, shoulder, 4),
            (left_arm.elbow, elbow, 4),
        ] {
            self.keyframes(joint, dof_track(cyclic_keys(table, shift, CYCLES)))?;
        }
        self.keyframes(
            spine,
            dof_track(cyclic_keys(
                [-0.08, -0.1, -0.08, -0.06, -0.08, -0.1, -0.08, -0.06],
                0,
                CYCLES,
            )),
        )?;
        self.keyframes(
            neck,
            dof_track(cyclic_keys(
                [0.06, 0.08, 0.06, 0.04, 0.06, 0.08, 0.06, 0.04],
                0,
                CYCLES,
            )),
        )?;
        let pelvis_keys = (0..=8 * CYCLES)
            .map(|k| {
                let time = k as f64 / 8.0;
                let bob = 0.008 * (4.0 * std::f64::consts::PI * time).cos();
                FreeKey {
                    time,
                    transform: Transform3::translation(
                        START_X + SPEED * time,
                        standing + bob,
                        DEPTH,
                    ),
                    tcb: TcbSpec::default(),
                }
            })
            .collect();
        self.keyframes(pelvis, KeyframeTrack::Free { keys: pelvis_keys })?;
        const WALK_FRAMES: usize = 24;
        for i in 0..=WALK_FRAMES {
            self.seek(CYCLES as f64 * i as f64 / WALK_FRAMES as f64)?;
            self.snap()?;
        }
        let animated = [
            right_leg.hip,
            right_leg.knee,
            right_leg.ankle,
            left_leg.hip,
            left_leg.knee,
            left_leg.ankle,
            right_arm.shoulder,
            right_arm.elbow,
            left_arm.shoulder,
            left_arm.elbow,
            spine,
            neck,
            pelvis,
        ];
        for node in animated {
            self.keyframes(node, KeyframeTrack::None)?;
        }

        // Stand still where the walk ended, then reach: the right hand's
        // chain is elbow, shoulder and spine.
        let x = START_X + SPEED * CYCLES as f64;
        self.phigs
            .node_set_free(pelvis, Transform3::translation(x, standing, DEPTH))?;
        let joints = [
            right_leg.hip,
            right_leg.knee,
            right_leg.ankle,
            left_leg.hip,
            left_leg.knee,
            left_leg.ankle,
        ];
        // Knees slightly bent: a straight knee is a singularity for IK.
        self.phigs
            .node_set_dofs(joints.to_vec(), vec![0.05, -0.1, 0.05, 0.05, -0.1, 0.05])?;
        self.post(target, 1.0)?;
        let shoulder_height = standing + 0.03 + 0.21;
        const REACH_FRAMES: usize = 12;
        for i in 0..=REACH_FRAMES {
            let angle = std::f64::consts::PI * (-0.35 + 0.8 * i as f64 / REACH_FRAMES as f64);
            let (tx, ty) = (x + 0.22 * angle.cos(), shoulder_height + 0.22 * angle.sin());
            self.reach(target, right_arm.hand, "right hand", tx, ty)?;
            self.snap()?;
        }

        // Step onto a block in front: the heel rises and moves over it.
        let block_top = FLOOR + 0.08;
        let block = self.rectangle(x + 0.08, FLOOR, x + 0.24, block_top, GROUND, false)?;
        self.phigs.post_structure(WORKSTATION, block, 0.2)?;
        let [heel_x, heel_y, _] = self
            .phigs
            .inquire_node_global_transform(right_leg.heel)?
            .translation_part();
        let ground_heel = (heel_x, heel_y);
        let on_block = (x + 0.13, block_top);
        const STEP_FRAMES: usize = 8;
        for i in 0..=STEP_FRAMES {
            let s = i as f64 / STEP_FRAMES as f64;
            let lift = 0.07 * (std::f64::consts::PI * s).sin();
            let hx = ground_heel.0 + (on_block.0 - ground_heel.0) * s;
            let hy = ground_heel.1 + (on_block.1 - ground_heel.1) * s + lift;
            self.reach(target, right_leg.heel, "right heel", hx, hy)?;
            self.snap()?;
        }
        self.check()
    }
}
