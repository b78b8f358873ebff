import matplotlib
import pytest

matplotlib.use("Agg")


@pytest.fixture(scope="session")
def neutral():
    import fullcar

    return fullcar.vehicle("neutral")


@pytest.fixture(scope="session")
def oversteer():
    import fullcar

    return fullcar.vehicle("oversteer")
