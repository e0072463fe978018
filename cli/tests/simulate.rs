//! `eel simulate` run as a user runs it: the built binary, its output and files.
mod common;
use common::{eel, scratch, stderr, stdout};

use std::path::PathBuf;
use std::process::Output;

use eelswimmer::fmu::variables::{self, Access};
use eelswimmer::{GaitInputs, Outputs, Params, Swimmer};

type Getter = fn(&Outputs) -> f64;

fn output_getters() -> Vec<(&'static str, Getter)> {
    variables::variables()
        .iter()
        .filter_map(|v| match v.access {
            Access::Output { get, .. } => Some((v.name, get)),
            _ => None,
        })
        .collect()
}

/// Header and rows of a CSV file, the rows parsed to f64.
fn read_csv(path: &PathBuf) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let header = reader.headers().unwrap().iter().map(String::from).collect();
    let rows = reader
        .records()
        .map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn run_ok(args: &[&str]) -> Output {
    let out = eel(args);
    assert!(
        out.status.success(),
        "eel {args:?} failed: {}",
        stderr(&out)
    );
    out
}

/// The number printed after `label` on the metrics line that starts with it.
fn printed_number(text: &str, label: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with(label))
        .unwrap_or_else(|| panic!("no line {label:?} in\n{text}"));
    line.trim_start()[label.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn defaults_run_the_paper_gait_for_20_s_and_print_the_last_cycle_metrics() {
    let out = run_ok(&["simulate", "--quiet"]);
    let text = stdout(&out);
    let mut swimmer = Swimmer::paper_initial();
    for k in 1..=2000 {
        swimmer.advance_to(k as f64 * 0.01).unwrap();
    }
    let cycle = *swimmer.last_cycle().unwrap();
    let cycles = printed_number(&text, "simulated 20 s; gait cycles completed:");
    assert_eq!(cycles, swimmer.outputs().cycle_count as f64);
    assert!(cycles >= 20.0, "{text}");
    let speed = printed_number(&text, "mean speed");
    assert_eq!(format!("{speed:.6}"), format!("{:.6}", cycle.mean_speed));
    assert!(speed > 0.5 && speed < 1.0, "{text}");
    let checks = [
        ("mean fluid power", cycle.mean_power),
        ("efficiency eta_f", cycle.efficiency),
        ("Strouhal number", cycle.strouhal),
        ("tail amplitude", cycle.tail_amplitude),
    ];
    for (label, expected) in checks {
        let printed = printed_number(&text, label);
        assert_eq!(format!("{printed:.6}"), format!("{expected:.6}"), "{label}");
    }
    assert!(text.contains("L/s") && text.contains("final head position"));
}

#[test]
fn csv_header_is_the_tables_output_names_and_has_a_row_per_communication_point() {
    let dir = scratch("csv_header");
    let csv = dir.join("out.csv");
    run_ok(&[
        "simulate",
        "--stop",
        "2",
        "--interval",
        "0.05",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let (header, rows) = read_csv(&csv);
    let expected: Vec<String> = std::iter::once("time")
        .chain(output_getters().iter().map(|(name, _)| *name))
        .map(String::from)
        .collect();
    assert_eq!(header, expected);
    assert_eq!(rows.len(), 41);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], k as f64 * 0.05, "time of row {k}");
    }
}

#[test]
fn csv_to_stdout_moves_the_metrics_to_stderr() {
    let out = run_ok(&["simulate", "--stop", "1", "--interval", "0.1", "--csv", "-"]);
    let text = stdout(&out);
    assert!(text.starts_with("time,head.x,"), "{text}");
    assert_eq!(text.lines().count(), 12);
    assert!(stderr(&out).contains("gait cycles completed"));
}

#[test]
fn schedule_changes_the_outputs_after_its_time_and_not_before() {
    let dir = scratch("schedule_effect");
    let config = dir.join("turn.toml");
    std::fs::write(
        &config,
        "[[schedule]]\ntime = 1.0\nfrequency = 1.0\nturn_curvature = 0.5\n",
    )
    .unwrap();
    let (with, without) = (dir.join("with.csv"), dir.join("without.csv"));
    let common = ["simulate", "--stop", "3", "--interval", "0.1", "--csv"];
    run_ok(
        &[
            &common[..],
            &[with.to_str().unwrap()],
            &["--config", config.to_str().unwrap()],
        ]
        .concat(),
    );
    run_ok(&[&common[..], &[without.to_str().unwrap()]].concat());
    let (header, a) = read_csv(&with);
    let (_, b) = read_csv(&without);
    let heading = header.iter().position(|h| h == "head.heading").unwrap();
    let yaw_rate = header.iter().position(|h| h == "head.yaw_rate").unwrap();
    for (ra, rb) in a.iter().zip(&b).take_while(|(r, _)| r[0] < 1.0) {
        assert_eq!(ra, rb, "rows before the change must not differ");
    }
    for (ra, rb) in a.iter().zip(&b).filter(|(r, _)| r[0] > 1.0) {
        assert_ne!(ra[yaw_rate], rb[yaw_rate], "t = {}", ra[0]);
    }
    let turned = a.last().unwrap()[heading] - b.last().unwrap()[heading];
    assert!(
        turned.abs() > 0.1,
        "the turn changed the heading by only {turned} rad"
    );
}

#[test]
fn bad_values_exit_non_zero_with_a_message_naming_the_field() {
    let dir = scratch("bad_values");
    let typo = dir.join("typo.toml");
    std::fs::write(&typo, "[solver]\ncels = 50\n").unwrap();
    let bad_entry = dir.join("bad_entry.toml");
    std::fs::write(&bad_entry, "[[schedule]]\ntime = 0.5\nturn = 1.0\n").unwrap();
    let off_grid = dir.join("off_grid.toml");
    std::fs::write(&off_grid, "[[schedule]]\ntime = 0.005\nalpha = 2\n").unwrap();
    let cases: [(&[&str], &[&str]); 6] = [
        (&["--wavelength", "-1"], &["gait.wavelength", "-1"]),
        (&["--cells", "3"], &["solver.cells", "3"]),
        (&["--law", "7"], &["gait.law", "7"]),
        (&["--config", typo.to_str().unwrap()], &["cels"]),
        (&["--config", bad_entry.to_str().unwrap()], &["turn"]),
        (
            &["--config", off_grid.to_str().unwrap()],
            &["0.005", "interval"],
        ),
    ];
    for (flags, words) in cases {
        let out = eel(&[&["simulate", "--stop", "1"][..], flags].concat());
        let message = stderr(&out);
        assert!(!out.status.success(), "{flags:?} was accepted");
        assert!(!message.contains("panicked"), "{flags:?}: {message}");
        for word in words {
            assert!(
                message.contains(word),
                "{flags:?}: {word:?} not in {message}"
            );
        }
    }
}

#[test]
fn period_flag_sets_the_frequency_to_its_inverse() {
    let dir = scratch("period");
    let (by_period, by_frequency) = (dir.join("p.csv"), dir.join("f.csv"));
    let common = ["simulate", "--stop", "1", "--interval", "0.1", "--csv"];
    run_ok(
        &[
            &common[..],
            &[by_period.to_str().unwrap(), "--period", "0.5"],
        ]
        .concat(),
    );
    run_ok(
        &[
            &common[..],
            &[by_frequency.to_str().unwrap(), "--frequency", "2"],
        ]
        .concat(),
    );
    let default = dir.join("d.csv");
    run_ok(&[&common[..], &[default.to_str().unwrap()]].concat());
    assert_eq!(read_csv(&by_period), read_csv(&by_frequency));
    assert_ne!(read_csv(&by_period).1, read_csv(&default).1);
}

#[test]
fn svg_plot_draws_the_paths_and_one_polygon_per_outline() {
    let dir = scratch("plot_svg");
    let svg = dir.join("swim.svg");
    run_ok(&[
        "simulate",
        "--stop",
        "2",
        "--outlines",
        "4",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(80)]);
    // plotters writes paths as <polyline> and filled outlines as <polygon>: four
    // outlines in each of the two views.
    assert_eq!(text.matches("<polygon").count(), 2 * 4);
    assert!(text.matches("<polyline").count() >= 2 * (2 + 4));
    assert!(text.contains("x (m)") && text.contains("y (m)") && text.contains("z (m), up"));
    assert!(text.contains("top view: law 1: A = 0.08 m") && text.contains("side view: law 1"));
}

#[test]
fn the_config_takes_the_three_dimensional_parameters_inputs_and_schedule() {
    let dir = scratch("config_3d");
    let config = dir.join("dive.toml");
    std::fs::write(
        &config,
        "[body]\nballast_offset = 0.004\n[fluid]\ngravity = 9.8\n\
         [initial]\nz = -1.0\npitch = 0.1\nroll = 0.05\n\
         [inputs]\npitch_amplitude = 0.01\npitch_curvature_amplitude = 0.5\n\
         pitch_phase = 1.0\ndive_curvature = 0.0\ncurrent_x = 0.1\ncurrent_y = -0.1\n\
         current_z = 0.01\n\
         [[schedule]]\ntime = 0.5\ndive_curvature = 0.3\ncurrent_z = 0.0\n",
    )
    .unwrap();
    let csv = dir.join("out.csv");
    let args = ["simulate", "--stop", "1", "--interval", "0.05", "--csv"];
    let config_arg = ["--config", config.to_str().unwrap()];
    run_ok(&[&args[..], &[csv.to_str().unwrap()], &config_arg[..]].concat());
    let (header, rows) = read_csv(&csv);

    let mut params = Params::default();
    params.body.ballast_offset = 0.004;
    params.fluid.gravity = 9.8;
    params.initial.z = -1.0;
    params.initial.pitch = 0.1;
    params.initial.roll = 0.05;
    let initial = GaitInputs {
        pitch_amplitude: 0.01,
        pitch_curvature_amplitude: 0.5,
        pitch_phase: 1.0,
        current_x: 0.1,
        current_y: -0.1,
        current_z: 0.01,
        ..GaitInputs::default()
    };
    let mut swimmer = Swimmer::new(params, initial).unwrap();
    let z = header.iter().position(|h| h == "head.z").unwrap();
    let pitch = header.iter().position(|h| h == "head.pitch").unwrap();
    for (k, row) in rows.iter().enumerate() {
        if k > 0 {
            swimmer.advance_to(k as f64 * 0.05).unwrap();
        }
        let o = swimmer.outputs();
        assert_eq!(row[z].to_bits(), o.head_z.to_bits(), "head.z at row {k}");
        assert_eq!(
            row[pitch].to_bits(),
            o.pitch.to_bits(),
            "head.pitch at row {k}"
        );
        if k == 10 {
            let diving = GaitInputs {
                dive_curvature: 0.3,
                current_z: 0.0,
                ..initial
            };
            swimmer.set_inputs(diving).unwrap();
        }
    }
    assert!(
        (rows[0][z] + 1.0).abs() < 0.01,
        "starts near z = -1: {}",
        rows[0][z]
    );
}

#[test]
fn dive_flag_takes_the_swimmer_down_and_the_report_says_how_deep() {
    let out = run_ok(&[
        "simulate",
        "--stop",
        "4",
        "--quiet",
        "--dive-curvature",
        "0.1",
    ]);
    let text = stdout(&out);
    let line = text
        .lines()
        .find(|l| l.starts_with("final head position"))
        .unwrap();
    let z: f64 = line
        .split("z = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(z < -0.1, "{text}");
    assert!(
        text.contains("final attitude: heading") && text.contains("pitch") && text.contains("roll")
    );
    let level = run_ok(&["simulate", "--stop", "4", "--quiet"]);
    assert!(
        stdout(&level).contains("z = 0.000000 m"),
        "{}",
        stdout(&level)
    );
}

#[test]
fn the_example_configs_run() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    for example in [
        "helix.toml",
        "dive.toml",
        "turning.toml",
        "paper_initial.toml",
    ] {
        let config = root.join("examples").join(example);
        run_ok(&[
            "simulate",
            "--stop",
            "1",
            "--quiet",
            "--config",
            config.to_str().unwrap(),
        ]);
    }
}

/// An RGB image: its width and the pixels row by row.
struct Image {
    width: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn read(path: &std::path::Path) -> Image {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut rgb = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut rgb).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        rgb.truncate(info.buffer_size());
        Image {
            width: info.width as usize,
            rgb,
        }
    }

    /// Whether the pixel is darker than mid grey: text is drawn in black.
    fn dark(&self, row: usize, col: usize) -> bool {
        let at = 3 * (row * self.width + col);
        self.rgb[at..at + 3].iter().all(|&c| c < 128)
    }

    /// The lengths of the runs of dark pixels along `row`.
    fn dark_runs(&self, row: usize) -> Vec<usize> {
        let mut runs = vec![0];
        for col in 0..self.width {
            match (self.dark(row, col), runs.last_mut()) {
                (true, Some(run)) => *run += 1,
                (false, Some(0)) => {}
                (false, _) => runs.push(0),
                (true, None) => unreachable!("runs is never empty"),
            }
        }
        runs.retain(|&n| n > 0);
        runs
    }
}

/// The PNG has the SVG's text, rasterised from the font the command carries
/// (no system font needed): the title, in the strip above the top panel where
/// nothing else is drawn.
#[test]
fn png_plot_carries_the_title_without_a_system_font() {
    let dir = scratch("plot_png");
    let png = dir.join("swim.png");
    run_ok(&["simulate", "--stop", "1", "--plot", png.to_str().unwrap()]);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let image = Image::read(&png);
    assert_eq!(image.width, 1200);
    // The title strip (40 px) above the top panel holds the title alone: rows
    // crossing its letters have many short dark runs, and no row there is
    // crossed by a line (a frame, an axis, a path) of 60 px or more.
    let rows: Vec<Vec<usize>> = (0..40).map(|row| image.dark_runs(row)).collect();
    let letters = rows.iter().map(Vec::len).max().unwrap();
    assert!(
        letters >= 20,
        "at most {letters} dark runs in a row of the title strip"
    );
    let longest = rows.iter().flatten().max().copied().unwrap_or(0);
    assert!(
        longest < 60,
        "a dark run of {longest} px in the title strip: not text"
    );
}

#[test]
fn csv_equals_a_direct_swimmer_run_with_the_same_schedule_bit_for_bit() {
    let dir = scratch("bit_for_bit");
    let config = dir.join("schedule.toml");
    std::fs::write(
        &config,
        "[inputs]\namplitude = 0.1\n\
         [[schedule]]\ntime = 0.5\nfrequency = 1.0\nturn_curvature = 0.5\n\
         [[schedule]]\ntime = 1.2\nalpha = 2.0\n",
    )
    .unwrap();
    let csv = dir.join("out.csv");
    let args = ["simulate", "--stop", "2", "--interval", "0.02", "--csv"];
    run_ok(
        &[
            &args[..],
            &[csv.to_str().unwrap(), "--config", config.to_str().unwrap()],
        ]
        .concat(),
    );
    let (_, rows) = read_csv(&csv);

    let interval = 0.02;
    let initial = GaitInputs {
        amplitude: 0.1,
        ..GaitInputs::default()
    };
    let turning = GaitInputs {
        frequency: 1.0,
        turn_curvature: 0.5,
        ..initial
    };
    let schedule = [
        (25, turning),
        (
            60,
            GaitInputs {
                alpha: 2.0,
                ..turning
            },
        ),
    ];
    let mut swimmer = Swimmer::new(Params::default(), initial).unwrap();
    let getters = output_getters();
    assert_eq!(rows.len(), 101);
    for (k, row) in rows.iter().enumerate() {
        if k > 0 {
            swimmer.advance_to(k as f64 * interval).unwrap();
        }
        // A master records the outputs a step returned, then sets the next inputs.
        let o = swimmer.outputs();
        assert_eq!(row[0].to_bits(), o.time.to_bits(), "time at row {k}");
        for (i, (name, get)) in getters.iter().enumerate() {
            assert_eq!(row[i + 1].to_bits(), get(o).to_bits(), "{name} at row {k}");
        }
        for (_, inputs) in schedule.iter().filter(|(step, _)| *step == k) {
            swimmer.set_inputs(*inputs).unwrap();
        }
    }
}

#[test]
fn a_config_selects_a_body_profile_by_name_or_by_a_path_beside_it() {
    use eelswimmer::model::profile::BodyProfile;
    let dir = scratch("profile");
    let by_name = dir.join("anguilliform.toml");
    std::fs::write(&by_name, "[body]\nprofile = \"anguilliform\"\n").unwrap();
    let text = stdout(&run_ok(&[
        "simulate",
        "--quiet",
        "--stop",
        "4",
        "--config",
        by_name.to_str().unwrap(),
    ]));
    let mut params = Params::default();
    let table = include_str!("../../profiles/anguilliform.csv");
    params.body.profile = Some(BodyProfile::parse("anguilliform", table).unwrap());
    let mut swimmer = Swimmer::new(params, GaitInputs::default()).unwrap();
    for k in 1..=400 {
        swimmer.advance_to(k as f64 * 0.01).unwrap();
    }
    let speed = printed_number(&text, "mean speed");
    let expected = swimmer.last_cycle().unwrap().mean_speed;
    assert_eq!(format!("{speed:.6}"), format!("{expected:.6}"), "{text}");
    // A relative path is taken from the config file's folder; its errors name file and line.
    std::fs::write(
        dir.join("bad.csv"),
        "s,half_width,half_height\n0,0,0\n1.5,0.1,0.1\n",
    )
    .unwrap();
    let by_path = dir.join("by_path.toml");
    std::fs::write(&by_path, "[body]\nprofile = \"bad.csv\"\n").unwrap();
    let out = eel(&["simulate", "--quiet", "--config", by_path.to_str().unwrap()]);
    assert!(!out.status.success());
    let message = stderr(&out);
    assert!(
        message.contains("bad.csv, line 3: s = 1.5 lies outside [0, 1]"),
        "{message}"
    );
}
