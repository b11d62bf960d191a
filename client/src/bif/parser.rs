//! The BIF recursive-descent parser: tokens from [`super::lexer`] to the
//! typed entities of [`super::ast`], one function per entity, following the
//! grammar of the reference PLB (`bifparse.yacc`, BIF-NOTES.md section 3).
//!
//! Slots for ids, counts, enumerations and flags need an INTEGER token;
//! coordinates, colours and coefficients take INTEGER or REAL. Every entity
//! ends with `;`. The first error ends the parse; a repeated optional group
//! is a warning and the repeat is ignored, as in the reference.

use std::path::{Path, PathBuf};

use super::ast::*;
use super::error::{BifError, BifErrorKind, BifWarning, Position};
use super::lexer::{Lexer, Token, TokenKind};

/// A parser over one BIF text.
pub struct Parser<'a> {
    file: PathBuf,
    lexer: Lexer<'a>,
    peeked: Option<Token>,
    warnings: Vec<BifWarning>,
}

type Parsed<T> = Result<T, BifError>;

/// The options of the generated primitives as read: `EXACT`, `CENTER`
/// (2 or 3 numbers), `RADIUS` and the entity's extra triple (`SCALE_FACTORS`
/// or `NORMAL`).
struct GeneratedOptions {
    exact: bool,
    centre: Option<Vec<f64>>,
    radius: Option<f64>,
    extra: Option<Point3>,
}

/// The optional data groups of the polygon primitives.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Group {
    VertexColours,
    VertexColourIndices,
    VertexNormals,
    FacetColours,
    FacetColourIndices,
    FacetNormals,
    EdgeVisibility,
}

const LINE3_GROUPS: &[Group] = &[Group::VertexColours, Group::VertexColourIndices];
const FACET_GROUPS: &[Group] = &[
    Group::VertexColours,
    Group::VertexColourIndices,
    Group::VertexNormals,
    Group::FacetColours,
    Group::FacetColourIndices,
    Group::FacetNormals,
];
const ALL_GROUPS: &[Group] = &[
    Group::VertexColours,
    Group::VertexColourIndices,
    Group::VertexNormals,
    Group::FacetColours,
    Group::FacetColourIndices,
    Group::FacetNormals,
    Group::EdgeVisibility,
];

fn group_of(word: &str) -> Option<Group> {
    Some(match word {
        "vertexcolors" => Group::VertexColours,
        "vertexcolorindices" => Group::VertexColourIndices,
        "vertexnormals" => Group::VertexNormals,
        "facetcolors" => Group::FacetColours,
        "facetcolorindices" => Group::FacetColourIndices,
        "facetnormals" => Group::FacetNormals,
        "edgevisibility" => Group::EdgeVisibility,
        _ => return None,
    })
}

fn chunks<const N: usize>(numbers: &[f64]) -> Vec<[f64; N]> {
    numbers
        .chunks_exact(N)
        .map(|chunk| {
            let mut point = [0.0; N];
            point.copy_from_slice(chunk);
            point
        })
        .collect()
}

impl<'a> Parser<'a> {
    /// A parser of `source`, naming `file` in its errors.
    pub fn new(file: &Path, source: &'a [u8]) -> Self {
        Parser {
            file: file.to_path_buf(),
            lexer: Lexer::new(source),
            peeked: None,
            warnings: Vec::new(),
        }
    }

    /// The warnings collected (the lexer's included), taken out of the parser.
    pub fn take_warnings(&mut self) -> Vec<BifWarning> {
        let mut warnings = self.lexer.take_warnings();
        warnings.append(&mut self.warnings);
        warnings.sort_by_key(|warning| warning.at);
        warnings
    }

    fn error(&self, at: Position, kind: BifErrorKind) -> BifError {
        BifError {
            file: self.file.clone(),
            at,
            kind,
        }
    }

    fn unexpected(&self, token: &Token, expected: impl Into<String>) -> BifError {
        self.error(
            token.at,
            BifErrorKind::Unexpected {
                expected: expected.into(),
                found: token.describe(),
            },
        )
    }

    fn warn(&mut self, at: Position, message: String) {
        self.warnings.push(BifWarning { at, message });
    }

    fn lex(&mut self) -> Parsed<Token> {
        self.lexer
            .next_token()
            .map_err(|(at, kind)| self.error(at, kind))
    }

    fn peek(&mut self) -> Parsed<&Token> {
        let token = match self.peeked.take() {
            Some(token) => token,
            None => self.lex()?,
        };
        Ok(self.peeked.insert(token))
    }

    fn next(&mut self) -> Parsed<Token> {
        match self.peeked.take() {
            Some(token) => Ok(token),
            None => self.lex(),
        }
    }

    fn peek_is_number(&mut self) -> Parsed<bool> {
        Ok(matches!(
            self.peek()?.kind,
            TokenKind::Integer(_) | TokenKind::Real(_)
        ))
    }

    /// The next token's keyword (normalized), if it is one.
    fn peek_keyword(&mut self) -> Parsed<Option<String>> {
        Ok(match &self.peek()?.kind {
            TokenKind::Keyword(word) => Some(word.clone()),
            _ => None,
        })
    }

    fn semicolon(&mut self, entity: &str) -> Parsed<()> {
        let token = self.next()?;
        if token.kind == TokenKind::Semicolon {
            Ok(())
        } else {
            Err(self.unexpected(&token, format!("`;` ending {entity}")))
        }
    }

    fn integer(&mut self, what: &str) -> Parsed<i64> {
        let token = self.next()?;
        match token.kind {
            TokenKind::Integer(value) => Ok(value),
            TokenKind::Real(_) => Err(self.error(
                token.at,
                BifErrorKind::IntegerExpected { found: token.text },
            )),
            _ => Err(self.unexpected(&token, format!("an integer ({what})"))),
        }
    }

    fn number(&mut self, what: &str) -> Parsed<f64> {
        let token = self.next()?;
        match token.kind {
            TokenKind::Integer(value) => Ok(value as f64),
            TokenKind::Real(value) => Ok(value),
            _ => Err(self.unexpected(&token, format!("a number ({what})"))),
        }
    }

    fn numbers<const N: usize>(&mut self, what: &str) -> Parsed<[f64; N]> {
        let mut values = [0.0; N];
        for value in &mut values {
            *value = self.number(what)?;
        }
        Ok(values)
    }

    fn string(&mut self, what: &str) -> Parsed<String> {
        let token = self.next()?;
        match token.kind {
            TokenKind::Str(value) => Ok(value),
            _ => Err(self.unexpected(&token, format!("a string ({what})"))),
        }
    }

    /// One of the keywords in `choices` (normalized spellings).
    fn choice<T: Copy>(&mut self, choices: &[(&str, T)], expected: &str) -> Parsed<T> {
        let token = self.next()?;
        if let TokenKind::Keyword(word) = &token.kind {
            if let Some((_, value)) = choices.iter().find(|(name, _)| name == word) {
                return Ok(*value);
            }
        }
        Err(self.unexpected(&token, expected))
    }

    fn keyword(&mut self, word: &str, expected: &str) -> Parsed<()> {
        self.choice(&[(word, ())], expected)
    }

    fn composition(&mut self) -> Parsed<Composition> {
        self.choice(
            &[
                ("preconcat", Composition::Preconcat),
                ("postconcat", Composition::Postconcat),
                ("replace", Composition::Replace),
            ],
            "PRECONCAT, POSTCONCAT or REPLACE",
        )
    }

    fn projection(&mut self) -> Parsed<Projection> {
        self.choice(
            &[
                ("parallel", Projection::Parallel),
                ("perspective", Projection::Perspective),
            ],
            "PARALLEL or PERSPECTIVE",
        )
    }

    fn rationality(&mut self) -> Parsed<Rationality> {
        self.choice(
            &[
                ("rational", Rationality::Rational),
                ("nonrational", Rationality::NonRational),
            ],
            "RATIONAL or NON_RATIONAL",
        )
    }

    /// Numbers up to the next token that is not one; returns where the
    /// list starts.
    fn number_list(&mut self) -> Parsed<(Position, Vec<f64>)> {
        let at = self.peek()?.at;
        let mut values = Vec::new();
        while self.peek_is_number()? {
            values.push(self.number("coordinate")?);
        }
        Ok((at, values))
    }

    /// Points of `N` coordinates up to the next token that is not a number.
    fn points<const N: usize>(&mut self, entity: &'static str) -> Parsed<Vec<[f64; N]>> {
        let (at, values) = self.number_list()?;
        if values.len() % N != 0 {
            return Err(self.error(
                at,
                BifErrorKind::BadCount {
                    entity,
                    message: format!(
                        "{} coordinates are not a whole number of {N}D points",
                        values.len()
                    ),
                },
            ));
        }
        Ok(chunks::<N>(&values))
    }

    fn open_brace(&mut self, what: &str) -> Parsed<Position> {
        let token = self.next()?;
        if token.kind == TokenKind::OpenBrace {
            Ok(token.at)
        } else {
            Err(self.unexpected(&token, format!("`{{` opening {what}")))
        }
    }

    /// After the `{` at `open`: whether the next token is the closing `}`
    /// (consumed); an error at the end of the text.
    fn closes(&mut self, open: Position) -> Parsed<bool> {
        match self.peek()?.kind {
            TokenKind::CloseBrace => {
                self.next()?;
                Ok(true)
            }
            TokenKind::End => Err(self.error(open, BifErrorKind::UnterminatedGroup)),
            _ => Ok(false),
        }
    }

    fn inside_group(&self, open: Position) -> String {
        format!("a number or `}}` closing the `{{` at {open}")
    }

    /// `{ r ... }`
    fn number_group(&mut self, what: &str) -> Parsed<(Position, Vec<f64>)> {
        let open = self.open_brace(what)?;
        let mut values = Vec::new();
        while !self.closes(open)? {
            let token = self.next()?;
            match token.kind {
                TokenKind::Integer(value) => values.push(value as f64),
                TokenKind::Real(value) => values.push(value),
                _ => return Err(self.unexpected(&token, self.inside_group(open))),
            }
        }
        Ok((open, values))
    }

    /// `{ i ... }`
    fn integer_group(&mut self, what: &str) -> Parsed<(Position, Vec<i64>)> {
        let open = self.open_brace(what)?;
        let mut values = Vec::new();
        while !self.closes(open)? {
            let token = self.next()?;
            match token.kind {
                TokenKind::Integer(value) => values.push(value),
                TokenKind::Real(_) => {
                    return Err(self.error(
                        token.at,
                        BifErrorKind::IntegerExpected { found: token.text },
                    ))
                }
                _ => return Err(self.unexpected(&token, self.inside_group(open))),
            }
        }
        Ok((open, values))
    }

    /// `{ { i ... } ... }`
    fn integer_groups(&mut self, what: &str) -> Parsed<Vec<Vec<i64>>> {
        let open = self.open_brace(what)?;
        let mut groups = Vec::new();
        while !self.closes(open)? {
            if self.peek()?.kind != TokenKind::OpenBrace {
                let token = self.next()?;
                return Err(
                    self.unexpected(&token, format!("`{{` or `}}` closing the `{{` at {open}"))
                );
            }
            groups.push(self.integer_group(what)?.1);
        }
        Ok(groups)
    }

    /// `{ r ... }` holding exactly `N` numbers.
    fn fixed_group<const N: usize>(
        &mut self,
        entity: &'static str,
        what: &str,
    ) -> Parsed<[f64; N]> {
        let (open, values) = self.number_group(what)?;
        if values.len() != N {
            return Err(self.error(
                open,
                BifErrorKind::BadCount {
                    entity,
                    message: format!("{what} needs {N} numbers, not {}", values.len()),
                },
            ));
        }
        let mut fixed = [0.0; N];
        fixed.copy_from_slice(&values);
        Ok(fixed)
    }

    /// `{ r ... }` holding a whole number of `N`-tuples.
    fn tuple_group<const N: usize>(
        &mut self,
        entity: &'static str,
        what: &str,
    ) -> Parsed<Vec<[f64; N]>> {
        let (open, values) = self.number_group(what)?;
        if values.len() % N != 0 {
            return Err(self.error(
                open,
                BifErrorKind::BadCount {
                    entity,
                    message: format!(
                        "{what} holds {} numbers, not a multiple of {N}",
                        values.len()
                    ),
                },
            ));
        }
        Ok(chunks::<N>(&values))
    }

    /// `{ { r ... } ... }`, each inner group a whole number of `N`-tuples.
    fn tuple_groups<const N: usize>(
        &mut self,
        entity: &'static str,
        what: &str,
    ) -> Parsed<Vec<Vec<[f64; N]>>> {
        let open = self.open_brace(what)?;
        let mut groups = Vec::new();
        while !self.closes(open)? {
            if self.peek()?.kind != TokenKind::OpenBrace {
                let token = self.next()?;
                return Err(
                    self.unexpected(&token, format!("`{{` or `}}` closing the `{{` at {open}"))
                );
            }
            groups.push(self.tuple_group::<N>(entity, what)?);
        }
        Ok(groups)
    }

    fn matrix_rows(&mut self, entity: &'static str) -> Parsed<Matrix4> {
        let mut rows = [[0.0; 4]; 4];
        for row in &mut rows {
            *row = self.fixed_group::<4>(entity, "a matrix row")?;
        }
        Ok(rows)
    }

    /// Whether an optional group was seen before; warns when it was.
    fn repeated(&mut self, seen: bool, at: Position, entity: &str, group: &str) -> bool {
        if seen {
            self.warn(at, format!("{entity}: repeated {group} ignored"));
        }
        seen
    }

    /// The optional data groups in `allowed`, in any order, up to `;`.
    fn vertex_data(&mut self, entity: &'static str, allowed: &[Group]) -> Parsed<VertexData> {
        let mut data = VertexData::default();
        loop {
            let token = self.peek()?.clone();
            let group = match &token.kind {
                TokenKind::Semicolon => return Ok(data),
                TokenKind::Keyword(word) => group_of(word).filter(|group| allowed.contains(group)),
                _ => None,
            };
            let Some(group) = group else {
                return Err(
                    self.unexpected(&token, format!("an optional data group of {entity} or `;`"))
                );
            };
            self.next()?;
            let name = token.text.to_ascii_uppercase();
            match group {
                Group::VertexColours => {
                    let value = self.tuple_group::<3>(entity, "VERTEX_COLORS")?;
                    if !self.repeated(data.vertex_colours.is_some(), token.at, entity, &name) {
                        data.vertex_colours = Some(value);
                    }
                }
                Group::VertexColourIndices => {
                    let value = self.integer_group("VERTEX_COLOR_INDICES")?.1;
                    if !self.repeated(
                        data.vertex_colour_indices.is_some(),
                        token.at,
                        entity,
                        &name,
                    ) {
                        data.vertex_colour_indices = Some(value);
                    }
                }
                Group::VertexNormals => {
                    let value = self.tuple_group::<3>(entity, "VERTEX_NORMALS")?;
                    if !self.repeated(data.vertex_normals.is_some(), token.at, entity, &name) {
                        data.vertex_normals = Some(value);
                    }
                }
                Group::FacetColours => {
                    let value = self.tuple_group::<3>(entity, "FACET_COLORS")?;
                    if !self.repeated(data.facet_colours.is_some(), token.at, entity, &name) {
                        data.facet_colours = Some(value);
                    }
                }
                Group::FacetColourIndices => {
                    let value = self.integer_group("FACET_COLOR_INDICES")?.1;
                    if !self.repeated(data.facet_colour_indices.is_some(), token.at, entity, &name)
                    {
                        data.facet_colour_indices = Some(value);
                    }
                }
                Group::FacetNormals => {
                    let value = self.tuple_group::<3>(entity, "FACET_NORMALS")?;
                    if !self.repeated(data.facet_normals.is_some(), token.at, entity, &name) {
                        data.facet_normals = Some(value);
                    }
                }
                Group::EdgeVisibility => {
                    let value = self.integer_groups("EDGE_VISIBILITY")?;
                    if !self.repeated(data.edge_visibility.is_some(), token.at, entity, &name) {
                        data.edge_visibility = Some(value);
                    }
                }
            }
        }
    }

    /// The optional data groups of `FILL_AREA_SET3`, up to `;`.
    fn contour_data(&mut self) -> Parsed<ContourData> {
        const ENTITY: &str = "FILL_AREA_SET3";
        let mut data = ContourData::default();
        loop {
            let token = self.peek()?.clone();
            let group = match &token.kind {
                TokenKind::Semicolon => return Ok(data),
                TokenKind::Keyword(word) => group_of(word),
                _ => None,
            };
            let Some(group) = group else {
                return Err(
                    self.unexpected(&token, format!("an optional data group of {ENTITY} or `;`"))
                );
            };
            self.next()?;
            let name = token.text.to_ascii_uppercase();
            match group {
                Group::VertexColours => {
                    let value = self.tuple_groups::<3>(ENTITY, "VERTEX_COLORS")?;
                    if !self.repeated(data.vertex_colours.is_some(), token.at, ENTITY, &name) {
                        data.vertex_colours = Some(value);
                    }
                }
                Group::VertexColourIndices => {
                    let value = self.integer_groups("VERTEX_COLOR_INDICES")?;
                    if !self.repeated(
                        data.vertex_colour_indices.is_some(),
                        token.at,
                        ENTITY,
                        &name,
                    ) {
                        data.vertex_colour_indices = Some(value);
                    }
                }
                Group::VertexNormals => {
                    let value = self.tuple_groups::<3>(ENTITY, "VERTEX_NORMALS")?;
                    if !self.repeated(data.vertex_normals.is_some(), token.at, ENTITY, &name) {
                        data.vertex_normals = Some(value);
                    }
                }
                Group::FacetColours => {
                    let value = self.fixed_group::<3>(ENTITY, "FACET_COLORS")?;
                    if !self.repeated(data.facet_colour.is_some(), token.at, ENTITY, &name) {
                        data.facet_colour = Some(value);
                    }
                }
                Group::FacetColourIndices => {
                    let (open, values) = self.integer_group("FACET_COLOR_INDICES")?;
                    let [value] = values[..] else {
                        return Err(self.error(
                            open,
                            BifErrorKind::BadCount {
                                entity: ENTITY,
                                message: format!(
                                    "FACET_COLOR_INDICES needs 1 index, not {}",
                                    values.len()
                                ),
                            },
                        ));
                    };
                    if !self.repeated(data.facet_colour_index.is_some(), token.at, ENTITY, &name) {
                        data.facet_colour_index = Some(value);
                    }
                }
                Group::FacetNormals => {
                    let value = self.fixed_group::<3>(ENTITY, "FACET_NORMALS")?;
                    if !self.repeated(data.facet_normal.is_some(), token.at, ENTITY, &name) {
                        data.facet_normal = Some(value);
                    }
                }
                Group::EdgeVisibility => {
                    let value = self.integer_groups("EDGE_VISIBILITY")?;
                    if !self.repeated(data.edge_visibility.is_some(), token.at, ENTITY, &name) {
                        data.edge_visibility = Some(value);
                    }
                }
            }
        }
    }

    fn surface_properties(&mut self) -> Parsed<SurfaceProperties> {
        let [ambient, diffuse, specular] = self.numbers::<3>("reflection coefficient")?;
        let specular_colour = self.numbers::<3>("specular colour")?;
        let exponent = self.number("specular exponent")?;
        let transparency = self.number("transparency")?;
        Ok(SurfaceProperties {
            ambient,
            diffuse,
            specular,
            specular_colour,
            exponent,
            transparency,
        })
    }

    fn matrix_operation<T>(
        &mut self,
        operand: impl FnOnce(&mut Self) -> Parsed<T>,
    ) -> Parsed<MatrixOperation<T>> {
        let matrix = self.integer("matrix id")?;
        let operand = operand(self)?;
        let composition = self.composition()?;
        Ok(MatrixOperation {
            matrix,
            operand,
            composition,
        })
    }

    /// `EXACT`, `CENTER {..}`, `RADIUS {r}`, `SCALE_FACTORS {..}`, `NORMAL {..}` options of the generated primitives.
    fn generated_options(
        &mut self,
        entity: &'static str,
        centre_size: usize,
        extra: &str,
    ) -> Parsed<GeneratedOptions> {
        let mut exact = false;
        let mut centre = None;
        let mut radius = None;
        let mut extra_value = None;
        loop {
            let token = self.peek()?.clone();
            let word = match &token.kind {
                TokenKind::Semicolon => {
                    return Ok(GeneratedOptions {
                        exact,
                        centre,
                        radius,
                        extra: extra_value,
                    })
                }
                TokenKind::Keyword(word) => word.clone(),
                _ => String::new(),
            };
            let name = token.text.to_ascii_uppercase();
            match word.as_str() {
                "exact" => {
                    self.next()?;
                    if !self.repeated(exact, token.at, entity, &name) {
                        exact = true;
                    }
                }
                "center" => {
                    self.next()?;
                    let (open, values) = self.number_group("CENTER")?;
                    if values.len() != centre_size {
                        return Err(self.error(
                            open,
                            BifErrorKind::BadCount {
                                entity,
                                message: format!(
                                    "CENTER needs {centre_size} numbers, not {}",
                                    values.len()
                                ),
                            },
                        ));
                    }
                    if !self.repeated(centre.is_some(), token.at, entity, &name) {
                        centre = Some(values);
                    }
                }
                "radius" => {
                    self.next()?;
                    let [value] = self.fixed_group::<1>(entity, "RADIUS")?;
                    if !self.repeated(radius.is_some(), token.at, entity, &name) {
                        radius = Some(value);
                    }
                }
                _ if !extra.is_empty() && word == extra => {
                    self.next()?;
                    let value = self.fixed_group::<3>(entity, &name)?;
                    if !self.repeated(extra_value.is_some(), token.at, entity, &name) {
                        extra_value = Some(value);
                    }
                }
                _ => {
                    return Err(self.unexpected(&token, format!("an option of {entity} or `;`")));
                }
            }
        }
    }

    /// The entity introduced by the keyword `token` (already consumed), up
    /// to and including its `;`.
    fn entity(&mut self, token: &Token, word: &str) -> Parsed<Entity> {
        let entity = match word {
            "executestructure" => Entity::ExecuteStructure(self.integer("structure id")?),
            "callstructure" => Entity::CallStructure(self.integer("structure id")?),
            "label" => Entity::Label(self.integer("label")?),

            "marker" => Entity::Marker(self.points::<2>("MARKER")?),
            "marker3" => Entity::Marker3(self.points::<3>("MARKER3")?),
            "line" => Entity::Line(self.points::<2>("LINE")?),
            "line3" => {
                let points = self.points::<3>("LINE3")?;
                let data = self.vertex_data("LINE3", LINE3_GROUPS)?;
                Entity::Line3(Line3 { points, data })
            }
            "polygon" => Entity::Polygon(self.points::<2>("POLYGON")?),
            "polygon3" => {
                let points = self.points::<3>("POLYGON3")?;
                let data = self.vertex_data("POLYGON3", FACET_GROUPS)?;
                Entity::Polygon3(Facets3 { points, data })
            }
            "fillareaset" => {
                let mut contours = vec![self.tuple_group::<2>("FILL_AREA_SET", "a contour")?];
                while self.peek()?.kind == TokenKind::OpenBrace {
                    contours.push(self.tuple_group::<2>("FILL_AREA_SET", "a contour")?);
                }
                Entity::FillAreaSet(contours)
            }
            "fillareaset3" => {
                let mut contours = vec![self.tuple_group::<3>("FILL_AREA_SET3", "a contour")?];
                while self.peek()?.kind == TokenKind::OpenBrace {
                    contours.push(self.tuple_group::<3>("FILL_AREA_SET3", "a contour")?);
                }
                let data = self.contour_data()?;
                Entity::FillAreaSet3(FillAreaSet3 { contours, data })
            }
            "triangle3" => {
                let points = self.points::<3>("TRIANGLE3")?;
                let data = self.vertex_data("TRIANGLE3", FACET_GROUPS)?;
                Entity::Triangle3(Facets3 { points, data })
            }
            "quadmesh3" => {
                let rows = self.integer("rows")?;
                let columns = self.integer("columns")?;
                let at = self.peek()?.at;
                let points = self.points::<3>("QUAD_MESH3")?;
                if i64::try_from(points.len()).ok() != rows.checked_mul(columns) {
                    self.warn(
                        at,
                        format!("QUAD_MESH3: {} vertices for {rows} x {columns}", points.len()),
                    );
                }
                let data = self.vertex_data("QUAD_MESH3", FACET_GROUPS)?;
                Entity::QuadMesh3(QuadMesh3 {
                    rows,
                    columns,
                    points,
                    data,
                })
            }
            "indexpolygons3" => {
                let points = self.points::<3>("INDEX_POLYGONS3")?;
                self.keyword("facetconnectivity", "FACET_CONNECTIVITY after the coordinates of INDEX_POLYGONS3")?;
                let facets = self.integer_groups("FACET_CONNECTIVITY")?;
                let data = self.vertex_data("INDEX_POLYGONS3", ALL_GROUPS)?;
                Entity::IndexPolygons3(IndexPolygons3 { points, facets, data })
            }
            "gensphere3" => {
                let longitudes = self.integer("longitudes")?;
                let latitudes = self.integer("latitudes")?;
                let GeneratedOptions { exact, centre, radius, extra: scale_factors } = self.generated_options("GEN_SPHERE3", 3, "scalefactors")?;
                Entity::GenSphere3(GenSphere3 {
                    longitudes,
                    latitudes,
                    exact,
                    centre: centre.map(|values| chunks::<3>(&values)[0]),
                    radius,
                    scale_factors,
                })
            }
            "gencircle" => {
                let vertices = self.integer("vertices")?;
                let GeneratedOptions { exact, centre, radius, extra: _ } = self.generated_options("GEN_CIRCLE", 2, "")?;
                Entity::GenCircle(GenCircle {
                    vertices,
                    exact,
                    centre: centre.map(|values| chunks::<2>(&values)[0]),
                    radius,
                })
            }
            "gencircle3" => {
                let vertices = self.integer("vertices")?;
                let GeneratedOptions { exact, centre, radius, extra: normal } = self.generated_options("GEN_CIRCLE3", 3, "normal")?;
                Entity::GenCircle3(GenCircle3 {
                    vertices,
                    exact,
                    centre: centre.map(|values| chunks::<3>(&values)[0]),
                    radius,
                    normal,
                })
            }
            "text" => {
                let position = self.numbers::<2>("text position")?;
                let text = self.string("the text")?;
                Entity::Text(Text { position, text })
            }
            "text3" => {
                let position = self.numbers::<3>("text position")?;
                let text = self.string("the text")?;
                let direction = if self.peek_keyword()?.as_deref() == Some("textdirection") {
                    self.next()?;
                    let values = self.fixed_group::<6>("TEXT3", "TEXT_DIRECTION")?;
                    Some([[values[0], values[1], values[2]], [values[3], values[4], values[5]]])
                } else {
                    None
                };
                Entity::Text3(Text3 {
                    position,
                    text,
                    direction,
                })
            }
            "annotationtext3" => {
                let reference = self.numbers::<3>("reference point")?;
                let offset = self.numbers::<3>("annotation offset")?;
                let text = self.string("the text")?;
                Entity::AnnotationText3(AnnotationText3 {
                    reference,
                    offset,
                    text,
                })
            }
            "pixelmap3" => self.pixel_map()?,
            "nonuniformbsplinesurface" => self.nurbs_surface()?,
            "nonuniformbsplinecurve" => {
                let rationality = self.rationality()?;
                let order = self.integer("order")?;
                let (_, control) = self.number_list()?;
                let knots = if self.peek_keyword()?.as_deref() == Some("knots") {
                    self.next()?;
                    Some(self.number_group("KNOTS")?.1)
                } else {
                    None
                };
                Entity::NonUniformBsplineCurve(NurbsCurve {
                    rationality,
                    order,
                    control,
                    knots,
                })
            }

            "markertype" => Entity::MarkerType(self.integer("marker type")?),
            "markersize" => Entity::MarkerSize(self.number("marker size")?),
            "markercolor" => Entity::MarkerColour(self.numbers::<3>("colour")?),
            "markercolorindex" => Entity::MarkerColourIndex(self.integer("colour index")?),
            "linetype" => Entity::LineType(self.integer("line type")?),
            "linewidth" => Entity::LineWidth(self.number("line width")?),
            "linecolor" => Entity::LineColour(self.numbers::<3>("colour")?),
            "linecolorindex" => Entity::LineColourIndex(self.integer("colour index")?),
            "lineshading" => Entity::LineShading(self.integer("shading method")?),
            "interiorstyle" => Entity::InteriorStyle(self.choice(
                &[
                    ("hollow", InteriorStyle::Hollow),
                    ("solid", InteriorStyle::Solid),
                    ("pattern", InteriorStyle::Pattern),
                    ("empty", InteriorStyle::Empty),
                ],
                "HOLLOW, SOLID, PATTERN or EMPTY",
            )?),
            "interiorpatternindex" => Entity::InteriorPatternIndex(self.integer("pattern index")?),
            "interiorcolor" => Entity::InteriorColour(self.numbers::<3>("colour")?),
            "interiorcolorindex" => Entity::InteriorColourIndex(self.integer("colour index")?),
            "backfaceinteriorcolor" => Entity::BackfaceInteriorColour(self.numbers::<3>("colour")?),
            "backfaceinteriorcolorindex" => Entity::BackfaceInteriorColourIndex(self.integer("colour index")?),
            "interiorshading" => Entity::InteriorShading(self.integer("shading method")?),
            "interiorlighting" => Entity::InteriorLighting(self.integer("reflectance equation")?),
            "surfaceproperties" => Entity::SurfaceProperties(self.surface_properties()?),
            "backfaceproperties" => Entity::BackfaceProperties(self.surface_properties()?),
            "backfaceprocessing" => Entity::BackfaceProcessing {
                identify: self.integer("face identification flag")?,
                cull: self.integer("culling mode")?,
            },
            "edgeflag" => Entity::EdgeFlag(self.choice(&[("enable", true), ("disable", false)], "ENABLE or DISABLE")?),
            "edgetype" => Entity::EdgeType(self.integer("edge type")?),
            "edgewidth" => Entity::EdgeWidth(self.number("edge width")?),
            "edgecolor" => Entity::EdgeColour(self.numbers::<3>("colour")?),
            "edgecolorindex" => Entity::EdgeColourIndex(self.integer("colour index")?),
            "textfont" => Entity::TextFont(self.integer("font")?),
            "textprec" => Entity::TextPrecision(self.choice(
                &[
                    ("string", TextPrecision::String),
                    ("char", TextPrecision::Char),
                    ("stroke", TextPrecision::Stroke),
                ],
                "STRING, CHAR or STROKE",
            )?),
            "textcolor" => Entity::TextColour(self.numbers::<3>("colour")?),
            "textcolorindex" => Entity::TextColourIndex(self.integer("colour index")?),
            "textpath" => Entity::TextPath(self.integer("text path")?),
            "textalign" => Entity::TextAlign {
                horizontal: self.integer("horizontal alignment")?,
                vertical: self.integer("vertical alignment")?,
            },
            "charheight" => Entity::CharHeight(self.number("character height")?),
            "charexp" => Entity::CharExpansion(self.number("character expansion")?),
            "charspace" => Entity::CharSpacing(self.number("character spacing")?),
            "charupvector" => Entity::CharUpVector(self.numbers::<2>("up vector")?),
            "annotextcharheight" => Entity::AnnotationCharHeight(self.number("character height")?),
            "annotextcharupvector" => Entity::AnnotationCharUpVector(self.numbers::<2>("up vector")?),
            "annotextstyle" => Entity::AnnotationStyle(self.integer("annotation style")?),
            "hlhsremoval" => Entity::HlhsRemoval(self.choice(
                &[("hlhsenable", true), ("hlhsdisable", false)],
                "HLHS_ENABLE or HLHS_DISABLE",
            )?),
            "depthcueindex" => Entity::DepthCueIndex(self.integer("depth cue index")?),
            "lightstate" => {
                self.keyword("activatelist", "ACTIVATE_LIST")?;
                let activate = self.integer_group("ACTIVATE_LIST")?.1;
                self.keyword("deactivatelist", "DEACTIVATE_LIST")?;
                let deactivate = self.integer_group("DEACTIVATE_LIST")?.1;
                Entity::LightState(LightState { activate, deactivate })
            }
            "curveapproximationcriteria" => {
                Entity::CurveApproximationCriteria(self.integer("criteria type")?, self.number("criteria value")?)
            }
            "trimcurveapproximationcriteria" => {
                Entity::TrimCurveApproximationCriteria(self.integer("criteria type")?, self.number("criteria value")?)
            }
            "surfaceapproximationcriteria" => Entity::SurfaceApproximationCriteria(
                self.integer("criteria type")?,
                self.numbers::<2>("criteria value")?,
            ),

            "identity3" => Entity::Identity3(self.integer("matrix id")?),
            "translate3" => Entity::Translate3(self.matrix_operation(|parser| parser.numbers::<3>("translation"))?),
            "scale3" => Entity::Scale3(self.matrix_operation(|parser| parser.numbers::<3>("scale factor"))?),
            "rotate3" => Entity::Rotate3(self.matrix_operation(|parser| {
                let degrees = parser.number("angle")?;
                let axis = parser.choice(
                    &[("xaxis", Axis::X), ("yaxis", Axis::Y), ("zaxis", Axis::Z)],
                    "X_AXIS, Y_AXIS or Z_AXIS",
                )?;
                Ok(AxisRotation { degrees, axis })
            })?),
            "rotatexyz3" => Entity::RotateXyz3(self.matrix_operation(|parser| parser.numbers::<3>("angle"))?),
            "matrix3" => Entity::Matrix3(self.matrix_operation(|parser| parser.matrix_rows("MATRIX3"))?),
            "concatmatrix3" => Entity::ConcatMatrix3(ConcatMatrix3 {
                operand: self.integer("matrix id")?,
                target: self.integer("matrix id")?,
                composition: self.composition()?,
            }),
            "invertmatrix3" => Entity::InvertMatrix3(self.integer("matrix id")?),
            "getmatrix3" => Entity::GetMatrix3(self.matrix_operation(|parser| {
                parser.choice(
                    &[
                        ("viewmapping", TraversalMatrix::ViewMapping),
                        ("vieworientation", TraversalMatrix::ViewOrientation),
                        ("globalmodelling", TraversalMatrix::GlobalModelling),
                        ("localmodelling", TraversalMatrix::LocalModelling),
                        ("compositemodelling", TraversalMatrix::CompositeModelling),
                    ],
                    "VIEW_MAPPING, VIEW_ORIENTATION, GLOBAL_MODELLING, LOCAL_MODELLING or COMPOSITE_MODELLING",
                )
            })?),
            "pushmatrix3" => Entity::PushMatrix3,
            "popmatrix3" => Entity::PopMatrix3,
            "applytoglobal3" => Entity::ApplyToGlobal3(self.integer("matrix id")?),
            "applytolocal3" => Entity::ApplyToLocal3 {
                matrix: self.integer("matrix id")?,
                composition: self.composition()?,
            },
            "globaltransformation3" => Entity::GlobalTransformation3(self.matrix_rows("GLOBAL_TRANSFORMATION3")?),
            "localtransformation3" => Entity::LocalTransformation3 {
                matrix: self.matrix_rows("LOCAL_TRANSFORMATION3")?,
                composition: self.composition()?,
            },

            "vieworientation3" => Entity::ViewOrientation3(ViewOrientation3 {
                matrix: self.integer("matrix id")?,
                view_reference_point: self.numbers::<3>("view reference point")?,
                view_plane_normal: self.numbers::<3>("view plane normal")?,
                view_up: self.numbers::<3>("view up vector")?,
            }),
            "viewmapping3" => self.view_mapping()?,
            "defineviewspecification" => {
                let view = self.integer("view index")?;
                let orientation_matrix = self.integer("orientation matrix id")?;
                let mapping_matrix = self.integer("mapping matrix id")?;
                let xy_clip = self.choice(&[("xyclip", true), ("noxyclip", false)], "XY_CLIP or NO_XY_CLIP")?;
                let front_clip = self.choice(
                    &[("frontclip", true), ("nofrontclip", false)],
                    "FRONT_CLIP or NO_FRONT_CLIP",
                )?;
                let back_clip = self.choice(&[("backclip", true), ("nobackclip", false)], "BACK_CLIP or NO_BACK_CLIP")?;
                let area = self.numbers::<4>("view area")?;
                Entity::DefineViewSpecification(DefineViewSpecification {
                    view,
                    orientation_matrix,
                    mapping_matrix,
                    xy_clip,
                    front_clip,
                    back_clip,
                    area,
                })
            }
            "defaultviewspecification" => Entity::DefaultViewSpecification(DefaultViewSpecification {
                view: self.integer("view index")?,
                radius: self.number("radius")?,
                projection: self.projection()?,
            }),
            "activeview" => Entity::ActiveView(self.integer("view index")?),

            "definelight" => self.define_light()?,
            "definedepthcue" => {
                let index = self.integer("depth cue index")?;
                let enabled = self.choice(&[("enable", true), ("disable", false)], "ENABLE or DISABLE")?;
                let enabled = if enabled {
                    let values = self.fixed_group::<7>("DEFINE_DEPTHCUE", "the depth cue")?;
                    Some(DepthCue {
                        front_plane: values[0],
                        back_plane: values[1],
                        front_scale: values[2],
                        back_scale: values[3],
                        colour: [values[4], values[5], values[6]],
                    })
                } else {
                    None
                };
                Entity::DefineDepthCue(DefineDepthCue { index, enabled })
            }
            "definecolor" => {
                let mut definitions = Vec::new();
                loop {
                    let index = self.integer("colour index")?;
                    let colour = self.numbers::<3>("colour")?;
                    definitions.push(ColourDefinition { index, colour });
                    if !self.peek_is_number()? {
                        break;
                    }
                }
                Entity::DefineColour(definitions)
            }
            "backgroundcolor" => Entity::BackgroundColour(self.numbers::<3>("colour")?),
            "backgroundcolorindex" => Entity::BackgroundColourIndex(self.integer("colour index")?),

            "configuration" => self.configuration()?,
            "readgeometryfile" => {
                let mut names = vec![self.string("a file name")?];
                while matches!(self.peek()?.kind, TokenKind::Str(_)) {
                    names.push(self.string("a file name")?);
                }
                Entity::ReadGeometryFile(names)
            }
            "cleargeometry" => Entity::ClearGeometry,
            "specifyreportfile" => Entity::SpecifyReportFile(self.string("a file name")?),
            "pause" => Entity::Pause,
            "sleep" => Entity::Sleep(self.integer("seconds")?),
            "invokeatframe" => {
                let mut entries = Vec::new();
                while matches!(self.peek()?.kind, TokenKind::Integer(_) | TokenKind::Real(_)) {
                    let structure = self.integer("structure id")?;
                    let style = self.choice(
                        &[("execute", InvokeStyle::Execute), ("call", InvokeStyle::Call)],
                        "EXECUTE or CALL",
                    )?;
                    let first = self.integer("first frame")?;
                    let last = if self.peek_keyword()?.as_deref() == Some("to") {
                        self.next()?;
                        if self.peek_keyword()?.as_deref() == Some("end") {
                            self.next()?;
                            LastFrame::End
                        } else {
                            LastFrame::Frame(self.integer("last frame or END")?)
                        }
                    } else {
                        LastFrame::Same
                    };
                    entries.push(Invocation {
                        structure,
                        style,
                        first,
                        last,
                    });
                }
                Entity::InvokeAtFrame(entries)
            }
            _ => {
                return Err(self.error(
                    token.at,
                    BifErrorKind::UnknownEntity {
                        word: token.text.clone(),
                    },
                ))
            }
        };
        self.semicolon(entity.keyword())?;
        Ok(entity)
    }

    fn pixel_map(&mut self) -> Parsed<Entity> {
        let corner = self.numbers::<3>("corner")?;
        let columns = self.integer("columns")?;
        let rows = self.integer("rows")?;
        let functions = [
            ("add", PixelFunction::Add),
            ("and", PixelFunction::And),
            ("clear", PixelFunction::Clear),
            ("invert", PixelFunction::Invert),
            ("nand", PixelFunction::Nand),
            ("noop", PixelFunction::Noop),
            ("nor", PixelFunction::Nor),
            ("or", PixelFunction::Or),
            ("replace", PixelFunction::Replace),
            ("set", PixelFunction::Set),
            ("subtractdest", PixelFunction::SubtractDest),
            ("subtractsource", PixelFunction::SubtractSource),
            ("xor", PixelFunction::Xor),
        ];
        let function = match self.peek_keyword()? {
            Some(word) if functions.iter().any(|(name, _)| *name == word) => {
                self.choice(&functions, "a pixel function")?
            }
            _ => PixelFunction::Replace,
        };
        let data = self.choice(
            &[
                ("pixelvalues", PixelData::PixelValues),
                ("intensityvalues", PixelData::IntensityValues),
                ("pixelvaluesegments", PixelData::PixelValueSegments),
                ("intensityvaluesegments", PixelData::IntensityValueSegments),
            ],
            "a pixel function, PIXEL_VALUES, INTENSITY_VALUES, PIXEL_VALUE_SEGMENTS or INTENSITY_VALUE_SEGMENTS",
        )?;
        let values = self.integer_group("the pixel values")?.1;
        let palette = if self.peek_keyword()?.as_deref() == Some("pseudocolor") {
            self.next()?;
            Some(self.tuple_group::<3>("PIXEL_MAP3", "PSEUDO_COLOR")?)
        } else {
            None
        };
        Ok(Entity::PixelMap3(PixelMap3 {
            corner,
            columns,
            rows,
            function,
            data,
            values,
            palette,
        }))
    }

    fn nurbs_surface(&mut self) -> Parsed<Entity> {
        const ENTITY: &str = "NON_UNIFORM_BSPLINE_SURFACE";
        let rationality = self.rationality()?;
        let u_order = self.integer("u order")?;
        let v_order = self.integer("v order")?;
        let u_count = self.integer("u control points")?;
        let v_count = self.integer("v control points")?;
        let (at, control) = self.number_list()?;
        let size = if rationality == Rationality::Rational {
            4
        } else {
            3
        };
        let expected = u_count
            .checked_mul(v_count)
            .and_then(|count| count.checked_mul(size));
        if i64::try_from(control.len()).ok() != expected {
            return Err(self.error(
                at,
                BifErrorKind::BadCount {
                    entity: ENTITY,
                    message: format!(
                        "{} control point numbers for {u_count} x {v_count} points of {size}",
                        control.len()
                    ),
                },
            ));
        }
        let mut surface = NurbsSurface {
            rationality,
            u_order,
            v_order,
            u_count,
            v_count,
            control,
            u_knots: None,
            v_knots: None,
            trim_loops: Vec::new(),
        };
        loop {
            let token = self.peek()?.clone();
            let word = match &token.kind {
                TokenKind::Semicolon => return Ok(Entity::NonUniformBsplineSurface(surface)),
                TokenKind::Keyword(word) => word.clone(),
                _ => String::new(),
            };
            let name = token.text.to_ascii_uppercase();
            match word.as_str() {
                "uknots" => {
                    self.next()?;
                    let knots = self.number_group("UKNOTS")?.1;
                    if !self.repeated(surface.u_knots.is_some(), token.at, ENTITY, &name) {
                        surface.u_knots = Some(knots);
                    }
                }
                "vknots" => {
                    self.next()?;
                    let knots = self.number_group("VKNOTS")?.1;
                    if !self.repeated(surface.v_knots.is_some(), token.at, ENTITY, &name) {
                        surface.v_knots = Some(knots);
                    }
                }
                "trimloop" => {
                    self.next()?;
                    let trim_loop = self.trim_loop()?;
                    surface.trim_loops.push(trim_loop);
                }
                _ => {
                    return Err(self.unexpected(
                        &token,
                        format!("UKNOTS, VKNOTS, TRIMLOOP or `;` in {ENTITY}"),
                    ))
                }
            }
        }
    }

    /// `{ TRIMCURVE { ... } ... }` after `TRIMLOOP`.
    fn trim_loop(&mut self) -> Parsed<Vec<TrimCurve>> {
        let open = self.open_brace("TRIMLOOP")?;
        let mut curves = Vec::new();
        while !self.closes(open)? {
            self.keyword("trimcurve", "TRIMCURVE or `}` in TRIMLOOP")?;
            let curve_open = self.open_brace("TRIMCURVE")?;
            let rationality = self.rationality()?;
            let order = self.integer("order")?;
            let (_, control) = self.number_list()?;
            let knots = if self.peek_keyword()?.as_deref() == Some("knots") {
                self.next()?;
                Some(self.number_group("KNOTS")?.1)
            } else {
                None
            };
            if !self.closes(curve_open)? {
                let token = self.next()?;
                return Err(self.unexpected(
                    &token,
                    format!("KNOTS or `}}` closing the `{{` at {curve_open}"),
                ));
            }
            curves.push(TrimCurve {
                rationality,
                order,
                control,
                knots,
            });
        }
        Ok(curves)
    }

    fn view_mapping(&mut self) -> Parsed<Entity> {
        let matrix = self.integer("matrix id")?;
        let window = self.numbers::<4>("view window")?;
        let projection = self.projection()?;
        let projection_reference_point = self.numbers::<3>("projection reference point")?;
        let front = self.number("front plane")?;
        let back = self.number("back plane")?;
        let match_view_area = if self.peek_keyword()?.as_deref() == Some("matchviewarea") {
            self.next()?;
            let open = self.open_brace("MATCH_VIEW_AREA")?;
            let area = self.numbers::<4>("view area")?;
            let mode = self.choice(
                &[
                    ("adjustx", AspectMatch::AdjustX),
                    ("adjusty", AspectMatch::AdjustY),
                    ("grow", AspectMatch::Grow),
                    ("shrink", AspectMatch::Shrink),
                ],
                "ADJUST_X, ADJUST_Y, GROW or SHRINK",
            )?;
            if !self.closes(open)? {
                let token = self.next()?;
                return Err(self.unexpected(&token, format!("`}}` closing the `{{` at {open}")));
            }
            Some(MatchViewArea { area, mode })
        } else {
            None
        };
        Ok(Entity::ViewMapping3(ViewMapping3 {
            matrix,
            window,
            projection,
            projection_reference_point,
            front,
            back,
            match_view_area,
        }))
    }

    fn define_light(&mut self) -> Parsed<Entity> {
        const ENTITY: &str = "DEFINE_LIGHT";
        let light = self.integer("light index")?;
        let colour = self.numbers::<3>("colour")?;
        let light_type = match self.peek_keyword()?.as_deref() {
            Some("ambientlight") => {
                self.next()?;
                LightType::Ambient
            }
            Some("directionallight") => {
                self.next()?;
                LightType::Directional {
                    direction: self.fixed_group::<3>(ENTITY, "DIRECTIONAL_LIGHT")?,
                }
            }
            Some("positionallight") => {
                self.next()?;
                let values = self.fixed_group::<5>(ENTITY, "POSITIONAL_LIGHT")?;
                LightType::Positional {
                    position: [values[0], values[1], values[2]],
                    attenuation: [values[3], values[4]],
                }
            }
            Some("spotlight") => {
                self.next()?;
                let values = self.fixed_group::<10>(ENTITY, "SPOT_LIGHT")?;
                LightType::Spot {
                    position: [values[0], values[1], values[2]],
                    direction: [values[3], values[4], values[5]],
                    concentration: values[6],
                    spread_degrees: values[7],
                    attenuation: [values[8], values[9]],
                }
            }
            _ => LightType::Ambient,
        };
        let transform = if self.peek_keyword()?.as_deref() == Some("ldtransform") {
            self.next()?;
            let (open, ids) = self.integer_group("LD_TRANSFORM")?;
            let [id] = ids[..] else {
                return Err(self.error(
                    open,
                    BifErrorKind::BadCount {
                        entity: ENTITY,
                        message: format!("LD_TRANSFORM needs 1 matrix id, not {}", ids.len()),
                    },
                ));
            };
            Some(id)
        } else {
            None
        };
        Ok(Entity::DefineLight(DefineLight {
            light,
            colour,
            light_type,
            transform,
        }))
    }

    fn configuration(&mut self) -> Parsed<Entity> {
        let mut configuration = Configuration::default();
        while let Some(word) = self.peek_keyword()? {
            let token = self.next()?;
            let name = token.text.to_ascii_uppercase();
            let seen = match word.as_str() {
                "rgb" | "cie" | "hsv" | "hls" => {
                    let model = match word.as_str() {
                        "rgb" => ColourModel::Rgb,
                        "cie" => ColourModel::Cie,
                        "hsv" => ColourModel::Hsv,
                        _ => ColourModel::Hls,
                    };
                    configuration.colour_model.replace(model).is_some()
                }
                "doublebuffer" | "singlebuffer" => configuration
                    .double_buffer
                    .replace(word == "doublebuffer")
                    .is_some(),
                "truecolor" | "pseudocolor" => configuration.true_colour.replace(word == "truecolor").is_some(),
                "windowsize" => {
                    let width = self.integer("window width")?;
                    let height = self.integer("window height")?;
                    configuration.window_size.replace([width, height]).is_some()
                }
                _ => {
                    return Err(self.unexpected(
                        &token,
                        "RGB, CIE, HSV, HLS, DOUBLE_BUFFER, SINGLE_BUFFER, TRUE_COLOR, PSEUDO_COLOR, WINDOW_SIZE or `;`",
                    ))
                }
            };
            if seen {
                self.warn(
                    token.at,
                    format!("CONFIGURATION: repeated {name}; the last one counts"),
                );
            }
        }
        Ok(Entity::Configuration(configuration))
    }

    /// The next statement-starting keyword, without consuming it: `None` at
    /// the end of the text; an error for any other token.
    fn statement_start(&mut self) -> Parsed<Option<(Token, String)>> {
        let token = self.peek()?.clone();
        match &token.kind {
            TokenKind::End => Ok(None),
            TokenKind::Keyword(word) => {
                let word = word.clone();
                Ok(Some((token, word)))
            }
            _ => Err(self.unexpected(&token, "an entity keyword")),
        }
    }

    /// The statement starting with `token` (peeked, consumed here).
    fn statement(&mut self, token: &Token, word: &str) -> Parsed<Statement> {
        self.next()?;
        let entity = self.entity(token, word)?;
        Ok(Statement {
            at: token.at,
            entity,
        })
    }

    fn misplaced(&self, at: Position, entity: &'static str, place: &'static str) -> BifError {
        self.error(at, BifErrorKind::Misplaced { entity, place })
    }

    /// A whole geometry file: `BEGIN_STRUCTURE` blocks.
    pub fn geometry_file(&mut self) -> Parsed<GeometryFile> {
        let mut file = GeometryFile::default();
        while let Some((token, word)) = self.statement_start()? {
            match word.as_str() {
                "beginstructure" => file.structures.push(self.structure(&token)?),
                "endstructure" => {
                    return Err(self.misplaced(
                        token.at,
                        "END_STRUCTURE",
                        "without its BEGIN_STRUCTURE",
                    ))
                }
                "begintest" | "endtest" => {
                    return Err(self.misplaced(
                        token.at,
                        "BEGIN_TEST/END_TEST",
                        "in a geometry file",
                    ))
                }
                _ => {
                    let statement = self.statement(&token, &word)?;
                    return Err(self.misplaced(
                        statement.at,
                        statement.entity.keyword(),
                        "in a geometry file outside BEGIN_STRUCTURE ... END_STRUCTURE",
                    ));
                }
            }
        }
        Ok(file)
    }

    /// `BEGIN_STRUCTURE n ; ... END_STRUCTURE ;` starting at `begin` (peeked).
    fn structure(&mut self, begin: &Token) -> Parsed<Structure> {
        self.next()?;
        let id = self.integer("structure id")?;
        self.semicolon("BEGIN_STRUCTURE")?;
        let mut body = Vec::new();
        loop {
            let Some((token, word)) = self.statement_start()? else {
                return Err(self.error(
                    begin.at,
                    BifErrorKind::Unended {
                        what: format!("structure {id}"),
                    },
                ));
            };
            match word.as_str() {
                "endstructure" => {
                    self.next()?;
                    self.semicolon("END_STRUCTURE")?;
                    return Ok(Structure {
                        at: begin.at,
                        id,
                        body,
                    });
                }
                "beginstructure" => {
                    return Err(self.misplaced(
                        token.at,
                        "BEGIN_STRUCTURE",
                        "inside another structure",
                    ))
                }
                "begintest" | "endtest" => {
                    return Err(self.misplaced(
                        token.at,
                        "BEGIN_TEST/END_TEST",
                        "inside a structure",
                    ))
                }
                _ => {
                    let statement = self.statement(&token, &word)?;
                    if statement.entity.class() != EntityClass::Geometry {
                        return Err(self.misplaced(
                            statement.at,
                            statement.entity.keyword(),
                            "inside a structure",
                        ));
                    }
                    body.push(statement);
                }
            }
        }
    }

    /// A whole verb file: verb entities, immediate geometry entities and test loops.
    pub fn verb_file(&mut self) -> Parsed<VerbFile> {
        let mut file = VerbFile::default();
        while let Some((token, word)) = self.statement_start()? {
            match word.as_str() {
                "begintest" => file.items.push(VerbItem::Test(self.test_loop(&token)?)),
                "beginstructure" => {
                    return Err(self.misplaced(
                        token.at,
                        "BEGIN_STRUCTURE",
                        "in a verb file (only in geometry files)",
                    ))
                }
                "endstructure" => {
                    return Err(self.misplaced(
                        token.at,
                        "END_STRUCTURE",
                        "without its BEGIN_STRUCTURE",
                    ))
                }
                "endtest" => {
                    return Err(self.misplaced(token.at, "END_TEST", "without its BEGIN_TEST"))
                }
                _ => {
                    let statement = self.statement(&token, &word)?;
                    match statement.entity {
                        Entity::InvokeAtFrame(_) => {
                            return Err(self.misplaced(
                                statement.at,
                                "INVOKE_AT_FRAME",
                                "outside a test loop",
                            ))
                        }
                        Entity::Configuration(_) if !file.items.is_empty() => {
                            return Err(self.misplaced(
                                statement.at,
                                "CONFIGURATION",
                                "except as the first statement of a verb file",
                            ))
                        }
                        _ => {}
                    }
                    file.items.push(VerbItem::Statement(statement));
                }
            }
        }
        Ok(file)
    }

    /// `BEGIN_TEST n ; [prefix] body END_TEST ;` starting at `begin` (peeked).
    fn test_loop(&mut self, begin: &Token) -> Parsed<TestLoop> {
        self.next()?;
        let frames = self.integer("number of frames")?;
        self.semicolon("BEGIN_TEST")?;
        let mut prefix = Vec::new();
        let mut body = Vec::new();
        loop {
            let Some((token, word)) = self.statement_start()? else {
                return Err(self.error(
                    begin.at,
                    BifErrorKind::Unended {
                        what: format!("test loop of {frames} frames"),
                    },
                ));
            };
            match word.as_str() {
                "endtest" => {
                    self.next()?;
                    self.semicolon("END_TEST")?;
                    return Ok(TestLoop {
                        at: begin.at,
                        frames,
                        prefix,
                        body,
                    });
                }
                "begintest" => {
                    return Err(self.misplaced(token.at, "BEGIN_TEST", "inside another test loop"))
                }
                "beginstructure" | "endstructure" => {
                    return Err(self.misplaced(
                        token.at,
                        "BEGIN_STRUCTURE/END_STRUCTURE",
                        "inside a test loop",
                    ))
                }
                _ => {
                    let statement = self.statement(&token, &word)?;
                    match statement.entity {
                        Entity::DefineLight(_) | Entity::DefineViewSpecification(_) if body.is_empty() => {
                            prefix.push(statement)
                        }
                        _ if statement.entity.class() == EntityClass::Verb => {
                            return Err(self.misplaced(
                                statement.at,
                                statement.entity.keyword(),
                                "in a test loop (only DEFINE_LIGHT and DEFINE_VIEW_SPECIFICATION, before the body)",
                            ))
                        }
                        _ => body.push(statement),
                    }
                }
            }
        }
    }
}
