//! Measured spray patterns: the relative flux of a gun over its zone, as
//! spray-pattern rigs (patternators) give it, on a grid of cells over the
//! zone's bounding box.
//!
//! The file is CSV: one line per row of cells, from the zone's `-minor`
//! edge to its `+minor` edge; one value per cell along the row, from the
//! `-major` edge to the `+major` edge; values are relative fluxes (any
//! unit, 0 or more, not all 0). Empty lines and lines starting with `#` are
//! skipped. A pixel of the zone takes the flux at its centre, bilinearly
//! interpolated between the cells' centres (held constant beyond the outer
//! ones); the weights are then scaled, as for the Gaussian pattern, so that
//! the gun sprays what a uniform gun of the same zone and rate sprays.

use std::path::Path;

use crate::spray::zone::ZoneGrid;
use crate::CoatingError;

/// A measured pattern: `rows` x `columns` relative fluxes, row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredPattern {
    /// Cells along the minor axis.
    pub rows: usize,
    /// Cells along the major axis.
    pub columns: usize,
    /// The fluxes, row by row.
    pub flux: Vec<f64>,
}

/// Reads a pattern file (see the module doc); errors name the file, the
/// line and the fix.
pub fn read_pattern_csv(path: &Path) -> Result<MeasuredPattern, CoatingError> {
    let name = path.display().to_string();
    let problem = |line: usize, problem: String| CoatingError::PatternFile {
        path: name.clone(),
        line,
        problem,
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| problem(0, format!("cannot read it ({e}); check `pattern_file`")))?;
    let (mut flux, mut columns, mut rows) = (Vec::new(), 0usize, 0usize);
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut count = 0;
        for (c, field) in line.split(',').enumerate() {
            let value: f64 = field.trim().parse().map_err(|_| {
                problem(
                    k + 1,
                    format!("value {} `{}` is not a number", c + 1, field.trim()),
                )
            })?;
            if !(value.is_finite() && value >= 0.0) {
                return Err(problem(
                    k + 1,
                    format!(
                        "value {} = {value}: fluxes must be finite and 0 or more",
                        c + 1
                    ),
                ));
            }
            flux.push(value);
            count += 1;
        }
        if rows > 0 && count != columns {
            return Err(problem(
                k + 1,
                format!("{count} values, but the first row has {columns}; every row needs as many"),
            ));
        }
        columns = count;
        rows += 1;
    }
    if rows == 0 {
        return Err(problem(
            0,
            "no rows of fluxes: one line per row of cells, values separated by commas".into(),
        ));
    }
    if flux.iter().all(|&f| f == 0.0) {
        return Err(problem(
            0,
            "every flux is 0: the gun would spray nothing".into(),
        ));
    }
    Ok(MeasuredPattern {
        rows,
        columns,
        flux,
    })
}

impl MeasuredPattern {
    /// The flux at image point (`x`, `y`) of a zone with semi-axes `a` and
    /// `b` (m), bilinear between the cells' centres.
    pub fn flux_at(&self, x: f64, y: f64, a: f64, b: f64) -> f64 {
        let along = |t: f64, half: f64, n: usize| {
            let f = ((t + half) / (2.0 * half) * n as f64 - 0.5).clamp(0.0, (n - 1) as f64);
            let low = (f.floor() as usize).min(n - 1);
            let high = (low + 1).min(n - 1);
            (low, high, f - low as f64)
        };
        let (c0, c1, fc) = along(x, a, self.columns);
        let (r0, r1, fr) = along(y, b, self.rows);
        let at = |r: usize, c: usize| self.flux[r * self.columns + c];
        let low = at(r0, c0) * (1.0 - fc) + at(r0, c1) * fc;
        let high = at(r1, c0) * (1.0 - fc) + at(r1, c1) * fc;
        low * (1.0 - fr) + high * fr
    }

    /// The weight of every pixel of `grid` (see
    /// [`ZoneGrid::pattern_weights`]).
    pub fn weights(&self, grid: &ZoneGrid) -> Vec<f64> {
        let (a, b) = (grid.semi_major_m, grid.semi_minor_m);
        grid.pattern_weights(|x, y| self.flux_at(x, y, a, b))
    }
}
