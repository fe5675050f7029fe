//! SVG plots (plotters' SVG backend needs no system library or font).

use std::path::Path;

use anyhow::{Context, Result};
use plotters::prelude::*;

/// One series: a line (analytic) or points (computed).
pub struct Series {
    /// Legend label (none if empty).
    pub label: String,
    /// (x, y) pairs.
    pub points: Vec<(f64, f64)>,
    /// Points (true) or a line (false).
    pub markers: bool,
    /// Colour index into the palette; the line and points of one intruder share it.
    pub color: usize,
}

/// Writes an x-y plot with linear axes to `path` (SVG).
pub fn xy_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    let all = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in all {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    // Axes from 0 (or below) to a little past the data; a unit range when
    // there is no finite point (plotters loops forever on infinite ranges).
    let axis = |lo: f64, hi: f64, pad: f64| -> (f64, f64) {
        if !(lo.is_finite() && hi.is_finite()) {
            return (0.0, 1.0);
        }
        let lo = lo.min(0.0);
        let hi = hi.max(lo);
        let hi = hi + pad * (hi - lo);
        if hi > lo {
            (lo, hi)
        } else {
            (lo, lo + 1.0)
        }
    };
    let (x0, x1) = axis(x0, x1, 0.02);
    let (y0, y1) = axis(y0, y1, 0.04);
    let root = SVGBackend::new(path, (900, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let draw = |root: &DrawingArea<SVGBackend, plotters::coord::Shift>| -> Result<(), String> {
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72);
        let mut chart = builder
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(|e| e.to_string())?;
        draw_series(&mut chart, series)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
        Ok(())
    };
    draw(&root)
        .map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes an x-y plot with logarithmic axes to `path` (SVG); points that are
/// not finite and positive are left out.
pub fn loglog_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    let series: Vec<Series> = series
        .iter()
        .map(|s| Series {
            label: s.label.clone(),
            points: s
                .points
                .iter()
                .copied()
                .filter(|&(x, y)| x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0)
                .collect(),
            markers: s.markers,
            color: s.color,
        })
        .collect();
    let range = |pick: fn(&(f64, f64)) -> f64| {
        let (lo, hi) = series
            .iter()
            .flat_map(|s| s.points.iter().map(pick))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if lo.is_finite() && hi.is_finite() {
            (lo / 2.0, hi * 2.0)
        } else {
            (1.0, 10.0)
        }
    };
    let (x0, x1) = range(|p| p.0);
    let (y0, y1) = range(|p| p.1);
    let root = SVGBackend::new(path, (900, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let draw = |root: &DrawingArea<SVGBackend, plotters::coord::Shift>| -> Result<(), String> {
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72);
        let mut chart = builder
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .x_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(|e| e.to_string())?;
        draw_series(&mut chart, &series)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
        Ok(())
    };
    draw(&root)
        .map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| format!("cannot write {}", path.display()))
}

fn draw_series<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    series: &[Series],
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    for s in series {
        let color = Palette99::pick(s.color).to_rgba();
        if s.markers {
            let drawn = chart
                .draw_series(
                    s.points
                        .iter()
                        .map(|&(x, y)| Circle::new((x, y), 4, color.stroke_width(2))),
                )
                .map_err(|e| e.to_string())?;
            if !s.label.is_empty() {
                drawn
                    .label(s.label.clone())
                    .legend(move |(x, y)| Circle::new((x + 8, y), 4, color.stroke_width(2)));
            }
        } else {
            let drawn = chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
            if !s.label.is_empty() {
                drawn.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_and_one_sided_series_still_plot() {
        let dir = std::env::temp_dir().join(format!("sandsim_plot_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cases: [Vec<(f64, f64)>; 4] = [
            vec![],
            vec![(f64::NAN, 1.0), (1.0, f64::INFINITY)],
            vec![(-0.2, -0.1), (-0.1, -0.3)],
            vec![(0.5, 2.0)],
        ];
        for (i, points) in cases.into_iter().enumerate() {
            let path = dir.join(format!("case{i}.svg"));
            let series = [Series {
                label: "s".into(),
                points,
                markers: false,
                color: 0,
            }];
            xy_plot(&path, "t", "x", "y", &series).unwrap();
            assert!(std::fs::read_to_string(&path).unwrap().contains("<svg"));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
