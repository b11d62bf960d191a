//! The BIF lexer: bytes to tokens with their line and column, following the
//! lexical rules of the reference PLB (`bif_lex.c`, BIF-NOTES.md section 1).
//!
//! - Bytes 0x00-0x20 separate tokens; bytes 0x7F-0xFF are dropped (and end
//!   a token).
//! - `%` starts a comment that runs to the **next** `%`, across lines.
//! - `"..."` and `'...'` are strings; a doubled quote of the same kind
//!   inside stands for one quote.
//! - `{`, `}` and `;` are tokens of their own.
//! - A token starting with a digit, `.`, `+` or `-` is a number: it runs
//!   over digits, `.`, `+`, `-`, `e` and `E` until a second `.` or a second
//!   exponent letter; with `.` or an exponent letter it is REAL, otherwise
//!   INTEGER, and its value is the longest prefix C's `strtod`/`atoi` would
//!   read (`5-3` is 5, with a warning).
//! - Anything else is a keyword, compared without case and without
//!   underscores (`Fill_area_set3` = `FILLAREASET3`).

use super::error::{BifErrorKind, BifWarning, Position};

/// What a token is.
#[derive(Debug, Clone, PartialEq)]
pub enum TokenKind {
    /// A keyword, lower case with the underscores removed.
    Keyword(String),
    /// An INTEGER number.
    Integer(i64),
    /// A REAL number.
    Real(f64),
    /// A quoted string, quotes removed and doubled quotes undone.
    Str(String),
    /// `{`
    OpenBrace,
    /// `}`
    CloseBrace,
    /// `;`
    Semicolon,
    /// The end of the text.
    End,
}

/// One token, with its text as written and where it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    /// What the token is.
    pub kind: TokenKind,
    /// The token as written (for messages); empty at the end of the text.
    pub text: String,
    /// Where the token starts.
    pub at: Position,
}

impl Token {
    /// The token for messages: its text in backquotes, or "end of file".
    pub fn describe(&self) -> String {
        match self.kind {
            TokenKind::End => "end of file".to_owned(),
            TokenKind::Str(_) => format!("string {}", self.text),
            _ => format!("`{}`", self.text),
        }
    }
}

/// A lexer over one BIF text.
pub struct Lexer<'a> {
    bytes: &'a [u8],
    offset: usize,
    line: u32,
    column: u32,
    warnings: Vec<BifWarning>,
}

fn is_separator(byte: u8) -> bool {
    byte <= b' ' || byte >= 0x7F
}

fn ends_word(byte: u8) -> bool {
    is_separator(byte) || matches!(byte, b'%' | b'"' | b'\'' | b'{' | b'}' | b';')
}

fn is_number_start(byte: u8) -> bool {
    byte.is_ascii_digit() || matches!(byte, b'.' | b'+' | b'-')
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Lexer {
            bytes,
            offset: 0,
            line: 1,
            column: 1,
            warnings: Vec::new(),
        }
    }

    /// The warnings collected so far, taken out of the lexer.
    pub fn take_warnings(&mut self) -> Vec<BifWarning> {
        std::mem::take(&mut self.warnings)
    }

    fn position(&self) -> Position {
        Position {
            line: self.line,
            column: self.column,
        }
    }

    fn peek_byte(&self) -> Option<u8> {
        self.bytes.get(self.offset).copied()
    }

    fn advance(&mut self) -> Option<u8> {
        let byte = self.peek_byte()?;
        self.offset += 1;
        if byte == b'\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
        Some(byte)
    }

    /// The next token; `TokenKind::End` at the end of the text (and every
    /// time after). An unterminated comment or string is an error at its
    /// opening character.
    pub fn next_token(&mut self) -> Result<Token, (Position, BifErrorKind)> {
        loop {
            let at = self.position();
            let Some(byte) = self.peek_byte() else {
                return Ok(Token {
                    kind: TokenKind::End,
                    text: String::new(),
                    at,
                });
            };
            if is_separator(byte) {
                self.advance();
                continue;
            }
            if byte == b'%' {
                self.advance();
                loop {
                    match self.advance() {
                        None => return Err((at, BifErrorKind::UnterminatedComment)),
                        Some(b'%') => break,
                        Some(_) => {}
                    }
                }
                continue;
            }
            let single = |kind: TokenKind, text: &str| Token {
                kind,
                text: text.to_owned(),
                at,
            };
            return match byte {
                b'{' => {
                    self.advance();
                    Ok(single(TokenKind::OpenBrace, "{"))
                }
                b'}' => {
                    self.advance();
                    Ok(single(TokenKind::CloseBrace, "}"))
                }
                b';' => {
                    self.advance();
                    Ok(single(TokenKind::Semicolon, ";"))
                }
                b'"' | b'\'' => self.string(byte, at),
                _ if is_number_start(byte) => self.number(at),
                _ => Ok(self.keyword(at)),
            };
        }
    }

    fn string(&mut self, quote: u8, at: Position) -> Result<Token, (Position, BifErrorKind)> {
        self.advance();
        let mut value = String::new();
        loop {
            match self.advance() {
                None => return Err((at, BifErrorKind::UnterminatedString)),
                Some(byte) if byte == quote => {
                    if self.peek_byte() == Some(quote) {
                        self.advance();
                        value.push(char::from(quote));
                    } else {
                        break;
                    }
                }
                Some(byte) if byte >= 0x7F => {}
                Some(byte) => value.push(char::from(byte)),
            }
        }
        let quote = char::from(quote);
        Ok(Token {
            text: format!("{quote}{value}{quote}"),
            kind: TokenKind::Str(value),
            at,
        })
    }

    fn number(&mut self, at: Position) -> Result<Token, (Position, BifErrorKind)> {
        let start = self.offset;
        let mut seen_dot = false;
        let mut seen_exponent = false;
        while let Some(byte) = self.peek_byte() {
            match byte {
                b'0'..=b'9' | b'+' | b'-' => {}
                b'.' if !seen_dot => seen_dot = true,
                b'e' | b'E' if !seen_exponent => seen_exponent = true,
                _ => break,
            }
            self.advance();
        }
        let text: String = self.bytes[start..self.offset]
            .iter()
            .map(|&byte| char::from(byte))
            .collect();
        let (kind, used) = if seen_dot || seen_exponent {
            let used = real_prefix_length(&text);
            let value = text[..used].parse::<f64>().unwrap_or(0.0);
            (TokenKind::Real(value), used)
        } else {
            let used = integer_prefix_length(&text);
            let value = if used == 0 {
                0
            } else {
                text[..used]
                    .parse::<i64>()
                    .map_err(|_| (at, BifErrorKind::IntegerOutOfRange { text: text.clone() }))?
            };
            (TokenKind::Integer(value), used)
        };
        if used < text.len() {
            self.warnings.push(BifWarning {
                at,
                message: format!("number `{text}` is read as `{}`", &text[..used]),
            });
        }
        Ok(Token { kind, text, at })
    }

    fn keyword(&mut self, at: Position) -> Token {
        let start = self.offset;
        while let Some(byte) = self.peek_byte() {
            if ends_word(byte) {
                break;
            }
            self.advance();
        }
        let text: String = self.bytes[start..self.offset]
            .iter()
            .map(|&byte| char::from(byte))
            .collect();
        let normalized = text
            .chars()
            .filter(|&character| character != '_')
            .map(|character| character.to_ascii_lowercase())
            .collect();
        Token {
            kind: TokenKind::Keyword(normalized),
            text,
            at,
        }
    }
}

/// The length of the longest prefix of `text` that C's `atoi` reads:
/// an optional sign and at least one digit (0 when there is none).
fn integer_prefix_length(text: &str) -> usize {
    let bytes = text.as_bytes();
    let sign = usize::from(matches!(bytes.first(), Some(b'+' | b'-')));
    let digits = bytes[sign..]
        .iter()
        .take_while(|b| b.is_ascii_digit())
        .count();
    if digits == 0 {
        0
    } else {
        sign + digits
    }
}

/// The length of the longest prefix of `text` that C's `strtod` reads:
/// `[+-]digits[.digits][e[+-]digits]` with at least one mantissa digit
/// (0 when there is none).
fn real_prefix_length(text: &str) -> usize {
    let bytes = text.as_bytes();
    let mut index = usize::from(matches!(bytes.first(), Some(b'+' | b'-')));
    let count_digits = |from: usize| {
        bytes[from..]
            .iter()
            .take_while(|b| b.is_ascii_digit())
            .count()
    };
    let integer_digits = count_digits(index);
    index += integer_digits;
    let mut fraction_digits = 0;
    if bytes.get(index) == Some(&b'.') {
        fraction_digits = count_digits(index + 1);
        index += 1 + fraction_digits;
    }
    if integer_digits + fraction_digits == 0 {
        return 0;
    }
    if matches!(bytes.get(index), Some(b'e' | b'E')) {
        let mut exponent = index + 1;
        if matches!(bytes.get(exponent), Some(b'+' | b'-')) {
            exponent += 1;
        }
        let exponent_digits = count_digits(exponent);
        if exponent_digits > 0 {
            index = exponent + exponent_digits;
        }
    }
    index
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<TokenKind> {
        let mut lexer = Lexer::new(text.as_bytes());
        let mut out = Vec::new();
        loop {
            match lexer.next_token() {
                Ok(token) if token.kind == TokenKind::End => return out,
                Ok(token) => out.push(token.kind),
                Err((at, kind)) => panic!("lex error at {at}: {kind}"),
            }
        }
    }

    fn keyword(word: &str) -> TokenKind {
        TokenKind::Keyword(word.to_owned())
    }

    #[test]
    fn keywords_ignore_case_and_underscores() {
        assert_eq!(
            kinds("Fill_area_set3 FILLAREASET3 fill_areaset3"),
            vec![
                keyword("fillareaset3"),
                keyword("fillareaset3"),
                keyword("fillareaset3")
            ]
        );
    }

    #[test]
    fn numbers_follow_the_c_prefix_rules() {
        assert_eq!(
            kinds(".5 -.25 1. +3 1e-3 7 5-3"),
            vec![
                TokenKind::Real(0.5),
                TokenKind::Real(-0.25),
                TokenKind::Real(1.0),
                TokenKind::Integer(3),
                TokenKind::Real(0.001),
                TokenKind::Integer(7),
                TokenKind::Integer(5),
            ]
        );
        // A second `.` ends the token and starts a new one.
        assert_eq!(
            kinds("1.2.5"),
            vec![TokenKind::Real(1.2), TokenKind::Real(0.5)]
        );
        // A word starting with `e` is a keyword.
        assert_eq!(kinds("e3"), vec![keyword("e3")]);
    }

    #[test]
    fn partly_read_numbers_warn() {
        let mut lexer = Lexer::new(b"  5-3");
        assert!(matches!(
            lexer.next_token(),
            Ok(Token {
                kind: TokenKind::Integer(5),
                ..
            })
        ));
        let warnings = lexer.take_warnings();
        assert_eq!(warnings.len(), 1);
        assert_eq!(warnings[0].at, Position { line: 1, column: 3 });
    }

    #[test]
    fn comments_run_from_percent_to_percent() {
        assert_eq!(
            kinds("End_Structure % 201 \n more %;%%x"),
            vec![keyword("endstructure"), TokenKind::Semicolon, keyword("x")]
        );
    }

    #[test]
    fn strings_keep_doubled_quotes_and_the_other_quote() {
        assert_eq!(
            kinds(r#""a""b'c" 'it''s'"#),
            vec![
                TokenKind::Str("a\"b'c".to_owned()),
                TokenKind::Str("it's".to_owned())
            ]
        );
    }

    #[test]
    fn punctuation_and_high_bytes() {
        let mut lexer = Lexer::new(b"a\xffb{c};");
        let mut out = Vec::new();
        while let Ok(token) = lexer.next_token() {
            if token.kind == TokenKind::End {
                break;
            }
            out.push((token.kind, token.at.column));
        }
        assert_eq!(
            out,
            vec![
                (keyword("a"), 1),
                (keyword("b"), 3),
                (TokenKind::OpenBrace, 4),
                (keyword("c"), 5),
                (TokenKind::CloseBrace, 6),
                (TokenKind::Semicolon, 7),
            ]
        );
    }

    #[test]
    fn positions_count_lines_and_columns() {
        let mut lexer = Lexer::new(b"a\n\t  bb");
        let first = lexer.next_token().map(|token| token.at);
        let second = lexer.next_token().map(|token| token.at);
        assert_eq!(first, Ok(Position { line: 1, column: 1 }));
        assert_eq!(second, Ok(Position { line: 2, column: 4 }));
    }

    #[test]
    fn unterminated_comment_and_string_are_errors_at_their_start() {
        let mut lexer = Lexer::new(b"line 1 2\n  % never closed\n");
        assert!(lexer.next_token().is_ok());
        assert!(lexer.next_token().is_ok());
        assert!(lexer.next_token().is_ok());
        assert_eq!(
            lexer.next_token(),
            Err((
                Position { line: 2, column: 3 },
                BifErrorKind::UnterminatedComment
            ))
        );
        let mut lexer = Lexer::new(b"text 1 2 'abc");
        for _ in 0..3 {
            assert!(lexer.next_token().is_ok());
        }
        assert_eq!(
            lexer.next_token(),
            Err((
                Position {
                    line: 1,
                    column: 10
                },
                BifErrorKind::UnterminatedString
            ))
        );
    }
}
