"""A collocation boundary-element solver of the exterior Helmholtz problem for a body of revolution.

The body is the surface swept about the z axis by a generating polyline in the (r, z) plane,
traversed with the body on its left (counter-clockwise, as :mod:`railbeam.noise.bem2d`), so the
outward normal (n_r, n_z) is the tangent turned clockwise. The generator either runs from pole
to pole (its ends on the axis, r = 0: a sphere) or is a closed polygon off the axis (a wheel's
cross-section: a torus-like surface). Time dependence exp(-i omega t) (as bem2d); the normal
velocity v and the pressure p of one circumferential order n are

    v = v_n(r, z) cos(n phi),   p = p_n(r, z) cos(n phi),   dp/dn = q = i omega rho v.

The Kirchhoff-Helmholtz integral with G = exp(i k R) / (4 pi R) (Colton & Kress 1983, "Integral
Equation Methods in Scattering Theory", sec. 3.1; for the body of revolution: Seybert, Soenarko,
Rizzo & Shippy 1985, "An advanced computational method for radiation and scattering of acoustic
waves in three dimensions", J. Acoust. Soc. Am. 77, 362-368; Kirkup 2019, Appl. Sci. 9, 1642)
taken at x = (r, 0, z), with p and q of order n:

    c(x) p_n(x) = int_Gamma [p_n(y) H_n(x, y) - G_n(x, y) q_n(y)] r_y ds_y,             (A1)
    G_n = int_0^2pi G cos(n phi) d phi,   H_n = int_0^2pi dG/dn_y cos(n phi) d phi,
    R^2 = (r - r_y)^2 + 4 r r_y sin^2(phi / 2) + (z - z_y)^2,
    dG/dn_y = G (1 / R - i k) [n_r (r cos phi - r_y) + n_z (z - z_y)] / R,

c = 1/2 at an element's midpoint (the collocation point; the surface is smooth there) and 0
inside the body. Discretisation: straight elements in (r, z) with constant p_n and q_n.

Quadrature (vectorised over element pairs): the integrands are even in phi, so phi runs over
[0, pi] (times 2). A "far" pair (point farther than ``NEAR_FACTOR`` element lengths from the
element's midpoint) takes a Gauss-Legendre product rule, ``GAUSS_FAR`` points along the element
times n_phi in phi (enough for the phase 2 k r_max + n pi, :func:`phi_points`); the kernel is
evaluated once per frequency and serves every order n (one product with cos(n phi_j)).
A near or self pair has the 1/R singularity of the 3D kernel at (t0, phi = 0) in the element's
parameter plane (t in [0, 1] along it, t0 the foot of the point on it): the patch phi in
[0, phi_p], phi_p = min(pi, L / r_x) (a nearly square patch of the surface), is split into three
triangles with their vertex at the singular point and each mapped by Duffy's transformation
(Duffy 1982, SIAM J. Numer. Anal. 19, 1260-1262: the polar Jacobian cancels 1/R), the rest of
phi by a log-graded rule on [phi_p, 8 phi_p] and Gauss-Legendre on [8 phi_p, pi].

Non-uniqueness: the plain (A1) is singular at the interior Dirichlet eigenfrequencies (for a
sphere of radius a, j_l(k a) = 0: k a = pi, 4.493, ...). CHIEF (Schenck 1968, J. Acoust. Soc.
Am. 44, 41-58) adds (A1) with c = 0 at points inside the body, off the axis (on the axis the
equations of an order n >= 1 vanish), and solves by least squares (:func:`default_chief_points`).

Derived quantities (peak amplitudes): the power W = 1/2 Re int p conj(v) dS with the phi
integral 2 pi (n = 0) or pi (n >= 1); the efficiency sigma = W / (rho c 1/2 int |v|^2 dS); the
far field p -> F(theta) cos(n phi) exp(i k R) / R with (phi integrals in closed form,
int exp(-i a cos phi) cos(n phi) d phi = 2 pi (-i)^n J_n(a))

    F(theta) = (1 / 2) (-i)^n int [-i k p_n (i n_r sin(theta) J_n'(a) + n_z cos(theta) J_n(a))
               - q_n J_n(a)] exp(-i k z_y cos theta) r_y ds_y,   a = k r_y sin theta,      (A2)

theta the polar angle from the +z axis; :func:`far_field_pattern` gives |F|^2 averaged over
phi (times 1 for n = 0, 1/2 for n >= 1), so that W = (pi / (rho c)) int_0^pi pattern sin theta
d theta.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.special import jv, jvp

from railbeam.noise.bem2d import StraightElements
from railbeam.noise.bem2d import chief_points as _chief_points_2d
from railbeam.noise.radiation import C_AIR, RHO_AIR

__all__ = ["AxiElements", "AxiOperators", "default_chief_points", "far_field_pattern",
           "operators", "phi_points", "polyline_elements", "radiated_power", "radiation_efficiency",
           "ring_operators", "solve_surface_pressure", "theta_weight"]

#: a pair is "near" when the point is closer than this many element lengths to its midpoint
NEAR_FACTOR = 3.0
#: Gauss points along an element for far pairs and for the outer phi range of near pairs
GAUSS_FAR = 4
#: Gauss points per direction of each Duffy triangle, along the element and in the graded range
DUFFY_POINTS = 8
GRADED_POINTS = 10


def theta_weight(n: int) -> float:
    """int_0^2pi cos^2(n phi) d phi: 2 pi for n = 0, pi for n >= 1."""
    return 2 * np.pi if n == 0 else np.pi


def _gauss01(m: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(m)
    return 0.5 * (x + 1.0), 0.5 * w


@dataclass(frozen=True)
class AxiElements(StraightElements):
    """Straight elements of a generator in (r, z) [m]: starts ``a`` and ends ``b`` (N, 2).

    :class:`railbeam.noise.bem2d.StraightElements` (lengths, midpoints, outward normals
    (n_r, n_z): the body on the left of a -> b) with r >= 0 and the ring measures.
    """

    def __post_init__(self) -> None:
        """Check shapes, finiteness and positive lengths, then r >= 0."""
        super().__post_init__()
        if np.any(self.a[:, 0] < 0) or np.any(self.b[:, 0] < 0):
            raise ValueError("element end points must have r >= 0")

    @property
    def ring_measure(self) -> np.ndarray:
        """The ring measure int r ds of each element [m^2], (N,) (times 2 pi: the area)."""
        return np.asarray(self.length * 0.5 * (self.a[:, 0] + self.b[:, 0]))

    def area_m2(self, n: int = 0) -> np.ndarray:
        """The areas int cos^2(n phi) dS of the elements [m^2] (2 pi or pi times the measure)."""
        return theta_weight(n) * self.ring_measure


def polyline_elements(vertices_rz: npt.ArrayLike, max_length_m: float, closed: bool = False
                      ) -> AxiElements:
    """Elements of a generator, no element longer than ``max_length_m`` (every vertex a node).

    Args:
        vertices_rz: (nv, 2) points (r, z) [m], the body on the left (counter-clockwise).
        max_length_m: the longest element [m].
        closed: a closed polygon off the axis (True) or a polyline from pole to pole whose first
            and last points lie on the axis (False).

    Returns:
        :class:`AxiElements`.

    Example:
        >>> t = np.linspace(-np.pi / 2, np.pi / 2, 9)
        >>> len(polyline_elements(np.c_[np.cos(t), np.sin(t)].clip(0, None), 0.5))
        8
    """
    v = np.asarray(vertices_rz, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < (3 if closed else 2):
        raise ValueError(f"vertices_rz must have shape (nv, 2) with enough points, got {v.shape}")
    if not np.isfinite(max_length_m) or max_length_m <= 0:
        raise ValueError(f"max_length_m must be finite and > 0, got {max_length_m}")
    scale = float(np.abs(v).max())
    if not closed and (abs(v[0, 0]) > 1e-12 * scale or abs(v[-1, 0]) > 1e-12 * scale):
        raise ValueError("vertices_rz of an open generator must start and end on the axis (r = 0)")
    ring = v if not closed else np.vstack([v, v[:1]])
    area = 0.5 * np.sum(ring[:-1, 0] * ring[1:, 1] - ring[1:, 0] * ring[:-1, 1])
    if not closed:
        area += 0.5 * (v[-1, 0] * v[0, 1] - v[0, 0] * v[-1, 1])
    if area <= 0:
        raise ValueError("vertices_rz must run counter-clockwise in (r, z) (the body on the left)")
    p, q = ring[:-1], ring[1:]
    parts = np.maximum(1, np.ceil(np.hypot(*(q - p).T) / max_length_m)).astype(int)
    edge = np.repeat(np.arange(len(p)), parts)
    first = np.repeat(np.cumsum(parts) - parts, parts)
    f0 = (np.arange(len(edge)) - first) / parts[edge]
    d = (q - p)[edge]
    return AxiElements(p[edge] + f0[:, None] * d, p[edge] + (f0 + 1.0 / parts[edge])[:, None] * d)


def phi_points(k: float, r_max_m: float, n_max: int) -> int:
    """Gauss points in phi on [0, pi] for the phase 2 k r_max + n_max pi of the far kernels."""
    return int(20 + (2 * k * r_max_m + np.pi * n_max) / 3)


def _kernels(x: np.ndarray, y: np.ndarray, nrm: np.ndarray, phi: np.ndarray, k: float
             ) -> tuple[np.ndarray, np.ndarray]:
    """G and dG/dn_y at points x (..., 2), sources y (..., 2), normals (..., 2), angles phi."""
    r, z = x[..., 0], x[..., 1]
    ry, zy = y[..., 0], y[..., 1]
    big2 = (r - ry) ** 2 + 4 * r * ry * np.sin(0.5 * phi) ** 2 + (z - zy) ** 2
    big = np.sqrt(np.maximum(big2, 1e-300))
    g = np.exp(1j * k * big) / (4 * np.pi * big)
    d = nrm[..., 0] * (r * np.cos(phi) - ry) + nrm[..., 1] * (z - zy)
    return g, g * (1.0 / big - 1j * k) * d / big


@dataclass(frozen=True)
class AxiOperators:
    """The collocation matrices of one order: S, D (N, N) and the CHIEF rows Sc, Dc (nc, N)."""

    n: int
    k: float
    S: np.ndarray
    D: np.ndarray
    Sc: np.ndarray
    Dc: np.ndarray


def _far_matrices(x: np.ndarray, el: AxiElements, k: float, orders: np.ndarray, nphi: int
                  ) -> tuple[np.ndarray, np.ndarray]:
    u, wu = _gauss01(GAUSS_FAR)
    y = el.a[:, None, :] + u[None, :, None] * (el.b - el.a)[:, None, :]      # (N, q, 2)
    wy = wu[None, :] * el.length[:, None] * y[..., 0]                         # (N, q)
    ph, wph = _gauss01(nphi)
    ph, wph = np.pi * ph, 2 * np.pi * wph                                     # 2 int_0^pi
    cos_n = (wph[:, None] * np.cos(np.outer(ph, orders))).astype(complex)      # (nphi, no)
    m, n_el = len(x), len(el)
    S = np.empty((len(orders), m, n_el), complex)
    D = np.empty_like(S)
    rows = max(1, int(4e6 // (n_el * GAUSS_FAR * nphi)))
    nrm = el.normal[:, None, None, :]
    for i0 in range(0, m, rows):
        xi = x[i0:i0 + rows, None, None, None, :]
        g, dg = _kernels(xi, y[None, :, :, None, :], nrm[None], ph, k)     # (mc, N, q, nphi)
        mc = g.shape[0]
        for out, ker in ((S, g), (D, dg)):
            prod = (ker.reshape(-1, nphi) @ cos_n).reshape(mc, n_el, GAUSS_FAR, -1)
            out[:, i0:i0 + rows] = np.moveaxis(np.sum(prod * wy[None, :, :, None], axis=2), 2, 0)
    return S, D


def _near_nodes(x: np.ndarray, a: np.ndarray, b: np.ndarray, nphi: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parameter nodes (t, phi) and weights (P, Q) of near pairs (Duffy patch + graded + outer)."""
    L = np.hypot(*(b - a).T)
    t0 = np.clip(np.einsum("pi,pi->p", x - a, b - a) / L**2, 0.0, 1.0)
    php = np.minimum(np.pi, L / np.maximum(x[:, 0], 1e-9))
    u, wu = _gauss01(DUFFY_POINTS)
    uu, vv = (g.ravel() for g in np.meshgrid(u, u, indexing="ij"))
    ww = np.outer(wu, wu).ravel()
    P = len(x)
    z0, one = np.zeros(P), np.ones(P)
    p0 = np.stack([t0, z0], axis=1)
    corners = [np.stack(c, axis=1) for c in ((one, z0), (one, php), (z0, php), (z0, z0))]
    ts, ps, ws = [], [], []
    for c1, c2 in zip(corners[:-1], corners[1:], strict=True):
        e1, e2 = c1 - p0, c2 - c1
        jac = np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
        pt = p0[:, None, :] + uu[None, :, None] * e1[:, None, :] \
            + (uu * vv)[None, :, None] * e2[:, None, :]
        ts.append(pt[..., 0])
        ps.append(pt[..., 1])
        ws.append(jac[:, None] * (ww * uu)[None, :])
    ph1 = np.minimum(np.pi, 8 * php)
    ug, wg = _gauss01(GRADED_POINTS)
    tg, wtg = _gauss01(DUFFY_POINTS)
    lr = np.log(ph1 / php)                                                    # 0 if php = pi
    phg = php[:, None] * np.exp(lr[:, None] * ug[None, :])                    # (P, ng)
    wpg = phg * lr[:, None] * wg[None, :]
    ts.append(np.repeat(tg[None, :, None], P, 0).repeat(GRADED_POINTS, 2).reshape(P, -1))
    ps.append(np.repeat(phg[:, None, :], DUFFY_POINTS, 1).reshape(P, -1))
    ws.append((wtg[None, :, None] * wpg[:, None, :]).reshape(P, -1))
    to, wto = _gauss01(GAUSS_FAR)
    uo, wuo = _gauss01(nphi)
    pho = ph1[:, None] + (np.pi - ph1)[:, None] * uo[None, :]
    wpo = (np.pi - ph1)[:, None] * wuo[None, :]
    ts.append(np.repeat(to[None, :, None], P, 0).repeat(nphi, 2).reshape(P, -1))
    ps.append(np.repeat(pho[:, None, :], GAUSS_FAR, 1).reshape(P, -1))
    ws.append((wto[None, :, None] * wpo[:, None, :]).reshape(P, -1))
    return np.hstack(ts), np.hstack(ps), np.hstack(ws)


def ring_operators(x: np.ndarray, el: AxiElements, k: float, orders: npt.ArrayLike,
                   nphi: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """S_ij = int_j G_n r ds and D_ij = int_j H_n r ds of (A1) for several orders at once.

    Args:
        x: collocation (or field) points (m, 2) (r, z) [m].
        el: the elements (N).
        k: wavenumber [rad/m], > 0.
        orders: circumferential orders n >= 0 (no,).
        nphi: Gauss points in phi for the far pairs (default :func:`phi_points`).

    Returns:
        S, D of shape (no, m, N), complex.
    """
    if not np.isfinite(k) or k <= 0:
        raise ValueError(f"k must be finite and > 0, got {k}")
    nn = np.atleast_1d(np.asarray(orders, dtype=int))
    if np.any(nn < 0):
        raise ValueError(f"orders must be >= 0, got {nn}")
    x = np.asarray(x, dtype=float).reshape(-1, 2)
    r_max = float(max(np.max(el.b[:, 0]), np.max(el.a[:, 0]), np.max(x[:, 0])))
    npf = phi_points(k, r_max, int(nn.max())) if nphi is None else int(nphi)
    S, D = _far_matrices(x, el, k, nn, npf)
    L = el.length
    near = np.hypot(*(x[:, None, :] - el.midpoint[None]).transpose(2, 0, 1)) \
        < NEAR_FACTOR * L[None, :]
    ip, je = np.nonzero(near)
    if len(ip):
        t, ph, w = _near_nodes(x[ip], el.a[je], el.b[je], npf)
        y = el.a[je][:, None, :] + t[..., None] * (el.b - el.a)[je][:, None, :]
        g, dg = _kernels(x[ip][:, None, :], y, el.normal[je][:, None, :], ph, k)
        wt = 2 * w * L[je][:, None] * y[..., 0]
        for io, n in enumerate(nn):
            c = wt * np.cos(n * ph)
            S[io, ip, je] = np.sum(g * c, axis=1)
            D[io, ip, je] = np.sum(dg * c, axis=1)
    return S, D


def default_chief_points(el: AxiElements, count: int = 10) -> np.ndarray:
    """``count`` CHIEF points (r, z) inside the generator's region, off its edges and the axis.

    The region is the polygon of the element nodes (closed by the axis for a pole-to-pole
    generator); points come from a fixed quasi-random sequence (:func:`bem2d.chief_points`).
    """
    poly = np.vstack([el.a, el.b[-1:]])
    if np.allclose(poly[0], poly[-1]):
        poly = poly[:-1]
    return np.asarray(_chief_points_2d(poly, n=int(count), min_clearance=0.25))


def operators(el: AxiElements, k: float, orders: npt.ArrayLike,
              chief_points: np.ndarray | None = None) -> dict[int, AxiOperators]:
    """The matrices of (A1) at the collocation points (and CHIEF points) for each order."""
    nn = np.atleast_1d(np.asarray(orders, dtype=int))
    x = el.midpoint
    cp = np.zeros((0, 2)) if chief_points is None else np.asarray(chief_points, float)
    S, D = ring_operators(np.vstack([x, cp]), el, k, nn)
    m = len(x)
    return {int(n): AxiOperators(int(n), float(k), S[i, :m], D[i, :m], S[i, m:], D[i, m:])
            for i, n in enumerate(nn)}


def solve_surface_pressure(el: AxiElements, vn: np.ndarray, k: float, n: int,
                           chief_points: np.ndarray | None = None, rho: float = RHO_AIR,
                           c: float = C_AIR, ops: AxiOperators | None = None) -> np.ndarray:
    """Surface pressure p_n per element from the normal velocity v_n (order n), eq. (A1).

    Args:
        el: the elements.
        vn: v_n per element [m/s], (N,) or (N, nrhs) (several right-hand sides share one matrix).
        k: wavenumber [rad/m].
        n: circumferential order.
        chief_points: CHIEF points (nc, 2) inside the body, off the axis (None: plain (A1),
            singular at the interior resonances; see :func:`default_chief_points`).
        rho: the air's density [kg/m^3].
        c: the speed of sound [m/s].
        ops: precomputed :class:`AxiOperators` of this order (from :func:`operators`).

    Returns:
        p_n [Pa], the shape of ``vn``.

    Example:
        >>> t = np.linspace(-np.pi / 2, np.pi / 2, 41)
        >>> el = polyline_elements(np.c_[np.cos(t).clip(0, None), np.sin(t)], 1.0)
        >>> p = solve_surface_pressure(el, np.ones(len(el)), 1.0, 0)  # a pulsating sphere
        >>> bool(abs(p[20] / (RHO_AIR * C_AIR) - (1 - 1j) / 2) < 0.01)  # -i ka / (1 - i ka)
        True
    """
    v = np.asarray(vn, dtype=complex)
    if v.shape[0] != len(el) or v.ndim > 2:
        raise ValueError(f"vn must have shape ({len(el)},) or ({len(el)}, nrhs), got {v.shape}")
    if int(n) != n or n < 0:
        raise ValueError(f"n must be an integer >= 0, got {n!r}")
    cp = None if chief_points is None or len(chief_points) == 0 else np.asarray(chief_points)
    if ops is None:
        ops = operators(el, k, [int(n)], cp)[int(n)]
    elif ops.n != int(n) or not np.isclose(ops.k, k):
        raise ValueError(f"ops are of order {ops.n} at k = {ops.k}, not of n = {n}, k = {k}")
    q = 1j * k * rho * c * v
    A = 0.5 * np.eye(len(el)) - ops.D
    rhs = -(ops.S @ q)
    if ops.Sc.shape[0] == 0:
        return np.asarray(np.linalg.solve(A, rhs))
    # CHIEF rows scaled as the collocation rows (the same kernels), least squares
    A = np.vstack([A, ops.Dc])
    rhs = np.concatenate([rhs, ops.Sc @ q], axis=0)
    return np.asarray(np.linalg.lstsq(A, rhs, rcond=None)[0])


def radiated_power(el: AxiElements, p: np.ndarray, vn: np.ndarray, n: int) -> np.ndarray:
    """W = 1/2 Re int p conj(v) dS [W] (peak amplitudes; (nrhs,) or a scalar array)."""
    a = el.area_m2(int(n)).reshape((-1,) + (1,) * (np.ndim(p) - 1))
    return np.asarray(0.5 * np.real(np.sum(p * np.conj(vn) * a, axis=0)))


def radiation_efficiency(el: AxiElements, p: np.ndarray, vn: np.ndarray, n: int,
                         rho: float = RHO_AIR, c: float = C_AIR) -> np.ndarray:
    """The efficiency sigma = W / (rho c 1/2 int |v|^2 dS) over the whole surface."""
    a = el.area_m2(int(n)).reshape((-1,) + (1,) * (np.ndim(p) - 1))
    return np.asarray(radiated_power(el, p, vn, n)
                      / (0.5 * rho * c * np.sum(np.abs(vn) ** 2 * a, axis=0)))


def far_field_pattern(el: AxiElements, p: np.ndarray, vn: np.ndarray, k: float, n: int,
                      theta_rad: npt.ArrayLike, rho: float = RHO_AIR, c: float = C_AIR
                      ) -> np.ndarray:
    """|p|^2 R^2 in the far field averaged over phi [Pa^2 m^2], eq. (A2), (nt,) or (nt, nrhs).

    theta_rad: polar angles from the +z axis (the axis of revolution).
    """
    th = np.atleast_1d(np.asarray(theta_rad, dtype=float))
    pv = np.asarray(p, complex).reshape(len(el), -1)
    q = 1j * k * rho * c * np.asarray(vn, complex).reshape(len(el), -1)
    u, wu = _gauss01(GAUSS_FAR)
    y = el.a[:, None, :] + u[None, :, None] * (el.b - el.a)[:, None, :]       # (N, g, 2)
    w = wu[None, :] * el.length[:, None] * y[..., 0]
    nr, nz = el.normal[:, 0, None, None], el.normal[:, 1, None, None]
    st, ct = np.sin(th)[None, None, :], np.cos(th)[None, None, :]
    arg = k * y[..., 0, None] * st                                              # (N, g, nt)
    jn, jd = jv(n, arg), jvp(n, arg)
    ph = np.exp(-1j * k * y[..., 1, None] * ct) * w[..., None]
    a_p = np.sum(-1j * k * (1j * nr * st * jd + nz * ct * jn) * ph, axis=1)  # (N, nt)
    a_q = np.sum(jn * ph, axis=1)
    f = 0.5 * (-1j) ** n * (a_p.T @ pv - a_q.T @ q)                            # (nt, nrhs)
    out = np.abs(f) ** 2 * (1.0 if n == 0 else 0.5)
    return np.asarray(out if np.ndim(p) > 1 else out[:, 0])
