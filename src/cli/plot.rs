//! The CLI's figures as SVG, drawn by `plotters`: line charts (time histories, sweeps with an
//! allowable band) and horizontal bar charts (rankings). Axis ticks fall on round numbers
//! (1, 2, 5 × 10ᵏ), every axis carries its quantity and unit, the legend sits on a white box.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Solid,
    Dashed,
    /// Markers joined by a thin line.
    Markers,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

/// A line chart with optional shaded band (x, low, high).
#[derive(Debug, Clone, Default)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub band: Vec<(f64, f64, f64)>,
}

const SIZE: (u32, u32) = (820, 500);
const COLOURS: [RGBColor; 6] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x17, 0xbe, 0xcf),
];
const FONT: &str = "sans-serif";

/// Draws into an SVG string; a drawing error (none is expected for a string backend) leaves
/// the figure as far as it got, with the error as an XML comment.
fn svg(draw: impl FnOnce(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>) -> String {
    let mut out = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| e.to_string())
            .and_then(|()| draw(&root))
            .and_then(|()| root.present().map_err(|e| e.to_string()))
    };
    if let Err(e) = result {
        out.push_str(&format!(
            "<!-- drawing failed: {} -->\n",
            e.replace("--", "- -")
        ));
    }
    out
}

impl LineChart {
    pub fn svg(&self) -> String {
        svg(|root| self.draw(root))
    }

    fn draw(&self, root: &DrawingArea<SVGBackend, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<_>| e.to_string();
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .chain(self.band.iter().map(|b| b.0));
        let ys = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(self.band.iter().flat_map(|b| [b.1, b.2]));
        let (x0, x1) = range(xs);
        let (y0, y1) = range(ys);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 16))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(84)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_labels(7)
            .y_labels(7)
            .y_label_formatter(&|v| tick_label(*v, y1 - y0))
            .x_label_formatter(&|v| tick_label(*v, x1 - x0))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(0xe4, 0xe4, 0xe4))
            .label_style((FONT, 12))
            .draw()
            .map_err(err)?;
        if !self.band.is_empty() {
            let outline: Vec<(f64, f64)> = self
                .band
                .iter()
                .map(|b| (b.0, b.2))
                .chain(self.band.iter().rev().map(|b| (b.0, b.1)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    outline,
                    COLOURS[2].mix(0.15).filled(),
                )))
                .map_err(err)?
                .label("allowable band")
                .legend(|(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 22, y + 5)], COLOURS[2].mix(0.15).filled())
                });
        }
        for (i, s) in self.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let line = colour.stroke_width(if s.style == Style::Markers { 1 } else { 2 });
            match s.style {
                Style::Solid | Style::Markers => {
                    chart
                        .draw_series(LineSeries::new(s.points.iter().copied(), line))
                        .map_err(err)?
                        .label(&s.name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(3))
                        });
                }
                Style::Dashed => {
                    chart
                        .draw_series(DashedLineSeries::new(s.points.iter().copied(), 7, 4, line))
                        .map_err(err)?
                        .label(&s.name)
                        .legend(move |(x, y)| {
                            DashedPathElement::new(
                                [(x, y), (x + 22, y)],
                                7,
                                4,
                                colour.stroke_width(3),
                            )
                        });
                }
            }
            if s.style == Style::Markers {
                chart
                    .draw_series(
                        s.points
                            .iter()
                            .map(|&p| Circle::new(p, 3.5, colour.filled())),
                    )
                    .map_err(err)?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(0xb0, 0xb0, 0xb0))
            .label_font((FONT, 12))
            .draw()
            .map_err(err)
    }
}

/// A horizontal bar chart of labelled values.
#[derive(Debug, Clone, Default)]
pub struct BarChart {
    pub title: String,
    pub value_label: String,
    pub bars: Vec<(String, f64)>,
    /// A reference line (e.g. the allowable error), drawn dashed.
    pub reference: Option<(String, f64)>,
}

impl BarChart {
    pub fn svg(&self) -> String {
        svg(|root| self.draw(root))
    }

    fn draw(&self, root: &DrawingArea<SVGBackend, Shift>) -> Result<(), String> {
        let err = |e: DrawingAreaErrorKind<_>| e.to_string();
        let n = self.bars.len().max(1);
        let max = self
            .bars
            .iter()
            .map(|b| b.1)
            .chain(self.reference.iter().map(|r| r.1))
            .filter(|v| v.is_finite())
            .fold(0.0_f64, f64::max);
        let top = if max > 0.0 { 1.12 * max } else { 1.0 };
        let names: Vec<&str> = self.bars.iter().map(|b| b.0.as_str()).collect();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 16))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(200)
            .build_cartesian_2d(0.0..top, (0..n).into_segmented())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(&self.value_label)
            .x_labels(7)
            .x_label_formatter(&|v| tick_label(*v, top))
            .y_labels(n)
            .y_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) => {
                    names.get(*i).map_or_else(String::new, |s| (*s).to_owned())
                }
                _ => String::new(),
            })
            .disable_y_mesh()
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(0xe4, 0xe4, 0xe4))
            .label_style((FONT, 12))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(self.bars.iter().enumerate().map(|(i, (_, v))| {
                let v = if v.is_finite() { v.max(0.0) } else { 0.0 };
                let mut bar = Rectangle::new(
                    [
                        (0.0, SegmentValue::Exact(i)),
                        (v, SegmentValue::Exact(i + 1)),
                    ],
                    COLOURS[0].filled(),
                );
                bar.set_margin(4, 4, 0, 0);
                bar
            }))
            .map_err(err)?;
        chart
            .draw_series(self.bars.iter().enumerate().map(|(i, (_, v))| {
                Text::new(
                    format!("{v:.4}"),
                    (v.max(0.0) + 0.01 * top, SegmentValue::CenterOf(i)),
                    (FONT, 12),
                )
            }))
            .map_err(err)?;
        if let Some((name, v)) = &self.reference {
            let red = COLOURS[1];
            chart
                .draw_series(DashedLineSeries::new(
                    [(*v, SegmentValue::Exact(0)), (*v, SegmentValue::Exact(n))],
                    6,
                    4,
                    red.stroke_width(2),
                ))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], red.stroke_width(2))
                });
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(0xb0, 0xb0, 0xb0))
                .label_font((FONT, 12))
                .draw()
                .map_err(err)?;
        }
        Ok(())
    }
}

/// A tick value without the round-off of its computation (0.30000000000000004 → 0.3, and
/// 1.4e-17 on an axis spanning 0.2 → 0) and in scientific notation only where plain digits
/// would be long.
fn tick_label(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    let rounded = format!("{v:.10e}").parse::<f64>().unwrap_or(v);
    let magnitude = rounded.abs();
    if (1e-3..1e7).contains(&magnitude) {
        let text = format!("{rounded:.6}");
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        let text = format!("{rounded:e}");
        text.replace("e", "×10^")
    }
}

/// The data range with 4 % padding; a flat or empty range gets a unit-sized window.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo <= 1e-12 * lo.abs().max(1.0) {
        (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
    } else {
        let pad = 0.04 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tick labels of the x axis: numbers centred under the plot area (the y axis's are
    /// right-aligned, the legend's left-aligned).
    fn x_tick_values(svg: &str) -> Vec<f64> {
        svg.split("<text")
            .skip(1)
            .filter(|t| t.contains("text-anchor=\"middle\"") && t.contains("dy=\"0.76em\""))
            .filter_map(|t| t.split('>').nth(1)?.split('<').next()?.trim().parse().ok())
            .collect()
    }

    #[test]
    fn ticks_fall_on_round_numbers_and_labels_carry_units() {
        let chart = LineChart {
            title: "t".into(),
            x_label: "time [s]".into(),
            y_label: "M [N·m]".into(),
            series: vec![Series {
                name: "linear".into(),
                points: (0..=40)
                    .map(|i| (0.0137 * i as f64, 1.234e6 * (0.3 * i as f64).sin()))
                    .collect(),
                style: Style::Solid,
            }],
            band: Vec::new(),
        };
        let svg = chart.svg();
        assert!(svg.contains("time [s]") && svg.contains("M [N·m]"), "{svg}");
        let x = x_tick_values(&svg);
        assert!(x.len() >= 4, "{x:?}");
        let step = x[1] - x[0];
        let mantissa = step / 10f64.powf(step.log10().floor());
        assert!(
            [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
            "step {step} of {x:?}"
        );
        for v in &x {
            let k = v / step;
            assert!(
                (k - k.round()).abs() < 1e-9,
                "tick {v} is not a multiple of {step}"
            );
        }
    }

    #[test]
    fn tick_labels_drop_round_off() {
        assert_eq!(tick_label(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick_label(1.3877787807814457e-17, 0.2), "0");
        assert_eq!(tick_label(-2.0, 1.0), "-2");
        assert_eq!(tick_label(0.0, 1.0), "0");
        assert_eq!(tick_label(250_000.0, 1.0), "250000");
        assert_eq!(tick_label(2.5e7, 1.0), "2.5×10^7");
        assert_eq!(tick_label(2.0e7, 1.0), "2×10^7");
    }
}
