"""The FE wheel's mesh and probes over a grid of web thicknesses and element sizes.

The contact point lies on the tread, i.e. on the section's boundary; scikit-fem's element finder
accepts a point only if its barycentric coordinates are >= -machine epsilon, so whether the
contact (and the web line's end on the tread) was "inside" depended on the round-off of the
element it fell on: "Point is outside of the mesh" for about a third of the (thickness, element
size) pairs. The probes now locate points with a tolerance (``locate_in_quads``). Checked here
for the whole class of inputs, cheaply (meshing and probing only, no eigen-solve):

* every (web 15..45 mm) x (element 4..12 mm) mesh is conforming: the length of its boundary
  edges equals the section's perimeter written out from the dimensions (a hanging node or a
  gap at a block seam would add interior edges to the boundary);
* the probe rows interpolate the coordinate fields r and z exactly at the contact and along the
  web line (quadratic elements reproduce linear fields: an independent value, the point itself);
* genuinely invalid dimensions raise a ValueError naming the dimension.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("skfem")

from railbeam.noise.wheel_fe import locate_in_quads, wheel_model  # noqa: E402
from railbeam.noise.wheel_geometry import WheelGeometry, load_wheel_geometry  # noqa: E402

THICKNESSES_MM = (15.0, 18.0, 20.0, 22.0, 25.0, 28.0, 30.0, 32.0, 35.0, 38.0, 40.0, 45.0)
SIZES_MM = (4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0)


def _perimeter_m(g: WheelGeometry) -> float:
    """The section's outline length from its dimensions (straight web, trapezoidal flange)."""
    web = np.asarray(g.web_centreline_m)
    t = g.web_thickness_m
    hub_len = g.hub_z_m[1] - g.hub_z_m[0]
    rim_len = g.rim_z_m[1] - g.rim_z_m[0]
    web_len = float(np.sum(np.linalg.norm(np.diff(web, axis=0), axis=1)))
    (b0, b1), (t0, t1) = g.flange_base_z_m, g.flange_tip_z_m
    dr = g.flange_tip_radius_m - g.tread_radius_m
    return (hub_len                                        # the bore
            + 2 * (g.hub_outer_radius_m - g.bore_radius_m)  # the hub's end faces
            + (hub_len - t)                                # the hub's outer faces beside the web
            + 2 * web_len                                  # the web's two faces
            + (rim_len - t)                                # the rim's underside beside the web
            + 2 * (g.tread_radius_m - g.rim_inner_radius_m)  # the rim's two faces
            + np.hypot(dr, t0 - b0) + (t1 - t0) + np.hypot(dr, b1 - t1)  # the flange
            + (g.rim_z_m[1] - b1))                         # the tread beside the flange


@pytest.mark.parametrize("thickness_mm", THICKNESSES_MM)
def test_mesh_and_probes_over_element_sizes(thickness_mm: float) -> None:
    g = dataclasses.replace(load_wheel_geometry(), web_thickness_m=thickness_mm / 1e3)
    for size_mm in SIZES_MM:
        model = wheel_model(g, size_mm * 1e-3)
        mesh = model.basis.mesh
        bf = mesh.boundary_facets()
        length = np.linalg.norm(np.diff(mesh.p[:, mesh.facets[:, bf]], axis=1), axis=0).sum()
        assert length == pytest.approx(_perimeter_m(g), rel=1e-9), (thickness_mm, size_mm)
        pts = np.hstack([np.reshape(model.contact_rz_m, (2, 1)), model.web_line_m])
        rows = model.probe(pts)  # raised "Point is outside of the mesh" before the fix
        x = model.basis.doflocs  # (2, n_scalar): the coordinate fields at the DOFs
        np.testing.assert_allclose(rows @ x[0], pts[0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(rows @ x[1], pts[1], rtol=0, atol=1e-12)
        assert model.contact_rows.shape == (2, 3 * model.n_scalar)


def test_locate_in_quads_refuses_a_point_outside() -> None:
    g = load_wheel_geometry()
    pts, cells = g.mesh(0.01)
    # just off the tread (1 um outside) and in the hole between the web and the flange side
    for r, z in ((g.tread_radius_m + 1e-6, g.contact_z_m), (0.3, 0.01)):
        with pytest.raises(ValueError, match="outside the section"):
            locate_in_quads(pts, cells, np.array([[r], [z]]))
    model = wheel_model(g, 0.01)
    with pytest.raises(ValueError, match=r"\(r, z\)"):
        model.probe((0.3, 0.01))


def test_invalid_dimensions_are_named() -> None:
    g = load_wheel_geometry()
    # a 70 mm web reaches the flange's base (32.5 mm) at the rim: its back face is at 32.5 mm
    with pytest.raises(ValueError, match="web_thickness_m.*flange_base_z_m"):
        dataclasses.replace(g, web_thickness_m=0.070)
    # a web thicker than the rim is wide
    with pytest.raises(ValueError, match="web_thickness_m"):
        dataclasses.replace(g, web_thickness_m=0.150)
    with pytest.raises(ValueError, match="flange_tip_z_m"):
        dataclasses.replace(g, flange_tip_z_m=(-5.0e-3, 40.0e-3))
    with pytest.raises(ValueError, match="element_size_m"):
        wheel_model(g, -0.01)
    # the widest valid web (69 mm) still meshes and probes
    m = wheel_model(dataclasses.replace(g, web_thickness_m=0.069), 0.008)
    assert m.contact_rows.nnz > 0
