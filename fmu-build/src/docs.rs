//! documentation/index.html: what the model is, every variable (generated from the
//! same description as the XML, so the page cannot disagree with it), how to drive it,
//! and pictures: the committed PNGs of docs/images/ (made by examples/make_pictures.py),
//! compiled in and embedded as data URIs, so the archive keeps its three entries and its
//! bytes depend only on the sources.

/// The body's planform, side view and sections.
pub const BODY_SHAPE_PNG: &[u8] = include_bytes!("../../docs/images/body_shape.png");
/// The page's fmpy example: path, speeds and heading.
pub const EXAMPLE_PLOT_PNG: &[u8] = include_bytes!("../../docs/images/example_plot.png");
/// Mean speed and efficiency over gait frequency and amplitude.
pub const SPEED_MAP_PNG: &[u8] = include_bytes!("../../docs/images/speed_map.png");
/// The helix gait from above, from the side and in 3-D.
pub const CORKSCREW_PNG: &[u8] = include_bytes!("../../docs/images/corkscrew.png");

/// An `<img>` whose source is the PNG itself, base64-encoded.
pub fn embedded_png(png: &[u8], alt: &str) -> String {
    format!(
        "<img alt=\"{}\" style=\"max-width: 100%\" src=\"data:image/png;base64,{}\">",
        escape(alt),
        STANDARD.encode(png)
    )
}
use base64::Engine;
use base64::engine::general_purpose::STANDARD;
use model_description::{ModelDescription, ScalarVariable, VarType, format_real};
use quick_xml::escape::escape;

use model_description::rules::{causality_str, variability_str};

pub fn index_html(md: &ModelDescription) -> String {
    index_html_with_platforms(md, "")
}

/// The page with a section on the platforms (crate::targets::platforms_html)
/// before the variables.
pub fn index_html_with_platforms(md: &ModelDescription, platforms: &str) -> String {
    let d = &md.default_experiment;
    let mut html = String::new();
    html.push_str(&format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{name} FMU</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.4; }}
table {{ border-collapse: collapse; font-size: 90%; }}
td, th {{ border: 1px solid #aaa; padding: 2px 6px; text-align: left; }}
code, pre {{ background: #f4f4f4; }}
</style>
</head>
<body>
<h1>{name}: a self-propelled eel-like swimmer</h1>
<p>{description}.</p>
<p>The body is a 1&nbsp;m eel-like beam with elliptic cross-sections whose curvature is
imposed by the gait (travelling waves in the horizontal and the vertical plane); the
head motion in three dimensions (position, attitude, velocities) results from the
Newton-Euler dynamics of the body under the reactive fluid forces of Lighthill's
large-amplitude elongated-body theory (Lighthill 1960, 1969), extended with viscous
drag and friction and a nose added-mass force, plus gravity, buoyancy and a ballast
that rights the body, in water that may flow. It follows the simplified model of
"Self-propelled eel-like body dynamics: simplified model and optimisation of laws of
deformation" (FIV 2008, Flow-Induced Vibration conference), extended to 3-D; see
Boyer et al. (2007) cited there for the full model. A master that leaves the 3-D
variables at their start values gets the planar swimmer, with the same numbers.</p>
<p>{body}</p>
<p>The default body (the <code>body.*</code> parameters' start values): a
half-ellipsoid head, then a linear taper to the tail, with elliptic sections.</p>
<p>Another body: the String parameter <code>body.profile</code>. Empty (its start
value) keeps the parametric body; a name picks a profile shipped in this FMU's
<code>resources/profiles/NAME.csv</code> (<code>anguilliform</code>: the body of Kern
&amp; Koumoutsakos 2006 and Gazzola et al. 2011, with a finite tail fin in height;
<code>paper_default</code>: the default body as a table); anything else is the path
of a CSV file with the header <code>s,half_width,half_height</code>: s = X/L strictly
increasing from 0 to 1, the half-axes as fractions of <code>body.length</code>,
linearly interpolated between rows, at least two rows, <code>#</code> lines are
comments. The table replaces the six parametric shape parameters
(<code>body.head_length</code> to <code>body.tail_half_height</code>, then ignored);
the head, for its axial added mass and frontal area, ends where the section area is
largest. A bad table (unsorted or out-of-range s, a negative or non-numeric value, a
missing or misspelt column, too few rows, an unreadable file, an unknown name) makes
<code>fmi2ExitInitializationMode</code> answer <code>fmi2Error</code>, with a log
message naming the file, the line and the problem; after <code>fmi2Reset</code>
another value can be set.</p>

<h2>Gait laws</h2>
<p>The integer parameter <code>gait.law</code> chooses how the imposed curvature varies
along the body (X from the nose, L = <code>body.length</code>, phi the wave phase,
advancing at 2 pi <code>gait.frequency</code>):</p>
<ul>
<li><b>1, lateral deflection</b> (Tytell; the paper's optimisation): the curvature is
d&sup2;y/dX&sup2; of y = A e^(alpha (X/L - 1)) sin(2 pi X / lambda - phi), A =
<code>gait.amplitude</code>.</li>
<li><b>2, curvature wave</b>: K0 e^(alpha (X/L - 1)) sin(2 pi X / lambda - phi), K0 =
<code>gait.curvature_amplitude</code>.</li>
<li><b>3, polynomial envelope</b>: d&sup2;y/dX&sup2; of y = A E(X/L) sin(2 pi X / lambda -
phi), E(s) = (e0 + e1 s + e2 s&sup2;) / (e0 + e1 + e2), the coefficients
<code>gait.envelope_c0</code>, <code>_c1</code>, <code>_c2</code> (defaults 1, 0, 0;
Carling et al. 1998's linear envelope is 0.03125, 1, 0). Their sum must be positive
and at least 1e-3 (|e0| + |e1| + |e2|): anything else is refused with
<code>fmi2Error</code> naming the three values (set them in one call while running).</li>
<li><b>4, curvature at control points</b>: the curvature at X = 0, L/7, ..., L is
<code>gait.curvature[1]</code> .. <code>gait.curvature[8]</code> (FMI 3: the array
<code>gait.curvature</code>), interpolated along the body by a not-a-knot cubic spline
(which reproduces any cubic profile exactly); for a central pattern generator or a
joint-level controller. The vertical plane has the dive curvature only;
<code>gait.frequency</code> then only paces the <code>cycle.*</code> outputs.</li>
</ul>
<p>Every law adds <code>gait.turn_curvature</code> (uniform, horizontal plane) and
<code>gait.dive_curvature</code> (uniform, vertical plane); laws 1 to 3 have the same
wave in the vertical plane with <code>gait.pitch_amplitude</code> (1 and 3) or
<code>gait.pitch_curvature_amplitude</code> (2), delayed by
<code>gait.pitch_phase</code>. Every gait input is filtered; amplitudes, turn and dive
curvatures and the control-point curvatures start at 0, so the body starts straight.</p>

<h2>In three dimensions</h2>
<ul>
<li>World frame with <code>z</code> up; gravity is -g e3 (<code>fluid.gravity</code>).
The default body is neutral (its density is the water's); its ballast
(<code>body.ballast_offset</code>, the sections' mass centres below the backbone)
rights it when it rolls or pitches.</li>
<li>Attitude of the nose direction: <code>head.heading</code> (yaw, unwrapped),
<code>head.pitch</code> (positive nose up), <code>head.roll</code> (positive right side
down, unwrapped), with their rates; start attitude <code>initial.pitch</code>,
<code>initial.roll</code>, start height <code>initial.z</code>.</li>
<li>Gait in the vertical plane: <code>gait.pitch_amplitude</code> (laws 1 and 3) or
<code>gait.pitch_curvature_amplitude</code> (law 2), the same wave as the lateral one
delayed by <code>gait.pitch_phase</code>; <code>gait.dive_curvature</code> bends the body
uniformly in the vertical plane, <b>positive dives</b> (as a positive
<code>gait.turn_curvature</code> turns clockwise seen from above, decreasing the
heading).</li>
<li><code>water.current_x/y/z</code>: the water's velocity, world frame. Fluid loads,
<code>head.speed_through_water</code> and the <code>cycle.*</code> metrics are relative
to the water (<code>cycle.mean_ground_speed</code> over ground); a current that changes
in time also pushes on the displaced water (Froude-Krylov).</li>
<li>Internal moment at X = i L/10: <code>torque.bending[i]</code> (horizontal plane),
<code>torque.pitch_bending[i]</code> (vertical plane), <code>torque.torsion[i]</code>;
<code>energy.kinetic</code> is the body's kinetic energy.</li>
</ul>
<p>The helix gait (law 1, amplitudes 0.08&nbsp;m in both planes, pitch phase pi/2): the
body corkscrews forward on a straight mean path, its roll held by the ballast.</p>
<p>{corkscrew}</p>

<h2>How to drive it</h2>
<ul>
<li>Co-Simulation or Model Exchange (see Interfaces), modelIdentifier <code>{id}</code>,
GUID (FMI 3.0: instantiationToken) <code>{guid}</code>.
Default experiment: start {start} s, stop {stop} s, communication step {step} s.</li>
<li>Parameters (causality <code>parameter</code>) are set after instantiation and
during initialisation; the <code>tunable</code> ones may also change at communication
points.</li>
<li>Inputs (the gait: amplitudes, curvature amplitudes, envelope growth and polynomial
envelope, wavelength, frequency, pitch phase, turning and diving curvatures, control-point
curvatures; the water current) are set at any communication point (and before
initialisation) and held over the next step; the body follows them through a
critically damped second-order filter of time constant <code>gait.time_constant</code>,
so the shape never jumps, but accelerations, powers and bending moments respond at
once.</li>
<li>Values outside a variable's min/max, NaN and infinities are refused
(<code>fmi2Error</code>, nothing changed, a log message names the variable).</li>
<li>Variable communication step sizes, <code>fmi2GetFMUstate</code> /
<code>fmi2SetFMUstate</code> and state serialisation are supported.</li>
<li>Outputs named <code>cycle.*</code> are 0 until the first gait cycle completes. A cycle that ends
within 1e-9 max(|t|, h) after a communication point t (step h) is counted at t, with its own
metrics, whichever way the master rounds t (12 &times; 0.7 or 0.7 + &hellip; + 0.7).</li>
<li>Reference results of the default experiment, recorded from this FMU, are in
<code>extra/org.fmi-standard.fmi-ls-ref/</code> (FMI-LS-REF draft): see
<a href="fmi-ls-ref.txt">fmi-ls-ref.txt</a>.</li>
</ul>

<h2>Example (Python, fmpy)</h2>
<pre>
import numpy as np
from fmpy import simulate_fmu

# at t = 5 s: slower beat and a turn (a repeated time makes a step)
signals = np.array([(0.0, 4 / 3, 0.0), (5.0, 4 / 3, 0.0), (5.0, 1.0, 0.5), (20.0, 1.0, 0.5)],
                   dtype=[("time", np.float64), ("gait.frequency", np.float64),
                          ("gait.turn_curvature", np.float64)])
result = simulate_fmu("EelSwimmer.fmu", stop_time=20.0, output_interval=0.01,
                      input=signals, output=["head.x", "head.y", "cycle.mean_speed"])
print(result["head.x"][-1], result["cycle.mean_speed"][-1])
</pre>
<p>fmpy interpolates Real inputs linearly between rows; a time given twice makes
a jump, as above. What this example gives:</p>
<p>{example}</p>
<p>Mean speed and efficiency of the last gait cycle over a grid of frequency and
amplitude (wavelength 1&nbsp;m, warm-started runs; <code>examples/sweep.py</code> in the
source repository):</p>
<p>{speed_map}</p>

{platforms}<h2>Variables</h2>
<table>
<tr><th>#</th><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>
"#,
        name = escape(md.model_name.as_str()),
        description = escape(md.description.as_str()),
        id = escape(md.co_simulation.model_identifier.as_str()),
        guid = escape(md.guid.as_str()),
        start = d.start_time,
        stop = d.stop_time,
        step = d.step_size,
        body = embedded_png(BODY_SHAPE_PNG, "Body shape: top view, side view and sections"),
        example = embedded_png(EXAMPLE_PLOT_PNG, "Example: path, speed and heading"),
        speed_map = embedded_png(SPEED_MAP_PNG, "Mean speed and efficiency map"),
        platforms = platforms,
        corkscrew = embedded_png(CORKSCREW_PNG, "The helix gait: top view, side view and 3-D path"),
    ));
    for (i, v) in md.variables.iter().enumerate() {
        html.push_str(&row(i + 1, v));
    }
    html.push_str("</table>\n</body>\n</html>\n");
    html
}

fn row(index: usize, v: &ScalarVariable) -> String {
    let value = |x: Option<f64>| match (x, v.var_type) {
        (None, _) => String::new(),
        (Some(x), VarType::Boolean) => (x != 0.0).to_string(),
        (Some(x), _) => format_real(x),
    };
    format!(
        "<tr><td>{index}</td><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        escape(v.name.as_str()),
        v.value_reference,
        v.var_type,
        causality_str(v.causality),
        variability_str(v.variability),
        escape(v.unit.as_deref().unwrap_or("")),
        v.start_text
            .as_ref()
            .map_or_else(|| value(v.start), |t| format!("\"{}\"", escape(t))),
        value(v.min),
        value(v.max),
        escape(v.description.as_str()),
    )
}
