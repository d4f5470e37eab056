#!/usr/bin/env python3
"""The demo comparison must be able to fail: sdre-check-gains demo on altered copies of a demo
output.

  check_demo_detects.py CHECKER DEMO.txt WORKDIR MAX_E MAX_POSITION_M MAX_COMMAND_V
      the unaltered copy must pass (exit 0); each altered copy must fail with exit status 1
      and name the trace it broke: a position of one "tick" line (the paper law) or of one
      "track" line (the tracking mode) moved by 1000 times MAX_POSITION_M, one command moved
      by 1000 times MAX_COMMAND_V, the outcome of one "track" line changed, every "track" line
      removed.
"""
import os
import struct
import subprocess
import sys


def bits_of(value):
    return '0x%016x' % struct.unpack('<Q', struct.pack('<d', value))[0]


def value_of(text):
    return struct.unpack('<d', struct.pack('<Q', int(text, 16)))[0]


def alter_field(lines, prefix, field, change):
    """The middle line starting with prefix + ',' with fields[field] replaced by change(it)."""
    hits = [i for i, line in enumerate(lines) if line.startswith(prefix + ',')]
    if not hits:
        sys.exit(f'no "{prefix}" lines to alter')
    i = hits[len(hits) // 2]
    fields = lines[i].split(',')
    fields[field] = change(fields[field])
    out = list(lines)
    out[i] = ','.join(fields)
    return out


def main(argv):
    if len(argv) != 7:
        sys.stderr.write(__doc__)
        return 2
    checker, demo, work, max_e, max_y, max_u = argv[1:]
    dy = 1000.0 * float(max_y)
    du = 1000.0 * float(max_u)
    with open(demo) as f:
        lines = f.read().splitlines()
    cases = {
        'unaltered': (lines, 0, None),
        'paper_position': (alter_field(lines, 'tick', 4,
                                       lambda t: bits_of(value_of(t) + dy)), 1, 'closed loop'),
        'tracking_position': (alter_field(lines, 'track', 4,
                                          lambda t: bits_of(value_of(t) + dy)), 1,
                              'tracking loop'),
        'tracking_command': (alter_field(lines, 'track', 5,
                                         lambda t: bits_of(value_of(t) + du)), 1,
                             'tracking loop'),
        'tracking_outcome': (alter_field(lines, 'track', 2,
                                         lambda t: '1' if t == '0' else '0'), 1,
                             'tracking loop'),
        'tracking_missing': ([line for line in lines if not line.startswith('track,')], 1,
                             'tracking loop'),
    }
    os.makedirs(work, exist_ok=True)
    failures = 0
    for name, (text, expected, trace) in cases.items():
        path = os.path.join(work, f'demo.{name}.txt')
        with open(path, 'w') as f:
            f.write('\n'.join(text) + '\n')
        res = subprocess.run([checker, 'demo', demo, path, max_e, max_y, max_u],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        named = trace is None or f'FAIL: {trace}' in res.stdout
        ok = res.returncode == expected and named
        failures += 0 if ok else 1
        print(f'{"ok" if ok else "FAIL"}: {name}: exit status {res.returncode} (expected '
              f'{expected}){"" if named else f", no FAIL line for the {trace}"}')
        if not ok:
            print(res.stdout)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
