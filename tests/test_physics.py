"""Physics through the Python API: collision restitution with local damping, the critical time
step against its formula worked by hand, determinism across thread counts (the core's own tests hold the analytic cases in full; these check the plumbing)."""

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
    # Resolved in hundreds of steps, the discrete answer is within 1e-5 of the analytic one at 0.4.
    assert e == pytest.approx(np.sqrt((1 - alpha) / (1 + alpha)), rel=1e-4)


def test_the_contacts_are_every_touching_pair_and_their_loads_sum_to_the_forces():
    # Fixed disks pressed into one another and spinning in place at prescribed rates: the positions
    # the force pass saw are these. Each contact pushes j by kn overlap along n (kn = 2 min(R) t E* /
    # (R_i + R_j)) and by its shear along s, and i by the opposite; summed, they are every
    # particle's resultant, torques included.
    rng = np.random.default_rng(5)
    x = sd.hexagonal_lattice(12, 10, R) * 0.995 + rng.normal(0.0, 0.002 * R, (120, 2))
    r = R * (1.0 - 0.05 * rng.random(len(x)))
    spin = rng.normal(0.0, 1.0, len(x))  # rad/s
    contact = sd.LinearContact(modulus=1e9, stiffness_ratio=2.0)
    sim = sd.Simulation.from_particles(x, r, density=DENSITY, contact=contact, fixed=np.ones(len(x), bool),
                                       angular_velocities=spin)
    steps = 3
    sim.step(steps)
    c = sim.contacts
    d = x[c["j"]] - x[c["i"]]
    dist = np.linalg.norm(d, axis=1)
    overlap = r[c["i"]] + r[c["j"]] - dist
    assert (overlap > 0).all() and len(c) == np.count_nonzero(np.triu(np.linalg.norm(x[:, None] - x[None], axis=-1)
                                                                       < r[:, None] + r[None], 1))
    kn = 2 * np.minimum(r[c["i"]], r[c["j"]]) * contact.modulus / (r[c["i"]] + r[c["j"]])
    np.testing.assert_allclose(c["normal_force"], kn * overlap, rtol=1e-12)
    # The spins slide the surfaces past each other at the contact point, the middle of the overlap
    # (arms R - overlap / 2): j's surface moves at -(w_i arm_i + w_j arm_j) along s relative to i's,
    # and the shear spring, far from its friction cap, resists that, ks times the slip each step.
    arm_i, arm_j = r[c["i"]] - 0.5 * overlap, r[c["j"]] - 0.5 * overlap
    slip = -(spin[c["i"]] * arm_i + spin[c["j"]] * arm_j) * steps * sim.dt
    np.testing.assert_allclose(c["shear_force"], -kn / contact.stiffness_ratio * slip, rtol=1e-9)
    assert (np.abs(c["shear_force"]) < contact.friction * c["normal_force"]).all(), "under the cap, where it sticks"
    n = d / dist[:, None]
    s = np.stack([-n[:, 1], n[:, 0]], axis=1)
    on_j = c["normal_force"][:, None] * n + c["shear_force"][:, None] * s
    total = np.zeros_like(x)
    np.add.at(total, c["j"], on_j)
    np.add.at(total, c["i"], -on_j)
    np.testing.assert_allclose(sim.forces, total, rtol=1e-12, atol=1e-12 * np.abs(total).max())
    # The shear acts at the contact point: a moment -arm Fs on each disk about its own centre.
    torque = np.zeros(len(x))
    np.add.at(torque, c["i"], -arm_i * c["shear_force"])
    np.add.at(torque, c["j"], -arm_j * c["shear_force"])
    np.testing.assert_allclose(sim.torques, torque, rtol=1e-9, atol=1e-9 * np.abs(torque).max())
    # The shear's sign: j slid along s = +y past i resists it, -ks v dt a step while it sticks.
    pair = sd.Simulation.from_particles([[0.0, 0.0], [1.99 * R, 0.0]], [R, R], density=DENSITY, contact=contact,
                                        fixed=[True, True], velocities=[[0.0, 0.0], [0.0, 1e-3]])
    pair.step(10)
    (shear,) = pair.contacts["shear_force"]
    ks = 2 * R * contact.modulus / (2 * R) / contact.stiffness_ratio
    assert shear == pytest.approx(-ks * 1e-3 * pair.dt * 10, rel=1e-3)


def test_the_critical_step_is_sqrt_m_over_k_of_the_stiffest_mode():
    # physics.md section 1: dt = min(sqrt(m / k_tran), sqrt(I / k_rot)), each disk also counted as
    # touching a wall (kn = 2E, ks = kn / kratio; t = 1 m). By hand, for disks of radius R:
    m = DENSITY * np.pi * R**2
    lone = sd.LinearContact(modulus=1e9, stiffness_ratio=3.0)
    # One disk: the wall alone; kratio 3 makes the translational mode the stiffer.
    one = sd.Simulation.from_particles([[0.0, 0.0]], [R], density=DENSITY, contact=lone)
    assert one.critical_dt == pytest.approx(min(np.sqrt(m / 2e9), np.sqrt(0.5 * m * R**2 / (2e9 / 3 * R**2))), rel=1e-12)
    assert np.sqrt(m / 2e9) < np.sqrt(0.5 * m / (2e9 / 3)), "the translational branch"
    # Two disks just touching (gap 0: no contact), bonded with lambda = 0.8: kbn = Eb / 2R on
    # Ab = 2 lambda R, kbs = kbn / 1.5, and kbn Ib with Ib = (2/3) (lambda R)^3 in rotation.
    contact = sd.LinearContact(modulus=1e9, stiffness_ratio=1.0)
    bond = sd.ParallelBond(modulus=5e9, tensile_strength=2e6, cohesion=2e6, stiffness_ratio=1.5, radius_multiplier=0.8)
    k_tran = 2e9 + 0.8 * 5e9
    k_rot = R**2 * (2e9 + 0.8**3 * 5e9 / 3 + 0.8 * 5e9 / 1.5)
    expected = min(np.sqrt(m / k_tran), np.sqrt(0.5 * m * R**2 / k_rot))
    assert expected == np.sqrt(0.5 * m * R**2 / k_rot), "the rotational branch"
    pair = dict(density=DENSITY, contact=contact, bond=bond, bond_pairs=[[0, 1]])
    x = [[0.0, 0.0], [2 * R, 0.0]]
    assert sd.Simulation.from_particles(x, [R, R], **pair).critical_dt == pytest.approx(expected, rel=1e-12)
    # A step just under the estimate is taken; just over it, refused naming dt.
    sd.Simulation.from_particles(x, [R, R], dt=0.9999 * expected, **pair)
    with pytest.raises(ValueError, match=r"^dt\b"):
        sd.Simulation.from_particles(x, [R, R], dt=1.0001 * expected, **pair)


def _cut(threads, skin=None):
    x, r = lattice_block(60, 40, jitter=0.1, seed=3)
    sim = sd.Simulation.from_particles(
        x, r, density=DENSITY, contact=sd.LinearContact(modulus=1e9),
        bond=sd.ParallelBond(modulus=5e9, tensile_strength=1e6, cohesion=1e6, stiffness_ratio=1.5),
        bond_gap=0.25 * R, damping=0.2, fixed=x[:, 1] < R, threads=threads, skin=skin,
    )
    top = x[:, 1].max()
    sim.add_wall([[-1e-3, top - 6e-3], [-1e-3, top + 5e-3], [-20e-3, top + 5e-3]], velocity=(5.0, 0.0), friction=0.3)
    sim.step(1000)
    return sim


def _assert_same_run(a, b):
    assert len(a.cracks) > 0
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.angular_velocities, b.angular_velocities)
    np.testing.assert_array_equal(a.cracks, b.cracks)
    np.testing.assert_array_equal(a.walls[0].history, b.walls[0].history)


def test_one_and_two_threads_give_bit_identical_results():
    a, b = _cut(1), _cut(2)
    _assert_same_run(a, b)
    assert a.energy == b.energy


@pytest.mark.parametrize("skin", [1e-7, 1.8 * R])
def test_the_verlet_skin_changes_the_speed_not_the_bits(skin):
    # The fast path (the default skin, R/4: lists rebuilt now and then) against a list rebuilt
    # about every step (0.1 um) and one holding every pair within a diameter (the radii are 0.9 R
    # to R; a skin over the largest diameter is refused): a pair the list
    # misses would exert no force, which no energy ledger sees; pairs listed but apart add +0.
    a, b = _cut(1), _cut(1, skin)
    _assert_same_run(a, b)
    # The same energies, the shear springs of parting pairs booked when they open or, with a small
    # skin, when they leave the list: in another order, so to rounding.
    assert b.energy == pytest.approx(a.energy, rel=1e-12, abs=1e-12 * a.energy["boundary_work"])
