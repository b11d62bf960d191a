//! The BIF colour table as the reader keeps it (BIF-NOTES.md section 3.7):
//! BIF index `i` is PHIGS colour table index `i + 1`; PHIGS index 0 is the
//! background. The translation needs it where BIF gives colours by index in
//! vertex or facet data, which Phigs takes as RGB only.

/// How many BIF indices the table holds: PHIGS indices 1 to 255, the
/// server's colour table being 256 entries with 0 the background.
pub const BIF_COLOUR_TABLE_SIZE: usize = 255;

/// The BIF default colours, indices 0 to 7.
pub const BIF_DEFAULT_COLOURS: [[f32; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [1.0, 1.0, 1.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [1.0, 0.0, 1.0],
    [1.0, 1.0, 0.0],
];

/// The colours of BIF indices 0 to [`BIF_COLOUR_TABLE_SIZE`] - 1.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourTable {
    entries: Vec<[f32; 3]>,
}

impl Default for ColourTable {
    fn default() -> Self {
        Self {
            entries: BIF_DEFAULT_COLOURS.to_vec(),
        }
    }
}

impl ColourTable {
    /// The colour of BIF index `index`; an index never defined is white,
    /// as PHIGS resolves an undefined index to entry 1 (BIF index 0 is
    /// black, so this is BIF index 1's default).
    pub fn get(&self, index: i64) -> Option<[f32; 3]> {
        let index = usize::try_from(index).ok()?;
        if index >= BIF_COLOUR_TABLE_SIZE {
            return None;
        }
        Some(
            self.entries
                .get(index)
                .copied()
                .unwrap_or(BIF_DEFAULT_COLOURS[1]),
        )
    }

    /// Defines BIF index `index` as `rgb`; an index outside the table is
    /// refused with the reason.
    pub fn set(&mut self, index: i64, rgb: [f32; 3]) -> Result<(), String> {
        let slot = usize::try_from(index)
            .ok()
            .filter(|&i| i < BIF_COLOUR_TABLE_SIZE)
            .ok_or_else(|| {
                format!(
                    "colour index {index} is not in 0 to {}",
                    BIF_COLOUR_TABLE_SIZE - 1
                )
            })?;
        if slot >= self.entries.len() {
            self.entries.resize(slot + 1, BIF_DEFAULT_COLOURS[1]);
        }
        self.entries[slot] = rgb;
        Ok(())
    }

    /// The defined entries, BIF index 0 first.
    pub fn entries(&self) -> &[[f32; 3]] {
        &self.entries
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn defaults_set_and_range() {
        let mut table = ColourTable::default();
        assert_eq!(table.get(7), Some([1.0, 1.0, 0.0]));
        assert_eq!(table.get(20), Some([1.0, 1.0, 1.0]));
        table.set(20, [0.25, 0.5, 0.75]).unwrap();
        assert_eq!(table.get(20), Some([0.25, 0.5, 0.75]));
        assert_eq!(table.get(19), Some([1.0, 1.0, 1.0]));
        assert_eq!(table.entries().len(), 21);
        assert!(table.set(255, [0.0; 3]).is_err());
        assert!(table.set(-1, [0.0; 3]).is_err());
        assert_eq!(table.get(255), None);
    }
}
