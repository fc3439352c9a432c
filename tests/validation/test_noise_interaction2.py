"""The coupled vertical-lateral interaction against the scalar one and a direct solution.

References: eq. (N3)-(N5) of the scalar interaction (the lateral contact removed), an assembled
stiffness system of lumped rail and wheel models joined by contact springs (solved for all
displacements at once, no receptance formula), reciprocity of the rail's cross receptances, and
the Mindlin stiffness of the circular contact in closed form.
"""

from __future__ import annotations

import numpy as np
import pytest

from railbeam.noise.contact import STEEL_E, STEEL_NU, hertz_ellipse
from railbeam.noise.interaction import Contact, interaction, rail_receptances
from railbeam.noise.interaction2 import (
    contact_stiffness_matrix,
    coupled_interaction,
    lateral_contact_stiffness,
    rail_receptance_matrix,
)
from railbeam.noise.wheel import ModalWheel
from railbeam.noise.wheel_modes import WheelModes, from_modal_wheel
from railbeam.track.model import TrackModel, load_table3

F = np.array([250.0, 800.0, 1600.0, 3150.0])


@pytest.fixture(scope="module")
def track() -> TrackModel:
    return TrackModel(load_table3("beam"))


@pytest.fixture(scope="module")
def rail(track: TrackModel) -> tuple[np.ndarray, np.ndarray]:
    return rail_receptance_matrix(track, F, Contact())


def _wheel_with_axial_modes() -> WheelModes:
    # the ring wheel's radial modes plus three axial modes that also move radially (cross term)
    ring = from_modal_wheel()
    n = np.concatenate([ring.n, [0, 2, 3]])
    fam = ring.family + ("axial-0", "axial-0", "axial-1")
    return WheelModes(n, fam, np.concatenate([ring.freq_hz, [420.0, 1050.0, 2900.0]]),
                      np.concatenate([ring.mass_radial_kg, [400.0, 150.0, 90.0]]),
                      np.concatenate([ring.mass_axial_kg, [60.0, 35.0, 40.0]]),
                      np.concatenate([ring.cross_sign, [1.0, -1.0, 1.0]]), 1e-3)


def test_ring_wheel_modes_reproduce_the_modal_wheel_receptance() -> None:
    w = ModalWheel()
    a = from_modal_wheel(w).receptance_matrix(F)
    assert a[:, 0, 0] == pytest.approx(w.receptance(F), rel=1e-12)
    assert np.all(a[:, 0, 1] == 0)
    assert a[:, 1, 1] == pytest.approx(-1 / (600 * (2 * np.pi * F) ** 2))


def test_rail_matrix_holds_the_scalar_chains_receptances_and_is_reciprocal(
        track: TrackModel, rail: tuple) -> None:
    a, head = rail
    rr = rail_receptances(track, F, Contact())
    assert a[:, 0, 0] == pytest.approx(rr.vertical, rel=1e-10)
    assert head[:, 0] == pytest.approx(rr.lateral, rel=1e-10)
    # Maxwell-Betti: lateral response to a vertical force = vertical response to a lateral one
    assert a[:, 0, 1] == pytest.approx(a[:, 1, 0], rel=1e-8)


def test_without_lateral_contact_the_coupled_interaction_is_the_scalar_one(rail: tuple) -> None:
    a, head = rail
    c = hertz_ellipse(65e3)
    wheel = _wheel_with_axial_modes()
    aw = wheel.receptance_matrix(F)
    out = coupled_interaction(a, aw, contact_stiffness_matrix(c, "free"), F, head)
    ref = interaction(a[:, 0, 0], aw[:, 0, 0], np.full(F.size, 1 / c.stiffness_n_per_m), F,
                      head[:, 0])
    assert out.force[:, 1] == pytest.approx(np.zeros(F.size), abs=1e-20)
    assert out.rail_velocity[:, 0] == pytest.approx(ref.rail_vertical, rel=1e-10)
    assert out.wheel_velocity[:, 0] == pytest.approx(ref.wheel, rel=1e-10)
    assert out.rail_lateral_head == pytest.approx(ref.rail_lateral, rel=1e-10)


def _lumped(nd: int, seed: int, scale: float) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    m = np.diag(rng.uniform(5, 50, nd)) * scale
    q = rng.normal(size=(nd, nd))
    k = (q @ q.T + nd * np.eye(nd)) * 1e7 * scale
    return m, k


def test_receptance_formula_equals_the_assembled_system() -> None:
    # rail: 4 DOF (0, 1 the contact's vertical and lateral), wheel: 3 DOF (0, 1 at the contact)
    mr, kr = _lumped(4, 1, 1.0)
    mw, kw = _lumped(3, 2, 0.3)
    kc = np.diag([1.2e9, 0.9e9])
    eta = 0.05
    for f in F:
        w2 = (2 * np.pi * f) ** 2
        dr = kr * (1 + 1j * eta) - w2 * mr
        dw = kw * (1 + 1j * eta) - w2 * mw
        # assembled: [[D_R + K, -K], [-K, D_W + K]] u = [-K r e_v, +K r e_v] on the contact DOFs
        big = np.zeros((7, 7), complex)
        big[:4, :4], big[4:, 4:] = dr, dw
        ir, iw = [0, 1], [4, 5]
        big[np.ix_(ir, ir)] += kc
        big[np.ix_(iw, iw)] += kc
        big[np.ix_(ir, iw)] -= kc
        big[np.ix_(iw, ir)] -= kc
        rhs = np.zeros(7, complex)
        rhs[ir] = -kc[:, 0]
        rhs[iw] = kc[:, 0]
        u = np.linalg.solve(big, rhs)
        force = kc @ (u[iw] - u[ir] - np.array([1.0, 0.0]))
        ar = np.linalg.inv(dr)[np.ix_([0, 1], [0, 1])]
        aw = np.linalg.inv(dw)[np.ix_([0, 1], [0, 1])]
        out = coupled_interaction(ar[None], aw[None], kc, np.array([f]))
        assert out.force[0] == pytest.approx(force, rel=1e-9)
        assert out.rail_velocity[0] == pytest.approx(2j * np.pi * f * u[ir], rel=1e-9)
        assert out.wheel_velocity[0] == pytest.approx(2j * np.pi * f * u[iw], rel=1e-9)


def test_mindlin_stiffness_of_the_circle() -> None:
    c = hertz_ellipse(65e3, 0.46, 0.46)
    g = STEEL_E / (2 * (1 + STEEL_NU))
    assert lateral_contact_stiffness(c) == pytest.approx(4 * g * c.semi_axis_along_m / 1.7)
    assert lateral_contact_stiffness(c) / c.stiffness_n_per_m == pytest.approx(1.4 / 1.7)


def test_lateral_contact_force_and_axial_wheel_response_appear(rail: tuple) -> None:
    a, head = rail
    c = hertz_ellipse(65e3)
    wheel = _wheel_with_axial_modes()
    out = coupled_interaction(a, wheel.receptance_matrix(F), contact_stiffness_matrix(c), F, head)
    assert np.all(np.abs(out.force[:, 1]) > 0.01 * np.abs(out.force[:, 0]))
    assert np.all(np.abs(out.wheel_velocity[:, 1]) > 0)
    with pytest.raises(ValueError, match="lateral"):
        contact_stiffness_matrix(c, "stuck")
    with pytest.raises(ValueError, match="alpha_rail"):
        coupled_interaction(a[:2], wheel.receptance_matrix(F), np.eye(2), F)


def test_coupled_chain_without_lateral_contact_is_the_scalar_chain(track: TrackModel) -> None:
    from railbeam.core.decay import third_octave_bands
    from railbeam.noise.chain import track_response
    from railbeam.noise.coupled_chain import coupled_track_response

    bands = third_octave_bands(1000.0, 2000.0)
    ring = Contact(wheel="modal")  # the ring wheel: one modal sum in both chains
    scalar = track_response(track, ring, bands=bands, points_per_band=3,
                            wheel_points_per_band=60, interaction_model="vertical")
    coupled = coupled_track_response(track, ring, lateral="free", bands=bands,
                                     points_per_band=3, wheel_points_per_band=60)
    assert coupled.wheel_v2["radial"] == pytest.approx(scalar.wheel_v2_per_r2, rel=1e-9)
    assert np.all(coupled.force2["lateral"] == 0)
    mindlin = coupled_track_response(track, bands=bands, points_per_band=3,
                                     wheel_points_per_band=60)
    assert np.all(mindlin.force2["lateral"] > 0) and np.all(mindlin.wheel_v2["axial"] > 0)
    # the chain's default is the coupled contact: its wheel is the coupled chain's
    default = track_response(track, bands=bands, points_per_band=3, wheel_points_per_band=60)
    fe = coupled_track_response(track, bands=bands, points_per_band=3, wheel_points_per_band=60)
    assert default.wheel_power_per_r2 == pytest.approx(fe.wheel_power_per_r2, rel=1e-9)
    assert default.wheel_v2_per_r2 == pytest.approx(fe.wheel_v2["radial"], rel=1e-9)


def test_creep_lateral_contact_tends_to_mindlin_at_high_frequency_and_to_a_damper_below() -> None:
    c = hertz_ellipse(65e3)
    f = np.array([0.1, 1e6])
    k = contact_stiffness_matrix(c, "creep", f, 37.5)[:, 1, 1]
    g = STEEL_E / (2 * (1 + STEEL_NU))
    damper = g * c.semi_axis_along_m * c.semi_axis_across_m * 3.67 / 37.5
    assert k[1] == pytest.approx(lateral_contact_stiffness(c), rel=1e-3)
    assert k[0] == pytest.approx(1j * 2 * np.pi * f[0] * damper, rel=1e-3)
    with pytest.raises(ValueError, match="speed_m_s"):
        contact_stiffness_matrix(c, "creep")
