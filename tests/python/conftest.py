"""Shared fixtures of the Python tests (run by ctest, label python; tests/python/CMakeLists.txt
sets the environment): the CLI to compare with, the source tree, the real datasets."""
import json
import os
import subprocess

import numpy as np
import pytest

import kinecal

SOURCE_DIR = os.environ["KINECAL_SOURCE_DIR"]
KINECAL_EXE = os.environ["KINECAL_EXE"]
SHARED_DIR = os.environ.get("KINECAL_SHARED_DIR", "")
UR10 = os.path.join(SOURCE_DIR, "models", "ur10", "ur10.urdf")

# Fields of the CLI's JSON that hold wall times (not reproducible; the Python results leave them
# out unless asked).
WALL_TIME_KEYS = {"wall_time_s", "cpu_time_s", "planning_wall_s", "stepping_wall_s", "steps_per_s",
                  "calibration_wall_s"}


def cli(*args, expect=0, cwd=None):
    """Runs the kinecal executable; checks its exit code; returns the CompletedProcess."""
    r = subprocess.run([KINECAL_EXE, *map(str, args)], cwd=cwd, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    assert r.returncode == expect, "kinecal %s: exit %d\n%s%s" % (args, r.returncode, r.stdout, r.stderr)
    return r


def load_json(path):
    with open(path) as f:
        return json.load(f)


def without_wall_time(j):
    if isinstance(j, dict):
        return {k: without_wall_time(v) for k, v in j.items() if k not in WALL_TIME_KEYS}
    if isinstance(j, list):
        return [without_wall_time(v) for v in j]
    return j


def synthetic_pairs(n=12, seed=1):
    """Flange poses of two UR10s coupled by a known coupler: T_M2_E2 = X^-1 T_M1_E1 Y exactly.
    Returns (T_M1_E1, T_M2_E2, X, Y)."""
    rng = np.random.default_rng(seed)
    robot = kinecal.RobotModel.from_urdf(UR10)
    q = np.deg2rad([164, -87, 104, -18, 74, -90]) + rng.uniform(-0.4, 0.4, size=(n, 6))
    A = robot.fk_batch(q)
    X = pose_from(rz=np.pi, t=[1.4, 0.02, -0.01], rx=0.01)
    Y = pose_from(rx=np.pi, t=[-0.001, 0.0009, 0.0258], rz=-0.02)
    B = np.linalg.inv(X) @ A @ Y
    return A, B, X, Y


def pose_from(rx=0.0, ry=0.0, rz=0.0, t=(0, 0, 0)):
    def rot(axis, a):
        c, s = np.cos(a), np.sin(a)
        i, j = [(1, 2), (0, 2), (0, 1)][axis]
        R = np.eye(3)
        R[i, i] = R[j, j] = c
        R[i, j], R[j, i] = (-s, s) if axis != 1 else (s, -s)
        return R
    T = np.eye(4)
    T[:3, :3] = rot(2, rz) @ rot(1, ry) @ rot(0, rx)
    T[:3, 3] = t
    return T


@pytest.fixture
def ur10():
    return kinecal.RobotModel.from_urdf(UR10)
