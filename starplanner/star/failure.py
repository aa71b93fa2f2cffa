"""Why the star planners could not build a path: a kind the code can branch on, and a message for people.

The kinds are ranked (`Failure.rank`) so that the most telling reason is reported first: a vehicle that
cannot reverse, then no room for a Star maneuver, then the rest in the order they arose.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class FailureKind(Enum):
    CANNOT_REVERSE = "cannot-reverse"  # a Star maneuver is needed and the vehicle cannot reverse
    NO_ROOM_STAR = "no-room-star"  # d_min too small for a Star maneuver within `max_arcs`
    NO_ROOM_REVERSAL = "no-room-reversal"  # no room for a reversal at the chosen point of PS
    NO_TANGENT = "no-tangent"  # no tangent line between consecutive anchors
    REVERSES_AT_VERTEX = "reverses-at-vertex"  # PA turns by pi at a vertex
    DOES_NOT_FIT = "does-not-fit"  # end maneuvers and fillets longer than the line they sit on
    CONNECTION_CLEARANCE = "connection-clearance"  # an assembled PC comes closer than d to an obstacle
    CONNECTION_COLLIDES = "connection-collides"  # an assembled PC fails the footprint check
    NO_HEADING_JOIN = "no-heading-join"  # no candidate at all for the end headings
    PS_FILLET = "ps-fillet"  # PA cannot be smoothed (fillets overlap)
    PS_CLEARANCE = "ps-clearance"  # a fillet arc comes closer than d to an obstacle
    NO_PA = "no-pa"  # no straight-line path among the offset polygons
    END_IN_OFFSET = "end-in-offset"  # the start or goal lies inside an offset polygon
    NO_CANDIDATE = "no-candidate"
    IN_PLACE = "in-place"  # start and goal coincide and the heading cannot be changed there
    TIME_LIMIT = "time-limit"
    TOO_LARGE = "too-large"  # the input is beyond what the chosen search can hold (appendix I's K x K matrix)

    @property
    def rank(self) -> int:
        return {FailureKind.CANNOT_REVERSE: 0, FailureKind.NO_ROOM_STAR: 1}.get(self, 2)


@dataclass(frozen=True)
class Failure:
    kind: FailureKind
    message: str

    def __str__(self) -> str:
        return self.message


class Reject(Exception):
    """One candidate cannot be built; carries the `Failure`."""

    def __init__(self, kind: FailureKind, message: str):
        super().__init__(message)
        self.failure = Failure(kind, message)
