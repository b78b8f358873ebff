"""Sections 4.2 (ESC on the S-turn) and 4.4 (ESC + AMC on the 3 deg curve at 80 km/h): figures
in the main configuration, then each claim measured in every configuration of its robustness
table (:mod:`fullcar.report.configs`)."""

from __future__ import annotations

import numpy as np

from ..analysis import integrate
from ..analysis import lr_difference
from ..analysis import rms
from ..analysis import value_at
from ..tires import resolve_tire
from ..units import mps_to_kph
from .common import DEG
from .common import Outcome
from .common import RunCache
from .common import braked_slip
from .common import figures
from .common import judge
from .common import main_runs
from .common import run_trouble
from .common import save_runs
from .common import trouble_text
from .configs import DIMS
from .configs import MAIN

S_TURN_NAMES = ("passive", "esc-cv", "esc-tv", "esc")
"""S-turn runs: the thesis's conventional (constant-speed) ESC of section 4.2 first."""


def _own_reference(runs: RunCache, cfg, name: str, r) -> np.ndarray:
    """The reference yaw rate a run is judged against, rad/s: an ESC's own (logged; the
    constant-speed law evaluates eq. (48) at the initial speed), eq. (48) at the run's speed for
    the passive car."""
    return runs.reference(cfg, r) if name == "passive" else r["yaw_rate_ref"]


def _s_turn_measure(runs: RunCache, cfg, v0: float) -> dict:
    met: dict = {k: {} for k in ("speed_final_kph", "speed_at_5s_kph", "yaw_rate_rms_error_deg_s",
                                 "beta_peak_deg", "braked_slip_peak", "torque_peak_brake_Nm")}
    met["yaw_rate_rms_error_speed_ref_deg_s"] = {}
    for k in S_TURN_NAMES:
        r = runs.get(cfg, k)
        ref = runs.reference(cfg, r)
        met["speed_final_kph"][k] = float(mps_to_kph(r["speed"][-1]))
        met["speed_at_5s_kph"][k] = float(mps_to_kph(value_at(r, "speed", 5.0)))
        met["yaw_rate_rms_error_deg_s"][k] = rms(r["yaw_rate"] - _own_reference(runs, cfg, k,
                                                                                r)) * DEG
        met["yaw_rate_rms_error_speed_ref_deg_s"][k] = rms(r["yaw_rate"] - ref) * DEG
        met["beta_peak_deg"][k] = float(np.abs(r["beta"]).max() * DEG)
        met["braked_slip_peak"][k] = braked_slip(r)
        met["torque_peak_brake_Nm"][k] = float(min(r["torque_cmd_rl"].min(),
                                                   r["torque_cmd_rr"].min()))
    met["speed_loss_5s"] = {k: 1 - met["speed_at_5s_kph"][k] / v0 for k in S_TURN_NAMES}
    return met


def _s_turn_claim(met: dict) -> dict:
    """The claim's parts: the conventional ESC loses about half the speed (40-60 %); the
    torque-vectoring ESC less than 30 % of that; both cut the RMS yaw-rate error below 30 % of
    the passive car's."""
    loss, e = met["speed_loss_5s"], met["yaw_rate_rms_error_deg_s"]
    return {"ESC-CV loses 40-60 % of the speed": 0.4 <= loss["esc-cv"] <= 0.6,
            "ESC-TV loses under 30 % of that": loss["esc-tv"] < 0.3 * loss["esc-cv"],
            "ESC-CV and ESC-TV track (RMS yaw-rate error under 30 % of passive)":
                e["esc-cv"] < 0.3 * e["passive"] and e["esc-tv"] < 0.3 * e["passive"]}


def _s_turn_text(met: dict) -> str:
    loss, e = met["speed_loss_5s"], met["yaw_rate_rms_error_deg_s"]
    es = met["yaw_rate_rms_error_speed_ref_deg_s"]
    return (f"speed loss in 5 s ESC-CV {100 * loss['esc-cv']:.0f} %, ESC-TV "
            f"{100 * loss['esc-tv']:.0f} %; RMS yaw-rate error passive / ESC-CV / ESC-TV "
            f"{e['passive']:.2f} / {e['esc-cv']:.2f} / {e['esc-tv']:.2f} deg/s (ESC-CV "
            f"{es['esc-cv']:.2f} against eq. (48) at the run's speed); braked |kappa| "
            f"peak ESC-CV {met['braked_slip_peak']['esc-cv']:.2f}")


def exp_esc(out, quick: bool) -> Outcome:
    o = Outcome("esc", "4.2 ESC on the S-turn at 50 km/h, 'oversteer' set (Figs. 17-25)",
                "The conventional ESC loses about half the speed within 5 s; the "
                "torque-vectoring ESC loses much less; both track the reference yaw rate.")
    car, m, runs, main = main_runs(out, o, ("oversteer", "s-turn", 5.0), quick, S_TURN_NAMES,
                                   "esc_s_turn")
    o.config = MAIN.describe(car, esc=S_TURN_NAMES[1:])
    o.config["thesis's ESC in 4.2"] = "esc-cv: the conventional (constant-speed) law, eqs. 65-67"
    met = _s_turn_measure(runs, MAIN, m.speed_kph)
    for k, r in main.items():
        ref = _own_reference(runs, MAIN, k, r)
        r.signals["yaw_rate_ref"] = ref
        r.signals["yaw_ref"] = integrate(r.time, ref)  # rad
    plots = [(17, ["steer"]), (18, ["speed"]), (19, ["yaw_rate"]), (20, ["yaw"]),
             (21, ["alpha_rr"]), (22, ["alpha_fr"]), (23, ["torque_cmd_rl"]),
             (24, ["torque_cmd_rr"]), (25, ["tire_defl_fl", "tire_defl_fr"])]
    figures(out, o, "esc", main, plots, "S-turn at 50 km/h, main configuration",
            refs={"yaw_rate": "yaw_rate_ref", "yaw": "yaw_ref"})
    v0 = m.speed_kph
    o.metrics = {"esc_s_turn": met}
    loss, e = met["speed_loss_5s"], met["yaw_rate_rms_error_deg_s"]
    o.table = [
        ("speed loss in 5 s, conventional ESC (ESC-CV)", "about 50 %",
         f"{100 * loss['esc-cv']:.0f} %"),
        ("speed loss in 5 s, ESC-TV", "much less", f"{100 * loss['esc-tv']:.0f} %"),
        ("speed loss in 5 s, variable-speed ESC / passive", "-",
         f"{100 * loss['esc']:.0f} % / {100 * loss['passive']:.0f} %"),
        ("RMS yaw-rate error passive / ESC-CV / ESC-TV [deg/s], each ESC against its own "
         "reference", "ESCs track", " / ".join(f"{e[k]:.2f}" for k in ("passive", "esc-cv",
                                                                        "esc-tv"))),
        ("the same against eq. (48) at the run's speed [deg/s]", "-",
         " / ".join(f"{met['yaw_rate_rms_error_speed_ref_deg_s'][k]:.2f}"
                    for k in ("passive", "esc-cv", "esc-tv"))),
        ("peak brake torque ESC-CV [N m]", "about -1000 at t = 1 s",
         f"{met['torque_peak_brake_Nm']['esc-cv']:.0f}"),
        ("peak sideslip passive / ESC-CV / ESC-TV [deg]", "-",
         " / ".join(f"{met['beta_peak_deg'][k]:.2f}" for k in ("passive", "esc-cv", "esc-tv"))),
        ("peak braked-wheel |kappa| ESC-CV / ESC-TV / ESC", "-",
         " / ".join(f"{met['braked_slip_peak'][k]:.3f}" for k in ("esc-cv", "esc-tv", "esc"))),
    ]
    why = judge(o, ("tire", "reference", "slip"), lambda cfg: _s_turn_measure(runs, cfg, v0),
                _s_turn_claim, _s_turn_text)
    o.reason = (f"Main configuration: {_s_turn_text(met)}. {why}"
                + " The S-turn amplitude (5 deg) is a documented choice (docs/maneuvers.md).")
    o.finish()
    return o


INTEGRATED_NAMES = ("passive", "esc", "amc", "esc+amc")


def _integrated_measure(runs: RunCache, cfg) -> dict:
    met: dict = {k: {} for k in ("beta_rms_deg", "fy_rear_lr_diff_peak_N",
                                 "tire_defl_front_lr_diff_mean_m", "braked_slip_peak",
                                 "trouble")}
    for k in INTEGRATED_NAMES:
        r = runs.get(cfg, k)
        met["beta_rms_deg"][k] = rms(r["beta"]) * DEG
        met["fy_rear_lr_diff_peak_N"][k] = float(np.abs(lr_difference(r, "fy", "rear")).max())
        met["tire_defl_front_lr_diff_mean_m"][k] = float(np.mean(np.abs(
            lr_difference(r, "tire_defl"))))
        met["braked_slip_peak"][k] = braked_slip(r)
        met["trouble"][k] = run_trouble(r)
    return met


def _integrated_claim(met: dict) -> dict:
    """The claim's parts: RMS sideslip passive > ESC > ESC+AMC; the rear lateral-force and
    front tire-deflection left/right differences shrink in the same order."""
    b, f, t = (met[k] for k in ("beta_rms_deg", "fy_rear_lr_diff_peak_N",
                                "tire_defl_front_lr_diff_mean_m"))
    return {"RMS sideslip passive > ESC > ESC+AMC": b["esc+amc"] < b["esc"] < b["passive"],
            "force and deflection differences shrink in that order":
                f["esc+amc"] < f["esc"] < f["passive"] and t["esc+amc"] < t["esc"] < t["passive"]}


def _integrated_text(met: dict) -> str:
    b = met["beta_rms_deg"]
    return (f"RMS sideslip passive / ESC / ESC+AMC {b['passive']:.3f} / {b['esc']:.3f} / "
            f"{b['esc+amc']:.3f} deg (AMC {b['amc']:.3f}); braked |kappa| peak ESC / ESC+AMC "
            f"{met['braked_slip_peak']['esc']:.2f} / {met['braked_slip_peak']['esc+amc']:.2f}"
            + trouble_text(met["trouble"]))


def exp_integrated(out, quick: bool) -> Outcome:
    from ..plotting import bar_metrics

    o = Outcome("integrated", "4.4 ESC + AMC at 80 km/h, 'oversteer' set (Figs. 37-42, eq. 90)",
                "Tire-deflection and rear lateral-force left/right differences shrink from "
                "passive to ESC to ESC+AMC; RMS sideslip ESC+AMC < ESC < passive "
                "(0.0995 / 0.2441 / 1.3701).")
    car, _, runs, main = main_runs(out, o, ("oversteer", "integrated", 3.5), quick,
                                   INTEGRATED_NAMES, "integrated")
    o.config = MAIN.describe(car, esc=("esc",), amc=True)
    for r in main.values():
        r.signals["yaw_rate_ref"] = runs.reference(MAIN, r)
    plots = [(37, ["steer"]), (38, ["tire_defl_fl", "tire_defl_fr"]), (39, ["fz_fl", "fz_fr"]),
             (40, ["fy_rl", "fy_rr"]), (41, ["yaw_rate"]), (42, ["beta"])]
    figures(out, o, "integrated", main, plots, "3 deg curve at 80 km/h, main configuration",
            refs={"yaw_rate": "yaw_rate_ref"})
    met = _integrated_measure(runs, MAIN)
    target = MAIN.esc(car).slip_target(resolve_tire(MAIN.tire))
    met["slip_target"] = target
    o.metrics = {"integrated": met}
    beta, fyr, tdf = (met[k] for k in ("beta_rms_deg", "fy_rear_lr_diff_peak_N",
                                       "tire_defl_front_lr_diff_mean_m"))
    name = "eq90_beta_rms.png"
    bar_metrics(beta, out / name, title="Eq. (90): RMS vehicle sideslip, main configuration",
                ylabel="deg")
    o.figures.append(name)
    keys = ("passive", "esc", "esc+amc")
    o.table = [("RMS sideslip passive / ESC / ESC+AMC (eq. 90)", "1.3701 / 0.2441 / 0.0995",
                " / ".join(f"{beta[k]:.3f} deg" for k in keys)),
               ("RMS sideslip AMC alone", "-", f"{beta['amc']:.3f} deg"),
               ("rear Fy left/right peak difference [N]", "1,700 / 600 / 200",
                " / ".join(f"{fyr[k]:,.0f}" for k in keys)),
               ("front tire-deflection difference, mean [m]", "0.25 / 0.15 / 0.05",
                " / ".join(f"{tdf[k]:.4f}" for k in keys)),
               (f"peak braked-wheel |kappa| ESC / ESC+AMC (target {target:.3f})", "-",
                " / ".join(f"{met['braked_slip_peak'][k]:.3f}" for k in ("esc", "esc+amc"))),
               ("events or spin (|r| > 30 deg/s)", "-",
                ", ".join(f"{k}: {v}" for k, v in met["trouble"].items() if v) or "none")]
    # beyond the thesis: fullcar's production ESC, alone and with the AMC (main configuration)
    prod = {k: runs.get(MAIN, k) for k in ("esc-prod", "esc-prod+amc")}
    save_runs(out, "integrated", prod, o.csvs)
    pb = {k: rms(r["beta"]) * DEG for k, r in prod.items()}
    met["beyond_thesis"] = {
        "beta_rms_deg": pb, "speed_final_kph": {k: float(r["speed"][-1]) * 3.6
                                                for k, r in {**main, **prod}.items()},
        "trouble": {k: run_trouble(r) for k, r in prod.items()},
        "esc": MAIN.esc(car, "production").describe()}
    o.table.append(("beyond the thesis: RMS sideslip, production ESC (fullcar 'esc') / with "
                    "the AMC", "-", f"{pb['esc-prod']:.3f} / {pb['esc-prod+amc']:.3f} deg "
                    f"({pb['esc-prod'] / beta['passive']:.2f} / "
                    f"{pb['esc-prod+amc'] / beta['passive']:.2f} x passive)"))
    why = judge(o, DIMS, lambda cfg: _integrated_measure(runs, cfg), _integrated_claim,
                _integrated_text)
    o.reason = (f"Main configuration: {_integrated_text(met)}. {why}"
                + f" Beyond the thesis, fullcar's production ESC (four-wheel allocation, "
                f"stabilising sideslip term, ABS-style slip control; docs/control.md) gives "
                f"{pb['esc-prod']:.3f} deg alone and {pb['esc-prod+amc']:.3f} deg with the AMC "
                f"(passive {beta['passive']:.3f}).")
    o.reason = (o.reason
                + " The thesis does not state the unit of eq. (90); ours is degrees. Its "
                "tire-deflection differences (0.25 m) are physically implausible for a "
                "200 kN/m tire; ours are a few mm.")
    o.finish()
    return o
