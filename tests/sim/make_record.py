#!/usr/bin/env python3
"""A band-limited displacement record shaped like a ground motion, for sdre-sil --trajectory.

Deterministic for a given seed (Python's Mersenne Twister and IEEE arithmetic only, no other
package). The record, sampled uniformly at --rate Hz:

    y(t) = e(t) g(t) + f(t) n(t)

g: Gaussian white noise through the Clough-Penzien ground-motion filter, integrated twice:
   the Kanai-Tajimi ground filter (--ground-hz, damping 0.6) and the Clough-Penzien high-pass
   (--corner-hz, damping 0.6) shape the acceleration, and dividing that filter by s^2 gives the
   displacement exactly, no drift to correct; a second-order Butterworth high-pass at
   --corner-hz then takes out the long-period content a 0.19 m stroke cannot hold, and a
   fourth-order Butterworth low-pass at --lowpass-hz is the band limit of the record's
   processing. The displacement spectrum peaks near 0.5-1 Hz, falls as f^-3 above the ground
   frequency and as f^-7 above the band limit. Each section is discretised by the bilinear transform, pre-warped at its own frequency; the
   filters run --settle s before the record starts, so g is stationary.
e: a smooth envelope, C2 (quintic smoothstep): rest for --pad s, rise over --rise s, strong
   motion for --strong s, decay over --decay s, rest for --pad s. The record starts and ends at
   exactly 0 with zero velocity and acceleration.
   g is scaled so that the peak speed of e g (central differences) is --peak-speed m/s.
n: the white floor, independent Gaussian noise of one-sided spectral density --floor m/sqrt(Hz)
   (per-sample RMS --floor sqrt(rate / 2): 22 um at 1 kHz, 10 um at 200 Hz for the default
   1 um/sqrt(Hz), which the band-limited part meets near 9 Hz), faded in and out by f over --floor-fade s at the ends
   so that the first and last samples are exactly 0.

The header line is time_s,position_m; '#' lines after it say how the record was made and what it
came out as (peak speed of e g, peak |y|), for a reader; sdre-sil skips them.
"""

import argparse
import math
import random
import sys

DAMPING = 0.6  # Kanai-Tajimi and Clough-Penzien damping: firm soil


def bilinear(b, a, w0, rate):
    """Analog section (b0 + b1 s + b2 s^2) / (a0 + a1 s + a2 s^2) to a digital biquad by the
    bilinear transform pre-warped at w0 (rad/s): (b0, b1, b2, a1, a2), a0 normalised to 1."""
    k = w0 / math.tan(w0 / (2.0 * rate))
    nb = (b[0] + b[1] * k + b[2] * k * k, 2.0 * (b[0] - b[2] * k * k),
          b[0] - b[1] * k + b[2] * k * k)
    na = (a[0] + a[1] * k + a[2] * k * k, 2.0 * (a[0] - a[2] * k * k),
          a[0] - a[1] * k + a[2] * k * k)
    return (nb[0] / na[0], nb[1] / na[0], nb[2] / na[0], na[1] / na[0], na[2] / na[0])


def biquad(section, x):
    """Filter the list x by one section (direct form II transposed)."""
    b0, b1, b2, a1, a2 = section
    z1 = z2 = 0.0
    out = []
    for v in x:
        y = b0 * v + z1
        z1 = b1 * v - a1 * y + z2
        z2 = b2 * v - a2 * y
        out.append(y)
    return out


def ground_sections(ground_hz, corner_hz, lowpass_hz, rate):
    """Displacement of the Clough-Penzien model, the drift high-pass and the band limit, as
    biquads."""
    wg = 2.0 * math.pi * ground_hz
    wf = 2.0 * math.pi * corner_hz
    wl = 2.0 * math.pi * lowpass_hz
    z = DAMPING
    return [
        # Kanai-Tajimi: (wg^2 + 2 z wg s) / (s^2 + 2 z wg s + wg^2)
        bilinear((wg * wg, 2.0 * z * wg, 0.0), (wg * wg, 2.0 * z * wg, 1.0), wg, rate),
        # Clough-Penzien s^2 / (s^2 + 2 z wf s + wf^2), divided by s^2 (acceleration to
        # displacement)
        bilinear((1.0, 0.0, 0.0), (wf * wf, 2.0 * z * wf, 1.0), wf, rate),
        # second-order Butterworth high-pass at the corner
        bilinear((0.0, 0.0, 1.0), (wf * wf, math.sqrt(2.0) * wf, 1.0), wf, rate),
    ] + [
        # fourth-order Butterworth low-pass: the band limit of the record's processing
        bilinear((wl * wl, 0.0, 0.0), (wl * wl, wl / q, 1.0), wl, rate)
        for q in (0.5 / math.cos(math.pi / 8.0), 0.5 / math.cos(3.0 * math.pi / 8.0))
    ]


def smoothstep(u):
    """0 below 0, 1 above 1, C2 in between."""
    u = min(max(u, 0.0), 1.0)
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)


def make_record(args):
    rate = args.rate
    duration = 2.0 * args.pad + args.rise + args.strong + args.decay
    count = int(round(duration * rate)) + 1
    settle = int(round(args.settle * rate))
    rng = random.Random(args.seed)
    ground = [rng.gauss(0.0, 1.0) for _ in range(settle + count)]
    floor = [rng.gauss(0.0, 1.0) for _ in range(count)]
    for section in ground_sections(args.ground_hz, args.corner_hz, args.lowpass_hz, rate):
        ground = biquad(section, ground)
    ground = ground[settle:]
    end = duration - args.pad
    motion = []
    for i in range(count):
        t = i / rate
        e = smoothstep((t - args.pad) / args.rise) * smoothstep((end - t) / args.decay)
        motion.append(e * ground[i])
    peak = max(abs(motion[i + 1] - motion[i - 1]) * rate / 2.0 for i in range(1, count - 1))
    scale = args.peak_speed / peak
    floor_rms = args.floor * math.sqrt(rate / 2.0)
    times = [i / rate for i in range(count)]
    record = []
    for i in range(count):
        t = times[i]
        fade = smoothstep(t / args.floor_fade) * smoothstep((duration - t) / args.floor_fade)
        record.append(scale * motion[i] + fade * floor_rms * floor[i])
    record[0] = 0.0
    record[-1] = 0.0
    peak_y = max(abs(v) for v in record)
    return times, record, floor_rms, peak_y


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seed", type=int, required=True, help="random seed")
    p.add_argument("--peak-speed", type=float, required=True,
                   help="peak speed of the band-limited part (m/s)")
    p.add_argument("--out", required=True, help="CSV file to write")
    p.add_argument("--rate", type=float, default=1000.0, help="sample rate (Hz), default 1000")
    p.add_argument("--ground-hz", type=float, default=3.0,
                   help="Kanai-Tajimi ground frequency (Hz), default 3")
    p.add_argument("--corner-hz", type=float, default=0.5,
                   help="Clough-Penzien and drift high-pass corner (Hz), default 0.5")
    p.add_argument("--lowpass-hz", type=float, default=4.0,
                   help="band limit, fourth-order Butterworth (Hz), default 4")
    p.add_argument("--floor", type=float, default=1e-6,
                   help="white floor, one-sided density (m/sqrt(Hz)), default 1e-6")
    p.add_argument("--pad", type=float, default=1.5, help="rest at each end (s), default 1.5")
    p.add_argument("--rise", type=float, default=2.0, help="envelope rise (s), default 2")
    p.add_argument("--strong", type=float, default=8.0, help="strong motion (s), default 8")
    p.add_argument("--decay", type=float, default=8.0, help="envelope decay (s), default 8")
    p.add_argument("--floor-fade", type=float, default=0.5,
                   help="fade of the floor at each end (s), default 0.5")
    p.add_argument("--settle", type=float, default=20.0,
                   help="filter run-in before the record (s), default 20")
    args = p.parse_args()
    if not (args.rate > 0 and args.peak_speed > 0 and args.floor >= 0 and args.pad > 0 and
            args.rise > 0 and args.strong >= 0 and args.decay > 0 and args.floor_fade > 0 and
            0 < args.corner_hz < args.ground_hz < args.rate / 2 and args.settle >= 0):
        p.error("every duration, rate and level positive; corner < ground < rate / 2")
    times, record, floor_rms, peak_y = make_record(args)
    with open(args.out, "w") as f:
        f.write("time_s,position_m\n")
        f.write("# make_record.py --seed %d --peak-speed %.6g --rate %.6g --ground-hz %.6g "
                "--corner-hz %.6g --floor %.6g --pad %.6g --rise %.6g --strong %.6g "
                "--decay %.6g --floor-fade %.6g --settle %.6g\n"
                % (args.seed, args.peak_speed, args.rate, args.ground_hz, args.corner_hz,
                   args.floor, args.pad, args.rise, args.strong, args.decay, args.floor_fade,
                   args.settle))
        f.write("# floor RMS per sample %.6g m; peak |y| %.6g m\n" % (floor_rms, peak_y))
        for t, y in zip(times, record):
            f.write("%r,%.12g\n" % (t, y))
    sys.stdout.write("%s: %d samples at %g Hz, peak band-limited speed %g m/s, peak |y| %.4g m, "
                     "floor RMS %.3g m\n" % (args.out, len(times), args.rate, args.peak_speed,
                                             peak_y, floor_rms))


if __name__ == "__main__":
    main()
