//! `eel optimize`: the paper's design cycle (section 3) on the law-1 gait
//! D = {A, alpha, lambda, T}: a genetic algorithm, then a simplex, maximising
//! eta_f (or speed, or a constrained variant). Prints the paper's table 1 with
//! eta_f, speed and St of both gaits; writes `DIR/result.json` and, with `--plot`,
//! SVG plots of the convergence and of both gaits' body shapes.
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use eel_design::run::HistoryEntry;
use eel_design::shapes::{Shape, period_shapes};
use eel_design::{
    Bounds, Cost, Design, DesignReport, OptimisationResult, OptimisationSettings, Phase, Progress,
    Report, optimise,
};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::prelude::*;

#[derive(Args)]
pub struct OptimizeArgs {
    /// Bounds of the amplitude A, m: LOWER,UPPER.
    #[arg(long, value_name = "LO,HI", value_parser = parse_pair, default_value = "0.05,0.12")]
    pub amplitude_bounds: (f64, f64),
    /// Bounds of alpha: LOWER,UPPER.
    #[arg(long, value_name = "LO,HI", value_parser = parse_pair, default_value = "2.5,3.5")]
    pub alpha_bounds: (f64, f64),
    /// Bounds of the wavelength lambda, m: LOWER,UPPER.
    #[arg(long, value_name = "LO,HI", value_parser = parse_pair, default_value = "0.5,1.5")]
    pub wavelength_bounds: (f64, f64),
    /// Bounds of the period T, s: LOWER,UPPER.
    #[arg(long, value_name = "LO,HI", value_parser = parse_pair, default_value = "0.5,1.0")]
    pub period_bounds: (f64, f64),
    /// Initial design A,alpha,lambda,T (seeds the first population).
    #[arg(long, value_name = "A,ALPHA,LAMBDA,T", value_parser = parse_design, default_value = "0.08,3,1.0,0.75")]
    pub initial: Design,
    /// efficiency | speed | speed-at-efficiency=X | efficiency-at-speed=X (X in L/s).
    #[arg(long, default_value = "efficiency")]
    pub cost: Cost,
    /// GA population size.
    #[arg(long, default_value_t = 24)]
    pub population: usize,
    /// GA generations (evaluated populations, the first included).
    #[arg(long, default_value_t = 20)]
    pub generations: usize,
    /// Objective calls allowed to the simplex after the GA.
    #[arg(long, default_value_t = 150)]
    pub simplex_evals: usize,
    /// Seed of the GA's random numbers; results do not depend on --threads.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Body cells N of each simulation.
    #[arg(long, default_value_t = 100)]
    pub cells: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-6)]
    pub rel_tol: f64,
    /// Directory for result.json (and the plots).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also write convergence.svg and shapes.svg into DIR.
    #[arg(long, requires = "out")]
    pub plot: bool,
}

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let v = parse_numbers(s, 2)?;
    Ok((v[0], v[1]))
}

fn parse_design(s: &str) -> Result<Design, String> {
    let v = parse_numbers(s, 4)?;
    Ok(Design::from_array([v[0], v[1], v[2], v[3]]))
}

fn parse_numbers(s: &str, count: usize) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|_| format!("{p:?} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    if v.len() != count {
        return Err(format!(
            "expected {count} comma-separated numbers, got {}",
            v.len()
        ));
    }
    Ok(v)
}

fn settings(args: &OptimizeArgs) -> OptimisationSettings {
    let pick = |i: usize| -> (f64, f64) {
        [
            args.amplitude_bounds,
            args.alpha_bounds,
            args.wavelength_bounds,
            args.period_bounds,
        ][i]
    };
    let bounds = Bounds {
        lower: Design::from_array(std::array::from_fn(|i| pick(i).0)),
        upper: Design::from_array(std::array::from_fn(|i| pick(i).1)),
    };
    let mut s = OptimisationSettings {
        bounds,
        initial: args.initial,
        cost: args.cost,
        threads: args.threads,
        ..OptimisationSettings::default()
    };
    s.genetic.population = args.population;
    s.genetic.generations = args.generations;
    s.genetic.seed = args.seed;
    s.simplex.max_evaluations = args.simplex_evals;
    s.evaluation.params.solver.cells = args.cells;
    s.evaluation.params.solver.rel_tol = args.rel_tol;
    s
}

pub fn run(args: OptimizeArgs) -> anyhow::Result<()> {
    let settings = settings(&args);
    settings
        .evaluation
        .params
        .validate()
        .context("solver settings")?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let bar = progress_bar(&settings);
    let started = Instant::now();
    let result = optimise(&settings, &mut |p| show(&bar, &settings, p))?;
    bar.finish_and_clear();
    let wall = started.elapsed();
    let report = Report::from(&result);
    print_table(&report);
    println!(
        "{} distinct designs simulated in {:.1} s ({:.1} ms each on {} thread(s))",
        result.evaluations,
        wall.as_secs_f64(),
        1e3 * wall.as_secs_f64() / result.evaluations.max(1) as f64,
        rayon_threads(settings.threads),
    );
    if let Some(dir) = &args.out {
        let path = dir.join("result.json");
        std::fs::write(&path, report.to_json())
            .with_context(|| format!("writing {}", path.display()))?;
        println!("wrote {}", path.display());
        if args.plot {
            plot_convergence(&dir.join("convergence.svg"), &result)?;
            plot_shapes(&dir.join("shapes.svg"), &result)?;
            println!("wrote convergence.svg and shapes.svg in {}", dir.display());
        }
    }
    if result.optimised.is_none() {
        bail!(
            "no feasible design: all {} evaluations failed or did not converge (see the history)",
            result.evaluations
        );
    }
    Ok(())
}

fn rayon_threads(requested: usize) -> usize {
    if requested == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        requested
    }
}

/// One tick per GA generation and per simplex objective call.
fn progress_bar(s: &OptimisationSettings) -> ProgressBar {
    let total = (s.genetic.generations + s.simplex.max_evaluations) as u64;
    let bar = ProgressBar::new(total);
    let style = ProgressStyle::with_template("{elapsed:>4} [{bar:30}] {pos}/{len} {msg}")
        .expect("a valid template")
        .progress_chars("=> ");
    bar.set_style(style);
    bar
}

fn show(bar: &ProgressBar, s: &OptimisationSettings, p: &Progress) {
    let position = match p.phase {
        Phase::Genetic | Phase::Initial => p.done,
        Phase::Simplex => s.genetic.generations + p.done,
    };
    bar.set_position(position as u64);
    let stage = match p.phase {
        Phase::Simplex => "simplex",
        _ => "GA",
    };
    let best = p
        .best
        .map_or_else(|| "none feasible yet".to_string(), describe);
    bar.set_message(format!("{stage}, {} sims, best {best}", p.evaluations));
}

fn describe(h: &HistoryEntry) -> String {
    let d = h.evaluation.design;
    format!(
        "A={:.4} alpha={:.3} lambda={:.3} T={:.3} -> {:.4}",
        d.amplitude,
        d.alpha,
        d.wavelength,
        d.period,
        h.merit.unwrap_or(f64::NAN)
    )
}

/// The paper's table 1, then eta_f, speed and St of the initial and optimised gaits.
fn print_table(r: &Report) {
    let row = |name: &str, d: &Design| {
        println!(
            "{name:<18}{:>10.4}{:>10.3}{:>12.3}{:>10.3}",
            d.amplitude, d.alpha, d.wavelength, d.period
        );
    };
    println!("cost: {}", r.cost.label());
    println!(
        "{:<18}{:>10}{:>10}{:>12}{:>10}",
        "D", "A (m)", "alpha", "lambda (m)", "T (s)"
    );
    row("lower bounds", &r.bounds.lower);
    row("upper bounds", &r.bounds.upper);
    let design = |d: &DesignReport| Design {
        amplitude: d.amplitude,
        alpha: d.alpha,
        wavelength: d.wavelength,
        period: d.period,
    };
    row("initial values", &design(&r.initial));
    if let Some(o) = &r.optimised {
        row("optimised values", &design(o));
    }
    println!();
    println!(
        "{:<18}{:>10}{:>14}{:>10}{:>16}",
        "gait", "eta_f", "speed (L/s)", "St", "status"
    );
    let metrics = |name: &str, d: &DesignReport| {
        let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.4}"));
        println!(
            "{name:<18}{:>10}{:>14}{:>10}{:>16}",
            f(d.efficiency),
            f(d.speed_body_lengths),
            f(d.strouhal),
            format!("{:?}", d.status).to_lowercase()
        );
    };
    metrics("initial", &r.initial);
    if let Some(o) = &r.optimised {
        metrics("optimised", o);
    }
}

fn plot_convergence(path: &Path, r: &OptimisationResult) -> anyhow::Result<()> {
    crate::fonts::register()?;
    let best: Vec<(f64, f64)> = r
        .generations
        .iter()
        .filter_map(|g| g.best.map(|b| (g.generation as f64, b)))
        .collect();
    let mean: Vec<(f64, f64)> = r
        .generations
        .iter()
        .filter_map(|g| g.mean.map(|m| (g.generation as f64, m)))
        .collect();
    let ys = best.iter().chain(&mean).map(|p| p.1);
    let (lo, hi) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    if lo > hi {
        bail!("nothing to plot: no feasible generation");
    }
    let pad = 0.05 * (hi - lo).max(1e-6);
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("GA convergence ({})", r.settings.cost.label()),
            (crate::fonts::FAMILY, 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(
            0.0..(r.generations.len().max(2) - 1) as f64,
            (lo - pad)..(hi + pad),
        )?;
    chart
        .configure_mesh()
        .x_desc("generation")
        .y_desc(r.settings.cost.label())
        .draw()?;
    chart
        .draw_series(LineSeries::new(best, &BLUE))?
        .label("best")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    chart
        .draw_series(LineSeries::new(mean, &RED))?
        .label("mean of feasible")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .draw()?;
    root.present()?;
    Ok(())
}

/// Backbones of the initial and optimised gaits at 8 instants of a stabilised
/// period, in the frame moving with the mean velocity.
fn plot_shapes(path: &Path, r: &OptimisationResult) -> anyhow::Result<()> {
    crate::fonts::register()?;
    const SAMPLES: usize = 8;
    let mut gaits = vec![("initial", r.initial.evaluation.design)];
    if let Some(o) = &r.optimised {
        gaits.push(("optimised", o.evaluation.design));
    }
    let root = SVGBackend::new(path, (900, 300 * gaits.len() as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((gaits.len(), 1));
    for ((name, design), panel) in gaits.into_iter().zip(panels) {
        let (_, shapes) = period_shapes(design, &r.settings.evaluation, SAMPLES)
            .with_context(|| format!("simulating the {name} gait for its shapes"))?;
        draw_shapes(&panel, name, &design, &shapes)?;
    }
    root.present()?;
    Ok(())
}

fn draw_shapes(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    name: &str,
    d: &Design,
    shapes: &[Shape],
) -> anyhow::Result<()> {
    let points = shapes.iter().flat_map(|s| s.outline.iter());
    let (mut x0, mut x1, mut y1) = (f64::MAX, f64::MIN, 0.0f64);
    for p in points {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1].abs());
    }
    let y1 = (1.2 * y1).max(0.05);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "{name}: A = {:.3} m, alpha = {:.2}, lambda = {:.2} m, T = {:.2} s",
                d.amplitude, d.alpha, d.wavelength, d.period
            ),
            (crate::fonts::FAMILY, 16),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d((x0 - 0.02)..(x1 + 0.02), -y1..y1)?;
    chart
        .configure_mesh()
        .x_desc("x along the mean travel (m)")
        .y_desc("y (m)")
        .draw()?;
    for (k, s) in shapes.iter().enumerate() {
        let colour = HSLColor(k as f64 / shapes.len() as f64, 0.7, 0.45);
        chart.draw_series(LineSeries::new(
            s.backbone.iter().map(|p| (p[0], p[1])),
            &colour,
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Command {
        #[command(flatten)]
        args: OptimizeArgs,
    }

    fn parse(flags: &[&str]) -> Result<OptimizeArgs, clap::Error> {
        let argv = std::iter::once("optimize").chain(flags.iter().copied());
        Command::try_parse_from(argv).map(|c| c.args)
    }

    #[test]
    fn no_flags_mean_the_papers_problem_and_budget() {
        let s = settings(&parse(&[]).unwrap());
        assert_eq!(s.bounds, Bounds::default());
        assert_eq!(s.initial, Design::PAPER_INITIAL);
        assert_eq!(s.cost, Cost::Efficiency);
        assert_eq!((s.genetic.population, s.genetic.generations), (24, 20));
        assert_eq!(s.evaluation.params.solver.cells, 100);
        assert_eq!(s.evaluation.params.solver.rel_tol, 1e-6);
    }

    #[test]
    fn flags_set_bounds_cost_budget_and_seed() {
        let a = parse(&[
            "--amplitude-bounds",
            "0.06,0.1",
            "--period-bounds",
            "0.6, 0.9",
            "--cost",
            "speed-at-efficiency=0.6",
            "--population",
            "8",
            "--generations",
            "3",
            "--simplex-evals",
            "12",
            "--seed",
            "9",
            "--threads",
            "2",
        ])
        .unwrap();
        let s = settings(&a);
        assert_eq!(
            (s.bounds.lower.amplitude, s.bounds.upper.amplitude),
            (0.06, 0.1)
        );
        assert_eq!((s.bounds.lower.period, s.bounds.upper.period), (0.6, 0.9));
        assert_eq!(s.bounds.lower.alpha, 2.5);
        assert_eq!(s.cost, Cost::SpeedAtEfficiency(0.6));
        assert_eq!((s.genetic.population, s.genetic.generations), (8, 3));
        assert_eq!(
            (s.simplex.max_evaluations, s.genetic.seed, s.threads),
            (12, 9, 2)
        );
    }

    #[test]
    fn malformed_flags_are_refused_with_the_reason() {
        let e = parse(&["--alpha-bounds", "2.5"]).err().unwrap().to_string();
        assert!(e.contains("expected 2"), "{e}");
        let e = parse(&["--cost", "fastest"]).err().unwrap().to_string();
        assert!(e.contains("fastest"), "{e}");
        assert!(parse(&["--plot"]).is_err(), "--plot needs --out");
        let a = parse(&["--alpha-bounds", "3.5,2.5"]).unwrap();
        let e = run(a).unwrap_err().to_string();
        assert!(e.contains("alpha"), "{e}");
    }

    #[test]
    fn a_small_run_writes_result_json_and_both_plots() {
        let dir = std::env::temp_dir().join(format!("eel-optimize-test-{}", std::process::id()));
        let out = dir.to_str().unwrap();
        let a = parse(&[
            "--population",
            "6",
            "--generations",
            "2",
            "--simplex-evals",
            "10",
            "--cells",
            "30",
            "--rel-tol",
            "1e-5",
            "--out",
            out,
            "--plot",
        ])
        .unwrap();
        run(a).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap())
                .unwrap();
        for key in ["bounds", "initial", "optimised", "evaluations", "history"] {
            assert!(json.get(key).is_some(), "missing {key}");
        }
        for key in [
            "amplitude",
            "alpha",
            "wavelength",
            "period",
            "efficiency",
            "speed_body_lengths",
            "strouhal",
        ] {
            assert!(json["optimised"][key].is_number(), "optimised.{key}");
            assert!(json["initial"][key].is_number(), "initial.{key}");
        }
        let history = json["history"].as_array().unwrap();
        assert_eq!(history.len() as u64, json["evaluations"].as_u64().unwrap());
        assert!(
            history
                .iter()
                .all(|h| h["evaluation"]["status"].is_string())
        );
        assert!(json["optimised"]["efficiency"].as_f64() >= json["initial"]["efficiency"].as_f64());
        for plot in ["convergence.svg", "shapes.svg"] {
            let svg = std::fs::read_to_string(dir.join(plot)).unwrap();
            assert!(svg.contains("<polyline") || svg.contains("<path"), "{plot}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
