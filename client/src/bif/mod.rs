//! The reader of BIF (Benchmark Interface Format 1.1), the language of the
//! GPC Picture Level Benchmark: verb files (`*.vrb`, `tests/*.vNN`) and the
//! geometry files they read (`*.bif`, `*.geo`, `tests/*.dNN`), to the typed
//! entities of [`ast`]; [`translate`] turns structures into the Phigs
//! operations that build them, [`workstation`] the workstation entities
//! (views, lights, depth cue, colours) into workstation operations, and
//! [`plb`] runs a verb file's test loops through a client, frame by frame,
//! measuring them as the benchmark does ([`report`] writes the result).
//!
//! The contract:
//!
//! - [`parse_verb_file`] and [`parse_geometry_file`] read one text;
//!   [`load_verb_file`] reads a verb file from disk together with every
//!   geometry file its `READ_GEOMETRY_FILE` entities name, each resolved
//!   relative to the directory of the file that names it
//!   ([`resolve_include`]), at most [`MAX_INCLUDE_DEPTH`] files deep and
//!   never a file that is already being read.
//! - The lexical rules and grammar are the reference PLB's (`bif_lex.c`,
//!   `bifparse.yacc`, as BIF-NOTES.md sets them out): `%` comments run to
//!   the next `%`, keywords ignore case and underscores, INTEGER slots
//!   refuse REAL numbers, every entity ends with `;`.
//! - A geometry file holds only `BEGIN_STRUCTURE n ; ... END_STRUCTURE ;`
//!   blocks; a verb file never holds one. `CONFIGURATION` may only be a verb
//!   file's first statement; `INVOKE_AT_FRAME` only stands in test loops;
//!   verb entities not in test loops or structures, except
//!   `DEFINE_LIGHT`/`DEFINE_VIEW_SPECIFICATION` at the start of a test loop
//!   (its prefix).
//! - The first error ends the read. Every [`BifError`] names the file, the
//!   line and the column; a word that is no supported entity is
//!   [`BifErrorKind::UnknownEntity`] naming the word (the reference skips
//!   such a statement; Phigs refuses it so that nothing is silently lost).
//!   No input makes the reader panic.
//! - What the reference only warns about (a number whose tail is not read,
//!   `5-3` being 5; a repeated optional group, ignored; a `QUAD_MESH3` whose
//!   vertex count is not rows x columns) comes back as [`BifWarning`]s.

pub mod ast;
pub mod colours;
pub mod error;
pub mod lexer;
pub mod parser;
pub mod plb;
pub mod report;
pub mod translate;
pub mod workstation;

use std::path::{Path, PathBuf};

pub use ast::{Entity, GeometryFile, Statement, Structure, TestLoop, VerbFile, VerbItem};
pub use error::{BifError, BifErrorKind, BifWarning, Position};

use parser::Parser;

/// How many files deep the loader follows includes (the verb file is depth 1).
pub const MAX_INCLUDE_DEPTH: usize = 8;

/// Parses `source` as a verb file; `file` names it in errors.
pub fn parse_verb_file(
    file: &Path,
    source: &[u8],
) -> Result<(VerbFile, Vec<BifWarning>), BifError> {
    let mut parser = Parser::new(file, source);
    let verb = parser.verb_file()?;
    Ok((verb, parser.take_warnings()))
}

/// Parses `source` as a geometry file; `file` names it in errors.
pub fn parse_geometry_file(
    file: &Path,
    source: &[u8],
) -> Result<(GeometryFile, Vec<BifWarning>), BifError> {
    let mut parser = Parser::new(file, source);
    let geometry = parser.geometry_file()?;
    Ok((geometry, parser.take_warnings()))
}

/// The path a file named `name` in `including` stands for: `name` itself
/// when absolute, otherwise relative to the directory of `including`.
pub fn resolve_include(including: &Path, name: &str) -> PathBuf {
    let name = Path::new(name);
    if name.is_absolute() {
        return name.to_path_buf();
    }
    match including.parent() {
        Some(directory) => directory.join(name),
        None => name.to_path_buf(),
    }
}

/// A geometry file the loader read.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedGeometry {
    /// The resolved path.
    pub path: PathBuf,
    /// Its structures.
    pub file: GeometryFile,
    /// What the reader warned about in it.
    pub warnings: Vec<BifWarning>,
}

/// A verb file and the geometry files it reads.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedVerbFile {
    /// The verb file's path, as given.
    pub path: PathBuf,
    /// Its contents.
    pub verb: VerbFile,
    /// What the reader warned about in it.
    pub warnings: Vec<BifWarning>,
    /// Every geometry file named by a `READ_GEOMETRY_FILE`, once each, in
    /// the order they are first named.
    pub geometry: Vec<LoadedGeometry>,
}

impl LoadedVerbFile {
    /// The geometry file a `READ_GEOMETRY_FILE` of this verb file names `name`.
    pub fn geometry_file(&self, name: &str) -> Option<&LoadedGeometry> {
        let path = resolve_include(&self.path, name);
        self.geometry.iter().find(|loaded| loaded.path == path)
    }
}

fn read(path: &Path, named_in: &Path, at: Position) -> Result<Vec<u8>, BifError> {
    std::fs::read(path).map_err(|error| BifError {
        file: named_in.to_path_buf(),
        at,
        kind: BifErrorKind::Io {
            path: path.to_path_buf(),
            message: error.to_string(),
        },
    })
}

/// Reads the geometry file at `path`.
pub fn load_geometry_file(path: &Path) -> Result<LoadedGeometry, BifError> {
    let source = read(path, path, Position { line: 1, column: 1 })?;
    let (file, warnings) = parse_geometry_file(path, &source)?;
    Ok(LoadedGeometry {
        path: path.to_path_buf(),
        file,
        warnings,
    })
}

/// Reads the verb file at `path` and every geometry file it names. An
/// unreadable included file is an error at the `READ_GEOMETRY_FILE` that
/// names it; an error inside one names that file.
pub fn load_verb_file(path: &Path) -> Result<LoadedVerbFile, BifError> {
    let source = read(path, path, Position { line: 1, column: 1 })?;
    let (verb, warnings) = parse_verb_file(path, &source)?;
    let mut loaded = LoadedVerbFile {
        path: path.to_path_buf(),
        verb,
        warnings,
        geometry: Vec::new(),
    };
    // The files being read, outermost first: the verb file. Geometry files
    // name no other files, so includes end one level down; the checks keep
    // a verb file from being read as its own geometry.
    let reading = [identity(path)];
    let mut includes = Vec::new();
    for item in &loaded.verb.items {
        if let VerbItem::Statement(Statement {
            at,
            entity: Entity::ReadGeometryFile(names),
        }) = item
        {
            includes.extend(names.iter().map(|name| (*at, name.clone())));
        }
    }
    for (at, name) in includes {
        let include = resolve_include(path, &name);
        if loaded
            .geometry
            .iter()
            .any(|geometry| geometry.path == include)
        {
            continue;
        }
        let located = |kind| BifError {
            file: path.to_path_buf(),
            at,
            kind,
        };
        if reading.len() >= MAX_INCLUDE_DEPTH {
            return Err(located(BifErrorKind::IncludeTooDeep {
                limit: MAX_INCLUDE_DEPTH,
            }));
        }
        if reading.contains(&identity(&include)) {
            return Err(located(BifErrorKind::IncludeCycle { path: include }));
        }
        let source = read(&include, path, at)?;
        let (file, warnings) = parse_geometry_file(&include, &source)?;
        loaded.geometry.push(LoadedGeometry {
            path: include,
            file,
            warnings,
        });
    }
    Ok(loaded)
}

/// The path a file is known by for cycle checks: canonical where it exists.
fn identity(path: &Path) -> PathBuf {
    path.canonicalize().unwrap_or_else(|_| path.to_path_buf())
}

#[cfg(test)]
mod tests;
