//! Data hierarchy benchmarks: the global DIT update (direct and inverse)
//! of a 7-joint arm after a whole pose, the update of a 1,000,000-node tree
//! in full and after one DOF at depth 3, the relative transform lookup,
//! one keyframe playback frame of the arm, and the memory a node takes.
//!
//! `cargo bench -p phigs-server --bench hierarchy` prints criterion's
//! times, and the bytes per node (counted by an instrumented global
//! allocator while the tree is built) before the tree's. The tree is complete with fanout
//! 10 (node `i` hangs from node `(i - 1) / 10`, WORLD being 0), so a node
//! at depth 3 has 1,111 nodes in its subtree; both updates report nodes
//! per second. If the update after one DOF cost what the tree costs, it
//! would take as long as the full one.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::alloc::System;
use std::f64::consts::FRAC_PI_2;
use std::hint::black_box;

use criterion::{Criterion, Throughput};
use glam::{DQuat, DVec3};
use phigs_server::hierarchy::keyframes::{Animation, Key, Sample, ScalarTrack, Track};
use phigs_server::hierarchy::{Dit, Hierarchy, JointKind, NodeId, NodeKind};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

const TREE_NODES: usize = 1_000_000;
const FANOUT: usize = 10;

fn joint(limit: f64) -> NodeKind {
    NodeKind::Joint {
        kind: JointKind::Rotational,
        limits: [-limit, limit],
    }
}

/// A 7-joint arm laid out like the KUKA iiwa (link offsets along z, each
/// joint axis turned by a quarter turn about x from the one before) and a
/// flange frame.
fn arm() -> (Hierarchy, Vec<NodeId>) {
    const OFFSETS: [f64; 7] = [0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081];
    let mut h = Hierarchy::new();
    let mut father = NodeId::WORLD;
    let mut joints = Vec::new();
    for (i, offset) in OFFSETS.iter().enumerate() {
        let turn = if i % 2 == 0 { FRAC_PI_2 } else { -FRAC_PI_2 };
        let initial = Dit::rigid(DQuat::from_rotation_x(turn), DVec3::new(0.0, 0.0, *offset));
        father = h
            .create(father, &format!("joint {i}"), joint(2.9), initial)
            .unwrap();
        joints.push(father);
    }
    h.create(
        father,
        "flange",
        NodeKind::Neutral,
        Dit::rigid(DQuat::IDENTITY, DVec3::new(0.0, 0.0, 0.045)),
    )
    .unwrap();
    h.update();
    (h, joints)
}

/// The complete tree of rotational joints with fanout 10.
fn tree() -> (Hierarchy, Vec<NodeId>) {
    let mut h = Hierarchy::new();
    let mut ids = vec![NodeId::WORLD];
    for i in 1..=TREE_NODES {
        let father = ids[(i - 1) / FANOUT];
        let k = (i % FANOUT) as f64;
        let initial = Dit::rigid(
            DQuat::from_rotation_y(0.1 * k),
            DVec3::new(0.3, 0.01 * k, 0.05),
        );
        ids.push(h.create(father, "", joint(3.0), initial).unwrap());
    }
    (h, ids)
}

/// How many nodes the subtree of `node` holds, `node` included.
fn subtree_size(h: &Hierarchy, node: NodeId) -> usize {
    let mut stack = vec![node];
    let mut count = 0;
    while let Some(n) = stack.pop() {
        count += 1;
        stack.extend_from_slice(h.children(n).unwrap());
    }
    count
}

/// One Kochanek-Bartels track of 10 keys, a second apart, per joint of
/// the arm, each within its joint's limits.
fn arm_animation(joints: &[NodeId]) -> Animation<NodeId> {
    let mut animation = Animation::new();
    for (j, &joint) in joints.iter().enumerate() {
        let keys: Vec<Key<f64>> = (0..10)
            .map(|k| Key::new(k as f64, 0.8 * ((k + j) as f64 * 0.7).sin()))
            .collect();
        animation.add(joint, Track::Scalar(ScalarTrack::new(&keys).unwrap()));
    }
    animation
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();

    let (mut arm, joints) = arm();
    let mut group = criterion.benchmark_group("arm 7 joints");
    let mut pose = [0.1, -0.4, 0.7, 1.2, -0.3, 0.5, 0.9];
    group.bench_function("set_dofs (7) + update", |b| {
        b.iter(|| {
            for q in &mut pose {
                *q = -*q;
            }
            arm.set_dofs(&joints, black_box(&pose)).unwrap();
            arm.update();
        });
    });
    group.bench_function("7 x set_dof + update", |b| {
        b.iter(|| {
            for (joint, q) in joints.iter().zip(&mut pose) {
                *q = -*q;
                arm.set_dof(*joint, black_box(*q)).unwrap();
            }
            arm.update();
        });
    });
    group.bench_function("update_all (8 frames, no DOF set)", |b| {
        b.iter(|| arm.update_all());
    });
    let animation = arm_animation(&joints);
    let mut samples = Vec::with_capacity(joints.len());
    let mut values = Vec::with_capacity(joints.len());
    let mut time = 0.0;
    group.bench_function("playback frame: sample 7 tracks + set_dofs + update", |b| {
        b.iter(|| {
            time = (time + 1.0 / 60.0) % 9.0;
            animation.sample_all_into(black_box(time), &mut samples);
            values.clear();
            values.extend(samples.iter().map(|(_, sample)| match sample {
                Sample::Scalar(q) => *q,
                Sample::Free(_) => 0.0,
            }));
            arm.set_dofs(&joints, &values).unwrap();
            arm.update();
        });
    });
    group.finish();

    let region = Region::new(GLOBAL);
    let (mut tree, ids) = tree();
    let stats = region.change();
    // Less the benchmark's own list of identifiers.
    let bytes = stats.bytes_allocated as isize
        - stats.bytes_deallocated as isize
        - (ids.capacity() * std::mem::size_of::<NodeId>()) as isize;
    eprintln!(
        "{} nodes: {} bytes, {:.1} bytes per node",
        tree.len(),
        bytes,
        bytes as f64 / tree.len() as f64
    );
    tree.update();
    // A node at depth 3 (indices 111 to 1110) and two deep leaves.
    let depth_3 = ids[500];
    let (leaf_a, leaf_b) = (ids[TREE_NODES - 7], ids[TREE_NODES / 2 + 3]);

    let mut group = criterion.benchmark_group("tree 1M nodes");
    group.sample_size(20);
    group.throughput(Throughput::Elements(tree.len() as u64));
    group.bench_function("full update", |b| b.iter(|| tree.update_all()));
    let subtree = subtree_size(&tree, depth_3);
    group.throughput(Throughput::Elements(subtree as u64));
    let mut q = 0.5;
    group.bench_function(
        format!("one DOF at depth 3 ({subtree}-node subtree) + update"),
        |b| {
            b.iter(|| {
                q = -q;
                tree.set_dof(depth_3, black_box(q)).unwrap();
                tree.update();
            });
        },
    );
    group.finish();

    let mut group = criterion.benchmark_group("relative transform");
    group.bench_function("a_from_b, two leaves at depth 6", |b| {
        b.iter(|| tree.a_from_b(black_box(leaf_a), black_box(leaf_b)).unwrap());
    });
    group.finish();
    criterion.final_summary();
}
