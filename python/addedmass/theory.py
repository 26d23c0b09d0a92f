"""C_AM of a body in a granular velocity field (theory/ of the toolkit).

Symbols as in the paper: D the body's diameter, d the grains', lambda the flow's decay
length, alpha = lambda / D; dim 2 is the paper's cylinder (a disk in a layer), 3 a sphere.
Every function validates its input in the C++ library and raises ValueError naming the
parameter.
"""
import numpy as np

from ._core import theory as _t
from ._names import speaks_python

__all__ = ["cam", "integrate_cam", "invert", "steady_drag", "unsteady_force", "criteria", "alpha_of"]

ALPHA0, ALPHA1 = 0.25, 2.0  # the paper's lambda/D = 1/4 + 2 d/D (its ref. [8])


def _array_result(value, like):
    out = np.asarray(value, dtype=float)
    return float(out) if np.ndim(like) == 0 else out


@speaks_python({"d-over-D": "d_over_D"})
def alpha_of(d_over_D, alpha0=ALPHA0, alpha1=ALPHA1):
    """alpha = lambda/D under the size-ratio law alpha0 + alpha1 d/D (vectorised)."""
    return _array_result(_t.alpha_of_d_over_D(np.asarray(d_over_D, dtype=float), alpha0, alpha1), d_over_D)


@speaks_python({"d-over-D": "d_over_D"})
def cam(alpha=None, *, d_over_D=None, dim=2, field="exponential", method="auto", tol=1e-10):
    """C_AM of the exponential field: Eq. (1) (dim=2) or its sphere analogue (dim=3).

    Give ``alpha`` (lambda/D) or ``d_over_D`` (then alpha = 1/4 + 2 d/D). NumPy arrays in,
    arrays out. ``method="auto"`` (the default) or "closed_form" evaluates the closed form;
    a quadrature method ("gauss-laguerre", "gsl-qag", "gsl-qagiu", "boost-gauss-kronrod",
    "boost-exp-sinh", the CLI's names) integrates the field instead and returns the value
    only (integrate_cam gives error, evaluations and time).
    ``field="potential"`` gives the potential-flow value (1 in 2D, 1/2 in 3D).
    """
    if field == "potential":
        return integrate_cam("potential", dim=dim, method=method, tol=tol)["cam"]
    if field != "exponential":
        raise ValueError(f"field: must be \"exponential\" or \"potential\" here (integrate_cam takes a callable or a table), got {field!r}")
    if (alpha is None) == (d_over_D is None):
        raise ValueError("alpha: give exactly one of alpha and d_over_D")
    a = alpha if alpha is not None else alpha_of(d_over_D)
    if method in ("auto", "closed_form"):
        return _array_result(_t.cam_exponential(np.asarray(a, dtype=float), dim), a)
    values = [integrate_cam("exponential", alpha=float(x), dim=dim, method=method, tol=tol)["cam"] for x in np.ravel(a)]
    return _array_result(np.reshape(values, np.shape(a)), a)


@speaks_python({"length_over_diameter": "length_over_D"})
def integrate_cam(field, *, dim=2, alpha=None, method="auto", tol=1e-10, length_over_D=0.5,
                  r_over_D=None, A_r=None, A_theta=None, interpolation="steffen", tail="exponential",
                  tail_length_over_D=0.0, tail_exponent=0.0):
    """C_AM = (1/V) * integral of |u/U|^2 outside the body, by quadrature.

    ``field`` is "exponential" (with ``alpha``), "potential", "table" (with arrays
    ``r_over_D``, ``A_r``, ``A_theta`` and the tail beyond the last radius), or a Python
    callable ``f(r_over_D) -> (A_r, A_theta)`` for u/U = A_r cos(theta) e_r + A_theta
    sin(theta) e_theta, with r in units of D (r/D >= 1/2). A callable field is integrated in
    t = (r - R) / l with l = ``length_over_D`` * D: give its decay length for a field that
    lives far from, or very near, the body.

    ``method``: "auto" (the fastest reliable one for the field) or one of the CLI's
    ("gauss-laguerre", "gsl-qag", "gsl-qagiu", "boost-gauss-kronrod", "boost-exp-sinh").
    Returns a dict: cam, error_estimate, evaluations, seconds, method (the one that ran),
    converged, message.
    """
    if callable(field):
        return _t.integrate_callable(field, dim, float(length_over_D), method, float(tol))
    if field == "exponential":
        if alpha is None:
            raise ValueError("alpha: the exponential field needs alpha = lambda/D")
        return _t.integrate_exponential(float(alpha), dim, method, float(tol))
    if field == "potential":
        return _t.integrate_potential(dim, method, float(tol))
    if field == "table":
        if r_over_D is None or A_r is None or A_theta is None:
            raise ValueError("r_over_D: a table needs r_over_D, A_r and A_theta")
        return _t.integrate_table(np.asarray(r_over_D, float).tolist(), np.asarray(A_r, float).tolist(),
                                  np.asarray(A_theta, float).tolist(), dim, interpolation, tail,
                                  float(tail_length_over_D), float(tail_exponent), method, float(tol))
    raise ValueError(f"field: must be a callable, \"exponential\", \"potential\" or \"table\", got {field!r}")


def invert(cam, *, dim=2, alpha0=ALPHA0, alpha1=ALPHA1):
    """alpha (and d/D under the size-ratio law) from a measured C_AM: the keys of
    ``addedmass theory invert --json`` (alphas, d_over_D, branches, minimum, law).
    Raises ValueError below the curve's minimum (no exponential field gives it)."""
    return _t.invert(float(cam), dim, float(alpha0), float(alpha1))


def _layer(grain_diameter, body_diameter, depth, density, gravity):
    return float(grain_diameter), float(body_diameter), float(depth), float(density), float(gravity)


@speaks_python({"drag": "model"})
def steady_drag(speed, *, grain_diameter=1e-3, body_diameter=15e-3, depth=15.5e-3, density=1000.0,
                gravity=10.0, model="sum"):
    """F_S [N] of the paper's drag laws (model: quasistatic, inertial, maximum, sum, linear),
    vectorised over the speed U [m/s]."""
    out = _t.steady_drag(np.asarray(speed, dtype=float), *_layer(grain_diameter, body_diameter, depth, density, gravity), model)
    return _array_result(out, speed)


@speaks_python({"u-initial": "initial_speed", "u-final": "final_speed", "gamma": "acceleration", "t-accel": "ramp_start",
                "t-begin": "t_begin", "t-end": "t_end", "drag": "model"})
def unsteady_force(*, initial_speed=1.0, final_speed=2.0, acceleration=125.0, ramp_start=0.0, cam=0.8,
                   grain_diameter=1e-3, body_diameter=15e-3, depth=15.5e-3, density=1000.0, gravity=10.0,
                   model="sum", t_begin=None, t_end=None, samples=201, lag_time=0.0):
    """F(t) = F_S(U(t)) + C_AM rho V dU/dt over a ramp program, as a pandas DataFrame
    (t_s, U_m_s, dUdt_m_s2, F_S_N, F_AM_N, F_N); its attrs hold F_AM_ramp_estimate_N, what
    the paper's estimator <F>_tau - (F_Si + F_Sf)/2 would give. With lag_time T > 0 [s] the
    added mass is the response of the kernel (C_AM/T) exp(-t/T), as ``theory force --lag-time``."""
    import pandas as pd

    tau = abs(final_speed - initial_speed) / acceleration if acceleration > 0 else 0.0
    t_begin = ramp_start - tau if t_begin is None else t_begin
    t_end = ramp_start + 2 * tau if t_end is None else t_end
    out = _t.unsteady_force(float(initial_speed), float(final_speed), float(acceleration), float(ramp_start),
                            *_layer(grain_diameter, body_diameter, depth, density, gravity), float(cam), model,
                            float(t_begin), float(t_end), int(samples), float(lag_time))
    estimate = out.pop("F_AM_ramp_estimate_N")
    frame = pd.DataFrame(out)
    frame.attrs["F_AM_ramp_estimate_N"] = estimate
    return frame


def criteria(speed, *, cam=0.8, grain_diameter=1e-3, body_diameter=15e-3, depth=15.5e-3, density=1000.0,
             gravity=10.0):
    """The Conclusion's thresholds: the acceleration above which C_AM rho V Gamma beats the
    steady drag, in the regime the speed U is in (the keys of ``theory criteria --json``)."""
    return _t.criteria(float(speed), *_layer(grain_diameter, body_diameter, depth, density, gravity), float(cam))
