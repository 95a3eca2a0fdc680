//! The recorded samples of a run ([`Trajectory`]) and their CSV.

use std::io::{self, Write};

/// Recorded samples: one row per recorded step, laid out as
/// `t, y, u, x1..x{nx}, xh1..xh{p+1}, e1..e{p+1}`.
///
/// `y` is the (noisy) measurement the controller saw, `u` the normalised control, `e` the true
/// estimation error `xi - xih` (with `xi_{p+1} = Delta`).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    state_dim: usize,
    order: usize,
    pub(crate) data: Vec<f64>,
}

impl Trajectory {
    /// Appends one row: `[t, y, u]`, then the plant state, the estimates and the errors (the
    /// column order of [`Trajectory::header`]).
    #[inline]
    pub(crate) fn push_row(&mut self, head: &[f64; 3], x: &[f64], xh: &[f64], e: &[f64]) {
        self.data.extend_from_slice(head);
        self.data.extend_from_slice(x);
        self.data.extend_from_slice(xh);
        self.data.extend_from_slice(e);
    }

    /// Values per row for plant dimension `state_dim` and observer order `order`.
    pub(crate) fn width(state_dim: usize, order: usize) -> usize {
        3 + state_dim + 2 * order
    }

    pub(crate) fn new(state_dim: usize, order: usize, rows: usize) -> Self {
        let mut data = Vec::new();
        data.reserve_exact(rows * Self::width(state_dim, order));
        Self {
            state_dim,
            order,
            data,
        }
    }

    /// Plant state dimension `nx`.
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }
    /// Observer order `p + 1`.
    pub fn order(&self) -> usize {
        self.order
    }
    /// Values per row: `3 + nx + 2 (p + 1)`.
    pub fn row_len(&self) -> usize {
        Self::width(self.state_dim, self.order)
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / self.row_len()
    }
    /// `true` if no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Row `i` (panics if `i >= len()`, like slice indexing).
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.row_len();
        &self.data[i * w..(i + 1) * w]
    }
    /// Iterator over rows.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(self.row_len())
    }
    /// Column names: `t, y, u, x1.., xh1.., e1..`.
    pub fn header(&self) -> Vec<String> {
        let mut h: Vec<String> = ["t", "y", "u"].iter().map(|s| s.to_string()).collect();
        h.extend((1..=self.state_dim).map(|i| format!("x{i}")));
        h.extend((1..=self.order).map(|i| format!("xh{i}")));
        h.extend((1..=self.order).map(|i| format!("e{i}")));
        h
    }
    /// Index of the column called `name` (see [`Trajectory::header`]).
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.header().iter().position(|h| h == name)
    }
    /// All values of column `j`.
    pub fn column(&self, j: usize) -> Vec<f64> {
        self.rows().map(|r| r[j]).collect()
    }
    /// Writes a CSV with [`Trajectory::header`] and all rows (shortest round-trip decimals).
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        writeln!(w, "{}", self.header().join(","))?;
        for r in self.rows() {
            let mut first = true;
            for v in r {
                if !first {
                    w.write_all(b",")?;
                }
                first = false;
                write!(w, "{v}")?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    }
}
