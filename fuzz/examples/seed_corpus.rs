//! Writes seed inputs for both fuzz targets from the conformance cases:
//! `seed_corpus CASES_DIR OUT_DIR` fills `OUT_DIR/frame_decoder` (each case
//! as one batch frame) and `OUT_DIR/apply_operations` (each case in the
//! form `phigs_fuzz::operations` reads, after a zero flags byte).

use std::path::Path;

use phigs_protocol::{frame, Batch, ClientMessage, Operation};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, cases, out] = args.as_slice() else {
        return Err("usage: seed_corpus CASES_DIR OUT_DIR".into());
    };
    let out = Path::new(out);
    std::fs::create_dir_all(out.join("frame_decoder"))?;
    std::fs::create_dir_all(out.join("apply_operations"))?;
    let mut written = 0;
    for entry in std::fs::read_dir(cases)? {
        let dir = entry?.path();
        let Ok(text) = std::fs::read_to_string(dir.join("case.json")) else {
            continue;
        };
        let values: Vec<serde_json::Value> = serde_json::from_str(&text)?;
        // Entries that are not operations (`fetch_image` probes) are left out.
        let ops: Vec<Operation> = values
            .into_iter()
            .filter_map(|value| serde_json::from_value(value).ok())
            .collect();
        let name = dir
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or("odd case name")?
            .to_owned();
        let mut framed = Vec::new();
        frame::encode_frame(
            &ClientMessage::Batch(Batch {
                first_seq: 1,
                ops: ops.clone(),
            }),
            &mut framed,
        )?;
        std::fs::write(out.join("frame_decoder").join(&name), framed)?;
        let mut encoded = vec![0u8];
        ops.iter()
            .filter_map(phigs_fuzz::encode_operation)
            .for_each(|op| encoded.extend(op));
        std::fs::write(out.join("apply_operations").join(&name), encoded)?;
        written += 1;
    }
    println!("{written} cases written");
    Ok(())
}
