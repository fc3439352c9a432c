"""Wheel-rail interaction per frequency: contact spring, wheel and rail receptances.

A combined roughness r (a displacement between wheel and rail) drives the contact. With the
receptances [m/N] of the wheel alpha_w, the rail alpha_r (vertical point receptance at the
contact) and the contact spring alpha_c = 1 / k_H, the contact force and the velocities are
(Thompson 2009, "Railway Noise and Vibration", eqs. 5.6-5.8; Remington 1987):

    F   = -r / (alpha_w + alpha_r + alpha_c)                                      (N3)
    v_r = -r i w alpha_r / (alpha_w + alpha_r + alpha_c)                          (N4)
    v_w =  r i w alpha_w / (alpha_w + alpha_r + alpha_c)                          (N5)

(the wheel moves opposite to the rail; the contact spring takes the share alpha_c / sum of r).
The lateral rail velocity is the 7-DOF cross receptance alpha_zy (lateral response at the head
side for the vertical contact force at a lateral offset z_c from the head centre) times i w F.

Linearised Hertzian contact (Johnson 1985, "Contact Mechanics", section 4.2): for two steel
bodies of equivalent radius R_e = sqrt(R_wheel R_rail) (the circular-contact approximation of
the slightly elliptical wheel-rail contact; Thompson 2009, section 5.3) under static load P,

    E* = E / (2 (1 - nu^2)),  a = (3 P R_e / (4 E*))^(1/3),
    delta = a^2 / R_e,  k_H = dP/d delta = 3 P / (2 delta) = 2 E* a              (N6)

Wheel: ``wheel="fe"`` (default) is the axisymmetric finite-element 920 mm wheel of
:mod:`railbeam.noise.wheel_fe_modes` (its modes to 6 kHz from the wheel's drawn geometry, every
family, plus the rigid unsprung mass), radiating per mode by :mod:`railbeam.noise.wheel_radiation`;
``wheel="modal"`` (:mod:`railbeam.noise.wheel`) is the rigid unsprung mass plus the radial ring
modes of an assumed ring-on-web wheel, eq. (W2), with its own radiation, eq. (W4);
``wheel="mass"`` keeps the MASS-ONLY wheel alpha_w = -1 / (M w^2) of the first version (M the
unsprung mass per wheel, half a wheelset), which radiates only through its rigid translation.
``wheel="cnossos"`` interacts as the mass-only wheel (the same alpha_w in eqs. N3-N5: the
published data give no wheel receptance) but RADIATES the published wheel of CNOSSOS-EU, the
vehicle transfer function L_H,VEH of a 920 mm wheel ("no measure") per contact
(:func:`railbeam.noise.cnossos.wheel_power_per_roughness`: a sound power per unit effective
roughness, which already holds the interaction of the Directive's representative vehicle and
track, so it does not change with the track modelled here).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from railbeam._validate import positive
from railbeam.core.points import Direction, SectionPoint, head_top_point, load_position
from railbeam.noise.contact import FILTER_MODELS, HertzEllipse, hertz_ellipse
from railbeam.noise.wheel import WHEEL_OPTIONS, ModalWheel
from railbeam.track.model import TrackModel

if TYPE_CHECKING:
    from railbeam.noise.wheel_fe_modes import FEWheel

STEEL_E = 2.1e11  #: Young's modulus of wheel and rail steel [Pa]
STEEL_NU = 0.3  #: Poisson's ratio [-]
#: contact shapes of :class:`Contact`
CONTACT_SHAPES = ("circle", "ellipse")


@dataclass(frozen=True)
class Contact:
    """Wheel-rail contact and wheel (SI units; every default is an assumption, stated).

    wheel_load_n : static wheel load P [N] (default 65 kN: a 13 t axle, coaches of IC/Regio)
    wheel_radius_m : rolling radius (default 0.46 m, a 920 mm wheel)
    rail_head_radius_m : transverse radius of the rail crown (default 0.30 m, 60E1 crown)
    wheel_mass_kg : unsprung mass per wheel, half a wheelset (default 600 kg)
    contact_offset_m : lateral offset of the contact from the head centre z_c (default 10 mm,
        as position 3 of Fig. 1, on the positive-z side of position 2)
    wheel : "fe" (default: the axisymmetric FE 920 mm wheel, every mode family, plus the rigid
        mass), "modal" (rigid mass + assumed ring modes, eq. W2), "mass" (mass only) or
        "cnossos" (interacts as "mass", radiates the CNOSSOS-EU 920 mm wheel)
    modal_wheel : the wheel's data, overriding the default of ``wheel`` ("fe":
        :class:`~railbeam.noise.wheel_fe_modes.FEWheel`, "modal":
        :class:`~railbeam.noise.wheel.ModalWheel`, each with ``mass_kg = wheel_mass_kg``); either
        class with ``wheel="fe"`` or ``"modal"``
    shape : "circle" (default: eq. N6 on R_e) or "ellipse" (the Hertzian ellipse of
        :func:`railbeam.noise.contact.hertz_ellipse`: stiffness from the ellipse, and
        ``patch_radius_m`` its equivalent radius sqrt(a b))
    filter_model : the contact filter of :func:`railbeam.noise.chain.predict`: "circle"
        (default: eq. N2 on ``patch_radius_m``), "ellipse" (eq. N2 on the along-rail semi-axis)
        or "distributed" (isotropic roughness over the ellipse), :mod:`railbeam.noise.contact`
    wheel_transverse_radius_m : transverse radius of the wheel tread for the ellipse (default
        inf: a flat tread)
    """

    wheel_load_n: float = 65e3
    wheel_radius_m: float = 0.46
    rail_head_radius_m: float = 0.30
    wheel_mass_kg: float = 600.0
    contact_offset_m: float = 0.010
    wheel: str = "fe"
    modal_wheel: ModalWheel | FEWheel | None = None
    shape: str = "circle"
    filter_model: str = "circle"
    wheel_transverse_radius_m: float = float("inf")

    def __post_init__(self) -> None:
        """Check the fields; a bad value raises an error naming it."""
        positive("wheel_load_n", self.wheel_load_n, bounds=(1e3, 3e5), unit="N")
        positive("wheel_radius_m", self.wheel_radius_m, bounds=(0.2, 0.7), unit="m")
        positive("rail_head_radius_m", self.rail_head_radius_m, bounds=(0.05, 2.0), unit="m")
        positive("wheel_mass_kg", self.wheel_mass_kg, bounds=(50.0, 3000.0), unit="kg")
        positive("contact_offset_m", self.contact_offset_m, allow_zero=True,
                 bounds=(0.0, 0.035), unit="m")
        if self.wheel not in WHEEL_OPTIONS:
            raise ValueError(f"wheel must be one of {WHEEL_OPTIONS}, got {self.wheel!r}")
        if self.shape not in CONTACT_SHAPES:
            raise ValueError(f"shape must be one of {CONTACT_SHAPES}, got {self.shape!r}")
        if self.filter_model not in FILTER_MODELS:
            raise ValueError(f"filter_model must be one of {FILTER_MODELS}, got "
                             f"{self.filter_model!r}")
        if self.shape == "ellipse" or self.filter_model != "circle":
            self.ellipse  # noqa: B018  (checks the ellipse's inputs)
        from railbeam.noise.wheel_fe_modes import FEWheel

        if self.modal_wheel is not None and not isinstance(self.modal_wheel,
                                                           (ModalWheel, FEWheel)):
            raise TypeError("modal_wheel must be a ModalWheel or an FEWheel, got "
                            f"{type(self.modal_wheel)}")

    @property
    def wheel_model(self) -> ModalWheel | FEWheel:
        """The wheel's data (its mass is the unsprung mass of the rigid-body line)."""
        if self.modal_wheel is not None:
            return self.modal_wheel
        if self.wheel == "fe":
            from railbeam.noise.wheel_fe_modes import FEWheel

            return FEWheel(mass_kg=self.wheel_mass_kg)
        return ModalWheel(mass_kg=self.wheel_mass_kg)

    @property
    def equivalent_radius_m(self) -> float:
        """R_e = sqrt(R_wheel R_rail) [m] (eq. N6)."""
        return float(np.sqrt(self.wheel_radius_m * self.rail_head_radius_m))

    @property
    def ellipse(self) -> HertzEllipse:
        """The Hertzian contact ellipse (:func:`railbeam.noise.contact.hertz_ellipse`)."""
        return hertz_ellipse(self.wheel_load_n, self.wheel_radius_m, self.rail_head_radius_m,
                             self.wheel_transverse_radius_m, STEEL_E, STEEL_NU)

    @property
    def patch_radius_m(self) -> float:
        """Hertzian contact radius a [m] (eq. N6; ``shape="ellipse"``: sqrt(a b))."""
        if self.shape == "ellipse":
            return self.ellipse.equivalent_radius_m
        e_star = STEEL_E / (2 * (1 - STEEL_NU**2))
        return float((3 * self.wheel_load_n * self.equivalent_radius_m / (4 * e_star)) ** (1 / 3))

    @property
    def stiffness_n_per_m(self) -> float:
        """Linearised Hertzian stiffness k_H = 3 P / (2 delta) [N/m] (eq. N6, or eq. E5)."""
        if self.shape == "ellipse":
            return self.ellipse.stiffness_n_per_m
        delta = self.patch_radius_m**2 / self.equivalent_radius_m
        return 1.5 * self.wheel_load_n / delta

    def contact_receptance(self, freq_hz: np.ndarray) -> np.ndarray:
        """alpha_c = 1 / k_H [m/N] (frequency independent), shape of ``freq_hz``."""
        return np.full(np.shape(freq_hz), 1.0 / self.stiffness_n_per_m, dtype=complex)

    def wheel_receptance(self, freq_hz: np.ndarray) -> np.ndarray:
        """alpha_w [m/N]: the wheel's ("fe"; "modal": eq. W2) or -1 / (M w^2) (others)."""
        if self.wheel in ("fe", "modal"):
            return self.wheel_model.receptance(np.asarray(freq_hz, dtype=float))
        w = 2 * np.pi * np.asarray(freq_hz, dtype=float)
        return (-1.0 / (self.wheel_mass_kg * w**2)).astype(complex)

    def wheel_power(self, freq_hz: np.ndarray, force: np.ndarray) -> np.ndarray:
        """The wheel's sound power [W] for the contact force ``force`` [N], eq. (W4).

        Raises:
            ValueError: ``wheel="cnossos"``, whose power is per unit roughness, not per force
                (:func:`railbeam.noise.cnossos.wheel_power_per_roughness`).
        """
        if self.wheel == "cnossos":
            raise ValueError("the CNOSSOS-EU wheel gives a sound power per unit roughness, not "
                             "per contact force: use railbeam.noise.cnossos."
                             "wheel_power_per_roughness")
        return self.wheel_model.sound_power(freq_hz, force, modal=self.wheel in ("fe", "modal"))

    def contact_point(self, track: TrackModel) -> SectionPoint:
        """The contact on the crown of the rail (head top at lateral offset z_c)."""
        return head_top_point(track.section, self.contact_offset_m, name="contact")


def interpolate_complex_log_f(f_new: np.ndarray, f: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Linear interpolation of real and imaginary parts in log f (ends held).

    How the chain carries a receptance solved at a few frequencies per band onto the fine grid
    of the interaction (:func:`railbeam.noise.chain.track_response`,
    :func:`railbeam.noise.coupled_chain.rail_side`).
    """
    lf, ln = np.log(f), np.log(f_new)
    return np.asarray(np.interp(ln, lf, y.real) + 1j * np.interp(ln, lf, y.imag))


@dataclass(frozen=True)
class RailReceptances:
    """The rail's receptances at the contact [m/N] at frequencies ``freq_hz`` (n,).

    vertical : vertical point receptance at the contact alpha_r
    lateral : lateral response at the head side (position 2) per vertical contact force
    vertical_x, lateral_x : the same along the rail at ``x_m`` (n, nx), or None
    sleeper_transfer : sleeper / rail vertical displacement of the two-layer support
    """

    freq_hz: np.ndarray
    vertical: np.ndarray
    lateral: np.ndarray
    sleeper_transfer: np.ndarray
    x_m: np.ndarray | None = None
    vertical_x: np.ndarray | None = None
    lateral_x: np.ndarray | None = None


def sleeper_transfer(track: TrackModel, freq_hz: np.ndarray) -> np.ndarray:
    """Sleeper / rail-foot vertical displacement of the two-layer support (section 4).

    T = k_p* / (k_p* + k_b* - w^2 m_s), k* = k (1 + i eta), per rail seat.

    Args:
        track: the track (its pad, ballast and sleeper mass per rail seat).
        freq_hz: frequencies [Hz].

    Returns:
        Complex T, the shape of ``freq_hz``.
    """
    p = track.params
    w = 2 * np.pi * np.asarray(freq_hz, dtype=float)
    kp = p.k_pad_y * (1 + 1j * p.eta_pad_y)
    kb = p.k_ballast_y * (1 + 1j * p.eta_ballast_y)
    return np.asarray(kp / (kp + kb - w**2 * p.sleeper_mass))


#: the rail's receptance at the contact's frequencies: (force direction, response point,
#: response direction, distances x [m] along the rail) -> (nf, nx) [m/N]
RailReceptance = Callable[[Direction, SectionPoint, Direction, np.ndarray], np.ndarray]


def rail_solution(track: TrackModel, freq_hz: np.ndarray, contact: Contact
                  ) -> tuple[SectionPoint, SectionPoint, RailReceptance]:
    """One wave solution of the 7-DOF rail for receptances from the contact (the shared preamble).

    The contact point (:meth:`Contact.contact_point`), the head side (Fig. 1 position 2) and a
    receptance function on one wave solution: the smeared track's waves, or on discrete
    supports (``track.support == "discrete"``) the periodic solution with the force at
    ``track.force_at`` in the span (the wheel's position in the span is not averaged over).
    Used by :func:`rail_receptances` and
    :func:`railbeam.noise.interaction2.rail_receptance_matrix`.

    Raises:
        ValueError: a Timoshenko track (no vertical-lateral cross coupling).
    """
    if track.kind != "beam":
        raise ValueError("track must be a 7-DOF TrackModel(kind='beam') (a Timoshenko beam has "
                         f"no vertical-lateral cross receptance), got kind={track.kind!r}")
    f = np.asarray(freq_hz, dtype=float)
    c = contact.contact_point(track)
    p2 = load_position(2, track.section)
    if track.support == "discrete":
        dt = track.tracks["vertical"]
        sol = dt.solve(f)

        def rec(fd: Direction, rp: SectionPoint, rd: Direction, x: np.ndarray) -> np.ndarray:
            return np.asarray(dt.receptance(f, c, fd, rp, rd, x=x, force_at=track.force_at,
                                            solution=sol))
    else:
        m = track.models["vertical"]
        ws = m.waves(f)

        def rec(fd: Direction, rp: SectionPoint, rd: Direction, x: np.ndarray) -> np.ndarray:
            return np.asarray(m.receptance(f, c, fd, rp, rd, x=x, waves=ws))
    return c, p2, rec


def rail_receptances(track: TrackModel, freq_hz: np.ndarray, contact: Contact,
                     x_m: np.ndarray | None = None) -> RailReceptances:
    """Vertical point and lateral cross receptances of the 7-DOF rail at the contact.

    One wave solution serves both responses (and the transfer responses at ``x_m``;
    :func:`rail_solution`). On discrete supports (``track.support == "discrete"``,
    :class:`railbeam.DiscreteTrack`, e.g. with a lumped damper element per bay) the contact sits
    at ``track.force_at`` in the span (default mid-span): the wheel's position in the span is
    not averaged over.

    Args:
        track: a 7-DOF ``TrackModel(kind="beam")``, smeared or discrete supports.
        freq_hz: frequencies [Hz], 1-D.
        contact: the contact (its lateral offset places the vertical force).
        x_m: optional distances along the rail [m] for transfer receptances.

    Returns:
        :class:`RailReceptances`.

    Raises:
        ValueError: a Timoshenko track (no vertical-lateral cross coupling).
    """
    c, p2, rec = rail_solution(track, freq_hz, contact)
    f = np.asarray(freq_hz, dtype=float)
    xs = np.array([0.0]) if x_m is None else np.concatenate([[0.0], np.asarray(x_m, float)])
    av = rec("vertical", c, "vertical", xs)
    al = rec("vertical", p2, "lateral", xs)
    return RailReceptances(f, av[:, 0], al[:, 0], sleeper_transfer(track, f),
                           None if x_m is None else xs[1:],
                           None if x_m is None else av[:, 1:],
                           None if x_m is None else al[:, 1:])


@dataclass(frozen=True)
class Interaction:
    """Velocities per unit roughness displacement [(m/s)/m] at frequencies ``freq_hz``.

    rail_vertical, rail_lateral, wheel : complex v / r (eqs. N4, N5 and the cross term)
    share_rail, share_wheel, share_contact : |alpha_i / sum| (each component's share of r)
    """

    freq_hz: np.ndarray
    rail_vertical: np.ndarray
    rail_lateral: np.ndarray
    wheel: np.ndarray
    share_rail: np.ndarray
    share_wheel: np.ndarray
    share_contact: np.ndarray


def interaction(alpha_r: np.ndarray, alpha_w: np.ndarray, alpha_c: np.ndarray,
                freq_hz: np.ndarray, alpha_cross: np.ndarray | None = None) -> Interaction:
    """Eqs. (N3)-(N5): velocities per unit roughness of rail and wheel.

    Args:
        alpha_r: rail vertical point receptance [m/N].
        alpha_w: wheel receptance [m/N].
        alpha_c: contact receptance [m/N].
        freq_hz: frequencies [Hz].
        alpha_cross: rail lateral receptance per vertical contact force [m/N] (default 0).

    Returns:
        :class:`Interaction`.

    Raises:
        ValueError: the receptance sum vanishes (no finite contact force).
    """
    ar, aw, ac = (np.asarray(a, dtype=complex) for a in (alpha_r, alpha_w, alpha_c))
    iw = 1j * 2 * np.pi * np.asarray(freq_hz, dtype=float)
    total = aw + ar + ac
    if np.any(np.abs(total) == 0):
        raise ValueError("alpha_w + alpha_r + alpha_c is zero: the contact force is unbounded")
    force = -1.0 / total
    cross = np.zeros_like(ar) if alpha_cross is None else np.asarray(alpha_cross, complex)
    return Interaction(np.asarray(freq_hz, float), iw * ar * force, iw * cross * force,
                       -iw * aw * force, np.abs(ar / total), np.abs(aw / total),
                       np.abs(ac / total))
