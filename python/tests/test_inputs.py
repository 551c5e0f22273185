"""load_robot, read_gait and plan: the readers and the planner the command uses."""
import filecmp
import os

import numpy as np
import pytest

import bipedgen
from conftest import source_dir


def test_load_robot_summarises_the_robot_as_inputs_json_does(main_job):
    robot = bipedgen.load_robot()
    assert robot == main_job.inputs_json["robot"]
    assert set(robot["legs"]) == {"left", "right"}


def test_read_gait_gives_the_recording_as_arrays_without_copies(main_job):
    gait = bipedgen.read_gait()
    assert gait.format == "opensim"
    assert gait.summary == main_job.inputs_json["gait"]
    n = len(gait.time)
    for name in bipedgen.Gait._ARRAYS:
        a = getattr(gait, name)
        assert a.dtype == np.float64 and a.shape == (n,)
        assert not a.flags.writeable and not a.flags.owndata  # a view of the reader's vector
    assert np.all(np.diff(gait.time) > 0)


def test_read_gait_takes_the_readers_options(tmp_path):
    auto = bipedgen.read_gait()
    # The shipped recording uses Gait2392's convention; forcing the other is refused by the plan only,
    # but the reader records how the convention was decided.
    forced = bipedgen.read_gait(knee_sign="negative")
    assert np.array_equal(forced.knee_angle_left, auto.knee_angle_left)
    assert forced.summary["knee_convention"] != auto.summary["knee_convention"]


def test_plan_gives_the_sample_times_windows_and_parameters():
    p = bipedgen.plan(oversample=2, floor="flat")
    assert p.t.dtype == np.float64 and p.t.ndim == 1 and np.all(np.diff(p.t) > 0)
    assert p.params.shape == (len(bipedgen.kernels.parameter_names),)
    assert len(p.joint_names) == 12
    assert p.double_support_windows and all(w["t_begin_s"] < w["t_end_s"] for w in p.double_support_windows)
    once = bipedgen.plan()
    assert len(p.t) > len(once.t)  # oversampled
    # The shipped robot from the data folder beside the extension (a copy of the source tree's).
    assert p.urdf_path.endswith(os.path.join("share", "bipedgen", "robots", "trojnacki2011.urdf"))
    assert filecmp.cmp(p.urdf_path, os.path.join(source_dir(), "robots", "trojnacki2011.urdf"), shallow=False)
