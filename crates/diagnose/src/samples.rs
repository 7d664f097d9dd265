//! The lab samples of a case: read from CSV or MCAP (one JSON channel `/lab/samples`),
//! checked (columns, units, NaN, monotonic time, enough samples) and screened for spikes.

use std::path::Path;

/// Columns of a recording, by name, SI units.
#[derive(Clone, Debug, Default)]
pub struct Samples {
    /// Column names in file order.
    pub names: Vec<String>,
    /// Column values, one Vec per column.
    pub columns: Vec<Vec<f64>>,
}

/// The fewest samples a diagnosis works with.
pub const MIN_SAMPLES: usize = 50;

/// The most samples a diagnosis reads (a force curve or a tribometer run holds 10⁴–10⁵;
/// every candidate's fit costs time in proportion): decimate a longer recording first.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Whether a header cell looks like a column name (not the first line of some other file,
/// which an error message would otherwise echo).
fn plausible_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || " _-./()[]%".contains(c))
}

impl Samples {
    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[k])
    }

    /// A copy with column `name` replaced by `values`; None when there is no such column.
    pub fn with_column(&self, name: &str, values: &[f64]) -> Option<Samples> {
        let k = self.names.iter().position(|n| n == name)?;
        let mut copy = self.clone();
        copy.columns[k] = values.to_vec();
        Some(copy)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Check that `required` columns exist, hold finite values, that `time_s` increases and
    /// that there are enough samples; `limits` are (column, largest plausible |value| in SI).
    pub fn check(
        &self,
        file: &Path,
        required: &[&str],
        limits: &[(&str, f64)],
    ) -> Result<(), String> {
        let f = file.display();
        for name in required {
            if self.column(name).is_none() {
                return Err(format!(
                    "{f}: missing column `{name}` (has: {}; needs: {})",
                    self.names.join(", "),
                    required.join(", ")
                ));
            }
        }
        if self.len() < MIN_SAMPLES {
            return Err(format!(
                "{f}: {} samples; a diagnosis needs at least {MIN_SAMPLES}",
                self.len()
            ));
        }
        for (name, column) in self.names.iter().zip(&self.columns) {
            if let Some(i) = column.iter().position(|v| !v.is_finite()) {
                return Err(format!(
                    "{f}: sample {} (data row {}) of `{name}` is {} — not a number",
                    i,
                    i + 1,
                    column[i]
                ));
            }
        }
        let t = self.column("time_s").unwrap_or(&[]);
        if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "{f}: time_s does not increase at sample {} ({} s after {} s)",
                i + 1,
                t[i + 1],
                t[i]
            ));
        }
        for (name, limit) in limits {
            let Some(c) = self.column(name) else { continue };
            let largest = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if largest > *limit {
                return Err(format!(
                    "{f}: `{name}` reaches {largest:e}, more than a plausible {limit:e} in SI units — is it in another unit (nm, mm, mN)?"
                ));
            }
        }
        Ok(())
    }
}

/// Read a CSV (header row of column names, then numbers) or an MCAP recording.
pub fn read_samples(path: &Path) -> Result<Samples, String> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("mcap") => read_mcap(path),
        _ => {
            let text =
                std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            parse_csv(&text, path)
        }
    }
}

/// Parse CSV text; a malformed cell is an error naming its line and column.
pub fn parse_csv(text: &str, path: &Path) -> Result<Samples, String> {
    // a spreadsheet's UTF-8 byte-order mark is not part of the first column's name
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(format!("{}: empty file", path.display()));
    };
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    if !names.iter().all(|n| plausible_name(n)) {
        return Err(format!(
            "{}:1: the first line is not a header of column names; expected a CSV whose first row names the columns, e.g. `time_s,depth_m,force_N`",
            path.display()
        ));
    }
    let mut columns = vec![Vec::new(); names.len()];
    for (row, (number, line)) in lines.enumerate() {
        if row == MAX_SAMPLES {
            return Err(format!(
                "{}: more than {MAX_SAMPLES} samples; decimate the recording (every k-th row) or cut it to the test",
                path.display()
            ));
        }
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            return Err(format!(
                "{}:{}: {} cells, the header has {} ({})",
                path.display(),
                number + 1,
                cells.len(),
                names.len(),
                names.join(", ")
            ));
        }
        for (k, cell) in cells.iter().enumerate() {
            let v: f64 = cell.trim().parse().map_err(|_| {
                format!(
                    "{}:{}: column `{}` = {:?} is not a number",
                    path.display(),
                    number + 1,
                    names[k],
                    cell.trim()
                )
            })?;
            columns[k].push(v);
        }
    }
    Ok(Samples { names, columns })
}

fn read_mcap(path: &Path) -> Result<Samples, String> {
    let recording =
        tribodem_io::read::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut samples = Samples::default();
    let mut rows = 0usize;
    for m in recording.topic("/lab/samples") {
        if rows == MAX_SAMPLES {
            return Err(format!(
                "{}: more than {MAX_SAMPLES} samples on /lab/samples; decimate the recording first",
                path.display()
            ));
        }
        let value: serde_json::Value = serde_json::from_slice(&m.data).map_err(|e| {
            format!(
                "{}: message {rows} of /lab/samples is not JSON: {e}",
                path.display()
            )
        })?;
        let Some(object) = value.as_object() else {
            return Err(format!(
                "{}: message {rows} of /lab/samples is not a JSON object",
                path.display()
            ));
        };
        if rows == 0 {
            samples.names = object.keys().cloned().collect();
            samples.columns = vec![Vec::new(); samples.names.len()];
        }
        for (k, name) in samples.names.iter().enumerate() {
            let v = object.get(name).and_then(|v| v.as_f64()).ok_or_else(|| {
                format!(
                    "{}: message {rows} of /lab/samples has no number `{name}`",
                    path.display()
                )
            })?;
            samples.columns[k].push(v);
        }
        rows += 1;
    }
    if rows == 0 {
        return Err(format!(
            "{}: no messages on /lab/samples (channels: {:?})",
            path.display(),
            recording.channels.keys().collect::<Vec<_>>()
        ));
    }
    if !recording.is_complete() {
        eprintln!(
            "warning: {} is truncated; {rows} samples read up to the last complete chunk",
            path.display()
        );
    }
    Ok(samples)
}

/// Indices of isolated spikes in `y`: samples further than `threshold` robust standard
/// deviations from the median of their 7 neighbours. A step (a snap-off) is not a spike: the
/// running median follows it.
pub fn spikes(y: &[f64], threshold: f64) -> Vec<usize> {
    let n = y.len();
    let mut dev = Vec::with_capacity(n);
    for i in 0..n {
        let lo = i.saturating_sub(3);
        let hi = (i + 4).min(n);
        let mut w: Vec<f64> = y[lo..hi].to_vec();
        dev.push(y[i] - crate::stats::median(&mut w));
    }
    let sigma = crate::stats::robust_sigma(&dev);
    if sigma <= 0.0 {
        return Vec::new();
    }
    (0..n)
        .filter(|&i| dev[i].abs() > threshold * sigma)
        .collect()
}
