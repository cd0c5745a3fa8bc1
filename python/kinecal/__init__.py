"""kinecal from Python: base-frame calibration of two coupled robots (Gašpar et al. 2018).

The same code as the ``kinecal`` command line, on numpy arrays (docs/python.md)::

    import kinecal
    r = kinecal.solve(T_M1_E1, T_M2_E2, method="refined")     # (N,4,4) arrays
    r.T_M1_M2, r.T_E1_E2, r.status, r.summary.brief_report()

    robot = kinecal.RobotModel.from_urdf("models/ur10/ur10.urdf")
    robot.fk_batch(Q)                                          # (N,6) -> (N,4,4)

    cal = kinecal.calibrate("r1.urdf", "r2.urdf", "calib_robot1.csv", "calib_robot2.csv")

    sc = kinecal.load_scenario("scenarios/paper_ur10_pair.yaml")
    sim = kinecal.simulate(sc, seed=3)                        # releases the GIL
    exp = kinecal.run(sc, seed=3)                             # simulate + calibrate + evaluate

Frames: ``T_a_b`` is the pose of frame b in frame a (4x4, metres); M1, M2 the robots' bases,
E1, E2 their flanges. Errors are the classes of :mod:`kinecal.errors`, one per exit code of the
CLI, with the CLI's messages (``file:line: field 'x': what``).
"""

from . import errors
from .errors import (BadInputError, DegenerateError, DivergedError, Error, NotConvergedError,
                     OutputError)
from ._kinecal import (Calibration, JointLog, MergedLog, RobotModel, SolveResult, SolveSummary,
                       __version__, calibrate, default_method, has_simulator, methods,
                       parse_rtde_log, read_merged_log, read_pose_pairs, read_rtde_log, solve,
                       write_pose_pairs)

if has_simulator:
    from ._kinecal import (Experiment, Scenario, Simulation, load_scenario, parse_scenario, run,
                           simulate)

from . import dataset

__all__ = [
    "BadInputError", "Calibration", "DegenerateError", "DivergedError", "Error", "JointLog",
    "MergedLog", "NotConvergedError", "OutputError", "RobotModel", "SolveResult", "SolveSummary",
    "calibrate", "dataset", "default_method", "errors", "has_simulator", "methods",
    "parse_rtde_log", "read_merged_log", "read_pose_pairs", "read_rtde_log", "solve",
    "write_pose_pairs",
]
if has_simulator:
    __all__ += ["Experiment", "Scenario", "Simulation", "load_scenario", "parse_scenario", "run",
                "simulate"]
