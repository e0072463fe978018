"""An animated GIF of EelSwimmer from the environments' renderer: DepthHeading-v0 (from
above and from the side) diving to 0.6 m below its start, then turning by about 65
degrees, with a simple feedback law in the loop, 10 s at 10 frames/s.

The law reads the observation: a proportional turn on the heading error, and for the
depth a pitch set-point proportional to the depth error (bounded to +-0.35 rad) held by
a proportional dive curvature with pitch-rate damping. Its gains were tried by hand on
this scenario; it is an illustration, not a designed controller (examples/
depth_control.py has that).

The body drawn is a schematic through the three points the FMU outputs (nose, centre
of mass, tail tip), not the backbone: eelswimmer/envs/render.py.

    .venv/bin/python examples/animate.py [--fmu target/fmu/EelSwimmer.fmu] [--out docs/images/swim.gif]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium
import numpy as np
from PIL import Image

import eelswimmer  # noqa: F401  (registers the environments)

ROOT = Path(__file__).resolve().parents[1]
SECONDS = 10.0
FPS = 10
CONTROL_STEP = 0.05  # s: two env steps a frame
# (t s, heading rad, z m): level, then down 0.6 m from 0.5 s, then turn from 4.5 s.
SETPOINTS = [(0.0, 0.0, 0.0), (0.5, 0.0, -0.6), (4.5, 1.2, -0.6)]
TURN_GAIN = 1.5  # 1/m per rad of heading error
DEPTH_GAIN = 0.8  # rad of pitch set-point per m of depth error
PITCH_MAX = 0.35  # rad
PITCH_GAIN = 1.0  # 1/m per rad of pitch error
PITCH_RATE_GAIN = 0.3  # 1/m per rad/s


def feedback(obs: np.ndarray) -> np.ndarray:
    """[turn, dive] curvatures (1/m) from DepthHeading-v0's observation. Signs: a
    positive turn lowers the heading, a positive dive lowers the pitch."""
    heading_error, depth_error, _, pitch, pitch_rate = obs[:5]
    pitch_setpoint = np.clip(DEPTH_GAIN * depth_error, -PITCH_MAX, PITCH_MAX)
    dive = -PITCH_GAIN * (pitch_setpoint - pitch) + PITCH_RATE_GAIN * pitch_rate
    return np.clip([-TURN_GAIN * heading_error, dive], -1.0, 1.0).astype(np.float32)


def frames(fmu: str | None) -> list[Image.Image]:
    env = gymnasium.make("EelSwimmer/DepthHeading-v0", fmu=fmu, control_step=CONTROL_STEP,
                         episode_seconds=SECONDS, render_mode="rgb_array")
    steps_per_frame = round(1.0 / (FPS * CONTROL_STEP))
    obs, _ = env.reset(options={"setpoints": SETPOINTS})
    images, step, done = [Image.fromarray(env.render())], 0, False
    while not done:
        obs, _, terminated, truncated, _ = env.step(feedback(obs))
        done = terminated or truncated
        step += 1
        if step % steps_per_frame == 0:
            images.append(Image.fromarray(env.render()))
    env.close()
    return images


def save_gif(images: list[Image.Image], path: Path) -> None:
    # One shared adaptive palette: the pictures have few colours, so 32 keep them and
    # the file small.
    palette = images[len(images) // 2].quantize(colors=32, method=Image.Quantize.MEDIANCUT)
    quantized = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    path.parent.mkdir(parents=True, exist_ok=True)
    quantized[0].save(path, save_all=True, append_images=quantized[1:], duration=round(1000 / FPS),
                      loop=0, optimize=True)


def main(argv=None) -> Path:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=None, help="FMI 2 archive (default: eelswimmer.find_fmu())")
    ap.add_argument("--out", default=str(ROOT / "docs" / "images" / "swim.gif"))
    args = ap.parse_args(argv)
    images = frames(args.fmu)
    out = Path(args.out)
    save_gif(images, out)
    print(f"wrote {out}: {len(images)} frames, {out.stat().st_size / 1e3:.0f} kB")
    return out


if __name__ == "__main__":
    main()
