//! A mip chain built a few rows at a time: the same levels as [`MipChain::build`], bit for
//! bit, without ever holding a whole level in `f32`.
//!
//! [`MipChain::build`] decodes level 0 to `f32` RGBA (16 bytes a texel: 128 MB for Task #6's
//! 4096×2048 colour map) and keeps every level. But the 2×2 box that makes level l + 1 only
//! needs two rows of level l at a time. [`MipStream`] takes level 0 one row at a time; each
//! level keeps at most one row waiting for its partner, and every finished row of every level
//! is handed on at once, encoded to 8 bits, to be uploaded and forgotten. Memory: one row per
//! level instead of the chain.
//!
//! Only levels whose width and height are both even halve as rows arrive (that is the case
//! [`MipChain`] computes with the 2×2 box too). The first level that is not, near the end of
//! every chain (2×1, or 25×12 for a 1600×800 mask), is collected whole and the rest of the
//! chain is made from it by [`MipChain::from_level0`]: small, and the same arithmetic.
//!
//! A chain can start below level 0 (`top_level`): the levels above it are still computed (they
//! are the way down) but not handed on, for a view that never reads them.

use crate::error::{Error, Result};
use crate::texture::mip_chain::{self, level_count, level_extent, FilterMode, MipChain, MipLevel};

/// What each level does with the rows it receives.
enum LevelState {
    /// Both sides even: halve row pairs as they come. Holds the row waiting for its partner.
    Halving(Option<Vec<[f32; 4]>>),
    /// Not both even: collect every row, and finish the chain from here at the end.
    Collecting(Vec<[f32; 4]>),
}

/// Builds a 2D mip chain from level-0 rows fed in order (see the module docs).
pub struct MipStream {
    mode: FilterMode,
    extent: [u32; 2],
    top_level: u32,
    /// One per level down to the first collecting level (the rest come from it at the end).
    levels: Vec<LevelState>,
    /// Rows received so far, per level.
    rows_done: Vec<u32>,
}

impl MipStream {
    /// A chain for a `width`×`height` texture whose texels mean what `mode` says, handing on
    /// levels `top_level` and below.
    pub fn new(width: u32, height: u32, mode: FilterMode, top_level: u32) -> Result<Self> {
        let count = level_count(width, height, 1);
        if width == 0 || height == 0 || top_level >= count {
            return Err(Error::invalid(
                "streamed mip chain",
                format!("{width}x{height} has {count} levels; top level {top_level} asked for"),
            ));
        }
        let mut levels = Vec::new();
        for l in 0..count {
            let [w, h, _] = level_extent(width, height, 1, l);
            if w % 2 == 0 && h % 2 == 0 && l + 1 < count {
                levels.push(LevelState::Halving(None));
            } else {
                levels.push(LevelState::Collecting(Vec::with_capacity(w as usize * h as usize)));
                break;
            }
        }
        let n = levels.len();
        Ok(MipStream { mode, extent: [width, height], top_level, levels, rows_done: vec![0; n] })
    }

    /// Number of levels of the whole chain (from level 0).
    pub fn level_count(&self) -> u32 {
        level_count(self.extent[0], self.extent[1], 1)
    }

    /// Feeds the next row of level 0, `width` RGBA8 texels, and hands every row this
    /// completes to `out(level, row, rgba8)`: the given bytes themselves for level 0 (uploaded
    /// exactly as given), encoded as [`mip_chain::encode_texel`] does for the others.
    pub fn push_row(&mut self, rgba8: &[u8], out: &mut impl FnMut(u32, u32, &[u8]) -> Result<()>) -> Result<()> {
        let w = self.extent[0] as usize;
        if rgba8.len() != 4 * w || self.rows_done[0] >= self.extent[1] {
            return Err(Error::invalid(
                "streamed mip chain",
                format!(
                    "row of {} bytes (row {}) for a {}x{} texture",
                    rgba8.len(),
                    self.rows_done[0],
                    w,
                    self.extent[1]
                ),
            ));
        }
        if self.top_level == 0 {
            out(0, self.rows_done[0], rgba8)?;
        }
        // Level 0 is handed on as given (above) or not at all: never re-encoded.
        let row = mip_chain::decode(rgba8, self.mode);
        self.feed(0, row, true, out)
    }

    /// Passes `row` (of `level`, already handed on if `emitted`) down the chain.
    fn feed(
        &mut self,
        level: usize,
        row: Vec<[f32; 4]>,
        emitted: bool,
        out: &mut impl FnMut(u32, u32, &[u8]) -> Result<()>,
    ) -> Result<()> {
        let y = self.rows_done[level];
        self.rows_done[level] += 1;
        if !emitted && level as u32 >= self.top_level {
            let bytes: Vec<u8> = row.iter().flat_map(|t| mip_chain::encode_texel(self.mode, t)).collect();
            out(level as u32, y, &bytes)?;
        }
        match &mut self.levels[level] {
            LevelState::Collecting(all) => all.extend_from_slice(&row),
            LevelState::Halving(waiting) => match waiting.take() {
                None => *waiting = Some(row),
                Some(above) => {
                    let below = mip_chain::halve_rows(&above, &row);
                    self.feed(level + 1, below, false, out)?;
                }
            },
        }
        Ok(())
    }

    /// After the last row of level 0: makes the levels below the collecting one and hands
    /// them on, row by row.
    pub fn finish(mut self, out: &mut impl FnMut(u32, u32, &[u8]) -> Result<()>) -> Result<()> {
        if self.rows_done[0] != self.extent[1] {
            return Err(Error::invalid(
                "streamed mip chain",
                format!("finished after {} of {} rows", self.rows_done[0], self.extent[1]),
            ));
        }
        let first = self.levels.len() - 1;
        let LevelState::Collecting(texels) = self.levels.pop().unwrap_or(LevelState::Collecting(Vec::new())) else {
            return Err(Error::invalid("streamed mip chain", "the last level is not collecting"));
        };
        let [w, h, _] = level_extent(self.extent[0], self.extent[1], 1, first as u32);
        let tail = MipChain::from_level0(MipLevel { extent: [w, h, 1], texels }, self.mode);
        for (i, level) in tail.levels.iter().enumerate().skip(1) {
            let l = (first + i) as u32;
            if l < self.top_level {
                continue;
            }
            let row_len = level.extent[0] as usize;
            for (y, row) in level.texels.chunks_exact(row_len).enumerate() {
                let bytes: Vec<u8> = row.iter().flat_map(|t| mip_chain::encode_texel(self.mode, t)).collect();
                out(l, y as u32, &bytes)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every level, streamed from any top level, equals `MipChain::build`'s bit for bit, for
    /// power-of-two, odd and non-square sizes and every mode.
    #[test]
    fn streamed_levels_equal_the_whole_chain() {
        for (w, h) in [(64u32, 32u32), (50, 24), (7, 5), (16, 1), (1, 1)] {
            let bytes: Vec<u8> = (0..w * h * 4).map(|i| ((i * 37 + i / 7) % 251) as u8).collect();
            for mode in [FilterMode::Unorm, FilterMode::Srgb, FilterMode::NormalMap] {
                let chain = MipChain::build(&bytes, [w, h, 1], mode).unwrap();
                for top in [0u32, 1, 3] {
                    if top >= chain.levels.len() as u32 {
                        continue;
                    }
                    let mut got: Vec<Vec<u8>> = vec![Vec::new(); chain.levels.len()];
                    let mut next_row = vec![0u32; chain.levels.len()];
                    let mut out = |l: u32, y: u32, row: &[u8]| {
                        assert_eq!(y, next_row[l as usize], "rows of level {l} in order");
                        next_row[l as usize] += 1;
                        got[l as usize].extend_from_slice(row);
                        Ok(())
                    };
                    let mut stream = MipStream::new(w, h, mode, top).unwrap();
                    for row in bytes.chunks_exact(4 * w as usize) {
                        stream.push_row(row, &mut out).unwrap();
                    }
                    stream.finish(&mut out).unwrap();
                    for (l, got) in got.iter().enumerate() {
                        let want = if (l as u32) < top {
                            Vec::new()
                        } else if l == 0 {
                            bytes.clone()
                        } else {
                            chain.level_bytes(l)
                        };
                        assert_eq!(*got, want, "{w}x{h} {mode:?} top {top} level {l}");
                    }
                }
            }
        }
    }

    #[test]
    fn wrong_rows_are_errors() {
        let mut s = MipStream::new(4, 2, FilterMode::Unorm, 0).unwrap();
        let mut out = |_: u32, _: u32, _: &[u8]| Ok(());
        assert!(s.push_row(&[0; 12], &mut out).is_err());
        s.push_row(&[0; 16], &mut out).unwrap();
        assert!(s.finish(&mut out).is_err(), "one row missing");
        assert!(MipStream::new(4, 2, FilterMode::Unorm, 3).is_err());
    }
}
