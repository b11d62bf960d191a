//! The BIF view of the one PHIGS workstation a PLB run draws on
//! (BIF-NOTES.md sections 2.2, 2.5, 3.6 and 3.7): its size and aspect
//! ratio, the operations that set it up after it is opened, the view
//! matrices of `VIEW_ORIENTATION3` and `VIEW_MAPPING3`, and the verb
//! entities that set its tables (views, lights, depth cue, colours,
//! background).
//!
//! Coordinates. With aspect ratio `a = width / height` the workstation
//! window is NPC `[0, 1] x [0, 1/a]` (`[0, a] x [0, 1]` when `a < 1`), mapped
//! onto the whole drawable, so NPC spans the long axis and one NPC unit is
//! the same number of pixels in x and y. BIF view areas (`0..1 x 0..1`, the
//! whole window) are scaled into that window: for `a > 1` their y values
//! are divided by `a`, for `a < 1` their x values multiplied by `a`. NPC z
//! runs from 0 at the back clipping plane to 1 at the front one: larger z is
//! nearer the viewer, as the server's z-buffer and depth cueing take it.
//!
//! Choices (the reference substitutes an index and warns where noted; Phigs
//! does what the notes say, and refuses what the server would refuse, with
//! the reason, so that nothing is silently lost):
//!
//! - `CONFIGURATION`: only the RGB colour model (every data file uses it);
//!   `DOUBLE_BUFFER`/`SINGLE_BUFFER` and `TRUE_COLOR`/`PSEUDO_COLOR` have no
//!   effect on an offscreen workstation (they only change pixel maps in the
//!   reference) and are accepted.
//! - View indices outside 1 to [`VIEW_INDEX_LAST`] become 1, light indices
//!   outside 1 to [`LIGHT_INDEX_LAST`] become 1 (as the reference does).
//!   Depth cue indices outside 1 to [`DEPTH_CUE_INDEX_LAST`] are refused:
//!   the reference makes them 0, which PHIGS refuses to set.
//! - `LD_TRANSFORM` moves a light's position by the whole matrix and turns
//!   its direction by the matrix without its translation (the reference
//!   also translates directions, a bug not copied). The fourth row is not
//!   used (matrix-table entries are affine).
//! - A spot light's spread is degrees in BIF and radians in Phigs; it must
//!   be within 0 to 180 degrees.
//! - `DEFINE_DEPTHCUE n DISABLE` sends a SUPPRESSED entry with reference
//!   planes 0 and 1, scale factors 1 and black, values that a suppressed
//!   entry never uses.
//! - `DEFINE_COLOR` and `BACKGROUND_COLOR_INDEX` indices outside the BIF
//!   colour table are refused; a `DEFINE_COLOR` with one bad entry changes
//!   nothing.

use phigs_protocol::{
    ClipIndicator, DepthCueMode, DepthCueRepresentation, GeneralColour, HlhsrMode, LightSource,
    Limits3, Matrix4, Operation, ViewRepresentation,
};

use super::ast::{self, AspectMatch, ColourModel, Entity, LightType, Projection};
use super::colours::{ColourTable, BIF_DEFAULT_COLOURS};
use super::translate::{multiply, to_matrix4, MatrixTable, Rows, IDENTITY};
use crate::util::{
    evaluate_view_mapping_matrix3, evaluate_view_orientation_matrix3, ProjectionType, ViewMapping3,
    ViewWindow,
};

/// The window size when `CONFIGURATION` gives none (BIF-NOTES.md 2.2).
pub const DEFAULT_WINDOW_SIZE: (u32, u32) = (900, 720);
/// The last view index a BIF file may define: the server's view table has
/// indices 0 to 31, view 0 fixed.
pub const VIEW_INDEX_LAST: i64 = 31;
/// The last BIF light index (BIF lights are 1 to 8).
pub const LIGHT_INDEX_LAST: i64 = 8;
/// The last depth cue index that can be defined: BIF allows 1 to 20, the
/// server's depth cue table has indices 0 to 15, entry 0 fixed.
pub const DEPTH_CUE_INDEX_LAST: i64 = 15;

/// The BIF view of one PHIGS workstation: its identifier, its size, and
/// which BIF colour index the background follows.
#[derive(Debug, Clone, PartialEq)]
pub struct Workstation {
    id: i32,
    width: u32,
    height: u32,
    /// The BIF colour index `BACKGROUND_COLOR_INDEX` linked the background
    /// to, until the next `BACKGROUND_COLOR`.
    background_index: Option<i64>,
}

impl Workstation {
    /// Workstation `id`, `width` x `height` pixels (a zero size counts as 1).
    pub fn new(id: i32, width: u32, height: u32) -> Self {
        Self {
            id,
            width: width.max(1),
            height: height.max(1),
            background_index: None,
        }
    }

    /// Applies `CONFIGURATION`: `WINDOW_SIZE w h` sets the size. A colour
    /// model other than RGB, or a size that is not positive, is refused
    /// with the reason, and nothing changes.
    pub fn configure(&mut self, configuration: &ast::Configuration) -> Result<(), String> {
        let model = match configuration.colour_model {
            None | Some(ColourModel::Rgb) => None,
            Some(ColourModel::Cie) => Some("CIE"),
            Some(ColourModel::Hsv) => Some("HSV"),
            Some(ColourModel::Hls) => Some("HLS"),
        };
        if let Some(model) = model {
            return Err(format!(
                "the colour model {model} is not supported (only RGB)"
            ));
        }
        if let Some([width, height]) = configuration.window_size {
            let dimension = |value: i64| u32::try_from(value).ok().filter(|&v| v > 0);
            let (Some(w), Some(h)) = (dimension(width), dimension(height)) else {
                return Err(format!(
                    "WINDOW_SIZE {width} {height} is not a positive size in pixels"
                ));
            };
            self.width = w;
            self.height = h;
        }
        Ok(())
    }

    /// The workstation identifier.
    pub fn id(&self) -> i32 {
        self.id
    }

    /// Width and height in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// The aspect ratio `a = width / height`.
    pub fn aspect(&self) -> f64 {
        f64::from(self.width) / f64::from(self.height)
    }

    /// The upper corner `(x, y)` of the part of NPC the workstation window
    /// shows: `(1, 1/a)`, or `(a, 1)` when `a < 1`.
    fn npc_corner(&self) -> (f64, f64) {
        let a = self.aspect();
        if a >= 1.0 {
            (1.0, 1.0 / a)
        } else {
            (a, 1.0)
        }
    }

    /// The operations to send right after `OpenWorkstation`: the workstation
    /// window NPC `[0, 1] x [0, 1/a]` (or `[0, a] x [0, 1]` when `a < 1`) onto
    /// the viewport of the whole drawable, HLHSR mode z-buffer, colour table
    /// entries 1 to 8 the BIF defaults of indices 0 to 7, and the background
    /// (PHIGS entry 0) black.
    pub fn setup_operations(&self) -> Vec<Operation> {
        let (x_max, y_max) = self.npc_corner();
        let mut operations = vec![
            Operation::SetWorkstationWindow3 {
                workstation: self.id,
                window: Limits3 {
                    x_max: x_max as f32,
                    y_max: y_max as f32,
                    ..Limits3::UNIT
                },
            },
            Operation::SetWorkstationViewport3 {
                workstation: self.id,
                viewport: Limits3 {
                    x_max: self.width as f32,
                    y_max: self.height as f32,
                    ..Limits3::UNIT
                },
            },
            Operation::SetHlhsrMode {
                workstation: self.id,
                mode: HlhsrMode::ZBuffer,
            },
            Operation::SetColourRepresentation {
                workstation: self.id,
                index: 0,
                colour: [0.0; 3],
            },
        ];
        operations.extend((1..).zip(BIF_DEFAULT_COLOURS).map(|(index, colour)| {
            Operation::SetColourRepresentation {
                workstation: self.id,
                index,
                colour,
            }
        }));
        operations
    }

    /// The value `VIEW_ORIENTATION3` gives its matrix-table entry: the PHIGS
    /// view orientation matrix (`view_from_world`) of its view reference
    /// point, view plane normal and view up vector.
    pub fn view_orientation(&self, view: &ast::ViewOrientation3) -> Result<Rows, String> {
        orientation(
            view.view_reference_point,
            view.view_plane_normal,
            view.view_up,
        )
    }

    /// The value `VIEW_MAPPING3` gives its matrix-table entry: the PHIGS
    /// view mapping matrix (`npc_from_view`) of its window, first corrected
    /// to aspect `A` about its centre (`A = a`, or with `MATCH_VIEW_AREA`
    /// `A = a (xmax - xmin) / (ymax - ymin)`, in its mode; `GROW` without
    /// it), onto the unit NPC cube, view plane 0.
    pub fn view_mapping(&self, view: &ast::ViewMapping3) -> Result<Rows, String> {
        let (aspect, mode) = match view.match_view_area {
            None => (self.aspect(), AspectMatch::Grow),
            Some(ast::MatchViewArea { area, mode }) => {
                let height = area[3] - area[2];
                let height = if height == 0.0 { 1.0 } else { height };
                (self.aspect() * (area[1] - area[0]) / height, mode)
            }
        };
        mapping(
            adjusted_window(view.window, mode, aspect),
            view.projection,
            view.projection_reference_point,
            view.front,
            view.back,
            Limits3::UNIT,
        )
    }

    /// The workstation operations of a verb entity: `DEFINE_VIEW_SPECIFICATION`
    /// and `DEFAULT_VIEW_SPECIFICATION` (SetViewRepresentation3; the
    /// matrices read from `matrices` now), `DEFINE_LIGHT`
    /// (SetLightSourceRepresentation; `LD_TRANSFORM` through `matrices`),
    /// `DEFINE_DEPTHCUE` (SetDepthCueRepresentation), `DEFINE_COLOR`
    /// (SetColourRepresentation of PHIGS index `i + 1`; `colours` is updated
    /// too), `BACKGROUND_COLOR` and `BACKGROUND_COLOR_INDEX` (PHIGS entry 0;
    /// the index stays linked, so a later `DEFINE_COLOR` of it sends the
    /// background again, until the next `BACKGROUND_COLOR`).
    ///
    /// `Ok(None)` when `entity` is none of these; `Err` with the reason when
    /// its arguments cannot be sent, and then nothing changes.
    pub fn entity(
        &mut self,
        entity: &Entity,
        matrices: &MatrixTable,
        colours: &mut ColourTable,
    ) -> Result<Option<Vec<Operation>>, String> {
        let operations = match entity {
            Entity::DefineViewSpecification(view) => vec![self.define_view(view, matrices)?],
            Entity::DefaultViewSpecification(view) => vec![self.default_view(view)?],
            Entity::DefineLight(light) => vec![self.define_light(light, matrices)?],
            Entity::DefineDepthCue(depth_cue) => vec![self.define_depth_cue(depth_cue)?],
            Entity::DefineColour(definitions) => self.define_colours(definitions, colours)?,
            Entity::BackgroundColour(colour) => {
                let colour = unit_rgb("background colour", colour)?;
                self.background_index = None;
                vec![self.colour_representation(0, colour)]
            }
            Entity::BackgroundColourIndex(index) => {
                let colour = colours
                    .get(*index)
                    .ok_or_else(|| format!("colour index {index} is not in the colour table"))?;
                self.background_index = Some(*index);
                vec![self.colour_representation(0, colour)]
            }
            _ => return Ok(None),
        };
        Ok(Some(operations))
    }

    fn colour_representation(&self, index: i32, colour: [f32; 3]) -> Operation {
        Operation::SetColourRepresentation {
            workstation: self.id,
            index,
            colour,
        }
    }

    fn view_representation(&self, index: i64, representation: ViewRepresentation) -> Operation {
        let index = if (1..=VIEW_INDEX_LAST).contains(&index) {
            index as i32
        } else {
            1
        };
        Operation::SetViewRepresentation3 {
            workstation: self.id,
            index,
            representation,
        }
    }

    /// `DEFINE_VIEW_SPECIFICATION`: orientation T[mo]; mapping T[mm] followed
    /// by the scale and translation of the unit cube onto the view area
    /// (in NPC, z 0 to 1), which is also the clip limits.
    fn define_view(
        &self,
        view: &ast::DefineViewSpecification,
        matrices: &MatrixTable,
    ) -> Result<Operation, String> {
        let entry = |id: i64| {
            matrices
                .get(id)
                .ok_or_else(|| format!("matrix {id} is not in 0 to 255"))
        };
        let orientation = entry(view.orientation_matrix)?;
        let mapping = entry(view.mapping_matrix)?;
        let clip_limits = self.view_area(view.area)?;
        let npc_from_unit = [
            [
                f64::from(clip_limits.x_max - clip_limits.x_min),
                0.0,
                0.0,
                f64::from(clip_limits.x_min),
            ],
            [
                0.0,
                f64::from(clip_limits.y_max - clip_limits.y_min),
                0.0,
                f64::from(clip_limits.y_min),
            ],
            IDENTITY[2],
            IDENTITY[3],
        ];
        let clip = |on: bool| {
            if on {
                ClipIndicator::Clip
            } else {
                ClipIndicator::NoClip
            }
        };
        Ok(self.view_representation(
            view.view,
            ViewRepresentation {
                orientation: finite_matrix(orientation)?,
                mapping: finite_matrix(&multiply(&npc_from_unit, mapping))?,
                clip_limits,
                xy_clip: clip(view.xy_clip),
                back_clip: clip(view.back_clip),
                front_clip: clip(view.front_clip),
            },
        ))
    }

    /// A BIF view area (`xmin xmax ymin ymax` of the whole window) in NPC,
    /// z 0 to 1.
    fn view_area(&self, area: [f64; 4]) -> Result<Limits3, String> {
        let a = self.aspect();
        let [x_min, x_max, y_min, y_max] = match a {
            a if a > 1.0 => [area[0], area[1], area[2] / a, area[3] / a],
            a if a < 1.0 => [area[0] * a, area[1] * a, area[2], area[3]],
            _ => area,
        };
        let inside = |min: f64, max: f64| 0.0 <= min && min < max && max <= 1.0;
        if !(inside(area[0], area[1]) && inside(area[2], area[3])) {
            return Err(format!(
                "the view area {area:?} is not within 0 to 1 with xmin < xmax and ymin < ymax"
            ));
        }
        Ok(Limits3 {
            x_min: x_min as f32,
            x_max: x_max as f32,
            y_min: y_min as f32,
            y_max: y_max as f32,
            z_min: 0.0,
            z_max: 1.0,
        })
    }

    /// `DEFAULT_VIEW_SPECIFICATION v r`: VRP 0, VPN +z, VUP +y; window
    /// `[-r, r]^2` grown to aspect a; front plane `2r`, back `-2r`; PRP
    /// `(0, 0, 3r)` parallel or `(0, 0, 2.13r)` perspective; onto the whole
    /// workstation window, which is also the clip limits; all clipping on.
    fn default_view(&self, view: &ast::DefaultViewSpecification) -> Result<Operation, String> {
        let r = view.radius;
        let prp_distance = match view.projection {
            Projection::Parallel => 3.0 * r,
            Projection::Perspective => 2.13 * r,
        };
        let (x_max, y_max) = self.npc_corner();
        let whole_window = Limits3 {
            x_max: x_max as f32,
            y_max: y_max as f32,
            ..Limits3::UNIT
        };
        let orientation = orientation([0.0; 3], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0])?;
        let mapping = mapping(
            adjusted_window([-r, r, -r, r], AspectMatch::Grow, self.aspect()),
            view.projection,
            [0.0, 0.0, prp_distance],
            2.0 * r,
            -2.0 * r,
            whole_window,
        )?;
        Ok(self.view_representation(
            view.view,
            ViewRepresentation {
                orientation: finite_matrix(&orientation)?,
                mapping: finite_matrix(&mapping)?,
                clip_limits: whole_window,
                xy_clip: ClipIndicator::Clip,
                back_clip: ClipIndicator::Clip,
                front_clip: ClipIndicator::Clip,
            },
        ))
    }

    fn define_light(
        &self,
        light: &ast::DefineLight,
        matrices: &MatrixTable,
    ) -> Result<Operation, String> {
        let index = if (1..=LIGHT_INDEX_LAST).contains(&light.light) {
            light.light as i32
        } else {
            1
        };
        let colour = unit_rgb("light colour", &light.colour)?;
        let transform = match light.transform {
            None => IDENTITY,
            Some(id) => *matrices
                .get(id)
                .ok_or_else(|| format!("LD_TRANSFORM matrix {id} is not in 0 to 255"))?,
        };
        let moved = |point: &ast::Point3| finite_vector(transformed(&transform, point, 1.0));
        let turned = |vector: &ast::Point3| finite_vector(transformed(&transform, vector, 0.0));
        let light = match light.light_type {
            LightType::Ambient => LightSource::Ambient { colour },
            LightType::Directional { direction } => LightSource::Directional {
                colour,
                direction: turned(&direction)?,
            },
            LightType::Positional {
                position,
                attenuation,
            } => LightSource::Positional {
                colour,
                position: moved(&position)?,
                attenuation: attenuation.map(|c| c as f32),
            },
            LightType::Spot {
                position,
                direction,
                concentration,
                spread_degrees,
                attenuation,
            } => {
                if !(0.0..=180.0).contains(&spread_degrees) {
                    return Err(format!(
                        "the spot light spread {spread_degrees} degrees is not in 0 to 180"
                    ));
                }
                LightSource::Spot {
                    colour,
                    position: moved(&position)?,
                    direction: turned(&direction)?,
                    concentration: concentration as f32,
                    attenuation: attenuation.map(|c| c as f32),
                    spread_angle: spread_degrees.to_radians() as f32,
                }
            }
        };
        Ok(Operation::SetLightSourceRepresentation {
            workstation: self.id,
            index,
            light,
        })
    }

    fn define_depth_cue(&self, depth_cue: &ast::DefineDepthCue) -> Result<Operation, String> {
        let index = depth_cue.index;
        if !(1..=DEPTH_CUE_INDEX_LAST).contains(&index) {
            return Err(format!(
                "depth cue index {index} is not in 1 to {DEPTH_CUE_INDEX_LAST} (BIF allows up \
                 to 20, the server's depth cue table ends at {DEPTH_CUE_INDEX_LAST})"
            ));
        }
        let representation = match &depth_cue.enabled {
            None => DepthCueRepresentation {
                mode: DepthCueMode::Suppressed,
                reference_planes: [0.0, 1.0],
                scaling: [1.0, 1.0],
                colour: GeneralColour::Rgb([0.0; 3]),
            },
            Some(cue) => {
                let unit = |value: f64| (0.0..=1.0).contains(&value);
                if !(unit(cue.back_plane) && unit(cue.front_plane))
                    || cue.back_plane > cue.front_plane
                {
                    return Err(format!(
                        "the reference planes front {} back {} are not in 0 to 1 with back <= \
                         front",
                        cue.front_plane, cue.back_plane
                    ));
                }
                if !(unit(cue.front_scale) && unit(cue.back_scale)) {
                    return Err(format!(
                        "the scale factors front {} back {} are not in 0 to 1",
                        cue.front_scale, cue.back_scale
                    ));
                }
                DepthCueRepresentation {
                    mode: DepthCueMode::Allowed,
                    reference_planes: [cue.back_plane as f32, cue.front_plane as f32],
                    scaling: [cue.back_scale as f32, cue.front_scale as f32],
                    colour: GeneralColour::Rgb(unit_rgb("depth cue colour", &cue.colour)?),
                }
            }
        };
        Ok(Operation::SetDepthCueRepresentation {
            workstation: self.id,
            index: index as i32,
            representation,
        })
    }

    fn define_colours(
        &self,
        definitions: &[ast::ColourDefinition],
        colours: &mut ColourTable,
    ) -> Result<Vec<Operation>, String> {
        let mut checked = Vec::with_capacity(definitions.len());
        for definition in definitions {
            let index = definition.index;
            let phigs_index = colours
                .get(index)
                .and_then(|_| i32::try_from(index + 1).ok())
                .ok_or_else(|| format!("colour index {index} is not in the colour table"))?;
            checked.push((index, phigs_index, unit_rgb("colour", &definition.colour)?));
        }
        let mut operations = Vec::with_capacity(checked.len());
        for (index, phigs_index, colour) in checked {
            colours.set(index, colour)?;
            operations.push(self.colour_representation(phigs_index, colour));
            if self.background_index == Some(index) {
                operations.push(self.colour_representation(0, colour));
            }
        }
        Ok(operations)
    }
}

/// The view orientation matrix of `vrp`, `vpn` and `vup`.
fn orientation(vrp: ast::Point3, vpn: ast::Point3, vup: ast::Point3) -> Result<Rows, String> {
    let narrow = |v: ast::Point3| v.map(|c| c as f32);
    evaluate_view_orientation_matrix3(narrow(vrp), narrow(vpn), narrow(vup))
        .map(|m| widen(&m))
        .map_err(|error| error.to_string())
}

/// The view mapping matrix of `window` (umin umax vmin vmax on view plane
/// 0) and the other arguments onto `viewport`.
fn mapping(
    window: [f64; 4],
    projection: Projection,
    prp: ast::Point3,
    front: f64,
    back: f64,
    viewport: Limits3,
) -> Result<Rows, String> {
    let mapping = ViewMapping3 {
        window: ViewWindow {
            u_min: window[0] as f32,
            u_max: window[1] as f32,
            v_min: window[2] as f32,
            v_max: window[3] as f32,
        },
        projection_viewport: viewport,
        projection_type: match projection {
            Projection::Parallel => ProjectionType::Parallel,
            Projection::Perspective => ProjectionType::Perspective,
        },
        projection_reference_point: prp.map(|c| c as f32),
        view_plane: 0.0,
        back_plane: back as f32,
        front_plane: front as f32,
    };
    evaluate_view_mapping_matrix3(&mapping)
        .map(|m| widen(&m))
        .map_err(|error| error.to_string())
}

/// `window` (umin umax vmin vmax) corrected to aspect ratio `aspect` about
/// its centre, as `mode` says (the reference's `adjust_window`).
fn adjusted_window(window: [f64; 4], mode: AspectMatch, aspect: f64) -> [f64; 4] {
    let [u_min, u_max, v_min, v_max] = window;
    let (mut width, mut height) = (u_max - u_min, v_max - v_min);
    let own = if height != 0.0 { width / height } else { width };
    let set_width = match mode {
        AspectMatch::AdjustX => true,
        AspectMatch::AdjustY => false,
        AspectMatch::Grow => own < aspect,
        AspectMatch::Shrink => own > aspect,
    };
    if set_width {
        width = height * aspect;
    } else {
        height = width / aspect;
    }
    let (u, v) = ((u_min + u_max) / 2.0, (v_min + v_max) / 2.0);
    [
        u - width / 2.0,
        u + width / 2.0,
        v - height / 2.0,
        v + height / 2.0,
    ]
}

/// `m` applied to `(v, w)`, the first three coordinates.
fn transformed(m: &Rows, v: &ast::Point3, w: f64) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2] + m[i][3] * w)
}

fn finite_vector(v: [f64; 3]) -> Result<[f32; 3], String> {
    let narrow = v.map(|c| c as f32);
    if narrow.iter().all(|c| c.is_finite()) {
        Ok(narrow)
    } else {
        Err(format!("{v:?} is not finite"))
    }
}

fn finite_matrix(rows: &Rows) -> Result<Matrix4, String> {
    let matrix = to_matrix4(rows);
    if matrix.rows.iter().flatten().all(|c| c.is_finite()) {
        Ok(matrix)
    } else {
        Err(format!("the matrix {rows:?} is not finite"))
    }
}

fn widen(m: &Matrix4) -> Rows {
    m.rows.map(|row| row.map(f64::from))
}

/// An RGB colour with every component in 0 to 1.
fn unit_rgb(what: &str, colour: &ast::Colour) -> Result<[f32; 3], String> {
    if colour.iter().all(|c| (0.0..=1.0).contains(c)) {
        Ok(colour.map(|c| c as f32))
    } else {
        Err(format!(
            "the {what} {colour:?} has a component outside 0 to 1"
        ))
    }
}

#[cfg(test)]
mod tests;
