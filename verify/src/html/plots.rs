//! The plots as SVG text, drawn with plotters' SVG backend: a sweep's error against the
//! distance on log axes, and a function's error distribution as two step lines (f64, f32).
//! Each SVG carries a `<title>`; the page writes its legend and the numbers behind it.

use plotters::prelude::*;

use super::sweeps::{Distribution, Sweep, BINS};
use crate::vectors::Precision;

const SIZE: (u32, u32) = (760, 420);
const SMALL: (u32, u32) = (380, 240);
/// Errors below this (0 included) are drawn at it: a log axis has no 0.
pub const FLOOR: f64 = 0.1;
/// Errors above this, and results that are not finite, are drawn at it.
pub const TOP: f64 = 1e18;

const LITERAL_F64: RGBColor = RGBColor(196, 30, 58);
const LITERAL_F32: RGBColor = RGBColor(235, 137, 33);
const PUBLIC_F64: RGBColor = RGBColor(25, 80, 190);
const PUBLIC_F32: RGBColor = RGBColor(40, 160, 170);

/// A point's error as drawn: within [FLOOR, TOP].
pub fn drawn(err: f64) -> f64 {
    if err.is_nan() || err > TOP {
        TOP
    } else {
        err.max(FLOOR)
    }
}

/// A series' colour as CSS, for the legend the page writes beside the plot.
pub fn css_color(literal: bool, p: Precision) -> String {
    let RGBColor(r, g, b) = color(literal, p);
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn color(literal: bool, p: Precision) -> RGBColor {
    match (literal, p) {
        (true, Precision::F64) => LITERAL_F64,
        (true, Precision::F32) => LITERAL_F32,
        (false, Precision::F64) => PUBLIC_F64,
        (false, Precision::F32) => PUBLIC_F32,
    }
}

/// `<title>` as the SVG's first child, so that the drawing has a text name.
fn titled(svg: String, title: &str) -> String {
    match svg.find('>') {
        Some(i) => format!(
            "{}><title>{}</title>{}",
            &svg[..i],
            super::page::escape(title),
            &svg[i + 1..]
        ),
        None => svg,
    }
}

/// The sweep's plot: every series on log axes, distance against error in ulp.
pub fn sweep(s: &Sweep, title: &str) -> Result<String, String> {
    let nearest = s
        .series
        .iter()
        .flat_map(|x| x.points.iter().map(|p| p.0))
        .fold(super::sweeps::FAR, f64::min);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(
                (nearest..super::sweeps::FAR).log_scale(),
                (FLOOR..TOP).log_scale(),
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(format!("distance d to {}", s.toward))
            .y_desc("error (ulp)")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| e.to_string())?;
        for x in &s.series {
            let c = color(x.literal, x.p);
            let style = ShapeStyle::from(c).stroke_width(2);
            chart
                .draw_series(LineSeries::new(
                    x.points.iter().map(|&(d, e)| (d, drawn(e))),
                    style,
                ))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(titled(svg, title))
}

/// A step line over the bins: (i - ½, n), (i + ½, n) for each bin i.
fn steps(counts: &[usize]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for (i, &n) in counts.iter().enumerate() {
        let x = i as f64;
        out.push((x - 0.5, n as f64));
        out.push((x + 0.5, n as f64));
    }
    out
}

/// A function's error distribution: cases per bin, f64 and f32 as step lines.
pub fn distribution(d: &Distribution, title: &str) -> Result<String, String> {
    let most = d
        .f64
        .counts
        .iter()
        .chain(&d.f32.counts)
        .copied()
        .max()
        .unwrap_or(0)
        .max(1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SMALL).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(40)
            .build_cartesian_2d(
                -0.5f64..(BINS.len() as f64 - 0.5),
                0f64..(most as f64 * 1.15),
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_labels(BINS.len())
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < BINS.len() {
                    BINS[i as usize].0.to_string()
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|y| format!("{y:.0}"))
            .x_desc("error (ulp)")
            .y_desc("cases")
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| e.to_string())?;
        for (h, p) in [(&d.f64, Precision::F64), (&d.f32, Precision::F32)] {
            let style = ShapeStyle::from(color(false, p)).stroke_width(2);
            chart
                .draw_series(LineSeries::new(steps(&h.counts), style))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(titled(svg, title))
}
