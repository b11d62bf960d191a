//! The attribute entities (BIF-NOTES.md section 3.4) the main translation
//! leaves to [`super`]: interior shading and lighting, reflectance
//! properties and face processing (front and back alike), text font, path
//! and alignment (text and annotation text alike), the annotation text
//! attributes, HLHSR identifier, depth cue index, light source state, view
//! index and the approximation criteria. The mappings are those of
//! [`super`]'s module docs.

use phigs_protocol::{
    CullingMode, CurveApproximation, DistinguishingMode, GeneralColour, HorizontalAlignment,
    Operation, ReflectanceEquation, ReflectanceProperties, ShadingMethod, SurfaceApproximation,
    TextPath, VerticalAlignment,
};

use super::{DEPTH_CUE_TABLE_SIZE, LIGHT_TABLE_SIZE, VIEW_TABLE_SIZE};
use crate::bif::ast::{self, Entity};
use crate::bif::translate::{point3, Place, TranslateError};

/// Appends the elements of the attribute `entity` (standing at `place`);
/// any other entity is unsupported.
pub(super) fn attribute(
    place: Place<'_>,
    entity: &Entity,
    out: &mut Vec<Operation>,
) -> Result<(), TranslateError> {
    let operation = match entity {
        // Shading, lighting and faces: front and back.
        Entity::InteriorShading(method) => {
            let method = match method {
                1 => ShadingMethod::None,
                2..=4 => ShadingMethod::Colour,
                _ => {
                    return Err(place.invalid(format!(
                    "interior shading {method} is not 1 (flat), 2 (Gouraud), 3 (dot) or 4 (Phong)"
                )))
                }
            };
            out.push(Operation::SetInteriorShadingMethod { method });
            Operation::SetBackInteriorShadingMethod { method }
        }
        Entity::InteriorLighting(equation) => {
            let equation = match equation {
                0 | 1 => ReflectanceEquation::NoReflectance,
                2 => ReflectanceEquation::Ambient,
                3 => ReflectanceEquation::AmbientDiffuse,
                4 => ReflectanceEquation::AmbientDiffuseSpecular,
                _ => {
                    return Err(place.invalid(format!(
                        "interior lighting {equation} is not 0 or 1 (none), 2 (ambient), 3 (diffuse) or 4 (specular)"
                    )))
                }
            };
            out.push(Operation::SetInteriorReflectanceEquation { equation });
            Operation::SetBackInteriorReflectanceEquation { equation }
        }
        Entity::SurfaceProperties(properties) => Operation::SetReflectanceProperties {
            properties: reflectance(properties),
        },
        Entity::BackfaceProperties(properties) => Operation::SetBackReflectanceProperties {
            properties: reflectance(properties),
        },
        Entity::BackfaceProcessing { identify, cull } => {
            let distinguishing = match identify {
                0 => DistinguishingMode::No,
                1 => DistinguishingMode::Yes,
                _ => {
                    return Err(place.invalid(format!(
                        "backface identification {identify} is not 0 (ignore) or 1 (identify)"
                    )))
                }
            };
            let culling = match cull {
                0 => CullingMode::None,
                1 => CullingMode::BackFaces,
                2 => CullingMode::FrontFaces,
                _ => {
                    return Err(place.invalid(format!(
                        "culling {cull} is not 0 (none), 1 (back faces) or 2 (front faces)"
                    )))
                }
            };
            out.push(Operation::SetFaceDistinguishingMode {
                mode: distinguishing,
            });
            Operation::SetFaceCullingMode { mode: culling }
        }

        // Text and annotation text.
        Entity::TextFont(_) => Operation::SetTextFont { font: 1 },
        Entity::TextPath(path) => {
            let path = match path {
                1 => TextPath::Right,
                2 => TextPath::Left,
                3 => TextPath::Up,
                4 => TextPath::Down,
                _ => {
                    return Err(place.invalid(format!(
                        "text path {path} is not 1 (right), 2 (left), 3 (up) or 4 (down)"
                    )))
                }
            };
            out.push(Operation::SetTextPath { path });
            Operation::SetAnnotationTextPath { path }
        }
        Entity::TextAlign {
            horizontal,
            vertical,
        } => {
            let horizontal = match horizontal {
                0 => HorizontalAlignment::Normal,
                1 => HorizontalAlignment::Left,
                2 => HorizontalAlignment::Centre,
                3 => HorizontalAlignment::Right,
                _ => {
                    return Err(place.invalid(format!(
                        "horizontal alignment {horizontal} is not 0 (normal), 1 (left), 2 (centre) or 3 (right)"
                    )))
                }
            };
            let vertical = match vertical {
                0 => VerticalAlignment::Normal,
                1 => VerticalAlignment::Top,
                2 => VerticalAlignment::Cap,
                3 => VerticalAlignment::Half,
                4 => VerticalAlignment::Base,
                5 => VerticalAlignment::Bottom,
                _ => {
                    return Err(place.invalid(format!(
                        "vertical alignment {vertical} is not 0 (normal), 1 (top), 2 (cap), 3 (half), 4 (base) or 5 (bottom)"
                    )))
                }
            };
            out.push(Operation::SetTextAlignment {
                horizontal,
                vertical,
            });
            Operation::SetAnnotationTextAlignment {
                horizontal,
                vertical,
            }
        }
        Entity::AnnotationCharHeight(height) => Operation::SetAnnotationTextCharacterHeight {
            height: *height as f32,
        },
        Entity::AnnotationCharUpVector(up) => Operation::SetAnnotationTextCharacterUpVector {
            up: [up[0] as f32, up[1] as f32],
        },
        Entity::AnnotationStyle(style) => Operation::SetAnnotationStyle {
            style: place.int(*style)?,
        },

        // Hidden surfaces, depth cue, lights, views.
        Entity::HlhsRemoval(on) => Operation::SetHlhsrIdentifier { id: i32::from(*on) },
        Entity::DepthCueIndex(index) => Operation::SetDepthCueIndex {
            index: if (1..=DEPTH_CUE_TABLE_SIZE).contains(index) {
                place.int(*index)?
            } else {
                0
            },
        },
        Entity::LightState(state) => {
            let lights = |ids: &[i64]| -> Vec<i32> {
                ids.iter()
                    .map(|&id| {
                        i32::try_from(id)
                            .ok()
                            .filter(|id| (1..=LIGHT_TABLE_SIZE as i32).contains(id))
                            .unwrap_or(1)
                    })
                    .collect()
            };
            let (activate, deactivate) = (lights(&state.activate), lights(&state.deactivate));
            if let Some(both) = activate.iter().find(|id| deactivate.contains(id)) {
                return Err(
                    place.invalid(format!("light {both} is both activated and deactivated"))
                );
            }
            Operation::SetLightSourceState {
                activate,
                deactivate,
            }
        }
        Entity::ActiveView(view) => Operation::SetViewIndex {
            index: if (0..VIEW_TABLE_SIZE).contains(view) {
                place.int(*view)?
            } else {
                1
            },
        },

        // Approximation criteria.
        Entity::CurveApproximationCriteria(kind, value) => {
            Operation::SetCurveApproximationCriteria {
                kind: match kind {
                    1 => CurveApproximation::WorkstationDependent,
                    2 => CurveApproximation::ConstantParametricBetweenKnots,
                    5 => CurveApproximation::ChordalSizeDevice,
                    _ => return Err(place.invalid(approximation_type(*kind))),
                },
                value: *value as f32,
            }
        }
        Entity::SurfaceApproximationCriteria(kind, [u, v]) => {
            Operation::SetSurfaceApproximationCriteria {
                kind: match kind {
                    1 => SurfaceApproximation::WorkstationDependent,
                    2 => SurfaceApproximation::ConstantParametricBetweenKnots,
                    5 => SurfaceApproximation::ChordalSizeDevice,
                    _ => return Err(place.invalid(approximation_type(*kind))),
                },
                u: *u as f32,
                v: *v as f32,
            }
        }
        Entity::TrimCurveApproximationCriteria(..) => return Ok(()),
        _ => return Err(place.unsupported()),
    };
    out.push(operation);
    Ok(())
}

fn reflectance(properties: &ast::SurfaceProperties) -> ReflectanceProperties {
    ReflectanceProperties {
        ambient: properties.ambient as f32,
        diffuse: properties.diffuse as f32,
        specular: properties.specular as f32,
        specular_colour: GeneralColour::Rgb(point3(&properties.specular_colour)),
        specular_exponent: properties.exponent as f32,
        transparency: (1.0 - properties.transparency) as f32,
    }
}

fn approximation_type(kind: i64) -> String {
    format!(
        "approximation type {kind} is not 1 (workstation dependent), 2 (constant parametric \
         between knots) or 5 (chordal size in device coordinates)"
    )
}
