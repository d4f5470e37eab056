#!/usr/bin/env python3
"""Run a target program (under its emulator) and keep what it printed.

  run_program.py [--expect-pass] OUTPUT TIMEOUT_S CMD...
      runs CMD (e.g. qemu-system-arm ... -kernel image.elf), echoes and stores its stdout in
      OUTPUT, fails on a non-zero exit, a timeout, or, with --expect-pass, a missing
      "RESULT PASS" line. The stored output is compared with the host's by sdre-check-gains.
"""
import subprocess
import sys


def main(argv):
    expect_pass = False
    if argv and argv[0] == '--expect-pass':
        expect_pass = True
        argv = argv[1:]
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    output, timeout, cmd = argv[0], float(argv[1]), argv[2:]
    print('running:', ' '.join(cmd), flush=True)
    try:
        res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout)
    except subprocess.TimeoutExpired as exc:
        sys.stdout.write((exc.stdout or b'').decode(errors='replace'))
        print(f'FAIL: timed out after {timeout} s')
        return 1
    text = res.stdout.decode(errors='replace')
    with open(output, 'w') as f:
        f.write(text)
    lines = text.splitlines()
    # The full gain table is long: show its summary and everything else.
    for line in lines:
        if not line.startswith('gain,'):
            print(line)
    print(f'(exit status {res.returncode}, {len(lines)} lines stored in {output})')
    if res.returncode != 0:
        print('FAIL: non-zero exit status')
        return 1
    if expect_pass and 'RESULT PASS' not in lines:
        print('FAIL: no "RESULT PASS" line')
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
