#!/usr/bin/env python3
"""Regenerate a few rows of the committed reference data and compare them with the file.

Usage: check_regenerate.py GENERATOR DATA_FILE OUT_FILE {hydraulic|generic|stiff}

GENERATOR is tools/reference/gen_reference.py; DATA_FILE the committed hydraulic_gains.csv,
generic_gains.txt or generic_stiff_gains.txt; OUT_FILE where the regenerated rows go. Checks:
  - the header's seed and row counts are the generator's defaults and match the rows in the file,
    and (hydraulic) the parameters line is the generator's;
  - the chosen rows (edge and random ones spread over the file, a not_stabilizable one among
    them), recomputed at 60 digits, are identical to the file: the same inputs (the same random
    draws), the same status and every K the same double. Both sides are the double nearest to
    the same 60-digit value, so no tolerance is allowed.
Exit 0 when everything matches, 1 otherwise (each difference is printed).
"""
import os
import re
import subprocess
import sys
import time

sys.dont_write_bytecode = True  # importing the generator must not write into the source tree


def fail(messages):
    for m in messages:
        print('FAIL:', m)
    sys.exit(1)


def spread(first, last, count):
    """count positions from first to last inclusive, evenly spread."""
    if last < first:
        return []
    if count <= 1 or last == first:
        return [first]
    return sorted({first + round(i * (last - first) / (count - 1)) for i in range(count)})


def header_value(comments, label, pattern):
    for line in comments:
        if line.startswith('# ' + label + ':'):
            m = re.match(pattern, line[len(label) + 3:].strip())
            if m:
                return m.groups()
    return None


def read(path):
    comments, data = [], []
    with open(path) as f:
        for line in f:
            line = line.rstrip('\n')
            if line.startswith('#'):
                comments.append(line)
            elif line.strip():
                data.append(line)
    return comments, data


def same_numbers(a, b):
    """Field lists equal as doubles (inputs and K); text fields equal as text."""
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        try:
            fx, fy = float(x), float(y)
        except ValueError:
            if x != y:
                return False
            continue
        if fx != fy and not (fx != fx and fy != fy):
            return False
        if (fx == 0.0 and fy == 0.0) and str(x).startswith('-') != str(y).startswith('-'):
            return False
    return True


def compare_rows(kind, numbers, committed, regenerated, split):
    errors = []
    if len(regenerated) != len(numbers):
        return [f'{kind}: {len(regenerated)} regenerated rows for {len(numbers)} asked']
    for i, got in zip(numbers, regenerated):
        want = committed[i - 1]
        if not same_numbers(split(want), split(got)):
            errors.append(f'{kind} row {i} differs:\n  file:        {want}\n  regenerated: {got}')
    return errors


def main(argv):
    if len(argv) != 4 or argv[3] not in ('hydraulic', 'generic', 'stiff'):
        print(__doc__)
        return 2
    generator, data_path, out_path, kind = argv
    sys.path.insert(0, os.path.dirname(os.path.abspath(generator)))
    import gen_reference as gen

    comments, data = read(data_path)
    errors = []
    if kind == 'hydraulic':
        header, rows = data[0], data[1:]
        if header != 'ydot,y,PL,vedot,ve,q,r,status,K1,K2,K3,K4,K5':
            errors.append(f'header line {header!r}')
        seed = header_value(comments, 'Seed', r'(-?\d+)\b')
        counts = header_value(comments, 'Rows', r'(\d+) = (\d+) edge \+ (\d+) random')
        edge_count = len(gen.EDGE_ROWS)
        defaults = (edge_count + gen.DEFAULT_RANDOM_ROWS, edge_count, gen.DEFAULT_RANDOM_ROWS)
        if seed is None or int(seed[0]) != gen.DEFAULT_SEED:
            errors.append(f'header seed {seed}, generator default {gen.DEFAULT_SEED}')
        if counts is None or tuple(int(c) for c in counts) != defaults:
            errors.append(f'header rows (total, edge, random) {counts}, generator defaults '
                          f'{defaults}')
        if len(rows) != defaults[0]:
            errors.append(f'{len(rows)} rows in the file, the generator\'s defaults make '
                          f'{defaults[0]}')
        if gen.parameters_line() not in comments:
            errors.append(f'parameters line is not the generator\'s:\n  {gen.parameters_line()}')
        if errors:
            fail(errors)
        picks = spread(1, edge_count, 9) + spread(edge_count + 1, len(rows), 5)
        stab = [i for i in picks if rows[i - 1].split(',')[7] == 'not_stabilizable']
        if not stab:  # one row decided by the model's rule is always among them
            picks.append(next(i for i in range(1, len(rows) + 1)
                              if rows[i - 1].split(',')[7] == 'not_stabilizable'))
        picks = sorted(set(picks))
        option = ['--rows', ','.join(str(i) for i in picks),
                  '--hydraulic-out', out_path]
    else:
        # generic: seed + 1; stiff: seed + 2, and line 14 (the worst conditioned) among the picks
        offset, default_count, extra, select, out_option = (
            (1, gen.DEFAULT_GENERIC_CASES, 10, '--cases', '--generic-out') if kind == 'generic'
            else (2, gen.DEFAULT_STIFF_CASES, 14, '--stiff', '--stiff-out'))
        cases = data
        seed = header_value(comments, 'Seed', r'(-?\d+)\b')
        count = header_value(comments, 'Cases', r'(\d+)\b')
        if seed is None or int(seed[0]) != gen.DEFAULT_SEED + offset:
            errors.append(f'header seed {seed}, generator default {gen.DEFAULT_SEED} + {offset}')
        if count is None or int(count[0]) != default_count:
            errors.append(f'header cases {count}, generator default {default_count}')
        if len(cases) != default_count:
            errors.append(f'{len(cases)} cases in the file, generator default {default_count}')
        if errors:
            fail(errors)
        picks = sorted(set(spread(1, len(cases), 5)) | {min(extra, len(cases))})
        option = [select, ','.join(str(i) for i in picks), out_option, out_path]

    start = time.monotonic()
    res = subprocess.run([sys.executable, '-B', generator, '--quiet'] + option,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    elapsed = time.monotonic() - start
    if res.returncode != 0:
        fail([f'generator exit {res.returncode}: {res.stdout.strip()}'])
    _, regenerated = read(out_path)
    if kind == 'hydraulic':
        if regenerated[0] != data[0]:
            errors.append(f'regenerated header line {regenerated[0]!r}')
        errors += compare_rows(kind, picks, rows, regenerated[1:], lambda l: l.split(','))
    else:
        errors += compare_rows(kind, picks, cases, regenerated,
                               lambda l: l.replace('|', ' | ').split())
    if errors:
        fail(errors)
    print(f'{kind}: rows {",".join(str(i) for i in picks)} regenerated at {gen.DPS} digits in '
          f'{elapsed:.1f} s: identical to {os.path.basename(data_path)} (status and every double)')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
