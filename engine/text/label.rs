//! Labels inside pictures: a caption band above each panel of a lesson's multi-panel picture,
//! or a few lines in a dark box over a single image, drawn on the CPU from the font atlas.
//!
//! The README shows the lessons' PNGs; without labels a student has to count panels against
//! the lesson's doc to know which filter or mode each one is. The text is drawn with the
//! same atlas as the window's overlay: each glyph's coverage blended over the image at whole
//! pixels, so the result is the same on every machine (no GPU, no font library at run time).

use crate::error::Result;
use crate::text::font_atlas::FontAtlas;

/// Text size of labels in pixels: readable in a README at its natural size.
pub const LABEL_PIXELS: f32 = 14.0;

/// Colours of a caption band: light text on the grid's dark background.
const BAND: [u8; 3] = [crate::lesson::GRID_GREY; 3];
const TEXT: [u8; 3] = [235, 235, 235];

/// Blends `text` into `img` with its top-left corner at (`x`, `y`), in `colour`. Characters
/// the atlas lacks are drawn as `?`; text past the right edge is clipped.
pub fn draw_text(img: &mut image::RgbaImage, atlas: &FontAtlas, x: i32, y: i32, text: &str, colour: [u8; 3]) {
    let mut pen = x as f32;
    for c in text.chars() {
        let Some(g) = atlas.glyph(c) else { continue };
        let [gx, gy, gw, gh] = g.rect;
        let (ox, oy) = (pen.round() as i32 + g.offset[0], y + g.offset[1]);
        for ty in 0..gh {
            for tx in 0..gw {
                let coverage = f32::from(atlas.coverage[((gy + ty) * atlas.width + gx + tx) as usize]) / 255.0;
                let (px, py) = (ox + tx as i32, oy + ty as i32);
                if coverage == 0.0 || px < 0 || py < 0 || px >= img.width() as i32 || py >= img.height() as i32 {
                    continue;
                }
                let p = img.get_pixel_mut(px as u32, py as u32);
                for k in 0..3 {
                    let v = f32::from(p[k]) * (1.0 - coverage) + f32::from(colour[k]) * coverage;
                    p[k] = v.round() as u8;
                }
            }
        }
        pen += g.advance;
    }
}

/// `img` with a caption band of `lines` above it (dark, the grid's colour), each line
/// centred. The band is as high as the lines need.
pub fn captioned(img: &image::RgbaImage, lines: &[&str]) -> Result<image::RgbaImage> {
    let atlas = FontAtlas::new(LABEL_PIXELS)?;
    let band = band_of(&atlas, lines.len());
    let mut out =
        image::RgbaImage::from_pixel(img.width(), img.height() + band, image::Rgba([BAND[0], BAND[1], BAND[2], 255]));
    image::imageops::replace(&mut out, img, 0, i64::from(band));
    for (i, line) in lines.iter().enumerate() {
        let w = atlas.text_width(line).ceil() as i32;
        let x = ((img.width() as i32 - w) / 2).max(2);
        draw_text(&mut out, &atlas, x, 3 + (i as u32 * atlas.line_height) as i32, line, TEXT);
    }
    Ok(out)
}

/// `img` with a caption band of `lines` below it (as a figure's caption), each line centred.
pub fn captioned_below(img: &image::RgbaImage, lines: &[&str]) -> Result<image::RgbaImage> {
    let atlas = FontAtlas::new(LABEL_PIXELS)?;
    let band = atlas.line_height * lines.len() as u32 + 6;
    let mut out =
        image::RgbaImage::from_pixel(img.width(), img.height() + band, image::Rgba([BAND[0], BAND[1], BAND[2], 255]));
    image::imageops::replace(&mut out, img, 0, 0);
    for (i, line) in lines.iter().enumerate() {
        let w = atlas.text_width(line).ceil() as i32;
        let x = ((img.width() as i32 - w) / 2).max(2);
        draw_text(&mut out, &atlas, x, (img.height() + 3 + i as u32 * atlas.line_height) as i32, line, TEXT);
    }
    Ok(out)
}

/// A grid of panels (as [`crate::lesson::grid`]), each with its caption above it: the way a
/// lesson lays out the cases it compares, labelled.
pub fn labelled_grid(panels: &[(&image::RgbaImage, &str)], columns: usize) -> Result<image::RgbaImage> {
    let captioned: Vec<image::RgbaImage> =
        panels.iter().map(|(img, label)| captioned(img, &[label])).collect::<Result<_>>()?;
    Ok(crate::lesson::grid(&captioned.iter().collect::<Vec<_>>(), columns))
}

/// Where [`labelled_grid`] puts its panels: `count` panels of `panel` pixels, `columns` wide,
/// each under a caption band of one line, with the grid's gaps between and around the cells.
/// A scene that draws a labelled picture live (lessons 02 to 04 and 08 to 10) draws each panel
/// into [`GridLayout::panel_rect`], over a backdrop made by [`GridLayout::backdrop`]: the
/// same pixels as [`labelled_grid`] of the same panels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridLayout {
    /// How many panels.
    pub count: usize,
    /// Panels per row.
    pub columns: usize,
    /// The size of each panel in pixels (without its band).
    pub panel: (u32, u32),
    /// The height of a caption band of one line.
    pub band: u32,
}

impl GridLayout {
    /// `count` panels of `panel` pixels, `columns` wide.
    pub fn new(count: usize, columns: usize, panel: (u32, u32)) -> Result<Self> {
        let band = band_height(1)?;
        Ok(GridLayout { count: count.max(1), columns: columns.clamp(1, count.max(1)), panel, band })
    }

    /// The largest panels that fit `count` panels `columns` wide into `size` (a window): at
    /// least 1×1 pixel each, so a tiny window still gets a layout (which then overflows it).
    pub fn fit(count: usize, columns: usize, size: (u32, u32)) -> Result<Self> {
        let mut layout = GridLayout::new(count, columns, (1, 1))?;
        let (c, r) = (layout.columns as u32, layout.rows() as u32);
        let w = size.0.saturating_sub((c + 1) * GAP) / c;
        let h = (size.1.saturating_sub((r + 1) * GAP) / r).saturating_sub(layout.band);
        layout.panel = (w.max(1), h.max(1));
        Ok(layout)
    }

    /// Rows of panels.
    pub fn rows(&self) -> usize {
        self.count.div_ceil(self.columns)
    }

    /// The size of the whole picture.
    pub fn size(&self) -> (u32, u32) {
        let (c, r) = (self.columns as u32, self.rows() as u32);
        (c * self.panel.0 + (c + 1) * GAP, r * (self.band + self.panel.1) + (r + 1) * GAP)
    }

    /// Panel `index` as (x, y, width, height) in the picture: below its band.
    pub fn panel_rect(&self, index: usize) -> [u32; 4] {
        let [x, y, _, _] = self.cell_rect(index);
        [x + GAP, y + GAP + self.band, self.panel.0, self.panel.1]
    }

    /// Cell `index` as (x, y, width, height): its band and panel with the gaps around them.
    /// Cropped from the picture, it is the labelled grid of that one panel.
    pub fn cell_rect(&self, index: usize) -> [u32; 4] {
        let (c, r) = ((index % self.columns) as u32, (index / self.columns) as u32);
        let (cw, ch) = (self.panel.0, self.band + self.panel.1);
        [c * (cw + GAP), r * (ch + GAP), cw + 2 * GAP, ch + 2 * GAP]
    }

    /// Which panel holds pixel (`x`, `y`), if any.
    pub fn panel_at(&self, x: f32, y: f32) -> Option<usize> {
        (0..self.count).find(|&i| self.distance(i, x, y) == 0.0)
    }

    /// The panel nearest to pixel (`x`, `y`) (the one that holds it, or for a pixel in a gap
    /// or a band the closest one).
    pub fn nearest_panel(&self, x: f32, y: f32) -> usize {
        (0..self.count).min_by(|&a, &b| self.distance(a, x, y).total_cmp(&self.distance(b, x, y))).unwrap_or(0)
    }

    /// How far pixel (`x`, `y`) lies outside panel `index` (0 inside it).
    fn distance(&self, index: usize, x: f32, y: f32) -> f32 {
        let [px, py, w, h] = self.panel_rect(index).map(|v| v as f32);
        let dx = (px - x).max(x - (px + w)).max(0.0);
        let dy = (py - y).max(y - (py + h)).max(0.0);
        dx.hypot(dy)
    }

    /// The picture without its panels: the gaps, the caption bands with `labels` (one per
    /// panel) and in each panel's place `background(width, height)` (the grid's grey, or a
    /// checkerboard under transparent panels). [`labelled_grid`] with each panel drawn over
    /// its place gives the same pixels.
    pub fn backdrop(
        &self,
        labels: &[&str],
        background: impl Fn(u32, u32) -> image::RgbaImage,
    ) -> Result<image::RgbaImage> {
        let place = background(self.panel.0, self.panel.1);
        let panels: Vec<(&image::RgbaImage, &str)> =
            (0..self.count).map(|i| (&place, labels.get(i).copied().unwrap_or(""))).collect();
        labelled_grid(&panels, self.columns)
    }
}

/// The grid's gap ([`crate::lesson::GRID_GAP`]).
const GAP: u32 = crate::lesson::GRID_GAP;

/// The height of a caption band of `lines` lines, as [`captioned`] makes it.
pub fn band_height(lines: usize) -> Result<u32> {
    Ok(band_of(&FontAtlas::new(LABEL_PIXELS)?, lines))
}

/// Lines of text plus 3 pixels above and below them.
fn band_of(atlas: &FontAtlas, lines: usize) -> u32 {
    atlas.line_height * lines as u32 + 6
}

/// `lines` in a dark translucent box at the top left of `img`, over the picture (for a single
/// image whose caption would otherwise need a band).
pub fn annotate(img: &mut image::RgbaImage, lines: &[&str]) -> Result<()> {
    let atlas = FontAtlas::new(LABEL_PIXELS)?;
    let w = lines.iter().map(|l| atlas.text_width(l).ceil() as u32).max().unwrap_or(0) + 8;
    let h = atlas.line_height * lines.len() as u32 + 6;
    for y in 0..h.min(img.height()) {
        for x in 0..w.min(img.width()) {
            let p = img.get_pixel_mut(x, y);
            // Black at 60 %: dark enough for light text over the brightest sky.
            for k in 0..3 {
                p[k] = (f32::from(p[k]) * 0.4).round() as u8;
            }
        }
    }
    for (i, line) in lines.iter().enumerate() {
        draw_text(img, &atlas, 4, 3 + (i as u32 * atlas.line_height) as i32, line, TEXT);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn captions_add_a_band_and_ink() {
        let img = image::RgbaImage::from_pixel(120, 40, image::Rgba([200, 0, 0, 255]));
        let out = captioned(&img, &["nearest"]).unwrap();
        assert!(out.height() > img.height() + 10);
        let band = image::imageops::crop_imm(&out, 0, 0, 120, out.height() - 40).to_image();
        let lit = band.pixels().filter(|p| p[0] > 128).count();
        assert!(lit > 20, "the caption has ink: {lit} light pixels");
        assert_eq!(out.get_pixel(60, out.height() - 1), img.get_pixel(60, 39), "the picture is below, unchanged");
        let mut boxed = img.clone();
        annotate(&mut boxed, &["mode 4"]).unwrap();
        assert_ne!(boxed, img);
        assert_eq!(boxed.get_pixel(119, 39), img.get_pixel(119, 39), "only the corner is covered");
    }

    /// The layout is where `labelled_grid` puts the panels: panels pasted into the backdrop at
    /// their rectangles give the labelled grid, and a cell cropped from it is the labelled grid
    /// of that panel alone.
    #[test]
    fn the_layout_is_labelled_grids() {
        let panel = |i: u8| image::RgbaImage::from_pixel(50, 30, image::Rgba([40 * i, 200, 255 - 40 * i, 255]));
        let panels: Vec<image::RgbaImage> = (0..5).map(panel).collect();
        let labels = ["one", "two", "three", "four", "five"];
        let pairs: Vec<(&image::RgbaImage, &str)> = panels.iter().zip(labels).collect();
        let grid = labelled_grid(&pairs, 3).unwrap();
        let layout = GridLayout::new(5, 3, (50, 30)).unwrap();
        assert_eq!(layout.size(), grid.dimensions());
        let mut drawn = layout.backdrop(&labels, image::RgbaImage::new).unwrap();
        for (i, p) in panels.iter().enumerate() {
            let [x, y, w, h] = layout.panel_rect(i);
            assert_eq!((w, h), p.dimensions());
            image::imageops::replace(&mut drawn, p, i64::from(x), i64::from(y));
        }
        assert!(drawn == grid, "backdrop plus panels differs from labelled_grid");
        let [x, y, w, h] = layout.cell_rect(4);
        let cell = image::imageops::crop_imm(&grid, x, y, w, h).to_image();
        assert!(cell == labelled_grid(&[pairs[4]], 1).unwrap(), "a cell is the panel's own labelled grid");
        assert_eq!(GridLayout::fit(5, 3, grid.dimensions()).unwrap(), layout);
        assert_eq!(layout.panel_at(layout.panel_rect(4)[0] as f32 + 1.0, layout.panel_rect(4)[1] as f32), Some(4));
        assert_eq!(layout.panel_at(1.0, 1.0), None, "the gap is no panel");
        let [x4, y4, w4, _] = layout.panel_rect(4);
        assert_eq!(layout.nearest_panel((x4 + w4 + 1) as f32, y4 as f32 - 3.0), 4, "the gap and band next to panel 4");
    }
}
