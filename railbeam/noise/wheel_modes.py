"""A wheel by its modes: the generic interface of the coupled interaction and the wheel radiation.

Any wheel model (the ring model of :mod:`railbeam.noise.wheel`, an axisymmetric FE wheel, a
measured modal set) enters as per-mode arrays: the number of nodal diameters n, the family
(:data:`FAMILIES`), the natural frequency, the modal masses at the contact radially and axially
and the sign of the cross term. For a mass-normalised mode the contact displacements are
phi_r = 1 / sqrt(M_r), phi_a = s / sqrt(M_a) (M = inf: no motion in that direction; s = +-1),
so the 2 x 2 receptance at the contact in (radial, axial) is (modal superposition with
hysteretic damping, e.g. Ewins 2000, "Modal Testing", ch. 2)

    alpha_ij(w) = -delta_ij / (M_i^rigid w^2) + sum_m phi_i,m phi_j,m / (w_m^2 (1 + i eta_m) - w^2)
                                                                                     (M1)

with the rigid-body line of the unsprung mass in each direction (M^rigid = inf drops it). The
directions are the track's: radial = vertical (y, positive down: the contact is at the bottom
of the wheel, where the outward radial direction points down) and axial = lateral (z).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railbeam._validate import positive
from railbeam.noise.wheel import ModalWheel

#: mode families: axial with 0 / 1 / >= 2 nodal circles, radial, circumferential (as the FE
#: wheel reports them; :meth:`railbeam.noise.wheel_fe_modes.FEWheel.wheel_modes`)
FAMILIES = ("axial-0", "axial-1", "axial-2", "radial", "circumferential")


@dataclass(frozen=True)
class WheelModes:
    """A wheel's modes at the contact (SI units; arrays of one value per mode).

    n : nodal diameters (>= 0); family : one of :data:`FAMILIES` per mode
    freq_hz : natural frequencies (> 0)
    mass_radial_kg, mass_axial_kg : modal masses at the contact (> 0, inf: no motion)
    cross_sign : sign s of phi_a relative to phi_r (+1 or -1)
    loss_factor : modal loss factor, a scalar or one per mode
    rigid_mass_vertical_kg, rigid_mass_lateral_kg : the rigid-body masses (inf: none)
    surface_velocity_ratio : mean-square normal velocity over the radiating surface per
        squared modal velocity (1/kg for mass-normalised modes), or None: 1 / wheel_mass_kg
        (the volume mean, an ASSUMPTION for plate-like modes; an FE wheel gives it exactly)
    wheel_mass_kg : the mass of the wheel itself (not the wheelset) [kg]; default 300 kg, an
        ASSUMPTION (a 920 mm solid wheel weighs roughly 300-350 kg)
    """

    n: np.ndarray
    family: tuple[str, ...]
    freq_hz: np.ndarray
    mass_radial_kg: np.ndarray
    mass_axial_kg: np.ndarray
    cross_sign: np.ndarray
    loss_factor: float | np.ndarray = 1e-3
    rigid_mass_vertical_kg: float = 600.0
    rigid_mass_lateral_kg: float = 600.0
    surface_velocity_ratio: np.ndarray | None = None
    wheel_mass_kg: float = 300.0
    label: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        """Check the arrays; a bad value raises an error naming it."""
        n = np.atleast_1d(np.asarray(self.n))
        size = n.size
        if n.ndim != 1 or size == 0 or np.any(n < 0) or np.any(n != np.round(n)):
            raise ValueError("n must be a 1-D array of integers >= 0")
        fam = tuple(self.family)
        if len(fam) != size or any(f not in FAMILIES for f in fam):
            raise ValueError(f"family must hold one of {FAMILIES} per mode ({size} modes)")
        arrays = {}
        for name in ("freq_hz", "mass_radial_kg", "mass_axial_kg", "cross_sign"):
            a = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            if a.shape != (size,):
                raise ValueError(f"{name} must have one value per mode ({size}), got {a.shape}")
            arrays[name] = a
        if np.any(~np.isfinite(arrays["freq_hz"])) or np.any(arrays["freq_hz"] <= 0):
            raise ValueError("freq_hz must be finite and > 0")
        for name in ("mass_radial_kg", "mass_axial_kg"):
            if np.any(np.isnan(arrays[name])) or np.any(arrays[name] <= 0):
                raise ValueError(f"{name} must be > 0 (inf: no motion in that direction)")
        if np.any(np.abs(arrays["cross_sign"]) != 1):
            raise ValueError("cross_sign must be +1 or -1 for every mode")
        eta = np.broadcast_to(np.asarray(self.loss_factor, dtype=float), (size,))
        if np.any(~np.isfinite(eta)) or np.any(eta <= 0) or np.any(eta > 1.0):
            raise ValueError("loss_factor must be in (0, 1]")
        for name in ("rigid_mass_vertical_kg", "rigid_mass_lateral_kg"):
            v = float(getattr(self, name))
            if not (v > 0):
                raise ValueError(f"{name} must be > 0 (inf: no rigid-body line)")
        positive("wheel_mass_kg", self.wheel_mass_kg, bounds=(10.0, 3000.0), unit="kg")
        if self.surface_velocity_ratio is not None:
            s = np.atleast_1d(np.asarray(self.surface_velocity_ratio, dtype=float))
            if s.shape != (size,) or np.any(~np.isfinite(s)) or np.any(s < 0):
                raise ValueError("surface_velocity_ratio must hold one finite value >= 0 "
                                 "per mode")
            object.__setattr__(self, "surface_velocity_ratio", s)
        object.__setattr__(self, "n", n.astype(int))
        object.__setattr__(self, "family", fam)
        for name, a in arrays.items():
            object.__setattr__(self, name, a)
        object.__setattr__(self, "loss_factor", np.array(eta))

    @property
    def size(self) -> int:
        """Number of modes."""
        return int(self.n.size)

    def shapes(self) -> np.ndarray:
        """Contact displacements (phi_r, phi_a) of the mass-normalised modes, (n_modes, 2)."""
        return np.stack([1 / np.sqrt(self.mass_radial_kg),
                         self.cross_sign / np.sqrt(self.mass_axial_kg)], axis=1)

    def modal_factors(self, freq_hz: np.ndarray) -> np.ndarray:
        """1 / (w_m^2 (1 + i eta_m) - w^2), (nf, n_modes)."""
        w = 2 * np.pi * np.asarray(freq_hz, dtype=float)[:, None]
        wn2 = (2 * np.pi * self.freq_hz) ** 2
        return np.asarray(1.0 / (wn2 * (1 + 1j * np.asarray(self.loss_factor)) - w**2))

    def receptance_matrix(self, freq_hz: np.ndarray) -> np.ndarray:
        """Eq. (M1): the 2 x 2 contact receptance [m/N], (nf, 2, 2), (radial, axial)."""
        f = np.asarray(freq_hz, dtype=float)
        if f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
            raise ValueError("freq_hz must be a 1-D array of finite frequencies > 0")
        phi = self.shapes()
        out = np.einsum("fm,mi,mj->fij", self.modal_factors(f), phi, phi)
        w2 = (2 * np.pi * f) ** 2
        out[:, 0, 0] -= 1.0 / (self.rigid_mass_vertical_kg * w2)
        out[:, 1, 1] -= 1.0 / (self.rigid_mass_lateral_kg * w2)
        return np.asarray(out)

    def modal_velocities(self, freq_hz: np.ndarray, force_on_wheel: np.ndarray) -> np.ndarray:
        """Modal velocities i w q_m [m/s kg^0.5] for forces on the wheel (nf, 2), (nf, n_modes)."""
        f = np.asarray(freq_hz, dtype=float)
        g = np.asarray(force_on_wheel, dtype=complex)
        q = self.modal_factors(f) * (g @ self.shapes().T)
        return np.asarray(1j * 2 * np.pi * f[:, None] * q)

    def velocity_ratios(self) -> np.ndarray:
        """Mean-square surface normal velocity per squared modal velocity (n_modes,) [1/kg]."""
        if self.surface_velocity_ratio is not None:
            return np.asarray(self.surface_velocity_ratio)
        return np.full(self.size, 1.0 / self.wheel_mass_kg)


def from_modal_wheel(wheel: ModalWheel | None = None,
                     rigid_mass_lateral_kg: float | None = None) -> WheelModes:
    """The ring wheel of :mod:`railbeam.noise.wheel` (radial modes only) as :class:`WheelModes`.

    Its order-n modes (eq. W1, modal masses at the contact M_n) are the "radial" family with
    no axial motion (M_a = inf); the rigid-body line is its unsprung mass, vertically and (unless
    given) laterally. The surface velocity ratio is left to the default.
    """
    w = wheel if wheel is not None else ModalWheel()
    n, fn, mn = w.modes()
    return WheelModes(n, ("radial",) * n.size, fn, mn, np.full(n.size, np.inf),
                      np.ones(n.size), w.loss_factor, w.mass_kg,
                      w.mass_kg if rigid_mass_lateral_kg is None else rigid_mass_lateral_kg,
                      label="ring wheel (railbeam.noise.wheel)")
