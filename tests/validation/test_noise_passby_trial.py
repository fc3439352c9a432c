"""The trial through the microphone model (railbeam.noise.passby_trial), B5.

Second method: over an interval that holds the whole train (here >= 5 s either side) the
exposure of a source moving at v is (W / v) int K(x) dx whatever its decay (eq. P1 with the
decay profile integrated out), K the transfer of a unit-power element at x. The level per source
type is rebuilt from that by adaptive quadrature of K (scipy.integrate.quad, image source and
board added by hand) for every axle, both rails and the interval length -- no tables, no FFT.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from railbeam.noise.chain import TrackNoiseResponse, predict, track_response
from railbeam.noise.effects import load_section_tracks
from railbeam.noise.excitation import load_rail_roughness
from railbeam.noise.passby import P_REF, point_transfer
from railbeam.noise.passby_trial import section_levels, section_microphone, section_model
from railbeam.noise.radiation import C_AIR
from railbeam.noise.train import axles, load_site
from railbeam.noise.trial import load_passbys
from railbeam.track.model import TrackModel


@pytest.fixture(scope="module")
def b5() -> TrackNoiseResponse:
    """B5's cached fitted track through the chain (coarse frequency grids: a cheap response)."""
    return track_response(TrackModel(load_section_tracks()["B5"]), points_per_band=2,
                          wheel_points_per_band=40)


def _quad_transfer(model, name: str, y: float, k: float) -> float:  # type: ignore[no-untyped-def]
    src = model.sources[name]
    mic = np.array([0.0, model.microphone.distance_m, model.microphone.height_m])
    direct, image = src.radiation(model.ground.image_factor > 0)

    def f(x: float, z: float, mirror: bool) -> float:
        def d(n, kk):  # type: ignore[no-untyped-def]
            return direct(n * np.array([1.0, 1.0, -1.0]) if mirror else n, kk)
        return float(point_transfer(np.array([x, y, z]), mic, d, np.array([k]))[0])
    total = quad(f, -np.inf, np.inf, args=(src.height_m, False), limit=400)[0]
    if image:
        z_i = -2 * model.ground.depth_m - src.height_m
        total += quad(f, -np.inf, np.inf, args=(z_i, True), limit=400)[0]
    return total * 10 ** (model.microphone.boundary_gain_db / 10)


def test_b5_levels_against_quadrature(b5: TrackNoiseResponse) -> None:
    pb = load_passbys()
    model = section_model(b5, "B5")
    lev = section_levels(model, b5, load_rail_roughness("B5"), "B5", pb)
    pred = predict(b5, load_rail_roughness("B5"), pb.speed_of("B5") / 3.6)
    s = load_site().rail_spacing_m
    for j in (3, 12):  # two bands: 200 Hz and 1600 Hz
        k = 2 * np.pi * b5.band_hz[j] / C_AIR
        g = {(c, y): _quad_transfer(model, c, y, k) for c in pred.power_w for y in (0.0, -s)}
        for i in (0, 9):  # an IC and a Regio pass-by
            ax = axles(int(pb.passby[i]), "B5")
            for c, w in pred.power_w.items():
                e = w[i, j] * np.sum(1 / ax.speed_m_s) * (g[(c, 0.0)] + g[(c, -s)])
                ref = 10 * np.log10(e / ax.duration_s / P_REF**2)
                assert lev.leq_db[c][i, j] == pytest.approx(ref, abs=0.05), (c, i, j)


def test_section_microphone() -> None:
    m = section_microphone("B3")
    assert (m.distance_m, m.height_m, m.boundary_gain_db) == (2.34, 0.7, 6.0)
    with pytest.raises(ValueError, match="section"):
        section_microphone("B1")


def test_detector_offset_does_not_matter(b5: TrackNoiseResponse) -> None:
    """The axle detector taken at the microphone's x: +-50 m elsewhere moves no band Leq of any
    pass-by by more than 0.01 dB (the trains lie five seconds inside their recordings)."""
    pb = load_passbys()
    model = section_model(b5, "B5")
    powers = {c: np.ones(b5.band_hz.size) for c in ("rail_vertical", "rail_lateral", "sleeper",
                                                     "wheel")}
    for pid in pb.passby:
        ax = axles(int(pid), "B5")
        base = model.exposure(powers, ax.time_s, ax.speed_m_s, ax.interval_s).leq_db()
        for dx in (-50.0, 50.0):
            moved = model.exposure(powers, ax.time_s + dx / ax.speed_m_s, ax.speed_m_s,
                                   ax.interval_s).leq_db()
            assert np.max(np.abs(moved - base)) < 0.01


def test_grid_length_does_not_matter(b5: TrackNoiseResponse) -> None:
    """The default 200 m half grid (1/u^2 tails beyond) against 1000 m: < 0.005 dB."""
    pb = load_passbys()
    powers = {c: np.ones(b5.band_hz.size) for c in ("rail_vertical", "rail_lateral", "sleeper",
                                                     "wheel")}
    short, long_ = section_model(b5, "B5"), section_model(b5, "B5", half_length_m=1000.0)
    for i in (0, 9):
        ax = axles(int(pb.passby[i]), "B5")
        a = short.exposure(powers, ax.time_s, ax.speed_m_s, ax.interval_s)
        b = long_.exposure(powers, ax.time_s, ax.speed_m_s, ax.interval_s)
        for c in powers:
            assert np.max(np.abs(a.leq_db(c) - b.leq_db(c))) < 0.005, c


def test_microphone_effects_bookkeeping() -> None:
    """A damper section 3 dB quieter in every band than B5 has a 3 dB effect, band and total,
    for every train type; B5's own levels against themselves: 0."""
    from railbeam.noise.passby_trial import TrialLevels, microphone_effects
    pb = load_passbys()
    band = np.array([100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0, 500.0, 630.0, 800.0,
                     1000.0, 1250.0, 1600.0, 2000.0, 2500.0, 3150.0, 4000.0, 5000.0])
    rng = np.random.default_rng(1)
    ref = {"wheel": 80 + rng.normal(0, 5, (pb.passby.size, band.size)),
           "rail_vertical": 75 + rng.normal(0, 5, (pb.passby.size, band.size))}
    lev = {"B5": TrialLevels("B5", band, pb.passby, pb.train_type, ref)}
    for s in ("B2", "B3", "B4"):
        lev[s] = TrialLevels(s, band, pb.passby, pb.train_type,
                             {c: v - (3.0 if s != "B3" else 0.0) for c, v in ref.items()})
    for e in microphone_effects(lev, pb):
        want = 0.0 if e.section == "B3" else 3.0
        assert e.variant == "microphone" and e.effect_dba == pytest.approx(want)
        np.testing.assert_allclose(e.band_effect_db, want, atol=1e-9)
        assert e.n_passbys == int(np.sum(pb.train_type == e.train_type))
    with pytest.raises(ValueError, match="lacks"):
        microphone_effects({"B5": lev["B5"]}, pb)


def test_rail_directivity_option_changes_only_the_rail(b5: TrackNoiseResponse) -> None:
    """trial_levels(rail_directivity=...): the rail sources' levels move, the others do not;
    a bad name is refused naming the parameter."""
    from railbeam.noise.passby_trial import trial_levels

    rough = {"B5": load_rail_roughness("B5")}
    new = trial_levels({"B5": b5}, rough)["B5"].leq_db
    old = trial_levels({"B5": b5}, rough, rail_directivity="cylinder")["B5"].leq_db
    for c in ("sleeper", "wheel"):
        np.testing.assert_array_equal(new[c], old[c])
    for c in ("rail_vertical", "rail_lateral"):
        assert np.max(np.abs(new[c] - old[c])) > 1.0
    with pytest.raises(ValueError, match="rail_directivity"):
        trial_levels({"B5": b5}, rough, rail_directivity="dipole")
