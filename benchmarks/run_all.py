"""Speed benchmarks (not tests): `make bench`. Prints every figure of docs/performance.md for
this machine. Takes a few minutes on 2 cores."""

from __future__ import annotations

import math
import os
import resource
import subprocess
import sys
import tempfile
import time

import numba
import numpy as np

import fullcar
from fullcar import maneuvers as M
from fullcar.analysis import stability_map
from fullcar.control import AMC
from fullcar.control import ESC


def best(fn, n=5):
    b = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        fn()
        b = min(b, time.perf_counter() - t)
    return b


def line(label, value):
    print(f"  {label:<62s} {value}")


def grid_initials(n=41):
    """The 41 x 41 phase-plane grid of the stability maps: +-100 deg/s x +-8 m/s."""
    return [{"yaw_rate": float(r), "lateral_velocity": float(v)}
            for r in np.radians(np.linspace(-100, 100, n)) for v in np.linspace(-8, 8, n)]


def esc_amc(car, preview):
    return [ESC(car), AMC(car, preview=preview)]


def tire_lanes():
    """The four corners' tires as the vehicle evaluates them (one SIMD lane loop) against the
    same per-element functions called corner by corner through the scalar dispatch."""
    from numba import njit

    from fullcar.layouts import plant as LP
    from fullcar.models.corner import corner_tires
    from fullcar.tires.kernels import TIRE_COMBINED
    from fullcar.tires.kernels import TIRE_PACEJKA
    from fullcar.tires.kernels import tire_forces_slope
    from fullcar.tires.models import load_pacejka_coefficients

    @njit
    def lanes(n, code, aux, p, tc):
        acc = 0.0
        for _ in range(n):
            aux[LP.A_PHIX] += 1e-12
            corner_tires(code, 4, aux, p, tc, True)
            acc += aux[LP.A_FX]
        return acc

    @njit
    def scalar(n, code, aux, tc):
        acc = 0.0
        for _ in range(n):
            aux[LP.A_PHIX] += 1e-12
            for i in range(4):
                fx, fy, d = tire_forces_slope(code, aux[LP.A_FZ + i], 4000.0,
                                              (aux[LP.A_KAPPA + i], aux[LP.A_ALPHA + i],
                                               aux[LP.A_PHIX + i], aux[LP.A_PHIY + i]),
                                              aux[LP.A_MU + i], 0.0, 1.0, 1.0, tc, True)
                aux[LP.A_FX + i] = fx
                aux[LP.A_FY + i] = fy
                aux[LP.A_DFX + i] = d
            acc += aux[LP.A_FX]
        return acc

    tc = load_pacejka_coefficients()
    rng = np.random.default_rng(0)
    print("\n1b. the four tires of one evaluation: SIMD lane loop vs the same functions corner by "
          "corner")
    for code, label in ((TIRE_COMBINED, "combined"), (TIRE_PACEJKA, "pure slip")):
        aux = np.zeros(LP.N_AUX)
        for i in range(4):
            aux[LP.A_FZ + i] = rng.uniform(2000, 6000)
            aux[LP.A_KAPPA + i] = aux[LP.A_PHIX + i] = rng.normal(0, 0.05)
            aux[LP.A_ALPHA + i] = rng.normal(0, 0.05)
            aux[LP.A_PHIY + i] = math.tan(aux[LP.A_ALPHA + i])
            aux[LP.A_MU + i] = 1.0
        n = 500_000
        lanes(10, code, aux, np.zeros(200), tc)
        scalar(10, code, aux, tc)
        t_l = best(lambda n=n, code=code, aux=aux: lanes(n, code, aux, np.zeros(200), tc),
                   n=3) / n
        t_s = best(lambda n=n, code=code, aux=aux: scalar(n, code, aux, tc), n=3) / n
        line(f"Pacejka '89 {label}: lane loop / corner by corner (scalar vmath)",
             f"{t_l * 1e9:6.0f} / {t_s * 1e9:4.0f} ns per 4 tires  (x{t_s / t_l:.1f})")


def preview_passes(car, man) -> None:
    """The deterministic preview (its preliminary pass at the run's sample, 10 ms, 20 ms)
    against a one-pass run (the held preview), per simulated second, interleaved."""
    from fullcar.control import ConstrainedAMC
    from fullcar.control import DeterministicPreview

    inis = [{"yaw_rate": w} for w in np.linspace(-0.3, 0.3, 400)]
    cases = [("one pass (hold)", "hold")] + [
        (f"deterministic, preliminary {lab}", DeterministicPreview(preliminary_sample_s=s))
        for lab, s in (("at dt", 0.0), ("10 ms", 0.01), ("20 ms", 0.02))]
    cost = {lab: float("inf") for lab, _ in cases}
    for _ in range(2):
        for lab, p in cases:
            t0 = time.perf_counter()
            res = fullcar.simulate(car, man, tire="combined", initial=inis, log="metrics",
                                   control=[ESC(car), ConstrainedAMC(car, preview=p)])
            t = time.perf_counter() - t0
            cost[lab] = min(cost[lab], t / sum(r.metrics["final_time"] for r in res))
    base = cost[cases[0][0]]
    for lab, _ in cases:
        line(f"ESC+AMC 400 runs, {lab}", f"{cost[lab] * 1e3:8.3f} ms per vehicle-s  "
             f"x{cost[lab] / base:.2f} the one-pass run")


def user_controllers(car, man) -> None:
    """Users' controllers (examples/) against the built-in ESC: the same batch of 10 s runs,
    the compiled ones at 1,681 runs, the Python one at 100 (it returns to Python per sample)."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                    "examples"))
    from esc_user import ESCUser
    from esc_user import esc_user_compiled
    from pid_yaw import PIDYaw
    from pid_yaw_compiled import pid_yaw_compiled

    print("\n2b. users' controllers (examples/; combined tires, 10 s, metrics only, same batch)")
    for nb in (1681, 100):
        inis = [{"yaw_rate": w} for w in np.linspace(-0.3, 0.3, nb)]
        cases = (("built-in ESC (control='esc')", "esc"),
                 ("compiled PID yaw (pid_yaw_compiled)", pid_yaw_compiled()),
                 ("the ESC on the protocol, compiled", esc_user_compiled(car)))
        if nb == 100:
            cases += (("Python PID yaw (PIDYaw, dt 10 ms)", PIDYaw()),
                      ("Python PID yaw (PIDYaw, every 5 ms sample)", PIDYaw(dt=0.005)),
                      ("the ESC on the protocol, Python", ESCUser(car)))
        base = None
        for label, ctrl in cases:
            fullcar.simulate(car, man, tire="combined", control=ctrl, initial=inis[:2],
                             log="metrics")  # compile
            t0 = time.perf_counter()
            res = fullcar.simulate(car, man, tire="combined", control=ctrl, initial=inis,
                                   log="metrics")
            t = time.perf_counter() - t0
            sim = sum(r.metrics["final_time"] for r in res)
            base = base or sim / t
            line(f"{label}: {nb} runs", f"{t:8.3f} s  {sim / t:8,.0f} vehicle-s/s  "
                 f"({sim / t / base * 100:5.1f} % of the built-in ESC; "
                 f"{t / nb / 2000 * 1e6:.1f} us wall per run-sample)")


def main() -> None:
    print(f"fullcar {fullcar.__version__} benchmarks: {os.cpu_count()} cores, numba "
          f"{numba.__version__}, threads {numba.get_num_threads()}")
    car = fullcar.vehicle("oversteer")
    man = M.sine_steer(speed_kph=80, amplitude_deg=2, frequency_hz=0.5, duration=10.0)

    print("\n1. one 10 s maneuver (sine steer 2 deg 0.5 Hz, 80 km/h, dt 5 ms, 0.3 s preview, "
          "warm, full log)")
    cases = []
    for tire in ("linear", "pacejka", "combined", "mf:bnp1987_mf61"):
        for ctrl in (None, "esc", "esc-smc", "esc-cv", "esc-tv", "amc", "esc+amc"):
            if tire != "combined" and ctrl not in (None, "esc+amc"):
                continue
            cases.append((tire, ctrl, ctrl or "none"))
    for preview in ("rate", "hold"):
        cases.append(("combined", esc_amc(car, preview), f"esc+amc, {preview} preview"))
    for tire, ctrl, label in cases:
        r = fullcar.simulate(car, man, tire=tire, control=ctrl)
        t = best(lambda tire=tire, ctrl=ctrl: fullcar.simulate(car, man, tire=tire,
                                                              control=ctrl), n=9)
        passes = r.meta.get("preview_passes")
        extra = f", {passes} passes" if passes else ""
        line(f"14-DOF, {tire}, control {label}{extra}",
             f"{t * 1e3:8.2f} ms  (real-time x{10 / t:,.0f})")
    for tire, label in (("combined", "Pacejka '89 combined"),
                        ("mf:bnp1987_mf61", "Magic Formula 6.1 (.tir)")):
        r = fullcar.simulate(car, man, tire=tire, substeps=4)
        nsteps = (r.time.size - 1) * 4
        t = best(lambda tire=tire: fullcar.simulate(car, man, tire=tire, substeps=4,
                                                    log="metrics"))
        line(f"us per RK4 step ({label}, no controller, metrics only)",
             f"{t / nsteps * 1e6:8.2f} us")

    tire_lanes()

    print("\n1c. per-component cost of a sample (compiled loops over each piece, mid-maneuver "
          "states)")
    from components import components

    components(line)

    print("\n2. batch scaling (combined tires, 10 s, metrics only)")
    for label, ctrl in (("ESC", "esc"), ("ESC+AMC deterministic", "esc+amc"),
                        ("ESC+AMC rate preview", esc_amc(car, "rate"))):
        for nb in (1, 100, 1681, 10000):
            if nb == 10000 and label != "ESC":
                continue
            inis = [{"yaw_rate": w} for w in np.linspace(-0.3, 0.3, nb)]
            t = float("inf")
            for _ in range(3 if nb <= 100 else 1):
                t0 = time.perf_counter()
                res = fullcar.simulate(car, man, tire="combined", control=ctrl, initial=inis,
                                       log="metrics")
                t = min(t, time.perf_counter() - t0)
            sim = sum(r.metrics["final_time"] for r in res)
            line(f"{label}: {nb:6d} runs", f"{t:8.3f} s  {sim / t:10,.0f} vehicle-s/s  "
                 f"({t / nb * 1e3:.2f} ms per run; {sim / nb:.1f} s simulated per run)")
    inis = [{"yaw_rate": w} for w in np.linspace(-0.3, 0.3, 400)]
    for label, ctrl in (("ESC", "esc"), ("ESC+AMC rate", esc_amc(car, "rate"))):
        times = {}
        for nt in (1, 2):
            if nt > numba.config.NUMBA_NUM_THREADS:
                continue
            numba.set_num_threads(nt)
            times[nt] = best(lambda ctrl=ctrl: fullcar.simulate(
                car, man, tire="combined", control=ctrl, initial=inis, log="metrics"), n=2)
            line(f"{label}: 400 runs with {nt} thread(s)", f"{times[nt]:8.3f} s")
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        if 2 in times:
            line(f"{label}: parallel efficiency 1 -> 2 threads",
                 f"{times[1] / (2 * times[2]) * 100:7.1f} %")
    preview_passes(car, man)
    user_controllers(car, man)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    line("peak resident memory so far (incl. 10,000-run metrics batch)", f"{rss:8.0f} MB")

    print("\n3. 41 x 41 phase-plane grid at 50 km/h (+-100 deg/s x +-8 m/s, combined tires, "
          "ESC+AMC)")
    grid = grid_initials()
    for dur in (2.5, 10.0):
        straight = M.straight(speed_kph=50, duration=dur)
        for label, ctrl in (("deterministic", "esc+amc"), ("rate", esc_amc(car, "rate"))):
            t0 = time.perf_counter()
            res = fullcar.simulate(car, straight, tire="combined", control=ctrl, initial=grid,
                                   log="metrics")
            t = time.perf_counter() - t0
            simulated = sum(r.metrics["final_time"] for r in res)
            line(f"1,681 runs x {dur:g} s, {label} preview",
                 f"{t:8.2f} s  ({simulated / t:,.0f} vehicle-s/s simulated; "
                 f"{simulated / (1681 * dur) * 100:.0f} % of the runs' time before events)")
    print("   stability maps (fullcar.analysis.stability_map, 2.5 s criterion, Pacejka tires)")
    for ctrl in (None, "esc+amc"):
        t0 = time.perf_counter()
        sm = stability_map(car, control=ctrl, grid=(41, 41))
        t = time.perf_counter() - t0
        line(f"control {ctrl or 'none'}: {100 * sm.stable_fraction:.0f} % stable",
             f"{t:8.2f} s  ({1681 * 2.5 / t:,.0f} vehicle-s/s)")

    print("\n4. solve_ivp on the same right-hand side (2 s of the maneuver, combined)")
    short = man.with_duration(2.0)
    t_ivp = best(lambda: fullcar.simulate(car, short, tire="combined", method="RK45"), n=1)
    t_rk4 = best(lambda: fullcar.simulate(car, short, tire="combined"))
    line("solve_ivp RK45 (rtol 1e-9)", f"{t_ivp:8.3f} s")
    line("compiled RK4", f"{t_rk4 * 1e3:8.2f} ms  (ratio {t_ivp / t_rk4:,.0f}x)")

    print("\n4b. FMVSS 126 (6 SIS runs with the speed learnt, both SWD series; target <= 10 s)")
    from fullcar.procedures import fmvss126

    for preset, ctrl in (("oversteer", None), ("oversteer", "esc"), ("sedan", None),
                         ("sedan", "esc"), ("neutral", "esc")):
        v = fmvss126(fullcar.vehicle(preset), control=ctrl)  # warm the code paths
        t0 = time.perf_counter()
        v = fmvss126(fullcar.vehicle(preset), control=ctrl)
        line(f"{preset}, control {ctrl or 'none'}: {len(v['swd'])} SWD runs",
             f"{time.perf_counter() - t0:8.2f} s")
    from fullcar.procedures import iso3888

    for ctrl in (None, "esc"):
        v = iso3888(fullcar.vehicle("oversteer"), part=2, control=ctrl)
        t0 = time.perf_counter()
        v = iso3888(fullcar.vehicle("oversteer"), part=2, control=ctrl)
        line(f"ISO 3888-2 speed search, oversteer, control {ctrl or 'none'}: "
             f"{len(v['runs'])} runs", f"{time.perf_counter() - t0:8.2f} s")

    print("\n4c. sweeps (ESC, 10 s runs, metrics only): local batch engine vs a 2-worker "
          "LocalCluster; target: the cluster within 15 % on one machine")
    try:
        from distributed import Client
        from distributed import LocalCluster
    except ImportError:
        line("dask.distributed not installed", "skipped")
    else:
        from fullcar.analysis import sweep

        for n in (1681, 10000):
            side = int(round(n ** 0.5))
            grid = {"initial.yaw_rate": list(np.linspace(-0.3, 0.3, side)),
                    "initial.lateral_velocity": list(np.linspace(-2, 2, n // side))}
            t0 = time.perf_counter()
            a = sweep(car, man, grid=grid, control="esc", chunk_size=512, progress=False)
            t_local = time.perf_counter() - t0
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cl, Client(cl) as c:
                sweep(car, man.with_duration(1.0), grid={"initial.yaw_rate": [0.0, 0.1]},
                      control="esc", client=c, progress=False)  # warm the workers
                t0 = time.perf_counter()
                b = sweep(car, man, grid=grid, control="esc", chunk_size=512, client=c,
                          progress=False)
                t_cl = time.perf_counter() - t0
            sim = float(a["final_time"].sum())
            line(f"sweep {len(a):6d} runs, local batch engine",
                 f"{t_local:8.2f} s  {sim / t_local:10,.0f} vehicle-s/s")
            line(f"sweep {len(b):6d} runs, LocalCluster 2 workers x 1 thread",
                 f"{t_cl:8.2f} s  {sim / t_cl:10,.0f} vehicle-s/s  "
                 f"({(t_cl / t_local - 1) * 100:+.0f} % vs local; same table: {a.equals(b)})")

    print("\n5. start-up")
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d)
        code = ("import time; t=time.perf_counter(); import fullcar; "
                "m=fullcar.maneuvers.get('integrated'); "
                "fullcar.simulate(fullcar.vehicle('oversteer'), m, control='esc+amc', "
                "tire='combined'); print(time.perf_counter()-t)")
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                             text=True, check=True)
        line("cold start: import + compile + first ESC+AMC run (empty cache)",
             f"{float(out.stdout):8.1f} s")
    with tempfile.TemporaryDirectory() as d:
        cmd = [sys.executable, "-m", "fullcar.cli", "run", "--maneuver", "s-turn", "--control",
               "esc", "--out", d, "--force"]
        subprocess.run(cmd, capture_output=True, check=True)
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        line("warm `fullcar run` (process start to files written)",
             f"{time.perf_counter() - t0:8.2f} s")
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "fullcar.cli", "--help"], capture_output=True,
                   check=True)
    line("`fullcar --help`", f"{time.perf_counter() - t0:8.2f} s")
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "fullcar.cli", "reproduce", "--out", d,
                        "--force"], capture_output=True, check=False)
        line("warm `fullcar reproduce` (all experiments, figures, report)",
             f"{time.perf_counter() - t0:8.1f} s")


if __name__ == "__main__":
    main()
