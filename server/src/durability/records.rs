//! The record format shared by the journal and the snapshot:
//! `[len u32 LE][crc32 u32 LE][payload]`, the payload being the protocol's
//! bincode encoding of `(session u64, Operation)` and the CRC-32 that of
//! the payload.

use phigs_protocol::codec::{self, CodecError};
use phigs_protocol::Operation;

use crate::crc32::crc32;

/// Bytes before a record's payload: its length and its checksum.
pub const RECORD_HEADER: usize = 8;

/// Appends the record of `op` applied by `session` to `out`; on an
/// encoding error `out` is left as it was.
pub fn encode_record(session: u64, op: &Operation, out: &mut Vec<u8>) -> Result<(), CodecError> {
    let start = out.len();
    out.extend_from_slice(&[0; RECORD_HEADER]);
    if let Err(error) = codec::encode_into(&(session, op), out) {
        out.truncate(start);
        return Err(error);
    }
    let payload = &out[start + RECORD_HEADER..];
    let Ok(len) = u32::try_from(payload.len()) else {
        out.truncate(start);
        return Err(CodecError::TrailingBytes(0));
    };
    let crc = crc32(payload);
    out[start..start + 4].copy_from_slice(&len.to_le_bytes());
    out[start + 4..start + RECORD_HEADER].copy_from_slice(&crc.to_le_bytes());
    Ok(())
}

/// What reading the next record found.
#[derive(Debug)]
pub enum Next {
    /// A whole record whose checksum matches.
    Record {
        /// The session that applied the operation.
        session: u64,
        /// The operation.
        op: Operation,
    },
    /// The end of the records.
    End,
    /// A record that is cut short or does not check: the records end at
    /// `offset`.
    Bad {
        /// Where the bad record starts.
        offset: usize,
        /// What is wrong with it.
        reason: String,
    },
}

/// Reads records one after the other from a byte buffer.
pub struct RecordReader<'a> {
    bytes: &'a [u8],
    offset: usize,
}

impl<'a> RecordReader<'a> {
    /// Reads the records of `bytes`, from its start.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, offset: 0 }
    }

    /// Where the next record starts.
    pub fn offset(&self) -> usize {
        self.offset
    }

    /// The next record.
    pub fn next_record(&mut self) -> Next {
        let rest = &self.bytes[self.offset..];
        if rest.is_empty() {
            return Next::End;
        }
        let bad = |reason: String| Next::Bad {
            offset: self.offset,
            reason,
        };
        let Some((header, body)) = rest.split_at_checked(RECORD_HEADER) else {
            return bad(format!(
                "a record header cut short after {} bytes",
                rest.len()
            ));
        };
        let len = u32::from_le_bytes([header[0], header[1], header[2], header[3]]) as usize;
        let crc = u32::from_le_bytes([header[4], header[5], header[6], header[7]]);
        let Some(payload) = body.get(..len) else {
            return bad(format!(
                "a record of {len} bytes cut short after {} bytes",
                body.len()
            ));
        };
        if crc32(payload) != crc {
            return bad(format!(
                "a record of {len} bytes whose checksum does not match"
            ));
        }
        match codec::decode::<(u64, Operation)>(payload) {
            Ok((session, op)) => {
                self.offset += RECORD_HEADER + len;
                Next::Record { session, op }
            }
            Err(error) => bad(format!("a record that does not decode: {error}")),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn two_records() -> Vec<u8> {
        let mut bytes = Vec::new();
        encode_record(3, &Operation::OpenStructure { id: 7 }, &mut bytes).unwrap();
        encode_record(3, &Operation::CloseStructure, &mut bytes).unwrap();
        bytes
    }

    #[test]
    fn records_read_back_in_order() {
        let bytes = two_records();
        let mut reader = RecordReader::new(&bytes);
        assert!(matches!(
            reader.next_record(),
            Next::Record {
                session: 3,
                op: Operation::OpenStructure { id: 7 }
            }
        ));
        assert!(matches!(
            reader.next_record(),
            Next::Record {
                session: 3,
                op: Operation::CloseStructure
            }
        ));
        assert!(matches!(reader.next_record(), Next::End));
        assert_eq!(reader.offset(), bytes.len());
    }

    #[test]
    fn header_is_length_then_checksum_of_the_payload() {
        let bytes = two_records();
        let len = u32::from_le_bytes(bytes[0..4].try_into().unwrap()) as usize;
        let crc = u32::from_le_bytes(bytes[4..8].try_into().unwrap());
        let payload = &bytes[8..8 + len];
        assert_eq!(crc, crc32(payload));
        // The session, u64 LE, comes first in the payload.
        assert_eq!(&payload[..8], &3u64.to_le_bytes());
    }

    #[test]
    fn a_cut_record_ends_the_records_where_it_starts() {
        let bytes = two_records();
        let first_len =
            RECORD_HEADER + u32::from_le_bytes(bytes[0..4].try_into().unwrap()) as usize;
        for cut in first_len + 1..bytes.len() {
            let mut reader = RecordReader::new(&bytes[..cut]);
            assert!(matches!(reader.next_record(), Next::Record { .. }));
            assert!(
                matches!(reader.next_record(), Next::Bad { offset, .. } if offset == first_len),
                "cut at {cut}"
            );
        }
    }

    #[test]
    fn a_flipped_byte_is_caught() {
        let mut bytes = two_records();
        let last = bytes.len() - 1;
        bytes[last] ^= 0x40;
        let mut reader = RecordReader::new(&bytes);
        assert!(matches!(reader.next_record(), Next::Record { .. }));
        assert!(matches!(reader.next_record(), Next::Bad { .. }));
    }
}
