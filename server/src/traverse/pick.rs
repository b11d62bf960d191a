//! Pick: which primitive of a draw list a device point picks, and its pick
//! path (ISO 9592 4.10).
//!
//! Pick works on the draw list traversal made for the picture, and on the
//! device-space triangles tessellation makes of each item, so it sees what
//! the renderers draw: the same transforms, clipping, line widths and
//! marker sizes. An item is picked when one of its triangles meets the
//! aperture, the closed square of half side `aperture` pixels about the
//! point (an aperture of 0 is the point itself). Later items are drawn over
//! earlier ones, so the last item in drawing order that is hit wins.
//!
//! Only detectable primitives can be picked: those whose name set meets the
//! pick filter's inclusion set and misses its exclusion set (so, as in ISO
//! 9592, a primitive with an empty name set, or any primitive while the
//! inclusion set is empty, is not detectable). Invisible primitives are not
//! in the draw list, so they are never picked.
//!
//! A pick path runs from the posted root to the picked primitive: one
//! [`PickStep`] for each `execute_structure` element passed through and
//! one for the primitive, each with the pick identifier in force at that
//! element. [`arrange`] puts it in the device's order and cuts it to a
//! depth.

use glam::{Mat4, Vec2};
use phigs_protocol::{NameFilter, PathOrder, PickStep};

use super::{selects, DrawItem, DrawList};
use crate::render::{tessellate, DeviceVertex, Viewport};

/// Where an operator picks: a point in device coordinates (pixels, y up,
/// origin at the lower left of the display surface) and the half side of
/// the square aperture about it, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickPoint {
    /// The point, in device coordinates.
    pub point: Vec2,
    /// Half the side of the aperture square, 0 or more.
    pub aperture: f32,
}

/// The topmost detectable item of `list` that the aperture meets, on a
/// display surface of `surface`'s size.
pub fn pick<'a>(
    list: &'a DrawList,
    surface: &Viewport,
    at: PickPoint,
    filter: &NameFilter,
) -> Option<&'a DrawItem> {
    // Frames have y down from the top.
    let centre = Vec2::new(at.point.x, surface.height as f32 - at.point.y);
    let aperture = Square {
        min: centre - at.aperture,
        max: centre + at.aperture,
    };
    let mut one = DrawList {
        items: Vec::with_capacity(1),
        transforms: vec![Mat4::IDENTITY],
        executions: Vec::new(),
        surfaces: list.surfaces.clone(),
        viewing: list.viewing.clone(),
    };
    list.items.iter().rev().find(|item| {
        if !selects(filter, &item.names) {
            return false;
        }
        one.items.clear();
        one.items.push(DrawItem {
            transform: 0,
            executed_by: DrawItem::POSTED_ROOT,
            ..(*item).clone()
        });
        one.transforms[0] = list.world_from_model(item);
        let frame = tessellate(&one, surface, [0.0; 3]);
        frame
            .vertices
            .chunks_exact(3)
            .any(|triangle| aperture.meets(triangle))
    })
}

/// The pick path of `item`, from the posted root down to the primitive.
pub fn pick_path(list: &DrawList, item: &DrawItem) -> Vec<PickStep> {
    let step = |structure, pick_id, element: u32| PickStep {
        structure,
        pick_id,
        element: i32::try_from(element).unwrap_or(i32::MAX),
    };
    let mut path = vec![step(
        item.element.structure,
        item.pick_id,
        item.element.element,
    )];
    let mut executed_by = item.executed_by;
    // A chain goes through each execution at most once.
    while path.len() <= list.executions.len() {
        let Some(execution) = list.executions.get(executed_by as usize) else {
            break;
        };
        path.push(step(
            execution.step.structure,
            execution.pick_id,
            execution.step.element,
        ));
        executed_by = execution.executed_by;
    }
    path.reverse();
    path
}

/// The top-down pick path `path` in `order` (TOP_FIRST: root first;
/// BOTTOM_FIRST: the picked primitive first), cut to its first `depth`
/// steps in that order; a depth of 0 keeps the whole path.
pub fn arrange(mut path: Vec<PickStep>, order: PathOrder, depth: usize) -> Vec<PickStep> {
    if order == PathOrder::BottomFirst {
        path.reverse();
    }
    if depth > 0 {
        path.truncate(depth);
    }
    path
}

/// A closed axis-aligned square in frame pixels.
struct Square {
    min: Vec2,
    max: Vec2,
}

impl Square {
    /// Whether the closed triangle meets the square (separating axes: the
    /// square's two and the triangle's edge normals).
    fn meets(&self, triangle: &[DeviceVertex]) -> bool {
        let corners: Vec<Vec2> = triangle.iter().map(|v| Vec2::from(v.position)).collect();
        let (lo, hi) = corners.iter().fold(
            (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
            |(lo, hi), &c| (lo.min(c), hi.max(c)),
        );
        if hi.x < self.min.x || lo.x > self.max.x || hi.y < self.min.y || lo.y > self.max.y {
            return false;
        }
        let square = [
            self.min,
            Vec2::new(self.max.x, self.min.y),
            self.max,
            Vec2::new(self.min.x, self.max.y),
        ];
        let span = |points: &[Vec2], axis: Vec2| {
            points
                .iter()
                .map(|p| p.dot(axis))
                .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), d| {
                    (lo.min(d), hi.max(d))
                })
        };
        (0..corners.len()).all(|k| {
            let edge = corners[(k + 1) % corners.len()] - corners[k];
            let axis = edge.perp();
            let (t_lo, t_hi) = span(&corners, axis);
            let (s_lo, s_hi) = span(&square, axis);
            t_hi >= s_lo && s_hi >= t_lo
        })
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use glam::Vec3;
    use phigs_protocol::InteriorStyle;

    use super::*;
    use crate::traverse::{ClipVolume, Colour, Execution, PathStep, Primitive};

    const SURFACE: Viewport = Viewport {
        width: 100,
        height: 100,
    };

    /// Detects name 1.
    fn filter() -> NameFilter {
        NameFilter {
            inclusion: vec![1],
            exclusion: vec![],
        }
    }

    fn points(xy: &[(f32, f32)]) -> Arc<[Vec3]> {
        xy.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect()
    }

    /// An item of structure 1, element `element`, with name set {1}.
    fn item(primitive: Primitive, element: u32) -> DrawItem {
        DrawItem {
            primitive,
            transform: 0,
            colour: Colour {
                index: Some(1),
                rgb: [1.0; 3],
            },
            view_index: 0,
            pick_id: 0,
            hlhsr_id: 0,
            highlighted: false,
            names: [1].into_iter().collect(),
            clip: ClipVolume::default(),
            element: PathStep {
                structure: 1,
                element,
            },
            executed_by: DrawItem::POSTED_ROOT,
            surface: 0,
        }
    }

    /// A solid square covering device x and y 20..60 (world 0.2..0.6).
    fn square(element: u32) -> DrawItem {
        item(
            Primitive::FillArea {
                points: points(&[(0.2, 0.2), (0.6, 0.2), (0.6, 0.6), (0.2, 0.6)]),
                style: InteriorStyle::Solid,
                style_index: 1,
                pattern: None,
                edge: None,
            },
            element,
        )
    }

    /// A horizontal polyline 3 px wide along device y = 80, x 10..90: it
    /// covers y 78.5..81.5 and x 8.5..91.5 (square caps).
    fn line(element: u32) -> DrawItem {
        item(
            Primitive::Polyline {
                points: points(&[(0.1, 0.8), (0.9, 0.8)]),
                linetype: 1,
                width: 3.0,
            },
            element,
        )
    }

    /// A plus marker 11 px across at device (80, 30): bars 1 px wide
    /// reaching 5.5 px from the centre.
    fn marker(element: u32) -> DrawItem {
        item(
            Primitive::Polymarker {
                points: points(&[(0.8, 0.3)]),
                marker_type: 2,
                size: 11.0,
            },
            element,
        )
    }

    fn list(items: Vec<DrawItem>) -> DrawList {
        DrawList {
            items,
            transforms: vec![Mat4::IDENTITY],
            ..DrawList::default()
        }
    }

    /// The element picked at device (x, y) with `aperture`.
    fn picked(list: &DrawList, x: f32, y: f32, aperture: f32, filter: &NameFilter) -> Option<u32> {
        let at = PickPoint {
            point: Vec2::new(x, y),
            aperture,
        };
        pick(list, &SURFACE, at, filter).map(|item| item.element.element)
    }

    #[test]
    fn points_inside_on_and_near_primitives_pick_them() {
        let list = list(vec![square(1), line(2), marker(3)]);
        let f = filter();
        assert_eq!(picked(&list, 40.0, 40.0, 0.0, &f), Some(1));
        assert_eq!(picked(&list, 20.0, 59.0, 0.0, &f), Some(1));
        assert_eq!(picked(&list, 50.0, 81.0, 0.0, &f), Some(2));
        assert_eq!(picked(&list, 50.0, 78.6, 0.0, &f), Some(2));
        // 2.5 px below the line's edge: missed by a point, met by an
        // aperture of half side 3.
        assert_eq!(picked(&list, 50.0, 76.0, 0.0, &f), None);
        assert_eq!(picked(&list, 50.0, 76.0, 3.0, &f), Some(2));
        // The plus's horizontal bar is y 29.5..30.5, x 74.5..85.5.
        assert_eq!(picked(&list, 84.0, 30.0, 0.0, &f), Some(3));
        // Between the bars a point misses; the square 80..86 x 30..36 of half
        // side 3 reaches the vertical bar.
        assert_eq!(picked(&list, 83.0, 33.0, 0.0, &f), None);
        assert_eq!(picked(&list, 83.0, 33.0, 3.0, &f), Some(3));
        assert_eq!(picked(&list, 5.0, 5.0, 4.0, &f), None);
        assert_eq!(picked(&list, 95.0, 50.0, 1.0, &f), None);
    }

    #[test]
    fn the_topmost_hit_wins() {
        let mut on_top = square(2);
        on_top.primitive = Primitive::FillArea {
            points: points(&[(0.4, 0.4), (0.8, 0.4), (0.8, 0.8), (0.4, 0.8)]),
            style: InteriorStyle::Solid,
            style_index: 1,
            pattern: None,
            edge: None,
        };
        let list = list(vec![square(1), on_top]);
        assert_eq!(picked(&list, 50.0, 50.0, 0.0, &filter()), Some(2));
        assert_eq!(picked(&list, 30.0, 30.0, 0.0, &filter()), Some(1));
        assert_eq!(picked(&list, 70.0, 70.0, 0.0, &filter()), Some(2));
    }

    #[test]
    fn undetectable_primitives_are_skipped() {
        let mut excluded = square(2);
        excluded.names = [1, 5].into_iter().collect();
        let mut nameless = square(3);
        nameless.names = Default::default();
        let list = list(vec![square(1), excluded, nameless]);
        let f = NameFilter {
            inclusion: vec![1],
            exclusion: vec![5],
        };
        assert_eq!(picked(&list, 40.0, 40.0, 0.0, &f), Some(1));
        assert_eq!(picked(&list, 40.0, 40.0, 0.0, &NameFilter::default()), None);
        assert_eq!(
            picked(
                &list,
                40.0,
                40.0,
                0.0,
                &NameFilter {
                    inclusion: vec![5],
                    exclusion: vec![],
                }
            ),
            Some(2)
        );
    }

    #[test]
    fn hollow_fills_are_picked_on_their_boundary_only() {
        let mut hollow = square(1);
        if let Primitive::FillArea { style, .. } = &mut hollow.primitive {
            *style = InteriorStyle::Hollow;
        }
        let list = list(vec![hollow]);
        assert_eq!(picked(&list, 40.0, 40.0, 0.0, &filter()), None);
        assert_eq!(picked(&list, 20.0, 40.0, 0.0, &filter()), Some(1));
    }

    #[test]
    fn paths_carry_pick_ids_and_follow_order_and_depth() {
        let mut list = list(vec![marker(4)]);
        list.executions = vec![
            Execution {
                step: PathStep {
                    structure: 10,
                    element: 2,
                },
                pick_id: 7,
                executed_by: DrawItem::POSTED_ROOT,
            },
            Execution {
                step: PathStep {
                    structure: 20,
                    element: 3,
                },
                pick_id: 8,
                executed_by: 0,
            },
        ];
        list.items[0].element.structure = 30;
        list.items[0].pick_id = 9;
        list.items[0].executed_by = 1;
        let step = |structure, pick_id, element| PickStep {
            structure,
            pick_id,
            element,
        };
        let path = pick_path(&list, &list.items[0]);
        assert_eq!(path, [step(10, 7, 2), step(20, 8, 3), step(30, 9, 4)]);
        assert_eq!(arrange(path.clone(), PathOrder::TopFirst, 0), path);
        assert_eq!(
            arrange(path.clone(), PathOrder::TopFirst, 2),
            [step(10, 7, 2), step(20, 8, 3)]
        );
        assert_eq!(
            arrange(path.clone(), PathOrder::BottomFirst, 0),
            [step(30, 9, 4), step(20, 8, 3), step(10, 7, 2)]
        );
        assert_eq!(
            arrange(path.clone(), PathOrder::BottomFirst, 1),
            [step(30, 9, 4)]
        );
        assert_eq!(arrange(path.clone(), PathOrder::BottomFirst, 5).len(), 3);
    }
}
