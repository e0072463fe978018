//! The model against published swimming (docs/validation.md): every number of
//! that page's tables, its CSV files and its plots come from this program.
//! `cargo run --release --example validation` writes docs/validation/ (a few
//! minutes at most: every swim is a law-1 gait swum until its cycle mean speed
//! changes by less than 1e-5 between cycles, N = 100 cells).
//!
//! Each case is run twice: with the model's default coefficients and with the
//! friction multiplier `hydro.cf_scale` calibrated (by `eel calibrate`'s code)
//! to the speeds of the paper's table 1. (C_d2 cannot be: the fit drives it to
//! 0, since transverse drag adds thrust here, and still misses both speeds.)
use std::fmt::Write as _;
use std::path::Path;

use eel_design::calibrate::{CalibrationSettings, Coefficient, Observations, SwimPoint, calibrate};
use eelswimmer::Params;
use eelswimmer::model::params::{BodyParams, HydroParams};
use eelswimmer::model::profile::BodyProfile;
use eelswimmer::model::{GaitInputs, GaitLaw, StabilityCriterion, Swimmer};
use plotters::prelude::*;

const OUT: &str = "docs/validation";

/// What one stabilised swim gives.
#[derive(Clone, Copy, Debug)]
struct Swim {
    /// v_bar, m/s.
    speed: f64,
    strouhal: f64,
    efficiency: f64,
    /// Peak-to-peak tail excursion, m.
    tail_pp: f64,
}

/// A law-1 gait: A (m), alpha, lambda (m), f (Hz).
#[derive(Clone, Copy, Debug)]
struct Gait {
    amplitude: f64,
    alpha: f64,
    wavelength: f64,
    frequency: f64,
    /// Law 3's polynomial envelope (e0, e1, e2) instead of law 1's exponential one.
    envelope: Option<[f64; 3]>,
}

impl Gait {
    /// Law 1: y = A e^{alpha (X/L - 1)} sin 2 pi (X/lambda - f t).
    const fn law_one(amplitude: f64, alpha: f64, wavelength: f64, frequency: f64) -> Self {
        Gait {
            amplitude,
            alpha,
            wavelength,
            frequency,
            envelope: None,
        }
    }

    fn law(self) -> GaitLaw {
        match self.envelope {
            Some(_) => GaitLaw::PolynomialEnvelope,
            None => GaitLaw::LateralDeflection,
        }
    }

    fn inputs(self) -> GaitInputs {
        let [e0, e1, e2] = self.envelope.unwrap_or([1.0, 0.0, 0.0]);
        GaitInputs {
            amplitude: self.amplitude,
            alpha: self.alpha,
            wavelength: self.wavelength,
            frequency: self.frequency,
            envelope_c0: e0,
            envelope_c1: e1,
            envelope_c2: e2,
            ..GaitInputs::at_rest()
        }
    }
}

/// Forward speed of the straight body at t = 0 (m/s), as `eel optimize` starts.
const WARM_START_SPEED: f64 = 0.6;

/// Swims `gait` from a straight body at 0.6 m/s until the cycle mean speed
/// changes by less than 1e-5 from one cycle to the next; the last cycle's metrics.
fn swim(params: &Params, gait: Gait) -> Swim {
    let mut p = params.clone();
    p.gait.law = gait.law();
    p.initial.speed = WARM_START_SPEED;
    let mut swimmer = Swimmer::new(p, gait.inputs()).unwrap_or_else(|e| panic!("{gait:?}: {e}"));
    let criterion = StabilityCriterion {
        tolerance: 1e-5,
        min_cycles: 3,
        max_cycles: 400,
    };
    let s = swimmer
        .swim_until_stable(&criterion)
        .unwrap_or_else(|e| panic!("{gait:?}: {e}"));
    assert!(s.stable, "{gait:?}: not stabilised in {} cycles", s.cycles);
    let m = &s.last;
    Swim {
        speed: m.mean_speed,
        strouhal: m.strouhal,
        efficiency: m.efficiency,
        // St = f A_pp / v_bar with f = 1 / (cycle duration) = the gait's frequency.
        tail_pp: m.strouhal * m.mean_speed / gait.frequency,
    }
}

/// The default body, every length scaled so that L = `length`.
fn body_of_length(length: f64) -> BodyParams {
    let b = BodyParams::default();
    let k = length / b.length;
    BodyParams {
        length,
        head_length: k * b.head_length,
        head_half_width: k * b.head_half_width,
        head_half_height: k * b.head_half_height,
        tail_half_width: k * b.tail_half_width,
        tail_half_height: k * b.tail_half_height,
        density: b.density,
        ballast_offset: k * b.ballast_offset,
        profile: None,
    }
}

fn params(hydro: &HydroParams, length: f64, viscosity: f64) -> Params {
    let mut p = Params {
        body: body_of_length(length),
        hydro: hydro.clone(),
        ..Params::default()
    };
    p.fluid.kinematic_viscosity = viscosity;
    p
}

/// Least-squares fit of A e^{alpha (X - 1)} to the envelope `g` on [0, 1]:
/// returns (A, alpha, rms of the error relative to the rms of g).
fn fit_exponential_envelope(g: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let xs: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
    let target: Vec<f64> = xs.iter().map(|&x| g(x)).collect();
    let norm = (target.iter().map(|t| t * t).sum::<f64>() / xs.len() as f64).sqrt();
    let mut best = (0.0, 0.0, f64::INFINITY);
    for k in 0..=6000 {
        let alpha = k as f64 * 1e-3;
        let e: Vec<f64> = xs.iter().map(|&x| (alpha * (x - 1.0)).exp()).collect();
        // The best A for this alpha is linear least squares.
        let a = e.iter().zip(&target).map(|(e, t)| e * t).sum::<f64>()
            / e.iter().map(|e| e * e).sum::<f64>();
        let rms = (e
            .iter()
            .zip(&target)
            .map(|(e, t)| (a * e - t).powi(2))
            .sum::<f64>()
            / xs.len() as f64)
            .sqrt();
        if rms < best.2 {
            best = (a, alpha, rms);
        }
    }
    (best.0, best.1, best.2 / norm)
}

/// log y = a + b log x by least squares: returns (b, e^a).
fn power_law_fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    let b = sxy / sxx;
    (b, (my - b * mx).exp())
}

/// The frequency at which the gait swims at `target` m/s (bisection; the speed
/// grows with the frequency).
fn frequency_for_speed(params: &Params, gait: Gait, target: f64) -> (f64, Swim) {
    let (mut lo, mut hi): (f64, f64) = (0.2, 20.0);
    for _ in 0..30 {
        let mid = (lo * hi).sqrt();
        let s = swim(
            params,
            Gait {
                frequency: mid,
                ..gait
            },
        );
        if s.speed < target {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo < 1.0 + 1e-4 {
            break;
        }
    }
    let f = (lo * hi).sqrt();
    (
        f,
        swim(
            params,
            Gait {
                frequency: f,
                ..gait
            },
        ),
    )
}

/// One row of the table.
struct Row {
    source: &'static str,
    compared: String,
    published: String,
    ours: String,
    calibrated: String,
}

fn pct(ours: f64, published: f64) -> String {
    format!("{:+.0} %", 100.0 * (ours / published - 1.0))
}

/// The paper's table 1 gaits (L = 1 m, water) with their published speeds.
fn paper_gaits() -> [(&'static str, Gait, f64, f64); 2] {
    [
        (
            "initial",
            Gait::law_one(0.08, 3.0, 1.0, 1.0 / 0.75),
            0.62,
            0.68,
        ),
        (
            "optimised",
            Gait::law_one(0.06, 3.4, 0.52, 1.0 / 0.65),
            0.47,
            0.77,
        ),
    ]
}

/// cf_scale fitted to the two speeds of the paper's table 1 (one degree of freedom).
fn calibrate_to_paper(log: &mut String) -> HydroParams {
    let swim = paper_gaits()
        .iter()
        .map(|(_, g, speed, _)| SwimPoint {
            amplitude: g.amplitude,
            alpha: g.alpha,
            wavelength: g.wavelength,
            frequency: g.frequency,
            speed: *speed,
            power: None,
        })
        .collect();
    let mut s = CalibrationSettings {
        fit: vec![Coefficient::CfScale],
        ..CalibrationSettings::default()
    };
    s.evaluation.tolerance = 1e-5;
    let c = calibrate(&Observations { glide: None, swim }, &s, &mut |_, _| {}).expect("fits");
    let f = c.coefficient(Coefficient::CfScale).expect("fitted");
    writeln!(
        log,
        "cf_scale calibrated to the paper's table 1 speeds: {:.3} (95 % interval {}), from {:.2}; \
         speeds fitted {:.3} and {:.3} m/s for 0.62 and 0.47",
        f.value,
        match (f.interval.ci_low, f.interval.ci_high) {
            (Some(lo), Some(hi)) => format!("{lo:.3} to {hi:.3}"),
            _ => format!(
                "none: {}",
                f.interval.undetermined.clone().unwrap_or_default()
            ),
        },
        f.start,
        c.residuals[0].fitted,
        c.residuals[1].fitted
    )
    .unwrap();
    HydroParams {
        cf_scale: f.value,
        ..HydroParams::default()
    }
}

fn paper_rows(default: &HydroParams, calibrated: &HydroParams) -> Vec<Row> {
    let mut rows = Vec::new();
    for (name, gait, speed, eta) in paper_gaits() {
        let d = swim(&params(default, 1.0, 1e-6), gait);
        let c = swim(&params(calibrated, 1.0, 1e-6), gait);
        rows.push(Row {
            source: "Boyer et al. 2008 (this model's paper), table 1",
            compared: format!("{name} gait: speed (L/s)"),
            published: format!("{speed} (Q; the paper's model, on its own body)"),
            ours: format!("{:.3} ({})", d.speed, pct(d.speed, speed)),
            calibrated: format!("{:.3} ({}; fitted to it)", c.speed, pct(c.speed, speed)),
        });
        rows.push(Row {
            source: "Boyer et al. 2008, table 1",
            compared: format!("{name} gait: eta_f"),
            published: format!("{eta} (Q)"),
            ours: format!("{:.3} ({})", d.efficiency, pct(d.efficiency, eta)),
            calibrated: format!("{:.3} ({})", c.efficiency, pct(c.efficiency, eta)),
        });
    }
    rows
}

/// Carling's linear envelope 0.125 (X + 0.03125) / 1.03125 (in L), lambda = L,
/// approximated by law 1's exponential envelope; U / V at Carling's (and Kern &
/// Koumoutsakos') Re_LT = L^2 / (T nu) = 7.1e3 and in water at L = 1 m, T = 1 s.
fn carling_rows(default: &HydroParams, calibrated: &HydroParams, log: &mut String) -> Vec<Row> {
    // Carling's envelope 0.125 L (s + 0.03125) / 1.03125 is law 3's
    // A E(s) with A = 0.125 L and (e0, e1, e2) = (0.03125, 1, 0), exactly.
    let gait = Gait {
        envelope: Some([0.03125, 1.0, 0.0]),
        ..Gait::law_one(0.125, 0.0, 1.0, 1.0)
    };
    let (a, alpha, rms) = fit_exponential_envelope(|x| 0.125 * (x + 0.03125) / 1.03125);
    writeln!(
        log,
        "Carling envelope swum exactly, as law 3 (A = 0.125 L, e = 0.03125, 1, 0); the closest \
         law-1 envelope would be A = {a:.4} L, alpha = {alpha:.3}, rms error {:.1} % \
         (head amplitude {:.3} L instead of 0.0038 L)",
        100.0 * rms,
        a * (-alpha).exp()
    )
    .unwrap();
    let mut rows = Vec::new();
    for (label, nu) in [
        ("Re_LT = 7.1e3 (nu = 1.4e-4)", 1.4e-4),
        ("water, Re_LT = 1e6", 1e-6),
    ] {
        let d = swim(&params(default, 1.0, nu), gait);
        let c = swim(&params(calibrated, 1.0, nu), gait);
        // V = f lambda = 1 m/s, so U / V = v_bar.
        rows.push(Row {
            source: "Carling, Williams & Bowtell 1998 (2-D Navier-Stokes)",
            compared: format!("U/V, their envelope (law 3), {label}"),
            published: "0.77 (Q)".into(),
            ours: format!("{:.3} ({})", d.speed, pct(d.speed, 0.77)),
            calibrated: format!("{:.3} ({})", c.speed, pct(c.speed, 0.77)),
        });
        if nu == 1.4e-4 {
            // Their body: the shipped `anguilliform` profile (profiles/README.md).
            let d = swim(&anguilliform(params(default, 1.0, nu)), gait);
            let c = swim(&anguilliform(params(calibrated, 1.0, nu)), gait);
            rows.push(Row {
                source: "Kern & Koumoutsakos 2006 (3-D Navier-Stokes)",
                compared: "speed per cycle U/(fL), Carling's gait on their body (profile \
                           anguilliform) at their Re_LT = 7.1e3"
                    .into(),
                published: "0.26 to 0.5 L per cycle (Q, over their optimised and reference gaits)"
                    .into(),
                ours: format!("{:.3} ({})", d.speed, within(d.speed, 0.26, 0.5)),
                calibrated: format!("{:.3} ({})", c.speed, within(c.speed, 0.26, 0.5)),
            });
        }
        if nu == 1.4e-4 {
            rows.push(Row {
                source: "Carling 1998, derived",
                compared: "St = f A_pp / U, same run".into(),
                published: "0.325 (D: 2 x 0.125 / 0.77, if A_pp = 2 A(L))".into(),
                ours: format!("{:.3} ({})", d.strouhal, pct(d.strouhal, 0.325)),
                calibrated: format!("{:.3} ({})", c.strouhal, pct(c.strouhal, 0.325)),
            });
        }
    }
    rows
}

/// `p` on the body of Kern & Koumoutsakos 2006, the shipped `anguilliform` table.
fn anguilliform(mut p: Params) -> Params {
    let table = BodyProfile::read(Path::new("profiles/anguilliform.csv"))
        .unwrap_or_else(|e| panic!("profiles/anguilliform.csv: {e}"));
    p.body.profile = Some(table);
    p
}

fn within(v: f64, lo: f64, hi: f64) -> String {
    if v < lo {
        format!("{:.0} % below the range", 100.0 * (1.0 - v / lo))
    } else if v > hi {
        format!("{:.0} % above the range", 100.0 * (v / hi - 1.0))
    } else {
        "inside the range".into()
    }
}

/// The eel at L = 0.2 m in water: envelope 0.08 L e^{(X/L - 1)} (Gillis's tail
/// amplitude, Tytell & Lauder's exponent), lambda = 0.64 L; the frequency that
/// swims 1.4 L/s, then the Strouhal number over 0.6 to 1.9 L/s.
fn tytell_rows(default: &HydroParams, calibrated: &HydroParams) -> Vec<Row> {
    const L: f64 = 0.2;
    let gait = Gait::law_one(0.08 * L, 1.0, 0.64 * L, 1.0);
    let mut rows = Vec::new();
    let mut csv = String::from("coefficients,frequency_hz,speed_L_per_s,strouhal,efficiency\n");
    let mut curves = Vec::new();
    let mut summary = Vec::new();
    for (label, hydro) in [("default", default), ("calibrated", calibrated)] {
        let p = params(hydro, L, 1e-6);
        let (f, s) = frequency_for_speed(&p, gait, 1.4 * L);
        let mut curve = Vec::new();
        for target in [0.6, 0.9, 1.2, 1.5, 1.9] {
            let (f, s) = frequency_for_speed(&p, gait, target * L);
            writeln!(
                csv,
                "{label},{f:.5},{:.5},{:.5},{:.5}",
                s.speed / L,
                s.strouhal,
                s.efficiency
            )
            .unwrap();
            curve.push((s.speed / L, s.strouhal));
        }
        let (lo, hi) = curve.iter().fold((f64::MAX, f64::MIN), |(a, b), &(_, st)| {
            (a.min(st), b.max(st))
        });
        summary.push((f, s, lo, hi));
        curves.push((label, curve));
    }
    std::fs::write(Path::new(OUT).join("tytell_strouhal.csv"), csv).expect("writes");
    plot_lines(
        "tytell_strouhal.svg",
        "Strouhal number over steady speed, eel-like gait at L = 0.2 m (Tytell 2004: about 0.32)",
        "speed (L/s)",
        "St",
        &curves,
        Some(0.32),
        false,
    );
    let (d, c) = (summary[0], summary[1]);
    rows.push(Row {
        source: "Tytell & Lauder 2004 (American eel, PIV)",
        compared: "St at 1.4 L/s (the frequency found that swims 1.4 L/s)".into(),
        published: "1.4 L/s (Q); St about 0.31 (R: not confirmed in the abstract)".into(),
        ours: format!(
            "St {:.3} at f = {:.2} Hz ({})",
            d.1.strouhal,
            d.0,
            pct(d.1.strouhal, 0.31)
        ),
        calibrated: format!(
            "St {:.3} at f = {:.2} Hz ({})",
            c.1.strouhal,
            c.0,
            pct(c.1.strouhal, 0.31)
        ),
    });
    rows.push(Row {
        source: "Tytell 2004, Proc R Soc B (steady 0.6 to 1.9 L/s)",
        compared: "St over 0.6 to 1.9 L/s".into(),
        published: "constant, close to 0.32 (Q)".into(),
        ours: format!(
            "{:.3} to {:.3} ({} to {})",
            d.2,
            d.3,
            pct(d.2, 0.32),
            pct(d.3, 0.32)
        ),
        calibrated: format!(
            "{:.3} to {:.3} ({} to {})",
            c.2,
            c.3,
            pct(c.2, 0.32),
            pct(c.3, 0.32)
        ),
    });
    rows
}

/// Lamprey-like kinematics (a_max = 0.1 L, alpha = 1, lambda = 0.642 L: R) at
/// Re = U L / nu near 300, 4000 and high, reached by setting nu.
fn borazjani_rows(default: &HydroParams, calibrated: &HydroParams) -> Vec<Row> {
    let gait = Gait::law_one(0.1, 1.0, 0.642, 1.0);
    let mut csv = String::from("coefficients,target_re,re,strouhal,efficiency,speed\n");
    let mut results = Vec::new();
    for (label, hydro) in [("default", default), ("calibrated", calibrated)] {
        let mut per_re = Vec::new();
        for target in [300.0, 4000.0, 1e6] {
            // Re depends on the speed that nu sets: a few fixed-point passes.
            let mut nu = 1.0 / target;
            let mut s = swim(&params(hydro, 1.0, nu), gait);
            for _ in 0..4 {
                nu = s.speed / target;
                s = swim(&params(hydro, 1.0, nu), gait);
            }
            let re = s.speed / nu;
            writeln!(
                csv,
                "{label},{target},{re:.1},{:.5},{:.5},{:.5}",
                s.strouhal, s.efficiency, s.speed
            )
            .unwrap();
            per_re.push((re, s));
        }
        results.push(per_re);
    }
    std::fs::write(Path::new(OUT).join("borazjani_re.csv"), csv).expect("writes");
    let describe = |r: &[(f64, Swim)]| {
        r.iter()
            .map(|(re, s)| {
                format!(
                    "Re {re:.0}: St {:.3}, eta_f {:.3}",
                    s.strouhal, s.efficiency
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    vec![Row {
        source: "Borazjani & Sotiropoulos 2009 (3-D, lamprey)",
        compared: "St of self-propelled swimming and efficiency as Re changes".into(),
        published: "St* decreases as Re increases (Q); efficiency at St* is highest in the transitional regime (Q); values per Re not retrieved".into(),
        ours: describe(&results[0]),
        calibrated: describe(&results[1]),
    }]
}

/// Gazzola et al.'s Re = U L / nu against Sw = omega A L / nu (A: half the
/// tail's peak-to-peak excursion), swept over viscosity and beat, with
/// log-log fits where the boundary layer is laminar over the whole body
/// (Re < Re_tr = 5e5) and where it is turbulent over most of it (Re > 5e6).
fn gazzola_rows(default: &HydroParams, calibrated: &HydroParams) -> Vec<Row> {
    let beats = [(0.05, 1.0), (0.08, 1.5), (0.12, 2.0)];
    let viscosities: Vec<f64> = (0..15).map(|k| 10f64.powf(-8.5 + 0.5 * k as f64)).collect();
    let mut csv = String::from("coefficients,amplitude_m,frequency_hz,viscosity,re,sw\n");
    let mut fits = Vec::new();
    let mut clouds = Vec::new();
    for (label, hydro) in [("default", default), ("calibrated", calibrated)] {
        let mut points = Vec::new();
        for &(a, f) in &beats {
            for &nu in &viscosities {
                let gait = Gait::law_one(a, 3.0, 1.0, f);
                let s = swim(&params(hydro, 1.0, nu), gait);
                let re = s.speed / nu;
                let sw = std::f64::consts::TAU * f * 0.5 * s.tail_pp / nu;
                writeln!(csv, "{label},{a},{f},{nu:e},{re:.6e},{sw:.6e}").unwrap();
                points.push((sw, re));
            }
        }
        let laminar: Vec<_> = points
            .iter()
            .copied()
            .filter(|p| p.1 < 5e5 && p.1 > 30.0)
            .collect();
        let turbulent: Vec<_> = points.iter().copied().filter(|p| p.1 > 5e6).collect();
        fits.push((
            power_law_fit(&laminar),
            laminar.len(),
            power_law_fit(&turbulent),
            turbulent.len(),
        ));
        clouds.push((label, points));
    }
    std::fs::write(Path::new(OUT).join("gazzola_sweep.csv"), csv).expect("writes");
    plot_lines(
        "gazzola.svg",
        "Re = UL/nu against Sw = omega A L/nu over viscosity and beat (dashed: slopes 4/3 and 1)",
        "Sw",
        "Re",
        &clouds,
        None,
        true,
    );
    let show = |f: &((f64, f64), usize, (f64, f64), usize), laminar: bool| {
        let ((b, _), n) = if laminar { (f.0, f.1) } else { (f.2, f.3) };
        format!("{b:.3} ({n} swims)")
    };
    vec![
        Row {
            source: "Gazzola, Argentina & Mahadevan 2014",
            compared: "exponent of Re ~ Sw^a, laminar (model: Re < 5e5, all laminar friction)"
                .into(),
            published: "4/3 (Q)".into(),
            ours: format!("{} ({})", show(&fits[0], true), pct(fits[0].0.0, 4.0 / 3.0)),
            calibrated: format!("{} ({})", show(&fits[1], true), pct(fits[1].0.0, 4.0 / 3.0)),
        },
        Row {
            source: "Gazzola, Argentina & Mahadevan 2014",
            compared: "exponent of Re ~ Sw^a, turbulent (model: Re > 5e6)".into(),
            published: "1 (Q)".into(),
            ours: format!("{} ({})", show(&fits[0], false), pct(fits[0].2.0, 1.0)),
            calibrated: format!("{} ({})", show(&fits[1], false), pct(fits[1].2.0, 1.0)),
        },
    ]
}

/// Lines (or, on log axes, points) of (x, y) per labelled series.
fn plot_lines(
    file: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(&str, Vec<(f64, f64)>)],
    reference: Option<f64>,
    log_axes: bool,
) {
    let path = Path::new(OUT).join(file);
    let root = SVGBackend::new(&path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).expect("draws");
    let all = series.iter().flat_map(|(_, p)| p.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in all {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if let Some(r) = reference {
        (y0, y1) = (y0.min(r), y1.max(r));
    }
    let colours = [BLUE, RED, GREEN, MAGENTA];
    if log_axes {
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(
                (x0 / 2.0..x1 * 2.0).log_scale(),
                (y0 / 2.0..y1 * 2.0).log_scale(),
            )
            .expect("chart");
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .expect("mesh");
        for (k, (name, points)) in series.iter().enumerate() {
            let c = colours[k % colours.len()];
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .expect("series")
                .label(*name)
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, c.filled()));
        }
        // Reference slopes through the first series' smallest-Sw and largest-Sw points.
        let pts = &series[0].1;
        let first = pts
            .iter()
            .copied()
            .fold((f64::MAX, 0.0), |a, p| if p.0 < a.0 { p } else { a });
        let last = pts
            .iter()
            .copied()
            .fold((0.0, 0.0), |a, p| if p.0 > a.0 { p } else { a });
        for (anchor, slope) in [(first, 4.0 / 3.0), (last, 1.0)] {
            let line = [x0 / 2.0, x1 * 2.0].map(|x| (x, anchor.1 * (x / anchor.0).powf(slope)));
            chart
                .draw_series(DashedLineSeries::new(line, 6, 4, BLACK.stroke_width(1)))
                .expect("slope");
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()
            .expect("legend");
    } else {
        let pad = 0.1 * (y1 - y0).max(1e-3);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0 * 0.9..x1 * 1.05, (y0 - pad)..(y1 + pad))
            .expect("chart");
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .expect("mesh");
        for (k, (name, points)) in series.iter().enumerate() {
            let c = colours[k % colours.len()];
            chart
                .draw_series(LineSeries::new(points.clone(), c.stroke_width(2)).point_size(4))
                .expect("series")
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        if let Some(r) = reference {
            chart
                .draw_series(DashedLineSeries::new(
                    [(x0 * 0.9, r), (x1 * 1.05, r)],
                    6,
                    4,
                    BLACK.into(),
                ))
                .expect("reference")
                .label("published")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .border_style(BLACK)
            .background_style(WHITE)
            .draw()
            .expect("legend");
    }
    root.present().expect("writes the plot");
}

fn table(rows: &[Row]) -> String {
    let mut t = String::from(
        "| Source | Compared | Published (certainty) | Ours, default coefficients (difference) | Ours, cf_scale calibrated to the paper's table 1 speeds (difference) |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        writeln!(
            t,
            "| {} | {} | {} | {} | {} |",
            r.source, r.compared, r.published, r.ours, r.calibrated
        )
        .unwrap();
    }
    t
}

/// Registers DejaVu Sans (the `dejavu` crate's bytes) with plotters' `ab_glyph`
/// rasteriser under the family the plots name, so that their text is laid out with
/// the same metrics on any machine, with or without system fonts.
fn register_font() {
    use plotters::style::{FontStyle, register_font};
    for (style, bytes) in [
        (FontStyle::Normal, dejavu::sans::regular()),
        (FontStyle::Bold, dejavu::sans::bold()),
    ] {
        if register_font("sans-serif", style, bytes).is_err() {
            panic!("DejaVu Sans is not a font plotters can read");
        }
    }
}

fn main() {
    register_font();
    std::fs::create_dir_all(OUT).expect("creates docs/validation");
    let started = std::time::Instant::now();
    let mut log = String::new();
    let default = HydroParams::default();
    let calibrated = calibrate_to_paper(&mut log);
    let mut rows = paper_rows(&default, &calibrated);
    rows.extend(carling_rows(&default, &calibrated, &mut log));
    rows.extend(tytell_rows(&default, &calibrated));
    rows.extend(borazjani_rows(&default, &calibrated));
    rows.extend(gazzola_rows(&default, &calibrated));
    let text = format!(
        "<!-- Written by `cargo run --release --example validation`; do not edit. -->\n\n{}\n{}",
        table(&rows),
        log.lines().map(|l| format!("- {l}\n")).collect::<String>()
    );
    std::fs::write(Path::new(OUT).join("table.md"), &text).expect("writes");
    splice_into_page(&text);
    print!("{text}");
    println!("done in {:.0} s", started.elapsed().as_secs_f64());
}

/// Between these two lines `docs/validation.md` holds the table as this run wrote it,
/// so that the page cannot fall behind the program.
const PAGE: &str = "docs/validation.md";
const PAGE_BEGIN: &str = "<!-- table: begin -->";
const PAGE_END: &str = "<!-- table: end -->";

fn splice_into_page(table: &str) {
    let page = std::fs::read_to_string(PAGE).expect("reads docs/validation.md");
    let (Some(begin), Some(end)) = (page.find(PAGE_BEGIN), page.find(PAGE_END)) else {
        panic!("{PAGE} lacks the lines {PAGE_BEGIN} and {PAGE_END}");
    };
    let spliced = format!("{}{PAGE_BEGIN}\n{table}{}", &page[..begin], &page[end..]);
    std::fs::write(PAGE, spliced).expect("writes docs/validation.md");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_fit_finds_an_exact_exponential_and_the_linear_envelope_misfit() {
        let (a, alpha, rms) = fit_exponential_envelope(|x| 0.1 * (1.5 * (x - 1.0)).exp());
        assert!((a - 0.1).abs() < 1e-9 && (alpha - 1.5).abs() < 1e-9 && rms < 1e-9);
        // Derived in docs/validation.md (D): the best exponential has a few per cent of rms error.
        let (_, alpha, rms) = fit_exponential_envelope(|x| 0.125 * (x + 0.03125) / 1.03125);
        assert!(
            alpha > 1.0 && alpha < 2.0 && rms > 0.02 && rms < 0.15,
            "{alpha} {rms}"
        );
    }

    #[test]
    fn the_power_law_fit_recovers_an_exponent_and_prefactor() {
        let points: Vec<(f64, f64)> = (1..10)
            .map(|k| (k as f64, 0.3 * (k as f64).powf(4.0 / 3.0)))
            .collect();
        let (b, c) = power_law_fit(&points);
        assert!((b - 4.0 / 3.0).abs() < 1e-12 && (c - 0.3).abs() < 1e-12);
    }

    #[test]
    fn a_scaled_body_swims_with_a_tail_excursion_near_twice_the_gait_amplitude() {
        // Law 1 imposes the curvature of y = A e^{alpha (X/L - 1)} sin(kX - phi) on an
        // inextensible body: for a small amplitude the tail moves about +-A.
        let mut p = params(&HydroParams::default(), 0.2, 1e-6);
        p.solver.cells = 20;
        let gait = Gait::law_one(0.016, 1.0, 0.128, 3.0);
        let s = swim(&p, gait);
        assert!(s.speed > 0.0, "{s:?}");
        let ratio = s.tail_pp / (2.0 * gait.amplitude);
        assert!(ratio > 0.7 && ratio < 1.3, "{ratio}");
    }
}
