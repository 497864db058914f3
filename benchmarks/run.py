"""Run every benchmark (``make bench``) and print the figures the README quotes.

Each module ``benchmarks/bench_*.py`` defines ``run() -> list[Row]`` (see :class:`Row`). Every row
is a measurement taken in this run together with the baseline it is compared against, measured in
the same run on the same machine, so that the README can quote ratios rather than raw times.
Results are also written to ``benchmarks/results.json`` (atomically).

Usage: ``python benchmarks/run.py [NAME ...]`` (names filter the modules, e.g. ``geometry``).
"""

from __future__ import annotations

import importlib.util
import json
import os
import platform
import sys
import time
from pathlib import Path

# Figures are quoted "on one core": keep BLAS single-threaded in every benchmark.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from _bench import Row  # noqa: E402


def main(argv: list[str]) -> int:
    modules = sorted(HERE.glob("bench_*.py"))
    if argv:
        modules = [m for m in modules if any(a in m.stem for a in argv)]
    rows: list[Row] = []
    for path in modules:
        spec = importlib.util.spec_from_file_location(path.stem, path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        print(f"== {path.stem}", flush=True)
        start = time.perf_counter()
        for row in module.run():
            rows.append(row)
            print(row.line(), flush=True)
        print(f"   ({time.perf_counter() - start:.1f} s)", flush=True)
    machine = {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
        "date": time.strftime("%Y-%m-%d"),
    }
    out = HERE / "results.json"
    tmp = out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps({"machine": machine, "rows": [r.as_dict() for r in rows]}, indent=2))
    os.replace(tmp, out)
    failed = [r for r in rows if r.passed is False]
    print(f"{len(rows)} figures, {len(failed)} below target; written to {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
