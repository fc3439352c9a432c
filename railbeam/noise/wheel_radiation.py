"""Sound radiation of a wheel from its modes: radiation efficiencies per mode family and power.

A wheel given by its modes (:class:`railbeam.noise.wheel_modes.WheelModes`) radiates, mode by
mode and incoherently (modes of different n are orthogonal over the circumference; those of the
same n in different families are summed in power, an approximation),

    W = rho c sum_m S_m sigma_m(f) <v^2>_m,   <v^2>_m = s_m |i w q_m|^2                  (R1)

with q_m the modal coordinate of a mass-normalised mode driven by the contact forces, s_m the
mean-square normal velocity over the radiating surface per squared modal velocity
(:meth:`WheelModes.velocity_ratios`), S_m the radiating area of the mode's family and sigma_m
its radiation efficiency. Velocities are rms amplitudes (the chain's |F|^2 convention). The
rigid-body motions radiate too: the lateral translation as an axial n = 0 motion of the whole
disc, the vertical translation as a radial n = 1 motion of the tread (mean square |v|^2 / 2).

Radiating areas (``WheelRadiator``): axial families both faces of the disc between the hub and
the tread radius, S = 2 pi (R^2 - R_hub^2); the radial family the tread, S = 2 pi R b.

Radiation efficiencies, two models (``WheelRadiator.model``):

* ``"multipole"`` (default) -- each mode radiates as the spherical harmonic of the same angular
  order on a sphere of the wheel's radius R, whose efficiency is exact (Morse & Ingard 1968,
  "Theoretical Acoustics", section 7.2; Junger & Feit 1986, ch. 6):

      sigma_l(k R) = 1 / ((k R)^2 |h_l'(k R)|^2)                                       (R2)

  (h_l the spherical Hankel function; l = 0 the pulsating sphere (kR)^2 / (1 + (kR)^2), l = 1
  the oscillating sphere (kR)^4 / (4 + (kR)^4); low kR: (kR)^(2l+2) / ((l+1)^2 ((2l-1)!!)^2);
  -> 1 at high kR). The order is l = n + 1 for the axial families (a disc vibrating out of its
  plane with n nodal diameters is a multipole one order above n: n = 0 is a dipole) and l = n
  for the radial family (n = 0 breathing: a monopole; n = 1: a dipole). This is an ASSUMPTION
  with the low-frequency character Thompson & Jones (2002, "Sound radiation from a vibrating
  railway wheel", JSV 253(2), 401-419) describe (monopole- and dipole-like wheel radiation,
  efficiencies rising more steeply with n): their fitted formulae for railway-wheel modes could
  NOT be retrieved here (search of the stored literature found only the abstract), so they are
  not used and not quoted. An axial mode with a nodal circle cancels more at low frequency than
  l = n + 1 gives: for it the model is an upper estimate.
* ``"baffled"`` -- the axial families as a disc in a rigid baffle on each face (an upper
  estimate at low frequency: the baffle removes the cancellation around the rim), with radial
  velocity profile V(r) cos(n theta) (default uniform, V = 1, between R_hub and R), by the
  wavenumber (Hankel-transform) form of the Rayleigh integral (Williams 1999, "Fourier
  Acoustics", ch. 2; derived here for the n-th circumferential order):

      sigma = k^2 int_0^(pi/2) |H_n(k sin t)|^2 sin t dt / int V^2 r dr,
      H_n(kappa) = int V(r) J_n(kappa r) r dr                                           (R3)

  which for the rigid piston (n = 0, V = 1, no hub) is 1 - J1(2 k R) / (k R) (eq. N10). The
  radial family keeps eq. (R2) in both models.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.special import jv, roots_legendre, spherical_jn, spherical_yn

from railbeam._validate import positive
from railbeam.noise.radiation import C_AIR, RHO_AIR
from railbeam.noise.wheel_modes import WheelModes

RADIATION_MODELS = ("multipole", "baffled")


def sphere_efficiency(order: int, k_a: np.ndarray) -> np.ndarray:
    """Eq. (R2): efficiency of a sphere whose normal velocity is a spherical harmonic of order l.

    Args:
        order: l >= 0.
        k_a: Helmholtz numbers k a > 0, any shape.

    Returns:
        sigma_l, the shape of ``k_a`` (0 where it underflows).

    Example:
        >>> float(sphere_efficiency(1, np.array([1.0]))[0])  # (ka)^4 / (4 + (ka)^4)
        0.2
    """
    if int(order) != order or order < 0:
        raise ValueError(f"order must be an integer >= 0, got {order!r}")
    x = np.asarray(k_a, dtype=float)
    if np.any(~np.isfinite(x)) or np.any(x <= 0):
        raise ValueError("k_a must be finite and > 0")
    ell = int(order)
    with np.errstate(over="ignore", invalid="ignore"):
        d = spherical_jn(ell, x, derivative=True) ** 2 + spherical_yn(ell, x, derivative=True) ** 2
        s = 1.0 / (x**2 * d)
    return np.asarray(np.where(np.isfinite(s), s, 0.0))


def baffled_disc_efficiency(order: int, k_a: np.ndarray, inner_ratio: float = 0.0,
                            profile: Callable[[np.ndarray], np.ndarray] | None = None,
                            points: int = 96) -> np.ndarray:
    """Eq. (R3): a baffled annulus (inner radius inner_ratio * a) with velocity V(r) cos(n theta).

    Args:
        order: nodal diameters n >= 0.
        k_a: k times the outer radius a, > 0, any 1-D shape.
        inner_ratio: hub radius / outer radius, in [0, 1).
        profile: V as a function of r / a (default: uniform).
        points: Gauss-Legendre points per integral (r and t); enough for k a <~ points / 3.

    Returns:
        sigma, the shape of ``k_a``.
    """
    if int(order) != order or order < 0:
        raise ValueError(f"order must be an integer >= 0, got {order!r}")
    x = np.atleast_1d(np.asarray(k_a, dtype=float))
    if np.any(~np.isfinite(x)) or np.any(x <= 0):
        raise ValueError("k_a must be finite and > 0")
    r0 = float(inner_ratio)
    if not 0.0 <= r0 < 1.0:
        raise ValueError(f"inner_ratio must be in [0, 1), got {inner_ratio!r}")
    gr, wr = roots_legendre(int(points))
    r = r0 + (1 - r0) * (gr + 1) / 2  # r / a in (r0, 1)
    wr = wr * (1 - r0) / 2
    v = np.ones_like(r) if profile is None else np.asarray(profile(r), dtype=float)
    gt, wt = roots_legendre(int(points))
    t = np.pi / 4 * (gt + 1)
    wt = wt * np.pi / 4
    kappa = x[:, None, None] * np.sin(t)[None, :, None]  # (nk, nt, 1) in units of 1/a
    h = np.sum(v * jv(int(order), kappa * r) * r * wr, axis=-1)  # (nk, nt)
    num = x**2 * np.sum(np.abs(h) ** 2 * np.sin(t) * wt, axis=-1)
    return np.asarray((num / np.sum(v**2 * r * wr)).reshape(np.shape(k_a)))


@dataclass(frozen=True)
class WheelRadiator:
    """The wheel's radiating geometry (SI units; defaults: a 920 mm wheel, ASSUMPTIONS).

    radius_m : tread radius R (0.46 m); hub_radius_m : R_hub (0.1 m)
    tread_width_m : b (0.135 m, as the ring wheel's tyre)
    model : one of :data:`RADIATION_MODELS`
    """

    radius_m: float = 0.46
    hub_radius_m: float = 0.10
    tread_width_m: float = 0.135
    model: str = "multipole"

    def __post_init__(self) -> None:
        """Check the fields; a bad value raises an error naming it."""
        positive("radius_m", self.radius_m, bounds=(0.1, 1.0), unit="m")
        positive("hub_radius_m", self.hub_radius_m, allow_zero=True, bounds=(0.0, 0.9), unit="m")
        positive("tread_width_m", self.tread_width_m, bounds=(0.01, 0.5), unit="m")
        if self.hub_radius_m >= self.radius_m:
            raise ValueError("hub_radius_m must be smaller than radius_m")
        if self.model not in RADIATION_MODELS:
            raise ValueError(f"model must be one of {RADIATION_MODELS}, got {self.model!r}")

    def area_m2(self, family: str) -> float:
        """Radiating area S of a family: 2 pi (R^2 - R_hub^2) axial, 2 pi R b radial.

        The circumferential family (FE wheel) radiates from the tread as the radial one.
        """
        if family in ("radial", "circumferential"):
            return float(2 * np.pi * self.radius_m * self.tread_width_m)
        return float(2 * np.pi * (self.radius_m**2 - self.hub_radius_m**2))

    def efficiency(self, family: str, n: int, freq_hz: np.ndarray) -> np.ndarray:
        """sigma(f) of a mode of ``family`` with ``n`` nodal diameters (eqs. R2, R3)."""
        ka = 2 * np.pi * np.asarray(freq_hz, dtype=float) * self.radius_m / C_AIR
        if family in ("radial", "circumferential"):
            return sphere_efficiency(n, ka)
        if self.model == "baffled":
            return baffled_disc_efficiency(n, ka, self.hub_radius_m / self.radius_m)
        return sphere_efficiency(n + 1, ka)


@dataclass(frozen=True)
class WheelPower:
    """The wheel's sound power [W] at ``freq_hz`` (nf,).

    total : all modes and the rigid-body motions; by_family : {family or "rigid": (nf,)}
    per_mode : (nf, n_modes)
    rigid_parts : {"rigid-vertical", "rigid-lateral"}: the two rigid-body motions' shares of
        by_family["rigid"] (nf,)
    """

    freq_hz: np.ndarray
    total: np.ndarray
    by_family: dict[str, np.ndarray]
    per_mode: np.ndarray
    rigid_parts: dict[str, np.ndarray] = field(default_factory=dict)


def wheel_sound_power(modes: WheelModes, freq_hz: np.ndarray, force_on_wheel: np.ndarray,
                      radiator: WheelRadiator | None = None,
                      efficiency: np.ndarray | None = None,
                      rigid_efficiency: tuple[np.ndarray, np.ndarray] | None = None
                      ) -> WheelPower:
    """Eq. (R1): the wheel's sound power for the contact forces on it.

    Args:
        modes: the wheel's modes.
        freq_hz: frequencies [Hz], 1-D, > 0.
        force_on_wheel: (radial, axial) rms force on the wheel [N], (nf, 2) -- e.g. minus the
            ``force`` of :func:`railbeam.noise.interaction2.coupled_interaction` per unit
            roughness.
        radiator: radiating geometry and model (default :class:`WheelRadiator`).
        efficiency: optional sigma per mode (nf, n_modes) instead of the radiator's model (e.g.
            from a boundary-element solution).
        rigid_efficiency: optional (vertical, lateral) sigma of the rigid-body motions (nf,)
            each, normalised as the model's (radial area and |V|^2 / 2 vertically, the axial
            area and |V|^2 laterally); default the model's.

    Returns:
        :class:`WheelPower`.
    """
    f = np.asarray(freq_hz, dtype=float)
    if f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ValueError("freq_hz must be a 1-D array of finite frequencies > 0")
    g = np.asarray(force_on_wheel, dtype=complex)
    if g.shape != (f.size, 2):
        raise ValueError(f"force_on_wheel must have shape ({f.size}, 2), got {g.shape}")
    rad = radiator if radiator is not None else WheelRadiator()
    if efficiency is None:
        sig = np.stack([rad.efficiency(fam, int(n), f) for fam, n in zip(modes.family, modes.n,
                                                                         strict=True)], axis=1)
    else:
        sig = np.asarray(efficiency, dtype=float)
        if sig.shape != (f.size, modes.size) or np.any(~np.isfinite(sig)) or np.any(sig < 0):
            raise ValueError(f"efficiency must be finite, >= 0, of shape ({f.size}, "
                             f"{modes.size}), got {sig.shape}")
    area = np.array([rad.area_m2(fam) for fam in modes.family])
    v2 = np.abs(modes.modal_velocities(f, g)) ** 2 * modes.velocity_ratios()
    per_mode = RHO_AIR * C_AIR * area * sig * v2
    w = 2 * np.pi * f
    rigid_v = 1j * w[:, None] * g / (-w[:, None] ** 2 * np.array(
        [modes.rigid_mass_vertical_kg, modes.rigid_mass_lateral_kg]))
    sv, sl = (rad.efficiency("radial", 1, f), rad.efficiency("axial-0", 0, f)) \
        if rigid_efficiency is None else rigid_efficiency
    parts = {"rigid-vertical": RHO_AIR * C_AIR * rad.area_m2("radial") * sv
             * np.abs(rigid_v[:, 0]) ** 2 / 2,
             "rigid-lateral": RHO_AIR * C_AIR * rad.area_m2("axial-0") * sl
             * np.abs(rigid_v[:, 1]) ** 2}
    rigid = parts["rigid-vertical"] + parts["rigid-lateral"]
    fams = {fam: per_mode[:, [i for i, x in enumerate(modes.family) if x == fam]].sum(axis=1)
            for fam in dict.fromkeys(modes.family)}
    fams["rigid"] = rigid
    return WheelPower(f, per_mode.sum(axis=1) + rigid, fams, per_mode, parts)
