//! The bytes of an archive file, format version 1.
//!
//! `docs/archive-format.md` specifies the layout byte by byte. In short: a
//! 32-byte header (magic, format version, flags, the protocol version the
//! elements were encoded with, the structure count, the file length and the
//! header's CRC-32), then one record per structure in strictly ascending
//! order of identifier, each with its own CRC-32. An element is stored as
//! the wire encoding of the operation that creates it (`PROTOCOL.md`,
//! sections 4 and 6), so the protocol's layouts define the element bytes.
//!
//! Decoding checks everything before it returns anything: a file that is
//! not an archive, has another format version, is truncated, extended or
//! has any byte changed is refused with the [`Damage`] that says where.

use std::collections::BTreeMap;

use phigs_protocol::{codec, Operation, PROTOCOL_VERSION};

use crate::crc32::crc32;
use crate::css::Element;

/// The first eight bytes of every archive file: a byte with the high bit
/// set (catches 7-bit transfers), `PHAR`, then CR LF and Ctrl-Z (catch
/// line-ending conversions), as PNG does.
pub const MAGIC: [u8; 8] = [0x89, b'P', b'H', b'A', b'R', 0x0D, 0x0A, 0x1A];

/// The format version this module writes and reads.
pub const FORMAT_VERSION: u16 = 1;

/// Bytes of the header.
pub const HEADER_LEN: usize = 32;

/// Bytes of a record before its body: the body length.
const RECORD_PREFIX_LEN: usize = 8;

/// Bytes of a record's checksum, after its body.
const CHECKSUM_LEN: usize = 4;

/// Why bytes are not a valid archive file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Damage {
    /// The magic bytes are missing: not a Phigs archive file at all.
    #[error(
        "it does not start with the Phigs archive magic bytes, so it is not a Phigs archive file"
    )]
    NotAnArchive,
    /// The header names a format version this server does not read.
    #[error("it is in archive format version {found}; this server reads version {FORMAT_VERSION}")]
    UnsupportedVersion {
        /// The version found.
        found: u16,
    },
    /// The file ends before a part it must have.
    #[error("it is truncated: {part} needs {needed} bytes at offset {offset} but the file ends at {length}")]
    Truncated {
        /// What was being read.
        part: &'static str,
        /// Where it starts.
        offset: u64,
        /// How many bytes it needs.
        needed: u64,
        /// The file's length.
        length: u64,
    },
    /// The header's checksum does not match its bytes.
    #[error("its header checksum does not match: the header is damaged")]
    HeaderChecksum,
    /// The header sets flags that format version 1 does not define.
    #[error("its header sets flags {found:#06x}, which format version 1 does not define")]
    UnknownFlags {
        /// The flags found.
        found: u16,
    },
    /// The elements were encoded by a newer protocol than this server's.
    #[error("its elements are encoded in protocol version {found}, newer than this server's {PROTOCOL_VERSION}")]
    NewerProtocol {
        /// The protocol version found.
        found: u32,
    },
    /// The header's file length is not the file's length.
    #[error("its header records a length of {recorded} bytes but the file has {actual}")]
    LengthMismatch {
        /// The length the header records.
        recorded: u64,
        /// The file's length.
        actual: u64,
    },
    /// A record's checksum does not match its bytes.
    #[error(
        "the checksum of record {index} (at offset {offset}) does not match: the record is damaged"
    )]
    RecordChecksum {
        /// The record's position in the file, from 0.
        index: u32,
        /// Where it starts.
        offset: u64,
    },
    /// Records are not in strictly ascending order of structure identifier.
    #[error("record {index} holds structure {structure} after structure {previous}; records must be in strictly ascending order")]
    RecordOrder {
        /// The record's position in the file, from 0.
        index: u32,
        /// Its structure.
        structure: i32,
        /// The structure of the record before it.
        previous: i32,
    },
    /// A record's body is shorter than its identifier and element count.
    #[error("record {index} has a body of {len} bytes, fewer than the 8 of its identifier and element count")]
    ShortRecord {
        /// The record's position in the file, from 0.
        index: u32,
        /// The body's length.
        len: usize,
    },
    /// A record's body does not hold what its counts say.
    #[error("record {index} (structure {structure}) is malformed: {reason}")]
    BadRecord {
        /// The record's position in the file, from 0.
        index: u32,
        /// Its structure.
        structure: i32,
        /// What is wrong.
        reason: String,
    },
    /// Bytes follow the last record.
    #[error("{extra} bytes follow the last of its {count} records")]
    TrailingBytes {
        /// How many.
        extra: u64,
        /// The records the header announces.
        count: u32,
    },
}

/// Why structures could not be encoded.
#[derive(Debug, thiserror::Error)]
pub enum EncodeError {
    /// An element could not be encoded.
    #[error("element {position} of structure {structure} cannot be encoded: {source}")]
    Element {
        /// The structure.
        structure: i32,
        /// The element's position, from 1.
        position: usize,
        /// Why.
        source: codec::CodecError,
    },
    /// A count does not fit its field.
    #[error("{what} is too large for an archive file")]
    TooLarge {
        /// What.
        what: String,
    },
}

/// Encodes `structures` as the bytes of an archive file.
pub fn encode(structures: &BTreeMap<i32, Vec<Element>>) -> Result<Vec<u8>, EncodeError> {
    let count = u32::try_from(structures.len()).map_err(|_| EncodeError::TooLarge {
        what: format!("{} structures", structures.len()),
    })?;
    let mut out = vec![0; HEADER_LEN];
    let mut element_bytes = Vec::new();
    for (&id, elements) in structures {
        let start = out.len();
        out.extend_from_slice(&[0; RECORD_PREFIX_LEN]);
        out.extend_from_slice(&id.to_le_bytes());
        let element_count = u32::try_from(elements.len()).map_err(|_| EncodeError::TooLarge {
            what: format!("structure {id} with {} elements", elements.len()),
        })?;
        out.extend_from_slice(&element_count.to_le_bytes());
        for (index, element) in elements.iter().enumerate() {
            element_bytes.clear();
            codec::encode_into(&element.to_operation(), &mut element_bytes).map_err(|source| {
                EncodeError::Element {
                    structure: id,
                    position: index + 1,
                    source,
                }
            })?;
            let len = u32::try_from(element_bytes.len()).map_err(|_| EncodeError::TooLarge {
                what: format!("element {} of structure {id}", index + 1),
            })?;
            out.extend_from_slice(&len.to_le_bytes());
            out.extend_from_slice(&element_bytes);
        }
        let body_len = (out.len() - start - RECORD_PREFIX_LEN) as u64;
        out[start..start + RECORD_PREFIX_LEN].copy_from_slice(&body_len.to_le_bytes());
        let checksum = crc32(&out[start..]);
        out.extend_from_slice(&checksum.to_le_bytes());
    }
    let file_len = out.len() as u64;
    out[0..8].copy_from_slice(&MAGIC);
    out[8..10].copy_from_slice(&FORMAT_VERSION.to_le_bytes());
    out[10..12].copy_from_slice(&0u16.to_le_bytes());
    out[12..16].copy_from_slice(&PROTOCOL_VERSION.to_le_bytes());
    out[16..20].copy_from_slice(&count.to_le_bytes());
    out[20..28].copy_from_slice(&file_len.to_le_bytes());
    let checksum = crc32(&out[..28]);
    out[28..32].copy_from_slice(&checksum.to_le_bytes());
    Ok(out)
}

/// What a valid header says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Header {
    /// Records that follow.
    pub structure_count: u32,
    /// The whole file's length in bytes.
    pub file_len: u64,
}

/// Checks the header at the start of `bytes` (at least [`HEADER_LEN`]
/// bytes of the file, or all of it if shorter) and returns what it says.
pub fn decode_header(bytes: &[u8]) -> Result<Header, Damage> {
    let magic_len = bytes.len().min(MAGIC.len());
    if bytes[..magic_len] != MAGIC[..magic_len] {
        return Err(Damage::NotAnArchive);
    }
    if bytes.len() >= 10 {
        let version = u16::from_le_bytes([bytes[8], bytes[9]]);
        if version != FORMAT_VERSION {
            return Err(Damage::UnsupportedVersion { found: version });
        }
    }
    let header = bytes.get(..HEADER_LEN).ok_or(Damage::Truncated {
        part: "the header",
        offset: 0,
        needed: HEADER_LEN as u64,
        length: bytes.len() as u64,
    })?;
    let mut reader = Reader::new(header);
    reader.skip(10);
    if reader.u32_at(28) != crc32(&header[..28]) {
        return Err(Damage::HeaderChecksum);
    }
    let flags = reader.u16();
    if flags != 0 {
        return Err(Damage::UnknownFlags { found: flags });
    }
    let protocol = reader.u32();
    if protocol > PROTOCOL_VERSION {
        return Err(Damage::NewerProtocol { found: protocol });
    }
    Ok(Header {
        structure_count: reader.u32(),
        file_len: reader.u64(),
    })
}

/// Decodes the bytes of a whole archive file. Every element must pass the
/// checks of [`Element::validated`], with at most `max_points` points in a
/// primitive, as if a client had sent it.
pub fn decode(bytes: &[u8], max_points: usize) -> Result<BTreeMap<i32, Vec<Element>>, Damage> {
    let header = decode_header(bytes)?;
    let actual = bytes.len() as u64;
    if header.file_len != actual {
        return Err(Damage::LengthMismatch {
            recorded: header.file_len,
            actual,
        });
    }
    let mut structures = BTreeMap::new();
    let mut offset = HEADER_LEN;
    let mut previous = None;
    for index in 0..header.structure_count {
        let (id, elements, next) = decode_record(bytes, offset, index, max_points)?;
        if let Some(previous) = previous.filter(|&previous| previous >= id) {
            return Err(Damage::RecordOrder {
                index,
                structure: id,
                previous,
            });
        }
        previous = Some(id);
        structures.insert(id, elements);
        offset = next;
    }
    if offset != bytes.len() {
        return Err(Damage::TrailingBytes {
            extra: (bytes.len() - offset) as u64,
            count: header.structure_count,
        });
    }
    Ok(structures)
}

/// Decodes the record at `offset`: its structure, elements and where the
/// next record starts.
fn decode_record(
    bytes: &[u8],
    offset: usize,
    index: u32,
    max_points: usize,
) -> Result<(i32, Vec<Element>, usize), Damage> {
    let truncated = |part, at: usize, needed: u64| Damage::Truncated {
        part,
        offset: at as u64,
        needed,
        length: bytes.len() as u64,
    };
    let body_start = offset + RECORD_PREFIX_LEN;
    let prefix = bytes
        .get(offset..body_start)
        .ok_or_else(|| truncated("a record's length", offset, RECORD_PREFIX_LEN as u64))?;
    let body_len = Reader::new(prefix).u64();
    let needed = body_len.saturating_add(CHECKSUM_LEN as u64);
    let available = (bytes.len() - body_start) as u64;
    if needed > available {
        return Err(truncated(
            "a record's body and checksum",
            body_start,
            needed,
        ));
    }
    // Both fit in the slice, so they fit in usize.
    let body_end = body_start + body_len as usize;
    let end = body_end + CHECKSUM_LEN;
    let stored = Reader::new(&bytes[body_end..end]).u32();
    if stored != crc32(&bytes[offset..body_end]) {
        return Err(Damage::RecordChecksum {
            index,
            offset: offset as u64,
        });
    }
    let body = &bytes[body_start..body_end];
    let malformed = |structure, reason: String| Damage::BadRecord {
        index,
        structure,
        reason,
    };
    if body.len() < 8 {
        return Err(Damage::ShortRecord {
            index,
            len: body.len(),
        });
    }
    let mut reader = Reader::new(body);
    let id = reader.i32();
    let count = reader.u32();
    let mut elements = Vec::new();
    for position in 1..=count {
        let len = reader
            .take(4)
            .map(|b| Reader::new(b).u32())
            .ok_or_else(|| {
                malformed(
                    id,
                    format!("its body ends before element {position} of {count}"),
                )
            })?;
        let element_bytes = reader.take(len as usize).ok_or_else(|| {
            malformed(
                id,
                format!("element {position} claims {len} bytes, more than the body has left"),
            )
        })?;
        let operation: Operation = codec::decode(element_bytes)
            .map_err(|e| malformed(id, format!("element {position} cannot be decoded: {e}")))?;
        let element = Element::validated(&operation, max_points).map_err(|(_, refusal)| {
            malformed(id, format!("element {position} is refused: {refusal}"))
        })?;
        elements.push(element);
    }
    if reader.remaining() != 0 {
        return Err(malformed(
            id,
            format!("{} bytes follow its {count} elements", reader.remaining()),
        ));
    }
    Ok((id, elements, end))
}

/// Little-endian reads from a slice whose length the caller has checked.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }

    fn skip(&mut self, n: usize) {
        self.at += n;
    }

    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let taken = self.bytes.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(taken)
    }

    fn array<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0; N];
        if let Some(taken) = self.take(N) {
            out.copy_from_slice(taken);
        }
        out
    }

    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.array())
    }

    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.array())
    }

    fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.array())
    }

    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.array())
    }

    fn u32_at(&self, at: usize) -> u32 {
        Reader {
            bytes: self.bytes,
            at,
        }
        .u32()
    }
}
