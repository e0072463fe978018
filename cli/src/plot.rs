//! Plots of swims, like the paper's figures 7 and 8: head and tail paths with
//! body outlines at a few instants, on axes of equal scale. Two views, one above
//! the other on the same x scale: from above (x-y, outlines of half-width a) and
//! from the side (x-z, outlines of half-height b, z up).
//!
//! SVG and PNG carry the same title, axis labels, ticks and legend: the PNG's
//! text is rasterised from the font of [`crate::fonts`], not a system font.
use std::path::Path;

use anyhow::{Result, anyhow, bail};
use eelswimmer::Swimmer;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

type Point = (f64, f64);
type Point3 = [f64; 3];

/// What a plot shows, recorded during a run; world frame, m.
#[derive(Clone, Debug, Default)]
pub struct SwimTrace {
    pub head: Vec<Point3>,
    pub tail: Vec<Point3>,
    /// (time, closed outline of the body seen from above).
    pub outlines: Vec<(f64, Vec<Point3>)>,
    /// (time, closed outline of the body seen from the side).
    pub side_outlines: Vec<(f64, Vec<Point3>)>,
}

impl SwimTrace {
    /// Appends the head and tail positions, and the outlines if `keep_outline`.
    pub fn record(&mut self, swimmer: &Swimmer, keep_outline: bool) {
        let o = swimmer.outputs();
        self.head.push([o.head_x, o.head_y, o.head_z]);
        self.tail.push([o.tail_x, o.tail_y, o.tail_z]);
        if keep_outline {
            self.outlines.push((swimmer.time(), swimmer.outline()));
            self.side_outlines
                .push((swimmer.time(), swimmer.side_outline()));
        }
    }

    fn outlines_in(&self, view: View) -> &[(f64, Vec<Point3>)] {
        match view {
            View::Top => &self.outlines,
            View::Side => &self.side_outlines,
        }
    }

    /// Every point the view draws, projected.
    fn points(&self, view: View) -> impl Iterator<Item = Point> + '_ {
        let outlines = self.outlines_in(view).iter().flat_map(|(_, o)| o.iter());
        self.head
            .iter()
            .chain(&self.tail)
            .chain(outlines)
            .map(move |p| view.project(p))
    }
}

/// A projection of the world onto a plane seen from outside.
#[derive(Clone, Copy, Debug, PartialEq)]
enum View {
    /// From above: (x, y).
    Top,
    /// From the side (from -y, so z points up): (x, z).
    Side,
}

impl View {
    fn project(self, p: &Point3) -> Point {
        match self {
            View::Top => (p[0], p[1]),
            View::Side => (p[0], p[2]),
        }
    }

    fn vertical_label(self) -> &'static str {
        match self {
            View::Top => "y (m)",
            View::Side => "z (m), up",
        }
    }

    fn name(self) -> &'static str {
        match self {
            View::Top => "top view",
            View::Side => "side view",
        }
    }
}

/// Image width in pixels; the height follows the data's aspect ratio.
const WIDTH: u32 = 1200;
const MARGIN: u32 = 20;
/// Space for tick labels (SVG only).
const LABEL_AREA: u32 = 60;
/// The strip above each panel that holds its title, px.
const TITLE_AREA: u32 = 40;

/// Draws `trace` to an .svg or .png file, chosen by the extension: the top view
/// above the side view, both with the same x range and metres per pixel.
pub fn plot_swim(path: &Path, title: &str, trace: &SwimTrace) -> Result<()> {
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let svg = match extension.to_ascii_lowercase().as_str() {
        "svg" => true,
        "png" => false,
        _ => bail!(
            "--plot {}: the file name must end in .svg or .png",
            path.display()
        ),
    };
    crate::fonts::register()?;
    let [top, side] = [View::Top, View::Side].map(|view| Bounds::of(trace.points(view)));
    let (Some(top), Some(side)) = (top, side) else {
        bail!("nothing to plot");
    };
    // Both panels span the same x range, so one metre is as long in either.
    let x = (top.x.0.min(side.x.0), top.x.1.max(side.x.1));
    let panels = [
        (View::Top, Layout::new(Bounds { x, y: top.y })),
        (View::Side, Layout::new(Bounds { x, y: side.y })),
    ];
    let size = (WIDTH, panels.iter().map(|(_, l)| l.height).sum());
    if svg {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw_panels(&root, &panels, title, trace)
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw_panels(&root, &panels, title, trace)
    }
    .map_err(|e| anyhow!("cannot draw {}: {e}", path.display()))
}

type DrawResult = Result<(), Box<dyn std::error::Error + 'static>>;

fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[(View, Layout)],
    title: &str,
    trace: &SwimTrace,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let mut rest = root.clone();
    for (view, layout) in panels {
        let (panel, below) = rest.split_vertically(layout.height);
        let panel_title = format!("{}: {title}", view.name());
        draw(&panel, layout, *view, &panel_title, trace)?;
        rest = below;
    }
    root.present()?;
    Ok(())
}

/// The data's bounding box.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    x: (f64, f64),
    y: (f64, f64),
}

impl Bounds {
    fn of(points: impl Iterator<Item = Point>) -> Option<Self> {
        points.filter(|p| p.0.is_finite() && p.1.is_finite()).fold(
            None,
            |b: Option<Bounds>, (x, y)| {
                Some(match b {
                    None => Bounds {
                        x: (x, x),
                        y: (y, y),
                    },
                    Some(b) => Bounds {
                        x: (b.x.0.min(x), b.x.1.max(x)),
                        y: (b.y.0.min(y), b.y.1.max(y)),
                    },
                })
            },
        )
    }
}

/// Pixel sizes and data ranges chosen so one metre is as long along y as along x.
struct Layout {
    height: u32,
    x: (f64, f64),
    y: (f64, f64),
    label_area: u32,
    title_area: u32,
}

impl Layout {
    fn new(b: Bounds) -> Self {
        let (label_area, title_area) = (LABEL_AREA, TITLE_AREA);
        let pad = 0.05 * (b.x.1 - b.x.0).max(b.y.1 - b.y.0).max(0.1);
        let (x, y) = ((b.x.0 - pad, b.x.1 + pad), (b.y.0 - pad, b.y.1 + pad));
        let plot_width = f64::from(WIDTH - 2 * MARGIN - label_area);
        // Height from the aspect ratio, kept within sensible image proportions.
        let wanted = plot_width * (y.1 - y.0) / (x.1 - x.0);
        let plot_height = wanted.clamp(0.25 * plot_width, 1.5 * plot_width).round();
        let height = plot_height as u32 + 2 * MARGIN + label_area + title_area;
        // Widen whichever range is short so the metres per pixel agree.
        let scale = ((x.1 - x.0) / plot_width).max((y.1 - y.0) / plot_height);
        let widen = |r: (f64, f64), pixels: f64| {
            let (mid, half) = (0.5 * (r.0 + r.1), 0.5 * scale * pixels);
            (mid - half, mid + half)
        };
        Layout {
            height,
            x: widen(x, plot_width),
            y: widen(y, plot_height),
            label_area,
            title_area,
        }
    }
}

const HEAD_COLOUR: RGBColor = RGBColor(31, 119, 180);
const TAIL_COLOUR: RGBColor = RGBColor(214, 39, 40);
const BODY_COLOUR: RGBColor = RGBColor(60, 60, 60);

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    layout: &Layout,
    view: View,
    title: &str,
    trace: &SwimTrace,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    // The title gets its own strip so the plotting area has exactly the size Layout assumed.
    let (title_strip, body) = root.split_vertically(layout.title_area);
    let style = TextStyle::from((crate::fonts::FAMILY, 20).into_font())
        .pos(Pos::new(HPos::Center, VPos::Center));
    let centre = (
        WIDTH as i32 / 2,
        layout.title_area as i32 / 2 + MARGIN as i32 / 2,
    );
    title_strip.draw_text(title, &style, centre)?;
    let mut chart = ChartBuilder::on(&body)
        .margin(MARGIN)
        .x_label_area_size(layout.label_area)
        .y_label_area_size(layout.label_area)
        .build_cartesian_2d(layout.x.0..layout.x.1, layout.y.0..layout.y.1)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc(view.vertical_label())
        .label_style((crate::fonts::FAMILY, 16))
        .axis_desc_style((crate::fonts::FAMILY, 18))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;

    for (_, outline) in trace.outlines_in(view) {
        let outline: Vec<Point> = outline.iter().map(|p| view.project(p)).collect();
        let closed = outline.iter().chain(outline.first()).copied();
        chart.draw_series(std::iter::once(Polygon::new(
            outline.clone(),
            BODY_COLOUR.mix(0.12).filled(),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            closed.collect::<Vec<_>>(),
            BODY_COLOUR.stroke_width(1),
        )))?;
    }
    let head = chart.draw_series(LineSeries::new(
        trace.head.iter().map(|p| view.project(p)),
        HEAD_COLOUR.stroke_width(2),
    ))?;
    head.label("head (nose) path")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], HEAD_COLOUR.stroke_width(2)));
    let tail = chart.draw_series(LineSeries::new(
        trace.tail.iter().map(|p| view.project(p)),
        TAIL_COLOUR.stroke_width(1),
    ))?;
    tail.label("tail tip path")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], TAIL_COLOUR));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font((crate::fonts::FAMILY, 16))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_gives_equal_metres_per_pixel_on_both_axes() {
        let b = Bounds {
            x: (0.0, 16.0),
            y: (-1.0, 2.0),
        };
        let l = Layout::new(b);
        let plot_w = f64::from(WIDTH - 2 * MARGIN - l.label_area);
        let plot_h = f64::from(l.height - 2 * MARGIN - l.label_area - l.title_area);
        let sx = (l.x.1 - l.x.0) / plot_w;
        let sy = (l.y.1 - l.y.0) / plot_h;
        assert!((sx - sy).abs() < 1e-12 * sx, "{sx} {sy}");
        assert!(l.x.0 <= b.x.0 && l.x.1 >= b.x.1 && l.y.0 <= b.y.0 && l.y.1 >= b.y.1);
    }
}
