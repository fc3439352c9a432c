"""The axisymmetric BEM (railbeam.noise.bem_axi) against closed forms on a sphere.

A sphere of radius a whose normal velocity is the spherical harmonic P_l^m(cos theta) cos(m phi)
radiates with the exact efficiency sigma_l = 1 / ((k a)^2 |h_l'(k a)|^2) (Morse & Ingard 1968,
sec. 7.2; ``sphere_efficiency``) and the far-field pattern |P_l^m(cos theta)|^2 (times the phi
average of cos^2).
"""

from __future__ import annotations

import numpy as np
import pytest
from _ring_source import ring_source_field
from scipy.optimize import minimize_scalar
from scipy.special import lpmv

from railbeam.noise import bem_axi as B
from railbeam.noise.radiation import C_AIR, RHO_AIR
from railbeam.noise.wheel_radiation import sphere_efficiency

KA = np.array([0.1, 0.3, 1.0, 2.0, 4.0, 7.0, 10.0])


def sphere(n_el: int, a: float = 1.0) -> B.AxiElements:
    """A sphere's generator from the south to the north pole (n_el equal chords)."""
    t = np.linspace(-np.pi / 2, np.pi / 2, n_el + 1)
    v = np.c_[a * np.cos(t), a * np.sin(t)]
    v[[0, -1], 0] = 0.0
    return B.polyline_elements(v, 10.0 * a)


def harmonic(el: B.AxiElements, ell: int, m: int) -> np.ndarray:
    mid = el.midpoint
    return np.asarray(lpmv(m, ell, mid[:, 1] / np.hypot(*mid.T)))


def sigma_errors(n_el: int, ell: int, m: int, ka: np.ndarray, chief: bool = True) -> np.ndarray:
    el = sphere(n_el)
    v = harmonic(el, ell, m)
    cp = B.default_chief_points(el) if chief else None
    sig = np.array([B.radiation_efficiency(el, B.solve_surface_pressure(el, v, k, m, cp), v, m)
                    for k in ka])
    return np.asarray(sig / sphere_efficiency(ell, ka) - 1)


@pytest.mark.parametrize(("ell", "m", "n_el"), [(0, 0, 64), (1, 0, 64), (1, 1, 64), (2, 2, 64),
                                                (3, 1, 128)])
def test_sphere_harmonic_efficiency_within_1_percent(ell: int, m: int, n_el: int) -> None:
    err = sigma_errors(n_el, ell, m, KA)
    assert np.max(np.abs(err)) < 0.01, (ell, m, err)


def test_mesh_convergence() -> None:
    """The error falls with the number of elements (second order: about 4x per doubling)."""
    errs = [np.max(np.abs(sigma_errors(n, 2, 2, np.array([1.0, 4.0])))) for n in (16, 32, 64)]
    assert errs[0] > 3 * errs[1] > 9 * errs[2], errs


@pytest.mark.parametrize(("ell", "m", "ka"), [(0, 0, np.pi), (1, 1, 4.493409457909064)])
def test_interior_resonance_needs_chief(ell: int, m: int, ka: float) -> None:
    """At the first interior Dirichlet eigenvalue (j_l(ka) = 0) the plain formulation fails."""
    plain = sigma_errors(64, ell, m, np.array([ka]), chief=False)[0]
    chief = sigma_errors(64, ell, m, np.array([ka]), chief=True)[0]
    assert abs(plain) > 0.10, plain
    assert abs(chief) < 0.01, chief


@pytest.mark.parametrize(("ell", "m", "shape"), [(1, 0, np.cos), (1, 1, np.sin)])
def test_far_field_pattern_and_power(ell: int, m: int, shape) -> None:
    """(1,0) radiates as cos^2 theta, (1,1) as sin^2 theta; the far-field power = surface power."""
    el = sphere(64)
    v = harmonic(el, ell, m)
    th = np.linspace(0.0, np.pi, 181)
    for ka in (0.5, 3.0):
        p = B.solve_surface_pressure(el, v, ka, m, B.default_chief_points(el))
        pat = B.far_field_pattern(el, p, v, ka, m, th)
        ref = shape(th) ** 2
        assert np.max(np.abs(pat / pat.max() - ref / ref.max())) < 0.01
        w_far = np.pi / (RHO_AIR * C_AIR) * np.trapezoid(pat * np.sin(th), th)
        assert w_far == pytest.approx(float(B.radiated_power(el, p, v, m)), rel=0.01)


def test_absolute_pulsating_sphere_pressure() -> None:
    """The surface pressure itself: rho c (-i ka) / (1 - i ka) for a unit velocity (exp(-iwt))."""
    el = sphere(64)
    ka = 2.0
    p = B.solve_surface_pressure(el, np.ones(len(el)), ka, 0, B.default_chief_points(el))
    exact = RHO_AIR * C_AIR * (-1j * ka) / (1 - 1j * ka)
    assert np.max(np.abs(p / exact - 1)) < 0.005


def test_torus_interior_resonance_needs_chief() -> None:
    """A closed generator off the axis (a torus, tube radius 0.1 m about r = 0.3 m) driven by a
    ring source inside it: at the first interior Dirichlet eigenvalue of order 0 (found as the
    minimum of the plain matrix's smallest singular value, near j_01 / 0.1 = 24.05 rad/m) the
    plain formulation fails and CHIEF recovers the source's field; away from it both agree."""
    t = np.linspace(0, 2 * np.pi, 65)[:-1]
    el = B.polyline_elements(np.c_[0.3 + 0.1 * np.cos(t), 0.1 * np.sin(t)], 1.0, closed=True)

    def smallest_singular_value(k: float) -> float:
        d = B.operators(el, k, [0])[0].D
        return float(np.linalg.svd(0.5 * np.eye(len(el)) - d, compute_uv=False)[-1])

    k_star = minimize_scalar(smallest_singular_value, bracket=(23.5, 24.0, 24.5), tol=1e-6).x
    assert 23.5 < k_star < 24.5
    cp = B.default_chief_points(el, 8)
    for k, plain_bad in ((k_star, True), (20.0, False)):
        p_ex, q = ring_source_field(el.midpoint, el.normal, k, 0, (0.32, 0.03))
        vn = q / (1j * k * RHO_AIR * C_AIR)
        errs = [np.linalg.norm(B.solve_surface_pressure(el, vn, k, 0, c) - p_ex)
                / np.linalg.norm(p_ex) for c in (None, cp)]
        assert errs[1] < 0.005, (k, errs)
        assert (errs[0] > 0.5) if plain_bad else (errs[0] < 0.005), (k, errs)


def test_bad_input_named() -> None:
    with pytest.raises(ValueError, match="counter-clockwise"):
        B.polyline_elements([[0, 1], [1, 0], [0, -1]], 0.1)
    with pytest.raises(ValueError, match="axis"):
        B.polyline_elements([[0.1, -1], [1, 0], [0, 1]], 0.1)
    el = sphere(8)
    with pytest.raises(ValueError, match="vn"):
        B.solve_surface_pressure(el, np.ones(3), 1.0, 0)
    with pytest.raises(ValueError, match="k must"):
        B.ring_operators(el.midpoint, el, -1.0, [0])
