"""The deterministic preview's passes (:class:`fullcar.control.DeterministicPreview`): the
settings, a preliminary pass at a coarser sample, and its accuracy against the method's own."""

import numpy as np
import pytest

import fullcar
from fullcar.control import ESC
from fullcar.control import ConstrainedAMC
from fullcar.control import DeterministicPreview
from fullcar.errors import InputError
from fullcar.layouts import signals as S
from fullcar.layouts.control import Z_PHI
from fullcar.layouts.control import Z_THETA
from fullcar.maneuvers import library

DT = 0.005


@pytest.mark.parametrize("kw,match", [
    ({"iterations": 1.5}, r"iterations = 1.5 must be an integer"),
    ({"iterations": 0}, r"'iterations' = 0"),
    ({"tolerance": 1.0}, r"'tolerance' = 1"),
    ({"preliminary_sample_s": -0.01}, r"'preliminary_sample_s' = -0.01"),
    ({"preliminary_sample_s": 0.06}, r"'preliminary_sample_s' = 0.06.*0.05"),
])
def test_bad_settings_name_the_field(kw, match):
    with pytest.raises(InputError, match=match):
        DeterministicPreview(**kw)


def test_a_sample_that_is_no_multiple_of_dt_is_refused_before_running(oversteer, monkeypatch):
    from fullcar.sim import runner

    monkeypatch.setattr(runner, "_pass", lambda *a: pytest.fail("a pass ran"))
    amc = ConstrainedAMC(oversteer, preview=DeterministicPreview(preliminary_sample_s=0.012))
    with pytest.raises(InputError, match=r"preliminary_sample_s = 0.012 s must be a whole "
                                         r"multiple of the run's dt = 0.005 s"):
        fullcar.simulate(oversteer, library.get("integrated"), control=amc)


def _tables_from(pass_result, amc, k, n):
    """The preview tables (n, N_Z) of an independent construction: the moments and lateral
    acceleration of ``pass_result`` (a run with the held preview, one row per ``k`` run
    samples) in the signal layout, through the AMC's table builder (tested against NumPy in
    test_amc.py)."""
    nrec = pass_result["time"].size
    out = np.zeros((1, nrec, S.N_SIG))
    for name in ("roll_moment", "pitch_moment", "ay"):
        out[0, :, S.INDEX[name]] = pass_result[name]
    nvalid = np.array([(nrec - 1) * k + 1.0])  # every sample valid (the run is ok)
    return amc.preview_tables(out, nvalid, [0], dt=DT, dec=k, road_velocity=np.zeros((n, 4)))[0]


@pytest.mark.parametrize("k", [1, 2, 4])
def test_the_preliminary_pass_is_the_held_preview_run_at_its_sample(oversteer, k):
    """With a preliminary pass at k run samples, the run's desired attitude is the table built
    from a run of the same car and controllers at k dt holding the preview (the preliminary
    pass by definition), read at the run's samples."""
    man = library.get("integrated").with_duration(4.0)
    amc = ConstrainedAMC(oversteer, preview=DeterministicPreview(preliminary_sample_s=k * DT))
    run = fullcar.simulate(oversteer, man, tire="combined", dt=DT, control=[ESC(oversteer), amc])
    hold = ConstrainedAMC(oversteer, preview="hold")
    first = fullcar.simulate(oversteer, man, tire="combined", dt=k * DT,
                             control=[ESC(oversteer), hold])
    assert run.ok and first.ok and run.meta["preview_passes"] == 2
    Z = _tables_from(first, amc, k, run["time"].size)
    np.testing.assert_allclose(run["roll_ref"], Z[:, Z_PHI], rtol=0, atol=1e-12)
    np.testing.assert_allclose(run["pitch_ref"], Z[:, Z_THETA], rtol=0, atol=1e-12)
    assert np.abs(Z[:, Z_PHI]).max() > 0.01  # a maneuver that rolls


def test_a_10_ms_preliminary_pass_errs_less_than_the_preview_itself(oversteer):
    """The coarse preliminary pass (10 ms) differs from the exact one (5 ms) in the previewed
    moments by less than the exact one differs from the run it previews (the deterministic
    preview's own error: its preliminary pass holds the preview, the run does not)."""
    man = library.get("integrated")

    def run(preview, dt=DT):
        amc = ConstrainedAMC(oversteer, preview=preview)
        return fullcar.simulate(oversteer, man, tire="combined", dt=dt,
                                control=[ESC(oversteer), amc])

    exact, final, coarse = run("hold"), run("deterministic"), run("hold", 2 * DT)
    for name in ("roll_moment", "pitch_moment"):
        ref = exact[name]
        approx = np.interp(exact["time"], coarse["time"], coarse[name])
        own = np.sqrt(np.mean((final[name] - ref) ** 2))
        err = np.sqrt(np.mean((approx - ref) ** 2))
        assert err < own, name


def test_the_setting_is_stated_with_the_result(oversteer):
    amc = ConstrainedAMC(oversteer, preview=DeterministicPreview(preliminary_sample_s=0.01))
    assert "preliminary one at 10 ms" in amc.describe()
    assert "preliminary" not in ConstrainedAMC(oversteer).describe()
    r = fullcar.simulate(oversteer, library.get("integrated").with_duration(1.0),
                         control=[ESC(oversteer), amc])
    assert "preliminary one at 10 ms" in r.meta["control"]
