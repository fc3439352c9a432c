"""Chapter 13's static wheel explorer against independent evaluations.

* the default wheel (25 mm, the cached table) at damping factors 1 and 3: each band's level,
  total and by family, equals the library's chain (:func:`coupled_track_response` with the FE
  wheel, B5's roughness from :func:`predict`, the A-weighting), evaluated here without the
  explorer's code;
* an ``efficiency_of`` twice the radiator's model raises every modal family by 10 lg 2 dB over
  the radiator's model itself and leaves the rigid-body term (which keeps the model's
  efficiency) as it was;
* more damping, less power; bad inputs are refused.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("skfem")

from railbeam.core.decay import third_octave_bands  # noqa: E402
from railbeam.noise.chain import predict  # noqa: E402
from railbeam.noise.coupled_chain import coupled_track_response  # noqa: E402
from railbeam.noise.interaction import Contact  # noqa: E402
from railbeam.noise.radiation import a_weighting_db  # noqa: E402
from railbeam.noise.wheel_fe_modes import FEWheel, read_modes  # noqa: E402
from railbeam.noise.wheel_modes import WheelModes  # noqa: E402
from railbeam.noise.wheel_radiation import WheelRadiator  # noqa: E402
from railbeam.track.model import TrackModel  # noqa: E402
from railbeam_book import noise_chapter as nc  # noqa: E402
from railbeam_book.wheel_explorer import FAMILY_TRACES, wheel_explorer  # noqa: E402

GRID = {"thicknesses_mm": (25.0, 30.0), "damping_factors": (1.0, 3.0)}


@pytest.fixture(scope="module")
def small() -> object:
    return wheel_explorer(**GRID)


def _reference_levels(factor: float) -> dict[str, np.ndarray]:
    """The chain's band levels of the cached wheel with its damping ratios times ``factor``."""
    bands = third_octave_bands(160.0, 5000.0)
    t = read_modes()
    t = dataclasses.replace(t, damping_ratio=t.damping_ratio * factor)
    resp = coupled_track_response(TrackModel(nc.b5_fit().params),
                                  Contact(modal_wheel=FEWheel(t)), bands=bands)
    r5 = nc.b5_response()
    eff = predict(r5, nc.b5_roughness(), np.array([135.0 / 3.6])).roughness_db[0]
    rough = np.interp(bands.nominal_hz, r5.band_hz, eff)
    w = {"total": resp.wheel_power_per_r2, **resp.wheel_power_by_family}
    return {k: 10 * np.log10(v * 1e-12 * 10 ** (rough / 10) / 1e-12)
            + a_weighting_db(bands.nominal_hz) for k, v in w.items() if np.all(v > 0)}


@pytest.mark.parametrize("factor", [1.0, 3.0])
def test_default_wheel_equals_the_library_chain(small: object, factor: float) -> None:
    ref = _reference_levels(factor)
    got = small.curves(web_mm=25.0, damping_factor=factor)  # type: ignore[attr-defined]
    np.testing.assert_allclose(got["0:total"], ref["total"], atol=1e-6)
    for fam in FAMILY_TRACES:
        if fam in ref:
            np.testing.assert_allclose(got[f"0:{fam}"], ref[fam], atol=1e-6, err_msg=fam)
    overall = 10 * np.log10(np.sum(10 ** (ref["total"] / 10)))
    i = small.index(web_mm=25.0, damping_factor=factor)  # type: ignore[attr-defined]
    assert small.meta["overall_dba"][i] == pytest.approx(overall, abs=1e-6)  # type: ignore
    assert small.meta["first_axial_n2_hz"][0] == read_modes().first(2, "axial", 0)  # type: ignore


def test_efficiency_of_is_used_per_mode() -> None:
    rad = WheelRadiator()

    def once(wm: WheelModes, f: np.ndarray) -> np.ndarray:
        return np.stack([rad.efficiency(fam, int(n), f)
                         for fam, n in zip(wm.family, wm.n, strict=True)], axis=1)

    model = wheel_explorer(**GRID, efficiency_of=once)
    doubled = wheel_explorer(**GRID, efficiency_of=lambda wm, f: 2 * once(wm, f))
    for th in GRID["thicknesses_mm"]:
        a = model.curves(web_mm=th, damping_factor=3.0)
        b = doubled.curves(web_mm=th, damping_factor=3.0)
        for fam in ("axial-0", "axial-1", "radial"):
            np.testing.assert_allclose(b[f"0:{fam}"] - a[f"0:{fam}"], 10 * np.log10(2),
                                       atol=1e-9)
        np.testing.assert_allclose(b["0:rigid"], a["0:rigid"], atol=1e-9)
    with pytest.raises(ValueError, match="efficiency"):
        wheel_explorer(**GRID, efficiency_of=lambda wm, f: np.ones((f.size, 3)))


def test_more_damping_less_power_and_bad_inputs(small: object) -> None:
    overall = small.meta["overall_dba"]  # type: ignore[attr-defined]
    assert np.all(np.diff(overall, axis=1) < 0)
    with pytest.raises(ValueError, match="damping_factors"):
        wheel_explorer(thicknesses_mm=(25.0, 30.0), damping_factors=(0.0, 1.0))
    with pytest.raises(ValueError, match="web_thickness_m"):
        wheel_explorer(thicknesses_mm=(25.0, 80.0), damping_factors=(1.0, 3.0))
