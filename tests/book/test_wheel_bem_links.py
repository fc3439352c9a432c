"""Chapter 13's BEM wheel tables (railbeam_book.wheel_bem_links) against independent values."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from railbeam._data import data_file
from railbeam.noise.cnossos import wheel_transfer_db
from railbeam_book import noise_links as nl
from railbeam_book import wheel_bem_links as wb


def test_sigma_table_multipole_is_the_dipole_closed_form_and_bem_the_cache() -> None:
    t = wb.bem_sigma_table((504.0,))  # next to a grid frequency of the cache (503.97 Hz)
    ka = 2 * np.pi * 504.0 * 0.46 / 343.0
    row = t[t["mode"].str.startswith("n = 0, axial-0")].iloc[0]
    assert float(row["multipole 504 Hz"]) == pytest.approx(ka**4 / (4 + ka**4), abs=5e-4)
    with open(data_file("wheel_fe_920_radiation.csv"), encoding="utf-8") as fh:
        rows = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    want = next(float(r["sigma"]) for r in rows if r["n"] == "0" and r["family"] == "axial-0"
                and abs(float(r["frequency_hz"]) - 504.0) < 0.1)
    assert float(row["BEM 504 Hz"]) == pytest.approx(want, abs=1e-3)  # 504 vs 503.97 Hz


def test_cnossos_table_columns() -> None:
    t = wb.wheel_cnossos_bem_table()
    band = t["band [Hz]"].to_numpy(float)
    np.testing.assert_allclose(t["CNOSSOS-EU"].to_numpy(float), wheel_transfer_db(band, 920),
                               atol=0.051)
    np.testing.assert_allclose(t["BEM - CNOSSOS"].to_numpy(float),
                               t["BEM"].to_numpy(float) - t["CNOSSOS-EU"].to_numpy(float),
                               atol=0.11)
    # the BEM column is the chain's default FE wheel (chapter 13's other table)
    ref = nl.wheel_cnossos_table()
    np.testing.assert_allclose(t["BEM"].to_numpy(float), ref["FE wheel"].to_numpy(float),
                               atol=0.051)
