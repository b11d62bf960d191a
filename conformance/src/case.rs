//! Conformance cases on disk: `cases/<name>/case.json`, `probes.json`, and
//! optionally `expected.json`, `reference.png` and `trace.txt`; or
//! `cases/<name>/plb.json`, a GPC grid whose variants are checks of their
//! own (see [`crate::plb`]). A directory may hold both kinds.

use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

use anyhow::{bail, ensure, Context as _};
use phigs_client::script;
use phigs_protocol::{ImageFormat, Operation};
use serde::Deserialize;

use crate::expected::Expected;
use crate::picture::Picture;
use crate::plb::{self, Variant};

/// One check's worth of a case directory, loaded as far as it could be.
pub(crate) struct Case {
    /// The directory's name, or `<directory>/<verb file>` for a variant of
    /// a grid.
    pub name: String,
    /// What is checked, or why it could not be read: a case that does not
    /// load fails on every backend.
    pub contents: anyhow::Result<Kind>,
}

/// What one case checks.
pub(crate) enum Kind {
    /// A script with its expectations (`case.json`, `probes.json`, ...).
    Script(Contents),
    /// One verb file of a GPC grid (`plb.json`).
    Plb(Variant),
}

impl Kind {
    /// What the case checks, for the report.
    pub fn description(&self) -> String {
        match self {
            Self::Script(contents) => contents.expectations.description.clone(),
            Self::Plb(variant) => variant.description(),
        }
    }

    /// The reviewed picture, if the case has one.
    pub fn reference(&self) -> Option<&Picture> {
        match self {
            Self::Script(contents) => contents.reference.as_ref(),
            Self::Plb(_) => None,
        }
    }

    /// The painted `expected.json`, if the case has one.
    pub fn expected(&self) -> Option<&Expected> {
        match self {
            Self::Script(contents) => contents.expected.as_ref(),
            Self::Plb(_) => None,
        }
    }
}

/// A case that loaded.
pub(crate) struct Contents {
    /// The operations of `case.json`.
    pub script: Vec<Operation>,
    /// `probes.json`.
    pub expectations: Expectations,
    /// `expected.json` painted, if the case has one.
    pub expected: Option<Expected>,
    /// `reference.png`, if the case has one.
    pub reference: Option<Picture>,
    /// `trace.txt`, if the case has one, with line endings normalised to
    /// `\n`.
    pub trace: Option<String>,
}

/// The contents of `probes.json`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Expectations {
    /// What the case checks, with the arithmetic behind its probes.
    pub description: String,
    /// The workstation whose picture is checked.
    pub workstation: i32,
    /// Pixels whose colour is known.
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// The operations that must fail, with their error numbers. Every other
    /// operation must succeed.
    #[serde(default)]
    pub expected_errors: Vec<ExpectedError>,
    /// Probes of pictures that the script itself fetches part way through.
    #[serde(default)]
    pub fetches: Vec<Fetch>,
}

/// Probes of the picture fetched by one `fetch_image` operation of the
/// script (format `rgba8`), as it was at that point of the script.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Fetch {
    /// The position of the `fetch_image` operation in the script, from 0.
    pub index: usize,
    /// Pixels whose colour is known at that point.
    pub probes: Vec<Probe>,
}

/// One pixel whose colour the case predicts.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Probe {
    /// Column, from the left.
    pub x: u32,
    /// Row, from the top.
    pub y: u32,
    /// The expected red, green and blue.
    pub rgb: [u8; 3],
    /// The largest difference allowed in any channel.
    #[serde(default)]
    pub tolerance: u8,
    /// Why the pixel has this colour, worked out by hand.
    pub why: String,
}

/// An operation that must fail.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ExpectedError {
    /// The operation's position in the script, from 0.
    pub index: usize,
    /// The error number it must fail with.
    pub code: i32,
}

/// The cases under `dir` whose names contain `filter`, sorted by name.
/// A directory with a `plb.json` gives one case per variant, named
/// `<directory>/<verb file>` (verb files under `tests_dir`), or one failing
/// case `<directory>/plb.json` when that file does not load, and a script
/// case too when it also holds a `case.json`. Plain files beside the case
/// directories are ignored.
pub(crate) fn load_all(
    dir: &Path,
    tests_dir: &Path,
    filter: Option<&str>,
) -> anyhow::Result<Vec<Case>> {
    let entries =
        fs::read_dir(dir).with_context(|| format!("cannot list the cases in {}", dir.display()))?;
    let mut cases = Vec::new();
    for entry in entries {
        let entry = entry.with_context(|| format!("cannot list the cases in {}", dir.display()))?;
        let path = entry.path();
        if !path.is_dir() {
            continue;
        }
        let name = entry.file_name().to_string_lossy().into_owned();
        let matches = filter.is_none_or(|f| name.contains(f));
        let is_grid = path.join("plb.json").exists();
        if is_grid {
            match plb::load(&path, &name, tests_dir, filter) {
                Ok(variants) => cases.extend(variants.into_iter().map(|(name, variant)| Case {
                    name,
                    contents: Ok(Kind::Plb(variant)),
                })),
                Err(error) if matches => cases.push(Case {
                    name: format!("{name}/plb.json"),
                    contents: Err(error),
                }),
                Err(_) => {}
            }
        }
        if matches && (!is_grid || path.join("case.json").exists()) {
            let contents = load(&path).map(Kind::Script);
            cases.push(Case { name, contents });
        }
    }
    cases.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(cases)
}

fn load(dir: &Path) -> anyhow::Result<Contents> {
    let script_path = dir.join("case.json");
    let text = fs::read_to_string(&script_path)
        .with_context(|| format!("cannot read {}", script_path.display()))?;
    let script = script::parse(&text).with_context(|| format!("in {}", script_path.display()))?;

    let probes_path = dir.join("probes.json");
    let text = fs::read_to_string(&probes_path)
        .with_context(|| format!("cannot read {}", probes_path.display()))?;
    let expectations: Expectations = serde_json::from_str(&text)
        .with_context(|| format!("{} is not a valid probes file", probes_path.display()))?;

    let expected_path = dir.join("expected.json");
    let expected = if expected_path.exists() {
        Some(Expected::load(&expected_path)?)
    } else {
        None
    };

    let reference_path = dir.join("reference.png");
    let reference = if reference_path.exists() {
        Some(Picture::read_png(&reference_path)?)
    } else {
        None
    };

    let trace_path = dir.join("trace.txt");
    let trace = if trace_path.exists() {
        let text = fs::read_to_string(&trace_path)
            .with_context(|| format!("cannot read {}", trace_path.display()))?;
        Some(normalise_line_endings(&text))
    } else {
        None
    };

    ensure!(
        !expectations.probes.is_empty()
            || !expectations.fetches.is_empty()
            || expected.is_some()
            || reference.is_some()
            || trace.is_some(),
        "{} has no probes and the case has none of expected.json, reference.png and \
         trace.txt: it checks nothing",
        probes_path.display()
    );
    check_fetches(&expectations.fetches, &script, &probes_path)?;
    let mut seen = BTreeSet::new();
    for expected in &expectations.expected_errors {
        if expected.index >= script.len() {
            bail!(
                "{}: expected error at index {}, but the script has {} operations",
                probes_path.display(),
                expected.index,
                script.len()
            );
        }
        ensure!(
            seen.insert(expected.index),
            "{}: index {} is listed twice in expected_errors",
            probes_path.display(),
            expected.index
        );
    }
    Ok(Contents {
        script,
        expectations,
        expected,
        reference,
        trace,
    })
}

/// Every fetch must name a distinct `fetch_image` operation of the script
/// that asks for `rgba8`, and have probes.
fn check_fetches(
    fetches: &[Fetch],
    script: &[Operation],
    probes_path: &Path,
) -> anyhow::Result<()> {
    let mut seen = BTreeSet::new();
    for fetch in fetches {
        match script.get(fetch.index) {
            Some(Operation::FetchImage {
                format: ImageFormat::Rgba8,
                ..
            }) => {}
            Some(Operation::FetchImage { .. }) => bail!(
                "{}: the fetch_image at index {} must ask for format \"rgba8\"",
                probes_path.display(),
                fetch.index
            ),
            Some(op) => bail!(
                "{}: fetches names index {}, which is {}, not fetch_image",
                probes_path.display(),
                fetch.index,
                op.name()
            ),
            None => bail!(
                "{}: fetches names index {}, but the script has {} operations",
                probes_path.display(),
                fetch.index,
                script.len()
            ),
        }
        ensure!(
            seen.insert(fetch.index),
            "{}: index {} is listed twice in fetches",
            probes_path.display(),
            fetch.index
        );
        ensure!(
            !fetch.probes.is_empty(),
            "{}: the fetch at index {} has no probes",
            probes_path.display(),
            fetch.index
        );
    }
    Ok(())
}

/// `text` with every `\r\n` and lone `\r` turned into `\n`.
pub(crate) fn normalise_line_endings(text: &str) -> String {
    text.replace("\r\n", "\n").replace('\r', "\n")
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// A fresh case directory under the system's temporary directory.
    fn case_dir(name: &str, script: &str, probes: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir()
            .join(format!("phigs-conformance-{}", std::process::id()))
            .join(name);
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("case.json"), script).unwrap();
        fs::write(dir.join("probes.json"), probes).unwrap();
        dir
    }

    const SCRIPT: &str = r#"[
        {"open_workstation": {"id": 1, "kind": {"offscreen": {"width": 4, "height": 4}}}},
        {"fetch_image": {"workstation": 1, "format": "rgba8"}},
        {"fetch_image": {"workstation": 1}}
    ]"#;

    fn probes(fetch_index: usize) -> String {
        format!(
            r#"{{"description": "d", "workstation": 1, "fetches": [
                {{"index": {fetch_index}, "probes": [{{"x": 0, "y": 0, "rgb": [0, 0, 0], "why": "w"}}]}}
            ]}}"#
        )
    }

    #[test]
    fn a_trace_alone_is_a_check_and_its_line_endings_are_normalised() {
        let dir = case_dir(
            "trace_only",
            SCRIPT,
            r#"{"description": "d", "workstation": 1}"#,
        );
        let error = load(&dir).err().unwrap();
        assert!(format!("{error:#}").contains("checks nothing"), "{error:#}");
        fs::write(dir.join("trace.txt"), "a\r\nb\rc\n").unwrap();
        let contents = load(&dir).unwrap();
        assert_eq!(contents.trace.as_deref(), Some("a\nb\nc\n"));
    }

    #[test]
    fn a_grid_gives_a_case_per_variant_beside_its_script_case() {
        let root = std::env::temp_dir()
            .join(format!("phigs-conformance-{}", std::process::id()))
            .join("grids");
        let _ = fs::remove_dir_all(&root);
        let (cases, tests) = (root.join("cases"), root.join("tests"));
        fs::create_dir_all(&tests).unwrap();
        fs::write(tests.join("g.v01"), "").unwrap();
        fs::write(tests.join("g.v02"), "").unwrap();
        let plb_json = r#"{"description": "d", "probe_sets": {"p": [
            {"x": 0, "y": 0, "rgb": [0, 0, 0], "why": "w"}]}, "variants": [
            {"verb": "g.v01", "title": "one", "probes": "p"},
            {"verb": "g.v02", "title": "two", "probes": "p"}]}"#;
        for (dir, script) in [("both", true), ("grid", false), ("broken", false)] {
            fs::create_dir_all(cases.join(dir)).unwrap();
            let text = if dir == "broken" { "{}" } else { plb_json };
            fs::write(cases.join(dir).join("plb.json"), text).unwrap();
            if script {
                fs::write(cases.join(dir).join("case.json"), SCRIPT).unwrap();
                fs::write(cases.join(dir).join("probes.json"), probes(1)).unwrap();
            }
        }
        let names = |filter| -> Vec<(String, bool)> {
            load_all(&cases, &tests, filter)
                .unwrap()
                .into_iter()
                .map(|case| (case.name, case.contents.is_ok()))
                .collect()
        };
        let owned = |list: &[(&str, bool)]| -> Vec<(String, bool)> {
            list.iter().map(|(n, ok)| ((*n).to_owned(), *ok)).collect()
        };
        assert_eq!(
            names(None),
            owned(&[
                ("both", true),
                ("both/g.v01", true),
                ("both/g.v02", true),
                ("broken/plb.json", false),
                ("grid/g.v01", true),
                ("grid/g.v02", true),
            ])
        );
        assert_eq!(
            names(Some("v02")),
            owned(&[("both/g.v02", true), ("grid/g.v02", true)])
        );
        assert_eq!(
            names(Some("grid")),
            owned(&[("grid/g.v01", true), ("grid/g.v02", true)])
        );
    }

    #[test]
    fn fetches_must_name_rgba8_fetch_image_operations() {
        let dir = case_dir("fetch_ok", SCRIPT, &probes(1));
        let contents = load(&dir).unwrap();
        assert_eq!(contents.expectations.fetches[0].index, 1);
        assert!(contents.trace.is_none());

        for (index, complaint) in [
            (0, "not fetch_image"),
            (2, "must ask for format"),
            (3, "the script has 3 operations"),
        ] {
            let dir = case_dir(&format!("fetch_bad_{index}"), SCRIPT, &probes(index));
            let error = format!("{:#}", load(&dir).err().unwrap());
            assert!(error.contains(complaint), "{index}: {error}");
        }
    }
}
