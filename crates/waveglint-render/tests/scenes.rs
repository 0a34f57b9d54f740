//! The paper's scenes in `scenes/` with the meshes `mesh::generate` makes:
//! the brushed tumbler's highlight is a vertical line on the body (Fig. 13).

use std::path::{Path, PathBuf};

use waveglint_render::mesh::generate::SceneAssets;
use waveglint_render::{render, Image, Passes, RenderSettings, Scene, Wavelengths};

fn scene_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(format!("{name}.xml"))
}

/// Direct light from the first point light only, at 0.55 µm, one sample a
/// pixel, on a 256² heightfield: the tumbler with grooves at `brush_angle`
/// degrees from u.
fn tumbler(assets: &Path, brush_angle: f64) -> Image {
    let defines: Vec<(String, String)> = [
        ("assets", assets.display().to_string()),
        ("width", "128".into()),
        ("height", "72".into()),
        ("spp", "1".into()),
        ("hf_size", "256".into()),
        ("intensity2", "0".into()),
        ("brush_angle", brush_angle.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let scene = Scene::load(&scene_file("tumbler"), &defines).unwrap();
    let settings = RenderSettings {
        wavelengths: Wavelengths::Single(0.55),
        passes: Passes::Direct,
        ..RenderSettings::default()
    };
    render(&scene, settings, None, &|_| {}).unwrap()
}

/// The highlight: the pixels more than twice as bright as the image's 99th
/// percentile (the table under the light, the body's dim parts stay below
/// it; the highlights and the rim's glints are above). Returns how many
/// there are, and the most of them that one band three pixels wide holds,
/// across the columns (a vertical band) and across the rows, with the
/// number of rows or columns the band's pixels span.
struct Highlight {
    count: usize,
    /// (pixels in the best vertical band, rows they span).
    column_band: (usize, usize),
    /// (pixels in the best horizontal band, columns they span).
    row_band: (usize, usize),
}

fn highlight(img: &Image) -> Highlight {
    let mut values: Vec<f32> = img.rgb.iter().map(|p| p[1]).collect();
    values.sort_by(f32::total_cmp);
    let p99 = values[(values.len() - 1) * 99 / 100];
    let bright: Vec<(i64, i64)> = (0..img.height)
        .flat_map(|y| (0..img.width).map(move |x| (x, y)))
        .filter(|&(x, y)| img.at(x, y)[1] > 2.0 * p99)
        .map(|(x, y)| (i64::from(x), i64::from(y)))
        .collect();
    // The band [c − 1, c + 1] along `along` holding most pixels, and how
    // many distinct values of the other coordinate they take.
    let band = |along: fn(&(i64, i64)) -> i64, other: fn(&(i64, i64)) -> i64| {
        let within = |c: i64| bright.iter().filter(move |p| (along(p) - c).abs() <= 1);
        let best = bright
            .iter()
            .map(along)
            .max_by_key(|&c| within(c).count())
            .unwrap_or(0);
        let mut span: Vec<i64> = within(best).map(other).collect();
        span.sort_unstable();
        span.dedup();
        (within(best).count(), span.len())
    };
    Highlight {
        count: bright.len(),
        column_band: band(|p| p.0, |p| p.1),
        row_band: band(|p| p.1, |p| p.0),
    }
}

/// Grooves around the body (u along the circumference) spread a point
/// light's reflection up and down it: a vertical line (Fig. 13), most of
/// the highlight in one band three pixels wide, spanning a third of the
/// body's height or more. Turned to run up the body (brush_angle 90), the
/// same grooves spread it around the body instead (dim, wide and short),
/// and no band spans more than a few rows: the test tells the two apart,
/// and so checks which way the uv run.
#[test]
fn brushed_tumbler_highlight_is_a_vertical_line() {
    let dir = tempfile::tempdir().unwrap();
    SceneAssets::Tumbler.write(dir.path()).unwrap();

    let h = highlight(&tumbler(dir.path(), 0.0));
    eprintln!(
        "grooves around: {} pixels, vertical band {:?}, horizontal band {:?}",
        h.count, h.column_band, h.row_band
    );
    // The body is about 60 pixels tall and 36 wide.
    let (in_band, rows) = h.column_band;
    assert!(
        in_band as f64 >= 0.8 * h.count as f64,
        "not one vertical line: {in_band} of {} pixels",
        h.count
    );
    assert!(rows >= 20, "a line only {rows} pixels tall");

    let h = highlight(&tumbler(dir.path(), 90.0));
    eprintln!(
        "grooves up: {} pixels, vertical band {:?}, horizontal band {:?}",
        h.count, h.column_band, h.row_band
    );
    let (in_band, rows) = h.column_band;
    assert!(
        rows < 10,
        "grooves up the body should not make a vertical line: {in_band} of {} pixels, {rows} rows",
        h.count
    );
}

/// The defaults a scene declares, those of included files too: what
/// `animate --vary` may move.
#[test]
fn default_names_include_included_files() {
    use waveglint_render::scene::xml::default_names;
    let names = default_names(&scene_file("tumbler"), &[]).unwrap();
    for n in ["light_x", "light2_z", "hf_size", "assets", "brush_angle"] {
        assert!(names.iter().any(|m| m == n), "{n} missing from {names:?}");
    }
    // patch_isotropic.xml declares its tile's size; patch_common.xml, which
    // it includes, declares the light's intensity.
    let names = default_names(&scene_file("patch_isotropic"), &[]).unwrap();
    assert!(names.iter().any(|m| m == "intensity"), "{names:?}");
    assert!(names.iter().any(|m| m == "hf_size"), "{names:?}");
    assert!(!names.iter().any(|m| m == "light_x"));
}
