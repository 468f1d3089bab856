//! Conversions between Python's values (numpy arrays, dicts, exceptions) and the core's types.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use smsdem_core as core;

/// Maps a core error to a Python exception: ValueError for bad input; for a divergence, the
/// package's `smsdem.errors.DivergenceError` carrying step, time and particle.
pub(crate) fn to_py(py: Python<'_>, e: core::Error) -> PyErr {
    match &e {
        core::Error::InvalidParameter { .. } => PyValueError::new_err(e.to_string()),
        core::Error::Device { .. } => PyRuntimeError::new_err(e.to_string()),
        core::Error::Diverged { step, time, particle, .. } => {
            match py
                .import("smsdem.errors")
                .and_then(|m| m.getattr("DivergenceError"))
                .and_then(|c| c.call1((e.to_string(), *step, *time, *particle)))
            {
                Ok(err) => PyErr::from_value(err),
                Err(import_error) => import_error,
            }
        }
    }
}

pub(crate) fn points(a: &PyReadonlyArray2<'_, f64>, name: &str) -> PyResult<Vec<[f64; 2]>> {
    let a = a.as_array();
    if a.ncols() != 2 {
        return Err(PyValueError::new_err(format!("{name}: expected shape (n, 2), got {:?}", a.shape())));
    }
    Ok(a.rows().into_iter().map(|r| [r[0], r[1]]).collect())
}

pub(crate) fn points_out<'py>(py: Python<'py>, v: &[[f64; 2]]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = v.iter().flatten().copied().collect();
    Array2::from_shape_vec((v.len(), 2), flat).expect("n x 2 values").into_pyarray(py)
}

pub(crate) fn vec_out<'py, T: numpy::Element>(py: Python<'py>, v: Vec<T>) -> Bound<'py, PyArray1<T>> {
    v.into_pyarray(py)
}

/// The core's pore fluid from the dict `smsdem.PoreFluid` passes (its fields by name).
pub(crate) fn pore_fluid(d: &Bound<'_, PyDict>) -> PyResult<core::fluid::PoreFluid> {
    use core::fluid::boundary::BoundaryRule;
    use core::fluid::pressure::Diffusion;
    let get = |k: &str| d.get_item(k)?.ok_or_else(|| PyValueError::new_err(format!("fluid: missing {k}")));
    let boundary = match get("boundary")?.extract::<String>()?.as_str() {
        "divergence" => BoundaryRule::Divergence { threshold: get("boundary_threshold")?.extract()? },
        "count" => BoundaryRule::NeighbourCount { fraction: get("boundary_threshold")?.extract()? },
        other => return Err(PyValueError::new_err(format!("fluid.boundary: \"divergence\" or \"count\", got {other:?}"))),
    };
    let diffusion = match get("diffusion")?.extract::<String>()?.as_str() {
        "consistent" => Diffusion::Consistent,
        "paper" => Diffusion::Paper,
        other => return Err(PyValueError::new_err(format!("fluid.diffusion: \"consistent\" or \"paper\", got {other:?}"))),
    };
    Ok(core::fluid::PoreFluid {
        biot_modulus: get("biot_modulus")?.extract()?,
        permeability: get("permeability")?.extract()?,
        viscosity: get("viscosity")?.extract()?,
        biot_coefficient: get("biot_coefficient")?.extract()?,
        smoothing_length: get("smoothing_length")?.extract()?,
        cavitation: get("cavitation")?.extract()?,
        boundary,
        diffusion,
        interval: get("interval")?.extract()?,
        boundary_force: get("boundary_force")?.extract()?,
        crack_drainage: get("crack_drainage")?.extract()?,
    })
}

/// The centres (m) and radii (m) of disks given as arrays, one radius per centre.
pub(crate) fn disks(positions: &PyReadonlyArray2<'_, f64>, radii: &PyReadonlyArray1<'_, f64>) -> PyResult<(Vec<[f64; 2]>, Vec<f64>)> {
    let x = points(positions, "positions")?;
    let r = radii.as_array().to_vec();
    if r.len() != x.len() {
        return Err(PyValueError::new_err("radii: one radius per position"));
    }
    Ok((x, r))
}
