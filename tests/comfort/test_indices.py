"""The index registry: its entries against the standards and the paper, and its monopoly on the words.

Every label, plot-axis text, description, rating-scale name and Wz-form text of an index lives in
``railride/comfort/indices.py`` (of the stability outputs in ``railride/stability/outputs.py``); every
spelling of the acceleration unit in ``railride/units.py``. The
scan below fails if another module spells one of them as a string of its own (docstrings and prose
that merely mention an index are not scanned: only string values the code uses).
"""

import ast
import json
import math
from pathlib import Path

import pytest

import railride
from railride.comfort.en12299_2009 import COMFORT_SCALE, comfort_rating
from railride.comfort.indices import (
    ALIASES,
    INDICES,
    LATERAL,
    MEAN_COMFORT,
    RIDE_COMFORT,
    RIDE_QUALITY,
    SEATED,
    VERTICAL,
    WZ_FORMS,
    axis_label,
    comfort_index,
    index_units,
)
from railride.comfort.sperling import (
    RIDE_COMFORT_SCALE,
    RIDE_QUALITY_SCALE,
    WZ_EXPONENTS,
    ride_comfort_rating,
    ride_quality_rating,
)
from railride.errors import RailrideError
from railride.frequency.sweep import ALL_QUANTITIES
from railride.stability.outputs import STABILITY_OUTPUTS
from railride.units import ACCELERATION, DIMENSIONLESS, name_unit, unit_text

ROOT = Path(railride.__file__).parent
OWNERS = {ROOT / "comfort" / "indices.py", ROOT / "units.py", ROOT / "stability" / "outputs.py"}


def _code_strings(path):
    """``(line, text)`` of every string constant of a module that is not a docstring."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    docs = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list):
            docs.update(id(s.value) for s in body
                        if isinstance(s, ast.Expr) and isinstance(s.value, ast.Constant) and isinstance(s.value.value, str))
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs]


WORDS = ({w for i in INDICES.values() for w in (i.label, i.axis, i.description)}
         | {s.name for s in (RIDE_QUALITY, RIDE_COMFORT, MEAN_COMFORT)} | {f.text for f in WZ_FORMS.values()}
         | {w for o in STABILITY_OUTPUTS.values() for w in (o.label, o.axis, o.description)})
UNIT_SPELLINGS = {ACCELERATION, unit_text(ACCELERATION, "unicode"), unit_text(ACCELERATION, "tex"), "m/s2"}


def test_no_other_module_spells_an_index_word_or_unit():
    found = []
    for path in sorted(ROOT.rglob("*.py")):
        if path in OWNERS:
            continue
        for line, text in _code_strings(path):
            stripped = text.strip()
            if stripped in WORDS or stripped in UNIT_SPELLINGS - {"m/s2"}:
                found.append(f"{path.relative_to(ROOT)}:{line}: {text!r}")
    assert not found, "index words or units spelled outside the registry:\n" + "\n".join(found)


def test_the_scan_sees_a_spelled_label(tmp_path):
    """The scanner finds a label in code and ignores it in a docstring."""
    probe = tmp_path / "probe.py"
    probe.write_text('"""Wz RQ in a docstring."""\nNAMES = ("Wz RQ", "m/s^2")\n', encoding="utf-8")
    texts = [t for _, t in _code_strings(probe)]
    assert texts == ["Wz RQ", "m/s^2"]


@pytest.mark.parametrize("key", list(INDICES), ids=list(INDICES))
def test_each_entry_is_complete_and_its_column_carries_its_unit(key):
    i = INDICES[key]
    assert i.key == key and i.label and i.axis and i.description and i.standard
    assert i.unit in (DIMENSIONLESS, ACCELERATION) and i.unit.isascii() and i.column.isascii()
    # the naming rule: a column's suffix says its unit (m/s^2 -> _m_s2); a dimensionless index has none
    assert name_unit(i.column) == (None if i.unit == DIMENSIONLESS else i.unit)
    assert index_units()[i.column] == index_units()[i.key] == i.unit
    assert comfort_index(i.column) is i and comfort_index(key.upper()) is i


def test_the_registry_is_what_the_engine_evaluates():
    """The floor's indices are what the sweep engine evaluates; the seated one (N_VA) needs a seat as well."""
    assert tuple(INDICES) == VERTICAL + LATERAL + SEATED
    assert VERTICAL + LATERAL == ALL_QUANTITIES
    assert SEATED == ("nva",) and INDICES["nva"].position == "seat"
    assert {INDICES[q].position for q in VERTICAL + LATERAL} == {"floor"}
    assert {ALIASES[a] for a in ALIASES} <= set(INDICES)


def test_an_unknown_index_is_one_line():
    with pytest.raises(RailrideError, match=r"^index = 'n_va' is invalid: allowed is one of wz_rq, .*a_v_health, nva \(or rq, rc\)$"):
        comfort_index("n_va")


# Sperling's scales (paper Figures 2 and 3), read conservatively: a value on a bound rates in the lower band
@pytest.mark.parametrize("wz, quality, comfort", [
    (0.5, "very good", "just noticeable"),
    (1.0, "very good", "just noticeable"),
    (1.0001, "good", "clearly noticeable"),
    (2.4, "satisfactory", "more pronounced but not unpleasant"),
    (3.1, "acceptable for running", "very irregular"),
    (4.4, "not acceptable for running", "extremely unpleasant; prolonged exposure harmful"),
    (5.0, "dangerous", "extremely unpleasant; prolonged exposure harmful"),
    (7.0, "dangerous", "extremely unpleasant; prolonged exposure harmful"),
], ids=lambda v: str(v))
def test_sperling_scales(wz, quality, comfort):
    assert ride_quality_rating(wz) == INDICES["wz_rq"].rate(wz) == quality
    assert ride_comfort_rating(wz) == INDICES["wz_rc"].rate(wz) == comfort


# EN 12299:2009, the scale of N: bounds exclusive (1 <= N < 2 is comfortable), the table in package data
@pytest.mark.parametrize("n, text", [(0.0, "very comfortable"), (0.999, "very comfortable"), (1.0, "comfortable"),
                                     (3.99, "medium"), (4.0, "uncomfortable"), (5.0, "very uncomfortable"),
                                     (12.0, "very uncomfortable")], ids=lambda v: str(v))
def test_en12299_scale(n, text):
    assert comfort_rating(n) == INDICES["nmv_z"].rate(n) == text


def test_the_standards_modules_read_their_scales_from_the_registry():
    data = json.loads((ROOT / "data" / "en12299_comfort.json").read_text(encoding="utf-8"))
    assert COMFORT_SCALE == MEAN_COMFORT.bands == tuple((b, t) for b, t in data["scale"]["levels"])
    assert RIDE_QUALITY_SCALE is RIDE_QUALITY.bands and RIDE_COMFORT_SCALE is RIDE_COMFORT.bands
    assert WZ_EXPONENTS == {"paper": (3, 0.1), "rms": (2, 0.15)}      # paper eq. 39; the r.m.s. form
    assert INDICES["rms"].rate(1.0) == "" and INDICES["wz_rq"].rate(math.nan) == ""


def test_axis_labels_render_the_unit():
    assert axis_label("wz_rq") == "Sperling $W_z$ RQ [-]"
    assert axis_label("rms_m_s2") == "r.m.s. acceleration [m/s$^2$]"


@pytest.mark.parametrize("name, allowed, message", [
    ("nva", ("nmv", "nvd"), r"^index = 'nva' is invalid: allowed is nmv, nvd \(nva: it needs a seat transmissibility, "
                            r"seat=\)$"),
    ("nvb", ("nmv", "nvd"), r"^index = 'nvb' is invalid: allowed is nmv, nvd$"),
], ids=["seated", "unknown"])
def test_an_index_not_allowed_is_one_line_and_a_seated_one_says_it_needs_a_seat(name, allowed, message):
    from railride.comfort.indices import require_allowed
    from railride.errors import RailrideError

    require_allowed("nmv", allowed)
    with pytest.raises(RailrideError, match=message):
        require_allowed(name, allowed)
