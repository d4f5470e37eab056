#!/usr/bin/env python3
"""Command-line tests of sdre-gain.

Usage: test_gain_cli.py SDRE_GAIN SDRE_CHECK_GAINS REFERENCE_DIR CASE

Expectations come from the reference data (60-digit gains) and from the model's definition
(dead band, supply pressure), never from an earlier run of the tool.
"""
import math
import os
import subprocess
import sys
import tempfile

def run(args, expect_rc):
    p = subprocess.run([BIN] + args, capture_output=True, text=True)
    if p.returncode != expect_rc:
        fail(f'{args}: exit {p.returncode}, expected {expect_rc}\nstdout: {p.stdout[:500]}'
             f'\nstderr: {p.stderr[:500]}')
    if expect_rc == 2 and not p.stderr.strip():
        fail(f'{args}: usage error without a message on stderr')
    return p.stdout


def fail(msg):
    print('FAIL:', msg)
    sys.exit(1)


def reference_rows():
    lines = [l.rstrip('\n') for l in open(os.path.join(REF, 'hydraulic_gains.csv'))
             if not l.startswith('#')]
    return lines[0], [l.split(',') for l in lines[1:] if l.strip()]


def write_temp(text):
    f = tempfile.NamedTemporaryFile('w', suffix='.csv', delete=False)
    f.write(text)
    f.close()
    return f.name


def check_ok_row(out_fields, ref_fields, bound=1e-11):
    """The output row against its reference row, through the project's checker (metric e)."""
    if out_fields[0] != 'ok':
        fail(f'expected ok for {ref_fields[:7]}, got {out_fields}')
    header, _ = reference_rows()
    ref = write_temp(header + '\n' + ','.join(ref_fields) + '\n')
    out = write_temp(','.join(out_fields) + '\n')
    try:
        p = subprocess.run([CHECK, 'reference', ref, out, repr(bound)], capture_output=True,
                           text=True)
    finally:
        os.unlink(ref)
        os.unlink(out)
    if p.returncode != 0:
        fail(f'{ref_fields[:7]}: outside e <= {bound}\n{p.stdout}{p.stderr}')


def case_garbage_lines():
    header, rows = reference_rows()
    ok_rows = [r for r in rows if r[7] == 'ok'][:3]
    good = [','.join(r[:7]) for r in ok_rows]
    lines = [
        '# comment before the header',
        header,
        good[0],                                   # ok
        'abc,0,0,0,1,1e6,1',                       # non-numeric
        '0.1,0,0,0,1,1e6',                         # missing field
        '0.1,0,0,0,1.0x,1e6,1',                    # trailing garbage in a number
        '0.1,0,,0,1,1e6,1',                        # empty field
        '',                                        # blank line: skipped, no output
        '# comment between rows',
        '0.1 0 0 0 1 1e6 1',                       # wrong separator
        good[1] + ',extra,columns,are,ignored',    # ok
        'nan,0,0,0,1,1e6,1',                       # parses, the core rejects it
        '0.1,0,0,0,inf,1e6,1',                     # parses, the core rejects it
        '0.1,0,0,0,1,1e6,-1',                      # r <= 0: the core rejects it
        '0.1,0,0,0,1,1e6,0',                       # r = 0
        good[2] + '\r',                            # CRLF line ending: ok
        '0.1,0,0,0,1,1e6,1' + ',9' * 100,          # more fields than kept: still ok
        'x' * 40000,                               # overlong line
        good[0],                                   # processing goes on: ok
    ]
    expected = ['ok', 'invalid_input', 'invalid_input', 'invalid_input', 'invalid_input',
                'invalid_input', 'ok', 'invalid_input', 'invalid_input', 'invalid_input',
                'invalid_input', 'ok', 'ok', 'invalid_input', 'ok']
    path = write_temp('\n'.join(lines))  # no newline after the last line
    try:
        out = run(['--input', path], 0).splitlines()
    finally:
        os.unlink(path)
    if len(out) != len(expected):
        fail(f'{len(out)} output lines, expected {len(expected)}:\n' + '\n'.join(out))
    for i, (o, e) in enumerate(zip(out, expected)):
        f = o.split(',')
        if len(f) != 6:
            fail(f'line {i}: {len(f)} fields in {o!r}')
        if f[0] != e:
            fail(f'line {i}: status {f[0]}, expected {e}')
        if e != 'ok' and o != e + ',,,,,':
            fail(f'line {i}: {o!r}, expected {e},,,,,')
    check_ok_row(out[0].split(','), ok_rows[0])
    check_ok_row(out[6].split(','), ok_rows[1])
    check_ok_row(out[11].split(','), ok_rows[2])
    check_ok_row(out[14].split(','), ok_rows[0])


def case_help():
    out = run(['--help'], 0)
    for word in ('--input', '--generic', '--method', '--repeat', '--warm-start', '--model-param',
                 'zeta'):
        if word not in out:
            fail(f'--help does not mention {word}')


def case_usage_errors():
    ref = os.path.join(REF, 'hydraulic_gains.csv')
    run([], 2)
    run(['--frobnicate'], 2)
    run(['--input'], 2)
    run(['--input', ref, '--generic', os.path.join(REF, 'generic_gains.txt')], 2)
    run(['--input', ref, '--method', 'schur'], 2)
    run(['--input', ref, '--repeat', '0'], 2)
    run(['--input', ref, '--repeat', '-3'], 2)
    run(['--input', ref, '--repeat', '2x'], 2)
    run(['--input', ref, 'stray-argument'], 2)
    run(['--generic', os.path.join(REF, 'generic_gains.txt'), '--method', 'structured'], 2)


def case_unreadable_file():
    run(['--input', os.path.join(REF, 'no_such_file.csv')], 2)
    run(['--generic', os.path.join(REF, 'no_such_file.txt')], 2)
    d = tempfile.mkdtemp()
    try:
        run(['--input', d], 2)  # a directory cannot be read as a file
    finally:
        os.rmdir(d)


def case_model_param():
    ref = os.path.join(REF, 'hydraulic_gains.csv')
    run(['--input', ref, '--model-param', 'no_such_param=1'], 2)
    run(['--input', ref, '--model-param', 'zeta'], 2)
    run(['--input', ref, '--model-param', '=0.7'], 2)
    run(['--input', ref, '--model-param', 'zeta=abc'], 2)
    run(['--input', ref, '--model-param', 'zeta=0.7x'], 2)
    run(['--input', ref, '--model-param', 'm=-441'], 2)       # not physical
    run(['--input', ref, '--model-param', 'Ps=nan'], 2)       # not finite
    header, rows = reference_rows()
    # The reference's own parameters, given explicitly: same gains as the reference.
    params = []
    param_line = next(l for l in open(ref) if l.startswith('# Parameters:'))
    for item in param_line.split('Parameters:')[1].split():
        params += ['--model-param', item]
    out = run(['--input', ref] + params, 0).splitlines()
    if len(out) != len(rows):
        fail(f'{len(out)} rows, expected {len(rows)}')
    for o, r in zip(out, rows):
        if r[7] == 'ok':
            check_ok_row(o.split(','), r)
        elif o != 'not_stabilizable,,,,,':
            fail(f'{r[:7]}: {o}, expected not_stabilizable')
    # Moving the upper dead-band edge above ve puts a row into the dead band (Psi = 0):
    # that row must become not_stabilizable, the others with ve outside stay ok.
    lines = [header, '0.1,0.0,0.0,0.0,0.431,10000.0,1.0', '0.1,0.0,0.0,0.0,0.6,10000.0,1.0']
    path = write_temp('\n'.join(lines) + '\n')
    try:
        base = [l.split(',')[0] for l in run(['--input', path], 0).splitlines()]
        moved = [l.split(',')[0] for l in
                 run(['--input', path, '--model-param', 'vep=0.5'], 0).splitlines()]
        # A lower supply pressure than |PL| = 0 ... 2e6: |PL| >= Ps is not stabilizable.
        lines2 = [header, '0.1,0.0,2000000.0,0.0,2.0,10000.0,1.0']
        path2 = write_temp('\n'.join(lines2) + '\n')
        try:
            low_ps = run(['--input', path2, '--model-param', 'Ps=1.5e6'], 0).strip()
            normal = run(['--input', path2], 0).split(',')[0]
        finally:
            os.unlink(path2)
    finally:
        os.unlink(path)
    if base != ['ok', 'ok'] or moved != ['not_stabilizable', 'ok']:
        fail(f'vep=0.5: {base} -> {moved}, expected [ok, ok] -> [not_stabilizable, ok]')
    if normal != 'ok' or low_ps != 'not_stabilizable,,,,,':
        fail(f'Ps=1.5e6 with PL = 2e6: {normal} -> {low_ps}')


def case_repeat():
    ref = os.path.join(REF, 'hydraulic_gains.csv')
    # Every repetition is a cold start, so the printed gains cannot depend on N.
    once = run(['--input', ref], 0)
    thrice = run(['--input', ref, '--repeat', '3'], 0)
    if once != thrice:
        fail('--repeat 3 prints different gains than a single computation')


def case_warm_start():
    """--warm-start carries the workspace from row to row: statuses and the golden bound as cold
    starts, some last bits different (else nothing was carried), and usage errors."""
    ref = os.path.join(REF, 'hydraulic_gains.csv')
    run(['--input', ref, '--warm-start', '--repeat', '2'], 2)
    run(['--generic', os.path.join(REF, 'generic_gains.txt'), '--warm-start'], 2)
    cold = run(['--input', ref], 0)
    warm = run(['--input', ref, '--warm-start'], 0)
    if warm == cold:
        fail('--warm-start printed exactly the cold-start gains: no warm start happened')
    out = write_temp(warm)
    try:
        p = subprocess.run([CHECK, 'reference', ref, out, '1e-11'], capture_output=True, text=True)
    finally:
        os.unlink(out)
    if p.returncode != 0:
        fail(f'--warm-start outside the golden bound or a status differs:\n{p.stdout}{p.stderr}')


def case_generic_file():
    ref = os.path.join(REF, 'generic_gains.txt')
    out = run(['--generic', ref], 0).splitlines()
    cases = [l for l in open(ref) if l.strip() and not l.lstrip().startswith('#')]
    if len(out) != len(cases):
        fail(f'{len(out)} output lines for {len(cases)} cases')
    worst = 0.0
    for i, (o, c) in enumerate(zip(out, cases)):
        want = c.split('|')[1].split()
        got = o.split()
        if got[0] != want[0]:
            fail(f'case {i}: status {got[0]}, expected {want[0]}')
        if want[0] != 'ok':
            if len(got) != 1:
                fail(f'case {i}: gain printed with status {got[0]}')
            continue
        k = [float(v) for v in got[1:]]
        ks = [float(v) for v in want[1:]]
        if len(k) != len(ks):
            fail(f'case {i}: {len(k)} entries, expected {len(ks)}')
        rel = math.sqrt(sum((a - b) ** 2 for a, b in zip(k, ks)) / sum(b * b for b in ks))
        worst = max(worst, rel if math.isfinite(rel) else math.inf)
    print(f'generic file: {len(cases)} cases, normwise relative error max {worst:.2e}')
    if not worst <= 1e-6:
        fail(f'normwise relative error {worst:.2e} > 1e-6')
    # A malformed case prints invalid_input and the next one is still computed; the last case
    # is a double integrator (controllable), text after '|' is ignored.
    good = cases[0].split('|')[0]
    path = write_temp('\n'.join(['# comment', '3 1 2 3', good + ' 99', '9 ' + good[2:], good,
                                 '2 0 1 0 0 0 1 1 0 0 1 1 | ignored text']) + '\n')
    try:
        out = run(['--generic', path], 0).splitlines()
    finally:
        os.unlink(path)
    statuses = [o.split()[0] for o in out]
    first = cases[0].split('|')[1].split()[0]
    if statuses != ['invalid_input', 'invalid_input', 'invalid_input', first, 'ok']:
        fail(f'malformed generic cases: {statuses}')


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith('case_')}

if __name__ == '__main__':
    if len(sys.argv) != 5 or sys.argv[4] not in CASES:
        print(f'usage: {sys.argv[0]} SDRE_GAIN SDRE_CHECK_GAINS REFERENCE_DIR '
              f'({"|".join(CASES)})')
        sys.exit(2)
    BIN, CHECK, REF = sys.argv[1], sys.argv[2], sys.argv[3]
    CASES[sys.argv[4]]()
    print('PASS')
