"""Live explorers of chapters 12 and 13 (ipywidgets), for a running notebook.

The static explorers of these chapters (:func:`railbeam_book.damper_chapter.damper_explorer`,
:func:`railbeam_book.noise_chapter.noise_explorer`) show a precomputed grid in the HTML book;
these recompute the model for any value of their controls. They share the machinery of
:mod:`railbeam_book.widgets` (controls, an off-screen matplotlib figure shown as a PNG, one
redraw per change) without its pad controls: each works on the chapter's own fitted track.

* :class:`DamperExplorer` (chapter 12): one damper tuning — tuned mass per metre, vertical and
  lateral tuning frequencies, loss factor — on the track fitted to a section's Sept 2012 decay
  rates; the decay rates without and with the damper, vertical and lateral.
* :class:`NoiseExplorer` (chapter 13): B5's A-weighted sound power per wheel–rail contact and
  component at a train speed and a wheel roughness, with or without a product's fitted damper on
  B5's own track.

Both start at the chapter's values (those of the static explorers' defaults), each on its
slider's grid.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import ipywidgets as W
import numpy as np
from matplotlib.figure import Figure

from railbeam.core.damper import DamperTuning, RailDamper
from railbeam.core.decay import bands_from_nominal
from railbeam.noise.chain import COMPONENTS, TrackNoiseResponse, predict
from railbeam.noise.excitation import DEFAULT_WHEEL_ROUGHNESS_DB, energy_sum_db
from railbeam.track.model import TrackModel, TrackParameters
from railbeam_book.damper_campaigns import SECTION_DAMPER
from railbeam_book.damper_chapter import (
    DIRECTIONS,
    EXPLORER_LOSS_FACTOR,
    FIGURE_BANDS,
    LATERAL_RATIO,
)
from railbeam_book.damper_fits import DAMPER_POINT, fitted_models
from railbeam_book.noise_chapter import (
    COMPONENT_COLOURS,
    COMPONENT_LABELS,
    b5_fit,
    b5_response,
    b5_roughness,
    chain_response,
)
from railbeam_book.widgets import _dropdown, _Explorer, _slider

__all__ = ["DamperExplorer", "NoiseExplorer"]

#: the static explorer's default damper (chapter 12): 6 kg/m, 1 kHz vertically, 0.6 x laterally
START_MASS_KG_PER_M = 6.0
START_TUNING_HZ = 1000.0


#: the bands the chapter's totals sum (as NoisePrediction.total_dba)
TOTAL_BANDS_HZ = (160.0, 5000.0)


class DamperExplorer(_Explorer):
    """Chapter 12: a damper of one tuning on a section's fitted track.

    Controls: ``section`` (B1-B4, whose Sept 2012 track fit is used), ``mass`` tuned mass
    [kg/m], ``tuning_vertical`` / ``tuning_lateral`` [Hz], ``loss_factor`` (both directions).
    The damper sits where the fits put it (:data:`railbeam_book.damper_fits.DAMPER_POINT`).

    data: ``band_hz``; ``without`` / ``with`` {direction: decay rate [dB/m]}; ``increase``
    {direction: with minus without [dB/m]}.
    """

    title = "Damper explorer"
    track_controls = False
    figsize = (9.0, 3.6)

    def _extra_controls(self) -> dict[str, W.ValueWidget]:
        sections = [(f"{s} ({SECTION_DAMPER[s]})", s) for s in ("B1", "B2", "B3", "B4")]
        return {
            "section": _dropdown("section", sections, "B3"),
            "mass": _slider("tuned mass [kg/m]", START_MASS_KG_PER_M, 0.5, 30.0, 0.5, ".1f"),
            "tuning_vertical": _slider("vertical tuning [Hz]", START_TUNING_HZ, 200.0, 4000.0,
                                       10.0, ".0f"),
            "tuning_lateral": _slider("lateral tuning [Hz]", LATERAL_RATIO * START_TUNING_HZ,
                                      100.0, 4000.0, 10.0, ".0f"),
            "loss_factor": _slider("loss factor", EXPLORER_LOSS_FACTOR, 0.05, 1.5, 0.05,
                                   ".2f"),
        }

    def damper(self) -> RailDamper:
        """The damper of the current control values."""
        v = self.values
        tuning = DamperTuning.from_tuning_frequency(v["mass"], v["tuning_vertical"],
                                                    v["tuning_lateral"], v["loss_factor"],
                                                    v["loss_factor"])
        return RailDamper(DAMPER_POINT, (tuning,), name="explorer")

    def track(self) -> TrackParameters:
        """The section's track fitted to Sept 2012 (no damper)."""
        return fitted_models()[self.values["section"]][0]

    def compute(self) -> dict[str, Any]:
        """Decay rates without and with the damper at the current control values."""
        bands = bands_from_nominal(list(FIGURE_BANDS))
        base = _undamped_decay(self.values["section"])
        r = TrackModel(self.track().replace(damper=self.damper())).band_response(bands)
        with_d = {d: np.asarray(r.decay_db_per_m[d]) for d in DIRECTIONS}
        return {"band_hz": np.array(FIGURE_BANDS), "without": base, "with": with_d,
                "increase": {d: with_d[d] - base[d] for d in DIRECTIONS}}

    def draw(self, axs: np.ndarray, data: dict[str, Any]) -> None:
        """Decay rates [dB/m] without (dashed) and with (solid) the damper."""
        f = data["band_hz"]
        for k, (ax, d) in enumerate(zip(axs, DIRECTIONS, strict=True)):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.plot(f, data["without"][d], "k--", marker="o", ms=3, label="without damper")
            ax.plot(f, data["with"][d], "-", color="#D55E00", marker="s", ms=3,
                    label="with damper")
            ax.set_title(f"({'ab'[k]}) {d}: largest increase "
                         f"{np.max(data['increase'][d]):+.1f} dB/m", fontsize=10)
            ax.set_xlabel("Band centre frequency [Hz]")
            ax.legend(fontsize=8)
        axs[0].set_ylabel("Decay rate [dB/m]")


@lru_cache(maxsize=4)
def _undamped_decay(section: str) -> dict[str, np.ndarray]:
    track = fitted_models()[section][0]
    r = TrackModel(track).band_response(bands_from_nominal(list(FIGURE_BANDS)))
    return {d: np.asarray(r.decay_db_per_m[d]) for d in DIRECTIONS}


@lru_cache(maxsize=4)
def _b5_response_with(damper_section: str) -> TrackNoiseResponse:
    """The chain's track part for B5's own track with a section's fitted damper on it.

    With the chapter's first links (:data:`railbeam_book.noise_chapter.FIRST_LINKS`), as the
    static explorer beside it and ``b5_response``.
    """
    if damper_section == "none":
        return b5_response()
    damper = fitted_models()[damper_section][1]
    return chain_response(TrackModel(b5_fit().params.replace(damper=damper)))


class NoiseExplorer(_Explorer):
    """Chapter 13: B5's A-weighted sound power per wheel-rail contact and component.

    Controls: ``speed`` train speed [km/h], ``wheel_roughness`` [dB re 1 µm] (a flat level),
    ``damper``: none, or a product's damper as fitted to its section (January 2013) on B5's own
    track (the "damper only" ingredient of the chapter's decomposition).

    data: ``band_hz``; ``levels_dba`` {component: A-weighted level per band [dB(A) re 1 pW]},
    ``total_dba`` (over the bands), ``component_dba`` {component: dB(A)}, ``saving_dba`` (without
    minus with the damper; 0 without one).
    """

    title = "Rolling-noise explorer (B5)"
    track_controls = False
    figsize = (9.0, 3.8)

    def _extra_controls(self) -> dict[str, W.ValueWidget]:
        dampers = [("none", "none")] + [(f"{SECTION_DAMPER[s]} ({s}) on B5", s)
                                        for s in ("B2", "B3", "B4")]
        return {
            "speed": _slider("train speed [km/h]", 140.0, 40.0, 200.0, 5.0, ".0f"),
            "wheel_roughness": _slider("wheel roughness [dB re 1 µm]",
                                       DEFAULT_WHEEL_ROUGHNESS_DB, -20.0, 10.0, 0.5, ".1f"),
            "damper": _dropdown("damper", dampers, "none"),
        }

    def make_axes(self, fig: Figure) -> Any:
        """One panel: every component and the total."""
        return fig.subplots(1, 1)

    def _prediction(self, damper_section: str) -> Any:
        v = self.values
        return predict(_b5_response_with(damper_section), b5_roughness(), v["speed"] / 3.6,
                       v["wheel_roughness"])

    def compute(self) -> dict[str, Any]:
        """Levels per component at the current control values (and the saving of the damper)."""
        p = self._prediction(self.values["damper"])
        keep = (p.band_hz >= TOTAL_BANDS_HZ[0]) & (p.band_hz <= TOTAL_BANDS_HZ[1])
        levels = {c: p.level_db(c)[0] for c in COMPONENTS}
        out: dict[str, Any] = {
            "band_hz": p.band_hz, "levels_dba": {**levels, "total": p.level_db()[0]},
            "component_dba": {c: float(energy_sum_db(y[keep])) for c, y in levels.items()},
            "total_dba": float(p.total_dba(TOTAL_BANDS_HZ)[0]), "saving_dba": 0.0}
        if self.values["damper"] != "none":
            plain = self._prediction("none")
            out["saving_dba"] = float(plain.total_dba(TOTAL_BANDS_HZ)[0]) - out["total_dba"]
        return out

    def draw(self, axs: np.ndarray, data: dict[str, Any]) -> None:
        """A-weighted sound power per band of each component and their total."""
        ax = axs[0]
        f = data["band_hz"]
        ax.set_xscale("log")
        for c, y in data["levels_dba"].items():
            if c == "total":
                label, lw = f"total ({data['total_dba']:.1f} dB(A))", 2.5
            else:
                label, lw = f"{COMPONENT_LABELS[c]} ({data['component_dba'][c]:.1f} dB(A))", 1.3
            ax.plot(f, y, color=COMPONENT_COLOURS[c], lw=lw, marker="o", ms=2.5, label=label)
        saving = (f"; damper saves {data['saving_dba']:.2f} dB(A)"
                  if self.values["damper"] != "none" else "")
        ax.set_title(f"per wheel–rail contact: {data['total_dba']:.1f} dB(A){saving}",
                     fontsize=10)
        ax.set_xlabel("Band centre frequency [Hz]")
        ax.set_ylabel("L$_W$ [dB(A) re 1 pW]")
        ax.set_ylim(40, 110)
        ax.legend(fontsize=7, loc="upper left")

