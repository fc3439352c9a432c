"""The pass-by model: the pressure at a microphone beside the track, integrated over a pass-by.

Sources where they are (coordinates: x along the track, y horizontal towards the microphone
with the near rail at y = 0 and the far rail at y = -s, z up with the rail head at z = 0):

* every wheel-rail contact of the train, one per wheel, moving at its axle's speed;
* per contact and rail source type (``line`` sources: rail vertical, rail lateral, sleepers) a
  line along that contact's rail whose power per metre follows the modelled decay on both sides
  of the wheel, W'(x) = W (beta / 2) exp(-beta |x - x_w|), beta = Delta / (10 lg e) for a decay
  rate Delta [dB/m] (the chain's eq. N7 read as a distribution along the rail): an incoherent
  line of elements, each radiating as a point source with the source type's directivity;
* per contact and ``point`` source type (the wheel, per mode family) a point at the wheel centre.

Each element of power dW radiates p^2 = rho c dW D(n) / (4 pi r^2) in the unit direction n
to the microphone, with the directivity D (a :data:`Directivity`, defined in
:mod:`railbeam.noise.passby_directivity`) normalised over the whole sphere, int D dOmega = 4 pi
(a baffled source has D = 0 below its baffle). The defaults (:func:`default_sources`; every one an
ASSUMPTION, stated in its function):

* rail vertical and lateral: the 2D far-field pattern of the rail's cross-section from its
  BEM solution (60E1; :func:`railbeam.noise.passby_directivity.rail_bem_directivity`, the
  cache ``data/rail_directivity_60e1.csv``), D(n) = c D2(phi(n)) with phi the direction's
  angle from the vertical in the y-z plane; over a reflecting ballast the BEM's pattern above
  the rigid plane at the rail foot, which holds the rail's coherent image, so no image source
  is added for it (``SourceType.reflecting_directivity``); ``rail_directivity="cylinder"``
  keeps the transversely oscillating cylinder's D = 2 cos^2 phi (vertical), 2 sin^2 phi
  (lateral) (:func:`rail_vertical_directivity`, :func:`rail_lateral_directivity`) with the
  ballast's image in energy;
* sleepers: the baffled circular piston of the chain's eq. N10 (same radius), normalised per
  band (:func:`baffled_piston_directivity`), on the ballast, no image;
* wheel: monopole for the radial mode family (the chain's modal wheel has only radial modes),
  a dipole along the axle for the axial family (TWINS' approximation: monopole for radial,
  dipole for axial motion; Thompson & Jones 2000, as cited by Cheng et al. 2025,
  doi:10.1177/09544097251343733) -- or, given tables per family, a tabulated
  axisymmetric pattern about the axle
  (:func:`railbeam.noise.passby_directivity.tabulated_axisymmetric_directivity`).

Ground: the ballast surface at z = -``depth_m``, either ``"reflecting"`` (an image source for every
source above it, added in energy: one-third octave bands average the interference; the image
radiates the mirror image of the source's pattern; a source with a ``reflecting_directivity``
radiates that instead and gets no image) or ``"absorbing"`` (no image). The microphone
adds ``boundary_gain_db`` (+6 dB for the trial's boundary microphone on its board).

The exposure of a source of power W moving at speed v over the interval [t0, t1] is exact in
closed form once the line integral C(u) = int K(x) w(x - u) dx (K the transfer of a unit-power
element at x, w the normalised decay profile) is tabulated on a grid u: with x_w(t) = v (t - t_a),

    int_{t0}^{t1} p^2 dt = (W / v) int_{u0}^{u1} C(u) du,   u0,1 = x_w(t0,1)               (P1)

so the time integral needs no time steps: C is one FFT convolution per band and source type on a
uniform grid (tails beyond it ~ 1/u^2, added analytically), its running integral is interpolated
at every wheel's start and end positions. :meth:`PassbyModel.pressure_history` gives p^2(t) on
any time grid (the same C, interpolated; a test checks P1 against its trapezoidal integral).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy.signal import fftconvolve
from scipy.special import j1

from railbeam._units import DB_PER_NEPER
from railbeam._validate import positive
from railbeam.noise.passby_directivity import (
    Directivity,
    rail_bem_directivity,
    tabulated_axisymmetric_directivity,
)
from railbeam.noise.radiation import C_AIR, RHO_AIR, piston_efficiency

P_REF = 2e-5  #: reference pressure [Pa]
_EPS = 1e-30


def monopole_directivity(n: np.ndarray, k: np.ndarray) -> np.ndarray:
    """D = 1 in every direction."""
    return np.ones((1,) + np.shape(n)[:-1])


def rail_vertical_directivity(n: np.ndarray, k: np.ndarray) -> np.ndarray:
    """D = 2 cos^2 phi, phi the angle from the vertical in the rail's cross-section (y-z)."""
    ny, nz = n[..., 1], n[..., 2]
    return np.asarray(2.0 * nz**2 / (ny**2 + nz**2 + _EPS))[None]


def rail_lateral_directivity(n: np.ndarray, k: np.ndarray) -> np.ndarray:
    """D = 2 sin^2 phi, phi the angle from the vertical in the rail's cross-section (y-z)."""
    ny, nz = n[..., 1], n[..., 2]
    return np.asarray(2.0 * ny**2 / (ny**2 + nz**2 + _EPS))[None]


def dipole_directivity(axis: tuple[float, float, float]) -> Directivity:
    """A point dipole along ``axis``: D = 3 (n . a)^2 (a the unit axis)."""
    a = np.asarray(axis, dtype=float)
    if a.shape != (3,) or not np.linalg.norm(a) > 0:
        raise ValueError(f"axis must be a non-zero 3-vector, got {axis!r}")
    a = a / np.linalg.norm(a)

    def d(n: np.ndarray, k: np.ndarray) -> np.ndarray:
        return np.asarray(3.0 * (n @ a) ** 2)[None]
    return d


def baffled_piston_directivity(radius_m: float) -> Directivity:
    """A baffled circular piston facing up (+z), normalised per band.

    D = [2 J1(ka sin theta) / (ka sin theta)]^2 (ka)^2 / sigma(ka) for n_z > 0, else 0, with
    sigma(ka) = 1 - J1(2ka)/(ka) its radiation efficiency (eq. N10), which is (ka)^2/2 times the
    integral of the pattern over the half-space (Kinsler et al. 2000, sec. 7.4-7.5); D -> 2 as
    ka -> 0 (a monopole radiating into the upper half-space).
    """
    a = positive("radius_m", radius_m, bounds=(0.01, 2.0), unit="m")

    def d(n: np.ndarray, k: np.ndarray) -> np.ndarray:
        ka = (np.asarray(k, float) * a).reshape((-1,) + (1,) * (np.ndim(n) - 1))
        nz = n[..., 2]
        x = ka * np.sqrt(np.clip(1.0 - nz**2, 0.0, 1.0))
        xs = np.where(x < 1e-6, 1.0, x)
        pat = np.where(x < 1e-6, 1.0, (2.0 * j1(xs) / xs) ** 2)
        return np.asarray(np.where(nz > 0, pat * ka**2 / piston_efficiency(ka), 0.0))
    return d


@dataclass(frozen=True)
class SourceType:
    """How one source type of a contact sits and radiates.

    kind : "line" (along the contact's rail, decaying both sides of the wheel) or "point"
    height_m : above the rail head [m] (negative: below)
    decay : "vertical" or "lateral" (which decay rate spreads a line source), None for points
    directivity : :data:`Directivity` (in free field, or above an absorbing ground)
    baffled : on the ground plane (no image source)
    reflecting_directivity : the pattern over a reflecting ground when it already holds the
        ground's coherent image (the rail's BEM with its plane): used instead of
        ``directivity`` there, and no image source is added; None: ``directivity`` + image
    """

    kind: str
    height_m: float
    directivity: Directivity
    decay: str | None = None
    baffled: bool = False
    reflecting_directivity: Directivity | None = None

    def __post_init__(self) -> None:
        """Check the kind and the decay of a line source."""
        if self.kind not in ("line", "point"):
            raise ValueError(f"kind must be 'line' or 'point', got {self.kind!r}")
        if self.kind == "line" and self.decay not in ("vertical", "lateral"):
            raise ValueError(f"a line source needs decay 'vertical' or 'lateral', got "
                             f"{self.decay!r}")

    def radiation(self, reflecting: bool) -> tuple[Directivity, bool]:
        """(the directivity, whether an image source is added) over a reflecting ground or not."""
        if reflecting and self.reflecting_directivity is not None:
            return self.reflecting_directivity, False
        return self.directivity, reflecting and not self.baffled


RAIL_DIRECTIVITIES = ("bem", "bem_free", "cylinder")
WHEEL_SOURCES = ("wheel", "wheel_radial", "wheel_axial")


def default_sources(rail_depth_m: float = 0.086, sleeper_depth_m: float = 0.18,
                    wheel_radius_m: float = 0.46, sleeper_area_m2: float = 0.39,
                    rail_directivity: str = "bem",
                    wheel_tables: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
                    | None = None) -> dict[str, SourceType]:
    """The default source types, named as the chain's components (+ the wheel's mode families).

    Args:
        rail_depth_m: the rail's line below the rail head (default its mid-height, 60E1).
        sleeper_depth_m: the sleeper top / ballast surface below the rail head.
        wheel_radius_m: the wheel centre above the rail head.
        sleeper_area_m2: radiating area per rail seat (the chain's Radiators default), giving
            the piston radius sqrt(S / pi).
        rail_directivity: one of :data:`RAIL_DIRECTIVITIES`: "bem" (default; the 60E1 BEM
            pattern, free field over an absorbing ballast, the pattern above the rigid plane
            at the foot -- its image included, no image source added -- over a reflecting
            one), "bem_free" (the free-field BEM pattern, the ballast's image added in energy)
            or "cylinder" (2 cos^2 phi, 2 sin^2 phi, the ballast's image in energy).
        wheel_tables: optional {source type in :data:`WHEEL_SOURCES`: (theta_rad (nt,),
            band_hz (nb,), D (nb, nt))} patterns about the axle
            (:func:`~railbeam.noise.passby_directivity.wheel_directivity_tables`); the types
            not given keep the monopole (radial, all) and the axial dipole.
    """
    if rail_directivity not in RAIL_DIRECTIVITIES:
        raise ValueError(f"rail_directivity must be one of {RAIL_DIRECTIVITIES}, got "
                         f"{rail_directivity!r}")
    a_s = float(np.sqrt(sleeper_area_m2 / np.pi))
    rail = {}
    for m, old in (("vertical", rail_vertical_directivity),
                   ("lateral", rail_lateral_directivity)):
        if rail_directivity == "cylinder":
            rail[m] = SourceType("line", -rail_depth_m, old, m)
        else:
            refl = rail_bem_directivity(m, "reflecting") if rail_directivity == "bem" else None
            rail[m] = SourceType("line", -rail_depth_m, rail_bem_directivity(m, "none"), m,
                                 reflecting_directivity=refl)
    out = {"rail_vertical": rail["vertical"], "rail_lateral": rail["lateral"],
           "sleeper": SourceType("line", -sleeper_depth_m, baffled_piston_directivity(a_s),
                                 "vertical", baffled=True),
           "wheel": SourceType("point", wheel_radius_m, monopole_directivity),
           "wheel_radial": SourceType("point", wheel_radius_m, monopole_directivity),
           "wheel_axial": SourceType("point", wheel_radius_m,
                                     dipole_directivity((0.0, 1.0, 0.0)))}
    for name, tab in (wheel_tables or {}).items():
        if name not in WHEEL_SOURCES:
            raise ValueError(f"wheel_tables: unknown source type {name!r} (have "
                             f"{list(WHEEL_SOURCES)})")
        out[name] = SourceType("point", wheel_radius_m,
                               tabulated_axisymmetric_directivity(*tab))
    return out


@dataclass(frozen=True)
class Microphone:
    """A receiver: horizontal distance from the near rail [m], height above the rail head [m].

    ``boundary_gain_db``: +6 for a boundary microphone on a hard board, 0 for a free-field one.
    """

    distance_m: float
    height_m: float
    boundary_gain_db: float = 0.0

    def __post_init__(self) -> None:
        """Check the position."""
        positive("distance_m", self.distance_m, bounds=(0.3, 500.0), unit="m")
        if not -1.0 < self.height_m < 50.0:
            raise ValueError(f"height_m must lie in (-1, 50) m, got {self.height_m}")

    @classmethod
    def from_track_centre(cls, distance_m: float = 7.5, height_m: float = 1.2,
                          rail_spacing_m: float = 1.507) -> Microphone:
        """A free-field microphone ``distance_m`` from the track centre.

        The default is the ISO 3095 position: 7.5 m from the track centre, 1.2 m above the
        rail head.
        """
        return cls(distance_m - rail_spacing_m / 2, height_m, 0.0)


@dataclass(frozen=True)
class Ground:
    """The ballast surface ``depth_m`` below the rail head: "reflecting" or "absorbing"."""

    kind: str = "reflecting"
    depth_m: float = 0.18

    def __post_init__(self) -> None:
        """Check the kind."""
        if self.kind not in ("reflecting", "absorbing"):
            raise ValueError(f"ground kind must be 'reflecting' or 'absorbing', got "
                             f"{self.kind!r}")

    @property
    def image_factor(self) -> float:
        """Energy fraction of the image source (1 reflecting, 0 absorbing)."""
        return 1.0 if self.kind == "reflecting" else 0.0


def point_transfer(src: np.ndarray, mic: np.ndarray, directivity: Directivity,
                   k: np.ndarray) -> np.ndarray:
    """p^2 / W [Pa^2 / W] of unit-power point sources at ``src`` (..., 3) at ``mic`` (3,).

    Free field: rho c D(n) / (4 pi r^2), shape (nb, ...).
    """
    d = np.asarray(mic, float) - np.asarray(src, float)
    r2 = np.sum(d**2, axis=-1)
    n = d / np.sqrt(r2)[..., None]
    return np.asarray(RHO_AIR * C_AIR * directivity(n, k) / (4 * np.pi * r2))


def decay_beta(decay_db_per_m: np.ndarray) -> np.ndarray:
    """The exponent beta [1/m] of W'(x) ~ exp(-beta |x|) for a level decay of Delta [dB/m] (> 0)."""
    d = np.asarray(decay_db_per_m, dtype=float)
    if np.any(~np.isfinite(d)) or np.any(d <= 0):
        raise ValueError("decay_db_per_m must be finite and > 0 dB/m")
    return np.asarray(2.0 * d / DB_PER_NEPER)  # 10 lg(W'/W'_0) = -Delta |x|


@dataclass(frozen=True)
class PassbyLevels:
    """Exposure of one pass-by at one microphone, per source type and band.

    band_hz : (nb,); exposure_pa2s : {source type: (nb,)} int p^2 dt over the interval [Pa^2 s]
    duration_s : the interval's length
    """

    band_hz: np.ndarray
    exposure_pa2s: dict[str, np.ndarray]
    duration_s: float

    def leq_db(self, source: str | None = None) -> np.ndarray:
        """Band Leq [dB re 20 uPa] of one source type (None: all), unweighted, (nb,)."""
        e = sum(self.exposure_pa2s.values()) if source is None else self.exposure_pa2s[source]
        return np.asarray(10 * np.log10(np.asarray(e) / self.duration_s / P_REF**2))


@dataclass
class PassbyModel:
    """The microphone model of one section: the tabulated C(u) of every source type and rail.

    Args:
        band_hz: (nb,) band centres [Hz] (the wavenumbers of band-dependent directivities).
        decay_db_per_m: {"vertical": (nb,), "lateral": (nb,)} for both rails, or
            {"near": {...}, "far": {...}} per rail [dB/m].
        microphone, ground: the receiver and the ballast.
        rail_spacing_m: near to far rail, centre to centre (default 1.435 m gauge + 72 mm).
        sources: {name: :class:`SourceType`} (default :func:`default_sources`).
        half_length_m: the grid spans x in [-L, L]; beyond it C is continued as
            C(+-L) L^2 / u^2 (200 m: within 0.005 dB of 1000 m for the trial, tested).
        step_m: grid step [m].
    """

    band_hz: np.ndarray
    decay_db_per_m: Mapping[str, object]
    microphone: Microphone
    ground: Ground = field(default_factory=Ground)
    rail_spacing_m: float = 1.507
    sources: Mapping[str, SourceType] = field(default_factory=default_sources)
    half_length_m: float = 200.0
    step_m: float = 0.05

    def __post_init__(self) -> None:
        """Check the inputs and set up the grid (the tables are built on first use)."""
        self.band_hz = np.atleast_1d(np.asarray(self.band_hz, dtype=float))
        positive("rail_spacing_m", self.rail_spacing_m, bounds=(0.5, 3.0), unit="m")
        positive("half_length_m", self.half_length_m, bounds=(10.0, 1e5), unit="m")
        positive("step_m", self.step_m, bounds=(1e-3, 1.0), unit="m")
        d = self.decay_db_per_m
        per_rail = {r: d[r] for r in ("near", "far")} if "near" in d else {"near": d, "far": d}
        self._decay: dict[str, dict[str, np.ndarray]] = {}
        for r, v in per_rail.items():
            if not isinstance(v, Mapping) or any(k not in v for k in ("vertical", "lateral")):
                raise ValueError(f"decay_db_per_m[{r!r}] must map 'vertical' and 'lateral' to "
                                 f"decay rates per band [dB/m]")
            self._decay[r] = {k: decay_beta(np.broadcast_to(np.asarray(v[k], dtype=float),
                                                            self.band_hz.shape))
                              for k in ("vertical", "lateral")}
        m = int(np.ceil(self.half_length_m / self.step_m))
        self.x_m = np.arange(-m, m + 1) * self.step_m
        self._tables: dict[tuple[str, str], tuple[np.ndarray, ...]] = {}

    def table(self, name: str, rail: str) -> tuple[np.ndarray, ...]:
        """The tabulated line integral of one source type and rail, built on first use.

        Returns:
            (C (nb, nx) on :attr:`x_m`, its running integral from -inf (nb, nx), C's far-field
            values at -L and +L (nb, 1) for the 1/u^2 tails).
        """
        if name not in self.sources:
            raise ValueError(f"unknown source type {name!r} (have {sorted(self.sources)})")
        if rail not in ("near", "far"):
            raise ValueError(f"rail must be 'near' or 'far', got {rail!r}")
        if (name, rail) not in self._tables:
            self._tables[(name, rail)] = self._table(name, rail)
        return self._tables[(name, rail)]

    def _kernel(self, src: SourceType, rail: str) -> np.ndarray:
        """p^2 / W of a unit-power element at every x, image and board included, (nb, nx)."""
        k = 2 * np.pi * self.band_hz / C_AIR
        y = 0.0 if rail == "near" else -self.rail_spacing_m
        mic = np.array([0.0, self.microphone.distance_m, self.microphone.height_m])
        pts = np.stack([self.x_m, np.full_like(self.x_m, y),
                        np.full_like(self.x_m, src.height_m)], axis=-1)
        q = self.ground.image_factor
        direct, image = src.radiation(q > 0)
        kern = np.broadcast_to(point_transfer(pts, mic, direct, k),
                               (k.size, self.x_m.size)).copy()
        if image:
            img = pts.copy()
            img[:, 2] = -2 * self.ground.depth_m - src.height_m
            mirror = np.array([1.0, 1.0, -1.0])

            def d_img(n: np.ndarray, kk: np.ndarray) -> np.ndarray:
                return direct(n * mirror, kk)
            kern += q * point_transfer(img, mic, d_img, k)
        return np.asarray(kern * 10 ** (self.microphone.boundary_gain_db / 10))

    def _table(self, name: str, rail: str) -> tuple[np.ndarray, ...]:
        """Build :meth:`table`'s arrays.

        The tails use the kernel at +-L (the convolution, truncated at the grid's edge, would
        halve them there; the decay length is << L).
        """
        src = self.sources[name]
        kern = self._kernel(src, rail)
        if src.kind == "line":
            beta = self._decay[rail][str(src.decay)][:, None]
            w = np.exp(-beta * np.abs(self.x_m))
            w /= w.sum(axis=1, keepdims=True) * self.step_m  # unit integral on the grid
            c = fftconvolve(kern, w, mode="same", axes=1) * self.step_m
            c = np.maximum(c, 0.0)
        else:
            c = kern
        h = self.step_m
        f = np.concatenate([np.zeros((c.shape[0], 1)),
                            np.cumsum(0.5 * (c[:, 1:] + c[:, :-1]) * h, axis=1)], axis=1)
        lo, hi = kern[:, :1], kern[:, -1:]
        f += lo * self.half_length_m  # int_{-inf}^{-L} C ~ C(-L) L  (C ~ 1/u^2)
        return c, f, lo, hi

    def _running(self, name: str, rail: str, u: np.ndarray) -> np.ndarray:
        """int_{-inf}^{u} C du for positions u (...), shape (nb, ...)."""
        _, f, c_lo, c_hi = self.table(name, rail)
        lim = self.half_length_m
        uc = np.clip(u, -lim, lim)
        out = np.stack([np.interp(uc, self.x_m, fb) for fb in f])
        # tails beyond the grid: C ~ C(+-L) L^2 / u^2
        lo, hi = u < -lim, u > lim
        if np.any(lo):
            out = np.where(lo, (c_lo * lim**2 / np.abs(np.where(lo, u, -lim)))
                           .reshape(out.shape), out)
        if np.any(hi):
            tail = c_hi * lim * (1 - lim / np.where(hi, u, lim))
            out = np.where(hi, out + tail.reshape(out.shape), out)
        return np.asarray(out)

    def exposure(self, powers_w: Mapping[str, np.ndarray], time_s: np.ndarray,
                 speed_m_s: np.ndarray, interval_s: tuple[float, float],
                 rails: tuple[str, ...] = ("near", "far")) -> PassbyLevels:
        """Exposure of one pass-by over ``interval_s`` (eq. P1), every axle, both rails.

        Args:
            powers_w: {source type: (nb,) sound power per wheel-rail contact [W]}; every key
                must be in :attr:`sources`.
            time_s: (na,) when each axle passes x = 0 [s].
            speed_m_s: (na,) each axle's speed [m/s], > 0.
            interval_s: (start, end) of the integration [s].
            rails: the contacts of each axle (default both wheels).

        Raises:
            ValueError: an unknown source type, a power of the wrong shape, bad speeds or an
                empty interval.
        """
        t0, t1 = (float(v) for v in interval_s)
        if not t1 > t0:
            raise ValueError(f"interval_s must have end > start, got {interval_s!r}")
        ta, va = np.asarray(time_s, float), np.asarray(speed_m_s, float)
        if ta.shape != va.shape or ta.ndim != 1 or np.any(~np.isfinite(va)) or np.any(va <= 0):
            raise ValueError("time_s and speed_m_s must be 1-D of one length, speeds > 0 m/s")
        u0, u1 = va * (t0 - ta), va * (t1 - ta)
        out = {}
        for name, w in powers_w.items():
            if name not in self.sources:
                raise ValueError(f"unknown source type {name!r} (have {sorted(self.sources)})")
            wb = np.broadcast_to(np.asarray(w, float), self.band_hz.shape)
            e = sum(((self._running(name, r, u1) - self._running(name, r, u0)) / va).sum(axis=1)
                    for r in rails)
            out[name] = np.asarray(wb * e)
        return PassbyLevels(self.band_hz, out, t1 - t0)

    def pressure_history(self, powers_w: Mapping[str, np.ndarray], time_s: np.ndarray,
                         speed_m_s: np.ndarray, t_s: np.ndarray,
                         rails: tuple[str, ...] = ("near", "far")) -> dict[str, np.ndarray]:
        """p^2(t) [Pa^2] per source type at times ``t_s``, shape (nb, nt) (vectorised)."""
        ta, va = np.asarray(time_s, float), np.asarray(speed_m_s, float)
        u = va * (np.asarray(t_s, float)[:, None] - ta)  # (nt, na)
        lim = self.half_length_m
        out = {}
        for name, w in powers_w.items():
            wb = np.broadcast_to(np.asarray(w, float), self.band_hz.shape)[:, None]
            acc = 0.0
            for r in rails:
                c, _, c_lo, c_hi = self.table(name, r)
                uc = np.clip(u, -lim, lim)
                val = np.stack([np.interp(uc, self.x_m, cb) for cb in c])  # (nb, nt, na)
                far = lim**2 / np.maximum(u**2, lim**2)
                val = np.where(u < -lim, c_lo[:, :, None] * far,
                               np.where(u > lim, c_hi[:, :, None] * far, val))
                acc = acc + val.sum(axis=-1)
            out[name] = np.asarray(wb * acc)
        return out
