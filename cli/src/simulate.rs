//! `eel simulate`: one swim driven exactly as an FMI master drives the FMU.
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use eelswimmer::fmu::variables::{self, Access};
use eelswimmer::model::{GaitLaw, Swimmer};
use eelswimmer::{GaitInputs, Outputs};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::config::{self, RunConfig, Switch};
use crate::plot::{self, SwimTrace};

const AFTER_HELP: &str = "\
How the run is driven: the swimmer is advanced with Swimmer::advance_to to every
communication point t_k = k * interval (computed as k as f64 * interval, never
accumulated). At each t_k the outputs are recorded first, then the [[schedule]]
inputs due at t_k are set, then the next step starts. This is what an FMI 2.0
co-simulation master (e.g. fmpy) does with communication step size = interval, so
the CSV can be compared with the FMU's results bit for bit. Schedule times must
therefore be multiples of the interval.

The config file mirrors the model structs: tables [body] [fluid] [hydro] [gait]
[solver] [initial] (the parameters, e.g. body.ballast_offset, fluid.gravity,
initial.z, initial.pitch, initial.roll), [inputs] (the gait inputs at t = 0:
amplitude, curvature_amplitude, alpha, wavelength, frequency, turn_curvature,
pitch_amplitude, pitch_curvature_amplitude, pitch_phase, dive_curvature,
current_x, current_y, current_z) and [[schedule]] entries such as
{ time = 5.0, frequency = 1.0, dive_curvature = 0.2 } (inputs not named keep
their values). Unknown keys are errors. Flags override the file's parameters and
initial inputs.

The plot shows the swim from above (x-y) and from the side (x-z, z up) on the
same scale; the CSV carries every output of the FMU, in the FMU's order.";

#[derive(Args, Debug)]
#[command(after_long_help = AFTER_HELP)]
pub struct SimulateArgs {
    /// TOML file with parameters, initial inputs and a schedule (see --help).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Stop time, s (a multiple of the interval).
    #[arg(long, value_name = "SECONDS", default_value_t = 20.0)]
    pub stop: f64,
    /// Output and communication interval, s.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.01)]
    pub interval: f64,
    /// A: lateral-deflection amplitude, m (laws 1 and 3).
    #[arg(long, allow_negative_numbers = true)]
    pub amplitude: Option<f64>,
    /// K0: curvature amplitude, 1/m (law 2).
    #[arg(long, allow_negative_numbers = true)]
    pub curvature_amplitude: Option<f64>,
    /// alpha: envelope growth towards the tail (laws 1 and 2).
    #[arg(long, allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// lambda: wavelength, m.
    #[arg(long, allow_negative_numbers = true)]
    pub wavelength: Option<f64>,
    /// f: gait frequency, Hz.
    #[arg(long, allow_negative_numbers = true, conflicts_with = "period")]
    pub frequency: Option<f64>,
    /// T: gait period, s (sets frequency = 1/T).
    #[arg(long, allow_negative_numbers = true)]
    pub period: Option<f64>,
    /// K_turn: uniform turning curvature, 1/m.
    #[arg(long, allow_negative_numbers = true)]
    pub turn_curvature: Option<f64>,
    /// B: vertical-deflection amplitude, m (laws 1 and 3).
    #[arg(long, allow_negative_numbers = true)]
    pub pitch_amplitude: Option<f64>,
    /// K0_pitch: vertical curvature amplitude, 1/m (law 2).
    #[arg(long, allow_negative_numbers = true)]
    pub pitch_curvature_amplitude: Option<f64>,
    /// Phase of the vertical wave behind the lateral one, rad (pi/2: a helix).
    #[arg(long, allow_negative_numbers = true)]
    pub pitch_phase: Option<f64>,
    /// K_dive: uniform vertical curvature, 1/m (> 0 dives).
    #[arg(long, allow_negative_numbers = true)]
    pub dive_curvature: Option<f64>,
    // The curvature law by its code, the help listing every law (each law's inputs are
    // set in the config's [inputs]).
    #[arg(long, allow_negative_numbers = true, help = GaitLaw::DESCRIPTION)]
    pub law: Option<i32>,
    /// N: number of cells along the body.
    #[arg(long)]
    pub cells: Option<usize>,
    /// Relative tolerance of the integrator.
    #[arg(long)]
    pub rel_tol: Option<f64>,
    /// Write the outputs at every communication point (t = 0 included) to FILE, or - for stdout.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw the head and tail paths and body outlines to FILE.svg or FILE.png
    /// (both with the title, axis labels, ticks and legend).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Number of body outlines drawn in the plot, evenly spread over the run.
    #[arg(long, default_value_t = 6)]
    pub outlines: usize,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(args: SimulateArgs) -> Result<()> {
    let config = run_config(&args)?;
    let steps = step_count(args.stop, args.interval)?;
    let switches = config::resolve_schedule(config.inputs, &config.schedule, args.interval)?;
    warn_about_late_switches(&switches, steps);
    let mut swimmer = Swimmer::new(config.params.clone(), config.inputs)?;
    config::check_params(swimmer.params())?;
    config::check_inputs(swimmer.inputs())?;

    let mut csv = args.csv.as_deref().map(CsvSink::open).transpose()?;
    let mut trace = SwimTrace::default();
    let outline_steps = outline_steps(steps, args.outlines);
    let progress = progress_bar(steps, args.quiet);
    let mut pending = switches.iter().peekable();
    for k in 0..=steps {
        if k > 0 {
            let t = k as f64 * args.interval;
            swimmer
                .advance_to(t)
                .with_context(|| format!("the run stopped at t = {} s", swimmer.time()))?;
            progress.inc(1);
        }
        // Record, then switch: a master reads the outputs a step returned before it
        // sets the inputs of the next one.
        if let Some(csv) = csv.as_mut() {
            csv.write(swimmer.outputs())?;
        }
        trace.record(&swimmer, outline_steps.contains(&k));
        while let Some(Switch { inputs, .. }) = pending.next_if(|s| s.step == k) {
            swimmer.set_inputs(*inputs)?;
        }
    }
    progress.finish_and_clear();
    if let Some(csv) = csv {
        csv.finish()?;
    }

    let to_stdout = args.csv.as_deref() != Some(Path::new("-"));
    let report = metrics_report(&swimmer, args.stop);
    if to_stdout {
        print!("{report}");
    } else {
        eprint!("{report}");
    }
    if let Some(path) = &args.plot {
        plot::plot_swim(path, &gait_title(&swimmer, switches.len()), &trace)?;
    }
    Ok(())
}

/// The file's configuration (or the defaults) with the flags applied on top.
fn run_config(args: &SimulateArgs) -> Result<RunConfig> {
    let mut config = match &args.config {
        Some(path) => RunConfig::from_file(path)?,
        None => RunConfig::default(),
    };
    apply_input_flags(args, &mut config.inputs);
    if let Some(code) = args.law {
        config.params.gait.law = GaitLaw::from_code(code)?;
    }
    if let Some(cells) = args.cells {
        config.params.solver.cells = cells;
    }
    if let Some(rel_tol) = args.rel_tol {
        config.params.solver.rel_tol = rel_tol;
    }
    Ok(config)
}

fn apply_input_flags(args: &SimulateArgs, inputs: &mut GaitInputs) {
    let flags = [
        (args.amplitude, &mut inputs.amplitude),
        (args.curvature_amplitude, &mut inputs.curvature_amplitude),
        (args.alpha, &mut inputs.alpha),
        (args.wavelength, &mut inputs.wavelength),
        (
            args.frequency.or(args.period.map(|t| 1.0 / t)),
            &mut inputs.frequency,
        ),
        (args.turn_curvature, &mut inputs.turn_curvature),
        (args.pitch_amplitude, &mut inputs.pitch_amplitude),
        (
            args.pitch_curvature_amplitude,
            &mut inputs.pitch_curvature_amplitude,
        ),
        (args.pitch_phase, &mut inputs.pitch_phase),
        (args.dive_curvature, &mut inputs.dive_curvature),
    ];
    for (flag, field) in flags {
        if let Some(value) = flag {
            *field = value;
        }
    }
}

/// Number of communication steps: stop / interval, which must be a whole number.
fn step_count(stop: f64, interval: f64) -> Result<u64> {
    if !(interval.is_finite() && interval > 0.0) {
        bail!("--interval = {interval}: must be finite and > 0");
    }
    if !(stop.is_finite() && stop > 0.0) {
        bail!("--stop = {stop}: must be finite and > 0");
    }
    match config::grid_index(stop, interval) {
        Some(n) => Ok(n),
        None => bail!("--stop = {stop} is not a multiple of --interval = {interval}"),
    }
}

fn warn_about_late_switches(switches: &[Switch], steps: u64) {
    let late = switches.iter().filter(|s| s.step >= steps).count();
    if late > 0 {
        eprintln!("note: {late} [[schedule]] entries at or after the stop time have no effect");
    }
}

/// The communication points where a body outline is kept for the plot.
fn outline_steps(steps: u64, count: usize) -> Vec<u64> {
    match count {
        0 => Vec::new(),
        1 => vec![steps],
        n => (0..n as u64)
            .map(|i| (i * steps + (n as u64 - 1) / 2) / (n as u64 - 1))
            .collect(),
    }
}

/// A bar on stderr, only when someone is watching a terminal.
fn progress_bar(steps: u64, quiet: bool) -> ProgressBar {
    let watched = std::io::stderr().is_terminal() && std::io::stdout().is_terminal();
    if quiet || !watched {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {elapsed} (eta {eta})")
    {
        bar.set_style(style);
    }
    bar
}

/// The CSV output: `time`, then every FMU output in table order.
struct CsvSink {
    writer: csv::Writer<Box<dyn Write>>,
    getters: Vec<fn(&Outputs) -> f64>,
}

impl CsvSink {
    fn open(path: &Path) -> Result<Self> {
        let sink: Box<dyn Write> = if path == Path::new("-") {
            Box::new(std::io::stdout().lock())
        } else {
            let file = std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?;
            Box::new(std::io::BufWriter::new(file))
        };
        let outputs: Vec<_> = variables::variables()
            .iter()
            .filter_map(|v| match v.access {
                Access::Output { get, .. } => Some((v.name, get)),
                _ => None,
            })
            .collect();
        let mut writer = csv::Writer::from_writer(sink);
        writer
            .write_record(std::iter::once("time").chain(outputs.iter().map(|(name, _)| *name)))?;
        Ok(CsvSink {
            writer,
            getters: outputs.into_iter().map(|(_, get)| get).collect(),
        })
    }

    /// One row; `{}` formatting of f64 is the shortest string that reads back to the same bits.
    fn write(&mut self, outputs: &Outputs) -> Result<()> {
        let row = std::iter::once(outputs.time)
            .chain(self.getters.iter().map(|get| get(outputs)))
            .map(|x| x.to_string());
        self.writer.write_record(row)?;
        Ok(())
    }

    fn finish(mut self) -> Result<()> {
        self.writer.flush()?;
        Ok(())
    }
}

/// The summary printed at the end: the last completed cycle (docs/model.md §8) and the final pose.
fn metrics_report(swimmer: &Swimmer, stop: f64) -> String {
    let o = swimmer.outputs();
    let length = swimmer.params().body.length;
    let mut s = format!(
        "simulated {stop} s; gait cycles completed: {}\n",
        o.cycle_count
    );
    match swimmer.last_cycle() {
        Some(c) => {
            s += &format!(
                "last cycle: t = {:.4} .. {:.4} s\n",
                c.start_time,
                c.start_time + c.duration
            );
            s += &format!(
                "  mean speed        {:.6} m/s = {:.6} L/s\n",
                c.mean_speed,
                c.mean_speed / length
            );
            s += &format!("  mean fluid power  {:.6} W\n", c.mean_power);
            s += &format!("  efficiency eta_f  {:.6}\n", c.efficiency);
            s += &format!("  Strouhal number   {:.6}\n", c.strouhal);
            s += &format!(
                "  tail amplitude    {:.6} m (peak to peak)\n",
                c.tail_amplitude
            );
        }
        None => s += "no gait cycle completed: run longer for cycle metrics\n",
    }
    s += &format!(
        "final head position x = {:.6} m, y = {:.6} m, z = {:.6} m\n",
        o.head_x, o.head_y, o.head_z
    );
    s += &format!(
        "final attitude: heading {:.6} rad ({:.2} deg), pitch {:.6} rad ({:.2} deg), \
         roll {:.6} rad ({:.2} deg)\n",
        o.heading,
        o.heading.to_degrees(),
        o.pitch,
        o.pitch.to_degrees(),
        o.roll,
        o.roll.to_degrees()
    );
    s
}

fn gait_title(swimmer: &Swimmer, changes: usize) -> String {
    let g = swimmer.inputs();
    let law = swimmer.params().gait.law;
    let mut title = format!(
        "law {}: {}, alpha = {}, lambda = {} m, f = {:.4} Hz, K_turn = {} 1/m",
        law.code(),
        law.yaw_summary(g),
        g.alpha,
        g.wavelength,
        g.frequency,
        g.turn_curvature
    );
    title += &vertical_gait_terms(g, law);
    if changes > 0 {
        let plural = if changes == 1 { "" } else { "s" };
        title += &format!(" (final, after {changes} schedule change{plural})");
    }
    title
}

/// The out-of-plane inputs that are not zero, for the title.
fn vertical_gait_terms(g: &GaitInputs, law: GaitLaw) -> String {
    let terms = law.pitch_summary(g).into_iter().chain([
        ("phase", g.pitch_phase, "rad"),
        ("K_dive", g.dive_curvature, "1/m"),
        ("current x", g.current_x, "m/s"),
        ("current y", g.current_y, "m/s"),
        ("current z", g.current_z, "m/s"),
    ]);
    terms
        .filter(|(_, value, _)| *value != 0.0)
        .map(|(name, value, unit)| format!(", {name} = {value:.4} {unit}"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_count_requires_a_whole_number_of_intervals() {
        assert_eq!(step_count(20.0, 0.01).unwrap(), 2000);
        assert_eq!(step_count(0.3, 0.1).unwrap(), 3);
        assert!(step_count(1.005, 0.01).is_err());
        assert!(step_count(1.0, 0.0).is_err());
        assert!(step_count(-1.0, 0.01).is_err());
    }

    #[test]
    fn outline_steps_span_the_run_from_start_to_end() {
        assert_eq!(outline_steps(100, 5), vec![0, 25, 50, 75, 100]);
        assert_eq!(outline_steps(100, 1), vec![100]);
        assert!(outline_steps(100, 0).is_empty());
    }
}
