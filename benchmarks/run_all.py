"""Speed benchmarks (not tests): run with `make bench`. Prints figures for this machine."""

from __future__ import annotations

import os
import time

import numpy as np

import fullcar
from fullcar import maneuvers as M


def _best(fn, n=5):
    best = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    print(f"fullcar {fullcar.__version__} benchmarks, {os.cpu_count()} cores")
    car = fullcar.vehicle("oversteer")
    man = M.sine_steer(speed_kph=80, amplitude_deg=2, frequency_hz=0.5, duration=10.0)
    for tire in ("linear", "pacejka", "combined"):
        fullcar.simulate(car, man, tire=tire)  # compile / load cache
        t = _best(lambda tire=tire: fullcar.simulate(car, man, tire=tire))
        r = fullcar.simulate(car, man, tire=tire, dt=0.005, substeps=3)
        steps = (r.time.size - 1) * 3
        t3 = _best(lambda tire=tire: fullcar.simulate(car, man, tire=tire, substeps=3))
        print(f"14-DOF {tire:8s} 10 s at 80 km/h: {t * 1e3:7.2f} ms (real-time x{10 / t:,.0f}); "
              f"{t3 / steps * 1e6:.2f} us per RK4 step (incl. logging)")
    inis = [{"yaw_rate": w} for w in np.linspace(-0.5, 0.5, 100)]
    fullcar.simulate(car, man, tire="combined", initial=inis[:2])
    t = _best(lambda: fullcar.simulate(car, man, tire="combined", initial=inis), n=2)
    print(f"batch of 100 x 10 s, combined: {t:.3f} s ({1000 / t:,.0f} vehicle-s per wall-s)")
    t0 = time.perf_counter()
    fullcar.simulate(car, man, tire="combined", method="RK45", duration=2.0)
    t_ivp = time.perf_counter() - t0
    t_rk4 = _best(lambda: fullcar.simulate(car, man, tire="combined", duration=2.0))
    print(f"same 2 s maneuver through solve_ivp(RK45): {t_ivp:.2f} s vs compiled RK4 "
          f"{t_rk4 * 1e3:.2f} ms: ratio {t_ivp / t_rk4:,.0f}x")


if __name__ == "__main__":
    main()
