"""The GPU path through the Python API: a wet cut gives the CPU's numbers, the backend is chosen
as asked and reported, and where there is no adapter "gpu" is refused before any work while
"auto" runs on the CPU with one warning. (The physics of the GPU path is tested in the core:
rust/core/tests/fluid_physics.rs runs every pore-pressure test on both backends.)"""

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import smsdem as sd

from conftest import require_gpu

AMBIENT = 20e6


@pytest.fixture(scope="module")
def block():
    return sd.Specimen.rectangle(0.024, 0.01, sd.BLACK, seed=3)


def wet_cut(block, backend):
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=AMBIENT, backend=backend)
    return sim, sim.run(distance=0.002)


def test_a_wet_cut_on_the_gpu_gives_the_cpu_numbers(block):
    require_gpu()
    cpu_sim, cpu = wet_cut(block, "cpu")
    gpu_sim, gpu = wet_cut(block, "gpu")
    assert cpu_sim.backend == "cpu" and gpu_sim.backend.startswith("gpu: ")
    assert gpu.run["backend"] == gpu_sim.backend and gpu.summary()["backend"] == gpu_sim.backend
    times = gpu_sim.stage_times
    assert times["fluid_compute"] > 0 and times["fluid_upload"] > 0 and times["fluid_download"] > 0
    # Both paths are f64 and gather in the same order; what rounding differs (fused multiply-adds,
    # sqrt) feeds back through a few thousand DEM steps: relative 1e-9 of the ambient pressure and
    # of the largest force.
    a, b = cpu.snapshots[-1], gpu.snapshots[-1]
    assert np.abs(a.pore_pressure - AMBIENT).max() > 1e5, "the cut must move the pore pressure"
    np.testing.assert_allclose(b.pore_pressure, a.pore_pressure, rtol=0, atol=1e-9 * AMBIENT)
    np.testing.assert_array_equal(b.boundary, a.boundary)
    scale = np.abs(cpu.tool_force).max()
    assert scale > 0, "the tool must touch the rock"
    np.testing.assert_allclose(gpu.tool_force, cpu.tool_force, rtol=0, atol=1e-9 * scale)
    assert len(gpu.cracks) == len(cpu.cracks)


def test_a_checkpoint_of_a_gpu_run_loads_on_the_backend_it_asked_for(block, tmp_path):
    require_gpu()
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=AMBIENT, backend="gpu")
    sim.step(20)
    path = sim.save_checkpoint(tmp_path / "gpu.npz")
    assert sd.Simulation.load_checkpoint(path).backend == sim.backend
    on_cpu = sd.Simulation.load_checkpoint(path, backend="cpu")
    assert on_cpu.backend == "cpu"
    again = sd.Simulation.load_checkpoint(path)
    sim.step(20)
    again.step(20)
    on_cpu.step(20)
    np.testing.assert_array_equal(again.pore_pressure, sim.pore_pressure)
    np.testing.assert_allclose(on_cpu.pore_pressure, sim.pore_pressure, rtol=0, atol=1e-9 * AMBIENT)


def test_auto_takes_a_hardware_gpu_and_otherwise_warns_once(block, monkeypatch):
    monkeypatch.setattr(sd.backend, "_warned", False)
    try:
        name, software = sd.backend.adapter()
    except ValueError:
        name, software = None, True
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        first = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=AMBIENT)
        second = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=AMBIENT)
    fallbacks = [w for w in caught if "run on the CPU" in str(w.message)]
    if software:
        assert first.backend == second.backend == "cpu"
        assert len(fallbacks) == 1, "one warning per process"
    else:
        assert first.backend == f"gpu: {name}" and not fallbacks
    # A dry simulation has no fluid passes: none, and nothing to warn about.
    assert sd.Simulation(block, sd.Cutter.wedge(depth=0.002), backend="gpu").backend == "none"


def test_without_an_adapter_gpu_is_refused_before_any_work_and_auto_runs_on_the_cpu():
    # WGPU_BACKEND=gl leaves wgpu only OpenGL, which has no f64 in shaders: no usable adapter.
    script = """
import warnings, smsdem as sd
block = sd.Specimen.rectangle(0.012, 0.006, sd.BLACK, seed=1)
try:
    sd.Simulation(block, sd.Cutter.wedge(depth=0.001), fluid=sd.SEAWATER, backend="gpu")
except ValueError as e:
    print("refused:", e)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    sim = sd.Simulation(block, sd.Cutter.wedge(depth=0.001), fluid=sd.SEAWATER)
print("auto:", sim.backend, len(caught))
"""
    env = {**os.environ, "WGPU_BACKEND": "gl"}
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True).stdout
    assert 'refused: backend: "gpu" was asked for, but no GPU backend with f64 in shaders is enabled' in out
    assert "auto: cpu 1" in out


def test_a_gpu_fault_mid_run_goes_on_on_the_cpu_with_a_warning(block):
    require_gpu()
    cpu = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=AMBIENT, backend="cpu")
    gpu = sd.Simulation(block, sd.Cutter.wedge(depth=0.002), fluid=sd.SEAWATER, ambient_pressure=AMBIENT, backend="gpu")
    cpu.step(200)
    gpu.step(100)
    assert gpu._engine._inject_gpu_fault()
    with pytest.warns(RuntimeWarning, match="the GPU path failed and the run goes on on the CPU: GPU: injected fault"):
        gpu.step(100)
    assert gpu.backend == "cpu" and gpu.steps == cpu.steps
    np.testing.assert_allclose(gpu.pore_pressure, cpu.pore_pressure, rtol=0, atol=1e-9 * AMBIENT)


def test_finding_the_adapter_prints_nothing():
    # Mesa's device-select layer looked for a display and printed "XDG_RUNTIME_DIR is invalid"
    # twice per process (each case of a sweep) where there is none; smsdem ranks the adapters itself.
    require_gpu()
    env = {k: v for k, v in os.environ.items() if k not in ("XDG_RUNTIME_DIR", "NODEVICE_SELECT", "WAYLAND_DISPLAY", "DISPLAY")}
    done = subprocess.run([sys.executable, "-c", "import smsdem; print(smsdem.backend.adapter()[0])"], env=env,
                          capture_output=True, text=True, check=True)
    assert done.stdout.strip() and done.stderr == ""
