"""derive: the generated files for the shipped robot are generated/'s."""
import os

import bipedgen
from conftest import source_dir


def test_derive_gives_generated_byte_for_byte():
    d = bipedgen.derive()
    folder = os.path.join(source_dir(), "generated")
    assert sorted(d["files"]) == sorted(os.listdir(folder))
    for name, text in d["files"].items():
        with open(os.path.join(folder, name), encoding="utf-8", newline="") as f:
            assert f.read() == text, name
    assert {k["name"] for k in d["kernels"]} >= {"BalanceLeft", "Skeleton"}


def test_derive_check_finds_a_changed_file(tmp_path):
    folder = os.path.join(source_dir(), "generated")
    assert not bipedgen.derive_check(folder)["stale"]
    for name in os.listdir(folder):
        (tmp_path / name).write_bytes(open(os.path.join(folder, name), "rb").read())
    (tmp_path / "skeleton.cc").write_text("// edited\n")
    r = bipedgen.derive_check(tmp_path)
    assert r["stale"] and r["differing"] == ["skeleton.cc"]


def test_derive_with_rigid_segments():
    igus = os.path.join(source_dir(), "robots", "igus_op.urdf")
    point, rigid = bipedgen.derive(robot=igus), bipedgen.derive(robot=igus, inertia="rigid")
    assert sorted(point["files"]) == sorted(rigid["files"])
    assert "--inertia rigid" in rigid["files"]["biped_kernels.h"]
    assert "--inertia rigid" not in point["files"]["biped_kernels.h"]
    assert rigid["files"]["balance_left.cc"] != point["files"]["balance_left.cc"]
    # The shipped robot has no tensors: rigid bodies are its point masses.
    assert bipedgen.derive(inertia="rigid")["files"] == bipedgen.derive()["files"]
