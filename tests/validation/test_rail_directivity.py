"""The rail's far-field directivity from its 2D BEM (railbeam.noise.rail_directivity).

Independent references: the exact fields of a rigid circle oscillating (one cylindrical
harmonic, D2 = 2 cos^2 / 2 sin^2 at every k a) and pulsating (D2 = 1); the BEM's surface power
(1/2) Re int p v_n* ds against the far-field intensity integrated around the section (two
different integrals of the boundary solution); the cache against a fresh solve.
"""

from __future__ import annotations

import numpy as np
import pytest

from railbeam.noise import bem2d
from railbeam.noise.radiation import C_AIR, RHO_AIR
from railbeam.noise.rail_directivity import (
    band_patterns,
    far_field_amplitude,
    load_table,
    power_check_max_rel,
    rail_directivity_2d,
    rail_far_field,
)

A = 0.1
PHI = np.arange(72) * 2 * np.pi / 72


def _circle(n: int = 180) -> np.ndarray:
    t = 2 * np.pi * np.arange(n) / n
    return np.c_[A * np.cos(t), A * np.sin(t)]


@pytest.mark.parametrize("ka", [0.2, 2.0, 10.0])
def test_oscillating_circle_is_cos2_and_sin2(ka: float) -> None:
    """The rigid circle's field is H1(kr) cos(phi): D2 = 2 cos^2 phi (vertical), 2 sin^2 phi
    (lateral), within 1 % of the peak (measured: <= 1e-3 at k a = 15)."""
    f = ka / A * C_AIR / (2 * np.pi)
    ff = rail_far_field(_circle(), [f], "none", PHI)
    np.testing.assert_allclose(ff.pattern["vertical"][0], 2 * np.cos(PHI) ** 2, atol=0.02)
    np.testing.assert_allclose(ff.pattern["lateral"][0], 2 * np.sin(PHI) ** 2, atol=0.02)


@pytest.mark.parametrize("ka", [0.5, 5.0])
def test_pulsating_circle_is_uniform(ka: float) -> None:
    """A circle with v_n = 1 everywhere radiates the same in every direction (D2 = 1)."""
    k = ka / A
    el = bem2d.circle_elements(A, 120)
    q = 1j * k * C_AIR * RHO_AIR * np.ones(len(el))
    p = bem2d.solve_pressure(el, q, k, chief_points=np.array([[0.013, 0.021]]))
    ff = np.abs(far_field_amplitude(el, p, q, k, PHI)) ** 2
    np.testing.assert_allclose(ff / ff.mean(), 1.0, atol=0.01)


@pytest.mark.parametrize("ground", ["none", "reflecting"])
def test_60e1_far_field_power_equals_surface_power(ground: str) -> None:
    """Issue 25's absolute check of the rail's power per metre: on 60E1, free and above the
    plane at the foot, the far-field intensity (eq. D2) integrated around the section equals
    the BEM's surface power (1/2) Re int p v_n* ds within 1 % (measured <= 0.5 %), for both
    motions, 125 Hz - 5 kHz."""
    ff = rail_far_field("60E1", [125.0, 1000.0, 5000.0], ground, PHI)  # type: ignore[arg-type]
    for m in ("vertical", "lateral"):
        np.testing.assert_allclose(ff.power_far_w_per_m[m], ff.power_surface_w_per_m[m],
                                   rtol=0.01)


def test_power_check_summary() -> None:
    """The summary figure of the power check (for the reproduction summary) is below 1 %."""
    assert 0 < power_check_max_rel("60E1", [400.0, 3150.0]) < 0.01


def test_60e1_patterns_mean_one_symmetric_and_zero_below_the_plane() -> None:
    """D2 has mean 1 over the radiating angles (72 samples, trapezoid), the section's symmetry
    about its vertical axis, and no field below the plane."""
    for ground in ("none", "reflecting"):
        d = rail_directivity_2d("60E1", [800.0], "vertical", ground, PHI)[0]  # type: ignore[arg-type]
        np.testing.assert_allclose(d[1:36], d[71:36:-1], atol=2e-3)  # the mesh: not exactly
        if ground == "none":
            assert d.mean() == pytest.approx(1.0, abs=2e-3)
        else:
            assert np.all(d[19:54] == 0.0)
            assert (d[:19].sum() + d[54:].sum() - 0.5 * (d[18] + d[54])) / 36 \
                == pytest.approx(1.0, abs=2e-3)


def test_cache_against_a_fresh_solve() -> None:
    """Two bands of data/rail_directivity_60e1.csv recomputed (both motions and grounds)."""
    t = load_table()
    assert t.band_hz[0] == pytest.approx(100.0) and t.band_hz[-1] == pytest.approx(5011.87,
                                                                                   rel=1e-4)
    assert t.phi_rad.size == 72
    for ground, j in (("none", 4), ("reflecting", 10)):
        fresh = band_patterns("60E1", t.band_hz[j:j + 1], ground)  # type: ignore[arg-type]
        for m in ("vertical", "lateral"):
            np.testing.assert_allclose(fresh[m][0], t.d[(ground, m)][j], rtol=1e-5, atol=1e-9)


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="motion"):
        rail_directivity_2d("60E1", [500.0], "torsion")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="ground"):
        rail_far_field("60E1", [500.0], "soft")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="freq_hz"):
        rail_far_field("60E1", [-1.0])
    from railbeam.noise.passby_directivity import rail_bem_directivity

    with pytest.raises(ValueError, match="motion"):
        rail_bem_directivity("torsion")
    with pytest.raises(ValueError, match="ground"):
        rail_bem_directivity("vertical", "absorbing")
    with pytest.raises(ValueError, match="k must"):
        far_field_amplitude(bem2d.circle_elements(A, 8), np.ones(8), np.ones(8), 0.0, PHI)
