"""Tabulated directivities of the pass-by model: the rail's from its BEM, the wheel's per family.

Both return a :data:`railbeam.noise.passby.Directivity` (unit directions n (..., 3), wavenumbers
k (nb,)) -> D (nb, ...), normalised so that int D dOmega = 4 pi over the sphere; coordinates x
along the track, y towards the microphone, z up.

**The rail** (:func:`rail_bem_directivity`). Each element of the pass-by's incoherent rail line
radiates with the 2D pattern of the rail's cross-section, D3(n) = c D2(phi(n)), phi(n) =
atan2(n_y, n_z) the direction's projection angle in the y-z plane (from the vertical), D2 the
band pattern of :mod:`railbeam.noise.rail_directivity` (mean 1 over the radiating angles Phi).
Normalisation: with the polar axis along x, n = (cos t, sin t sin phi, sin t cos phi) and
dOmega = sin t dt dphi, so phi(n) is the azimuth and

    int D3 dOmega = int_0^pi sin t dt  int_Phi c D2(phi) dphi = 2 c Phi,

which is 4 pi for c = 2 pi / Phi: c = 1 in free field (Phi = 2 pi), c = 2 above the plane
(Phi = pi, D3 = 0 below it) -- a line of such elements radiates in its cross-section exactly the
2D pattern (every element of an infinite line is seen from a receiver at the same phi). The
pattern is that of a rail vibrating in phase along its length (the 2D problem), the same for
every polar angle t from the track: an ASSUMPTION (the rail's structural waves are not
resolved). The table is interpolated linearly in phi (periodic, 5 deg) and in log f between its
bands (held beyond 100 Hz and 5 kHz); each row is rescaled so that its piecewise-linear
interpolant has mean exactly 1 over Phi (the trapezoidal rule is exact for it; the correction is
the 72-angle sampling's, < 1e-6 for the 60E1 cache). The cache is 60E1's: another rail needs its
own table (:func:`railbeam.noise.rail_directivity.write_cache`, ``table=``).

Ground: the table's "reflecting" patterns come from the BEM with the rigid plane at the rail
foot (the sleeper top), so they already contain the coherent image of the rail in that plane
(the interference lobes and the line monopole of a vertically moving rail pressing air against
it); :func:`railbeam.noise.passby.default_sources` gives the rail sources that pattern as
``reflecting_directivity``, which the pass-by uses over a reflecting ballast *instead of* adding
its own (incoherent) image source -- the ballast's reflection is the BEM's plane, counted once.
Over an absorbing ballast the rail radiates its free-field BEM pattern, no image. (The BEM's
plane is at the foot, 0.172 m below the head of 60E1; the pass-by's ballast surface of the trial
0.18 m: the rail pad's 8 mm are neglected in the rail's pattern.)

**The wheel** (:func:`tabulated_axisymmetric_directivity`, :func:`wheel_directivity_tables`). A
pattern axisymmetric about the axle (default y), D(theta) tabulated against the polar angle
from the axle, per band; int D dOmega = 2 pi int_0^pi D sin theta dtheta. The tables per mode
family come from the multipole model of :mod:`railbeam.noise.wheel_radiation` (a mode of n
nodal diameters radiating as the spherical harmonic Y_l^n, l = n + 1 for the axial families and
l = n for the radial and circumferential ones; its far field is exactly |P_l^n(cos theta)|^2
about the axle once the two degenerate orientations cos, sin(n psi) are summed in power), each
band's pattern the modes' patterns weighted by their band power.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import lru_cache

import numpy as np
import numpy.typing as npt
from scipy.special import gammaln, lpmv

from railbeam.noise.radiation import C_AIR
from railbeam.noise.rail_directivity import DirectivityTable, load_table
from railbeam.noise.wheel_modes import WheelModes
from railbeam.noise.wheel_radiation import WheelPower

#: a directivity: (unit directions n (..., 3), wavenumbers k (nb,)) -> D, shape (nb, ...) or
#: broadcastable to it; normalised so that its integral over the sphere is 4 pi (re-exported by
#: :mod:`railbeam.noise.passby`)
Directivity = Callable[[np.ndarray, np.ndarray], np.ndarray]
_GRAZING = 1e-12


@lru_cache(maxsize=1)
def _default_table() -> DirectivityTable:
    return load_table()


def _log_interp_weights(f: np.ndarray, bands: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                                   np.ndarray]:
    """Rows i0, i1 and weight w of a linear interpolation in log f, held beyond the ends."""
    lf = np.log(np.clip(f, bands[0], bands[-1]))
    lb = np.log(bands)
    i1 = np.clip(np.searchsorted(lb, lf), 1, max(bands.size - 1, 1))
    i0 = i1 - 1
    if bands.size == 1:
        return np.zeros_like(i0), np.zeros_like(i0), np.zeros(f.shape)
    w = (lf - lb[i0]) / (lb[i1] - lb[i0])
    return i0, i1, w


def rail_bem_directivity(motion: str, ground: str = "reflecting",
                         table: DirectivityTable | None = None) -> Directivity:
    """The 3D directivity of a rail line element from the BEM's band patterns (see above).

    Args:
        motion: "vertical" or "lateral".
        ground: "none" (free-field pattern) or "reflecting" (the plane at the foot, its image
            included; 0 below the plane).
        table: default the 60E1 cache :func:`railbeam.noise.rail_directivity.load_table`.

    Example:
        >>> d = rail_bem_directivity("vertical")
        >>> float(d(np.array([[0.0, 0.0, -1.0]]), np.array([10.0]))[0, 0])  # below the plane
        0.0
    """
    if motion not in ("vertical", "lateral"):
        raise ValueError(f"motion must be 'vertical' or 'lateral', got {motion!r}")
    if ground not in ("none", "reflecting"):
        raise ValueError(f"ground must be 'none' or 'reflecting', got {ground!r}")
    t = table if table is not None else _default_table()
    if (ground, motion) not in t.d:
        raise ValueError(f"the table has no pattern for ground {ground!r}, motion {motion!r}")
    rows = np.asarray(t.d[(ground, motion)], dtype=float)
    nphi = rows.shape[1]
    h = 2 * np.pi / nphi
    if not np.allclose(t.phi_rad, np.arange(nphi) * h) or nphi % 4:
        raise ValueError("the table's angles must be 2 pi j / n_phi, n_phi a multiple of 4")
    if ground == "reflecting":
        keep = np.cos(t.phi_rad) >= -_GRAZING
        wts = np.where(keep, 1.0, 0.0)
        wts[np.isclose(np.abs(np.cos(t.phi_rad)), 0.0, atol=1e-9)] = 0.5  # trapezoid ends
        span, c = np.pi, 2.0
    else:
        wts, span, c = np.ones(nphi), 2 * np.pi, 1.0
    norm = (rows * wts).sum(axis=1, keepdims=True) * h / span
    if np.any(~np.isfinite(rows)) or np.any(rows < 0) or np.any(norm <= 0):
        raise ValueError("the table's patterns must be finite, >= 0 and not all zero")
    rows = c * rows / norm
    bands = np.asarray(t.band_hz, dtype=float)
    below = ground == "reflecting"

    def d(n: np.ndarray, k: np.ndarray) -> np.ndarray:
        f = np.atleast_1d(np.asarray(k, dtype=float)) * C_AIR / (2 * np.pi)
        i0, i1, w = _log_interp_weights(f, bands)
        rf = rows[i0] * (1 - w)[:, None] + rows[i1] * w[:, None]       # (nb, nphi)
        phi = np.mod(np.arctan2(n[..., 1], n[..., 2]), 2 * np.pi) / h
        j0 = np.floor(phi).astype(int) % nphi
        a = phi - np.floor(phi)
        out = rf[:, j0] * (1 - a) + rf[:, (j0 + 1) % nphi] * a       # (nb, ...)
        if below:
            out = np.where(n[..., 2] < -_GRAZING, 0.0, out)
        return np.asarray(out)
    return d


def tabulated_axisymmetric_directivity(theta_rad: npt.ArrayLike, band_hz: npt.ArrayLike,
                                       d_table: npt.ArrayLike,
                                       axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
                                       ) -> Directivity:
    """A directivity axisymmetric about ``axis``, tabulated per band against the polar angle.

    Args:
        theta_rad: (nt,) polar angles from the axis [rad], increasing from 0 to pi.
        band_hz: (nb,) band centres [Hz], increasing.
        d_table: (nb, nt) the pattern per band (>= 0); each row is rescaled so that its
            linear interpolant in theta integrates to 4 pi over the sphere (int of D sin theta
            by exact integration of the piecewise-linear D times sin theta).
        axis: the symmetry axis (default the axle, y).

    Returns:
        D(n, k): interpolated linearly in theta, held per band (a wavenumber takes the row of
        the band nearest in log f).

    Example:
        >>> th = np.linspace(0, np.pi, 181)
        >>> d = tabulated_axisymmetric_directivity(th, [1000.0], 3 * np.cos(th)[None] ** 2)
        >>> round(float(d(np.array([[0.0, 1.0, 0.0]]), np.array([18.3]))[0, 0]), 3)
        3.0
    """
    th = np.asarray(theta_rad, dtype=float)
    fb = np.atleast_1d(np.asarray(band_hz, dtype=float))
    tab = np.asarray(d_table, dtype=float)
    if th.ndim != 1 or th.size < 2 or np.any(np.diff(th) <= 0) or abs(th[0]) > 1e-9 \
            or abs(th[-1] - np.pi) > 1e-9:
        raise ValueError("theta_rad must increase strictly from 0 to pi")
    if fb.ndim != 1 or np.any(~np.isfinite(fb)) or np.any(fb <= 0) or np.any(np.diff(fb) <= 0):
        raise ValueError("band_hz must be 1-D, finite, > 0 and increasing")
    if tab.shape != (fb.size, th.size):
        raise ValueError(f"d_table must have shape (n_bands, n_theta) = ({fb.size}, "
                         f"{th.size}), got {tab.shape}")
    if np.any(~np.isfinite(tab)) or np.any(tab < 0):
        raise ValueError("d_table must be finite and >= 0")
    a = np.asarray(axis, dtype=float)
    if a.shape != (3,) or not np.linalg.norm(a) > 0:
        raise ValueError(f"axis must be a non-zero 3-vector, got {axis!r}")
    a = a / np.linalg.norm(a)
    # exact int over [t0, t1] of the linear D(t) sin t: weights of D(t0) and D(t1)
    t0, t1 = th[:-1], th[1:]
    dt = t1 - t0
    i_sin = np.cos(t0) - np.cos(t1)                                  # int sin t dt
    i_tsin = (np.sin(t1) - t1 * np.cos(t1)) - (np.sin(t0) - t0 * np.cos(t0))  # int t sin t
    w1 = (i_tsin - t0 * i_sin) / dt
    w0 = i_sin - w1
    integral = 2 * np.pi * (tab[:, :-1] @ w0 + tab[:, 1:] @ w1)      # int D dOmega per band
    if np.any(integral <= 0):
        raise ValueError("every band of d_table must have a positive pattern somewhere")
    rows = tab * (4 * np.pi / integral)[:, None]
    lb = np.log(fb)

    def d(n: np.ndarray, k: np.ndarray) -> np.ndarray:
        f = np.atleast_1d(np.asarray(k, dtype=float)) * C_AIR / (2 * np.pi)
        edges = 0.5 * (lb[1:] + lb[:-1])
        ib = np.searchsorted(edges, np.log(f))
        t = np.arccos(np.clip(n @ a, -1.0, 1.0))
        return np.asarray(np.stack([np.interp(t, th, rows[i]) for i in ib]))
    return d


def _family_group(family: str) -> str:
    return "wheel_axial" if family.startswith("axial") else "wheel_radial"


def mode_pattern(family: str, n: int, theta_rad: npt.ArrayLike) -> np.ndarray:
    """The far-field pattern of one mode, (2l+1) (l-n)!/(l+n)! |P_l^n(cos theta)|^2.

    l = n + 1 for the axial families, l = n for the radial and circumferential ones; the
    factor (int_{-1}^{1} (P_l^m)^2 dx = 2 (l+m)! / ((2l+1) (l-m)!)) makes int D dOmega = 4 pi.
    """
    n = int(n)
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    order = n + 1 if family.startswith("axial") else n
    scale = (2 * order + 1) * np.exp(gammaln(order - n + 1) - gammaln(order + n + 1))
    return np.asarray(scale * lpmv(n, order, np.cos(np.asarray(theta_rad, dtype=float))) ** 2)


def wheel_directivity_tables(modes: WheelModes, power: WheelPower, band_hz: npt.ArrayLike,
                             n_theta: int = 91
                             ) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per mode family, the wheel's band patterns for :func:`tabulated_axisymmetric_directivity`.

    Each mode's pattern :func:`mode_pattern`, weighted by its power in the band (the rows of
    ``power.per_mode`` whose frequencies lie in the one-third octave band f_c 10^(+-1/20));
    a band without power in the family takes the modes' mean pattern. The rigid-body motions
    (``power.by_family["rigid"]``) are left out (:class:`WheelPower` does not keep their split
    into vertical and lateral translation).

    Returns:
        {"wheel_radial": ..., "wheel_axial": ..., "wheel": ...} (families present only), each
        (theta_rad (nt,), band_hz (nb,), D (nb, nt)); "wheel" all families together.
    """
    fb = np.atleast_1d(np.asarray(band_hz, dtype=float))
    if n_theta < 3:
        raise ValueError(f"n_theta must be >= 3, got {n_theta}")
    th = np.linspace(0.0, np.pi, n_theta)
    f = np.asarray(power.freq_hz, dtype=float)
    inband = (f[None, :] >= fb[:, None] * 10 ** -0.05) & (f[None, :] < fb[:, None] * 10 ** 0.05)
    wb = inband.astype(float) @ np.asarray(power.per_mode, dtype=float)     # (nb, nm)
    pats = np.stack([mode_pattern(fam, int(n), th) for fam, n in
                     zip(modes.family, modes.n, strict=True)])              # (nm, nt)
    groups: Mapping[str, np.ndarray] = {
        g: np.array([_family_group(fam) == g or g == "wheel" for fam in modes.family])
        for g in ("wheel_radial", "wheel_axial", "wheel")}
    out = {}
    for g, sel in groups.items():
        if not np.any(sel):
            continue
        w = wb[:, sel]
        tot = w.sum(axis=1, keepdims=True)
        mean = pats[sel].mean(axis=0)
        d = np.where(tot > 0, (w @ pats[sel]) / np.where(tot > 0, tot, 1.0), mean[None, :])
        out[g] = (th, fb, np.asarray(d))
    return out
