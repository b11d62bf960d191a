//! The NURBS entities, `NON_UNIFORM_BSPLINE_SURFACE` and
//! `NON_UNIFORM_BSPLINE_CURVE`, as [`super`]'s module docs describe.

use phigs_protocol::{Operation, Points3};

use crate::bif::ast::{self, Rationality};
use crate::bif::translate::{Place, TranslateError};

/// A NURBS order and its control point count, as the protocol's numbers.
fn order_and_count(
    place: Place<'_>,
    what: &str,
    order: i64,
    count: i64,
) -> Result<(u32, u32), TranslateError> {
    let order_u32 = u32::try_from(order).ok().filter(|&k| k >= 1);
    let count_u32 = u32::try_from(count).ok().filter(|&n| n >= 1);
    match (order_u32, count_u32) {
        (Some(k), Some(n)) if k <= n => Ok((k, n)),
        _ => Err(place.invalid(format!(
            "{what}: order {order} with {count} control points (1 or more points, \
             at least as many as the order)"
        ))),
    }
}

/// The knots of `count` control points of `order`: those given (exactly
/// `count + order`), or clamped uniform.
fn knots(
    place: Place<'_>,
    what: &str,
    given: Option<&Vec<f64>>,
    order: u32,
    count: u32,
) -> Result<Vec<f32>, TranslateError> {
    let expected = (order + count) as usize;
    match given {
        Some(knots) if knots.len() != expected => Err(place.invalid(format!(
            "{} {what} for {count} control points of order {order} (needs {expected})",
            knots.len()
        ))),
        Some(knots) => Ok(knots.iter().map(|&k| k as f32).collect()),
        None => {
            let spans = (count - order + 1) as f32;
            let interior = (1..=count - order).map(|i| i as f32 / spans);
            Ok(std::iter::repeat_n(0.0, order as usize)
                .chain(interior)
                .chain(std::iter::repeat_n(1.0, order as usize))
                .collect())
        }
    }
}

/// Control point numbers as points and, when rational (homogeneous
/// w x, w y, w z, w), weights.
fn control_points(
    place: Place<'_>,
    rationality: Rationality,
    numbers: &[f64],
    count: usize,
) -> Result<(Points3, Option<Vec<f32>>), TranslateError> {
    let size = match rationality {
        Rationality::Rational => 4,
        Rationality::NonRational => 3,
    };
    if numbers.len() != count * size {
        return Err(place.invalid(format!(
            "{} control point numbers for {count} points of {size}",
            numbers.len()
        )));
    }
    match rationality {
        Rationality::NonRational => Ok((
            Points3(
                numbers
                    .chunks_exact(3)
                    .map(|p| [p[0] as f32, p[1] as f32, p[2] as f32])
                    .collect(),
            ),
            None,
        )),
        Rationality::Rational => {
            let mut points = Vec::with_capacity(count);
            let mut weights = Vec::with_capacity(count);
            for (i, p) in numbers.chunks_exact(4).enumerate() {
                let w = p[3];
                if w <= 0.0 || !w.is_finite() {
                    return Err(place.invalid(format!(
                        "control point {} has weight {w}, not above 0",
                        i + 1
                    )));
                }
                points.push([(p[0] / w) as f32, (p[1] / w) as f32, (p[2] / w) as f32]);
                weights.push(w as f32);
            }
            Ok((Points3(points), Some(weights)))
        }
    }
}

/// `NON_UNIFORM_BSPLINE_SURFACE`: the protocol's NURBS surface.
pub(super) fn surface(
    place: Place<'_>,
    surface: &ast::NurbsSurface,
) -> Result<Operation, TranslateError> {
    if !surface.trim_loops.is_empty() {
        return Err(place.invalid(
            "TRIMLOOP cannot be carried: the protocol's NURBS surface has no trim curves",
        ));
    }
    // The second count is the fast one (see the module docs of `super`).
    let (u_order, columns) = order_and_count(place, "u", surface.u_order, surface.v_count)?;
    let (v_order, rows) = order_and_count(place, "v", surface.v_order, surface.u_count)?;
    let count = (columns as usize).saturating_mul(rows as usize);
    let (control_points, weights) =
        control_points(place, surface.rationality, &surface.control, count)?;
    Ok(Operation::NonUniformBSplineSurface {
        u_order,
        v_order,
        u_knots: knots(place, "UKNOTS", surface.u_knots.as_ref(), u_order, columns)?,
        v_knots: knots(place, "VKNOTS", surface.v_knots.as_ref(), v_order, rows)?,
        columns,
        rows,
        control_points,
        weights,
    })
}

/// `NON_UNIFORM_BSPLINE_CURVE`: the protocol's NURBS curve, drawn over
/// its whole parameter range.
pub(super) fn curve(
    place: Place<'_>,
    curve: &ast::NurbsCurve,
) -> Result<Operation, TranslateError> {
    let size = match curve.rationality {
        Rationality::Rational => 4,
        Rationality::NonRational => 3,
    };
    if curve.control.len() % size != 0 {
        return Err(place.invalid(format!(
            "{} control point numbers are not points of {size}",
            curve.control.len()
        )));
    }
    let count = curve.control.len() / size;
    let (order, count_u32) = order_and_count(place, "curve", curve.order, count as i64)?;
    let (control_points, weights) =
        control_points(place, curve.rationality, &curve.control, count)?;
    let knots = knots(place, "KNOTS", curve.knots.as_ref(), order, count_u32)?;
    let parameter_range = [knots[order as usize - 1], knots[count]];
    Ok(Operation::NonUniformBSplineCurve {
        order,
        knots,
        control_points,
        weights,
        parameter_range,
    })
}
