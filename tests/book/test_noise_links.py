"""Chapter 13, "The wheel and the rail as radiators": the helpers against independent values."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from scipy.special import hankel1

from railbeam._data import data_file
from railbeam.noise.chain import Radiators
from railbeam.noise.cnossos import wheel_transfer_db
from railbeam_book import noise_links as nl


def _cylinder(ka: float) -> float:
    """Eq. (N8) written out: sigma = 2 / (pi ka |H1'(ka)|^2), H1' = H0 - H1 / ka."""
    d = hankel1(0, ka) - hankel1(1, ka) / ka
    return float(2 / (np.pi * ka * abs(d) ** 2))


def test_modes_table_is_the_cache_read_with_csv() -> None:
    with open(data_file("wheel_fe_920_modes.csv"), encoding="utf-8") as fh:
        rows = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    t = nl.fe_modes_table()
    for n in (2, 3, 4):
        want = min(float(r["frequency_hz"]) for r in rows if r["n"] == str(n)
                   and r["family"] == "axial" and r["nodal_circles"] == "0")
        assert float(t.loc[t.n == n, nl.FAMILY_LABELS["axial-0"]].iloc[0]) == pytest.approx(
            want, abs=0.5)


def test_rail_sigma_table_cylinder_is_eq_n8_and_the_bem_approaches_one() -> None:
    t = nl.rail_sigma_table()
    r = Radiators()
    for _, row in t.iterrows():
        ka = 2 * np.pi * float(row["band [Hz]"]) / 343.0 * r.rail_radius_vertical_m
        assert float(row["vert. cylinder"]) == pytest.approx(_cylinder(ka), rel=0.02)
    s = nl.rail_sigma()
    high = s["freq_hz"] > 4000
    # a rigid section radiates with sigma of order one well above its coincidence
    assert np.all((s["sigma_vertical_free"][high] > 0.5) & (s["sigma_vertical_free"][high] < 3))


def test_wheel_table_uses_the_directive_values_and_the_difference() -> None:
    t = nl.wheel_cnossos_table()
    f = t["band [Hz]"].to_numpy(float)
    np.testing.assert_allclose(t["CNOSSOS-EU"].to_numpy(float), wheel_transfer_db(f, 920),
                               atol=0.051)
    np.testing.assert_allclose(t["FE - CNOSSOS"].to_numpy(float),
                               t["FE wheel"].to_numpy(float) - t["CNOSSOS-EU"].to_numpy(float),
                               atol=0.11)


def test_filters_tend_to_zero_at_long_wavelengths_and_order_with_patch_size() -> None:
    t = nl.filter_table(lo_hz=100.0, hi_hz=2000.0)
    first = t.iloc[0]
    for c in ("circle", "ellipse", "distributed"):
        assert abs(float(first[c])) < 0.15  # 0.375 m wavelength against a 6 mm patch
    # the ellipse is longer along the rail than the equivalent circle: it filters more
    assert float(t.iloc[-1]["ellipse"]) < float(t.iloc[-1]["circle"])


def test_checks_meet_the_issue_goals() -> None:
    c = nl.checks()
    assert c["rail_circle_max_rel"] < 0.01
    assert c["wheel_fe_vs_3d_max_rel"] < 0.01 and c["wheel_fe_vs_3d_modes"] >= 12
    assert abs(c["along_vs_grid_rel"]) < 0.02 and abs(c["across_vs_grid_rel"]) < 0.02
    assert abs(c["stiffness_vs_grid_rel"]) < 0.03


def test_lateral_force_is_below_the_vertical_one() -> None:
    t = nl.lateral_table()
    assert all(float(x) < 0 for x in t["F_lat / F_vert"])
