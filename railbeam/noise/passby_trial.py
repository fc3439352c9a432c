"""The Niederwangen pass-bys through the microphone model (issue 27, point 1).

For each section and pass-by: the chain's sound power per wheel-rail contact at the section's
speed (:func:`railbeam.noise.chain.predict`), every wheel of the train where and when the axle
detection saw it (:func:`railbeam.noise.train.axles`), the section's boundary microphone
(:func:`section_microphone`), the modelled decay rates of the section's track for both rails
(one fitted track per section: near and far rail alike) and the ``full`` interval of the
recording: the band Leq at the microphone (:class:`TrialLevels`), comparable in absolute terms
with the measured levels of ``niederwangen_passby.csv``.

Stated simplifications: the same power for every wheel of a pass-by (the powered bogies' larger
wheels and their own roughness are not modelled), no Doppler shift, no shielding of the far rail
by the near rail and the wheels, no background noise in the model (the recordings carry some
before and after the train), the rail's and the sleeper's far-field patterns at 2.3 m (the
source report: far field from the 160 Hz band up). The measured total sums 100 Hz - 8 kHz, the
comparison here 160 Hz - 5 kHz (:data:`railbeam.noise.trial.EFFECT_BANDS_HZ`) on both sides.

Example:
    >>> site = load_site()
    >>> m = section_microphone("B5", site)
    >>> (m.distance_m, m.height_m, m.boundary_gain_db)
    (2.33, 0.7, 6.0)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from railbeam.noise.chain import TrackNoiseResponse, predict
from railbeam.noise.effects import PredictedEffect
from railbeam.noise.excitation import DEFAULT_WHEEL_ROUGHNESS_DB, RoughnessSpectrum
from railbeam.noise.passby import (
    Ground,
    Microphone,
    PassbyModel,
    SourceType,
    default_sources,
)
from railbeam.noise.radiation import a_weighting_db
from railbeam.noise.train import Site, axles, load_site
from railbeam.noise.trial import (
    DAMPER_SECTIONS,
    EFFECT_BANDS_HZ,
    REFERENCE,
    TRAIN_TYPES,
    Passbys,
    load_passbys,
)


def section_microphone(section: str, site: Site | None = None) -> Microphone:
    """The boundary microphone of ``section`` (B2..B5) as the Empa report places it."""
    s = site if site is not None else load_site()
    if section not in s.distance_from_near_rail_m:
        raise ValueError(f"no microphone position for section {section!r} "
                         f"(have {sorted(s.distance_from_near_rail_m)})")
    return Microphone(s.distance_from_near_rail_m[section], s.height_above_rail_head_m,
                      s.boundary_gain_db)


def site_sources(response: TrackNoiseResponse, site: Site | None = None,
                 rail_directivity: str = "bem", wheel_directivity: str = "bem"
                 ) -> dict[str, SourceType]:
    """The default source types at the site's heights, the chain's wheel and sleeper radii.

    ``rail_directivity``: see :func:`railbeam.noise.passby.default_sources` (default the rail's
    60E1 BEM pattern; "cylinder" the cos^2 / sin^2 patterns). ``wheel_directivity``: "bem"
    (default): the FE wheel's far-field pattern about the axle from its boundary elements, the
    families weighted per band by their power in ``response``
    (:func:`railbeam.noise.wheel_radiation_bem.wheel_directivity_table`; both wheels of an axle
    take the near-side orientation, the field side toward the microphone -- the pattern's
    front-back asymmetry is small, an approximation); "monopole" the first version's. A
    response without per-family wheel powers (the vertical interaction, the ring or the
    CNOSSOS wheel) keeps the monopole.
    """
    if wheel_directivity not in ("bem", "monopole"):
        raise ValueError(f"wheel_directivity must be 'bem' or 'monopole', got "
                         f"{wheel_directivity!r}")
    s = site if site is not None else load_site()
    tables = None
    by_family = response.wheel_power_by_family
    from railbeam.noise.wheel_fe_modes import FEWheel

    wheel = response.contact.wheel_model
    if wheel_directivity == "bem" and by_family is not None and isinstance(wheel, FEWheel) \
            and wheel.radiation == "bem":
        from railbeam.noise.wheel_bem_cache import wheel_directivity_table

        tables = {"wheel": wheel_directivity_table(by_family, response.band_hz)}
    return default_sources(s.rail_source_depth_m, s.sleeper_top_depth_m,
                           response.contact.wheel_radius_m, response.radiators.sleeper_area_m2,
                           rail_directivity, tables)


def section_model(response: TrackNoiseResponse, section: str, ground: Ground | None = None,
                  sources: Mapping[str, SourceType] | None = None,
                  microphone: Microphone | None = None, site: Site | None = None,
                  half_length_m: float = 200.0) -> PassbyModel:
    """The microphone model of one section for the chain's track part ``response``.

    Args:
        response: the section's track response (bands and modelled decay rates).
        section: "B2".."B5" (its microphone, unless ``microphone`` is given).
        ground: default a reflecting ballast at the sleeper top (the site's depth).
        sources: default :func:`site_sources`.
        microphone: default :func:`section_microphone`.
        site: default :func:`railbeam.noise.train.load_site`.
        half_length_m: half length of the grid along the track [m] (beyond it C ~ 1/u^2).
    """
    s = site if site is not None else load_site()
    return PassbyModel(response.band_hz, response.decay_db_per_m,
                       microphone if microphone is not None else section_microphone(section, s),
                       ground if ground is not None else Ground("reflecting",
                                                                s.sleeper_top_depth_m),
                       s.rail_spacing_m,
                       sources if sources is not None else site_sources(response, s),
                       half_length_m)


@dataclass(frozen=True)
class TrialLevels:
    """Modelled full-interval band Leq of one section for every pass-by.

    band_hz : (nb,) the response's bands; passby, train_type : (n,)
    leq_db : {source type: (n, nb)} unweighted band Leq at the microphone [dB re 20 uPa]
    """

    section: str
    band_hz: np.ndarray
    passby: np.ndarray
    train_type: np.ndarray
    leq_db: dict[str, np.ndarray]

    def leq_dba(self, source: str | None = None) -> np.ndarray:
        """A-weighted band Leq of one source type (None: their energy sum), (n, nb)."""
        if source is None:
            lev = 10 * np.log10(sum(10 ** (v / 10) for v in self.leq_db.values()))
        else:
            lev = self.leq_db[source]
        return np.asarray(lev + a_weighting_db(self.band_hz))

    def effect_bands(self, source: str | None = None) -> np.ndarray:
        """:meth:`leq_dba` at :data:`~railbeam.noise.trial.EFFECT_BANDS_HZ`, (n, 16)."""
        keep = np.isin(np.round(self.band_hz), EFFECT_BANDS_HZ)
        return np.asarray(self.leq_dba(source)[:, keep])

    def total_dba(self, source: str | None = None) -> np.ndarray:
        """A-weighted total over the effect bands (160 Hz - 5 kHz) [dB(A)], (n,)."""
        return np.asarray(10 * np.log10(np.sum(10 ** (self.effect_bands(source) / 10), axis=1)))


def section_levels(model: PassbyModel, response: TrackNoiseResponse,
                   roughness: RoughnessSpectrum, section: str, passbys: Passbys | None = None,
                   wheel_roughness_db: float | np.ndarray = DEFAULT_WHEEL_ROUGHNESS_DB
                   ) -> TrialLevels:
    """Every pass-by over one section through ``model`` (loops over pass-bys only)."""
    pb = passbys if passbys is not None else load_passbys()
    speeds = pb.speed_of(section)
    pred = predict(response, roughness, speeds / 3.6, wheel_roughness_db)
    rows: dict[str, list[np.ndarray]] = {c: [] for c in pred.power_w}
    for i, pid in enumerate(pb.passby):
        ax = axles(int(pid), section, float(speeds[i]))
        lev = model.exposure({c: w[i] for c, w in pred.power_w.items()}, ax.time_s,
                             ax.speed_m_s, ax.interval_s)
        for c in rows:
            rows[c].append(lev.leq_db(c))
    return TrialLevels(section, model.band_hz, pb.passby, pb.train_type,
                       {c: np.array(v) for c, v in rows.items()})


def trial_levels(responses: Mapping[str, TrackNoiseResponse],
                 roughness: Mapping[str, RoughnessSpectrum], passbys: Passbys | None = None,
                 wheel_roughness_db: float | np.ndarray = DEFAULT_WHEEL_ROUGHNESS_DB,
                 ground: Ground | None = None, rail_directivity: str = "bem"
                 ) -> dict[str, TrialLevels]:
    """:func:`section_levels` for every section in ``responses`` (each its own roughness).

    ``rail_directivity``: the rail sources' pattern (:func:`site_sources`).
    """
    pb = passbys if passbys is not None else load_passbys()
    missing = [s for s in responses if s not in roughness]
    if missing:
        raise ValueError(f"roughness lacks section(s) {missing}")
    return {s: section_levels(section_model(r, s, ground,
                                            site_sources(r, rail_directivity=rail_directivity)),
                              r, roughness[s], s, pb, wheel_roughness_db)
            for s, r in responses.items()}


@dataclass(frozen=True)
class AbsoluteComparison:
    """Modelled minus measured, one section (A-weighted, 160 Hz - 5 kHz).

    total_error_dba : (n,) per pass-by; band_error_db : (n, 16);
    by_train_type : {type: mean total error}; shape_rms_db : rms over pass-bys and bands of the
    spectral shapes' difference (each normalised to its own total).
    """

    section: str
    total_error_dba: np.ndarray
    band_error_db: np.ndarray
    by_train_type: dict[str, float]
    shape_rms_db: float


def absolute_comparison(levels: TrialLevels, passbys: Passbys | None = None
                        ) -> AbsoluteComparison:
    """The modelled levels of one section against its measured ones."""
    pb = passbys if passbys is not None else load_passbys()
    meas = pb.band_dba[levels.section]
    mod = levels.effect_bands()
    band_err = mod - meas
    tot = levels.total_dba() - 10 * np.log10(np.sum(10 ** (meas / 10), axis=1))
    shape = band_err - tot[:, None]
    by_type = {t: float(tot[pb.train_type == t].mean()) for t in TRAIN_TYPES
               if np.any(pb.train_type == t)}
    return AbsoluteComparison(levels.section, tot, band_err, by_type,
                              float(np.sqrt(np.mean(shape**2))))


def microphone_effects(levels: Mapping[str, TrialLevels], passbys: Passbys | None = None
                       ) -> list[PredictedEffect]:
    """The damper effects at the microphones: variant ``"microphone"``.

    B5 minus each damper section, per pass-by, A-weighted over the effect bands (160 Hz - 5 kHz)
    and per band, mean per train type -- the measured effects' definition
    (:func:`railbeam.noise.trial.measured_effects`), here from modelled microphone levels.

    Raises:
        ValueError: ``levels`` lacks B5 or a damper section.
    """
    pb = passbys if passbys is not None else load_passbys()
    need = (REFERENCE, *DAMPER_SECTIONS)
    miss = [s for s in need if s not in levels]
    if miss:
        raise ValueError(f"levels lacks section(s) {miss} (need {list(need)})")
    ref = levels[REFERENCE]
    out = []
    for s, product in DAMPER_SECTIONS.items():
        d = ref.total_dba() - levels[s].total_dba()
        band = ref.effect_bands() - levels[s].effect_bands()
        for t in TRAIN_TYPES:
            m = pb.train_type == t
            n = int(m.sum())
            out.append(PredictedEffect(s, product, t, "microphone", n, float(d[m].mean()),
                                       float(d[m].std(ddof=1)) if n > 1 else float("nan"),
                                       band[m].mean(axis=0), d[m]))
    return out
