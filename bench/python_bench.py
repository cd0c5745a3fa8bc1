#!/usr/bin/python3
"""The Python module's cost per call: fk, fk_batch (1000 rows) and the refined solve (37 pairs)
from Python, against the same calls in C++ (build/bench/binding_bench, Google Benchmark) on the
same inputs, run alternately several times (the machine is shared: read the ratios).

  /usr/bin/python3 bench/python_bench.py [--build build] [--repeat 3]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import timeit

parser = argparse.ArgumentParser()
parser.add_argument("--build", default="build")
parser.add_argument("--repeat", type=int, default=3)
args = parser.parse_args()
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(args.build, "python"))
import numpy as np  # noqa: E402
import kinecal  # noqa: E402

ur10 = kinecal.RobotModel.from_urdf(os.path.join(root, "models", "ur10", "ur10.urdf"))
home = np.array([2.862, -1.518, 1.815, -0.314, 1.292, -1.571])


def rows(n):  # as binding_bench.cc's Row(i)
    i = np.arange(n)[:, None]
    return home + 0.4 * np.sin(1.7 * i + np.arange(6)[None, :])


Q = rows(1000)
q3 = rows(4)[3].copy()
X = np.eye(4); X[:2, :2] = [[-1, 0], [0, -1]]; X[0, 3] = 1.4
Y = np.diag([1.0, -1.0, -1.0, 1.0]); Y[2, 3] = 0.0258
A = ur10.fk_batch(rows(37))
B = np.linalg.inv(X) @ A @ Y
cases = {
    "BM_Fk": lambda: ur10.fk(q3),
    "BM_FkBatch/1000": lambda: ur10.fk_batch(Q),
    "BM_SolveRefined/37": lambda: kinecal.solve(A, B, method="refined"),
}


def python_times():
    out = {}
    for name, f in cases.items():
        timer = timeit.Timer(f)
        n, _ = timer.autorange()
        out[name] = min(timer.repeat(repeat=5, number=n)) / n
    return out


def cpp_times():
    exe = os.path.join(args.build, "bench", "binding_bench")
    r = subprocess.run([exe, "--benchmark_format=json"], stdout=subprocess.PIPE, check=True, text=True)
    out = {}
    for b in json.loads(r.stdout)["benchmarks"]:
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3}[b["time_unit"]]
        out[b["name"]] = b["real_time"] * scale
    return out


ratios = {name: [] for name in cases}
for k in range(args.repeat):
    c = cpp_times()
    p = python_times()
    for name in cases:
        ratios[name].append(p[name] / c[name])
    print("pair %d: " % (k + 1) + ", ".join("%s py %.3g s / C++ %.3g s" % (n, p[n], c[n]) for n in cases))
print("\n| call | median Python / C++ | per pair | Python overhead per call |")
print("|---|---:|---|---:|")
for name in cases:
    r = ratios[name]
    print("| %s | %.2f× | %s | %.2g µs |" % (name, statistics.median(r), ", ".join("%.2f" % x for x in r),
                                           (statistics.median(r) - 1) * c[name] * 1e6))
