"""The built-in scene suites (registered through the `starplanner.suites` entry point, like a plugin's): seeded
generators, the paper's scene files, and the hard and held-out families.

`starplanner.suites.suite(name, n)` returns up to n scenes of the suite `name` (`suite_names()` lists every name).
Every scene is a valid `Scene` (start and goal footprints free).

**Headline scenes need planning.** Every suite except `direct` holds only scenes whose direct path (the
obstacle-free shortest Reeds-Shepp path, Dubins for a vehicle that cannot reverse) collides
(`starplanner.suites.direct.direct_free`): the count *filters first, then takes n*. For the suites built from a
fixed list (paper, narrow, parking, bugtrap, warehouse, reverse, tight, bench-mr) that is the first n of the list's
colliding scenes; for the generated ones (random-sparse, random-medium, random-dense, nonconvex) the generator
draws seed after seed, keeping the colliding scenes, until it has n (names keep the seed's offset, so
`dense-0` stays the scene of the first seed wherever it is listed). `n=None` gives a suite's *listed* scenes: all
of a fixed list, and for a generated suite the colliding scenes among its first `DIRECT_WINDOW` candidates.

**`direct` is reported apart** (registered with `headline=False`, the only one): the scenes of those suites whose
direct path is free, from every fixed list and from the first `DIRECT_WINDOW` candidates of each generated suite,
each with its name and a note saying where it came from. The `hard-*` suites (`hard.py`) and the `heldout-*` suites
(`heldout.py`, for evaluation only) are built so that every direct path collides.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from functools import cache

from starplanner.scene import Scene
from starplanner.suites import hard, heldout, register_suite
from starplanner.suites.direct import direct_free
from starplanner.suites.drawing import _scene
from starplanner.suites.legacy import (
    _GENERATED,
    _bench_mr_all,
    _bugtrap_all,
    _narrow_all,
    _paper_all,
    _parking_all,
    _random_candidates,
    _reverse_all,
    _tight_all,
    _warehouse_all,
)

__all__ = ["DIRECT_WINDOW", "REPORT_APART"]

DIRECT_WINDOW = 10  # candidates of each generated suite that are listed (and whose free scenes go to `direct`)


def _headline(candidates: Iterable[Scene], n: int | None) -> list[Scene]:
    """The candidates whose direct path collides, the first n of them (all for n=None): filter, then take n."""
    out: list[Scene] = []
    if n is not None and n <= 0:
        return out
    for s in candidates:
        if not direct_free(s):
            out.append(s)
            if n is not None and len(out) >= n:
                break
    return out




def _generated(name: str, n: int | None) -> list[Scene]:
    if n is None:
        return _headline(_random_candidates(name, DIRECT_WINDOW), None)
    return _headline(_random_candidates(name, 50 * n + 50), n)


def _once(build: Callable[[], list[Scene]]) -> Callable[[], list[Scene]]:
    """`build`, run once: its scenes are immutable and deterministic; each call gets a fresh list."""
    cached = cache(lambda: tuple(build()))
    return lambda: list(cached())


_FIXED: dict[str, Callable[[], list[Scene]]] = {name: _once(build) for name, build in {
    "paper": _paper_all, "narrow": _narrow_all, "parking": _parking_all, "bugtrap": _bugtrap_all,
    "warehouse": _warehouse_all, "reverse": _reverse_all, "tight": _tight_all, "bench-mr": _bench_mr_all}.items()}
LEGACY = ("paper", "random-sparse", "random-medium", "random-dense", "nonconvex", "narrow", "parking", "bugtrap",
          "warehouse", "reverse", "tight", "bench-mr")  # the suites the direct-path filter was added to


# -- the suites --------------------------------------------------------------------------------------------------

_SUITE_SECTIONS = """

    Parameters
    ----------
    n : int or None
        At most this many scenes, after the direct-path filter; None: the suite's listed scenes.

    Returns
    -------
    list of Scene
        Deterministic: the same call gives the same scenes.
    """


def _suite_doc(fn: Callable) -> Callable:
    """Give a suite function the Parameters and Returns sections every suite shares."""
    fn.__doc__ = (fn.__doc__ or "").rstrip() + _SUITE_SECTIONS
    return fn


@_suite_doc
def paper(n: int | None = None) -> list[Scene]:
    """The paper's two scene files (fig. 9 and the three polygons)."""
    return _headline(_FIXED["paper"](), n)


@_suite_doc
def random_sparse(n: int | None = None) -> list[Scene]:
    """Random convex fields, 4 polygons in 30 x 30 m (`generators.random_scene`, seeds from 1000)."""
    return _generated("random-sparse", n)


@_suite_doc
def random_medium(n: int | None = None) -> list[Scene]:
    """Random convex fields, 8 polygons (seeds from 2000)."""
    return _generated("random-medium", n)


@_suite_doc
def random_dense(n: int | None = None) -> list[Scene]:
    """Random convex fields, 14 polygons (seeds from 3000)."""
    return _generated("random-dense", n)


@_suite_doc
def nonconvex(n: int | None = None) -> list[Scene]:
    """Random fields of 5 L, U and comb shapes (seeds from 4000)."""
    return _generated("nonconvex", n)


@_suite_doc
def narrow(n: int | None = None) -> list[Scene]:
    """A wall across a 30 x 12 m room with one gap, from 3 m down to 0.7 m for the 0.6 m wide vehicle; start and
    goal on the same side of the gap's axis, 3.5 and 3 m off it, with headings 40 deg off it (the old suite had
    both on the axis, where the obstacle-free Reeds-Shepp path went straight through)."""
    return _headline(_FIXED["narrow"](), n)


@_suite_doc
def parking(n: int | None = None) -> list[Scene]:
    """Perpendicular bays off a lane and parallel slots along a curb (the car); goals face against the approach."""
    return _headline(_FIXED["parking"](), n)


@_suite_doc
def bugtrap(n: int | None = None) -> list[Scene]:
    """A U-shaped trap: the start is inside, facing its closed end; the goal is behind it."""
    return _headline(_FIXED["bugtrap"](), n)


@_suite_doc
def warehouse(n: int | None = None) -> list[Scene]:
    """Rows of shelves with 2.4 m aisles; start and goal in different aisles."""
    return _headline(_FIXED["warehouse"](), n)


@_suite_doc
def reverse(n: int | None = None) -> list[Scene]:
    """Ends facing against PS, where driving a leg of PS in reverse pays: goals facing out of a bay (the
    vehicle must arrive reversing), starts facing the closed end of a corridor, and both at once."""
    return _headline(_FIXED["reverse"](), n)


@_suite_doc
def tight(n: int | None = None) -> list[Scene]:
    """Scenes a new user tried on `star`, built to that user's description (which gave no
    coordinates): a perpendicular bay 0.84 m wide for the 1.0 x 0.6 m body (R = 1) entered from the lane, and a
    parallel slot 2.2 m long along a curb. Its two open scenes, whose obstacle-free Reeds-Shepp path is free, are
    in `direct`; the copy of `dense-0` it used to end with is gone (that scene is random-dense's first)."""
    return _headline(_FIXED["tight"](), n)


@_suite_doc
def bench_mr(n: int | None = None) -> list[Scene]:
    """Bench-MR's polygon worlds (`benchmr.py`), round-robin over the maps; n <= 0 or None: all."""
    return _headline(_FIXED["bench-mr"](), n if n is not None and n > 0 else None)


def _legacy_candidates(name: str) -> list[Scene]:
    """Every candidate of a pre-filter suite that is listed: a fixed list, or a generated suite's first
    `DIRECT_WINDOW` candidates."""
    return list(_random_candidates(name, DIRECT_WINDOW)) if name in _GENERATED else _FIXED[name]()


@_suite_doc
def direct(n: int | None = None) -> list[Scene]:
    """Report apart: the scenes of the pre-filter suites (`LEGACY`) whose direct path is free, from every fixed
    list and from each generated suite's first `DIRECT_WINDOW` candidates, in suite order; names kept, the note
    says where each came from."""
    out = []
    for name in LEGACY:
        for s in _legacy_candidates(name):
            if direct_free(s):
                note = f"{s.note}; " if s.note else ""
                out.append(_scene(s.name, s.bounds, s.obstacles, s.vehicle, s.start, s.goal,
                                  f"{note}from suite {name}: its obstacle-free shortest path is collision-free"))
                if n is not None and len(out) >= n:
                    return out
    return out


def _family(build: Callable[[str, int], list[Scene]], family: str) -> Callable[[int | None], list[Scene]]:
    def scenes(n: int | None = None) -> list[Scene]:
        return build(family, 10**9 if n is None else n)

    scenes.__doc__ = f"The `{family}` family's scenes (see `{build.__module__}`)." + _SUITE_SECTIONS
    return scenes


_BUILT_IN: dict[str, Callable[[int | None], list[Scene]]] = {
    "paper": paper, "random-sparse": random_sparse, "random-medium": random_medium, "random-dense": random_dense,
    "nonconvex": nonconvex, "narrow": narrow, "parking": parking, "bugtrap": bugtrap, "warehouse": warehouse,
    "reverse": reverse, "tight": tight, "bench-mr": bench_mr, "direct": direct,
    **{f"hard-{f}": _family(hard.hard_suite, f) for f in hard.FAMILIES},
    **{f"heldout-{f}": _family(heldout.heldout_suite, f) for f in heldout.FAMILIES},
}
REPORT_APART = ("direct",)  # suites whose scenes are reported apart from the headline tables

for _name, _build in _BUILT_IN.items():  # registered in this order: the studies' order
    register_suite(_name, _build, headline=_name not in REPORT_APART)
