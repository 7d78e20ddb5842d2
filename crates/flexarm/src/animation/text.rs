//! Lines of text rasterised once and stamped into every frame of the animation.
//!
//! Three of the five lines of an animation frame (the exaggeration, the run's label and
//! the legend) are the same in every frame, yet drawing text with plotters rasterises
//! every glyph outline anew each time. [`Stamp::record`] asks plotters to draw a line
//! once on a `Recorder`, a backend that only notes each pixel plotters would blend
//! and with which colour and opacity; [`Stamp::draw`] replays those pixels onto a
//! frame in the same order through the frame's own backend. The frame therefore gets
//! exactly the pixels a direct `Text` draw would give, whatever lies under the text
//! (the blending still happens on the frame), at the cost of a few thousand pixel
//! writes instead of a glyph rasterisation per character.
//!
//! The two lines that change (the clock and the end-effector deviation) are drawn by
//! [`Glyphs`]: plotters' own text layout for its `ab_glyph` fonts (advance and kerning
//! summed in `f32`, each glyph at the truncated sum, its outline rasterised at the
//! origin), with each glyph's coverage rasterised once instead of in every frame. The
//! tests check both against plotters drawing the same text, pixel for pixel.

use std::collections::HashMap;

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters::prelude::*;
use plotters::style::TextStyle;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};

/// The drawing area of one frame (its root area).
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Why a frame could not be drawn.
pub fn draw_err(e: impl std::fmt::Display) -> String {
    format!("animation frame: {e}")
}

/// Where plotters puts an element anchored at `pos` on a (root) drawing area of `size`
/// pixels: moved onto the area, edges included.
fn on_image(pos: (i32, i32), size: (u32, u32)) -> (i32, i32) {
    (pos.0.clamp(0, size.0 as i32), pos.1.clamp(0, size.1 as i32))
}

/// A drawing backend that draws nothing and records the pixels it is asked to blend.
struct Recorder {
    size: (u32, u32),
    pixels: Vec<(BackendCoord, BackendColor)>,
}

impl DrawingBackend for Recorder {
    type ErrorType = std::convert::Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.pixels.push((point, color));
        Ok(())
    }
}

/// The pixels of one line of text as plotters draws it on an image of a given size.
#[derive(Clone)]
pub struct Stamp {
    pixels: Vec<(BackendCoord, BackendColor)>,
}

impl Stamp {
    /// Records `text` in `style` with its top left corner at `pos` (pixels) on an image
    /// of `size` = (width, height) pixels: what `Text::new(text, pos, style)` draws on
    /// the image's root drawing area.
    pub fn record(
        text: &str,
        pos: (i32, i32),
        style: &TextStyle,
        size: (u32, u32),
    ) -> Result<Self, String> {
        let mut rec = Recorder {
            size,
            pixels: Vec::new(),
        };
        rec.draw_text(text, style, on_image(pos, size))
            .map_err(draw_err)?;
        Ok(Self { pixels: rec.pixels })
    }

    /// Blends the recorded pixels onto `area` (of the recorded size), in recorded order.
    pub fn draw(&self, area: &Area) -> Result<(), String> {
        for &(p, c) in &self.pixels {
            let (r, g, b) = c.rgb;
            area.draw_pixel(p, &RGBAColor(r, g, b, c.alpha))
                .map_err(draw_err)?;
        }
        Ok(())
    }

    /// Number of pixels blended.
    pub fn len(&self) -> usize {
        self.pixels.len()
    }

    /// Whether the line draws no pixel (empty or blank text).
    pub fn is_empty(&self) -> bool {
        self.pixels.is_empty()
    }
}

/// One glyph's coverage: pixel offsets from the glyph's pen position and opacity.
#[derive(Clone, Debug, Default)]
struct Coverage {
    /// Vertical offset of the glyph's box (pixels).
    y_shift: i32,
    /// (x, y, opacity 0 to 1) of every pixel the outline touches, in drawing order.
    pixels: Vec<(i32, i32, f32)>,
}

/// Black text in one font and size, drawn as plotters draws it on a root drawing area,
/// with the glyphs of printable ASCII rasterised once.
pub struct Glyphs {
    font: FontRef<'static>,
    size: f64,
    cache: HashMap<char, Option<Coverage>>,
}

impl Glyphs {
    /// The glyphs of the TrueType font `data` at `size` (pixels, as plotters' font size).
    pub fn new(data: &'static [u8], size: f64) -> Result<Self, String> {
        let font = FontRef::try_from_slice(data).map_err(|e| format!("animation font: {e}"))?;
        let mut g = Self {
            font,
            size,
            cache: HashMap::new(),
        };
        g.cache = (' '..='~').map(|c| (c, g.rasterise(c))).collect();
        Ok(g)
    }

    /// The coverage of `c` (None: no outline, e.g. a space).
    fn rasterise(&self, c: char) -> Option<Coverage> {
        let font = self.font.as_scaled(self.size as f32);
        let q = font.outline_glyph(font.scaled_glyph(c))?;
        let y_shift = ((self.size as f32) / 2.0 + q.px_bounds().min.y) as i32;
        let mut pixels = Vec::new();
        q.draw(|x, y, a| pixels.push((x as i32, y as i32, a)));
        Some(Coverage { y_shift, pixels })
    }

    /// Draws `text` in black with its top left corner at `pos` (pixels) on `area`:
    /// what `Text::new(text, pos, font.color(&BLACK))` draws there.
    pub fn draw(&self, area: &Area, text: &str, pos: (i32, i32)) -> Result<(), String> {
        let font = self.font.as_scaled(self.size as f32);
        let (w, h) = area.dim_in_pixel();
        let pos = on_image(pos, (w, h));
        let (w, h) = (w as i32, h as i32);
        let mut x_shift = 0f32;
        let mut prev = None;
        for c in text.chars() {
            if let Some(pc) = prev {
                x_shift += font.kern(font.glyph_id(pc), font.glyph_id(c));
            }
            prev = Some(c);
            let fresh;
            let glyph = match self.cache.get(&c) {
                Some(g) => g.as_ref(),
                None => {
                    fresh = self.rasterise(c);
                    fresh.as_ref()
                }
            };
            if let Some(g) = glyph {
                let dx = pos.0 + x_shift as i32;
                let dy = pos.1 + g.y_shift;
                for &(x, y, a) in &g.pixels {
                    let (x, y) = (x + dx, y + dy);
                    if x >= 0 && x < w && y >= 0 && y < h {
                        area.draw_pixel((x, y), &BLACK.mix(a as f64))
                            .map_err(draw_err)?;
                    }
                }
            }
            x_shift += font.h_advance(font.glyph_id(c));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::{ensure_font, FONT};
    use plotters::style::FontStyle;

    fn frame(size: (u32, u32), draw: impl Fn(&Area)) -> Vec<u8> {
        let mut rgb = vec![0u8; (size.0 * size.1 * 3) as usize];
        {
            let area = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            // A background that is not white everywhere, so blending shows.
            area.fill(&WHITE).unwrap();
            area.draw(&Rectangle::new(
                [(0, 0), (size.0 as i32 / 2, size.1 as i32)],
                RGBColor(0, 102, 204).filled(),
            ))
            .unwrap();
            draw(&area);
            area.present().unwrap();
        }
        rgb
    }

    #[test]
    fn a_stamp_draws_the_pixels_plotters_draws() {
        ensure_font();
        let size = (200, 60);
        let fonts = [
            (FONT, 14).into_font(),
            (FONT, 16).into_font().style(FontStyle::Bold),
        ];
        // Off the right and bottom edges, and left of the image (moved to the edge).
        let lines = [
            ("grey: rigid arm; yellow stripe: twist", (10, 8)),
            ("TFTFEL, 1 kg payload AVAWy", (3, 30)),
            ("clipped at the edge", (150, 50)),
            ("left of the image", (-4, 20)),
        ];
        for font in &fonts {
            for (text, pos) in lines {
                let style = font.color(&BLACK);
                let direct = frame(size, |a| {
                    a.draw(&Text::new(text.to_string(), pos, style.clone()))
                        .unwrap()
                });
                let stamp = Stamp::record(text, pos, &style, size).unwrap();
                assert!(stamp.len() > 20 * text.len() / 2, "{text}: {}", stamp.len());
                let stamped = frame(size, |a| stamp.draw(a).unwrap());
                assert!(direct == stamped, "{text} at {pos:?}: pixels differ");
                assert!(direct != frame(size, |_| ()), "{text}: nothing drawn");
            }
        }
    }

    #[test]
    fn glyphs_draw_the_pixels_plotters_draws() {
        ensure_font();
        let size = (220, 60);
        // A bold style keeps the regular font's data in plotters (the style is only
        // looked up when a font is made from a family name).
        let fonts = [
            (14.0, (FONT, 14).into_font()),
            (16.0, (FONT, 16).into_font().style(FontStyle::Bold)),
        ];
        // Kerning pairs (AV, Te, Wy), every digit, characters outside the cache, and
        // text starting left of the image (plotters moves it to the edge) and running
        // off the right and bottom edges.
        let lines = [
            ("t = 0.12 s  (played 2.5x faster)", (10, 8)),
            ("end-effector deviation 3.456 mm", (10, 30)),
            ("AVAWy Te 7890", (10, 20)),
            ("\u{e9}t\u{e9}", (10, 20)),
            ("plain text", (-4, 20)),
            ("clipped -0.001", (150, 50)),
        ];
        for (px, font) in &fonts {
            let glyphs = Glyphs::new(dejavu::sans::regular(), *px).unwrap();
            for (text, pos) in lines {
                let direct = frame(size, |a| {
                    a.draw(&Text::new(text.to_string(), pos, font.color(&BLACK)))
                        .unwrap()
                });
                let drawn = frame(size, |a| glyphs.draw(a, text, pos).unwrap());
                assert!(direct == drawn, "{text} at {pos:?}, {px} px: pixels differ");
                assert!(direct != frame(size, |_| ()), "{text}: nothing drawn");
            }
        }
    }
}
