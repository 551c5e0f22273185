"""The module gives the bipedgen command's numbers for the main job: the same
files byte for byte where they are deterministic, the same values elsewhere."""
import json
import subprocess

import numpy as np

import bipedgen
from conftest import bipedgen_exe

def without(value, keys):
    """value without the keys at any depth: the wall-clock times, which differ between any two runs."""
    if isinstance(value, dict):
        return {k: without(v, keys) for k, v in value.items() if k not in keys}
    if isinstance(value, list):
        return [without(v, keys) for v in value]
    return value


SOLVER_TIMES = {"time_s"}  # solver.json: the solve's, each start's (never a sample time)
SIM_TIMES = {"wall_s", "simulated_per_wall_second"}  # sim.json's engine timing


def read(folder, name):
    return (folder / name).read_text(encoding="utf-8")


def test_the_deterministic_files_are_the_commands_byte_for_byte(main_job, cli_main_job):
    files = main_job.files()
    assert set(files) == {"inputs.json", "trajectory.csv", "trajectory.json", "margins.csv", "solver.json",
                          "analysis.csv", "analysis.json"}
    for name in ["inputs.json", "trajectory.csv", "trajectory.json", "margins.csv", "analysis.csv", "analysis.json"]:
        assert files[name] == read(cli_main_job, name), name


def test_the_solver_report_is_the_commands_but_for_its_times(main_job, cli_main_job):
    cli = json.loads(read(cli_main_job, "solver.json"))
    assert without(main_job.solver_json, SOLVER_TIMES) == without(cli, SOLVER_TIMES)
    assert main_job.solver_json["status"] == cli["status"] == "solved"


def test_the_analysis_array_holds_the_csvs_numbers_exactly(main_job, cli_main_job):
    text = read(cli_main_job, "analysis.csv")
    header = text.partition("\n")[0].split(",")
    cli = np.loadtxt(cli_main_job / "analysis.csv", delimiter=",", skiprows=1)
    table = main_job.analysis_csv
    assert table.columns == header
    assert table.array.shape == cli.shape
    assert np.array_equal(table.array, cli)
    for i, name in enumerate(header):
        assert np.array_equal(table[name], cli[:, i]), name


def test_the_simulation_is_the_commands_but_for_its_times(main_job_sim, cli_main_job):
    assert main_job_sim.files()["sim.csv"] == read(cli_main_job, "sim.csv")
    cli = json.loads(read(cli_main_job, "sim.json"))
    assert without(main_job_sim.sim_json, SIM_TIMES) == without(cli, SIM_TIMES)
    assert main_job_sim.stands == (cli["verdict"] == "stands")


def test_simulating_the_commands_folder_gives_the_commands_simulation(main_job_sim, cli_main_job, tmp_path):
    # The command's run folder, simulated from Python (simulate --from), and the
    # Python run saved and simulated by the command: both as the command's own.
    from_folder = bipedgen.simulate(cli_main_job)
    assert from_folder.files()["sim.csv"] == read(cli_main_job, "sim.csv")
    assert from_folder.run.files()["analysis.csv"] == read(cli_main_job, "analysis.csv")
    main_job_sim.run.save(tmp_path)
    subprocess.run([bipedgen_exe(), "simulate", "-q", "--from", str(tmp_path)], check=True)
    assert read(tmp_path, "sim.csv") == read(cli_main_job, "sim.csv")


def test_the_main_job_balances_and_stands(main_job, main_job_sim):
    # The verdicts docs/optimize.md and docs/simulate.md record for the main job.
    assert main_job.analysis_json["zmp_margin"]["signed"]["min_m"] > 0.005
    assert main_job_sim.stands
    assert main_job_sim.sim_json["verdict"] == "stands"


def test_the_verdict_checks_fail_on_a_walk_that_should_fail(unbalanced):
    # The same checks as above on the recorded walk without sway: no margin,
    # and it falls in MuJoCo.
    assert not unbalanced.analysis_json["zmp_margin"]["signed"]["min_m"] > 0.005
    sim = bipedgen.simulate(unbalanced)
    assert not sim.stands
    assert sim.sim_json["verdict"] == "falls"
    assert sim.sim_json["fall"]["time_s"] > 0


def test_the_default_analysis_is_the_commands_byte_for_byte(tmp_path):
    subprocess.run([bipedgen_exe(), "analyze", "-q", "--out", str(tmp_path)], check=True)
    files = bipedgen.analyze(quiet=True).files()
    assert sorted(files) == sorted(p.name for p in tmp_path.iterdir())
    for name, text in files.items():
        assert text == read(tmp_path, name), name


def test_the_comparison_fails_on_a_run_that_differs(main_job, cli_main_job):
    # The same checks against another run (without the oversampling) must fail.
    other = bipedgen.optimize(quiet=True, floor="flat", balance="2d")
    files = other.files()
    for name in ["analysis.csv", "analysis.json", "margins.csv", "inputs.json"]:
        assert files[name] != read(cli_main_job, name), name
    cli = json.loads(read(cli_main_job, "solver.json"))
    assert without(other.solver_json, SOLVER_TIMES) != without(cli, SOLVER_TIMES)
