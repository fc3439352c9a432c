"""Reproduction summary: the paper's quantitative claims beside what this model gives.

    python -m railbeam.reproduce [--json]

Every paper value here is *compared* with a value computed by the model; none is used as input.
Averages are arithmetic means of the mobility-magnitude ratio over 1200 log-spaced frequencies in
the stated range (equal weight per log-frequency step, as a reader reads the log-scaled figures).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from typing import Any

import numpy as np

from railbeam._units import db
from railbeam.bench import timed_run
from railbeam.cli import reader_went_away
from railbeam.core.decay import third_octave_bands, track_decay_rate
from railbeam.core.model import BeamModel, cut_on_formulas
from railbeam.core.periodic import DiscreteTrack
from railbeam.core.points import Direction
from railbeam.core.response import fit_x_db
from railbeam.core.section import load_section
from railbeam.core.support import RAIL_LOSS_FACTOR, load_support
from railbeam.core.timoshenko import TimoshenkoModel
from railbeam.core.waves import cut_on_frequencies
from railbeam.paper import K_Z_TIMOSHENKO_FIG8, PAPER_CUT_ON, PAPER_CUT_ON_FORMULA


def _ratio(a: np.ndarray, b: np.ndarray, freq_hz: np.ndarray, lo: float, hi: float) -> float:
    sel = (freq_hz >= lo) & (freq_hz <= hi)
    return float(np.mean(np.abs(a[sel]) / np.abs(b[sel])))


def _entry(ours: float, paper: float | None, range_hz: tuple[float, float] | None = None,
           note: str = "") -> dict[str, Any]:
    e: dict[str, Any] = {"ours": round(float(ours), 4), "paper": paper}
    if paper:
        e["difference_percent"] = round(100 * (float(ours) - paper) / abs(paper), 2)
    if range_hz is not None:
        e["range_hz"] = list(range_hz)
    if note:
        e["note"] = note
    return e


def shear_damping_effect(n_freq: int = 1200) -> dict[str, Any]:
    """How much ``damp_shear=True`` (G complex too) changes the point mobilities.

    The paper (section 3) damps only E, the package's default. Compared on ``n_freq``
    log-spaced frequencies from 10 Hz to 10 kHz (the grid of Figs. 6-8) and on a 1 Hz grid
    around the cut-on of the shear wave Ve/iv, with eta_r of section 3.

    Args:
        n_freq: number of log-spaced frequencies.

    Returns:
        The largest |20 log10(Y_paper / Y_damp_shear)| [dB] of each point mobility of Fig. 6
        and of the axial one at position 1, where it occurs [Hz], and the axial peak on the fine
        grid.
    """
    sec, sup = load_section(), load_support()
    f = np.logspace(1, 4, n_freq)
    paper = BeamModel(sec, sup, rail_loss_factor=RAIL_LOSS_FACTOR)
    shear = BeamModel(sec, sup, rail_loss_factor=RAIL_LOSS_FACTOR, damp_shear=True)
    out: dict[str, Any] = {}
    cases: tuple[tuple[str, int, Direction], ...] = (
        ("axial_pos1", 1, "axial"), ("vertical_pos1", 1, "vertical"),
        ("lateral_pos2", 2, "lateral"), ("vertical_pos4", 4, "vertical"))
    for key, pos, d in cases:
        diff = db(np.abs(paper.mobility(f, pos, d)) / np.abs(shear.mobility(f, pos, d)))
        k = int(np.argmax(np.abs(diff)))
        out[key] = {"max_abs_db": round(float(abs(diff[k])), 2), "at_hz": round(float(f[k]), 1)}
    fine = np.arange(4900.0, 5300.0, 1.0)
    diff = db(np.abs(paper.mobility(fine, 1, "axial"))
              / np.abs(shear.mobility(fine, 1, "axial")))
    k = int(np.argmax(np.abs(diff)))
    out["axial_pos1_1hz_grid"] = {"max_abs_db": round(float(abs(diff[k])), 2),
                                  "at_hz": float(fine[k])}
    out["note"] = ("largest |level difference| of the point mobility between the paper's damping "
                   "(only E complex, the default) and damp_shear=True; the paper's is higher at "
                   "the axial peak, the cut-on of the shear wave Ve/iv")
    return out


def summary(n_freq: int = 1200) -> dict[str, Any]:
    """Compute every reproduced number beside the paper's value (takes about a second).

    Args:
        n_freq: number of log-spaced frequencies from 10 Hz to 10 kHz.

    Returns:
        A JSON-ready dict: cut-on frequencies [Hz], mobility ratios of Fig. 6, X_dB of eq. (33)
        [dB], decay rates (eq. 35) [dB/m], the effect of ``damp_shear`` [dB], timing [s].
    """
    sec, sup = load_section(), load_support()
    f = np.logspace(1, 4, n_freq)
    full = (10.0, 10000.0)

    undamped = BeamModel(sec, sup.undamped())
    cut = {c.label: c.frequency_hz for c in cut_on_frequencies(undamped.waveguide)}
    formulas = cut_on_formulas(sec, sup)

    beam = BeamModel(sec, sup, rail_loss_factor=RAIL_LOSS_FACTOR)
    timing = min(timed_run(beam, f)[0] for _ in range(3))
    _, Y = timed_run(beam, f)
    ws = beam.waves(f)
    tv = TimoshenkoModel(sec, sup, "vertical", RAIL_LOSS_FACTOR)
    tl = TimoshenkoModel(sec, sup, "lateral", RAIL_LOSS_FACTOR)
    tl15 = TimoshenkoModel(sec, sup.replace(k_z=K_Z_TIMOSHENKO_FIG8), "lateral", RAIL_LOSS_FACTOR)
    Tv, Tl = tv.mobility(f, 1, "vertical"), tl.mobility(f, 2, "lateral")
    Tl15 = tl15.mobility(f, 2, "lateral")
    Yl1 = beam.mobility(f, 1, "lateral", waves=ws)

    rv, rl15 = tv.receptance(f, 1, "vertical"), tl15.receptance(f, 2, "lateral")
    rl40 = tl.receptance(f, 2, "lateral")
    xdb: dict[str, Any] = {}
    for pos, paper in ((3, -14.0), (4, -8.0)):
        cross = beam.receptance(f, pos, "vertical", 2, "lateral", waves=ws)
        fit = fit_x_db(f, cross, rv, rl15)
        fit40 = fit_x_db(f, cross, rv, rl40)
        xdb[f"pos{pos}_{10 * (pos - 2)}mm"] = {
            **_entry(fit.x_db, paper, full, "Timoshenko lateral k_z = 15.2 MN/m as in section 3.2"),
            "rounded": fit.x_db_rounded, "rms_residual_db": round(fit.rms_db, 2),
            "with_k_z_40MN_per_m": round(fit40.x_db, 2)}

    bands = third_octave_bands(100, 5000)
    dv = track_decay_rate(beam, bands, 4, "vertical")
    dl = track_decay_rate(beam, bands, 2, "lateral")
    return {
        "model": {"sleeper_spacing_m": sup.sleeper_spacing, "rail_loss_factor": RAIL_LOSS_FACTOR,
                  "rail_damping": "E(1 + i eta_r), G real (section 3)" if not beam.damp_shear
                  else "E and G both (1 + i eta_r)",
                  "pad_loss_factor": sup.eta_vertical, "mass_matrix": beam.mass_matrix,
                  "frequencies": f"{n_freq} log-spaced, 10 Hz - 10 kHz"},
        "cut_on_hz": {k: _entry(cut[k], v, note="exact xi = 0, supported undamped rail")
                      for k, v in PAPER_CUT_ON.items()},
        "cut_on_formula_hz": {k: _entry(formulas[k], v) for k, v in PAPER_CUT_ON_FORMULA.items()},
        "cut_on_formula_hz_printed_spacing_0_65m": {
            k: round(v, 2)
            for k, v in cut_on_formulas(sec, load_support(spacing="printed")).items()},
        "fig6a_beam_over_timoshenko": _entry(_ratio(Y["v1"], Tv, f, *full), 1.0, full,
                                             "paper: no differences"),
        "fig6b_beam_over_timoshenko": _entry(_ratio(Y["l2"], Tl, f, *full), 2.0, full,
                                             "paper: Timoshenko on average a factor of 2 smaller"),
        "fig6b_beam_over_timoshenko_kz_15_2": _entry(_ratio(Y["l2"], Tl15, f, *full), 2.0, full,
                                                     "Timoshenko k_z = 15.2 MN/m"),
        "fig6c_beam_over_timoshenko": _entry(_ratio(Y["v4"], Tv, f, *full), 1.10, full,
                                             "paper: beam higher by 10 % on average"),
        "fig6d_pos1_over_pos2": _entry(_ratio(Yl1, Y["l2"], f, 10.0, 1400.0), 1.10,
                                       (10.0, 1400.0),
                                       "paper: about 10 % at lower frequencies (beam model)"),
        "x_db": xdb,
        "decay_rate_db_per_m": {
            "bands_hz": bands.nominal_hz.tolist(),
            "vertical_pos4": np.round(dv, 3).tolist(), "lateral_pos2": np.round(dl, 3).tolist()},
        "damp_shear_effect_db": shear_damping_effect(n_freq),
        "timing_s": {"ours": round(timing, 4), "paper": 12.0,
                     "note": "waves + mobilities at positions 1, 2, 4 and axial at 1, 1200 "
                             "frequencies, best of 3 on this machine; paper: 12 s on a PC"},
        "discrete_support": _discrete_support(n_freq),
        "rolling_noise": rolling_noise_summary(),
        "noise_links": noise_links_summary(),
        "dampers": damper_summary(),
    }


def noise_links_summary() -> dict[str, Any]:
    """The links of the rolling-noise chain computed from geometry, from their caches (issue 25).

    Returns:
        {"wheel_modes_hz": [{"n", "family", "hz"}] of the FE wheel to 6 kHz
        (``data/wheel_fe_920_modes.csv``; families axial-0/1/2 by nodal circles, radial,
        circumferential), "wheel_fe_vs_3d_max_rel": largest relative difference of the 3D
        quarter wheel's frequencies from the axisymmetric ones (``data/wheel_fe3d_920_modes.csv``),
        "wheel_vs_cnossos_rms_db": rms 500 Hz - 5 kHz of the FE wheel's sound power per unit
        roughness per axle (coupled contact on B5's fitted track, BEM efficiencies) minus
        CNOSSOS-EU L_H,VEH of the 920 mm wheel, "wheel_vs_cnossos_db": the same per band,
        "rail_sigma_circle_max_rel": the rail BEM on a circle against eq. (N8),
        "contact_semi_axes_mm": {"along", "across"} of the default contact's Hertzian ellipse}.
    """
    import csv

    from railbeam._data import data_file
    from railbeam.noise.cnossos import PER_AXLE_DB, wheel_transfer_db
    from railbeam.noise.coupled_chain import coupled_track_response
    from railbeam.noise.effects import load_section_tracks
    from railbeam.noise.interaction import Contact
    from railbeam.noise.rail_radiation import circle_check_max_rel
    from railbeam.noise.wheel_fe_modes import FEWheel, read_modes
    from railbeam.track.model import TrackModel

    t = read_modes()
    order = np.argsort(t.freq_hz, kind="stable")
    modes: list[dict[str, Any]] = [
        {"n": int(t.n[i]), "hz": round(float(t.freq_hz[i]), 1),
         "family": f"axial-{min(int(t.nodal_circles[i]), 2)}" if t.family[i] == "axial"
         else t.family[i]} for i in order]
    with open(data_file("wheel_fe3d_920_modes.csv"), encoding="utf-8") as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    fe3d = max(abs(float(r["frequency_3d_hz"]) / float(r["frequency_axisymmetric_hz"]) - 1)
               for r in rows)
    contact = Contact(modal_wheel=FEWheel())
    r = coupled_track_response(TrackModel(load_section_tracks()["B5"]), contact)
    band = r.bands.nominal_hz
    diff = 10 * np.log10(r.wheel_power_per_r2) + PER_AXLE_DB - wheel_transfer_db(band, 920)
    keep = (band >= 500 * (1 - 1e-9)) & (band <= 5000 * (1 + 1e-9))
    e = Contact().ellipse
    return {"wheel_modes_hz": modes, "wheel_fe_vs_3d_max_rel": float(f"{fe3d:.3g}"),
            "wheel_vs_cnossos_rms_db": round(float(np.sqrt(np.mean(diff[keep] ** 2))), 2),
            "wheel_vs_cnossos_db": {f"{b:g}": round(float(d), 2)
                                    for b, d in zip(band[keep], diff[keep], strict=True)},
            "rail_sigma_circle_max_rel": float(f"{circle_check_max_rel():.3g}"),
            "contact_semi_axes_mm": {"along": round(1e3 * e.semi_axis_along_m, 3),
                                     "across": round(1e3 * e.semi_axis_across_m, 3)}}


def rolling_noise_summary() -> dict[str, Any]:
    """Measured and predicted damper effects of the Niederwangen trial (:mod:`railbeam.noise`).

    The tracks come from the caches (:func:`railbeam.noise.effects.load_section_tracks`: B5's own
    Sept 2012 fit, B2-B4 with their fitted track and damper); each section with its own measured
    rail roughness (both firms, all campaigns), at its own measured speed (B3/B4: the mean of B2's
    and B5's speeds of the pass-by, the data having none for them).

    Returns:
        {"<section> <product>": {"<train type>": {"measured_effect_dba": mean over pass-bys of
        B5 minus section (same pass-by, full interval) [dB(A)], "measured_sd_dba", "n_passbys",
        "predicted_effect_dba": {"model": ..., "hybrid": ..., "model_mass_wheel": ...,
        "model_cnossos_wheel": ..., "microphone": ...}
        [dB(A)]}}, "per_band_rms_db": {variant: rms over sections, train types and bands
        160 Hz - 5 kHz of predicted minus measured per-band effect}, "variants": {variant: what
        it uses}, "b5_absolute_error_dba": {"IC", "Regio", "all": mean over B5's pass-bys of
        the microphone model's A-weighted level minus the measured one}, "b5_shape_rms_db": rms
        over B5's pass-bys and bands of the spectral shapes' difference, "note": ...}.
    """
    from railbeam.noise.chain import track_response
    from railbeam.noise.effects import (
        load_section_tracks,
        per_band_rms_db,
        predicted_effects,
    )
    from railbeam.noise.excitation import load_rail_roughness
    from railbeam.noise.interaction import Contact
    from railbeam.noise.passby_trial import absolute_comparison, microphone_effects, trial_levels
    from railbeam.noise.trial import measured_effects
    from railbeam.track.model import TrackModel

    tracks = {s: TrackModel(p) for s, p in load_section_tracks().items()}
    rough = {s: load_rail_roughness(s) for s in tracks}
    responses = {s: track_response(t) for s, t in tracks.items()}
    pred = predicted_effects(responses, rough)
    levels = trial_levels(responses, rough)
    b5 = absolute_comparison(levels["B5"])
    mic = microphone_effects(levels)
    other = {name: [p for p in predicted_effects(
        {s: track_response(t, Contact(wheel=wheel)) for s, t in tracks.items()}, rough)
        if p.variant == "model"] for name, wheel in (("model_mass_wheel", "mass"),
                                                     ("model_cnossos_wheel", "cnossos"))}
    by = {(p.section, p.train_type, p.variant): p.effect_dba for p in pred}
    for name, preds in other.items():
        by.update({(p.section, p.train_type, name): p.effect_dba for p in preds})
    by.update({(p.section, p.train_type, "microphone"): p.effect_dba for p in mic})
    names = ("model", "hybrid", "model_mass_wheel", "model_cnossos_wheel", "microphone")
    out: dict[str, Any] = {}
    for e in measured_effects():
        out.setdefault(f"{e.section} {e.product}", {})[e.train_type] = {
            "measured_effect_dba": round(e.effect_dba, 2),
            "measured_sd_dba": round(e.std_dba, 2), "n_passbys": e.n_passbys,
            "predicted_effect_dba": {v: round(by[(e.section, e.train_type, v)], 2)
                                     for v in names}}
    rms = per_band_rms_db(pred)
    for name, preds in other.items():
        rms[name] = per_band_rms_db(preds)["model"]
    rms["microphone"] = per_band_rms_db([replace(p, variant="model") for p in mic])["model"]
    out["per_band_rms_db"] = {k: round(v, 2) for k, v in rms.items()}
    out["b5_absolute_error_dba"] = {**{t: round(v, 2) for t, v in b5.by_train_type.items()},
                                    "all": round(float(np.mean(b5.total_error_dba)), 2)}
    out["b5_shape_rms_db"] = round(b5.shape_rms_db, 2)
    out["variants"] = {
        "model": "everything modelled: rail (vertical + lateral), sleeper and wheel sound power "
                 "of each section's fitted track (+ fitted damper) and roughness, with the "
                 "chain's default links: the axisymmetric FE 920 mm wheel (every mode family, "
                 "radiating by its axisymmetric-BEM efficiencies), the coupled vertical-lateral "
                 "contact, the rail's power from the 2D BEM of its outline above a rigid plane "
                 "at its foot",
        "hybrid": "rail + sleeper modelled as in model, the wheel replaced by a component per "
                  "band estimated from B5's measured levels (measured minus modelled rail + "
                  "sleeper, floored 20 dB below the measured band), held fixed for the damper "
                  "sections",
        "model_mass_wheel": "as model with the mass-only wheel (no modes; it radiates only "
                            "through its rigid translation; the vertical contact alone)",
        "model_cnossos_wheel": "as model, the wheel interacting as the mass-only wheel (the "
                               "vertical contact alone) but "
                               "radiating the published CNOSSOS-EU vehicle transfer function "
                               "L_H,VEH of a 920 mm wheel (Directive (EU) 2015/996 Table G-3, "
                               "per axle minus 3 dB per wheel), the same at every section",
        "microphone": "as model, heard at each section's boundary microphone (every wheel of "
                      "the train where the axle detection saw it, near and far rail as decaying "
                      "line sources with the 60E1 BEM directivity, the wheel with its BEM "
                      "pattern weighted by its mode families' powers, sleepers, reflecting "
                      "ballast, +6 dB board; "
                      "railbeam.noise.passby_trial), Leq over the 'full' interval"}
    out["note"] = ("B5 minus damper section, same pass-by, 'full' interval, positive = quieter "
                   "with the damper; each section at its own speed (B3/B4: mean of B2 and B5); "
                   "nothing is fitted to a damper section's pass-by levels")
    return out


def damper_summary(path: str | None = None, blocks_path: str | None = None,
                   wfe_path: str | None = None) -> dict[str, Any]:
    """The Niederwangen damper trial (issue 18), read from the cached fits (no fit is run).

    Args:
        path: the cache (default ``data/niederwangen_damper_fits.json``, written by
            ``python -m railbeam_book.dampers --out FILE``).
        blocks_path: the cache of the fits with dampers made of blocks (default
            ``data/niederwangen_damper_blocks_fits.json``, written by ``python -m
            railbeam_book.damper_blocks_fits --out FILE``); per product ``as_built`` (issue 26).
        wfe_path: the cache of the fits with the same blocks on the waveguide-FE rail (default
            ``data/niederwangen_wfe_damper_fits.json``, written by ``python -m
            railbeam_book.wfe_damper_fit --out FILE``); per product ``wfe`` (issue 26).

    Returns:
        Per product ("TATA", "S&V", "Vossloh", "STRAIL"): ``section``, ``parameters`` {name:
        fitted value (SI, units in the names)}, ``uncertainty_factor`` {name: 10^sigma_log10},
        ``fit_rms_db`` {vertical, lateral} (January 2013), ``predicted_rms_db`` {"2013-07",
        "2015-09"} x {vertical, lateral}, ``reference_spread_db`` {vertical, lateral} of B5
        between campaigns, and ``flags`` (values outside the physical range of commercial
        dampers); ``held_mass`` the same for the variant with the tuned mass held at the
        sourced upper end of that range (``mass_kg_per_m``; tunings and loss factors free),
        and ``two_tunings`` for a damper of two tunings of half that mass each
        (``mass_kg_per_m_each``; both tunings' frequencies and loss factors free), when the
        cache has them; plus the fit bands, the excluded bands, the physical range and
        its sources. ``as_built``: the 7-DOF beam with a symmetric pair of blocks (geometry
        held, mass, tunings and loss factors fitted): ``parameters``, ``fit_rms_db``,
        ``predicted_rms_db``, ``inside_physical_range`` {name: bool},
        ``rotary_inertia_kg_m2_per_m``, and the same for its variants ``held_mass`` and
        ``geometry_free``. ``wfe``: the same blocks on the waveguide-FE rail (mass, tunings,
        loss factors fitted with a budget of evaluations): ``parameters``, ``fit_rms_db``,
        ``predicted_rms_db``, ``inside_physical_range``, ``converged``, ``n_evaluations``.
    """
    from pathlib import Path

    from railbeam._data import data_file

    doc = json.loads((Path(path) if path else data_file("niederwangen_damper_fits.json"))
                     .read_text(encoding="utf-8"))
    spread = {d: round(float(v), 3) for d, v in doc["reference_spread_db"].items()}

    def rounded(d: dict[str, float]) -> dict[str, float]:
        return {k: round(float(v), 3) for k, v in d.items()}

    def fitted(fit: dict[str, Any]) -> dict[str, Any]:
        return {
            "parameters": {k: float(f"{v['value']:.4g}") for k, v in fit["free"].items()},
            "uncertainty_factor": {k: None if v["factor_1sigma"] is None
                                   else round(float(v["factor_1sigma"]), 3)
                                   for k, v in fit["free"].items()},
            "at_bound": {k: v["at_bound"] for k, v in fit["free"].items() if v["at_bound"]}}

    out: dict[str, Any] = {}
    for section, sec in doc["sections"].items():
        out[sec["product"]] = {
            "section": section, **fitted(sec["damper_fit"]),
            "fit_rms_db": rounded(sec["fit_rms_db"]),
            "predicted_rms_db": {c: rounded(r) for c, r in sec["predicted_rms_db"].items()},
            "reference_spread_db": spread,
            "flags": list(sec["flags"])}
        if "held_mass_fit" in sec:
            h = sec["held_mass_fit"]
            out[sec["product"]]["held_mass"] = {
                "mass_kg_per_m": float(doc["held_mass_kg_per_m"]), **fitted(h["fit"]),
                "fit_rms_db": rounded(h["fit_rms_db"]),
                "predicted_rms_db": {c: rounded(r) for c, r in h["predicted_rms_db"].items()},
                "flags": list(h["flags"])}
        if "two_tuning_fit" in sec:
            h = sec["two_tuning_fit"]
            out[sec["product"]]["two_tunings"] = {
                "mass_kg_per_m_each": float(doc["held_mass_kg_per_m"]) / 2, **fitted(h["fit"]),
                "fit_rms_db": rounded(h["fit_rms_db"]),
                "predicted_rms_db": {c: rounded(r) for c, r in h["predicted_rms_db"].items()},
                "flags": list(h["flags"])}
    blocks = _as_built(blocks_path)
    wfe = _wfe_fits(wfe_path)
    for sec in doc["sections"].values():
        if sec["product"] in blocks:
            out[sec["product"]]["as_built"] = blocks[sec["product"]]
        if sec["product"] in wfe:
            out[sec["product"]]["wfe"] = wfe[sec["product"]]
    if "physical_range" in doc:
        out["physical_range"] = {k: list(v) for k, v in doc["physical_range"].items()}
        out["physical_range_sources"] = dict(doc.get("physical_range_sources", {}))
    out["note"] = (f"track fitted per section to Sept 2012, damper (one tuning at the web "
                   f"centre) to Jan 2013, bands {doc['band_range_hz']} Hz without "
                   f"{doc['excluded']}; reference {doc['reference_section']}")
    return out


def _cached_doc(path: str | None, default: str) -> dict[str, Any] | None:
    """The JSON document at ``path``, or the shipped ``default`` (None if it is not shipped)."""
    from pathlib import Path

    from railbeam._data import data_file

    if path is None:
        try:
            p = data_file(default)
        except (FileNotFoundError, OSError):
            return None
    else:
        p = Path(path)
    return dict(json.loads(p.read_text(encoding="utf-8")))


def _as_built(path: str | None) -> dict[str, dict[str, Any]]:
    """Per product, the block fits of the cache (empty if the default cache is missing)."""
    doc = _cached_doc(path, "niederwangen_damper_blocks_fits.json")
    if doc is None:
        return {}

    def entry(e: dict[str, Any]) -> dict[str, Any]:
        return {"parameters": {k: float(f"{v:.4g}") for k, v in e["values"].items()},
                "fit_rms_db": {k: round(float(v), 3) for k, v in e["fit_rms_db"].items()},
                "predicted_rms_db": {c: {k: round(float(v), 3) for k, v in r.items()}
                                     for c, r in e["predicted_rms_db"].items()},
                "inside_physical_range": {k: bool(v)
                                          for k, v in e["inside_physical_range"].items()},
                "rotary_inertia_kg_m2_per_m": float(f"{e['rotary_inertia_kg_m2_per_m']:.4g}")}

    out = {}
    for sec in doc["sections"].values():
        a = entry(sec["blocks_fit"])
        a.update(block_height_m=doc["block_height_m"], block_offset_m=doc["block_offset_m"])
        for key, v in (("held_mass", "blocks_held_mass_fit"),
                       ("geometry_free", "blocks_geometry_fit")):
            if v in sec:
                a[key] = entry(sec[v])
        out[sec["product"]] = a
    return out


def _wfe_fits(path: str | None) -> dict[str, dict[str, Any]]:
    """Per product, the WFE block fits of the cache (empty if the default cache is missing)."""
    doc = _cached_doc(path, "niederwangen_wfe_damper_fits.json")
    if doc is None:
        return {}
    out = {}
    for sec in doc["sections"].values():
        out[sec["product"]] = {
            "parameters": {k: float(f"{v:.4g}") for k, v in sec["values"].items()},
            "fit_rms_db": {k: round(float(v), 3) for k, v in sec["fit_rms_db"].items()},
            "predicted_rms_db": {c: {k: round(float(v), 3) for k, v in r.items()}
                                 for c, r in sec["predicted_rms_db"].items()},
            "inside_physical_range": {k: bool(v)
                                      for k, v in sec["inside_physical_range"].items()},
            "converged": bool(sec["success"]), "n_evaluations": int(sec["n_evaluations"])}
    return out


def discrete_support_summary(n_freq: int = 1200) -> dict[str, Any]:
    """Key numbers of the discrete-support model for ``python -m railbeam.reproduce --json``.

    Args:
        n_freq: frequencies of the benchmark job (see :func:`railbeam.bench.discrete_benchmark`).

    Returns:
        {"pinned_pinned_hz": {"vertical": f, "lateral": f} of the Table 2 track at 0.60 m
        (7-DOF beam, undamped, :meth:`DiscreteTrack.pinned_pinned_frequencies`),
        "benchmark_s": periodic solution [s], "benchmark_reference_s": N-support reference
        extrapolated to the same job [s], "benchmark_reference_note": how it was timed}.
    """
    model = BeamModel(load_section(), load_support(spacing=0.60), rail_loss_factor=RAIL_LOSS_FACTOR)
    pp = DiscreteTrack(model).pinned_pinned_frequencies()
    from railbeam.bench import discrete_benchmark

    b = discrete_benchmark(n_freq=n_freq)
    return {"pinned_pinned_hz": {"vertical": pp["vertical"], "lateral": pp["lateral"]},
            "benchmark_s": b["benchmark_s"], "benchmark_reference_s": b["benchmark_reference_s"],
            "benchmark_reference_note": (
                f"N = {b['n_supports']} supports, dense solve per frequency, timed on "
                f"{b['reference_frequencies']} of the {n_freq} frequencies and extrapolated"),
            "benchmark_max_rel_difference": b["max_rel_difference"]}


def _discrete_support(n_freq: int) -> dict[str, Any]:
    """Beyond the paper: the Table 2 track on discrete supports at 0.60 m (beam model)."""
    d = discrete_support_summary(n_freq)
    pp = d["pinned_pinned_hz"]
    return {"pinned_pinned_hz": {k: round(float(v), 2) for k, v in pp.items()},
            "benchmark_s": round(float(d["benchmark_s"]), 4),
            "benchmark_reference_s": round(float(d["benchmark_reference_s"]), 3),
            "benchmark_ratio": round(float(d["benchmark_reference_s"] / d["benchmark_s"]), 1),
            "note": "1200 frequencies: point and 29 EN 15461 transfer mobilities at midspan; "
                    + d["benchmark_reference_note"]}


def main(argv: list[str] | None = None) -> int:
    """Command line: print the summary (``--json``: as one JSON object).

    Args:
        argv: arguments (default: ``sys.argv[1:]``).

    Returns:
        The exit status, 0.
    """
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--json", action="store_true", help="print one JSON object")
    args = p.parse_args(argv)
    s = summary()
    try:
        if args.json:
            json.dump(s, sys.stdout, indent=1)
            print(flush=True)
            return 0
        for key, val in s.items():
            print(f"{key}: {val}")
        sys.stdout.flush()
    except BrokenPipeError:
        return reader_went_away()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
