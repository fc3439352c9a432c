"""The coupled vertical-lateral contact in the chain's band form (per unit roughness).

:func:`coupled_track_response` evaluates eqs. (I1)-(I2) of :mod:`railbeam.noise.interaction2`
over one-third octave bands as :func:`railbeam.noise.chain.track_response` does for the scalar
interaction: the rail's 2 x 2 receptance at the contact (and its head-side lateral row) at
``points_per_band`` frequencies per band, interpolated (real and imaginary parts, linear in
log f) onto ``wheel_points_per_band`` frequencies per band where the wheel's sharp modes are
resolved; band values are means over that grid. The wheel is any
:class:`railbeam.noise.wheel_modes.WheelModes` (default: the ring wheel of
:class:`railbeam.noise.interaction.Contact`) and radiates by :mod:`railbeam.noise.wheel_radiation`.
With ``lateral="free"`` and the ring wheel it is the scalar chain's wheel (a test checks it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railbeam.core.decay import ThirdOctaveBands, third_octave_bands
from railbeam.noise.interaction import Contact, interpolate_complex_log_f
from railbeam.noise.interaction2 import (
    CoupledInteraction,
    contact_stiffness_matrix,
    coupled_interaction,
    rail_receptance_matrix,
)
from railbeam.noise.wheel import ModalWheel
from railbeam.noise.wheel_fe_modes import FEWheel
from railbeam.noise.wheel_modes import WheelModes, from_modal_wheel
from railbeam.noise.wheel_radiation import WheelRadiator, wheel_sound_power
from railbeam.track.model import TrackModel


@dataclass(frozen=True)
class CoupledTrackResponse:
    """Band means per unit roughness (nb,) of the coupled contact.

    force2 : {"vertical", "lateral"} |F / r|^2 [N^2/m^2]
    rail_v2 : {"vertical", "lateral", "lateral_head"} |v / r|^2 at the contact / head side
    wheel_v2 : {"radial", "axial"} |v_w / r|^2 at the contact [1/s^2]
    wheel_power_per_r2 : the wheel's sound power per unit roughness [W/m^2]
    wheel_power_by_family : the same by mode family (and "rigid")
    """

    bands: ThirdOctaveBands
    force2: dict[str, np.ndarray]
    rail_v2: dict[str, np.ndarray]
    wheel_v2: dict[str, np.ndarray]
    wheel_power_per_r2: np.ndarray
    wheel_power_by_family: dict[str, np.ndarray]


def default_wheel_modes(contact: Contact, radiator: WheelRadiator | None = None) -> WheelModes:
    """The wheel of ``contact`` as :class:`WheelModes` (the ring wheel or the FE wheel)."""
    wm = contact.wheel_model
    return from_modal_wheel(wm) if isinstance(wm, ModalWheel) else wm.wheel_modes(radiator)


@dataclass(frozen=True)
class RailSide:
    """What the coupled interaction needs and the wheel does not change, on the fine grid.

    freq_hz : (nf,) the interaction's frequencies [Hz]
    alpha_rail : (nf, 2, 2) the rail's receptance at the contact [[vv, vl], [lv, ll]] [m/N]
    alpha_head : (nf, 2) the lateral receptance at the head side per vertical / lateral force
    contact_stiffness : (nf, 2, 2) the contact springs [N/m] (eqs. N6 or E5, and I3)
    """

    freq_hz: np.ndarray
    alpha_rail: np.ndarray
    alpha_head: np.ndarray
    contact_stiffness: np.ndarray


def rail_side(track: TrackModel, contact: Contact, freq_hz: np.ndarray, fine_hz: np.ndarray,
              lateral: str = "mindlin", speed_m_s: float | None = None) -> RailSide:
    """The rail's receptances and the contact springs on the fine grid ``fine_hz``.

    The rail's 2 x 2 receptance at the contact and its head-side lateral row
    (:func:`railbeam.noise.interaction2.rail_receptance_matrix`) are solved at ``freq_hz`` and
    interpolated (real and imaginary parts, linear in log f) onto ``fine_hz``, where the wheel's
    sharp modes are resolved; the normal spring is the contact's own (eq. N6 on the circle or
    E5 on the ellipse, per ``contact.shape``), the lateral one per ``lateral``
    (:func:`railbeam.noise.interaction2.contact_stiffness_matrix`; ``speed_m_s`` for "creep").
    Computed once, it serves any number of wheels (:func:`wheel_interaction`).
    """
    ar, head = rail_receptance_matrix(track, freq_hz, contact)
    ff = np.asarray(fine_hz, dtype=float)
    arf = np.stack([np.stack([interpolate_complex_log_f(ff, freq_hz, ar[:, i, j])
                              for j in range(2)], axis=-1) for i in range(2)], axis=1)
    headf = np.stack([interpolate_complex_log_f(ff, freq_hz, head[:, j]) for j in range(2)],
                     axis=-1)
    kc = contact_stiffness_matrix(contact.ellipse, lateral, ff, speed_m_s).astype(complex)
    kc[..., 0, 0] = contact.stiffness_n_per_m  # eq. N6 (circle) or E5 (ellipse)
    return RailSide(ff, arf, headf, kc)


def wheel_interaction(rail: RailSide, wheel: WheelModes) -> CoupledInteraction:
    """Eqs. (I1)-(I2) of ``wheel`` on the rail side ``rail`` (:func:`rail_side`)."""
    return coupled_interaction(rail.alpha_rail, wheel.receptance_matrix(rail.freq_hz),
                               rail.contact_stiffness, rail.freq_hz, rail.alpha_head)


def fine_interaction(track: TrackModel, contact: Contact, wheel: WheelModes, freq_hz: np.ndarray,
                     fine_hz: np.ndarray, lateral: str = "mindlin",
                     speed_m_s: float | None = None) -> CoupledInteraction:
    """Eqs. (I1)-(I2) on the fine grid ``fine_hz``, the rail's receptances solved at ``freq_hz``.

    :func:`wheel_interaction` on :func:`rail_side` (see there).
    """
    return wheel_interaction(rail_side(track, contact, freq_hz, fine_hz, lateral, speed_m_s),
                             wheel)


def coupled_track_response(track: TrackModel, contact: Contact | None = None,
                           wheel: WheelModes | None = None,
                           radiator: WheelRadiator | None = None, lateral: str = "mindlin",
                           bands: ThirdOctaveBands | None = None, points_per_band: int = 6,
                           wheel_points_per_band: int = 1600, speed_m_s: float | None = None
                           ) -> CoupledTrackResponse:
    """Band means of the coupled interaction and the wheel's power per unit roughness.

    Args:
        track: a 7-DOF ``TrackModel(kind="beam")``.
        contact: the contact (default :class:`Contact`); its :attr:`Contact.ellipse` sets the
            contact springs (eqs. E5, I3), its offset the place on the crown.
        wheel: the wheel's modes (default: ``contact.wheel_model`` -- the ring wheel, or an
            FE wheel by :meth:`railbeam.noise.wheel_fe_modes.FEWheel.wheel_modes`).
        radiator: the wheel's radiating geometry (default: the FE wheel's own radiation,
            :meth:`railbeam.noise.wheel_fe_modes.FEWheel.radiated_power`, else
            :class:`WheelRadiator`).
        lateral: the lateral contact (:data:`railbeam.noise.interaction2.LATERAL_CONTACT_OPTIONS`).
        bands: bands (default 100 Hz - 5 kHz).
        points_per_band: frequencies per band of the rail's receptances.
        wheel_points_per_band: frequencies per band of the interaction (>= points_per_band).
        speed_m_s: the rolling speed (needed by ``lateral="creep"`` only).

    Returns:
        :class:`CoupledTrackResponse`.
    """
    if wheel_points_per_band < points_per_band:
        raise ValueError(f"wheel_points_per_band ({wheel_points_per_band}) must be >= "
                         f"points_per_band ({points_per_band})")
    c = contact if contact is not None else Contact()
    w = wheel if wheel is not None else default_wheel_modes(c, radiator)
    b = bands if bands is not None else third_octave_bands(100.0, 5000.0)
    f = b.sample(points_per_band).ravel()
    ff = b.sample(wheel_points_per_band).ravel()
    out = fine_interaction(track, c, w, f, ff, lateral, speed_m_s)
    wm = c.wheel_model
    if wheel is None and radiator is None and isinstance(wm, FEWheel):
        power = wm.radiated_power(ff, -out.force)  # the FE wheel's own (BEM by default)
    else:
        power = wheel_sound_power(w, ff, -out.force, radiator)
    n = wheel_points_per_band

    def mean(x: np.ndarray) -> np.ndarray:
        return np.asarray(np.asarray(x, float).reshape(-1, n).mean(axis=1))

    assert out.rail_lateral_head is not None
    return CoupledTrackResponse(
        b, {"vertical": mean(np.abs(out.force[:, 0]) ** 2),
            "lateral": mean(np.abs(out.force[:, 1]) ** 2)},
        {"vertical": mean(np.abs(out.rail_velocity[:, 0]) ** 2),
         "lateral": mean(np.abs(out.rail_velocity[:, 1]) ** 2),
         "lateral_head": mean(np.abs(out.rail_lateral_head) ** 2)},
        {"radial": mean(np.abs(out.wheel_velocity[:, 0]) ** 2),
         "axial": mean(np.abs(out.wheel_velocity[:, 1]) ** 2)},
        mean(power.total), {k: mean(v) for k, v in power.by_family.items()})
