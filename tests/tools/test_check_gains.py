#!/usr/bin/env python3
"""sdre-check-gains must fail where it exists to fail: a gain one part in 1e9 off, a flipped
status, a NaN, a missing row, a target that differs from the host, a bad bound.

Usage: test_check_gains.py SDRE_CHECK_GAINS SDRE_GAIN REFERENCE.csv WORKDIR"""
import os
import subprocess
import sys

CHECK, GAIN, REF, WORK = sys.argv[1:5]
S = (2.2, 0.2, 6e6, 5000.0, 10.0)
failures = []


def run(args, want):
    res = subprocess.run([CHECK] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True)
    if res.returncode != want:
        failures.append(f'{args}: exit {res.returncode}, expected {want}\n{res.stdout}')
    return res.stdout


def write(name, lines):
    path = os.path.join(WORK, name)
    with open(path, 'w') as f:
        f.write(''.join(l + '\n' for l in lines))
    return path


os.makedirs(WORK, exist_ok=True)
good = subprocess.run([GAIN, '--input', REF], stdout=subprocess.PIPE, text=True,
                      check=True).stdout.splitlines()
ok_rows = [i for i, l in enumerate(good) if l.startswith('ok,')]
first = ok_rows[0]
good_path = write('good.csv', good)
run(['reference', REF, good_path, '1e-11'], 0)
run(['outputs', good_path, good_path, '0'], 0)

# One entry off by a relative 1e-9: e = 1e-9 |K_i| s_i / sum_j |K_j| s_j, well above 1e-11
# for the position entry (K_y s_y dominates the sum).
fields = good[first].split(',')
k = [float(v) for v in fields[1:6]]
k[1] *= 1.0 + 1e-9
e = abs(k[1]) * 1e-9 / (1.0 + 1e-9) * S[1] / sum(abs(float(v)) * s for v, s in zip(fields[1:6], S))
assert e > 1e-11, e
bad = list(good)
bad[first] = 'ok,' + ','.join(repr(v) for v in k)
out = run(['reference', REF, write('perturbed.csv', bad), '1e-11'], 1)
if f'(row {first})' not in out:
    failures.append(f'the worst row is not named: {out}')
run(['reference', REF, write('perturbed.csv', bad), '1e-8'], 0)   # inside a looser bound
run(['outputs', good_path, write('perturbed.csv', bad), '1e-11'], 1)

bad = list(good)
bad[first] = 'not_stabilizable'
run(['reference', REF, write('status.csv', bad), '1'], 1)
run(['outputs', good_path, write('status.csv', bad), '1'], 1)

bad = list(good)
bad[first] = 'ok,nan,' + ','.join(fields[2:6])
run(['reference', REF, write('nan.csv', bad)], 1)                 # NaN fails even unbounded
run(['outputs', good_path, write('nan.csv', bad), '1e300'], 1)

# no_convergence is allowed with --edge-resolution only on an ok row near a dead-band edge.
ref_rows = [l.split(',') for l in open(REF) if not l.startswith('#')][1:]
params = dict(item.split('=') for item in
              next(l for l in open(REF) if l.startswith('# Parameters:')).split(':')[1].split())
vep, ven = float(params['vep']), float(params['ven'])


def edge_distance(row):
    ve = float(row[4])
    return abs(ve / vep - 1) if ve > 0 else abs(ve / ven - 1) if ve < 0 else float('inf')


near = next(i for i, r in enumerate(ref_rows) if r[7] == 'ok' and edge_distance(r) < 1e-9)
far = next(i for i, r in enumerate(ref_rows) if r[7] == 'ok' and edge_distance(r) > 1e-3)
bad = list(good)
bad[near] = 'no_convergence'
run(['reference', REF, write('edge.csv', bad), '1e-11'], 1)
run(['reference', REF, write('edge.csv', bad), '1e-11', '--edge-resolution', '1e-9'], 0)
bad[far] = 'no_convergence'
run(['reference', REF, write('edge.csv', bad), '1e-11', '--edge-resolution', '1e-9'], 1)
bad = list(good)
bad[near] = 'not_stabilizable'   # a wrong status stays wrong near the edge
run(['reference', REF, write('edge.csv', bad), '1e-11', '--edge-resolution', '1e-9'], 1)

run(['reference', REF, write('short.csv', good[:-1])], 1)
run(['outputs', good_path, write('short.csv', good[:-1]), '1'], 1)
run(['reference', REF, write('garbage.csv', good[:3] + ['ok,1,2'] + good[4:])], 2)
run(['reference', REF, good_path, '-1'], 2)
run(['reference', REF], 2)
run(['reference', os.path.join(WORK, 'missing.csv'), good_path], 2)

if failures:
    print('\n'.join(failures))
    sys.exit(1)
print('sdre-check-gains: every crafted failure detected')
