//! Array conversion between numpy and bikecore's parameter types.

use bikecore::{Bicycle, BikestabError};
use numpy::ndarray::Array2;
use numpy::PyReadonlyArray2;

/// Bicycles from a `(n, 26)` float array in the order of `Bicycle::NAMES`, validated.
pub fn bicycles(params: &PyReadonlyArray2<'_, f64>) -> bikecore::Result<Vec<Bicycle>> {
    let a = params.as_array();
    if a.ncols() != Bicycle::NAMES.len() {
        return Err(BikestabError::Shape(format!(
            "bicycle parameters must have shape (n, {}) in the order {}, got {:?}",
            Bicycle::NAMES.len(),
            Bicycle::NAMES.join(", "),
            a.shape()
        )));
    }
    a.rows()
        .into_iter()
        .map(|r| Bicycle::from_slice(&r.to_vec()))
        .collect()
}

/// A `[[f64; C]; R]` as an ndarray.
pub fn mat<const R: usize, const C: usize>(m: &[[f64; C]; R]) -> Array2<f64> {
    Array2::from_shape_fn((R, C), |(i, j)| m[i][j])
}

/// Extended models from stacked parameter arrays: bicycles `(n, 26)`, front and rear tyres
/// `(n, 7)`, compliances `(n, 3)` or None (rigid front), steering dampers `(n,)`.
pub fn extended_models(
    bikes: &PyReadonlyArray2<'_, f64>,
    front: &PyReadonlyArray2<'_, f64>,
    rear: &PyReadonlyArray2<'_, f64>,
    compliance: Option<&PyReadonlyArray2<'_, f64>>,
    c_delta: &numpy::PyReadonlyArray1<'_, f64>,
) -> bikecore::Result<Vec<bikecore::Extended>> {
    use bikecore::{Compliance, Extended, Tyre};
    let b = bicycles(bikes)?;
    let n = b.len();
    let (f, r, c) = (front.as_array(), rear.as_array(), c_delta.as_array());
    let k = compliance.map(|k| k.as_array());
    let rows_ok = f.nrows() == n
        && r.nrows() == n
        && c.len() == n
        && k.as_ref().is_none_or(|k| k.nrows() == n);
    if !rows_ok || f.ncols() != Tyre::NAMES.len() || r.ncols() != Tyre::NAMES.len() {
        return Err(BikestabError::Shape(format!(
            "extended model batch of {n} bicycles needs front and rear tyres ({n}, {}), compliance ({n}, {}) \
             or None and c_delta ({n},)",
            Tyre::NAMES.len(),
            Compliance::NAMES.len()
        )));
    }
    (0..n)
        .map(|i| {
            let front =
                Tyre::from_slice(&f.row(i).to_vec()).map_err(|e| e.prefixed("front tyre"))?;
            let rear = Tyre::from_slice(&r.row(i).to_vec()).map_err(|e| e.prefixed("rear tyre"))?;
            let comp = match &k {
                Some(k) => Some(Compliance::from_slice(&k.row(i).to_vec())?),
                None => None,
            };
            Extended::new(&b[i], &front, &rear, comp.as_ref(), c[i])
        })
        .collect()
}

/// The single element of a batch that must hold exactly one (`what` names it in the error).
fn exactly_one<T>(mut v: Vec<T>, what: &str) -> bikecore::Result<T> {
    match v.len() {
        1 => Ok(v.remove(0)),
        n => Err(BikestabError::Shape(format!(
            "expected one {what}, got {n}"
        ))),
    }
}

/// The one bicycle of a `(1, 26)` parameter array.
pub fn one_bicycle(params: &PyReadonlyArray2<'_, f64>) -> bikecore::Result<Bicycle> {
    exactly_one(bicycles(params)?, "bicycle")
}

/// The one extended model of single-row parameter arrays (see [`extended_models`]).
pub fn one_extended(
    bikes: &PyReadonlyArray2<'_, f64>,
    front: &PyReadonlyArray2<'_, f64>,
    rear: &PyReadonlyArray2<'_, f64>,
    compliance: Option<&PyReadonlyArray2<'_, f64>>,
    c_delta: &numpy::PyReadonlyArray1<'_, f64>,
) -> bikecore::Result<bikecore::Extended> {
    exactly_one(
        extended_models(bikes, front, rear, compliance, c_delta)?,
        "parameter set",
    )
}
