"""C source of a whole semi-implicit run: forces, traced ABA, Euler steps, guard, records.

`run_source` writes one translation unit:

- ``forces``: the traced generalized force (`laws`), ``aba``: the traced ABA (`aba`),
  ``rates``: the hard relays' velocities, each one ``const double`` line per live node;
- ``member``: the whole run of one batch member, as `exochain.simulation.integrators.base`
  ``general_loop`` does it with `SemiImplicitEuler.step`: the force, ABA, a hard relay at
  exactly zero velocity resolved with a second ABA (``sign`` of the acceleration the rest of
  the system gives it), the record every ``every`` steps, ``v += dt a; q += dt v``, and the
  divergence guard (non-finite or outside the joint limits) after every step: the member
  stops at its first bad step, which it returns;
- ``exochain_run``: every member, spread over ``threads`` OpenMP threads.

The arithmetic is IEEE double without contraction (``-ffp-contract=off``) in the order the
tracer wrote it: the values are those of the general loop to rounding (1e-12 in the tests).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from exochain.simulation._compiled.tracer import Graph, Sym

_C_UNARY = {"neg": "-{}", "sin": "sin({})", "cos": "cos({})", "tanh": "tanh({})", "sat": "sat({})"}
_C_BINARY = {"add": "{} + {}", "sub": "{} - {}", "mul": "{} * {}", "div": "{} / {}"}


def _literal(value: float) -> str:
    text = repr(float(value))
    return f"({text})" if value < 0 else text


def straight_line(graph: Graph, outputs: Sequence[Sym], targets: Sequence[str]) -> list[str]:
    """Return C lines computing ``outputs`` of ``graph`` into the lvalues ``targets``."""
    names: dict[int, str] = {}
    lines = []
    for node in graph.live(outputs):
        op, args = graph.ops[node], graph.args[node]
        if op == "const":
            names[node] = _literal(args[0])
        elif op == "input":
            names[node] = args[0]
        else:
            template = _C_UNARY.get(op) or _C_BINARY[op]
            lines.append(f"const double t{node} = {template.format(*(names[a] for a in args))};")
            names[node] = f"t{node}"
    lines += [f"{t} = {names[s.index]};" for s, t in zip(outputs, targets, strict=True)]
    return lines


def _function(signature: str, lines: list[str]) -> str:
    body = "\n".join("    " + line for line in lines)
    return f"static inline void {signature} {{\n{body}\n}}\n"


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


_DRIVER = r"""
static long member(long steps, long every, double dt, const double *q0, const double *v0,
                   const double *P, const double *lower, const double *upper,
                   double *Q, double *V, double *TAU, double *qf, double *vf,
                   double *PQ, double *PV)
{
    double q[N], v[N], tau[N], a[N], s[NS1], r[NS1], ra[NS1];
    long next = 0, i, k;
    (void)P; (void)s; (void)r; (void)ra;
    for (k = 0; k < N; k++) { q[k] = q0[k]; v[k] = v0[k]; }
    for (i = 0; i <= steps; i++) { /* i == steps: the final state's record only */
        int rest = 0;
#if NS > 0
        rates(v, r);
        for (k = 0; k < NS; k++) {
            s[k] = sgn(r[k]);
            rest |= (r[k] == 0.0) & (P[GAIN[k]] != 0.0);
        }
#endif
        forces(q, v, s, P, tau);
        aba(q, v, tau, a);
#if NS > 0
        if (rest) {
            rates(a, ra);
            for (k = 0; k < NS; k++) s[k] = r[k] != 0.0 ? s[k] : sgn(ra[k]);
            forces(q, v, s, P, tau);
            aba(q, v, tau, a);
        }
#endif
        if (i == next) {
            for (k = 0; k < N; k++) { Q[k] = q[k]; V[k] = v[k]; TAU[k] = tau[k]; }
            Q += N; V += N; TAU += N;
            if (PQ) { paper(q, PQ); paper(v, PV); PQ += N; PV += N; }
            next += every;
        }
        if (i == steps) break;
        int bad = 0;
        for (k = 0; k < N; k++) {
            v[k] = v[k] + dt * a[k];
            q[k] = q[k] + dt * v[k];
            bad |= !(q[k] >= lower[k] && q[k] <= upper[k]) | !isfinite(q[k]) | !isfinite(v[k]);
        }
        if (bad) break;
    }
    for (k = 0; k < N; k++) { qf[k] = q[k]; vf[k] = v[k]; }
    return i < steps ? i : -1;  /* the first bad step, or -1 */
}

const char *exochain_key(void) { return KEY; }

void exochain_run(long B, long steps, long every, long records, int threads, double dt,
                  const double *q0, const double *v0, const double *P, long pstride,
                  const double *lower, const double *upper, double *Q, double *V,
                  double *TAU, double *qf, double *vf, long *bad, double *PQ, double *PV)
{
    long b;
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads) if (threads > 1 && B > 1)
    for (b = 0; b < B; b++) {
        long o = b * records * N;
        bad[b] = member(steps, every, dt, q0 + b * N, v0 + b * N, P + b * pstride,
                        lower, upper, Q + o, V + o, TAU + o, qf + b * N, vf + b * N,
                        PQ ? PQ + o : 0, PV ? PV + o : 0);
    }
}
"""

_HEADER = r"""/* exochain compiled run (generated; see exochain/simulation/_compiled/codegen.py) */
#include <math.h>
#define N {n}
#define NS {ns}
#define NS1 {ns1}
#define KEY "{key}"
static inline double sgn(double x) {{ return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }}
static inline double sat(double x) {{ return x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x); }}
static const int GAIN[NS1] = {{{gains}}};
"""


def run_source(
    *,
    n: int,
    forces: tuple[Graph, Sequence[Sym]],
    aba: list[str],
    rates: tuple[Graph, Sequence[Sym]],
    gains: Sequence[int],
    paper: np.ndarray | None = None,
) -> str:
    """Return the C source of a run, its key line ``#define KEY "{key}"`` left to fill.

    Args:
        n: Coordinates.
        forces: The graph of ``tau`` (inputs ``q[k]``, ``v[k]``, ``s[j]``, ``P[m]``) and
            ``tau``.
        aba: The C lines of the accelerations ``a[k]`` (inputs ``q[k]``, ``v[k]``, ``tau[k]``).
        rates: The graph of the hard relays' rates (inputs ``x[k]``) and them.
        gains: The parameter index of each hard relay slot's gain.
        paper: The chain's ``T`` if the records ``PQ``, ``PV`` take its paper coordinates
            (``p = T x``, its nonzero terms in column order), else None (``paper`` unused).
    """
    graph, tau = forces
    parts = [
        _function(
            "forces(const double *q, const double *v, const double *s, const double *P, "
            "double *tau)",
            [
                "(void)q; (void)v; (void)s; (void)P;",
                *straight_line(graph, tau, [f"tau[{k}]" for k in range(n)]),
            ],
        ),
        _function(
            "aba(const double *q, const double *v, const double *tau, double *a)",
            aba,
        ),
        _function(
            "rates(const double *x, double *r)",
            [
                "(void)x; (void)r;",
                *straight_line(rates[0], rates[1], [f"r[{j}]" for j in range(len(rates[1]))]),
            ],
        ),
    ]
    parts.append(_function("paper(const double *x, double *p)", _paper_lines(n, paper)))
    ns = len(gains)
    header = _HEADER.format(
        n=n, ns=ns, ns1=max(ns, 1), key="{key}", gains=", ".join(map(str, gains)) or "0"
    )
    return header + "\n".join(parts) + _DRIVER
