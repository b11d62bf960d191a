//! The report of a `phigs plb` run: the table of test loops (as text and
//! Markdown), and the report directory: `report.json`, `report.md` and
//! `test-NN.png`, the last frame of each test.

use std::fmt::Write as _;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use phigs_protocol::{Image, ImageFormat};

use super::plb::PlbReport;

impl PlbReport {
    /// The Markdown table of the test loops: frames, elapsed time,
    /// transport delay, frames per second and time per frame.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "| test | source | frames | elapsed (s) | transport delay (s) | frames/s | time/frame (ms) | post (s) |"
        );
        let _ = writeln!(out, "|---:|---|---:|---:|---:|---:|---:|---:|");
        for test in &self.tests {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {:.4} | {:.5} | {:.2} | {:.3} | {:.4} |",
                test.number,
                test.source,
                test.frames,
                test.elapsed_s,
                test.transport_delay_s,
                test.frames_per_second,
                test.time_per_frame_s * 1e3,
                test.post_s,
            );
        }
        out
    }

    /// The whole report as Markdown: the file, the picture size, the parse
    /// time, the table and the notes.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "# Picture Level Benchmark: {}\n\nPicture {} x {}; read and parsed in {:.4} s.\n\n",
            self.file.display(),
            self.width,
            self.height,
            self.parse_s
        );
        out.push_str(&self.table());
        for test in &self.tests {
            if test.last_frame.is_some() {
                let _ = write!(
                    out,
                    "\n![test {0}, last frame]({1})\n",
                    test.number,
                    frame_file_name(test.number)
                );
            }
        }
        if !self.notes.is_empty() {
            out.push_str("\n## Notes\n\n");
            for note in &self.notes {
                let _ = writeln!(out, "- {note}");
            }
        }
        out
    }

    /// Writes `report.json`, `report.md` and each test's last frame as
    /// `test-NN.png` into `directory` (created if needed); returns the
    /// files written.
    pub fn write(&self, directory: &Path) -> io::Result<Vec<PathBuf>> {
        fs::create_dir_all(directory)?;
        let mut written = Vec::new();
        let json = serde_json::to_string_pretty(self).map_err(io::Error::other)?;
        let path = directory.join("report.json");
        fs::write(&path, json + "\n")?;
        written.push(path);
        let path = directory.join("report.md");
        fs::write(&path, self.markdown())?;
        written.push(path);
        for test in &self.tests {
            if let Some(image) = &test.last_frame {
                let path = directory.join(frame_file_name(test.number));
                fs::write(&path, encode_png(image)?)?;
                written.push(path);
            }
        }
        Ok(written)
    }
}

/// The file name of test `number`'s last frame.
pub fn frame_file_name(number: usize) -> String {
    format!("test-{number:02}.png")
}

/// `image` as a PNG file.
pub fn encode_png(image: &Image) -> io::Result<Vec<u8>> {
    if image.format == ImageFormat::Png {
        return Ok(image.data.clone());
    }
    let expected = u64::from(image.width) * u64::from(image.height) * 4;
    if image.data.len() as u64 != expected {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "{} bytes for a {} x {} RGBA8 picture",
                image.data.len(),
                image.width,
                image.height
            ),
        ));
    }
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(io::Error::other)?;
    writer
        .write_image_data(&image.data)
        .map_err(io::Error::other)?;
    writer.finish().map_err(io::Error::other)?;
    Ok(bytes)
}
