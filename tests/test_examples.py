"""The examples run in their smoke mode, which asserts physical bounds, and write what they say."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_cutting_smoke(tmp_path):
    subprocess.run([sys.executable, str(EXAMPLES / "cutting.py"), "--smoke", "--out", str(tmp_path)], check=True)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["mean_force_n_per_m"] > 0 and s["cracks_tensile"] + s["cracks_shear"] > 0
    forces = (tmp_path / "force_history.csv").read_text().splitlines()
    assert forces[0].startswith("time_s,distance_m,fx_n_per_m,fy_n_per_m") and len(forces) > 10
    assert (tmp_path / "snapshots.pvd").is_file() and (tmp_path / "figures" / "pore_pressure.png").is_file()
    # ParaView's pore pressures: gauge, and over the ambient (the suction and compression of the cut).
    from smsdem import vtk

    last = sorted((tmp_path / "snapshots").glob("particles_*.vtp"))[-1]
    fields = vtk.read_particles(last)[2]
    excess = fields["pore_pressure_pa"] - s["case"]["ambient_pressure_pa"]
    assert s["case"]["ambient_pressure_pa"] > 0 and np.array_equal(fields["excess_pore_pressure_pa"], excess)
    assert (excess < 0).any(), "the cut dilates the rock: suction"


def test_rake_angle_smoke(tmp_path):
    run = subprocess.run([sys.executable, str(EXAMPLES / "rake_angle.py"), "--smoke", "--out", str(tmp_path)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]  # the example's own assertion, if it failed
    assert "rake deg" in run.stdout and (tmp_path / "sweep.csv").is_file()
    assert (tmp_path / "figures" / "specific_energy_vs_rake_angle.png").is_file()
