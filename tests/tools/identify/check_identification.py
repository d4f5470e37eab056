#!/usr/bin/env python3
"""ctests of the commissioning path: sdre-sil --scenario identification against plants whose
parameters differ from the paper's by +/-30 % (noise on), sdre-identify on the log, and every
identified parameter against the plant's own (the reference: what the plant was given).
Tolerances (docs/identification.md): m, sigma, beta, kqp, kqn, ke, wn, zeta within 3 %, vep
and ven within 0.02 V, Fc + mu N within 10 %. Also: logs that must be refused with exit 2.

Usage: check_identification.py SET SDRE_SIL SDRE_IDENTIFY WORK_DIR
  SET: each_high | each_low | all_high | all_low | mixed | bad_logs
"""
import os
import subprocess
import sys

PAPER = {'m': 441.0, 'sigma': 23555.0, 'Fc': 950.0, 'beta': 1e9, 'kqp': 6.15e-7, 'kqn': 5.86e-7,
         'vep': 0.43, 'ven': -0.21, 'ke': 0.49, 'wn': 152.3, 'zeta': 0.7}
MU_N = 0.01 * 4326.0
VARIED = list(PAPER)
RELATIVE = ('m', 'sigma', 'beta', 'kqp', 'kqn', 'ke', 'wn', 'zeta')


def scaled(signs):
    """The paper's parameters times 1 + 0.3 sign, for the names in signs."""
    return {name: PAPER[name] * (1.0 + 0.3 * s) for name, s in signs.items()}


def sets(name):
    if name == 'each_high':
        return [(f'{p}+30%', scaled({p: 1})) for p in VARIED]
    if name == 'each_low':
        return [(f'{p}-30%', scaled({p: -1})) for p in VARIED]
    if name == 'all_high':
        return [('all+30%', scaled({p: 1 for p in VARIED}))]
    if name == 'all_low':
        return [('all-30%', scaled({p: -1 for p in VARIED}))]
    if name == 'mixed':
        alt = {p: (1 if i % 2 == 0 else -1) for i, p in enumerate(VARIED)}
        return [('alternating', scaled(alt)),
                ('alternating, flipped', scaled({p: -s for p, s in alt.items()})),
                ('m=700 beta=6e8', {'m': 700.0, 'beta': 6e8})]
    raise SystemExit(f'unknown set {name}')


def run(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def identify_plant(sil, ident, work, label, plant_changes, seed):
    log = os.path.join(work, 'log.csv')
    cmd = [sil, '--scenario', 'identification', '--quiet', '--noise', 'on', '--seed', str(seed),
           '--log', log]
    for k, v in plant_changes.items():
        cmd += ['--plant-param', f'{k}={v!r}']
    res = run(cmd)
    if res.returncode != 0:
        print(f'{label}: sdre-sil failed ({res.returncode}): {res.stderr.strip()}')
        return False
    res = run([ident, log])
    if res.returncode != 0:
        print(f'{label}: sdre-identify failed ({res.returncode}): {res.stderr.strip()}')
        return False
    got = {}
    for line in res.stdout.split():
        k, v = line.split('=')
        got[k] = float(v)
    plant = dict(PAPER)
    plant.update(plant_changes)
    ok = True
    worst = []
    for p in RELATIVE:
        err = got[p] / plant[p] - 1.0
        worst.append(f'{p} {100 * err:+.2f}%')
        if abs(err) > 0.03:
            ok = False
            print(f'{label}: {p} = {got[p]:.6g}, plant {plant[p]:.6g}: {100 * err:+.2f} % '
                  f'(tolerance 3 %)')
    for p in ('vep', 'ven'):
        err = got[p] - plant[p]
        worst.append(f'{p} {err:+.4f}V')
        if abs(err) > 0.02:
            ok = False
            print(f'{label}: {p} = {got[p]:.5f} V, plant {plant[p]:.5f} V (tolerance 0.02 V)')
    friction, want = got['Fc'] + MU_N, plant['Fc'] + MU_N
    err = friction / want - 1.0
    worst.append(f'Fc+muN {100 * err:+.2f}%')
    if abs(err) > 0.10:
        ok = False
        print(f'{label}: Fc + mu N = {friction:.5g} N, plant {want:.5g} N (tolerance 10 %)')
    print(f'{label}: {"ok" if ok else "FAILED"}: ' + ', '.join(worst))
    return ok


def bad_logs(sil, ident, work):
    good = os.path.join(work, 'good.csv')
    res = run([sil, '--scenario', 'identification', '--quiet', '--duration', '40', '--log', good])
    if res.returncode != 0:
        print(f'sdre-sil failed: {res.stderr.strip()}')
        return False
    with open(good) as f:
        lines = f.read().splitlines()
    header = lines[0].split(',')

    def write(name, rows):
        path = os.path.join(work, name)
        with open(path, 'w') as f:
            f.write('\n'.join(rows) + '\n')
        return path

    def drop(col):
        i = header.index(col)
        return [','.join(c for j, c in enumerate(r.split(',')) if j != i) for r in lines]

    def set_field(row, col, text):
        out = list(lines)
        fields = out[row].split(',')
        fields[header.index(col)] = text
        out[row] = ','.join(fields)
        return out

    hold = os.path.join(work, 'hold.csv')
    res = run([sil, '--quiet', '--amplitude', '0', '--duration', '10', '--log', hold])
    if res.returncode != 0:
        print(f'sdre-sil failed: {res.stderr.strip()}')
        return False
    cases = [
        ('missing spool column', write('no_spool.csv', drop('ve_meas_V')),
         "missing column 've_meas_V'"),
        ('missing command column', write('no_command.csv', drop('u_V')), "missing column 'u_V'"),
        ('time going back', write('time_back.csv', set_field(5000, 'time_s', '1.0')),
         'non-monotonic time'),
        ('repeated time', write('time_same.csv',
                                set_field(6001, 'time_s', lines[6000].split(',')[0])),
         'non-monotonic time'),
        ('NaN pressure', write('nan.csv', set_field(7000, 'pa_meas_Pa', 'nan')),
         "column 'pa_meas_Pa' is NaN"),
        ('not a number', write('text.csv', set_field(7000, 'y_meas_m', 'x')),
         "column 'y_meas_m' missing or not a number"),
        ('too few rows', write('short.csv', lines[:3000]), 'too little excitation'),
        ('a gap in the sampling', write('gap.csv', lines[:8000] + lines[8002:]),
         'not uniformly sampled'),
        ('held position, no excitation', hold, 'too little excitation for the force balance'),
        ('no such file', os.path.join(work, 'absent.csv'), 'cannot open'),
    ]
    ok = True
    for label, path, expect in cases:
        res = run([ident, path])
        good_case = res.returncode == 2 and expect in res.stderr and res.stdout == ''
        ok = ok and good_case
        print(f'{label}: exit {res.returncode}, {res.stderr.strip()!r}: '
              f'{"ok" if good_case else "FAILED (expected exit 2 naming: " + expect + ")"}')
    # the good log itself identifies
    res = run([ident, good])
    print(f'the unmodified 40 s log: exit {res.returncode}')
    return ok and res.returncode == 0


def main():
    if len(sys.argv) != 5:
        sys.stderr.write(__doc__)
        return 2
    name, sil, ident, work = sys.argv[1:]
    os.makedirs(work, exist_ok=True)
    if name == 'bad_logs':
        return 0 if bad_logs(sil, ident, work) else 1
    ok = True
    for i, (label, changes) in enumerate(sets(name)):
        ok = identify_plant(sil, ident, work, label, changes, seed=11 + i) and ok
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
