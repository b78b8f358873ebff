"""The reproduction's configurations: the grid covers every combination, each row runs the
controllers it names, and verdict sentences quote only measured flips."""

from fullcar.control import AMC
from fullcar.control import ESC
from fullcar.report.configs import DIMS
from fullcar.report.configs import FLIPS
from fullcar.report.configs import GRID
from fullcar.report.configs import MAIN
from fullcar.report.configs import THESIS
from fullcar.report.configs import Config
from fullcar.report.configs import Robustness
from fullcar.report.configs import configs_for
from fullcar.report.configs import dims_of
from fullcar.report.configs import verdict


def test_grid_is_every_combination_and_rows_are_distinct():
    esc_dims = ("tire", "reference", "slip")
    assert {c.key(esc_dims) for c in GRID} == {(t, r, s) for t in ("pacejka", "combined")
                                               for r in ("thesis", "plant")
                                               for s in (False, True)}
    rows = configs_for(esc_dims)
    assert rows[0] == MAIN and len(rows) == 8
    full = configs_for(DIMS)
    assert len(full) == 10 and THESIS in full and FLIPS["amc"] in full
    assert len({c.key() for c in full}) == 10
    assert {c.key(("tire", "amc")) for c in configs_for(("tire", "amc"))} == {
        (t, a) for t in ("pacejka", "combined") for a in ("checked", "centripetal")}
    assert MAIN == Config("combined", "plant", True, "checked")
    assert dims_of("passive") == ("tire",) and dims_of("amc") == ("tire", "amc")
    assert dims_of("esc-tv") == esc_dims and dims_of("esc+amc") == DIMS


def test_controllers_follow_the_configuration(oversteer):
    cfg = Config("pacejka", "thesis", False, "centripetal")
    esc, amc = cfg.controllers(oversteer, "esc-cv+amc")
    assert isinstance(esc, ESC) and isinstance(amc, AMC)
    assert esc.variant == "constant" and esc.reference == "thesis"
    assert esc.gains.slip_control == 0.0 and amc.moment_estimate == "centripetal"
    (tv,) = MAIN.controllers(oversteer, "esc-tv")
    assert tv.variant == "tv" and tv.reference == "plant" and tv.gains.slip_control == 1.0
    assert MAIN.controllers(oversteer, "passive") is None


def test_ablation_sentences_quote_only_flips_that_change_a_part():
    rob = Robustness("claim", ("tire", "reference", "slip"))
    rob.add(MAIN, {"A": False, "B": True}, "main numbers")
    rob.add(FLIPS["reference"], {"A": True, "B": True}, "reference numbers")
    rob.add(FLIPS["tire"], {"A": False, "B": True}, "tire numbers")
    rob.add(FLIPS["slip"], {"A": False, "B": False}, "slip numbers")
    text = rob.ablations()
    assert "the thesis's C_alpha instead" in text and "'A' holds: reference numbers" in text
    assert "no slip control instead" in text and "'B' fails: slip numbers" in text
    assert "tire numbers" not in text and "main numbers" not in text
    assert "holds in 1 of the 4 configurations" in text
    assert [(h, f) for _, _, h, f in rob.rows] == [(False, ["A"]), (True, []), (False, ["A"]),
                                                   (False, ["A", "B"])]
    assert "(main)" in rob.rows[0][0] and rob.holds(FLIPS["reference"])
    # no flip changes a part: no causal sentence, only the count
    quiet = Robustness("claim", ("tire", "reference", "slip"))
    for cfg in (MAIN, FLIPS["reference"], FLIPS["tire"]):
        quiet.add(cfg, {"A": True}, "n")
    assert quiet.ablations() == ("The whole claim holds in 3 of the 3 configurations of the "
                                 "robustness table.")


def test_verdict_follows_the_main_configuration_parts():
    assert verdict({"a": True, "b": True}) == "reproduced"
    assert verdict({"a": True, "b": False}) == "partly"
    assert verdict({"a": False}) == "not reproduced"
