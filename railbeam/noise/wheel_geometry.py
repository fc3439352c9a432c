"""The cross-section of an axisymmetric wheel: its dimensions (a TOML file) and its quad mesh.

The section lies in the (r, z) half-plane (r radial from the axle axis, z axial). A wheel is
built from quadrilateral blocks -- the hub, the web (one block per segment of its centreline,
thickness measured along z), the rim and the flange -- each meshed by a bilinear map into a
structured grid of straight-edged quadrilaterals of side at most ``element_size_m``. The blocks
are split where they meet (the rim and hub at the web's faces, the rim at the flange's base) so
that neighbouring blocks share their edges' nodes; shared nodes are merged. The default wheel is
``data/wheel_920_straight.toml`` (its provenance and every dimension are stated there).

Example:
    >>> g = load_wheel_geometry()
    >>> round(g.tread_radius_m, 3), round(g.contact_z_m, 3)
    (0.46, 0.07)
    >>> pts, cells = annulus_section(0.1, 0.2, 0.01, element_size_m=0.02)
    >>> pts.shape[1], cells.shape[1]
    (12, 5)
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railbeam._data import data_file
from railbeam._validate import load_toml, positive

__all__ = ["DEFAULT_WHEEL", "WheelGeometry", "annulus_section", "load_wheel_geometry",
           "mesh_blocks"]

DEFAULT_WHEEL = "wheel_920_straight.toml"

#: a block: corners P00, P10, P11, P01 (counter-clockwise in the (r, z) plane) [m]
Block = tuple[tuple[float, float], tuple[float, float], tuple[float, float], tuple[float, float]]


@dataclass(frozen=True)
class WheelGeometry:
    """A wheel cross-section (SI units: metres, Pa, kg/m^3); see ``data/wheel_920_straight.toml``.

    Attributes:
        name: label.
        youngs_modulus_pa, poisson_ratio, density_kg_per_m3: the steel.
        bore_radius_m, hub_outer_radius_m, hub_z_m: the hub (its bore is clamped).
        web_centreline_m: (r, z) points of the web's centreline from the hub to the rim.
        web_thickness_m: the web's thickness along z.
        rim_inner_radius_m, tread_radius_m, rim_z_m: the rim (tread a cylinder).
        flange_base_z_m, flange_tip_radius_m, flange_tip_z_m: the trapezoidal flange.
        contact_radius_m, contact_z_m: the contact point (the nominal rolling circle).
    """

    name: str
    youngs_modulus_pa: float
    poisson_ratio: float
    density_kg_per_m3: float
    bore_radius_m: float
    hub_outer_radius_m: float
    hub_z_m: tuple[float, float]
    web_centreline_m: tuple[tuple[float, float], ...]
    web_thickness_m: float
    rim_inner_radius_m: float
    tread_radius_m: float
    rim_z_m: tuple[float, float]
    flange_base_z_m: tuple[float, float]
    flange_tip_radius_m: float
    flange_tip_z_m: tuple[float, float]
    contact_radius_m: float
    contact_z_m: float

    def __post_init__(self) -> None:
        """Check the dimensions; a bad value raises an error naming it."""
        positive("youngs_modulus_pa", self.youngs_modulus_pa, bounds=(1e9, 1e12), unit="Pa")
        positive("density_kg_per_m3", self.density_kg_per_m3, bounds=(100.0, 3e4), unit="kg/m^3")
        if not 0.0 <= self.poisson_ratio < 0.5:
            raise ValueError(f"poisson_ratio must lie in [0, 0.5), got {self.poisson_ratio!r}")
        positive("bore_radius_m", self.bore_radius_m, bounds=(1e-3, 1.0), unit="m")
        positive("web_thickness_m", self.web_thickness_m, bounds=(1e-3, 0.2), unit="m")
        radii = (self.bore_radius_m, self.hub_outer_radius_m, self.rim_inner_radius_m,
                 self.tread_radius_m, self.flange_tip_radius_m)
        if not all(a < b for a, b in zip(radii[:-1], radii[1:], strict=True)):
            raise ValueError("the radii must increase: bore_radius_m < hub_outer_radius_m < "
                             f"rim_inner_radius_m < tread_radius_m < flange_tip_radius_m, got "
                             f"{radii}")
        for name in ("hub_z_m", "rim_z_m", "flange_base_z_m", "flange_tip_z_m"):
            lo, hi = getattr(self, name)
            if not lo < hi:
                raise ValueError(f"{name} must be an increasing (lo, hi) pair, got {(lo, hi)}")
        web = np.asarray(self.web_centreline_m, dtype=float)
        if (web.ndim != 2 or web.shape[1] != 2 or web.shape[0] < 2
                or np.any(np.diff(web[:, 0]) <= 0)):
            raise ValueError("web_centreline_m must be >= 2 (r, z) points with increasing r")
        if not (np.isclose(web[0, 0], self.hub_outer_radius_m)
                and np.isclose(web[-1, 0], self.rim_inner_radius_m)):
            raise ValueError("web_centreline_m must run from hub_outer_radius_m to "
                             f"rim_inner_radius_m, got r = {web[0, 0]} ... {web[-1, 0]}")
        t2 = self.web_thickness_m / 2
        for (lo, hi), (zc, name) in (((self.hub_z_m), (web[0, 1], "hub_z_m")),
                                     ((self.rim_z_m), (web[-1, 1], "rim_z_m"))):
            if not lo < zc - t2 < zc + t2 < hi:
                raise ValueError(
                    f"web_thickness_m = {self.web_thickness_m:.6g} m puts the web's faces at "
                    f"z = ({zc - t2:.6g}, {zc + t2:.6g}) m, which must lie strictly inside "
                    f"{name} = {(lo, hi)} (web_centreline_m z = {zc:.6g} m there)")
        b0, b1 = self.flange_base_z_m
        if not np.isclose(b0, self.rim_z_m[0]):
            raise ValueError("flange_base_z_m must start at the rim's back face rim_z_m[0] = "
                             f"{self.rim_z_m[0]}, got {self.flange_base_z_m}")
        if not b1 < web[-1, 1] - t2:
            raise ValueError(
                f"web_thickness_m = {self.web_thickness_m:.6g} m puts the web's back face at "
                f"z = {web[-1, 1] - t2:.6g} m at the rim, which must lie beyond the flange's "
                f"base flange_base_z_m[1] = {b1:.6g} m")
        t0, t1 = self.flange_tip_z_m
        if t1 - t0 > b1 - b0:
            # the flange block's divisions along z follow its longer side: a tip wider than the
            # base would put nodes on the rim's edge that the rim does not have (a hanging node)
            raise ValueError(f"flange_tip_z_m {self.flange_tip_z_m} must not be wider than the "
                             f"flange's base flange_base_z_m {self.flange_base_z_m}")
        if not (np.isclose(self.contact_radius_m, self.tread_radius_m)
                and b1 <= self.contact_z_m <= self.rim_z_m[1]):
            raise ValueError("the contact must lie on the tread (contact_radius_m = "
                             "tread_radius_m, contact_z_m between the flange and the field "
                             f"face), got {(self.contact_radius_m, self.contact_z_m)}")

    @property
    def contact_offset_from_web_m(self) -> float:
        """Axial offset of the contact from the web's centreline at the rim [m] (+ = field side)."""
        return float(self.contact_z_m - self.web_centreline_m[-1][1])

    def blocks(self) -> list[Block]:
        """The quadrilateral blocks of the section (corners counter-clockwise in (r, z)) [m]."""
        web = np.asarray(self.web_centreline_m, dtype=float)
        t2 = self.web_thickness_m / 2
        out: list[Block] = []
        # hub: split at the web's faces
        zh = [self.hub_z_m[0], web[0, 1] - t2, web[0, 1] + t2, self.hub_z_m[1]]
        ra, rb = self.bore_radius_m, self.hub_outer_radius_m
        out += [((ra, z0), (rb, z0), (rb, z1), (ra, z1))
                for z0, z1 in zip(zh[:-1], zh[1:], strict=True)]
        # web segments
        for (r0, z0), (r1, z1) in zip(web[:-1], web[1:], strict=True):
            out.append(((r0, z0 - t2), (r1, z1 - t2), (r1, z1 + t2), (r0, z0 + t2)))
        # rim: split at the flange's base and the web's faces
        zr = [self.rim_z_m[0], self.flange_base_z_m[1], web[-1, 1] - t2, web[-1, 1] + t2,
              self.rim_z_m[1]]
        ra, rb = self.rim_inner_radius_m, self.tread_radius_m
        out += [((ra, z0), (rb, z0), (rb, z1), (ra, z1))
                for z0, z1 in zip(zr[:-1], zr[1:], strict=True)]
        # flange
        rt, (b0, b1), (t0, t1) = self.flange_tip_radius_m, self.flange_base_z_m, self.flange_tip_z_m
        out.append(((rb, b0), (rt, t0), (rt, t1), (rb, b1)))
        return [tuple((float(p[0]), float(p[1])) for p in b) for b in out]  # type: ignore[misc]

    def mesh(self, element_size_m: float = 0.008) -> tuple[np.ndarray, np.ndarray]:
        """Points (2, np) [m] and quadrilaterals (4, ne) of the section (:func:`mesh_blocks`)."""
        return mesh_blocks(self.blocks(), element_size_m)


def load_wheel_geometry(path: str | Path | None = None) -> WheelGeometry:
    """Read a wheel's cross-section from a TOML file (default ``data/wheel_920_straight.toml``).

    Args:
        path: the file; None reads the default 920 mm straight-web wheel.

    Returns:
        :class:`WheelGeometry` (lengths converted from mm to m).
    """
    p = data_file(DEFAULT_WHEEL) if path is None else Path(path)
    d = load_toml(p, "wheel geometry")
    mm = 1e-3
    try:
        mat, hub, web, rim, fl, ct = (d[k] for k in ("material", "hub", "web", "rim", "flange",
                                                     "contact"))
        return WheelGeometry(
            name=str(d.get("name", p.stem)),
            youngs_modulus_pa=float(mat["youngs_modulus_pa"]),
            poisson_ratio=float(mat["poisson_ratio"]),
            density_kg_per_m3=float(mat["density_kg_per_m3"]),
            bore_radius_m=hub["bore_radius_mm"] * mm,
            hub_outer_radius_m=hub["outer_radius_mm"] * mm,
            hub_z_m=(hub["z_mm"][0] * mm, hub["z_mm"][1] * mm),
            web_centreline_m=tuple((a * mm, b * mm) for a, b in web["centreline_mm"]),
            web_thickness_m=web["thickness_mm"] * mm,
            rim_inner_radius_m=rim["inner_radius_mm"] * mm,
            tread_radius_m=rim["tread_radius_mm"] * mm,
            rim_z_m=(rim["z_mm"][0] * mm, rim["z_mm"][1] * mm),
            flange_base_z_m=(fl["base_z_mm"][0] * mm, fl["base_z_mm"][1] * mm),
            flange_tip_radius_m=fl["tip_radius_mm"] * mm,
            flange_tip_z_m=(fl["tip_z_mm"][0] * mm, fl["tip_z_mm"][1] * mm),
            contact_radius_m=ct["radius_mm"] * mm,
            contact_z_m=ct["z_mm"] * mm,
        )
    except KeyError as exc:
        raise ValueError(f"{p}: the wheel geometry lacks the key {exc.args[0]!r}") from exc


def mesh_blocks(blocks: list[Block], element_size_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Structured quad meshes of the blocks, merged into one conforming mesh.

    Each block (corners P00, P10, P11, P01) is divided into n_s x n_t quadrilaterals by its
    bilinear map, n_s = ceil(max(|P10 - P00|, |P11 - P01|) / h) and likewise n_t, so that two
    blocks sharing an edge of the same length put the same nodes on it.

    Args:
        blocks: the blocks [m].
        element_size_m: largest element side h [m].

    Returns:
        Points (2, np) and quadrilaterals (4, ne), counter-clockwise.

    Raises:
        ValueError: a non-positive element size or a block with a non-positive area.
    """
    h = positive("element_size_m", element_size_m, bounds=(1e-5, 1.0), unit="m")
    pts, cells, offset = [], [], 0
    for b in blocks:
        c = np.asarray(b, dtype=float)  # (4, 2)
        p00, p10, p11, p01 = c
        d1, d2 = p11 - p00, p01 - p10
        area2 = d1[0] * d2[1] - d1[1] * d2[0]
        if area2 <= 0:
            raise ValueError(f"block {b} is not counter-clockwise with a positive area")
        ns = int(np.ceil(max(np.linalg.norm(p10 - p00), np.linalg.norm(p11 - p01)) / h - 1e-9))
        nt = int(np.ceil(max(np.linalg.norm(p01 - p00), np.linalg.norm(p11 - p10)) / h - 1e-9))
        s, t = np.meshgrid(np.linspace(0, 1, ns + 1), np.linspace(0, 1, nt + 1), indexing="ij")
        s, t = s.ravel()[:, None], t.ravel()[:, None]
        xy = (1 - s) * (1 - t) * p00 + s * (1 - t) * p10 + s * t * p11 + (1 - s) * t * p01
        idx = np.arange((ns + 1) * (nt + 1)).reshape(ns + 1, nt + 1)
        q = np.vstack([idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(),
                       idx[:-1, 1:].ravel()])
        pts.append(xy)
        cells.append(q + offset)
        offset += xy.shape[0]
    allp = np.vstack(pts)
    key = np.round(allp / (h * 1e-6)).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return allp[first].T.copy(), inverse.ravel()[np.hstack(cells)]


def annulus_section(inner_radius_m: float, outer_radius_m: float, thickness_m: float,
                    element_size_m: float, through_thickness: int | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The section of a flat annular disc (r from inner to outer, z from 0 to the thickness).

    Args:
        inner_radius_m: the disc's inner radius [m].
        outer_radius_m: its outer radius [m].
        thickness_m: its thickness [m].
        element_size_m: largest element side along r [m].
        through_thickness: elements through the thickness (default: from the element size).

    Returns:
        Points (2, np) and quadrilaterals (4, ne).
    """
    a, b = positive("inner_radius_m", inner_radius_m), positive("outer_radius_m", outer_radius_m)
    h = positive("thickness_m", thickness_m)
    if not a < b:
        raise ValueError(f"inner_radius_m ({a}) must be < outer_radius_m ({b})")
    if through_thickness is None:
        return mesh_blocks([((a, 0.0), (b, 0.0), (b, h), (a, h))], element_size_m)
    # a thin disc: elements of size element_size_m along r, through_thickness layers along z
    hs = positive("element_size_m", element_size_m)
    ns = int(np.ceil((b - a) / hs - 1e-9))
    blocks: list[Block] = []
    zs = np.linspace(0.0, h, int(through_thickness) + 1)
    for z0, z1 in zip(zs[:-1], zs[1:], strict=True):
        blocks.append(((a, float(z0)), (b, float(z0)), (b, float(z1)), (a, float(z1))))
    return mesh_blocks(blocks, max((b - a) / ns, h) * (1 + 1e-9))
