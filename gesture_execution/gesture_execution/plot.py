"""gesture_plot: render a gesture's joint trajectories and the hand's path as a PNG, for tuning gestures.

  ./dec run gesture_execution gesture_plot wave -o wave.png [--gestures-file F] [--duration-ms 4000]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from dec_common.pepper import REST_POSE

from .gestures import load_gestures
from .kinematics import arms
from .trajectory import plan, sample, validate


def render(name: str, gestures_file: str, output: str, duration_ms: int = 0) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    gestures, problems = load_gestures(gestures_file)
    if name not in gestures:
        raise SystemExit(f"gesture_plot: no valid gesture '{name}' (valid: {', '.join(sorted(gestures))}; "
                         f"problems: {'; '.join(problems) or 'none'})")
    g = gestures[name]
    trajectory = plan(g.joints, g.keyframes, g.times, REST_POSE, duration_ms / 1000.0 if duration_ms else None)
    samples = sample(trajectory, REST_POSE)
    validate(samples)
    ts = samples["__time__"]
    fig, (ax_j, ax_p) = plt.subplots(1, 2, figsize=(13, 5))
    for joint in trajectory.joints:
        ax_j.plot(ts, samples[joint], label=joint)
    for keys, times in zip(trajectory.keyframes, trajectory.times):
        ax_j.plot(times, keys, "k.", markersize=4)
    ax_j.set(xlabel="time (s)", ylabel="angle (rad)", title=f"{name}: joint trajectories (dots: keyframes)")
    ax_j.legend(fontsize=7, ncol=2)
    model = arms()
    for side, color in (("R", "tab:red"), ("L", "tab:blue")):
        if not any(j.startswith(side) for j in trajectory.joints):
            continue
        path = []
        for k in range(len(ts)):
            angles = {j: float(samples[j][k]) for j in trajectory.joints}
            path.append(model.position(f"{side}Hand", {**REST_POSE, **angles}))
        path = np.array(path)
        ax_p.plot(path[:, 0], path[:, 2], color=color, label=f"{'right' if side == 'R' else 'left'} hand")
        ax_p.plot(*model.shoulder(side)[[0, 2]], "o", color=color)
    ax_p.set(xlabel="forward x (m, torso frame)", ylabel="up z (m)", title="hand path (side view)")
    ax_p.set_aspect("equal")
    ax_p.legend()
    fig.tight_layout()
    out = Path(output)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def main(argv=None) -> int:
    from .gesture_execution_node import _package_file
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gesture")
    parser.add_argument("-o", "--output", default=None, help="PNG file (default <gesture>.png)")
    parser.add_argument("--gestures-file", default=_package_file("gesture.yaml"))
    parser.add_argument("--duration-ms", type=int, default=0)
    args = parser.parse_args(argv)
    out = render(args.gesture.lower(), args.gestures_file, args.output or f"{args.gesture}.png", args.duration_ms)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
