"""The axisymmetric FE wheel against independent results.

* a thin flat annular disc (inner edge clamped, outer edge free) against the exact Kirchhoff
  plate solution (the 4 x 4 Bessel-function determinant, solved here) and the tabulated frequency
  parameters of Blevins (1979), "Formulas for Natural Frequency and Mode Shape", annular plate
  clamped inside / free outside, b/a = 0.5, nu = 0.3 (as quoted in the test file
  tests/annulus-modal.fee of the FeenoX project, github.com/seamplex/feenox): lambda^2 = 13.0,
  13.3, 14.7, 18.5 for n = 0, 1, 2, 3 (Leissa 1969, NASA SP-160, section 2.3, gives the same
  problem);
* the wheel in 3D (a solid quarter wheel of 27-node hexahedra, plain Cartesian elasticity) on the
  same section mesh: frequencies (both parities) and the static response to a cos(n theta) line
  load (the absolute compliance, the theta weights included);
* the modal sum of the receptance against a direct solve of (K - w^2 M) per order;
* the cached mode table against a fresh solve; the stored 3D results against the model.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from scipy.optimize import brentq
from scipy.special import ivp, jvp, kvp, yvp

pytest.importorskip("skfem")

from railbeam.noise.wheel_fe import (  # noqa: E402
    AxisymmetricModel,
    classify,
    order_harmonic_response,
    order_static_response,
    theta_weight,
    wheel_model,
)
from railbeam.noise.wheel_fe3d import (  # noqa: E402
    DATA_FILE as FE3D_FILE,
)
from railbeam.noise.wheel_fe3d import (  # noqa: E402
    REFERENCE_ELEMENT_SIZE_M,
    axisymmetric_parity_frequencies,
    compare,
    quarter_wheel_frequencies,
    quarter_wheel_line_load,
)
from railbeam.noise.wheel_fe_modes import FEWheel, read_modes, solve_wheel_modes  # noqa: E402
from railbeam.noise.wheel_geometry import annulus_section  # noqa: E402

E, NU, RHO = 2.1e11, 0.3, 7850.0


# -- (b) the thin annular disc --------------------------------------------------------------------

def _kirchhoff_det(lam: float, n: int, beta: float, nu: float) -> float:
    """det of the clamped (r = beta) / free (r = 1) conditions on J, Y, I, K (outer radius 1)."""
    cols = []
    for f in (jvp, yvp, ivp, kvp):
        w0, w1 = f(n, lam * beta, 0), lam * f(n, lam * beta, 1)
        w, d1, d2, d3 = (lam**k * f(n, lam, k) for k in range(4))
        moment = d2 + nu * (d1 - n * n * w)
        shear = d3 + d2 - d1 - n * n * d1 + 2 * n * n * w - (1 - nu) * n * n * (d1 - w)
        cols.append([w0, w1, moment, shear])
    a = np.array(cols).T
    return float(np.linalg.det(a / np.abs(a).max(axis=0)))


def _kirchhoff_first_root(n: int, beta: float, nu: float) -> float:
    """The lowest lambda^2 = w a^2 sqrt(rho h / D) of the clamped-free annulus (a = 1)."""
    xs = np.linspace(1.0, 8.0, 300)
    d = np.array([_kirchhoff_det(x, n, beta, nu) for x in xs])
    for i in np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:])):
        r = brentq(_kirchhoff_det, xs[i], xs[i + 1], args=(n, beta, nu))
        if abs(_kirchhoff_det(r, n, beta, nu)) < 1e-8:
            return float(r**2)
    raise AssertionError("no root")


BLEVINS_B_OVER_A_05 = {0: 13.0, 1: 13.3, 2: 14.7, 3: 18.5}


def test_the_exact_plate_solution_reproduces_the_published_table() -> None:
    for n, tab in BLEVINS_B_OVER_A_05.items():
        # the table has three significant figures (the last one possibly truncated)
        assert abs(_kirchhoff_first_root(n, 0.5, NU) - tab) < 0.07


def test_thin_annular_disc_against_the_kirchhoff_plate() -> None:
    a, b, h = 0.5, 0.25, 0.005  # h / a = 0.01: thin
    pts, cells = annulus_section(b, a, h, 0.0125, through_thickness=2)
    model = AxisymmetricModel(pts, cells, E, NU, RHO, b, (a, h))
    d = E * h**3 / (12 * (1 - NU**2))
    for n in range(4):
        om = model.modes(n, 2000.0, k_start=3)
        fam, _ = classify(model, om)
        assert fam[0] == "axial"
        lam2 = 2 * np.pi * om.freq_hz[0] * a**2 / np.sqrt(d / (RHO * h))
        assert lam2 == pytest.approx(_kirchhoff_first_root(n, 0.5, NU), rel=4e-3)


# -- (a) the 3D quarter wheel ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def coarse() -> AxisymmetricModel:
    return wheel_model(None, 0.05)


@pytest.mark.parametrize("case", ["SS", "SA"])
def test_coarse_3d_quarter_wheel_frequencies(coarse: AxisymmetricModel, case: str) -> None:
    # 4 layers of quadratic hexahedra over 90 degrees: fine enough for the lowest orders
    f3 = quarter_wheel_frequencies(coarse, 4, case, 4)
    fa = axisymmetric_parity_frequencies(coarse, case, 4)
    assert f3 == pytest.approx(fa, rel=0.01)


def test_static_line_load_compliance_against_3d(coarse: AxisymmetricModel) -> None:
    # U = K_n^-1 e for a cos(n theta) radial line load of 1 N/rad: the absolute compliance
    x = coarse.basis.doflocs
    tread = np.flatnonzero(np.isclose(x[0], 0.46))
    j = tread[np.argmin(np.abs(x[1, tread] - 0.07))]
    ns, fd = coarse.n_scalar, coarse.free_dofs
    u3 = quarter_wheel_line_load(coarse, 4, 2, (x[0, j], x[1, j]))
    e = np.zeros(3 * ns)
    e[j] = 1.0
    u = np.zeros(3 * ns)
    u[fd] = spla.splu(coarse.stiffness(2)[fd][:, fd].tocsc()).solve(e[fd])
    assert u3[0] == pytest.approx(u[j], rel=0.01)
    assert u3[1] == pytest.approx(u[2 * ns + j], rel=0.05, abs=0.02 * abs(u[j]))


def _stored_3d() -> dict[str, np.ndarray]:
    rows = list(csv.DictReader(line for line in FE3D_FILE.read_text().splitlines()
                               if not line.startswith("#")))
    out: dict[str, np.ndarray] = {}
    for case in ("SS", "SA"):
        out[case] = np.array([float(r["frequency_3d_hz"]) for r in rows if r["case"] == case])
    return out


def test_stored_3d_result_against_the_axisymmetric_model() -> None:
    # the stored 3D quarter wheel (python -m railbeam.noise.wheel_fe3d) against a fresh
    # axisymmetric solve on the same section mesh: the first 2 x 10 modes within 1 %
    stored = _stored_3d()
    model = wheel_model(None, REFERENCE_ELEMENT_SIZE_M)
    for case, f3 in stored.items():
        assert f3.size >= 6
        fa = axisymmetric_parity_frequencies(model, case, f3.size)
        assert np.max(np.abs(f3 / fa - 1)) < 0.01


@pytest.mark.slow
def test_full_3d_recompute_equals_the_stored_result() -> None:
    stored = _stored_3d()
    res = compare(n_modes=stored["SS"].size)
    for case in ("SS", "SA"):
        assert res[case + "_3d"] == pytest.approx(stored[case], rel=1e-6)


# -- (c) receptance: modal sum against direct solves ----------------------------------------------

def test_modal_sum_equals_the_direct_solve_per_order() -> None:
    model = wheel_model(None, 0.05)
    nmax = 3
    table = solve_wheel_modes(f_max_hz=2e6, element_size_m=0.05, n_max=nmax,
                              damping=lambda n, fam: np.zeros(len(fam)))
    wheel = FEWheel(table, rigid_body=False)
    f = np.array([1.0, 250.0, 700.0, 1300.0])
    direct = sum(order_harmonic_response(model, n, f) for n in range(nmax + 1))
    modal = wheel.receptance_matrix(f)
    np.testing.assert_allclose(modal.real, direct.real, rtol=2e-3, atol=1e-3 * np.abs(
        direct[0]).max())
    static = sum(order_static_response(model, n) for n in range(nmax + 1))
    np.testing.assert_allclose(modal[0].real, static, rtol=2e-3, atol=1e-3 * np.abs(static).max())


def test_order_zero_and_two_receptance_at_low_frequency_is_the_static_compliance() -> None:
    model = wheel_model(None, 0.05)
    for n in (0, 2):
        # 0.05 Hz: (f / f_1)^2 < 1e-7 for the lowest mode (111 Hz)
        h = order_harmonic_response(model, n, np.array([0.05]))[0]
        np.testing.assert_allclose(h.real, order_static_response(model, n), rtol=1e-6)
        # the point force of 1 N loads order n with 1 / c_n
        assert theta_weight(n) == pytest.approx(2 * np.pi if n == 0 else np.pi)


# -- the cache ------------------------------------------------------------------------------------

def test_the_cached_table_equals_a_fresh_solve() -> None:
    cached = read_modes()
    fresh = solve_wheel_modes()
    assert fresh.family == cached.family
    np.testing.assert_array_equal(fresh.n, cached.n)
    np.testing.assert_allclose(fresh.freq_hz, cached.freq_hz, rtol=1e-6)
    for a, b in ((fresh.phi_radial, cached.phi_radial), (fresh.phi_axial, cached.phi_axial)):
        np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-6 * np.abs(b).max())
    np.testing.assert_allclose(fresh.msq_axial_faces, cached.msq_axial_faces, rtol=1e-4,
                               atol=1e-9)


# -- the wheel for the chain ----------------------------------------------------------------------

def test_fe_wheel_peak_is_the_single_mode_closed_form() -> None:
    # at w = w_k a viscously damped mode gives phi^2 / (2 i zeta w_k^2); the n = 3 axial mode
    # (zeta = 1e-4) dominates every other term there by orders of magnitude
    wheel = FEWheel(rigid_body=False)
    t = wheel.table
    k = int(np.flatnonzero((t.n == 3) & (t.nodal_circles == 0))[0])
    wk = 2 * np.pi * t.freq_hz[k]
    h = wheel.receptance_matrix(np.array([t.freq_hz[k]]))[0]
    phi = np.array([t.phi_radial[k], t.phi_axial[k]])
    closed = np.outer(phi, phi) / (2j * t.damping_ratio[k] * wk**2)
    assert h[1, 1] == pytest.approx(closed[1, 1], rel=0.02)
    assert h[0, 1] == pytest.approx(h[1, 0])  # reciprocity
    assert t.modal_mass_axial_kg[k] == pytest.approx(1 / t.phi_axial[k] ** 2)


def test_fe_wheel_rigid_line_and_contact() -> None:
    from railbeam.noise.interaction import Contact

    wheel = FEWheel(mass_kg=600.0)
    f = np.array([2.0, 5.0])
    assert wheel.receptance(f) == pytest.approx(-1 / (600.0 * (2 * np.pi * f) ** 2), rel=1e-3)
    c = Contact(modal_wheel=wheel)
    ff = np.linspace(100.0, 5000.0, 50)
    np.testing.assert_allclose(c.wheel_receptance(ff), wheel.receptance(ff))
    assert np.all(c.wheel_power(ff, np.ones(ff.size)) >= 0)
    with pytest.raises(ValueError, match="freq_hz"):
        wheel.receptance(np.array([0.0, 10.0]))
    with pytest.raises(ValueError, match="mass_kg"):
        FEWheel(mass_kg=-1.0)


def test_families_of_the_cached_wheel() -> None:
    t = read_modes()
    # every order n = 2..6 has an axial mode with 0 and with 1 nodal circle and a radial mode
    for n in range(2, 7):
        assert np.isfinite(t.first(n, "axial", 0)) and np.isfinite(t.first(n, "axial", 1))
        assert np.isfinite(t.first(n, "radial"))
        assert t.first(n, "axial", 0) < t.first(n, "axial", 1)
    # the axial 0-circle frequencies rise with n from n = 1 on (the classic wheel sequence)
    a0 = [t.first(n, "axial", 0) for n in range(1, 8)]
    assert np.all(np.diff(a0) > 0)
    assert t.first(0, "circumferential") == pytest.approx(t.freq_hz[(t.n == 0) & np.array(
        [f == "circumferential" for f in t.family])].min())


def test_default_mesh_is_converged_to_half_a_percent() -> None:
    # the default 8 mm elements against 4 mm ones (the sharp web-rim / web-hub corners, no
    # fillets, make this the slowest-converging part): the lowest modes of n = 0 and n = 2
    fine, default = wheel_model(None, 0.004), wheel_model(None, 0.008)
    for n in (0, 2):
        a = default.modes(n, 2000.0, k_start=4).freq_hz[:3]
        b = fine.modes(n, 2000.0, k_start=4).freq_hz[:3]
        assert a == pytest.approx(b, rel=5e-3)


def test_bad_geometry_is_refused_with_the_parameter_named() -> None:
    from dataclasses import replace

    from railbeam.noise.wheel_geometry import load_wheel_geometry

    g = load_wheel_geometry()
    with pytest.raises(ValueError, match="web_thickness_m"):
        replace(g, web_thickness_m=-0.01)
    with pytest.raises(ValueError, match="radii must increase"):
        replace(g, hub_outer_radius_m=0.5)
    with pytest.raises(ValueError, match="contact"):
        replace(g, contact_z_m=0.2)
    with pytest.raises(ValueError, match="element_size_m"):
        g.mesh(0.0)
    assert g.contact_offset_from_web_m == pytest.approx(0.0025)


def test_fe_wheel_as_wheel_modes_keeps_the_receptance_and_the_surface_integral() -> None:
    """The per-mode interface of the FE wheel: the same 2 x 2 receptance (one modal sum,
    tests/validation/test_wheel_receptance.py) and S * s = the FE's integral of the
    mean-square normal displacement over the faces."""
    from railbeam.noise.wheel_radiation import WheelRadiator

    fe = FEWheel()
    wm = fe.wheel_modes()
    t = fe.table
    assert wm.size == int(np.sum((t.phi_radial != 0) | (t.phi_axial != 0)))
    assert set(wm.family) <= {"axial-0", "axial-1", "axial-2", "radial", "circumferential"}
    f = np.array([90.0, 700.0, 2100.0, 4000.0])  # between the modes
    a = fe.receptance_matrix(f)
    b = wm.receptance_matrix(f)
    np.testing.assert_allclose(np.abs(b), np.abs(a), rtol=2e-3, atol=1e-15)
    rad = WheelRadiator()
    i = int(np.argmin(np.abs(t.freq_hz - wm.freq_hz[0])))
    area_fe = t.areas_m2[0] if wm.family[0].startswith("axial") else t.areas_m2[1]
    msq = t.msq_axial_faces[i] if wm.family[0].startswith("axial") else t.msq_radial_faces[i]
    assert rad.area_m2(wm.family[0]) * wm.velocity_ratios()[0] == pytest.approx(msq * area_fe)
