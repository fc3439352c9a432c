"""Chapter 12's campaign data through the library's one reader of campaign files.

:func:`railbeam_book.damper_campaigns.load_campaigns` reads the trial's file with
:func:`railbeam.track.campaigns.campaign_curves`. Checked against values obtained without it:

* every section and campaign's rail mean and range, as the book's fits use them
  (:func:`railbeam_book.damper_fits.section_measurement`), equal the library's
  :func:`railbeam.track.campaigns.campaign_measurement` bit for bit -- the book's arithmetic
  against the library's, on the same file;
* each curve's rails against that measurement: with two rails the left and right values per band
  are its min and max, with one rail its mean;
* the damper, air temperature and curve number of every curve against the raw rows read with the
  csv module.
(``tests/book/test_dampers_data.py`` recomputes the counts, values and spreads from the raw rows.)
"""

from __future__ import annotations

import csv

import numpy as np

from railbeam._data import data_file
from railbeam.track.campaigns import campaign_measurement
from railbeam_book.damper_campaigns import CAMPAIGN_FILE, CAMPAIGNS, SECTION_DAMPER, load_campaigns
from railbeam_book.damper_fits import section_measurement

PATH = data_file(CAMPAIGN_FILE)


def test_book_measurements_equal_the_library_campaign_measurement() -> None:
    curves = load_campaigns()
    n = 0
    for section in SECTION_DAMPER:
        for campaign in CAMPAIGNS:
            lib = campaign_measurement(PATH, section, campaign)
            book = section_measurement(curves, section, campaign)
            m = lib.measurement
            np.testing.assert_array_equal(book.band_hz, m.band_hz)
            np.testing.assert_array_equal(book.direction, m.direction)
            for a in ("decay_db_per_m", "decay_min_db_per_m", "decay_max_db_per_m"):
                np.testing.assert_array_equal(getattr(book, a), getattr(m, a), err_msg=a)
            for d, rails in lib.rails.items():
                sel = m.direction == d
                by_rail = {c.rail: c for c in curves if (c.section, c.campaign, c.direction)
                           == (section, campaign, d)}
                assert set(by_rail) == set(rails)
                vals = np.array([by_rail[r].decay_rate_db_per_m for r in rails])
                np.testing.assert_array_equal(vals.min(axis=0), m.decay_min_db_per_m[sel])
                np.testing.assert_array_equal(vals.max(axis=0), m.decay_max_db_per_m[sel])
                n += 1
    assert n == 5 * 4 * 2  # every section, campaign and direction (B1 lateral 2012-09: one rail)


def test_curve_attributes_are_the_raw_rows() -> None:
    with open(PATH, encoding="utf-8") as fh:
        rows = list(csv.DictReader(ln for ln in fh if not ln.startswith("#")))
    first = {}
    for r in rows:
        first.setdefault((r["section"], r["date"], r["rail"], r["direction"]), r)
    curves = load_campaigns()
    assert len(curves) == len(first)
    for c in curves:
        r = first[(c.section, c.date, c.rail, c.direction)]
        assert (c.damper, c.curve_id) == (r["damper"], r["curve_id"])
        assert c.air_temperature_c == float(r["air_temperature_c"])
