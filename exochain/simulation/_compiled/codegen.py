"""C source of a whole semi-implicit run: forces, traced ABA, Euler steps, guard, records.

`run_source` writes one translation unit whose ``exochain_run`` runs every member of a batch.
The members go by groups of ``W`` lanes (``W = 8``; a single run takes the one-lane variant):
every state is an ``[n][W]`` array and each stage of a step is a loop over the lanes of
straight-line code without calls or branches (selects), which gcc vectorises at ``-O2`` on any
vector width (`FLAGS`; with ``target_clones`` an AVX2 copy is chosen at load time on CPUs that
have it: the lanes' arithmetic is the same IEEE operations either way, so are the results).
A step, as `exochain.simulation.integrators.base` ``general_loop`` does it with
`SemiImplicitEuler.step`:

- ``trig``: the sines and cosines of the revolute angles, `clib`'s vectorisable ``sc``
  (libm's for a lane past ``TRIG_LIMIT`` or non-finite);
- ``forces``: the traced generalized force (`laws`), ``aba``: the traced ABA (`aba`);
- a hard relay at exactly zero velocity in some lane: its sign resolved from the acceleration
  the rest of the system gives (``rates``), and the force and ABA again for the group;
- the record every ``every`` steps (``paper``: the paper coordinates ``T x`` too);
- ``v += dt a; q += dt v`` and the divergence guard (non-finite or outside the joint limits):
  a lane's first bad step and state are kept, then the lane is parked at rest (as the general
  loop parks a diverged member; its records become NaN from there).

The arithmetic is IEEE double without contraction (``-ffp-contract=off``) in the order the
tracer wrote it: the values are those of the general loop to rounding (1e-12 in the tests).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from exochain.simulation._compiled.clib import HELPERS
from exochain.simulation._compiled.tracer import Graph, Sym

LANES = 8  # members per group of a batch
_C_UNARY = {"neg": "-{}", "sin": "sin({})", "cos": "cos({})", "tanh": "tanh({})", "sat": "sat({})"}
_C_BINARY = {"add": "{} + {}", "sub": "{} - {}", "mul": "{} * {}", "div": "{} / {}"}
_TRIG = {"sin": "SN", "cos": "CS"}


def _literal(value: float) -> str:
    text = repr(float(value))
    return f"({text})" if value < 0 else text


def straight_line(
    graph: Graph, outputs: Sequence[Sym], targets: Sequence[str], *, trig: dict[str, int] | None = None
) -> list[str]:
    """Return C lines computing ``outputs`` of ``graph`` into the lvalues ``targets``.

    Inputs are read as ``<name>[l]`` (lane ``l``; ``q[k]`` is ``q[k][l]``). With ``trig``
    (input name -> row), ``sin`` and ``cos`` of those inputs read the rows ``SN[row][l]``,
    ``CS[row][l]`` that the ``trig`` stage computed.
    """
    names: dict[int, str] = {}
    lines = []
    for node in graph.live(outputs):
        op, args = graph.ops[node], graph.args[node]
        if op == "const":
            names[node] = _literal(args[0])
        elif op == "input":
            names[node] = f"{args[0]}[l]"
        elif trig is not None and op in _TRIG and graph.ops[args[0]] == "input":
            names[node] = f"{_TRIG[op]}[{trig[graph.args[args[0]][0]]}][l]"
        else:
            template = _C_UNARY.get(op) or _C_BINARY[op]
            lines.append(f"const double t{node} = {template.format(*(names[a] for a in args))};")
            names[node] = f"t{node}"
    lines += [f"{t}[l] = {names[s.index]};" for s, t in zip(outputs, targets, strict=True)]
    return lines


def trig_inputs(graph: Graph, outputs: Sequence[Sym]) -> list[str]:
    """Return the inputs whose sine or cosine the outputs need, in order of first use."""
    found: list[str] = []
    for node in graph.live(outputs):
        op, args = graph.ops[node], graph.args[node]
        if op in _TRIG and graph.ops[args[0]] == "input":
            name = graph.args[args[0]][0]
            if name not in found:
                found.append(name)
    return found


def _paper_lines(n: int, T: np.ndarray | None) -> list[str]:
    """``p[i] = sum_j T[i, j] x[j]`` over the nonzero ``T[i, j]`` (+-1 as a sign)."""
    if T is None:
        return ["(void)x; (void)p;"]
    lines = []
    for i in range(n):
        terms = []
        for j in np.flatnonzero(T[i]):
            c = float(T[i, j])
            signs = {1.0: f"x[{j}]", -1.0: f"-x[{j}]"}
            terms.append(signs.get(c, f"{_literal(c)} * x[{j}]"))
        text = " + ".join(terms).replace("+ -", "- ") if terms else "0.0"
        lines.append(f"p[{i}] = {text};")
    return lines


def _lanes(signature: str, lines: list[str], width: int) -> str:
    """A function of ``width`` lanes: its ``lines`` in a loop over them (vectorised)."""
    body = "\n".join("        " + line for line in lines)
    return (
        f"static INLINE void {signature.format(W=width)}\n{{\n"
        f"    int l;\n    for (l = 0; l < {width}; l++) {{\n{body}\n    }}\n}}\n"
    )


def _stages(width: int, parts: dict[str, list[str]]) -> str:
    """The stages of a step for groups of ``width`` lanes, suffixed ``_<width>``."""
    W = width
    return "\n".join(
        [
            _lanes(
                "forces_{W}(double q[restrict N][{W}], double v[restrict N][{W}], "
                "double s[restrict NS1][{W}], double P[restrict NP1][{W}], double tau[restrict N][{W}])",
                ["(void)q; (void)v; (void)s; (void)P;", *parts["forces"]],
                W,
            ),
            _lanes(
                "aba_{W}(double q[restrict N][{W}], double v[restrict N][{W}], "
                "double tau[restrict N][{W}], double SN[restrict NT1][{W}], "
                "double CS[restrict NT1][{W}], double a[restrict N][{W}])",
                ["(void)SN; (void)CS;", *parts["aba"]],
                W,
            ),
            _lanes(
                "rates_{W}(double x[restrict N][{W}], double r[restrict NS1][{W}])",
                ["(void)x; (void)r;", *parts["rates"]],
                W,
            ),
            _lanes(
                "trig_{W}(double q[restrict N][{W}], double SN[restrict NT1][{W}], "
                "double CS[restrict NT1][{W}])",
                ["(void)q; (void)SN; (void)CS;", *parts["trig"]],
                W,
            ),
            _FLUSH.replace("@W", str(W)),
            _GROUP.replace("@W", str(W)),
        ]
    )


# Write ``used`` staged records of the group's lanes from record ``rec`` on: each lane's
# records are one contiguous run (a record at a time would be W scattered short writes).
_FLUSH = r"""
static void flush_@W(long L, long used, long rec, long records,
                     double bq[STAGE_@W][N][@W], double bv[STAGE_@W][N][@W],
                     double bt[STAGE_@W][N][@W], double *Q, double *V, double *TAU,
                     double *PQ, double *PV)
{
    double x[N], p[N];
    long l, u, o;
    int k;
    for (l = 0; l < L; l++) {
        o = (l * records + rec) * N;
        for (u = 0; u < used; u++, o += N) {
            for (k = 0; k < N; k++) STORE(Q + o + k, bq[u][k][l]);
            for (k = 0; k < N; k++) STORE(V + o + k, bv[u][k][l]);
            for (k = 0; k < N; k++) STORE(TAU + o + k, bt[u][k][l]);
            if (PQ) {
                for (k = 0; k < N; k++) x[k] = bq[u][k][l];
                paper(x, p);
                for (k = 0; k < N; k++) STORE(PQ + o + k, p[k]);
                for (k = 0; k < N; k++) x[k] = bv[u][k][l];
                paper(x, p);
                for (k = 0; k < N; k++) STORE(PV + o + k, p[k]);
            }
        }
    }
    FENCE();
}
"""

_STORE = r"""
#if defined(__x86_64__) /* records bypass the caches: written once, not read here */
#include <emmintrin.h>
static inline void STORE(double *address, double value)
{
    long long u;
    __builtin_memcpy(&u, &value, 8);
    _mm_stream_si64((long long *)address, u);
}
#define FENCE() _mm_sfence()
#else
#define STORE(address, value) (*(address) = (value))
#define FENCE() ((void)0)
#endif
"""

# One group of L <= W members (lanes past L copy member 0 and are never written out).
_GROUP = r"""
static GROUP_@W void group_@W(
    long L, long steps, long every, long records, double dt, const double *q0,
    const double *v0, const double *P, long pstride, const double *lower, const double *upper,
    double *Q, double *V, double *TAU, double *qf, double *vf, long *bad, double *PQ, double *PV)
{
    double q[N][@W], v[N][@W], tau[N][@W], a[N][@W], p[NP1][@W], SN[NT1][@W], CS[NT1][@W];
    double s[NS1][@W], r[NS1][@W], ra[NS1][@W];
    double bq[STAGE_@W][N][@W], bv[STAGE_@W][N][@W], bt[STAGE_@W][N][@W];
    long flag[@W], dead[@W], next = 0, rec = 0, used = 0, i, m;
    int k, l, j;
    (void)s; (void)r; (void)ra;
    for (l = 0; l < @W; l++) {
        m = l < L ? l : 0;
        for (k = 0; k < N; k++) { q[k][l] = q0[m * N + k]; v[k][l] = v0[m * N + k]; }
        for (j = 0; j < NP1; j++) p[j][l] = j < NP ? P[m * pstride + j] : 0.0;
        dead[l] = 0;
        if (l < L) bad[l] = -1;
    }
    for (i = 0; i <= steps; i++) { /* i == steps: the final state's record only */
        long big = 0;
        trig_@W(q, SN, CS);
        for (j = 0; j < NT; j++)
            for (l = 0; l < @W; l++) big |= !(fabs(q[TRIG[j]][l]) < TRIG_LIMIT);
        if (big)
            for (j = 0; j < NT; j++)
                for (l = 0; l < @W; l++)
                    if (!(fabs(q[TRIG[j]][l]) < TRIG_LIMIT)) {
                        SN[j][l] = sin(q[TRIG[j]][l]);
                        CS[j][l] = cos(q[TRIG[j]][l]);
                    }
#if NS > 0
        long rest = 0;
        rates_@W(v, r);
        for (j = 0; j < NS; j++)
            for (l = 0; l < @W; l++) {
                s[j][l] = sgn(r[j][l]);
                rest |= (r[j][l] == 0.0) & (p[GAIN[j]][l] != 0.0);
            }
#endif
        forces_@W(q, v, s, p, tau);
        aba_@W(q, v, tau, SN, CS, a);
#if NS > 0
        if (rest) {
            rates_@W(a, ra);
            for (j = 0; j < NS; j++)
                for (l = 0; l < @W; l++) s[j][l] = r[j][l] != 0.0 ? s[j][l] : sgn(ra[j][l]);
            forces_@W(q, v, s, p, tau);
            aba_@W(q, v, tau, SN, CS, a);
        }
#endif
        if (i == next) { /* staged, written out a block of records at a time */
            for (k = 0; k < N; k++)
                for (l = 0; l < @W; l++) {
                    bq[used][k][l] = q[k][l];
                    bv[used][k][l] = v[k][l];
                    bt[used][k][l] = tau[k][l];
                }
            if (++used == STAGE_@W) {
                flush_@W(L, used, rec, records, bq, bv, bt, Q, V, TAU, PQ, PV);
                rec += used;
                used = 0;
            }
            next += every;
        }
        if (i == steps) break;
        long any = 0;
        for (l = 0; l < @W; l++) flag[l] = 0;
        for (k = 0; k < N; k++)
            for (l = 0; l < @W; l++) {
                double vn = v[k][l] + dt * a[k][l];
                double qn = q[k][l] + dt * vn;
                v[k][l] = vn;
                q[k][l] = qn;
                flag[l] |= !((qn >= lower[k]) & (qn <= upper[k]) & (fabs(qn) <= DBL_MAX)
                             & (fabs(vn) <= DBL_MAX));
            }
        for (l = 0; l < @W; l++) any |= flag[l];
        if (any) {
            long alive = 0;
            for (l = 0; l < @W; l++) {
                m = l < L ? l : 0;
                if (flag[l]) {
                    if (l < L && !dead[l]) {
                        bad[l] = i;
                        for (k = 0; k < N; k++) { qf[l * N + k] = q[k][l]; vf[l * N + k] = v[k][l]; }
                        dead[l] = 1;
                    }
                    for (k = 0; k < N; k++) { q[k][l] = q0[m * N + k]; v[k][l] = 0.0; }
                }
                alive |= l < L && !dead[l];
            }
            if (!alive) break;
        }
    }
    flush_@W(L, used, rec, records, bq, bv, bt, Q, V, TAU, PQ, PV);
    for (l = 0; l < L; l++)
        if (!dead[l])
            for (k = 0; k < N; k++) { qf[l * N + k] = q[k][l]; vf[l * N + k] = v[k][l]; }
}
"""

_DRIVER = r"""
const char *exochain_key(void) { return KEY; }

void exochain_run(long B, long steps, long every, long records, int threads, double dt,
                  const double *q0, const double *v0, const double *P, long pstride,
                  const double *lower, const double *upper, double *Q, double *V,
                  double *TAU, double *qf, double *vf, long *bad, double *PQ, double *PV)
{
    long g, groups = (B + LANES - 1) / LANES;
    if (B < LANES) { /* a single run, or a few: one lane each */
        for (g = 0; g < B; g++) {
            long o = g * records * N;
            group_1(1, steps, every, records, dt, q0 + g * N, v0 + g * N, P + g * pstride,
                    pstride, lower, upper, Q + o, V + o, TAU + o, qf + g * N, vf + g * N,
                    bad + g, PQ ? PQ + o : 0, PV ? PV + o : 0);
        }
        return;
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
    for (g = 0; g < groups; g++) {
        long b = g * LANES, L = B - b < LANES ? B - b : LANES, o = b * records * N;
        group_@LANES(L, steps, every, records, dt, q0 + b * N, v0 + b * N, P + b * pstride,
                     pstride, lower, upper, Q + o, V + o, TAU + o, qf + b * N, vf + b * N,
                     bad + b, PQ ? PQ + o : 0, PV ? PV + o : 0);
    }
}
"""

_HEADER = r"""/* exochain compiled run (generated; see exochain/simulation/_compiled/codegen.py) */
#include <float.h>
#include <math.h>
#define N {n}
#define NS {ns}
#define NS1 {ns1}
#define NP {np}
#define NP1 {np1}
#define NT {nt}
#define NT1 {nt1}
#define LANES {lanes}
#define KEY "{key}"
#define STAGE_1 {stage1}
#define STAGE_{lanes} {stage}
#define INLINE inline __attribute__((always_inline))
#define GROUP_1
#if defined(__x86_64__) && defined(__GNUC__) && !defined(EXOCHAIN_NO_CLONES)
#define GROUP_{lanes} __attribute__((target_clones("avx2", "default")))
#else
#define GROUP_{lanes}
#endif
static const int GAIN[NS1] = {{{gains}}};
static const int TRIG[NT1] = {{{trig}}};
"""


def _stage(n: int, width: int) -> int:
    """Records staged per group: the three buffers within about 24 kB (the L1 cache)."""
    return max(1, min(32, 1024 // (n * width)))


def run_source(
    *,
    n: int,
    parameters: int,
    forces: tuple[Graph, Sequence[Sym]],
    aba: tuple[Graph, Sequence[Sym]],
    rates: tuple[Graph, Sequence[Sym]],
    gains: Sequence[int],
    paper: np.ndarray | None = None,
) -> str:
    """Return the C source of a run, its key line ``#define KEY "{key}"`` left to fill.

    Args:
        n: Coordinates.
        parameters: The parameters per member (columns of ``P``).
        forces: The graph of ``tau`` (inputs ``q[k]``, ``v[k]``, ``s[j]``, ``P[m]``) and
            ``tau``.
        aba: The graph of the accelerations (inputs ``q[k]``, ``v[k]``, ``tau[k]``) and them.
        rates: The graph of the hard relays' rates (inputs ``x[k]``) and them.
        gains: The parameter index of each hard relay slot's gain.
        paper: The chain's ``T`` if the records ``PQ``, ``PV`` take its paper coordinates
            (``p = T x``, its nonzero terms in column order), else None (``paper`` unused).
    """
    angles = trig_inputs(*aba)
    assert all(name.startswith("q[") for name in angles), "trigonometry of a joint angle only"
    rows = {name: row for row, name in enumerate(angles)}
    trig = [f"sc({name}[l], &SN[{row}][l], &CS[{row}][l]);" for name, row in rows.items()]
    parts = {
        "forces": straight_line(*forces, [f"tau[{k}]" for k in range(n)]),
        "aba": straight_line(*aba, [f"a[{k}]" for k in range(n)], trig=rows),
        "rates": straight_line(*rates, [f"r[{j}]" for j in range(len(rates[1]))]),
        "trig": trig,
    }
    ns, nt = len(gains), len(angles)
    header = _HEADER.format(
        n=n,
        ns=ns,
        ns1=max(ns, 1),
        np=parameters,
        np1=max(parameters, 1),
        nt=nt,
        nt1=max(nt, 1),
        lanes=LANES,
        stage1=_stage(n, 1),
        stage=_stage(n, LANES),
        key="{key}",
        gains=", ".join(map(str, gains)) or "0",
        trig=", ".join(name.removeprefix("q[").removesuffix("]") for name in angles) or "0",
    )
    paper_function = "static inline void paper(const double *x, double *p)\n{\n"
    paper_function += "\n".join("    " + line for line in _paper_lines(n, paper)) + "\n}\n"
    stages = "\n".join(_stages(width, parts) for width in sorted({1, LANES}))
    return header + HELPERS + _STORE + paper_function + stages + _DRIVER.replace("@LANES", str(LANES))
