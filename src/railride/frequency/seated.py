"""N_VA over speed: EN 12299's seated mean comfort at floor points, through a seat's transmissibility.

N_VA is one of the lateral plane's indices given a seat: :func:`seated_indices` is
:func:`railride.frequency.lateral_sweep.lateral_indices` with ``seat=``, which takes the floor PSDs of the
floor's indices, on the same frequency plans (:func:`~railride.frequency.lateral_sweep.lateral_plans`) and the
same interval kernels, in the same block loop:
the lateral ``a_y`` with the gravity term ``g φ`` and the vertical ``a_z`` of
:func:`railride.frequency.lateral.floor_psd_sweep`, and the longitudinal ``a_x`` of
:func:`~railride.frequency.lateral_sweep.longitudinal_psd`. A seat
(:class:`railride.comfort.seat.SeatTransmissibility`) filters them, ``|T|²`` times the floor's PSD, and
:func:`railride.comfort.three_axis.seated_comfort` forms N_VA and its terms (docs/theory/lateral-comfort.md
§5). The seat is taken at the floor point (its position) and does not load the floor.

Without a seat there is no N_VA: the sweep engine evaluates it only when given one
(``SweepEngine(..., seat=)``, ``speed_sweep``, ``comfort_map``; ``railride wz``, ``map``, ``study`` and
``optimize`` with ``--seat FILE``), and otherwise says why (:data:`railride.comfort.three_axis.NVA_ABSENT`).
"""

from __future__ import annotations

from ..comfort.three_axis import SEATED_TERMS
from ..errors import invalid
from .lateral_sweep import lateral_indices

__all__ = ["seated_indices"]

def seated_indices(vehicle, speeds_kmh, points, seat, track="low", terms=SEATED_TERMS, gravity=True, plan=None):
    """N_VA and its terms at floor points over speed, through a seat (module notes).

    Parameters
    ----------
    vehicle : Vehicle
        With a lateral set (the seat pan's y and the backrest's x come from the lateral plane and the
        sections' rotations).
    speeds_kmh : array_like
        Speeds [km/h], below the linear critical speed.
    points : sequence of str
        Floor points under the seat (``"M"``, ``"B1"``, ``"x=METRES"``, ``"B1,y=1.2"``;
        :func:`railride.model.points.resolve_floor_point`).
    seat : SeatTransmissibility
        The seat (:func:`railride.comfort.seat.read_seat` reads one from a file).
    track : str, spectrum or mapping
        The track per channel (:func:`railride.frequency.lateral.channel_spectra`): level, alignment and
        cross-level.
    terms : sequence of str
        Any of :data:`railride.comfort.three_axis.SEATED_TERMS` (``nva`` and its four percentiles).
    gravity : bool
        Whether the lateral acceleration includes ``g φ`` (a floor-fixed accelerometer's reading).
    plan : SegmentedPlan, optional
        One plan for all the speeds (:func:`~railride.frequency.lateral_sweep.lateral_plan`); default the lateral
        indices' plans per group of speeds.

    Returns
    -------
    values : dict of str to ndarray
        Each of shape ``(nv, npts)``: ``nva`` [-] and the percentiles [m/s²].
    n_frequencies : int
        The finest plan's number of frequencies.

    Examples
    --------
    >>> from railride.comfort.seat import SeatTransmissibility
    >>> from railride.vehicle_file import preset
    >>> values, nf = seated_indices(preset("paper-lateral"), [160.0], ["M"], SeatTransmissibility.rigid())
    >>> values["nva"].shape, bool(values["nva"][0, 0] > 0)
    ((1, 1), True)
    """
    names = tuple(str(q).lower() for q in terms)
    for q in names:
        if q not in SEATED_TERMS:
            raise invalid("term", repr(q), "", ", ".join(SEATED_TERMS))
    if not names:
        raise invalid("terms", "[]", "", ", ".join(SEATED_TERMS))
    return lateral_indices(vehicle, speeds_kmh, points, track, quantities=names, gravity=gravity, plan=plan, seat=seat)
