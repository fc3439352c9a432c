"""Decay-rate campaign files: many measured curves in one file, one fit measurement from them.

The format is that of ``data/niederwangen_tdr_campaigns.csv`` (the Niederwangen rail-damper
trial, SBB, CC0): comma separated, lines starting with ``#`` are comments, a header naming at
least the columns :data:`CAMPAIGN_REQUIRED` (others, e.g. ``damper``, ``air_temperature_c``,
``measured_by``, ``curve_id``, are read and ignored), one row per one-third octave band of one
measured curve:

``section``
    the measured track section (text, e.g. ``B2``);
``date``
    the measurement date ``YYYY-MM-DD``; the *campaign* is its month ``YYYY-MM`` (the dates of
    one campaign may span several days);
``rail``
    ``left`` or ``right``;
``direction``
    ``vertical`` or ``lateral``;
``band_hz``
    the nominal one-third octave band centre [Hz];
``decay_rate_db_per_m``
    the track decay rate (EN 15461) [dB/m], > 0.

:func:`campaign_curves` reads every curve of such a file (the one reader of the format, the
book's included); :func:`campaign_measurement` makes the measurement a fit uses from one
section and campaign: per band and direction the MEAN over the rails measured, with the range
over the rails (min, max) as the measurement's spread; :attr:`CampaignMeasurement.rails` says
which rails went into each direction (a direction measured on one rail only is that rail's
curve). It is the same arithmetic as the fits of the rail-damper chapter. ``railbeam fit FILE
--section B2 --campaign 2013-01`` reads such a file.

Example:
    >>> from railbeam._data import data_file
    >>> m = campaign_measurement(data_file("niederwangen_tdr_campaigns.csv"), "B2", "2013-01")
    >>> m.rails["vertical"], int(m.measurement.band_hz.size)
    (('left', 'right'), 36)
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railbeam._validate import read_bytes_limited
from railbeam.track.measurements import TrackMeasurement, csv_number, measurement_from_arrays

#: The columns a campaign file must have (any order; other columns are ignored).
CAMPAIGN_REQUIRED = ("section", "date", "rail", "direction", "band_hz", "decay_rate_db_per_m")
_RAILS = ("left", "right")
_DIRECTIONS = ("vertical", "lateral")


@dataclass(frozen=True)
class CampaignMeasurement:
    """One section and campaign of a campaign file, as a fit measurement.

    Attributes:
        measurement: the rail means per band and direction (range over the rails as
            ``decay_min_db_per_m``/``decay_max_db_per_m``).
        section: the section.
        campaign: the campaign ``YYYY-MM``.
        dates: the measurement dates of the curves used.
        rails: per direction, the rails averaged.
    """

    measurement: TrackMeasurement
    section: str
    campaign: str
    dates: tuple[str, ...]
    rails: dict[str, tuple[str, ...]]

    def describe(self) -> str:
        """One sentence: what was averaged ("the mean of the left and right rails ...")."""
        parts = []
        for d, r in self.rails.items():
            parts.append(f"{d}: the mean of the {' and '.join(r)} rails" if len(r) > 1
                         else f"{d}: the {r[0]} rail only (no other rail measured)")
        return (f"section {self.section}, campaign {self.campaign} ({', '.join(self.dates)}): "
                + "; ".join(parts) + " per band; the range over the rails is the spread")


def _rows(path: Path) -> tuple[list[tuple[int, dict[str, str]]], tuple[str, ...]]:
    data = read_bytes_limited(path)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a UTF-8 text file ({exc})") from None
    numbered = [(i, ln) for i, ln in enumerate(text.splitlines(), start=1)
                if ln.strip() and not ln.lstrip().startswith("#")]
    if not numbered:
        raise ValueError(f"{path}: no header line (a campaign file needs the columns "
                         f"{','.join(CAMPAIGN_REQUIRED)})")
    rows = list(csv.reader(io.StringIO("\n".join(ln for _, ln in numbered))))
    header = tuple(c.strip() for c in rows[0])
    missing = [c for c in CAMPAIGN_REQUIRED if c not in header]
    if missing:
        raise ValueError(f"{path}, line {numbered[0][0]}: a campaign file needs the columns "
                         f"{','.join(CAMPAIGN_REQUIRED)}; missing {','.join(missing)}")
    out = []
    for (line, _), row in zip(numbered[1:], rows[1:], strict=True):
        if len(row) != len(header):
            raise ValueError(f"{path}, line {line}: {len(header)} values expected (the "
                             f"header's columns), got {len(row)}")
        out.append((line, dict(zip(header, (c.strip() for c in row), strict=True))))
    return out, header


def is_campaign_file(path: str | Path) -> bool:
    """Whether the first non-comment line of ``path`` names the columns of a campaign file.

    Reads at most the first 64 kB (a device such as /dev/zero is not read on and on).
    """
    try:
        with open(path, "rb") as fh:
            head = fh.read(1 << 16)
    except OSError:
        return False
    text = head.decode("utf-8-sig", errors="replace")
    for ln in text.splitlines():
        if ln.strip() and not ln.lstrip().startswith("#"):
            try:
                cols = {c.strip() for c in next(csv.reader([ln]))}
            except (csv.Error, StopIteration):
                return False
            return {"section", "rail", "date"} <= cols
    return False


@dataclass(frozen=True)
class MeasuredCurve:
    """One measured decay-rate curve of a campaign file: one section, date, rail, direction.

    Attributes:
        section: the section.
        date: the measurement date ``YYYY-MM-DD``.
        rail: ``left`` or ``right``.
        direction: ``vertical`` or ``lateral``.
        band_hz: the band centres [Hz], ascending, (nb,).
        decay_rate_db_per_m: the decay rate per band [dB/m], (nb,).
        columns: the file's other columns as text, from the curve's first row (e.g. ``damper``,
            ``air_temperature_c``).
        line: the line of the curve's first row in the file.
    """

    section: str
    date: str
    rail: str
    direction: str
    band_hz: np.ndarray
    decay_rate_db_per_m: np.ndarray
    columns: dict[str, str]
    line: int

    @property
    def campaign(self) -> str:
        """The campaign: the month ``YYYY-MM`` of the date."""
        return self.date[:7]


def campaign_curves(path: str | Path) -> list[MeasuredCurve]:
    """Every measured curve of a campaign file (the format of the module docstring).

    Args:
        path: the campaign file.

    Returns:
        One :class:`MeasuredCurve` per (section, date, rail, direction), bands ascending, in the
        order the curves first appear in the file.

    Raises:
        OSError: the file cannot be read.
        ValueError: not in the format, a date not ``YYYY-MM-DD``, an unknown rail or direction,
            an empty section, a value that is not a finite number, a band or decay rate <= 0, or
            a band given twice in a curve; the message names the file and the line.
    """
    p = Path(path)
    rows, _header = _rows(p)
    groups: dict[tuple[str, str, str, str], tuple[int, dict[str, str], dict[float, float]]] = {}
    for line, rec in rows:
        where = f"{p}, line {line}"
        date = rec["date"]
        if len(date) != 10 or date[4] != "-" or date[7] != "-" or not date[:4].isdigit():
            raise ValueError(f"{where}: date must be YYYY-MM-DD, got {date!r}")
        for key, allowed in (("rail", _RAILS), ("direction", _DIRECTIONS)):
            if rec[key] not in allowed:
                raise ValueError(f"{where}: {key} must be one of {', '.join(allowed)}, got "
                                 f"{rec[key]!r}")
        if not rec["section"]:
            raise ValueError(f"{where}: section is empty")
        band = csv_number(rec["band_hz"], "band_hz", where)
        rate = csv_number(rec["decay_rate_db_per_m"], "decay_rate_db_per_m", where)
        if band <= 0 or rate <= 0:
            raise ValueError(f"{where}: band_hz and decay_rate_db_per_m must be > 0, got "
                             f"{band:g} and {rate:g}")
        curve = (rec["section"], date, rec["rail"], rec["direction"])
        if curve not in groups:
            groups[curve] = (line, {k: v for k, v in rec.items()
                                    if k not in CAMPAIGN_REQUIRED}, {})
        bands = groups[curve][2]
        if band in bands:
            raise ValueError(f"{where}: band {band:g} Hz given twice for the {rec['rail']} rail, "
                             f"{rec['direction']}, section {rec['section']}, date {date}")
        bands[band] = rate
    out = []
    for (section, date, rail, direction), (line, cols, bands) in groups.items():
        f = np.array(sorted(bands))
        out.append(MeasuredCurve(section, date, rail, direction, f,
                                 np.array([bands[b] for b in f]), cols, line))
    return out


def campaign_measurement(path: str | Path, section: str, campaign: str) -> CampaignMeasurement:
    """The measurement of one section and campaign of a campaign file (module docstring).

    The curves are those of :func:`campaign_curves`; a rail measured on two dates of one
    campaign is one curve of their bands.

    Args:
        path: the campaign file.
        section: the section (e.g. "B2").
        campaign: the month of the measurement, "YYYY-MM".

    Returns:
        The :class:`CampaignMeasurement`.

    Raises:
        OSError: the file cannot be read.
        ValueError: not in the format (naming the file and line), a band given twice in a curve,
            an unknown section or campaign (naming those the file has), or the rails of one
            direction measured in different bands.
    """
    p = Path(path)
    all_curves = campaign_curves(p)
    curves: dict[tuple[str, str], dict[float, float]] = {}
    dates: set[str] = set()
    for cv in all_curves:
        if cv.section != section or cv.campaign != campaign:
            continue
        dates.add(cv.date)
        c = curves.setdefault((cv.direction, cv.rail), {})
        for band, rate in zip(cv.band_hz.tolist(), cv.decay_rate_db_per_m.tolist(),
                              strict=True):
            if band in c:
                raise ValueError(f"{p}, line {cv.line}: band {band:g} Hz given twice for the "
                                 f"{cv.rail} rail, {cv.direction}, section {section}, "
                                 f"campaign {campaign}")
            c[band] = rate
    if not curves:
        sections = {cv.section for cv in all_curves}
        if section not in sections:
            raise ValueError(f"{p}: no section {section!r} (--section); the file has "
                             f"{', '.join(sorted(sections))}")
        campaigns = {cv.campaign for cv in all_curves}
        raise ValueError(f"{p}: section {section} has no curves in campaign {campaign!r} "
                         f"(--campaign, YYYY-MM); the file has {', '.join(sorted(campaigns))}")
    band_col: list[float] = []
    dir_col: list[str] = []
    mean: list[float] = []
    lo: list[float] = []
    hi: list[float] = []
    rails: dict[str, tuple[str, ...]] = {}
    for d in _DIRECTIONS:
        got = [(r, curves[(d, r)]) for r in _RAILS if (d, r) in curves]
        if not got:
            continue
        bands = sorted(got[0][1])
        for r, c in got[1:]:
            if sorted(c) != bands:
                raise ValueError(f"{p}: section {section}, campaign {campaign}, {d}: the "
                                 f"{got[0][0]} and {r} rails were measured in different bands")
        v = np.array([[c[b] for b in bands] for _r, c in got])
        rails[d] = tuple(r for r, _c in got)
        band_col += bands
        dir_col += [d] * len(bands)
        mean += v.mean(axis=0).tolist()
        lo += v.min(axis=0).tolist()
        hi += v.max(axis=0).tolist()
    desc = (f"{p.name}: section {section}, campaign {campaign}: mean over the rails",)
    meas = measurement_from_arrays(band_col, dir_col, mean, None, lo, hi, desc,
                                   f"{p} [section {section}, campaign {campaign}]")
    return CampaignMeasurement(meas, section, campaign, tuple(sorted(dates)), rails)


__all__ = ["CAMPAIGN_REQUIRED", "CampaignMeasurement", "MeasuredCurve", "campaign_curves",
           "campaign_measurement", "is_campaign_file"]
