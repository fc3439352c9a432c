"""The FE wheel's power per unit roughness with the BEM efficiencies, and CNOSSOS-EU beside it.

:func:`wheel_power_per_roughness_bem` is :func:`railbeam.noise.coupled_chain.coupled_track_response`
(the same coupled vertical-lateral contact, the same frequency sampling and band means) with the
wheel's eq. (R1) evaluated by :func:`railbeam.noise.wheel_radiation_bem.wheel_sound_power_bem`
(the BEM efficiencies of the modes and of the rigid-body motions) instead of the radiator's
model. :func:`cnossos_comparison` puts the multipole and the BEM wheels per axle beside CNOSSOS-EU
L_H,VEH of the 920 mm wheel (:func:`railbeam.noise.cnossos.wheel_transfer_db`), as
``reproduce.noise_links_summary`` does for the multipole wheel (B5's track from
``railbeam.noise.effects.load_section_tracks``). Nothing is tuned to CNOSSOS.
"""

from __future__ import annotations

import numpy as np

from railbeam.core.decay import ThirdOctaveBands, third_octave_bands
from railbeam.noise.coupled_chain import coupled_track_response
from railbeam.noise.interaction import Contact
from railbeam.noise.interaction2 import (
    contact_stiffness_matrix,
    coupled_interaction,
    rail_receptance_matrix,
)
from railbeam.noise.wheel_fe_modes import FEWheel
from railbeam.noise.wheel_radiation import WheelRadiator
from railbeam.noise.wheel_radiation_bem import WheelBEMRadiation, wheel_sound_power_bem
from railbeam.track.model import TrackModel

__all__ = ["cnossos_comparison", "wheel_power_per_roughness_bem"]


def _interp_complex(f_new: np.ndarray, f: np.ndarray, y: np.ndarray) -> np.ndarray:
    lf, ln = np.log(f), np.log(f_new)
    return np.asarray(np.interp(ln, lf, y.real) + 1j * np.interp(ln, lf, y.imag))


def wheel_power_per_roughness_bem(track: TrackModel, wheel: FEWheel | None = None,
                                  contact: Contact | None = None,
                                  radiator: WheelRadiator | None = None,
                                  lateral: str = "mindlin", bands: ThirdOctaveBands | None = None,
                                  points_per_band: int = 6, wheel_points_per_band: int = 400,
                                  radiation: WheelBEMRadiation | None = None
                                  ) -> tuple[ThirdOctaveBands, np.ndarray, dict[str, np.ndarray]]:
    """Band means of the FE wheel's sound power per unit roughness [W/m^2] with BEM sigma.

    Args:
        track: a 7-DOF ``TrackModel(kind="beam")``.
        wheel: the FE wheel (default ``FEWheel()``, the cached 920 mm wheel).
        contact: the contact (default ``Contact(modal_wheel=wheel)``).
        radiator: the areas of eq. (R1) (default :class:`WheelRadiator`).
        lateral: the lateral contact (as ``coupled_track_response``).
        bands: bands (default 100 Hz - 5 kHz).
        points_per_band: frequencies per band of the rail's receptances.
        wheel_points_per_band: frequencies per band of the interaction.
        radiation: the BEM efficiencies (default: the cache).

    Returns:
        (bands, total (nb,), {family or "rigid": (nb,)}).
    """
    w_fe = FEWheel() if wheel is None else wheel
    c = contact if contact is not None else Contact(modal_wheel=w_fe)
    w = w_fe.wheel_modes(radiator)
    b = bands if bands is not None else third_octave_bands(100.0, 5000.0)
    f = b.sample(points_per_band).ravel()
    ar, head = rail_receptance_matrix(track, f, c)
    ff = b.sample(wheel_points_per_band).ravel()
    arf = np.stack([np.stack([_interp_complex(ff, f, ar[:, i, j]) for j in range(2)], axis=-1)
                    for i in range(2)], axis=1)
    headf = np.stack([_interp_complex(ff, f, head[:, j]) for j in range(2)], axis=-1)
    kc = contact_stiffness_matrix(c.ellipse, lateral, ff).astype(complex)
    kc[..., 0, 0] = c.stiffness_n_per_m
    out = coupled_interaction(arf, w.receptance_matrix(ff), kc, ff, headf)
    power = wheel_sound_power_bem(w, ff, -out.force, radiator, radiation)

    def mean(x: np.ndarray) -> np.ndarray:
        return np.asarray(np.asarray(x, float).reshape(-1, wheel_points_per_band).mean(axis=1))

    return b, mean(power.total), {k: mean(v) for k, v in power.by_family.items()}


def cnossos_comparison(lo_hz: float = 500.0, hi_hz: float = 5000.0,
                       track: TrackModel | None = None) -> dict[str, np.ndarray | float]:
    """Per band: the FE wheel per axle (multipole and BEM sigma) and CNOSSOS-EU L_H,VEH 920 mm.

    Returns:
        {"band_hz", "multipole_db", "bem_db", "cnossos_db", "multipole_minus_cnossos_db",
        "bem_minus_cnossos_db" (nb,), "rms_multipole_db", "rms_bem_db"} over [lo_hz, hi_hz]
        (dB re 1 pW per axle for 0 dB re 1 um of roughness, as ``reproduce``).
    """
    from railbeam.noise.cnossos import PER_AXLE_DB, wheel_transfer_db
    from railbeam.noise.effects import load_section_tracks

    tr = TrackModel(load_section_tracks()["B5"]) if track is None else track
    multi = coupled_track_response(tr, Contact(modal_wheel=FEWheel()))
    bands, bem, _ = wheel_power_per_roughness_bem(tr)
    band = bands.nominal_hz
    keep = (band >= lo_hz * (1 - 1e-9)) & (band <= hi_hz * (1 + 1e-9))
    cn = wheel_transfer_db(band, 920)[keep]
    lm = (10 * np.log10(multi.wheel_power_per_r2) + PER_AXLE_DB)[keep]
    lb = (10 * np.log10(bem) + PER_AXLE_DB)[keep]
    return {"band_hz": band[keep], "multipole_db": lm, "bem_db": lb, "cnossos_db": cn,
            "multipole_minus_cnossos_db": lm - cn, "bem_minus_cnossos_db": lb - cn,
            "rms_multipole_db": float(np.sqrt(np.mean((lm - cn) ** 2))),
            "rms_bem_db": float(np.sqrt(np.mean((lb - cn) ** 2)))}
