"""Chapter 13, section "Against CNOSSOS-EU": the helpers report what the library computes."""

from __future__ import annotations

import numpy as np
import pytest

from railbeam.noise.cnossos import track_transfer_db, wheel_transfer_db
from railbeam_book import noise_cnossos as ncc


def test_comparison_table_sets_ours_beside_the_published_tables() -> None:
    t = ncc.comparison_table()
    f = t.band_hz.to_numpy(float)
    assert f[0] == 100 and f[-1] == 5000 and len(t) == 18
    np.testing.assert_allclose(t["L_H,VEH 920"], wheel_transfer_db(f))
    np.testing.assert_allclose(t["L_H,TR MH"], track_transfer_db(f, "MH"))
    np.testing.assert_allclose(t["wheel diff"], (t["modal wheel"] - t["L_H,VEH 920"]), atol=0.11)


def test_the_cnossos_variant_in_the_chapter_is_the_librarys_with_the_first_links() -> None:
    """The section's model and CNOSSOS-wheel variants are railbeam.noise's predicted effects with
    the chain's first links spelled out here (the ring or the CNOSSOS wheel, the cylinder rail,
    the vertical contact, 400 points per band); reproduce reports the default links instead."""
    from railbeam.noise import Contact, Radiators, track_response
    from railbeam.noise.effects import per_band_rms_db, predicted_effects
    from railbeam.noise.excitation import load_rail_roughness

    tracks = ncc.section_tracks()
    rough = {s: load_rail_roughness(s) for s in tracks}

    def effects(wheel: str) -> dict:
        resp = {s: track_response(t, Contact(wheel=wheel), Radiators(rail_model="cylinder"),
                                  interaction_model="vertical", wheel_points_per_band=400)
                for s, t in tracks.items()}
        return {(p.section, p.train_type, p.variant): p
                for p in predicted_effects(resp, rough)}

    ring, cn = effects("modal"), effects("cnossos")
    for _, row in ncc.effect_table().iterrows():
        k = (row.section, row.train)
        assert row[f"{ncc.CNOSSOS_VARIANT}_dBA"] == pytest.approx(
            cn[(*k, "model")].effect_dba, abs=0.006)
        assert row["model_dBA"] == pytest.approx(ring[(*k, "model")].effect_dba, abs=0.006)
    assert ncc.band_rms()[ncc.CNOSSOS_VARIANT] == pytest.approx(
        per_band_rms_db([p for p in cn.values() if p.variant == "model"])["model"], abs=0.006)


def test_the_cnossos_figure_has_three_labelled_panels() -> None:
    import matplotlib.pyplot as plt

    fig = ncc.plot_cnossos()
    try:
        assert len(fig.axes) == 3
        assert all(ax.get_legend() is not None and ax.get_title() for ax in fig.axes)
    finally:
        plt.close(fig)


def test_book_tables_carry_units_and_the_values_of_the_frames() -> None:
    for df in (ncc.comparison_table(), ncc.filter_table()):
        headers, rows = ncc.book_table(df)
        assert all("[" in h for h in headers)  # every column says its unit
        np.testing.assert_allclose(np.array(rows, float), df.to_numpy(float))
