"""Floor points with a lateral offset (railride.model.points.resolve_floor_point, point_labels): the refusals
name the whole point the user wrote and say that a carbody point may carry one ``,y=METRES``."""

import pytest

from railride.errors import RailrideError
from railride.model.lateral_vehicle import PAPER_COACH
from railride.model.points import point_labels, resolve_floor_point
from railride.model.vehicle import Vehicle

COACH = Vehicle(lateral=PAPER_COACH)


def test_a_floor_point_is_its_carbody_point_and_its_offset():
    assert resolve_floor_point(COACH, "x=5, y=-0.75") == ("x=5,y=-0.75", 5.0, -0.75)
    assert point_labels(COACH, "M, B1,y=1.2, x=3") == ["M", "B1,y=1.2", "x=3"]


@pytest.mark.parametrize("call, message", [
    (lambda: resolve_floor_point(COACH, "B1,y=1.2,y=0.5"),
     r"^point = 'B1,y=1\.2,y=0\.5' is invalid: allowed is a carbody point M, B1, B2 or x=METRES, followed by at most "
     r"one ,y=METRES"),
    (lambda: resolve_floor_point(COACH, "Q,y=1"), r"^point = 'Q,y=1' is invalid"),
    (lambda: point_labels(COACH, "B1,z=1"), r"^point = 'z=1' is invalid: allowed is M, B1, B2 or x=METRES \(a carbody "
                                            r"point may be followed by ,y=METRES, its lateral offset\)$"),
    (lambda: resolve_floor_point(COACH, "M,y=2"), r"^point y = 2\.0? m is invalid: allowed is -1\.5525 <= y"),
], ids=["two-offsets", "unknown-base", "unknown-in-list", "beyond-half-width"])
def test_bad_floor_points_are_one_line(call, message):
    with pytest.raises(RailrideError, match=message) as e:
        call()
    assert "\n" not in str(e.value)


def test_a_lone_offset_where_a_centre_line_point_is_asked_says_so():
    """``railride map --points M,y=1.2`` splits into M and y=1.2: the refusal says the map's points are on the
    centre line and how an offset is written where one is taken."""
    from railride.model.points import resolve_point

    with pytest.raises(RailrideError, match=r"^point = 'y=1\.2' is invalid: allowed is M, B1, B2 or x=METRES, a point "
                                            r"on the centre line \(.*an offset follows its point: M,y=1\.2\)$"):
        resolve_point(Vehicle(lateral=PAPER_COACH), "y=1.2")
