"""The FE wheel's radiation by the axisymmetric boundary-element method, mode by mode.

The generator is the boundary of the FE wheel's cross-section mesh (:mod:`railbeam.noise.wheel_fe`,
default ``data/wheel_920_straight.toml``), a closed polygon in (r, z) traversed counter-clockwise
(outward normal into the air), one BEM element per boundary facet of the FE mesh (``subdivide``
splits each). The surface is the whole wheel in free field: the bore (clamped in the FE model) is
part of the surface with zero velocity; the axle, the other wheel, the rail and the ground are NOT
modelled. Each mode's normal velocity on the boundary is the FE shape's (U_r n_r + U_z n_z)
cos(n phi) (orientation A) interpolated at the element midpoints (the 3D mass-normalised mode:
U / sqrt(c_n), c_n = 2 pi or pi); one BEM matrix per (n, frequency) serves every mode of that
order (:mod:`railbeam.noise.bem_axi`, CHIEF points inside the section).

Normalisation, exactly as eq. (R1) of :mod:`railbeam.noise.wheel_radiation` uses sigma with
:meth:`railbeam.noise.wheel_fe_modes.FEWheel.wheel_modes`: for a unit rms modal velocity the BEM
power W_m = Re int p conj(v) dS (rms) gives

    sigma_m = W_m / (rho c S_m s_m),                                                   (RB1)

S_m the radiator's area of the mode's family and s_m its velocity ratio (``velocity_ratios``), so
that S_m s_m is the FE integral of |v|^2 over the family's faces (axially facing faces for the
axial families, radially facing ones otherwise); the BEM power includes every face, so sigma_m
may exceed the one-face value. The rigid-body motions, normalised as ``wheel_sound_power``'s
rigid terms: the lateral translation (n = 0, U_z = 1) sigma = W / (rho c S_axial |V|^2), the
vertical translation (n = 1, U_r = 1, U_t = -1) sigma = W / (rho c S_radial |V|^2 / 2).

Directivity per family: the far-field |p|^2 R^2 averaged over phi (polar angle theta from the
axle axis, +z toward the field side; :func:`default_theta_rad`, every 0.5 deg within 20 deg of
the axis where the beams of the axial motions are), summed over the family's modes weighted by
|modal velocity|^2 under a unit radial contact force (the chain's main excitation; a stated
choice), averaged over each band's frequencies and normalised so that int D dOmega = 4 pi (by
the surface power, which equals the far-field integral). The rigid-body motions get their own
rows (``RIGID_KEYS``).

``python -m railbeam.noise.wheel_radiation_bem`` regenerates ``data/wheel_fe_920_radiation.csv``
and ``data/wheel_fe_920_directivity.csv`` (a test recomputes a subset of both); they are read and
used (eq. R1 with the BEM efficiencies) by :mod:`railbeam.noise.wheel_bem_cache`, whose names
this module re-exports.
"""

from __future__ import annotations

import argparse
import csv
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import railbeam.noise.bem_axi as bem_axi
from railbeam.core.decay import third_octave_bands
from railbeam.noise.radiation import C_AIR, RHO_AIR
from railbeam.noise.wheel_bem_cache import (
    DIRECTIVITY_FILE,
    RADIATION_FILE,
    RIGID_KEYS,
    WheelBEMRadiation,
    _data_path,
    bem_efficiency,
    load_directivity,
    load_radiation,
    matched_efficiency,
    rigid_efficiencies,
    wheel_directivity_table,
    wheel_sound_power_bem,
)
from railbeam.noise.wheel_fe import AxisymmetricModel, theta_weight, wheel_model
from railbeam.noise.wheel_fe_modes import FEWheel
from railbeam.noise.wheel_modes import WheelModes
from railbeam.noise.wheel_radiation import WheelRadiator

#: the cache's reading and use live in :mod:`railbeam.noise.wheel_bem_cache` (re-exported here)
__all__ = ["DIRECTIVITY_FILE", "RADIATION_FILE", "RIGID_KEYS", "BEMWheelModes",
           "WheelBEMRadiation", "bem_efficiency", "bem_wheel_modes", "boundary_polygon",
           "default_freq_grid_hz", "default_theta_rad", "family_directivity", "load_directivity",
           "load_radiation", "matched_efficiency", "rigid_efficiencies", "solve_radiation",
           "wheel_directivity_table", "wheel_sound_power_bem", "write_caches"]

#: an efficiency is resolved when Re int p v* dS exceeds this fraction of its modulus (below it,
#: round-off: modes of high n far below coincidence, sigma < ~1e-10, stored as NaN)
RESOLVED = 1e-10
_HEADER = ("# {what} of the FE wheel (railbeam.noise.wheel_radiation_bem: axisymmetric BEM, "
           "railbeam.noise.bem_axi, on the FE mesh boundary of data/wheel_920_straight.toml; "
           "free field, axle not modelled); regenerate: "
           "python -m railbeam.noise.wheel_radiation_bem\n")


def default_freq_grid_hz() -> np.ndarray:
    """Three points per one-third octave band, 93 Hz - 7 kHz: 100 * 2^(j / 9), j = -1..55."""
    return np.asarray(100.0 * 2.0 ** (np.arange(-1, 56) / 9.0))


def default_theta_rad() -> np.ndarray:
    """Far-field angles: every 0.5 deg within 20 deg of the axis (the beams), else 2.5 deg."""
    return np.radians(np.unique(np.r_[np.arange(0.0, 20.0, 0.5), np.arange(20.0, 160.0, 2.5),
                                      np.arange(160.0, 180.01, 0.5)]))


def boundary_polygon(model: AxisymmetricModel) -> np.ndarray:
    """The FE mesh's boundary as a closed counter-clockwise polygon (nv, 2) (r, z) [m]."""
    mesh = model.basis.mesh
    fac = mesh.facets[:, mesh.boundary_facets()]
    nb: dict[int, list[int]] = {}
    for a, b in fac.T:
        nb.setdefault(int(a), []).append(int(b))
        nb.setdefault(int(b), []).append(int(a))
    if any(len(v) != 2 for v in nb.values()):
        raise ValueError("the FE mesh boundary is not one simple closed curve")
    loop, prev = [int(fac[0, 0])], -1
    while True:
        cur = loop[-1]
        nxt = nb[cur][0] if nb[cur][0] != prev else nb[cur][1]
        if nxt == loop[0]:
            break
        loop.append(nxt)
        prev = cur
    if len(loop) != len(nb):
        raise ValueError("the FE mesh boundary has more than one loop (a hole in the section)")
    p = np.asarray(mesh.p[:, loop].T, dtype=float)
    area = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
    return p if area > 0 else p[::-1].copy()


@dataclass(frozen=True)
class BEMWheelModes:
    """The wheel's modes on the BEM elements (the modes of ``FEWheel().wheel_modes()``, in order).

    Attributes:
        elements: the BEM elements (N).
        n, family, freq_hz: per mode (nm,), as the WheelModes.
        vn: normal velocity of a unit modal velocity at the element midpoints (N, nm) [1/sqrt(kg)].
        norm: S_m s_m of eq. (RB1) (nm,) [m^2/kg].
        modes: the WheelModes.
        rigid_vn: the rigid-body motions' unit normal velocities (N, 2) (``RIGID_KEYS``).
        rigid_norm: their normalisations (S_radial / 2, S_axial) [m^2].
    """

    elements: bem_axi.AxiElements
    n: np.ndarray
    family: tuple[str, ...]
    freq_hz: np.ndarray
    vn: np.ndarray
    norm: np.ndarray
    modes: WheelModes
    rigid_vn: np.ndarray
    rigid_norm: np.ndarray

    @property
    def orders(self) -> list[int]:
        """The orders with modes or rigid motions, sorted."""
        return sorted({int(x) for x in self.n} | {0, 1})


def bem_wheel_modes(wheel: FEWheel | None = None, model: AxisymmetricModel | None = None,
                    subdivide: int = 1, radiator: WheelRadiator | None = None,
                    f_max_hz: float = 6000.0, rel_tol: float = 1e-6) -> BEMWheelModes:
    """Re-solve the FE wheel per order and put each kept mode's normal velocity on the elements.

    The modes are matched to ``wheel.table`` row by row (per order, in frequency order; the
    re-solved frequencies must agree within ``rel_tol``) and the rows ``wheel_modes`` drops (no
    motion at the contact) are dropped the same way, so the result has exactly the modes of
    ``wheel.wheel_modes(radiator)`` in their order.

    Raises:
        ValueError: if the re-solved modes do not match the table.
    """
    w = FEWheel() if wheel is None else wheel
    m = wheel_model() if model is None else model
    rad = WheelRadiator() if radiator is None else radiator
    if int(subdivide) != subdivide or subdivide < 1:
        raise ValueError(f"subdivide must be an integer >= 1, got {subdivide!r}")
    poly = boundary_polygon(m)
    seg = np.hypot(*(np.roll(poly, -1, axis=0) - poly).T)
    el = bem_axi.polyline_elements(poly, float(seg.max()) / subdivide * (1 + 1e-9), closed=True)
    t = w.table
    keep = (t.phi_radial != 0) | (t.phi_axial != 0)
    wm = w.wheel_modes(rad)
    ns = m.n_scalar
    x = el.midpoint - 1e-7 * el.normal  # just inside the section for the probes
    probe = m.probe(x.T)
    cols = []
    for n in sorted({int(v) for v in t.n}):
        rows = np.flatnonzero(t.n == n)
        om = m.modes(n, f_max_hz)
        if om.freq_hz.size != rows.size or np.any(
                np.abs(om.freq_hz / t.freq_hz[rows] - 1) > rel_tol):
            raise ValueError(f"order {n}: the FE re-solve ({om.freq_hz.size} modes) does not match "
                             f"the mode table ({rows.size} modes); regenerate the table")
        ur, uz = probe @ om.shapes[:ns], probe @ om.shapes[2 * ns:]
        v = (ur * el.normal[:, :1] + uz * el.normal[:, 1:]) / np.sqrt(theta_weight(n))
        cols.append(v[:, keep[rows]])
    vn = np.hstack(cols)
    norm = wm.velocity_ratios() * np.array([rad.area_m2(f) for f in wm.family])
    rigid = np.stack([el.normal[:, 0], el.normal[:, 1]], axis=1)
    rnorm = np.array([rad.area_m2("radial") / 2, rad.area_m2("axial-0")])
    return BEMWheelModes(el, np.asarray(wm.n), tuple(wm.family), np.asarray(wm.freq_hz), vn,
                         norm, wm, rigid, rnorm)


def solve_radiation(bm: BEMWheelModes, freq_hz: np.ndarray, theta_rad: np.ndarray | None = None,
                    chief_count: int = 16, rho: float = RHO_AIR, c: float = C_AIR
                    ) -> WheelBEMRadiation:
    """Every mode's (and rigid motion's) efficiency (RB1) and far-field pattern at ``freq_hz``."""
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ValueError("freq_hz must be a 1-D array of finite frequencies > 0")
    el = bm.elements
    cp = bem_axi.default_chief_points(el, chief_count)
    th = None if theta_rad is None else np.asarray(theta_rad, dtype=float)
    nm = bm.n.size
    sig = np.zeros((f.size, nm))
    sig_r = np.zeros((f.size, 2))
    nt = 0 if th is None else th.size
    pat, pat_r = np.zeros((f.size, nm, nt)), np.zeros((f.size, 2, nt))
    pw, pw_r = np.zeros((f.size, nm)), np.zeros((f.size, 2))
    for i, fi in enumerate(f):
        k = 2 * np.pi * fi / c
        ops = bem_axi.operators(el, k, bm.orders, cp)
        for n in bm.orders:
            sel = np.flatnonzero(bm.n == n)
            rig = [j for j, nr in enumerate((1, 0)) if nr == n]
            v = np.hstack([bm.vn[:, sel], bm.rigid_vn[:, rig]])
            if v.shape[1] == 0:
                continue
            p = bem_axi.solve_surface_pressure(el, v, k, n, cp, rho, c, ops[n])
            w_c = np.sum(p * np.conj(v) * el.area_m2(n)[:, None], axis=0)
            # per unit rms velocity; below the solver's precision (Re W < RESOLVED |W|): NaN
            w_rms = np.where(w_c.real > RESOLVED * np.abs(w_c), w_c.real, np.nan)
            ns = sel.size
            pw[i, sel], pw_r[i, rig] = w_c.real[:ns], w_c.real[ns:]
            sig[i, sel] = w_rms[:ns] / (rho * c * bm.norm[sel])
            sig_r[i, rig] = w_rms[ns:] / (rho * c * bm.rigid_norm[rig])
            if th is not None:
                d = bem_axi.far_field_pattern(el, p, v, k, n, th, rho, c).T  # peak -> rms: x 1
                pat[i, sel], pat_r[i, rig] = d[:ns], d[ns:]
    return WheelBEMRadiation(f, bm.n, bm.family, bm.freq_hz, sig, sig_r, th,
                             pat if th is not None else None, pat_r if th is not None else None,
                             pw, pw_r)


def family_directivity(rad: WheelBEMRadiation, modes: WheelModes, band_hz: np.ndarray,
                       force_on_wheel: tuple[complex, complex] = (1.0, 0.0)
                       ) -> dict[str, np.ndarray]:
    """Per family (and rigid motion), D (nb, nt) with int D dOmega = 4 pi (see the module).

    Each band takes the grid frequencies within a factor 2^(1/6) of its centre. The sphere
    integral of the patterns is the surface power (int pattern dOmega = rho c W, exact for the
    BEM field; tested within 1 %), so the normalisation does not depend on the angle grid.
    """
    if (rad.pattern is None or rad.theta_rad is None or rad.pattern_rigid is None
            or rad.power is None or rad.power_rigid is None):
        raise ValueError("rad has no far-field patterns (solve with theta_rad)")
    f = rad.freq_hz
    g = np.tile(np.asarray(force_on_wheel, complex), (f.size, 1))
    wq = np.abs(modes.modal_velocities(f, g)) ** 2                                 # (nf, nm)
    fams = {fam: np.array([x == fam for x in rad.family]) for fam in dict.fromkeys(rad.family)}
    raw = {fam: (np.einsum("fm,fmt->ft", wq[:, s], rad.pattern[:, s]),
                 np.einsum("fm,fm->f", wq[:, s], rad.power[:, s])) for fam, s in fams.items()}
    raw |= {key: (rad.pattern_rigid[:, j], rad.power_rigid[:, j])
            for j, key in enumerate(RIGID_KEYS)}
    out = {}
    for fam, (r, w) in raw.items():
        sel = [np.abs(np.log2(f / b)) <= 1 / 6 + 1e-9 for b in band_hz]
        d = np.stack([r[s].mean(axis=0) for s in sel])
        integral = np.array([w[s].mean() for s in sel]) * RHO_AIR * C_AIR
        out[fam] = 4 * np.pi * d / integral[:, None]
    return out


def write_caches(rad: WheelBEMRadiation, directivity: dict[str, np.ndarray], band_hz: np.ndarray,
                 elements: int, seconds: float) -> tuple[Path, Path]:
    """Write the two CSV caches (long format; a header naming the regenerating command)."""
    p1, p2 = _data_path(RADIATION_FILE), _data_path(DIRECTIVITY_FILE)
    with p1.open("w", newline="", encoding="utf-8") as fh:
        fh.write(_HEADER.format(what="Radiation efficiencies (eq. RB1)"))
        fh.write(f"# elements={elements} solve_seconds={seconds:.1f}\n")
        w = csv.writer(fh)
        w.writerow(("key", "n", "family", "mode_frequency_hz", "frequency_hz", "sigma"))
        for j in range(rad.n.size):
            for i, fi in enumerate(rad.freq_hz):
                w.writerow((j, int(rad.n[j]), rad.family[j], f"{rad.mode_freq_hz[j]:.9g}",
                            f"{fi:.9g}", f"{rad.sigma[i, j]:.6e}"))
        for j, key in enumerate(RIGID_KEYS):
            for i, fi in enumerate(rad.freq_hz):
                w.writerow((key, 1 - j, key, "0", f"{fi:.9g}", f"{rad.sigma_rigid[i, j]:.6e}"))
    assert rad.theta_rad is not None
    with p2.open("w", newline="", encoding="utf-8") as fh:
        fh.write(_HEADER.format(what="Far-field directivity per family (int D dOmega = 4 pi)"))
        fh.write("# one row per (family, band); the columns after band_hz: D at the polar angle "
                 "theta [deg] from the axle axis (+z toward the field side) named in the header\n")
        w = csv.writer(fh)
        w.writerow(("family", "band_hz", *(f"{t:g}" for t in np.degrees(rad.theta_rad))))
        for fam, d in directivity.items():
            for b, row in zip(band_hz, d, strict=True):
                w.writerow((fam, f"{b:g}", *(f"{v:.5g}" for v in row)))
    return p1, p2


def main(argv: list[str] | None = None) -> int:
    """Regenerate the caches (``python -m railbeam.noise.wheel_radiation_bem``)."""
    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--subdivide", type=int, default=1)
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    bm = bem_wheel_modes(subdivide=args.subdivide)
    t1 = time.perf_counter()
    f = default_freq_grid_hz()
    th = default_theta_rad()
    rad = solve_radiation(bm, f, th)
    t2 = time.perf_counter()
    band = np.asarray(third_octave_bands(100.0, 6300.0).nominal_hz, dtype=float)
    d = family_directivity(rad, bm.modes, band)
    paths = write_caches(rad, d, band, len(bm.elements), t2 - t1)
    print(f"{bm.n.size} modes, {len(bm.elements)} elements: FE re-solve {t1 - t0:.1f} s, BEM "
          f"{f.size} frequencies {t2 - t1:.1f} s -> {paths[0]}, {paths[1]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
