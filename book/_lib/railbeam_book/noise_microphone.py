"""Chapter 13, "At the trial's microphone" and the verdict (book only; issue 27).

The Niederwangen pass-bys through the microphone model (:mod:`railbeam.noise.passby_trial`):
each section's fitted track and roughness, every wheel of the train, the section's boundary
microphone, the ``full`` interval. Two model variants at the microphone:

* ``"microphone"`` -- the library's variant (``reproduce --json``): the chain's defaults (the
  FE wheel radiating by its BEM efficiencies, the coupled vertical-lateral contact, the rail's
  BEM power above the plane at its foot) heard with their BEM patterns (the rail's, the
  wheel's per family);
* ``"microphone, first links"`` -- the chain's first links in the same pass-by model: the ring
  wheel (radial modes only), the vertical contact alone, the rail as the equivalent cylinder
  with its cos^2 / sin^2 pattern and the wheel as a monopole.

The ballast is reflecting by default; :func:`ground_sensitivity` repeats it absorbing.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
import pandas as pd

from railbeam.noise.chain import TrackNoiseResponse, track_response
from railbeam.noise.effects import PredictedEffect, hybrid_sensitivity, predicted_effects
from railbeam.noise.excitation import RoughnessSpectrum, load_rail_roughness
from railbeam.noise.interaction import Contact
from railbeam.noise.passby import Ground
from railbeam.noise.passby_trial import (
    AbsoluteComparison,
    TrialLevels,
    absolute_comparison,
    microphone_effects,
    trial_levels,
)
from railbeam.noise.train import load_site
from railbeam.noise.trial import (
    DAMPER_SECTIONS,
    EFFECT_BANDS_HZ,
    REFERENCE,
    TRAIN_TYPES,
    load_passbys,
    measured_effects,
)
from railbeam.track.model import TrackModel
from railbeam_book import noise_chapter as nc
from railbeam_book.static_figures import COLOURS

#: the model variants at the microphone (module docstring)
MIC_VARIANTS = ("microphone", "microphone, first links")
#: the issue's goals (issue 27)
GOAL_ABSOLUTE_DBA = 2.0
GOAL_SHAPE_RMS_DB = 3.0
GOAL_EFFECT_DBA = 1.0


@lru_cache(maxsize=1)
def roughness() -> dict[str, RoughnessSpectrum]:
    """Each section's measured rail roughness (both firms, all campaigns)."""
    return {s: load_rail_roughness(s) for s in (REFERENCE, *DAMPER_SECTIONS)}


@lru_cache(maxsize=1)
def section_tracks() -> dict[str, TrackModel]:
    """The tracks of :func:`railbeam_book.noise_chapter.section_responses`."""
    from railbeam_book.dampers import fitted_models

    out = {REFERENCE: TrackModel(nc.b5_fit().params)}
    for s, (track, damper) in fitted_models().items():
        if s in DAMPER_SECTIONS:
            out[s] = TrackModel(track.replace(damper=damper))
    return out


@lru_cache(maxsize=1)
def default_responses() -> dict[str, TrackNoiseResponse]:
    """The sections' responses with the library's default links (the variant "microphone")."""
    return {s: track_response(track) for s, track in section_tracks().items()}


@lru_cache(maxsize=4)
def levels(variant: str = "microphone", ground: str = "reflecting") -> dict[str, TrialLevels]:
    """The modelled full-interval band Leq of every section and pass-by."""
    if variant not in MIC_VARIANTS:
        raise ValueError(f"variant must be one of {MIC_VARIANTS}, got {variant!r}")
    g = Ground(ground, load_site().sleeper_top_depth_m)
    if variant == MIC_VARIANTS[0]:
        return trial_levels(default_responses(), roughness(), ground=g)
    # the first links (nc.section_responses, nc.FIRST_LINKS) heard as they were: the rail's
    # cos^2 / sin^2 and a monopole wheel
    return trial_levels(nc.section_responses(), roughness(), ground=g,
                        rail_directivity="cylinder")


def b5_absolute(variant: str = "microphone", ground: str = "reflecting") -> AbsoluteComparison:
    """B5's modelled levels against its measured ones."""
    return absolute_comparison(levels(variant, ground)[REFERENCE])


def effects(variant: str = "microphone", ground: str = "reflecting") -> list[PredictedEffect]:
    """The damper effects at the microphones."""
    return microphone_effects(levels(variant, ground))


def b5_band_table(variant: str = "microphone") -> pd.DataFrame:
    """B5 per band, mean over the pass-bys of each train type: measured and modelled [dB(A)]."""
    pb = load_passbys()
    lev = levels(variant)[REFERENCE].effect_bands()
    cols: dict[str, Any] = {"band [Hz]": np.asarray(EFFECT_BANDS_HZ).astype(int)}
    for t in TRAIN_TYPES:
        m = pb.train_type == t
        cols[f"{t} measured"] = np.round(pb.band_dba[REFERENCE][m].mean(axis=0), 1)
        cols[f"{t} model"] = np.round(lev[m].mean(axis=0), 1)
        cols[f"{t} error"] = np.round((lev[m] - pb.band_dba[REFERENCE][m]).mean(axis=0), 1)
    return pd.DataFrame(cols).astype(object)


def b5_components_table(train_type: str = "IC") -> pd.DataFrame:
    """B5's modelled band Leq per component at its microphone [dB(A)], both variants.

    Mean over the pass-bys of ``train_type`` of each source type's A-weighted band Leq, and the
    component that dominates, per variant.
    """
    pb = load_passbys()
    m = pb.train_type == train_type
    cols: dict[str, Any] = {"band [Hz]": np.asarray(EFFECT_BANDS_HZ).astype(int)}
    for v, tag in zip(MIC_VARIANTS, ("", " (first)"), strict=True):
        lev = levels(v)[REFERENCE]
        keep = np.isin(np.round(lev.band_hz), EFFECT_BANDS_HZ)
        per = {c: (lev.leq_dba(c)[:, keep][m]) for c in lev.leq_db}
        energy = {c: 10 * np.log10(np.mean(10 ** (x / 10), axis=0)) for c, x in per.items()}
        for c in ("rail_vertical", "rail_lateral", "sleeper", "wheel"):
            if c in energy:
                cols[f"{c}{tag}"] = np.round(energy[c], 1)
        names = list(energy)
        cols[f"dominant{tag}"] = [names[i] for i in np.argmax(np.stack(
            [energy[c] for c in names]), axis=0)]
    return pd.DataFrame(cols).astype(object)


def b5_totals_table() -> pd.DataFrame:
    """B5 in dB(A) per train type and variant (reflecting and absorbing ballast), shape rms."""
    pb = load_passbys()
    meas = 10 * np.log10(np.sum(10 ** (pb.band_dba[REFERENCE] / 10), axis=1))
    rows = []
    for v in MIC_VARIANTS:
        for g in ("reflecting", "absorbing"):
            a = b5_absolute(v, g)
            rows.append([v, g, *(f"{meas[pb.train_type == t].mean():.1f}" for t in TRAIN_TYPES),
                         *(f"{a.by_train_type[t]:+.1f}" for t in TRAIN_TYPES),
                         f"{np.mean(a.total_error_dba):+.1f}", f"{a.shape_rms_db:.1f}"])
    return pd.DataFrame(rows, columns=["variant", "ballast", "IC measured", "Regio measured",
                                       "IC error", "Regio error", "all error",
                                       "shape rms [dB]"]).astype(object)


def effects_table() -> pd.DataFrame:
    """Per product x train type: measured and predicted effects [dB(A)] of every variant.

    "power" and "hybrid": the sound-power variants of :func:`railbeam.noise.predicted_effects`
    with the default links (:func:`default_responses`).
    """
    meas = {(e.section, e.train_type): e for e in measured_effects()}
    pred = {(p.section, p.train_type, p.variant): p.effect_dba
            for p in predicted_effects(default_responses(), roughness())}
    for v in MIC_VARIANTS:
        pred.update({(p.section, p.train_type, v): p.effect_dba for p in effects(v)})
        pred.update({(p.section, p.train_type, v + ", absorbing"): p.effect_dba
                     for p in effects(v, "absorbing")})
    names = ["model", "hybrid", *MIC_VARIANTS, MIC_VARIANTS[0] + ", absorbing",
             MIC_VARIANTS[1] + ", absorbing"]
    short = ["power", "hybrid", "mic.", "mic. first", "mic. abs.", "mic. first abs."]
    rows = []
    for (s, t), e in meas.items():
        rows.append([f"{s} {e.product}", t, f"{e.effect_dba:.2f} ± {e.std_dba:.2f}",
                     *(f"{pred[(s, t, n)]:.2f}" for n in names)])
    return pd.DataFrame(rows, columns=["section", "train", "measured", *short]).astype(object)


def error_table() -> pd.DataFrame:
    """Per product x train type and microphone variant: dB(A) error and rms per band [dB]."""
    meas = {(e.section, e.train_type): e for e in measured_effects()}
    rows = []
    for s, product in DAMPER_SECTIONS.items():
        for t in TRAIN_TYPES:
            m = meas[(s, t)]
            row = [f"{s} {product}", t]
            for v in MIC_VARIANTS:
                p = next(p for p in effects(v) if p.section == s and p.train_type == t)
                row += [f"{p.effect_dba - m.effect_dba:+.2f}",
                        f"{np.sqrt(np.mean((p.band_effect_db - m.band_effect_db) ** 2)):.2f}"]
            rows.append(row)
    return pd.DataFrame(rows, columns=["section", "train", "mic. error", "mic. band rms",
                                       "first links error", "first links band rms"]
                        ).astype(object)


def hybrid_table() -> pd.DataFrame:
    """The hybrid's conclusions for each definition of its scale K (issue 27 point 3)."""
    sens = hybrid_sensitivity(default_responses(), roughness())
    meas = {f"{e.section} {e.train_type}": e.effect_dba for e in measured_effects()}
    rows = [["measured", *(f"{meas[k]:.2f}" for k in _keys()), "-", "-"]]
    for scale, r in sens.items():
        rows.append([scale, *(f"{r[k]:.2f}" for k in _keys()),
                     f"{100 * r['wheel_share_b5']:.0f} %", f"{r['per_band_rms_db']:.2f}"])
    return pd.DataFrame(rows, columns=["K from", *(_label(k) for k in _keys()),
                                       "B5 wheel share", "band rms [dB]"]).astype(object)


def _keys() -> list[str]:
    return [f"{s} {t}" for s in DAMPER_SECTIONS for t in TRAIN_TYPES]


def _label(key: str) -> str:
    s, t = key.split()
    return f"{DAMPER_SECTIONS[s]} {t}"


def plot_microphone() -> Any:
    """Figure: B5 at its microphone and the damper effects there.

    (a) B5's absolute band levels per train type, measured and modelled; (b), (c) the damper
    effects per band for the IC and the Regio trains, measured and by both microphone variants.
    """
    import matplotlib.pyplot as plt

    pb = load_passbys()
    f = np.asarray(EFFECT_BANDS_HZ, float)
    fig, (a, *effect_axes) = plt.subplots(1, 3, figsize=(14, 4.4), constrained_layout=True)
    for t, mk in zip(TRAIN_TYPES, ("o", "s"), strict=True):
        m = pb.train_type == t
        a.semilogx(f, pb.band_dba[REFERENCE][m].mean(axis=0), "k" + mk + "-", ms=3,
                   label=f"{t}, measured")
        for v, col in zip(MIC_VARIANTS, (COLOURS["blue"], COLOURS["vermillion"]), strict=True):
            a.semilogx(f, levels(v)[REFERENCE].effect_bands()[m].mean(axis=0), mk + "--",
                       ms=3, color=col, label=f"{t}, {v}")
    a.set_ylabel("band Leq [dB(A) re 20 uPa]")
    a.set_title("(a) B5 at its microphone, mean over pass-bys")
    cols = {"B2": COLOURS["orange"], "B3": COLOURS["green"], "B4": COLOURS["purple"]}
    for b, t, letter in zip(effect_axes, TRAIN_TYPES, "bc", strict=True):
        meas = {e.section: e for e in measured_effects() if e.train_type == t}
        for s, e in meas.items():
            b.semilogx(f, e.band_effect_db, "-o", ms=3, color=cols[s],
                       label=f"{DAMPER_SECTIONS[s]}, measured")
            for v, ls in zip(MIC_VARIANTS, ("--", ":"), strict=True):
                p = next(p for p in effects(v) if p.section == s and p.train_type == t)
                b.semilogx(f, p.band_effect_db, ls, color=cols[s],
                           label=f"{DAMPER_SECTIONS[s]}, {'mic.' if ls == '--' else 'first'}")
        b.axhline(0, color="0.5", lw=0.6)
        b.set_ylabel("B5 minus section [dB]")
        b.set_title(f"({letter}) damper effect per band, {t}")
    ticks = [200, 500, 1000, 2000, 5000]
    for ax in (a, *effect_axes):
        ax.set_xlabel("Frequency [Hz]")
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
        ax.minorticks_off()
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
    return fig


def verdict() -> pd.DataFrame:
    """The issue's goals against the numbers, per microphone variant (reflecting ballast)."""
    meas = {(e.section, e.train_type): e.effect_dba for e in measured_effects()}
    rows = []
    for v in MIC_VARIANTS:
        a = b5_absolute(v)
        eff = effects(v)
        worst = max(abs(p.effect_dba - meas[(p.section, p.train_type)]) for p in eff)
        by_type = {t: sorted(((p.effect_dba, p.product) for p in eff if p.train_type == t),
                             reverse=True)[0][1] for t in TRAIN_TYPES}
        err = max(abs(x) for x in a.by_train_type.values())
        rows += [[v, f"B5 within ±{GOAL_ABSOLUTE_DBA:g} dB(A)", f"{err:.1f} (worst type)",
                  _met(err <= GOAL_ABSOLUTE_DBA)],
                 [v, f"shape rms ≤ {GOAL_SHAPE_RMS_DB:g} dB", f"{a.shape_rms_db:.1f}",
                  _met(a.shape_rms_db <= GOAL_SHAPE_RMS_DB)],
                 [v, f"effects within ±{GOAL_EFFECT_DBA:g} dB(A)", f"{worst:.2f} (worst)",
                  _met(worst <= GOAL_EFFECT_DBA)],
                 [v, "STRAIL ranked first", ", ".join(f"{t}: {p}" for t, p in by_type.items()),
                  _met(all(p == "STRAIL" for p in by_type.values()))]]
    return pd.DataFrame(rows, columns=["variant", "goal", "value", "met"]).astype(object)


def _met(ok: bool) -> str:
    return "yes" if ok else "no"


def filter_sensitivity(models: tuple[str, ...] = ("circle", "ellipse", "distributed")
                       ) -> pd.DataFrame:
    """The "microphone" variant with each contact filter: B5's errors and the damper effects.

    The contact filter of :func:`railbeam.noise.chain.predict` per ``Contact.filter_model``
    (the circle of the equivalent radius, the default; the ellipse's along-rail semi-axis; the
    distributed filter over the ellipse), with the Hertzian ellipse's stiffness for the latter
    two; every other link the library's default. Nothing is fitted: each row is one model.
    """
    rows = []
    for fm in models:
        c = Contact() if fm == "circle" else Contact(shape="ellipse", filter_model=fm)
        resp = {s: track_response(t, c) for s, t in section_tracks().items()}
        lev = trial_levels(resp, roughness(), ground=Ground("reflecting",
                                                            load_site().sleeper_top_depth_m))
        a = absolute_comparison(lev[REFERENCE])
        eff = {(p.section, p.train_type): p.effect_dba for p in microphone_effects(lev)}
        rows.append([fm, *(f"{a.by_train_type[t]:+.1f}" for t in TRAIN_TYPES),
                     f"{a.shape_rms_db:.1f}",
                     *(f"{eff[(s, t)]:.2f}" for s in DAMPER_SECTIONS for t in TRAIN_TYPES)])
    cols = ["contact filter", *(f"B5 {t} error" for t in TRAIN_TYPES), "shape rms [dB]",
            *(f"{DAMPER_SECTIONS[s]} {t}" for s in DAMPER_SECTIONS for t in TRAIN_TYPES)]
    return pd.DataFrame(rows, columns=cols).astype(object)
