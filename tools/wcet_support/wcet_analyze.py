#!/usr/bin/env python3
"""Worst-case cycles of the controller tick on the PowerPC 750 from an instruction trace.

Input: the static PowerPC executable wcet_tick (tools/wcet_support/wcet_tick.c), the log of
`qemu-ppc -cpu 750 -singlestep -d nochain,exec` of its replay run (one line per executed
instruction: with -singlestep every translation block is one instruction, with nochain every
execution is logged), and the replay's stdout ("record,..." lines, one per measured region).

Counted: the instructions executed after the entry of wcet_region_begin and before the entry of
wcet_region_end. Each is weighted with the latency table (ppc750_latency.txt) without overlap;
cache misses: every 32-byte instruction line the region fetches (exact, from the trace) and every
data line it could touch (an upper bound from the sizes of the data involved) pays --miss-penalty
cycles once.

Cap bounds (rows marked "bound"): the tick at the structured route's per-tick sweep budget
(SDRE_STRUCTURED_TICK_SWEEPS, the law's cap) is composed from the costliest measured solved tick
of the mode plus the sweeps it did not run up to the budget, each at the measured cost of one
sweep with every root pending (probes of sdre_poly_roots from a cold start with 0..3 sweeps),
plus one cold start.
Data lines of a structured-route tick count the controller without the generic route's
workspace (sdre_generic_ws), which that route never addresses; generic-route ticks count all of it.
"""
import argparse
import collections
import re
import subprocess
import sys

FRAME_S = 1e-3
CLOCK_HZ = 1e9
LINE_BYTES = 32


def load_latency(path):
    exact, prefixes = {}, []
    with open(path) as f:
        for raw in f:
            line = raw.split('#', 1)[0].split()
            if not line:
                continue
            cls, cycles, names = line[0], int(line[1]), line[2:]
            for n in names:
                if n.startswith('prefix:'):
                    prefixes.append((n[len('prefix:'):], cls, cycles))
                else:
                    exact[n] = (cls, cycles)
    return exact, prefixes


def classify(mnemonic, operands, table):
    exact, prefixes = table
    m = mnemonic.rstrip('+-').rstrip('.')
    if m in exact:
        cls, cycles = exact[m]
    else:
        for p, cls, cycles in prefixes:
            if m.startswith(p):
                break
        else:
            return None
    if cls == 'multiple':  # lmw/stmw rD,d(rA): registers rD..r31
        reg = re.match(r'r(\d+)', operands)
        cycles += 32 - int(reg.group(1)) if reg else 32
    return cls, cycles


def disassemble(objdump, elf):
    """address -> (mnemonic, operands, function)"""
    out = subprocess.run([objdump, '-d', '--no-show-raw-insn', elf], check=True,
                         capture_output=True, text=True).stdout
    insns, func = {}, '?'
    starts = set()
    fn_re = re.compile(r'^([0-9a-f]+) <([^>]+)>:')
    in_re = re.compile(r'^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$')
    for line in out.splitlines():
        m = fn_re.match(line)
        if m:
            func = m.group(2)
            starts.add(int(m.group(1), 16))
            continue
        m = in_re.match(line)
        if m:
            addr = int(m.group(1), 16)
            insns[addr] = (m.group(2), m.group(3), func, addr in starts)
    return insns


def symbol_address(nm, elf, name):
    out = subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[2] == name:
            return int(parts[0], 16)
    sys.exit(f'wcet_analyze: no symbol {name} in {elf}')


class Region:
    def __init__(self):
        self.instructions = 0
        self.cycles = 0
        self.by_class = collections.Counter()
        self.by_func = collections.defaultdict(lambda: [0, 0])
        self.lines = set()
        self.calls = collections.Counter()  # (callee, caller) -> calls
        self.last_func = None
        self.frames = []      # stack frames opened inside the region (bytes)
        self.stack_max = 0    # deepest stack inside the region (bytes below its entry)


STWU_R1 = re.compile(r'^r1,-(\d+)\(r1\)$')


def track_stack(reg, mnemonic, operands):
    """Depth of the stack from the frames the region opens (stwu r1,-N(r1)) and closes (any
    other write of r1: addi r1,r1,N, lwz r1,0(r1), mr r1,rX)."""
    if mnemonic in ('stwu', 'stwux') and operands.startswith('r1,'):
        m = STWU_R1.match(operands)
        size = int(m.group(1)) if m else 65536  # stwux: size in a register, unknown: refuse
        if not m:
            sys.exit(f'wcet_analyze: frame of unknown size ({mnemonic} {operands})')
        reg.frames.append(size)
        reg.stack_max = max(reg.stack_max, sum(reg.frames))
    elif reg.frames and re.match(r'^r1,', operands) and not mnemonic.startswith('st') and \
            not mnemonic.startswith('cmp'):
        reg.frames.pop()


def trace_regions(trace, insns, table, begin, end):
    regions, current, unknown = [], None, collections.Counter()
    with open(trace, errors='replace') as f:
        for line in f:
            if not line.startswith('Trace'):
                continue
            lb = line.find('[')
            pc = int(line[lb + 10:lb + 18], 16)  # [cs_base/pc/...]
            if pc == begin:
                current = Region()
                continue
            if pc == end:
                if current is not None:
                    regions.append(current)
                current = None
                continue
            if current is None:
                continue
            ins = insns.get(pc)
            if ins is None:
                sys.exit(f'wcet_analyze: executed address {pc:#x} is not in the disassembly')
            mnemonic, operands, func, is_start = ins
            if is_start:
                current.calls[(func, current.last_func)] += 1
            current.last_func = func
            c = classify(mnemonic, operands, table)
            if c is None:
                unknown[mnemonic] += 1
                continue
            cls, cycles = c
            current.instructions += 1
            current.cycles += cycles
            current.by_class[cls] += cycles
            fstat = current.by_func[func]
            fstat[0] += 1
            fstat[1] += cycles
            current.lines.add(pc // LINE_BYTES)
            track_stack(current, mnemonic, operands)
    if unknown:
        sys.exit('wcet_analyze: mnemonics missing from the latency table: ' +
                 ', '.join(f'{k} ({v}x)' for k, v in unknown.most_common()))
    return regions


def member_data_bytes(size_tool, nm, archives, functions):
    """Bytes of constant and initialised data (.rodata*, .sdata*, .data*) of the archive members
    that define @p functions: all the data those functions can read besides stack and arguments."""
    wanted, total = set(), 0
    for archive in archives:
        out = subprocess.run([nm, '-A', '--defined-only', archive], check=True,
                             capture_output=True, text=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[1] in 'TtWw' and parts[2] in functions:
                wanted.add(parts[0].rsplit(':', 1)[0])  # "archive:member.o"
    for archive in archives:
        out = subprocess.run([size_tool, '-A', archive], check=True, capture_output=True,
                             text=True).stdout
        member = None
        for line in out.splitlines():
            m = re.match(r'^(\S+)\s+\(ex (\S+)\):', line)
            if m:
                member = f'{m.group(2)}:{m.group(1)}'
                continue
            parts = line.split()
            if member in wanted and len(parts) == 3 and \
                    re.match(r'^\.(rodata|sdata|data)', parts[0]):
                total += int(parts[1])
    return total


def parse_records(path):
    records, sizes = [], {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith('record,'):
                parts = line.split(',')
                fields = dict(p.split('=', 1) for p in parts[3:] if '=' in p)
                records.append({'index': int(parts[1]), 'label': parts[2], **fields})
            elif line.startswith('sizes,'):
                sizes = {k: int(v) for k, v in
                         (p.split('=', 1) for p in line.split(',')[1:])}
    return records, sizes


def tick_sweeps_from_header(path):
    with open(path) as f:
        m = re.search(r'#define\s+SDRE_STRUCTURED_TICK_SWEEPS\s+(\d+)u?', f.read())
    if not m:
        sys.exit(f'wcet_analyze: SDRE_STRUCTURED_TICK_SWEEPS not found in {path}')
    return int(m.group(1))


def row(name, instructions, cycles):
    us = cycles / CLOCK_HZ * 1e6
    pct = 100.0 * cycles / (CLOCK_HZ * FRAME_S)
    return name, instructions, cycles, us, pct


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n', 1)[0])
    ap.add_argument('--elf', required=True)
    ap.add_argument('--trace', required=True)
    ap.add_argument('--records', required=True)
    ap.add_argument('--latency', required=True)
    ap.add_argument('--gain-header', required=True, help='include/sdre/sdre_gain.h')
    ap.add_argument('--objdump', default='powerpc-linux-gnu-objdump')
    ap.add_argument('--nm', default='powerpc-linux-gnu-nm')
    ap.add_argument('--miss-penalty', type=int, default=20,
                    help='cycles per cache line missed (L1 miss, L2 hit)')
    ap.add_argument('--size', default='powerpc-linux-gnu-size')
    ap.add_argument('--archives', nargs='*', default=[],
                    help='libsdre_core.a, libm.a, libc.a: the data of the members whose '
                         'functions a region executes count into the data-line bound')
    ap.add_argument('--caller-frame-bytes', type=int, default=256,
                    help="the measuring caller's frame the region may touch (report etc.), bytes")
    ap.add_argument('--budget-pct', type=float, default=5.0)
    ap.add_argument('--detail', action='store_true', help='per-function table of the worst tick')
    ap.add_argument('--detail-rows', type=int, default=12, help='functions listed by --detail')
    args = ap.parse_args()

    table = load_latency(args.latency)
    insns = disassemble(args.objdump, args.elf)
    begin = symbol_address(args.nm, args.elf, 'wcet_region_begin')
    end = symbol_address(args.nm, args.elf, 'wcet_region_end')
    regions = trace_regions(args.trace, insns, table, begin, end)
    records, sizes = parse_records(args.records)
    if len(regions) != len(records):
        sys.exit(f'wcet_analyze: {len(regions)} regions in the trace, {len(records)} records')

    executed = set()
    for reg in regions:
        executed.update(reg.by_func)
    library_bytes = member_data_bytes(args.size, args.nm, args.archives, executed)
    data_bytes = sizes.get('controller', 0) + sizes.get('report', 0) + \
        sizes.get('io', 0) + library_bytes
    structured_bytes = data_bytes - sizes.get('controller', 0) + \
        sizes.get('structured_controller', sizes.get('controller', 0))
    generic_regions = {id(reg) for rec, reg in zip(records, regions) if 'generic' in rec['label']}

    def data_lines(reg):
        # the static data and constants, plus the stack the region used and its caller's frame
        static = data_bytes if id(reg) in generic_regions else structured_bytes
        return -(-(static + reg.stack_max + args.caller_frame_bytes) // LINE_BYTES)

    def total(reg):
        return reg.cycles + (len(reg.lines) + data_lines(reg)) * args.miss_penalty

    ticks = [(rec, reg) for rec, reg in zip(records, regions) if not rec['label'].startswith('probe')]
    probes = [(rec, reg) for rec, reg in zip(records, regions) if rec['label'].startswith('probe')]

    rows = []
    groups = collections.OrderedDict()
    for rec, reg in ticks:
        group = rec['label'].split(' t=')[0]
        groups.setdefault(group, []).append((rec, reg))
    for group, items in groups.items():
        costs = sorted(total(reg) for _, reg in items)
        median = costs[len(costs) // 2]
        rec_m, reg_m = min(items, key=lambda it: abs(total(it[1]) - median))
        rows.append(row(f'{group}: typical (median of {len(items)})', reg_m.instructions,
                        total(reg_m)))
        rec_w, reg_w = max(items, key=lambda it: total(it[1]))
        rows.append(row(f'{group}: costliest measured ({rec_w["label"].split(" t=")[1]}, '
                        f'{rec_w.get("gain", "?")}, {rec_w.get("sweeps", "?")} sweeps)',
                        reg_w.instructions, total(reg_w)))

    # Cap bound of the structured route, per mode: the law's per-tick sweep budget.
    cap = tick_sweeps_from_header(args.gain_header)
    if len(probes) >= 2:
        probe_cost = [(int(rec['sweeps']), reg) for rec, reg in probes]
        probe_cost.sort(key=lambda p: p[0])
        start_reg = probe_cost[0][1]
        sweep_cycles = max(b.cycles - a.cycles for (_, a), (_, b) in zip(probe_cost, probe_cost[1:]))
        sweep_instr = max(b.instructions - a.instructions
                          for (_, a), (_, b) in zip(probe_cost, probe_cost[1:]))
        rows.append(row('probe: one Aberth sweep, all roots pending', sweep_instr, sweep_cycles))
        for group, items in groups.items():
            if 'generic' in group:
                continue
            structured = [(rec, reg) for rec, reg in items if rec.get('gain') == 'ok']
            if not structured:
                continue
            rec_b, reg_b = max(structured, key=lambda it: total(it[1]))
            done = int(rec_b['sweeps'])
            extra = max(cap - done, 0)
            # instruction lines: every line any tick of the mode or the cold start fetched (a
            # tick at the budget runs paths, such as the held gain, the costliest tick did not)
            lines = set(start_reg.lines)
            for _, reg in items:
                lines |= reg.lines
            cycles = reg_b.cycles + (len(lines) + data_lines(reg_b)) * args.miss_penalty + \
                extra * sweep_cycles + start_reg.cycles
            instructions = reg_b.instructions + extra * sweep_instr + start_reg.instructions
            rows.append(row(f'{group}: bound, cold start and the tick budget of {cap} sweeps',
                            instructions, cycles))

    width = max(len(r[0]) for r in rows)
    print(f'Cycles: latency sum without overlap + {args.miss_penalty} cycles per cache line '
          f'missed: every instruction line fetched, and as data lines {structured_bytes} '
          f'bytes ({data_bytes} on the generic route) of data and constants plus the stack '
          f'the tick used')
    print(f'{"case":<{width}}  {"instructions":>12}  {"cycles":>9}  {"us":>8}  {"% frame":>7}')
    for name, instructions, cycles, us, pct in rows:
        print(f'{name:<{width}}  {instructions:>12}  {cycles:>9}  {us:>8.1f}  {pct:>7.2f}')

    if args.detail:
        for group, items in groups.items():
            rec_w, reg_w = max(items, key=lambda it: total(it[1]))
            print(f'\nPer function, costliest measured tick of {group} ({rec_w["label"]}):')
            for func, (n, c) in sorted(reg_w.by_func.items(), key=lambda kv: -kv[1][1])[:args.detail_rows]:
                print(f'  {func:<40} {n:>7} instructions {c:>8} cycles')
            print('  calls: ' + ', '.join(f'{callee}<-{caller} {n}x' for (callee, caller), n in
                                          reg_w.calls.most_common(12)))
            print('  by class (cycles): ' +
                  ', '.join(f'{k} {v}' for k, v in reg_w.by_class.most_common()))
            print(f'  instruction lines {len(reg_w.lines)}, data lines (bound) {data_lines(reg_w)}'
                  f' (stack {reg_w.stack_max} bytes)')

    # The bound is the structured route's, the controller's default and the board's route; the
    # generic route (cfg.method = SDRE_METHOD_GENERIC, a reference route) is reported as measured.
    generic = [r for r in rows if 'generic' in r[0]]
    if generic:
        g = max(generic, key=lambda r: r[2])
        print(f'generic route, measured, not in the bound: {g[2]} cycles, {g[4]:.2f} % of the '
              f'1 ms frame')
    worst = max(rows, key=lambda r: r[2] if not r[0].startswith('probe') and
                'generic' not in r[0] else -1)
    print(f'worst tick: {worst[2]} cycles, {worst[3]:.1f} us at 1 GHz, '
          f'{worst[4]:.2f} % of the 1 ms frame')
    return 0 if worst[4] <= args.budget_pct else 1


if __name__ == '__main__':
    sys.exit(main())
