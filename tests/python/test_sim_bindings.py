"""The simulator from Python (python/src/sim_bindings.cc): load_scenario, simulate and run against
the CLI on the same scenario and seed (identical files and reports), logs as arrays, the GIL
released while simulating, and the exceptions."""
import concurrent.futures
import filecmp
import os
import threading
import time

import numpy as np
import pytest

import kinecal
from conftest import SOURCE_DIR, cli, load_json, without_wall_time

pytestmark = pytest.mark.skipif(not kinecal.has_simulator, reason="built without the simulator")

SCENARIO = os.path.join(SOURCE_DIR, "scenarios", "dataset_ur10_pair.yaml")


@pytest.fixture(scope="module")
def scenario():
    return kinecal.load_scenario(SCENARIO)


def same_files(a, b):
    names = sorted(os.listdir(a))
    assert names == sorted(os.listdir(b))
    match, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
    assert not mismatch and not errors, mismatch + errors
    return names


def test_load_scenario(scenario):
    assert scenario.name == "dataset_ur10_pair" and scenario.seed == 7
    assert scenario.calibration_poses == 6 and scenario.evaluation_poses == 3
    assert scenario.T_W_M2.shape == (4, 4) and scenario.T_W_M2[0, 3] == 1.4
    assert scenario.urdf1.endswith("ur10.urdf") and os.path.isabs(scenario.urdf1)


def test_simulate_writes_the_files_of_the_cli(scenario, tmp_path):
    cli("simulate", SCENARIO, "--seed", 11, "--out", tmp_path / "cli")
    sim = kinecal.simulate(scenario, seed=11, out=tmp_path / "py")
    names = same_files(tmp_path / "cli", tmp_path / "py")
    assert "calib_robot1.csv" in names and "truth.json" in names
    assert sim.ok and sim.status == "ok" and sim.scenario.seed == 11
    assert scenario.seed == 7  # the given scenario is not changed
    assert sim.truth == load_json(tmp_path / "cli" / "truth.json")
    np.testing.assert_array_equal(sim.T_M1_M2, np.array(sim.truth["T_M1_M2"]))
    # The logs as arrays are what the files hold.
    log = sim.log("calibration", 2)
    on_disk = kinecal.read_rtde_log(tmp_path / "cli" / "calib_robot2.csv")
    np.testing.assert_array_equal(log.t, on_disk.t)
    np.testing.assert_array_equal(log.q, on_disk.q)
    s = sim.session("evaluation")
    assert s["stationary_pose"].dtype == np.int64 and len(s["stationary_pose"]) == 3
    assert np.all(s["stationary_end_s"] > s["stationary_start_s"])
    assert s["trajectory_q1"].shape == (len(s["trajectory_t"]), 6)
    assert isinstance(s["logs"]["robot1"], kinecal.JointLog)
    assert set(sim.stats()) >= {"closure_rest_mm", "steps"} and "wall_time_s" not in sim.stats()
    assert "wall_time_s" in sim.stats(wall_time=True)


def test_run_equals_the_cli(scenario, tmp_path):
    cli("run", SCENARIO, "--seed", 12, "--out", tmp_path / "cli")
    e = kinecal.run(scenario, seed=12, out=tmp_path / "py")
    assert e.ok and e.status == "ok"
    report = load_json(tmp_path / "cli" / "report.json")
    assert e.to_dict() == without_wall_time(report)
    assert without_wall_time(load_json(tmp_path / "py" / "report.json")) == without_wall_time(report)
    os.remove(tmp_path / "cli" / "report.json")
    os.remove(tmp_path / "py" / "report.json")
    same_files(tmp_path / "cli", tmp_path / "py")
    assert e.calibration.to_dict() == report["calibration"] | {"evaluation": report["evaluation"]}
    assert e.error_T_M1_M2["translation_mm"] == report["error"]["T_M1_M2"]["translation_mm"]
    assert "Table 1" in e.describe() or "table" in e.describe().lower()


def test_calibrating_a_simulation_from_python_equals_the_cli(scenario, tmp_path):
    sim = kinecal.simulate(scenario, seed=13, out=tmp_path)
    out = tmp_path / "result.json"
    config = tmp_path / "pipeline.yaml"  # the scenario's pipeline: section (its dwells are short)
    config.write_text("stationary: {min_dwell_s: 0.5}\n")
    cli("calibrate", "--config", config, "--robot1", scenario.urdf1, "--robot2", scenario.urdf2,
        "--log1", tmp_path / "calib_robot1.csv", "--log2", tmp_path / "calib_robot2.csv",
        "--eval-log1", tmp_path / "eval_robot1.csv", "--eval-log2", tmp_path / "eval_robot2.csv",
        "--out", out)
    cal = kinecal.calibrate(scenario.urdf1, scenario.urdf2, sim.log("calibration", 1),
                            sim.log("calibration", 2), eval_log1=sim.log("evaluation", 1),
                            eval_log2=sim.log("evaluation", 2), config=config)
    assert cal.to_dict() == load_json(out)


def test_with_overrides(scenario):
    s = scenario.with_overrides({"operator.calibration": 7, "robots.*.sampling.latency_s": 0.01})
    assert s.calibration_poses == 7 and scenario.calibration_poses == 6
    assert s.seed == scenario.seed
    assert scenario.with_overrides({"seed": 99}).seed == 99
    with pytest.raises(kinecal.BadInputError, match="operater"):
        scenario.with_overrides({"operater.calibration": 7})


def test_simulations_in_threads_are_deterministic_and_release_the_gil(scenario):
    seeds = [21, 22]
    alone = [kinecal.simulate(scenario, seed=s).truth for s in seeds]
    # While simulations run in the pool, this thread keeps getting the GIL: it could not if the
    # simulations held it.
    ticks = []
    running = threading.Event()

    def ticker():
        while running.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        running.set()
        t = threading.Thread(target=ticker)
        t.start()
        start = time.monotonic()
        futures = [pool.submit(kinecal.simulate, scenario, seed=s) for s in seeds]
        results = [f.result() for f in futures]
        end = time.monotonic()
        running.clear()
        t.join()
    assert [r.truth for r in results] == alone
    during = [x for x in ticks if start < x < end]
    assert len(during) >= 10, "the ticker ran %d times during %.2f s of simulation" % (
        len(during), end - start)


def test_scenario_errors_carry_the_cli_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    with open(SCENARIO) as f:
        bad.write_text(f.read().replace("calibration: 6", "calibration: -6").replace(
            "../models", os.path.join(SOURCE_DIR, "models")))
    r = cli("simulate", bad, "--out", tmp_path / "out", expect=2)
    with pytest.raises(kinecal.BadInputError) as e:
        kinecal.load_scenario(bad)
    assert str(e.value) == r.stderr.strip()
    assert e.value.file == str(bad) and e.value.line > 0
    assert not (tmp_path / "out").exists()
    with pytest.raises(kinecal.BadInputError, match="missing.yaml"):
        kinecal.load_scenario(tmp_path / "missing.yaml")


def test_a_diverging_simulation_raises_diverged_with_the_result(scenario):
    # A weld that cannot hold the arms together: the closure error passes the bound.
    s = scenario.with_overrides({"physics.max_closure_error_mm": 1e-6})
    with pytest.raises(kinecal.DivergedError) as e:
        kinecal.simulate(s)
    assert e.value.exit_code == 4 and e.value.result.status == "diverged"
    assert kinecal.simulate(s, check=False).status == "diverged"
