//! Every BIF file of the GPC Picture Level Benchmark data in
//! `tests/data/gpc/` loads without error: verb files (`.vrb`, `tests/*.vNN`)
//! with every geometry file they read, geometry files (`.bif`, `.geo`,
//! `tests/*.dNN`) on their own. Prints how many entities of each kind each
//! file type holds.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use phigs_client::bif::{self, Entity, GeometryFile, VerbItem};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gpc")
}

fn files_under(directory: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(directory) else {
        panic!("cannot list {}", directory.display());
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push(path);
        }
    }
}

/// How a file is read: as a verb file, a geometry file, or not at all
/// (documents, run scripts, README); the label names its type in the report.
fn role(path: &Path) -> Option<(bool, String)> {
    let extension = path.extension()?.to_str()?.to_ascii_lowercase();
    let in_tests = path.parent().and_then(Path::file_name) == Some("tests".as_ref());
    let numbered = |prefix: char| {
        extension.len() == 3
            && extension.starts_with(prefix)
            && extension[1..]
                .chars()
                .all(|character| character.is_ascii_digit())
    };
    match extension.as_str() {
        "vrb" => Some((true, ".vrb".to_owned())),
        "bif" => Some((false, ".bif".to_owned())),
        "geo" => Some((false, ".geo".to_owned())),
        _ if in_tests && numbered('v') => Some((true, ".vNN".to_owned())),
        _ if in_tests && numbered('d') => Some((false, ".dNN".to_owned())),
        _ => None,
    }
}

fn count_geometry(file: &GeometryFile, counts: &mut BTreeMap<&'static str, usize>) {
    for structure in &file.structures {
        *counts.entry("BEGIN_STRUCTURE").or_default() += 1;
        for statement in &structure.body {
            *counts.entry(statement.entity.keyword()).or_default() += 1;
        }
    }
}

#[test]
fn every_gpc_bif_file_loads() {
    let mut files = Vec::new();
    files_under(&data_dir(), &mut files);
    files.sort();
    // Per file type: files read and entity counts.
    let mut per_type: BTreeMap<String, (usize, BTreeMap<&'static str, usize>)> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut geometry_read_by_verb_files = 0;
    for path in &files {
        let Some((is_verb, label)) = role(path) else {
            continue;
        };
        let (file_count, counts) = per_type.entry(label).or_default();
        *file_count += 1;
        if is_verb {
            match bif::load_verb_file(path) {
                Ok(loaded) => {
                    geometry_read_by_verb_files += loaded.geometry.len();
                    for item in &loaded.verb.items {
                        match item {
                            VerbItem::Statement(statement) => {
                                *counts.entry(statement.entity.keyword()).or_default() += 1;
                            }
                            VerbItem::Test(test) => {
                                *counts.entry("BEGIN_TEST").or_default() += 1;
                                for statement in test.prefix.iter().chain(&test.body) {
                                    *counts.entry(statement.entity.keyword()).or_default() += 1;
                                }
                            }
                        }
                    }
                    // Every READ_GEOMETRY_FILE name was found and read.
                    for item in &loaded.verb.items {
                        if let VerbItem::Statement(statement) = item {
                            if let Entity::ReadGeometryFile(names) = &statement.entity {
                                for name in names {
                                    assert!(
                                        loaded.geometry_file(name).is_some(),
                                        "{}: {name} not loaded",
                                        path.display()
                                    );
                                }
                            }
                        }
                    }
                }
                Err(error) => failures.push(error.to_string()),
            }
        } else {
            match bif::load_geometry_file(path) {
                Ok(loaded) => count_geometry(&loaded.file, counts),
                Err(error) => failures.push(error.to_string()),
            }
        }
    }
    for (label, (file_count, counts)) in &per_type {
        let total: usize = counts.values().sum();
        println!("{label}: {file_count} files, {total} entities");
        for (keyword, count) in counts {
            println!("    {keyword:<32} {count}");
        }
    }
    println!("geometry files read through READ_GEOMETRY_FILE: {geometry_read_by_verb_files}");
    assert!(
        failures.is_empty(),
        "{} files failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    // The shared data: 9 .vrb, 37 .bif, 14 .geo and the numbered test files.
    let files_of = |label: &str| per_type.get(label).map_or(0, |(count, _)| *count);
    assert_eq!(files_of(".vrb"), 9);
    assert_eq!(files_of(".bif"), 37);
    assert_eq!(files_of(".geo"), 14);
    assert!(
        files_of(".vNN") > 100,
        "{} verb files in tests/",
        files_of(".vNN")
    );
    assert!(
        files_of(".dNN") > 30,
        "{} geometry files in tests/",
        files_of(".dNN")
    );
}

#[test]
fn the_molecule_benchmark_reads_its_geometry_and_runs_tests() {
    let path = data_dir().join("benchmarks/mm/mm_crambin.vrb");
    let loaded = match bif::load_verb_file(&path) {
        Ok(loaded) => loaded,
        Err(error) => panic!("{error}"),
    };
    let tests: Vec<_> = loaded
        .verb
        .items
        .iter()
        .filter_map(|item| match item {
            VerbItem::Test(test) => Some(test),
            VerbItem::Statement(_) => None,
        })
        .collect();
    assert!(tests.len() >= 3, "{} test loops", tests.len());
    let names: Vec<_> = loaded
        .geometry
        .iter()
        .filter_map(|geometry| geometry.path.file_name()?.to_str())
        .collect();
    for expected in [
        "mm_menu.bif",
        "mm_vector.bif",
        "mm_bstick.bif",
        "mm_solid.bif",
    ] {
        assert!(names.contains(&expected), "{expected} not among {names:?}");
    }
    let spheres = loaded
        .geometry
        .iter()
        .flat_map(|geometry| &geometry.file.structures)
        .flat_map(|structure| &structure.body)
        .filter(|statement| matches!(statement.entity, Entity::GenSphere3(_)))
        .count();
    assert!(spheres > 100, "{spheres} GEN_SPHERE3 in the molecule");
}
