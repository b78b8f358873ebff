"""Road profiles: ISO 8608 random roads of class A-H and discrete events, as maneuver inputs.

ISO 8608:2016 gives the displacement PSD G_d(n) = G_d(n0) (n / n0)^-2 (n spatial frequency,
cycles/m; n0 = 0.1 cycles/m) with the class's geometric-mean G_d(n0) (:data:`ISO8608_GD0`).
A profile is the sum of harmonics at n_k = k dn, amplitude sqrt(2 G_d(n_k) dn), uniform random
phases (seeded): its PSD is the class's at every harmonic. The right track shares the left's
phase at long wavelengths and has its own at short ones, with the coherence model
gamma^2(n) = exp(-n track / :data:`COHERENCE_LENGTH`) (a stated modelling choice, docs/comfort.md:
ISO 8608 gives no coherence). The rear wheels see the front wheels' profile wheelbase / speed
later.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import Bound
from ..errors import InputError
from ..errors import choice
from ..errors import validated
from ..layouts.plant import FL
from ..layouts.plant import FR
from ..layouts.plant import IN_ROAD
from ..layouts.plant import N_CORNERS
from ..layouts.plant import RL
from ..layouts.plant import RR
from .core import DURATION
from .core import ERR
from .core import SPEED_KPH
from .core import Maneuver
from .core import checked_speed
from .core import empty_table
from .core import road_bump

ISO8608_GD0 = {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}
"""Class geometric-mean displacement PSD G_d(n0) at n0 = 0.1 cycles/m, m^3 (A 16e-6 ... H
262,144e-6)."""
N0 = 0.1
COHERENCE_LENGTH = 1.0
"""m: the left-right coherence gamma^2 = exp(-n track / COHERENCE_LENGTH) falls to 1/e at the
spatial frequency 1 / track (about 0.67 cycles/m, 1.5 m waves, for a 1.5 m track)."""


def _road_class(road_class, fn: str) -> str:
    try:
        return choice("road class", road_class, ISO8608_GD0, f"{fn}()")
    except InputError as e:
        raise ERR[0](str(e)) from None


def iso8608_psd(road_class: str, n) -> np.ndarray:
    """G_d(n) of class ``road_class`` (A-H) at spatial frequencies n (cycles/m), m^3."""
    g0 = ISO8608_GD0[_road_class(road_class, "iso8608_psd")]
    return g0 * (np.asarray(n, dtype=float) / N0) ** -2.0


@validated(ERR, length=Bound(1, 1e5, "m"), n_min=Bound(0.001, 1, "cycles/m"),
           n_max=Bound(0.1, 50, "cycles/m"), track=Bound(0, 5, "m"),
           spacing=Bound(0.001, 1, "m", lo_open=True))
def iso8608_profile(road_class: str = "C", *, length: float = 250.0, seed: int = 0,
                    n_min: float = 0.01, n_max: float = 10.0, track: float = 1.5,
                    spacing: float = 0.02):
    """Left and right track heights (m) of an ISO 8608 class road on x = 0, spacing, ... up to
    ``length`` (m, a periodic profile): ``(x, z_left, z_right)``, each (n,). Harmonics from
    ``n_min`` to ``n_max`` cycles/m at the resolution 1 / length, summed by an inverse FFT;
    ``seed`` makes it reproducible."""
    _road_class(road_class, "iso8608_profile")
    if n_max >= 0.5 / spacing:
        raise ERR[0](f"iso8608_profile(): n_max = {n_max:g} cycles/m must stay below the "
                      f"profile's Nyquist limit 1 / (2 spacing) = {0.5 / spacing:g} cycles/m")
    rng = np.random.default_rng(seed)
    npts = int(round(length / spacing))
    dn = 1.0 / (npts * spacing)
    k = np.arange(max(1, math.ceil(n_min / dn)), min(int(n_max / dn), npts // 2 - 1) + 1)
    n = k * dn
    amp = np.sqrt(2.0 * iso8608_psd(road_class, n) * dn)
    ph_l = rng.uniform(0, 2 * np.pi, n.size)
    ph_own = rng.uniform(0, 2 * np.pi, n.size)
    g = np.sqrt(np.exp(-n * track / COHERENCE_LENGTH))

    def synth(spec):  # sum_k spec_k exp(2 pi i k j / npts), real part, by an inverse FFT
        full = np.zeros(npts // 2 + 1, complex)
        full[k] = 0.5 * npts * spec
        return np.fft.irfft(full, n=npts)

    z_l = synth(amp * np.exp(1j * ph_l))
    z_r = synth(amp * (g * np.exp(1j * ph_l) + np.sqrt(1 - g**2) * np.exp(1j * ph_own)))
    x = np.arange(npts) * spacing
    return x, z_l, z_r


@validated(ERR, speed_kph=SPEED_KPH, duration=DURATION, wheelbase=Bound(0.5, 10, "m"),
           track=Bound(0.5, 5, "m"))
def rough_road(speed_kph: float = 80.0, road_class: str = "C", duration: float = 10.0, *,
               seed: int = 0, wheelbase: float = 2.5, track: float = 1.5) -> Maneuver:
    """Straight ahead at ``speed_kph`` (km/h) over an ISO 8608 class ``road_class`` road for
    ``duration`` (s): the corner road heights of :func:`iso8608_profile` (0.01-10 cycles/m),
    the rear ones ``wheelbase`` / speed later; ``track`` (m) sets the left-right coherence.
    Each corner's height is shifted to start at zero, the static pose the run starts from (so
    the rear wheels see the front's profile delayed, up to that constant: a static warp of a
    few mm)."""
    _road_class(road_class, "rough_road")
    u = checked_speed(speed_kph)
    if u <= 0:
        raise ERR[0]("rough_road(): speed_kph must be > 0 to travel over the road")
    length = u * duration + wheelbase + 1.0
    spacing = min(0.02, u * 0.0025)  # at least 2.5 ms of travel per sample
    x, zl, zr = iso8608_profile(road_class, length=max(length, 1.0), seed=seed,
                                n_max=min(10.0, 0.45 / spacing), track=track, spacing=spacing)
    t = np.arange(0.0, duration + 1e-12, spacing / u)
    tab = empty_table(t)
    front = u * t + wheelbase  # the front axle starts wheelbase into the profile
    for corner, z, off in ((FL, zl, 0.0), (FR, zr, 0.0), (RL, zl, wheelbase),
                           (RR, zr, wheelbase)):
        tab[:, IN_ROAD + corner] = np.interp(front - off, x, z)
    tab[:, IN_ROAD : IN_ROAD + N_CORNERS] -= tab[0, IN_ROAD : IN_ROAD + N_CORNERS]  # static pose
    return Maneuver(f"iso8608-{road_class}", float(t[-1]), u, t, tab,
                    description=f"ISO 8608 class {road_class} road at {speed_kph:g} km/h, seed "
                    f"{seed}", meta={"road_class": road_class, "seed": seed})


def pothole(maneuver: Maneuver, corners=("fl",), depth: float = 0.05, t_start: float = 1.0,
            length_s: float = 0.05) -> Maneuver:
    """Copy of ``maneuver`` with a triangular pothole of ``depth`` (m, > 0) under ``corners``
    from ``t_start`` (s) lasting ``length_s`` (s): :func:`road_bump` with a negative height."""
    Bound(0, 0.5, "m", lo_open=True).check("depth", depth, "pothole()", ERR)
    return road_bump(maneuver, corners, -depth, t_start, length_s)
