//! Issue 15, "figures fit for a paper": every figure of `glidefish reproduce figures` (at
//! `--resolution quick`), checked in its SVG as the converters read it (usvg with the embedded
//! font, the tree resvg renders to PNG and svg2pdf converts to PDF):
//!
//! - sized in points, drawn in quarter points (viewBox 4× the size in pt);
//! - no text smaller than 7 pt, and no text outside the canvas;
//! - every series line (a palette colour) at least 1.5 pt wide;
//! - it renders to a PNG that is not blank.
//!
//! - no axis label, legend or title is a raw column key (`m0_kg`, `theta_deg`).
//!
//! The same checks run on the figures of the other commands: a bifurcation diagram
//! (`continue`), a regime map (`heading sweep`), the mission figures (`mission run`) and a
//! sweep (`sweep spiral`); and `--figure-width` is checked on commands other than `simulate`.
//!
//! That a series keeps its colour across panels is checked on the figure description
//! (`render::lines::series_looks`, unit test `a_series_keeps_its_colour_across_panels`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

use svg2pdf::usvg;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glidefish-figure-style-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn options() -> usvg::Options<'static> {
    let mut db = usvg::fontdb::Database::new();
    db.load_font_data(include_bytes!("../assets/DejaVuSans.ttf").to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    usvg::Options { fontdb: Arc::new(db), ..usvg::Options::default() }
}

/// The value of `attr="…"` in `tag` (an element's text).
fn attr<'a>(tag: &'a str, attr: &str) -> Option<&'a str> {
    let key = format!(" {attr}=\"");
    let i = tag.find(&key)? + key.len();
    Some(&tag[i..i + tag[i..].find('"')?])
}

/// The Okabe–Ito series colours as plotters writes them.
const SERIES: [&str; 6] = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"];

/// Text, line and canvas checks of one SVG; the list of what is wrong.
fn check(name: &str, svg: &str, opt: &usvg::Options) -> Vec<String> {
    let mut bad = Vec::new();
    let head = &svg[svg.find("<svg").expect("an <svg> element")..];
    let head = &head[..head.find('>').unwrap()];
    let w_pt: f64 = attr(head, "width").and_then(|w| w.strip_suffix("pt")).and_then(|w| w.parse().ok()).unwrap_or(f64::NAN);
    let view: Vec<f64> = attr(head, "viewBox").unwrap_or("").split(' ').filter_map(|v| v.parse().ok()).collect();
    // 0.01 units per pt: the size in pt is written to two decimals
    let units_per_pt = view.get(2).copied().unwrap_or(f64::NAN) / w_pt;
    if !((units_per_pt - 4.0).abs() < 0.01) {
        bad.push(format!("{name}: {units_per_pt} drawing units per pt (expected a viewBox 4× the size in pt)"));
        return bad;
    }
    for (k, _) in svg.match_indices("<text") {
        let tag = &svg[k..k + svg[k..].find('>').unwrap()];
        let size: f64 = attr(tag, "font-size").and_then(|s| s.parse().ok()).unwrap_or(0.0);
        let body = &svg[k + tag.len() + 1..];
        let body = &body[..body.find("</text>").unwrap_or(0)];
        // 1e-6 pt: plotters writes the size as size/1.24, a float that may come out 27.999999…
        if size / units_per_pt < 7.0 - 1e-6 && !body.trim().is_empty() {
            bad.push(format!("{name}: text {body:?} at {:.2} pt", size / units_per_pt));
        }
    }
    for (k, _) in svg.match_indices("<polyline") {
        let tag = &svg[k..k + svg[k..].find('>').unwrap()];
        let stroke = attr(tag, "stroke").unwrap_or("");
        let width: f64 = attr(tag, "stroke-width").and_then(|s| s.parse().ok()).unwrap_or(0.0);
        if SERIES.iter().any(|c| c.eq_ignore_ascii_case(stroke)) && width / units_per_pt < 1.5 - 1e-9 {
            bad.push(format!("{name}: a {stroke} line {:.2} pt wide", width / units_per_pt));
        }
    }
    for (k, _) in svg.match_indices("<text") {
        let tag = &svg[k..k + svg[k..].find('>').unwrap()];
        let body = &svg[k + tag.len() + 1..];
        let body = body[..body.find("</text>").unwrap_or(0)].trim();
        if let Some(key) = raw_key(body) {
            bad.push(format!("{name}: text {body:?} shows the column key {key:?}, not a symbol with its unit"));
        }
    }
    let tree = match usvg::Tree::from_str(svg, opt) {
        Ok(t) => t,
        Err(e) => return vec![format!("{name}: does not parse: {e}")],
    };
    let (w, h) = (tree.size().width(), tree.size().height());
    fn texts(g: &usvg::Group, out: &mut Vec<usvg::Rect>) {
        for n in g.children() {
            match n {
                usvg::Node::Group(g) => texts(g, out),
                usvg::Node::Text(t) => out.push(t.abs_bounding_box()),
                _ => {}
            }
        }
    }
    let mut boxes = Vec::new();
    texts(tree.root(), &mut boxes);
    if boxes.is_empty() {
        bad.push(format!("{name}: no text at all"));
    }
    // 0.5 px (of 96 to the inch): the glyph outlines' rounding, far below a letter
    for b in boxes {
        if b.left() < -0.5 || b.top() < -0.5 || b.right() > w + 0.5 || b.bottom() > h + 0.5 {
            bad.push(format!("{name}: text at ({:.1}, {:.1})–({:.1}, {:.1}) leaves the {w:.0} × {h:.0} canvas", b.left(), b.top(), b.right(), b.bottom()));
        }
    }
    // it renders (at 1 px per CSS px: the check is that something is drawn, not how finely)
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w.ceil() as u32, h.ceil() as u32).unwrap();
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let inked = pixmap.pixels().iter().filter(|p| p.red() < 200 || p.green() < 200 || p.blue() < 200).count();
    if inked * 100 < pixmap.pixels().len() {
        bad.push(format!("{name}: the PNG is nearly blank ({inked} inked pixels)"));
    }
    bad
}

/// Unit suffixes of column keys (docs/output-conventions.md).
const KEY_UNITS: [&str; 12] = ["kg", "g", "m", "cm", "s", "deg", "rad", "rad_s", "m_s", "per_m", "kg_m", "ug_L"];

/// The first word of `text` that is a column key: a snake_case word ending in a unit suffix
/// (`m0_kg`, `theta_deg`, `w3_rad_s`, `chlorophyll_ug_L`).
fn raw_key(text: &str) -> Option<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).find(|w| {
        KEY_UNITS.iter().any(|u| w.strip_suffix(u).and_then(|n| n.strip_suffix('_')).is_some_and(|n| !n.is_empty() && n.chars().next().is_some_and(|c| c.is_ascii_alphabetic())))
    })
}

#[test]
fn raw_keys_are_recognised() {
    for k in ["m0_kg", "r_p1_m", "tail_deg", "w3_rad_s", "V_m_s", "chlorophyll_ug_L", "R against m0_kg"] {
        assert!(raw_key(k).is_some(), "{k}");
    }
    for t in ["m₀ (g)", "r_p1 (cm)", "r_p1 = 0.5 cm", "θ (deg)", "K_C = 1", "θ_g (deg)", "V_vertical (m/s)", "fig_5_1"] {
        assert_eq!(raw_key(t), None, "{t}");
    }
}

fn glidefish(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_glidefish")).args(args).output().unwrap()
}

/// The SVG's width in pt.
fn width_pt(svg: &str) -> f64 {
    let head = &svg[svg.find("<svg").unwrap()..];
    attr(&head[..head.find('>').unwrap()], "width").and_then(|w| w.strip_suffix("pt")).and_then(|w| w.parse().ok()).unwrap_or(f64::NAN)
}

#[test]
fn the_other_commands_figures_are_fit_for_a_paper() {
    let d = temp("others");
    std::fs::create_dir_all(&d).unwrap();
    let p = |f: &str| d.join(f).to_str().unwrap().to_string();
    let mission = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/missions/wintergreen-lake.toml");
    // small and quick: a branch of 120 points, a 2 × 2 × 2 regime grid of 40 s runs, one mission
    let runs: [(&str, Vec<String>); 4] = [
        ("bifurcation diagram", ["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--rp1", "0.3cm", "--out", &p("branch.csv"), "--plot", &p("branch.svg")].map(String::from).to_vec()),
        ("regime map", ["heading", "sweep", "--epsilon", "0.1rad/s,1rad/s", "--tail-limit", "15deg,30deg", "--k1", "10,30", "--k2", "0.8,1", "--duration", "40s", "--quiet", "--plot", &p("regimes.svg")].map(String::from).to_vec()),
        ("mission figures", ["mission", "run", mission.to_str().unwrap(), "--out", &p("mission"), "--figure-format", "svg"].map(String::from).to_vec()),
        ("sweep", ["sweep", "spiral", "--m0", "10g..40g:10g", "--rp1", "0.4cm,0.6cm", "--tail", "45deg", "--plot", &p("sweep.svg")].map(String::from).to_vec()),
    ];
    for (what, args) in &runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = glidefish(&args);
        assert!(o.status.code().is_some_and(|c| c == 0), "{what}: {}", String::from_utf8_lossy(&o.stderr));
    }
    let opt = options();
    let mut bad = Vec::new();
    let files = ["branch.svg", "regimes.svg", "mission/map.svg", "mission/depth.svg", "mission/profile.svg", "sweep.svg"];
    for f in files {
        let svg = std::fs::read_to_string(d.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        bad.extend(check(f, &svg, &opt));
        // the defaults of docs/figure-style.md: several panels 7 in, one 3.5 in
        let want = match f {
            "branch.svg" | "regimes.svg" => 504.0,
            _ => 252.0,
        };
        if width_pt(&svg) != want {
            bad.push(format!("{f}: {} pt wide, expected {want} pt", width_pt(&svg)));
        }
    }
    assert!(bad.is_empty(), "{} problems:\n{}", bad.len(), bad.join("\n"));
    // the sweep's horizontal axis in the unit --m0 was typed in, its legends too
    let sweep = std::fs::read_to_string(d.join("sweep.svg")).unwrap();
    for want in ["m₀ (g)", ">\n40\n<", "r_p1 = 0.4 cm", "R (m)", "R against m₀"] {
        assert!(sweep.contains(want), "sweep.svg lacks {want:?}");
    }
    assert!(!sweep.contains("(kg)"), "sweep.svg still shows kg");
    // the mission map's colour bar names the reading, with its unit
    let map = std::fs::read_to_string(d.join("mission/map.svg")).unwrap();
    assert!(map.contains("chlorophyll (µg/L)") && map.contains("east (m)") && map.contains("north (m)"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn figure_width_is_taken_by_the_other_commands() {
    let d = temp("width");
    std::fs::create_dir_all(&d).unwrap();
    let p = |f: &str| d.join(f).to_str().unwrap().to_string();
    let runs: [(&str, Vec<String>); 3] = [
        ("branch.svg", ["continue", "spiral", "--vary", "tail=5deg..60deg", "--m0", "15g", "--rp1", "0.3cm", "--out", &p("branch.csv"), "--plot", &p("branch.svg"), "--figure-width", "3.5in"].map(String::from).to_vec()),
        ("regimes.svg", ["heading", "sweep", "--epsilon", "0.1rad/s,1rad/s", "--tail-limit", "15deg", "--k1", "10", "--k2", "0.8,1", "--duration", "40s", "--quiet", "--plot", &p("regimes.svg"), "--figure-width", "3.5in"].map(String::from).to_vec()),
        ("sweep.svg", ["sweep", "spiral", "--m0", "10g..40g:10g", "--rp1", "0.5cm", "--tail", "45deg", "--plot", &p("sweep.svg"), "--figure-width", "17.78cm"].map(String::from).to_vec()),
    ];
    let opt = options();
    for (f, args) in &runs {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = glidefish(&args);
        assert!(o.status.success(), "{f}: {}", String::from_utf8_lossy(&o.stderr));
        let svg = std::fs::read_to_string(d.join(f)).unwrap();
        let bad = check(f, &svg, &opt);
        assert!(bad.is_empty(), "{}", bad.join("\n"));
        // 3.5 in = 252 pt; 17.78 cm = 7 in = 504 pt (to the 0.01 pt the header is written to)
        let want = if *f == "sweep.svg" { 504.0 } else { 252.0 };
        assert!((width_pt(&svg) - want).abs() < 0.01, "{f}: {} pt wide, expected {want}", width_pt(&svg));
    }
    // a bad width is bad input (exit 2) naming the flag and what is allowed, before any work
    for (args, says) in [(vec!["continue", "spiral", "--vary", "tail=5deg..60deg", "--plot"], "give a width with its unit"), (vec!["heading", "sweep", "--plot"], "outside 2–20 in")] {
        let mut args = args;
        let out = p("never.svg");
        args.push(&out);
        args.extend(["--figure-width", if says.starts_with("give") { "7" } else { "40in" }]);
        let o = glidefish(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("--figure-width") && err.contains(says), "{args:?}: {err}");
        assert!(!d.join("never.svg").exists());
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn every_reproduced_figure_is_fit_for_a_paper() {
    let d = temp("all");
    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join("../glidefish/data/dissertation");
    let o = Command::new(env!("CARGO_BIN_EXE_glidefish"))
        .args(["reproduce", "figures", "--quiet", "--resolution", "quick", "--reference", reference.to_str().unwrap(), "--out", d.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let opt = options();
    let mut svgs: Vec<PathBuf> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "svg")).collect();
    svgs.sort();
    assert!(svgs.len() >= 20, "{} figures", svgs.len());
    let mut bad = Vec::new();
    for p in &svgs {
        let svg = std::fs::read_to_string(p).unwrap();
        bad.extend(check(&p.file_name().unwrap().to_string_lossy(), &svg, &opt));
    }
    assert!(bad.is_empty(), "{} problems:\n{}", bad.len(), bad.join("\n"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn simulate_writes_pdf_png_and_single_panels() {
    let d = temp("simulate");
    std::fs::create_dir_all(&d).unwrap();
    let opt = options();
    for (plot, extra) in [("run.pdf", vec![]), ("run.png", vec![]), ("depth.svg", vec!["--panels", "3d,depth", "--figure-width", "3.5in"]), ("tail.svg", vec!["--panels", "tail"])] {
        let p = d.join(plot);
        let mut args = vec!["simulate", "--vehicle", "miniature-glider", "--m0", "30g", "--rp1", "0.5cm", "--tail", "45deg", "--duration", "20s", "--quiet", "--plot", p.to_str().unwrap()];
        args.extend(extra);
        let o = Command::new(env!("CARGO_BIN_EXE_glidefish")).args(&args).output().unwrap();
        assert!(o.status.success(), "{plot}: {}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(&p).unwrap();
        match plot.rsplit('.').next().unwrap() {
            "pdf" => assert!(bytes.starts_with(b"%PDF-"), "{plot}"),
            "png" => assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n"),
            _ => {
                let svg = String::from_utf8(bytes).unwrap();
                let bad = check(plot, &svg, &opt);
                assert!(bad.is_empty(), "{}", bad.join("\n"));
                if plot == "depth.svg" {
                    // 3.5 in = 252 pt; only the 3-D view and the depth panel
                    assert!(svg.contains("width=\"252pt\""), "{}", &svg[..200]);
                    assert!(svg.contains("depth z (m)") && svg.contains("x (m)") && !svg.contains("V (m/s)"));
                } else {
                    assert!(svg.contains("tail angle") && svg.contains("δ (deg)") && !svg.contains("x (m)"));
                }
            }
        }
    }
    // bad panel names and widths are bad input (exit 2), before any work
    for (flag, value, says) in [("--panels", "3d,wings", "unknown panel \"wings\""), ("--figure-width", "7", "--figure-width 7"), ("--figure-width", "40in", "outside")] {
        let o = Command::new(env!("CARGO_BIN_EXE_glidefish")).args(["simulate", "--duration", "5s", "--plot", d.join("x.svg").to_str().unwrap(), flag, value]).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(says), "{flag} {value}: {err}");
        assert!(!d.join("x.svg").exists());
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_scheduled_scenario_titles_its_schedule() {
    // defect 12 of issue 15: rp1-step's title said "tail = 45.0 deg" although the tail goes to 0°
    let d = temp("rp1");
    std::fs::create_dir_all(&d).unwrap();
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenarios/rp1-step.toml");
    let p = d.join("rp1.svg");
    let o = Command::new(env!("CARGO_BIN_EXE_glidefish"))
        .args(["simulate", scenario.to_str().unwrap(), "--duration", "130s", "--quiet", "--out", d.join("rp1.csv").to_str().unwrap(), "--plot", p.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&p).unwrap();
    assert!(svg.contains("tail = 45 deg → 0 deg (120–125 s)"), "title: {:?}", svg.lines().find(|l| l.contains("miniature-glider")));
    assert!(svg.contains("r_p1 = 0.5 cm → 0.7 cm (120–130 s)"));
    assert!(!svg.contains("-0.0000") && !svg.contains("−0.0000"));
    let _ = std::fs::remove_dir_all(&d);
}
