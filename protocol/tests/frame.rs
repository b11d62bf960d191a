//! Framing and the decoder's refusals: bad bodies are errors, never panics
//! or huge allocations.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use phigs_protocol::codec::{self, CodecError};
use phigs_protocol::frame::{self, FrameError, HEADER_LEN};
use phigs_protocol::handshake::Hello;
use phigs_protocol::{Batch, ClientMessage, Operation, Points3, Reply, ServerMessage};

fn three_operations() -> Batch {
    Batch {
        first_seq: 1,
        ops: vec![
            Operation::OpenStructure { id: 1 },
            Operation::Polyline3 {
                points: Points3(vec![[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]),
            },
            Operation::CloseStructure,
        ],
    }
}

fn batch() -> ClientMessage {
    ClientMessage::Batch(three_operations())
}

/// The start of a batch body: ClientMessage 0, `first_seq`, operation count.
fn batch_head(first_seq: u64, count: u64) -> Vec<u8> {
    let mut b = 0u32.to_le_bytes().to_vec();
    b.extend_from_slice(&first_seq.to_le_bytes());
    b.extend_from_slice(&count.to_le_bytes());
    b
}

#[test]
fn encode_frame_writes_the_body_length_little_endian() {
    let body = codec::encode(&batch()).unwrap();
    let mut out = Vec::new();
    frame::encode_frame(&batch(), &mut out).unwrap();
    assert_eq!(out.len(), HEADER_LEN + body.len());
    assert_eq!(out[..4], (body.len() as u32).to_le_bytes());
    assert_eq!(out[4..], body[..]);
    let len = frame::body_len(out[..4].try_into().unwrap(), 1 << 20).unwrap();
    assert_eq!(len, body.len());
}

#[test]
fn encode_frame_appends_after_existing_frames() {
    let mut out = Vec::new();
    frame::encode_frame(&batch(), &mut out).unwrap();
    let first = out.len();
    let reply = ServerMessage::Reply {
        seq: 9,
        reply: Reply::Synced,
    };
    frame::encode_frame(&reply, &mut out).unwrap();
    assert_eq!(out[first..first + 4], 16u32.to_le_bytes());
    let body: ServerMessage = codec::decode(&out[first + 4..]).unwrap();
    assert_eq!(body, reply);
    // The first frame is untouched and still decodes.
    let len = frame::body_len(out[..4].try_into().unwrap(), usize::MAX).unwrap();
    assert_eq!(
        codec::decode::<ClientMessage>(&out[4..4 + len]).unwrap(),
        batch()
    );
}

/// A value whose serialisation fails half-way.
struct FailsHalfWay;

impl serde::Serialize for FailsHalfWay {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{Error, SerializeTuple};
        let mut t = serializer.serialize_tuple(2)?;
        t.serialize_element(&0xdead_beef_u32)?;
        Err(S::Error::custom("refused"))
    }
}

#[test]
fn a_failed_encode_leaves_the_buffer_as_it_was() {
    let mut out = Vec::new();
    frame::encode_frame(&batch(), &mut out).unwrap();
    let before = out.clone();
    let err = frame::encode_frame(&FailsHalfWay, &mut out).unwrap_err();
    assert!(
        matches!(err, FrameError::Codec(CodecError::Encode(_))),
        "{err}"
    );
    assert_eq!(out, before, "no half frame left behind");
}

#[test]
fn body_len_refuses_over_max_lengths() {
    let max = 16 << 20;
    assert_eq!(
        frame::body_len((max as u32).to_le_bytes(), max).unwrap(),
        max
    );
    assert_eq!(frame::body_len([0, 0, 0, 0], max).unwrap(), 0);
    match frame::body_len((max as u32 + 1).to_le_bytes(), max) {
        Err(FrameError::TooLarge { len, max: m }) => {
            assert_eq!(len, max + 1);
            assert_eq!(m, max);
        }
        other => panic!("expected TooLarge, got {other:?}"),
    }
    let err = frame::body_len([0xff; 4], max).unwrap_err();
    assert!(
        matches!(err, FrameError::TooLarge { len, .. } if len == u32::MAX as usize),
        "{err}"
    );
    assert!(err.to_string().contains("exceeds the maximum"), "{err}");
}

#[test]
fn trailing_bytes_are_refused() {
    let mut body = codec::encode(&batch()).unwrap();
    body.extend_from_slice(&[0, 0, 0]);
    match codec::decode::<ClientMessage>(&body) {
        Err(CodecError::TrailingBytes(3)) => {}
        other => panic!("expected 3 trailing bytes, got {other:?}"),
    }
}

#[test]
fn every_truncation_is_an_error() {
    for message in [batch(), ClientMessage::AtomicBatch(three_operations())] {
        let body = codec::encode(&message).unwrap();
        for n in 0..body.len() {
            let r = codec::decode::<ClientMessage>(&body[..n]);
            assert!(
                r.is_err(),
                "decoded from the first {n} of {} bytes",
                body.len()
            );
        }
        assert_eq!(codec::decode::<ClientMessage>(&body).unwrap(), message);
    }
}

#[test]
fn unknown_variant_indices_are_refused() {
    // An operation index past the last variant.
    let mut body = batch_head(1, 1);
    body.extend_from_slice(&9999u32.to_le_bytes());
    let err = codec::decode::<ClientMessage>(&body).unwrap_err();
    assert!(matches!(err, CodecError::Decode(_)), "{err}");
    assert!(err.to_string().contains("9999"), "{err}");

    // The first index past the end, 205 ...
    let mut body = batch_head(1, 1);
    body.extend_from_slice(&205u32.to_le_bytes());
    assert!(codec::decode::<ClientMessage>(&body).is_err());
    // ... while the last, 204 (admin_snapshot, no fields), is fine.
    let mut body = batch_head(1, 1);
    body.extend_from_slice(&204u32.to_le_bytes());
    assert_eq!(
        codec::decode::<ClientMessage>(&body).unwrap(),
        ClientMessage::Batch(Batch {
            first_seq: 1,
            ops: vec![Operation::AdminSnapshot]
        })
    );
    // ... while 25 (fetch_image) with its fields is fine.
    let mut body = batch_head(1, 1);
    for w in [25u32, 1, 0] {
        body.extend_from_slice(&w.to_le_bytes());
    }
    assert_eq!(
        codec::decode::<ClientMessage>(&body).unwrap(),
        ClientMessage::Batch(Batch {
            first_seq: 1,
            ops: vec![Operation::FetchImage {
                workstation: 1,
                format: phigs_protocol::ImageFormat::Png
            }]
        })
    );

    // ClientMessage 1 is an atomic batch; 2 does not exist.
    let mut body = 1u32.to_le_bytes().to_vec();
    body.extend_from_slice(&batch_head(1, 0)[4..]);
    assert_eq!(
        codec::decode::<ClientMessage>(&body).unwrap(),
        ClientMessage::AtomicBatch(Batch {
            first_seq: 1,
            ops: vec![]
        })
    );
    let mut body = 2u32.to_le_bytes().to_vec();
    body.extend_from_slice(&batch_head(1, 0)[4..]);
    assert!(codec::decode::<ClientMessage>(&body).is_err());

    // A field enum out of range: set_interior_style with style 5.
    let mut body = batch_head(1, 1);
    for w in [13u32, 5] {
        body.extend_from_slice(&w.to_le_bytes());
    }
    assert!(codec::decode::<ClientMessage>(&body).is_err());
}

#[test]
fn bad_tags_and_text_are_refused() {
    // Option tag 2.
    let mut body = 1u32.to_le_bytes().to_vec();
    body.push(2);
    body.extend_from_slice(&0u64.to_le_bytes());
    assert!(codec::decode::<Hello>(&body).is_err());
    // Invalid UTF-8 in the client name.
    let mut body = 1u32.to_le_bytes().to_vec();
    body.push(0);
    body.extend_from_slice(&2u64.to_le_bytes());
    body.extend_from_slice(&[0xff, 0xfe]);
    assert!(codec::decode::<Hello>(&body).is_err());
}

#[test]
fn point_blob_must_be_whole_points() {
    for bad in [1u64, 11, 13, 23, 25] {
        let mut body = batch_head(1, 1);
        body.extend_from_slice(&4u32.to_le_bytes());
        body.extend_from_slice(&bad.to_le_bytes());
        body.resize(body.len() + bad as usize, 0);
        let err = codec::decode::<ClientMessage>(&body).unwrap_err();
        assert!(
            err.to_string()
                .contains("not a whole number of 12-byte points"),
            "{bad}: {err}"
        );
    }
    // 24 bytes are two points.
    let mut body = batch_head(1, 1);
    body.extend_from_slice(&4u32.to_le_bytes());
    body.extend_from_slice(&24u64.to_le_bytes());
    body.resize(body.len() + 24, 0);
    assert_eq!(
        codec::decode::<ClientMessage>(&body).unwrap(),
        ClientMessage::Batch(Batch {
            first_seq: 1,
            ops: vec![Operation::Polyline3 {
                points: Points3(vec![[0.0; 3]; 2])
            }]
        })
    );
}

/// Bodies of a few dozen bytes whose lengths claim up to a gigabyte.
fn lying_bodies() -> Vec<(&'static str, Vec<u8>)> {
    let mut out = Vec::new();
    for claim in [1u64 << 20, (1 << 30) - 64, 1 << 40, u64::MAX] {
        // A batch claiming `claim` operations.
        let mut b = batch_head(1, claim);
        b.extend_from_slice(&2u32.to_le_bytes());
        b.extend_from_slice(&1i32.to_le_bytes());
        out.push(("operation count", b));
        // A polyline whose point blob claims `claim` bytes (a multiple of 12
        // or not).
        let mut b = batch_head(1, 1);
        b.extend_from_slice(&4u32.to_le_bytes());
        b.extend_from_slice(&(claim / 12 * 12).to_le_bytes());
        b.extend_from_slice(&[0; 24]);
        out.push(("point blob", b));
        // A hello whose client name claims `claim` bytes.
        let mut b = 1u32.to_le_bytes().to_vec();
        b.push(0);
        b.extend_from_slice(&claim.to_le_bytes());
        b.extend_from_slice(b"phigs");
        out.push(("hello name", b));
        // An image reply whose data claims `claim` bytes.
        let mut b = 0u32.to_le_bytes().to_vec();
        b.extend_from_slice(&1u64.to_le_bytes());
        for w in [4u32, 1, 64, 64, 1] {
            b.extend_from_slice(&w.to_le_bytes());
        }
        b.extend_from_slice(&claim.to_le_bytes());
        b.extend_from_slice(&[7; 16]);
        out.push(("image data", b));
    }
    out
}

fn decode_lying_bodies() {
    for (what, body) in lying_bodies() {
        let refused = match what {
            "hello name" => codec::decode::<Hello>(&body).is_err(),
            "image data" => codec::decode::<ServerMessage>(&body).is_err(),
            _ => codec::decode::<ClientMessage>(&body).is_err(),
        };
        assert!(refused, "{what} of a {}-byte body was accepted", body.len());
    }
}

#[test]
fn huge_claimed_lengths_are_refused() {
    decode_lying_bodies();
}

/// The same bodies, decoded in a child process that may map at most
/// 256 MiB: a decoder that allocated what a length claims before noticing
/// the body is short would abort there.
#[cfg(target_os = "linux")]
#[test]
fn huge_claimed_lengths_are_refused_without_allocating_them() {
    const CHILD: &str = "PHIGS_PROTOCOL_LOW_MEMORY_CHILD";
    const NAME: &str = "huge_claimed_lengths_are_refused_without_allocating_them";
    if std::env::var_os(CHILD).is_some() {
        decode_lying_bodies();
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let output = std::process::Command::new("sh")
        .arg("-c")
        .arg(r#"ulimit -v 262144 && exec "$0" --exact "$1" --test-threads=1"#)
        .arg(exe)
        .arg(NAME)
        .env(CHILD, "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "child failed ({}):\n{stdout}\n{stderr}",
        output.status
    );
    assert!(
        stdout.contains("1 passed"),
        "the child did not run the test:\n{stdout}"
    );
}
