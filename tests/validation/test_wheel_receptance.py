"""The FE wheel's 2 x 2 contact receptance: the one modal sum against a second method.

FEWheel's receptances are WheelModes' eq. (M1) (hysteretic damping, eta = 2 zeta). The second
method is the FE model's direct harmonic solve per order, (K_n (1 + i eta_n) - w^2 M) U = e / c_n
(:func:`order_harmonic_response`), summed over the orders: for one loss factor per order (the
default damping is per order) and all of an order's modes, the modal sum equals it exactly,
at and away from the resonances. Measured (coarse 50 mm mesh, all modes, n = 0..4, 19
frequencies from 114 Hz to 2.5 kHz, the half-power points of five modes among them): largest
difference 1.2e-7 of the largest entry; tolerance 1e-6.

On the default 8 mm mesh the cached table stops at 6 kHz: at a resonance the resonant term
dominates and the two agree in the mode's own direction to 3.3e-3 (the n = 3 one-circle axial
mode at 2.04 kHz; 1e-5 to 3.4e-4 for the six others; tolerance 5e-3); away from
the resonances the radial point receptance lacks the modes above 6 kHz (their static residual:
26 % of |H_rr| at 60 Hz, 2 % of |H_zz| at 500 Hz; the local flexibility that the Hertz spring
of the contact represents in the chain), which the slow test records.

The damping form: the viscous form 2 i zeta w w_k of the earlier FEWheel against the hysteretic
one on the cached wheel (50 Hz - 6 kHz): at the resonances the same (largest difference 7.4e-4
of |H|, from the other modes' terms); between them small (median 0.5 % of the complex value,
0.01 % of |H|; 1.3 % below the first mode) except close to anti-resonances, where the damping
sets |H| (up to 85 % of the small |H_zz| at the 268 Hz anti-resonance).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("skfem")

from railbeam.noise.wheel_fe import order_harmonic_response, wheel_model  # noqa: E402
from railbeam.noise.wheel_fe_modes import (  # noqa: E402
    FEModeTable,
    FEWheel,
    read_modes,
    solve_wheel_modes,
    twins_damping,
)


def _direct(model: object, f: np.ndarray, n_max: int) -> np.ndarray:
    """The direct solve summed over the orders 0..n_max, each with its loss factor 2 zeta_n."""
    return sum(order_harmonic_response(model, n, f,  # type: ignore[arg-type]
                                       loss_factor=2 * float(twins_damping(np.array([n]))[0]))
               for n in range(n_max + 1))


def _near_resonance(t: FEModeTable, keys: list[tuple[int, str, int | None]]) -> list[float]:
    """Each mode's frequency and its half-power points f_k (1 -+ eta / 2)."""
    out: list[float] = []
    for n, fam, nc in keys:
        fk = t.first(n, fam, nc)
        eta = 2 * float(twins_damping(np.array([n]))[0])
        out += [fk, fk * (1 - eta / 2), fk * (1 + eta / 2)]
    return out


def test_modal_sum_equals_the_direct_solve_at_and_off_resonance() -> None:
    n_max, size = 4, 0.05
    model = wheel_model(None, size)
    table = solve_wheel_modes(f_max_hz=2e6, element_size_m=size, n_max=n_max)  # all modes
    wheel = FEWheel(table, rigid_body=False)
    keys = [(0, "axial", 0), (1, "axial", 0), (2, "axial", 0), (3, "axial", 0), (2, "radial", None)]
    f = np.array([120.0, 700.0, 1300.0, 2500.0, *_near_resonance(table, keys)])
    direct = _direct(model, f, n_max)
    modal = wheel.receptance_matrix(f)
    scale = np.abs(direct).max(axis=(1, 2))
    err = np.abs(modal - direct).max(axis=(1, 2)) / scale
    assert err.max() < 1e-6, err
    # the peak is the damped single mode: |H| at f_k over |H| at the half-power points ~ sqrt 2
    k = 4 + 3 * 2  # n = 2 axial: f_k, then its half-power points
    ratio = np.abs(direct[k, 1, 1]) / np.abs(direct[k + 1:k + 3, 1, 1])
    np.testing.assert_allclose(ratio, np.sqrt(2), rtol=0.02)


def test_fe_wheel_is_the_wheel_modes_sum() -> None:
    # one implementation: FEWheel's receptances are WheelModes' eq. (M1), bit for bit
    fe = FEWheel()
    f = np.geomspace(50.0, 6000.0, 300)
    np.testing.assert_array_equal(fe.receptance_matrix(f), fe.wheel_modes().receptance_matrix(f))
    by_order = fe.modal_receptances(f)
    rigid = -1.0 / (fe.mass_kg * (2 * np.pi * f) ** 2)
    np.testing.assert_allclose(by_order.sum(axis=1) + rigid, fe.receptance(f), rtol=1e-12)


def test_hysteretic_against_viscous_damping_on_the_cached_wheel() -> None:
    t = read_modes()
    wheel = FEWheel(rigid_body=False)
    phi = np.stack([t.phi_radial, t.phi_axial])
    wk, z = 2 * np.pi * t.freq_hz, t.damping_ratio

    def viscous(f: np.ndarray) -> np.ndarray:
        w = 2 * np.pi * f[:, None]
        return np.einsum("im,jm,fm->fij", phi, phi, 1 / (wk**2 - w**2 + 2j * z * w * wk))

    moving = (t.phi_radial != 0) | (t.phi_axial != 0)
    fr = t.freq_hz[moving]
    hh = wheel.receptance_matrix(fr)
    at_res = np.abs(viscous(fr) - hh).max(axis=(1, 2)) / np.abs(hh).max(axis=(1, 2))
    assert at_res.max() < 2e-3
    ff = np.geomspace(50.0, 6000.0, 3000)
    dist = np.min(np.abs(ff[:, None] - t.freq_hz) / (2 * z * t.freq_hz), axis=1)
    hh = wheel.receptance_matrix(ff)
    rel = np.abs(np.abs(viscous(ff)) - np.abs(hh)) / np.abs(hh)
    off = dist > 5  # five half-power bandwidths from every mode
    assert np.median(rel[off]) < 1e-3
    assert np.median(np.abs(viscous(ff) - hh)[off] / np.abs(hh)[off]) < 0.02


@pytest.mark.slow
def test_cached_wheel_against_the_direct_solve_of_the_default_mesh() -> None:
    t = read_modes()
    model = wheel_model(None, 0.008)
    wheel = FEWheel(rigid_body=False)
    keys = [(0, "axial", 0), (1, "axial", 0), (2, "axial", 0), (3, "axial", 0),
            (4, "axial", 0), (3, "axial", 1), (2, "radial", None)]
    fk = np.array([t.first(n, fam, nc) for n, fam, nc in keys])
    direct = _direct(model, fk, int(t.n.max()))
    modal = wheel.receptance_matrix(fk)
    for i, (_, fam, _) in enumerate(keys):
        j = 0 if fam == "radial" else 1  # the mode's own direction
        assert abs(modal[i, j, j] / direct[i, j, j] - 1) < 5e-3, (keys[i], modal[i], direct[i])
    # away from the resonances: the radial receptance lacks the modes above 6 kHz
    f = np.array([60.0, 500.0])
    d, m = _direct(model, f, int(t.n.max())), wheel.receptance_matrix(f)
    rel_rr = np.abs(m[:, 0, 0] / d[:, 0, 0] - 1)
    print("radial truncation at 60, 500 Hz:", rel_rr)
    assert np.all(rel_rr < 0.4)
