//! Errors and warnings of the BIF reader. Every one carries the file, the
//! line and the column (both 1-based; the column counts bytes, a tab is one)
//! where the reader stopped.

use std::fmt;
use std::path::PathBuf;

/// A place in a BIF source text: 1-based line and byte column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Position {
    /// Line, from 1; lines end at a line feed.
    pub line: u32,
    /// Column, from 1, counted in bytes from the start of the line.
    pub column: u32,
}

impl fmt::Display for Position {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(formatter, "{}:{}", self.line, self.column)
    }
}

/// What went wrong while reading a BIF file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BifErrorKind {
    /// A `%` comment with no closing `%` before the end of the file.
    #[error("comment opened here is not closed (a comment runs from `%` to the next `%`)")]
    UnterminatedComment,
    /// A string with no closing quote before the end of the file.
    #[error("string opened here is not closed")]
    UnterminatedString,
    /// A `{` with no matching `}` before the end of the file.
    #[error("`{{` opened here is not closed before the end of the file")]
    UnterminatedGroup,
    /// `BEGIN_STRUCTURE` or `BEGIN_TEST` without its `END_...` before the end of the file.
    #[error("{what} begun here is not ended before the end of the file")]
    Unended {
        /// What was begun, e.g. "structure 5".
        what: String,
    },
    /// A statement starts with a word that is no BIF entity this reader supports.
    #[error("unknown entity `{word}`")]
    UnknownEntity {
        /// The word as written.
        word: String,
    },
    /// A token the grammar does not allow here.
    #[error("expected {expected}, found {found}")]
    Unexpected {
        /// What the grammar allows here.
        expected: String,
        /// The token found, as written (or "end of file").
        found: String,
    },
    /// A REAL number where the grammar needs an INTEGER (ids, counts, enumerations, flags).
    #[error("expected an integer, found the real number `{found}`")]
    IntegerExpected {
        /// The number as written.
        found: String,
    },
    /// An integer too large for 64 bits.
    #[error("integer `{text}` is out of range")]
    IntegerOutOfRange {
        /// The number as written.
        text: String,
    },
    /// A coordinate or data list whose length does not fit its entity.
    #[error("{entity}: {message}")]
    BadCount {
        /// The entity's keyword.
        entity: &'static str,
        /// What is wrong with the count.
        message: String,
    },
    /// An entity in a place where BIF does not allow it.
    #[error("{entity} is not allowed {place}")]
    Misplaced {
        /// The entity's keyword.
        entity: &'static str,
        /// Where it was found, e.g. "in a geometry file outside a structure".
        place: &'static str,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The path that was tried.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A file that includes itself, directly or through others.
    #[error("{path} includes itself")]
    IncludeCycle {
        /// The file read again.
        path: PathBuf,
    },
    /// Files included deeper than the loader allows.
    #[error("files are included more than {limit} deep")]
    IncludeTooDeep {
        /// The depth limit.
        limit: usize,
    },
}

/// An error of the BIF reader, with the file, line and column where it was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}:{}: {kind}", file.display(), at)]
pub struct BifError {
    /// The file being read (as named to the reader).
    pub file: PathBuf,
    /// Where in that file.
    pub at: Position,
    /// What went wrong.
    pub kind: BifErrorKind,
}

impl BifError {
    /// The 1-based line of the error.
    pub fn line(&self) -> u32 {
        self.at.line
    }

    /// The 1-based column of the error.
    pub fn column(&self) -> u32 {
        self.at.column
    }
}

/// Something the reference PLB warns about and reads anyway (a number that
/// is only partly used, a repeated optional group that is ignored).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BifWarning {
    /// Where in the file.
    pub at: Position,
    /// What was noticed and what the reader did.
    pub message: String,
}

impl fmt::Display for BifWarning {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(formatter, "{}: {}", self.at, self.message)
    }
}
