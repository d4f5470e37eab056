#!/usr/bin/env python3
"""Plot sdre-identify's validation fit: measured vs model-predicted load pressure and velocity.

Usage: tools/plot_identification.py FIT.csv OUT.png

FIT.csv is what `sdre-identify LOG.csv --fit FIT.csv` writes: over the validation window the
identified mechanics and flow are driven by the measured spool position alone, from the
measured state at the window's start (an output-error simulation, no correction on the way),
next to the smoothed measurements.
"""
import csv
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    cols = {}
    with open(sys.argv[1]) as f:
        reader = csv.DictReader(f)
        for row in reader:
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v))
    t = cols['time_s']
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    ax1.plot(t, [p / 1e5 for p in cols['pl_meas_Pa']], label='measured', lw=1.2)
    ax1.plot(t, [p / 1e5 for p in cols['pl_model_Pa']], '--', label='identified model', lw=1.2)
    ax1.set_ylabel('load pressure P_L (bar)')
    ax1.legend(loc='upper right')
    ax1.grid(True, alpha=0.3)
    ax2.plot(t, [v * 1e3 for v in cols['ydot_meas_m_s']], label='measured', lw=1.2)
    ax2.plot(t, [v * 1e3 for v in cols['ydot_model_m_s']], '--', label='identified model', lw=1.2)
    ax2.set_ylabel('velocity (mm/s)')
    ax2.set_xlabel('time (s)')
    ax2.legend(loc='upper right')
    ax2.grid(True, alpha=0.3)
    fig.suptitle('Validation: the identified model driven by the measured spool position')
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    return 0


if __name__ == '__main__':
    sys.exit(main())
