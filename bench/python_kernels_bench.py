"""The Python kernels' cost per sample against the array's length.

    PYTHONPATH=build/python python3 bench/python_kernels_bench.py [reps]

For each kernel and N (1,000 to 1,000,000 samples: a recording's length), the
median over reps of the thread's CPU time of one call on (N, k) arrays, in ns
per sample. The states are kernel_bench's (q within +-0.4 rad, qd +-2 rad/s,
the default parameters) with qdd within +-1 rad/s^2, the reactions within
+-20 N and the contact points within +-0.1 m, all inside the kernels' domain.
"""
import sys
import time

import numpy as np

import bipedgen

reps = int(sys.argv[1]) if len(sys.argv) > 1 else 7
k = bipedgen.kernels
params = k.default_parameters
rng = np.random.default_rng(42)


def state(n):
    return (rng.uniform(-0.4, 0.4, (n, 12)), rng.uniform(-2, 2, (n, 12)), rng.uniform(-1, 1, (n, 12)))


def calls(n):
    q, qd, qdd = state(n)
    reactions = rng.uniform(-20, 20, (n, 6))
    contacts = rng.uniform(-0.1, 0.1, (n, 6))
    return {
        "balance_left": lambda: k.balance_left(q, qd, qdd, params),
        "zmp_sensitivity_left": lambda: k.zmp_sensitivity_left(q, qd, qdd, params),
        "joint_torques_left": lambda: k.joint_torques_left(q, qd, qdd, reactions, contacts, params),
        "skeleton": lambda: k.skeleton(q, params),
        "leg_kinematics": lambda: k.leg_kinematics(q, params),
    }


print(f"{'kernel':22} {'N':>8} {'cpu ns/sample':>14}")
for n in (1000, 10000, 100000, 1000000):
    for name, call in calls(n).items():
        if name == "zmp_sensitivity_left" and n > 100000:
            continue  # 320 outputs x 1e6 samples: 2.6 GB
        times = []
        for _ in range(reps):
            t0 = time.thread_time_ns()
            call()
            times.append(time.thread_time_ns() - t0)
        print(f"{name:22} {n:>8} {sorted(times)[len(times) // 2] / n:>14.1f}")
