//! Operations decoded from the input (see `phigs_fuzz::operations`) applied
//! by a fresh actor with the cpu renderer, as one session's batch, then the
//! session closed: nothing may panic.

#![no_main]

use libfuzzer_sys::fuzz_target;
use phigs_protocol::Batch;
use phigs_server::actor::{outbound, Actor, Command, RenderThread};
use phigs_server::render::{BackendChoice, Multisample};

fuzz_target!(|data: &[u8]| {
    let [flags, ops @ ..] = data else {
        return;
    };
    let ops = phigs_fuzz::operations(ops);
    if ops.is_empty() {
        return;
    }
    let limits = phigs_fuzz::fuzz_limits();
    let render =
        RenderThread::spawn(BackendChoice::Cpu, Multisample::Off).expect("the cpu renderer starts");
    let mut actor = Actor::new(limits, render, (BackendChoice::Cpu, Multisample::Off));
    let (sender, _receiver) = outbound(limits.max_pending_bytes);
    actor.handle(Command::Open {
        session: 1,
        outbound: sender,
        client_name: "fuzz".to_owned(),
    });
    actor.handle(Command::Batch {
        session: 1,
        batch: Batch { first_seq: 1, ops },
        atomic: flags & 1 == 1,
    });
    actor.handle(Command::Close { session: 1 });
});
