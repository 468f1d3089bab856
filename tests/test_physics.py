"""Physics through the Python API: collision restitution with local damping, determinism across
thread counts (the core's own tests hold the analytic cases in full; these check the plumbing)."""

import numpy as np
import pytest

import smsdem as sd
from conftest import DENSITY, R, lattice_block


@pytest.mark.parametrize("alpha", [0.0, 0.4])
def test_head_on_collision_restitution(alpha):
    contact = sd.LinearContact(modulus=1e8)
    x = np.array([[-R - 1e-6, 0.0], [R + 1e-6, 0.0]])
    v = np.array([[0.1, 0.0], [-0.1, 0.0]])
    probe = sd.Simulation.from_particles(x, [R, R], density=DENSITY, contact=contact)
    sim = sd.Simulation.from_particles(
        x, [R, R], density=DENSITY, contact=contact, damping=alpha, velocities=v, dt=probe.critical_dt / 100
    )
    # Contact time is pi sqrt(m_eff/kn) ~ 2e-5 s; run well past it.
    sim.run(1e-4)
    e = (sim.velocities[1, 0] - sim.velocities[0, 0]) / 0.2
    assert e == pytest.approx(np.sqrt((1 - alpha) / (1 + alpha)), rel=0.01)


def _cut(threads):
    x, r = lattice_block(60, 40, jitter=0.1, seed=3)
    sim = sd.Simulation.from_particles(
        x, r, density=DENSITY, contact=sd.LinearContact(modulus=1e9),
        bond=sd.ParallelBond(modulus=5e9, tensile_strength=1e6, cohesion=1e6, stiffness_ratio=1.5),
        bond_gap=0.25 * R, damping=0.2, fixed=x[:, 1] < R, threads=threads,
    )
    top = x[:, 1].max()
    sim.add_wall([[-1e-3, top - 6e-3], [-1e-3, top + 5e-3], [-20e-3, top + 5e-3]], velocity=(5.0, 0.0), friction=0.3)
    sim.step(1000)
    return sim


def test_one_and_two_threads_give_bit_identical_results():
    a, b = _cut(1), _cut(2)
    assert len(a.cracks) > 0
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.angular_velocities, b.angular_velocities)
    np.testing.assert_array_equal(a.cracks, b.cracks)
    np.testing.assert_array_equal(a.walls[0].history, b.walls[0].history)
    assert a.energy == b.energy
