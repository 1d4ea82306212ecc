"""Campaigns: validation, shards that add up to the whole, merge checks, independent runs."""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from cabiso.analysis.seismic import seismic_response
from cabiso.campaign.file import load_campaign
from cabiso.campaign.table import merge, read_table
from cabiso.cli import main
from cabiso.models.cabinet import Cabinet
from cabiso.models.isolator import Isolator
from cabiso.motions.synthetic import synthesize_ec8
from cabiso.units import STANDARD_GRAVITY

REPO = Path(__file__).resolve().parents[1]
#: A small grid: 2 masses x 2 k_w x one 12.5 s EC8 motion (dt 0.01 s) x 2 scale factors.
CAMPAIGN = """\
[campaign]
name = "small grid"
stroke = 0.05
free_vibration_s = 1.0

[vary]
mass = [120.0, 220.0]
kw = [3.0, 12.5]

[records]
synthetic = {type = 1, ground = "B", ag_g = 0.32, seeds = [7], duration_s = 12.5}
scales = [0.5, 1.0]
"""


def _write(folder: Path, text: str, name="campaign.toml") -> Path:
    path = folder / name
    path.write_text(textwrap.dedent(text))
    return path


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The campaign run as 1 shard and as 3 shards (separate main calls), both merged."""
    root = tmp_path_factory.mktemp("campaign")
    path = _write(root, CAMPAIGN)
    assert main(["campaign", "run", str(path), "--out", str(root / "one")]) == 0
    for k in (1, 2, 3):
        assert main(["campaign", "run", str(path), "--shard", f"{k}/3",
                     "--out", str(root / "three")]) == 0
    for name in ("one", "three"):
        assert main(["campaign", "merge", str(path), str(root / name),
                     "--out", str(root / f"{name}.csv")]) == 0
    return root


def _one_line_error(capsys, *keys):
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert re.match(r"cabiso campaign (plan|run|merge): error: ", err), err
    for key in keys:
        assert key in err, (key, err)
    return err


@pytest.mark.parametrize("text, keys", [
    (CAMPAIGN.replace("stroke = 0.05", "strok = 0.05"), ["[campaign]", "'strok'"]),
    (CAMPAIGN + "[extra]\nx = 1\n", ["[extra]"]),
    (CAMPAIGN.replace("kw = [", "kww = ["), ["[vary]", "'kww'"]),
    (CAMPAIGN.replace("kw = [", "bw_a = ["), ["[vary]", "'bw_a'"]),   # classic-law key
    (CAMPAIGN.replace("mass = [120.0, 220.0]", "mass = []"), ["[vary] mass", "empty"]),
    (CAMPAIGN.replace("scales = [0.5, 1.0]", "scales = []"), ["[records] scales", "empty"]),
    (CAMPAIGN.replace("mass = [120.0, 220.0]", "mass = [120.0, -1.0]"),
     ["[vary] mass[1]", "mass must be > 0"]),
    (CAMPAIGN.replace("kw = [3.0, 12.5]", "kw = [3.0, 3.0]"), ["[vary] kw", "twice"]),
    (CAMPAIGN.replace("synthetic = {", "files = ['missing.AT2']\nsynthetic = {"),
     ["[records] files[0]", "missing.AT2", "no such file"]),
    (CAMPAIGN.replace("duration_s = 12.5", "duration_s = 8"),
     ["[records.synthetic]", "duration_s"]),
    (CAMPAIGN.replace("ground = \"B\", ", ""), ["[records.synthetic]", "'ground'"]),
    (CAMPAIGN.replace("[vary]", "[isolator]\nke = 1.0\n[vary]"), ["[isolator]", "missing"]),
    (CAMPAIGN.replace("kw = [", "stroke = [0.04, 0.06]\nkw = ["), ["stroke", "one place"]),
    (CAMPAIGN.replace("stroke = 0.05", "stroke = 0.05 0.06"), ["not valid TOML"]),
    ("name = 'x'\n" + CAMPAIGN, ["'name'", "outside any section"]),
    (CAMPAIGN.replace("type = 1", 'type = "1"'),                      # issue 9, sec. 6
     ["[records.synthetic] type", "'1'"]),
    (CAMPAIGN.replace("type = 1", "type = 1.0"), ["[records.synthetic] type", "1.0"]),
    (CAMPAIGN.replace('ground = "B"', "ground = 2"), ["[records.synthetic] ground"]),
])
def test_bad_campaign_file_is_one_line_exit_2(tmp_path, capsys, text, keys):
    path = _write(tmp_path, text)
    assert main(["campaign", "plan", str(path)]) == 2
    _one_line_error(capsys, str(path), *keys)
    assert main(["campaign", "run", str(path), "--out", str(tmp_path / "out")]) == 2
    _one_line_error(capsys, str(path))
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("spec", ["0/3", "4/3", "3", "a/3", "1/0", "-1/2", "1/2/3"])
def test_bad_shard_spec_exit_2(tmp_path, capsys, spec):
    path = _write(tmp_path, CAMPAIGN)
    assert main(["campaign", "run", str(path), "--shard", spec, "--out",
                 str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--shard" in err
    assert not (tmp_path / "o").exists()


def test_plan(tmp_path, capsys):
    path = _write(tmp_path, CAMPAIGN)
    assert main(["campaign", "plan", str(path), "--json"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert plan["cases"] == 8 and plan["variants"] == 4 and plan["runs_per_record"] == 2
    assert plan["vary"] == {"mass_kg": [120.0, 220.0], "kw_n": [3.0, 12.5]}
    # samples: 4 variants x 2 scales x (1251 record samples + 100 tail samples)
    assert plan["samples"] == 4 * 2 * (1251 + 100)
    assert plan["suggested_shards"] == 1
    # the one synthetic motion is made once, its 1251 samples at the matching's cost
    from cabiso.campaign.spec import SECONDS_PER_SAMPLE, SYNTHESIS_SECONDS_PER_SAMPLE
    assert plan["estimated_synthesis_core_s"] == pytest.approx(
        1251 * SYNTHESIS_SECONDS_PER_SAMPLE)
    assert plan["estimated_core_s"] == pytest.approx(
        plan["samples"] * SECONDS_PER_SAMPLE + plan["estimated_synthesis_core_s"])
    ids = [c.case_id for c in load_campaign(path).cases()]
    assert ids == [c.case_id for c in load_campaign(path).cases()]  # stable
    assert len({i.split("-")[1] for i in ids}) == 8             # hashes differ


def test_plan_and_run_of_one_case_say_one_case(tmp_path, capsys):
    one = CAMPAIGN.replace("mass = [120.0, 220.0]", "mass = [120.0]") \
        .replace("kw = [3.0, 12.5]", "kw = [3.0]").replace("scales = [0.5, 1.0]", "scales = [1.0]")
    path = _write(tmp_path, one)
    assert main(["campaign", "plan", str(path)]) == 0
    out = capsys.readouterr().out
    assert "1 case = 1 cabinet variant x 1 record x 1 scale factor\n" in out
    assert main(["campaign", "run", str(path), "--out", str(tmp_path / "o")]) == 0
    captured = capsys.readouterr()
    assert "1 of 1 case (1 cabinet-record run)" in captured.err
    assert "shard 1/1: 1 case in" in captured.err
    assert "(1 case," in captured.out and "cases" not in captured.out + captured.err


def test_shards_add_up_to_the_single_run(runs):
    one, three = read_table(runs / "one.csv"), read_table(runs / "three.csv")
    assert len(one) == 8
    assert one == three  # every number, exactly
    for k in (1, 2, 3):  # round-robin
        sidecar = json.loads((runs / "three" / f"shard-{k}-of-3.json").read_text())
        assert [int(c.split("-")[0][1:]) % 3 for c in sidecar["case_ids"]] \
            == [k - 1] * len(sidecar["case_ids"])
    for row in one:  # internal consistency of each row
        assert row["acceleration_ratio"] == row["pga_ms2"] / row["peak_cabinet_acceleration_ms2"]
        assert row["stroke_exceeded"] == (row["peak_relative_displacement_m"] > 0.05)
        assert row["energy_balance_error"] < 1e-6
    by_scale = {(r["mass_kg"], r["kw_n"], r["scale"]): r["pga_ms2"] for r in one}
    for (m, kw, s), pga in by_scale.items():
        assert pga == pytest.approx(by_scale[(m, kw, 0.5)] * s / 0.5, rel=1e-14)


def test_rows_equal_direct_seismic_runs(runs):
    rows = read_table(runs / "one.csv")
    motion = synthesize_ec8(1, "B", 0.32 * STANDARD_GRAVITY, duration_s=12.5, seed=7)
    seen = 0
    for mass in (120.0, 220.0):
        for kw in (3.0, 12.5):
            cabinet = Cabinet(mass=mass, isolator_count=4, isolator=Isolator.wrs_btu(kw=kw))
            result = seismic_response(cabinet, motion, [0.5, 1.0], stroke=0.05,
                                      spectra=False, free_vibration=1.0)
            for run in result.runs:
                row, = [r for r in rows if (r["mass_kg"], r["kw_n"], r["scale"])
                        == (mass, kw, run.scale)]
                direct = run.to_dict()
                for key in ("pga_ms2", "peak_cabinet_acceleration_ms2", "acceleration_ratio",
                            "peak_relative_displacement_m", "residual_displacement_m",
                            "peak_isolator_force_n", "stroke_m", "stroke_exceeded",
                            "energy_balance_error"):
                    assert row[key] == direct[key], (row["case_id"], key)
                seen += 1
    assert seen == 8


def test_merge_summary(runs, capsys):
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(runs / "three"), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    rows = read_table(runs / "one.csv")
    d = [r["peak_relative_displacement_m"] for r in rows]
    ratio = [r["acceleration_ratio"] for r in rows]
    assert s["cases"] == 8 and s["shards"] == 3
    assert s["worst_peak_displacement"]["peak_relative_displacement_m"] == max(d)
    assert s["stroke_exceeded_fraction"] == sum(r["stroke_exceeded"] for r in rows) / 8
    assert s["best_acceleration_ratio"]["acceleration_ratio"] == max(ratio)
    assert s["worst_acceleration_ratio"]["acceleration_ratio"] == min(ratio)
    heavy = [r["peak_relative_displacement_m"] for r in rows if r["mass_kg"] == 220.0]
    entry, = [e for e in s["by_parameter"]["mass_kg"] if e["value"] == 220.0]
    assert (entry["min_peak_relative_displacement_m"], entry["max_peak_relative_displacement_m"]) \
        == (min(heavy), max(heavy))
    assert set(s["by_parameter"]) == {"mass_kg", "kw_n", "scale", "record"}


def _copy(runs, tmp_path) -> Path:
    folder = tmp_path / "three"
    shutil.copytree(runs / "three", folder)
    return folder


@pytest.mark.parametrize("remove", ["shard-2-of-3.json", "shard-2-of-3.csv"])
def test_merge_detects_a_missing_shard(runs, tmp_path, capsys, remove):
    folder = _copy(runs, tmp_path)
    (folder / remove).unlink()
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder)]) == 2
    _one_line_error(capsys, str(folder), "2/3")


def test_merge_detects_a_shard_of_another_campaign(runs, tmp_path, capsys):
    folder = _copy(runs, tmp_path)
    other = _write(tmp_path, CAMPAIGN.replace("small grid", "small grid, edited"), "other.toml")
    assert main(["campaign", "run", str(other), "--shard", "3/3", "--out", str(folder)]) == 0
    capsys.readouterr()
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder),
                 "--out", str(tmp_path / "m.csv")]) == 2
    _one_line_error(capsys, "3/3", "different campaign")
    assert not (tmp_path / "m.csv").exists()


def test_merge_detects_duplicates_and_mixed_splits(runs, tmp_path, capsys):
    folder = _copy(runs, tmp_path)
    for ext in ("csv", "json"):  # shard 2 claims shard 1's cases
        shutil.copy(folder / f"shard-1-of-3.{ext}", folder / f"shard-2-of-3.{ext}")
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder)]) == 2
    _one_line_error(capsys, "shard-2-of-3.json", "'shard' is 1", "for shard 2/3")
    folder = _copy(runs, tmp_path / "b")
    shutil.copy(runs / "one" / "shard-1-of-1.csv", folder)
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder)]) == 2
    _one_line_error(capsys, "different splits")
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(tmp_path / "nothing")]) == 2
    _one_line_error(capsys, "no such folder")


def test_shards_in_two_processes_at_once(runs, tmp_path):
    """Two OS processes, started together, write one shared folder; the merge is whole."""
    path = _write(tmp_path, CAMPAIGN)
    out = tmp_path / "shared"
    code = "import sys; from cabiso.cli import main; raise SystemExit(main(sys.argv[1:]))"
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    procs = [subprocess.Popen([sys.executable, "-c", code, "campaign", "run", str(path),
                               "--shard", f"{k}/2", "--workers", "1", "--out", str(out),
                               "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              env=env, text=True) for k in (1, 2)]
    results = [p.communicate(timeout=120) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [err for _, err in results]
    reports = [json.loads(stdout) for stdout, _ in results]
    assert [r["cases"] for r in reports] == [4, 4]
    table = merge(path, out)
    assert list(table.rows) == read_table(runs / "one.csv")
    assert math.isfinite(table.to_dict()["max_energy_balance_error"])


# --- tampered shards (issue 9, sec. 5): each refused with one line, never a traceback ----

def _rows(path):
    import csv
    with open(path, newline="") as f:
        return list(csv.reader(f))


def _write_rows(path, rows):
    import csv
    with open(path, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)


def _edit_csv(folder, k, edit, rehash):
    """Apply ``edit(header, body)`` to shard k of 3; with ``rehash`` fix the digest too."""
    import hashlib
    path = folder / f"shard-{k}-of-3.csv"
    header, *body = _rows(path)
    edit(header, body)
    _write_rows(path, [header, *body])
    if rehash:   # a careful forger: the digest agrees, the content checks must still hold
        _edit_sidecar(folder, k, lambda s: s.update(
            csv_sha256=hashlib.sha256(path.read_bytes()).hexdigest()))


def _edit_sidecar(folder, k, edit):
    path = folder / f"shard-{k}-of-3.json"
    data = json.loads(path.read_text())
    edit(data)
    path.write_text(json.dumps(data))


def _cell(header, body, column, row=0, value=None, scale=None):
    i = header.index(column)
    body[row][i] = value if value is not None else repr(float(body[row][i]) * scale)


def _flip_stroke(header, body):
    i = header.index("stroke_exceeded")
    body[0][i] = "1" if body[0][i] == "0" else "0"


def _swap_index(header, body):
    i = header.index("case_index")
    body[0][i], body[1][i] = body[1][i], body[0][i]


def _rename(old, new):
    def edit(header, body):
        header[header.index(old)] = new
    return edit


def _drop(column):
    def edit(header, body):
        i = header.index(column)
        del header[i]
        for row in body:
            del row[i]
    return edit


def _extra(header, body):
    header.append("comment")
    for row in body:
        row.append("mine")


_CSV_TAMPERING = {
    "peak displacement changed": (lambda h, b: _cell(h, b, "peak_relative_displacement_m",
                                                     scale=1.01), "SHA-256"),
    "a value nan": (lambda h, b: _cell(h, b, "peak_relative_displacement_m", value="nan"),
                    "not a finite number"),
    "stroke_exceeded flipped": (_flip_stroke, "stroke_exceeded"),
    "case_index swapped": (_swap_index, "case_index"),
    "mass_kg edited": (lambda h, b: _cell(h, b, "mass_kg", scale=1.5), "mass_kg"),
    "scale edited": (lambda h, b: _cell(h, b, "scale", value="2.0"), "scale"),
    "ratio edited": (lambda h, b: _cell(h, b, "acceleration_ratio", scale=0.9),
                     "acceleration_ratio"),
    "stroke_m edited": (lambda h, b: _cell(h, b, "stroke_m", value="0.5"), "stroke_m"),
    "a word for a number": (lambda h, b: _cell(h, b, "pga_ms2", value="big"),
                            "pga_ms2 is not a number"),
    "column renamed": (_rename("residual_displacement_m", "residual_m"),
                       "column 'residual_displacement_m' missing"),
    "column missing": (_drop("energy_balance_error"), "'energy_balance_error' missing"),
    "column added": (_extra, "unexpected column 'comment'"),
    "row dropped": (lambda h, b: b.pop(), "rows, the shard has"),
    "row added": (lambda h, b: b.append(list(b[0])), "more rows than"),
}


# A result edited with its digest recomputed cannot be detected without running the case
# again (documented in cabiso.campaign): that one combination is not listed.
@pytest.mark.parametrize("name, rehash", [
    (name, rehash) for name in _CSV_TAMPERING for rehash in (False, True)
    if not (rehash and name == "peak displacement changed")])
def test_merge_refuses_a_tampered_shard_csv(runs, tmp_path, capsys, name, rehash):
    edit, words = _CSV_TAMPERING[name]
    folder = _copy(runs, tmp_path)
    _edit_csv(folder, 1, edit, rehash)
    out = tmp_path / "table.csv"
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder),
                 "--out", str(out)]) == 2
    _one_line_error(capsys, "shard-1-of-3.csv", *([words] if rehash else ["SHA-256"]))
    assert not out.exists()


_SIDECAR_TAMPERING = {
    "cases_total missing": (lambda s: s.pop("cases_total"), "key 'cases_total' missing"),
    "varied_columns missing": (lambda s: s.pop("varied_columns"), "'varied_columns' missing"),
    "cases_total a string": (lambda s: s.update(cases_total="8"),
                             "'cases_total' must be a whole number, got '8'"),
    "varied_columns a string": (lambda s: s.update(varied_columns="mass_kg"),
                                "'varied_columns' must be a list"),
    "case_ids of numbers": (lambda s: s.update(case_ids=[1, 2, 3]), "list of strings"),
    "shard a string": (lambda s: s.update(shard="1"), "'shard' must be a whole number"),
    "shard a bool": (lambda s: s.update(shard=True), "'shard' must be a whole number"),
    "cases_total lowered": (lambda s: s.update(cases_total=7), "'cases_total' is 7"),
    "shard field wrong": (lambda s: s.update(shard=3), "'shard' is 3"),
    "shards field wrong": (lambda s: s.update(shards=4), "'shards' is 4"),
    "campaign renamed": (lambda s: s.update(campaign="other"), "'campaign' is 'other'"),
    "varied_columns edited": (lambda s: s.update(varied_columns=["kw_n", "mass_kg"]),
                              "'varied_columns'"),
    "case id edited": (lambda s: s["case_ids"].__setitem__(0, "c0-00000000"),
                       "'case_ids' is 'c0-00000000'"),
    "no digest (older cabiso)": (lambda s: s.pop("csv_sha256"), "older cabiso"),
    "unknown key": (lambda s: s.update(note="hi"), "unknown key 'note'"),
    "hash of another campaign": (lambda s: s.update(campaign_hash="0" * 64),
                                 "different campaign"),
}


@pytest.mark.parametrize("name", list(_SIDECAR_TAMPERING))
def test_merge_refuses_a_tampered_sidecar(runs, tmp_path, capsys, name):
    edit, words = _SIDECAR_TAMPERING[name]
    folder = _copy(runs, tmp_path)
    _edit_sidecar(folder, 2, edit)
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder)]) == 2
    _one_line_error(capsys, "2/3" if name == "hash of another campaign"
                    else "shard-2-of-3.json", words)


@pytest.mark.parametrize("text, words", [
    ("[1, 2]", "not a JSON object"), ("{", "not JSON"), ("", "not JSON")])
def test_merge_refuses_a_sidecar_that_is_no_json_object(runs, tmp_path, capsys, text, words):
    folder = _copy(runs, tmp_path)
    (folder / "shard-3-of-3.json").write_text(text)
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder)]) == 2
    _one_line_error(capsys, "shard-3-of-3.json", words)


@pytest.mark.parametrize("names, words", [
    (("shard-4-of-3.csv", "shard-4-of-3.json"), "no shard 4 of 3"),  # like shard-5-of-4
    (("shard-0-of-3.csv",), "no shard 0 of 3"),
    (("shard-01-of-3.csv",), "not a shard name"),
])
def test_merge_refuses_extra_shard_names(runs, tmp_path, capsys, names, words):
    folder = _copy(runs, tmp_path)
    for name in names:
        shutil.copy(folder / f"shard-1-of-3{Path(name).suffix}", folder / name)
    assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder)]) == 2
    _one_line_error(capsys, names[0], words)


def test_merge_checks_the_shards_against_the_campaign_file(runs, tmp_path, capsys):
    folder = _copy(runs, tmp_path)
    edited = _write(tmp_path, CAMPAIGN.replace("scales = [0.5, 1.0]", "scales = [0.5, 1.5]"))
    assert main(["campaign", "merge", str(edited), str(folder)]) == 2
    _one_line_error(capsys, "different campaign", str(edited))
    assert main(["campaign", "merge", str(folder)]) == 2   # the campaign file is required


def test_merge_refuses_an_output_inside_the_runs_folder(runs, tmp_path, capsys):
    folder = _copy(runs, tmp_path)
    before = (folder / "shard-1-of-3.csv").read_bytes()
    for out in (folder / "shard-1-of-3.csv", folder / "sub" / "table.csv",
                folder / "table.csv"):
        assert main(["campaign", "merge", str(runs / "campaign.toml"), str(folder),
                     "--out", str(out), "--force"]) == 2
        _one_line_error(capsys, "inside the runs folder")
    assert (folder / "shard-1-of-3.csv").read_bytes() == before
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        p.name for p in (runs / "three").iterdir())


def test_merge_and_run_refuse_to_overwrite_a_users_file(runs, tmp_path, capsys):
    mine = tmp_path / "table.csv"
    mine.write_text("my own table\n")
    args = ["campaign", "merge", str(runs / "campaign.toml"), str(runs / "three")]
    assert main([*args, "--out", str(mine)]) == 2
    _one_line_error(capsys, str(mine), "--force")
    assert mine.read_text() == "my own table\n"
    assert main([*args, "--out", str(mine), "--force"]) == 0
    assert read_table(mine) == read_table(runs / "one.csv")
    assert main([*args, "--out", str(mine)]) == 0    # cabiso's now: replaced freely
    capsys.readouterr()
    runs_folder = tmp_path / "shared"
    runs_folder.mkdir()
    (runs_folder / "shard-1-of-2.csv").write_text("a user's file of that name\n")
    assert main(["campaign", "run", str(runs / "campaign.toml"), "--shard", "1/2",
                 "--out", str(runs_folder)]) == 2
    _one_line_error(capsys, "shard-1-of-2.csv", "--force")
    assert (runs_folder / "shard-1-of-2.csv").read_text() == "a user's file of that name\n"
