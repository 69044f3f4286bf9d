//! Every SVG that `resbench report` writes, redrawn from the committed `reports/` inputs into a
//! scratch directory and rendered with a real SVG renderer (resvg): each must parse, have a
//! size, and draw non-trivial content (a blank or unparsable figure fails). With
//! `RESBENCH_PNG_DIR=DIR` the renders are also saved as PNG for looking at.

use std::path::{Path, PathBuf};

use resvg::{tiny_skia, usvg};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else if !p.extension().is_some_and(|x| x == "svg" || x == "md") {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// Renderer options with the system fonts; the figures ask for the generic `sans-serif`, which
/// fontdb maps to Arial by default: map it to an installed family (DejaVu Sans if present).
fn options() -> usvg::Options<'static> {
    let mut opt = usvg::Options::default();
    let db = opt.fontdb_mut();
    db.load_system_fonts();
    let families: Vec<String> = db.faces().flat_map(|f| f.families.iter().map(|(n, _)| n.clone())).collect();
    if let Some(f) = families.iter().find(|f| f.as_str() == "DejaVu Sans").or(families.first()) {
        db.set_sans_serif_family(f.clone());
    }
    opt
}

/// Rendered pixmap of an SVG file, and the share of its pixels that are not white.
fn render(path: &Path, opt: &usvg::Options) -> (tiny_skia::Pixmap, f64) {
    let data = std::fs::read(path).unwrap();
    let tree = usvg::Tree::from_data(&data, opt).unwrap_or_else(|e| panic!("{}: does not parse: {e}", path.display()));
    let size = tree.size().to_int_size();
    assert!(size.width() >= 100 && size.height() >= 100, "{}: size {size:?}", path.display());
    let mut pm = tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    pm.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pm.as_mut());
    let px = pm.pixels();
    let inked = px.iter().filter(|p| p.red() < 235 || p.green() < 235 || p.blue() < 235).count();
    (pm.clone(), inked as f64 / px.len() as f64)
}

#[test]
fn every_report_svg_renders_with_content() {
    let out = std::env::temp_dir().join(format!("resbench-render-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    copy_dir(&root().join("reports"), &out);
    resbench::report::write_all(&out).unwrap();
    let opt = options();
    let mut svgs: Vec<PathBuf> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|x| x == "svg")).collect();
    svgs.sort();
    let names: Vec<String> = svgs.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    for want in ["fig4_grid.svg", "fig6_rates.svg", "fig7_state.svg", "fig8_flat.svg", "fig9_slopes.svg", "fig10_fault.svg", "fig11_fault_window.svg", "fig_frontier.svg"] {
        assert!(names.iter().any(|n| n == want), "report did not write {want}: {names:?}");
    }
    let png_dir = std::env::var_os("RESBENCH_PNG_DIR").map(PathBuf::from);
    for p in &svgs {
        let (pm, inked) = render(p, &opt);
        // Axes, labels and data of a chart cover well over 1 % of the canvas; a blank or
        // text-only page does not.
        assert!(inked > 0.01, "{}: only {:.3} % of the pixels drawn", p.display(), 100.0 * inked);
        if let Some(d) = &png_dir {
            std::fs::create_dir_all(d).unwrap();
            pm.save_png(d.join(p.file_name().unwrap()).with_extension("png")).unwrap();
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_blank_or_broken_svg_fails_the_checks() {
    let opt = options();
    let dir = std::env::temp_dir().join(format!("resbench-render-neg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let blank = dir.join("blank.svg");
    std::fs::write(&blank, r#"<svg xmlns="http://www.w3.org/2000/svg" width="400" height="300"><rect width="400" height="300" fill="white"/></svg>"#).unwrap();
    assert!(render(&blank, &opt).1 < 1e-6);
    let broken = dir.join("broken.svg");
    std::fs::write(&broken, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\"").unwrap();
    assert!(usvg::Tree::from_data(&std::fs::read(&broken).unwrap(), &opt).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
