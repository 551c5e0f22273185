"""The kernels over arrays: shapes, dtypes, the per-sample kernel's numbers,
and the analysis's."""
import threading
import time

import numpy as np
import pytest

import bipedgen

K = bipedgen.kernels
MOTION = ["balance_left", "balance_right", "zmp_sensitivity_left", "zmp_sensitivity_right"]
POSE = ["skeleton", "leg_kinematics"]
WITH_REACTIONS = ["newton_euler_left", "newton_euler_right", "joint_torques_left", "joint_torques_right"]


def joints(run):
    """q, qd, qdd of every sample, (N, 12) each, from analysis.csv's columns."""
    t = run.analysis_csv
    names = [f"th{leg}{i}" for leg in "LR" for i in range(1, 7)]
    return [np.column_stack([t[f"{n}{unit}"] for n in names]) for unit in ("_rad", "_rad_s", "_rad_s2")]


def call(name, q, qd, qdd, params=None):
    f = getattr(K, name)
    if name in POSE:
        return f(q, params)
    if name in WITH_REACTIONS:
        shape = q.shape[:-1] + (6,)
        return f(q, qd, qdd, np.full(shape, 1.0), np.full(shape, 0.01), params)
    return f(q, qd, qdd, params)


def test_every_kernel_is_bound_with_its_output_names():
    assert sorted(K.output_names) == sorted(MOTION + POSE + WITH_REACTIONS)
    assert K.output_names["balance_left"][0] == "F_L_x" and len(K.output_names["balance_left"]) == 47
    assert len(K.parameter_names) == 15 and K.default_parameters.shape == (15,)


@pytest.mark.parametrize("name", MOTION + POSE + WITH_REACTIONS)
def test_a_batch_is_the_per_sample_kernel_row_by_row(name, main_job):
    q, qd, qdd = joints(main_job)
    n = len(q)
    assert n > 250  # more than one of the binding's blocks of 250 rows
    out = call(name, q, qd, qdd)
    assert out.dtype == np.float64 and out.shape == (n, len(K.output_names[name]))
    assert out.flags.c_contiguous
    for i in (0, 17, 249, 250, 251, n - 1):
        one = call(name, q[i], qd[i], qdd[i])
        assert one.shape == (len(K.output_names[name]),)
        assert np.array_equal(one, out[i])  # bit for bit
    assert np.all(np.isfinite(out))


def test_balance_left_gives_the_analysis_numbers(main_job):
    q, qd, qdd = joints(main_job)
    out = K.balance_left(q, qd, qdd, main_job.plan.params)
    names = K.output_names["balance_left"]
    t = main_job.analysis_csv
    left = t["support_leg_0L_1R"] == 0
    for axis in "xyz":
        assert np.array_equal(out[left, names.index(f"CG_{axis}")], t[f"R_CG_{axis}_m"][left])
    assert np.array_equal(out[:, names.index("F_L_y")], t["R_F_L_y_m"])


def test_parameters_per_sample_and_other_dtypes(main_job):
    q, qd, qdd = (a[:300] for a in joints(main_job))
    p = np.tile(K.default_parameters, (300, 1))
    p[5, 7] *= 2  # a heavier trunk at one sample of the first block of 250 rows and one of the second
    p[280, 7] *= 2
    out = K.balance_left(q, qd, qdd, p)
    same = K.balance_left(q, qd, qdd)
    for i in (5, 280):
        assert not np.array_equal(out[i], same[i])
        assert np.array_equal(out[i], K.balance_left(q[i], qd[i], qdd[i], p[i]))
    assert np.array_equal(np.delete(out, [5, 280], axis=0), np.delete(same, [5, 280], axis=0))
    # float32 and Fortran-ordered input are converted, not refused.
    assert np.array_equal(K.skeleton(np.asfortranarray(q)), K.skeleton(q))
    assert K.skeleton(q.astype(np.float32)).dtype == np.float64


def test_threads_evaluate_at_once_with_the_same_results(main_job):
    q, qd, qdd = (np.tile(a, (20, 1)) for a in joints(main_job))
    expected = K.zmp_sensitivity_left(q, qd, qdd)
    results = [None] * 4

    def work(i):
        results[i] = K.zmp_sensitivity_left(q, qd, qdd)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for r in results:
        assert np.array_equal(r, expected)


def test_the_loop_runs_without_the_gil(main_job):
    # While one thread is inside a long kernel call, this one keeps running
    # Python. With the GIL held through the call, its largest pause is the
    # whole call (seen: 0.15-0.22 s of 0.17-0.23 s); released, a few ms.
    q, qd, qdd = (np.tile(a, (1000, 1)) for a in joints(main_job))  # 211k samples
    span = {}

    def work():
        span["begin"] = time.perf_counter()
        K.balance_left(q, qd, qdd)
        span["end"] = time.perf_counter()

    ticks = []
    th = threading.Thread(target=work)
    th.start()
    while th.is_alive():
        ticks.append(time.perf_counter())
    th.join()
    begin, end = span["begin"], span["end"]
    points = [begin] + [t for t in ticks if begin < t < end] + [end]
    pause = max(b - a for a, b in zip(points, points[1:]))
    assert pause < 0.5 * (end - begin), f"paused {pause:.3f} s of a {end - begin:.3f} s call"
