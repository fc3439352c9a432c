"""Axisymmetric finite elements of a wheel: modes of circumferential order n, by family.

Displacement of order n (cylindrical r, theta, z; orientation "A", symmetric about theta = 0)::

    u_r = U_r(r, z) cos n theta,   u_theta = U_t(r, z) sin n theta,   u_z = U_z(r, z) cos n theta

with U_r, U_t, U_z in 9-node quadratic quadrilaterals (scikit-fem ``ElementQuad2``) over the
(r, z) section. The strains (e.g. Zienkiewicz & Taylor, "The Finite Element Method", vol. 1,
axisymmetric solids under non-symmetric load; the cos / sin factors dropped)::

    e_rr = U_r,r          e_tt = (U_r + n U_t) / r    e_zz = U_z,z
    g_rz = U_r,z + U_z,r  g_rt = U_t,r - (U_t + n U_r) / r    g_tz = U_t,z - n U_z / r

and the isotropic energy lambda (tr e)^2 + 2 mu e:e give K(n) = int B(n)^T D B(n) r dr dz and
M = int rho N^T N r dr dz (the radius weight). The theta integrals (pi for n >= 1, 2 pi for
n = 0) multiply K and M alike, so they do not change the frequencies; they enter the modal
masses: a mode normalised to U^T M U = 1 has the 3D modal mass c_n = pi (n >= 1) or 2 pi (n = 0)
times that. For n = 0 the (U_r, U_z) and U_t equations decouple: U_t alone is the torsional
(circumferential) family. K(n) = K0 + n K1 + n^2 K2 is assembled once (three forms).

Orientation "B" (u_r ~ sin n theta, ...) has the same frequencies for n >= 1; at the contact
(theta = 0) its radial and axial displacements vanish, so it adds nothing to the radial / axial
receptances, which are then (modal superposition with hysteretic damping, loss factor
eta_k = 2 zeta_k of the modal damping ratio; eq. (M1) of :mod:`railbeam.noise.wheel_modes`, the
chain's one modal sum, which :class:`railbeam.noise.wheel_fe_modes.FEWheel` calls)::

    H_ij(w) = sum_n sum_k phi_i,k phi_j,k / (w_k^2 (1 + i eta_k) - w^2),
    phi_k = U_k(contact) / sqrt(c_n)          (i, j in radial, axial)

With one loss factor per order (as the default damping) the sum over all of an order's modes
is exactly the direct solve of (K_n (1 + i eta_n) - w^2 M) (:func:`order_harmonic_response`).
At a resonance the viscous form 2 i zeta w w_k gives the same peak (w = w_k); away from it the
two differ in the imaginary part of the denominator by the factor w / w_k: on the cached wheel
(50 Hz - 6 kHz) by 7e-4 of |H| at the resonances, 1.3 % below the first mode, a median 0.5 %
of the complex value (0.01 % of |H|) between the modes, and more only near anti-resonances,
where the damping sets the small |H| (tests/validation/test_wheel_receptance.py).

A point force F at theta = 0 loads each order with the whole F (int F delta(theta) cos(0) = F),
and the order's response is U_n = K_n^-1 e F / c_n; :func:`order_static_response` and
:func:`order_harmonic_response` solve that directly (the tests' independent check of the modal
sum). The bore (r = bore radius) is clamped: the wheel on a rigid axle seat.

Families (from the mode shape, automatic): the kinetic energy of the whole section splits into
its U_r, U_t and U_z parts; a mode is "axial" when U_z has at least half of it; an in-plane mode
is "circumferential" when U_t has >= 75 % of the in-plane energy (the n = 0 torsion: 100 %),
else "radial". An axial mode's nodal circles are the sign changes of U_z along the web's
centreline from the hub to the tread (values under 5 % of the largest ignored): a heuristic,
stated as such (a mode whose web and rim both bend may be counted one circle off).

``python -m railbeam.noise.wheel_fe_modes`` regenerates ``data/wheel_fe_920_modes.csv`` (the modes
to 6 kHz of the default wheel, read by :class:`railbeam.noise.wheel_fe_modes.FEWheel`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import eigh

from railbeam._extras import require
from railbeam._validate import positive
from railbeam.noise.wheel_geometry import WheelGeometry, load_wheel_geometry

__all__ = ["AxisymmetricModel", "OrderModes", "classify", "locate_in_quads",
           "order_harmonic_response", "order_static_response", "theta_weight", "wheel_model"]

#: the families a mode can be classified into
FAMILIES = ("axial", "radial", "circumferential")


def theta_weight(n: int) -> float:
    """int_0^2pi cos^2(n theta) d theta: 2 pi for n = 0, pi for n >= 1."""
    return 2 * np.pi if n == 0 else np.pi


def _strain_terms(comp: int, u: Any, r: Any, n: float) -> list[Any]:
    """The six strains (rr, tt, zz, rz, rt, tz) of component ``comp`` (0 r, 1 theta, 2 z)."""
    z = 0.0 * u
    if comp == 0:
        return [u.grad[0], u / r, z, u.grad[1], -n * u / r, z]
    if comp == 1:
        return [z, n * u / r, z, z, u.grad[0] - u / r, u.grad[1]]
    return [z, z, u.grad[1], u.grad[0], z, -n * u / r]


@dataclass(frozen=True)
class OrderModes:
    """The modes of one order n below the frequency limit.

    Attributes:
        n: circumferential order (nodal diameters).
        freq_hz: natural frequencies (nm,).
        shapes: mode shapes (ndof, nm) over all DOFs (clamped ones zero), U^T M U = 1.
    """

    n: int
    freq_hz: np.ndarray
    shapes: np.ndarray


@dataclass
class AxisymmetricModel:
    """Quadratic axisymmetric FE model of a section (points (2, np), quads (4, ne), SI).

    Attributes:
        points, cells: the section mesh [m] (r, z).
        youngs_modulus_pa, poisson_ratio, density_kg_per_m3: the material.
        clamp_radius_m: radius of the clamped edge (the hub bore; or None: nothing clamped).
        contact_rz_m: the contact point (r, z) [m].
        web_line_m: points (r, z) along which axial nodal circles are counted (2, nl), or None.
        rim_region: (r_min) the rim is r >= r_min for the family split (default: everything).
    """

    points: np.ndarray
    cells: np.ndarray
    youngs_modulus_pa: float
    poisson_ratio: float
    density_kg_per_m3: float
    clamp_radius_m: float | None
    contact_rz_m: tuple[float, float]
    web_line_m: np.ndarray | None = None
    rim_min_radius_m: float = 0.0
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    @cached_property
    def basis(self) -> Any:
        """The scalar quadratic basis (one per displacement component)."""
        skfem = require("skfem", extra="wfe", feature="railbeam.noise.wheel_fe")
        mesh = skfem.MeshQuad1(np.asarray(self.points, float), np.asarray(self.cells, np.int64))
        return skfem.Basis(mesh, skfem.ElementQuad2(), intorder=4)

    @property
    def n_scalar(self) -> int:
        """Scalar DOFs per component."""
        return int(self.basis.N)

    @cached_property
    def _matrices(self) -> tuple[sp.csr_matrix, sp.csr_matrix, sp.csr_matrix, sp.csr_matrix]:
        """(K0, K1, K2, M) with K(n) = K0 + n K1 + n^2 K2, DOFs [U_r, U_t, U_z]."""
        skfem = require("skfem", extra="wfe", feature="railbeam.noise.wheel_fe")
        e, nu = self.youngs_modulus_pa, self.poisson_ratio
        lam, mu = e * nu / ((1 + nu) * (1 - 2 * nu)), e / (2 * (1 + nu))
        b = self.basis

        def k_of(n: float) -> sp.csr_matrix:
            blocks = [[None] * 3 for _ in range(3)]
            for i in range(3):
                for j in range(3):
                    def form(u: Any, v: Any, w: Any, i: int = i, j: int = j) -> Any:
                        r = w.x[0]
                        eu, ev = _strain_terms(j, u, r, n), _strain_terms(i, v, r, n)
                        tr = (eu[0] + eu[1] + eu[2]) * (ev[0] + ev[1] + ev[2])
                        nor = eu[0] * ev[0] + eu[1] * ev[1] + eu[2] * ev[2]
                        she = eu[3] * ev[3] + eu[4] * ev[4] + eu[5] * ev[5]
                        return (lam * tr + 2 * mu * nor + mu * she) * r
                    blocks[i][j] = skfem.asm(skfem.BilinearForm(form), b)
            return sp.bmat(blocks, format="csr")

        k0, kp, km = k_of(0.0), k_of(1.0), k_of(-1.0)
        rho = self.density_kg_per_m3
        m1 = skfem.asm(skfem.BilinearForm(lambda u, v, w: rho * u * v * w.x[0]), b)
        m = sp.block_diag([m1, m1, m1], format="csr")
        return k0, ((kp - km) / 2).tocsr(), ((kp + km) / 2 - k0).tocsr(), m

    def stiffness(self, n: int) -> sp.csr_matrix:
        """K(n) over all DOFs [U_r, U_t, U_z] (per unit theta weight)."""
        k0, k1, k2, _ = self._matrices
        return (k0 + n * k1 + n * n * k2).tocsr()

    @property
    def mass(self) -> sp.csr_matrix:
        """M over all DOFs (per unit theta weight)."""
        return self._matrices[3]

    @cached_property
    def free_dofs(self) -> np.ndarray:
        """DOFs not on the clamped edge."""
        ns = self.n_scalar
        if self.clamp_radius_m is None:
            return np.arange(3 * ns)
        cr = float(self.clamp_radius_m)
        d = self.basis.get_dofs(lambda x: np.isclose(x[0], cr, atol=1e-9)).all()
        clamped = np.concatenate([d, d + ns, d + 2 * ns])
        return np.setdiff1d(np.arange(3 * ns), clamped)

    def probe(self, rz: tuple[float, float] | np.ndarray) -> sp.csr_matrix:
        """Interpolation rows (npts, n_scalar) of the scalar field at points (2, npts) or (r, z).

        Points on the section's boundary (the contact on the tread) are inside: each point is
        located by :func:`locate_in_quads` (a tolerance of 1e-9 of the element), not by
        scikit-fem's finder, whose machine-epsilon test rejects a boundary point whenever the
        round-off of its barycentric coordinates falls below -eps.

        Raises:
            ValueError: a point outside the section, named with its (r, z).
        """
        p = np.asarray(rz, dtype=float).reshape(2, -1)
        b = self.basis
        cells = locate_in_quads(b.mesh.p, b.mesh.t, p)
        ref = b.mapping.invF(p[:, :, None], tind=cells)  # reference coordinates, clipped to [0, 1]
        phis = np.array([np.asarray(b.elem.gbasis(b.mapping, ref, k, tind=cells)[0])
                         for k in range(b.Nbfun)]).reshape(b.Nbfun, p.shape[1])
        rows = np.tile(np.arange(p.shape[1]), b.Nbfun)
        cols = b.element_dofs[:, cells]
        return sp.csr_matrix((phis.ravel(), (rows, cols.ravel())), shape=(p.shape[1], b.N))

    @cached_property
    def contact_rows(self) -> sp.csr_matrix:
        """(2, ndof): the radial and axial displacement at the contact."""
        row = self.probe(self.contact_rz_m)
        z = sp.csr_matrix(row.shape)
        return sp.vstack([sp.hstack([row, z, z]), sp.hstack([z, z, row])]).tocsr()

    def modes(self, n: int, f_max_hz: float, k_start: int = 16, dense: bool = False
              ) -> OrderModes:
        """The modes of order n below ``f_max_hz`` (shift-invert Lanczos at 0; grows k).

        Args:
            n: the order (>= 0).
            f_max_hz: the frequency limit [Hz].
            k_start: modes asked for first (doubled until one lies above the limit).
            dense: solve the dense generalised eigenproblem (all modes; the benchmark's
                baseline), also used when a quarter of all modes is asked for.

        Returns:
            :class:`OrderModes` (mass-normalised per unit theta weight, U^T M U = 1).
        """
        if int(n) != n or n < 0:
            raise ValueError(f"n must be an integer >= 0, got {n!r}")
        fmax = positive("f_max_hz", f_max_hz, bounds=(1.0, 1e8), unit="Hz")
        fd = self.free_dofs
        k = self.stiffness(int(n))[fd][:, fd].tocsc()
        m = self.mass[fd][:, fd].tocsc()
        # shift -(2 pi 1 Hz)^2: a free section (rigid-body modes) has a singular K
        sigma = 0.0 if self.clamp_radius_m is not None else -(2 * np.pi) ** 2
        lu = spla.splu((k - sigma * m).tocsc())
        op = spla.LinearOperator(k.shape, matvec=lu.solve, dtype=float)
        nk = min(k_start, fd.size // 4)
        while True:
            if dense or nk >= fd.size // 4:  # many modes of a small model: all of them
                vals, vecs = eigh(k.toarray(), m.toarray())
            else:
                vals, vecs = spla.eigsh(k, nk, m, sigma=sigma, which="LM", OPinv=op)
            order = np.argsort(vals)
            vals, vecs = vals[order], vecs[:, order]
            f = np.sqrt(np.maximum(vals, 0.0)) / (2 * np.pi)
            if f[-1] > fmax or vals.size == fd.size:
                break
            nk = 2 * nk
        keep = f <= fmax
        full = np.zeros((3 * self.n_scalar, int(keep.sum())))
        v = vecs[:, keep]
        v /= np.sqrt(np.einsum("ik,ik->k", v, m @ v))
        full[fd] = v
        return OrderModes(int(n), f[keep], full)

    def component_energies(self, shapes: np.ndarray) -> np.ndarray:
        """Kinetic-energy fractions (3, nm) of U_r, U_t, U_z over the rim (r >= rim_min)."""
        key = "rim_mass"
        if key not in self._cache:
            skfem = require("skfem", extra="wfe", feature="railbeam.noise.wheel_fe")
            rmin, rho = self.rim_min_radius_m, self.density_kg_per_m3
            self._cache[key] = skfem.asm(skfem.BilinearForm(
                lambda u, v, w: rho * u * v * w.x[0] * (w.x[0] >= rmin - 1e-12)), self.basis)
        mr, ns = self._cache[key], self.n_scalar
        parts = np.stack([np.einsum("ik,ik->k", shapes[c * ns:(c + 1) * ns],
                                    mr @ shapes[c * ns:(c + 1) * ns]) for c in range(3)])
        return np.asarray(parts / np.maximum(parts.sum(axis=0), 1e-300))

    def nodal_circles(self, shapes: np.ndarray, threshold: float = 0.05) -> np.ndarray:
        """Sign changes of U_z along the web line (nm,) (-1 without a web line)."""
        if self.web_line_m is None:
            return np.full(shapes.shape[1], -1)
        ns = self.n_scalar
        uz = self.probe(self.web_line_m) @ shapes[2 * ns:]  # (nl, nm)
        out = np.zeros(shapes.shape[1], dtype=int)
        for k in range(shapes.shape[1]):
            col = uz[:, k]
            big = col[np.abs(col) > threshold * np.abs(col).max()]
            out[k] = int(np.count_nonzero(np.diff(np.sign(big)) != 0))
        return out


def locate_in_quads(points: np.ndarray, quads: np.ndarray, xy: np.ndarray,
                    tol: float = 1e-9) -> np.ndarray:
    """The quadrilateral holding each point, its boundary included (npts,).

    Each convex quad (corners 0, 1, 2, 3 counter-clockwise) is split into the triangles
    (0, 1, 3) and (1, 2, 3), which cover the same polygon (a bilinear quad has straight edges);
    a point belongs to the triangle whose smallest barycentric coordinate is the largest, and
    is inside when that coordinate is >= -tol (a fraction of the element). Vectorised over
    points x triangles.

    Args:
        points: mesh nodes (2, np) [m].
        quads: quadrilaterals (4, ne).
        xy: points to locate (2, npts) [m].
        tol: tolerance on the barycentric coordinates.

    Returns:
        Quad indices (npts,).

    Raises:
        ValueError: a point outside the mesh (its coordinates named).

    Example:
        >>> p = np.array([[0.0, 1.0, 1.0, 0.0, 2.0, 2.0], [0.0, 0.0, 1.0, 1.0, 0.0, 1.0]])
        >>> q = np.array([[0, 1], [1, 4], [2, 5], [3, 2]])
        >>> locate_in_quads(p, q, np.array([[2.0, 1.5, 0.5], [0.5, 0.0, 1.0]])).tolist()  # edges
        [1, 1, 0]
    """
    p, t = np.asarray(points, float), np.asarray(quads)
    x = np.asarray(xy, dtype=float).reshape(2, -1)
    tri = np.hstack([t[[0, 1, 3]], t[[1, 2, 3]]])  # (3, 2 ne)
    a, b, c = p[:, tri[0]], p[:, tri[1]], p[:, tri[2]]  # (2, nt)
    det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])  # (nt,)
    dx, dy = x[0][:, None] - a[0], x[1][:, None] - a[1]  # (npts, nt)
    l1 = (dx * (c[1] - a[1]) - dy * (c[0] - a[0])) / det
    l2 = ((b[0] - a[0]) * dy - (b[1] - a[1]) * dx) / det
    worst = np.minimum(np.minimum(l1, l2), 1 - l1 - l2)
    best = np.argmax(worst, axis=1)
    bad = worst[np.arange(x.shape[1]), best] < -tol
    if np.any(bad):
        r, z = x[:, np.flatnonzero(bad)[0]]
        raise ValueError(f"the point (r, z) = ({1e3 * r:.6g}, {1e3 * z:.6g}) mm lies outside "
                         f"the section's mesh ({int(bad.sum())} of {x.shape[1]} points outside)")
    return np.asarray(best % t.shape[1])


def classify(model: AxisymmetricModel, om: OrderModes) -> tuple[list[str], np.ndarray]:
    """Families (nm,) and axial nodal circles (nm,; -1 for non-axial modes) of an order's modes."""
    e = model.component_energies(om.shapes)
    inplane = e[0] + e[1]
    fam = ["axial" if ez >= inplane_k else
           ("circumferential" if et >= 0.75 * inplane_k else "radial")
           for ez, et, inplane_k in zip(e[2], e[1], inplane, strict=True)]
    circles = model.nodal_circles(om.shapes)
    circles = np.where(np.array([f == "axial" for f in fam]), circles, -1)
    return fam, circles


def wheel_model(geometry: WheelGeometry | None = None, element_size_m: float = 0.008
                ) -> AxisymmetricModel:
    """The axisymmetric FE model of a wheel (default: ``data/wheel_920_straight.toml``).

    The web line for the nodal circles runs along the web's centreline from the hub to the
    tread (a nodal circle can sit in the rim, which then rotates about it).
    """
    g = load_wheel_geometry() if geometry is None else geometry
    pts, cells = g.mesh(element_size_m)
    web = np.asarray(g.web_centreline_m, dtype=float)
    line = np.vstack([web, [[g.tread_radius_m, web[-1, 1]]]])
    s = np.linspace(0, 1, 60)
    seg = np.cumsum(np.r_[0, np.linalg.norm(np.diff(line, axis=0), axis=1)])
    pos = s * seg[-1]
    rr = np.interp(pos, seg, line[:, 0])
    zz = np.interp(pos, seg, line[:, 1])
    sel = rr > g.hub_outer_radius_m + 0.005
    return AxisymmetricModel(pts, cells, g.youngs_modulus_pa, g.poisson_ratio,
                             g.density_kg_per_m3, g.bore_radius_m,
                             (g.contact_radius_m, g.contact_z_m),
                             np.vstack([rr[sel], zz[sel]]))


def order_static_response(model: AxisymmetricModel, n: int) -> np.ndarray:
    """(2, 2) static contact compliance of order n [m/N]: e^T K_n^-1 e / c_n (radial, axial)."""
    fd = model.free_dofs
    k = model.stiffness(n)[fd][:, fd].tocsc()
    e = model.contact_rows[:, fd].toarray().T
    return np.asarray(e.T @ spla.splu(k).solve(e) / theta_weight(n))


def order_harmonic_response(model: AxisymmetricModel, n: int, freq_hz: np.ndarray,
                            loss_factor: float = 0.0) -> np.ndarray:
    """(nf, 2, 2) contact receptance of order n by a direct solve of (K (1 + i eta) - w^2 M)."""
    fd = model.free_dofs
    k = model.stiffness(n)[fd][:, fd]
    m = model.mass[fd][:, fd]
    e = model.contact_rows[:, fd].toarray().T
    out = []
    for f in np.atleast_1d(np.asarray(freq_hz, dtype=float)):
        a = (k * (1 + 1j * loss_factor) - (2 * np.pi * f) ** 2 * m).tocsc()
        out.append(e.T @ spla.splu(a).solve(e.astype(complex)) / theta_weight(n))
    return np.asarray(out)
