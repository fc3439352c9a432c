"""``railbeam noise``: the rolling-noise chain of a track file from the command line."""

import csv
import dataclasses
import io
import os
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import j1

import railbeam.noise
from railbeam._data import data_file
from railbeam.cli import main
from railbeam.noise import Contact, load_rail_roughness, predict, track_response
from railbeam.track.trackfile import load_track

TRACK = str(data_file("example_track.toml"))
DAMPER_TRACK = str(data_file("example_damper_track.toml"))
LEVEL = "_sound_power_dba_re_1pw"


def read(text):
    """(comment lines, {column: array}) of the CSV the command writes."""
    lines = text.splitlines()
    comments = [ln for ln in lines if ln.startswith("#")]
    rows = list(csv.DictReader(io.StringIO("\n".join(ln for ln in lines
                                                     if not ln.startswith("#")))))
    cols = {}
    for k in rows[0]:
        vals = [r[k] for r in rows]
        cols[k] = (np.array([v == "True" for v in vals]) if vals[0] in ("True", "False")
                   else np.array([float(v) for v in vals]))
    return comments, cols


def components(cols, tag=""):
    """The component level columns (everything the command reports but the total)."""
    return {k[:-len(LEVEL + tag)]: v for k, v in cols.items()
            if k.endswith(LEVEL + tag) and not k.startswith("total")}


def totals(comments):
    line = next(c for c in comments if "totals over the bands" in c)
    return {k: float(v) for k, v in re.findall(r"(\w+) = (-?[\d.]+)", line)}


def run(tmp_path, *args, name="noise.csv"):
    out = tmp_path / name
    assert main(["noise", *args, "--out", str(out)]) == 0
    return read(out.read_text())


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    return run(tmp_path_factory.mktemp("noise"), TRACK, "--speed", "100")


@pytest.fixture(scope="module")
def damper(tmp_path_factory):
    return run(tmp_path_factory.mktemp("noise"), DAMPER_TRACK, "--speed", "100")


def test_runs_on_the_example_track(example, capsys):
    comments, cols = example
    np.testing.assert_allclose(cols["band_hz"], [100, 125, 160, 200, 250, 315, 400, 500, 630,
                                                 800, 1000, 1250, 1600, 2000, 2500, 3150,
                                                 4000, 5000])
    assert set(components(cols)) == {"rail_vertical", "rail_lateral", "sleeper", "wheel"}
    assert all(np.all(np.isfinite(v)) for v in cols.values())
    assert "damper_reduction_db" not in cols  # no [damper] in the file: no comparison columns
    assert any("DEFAULT, measured: B5 rail" in c for c in comments)
    # in the audible range the rail radiates 80-110 dB(A) re 1 pW per contact at 100 km/h
    assert 80 < totals(comments)["total_sound_power_dba_re_1pw"] < 115


def test_output_is_the_library_chain_called_directly(example):
    """Wiring: the columns are the library's prediction for the same inputs."""
    _, cols = example
    spec = load_track(TRACK)
    p = predict(track_response(spec.model()), load_rail_roughness("B5"), 100 / 3.6)
    for comp in p.power_w:
        np.testing.assert_allclose(cols[comp + LEVEL], p.level_db(comp)[0], rtol=1e-12)
    np.testing.assert_allclose(cols["total" + LEVEL], p.level_db()[0], rtol=1e-12)
    np.testing.assert_allclose(cols["effective_roughness_db_re_1um"], p.roughness_db[0],
                               rtol=1e-12)


def test_total_is_the_energy_sum_of_the_components_by_hand(example):
    comments, cols = example
    comp = components(cols)
    by_hand = 10 * np.log10(sum(10 ** (v / 10) for v in comp.values()))
    np.testing.assert_allclose(cols["total" + LEVEL], by_hand, atol=1e-9)
    tot = totals(comments)  # the dB(A) totals: energy sums over the bands
    for name, v in {**{c + LEVEL: v for c, v in comp.items()},
                    "total" + LEVEL: cols["total" + LEVEL]}.items():
        assert tot[name] == pytest.approx(10 * np.log10(np.sum(10 ** (v / 10))), abs=0.006)


def test_effective_roughness_is_rail_plus_wheel_with_the_contact_filter(example):
    """Eq. (N1) from the written columns; the filter against a numerical band average."""
    _, c = example
    by_hand = 10 * np.log10(10 ** (c["rail_roughness_db_re_1um"] / 10)
                            + 10 ** (c["wheel_roughness_db_re_1um"] / 10)) + c["contact_filter_db"]
    np.testing.assert_allclose(c["effective_roughness_db_re_1um"], by_hand, atol=1e-9)
    # |2 J1(ka)/ka|^2 averaged over log f across each band by adaptive quadrature
    # (independent of the library's 16-point midpoint rule), a = the Hertzian patch radius
    a, v = Contact().patch_radius_m, 100 / 3.6
    for fc, got in zip(c["band_hz"], c["contact_filter_db"], strict=True):
        fm = 10 ** (np.round(10 * np.log10(fc)) / 10)  # IEC 61260 base-10 band: exact centre
        lo, hi = fm * 10 ** (-1 / 20), fm * 10 ** (1 / 20)
        h2 = quad(lambda u: (2 * j1(x := 2 * np.pi * np.exp(u) * a / v) / x) ** 2,
                  np.log(lo), np.log(hi), limit=200)[0] / np.log(hi / lo)
        # measured: within 0.002 dB, 0.016 dB in the 3150 Hz band next to the first zero
        assert got == pytest.approx(10 * np.log10(h2), abs=0.03), fc
    assert np.all(c["contact_filter_db"] <= 0) and c["contact_filter_db"][0] > -0.1


def test_a_weighting_column_matches_the_iec_61672_table(example):
    # IEC 61672-1:2013 table 3, A-weighting at the nominal one-third octave frequencies
    # (rounded to 0.1 dB and tabulated at the exact base-10 centres: 0.2 dB allowed)
    table = [-19.1, -16.1, -13.4, -10.9, -8.6, -6.6, -4.8, -3.2, -1.9, -0.8, 0.0, 0.6, 1.0, 1.2,
             1.3, 1.2, 1.0, 0.5]
    np.testing.assert_allclose(example[1]["a_weighting_db"], table, atol=0.2)


def test_roughness_wavelength_follows_the_speed(tmp_path, capsys):
    """A single-band rail roughness at 1 cm excites f = v / lambda: 1 kHz at 36 km/h, 2 kHz
    at 72 km/h."""
    lam_cm = 10 ** (np.arange(-3, 14) / 10)  # 0.5 ... 20 cm
    rough = tmp_path / "peak.csv"
    rough.write_text("# a synthetic roughness: 10 dB at 1 cm, -30 dB elsewhere\n"
                     "wavelength_cm,roughness_db_re_1um\n"
                     + "".join(f"{w:.6g},{10.0 if abs(w - 1) < 1e-9 else -30.0}\n"
                               for w in lam_cm))
    for kmh, peak in ((36, 1000.0), (72, 2000.0)):
        _, c = run(tmp_path, TRACK, "--speed", str(kmh), "--rail-roughness", str(rough),
                   name=f"n{kmh}.csv")
        np.testing.assert_allclose(c["wavelength_cm"], 100 * kmh / 3.6 / c["band_hz"])
        assert c["band_hz"][np.argmax(c["rail_roughness_db_re_1um"])] == peak
        assert np.max(c["rail_roughness_db_re_1um"]) == pytest.approx(10.0)
        # 0.5-20 cm covers v/f only in part: flagged, and said on standard error
        outside = (c["wavelength_cm"] < lam_cm[0] * (1 - 1e-9)) | \
            (c["wavelength_cm"] > lam_cm[-1] * (1 + 1e-9))
        assert outside.any()
        np.testing.assert_array_equal(c["rail_roughness_outside_data"], outside)
        assert "railbeam: warning: the rail roughness has no data" in capsys.readouterr().err


def test_damper_levels_without_it_are_the_plain_track(damper, example):
    """The damper file is the example file plus [damper]: its "without" columns are the plain
    track's levels (a run of another file, not the damper code path)."""
    comments, c = damper
    _, plain = example
    for comp, v in components(c, "_without_damper").items():
        np.testing.assert_allclose(v, plain[comp + LEVEL], rtol=1e-12)
    np.testing.assert_allclose(c["damper_reduction_db"],
                               c["total" + LEVEL + "_without_damper"] - c["total" + LEVEL],
                               atol=1e-12)
    # tuned to 1 kHz vertically: several dB there, the dB(A) total reduced
    assert c["damper_reduction_db"][c["band_hz"] == 1000][0] > 3
    t = totals(comments)
    assert t["damper_reduction_db"] == pytest.approx(
        t["total" + LEVEL + "_without_damper"] - t["total" + LEVEL], abs=0.011)
    assert t["damper_reduction_db"] > 1


def test_a_damper_of_negligible_mass_changes_nothing(tmp_path):
    text = Path(DAMPER_TRACK).read_text().replace("mass_kg_per_m = 6.0", "mass_kg_per_m = 1e-9")
    p = tmp_path / "tiny.toml"
    p.write_text(text)
    comments, c = run(tmp_path, str(p), "--speed", "80")
    assert np.max(np.abs(c["damper_reduction_db"])) < 1e-4
    assert totals(comments)["damper_reduction_db"] == pytest.approx(0.0, abs=0.006)


def test_a_lumped_damper_on_discrete_supports_against_the_smeared_one_on_the_same_track(
        tmp_path):
    """The damper file on discrete supports: the damper smeared, and one element per bay at
    mid-span and at the sleeper. All run; at mid-span the element buys the smeared damper's
    dB(A) reduction within 0.5 dB(A); at the sleeper (a node of the pinned-pinned mode near
    the 1 kHz tuning, chapter 11) the rail's vertical saving is at least 2 dB smaller in the
    1 and 1.25 kHz bands, and the total's smaller too (by less than the rail's: the FE wheel's
    1-5 kHz radiation, which the damper hardly changes, dilutes it)."""
    text = Path(DAMPER_TRACK).read_text().replace('support = "smeared"', 'support = "discrete"')
    lumped = text.replace('# form = "lumped"', 'form = "lumped"')
    cases = {"smeared": text, "midspan": lumped,
             "sleeper": lumped.replace('# position = "midspan"', 'position = "sleeper"')}
    red = {}
    for name, t in cases.items():
        p = tmp_path / f"{name}.toml"
        p.write_text(t)
        comments, c = run(tmp_path, str(p), "--speed", "100", name=f"{name}.csv")
        assert np.all(np.isfinite(c["damper_reduction_db"]))
        red[name] = totals(comments)["damper_reduction_db"]
        at = np.isin(c["band_hz"], (1000.0, 1250.0))
        red[name + "_rail"] = c["rail_vertical_damper_reduction_db"][at]
    assert red["midspan"] == pytest.approx(red["smeared"], abs=0.5)
    assert np.all(red["sleeper_rail"] < red["midspan_rail"] - 2.0)
    assert red["sleeper"] < red["midspan"] - 0.3


def test_a_component_the_library_adds_gets_its_columns(tmp_path, monkeypatch):
    """A future ``wheel`` entry of power_w appears, and counts in the total, with no CLI change."""
    lib = railbeam.noise.predict

    def with_wheel(*a, **k):
        p = lib(*a, **k)
        return dataclasses.replace(p, power_w={**p.power_w, "wheel": 1e-4 * np.ones_like(
            p.power_w["sleeper"])})

    monkeypatch.setattr(railbeam.noise, "predict", with_wheel)
    _, c = run(tmp_path, TRACK, "--speed", "100")
    assert "wheel" + LEVEL in c
    np.testing.assert_allclose(c["wheel" + LEVEL], 80 + c["a_weighting_db"])  # 1e-4 W
    comp = components(c)
    np.testing.assert_allclose(c["total" + LEVEL],
                               10 * np.log10(sum(10 ** (v / 10) for v in comp.values())))


def test_wheel_roughness_level_or_file(tmp_path, example):
    _, c = run(tmp_path, TRACK, "--speed", "100", "--wheel-roughness", "5", name="w5.csv")
    np.testing.assert_allclose(c["wheel_roughness_db_re_1um"], 5.0)
    assert np.all(c["effective_roughness_db_re_1um"]
                  > example[1]["effective_roughness_db_re_1um"])  # rougher wheel: louder
    _, c = run(tmp_path, TRACK, "--speed", "100", "--wheel-roughness", "-40", name="w-40.csv")
    np.testing.assert_allclose(c["wheel_roughness_db_re_1um"], -40.0)  # a negative level
    wheel = tmp_path / "wheel.csv"
    wheel.write_text("wavelength_cm,roughness_db_re_1um,note\n1,0,a\n10,-10,b\n")
    _, c = run(tmp_path, TRACK, "--speed", "36", "--wheel-roughness", str(wheel))
    # log-linear in wavelength: 1 cm (1 kHz at 10 m/s) 0 dB, 10 cm (100 Hz) -10 dB
    np.testing.assert_allclose(c["wheel_roughness_db_re_1um"][[0, 10]], [-10.0, 0.0])
    mid = c["band_hz"] == 315.0  # 3.17 cm
    assert c["wheel_roughness_db_re_1um"][mid][0] == pytest.approx(
        -10 * np.log10(100 / 31.5) / np.log10(10), abs=1e-9)


def test_a_file_in_the_niederwangen_format_is_read_per_section(tmp_path):
    _, c = run(tmp_path, TRACK, "--speed", "100", "--rail-roughness",
               str(data_file("niederwangen_roughness.csv")), "--rail-section", "B3")
    b3 = load_rail_roughness("B3")
    np.testing.assert_allclose(c["rail_roughness_db_re_1um"],
                               b3.at_wavelength(c["wavelength_cm"] / 100), rtol=1e-12)


def test_without_out_the_csv_goes_to_standard_output(capsys, example):
    assert main(["noise", "example", "--speed", "100"]) == 0
    out = capsys.readouterr()
    comments, c = read(out.out)
    np.testing.assert_allclose(c["total" + LEVEL], example[1]["total" + LEVEL], rtol=1e-12)
    assert out.err.startswith("railbeam noise: 100 km/h, sound power per wheel-rail contact")


def test_an_existing_out_needs_force_and_dev_null_is_written_through(tmp_path, capsys):
    out = tmp_path / "n.csv"
    out.write_text("old\n")
    assert main(["noise", TRACK, "--speed", "100", "--out", str(out)]) == 2
    assert "pass --force" in capsys.readouterr().err and out.read_text() == "old\n"
    assert main(["noise", TRACK, "--speed", "100", "--out", str(out), "--force"]) == 0
    assert out.read_text().startswith("# computed by railbeam")
    if os.path.exists("/dev/null"):
        assert main(["noise", TRACK, "--speed", "100", "--out", "/dev/null"]) == 0
        assert Path("/dev/null").is_char_device()


def _bad_inputs(tmp_path):
    garbage = tmp_path / "garbage.csv"
    garbage.write_bytes(b"\xff\xfe\x00binary\x00")
    cols = tmp_path / "cols.csv"
    cols.write_text("lambda,level\n1,2\n")
    cell = tmp_path / "cell.csv"
    cell.write_text("wavelength_cm,roughness_db_re_1um\n1,abc\n2,3\n")
    nan = tmp_path / "nan.csv"
    nan.write_text("wavelength_cm,roughness_db_re_1um\n1,nan\n2,3\n")
    one = tmp_path / "one.csv"
    one.write_text("wavelength_cm,roughness_db_re_1um\n1,0\n")
    twice = tmp_path / "twice.csv"
    twice.write_text("wavelength_cm,roughness_db_re_1um\n1,0\n1,2\n")
    timoshenko = tmp_path / "timoshenko.toml"
    timoshenko.write_text(Path(TRACK).read_text().replace('model = "beam"',
                                                          'model = "timoshenko"'))
    track_copy = tmp_path / "track.toml"
    track_copy.write_text(Path(TRACK).read_text())
    ok = ["--speed", "100"]
    return {
        "missing track file": ([str(tmp_path / "absent.toml"), *ok], "absent.toml"),
        "speed not a number": ([TRACK, "--speed", "fast"], "--speed"),
        "negative speed": ([TRACK, "--speed", "-10"], "--speed"),
        "zero speed": ([TRACK, "--speed", "0"], "--speed"),
        "NaN speed": ([TRACK, "--speed", "nan"], "--speed"),
        "infinite speed": ([TRACK, "--speed", "inf"], "--speed"),
        "speed too high": ([TRACK, "--speed", "1000"], "--speed"),
        "speed too low": ([TRACK, "--speed", "1e-3"], "--speed"),
        "no speed": ([TRACK], "--speed"),
        "binary roughness file": ([TRACK, *ok, "--rail-roughness", str(garbage)], "garbage"),
        "missing roughness file": ([TRACK, *ok, "--rail-roughness", str(tmp_path / "no.csv")],
                                   "no.csv"),
        "roughness file is a directory": ([TRACK, *ok, "--rail-roughness", str(tmp_path)],
                                          str(tmp_path)),
        "roughness columns": ([TRACK, *ok, "--rail-roughness", str(cols)], "wavelength_cm"),
        "roughness cell": ([TRACK, *ok, "--rail-roughness", str(cell)], "'abc'"),
        "roughness NaN": ([TRACK, *ok, "--rail-roughness", str(nan)], "finite"),
        "one band": ([TRACK, *ok, "--rail-roughness", str(one)], ">= 2"),
        "wavelength twice": ([TRACK, *ok, "--rail-roughness", str(twice)], "more than once"),
        "wheel level NaN": ([TRACK, *ok, "--wheel-roughness", "nan"], "--wheel-roughness"),
        "wheel file missing": ([TRACK, *ok, "--wheel-roughness", "nofile.csv"], "nofile.csv"),
        "section of a simple file": ([TRACK, *ok, "--rail-roughness", str(one),
                                      "--rail-section", "B3"], "--rail-section"),
        "unknown section": ([TRACK, *ok, "--rail-roughness",
                             str(data_file("niederwangen_roughness.csv")), "--rail-section",
                             "B9"], "B9"),
        "section without file": ([TRACK, *ok, "--rail-section", "B3"], "--rail-section"),
        "bad band range": ([TRACK, *ok, "--band-range", "5000,100"], "--band-range"),
        "Timoshenko model": ([str(timoshenko), *ok], "7-DOF beam"),
        "out is the track file": ([str(track_copy), *ok, "--out", str(track_copy), "--force"],
                                  "input file"),
        "out is the roughness file": ([TRACK, *ok, "--rail-roughness", str(one), "--out",
                                       str(one), "--force"], "input file"),
        "out is a directory": ([TRACK, *ok, "--out", str(tmp_path)], "is a directory"),
        "out in a missing directory": ([TRACK, *ok, "--out", str(tmp_path / "x" / "n.csv")],
                                       "does not exist"),
    }


def test_bad_inputs_are_one_error_line_and_status_2(tmp_path, capsys):
    cases = _bad_inputs(tmp_path)
    before = {p: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    for what, (args, words) in cases.items():
        assert main(["noise", *args]) == 2, what
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("railbeam: error: "), (what, err)
        assert words in err[0] and "Traceback" not in err[0], (what, err)
    assert {p: p.read_bytes() for p in before} == before  # no input was touched


def test_help_documents_the_command(capsys):
    assert main(["noise", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for words in ("--speed KMH", "--rail-roughness CSV", "wavelength_cm (required)",
                  "roughness_db_re_1um (required)", "per wheel-rail contact", "--sensitivity",
                  "--force", "Niederwangen B5", "without it"):
        assert words in text, words
    assert main(["--help"]) == 0
    assert "noise" in capsys.readouterr().out


def test_rail_roughness_iso3095_is_the_published_limit_spectrum(tmp_path, capsys, example):
    comments, c = run(tmp_path, TRACK, "--speed", "100", "--rail-roughness", "iso3095")
    # Directive (EU) 2015/996 Table G-1 as amended (OJ L 269/99-100), row E "EN ISO 3095:2013",
    # a few bands typed from the transcriptions: wavelength [mm] -> dB re 1 um
    lam_mm = np.array([400, 315, 250, 200, 160, 125, 100, 80, 63, 50, 40, 31.5, 25, 20, 16,
                       12.5, 10, 8, 6.3, 5, 4])
    level = np.array([17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2, -5.0, -5.6,
                      -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4])
    lam = c["wavelength_cm"] * 10
    expect = np.interp(np.log(lam), np.log(lam_mm[::-1]), level[::-1])
    np.testing.assert_allclose(c["rail_roughness_db_re_1um"], expect, atol=1e-9)
    assert not c["rail_roughness_outside_data"].any()  # the table spans 2 m - 0.8 mm
    assert any("rail roughness: iso3095: CNOSSOS-EU rail roughness E" in ln for ln in comments)
    # B5's measured rail (the default) is smoother than the limit except near 2 cm (grinding)
    b5 = example[1]["rail_roughness_db_re_1um"]
    assert np.mean(c["rail_roughness_db_re_1um"] > b5) > 0.5
    assert main(["noise", TRACK, "--speed", "100", "--rail-roughness", "iso3095",
                 "--rail-section", "B3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not to --rail-roughness iso3095" in err


def test_a_section_without_an_outline_radiates_as_cylinders_and_says_so(tmp_path, capsys):
    """The default rail radiates by the BEM of the track's own outline; a section given by its
    numbers alone (a section data file) has none: the CLI falls back to the equivalent
    cylinders, says so on stderr and in the header, and does not fail. A library rail with an
    outline keeps the BEM."""
    for rail, bem in ((str(data_file("rail_54e1.toml")), False), ("54E1", True)):
        text = Path(TRACK).read_text().replace('rail = "60E1"', f'rail = "{rail}"')
        p = tmp_path / "t.toml"
        p.write_text(text)
        comments, _ = run(tmp_path, str(p), "--speed", "100", name=f"{bem}.csv")
        err = capsys.readouterr().err
        line = next(c for c in comments if c.lstrip("# ").startswith("radiators"))
        if bem:
            assert "boundary elements of the track's own outline" in line
            assert "no outline" not in err
        else:
            assert "equivalent cylinders" in line and "no outline" in err
