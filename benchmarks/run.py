"""Benchmarks: exochain against MuJoCo and against the paper's way (sympy + scipy), one run.

    python benchmarks/run.py --out benchmarks/results.json

writes the JSON (versions, CPU, cores, threads, date, every timing with its spread, the
trajectory agreement of the compared runs, the targets) and prints the tables as markdown.
`benchmarks/README.md` says what each row compares.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script: make `benchmarks` and `tests` importable
    sys.path.insert(0, str(ROOT))

from benchmarks import _engines, _machine, _paper_way, _profile  # noqa: E402

MODELS = ("model1", "model2", "human")  # human: human.urdf reduced to hips and knees
PAPER_MODELS = ("model1", "model2")  # the paper's way and the breakdown: the paper's models
TARGETS = {
    "batch": "exochain batch >= 20x (model 1; 10x others) faster per trajectory-step than rollout",
    "single": "exochain single trajectory >= 5x faster than MuJoCo rollout",
    "paper": "exochain faster than sympy + scipy at equal accuracy",
}


def _spread(row: dict[str, float]) -> str:
    return f"{row['median']:.3g} ({row['q25']:.3g}-{row['q75']:.3g})"


def targets(results: dict[str, list[dict]]) -> list[dict[str, object]]:
    found = []
    for entry in results["batch"]:
        rows = entry["rows"]
        mujoco = min(rows[k]["median"] for k in rows if k.startswith("MuJoCo rollout"))
        ratio = mujoco / rows["exochain simulate_batch"]["median"]
        goal = 20.0 if entry["model"] == "model1" else 10.0
        found.append(_target("batch", entry["model"], ratio, ratio >= goal, "MuJoCo / exochain"))
    for entry in results["single"]:
        rows = entry["rows"]
        mujoco = min(rows[k]["median"] for k in rows if k.startswith("MuJoCo rollout"))
        ratio = mujoco / rows["exochain simulate"]["median"]
        found.append(_target("single", entry["model"], ratio, ratio >= 5.0, "MuJoCo / exochain"))
    for entry in results["paper"]:
        rows = entry["rows"]
        scipy_rows = [v["median"] for k, v in rows.items() if k.startswith("sympy")]
        if not scipy_rows:
            found.append(_target("paper", entry["model"], None, False, "no tolerance reached"))
            continue
        ratio = min(scipy_rows) / rows["exochain semi-implicit"]["median"]
        found.append(_target("paper", entry["model"], ratio, ratio > 1.0, "scipy / exochain"))
    return found


def _target(kind: str, model: str, ratio: float | None, met: bool, how: str) -> dict[str, object]:
    return {"target": TARGETS[kind], "model": model, "ratio": ratio, "ratio_is": how, "met": met}


def markdown(report: dict) -> str:
    lines = [
        f"{report['machine']['cpu']}, {report['machine']['cores']} cores, "
        f"{report['machine']['threads']} threads; {report['stamp']['date']}; "
        f"`{report['stamp']['command']}`",
        "",
        "| benchmark | model | method | median (IQR) | unit |",
        "|---|---|---|---|---|",
    ]
    for kind in ("single", "batch", "paper"):
        for entry in report["results"][kind]:
            for method, row in entry["rows"].items():
                lines.append(
                    f"| {kind} | {entry['model']} | {method} | {_spread(row)} | {entry['unit']} |"
                )
    lines += ["", "| target | model | ratio | met |", "|---|---|---|---|"]
    for t in report["targets"]:
        ratio = "n/a" if t["ratio"] is None else f"{t['ratio']:.2f} ({t['ratio_is']})"
        lines.append(f"| {t['target']} | {t['model']} | {ratio} | {'yes' if t['met'] else 'no'} |")
    lines += ["", "| accuracy (paper's way) | model | max error vs reference | setting |"]
    lines.append("|---|---|---|---|")
    for entry in report["results"]["paper"]:
        for method, error in entry["errors"].items():
            picked = entry["picked"].get(method.removeprefix("sympy + scipy "))
            setting = f"dt = {entry['setup']['dt']} s"
            if picked is not None:
                setting = f"rtol = {picked['rtol']:.0e}, {picked['nfev']} evaluations"
            lines.append(f"| {method} | {entry['model']} | {error:.2e} | {setting} |")
        tight = entry["sympy + scipy DOP853 at rtol 1e-9, max error vs reference"]
        lines.append(
            f"| sympy + scipy DOP853 (same model?) | {entry['model']} | {tight:.2e} | rtol = 1e-9 |"
        )
    lines += ["", "| agreement | model | value |", "|---|---|---|"]
    for kind in ("single", "batch"):
        for entry in report["results"][kind]:
            for what, value in entry["agreement"].items():
                shown = f"{value:.2e}" if isinstance(value, float) else str(value)
                lines.append(f"| {kind}: {what} | {entry['model']} | {shown} |")
    lines += ["", "| compiled kernel alone / simulate_batch (share of the floor) | model | value |"]
    lines.append("|---|---|---|")
    for entry in report["results"]["batch"]:
        rows = entry["rows"]
        kernel = rows.get("exochain compiled kernel alone (arrays reused)")
        if kernel is not None:
            share = kernel["median"] / rows["exochain simulate_batch"]["median"]
            lines.append(f"| batch | {entry['model']} | {share:.2f} |")
    lines += ["", "| compiled path: first call (s) | model | value |", "|---|---|---|"]
    for entry in report["results"]["single"]:
        for what, value in entry.get("compile", {}).items():
            lines.append(f"| {what} | {entry['model']} | {value:.3g} |")
    lines += [
        "",
        "| step breakdown (us/step) | model | before (general loop) | after (fused path) "
        "| compiled path |",
        "|---|---|---|---|---|",
    ]
    for entry in report["results"]["profile"]:
        columns = [list(entry[k].items()) for k in ("before", "after", "compiled")]
        for i in range(max(map(len, columns))):
            cells = [f"{c[i][0]}: {c[i][1]:.3g}" if i < len(c) else "" for c in columns]
            lines.append(f"| | {entry['model']} | {' | '.join(cells)} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.json")
    parser.add_argument("--quick", action="store_true", help="small sizes: a smoke run")
    parser.add_argument("--threads", type=int, default=None, help="batch threads (cores)")
    parser.add_argument(
        "--wait-quiet",
        type=float,
        default=60.0,
        metavar="SECONDS",
        help="before each section, wait up to this long for other processes to leave the cores",
    )
    args = parser.parse_args(argv)
    import os

    threads = args.threads or os.cpu_count() or 1
    quick = args.quick
    sizes = {
        "single_steps": 500 if quick else 5000,
        "single_repeats": 3 if quick else 9,
        "members": 100 if quick else 1000,
        "batch_steps": 50 if quick else 500,
        "batch_repeats": 2 if quick else 15,
        "paper_repeats": 1 if quick else 9,
        "profile_calls": 2000 if quick else 20000,
        "profile_repeats": 3 if quick else 7,
    }
    started = time.perf_counter()
    report: dict = {
        "stamp": _machine.stamp(),
        "machine": _machine.machine(),
        "versions": _machine.versions(),
        "settings": sizes | {"batch_threads": threads, "dt": 1e-3},
        "results": {"single": [], "batch": [], "paper": [], "profile": []},
    }
    busy = report["machine"]["others_share_before_section"] = {}
    during = report["machine"]["others_share_during_section"] = {}
    others = _machine.Others()
    current: list[str] = []

    def section(label: str | None) -> None:
        if current:
            during[current.pop()] = others.lap()
        if label is None:
            return
        busy[label] = _machine.wait_quiet(args.wait_quiet)
        others.lap()
        current.append(label)
        print(f"{label} (others' share of the cores: {busy[label]}) ...", file=sys.stderr)

    for name in MODELS:
        section(f"single {name}")
        report["results"]["single"].append(
            _engines.single(name, steps=sizes["single_steps"], repeats=sizes["single_repeats"])
        )
        section(f"batch {name}")
        report["results"]["batch"].append(
            _engines.batch(
                name,
                members=sizes["members"],
                steps=sizes["batch_steps"],
                threads=threads,
                repeats=sizes["batch_repeats"],
            )
        )
        if name not in PAPER_MODELS:
            continue
        section(f"paper's way {name}")
        report["results"]["paper"].append(
            _paper_way.paper_way(name, repeats=sizes["paper_repeats"])
        )
        section(f"profile {name}")
        report["results"]["profile"].append(
            _profile.breakdown(
                name,
                steps=sizes["single_steps"],
                calls=sizes["profile_calls"],
                repeats=sizes["profile_repeats"],
            )
        )
    section(None)
    report["targets"] = targets(report["results"])
    report["machine"]["load_average_at_end"] = _machine.load_average()
    report["seconds"] = time.perf_counter() - started
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(report, indent=2) + "\n")
    print(markdown(report))
    print(f"\nwrote {args.out} in {report['seconds']:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
