#!/usr/bin/env python3
"""Loops, table and goal check of an isolator test (tools/isolator-test, docs/isolator-tests.md).

usage:
  plot_isolator.py LOG.csv CYCLES.csv SUMMARY.json OUT.png
      force against displacement over the protocol's full cycles (the specimen force the
      controller estimates against the measured position, one colour per block, the true loop
      in grey beneath), beside the displacement and the tracking error against time
  plot_isolator.py --table CYCLES.csv SUMMARY.json
      prints the blocks' means and the worst measured-vs-true k_eff and xi_eq differences
      (and those of the offline force estimate, when the cycles carry them)
  plot_isolator.py --check SUMMARY.json MAX_ERROR_M K_EFF_TOL XI_EQ_TOL
      exit 1 unless the run completed without a fault, max |error| <= MAX_ERROR_M, and in
      every full cycle |k_eff - k_eff_true| / k_eff_true <= K_EFF_TOL and the same for xi_eq
"""
import csv
import io
import json
import math
import sys


def read_cycles(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = []
    for r in rows:
        c = {}
        for k, v in r.items():
            if k == "status":
                c[k] = v
            else:
                c[k] = float(v)
        out.append(c)
    return out


def read_json(path):
    with open(path) as f:
        return json.load(f)


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def worst(cycles, key):
    """The cycle with the largest finite cycles[key] (None when there is none)."""
    best = None
    for c in cycles:
        v = c.get(key)
        if finite(v) and (best is None or v > best[key]):
            best = c
    return best


def cell(v, scale=1.0, fmt="%.4g"):
    return fmt % (scale * v) if finite(v) else "n/a"


def print_table(cycles, summary):
    print("isolator test: %d full cycles in %d blocks, %.1f s, max |error| %s mm, faults %s"
          % (len(summary["cycles"]), len(summary["blocks"]), summary["sim_seconds"],
             cell(summary["max_abs_error_m"], 1e3, "%.3f"), summary["faults"]))
    fmt = "  %5s %6s %9s %11s %11s %7s %7s %9s %9s %8s"
    print(fmt % ("block", "cycles", "D (mm)", "k_eff kN/m", "(true)", "xi_eq", "(true)",
                 "E (kJ)", "Q (kN)", "k var"))
    for b in summary["blocks"]:
        print(fmt % (b["block"], b["cycles"], cell(b["amplitude_m"], 1e3, "%.2f"),
                     cell(b["k_eff_mean_N_m"], 1e-3), cell(b["k_eff_true_mean_N_m"], 1e-3),
                     cell(b["xi_eq_mean"], 1.0, "%.4f"), cell(b["xi_eq_true_mean"], 1.0, "%.4f"),
                     cell(b["energy_mean_J"], 1e-3), cell(b["strength_mean_N"], 1e-3),
                     cell(b["k_eff_variation"], 100.0, "%.2f%%")))
    for key, name in (("k_eff_difference", "k_eff"), ("xi_eq_difference", "xi_eq")):
        c = worst(cycles, key)
        if c is None:
            print("worst measured-vs-true %s difference: n/a" % name)
        else:
            print("worst measured-vs-true %s difference: %.3f %% (block %d, cycle %d)"
                  % (name, 100.0 * c[key], c["block"], c["cycle"]))
    for key, name in (("k_eff_offline_difference", "k_eff"),
                      ("xi_eq_offline_difference", "xi_eq")):
        c = worst(cycles, key)
        if c is not None:  # the force computed after the run (docs/isolator-tests.md)
            print("worst offline-vs-true %s difference: %.3f %% (block %d, cycle %d)"
                  % (name, 100.0 * c[key], c["block"], c["cycle"]))


def check(summary, max_error, k_tol, xi_tol):
    problems = []
    if not summary.get("completed"):
        problems.append("the run did not complete")
    if summary.get("faults") != 0 or summary.get("fault_ticks") != 0:
        problems.append("faults latched: %s (%s)" % (summary.get("faults"),
                                                      ",".join(summary.get("fault_names", []))))
    if not (finite(summary.get("max_abs_error_m")) and summary["max_abs_error_m"] <= max_error):
        problems.append("max |error| %s m above %g m" % (summary.get("max_abs_error_m"),
                                                          max_error))
    if not summary["cycles"]:
        problems.append("no full cycle")
    for c in summary["cycles"]:
        where = "block %d cycle %d" % (c["block"], c["cycle"])
        if c["status"] != "ok":
            problems.append("%s: status %s" % (where, c["status"]))
            continue
        if not (finite(c["k_eff_difference"]) and c["k_eff_difference"] <= k_tol):
            problems.append("%s: k_eff %s against %s N/m (%s)" % (
                where, c["k_eff_N_m"], c["k_eff_true_N_m"], c["k_eff_difference"]))
        if not (finite(c["xi_eq_difference"]) and c["xi_eq_difference"] <= xi_tol):
            problems.append("%s: xi_eq %s against %s (%s)" % (
                where, c["xi_eq"], c["xi_eq_true"], c["xi_eq_difference"]))
    kd = max((c["k_eff_difference"] for c in summary["cycles"]
              if finite(c["k_eff_difference"])), default=float("nan"))
    xd = max((c["xi_eq_difference"] for c in summary["cycles"]
              if finite(c["xi_eq_difference"])), default=float("nan"))
    print("%d cycles: max |error| %s m (bound %g), worst k_eff difference %.4g (bound %g), "
          "worst xi_eq difference %.4g (bound %g), saturated ticks %s"
          % (len(summary["cycles"]), summary.get("max_abs_error_m"), max_error, kd, k_tol, xd,
             xi_tol, summary.get("saturated_ticks")))
    for p in problems:
        print("FAIL: " + p)
    return 1 if problems else 0


def plot(log_path, cycles, summary, out_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image  # a dependency of matplotlib

    t, yd, y, ym, fs, fe = [], [], [], [], [], []
    with open(log_path, newline="") as f:
        for row in csv.DictReader(f):
            t.append(float(row["time_s"]))
            yd.append(float(row["y_ref_m"]))
            y.append(float(row["y_true_m"]))
            ym.append(float(row["y_meas_m"]))
            fs.append(float(row["specimen_force_N"]))
            fe.append(float(row["specimen_force_estimate_N"]))
    blocks = sorted({int(c["block"]) for c in cycles})
    colours = plt.get_cmap("viridis")
    colour_of = {b: colours(i / max(1, len(blocks) - 1)) for i, b in enumerate(blocks)}

    fig = plt.figure(figsize=(12, 6))
    grid = fig.add_gridspec(2, 2, width_ratios=(1.1, 1.0))
    loops = fig.add_subplot(grid[:, 0])
    disp = fig.add_subplot(grid[0, 1])
    err = fig.add_subplot(grid[1, 1], sharex=disp)
    dt = t[1] - t[0] if len(t) > 1 else 1e-3
    labelled = set()
    for c in cycles:
        i0 = max(0, int(round((c["start_s"] - t[0]) / dt)))
        i1 = min(len(t), int(round((c["end_s"] - t[0]) / dt)) + 1)
        b = int(c["block"])
        loops.plot([1e3 * v for v in y[i0:i1]], [1e-3 * v for v in fs[i0:i1]], "-",
                   color="0.75", lw=2.0, zorder=1)
        label = None
        if b not in labelled:
            bs = [s for s in summary["blocks"] if s["block"] == b]
            label = "block %d" % b
            if bs and finite(bs[0]["k_eff_mean_N_m"]):
                label += ": D %.0f mm, k_eff %.3g kN/m, xi %.3f" % (
                    1e3 * bs[0]["amplitude_m"], 1e-3 * bs[0]["k_eff_mean_N_m"],
                    bs[0]["xi_eq_mean"])
            labelled.add(b)
        loops.plot([1e3 * v for v in ym[i0:i1]], [1e-3 * v for v in fe[i0:i1]], "-",
                   color=colour_of[b], lw=0.7, zorder=2, label=label)
    loops.set_xlabel("displacement (mm)")
    loops.set_ylabel("specimen force (kN)")
    loops.set_title("full cycles: estimated force vs measured position\n"
                    "(grey: true force vs true position)", fontsize="medium")
    loops.grid(True, alpha=0.3)
    loops.legend(loc="upper left", fontsize="x-small")
    disp.plot(t, [1e3 * v for v in yd], "k--", lw=1.0, label="reference")
    disp.plot(t, [1e3 * v for v in y], "b-", lw=0.7, label="actual")
    disp.set_ylabel("displacement (mm)")
    disp.legend(loc="upper right", fontsize="small")
    err.plot(t, [1e3 * (a - b) for a, b in zip(y, yd)], "r-", lw=0.6)
    err.set_ylabel("tracking error y - y_d (mm)")
    err.set_xlabel("time (s)")
    for a in (disp, err):
        a.grid(True, alpha=0.3)
    kd = worst(cycles, "k_eff_difference")
    xd = worst(cycles, "xi_eq_difference")
    fig.suptitle("Isolator test on the simulated rig (tracking mode): max |error| %s mm; "
                 "measured vs true, worst cycle: k_eff %s %%, xi_eq %s %%"
                 % (cell(summary["max_abs_error_m"], 1e3, "%.3f"),
                    cell(kd["k_eff_difference"] if kd else None, 100.0, "%.2f"),
                    cell(xd["xi_eq_difference"] if xd else None, 100.0, "%.2f")),
                 fontsize="medium")
    fig.tight_layout()
    # small enough for the repository (docs/img): 80 dpi, a 64-colour palette
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=80)
    buffer.seek(0)
    Image.open(buffer).convert("RGB").quantize(colors=64).save(out_path, optimize=True)


def main(argv):
    args = argv[1:]
    if len(args) == 3 and args[0] == "--table":
        print_table(read_cycles(args[1]), read_json(args[2]))
        return 0
    if len(args) == 5 and args[0] == "--check":
        return check(read_json(args[1]), float(args[2]), float(args[3]), float(args[4]))
    if len(args) == 4 and not args[0].startswith("--"):
        plot(args[0], read_cycles(args[1]), read_json(args[2]), args[3])
        return 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
