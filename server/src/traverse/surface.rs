//! The PHIGS PLUS surface attributes of the traversal state list (shading,
//! reflectance, back-face attributes, light source state, culling,
//! distinguishing, depth cue index) and their bound form on draw items.
//!
//! Initial values (ISO/IEC 9592-4's traversal state list defaults):
//!
//! | entry | initial value |
//! |---|---|
//! | interior and back interior shading method | NONE (flat) |
//! | reflectance and back reflectance properties | ambient 1, diffuse 1, specular 1, specular colour RGB (1, 1, 1), exponent 0, transparency 0 |
//! | interior and back interior reflectance equation | NO_REFLECTANCE |
//! | back interior style, back interior colour | HOLLOW, index 1 |
//! | light source state | no light active |
//! | face culling mode, face distinguishing mode | NONE, NO |
//! | depth cue index | 0 |
//!
//! The back interior style is drawn with the interior style index. The
//! transparency coefficient is kept but every surface is drawn opaque.

use std::fmt::Write as _;

use phigs_protocol::{
    CullingMode, DistinguishingMode, GeneralColour, InteriorStyle, ReflectanceEquation,
    ReflectanceProperties, ShadingMethod,
};

use super::draw_list::{num, style_name, write_colour, Colour};
use super::state::NameSet;
use crate::render::lighting::Reflectance;

/// The surface attributes in force at one point of a traversal.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceState {
    /// Interior shading method.
    pub shading: ShadingMethod,
    /// Back interior shading method.
    pub back_shading: ShadingMethod,
    /// Reflectance properties.
    pub reflectance: ReflectanceProperties,
    /// Back reflectance properties.
    pub back_reflectance: ReflectanceProperties,
    /// Interior reflectance equation.
    pub equation: ReflectanceEquation,
    /// Back interior reflectance equation.
    pub back_equation: ReflectanceEquation,
    /// Back interior style.
    pub back_style: InteriorStyle,
    /// Back interior colour.
    pub back_colour: GeneralColour,
    /// The active light sources (indices from 1).
    pub lights: NameSet,
    /// Face culling mode.
    pub culling: CullingMode,
    /// Face distinguishing mode.
    pub distinguishing: DistinguishingMode,
    /// Depth cue index.
    pub depth_cue_index: i32,
}

impl Default for SurfaceState {
    fn default() -> Self {
        Self {
            shading: ShadingMethod::None,
            back_shading: ShadingMethod::None,
            reflectance: ReflectanceProperties::DEFAULT,
            back_reflectance: ReflectanceProperties::DEFAULT,
            equation: ReflectanceEquation::NoReflectance,
            back_equation: ReflectanceEquation::NoReflectance,
            back_style: InteriorStyle::Hollow,
            back_colour: GeneralColour::Indirect(1),
            lights: NameSet::default(),
            culling: CullingMode::None,
            distinguishing: DistinguishingMode::No,
            depth_cue_index: 0,
        }
    }
}

impl SurfaceState {
    /// `set_light_source_state`: switches `activate` on, then `deactivate`
    /// off (indices below 1, which the store refuses, are ignored).
    pub fn switch_lights(&mut self, activate: &[i32], deactivate: &[i32]) {
        let names = |indices: &[i32]| -> Vec<u32> {
            indices
                .iter()
                .filter_map(|&i| u32::try_from(i).ok())
                .collect()
        };
        self.lights.add(&names(activate));
        self.lights.remove(&names(deactivate));
    }
}

/// How one side of a surface is shaded, colours bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Side {
    /// Flat or Gouraud.
    pub shading: ShadingMethod,
    /// Reflectance equation.
    pub equation: ReflectanceEquation,
    /// Reflectance coefficients, the specular colour bound to RGB.
    pub reflectance: Reflectance,
}

/// The surface attributes of a draw item, bound for its workstation. Items
/// share one `Arc` of it while it does not change.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// The front side (the interior colour is the item's colour).
    pub front: Side,
    /// The back side, used for back faces when distinguishing is YES.
    pub back: Side,
    /// Back interior style.
    pub back_style: InteriorStyle,
    /// Back interior colour.
    pub back_colour: Colour,
    /// The active light source indices.
    pub lights: NameSet,
    /// Face culling mode.
    pub culling: CullingMode,
    /// Face distinguishing mode.
    pub distinguishing: DistinguishingMode,
    /// Depth cue index (the table's entry 0 where it defines no entry).
    pub depth_cue_index: i32,
    /// The colour every vertex of the item is drawn in, whatever its own
    /// colours, lighting, depth cueing and highlighting would make it (the
    /// transient state of a FIGURE node); `None` draws its own colours.
    /// Not a traversal state list entry: traversal sets it from the root.
    /// It lives here rather than on [`DrawItem`](super::DrawItem), which
    /// it would make bigger, since every item of a root shares it.
    pub recolour: Option<[f32; 3]>,
}

impl Surface {
    /// The bound surface of `state`, colours bound with `bind`.
    pub fn bind(state: &SurfaceState, bind: impl Fn(GeneralColour) -> Colour) -> Self {
        let side = |shading, equation, properties: &ReflectanceProperties| Side {
            shading,
            equation,
            reflectance: Reflectance {
                ambient: properties.ambient,
                diffuse: properties.diffuse,
                specular: properties.specular,
                specular_colour: bind(properties.specular_colour).rgb,
                exponent: properties.specular_exponent,
            },
        };
        Self {
            front: side(state.shading, state.equation, &state.reflectance),
            back: side(
                state.back_shading,
                state.back_equation,
                &state.back_reflectance,
            ),
            back_style: state.back_style,
            back_colour: bind(state.back_colour),
            lights: state.lights.clone(),
            culling: state.culling,
            distinguishing: state.distinguishing,
            depth_cue_index: state.depth_cue_index,
            recolour: None,
        }
    }

    /// Appends the trace fields of the attributes that differ from the
    /// initial ones (see the draw list's trace format).
    pub(super) fn write_trace(&self, out: &mut String) {
        let initial = Self::bind(&SurfaceState::default(), |colour| match colour {
            GeneralColour::Indirect(index) => Colour {
                index: Some(index),
                rgb: [1.0; 3],
            },
            GeneralColour::Rgb(rgb) => Colour { index: None, rgb },
        });
        write_side(out, "", &self.front, &initial.front);
        write_side(out, "back_", &self.back, &initial.back);
        if self.back_style != initial.back_style {
            let _ = write!(out, " back_style={}", style_name(self.back_style));
        }
        if self.back_colour != initial.back_colour {
            out.push_str(" back_colour=");
            write_colour(out, &self.back_colour, "back_rgb");
        }
        if !self.lights.is_empty() {
            out.push_str(" lights={");
            for (i, light) in self.lights.as_slice().iter().enumerate() {
                let comma = if i > 0 { "," } else { "" };
                let _ = write!(out, "{comma}{light}");
            }
            out.push('}');
        }
        match self.culling {
            CullingMode::None => {}
            CullingMode::BackFaces => out.push_str(" culling=back_faces"),
            CullingMode::FrontFaces => out.push_str(" culling=front_faces"),
        }
        if self.distinguishing == DistinguishingMode::Yes {
            out.push_str(" distinguishing=yes");
        }
        if self.depth_cue_index != 0 {
            let _ = write!(out, " depth_cue={}", self.depth_cue_index);
        }
        if let Some([r, g, b]) = self.recolour {
            let _ = write!(out, " recolour=({},{},{})", num(r), num(g), num(b));
        }
    }
}

impl Default for Surface {
    /// The initial surface attributes, back colour index 1 bound to white.
    fn default() -> Self {
        Self::bind(&SurfaceState::default(), |colour| match colour {
            GeneralColour::Indirect(index) => Colour {
                index: Some(index),
                rgb: [1.0; 3],
            },
            GeneralColour::Rgb(rgb) => Colour { index: None, rgb },
        })
    }
}

fn write_side(out: &mut String, prefix: &str, side: &Side, initial: &Side) {
    if side.shading != initial.shading {
        let name = match side.shading {
            ShadingMethod::None => "flat",
            ShadingMethod::Colour => "gouraud",
        };
        let _ = write!(out, " {prefix}shading={name}");
    }
    if side.equation != initial.equation {
        let name = match side.equation {
            ReflectanceEquation::NoReflectance => "none",
            ReflectanceEquation::Ambient => "ambient",
            ReflectanceEquation::AmbientDiffuse => "ambient_diffuse",
            ReflectanceEquation::AmbientDiffuseSpecular => "ambient_diffuse_specular",
        };
        let _ = write!(out, " {prefix}equation={name}");
    }
    if side.reflectance != initial.reflectance {
        let k = &side.reflectance;
        let [r, g, b] = k.specular_colour;
        let _ = write!(
            out,
            " {prefix}reflectance=({},{},{},({},{},{}),{})",
            num(k.ambient),
            num(k.diffuse),
            num(k.specular),
            num(r),
            num(g),
            num(b),
            num(k.exponent)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn light_state_activates_then_deactivates() {
        let mut state = SurfaceState::default();
        state.switch_lights(&[3, 1, 2], &[]);
        state.switch_lights(&[4], &[2, 4]);
        assert_eq!(state.lights.as_slice(), &[1, 3]);
    }

    #[test]
    fn only_changed_attributes_are_traced() {
        let mut out = String::new();
        Surface::default().write_trace(&mut out);
        assert_eq!(out, "");
        let mut state = SurfaceState {
            shading: ShadingMethod::Colour,
            back_equation: ReflectanceEquation::Ambient,
            reflectance: ReflectanceProperties {
                ambient: 0.5,
                ..ReflectanceProperties::DEFAULT
            },
            back_style: InteriorStyle::Solid,
            culling: CullingMode::BackFaces,
            distinguishing: DistinguishingMode::Yes,
            depth_cue_index: 3,
            ..SurfaceState::default()
        };
        state.switch_lights(&[2, 1], &[]);
        let surface = Surface::bind(&state, |colour| match colour {
            GeneralColour::Indirect(index) => Colour {
                index: Some(index),
                rgb: [1.0; 3],
            },
            GeneralColour::Rgb(rgb) => Colour { index: None, rgb },
        });
        surface.write_trace(&mut out);
        assert_eq!(
            out,
            " shading=gouraud reflectance=(0.5000,1.0000,1.0000,(1.0000,1.0000,1.0000),0.0000) \
             back_equation=ambient back_style=solid lights={1,2} culling=back_faces \
             distinguishing=yes depth_cue=3"
        );
    }
}
