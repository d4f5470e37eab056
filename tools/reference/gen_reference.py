#!/usr/bin/env python3
"""Generate the reference gains of tests/data with 60-digit arithmetic (mpmath).

    python3 tools/reference/gen_reference.py [options]

Writes tests/data/hydraulic_gains.csv (the paper's hydraulic model, eq. (17)-(18)),
tests/data/generic_gains.txt (random single-input systems) and tests/data/generic_stiff_gains.txt
(stiff, nearly uncontrollable single-input systems), see docs/reference.md.

Method, the same for every row: the SDC matrices A(x), B of the model (or the generic A, B), the
Hamiltonian H = [A, -B R^-1 B^T; -Q, -A^T], its eigenvalues and right eigenvectors at 60 digits
(mpmath's QR algorithm, after an exact power-of-two balancing), the n eigenvectors of the stable
eigenvalues as the stable invariant subspace [U11; U21], P = U21 U11^-1, K = R^-1 B^T P. A row
is written as ok only when the 60-digit solution verifies: relative Riccati residual below
RESIDUAL_MAX, P symmetric positive semidefinite, A - B K stable with its eigenvalues at the
stable eigenvalues of H. Rows that the model makes not stabilizable are recognized by rule,
before any arithmetic: the flow entry a35 is exactly zero in the dead band (ven <= ve <= vep,
after ve = 0 -> dve) and at |PL| >= Ps, and then the position mode (eigenvalue 0 of A) is
uncontrollable; the same computation must then fail to verify. A row that should be ok and does
not verify, or one that should not and does, stops the generator (exit 1).

Every input is a double and is taken exactly (mpf(float) is exact); so are the model
parameters. Every output is the double nearest to the 60-digit value, printed with repr().

Needs Python 3 and mpmath only (Debian: python3-mpmath). Deterministic: the random rows come
from random.Random(seed), the generic cases from random.Random(seed + 1), the stiff cases from
random.Random(seed + 2).
"""
import argparse
import math
import os
import random
import sys
import tempfile
import time

import mpmath
from mpmath import mp, mpf
from mpmath.libmp import to_float

DPS = 60
DEFAULT_SEED = 20251216
DEFAULT_RANDOM_ROWS = 346
DEFAULT_GENERIC_CASES = 100
DEFAULT_STIFF_CASES = 40

# Verification thresholds (relative to the sizes of the terms, see verify_solution()).
RESIDUAL_MAX = mpf('1e-35')       # Riccati residual
SYMMETRY_MAX = mpf('1e-35')       # |P - P^T| / |P| before symmetrization
IMAG_MAX = mpf('1e-35')           # imaginary part left in P from the complex eigenvectors
POLE_MATCH_MAX = mpf('1e-30')     # closed-loop eigenvalue vs stable eigenvalue of H
AXIS_MIN = mpf('1e-30')           # smallest |Re lambda(H)| / |H| that counts as off the axis
STIFF_SPAN_MIN = mpf('1e4')       # stiff cases: max |lambda(A)| / min |lambda(A)| at least
STIFF_REACH_MAX = mpf('1e-3')     # stiff cases: |w^T B| / (|w| |B|) of one left eigenvector w

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_HYDRAULIC_OUT = os.path.join(REPO, 'tests', 'data', 'hydraulic_gains.csv')
DEFAULT_GENERIC_OUT = os.path.join(REPO, 'tests', 'data', 'generic_gains.txt')
DEFAULT_STIFF_OUT = os.path.join(REPO, 'tests', 'data', 'generic_stiff_gains.txt')

# ---- the hydraulic model (paper section III; parameters of section V) ------------------------

# Order and names of the parameters line of the CSV header (also the names the tools take).
PARAMS = (
    ('m', 441.0),              # kg, moving mass
    ('sigma', 23555.0),        # N s/m, viscous friction
    ('Fc', 950.0),             # N, actuator Coulomb friction
    ('mu', 0.01),              # -, guide friction coefficient
    ('N', 4326.0),             # N, normal load on the guides
    ('Ap', 0.01),              # m^2, piston area
    ('V0', 0.004),             # m^3, chamber volume with the piston centred
    ('beta', 1e9),             # Pa, bulk modulus
    ('kqp', 6.15e-7),          # m^3/(s V Pa^0.5), flow gain for ve > vep
    ('kqn', 5.86e-7),          # m^3/(s V Pa^0.5), flow gain for ve < ven
    ('vep', 0.43),             # V, upper dead-band edge
    ('ven', -0.21),            # V, lower dead-band edge
    ('ve0', 0.01),             # V, spool bias
    ('ke', 0.49),              # V/V, valve input gain
    ('wn', 152.3),             # rad/s, valve natural frequency
    ('zeta', 0.7),             # -, valve damping (an assumption: not in the paper)
    ('Ps', 6e6),               # Pa, supply pressure
    ('dve', 1e-6),             # V, replaces ve = 0 in divisions, eq. (15)
)
P = dict(PARAMS)
N_HYD = 5
ENVELOPE = (2.2, 0.2, 6e6, 5000.0, 10.0)   # s: m/s, m, Pa, V/s, V


def parameters_line():
    return '# Parameters: ' + ' '.join(f'{name}={value!r}' for name, value in PARAMS)


def sdc_hydraulic(x):
    """A(x), B of eq. (17)-(18) at 60 digits, from the double state x; also a35 == 0 (the
    model's not-stabilizable rule), decided on the exact values."""
    p = {k: mpf(v) for k, v in PARAMS}
    ydot, _, pl, _, ve = (mpf(v) for v in x)
    vt = p['dve'] if ve == 0 else ve                       # eq. (15)
    if vt > p['vep']:                                      # eq. (11)
        psi = p['kqp'] * (1 - p['vep'] / vt)
    elif vt < p['ven']:
        psi = p['kqn'] * (1 - p['ven'] / vt)
    else:
        psi = mpf(0)                                       # dead band
    headroom = p['Ps'] - abs(pl)
    root = mp.sqrt(headroom) if headroom > 0 else mpf(0)   # no flow at |PL| >= Ps
    friction = (p['Fc'] + p['mu'] * p['N']) * (1 if ydot > 0 else -1 if ydot < 0 else 0)
    w2 = p['wn'] ** 2
    A = mp.zeros(N_HYD, N_HYD)
    A[0, 0] = -p['sigma'] / p['m']
    A[0, 2] = p['Ap'] / p['m']
    A[0, 4] = -friction / (p['m'] * vt)
    A[1, 0] = 1
    A[2, 0] = -2 * p['beta'] * p['Ap'] / p['V0']
    A[2, 4] = 2 * p['beta'] * psi * root / p['V0']
    A[3, 3] = -2 * p['zeta'] * p['wn']
    A[3, 4] = -(1 - p['ve0'] / vt) * w2
    A[4, 3] = 1
    B = mp.zeros(N_HYD, 1)
    B[3, 0] = w2 * p['ke']
    return A, B, A[2, 4] != 0


# ---- the 60-digit LQR gain --------------------------------------------------------------------

class VerificationError(Exception):
    pass


def frobenius(M):
    return mp.sqrt(mp.fsum(abs(M[i, j]) ** 2 for i in range(M.rows) for j in range(M.cols)))


def balance(H):
    """Diagonal D of powers of two with D^-1 H D balanced (Parlett-Reinsch, radix 2). Exact:
    the eigenvalues are untouched and the eigenvectors of H are D times those of D^-1 H D."""
    n = H.rows
    M = H.copy()
    d = [mpf(1)] * n
    for _sweep in range(200):
        converged = True
        for i in range(n):
            c = mp.fsum(abs(M[j, i]) for j in range(n) if j != i)
            r = mp.fsum(abs(M[i, j]) for j in range(n) if j != i)
            if c == 0 or r == 0:
                continue
            s = c + r
            f = mpf(1)
            g = r / 2
            while c < g:
                f *= 2
                c *= 4
            g = r * 2
            while c >= g:
                f /= 2
                c /= 4
            if (c + r) / f < mpf('0.95') * s:
                converged = False
                d[i] *= f
                for j in range(n):
                    M[i, j] /= f
                    M[j, i] *= f
        if converged:
            break
    return M, d


def lqr_60(A, B, Q, r, scale=None):
    """K = R^-1 B^T P from the stable eigenvectors of the Hamiltonian, verified.
    scale: diagonal state scaling (the envelope) in which the residual is measured.
    Returns (K as a list of mpf, diagnostics dict); raises VerificationError."""
    n = A.rows
    r = mpf(r)
    G = (B * B.T) / r
    H = mp.zeros(2 * n, 2 * n)
    for i in range(n):
        for j in range(n):
            H[i, j] = A[i, j]
            H[i, n + j] = -G[i, j]
            H[n + i, j] = -Q[i, j]
            H[n + i, n + j] = -A[j, i]
    Hb, d = balance(H)
    E, V = mp.eig(Hb)
    h_norm = frobenius(H)
    stable = [k for k in range(2 * n) if mp.re(E[k]) < 0]
    axis = min(abs(mp.re(e)) for e in E) / h_norm
    if len(stable) != n:
        raise VerificationError(f'{len(stable)} eigenvalues of H with Re < 0, expected {n}')
    if axis < AXIS_MIN:
        raise VerificationError(f'eigenvalue of H on the imaginary axis (|Re| / |H| = '
                                f'{mp.nstr(axis, 3)})')
    U11 = mp.matrix(n, n)
    U21 = mp.matrix(n, n)
    for c, k in enumerate(stable):
        for i in range(n):
            U11[i, c] = V[i, k] * d[i]
            U21[i, c] = V[n + i, k] * d[n + i]
    try:
        Pc = U21 * mp.inverse(U11)
    except ZeroDivisionError:
        raise VerificationError('U11 singular: the stable subspace is not a graph')
    p_norm = frobenius(Pc)
    imag = max(abs(mp.im(Pc[i, j])) for i in range(n) for j in range(n)) / p_norm
    Pm = mp.matrix(n, n)
    for i in range(n):
        for j in range(n):
            Pm[i, j] = mp.re(Pc[i, j])
    asym = frobenius(Pm - Pm.T) / p_norm
    Pm = (Pm + Pm.T) / 2
    K = (B.T * Pm) / r
    diag = verify_solution(A, B, Q, r, Pm, K, [E[k] for k in stable], scale)
    diag.update(imag=imag, asym=asym, axis=axis)
    for name, value, limit in (('imaginary part of P', imag, IMAG_MAX),
                               ('asymmetry of P', asym, SYMMETRY_MAX)):
        if not value < limit:
            raise VerificationError(f'{name} {mp.nstr(value, 3)} >= {mp.nstr(limit, 3)}')
    return [K[0, j] for j in range(n)], diag


def verify_solution(A, B, Q, r, Pm, K, stable_eigs, scale):
    """Riccati residual, definiteness of P, stability and poles of A - B K."""
    n = A.rows
    T = mp.diag([mpf(s) for s in scale]) if scale else mp.eye(n)
    ATP = A.T * Pm
    PGP = Pm * B * B.T * Pm / r
    res = ATP + ATP.T - PGP + Q
    # Sizes in the scaled coordinates z = T^-1 x, where every state counts at its envelope
    # (P -> T P T): a residual small against the large entries only would hide small ones.
    size = (2 * frobenius(T * ATP * T) + frobenius(T * PGP * T) + frobenius(T * Q * T))
    residual = frobenius(T * res * T) / size
    if not residual < RESIDUAL_MAX:
        raise VerificationError(f'Riccati residual {mp.nstr(residual, 3)} >= '
                                f'{mp.nstr(RESIDUAL_MAX, 3)}')
    p_eigs = mp.eigsy(T * Pm * T, eigvals_only=True)
    p_min = min(p_eigs) / max(abs(e) for e in p_eigs)
    if p_min < -RESIDUAL_MAX:
        raise VerificationError(f'P not positive semidefinite (lambda_min / lambda_max = '
                                f'{mp.nstr(p_min, 3)})')
    Acl = A - B * K
    poles = mp.eig(Acl, left=False, right=False)
    worst_re = max(mp.re(s) for s in poles)
    if not worst_re < 0:
        raise VerificationError(f'closed loop not stable (max Re = {mp.nstr(worst_re, 5)})')
    unmatched = list(stable_eigs)
    match = mpf(0)
    for s in poles:
        k = min(range(len(unmatched)), key=lambda i: abs(unmatched[i] - s))
        match = max(match, abs(unmatched[k] - s) / abs(unmatched[k]))
        unmatched.pop(k)
    if not match < POLE_MATCH_MAX:
        raise VerificationError(f'closed-loop poles differ from the stable eigenvalues of H by '
                                f'{mp.nstr(match, 3)} (relative)')
    return {'residual': residual, 'pole_match': match, 'max_re': worst_re, 'p_min': p_min}


def solve_ok(A, B, Q, r, scale=None):
    try:
        return lqr_60(A, B, Q, r, scale)
    except VerificationError as exc:
        raise VerificationError(f'should be ok, does not verify: {exc}')


def confirm_no_solution(A, B, Q, r, scale=None):
    """A row not stabilizable by construction must not verify either: the rule and the
    computation have to agree."""
    try:
        lqr_60(A, B, Q, r, scale)
    except VerificationError:
        return
    raise VerificationError('not stabilizable by construction, yet a 60-digit solution verifies')


def nearest_double(v):
    return to_float(mpf(v)._mpf_, rnd='n')


# ---- the hydraulic rows -----------------------------------------------------------------------

def _up(v, k):
    """v (1 + 10^-k) as a double: just outside a dead-band edge v."""
    return v * (1.0 + 10.0 ** -k)


VEP, VEN, PS = P['vep'], P['ven'], P['Ps']

# Edge states: (what it tests, (ydot, y, PL, vedot, ve), q, r). Rows 1-13 are those of the
# earlier data (same states); the rest sharpen the same kinds.
EDGE_ROWS = (
    ('dead-band edge ve = vep (1 + 1e-9)', (0.1, 0.0, 0.0, 0.0, _up(VEP, 9)), 1e6, 1.0),
    ('just above the dead band', (0.1, 0.0, 0.0, 0.0, 0.431), 1e4, 1.0),
    ('just below the negative edge', (-0.1, 0.0, 0.0, 0.0, -0.211), 1e5, 0.01),
    ('tiny positive speed', (1e-9, 0.0, 1e5, 0.0, 1.0), 1e6, 100.0),
    ('tiny negative speed', (-1e-9, 0.0, -1e5, 0.0, -1.0), 1e5, 1.0),
    ('envelope corner +, PL = 0.999 Ps', (2.2, 0.2, 0.999 * PS, 5000.0, 10.0), 1e4, 0.01),
    ('envelope corner -', (-2.2, -0.2, -0.999 * PS, -5000.0, -10.0), 1e7, 0.01),
    ('at rest (sgn 0 = 0: a15 = 0)', (0.0, 0.05, 2e6, 0.0, 3.0), 1e8, 100.0),
    ('centred spool ve = 0 -> dve, in the dead band', (0.0, 0.0, 0.0, 0.0, 0.0), 1e6, 100.0),
    ('inside the dead band, ve > 0', (0.1, 0.0, 0.0, 0.0, 0.3), 1e5, 1.0),
    ('inside the dead band, ve < 0', (0.1, 0.0, 1e6, 10.0, -0.2), 1e4, 0.01),
    ('PL = Ps: no flow', (0.5, 0.0, PS, 0.0, 2.0), 1e8, 100.0),
    ('PL = -1.2 Ps: beyond supply', (0.5, 0.0, -1.2 * PS, 0.0, -2.0), 1e5, 100.0),
    # Anchors with published or measured behaviour.
    ('typical gain of the design notes', (0.1, 0.01, 1e6, 0.0, 2.0), 1e6, 1.0),
    ('hard for Riccati solvers without scaling', (2.0, 0.15, 5.5e6, 100.0, 9.0), 1e6, 1.0),
    # Approaching the dead-band edges: Psi, and with it a35, shrinks like 10^-k.
    ('ve = vep (1 + 1e-3)', (0.1, 0.0, 0.0, 0.0, _up(VEP, 3)), 1e6, 1.0),
    ('ve = vep (1 + 1e-6)', (0.1, 0.0, 1e6, 0.0, _up(VEP, 6)), 1e6, 1.0),
    ('ve = vep (1 + 1e-12)', (0.1, 0.0, 0.0, 0.0, _up(VEP, 12)), 1e6, 1.0),
    ('ve = vep (1 + 1e-14)', (-0.3, 0.0, -2e6, 0.0, _up(VEP, 14)), 1e6, 1.0),
    ('ve = vep (1 + 1e-13)', (0.1, 0.0, 3e6, -1000.0, _up(VEP, 13)), 1e5, 0.1),
    ('ve = ven (1 + 1e-3)', (-0.1, 0.0, 0.0, 0.0, _up(VEN, 3)), 1e6, 1.0),
    ('ve = ven (1 + 1e-6)', (-0.1, 0.0, -1e6, 0.0, _up(VEN, 6)), 1e6, 1.0),
    ('ve = ven (1 + 1e-9)', (-0.1, 0.0, 0.0, 0.0, _up(VEN, 9)), 1e6, 1.0),
    ('ve = ven (1 + 1e-12)', (-0.1, 0.0, 0.0, 0.0, _up(VEN, 12)), 1e6, 1.0),
    ('ve = ven (1 + 1e-14)', (0.3, 0.0, 2e6, 0.0, _up(VEN, 14)), 1e6, 1.0),
    ('ve = ven (1 + 1e-13)', (-0.1, 0.0, -3e6, 1000.0, _up(VEN, 13)), 1e5, 0.1),
    ('dead-band edge with the largest q/r', (0.1, 0.0, 0.0, 0.0, _up(VEP, 6)), 1e8, 0.01),
    ('dead-band edge with the smallest q/r', (-0.1, 0.0, 0.0, 0.0, _up(VEN, 6)), 1e4, 100.0),
    # The edges themselves belong to the dead band.
    ('ve = vep exactly', (0.1, 0.0, 0.0, 0.0, VEP), 1e6, 1.0),
    ('ve = ven exactly', (-0.1, 0.0, 0.0, 0.0, VEN), 1e6, 1.0),
    ('ve = next double below vep', (0.1, 0.0, 0.0, 0.0, math.nextafter(VEP, 0.0)), 1e6, 1.0),
    ('ve = next double above ven', (-0.1, 0.0, 0.0, 0.0, math.nextafter(VEN, 0.0)), 1e6, 1.0),
    ('ve = ve0, the spool bias', (0.0, 0.0, 0.0, 0.0, P['ve0']), 1e6, 1.0),
    # Pressure approaching supply: sqrt(Ps - |PL|) shrinks like 10^(-k/2).
    ('PL = Ps (1 - 1e-3)', (0.5, 0.0, PS * (1 - 1e-3), 0.0, 2.0), 1e6, 1.0),
    ('PL = Ps (1 - 1e-6)', (0.5, 0.0, PS * (1 - 1e-6), 0.0, 2.0), 1e6, 1.0),
    ('PL = Ps (1 - 1e-9)', (-0.5, 0.0, PS * (1 - 1e-9), 0.0, 2.0), 1e6, 1.0),
    ('PL = Ps (1 - 1e-12)', (0.5, 0.0, PS * (1 - 1e-12), 0.0, -2.0), 1e6, 1.0),
    ('PL = -Ps (1 - 1e-6)', (-0.5, 0.0, -PS * (1 - 1e-6), 0.0, -2.0), 1e6, 1.0),
    ('PL = -Ps (1 - 1e-12)', (-0.5, 0.0, -PS * (1 - 1e-12), 0.0, 2.0), 1e6, 1.0),
    ('PL = next double below Ps', (0.5, 0.0, math.nextafter(PS, 0.0), 0.0, 2.0), 1e6, 1.0),
    ('PL = -Ps', (-0.5, 0.0, -PS, 0.0, -2.0), 1e6, 1.0),
    ('PL = 1.5 Ps with ve in the dead band', (0.5, 0.0, 1.5 * PS, 0.0, 0.1), 1e6, 1.0),
    ('pressure and dead-band edges together',
     (0.5, 0.0, PS * (1 - 1e-6), 0.0, _up(VEP, 6)), 1e6, 1.0),
    # Speeds around zero: only the sign of ydot enters (a15 = -F sgn(ydot) / (m ve)).
    ('ydot = +1e-12', (1e-12, 0.01, 1e6, 0.0, 2.0), 1e6, 1.0),
    ('ydot = -1e-12', (-1e-12, 0.01, 1e6, 0.0, 2.0), 1e6, 1.0),
    ('ydot = smallest subnormal', (5e-324, 0.0, 0.0, 0.0, -5.0), 1e6, 1.0),
    ('ydot = -0.0 (sgn = 0)', (-0.0, -0.1, -3e6, -100.0, -5.0), 1e6, 1.0),
    ('at rest, ve < 0', (0.0, -0.05, -2e6, 0.0, -3.0), 1e6, 1.0),
    # Weights at the ends of 1e2 <= q/r <= 1e10.
    ('q/r = 1e10, typical state', (0.1, 0.01, 1e6, 0.0, 2.0), 1e8, 0.01),
    ('q/r = 1e2, typical state', (0.1, 0.01, 1e6, 0.0, 2.0), 1e4, 100.0),
    ('q/r = 1e10, envelope corner', (2.2, 0.2, 0.98 * PS, 5000.0, 10.0), 1e8, 0.01),
    ('q/r = 1e2, envelope corner', (-2.2, -0.2, -0.98 * PS, -5000.0, -10.0), 1e4, 100.0),
    ('q/r = 1e10, smallest |ve| of the envelope', (-1.0, 0.0, 0.0, 0.0, -0.45), 1e8, 0.01),
    ('q/r = 1e2, largest |ve|, largest vedot', (0.0, 0.0, 0.0, 5000.0, 10.0), 1e4, 100.0),
)


def random_rows(seed, count):
    """The random states of the envelope, from random.Random(seed): each row takes the same
    eight draws, so row i does not depend on the count."""
    rng = random.Random(seed)
    rows = []
    for _ in range(count):
        ydot = rng.uniform(-2.2, 2.2)
        y = rng.uniform(-0.2, 0.2)
        pl = rng.uniform(-0.98, 0.98) * PS
        vedot = rng.uniform(-5000.0, 5000.0)
        ve = rng.uniform(0.45, 10.0) * (1.0 if rng.random() < 0.5 else -1.0)
        q = 10.0 ** rng.uniform(4.0, 8.0)
        r = 10.0 ** rng.uniform(-2.0, 2.0)
        rows.append(('random', (ydot, y, pl, vedot, ve), q, r))
    return rows


def hydraulic_row(row):
    """The CSV line of one row and its verification diagnostics (None when not stabilizable)."""
    _, x, q, r = row
    A, B, stabilizable = sdc_hydraulic(x)
    inputs = ','.join(repr(float(v)) for v in (*x, q, r))
    Q = mp.zeros(N_HYD, N_HYD)
    Q[1, 1] = mpf(q)
    if not stabilizable:
        confirm_no_solution(A, B, Q, r, ENVELOPE)
        return inputs + ',not_stabilizable,,,,,', None
    K, diag = solve_ok(A, B, Q, r, ENVELOPE)
    # The position entry is sqrt(q/r) exactly (integrator, design notes section 2).
    ky = abs(K[1] - mp.sqrt(mpf(q) / mpf(r))) / K[1]
    if not ky < RESIDUAL_MAX:
        raise VerificationError(f'K_y differs from sqrt(q/r) by {mp.nstr(ky, 3)} (relative)')
    return inputs + ',ok,' + ','.join(repr(nearest_double(k)) for k in K), diag


# ---- the generic cases ------------------------------------------------------------------------

def generic_cases(seed, count):
    """Random single-input systems from random.Random(seed). n in 2..8; A = 10^U(-2.5,2.5) times
    Gaussian entries; B Gaussian; Q = C^T C with C of 1..n Gaussian rows on a 2^-20 grid, so
    that Q is computed exactly in double and is exactly PSD; r = 10^U(-3,3). Every tenth case
    (10, 20, ...) gets an uncontrollable unstable mode: a state j decoupled from the others
    (row and column j of A zero off the diagonal, B_j = 0) with A_jj > 0."""
    rng = random.Random(seed)
    cases = []
    for index in range(1, count + 1):
        n = rng.randint(2, 8)
        scale = 10.0 ** rng.uniform(-2.5, 2.5)
        A = [[scale * rng.gauss(0.0, 1.0) for _ in range(n)] for _ in range(n)]
        B = [rng.gauss(0.0, 1.0) for _ in range(n)]
        rank = rng.randint(1, n)
        C = [[round(rng.gauss(0.0, 1.0) * 2.0 ** 20) / 2.0 ** 20 for _ in range(n)]
             for _ in range(rank)]
        Q = [[math.fsum(C[k][i] * C[k][j] for k in range(rank)) for j in range(n)]
             for i in range(n)]
        r = 10.0 ** rng.uniform(-3.0, 3.0)
        expect_ok = index % 10 != 0
        if not expect_ok:
            j = rng.randrange(n)
            for k in range(n):
                if k != j:
                    A[j][k] = 0.0
                    A[k][j] = 0.0
            A[j][j] = scale * (0.1 + rng.random())
            B[j] = 0.0
        cases.append((n, A, B, Q, r, expect_ok))
    return cases


def generic_line(case):
    n, A, B, Q, r, expect_ok = case
    if any(Q[i][j] != Q[j][i] for i in range(n) for j in range(n)):
        raise VerificationError('Q not symmetric')
    fields = [str(n)] + [repr(v) for row in A for v in row] + [repr(v) for v in B] + \
             [repr(v) for row in Q for v in row] + [repr(r)]
    Am = mp.matrix([[mpf(v) for v in row] for row in A])
    Bm = mp.matrix([[mpf(v)] for v in B])
    Qm = mp.matrix([[mpf(v) for v in row] for row in Q])
    if not expect_ok:
        # The decoupled mode: e_j^T A = A_jj e_j^T with A_jj > 0 and e_j^T B = 0 (PBH test).
        j = next(j for j in range(n) if B[j] == 0.0 and
                 all(A[j][k] == 0.0 and A[k][j] == 0.0 for k in range(n) if k != j))
        if not A[j][j] > 0.0:
            raise VerificationError('uncontrollable mode is not unstable')
        confirm_no_solution(Am, Bm, Qm, r)
        return ' '.join(fields) + ' | not_stabilizable', None
    K, diag = solve_ok(Am, Bm, Qm, r)
    return ' '.join(fields) + ' | ok ' + ' '.join(repr(nearest_double(k)) for k in K), diag


# ---- the stiff, nearly uncontrollable cases ---------------------------------------------------

def stiff_cases(seed, count):
    """Stiff single-input systems with one nearly uncontrollable mode, from random.Random(seed).
    n in 3..8; eigenvalue magnitudes 10^lo .. 10^(lo + span), lo in U(-3, 0), span in U(4, 6)
    decades (both ends taken, the rest log-uniform between), each unstable with probability
    1/4 except the last, which is stable. J upper triangular with these on its diagonal and
    coupling entries g sqrt(|J_ii| |J_jj|) (g Gaussian) above it, none in its last column, so
    that e_n^T J = J_nn e_n^T; B' Gaussian with B'_n = delta = 10^U(-8, -4). A = S J S^-1,
    B = S B' (S Gaussian) at 60 digits, rounded to doubles: B is nearly orthogonal to the left
    eigenvector e_n^T S^-1 of the stable mode J_nn. Q = C^T C as for the generic cases, r =
    10^U(-3, 3). All are stabilizable (the only nearly uncontrollable mode is stable)."""
    rng = random.Random(seed)
    cases = []
    for _ in range(count):
        n = rng.randint(3, 8)
        lo = rng.uniform(-3.0, 0.0)
        span = rng.uniform(4.0, 6.0)
        mags = sorted(10.0 ** (lo + span * rng.random()) for _ in range(n - 2))
        mags = [10.0 ** lo] + mags + [10.0 ** (lo + span)]
        rng.shuffle(mags)
        lam = [m * (1.0 if rng.random() < 0.25 else -1.0) for m in mags]
        lam[-1] = -abs(lam[-1])
        delta = 10.0 ** rng.uniform(-8.0, -4.0)
        S = mp.matrix([[mpf(rng.gauss(0.0, 1.0)) for _ in range(n)] for _ in range(n)])
        J = mp.zeros(n, n)
        for i in range(n):
            J[i, i] = mpf(lam[i])
            for j in range(i + 1, n - 1):
                J[i, j] = mpf(rng.gauss(0.0, 1.0)) * mp.sqrt(abs(J[i, i]) * mpf(mags[j]))
        Bp = mp.matrix([[mpf(rng.gauss(0.0, 1.0))] for _ in range(n)])
        Bp[n - 1] = mpf(delta)
        Am = S * J * mp.inverse(S)
        Bm = S * Bp
        A = [[nearest_double(Am[i, j]) for j in range(n)] for i in range(n)]
        B = [nearest_double(Bm[i]) for i in range(n)]
        rank = rng.randint(1, n)
        C = [[round(rng.gauss(0.0, 1.0) * 2.0 ** 20) / 2.0 ** 20 for _ in range(n)]
             for _ in range(rank)]
        Q = [[math.fsum(C[k][i] * C[k][j] for k in range(rank)) for j in range(n)]
             for i in range(n)]
        r = 10.0 ** rng.uniform(-3.0, 3.0)
        cases.append((n, A, B, Q, r, True))
    return cases


def check_stiff(case):
    """The construction, checked on the rounded doubles at 60 digits: the eigenvalues of A span
    at least STIFF_SPAN_MIN, and B is nearly orthogonal to the left eigenvector of a stable
    eigenvalue (|w^T B| / (|w| |B|) below STIFF_REACH_MAX)."""
    n, A, B = case[0], case[1], case[2]
    Am = mp.matrix([[mpf(v) for v in row] for row in A])
    Bm = mp.matrix([[mpf(v)] for v in B])
    E, W, _ = mp.eig(Am, left=True, right=True)
    mags = [abs(e) for e in E]
    span = max(mags) / min(mags)
    if not span >= STIFF_SPAN_MIN:
        raise VerificationError(f'eigenvalues of A span {mp.nstr(span, 3)} < '
                                f'{mp.nstr(STIFF_SPAN_MIN, 3)}')
    b_norm = frobenius(Bm)
    reach = min(abs(mp.fsum(W[k, i] * Bm[i] for i in range(n))) /
                (mp.sqrt(mp.fsum(abs(W[k, i]) ** 2 for i in range(n))) * b_norm)
                for k in range(n) if mp.re(E[k]) < 0)
    if not reach < STIFF_REACH_MAX:
        raise VerificationError(f'no stable mode nearly uncontrollable (smallest |w^T B| / '
                                f'(|w| |B|) {mp.nstr(reach, 3)})')
    return span, reach


def stiff_line(case):
    check_stiff(case)
    return generic_line(case)


# ---- files ------------------------------------------------------------------------------------

def command_line(argv):
    return ' '.join(['python3', 'tools/reference/gen_reference.py'] + list(argv))


def hydraulic_header(args, command, edge_count, random_count):
    return [
        "# SDRE gains of the paper's 5th-order hydraulic model, eq. (17)-(18), "
        "Q = diag(0,q,0,0,0), R = r.",
        parameters_line(),
        '# Sign convention: u = -K (x - x_d); status is ok or not_stabilizable (then K is empty).',
        '# Reference computed with 60-digit arithmetic from the stable eigenvectors of H(x).',
        f'# Generator: tools/reference/gen_reference.py (mpmath {mpmath.__version__}, '
        f'mp.dps = {DPS}); see docs/reference.md.',
        f'# Command: {command}',
        f'# Seed: {args.seed} (random rows from random.Random({args.seed}))',
        f'# Rows: {edge_count + random_count} = {edge_count} edge + {random_count} random',
        f'# Verified: Riccati residual < {mp.nstr(RESIDUAL_MAX, 2)} relative (state scaled by '
        f'the envelope {", ".join(repr(s) for s in ENVELOPE)}), P symmetric PSD, A - B K stable '
        f'with poles at the stable eigenvalues of H (to {mp.nstr(POLE_MATCH_MAX, 2)}), '
        'K_y = sqrt(q/r).',
        '# not_stabilizable by the model: a35 = 0 exactly (ven <= ve <= vep after ve = 0 -> dve, '
        'or |PL| >= Ps); no 60-digit solution verifies there either.',
        '# Numbers: repr() of the double nearest to the 60-digit value; inputs are exact doubles.',
    ]


def generic_header(args, command, count):
    return [
        '# Single-input continuous-time LQR gains, one case a line:',
        '# n  A(n*n, row-major)  B(n)  Q(n*n, row-major, symmetric PSD)  r  |  status  K(n)',
        '# status ok: u = -K x minimises the integral of x^T Q x + r u^2; not_stabilizable: '
        'no stabilizing solution.',
        f'# Generator: tools/reference/gen_reference.py (mpmath {mpmath.__version__}, '
        f'mp.dps = {DPS}); see docs/reference.md.',
        f'# Command: {command}',
        f'# Seed: {args.seed + 1} (cases from random.Random({args.seed + 1}))',
        f'# Cases: {count}, every tenth (10, 20, ...) with an uncontrollable unstable mode '
        '(not_stabilizable; no 60-digit solution verifies)',
        f'# Verified: Riccati residual < {mp.nstr(RESIDUAL_MAX, 2)} relative, P symmetric PSD, '
        f'A - B K stable with poles at the stable eigenvalues of H (to '
        f'{mp.nstr(POLE_MATCH_MAX, 2)}).',
        '# Numbers: repr() of the double nearest to the 60-digit value; inputs are exact doubles.',
    ]


def stiff_header(args, command, count):
    return [
        '# Stiff, nearly uncontrollable single-input LQR gains, one case a line (format of '
        'generic_gains.txt):',
        '# n  A(n*n, row-major)  B(n)  Q(n*n, row-major, symmetric PSD)  r  |  status  K(n)',
        '# status ok: u = -K x minimises the integral of x^T Q x + r u^2.',
        f'# Generator: tools/reference/gen_reference.py (mpmath {mpmath.__version__}, '
        f'mp.dps = {DPS}); see docs/reference.md.',
        f'# Command: {command}',
        f'# Seed: {args.seed + 2} (cases from random.Random({args.seed + 2}))',
        f'# Cases: {count}, n = 3..8: eigenvalues of A over 4..6 decades, B nearly orthogonal to '
        'the left eigenvector of a stable mode (controllability 1e-8..1e-4)',
        f'# Verified: eigenvalues of A span >= {mp.nstr(STIFF_SPAN_MIN, 2)}, a stable mode with '
        f'|w^T B| / (|w| |B|) < {mp.nstr(STIFF_REACH_MAX, 2)}; Riccati residual < '
        f'{mp.nstr(RESIDUAL_MAX, 2)} relative, P symmetric PSD, A - B K stable with poles at the '
        f'stable eigenvalues of H (to {mp.nstr(POLE_MATCH_MAX, 2)}).',
        '# Numbers: repr() of the double nearest to the 60-digit value; inputs are exact doubles.',
    ]


def parse_selection(text, count, what):
    if text is None:
        return None
    picked = set()
    for item in text.split(','):
        item = item.strip()
        if not item:
            continue
        try:
            i = int(item)
        except ValueError:
            raise SystemExit(f'--{what}: not a number: {item!r}')
        if not 1 <= i <= count:
            raise SystemExit(f'--{what}: {i} outside 1..{count}')
        picked.add(i)
    return sorted(picked)


def write_atomically(path, lines):
    """Write into a temporary file beside path; the caller renames it at the end."""
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix='.' + os.path.basename(path) + '.', dir=directory)
    with os.fdopen(fd, 'w', newline='\n') as f:
        f.write('\n'.join(lines) + '\n')
    os.chmod(tmp, 0o644)
    return tmp


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--seed', type=int, default=DEFAULT_SEED,
                    help=f'seed of the random rows (generic cases: seed + 1); '
                         f'default {DEFAULT_SEED}')
    ap.add_argument('--random-rows', type=int, default=DEFAULT_RANDOM_ROWS,
                    help=f'random hydraulic rows after the {len(EDGE_ROWS)} edge rows; '
                         f'default {DEFAULT_RANDOM_ROWS}')
    ap.add_argument('--generic-cases', type=int, default=DEFAULT_GENERIC_CASES,
                    help=f'generic cases; default {DEFAULT_GENERIC_CASES}')
    ap.add_argument('--stiff-cases', type=int, default=DEFAULT_STIFF_CASES,
                    help=f'stiff, nearly uncontrollable cases; default {DEFAULT_STIFF_CASES}')
    ap.add_argument('--hydraulic-out', default=DEFAULT_HYDRAULIC_OUT,
                    help='hydraulic table to write; default tests/data/hydraulic_gains.csv')
    ap.add_argument('--generic-out', default=DEFAULT_GENERIC_OUT,
                    help='generic cases to write; default tests/data/generic_gains.txt')
    ap.add_argument('--stiff-out', default=DEFAULT_STIFF_OUT,
                    help='stiff cases to write; default tests/data/generic_stiff_gains.txt')
    ap.add_argument('--rows', help='compute only these hydraulic rows (1-based, comma separated; '
                                   'the header line and no comments are written)')
    ap.add_argument('--cases', help='compute only these generic cases (1-based, comma '
                                    'separated; no comments are written)')
    ap.add_argument('--stiff', help='compute only these stiff cases (1-based, comma '
                                    'separated; no comments are written)')
    ap.add_argument('--quiet', action='store_true', help='no progress on stderr')
    args = ap.parse_args(argv)
    if args.random_rows < 0 or args.generic_cases < 0 or args.stiff_cases < 0:
        ap.error('counts must be >= 0')
    mp.dps = DPS
    command = command_line(argv)

    rows = list(EDGE_ROWS) + random_rows(args.seed, args.random_rows)
    cases = generic_cases(args.seed + 1, args.generic_cases)
    stiff = stiff_cases(args.seed + 2, args.stiff_cases)
    partial = args.rows is not None or args.cases is not None or args.stiff is not None
    pick_rows = parse_selection(args.rows, len(rows), 'rows')
    pick_cases = parse_selection(args.cases, len(cases), 'cases')
    pick_stiff = parse_selection(args.stiff, len(stiff), 'stiff')
    if partial:
        # Only what was asked for: --rows alone writes no generic file and the reverse.
        pick_rows = pick_rows or []
        pick_cases = pick_cases or []
        pick_stiff = pick_stiff or []
    else:
        pick_rows = list(range(1, len(rows) + 1))
        pick_cases = list(range(1, len(cases) + 1))
        pick_stiff = list(range(1, len(stiff) + 1))

    def progress(msg):
        if not args.quiet:
            print(msg, file=sys.stderr, flush=True)

    worst = {'residual': mpf(0), 'pole_match': mpf(0)}
    written = []
    start = time.monotonic()
    try:
        if pick_rows:
            lines = [] if partial else hydraulic_header(args, command, len(EDGE_ROWS),
                                                        args.random_rows)
            lines.append('ydot,y,PL,vedot,ve,q,r,status,K1,K2,K3,K4,K5')
            for count, i in enumerate(pick_rows, 1):
                try:
                    line, diag = hydraulic_row(rows[i - 1])
                except VerificationError as exc:
                    raise SystemExit(f'hydraulic row {i} ({rows[i - 1][0]}, x = '
                                     f'{rows[i - 1][1]}, q = {rows[i - 1][2]!r}, '
                                     f'r = {rows[i - 1][3]!r}): {exc}')
                if diag:
                    for key in worst:
                        worst[key] = max(worst[key], diag[key])
                lines.append(line)
                if count % 25 == 0:
                    progress(f'hydraulic {count}/{len(pick_rows)}, '
                             f'{time.monotonic() - start:.0f} s')
            written.append((args.hydraulic_out, write_atomically(args.hydraulic_out, lines)))
        t_hyd = time.monotonic() - start
        if pick_cases:
            lines = [] if partial else generic_header(args, command, args.generic_cases)
            for count, i in enumerate(pick_cases, 1):
                try:
                    line, diag = generic_line(cases[i - 1])
                except VerificationError as exc:
                    raise SystemExit(f'generic case {i} (n = {cases[i - 1][0]}): {exc}')
                if diag:
                    for key in worst:
                        worst[key] = max(worst[key], diag[key])
                lines.append(line)
                if count % 25 == 0:
                    progress(f'generic {count}/{len(pick_cases)}, '
                             f'{time.monotonic() - start:.0f} s')
            written.append((args.generic_out, write_atomically(args.generic_out, lines)))
        t_gen = time.monotonic() - start
        if pick_stiff:
            lines = [] if partial else stiff_header(args, command, args.stiff_cases)
            for count, i in enumerate(pick_stiff, 1):
                try:
                    line, diag = stiff_line(stiff[i - 1])
                except VerificationError as exc:
                    raise SystemExit(f'stiff case {i} (n = {stiff[i - 1][0]}): {exc}')
                for key in worst:
                    worst[key] = max(worst[key], diag[key])
                lines.append(line)
                if count % 25 == 0:
                    progress(f'stiff {count}/{len(pick_stiff)}, '
                             f'{time.monotonic() - start:.0f} s')
            written.append((args.stiff_out, write_atomically(args.stiff_out, lines)))
        # Everything computed and verified: only now replace the files.
        for final, tmp in written:
            os.replace(tmp, final)
        written = []
    finally:
        for _, tmp in written:
            os.unlink(tmp)
    total = time.monotonic() - start
    progress(f'{len(pick_rows)} hydraulic rows in {t_hyd:.1f} s, {len(pick_cases)} generic '
             f'cases in {t_gen - t_hyd:.1f} s, {len(pick_stiff)} stiff cases in '
             f'{total - t_gen:.1f} s; worst residual {mp.nstr(worst["residual"], 3)}, '
             f'worst pole match {mp.nstr(worst["pole_match"], 3)}')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
