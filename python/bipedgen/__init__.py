"""bipedgen from Python: the bipedgen command's work, with its results as NumPy
arrays and dicts named as the files the command writes (docs/python.md).

Keyword arguments are the command's options, '-' written '_'
(amplitude_start=0.1 is --amplitude-start 0.1); they pass the command's own
checks, and a refusal raises InputError as the command exits 2.
"""
import io
import json
import os
from functools import cached_property

import numpy as np

from . import _bipedgen as _core
from ._bipedgen import InputError, NotSolvedError, kernels, __version__

__all__ = ["InputError", "NotSolvedError", "kernels", "load_robot", "read_gait", "plan", "analyze", "optimize",
           "simulate", "derive", "derive_check", "Table", "Gait", "Plan", "Run", "Simulation", "__version__"]


def _text(value):
    if isinstance(value, (bool, np.bool_)):
        raise TypeError("a flag takes True or False alone, not in a list")
    if isinstance(value, (float, np.floating)):
        return repr(float(value))  # shortest round trip, as the CLI prints its numbers
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    return os.fspath(value)


def _args(options):
    """The command line for the keyword arguments: --name=value, one per list element."""
    args = []
    for key, value in options.items():
        flag = "--" + key.replace("_", "-")
        if value is None:
            continue
        if isinstance(value, (bool, np.bool_)):
            if value:
                args.append(flag)
        elif isinstance(value, (list, tuple, np.ndarray)):
            args.extend(f"{flag}={_text(v)}" for v in value)
        else:
            args.append(f"{flag}={_text(value)}")
    return args


def _options(command, options, only=None):
    """The command's parsed options; only: the keywords this function takes, if not all of the command's."""
    if only is not None and set(options) - set(only):
        raise TypeError(f"takes the keywords {sorted(only)}, not {sorted(set(options) - set(only))}")
    if "out" in options:
        raise TypeError("out: nothing is written here; Run.save(folder) writes the command's files")
    return _core.parse_options(command, _args(options))


_ROBOT = ("robot", "roles", "inertia")
_GAIT = ("gait", "csv_angle_unit", "knee_sign", "bvh_map")


class Table(dict):
    """A CSV file's columns: name -> 1-D view into array (rows are samples)."""

    def __init__(self, array, columns):
        super().__init__((name, array[:, i]) for i, name in enumerate(columns))
        self.array = array
        self.columns = list(columns)


def _csv_table(text):
    header, _, body = text.partition("\n")
    columns = header.split(",")
    array = np.loadtxt(io.StringIO(body), delimiter=",", dtype=np.float64, ndmin=2).reshape(-1, len(columns))
    return Table(array, columns)


def load_robot(**options):
    """The robot (robot, roles) as inputs.json's "robot" summarises it."""
    return json.loads(_core.load_robot_json(_options("analyze", options, _ROBOT)))


class Gait:
    """A recorded gait (gait, csv_angle_unit, knee_sign, bvh_map) as the readers give it."""

    _ARRAYS = ("time", "hip_flexion_left", "hip_flexion_right", "knee_angle_left", "knee_angle_right")

    def __init__(self, recording):
        self._recording = recording
        self.source = recording.source
        self.format = recording.format
        self.sample_rate_hz = recording.sample_rate_hz
        for name in self._ARRAYS:  # [s] and [rad], views of the recording
            setattr(self, name, recording.array(name))

    @cached_property
    def summary(self):
        """inputs.json's "gait"."""
        return json.loads(self._recording.summary_json)


def read_gait(**options):
    return Gait(_core.read_gait(_options("analyze", options, _GAIT)))


class Plan:
    """The robot, the gait and the plan analyze and optimize start from."""

    def __init__(self, inputs):
        self._inputs = inputs
        self.gait = Gait(inputs.gait)
        self.t = inputs.plan_t  # the analysis samples' times [s]
        self.params = inputs.params  # the kernels' parameters (kernels.parameter_names)
        self.joint_names = inputs.joint_names
        self.stride_scale = inputs.stride_scale
        self.double_support_windows = [dict(t_begin_s=b, t_end_s=e, next_support=s) for b, e, s in inputs.windows]
        self.urdf_path = inputs.urdf_path
        self.roles_path = inputs.roles_path

    @cached_property
    def robot(self):
        """inputs.json's "robot"."""
        return json.loads(self._inputs.robot_json)


def plan(**options):
    """Loads and plans with the common and pipeline options of analyze."""
    return Plan(_core.load(_options("analyze", options)))


class Run:
    """What analyze or optimize computed. Each attribute is one of the files the
    command writes: X.csv as a Table (X_csv), X.json as a dict (X_json)."""

    def __init__(self, run):
        self._run = run
        self.command = run.command
        self.amplitude = list(run.amplitude)
        self.phase = run.phase
        self.plan = Plan(run.inputs)

    @cached_property
    def analysis_csv(self):
        return Table(self._run.analysis_table(), self._run.analysis_columns)

    @cached_property
    def analysis_json(self):
        return json.loads(self._run.analysis_json())

    @cached_property
    def inputs_json(self):
        return json.loads(self._run.inputs_json())

    @cached_property
    def margins_csv(self):
        return _csv_table(self._run.margins_csv())

    @cached_property
    def trajectory_csv(self):
        return _csv_table(self._run.trajectory_csv())

    @cached_property
    def trajectory_json(self):
        return json.loads(self._run.trajectory_json())

    @cached_property
    def solver_json(self):
        """optimize only."""
        return json.loads(self._run.solver_json())

    def files(self):
        """The files the command writes, name -> text, byte for byte."""
        r = self._run
        f = {"inputs.json": r.inputs_json()}
        if self.command == "optimize":
            f.update({"trajectory.csv": r.trajectory_csv(), "trajectory.json": r.trajectory_json(),
                      "margins.csv": r.margins_csv(), "solver.json": r.solver_json()})
        f.update({"analysis.csv": r.analysis_csv(), "analysis.json": r.analysis_json()})
        return f

    def save(self, out):
        """Writes files() into the folder out (bipedgen simulate --from and report --from read it)."""
        os.makedirs(out, exist_ok=True)
        for name, text in self.files().items():
            with open(os.path.join(out, name), "w", encoding="utf-8", newline="") as f:
                f.write(text)


def analyze(**options):
    """bipedgen analyze: amplitude (one or a list), phase, and the common and pipeline options."""
    return Run(_core.analyze(_options("analyze", options)))


def optimize(**options):
    """bipedgen optimize, with its options (solver="ipopt"|"nlopt", balance="lateral"|"2d", ...).
    Raises NotSolvedError (status, exit_code) where the command exits 3 or 5."""
    return Run(_core.optimize(_options("optimize", options)))


class Simulation:
    """A walk in MuJoCo: sim.csv as sim_csv (a Table), sim.json as sim_json, and
    the Run it replayed."""

    def __init__(self, sim, run=None):
        self._sim = sim
        self.stands = sim.stands
        self.run = run if run is not None else Run(sim.run)

    @cached_property
    def sim_csv(self):
        return _csv_table(self._sim.sim_csv())

    @cached_property
    def sim_json(self):
        return json.loads(self._sim.sim_json())

    def files(self):
        return {"sim.csv": self._sim.sim_csv(), "sim.json": self._sim.sim_json()}


_SIMULATE = ("timestep", "friction", "contact_time_constant", "fall_tilt")
_PIPELINE = ("time_scale", "seconds_per_sample", "zmp", "oversample", "floor", "stride_scale", "smoothing")


def simulate(run, **options):
    """bipedgen simulate: run is a Run from analyze() or optimize(), or a run's folder
    (what the command or Run.save wrote), as bipedgen simulate --from folder takes it
    with the other options. timestep, friction, contact_time_constant, fall_tilt as the command's."""
    if isinstance(run, Run):
        return Simulation(_core.simulate(run._run, _options("simulate", options, _SIMULATE)), run)
    if isinstance(run, (str, os.PathLike)):
        only = ("from", "quiet") + _SIMULATE + _ROBOT + _GAIT + _PIPELINE
        return Simulation(_core.simulate_folder(_options("simulate", {"from": run, **options}, only)))
    raise TypeError("simulate takes the Run that analyze() or optimize() returned, or a run's folder")


def derive(**options):
    """bipedgen derive for the robot (robot, roles, inertia): {"files": {path: text}, "kernels": [...], ...}."""
    return _core.derive(_options("analyze", options, _ROBOT + ("inertia",)))


def derive_check(folder, **options):
    """bipedgen derive --check (robot, roles, inertia): {"stale", "missing", "differing", "extra"} for the folder."""
    return _core.derive_check(_options("analyze", options, _ROBOT + ("inertia",)), os.fspath(folder))
