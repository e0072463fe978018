//! `eel calibrate`: the paper's identification process (section 2.2). Fits
//! `hydro.cp` to a glide curve and `hydro.cd2` and `hydro.cf_scale` to steady
//! swimming results by least squares, each evaluation a simulation; prints the
//! values with their confidence intervals (or why the data cannot determine
//! them) and writes `DIR/calibration.json` and the plot `DIR/calibration.svg`.
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::Args;
use eel_design::calibrate::{
    Calibration, CalibrationSettings, Coefficient, GlideCurve, Observations, Residual, Series,
    SwimPoint, calibrate,
};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;
use serde::Deserialize;

use crate::config::{self, RunConfig};

#[derive(Args)]
#[command(group(clap::ArgGroup::new("data").required(true).multiple(true).args(["glide", "swim"])))]
pub struct CalibrateArgs {
    /// Glide curve, CSV `time,speed` (s, m/s): a straight body released at the
    /// first row's speed; the later rows are fitted.
    #[arg(long, value_name = "FILE")]
    pub glide: Option<PathBuf>,
    /// Steady swims, CSV `amplitude,alpha,wavelength,frequency,speed[,power]`
    /// (law 1 gaits; speed the stabilised cycle mean speed, m/s; power the
    /// cycle mean fluid power, W).
    #[arg(long, value_name = "FILE")]
    pub swim: Option<PathBuf>,
    /// Directory for calibration.json and calibration.svg.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Coefficients to fit, among cp, cd2, cf_scale (default: cp with a glide,
    /// cd2 and cf_scale with swims).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub fit: Vec<Coefficient>,
    /// Body, fluid, solver and starting coefficients (an `eel simulate` TOML;
    /// its inputs and schedule are not used).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Worker threads (0: one per core); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// No progress display.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GlideRow {
    time: f64,
    speed: f64,
}

pub fn run(args: CalibrateArgs) -> Result<()> {
    let observations = read_observations(&args)?;
    let mut settings = CalibrationSettings {
        fit: args.fit.clone(),
        threads: args.threads,
        ..CalibrationSettings::default()
    };
    if let Some(path) = &args.config {
        settings.evaluation.params = RunConfig::from_file(path)?.params;
    }
    config::check_params(&settings.evaluation.params)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let bar = progress(args.quiet);
    let started = Instant::now();
    let result = calibrate(&observations, &settings, &mut |iteration, cost| {
        bar.set_message(format!(
            "iteration {iteration}, sum of scaled residuals^2 {cost:.4e}"
        ));
    });
    bar.finish_and_clear();
    let calibration = result?;
    print_report(&calibration, settings.uncertainty.confidence);
    println!(
        "{} model evaluations in {:.1} s",
        calibration.evaluations,
        started.elapsed().as_secs_f64()
    );
    let json = args.out.join("calibration.json");
    std::fs::write(&json, calibration.to_json())
        .with_context(|| format!("writing {}", json.display()))?;
    let svg = args.out.join("calibration.svg");
    plot(&svg, &calibration)?;
    println!("wrote {} and {}", json.display(), svg.display());
    Ok(())
}

fn read_observations(args: &CalibrateArgs) -> Result<Observations> {
    let glide = args
        .glide
        .as_deref()
        .map(|path| {
            let rows: Vec<GlideRow> = read_csv(path)?;
            Ok::<_, anyhow::Error>(GlideCurve {
                times: rows.iter().map(|r| r.time).collect(),
                speeds: rows.iter().map(|r| r.speed).collect(),
            })
        })
        .transpose()?;
    let swim = match &args.swim {
        Some(path) => read_csv::<SwimPoint>(path)?,
        None => Vec::new(),
    };
    let observations = Observations { glide, swim };
    observations.validate()?;
    Ok(observations)
}

/// Every row of a CSV with a header; errors name the file and the row.
fn read_csv<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<Vec<T>> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let rows = reader
        .deserialize()
        .collect::<Result<Vec<T>, _>>()
        .with_context(|| format!("in {}", path.display()))?;
    if rows.is_empty() {
        bail!("{} has no data rows", path.display());
    }
    Ok(rows)
}

fn progress(quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{elapsed:>4} {spinner} {msg}").expect("a valid template"),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

fn print_report(c: &Calibration, confidence: f64) {
    let a = &c.assessment;
    println!(
        "{:<10}{:>12}{:>14}{:>14}{:>14}  note",
        "coef", "start", "value", "ci_low", "ci_high"
    );
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
    for fc in &c.coefficients {
        let iv = &fc.interval;
        let note = iv
            .undetermined
            .as_deref()
            .map_or(String::new(), |w| format!("CANNOT DETERMINE: {w}"));
        println!(
            "{:<10}{:>12.6}{:>14.6}{:>14}{:>14}  {note}",
            fc.coefficient.name(),
            fc.start,
            fc.value,
            f(iv.ci_low),
            f(iv.ci_high),
        );
    }
    println!(
        "{:.0} % intervals; {} observations, {} degrees of freedom, condition number {:.3e}, stop: {:?} after {} iterations",
        100.0 * confidence,
        a.observations,
        a.degrees_of_freedom,
        a.condition_number,
        c.stop,
        c.iterations
    );
    for series in [Series::GlideSpeed, Series::SwimSpeed, Series::SwimPower] {
        let rows: Vec<&Residual> = c.residuals.iter().filter(|r| r.series == series).collect();
        if rows.is_empty() {
            continue;
        }
        let rms = |pick: fn(&Residual) -> f64| {
            (rows
                .iter()
                .map(|r| (pick(r) / r.observed - 1.0).powi(2))
                .sum::<f64>()
                / rows.len() as f64)
                .sqrt()
        };
        println!(
            "{:<12} {:>3} points: rms relative residual {:.3} % fitted, {:.3} % at the start",
            series_label(series),
            rows.len(),
            100.0 * rms(|r| r.fitted),
            100.0 * rms(|r| r.initial)
        );
    }
}

fn series_label(s: Series) -> &'static str {
    match s {
        Series::GlideSpeed => "glide speed",
        Series::SwimSpeed => "swim speed",
        Series::SwimPower => "swim power",
    }
}

fn series_unit(s: Series) -> &'static str {
    match s {
        Series::GlideSpeed => "glide speed (m/s)",
        Series::SwimSpeed => "swim speed (m/s)",
        Series::SwimPower => "swim power (W)",
    }
}

/// One panel per series: observed points, the model at the start (red) and at the fit (blue).
fn plot(path: &Path, c: &Calibration) -> Result<()> {
    crate::fonts::register()?;
    let present: Vec<Series> = [Series::GlideSpeed, Series::SwimSpeed, Series::SwimPower]
        .into_iter()
        .filter(|s| c.residuals.iter().any(|r| r.series == *s))
        .collect();
    let root = SVGBackend::new(path, (900, 320 * present.len() as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    for (series, panel) in present.iter().zip(root.split_evenly((present.len(), 1))) {
        let rows: Vec<&Residual> = c.residuals.iter().filter(|r| r.series == *series).collect();
        draw_series(&panel, *series, &rows, c)?;
    }
    root.present()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

fn draw_series(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    series: Series,
    rows: &[&Residual],
    c: &Calibration,
) -> Result<()> {
    let values = rows.iter().flat_map(|r| [r.observed, r.initial, r.fitted]);
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.08 * (hi - lo).max(1e-9 * hi.abs().max(1.0));
    let x_hi = rows.iter().map(|r| r.at).fold(0.0, f64::max).max(1.0);
    let fitted: Vec<String> = c
        .coefficients
        .iter()
        .map(|f| format!("{} = {:.4}", f.coefficient.name(), f.value))
        .collect();
    let x_label = if series == Series::GlideSpeed {
        "time (s)"
    } else {
        "swim row"
    };
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{}: fitted {}", series_label(series), fitted.join(", ")),
            (crate::fonts::FAMILY, 16),
        )
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.05 * x_hi..1.05 * x_hi, (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(series_unit(series))
        .draw()?;
    chart
        .draw_series(
            rows.iter()
                .map(|r| Circle::new((r.at, r.observed), 4, BLACK.filled())),
        )?
        .label("observed")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
    let line = |pick: fn(&Residual) -> f64| rows.iter().map(move |r| (r.at, pick(r)));
    let glide = series == Series::GlideSpeed;
    for (name, colour, pick) in [
        (
            "model at the start",
            RED,
            (|r: &Residual| r.initial) as fn(&Residual) -> f64,
        ),
        ("model fitted", BLUE, |r: &Residual| r.fitted),
    ] {
        if glide {
            chart
                .draw_series(LineSeries::new(line(pick), colour.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        } else {
            chart
                .draw_series(line(pick).map(|p| Cross::new(p, 6, colour.stroke_width(2))))?
                .label(name)
                .legend(move |(x, y)| Cross::new((x + 10, y), 6, colour));
        }
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    Ok(())
}
