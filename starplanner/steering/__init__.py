"""Steering: exact shortest connections between poses (Reeds-Shepp and Dubins words) and the one steering
function built on them (`steer.shortest_path`, `steer.motion_path`, `steer.Steer`)."""

from starplanner.steering import dubins, reeds_shepp
from starplanner.steering.steer import SPACES, Steer, motion_path, shortest_path

__all__ = ["SPACES", "Steer", "dubins", "motion_path", "reeds_shepp", "shortest_path"]
