//! `plots/arm.gif`: the frames of a [`Scene`] drawn in parallel (rayon), mapped onto a
//! fixed 256-colour palette (a 6 x 6 x 6 colour cube and 40 greys, which holds every
//! colour [`super::render`] draws) and encoded by the `gif` crate. Each frame after the
//! first stores only the rectangle that changed, which keeps the file small; the frames'
//! LZW compression also runs in parallel, only the writing in order is sequential.

use std::borrow::Cow;
use std::io::Write;

use gif::{DisposalMethod, Encoder, Frame as GifFrame, Repeat};
use plotters::prelude::*;
use rayon::prelude::*;

use super::camera::Camera;
use super::render::{draw_err, draw_frame, Overlay};
use super::scene::Scene;

/// Image size of the animation (pixels).
pub const SIZE: (u32, u32) = (480, 360);

/// Playback rate of the GIF (frames per second of playback).
pub const GIF_FPS: f64 = 25.0;

/// Longest simulated time played at real time (s); longer runs play faster.
pub const REAL_TIME_LIMIT: f64 = 20.0;

const GREYS: usize = 40;

/// The palette: index `36 r + 6 g + b` is the cube colour (51 r, 51 g, 51 b), indices
/// 216 to 255 are greys from black to white.
pub fn palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(768);
    for r in 0..6u8 {
        for g in 0..6u8 {
            for b in 0..6u8 {
                p.extend([51 * r, 51 * g, 51 * b]);
            }
        }
    }
    for k in 0..GREYS {
        let v = (k * 255 / (GREYS - 1)) as u8;
        p.extend([v, v, v]);
    }
    p
}

/// Palette index nearest to an RGB colour (cube for colours, grey ramp for greys).
pub fn index_of(r: u8, g: u8, b: u8) -> u8 {
    if r == g && g == b {
        return grey_index(r);
    }
    36 * level(r) + 6 * level(g) + level(b)
}

/// Nearest of the cube's six levels (0 to 5) to a channel value.
fn level(c: u8) -> u8 {
    ((c as u16 + 25) / 51) as u8
}

/// Palette index of the grey nearest to (v, v, v).
fn grey_index(v: u8) -> u8 {
    216 + ((v as usize * (GREYS - 1) + 127) / 255) as u8
}

/// Playback speed-up for a run of `duration` simulated seconds.
pub fn speed_for(duration: f64) -> f64 {
    if duration > REAL_TIME_LIMIT {
        duration / REAL_TIME_LIMIT
    } else {
        1.0
    }
}

/// Frames per simulated second for a run of `duration` s.
pub fn scene_fps(duration: f64) -> f64 {
    GIF_FPS / speed_for(duration)
}

/// [`index_of`] as tables: per-channel cube offsets and the grey ramp, so mapping a
/// frame costs a few lookups per pixel instead of divisions.
struct Quantizer {
    red: [u8; 256],
    green: [u8; 256],
    blue: [u8; 256],
    grey: [u8; 256],
}

impl Quantizer {
    fn new() -> Self {
        let mut q = Self {
            red: [0; 256],
            green: [0; 256],
            blue: [0; 256],
            grey: [0; 256],
        };
        for c in 0..=255u8 {
            let i = c as usize;
            q.red[i] = 36 * level(c);
            q.green[i] = 6 * level(c);
            q.blue[i] = level(c);
            q.grey[i] = grey_index(c);
        }
        q
    }

    fn one(&self, c: &[u8]) -> u8 {
        let (r, g, b) = (c[0], c[1], c[2]);
        if r == g && g == b {
            self.grey[r as usize]
        } else {
            self.red[r as usize] + self.green[g as usize] + self.blue[b as usize]
        }
    }

    /// The palette index of every RGB pixel of `rgb`. Most of a frame is white
    /// background: the output starts white and only the groups of four pixels that
    /// are not all white are mapped.
    fn map(&self, rgb: &[u8]) -> Vec<u8> {
        let n = rgb.len() / 3;
        let mut out = vec![self.grey[255]; n];
        let whole = n / 4 * 4;
        for (o, q) in out[..whole]
            .chunks_exact_mut(4)
            .zip(rgb[..3 * whole].chunks_exact(12))
        {
            let head = u64::from_ne_bytes(q[..8].try_into().unwrap_or([0; 8]));
            let tail = u32::from_ne_bytes(q[8..].try_into().unwrap_or([0; 4]));
            if head != u64::MAX || tail != u32::MAX {
                for (o, c) in o.iter_mut().zip(q.chunks_exact(3)) {
                    *o = self.one(c);
                }
            }
        }
        for (o, c) in out[whole..]
            .iter_mut()
            .zip(rgb[3 * whole..].chunks_exact(3))
        {
            *o = self.one(c);
        }
        out
    }
}

/// Frame `k` drawn into `rgb` (an RGB buffer of [`SIZE`], reused between frames: the
/// frame fills it first) and mapped onto the palette.
fn render_indexed(
    rgb: &mut [u8],
    scene: &Scene,
    cam: &Camera,
    k: usize,
    overlay: &Overlay,
    speed: f64,
    quantizer: &Quantizer,
) -> Result<Vec<u8>, String> {
    {
        let area = BitMapBackend::with_buffer(rgb, SIZE).into_drawing_area();
        draw_frame(&area, scene, cam, &scene.frames[k], overlay, speed)?;
        area.present().map_err(draw_err)?;
    }
    Ok(quantizer.map(rgb))
}

/// Bounding rectangle `(left, top, width, height)` of the pixels where `a` and `b`
/// differ; a single pixel when they are equal.
fn changed(a: &[u8], b: &[u8], w: usize) -> (usize, usize, usize, usize) {
    let h = a.len() / w;
    let (mut x0, mut x1, mut y0, mut y1) = (w, 0, h, 0);
    for y in 0..h {
        let (ra, rb) = (&a[y * w..(y + 1) * w], &b[y * w..(y + 1) * w]);
        if ra == rb {
            continue;
        }
        let first = ra.iter().zip(rb).position(|(p, q)| p != q).unwrap_or(0);
        let last = w
            - 1
            - ra.iter()
                .rev()
                .zip(rb.iter().rev())
                .position(|(p, q)| p != q)
                .unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        (0, 0, 1, 1)
    } else {
        (x0, y0, x1 - x0 + 1, y1 - y0 + 1)
    }
}

/// Frame `k` of the indexed `frames` as a GIF frame, LZW-compressed: the whole image
/// for the first, the rectangle that changed since the previous one after that.
fn encoded_frame(frames: &[Vec<u8>], k: usize, delay: u16) -> GifFrame<'static> {
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let buf = &frames[k];
    let (left, top, fw, fh) = if k == 0 {
        (0, 0, w, h)
    } else {
        changed(&frames[k - 1], buf, w)
    };
    let mut sub = Vec::with_capacity(fw * fh);
    for y in top..top + fh {
        sub.extend_from_slice(&buf[y * w + left..y * w + left + fw]);
    }
    let mut frame = GifFrame {
        left: left as u16,
        top: top as u16,
        width: fw as u16,
        height: fh as u16,
        delay,
        dispose: DisposalMethod::Keep,
        buffer: Cow::Owned(sub),
        ..GifFrame::default()
    };
    frame.make_lzw_pre_encoded();
    frame
}

/// Encodes the animation of `scene` (one line `label` under it, played `speed` times
/// faster than real time) as a looping GIF into `out`.
///
/// The frames are drawn, compared with their predecessors and compressed in parallel
/// (rayon); only writing them out in order is sequential.
pub fn write_gif(out: impl Write, scene: &Scene, label: &str, speed: f64) -> Result<(), String> {
    if scene.frames.is_empty() {
        return Err("animation: no sample to draw".into());
    }
    let cam = Camera::fit(scene, SIZE, 64.0);
    let overlay = Overlay::new(scene, label, SIZE)?;
    let quantizer = Quantizer::new();
    let frames: Vec<Vec<u8>> = (0..scene.frames.len())
        .into_par_iter()
        .map_init(
            || vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize],
            |rgb, k| render_indexed(rgb, scene, &cam, k, &overlay, speed, &quantizer),
        )
        .collect::<Result<_, _>>()?;
    let delay = (100.0 / GIF_FPS).round() as u16;
    let encoded: Vec<GifFrame> = (0..frames.len())
        .into_par_iter()
        .map(|k| encoded_frame(&frames, k, delay))
        .collect();
    drop(frames);
    let gif_err = |e: gif::EncodingError| format!("animation: {e}");
    let mut enc = Encoder::new(out, SIZE.0 as u16, SIZE.1 as u16, &palette()).map_err(gif_err)?;
    enc.set_repeat(Repeat::Infinite).map_err(gif_err)?;
    for frame in &encoded {
        enc.write_lzw_pre_encoded_frame(frame).map_err(gif_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_holds_the_cube_and_greys_exactly() {
        let p = palette();
        assert_eq!(p.len(), 768);
        for (r, g, b) in [(0, 102, 204), (204, 51, 0), (255, 255, 153), (0, 0, 0)] {
            let i = index_of(r, g, b) as usize;
            assert_eq!(&p[3 * i..3 * i + 3], &[r, g, b]);
        }
        let white = index_of(255, 255, 255) as usize;
        assert_eq!(&p[3 * white..3 * white + 3], &[255, 255, 255]);
        let grey = index_of(128, 128, 128) as usize;
        assert!((p[3 * grey] as i32 - 128).abs() <= 4);
    }

    #[test]
    fn the_changed_rectangle_bounds_the_differences() {
        let a = vec![0u8; 20];
        let mut b = a.clone();
        b[7] = 1; // (x 2, y 1)
        b[19] = 1; // (x 4, y 3)
        assert_eq!(changed(&a, &b, 5), (2, 1, 3, 3));
        assert_eq!(changed(&a, &a, 5), (0, 0, 1, 1));
    }

    #[test]
    fn the_tables_map_every_colour_as_index_of() {
        let q = Quantizer::new();
        let mut rgb = Vec::with_capacity(3 * 256 * 256);
        for r in 0..=255u8 {
            rgb.clear();
            for g in 0..=255u8 {
                for b in 0..=255u8 {
                    rgb.extend([r, g, b]);
                }
            }
            let mapped = q.map(&rgb);
            for (c, i) in rgb.chunks_exact(3).zip(mapped) {
                assert_eq!(i, index_of(c[0], c[1], c[2]), "colour {c:?}");
            }
        }
        // White runs (taken four pixels at a time) broken by single other pixels, and a
        // length that is not a multiple of four pixels.
        let mut rgb = vec![255u8; 3 * 1001];
        for (k, p) in [3usize, 4, 7, 8, 400, 1000].into_iter().enumerate() {
            rgb[3 * p + k % 3] = 17 * k as u8;
        }
        let mapped = q.map(&rgb);
        assert_eq!(mapped.len(), 1001);
        for (c, i) in rgb.chunks_exact(3).zip(mapped) {
            assert_eq!(i, index_of(c[0], c[1], c[2]), "colour {c:?}");
        }
    }
}
