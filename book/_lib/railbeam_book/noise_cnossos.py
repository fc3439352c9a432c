"""Chapter "Rolling noise", section "Against CNOSSOS-EU" (book only).

The chain of :mod:`railbeam.noise` against the published CNOSSOS-EU railway tables
(:mod:`railbeam.noise.cnossos`, :mod:`railbeam.noise.cnossos_compare`): the modal wheel vs the
920 mm vehicle transfer function, the track vs "mono-block on hard / medium rail pad", the contact
filter vs A3; and the ``model_cnossos_wheel`` variant of the damper predictions (the wheel
interacting as the mass-only wheel, radiating the published 920 mm wheel).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
import pandas as pd

from railbeam.noise.cnossos_compare import (
    Comparison,
    contact_filter_comparison,
    track_comparison,
    wheel_comparison,
)
from railbeam.noise.effects import PredictedEffect, per_band_rms_db, predicted_effects
from railbeam.noise.excitation import load_rail_roughness
from railbeam.noise.interaction import Contact
from railbeam.noise.trial import DAMPER_SECTIONS, measured_effects
from railbeam.track.model import TrackModel
from railbeam.track.trackfile import load_track
from railbeam_book.dampers import REFERENCE_SECTION, fitted_models
from railbeam_book.noise_chapter import (
    b5_fit,
    chain_response,
    damper_predictions,
    shape_comparison,
)
from railbeam_book.static_figures import COLOURS

CNOSSOS_VARIANT = "model_cnossos_wheel"


def example_track() -> TrackModel:
    """The bundled example track (60E1, mono-block sleepers, 500 MN/m pads), 7-DOF beam."""
    from railbeam._data import data_file

    return load_track(data_file("example_track.toml")).model(kind="beam")


def section_tracks() -> dict[str, TrackModel]:
    """B5 with its own fit, B2-B4 with their fitted track and damper (as the chapter's)."""
    out = {REFERENCE_SECTION: TrackModel(b5_fit().params)}
    for s, (track, damper) in fitted_models().items():
        if s in DAMPER_SECTIONS:
            out[s] = TrackModel(track.replace(damper=damper))
    return out


@lru_cache(maxsize=1)
def comparisons() -> dict[str, Comparison]:
    """The three comparisons: wheel, track (example and B5, MH and MM), contact filter."""
    ex, b5 = chain_response(example_track()), chain_response(TrackModel(b5_fit().params))
    return {"wheel, example track": wheel_comparison(ex),
            "wheel, B5": wheel_comparison(b5),
            "track example vs MH": track_comparison(ex, "MH"),
            "track example vs MM": track_comparison(ex, "MM"),
            "track B5 vs MH": track_comparison(b5, "MH"),
            "filter 50 kN": contact_filter_comparison(50),
            "filter 100 kN": contact_filter_comparison(100)}


def comparison_table() -> pd.DataFrame:
    """Per band 100 Hz - 5 kHz: ours minus CNOSSOS-EU [dB] of the wheel and the tracks."""
    c = comparisons()
    w = c["wheel, example track"]
    return pd.DataFrame({
        "band_hz": w.x.astype(int),
        "L_H,VEH 920": w.cnossos_db.round(1),
        "modal wheel": w.ours_db.round(1),
        "wheel diff": w.difference_db.round(1),
        "L_H,TR MH": c["track example vs MH"].cnossos_db.round(1),
        "example track": c["track example vs MH"].ours_db.round(1),
        "example - MH": c["track example vs MH"].difference_db.round(1),
        "example - MM": c["track example vs MM"].difference_db.round(1),
        "B5 - MH": c["track B5 vs MH"].difference_db.round(1)})


def filter_table() -> pd.DataFrame:
    """Per wavelength band 63-2 mm: our contact filter and A3 at 50 and 100 kN [dB]."""
    c = comparisons()
    f50, f100 = c["filter 50 kN"], c["filter 100 kN"]
    keep = (f50.x <= 63) & (f50.x >= 2)
    return pd.DataFrame({"wavelength_mm": f50.x[keep], "A3 50 kN": f50.cnossos_db[keep],
                         "ours 50 kN": f50.ours_db[keep].round(1),
                         "A3 100 kN": f100.cnossos_db[keep],
                         "ours 100 kN": f100.ours_db[keep].round(1)})


#: The book's column headers (units included) of :func:`comparison_table` and :func:`filter_table`.
BOOK_HEADERS = {
    "band_hz": "band [Hz]", "L_H,VEH 920": "CNOSSOS wheel, 920 mm [dB]",
    "modal wheel": "modal wheel [dB]", "wheel diff": "wheel: ours − CNOSSOS [dB]",
    "L_H,TR MH": "CNOSSOS track, MH [dB]", "example track": "example track [dB]",
    "example - MH": "example − MH [dB]", "example - MM": "example − MM [dB]",
    "B5 - MH": "B5 − MH [dB]", "wavelength_mm": "wavelength [mm]",
    "A3 50 kN": "A3, 50 kN [dB]", "ours 50 kN": "ours, 50 kN [dB]",
    "A3 100 kN": "A3, 100 kN [dB]", "ours 100 kN": "ours, 100 kN [dB]"}


def book_table(df: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Headers (:data:`BOOK_HEADERS`) and rows of a table as the book prints it (``%g``)."""
    return ([BOOK_HEADERS.get(str(c), str(c)) for c in df.columns],
            [[f"{float(v):g}" for v in row] for row in df.itertuples(index=False)])


def plot_cnossos() -> Any:
    """Figure: (a) wheel, (b) track, (c) contact filter, ours against CNOSSOS-EU."""
    import matplotlib.pyplot as plt

    c = comparisons()
    fig, (a, b, d) = plt.subplots(1, 3, figsize=(13, 4.2), constrained_layout=True)
    w = c["wheel, example track"]
    a.semilogx(w.x, w.cnossos_db, "k-o", ms=3, label="CNOSSOS-EU $L_{H,VEH}$, 920 mm")
    a.semilogx(w.x, w.ours_db, "-s", ms=3, color=COLOURS["purple"],
               label="modal wheel, example track")
    a.semilogx(w.x, c["wheel, B5"].ours_db, "--", color=COLOURS["purple"],
               label="modal wheel, B5")
    a.set_title("(a) wheel, per axle")
    t = c["track example vs MH"]
    b.semilogx(t.x, t.cnossos_db, "k-o", ms=3, label="CNOSSOS-EU $L_{H,TR}$ MH (hard pads)")
    b.semilogx(t.x, c["track example vs MM"].cnossos_db, "k:", label="CNOSSOS-EU MM (medium)")
    b.semilogx(t.x, t.ours_db, "-s", ms=3, color=COLOURS["blue"], label="example track")
    b.semilogx(t.x, c["track B5 vs MH"].ours_db, "--", color=COLOURS["blue"], label="B5 (fit)")
    b.set_title("(b) track (rail + sleeper), per axle")
    for ax in (a, b):
        ticks = [100, 200, 500, 1000, 2000, 5000]
        ax.set_xticks(ticks, [f"{x:g}" for x in ticks])
        ax.minorticks_off()
        ax.set_xlabel("Frequency [Hz]")
        ax.set_ylabel("$L_H$ [dB re 1 pW for 0 dB re 1 µm]")
    for key, col in (("filter 50 kN", COLOURS["vermillion"]), ("filter 100 kN", COLOURS["sky"])):
        f = c[key]
        load = key.split()[1]
        d.semilogx(f.x, f.cnossos_db, "-o", ms=3, color=col, label=f"A3, {load} kN")
        d.semilogx(f.x, f.ours_db, "--", color=col, label=f"ours (eq. N2), {load} kN")
    d.set_xlim(200, 0.8)
    wt = [200, 100, 50, 20, 10, 5, 2, 1]
    d.set_xticks(wt, [f"{x:g}" for x in wt])
    d.minorticks_off()
    d.set_ylim(-50, 2)
    d.set_xlabel("Wavelength [mm]")
    d.set_ylabel("Contact filter [dB]")
    d.set_title("(c) contact filter, 920 mm wheel")
    for ax, loc in ((a, "upper left"), (b, "upper left"), (d, "lower left")):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc=loc)
    return fig


@lru_cache(maxsize=1)
def cnossos_predictions() -> tuple[PredictedEffect, ...]:
    """The model variant with ``Contact(wheel="cnossos")`` on every section (own roughness)."""
    tracks = section_tracks()
    rough = {s: load_rail_roughness(s) for s in tracks}
    return tuple(p for p in predicted_effects(
        {s: chain_response(t, Contact(wheel="cnossos")) for s, t in tracks.items()}, rough)
        if p.variant == "model")


def effect_table() -> pd.DataFrame:
    """Measured vs predicted [dB(A)]: model, hybrid (modal wheel) and model_cnossos_wheel."""
    pred = {(p.section, p.train_type, p.variant): p.effect_dba for p in damper_predictions()}
    cn = {(p.section, p.train_type): p for p in cnossos_predictions()}
    rows = []
    for e in measured_effects():
        k = (e.section, e.train_type)
        rows.append({"section": e.section, "product": e.product, "train": e.train_type,
                     "n": e.n_passbys, "measured_dBA": round(e.effect_dba, 2),
                     "measured_sd_dBA": round(e.std_dba, 2),
                     "model_dBA": round(pred[(*k, "model")], 2),
                     "hybrid_dBA": round(pred[(*k, "hybrid")], 2),
                     f"{CNOSSOS_VARIANT}_dBA": round(cn[k].effect_dba, 2),
                     "cnossos band effect range [dB]":
                         f"{cn[k].band_effect_db.min():.1f} to {cn[k].band_effect_db.max():.1f}"})
    return pd.DataFrame(rows)


def band_rms() -> dict[str, float]:
    """Per-band rms [dB] of predicted minus measured effect: model, hybrid, model_cnossos_wheel."""
    out = per_band_rms_db(list(damper_predictions()))
    out[CNOSSOS_VARIANT] = per_band_rms_db(list(cnossos_predictions()))["model"]
    return {k: round(v, 2) for k, v in out.items()}


def shape_rms() -> dict[str, float]:
    """B5's rms shape error [dB] with the modal, the mass-only and the CNOSSOS-EU wheel."""
    return {w: round(shape_comparison(contact=Contact(wheel=w)).rms_db, 2)
            for w in ("modal", "mass", "cnossos")}


def b5_shape_bands(wheel: str = "cnossos") -> pd.DataFrame:
    """B5 per band: predicted minus measured shape [dB] with ``wheel``, and the dominant part."""
    cmp = shape_comparison(contact=Contact(wheel=wheel))
    return pd.DataFrame({"band_hz": cmp.band_hz.astype(int),
                         "difference_db": (cmp.predicted - cmp.measured).mean(axis=0).round(1),
                         "dominant": cmp.dominant})


def mean_abs_difference(key: str, lo: float, hi: float) -> float:
    """Mean |ours - CNOSSOS-EU| [dB] of comparison ``key`` over ``lo <= x <= hi``."""
    c = comparisons()[key]
    keep = (c.x >= lo * (1 - 1e-9)) & (c.x <= hi * (1 + 1e-9))
    return float(np.mean(np.abs(c.difference_db[keep])))
