//! The bytes a session reads after its handshake: split into frames by
//! their headers and each body decoded as a `ClientMessage`, as
//! `net/session.rs` does, and the hello frame a handshake reads. Nothing
//! may panic, and a body that decodes re-encodes to bytes that decode to
//! the same encoding.

#![no_main]

use libfuzzer_sys::fuzz_target;
use phigs_protocol::handshake::Hello;
use phigs_protocol::{codec, frame, ClientMessage};

fuzz_target!(|data: &[u8]| {
    let max = phigs_fuzz::fuzz_limits().max_frame_bytes as usize;
    let mut rest = data;
    while let [a, b, c, d, tail @ ..] = rest {
        let Ok(len) = frame::body_len([*a, *b, *c, *d], max) else {
            return;
        };
        let Some(body) = tail.get(..len) else {
            return;
        };
        if let Ok(message) = codec::decode::<ClientMessage>(body) {
            let encoded = codec::encode(&message).expect("a decoded message encodes");
            let again: ClientMessage = codec::decode(&encoded).expect("its encoding decodes");
            assert_eq!(
                codec::encode(&again).expect("a decoded message encodes"),
                encoded,
                "decoding and encoding are not inverse"
            );
        }
        let _ = codec::decode::<Hello>(body);
        rest = &tail[len..];
    }
});
