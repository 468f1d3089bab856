//! pyo3 bindings of the smsdem core as `smsdem._core`: arrays in and out, errors mapped to Python
//! exceptions, the GIL released around stepping. No physics here; the Python package wraps this
//! module in the documented API (`smsdem.Simulation`).

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use smsdem_core as core;

mod convert;
use convert::{disks, points, points_out, pore_fluid, to_py, vec_out};

/// The engine: one simulation of the core. Use `smsdem.Simulation`, which validates and documents.
#[pyclass(module = "smsdem._core")]
struct Engine {
    sim: core::Simulation,
}

#[pymethods]
impl Engine {
    #[new]
    #[pyo3(signature = (
        positions, radii, *, density, contact_modulus, contact_stiffness_ratio, contact_friction,
        bond_modulus=None, bond_stiffness_ratio=1.0, bond_radius_multiplier=1.0, bond_moment_factor=1.0,
        bond_tan_friction=0.0, bond_pairs=None, bond_tensile=None, bond_cohesion=None, damping=0.0,
        velocities=None, angular_velocities=None, fixed=None, dt=None, skin=None, record_interval=1,
        threads=None, fluid=None, ambient_pressure=0.0, porosity=None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        positions: PyReadonlyArray2<'_, f64>,
        radii: PyReadonlyArray1<'_, f64>,
        density: f64,
        contact_modulus: f64,
        contact_stiffness_ratio: f64,
        contact_friction: f64,
        bond_modulus: Option<f64>,
        bond_stiffness_ratio: f64,
        bond_radius_multiplier: f64,
        bond_moment_factor: f64,
        bond_tan_friction: f64,
        bond_pairs: Option<PyReadonlyArray2<'_, i64>>,
        bond_tensile: Option<PyReadonlyArray1<'_, f64>>,
        bond_cohesion: Option<PyReadonlyArray1<'_, f64>>,
        damping: f64,
        velocities: Option<PyReadonlyArray2<'_, f64>>,
        angular_velocities: Option<PyReadonlyArray1<'_, f64>>,
        fixed: Option<PyReadonlyArray1<'_, bool>>,
        dt: Option<f64>,
        skin: Option<f64>,
        record_interval: u64,
        threads: Option<usize>,
        fluid: Option<&Bound<'_, PyDict>>,
        ambient_pressure: f64,
        porosity: Option<f64>,
    ) -> PyResult<Self> {
        let config = core::Config {
            density,
            contact: core::LinearContact { modulus: contact_modulus, stiffness_ratio: contact_stiffness_ratio, friction: contact_friction },
            bond: bond_modulus.map(|modulus| core::ParallelBond {
                modulus,
                stiffness_ratio: bond_stiffness_ratio,
                radius_multiplier: bond_radius_multiplier,
                moment_factor: bond_moment_factor,
                tan_friction: bond_tan_friction,
            }),
            damping,
            dt,
            skin,
            record_interval,
            threads,
            fluid: fluid.map(pore_fluid).transpose()?,
            ambient_pressure,
            porosity,
        };
        let particles = core::ParticleInput {
            position: points(&positions, "positions")?,
            radius: radii.as_array().to_vec(),
            velocity: velocities.map(|v| points(&v, "velocities")).transpose()?,
            angular_velocity: angular_velocities.map(|w| w.as_array().to_vec()),
            fixed: fixed.map(|f| f.as_array().to_vec()),
        };
        let mut bonds = core::BondInput::default();
        if let Some(pairs) = bond_pairs {
            let pairs = pairs.as_array();
            if pairs.ncols() != 2 {
                return Err(PyValueError::new_err(format!("bond_pairs: expected shape (m, 2), got {:?}", pairs.shape())));
            }
            bonds.pairs = pairs.rows().into_iter().map(|r| [r[0], r[1]]).collect();
            let tensile = bond_tensile.map(|a| a.as_array().to_vec()).unwrap_or_default();
            let cohesion = bond_cohesion.map(|a| a.as_array().to_vec()).unwrap_or_default();
            if tensile.len() != cohesion.len() {
                return Err(PyValueError::new_err("bond strengths: one tensile strength and one cohesion per bond"));
            }
            bonds.strength = tensile.iter().zip(&cohesion).map(|(&t, &c)| core::BondStrength { tensile: t, cohesion: c }).collect();
        }
        let sim = py.detach(|| core::Simulation::new(config, particles, bonds)).map_err(|e| to_py(py, e))?;
        Ok(Engine { sim })
    }

    /// Advances `n` steps with the GIL released, in chunks so that Ctrl-C is seen between them.
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let chunk = (2_000_000 / self.sim.particles().len().max(1)).clamp(1, 10_000) as u64;
        let mut left = n;
        while left > 0 {
            let k = left.min(chunk);
            let sim = &mut self.sim;
            let stepped = py.detach(|| sim.step(k));
            if let Some(fault) = sim.take_gpu_fault() {
                let message =
                    std::ffi::CString::new(format!("the GPU path failed and the run goes on on the CPU: {fault}")).unwrap_or_default();
                PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyRuntimeWarning>(), &message, 2)?;
            }
            stepped.map_err(|e| to_py(py, e))?;
            left -= k;
            py.check_signals()?;
        }
        Ok(())
    }

    /// Runs the pore-pressure passes on the GPU from now on, with buffers for at least `particles`
    /// particles and `neighbours` neighbour entries; returns the adapter. ValueError says why not.
    #[pyo3(signature = (particles = 0, neighbours = 0))]
    fn use_gpu(&mut self, py: Python<'_>, particles: usize, neighbours: usize) -> PyResult<String> {
        let sim = &mut self.sim;
        py.detach(|| sim.use_gpu((particles, neighbours))).map_err(|e| to_py(py, e))
    }

    /// Times each phase of the GPU updates (waiting for each) instead of overlapping them with
    /// the DEM: for benchmarks. False when the fluid is not on the GPU.
    fn _gpu_profile(&mut self, on: bool) -> bool {
        self.sim.set_gpu_profile(on)
    }

    /// Makes the next GPU update fail as a lost device would (tests of the fallback); False when
    /// the fluid is not on the GPU.
    fn _inject_gpu_fault(&mut self) -> bool {
        self.sim.inject_gpu_fault()
    }

    /// "cpu", or "gpu: " and the adapter; "none" without a fluid.
    #[getter]
    fn backend(&self) -> String {
        self.sim.backend()
    }

    /// Explicit steps each fluid update integrates the pressure in; None without a fluid.
    #[getter]
    fn diffusion_substeps(&self) -> Option<u32> {
        self.sim.fluid().map(|f| f.substeps())
    }

    /// PFC's local damping coefficient alpha, dimensionless (in every checkpoint's state).
    #[getter]
    fn damping(&self) -> f64 {
        self.sim.config().damping
    }

    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.dt()
    }
    #[getter]
    fn critical_dt(&self) -> f64 {
        self.sim.critical_dt()
    }
    #[getter]
    fn steps(&self) -> u64 {
        self.sim.steps()
    }
    #[getter]
    fn len(&self) -> usize {
        self.sim.particles().len()
    }

    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_out(py, &self.sim.particles().position)
    }
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_out(py, &self.sim.particles().velocity)
    }
    fn forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_out(py, &self.sim.particles().force)
    }
    fn angular_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.sim.particles().angular_velocity.clone())
    }
    fn rotations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.sim.particles().rotation.clone())
    }
    fn torques<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.sim.particles().torque.clone())
    }
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.sim.particles().radius.clone())
    }
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vec_out(py, self.sim.particles().mass.clone())
    }
    fn fixed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        vec_out(py, self.sim.particles().fixed.clone())
    }

    /// Pore pressure (gauge, Pa), free-surface flags (of which drained: grains of cracks open to the
    /// sea), strain rate (1/s) and coupling force (N/m) on each particle; None without a fluid.
    fn fluid<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(f) = self.sim.fluid() else { return Ok(None) };
        let d = PyDict::new(py);
        d.set_item("pressure", vec_out(py, f.pressure.clone()))?;
        d.set_item("boundary", vec_out(py, f.boundary.clone()))?;
        d.set_item("drained", vec_out(py, (0..f.boundary.len()).map(|i| f.cracks().drained(i)).collect::<Vec<bool>>()))?;
        d.set_item("strain_rate", vec_out(py, f.strain_rate.clone()))?;
        d.set_item("force", points_out(py, &f.force))?;
        d.set_item("porosity", f.porosity)?;
        d.set_item("typical_neighbours", f.typical_neighbours)?;
        // The kernel lists (built on the CPU for both paths): builds in this process and their time.
        d.set_item("kernel_list_builds", f.kernel_pairs().generation())?;
        d.set_item("kernel_list_build_s", f.kernel_pairs().build_time().as_secs_f64())?;
        Ok(Some(d))
    }

    /// Shepard interpolation of one value per particle over the fluid's kernel; None without a fluid.
    fn interpolate<'py>(&self, py: Python<'py>, values: PyReadonlyArray1<'_, f64>) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        let Some(f) = self.sim.fluid() else { return Ok(None) };
        let v = values.as_array().to_vec();
        if v.len() != self.sim.particles().len() {
            return Err(PyValueError::new_err(format!("values: {} entries, expected one per particle", v.len())));
        }
        Ok(Some(vec_out(py, f.interpolate(&self.sim.particles().position, &v))))
    }

    fn set_pore_pressure(&mut self, py: Python<'_>, values: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        self.sim.set_pore_pressure(values.as_array().to_vec()).map_err(|e| to_py(py, e))
    }

    fn set_velocities(&mut self, py: Python<'_>, velocities: PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let v = points(&velocities, "velocities")?;
        self.sim.set_velocities(v).map_err(|e| to_py(py, e))
    }

    /// Bond arrays: i, j, intact, normal_force, shear_force, moment.
    fn bonds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let b = self.sim.bonds();
        let d = PyDict::new(py);
        d.set_item("i", vec_out(py, b.iter().map(|b| b.i as i64).collect()))?;
        d.set_item("j", vec_out(py, b.iter().map(|b| b.j as i64).collect()))?;
        d.set_item("intact", vec_out(py, b.iter().map(|b| b.intact).collect()))?;
        d.set_item("normal_force", vec_out(py, b.iter().map(|b| b.load.normal).collect()))?;
        d.set_item("shear_force", vec_out(py, b.iter().map(|b| b.load.shear).collect()))?;
        d.set_item("moment", vec_out(py, b.iter().map(|b| b.load.moment).collect()))?;
        Ok(d)
    }

    /// Contact arrays of the touching pairs (normal force > 0): i, j, normal_force, shear_force.
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c: Vec<_> = self.sim.contacts().iter().filter(|c| c.normal > 0.0).collect();
        let d = PyDict::new(py);
        d.set_item("i", vec_out(py, c.iter().map(|c| c.i as i64).collect()))?;
        d.set_item("j", vec_out(py, c.iter().map(|c| c.j as i64).collect()))?;
        d.set_item("normal_force", vec_out(py, c.iter().map(|c| c.normal).collect()))?;
        d.set_item("shear_force", vec_out(py, c.iter().map(|c| c.shear).collect()))?;
        Ok(d)
    }

    /// Fragment label of each particle: connected components of the intact bonds now.
    fn fragments<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let b = self.sim.bonds();
        let pairs: Vec<[u32; 2]> = b.iter().map(|b| [b.i, b.j]).collect();
        let intact: Vec<bool> = b.iter().map(|b| b.intact).collect();
        let labels = py.detach(|| core::fragments::components(self.sim.particles().len(), &pairs, &intact));
        vec_out(py, labels.into_iter().map(i64::from).collect())
    }

    /// Crack log arrays: time, step, x, y, nx, ny, tensile (bool), i, j.
    fn cracks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.sim.cracks();
        let d = PyDict::new(py);
        d.set_item("time", vec_out(py, c.iter().map(|c| c.time).collect()))?;
        d.set_item("step", vec_out(py, c.iter().map(|c| c.step as i64).collect()))?;
        d.set_item("x", vec_out(py, c.iter().map(|c| c.position[0]).collect()))?;
        d.set_item("y", vec_out(py, c.iter().map(|c| c.position[1]).collect()))?;
        d.set_item("nx", vec_out(py, c.iter().map(|c| c.normal[0]).collect()))?;
        d.set_item("ny", vec_out(py, c.iter().map(|c| c.normal[1]).collect()))?;
        d.set_item("tensile", vec_out(py, c.iter().map(|c| c.mode == core::CrackMode::Tensile).collect()))?;
        d.set_item("i", vec_out(py, c.iter().map(|c| c.i as i64).collect()))?;
        d.set_item("j", vec_out(py, c.iter().map(|c| c.j as i64).collect()))?;
        Ok(d)
    }

    /// The energy ledger, J/m.
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.sim.energy();
        let d = PyDict::new(py);
        for (k, v) in [
            ("kinetic", e.kinetic),
            ("strain_contact", e.strain_contact),
            ("strain_bond", e.strain_bond),
            ("damping", e.damping),
            ("friction", e.friction),
            ("bond_break", e.bond_break),
            ("boundary_work", e.boundary_work),
            ("fluid_work", e.fluid_work),
            ("balance", e.balance()),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The whole state as checkpoint bytes (core::checkpoint's format).
    fn checkpoint<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let mut bytes = Vec::new();
        py.detach(|| self.sim.save_checkpoint(&mut bytes)).map_err(|e| to_py(py, e))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// An engine from checkpoint bytes; a damaged or foreign checkpoint raises ValueError.
    #[staticmethod]
    fn from_checkpoint(py: Python<'_>, data: &[u8]) -> PyResult<Engine> {
        let sim = py.detach(|| core::Simulation::load_checkpoint(&mut &data[..])).map_err(|e| to_py(py, e))?;
        Ok(Engine { sim })
    }

    /// Number of bonds broken so far.
    #[getter]
    fn crack_count(&self) -> usize {
        self.sim.cracks().len()
    }

    /// Number of Verlet list builds so far.
    #[getter]
    fn neighbour_rebuilds(&self) -> u64 {
        self.sim.stage_times().rebuilds
    }

    /// Seconds spent in each stage of the step so far.
    fn stage_times<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = self.sim.stage_times();
        let d = PyDict::new(py);
        for (k, v) in [
            ("neighbours", t.neighbours),
            ("pairs", t.pairs),
            ("sums", t.sums),
            ("motion", t.motion),
            ("fluid", t.fluid),
            ("records", t.records),
        ] {
            d.set_item(k, v.as_secs_f64())?;
        }
        // On the GPU, the fluid's time by phase: host to device, the stages, device to host.
        if let Some(gpu) = self.sim.fluid().and_then(|f| f.gpu()) {
            let g = gpu.timings;
            for (k, v) in [("fluid_upload", g.upload), ("fluid_compute", g.compute), ("fluid_download", g.download)] {
                d.set_item(k, v.as_secs_f64())?;
            }
        }
        Ok(d)
    }

    fn add_wall(&mut self, py: Python<'_>, vertices: PyReadonlyArray2<'_, f64>, velocity: (f64, f64), friction: f64) -> PyResult<usize> {
        let wall = core::Wall::new(points(&vertices, "vertices")?, [velocity.0, velocity.1], friction).map_err(|e| to_py(py, e))?;
        Ok(self.sim.add_wall(wall))
    }

    fn set_record_interval(&mut self, py: Python<'_>, steps: u64) -> PyResult<()> {
        self.sim.set_record_interval(steps).map_err(|e| to_py(py, e))
    }

    #[pyo3(signature = (threads = None))]
    fn set_threads(&mut self, py: Python<'_>, threads: Option<usize>) -> PyResult<()> {
        self.sim.set_threads(threads).map_err(|e| to_py(py, e))
    }

    fn set_wall_velocity(&mut self, py: Python<'_>, k: usize, velocity: (f64, f64)) -> PyResult<()> {
        self.sim.set_wall_velocity(k, [velocity.0, velocity.1]).map_err(|e| to_py(py, e))
    }

    /// Wall `k`: vertices (m), velocity (m/s), friction, force (N/m), displacement (m).
    fn wall<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyDict>> {
        let w = self.sim.walls().get(k).ok_or_else(|| PyIndexError::new_err(format!("no wall {k}")))?;
        let d = PyDict::new(py);
        d.set_item("vertices", points_out(py, &w.vertices))?;
        d.set_item("velocity", (w.velocity[0], w.velocity[1]))?;
        d.set_item("friction", w.friction)?;
        d.set_item("force", (w.force[0], w.force[1]))?;
        d.set_item("displacement", (w.displacement[0], w.displacement[1]))?;
        Ok(d)
    }

    /// Force history of wall `k`: time (s), displacement (m, 2 columns), force (N/m, 2 columns).
    fn wall_history<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyDict>> {
        let h = self.sim.wall_history(k).ok_or_else(|| PyIndexError::new_err(format!("no wall {k}")))?;
        let d = PyDict::new(py);
        d.set_item("time", vec_out(py, h.time.clone()))?;
        d.set_item("displacement", points_out(py, &h.displacement))?;
        d.set_item("force", points_out(py, &h.force))?;
        Ok(d)
    }
}

/// Every pair i < j of disks whose surface gap is below `gap` (m), as an (m, 2) int64 array.
#[pyfunction]
fn pairs_within<'py>(
    py: Python<'py>,
    positions: PyReadonlyArray2<'_, f64>,
    radii: PyReadonlyArray1<'_, f64>,
    gap: f64,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let (x, r) = disks(&positions, &radii)?;
    let pairs = py.detach(|| core::neighbor::grid::pairs_within(&x, &r, gap));
    let flat: Vec<i64> = pairs.iter().flatten().map(|&k| k as i64).collect();
    Ok(Array2::from_shape_vec((pairs.len(), 2), flat).expect("m x 2 indices").into_pyarray(py))
}

/// Mean normal stress (Pa) the overlaps of disks at `positions` (m) with `radii` (m) lock in over
/// `area` (m^2), their contacts of effective modulus `modulus` (Pa): the linear law's virial.
#[pyfunction]
fn locked_in_stress(
    py: Python<'_>,
    positions: PyReadonlyArray2<'_, f64>,
    radii: PyReadonlyArray1<'_, f64>,
    modulus: f64,
    area: f64,
) -> PyResult<f64> {
    let (x, r) = disks(&positions, &radii)?;
    Ok(py.detach(|| core::contact::linear::locked_in_stress(&x, &r, modulus, area)))
}

/// Connected components of `n` particles joined by the `pairs` ((m, 2) indices) whose `intact`
/// flag is set: one label per particle, numbered by each component's smallest particle index.
#[pyfunction]
fn components<'py>(
    py: Python<'py>,
    n: usize,
    pairs: PyReadonlyArray2<'_, i64>,
    intact: PyReadonlyArray1<'_, bool>,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let p = pairs.as_array();
    if p.ncols() != 2 {
        return Err(PyValueError::new_err(format!("pairs: expected an (m, 2) array, got {} columns", p.ncols())));
    }
    let flags = intact.as_array().to_vec();
    if flags.len() != p.nrows() {
        return Err(PyValueError::new_err(format!("intact: one flag per pair ({}), got {}", p.nrows(), flags.len())));
    }
    let mut bonds = Vec::with_capacity(p.nrows());
    for (k, row) in p.rows().into_iter().enumerate() {
        let (i, j) = (row[0], row[1]);
        if i < 0 || j < 0 || i as usize >= n || j as usize >= n {
            return Err(PyValueError::new_err(format!("pairs: pair {k} ({i}, {j}) names a particle outside 0..{n}")));
        }
        bonds.push([i as u32, j as u32]);
    }
    let labels = py.detach(|| core::fragments::components(n, &bonds, &flags));
    Ok(vec_out(py, labels.into_iter().map(i64::from).collect()))
}

/// The adapter the GPU path uses and whether it is a software device (Mesa's lavapipe); ValueError
/// says why there is none. The device is opened on the first call (about half a second).
#[pyfunction]
fn gpu_adapter(py: Python<'_>) -> PyResult<(String, bool)> {
    py.detach(core::gpu::device::adapter).map_err(PyValueError::new_err)
}

/// Panics with `message`: for the test that a panic in the core reaches Python as an exception
/// (pyo3's PanicException) instead of aborting the interpreter.
#[pyfunction]
fn _panic(message: &str) {
    panic!("{message}");
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Engine>()?;
    m.add_function(wrap_pyfunction!(pairs_within, m)?)?;
    m.add_function(wrap_pyfunction!(locked_in_stress, m)?)?;
    m.add_function(wrap_pyfunction!(components, m)?)?;
    m.add_function(wrap_pyfunction!(gpu_adapter, m)?)?;
    m.add_function(wrap_pyfunction!(_panic, m)?)?;
    m.add("CORE_VERSION", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_THREADS", smsdem_core::pool::MAX_THREADS)?;
    m.add("CAVITATION_PRESSURE", smsdem_core::fluid::CAVITATION_PRESSURE)?;
    Ok(())
}
