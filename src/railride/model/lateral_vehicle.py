"""The whole vehicle in the lateral plane: a carbody on two bogies on four wheelsets, 17 coordinates.

The carbody and each bogie frame have lateral displacement, roll and yaw; each wheelset lateral
displacement and yaw (its roll follows from the contact geometry, :mod:`railride.model.lateral`).
:class:`LateralVehicle` holds the parameters, each with its unit, meaning and source in its
field's metadata; :func:`vehicle_system` places the bodies and builds the element list
(docs/theory/stability.md §6):

- the primary suspension of each axle box: longitudinal and lateral stiffness at ``height``,
  vertical stiffness and damping at the lateral offset ``semi_span`` (its preload, the weight of
  frame and carbody, at the frame's spring seat);
- the secondary suspension of each air spring (or flexicoil): longitudinal, lateral and vertical
  stiffness at ``±semi_span`` (the shear at the spring's mid-height, the preload at its top and
  bottom); an anti-roll bar between carbody and frame; secondary vertical dampers;
- one secondary lateral damper per bogie and a yaw damper each side, each with a series
  stiffness (Maxwell);
- the traction rods: longitudinal and lateral stiffness at a lateral offset;
- the wheel–rail contact of each wheelset (:class:`railride.model.lateral.WheelRailContact`).

Stiffnesses and dampings are those of one element (one axle box, one air spring, one damper,
one rod) unless the field says "per bogie". Bodies are numbered from the front: ``bogie 1`` at
``x = +semi_spacing`` carries ``wheelset 1`` (leading, ``x = +semi_spacing + semi_wheelbase``)
and ``wheelset 2``.

:data:`PAPER_COACH` is the built-in set for the paper's coach (the vertical set
:data:`railride.model.parameters.PAPER_VEHICLE` gives no lateral data): masses, pitch inertias,
lengths and vertical suspension from the paper, everything lateral from the 25T passenger coach on
the CW-200K bogie (module notes of :data:`PAPER_COACH`; docs/guide/stability.md says why).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from .._validate import LIMITS, Limits, number
from ..errors import ParameterError
from .contact import (
    STEEL_POISSON_RATIO,
    STEEL_YOUNG_MODULUS,
    combined_curvatures,
    creep_coefficients,
    gravitational_stiffness,
    hertz_contact,
    klingel_wavelength,
)
from .lateral import LateralBody, RollLink, SpringDamper, WheelRailContact, assemble_lateral

__all__ = ["LateralVehicle", "PAPER_COACH", "vehicle_system", "GRAVITY", "AXLE_LOAD_TOLERANCE",
           "vehicle_fields", "field_limits", "SHARED_WITH_VERTICAL", "HERTZ_KEYS", "unused_fields",
           "to_sections", "from_sections"]

GRAVITY = 9.81
"""Acceleration of gravity [m/s²]: the preloads and the axle load the masses imply."""

AXLE_LOAD_TOLERANCE = 0.02
"""Largest relative difference between a given axle load and the one the masses imply [-]."""

_SRC_PAPER = "paper Table 1 with the errata (PAPER_VEHICLE)"
_SRC_25T = "25T coach, CW-200K bogie (Supersource6666/simulation_platform, 25t_document_text.txt)"

_CHECKS = {
    "mass": dict(kind="mass"), "length": dict(kind="length"), "height": dict(low=0.0, high=10.0),
    "stiffness": dict(low=0.0, high=1e15), "damping": dict(kind="damping"),
    "series": dict(low=1e3, high=1e15), "conicity": dict(low=0.0, high=1.0, low_inclusive=False),
    "angle": dict(low=0.0, high=1.0), "parameter": dict(low=0.0, high=1e3), "roll": dict(low=-10.0, high=10.0),
    "load": dict(low=1.0, high=1e7), "creep": dict(low=0.0, high=1e12), "radius": dict(low=-1e3, high=1e3),
    "modulus": dict(low=1e6, high=1e13), "poisson": dict(low=0.0, high=0.5),
    "reduction": dict(low=0.0, high=1.0, low_inclusive=False), "c33": dict(low=0.0, high=1e3),
    "gravitational": dict(low=-1e12, high=1e12), "offset": dict(low=0.0, high=10.0),
    "width": dict(low=0.0, high=2.5, low_inclusive=False),
}
"""The range of each kind of lateral parameter; ``width``: a carbody half-width of at most 2.5 m, above the
widest loading gauges' half-widths (the broad-gauge T gauge is some 3.75 m wide, UIC GC 3.15 m)."""


def _p(section, key, default, unit, check, doc, source, required=True):
    return field(default=default, metadata={"section": section, "key": key, "unit": unit, "check": check,
                                            "doc": doc, "source": source, "required": required})


@dataclass(frozen=True)
class LateralVehicle:
    """The lateral parameters of a whole vehicle: carbody, two bogies, four wheelsets (module notes).

    Each field ``SECTION_KEY`` is the key ``KEY`` of the section ``[SECTION]`` of a vehicle
    stability case (docs/guide/stability.md); its metadata hold the unit, the meaning and the
    source of the built-in value. Optional fields are None when not given: the contact angle
    δ0 and the roll coefficient Γ then take their coned-wheel values δ0 = Γ = λ (with the
    contact-angle parameter Δ = 0 by default), the creep coefficients come from the Hertz
    contact of the axle load the masses imply, and the gravitational stiffnesses from
    :func:`railride.model.contact.gravitational_stiffness`.

    Examples
    --------
    >>> PAPER_COACH.carbody_mass, PAPER_COACH.wheelset_conicity
    (34000.0, 0.15)
    >>> round(PAPER_COACH.axle_load)                 # g (mw + mb/2 + mc/4) [N]
    115268
    >>> PAPER_COACH.system().n_dof
    17
    """

    carbody_mass: float = _p("carbody", "mass", 34_000.0, "kg", "mass", "carbody mass", _SRC_PAPER)
    carbody_roll_inertia: float = _p("carbody", "roll_inertia", 229_016.0, "kg m^2", "mass",
                                     "carbody roll moment of inertia about its centre of mass",
                                     "34 000 kg x the 25T radius of gyration squared, 260 t m^2 / 38.6 t")
    carbody_yaw_inertia: float = _p("carbody", "yaw_inertia", 1_836_990.0, "kg m^2", "mass",
                                    "carbody yaw moment of inertia",
                                    "the paper's pitch inertia 1 963 840 kg m^2 x the 25T ratio Icz/Icy = 2795/2988")
    carbody_cg_height: float = _p("carbody", "cg_height", 2.081, "m", "height",
                                  "height of the carbody's centre of mass above the rail", "25T (empty): Hc = 2081 mm")
    carbody_semi_spacing: float = _p("carbody", "semi_spacing", 9.5, "m", "length",
                                     "half the distance between the bogie centres", _SRC_PAPER)
    carbody_floor_height: float = _p("carbody", "floor_height", 1.25, "m", "height",
                                     "height of the floor above the rail, where a floor point's acceleration is "
                                     "taken (railride.frequency.lateral)",
                                     "stated nominal value, a coach floor 1.2-1.3 m above the rail; not from a "
                                     "source", required=False)
    carbody_half_width: float = _p("carbody", "half_width", 1.5525, "m", "width",
                                   "half the carbody's width: the largest lateral offset y of a floor point",
                                   "25T: carbody width 3105 mm (zh.wikipedia, China Railway 25T coach)",
                                   required=False)
    bogie_mass: float = _p("bogie", "mass", 3_200.0, "kg", "mass", "bogie frame mass", _SRC_PAPER)
    bogie_roll_inertia: float = _p("bogie", "roll_inertia", 2_062.0, "kg m^2", "mass", "frame roll inertia",
                                   "3200 kg x the 25T frame's Ifx/mf = 1392 kg m^2 / 2160 kg")
    bogie_yaw_inertia: float = _p("bogie", "yaw_inertia", 2_830.0, "kg m^2", "mass", "frame yaw inertia",
                                  "the paper's frame pitch inertia 2048 kg m^2 x the 25T ratio Ifz/Ify = 3680/2663")
    bogie_cg_height: float = _p("bogie", "cg_height", 0.5365, "m", "height",
                                "height of the frame's centre of mass above the rail", "25T: Hf = 536.5 mm")
    bogie_semi_wheelbase: float = _p("bogie", "semi_wheelbase", 1.28, "m", "length", "half the bogie wheelbase",
                                     _SRC_PAPER)
    wheelset_mass: float = _p("wheelset", "mass", 1_650.0, "kg", "mass", "wheelset mass", _SRC_PAPER)
    wheelset_yaw_inertia: float = _p("wheelset", "yaw_inertia", 781.6, "kg m^2", "mass", "wheelset yaw inertia",
                                     "1650 kg x the 25T wheelset's Iwz/mw = 655.6 kg m^2 / 1384 kg")
    wheelset_rolling_radius: float = _p("wheelset", "rolling_radius", 0.4575, "m", "length",
                                        "centred rolling radius r0", "25T: wheel diameter 915 mm")
    wheelset_contact_half_distance: float = _p("wheelset", "contact_half_distance", 0.7465, "m", "length",
                                               "half the distance between the contact points e0 (standard gauge)",
                                               "25T: 2a = 1493 mm")
    wheelset_conicity: float = _p("wheelset", "conicity", 0.15, "-", "conicity",
                                  "equivalent conicity lambda (e.g. an EN 15302 value)",
                                  "stated nominal value for a new tread on 1:40 rails; not from a source")
    wheelset_contact_angle: float | None = _p("wheelset", "contact_angle", None, "rad", "angle",
                                              "contact angle delta0 of the centred wheelset (default: lambda, "
                                              "coned wheels)", "coned-wheel limit", required=False)
    wheelset_contact_angle_parameter: float = _p("wheelset", "contact_angle_parameter", 0.0, "-", "parameter",
                                                 "Wickens's Delta: delta_L - delta_R = 2 Delta y / e0 (0: cones)",
                                                 "coned-wheel limit", required=False)
    wheelset_roll_coefficient: float | None = _p("wheelset", "roll_coefficient", None, "-", "roll",
                                                 "Wickens's Gamma: wheelset roll = Gamma y / e0 (default: lambda)",
                                                 "coned-wheel limit", required=False)
    wheelset_axle_load: float | None = _p("wheelset", "axle_load", None, "N", "load",
                                          "axle load W; checked against g (mw + mb/2 + mc/4), within 2 %",
                                          "implied by the masses", required=False)
    contact_f11: float | None = _p("contact", "f11", None, "N", "creep", "longitudinal creep coefficient of one "
                                   "contact (default: Kalker from the Hertz contact)", "Kalker", required=False)
    contact_f22: float | None = _p("contact", "f22", None, "N", "creep", "lateral creep coefficient", "Kalker",
                                   required=False)
    contact_f23: float | None = _p("contact", "f23", None, "N m", "creep", "lateral/spin creep coefficient", "Kalker",
                                   required=False)
    contact_f33: float | None = _p("contact", "f33", None, "N m^2", "creep", "spin creep coefficient", "Kalker",
                                   required=False)
    contact_wheel_profile_radius: float | None = _p("contact", "wheel_profile_radius", None, "m", "radius",
                                                    "transverse radius of the wheel tread (default: conical, "
                                                    "infinite)", "coned-wheel limit", required=False)
    contact_rail_profile_radius: float = _p("contact", "rail_profile_radius", 0.3, "m", "radius",
                                            "transverse radius of the rail head", "CHINA60 (25T) crown R300",
                                            required=False)
    contact_young_modulus: float = _p("contact", "young_modulus", STEEL_YOUNG_MODULUS, "Pa", "modulus",
                                      "Young's modulus of wheel and rail", "steel", required=False)
    contact_poisson_ratio: float = _p("contact", "poisson_ratio", STEEL_POISSON_RATIO, "-", "poisson",
                                      "Poisson's ratio", "steel", required=False)
    contact_reduction: float = _p("contact", "reduction", 1.0, "-", "reduction",
                                  "reduction factor on Kalker's coefficients", "none (Kalker's values)",
                                  required=False)
    contact_c33: float | None = _p("contact", "c33", None, "-", "c33", "Kalker's spin coefficient C33", "user",
                                   required=False)
    contact_spin: bool = _p("contact", "spin", False, "true/false", "bool",
                            "spin creep from the yaw rate (f23, f33)", "left out for the built-in coach",
                            required=False)
    contact_lateral_gravitational_stiffness: float | None = _p(
        "contact", "lateral_gravitational_stiffness", None, "N/m", "gravitational",
        "of the whole wheelset (default W Delta / e0)", "Wickens 2003 section 2.3", required=False)
    contact_yaw_gravitational_stiffness: float | None = _p(
        "contact", "yaw_gravitational_stiffness", None, "N m/rad", "gravitational",
        "of the whole wheelset (default -W e0 delta0)", "Wickens 2003 section 2.3", required=False)
    primary_longitudinal_stiffness: float = _p("primary", "longitudinal_stiffness", 14.8e6, "N/m", "stiffness",
                                               "each axle box", "25T: rotary arm 14 MN/m + coil spring 0.8 MN/m")
    primary_lateral_stiffness: float = _p("primary", "lateral_stiffness", 7.8e6, "N/m", "stiffness",
                                          "each axle box", "25T: rotary arm 7 MN/m + coil spring shear 0.8 MN/m "
                                          "(a coil's shear is the same in every horizontal direction)")
    primary_vertical_stiffness: float = _p("primary", "vertical_stiffness", 1.1e6, "N/m", "stiffness",
                                           "each axle box", "paper: 2kzb = 2.2 MN/m per wheelset")
    primary_vertical_damping: float = _p("primary", "vertical_damping", 13_052.5, "N s/m", "damping",
                                         "each axle box", "paper: 2czb = 26.105 kN s/m per wheelset")
    primary_longitudinal_damping: float = _p("primary", "longitudinal_damping", 0.0, "N s/m", "damping",
                                             "each axle box", "none", required=False)
    primary_lateral_damping: float = _p("primary", "lateral_damping", 0.0, "N s/m", "damping", "each axle box",
                                        "none", required=False)
    primary_semi_span: float = _p("primary", "semi_span", 1.0, "m", "length",
                                  "lateral distance of the axle boxes' springs from the centre line",
                                  "25T: 2d1 = 2000 mm")
    primary_height: float = _p("primary", "height", 0.47, "m", "height",
                               "height of the longitudinal and lateral stiffness (the rotary arm's joint)",
                               "25T: arm height 470 mm")
    primary_seat_height: float = _p("primary", "seat_height", 0.926, "m", "height",
                                    "height of the springs' upper seat on the frame, where their load enters it",
                                    "25T: h1 = 926 mm")
    secondary_longitudinal_stiffness: float = _p("secondary", "longitudinal_stiffness", 0.1e6, "N/m", "stiffness",
                                                 "each air spring (two per bogie)", "25T: Ksx = 0.1 MN/m")
    secondary_lateral_stiffness: float = _p("secondary", "lateral_stiffness", 0.1e6, "N/m", "stiffness",
                                            "each air spring", "25T: Ksy = 0.1 MN/m")
    secondary_vertical_stiffness: float = _p("secondary", "vertical_stiffness", 0.6e6, "N/m", "stiffness",
                                             "each air spring", "paper: 2kzc = 1.2 MN/m per bogie")
    secondary_semi_span: float = _p("secondary", "semi_span", 1.0, "m", "length",
                                    "lateral distance of the air springs from the centre line", "25T: 2d2 = 2000 mm")
    secondary_bottom_height: float = _p("secondary", "bottom_height", 0.600, "m", "height",
                                        "height of the air spring's lower face (on the frame)", "25T: 600 mm")
    secondary_top_height: float = _p("secondary", "top_height", 0.959, "m", "height",
                                     "height of its upper face (on the carbody); the shear acts at mid-height",
                                     "25T: 959 mm")
    secondary_vertical_damping: float = _p("secondary", "vertical_damping", 17_140.0, "N s/m", "damping",
                                           "each side", "paper: 2czc = 34.28 kN s/m per bogie")
    secondary_vertical_damper_semi_span: float = _p("secondary", "vertical_damper_semi_span", 1.25, "m", "length",
                                                    "lateral distance of the vertical dampers",
                                                    "25T: span 2500 mm")
    secondary_anti_roll_stiffness: float = _p("secondary", "anti_roll_stiffness", 1.5e6, "N m/rad", "stiffness",
                                              "anti-roll bar, per bogie", "25T: 1.5 MN m/rad")
    dampers_lateral_damping: float = _p("dampers", "lateral_damping", 30.0e3, "N s/m", "damping",
                                        "secondary lateral damper, one per bogie",
                                        "25T: 3000 N at 0.1 m/s (the table's first point)")
    dampers_lateral_series_stiffness: float | None = _p("dampers", "lateral_series_stiffness", 17.0e6, "N/m",
                                                        "series", "its joints, in series (Maxwell)",
                                                        "25T: 17 MN/m", required=False)
    dampers_lateral_carbody_height: float = _p("dampers", "lateral_carbody_height", 0.765, "m", "height",
                                               "height of its carbody end", "25T: 765 mm")
    dampers_lateral_bogie_height: float = _p("dampers", "lateral_bogie_height", 0.719, "m", "height",
                                             "height of its frame end", "25T: 719 mm")
    dampers_yaw_damping: float = _p("dampers", "yaw_damping", 205_714.0, "N s/m", "damping",
                                    "each yaw damper (one each side, per bogie)",
                                    "25T: 7200 N at the unloading velocity 0.035 m/s")
    dampers_yaw_series_stiffness: float | None = _p("dampers", "yaw_series_stiffness", 45.0e6, "N/m", "series",
                                                    "its joints, in series (Maxwell)", "25T: 45 MN/m",
                                                    required=False)
    dampers_yaw_carbody_semi_span: float = _p("dampers", "yaw_carbody_semi_span", 1.34, "m", "length",
                                              "lateral distance of its carbody end", "25T: 2680 mm")
    dampers_yaw_bogie_semi_span: float = _p("dampers", "yaw_bogie_semi_span", 1.32, "m", "length",
                                            "lateral distance of its frame end", "25T: 2640 mm")
    traction_longitudinal_stiffness: float = _p("traction", "longitudinal_stiffness", 2.0e6, "N/m", "stiffness",
                                                "each of the two rods", "paper: 2kxc = 4 MN/m per bogie")
    traction_longitudinal_damping: float = _p("traction", "longitudinal_damping", 25.0e3, "N s/m", "damping",
                                              "each rod", "paper: 2cxc = 50 kN s/m per bogie")
    traction_lateral_stiffness: float = _p("traction", "lateral_stiffness", 30.0e3, "N/m", "stiffness", "each rod",
                                           "25T: 30 kN/m")
    traction_semi_span: float = _p("traction", "semi_span", 0.215, "m", "offset",
                                   "lateral distance of each rod from the centre line", "25T: rods 430 mm apart")
    traction_height: float = _p("traction", "height", 0.4455, "m", "height", "height of the rods", "25T: 445.5 mm")

    def __post_init__(self):
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            label = f"[{f.metadata['section']}] {f.metadata['key']}"
            if value is None and not f.metadata["required"]:
                continue
            if f.metadata["check"] == "bool":
                if not isinstance(value, bool):
                    raise ParameterError(f"{label} = {value!r} is invalid: allowed is true or false")
                continue
            object.__setattr__(self, f.name, number(value, label, f.metadata["unit"], **_CHECKS[f.metadata["check"]],
                                                    cls=ParameterError))
        if (self.contact_f11 is None) != (self.contact_f22 is None):
            missing = "f11" if self.contact_f11 is None else "f22"
            raise ParameterError(f"[contact] {missing} [N] is missing: give f11 and f22 together, or neither (Kalker "
                                 "from the Hertz contact)")
        for key in ("f11", "f22"):
            if getattr(self, f"contact_{key}") == 0.0:
                raise ParameterError(f"[contact] {key} = 0 N is invalid: allowed is > 0 N (a wheel without creep "
                                     "forces has no lateral guidance)")
        if self.carbody_semi_spacing <= self.bogie_semi_wheelbase:
            raise ParameterError(f"[carbody] semi_spacing = {self.carbody_semi_spacing:g} m is invalid: allowed is "
                                 f"> [bogie] semi_wheelbase = {self.bogie_semi_wheelbase:g} m (the bogies must not "
                                 "overlap)")
        if self.secondary_top_height < self.secondary_bottom_height:
            raise ParameterError(f"[secondary] top_height = {self.secondary_top_height:g} m is invalid: allowed is "
                                 f">= bottom_height = {self.secondary_bottom_height:g} m")
        given = self.wheelset_axle_load
        implied = self.implied_axle_load
        if given is not None and abs(given - implied) > AXLE_LOAD_TOLERANCE * implied:
            raise ParameterError(f"[wheelset] axle_load = {given:g} N does not match the masses above it: "
                                 f"g (wheelset + frame/2 + carbody/4) = {implied:.6g} N; allowed is within "
                                 f"{AXLE_LOAD_TOLERANCE:.0%} of it")

    # ----- derived quantities ------------------------------------------------
    @property
    def implied_axle_load(self) -> float:
        """``g (mw + mb/2 + mc/4)`` [N]: the load the masses put on each wheelset."""
        return GRAVITY * (self.wheelset_mass + 0.5 * self.bogie_mass + 0.25 * self.carbody_mass)

    @property
    def axle_load(self) -> float:
        """The axle load used [N]: the given one, else :attr:`implied_axle_load`."""
        return self.implied_axle_load if self.wheelset_axle_load is None else self.wheelset_axle_load

    @property
    def contact_angle(self) -> float:
        """δ0 [rad]: the given one, else the conicity (coned wheels)."""
        return self.wheelset_conicity if self.wheelset_contact_angle is None else self.wheelset_contact_angle

    @property
    def roll_coefficient(self) -> float:
        """Γ [-]: the given one, else the conicity (coned wheels on knife-edge rails)."""
        return self.wheelset_conicity if self.wheelset_roll_coefficient is None else self.wheelset_roll_coefficient

    def creep(self):
        """``(f11, f22, f23, f33)`` of one contact: the given ones, or Kalker's from the Hertz contact of ``W/2``."""
        if self.contact_f11 is not None:
            f23 = (self.contact_f23 or 0.0) if self.contact_spin else 0.0
            f33 = (self.contact_f33 or 0.0) if self.contact_spin else 0.0
            return self.contact_f11, self.contact_f22, f23, f33
        wheel = math.inf if self.contact_wheel_profile_radius is None else self.contact_wheel_profile_radius
        A, B = combined_curvatures(self.wheelset_rolling_radius, wheel, self.contact_rail_profile_radius)
        ellipse = hertz_contact(0.5 * self.axle_load, A, B, self.contact_young_modulus, self.contact_poisson_ratio)
        f = creep_coefficients(ellipse, self.contact_young_modulus, self.contact_poisson_ratio,
                               reduction=self.contact_reduction, spin=self.contact_spin, c33=self.contact_c33)
        return f.f11, f.f22, f.f23, f.f33

    def gravitational(self):
        """``(k_gy, k_gψ)`` of one wheelset: the given ones, else :func:`~railride.model.contact.gravitational_stiffness`."""
        kgy, kgpsi = gravitational_stiffness(self.axle_load, self.wheelset_contact_half_distance, self.contact_angle,
                                             self.wheelset_contact_angle_parameter)
        if self.contact_lateral_gravitational_stiffness is not None:
            kgy = self.contact_lateral_gravitational_stiffness
        if self.contact_yaw_gravitational_stiffness is not None:
            kgpsi = self.contact_yaw_gravitational_stiffness
        return kgy, kgpsi

    def replace(self, **changes) -> LateralVehicle:
        """A copy with some fields changed (validated).

        Parameters
        ----------
        **changes
            New values by field name (SI units).
        """
        unknown = sorted(set(changes) - {f.name for f in dataclasses.fields(self)})
        if unknown:
            raise ParameterError(f"unknown lateral vehicle parameter '{unknown[0]}': allowed are "
                                 + ", ".join(f.name for f in dataclasses.fields(self)))
        return dataclasses.replace(self, **changes)

    def system(self, fixed_carbody=False, carbody_modes=()):
        """The assembled :class:`~railride.model.lateral.LateralSystem` (:func:`vehicle_system`)."""
        return vehicle_system(self, fixed_carbody=fixed_carbody, carbody_modes=carbody_modes)


def _attributes_section():
    """The numpydoc ``Attributes`` of :class:`LateralVehicle`, from each field's metadata (written once)."""
    lines = ["    Attributes", "    ----------"]
    for f in dataclasses.fields(LateralVehicle):
        m = f.metadata
        optional = "" if m["required"] else " or None"
        lines += [f"    {f.name} : float{optional}",
                  f"        ``[{m['section']}] {m['key']}`` [{m['unit']}]: {m['doc']}; built-in value: {m['source']}."]
    return "\n".join(lines) + "\n\n"


LateralVehicle.__doc__ = LateralVehicle.__doc__.replace("    Examples\n", _attributes_section() + "    Examples\n", 1)


def vehicle_fields():
    """``{(section, key): field}`` of :class:`LateralVehicle`, for the case file reader."""
    return {(f.metadata["section"], f.metadata["key"]): f for f in dataclasses.fields(LateralVehicle)}


def field_limits(name):
    """The documented limits of a field of :class:`LateralVehicle`: what its file key and ``replace`` accept.

    The one table is the field's metadata (its ``check``, the same the validation of
    :class:`LateralVehicle` applies), read here so that a caller that offers the field (the
    explorer's sliders) refuses no value the file takes and offers none it refuses.

    Parameters
    ----------
    name : str
        A field name of :class:`LateralVehicle` (``"wheelset_conicity"``); not the boolean ``contact_spin``.

    Returns
    -------
    Limits
        ``low``, ``high`` [the field's SI unit], whether each is allowed, the unit and the field's meaning.

    Examples
    --------
    >>> lim = field_limits("wheelset_conicity")
    >>> lim.low, lim.high, lim.low_inclusive, lim.unit
    (0.0, 1.0, False, '-')
    >>> field_limits("dampers_yaw_damping").high
    1000000000000.0
    """
    f = next((f for f in dataclasses.fields(LateralVehicle) if f.name == name), None)
    if f is None or f.metadata["check"] == "bool":
        raise ParameterError(f"unknown lateral vehicle parameter '{name}': allowed are "
                             + ", ".join(f.name for f in dataclasses.fields(LateralVehicle)
                                         if f.metadata["check"] != "bool"))
    check = dict(_CHECKS[f.metadata["check"]])
    base = LIMITS[check.pop("kind")] if "kind" in check else None
    low = check.get("low", base.low if base else None)
    high = check.get("high", base.high if base else None)
    return Limits(low, high, f.metadata["unit"], f.metadata["doc"],
                  check.get("low_inclusive", base.low_inclusive if base else True),
                  check.get("high_inclusive", base.high_inclusive if base else True))


SHARED_WITH_VERTICAL = {"carbody_mass": "carbody_mass", "bogie_mass": "bogie_mass", "wheelset_mass": "wheelset_mass",
                        "carbody_semi_spacing": "carbody_semi_wheelbase",
                        "bogie_semi_wheelbase": "bogie_semi_wheelbase"}
"""Field of :class:`LateralVehicle` → the parameter of :class:`~railride.model.parameters.VehicleParameters`
that states the same quantity: the three masses and the two half-distances that place the bodies.

A :class:`~railride.model.vehicle.Vehicle` with both planes holds one value of each (the vertical
parameters own it: a vehicle file's ``[lateral.*]`` sections take it from ``[vehicle]`` and a
different one is refused in one line, docs/guide/vehicle.md)."""


def from_sections(data, source="case", prefix="", fill=None):
    """The :class:`LateralVehicle` of the sections ``[carbody]``, ``[bogie]`` … of a file (every key checked).

    The one key table is the fields' metadata (:func:`vehicle_fields`): an unknown section or key,
    a missing required key, a number outside its check, or both the creep coefficients and the
    Hertz contact is one :class:`~railride.errors.ConfigError` line naming ``[PREFIXSECTION] key``.

    Parameters
    ----------
    data : dict
        ``{section: {key: value}}``, the parsed tables.
    source : str
        File name for messages.
    prefix : str
        Written before each section's name in messages (``"lateral."`` in a vehicle file).
    fill : dict, optional
        ``{field name: value}`` for keys the file may leave out (a vehicle file: every key, from
        :data:`PAPER_COACH` and, for :data:`SHARED_WITH_VERTICAL`, from its ``[vehicle]`` table). A
        section whose every key is filled may be left out.

    Returns
    -------
    LateralVehicle

    Examples
    --------
    >>> sections = {s: {} for s in ("carbody", "bogie", "wheelset", "contact", "primary", "secondary",
    ...                             "dampers", "traction")}
    >>> from_sections(sections, "coach.toml", "lateral.")
    Traceback (most recent call last):
    ...
    railride.errors.ConfigError: coach.toml: [lateral.carbody] mass [kg] is missing
    """
    from ..errors import ConfigError

    fill = fill or {}
    fields = vehicle_fields()
    sections = tuple(dict.fromkeys(sec for sec, _ in fields))
    for section, table in data.items():
        if section not in sections:
            raise ConfigError(f"{source}: unknown section [{prefix}{section}]: allowed are "
                              + ", ".join(f"[{prefix}{s}]" for s in sections))
        if not isinstance(table, dict):
            raise ConfigError(f"{source}: {prefix}{section} must be a table [{prefix}{section}]")
    values = {}
    for section in sections:
        spec = {key: f for (sec, key), f in fields.items() if sec == section}
        table = data.get(section)
        if table is None and all(f.name in fill for f in spec.values()):
            table = {}
        if table is None:
            raise ConfigError(f"{source}: section [{prefix}{section}] is missing")
        for key in table:
            if key not in spec:
                raise ConfigError(f"{source}: unknown key '[{prefix}{section}] {key}': allowed are {', '.join(spec)}")
        for key, f in spec.items():
            if key in table:
                values[f.name] = table[key]
            elif f.name in fill:
                values[f.name] = fill[f.name]
            elif f.metadata["required"]:
                raise ConfigError(f"{source}: [{prefix}{section}] {key} [{f.metadata['unit']}] is missing")
    contact = data.get("contact", {})
    direct = [k for k in ("f11", "f22", "f23", "f33") if k in contact]
    hertz = [k for k in HERTZ_KEYS if k in contact]
    if direct and hertz:
        raise ConfigError(f"{source}: [{prefix}contact] {direct[0]} and {hertz[0]} were both given: give the creep "
                          "coefficients f11, f22 (f23, f33) directly, or the Hertz contact, not both")
    try:
        return LateralVehicle(**values)
    except ParameterError as e:
        text = str(e)
        if prefix:
            for section in sections:
                text = text.replace(f"[{section}]", f"[{prefix}{section}]")
        raise ConfigError(f"{source}: {text}") from None


HERTZ_KEYS = ("wheel_profile_radius", "rail_profile_radius", "young_modulus", "poisson_ratio", "reduction", "c33")
"""Keys of ``[contact]`` that give the Hertz contact: not used (and not to be given) beside ``f11`` and ``f22``."""


def unused_fields(vehicle: LateralVehicle) -> tuple:
    """Field names of ``vehicle`` that its system does not use: the Hertz contact's when ``f11``, ``f22`` are given.

    Parameters
    ----------
    vehicle : LateralVehicle

    Examples
    --------
    >>> unused_fields(PAPER_COACH), unused_fields(PAPER_COACH.replace(contact_f11=1e7, contact_f22=1e7))[:2]
    ((), ('contact_wheel_profile_radius', 'contact_rail_profile_radius'))
    """
    if vehicle.contact_f11 is None:
        return ()
    return tuple(f"contact_{k}" for k in HERTZ_KEYS)


def to_sections(vehicle: LateralVehicle, skip=()):
    """``{section: {key: value}}`` of a :class:`LateralVehicle`: the inverse of :func:`from_sections`.

    Parameters
    ----------
    vehicle : LateralVehicle
    skip : iterable of str
        Field names left out besides the unused ones (:func:`unused_fields`).

    Examples
    --------
    >>> to_sections(PAPER_COACH)["wheelset"]["conicity"]
    0.15
    """
    out = {}
    skip = set(skip) | set(unused_fields(vehicle))
    for f in dataclasses.fields(vehicle):
        out.setdefault(f.metadata["section"], {})
        value = getattr(vehicle, f.name)
        if value is not None and f.name not in skip:
            out[f.metadata["section"]][f.metadata["key"]] = value
    return out


PAPER_COACH = LateralVehicle()
"""The built-in lateral parameters of the paper's coach (module notes; each field's source in its metadata).

Masses, the pitch inertias, the lengths and the vertical suspension are those of
:data:`~railride.model.parameters.PAPER_VEHICLE`. Every lateral value (roll and yaw inertias as
radii of gyration or inertia ratios, heights, the primary's longitudinal and lateral stiffness,
the air springs' horizontal stiffness, the anti-roll bar, the lateral and yaw dampers with their
joint stiffnesses, the traction rods' geometry, wheel diameter and contact distance) is that of
the 25T passenger coach on the CW-200K bogie, a 26 m, 200 km/h passenger coach on a two-axle
bogie with air springs and yaw dampers: the one public set with the whole lateral data of a
comparable coach (source: the repository Supersource6666/simulation_platform, file
``applications/railway_vehicle/sources/25t_document_text.txt``; it publishes no results and
states no licence, so its values are cited as data, not copied code). The conicity 0.15 is a
stated nominal value. Dampers are linearised at small velocity (the slope to the first point of
each force-velocity table), as the onset of hunting needs.
"""


def _point(x, y, z, body_height):
    return (x, y, z - body_height)


def vehicle_system(vehicle: LateralVehicle, fixed_carbody=False, carbody_modes=()):
    """Assemble the whole vehicle's lateral equations (module notes; docs/theory/stability.md §6).

    Parameters
    ----------
    vehicle : LateralVehicle
        The parameters.
    fixed_carbody : bool
        Hold the carbody still (each bogie then runs under a fixed frame, level 2 of the
        models; the carbody's coordinates are left out).
    carbody_modes : tuple of ElasticMode
        The carbody's lateral bending and torsion modes (an FE modal table's,
        ``Vehicle.lateral_modes``, docs/theory/stability.md §8): one more coordinate
        ``carbody.mode K`` each, after the 17 rigid ones. Empty (the default): the rigid carbody.

    Returns
    -------
    LateralSystem
        Coordinates ``carbody.y/roll/yaw``, ``bogie 1.*``, ``bogie 2.*``, ``wheelset 1..4.y/yaw``,
        then ``carbody.mode K``.

    Examples
    --------
    >>> s = vehicle_system(PAPER_COACH)
    >>> s.coordinates[:4], s.n_series              # 2 lateral + 4 yaw dampers with series joints
    (('carbody.y', 'carbody.roll', 'carbody.yaw', 'bogie 1.y'), 6)
    """
    v = vehicle
    g = GRAVITY
    zc, zb, r0 = v.carbody_cg_height, v.bogie_cg_height, v.wheelset_rolling_radius
    ac, a = v.carbody_semi_spacing, v.bogie_semi_wheelbase
    bodies = []
    car = None if fixed_carbody else "carbody"
    if car:
        bodies.append(LateralBody("carbody", v.carbody_mass, v.carbody_yaw_inertia, 0.0,
                                  roll_inertia=v.carbody_roll_inertia, height=zc, modes=tuple(carbody_modes)))
    bogies = (("bogie 1", ac, ("wheelset 1", "wheelset 2")), ("bogie 2", -ac, ("wheelset 3", "wheelset 4")))
    for name, X, _ in bogies:
        bodies.append(LateralBody(name, v.bogie_mass, v.bogie_yaw_inertia, X, roll_inertia=v.bogie_roll_inertia,
                                  height=zb))
    for name, X, wheelsets in bogies:
        for w, xw in zip(wheelsets, (a, -a)):
            bodies.append(LateralBody(w, v.wheelset_mass, v.wheelset_yaw_inertia, X + xw, height=r0))
    f11, f22, f23, f33 = v.creep()
    kgy, kgpsi = v.gravitational()
    p_secondary = 0.25 * v.carbody_mass * g                            # each air spring
    p_primary = 0.25 * (0.5 * v.carbody_mass + v.bogie_mass) * g        # each axle box
    elements = []
    for name, X, wheelsets in bogies:
        for w, xw in zip(wheelsets, (a, -a)):
            for side in (1.0, -1.0):
                d = side * v.primary_semi_span
                for direction, k, c in (("x", v.primary_longitudinal_stiffness, v.primary_longitudinal_damping),
                                        ("y", v.primary_lateral_stiffness, v.primary_lateral_damping)):
                    elements.append(SpringDamper(w, name, direction, k, c,
                                                 at_a=_point(0.0, d, v.primary_height, r0),
                                                 at_b=_point(xw, d, v.primary_height, zb),
                                                 name=f"{w} primary {direction}"))
                elements.append(SpringDamper(name, w, "z", v.primary_vertical_stiffness, v.primary_vertical_damping,
                                             at_a=_point(xw, d, v.primary_seat_height, zb),
                                             at_b=_point(0.0, d, v.primary_seat_height, r0),
                                             preload=p_primary, name=f"{w} primary z"))
            elements.append(WheelRailContact(w, r0, v.wheelset_contact_half_distance, v.wheelset_conicity,
                                             f11, f22, f23, f33, kgy, kgpsi, roll_coefficient=v.roll_coefficient,
                                             axle_load=v.axle_load))
        mid = 0.5 * (v.secondary_top_height + v.secondary_bottom_height)
        for side in (1.0, -1.0):
            d = side * v.secondary_semi_span
            for direction, k in (("x", v.secondary_longitudinal_stiffness), ("y", v.secondary_lateral_stiffness)):
                elements.append(SpringDamper(car, name, direction, k, at_a=_point(X, d, mid, zc),
                                             at_b=_point(0.0, d, mid, zb), name=f"{name} air spring {direction}"))
            elements.append(SpringDamper(car, name, "z", v.secondary_vertical_stiffness,
                                         at_a=_point(X, d, v.secondary_top_height, zc),
                                         at_b=_point(0.0, d, v.secondary_bottom_height, zb),
                                         preload=p_secondary, name=f"{name} air spring z"))
            dd = side * v.secondary_vertical_damper_semi_span
            elements.append(SpringDamper(car, name, "z", 0.0, v.secondary_vertical_damping,
                                         at_a=(X, dd, 0.0), at_b=(0.0, dd, 0.0), name=f"{name} vertical damper"))
            elements.append(SpringDamper(car, name, "x", 0.0, v.dampers_yaw_damping,
                                         at_a=(X, side * v.dampers_yaw_carbody_semi_span, 0.0),
                                         at_b=(0.0, side * v.dampers_yaw_bogie_semi_span, 0.0),
                                         series_stiffness=_series(v.dampers_yaw_series_stiffness),
                                         name=f"{name} yaw damper"))
            dt = side * v.traction_semi_span
            for direction, k, c in (("x", v.traction_longitudinal_stiffness, v.traction_longitudinal_damping),
                                    ("y", v.traction_lateral_stiffness, 0.0)):
                elements.append(SpringDamper(car, name, direction, k, c, at_a=_point(X, dt, v.traction_height, zc),
                                             at_b=_point(0.0, dt, v.traction_height, zb),
                                             name=f"{name} traction rod {direction}"))
        elements.append(RollLink(car, name, v.secondary_anti_roll_stiffness, name=f"{name} anti-roll bar",
                                 x_a=X))
        elements.append(SpringDamper(car, name, "y", 0.0, v.dampers_lateral_damping,
                                     at_a=_point(X, 0.0, v.dampers_lateral_carbody_height, zc),
                                     at_b=_point(0.0, 0.0, v.dampers_lateral_bogie_height, zb),
                                     series_stiffness=_series(v.dampers_lateral_series_stiffness),
                                     name=f"{name} lateral damper"))
    wavelength = klingel_wavelength(r0, v.wheelset_contact_half_distance, v.wheelset_conicity, a)
    single = klingel_wavelength(r0, v.wheelset_contact_half_distance, v.wheelset_conicity)
    return assemble_lateral(bodies, elements, wavelength, "bogie hunting", wheelset_wavelength=single)


def _series(value):
    return math.inf if value is None else value
