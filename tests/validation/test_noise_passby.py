"""The pass-by model (railbeam.noise.passby) against independent closed forms.

(1) lines of incoherent monopoles: the static exponentially decaying line (Gradshteyn & Ryzhik
3.354.1 with the sine and cosine integrals) and the infinite line's p^2 = rho c W' / (4 d);
(2) a moving point source: int dt / (d^2 + v^2 t^2) = [atan(v t / d)] / (v d) -> pi / (v d);
(3) far field: p^2 integrated over a sphere (point elements, every directivity) and the
intensity through a cylinder (an infinite line of rail elements) equal the sound power.
Plus the image source and the boundary gain against their closed forms, and P1 against the
trapezoidal integral of the model's own time history.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import sici

from railbeam.noise.passby import (
    Ground,
    Microphone,
    PassbyModel,
    SourceType,
    baffled_piston_directivity,
    decay_beta,
    default_sources,
    dipole_directivity,
    monopole_directivity,
    point_transfer,
    rail_lateral_directivity,
    rail_vertical_directivity,
)
from railbeam.noise.passby_directivity import rail_bem_directivity
from railbeam.noise.radiation import C_AIR, RHO_AIR

RC = RHO_AIR * C_AIR
BANDS = np.array([200.0, 1000.0, 4000.0])
DECAYS = np.array([0.3, 3.0, 30.0])
MONO = {"mono": SourceType("point", 0.0, monopole_directivity),
        "mline": SourceType("line", 0.0, monopole_directivity, "vertical")}


@pytest.fixture(scope="module")
def model() -> PassbyModel:
    return PassbyModel(BANDS, {"vertical": DECAYS, "lateral": DECAYS}, Microphone(2.0, 0.0),
                       Ground("absorbing"), sources=MONO, half_length_m=500.0, step_m=0.05)


def test_static_decaying_line_of_monopoles(model: PassbyModel) -> None:
    """p^2 beside the wheel = rho c W beta/2 / (4 pi) * 2 int_0^inf e^{-beta x}/(x^2+d^2) dx."""
    d = 2.0
    p2 = model.pressure_history({"mline": np.ones(3)}, np.array([0.0]), np.array([30.0]),
                                np.array([0.0]), rails=("near",))["mline"][:, 0]
    beta = decay_beta(DECAYS)
    si, ci = sici(beta * d)
    integral = (ci * np.sin(beta * d) - (si - np.pi / 2) * np.cos(beta * d)) / d
    exact = RC * (beta / 2) / (4 * np.pi) * 2 * integral
    np.testing.assert_allclose(p2, exact, rtol=3e-4)


def test_moving_decaying_line_is_an_infinite_incoherent_line(model: PassbyModel) -> None:
    """Over a long interval the exposure of a decaying line moving at v equals that of a static
    infinite incoherent line of W' = W/v per metre over one second: rho c W' / (4 d), any decay."""
    v, d = 30.0, 2.0
    e = model.exposure({"mline": np.ones(3)}, np.array([0.0]), np.array([v]), (-300.0, 300.0),
                       rails=("near",)).exposure_pa2s["mline"]
    np.testing.assert_allclose(e, RC * (1.0 / v) / (4 * d), rtol=5e-4)


@pytest.mark.parametrize("t1", [0.1, 1.0, 10.0])
def test_moving_point_source_closed_form(model: PassbyModel, t1: float) -> None:
    """int_{-t1}^{t1} rho c W / (4 pi (d^2 + v^2 t^2)) dt = rho c W atan(v t1/d) / (2 pi v d)."""
    v, d = 30.0, 2.0
    e = model.exposure({"mono": np.ones(3)}, np.array([0.0]), np.array([v]), (-t1, t1),
                       rails=("near",)).exposure_pa2s["mono"]
    np.testing.assert_allclose(e, RC * np.arctan(v * t1 / d) / (2 * np.pi * v * d), rtol=1e-4)


def test_moving_point_source_infinite_pass_by(model: PassbyModel) -> None:
    """-> rho c W pi / (4 pi v d) = rho c W / (4 v d) (the tails beyond the grid included)."""
    v, d = 30.0, 2.0
    e = model.exposure({"mono": np.ones(3)}, np.array([0.0]), np.array([v]), (-1e4, 1e4),
                       rails=("near",)).exposure_pa2s["mono"]
    np.testing.assert_allclose(e, RC / (4 * v * d), rtol=1e-4)


def test_exposure_equals_integral_of_time_history(model: PassbyModel) -> None:
    """P1 against the trapezoidal integral of p^2(t), several axles at different speeds."""
    ta, va = np.array([-0.5, 0.0, 0.7]), np.array([25.0, 30.0, 40.0])
    t = np.linspace(-4.0, 4.0, 40001)
    ph = model.pressure_history({"mline": np.ones(3)}, ta, va, t)["mline"]
    e = model.exposure({"mline": np.ones(3)}, ta, va, (-4.0, 4.0)).exposure_pa2s["mline"]
    np.testing.assert_allclose(np.trapezoid(ph, t, axis=1), e, rtol=1e-5)


def _sphere_power(directivity, k: np.ndarray, n_theta: int = 96, n_phi: int = 96
                  ) -> np.ndarray:
    """(1 / rho c) int p^2 r^2 dOmega of a unit-power point source, by Gauss-Legendre x uniform.

    The receiver is at the origin and the sources at -q for every direction q on the sphere,
    so that the direction from source to receiver is q.
    """
    mu, wmu = np.polynomial.legendre.leggauss(n_theta)
    phi = np.arange(n_phi) * 2 * np.pi / n_phi
    st = np.sqrt(1 - mu**2)[:, None]
    r = 50.0
    q = r * np.stack([st * np.cos(phi), st * np.sin(phi),
                      np.repeat(mu[:, None], n_phi, axis=1)], axis=-1)
    vals = np.broadcast_to(point_transfer(-q, np.zeros(3), directivity, k),
                           (k.size, n_theta, n_phi))
    return np.asarray((vals * r**2 / RC * wmu[:, None]).sum(axis=(1, 2)) * 2 * np.pi / n_phi)


@pytest.mark.parametrize("name", ["monopole", "rail_vertical", "rail_lateral", "dipole_y",
                                  "dipole_oblique", "piston"])
def test_far_field_sphere_integral_is_the_power(name: str) -> None:
    """Every directivity radiates exactly its power (piston at ka = 0.05, 1, 6)."""
    d = {"monopole": monopole_directivity, "rail_vertical": rail_vertical_directivity,
         "rail_lateral": rail_lateral_directivity,
         "dipole_y": dipole_directivity((0.0, 1.0, 0.0)),
         "dipole_oblique": dipole_directivity((1.0, 2.0, 3.0)),
         "piston": baffled_piston_directivity(0.35)}[name]
    k = np.array([0.05, 1.0, 6.0]) / 0.35
    np.testing.assert_allclose(_sphere_power(d, k, n_theta=96, n_phi=96), 1.0, rtol=2e-3)


#: the BEM rail patterns: both motions, free and above the plane at the foot
BEM = {(m, g): rail_bem_directivity(m, g) for m in ("vertical", "lateral")
       for g in ("none", "reflecting")}
#: wavenumbers of 63 Hz (below the table: held), 1 kHz, 2.9 kHz (between bands), 6 kHz (held)
K_BEM = 2 * np.pi * np.array([63.0, 1000.0, 2900.0, 6000.0]) / C_AIR


@pytest.mark.parametrize("key", list(BEM))
def test_bem_rail_directivity_sphere_integral_is_4pi(key: tuple[str, str]) -> None:
    """int D3 dOmega = 4 pi for D3(n) = c D2(phi(n)) (c = 1 free, 2 above the plane), at band
    centres, between bands and beyond the table."""
    np.testing.assert_allclose(_sphere_power(BEM[key], K_BEM, n_theta=256, n_phi=288), 1.0,
                               rtol=2e-3)


def test_bem_rail_directivity_is_the_tabulated_2d_pattern() -> None:
    """In the cross-section D3 = c D2 at the table's angles and band centres (the 5 deg samples,
    symmetric in y), 0 below the plane; along the track (n = x) it is the pattern's vertical
    value."""
    from railbeam.noise.rail_directivity import load_table

    t = load_table()
    phi = t.phi_rad
    n = np.stack([np.zeros_like(phi), np.sin(phi), np.cos(phi)], axis=-1)
    k = 2 * np.pi * t.band_hz[[3, 12]] / C_AIR
    for (m, g), d in BEM.items():
        c = 2.0 if g == "reflecting" else 1.0
        np.testing.assert_allclose(d(n, k), c * t.d[(g, m)][[3, 12]], rtol=2e-3, atol=1e-9)
    assert np.all(BEM[("vertical", "reflecting")](n, k)[:, 19:54] == 0.0)


@pytest.mark.parametrize("directivity", [rail_vertical_directivity, rail_lateral_directivity,
                                         *BEM.values()])
def test_cylinder_flux_of_an_infinite_line_is_its_power_per_metre(directivity) -> None:
    """Power per metre through a cylinder of radius R around an infinite line of elements of
    W' = 1 W/m: int dphi R int dx (p^2 / rho c)(R / r) = 1 (the intensity of each element is
    radial from it; R / r its component normal to the cylinder) -- the cos^2 / sin^2 patterns and
    the BEM's (above the plane: all of it through the upper half), at 1 kHz."""
    radius = 3.0
    k = np.array([2 * np.pi * 1000.0 / C_AIR])
    x = np.sinh(np.linspace(-12, 12, 4001))  # dense near 0, out to ~8e4 m
    phi = (np.arange(180) + 0.5) * 2 * np.pi / 180
    rec = np.stack([np.zeros_like(phi), radius * np.sin(phi), radius * np.cos(phi)], axis=-1)
    src = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=-1)
    flux = 0.0
    for q in rec:
        p2 = point_transfer(src, q, directivity, k)[0]
        r = np.sqrt(x**2 + radius**2)
        flux += np.trapezoid(p2 / RC * radius / r, x) * radius * 2 * np.pi / 180
    assert flux == pytest.approx(1.0, rel=1e-3)


def test_reflecting_ground_and_boundary_gain() -> None:
    """Image source (energy) and board: for a monopole moving past, E ~ 1/rho (rho the distance
    to the line of motion), so E_reflecting / E_absorbing = 1 + rho_direct / rho_image, and the
    boundary microphone multiplies by 10^(6/10)."""
    src = {"mono": SourceType("point", 0.5, monopole_directivity)}
    dec = {"vertical": np.ones(1), "lateral": np.ones(1)}
    mic = Microphone(2.0, 0.7)
    kw = dict(sources=src, half_length_m=400.0, step_m=0.05)
    e = {}
    for kind in ("absorbing", "reflecting"):
        m = PassbyModel(np.array([500.0]), dec, mic, Ground(kind, 0.2), **kw)
        e[kind] = m.exposure({"mono": 1.0}, np.array([0.0]), np.array([30.0]), (-50.0, 50.0),
                             rails=("near",)).exposure_pa2s["mono"][0]
    rho_d = np.hypot(2.0, 0.7 - 0.5)
    rho_i = np.hypot(2.0, 0.7 + 0.2 + 0.5 + 0.2)
    assert e["reflecting"] / e["absorbing"] == pytest.approx(1 + rho_d / rho_i, rel=2e-4)
    m6 = PassbyModel(np.array([500.0]), dec, Microphone(2.0, 0.7, 6.0), Ground("absorbing"),
                     **kw)
    e6 = m6.exposure({"mono": 1.0}, np.array([0.0]), np.array([30.0]), (-50.0, 50.0),
                     rails=("near",)).exposure_pa2s["mono"][0]
    assert 10 * np.log10(e6 / e["absorbing"]) == pytest.approx(6.0, abs=1e-9)


def test_far_rail_is_one_rail_spacing_further() -> None:
    """A moving monopole on the far rail: E ~ 1 / (d + s) (absorbing ground, same height)."""
    src = {"mono": SourceType("point", 0.0, monopole_directivity)}
    dec = {"vertical": np.ones(1), "lateral": np.ones(1)}
    m = PassbyModel(np.array([500.0]), dec, Microphone(2.35, 0.0), Ground("absorbing"),
                    rail_spacing_m=1.507, sources=src, half_length_m=400.0)
    e = {r: m.exposure({"mono": 1.0}, np.array([0.0]), np.array([30.0]), (-300.0, 300.0),
                       rails=(r,)).exposure_pa2s["mono"][0] for r in ("near", "far")}
    assert e["near"] / e["far"] == pytest.approx((2.35 + 1.507) / 2.35, rel=1e-3)


def test_default_sources_and_bad_input() -> None:
    """The defaults name the chain's components; bad input raises naming the parameter."""
    s = default_sources()
    assert {"rail_vertical", "rail_lateral", "sleeper", "wheel"} <= set(s)
    assert s["sleeper"].baffled and s["rail_vertical"].decay == "vertical"
    # the BEM rail over a reflecting ground: its own pattern, no image; over an absorbing one
    # the free-field pattern; the cylinder option: cos^2 + the ballast's image
    assert s["rail_vertical"].radiation(True)[1] is False
    assert s["rail_vertical"].radiation(True)[0] is s["rail_vertical"].reflecting_directivity
    assert s["rail_lateral"].radiation(False) == (s["rail_lateral"].directivity, False)
    old = default_sources(rail_directivity="cylinder")
    assert old["rail_vertical"].radiation(True) == (rail_vertical_directivity, True)
    assert default_sources(rail_directivity="bem_free")["rail_lateral"].radiation(True)[1]
    with pytest.raises(ValueError, match="rail_directivity"):
        default_sources(rail_directivity="dipole")
    with pytest.raises(ValueError, match="wheel_tables"):
        default_sources(wheel_tables={"tyre": (np.array([0.0, np.pi]), np.array([1e3]),
                                               np.ones((1, 2)))})
    with pytest.raises(ValueError, match="ground kind"):
        Ground("soft")
    with pytest.raises(ValueError, match="decay_db_per_m"):
        decay_beta(np.array([1.0, 0.0]))
    with pytest.raises(ValueError, match="kind"):
        SourceType("plane", 0.0, monopole_directivity)
    with pytest.raises(ValueError, match="distance_m"):
        Microphone(0.0, 1.0)
    m = PassbyModel(BANDS, {"vertical": DECAYS, "lateral": DECAYS}, Microphone(2.0, 0.0),
                    sources=MONO, half_length_m=50.0)
    with pytest.raises(ValueError, match="unknown source type"):
        m.exposure({"tyre": np.ones(3)}, np.array([0.0]), np.array([30.0]), (-1.0, 1.0))
    with pytest.raises(ValueError, match="interval_s"):
        m.exposure({"mono": np.ones(3)}, np.array([0.0]), np.array([30.0]), (1.0, 1.0))
    with pytest.raises(ValueError, match="speed"):
        m.exposure({"mono": np.ones(3)}, np.array([0.0]), np.array([-3.0]), (-1.0, 1.0))


def test_iso3095_microphone() -> None:
    """7.5 m from the track centre is 7.5 - s/2 from the near rail, free field."""
    m = Microphone.from_track_centre(7.5, 1.2, rail_spacing_m=1.507)
    assert (m.distance_m, m.height_m, m.boundary_gain_db) == (pytest.approx(6.7465), 1.2, 0.0)


def test_bem_rail_over_reflecting_ground_has_no_image() -> None:
    """Over a reflecting ballast the BEM rail's transfer is its plane pattern from the source
    alone (point_transfer, no image term); over an absorbing one its free-field pattern."""
    src = {"rv": default_sources()["rail_vertical"]}
    dec = {"vertical": np.ones(1), "lateral": np.ones(1)}
    mic = Microphone(2.33, 0.7)
    k = 2 * np.pi * np.array([1000.0]) / C_AIR
    for ground, key in (("reflecting", ("vertical", "reflecting")),
                        ("absorbing", ("vertical", "none"))):
        m = PassbyModel(np.array([1000.0]), dec, mic, Ground(ground), sources=src,
                        half_length_m=20.0, step_m=0.5)
        pts = np.stack([m.x_m, np.zeros_like(m.x_m), np.full_like(m.x_m, -0.086)], axis=-1)
        ref = point_transfer(pts, np.array([0.0, 2.33, 0.7]), BEM[key], k)
        np.testing.assert_allclose(m._kernel(src["rv"], "near"), ref, rtol=1e-12)
