"""The rolling-noise chain on the 7-DOF track: the decay integral against the trapezoidal
integral of the model's own transfer receptances, and the chain's speed dependence against the
contact filter alone (a flat roughness spectrum)."""

from __future__ import annotations

import numpy as np
import pytest

from railbeam.core.decay import third_octave_bands
from railbeam.noise.chain import predict, track_response
from railbeam.noise.excitation import RoughnessSpectrum, band_contact_filter_db
from railbeam.noise.interaction import Contact, rail_receptances, sleeper_transfer
from railbeam.track.model import TrackModel, load_table3


@pytest.fixture(scope="module")
def track() -> TrackModel:
    return TrackModel(load_table3("beam"))


@pytest.fixture(scope="module")
def responses(track: TrackModel) -> dict[str, object]:
    bands = third_octave_bands(100.0, 5000.0)
    return {m: track_response(track, bands=bands, points_per_band=4, method=m)
            for m in ("decay", "numerical")}


def test_vertical_decay_integral_matches_the_trapezoid_of_the_transfer_receptances(
        responses: dict) -> None:
    d, n = responses["decay"], responses["numerical"]
    diff = 10 * np.log10(n.v2_per_r2["rail_vertical"] / d.v2_per_r2["rail_vertical"])
    assert np.max(np.abs(diff)) < 1.0, diff  # eq. (N7) with the EN 15461 decay rate


def test_sleeper_integral_follows_the_rail_integral(responses: dict) -> None:
    d, n = responses["decay"], responses["numerical"]
    diff = 10 * np.log10(n.v2_per_r2["sleeper"] / d.v2_per_r2["sleeper"])
    assert np.max(np.abs(diff)) < 1.0, diff


def test_lateral_cross_response_integral_is_within_6_db_of_the_lateral_decay_formula(
        responses: dict) -> None:
    # the lateral response to a vertical force is not a single lateral wave: the lateral point
    # decay rate (EN 15461, lateral force) misestimates its integral -- by up to ~6 dB in the
    # 630-1000 Hz bands on this track (documented in the book chapter)
    d, n = responses["decay"], responses["numerical"]
    diff = 10 * np.log10(n.v2_per_r2["rail_lateral"] / d.v2_per_r2["rail_lateral"])
    assert np.max(np.abs(diff)) < 6.5, diff
    assert np.max(np.abs(diff)) > 1.0  # a real difference, not a copy of the formula


def test_contact_without_offset_is_the_papers_position_1(track: TrackModel) -> None:
    f = np.array([200.0, 1500.0])
    rr = rail_receptances(track, f, Contact(contact_offset_m=0.0))
    assert rr.vertical == pytest.approx(track.point_mobility(f, "vertical") / (2j * np.pi * f))
    assert np.all(np.abs(rr.lateral) < 1e-3 * np.abs(rr.vertical))  # no offset: ~no coupling


def test_sleeper_transfer_tends_to_the_static_spring_ratio(track: TrackModel) -> None:
    p = track.params
    kp, kb = p.k_pad_y * (1 + 1j * p.eta_pad_y), p.k_ballast_y * (1 + 1j * p.eta_ballast_y)
    assert sleeper_transfer(track, np.array([1e-3]))[0] == pytest.approx(kp / (kp + kb))


def test_speed_enters_only_through_wavelength_and_contact_filter(responses: dict) -> None:
    d = responses["decay"]
    flat = RoughnessSpectrum(np.array([0.001, 1.0]), np.array([5.0, 5.0]))
    v = np.array([20.0, 40.0])
    p = predict(d, flat, v, wheel_roughness_db=-80.0)
    a = d.contact.patch_radius_m
    filt = [band_contact_filter_db(d.bands.lower_hz, d.bands.upper_hz, s, a) for s in v]
    for c in p.power_w:
        ratio = 10 * np.log10(p.power_w[c][1] / p.power_w[c][0])
        assert ratio == pytest.approx(filt[1] - filt[0], abs=1e-6)


def test_predict_rejects_a_speed_outside_the_range(responses: dict) -> None:
    flat = RoughnessSpectrum(np.array([0.001, 1.0]), np.array([5.0, 5.0]))
    with pytest.raises(ValueError, match="speeds_m_s"):
        predict(responses["decay"], flat, np.array([30.0, 500.0]))


def test_track_response_rejects_an_unknown_method(track: TrackModel) -> None:
    with pytest.raises(ValueError, match="method"):
        track_response(track, method="bem")


def test_rail_receptances_refuse_a_timoshenko_track() -> None:
    with pytest.raises(ValueError, match="kind='beam'"):
        rail_receptances(TrackModel(load_table3("timoshenko"), kind="timoshenko"),
                         np.array([100.0]), Contact())


def test_band_means_of_the_sharp_wheel_modes_are_converged_on_the_fine_grid(track: TrackModel
                                                                            ) -> None:
    # the interaction runs on wheel_points_per_band frequencies per band; four times as many
    # change no band by more than 0.05 dB (rail, sleeper and wheel). The FE wheel's modes of
    # n >= 2 have zeta = 1e-4: half-power widths of 0.3-1 Hz at 1.6-5 kHz, which the default
    # 1600 per band (0.25-1.5 Hz apart) resolves and 400 did not (1 dB off at 1.6 kHz)
    bands = third_octave_bands(1600.0, 5000.0)
    a = track_response(track, bands=bands, points_per_band=4)
    b = track_response(track, bands=bands, points_per_band=4, wheel_points_per_band=6400)
    assert a.wheel_power_per_r2 is not None and b.wheel_power_per_r2 is not None
    assert np.max(np.abs(10 * np.log10(b.wheel_power_per_r2 / a.wheel_power_per_r2))) < 0.05
    for c in ("rail_vertical", "sleeper"):
        assert np.max(np.abs(10 * np.log10(b.v2_per_r2[c] / a.v2_per_r2[c]))) < 0.05


def test_the_mass_only_wheel_is_kept_as_an_option(track: TrackModel) -> None:
    bands = third_octave_bands(100.0, 400.0)
    m = track_response(track, Contact(wheel="mass"), bands=bands, points_per_band=4)
    d = track_response(track, bands=bands, points_per_band=4)
    # far below the wheel's modes (> 2 kHz) both wheels are the same mass (to the modes' static
    # flexibility, ~2e-10 m/N against |alpha_w| ~ 1e-9 m/N at 400 Hz: < 1 dB)
    assert np.max(np.abs(10 * np.log10(d.v2_per_r2["rail_vertical"]
                                       / m.v2_per_r2["rail_vertical"]))) < 1.0
    assert m.wheel_power_per_r2 is not None and np.all(m.wheel_power_per_r2 > 0)


def test_on_discrete_supports_the_decay_integral_matches_the_trapezoid_too(track: TrackModel
                                                                          ) -> None:
    """Discrete supports with a lumped damper element at mid-span: eq. (N7) with the discrete
    track's own EN 15461 decay rates against the trapezoid of its transfer receptances (the
    periodic solver walked to 80 m): within 0.7 dB in every band but 800 Hz, where the element
    (tuned to 1 kHz) makes the decay high and not a single exponential near the force (2.0 dB);
    and below the pinned-pinned frequency the discrete rail radiates within 1.5 dB of the
    smeared one."""
    from railbeam.core.damper import DamperTuning, RailDamper
    from railbeam.core.points import SectionPoint
    damper = RailDamper(SectionPoint(0.080), (DamperTuning.from_tuning_frequency(
        6.0, 1000.0, 600.0, 0.3, 0.3),))
    params = track.params.replace(damper=damper)
    disc = TrackModel(params, support="discrete", damper_form="lumped")
    bands = third_octave_bands(200.0, 2000.0)
    ring = Contact(wheel="modal")  # a broad-moded wheel: 40 points per band resolve it
    d = track_response(disc, ring, bands=bands, points_per_band=3, method="decay",
                       wheel_points_per_band=40)
    n = track_response(disc, ring, bands=bands, points_per_band=3, method="numerical",
                       wheel_points_per_band=40)
    diff = 10 * np.log10(n.v2_per_r2["rail_vertical"] / d.v2_per_r2["rail_vertical"])
    assert np.max(np.abs(diff)) < 2.5, diff
    assert np.sum(np.abs(diff) > 0.7) <= 1, diff
    sm = track_response(TrackModel(params), ring, bands=bands, points_per_band=3,
                        wheel_points_per_band=40)
    low = bands.nominal_hz <= 500.0
    gap = 10 * np.log10(d.v2_per_r2["rail_vertical"] / sm.v2_per_r2["rail_vertical"])
    assert np.max(np.abs(gap[low])) < 1.5, gap
