"""Bad input raises bipedgen.InputError (a ValueError) with the command's
message and its parts as attributes."""
import math

import numpy as np
import pytest

import bipedgen

PARTS = ("what", "where", "expected", "got", "hint")


def test_input_error_is_a_value_error():
    assert issubclass(bipedgen.InputError, ValueError)


def test_a_missing_robot_file(tmp_path):
    missing = tmp_path / "nope.urdf"
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.load_robot(robot=missing)
    err = e.value
    for p in PARTS:
        assert isinstance(getattr(err, p), str)
    assert str(missing) in err.where
    assert err.what and err.hint
    assert str(err).startswith(err.where + ": " + err.what)


def test_an_option_the_command_refuses_names_it():
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.optimize(solver="snopt")
    assert "--solver" in e.value.what and "snopt" in e.value.got
    assert e.value.where == "bipedgen.optimize()"


def test_an_unknown_keyword_is_refused():
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.analyze(amplitdue=0.1)
    assert "--amplitdue" in e.value.what


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_a_phase_that_is_not_finite_is_refused(value):
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.analyze(phase=value)
    assert "--phase" in e.value.what


def test_a_sway_beyond_the_roll_limits():
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.analyze(quiet=True, amplitude=3.0)
    err = e.value
    assert err.what == "the sway exceeds the roll joints' limits"
    assert err.where == "--amplitude"
    assert err.expected.startswith("th2 within")
    assert err.hint


def test_the_2d_balance_needs_the_flat_floor():
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.optimize(quiet=True, balance="2d")
    assert e.value.where == "--balance 2d"
    assert e.value.expected == "--floor flat"
    assert e.value.got == "--floor recorded"


def test_a_malformed_gait(tmp_path):
    bad = tmp_path / "walk.csv"
    bad.write_text("time,hip_flexion_l\n0,1\n")
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.read_gait(gait=bad)
    assert str(bad) in e.value.where


def test_a_kernel_argument_of_the_wrong_shape():
    q = np.zeros((5, 11))
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.kernels.balance_left(q, q, q)
    assert e.value.where == "bipedgen.kernels.balance_left(q)"
    assert e.value.expected == "shape (12,) or (N, 12) of float64"
    assert e.value.got == "(5, 11)"


def test_kernel_arguments_with_different_sample_counts():
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.kernels.balance_left(np.zeros((5, 12)), np.zeros((4, 12)), np.zeros((5, 12)))
    assert e.value.where == "bipedgen.kernels.balance_left(qd)"


def test_a_kernel_argument_that_is_not_finite():
    q = np.zeros((3, 12))
    q[2, 4] = np.nan
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.kernels.skeleton(q)
    assert e.value.where == "bipedgen.kernels.skeleton(q)[2, 4]"
    assert e.value.got == "nan"


def test_a_sample_outside_the_kernels_domain_is_refused_not_nan():
    params = bipedgen.kernels.default_parameters.copy()
    params[bipedgen.kernels.parameter_names.index("gZ")] = 0.0  # no vertical load to divide by
    q = np.zeros((2, 12))
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.kernels.balance_left(q, q, q, params)
    assert e.value.what == "a sample outside the kernels' valid domain"
    assert e.value.where == "bipedgen.kernels.balance_left: sample 0"
    assert "nan" in e.value.got
    # With the shipped parameters the same samples are inside the domain.
    assert np.all(np.isfinite(bipedgen.kernels.balance_left(q, q, q)))


def test_keywords_a_function_does_not_take_are_type_errors(main_job):
    with pytest.raises(TypeError):
        bipedgen.load_robot(gait="walk.mot")
    with pytest.raises(TypeError):
        bipedgen.read_gait(robot="r.urdf")
    with pytest.raises(TypeError):
        bipedgen.derive(amplitude=0.1)
    with pytest.raises(TypeError):
        bipedgen.analyze(out="somewhere")  # nothing is written: Run.save is the way
    with pytest.raises(TypeError):
        bipedgen.simulate(main_job, gait="walk.mot")


def test_simulate_refuses_options_the_command_refuses(main_job):
    with pytest.raises(bipedgen.InputError) as e:
        bipedgen.simulate(main_job, fall_tilt=95)
    assert "--fall-tilt" in e.value.what
    with pytest.raises(bipedgen.InputError):
        bipedgen.simulate(main_job, timestep=-1e-4)
