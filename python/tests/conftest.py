"""One main job per test session, from Python and from the bipedgen command."""
import os
import subprocess

import pytest

import bipedgen

# The main job (scripts/run): a flat floor, the 2-D balance, two samples per recorded one.
MAIN_JOB = dict(floor="flat", balance="2d", oversample=2)
MAIN_JOB_ARGS = ["--floor", "flat", "--balance", "2d", "--oversample", "2"]


def bipedgen_exe():
    return os.environ.get("BIPEDGEN_EXE", "bipedgen")


def source_dir():
    return os.environ.get("BIPEDGEN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


@pytest.fixture(scope="session")
def main_job():
    return bipedgen.optimize(quiet=True, **MAIN_JOB)


@pytest.fixture(scope="session")
def main_job_sim(main_job):
    return bipedgen.simulate(main_job)


@pytest.fixture(scope="session")
def cli_main_job(tmp_path_factory):
    """The folder bipedgen optimize and simulate wrote for the main job."""
    out = tmp_path_factory.mktemp("cli_main_job")
    exe = bipedgen_exe()
    subprocess.run([exe, "optimize", "-q", *MAIN_JOB_ARGS, "--out", str(out)], check=True)
    subprocess.run([exe, "simulate", "-q", "--from", str(out)], check=True)
    return out


@pytest.fixture(scope="session")
def unbalanced():
    """The recorded walk without any sway: the lateral ZMP leaves the foot."""
    return bipedgen.analyze(quiet=True, amplitude=0.0)
