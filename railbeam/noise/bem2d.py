"""A compact 2D boundary-element solver of the exterior Helmholtz (Neumann) problem.

The sound field p (time dependence exp(-i omega t) inside this module; the radiated power does
not depend on the convention) outside closed contours Gamma, with the normal velocity v_n
given on Gamma (n points out of the body, into the air), so that dp/dn = i omega rho v_n = q.
The Kirchhoff-Helmholtz integral (G = (i/4) H0^(1)(k r), the free-field Green's function of
nabla^2 G + k^2 G = -delta):

    c(x) p(x) = int_Gamma [p(y) dG/dn_y(x, y) - G(x, y) q(y)] ds_y,                    (B1)

c = 1 in the air, 1/2 on a smooth boundary, 0 inside a body (Colton & Kress 1983, "Integral
Equation Methods in Scattering Theory", sec. 3.1; Kirkup 2019, "The Boundary Element Method in
Acoustics: A Survey", Appl. Sci. 9, 1642, eq. 2).  Above a rigid plane y = y_g the same holds
with the half-space Green's function G_h(x, y) = G(x, y) + G(x, y*), y* the image of y in the
plane (dG_h/dn = 0 on the plane, so the plane needs no elements).

Discretisation: straight elements with constant p and q, collocation at the element midpoints.
The integrals of the singular and near-singular pairs (an element and a collocation point
closer than ``NEAR_FACTOR`` element lengths) are split into the Laplace kernels, integrated in
closed form over the straight element,

    int ln r ds = [s ln r - s]_{s1}^{s2} + d theta,  int d / r^2 ds = theta,            (B2)

(s along the element from the foot of the perpendicular, d the distance to its line, theta the
signed angle it subtends), plus the smooth remainders G + ln(r) / (2 pi) and
dG/dn - d / (2 pi r^2), integrated by Gauss-Legendre; every other pair by Gauss-Legendre on the
full kernels.  The double layer of an element on itself is 0 (straight element).

Non-uniqueness: the collocated (B1) with c = 1/2 is singular at the eigenfrequencies of the
interior Dirichlet problem (for a circle of radius a where J_n(k a) = 0).  CHIEF (Schenck 1968,
J. Acoust. Soc. Am. 44, 41-58) adds (B1) with c = 0 at points inside the body and solves the
overdetermined system by least squares; with a few points away from the nodal lines of any
interior mode the system has full rank at every frequency.

Everything is vectorised over (collocation point, element, quadrature point); Bessel functions
of real argument (J0, Y0, J1, Y1, so H_n^(1) = J_n + i Y_n) from :mod:`scipy.special`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.special import j0, j1, y0, y1

#: A pair (collocation point, element) is "near" below this distance / element length.
NEAR_FACTOR = 3.0
#: Gauss-Legendre points per element for far pairs, and for the smooth remainders of near ones.
GAUSS_FAR = 4
GAUSS_NEAR = 8

_INV_2PI = 1.0 / (2.0 * np.pi)


@dataclass(frozen=True)
class StraightElements:
    """Straight elements in a plane: start points ``a`` and end points ``b`` (n, 2) [m].

    The body lies to the left of a -> b (a counter-clockwise outline), so the outward normal
    is the tangent turned clockwise. The common part of the 2D BEM's :class:`Elements` (x, y)
    and the axisymmetric BEM's generator (:class:`railbeam.noise.bem_axi.AxiElements`, (r, z)).
    """

    a: np.ndarray
    b: np.ndarray

    def __post_init__(self) -> None:
        """Check the shapes and lengths, store float arrays."""
        a, b = np.asarray(self.a, float), np.asarray(self.b, float)
        if a.ndim != 2 or a.shape[1] != 2 or a.shape != b.shape or len(a) == 0:
            raise ValueError(f"elements need start and end points of shape (n, 2), got "
                             f"{a.shape} and {b.shape}")
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            raise ValueError("element end points must be finite")
        if np.any(np.hypot(*(b - a).T) <= 0.0):
            raise ValueError("elements must have a positive length")
        object.__setattr__(self, "a", a)
        object.__setattr__(self, "b", b)

    def __len__(self) -> int:
        """The number of elements."""
        return len(self.a)

    @property
    def length(self) -> np.ndarray:
        """Element lengths [m], (n,)."""
        return np.asarray(np.hypot(*(self.b - self.a).T))

    @property
    def midpoint(self) -> np.ndarray:
        """Collocation points [m], (n, 2)."""
        return 0.5 * (self.a + self.b)

    @property
    def tangent(self) -> np.ndarray:
        """Unit tangents a -> b, (n, 2)."""
        return (self.b - self.a) / self.length[:, None]

    @property
    def normal(self) -> np.ndarray:
        """Unit outward normals (into the air), (n, 2)."""
        t = self.tangent
        return np.stack([t[:, 1], -t[:, 0]], axis=1)


@dataclass(frozen=True)
class Elements(StraightElements):
    """Straight boundary elements of the 2D BEM in (x, y) (see :class:`StraightElements`)."""

    def mirrored(self, plane_y: float) -> Elements:
        """The image elements in the plane y = ``plane_y`` (order kept outward-consistent)."""
        def m(p: np.ndarray) -> np.ndarray:
            return np.stack([p[:, 0], 2.0 * plane_y - p[:, 1]], axis=1)
        return Elements(m(self.b), m(self.a))

    def joined(self, other: Elements) -> Elements:
        """These elements followed by ``other``'s."""
        return Elements(np.vstack([self.a, other.a]), np.vstack([self.b, other.b]))


def polygon_elements(vertices_m: npt.ArrayLike, max_length_m: float) -> Elements:
    """Elements of a closed counter-clockwise polygon, no element longer than ``max_length_m``.

    Every vertex is a node; an edge longer than ``max_length_m`` is divided into equal parts.

    Example:
        >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
        >>> len(polygon_elements(sq, 0.3))
        16
    """
    v = np.asarray(vertices_m, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"vertices_m must have shape (n >= 3, 2), got {v.shape}")
    if not np.isfinite(max_length_m) or max_length_m <= 0:
        raise ValueError(f"max_length_m must be finite and > 0, got {max_length_m}")
    w = np.roll(v, -1, axis=0)
    n_parts = np.maximum(1, np.ceil(np.hypot(*(w - v).T) / max_length_m)).astype(int)
    edge = np.repeat(np.arange(len(v)), n_parts)
    first = np.repeat(np.cumsum(n_parts) - n_parts, n_parts)
    frac0 = (np.arange(len(edge)) - first) / n_parts[edge]
    frac1 = frac0 + 1.0 / n_parts[edge]
    d = (w - v)[edge]
    return Elements(v[edge] + frac0[:, None] * d, v[edge] + frac1[:, None] * d)


def circle_elements(radius_m: float, n: int, centre: tuple[float, float] = (0.0, 0.0)
                    ) -> Elements:
    """``n`` equal elements of a circle (nodes on the circle), counter-clockwise."""
    if n < 3:
        raise ValueError(f"n must be >= 3, got {n}")
    t = 2 * np.pi * np.arange(n + 1) / n
    p = np.stack([centre[0] + radius_m * np.cos(t), centre[1] + radius_m * np.sin(t)], axis=1)
    return Elements(p[:-1], p[1:])


def _gauss(m: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(m)
    return 0.5 * (x + 1.0), 0.5 * w


def _kernels(r: np.ndarray, d: np.ndarray, k: float) -> tuple[np.ndarray, np.ndarray]:
    """G(r) and dG/dn_y = (i k / 4) H1(k r) d / r, with d = (x - y) . n_y."""
    kr = k * r
    g = 0.25j * (j0(kr) + 1j * y0(kr))
    dg = 0.25j * k * (j1(kr) + 1j * y1(kr)) * d / r
    return g, dg


def _remainders(r: np.ndarray, d: np.ndarray, k: float) -> tuple[np.ndarray, np.ndarray]:
    """G + ln(r) / (2 pi) and dG/dn - d / (2 pi r^2): smooth where r -> 0."""
    g, dg = _kernels(r, d, k)
    return g + _INV_2PI * np.log(r), dg - _INV_2PI * d / r**2


def _laplace_integrals(x: np.ndarray, a: np.ndarray, b: np.ndarray, t: np.ndarray,
                       nrm: np.ndarray, self_pair: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closed forms (B2): int -ln(r)/(2 pi) ds and int d/(2 pi r^2) ds over straight elements."""
    s1 = np.einsum("...i,...i->...", a - x, t)
    s2 = np.einsum("...i,...i->...", b - x, t)
    d0 = np.einsum("...i,...i->...", x - a, nrm)
    r1, r2 = np.hypot(s1, d0), np.hypot(s2, d0)
    theta = np.where(self_pair, 0.0, np.arctan2(d0 * (s2 - s1), s1 * s2 + d0**2))

    def f(s: np.ndarray, r: np.ndarray) -> np.ndarray:
        return np.where(np.abs(s) > 0, s * np.log(np.where(r > 0, r, 1.0)), 0.0) - s

    ln_int = f(s2, r2) - f(s1, r1) + d0 * theta
    return -_INV_2PI * ln_int, _INV_2PI * theta


def influence_matrices(x: np.ndarray, elems: Elements, k: float,
                       self_index: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Single- and double-layer matrices S_ij = int_j G(x_i, y) ds, D_ij = int_j dG/dn_y ds.

    Args:
        x: evaluation points (m, 2) [m].
        elems: the elements (n of them).
        k: wavenumber [rad/m], > 0.
        self_index: for each point, the element it is the midpoint of (-1: none); its double
            layer is 0 and its single layer singular (integrated in closed form).

    Returns:
        S, D of shape (m, n), complex.
    """
    x = np.asarray(x, dtype=float)
    sidx = np.full(len(x), -1) if self_index is None else np.asarray(self_index)
    a, b, L = elems.a, elems.b, elems.length
    t, nrm = elems.tangent, elems.normal
    # far pairs: Gauss-Legendre on the full kernels, vectorised over (point, element, node)
    u, w = _gauss(GAUSS_FAR)
    y = a[:, None, :] + u[None, :, None] * (b - a)[:, None, :]          # (n, q, 2)
    diff = x[:, None, None, :] - y[None]                               # (m, n, q, 2)
    r = np.hypot(diff[..., 0], diff[..., 1])
    d = np.einsum("mnqi,ni->mnq", diff, nrm)
    near = np.hypot(*(x[:, None, :] - elems.midpoint[None]).transpose(2, 0, 1)) \
        < NEAR_FACTOR * L[None, :]
    near[sidx >= 0, sidx[sidx >= 0]] = True
    r = np.where(near[..., None], 1.0, r)                               # computed below
    g, dg = _kernels(r, d, k)
    wl = w[None, None, :] * L[None, :, None]
    S = np.sum(g * wl, axis=2)
    D = np.sum(dg * wl, axis=2)
    # near pairs: Laplace parts in closed form, smooth remainders by Gauss-Legendre
    ip, je = np.nonzero(near)
    if len(ip):
        self_pair = sidx[ip] == je
        xs = x[ip]
        s_lap, d_lap = _laplace_integrals(xs, a[je], b[je], t[je], nrm[je], self_pair)
        un, wn = _gauss(GAUSS_NEAR)
        yn = a[je][:, None, :] + un[None, :, None] * (b[je] - a[je])[:, None, :]
        dn = xs[:, None, :] - yn
        rn = np.hypot(dn[..., 0], dn[..., 1])
        dd = np.einsum("pqi,pi->pq", dn, nrm[je])
        rg, rdg = _remainders(rn, dd, k)
        wln = wn[None, :] * L[je][:, None]
        S[ip, je] = s_lap + np.sum(rg * wln, axis=1)
        D[ip, je] = np.where(self_pair, 0.0, d_lap + np.sum(rdg * wln, axis=1))
    return S, D


def _operators(x: np.ndarray, elems: Elements, k: float, plane_y: float | None,
               self_index: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    S, D = influence_matrices(x, elems, k, self_index)
    if plane_y is not None:
        Si, Di = influence_matrices(x, elems.mirrored(plane_y), k)
        S, D = S + Si, D + Di
    return S, D


def solve_pressure(elems: Elements, q: np.ndarray, k: float, plane_y: float | None = None,
                   chief_points: np.ndarray | None = None) -> np.ndarray:
    """Surface pressure from the normal pressure gradient q = dp/dn on every element.

    Args:
        elems: the boundary (closed contours; above the plane if ``plane_y`` is given).
        q: dp/dn per element, shape (n,) or (n, nrhs).
        k: wavenumber [rad/m], > 0.
        plane_y: height of a rigid plane (half-space Green's function), or None (free field).
        chief_points: CHIEF points inside the bodies (m, 2), or None (the plain formulation,
            singular at the interior Dirichlet eigenfrequencies).

    Returns:
        p per element, the shape of ``q``.
    """
    if not np.isfinite(k) or k <= 0:
        raise ValueError(f"k must be finite and > 0, got {k}")
    n = len(elems)
    S, D = _operators(elems.midpoint, elems, k, plane_y, np.arange(n))
    A = 0.5 * np.eye(n) - D
    rhs = -(S @ q)
    if chief_points is None or len(chief_points) == 0:
        return np.asarray(np.linalg.solve(A, rhs))
    Sc, Dc = _operators(np.asarray(chief_points, float), elems, k, plane_y, None)
    A = np.vstack([A, Dc])
    rhs = np.concatenate([rhs, Sc @ q], axis=0)
    return np.asarray(np.linalg.lstsq(A, rhs, rcond=None)[0])


def field_pressure(points_m: np.ndarray, elems: Elements, p: np.ndarray, q: np.ndarray,
                   k: float, plane_y: float | None = None) -> np.ndarray:
    """Pressure at points in the air from the surface solution, eq. (B1) with c = 1."""
    S, D = _operators(np.asarray(points_m, float), elems, k, plane_y, None)
    return np.asarray(D @ p - S @ q)


def surface_power(elems: Elements, p: np.ndarray, vn: np.ndarray) -> np.ndarray:
    """Time-averaged radiated power per unit length, (1/2) Re int p v_n* ds [W/m]."""
    L = elems.length.reshape((-1,) + (1,) * (np.ndim(p) - 1))
    return np.asarray(0.5 * np.real(np.sum(p * np.conj(vn) * L, axis=0)))


def inside_polygon(points: npt.ArrayLike, vertices: npt.ArrayLike) -> np.ndarray:
    """Whether points lie inside a closed polygon (crossing number, vectorised)."""
    pt = np.asarray(points, float)
    v = np.asarray(vertices, float)
    w = np.roll(v, -1, axis=0)
    px, py = pt[:, None, 0], pt[:, None, 1]
    up = (v[None, :, 1] <= py) != (w[None, :, 1] <= py)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = v[None, :, 0] + (py - v[None, :, 1]) * (w[None, :, 0] - v[None, :, 0]) \
            / (w[None, :, 1] - v[None, :, 1])
    return np.asarray(np.sum(up & (px < xc), axis=1) % 2 == 1)


def distance_to_polygon(points: npt.ArrayLike, vertices: npt.ArrayLike) -> np.ndarray:
    """Shortest distance from points to a closed polygon's edges."""
    pt = np.asarray(points, float)[:, None, :]
    v = np.asarray(vertices, float)[None]
    e = np.roll(v, -1, axis=1) - v
    ee = np.sum(e * e, axis=2)
    s = np.clip(np.sum((pt - v) * e, axis=2) / np.where(ee > 0, ee, 1.0), 0.0, 1.0)
    foot = v + s[..., None] * e
    return np.asarray(np.min(np.hypot(*(pt - foot).transpose(2, 0, 1)), axis=1))


def chief_points(vertices: npt.ArrayLike, n: int = 12, min_clearance: float = 0.15,
                 seed: int = 20) -> np.ndarray:
    """``n`` CHIEF points inside a polygon, scattered (a fixed quasi-random sequence).

    Candidates of a 2D Halton sequence over the bounding box are kept if inside the polygon
    and at least ``min_clearance`` times the polygon's largest inscribed-distance found from
    its edges, so that they avoid the boundary; a fixed sequence keeps results reproducible.
    """
    v = np.asarray(vertices, float)
    lo, hi = v.min(axis=0), v.max(axis=0)
    idx = np.arange(1, 40 * n + 400) + seed

    def halton(i: np.ndarray, base: int) -> np.ndarray:
        f, r = np.ones(len(i)), np.zeros(len(i))
        i = i.copy()
        while np.any(i > 0):
            f = f / base
            r = r + f * (i % base)
            i = i // base
        return r

    cand = lo + (hi - lo) * np.stack([halton(idx, 2), halton(idx, 3)], axis=1)
    cand = cand[inside_polygon(cand, v)]
    if len(cand) == 0:
        raise ValueError("no CHIEF point found inside the polygon")
    dist = distance_to_polygon(cand, v)
    keep = cand[dist >= min_clearance * dist.max()]
    return keep[:n]
