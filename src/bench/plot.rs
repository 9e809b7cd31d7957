//! Plots of benchmark records (`plotters` for SVG, `resvg` to raster the
//! same SVG into PNG).
//!
//! For each suite whose records span two or more DoF values:
//! `{suite}_success_vs_dof` (success rate per planner) and
//! `{suite}_time_vs_dof` (median planning time of the successful runs, log
//! scale). For each suite with two or more problem sets, per planner:
//! `{suite}_{planner}_time_by_set`, the distribution of planning times per
//! set as the fraction of the set's runs solved within t (log t). Each plot
//! is written as `.svg` and `.png`.
//!
//! The PNG text uses the system's fonts (DejaVu Sans or Liberation Sans when
//! present, else the first font found); without any font the PNG still has
//! every line and point but no labels, while the SVG is unaffected.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::bench::record::Record;
use crate::bench::report::{median, suites_with_sets, summarize};
use crate::error::{Error, Result};

/// Plot size in pixels.
pub const SIZE: (u32, u32) = (720, 440);

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// One line of a plot: a label and its points.
type Series = (String, Vec<(f64, f64)>);

fn plot_err(file: &str) -> impl Fn(String) -> Error + '_ {
    move |message| Error::Plot {
        file: file.into(),
        message,
    }
}

/// Titles and axes of a line chart.
struct Chart<'a> {
    title: &'a str,
    x_desc: &'a str,
    y_desc: &'a str,
    log_x: bool,
    log_y: bool,
    /// Fixed y range (else fitted to the data).
    y_range: Option<(f64, f64)>,
    /// Where the legend goes.
    legend: SeriesLabelPosition,
}

/// Draws `series` as lines with markers into an SVG string (`file` names it in errors).
fn line_chart(c: &Chart, series: &[Series], file: &str) -> Result<String> {
    let Chart {
        title,
        x_desc,
        y_desc,
        log_x,
        log_y,
        y_range,
        ref legend,
    } = *c;
    let err = plot_err(file);
    let pts = series.iter().flat_map(|(_, p)| p.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (1.0, 2.0, 1.0, 2.0);
    }
    if let Some((a, b)) = y_range {
        (y0, y1) = (a, b);
    }
    let pad = |a: f64, b: f64, log: bool| -> (f64, f64) {
        if log {
            let (a, b) = (a.max(1e-9), b.max(1e-9));
            (a / 1.5, b * 1.5)
        } else if (b - a).abs() < 1e-12 {
            (a - 1.0, b + 1.0)
        } else {
            let m = 0.04 * (b - a);
            (a - m, b + m)
        }
    };
    let (x0, x1) = pad(x0, x1, log_x);
    let (y0, y1) = match (y_range, log_y) {
        (Some(_), _) => (y0, y1),
        // Two decades of headroom keep the top-left legend clear of the data.
        (None, true) => (y0.max(1e-9) / 1.5, y1.max(1e-9) * 100.0),
        (None, false) => pad(y0, y1, false),
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
        let mut builder = ChartBuilder::on(&root);
        builder
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64);
        // The four axis-scale combinations are distinct chart types in plotters.
        macro_rules! draw {
            ($xr:expr, $yr:expr) => {{
                let mut chart = builder
                    .build_cartesian_2d($xr, $yr)
                    .map_err(|e| err(e.to_string()))?;
                chart
                    .configure_mesh()
                    .x_desc(x_desc)
                    .y_desc(y_desc)
                    .label_style(("sans-serif", 13))
                    .draw()
                    .map_err(|e| err(e.to_string()))?;
                for (i, (label, points)) in series.iter().enumerate() {
                    let c = color(i);
                    chart
                        .draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(2)))
                        .map_err(|e| err(e.to_string()))?
                        .label(label.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                        });
                    chart
                        .draw_series(
                            points
                                .iter()
                                .map(|&(x, y)| Circle::new((x, y), 3, c.filled())),
                        )
                        .map_err(|e| err(e.to_string()))?;
                }
                chart
                    .configure_series_labels()
                    .position(legend.clone())
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK.mix(0.3))
                    .label_font(("sans-serif", 13))
                    .draw()
                    .map_err(|e| err(e.to_string()))?;
            }};
        }
        match (log_x, log_y) {
            (false, false) => draw!(x0..x1, y0..y1),
            (false, true) => draw!(x0..x1, (y0..y1).log_scale()),
            (true, false) => draw!((x0..x1).log_scale(), y0..y1),
            (true, true) => draw!((x0..x1).log_scale(), (y0..y1).log_scale()),
        }
        root.present().map_err(|e| err(e.to_string()))?;
    }
    Ok(svg)
}

/// Rasterizes SVG text to PNG bytes.
pub fn svg_to_png(svg: &str, file: &str) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let err = plot_err(file);
    let mut opt = usvg::Options::default();
    let db = opt.fontdb_mut();
    db.load_system_fonts();
    let family = ["DejaVu Sans", "Liberation Sans", "Noto Sans", "Arial"]
        .into_iter()
        .find(|want| {
            db.faces()
                .any(|f| f.families.iter().any(|(name, _)| name == want))
        })
        .map(str::to_string)
        .or_else(|| {
            db.faces()
                .next()
                .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
        });
    if let Some(f) = family {
        db.set_sans_serif_family(f);
    }
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| err(e.to_string()))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| err("empty image".into()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    // The background is opaque white: keep RGB and let `image` compress
    // harder than tiny-skia's encoder does (about 4x smaller files).
    let rgb: Vec<u8> = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let mut png = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new_with_quality(
        &mut png,
        image::codecs::png::CompressionType::Best,
        image::codecs::png::FilterType::Adaptive,
    );
    image::ImageEncoder::write_image(
        encoder,
        &rgb,
        size.width(),
        size.height(),
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| err(e.to_string()))?;
    Ok(png)
}

fn write(dir: &Path, name: &str, svg: &str, out: &mut Vec<PathBuf>) -> Result<()> {
    let svg_path = dir.join(format!("{name}.svg"));
    let png_path = dir.join(format!("{name}.png"));
    let png = svg_to_png(svg, &png_path.display().to_string())?;
    crate::util::write_file(&svg_path, svg)?;
    crate::util::write_file(&png_path, png)?;
    out.push(svg_path);
    out.push(png_path);
    Ok(())
}

fn file_safe(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes the module's plots for `records` into `dir` (created if missing);
/// returns the files written.
pub fn write_plots(records: &[Record], dir: &Path) -> Result<Vec<PathBuf>> {
    crate::util::check_output_dir(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut out = Vec::new();
    // The DoF axis is the serial arms' (dual-arm rows are in the tables).
    let rows: Vec<_> = summarize(records, false)
        .into_iter()
        .filter(|r| r.arms == 1)
        .collect();
    let suites: BTreeSet<&str> = rows.iter().map(|r| r.suite.as_str()).collect();
    for suite in suites {
        let mine: Vec<_> = rows.iter().filter(|r| r.suite == suite).collect();
        let dofs: BTreeSet<usize> = mine.iter().map(|r| r.dof).collect();
        if dofs.len() < 2 {
            continue;
        }
        let mut planners: Vec<&str> = Vec::new();
        for r in &mine {
            if !planners.contains(&r.planner.as_str()) {
                planners.push(&r.planner);
            }
        }
        let success: Vec<Series> = planners
            .iter()
            .map(|p| {
                let pts = mine
                    .iter()
                    .filter(|r| r.planner == *p)
                    .map(|r| (r.dof as f64, 100.0 * r.success_rate()))
                    .collect();
                (p.to_string(), pts)
            })
            .collect();
        let name = format!("{}_success_vs_dof", file_safe(suite));
        let svg = line_chart(
            &Chart {
                title: &format!("{suite}: success rate vs DoF"),
                x_desc: "DoF",
                y_desc: "success (%)",
                log_x: false,
                log_y: false,
                y_range: Some((0.0, 105.0)),
                legend: SeriesLabelPosition::LowerLeft,
            },
            &success,
            &name,
        )?;
        write(dir, &name, &svg, &mut out)?;
        let time: Vec<Series> = planners
            .iter()
            .map(|p| {
                let pts = mine
                    .iter()
                    .filter(|r| r.planner == *p)
                    .filter_map(|r| r.time_s.map(|t| (r.dof as f64, t.0 * 1e3)))
                    .collect();
                (p.to_string(), pts)
            })
            .collect();
        let name = format!("{}_time_vs_dof", file_safe(suite));
        let svg = line_chart(
            &Chart {
                title: &format!("{suite}: median planning time vs DoF (successful runs)"),
                x_desc: "DoF",
                y_desc: "median time (ms, log)",
                log_x: false,
                log_y: true,
                y_range: None,
                legend: SeriesLabelPosition::UpperLeft,
            },
            &time,
            &name,
        )?;
        write(dir, &name, &svg, &mut out)?;
    }
    for suite in suites_with_sets(records) {
        let mut by_planner: BTreeMap<&str, BTreeMap<&str, Vec<&Record>>> = BTreeMap::new();
        for r in records.iter().filter(|r| r.suite == suite) {
            by_planner
                .entry(&r.planner)
                .or_default()
                .entry(&r.set)
                .or_default()
                .push(r);
        }
        for (planner, sets) in by_planner {
            let series: Vec<Series> = sets
                .iter()
                .map(|(set, rs)| {
                    let mut t: Vec<f64> = rs
                        .iter()
                        .filter(|r| r.success)
                        .map(|r| r.time_s * 1e3)
                        .collect();
                    let med = median(&mut t);
                    let n = rs.len() as f64;
                    let pts = t
                        .iter()
                        .enumerate()
                        .map(|(i, &x)| (x.max(1e-4), (i + 1) as f64 / n))
                        .collect();
                    let label = match med {
                        Some(m) => format!("{set} (median {m:.2} ms)"),
                        None => format!("{set} (none solved)"),
                    };
                    (label, pts)
                })
                .collect();
            let name = format!("{}_{}_time_by_set", file_safe(&suite), file_safe(planner));
            let svg = line_chart(
                &Chart {
                    title: &format!("{suite}, {planner}: fraction solved within t, per set"),
                    x_desc: "planning time t (ms, log)",
                    y_desc: "fraction solved",
                    log_x: true,
                    log_y: false,
                    y_range: Some((0.0, 1.05)),
                    legend: SeriesLabelPosition::LowerRight,
                },
                &series,
                &name,
            )?;
            write(dir, &name, &svg, &mut out)?;
        }
    }
    Ok(out)
}
