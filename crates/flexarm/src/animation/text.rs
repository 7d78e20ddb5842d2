//! Lines of text rasterised once and stamped into every frame of the animation.
//!
//! Three of the five lines of an animation frame (the exaggeration, the run's label and
//! the legend) are the same in every frame, yet drawing text with plotters rasterises
//! every glyph outline anew each time. [`Stamp::record`] asks plotters to draw a line
//! once on a [`Recorder`], a backend that only notes each pixel plotters would blend
//! and with which colour and opacity; [`Stamp::draw`] replays those pixels onto a
//! frame in the same order through the frame's own backend. The frame therefore gets
//! exactly the pixels a direct `Text` draw would give, whatever lies under the text
//! (the blending still happens on the frame), at the cost of a few thousand pixel
//! writes instead of a glyph rasterisation per character.

use plotters::prelude::*;
use plotters::style::TextStyle;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};

use super::render::{draw_err, Area};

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
    /// of `size` = (width, height) pixels: what `Text::new(text, pos, style)` draws.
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
        rec.draw_text(text, style, pos).map_err(draw_err)?;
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
        // The last one runs off the image's right and bottom edges.
        let lines = [
            ("grey: rigid arm; yellow stripe: twist", (10, 8)),
            ("TFTFEL, 1 kg payload AVAWy", (3, 30)),
            ("clipped at the edge", (150, 50)),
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
}
