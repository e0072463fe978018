"""Makes the pictures committed under docs/images/ (shown by the README, and embedded in
the FMU's documentation/index.html by fmu-build), all through the packaged FMU:

- body_shape.png     planform, side view and sections of the default body (the
                     geometry of docs/model.md §2 with the FMU's parameter start values),
- example_plot.png   the documentation's fmpy example: path, forward speed and heading,
- path.png           head and tail-tip paths of that example,
- heading_control.png  the closed loop of examples/heading_control.py,
- depth_control.png  the closed loops of examples/depth_control.py,
- corkscrew.png      the helix gait of examples/helix.toml from above, from the side and in 3-D,
- speed_map.png      mean speed and efficiency over frequency x amplitude (examples/sweep.py).

    .venv/bin/python examples/make_pictures.py [--fmu target/fmu/EelSwimmer.fmu] [--out docs/images]
        [--only corkscrew depth_control ...]

Then rebuild the FMU (`cargo run --release -p fmu-build`) so its documentation carries
the new pictures.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402

import depth_control as dc  # noqa: E402
import heading_control as hc  # noqa: E402
import sweep  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DPI = 90
# PNG metadata without the software version, so the files change only when the picture does.
METADATA = {"Software": None}


def _save(fig, path: Path) -> None:
    fig.savefig(path, dpi=DPI, metadata=METADATA)
    plt.close(fig)
    print(f"wrote {path} ({path.stat().st_size} bytes)")


def half_axes(p: dict[str, float], x: np.ndarray):
    """a(X), b(X) as crates/physics/src/geometry.rs: half-ellipsoid head, then a linear taper."""
    lh, length = p["body.head_length"], p["body.length"]
    r = 1.0 - x / lh
    s = np.sqrt(np.clip(1.0 - r * r, 0.0, None))
    u = (x - lh) / (length - lh)
    a = np.where(x < lh, p["body.head_half_width"] * s,
                 p["body.head_half_width"] + (p["body.tail_half_width"] - p["body.head_half_width"]) * u)
    b = np.where(x < lh, p["body.head_half_height"] * s,
                 p["body.head_half_height"] + (p["body.tail_half_height"] - p["body.head_half_height"]) * u)
    return a, b


def body_shape(fmu: str, path: Path) -> None:
    md = read_model_description(fmu)
    p = {v.name: float(v.start) for v in md.modelVariables if v.name.startswith("body.")}
    x = np.linspace(0.0, p["body.length"], 801)
    a, b = half_axes(p, x)
    fig = plt.figure(figsize=(9, 5.2))
    grid = fig.add_gridspec(2, 4, height_ratios=[1, 1], hspace=0.45, wspace=0.35)
    top = fig.add_subplot(grid[0, :])
    top.fill_between(x, -a, a, color="tab:blue", alpha=0.35, lw=0)
    top.plot(x, a, "tab:blue", x, -a, "tab:blue", lw=1)
    top.fill_between(x, -b - 0.16, b - 0.16, color="tab:orange", alpha=0.35, lw=0)
    top.plot(x, b - 0.16, "tab:orange", x, -b - 0.16, "tab:orange", lw=1)
    top.text(0.62, 0.055, "top view: half-width a(X) (in the swimming plane)", ha="center", fontsize=9)
    top.text(0.62, -0.245, "side view: half-height b(X)", ha="center", fontsize=9)
    top.axvline(p["body.head_length"], color="k", ls=":", lw=0.8)
    top.annotate("end of the half-ellipsoid head, X = l_h", (p["body.head_length"], -0.08),
                 xytext=(0.16, -0.095), fontsize=8, arrowprops={"arrowstyle": "->", "lw": 0.6})
    top.set_aspect("equal")
    top.set_xlim(-0.03, p["body.length"] + 0.03)
    top.set_ylim(-0.27, 0.11)
    top.set_yticks([])
    top.set_xlabel("X from the nose (m)")
    top.set_title(f"EelSwimmer body: L = {p['body.length']:g} m, l_h = {p['body.head_length']:g} m, "
                  f"a_h = {p['body.head_half_width']:g} m, b_h = {p['body.head_half_height']:g} m, "
                  f"a_t = {p['body.tail_half_width']:g} m, b_t = {p['body.tail_half_height']:g} m",
                  fontsize=9)
    theta = np.linspace(0, 2 * np.pi, 200)
    for k, xs in enumerate((0.05, p["body.head_length"], 0.5, 0.95 * p["body.length"])):
        ax = fig.add_subplot(grid[1, k])
        (ai,), (bi,) = half_axes(p, np.array([xs]))
        ax.fill(ai * np.cos(theta), bi * np.sin(theta), color="tab:gray", alpha=0.5)
        ax.set_aspect("equal")
        ax.set_xlim(-0.07, 0.07)
        ax.set_ylim(-0.07, 0.07)
        ax.set_title(f"section at X = {xs:.2f} m", fontsize=8)
        ax.tick_params(labelsize=7)
    fig.text(0.5, 0.02, "elliptic sections: width 2a in the plane, height 2b (docs/model.md section 2)",
             ha="center", fontsize=8)
    _save(fig, path)


def example_run(fmu: str):
    """The fmpy example of the README and the FMU documentation."""
    dtype = [("time", float), ("gait.frequency", float), ("gait.turn_curvature", float)]
    signals = np.array([(0, 4 / 3, 0), (5, 4 / 3, 0), (5, 1.0, 0.5), (20, 1.0, 0.5)], dtype=dtype)
    return simulate_fmu(fmu, stop_time=20, output_interval=0.01, input=signals,
                        output=["head.x", "head.y", "tail.x", "tail.y", "head.heading",
                                "head.forward_speed", "cycle.mean_speed"])


def example_plot(r, path: Path) -> None:
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(r["head.x"], r["head.y"], lw=1)
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_xlabel("head.x (m)")
    ax1.set_ylabel("head.y (m)")
    ax1.set_title("path of the nose")
    ax1.grid(alpha=0.3)
    ax2.plot(r["time"], r["head.forward_speed"], lw=0.7, label="head.forward_speed (m/s)")
    ax2.plot(r["time"], r["cycle.mean_speed"], lw=1.5, label="cycle.mean_speed (m/s)")
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("speed (m/s)")
    ax2.grid(alpha=0.3)
    ax2b = ax2.twinx()
    ax2b.plot(r["time"], np.degrees(r["head.heading"]), color="tab:red", lw=1, label="head.heading")
    ax2b.set_ylabel("head.heading (degrees)", color="tab:red")
    ax2.axvline(5.0, color="k", ls=":", lw=0.8)
    ax2.set_title("t = 5 s: frequency 4/3 -> 1 Hz, turn curvature 0 -> 0.5 1/m", fontsize=9)
    ax2.legend(loc="center left", fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def path_plot(r, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(8, 4.6))
    ax.plot(r["tail.x"], r["tail.y"], lw=0.6, color="tab:orange", label="tail tip")
    ax.plot(r["head.x"], r["head.y"], lw=1.4, color="tab:blue", label="nose")
    i = int(np.searchsorted(r["time"], 5.0))
    ax.plot(r["head.x"][i], r["head.y"][i], "ko", ms=4)
    ax.annotate("t = 5 s: slower beat, turn curvature 0.5 1/m (clockwise)",
                (r["head.x"][i], r["head.y"][i]), xytext=(8, -16), textcoords="offset points", fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("EelSwimmer.fmu driven by fmpy: 20 s, the README example")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


# examples/helix.toml as FMU start values (law 1 is the FMU's default).
HELIX = {"gait.amplitude": 0.08, "gait.pitch_amplitude": 0.08, "gait.pitch_phase": np.pi / 2,
         "gait.alpha": 3.0, "gait.wavelength": 1.0, "gait.frequency": 4.0 / 3.0}
HELIX_STOP = 12.0


def corkscrew(fmu: str, path: Path) -> None:
    r = simulate_fmu(fmu, stop_time=HELIX_STOP, output_interval=0.01, start_values=HELIX,
                     output=["head.x", "head.y", "head.z", "tail.x", "tail.y", "tail.z",
                             "head.roll"])
    fig = plt.figure(figsize=(12, 5))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.7, 1])
    top, side = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0])
    for ax, vertical, label in ((top, "y", "y (m)"), (side, "z", "z (m), up")):
        ax.plot(r["tail.x"], r[f"tail.{vertical}"], lw=0.6, color="tab:orange", label="tail tip")
        ax.plot(r["head.x"], r[f"head.{vertical}"], lw=1.2, color="tab:blue", label="nose")
        ax.set_ylim(-0.3, 0.3)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x (m)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left", ncol=2)
    top.set_title("examples/helix.toml (law 1, A = B = 0.08 m, pitch_phase = pi/2): from above",
                  fontsize=9)
    side.set_title("from the side", fontsize=9)
    # The last three gait cycles in 3-D: the tail tip goes round the mean path.
    last = r["time"] >= HELIX_STOP - 3 * 0.75 - 1e-9
    ax3 = fig.add_subplot(grid[:, 1], projection="3d")
    ax3.plot(r["tail.x"][last], r["tail.y"][last], r["tail.z"][last], lw=0.8, color="tab:orange",
             label="tail tip")
    ax3.plot(r["head.x"][last], r["head.y"][last], r["head.z"][last], lw=1.2, color="tab:blue",
             label="nose")
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("y (m)")
    ax3.set_zlabel("z (m)")
    ax3.set_box_aspect((np.ptp(r["head.x"][last]), 0.5, 0.5))
    for axis in (ax3.yaxis, ax3.zaxis):
        axis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
    ax3.set_title(f"the last three cycles in 3-D; roll at the end "
                  f"{np.degrees(r['head.roll'][-1]):.1f} deg", fontsize=9)
    ax3.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, path)


def heading_picture(fmu: str, out: Path) -> None:
    model = hc.identify(fmu)
    rec = hc.closed_loop(fmu, hc.design(model))
    hc.plot(rec, out / "heading_control.png", dpi=DPI)
    print(f"wrote {out / 'heading_control.png'}")


def depth_picture(fmu: str, out: Path) -> None:
    depth = dc.design_depth(dc.identify_depth(fmu))
    heading = hc.design(hc.identify(fmu))
    dc.plot(dc.closed_loop(fmu, depth, heading), out / "depth_control.png", dpi=DPI)
    print(f"wrote {out / 'depth_control.png'}")


def speed_map(fmu: str, out: Path) -> None:
    fmu_bytes = Path(fmu).read_bytes()
    points = sweep.grid(sweep.FREQUENCIES, sweep.AMPLITUDES, sweep.WAVELENGTHS)
    results = sweep.run_sequential(points, fmu_bytes)
    sweep.plot(results, out / "speed_map.png", dpi=DPI)
    print(f"wrote {out / 'speed_map.png'}")


def example_pictures(fmu: str, out: Path) -> None:
    r = example_run(fmu)
    example_plot(r, out / "example_plot.png")
    path_plot(r, out / "path.png")


PICTURES = {
    "body_shape": lambda fmu, out: body_shape(fmu, out / "body_shape.png"),
    "example": example_pictures,
    "heading_control": heading_picture,
    "depth_control": depth_picture,
    "corkscrew": lambda fmu, out: corkscrew(fmu, out / "corkscrew.png"),
    "speed_map": speed_map,
}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(hc.DEFAULT_FMU))
    ap.add_argument("--out", default=str(ROOT / "docs" / "images"))
    ap.add_argument("--only", nargs="+", choices=sorted(PICTURES), default=list(PICTURES),
                    help="make only these pictures (default: all)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in args.only:
        PICTURES[name](args.fmu, out)


if __name__ == "__main__":
    main()
