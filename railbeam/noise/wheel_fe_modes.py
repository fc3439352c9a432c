"""The FE wheel's modes to 6 kHz (a cached table) and the wheel built from it, for the chain.

:func:`solve_wheel_modes` runs the axisymmetric FE model (:mod:`railbeam.noise.wheel_fe`) of a
wheel for the orders n = 0, 1, ... until an order has no mode below the limit, and keeps per
mode: n, the family and its axial nodal circles, the frequency, the modal damping ratio, the
mass-normalised radial and axial displacements at the contact phi_r, phi_z [1/sqrt(kg)] (3D
normalisation, orientation A; sign: the larger of the two positive), the modal masses at the
contact M_r = 1 / phi_r^2, M_z = 1 / phi_z^2 [kg], and, for the radiation models, the
area-mean square normal displacement of the mode over the wheel's axially facing surfaces (web
and rim sides) and radially facing surfaces (tread, rim underside, hub) [1/kg] and their areas.
``data/wheel_fe_920_modes.csv`` holds the default wheel's table (``python -m
railbeam.noise.wheel_fe_modes`` regenerates it; a test compares it with a fresh solve).

Modal damping (an ASSUMPTION, not sourced): zeta = 1e-3 for n = 0, 1e-2 for n = 1 (modes
coupled to the axle's bending) and 1e-4 for n >= 2, the values recalled from the TWINS-type wheel
model of Thompson (2009) "Railway Noise and Vibration", ch. 5, NOT verified: a search of the
public pages, documentation, code and issue corpora (Dec 2026; "railway wheel modal damping
ratio", "TWINS wheel damping loss factor", "wheel squeal modal damping", ...) found no readable
text stating railway-wheel modal damping values. Where they are likely published (titles found,
numbers not readable): Wu & Thompson (2001), ISVR Technical Memorandum 859 (a "simplified modal
wheel model"); Strasberg, Perfect & Elliott (1978), "Properties of railway wheels", Canadian
Acoustics 6(2) 28-40 (laboratory data on four wheels). The receptances use them as hysteretic
loss factors eta = 2 zeta (:mod:`railbeam.noise.wheel_modes`, eq. M1); pass ``damping=`` to
change them.

:class:`FEWheel` has the interface of :class:`railbeam.noise.wheel.ModalWheel` that
:class:`railbeam.noise.Contact` uses (``receptance``, ``sound_power``, ``mass_kg``) plus
``receptance_matrix`` (2 x 2: radial, axial; positive radial outward from the axle, positive
axial toward the field side, away from the flange). The rigid-body line -1 / (M w^2) of the
unsprung mass M (default 600 kg, as ModalWheel; the bore is clamped in the FE model, so its
modes are the wheel's on a rigid axle seat) is added on the diagonal. Its ``sound_power`` is
eq. (R1) of :mod:`railbeam.noise.wheel_radiation` over every mode (:meth:`FEWheel.wheel_modes`).
"""

from __future__ import annotations

import argparse
import csv
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from railbeam._data import data_file
from railbeam._validate import positive
from railbeam.noise.wheel_modes import WheelModes

if TYPE_CHECKING:
    from railbeam.noise.wheel_radiation import WheelPower, WheelRadiator

__all__ = ["CSV_COLUMNS", "DATA_FILE", "FEWheel", "FEModeTable", "read_modes",
           "solve_wheel_modes", "twins_damping", "write_modes"]

DATA_FILE = data_file("wheel_fe_920_modes.csv")

CSV_COLUMNS = ("n", "family", "nodal_circles", "frequency_hz", "damping_ratio",
               "phi_radial_per_sqrt_kg", "phi_axial_per_sqrt_kg", "modal_mass_radial_kg",
               "modal_mass_axial_kg", "msq_axial_faces_per_kg", "msq_radial_faces_per_kg")


def twins_damping(n: np.ndarray, family: list[str] | None = None) -> np.ndarray:
    """Modal damping ratios: 1e-3 (n = 0), 1e-2 (n = 1), 1e-4 (n >= 2).

    An ASSUMPTION: recalled from Thompson (2009), ch. 5, not verified; no citable source of
    railway-wheel modal damping values was found (the module docstring lists the search).
    """
    n = np.asarray(n)
    return np.where(n == 0, 1e-3, np.where(n == 1, 1e-2, 1e-4))


@dataclass(frozen=True)
class FEModeTable:
    """The per-mode table (each array (nm,), SI); see the module docstring for the columns.

    Attributes:
        areas_m2: (axially facing, radially facing) surface areas of the wheel [m^2].
        tread_radius_m, rim_width_m: for the placeholder radiation.
    """

    n: np.ndarray
    family: tuple[str, ...]
    nodal_circles: np.ndarray
    freq_hz: np.ndarray
    damping_ratio: np.ndarray
    phi_radial: np.ndarray
    phi_axial: np.ndarray
    msq_axial_faces: np.ndarray
    msq_radial_faces: np.ndarray
    areas_m2: tuple[float, float] = (0.0, 0.0)
    tread_radius_m: float = 0.46
    rim_width_m: float = 0.135

    @property
    def modal_mass_radial_kg(self) -> np.ndarray:
        """M_r = 1 / phi_r^2 [kg] (inf where the mode has no radial motion at the contact)."""
        with np.errstate(divide="ignore"):
            return np.asarray(1.0 / self.phi_radial**2)

    @property
    def modal_mass_axial_kg(self) -> np.ndarray:
        """M_z = 1 / phi_z^2 [kg]."""
        with np.errstate(divide="ignore"):
            return np.asarray(1.0 / self.phi_axial**2)

    def first(self, n: int, family: str, nodal_circles: int | None = None) -> float:
        """Lowest frequency [Hz] of order n in a family (NaN if none)."""
        sel = (self.n == n) & np.array([f == family for f in self.family])
        if nodal_circles is not None:
            sel &= self.nodal_circles == nodal_circles
        return float(self.freq_hz[sel].min()) if sel.any() else float("nan")


def solve_wheel_modes(geometry: object | None = None, f_max_hz: float = 6000.0,
                      element_size_m: float = 0.008, n_max: int = 30,
                      damping: Callable[[np.ndarray, list[str]], np.ndarray] = twins_damping
                      ) -> FEModeTable:
    """Solve the FE wheel's modes below ``f_max_hz`` for n = 0, 1, ... (see the module).

    Args:
        geometry: a :class:`railbeam.noise.wheel_geometry.WheelGeometry` (default 920 mm).
        f_max_hz: the frequency limit [Hz].
        element_size_m: the mesh's largest element side [m].
        n_max: the highest order tried.
        damping: damping ratios from (n, families).

    Returns:
        :class:`FEModeTable`.
    """
    from railbeam.noise.wheel_fe import classify, theta_weight, wheel_model
    from railbeam.noise.wheel_geometry import WheelGeometry, load_wheel_geometry

    g = load_wheel_geometry() if geometry is None else geometry
    if not isinstance(g, WheelGeometry):
        raise TypeError(f"geometry must be a WheelGeometry, got {type(g)}")
    fmax = positive("f_max_hz", f_max_hz, bounds=(10.0, 1e8), unit="Hz")
    model = wheel_model(g, element_size_m)
    faces = _surface_forms(model)
    cols: dict[str, list] = {k: [] for k in ("n", "fam", "nc", "f", "pr", "pz", "qa", "qr")}
    for n in range(int(n_max) + 1):
        om = model.modes(n, fmax)
        if om.freq_hz.size == 0:
            break
        fam, nc = classify(model, om)
        c = model.contact_rows @ om.shapes / np.sqrt(theta_weight(n))  # (2, nm)
        sign = np.where(np.abs(c[0]) >= np.abs(c[1]), np.sign(c[0]), np.sign(c[1]))
        c = c * np.where(sign == 0, 1.0, sign)
        c[np.abs(c) < 1e-10 * np.abs(c).max()] = 0.0  # round-off (the n = 0 torsion)
        qa, qr = _surface_msq(model, faces, om.shapes)
        qa, qr = (np.where(q < 1e-12 * q.max(), 0.0, q) for q in (qa, qr))
        cols["n"] += [n] * om.freq_hz.size
        cols["fam"] += fam
        cols["nc"] += list(nc)
        cols["f"] += list(om.freq_hz)
        cols["pr"] += list(c[0])
        cols["pz"] += list(c[1])
        cols["qa"] += list(qa)
        cols["qr"] += list(qr)
    n_arr = np.asarray(cols["n"], dtype=int)
    fams = tuple(cols["fam"])
    return FEModeTable(n_arr, fams, np.asarray(cols["nc"], int), np.asarray(cols["f"]),
                      np.asarray(damping(n_arr, list(fams)), dtype=float),
                      np.asarray(cols["pr"]), np.asarray(cols["pz"]), np.asarray(cols["qa"]),
                      np.asarray(cols["qr"]), faces["areas"], g.tread_radius_m,
                      g.rim_z_m[1] - g.rim_z_m[0])


def _surface_forms(model: object) -> dict:
    """Facet matrices of (U . n)^2 r over the axially / radially facing free boundary."""
    from railbeam._extras import require

    skfem = require("skfem", extra="wfe", feature="railbeam.noise.wheel_fe_modes")
    mesh = model.basis.mesh  # type: ignore[attr-defined]
    cr = model.clamp_radius_m  # type: ignore[attr-defined]
    bf = mesh.boundary_facets()
    mid = mesh.p[:, mesh.facets[:, bf]].mean(axis=1)
    if cr is not None:
        bf = bf[~np.isclose(mid[0], cr, atol=1e-9)]
    fb = skfem.FacetBasis(mesh, skfem.ElementQuad2(), facets=bf, intorder=4)
    out: dict = {}
    areas = []
    for name, axial in (("a", True), ("r", False)):
        def mask(w: object, axial: bool = axial) -> np.ndarray:
            nn = w.n  # type: ignore[attr-defined]
            return (np.abs(nn[1]) > np.abs(nn[0])) == axial
        for c1, c2 in ((0, 0), (0, 1), (1, 1)):
            out[name + str(c1) + str(c2)] = skfem.asm(skfem.BilinearForm(
                lambda u, v, w, c1=c1, c2=c2, m=mask: u * v * w.n[c1] * w.n[c2] * w.x[0] * m(w)),
                fb)
        areas.append(float(2 * np.pi * skfem.asm(skfem.Functional(
            lambda w, m=mask: w.x[0] * m(w)), fb)))
    out["areas"] = (areas[0], areas[1])
    return out


def _surface_msq(model: object, faces: dict, shapes: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Area-mean square normal displacement of the 3D-normalised modes [1/kg] (axial, radial)."""
    ns = model.n_scalar  # type: ignore[attr-defined]
    ur, uz = shapes[:ns], shapes[2 * ns:]
    res = []
    for name, area in zip(("a", "r"), faces["areas"], strict=True):
        q = (np.einsum("ik,ik->k", ur, faces[name + "00"] @ ur)
             + 2 * np.einsum("ik,ik->k", ur, faces[name + "01"] @ uz)
             + np.einsum("ik,ik->k", uz, faces[name + "11"] @ uz))
        res.append(q / (area / (2 * np.pi)) / (2 * np.pi))
    return res[0], res[1]


def write_modes(table: FEModeTable, path: str | Path = DATA_FILE) -> None:
    """Write the table as CSV (a comment header naming the regenerating command)."""
    p = Path(path)
    with p.open("w", newline="", encoding="utf-8") as fh:
        fh.write("# FE wheel modes (railbeam.noise.wheel_fe, default 920 mm wheel "
                 "data/wheel_920_straight.toml); regenerate: python -m "
                 "railbeam.noise.wheel_fe_modes\n")
        fh.write(f"# areas_axial_faces_m2={table.areas_m2[0]:.9g} "
                 f"areas_radial_faces_m2={table.areas_m2[1]:.9g} "
                 f"tread_radius_m={table.tread_radius_m:.9g} rim_width_m={table.rim_width_m:.9g}\n")
        w = csv.writer(fh)
        w.writerow(CSV_COLUMNS)
        for i in range(table.freq_hz.size):
            w.writerow([int(table.n[i]), table.family[i], int(table.nodal_circles[i]),
                        f"{table.freq_hz[i]:.9g}", f"{table.damping_ratio[i]:.6g}",
                        f"{table.phi_radial[i]:.9g}", f"{table.phi_axial[i]:.9g}",
                        f"{table.modal_mass_radial_kg[i]:.9g}",
                        f"{table.modal_mass_axial_kg[i]:.9g}",
                        f"{table.msq_axial_faces[i]:.9g}", f"{table.msq_radial_faces[i]:.9g}"])


def read_modes(path: str | Path = DATA_FILE) -> FEModeTable:
    """Read a table written by :func:`write_modes`."""
    p = Path(path)
    lines = p.read_text(encoding="utf-8").splitlines()
    meta = dict(kv.split("=") for kv in lines[1].lstrip("# ").split())
    rows = list(csv.DictReader(lines[2:]))
    if not rows or tuple(rows[0].keys()) != CSV_COLUMNS:
        raise ValueError(f"{p}: expected the columns {CSV_COLUMNS}")

    def col(k: str) -> np.ndarray:
        return np.array([float(r[k]) for r in rows])

    return FEModeTable(col("n").astype(int), tuple(r["family"] for r in rows),
                      col("nodal_circles").astype(int), col("frequency_hz"),
                      col("damping_ratio"), col("phi_radial_per_sqrt_kg"),
                      col("phi_axial_per_sqrt_kg"), col("msq_axial_faces_per_kg"),
                      col("msq_radial_faces_per_kg"),
                      (float(meta["areas_axial_faces_m2"]), float(meta["areas_radial_faces_m2"])),
                      float(meta["tread_radius_m"]), float(meta["rim_width_m"]))


@dataclass(frozen=True)
class FEWheel:
    """The FE wheel for the chain (interface of ModalWheel; see the module docstring).

    Attributes:
        modes: the mode table (default: the cached 920 mm wheel).
        mass_kg: unsprung mass per wheel for the rigid-body line [kg] (600 kg).
        rigid_body: add -1 / (M w^2) on the diagonal (False: the clamped-bore wheel alone).
        radiation: the modes' radiation efficiencies: "bem" (default: the axisymmetric boundary
            elements of :mod:`railbeam.noise.wheel_radiation_bem`, the cached wheel's own or,
            for another table, the nearest cached mode's of the same order and family), or a
            model of :class:`railbeam.noise.wheel_radiation.WheelRadiator` ("multipole",
            "baffled").
    """

    modes: FEModeTable | None = None
    mass_kg: float = 600.0
    rigid_body: bool = True
    radiation: str = "bem"

    def __post_init__(self) -> None:
        """Check the fields."""
        positive("mass_kg", self.mass_kg, bounds=(50.0, 3000.0), unit="kg")
        if self.radiation not in ("bem", "multipole", "baffled"):
            raise ValueError(f"radiation must be 'bem', 'multipole' or 'baffled', got "
                             f"{self.radiation!r}")
        if self.modes is not None and not isinstance(self.modes, FEModeTable):
            raise TypeError(f"modes must be FEModeTable, got {type(self.modes)}")

    @cached_property
    def table(self) -> FEModeTable:
        """The mode table (the cache by default, read once)."""
        return read_modes() if self.modes is None else self.modes

    @staticmethod
    def _frequencies(freq_hz: np.ndarray) -> np.ndarray:
        f = np.asarray(freq_hz, dtype=float)
        if f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
            raise ValueError("freq_hz must be a 1-D array of finite frequencies > 0")
        return f

    def _modal_terms(self, freq_hz: np.ndarray) -> tuple[WheelModes, np.ndarray]:
        """The wheel's modes as :class:`WheelModes` and their factors (nf, n_modes), eq. (M1)."""
        f = self._frequencies(freq_hz)
        wm = self._wheel_modes
        return wm, wm.modal_factors(f)

    def receptance_matrix(self, freq_hz: np.ndarray) -> np.ndarray:
        """The 2 x 2 contact receptance (nf, 2, 2) [m/N]: [[rr, rz], [zr, zz]] (module signs).

        The one modal sum of the chain: :meth:`WheelModes.receptance_matrix` (eq. M1 of
        :mod:`railbeam.noise.wheel_modes`, hysteretic damping, loss factor eta = 2 zeta) of
        :meth:`wheel_modes`, the rigid-body line included when ``rigid_body``.
        """
        return self._wheel_modes.receptance_matrix(self._frequencies(freq_hz))

    def receptance(self, freq_hz: np.ndarray) -> np.ndarray:
        """The radial point receptance at the contact [m/N] (the chain's alpha_w), (nf,)."""
        return np.asarray(self.receptance_matrix(freq_hz)[:, 0, 0])

    def modal_receptances(self, freq_hz: np.ndarray) -> np.ndarray:
        """Each order's radial receptance at the contact (nf, n_max + 1) [m/N] (eq. M1's terms)."""
        wm, d = self._modal_terms(freq_hz)
        out = np.zeros((d.shape[0], int(self.table.n.max()) + 1), dtype=complex)
        np.add.at(out.T, wm.n, (wm.shapes()[:, 0] ** 2 * d).T)
        return out

    def sound_power(self, freq_hz: np.ndarray, force: np.ndarray, modal: bool = True
                    ) -> np.ndarray:
        """Eq. (R1) of :mod:`railbeam.noise.wheel_radiation` for a radial contact force [W].

        Every mode (all families: the radial force at the contact, which lies off the web,
        drives the axial modes too) and the rigid-body line radiate, each with its efficiency
        (:meth:`radiated_power`).

        Args:
            freq_hz: frequencies [Hz], 1-D.
            force: the radial (vertical) contact force amplitudes [N] (nf,).
            modal: False: the rigid-body motion's power alone.
        """
        f = np.asarray(freq_hz, dtype=float)
        g = np.asarray(force, dtype=complex)
        if g.shape != f.shape:
            raise ValueError(f"force must have the shape of freq_hz {f.shape}, got {g.shape}")
        p = self.radiated_power(f, np.stack([g, np.zeros_like(g)], axis=1))
        return np.asarray(p.total if modal else p.by_family["rigid"])

    def radiated_power(self, freq_hz: np.ndarray, force_on_wheel: np.ndarray) -> WheelPower:
        """Eq. (R1) for (radial, axial) forces on the wheel (nf, 2) [N], by :attr:`radiation`."""
        from railbeam.noise.wheel_radiation import WheelRadiator, wheel_sound_power

        f = np.asarray(freq_hz, dtype=float)
        if self.radiation == "bem":
            from railbeam.noise.wheel_bem_cache import wheel_sound_power_bem

            return wheel_sound_power_bem(self._wheel_modes, f, force_on_wheel)
        return wheel_sound_power(self._wheel_modes, f, force_on_wheel,
                                 WheelRadiator(model=self.radiation))

    @cached_property
    def _wheel_modes(self) -> WheelModes:
        return self.wheel_modes()

    def wheel_modes(self, radiator: WheelRadiator | None = None) -> WheelModes:
        """The table as :class:`railbeam.noise.wheel_modes.WheelModes` (the per-mode interface).

        Modes with no motion at the contact are dropped (they are neither excited nor
        radiate). Families: "axial-0/1/2" by nodal circles, "radial", "circumferential"; the
        loss factor is 2 zeta; the rigid-body masses are ``mass_kg`` (if ``rigid_body``). The
        surface velocity ratio is the FE's area-mean square normal displacement over the faces
        the family radiates from (axially facing for the axial families, radially facing
        otherwise) times the FE area of those faces over the radiator's area of the family, so
        that S sigma <v^2> of eq. (R1) holds the FE's integral of v^2 over the faces.

        Args:
            radiator: the radiating geometry whose areas eq. (R1) uses (default
                :class:`railbeam.noise.wheel_radiation.WheelRadiator`).
        """
        from railbeam.noise.wheel_radiation import WheelRadiator

        rad = radiator if radiator is not None else WheelRadiator()
        t = self.table
        keep = (t.phi_radial != 0) | (t.phi_axial != 0)
        fams = tuple(f"axial-{min(int(c), 2)}" if f == "axial" else f
                     for f, c, k in zip(t.family, t.nodal_circles, keep, strict=True) if k)
        pr, pa = np.abs(t.phi_radial[keep]), t.phi_axial[keep]
        sign = np.where(t.phi_radial[keep] * pa < 0, -1.0, 1.0)
        with np.errstate(divide="ignore"):
            m_r, m_a = 1.0 / pr**2, 1.0 / pa**2
        axial = np.array([f.startswith("axial") for f in fams])
        msq = np.where(axial, t.msq_axial_faces[keep], t.msq_radial_faces[keep])
        fe_area = np.where(axial, t.areas_m2[0], t.areas_m2[1])
        s_area = np.array([rad.area_m2(f) for f in fams])
        rigid = self.mass_kg if self.rigid_body else float("inf")
        return WheelModes(t.n[keep], fams, t.freq_hz[keep], m_r, m_a, sign,
                          np.maximum(2 * t.damping_ratio[keep], 1e-6), rigid, rigid,
                          msq * fe_area / s_area, label="FE wheel (railbeam.noise.wheel_fe)")


def main(argv: list[str] | None = None) -> int:
    """Regenerate ``data/wheel_fe_920_modes.csv`` (``python -m railbeam.noise.wheel_fe_modes``)."""
    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--out", type=Path, default=DATA_FILE)
    ap.add_argument("--f-max", type=float, default=6000.0)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    table = solve_wheel_modes(f_max_hz=args.f_max)
    write_modes(table, args.out)
    print(f"{len(table.freq_hz)} modes to {args.f_max:g} Hz in {time.perf_counter() - t0:.1f} s"
          f" -> {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
