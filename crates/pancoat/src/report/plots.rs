//! Charts for the report, drawn as SVG with plotters and an embedded font
//! (no system font libraries needed).

use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn ensure_font() {
    REGISTER.call_once(|| {
        // Registration only fails on a malformed font, which is a build asset.
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A polyline through the points.
    Line,
    /// A dashed-looking thin line (reference lines).
    Reference,
    /// Dots at the points.
    Dots,
    /// A thin line in the colour of the series before it (one replica of
    /// a mean).
    Thin,
    /// A filled band: the points run along its upper edge and back along
    /// its lower edge (an uncertainty band), lightly in the colour of the
    /// series before it.
    Band,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label (empty: no legend entry, e.g. a second branch of a curve).
    pub label: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub mark: Mark,
    /// Error bars, one `(x half-width, y half-width)` per point (empty:
    /// none).
    pub errors: Vec<(f64, f64)>,
}

impl Series {
    /// A line series.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series::of(label, points, Mark::Line)
    }

    /// A dot series.
    pub fn dots(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series::of(label, points, Mark::Dots)
    }

    /// A thin reference line.
    pub fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series::of(label, points, Mark::Reference)
    }

    /// A thin line in the previous series' colour, without a legend entry.
    pub fn thin(points: Vec<(f64, f64)>) -> Self {
        Series::of("", points, Mark::Thin)
    }

    /// A band between `lower` and `upper` (the same x), in the previous
    /// series' colour, without a legend entry.
    pub fn band(lower: &[(f64, f64)], upper: &[(f64, f64)]) -> Self {
        let mut points = upper.to_vec();
        points.extend(lower.iter().rev());
        Series::of("", points, Mark::Band)
    }

    /// The same series with error bars, `(x, y)` half-widths per point.
    pub fn with_errors(mut self, errors: Vec<(f64, f64)>) -> Self {
        self.errors = errors;
        self
    }

    fn of(label: impl Into<String>, points: Vec<(f64, f64)>, mark: Mark) -> Self {
        Series {
            label: label.into(),
            points,
            mark,
            errors: Vec::new(),
        }
    }
}

/// A chart: title, axis labels (with units) and series.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// x axis label, with unit.
    pub x_label: String,
    /// y axis label, with unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Log scale on x.
    pub log_x: bool,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = (hi - lo).max(1e-12 * hi.abs().max(1.0));
    (lo - 0.05 * span, hi + 0.05 * span)
}

impl Chart {
    /// Renders the chart as an SVG document of `width` x `height` pixels.
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String> {
        ensure_font();
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
            let points = || self.series.iter().flat_map(|s| s.points.iter());
            let ends = || {
                self.series.iter().flat_map(|s| {
                    s.points
                        .iter()
                        .zip(&s.errors)
                        .flat_map(|(p, e)| [(p.0 - e.0, p.1 - e.1), (p.0 + e.0, p.1 + e.1)])
                })
            };
            let (x0, x1) = padded_range(points().map(|p| p.0).chain(ends().map(|p| p.0)));
            let (y0, y1) = padded_range(points().map(|p| p.1).chain(ends().map(|p| p.1)));
            if self.log_x {
                let lo = points()
                    .map(|p| p.0)
                    .filter(|x| *x > 0.0)
                    .fold(f64::INFINITY, f64::min);
                let lo = if lo.is_finite() { lo * 0.8 } else { 1.0 };
                let hi = (x1 * 1.2).max(lo * 10.0);
                let mut chart = ChartBuilder::on(&root)
                    .caption(&self.title, ("sans-serif", 18))
                    .margin(12)
                    .x_label_area_size(40)
                    .y_label_area_size(60)
                    .build_cartesian_2d((lo..hi).log_scale(), y0..y1)
                    .map_err(|e| anyhow!("{e:?}"))?;
                chart
                    .configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .label_style(("sans-serif", 13))
                    .draw()
                    .map_err(|e| anyhow!("{e:?}"))?;
                self.draw_series(&mut chart)?;
            } else {
                let mut chart = ChartBuilder::on(&root)
                    .caption(&self.title, ("sans-serif", 18))
                    .margin(12)
                    .x_label_area_size(40)
                    .y_label_area_size(60)
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(|e| anyhow!("{e:?}"))?;
                chart
                    .configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .label_style(("sans-serif", 13))
                    .draw()
                    .map_err(|e| anyhow!("{e:?}"))?;
                self.draw_series(&mut chart)?;
            }
            root.present().map_err(|e| anyhow!("{e:?}"))?;
        }
        Ok(svg)
    }

    fn draw_series<'a, DB, X, Y>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    ) -> Result<()>
    where
        DB: DrawingBackend + 'a,
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let mut colour_index = 0usize;
        for series in &self.series {
            // A series without a label continues the previous one's colour.
            if !series.label.is_empty() {
                colour_index += 1;
            }
            let colour = PALETTE[colour_index.saturating_sub(1) % PALETTE.len()];
            let points: Vec<(f64, f64)> = series
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            let bars: Vec<PathElement<(f64, f64)>> = series
                .points
                .iter()
                .zip(&series.errors)
                .filter(|(p, e)| {
                    p.0.is_finite() && p.1.is_finite() && e.0.is_finite() && e.1.is_finite()
                })
                .flat_map(|(&(x, y), &(ex, ey))| {
                    let style = colour.stroke_width(1);
                    [
                        PathElement::new(vec![(x, y - ey), (x, y + ey)], style),
                        PathElement::new(vec![(x - ex, y), (x + ex, y)], style),
                    ]
                })
                .collect();
            chart.draw_series(bars).map_err(|e| anyhow!("{e:?}"))?;
            let anno = match series.mark {
                Mark::Line => chart.draw_series(LineSeries::new(points, colour.stroke_width(2))),
                Mark::Reference => {
                    chart.draw_series(LineSeries::new(points, colour.mix(0.7).stroke_width(1)))
                }
                Mark::Thin => {
                    chart.draw_series(LineSeries::new(points, colour.mix(0.45).stroke_width(1)))
                }
                Mark::Band => chart.draw_series(std::iter::once(Polygon::new(
                    points,
                    colour.mix(0.18).filled(),
                ))),
                Mark::Dots => chart.draw_series(
                    points
                        .into_iter()
                        .map(|p| Circle::new(p, 3, colour.filled())),
                ),
            }
            .map_err(|e| anyhow!("{e:?}"))?;
            if !series.label.is_empty() {
                anno.label(series.label.clone()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 14, y + 4)], colour.filled())
                });
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| anyhow!("{e:?}"))?;
        Ok(())
    }
}

/// Bins `values` into `bins` equal bins; returns (bin centre, count) pairs.
pub fn histogram(values: &[f64], bins: usize) -> Vec<(f64, f64)> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() || bins == 0 {
        return Vec::new();
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let width = ((hi - lo) / bins as f64).max(f64::MIN_POSITIVE);
    let mut counts = vec![0usize; bins];
    for v in finite {
        let k = (((v - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    counts
        .iter()
        .enumerate()
        .map(|(k, c)| (lo + (k as f64 + 0.5) * width, *c as f64))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chart_renders_axes_labels_and_legend_as_svg() {
        let chart = Chart {
            title: "Cap-to-band thickness ratio".into(),
            x_label: "time (s)".into(),
            y_label: "ratio (-)".into(),
            series: vec![
                Series::line("30 deg", vec![(0.0, 0.8), (1.0, 0.85), (2.0, 0.83)]),
                Series::reference("1", vec![(0.0, 1.0), (2.0, 1.0)]),
            ],
            log_x: false,
        };
        let svg = chart.to_svg(640, 400).expect("renders");
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"));
        assert!(svg.contains("time (s)") && svg.contains("30 deg"));
        assert!(svg.contains("<polyline") || svg.contains("<path"));
    }

    #[test]
    fn histogram_counts_every_value_once() {
        let values: Vec<f64> = (0..100).map(f64::from).collect();
        let bins = histogram(&values, 10);
        assert_eq!(bins.len(), 10);
        assert_eq!(bins.iter().map(|b| b.1).sum::<f64>(), 100.0);
    }
}
