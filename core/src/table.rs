//! The project's quaternion table: its rows, by number and title.
//!
//! `#[row(N)]` ties an entry to row N of the table the spec transcribes, whose two sections
//! (scalar-vector and vector-scalar) have the same rows. A spec of one's own needs no rows.

/// The rows of the table, numbered from 1, with the titles the documents give them.
pub const ROWS: [&str; 14] = [
    "Composition",
    "Magnitude",
    "Transformations",
    "Inner product",
    "Cross product",
    "Multiplication",
    "Rotation by unit quaternion (section 2 gives the direct form in row 8)",
    "Rotation matrix",
    "Quaternion from rotation matrix",
    "Quaternion derivative (ω the frame velocity)",
    "Frame motion ω from the quaternion derivative",
    "Quaternion step (ω the frame velocity, h the time step)",
    "Quaternion powers",
    "Interpolation and integral",
];

/// The title of row `n`, if the table has that row.
pub fn row_title(n: u32) -> Option<&'static str> {
    let i = usize::try_from(n).ok()?.checked_sub(1)?;
    ROWS.get(i).copied()
}
