//! PNG figures like the paper's: time-trace overlays, spectra, curves.
//!
//! Takes plain series (the caller converts units, e.g. N to kN) and renders with plotters,
//! using the DejaVu Sans font compiled into the binary, so figures render the same on any
//! machine with no system fonts. plotters draws into an RGB buffer and the `png` crate encodes
//! it (plotters' own encoder goes through the `image` crate and its every format).
//!
//! A figure is staged in the caller's [`Outputs`] ([`mooring_fmu::io::output`]): rendered and
//! encoded in memory, written to a temporary file beside its path, and renamed into place
//! only when the caller commits the command's outputs together.

use mooring_fmu::io::output::Outputs;
use plotters::coord::Shift;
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

/// Presentation options beyond [`Figure`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Style {
    /// Logarithmic y axis; non-positive values are left out (e.g. for spectra).
    pub log_y: bool,
}

/// One panel of a [`stacked`] figure: its y-axis label (with units) and its curves.
pub struct Panel<'a> {
    /// y-axis label, e.g. `x [m]`.
    pub y_label: &'a str,
    /// The curves of the panel.
    pub series: Vec<Series<'a>>,
}

/// Draw `series` as lines on one set of axes, a PNG for `path` staged in `out`.
pub fn lines(out: &Outputs, path: &Path, fig: &Figure, series: &[Series]) -> Result<(), String> {
    lines_styled(out, path, fig, series, Style::default())
}

/// As [`lines`], with presentation options `style` (e.g. a logarithmic y axis).
pub fn lines_styled(
    out: &Outputs,
    path: &Path,
    fig: &Figure,
    series: &[Series],
    style: Style,
) -> Result<(), String> {
    ensure_font();
    let err = about(path);
    // Check the data before drawing, so that a refused figure stages nothing.
    data_ranges(fig, series, style).ok_or_else(|| err(&"no finite data to plot"))?;
    write_png(out, path, fig.size, |root| {
        root.fill(&WHITE).map_err(|e| err(&e))?;
        draw_panel(root, fig, series, style).map_err(|e| err(&e))
    })
}

/// Several panels stacked vertically with a common x axis (labelled on the bottom panel)
/// and one title, a PNG of `size` pixels for `path` staged in `out`.
pub fn stacked(
    out: &Outputs,
    path: &Path,
    title: &str,
    x_label: &str,
    x_range: Option<(f64, f64)>,
    panels: &[Panel],
    size: (u32, u32),
) -> Result<(), String> {
    ensure_font();
    let err = about(path);
    if panels.is_empty() {
        return Err(err(&"no panels to plot"));
    }
    let figs: Vec<Figure> = panels
        .iter()
        .enumerate()
        .map(|(i, p)| Figure {
            title: "",
            x_label: if i + 1 == panels.len() { x_label } else { "" },
            y_label: p.y_label,
            x_range,
            size,
        })
        .collect();
    for (f, p) in figs.iter().zip(panels) {
        data_ranges(f, &p.series, Style::default())
            .ok_or_else(|| err(&format!("panel `{}`: no finite data to plot", p.y_label)))?;
    }
    write_png(out, path, size, |root| {
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let body = root
            .titled(title, (FONT, 22).into_font())
            .map_err(|e| err(&e))?;
        for ((area, f), p) in body
            .split_evenly((panels.len(), 1))
            .iter()
            .zip(&figs)
            .zip(panels)
        {
            draw_panel(area, f, &p.series, Style::default()).map_err(|e| err(&e))?;
        }
        Ok(())
    })
}

/// Runs `draw` on a blank RGB canvas of `size` pixels, encodes it as an 8-bit RGB PNG in
/// memory and stages it for `path` in `out`; nothing is written unless the drawing succeeded.
fn write_png(
    out: &Outputs,
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
) -> Result<(), String> {
    let err = about(path);
    let mut pixels = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        draw(&root)?;
        root.present().map_err(|e| err(&e))?;
    }
    let mut png_bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut png_bytes, size.0, size.1);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        // Each row's filter chosen for it, as plotters' encoder did (a third of the size of
        // one fixed filter on these plots; the files are byte-identical to that encoder's).
        encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = encoder.write_header().map_err(|e| err(&e))?;
        writer.write_image_data(&pixels).map_err(|e| err(&e))?;
        writer.finish().map_err(|e| err(&e))?;
    }
    out.add(path, &png_bytes).map_err(|e| e.to_string())
}

/// The error message of a figure: the file, then what went wrong.
fn about(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// x and y extents of the plotted data (y in log10 when `style.log_y`), with a margin below
/// and headroom above for the legend; `None` when there is nothing to plot.
fn data_ranges(fig: &Figure, series: &[Series], style: Style) -> Option<((f64, f64), (f64, f64))> {
    let (mut x0, mut x1) = fig.x_range.unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for (&x, &y) in s.x.iter().zip(s.y) {
            if !(x.is_finite() && y.is_finite()) || (style.log_y && y <= 0.0) {
                continue;
            }
            if fig.x_range.is_none() {
                x0 = x0.min(x);
                x1 = x1.max(x);
            } else if x < x0 || x > x1 {
                continue;
            }
            let y = if style.log_y { y.log10() } else { y };
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 >= x1 || y0 > y1 {
        return None;
    }
    if y0 >= y1 {
        y0 -= 1.0;
        y1 += 1.0;
    }
    let span = y1 - y0;
    // About one legend row (22 px of ~400) per series above the data, so that the legend
    // sits in empty space rather than on the curves.
    let headroom = if series.len() > 1 || series.iter().any(|s| !s.label.is_empty()) {
        0.08 + 0.07 * series.len() as f64
    } else {
        0.05
    };
    Some(((x0, x1), (y0 - 0.05 * span, y1 + headroom * span)))
}

/// Build the chart on `$area` with x range `$xr` and y coordinate spec `$yr`, then draw the
/// mesh (y labels as powers of ten when `$log`), the series (mapping each y with `$map`)
/// and the legend.
macro_rules! draw_chart {
    ($area:expr, $fig:expr, $series:expr, $xr:expr, $yr:expr, $map:expr, $log:expr) => {{
        let (x0, x1) = $xr;
        let mut builder = ChartBuilder::on($area);
        builder
            .margin(18)
            .x_label_area_size(if $fig.x_label.is_empty() { 30 } else { 50 })
            .y_label_area_size(85);
        if !$fig.title.is_empty() {
            builder.caption($fig.title, (FONT, 22));
        }
        let mut chart = builder.build_cartesian_2d(x0..x1, $yr)?;
        let log_fmt = |v: &f64| format!("{v:.0e}");
        let mut mesh = chart.configure_mesh();
        mesh.x_desc($fig.x_label)
            .y_desc($fig.y_label)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235));
        if $log {
            mesh.y_label_formatter(&log_fmt);
        }
        mesh.draw()?;
        let mut labelled = false;
        for (i, s) in $series.iter().enumerate() {
            let color = palette(i);
            let pts: Vec<(f64, f64)> =
                s.x.iter()
                    .zip(s.y)
                    .filter_map(|(&x, &y)| {
                        let y = $map(y)?;
                        (x.is_finite() && y.is_finite() && x >= x0 && x <= x1).then_some((x, y))
                    })
                    .collect();
            let drawn = chart.draw_series(LineSeries::new(
                pts,
                color.stroke_width(if i == 0 { 2 } else { 1 }),
            ))?;
            if !s.label.is_empty() {
                labelled = true;
                drawn.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
                });
            }
        }
        if labelled {
            chart
                .configure_series_labels()
                .label_font((FONT, 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()?;
        }
    }};
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    fig: &Figure,
    series: &[Series],
    style: Style,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let Some((xr, (y0, y1))) = data_ranges(fig, series, style) else {
        return Ok(());
    };
    if style.log_y {
        let (lo, hi) = (10f64.powf(y0), 10f64.powf(y1));
        draw_chart!(
            area,
            fig,
            series,
            xr,
            (lo..hi).log_scale(),
            |y: f64| (y > 0.0).then_some(y),
            true
        );
    } else {
        draw_chart!(area, fig, series, xr, y0..y1, |y: f64| Some(y), false);
    }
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
        let out = Outputs::new();
        lines(
            &out,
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
        assert!(!path.exists(), "written before the commit");
        out.commit().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn log_axis_and_stacked_panels() {
        let dir = std::env::temp_dir().join(format!("mooring-plot-log-{}", std::process::id()));
        let f: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
        let psd: Vec<f64> = f.iter().map(|f| 1e6 * (-f * 3.0).exp() + 1.0).collect();
        let fig = Figure {
            title: "log",
            x_label: "f [Hz]",
            y_label: "PSD [kN^2 s]",
            ..Default::default()
        };
        let s = [Series {
            label: "psd".into(),
            x: &f,
            y: &psd,
        }];
        let p = dir.join("log.png");
        let out = Outputs::new();
        lines_styled(&out, &p, &fig, &s, Style { log_y: true }).unwrap();
        out.commit().unwrap();
        assert_eq!(&std::fs::read(&p).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
        // Nothing positive: nothing to draw on a log axis.
        let neg: Vec<f64> = psd.iter().map(|v| -v).collect();
        let s_neg = [Series {
            label: "neg".into(),
            x: &f,
            y: &neg,
        }];
        let out = Outputs::new();
        assert!(lines_styled(
            &out,
            &dir.join("neg.png"),
            &fig,
            &s_neg,
            Style { log_y: true }
        )
        .is_err());
        let p = dir.join("stacked.png");
        stacked(
            &out,
            &p,
            "stacked",
            "t [s]",
            None,
            &[
                Panel {
                    y_label: "x [m]",
                    series: vec![Series {
                        label: "x".into(),
                        x: &f,
                        y: &psd,
                    }],
                },
                Panel {
                    y_label: "v [m/s]",
                    series: vec![Series {
                        label: "v".into(),
                        x: &f,
                        y: &neg,
                    }],
                },
            ],
            (600, 500),
        )
        .unwrap();
        assert!(stacked(&out, &dir.join("none.png"), "t", "x", None, &[], (600, 500)).is_err());
        out.commit().unwrap();
        assert_eq!(&std::fs::read(&p).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
        assert!(!dir.join("neg.png").exists() && !dir.join("none.png").exists());
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn refuses_empty_data() {
        let p = std::env::temp_dir().join("mooring-plot-empty.png");
        assert!(lines(&Outputs::new(), &p, &Figure::default(), &[]).is_err());
    }
}
