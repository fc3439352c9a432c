"""Coupled vertical-lateral wheel-rail interaction at the contact (2 x 2 receptances).

The scalar interaction of :mod:`railbeam.noise.interaction` (eqs. N3-N5) carries only the
vertical force. Here the contact transmits a vertical force F_v and a lateral force F_l
(F = (F_v, F_l) acting on the rail, -F on the wheel), with the receptance matrices at the
contact [m/N] of the rail A_R (vertical/lateral point and cross receptances of the 7-DOF rail at
the contact's place on the crown: :func:`rail_receptance_matrix`), of the wheel A_W (radial/axial,
:class:`railbeam.noise.wheel_modes.WheelModes`) and of the contact springs
K_c = diag(k_N, k_T). A roughness r (vertical, as in eq. N3) compresses the springs by
-(r e_v + u_R - u_W) with u_R = A_R F, u_W = -A_W F, so (Thompson 1993, "Wheel-rail noise
generation, part IV: contact zone and results", JSV 161, 447-466, the coupled form of TWINS --
written here from the mechanics, the paper not readable offline)

    (I + K_c (A_R + A_W)) F = -K_c e_v r                                              (I1)
    v_R = i w A_R F,   v_W = -i w A_W F                                               (I2)

With k_T = 0 (no lateral coupling) F_l = 0 and F_v = -r / (alpha_R,vv + alpha_W,vv + 1/k_N):
eq. (N3). The rail's lateral velocity at the head side (position 2, where the chain takes its
lateral radiation) is i w (alpha_2v F_v + alpha_2l F_l).

Lateral contact stiffness. For rolling noise the lateral force is set by the creep of the
rolling contact, whose tangential stiffness at high frequency tends to the no-slip (Mindlin)
stiffness of the contact area; for two equal steel bodies and a circular contact of radius c
(Johnson 1985, "Contact Mechanics", section 7.2, eq. 7.?? for full stick:
delta_x = Q (2 - nu) / (4 G c) for the pair),

    k_T = 4 G c / (2 - nu),   G = E / (2 (1 + nu))                                     (I3)

with c = sqrt(a b) of the Hertzian ellipse (the circle of equal area: an ASSUMPTION for the
slightly elliptical patch); k_T / k_N = 2 (1 - nu) / (2 - nu) = 0.82 for nu = 0.3 on the circle.
``lateral`` may be "mindlin" (eq. I3), "creep" (eq. I3 in series with the creep damper of the
rolling contact, below), "rigid" (k_T -> 1e3 k_N) or "free" (k_T = 0, the scalar interaction).

Creep. In rolling, a lateral slip velocity s_dot between the surfaces gives the linear creep
force F_l = -(G a b C22 / V) s_dot (Kalker's linear theory; Johnson 1985, section 8.4; V the
rolling speed, a b the semi-axes, C22 Kalker's coefficient): a viscous damper
c = G a b C22 / V, here in series with the no-slip stiffness,

    k_T(w) = 1 / (1 / k_T + 1 / (i w c))                                               (I4)

(a simplification of the frequency-dependent creep of Knothe & Gross-Thebing 1986, not
modelled). The default C22 = 3.67 is Kalker's value for a circular contact at nu = 0.25 as it is
commonly tabulated (not verified here for nu = 0.3 or b/a = 0.75: pass your own).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from railbeam.noise.contact import STEEL_E, STEEL_NU, HertzEllipse
from railbeam.noise.interaction import Contact, rail_solution
from railbeam.track.model import TrackModel

LATERAL_CONTACT_OPTIONS = ("mindlin", "creep", "rigid", "free")
#: Kalker's C22, circular contact, nu = 0.25 (as commonly tabulated; an assumption here)
KALKER_C22 = 3.67
Direction = Literal["vertical", "lateral"]


def lateral_contact_stiffness(ellipse: HertzEllipse, youngs_modulus_pa: float = STEEL_E,
                              poisson_ratio: float = STEEL_NU) -> float:
    """Eq. (I3): the no-slip tangential stiffness k_T [N/m] of the contact ``ellipse``."""
    g = youngs_modulus_pa / (2 * (1 + poisson_ratio))
    return float(4 * g * ellipse.equivalent_radius_m / (2 - poisson_ratio))


def contact_stiffness_matrix(ellipse: HertzEllipse, lateral: str = "mindlin",
                             freq_hz: np.ndarray | None = None, speed_m_s: float | None = None,
                             c22: float = KALKER_C22) -> np.ndarray:
    """K_c = diag(k_N, k_T) [N/m] for a ``lateral`` option of :data:`LATERAL_CONTACT_OPTIONS`.

    Args:
        ellipse: the contact.
        lateral: the lateral contact model.
        freq_hz: frequencies [Hz] (needed by "creep").
        speed_m_s: rolling speed [m/s] (needed by "creep").
        c22: Kalker's creep coefficient C22 ("creep").

    Returns:
        (2, 2), or (nf, 2, 2) for "creep" (eq. I4).
    """
    if lateral not in LATERAL_CONTACT_OPTIONS:
        raise ValueError(f"lateral must be one of {LATERAL_CONTACT_OPTIONS}, got {lateral!r}")
    kn = ellipse.stiffness_n_per_m
    if lateral == "creep":
        if freq_hz is None or speed_m_s is None:
            raise ValueError("lateral='creep' needs freq_hz and speed_m_s")
        v = float(speed_m_s)
        if not 0 < v <= 150 or not 0 < float(c22) < 100:
            raise ValueError(f"speed_m_s must be in (0, 150] and c22 in (0, 100), got "
                             f"{speed_m_s!r}, {c22!r}")
        g = STEEL_E / (2 * (1 + STEEL_NU))
        damper = g * ellipse.semi_axis_along_m * ellipse.semi_axis_across_m * float(c22) / v
        iw = 1j * 2 * np.pi * np.asarray(freq_hz, dtype=float)
        kt = 1.0 / (1.0 / lateral_contact_stiffness(ellipse) + 1.0 / (iw * damper))
        out = np.zeros((kt.size, 2, 2), dtype=complex)
        out[:, 0, 0], out[:, 1, 1] = kn, kt
        return out
    kt0 = {"mindlin": lateral_contact_stiffness(ellipse), "rigid": 1e3 * kn, "free": 0.0}[lateral]
    return np.diag([kn, kt0])


@dataclass(frozen=True)
class CoupledInteraction:
    """Coupled responses per unit roughness at ``freq_hz`` (nf,).

    force : contact force on the rail (F_v, F_l) per unit roughness [N/m], (nf, 2)
    rail_velocity : rail velocity at the contact (vertical, lateral) [(m/s)/m], (nf, 2)
    wheel_velocity : wheel velocity at the contact (radial, axial) [(m/s)/m], (nf, 2)
    rail_lateral_head : rail lateral velocity at the head side (position 2), or None
    """

    freq_hz: np.ndarray
    force: np.ndarray
    rail_velocity: np.ndarray
    wheel_velocity: np.ndarray
    rail_lateral_head: np.ndarray | None = None


def _as_matrix(a: np.ndarray, nf: int, name: str) -> np.ndarray:
    m = np.asarray(a, dtype=complex)
    if m.shape == (2, 2):
        m = np.broadcast_to(m, (nf, 2, 2))
    if m.shape != (nf, 2, 2) or np.any(~np.isfinite(m)):
        raise ValueError(f"{name} must be finite, of shape (2, 2) or ({nf}, 2, 2), got {m.shape}")
    return m


def coupled_interaction(alpha_rail: np.ndarray, alpha_wheel: np.ndarray,
                        contact_stiffness: np.ndarray, freq_hz: np.ndarray,
                        alpha_rail_head: np.ndarray | None = None) -> CoupledInteraction:
    """Eqs. (I1)-(I2): contact forces and velocities per unit roughness.

    Args:
        alpha_rail: rail receptance at the contact [m/N], (nf, 2, 2) (vertical, lateral).
        alpha_wheel: wheel receptance at the contact [m/N], (nf, 2, 2) (radial, axial).
        contact_stiffness: K_c [N/m], (2, 2) or (nf, 2, 2) (e.g. :func:`contact_stiffness_matrix`).
        freq_hz: frequencies [Hz], (nf,).
        alpha_rail_head: lateral receptance at the head side per (vertical, lateral) contact
            force [m/N], (nf, 2), optional.

    Returns:
        :class:`CoupledInteraction`.

    Raises:
        ValueError: shapes that do not match or a singular system.
    """
    f = np.asarray(freq_hz, dtype=float)
    nf = f.size
    ar = _as_matrix(alpha_rail, nf, "alpha_rail")
    aw = _as_matrix(alpha_wheel, nf, "alpha_wheel")
    kc = _as_matrix(contact_stiffness, nf, "contact_stiffness")
    system = np.eye(2)[None] + kc @ (ar + aw)
    rhs = -kc[:, :, 0]  # -K_c e_v (r = 1)
    if np.any(np.abs(np.linalg.det(system)) == 0):
        raise ValueError("the coupled contact system is singular at some frequency")
    force = np.linalg.solve(system, rhs[..., None])[..., 0]
    iw = 1j * 2 * np.pi * f[:, None]
    head = None
    if alpha_rail_head is not None:
        h = np.asarray(alpha_rail_head, dtype=complex)
        if h.shape != (nf, 2):
            raise ValueError(f"alpha_rail_head must have shape ({nf}, 2), got {h.shape}")
        head = 1j * 2 * np.pi * f * np.sum(h * force, axis=1)
    return CoupledInteraction(f, force, iw * np.einsum("fij,fj->fi", ar, force),
                              -iw * np.einsum("fij,fj->fi", aw, force), head)


def rail_receptance_matrix(track: TrackModel, freq_hz: np.ndarray, contact: Contact
                           ) -> tuple[np.ndarray, np.ndarray]:
    """The 7-DOF rail's 2 x 2 receptance at the contact and its head-side lateral row.

    The contact is the head-top point at the lateral offset z_c of ``contact``
    (:meth:`railbeam.noise.interaction.Contact.contact_point`): vertical and lateral forces
    there, vertical and lateral responses there, and the lateral response at position 2 (the
    head side) for both forces. One wave solution serves all
    (:func:`railbeam.noise.interaction.rail_solution`; on discrete supports the contact at
    ``track.force_at``).

    Args:
        track: a 7-DOF ``TrackModel(kind="beam")``.
        freq_hz: frequencies [Hz], 1-D.
        contact: the contact.

    Returns:
        (A_R (nf, 2, 2) [[vv, vl], [lv, ll]] with A[i, j] the response i per force j,
        head (nf, 2): lateral at position 2 per vertical / lateral force) [m/N].

    Raises:
        ValueError: a Timoshenko track (no vertical-lateral coupling).
    """
    c, p2, rec = rail_solution(track, freq_hz, contact)
    f = np.asarray(freq_hz, dtype=float)
    x0 = np.array([0.0])
    dirs: tuple[Direction, Direction] = ("vertical", "lateral")
    out = np.zeros((f.size, 2, 2), dtype=complex)
    head = np.zeros((f.size, 2), dtype=complex)
    for j, fd in enumerate(dirs):
        for i, rd in enumerate(dirs):
            out[:, i, j] = rec(fd, c, rd, x0)[:, 0]
        head[:, j] = rec(fd, p2, "lateral", x0)[:, 0]
    return out, head
