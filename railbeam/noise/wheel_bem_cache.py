"""The FE wheel's BEM radiation caches and their use in the chain (no solver here).

The efficiencies (eq. RB1) and the families' directivities of
:mod:`railbeam.noise.wheel_radiation_bem` (which solves them and writes
``data/wheel_fe_920_radiation.csv`` and ``data/wheel_fe_920_directivity.csv``;
``python -m railbeam.noise.wheel_radiation_bem`` regenerates both) are read here and put into
eq. (R1) of :mod:`railbeam.noise.wheel_radiation`: :func:`wheel_sound_power_bem` (the FE wheel's
default radiation, :meth:`railbeam.noise.wheel_fe_modes.FEWheel.radiated_power`),
:func:`matched_efficiency` for another wheel, :func:`wheel_directivity_table` for the pass-by.
This module imports neither the FE wheel nor the solver, so that the FE wheel can radiate by it.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from railbeam._data import data_file
from railbeam.noise.wheel_modes import WheelModes
from railbeam.noise.wheel_radiation import WheelPower, WheelRadiator, wheel_sound_power

__all__ = ["DIRECTIVITY_FILE", "RADIATION_FILE", "RIGID_KEYS", "WheelBEMRadiation",
           "bem_efficiency", "load_directivity", "load_radiation", "matched_efficiency",
           "rigid_efficiencies", "wheel_directivity_table", "wheel_sound_power_bem"]

RADIATION_FILE = "wheel_fe_920_radiation.csv"
DIRECTIVITY_FILE = "wheel_fe_920_directivity.csv"
#: the rigid-body motions: the vertical translation (n = 1) and the lateral one (n = 0)
RIGID_KEYS = ("rigid-vertical", "rigid-lateral")


@dataclass(frozen=True)
class WheelBEMRadiation:
    """Efficiencies on a frequency grid: modes (nf, nm) and rigid bodies (nf, 2); patterns.

    Attributes:
        freq_hz: the grid (nf,); n, family, mode_freq_hz: per mode (nm,).
        sigma: eq. (RB1) (nf, nm); sigma_rigid: (nf, 2) in the order of ``RIGID_KEYS``.
        theta_rad: far-field angles (nt,); pattern: per unit rms modal velocity, |p|^2 R^2
            (rms) averaged over phi (nf, nm, nt) [Pa^2 m^2 kg]; pattern_rigid (nf, 2, nt).
        power, power_rigid: the surface power Re int p v* dS per unit rms velocity (nf, nm),
            (nf, 2) [W kg] (unresolved values kept), so that int pattern dOmega = rho c power.
    """

    freq_hz: np.ndarray
    n: np.ndarray
    family: tuple[str, ...]
    mode_freq_hz: np.ndarray
    sigma: np.ndarray
    sigma_rigid: np.ndarray
    theta_rad: np.ndarray | None = None
    pattern: np.ndarray | None = None
    pattern_rigid: np.ndarray | None = None
    power: np.ndarray | None = None
    power_rigid: np.ndarray | None = None


def _data_path(name: str) -> Path:
    return data_file("wheel_fe_920_modes.csv").parent / name


def load_radiation(path: str | Path | None = None) -> WheelBEMRadiation:
    """Read ``data/wheel_fe_920_radiation.csv`` (efficiencies only; the default read once)."""
    return _default_radiation() if path is None else _read_radiation(Path(path))


@lru_cache(maxsize=1)
def _default_radiation() -> WheelBEMRadiation:
    return _read_radiation(_data_path(RADIATION_FILE))


def _read_radiation(p: Path) -> WheelBEMRadiation:
    rows = list(csv.DictReader(ln for ln in p.read_text(encoding="utf-8").splitlines()
                               if not ln.startswith("#")))
    f = np.unique([float(r["frequency_hz"]) for r in rows])
    modes = [r for r in rows if r["key"] not in RIGID_KEYS]
    keys = list(dict.fromkeys(int(r["key"]) for r in modes))
    sig = np.array([float(r["sigma"]) for r in modes]).reshape(len(keys), f.size).T
    first = modes[::f.size]
    rig = np.array([[float(r["sigma"]) for r in rows if r["key"] == key] for key in RIGID_KEYS]).T
    return WheelBEMRadiation(f, np.array([int(r["n"]) for r in first]),
                             tuple(r["family"] for r in first),
                             np.array([float(r["mode_frequency_hz"]) for r in first]), sig, rig)


def load_directivity(path: str | Path | None = None
                     ) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Read the directivity cache: {family: (theta_rad (nt,), band_hz (nb,), D (nb, nt))}."""
    p = Path(path) if path is not None else _data_path(DIRECTIVITY_FILE)
    rows = list(csv.DictReader(ln for ln in p.read_text(encoding="utf-8").splitlines()
                               if not ln.startswith("#")))
    out = {}
    th = np.radians(np.array([float(c) for c in list(rows[0])[2:]]))
    for fam in dict.fromkeys(r["family"] for r in rows):
        sel = [r for r in rows if r["family"] == fam]
        band = np.array([float(r["band_hz"]) for r in sel])
        d = np.array([[float(v) for v in list(r.values())[2:]] for r in sel])
        out[fam] = (th, band, d)
    return out


def wheel_directivity_table(power_by_family: dict[str, np.ndarray], band_hz: np.ndarray,
                            tables: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
                            | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The whole wheel's pattern per band: the families' BEM patterns weighted by their power.

    D(band, theta) = sum_fam W_fam(band) D_fam(band, theta) / sum_fam W_fam(band), the families'
    patterns (each normalised to 4 pi) from the cache (:func:`load_directivity`), their powers
    e.g. the chain's ``TrackNoiseResponse.wheel_power_by_family`` (the rigid-body motions as
    "rigid-vertical" and "rigid-lateral"; the merged "rigid" is skipped). The families' fields
    are summed in energy (modes of different n are orthogonal over the circumference; within a
    family the cache's own weighting holds).

    Args:
        power_by_family: {family: power (nb,)} at ``band_hz``.
        band_hz: the bands' nominal centres [Hz]; each must be a band of the cache.
        tables: the family patterns (default :func:`load_directivity`).

    Returns:
        (theta_rad (nt,), band_hz (nb,), D (nb, nt)) for
        :func:`railbeam.noise.passby_directivity.tabulated_axisymmetric_directivity`.

    Raises:
        ValueError: a band or a family the cache does not have, or no power in a band.
    """
    tab = load_directivity() if tables is None else tables
    b = np.asarray(band_hz, dtype=float)
    fams = [k for k in power_by_family if k != "rigid"]
    missing = [k for k in fams if k not in tab]
    if missing:
        raise ValueError(f"no directivity for {missing} (have {sorted(tab)})")
    theta = tab[fams[0]][0]
    num = np.zeros((b.size, theta.size))
    den = np.zeros(b.size)
    for k in fams:
        th, bands, d = tab[k]
        idx = np.array([int(np.argmin(np.abs(np.log(bands / x)))) for x in b])
        if np.any(np.abs(np.log(bands[idx] / b)) > 0.05):
            raise ValueError(f"band_hz {b.tolist()} are not all bands of the directivity cache "
                             f"({bands.tolist()})")
        w = np.asarray(power_by_family[k], dtype=float)
        num += w[:, None] * d[idx]
        den += w
    if np.any(~(den > 0)):
        raise ValueError("power_by_family has no power in some band")
    return theta, b, num / den[:, None]


def _loglog(f_new: np.ndarray, f: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Interpolate log y in log f per column over its resolved (finite) values.

    Below a column's first resolved frequency the power law of its first two resolved values
    (the low-frequency multipole law), above its last one the last value; a column with fewer
    than two resolved values gives 0.
    """
    lf, x = np.log(f), np.log(f_new)
    out = np.zeros((x.size, y.shape[1]))
    for j in range(y.shape[1]):
        ok = np.isfinite(y[:, j]) & (y[:, j] > 0)
        if ok.sum() < 2:
            continue
        lx, ly = lf[ok], np.log(y[ok, j])
        col = np.interp(x, lx, ly)
        low = x < lx[0]
        col[low] = ly[0] + (ly[1] - ly[0]) / (lx[1] - lx[0]) * (x[low] - lx[0])
        out[:, j] = np.exp(col)
    return out


def bem_efficiency(freq_hz: np.ndarray, modes: WheelModes | None = None,
                   radiation: WheelBEMRadiation | None = None) -> np.ndarray:
    """The BEM sigma (nf, n_modes) for ``wheel_sound_power(..., efficiency=)`` (log-f interpolated).

    Args:
        freq_hz: frequencies [Hz], 1-D, > 0.
        modes: the wheel's modes; they must be the cached ones (same n, family and frequency,
            in order). Default: the cache's own modes, those of
            ``FEWheel().wheel_modes()`` (a test of :mod:`railbeam.noise.wheel_radiation_bem`
            keeps them equal).
        radiation: the efficiencies (default :func:`load_radiation`).

    Raises:
        ValueError: if ``modes`` are not the modes of ``radiation``.

    Example:
        >>> bem_efficiency(np.array([500.0, 1000.0])).shape  # the cached 920 mm wheel's modes
        (2, 39)
    """
    f = np.asarray(freq_hz, dtype=float)
    if f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ValueError("freq_hz must be a 1-D array of finite frequencies > 0")
    rad = load_radiation() if radiation is None else radiation
    if modes is None:
        return _loglog(f, rad.freq_hz, rad.sigma)
    wm = modes
    if (wm.size != rad.n.size or np.any(np.asarray(wm.n) != rad.n)
            or tuple(wm.family) != rad.family
            or np.any(np.abs(np.asarray(wm.freq_hz) / rad.mode_freq_hz - 1) > 1e-6)):
        raise ValueError("modes are not the modes of the BEM radiation cache (n, family, "
                         "frequency); regenerate: python -m railbeam.noise.wheel_radiation_bem")
    return _loglog(f, rad.freq_hz, rad.sigma)


def rigid_efficiencies(freq_hz: np.ndarray, radiation: WheelBEMRadiation | None = None
                       ) -> tuple[np.ndarray, np.ndarray]:
    """(vertical, lateral) rigid-body sigma (nf,) each, normalised as in the module docstring."""
    rad = load_radiation() if radiation is None else radiation
    s = _loglog(np.asarray(freq_hz, dtype=float), rad.freq_hz, rad.sigma_rigid)
    return s[:, 0], s[:, 1]


def wheel_sound_power_bem(modes: WheelModes, freq_hz: np.ndarray, force_on_wheel: np.ndarray,
                          radiator: WheelRadiator | None = None,
                          radiation: WheelBEMRadiation | None = None) -> WheelPower:
    """Eq. (R1) with the BEM efficiencies for the modes and the rigid-body motions.

    Args:
        modes: the wheel's modes (those of the cache, see :func:`bem_efficiency`).
        freq_hz: frequencies [Hz], 1-D, > 0.
        force_on_wheel: (radial, axial) rms force on the wheel [N], (nf, 2).
        radiator: the areas of eq. (R1) (default :class:`WheelRadiator`).
        radiation: the efficiencies (default :func:`load_radiation`).

    Returns:
        :class:`railbeam.noise.wheel_radiation.WheelPower` (by_family["rigid"]: the BEM's).
    """
    f = np.asarray(freq_hz, dtype=float)
    r = load_radiation() if radiation is None else radiation
    return wheel_sound_power(modes, f, force_on_wheel, radiator, matched_efficiency(f, modes, r),
                             rigid_efficiencies(f, r))


def matched_efficiency(freq_hz: np.ndarray, modes: WheelModes,
                       radiation: WheelBEMRadiation | None = None) -> np.ndarray:
    """The BEM sigma for ``modes``: the cache's own, or, for another wheel, its nearest mode's.

    The cached modes' efficiencies exactly (:func:`bem_efficiency`) when ``modes`` are the
    cache's. For another wheel (another web, another damping: e.g. chapter 13's explorer) each
    mode takes sigma(f) of the cached mode of the same order n and family nearest in frequency
    (an APPROXIMATION: a mode's efficiency is set mostly by its order, family and frequency), and
    the multipole model of :class:`WheelRadiator` where the cache has no such mode.

    Args:
        freq_hz: frequencies [Hz], 1-D, > 0.
        modes: the wheel's modes.
        radiation: the efficiencies (default :func:`load_radiation`).

    Returns:
        sigma (nf, n_modes).
    """
    f = np.asarray(freq_hz, dtype=float)
    r = load_radiation() if radiation is None else radiation
    try:
        return bem_efficiency(f, modes, r)
    except ValueError:
        pass
    cached = _loglog(f, r.freq_hz, r.sigma)
    fam_c = np.array(r.family)
    out = np.empty((f.size, modes.size))
    rad = WheelRadiator()
    for m, (n, fam, fm) in enumerate(zip(modes.n, modes.family, modes.freq_hz, strict=True)):
        same = np.flatnonzero((r.n == n) & (fam_c == fam))
        if same.size == 0:
            out[:, m] = rad.efficiency(fam, int(n), f)
            continue
        out[:, m] = cached[:, same[np.argmin(np.abs(np.log(r.mode_freq_hz[same] / fm)))]]
    return out
