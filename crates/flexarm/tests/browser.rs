//! The animation and the viewer of a real run, checked in headless Chromium (Debian's
//! `chromium`, installed by `scripts/setup-test-env.sh`; software rendering): the page
//! opens from `file://` with no console error, says it has drawn, its arm canvas is not
//! blank, two slider positions differ where the arm is, and the plots' cursor moves with
//! the time. Chromium is driven through its command line (`--screenshot`, `--dump-dom`,
//! `--virtual-time-budget`) and URL hash parameters the page reads, which needs no
//! browser-automation crate and no browser download. The GIF is decoded with the `gif`
//! crate: frame count, size, and frames that differ.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command as Process;
use std::sync::OnceLock;

use assert_cmd::Command;
use tempfile::TempDir;

/// The run every test here looks at (2 s simulated: the move and some ringing).
fn run_dir() -> &'static Path {
    static DIR: OnceLock<TempDir> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = TempDir::new().unwrap();
        let o = Command::cargo_bin("flexarm")
            .unwrap()
            .args(["run", "--quiet", "--set", "simulation.end_time=2", "--out"])
            .arg(dir.path().join("run"))
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        dir
    })
    .path()
}

fn chromium() -> PathBuf {
    let p = std::env::var_os("FLEXARM_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    assert!(
        p.exists(),
        "{} not found: run scripts/setup-test-env.sh (installs Debian's chromium) or set FLEXARM_CHROMIUM",
        p.display()
    );
    p
}

/// Runs headless Chromium on `url` with `extra` arguments; returns (stdout, stderr).
fn browse(url: &str, extra: &[String]) -> (String, String) {
    let profile = TempDir::new().unwrap();
    let o = Process::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
            "--disable-sync",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1300,1000",
            "--virtual-time-budget=3000",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("start chromium");
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    );
    assert!(o.status.success(), "chromium failed: {err}");
    (out, err)
}

fn url(file: &Path, hash: &str) -> String {
    format!("file://{}#{hash}", file.display())
}

/// The page's DOM after its scripts ran.
fn dom(file: &Path, hash: &str) -> String {
    let (out, err) = browse(&url(file, hash), &["--dump-dom".into()]);
    assert!(
        !err.contains("Uncaught") && !err.contains(":ERROR:CONSOLE"),
        "console error: {err}"
    );
    assert!(
        !out.contains("data-errors="),
        "page reported errors: {out:.2000}"
    );
    out
}

/// Value of attribute `name` on the first element that has it.
fn attr(dom: &str, name: &str) -> Option<String> {
    let key = format!("{name}=\"");
    let i = dom.find(&key)? + key.len();
    Some(dom[i..i + dom[i..].find('"')?].to_string())
}

/// RGB pixels and width of a screenshot of `file` at `hash`.
fn screenshot(file: &Path, hash: &str, name: &str) -> (Vec<u8>, usize) {
    let shot = file.with_file_name(name);
    browse(
        &url(file, hash),
        &[format!("--screenshot={}", shot.display())],
    );
    let dec = png::Decoder::new(fs::File::open(&shot).unwrap());
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let rgb = buf[..info.buffer_size()]
        .chunks_exact(ch)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (rgb, info.width as usize)
}

/// Number of pixels in the rectangle `[x0, x1) x [y0, y1)` where `f(a, b)` holds.
fn count(
    a: &[u8],
    b: &[u8],
    w: usize,
    r: (usize, usize, usize, usize),
    f: impl Fn(&[u8], &[u8]) -> bool,
) -> usize {
    let mut n = 0;
    for y in r.2..r.3 {
        for x in r.0..r.1 {
            let i = 3 * (y * w + x);
            n += usize::from(f(&a[i..i + 3], &b[i..i + 3]));
        }
    }
    n
}

#[test]
fn viewer_draws_moves_with_the_slider_and_its_cursor_follows() {
    let page = run_dir().join("run/view.html");
    let html = fs::read_to_string(&page).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "no network"
    );
    let early = dom(&page, "t=0.4&paused=1");
    let late = dom(&page, "t=1.6&paused=1");
    for d in [&early, &late] {
        assert_eq!(attr(d, "data-viewer-ready").as_deref(), Some("1"));
        let drawn: u32 = attr(d, "data-frames-drawn").unwrap().parse().unwrap();
        assert!(drawn >= 1);
    }
    assert_eq!(attr(&early, "data-time").as_deref(), Some("0.4000"));
    assert_eq!(attr(&late, "data-time").as_deref(), Some("1.6000"));
    let cx = |d: &str| attr(d, "data-cursor-x").unwrap().parse::<f64>().unwrap();
    assert!(
        cx(&late) > cx(&early) + 100.0,
        "cursor {} -> {}",
        cx(&early),
        cx(&late)
    );
    // (Whether playback advances is not checked: headless Chromium's animation frames
    // under virtual time depend on the machine's load.)
    let (a, w) = screenshot(&page, "t=0.4&paused=1", "early.png");
    let (b, _) = screenshot(&page, "t=1.6&paused=1", "late.png");
    assert_eq!(a.len(), b.len());
    // The arm canvas is the 640 x 480 box at the left under the title.
    let arm = (20, 650, 90, 560);
    let ink = count(&a, &a, w, arm, |p, _| p.iter().any(|&c| c < 200));
    assert!(ink > 3000, "arm canvas nearly blank: {ink} dark pixels");
    let moved = count(&a, &b, w, arm, |p, q| p != q);
    assert!(
        moved > 2000,
        "arm did not move between t = 0.4 and 1.6 s: {moved} pixels"
    );
    // The plots (right of the arm) differ only where the cursor moved: a few columns.
    let plots = (680, 1260, 60, 720);
    let cursor = count(&a, &b, w, plots, |p, q| p != q);
    assert!(
        cursor > 200 && cursor < 20_000,
        "plot pixels changed: {cursor}"
    );
    let keep = std::env::var_os("FLEXARM_KEEP_SCREENSHOTS").map(PathBuf::from);
    if let Some(k) = keep {
        for n in ["early.png", "late.png"] {
            fs::copy(run_dir().join("run").join(n), k.join(n)).unwrap();
        }
    }
}

#[test]
fn gif_has_the_expected_frames_and_they_differ() {
    let file = fs::File::open(run_dir().join("run/plots/arm.gif")).unwrap();
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(file).unwrap();
    let (w, h) = (dec.width() as usize, dec.height() as usize);
    assert_eq!((w, h), (480, 360));
    // Compose the frames (each stores the rectangle that changed).
    let mut canvas = vec![0u8; w * h * 4];
    let mut frames = Vec::new();
    while let Some(f) = dec.read_next_frame().unwrap() {
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let s = 4 * (y * f.width as usize + x);
                let d = 4 * ((y + f.top as usize) * w + x + f.left as usize);
                canvas[d..d + 4].copy_from_slice(&f.buffer[s..s + 4]);
            }
        }
        assert_eq!(f.delay, 4, "25 frames per second");
        frames.push(canvas.clone());
    }
    // 2 s at 25 frames per second, both ends included.
    assert_eq!(frames.len(), 51);
    let diff = |a: &[u8], b: &[u8]| a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count();
    assert!(
        diff(&frames[0], &frames[25]) > 2000,
        "the arm moved during the move"
    );
    assert!(
        diff(&frames[10], &frames[11]) > 50,
        "consecutive frames differ"
    );
    let white = frames[0]
        .chunks(4)
        .filter(|p| p[..3] == [255, 255, 255])
        .count();
    assert!(
        white > w * h / 2 && white < w * h * 99 / 100,
        "mostly background, not blank"
    );
}

#[test]
fn study_report_opens_with_its_viewer_and_coloured_verdicts() {
    let dir = TempDir::new().unwrap();
    let o = Command::cargo_bin("flexarm")
        .unwrap()
        .args(["study", "thesis", "--quick", "--quiet", "--out"])
        .arg(dir.path().join("study"))
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let page = dir.path().join("study/report.html");
    let html = fs::read_to_string(&page).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "no network"
    );
    assert!(
        html.contains("class=\"verdict-agrees\""),
        "coloured verdicts"
    );
    assert!(
        html.contains("14 kg payload"),
        "the 14 kg eccentric run is embedded"
    );
    // Every figure the page shows exists next to it.
    for part in html.split("<img src=\"").skip(1) {
        let file = &part[..part.find('"').unwrap()];
        assert!(dir.path().join("study").join(file).is_file(), "{file}");
    }
    let d = dom(&page, "t=1&paused=1");
    assert_eq!(attr(&d, "data-viewer-ready").as_deref(), Some("1"));
    assert_eq!(attr(&d, "data-time").as_deref(), Some("1.0000"));
    assert!(d.contains("<h2>3. TFTFEL with eccentric payloads"));
}
