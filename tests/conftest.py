import pytest

from lfd_drake.campaign import curved_reach


@pytest.fixture(scope="session")
def reach():
    return curved_reach
