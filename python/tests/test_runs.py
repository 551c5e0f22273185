"""analyze, optimize (both solvers, both balance modes) and simulate: results,
shapes and dtypes."""
import numpy as np
import pytest

import bipedgen


def test_analyze_returns_the_analysis_files_as_arrays_and_dicts(unbalanced):
    r = unbalanced
    assert r.command == "analyze" and r.amplitude == [0.0] and r.phase == 0.0
    t = r.analysis_csv
    n = len(r.plan.t)
    assert t.array.dtype == np.float64 and t.array.shape == (n, len(t.columns))
    assert t["t_s"].shape == (n,) and np.array_equal(t["t_s"], r.plan.t)
    assert np.shares_memory(t["margin_m"], t.array)  # columns are views, not copies
    assert r.analysis_json["samples"]["count"] == n
    assert set(r.files()) == {"inputs.json", "analysis.csv", "analysis.json"}
    with pytest.raises(AttributeError):
        r.solver_json


def test_analyze_takes_the_sway_and_pipeline_options():
    r = bipedgen.analyze(quiet=True, amplitude=0.15, phase=1.5707963267948966, zmp="eq6", time_scale="fixed",
                         seconds_per_sample=0.08)
    assert r.analysis_json["sway"]["amplitude_rad"] == [0.15]
    assert r.analysis_json["sway"]["zmp_form"] == "eq6_cg_only"
    assert r.analysis_json["time_scale"]["mode"] == "fixed_per_sample"
    smoothed = bipedgen.analyze(quiet=True, amplitude=0.15, smoothing=0.5)
    assert smoothed.inputs_json["pipeline"]["smoothing_target_deg"] == pytest.approx(0.5, abs=1e-12)
    windows = len(r.plan.double_support_windows)
    per_step = bipedgen.analyze(quiet=True, amplitude=[0.1] * windows)
    assert per_step.amplitude == [0.1] * windows


def test_optimize_main_job_arrays(main_job):
    r = main_job
    assert r.command == "optimize"
    m = r.margins_csv
    assert m.columns == ["t_s", "margin_lateral_m", "margin_sagittal_m", "margin_2d_m", "support_leg_0L_1R",
                         "double_support"]
    assert m.array.shape == (len(r.plan.t), 6) and m.array.dtype == np.float64
    assert np.array_equal(m["margin_2d_m"], r.analysis_csv["margin_m"])
    tr = r.trajectory_csv
    assert tr.array.shape == (len(r.plan.t), 25)
    assert r.solver_json["status"] == "solved"
    assert r.trajectory_json["time"] == list(r.plan.t)


@pytest.mark.parametrize("solver", ["ipopt", "nlopt"])
def test_optimize_lateral_with_both_solvers(solver):
    # The paper's problem on a slowed walk (fewer samples, a quick solve).
    r = bipedgen.optimize(quiet=True, solver=solver, time_scale="fixed", seconds_per_sample=0.02)
    assert r.solver_json["status"] == "solved"
    assert r.solver_json["solver"] == solver
    assert r.amplitude[0] > 0


@pytest.mark.parametrize("solver", ["ipopt", "nlopt"])
def test_optimize_2d_with_both_solvers(solver):
    # The main job without its oversampling: half the samples.
    r = bipedgen.optimize(quiet=True, solver=solver, floor="flat", balance="2d")
    assert r.solver_json["status"] == "solved"
    assert r.solver_json["solver"] == solver
    assert "body_offset" in r.analysis_json["sway"]
    assert r.analysis_json["zmp_margin"]["signed"]["min_m"] > 0.005


def test_an_optimization_without_an_answer_raises_not_solved():
    with pytest.raises(bipedgen.NotSolvedError) as e:
        bipedgen.optimize(quiet=True, objective="min-amplitude", margin=0.2, time_scale="fixed",
                          seconds_per_sample=0.02)
    assert e.value.status == "infeasible" and e.value.exit_code == 3
    assert "best found" in str(e.value)


def test_simulate_returns_sim_csv_and_json(main_job_sim, main_job):
    s = main_job_sim
    t = s.sim_csv
    assert t.array.dtype == np.float64 and t.array.shape[1] == len(t.columns)
    assert t.columns[0] == "t_s" and "cop_x_m" in t.columns
    assert s.sim_json["verdict"] in ("stands", "falls")
    with pytest.raises(TypeError):
        bipedgen.simulate(main_job, amplitude=0.1)
    with pytest.raises(TypeError):
        bipedgen.simulate(42)
    soft = bipedgen.simulate(main_job, contact_time_constant=0.005)
    assert soft.sim_json["engine"]["contact_solref"][0] == 0.005
    assert s.sim_json["engine"]["contact_solref"][0] == 0.001
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.simulate("no-such-run-folder")
    assert e.value.where == "no-such-run-folder" and e.value.what == "not a folder"


def test_save_writes_the_files_the_command_writes(main_job, tmp_path):
    main_job.save(tmp_path)
    files = main_job.files()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(files)
    for name, text in files.items():
        assert (tmp_path / name).read_text(encoding="utf-8") == text
