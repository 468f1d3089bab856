import os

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


def gpu_missing() -> str | None:
    """Why the GPU path cannot run here, or None."""
    try:
        sd.backend.adapter()
    except ValueError as e:
        return str(e)
    return None


def require_gpu():
    """Skip the calling test where no GPU adapter exists, unless SMSDEM_REQUIRE_GPU=1 (CI, with
    Mesa's lavapipe installed) makes that a failure."""
    reason = gpu_missing()
    if reason is not None:
        if os.environ.get("SMSDEM_REQUIRE_GPU") == "1":
            pytest.fail(f"SMSDEM_REQUIRE_GPU=1 but {reason}")
        pytest.skip(reason)


@pytest.fixture(params=["cpu", "gpu"])
def backend(request):
    """Each test taking it runs on both backends ("gpu" on any adapter, lavapipe included)."""
    if request.param == "gpu":
        require_gpu()
    return request.param


def lattice_block(cols=30, rows=12, radius=R, jitter=0.0, seed=0):
    """A hexagonal lattice block; with `jitter` the radii shrink randomly by up to that fraction."""
    x = sd.hexagonal_lattice(cols, rows, radius)
    r = radius * (1.0 - jitter * np.random.default_rng(seed).random(len(x)))
    return x, r


def assert_plain(value, where="summary"):
    """`value` holds only what json writes as it is read back: dicts, lists, str, bool, None and
    Python ints and finite floats (no numpy scalars, whose repr is np.float64(...), and no NaN,
    which json writes as a token other JSON readers refuse)."""
    if isinstance(value, dict):
        for k, v in value.items():
            assert_plain(v, f"{where}[{k!r}]")
    elif isinstance(value, list):
        for k, v in enumerate(value):
            assert_plain(v, f"{where}[{k}]")
    else:
        assert type(value) in (str, bool, int, float, type(None)), f"{where}: {type(value).__name__} {value!r}"
        assert not isinstance(value, float) or np.isfinite(value), f"{where}: {value!r}"
