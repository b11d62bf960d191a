//! What the fuzz targets share: the byte form the `apply_operations` target
//! reads operations in, and the server it applies them to.
//!
//! An operation is `[variant u8][length u16 LE][length bytes]`: the bytes
//! are the operation's wire encoding with its 4-byte variant index replaced
//! by one byte, so that most inputs name a real variant and the fuzzer
//! spends its time on arguments.

use phigs_protocol::handshake::Limits;
use phigs_protocol::{codec, Operation, WorkstationType};

/// Limits small enough that one input runs in well under a millisecond
/// (a 4096-pixel workstation renders at once; a structure or hierarchy
/// cannot grow past a few hundred entries).
pub fn fuzz_limits() -> Limits {
    Limits {
        max_frame_bytes: 1 << 16,
        max_structures: 64,
        max_elements_per_structure: 256,
        max_points_per_primitive: 256,
        max_workstations: 4,
        max_workstation_pixels: 64 * 64,
        max_execute_depth: 16,
        max_nodes: 64,
        max_pending_bytes: 1 << 20,
        max_sessions: 4,
    }
}

/// The operations encoded in `data`, in order; an operation that does not
/// decode is skipped, and decoding stops where the data runs out.
pub fn operations(mut data: &[u8]) -> Vec<Operation> {
    let mut ops = Vec::new();
    while let [variant, len_lo, len_hi, rest @ ..] = data {
        let len = usize::from(u16::from_le_bytes([*len_lo, *len_hi])).min(rest.len());
        let (args, tail) = rest.split_at(len);
        let mut body = u32::from(*variant).to_le_bytes().to_vec();
        body.extend_from_slice(args);
        if let Ok(op) = codec::decode::<Operation>(&body) {
            if applicable(&op) {
                ops.push(op);
            }
        }
        data = tail;
    }
    ops
}

/// `op` in the form [`operations`] reads, if it fits (variant index below
/// 256, arguments under 64 KiB).
pub fn encode_operation(op: &Operation) -> Option<Vec<u8>> {
    let body = codec::encode(op).ok()?;
    let (index, args) = body.split_at(4);
    let variant = u8::try_from(u32::from_le_bytes(index.try_into().ok()?)).ok()?;
    let len = u16::try_from(args.len()).ok()?;
    let mut out = vec![variant];
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(args);
    Some(out)
}

/// Whether the target applies `op`: files and windows are left alone (an
/// archive file would be created in the working directory, a window on
/// whatever display is at hand).
fn applicable(op: &Operation) -> bool {
    !matches!(
        op,
        Operation::OpenArchiveFile { .. }
            | Operation::OpenWorkstation {
                kind: WorkstationType::Window { .. },
                ..
            }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoded_operations_read_back_and_windows_are_left_out() {
        let ops = vec![
            Operation::OpenStructure { id: 7 },
            Operation::Polyline3 {
                points: vec![[0.0, 1.0, 2.0], [3.0, 4.0, 5.0]].into(),
            },
            Operation::CloseStructure,
        ];
        let window = Operation::OpenWorkstation {
            id: 1,
            kind: WorkstationType::Window {
                width: 8,
                height: 8,
                title: "w".into(),
            },
        };
        let mut data = Vec::new();
        for op in ops.iter().chain([&window]) {
            data.extend(encode_operation(op).unwrap());
        }
        // A torn last operation is not read.
        data.extend([2, 4, 0, 1]);
        assert_eq!(operations(&data), ops);
    }
}
