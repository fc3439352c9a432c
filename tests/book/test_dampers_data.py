"""The Niederwangen campaign data (data/niederwangen_tdr_campaigns.csv) and its reader.

The counts, values and spreads are recomputed here from the raw rows with the csv module, in
plain Python, not with the reader under test.
"""

import csv
import itertools
import math
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import pytest

from railbeam_book.dampers import (
    CAMPAIGN_COLUMNS,
    decay_rate_change,
    decay_rate_table,
    load_campaigns,
    reference_spread,
)

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data" / "niederwangen_tdr_campaigns.csv"
SHARED = Path("/work/shared/data/niederwangen/tdr.csv")


def raw_rows(path=DATA):
    with open(path, encoding="utf-8") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


@pytest.fixture(scope="module")
def curves():
    return load_campaigns()


@pytest.fixture(scope="module")
def rows():
    return raw_rows()


def by_curve(rows):
    """{(section, campaign, rail, direction): {band: rate}} from the raw rows."""
    out = defaultdict(dict)
    for r in rows:
        out[(r["section"], r["date"][:7], r["rail"], r["direction"])][float(r["band_hz"])] = \
            float(r["decay_rate_db_per_m"])
    return out


def test_campaign_file_is_the_shared_export_below_a_comment_header():
    text = DATA.read_text(encoding="utf-8")
    head = [ln for ln in text.splitlines() if ln.startswith("#")]
    assert any("mic-haf/SDWirkungNi" in ln for ln in head)
    assert any("CC0" in ln for ln in head)
    assert any("B3 Vossloh" in ln for ln in head)
    body = "".join(ln for ln in text.splitlines(keepends=True) if not ln.startswith("#"))
    assert body.splitlines()[0] == ",".join(CAMPAIGN_COLUMNS)
    if not SHARED.is_file():
        pytest.skip("the shared export is not on this machine")
    assert body == SHARED.read_text(encoding="utf-8")


def test_reader_finds_every_curve_the_csv_module_finds(curves, rows):
    assert len(rows) == 1422
    groups = by_curve(rows)
    assert len(curves) == len(groups) == 79
    assert {(c.section, c.campaign, c.rail, c.direction) for c in curves} == set(groups)
    assert Counter(c.section for c in curves) == Counter(k[0] for k in groups)
    assert Counter(c.campaign for c in curves) == Counter(k[1] for k in groups)
    assert all(c.band_hz.size == 18 for c in curves)
    # B1 before the dampers lacks its left lateral curve; every other slot is there
    missing = {k for k in itertools.product(("B1", "B2", "B3", "B4", "B5"),
                                            ("2012-09", "2013-01", "2013-07", "2015-09"),
                                            ("left", "right"), ("vertical", "lateral"))
               if k not in groups}
    assert missing == {("B1", "2012-09", "left", "lateral")}


def test_reader_values_equal_the_raw_rows(curves, rows):
    groups = by_curve(rows)
    for c in curves:
        g = groups[(c.section, c.campaign, c.rail, c.direction)]
        assert list(c.band_hz) == sorted(g)
        assert list(c.decay_rate_db_per_m) == [g[b] for b in sorted(g)]
    dampers = {(r["section"], r["date"][:7]): r["damper"] for r in rows}
    assert all(c.damper == dampers[(c.section, c.campaign)] for c in curves)
    assert {c.damper for c in curves if c.campaign == "2012-09"} == {"none"}
    assert {c.damper for c in curves if c.section == "B3" and c.campaign != "2012-09"} == \
        {"Vossloh"}


def test_decay_rate_change_is_after_minus_before(curves, rows):
    groups = by_curve(rows)
    change = decay_rate_change(curves, "B3")
    assert set(change) == {(r, d) for r in ("left", "right") for d in ("vertical", "lateral")}
    for (rail, direction), (f, dr) in change.items():
        before = groups[("B3", "2012-09", rail, direction)]
        after = groups[("B3", "2013-01", rail, direction)]
        assert list(dr) == [after[b] - before[b] for b in f]
    assert set(decay_rate_change(curves, "B1")) == {("left", "vertical"), ("right", "vertical"),
                                                     ("right", "lateral")}
    with pytest.raises(ValueError, match="section"):
        decay_rate_change(curves, "B6")
    with pytest.raises(ValueError, match="after"):
        decay_rate_change(curves, "B3", after="2014-01")


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
def test_reference_spread_equals_a_hand_computation(curves, rows, direction):
    groups = by_curve(rows)
    sq_diff, sq_ratio, n = 0.0, 0.0, 0
    per_band = defaultdict(list)
    camps = ("2012-09", "2013-01", "2013-07", "2015-09")
    for i in range(4):
        for j in range(i + 1, 4):
            for rail in ("left", "right"):
                a, b = groups[("B5", camps[i], rail, direction)], \
                    groups[("B5", camps[j], rail, direction)]
                for band in a:
                    d = b[band] - a[band]
                    sq_diff += d * d
                    sq_ratio += (10 * math.log10(b[band] / a[band])) ** 2
                    per_band[band].append(d)
                    n += 1
    s = reference_spread(curves)[direction]
    assert s.n_differences == 12  # 6 campaign pairs x 2 rails
    assert s.rms_db_per_m == pytest.approx(math.sqrt(sq_diff / n), rel=1e-12)
    assert s.rms_db == pytest.approx(math.sqrt(sq_ratio / n), rel=1e-12)
    ref = [math.sqrt(sum(d * d for d in per_band[b]) / len(per_band[b])) for b in s.band_hz]
    np.testing.assert_allclose(s.per_band_db_per_m, ref, rtol=1e-12)
    assert len(s.pair_rms_db) == 6


def test_decay_rate_table_indexes_every_curve(curves):
    table = decay_rate_table(curves)
    assert len(table) == 79
    f, dr = table[("B5", "2015-09", "right", "vertical")]
    assert f[0] == 100.0 and f[-1] == 5000.0 and dr.shape == (18,)


# ----- bad files ----------------------------------------------------------------------------
def _write(tmp_path, lines, name="c.csv"):
    p = tmp_path / name
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p


HEADER = ",".join(CAMPAIGN_COLUMNS)
ROW = "B5,none,2013-01-29,left,vertical,{band},{rate},1.5,MBBM,36"


def test_comment_lines_anywhere_are_skipped(tmp_path):
    p = _write(tmp_path, ["# provenance", HEADER, ROW.format(band=100, rate=3.0), "# note",
                          ROW.format(band=125, rate=4.0)])
    (c,) = load_campaigns(p)
    assert list(c.decay_rate_db_per_m) == [3.0, 4.0]


@pytest.mark.parametrize("lines, match", [
    ([HEADER.replace("rail", "rails"), ROW.format(band=100, rate=3.0)],
     r"line 1: .*columns.*missing rail"),
    ([HEADER.replace("curve_id", "curve"), ROW.format(band=100, rate=3.0)],
     r"line 2: the columns .*missing curve_id"),
    ([HEADER, ROW.format(band=100, rate="x")], r"line 2: decay_rate_db_per_m must be a number"),
    ([HEADER, ROW.format(band=100, rate=-1)], r"line 2: .*decay_rate_db_per_m must be > 0"),
    ([HEADER, ROW.format(band=100, rate=0)], r"line 2: .*decay_rate_db_per_m must be > 0"),
    ([HEADER, ROW.format(band=100, rate=3).replace("B5,", "B7,")], r"line 2: section"),
    ([HEADER, ROW.format(band=100, rate="nan")], r"line 2: decay_rate_db_per_m must be finite"),
    ([HEADER, ROW.format(band=100, rate=3).replace("vertical", "axial")], r"line 2: direction"),
    ([HEADER, ROW.format(band=100, rate=3).replace("2013-01-29", "2014-01-29")], r"line 2: date"),
    ([HEADER, ROW.format(band=100, rate=3), ROW.format(band=100, rate=4)], r"line 3: band 100"),
    ([HEADER, ROW.format(band=100, rate=3),
      ROW.format(band=100, rate=3).replace("01-29", "01-30")], r"a second curve"),
    ([HEADER, ROW.format(band=100, rate=3) + ",extra"], r"line 2: 10 values expected"),
    (["# only comments"], r"no header"),
])
def test_bad_campaign_files_are_refused_naming_file_and_line(tmp_path, lines, match):
    p = _write(tmp_path, lines)
    with pytest.raises(ValueError, match=match) as err:
        load_campaigns(p)
    assert str(p) in str(err.value)
