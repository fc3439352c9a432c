"""``railbeam noise``: what the levels are, and ``--sensitivity``.

The range's ends are checked against separate runs with each choice written explicitly into the
track file (and the wheel roughness given as a number), and the cited trial error against the
measured effects read here straight from the pass-by CSV.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np
import pytest

from railbeam.cli import main

ROOT = Path(__file__).resolve().parents[2]
DAMPER_TRACK = ROOT / "data" / "example_damper_track.toml"
LEVEL = "sound_power_dba_re_1pw"
BANDS = ["--band-range", "200,4000"]


def _track(tmp_path: Path, support: str = "discrete", contact: str | None = None,
           form: str | None = None, name: str = "t.toml") -> Path:
    """The example damper track with the choices written into the file."""
    text = DAMPER_TRACK.read_text().replace('support = "smeared" ', f'support = "{support}" ')
    if contact is not None:
        text = text.replace("[sleepers]\n", f'[sleepers]\nforce_at = "{contact}"\n')
    if form is not None:
        text = text.replace("[damper]\n", f'[damper]\nform = "{form}"\n')
    p = tmp_path / name
    p.write_text(text)
    return p


def _totals(csv_text: str) -> dict[str, float]:
    line = [ln for ln in csv_text.splitlines() if ln.startswith("# totals over the bands")][0]
    return {k: float(v) for k, v in re.findall(r"(\w+) = (-?[\d.]+)", line)}


def _run(tmp_path: Path, args: list[str], name: str) -> str:
    out = tmp_path / name
    assert main(["noise", *args, "--speed", "100", *BANDS, "--out", str(out)]) == 0
    return out.read_text()


@pytest.fixture(scope="module")
def sens(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sens")
    text = _run(tmp, [str(_track(tmp)), "--sensitivity"], "s.csv")
    return tmp, text


def _parse_label(label: str) -> tuple[dict[str, str], float]:
    parts = [p.strip() for p in label.split(",")]
    choice = {"support": parts[0].split()[0]}
    offset = 0.0
    for p in parts[1:]:
        if p.startswith("contact"):
            choice["contact"] = {"contact at mid-span": "midspan",
                                 "contact above a sleeper": "sleeper"}[p]
        elif p.startswith("damper"):
            choice["form"] = p.split()[1]
        elif p.startswith("wheel roughness") and p != "wheel roughness as given":
            offset = float(p.split()[2])
    return choice, offset


@pytest.mark.parametrize("what,key", [("total", f"total_{LEVEL}"),
                                      ("damper saving", "damper_reduction_db")])
def test_the_ends_of_the_range_are_separate_runs(sens, what, key):
    tmp, text = sens
    line = [ln for ln in text.splitlines()
            if ln.startswith(f"# sensitivity: range of the {what}:")][0]
    m = re.search(r": (-?[\d.]+) to (-?[\d.]+) dB\(A\) \(this run (-?[\d.]+)\); lowest: (.*); "
                  r"highest: (.*)$", line)
    assert m, line
    lo, hi, base = (float(m.group(i)) for i in (1, 2, 3))
    assert lo <= base <= hi and hi > lo
    assert base == pytest.approx(_totals(text)[key], abs=0.006)
    for k, label in ((1, m.group(4)), (2, m.group(5))):
        choice, offset = _parse_label(label)
        track = _track(tmp, choice["support"],
                       choice.get("contact") if choice["support"] == "discrete" else None,
                       choice.get("form") if choice["support"] == "discrete" else None,
                       name=f"{key}{k}.toml")
        # the default wheel roughness is -5 dB re 1 um: the offset given as a number
        single = _run(tmp, [str(track), "--wheel-roughness", f"{-5 + offset:g}"],
                      f"{key}{k}.csv")
        assert _totals(single)[key] == pytest.approx(float(m.group(k)), abs=0.006), label


def test_every_alternative_is_run(sens):
    _, text = sens
    head = [ln for ln in text.splitlines() if ln.startswith("# sensitivity: ")]
    # smeared + discrete x (mid-span, sleeper) x (smeared, lumped), each at -5/0/+5 dB
    assert head[0].startswith("# sensitivity: 15 runs")


def test_the_trial_error_is_cited_from_the_data(sens):
    """The cited measured savings against the pass-by CSV read here; the over-prediction is
    the predicted minus the measured of the same section and train type."""
    _, text = sens
    line = [ln for ln in text.splitlines() if ln.startswith("# sensitivity: model error")][0]
    m = re.search(r"savings of (-?[\d.]+) to (-?[\d.]+) dB\(A\) where (-?[\d.]+) to (-?[\d.]+) "
                  r"dB\(A\) were measured: it over-predicted by (-?[\d.]+) to (-?[\d.]+)", line)
    assert m, line
    rows = [r for r in csv.DictReader(ln for ln in (ROOT / "data" / "niederwangen_passby.csv")
                                      .read_text().splitlines() if not ln.startswith("#"))
            if r["interval_kind"] == "full"]
    total = {(int(r["passby"]), r["section"]): float(r["leq_total_dba"]) for r in rows}
    kind = {int(r["passby"]): r["train_type"] for r in rows}
    measured = {}
    for s in ("B2", "B3", "B4"):
        for t in ("IC", "Regio"):
            ids = [i for i in kind if kind[i] == t and (i, s) in total and (i, "B5") in total]
            measured[(s, t)] = np.mean([total[(i, "B5")] - total[(i, s)] for i in ids])
    vals = list(measured.values())
    assert float(m.group(3)) == pytest.approx(min(vals), abs=0.051)
    assert float(m.group(4)) == pytest.approx(max(vals), abs=0.051)
    from railbeam.reproduce import rolling_noise_summary

    s = rolling_noise_summary()
    pred = {(k.split()[0], t): v["predicted_effect_dba"]["model"]
            for k, d in s.items() if k[:1] == "B" for t, v in d.items()}
    over = [pred[k] - measured[k] for k in measured]
    assert float(m.group(1)) == pytest.approx(min(pred.values()), abs=0.051)
    assert float(m.group(2)) == pytest.approx(max(pred.values()), abs=0.051)
    assert float(m.group(5)) == pytest.approx(min(over), abs=0.06)
    assert float(m.group(6)) == pytest.approx(max(over), abs=0.06)


def test_the_header_and_console_say_what_the_levels_are(tmp_path, capsys):
    track = _track(tmp_path, contact="sleeper", form="lumped")
    assert main(["noise", str(track), "--speed", "100", *BANDS]) == 0
    out = capsys.readouterr()
    head = "\n".join(ln for ln in out.out.splitlines() if ln.startswith("#"))
    for text in (head, out.err):  # the CSV on standard output, the summary on standard error
        assert "per wheel-rail contact" in text
        assert "wheel-rail contact above a sleeper" in text
        assert "damper lumped, one element per bay at mid-span" in text
        assert "FE wheel" in text
    assert not out.err.lstrip().startswith("#") and "band_hz" not in out.err
    totals = _totals(out.out)
    for comp in ("rail_vertical", "rail_lateral", "sleeper", "wheel"):
        assert totals[f"{comp}_damper_reduction_db"] == pytest.approx(
            totals[f"{comp}_{LEVEL}_without_damper"] - totals[f"{comp}_{LEVEL}"], abs=0.011)
    saving = [ln for ln in out.err.splitlines() if ln.strip().startswith("saving")][0]
    assert [float(x) for x in saving.split("]")[1].split()] == pytest.approx(
        [totals[f"{c}_damper_reduction_db"] for c in ("rail_vertical", "rail_lateral",
                                                       "sleeper", "wheel")]
        + [totals["damper_reduction_db"]], abs=0.006)


def test_a_smeared_track_says_the_contact_position_does_not_matter(tmp_path, capsys):
    assert main(["noise", "example", "--speed", "100", *BANDS]) == 0
    err = capsys.readouterr().err
    assert "smeared (continuous" in err and "contact position along the rail does not" in err


def test_the_readme_quotes_the_computed_trial_error(sens):
    """The README's "over-predicts them by X–Y dB(A)" is what --sensitivity computes."""
    _, text = sens
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    m = re.search(r"over-predicts them by (-?[\d.]+)–(-?[\d.]+) dB\(A\)", readme)
    assert m, "README does not quote the trial error"
    cited = re.search(r"over-predicted by (-?[\d.]+) to (-?[\d.]+) dB\(A\)", text)
    assert cited and (m.group(1), m.group(2)) == (cited.group(1), cited.group(2))


def test_without_a_damper_the_range_is_of_the_total_only(tmp_path, capsys):
    track = tmp_path / "plain.toml"
    track.write_text(DAMPER_TRACK.read_text().split("[damper]")[0])
    assert main(["noise", str(track), "--speed", "100", *BANDS, "--sensitivity"]) == 0
    err = capsys.readouterr().err
    assert "sensitivity: 9 runs" in err and "damper smeared/lumped" not in err
    assert "range of the total" in err and "range of the damper saving" not in err
    assert "saving [dB(A)]" not in err
