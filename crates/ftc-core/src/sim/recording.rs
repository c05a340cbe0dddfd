//! Preallocated per-sample signal table: one row per control sample, one named column per signal.

/// Name and unit of one recorded column, e.g. `q2` in `rad`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ColumnSpec {
    /// E.g. `q2`, `fxtsosmo.omega_hat1`.
    pub name: String,
    /// E.g. `rad`, `N m`; `1` for flags, `code` for enumerations.
    pub unit: &'static str,
}

/// Row-major table of samples. Capacity is reserved up front so that `push_row` never
/// allocates inside the simulation loop.
#[derive(Clone, Debug)]
pub struct Recording {
    columns: Vec<ColumnSpec>,
    data: Vec<f64>,
}

impl Recording {
    /// An empty table with room for `rows` rows.
    pub fn with_capacity(columns: Vec<ColumnSpec>, rows: usize) -> Self {
        let width = columns.len();
        Self { columns, data: Vec::with_capacity(width * rows) }
    }

    /// The columns, in order.
    pub fn columns(&self) -> &[ColumnSpec] {
        &self.columns
    }

    /// Number of columns.
    pub fn width(&self) -> usize {
        self.columns.len()
    }

    /// Number of rows pushed.
    pub fn rows(&self) -> usize {
        if self.columns.is_empty() { 0 } else { self.data.len() / self.columns.len() }
    }

    /// Appends a zeroed row and returns it for the caller to fill.
    pub fn push_row(&mut self) -> &mut [f64] {
        let w = self.width();
        let start = self.data.len();
        debug_assert!(start + w <= self.data.capacity(), "recording capacity exceeded");
        self.data.resize(start + w, 0.0);
        &mut self.data[start..]
    }

    /// Row i (panics past the last row).
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.width();
        &self.data[i * w..(i + 1) * w]
    }

    /// Index of the column of that name.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// Values of one column, copied out (rows are stored contiguously, columns are not).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some(self.column_at(j))
    }

    /// Values of column j, copied out.
    pub fn column_at(&self, j: usize) -> Vec<f64> {
        let w = self.width();
        self.data.iter().skip(j).step_by(w).copied().collect()
    }
}
