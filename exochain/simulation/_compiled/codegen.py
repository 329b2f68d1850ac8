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

from exochain.simulation._compiled.clib import DRIVER, FLUSH, GROUP, HEADER, HELPERS, STORE
from exochain.simulation._compiled.tracer import Graph, Sym

LANES = 8  # members per group of a batch
_C_UNARY = {"neg": "-{}", "sin": "sin({})", "cos": "cos({})", "tanh": "tanh({})", "sat": "sat({})"}
_C_BINARY = {"add": "{} + {}", "sub": "{} - {}", "mul": "{} * {}", "div": "{} / {}"}
_TRIG = {"sin": "SN", "cos": "CS"}


def _literal(value: float) -> str:
    text = repr(float(value))
    return f"({text})" if value < 0 else text


def straight_line(
    graph: Graph,
    outputs: Sequence[Sym],
    targets: Sequence[str],
    *,
    trig: dict[str, int] | None = None,
) -> list[str]:
    """Return C lines computing ``outputs`` of ``graph`` into the lvalues ``targets``.

    Indexed inputs are read as ``<name>[l]`` (lane ``l``: ``q[k]`` is ``q[k][l]``; ``dt`` is
    ``dt``). With ``trig``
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
            names[node] = f"{args[0]}[l]" if args[0].endswith("]") else args[0]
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
                "double s[restrict NS1][{W}], double P[restrict NP1][{W}], "
                "double tau[restrict N][{W}])",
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
                "implicit_{W}(double q[restrict N][{W}], double v[restrict N][{W}], "
                "double tau[restrict N][{W}], double a[restrict N][{W}], "
                "double P[restrict NP1][{W}], double SN[restrict NT1][{W}], "
                "double CS[restrict NT1][{W}], double vi[restrict N][{W}], "
                "double ti[restrict N][{W}], double dt)",
                [
                    "(void)q; (void)v; (void)tau; (void)a; (void)P; (void)SN; (void)CS;",
                    "(void)vi; (void)ti; (void)dt;",
                    *parts["implicit"],
                ],
                W,
            ),
            _lanes(
                "trig_{W}(double q[restrict N][{W}], double SN[restrict NT1][{W}], "
                "double CS[restrict NT1][{W}])",
                ["(void)q; (void)SN; (void)CS;", *parts["trig"]],
                W,
            ),
            FLUSH.replace("@W", str(W)),
            GROUP.replace("@W", str(W)),
        ]
    )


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
    implicit: tuple[Graph, Sequence[Sym], Sequence[Sym]] | None = None,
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
        implicit: For implicit damping: the graph (inputs ``q[k]``, ``v[k]``, ``tau[k]``,
            ``a[k]``, ``P[m]``, ``dt``) of the new velocity and of the recorded force, and
            them; None for semi-implicit Euler (``v += dt a``).
    """
    angles = trig_inputs(*aba)
    if implicit is not None:
        extra = trig_inputs(implicit[0], [*implicit[1], *implicit[2]])
        angles += [name for name in extra if name not in angles]
    assert all(name.startswith("q[") for name in angles), "trigonometry of a joint angle only"
    rows = {name: row for row, name in enumerate(angles)}
    trig = [f"sc({name}[l], &SN[{row}][l], &CS[{row}][l]);" for name, row in rows.items()]
    parts = {
        "forces": straight_line(*forces, [f"tau[{k}]" for k in range(n)]),
        "aba": straight_line(*aba, [f"a[{k}]" for k in range(n)], trig=rows),
        "rates": straight_line(*rates, [f"r[{j}]" for j in range(len(rates[1]))]),
        "trig": trig,
        "implicit": [],
    }
    if implicit is not None:
        graph, velocity, recorded = implicit
        targets = [f"vi[{k}]" for k in range(n)] + [f"ti[{k}]" for k in range(n)]
        parts["implicit"] = straight_line(graph, [*velocity, *recorded], targets, trig=rows)
    ns, nt = len(gains), len(angles)
    header = HEADER.format(
        n=n,
        ns=ns,
        ns1=max(ns, 1),
        np=parameters,
        np1=max(parameters, 1),
        nt=nt,
        nt1=max(nt, 1),
        lanes=LANES,
        implicit=int(implicit is not None),
        stage1=_stage(n, 1),
        stage=_stage(n, LANES),
        key="{key}",
        gains=", ".join(map(str, gains)) or "0",
        trig=", ".join(name.removeprefix("q[").removesuffix("]") for name in angles) or "0",
    )
    paper_function = "static inline void paper(const double *x, double *p)\n{\n"
    paper_function += "\n".join("    " + line for line in _paper_lines(n, paper)) + "\n}\n"
    stages = "\n".join(_stages(width, parts) for width in sorted({1, LANES}))
    driver = DRIVER.replace("@LANES", str(LANES))
    return header + HELPERS + STORE + paper_function + stages + driver
