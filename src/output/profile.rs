//! `profile.csv`: one row at least every second and at every event (SI units, ECI).

pub use crate::truth::observables::ProfileRow;

/// Render rows as CSV with a header.
pub fn to_csv(rows: &[ProfileRow]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}
