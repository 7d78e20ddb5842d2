//! Draws one frame of a [`Scene`] into an RGB buffer with plotters: the rigid arm as a
//! faint ghost, each link as a thick polyline along its (magnified) deflected centre
//! line with a dark stripe on its side that turns with the twist, the joint-2 housing,
//! the payload box at its offset, and the time, exaggeration and end-effector deviation.
//!
//! Every colour drawn is one of the GIF palette's (see [`super::gif_out`]), so frames
//! quantize without error except for anti-aliased text, which is grey on white.

use plotters::prelude::*;

use super::camera::Camera;
use super::scene::{add, Frame, Scene, V3};
pub use super::text::{draw_err, Area};
use super::text::{Glyphs, Stamp};
use crate::plot::{ensure_font, FONT};

const LINK: [RGBColor; 2] = [RGBColor(0, 102, 204), RGBColor(204, 51, 0)];
const STRIPE: RGBColor = RGBColor(255, 255, 153);
const GHOST: RGBColor = RGBColor(221, 221, 221);
const HOUSING: RGBColor = RGBColor(102, 102, 102);
const BASE: RGBColor = RGBColor(153, 153, 153);
const BOX: [RGBColor; 3] = [
    RGBColor(0, 153, 51),
    RGBColor(0, 102, 51),
    RGBColor(51, 204, 102),
];

/// Tube widths of links 1 and 2 (pixels).
const WIDTH: [u32; 2] = [9, 7];

fn px(cam: &Camera, p: V3) -> (i32, i32) {
    let (x, y, _) = cam.project(p);
    (x.round() as i32, y.round() as i32)
}

fn polyline(area: &Area, pts: Vec<(i32, i32)>, c: RGBColor, w: u32) -> Result<(), String> {
    area.draw(&PathElement::new(pts, c.stroke_width(w)))
        .map_err(draw_err)
}

/// Draws frame `f` of `scene` on `area` (already sized) with camera `cam`; `overlay`
/// holds the static lines of text (for the size of `area`), `speed` is the playback
/// speed-up (1 = real time).
pub fn draw_frame(
    area: &Area,
    scene: &Scene,
    cam: &Camera,
    f: &Frame,
    overlay: &Overlay,
    speed: f64,
) -> Result<(), String> {
    ensure_font();
    area.fill(&WHITE).map_err(draw_err)?;
    let x = scene.exaggeration;
    // The pedestal under joint 1.
    let (bx, by) = px(cam, [0.0; 3]);
    area.draw(&Polygon::new(
        vec![(bx, by), (bx - 12, by + 26), (bx + 12, by + 26)],
        BASE.filled(),
    ))
    .map_err(draw_err)?;
    // The rigid arm at the same joint angles.
    for l in &f.links {
        let pts = l.rigid.iter().map(|p| px(cam, *p)).collect();
        polyline(area, pts, GHOST, 7)?;
    }
    let radius = |link: usize| 0.5 * WIDTH[link] as f64 / cam.pixels_per_metre;
    for (i, l) in f.links.iter().enumerate() {
        let n = l.rigid.len();
        let pts = (0..n).map(|k| px(cam, l.point(k, x))).collect();
        polyline(area, pts, LINK[i], WIDTH[i])?;
        let stripe = (0..n)
            .map(|k| px(cam, add(l.point(k, x), 0.6 * radius(i), l.stripe_dir(k, x))))
            .collect();
        polyline(area, stripe, STRIPE, 2)?;
        let joint = px(cam, l.point(0, x));
        let r = if i == 0 { 8 } else { 9 };
        area.draw(&Circle::new(joint, r, HOUSING.filled()))
            .map_err(draw_err)?;
    }
    // The payload: a stem from the tip to the box centre, then the box's visible faces.
    let tip = f.links[1].point(f.links[1].rigid.len() - 1, x);
    let centre = add(f.payload_rigid, x, f.payload_elastic);
    polyline(area, vec![px(cam, tip), px(cam, centre)], HOUSING, 3)?;
    let h = scene.payload_half;
    let a = f.payload_axes;
    let mut faces = Vec::new();
    for j in 0..3 {
        for s in [-1.0, 1.0] {
            let n = a[j].map(|c| s * c);
            let fc = add(centre, s * h[j], a[j]);
            if !cam.faces(fc, n) {
                continue;
            }
            let (u, w) = ((j + 1) % 3, (j + 2) % 3);
            let corner = |su: f64, sw: f64| px(cam, add(add(fc, su * h[u], a[u]), sw * h[w], a[w]));
            let quad = vec![
                corner(-1.0, -1.0),
                corner(1.0, -1.0),
                corner(1.0, 1.0),
                corner(-1.0, 1.0),
            ];
            faces.push((cam.depth(fc), j, quad));
        }
    }
    faces.sort_by(|p, q| q.0.total_cmp(&p.0));
    for (_, j, quad) in faces {
        area.draw(&Polygon::new(quad.clone(), BOX[j].filled()))
            .map_err(draw_err)?;
        let mut edge = quad;
        edge.push(edge[0]);
        polyline(area, edge, RGBColor(0, 51, 0), 1)?;
    }
    // Text: the two lines that change, the three that do not from `overlay`, in the
    // order they were always drawn (blending makes the order matter where they touch).
    let mut clock = format!("t = {:.2} s", f.t);
    if speed > 1.0 {
        clock += &format!("  (played {speed:.3}x faster)").replace(".000x", "x");
    }
    overlay.clock.draw(area, &clock, (10, 8))?;
    overlay.deflections.draw(area)?;
    let deviation = format!("end-effector deviation {:.3} mm", 1e3 * f.ee_dev);
    overlay.regular.draw(area, &deviation, (10, 48))?;
    overlay.label.draw(area)?;
    overlay.legend.draw(area)
}

/// The text of the frames of an animation: the lines that are the same in every frame
/// rasterised once ([`Stamp`]: the exaggeration, the run's label and the legend) and
/// the two fonts of the lines that change ([`Glyphs`]).
pub struct Overlay {
    deflections: Stamp,
    label: Stamp,
    legend: Stamp,
    /// The clock's font, 16 px. It was always asked for in bold, but plotters keeps
    /// the regular face's data when a style is set on a font (`FontDesc::style`), so
    /// the frames show it regular; so does this, to keep every frame as it was.
    clock: Glyphs,
    /// The other lines' font (14 px).
    regular: Glyphs,
}

impl Overlay {
    /// The text of the frames of `scene` with the run's one-line `label`, on images of
    /// `size` = (width, height) pixels.
    pub fn new(scene: &Scene, label: &str, size: (u32, u32)) -> Result<Self, String> {
        ensure_font();
        let style = (FONT, 14).into_font().color(&BLACK);
        let line = |s: &str, y: i32| Stamp::record(s, (10, y), &style, size);
        let hgt = size.1 as i32;
        Ok(Self {
            deflections: line(
                &format!("elastic deflections drawn x{}", scene.exaggeration),
                30,
            )?,
            label: line(label, hgt - 42)?,
            legend: line("grey: rigid arm; yellow stripe: twist", hgt - 22)?,
            clock: Glyphs::new(dejavu::sans::regular(), 16.0)?,
            regular: Glyphs::new(dejavu::sans::regular(), 14.0)?,
        })
    }
}
