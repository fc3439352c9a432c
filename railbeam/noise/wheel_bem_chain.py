"""The FE wheel's power per unit roughness per axle on B5 beside CNOSSOS-EU L_H,VEH.

:func:`cnossos_comparison` puts the FE wheel per axle on B5's fitted track
(:func:`railbeam.noise.coupled_chain.coupled_track_response`, the coupled vertical-lateral
contact) beside CNOSSOS-EU L_H,VEH of the 920 mm wheel
(:func:`railbeam.noise.cnossos.wheel_transfer_db`), as ``reproduce.noise_links_summary`` does
(B5's track from ``railbeam.noise.effects.load_section_tracks``): the wheel's eq. (R1) with the
FE wheel's own radiation (:meth:`railbeam.noise.wheel_fe_modes.FEWheel.radiated_power`, the BEM
efficiencies of :func:`railbeam.noise.wheel_radiation_bem.wheel_sound_power_bem` by default)
at the chain's and at 400 interaction frequencies per band. Nothing is tuned to CNOSSOS.
"""

from __future__ import annotations

import numpy as np

from railbeam.noise.coupled_chain import coupled_track_response
from railbeam.noise.interaction import Contact
from railbeam.noise.wheel_fe_modes import FEWheel
from railbeam.track.model import TrackModel

__all__ = ["cnossos_comparison"]


def cnossos_comparison(lo_hz: float = 500.0, hi_hz: float = 5000.0,
                       track: TrackModel | None = None) -> dict[str, np.ndarray | float]:
    """Per band: the FE wheel per axle and CNOSSOS-EU L_H,VEH 920 mm.

    Both by the chain's :func:`coupled_track_response` on ``track`` (default B5's fit):
    "multipole_db" with ``FEWheel(radiation="multipole")`` (the multipole efficiencies of
    :mod:`railbeam.noise.wheel_radiation`), "bem_db" with the default ``FEWheel()`` (the
    axisymmetric-BEM efficiencies; chapter 13's ``noise_links.wheel_cnossos_table`` "FE wheel").

    Returns:
        {"band_hz", "multipole_db", "bem_db", "cnossos_db", "multipole_minus_cnossos_db",
        "bem_minus_cnossos_db" (nb,), "rms_multipole_db", "rms_bem_db"} over [lo_hz, hi_hz]
        (dB re 1 pW per axle for 0 dB re 1 um of roughness, as ``reproduce``).
    """
    from railbeam.noise.cnossos import PER_AXLE_DB, wheel_transfer_db
    from railbeam.noise.effects import load_section_tracks

    tr = TrackModel(load_section_tracks()["B5"]) if track is None else track
    multi = coupled_track_response(tr, Contact(modal_wheel=FEWheel(radiation="multipole")))
    bem = coupled_track_response(tr, Contact(modal_wheel=FEWheel()))
    band = bem.bands.nominal_hz
    keep = (band >= lo_hz * (1 - 1e-9)) & (band <= hi_hz * (1 + 1e-9))
    cn = wheel_transfer_db(band, 920)[keep]
    lm = (10 * np.log10(multi.wheel_power_per_r2) + PER_AXLE_DB)[keep]
    lb = (10 * np.log10(bem.wheel_power_per_r2) + PER_AXLE_DB)[keep]
    return {"band_hz": band[keep], "multipole_db": lm, "bem_db": lb, "cnossos_db": cn,
            "multipole_minus_cnossos_db": lm - cn, "bem_minus_cnossos_db": lb - cn,
            "rms_multipole_db": float(np.sqrt(np.mean((lm - cn) ** 2))),
            "rms_bem_db": float(np.sqrt(np.mean((lb - cn) ** 2)))}
