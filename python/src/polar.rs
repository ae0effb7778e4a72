//! Amplitudes `|z|` and phases `arg z` of a complex result array, computed on first
//! access and kept: a sweep returns its phasors, and the polar form costs a `hypot` and an
//! `atan2` per entry that a caller who never reads it should not pay (at a fixed order a
//! speed's solve is about as cheap as that).

use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

/// The lazily computed polar form of one `(rows, harmonics)` phasor array.
pub struct Polar {
    amplitude: PyOnceLock<Py<PyArray2<f64>>>,
    phase: PyOnceLock<Py<PyArray2<f64>>>,
}

impl Default for Polar {
    fn default() -> Self {
        Polar {
            amplitude: PyOnceLock::new(),
            phase: PyOnceLock::new(),
        }
    }
}

impl Polar {
    /// `|z|` of every entry of `phasor` (`hypot(A_q, B_q)`), computed once.
    pub fn amplitude(&self, py: Python<'_>, phasor: &Py<PyArray2<Complex64>>) -> Py<PyArray2<f64>> {
        self.amplitude
            .get_or_init(py, || map(py, phasor, |z| z.re.hypot(z.im)))
            .clone_ref(py)
    }

    /// `arg z` of every entry of `phasor` (`atan2(−B_q, A_q)`, rad), computed once.
    pub fn phase(&self, py: Python<'_>, phasor: &Py<PyArray2<Complex64>>) -> Py<PyArray2<f64>> {
        self.phase
            .get_or_init(py, || map(py, phasor, |z| z.im.atan2(z.re)))
            .clone_ref(py)
    }
}

fn map(
    py: Python<'_>,
    phasor: &Py<PyArray2<Complex64>>,
    f: impl Fn(&Complex64) -> f64,
) -> Py<PyArray2<f64>> {
    // from the phasors as they are at the first access (a caller who changed them in
    // place before reads the polar form of the changed values; the docs say so)
    let z = phasor.bind(py).to_owned_array();
    let out: Array2<f64> = z.map(f);
    out.into_pyarray(py).unbind()
}
