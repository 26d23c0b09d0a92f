"""addedmass.theory against exact values, a second method and the command line."""
import math

import numpy as np
import pytest

from addedmass import theory


def test_eq1_at_a_quarter_is_39_over_32_and_the_sphere_half_of_it():
    assert theory.cam(alpha=0.25) == pytest.approx(39 / 32, rel=1e-15)
    assert theory.cam(alpha=0.25, dim=3) == pytest.approx(39 / 64, rel=1e-15)
    # d/D = 0 is alpha = 1/4 under the paper's law.
    assert theory.cam(d_over_D=0.0) == pytest.approx(39 / 32, rel=1e-15)


def test_cam_is_vectorised_over_alpha_and_keeps_the_shape():
    alpha = np.array([[0.1, 0.25], [1.0, 10.0]])
    out = theory.cam(alpha=alpha)
    assert out.shape == alpha.shape
    a = alpha.ravel()
    assert np.allclose(out.ravel(), (1 - a + 6 * a**2 + 6 * a**3) / (4 * a), rtol=1e-14)


def test_the_quadrature_methods_agree_with_the_closed_form():
    for method in ("gauss-laguerre", "gsl-qag", "boost-exp-sinh"):
        assert theory.cam(alpha=0.4, method=method) == pytest.approx(theory.cam(alpha=0.4), rel=1e-9)


def exponential(alpha):
    # The paper's field in r/D: A_r = exp(-(r - R)/lambda), A_theta = (r/lambda - 1) A_r.
    return lambda r: (math.exp(-(r - 0.5) / alpha), (r / alpha - 1) * math.exp(-(r - 0.5) / alpha))


def test_a_python_field_gives_the_built_in_exponential_fields_value():
    for alpha in (0.25, 0.6, 2.0):
        got = theory.integrate_cam(exponential(alpha), length_over_D=alpha, tol=1e-10)
        assert got["converged"], got["message"]
        assert got["cam"] == pytest.approx(theory.cam(alpha=alpha), rel=1e-9)
        assert got["error_estimate"] <= 1e-9 * got["cam"]
        assert got["evaluations"] > 0 and got["seconds"] >= 0


def test_potential_flow_is_one_in_2d_and_a_half_for_a_sphere():
    assert theory.integrate_cam("potential", dim=2)["cam"] == pytest.approx(1.0, rel=1e-9)
    assert theory.cam(field="potential", dim=3) == pytest.approx(0.5, rel=1e-9)


def test_a_tabulated_field_from_arrays_approaches_the_exponential():
    r = np.linspace(0.5, 4.0, 400)
    a_r, a_theta = np.vectorize(exponential(0.25))(r)
    got = theory.integrate_cam("table", r_over_D=r, A_r=a_r, A_theta=a_theta, tail="exponential", tail_length_over_D=0.25)
    assert got["cam"] == pytest.approx(39 / 32, rel=1e-4)


def test_the_inverse_has_two_branches_that_map_back():
    out = theory.invert(2.0)
    assert out["branches"] == ["small-alpha", "large-alpha"]
    for a in out["alphas"]:
        assert theory.cam(alpha=a) == pytest.approx(2.0, rel=1e-12)
    assert out["alphas"][0] < out["minimum"]["alpha"] < out["alphas"][1]
    # The paper's 0.8 lies below the 2D minimum (~1.165): no exponential field gives it.
    with pytest.raises(ValueError, match="minimum"):
        theory.invert(0.8)


def test_the_inverse_matches_the_command_line(cli):
    assert theory.invert(1.5, dim=3) == cli("theory", "invert", "--cam", "1.5", "--dim", "3", "--json")


def test_the_criteria_and_the_drag_match_the_command_line(cli):
    got = theory.criteria(0.5, cam=0.8)
    assert got == cli("theory", "criteria", "--speed", "0.5", "--cam", "0.8", "--json")
    drag = theory.steady_drag(np.array([0.1, 0.5, 3.0]))
    assert drag.shape == (3,) and np.all(np.diff(drag) > 0)


def test_the_unsteady_force_carries_the_added_mass_on_the_ramp():
    f = theory.unsteady_force(acceleration=100.0, ramp_start=0.02, cam=0.8, model="linear", samples=101)
    assert list(f.columns) == ["t_s", "U_m_s", "dUdt_m_s2", "F_S_N", "F_AM_N", "F_N"]
    on_ramp = f[f.dUdt_m_s2 > 0]
    rho_v = 1000.0 * theory._t.displaced_volume(1e-3, 15e-3)
    assert np.allclose(on_ramp.F_AM_N, 0.8 * rho_v * 100.0, rtol=1e-12)
    # For the linear law the paper's estimator sees exactly C_AM rho V Gamma.
    assert f.attrs["F_AM_ramp_estimate_N"] == pytest.approx(0.8 * rho_v * 100.0, rel=1e-9)


def test_a_lagged_response_leaves_the_papers_estimator_its_fraction():
    tau, lag = 0.01, 1e-3  # Gamma = 100 m/s^2 from 1 to 2 m/s
    f = theory.unsteady_force(acceleration=100.0, ramp_start=0.02, cam=0.8, model="linear", samples=301, lag_time=lag)
    rho_v = 1000.0 * theory._t.displaced_volume(1e-3, 15e-3)
    fraction = 1.0 - (lag / tau) * (1.0 - np.exp(-tau / lag))
    assert f.attrs["F_AM_ramp_estimate_N"] == pytest.approx(fraction * 0.8 * rho_v * 100.0, rel=1e-9)
    # On the ramp the response rises as 1 - exp(-(t - t_a)/T); after it, it relaxes.
    on_ramp = f[(f.t_s > 0.02) & (f.t_s < 0.03)]
    assert np.allclose(on_ramp.F_AM_N, 0.8 * rho_v * 100.0 * -np.expm1(-(on_ramp.t_s - 0.02) / lag), rtol=1e-9)
    after = f[f.t_s > 0.03]
    assert (after.F_AM_N > 0).all() and after.F_AM_N.is_monotonic_decreasing


@pytest.mark.parametrize("call, parameter", [
    (lambda: theory.unsteady_force(lag_time=-1e-3), "lag_time"),
    (lambda: theory.cam(alpha=-1.0), "alpha"),
    (lambda: theory.cam(alpha=float("nan")), "alpha"),
    (lambda: theory.cam(alpha=0.3, dim=4), "dim"),
    (lambda: theory.cam(), "alpha"),
    (lambda: theory.cam(d_over_D=-0.1), "d_over_D"),
    (lambda: theory.alpha_of(-0.1), "d_over_D"),
    (lambda: theory.integrate_cam("exponential", alpha=0.3, method="simpson"), "method"),
    (lambda: theory.integrate_cam("exponential", alpha=0.3, tol=-1), "tol"),
    (lambda: theory.integrate_cam(exponential(0.3), length_over_D=0.0), "length_over_D"),
    (lambda: theory.integrate_cam("table", r_over_D=[0.4, 1.0], A_r=[1, 0], A_theta=[1, 0]), "r_over_D"),
    (lambda: theory.steady_drag(0.5, depth=-1.0), "depth"),
    (lambda: theory.steady_drag(0.5, model="cubic"), "model"),
    (lambda: theory.invert(float("inf")), "cam"),
    (lambda: theory.unsteady_force(initial_speed=1.0, final_speed=1.0), "final_speed"),
    (lambda: theory.unsteady_force(acceleration=-1.0), "acceleration"),
    (lambda: theory.unsteady_force(t_begin=1.0, t_end=0.0), "t_end"),
    (lambda: theory.criteria(-1.0), "speed"),
])
def test_bad_input_raises_value_error_naming_the_parameter(call, parameter):
    # The message starts with the Python parameter's own name, as the caller wrote it.
    with pytest.raises(ValueError, match=f"^{parameter}: "):
        call()


def test_an_exception_in_a_python_field_reaches_the_caller():
    def broken(r):
        raise ZeroDivisionError("inside the field")

    with pytest.raises(ZeroDivisionError, match="inside the field"):
        theory.integrate_cam(broken)
