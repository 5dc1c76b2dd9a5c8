"""N_VA over speed at floor points (railride.frequency.seated): the same floor PSDs, plan and kernel as the
lateral plane's indices, so a rigid seat's pan percentile is the sweep's floor a_YP95 to round-off."""

import numpy as np
import pytest

from railride.comfort.seat import AxisTransmissibility, SeatTransmissibility
from railride.errors import RailrideError
from railride.frequency.comfort_map import comfort_map
from railride.frequency.lateral_sweep import lateral_indices
from railride.frequency.seated import seated_indices
from railride.frequency.sweep import speed_sweep
from railride.model.parameters import PAPER_VEHICLE
from railride.vehicle_file import preset

SPEEDS, POINTS = [120.0, 160.0], ["M", "B1"]


@pytest.fixture(scope="module")
def coach():
    return preset("paper-lateral")


def test_a_rigid_seat_is_the_floor_of_the_lateral_sweep(coach):
    values, nf = seated_indices(coach, SPEEDS, POINTS, SeatTransmissibility.rigid())
    floor, nf_floor = lateral_indices(coach, SPEEDS, POINTS, quantities=("a_yp95",))
    assert nf == nf_floor and values["nva"].shape == (2, 2)
    np.testing.assert_allclose(values["a_ya95"], floor["a_yp95"], rtol=1e-12)
    np.testing.assert_array_equal(values["a_za95"], values["a_zp95"])
    nva = 4 * values["a_zp95"] + 2 * np.hypot(values["a_ya95"], values["a_za95"]) + 4 * values["a_xd95"]
    np.testing.assert_allclose(values["nva"], nva, rtol=1e-12)
    assert np.all(values["a_xd95"] > 0)                       # the sections' pitch and bending slope


def test_a_soft_seat_changes_only_its_own_terms(coach):
    soft = SeatTransmissibility(pan_y=AxisTransmissibility.one_dof(1.5, 0.2))
    a, _ = seated_indices(coach, [160.0], ["M"], SeatTransmissibility.rigid())
    b, _ = seated_indices(coach, [160.0], ["M"], soft)
    for q in ("a_zp95", "a_za95", "a_xd95"):
        assert float(b[q][0, 0]) == pytest.approx(float(a[q][0, 0]), rel=1e-12), q
    assert float(b["a_ya95"][0, 0]) != pytest.approx(float(a["a_ya95"][0, 0]), rel=0.02)


def test_a_vehicle_without_a_lateral_set_is_refused_in_one_line():
    with pytest.raises(RailrideError, match=r"^index = 'nva' is invalid: allowed is a vertical index for this "
                                            r"vehicle: it has no lateral set .*N_VA needs the lateral plane"):
        seated_indices(PAPER_VEHICLE, [160.0], ["M"], SeatTransmissibility.rigid())
    with pytest.raises(RailrideError, match=r"^term = 'nmv' is invalid"):
        seated_indices(preset("paper-lateral"), [160.0], ["M"], SeatTransmissibility.rigid(), terms=("nmv",))


def test_the_sweep_engine_gives_n_va_with_a_seat_and_says_why_not_without(coach):
    """``speed_sweep(..., seat=)`` gives N_VA beside the floor's indices from one pass over the floor PSDs: the
    same values as ``seated_indices``, and a rigid seat's N_VA is built from the engine's own floor a_YP95."""
    seat = SeatTransmissibility.rigid()
    s = speed_sweep(coach, SPEEDS, POINTS, indices=["nva", "a_yp95"], seat=seat)
    ref, _ = seated_indices(coach, SPEEDS, POINTS, seat)
    np.testing.assert_allclose(s.indices["nva"], ref["nva"], rtol=1e-12)
    np.testing.assert_allclose(s.indices["a_yp95"], ref["a_ya95"], rtol=1e-12)
    assert s.extra["seat"] == seat.describe()
    with pytest.raises(RailrideError, match=r"^index = 'nva' is invalid: allowed is .*a_v_health \(nva: it needs a "
                                            r"seat transmissibility, seat=\)$"):
        speed_sweep(coach, SPEEDS, POINTS, indices=["nva"])


def test_the_comfort_map_of_n_va_equals_the_sweep_at_its_named_points(coach):
    seat = SeatTransmissibility(pan_y=AxisTransmissibility.one_dof(1.5, 0.2))
    m = comfort_map(coach, SPEEDS, "nva", step_m=3.0, points=("M", "B1"), seat=seat)
    s = speed_sweep(coach, SPEEDS, POINTS, indices=["nva"], seat=seat)
    for k, p in enumerate(POINTS):
        np.testing.assert_allclose(m.point_values[p], s.indices["nva"][:, k], rtol=1e-9)
    assert m.extra["seat"] == seat.describe() and m.to_dict()["seat"] == seat.describe()
    with pytest.raises(RailrideError, match=r"\(nva: it needs a seat transmissibility, seat=\)$"):
        comfort_map(coach, SPEEDS, "nva", step_m=3.0)
