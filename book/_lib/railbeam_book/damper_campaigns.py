"""The Niederwangen rail-damper trial: the measured decay rates of every campaign (book layer).

``data/niederwangen_tdr_campaigns.csv`` (provenance in its ``#`` header: SBB, repository
mic-haf/SDWirkungNi, CC0) holds one row per one-third octave band of each measured decay-rate
curve: five 108 m sections (B1-B4 with a damper product each from January 2013, B5 the untreated
reference), four campaigns (September 2012 before; January 2013, July 2013, September 2015
after), two rails, two directions.

:func:`load_campaigns` reads it into one :class:`CampaignCurve` per curve;
:func:`decay_rate_table` indexes them by (section, campaign, rail, direction);
:func:`decay_rate_change` gives a section's change between two campaigns; and
:func:`reference_spread` measures how much the untreated section B5 moves from campaign to
campaign -- the yardstick any damper effect or ageing drift must beat.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railbeam._data import data_file
from railbeam.track.campaigns import CAMPAIGN_REQUIRED, campaign_curves
from railbeam.track.measurements import csv_number

#: The campaigns of the trial by month (the dates of one campaign span up to three days).
CAMPAIGNS = ("2012-09", "2013-01", "2013-07", "2015-09")
#: The damper product fitted in each section from January 2013 ("none": the reference B5).
SECTION_DAMPER = {"B1": "TATA", "B2": "S&V", "B3": "Vossloh", "B4": "STRAIL", "B5": "none"}
#: The untreated reference section.
REFERENCE_SECTION = "B5"
#: The columns of the campaign file, in order.
CAMPAIGN_COLUMNS = ("section", "damper", "date", "rail", "direction", "band_hz",
                    "decay_rate_db_per_m", "air_temperature_c", "measured_by", "curve_id")
CAMPAIGN_FILE = "niederwangen_tdr_campaigns.csv"


@dataclass(frozen=True)
class CampaignCurve:
    """One measured decay-rate curve: one section, campaign, rail and direction.

    section : "B1" ... "B5"
    damper : the product fitted at the time ("none" before January 2013 and on B5)
    campaign : "YYYY-MM", one of :data:`CAMPAIGNS`
    date : the measurement date, "YYYY-MM-DD"
    rail : "left" or "right"
    direction : "vertical" or "lateral"
    band_hz : one-third octave centre frequencies [Hz], ascending, shape (nb,)
    decay_rate_db_per_m : the track decay rate per band (EN 15461) [dB/m], shape (nb,)
    air_temperature_c : air temperature during the measurement [deg C]
    curve_id : the source's curve number
    """

    section: str
    damper: str
    campaign: str
    date: str
    rail: str
    direction: str
    band_hz: np.ndarray
    decay_rate_db_per_m: np.ndarray
    air_temperature_c: float
    curve_id: str


def load_campaigns(path: str | Path | None = None) -> list[CampaignCurve]:
    """Read the decay rates of every campaign of the Niederwangen trial.

    The file is read by the library's reader of campaign files
    (:func:`railbeam.track.campaigns.campaign_curves`); this adds what the trial's file has
    beyond the format: its columns :data:`CAMPAIGN_COLUMNS`, its five sections and four
    campaigns, the damper, air temperature and curve number of each curve, and one curve per
    section, campaign, rail and direction.

    Args:
        path: a file of the format of ``data/niederwangen_tdr_campaigns.csv`` (comma separated,
            header :data:`CAMPAIGN_COLUMNS`; lines starting with ``#`` are comments); default:
            that shipped file.

    Returns:
        One :class:`CampaignCurve` per (section, date, rail, direction), bands ascending, in the
        order the curves first appear in the file.

    Raises:
        OSError: the file cannot be read.
        ValueError: the file is longer than :data:`railbeam._validate.MAX_FILE_BYTES`, lacks a
            column of :data:`CAMPAIGN_COLUMNS`, has an unknown section, rail or direction, a
            date outside the four campaigns, a value that is not a finite number, a band or
            decay rate <= 0, a band given twice in a curve, or two curves of one section,
            campaign, rail and direction; the message names the file and the line.
    """
    p = Path(path) if path is not None else data_file(CAMPAIGN_FILE)
    curves: list[CampaignCurve] = []
    seen: dict[tuple[str, str, str, str], int] = {}
    for c in campaign_curves(p):
        where = f"{p}, line {c.line}"
        missing = [k for k in CAMPAIGN_COLUMNS if k not in c.columns and k not in
                   CAMPAIGN_REQUIRED]
        if missing:
            raise ValueError(f"{where}: the columns must be {','.join(CAMPAIGN_COLUMNS)}; "
                             f"missing {','.join(missing)}")
        if c.section not in SECTION_DAMPER:
            raise ValueError(f"{where}: section must be one of {tuple(SECTION_DAMPER)}, got "
                             f"{c.section!r}")
        if c.campaign not in CAMPAIGNS:
            raise ValueError(f"{where}: date must be YYYY-MM-DD in one of the campaigns "
                             f"{CAMPAIGNS}, got {c.date!r}")
        temp = csv_number(c.columns["air_temperature_c"], "air_temperature_c", where)
        slot = (c.section, c.campaign, c.rail, c.direction)
        if slot in seen:
            raise ValueError(f"{where}: a second curve for section {c.section}, campaign "
                             f"{c.campaign}, {c.rail} rail, {c.direction} (first at line "
                             f"{seen[slot]})")
        seen[slot] = c.line
        curves.append(CampaignCurve(c.section, c.columns["damper"], c.campaign, c.date, c.rail,
                                    c.direction, c.band_hz, c.decay_rate_db_per_m, temp,
                                    c.columns["curve_id"]))
    return curves


def decay_rate_table(curves: Iterable[CampaignCurve]
                     ) -> dict[tuple[str, str, str, str], tuple[np.ndarray, np.ndarray]]:
    """The decay rate per band of each section, campaign, rail and direction.

    Args:
        curves: from :func:`load_campaigns`.

    Returns:
        ``{(section, campaign, rail, direction): (band_hz, decay_rate_db_per_m)}``.
    """
    return {(c.section, c.campaign, c.rail, c.direction): (c.band_hz, c.decay_rate_db_per_m)
            for c in curves}


def decay_rate_change(curves: Iterable[CampaignCurve], section: str,
                      before: str = "2012-09", after: str = "2013-01"
                      ) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """A section's decay-rate change between two campaigns, per rail and direction.

    Args:
        curves: from :func:`load_campaigns`.
        section: "B1" ... "B5".
        before: the earlier campaign (default September 2012, before the dampers).
        after: the later campaign (default January 2013, the first after).

    Returns:
        ``{(rail, direction): (band_hz, after - before [dB/m])}`` over the bands both curves
        have, for every rail and direction measured in both campaigns.

    Raises:
        ValueError: an unknown section or campaign.
    """
    if section not in SECTION_DAMPER:
        raise ValueError(f"section must be one of {tuple(SECTION_DAMPER)}, got {section!r}")
    for name, c in (("before", before), ("after", after)):
        if c not in CAMPAIGNS:
            raise ValueError(f"{name} must be one of the campaigns {CAMPAIGNS}, got {c!r}")
    table = decay_rate_table(curves)
    out: dict[tuple[str, str], tuple[np.ndarray, np.ndarray]] = {}
    for rail, direction in itertools.product(("left", "right"), ("vertical", "lateral")):
        a, b = table.get((section, before, rail, direction)), \
            table.get((section, after, rail, direction))
        if a is None or b is None:
            continue
        f, ia, ib = np.intersect1d(a[0], b[0], return_indices=True)
        out[(rail, direction)] = (f, b[1][ib] - a[1][ia])
    return out


@dataclass(frozen=True)
class ReferenceSpread:
    """Campaign-to-campaign spread of the untreated section's decay rates, one direction.

    band_hz : the bands [Hz]
    per_band_db_per_m : rms over rails and campaign pairs of the difference of decay rates,
        per band [dB/m]
    rms_db_per_m : its rms over the bands [dB/m]
    per_band_db : the same for the level ratio 10 log10(DR_i / DR_j), per band [dB] (the
        measure the fits' residuals use)
    rms_db : its rms over the bands [dB]
    pair_rms_db : rms over bands and rails of 10 log10(DR_i / DR_j) for each campaign pair
        ``(campaign_i, campaign_j)`` [dB]
    n_differences : how many (rail, campaign pair) differences entered
    """

    band_hz: np.ndarray
    per_band_db_per_m: np.ndarray
    rms_db_per_m: float
    per_band_db: np.ndarray
    rms_db: float
    pair_rms_db: dict[tuple[str, str], float]
    n_differences: int


def reference_spread(curves: Sequence[CampaignCurve], section: str = REFERENCE_SECTION,
                     campaigns: Sequence[str] = CAMPAIGNS) -> dict[str, ReferenceSpread]:
    """How much the (untreated) reference section moves between campaigns, per direction.

    For each rail and each pair of campaigns i < j the difference DR_j - DR_i [dB/m] and the
    level ratio 10 log10(DR_j / DR_i) [dB] are taken per band; the spread per band is their rms
    over all rails and pairs, and the spread of the direction their rms over the bands too.

    Args:
        curves: from :func:`load_campaigns`.
        section: the section (default the reference B5, which never had a damper).
        campaigns: the campaigns to compare (at least two).

    Returns:
        ``{"vertical": ReferenceSpread, "lateral": ReferenceSpread}``.

    Raises:
        ValueError: fewer than two campaigns, an unknown campaign, or a direction without two
            campaigns measured on the same rail.
    """
    if len(campaigns) < 2 or any(c not in CAMPAIGNS for c in campaigns):
        raise ValueError(f"campaigns must be two or more of {CAMPAIGNS}, got {campaigns!r}")
    table = decay_rate_table(curves)
    out: dict[str, ReferenceSpread] = {}
    for direction in ("vertical", "lateral"):
        diffs, ratios = [], []
        pair_rms: dict[tuple[str, str], float] = {}
        bands: np.ndarray | None = None
        for ci, cj in itertools.combinations(campaigns, 2):
            pair = []
            for rail in ("left", "right"):
                a, b = table.get((section, ci, rail, direction)), \
                    table.get((section, cj, rail, direction))
                if a is None or b is None:
                    continue
                if bands is None:
                    bands = a[0]
                if not (np.array_equal(a[0], bands) and np.array_equal(b[0], bands)):
                    raise ValueError(f"section {section}: the {direction} curves of {ci} and "
                                     f"{cj} have different bands")
                diffs.append(b[1] - a[1])
                with np.errstate(divide="ignore"):
                    r = 10 * np.log10(b[1] / a[1])
                if not np.all(np.isfinite(r)):
                    raise ValueError(f"section {section}, {rail} rail, {direction}: a zero "
                                     f"decay rate in {ci} or {cj} has no level ratio")
                ratios.append(r)
                pair.append(r)
            if pair:
                pair_rms[(ci, cj)] = float(np.sqrt(np.mean(np.square(pair))))
        if bands is None:
            raise ValueError(f"section {section}: no {direction} curves of two campaigns on the "
                             "same rail")
        d, r = np.array(diffs), np.array(ratios)
        per_band = np.sqrt(np.mean(d**2, axis=0))
        per_band_db = np.sqrt(np.mean(r**2, axis=0))
        out[direction] = ReferenceSpread(bands, per_band, float(np.sqrt(np.mean(d**2))),
                                         per_band_db, float(np.sqrt(np.mean(r**2))), pair_rms,
                                         len(diffs))
    return out

