//! `phigs plb` on the GPC data: the report a run writes, and the crambin
//! molecule benchmark's solid model, whose first frame must show each atom
//! where its sphere projects, on both renderers.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod support;

use std::path::{Path, PathBuf};

use support::{phigs, TestServer};

fn gpc(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/gpc")
        .join(path)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("phigs-cli-plb-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A decoded PNG: width, height and RGBA8 pixels.
fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    pixels.truncate(info.buffer_size());
    (info.width, info.height, pixels)
}

#[test]
fn plb_writes_the_table_the_json_and_markdown_report_and_the_last_frames() {
    let server = TestServer::unix("plb-box");
    let report = scratch("box");
    let report_arg = report.to_str().unwrap();
    let verb = gpc("objects/box.vrb");
    let output = server.phigs(&[
        "plb",
        verb.to_str().unwrap(),
        "--report",
        report_arg,
        "--size",
        "300x240",
        "--frames-limit",
        "3",
    ]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    // box.vrb has seven test loops of 360, 360, 360, 360, 16, 16 and 360 frames.
    assert!(stdout.starts_with("| test | source | frames |"), "{stdout}");
    assert_eq!(stdout.lines().count(), 2 + 7, "{stdout}");

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("report.json")).unwrap())
            .unwrap();
    assert_eq!(json["width"], 300);
    assert_eq!(json["height"], 240);
    let tests = json["tests"].as_array().unwrap();
    let asked: Vec<u64> = tests
        .iter()
        .map(|t| t["frames_asked"].as_u64().unwrap())
        .collect();
    assert_eq!(asked, [360, 360, 360, 360, 16, 16, 360]);
    for (i, test) in tests.iter().enumerate() {
        assert_eq!(test["number"], i + 1);
        assert_eq!(test["frames"], 3);
        let elapsed = test["elapsed_s"].as_f64().unwrap();
        let fps = test["frames_per_second"].as_f64().unwrap();
        assert!(
            elapsed > 0.0 && (fps * elapsed - 3.0).abs() < 1e-6,
            "{test}"
        );
        let (width, height, pixels) = read_png(&report.join(format!("test-{:02}.png", i + 1)));
        assert_eq!((width, height), (300, 240));
        assert!(
            pixels.chunks(4).any(|p| p[..3] != pixels[..3]),
            "test {} drew something",
            i + 1
        );
    }
    let markdown = std::fs::read_to_string(report.join("report.md")).unwrap();
    assert!(markdown.contains("test-07.png"), "{markdown}");
    let _ = std::fs::remove_dir_all(&report);
}

/// An atom of `mm_solid.bif`: its sphere's centre and radius, and which of
/// red, green and blue its interior colour has most of.
#[derive(Debug, Clone, Copy)]
struct Atom {
    centre: [f64; 3],
    radius: f64,
    dominant: usize,
}

/// The atoms, read from the file's `INTERIOR_COLOR r g b ;` and
/// `gen_sphere3 32 16 center { x y z } radius { r } ;` lines (the file
/// writes every sphere and colour on a line of its own).
fn atoms() -> Vec<Atom> {
    let text = std::fs::read_to_string(gpc("benchmarks/mm/mm_solid.bif")).unwrap();
    let mut dominant = None;
    let mut atoms = Vec::new();
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let number = |i: usize| words[i].parse::<f64>().unwrap();
        match words.first() {
            Some(&"INTERIOR_COLOR") => {
                let rgb = [number(1), number(2), number(3)];
                dominant = (0..3).max_by(|&a, &b| rgb[a].total_cmp(&rgb[b]));
            }
            Some(&"gen_sphere3") => {
                // gen_sphere3 32 16 center { x y z } radius { r } ;
                assert_eq!((words[3], words[4], words[8]), ("center", "{", "}"));
                atoms.push(Atom {
                    centre: [number(5), number(6), number(7)],
                    radius: number(11),
                    dominant: dominant.unwrap(),
                });
            }
            _ => {}
        }
    }
    atoms
}

/// Frame 1 of the solid model's test (mm_crambin.vrb's sixth): T[0] is
/// `identity3 0; concat_matrix3 4 0 postconcat` = the translation by
/// (-25.74, -21.52, -8.78) that centres the model, applied by structure 1's
/// `apply_to_global3 0` before the first rotation is concatenated.
/// `default_view_specification 1 7.5 parallel` on 900 x 720 (aspect 1.25)
/// shows x in [-9.375, 9.375] and y in [-7.5, 7.5]: 48 pixels a unit,
/// pixel x = 450 + 48 X, y from the top = 360 - 48 Y; the eye is on +z.
fn project(atom: &Atom) -> ([f64; 2], f64, f64) {
    let [x, y, z] = atom.centre;
    let (x, y, z) = (x - 25.74, y - 21.52, z - 8.78);
    ([450.0 + 48.0 * x, 360.0 - 48.0 * y], z, 48.0 * atom.radius)
}

fn check_crambin_solid(backend: &str) {
    let report = scratch(&format!("crambin-{backend}"));
    let verb = gpc("benchmarks/mm/mm_crambin.vrb");
    let output = phigs(&[
        "--backend",
        backend,
        "plb",
        verb.to_str().unwrap(),
        "--frames-limit",
        "1",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (width, height, pixels) = read_png(&report.join("test-06.png"));
    assert_eq!((width, height), (900, 720));
    let rgb = |x: f64, y: f64| {
        let at = ((y as usize) * 900 + x as usize) * 4;
        [pixels[at], pixels[at + 1], pixels[at + 2]]
    };

    let atoms = atoms();
    assert_eq!(atoms.len(), 246, "crambin has 246 atoms");
    let projected: Vec<_> = atoms.iter().map(project).collect();
    // Depth of sphere `i`'s surface seen at pixel `p`, if it covers it.
    let surface = |i: usize, p: [f64; 2]| {
        let ([cx, cy], z, r) = projected[i];
        let d2 = (p[0] - cx).powi(2) + (p[1] - cy).powi(2);
        (d2 < r * r).then(|| z + (r * r - d2).sqrt() / 48.0)
    };

    let mut atoms_probed = 0;
    for (i, atom) in atoms.iter().enumerate() {
        let ([cx, cy], _, r) = projected[i];
        let inside = cx - r > 0.0 && cx + r < 900.0 && cy - r > 0.0 && cy + r < 720.0;
        if !inside {
            continue;
        }
        // The atom must be the nearest surface at its centre pixel, by a
        // margin of a fifth of a unit over every other sphere (the
        // 32 x 16 tessellation is within 0.03 units of the sphere there).
        let own = surface(i, [cx, cy]).unwrap();
        let nearest_other = (0..atoms.len())
            .filter(|&j| j != i)
            .filter_map(|j| surface(j, [cx, cy]))
            .fold(f64::NEG_INFINITY, f64::max);
        if own < nearest_other + 0.2 {
            continue;
        }
        let pixel = rgb(cx, cy);
        let strongest = (0..3).max_by_key(|&c| pixel[c]).unwrap();
        assert_eq!(
            strongest, atom.dominant,
            "{backend}: atom {i} at pixel ({cx:.0}, {cy:.0}) is {pixel:?}, its colour has channel {} strongest",
            atom.dominant
        );
        atoms_probed += 1;
    }
    assert!(
        atoms_probed >= 20,
        "only {atoms_probed} atoms could be probed"
    );

    // Background (0.0, 0.2, 0.35) wherever no sphere comes within 4 pixels.
    let mut background_probed = 0;
    for y in (10..720).step_by(40) {
        for x in (10..900).step_by(40) {
            let (x, y) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let clear = projected
                .iter()
                .all(|&([cx, cy], _, r)| (x - cx).hypot(y - cy) > r + 4.0);
            if clear {
                assert_eq!(
                    rgb(x, y),
                    [0, 51, 89],
                    "{backend}: background at ({x}, {y})"
                );
                background_probed += 1;
            }
        }
    }
    assert!(
        background_probed >= 20,
        "only {background_probed} background probes"
    );
    let _ = std::fs::remove_dir_all(&report);
}

#[test]
fn crambin_solid_model_shows_each_atom_where_it_projects_on_the_cpu_renderer() {
    check_crambin_solid("cpu");
}

#[test]
fn crambin_solid_model_shows_each_atom_where_it_projects_on_wgpu() {
    let required = std::env::var("PHIGS_REQUIRE_GPU").is_ok_and(|v| v == "1");
    if !required && !phigs_server::render::wgpu_available() {
        eprintln!("wgpu: skipped (no adapter)");
        return;
    }
    check_crambin_solid("wgpu");
}
