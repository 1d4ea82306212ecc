"""The cabinet file: defaults, round trip, and one clear line for every mistake."""

import pytest

from cabiso import Cabinet, InputError, load_cabinet
from cabiso.config import cabinet_to_toml
from cabiso.isolators import BoucWenLaw, Isolator

PAPER = """
[cabinet]
mass = 165.0
isolators = 4
[isolator]
ke = 1000.0
knl = 9.0e5
sigma_v = 90.0
fr = 0.005
rho = 800.0
kw = 6.25
"""


def write(tmp_path, text):
    path = tmp_path / "cab.toml"
    path.write_text(text)
    return path


def test_no_config_is_the_paper_cabinet():
    assert load_cabinet(None) == Cabinet()


def test_issue_example_equals_the_default(tmp_path):
    assert load_cabinet(write(tmp_path, PAPER)) == Cabinet()


def test_round_trip_of_both_laws(tmp_path):
    for iso in (Isolator.wrs_btu(ke=1234.5, rho=321.0, stroke=0.07),
                Isolator(ke=10.0, kw=3.0, hysteresis=BoucWenLaw(400.0, 300.0, 100.0, 2.0))):
        cab = Cabinet(mass=80.0, isolators=6, isolator=iso)
        assert load_cabinet(write(tmp_path, cabinet_to_toml(cab))) == cab


@pytest.mark.parametrize("edit, words", [
    (("ke = 1000.0", "kee = 1000.0"), "unknown key 'kee'"),
    (("kw = 6.25\n", ""), "missing key 'kw'"),
    (("mass = 165.0", "mass = -3.0"), "mass must be > 0"),
    (("mass = 165.0", "mass = 0"), "mass must be > 0"),
    (("knl = 9.0e5", "knl = nan"), "knl must be finite"),
    (("fr = 0.005", "fr = inf"), "fr must be finite"),
    (("fr = 0.005", 'fr = "a lot"'), "fr must be a number"),
    (("isolators = 4", "isolators = 2.5"), "isolators must be a whole number"),
    (("[cabinet]", "[cabinett]"), "unknown section [cabinett]"),
    (("[cabinet]\nmass", "mass = 165.0\n[cabinet]\nmass"), "key 'mass' outside any section"),
    (("fr = 0.005", "fr = 5"), "fr must be < 1"),
    (("ke = 1000.0", "ke = "), "not valid TOML"),
])
def test_bad_files_name_the_key(tmp_path, edit, words):
    path = write(tmp_path, PAPER.replace(*edit))
    with pytest.raises(InputError) as err:
        load_cabinet(path)
    message = str(err.value)
    assert words in message and str(path) in message and "\n" not in message


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        load_cabinet(tmp_path / "nope.toml")
