import os

# One BLAS thread per test process, set before numpy loads: the tests' matrices are small (a 96 x 96
# eigenvalue solve), and on this 2-core machine two BLAS threads against another process's made
# such a solve 35x slower (3.7 ms against 129 ms; README, Speed). Results do not depend on it.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest

from rig.model import configurations, params
from rig.model.build import build_article


@pytest.fixture(scope="session")
def prm():
    return params.load()


@pytest.fixture(scope="session")
def configs(prm):
    return configurations.load_all(prm)


@pytest.fixture(scope="session")
def nominal(prm, configs):
    return build_article(prm, configs[0])

