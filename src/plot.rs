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
            for s in &self.series {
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
                            PathElement::new(
                                vec![(x, y), (x + 8, y)],
                                legend_colour.stroke_width(2),
                            )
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
                            PathElement::new(
                                vec![(x, y), (x + 20, y)],
                                legend_colour.stroke_width(2),
                            )
                        });
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(OutputError::encode)?;
            root.present().map_err(OutputError::encode)?;
        }
        Ok(svg)
    }

    pub fn write(&self, path: &Path) -> Result<(), OutputError> {
        crate::files::write_atomic(path, self.render()?.as_bytes())
    }
}
