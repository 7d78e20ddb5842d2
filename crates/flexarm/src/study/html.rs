//! `report.html`: the study's `report.md` as one HTML page (rendered by pulldown-cmark,
//! a maintained CommonMark parser, with its table extension), verdicts coloured, the
//! figures referenced from the same `figures/` folder, and the interactive viewer of one
//! showcase run embedded, so the page opens from the file system with no network.

use std::path::Path;

use pulldown_cmark::{html, Options, Parser};

use super::runner::Case;
use crate::animation::{run_label, run_scene};
use crate::error::CliError;
use crate::run::prepare;
use crate::scenario;
use crate::viewer;

/// Name of the HTML report in a study folder.
pub const REPORT_HTML: &str = "report.html";

const STYLE: &str = "body{max-width:1250px;margin:16px auto;padding:0 16px;line-height:1.45}\
img{max-width:100%;height:auto}table{border-collapse:collapse;margin:8px 0}\
td,th{border:1px solid #bbb;padding:3px 8px;vertical-align:top}th{background:#f2f2f2}\
code{background:#f5f5f5;padding:0 3px}\
td.verdict-agrees{background:#d8f0d8;color:#145214;font-weight:bold}\
td.verdict-partly{background:#fbefc9;color:#6b5000;font-weight:bold}\
td.verdict-disagrees{background:#f6d3d0;color:#7a1710;font-weight:bold}\
td.verdict-undecided{background:#e6e6e6;color:#333;font-weight:bold}\n";

/// The markdown as HTML body text, verdict cells marked with a class.
pub fn markdown_to_html(md: &str) -> String {
    let mut out = String::with_capacity(md.len() * 3 / 2);
    html::push_html(&mut out, Parser::new_ext(md, Options::ENABLE_TABLES));
    for (word, class) in [
        ("agrees", "agrees"),
        ("partly", "partly"),
        ("disagrees", "disagrees"),
        ("not decided here", "undecided"),
    ] {
        out = out.replace(
            &format!("<td>{word}</td>"),
            &format!("<td class=\"verdict-{class}\">{word}</td>"),
        );
    }
    out
}

/// The whole page: `body_md` rendered, with `viewer_section` (HTML) inserted before the
/// heading that starts with `before` (or at the end).
pub fn page(title: &str, body_md: &str, viewer_section: &str, before: &str) -> String {
    let body = markdown_to_html(body_md);
    let mark = format!("<h2>{before}");
    let body = match body.find(&mark) {
        Some(i) => format!("{}{viewer_section}{}", &body[..i], &body[i..]),
        None => body + viewer_section,
    };
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n<style>\n{STYLE}</style>\n{}</head>\n<body>\n{body}{}</body>\n</html>\n",
        viewer::head(),
        viewer::script()
    )
}

/// Runs `case` again (in memory) for its viewer and writes `dir/report.html` from
/// `report_md`, the viewer inserted before the section headed `before`.
pub fn write(
    dir: &Path,
    title: &str,
    report_md: &str,
    case: &Case,
    before: &str,
) -> Result<(), CliError> {
    let loaded = scenario::load(None, &case.sets)?;
    let o = prepare(loaded)?.simulate(true)?;
    let model = &o.prepared.resolved.model;
    let scene = run_scene(model, &o.result);
    let label = run_label(model);
    let data = viewer::data_json(
        &format!("{label} (case {})", case.name),
        &scene,
        &o.result.samples,
    );
    let section = format!(
        "<h2>The {label} run, interactive</h2>\n<p>Case <code>{}</code> (scenario \
         <code>scenarios/{}.toml</code>): play, scrub the time slider or click a plot; drag \
         to orbit, scroll to zoom. Elastic deflections are drawn magnified (factor shown).</p>\n{}",
        case.name,
        case.name,
        viewer::fragment(&data)
    );
    let path = dir.join(REPORT_HTML);
    std::fs::write(&path, page(title, report_md, &section, before))
        .map_err(|e| CliError::failure(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_are_coloured_and_the_viewer_goes_before_its_section() {
        let md = "# T\n\n## 1. A\n\n| claim | verdict |\n|---|---|\n| x | agrees |\n| y | disagrees |\n\n## 2. B\n\ntext\n";
        let p = page("T", md, "<div id=\"v\"></div>", "2. ");
        assert!(p.contains("<td class=\"verdict-agrees\">agrees</td>"));
        assert!(p.contains("<td class=\"verdict-disagrees\">disagrees</td>"));
        let (v, b) = (p.find("id=\"v\"").unwrap(), p.find("<h2>2. B").unwrap());
        assert!(v < b && p.find("<h2>1. A").unwrap() < v);
    }
}
