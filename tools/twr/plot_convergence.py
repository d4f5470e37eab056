#!/usr/bin/env python3
"""Convergence plot of sdre-twr runs: max and rms tracking error (true position against the
target) per iteration, one line per metrics file (sdre-twr --metrics).

    python3 tools/twr/plot_convergence.py --out docs/img/twr-convergence.png \
        LABEL=twr.json [LABEL=twr.json ...]
"""

import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="PNG to write")
    parser.add_argument("--goal-m", type=float, default=1e-4,
                        help="a horizontal line at this error (m), default 1e-4")
    parser.add_argument("runs", nargs="+", help="LABEL=metrics.json")
    args = parser.parse_args()

    fig, (ax_max, ax_rms) = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    for item in args.runs:
        label, _, path = item.partition("=")
        with open(path, encoding="utf-8") as f:
            rows = json.load(f)["iterations"]
        k = [r["iteration"] for r in rows]
        line, = ax_max.semilogy(k, [1e3 * r["max_abs_error_m"] for r in rows], "o-", ms=3,
                                label=label)
        ax_rms.semilogy(k, [1e3 * r["rms_error_m"] for r in rows], "o-", ms=3,
                        color=line.get_color(), label=label)
    for ax, what in ((ax_max, "max |y - r| (mm)"), (ax_rms, "rms (y - r) (mm)")):
        ax.axhline(1e3 * args.goal_m, color="grey", ls="--", lw=0.8)
        ax.set_xlabel("iteration (1: uncorrected)")
        ax.set_ylabel(what)
        ax.grid(True, which="both", lw=0.3)
    ax_max.legend(fontsize=8)
    fig.suptitle("sdre-twr: drive correction, plant 20 % off the model, noise on, tracking mode",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
