//! SVG line plots (plotters), for results a person would rather look at than read.

use std::path::Path;

use plotters::prelude::*;

use crate::files::OutputError;

/// One curve: points, a legend label, and whether it is drawn dashed (imaginary parts).
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
    /// Index into the colour palette; curves of the same quantity share a colour.
    pub colour: usize,
    /// Draw markers only (sampled data) instead of a line.
    pub markers: bool,
}

pub struct Figure<'a> {
    pub title: String,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: Vec<Series>,
    /// Where the legend goes.
    pub legend: Corner,
}

/// A corner of the plot area (for the legend).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Corner {
    #[default]
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

impl Corner {
    fn position(self) -> SeriesLabelPosition {
        match self {
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
        }
    }

    /// The corner where a legend box (about half the plot's width and a third of its
    /// height) covers the fewest of `points` (the first of equals, upper right first).
    pub fn emptiest(points: &[(f64, f64)]) -> Corner {
        let x = bounds(points.iter().map(|p| p.0));
        let y = bounds(points.iter().map(|p| p.1));
        let (w, h) = (0.5 * (x.1 - x.0), 0.35 * (y.1 - y.0));
        let count = |right: bool, upper: bool| {
            points
                .iter()
                .filter(|p| {
                    let in_x = if right {
                        p.0 >= x.1 - w
                    } else {
                        p.0 <= x.0 + w
                    };
                    let in_y = if upper {
                        p.1 >= y.1 - h
                    } else {
                        p.1 <= y.0 + h
                    };
                    in_x && in_y
                })
                .count()
        };
        [
            (Corner::UpperRight, count(true, true)),
            (Corner::UpperLeft, count(false, true)),
            (Corner::LowerRight, count(true, false)),
            (Corner::LowerLeft, count(false, false)),
        ]
        .into_iter()
        .min_by_key(|(_, n)| *n)
        .map(|(c, _)| c)
        .unwrap_or_default()
    }
}

fn bounds(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

impl Figure<'_> {
    /// Renders to an SVG string (written atomically by the caller).
    pub fn render(&self) -> Result<String, OutputError> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 520)).into_drawing_area();
            root.fill(&WHITE).map_err(OutputError::encode)?;
            let all = self.series.iter().flat_map(|s| s.points.iter());
            let x = bounds(all.clone().map(|p| p.0));
            let y = bounds(all.map(|p| p.1));
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 20))
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)
                .map_err(OutputError::encode)?;
            chart
                .configure_mesh()
                .x_desc(self.x_label)
                .y_desc(self.y_label)
                .draw()
                .map_err(OutputError::encode)?;
            draw_series(&mut chart, &self.series, self.legend)?;
            root.present().map_err(OutputError::encode)?;
        }
        Ok(svg)
    }

    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        crate::files::write_atomic(path, self.render()?.as_bytes())
    }
}

/// Draws `series` on a chart (lines, dashed lines or markers) with their legend.
fn draw_series<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Series],
    legend: Corner,
) -> Result<(), OutputError>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for s in series {
        let colour = Palette99::pick(s.colour).to_rgba();
        let legend_colour = colour;
        if s.markers {
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(OutputError::encode)?
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, legend_colour.filled()));
        } else if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    6,
                    4,
                    colour.stroke_width(2),
                ))
                .map_err(OutputError::encode)?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 8, y)], legend_colour.stroke_width(2))
                });
        } else {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(OutputError::encode)?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], legend_colour.stroke_width(2))
                });
        }
    }
    chart
        .configure_series_labels()
        .position(legend.position())
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(OutputError::encode)
}

/// The positive range of values on a log axis, a decade wide at least.
fn log_bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !(lo.is_finite() && hi > 0.0) {
        return (0.1, 1.0);
    }
    let hi = hi.max(lo * 10.0);
    (lo / 1.2, hi * 1.2)
}

/// One panel of a [`LogFigure`]: a y axis label, whether y is logarithmic, the curves.
pub struct Panel<'a> {
    pub y_label: &'a str,
    pub log_y: bool,
    pub series: Vec<Series>,
}

/// Panels stacked over one logarithmic x axis (Bode plots, spectra). Points with x <= 0 (or
/// y <= 0 on a log y axis) are left out.
pub struct LogFigure<'a> {
    pub title: String,
    pub x_label: &'a str,
    pub panels: Vec<Panel<'a>>,
}

impl LogFigure<'_> {
    pub fn render(&self) -> Result<String, OutputError> {
        let mut svg = String::new();
        {
            let height = 120 + 360 * self.panels.len() as u32;
            let root = SVGBackend::with_string(&mut svg, (800, height)).into_drawing_area();
            root.fill(&WHITE).map_err(OutputError::encode)?;
            let root = root
                .titled(&self.title, ("sans-serif", 20))
                .map_err(OutputError::encode)?;
            let areas = root.split_evenly((self.panels.len().max(1), 1));
            let x = log_bounds(
                self.panels
                    .iter()
                    .flat_map(|p| p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0))),
            );
            for (panel, area) in self.panels.iter().zip(&areas) {
                let keep =
                    |p: &(f64, f64)| p.0 > 0.0 && p.1.is_finite() && (!panel.log_y || p.1 > 0.0);
                let series: Vec<Series> = panel
                    .series
                    .iter()
                    .map(|s| Series {
                        label: s.label.clone(),
                        points: s.points.iter().copied().filter(keep).collect(),
                        dashed: s.dashed,
                        colour: s.colour,
                        markers: s.markers,
                    })
                    .collect();
                let ys = series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
                let mut builder = ChartBuilder::on(area);
                builder
                    .margin(15)
                    .x_label_area_size(45)
                    .y_label_area_size(75);
                if panel.log_y {
                    let y = log_bounds(ys);
                    let mut chart = builder
                        .build_cartesian_2d((x.0..x.1).log_scale(), (y.0..y.1).log_scale())
                        .map_err(OutputError::encode)?;
                    chart
                        .configure_mesh()
                        .x_desc(self.x_label)
                        .y_desc(panel.y_label)
                        .draw()
                        .map_err(OutputError::encode)?;
                    draw_series(&mut chart, &series, Corner::UpperRight)?;
                } else {
                    let y = bounds(ys);
                    let mut chart = builder
                        .build_cartesian_2d((x.0..x.1).log_scale(), y.0..y.1)
                        .map_err(OutputError::encode)?;
                    chart
                        .configure_mesh()
                        .x_desc(self.x_label)
                        .y_desc(panel.y_label)
                        .draw()
                        .map_err(OutputError::encode)?;
                    draw_series(&mut chart, &series, Corner::UpperRight)?;
                }
            }
            root.present().map_err(OutputError::encode)?;
        }
        Ok(svg)
    }

    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        crate::files::write_atomic(path, self.render()?.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::Corner;

    /// Points crowding the upper right and lower left leave the legend the upper left; with
    /// every corner as full, the upper right.
    #[test]
    fn legend_goes_to_the_emptiest_corner() {
        let crowded = [
            (1.0, 1.0),
            (0.9, 0.95),
            (0.0, 0.0),
            (0.1, 0.05),
            (0.95, 0.1),
        ];
        assert_eq!(Corner::emptiest(&crowded), Corner::UpperLeft);
        let square = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)];
        assert_eq!(Corner::emptiest(&square), Corner::UpperRight);
    }
}
