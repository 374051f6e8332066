//! A font atlas: every glyph the overlay and the picture labels can write, rasterised once
//! into one small one-channel texture, with where each glyph lies in it and how far the pen
//! moves after it.
//!
//! Text on the GPU is a textured-quad problem. Rasterising a font (curves to coverage) is
//! slow, so it happens once on the CPU (ab_glyph, from DejaVu Sans embedded from
//! `assets/fonts/`); each frame then draws one quad per character whose texture coordinates
//! select that glyph's rectangle. The texture stores *coverage* (how much of each texel the
//! glyph covers, 0…255), not colour, so one atlas serves every text colour: the shader
//! multiplies the colour's alpha by the coverage and blends. Glyphs are placed at whole
//! pixels and drawn at their rasterised size, so a texel maps to exactly one pixel and a
//! `NEAREST` sampler reads them unchanged (no blur from filtering).

use std::collections::HashMap;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};

use crate::error::{Error, Result};

static FONT: &[u8] = include_bytes!(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/fonts/DejaVuSans.ttf"));

/// Printable ASCII plus the few symbols parvo's status lines use.
const EXTRA: &str = "×°…λ·±→←↑↓–—";

/// Where one glyph lies in the atlas and how to place it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Glyph {
    /// Left, top, width and height of its rectangle in the atlas, in texels.
    pub rect: [u32; 4],
    /// Offset of the rectangle's top left from the pen (x) and the line's top (y), in pixels.
    pub offset: [i32; 2],
    /// How far the pen moves right after this glyph, in pixels.
    pub advance: f32,
}

/// The atlas texture (coverage, one byte per texel) and the glyph table.
pub struct FontAtlas {
    /// Width of the atlas in texels.
    pub width: u32,
    /// Height of the atlas in texels.
    pub height: u32,
    /// Coverage, row by row.
    pub coverage: Vec<u8>,
    /// Glyphs by character; characters missing from it are drawn as `?`.
    pub glyphs: HashMap<char, Glyph>,
    /// Distance between the tops of two lines, in pixels.
    pub line_height: u32,
    /// A 2×2 block of full coverage at the atlas's top left: quads that sample it are solid
    /// (the dark box behind the text).
    pub solid: [u32; 2],
}

/// Atlas width: 95 ASCII glyphs at 15 px fit in a few rows of 256 texels.
const ATLAS_WIDTH: u32 = 256;
/// Atlas height limit (about 14 rows of 15 px glyphs).
const MAX_ATLAS_HEIGHT: u32 = 256;

impl FontAtlas {
    /// Rasterises the glyphs at `pixel_height` pixels per em-height line.
    pub fn new(pixel_height: f32) -> Result<Self> {
        let font = FontRef::try_from_slice(FONT)
            .map_err(|e| Error::invalid("overlay font", format!("embedded DejaVu Sans cannot be read: {e}")))?;
        let scaled = font.as_scaled(PxScale::from(pixel_height));
        let ascent = scaled.ascent();
        let line_height = (scaled.ascent() - scaled.descent() + scaled.line_gap()).ceil() as u32;
        // Shelf packing: glyphs left to right, a new row when the width is used up. One texel
        // of padding around each keeps neighbours out of each other's rectangles.
        const PAD: u32 = 1;
        let (mut x, mut y, mut row_height) = (4u32, 0u32, 4u32);
        let mut coverage = vec![0u8; (ATLAS_WIDTH * MAX_ATLAS_HEIGHT) as usize];
        // The solid block used for the backdrop.
        for (sx, sy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            coverage[(sy * ATLAS_WIDTH + sx) as usize] = 255;
        }
        let mut glyphs = HashMap::new();
        for c in (' '..='~').chain(EXTRA.chars()) {
            let id = font.glyph_id(c);
            let advance = scaled.h_advance(id);
            // The glyph with its pen at x = 0 and its baseline `ascent` below the line's top.
            let glyph = id.with_scale_and_position(scaled.scale(), ab_glyph::point(0.0, ascent));
            let Some(outline) = font.outline_glyph(glyph) else {
                // A space or another glyph without ink: only its advance matters.
                glyphs.insert(c, Glyph { rect: [0, 0, 0, 0], offset: [0, 0], advance });
                continue;
            };
            let bounds = outline.px_bounds();
            let (w, h) = (bounds.width() as u32, bounds.height() as u32);
            if x + w + PAD > ATLAS_WIDTH {
                (x, y, row_height) = (0, y + row_height + PAD, 0);
            }
            if y + h > MAX_ATLAS_HEIGHT {
                return Err(Error::invalid("overlay font", format!("{pixel_height} px glyphs do not fit the atlas")));
            }
            let (x0, y0) = (x, y);
            outline.draw(|gx, gy, c| {
                let i = ((y0 + gy) * ATLAS_WIDTH + x0 + gx) as usize;
                if let Some(t) = coverage.get_mut(i) {
                    *t = (c.clamp(0.0, 1.0) * 255.0).round() as u8;
                }
            });
            let offset = [bounds.min.x as i32, bounds.min.y as i32];
            glyphs.insert(c, Glyph { rect: [x, y, w, h], offset, advance });
            x += w + PAD;
            row_height = row_height.max(h);
        }
        let height = (y + row_height + PAD).next_power_of_two().min(MAX_ATLAS_HEIGHT);
        coverage.truncate((ATLAS_WIDTH * height) as usize);
        Ok(FontAtlas { width: ATLAS_WIDTH, height, coverage, glyphs, line_height, solid: [0, 0] })
    }

    /// The glyph for `c` (`?` for characters the atlas lacks).
    pub fn glyph(&self, c: char) -> Option<&Glyph> {
        self.glyphs.get(&c).or_else(|| self.glyphs.get(&'?'))
    }

    /// The width in pixels of `text` on one line.
    pub fn text_width(&self, text: &str) -> f32 {
        text.chars().filter_map(|c| self.glyph(c)).map(|g| g.advance).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_fit_in_the_atlas_and_do_not_overlap() {
        let atlas = FontAtlas::new(15.0).expect("font");
        assert!(atlas.line_height >= 15 && atlas.line_height <= 20, "{}", atlas.line_height);
        let inked: Vec<&Glyph> = atlas.glyphs.values().filter(|g| g.rect[2] > 0).collect();
        assert!(inked.len() >= 94, "every printable ASCII glyph but space has ink: {}", inked.len());
        for (i, a) in inked.iter().enumerate() {
            assert!(a.rect[0] + a.rect[2] <= atlas.width && a.rect[1] + a.rect[3] <= atlas.height);
            for b in &inked[i + 1..] {
                let apart = a.rect[0] + a.rect[2] <= b.rect[0]
                    || b.rect[0] + b.rect[2] <= a.rect[0]
                    || a.rect[1] + a.rect[3] <= b.rect[1]
                    || b.rect[1] + b.rect[3] <= a.rect[1];
                assert!(apart, "{a:?} overlaps {b:?}");
            }
        }
        // 'W' is wider than 'i', and the letters carry ink where their rectangles are.
        assert!(atlas.text_width("W") > atlas.text_width("i"));
        let m = atlas.glyph('M').expect("M");
        let ink: u32 = (m.rect[1]..m.rect[1] + m.rect[3])
            .flat_map(|y| (m.rect[0]..m.rect[0] + m.rect[2]).map(move |x| (x, y)))
            .map(|(x, y)| u32::from(atlas.coverage[(y * atlas.width + x) as usize]))
            .sum();
        assert!(ink > 255 * 10, "M has ink: {ink}");
        assert_eq!(atlas.glyph('ж'), atlas.glyph('?'));
    }
}
