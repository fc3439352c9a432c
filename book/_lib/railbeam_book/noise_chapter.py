"""Chapter "Rolling noise: from rail vibration to the wayside" (book only).

The reference section B5 of the Niederwangen trial: its own track fit to its September 2012 decay
rates (:func:`b5_fit`, the "main" variant of the chapter "The test track": same free parameters,
bounds, band and excluded bands, fitted to B5's two rails instead of the site mean), its measured
rail roughness (energy mean over rails, campaigns and firms), the pass-bys' speeds; the rolling
noise chain of :mod:`railbeam.noise`; the measured damper effects; a static explorer of train
speed x wheel roughness.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from railbeam.noise.chain import (
    COMPONENTS,
    NoisePrediction,
    Radiators,
    TrackNoiseResponse,
    predict,
    track_response,
)
from railbeam.noise.effects import (
    HYBRID_FLOOR_DB,
    VARIANTS,
    PredictedEffect,
    hybrid_wheel,
    per_band_rms_db,
    predicted_effects,
)
from railbeam.noise.excitation import (
    DEFAULT_WHEEL_ROUGHNESS_DB,
    RoughnessSpectrum,
    energy_sum_db,
    load_rail_roughness,
)
from railbeam.noise.interaction import Contact
from railbeam.noise.trial import (
    DAMPER_SECTIONS,
    EFFECT_BANDS_HZ,
    Passbys,
    load_passbys,
    measured_effects,
    measured_shape_db,
)
from railbeam.noise.wheel import ModalWheel
from railbeam.track.fitting import FitResult, fit_track
from railbeam.track.io import write_text_atomic
from railbeam.track.measurements import TrackMeasurement
from railbeam.track.model import TrackModel
from railbeam_book.dampers import REFERENCE_SECTION, fitted_models, load_campaigns
from railbeam_book.niederwangen import (
    NIEDERWANGEN_BAND_HZ,
    NIEDERWANGEN_BOUNDS,
    NIEDERWANGEN_EXCLUDE,
    niederwangen_parameters,
    refit_cli,
)
from railbeam_book.static_figures import COLOURS, Panel, Parameter, StaticExplorer, Trace

COMPONENT_LABELS = {"rail_vertical": "rail, vertical", "rail_lateral": "rail, lateral",
                    "sleeper": "sleepers", "wheel": "wheel (radial modes)"}
COMPONENT_COLOURS = {"rail_vertical": COLOURS["blue"], "rail_lateral": COLOURS["orange"],
                     "sleeper": COLOURS["green"], "wheel": COLOURS["purple"],
                     "total": COLOURS["black"]}


def b5_measurement(campaign: str = "2012-09") -> TrackMeasurement:
    """B5's decay rates of one campaign.

    Per band and direction the mean of its two rails, with their min and max (the format of
    ``data/niederwangen_tdr.csv``).
    """
    curves = [c for c in load_campaigns() if c.section == REFERENCE_SECTION
              and c.campaign == campaign]
    band, direction, mean, lo, hi = [], [], [], [], []
    for d in ("vertical", "lateral"):
        cc = [c for c in curves if c.direction == d]
        if not cc:
            raise ValueError(f"no {d} decay-rate curve of {REFERENCE_SECTION} in {campaign}")
        rates = np.array([c.decay_rate_db_per_m for c in cc])
        band += list(cc[0].band_hz)
        direction += [d] * rates.shape[1]
        mean += list(rates.mean(axis=0))
        lo += list(rates.min(axis=0))
        hi += list(rates.max(axis=0))
    n = len(band)
    return TrackMeasurement(np.array(band), np.array(direction), np.array(mean),
                            np.full(n, np.nan), np.array(lo), np.array(hi),
                            (f"{REFERENCE_SECTION} {campaign}, mean of both rails",),
                            f"niederwangen_tdr_campaigns.csv {REFERENCE_SECTION} {campaign}")


@lru_cache(maxsize=1)
def b5_fit(n_starts: int = 2) -> FitResult:
    """B5's own 7-DOF track fit to its 2012 decay rates (a few seconds)."""
    return fit_track(b5_measurement(), "beam", NIEDERWANGEN_BOUNDS,
                     base=niederwangen_parameters(), band_range_hz=NIEDERWANGEN_BAND_HZ,
                     exclude=NIEDERWANGEN_EXCLUDE, n_starts=n_starts)


#: The chain's first links, which the chapter's sections from "The chain" to "Against
#: CNOSSOS-EU" build and test: the ring wheel (``Contact(wheel="modal")``), the rail as the
#: equivalent cylinder, the vertical contact alone, 400 interaction points per band (enough for
#: the ring wheel's loss factor 1e-3). The library's defaults are the links the later sections
#: compute from geometry (the FE wheel, the BEM rail, the coupled contact).
FIRST_LINKS = {"radiators": Radiators(rail_model="cylinder"), "interaction_model": "vertical",
               "wheel_points_per_band": 400}


def chain_response(track: TrackModel, contact: Contact | None = None, method: str = "decay"
                   ) -> TrackNoiseResponse:
    """:func:`railbeam.noise.track_response` with the first links (:data:`FIRST_LINKS`).

    ``contact`` defaults to the ring wheel, ``Contact(wheel="modal")``.
    """
    c = Contact(wheel="modal") if contact is None else contact
    return track_response(track, c, method=method, **FIRST_LINKS)  # type: ignore[arg-type]


@lru_cache(maxsize=2)
def b5_response(method: str = "decay") -> TrackNoiseResponse:
    """The chain's track part for B5's fitted track (the first links)."""
    return chain_response(TrackModel(b5_fit().params), method=method)


@lru_cache(maxsize=1)
def b5_roughness() -> RoughnessSpectrum:
    """B5's rail roughness, energy mean over both rails, all campaigns and both firms."""
    return load_rail_roughness(REFERENCE_SECTION)


@dataclass(frozen=True)
class ShapeComparison:
    """Predicted vs measured spectral shape of B5 per pass-by.

    Both A-weighted and normalised to the A-weighted total over :data:`EFFECT_BANDS_HZ`.
    """

    band_hz: np.ndarray
    predicted: np.ndarray  # (np, nb)
    measured: np.ndarray  # (np, nb)
    dominant: np.ndarray  # (nb,) component loudest at the mean speed
    prediction: NoisePrediction
    passbys: Passbys

    @property
    def rms_db(self) -> float:
        """Rms over pass-bys and bands of predicted minus measured shape [dB]."""
        return float(np.sqrt(np.mean((self.predicted - self.measured) ** 2)))


def _effect_band_mask(band_hz: np.ndarray) -> np.ndarray:
    return np.isin(np.round(band_hz), EFFECT_BANDS_HZ)


def shape_comparison(wheel_roughness_db: float = DEFAULT_WHEEL_ROUGHNESS_DB,
                     method: str = "decay", roughness: RoughnessSpectrum | None = None,
                     contact: Contact | None = None,
                     response: TrackNoiseResponse | None = None) -> ShapeComparison:
    """B5's chain at every pass-by's speed vs the measured A-weighted spectra.

    Args:
        wheel_roughness_db: assumed wheel roughness [dB re 1 um].
        method: "decay" or "numerical" (:func:`railbeam.noise.track_response`).
        roughness: rail roughness (default :func:`b5_roughness`, all firms and campaigns).
        contact: the contact and wheel (default: the modal wheel of :func:`b5_response`).
        response: B5's response to use instead (e.g. with the library's default links;
            ``method`` and ``contact`` are then unused).
    """
    pb = load_passbys()
    rough = b5_roughness() if roughness is None else roughness
    if response is not None:
        resp = response
    else:
        resp = b5_response(method) if contact is None else chain_response(
            TrackModel(b5_fit().params), contact, method=method)
    pred = predict(resp, rough, pb.speed_kmh / 3.6, wheel_roughness_db)
    keep = _effect_band_mask(pred.band_hz)
    lev = pred.level_db()[:, keep]
    shape = lev - energy_sum_db(lev, axis=-1)[:, None]
    mean_speed = predict(resp, rough, float(np.mean(pb.speed_kmh)) / 3.6, wheel_roughness_db)
    return ShapeComparison(pred.band_hz[keep], shape, measured_shape_db(pb),
                           mean_speed.dominant()[0][keep], pred, pb)


def shape_table(cmp: ShapeComparison) -> pd.DataFrame:
    """Per band: mean predicted and measured shape, their difference, the dominant component."""
    d = cmp.predicted - cmp.measured
    return pd.DataFrame({"band_hz": cmp.band_hz.astype(int),
                         "predicted_db": cmp.predicted.mean(axis=0).round(1),
                         "measured_db": cmp.measured.mean(axis=0).round(1),
                         "measured_sd_db": cmp.measured.std(axis=0, ddof=1).round(1),
                         "difference_db": d.mean(axis=0).round(1),
                         "dominant": [COMPONENT_LABELS[c] for c in cmp.dominant]})


def effects_table() -> pd.DataFrame:
    """Measured damper effects (B5 minus section, same pass-by, full interval), dB(A)."""
    return pd.DataFrame([{"section": e.section, "product": e.product, "train": e.train_type,
                          "n_passbys": e.n_passbys, "effect_dBA": round(e.effect_dba, 2),
                          "sd_dBA": round(e.std_dba, 2), "min_dBA": round(e.min_dba, 2),
                          "max_dBA": round(e.max_dba, 2)} for e in measured_effects()])


def band_effects_table() -> pd.DataFrame:
    """Measured effect per band (mean over pass-bys) [dB], one column per section and train."""
    cols: dict[str, Any] = {"band_hz": list(EFFECT_BANDS_HZ)}
    for e in measured_effects():
        cols[f"{e.section} {e.product} {e.train_type}"] = e.band_effect_db.round(1)
    return pd.DataFrame(cols).astype({"band_hz": int})


def roughness_sensitivity() -> pd.DataFrame:
    """Rms shape error of B5 with the roughness of each firm (and both) as the input."""
    rows = []
    for label, firm in (("both firms (used)", None), ("MBBM only", "MBBM"),
                        ("ACCON only", "ACCON")):
        c = shape_comparison(roughness=load_rail_roughness(REFERENCE_SECTION, firm))
        rows.append({"rail roughness": label, "shape_rms_db": round(c.rms_db, 2),
                     "mean_total_dBA": round(float(np.mean(c.prediction.total_dba())), 1)})
    return pd.DataFrame(rows)


def wheel_sensitivity(levels_db: tuple[float, ...] = (-15.0, -10.0, -5.0, 0.0, 5.0)
                      ) -> pd.DataFrame:
    """Rms shape error and the total level change with the assumed wheel roughness."""
    rows = []
    ref = None
    for lw in levels_db:
        c = shape_comparison(lw)
        tot = float(np.mean(c.prediction.total_dba()))
        ref = tot if ref is None else ref
        rows.append({"wheel_roughness_db": lw, "shape_rms_db": round(c.rms_db, 2),
                     "total_change_dBA": round(tot - ref, 2)})
    return pd.DataFrame(rows)


def plot_shape(cmp: ShapeComparison) -> Any:
    """Figure: measured (mean and range over pass-bys) vs predicted shape, and components."""
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    f = cmp.band_hz
    a.fill_between(f, cmp.measured.min(axis=0), cmp.measured.max(axis=0), color="0.85",
                   label="measured, range over pass-bys")
    a.plot(f, cmp.measured.mean(axis=0), "k-o", ms=3, label="measured, mean")
    a.plot(f, cmp.predicted.mean(axis=0), "-s", ms=3, color=COLOURS["vermillion"],
           label="predicted (B5 fit, B5 roughness)")
    keep = _effect_band_mask(cmp.prediction.band_hz)
    tot = cmp.prediction.total_dba()
    for c in COMPONENTS:
        lev = cmp.prediction.level_db(c)[:, keep] - tot[:, None]
        b.plot(f, lev.mean(axis=0), color=COMPONENT_COLOURS[c], label=COMPONENT_LABELS[c])
    b.plot(f, cmp.predicted.mean(axis=0), color="k", lw=2, label="total")
    for ax, t in ((a, "(a) B5 spectral shape"), (b, "(b) predicted components")):
        ax.set_xscale("log")
        ticks = [200, 500, 1000, 2000, 5000]
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
        ax.minorticks_off()
        ax.set_xlabel("Frequency [Hz]")
        ax.set_ylabel("Level re A-weighted total [dB]")
        ax.set_title(t)
        ax.set_ylim(-40, 0)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=9)
    return fig


def roughness_curves(section: str = REFERENCE_SECTION) -> dict[str, RoughnessSpectrum]:
    """A section's rail roughness per firm and campaign (energy mean over its two rails)."""
    out = {}
    for firm, campaigns in (("MBBM", (1, 2, 3, 4)), ("ACCON", (1,))):
        for c in campaigns:
            try:
                out[f"{firm} {c}"] = load_rail_roughness(section, firm, c)
            except ValueError:
                continue
    return out


def firm_difference_db(section: str = REFERENCE_SECTION) -> pd.DataFrame:
    """MBBM (energy mean of its campaigns) minus ACCON per wavelength band both measured [dB]."""
    m, a = load_rail_roughness(section, "MBBM"), load_rail_roughness(section, "ACCON")
    lam = np.intersect1d(np.round(m.wavelength_m, 6), np.round(a.wavelength_m, 6))
    dm = np.interp(lam, m.wavelength_m, m.level_db)
    da = np.interp(lam, a.wavelength_m, a.level_db)
    return pd.DataFrame({"wavelength_cm": np.round(lam * 100, 2), "MBBM_db": dm.round(1),
                         "ACCON_db": da.round(1), "MBBM_minus_ACCON_db": (dm - da).round(1)})


def plot_roughness(section: str = REFERENCE_SECTION,
                   wheel_db: float = DEFAULT_WHEEL_ROUGHNESS_DB) -> Any:
    """Figure: the section's rail roughness per firm and campaign, the mean used, the wheel."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    colours = [COLOURS["blue"], COLOURS["sky"], COLOURS["teal"], COLOURS["purple"]]
    for (name, spec), col in zip(roughness_curves(section).items(), colours + [COLOURS["orange"]],
                                 strict=False):
        ax.plot(spec.wavelength_m * 100, spec.level_db, "-o", ms=3, color=col, lw=1.2,
                label=name)
    mean = load_rail_roughness(section)
    ax.plot(mean.wavelength_m * 100, mean.level_db, "k-", lw=2.5, label="energy mean (used)")
    ax.axhline(wheel_db, color=COLOURS["vermillion"], ls="--", label="wheel (assumed)")
    ax.set_xscale("log")
    ax.invert_xaxis()
    ticks = [0.2, 0.5, 1, 2, 5, 10, 20]
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    ax.set_xlabel("Wavelength [cm]")
    ax.set_ylabel("Roughness [dB re 1 µm]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9, ncol=2)
    return fig


def noise_explorer(speeds_kmh: tuple[float, ...] = (80.0, 100.0, 120.0, 140.0, 160.0),
                   wheel_db: tuple[float, ...] = (-15.0, -10.0, -5.0, 0.0, 5.0)
                   ) -> StaticExplorer:
    """Static explorer.

    A-weighted sound power per band of each component of B5 (per wheel), over train speed x wheel
    roughness level (precomputed; the track part is computed once).
    """
    resp = b5_response()
    rough = b5_roughness()
    params = (Parameter("speed", "train speed", "km/h", speeds_kmh, 140.0),
              Parameter("wheel", "wheel roughness", "dB re 1 µm", wheel_db,
                        DEFAULT_WHEEL_ROUGHNESS_DB))
    traces = tuple(Trace(COMPONENT_LABELS[c], 0, COMPONENT_COLOURS[c]) for c in COMPONENTS) + \
        (Trace("total", 0, COMPONENT_COLOURS["total"], width=3.0),)
    values = np.full((len(speeds_kmh), len(wheel_db), len(traces), resp.band_hz.size), np.nan)
    for j, lw in enumerate(wheel_db):
        p = predict(resp, rough, np.array(speeds_kmh) / 3.6, lw)
        for k, c in enumerate(COMPONENTS):
            values[:, j, k] = p.level_db(c)
        values[:, j, len(COMPONENTS)] = p.level_db()
    panels = (Panel("A-weighted sound power per wheel-rail contact", "Frequency [Hz]",
                    "L<sub>W</sub> [dB(A) re 1 pW]", y_range=(40, 110)),)
    return StaticExplorer("rolling_noise", "Rolling-noise explorer (B5)", params,
                          resp.band_hz, traces, panels, values, height_px=560)


VARIANT_LABELS = {"model": "model (rail, sleepers and modal wheel modelled)",
                  "hybrid": "hybrid (wheel from B5's measurement, held fixed)"}
VARIANT_COLOURS = {"model": COLOURS["vermillion"], "hybrid": COLOURS["blue"]}


@lru_cache(maxsize=1)
def section_responses() -> dict[str, TrackNoiseResponse]:
    """The chain's track part per section.

    B5 with its own fit (:func:`b5_response`), B2-B4 with their fitted track and damper
    (:func:`railbeam_book.dampers.fitted_models`).
    """
    out = {REFERENCE_SECTION: b5_response()}
    for s, (track, damper) in fitted_models().items():
        if s in DAMPER_SECTIONS:
            out[s] = chain_response(TrackModel(track.replace(damper=damper)))
    return out


@lru_cache(maxsize=1)
def damper_predictions() -> tuple[PredictedEffect, ...]:
    """Predicted effects, both variants (:func:`railbeam.noise.effects.predicted_effects`).

    Each section has its own roughness (both firms, all campaigns, as for B5).
    """
    rough = {s: load_rail_roughness(s) for s in (REFERENCE_SECTION, *DAMPER_SECTIONS)}
    return tuple(predicted_effects(section_responses(), rough))


def damper_effect_table() -> pd.DataFrame:
    """Per section and train type: measured (mean, sd) and predicted (both variants) dB(A)."""
    pred = {(p.section, p.train_type, p.variant): p for p in damper_predictions()}
    rows = []
    for e in measured_effects():
        row: dict[str, Any] = {"section": e.section, "product": e.product, "train": e.train_type,
                               "n": e.n_passbys, "measured_dBA": round(e.effect_dba, 2),
                               "measured_sd_dBA": round(e.std_dba, 2)}
        for v in VARIANTS:
            row[f"{v}_dBA"] = round(pred[(e.section, e.train_type, v)].effect_dba, 2)
        rows.append(row)
    return pd.DataFrame(rows)


def damper_band_rms() -> dict[str, float]:
    """Per variant: rms of predicted minus measured per-band effects [dB]."""
    return {k: round(v, 2) for k, v in per_band_rms_db(list(damper_predictions())).items()}


def plot_damper_bands() -> Any:
    """Figure.

    Per section (columns) and train type (rows), the measured per-band effect (mean +- sd over the
    pass-bys) against both predicted variants.
    """
    import matplotlib.pyplot as plt

    pred = {(p.section, p.train_type, p.variant): p for p in damper_predictions()}
    meas = {(e.section, e.train_type): e for e in measured_effects()}
    fig, axes = plt.subplots(2, 3, figsize=(12, 7.0), sharex=True, sharey=True,
                             constrained_layout=True)
    f = np.array(EFFECT_BANDS_HZ, float)
    for i, t in enumerate(("IC", "Regio")):
        for j, (s, product) in enumerate(DAMPER_SECTIONS.items()):
            ax = axes[i, j]
            e = meas[(s, t)]
            ax.fill_between(f, e.band_effect_db - e.band_std_db, e.band_effect_db + e.band_std_db,
                            color="0.85", label="measured ± sd")
            ax.plot(f, e.band_effect_db, "k-o", ms=3, label="measured, mean")
            for v in VARIANTS:
                ax.plot(f, pred[(s, t, v)].band_effect_db, "-s", ms=3,
                        color=VARIANT_COLOURS[v], label=VARIANT_LABELS[v])
            ax.axhline(0, color="0.5", lw=0.8)
            ax.set_xscale("log")
            ticks = [200, 500, 1000, 2000, 5000]
            ax.set_xticks(ticks, [f"{x:g}" for x in ticks])
            ax.minorticks_off()
            ax.set_title(f"{s} {product}, {t} (n = {e.n_passbys})", fontsize=10)
            ax.grid(True, alpha=0.3)
            if i == 1:
                ax.set_xlabel("Frequency [Hz]")
            if j == 0:
                ax.set_ylabel("B5 minus section [dB]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=9)
    return fig


def effect_decomposition() -> pd.DataFrame:
    """Where the predicted effect comes from.

    Per section and variant, the mean over all pass-bys of the predicted effect [dB(A)] with only
    one ingredient of the section changed from B5's (its roughness; its undamped track; its damper
    on B5's track) and with all of them. The parts do not add exactly (levels are energy sums).
    """
    tracks = {s: fitted_models()[s] for s in DAMPER_SECTIONS}
    r5 = b5_response()
    b5p = b5_fit().params
    secs = (REFERENCE_SECTION, *DAMPER_SECTIONS)
    own = {s: load_rail_roughness(s) for s in secs}
    same = {s: own[REFERENCE_SECTION] for s in secs}
    cases = {
        "roughness only": ({s: r5 for s in secs}, own),
        "undamped track only": ({REFERENCE_SECTION: r5, **{
            s: chain_response(TrackModel(tracks[s][0])) for s in DAMPER_SECTIONS}}, same),
        "damper only (on B5's track)": ({REFERENCE_SECTION: r5, **{
            s: chain_response(TrackModel(b5p.replace(damper=tracks[s][1])))
            for s in DAMPER_SECTIONS}}, same),
        "all (the prediction)": (section_responses(), own)}
    rows = []
    for case, (resp, rough) in cases.items():
        pred = predicted_effects(resp, rough)
        for s in DAMPER_SECTIONS:
            row: dict[str, Any] = {"ingredient of the section": case, "section": s}
            for v in VARIANTS:
                row[f"{v}_dBA"] = round(float(np.mean(np.concatenate(
                    [p.per_passby_dba for p in pred if p.section == s and p.variant == v]))), 2)
            rows.append(row)
    return pd.DataFrame(rows)


def hybrid_wheel_share() -> dict[str, float]:
    """The hybrid's B5.

    The wheel's share of the A-weighted energy over the effect bands (mean over pass-bys, %) and the
    fraction of (pass-by, band) cells at the floor (%).
    """
    pb = load_passbys()
    pred = predict(b5_response(), b5_roughness(), pb.speed_kmh / 3.6)
    keep = _effect_band_mask(pred.band_hz)
    track = 10 * np.log10(sum(10 ** (pred.level_db(c)[:, keep] / 10)
                              for c in COMPONENTS if c != "wheel"))  # the hybrid replaces it
    wheel, k = hybrid_wheel(pb.band_dba[REFERENCE_SECTION], track)
    em = 10 ** (pb.band_dba[REFERENCE_SECTION] / 10) / k[:, None]
    at_floor = np.isclose(wheel, em * 10 ** (-HYBRID_FLOOR_DB / 10), rtol=1e-9)
    share = wheel.sum(axis=1) / (wheel + 1e-12 * 10 ** (track / 10)).sum(axis=1)
    return {"wheel_share_pct": round(float(100 * share.mean()), 1),
            "floored_pct": round(float(100 * at_floor.mean()), 1)}


def wheel_modes_table() -> pd.DataFrame:
    """The default modal wheel's radial modes: order n, f_n [Hz], modal mass M_n [kg] (eq. W1)."""
    n, fn, mn = ModalWheel().modes()
    return pd.DataFrame({"n (nodal diameters)": n, "f_n [Hz]": np.round(fn).astype(int),
                         "M_n at the contact [kg]": np.round(mn, 1)}).astype(object)


def plot_wheel_receptance() -> Any:
    """Figure: the wheel's receptance and its sound power on B5.

    (a) |alpha_w| of the modal wheel (eq. W2) and of the mass-only wheel, with the contact
    spring's 1/k_H; (b) the wheel's band sound power per unit roughness on B5, both wheels.
    """
    import matplotlib.pyplot as plt

    f = np.geomspace(100, 6000, 6000)
    w = ModalWheel()
    c = Contact()
    modal = b5_response()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    a.loglog(f, np.abs(w.receptance(f)), color=COMPONENT_COLOURS["wheel"], lw=1,
             label="wheel, modal (eq. W2)")
    a.loglog(f, 1 / (w.mass_kg * (2 * np.pi * f) ** 2), "k--", label="wheel, mass only")
    a.axhline(1 / c.stiffness_n_per_m, color=COLOURS["sky"], ls=":", label="contact, 1/k_H")
    a.set_ylim(1e-12, 1e-6)
    a.set_ylabel("|receptance| [m/N]")
    a.set_title("(a) wheel receptance at the contact")
    mass = chain_response(TrackModel(b5_fit().params), Contact(wheel="mass"))
    for resp, lab, ls in ((modal, "modal wheel", "-"), (mass, "mass-only wheel", "--")):
        assert resp.wheel_power_per_r2 is not None
        b.semilogx(resp.band_hz, 10 * np.log10(resp.wheel_power_per_r2), ls,
                   color=COMPONENT_COLOURS["wheel"], label=lab)
    b.set_ylabel("W / r² [dB re 1 W/m²]")
    b.set_title("(b) wheel sound power per unit roughness, B5")
    for ax in (a, b):
        ax.set_xlabel("Frequency [Hz]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=9)
    return fig


def wheel_model_sensitivity() -> pd.DataFrame:
    """The model variant's mean predicted effect [dB(A)] per section for other wheel data.

    The default modal wheel, the web stiffness halved / doubled (web thickness x0.5 / x2), the
    loss factor x0.1 / x10, and the mass-only wheel; each with B5's and every section's own
    tracks and roughness (all pass-bys, both train types pooled).
    """
    base = ModalWheel()
    cases = {"modal (default)": Contact(wheel="modal"),
             "web stiffness x0.5": Contact(wheel="modal", modal_wheel=replace(
                 base, web_thickness_m=base.web_thickness_m / 2)),
             "web stiffness x2": Contact(wheel="modal", modal_wheel=replace(
                 base, web_thickness_m=base.web_thickness_m * 2)),
             "loss factor 1e-4": Contact(wheel="modal", modal_wheel=replace(base,
                                                                            loss_factor=1e-4)),
             "loss factor 1e-2": Contact(wheel="modal", modal_wheel=replace(base,
                                                                            loss_factor=1e-2)),
             "mass only": Contact(wheel="mass")}
    secs = (REFERENCE_SECTION, *DAMPER_SECTIONS)
    tracks = {REFERENCE_SECTION: TrackModel(b5_fit().params), **{
        s: TrackModel(t.replace(damper=d)) for s, (t, d) in fitted_models().items()
        if s in DAMPER_SECTIONS}}
    rough = {s: load_rail_roughness(s) for s in secs}
    rows = []
    for case, c in cases.items():
        pred = predicted_effects({s: chain_response(tracks[s], c) for s in secs}, rough)
        row: dict[str, Any] = {"wheel": case}
        for s in DAMPER_SECTIONS:
            row[f"{s} model_dBA"] = round(float(np.mean(np.concatenate(
                [p.per_passby_dba for p in pred if p.section == s and p.variant == "model"]))),
                2)
        row["per-band rms (model) [dB]"] = round(per_band_rms_db(pred)["model"], 2)
        rows.append(row)
    return pd.DataFrame(rows)


def write_b5_fit(path: str | Path, n_starts: int = 2) -> str:
    """Write B5's own track fit (:func:`b5_fit`) as a cache.

    The cache is read by :func:`railbeam.noise.effects.load_section_tracks` (``reproduce``
    runs no fit).
    """
    fit = b5_fit(n_starts)
    write_text_atomic(Path(path), json.dumps(fit.to_dict(), indent=1) + "\n")
    return f"B5 track fit: rms {fit.rms_db:.2f} dB ({n_starts} starts)"


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m railbeam_book.noise_chapter --out FILE [--force] [--starts 2]``.

    Refit B5's track and write ``data/niederwangen_b5_track_fit.json`` (chapter default: 2 starts).
    """
    return refit_cli(argv, "python -m railbeam_book.noise_chapter",
                     "Fit B5's track to its Sept 2012 decay rates, write the cache.", 0,
                     lambda out, starts, _b: write_b5_fit(out, starts))


if __name__ == "__main__":
    raise SystemExit(main())
