//! Labels inside pictures: a caption band over each panel of a lesson's multi-panel picture,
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
const BAND: [u8; 3] = [20, 20, 20];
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
    let band = atlas.line_height * lines.len() as u32 + 6;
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
}
