import pytest

from optim import TAGUCHI_RUN1, get_preset


@pytest.fixture(scope="session")
def calibrated():
    return get_preset("study-calibrated")


@pytest.fixture(scope="session")
def literature():
    return get_preset("literature")


@pytest.fixture(scope="session")
def run1_params(calibrated):
    return TAGUCHI_RUN1.parameters(calibrated)
