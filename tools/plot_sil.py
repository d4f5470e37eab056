#!/usr/bin/env python3
"""Plots and the comparison table of sdre-sil runs.

usage:
  plot_sil.py LOG.csv [METRICS.json] OUT.png
      one run in the manner of the paper's Fig. 2: target and actual displacement, tracking
      error (y - y_d, with the TRUE plant position) and control action
  plot_sil.py --compare PAPER.csv PAPER.json TRACKING.csv TRACKING.json OUT.png
      the paper's law beside the tracking mode: displacements, both tracking errors on one
      scale, both control actions
  plot_sil.py --table PAPER.json TRACKING.json
      prints the two runs' metrics beside the paper's figures
"""
import csv
import io
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from PIL import Image  # noqa: E402  (a dependency of matplotlib)

# The article's figures: simulation (Fig. 2) and experiment (Fig. 4) on the 0.04 m, 1 Hz sine.
PAPER_SIM = {"max_abs_error_m": "about 8", "p2p_error_m": "about 1", "phase_lag_s": "30"}
PAPER_EXP = {"max_abs_error_m": "9", "p2p_error_m": "0.03", "phase_lag_s": "35"}

MODE_NAMES = {"paper": "paper law", "tracking": "tracking mode"}


def read_log(path):
    t, yd, y, u = [], [], [], []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t.append(float(row["time_s"]))
            yd.append(float(row["y_ref_m"]))
            y.append(float(row["y_true_m"]))
            u.append(float(row["u_V"]))
    return t, yd, y, u


def read_metrics(path):
    with open(path) as f:
        return json.load(f)


def mode_name(metrics):
    return MODE_NAMES.get(metrics.get("controller", "paper"), metrics.get("controller", "?"))


def mark_window(axes, metrics):
    start = metrics.get("window_start_s")
    if start is not None:
        for a in axes:
            a.axvline(start, color="0.6", lw=0.8, ls=":")


def plot_one(log_path, metrics, out_path):
    t, yd, y, u = read_log(log_path)
    err = [a - b for a, b in zip(y, yd)]

    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    ax[0].plot(t, yd, "k--", lw=1.2, label="target")
    ax[0].plot(t, y, "b-", lw=1.0, label="actual")
    ax[0].set_ylabel("displacement (m)")
    ax[0].legend(loc="upper right")
    ax[1].plot(t, err, "r-", lw=1.0)
    ax[1].set_ylabel("tracking error y - y_d (m)")
    ax[2].plot(t, u, "g-", lw=1.0)
    ax[2].set_ylabel("control action u (V)")
    ax[2].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
    title = "SDRE control, simulated rig"
    if metrics is not None:
        title = "SDRE control (%s), simulated rig" % mode_name(metrics)
        mark_window(ax, metrics)
        parts = ["max |e| %.3g mm" % (1e3 * metrics["max_abs_error_m"]),
                 "p2p diff %.3g mm" % (1e3 * metrics["p2p_error_m"])]
        if metrics.get("phase_lag_s") is not None:
            parts.append("lag %.3g ms" % (1e3 * metrics["phase_lag_s"]))
        parts.append("q = %g, r = %g" % (metrics["q"], metrics["r"]))
        if metrics.get("saturated_ticks"):
            parts.append("%d ticks at a DAC limit" % metrics["saturated_ticks"])
        title += "\n" + ", ".join(parts)
    ax[0].set_title(title)
    fig.tight_layout()
    fig.savefig(out_path, dpi=120)


def plot_compare(paper, tracking, out_path):
    """paper, tracking: (log path, metrics) of the two runs."""
    runs = []
    for (log_path, metrics), colour in ((paper, "tab:red"), (tracking, "tab:blue")):
        t, yd, y, u = read_log(log_path)
        runs.append((t, yd, y, u, metrics, colour))

    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    t0, yd0 = runs[0][0], runs[0][1]
    ax[0].plot(t0, [1e3 * v for v in yd0], "k--", lw=1.2, label="reference y_d")
    for t, yd, y, u, metrics, colour in runs:
        name = mode_name(metrics)
        ax[0].plot(t, [1e3 * v for v in y], "-", color=colour, lw=0.9, label="actual, " + name)
        ax[1].plot(t, [1e3 * (a - b) for a, b in zip(y, yd)], "-", color=colour, lw=0.9,
                   label="%s: max |e| %.3g mm for t >= %g s"
                   % (name, 1e3 * metrics["max_abs_error_m"], metrics["window_start_s"]))
        ax[2].plot(t, u, "-", color=colour, lw=0.9, label=name)
    ax[0].set_ylabel("displacement (mm)")
    ax[1].set_ylabel("error y - y_d (mm)")
    ax[2].set_ylabel("command u (V)")
    ax[2].set_xlabel("time (s)")
    for a in ax:
        a.grid(True, alpha=0.3)
        # above the panel, so that no curve hides behind it
        a.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=3, frameon=False,
                 fontsize="small", borderaxespad=0.1)
    mark_window(ax, runs[0][4])
    m = runs[0][4]
    if m.get("scenario") == "paper-sine" and m.get("amplitude_m") is not None:
        what = "%g m, %g Hz sine" % (m["amplitude_m"], m["frequency_hz"])
    else:
        what = "trajectory"
    fig.suptitle("SDRE control on the simulated rig, %s: the paper's law and the tracking mode"
                 % what, fontsize="medium")
    fig.tight_layout()
    # Small enough to keep in the repository (docs/img): 80 dpi, a 64-colour palette.
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=80)
    buffer.seek(0)
    Image.open(buffer).convert("RGB").quantize(colors=64).save(out_path, optimize=True)


def cell(value, scale, digits=3):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return "%.*g" % (digits, scale * value)


def print_table(paper, tracking):
    m = paper
    if m.get("scenario") == "paper-sine" and m.get("amplitude_m") is not None:
        what = "sine %g m, %g Hz" % (m["amplitude_m"], m["frequency_hz"])
    else:
        what = "trajectory"
    print("%s, %g s, noise %s (seed %d), q = %g, r = %g, position filter %g Hz" % (
        what, m["sim_seconds"], "on" if m["noise"] else "off", m["seed"], m["q"], m["r"],
        m["position_filter_hz"]))
    print("metrics over t >= %g s, error = true y - y_d\n" % m["window_start_s"])
    fmt = "  %-30s %12s %12s   %-18s %s"
    print(fmt % ("metric", "paper law", "tracking", "paper sim (Fig.2)", "paper exp (Fig.4)"))
    rows = [("max tracking error (mm)", "max_abs_error_m", 1e3),
            ("rms tracking error (mm)", "rms_error_m", 1e3),
            ("peak-to-peak difference (mm)", "p2p_error_m", 1e3),
            ("phase lag (ms)", "phase_lag_s", 1e3),
            ("max |u| (V)", "max_abs_u_V", 1.0)]
    for label, key, scale in rows:
        print(fmt % (label, cell(paper.get(key), scale), cell(tracking.get(key), scale),
                     PAPER_SIM.get(key, ""), PAPER_EXP.get(key, "")))
    for label, key in (("saturated ticks", "saturated_ticks"), ("gain holds", "gain_holds"),
                       ("fault ticks", "fault_ticks")):
        print(fmt % (label, paper[key], tracking[key], "", ""))
    print("\nspeed-up over real time (log included): %.0fx paper law, %.0fx tracking"
          % (paper["speed_up"], tracking["speed_up"]))


def main(argv):
    args = argv[1:]
    if len(args) == 6 and args[0] == "--compare":
        plot_compare((args[1], read_metrics(args[2])), (args[3], read_metrics(args[4])), args[5])
        return 0
    if len(args) == 3 and args[0] == "--table":
        print_table(read_metrics(args[1]), read_metrics(args[2]))
        return 0
    if len(args) in (2, 3) and not args[0].startswith("--"):
        metrics = read_metrics(args[1]) if len(args) == 3 else None
        plot_one(args[0], metrics, args[-1])
        return 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
