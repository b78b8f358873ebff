from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

SLOW = {"test_lanes.py", "test_interrupts.py", "test_compile_once.py", "test_protocol.py",
        "test_docs.py", "test_packaging.py", "test_reproduce.py", "test_fuzz.py", "test_batch.py",
        "test_fmvss126.py", "test_esc_production.py", "test_iso3888.py", "test_cli.py",
        "test_procedure_page.py", "test_fmu.py"}
"""Test modules of more than about 5 s each on 2 cores (measured with --durations=0); every
other test is marked ``quick``: ``pytest -m quick`` (``make quick``) runs them in under a
minute on a warm compiled cache."""


def pytest_collection_modifyitems(config, items):
    for item in items:
        if Path(str(item.fspath)).name not in SLOW:
            item.add_marker(pytest.mark.quick)


@pytest.fixture(scope="session")
def neutral():
    import fullcar

    return fullcar.vehicle("neutral")


@pytest.fixture(scope="session")
def oversteer():
    import fullcar

    return fullcar.vehicle("oversteer")
