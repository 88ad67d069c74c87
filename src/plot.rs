//! PNG figures like the paper's: time-trace overlays, spectra, curves.
//!
//! Takes plain series (the caller converts units, e.g. N to kN) and renders with plotters,
//! using the DejaVu Sans font compiled into the binary, so figures render the same on any
//! machine with no system fonts.

use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

/// One curve of a figure.
pub struct Series<'a> {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates (same length as `x`).
    pub y: &'a [f64],
}

/// A figure: title, axis labels (with units), and optional fixed x range.
pub struct Figure<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// Limit the x axis to this range (all data when `None`).
    pub x_range: Option<(f64, f64)>,
    /// Size in pixels.
    pub size: (u32, u32),
}

impl Default for Figure<'_> {
    fn default() -> Self {
        Figure {
            title: "",
            x_label: "",
            y_label: "",
            x_range: None,
            size: (1100, 520),
        }
    }
}

const FONT: &str = "sans-serif";
static FONT_ONCE: Once = Once::new();

fn ensure_font() {
    FONT_ONCE.call_once(|| {
        // The bundled font is valid TrueType; registration only fails on invalid data.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

fn palette(i: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(0, 0, 0),
        RGBColor(214, 39, 40),
        RGBColor(31, 119, 180),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
    ];
    C[i % C.len()]
}

/// Draw `series` as lines on one set of axes and write a PNG to `path`.
pub fn lines(path: &Path, fig: &Figure, series: &[Series]) -> Result<(), String> {
    ensure_font();
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let (mut x0, mut x1) = fig.x_range.unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for (&x, &y) in s.x.iter().zip(s.y) {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            if fig.x_range.is_none() {
                x0 = x0.min(x);
                x1 = x1.max(x);
            } else if x < x0 || x > x1 {
                continue;
            }
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 >= x1 {
        return Err(format!("{}: no finite data to plot", path.display()));
    }
    if y0 >= y1 {
        y0 -= 1.0;
        y1 += 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let root = BitMapBackend::new(path, fig.size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(fig.title, (FONT, 22))
        .margin(18)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(fig.x_label)
        .y_desc(fig.y_label)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    for (i, s) in series.iter().enumerate() {
        let color = palette(i);
        let pts =
            s.x.iter()
                .zip(s.y)
                .filter(|(x, y)| x.is_finite() && y.is_finite() && **x >= x0 && **x <= x1)
                .map(|(&x, &y)| (x, y));
        chart
            .draw_series(LineSeries::new(
                pts,
                color.stroke_width(if i == 0 { 2 } else { 1 }),
            ))
            .map_err(|e| err(&e))?
            .label(s.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_a_png() {
        let dir = std::env::temp_dir().join(format!("mooring-plot-{}", std::process::id()));
        let path = dir.join("sine.png");
        let t: Vec<f64> = (0..500).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let z: Vec<f64> = t.iter().map(|t| 0.5 * t.cos()).collect();
        lines(
            &path,
            &Figure {
                title: "test",
                x_label: "Time [s]",
                y_label: "Force [kN]",
                ..Default::default()
            },
            &[
                Series {
                    label: "sin".into(),
                    x: &t,
                    y: &y,
                },
                Series {
                    label: "cos".into(),
                    x: &t,
                    y: &z,
                },
            ],
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn refuses_empty_data() {
        let p = std::env::temp_dir().join("mooring-plot-empty.png");
        assert!(lines(&p, &Figure::default(), &[]).is_err());
    }
}
