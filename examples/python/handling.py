#!/usr/bin/env python3
"""The handling diagrams of the bundled car with a locked and an open differential, from Python.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/handling.py handling.png

The same curves as `cornering sweep --speed 10,20,30 [--differential open]` (the README's two
pictures): delta - l rho against ay at 10, 20 and 30 m/s, unstable parts dotted, folds as dots.
"""
import sys

import matplotlib

matplotlib.use("Agg")  # no display: write the file
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cornering  # noqa: E402


def draw(axes, result, title):
    deg = np.degrees
    for curve in result.curves["curve"]:
        c = result.where(result["curve"] == curve)
        speed = c["u"][0]
        y = deg(c["delta_minus_l_rho"])
        # the whole curve dotted (unstable), its stable stretches solid over it
        line, = axes.plot(c["ay"], y, ":", lw=1.0)
        axes.plot(c["ay"], np.where(c["stable"], y, np.nan), lw=1.8, color=line.get_color(),
                  label=f"u = {speed:g} m/s")
        fold = c["point"] == "fold"
        axes.plot(c["ay"][fold], y[fold], "o", color="black", ms=5,
                  label="fold (largest ay)" if curve == result.curves["curve"][-1] else None)
    axes.set_title(title)
    axes.set_xlabel("lateral acceleration $a_y$ [m/s²]")
    axes.set_ylabel(r"$\delta - l\rho$ [deg]")
    axes.set_xlim(0, 10)
    axes.set_ylim(-1, 4)
    axes.grid(True, alpha=0.3)
    axes.plot([], [], ":", color="grey", label="unstable (steer and torque held)")
    axes.legend(loc="upper left", fontsize=8)


def main(argv):
    if len(argv) != 2:
        print(f"usage: {argv[0]} OUTPUT.png", file=sys.stderr)
        return 2
    car = cornering.Vehicle.builtin("compact_rwd")
    speeds = [10, 20, 30]
    locked = cornering.sweep(car, speed=speeds, differential="locked")
    open_ = cornering.sweep(car, speed=speeds, differential="open")
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    draw(left, locked, f"{car.name}: locked differential")
    draw(right, open_, f"{car.name}: open differential")
    figure.tight_layout()
    figure.savefig(argv[1], dpi=110)
    for name, r in (("locked", locked), ("open", open_)):
        folds = r.where(r["point"] == "fold")["ay"]
        print(f"{name}: {r.curves.rows} curves, {r.rows} points, folds at ay = "
              + ", ".join(f"{a:.2f}" for a in folds) + " m/s^2")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
