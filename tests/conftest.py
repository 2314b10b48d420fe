import pytest

from lfd_drake.analysis.campaign import curved_reach


@pytest.fixture(scope="session")
def reach():
    return curved_reach
