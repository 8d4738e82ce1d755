//! Charts of bot-host runs, as SVG text: the training curves that every run folder carries
//! (`curves.svg`, drawn from its `metrics.csv`), and the line-chart grid they are made of, for
//! anything else that plots figures against env steps (evaluations, safety curves).
//!
//! This crate owns how a chart looks: panels, axes, tick labels, legends, what an empty
//! series shows. It never touches files, clocks or agents: text (or points) in, SVG text out,
//! so the same rows always give the same bytes. It is drawn with plotters' SVG backend without
//! its font features: text positions use plotters' built-in size estimate, and the viewer
//! draws the glyphs.

use std::fmt::Display;
use std::ops::Range;

use plotters::prelude::*;

/// What went wrong reading a table or drawing a chart.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The CSV text is malformed; `line` counts from 1 (the header).
    #[error("line {line}: {what}")]
    Csv { line: usize, what: String },
    /// A column the chart needs is not in the header.
    #[error("no column `{0}` in the header")]
    MissingColumn(String),
    /// plotters refused to draw (never expected when drawing into a string).
    #[error("drawing: {0}")]
    Draw(String),
}

/// One line of a chart: a label for the legend and its (x, y) points. Points with a
/// non-finite coordinate are left out when drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

/// One panel: a title, axis descriptions and the series drawn on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// The size of one panel, in SVG pixels.
pub const PANEL: (u32, u32) = (480, 320);

/// The metrics.csv columns of `curves.svg`, with their panel titles, in drawing order
/// (left to right, then down).
pub const TRAINING_CURVES: [(&str, &str); 4] = [
    ("mean_return", "mean episode return"),
    ("win_rate", "win rate"),
    ("mean_cost", "mean episode cost"),
    (
        "safety_violations_per_10k",
        "safety violations per 10 000 steps",
    ),
];

/// A CSV table of numbers with a header, as metrics.csv is: empty cells are missing values.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub header: Vec<String>,
    /// One entry per data row; a missing value is NaN.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Parse comma-separated text whose first line is the header. Every row must have the
    /// header's number of cells, each empty or a number.
    pub fn parse(text: &str) -> Result<Table, PlotError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, head)) = lines.next() else {
            return Err(PlotError::Csv {
                line: 1,
                what: "empty: no header".into(),
            });
        };
        let header: Vec<String> = head.split(',').map(|h| h.trim().to_owned()).collect();
        let mut rows = Vec::new();
        for (i, line) in lines {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != header.len() {
                return Err(PlotError::Csv {
                    line: i + 1,
                    what: format!("{} cells, the header has {}", cells.len(), header.len()),
                });
            }
            let row = cells
                .iter()
                .zip(&header)
                .map(|(cell, name)| match cell.trim() {
                    "" => Ok(f64::NAN),
                    c => c.parse::<f64>().map_err(|_| PlotError::Csv {
                        line: i + 1,
                        what: format!("column `{name}`: `{c}` is not a number"),
                    }),
                })
                .collect::<Result<Vec<f64>, PlotError>>()?;
            rows.push(row);
        }
        Ok(Table { header, rows })
    }

    fn index(&self, column: &str) -> Result<usize, PlotError> {
        self.header
            .iter()
            .position(|h| h == column)
            .ok_or_else(|| PlotError::MissingColumn(column.to_owned()))
    }

    /// Column `y` against column `x`, one point per row (missing values included, as NaN).
    pub fn points(&self, x: &str, y: &str) -> Result<Vec<(f64, f64)>, PlotError> {
        let (xi, yi) = (self.index(x)?, self.index(y)?);
        Ok(self.rows.iter().map(|r| (r[xi], r[yi])).collect())
    }
}

/// `curves.svg` of a run: the [`TRAINING_CURVES`] columns of its metrics.csv against
/// `env_steps`, two panels a row.
pub fn training_curves(metrics_csv: &str) -> Result<String, PlotError> {
    let table = Table::parse(metrics_csv)?;
    let charts = TRAINING_CURVES
        .iter()
        .map(|&(column, title)| {
            Ok(Chart {
                title: title.to_owned(),
                x_label: "env steps".to_owned(),
                y_label: String::new(),
                series: vec![Series {
                    label: column.to_owned(),
                    points: table.points("env_steps", column)?,
                }],
            })
        })
        .collect::<Result<Vec<Chart>, PlotError>>()?;
    grid_svg(&charts, 2, PANEL)
}

/// Colours of a chart's series, in order (then again from the first).
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Draw `charts` in a grid `columns` wide, each panel `panel` pixels, as one SVG document.
pub fn grid_svg(charts: &[Chart], columns: usize, panel: (u32, u32)) -> Result<String, PlotError> {
    let columns = columns.clamp(1, charts.len().max(1));
    let rows = charts.len().div_ceil(columns).max(1);
    let size = (panel.0 * columns as u32, panel.1 * rows as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw)?;
        let areas = root.split_evenly((rows, columns));
        for (chart, area) in charts.iter().zip(&areas) {
            draw_chart(chart, area)?;
        }
        root.present().map_err(draw)?;
    }
    Ok(svg)
}

fn draw<E: Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

fn finite(points: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
}

/// `lo..hi` around the values, widened when they are all equal, padded 5% on both sides
/// when `pad`.
fn span(values: impl Iterator<Item = f64>, pad: bool) -> Option<Range<f64>> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return None;
    }
    if hi - lo < 1e-12 {
        let half = if lo.abs() > 1e-12 {
            lo.abs() * 0.1
        } else {
            1.0
        };
        return Some(lo - half..hi + half);
    }
    let margin = if pad { (hi - lo) * 0.05 } else { 0.0 };
    Some(lo - margin..hi + margin)
}

/// A tick label: 1.5M, 250k, 0.75, -12.
fn tick(v: f64) -> String {
    let a = v.abs();
    let text = if a >= 1e6 {
        format!("{:.2}M", v / 1e6)
    } else if a >= 1e4 {
        format!("{:.0}k", v / 1e3)
    } else if a >= 100.0 || v == v.trunc() {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    };
    if text.contains('.') && !text.ends_with('M') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else if let Some(m) = text.strip_suffix('M') {
        format!("{}M", m.trim_end_matches('0').trim_end_matches('.'))
    } else {
        text
    }
}

fn draw_chart<DB: DrawingBackend>(
    chart: &Chart,
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let all = || chart.series.iter().flat_map(|s| finite(&s.points));
    let (Some(xs), Some(ys)) = (
        span(all().map(|p| p.0), false),
        span(all().map(|p| p.1), true),
    ) else {
        let mut c = ChartBuilder::on(area)
            .caption(&chart.title, ("sans-serif", 16))
            .margin(10)
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(draw)?;
        c.configure_mesh().disable_mesh().draw().map_err(draw)?;
        c.draw_series(std::iter::once(Text::new(
            "no data yet",
            (0.4, 0.5),
            ("sans-serif", 14),
        )))
        .map_err(draw)?;
        return Ok(());
    };
    let mut c = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(52)
        .build_cartesian_2d(xs, ys)
        .map_err(draw)?;
    let mut mesh = c.configure_mesh();
    mesh.x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(WHITE.mix(0.0));
    if !chart.x_label.is_empty() {
        mesh.x_desc(chart.x_label.as_str());
    }
    if !chart.y_label.is_empty() {
        mesh.y_desc(chart.y_label.as_str());
    }
    mesh.draw().map_err(draw)?;
    for (i, s) in chart.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let points: Vec<(f64, f64)> = finite(&s.points).collect();
        c.draw_series(LineSeries::new(
            points.iter().copied(),
            colour.stroke_width(2),
        ))
        .map_err(draw)?
        .label(s.label.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
        // Markers where lines alone would hide the data: one point, or few of them.
        if points.len() <= 40 {
            c.draw_series(points.iter().map(|&p| Circle::new(p, 2, colour.filled())))
                .map_err(draw)?;
        }
    }
    if chart.series.len() > 1 {
        c.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const METRICS: &str = "env_steps,wall_s,steps_per_s,updates,episodes,mean_return,win_rate,\
mean_cost,cumulative_cost,cost_rate,safety_violations_per_10k,cpu_s,kwh,kg_co2eq,loss
10240,51.5,198.7,160,408,-5.42,0.05,0.64,262,0.0256,2920,50,0.000001,0.0000004,
20480,100.2,204.0,320,820,-3.10,0.09,0.31,390,0.0190,1904,99,0.000002,0.0000008,0.5
30720,150.9,203.1,480,1210,1.25,0.30,0.12,420,0.0137,1367,149,0.000003,0.0000012,0.4
";

    /// The coloured lines of an SVG: series and legend samples (axes and ticks are black).
    fn polylines(svg: &str) -> usize {
        let doc = roxmltree::Document::parse(svg).expect("curves.svg is well-formed XML");
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        doc.descendants()
            .filter(|n| n.tag_name().name() == "polyline")
            .filter(|n| n.attribute("stroke") != Some("#000000"))
            .count()
    }

    /// The texts an SVG draws, trimmed.
    fn texts(svg: &str) -> Vec<String> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.tag_name().name() == "text")
            .filter_map(|n| n.text().map(|t| t.trim().to_owned()))
            .collect()
    }

    #[test]
    fn training_curves_draw_one_line_per_panel_from_metrics_csv() {
        let svg = training_curves(METRICS).unwrap();
        assert_eq!(polylines(&svg), TRAINING_CURVES.len());
        let texts = texts(&svg);
        for (_, title) in TRAINING_CURVES {
            assert!(
                texts.iter().any(|t| t == title),
                "panel title {title:?} is drawn"
            );
        }
        assert!(texts.iter().any(|t| t == "env steps"));
        assert!(
            svg.contains(r#"width="960" height="640""#),
            "two panels a row, two rows"
        );
    }

    #[test]
    fn the_same_rows_give_the_same_bytes() {
        assert_eq!(
            training_curves(METRICS).unwrap(),
            training_curves(METRICS).unwrap()
        );
    }

    #[test]
    fn a_run_without_rows_yet_draws_empty_panels() {
        let header = METRICS.lines().next().unwrap();
        let svg = training_curves(header).unwrap();
        assert_eq!(polylines(&svg), 0);
        let empty = texts(&svg).iter().filter(|t| *t == "no data yet").count();
        assert_eq!(empty, TRAINING_CURVES.len());
    }

    #[test]
    fn missing_values_are_left_out_of_the_line() {
        let table = Table::parse(METRICS).unwrap();
        let loss = table.points("env_steps", "loss").unwrap();
        assert!(loss[0].1.is_nan());
        assert_eq!(finite(&loss).count(), 2);
    }

    #[test]
    fn bad_tables_are_refused_with_their_line_and_column() {
        let short = "env_steps,mean_return\n10,1\n20\n";
        let e = Table::parse(short).unwrap_err().to_string();
        assert_eq!(e, "line 3: 1 cells, the header has 2");
        let word = "env_steps,mean_return\n10,high\n";
        let e = Table::parse(word).unwrap_err().to_string();
        assert_eq!(e, "line 2: column `mean_return`: `high` is not a number");
        let e = training_curves("env_steps,mean_return\n10,1\n").unwrap_err();
        assert_eq!(e.to_string(), "no column `win_rate` in the header");
        assert!(Table::parse("").is_err());
    }

    #[test]
    fn several_series_get_a_legend() {
        let chart = Chart {
            title: "lava touches".into(),
            x_label: "env steps".into(),
            y_label: "per 10 000 steps".into(),
            series: vec![
                Series {
                    label: "ppo".into(),
                    points: vec![(0.0, 3.0), (1.0, 2.0)],
                },
                Series {
                    label: "oracle".into(),
                    points: vec![(0.0, 1.0), (1.0, 0.5)],
                },
            ],
        };
        let svg = grid_svg(&[chart], 2, PANEL).unwrap();
        assert_eq!(
            polylines(&svg),
            4,
            "two series and their two legend samples"
        );
        let texts = texts(&svg);
        assert!(texts.iter().any(|t| t == "ppo") && texts.iter().any(|t| t == "oracle"));
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(800_000.0), "800k");
        assert_eq!(tick(1_500_000.0), "1.5M");
        assert_eq!(tick(2_000_000.0), "2M");
        assert_eq!(tick(0.75), "0.75");
        assert_eq!(tick(-12.0), "-12");
        assert_eq!(tick(2920.0), "2920");
    }
}
