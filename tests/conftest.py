import numpy as np
import pytest

import smsdem as sd

R = 1e-3
DENSITY = 2650.0


@pytest.fixture
def contact():
    return sd.LinearContact(modulus=1e9, stiffness_ratio=1.0, friction=0.5)


@pytest.fixture
def bond():
    return sd.ParallelBond(modulus=5e9, tensile_strength=2e6, cohesion=2e6, stiffness_ratio=1.5)


def lattice_block(cols=30, rows=12, radius=R, jitter=0.0, seed=0):
    """A hexagonal lattice block; with `jitter` the radii shrink randomly by up to that fraction."""
    x = sd.hexagonal_lattice(cols, rows, radius)
    r = radius * (1.0 - jitter * np.random.default_rng(seed).random(len(x)))
    return x, r
