"""The wheel: radial receptance at the contact (rigid mass + ring modes) and its sound power.

Model (a documented SIMPLE model with the structure of Remington's wheel model -- the tyre an
elastic thin ring after Love, the web springs, the hub with the axle a rigid mass -- as that model
is described in the introduction of doi:10.1007/s40534-017-0154-6; Remington's own papers, e.g.
Remington 1987, JASA 81(6), were not readable offline). The tyre is a ring of
mean radius R, cross-section b x h (area A, second moment I = b h^3 / 12) on a radial foundation
of stiffness k' per unit circumferential length, the web in extension (k' = E t / L, web thickness
t, radial length L). The radial modes with n nodal diameters (radial shape cos n theta about the
contact at theta = 0, tangential -sin(n theta) / n: inextensional for n >= 2) have, by Rayleigh's
quotient of the classical thin ring in in-plane flexure (Love 1927, "A Treatise on the Mathematical
Theory of Elasticity", 4th ed.; free ring w_n^2 = EI n^2 (n^2 - 1)^2 / (rho A R^4 (n^2 + 1));
section number not verified offline) plus the foundation,

    w_n^2 = [E I (n^2 - 1)^2 / R^4 + k'] / (rho A (1 + 1/n^2)),   n >= 2
    M_n   = rho A pi R (1 + 1/n^2)          (modal mass at the contact)            (W1)

the breathing mode n = 0 (extensional, radial only) w_0^2 = E / (rho R^2) + k' / (rho A),
M_0 = 2 pi R rho A, and the n = 1 mode (the rigid tyre translating on the web against the hub of
mass M_h = M - m_r, m_r = 2 pi R rho A the tyre mass) w_1^2 = pi R k' (1/m_r + 1/M_h),
M_1 = m_r (1 + m_r / M_h). With the rigid-body line of the whole unsprung mass M (half a
wheelset) and a modal loss factor eta, the radial point receptance at the contact is

    alpha_w = -1 / (M w^2) + sum_n 1 / (M_n (w_n^2 (1 + i eta) - w^2))             (W2)

(modal superposition with hysteretic damping, e.g. Ewins 2000, "Modal Testing", ch. 2). The
coupling to the rail, which in a rolling wheel adds far more damping than the steel's own loss
factor (Thompson 2009, "Railway Noise and Vibration", ch. 5, statement not verified offline), is
not in eta: it comes out of the interaction (eq. N3) itself, where alpha_r adds in series.

EVERY number of the default wheel is an ASSUMPTION, not a verified published value: published
modal data of a standard 920 mm wheel (Thompson 1993, JSV 161; Thompson & Jones 2002, JSV 253;
Theyssen et al. 2024, Acta Acustica 8, 20) could not be read offline. The geometry is that of a
generic 920 mm solid wheel (tread radius 0.46 m, tyre 135 mm wide, 65 mm deep, web 25 mm thick,
270 mm long); it puts the radial modes between about 2.3 and 6 kHz. The chapter shows the
sensitivity to the web stiffness and the loss factor. The wheel's AXIAL modes (excited by the
lateral contact offset and the lateral force, and in measured wheels the loudest) are NOT in this
model.

Radiation. The tyre's tread (area S = 2 pi R_w b, R_w the tread radius) carries the radial
velocity u_n cos(n theta) of each order n (the rigid-body translation and the n = 1 mode add as
one n = 1 field). In 2D acoustics (an infinitely long cylinder of radius R_w), the orders are
orthogonal and each radiates with the modal radiation efficiency of an infinite cylinder with
velocity cos(n theta) (Junger & Feit 1986, "Sound, Structures, and Their Interaction", 2nd ed.,
cylindrical radiators; the tests check it against a far-field quadrature of the exact field)

    sigma_n(k R_w) = 2 / (pi k R_w |H_n'(k R_w)|^2)                              (W3)

-> 1 for k R_w >> n and ~ 2 pi x^(2n+1) / (n!^2 4^n) for x = k R_w << 1 (n = 1 is eq. N8), so

    W_wheel = rho c S [sigma_0 |u_0|^2 + sum_{n>=1} sigma_n |u_n|^2 / 2]        (W4)

(the mean square of cos(n theta) over the perimeter is 1/2). The 2D efficiency is an ASSUMPTION
for a tread only b wide: at low k R_w a short cylinder radiates less (3D end effects), so (W4)
is an upper estimate there; the web's own radiation is not modelled.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import factorial

import numpy as np
from scipy.special import h1vp

from railbeam._validate import positive

STEEL_E = 2.1e11  #: Young's modulus of wheel steel [Pa]
STEEL_RHO = 7850.0  #: density of wheel steel [kg/m^3]
#: the wheels of :class:`railbeam.noise.Contact`: "fe" the axisymmetric FE wheel (default,
#: :mod:`railbeam.noise.wheel_fe_modes`), "modal" the ring wheel of this module, "mass" its rigid
#: mass only; "cnossos" interacts as "mass" and radiates the published CNOSSOS-EU wheel transfer
#: function (:mod:`railbeam.noise.cnossos`)
WHEEL_OPTIONS = ("fe", "modal", "mass", "cnossos")


def ring_efficiency(order: int, k_a: np.ndarray) -> np.ndarray:
    """sigma_n(k a) of eq. (W3): 2D cylinder with radial velocity cos(n theta), k a > 0.

    Args:
        order: circumferential order n >= 0.
        k_a: Helmholtz numbers k a [-], any shape, > 0.

    Returns:
        The radiation efficiency, shape of ``k_a``.

    Raises:
        ValueError: a negative order or a k a that is not finite and positive.
    """
    if int(order) != order or order < 0:
        raise ValueError(f"order must be an integer >= 0, got {order!r}")
    x = np.asarray(k_a, dtype=float)
    if np.any(~np.isfinite(x)) or np.any(x <= 0):
        raise ValueError("k_a must be finite and > 0")
    with np.errstate(over="ignore"):
        h = np.abs(h1vp(int(order), x)) ** 2
    return np.asarray(np.where(np.isfinite(h), 2.0 / (np.pi * x * h), 0.0))


def ring_efficiency_low_ka(order: int, k_a: np.ndarray) -> np.ndarray:
    """Low-k a asymptote of eq. (W3): pi x / 2 (n = 0), 2 pi x^(2n+1) / (n!^2 4^n) (n >= 1)."""
    x = np.asarray(k_a, dtype=float)
    if order == 0:
        return np.asarray(np.pi * x / 2)
    return np.asarray(2 * np.pi * x ** (2 * order + 1) / (factorial(order) ** 2 * 4.0**order))


@dataclass(frozen=True)
class ModalWheel:
    """The ring-on-web wheel of eqs. (W1)-(W4) (SI units; every default an ASSUMPTION).

    mass_kg : unsprung mass per wheel M (half a wheelset with its axle share; default 600 kg)
    tread_radius_m : R_w (0.46 m: a 920 mm wheel)
    tyre_width_m, tyre_depth_m : tyre cross-section b x h (0.135 m x 0.065 m)
    web_thickness_m, web_length_m : web t and radial length L (0.025 m, 0.27 m)
    loss_factor : modal loss factor eta of the solid wheel (1e-3)
    max_order : highest nodal-diameter order n in the sum (10)
    """

    mass_kg: float = 600.0
    tread_radius_m: float = 0.46
    tyre_width_m: float = 0.135
    tyre_depth_m: float = 0.065
    web_thickness_m: float = 0.025
    web_length_m: float = 0.27
    loss_factor: float = 1e-3
    max_order: int = 10

    def __post_init__(self) -> None:
        """Check the fields; a bad value raises an error naming it."""
        positive("mass_kg", self.mass_kg, bounds=(50.0, 3000.0), unit="kg")
        positive("tread_radius_m", self.tread_radius_m, bounds=(0.2, 0.7), unit="m")
        positive("tyre_width_m", self.tyre_width_m, bounds=(0.05, 0.3), unit="m")
        positive("tyre_depth_m", self.tyre_depth_m, bounds=(0.01, 0.2), unit="m")
        positive("web_thickness_m", self.web_thickness_m, bounds=(0.005, 0.1), unit="m")
        positive("web_length_m", self.web_length_m, bounds=(0.05, 0.6), unit="m")
        positive("loss_factor", self.loss_factor, bounds=(1e-6, 0.5), unit="-")
        if not isinstance(self.max_order, int) or not 1 <= self.max_order <= 40:
            raise ValueError(f"max_order must be an integer in [1, 40], got {self.max_order!r}")
        if self.tyre_mass_kg >= self.mass_kg:
            raise ValueError(f"the tyre ({self.tyre_mass_kg:.0f} kg) must be lighter than "
                             f"mass_kg = {self.mass_kg} (the hub would have no mass)")

    @property
    def ring_radius_m(self) -> float:
        """Mean radius of the tyre ring R = R_w - h / 2 [m]."""
        return self.tread_radius_m - self.tyre_depth_m / 2

    @property
    def tyre_mass_kg(self) -> float:
        """m_r = 2 pi R rho A [kg]."""
        return 2 * np.pi * self.ring_radius_m * STEEL_RHO * self.tyre_width_m * self.tyre_depth_m

    @property
    def web_stiffness_n_per_m2(self) -> float:
        """Web stiffness k' = E t / L, radial stiffness per unit circumferential length [N/m^2]."""
        return STEEL_E * self.web_thickness_m / self.web_length_m

    def modes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Orders n, natural frequencies f_n [Hz] and modal masses M_n [kg] of eq. (W1)."""
        r, rho_a = self.ring_radius_m, STEEL_RHO * self.tyre_width_m * self.tyre_depth_m
        ei = STEEL_E * self.tyre_width_m * self.tyre_depth_m**3 / 12
        kw = self.web_stiffness_n_per_m2
        mr, mh = self.tyre_mass_kg, self.mass_kg - self.tyre_mass_kg
        n = np.arange(self.max_order + 1)
        nf = np.maximum(n, 1).astype(float)
        w2 = (ei * (nf**2 - 1) ** 2 / r**4 + kw) / (rho_a * (1 + 1 / nf**2))
        mass = rho_a * np.pi * r * (1 + 1 / nf**2)
        w2[0], mass[0] = STEEL_E / (STEEL_RHO * r**2) + kw / rho_a, 2 * np.pi * r * rho_a
        w2[1], mass[1] = np.pi * r * kw * (1 / mr + 1 / mh), mr * (1 + mr / mh)
        return n, np.sqrt(w2) / (2 * np.pi), mass

    def modal_receptances(self, freq_hz: np.ndarray) -> np.ndarray:
        """Each order's receptance at the contact [m/N], (nf, max_order + 1); eq. (W2)'s sum."""
        w = 2 * np.pi * np.asarray(freq_hz, dtype=float)[:, None]
        _, fn, mn = self.modes()
        wn2 = (2 * np.pi * fn) ** 2
        return np.asarray(1.0 / (mn * (wn2 * (1 + 1j * self.loss_factor) - w**2)))

    def receptance(self, freq_hz: np.ndarray) -> np.ndarray:
        """alpha_w of eq. (W2) [m/N], the shape of 1-D ``freq_hz``."""
        f = np.asarray(freq_hz, dtype=float)
        rigid = -1.0 / (self.mass_kg * (2 * np.pi * f) ** 2)
        return np.asarray(rigid + self.modal_receptances(f).sum(axis=1))

    def sound_power(self, freq_hz: np.ndarray, force: np.ndarray, modal: bool = True
                    ) -> np.ndarray:
        """Eq. (W4): sound power [W] for contact force amplitudes ``force`` [N] at ``freq_hz``.

        Args:
            freq_hz: frequencies [Hz], 1-D, > 0.
            force: complex contact force on the wheel (same shape), e.g. F / r of eq. (N3).
            modal: False leaves the modes out (the mass-only wheel: its rigid translation only).

        Returns:
            W_wheel, the shape of ``freq_hz`` (|force|^2 scaling, the chain's rms convention).
        """
        from railbeam.noise.radiation import C_AIR, RHO_AIR

        f = np.asarray(freq_hz, dtype=float)
        iw = 1j * 2 * np.pi * f
        ka = 2 * np.pi * f * self.tread_radius_m / C_AIR
        area = 2 * np.pi * self.tread_radius_m * self.tyre_width_m
        u = iw[:, None] * np.asarray(force, complex)[:, None] * (
            self.modal_receptances(f) if modal else np.zeros((f.size, self.max_order + 1)))
        u[:, 1] += iw * np.asarray(force, complex) * (-1.0 / (self.mass_kg * (2 * np.pi * f) ** 2))
        sig = np.stack([ring_efficiency(n, ka) for n in range(self.max_order + 1)], axis=1)
        weight = np.where(np.arange(self.max_order + 1) == 0, 1.0, 0.5)
        return np.asarray(RHO_AIR * C_AIR * area * np.sum(sig * weight * np.abs(u) ** 2, axis=1))
