"""Issue 19, items 3, 7, 8, 9: the vehicle tables' numbers, unused keys and counts, one line each (exit 2).

Every number of ``[[vehicle.equipment]]``, ``[[vehicle.passenger]]``, the air springs, the Maxwell dampers
and the FE modal table goes through THE number validator (railride._validate.number) with the limits of
its kind; a key the chosen model does not use is refused with both keys named; the attached bodies are
bounded (railride.model.vehicle.MAX_ATTACHED_BODIES).
"""

import math

import numpy as np
import pytest

from railride._validate import LIMITS
from railride.cli import cli
from railride.cli.common import run_main
from railride.config import Config, config_to_toml, load_config, parse_config
from railride.errors import ParameterError
from railride.model.vehicle import (
    MAX_ATTACHED_BODIES,
    AirSpring,
    DamperModel,
    Equipment,
    ModalTable,
    Passenger,
    Vehicle,
    unused_keys,
    variable_names,
)

EQUIPMENT = '[[vehicle.equipment]]\nname = "box"\nposition = 5.0\n'
PASSENGER = '[[vehicle.passenger]]\nposition = 5.0\n'
LC = 26.4


def refuse(tmp_path, capsys, text, *needles, command=("params",), csv=None):
    """``railride COMMAND --config FILE`` exits 2 with one line holding every needle, and writes nothing (a
    reading error names the file; a solver's error, with ``command``, the key)."""
    path = tmp_path / "v.toml"
    path.write_text(text, encoding="utf-8")
    if csv is not None:
        (tmp_path / "shapes.csv").write_text(csv, encoding="utf-8")
    before = sorted(tmp_path.iterdir())
    code = run_main(cli, [*command, "--config", str(path)])
    out, err = capsys.readouterr()
    assert code == 2, (code, err)
    assert err.count("\n") == 1 and err.startswith("railride: error: ") and "Traceback" not in err, err
    for needle in needles:
        assert needle in err, (needle, err)
    assert command != ("params",) or "v.toml: " in err
    assert sorted(tmp_path.iterdir()) == before
    return err


def fe_table(modes=1, n=50, frequency=9.0, ratio=0.02, mass=17000.0):
    x = np.linspace(0, LC, n)
    rows = "\n".join(f"{xi!r}," + ",".join(repr(math.cos((k + 1) * math.pi * xi / LC)) for k in range(modes))
                     for xi in x.tolist())
    header = "x_m," + ",".join(f"mode{k + 1}" for k in range(modes))
    toml = (f"[vehicle.modal_table]\nfrequency_hz = {[frequency] * modes}\ndamping_ratio = {[ratio] * modes}\n"
            f"modal_mass = {[mass] * modes}\nshapes = \"shapes.csv\"\n")
    return toml, header + "\n" + rows + "\n"


# ----- item 7: every number through the one validator, with limits ----------------------------------------------
HUGE = "1" + "0" * 400
CASES = {
    "equipment-mass-huge": (EQUIPMENT + "mass = 1.7e308\nfrequency = 8.0\ndamping_ratio = 0.1\n",
                            "equipment.box.mass = 1.7e+308 kg", "<= 1e+08 kg"),
    "equipment-mass-subnormal": (EQUIPMENT + "mass = 5e-324\nfrequency = 8.0\ndamping_ratio = 0.1\n",
                                 "equipment.box.mass = 5e-324 kg", "normal float"),
    "equipment-mass-400-digits": (EQUIPMENT + f"mass = {HUGE}\nfrequency = 8.0\ndamping_ratio = 0.1\n",
                                  "equipment.box.mass = an integer of 1329 bits is invalid: allowed is a number [kg]"),
    "equipment-ratio-subnormal": (EQUIPMENT + "mass = 900.0\nfrequency = 8.0\ndamping_ratio = 5e-324\n",
                                  "equipment.box.damping_ratio = 5e-324", "normal float"),
    "equipment-ratio-huge": (EQUIPMENT + "mass = 900.0\nfrequency = 8.0\ndamping_ratio = 1e3\n",
                             "equipment.box.damping_ratio = 1000.0", "<= 10"),
    "equipment-frequency": (EQUIPMENT + "mass = 900.0\nfrequency = 1e300\ndamping_ratio = 0.1\n",
                            "equipment.box.frequency = 1e+300 Hz", "<= 1000 Hz"),
    "equipment-stiffness": (EQUIPMENT + "mass = 900.0\nstiffness = 1e300\ndamping = 0.0\n",
                            "equipment.box.stiffness = 1e+300 N/m", "<= 1e+15 N/m"),
    "equipment-pitch": (EQUIPMENT + "mass = 900.0\nstiffness = 1e6\ndamping = 0.0\npitch_inertia = 1.7e308\n"
                        "mounts = [4.0, 6.0]\n", "equipment.box.pitch_inertia = 1.7e+308 kg m^2"),
    "equipment-mount-text": (EQUIPMENT + "mass = 900.0\nstiffness = 1e6\ndamping = 0.0\npitch_inertia = 100.0\n"
                             "mounts = [4.0, \"6\"]\n", "equipment.box.mounts = '6' is invalid: allowed is a number [m]", "not text"),
    "passenger-mass": (PASSENGER + "mass = 1.7e308\n", "passenger.mass = 1.7e+308 kg", "vehicle.passenger[1]"),
    "passenger-mass-400-digits": (PASSENGER + f"mass = {HUGE}\n", "passenger.mass = an integer of 1329 bits is invalid: allowed is a number [kg]"),
    "passenger-masses": (PASSENGER + 'model = "custom"\nmasses = [5e-324]\nstiffnesses = [4e4]\ndampings = [900.0]\n',
                         "passenger.masses[1] = 5e-324 kg"),
    "passenger-masses-not-list": (PASSENGER + 'model = "custom"\nmasses = 50.0\nstiffnesses = [4e4]\n'
                                  'dampings = [900.0]\n', "passenger.masses = 50.0 kg", "a list of numbers"),
    "passenger-dampings-count": (PASSENGER + 'model = "custom"\nmasses = [50.0]\nstiffnesses = [4e4]\n'
                                 'dampings = [900.0, 1.0]\n', "passenger.dampings = a list of 2", "exactly 1 number (one per mass)"),
    "passenger-cushion": (PASSENGER + "mass = 50.0\ncushion_mass = 5.0\ncushion_stiffness = 1e300\n"
                          "cushion_damping = 1.0\n", "passenger.cushion_stiffness = 1e+300 N/m"),
    "orifice-damping": ("[vehicle.secondary_air_spring]\nreservoir_stiffness = 6e5\norifice_damping = 1e300\n",
                        "vehicle.secondary_air_spring: orifice_damping = 1e+300 N s/m", "<= 1e+12 N s/m"),
    "reservoir-bool": ("[vehicle.primary_air_spring]\nreservoir_stiffness = true\norifice_damping = 1e4\n",
                       "vehicle.primary_air_spring: reservoir_stiffness = True is invalid: allowed is a number [N/m]",
                       "not true/false)"),
    "main-stiffness-subnormal": ("[vehicle.secondary_air_spring]\nreservoir_stiffness = 6e5\norifice_damping = 3e4\n"
                                 "main_stiffness = 5e-324\n", "main_stiffness = 5e-324 N/m"),
    "series-stiffness": ("[vehicle.secondary_damper]\nseries_stiffness = 1e300\n", "series_stiffness = 1e+300 N/m",
                         "(or inf)"),
    "series-stiffness-400-digits": (f"[vehicle.primary_damper]\nseries_stiffness = {HUGE}\n",
                                    "series_stiffness = an integer of 1329 bits is invalid: allowed is a number [N/m]"),
}


@pytest.mark.parametrize("text, needles", [(c[0], c[1:]) for c in CASES.values()], ids=list(CASES))
def test_table_numbers_go_through_the_validator(tmp_path, capsys, text, needles):
    refuse(tmp_path, capsys, text, *needles)


FE_CASES = {
    "frequency-huge": (dict(frequency=1.7e308), "modal_table.frequency_hz[1] = 1.7e+308 Hz"),
    "ratio-subnormal": (dict(ratio=5e-324), "modal_table.damping_ratio[1] = 5e-324", "normal float"),
    "modal-mass-huge": (dict(mass=1.7e308), "modal_table.modal_mass[1] = 1.7e+308 kg"),
    "too-many-modes": (dict(modes=21), "modal_table.frequency_hz = a list of 21", "1 ... 20"),
}


@pytest.mark.parametrize("kwargs, needles", [(c[0], c[1:]) for c in FE_CASES.values()], ids=list(FE_CASES))
def test_fe_table_numbers_go_through_the_validator(tmp_path, capsys, kwargs, needles):
    toml, csv = fe_table(**kwargs)
    refuse(tmp_path, capsys, toml, *needles, csv=csv)


@pytest.mark.parametrize("cell, needle", [("1e300", "modal_table.shapes mode 1[3] = 1e+300"),
                                          ("5e-324", "modal_table.shapes mode 1[3] = 5e-324"),
                                          ("", "modal_table.shapes mode 1[3] = nan"),
                                          ("abc", "cannot be read as a table of numbers")],
                         ids=["huge", "subnormal", "empty", "text"])
def test_fe_shapes_csv_cells_are_validated(tmp_path, capsys, cell, needle):
    toml, csv = fe_table()
    lines = csv.splitlines()
    lines[3] = lines[3].split(",")[0] + "," + cell
    refuse(tmp_path, capsys, toml, needle, csv="\n".join(lines) + "\n")


def test_fe_table_400_digit_integer_names_the_field(tmp_path, capsys):
    toml, csv = fe_table()
    refuse(tmp_path, capsys, toml.replace("[17000.0]", f"[{HUGE}]"), "modal_table.modal_mass[1] = an integer of 1329",
           csv=csv)


def test_the_limits_are_those_of_the_kinds():
    """The tables' limits are LIMITS' (mass, stiffness, damping, frequency, damping_ratio), ends inclusive."""
    for kind, make in (("mass", lambda v: Equipment("e", 1.0, v, frequency=8.0, damping_ratio=0.1)),
                       ("frequency", lambda v: Equipment("e", 1.0, 900.0, frequency=v, damping_ratio=0.1)),
                       ("damping_ratio", lambda v: Equipment("e", 1.0, 900.0, frequency=8.0, damping_ratio=v)),
                       ("stiffness", lambda v: AirSpring(v, 1.0)),
                       ("damping", lambda v: AirSpring(1e6, v))):
        lim = LIMITS[kind]
        make(lim.low), make(lim.high)
        for bad in (math.nextafter(lim.high, math.inf), math.nextafter(lim.low, -math.inf) if lim.low else -1.0):
            with pytest.raises(ParameterError, match="is invalid: allowed is a finite number"):
                make(bad)


def test_singular_stiffness_names_the_culprit_not_a_default(tmp_path, capsys):
    err = refuse(tmp_path, capsys, EQUIPMENT + "mass = 1000.0\nstiffness = 1e-3\ndamping = 0.0\n",
                 "the stiffness matrix is singular", "most extreme value is equipment.box.stiffness = 0.001 N/m",
                 command=("modes",))
    assert "carbody_mass" not in err


def test_singular_stiffness_of_a_passenger_chain_names_it(tmp_path, capsys):
    refuse(tmp_path, capsys, PASSENGER + 'model = "custom"\nmasses = [50.0, 1e-3]\nstiffnesses = [4e4, 1e-3]\n'
           'dampings = [900.0, 0.0]\n', "most extreme value is passenger.1.stiffnesses[2] = 0.001 N/m",
           command=("modes",))


# ----- item 8: counts are integers ----------------------------------------------------------------------------------
@pytest.mark.parametrize("value, needle", [("4.0", "bending_modes = 4.0 is invalid: allowed is an integer >= 1 and <= 4"),
                                           ("true", "bending_modes = True is invalid"),
                                           ('"4"', "bending_modes = '4' is invalid"),
                                           (HUGE, "bending_modes = an integer of 1329 bits is invalid")],
                         ids=["float", "bool", "text", "400-digits"])
def test_bending_modes_is_an_integer(tmp_path, capsys, value, needle):
    refuse(tmp_path, capsys, f"[vehicle]\nbending_modes = {value}\n", needle, command=("modes",))


def test_a_study_level_of_two_point_zero_is_the_count_two():
    assert Vehicle().replace(bending_modes=2.0).bending_modes == 2
    with pytest.raises(ParameterError, match="bending_modes = 2.5 is invalid"):
        Vehicle().replace(bending_modes=2.5)


# ----- item 3: a key the model does not use is an error naming both keys ------------------------------------------
AIR = "[vehicle.secondary_air_spring]\nreservoir_stiffness = 6e5\norifice_damping = 3e4\nmain_stiffness = 6e5\n"
UNUSED = {
    "secondary-air-spring": ("[vehicle]\nsecondary_vertical_stiffness = 9e5\n" + AIR,
                             "vehicle.secondary_vertical_stiffness cannot be combined with "
                             "vehicle.secondary_air_spring.main_stiffness"),
    "primary-air-spring": ("[vehicle]\nprimary_stiffness = 9e5\n[vehicle.primary_air_spring]\nreservoir_stiffness = "
                           "6e5\norifice_damping = 3e4\nmain_stiffness = 6e5\n",
                           "vehicle.primary_stiffness cannot be combined with vehicle.primary_air_spring.main_stiffness"),
    "maxwell-without-damper": ("[vehicle]\nsecondary_vertical_damping = 0.0\n[vehicle.secondary_damper]\n"
                               "series_stiffness = 3e6\n", "vehicle.secondary_damper.series_stiffness cannot be "
                               "combined with vehicle.secondary_vertical_damping = 0"),
    "equipment-frequency-and-stiffness": (EQUIPMENT + "mass = 900.0\nfrequency = 8.0\ndamping_ratio = 0.1\n"
                                          "stiffness = 1e6\n", "equipment.box.stiffness cannot be combined with "
                                          "equipment.box.frequency"),
    "equipment-ratio-and-damping": (EQUIPMENT + "mass = 900.0\nstiffness = 1e6\ndamping_ratio = 0.1\n",
                                    "equipment.box.stiffness cannot be combined with equipment.box.damping_ratio"),
    "passenger-model-and-masses": (PASSENGER + "mass = 50.0\nmasses = [50.0]\n",
                                   "passenger.masses cannot be combined with passenger.model = 'fairley-griffin-1989'"),
    "custom-passenger-and-mass": (PASSENGER + 'model = "custom"\nmass = 50.0\nmasses = [50.0]\nstiffnesses = [4e4]\n'
                                  'dampings = [900.0]\n', "passenger.mass cannot be combined with passenger.model = "
                                  "'custom'"),
}


@pytest.mark.parametrize("text, needle", list(UNUSED.values()), ids=list(UNUSED))
def test_an_unused_key_names_both_keys(tmp_path, capsys, text, needle):
    refuse(tmp_path, capsys, text, needle)


@pytest.mark.parametrize("key", ["bending_frequency = 6.0", "bending_stiffness = 2e9", "bending_damping_time = 1e-3",
                                 "bending_modes = 2"], ids=lambda k: k.split(" ")[0])
def test_the_fe_table_replaces_the_beam_keys(tmp_path, capsys, key):
    toml, csv = fe_table()
    name = key.split(" ")[0]
    refuse(tmp_path, capsys, f"[vehicle]\n{key}\n" + toml, f"{name}", "modal_table", csv=csv)


def test_an_air_spring_vehicle_file_reads_back_and_says_what_is_unused(tmp_path):
    """`railride params` of a vehicle whose air spring replaces the stiffness comments the unused key out."""
    vehicle = parse_config({"vehicle": {"secondary_air_spring": {"reservoir_stiffness": 6e5, "orifice_damping": 3e4,
                                                                 "main_stiffness": 6e5}}}).vehicle
    text = config_to_toml(Config(vehicle))
    line = next(ln for ln in text.splitlines() if "secondary_vertical_stiffness" in ln)
    assert line.startswith("# secondary_vertical_stiffness = ") and "not used" in line
    (tmp_path / "v.toml").write_text(text)
    assert load_config(tmp_path / "v.toml").vehicle == vehicle


def test_an_fe_vehicle_file_reads_back(tmp_path):
    toml, csv = fe_table()
    (tmp_path / "shapes.csv").write_text(csv)
    (tmp_path / "a.toml").write_text(toml)
    vehicle = load_config(tmp_path / "a.toml").vehicle
    text = config_to_toml(Config(vehicle)).replace("modal_shapes.csv", "shapes.csv")
    assert "\nbending_modes" not in text and "\nbending_stiffness" not in text
    (tmp_path / "b.toml").write_text(text)
    assert load_config(tmp_path / "b.toml").vehicle == vehicle


def test_studies_cannot_vary_an_unused_key():
    v = Vehicle(secondary_air_spring=AirSpring(6e5, 3e4, main_stiffness=6e5))
    assert set(unused_keys(v)) == {"secondary_vertical_stiffness"}
    assert "secondary_vertical_stiffness" not in variable_names(v)
    with pytest.raises(ParameterError, match="'secondary_vertical_stiffness' is not used by this vehicle: the air "
                                             "spring's main_stiffness replaces"):
        v.replace(secondary_vertical_stiffness=9e5)
    assert v.replace(**{"secondary_air_spring.main_stiffness": 9e5}).secondary_air_spring.main_stiffness == 9e5
    with pytest.raises(ParameterError, match="'secondary_damper.series_stiffness' is not used"):
        Vehicle(secondary_damper=DamperModel(3e6)).replace(secondary_vertical_damping=0.0).replace(
            **{"secondary_damper.series_stiffness": 1e6})


def test_with_an_fe_table_bending_frequency_scales_the_table():
    x = np.linspace(0, LC, 10)
    t = ModalTable((9.0, 20.0), (0.02, 0.02), (1.7e4, 1.7e4), x, (np.cos(np.pi * x / LC), np.cos(2 * np.pi * x / LC)))
    v = Vehicle(modal_table=t).replace(bending_frequency=6.0)
    assert v.modal_table.frequency_hz == pytest.approx((6.0, 20.0 * 6.0 / 9.0), rel=1e-15)
    with pytest.raises(ParameterError, match="bending_modes = 2 cannot be combined with a modal_table"):
        Vehicle(modal_table=t, bending_modes=2)


# ----- item 9: the attached bodies are bounded ---------------------------------------------------------------------
def test_attached_bodies_are_bounded(tmp_path, capsys):
    items = "".join(f'[[vehicle.equipment]]\nname = "e{k}"\nposition = 5.0\nmass = 10.0\nfrequency = 8.0\n'
                    "damping_ratio = 0.1\n" for k in range(MAX_ATTACHED_BODIES))
    refuse(tmp_path, capsys, items + PASSENGER + "mass = 50.0\n", f"= {MAX_ATTACHED_BODIES} + 1 items is invalid",
           f"at most {MAX_ATTACHED_BODIES} attached bodies")
    (tmp_path / "ok.toml").write_text(items)
    assert len(load_config(tmp_path / "ok.toml").vehicle.equipment) == MAX_ATTACHED_BODIES
    with pytest.raises(ParameterError, match=f"at most {MAX_ATTACHED_BODIES} attached bodies"):
        Vehicle(passengers=(Passenger(5.0, mass=50.0),) * (MAX_ATTACHED_BODIES + 1))


# ----- found by the fuzz run: a Maxwell branch too fast to keep --------------------------------------------------
def test_a_tiny_orifice_damping_is_its_plain_damper(tmp_path, capsys):
    """orifice_damping = 7e-264 N s/m (a normal float) made the branch's rate ks/c = 1.4e267 1/s overflow the
    state matrix (exit 3); beyond MAX_RELAXATION_RATE the branch is its plain damper, here a zero one."""
    from railride.model.assembly import assemble
    from railride.model.description import MAX_RELAXATION_RATE

    tiny = Vehicle(primary_air_spring=AirSpring(1e4, 7.1877867856507994e-264))
    zero = Vehicle(primary_air_spring=AirSpring(1e4, 0.0))
    assert 1e4 / 7.1877867856507994e-264 > MAX_RELAXATION_RATE
    a, b = assemble(tiny), assemble(zero)
    assert a.series is None and b.series is None
    np.testing.assert_array_equal(a.C, b.C)
    path = tmp_path / "v.toml"
    path.write_text("[vehicle.primary_air_spring]\nreservoir_stiffness = 1e4\norifice_damping = 7.1877867856507994e-264\n")
    assert run_main(cli, ["modes", "--config", str(path)]) == 0
    capsys.readouterr()


@pytest.mark.parametrize("vehicle, key", [
    (Vehicle(equipment=(Equipment("tiny", 5.0, 1e-3, stiffness=1.0, damping=0.0),)), ("equipment.tiny.mass", 1e-3, "kg")),
    (Vehicle(passengers=(Passenger(5.0, "custom", masses=(50.0, 1e-3), stiffnesses=(4e4, 1.0), dampings=(0.0, 0.0)),)),
     ("passenger.1.masses[2]", 1e-3, "kg")),
    (Vehicle(parameters=Vehicle().parameters.replace(track_mass=1e-3)), ("track_mass", 1e-3, "kg")),
], ids=["equipment", "passenger-chain", "parameter"])
def test_the_extreme_inertia_is_named_by_its_key(vehicle, key):
    from railride.model.vehicle import build_model, extreme_key

    assert extreme_key(vehicle, "mass", build_model(vehicle).matrices().M) == key
