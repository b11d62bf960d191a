//! Unit tests of the hierarchy with hand-computed expectations.

use std::f64::consts::FRAC_PI_2;

use glam::{DMat4, DQuat, DVec3};

use super::*;

const EPS: f64 = 1e-12;

fn assert_close(actual: DMat4, expected: DMat4) {
    assert!(
        actual.abs_diff_eq(expected, EPS),
        "\n{actual:?}\n!=\n{expected:?}"
    );
}

fn translation(x: f64, y: f64, z: f64) -> Dit {
    Dit::rigid(DQuat::IDENTITY, DVec3::new(x, y, z))
}

/// A rigid FREE node named "body" under WORLD, at the origin.
fn free_body(h: &mut Hierarchy) -> NodeId {
    h.create(
        NodeId::WORLD,
        "body",
        NodeKind::Free { scalable: false },
        Dit::IDENTITY,
    )
    .unwrap()
}

fn rotational() -> NodeKind {
    NodeKind::Joint {
        kind: JointKind::Rotational,
        limits: [-3.0, 3.0],
    }
}

#[test]
fn rigid_dit_inverse_is_exact() {
    let dit = Dit::rigid(
        DQuat::from_euler(glam::EulerRot::ZYX, 0.3, -1.1, 2.0),
        DVec3::new(1.0, -2.0, 3.5),
    );
    assert_close(dit.direct * dit.inverse, DMat4::IDENTITY);
    assert_close(dit.inverse * dit.direct, DMat4::IDENTITY);
    // The rotation block of the inverse is the transpose, bit for bit.
    let direct = glam::DMat3::from_mat4(dit.direct);
    assert_eq!(glam::DMat3::from_mat4(dit.inverse), direct.transpose());
    // The translation is -R^T t: the origin of `a` seen from the node.
    let origin_of_a = dit.inverse.transform_point3(DVec3::ZERO);
    assert!(dit
        .direct
        .transform_point3(origin_of_a)
        .abs_diff_eq(DVec3::ZERO, EPS));
}

#[test]
fn scaled_dit_inverse_is_exact() {
    let dit = Dit::scaled(
        DQuat::from_rotation_y(0.7),
        DVec3::new(-4.0, 0.5, 2.0),
        DVec3::new(2.0, 0.5, 3.0),
    );
    assert_close(dit.direct * dit.inverse, DMat4::IDENTITY);
    assert_close(dit.inverse * dit.direct, DMat4::IDENTITY);
    // The point (1, 0, 0) of the node: scaled to (2, 0, 0), turned by 0.7
    // about y to (2 cos 0.7, 0, -2 sin 0.7), then moved.
    let p = dit.direct.transform_point3(DVec3::X);
    let expected = DVec3::new(2.0 * 0.7_f64.cos() - 4.0, 0.5, -2.0 * 0.7_f64.sin() + 2.0);
    assert!(p.abs_diff_eq(expected, EPS), "{p}");
}

#[test]
fn then_composes_both_directions() {
    let a = translation(1.0, 0.0, 0.0);
    let b = Dit::rigid(DQuat::from_rotation_z(FRAC_PI_2), DVec3::ZERO);
    let ab = a.then(&b);
    assert_close(ab.direct, a.direct * b.direct);
    assert_close(ab.inverse, b.inverse * a.inverse);
    assert_close(ab.inverted().direct, ab.inverse);
}

/// A two-joint planar arm: shoulder at (0, 0, 1) turning about z, a link of
/// length 2 along x to the elbow, a link of length 1 to the hand.
fn arm() -> (Hierarchy, NodeId, NodeId, NodeId) {
    let mut h = Hierarchy::new();
    let shoulder = h
        .create(
            NodeId::WORLD,
            "shoulder",
            rotational(),
            translation(0.0, 0.0, 1.0),
        )
        .unwrap();
    let elbow = h
        .create(shoulder, "elbow", rotational(), translation(2.0, 0.0, 0.0))
        .unwrap();
    let hand = h
        .create(elbow, "hand", NodeKind::Neutral, translation(1.0, 0.0, 0.0))
        .unwrap();
    (h, shoulder, elbow, hand)
}

#[test]
fn arm_world_poses_by_hand() {
    let (mut h, shoulder, elbow, hand) = arm();
    // At rest the hand is at (3, 0, 1).
    let rest = h.world_from_node(hand).unwrap();
    assert!(rest
        .transform_point3(DVec3::ZERO)
        .abs_diff_eq(DVec3::new(3.0, 0.0, 1.0), EPS));
    // Shoulder +90 degrees: the elbow at (0, 2, 1); elbow -90: the elbow
    // frame (after its motion) has the world's axes again, and the last
    // link points along +x, so the hand is at (1, 2, 1).
    h.set_dofs(&[shoulder, elbow], &[FRAC_PI_2, -FRAC_PI_2])
        .unwrap();
    assert_close(
        h.world_from_node(shoulder).unwrap(),
        DMat4::from_rotation_translation(
            DQuat::from_rotation_z(FRAC_PI_2),
            DVec3::new(0.0, 0.0, 1.0),
        ),
    );
    assert_close(
        h.world_from_node(elbow).unwrap(),
        DMat4::from_translation(DVec3::new(0.0, 2.0, 1.0)),
    );
    assert_close(
        h.world_from_node(hand).unwrap(),
        DMat4::from_translation(DVec3::new(1.0, 2.0, 1.0)),
    );
    let global = h.global(hand).unwrap();
    assert_close(
        global.inverse,
        DMat4::from_translation(DVec3::new(-1.0, -2.0, -1.0)),
    );
    // The hand seen from the shoulder frame (turned by 90 degrees about z
    // at (0, 0, 1)): world (1, 2, 1) is shoulder (2, -1, 0).
    let shoulder_from_hand = h.a_from_b(shoulder, hand).unwrap();
    assert!(shoulder_from_hand
        .transform_point3(DVec3::ZERO)
        .abs_diff_eq(DVec3::new(2.0, -1.0, 0.0), EPS));
}

#[test]
fn translational_joint_moves_along_local_z() {
    let mut h = Hierarchy::new();
    // The joint's z axis is the world's x axis (initial turn of 90 degrees
    // about y), at (0, 1, 0).
    let slider = h
        .create(
            NodeId::WORLD,
            "slider",
            NodeKind::Joint {
                kind: JointKind::Translational,
                limits: [0.0, 1.0],
            },
            Dit::rigid(DQuat::from_rotation_y(FRAC_PI_2), DVec3::Y),
        )
        .unwrap();
    h.set_dof(slider, 0.25).unwrap();
    let p = h
        .world_from_node(slider)
        .unwrap()
        .transform_point3(DVec3::ZERO);
    assert!(p.abs_diff_eq(DVec3::new(0.25, 1.0, 0.0), EPS), "{p}");
}

#[test]
fn refused_operations_change_nothing() {
    let (mut h, shoulder, elbow, hand) = arm();
    h.set_dof(shoulder, 1.0).unwrap();
    assert_eq!(h.set_dof(shoulder, 4.0), Err(HierarchyError::OutsideLimits));
    assert_eq!(
        h.set_dof(shoulder, f64::NAN),
        Err(HierarchyError::NotFinite)
    );
    assert_eq!(h.set_dof(hand, 0.0), Err(HierarchyError::NotAJoint));
    assert_eq!(
        h.set_dofs(&[shoulder, elbow], &[0.5, 9.0]),
        Err(HierarchyError::OutsideLimits)
    );
    assert_eq!(
        h.set_dofs(&[shoulder], &[0.5, 0.1]),
        Err(HierarchyError::LengthMismatch)
    );
    assert_eq!(h.dof(shoulder), Ok(1.0));
    assert_eq!(h.dof(elbow), Ok(0.0));
    assert_eq!(
        h.create(shoulder, "elbow", NodeKind::Neutral, Dit::IDENTITY),
        Err(HierarchyError::DuplicateName)
    );
    let figure = h
        .create(
            hand,
            "glove",
            NodeKind::Figure { structure: 7 },
            Dit::IDENTITY,
        )
        .unwrap();
    assert_eq!(
        h.create(figure, "finger", NodeKind::Neutral, Dit::IDENTITY),
        Err(HierarchyError::TerminalHasNoChildren)
    );
    let not_inverse = Dit {
        direct: DMat4::from_translation(DVec3::X),
        inverse: DMat4::IDENTITY,
    };
    assert_eq!(
        h.create(hand, "bad", NodeKind::Neutral, not_inverse),
        Err(HierarchyError::InvalidTransform)
    );
    assert_eq!(
        h.create(
            hand,
            "bad",
            NodeKind::Joint {
                kind: JointKind::Rotational,
                limits: [1.0, -1.0]
            },
            Dit::IDENTITY
        ),
        Err(HierarchyError::InvalidLimits)
    );
    let free = h
        .create(
            hand,
            "free",
            NodeKind::Free { scalable: false },
            Dit::IDENTITY,
        )
        .unwrap();
    assert_eq!(
        h.set_free(
            free,
            Dit::scaled(DQuat::IDENTITY, DVec3::ZERO, DVec3::splat(2.0))
        ),
        Err(HierarchyError::InvalidTransform)
    );
    assert_eq!(h.free(free), Ok(Dit::IDENTITY));
    assert_eq!(h.node("bad"), None);
    assert_eq!(h.len(), 6);
}

#[test]
fn accessors_follow_the_tree() {
    let (h, shoulder, elbow, hand) = arm();
    assert_eq!(h.node("elbow"), Some(elbow));
    assert_eq!(h.name(hand), Ok("hand"));
    assert_eq!(h.father(elbow), Ok(Some(shoulder)));
    assert_eq!(h.father(NodeId::WORLD), Ok(None));
    assert_eq!(h.children(NodeId::WORLD), Ok(&[shoulder][..]));
    assert_eq!(h.kind(hand), Ok(&NodeKind::Neutral));
    assert_eq!(h.limits(elbow), Ok([-3.0, 3.0]));
}

fn origin(h: &mut Hierarchy, id: NodeId) -> DVec3 {
    h.world_from_node(id).unwrap().transform_point3(DVec3::ZERO)
}

fn assert_point(actual: DVec3, expected: DVec3) {
    assert!(actual.abs_diff_eq(expected, EPS), "{actual} != {expected}");
}

#[test]
fn memorisation_keeps_two_steps_and_derives() {
    let (mut h, shoulder, _, hand) = arm();
    h.set_dof(shoulder, 0.05).unwrap();
    h.set_dof(shoulder, 0.1).unwrap();
    h.end_step();
    h.set_dof(shoulder, 0.3).unwrap();
    h.end_step();
    h.set_dof(shoulder, 0.6).unwrap();
    // Only the value at the end of each step is memorised.
    assert_eq!(h.dof_history(shoulder), Ok([0.6, 0.3, 0.1]));
    // dt = 0.5: (0.6 - 0.3) / 0.5 and (0.6 - 0.6 + 0.1) / 0.25.
    let (velocity, acceleration) = h.dof_derivatives(shoulder, 0.5).unwrap();
    assert!((velocity - 0.6).abs() < EPS && (acceleration - 0.4).abs() < EPS);
    assert_eq!(
        h.dof_derivatives(shoulder, 0.0),
        Err(HierarchyError::InvalidTimeStep)
    );
    // One step back the shoulder was at 0.3: the hand 3 from the axis.
    let back = h.state_steps_back(hand, 1).unwrap();
    assert_point(
        back.direct.transform_point3(DVec3::ZERO),
        DVec3::new(3.0 * 0.3_f64.cos(), 3.0 * 0.3_f64.sin(), 1.0),
    );
    assert_close(back.direct * back.inverse, DMat4::IDENTITY);
    assert_close(
        h.state_steps_back(hand, 0).unwrap().direct,
        h.world_from_node(hand).unwrap(),
    );
    assert_eq!(
        h.state_steps_back(hand, 3),
        Err(HierarchyError::HistoryTooDeep)
    );
    // Steps without sets make the memory catch up.
    h.end_step();
    assert_eq!(h.dof_history(shoulder), Ok([0.6, 0.6, 0.3]));
    h.end_step();
    assert_eq!(h.dof_history(shoulder), Ok([0.6, 0.6, 0.6]));
}

#[test]
fn free_history_memorises_dits() {
    let mut h = Hierarchy::new();
    let body = h
        .create(
            NodeId::WORLD,
            "body",
            NodeKind::Free { scalable: true },
            Dit::IDENTITY,
        )
        .unwrap();
    let first = translation(1.0, 0.0, 0.0);
    let second = Dit::scaled(DQuat::IDENTITY, DVec3::ZERO, DVec3::splat(2.0));
    h.set_free(body, first).unwrap();
    h.end_step();
    h.set_free(body, second).unwrap();
    let [now, one, two] = h.free_history(body).unwrap();
    assert_close(now.direct, second.direct);
    assert_close(one.direct, first.direct);
    assert_close(two.direct, DMat4::IDENTITY);
    assert_close(h.state_steps_back(body, 1).unwrap().direct, first.direct);
    assert_close(h.world_from_node(body).unwrap(), second.direct);
    assert_close(h.global(body).unwrap().inverse, second.inverse);
}

#[test]
fn transient_state_beside_the_current_one() {
    let (mut h, shoulder, elbow, hand) = arm();
    h.transient_set(elbow, TransientValue::Dof(FRAC_PI_2))
        .unwrap();
    // Current hand at (3, 0, 1); transient elbow turned 90: (2, 1, 1).
    assert_point(origin(&mut h, hand), DVec3::new(3.0, 0.0, 1.0));
    let transient = h.transient_world_from_node(hand).unwrap();
    assert_point(
        transient.transform_point3(DVec3::ZERO),
        DVec3::new(2.0, 1.0, 1.0),
    );
    assert_eq!(h.transient_influenced(hand), Ok(true));
    assert_eq!(h.transient_influenced(shoulder), Ok(false));
    assert_close(
        h.transient_world_from_node(shoulder).unwrap(),
        h.world_from_node(shoulder).unwrap(),
    );
    assert_eq!(h.transient_nodes(), vec![elbow]);
    // Moving the current shoulder moves both: the transient hand is then
    // at the elbow (0, 2, 1) plus the last link turned by 180: (-1, 2, 1).
    h.set_dof(shoulder, FRAC_PI_2).unwrap();
    assert_point(origin(&mut h, hand), DVec3::new(0.0, 3.0, 1.0));
    let transient = h.transient_global(hand).unwrap();
    assert_point(
        transient.direct.transform_point3(DVec3::ZERO),
        DVec3::new(-1.0, 2.0, 1.0),
    );
    assert_close(transient.direct * transient.inverse, DMat4::IDENTITY);
    h.transient_validate(elbow).unwrap();
    assert_eq!(h.dof(elbow), Ok(FRAC_PI_2));
    assert_point(origin(&mut h, hand), DVec3::new(-1.0, 2.0, 1.0));
    assert_eq!(h.transient_influenced(hand), Ok(false));
    assert_eq!(
        h.transient_validate(elbow),
        Err(HierarchyError::NotTransient)
    );
    // Discarding leaves the current state.
    h.transient_set(shoulder, TransientValue::Dof(0.0)).unwrap();
    assert_point(
        h.transient_world_from_node(hand)
            .unwrap()
            .transform_point3(DVec3::ZERO),
        DVec3::new(2.0, 1.0, 1.0),
    );
    h.transient_discard(shoulder).unwrap();
    assert_point(
        h.transient_world_from_node(hand)
            .unwrap()
            .transform_point3(DVec3::ZERO),
        DVec3::new(-1.0, 2.0, 1.0),
    );
    assert_eq!(
        h.transient_set(shoulder, TransientValue::Dof(5.0)),
        Err(HierarchyError::OutsideLimits)
    );
    assert_eq!(
        h.transient_set(shoulder, TransientValue::Variable(Dit::IDENTITY)),
        Err(HierarchyError::TransientMismatch)
    );
    assert_eq!(
        h.transient_set(hand, TransientValue::Dof(0.0)),
        Err(HierarchyError::NotAJoint)
    );
    assert!(h.transient_nodes().is_empty());
}

#[test]
fn transient_free_variable() {
    let mut h = Hierarchy::new();
    let body = free_body(&mut h);
    let tip = h
        .create(body, "tip", NodeKind::Neutral, translation(0.0, 0.0, 2.0))
        .unwrap();
    h.transient_set(body, TransientValue::Variable(translation(1.0, 0.0, 0.0)))
        .unwrap();
    assert_point(
        h.transient_world_from_node(tip)
            .unwrap()
            .transform_point3(DVec3::ZERO),
        DVec3::new(1.0, 0.0, 2.0),
    );
    assert_point(origin(&mut h, tip), DVec3::new(0.0, 0.0, 2.0));
    assert_eq!(
        h.transient_value(body).unwrap(),
        Some(TransientValue::Variable(translation(1.0, 0.0, 0.0)))
    );
    h.transient_validate(body).unwrap();
    assert_point(origin(&mut h, tip), DVec3::new(1.0, 0.0, 2.0));
    assert_eq!(h.transient_value(body).unwrap(), None);
}

#[test]
fn delete_and_rename() {
    let (mut h, shoulder, elbow, hand) = arm();
    assert_eq!(
        h.delete(NodeId::WORLD),
        Err(HierarchyError::WorldIsInvariant)
    );
    h.rename(hand, "palm").unwrap();
    assert_eq!(h.node("hand"), None);
    assert_eq!(h.node("palm"), Some(hand));
    assert_eq!(h.rename(hand, "elbow"), Err(HierarchyError::DuplicateName));
    h.delete(elbow).unwrap();
    assert_eq!(h.len(), 2);
    assert_eq!(h.children(shoulder), Ok(&[][..]));
    assert_eq!(h.node("palm"), None);
    assert_eq!(h.dof(elbow), Err(HierarchyError::UnknownNode));
    assert_eq!(h.world_from_node(hand), Err(HierarchyError::UnknownNode));
    // The slots are reused with a new generation.
    let again = h
        .create(shoulder, "elbow", rotational(), translation(2.0, 0.0, 0.0))
        .unwrap();
    assert_ne!(again, elbow);
    assert_eq!(h.dof(elbow), Err(HierarchyError::UnknownNode));
    assert_point(origin(&mut h, again), DVec3::new(2.0, 0.0, 1.0));
}

#[test]
fn transfer_keeps_the_world_situation() {
    let (mut h, shoulder, _, hand) = arm();
    h.set_dof(shoulder, FRAC_PI_2).unwrap();
    let table = h
        .create(
            NodeId::WORLD,
            "table",
            NodeKind::Neutral,
            translation(5.0, 0.0, 0.0),
        )
        .unwrap();
    let before = h.world_from_node(hand).unwrap();
    assert_eq!(h.transfer(hand, table), Ok(table));
    assert_close(h.world_from_node(hand).unwrap(), before);
    // The hand (turned 90 at (0, 3, 1)) seen from the table at (5, 0, 0).
    assert_close(
        h.initial(hand).unwrap().direct,
        DMat4::from_rotation_translation(
            DQuat::from_rotation_z(FRAC_PI_2),
            DVec3::new(-5.0, 3.0, 1.0),
        ),
    );
    // The arm no longer carries it.
    h.set_dof(shoulder, 0.0).unwrap();
    assert_close(h.world_from_node(hand).unwrap(), before);
    assert_eq!(h.father(hand), Ok(Some(table)));
    // A terminal new father: a NEUTRAL node at the cup's location.
    let cup = h
        .create(
            table,
            "cup",
            NodeKind::Figure { structure: 3 },
            translation(1.0, 1.0, 0.0),
        )
        .unwrap();
    let holder = h.transfer(hand, cup).unwrap();
    assert_ne!(holder, cup);
    assert_eq!(h.kind(holder), Ok(&NodeKind::Neutral));
    assert_eq!(h.father(holder), Ok(Some(table)));
    assert_eq!(h.father(hand), Ok(Some(holder)));
    assert_close(
        h.initial(holder).unwrap().direct,
        h.initial(cup).unwrap().direct,
    );
    assert_close(h.world_from_node(hand).unwrap(), before);
    assert_close(
        h.a_from_b(cup, hand).unwrap(),
        h.a_from_b(holder, hand).unwrap(),
    );
    assert_eq!(h.transfer(table, hand), Err(HierarchyError::Cycle));
    assert_eq!(h.transfer(table, table), Err(HierarchyError::Cycle));
    assert_eq!(
        h.transfer(NodeId::WORLD, table),
        Err(HierarchyError::WorldIsInvariant)
    );
}

#[test]
fn docked_arm_hangs_from_its_hand() {
    let (mut h, shoulder, elbow, hand) = arm();
    let head = h
        .create(
            shoulder,
            "head",
            NodeKind::Neutral,
            translation(0.0, 1.0, 0.0),
        )
        .unwrap();
    let thumb = h
        .create(hand, "thumb", NodeKind::Neutral, translation(0.0, 0.5, 0.0))
        .unwrap();
    h.dock(hand).unwrap();
    assert_eq!(h.dock_of(head), Ok(Some(hand)));
    let hand_before = h.world_from_node(hand).unwrap();
    // Bending the elbow by +90 turns the upper arm about the elbow (2, 0, 1)
    // by -90: the shoulder goes from (0, 0, 1) to (2, 2, 1), its frame
    // turned by -90, and the head (0, 1, 0) in it to (3, 2, 1).
    h.set_dof(elbow, FRAC_PI_2).unwrap();
    assert_close(h.world_from_node(hand).unwrap(), hand_before);
    assert_point(origin(&mut h, thumb), DVec3::new(3.0, 0.5, 1.0));
    assert_close(
        h.world_from_node(shoulder).unwrap(),
        DMat4::from_rotation_translation(
            DQuat::from_rotation_z(-FRAC_PI_2),
            DVec3::new(2.0, 2.0, 1.0),
        ),
    );
    assert_point(origin(&mut h, head), DVec3::new(3.0, 2.0, 1.0));
    assert_point(origin(&mut h, elbow), DVec3::new(2.0, 0.0, 1.0));
    let global = h.global(shoulder).unwrap();
    assert_close(global.direct * global.inverse, DMat4::IDENTITY);
    assert_close(
        h.state_steps_back(shoulder, 0).unwrap().direct,
        global.direct,
    );
    // The elbow's branch holds the dock: moving it would cut the dock path.
    assert_eq!(
        h.transfer(elbow, NodeId::WORLD),
        Err(HierarchyError::Docked)
    );
    assert_eq!(h.undock(elbow), Err(HierarchyError::NotDocked));
    assert_eq!(h.dock(NodeId::WORLD), Err(HierarchyError::WorldIsInvariant));
    // Undocked, the arm stays where it is and hangs from the shoulder
    // again: straightening the elbow moves the hand to (2, -1, 1).
    h.undock(hand).unwrap();
    assert_eq!(h.dock_of(hand), Ok(None));
    assert_close(h.world_from_node(shoulder).unwrap(), global.direct);
    assert_close(h.world_from_node(hand).unwrap(), hand_before);
    h.set_dof(elbow, 0.0).unwrap();
    assert_point(origin(&mut h, hand), DVec3::new(2.0, -1.0, 1.0));
}

#[test]
fn deleting_the_dock_undocks() {
    let (mut h, shoulder, elbow, hand) = arm();
    h.dock(hand).unwrap();
    h.set_dof(elbow, FRAC_PI_2).unwrap();
    let shoulder_pose = h.world_from_node(shoulder).unwrap();
    h.delete(hand).unwrap();
    assert_eq!(h.dock_of(elbow), Ok(None));
    assert_close(h.world_from_node(shoulder).unwrap(), shoulder_pose);
    // The dock moves with `dock`: docking the elbow frees the hand's place.
    h.dock(elbow).unwrap();
    h.dock(shoulder).unwrap();
    assert_eq!(h.dock_of(elbow), Ok(Some(shoulder)));
    h.set_dof(elbow, 0.0).unwrap();
    assert_close(h.world_from_node(shoulder).unwrap(), shoulder_pose);
}

#[test]
fn terminals_share_a_datum() {
    let (mut h, shoulder, _, hand) = arm();
    let glove = h
        .create(
            hand,
            "glove",
            NodeKind::Figure { structure: 7 },
            Dit::IDENTITY,
        )
        .unwrap();
    let badge = h
        .share(shoulder, "badge", glove, translation(0.0, 0.0, 0.5))
        .unwrap();
    let other = h
        .create(
            hand,
            "ring",
            NodeKind::Figure { structure: 8 },
            Dit::IDENTITY,
        )
        .unwrap();
    assert_eq!(h.kind(badge), Ok(&NodeKind::Figure { structure: 7 }));
    assert_eq!(h.sharing(glove), Ok(&[glove, badge][..]));
    assert_eq!(h.sharing(other), Ok(&[other][..]));
    assert_point(origin(&mut h, glove), DVec3::new(3.0, 0.0, 1.0));
    assert_point(origin(&mut h, badge), DVec3::new(0.0, 0.0, 1.5));
    let bytes: std::sync::Arc<[u8]> = std::sync::Arc::from(&b"mesh"[..]);
    let a = h
        .create(
            hand,
            "a",
            NodeKind::Terminal {
                type_id: 1,
                data: bytes.clone(),
            },
            Dit::IDENTITY,
        )
        .unwrap();
    let b = h.share(NodeId::WORLD, "b", a, Dit::IDENTITY).unwrap();
    assert_eq!(h.sharing(b), Ok(&[a, b][..]));
    assert_eq!(
        h.share(hand, "c", shoulder, Dit::IDENTITY),
        Err(HierarchyError::NotShareable)
    );
    h.delete(glove).unwrap();
    assert_eq!(h.sharing(badge), Ok(&[badge][..]));
}

#[test]
fn update_recomputes_only_the_marked_subtree() {
    let (mut h, shoulder, elbow, hand) = arm();
    let head = h
        .create(
            shoulder,
            "head",
            NodeKind::Neutral,
            translation(0.0, 1.0, 0.0),
        )
        .unwrap();
    h.update();
    // Poison the stored globals: what the update recomputes loses the
    // poison, what it leaves keeps it.
    let poison = dit::AffineDit {
        direct: glam::DAffine3::from_translation(DVec3::splat(99.0)),
        inverse: glam::DAffine3::IDENTITY,
    };
    for id in [shoulder, head, hand] {
        h.global[id.index as usize] = poison;
    }
    h.set_dof(elbow, FRAC_PI_2).unwrap();
    h.update();
    assert_eq!(h.global[shoulder.index as usize], poison);
    assert_eq!(h.global[head.index as usize], poison);
    assert_ne!(h.global[hand.index as usize], poison);
    assert!(h.marked.is_empty());
}

#[test]
fn degenerate_dits_are_refused() {
    let mut h = Hierarchy::new();
    let zero_rotation = Dit::rigid(DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0), DVec3::ZERO);
    assert_eq!(
        h.create(NodeId::WORLD, "a", NodeKind::Neutral, zero_rotation),
        Err(HierarchyError::InvalidTransform)
    );
    let free = h
        .create(
            NodeId::WORLD,
            "f",
            NodeKind::Free { scalable: true },
            Dit::IDENTITY,
        )
        .unwrap();
    let flat = Dit::scaled(DQuat::IDENTITY, DVec3::ZERO, DVec3::new(1.0, 0.0, 1.0));
    assert_eq!(
        h.set_free(free, flat),
        Err(HierarchyError::InvalidTransform)
    );
    let projective = Dit {
        direct: DMat4::perspective_rh(1.0, 1.0, 0.1, 10.0),
        inverse: DMat4::perspective_rh(1.0, 1.0, 0.1, 10.0).inverse(),
    };
    assert_eq!(
        h.set_free(free, projective),
        Err(HierarchyError::InvalidTransform)
    );
    assert_eq!(h.len(), 2);
}

#[test]
fn local_docking_of_a_branch() {
    // The arm of `arm()` carried by a FREE body at the origin.
    let mut h = Hierarchy::new();
    let body = free_body(&mut h);
    let shoulder = h
        .create(body, "shoulder", rotational(), translation(0.0, 0.0, 1.0))
        .unwrap();
    let elbow = h
        .create(shoulder, "elbow", rotational(), translation(2.0, 0.0, 0.0))
        .unwrap();
    let hand = h
        .create(elbow, "hand", NodeKind::Neutral, translation(1.0, 0.0, 0.0))
        .unwrap();
    assert_eq!(
        h.dock_branch(hand, shoulder),
        Err(HierarchyError::UnknownNode)
    );
    h.dock_branch(shoulder, hand).unwrap();
    assert_eq!(h.docks(), vec![(shoulder, hand)]);
    assert_eq!(h.dock_of(elbow), Ok(Some(hand)));
    assert_eq!(h.dock_of(body), Ok(None));
    // A second dock path through the shoulder is refused.
    assert_eq!(h.dock(elbow), Err(HierarchyError::Docked));
    // As in `docked_arm_hangs_from_its_hand`: the elbow at +90 swings the
    // shoulder to (2, 2, 1) about the elbow while the hand stays.
    h.set_dof(elbow, FRAC_PI_2).unwrap();
    assert_point(origin(&mut h, hand), DVec3::new(3.0, 0.0, 1.0));
    assert_point(origin(&mut h, shoulder), DVec3::new(2.0, 2.0, 1.0));
    // The branch still follows the body: lifting it by 5 lifts everything.
    h.set_free(body, translation(0.0, 0.0, 5.0)).unwrap();
    assert_point(origin(&mut h, hand), DVec3::new(3.0, 0.0, 6.0));
    assert_point(origin(&mut h, shoulder), DVec3::new(2.0, 2.0, 6.0));
    assert_point(origin(&mut h, elbow), DVec3::new(2.0, 0.0, 6.0));
    // A transient elbow moves the transient shoulder, not the hand.
    h.transient_set(elbow, TransientValue::Dof(0.0)).unwrap();
    assert_point(
        h.transient_world_from_node(shoulder)
            .unwrap()
            .transform_point3(DVec3::ZERO),
        DVec3::new(0.0, 0.0, 6.0),
    );
    assert_point(
        h.transient_world_from_node(hand)
            .unwrap()
            .transform_point3(DVec3::ZERO),
        DVec3::new(3.0, 0.0, 6.0),
    );
    assert_eq!(h.transient_influenced(body), Ok(false));
    h.transient_discard(elbow).unwrap();
    h.undock(hand).unwrap();
    assert_point(origin(&mut h, shoulder), DVec3::new(2.0, 2.0, 6.0));
    h.set_dof(elbow, 0.0).unwrap();
    assert_point(origin(&mut h, hand), DVec3::new(2.0, -1.0, 6.0));
}

#[test]
fn shared_sub_hierarchy_through_instances() {
    // The arm as a model, its root turned about z by 90 degrees at
    // (0, 0, 1); two instances place it twice.
    let (mut h, shoulder, _, hand) = arm();
    h.set_dof(shoulder, FRAC_PI_2).unwrap();
    let left = h
        .create(
            NodeId::WORLD,
            "left",
            NodeKind::Neutral,
            translation(-5.0, 0.0, 0.0),
        )
        .unwrap();
    let right = h
        .create(
            NodeId::WORLD,
            "right",
            NodeKind::Neutral,
            Dit::rigid(DQuat::from_rotation_z(FRAC_PI_2), DVec3::new(5.0, 0.0, 0.0)),
        )
        .unwrap();
    // Sub-global of the hand: 3 along the shoulder's x axis.
    let through_left = h.instance_global(left, hand).unwrap();
    assert_close(
        through_left.direct,
        DMat4::from_translation(DVec3::new(-2.0, 0.0, 0.0)),
    );
    assert_close(through_left.direct * through_left.inverse, DMat4::IDENTITY);
    let through_right = h.instance_global(right, hand).unwrap();
    assert_close(
        through_right.direct,
        DMat4::from_rotation_translation(
            DQuat::from_rotation_z(FRAC_PI_2),
            DVec3::new(5.0, 3.0, 0.0),
        ),
    );
    // The model's root seen through an instance is the instance.
    assert_close(
        h.instance_global(right, shoulder).unwrap().direct,
        h.world_from_node(right).unwrap(),
    );
}
