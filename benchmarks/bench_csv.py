"""CSV signal reading speed and memory: ``models.formats.csv_table.read_csv_table`` against the csv
module cell by cell (the reader it replaced, kept as its fallback) and ``numpy.loadtxt``, on one
channel of 1e7 samples (``python benchmarks/bench_csv.py [N]``).

Each reader runs in a fresh process on the same file; it reports its wall and CPU time (the
ratios are of CPU time: the machine is shared, so wall time measures the neighbours) and its peak
resident memory above the process's own baseline (after imports and compilation), against the
size of the data (N float64). Two files: values written with ``repr`` (17 significant digits,
the exact round trip; every cell goes through strtod) and with 7 significant digits (a typical
data-acquisition export; the exact fast path). Aims (issue of the bad-input catalogue): at least
10x the csv-module reader, memory within 3x the data.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

N = int(float(sys.argv[1])) if len(sys.argv) > 1 else 10_000_000

CHILD = r"""
import json, resource, sys, time
import numpy as np
from pathlib import Path
from models.formats.csv_table import read_csv_table, _read_csv_module
reader, path, tiny = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
fns = {{
    "ours": lambda p: read_csv_table(p)["stress"],
    "csv module": lambda p: _read_csv_module(p)["stress"],
    "numpy.loadtxt": lambda p: np.loadtxt(p, delimiter=",", skiprows=1),
}}
fn = fns[reader]
fn(tiny)                                   # imports, compilation
def cpu():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0, c0 = time.perf_counter(), cpu()
x = fn(path)
t, c = time.perf_counter() - t0, cpu() - c0
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({{"seconds": t, "cpu": c, "extra_mb": (peak - base) / 1024, "n": int(x.size),
                  "sum": float(x.sum()), "first": float(x[0]), "last": float(x[-1])}}))
"""


def run(reader: str, path: Path, tiny: Path) -> dict:
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            CHILD.format(),
            reader,
            str(path),
            str(tiny),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    rng = np.random.default_rng(2026)
    x = rng.standard_normal(N) * 100e6  # a stress signal, Pa
    data_mb = x.nbytes / 2**20
    with tempfile.TemporaryDirectory() as tmp:
        tiny = Path(tmp) / "tiny.csv"
        tiny.write_text("stress\n1.0\n2.0\n")
        for label, fmt in (
            ("repr (17 digits)", repr),
            ("7 digits", lambda v: f"{v:.7g}"),
        ):
            path = Path(tmp) / "signal.csv"
            with open(path, "w") as f:
                f.write("stress\n")
                f.writelines(
                    "\n".join(map(fmt, block.tolist())) + "\n"
                    for block in np.array_split(x, max(1, N // 100_000))
                )
            print(
                f"-- {N:.0e} samples, {label}: file {os.path.getsize(path) / 2**20:.0f} MiB, "
                f"data {data_mb:.0f} MiB"
            )
            res = {r: run(r, path, tiny) for r in ("ours", "numpy.loadtxt", "csv module")}
            for r, v in res.items():
                print(
                    f"{r:14s}: {v['seconds']:7.2f} s wall, {v['cpu']:7.2f} s CPU "
                    f"{N / v['cpu'] / 1e6:6.2f} M samples/CPU-s"
                    f"  peak memory +{v['extra_mb']:6.0f} MiB ({v['extra_mb'] / data_mb:.2f} x "
                    "the data)"
                )
            same = all(
                res[r][k] == res["ours"][k] for r in res for k in ("n", "sum", "first", "last")
            )
            print(
                f"ratio (CPU time) csv module / ours: "
                f"{res['csv module']['cpu'] / res['ours']['cpu']:.1f} x; numpy.loadtxt / ours: "
                f"{res['numpy.loadtxt']['cpu'] / res['ours']['cpu']:.1f} x; "
                f"identical values: {same}"
            )


if __name__ == "__main__":
    main()
