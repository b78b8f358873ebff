"""The public Magic Formula tire (MF 6.1 / 5.2 from a .tir property file): validation and NumPy
broadcasting around the compiled kernels of :mod:`.mf_kernels` (docs/tires.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field
from importlib import resources
from pathlib import Path

import numpy as np

from .._jit import njit
from ..errors import InputError
from ..layouts import tire as T
from . import mf_kernels as MK
from .kernels import TIRE_MF
from .tir import read_tir


def shipped_tires() -> dict[str, Path]:
    """The .tir files shipped in ``fullcar/tires/data``, by stem."""
    root = resources.files("fullcar.tires").joinpath("data")
    return {Path(p.name).stem: Path(str(p)) for p in root.iterdir() if p.name.endswith(".tir")}


def _arrays(names, values):
    arrs = np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in values])
    for n, a in zip(names, arrs, strict=True):
        if not np.all(np.isfinite(a)):
            raise InputError(f"tire input '{n}' must be finite, got {a[~np.isfinite(a)].flat[0]!r}")
    return arrs[0].shape, [np.ascontiguousarray(a).ravel() for a in arrs]


@njit(cache=True)
def _eval(what, fz, kappa, alpha, gamma, extra, mu, t, out):
    """Evaluate ``what`` (0 Fx0, 1 Fy0, 2 combined Fx, 3 combined Fy, 4 Mz pure, 5 Mz combined,
    6 Mx, 7 My at speed extra) element-wise in fullcar's slip-angle convention."""
    for i in range(fz.size):
        a_s = -math.tan(alpha[i])
        if fz[i] <= 0.0:
            out[i] = 0.0
        elif what == 0:
            out[i] = MK.mf_fx0(fz[i], kappa[i], gamma[i], mu, t)[0]
        elif what == 1:
            out[i] = MK.mf_fy0(fz[i], a_s, gamma[i], mu, t)[0]
        elif what <= 3:
            fx, fy = MK.mf_forces(fz[i], kappa[i], a_s, gamma[i], mu, t)
            out[i] = fx if what == 2 else fy
        elif what <= 5:
            out[i] = MK.mf_mz(fz[i], kappa[i], a_s, gamma[i], mu, t, what == 5)
        elif what == 6:
            fy = MK.mf_forces(fz[i], kappa[i], a_s, gamma[i], mu, t)[1]
            out[i] = MK.mf_mx(fz[i], fy, gamma[i], t)
        else:
            fx = MK.mf_forces(fz[i], kappa[i], a_s, gamma[i], mu, t)[0]
            out[i] = MK.mf_my(fz[i], fx, extra[i], gamma[i], t)


@dataclass(frozen=True)
class MagicFormula:
    """Magic Formula 6.1 / 5.2 tire from an MF-Tyre property file (``MagicFormula.from_tir``).

    Same conventions as :class:`~fullcar.tires.Pacejka89` (fullcar's ISO 8855 slip angle:
    positive when the wheel moves to the right of its heading, giving a positive, leftward Fy;
    the file's ISO-W slip angle is its negative, mapped once). Units: fz in N, kappa as a
    fraction, alpha and the inclination gamma in rad, forces in N, moments in N m. All methods
    broadcast. In a simulation (``simulate(..., tire=obj)``, or ``tire="file.tir"``) it runs
    combined slip through the same compiled kernels; ``mu`` multiplies LMUX and LMUY (and the
    vehicle's ``friction`` multiplies it).
    """

    coefficients: np.ndarray
    mu: float = 1.0
    info: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        c = np.ascontiguousarray(np.asarray(self.coefficients, dtype=float))
        if c.shape != (T.N_MF,):
            raise InputError(f"coefficients must have shape ({T.N_MF},), got {c.shape}")
        if not np.all(np.isfinite(c)):
            raise InputError("Magic Formula coefficients must be finite")
        if not (math.isfinite(self.mu) and 0 < self.mu <= 3):
            raise InputError(f"mu = {self.mu!r} is out of range; allowed (0, 3]")
        object.__setattr__(self, "coefficients", c)

    @classmethod
    def from_tir(cls, path, mu: float = 1.0) -> MagicFormula:
        """Read a .tir property file (or a shipped one by name, ``mf:NAME`` or ``NAME``;
        ``fullcar list`` shows them)."""
        ship = shipped_tires()
        key = str(path).removeprefix("mf:")
        p = ship[key] if key in ship else Path(path)
        c, info = read_tir(p)
        return cls(c, mu, info)

    combined = True
    kernel_code = TIRE_MF

    @property
    def name(self) -> str:
        """``mf61`` or ``mf52`` (the equations evaluated)."""
        return f"mf{int(self.coefficients[T.MF_VERSION])}"

    @property
    def fnomin(self) -> float:
        """Nominal load FNOMIN, N."""
        return float(self.coefficients[T.MF_FNOMIN])

    @property
    def unloaded_radius(self) -> float:
        """UNLOADED_RADIUS, m."""
        return float(self.coefficients[T.MF_UNLOADED_RADIUS])

    def _run(self, what, fz, kappa, alpha, gamma, extra=0.0):
        shape, (f, k, a, g, e) = _arrays(("fz", "kappa", "alpha", "gamma", "vx"),
                                         (fz, kappa, alpha, gamma, extra))
        if np.any(np.abs(a) >= math.pi / 2):
            raise InputError("tire input 'alpha' must satisfy |alpha| < pi/2 rad")
        out = np.empty_like(f)
        _eval(what, f, k, a, g, e, float(self.mu), self.coefficients, out)
        return out.reshape(shape) if shape else float(out.sum())  # one element

    def fx_pure(self, fz, kappa, gamma=0.0):
        """Pure longitudinal force Fx0, N (eqs. 4.E9-4.E18)."""
        return self._run(0, fz, kappa, 0.0, gamma)

    def fy_pure(self, fz, alpha, gamma=0.0):
        """Pure lateral force Fy0, N (eqs. 4.E19-4.E30)."""
        return self._run(1, fz, 0.0, alpha, gamma)

    def forces(self, fz, kappa, alpha, gamma=0.0):
        """Combined-slip forces (Fx, Fy), N (eqs. 4.E50-4.E67)."""
        return self._run(2, fz, kappa, alpha, gamma), self._run(3, fz, kappa, alpha, gamma)

    def mz(self, fz, kappa, alpha, gamma=0.0, *, combined: bool = True):
        """Aligning moment Mz, N m: combined slip (eqs. 4.E71-4.E78) or, with ``combined``
        False, pure side slip (eqs. 4.E31-4.E49; kappa ignored)."""
        return self._run(5 if combined else 4, fz, kappa, alpha, gamma)

    def mx(self, fz, kappa, alpha, gamma=0.0):
        """Overturning moment Mx, N m (eq. 4.E69) at the combined-slip side force."""
        return self._run(6, fz, kappa, alpha, gamma)

    def my(self, fz, kappa, alpha, gamma=0.0, vx=None):
        """Rolling-resistance moment My, N m (eq. 4.E70) at forward speed ``vx`` (m/s; default
        the file's LONGVL)."""
        vx = self.coefficients[T.MF_LONGVL] if vx is None else vx
        return self._run(7, fz, kappa, alpha, gamma, vx)

    def slip_stiffness(self, fz) -> float:
        """K_xkappa = dFx0/dkappa at zero slip and the file's shifts, N per unit slip."""
        return float(MK.mf_fx0(float(fz), 0.0, 0.0, float(self.mu), self.coefficients)[1])

    def cornering_stiffness(self, fz) -> float:
        """dFy/dalpha at zero slip in fullcar's convention (-K_yalpha of the file), N/rad."""
        return -float(MK.mf_fy0(float(fz), 0.0, 0.0, float(self.mu), self.coefficients)[1])

    def peak_x(self, fz) -> float:
        """Peak of the pure Fx0 curve at load fz (N), zero camber, from a dense evaluation."""
        k = np.linspace(-1.0, 1.0, 4001)
        return float(np.abs(self.fx_pure(float(fz), k)).max())

    def peak_y(self, fz) -> float:
        """Peak of the pure ``|Fy0|`` curve at load fz (N), zero camber, from a dense evaluation."""
        a = np.linspace(-0.6, 0.6, 4001)
        return float(np.abs(self.fy_pure(float(fz), a)).max())
