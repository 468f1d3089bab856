"""Where the pore-pressure passes run: the CPU path in the core, or the GPU path (WGSL compute
shaders through wgpu) on an adapter with f64 in shaders. The DEM always runs on the CPU.

- "cpu": the CPU path.
- "gpu": the GPU path on the best adapter found, a software one (Mesa's lavapipe) included;
  ValueError where there is none.
- "auto": the GPU path on a hardware adapter, else the CPU with one warning per process. A
  software adapter runs on the same cores as the CPU path and is slower than it, so "auto" does not
  pick it.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import warnings

from . import _core

BACKENDS = ("auto", "cpu", "gpu")

_warned = False


def check(backend) -> str:
    if backend not in BACKENDS:
        raise ValueError(f'backend: "auto", "cpu" or "gpu", got {backend!r}')
    return backend


def adapter() -> tuple[str, bool]:
    """The adapter the GPU path would use and whether it is a software device; ValueError says why
    there is none."""
    # Mesa's implicit device-select layer orders the devices for a display, and looking for one
    # prints "XDG_RUNTIME_DIR is invalid" twice on a machine without (every case of a sweep did).
    # smsdem ranks the adapters itself (a hardware GPU first), so the layer has nothing to do; the
    # Vulkan loader skips it under NODEVICE_SELECT=1, read when the process's one instance is made.
    os.environ.setdefault("NODEVICE_SELECT", "1")
    return _core.gpu_adapter()


def resolve(backend: str, wet: bool) -> bool:
    """Whether a simulation asking for `backend` runs its fluid passes on the GPU; raises
    ValueError for "gpu" where there is no adapter, and warns once for "auto" falling back to the
    CPU. A dry simulation has no fluid passes: False whatever is asked."""
    global _warned
    if check(backend) == "cpu" or not wet:
        return False
    try:
        name, software = adapter()
    except ValueError as e:
        if backend == "gpu":
            raise ValueError(f'backend: "gpu" was asked for, but {e}') from None
        reason = str(e)
    else:
        if backend == "gpu" or not software:
            return True
        reason = f'the only GPU adapter, {name}, is a software device, slower than the CPU path (backend="gpu" uses it)'
    if not _warned:
        warnings.warn(f'backend "auto": the pore-pressure passes run on the CPU: {reason}', RuntimeWarning,
                      stacklevel=callers_level())
        _warned = True
    return False


def callers_level() -> int:
    """The warnings stack level of the first frame outside this package and outside dataclasses
    (their module and the __init__ it generates, of file "<string>"): the user's line, also where
    the warning is raised in a dataclass's __post_init__ by dataclasses.replace."""
    package = os.path.dirname(os.path.abspath(__file__))
    frame, level = sys._getframe(1), 1
    while frame is not None and _not_the_callers(frame.f_code, package):
        frame, level = frame.f_back, level + 1
    return level


def _not_the_callers(code, package: str) -> bool:
    generated = code.co_filename == "<string>" and code.co_name == "__init__"
    return generated or os.path.abspath(code.co_filename).startswith(package + os.sep) or \
        os.path.abspath(code.co_filename) == os.path.abspath(dataclasses.__file__)
