"""The FE wheel's BEM radiation (railbeam.noise.wheel_radiation_bem): mode matching, caches, power.

Independent checks: the modes are those of ``FEWheel().wheel_modes()`` (same n, family,
frequency, order); the BEM's integral of |v|^2 over each family's faces equals the FE facet
integral behind s_m (a second quadrature of the same shapes); the surface power equals the
far-field intensity integrated over a sphere; the caches equal a fresh solve of a subset; the
rigid lateral translation radiates as a dipole at low frequency (sigma ~ f^4).
"""

from __future__ import annotations

import numpy as np
import pytest
from _ring_source import ring_source_field

from railbeam.noise import bem_axi as B
from railbeam.noise import wheel_radiation_bem as R
from railbeam.noise.radiation import C_AIR, RHO_AIR
from railbeam.noise.wheel_fe_modes import FEWheel
from railbeam.noise.wheel_radiation import wheel_sound_power

THETA = R.default_theta_rad()
#: the 1 kHz band's three grid points (100 * 2^(j / 9), j = 29, 30, 31: indices 30-32)
SUBSET = slice(30, 33)


@pytest.fixture(scope="module")
def bm() -> R.BEMWheelModes:
    return R.bem_wheel_modes()


@pytest.fixture(scope="module")
def fresh(bm: R.BEMWheelModes) -> R.WheelBEMRadiation:
    return R.solve_radiation(bm, R.default_freq_grid_hz()[SUBSET], THETA)


def test_modes_match_wheel_modes_exactly(bm: R.BEMWheelModes) -> None:
    wm = FEWheel().wheel_modes()
    t = FEWheel().table
    assert bm.n.size == wm.size == int(np.sum((t.phi_radial != 0) | (t.phi_axial != 0)))
    assert np.array_equal(bm.n, wm.n)
    assert bm.family == tuple(wm.family)
    np.testing.assert_allclose(bm.freq_hz, wm.freq_hz, rtol=1e-12)
    # the BEM's midpoint quadrature of |v|^2 over the family's faces = the FE facet integral
    el = bm.elements
    axial_face = np.abs(el.normal[:, 1]) > np.abs(el.normal[:, 0])
    ax = np.array([f.startswith("axial") for f in bm.family])
    faces = np.where(ax[None, :], axial_face[:, None], ~axial_face[:, None])
    area = np.stack([el.area_m2(int(n)) for n in bm.n], axis=1)
    integral = np.sum(np.abs(bm.vn) ** 2 * area * faces, axis=0)
    np.testing.assert_allclose(integral, bm.norm, rtol=2e-3)


def test_radiation_cache_equals_fresh_solve(fresh: R.WheelBEMRadiation) -> None:
    cache = R.load_radiation()
    np.testing.assert_allclose(cache.freq_hz[SUBSET], fresh.freq_hz, rtol=1e-8)
    np.testing.assert_allclose(cache.sigma[SUBSET], fresh.sigma, rtol=1e-4, atol=1e-12)
    np.testing.assert_allclose(cache.sigma_rigid[SUBSET], fresh.sigma_rigid, rtol=1e-4)


def test_directivity_cache_equals_fresh_solve(bm: R.BEMWheelModes,
                                              fresh: R.WheelBEMRadiation) -> None:
    d = R.family_directivity(fresh, bm.modes, np.array([1000.0]))
    cache = R.load_directivity()
    assert set(cache) == set(d)
    for fam, (th, band, dc) in cache.items():
        np.testing.assert_allclose(th, THETA, atol=1e-12)
        row = dc[list(band).index(1000.0)]
        np.testing.assert_allclose(row, d[fam][0], rtol=1e-4, atol=1e-9)
        # normalised by the surface power: the angle integral of the table gives 4 pi again
        integral = 2 * np.pi * np.trapezoid(row * np.sin(th), th)
        assert integral == pytest.approx(4 * np.pi, rel=0.01), fam


def test_surface_power_equals_far_field_power(bm: R.BEMWheelModes) -> None:
    """One order's modes at 1.5 kHz: 1/2 Re int p v* dS = (pi / rho c) int pattern sin dtheta."""
    el, n = bm.elements, 2
    v = bm.vn[:, bm.n == n]
    k = 2 * np.pi * 1500.0 / C_AIR
    p = B.solve_surface_pressure(el, v, k, n, B.default_chief_points(el, 16))
    th = np.linspace(0, np.pi, 721)
    pat = B.far_field_pattern(el, p, v, k, n, th)
    w_far = np.pi / (RHO_AIR * C_AIR) * np.trapezoid(pat * np.sin(th)[:, None], th, axis=0)
    np.testing.assert_allclose(w_far, B.radiated_power(el, p, v, n), rtol=0.01)


def test_low_frequency_multipole_laws(bm: R.BEMWheelModes) -> None:
    """At ka << 1: the rigid translations radiate as dipoles (sigma ~ f^4), the n = 0 radial
    (breathing) mode as a monopole (sigma ~ f^2), the n = 0 axial-0 mode as a dipole."""
    f = np.array([10.0, 20.0])
    r = R.solve_radiation(bm, f)
    slope = np.log(r.sigma[1] / r.sigma[0]) / np.log(2.0)
    rigid = np.log(r.sigma_rigid[1] / r.sigma_rigid[0]) / np.log(2.0)
    np.testing.assert_allclose(rigid, 4.0, atol=0.05)
    first = {fam: int(np.flatnonzero((bm.n == 0) & (np.array(bm.family) == fam))[0])
             for fam in ("axial-0", "radial")}
    assert slope[first["axial-0"]] == pytest.approx(4.0, abs=0.05)
    assert slope[first["radial"]] == pytest.approx(2.0, abs=0.1)


def test_efficiency_interface_and_power() -> None:
    wm = FEWheel().wheel_modes()
    f = np.array([100.0, 731.0, 5000.0])
    sig = R.bem_efficiency(f, wm)
    assert sig.shape == (f.size, wm.size) and np.all(sig >= 0)
    g = np.tile([1.0, 0.2], (f.size, 1))
    a = wheel_sound_power(wm, f, g, efficiency=sig)
    b = R.wheel_sound_power_bem(wm, f, g)
    np.testing.assert_allclose(b.per_mode, a.per_mode, rtol=1e-12)
    assert np.all(b.total > 0)
    other = FEWheel(mass_kg=600.0).wheel_modes()
    bad = type(other)(other.n[:-1], other.family[:-1], other.freq_hz[:-1],
                      other.mass_radial_kg[:-1], other.mass_axial_kg[:-1],
                      other.cross_sign[:-1], other.loss_factor[:-1])
    with pytest.raises(ValueError, match="modes are not the modes"):
        R.bem_efficiency(f, bad)
    with pytest.raises(ValueError, match="freq_hz"):
        R.bem_efficiency(np.array([-1.0]), wm)


def test_bem_power_with_the_model_efficiencies_is_the_model_power() -> None:
    """With the multipole sigma put in the cache's place (modes and rigid bodies, normalised as
    ``wheel_sound_power``'s), the BEM power (the FE wheel's default radiation in the chain) is
    the multipole model's eq. (R1), at the cache's frequencies and between them."""
    from railbeam.noise.wheel_radiation import WheelRadiator

    wm, rad = FEWheel().wheel_modes(), WheelRadiator()
    f = R.default_freq_grid_hz()
    sig = np.stack([rad.efficiency(fam, int(n), f) for fam, n in zip(wm.family, wm.n,
                                                                     strict=True)], axis=1)
    rig = np.stack([rad.efficiency("radial", 1, f), rad.efficiency("axial-0", 0, f)], axis=1)
    model = R.WheelBEMRadiation(f, wm.n, wm.family, wm.freq_hz, sig, rig)
    rng = np.random.default_rng(3)
    for ff, tol in ((f, 1e-9), (np.geomspace(f[0], f[-1], 700), 0.1)):
        g = rng.normal(size=(ff.size, 2)) + 1j * rng.normal(size=(ff.size, 2))
        ours = R.wheel_sound_power_bem(wm, ff, g, radiation=model)
        ref = wheel_sound_power(wm, ff, g)
        np.testing.assert_allclose(10 * np.log10(ours.total / ref.total), 0.0, atol=tol)
        np.testing.assert_allclose(10 * np.log10(ours.by_family["rigid"]
                                                 / ref.by_family["rigid"]), 0.0, atol=tol)


@pytest.mark.parametrize(("freq_hz", "n", "tol", "power_tol"),
                         [(1000.0, 0, 0.01, 0.005), (1000.0, 3, 0.01, 0.005),
                          (5000.0, 1, 0.05, 0.02), (5000.0, 4, 0.05, 0.02)])
def test_interior_ring_source_on_the_wheel_outline(bm: R.BEMWheelModes, freq_hz: float, n: int,
                                                   tol: float, power_tol: float) -> None:
    """The wheel's generator with the normal velocity of a ring source inside its rim: the BEM
    surface pressure is the source's own (the exterior field is unique), its power too (at
    5 kHz, 9 elements per wavelength: pressure within 5 %, power within 2 %)."""
    el = bm.elements
    k = 2 * np.pi * freq_hz / C_AIR
    p_ex, q = ring_source_field(el.midpoint, el.normal, k, n, (0.43, 0.07))
    vn = q / (1j * k * RHO_AIR * C_AIR)
    p = B.solve_surface_pressure(el, vn, k, n, B.default_chief_points(el, 16))
    assert np.linalg.norm(p - p_ex) / np.linalg.norm(p_ex) < tol
    w, w_ex = B.radiated_power(el, p, vn, n), B.radiated_power(el, p_ex, vn, n)
    assert float(w) == pytest.approx(float(w_ex), rel=power_tol)
