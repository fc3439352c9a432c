"""The 2D BEM of the rail's radiation (railbeam.noise.bem2d, railbeam.noise.rail_radiation).

Every check against an independent result: the oscillating cylinder's exact field (Hankel
functions), mesh refinement, the interior resonance at a zero of J_1, the half-space Green's
function against a free-field BEM of body + mirror image (meshed separately) and against the
point-dipole and line-monopole limits, the surface power against the far-field intensity, the
cache against a fresh solve.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import h1vp, hankel1, jn_zeros, jv

from railbeam.noise import bem2d
from railbeam.noise.radiation import C_AIR, RHO_AIR, cylinder_efficiency
from railbeam.noise.rail_radiation import (
    load_cache,
    outline_vertices_m,
    rail_mesh,
    rail_power_per_m_at,
    rail_radiated_power_per_m,
    rail_radiation,
    rail_radiation_efficiency,
)

A = 0.1  # circle radius [m]


def _circle(radius: float = A, n: int = 180, centre: tuple[float, float] = (0.0, 0.0)
            ) -> np.ndarray:
    t = 2 * np.pi * np.arange(n) / n
    return np.c_[centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)]


def _exact_cylinder_sigma(ka: np.ndarray) -> np.ndarray:
    """sigma of the transversely oscillating cylinder from its exact field.

    p = B H1(k r) cos(theta), dp/dr = i omega rho U cos(theta) at r = a (exp(-i omega t)), so
    W' = (1/2) Re int p (U cos)^* a dtheta = (pi a / 2) Re(B H1(ka)) U, and the reference
    rho c int <v_n^2> ds = rho c pi a U^2 / 2.
    """
    k = ka / A
    omega = k * C_AIR
    b = 1j * omega * RHO_AIR / (k * h1vp(1, ka))        # U = 1
    w = 0.5 * np.pi * A * np.real(b * hankel1(1, ka))
    return np.asarray(w / (RHO_AIR * C_AIR * np.pi * A / 2))


def test_circle_against_closed_form_and_n8() -> None:
    ka = np.geomspace(0.05, 20.0, 14)
    f = ka / A * C_AIR / (2 * np.pi)
    exact = _exact_cylinder_sigma(ka)
    np.testing.assert_allclose(cylinder_efficiency(ka), exact, rtol=1e-10)  # N8 is that field
    r = rail_radiation(_circle(), f)
    for sigma in (r.sigma_vertical, r.sigma_lateral):
        rel = np.abs(sigma / exact - 1)
        assert rel.max() <= 0.01, rel
    # absolute: the power per (m/s)^2 is eq. (N9)'s rho c pi a sigma
    np.testing.assert_allclose(r.power_vertical_w_per_m, RHO_AIR * C_AIR * np.pi * A * exact,
                               rtol=0.01)


def test_mesh_convergence_60e1() -> None:
    """Halving the element size (and the arcs' chord angle) changes sigma by < 1 %, rate ~ 2."""
    f = np.array([250.0, 1000.0, 2000.0])
    s = []
    for r in (1, 2, 4):
        x = rail_radiation("60E1", f, elements_per_wavelength=12 * r, max_element_m=0.01 / r,
                           max_angle_deg=10 / r)
        s.append(np.r_[x.sigma_vertical, x.sigma_lateral])
    d1 = np.abs(s[0] / s[1] - 1)
    d2 = np.abs(s[1] / s[2] - 1)
    assert d1.max() < 0.01, d1           # default mesh vs half the size
    assert d2.max() < 0.004, d2          # the next halving
    rate = np.log2(d1.sum() / d2.sum())
    assert 1.4 < rate < 3.0, rate        # constant elements: second order


def test_interior_resonance_circle() -> None:
    """At k a = j_{1,1} the plain collocation fails; with CHIEF points it stays within 1 %."""
    ka = jn_zeros(1, 1)[0]
    k = ka / A
    el = bem2d.circle_elements(A, 128)
    vn = el.normal[:, 1]
    q = 1j * k * C_AIR * RHO_AIR * vn
    ref = RHO_AIR * C_AIR * 0.5 * np.sum(vn**2 * el.length)
    exact = _exact_cylinder_sigma(np.array(ka))
    plain = bem2d.surface_power(el, bem2d.solve_pressure(el, q, k), vn) / ref
    cp = bem2d.chief_points(_circle(), 12)
    chief = bem2d.surface_power(el, bem2d.solve_pressure(el, q, k, chief_points=cp), vn) / ref
    assert abs(plain / exact - 1) > 0.05
    assert abs(chief / exact - 1) < 0.01
    # away from the resonance the two agree
    k2 = 3.0 / A
    q2 = 1j * k2 * C_AIR * RHO_AIR * vn
    p0, p1 = bem2d.solve_pressure(el, q2, k2), bem2d.solve_pressure(el, q2, k2, chief_points=cp)
    np.testing.assert_allclose(p1, p0, rtol=1e-3)


def _two_body_sigma(exposed: bem2d.Elements, mirror: bem2d.Elements, k: float,
                    e: np.ndarray, cp: np.ndarray) -> float:
    """Free-field BEM of the body and its mirror image (velocity mirrored), the body's sigma."""
    both = exposed.joined(mirror)
    emir = e * np.array([1.0, -1.0])
    vn = np.r_[exposed.normal @ e, mirror.normal @ emir]
    p = bem2d.solve_pressure(both, 1j * k * C_AIR * RHO_AIR * vn, k, chief_points=cp)
    n = len(exposed)
    w = bem2d.surface_power(exposed, p[:n], vn[:n])
    return float(w / (RHO_AIR * C_AIR * 0.5 * np.sum(vn[:n] ** 2 * exposed.length)))


@pytest.mark.parametrize("freq_hz", [300.0, 2000.0])
def test_half_space_against_two_bodies_gap(freq_hz: float) -> None:
    """60E1 10 mm above the plane: image Green's function = body + mirror body in free field."""
    v = outline_vertices_m("60E1")
    gap = -0.01
    r = rail_radiation(v, [freq_hz], "reflecting", ground_height_m=gap)
    el = rail_mesh(v, freq_hz, "none")
    vm = np.c_[v[::-1, 0], 2 * gap - v[::-1, 1]]          # the mirrored outline, ccw
    mirror = rail_mesh(vm, freq_hz, "none")
    cp = np.vstack([bem2d.chief_points(v, 16), bem2d.chief_points(vm, 16)])
    k = 2 * np.pi * freq_hz / C_AIR
    for e, sig in ((np.array([0.0, 1.0]), r.sigma_vertical[0]),
                   (np.array([1.0, 0.0]), r.sigma_lateral[0])):
        assert _two_body_sigma(el, mirror, k, e, cp) == pytest.approx(sig, rel=2e-3)


def test_half_space_against_union_body_on_plane() -> None:
    """Foot on the plane: the exposed outline and its mirror form one closed body."""
    v = outline_vertices_m("60E1")
    f = 800.0
    r = rail_radiation(v, [f], "reflecting")
    exposed = rail_mesh(v, f, "reflecting", 0.0)
    mirror = exposed.mirrored(0.0)
    # independent check of the mirror: it closes the outline (no net normal integral)
    both = exposed.joined(mirror)
    assert np.abs(both.normal.T @ both.length).max() < 1e-12
    k = 2 * np.pi * f / C_AIR
    cp = bem2d.chief_points(np.vstack([v, v[::-1] * [1, -1]]), 24)
    for e, sig in ((np.array([0.0, 1.0]), r.sigma_vertical[0]),
                   (np.array([1.0, 0.0]), r.sigma_lateral[0])):
        assert _two_body_sigma(exposed, mirror, k, e, cp) == pytest.approx(sig, rel=2e-3)


def test_ground_limits_small_cylinder_far_above_plane() -> None:
    """A 5 mm cylinder 0.1 m above the plane radiates as a point dipole and its image.

    Half-space power / free power: 1 + J0(kd) + J2(kd) laterally (dipoles in phase) and
    1 - J0(kd) + J2(kd) vertically (in antiphase), d = 2 h: 2 and 0 at low kd, 1 at high kd.
    """
    h, kd = 0.1, np.array([0.3, 1.0, 3.0, 10.0])
    f = kd / (2 * h) * C_AIR / (2 * np.pi)
    circ = _circle(0.005, 90, (0.0, h))
    g = rail_radiation(circ, f, "reflecting", ground_height_m=-(h - 0.005))  # plane at y = 0
    fr = rail_radiation(circ, f)
    np.testing.assert_allclose(g.sigma_lateral / fr.sigma_lateral,
                               1 + jv(0, kd) + jv(2, kd), rtol=0.01)
    np.testing.assert_allclose(g.sigma_vertical / fr.sigma_vertical,
                               1 - jv(0, kd) + jv(2, kd), rtol=0.01)


def test_ground_low_frequency_monopole_60e1() -> None:
    """Foot on the plane, vertical: a line monopole of volume velocity U w on the plane.

    W' = rho omega |U w|^2 / 4 (the free line monopole's rho omega |Q|^2 / 8, doubled by the
    plane), so sigma_v -> k w^2 / (2 int n_y^2 ds), w the foot's underside (146 mm).
    """
    v = outline_vertices_m("60E1")
    for f, tol in ((10.0, 0.003), (20.0, 0.006)):
        el = rail_mesh(v, f, "reflecting", 0.0)
        w = float(np.sum(el.normal[:, 1] * el.length))
        assert w == pytest.approx(0.146, rel=1e-9)
        k = 2 * np.pi * f / C_AIR
        limit = k * w**2 / (2 * np.sum(el.normal[:, 1] ** 2 * el.length))
        assert rail_radiation_efficiency(v, [f], "vertical", "reflecting")[0] == \
            pytest.approx(limit, rel=tol)


@pytest.mark.parametrize("ground", ["none", "reflecting"])
def test_surface_power_equals_far_field_power(ground: str) -> None:
    """Absolute: (R3) from the surface = |p|^2 / (2 rho c) integrated around a large circle."""
    v = outline_vertices_m("60E1")
    plane = 0.0 if ground == "reflecting" else None
    for f in (250.0, 1000.0, 2000.0, 4000.0):
        k = 2 * np.pi * f / C_AIR
        el = rail_mesh(v, f, ground, 0.0)
        cp = bem2d.chief_points(v, 16)
        radius = 300.0 / k
        if plane is None:
            th = np.linspace(0, 2 * np.pi, 1440, endpoint=False)
            wts = np.full(len(th), 2 * np.pi / len(th))
        else:  # the half circle above the plane (trapezoid, ends half-weighted)
            th = np.linspace(0, np.pi, 721)
            wts = np.full(len(th), np.pi / 720)
            wts[[0, -1]] /= 2
        pts = np.c_[radius * np.cos(th), 0.086 * (plane is None) + radius * np.sin(th)]
        surface = rail_radiation(v, [f], ground)  # type: ignore[arg-type]
        for name, e in (("vertical", [0.0, 1.0]), ("lateral", [1.0, 0.0])):
            vn = el.normal @ np.array(e) * np.sqrt(2.0)   # amplitude of 1 (m/s) rms
            q = 1j * 2 * np.pi * f * RHO_AIR * vn
            p = bem2d.solve_pressure(el, q, k, plane, cp)
            pf = bem2d.field_pressure(pts, el, p, q, k, plane)
            far = np.sum(np.abs(pf) ** 2 / (2 * RHO_AIR * C_AIR) * radius * wts)
            w = surface.power_w_per_m(name)[0]  # type: ignore[arg-type]
            assert w == pytest.approx(far, rel=0.01), (f, name)
    assert rail_radiated_power_per_m(v, [f], "lateral", ground)[0] == pytest.approx(  # type: ignore[arg-type]
        surface.power_lateral_w_per_m[0], rel=1e-12)


def test_cache_equals_fresh_solve() -> None:
    c = load_cache()
    f = c["freq_hz"]
    assert f.min() < 50.0 < 1.3 * f.min() and 10e3 <= f.max() < 1.1e4
    rows = [0, len(f) // 3, 2 * len(f) // 3]
    free = rail_radiation("60E1", f[rows], "none")
    refl = rail_radiation("60E1", f[rows], "reflecting")
    np.testing.assert_allclose(c["sigma_vertical_free"][rows], free.sigma_vertical, rtol=1e-6)
    np.testing.assert_allclose(c["sigma_lateral_free"][rows], free.sigma_lateral, rtol=1e-6)
    np.testing.assert_allclose(c["sigma_vertical_reflecting"][rows], refl.sigma_vertical,
                               rtol=1e-6)
    np.testing.assert_allclose(c["power_lateral_reflecting_w_per_m"][rows],
                               refl.power_lateral_w_per_m, rtol=1e-6)


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="direction"):
        rail_radiation_efficiency("60E1", [500.0], "axial")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="ground"):
        rail_radiation("60E1", [500.0], "soft")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="ground_height_m"):
        rail_radiation("60E1", [500.0], "reflecting", ground_height_m=0.01)
    with pytest.raises(ValueError, match="freq_hz"):
        rail_radiation("60E1", [0.0])
    with pytest.raises(ValueError, match="freq_hz"):
        rail_radiation("60E1", [np.nan])
    with pytest.raises(ValueError, match="vertices"):
        rail_radiation(np.zeros((2, 2)), [500.0])


def test_chain_default_bem_and_the_cylinder_option() -> None:
    """Radiators() (rail_model="bem", the default): the rail's power is the BEM's W'/<U^2> times
    int |v|^2 dx, compared with a fresh solve at the nominal band centres (the cache
    interpolated in between: <= 1 %); the option rail_model="cylinder" is eq. (N9).
    """
    from railbeam.core.decay import third_octave_bands
    from railbeam.noise.chain import Radiators, TrackNoiseResponse, power_per_roughness
    from railbeam.noise.radiation import rail_power

    bands = third_octave_bands(200.0, 2500.0)
    fc = np.asarray(bands.nominal_hz, float)
    rng = np.random.default_rng(3)
    v2 = {c: rng.uniform(0.5, 2.0, len(fc)) for c in ("rail_vertical", "rail_lateral", "sleeper")}
    ones = np.ones(len(fc))

    def response(rad: Radiators) -> TrackNoiseResponse:
        return TrackNoiseResponse(bands, v2, ones, {"vertical": ones, "lateral": ones},
                                  {}, radiators=rad)

    default = power_per_roughness(response(Radiators(rail_model="cylinder")))
    assert Radiators().rail_model == "bem" and Radiators().rail_ground == "reflecting"
    np.testing.assert_allclose(default["rail_vertical"],
                               rail_power(fc, v2["rail_vertical"], 0.075), rtol=1e-14)
    for ground in ("reflecting", "none"):
        rad = Radiators() if ground == "reflecting" else Radiators(rail_ground=ground)
        bem = power_per_roughness(response(rad))
        fresh = rail_radiation("60E1", fc, ground)  # type: ignore[arg-type]
        np.testing.assert_allclose(bem["rail_vertical"],
                                   fresh.power_vertical_w_per_m * v2["rail_vertical"], rtol=0.01)
        np.testing.assert_allclose(bem["rail_lateral"],
                                   fresh.power_lateral_w_per_m * v2["rail_lateral"], rtol=0.01)
        np.testing.assert_allclose(bem["sleeper"], default["sleeper"], rtol=1e-14)
    with pytest.raises(ValueError, match="rail_model"):
        Radiators(rail_model="tube")
    with pytest.raises(ValueError, match="rail_ground"):
        Radiators(rail_model="bem", rail_ground="grass")


def test_interior_resonance_60e1() -> None:
    """At the 60E1 section's first interior Dirichlet resonance (near 4.3 kHz, found here as the
    minimum of the plain matrix's smallest singular value) the plain formulation is off by tens
    of percent; CHIEF with three different point sets agrees to 1e-3 and varies smoothly."""
    from scipy.optimize import minimize_scalar

    v = outline_vertices_m("60E1")
    el = rail_mesh(v, 4300.0)
    n = len(el)

    def smallest_singular_value(f: float) -> float:
        k = 2 * np.pi * f / C_AIR
        _, d = bem2d.influence_matrices(el.midpoint, el, k, np.arange(n))
        return float(np.linalg.svd(0.5 * np.eye(n) - d, compute_uv=False)[-1])

    f_res = minimize_scalar(smallest_singular_value, bracket=(4200.0, 4300.0, 4400.0),
                            tol=1e-8).x
    assert 4000.0 < f_res < 4600.0
    k = 2 * np.pi * f_res / C_AIR
    vn = el.normal[:, 1]
    q = 1j * 2 * np.pi * f_res * RHO_AIR * vn
    ref = RHO_AIR * C_AIR * 0.5 * np.sum(vn**2 * el.length)
    plain = bem2d.surface_power(el, bem2d.solve_pressure(el, q, k), vn) / ref
    chief = [bem2d.surface_power(el, bem2d.solve_pressure(el, q, k, chief_points=cp), vn) / ref
             for cp in (bem2d.chief_points(v, 16), bem2d.chief_points(v, 16, seed=777),
                        bem2d.chief_points(v, 40, seed=5))]
    assert max(chief) / min(chief) - 1 < 1e-3
    assert abs(plain / chief[0] - 1) > 0.1
    # the API's sigma_v is smooth through the resonance (no spike): within 2 % of the mean of
    # its neighbours 20 Hz away
    s = rail_radiation(v, [f_res - 20, f_res, f_res + 20]).sigma_vertical
    assert abs(s[1] / (0.5 * (s[0] + s[2])) - 1) < 0.02
    assert s[1] == pytest.approx(chief[0], rel=2e-3)


def test_outline_inputs_agree() -> None:
    """A name, the Table 1 section, a library section, the profile and its vertices (either
    orientation) give the same 60E1; the vertices as drawn (5 um chords) within 0.1 %."""
    import railbeam as rb
    from railbeam.geometry.rails import rail_profile

    f = [500.0]
    ref = rail_radiation("60E1", f).sigma_vertical[0]
    assert rail_radiation(rb.load_section(), f).sigma_vertical[0] == pytest.approx(ref, rel=1e-12)
    assert rail_radiation(rail_profile("60E1"), f).sigma_vertical[0] == pytest.approx(ref,
                                                                                      rel=1e-12)
    v = rail_profile("60E1").vertices_m
    a, b = rail_radiation(v, f).sigma_vertical[0], rail_radiation(v[::-1], f).sigma_vertical[0]
    assert a == pytest.approx(b, rel=1e-12)
    assert a == pytest.approx(ref, rel=1e-3)


def test_circle_check_for_reproduce() -> None:
    from railbeam.noise.rail_radiation import circle_check_max_rel

    assert 0.0 < circle_check_max_rel() < 0.01


def test_outline_vertices_kept_per_outline_unchanged() -> None:
    """``rail_power_per_m_at`` keeps a profile's vertices per process: the result is the one
    of the vertices given directly (1e-12), the profile's own array stays writable, and another
    profile (54E1) is not given the first one's vertices."""
    from railbeam.geometry.rails import rail_profile

    f = np.array([400.0, 1600.0])
    p60, p54 = rail_profile("60E1"), rail_profile("54E1")
    direct = rail_power_per_m_at(f, "vertical", "reflecting", outline_vertices_m(p60))
    for _ in range(2):
        np.testing.assert_allclose(rail_power_per_m_at(f, "vertical", "reflecting", p60), direct,
                                   rtol=1e-12)
    assert np.asarray(p60.vertices_m).flags.writeable
    other = rail_power_per_m_at(f[:1], "vertical", "reflecting", p54)
    np.testing.assert_allclose(other, rail_power_per_m_at(f[:1], "vertical", "reflecting",
                                                          outline_vertices_m(p54)), rtol=1e-12)
    assert abs(other[0] / direct[0] - 1) > 1e-3
