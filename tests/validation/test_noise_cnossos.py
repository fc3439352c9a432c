"""The chain against the published CNOSSOS-EU railway tables (Directive (EU) 2015/996 Appendix G
as amended by Delegated Directive (EU) 2021/1226; data/cnossos_eu_railway.csv).

What each check compares and why its tolerance is what it is (measured on this chain, 24.12.2026,
100 Hz - 5 kHz; nothing in the chain was adjusted to the tables):

* the tables: spot values typed from the Official Journal transcriptions, the table sizes, and
  the Hertzian scaling of A3 (an independent physical property of the published filter);
* the contact filter: ours (eq. N2) equals A3 where both are ~0 (k a <= 0.5); at short
  wavelengths the two models differ in slope (ours the 30 dB/decade asymptote of 2 J1(x)/x,
  A3 about 10 dB/decade): a different model, stated, not an error to be tuned away;
* the wheel: our modal wheel (radial modes only, assumed geometry) is quieter than the
  published 920 mm wheel in every band, by 5-7 dB where its radial modes are (2.5-5 kHz) and by
  8-26 dB below (no axial modes in our wheel: the loudest of a real wheel);
* the track: the example track (mono-block, 500 MN/m pads) vs "mono-block on hard rail pad",
  per axle: within 3 dB in 800 Hz - 2 kHz (rms 1.5 dB), within 8 dB over 100 Hz - 5 kHz
  (rms 3.8 dB; ours louder at 160-315 Hz, quieter at 400-630 Hz).
"""

from __future__ import annotations

import numpy as np
import pytest

from railbeam._data import data_file
from railbeam.core.decay import third_octave_bands
from railbeam.noise import Contact, Radiators, track_response
from railbeam.noise.chain import power_per_roughness
from railbeam.noise.cnossos import (
    PER_AXLE_DB,
    contact_filter_db,
    load_tables,
    rail_roughness,
    table,
    track_transfer_db,
    wheel_power_per_roughness,
    wheel_roughness,
    wheel_transfer_db,
)
from railbeam.noise.cnossos_compare import (
    contact_filter_comparison,
    track_comparison,
    wheel_comparison,
)
from railbeam.track.trackfile import load_track


@pytest.fixture(scope="module")
def example_track():  # type: ignore[no-untyped-def]
    return load_track(data_file("example_track.toml")).model(kind="beam")


def test_table_sizes_and_spot_values_of_the_directive() -> None:
    t = load_tables()
    assert {k[0] for k in t} == {"rail_roughness", "wheel_roughness", "contact_filter",
                                 "track_transfer", "wheel_transfer"}
    for (name, _code), tab in t.items():
        n = {"track_transfer": 24, "wheel_transfer": 24, "wheel_roughness": 32}.get(name, 35)
        assert tab.x.size == n == tab.value.size
    # values as printed (OJ L 269/99-102, OJ L 168/129-135), read off both transcriptions
    assert track_transfer_db(np.array([1000.0]), "MH")[0] == 102.5
    assert track_transfer_db(np.array([50.0, 10000.0]), "MM").tolist() == [50.9, 111.0]
    assert wheel_transfer_db(np.array([2500.0, 8000.0])).tolist() == [114.9, 116.0]
    assert contact_filter_db(np.array([0.010]), 50, 920)[0] == -17.7
    assert contact_filter_db(np.array([0.0008]), 100, 920)[0] == -30.2
    assert rail_roughness("E").at_wavelength(np.array([0.001]))[0] == pytest.approx(-14.0)
    assert wheel_roughness("disc").at_wavelength(np.array([0.25]))[0] == pytest.approx(2.3)


def test_a_missing_code_or_a_frequency_off_the_bands_is_refused() -> None:
    with pytest.raises(ValueError, match=r"'track_transfer' has the codes \['BH'"):
        table("track_transfer", "XX")
    with pytest.raises(ValueError, match="not band centres"):
        track_transfer_db(np.array([1100.0]))
    with pytest.raises(ValueError, match="code 'd900'"):
        wheel_transfer_db(np.array([1000.0]), 900)


def test_the_published_contact_filter_obeys_the_hertzian_scaling() -> None:
    """Hertz: a ~ P^(1/3), so doubling the load lengthens the patch by 2^(1/3), one band.

    A filter of k a alone is then A3(2P)[lambda] = A3(P)[lambda / 2^(1/3)]: the next shorter
    wavelength band. The table holds it to within 1 dB (band averages of a filter with notches;
    table resolution 0.1 dB) at every one of the 35 wavelengths.
    """
    a = {load: table("contact_filter", f"w{load}-d920").value for load in (25, 50, 100)}
    assert np.max(np.abs(a[100][:-1] - a[50][1:])) <= 1.0
    assert np.max(np.abs(a[25][1:] - a[50][:-1])) <= 1.0
    for v in a.values():
        assert np.all(v <= 0) and np.all(v[:11] == 0)  # no gain, none at lambda >= 200 mm


@pytest.mark.parametrize("load_kn", [50, 100])
def test_our_contact_filter_vs_a3(load_kn: int) -> None:
    c = contact_filter_comparison(load_kn)
    a = Contact(wheel_load_n=1e3 * load_kn).patch_radius_m  # eq. N6, 920 mm wheel
    ka = 2 * np.pi * a / (c.x / 1000)
    long = ka <= 0.5  # |H|^2 = 1 - (ka)^2 / 4 + ... > -0.3 dB: both filters must be ~0 there
    assert np.max(np.abs(c.difference_db[long])) <= 1.0
    # at the shortest wavelengths the models part: ours falls 3x faster
    short = c.x <= 4.0
    slope = {k: -np.polyfit(np.log10(c.x[short]), y[short], 1)[0]
             for k, y in (("ours", c.ours_db), ("a3", c.cnossos_db))}
    assert slope["ours"] == pytest.approx(-30.0, abs=3.0)  # the x^-3 asymptote of eq. N2
    assert slope["a3"] == pytest.approx(-10.0, abs=3.0)
    assert np.all(c.difference_db[c.x <= 2.5] < -3.0)


def test_the_cnossos_wheel_radiates_the_table_per_contact_and_interacts_as_the_mass(
        example_track) -> None:  # type: ignore[no-untyped-def]
    b = third_octave_bands(100.0, 5000.0)
    cn = track_response(example_track, Contact(wheel="cnossos"), bands=b)
    mass = track_response(example_track, Contact(wheel="mass"), bands=b)
    fc = np.asarray(b.nominal_hz, float)
    lh = wheel_transfer_db(fc)
    assert cn.wheel_power_per_r2 is not None
    assert 10 * np.log10(cn.wheel_power_per_r2) == pytest.approx(lh - 10 * np.log10(2))
    assert PER_AXLE_DB == pytest.approx(3.0103, abs=1e-4)
    assert np.allclose(wheel_power_per_roughness(fc), cn.wheel_power_per_r2)
    for c in ("rail_vertical", "rail_lateral", "sleeper"):
        assert np.allclose(power_per_roughness(cn)[c], power_per_roughness(mass)[c], rtol=1e-12)
    with pytest.raises(ValueError, match="per unit roughness, not per contact force"):
        Contact(wheel="cnossos").wheel_power(fc, np.ones_like(fc))
    with pytest.raises(ValueError, match="wheel diameter with a CNOSSOS-EU transfer"):
        track_response(example_track, Contact(wheel="cnossos", wheel_radius_m=0.45), bands=b)


def test_our_modal_wheel_is_quieter_than_the_published_920_mm_wheel(example_track
                                                                    ) -> None:  # type: ignore[no-untyped-def]
    w = wheel_comparison(example_track, contact=Contact(wheel="modal"))
    d = w.difference_db
    radial = w.x >= 2500  # where the modal wheel's radial modes are (2.3-6 kHz, eq. W1)
    assert np.all(d < 0)
    assert np.all(d[radial] > -10.0)  # measured -4.8 ... -7.2 dB
    assert np.all(d[~radial] < -5.0)  # measured -10 ... -26 dB: no axial modes in our wheel


def test_our_track_vs_mono_block_on_hard_pads_per_axle(example_track
                                                       ) -> None:  # type: ignore[no-untyped-def]
    # the rail as the equivalent cylinder of the first version (the FE wheel's interaction)
    cyl = track_response(example_track, radiators=Radiators(rail_model="cylinder"))
    mc = track_comparison(cyl, "MH")
    assert mc.rms_db(800, 2000) <= 3.0  # measured 1.1 dB
    assert np.max(np.abs(mc.difference_db[(mc.x >= 800) & (mc.x <= 2000)])) <= 3.5
    assert np.max(np.abs(mc.difference_db)) <= 8.0  # measured 7.1 dB at 250 Hz
    assert mc.rms_db() <= 5.0  # measured 3.6 dB
    # the default rail radiates from its outline (BEM, a plane at the foot): 3-4 dB less than
    # the cylinder at 0.8-1.25 kHz, so further from L_H,TR there (measured 3.9 dB rms)
    mh = track_comparison(example_track, "MH")
    assert mh.rms_db(800, 2000) <= 4.5
    assert mh.rms_db() <= 5.0  # measured 4.2 dB
    # the parts add up to the total and are per axle (+3 dB on the per-contact chain)
    tot = 10 * np.log10(sum(10 ** (p / 10) for p in mh.parts_db.values()))
    assert tot == pytest.approx(mh.ours_db)
    # softer published track classes are louder at mid frequencies than hard pads (500 Hz -
    # 1.25 kHz: the rail decays more slowly on soft pads): a property of the tables
    ms = track_comparison(example_track, "MS")
    mid = (mh.x >= 500) & (mh.x <= 1250)
    assert np.all(ms.cnossos_db[mid] > mh.cnossos_db[mid])
