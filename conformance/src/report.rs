//! The report directory: each case's pictures, diff pictures of failing
//! checks, and `index.html` over all of them.

use std::fmt::Write as _;
use std::fs;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};

use anyhow::Context as _;

use crate::case::{Case, Kind};
use crate::check::Check;
use crate::expected::{Expected, DEFAULT_FAILING_SHARE, DEFAULT_THRESHOLD};
use crate::picture::Picture;
use crate::picture::{AGREEMENT_CHANNEL_TOLERANCE, AGREEMENT_MIN_FRACTION};
use crate::Summary;

/// A report being written.
pub(crate) struct Report {
    dir: PathBuf,
    rows: String,
    renderers: Vec<String>,
}

impl Report {
    /// Creates `dir` if needed. Files of earlier runs are overwritten as
    /// cases are added; nothing else in `dir` is touched.
    pub fn create(dir: &Path) -> anyhow::Result<Self> {
        fs::create_dir_all(dir)
            .with_context(|| format!("cannot create the report directory {}", dir.display()))?;
        Ok(Self {
            dir: dir.to_owned(),
            rows: String::new(),
            renderers: Vec::new(),
        })
    }

    /// Notes a renderer in use, for the report's header.
    pub fn renderer(&mut self, name: String) {
        self.renderers.push(name);
    }

    /// Writes the pictures of `case` (`<case>/<backend>.png`, and
    /// `<case>/<backend>-diff.png` for failing checks) and adds its row.
    pub fn add(&mut self, case: &Case, checks: &[Check]) -> anyhow::Result<()> {
        let case_dir = self.dir.join(&case.name);
        fs::create_dir_all(&case_dir)
            .with_context(|| format!("cannot create {}", case_dir.display()))?;
        let reference = case.contents.as_ref().ok().and_then(Kind::reference);
        if let Some(reference) = reference {
            reference.write_png(&case_dir.join("reference.png"))?;
        }
        let expected = case.contents.as_ref().ok().and_then(Kind::expected);
        if let Some(expected) = expected {
            expected.picture.write_png(&case_dir.join("expected.png"))?;
        }
        let passed = checks.iter().all(Check::passed);
        let description = match &case.contents {
            Ok(kind) => escape(&kind.description()),
            Err(error) => format!("<em>does not load:</em> {}", escape(&format!("{error:#}"))),
        };
        let _ = write!(
            self.rows,
            "<tr class=\"{}\"><td><b>{}</b><br><span class=\"desc\">{description}</span>",
            if passed { "pass" } else { "fail" },
            escape(&case.name),
        );
        if reference.is_some() {
            let _ = write!(
                self.rows,
                "<br>reference<br>{}",
                image(&case.name, "reference.png")
            );
        }
        if expected.is_some() {
            let _ = write!(
                self.rows,
                "<br>expected.json<br>{}",
                image(&case.name, "expected.png")
            );
        }
        self.rows.push_str("</td>");
        for check in checks {
            self.add_check(&case.name, &case_dir, check, expected)?;
        }
        self.rows.push_str("</tr>\n");
        Ok(())
    }

    fn add_check(
        &mut self,
        case: &str,
        case_dir: &Path,
        check: &Check,
        expected: Option<&Expected>,
    ) -> anyhow::Result<()> {
        let backend = check.backend;
        let status = if check.passed() { "ok" } else { "FAIL" };
        let _ = write!(
            self.rows,
            "<td class=\"{}\"><b>{backend}: {status}</b> ({} ms)<br>",
            if check.passed() { "pass" } else { "fail" },
            check.elapsed.as_millis()
        );
        for earlier in &check.earlier {
            let name = format!("{backend}-at-{}", earlier.index);
            let _ = write!(self.rows, "at fetch_image {}<br>", earlier.index);
            let diff = !earlier.marks.is_empty();
            self.picture(
                case,
                case_dir,
                &name,
                &earlier.picture,
                &earlier.marks,
                diff,
            )?;
            self.rows.push_str("<br>");
        }
        if !check.earlier.is_empty() {
            self.rows.push_str("at the end<br>");
        }
        match &check.picture {
            Some(picture) => {
                let name = backend.to_string();
                let diff = !check.passed();
                self.picture(case, case_dir, &name, picture, &check.marks, diff)?;
            }
            None => remove_stale(&case_dir.join(format!("{backend}-diff.png")))?,
        }
        let expected_diff = format!("{backend}-expected-diff.png");
        let expected_diff_path = case_dir.join(&expected_diff);
        let mismatch = match (expected, &check.picture) {
            (Some(expected), Some(picture)) => expected
                .compare(picture)
                .is_ok_and(|c| !c.matches(expected))
                .then(|| expected.difference_picture(picture)),
            _ => None,
        };
        match mismatch {
            Some(difference) => {
                difference.write_png(&expected_diff_path)?;
                let _ = write!(
                    self.rows,
                    "<br>difference from expected.json<br>{}",
                    image(case, &expected_diff)
                );
            }
            None => remove_stale(&expected_diff_path)?,
        }
        let trace_name = format!("{backend}-trace.txt");
        let trace_path = case_dir.join(&trace_name);
        match &check.trace {
            Some(trace) => {
                fs::write(&trace_path, trace)
                    .with_context(|| format!("cannot write {}", trace_path.display()))?;
                let href = escape(&format!("{case}/{trace_name}"));
                let _ = write!(self.rows, "<br><a href=\"{href}\">trace</a>");
            }
            None => remove_stale(&trace_path)?,
        }
        if !check.failures.is_empty() {
            self.rows.push_str("<ul>");
            for failure in &check.failures {
                let _ = write!(self.rows, "<li><pre>{}</pre></li>", escape(failure));
            }
            self.rows.push_str("</ul>");
        }
        self.rows.push_str("</td>");
        Ok(())
    }

    /// Writes `<name>.png` and, when `diff`, `<name>-diff.png` with `marks`
    /// (removing a stale one otherwise), and adds them to the row.
    fn picture(
        &mut self,
        case: &str,
        case_dir: &Path,
        name: &str,
        picture: &Picture,
        marks: &[(u32, u32)],
        diff: bool,
    ) -> anyhow::Result<()> {
        let file = format!("{name}.png");
        picture.write_png(&case_dir.join(&file))?;
        self.rows.push_str(&image(case, &file));
        let diff_file = format!("{name}-diff.png");
        let diff_path = case_dir.join(&diff_file);
        if diff {
            picture.with_marks(marks).write_png(&diff_path)?;
            self.rows.push_str(&image(case, &diff_file));
        } else {
            remove_stale(&diff_path)?;
        }
        Ok(())
    }

    /// Writes `index.html` and returns its path.
    pub fn finish(self, summary: &Summary) -> anyhow::Result<PathBuf> {
        let renderers: Vec<String> = self.renderers.iter().map(|r| escape(r)).collect();
        let html = format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
             <title>Phigs conformance</title><style>\
             body {{ font-family: sans-serif; }} \
             table {{ border-collapse: collapse; }} \
             td {{ border: 1px solid #999; padding: 6px; vertical-align: top; max-width: 40em; }} \
             td.pass {{ background: #e8f5e8; }} td.fail {{ background: #fbe3e3; }} \
             tr.fail > td:first-child {{ background: #fbe3e3; }} \
             .desc {{ font-size: 85%; }} pre {{ white-space: pre-wrap; margin: 0; }} \
             img {{ width: 192px; image-rendering: pixelated; border: 1px solid #666; margin: 2px; }}\
             </style></head><body>\n<h1>Phigs conformance: {} passed, {} failed</h1>\n\
             <p>Renderers: {}.</p>\n\
             <p>Probes must be within their stated tolerance in every channel. A backend's \
             picture agrees with a reference or with the cpu picture when at least {:.1}% of \
             its pixels are within {} in every channel. It matches its expected.json (a picture \
             described by hand and painted by the runner) when at most the case's max_failing \
             pixels (default {:.1}% of the picture) differ from it by more than its threshold \
             (default {}) in red, green or blue. Diff pictures show the picture dimmed, \
             with failing probes and disagreeing pixels in bright red; difference-from-expected \
             pictures are black where the picture matches.</p>\n\
             <table>\n{}</table>\n</body></html>\n",
            summary.passed,
            summary.failed,
            renderers.join("; "),
            100.0 * AGREEMENT_MIN_FRACTION,
            AGREEMENT_CHANNEL_TOLERANCE,
            100.0 * DEFAULT_FAILING_SHARE,
            DEFAULT_THRESHOLD,
            self.rows
        );
        let path = self.dir.join("index.html");
        fs::write(&path, html).with_context(|| format!("cannot write {}", path.display()))?;
        Ok(path)
    }
}

fn image(case: &str, name: &str) -> String {
    let src = escape(&format!("{case}/{name}"));
    format!("<a href=\"{src}\"><img src=\"{src}\" alt=\"{src}\" title=\"{src}\"></a>")
}

/// Removes a diff picture of an earlier run that no longer applies.
fn remove_stale(path: &Path) -> anyhow::Result<()> {
    match fs::remove_file(path) {
        Err(error) if error.kind() != ErrorKind::NotFound => {
            Err(error).with_context(|| format!("cannot remove {}", path.display()))
        }
        _ => Ok(()),
    }
}

fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup() {
        assert_eq!(
            escape("a < b & \"c\" > d"),
            "a &lt; b &amp; &quot;c&quot; &gt; d"
        );
    }
}
