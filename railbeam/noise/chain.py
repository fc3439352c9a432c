"""The rolling-noise chain.

Roughness -> interaction -> rail, sleeper and wheel response -> sound power per one-third octave
band (eqs. N1-N12 and W1-W4 of the :mod:`railbeam.noise` modules), each component
(:data:`COMPONENTS`) reported separately.

The track's part (:class:`TrackNoiseResponse`: receptances, decay rates, velocities per unit
roughness) does not depend on the train speed; it is computed once per track. The speed enters
only through the roughness wavelengths (lambda = v / f) and the contact filter, so
:func:`predict` evaluates any number of pass-bys vectorised over (pass-by, band).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railbeam.core.decay import ThirdOctaveBands, third_octave_bands
from railbeam.core.points import section_outline
from railbeam.noise.cnossos import wheel_power_per_roughness as cnossos_wheel_power
from railbeam.noise.contact import band_filter_db
from railbeam.noise.excitation import (
    DEFAULT_WHEEL_ROUGHNESS_DB,
    RoughnessSpectrum,
    band_contact_filter_db,
    effective_roughness_db,
    energy_sum_db,
    wavelength_coverage,
)
from railbeam.noise.interaction import (
    Contact,
    interaction,
    interpolate_complex_log_f,
    rail_receptances,
)
from railbeam.noise.radiation import (
    a_weighting_db,
    integrated_square_decay,
    integrated_square_numerical,
    power_level_db,
    rail_power,
    sleeper_power,
)
from railbeam.track.model import TrackModel

COMPONENTS = ("rail_vertical", "rail_lateral", "sleeper", "wheel")
#: wheel diameters [mm] of the CNOSSOS-EU vehicle transfer functions (``wheel="cnossos"``)
CNOSSOS_WHEEL_DIAMETERS_MM = (680, 840, 920, 1200)


@dataclass(frozen=True)
class Radiators:
    """Radiating geometry (in m and m^2; the radii and the area are assumptions).

    rail_radius_vertical_m : equivalent cylinder radius for vertical motion (half the 150 mm foot)
    rail_radius_lateral_m : for lateral motion (half the 172 mm rail height)
    sleeper_area_m2 : radiating area per rail seat (half a 2.6 m x 0.3 m monobloc)
    rail_model : "bem" (default): the rail's power per metre per (m/s)^2 from the 2D boundary
        elements of the 60E1 outline (:func:`railbeam.noise.rail_radiation.rail_power_per_m_at`,
        eq. R3; the radii unused), or "cylinder" (eq. N9 with the radii above)
    rail_ground : with ``rail_model="bem"``: "reflecting" (a rigid plane at the rail foot, the
        sleeper top) or "none" (free field)
    """

    rail_radius_vertical_m: float = 0.075
    rail_radius_lateral_m: float = 0.086
    sleeper_area_m2: float = 0.39
    rail_model: str = "bem"
    rail_ground: str = "reflecting"

    def __post_init__(self) -> None:
        """Check the rail model's options."""
        if self.rail_model not in ("cylinder", "bem"):
            raise ValueError(f"rail_model must be 'cylinder' or 'bem', got {self.rail_model!r}")
        if self.rail_ground not in ("none", "reflecting"):
            raise ValueError(f"rail_ground must be 'none' or 'reflecting', got "
                             f"{self.rail_ground!r}")


@dataclass(frozen=True)
class TrackNoiseResponse:
    """Speed-independent response of one track per unit roughness, per band.

    bands : the one-third octave bands
    v2_per_r2 : band mean of int |v|^2 dx / |r|^2 [m (1/s)^2] by component (nb,)
    wheel_v2_per_r2 : band mean |v_w / r|^2 [1/s^2] (nb,)
    decay_db_per_m : model decay rates {"vertical", "lateral"} (nb,)
    shares : band mean |alpha_i / sum| of rail, wheel, contact (nb,)
    contact, radiators : the contact and radiating geometry used
    sleeper_spacing_m : the track's sleeper spacing [m] (eq. N11)
    wheel_power_per_r2 : band mean of the wheel's sound power per unit roughness, eq. (W4)
        [W/m^2] (nb,) (``wheel="cnossos"``: the CNOSSOS-EU band value per contact, eq. C2 of
        :mod:`railbeam.noise.cnossos`); None (no wheel radiation) for a response built without it
    wheel_power_by_family : the coupled interaction's wheel power per unit roughness by mode
        family and rigid-body motion (band means, W/m^2), or None (the vertical interaction)
    rail_outline : the rail's outline whose boundary elements radiate (``rail_model="bem"``;
        :func:`railbeam.core.points.section_outline` of the track's section; None: 60E1)
    """

    bands: ThirdOctaveBands
    v2_per_r2: dict[str, np.ndarray]
    wheel_v2_per_r2: np.ndarray
    decay_db_per_m: dict[str, np.ndarray]
    shares: dict[str, np.ndarray]
    contact: Contact = field(default_factory=Contact)
    radiators: Radiators = field(default_factory=Radiators)
    sleeper_spacing_m: float = 0.6
    wheel_power_per_r2: np.ndarray | None = None
    rail_outline: object = field(default=None, compare=False)
    wheel_power_by_family: dict[str, np.ndarray] | None = field(default=None, compare=False)

    @property
    def band_hz(self) -> np.ndarray:
        """Nominal band centres [Hz]."""
        return np.asarray(self.bands.nominal_hz, dtype=float)


def _band_mean(x: np.ndarray, per_band: int) -> np.ndarray:
    return np.asarray(x.reshape(-1, per_band).mean(axis=1))


def _interp_log(f_new: np.ndarray, f: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Linear interpolation of log y in log f, y > 0 (ends held)."""
    return np.asarray(np.exp(np.interp(np.log(f_new), np.log(f), np.log(y))))


def _effective_length(integral: np.ndarray, v0: np.ndarray, decay_db_per_m: np.ndarray,
                      per_band: int) -> np.ndarray:
    """The effective length int |v|^2 dx / |v(0)|^2 [m] (eq. N7's where v(0) vanishes)."""
    fallback = integrated_square_decay(np.ones(len(v0)), np.repeat(decay_db_per_m, per_band))
    a2 = np.abs(v0) ** 2
    ok = a2 > 1e-30 * max(float(a2.max()), 1e-300)
    return np.asarray(np.where(ok, integral / np.where(ok, a2, 1.0), fallback))


def cnossos_diameter_mm(contact: Contact) -> int:
    """The CNOSSOS-EU wheel diameter [mm] of ``contact`` (2 x its rolling radius).

    Raises:
        ValueError: a radius whose diameter has no CNOSSOS-EU wheel transfer function.
    """
    d = int(round(2000 * contact.wheel_radius_m))
    if d not in CNOSSOS_WHEEL_DIAMETERS_MM:
        raise ValueError(f"wheel='cnossos' needs a wheel diameter with a CNOSSOS-EU transfer "
                         f"function {CNOSSOS_WHEEL_DIAMETERS_MM} mm, got wheel_radius_m = "
                         f"{contact.wheel_radius_m:g} ({d} mm)")
    return d


def track_response(track: TrackModel, contact: Contact | None = None,
                   radiators: Radiators | None = None, bands: ThirdOctaveBands | None = None,
                   points_per_band: int = 6, method: str = "decay",
                   x_max_m: float = 80.0, dx_m: float = 0.02,
                   wheel_points_per_band: int = 1600, interaction_model: str = "coupled",
                   lateral: str = "mindlin") -> TrackNoiseResponse:
    """The track's share of the chain: per band, sound power per unit roughness.

    The rail's receptances (smooth in frequency on a smeared track) are computed at
    ``points_per_band`` frequencies per band; the interaction (eqs. N3-N5) with the wheel, whose
    modes are sharp (eq. W2, loss factor ~1e-3), is evaluated on a finer grid of
    ``wheel_points_per_band`` per band onto which the rail's point receptance and its integrals
    int |alpha(x)|^2 dx are interpolated (linear in log f). Band values are means over that grid.

    ``interaction_model="coupled"`` (default, for the wheels with modes, "fe" and "modal") solves
    the vertical-lateral contact of :mod:`railbeam.noise.interaction2` (eqs. I1-I2: the normal
    and, per ``lateral``, the tangential contact spring; the wheel's 2 x 2 receptance radial and
    axial) and radiates the wheel for both forces; the rail's vertical velocity at the contact
    and its lateral velocity at the head side then scale the rail's integrals int |v|^2 dx
    through the effective lengths int |alpha(x)|^2 dx / |alpha(0)|^2 of eq. (N7) (or of the
    trapezoid). ``"vertical"`` is the scalar interaction of eqs. (N3)-(N5), the vertical force
    alone (the mass-only and CNOSSOS wheels always use it: they have no axial receptance).

    Args:
        track: a 7-DOF ``TrackModel``, smeared or discrete supports (see
            :func:`rail_receptances`).
        contact: wheel-rail contact and wheel (default :class:`Contact`: the modal wheel).
        radiators: radiating geometry (default :class:`Radiators`).
        bands: bands (default 100 Hz - 5 kHz).
        points_per_band: log-spaced frequencies per band for the rail's receptances.
        method: "decay" (eq. N7 with the model's own EN 15461 decay rates) or "numerical"
            (the trapezoidal integral of the model's transfer responses up to ``x_max_m``).
        x_max_m: integration range of "numerical" [m].
        dx_m: integration step of "numerical" [m].
        wheel_points_per_band: frequencies per band of the interaction (>= points_per_band).
        interaction_model: "coupled" (default) or "vertical" (see above).
        lateral: the tangential contact of the coupled interaction ("mindlin", "rigid" or
            "free"; :data:`railbeam.noise.interaction2.LATERAL_CONTACT_OPTIONS` but "creep", which
            depends on the speed).

    Returns:
        :class:`TrackNoiseResponse`.

    Raises:
        ValueError: an unknown ``method``, too few wheel points or a track the chain cannot use.
    """
    if method not in ("decay", "numerical"):
        raise ValueError(f"method must be 'decay' or 'numerical', got {method!r}")
    if interaction_model not in ("coupled", "vertical"):
        raise ValueError(f"interaction_model must be 'coupled' or 'vertical', got "
                         f"{interaction_model!r}")
    if lateral not in ("mindlin", "rigid", "free"):
        raise ValueError(f"lateral must be 'mindlin', 'rigid' or 'free' (the chain's response "
                         f"does not depend on the speed, creep does), got {lateral!r}")
    if wheel_points_per_band < points_per_band:
        raise ValueError(f"wheel_points_per_band ({wheel_points_per_band}) must be >= "
                         f"points_per_band ({points_per_band})")
    c = contact if contact is not None else Contact()
    rad = radiators if radiators is not None else Radiators()
    b = bands if bands is not None else third_octave_bands(100.0, 5000.0)
    f = b.sample(points_per_band).ravel()
    x = np.arange(dx_m, x_max_m + dx_m / 2, dx_m) if method == "numerical" else None
    rr = rail_receptances(track, f, c, x)
    resp = track.band_response(b, points_per_band=points_per_band)
    decay = {d: np.asarray(resp.decay_db_per_m[d], float) for d in ("vertical", "lateral")}
    # int |alpha(x)|^2 dx per unit force [m (m/N)^2]: eq. (N7) or the trapezoid
    if method == "decay":
        per = {d: np.repeat(decay[d], points_per_band) for d in decay}
        jv = integrated_square_decay(rr.vertical, per["vertical"])
        jl = integrated_square_decay(rr.lateral, per["lateral"])
    else:
        assert rr.vertical_x is not None and rr.lateral_x is not None and x is not None
        jv = integrated_square_numerical(rr.vertical, rr.vertical_x, x)
        jl = integrated_square_numerical(rr.lateral, rr.lateral_x, x)
    ff = b.sample(wheel_points_per_band).ravel()
    n = wheel_points_per_band
    if interaction_model == "coupled" and c.wheel in ("fe", "modal"):
        from railbeam.noise.coupled_chain import default_wheel_modes, rail_side
        from railbeam.noise.interaction2 import coupled_interaction
        from railbeam.noise.wheel_fe_modes import FEWheel
        from railbeam.noise.wheel_radiation import wheel_sound_power

        wm = default_wheel_modes(c)
        rail = rail_side(track, c, f, ff, lateral)
        alpha_w = wm.receptance_matrix(ff)  # once: the coupled contact and the shares
        cpl = coupled_interaction(rail.alpha_rail, alpha_w, rail.contact_stiffness, ff,
                                  rail.alpha_head)
        act = interaction(rail.alpha_rail[:, 0, 0], alpha_w[:, 0, 0],
                          c.contact_receptance(ff), ff)  # the vertical shares
        assert cpl.rail_lateral_head is not None
        length_v = _interp_log(ff, f, _effective_length(jv, rr.vertical, decay["vertical"],
                                                         points_per_band))
        length_l = _interp_log(ff, f, _effective_length(jl, rr.lateral, decay["lateral"],
                                                         points_per_band))
        iv = np.abs(cpl.rail_velocity[:, 0]) ** 2 * length_v
        il = np.abs(cpl.rail_lateral_head) ** 2 * length_l
        sleeper = np.abs(interpolate_complex_log_f(ff, f, rr.sleeper_transfer)) ** 2 * iv
        wheel_v2 = np.abs(cpl.wheel_velocity[:, 0]) ** 2
        wm_data = c.wheel_model
        power = wm_data.radiated_power(ff, -cpl.force) if isinstance(wm_data, FEWheel) \
            else wheel_sound_power(wm, ff, -cpl.force)
        wheel_band = _band_mean(power.total, n)
        by_family = {k: _band_mean(v, n) for k, v in (power.by_family | power.rigid_parts
                                                      ).items()}
    else:
        alpha_r = interpolate_complex_log_f(ff, f, rr.vertical)
        act = interaction(alpha_r, c.wheel_receptance(ff), c.contact_receptance(ff), ff)
        force2 = np.abs(act.rail_vertical / (1j * 2 * np.pi * ff * alpha_r)) ** 2  # |F / r|^2
        w2f2 = (2 * np.pi * ff) ** 2 * force2
        iv = w2f2 * _interp_log(ff, f, jv)
        il = w2f2 * _interp_log(ff, f, jl)
        sleeper = w2f2 * _interp_log(ff, f, np.abs(rr.sleeper_transfer) ** 2 * jv)
        wheel_v2 = np.abs(act.wheel) ** 2
        if c.wheel == "cnossos":  # radiated power per unit roughness from the Directive's table
            wheel_band = cnossos_wheel_power(b.nominal_hz, cnossos_diameter_mm(c))
        else:
            wheel_band = _band_mean(c.wheel_power(ff, np.sqrt(force2)), n)
        by_family = None
    v2 = {"rail_vertical": _band_mean(iv, n), "rail_lateral": _band_mean(il, n),
          "sleeper": _band_mean(sleeper, n)}
    shares = {"rail": _band_mean(act.share_rail, n), "wheel": _band_mean(act.share_wheel, n),
              "contact": _band_mean(act.share_contact, n)}
    outline = None
    if rad.rail_model == "bem":
        outline = section_outline(track.section)
        if outline is None:
            raise ValueError("Radiators(rail_model='bem') radiates the rail's outline, but the "
                             "track's section has none: build it with RailSection.from_outline "
                             "or a library rail, or use Radiators(rail_model='cylinder')")
    return TrackNoiseResponse(b, v2, _band_mean(wheel_v2, n), decay, shares, c, rad,
                              track.params.sleeper_spacing, wheel_band, outline, by_family)


@dataclass(frozen=True)
class NoisePrediction:
    """Sound power per band of each component for each pass-by.

    band_hz : (nb,) nominal centres; speed_m_s : (np,)
    power_w : {component: (np, nb)} unweighted sound power [W] per wheel-rail contact
    roughness_db : (np, nb) effective roughness of eq. (N1) [dB re 1 um]
    wheel_velocity_db : (np, nb) wheel velocity level at the contact [dB re 1e-9 m/s]
    """

    band_hz: np.ndarray
    speed_m_s: np.ndarray
    power_w: dict[str, np.ndarray]
    roughness_db: np.ndarray
    wheel_velocity_db: np.ndarray

    def level_db(self, component: str | None = None, a_weighted: bool = True) -> np.ndarray:
        """Band sound power levels [dB re 1 pW] of one component (None: their sum), (np, nb)."""
        w = sum(self.power_w.values()) if component is None else self.power_w[component]
        lev = power_level_db(np.asarray(w))
        return lev + a_weighting_db(self.band_hz) if a_weighted else lev

    def total_dba(self, band_range_hz: tuple[float, float] = (160.0, 5000.0)) -> np.ndarray:
        """A-weighted total over the bands in ``band_range_hz`` [dB(A) re 1 pW], (np,)."""
        keep = (self.band_hz >= band_range_hz[0]) & (self.band_hz <= band_range_hz[1])
        return np.asarray(energy_sum_db(self.level_db()[:, keep], axis=-1))

    def shape_db(self, band_range_hz: tuple[float, float] = (160.0, 5000.0)) -> np.ndarray:
        """A-weighted band levels minus the A-weighted total over ``band_range_hz`` (np, nb)."""
        return np.asarray(self.level_db() - self.total_dba(band_range_hz)[:, None])

    def dominant(self) -> np.ndarray:
        """Name of the loudest component per band, (np, nb) strings."""
        stack = np.stack([self.power_w[c] for c in COMPONENTS])
        return np.asarray(np.array(COMPONENTS)[np.argmax(stack, axis=0)])


def power_per_roughness(response: TrackNoiseResponse) -> dict[str, np.ndarray]:
    """Each component's sound power per unit mean-square roughness, per band [W/m^2] (nb,).

    Eqs. (N9) and (N11) for rail and sleeper, the response's wheel power (eq. W4, or the
    CNOSSOS-EU table for ``wheel="cnossos"``; zero for a response built without it); per
    wheel-rail contact. :func:`predict` multiplies these by the effective roughness.
    """
    fc = response.band_hz
    rad = response.radiators
    if rad.rail_model == "bem":
        from railbeam.noise.rail_radiation import rail_power_per_m_at

        outline = "60E1" if response.rail_outline is None else response.rail_outline
        rail = {d: rail_power_per_m_at(fc, d, rad.rail_ground, outline)  # type: ignore[arg-type]
                * response.v2_per_r2[f"rail_{d}"] for d in ("vertical", "lateral")}
    else:
        rail = {"vertical": rail_power(fc, response.v2_per_r2["rail_vertical"],
                                       rad.rail_radius_vertical_m),
                "lateral": rail_power(fc, response.v2_per_r2["rail_lateral"],
                                      rad.rail_radius_lateral_m)}
    out = {"rail_vertical": rail["vertical"], "rail_lateral": rail["lateral"],
           "sleeper": sleeper_power(fc, response.v2_per_r2["sleeper"], np.ones_like(fc),
                                    rad.sleeper_area_m2, response.sleeper_spacing_m)}
    w = response.wheel_power_per_r2
    out["wheel"] = np.zeros_like(fc) if w is None else np.asarray(w, dtype=float)
    return out


def check_roughness_coverage(rail_roughness: RoughnessSpectrum, band_hz: np.ndarray,
                             speeds_m_s: np.ndarray) -> None:
    """Refuse bands none of which the rail roughness data reach at some speed.

    The roughness exciting the band f at speed v is read at the wavelength v / f; if no band's
    wavelength lies within the measured ones, every level would be an extrapolated end level
    (``--band-range 1,2`` gave -123 dB(A) without a word).

    Raises:
        ValueError: naming the bands, the speed, the data's wavelength range and the bands
            it covers at that speed.
    """
    fc = np.asarray(band_hz, dtype=float)
    lam = rail_roughness.wavelength_m
    for v in np.atleast_1d(np.asarray(speeds_m_s, dtype=float)).tolist():
        if not np.any(wavelength_coverage(rail_roughness, fc, v)):
            label = f" ({rail_roughness.label})" if rail_roughness.label else ""
            raise ValueError(
                f"no band of {fc[0]:g}-{fc[-1]:g} Hz has rail roughness data at "
                f"{v * 3.6:g} km/h: their wavelengths v / f, {100 * v / fc[-1]:.4g}-"
                f"{100 * v / fc[0]:.4g} cm, lie outside the data's {100 * lam[0]:.4g}-"
                f"{100 * lam[-1]:.4g} cm{label}, which cover the bands "
                f"{v / lam[-1]:.4g}-{v / lam[0]:.4g} Hz at this speed")


def predict(response: TrackNoiseResponse, rail_roughness: RoughnessSpectrum,
            speeds_m_s: np.ndarray | float,
            wheel_roughness_db: float | np.ndarray = DEFAULT_WHEEL_ROUGHNESS_DB
            ) -> NoisePrediction:
    """Sound power of each component for pass-bys at the given speeds, vectorised.

    Args:
        response: the track's response (:func:`track_response`).
        rail_roughness: measured rail roughness (wavelength bands).
        speeds_m_s: train speed(s) [m/s], each in (0, 150].
        wheel_roughness_db: wheel roughness [dB re 1 um], a level or one per band.

    Returns:
        :class:`NoisePrediction` with np = number of speeds.

    Raises:
        ValueError: a speed outside (0, 150] m/s, or a speed at which no band's wavelength v / f
            lies in the rail roughness data (:func:`check_roughness_coverage`: the bands, the
            data's wavelengths and the bands they cover are named). Bands partly outside the
            data take the end level (:meth:`RoughnessSpectrum.at_wavelength`; which ones:
            :func:`railbeam.noise.excitation.wavelength_coverage`).
    """
    v = np.atleast_1d(np.asarray(speeds_m_s, dtype=float))
    if v.ndim != 1 or np.any(~np.isfinite(v)) or np.any(v <= 0) or np.any(v > 150):
        raise ValueError("speeds_m_s must be finite speeds in (0, 150] m/s")
    b = response.bands
    fc = response.band_hz
    check_roughness_coverage(rail_roughness, fc, v)
    a = response.contact.patch_radius_m
    rail = rail_roughness.at_wavelength(v[:, None] / fc[None, :])  # lambda = v / f  (np, nb)
    if response.contact.filter_model == "circle":
        filt = band_contact_filter_db(b.lower_hz, b.upper_hz, v, a)  # (np, nb)
    else:  # the ellipse or distributed filter of railbeam.noise.contact
        filt = band_filter_db(b.lower_hz, b.upper_hz, v, response.contact.ellipse,
                              response.contact.filter_model)
    l_eff = effective_roughness_db(rail, wheel_roughness_db, filt)
    r2 = (1e-6 * 10 ** (l_eff / 20)) ** 2  # rms roughness^2 [m^2]
    pw = {c: w * r2 for c, w in power_per_roughness(response).items()}
    wheel_db = 10 * np.log10(response.wheel_v2_per_r2 * r2 / 1e-18)
    return NoisePrediction(fc, v, pw, l_eff, wheel_db)

