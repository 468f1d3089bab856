//! Checks of user input, each naming the parameter as the Python API spells it and its unit. The
//! core checks again what the Python layer checked, so no caller can build a broken simulation.

use crate::error::Error;

pub fn finite(name: &str, unit: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(name, format!("must be a finite number ({unit}), got {v}")))
    }
}

pub fn positive(name: &str, unit: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, format!("must be > 0 ({unit}), got {v}")))
    }
}

pub fn non_negative(name: &str, unit: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(name, format!("must be >= 0 ({unit}), got {v}")))
    }
}

pub fn length(name: &str, got: usize, expected: usize) -> Result<(), Error> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::invalid(name, format!("has {got} entries, expected one per particle ({expected})")))
    }
}

/// Every value finite (NaN and infinities refused), naming the first bad index.
pub fn all_finite<'a>(name: &str, unit: &str, values: impl IntoIterator<Item = &'a f64>) -> Result<(), Error> {
    match values.into_iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(Error::invalid(name, format!("value {k} is not a finite number ({unit})"))),
    }
}

/// Every value finite and > 0, naming the first bad index.
pub fn all_positive(name: &str, unit: &str, values: &[f64]) -> Result<(), Error> {
    match values.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        None => Ok(()),
        Some(k) => Err(Error::invalid(name, format!("value {k} is {} but must be > 0 ({unit})", values[k]))),
    }
}

/// Bond pairs: in range, not self-pairs, not repeated. Returns them as (min, max) index pairs.
pub fn bond_pairs(pairs: &[[i64; 2]], n: usize) -> Result<Vec<[u32; 2]>, Error> {
    let mut seen = std::collections::HashSet::with_capacity(pairs.len());
    pairs
        .iter()
        .enumerate()
        .map(|(k, &[i, j])| {
            if i < 0 || j < 0 || i as u64 >= n as u64 || j as u64 >= n as u64 {
                return Err(Error::invalid("bond_pairs", format!("pair {k} = ({i}, {j}) points past the {n} particles")));
            }
            if i == j {
                return Err(Error::invalid("bond_pairs", format!("pair {k} bonds particle {i} to itself")));
            }
            let pair = [i.min(j) as u32, i.max(j) as u32];
            if !seen.insert(pair) {
                return Err(Error::invalid("bond_pairs", format!("pair {k} = ({i}, {j}) is listed twice")));
            }
            Ok(pair)
        })
        .collect()
}
