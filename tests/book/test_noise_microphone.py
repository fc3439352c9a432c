"""Chapter 13, "At the trial's microphone": the helpers against the trial's raw data."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from railbeam._data import data_file
from railbeam_book import noise_microphone as nm


@pytest.fixture(scope="module")
def raw() -> pd.DataFrame:
    return pd.read_csv(data_file("niederwangen_passby.csv"), comment="#")


def _band_cols(df: pd.DataFrame) -> list[str]:
    keep = {160, 200, 250, 315, 400, 500, 630, 800, 1000, 1250, 1600, 2000, 2500, 3150,
            4000, 5000}
    return [c for c in df.columns if c.startswith("leq_") and c.endswith("_db")
            and c[4:-3].isdigit() and int(c[4:-3]) in keep]


def test_measured_b5_totals_are_the_raw_band_sums(raw: pd.DataFrame) -> None:
    b5 = raw[raw.section == "B5"]
    cols = _band_cols(b5)
    assert len(cols) == 16
    tot = 10 * np.log10((10 ** (b5[cols] / 10)).sum(axis=1))
    t = nm.b5_totals_table()
    for train in ("IC", "Regio"):
        assert float(t.iloc[0][f"{train} measured"]) == pytest.approx(
            tot[b5.train_type == train].mean(), abs=0.051)


def test_measured_effects_are_b5_minus_section_from_the_raw_rows(raw: pd.DataFrame) -> None:
    # the measured effect is defined on the data's own total (100 Hz - 8 kHz)
    piv = raw.pivot_table(index=["passby", "train_type"], columns="section",
                          values="leq_total_dba")
    t = nm.effects_table()
    for _, row in t.iterrows():
        s = row.section.split()[0]
        d = (piv["B5"] - piv[s]).xs(row.train, level="train_type")
        assert float(row.measured.split()[0]) == pytest.approx(d.mean(), abs=0.006)


def test_absorbing_ballast_is_quieter_than_reflecting() -> None:
    t = nm.b5_totals_table()
    for v in nm.MIC_VARIANTS:
        r = t[(t.variant == v) & (t.ballast == "reflecting")].iloc[0]
        a = t[(t.variant == v) & (t.ballast == "absorbing")].iloc[0]
        # the rail's BEM pattern over the reflecting ballast holds its coherent image in the
        # plane at its foot (a vertically moving rail is a line monopole there, a dipole with
        # a null near the microphone's direction in free field): no 3 dB bound on the total
        assert 0 < float(r["IC error"]) - float(a["IC error"])
        lr, la = nm.levels(v, "reflecting")[nm.REFERENCE], nm.levels(v, "absorbing")[nm.REFERENCE]
        # the wheel's image is added in energy: losing it costs something in every band, and
        # at most 3 dB for the first links' monopole wheel (the image's own direction has the
        # same pattern); the BEM wheel's image is heard in the mirror direction of its pattern
        d = (lr.leq_db["wheel"] - la.leq_db["wheel"])[np.isfinite(lr.leq_db["wheel"])]
        assert d.size and np.all(d > 0)
        if v == nm.MIC_VARIANTS[1]:
            assert np.all(d <= 3.011)
        # the sleepers are baffled: no image either way
        np.testing.assert_allclose(lr.leq_db["sleeper"], la.leq_db["sleeper"], atol=1e-9)


def test_verdict_reads_its_numbers() -> None:
    v = nm.verdict()
    for _, row in v.iterrows():
        if row.goal.startswith("shape"):
            assert (row.met == "yes") == (float(row.value) <= nm.GOAL_SHAPE_RMS_DB)
        if row.goal.startswith("effects"):
            assert (row.met == "yes") == (float(row.value.split()[0]) <= nm.GOAL_EFFECT_DBA)


def test_hybrid_table_has_every_definition_and_the_measurement() -> None:
    t = nm.hybrid_table()
    assert list(t["K from"]) == ["measured", "min", "track_bands", "lsq"]


def test_components_add_up_to_the_modelled_b5_level() -> None:
    """The components' mean energies sum to the mean energy of the modelled total per band."""
    from railbeam.noise.trial import load_passbys

    t = nm.b5_components_table("IC")
    parts = [c for c in ("rail_vertical", "rail_lateral", "sleeper", "wheel")]
    e = sum(10 ** (t[c].to_numpy(float) / 10) for c in parts)
    pb = load_passbys()
    tot = nm.levels()["B5"].effect_bands()[pb.train_type == "IC"]
    np.testing.assert_allclose(10 * np.log10(e), 10 * np.log10(np.mean(10 ** (tot / 10),
                                                                       axis=0)), atol=0.15)
    assert set(t["dominant"]) <= set(parts)
