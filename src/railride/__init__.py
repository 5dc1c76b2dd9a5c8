"""railride: ride and stability of railway vehicles.

The vertical plane: a 15-DOF vehicle–track model (flexible carbody, two bogies,
four wheelsets and an equivalent track). The lateral plane: lateral, roll and yaw
of the same vehicle with Kalker's linear wheel–rail contact, for hunting stability
and lateral ride. Both in the frequency and the time domain, rated by Sperling Wz,
EN 12299 and ISO 2631-1, with the tools around them.

Every name below is loaded on first use (PEP 562), so that ``import railride``
and ``railride --help`` do not pay for scipy, pandas or matplotlib.
"""

import importlib

__version__ = "0.1.0"

_NAMES = {
    "PAPER_VEHICLE": "model.parameters",
    "VehicleParameters": "model.parameters",
    "Vehicle": "model.vehicle",
    "TrackSpectrum": "track.spectra",
    "ORE_LOW": "track.spectra",
    "ORE_GOOD": "track.spectra",
    "RailrideError": "errors",
    "modal_analysis": "model.modes",
    "wheelset_response": "frequency.response",
    "acceleration_frf": "frequency.response",
    "acceleration_psd": "frequency.response",
    "frequency_grid": "frequency.grid",
    "speed_sweep": "frequency.sweep",
    "wz_from_psd": "comfort.sperling",
    "ride_quality_rating": "comfort.sperling",
    "ride_comfort_rating": "comfort.sperling",
    "synthesize_profile": "timedomain.profile",
    "setup_simulation": "timedomain.simulation",
    "read_record": "records",
    "analyze_record": "records",
    "sperling_wz": "comfort.sperling_records",
}
"""Public name → the module of railride that defines it."""

__all__ = list(_NAMES)


def __getattr__(name):
    if name in _NAMES:
        value = getattr(importlib.import_module(f".{_NAMES[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'railride' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_NAMES))
