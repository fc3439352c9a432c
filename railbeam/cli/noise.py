"""``railbeam noise`` (see :mod:`railbeam.cli`): the rolling-noise chain of a user's track file.

Per one-third octave band, for one train speed: the rail and wheel roughness at the wavelength
lambda = v / f, the contact filter and the effective roughness (eqs. N1-N2 of
:mod:`railbeam.noise.excitation`), and the A-weighted sound power level of every component the
prediction reports (:attr:`railbeam.noise.NoisePrediction.power_w`: today rail vertical, rail
lateral and sleeper; a component added to the library later gets its columns without a change
here) with their energy sum. A track file with a ``[damper]`` gets the same levels of the track
without it and the reduction (without minus with), as ``railbeam track`` writes the decay rates
with and without the damper.

Roughness files (``--rail-roughness``, ``--wheel-roughness``): CSV, ``#`` comment lines, a header
row with the columns ``wavelength_cm`` (one-third octave band centre wavelength [cm]) and
``roughness_db_re_1um`` (band level L_r = 20 log10(r_rms / 1 um) [dB re 1 um]), one row per band;
other columns are ignored. A file with the further columns ``section``, ``measured_by``,
``campaign`` and ``curve_id`` (the format of ``data/niederwangen_roughness.csv``) is read by
:func:`railbeam.noise.load_rail_roughness` instead: the energy mean of the curves of
``--rail-section``. Outside the file's wavelength range the end level is held (the
``rail_roughness_outside_data`` column says where, and a warning names the bands).

Default rail roughness: the MEASURED roughness of the Niederwangen reference section B5 (both
firms, all campaigns, energy mean; ``data/niederwangen_roughness.csv``, CC0), kept as the default
because it is a real track's roughness (the limit spectrum below is an upper bound for a smooth
reference track, not a typical rail). ``--rail-roughness iso3095`` (the keyword; a file of that
name is ``./iso3095``) takes the limit spectrum instead: the CNOSSOS-EU rail roughness row "E"
labelled "EN ISO 3095:2013" (Directive (EU) 2015/996 Table G-1 as amended by Delegated Directive
(EU) 2021/1226, ``data/cnossos_eu_railway.csv``, :func:`railbeam.noise.cnossos.rail_roughness`;
the standard itself could not be read here). Default wheel roughness: the library's flat
:data:`railbeam.noise.DEFAULT_WHEEL_ROUGHNESS_DB` (an assumption stated there).
"""

from __future__ import annotations

import argparse
import csv
import io
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from railbeam.cli.common import _float, _numbers, _track_inputs
from railbeam.cli.formats import (  # the roughness file's columns are defined with their doc
    ROUGHNESS_COLUMNS,
    SECTION_COLUMNS,
    noise_equations_text,
    roughness_help,
)
from railbeam.track.io import check_output_paths, output_kind, write_text_atomic

#: Smallest and largest --speed [km/h]: the library's 0.1-150 m/s (railbeam.noise.excitation).
MIN_SPEED_KMH = 0.36
MAX_SPEED_KMH = 540.0
#: --rail-roughness keyword for the EN ISO 3095:2013 limit spectrum of CNOSSOS-EU (row "E").
ISO3095 = "iso3095"
#: Default --rail-section of a roughness file in the Niederwangen format.
DEFAULT_SECTION = "B5"
#: Unit suffix of the sound power level columns.
LEVEL = "sound_power_dba_re_1pw"


#: How the header names each wheel of :class:`railbeam.noise.Contact` (``wheel=``).
_WHEEL_TEXT = {"fe": "FE wheel: unsprung mass and the axisymmetric finite-element 920 mm wheel's "
                     "modes, every family, railbeam.noise.wheel_fe_modes",
               "modal": "modal ring wheel: unsprung mass and radial ring modes, "
                        "railbeam.noise.wheel",
               "mass": "mass-only wheel",
               "cnossos": "mass-only interaction, radiation from CNOSSOS-EU L_H,VEH"}


def parse_speed_kmh(text: str) -> float:
    """The --speed [km/h] as a float in [MIN_SPEED_KMH, MAX_SPEED_KMH].

    Raises:
        ValueError: not a number, not finite, not positive or above the limit.
    """
    v = _float(text, "--speed")
    if not np.isfinite(v) or not MIN_SPEED_KMH <= v <= MAX_SPEED_KMH:
        raise ValueError(f"--speed must be a train speed in km/h, {MIN_SPEED_KMH:g} <= speed "
                         f"<= {MAX_SPEED_KMH:g} (0.1-150 m/s), got {text!r}")
    return v


def read_roughness_csv(path: Path, section: str | None = None) -> Any:
    """A roughness spectrum from a CSV file (format: the module docstring).

    A simple file (``wavelength_cm``, ``roughness_db_re_1um``) is read by
    :func:`railbeam.noise.read_roughness_file` (errors name the line and the column); a file
    in the Niederwangen format goes to :func:`railbeam.noise.load_rail_roughness`.

    Args:
        path: the CSV file.
        section: the section of a Niederwangen-format file (None: ``DEFAULT_SECTION``); an
            error for a simple file.

    Returns:
        The :class:`railbeam.noise.RoughnessSpectrum`.

    Raises:
        ValueError: a missing column, a cell that is not a finite number, a wavelength given
            twice, fewer than two bands, values out of range, a file that is not UTF-8 text
            (each naming the file).
        OSError: the file cannot be read.
    """
    from railbeam._validate import read_bytes_limited
    from railbeam.noise import load_rail_roughness, read_roughness_file

    try:
        text = read_bytes_limited(path).decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a UTF-8 text file ({exc})") from None
    rows = list(csv.DictReader(io.StringIO(
        "".join(line for line in text.splitlines(keepends=True) if not line.startswith("#")))))
    header = set(rows[0]) if rows else set()
    if all(c in header for c in (*ROUGHNESS_COLUMNS, *SECTION_COLUMNS)):
        return load_rail_roughness(section or DEFAULT_SECTION, path=path)
    if section is not None:
        raise ValueError(f"--rail-section applies to a roughness file with the columns "
                         f"{', '.join(SECTION_COLUMNS)}; {path} has none of them")
    return read_roughness_file(path)  # errors name the line and the file's own columns


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _wheel_roughness(text: str | None) -> tuple[Callable[[np.ndarray], np.ndarray], str]:
    """--wheel-roughness: a flat level [dB re 1 um] or a roughness file.

    Returns:
        (levels at wavelengths [m], description).
    """
    from railbeam.noise import DEFAULT_WHEEL_ROUGHNESS_DB

    if text is None:
        flat = float(DEFAULT_WHEEL_ROUGHNESS_DB)
        return ((lambda lam: np.full(np.shape(lam), flat)),
                f"flat {flat:g} dB re 1 um (the library's DEFAULT_WHEEL_ROUGHNESS_DB, an "
                "assumption for disc-braked wheels)")
    if not _is_number(text):
        spec = read_roughness_csv(Path(text))
        return spec.at_wavelength, f"{text} (end levels held outside its wavelengths)"
    flat = float(text)
    if not np.isfinite(flat) or abs(flat) > 100:
        raise ValueError(f"--wheel-roughness must be a level in [-100, 100] dB re 1 um or a "
                         f"roughness file, got {text!r}")
    return (lambda lam: np.full(np.shape(lam), flat)), f"flat {flat:g} dB re 1 um (given)"


def _check_out(args: argparse.Namespace, inputs: list[Path]) -> None:
    """--out may not be an input or a directory; an existing regular file needs --force."""
    if args.out is None:
        return
    check_output_paths([("--out", args.out)], inputs)
    if output_kind(args.out) == "file" and not args.force:
        raise ValueError(f"--out {args.out} exists; pass --force to replace it")


def _noise(args: argparse.Namespace) -> int:
    from railbeam import __version__
    from railbeam._data import data_file
    from railbeam._validate import warn_plausible
    from railbeam.core.decay import third_octave_bands
    from railbeam.noise import Contact, Radiators, load_rail_roughness, predict
    from railbeam.noise.excitation import (
        band_contact_filter_db,
        wavelength_coverage,
    )
    from railbeam.noise.radiation import a_weighting_db
    from railbeam.track.trackfile import load_track

    path = Path(args.trackfile)
    if args.trackfile == "example" and not path.exists():
        path = Path(str(data_file("example_track.toml")))
    speed_kmh = parse_speed_kmh(args.speed)
    v = speed_kmh / 3.6
    b_lo, b_hi = _numbers(args.band_range, "--band-range", 2)
    if not 0 < b_lo <= b_hi < np.inf:
        raise ValueError(f"--band-range must satisfy 0 < lo <= hi, got {args.band_range!r}")
    rail_file = args.rail_roughness
    iso = rail_file is not None and str(rail_file) == ISO3095
    if iso:
        rail_file = None
    inputs = [path, *([rail_file] if rail_file is not None else [])]
    if args.wheel_roughness is not None and not _is_number(args.wheel_roughness):
        inputs.append(Path(args.wheel_roughness))
    _check_out(args, inputs)  # before reading anything: an output never replaces an input
    spec = load_track(path)
    _check_out(args, inputs + _track_inputs(spec, path))
    if spec.kind != "beam":
        raise ValueError(f"{path}: railbeam noise needs the paper's 7-DOF beam (model = "
                         f"\"beam\"), got model {spec.kind!r}: the chain uses its "
                         "vertical-lateral cross receptance, which a Timoshenko beam does not have")
    warn_plausible("--band-range upper band", b_hi, "frequency_hz")
    if rail_file is not None:
        rail = read_roughness_csv(rail_file, args.rail_section)
        rail_desc = f"{rail_file}: {rail.label}"
    elif iso:
        from railbeam.noise.cnossos import rail_roughness

        if args.rail_section is not None:
            raise ValueError(f"--rail-section applies to a roughness file in the Niederwangen "
                             f"format, not to --rail-roughness {ISO3095}")
        rail = rail_roughness("E")
        rail_desc = (f"{ISO3095}: {rail.label}, the limit spectrum as tabulated in Directive "
                     "(EU) 2015/996 Table G-1 as amended by (EU) 2021/1226 "
                     "(data/cnossos_eu_railway.csv)")
    else:
        if args.rail_section is not None:
            raise ValueError("--rail-section needs --rail-roughness (a file in the format of "
                             "data/niederwangen_roughness.csv)")
        rail = load_rail_roughness(DEFAULT_SECTION)
        rail_desc = (f"DEFAULT, measured: {rail.label}, data/niederwangen_roughness.csv (CC0); "
                     f"not a limit spectrum (for the ISO 3095 limit: --rail-roughness "
                     f"{ISO3095})")
    wheel_at, wheel_desc = _wheel_roughness(args.wheel_roughness)
    bands = third_octave_bands(b_lo, b_hi)
    fc = np.asarray(bands.nominal_hz, dtype=float)
    lam = v / fc
    wheel_db = wheel_at(lam)
    contact, radiators = Contact(), Radiators()
    from railbeam.core.points import section_outline

    if section_outline(spec.section) is None:  # a section from numbers alone: no outline
        radiators = Radiators(rail_model="cylinder")
        print(f"railbeam noise: the rail section of {spec.rail!r} has no outline for the "
              "rail's boundary elements: the rail radiates as equivalent cylinders "
              "(Radiators(rail_model='cylinder'))", file=sys.stderr)
    mic_distance_m, mic_height_m = _numbers(args.microphone, "--microphone", 2)
    from railbeam.noise.passby import Microphone

    if mic_distance_m < 1.507 / 2 + 0.3:
        raise ValueError(f"--microphone DISTANCE,HEIGHT: the distance from the track centre "
                         f"must be at least {1.507 / 2 + 0.3:g} m (0.3 m beyond the near rail), "
                         f"got {mic_distance_m:g} m")
    try:
        microphone = Microphone.from_track_centre(mic_distance_m, mic_height_m)
    except ValueError as exc:
        raise ValueError(f"--microphone {args.microphone!r} (distance from the track centre, "
                         f"height above the rail head): {exc}") from None
    resp_pair = _responses(spec, bands, contact, radiators)
    pred = predict(resp_pair[0], rail, v, wheel_db)
    without = None if resp_pair[1] is None else predict(resp_pair[1], rail, v, wheel_db)
    passby = _passby_leq(resp_pair[0], pred, microphone, args.train, speed_kmh)
    # the columns
    inside = wavelength_coverage(rail, fc, v)
    cols: dict[str, np.ndarray] = {
        "band_hz": fc, "wavelength_cm": 100.0 * lam,
        "rail_roughness_db_re_1um": rail.at_wavelength(lam),
        "rail_roughness_outside_data": ~inside,
        "wheel_roughness_db_re_1um": wheel_db,
        "contact_filter_db": band_contact_filter_db(bands.lower_hz, bands.upper_hz, v,
                                                    contact.patch_radius_m),
        "effective_roughness_db_re_1um": pred.roughness_db[0],
        "a_weighting_db": a_weighting_db(fc)}
    cols.update(_level_columns(pred, without))
    totals = _totals(cols, pred, without)
    if not np.all(inside):
        print(f"railbeam: warning: the rail roughness has no data at the wavelength v / f of "
              f"the bands {', '.join(f'{f:g}' for f in fc[~inside])} Hz at {speed_kmh:g} km/h "
              f"(it covers {100 * rail.wavelength_m[0]:g}-{100 * rail.wavelength_m[-1]:g} cm); "
              "the end level is held there (column rail_roughness_outside_data)",
              file=sys.stderr)
    wheel_text = _WHEEL_TEXT.get(contact.wheel, contact.wheel)
    sens_lines: list[str] = []
    sens_table: list[str] = []
    if args.sensitivity:
        from railbeam.cli.sensitivity import (
            format_sensitivity,
            run_table,
            sensitivity_runs,
            trial_overprediction,
        )

        plain_cache: dict[Any, Any] = {}  # the track without its damper, by support/contact

        def run(s: Any) -> Callable[[np.ndarray], tuple[float, float | None]]:
            resp = _responses(s, bands, contact, radiators, plain_cache)

            def at(w: np.ndarray) -> tuple[float, float | None]:
                p_, w_ = (None if r is None else predict(r, rail, v, w) for r in resp)
                t = _totals(_level_columns(p_, w_), p_, w_)
                return t[f"total_{LEVEL}"], t.get("damper_reduction_db")

            return at

        runs, notes = sensitivity_runs(spec, run, wheel_db)
        sens_lines = format_sensitivity(
            runs, notes, totals[f"total_{LEVEL}"], totals.get("damper_reduction_db"),
            trial_overprediction() if without is not None else None)
        sens_table = run_table(runs)
    header = [
        f"computed by railbeam {__version__} noise: rolling noise per one-third octave band "
        f"(railbeam.noise, a TWINS-type chain, simplified; {noise_equations_text()})",
        f"track file: {path}" + (f" ({spec.name})" if spec.name else "")
        + (f"; with the [damper] {spec.params.damper.name}".rstrip()
           if spec.params.damper is not None else ""),
        f"support: {support_text(spec)}",
        f"train speed: {speed_kmh:g} km/h = {v:.6g} m/s; wavelength_cm = 100 v / band_hz",
        f"rail roughness: {rail_desc}",
        f"wheel roughness: {wheel_desc}",
        f"wheel model: {wheel_text}",
        f"contact (assumptions, railbeam.noise.Contact): wheel load {contact.wheel_load_n:g} N, "
        f"wheel radius {contact.wheel_radius_m:g} m, unsprung mass {contact.wheel_mass_kg:g} kg "
        f"per wheel, contact offset {contact.contact_offset_m:g} m, Hertzian "
        f"patch radius {contact.patch_radius_m:.4g} m, stiffness "
        f"{contact.stiffness_n_per_m:.4g} N/m",
        "interaction: the coupled vertical-lateral contact (railbeam.noise.interaction2, "
        "Mindlin tangential spring; track_response interaction_model='coupled')",
        _radiators_text(radiators),
        "levels: sound power per wheel-rail contact (one wheel on one rail), A-weighted "
        "(IEC 61672-1, column a_weighting_db), dB re 1 pW; total = energy sum of the components"
        + ("; damper_reduction_db (and <component>_damper_reduction_db) = level without the "
           "damper minus with it: the saving" if without is not None else ""),
        f"totals over the bands {fc[0]:g}-{fc[-1]:g} Hz (energy sum): "
        + ", ".join(f"{k} = {val:.2f}" for k, val in totals.items()),
        passby_text(passby, mic_distance_m, mic_height_m, args.train, speed_kmh),
        *sens_lines,
    ]
    text = _format_csv(header, cols)
    summary = "\n".join([*_summary(speed_kmh, fc, spec, wheel_text, wheel_desc, totals, pred),
                         "  " + passby_text(passby, mic_distance_m, mic_height_m, args.train,
                                            speed_kmh), *sens_table, *sens_lines])
    if args.out is None:
        sys.stdout.write(text)
        print(summary, file=sys.stderr)
    else:
        write_text_atomic(args.out, text)
        print(f"{summary}\nwrote {args.out}")
    return 0


def _passby_leq(response: Any, pred: Any, microphone: Any, train: str, speed_kmh: float
                ) -> dict[str, float]:
    """The pass-by Leq [dB(A)] of ``train`` at ``microphone`` (reflecting ballast), by source.

    Every axle of the train type's reference train (:func:`railbeam.noise.train.reference_axles`)
    at ``speed_kmh``, the chain's powers per contact, the track's decay rates for both rails,
    integrated over the reference interval (5 s before the first axle to 5.5 s after the last).
    """
    from railbeam.noise.passby import Ground, PassbyModel
    from railbeam.noise.passby_trial import site_sources
    from railbeam.noise.radiation import a_weighting_db
    from railbeam.noise.train import load_site, reference_axles

    site = load_site()
    model = PassbyModel(response.band_hz, response.decay_db_per_m, microphone,
                        Ground("reflecting", site.sleeper_top_depth_m), site.rail_spacing_m,
                        site_sources(response, site))
    ax = reference_axles(train, speed_kmh)
    lev = model.exposure({c: w[0] for c, w in pred.power_w.items()}, ax.time_s, ax.speed_m_s,
                         ax.interval_s)
    aw = a_weighting_db(response.band_hz)
    out = {c: float(10 * np.log10(np.sum(10 ** ((lev.leq_db(c) + aw) / 10))))
           for c in pred.power_w}
    out["total"] = float(10 * np.log10(np.sum(10 ** ((lev.leq_db() + aw) / 10))))
    return out


def passby_text(leq: dict[str, float], distance_m: float, height_m: float, train: str,
                speed_kmh: float) -> str:
    """One line: the pass-by Leq at the microphone, total and by component."""
    parts = ", ".join(f"{c} {v:.1f}" for c, v in leq.items() if c != "total")
    return (f"pass-by Leq at the microphone {distance_m:g} m from the track centre, "
            f"{height_m:g} m above the rail head (free field, reflecting ballast; the {train} "
            f"reference train at {speed_kmh:g} km/h, railbeam.noise.train.reference_axles): "
            f"{leq['total']:.1f} dB(A) re 20 uPa ({parts})")


def _responses(spec: Any, bands: Any, contact: Any, radiators: Any,
               cache: dict[Any, Any] | None = None) -> tuple[Any, Any]:
    """The track's part of the chain on ``spec`` (beam model), with and without its damper.

    ``cache`` keeps the responses without the damper by support and contact position (they
    do not depend on the damper's form).
    """
    from railbeam.noise import track_response

    resp = track_response(spec.model(kind="beam"), contact, radiators, bands)
    if spec.params.damper is None:
        return resp, None
    key = (spec.support, spec.force_at if spec.support == "discrete" else None)
    if cache is None or key not in cache:
        plain = spec.model(spec.params.replace(damper=None), "beam")
        r0 = track_response(plain, contact, radiators, bands)
        if cache is None:
            return resp, r0
        cache[key] = r0
    return resp, cache[key]


def _level_columns(pred: Any, without: Any) -> dict[str, np.ndarray]:
    """The level columns of every component and the total.

    With the damper (and without it, and the saving per band, for a track with one).
    """
    cols: dict[str, np.ndarray] = {}
    for tag, p in (("", pred), ("_without_damper", without)):
        if p is None:
            continue
        for comp in p.power_w:  # whatever the library reports (a wheel component included)
            cols[f"{comp}_{LEVEL}{tag}"] = p.level_db(comp)[0]
        cols[f"total_{LEVEL}{tag}"] = p.level_db()[0]
    if without is not None:
        for comp in [*pred.power_w, "total"]:
            name = "damper_reduction_db" if comp == "total" else f"{comp}_damper_reduction_db"
            cols[name] = cols[f"{comp}_{LEVEL}_without_damper"] - cols[f"{comp}_{LEVEL}"]
    return cols


def _totals(cols: dict[str, np.ndarray], pred: Any, without: Any) -> dict[str, float]:
    """Energy sums over the bands of the level columns, and the savings of the sums."""
    from railbeam.noise.excitation import energy_sum_db

    totals = {name: float(energy_sum_db(col)) for name, col in cols.items()
              if name.endswith(LEVEL) or name.endswith(f"{LEVEL}_without_damper")}
    if without is not None:
        for comp in [*pred.power_w, "total"]:
            name = "damper_reduction_db" if comp == "total" else f"{comp}_damper_reduction_db"
            totals[name] = totals[f"{comp}_{LEVEL}_without_damper"] - totals[f"{comp}_{LEVEL}"]
    return totals


def _where(pos: Any) -> str:
    return {"midspan": "at mid-span", "sleeper": "above a sleeper"}.get(
        pos, f"{pos:g} m from a support" if isinstance(pos, float) else str(pos))


def support_text(spec: Any) -> str:
    """The support, the contact position and the damper's form, in words."""
    if spec.support != "discrete":
        return (f"smeared (continuous, the paper's; sleeper spacing "
                f"{spec.params.sleeper_spacing:g} m): the contact position along the rail "
                "does not matter" + ("; damper smeared along the rail"
                                     if spec.params.damper is not None else ""))
    text = (f"discrete (one support per sleeper, spacing {spec.params.sleeper_spacing:g} m); "
            f"wheel-rail contact {_where(spec.force_at)} ([sleepers] force_at)")
    if spec.params.damper is not None:
        text += ("; damper lumped, one element per bay " + _where(spec.damper_position)
                 if spec.damper_form == "lumped" else "; damper smeared on the free rail")
    return text


def _radiators_text(radiators: Any) -> str:
    """The header's line on the radiators (the rail's model, the sleeper's area)."""
    if radiators.rail_model == "bem":
        rail = ("rail: 2D boundary elements of the track's own outline, "
                + ("above a rigid plane at its foot" if radiators.rail_ground == "reflecting"
                   else "in free field") + " (railbeam.noise.rail_radiation)")
    else:
        rail = (f"rail: equivalent cylinders of radii {radiators.rail_radius_vertical_m:g} m "
                f"vertical, {radiators.rail_radius_lateral_m:g} m lateral (assumptions)")
    return (f"radiators (railbeam.noise.Radiators): {rail}; sleeper: baffled piston of area "
            f"{radiators.sleeper_area_m2:g} m^2 per rail seat (an assumption)")


def _summary(speed_kmh: float, fc: np.ndarray, spec: Any, wheel_text: str, wheel_desc: str,
             totals: dict[str, float], pred: Any) -> list[str]:
    """The console summary: what the levels are, the choices made, per-component levels."""
    comps = [*pred.power_w, "total"]
    lines = [f"railbeam noise: {speed_kmh:g} km/h, sound power per wheel-rail contact (one "
             f"wheel on one rail), A-weighted, bands {fc[0]:g}-{fc[-1]:g} Hz",
             f"  support: {support_text(spec)}",
             f"  wheel: {wheel_text}; wheel roughness {wheel_desc}"]
    width = max(len(c) for c in comps) + 1
    lines.append("  level [dB(A) re 1 pW]".ljust(24) + "".join(f"{c:>{width}}" for c in comps))
    rows = [("with the damper" if "damper_reduction_db" in totals else "level", "")]
    if "damper_reduction_db" in totals:
        rows += [("without the damper", "_without_damper")]
    for name, tag in rows:
        lines.append(f"    {name}".ljust(24) + "".join(
            f"{totals[f'{c}_{LEVEL}{tag}']:>{width}.1f}" for c in comps))
    if "damper_reduction_db" in totals:
        saving = [totals["damper_reduction_db" if c == "total" else f"{c}_damper_reduction_db"]
                  for c in comps]
        lines.append("    saving [dB(A)]".ljust(24) + "".join(f"{x:>{width}.2f}" for x in saving))
    return lines


def _format_csv(header: list[str], cols: dict[str, np.ndarray]) -> str:
    """'#' lines, the header row, one row per band (numbers that read back exactly)."""
    out = [f"# {line}" for line in header]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(cols))
    for i in range(len(cols["band_hz"])):
        w.writerow([_cell(c[i]) for c in cols.values()])
    return "\n".join(out) + "\n" + buf.getvalue()


def _cell(v: Any) -> str:
    if isinstance(v, bool | np.bool_):
        return str(bool(v))
    return repr(float(v))


def noise_epilog() -> str:
    """The ``railbeam noise --help`` epilog (pre-wrapped plain text)."""
    import textwrap

    text = (
        "The levels are sound power per wheel-rail contact (one wheel on one rail), A-weighted, "
        "dB re 1 pW. Support: the track file's [sleepers] support (smeared or discrete); on "
        "discrete supports the contact is at [sleepers] force_at (mid-span by default) and a "
        "[damper] is smeared or lumped as its form says; both are named in the output. "
        "Default rail roughness: the MEASURED Niederwangen B5 roughness (bundled with the "
        "package), not a limit spectrum; default wheel roughness a flat -5 dB re 1 um (an "
        "assumption). --sensitivity recomputes with the alternatives the answer depends on "
        "(smeared/discrete support, contact at mid-span/above a sleeper, damper "
        "smeared/lumped, wheel roughness -5/+5 dB) and prints the range of the total and of "
        "the damper saving, with the over-prediction of this model on the Niederwangen trial. "
        "Output: CSV ('#' lines with the inputs, assumptions and the dB(A) totals) to --out "
        "or standard output; the summary goes to standard error when the CSV goes to standard "
        "output. An existing --out is replaced (atomically) only with --force and never if it "
        "is an input. The track file's keys: railbeam track --help. Errors print "
        "'railbeam: error: ...' and exit with status 2.")
    wrapped = "\n".join(textwrap.wrap(text, 79, break_on_hyphens=False))
    return wrapped + "\n\n" + roughness_help()
