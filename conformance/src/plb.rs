//! Grid cases: `cases/<name>/plb.json`, the variants of one GPC Picture
//! Level Benchmark visual test grid (`client/tests/data/gpc/tests/`), each
//! run through the BIF executor ([`phigs_client::bif::plb::run_verb_file`])
//! and checked with probes worked out by hand from the grid's `.DOC`.
//!
//! ```json
//! {
//!   "description": "the grid per its .DOC, the pixel arithmetic",
//!   "variants": [{"verb": "backface.v01", "title": "POLY true parallel", "probes": "all"}],
//!   "probe_sets": {"all": [{"x": 110, "y": 20, "rgb": [0, 0, 255], "tolerance": 2, "why": "..."}]}
//! }
//! ```
//!
//! Each variant is one check per backend, named `<case>/<verb>`: a fresh
//! embedded server, the verb file run on offscreen workstation
//! [`PLB_WORKSTATION`] at the size its CONFIGURATION gives (900x720 by
//! default), then that workstation's picture (the last frame of the last
//! test) fetched as RGBA8 and probed with the variant's probe set.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use anyhow::{bail, ensure, Context as _};
use serde::Deserialize;

use crate::case::Probe;

/// The workstation the executor opens and the runner fetches.
pub(crate) const PLB_WORKSTATION: i32 = 1;

/// The contents of `plb.json`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFile {
    /// The grid as its `.DOC` describes it, with the pixel arithmetic.
    description: String,
    /// The verb files run, each checked with one probe set.
    variants: Vec<VariantSpec>,
    /// Probe sets by name.
    probe_sets: BTreeMap<String, Vec<Probe>>,
}

/// One entry of `variants`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VariantSpec {
    /// The verb file, relative to the GPC `tests/` directory.
    verb: String,
    /// What the variant draws (primitive, colour mode, projection).
    title: String,
    /// The name of the probe set that checks it.
    probes: String,
}

/// One variant of a grid, ready to run.
pub(crate) struct Variant {
    /// The verb file.
    pub verb: PathBuf,
    /// What the variant draws.
    pub title: String,
    /// The name of its probe set.
    pub probe_set: String,
    /// Its probes.
    pub probes: Vec<Probe>,
    /// The grid's description, shared by its variants.
    pub grid_description: Arc<str>,
    /// Whether this is the first variant of its grid that this run checks
    /// (the report shows the grid's description there only).
    pub first_of_grid: bool,
}

impl Variant {
    /// What the report says about the variant.
    pub fn description(&self) -> String {
        let head = format!(
            "{} ({}, probe set \"{}\")",
            self.title,
            self.verb.file_name().map_or_else(
                || self.verb.display().to_string(),
                |name| name.to_string_lossy().into_owned()
            ),
            self.probe_set
        );
        if self.first_of_grid {
            format!("{head}. {}", self.grid_description)
        } else {
            format!("{head}; the grid as described at its first variant.")
        }
    }
}

/// The checks named by `plb.json` in `dir` (a case directory called
/// `case_name`) whose names `<case_name>/<verb>` contain `filter`, in the
/// file's order. `Err` when `plb.json` itself does not load or is
/// inconsistent: the whole grid then fails as one case.
pub(crate) fn load(
    dir: &Path,
    case_name: &str,
    tests_dir: &Path,
    filter: Option<&str>,
) -> anyhow::Result<Vec<(String, Variant)>> {
    let path = dir.join("plb.json");
    let text =
        fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let grid: GridFile = serde_json::from_str(&text)
        .with_context(|| format!("{} is not a valid grid file", path.display()))?;
    ensure!(
        !grid.variants.is_empty(),
        "{} has no variants: it checks nothing",
        path.display()
    );
    let mut used = BTreeSet::new();
    let mut verbs = BTreeSet::new();
    let mut specs = Vec::new();
    for spec in &grid.variants {
        ensure!(
            verbs.insert(spec.verb.as_str()),
            "{}: verb file {:?} is listed twice",
            path.display(),
            spec.verb
        );
        let Some(probes) = grid.probe_sets.get(&spec.probes) else {
            bail!(
                "{}: variant {:?} names probe set {:?}, which probe_sets does not have",
                path.display(),
                spec.verb,
                spec.probes
            );
        };
        ensure!(
            !probes.is_empty(),
            "{}: probe set {:?} is empty: it checks nothing",
            path.display(),
            spec.probes
        );
        used.insert(spec.probes.as_str());
        let verb = verb_path(tests_dir, &spec.verb)
            .with_context(|| format!("{}: variant {:?}", path.display(), spec.verb))?;
        specs.push((spec, verb, probes));
    }
    if let Some(unused) = grid
        .probe_sets
        .keys()
        .find(|name| !used.contains(name.as_str()))
    {
        bail!(
            "{}: probe set {unused:?} is used by no variant",
            path.display()
        );
    }
    let grid_description: Arc<str> = Arc::from(grid.description.as_str());
    let mut variants = Vec::new();
    for (spec, verb, probes) in specs {
        let name = format!("{case_name}/{}", spec.verb);
        if filter.is_some_and(|f| !name.contains(f)) {
            continue;
        }
        variants.push((
            name,
            Variant {
                verb,
                title: spec.title.clone(),
                probe_set: spec.probes.clone(),
                probes: probes.clone(),
                grid_description: Arc::clone(&grid_description),
                first_of_grid: variants.is_empty(),
            },
        ));
    }
    Ok(variants)
}

/// `verb` under `tests_dir`: a relative path without `..` naming a file.
fn verb_path(tests_dir: &Path, verb: &str) -> anyhow::Result<PathBuf> {
    let relative = Path::new(verb);
    ensure!(
        relative
            .components()
            .all(|c| matches!(c, Component::Normal(_))),
        "the verb file must be a plain path relative to {}",
        tests_dir.display()
    );
    let path = tests_dir.join(relative);
    ensure!(path.is_file(), "there is no verb file {}", path.display());
    Ok(path)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// A fresh directory under the system's temporary directory holding a
    /// case `grid` with `plb_json` and a tests directory with `a.v01` and
    /// `a.v02`; returns (case directory, tests directory).
    fn grid(name: &str, plb_json: &str) -> (PathBuf, PathBuf) {
        let root = std::env::temp_dir()
            .join(format!("phigs-conformance-plb-{}", std::process::id()))
            .join(name);
        let _ = fs::remove_dir_all(&root);
        let case = root.join("grid");
        let tests = root.join("tests");
        fs::create_dir_all(&case).unwrap();
        fs::create_dir_all(&tests).unwrap();
        fs::write(case.join("plb.json"), plb_json).unwrap();
        fs::write(tests.join("a.v01"), "").unwrap();
        fs::write(tests.join("a.v02"), "").unwrap();
        (case, tests)
    }

    const PROBE: &str = r#"{"x": 1, "y": 2, "rgb": [3, 4, 5], "tolerance": 2, "why": "w"}"#;

    fn plb_json(variants: &str, sets: &str) -> String {
        format!(r#"{{"description": "d", "variants": [{variants}], "probe_sets": {{{sets}}}}}"#)
    }

    #[test]
    fn each_variant_is_a_check_named_after_its_verb_file() {
        let text = plb_json(
            r#"{"verb": "a.v01", "title": "one", "probes": "p"},
               {"verb": "a.v02", "title": "two", "probes": "p"}"#,
            &format!(r#""p": [{PROBE}]"#),
        );
        let (case, tests) = grid("ok", &text);
        let variants = load(&case, "grid", &tests, None).unwrap();
        let names: Vec<&str> = variants.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["grid/a.v01", "grid/a.v02"]);
        assert_eq!(variants[1].1.verb, tests.join("a.v02"));
        assert_eq!(variants[1].1.probes[0].rgb, [3, 4, 5]);
        assert!(variants[0].1.first_of_grid && !variants[1].1.first_of_grid);
        assert!(variants[0]
            .1
            .description()
            .contains("one (a.v01, probe set \"p\"). d"));

        let filtered = load(&case, "grid", &tests, Some("v02")).unwrap();
        assert_eq!(filtered.len(), 1);
        assert!(filtered[0].1.first_of_grid);
    }

    #[test]
    fn inconsistent_grid_files_are_refused() {
        let set = format!(r#""p": [{PROBE}]"#);
        let one = r#"{"verb": "a.v01", "title": "t", "probes": "p"}"#;
        for (name, text, complaint) in [
            ("no_variants", plb_json("", &set), "no variants"),
            (
                "unknown_set",
                plb_json(r#"{"verb": "a.v01", "title": "t", "probes": "q"}"#, &set),
                "probe set \"q\"",
            ),
            (
                "empty_set",
                plb_json(one, r#""p": []"#),
                "probe set \"p\" is empty",
            ),
            (
                "unused_set",
                plb_json(one, &format!(r#"{set}, "q": [{PROBE}]"#)),
                "\"q\" is used by no variant",
            ),
            (
                "twice",
                plb_json(&format!("{one}, {one}"), &set),
                "listed twice",
            ),
            (
                "missing_verb",
                plb_json(r#"{"verb": "a.v03", "title": "t", "probes": "p"}"#, &set),
                "no verb file",
            ),
            (
                "escaping_verb",
                plb_json(
                    r#"{"verb": "../grid/plb.json", "title": "t", "probes": "p"}"#,
                    &set,
                ),
                "plain path",
            ),
            (
                "unknown_field",
                plb_json(
                    r#"{"verb": "a.v01", "title": "t", "probes": "p", "size": 3}"#,
                    &set,
                ),
                "not a valid grid file",
            ),
        ] {
            let (case, tests) = grid(name, &text);
            let error = format!("{:#}", load(&case, "grid", &tests, None).err().unwrap());
            assert!(error.contains(complaint), "{name}: {error}");
        }
    }
}
