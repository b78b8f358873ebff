"""The preset tables of docs/procedures.md and the README: FMVSS 126 on every preset with no
control, the thesis's ESC law (`esc-smc`) and the production ESC (`esc`); ISO 3888-2 and ISO 4138
on the realistic presets, passive and with the production ESC (combined-slip tires); ISO 3888-1
and -2 on every preset with the point-mass bound, and the ISO 3888 driver sensitivity.
Run: python tools/procedure_table.py [fmvss126] [iso] [lanes] [drivers] (a few minutes on 2
cores)."""

from __future__ import annotations

import math
import sys

import fullcar
from fullcar.params import PRESETS
from fullcar.params import REALISTIC_PRESETS
from fullcar.procedures import fmvss126
from fullcar.procedures import iso3888
from fullcar.procedures import iso4138


def fmvss_rows() -> None:
    print("| preset | control | A [deg] | worst r(1.00) / r(1.75) of judged runs | smallest "
          "Y(1.07 s) [m] | runs not judged / all | first such run | verdict |")
    print("|---|---|---|---|---|---|---|---|")
    for name in PRESETS:
        car = fullcar.vehicle(name)
        for control in (None, "esc-smc", "esc"):
            v = fmvss126(car, control=control)
            rows = v["swd"]
            bad = [r for r in rows if "event" in r]
            disp = [abs(r["lateral_displacement_m"]) for r in rows
                    if "event" not in r and r["responsiveness_applies"]]
            first = (f"{bad[0]['event'].split(':')[1].split('(')[0].strip()} at "
                     f"{bad[0]['amplitude_deg']:.0f} deg") if bad else "-"
            print(f"| {name} | {control or 'none'} | {v['A_deg']:.1f} | "
                  f"{v['worst_ratio_cos_1_00']:.3f} / {v['worst_ratio_cos_1_75']:.3f} | "
                  f"{min(disp) if disp else math.nan:.2f} | {len(bad)} / {len(rows)} | {first} "
                  f"| {'pass' if v['pass'] else 'fail'} |", flush=True)


def iso_rows() -> None:
    print("| preset | control | ISO 3888-2 highest speed [km/h] | ISO 4138 understeer gradient "
          "[deg/g] | a_y,max [m/s^2] |")
    print("|---|---|---|---|---|")
    for name in REALISTIC_PRESETS:
        car = fullcar.vehicle(name)
        for control in (None, "esc"):
            lc = iso3888(car, part=2, control=control)
            ss = iso4138(car, control=control)
            print(f"| {name} | {control or 'none'} | {_lane(lc)} | "
                  f"{ss['understeer_gradient_deg_per_g']:.2f} | {ss['ay_max_mps2']:.2f} |",
                  flush=True)


def _lane(v) -> str:
    best = v["highest_speed_kph"]
    below = [r for r in v["runs"] if not r["pass"] and best is not None
             and r["speed_kph"] < best]
    mark = f" ({len(below)} failure(s) below)" if below else ""
    return ("none" if best is None else
            f"{best:.1f} ({100 * v['fraction_of_bound']:.0f} %){mark}")


def lane_rows() -> None:
    print("| preset | ISO 3888-2 bound [km/h] | -2 passive | -2 ESC | ISO 3888-1 bound [km/h] "
          "| -1 passive | -1 ESC |")
    print("|---|---|---|---|---|---|---|")
    for name in PRESETS:
        car = fullcar.vehicle(name)
        cells = []
        for part in (2, 1):
            runs = [iso3888(car, part=part, control=c) for c in (None, "esc")]
            cells += [f"{runs[0]['point_mass_bound_kph']:.1f}"] + [_lane(v) for v in runs]
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


def driver_rows() -> None:
    """The corridor driver with each of its choices undone in turn (an ablation), the earlier
    drivers, on the sedan."""
    import dataclasses

    from fullcar.control import PreviewDriver
    from fullcar.control import SpeedControl
    from fullcar.procedures.iso3888 import APPROACH
    from fullcar.procedures.iso3888_drivers import corridor_driver

    def variant(**changes):
        def make(path, part):
            return dataclasses.replace(corridor_driver(path, part), **changes)
        return make

    def macadam(path, part):  # the corridor driver before these options
        return PreviewDriver(path=path, preview=0.2, points=10, max_swa_rate_deg_s=1000.0,
                             speed=SpeedControl(release_station=APPROACH if part == 2
                                                else None))

    drivers = [("corridor (default)", "corridor"),
               ("constant steer over the window", variant(steer_profile="constant")),
               ("linear model", variant(model="linear")),
               ("c.g. steered", variant(reference_point=0.0)),
               ("no front slip limit", variant(front_slip_limit=None)),
               ("preview 0.4 s", variant(preview=0.4)),
               ("preview 0.8 s", variant(preview=0.8)),
               ("+ 0.05 s steering lag", variant(lag=0.05)),
               ("the previous corridor driver (MacAdam 0.2 s, linear, constant steer)",
                macadam),
               ("centreline (0.2: MacAdam 0.6 s on the centre line)", "centreline")]
    print("| driver | sedan -2 passive | sedan -2 ESC | sedan -1 passive | sedan -1 ESC |")
    print("|---|---|---|---|---|")
    car = fullcar.vehicle("sedan")
    for label, drv in drivers:
        cells = [_lane(iso3888(car, part=part, control=c, driver=drv))
                 for part in (2, 1) for c in (None, "esc")]
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    what = sys.argv[1:] or ["fmvss126", "iso", "lanes", "drivers"]
    if "fmvss126" in what:
        fmvss_rows()
    if "iso" in what:
        iso_rows()
    if "lanes" in what:
        lane_rows()
    if "drivers" in what:
        driver_rows()
