"""Chapter 13's static control: the FE wheel's web thickness and modal damping, and its power.

:func:`wheel_explorer` precomputes, for every web thickness x factor on every mode's damping
ratio, the FE wheel's A-weighted sound power level per one-third octave band and per contact
[dB(A) re 1 pW] on B5's fitted track at 135 km/h with B5's rail roughness (and the chapter's
wheel roughness), the way :func:`railbeam_book.noise_links.web_damping_grid` does: the coupled
vertical-lateral contact per unit roughness (:mod:`railbeam.noise.coupled_chain`), times the
effective roughness of eq. (N1) (:func:`railbeam.noise.chain.predict`), A-weighted. Traces: the
total and each mode family ("axial-0/1/2", "radial", "circumferential") and the rigid-body
term; a slider per parameter (:class:`railbeam_book.static_figures.StaticExplorer`).

The FE wheel of each thickness is :func:`railbeam.noise.wheel_fe_modes.solve_wheel_modes` of
``data/wheel_920_straight.toml`` with that web thickness (8 mm elements, modes to 6 kHz, the
cached table's settings; the file's own 25 mm is the cached table, which a test keeps equal to
a fresh solve), cached per process. The rail's receptances, the contact springs and the
roughness do not depend on the wheel: they are computed once per build and the interaction
(eqs. I1-I2) and eq. (R1) are evaluated per grid point with the same functions as
:func:`railbeam.noise.coupled_chain.coupled_track_response` (a test checks the two agree).

The rail side is :func:`railbeam.noise.coupled_chain.rail_side` (lateral "mindlin", the chain's
six rail frequencies and, by default, its 1600 interaction frequencies per band), the
interaction :func:`railbeam.noise.coupled_chain.wheel_interaction`.

Radiation efficiencies: by default the FE wheel's own, as in the chain
(:meth:`railbeam.noise.wheel_fe_modes.FEWheel.radiated_power`: the BEM efficiencies; for another
thickness or damping each mode takes the nearest cached mode's of its order and family,
:func:`railbeam.noise.wheel_radiation_bem.matched_efficiency`); ``efficiency_of(wheel_modes,
freq_hz)`` -> (nf, n_modes) replaces them per mode in eq. (R1) of
:func:`railbeam.noise.wheel_radiation.wheel_sound_power`, called once per thickness with the
thickness's :class:`railbeam.noise.wheel_modes.WheelModes` (damping factor 1: the efficiency
does not depend on the damping) and the interaction's frequencies; the rigid-body terms then
take the multipole model's.

    from railbeam_book.wheel_explorer import wheel_explorer
    wheel_explorer()    # in a notebook cell: the figure HTML (book pages only)
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from functools import lru_cache

import numpy as np

from railbeam.core.decay import third_octave_bands
from railbeam.noise.chain import predict
from railbeam.noise.coupled_chain import RailSide, rail_side, wheel_interaction
from railbeam.noise.interaction import Contact
from railbeam.noise.radiation import a_weighting_db
from railbeam.noise.wheel_fe_modes import FEModeTable, FEWheel, read_modes, solve_wheel_modes
from railbeam.noise.wheel_geometry import load_wheel_geometry
from railbeam.noise.wheel_modes import WheelModes
from railbeam.noise.wheel_radiation import wheel_sound_power
from railbeam.track.model import TrackModel
from railbeam_book import noise_chapter as nc
from railbeam_book.static_figures import COLOURS, Panel, Parameter, StaticExplorer, Trace

__all__ = ["DAMPING_FACTORS", "EfficiencyOf", "FAMILY_TRACES", "WEB_THICKNESSES_MM",
           "b5_roughness_db", "web_mode_table", "wheel_explorer", "wheel_power_levels"]

#: web thicknesses [mm] (the default wheel's: 25 mm)
WEB_THICKNESSES_MM = (20.0, 25.0, 30.0, 35.0, 40.0)
#: factors on every mode's damping ratio
DAMPING_FACTORS = (0.3, 1.0, 3.0, 10.0, 30.0)
#: the traces after the total: the mode families and the rigid-body term
FAMILY_TRACES = ("axial-0", "axial-1", "axial-2", "radial", "circumferential", "rigid")
SPEED_KMH = 135.0
#: the FE settings of the cached table (data/wheel_fe_920_modes.csv)
ELEMENT_SIZE_M = 0.008
F_MAX_HZ = 6000.0

EfficiencyOf = Callable[[WheelModes, np.ndarray], np.ndarray]

_COLOURS = {"total": COLOURS["black"], "axial-0": COLOURS["blue"], "axial-1": COLOURS["orange"],
            "axial-2": COLOURS["green"], "radial": COLOURS["vermillion"],
            "circumferential": COLOURS["purple"], "rigid": COLOURS["sky"]}


@lru_cache(maxsize=16)
def web_mode_table(thickness_mm: float) -> FEModeTable:
    """The FE wheel's modes to 6 kHz with another web thickness (8 mm elements; cached).

    The default wheel's own thickness returns the cached table ``data/wheel_fe_920_modes.csv``.
    """
    g = load_wheel_geometry()
    t = float(thickness_mm) / 1e3
    if np.isclose(t, g.web_thickness_m, rtol=0, atol=1e-9):
        return read_modes()
    return solve_wheel_modes(dataclasses.replace(g, web_thickness_m=t), f_max_hz=F_MAX_HZ,
                             element_size_m=ELEMENT_SIZE_M)


def b5_roughness_db(bands_hz: np.ndarray, speed_kmh: float = SPEED_KMH) -> np.ndarray:
    """B5's effective roughness of eq. (N1) at ``speed_kmh`` on the bands [dB re 1 um]."""
    r5 = nc.b5_response()
    eff = predict(r5, nc.b5_roughness(), np.array([speed_kmh / 3.6])).roughness_db[0]
    return np.asarray(np.interp(bands_hz, r5.band_hz, eff))


def _power_by_family(rail: RailSide, wheel: FEWheel, efficiency: np.ndarray | None,
                     per_band: int) -> dict[str, np.ndarray]:
    """Band means of the wheel's power per unit roughness [W/m^2]: "total" and by family.

    ``efficiency`` None: the FE wheel's own radiation (:meth:`FEWheel.radiated_power`, the
    chain's); else eq. (R1) with these modal efficiencies (the rigid-body terms the model's).
    """
    wm = wheel.wheel_modes()
    out = wheel_interaction(rail, wm)
    power = (wheel.radiated_power(rail.freq_hz, -out.force) if efficiency is None
             else wheel_sound_power(wm, rail.freq_hz, -out.force, efficiency=efficiency))

    def mean(x: np.ndarray) -> np.ndarray:
        return np.asarray(np.asarray(x, float).reshape(-1, per_band).mean(axis=1))

    return {"total": mean(power.total), **{k: mean(v) for k, v in power.by_family.items()}}


def wheel_power_levels(power_per_r2: np.ndarray, roughness_db: np.ndarray,
                       bands_hz: np.ndarray) -> np.ndarray:
    """L_W,A per band [dB(A) re 1 pW] of a power per unit roughness [W/m^2] (NaN where 0).

    W = P r^2 with r^2 = 1e-12 m^2 10^(L_r / 10) (L_r in dB re 1 um), so 10 lg(W / 1e-12 W) =
    10 lg(P / (1 W/m^2)) + L_r; plus the A-weighting of the band.
    """
    p = np.asarray(power_per_r2, dtype=float)
    lev = 10 * np.log10(np.where(p > 0, p, np.nan))
    return np.asarray(lev + roughness_db + a_weighting_db(bands_hz))


def wheel_explorer(thicknesses_mm: Sequence[float] = WEB_THICKNESSES_MM,
                   damping_factors: Sequence[float] = DAMPING_FACTORS,
                   speed_kmh: float = SPEED_KMH, efficiency_of: EfficiencyOf | None = None,
                   f_min_hz: float = 160.0, f_max_hz: float = 5000.0,
                   wheel_points_per_band: int = 1600) -> StaticExplorer:
    """The static control of chapter 13: web thickness x modal damping -> the wheel's power.

    Args:
        thicknesses_mm: web thicknesses [mm] (the default 25 mm must be among them).
        damping_factors: factors on every mode's damping ratio (1 must be among them).
        speed_kmh: the speed [km/h] (the roughness's wavelengths).
        efficiency_of: optional per-mode radiation efficiencies (see the module).
        f_min_hz: the lowest band's centre [Hz].
        f_max_hz: the highest band's centre [Hz].
        wheel_points_per_band: frequencies per band of the interaction (the chain's 1600 by
            default: :func:`railbeam.noise.coupled_chain.coupled_track_response`).

    Returns:
        :class:`StaticExplorer` "wheel" with values (thickness, factor, trace, band) [dB(A) re
        1 pW per contact] and ``meta``: "overall_dba" (thickness, factor) (the energy sum over
        the bands), "first_axial_n2_hz" per thickness, "speed_kmh", "build_s".

    Raises:
        ValueError: a thickness the geometry refuses (named by
            :class:`railbeam.noise.wheel_geometry.WheelGeometry`), or a damping factor <= 0.
    """
    t0 = time.perf_counter()
    th = tuple(float(t) for t in thicknesses_mm)
    kf = tuple(float(k) for k in damping_factors)
    if any(not (k > 0) for k in kf):
        raise ValueError(f"damping_factors must be > 0, got {kf}")
    default_th = round(load_wheel_geometry().web_thickness_m * 1e3, 6)
    params = (Parameter("web_mm", "web thickness", "mm", th, default_th),
              Parameter("damping_factor", "factor on the modal damping", "", kf, 1.0))
    bands = third_octave_bands(f_min_hz, f_max_hz)
    fc = bands.nominal_hz
    rough = b5_roughness_db(fc, speed_kmh)
    track = TrackModel(nc.b5_fit().params)
    rail = rail_side(track, Contact(modal_wheel=FEWheel()), bands.sample(6).ravel(),
                     bands.sample(wheel_points_per_band).ravel())
    names = ("total", *FAMILY_TRACES)
    values = np.full((len(th), len(kf), len(names), fc.size), np.nan)
    first_n2 = []
    for i, t_mm in enumerate(th):
        table = web_mode_table(t_mm)
        first_n2.append(table.first(2, "axial", 0))
        eff = None
        if efficiency_of is not None:
            eff = np.asarray(efficiency_of(FEWheel(table).wheel_modes(), rail.freq_hz), float)
        for j, k in enumerate(kf):
            wheel = FEWheel(dataclasses.replace(table, damping_ratio=table.damping_ratio * k))
            p = _power_by_family(rail, wheel, eff, wheel_points_per_band)
            for m, name in enumerate(names):
                if name in p:
                    values[i, j, m] = wheel_power_levels(p[name], rough, fc)
    overall = 10 * np.log10(np.nansum(10 ** (values[:, :, 0] / 10), axis=-1))
    traces = tuple(Trace(n, 0, _COLOURS[n], "solid" if n == "total" else "dot",
                         width=2.5 if n == "total" else 1.5, mode="lines+markers")
                   for n in names)
    panels = (Panel("FE wheel on B5, 135 km/h: sound power per contact",
                    "Band centre frequency [Hz]", "L_W,A [dB(A) re 1 pW]"),)
    return StaticExplorer("wheel", "Wheel web and damping explorer", params, fc, traces, panels,
                          values, height_px=620, live_fallback=False,
                          meta={"overall_dba": overall, "first_axial_n2_hz": np.array(first_n2),
                                "speed_kmh": float(speed_kmh),
                                "build_s": time.perf_counter() - t0})
