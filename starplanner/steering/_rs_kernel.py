"""The Reeds-Shepp candidate enumeration of `starplanner.steering.reeds_shepp`, compiled with numba.

Nothing here has formulas of its own: the base words are `reeds_shepp`'s own functions, compiled as they are
(`numba.njit` of the same Python source), and `slots` applies the same symmetries in the same order as
`reeds_shepp._candidates`. Every candidate still goes through the module's verification, so a compiled
function can cost optimality, never correctness; the tests check the two give the same words bit for bit.

A motion check of a sampling planner computes one word (about 50 us of plain Python, 48 base-word
evaluations); compiled, the enumeration takes about a microsecond. The first use in a fresh checkout
compiles it (a few seconds) and caches the machine code next to this file; with STARPLANNER_NO_JIT=1 this
module is not imported and `reeds_shepp` runs its plain-Python loop.
"""

from __future__ import annotations

import math
import types

import numpy as np
from numba import njit

from starplanner.steering import reeds_shepp as _rs

_OPTS = {"cache": True, "error_model": "python"}  # Python's float semantics, no fastmath
_TWO_PI, _PI, _HALF_PI = 2 * math.pi, math.pi, _rs._HALF_PI


def _slot_table() -> tuple[tuple[str, ...], np.ndarray]:
    """For every slot (family, frame, symmetry, in `_candidates`' order): its final segment types, and the
    family index, whether the backwards frame applies, timeflip and reflect."""
    types, rows = [], []
    for f, (_base, word, _shape, backwards) in enumerate(_rs._FAMILIES):
        for is_back in (False, True) if backwards else (False,):
            for flip, refl in _rs._SYMMETRIES:
                w = word.translate(_rs._SWAP) if refl else word
                types.append(w[::-1] if is_back else w)
                rows.append((f, is_back, flip, refl))
    return tuple(types), np.array(rows, dtype=np.int64)


SLOT_TYPES, _TABLE = _slot_table()


@njit(**_OPTS)
def _mod2pi(x):
    """`reeds_shepp._mod2pi` with np.fmod for math.fmod (numba has no math.fmod; both are exact)."""
    v = np.fmod(x, _TWO_PI)
    if v < -_PI:
        v += _TWO_PI
    elif v > _PI:
        v -= _TWO_PI
    return v


def _twin(f, namespace: dict):
    """`f` with its global names looked up in `namespace` instead of its module: the same code, bound to the
    compiled helpers, so that compiling it changes nothing in `reeds_shepp`."""
    return types.FunctionType(f.__code__, namespace, f.__name__, f.__defaults__, f.__closure__)


# the module's base words, compiled from their own source against a copy of reeds_shepp's globals in which
# `_mod2pi`, `_polar` and `_tau_omega` are the compiled twins (reeds_shepp's own module is never touched)
_NS = dict(vars(_rs))
_NS["_mod2pi"] = _mod2pi
_polar = _NS["_polar"] = njit(**_OPTS)(_twin(_rs._polar, _NS))
_tau_omega = _NS["_tau_omega"] = njit(**_OPTS)(_twin(_rs._tau_omega, _NS))
(_lp_sp_lp, _lp_sp_rp, _lp_rm_l, _lp_rup_lum_rm, _lp_rum_lum_rp, _lp_rm_sm_lm, _lp_rm_sm_rm,
 _lp_rm_slm_rp) = (njit(**_OPTS)(_twin(base, _NS)) for base, _w, _s, _b in _rs._FAMILIES)


@njit(**_OPTS)
def _base_word(f, x, y, phi):
    if f == 0:
        return _lp_sp_lp(x, y, phi)
    if f == 1:
        return _lp_sp_rp(x, y, phi)
    if f == 2:
        return _lp_rm_l(x, y, phi)
    if f == 3:
        return _lp_rup_lum_rm(x, y, phi)
    if f == 4:
        return _lp_rum_lum_rp(x, y, phi)
    if f == 5:
        return _lp_rm_sm_lm(x, y, phi)
    if f == 6:
        return _lp_rm_sm_rm(x, y, phi)
    return _lp_rm_slm_rp(x, y, phi)


@njit(**_OPTS)
def _enumerate(x, y, phi, table):
    """Every slot's signed lengths (N, 5), segment count, whether its base word exists, and the first of
    the shortest slots (-1 when none): `reeds_shepp._python_candidates` and its ranking, compiled."""
    c, s = np.cos(phi), np.sin(phi)
    xb, yb = x * c + y * s, x * s - y * c
    n_slots = table.shape[0]
    lengths = np.zeros((n_slots, 5))
    count = np.zeros(n_slots, dtype=np.int64)
    found = np.zeros(n_slots, dtype=np.bool_)
    seg = np.empty(5)
    best, best_len = -1, np.inf
    for i in range(n_slots):
        f, is_back, flip, refl = table[i, 0], table[i, 1], table[i, 2], table[i, 3]
        fx, fy = (xb, yb) if is_back else (x, y)
        res = _base_word(f, -fx if flip else fx, -fy if refl else fy, -phi if flip != refl else phi)
        if res is None:
            continue
        t, u, v = res
        if f <= 2:  # CSC and C|C|C: (t, u, v)
            k = 3
            seg[0], seg[1], seg[2] = t, u, v
        elif f == 3:  # C|CC|C: (t, u, -u, v)
            k = 4
            seg[0], seg[1], seg[2], seg[3] = t, u, -u, v
        elif f == 4:  # CC|CC: (t, u, u, v)
            k = 4
            seg[0], seg[1], seg[2], seg[3] = t, u, u, v
        elif f <= 6:  # C|C[pi/2]SC
            k = 4
            seg[0], seg[1], seg[2], seg[3] = t, -_HALF_PI, u, v
        else:  # C|C[pi/2]SC[pi/2]|C
            k = 5
            seg[0], seg[1], seg[2], seg[3], seg[4] = t, -_HALF_PI, u, -_HALF_PI, v
        total = 0.0
        for j in range(k):
            val = -seg[j] if flip else seg[j]
            lengths[i, k - 1 - j if is_back else j] = val
        for j in range(k):  # summed in the word's order, as Word.length
            total += abs(lengths[i, j])
        count[i] = k
        found[i] = True
        if total < best_len:  # strictly shorter: the first of the shortest wins, as with a stable sort
            best, best_len = i, total
    return lengths, count, found, best


def slots(x: float, y: float, phi: float):
    """(lengths (N, 5), segment counts (N,), found (N,), first shortest slot or -1) for (x, y, phi)."""
    return _enumerate(x, y, phi, _TABLE)


def _warm() -> None:
    """Compile now (or load the cached machine code)."""
    slots(0.5, 0.3, 0.2)


_warm()
