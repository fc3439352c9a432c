"""Tabulated axisymmetric (wheel) directivities of the pass-by (railbeam.noise.passby_directivity).

Independent references: the sphere integral by Gauss-Legendre x uniform quadrature about an
axis other than the table's (int D dOmega = 4 pi); the point dipole's closed form 3 cos^2 theta
(railbeam.noise.passby.dipole_directivity); the associated Legendre functions' normalisation
int_{-1}^{1} (P_l^m)^2 dx = 2 (l+m)! / ((2l+1)(l-m)!) checked by adaptive quadrature.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from railbeam.noise.passby import default_sources, dipole_directivity
from railbeam.noise.passby_directivity import (
    mode_pattern,
    tabulated_axisymmetric_directivity,
    wheel_directivity_tables,
)
from railbeam.noise.radiation import C_AIR
from railbeam.noise.wheel_modes import WheelModes
from railbeam.noise.wheel_radiation import WheelPower

BANDS = np.array([250.0, 1000.0, 4000.0])
K = 2 * np.pi * BANDS / C_AIR


def _sphere_mean(d, k: np.ndarray, n: int = 160) -> np.ndarray:  # type: ignore[no-untyped-def]
    """(1 / 4 pi) int D dOmega, polar axis z, Gauss-Legendre in cos theta x uniform azimuth."""
    mu, w = np.polynomial.legendre.leggauss(n)
    ph = np.arange(2 * n) * np.pi / n
    st = np.sqrt(1 - mu**2)[:, None]
    nn = np.stack([st * np.cos(ph), st * np.sin(ph), np.repeat(mu[:, None], 2 * n, 1)], -1)
    vals = np.broadcast_to(d(nn, k), (k.size, n, 2 * n))
    return np.asarray((vals * w[:, None]).sum(axis=(1, 2)) * (np.pi / n) / (4 * np.pi))


@pytest.mark.parametrize("axis", [(0.0, 1.0, 0.0), (1.0, 2.0, 3.0)])
def test_tabulated_pattern_integrates_to_4pi(axis: tuple[float, float, float]) -> None:
    """Arbitrary (unnormalised, coarse) tables: every band integrates to 4 pi."""
    th = np.linspace(0.0, np.pi, 13)
    tab = np.stack([1 + np.sin(3 * th) ** 2, 5 * np.cos(th) ** 4 + 0.1, np.exp(-th)])
    d = tabulated_axisymmetric_directivity(th, BANDS, tab, axis)
    np.testing.assert_allclose(_sphere_mean(d, K), 1.0, rtol=1e-4)


def test_tabulated_dipole_is_the_dipole() -> None:
    """A tabulated 3 cos^2 theta (1 deg steps) equals dipole_directivity along the axle."""
    th = np.linspace(0.0, np.pi, 181)
    d = tabulated_axisymmetric_directivity(th, BANDS, np.tile(3 * np.cos(th) ** 2, (3, 1)))
    rng = np.random.default_rng(3)
    n = rng.normal(size=(500, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    np.testing.assert_allclose(d(n, K), np.broadcast_to(dipole_directivity((0, 1, 0))(n, K),
                                                        (3, 500)), atol=1e-3)


def test_held_per_band() -> None:
    """A wavenumber takes the row of the band nearest in log f."""
    th = np.linspace(0.0, np.pi, 5)
    tab = np.stack([np.ones(5), 3 * np.cos(th) ** 2, np.ones(5)])
    d = tabulated_axisymmetric_directivity(th, BANDS, tab)
    up = np.array([[0.0, 1.0, 0.0]])
    f = np.array([300.0, 600.0, 1900.0, 2100.0, 20.0, 2e4])
    got = d(up, 2 * np.pi * f / C_AIR)[:, 0]
    assert got[0] == pytest.approx(1.0) and got[4] == pytest.approx(1.0)
    assert got[1] > 2 and got[2] > 2 and got[3] == pytest.approx(1.0)


@pytest.mark.parametrize(("family", "n"), [("radial", 0), ("radial", 2), ("axial-0", 0),
                                           ("axial-1", 3), ("circumferential", 5)])
def test_mode_patterns_are_normalised(family: str, n: int) -> None:
    """(1/2) int_0^pi D sin theta dtheta = 1; radial n = 0 is the monopole, axial n = 0 the
    axle's dipole 3 cos^2 theta."""
    val = quad(lambda t: float(mode_pattern(family, n, t)) * np.sin(t), 0, np.pi)[0] / 2
    assert val == pytest.approx(1.0, rel=1e-9)
    th = np.linspace(0, np.pi, 7)
    if (family, n) == ("radial", 0):
        np.testing.assert_allclose(mode_pattern(family, n, th), 1.0)
    if family == "axial-0":
        np.testing.assert_allclose(mode_pattern(family, n, th), 3 * np.cos(th) ** 2, atol=1e-12)


def test_wheel_tables_weight_the_modes_by_band_power() -> None:
    """Two radial modes and one axial: each band's pattern is the power-weighted mean of its
    modes' patterns; the tables feed default_sources and radiate 4 pi."""
    modes = WheelModes(np.array([0, 2, 0]), ("radial", "radial", "axial-0"),
                       np.array([300.0, 1000.0, 1000.0]), np.ones(3), np.ones(3), np.ones(3))
    f = np.array([250.0, 1000.0, 1010.0, 4000.0])
    per_mode = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 2.0], [0.0, 3.0, 0.0], [0.0, 0.0, 0.0]])
    power = WheelPower(f, per_mode.sum(1), {}, per_mode)
    tabs = wheel_directivity_tables(modes, power, BANDS)
    assert set(tabs) == {"wheel_radial", "wheel_axial", "wheel"}
    th, fb, d = tabs["wheel_radial"]
    np.testing.assert_allclose(d[0], mode_pattern("radial", 0, th))
    np.testing.assert_allclose(d[1], mode_pattern("radial", 2, th))
    mean = 0.5 * (mode_pattern("radial", 0, th) + mode_pattern("radial", 2, th))
    np.testing.assert_allclose(d[2], mean)  # no power in the band: the modes' mean
    _, _, dall = tabs["wheel"]
    np.testing.assert_allclose(dall[1], (4 * mode_pattern("radial", 2, th)
                                         + 2 * mode_pattern("axial-0", 0, th)) / 6)
    src = default_sources(wheel_tables=tabs)
    for name in tabs:
        np.testing.assert_allclose(_sphere_mean(src[name].directivity, K), 1.0, rtol=1e-3)
    assert default_sources()["wheel"].directivity is not src["wheel"].directivity


def test_bad_input() -> None:
    th = np.linspace(0, np.pi, 5)
    with pytest.raises(ValueError, match="theta_rad"):
        tabulated_axisymmetric_directivity(th[1:], BANDS, np.ones((3, 4)))
    with pytest.raises(ValueError, match="band_hz"):
        tabulated_axisymmetric_directivity(th, BANDS[::-1], np.ones((3, 5)))
    with pytest.raises(ValueError, match="d_table"):
        tabulated_axisymmetric_directivity(th, BANDS, np.ones((2, 5)))
    with pytest.raises(ValueError, match="d_table"):
        tabulated_axisymmetric_directivity(th, BANDS, -np.ones((3, 5)))
    with pytest.raises(ValueError, match="positive"):
        tabulated_axisymmetric_directivity(th, BANDS, np.zeros((3, 5)))
    with pytest.raises(ValueError, match="axis"):
        tabulated_axisymmetric_directivity(th, BANDS, np.ones((3, 5)), (0.0, 0.0, 0.0))
