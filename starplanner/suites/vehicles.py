"""The two vehicles of the scene suites (re-exported by `starplanner.suites.builtin`).

They live in a module of their own so that the suite families (`hard`, `slot`, `heldout`) can use them without
importing `suites`, which imports those families to register them.
"""

from __future__ import annotations

from starplanner.scene import Vehicle

SMALL = Vehicle(1.0, 0.6, 1.0)  # the paper-sized test vehicle
CAR = Vehicle(4.2, 1.8, 4.5)  # a passenger car: 4.2 x 1.8 m, 4.5 m minimum turning radius
# a passenger car as the kinematic bicycle model gives it (beyond the paper): poses of the rear axle's midpoint,
# the body reaching 0.93 m behind it and 3.77 m ahead; 4.7 x 1.9 m, R = 3 m at the rear axle
AXLE_CAR = Vehicle(4.7, 1.9, 3.0, rear_overhang=0.93)


def describe(vehicle: Vehicle) -> str:
    """The vehicle as the suite listings print it.

    Parameters
    ----------
    vehicle : Vehicle
        Any vehicle.

    Returns
    -------
    str
        `L x W m, R = r, reverse`, or `forward only` for one that cannot reverse.
    """
    drive = "reverse" if vehicle.can_reverse else "forward only"
    axle = "" if vehicle.centred else f", tracking point {vehicle.rear:g} m from the rear"
    return f"{vehicle.length:g} x {vehicle.width:g} m, R = {vehicle.turning_radius:g}{axle}, {drive}"
