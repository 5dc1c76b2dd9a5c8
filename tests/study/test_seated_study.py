"""EN 12299's seated N_VA in studies and the ride optimiser, given a seat (study.seat, optimize's seat=).

Facts: a study's N_VA of a set is speed_sweep's for that vehicle and seat (the same engine, to round-off),
serially and in processes; the study's hash holds the seat's full content (a changed table is another study,
a study without a seat hashes as before); the optimiser's base value is speed_sweep's maximum over speed.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from railride.comfort.seat import AxisTransmissibility, SeatTransmissibility, read_seat
from railride.config import default_config
from railride.errors import ConfigError, InputError
from railride.frequency.sweep import speed_sweep
from railride.study.optimize import minimize_max_index
from railride.study.runner import open_results, run_study
from railride.study.spec import load_study, parse_study, study_from_canonical

SEAT_FILE = Path(__file__).resolve().parents[2] / "examples" / "seat.toml"
SEAT = read_seat(SEAT_FILE)
CFG = default_config()                                    # the paper's coach with its lateral set
SPEEDS = [80.0, 160.0, 220.0]
POINTS = ["M", "B1"]
LEVELS = [CFG.vehicle.secondary_vertical_damping, 45e3]   # the base set first


def seated_study(seat=str(SEAT_FILE), outputs=("nva", "wz_rq"), **study_keys):
    data = {"study": {"speeds": SPEEDS, "points": POINTS, "outputs": list(outputs), "chunk_size": 1,
                      **({} if seat is None else {"seat": seat}), **study_keys},
            "parameters": {"secondary_vertical_damping": LEVELS}}
    return parse_study(data, CFG, source="seated.toml")


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("seated")
    run_study(seated_study(), out, workers=1)
    return open_results(out)


def test_the_studys_n_va_is_speed_sweeps_for_each_set(serial):
    for k, c in enumerate(LEVELS):
        ref = speed_sweep(CFG.vehicle.replace(secondary_vertical_damping=c), SPEEDS, POINTS, track=CFG.track,
                          indices=["nva"], seat=SEAT).indices["nva"]
        np.testing.assert_allclose(serial["value"].sel(set=k, quantity="nva").values, ref, rtol=1e-12)
    assert serial["unit"].sel(quantity="nva").item() == "1"
    nva = serial["value"].sel(quantity="nva").values
    assert np.all(np.isfinite(nva)) and not np.allclose(nva[0], nva[1])   # the damper moves it


@pytest.mark.slow
def test_two_local_processes_give_the_serial_numbers(serial, tmp_path):
    """The seat reaches spawned workers (as the engine configuration's JSON) and gives the same numbers."""
    summary = run_study(seated_study(), tmp_path, workers=2)
    assert summary.mode == "processes(2)"
    np.testing.assert_array_equal(open_results(tmp_path)["value"].values, serial["value"].values)


@pytest.mark.dask
@pytest.mark.slow
def test_a_dask_cluster_gives_the_serial_numbers(serial, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as c:
        summary = run_study(seated_study(), tmp_path, scheduler=c.scheduler_address)
    assert summary.mode.startswith("dask(")
    np.testing.assert_array_equal(open_results(tmp_path)["value"].values, serial["value"].values)


def test_the_stored_study_holds_the_seat_and_reads_back(serial):
    stored = json.loads(serial.attrs["study_json"])
    assert stored["seat"] == SEAT.to_dict()
    again = study_from_canonical(stored)
    assert again.hash == serial.attrs["study_hash"] == seated_study().hash
    assert again.seat.to_dict() == SEAT.to_dict()


def _changed_table():
    t = SEAT.pan_y
    return SeatTransmissibility(SEAT.pan_z, AxisTransmissibility.table(t.frequency_hz, (1.0,) + t.magnitude[1:-1]
                                                                          + (0.3,)), SEAT.back_x, SEAT.name)


@pytest.mark.parametrize("change", [
    lambda seat: _changed_table(),
    lambda seat: SeatTransmissibility(AxisTransmissibility.one_dof(5.5, 0.3), seat.pan_y, seat.back_x, seat.name),
    lambda seat: SeatTransmissibility(seat.pan_z, seat.pan_y, seat.back_x, "another name"),
], ids=["table-value", "one-dof-frequency", "name"])
def test_the_hash_changes_with_the_seat(tmp_path, change):
    other = change(SEAT)
    (tmp_path / "seat.toml").write_text(_seat_toml(other))
    assert read_seat(tmp_path / "seat.toml") == other                    # the file states that seat
    a, b = seated_study(), seated_study(seat=str(tmp_path / "seat.toml"))
    assert a.hash != b.hash and a.canonical().keys() == b.canonical().keys()
    assert seated_study(seat=str(SEAT_FILE)).hash == a.hash              # the same seat: the same study


def _seat_toml(seat):
    lines = ["[seat]", f"name = {json.dumps(seat.name)}"]
    for axis, d in seat.to_dict().items():
        if axis == "name":
            continue
        lines.append(f"[seat.{axis}]")
        if d["kind"] == "rigid":
            lines.append("rigid = true")
        lines += [f"{k} = {json.dumps(v)}" for k, v in d.items() if k != "kind"]
    return "\n".join(lines) + "\n"


def test_a_study_without_a_seat_hashes_as_before():
    """No "seat" key in the canonical study: the results of every earlier study stay valid."""
    s = seated_study(seat=None, outputs=("wz_rq",))
    assert "seat" not in s.canonical() and s.seat is None
    assert s.make_engine().seat is None and seated_study().make_engine().seat == SEAT


def test_the_seat_is_relative_to_the_study_file(tmp_path):
    (tmp_path / "seats").mkdir()
    (tmp_path / "seats" / "s.toml").write_text(SEAT_FILE.read_text())
    (tmp_path / "study.toml").write_text('[study]\nspeeds = [120]\noutputs = ["nva"]\nseat = "seats/s.toml"\n'
                                         '[parameters]\nprimary_damping = [2e4, 3e4]\n')
    assert load_study(tmp_path / "study.toml", CFG).seat == SEAT


@pytest.mark.parametrize("keys, match", [
    ({"seat": None}, "study.outputs has 'nva', which needs a seat transmissibility: give study.seat = \"FILE\" "
                     r"\(a seat file, as for railride wz --seat\)"),
    ({"outputs": ["wz_rq"]}, "study.seat is given but study.outputs has no seated index: add nva to outputs"),
    ({"seat": "no-such-seat.toml"}, "seated.toml: study.seat = 'no-such-seat.toml': seat file 'no-such-seat.toml' "
                                    "does not exist"),
    ({"seat": 3}, "study.seat = 3 is invalid: allowed is a seat file's path"),
    ({"seat": "BAD"}, "study.seat = .*seat.pan_z.damping_ratio = 0 is invalid: allowed is > 0"),
    ({"outputs": ["nvb"], "seat": None}, r"study.outputs = \['nvb'\] is invalid: .*a_v_health \(nva with study.seat\)"),
], ids=["nva-without-seat", "seat-without-nva", "missing-file", "not-a-path", "bad-value", "unknown-output"])
def test_seat_refusals_are_one_line(tmp_path, keys, match):
    bad = tmp_path / "bad.toml"
    bad.write_text("[seat]\n[seat.pan_z]\nnatural_frequency_hz = 4.0\ndamping_ratio = 0\n"
                   "[seat.pan_y]\nrigid = true\n[seat.back_x]\nrigid = true\n")
    keys = {k: str(bad) if v == "BAD" else v for k, v in keys.items()}
    args = {"seat": keys.pop("seat", str(SEAT_FILE)), "outputs": keys.pop("outputs", ["nva"])}
    with pytest.raises(ConfigError, match=match) as exc:
        seated_study(**args)
    assert "\n" not in str(exc.value)


def test_the_optimisers_base_value_is_speed_sweeps_maximum():
    r = minimize_max_index(CFG.vehicle, {"secondary_vertical_damping": (20e3, 60e3)}, SPEEDS, "M", "nva",
                           CFG.track, n_start=2, maxiter=15, seat=SEAT)
    ref = speed_sweep(CFG.vehicle, SPEEDS, ["M"], track=CFG.track, indices=["nva"], seat=SEAT).indices["nva"]
    assert r.index == "nva" and r.objective_base == pytest.approx(ref.max(), rel=1e-12)
    assert r.objective_optimum <= r.objective_base and r.to_dict()["seat"] == SEAT.describe()
    direct = speed_sweep(CFG.vehicle.replace(secondary_vertical_damping=r.optimum_values[0]), SPEEDS, ["M"],
                         track=CFG.track, indices=["nva"], seat=SEAT).indices["nva"]
    assert r.objective_optimum == pytest.approx(direct.max(), rel=1e-12)
    assert r.objective_reference == pytest.approx(direct.max(), rel=1e-9)     # the batched solver


@pytest.mark.parametrize("index, seat, match", [
    ("nva", None, "index = nva is invalid: allowed is nva with a seat transmissibility only"),
    ("wz_rq", SEAT, "seat = 'illustrative cushioned seat' is invalid: allowed is only with a seated index"),
], ids=["nva-without-seat", "seat-without-nva"])
def test_optimiser_seat_refusals_are_one_line(index, seat, match):
    with pytest.raises(InputError, match=match) as exc:
        minimize_max_index(CFG.vehicle, {"secondary_vertical_damping": (20e3, 60e3)}, [120.0], "M", index,
                           seat=seat)
    assert "\n" not in str(exc.value)
