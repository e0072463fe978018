//! Tabulated body profiles (docs/model.md §2.4): the half-width a and half-height b
//! of the elliptic sections (docs/model.md §2, §3-D 2) read from a CSV
//! table instead of the parametric head-and-taper shape.
//!
//! The format: a header line naming the three columns `s`, `half_width`,
//! `half_height` (in any order, no other column), then one row per section:
//! s = X/L, strictly increasing, the first row at s = 0 and the last at s = 1
//! exactly; the half-axes as fractions of the body length L, finite and >= 0.
//! At least two rows. Lines starting with `#` are comments (anywhere, also
//! before the header) and blank lines are skipped; spaces around values are
//! ignored. Between rows the
//! half-axes are interpolated linearly in s.
//!
//! Every error names the table (its file or shipped name), the line and the
//! problem; a table once parsed is checked again by [`BodyProfile::check`]
//! when it comes back from a snapshot or a configuration file.
use std::path::Path;

use serde::{Deserialize, Serialize};

/// The three columns, in the order the error messages list them.
pub const COLUMNS: [&str; 3] = ["s", "half_width", "half_height"];

/// A section table: rows sorted by s, values as fractions of the body length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyProfile {
    /// Where the table came from (a shipped profile's name or a file path), for messages.
    pub source: String,
    /// s = X/L at each row, strictly increasing from 0 to 1.
    pub s: Vec<f64>,
    /// a/L at each row.
    pub half_width: Vec<f64>,
    /// b/L at each row.
    pub half_height: Vec<f64>,
}

/// What is wrong with a table, and where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("body profile {table}{}: {problem}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
pub struct ProfileError {
    /// The file path or shipped name.
    pub table: String,
    /// The 1-based line of the file, when the problem is on one line.
    pub line: Option<u64>,
    pub problem: String,
}

/// The head of a tabulated body (docs/model.md (2.5)): it ends where the section area
/// a b is largest; its semi-axes are taken there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TabulatedHead {
    /// s_h = l_h / L: where the area is largest.
    pub s: f64,
    /// a_h / L and b_h / L at s_h.
    pub half_width: f64,
    pub half_height: f64,
}

impl BodyProfile {
    /// Reads and parses a CSV file; the error of an unreadable file names it.
    pub fn read(path: &Path) -> Result<Self, ProfileError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ProfileError {
            table: source.clone(),
            line: None,
            problem: format!("cannot read the file: {e}"),
        })?;
        Self::parse(&source, &text)
    }

    /// Parses CSV text; `source` names it in errors.
    pub fn parse(source: &str, text: &str) -> Result<Self, ProfileError> {
        let error = |line: Option<u64>, problem: String| ProfileError {
            table: source.to_owned(),
            line,
            problem,
        };
        // Comments and blank lines are dropped here, not by the csv reader,
        // which would not count them in its line numbers.
        let (kept, lines) = without_comments(text);
        let file_line =
            |kept_line: Option<u64>| kept_line.and_then(|l| lines.get(l as usize - 1).copied());
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(true)
            .from_reader(kept.as_bytes());
        let header_line = lines.first().copied();
        let header = reader
            .headers()
            .map_err(|e| error(header_line, format!("unreadable header: {e}")))?
            .clone();
        if header.iter().all(str::is_empty) {
            return Err(error(
                None,
                format!("no header line (expected {})", COLUMNS.join(",")),
            ));
        }
        let order = column_order(&header).map_err(|p| error(header_line, p))?;
        let mut profile = BodyProfile {
            source: source.to_owned(),
            s: Vec::new(),
            half_width: Vec::new(),
            half_height: Vec::new(),
        };
        for record in reader.records() {
            let record = record.map_err(|e| {
                let line = file_line(e.position().map(|p| p.line()));
                error(line, format!("unreadable row: {e}"))
            })?;
            let line = file_line(record.position().map(|p| p.line()));
            if record.len() != COLUMNS.len() {
                return Err(error(
                    line,
                    format!("{} values, the header has {}", record.len(), COLUMNS.len()),
                ));
            }
            let mut row = [0.0; 3];
            for (k, &i) in order.iter().enumerate() {
                row[k] = number(COLUMNS[k], &record[i]).map_err(|p| error(line, p))?;
            }
            profile.push_row(row).map_err(|p| error(line, p))?;
        }
        profile.check_ends().map_err(|p| error(None, p))?;
        Ok(profile)
    }

    /// Appends a row after checking it against the previous one.
    fn push_row(&mut self, [s, a, b]: [f64; 3]) -> Result<(), String> {
        if !(0.0..=1.0).contains(&s) {
            return Err(format!("s = {s} lies outside [0, 1]"));
        }
        if let Some(&previous) = self.s.last()
            && s <= previous
        {
            return Err(format!(
                "s = {s} does not increase (the row before has s = {previous})"
            ));
        }
        for (name, value) in [(COLUMNS[1], a), (COLUMNS[2], b)] {
            if value < 0.0 {
                return Err(format!("{name} = {value} is negative"));
            }
        }
        self.s.push(s);
        self.half_width.push(a);
        self.half_height.push(b);
        Ok(())
    }

    /// The whole-table rules: enough rows, from 0 to 1, a body with volume.
    fn check_ends(&self) -> Result<(), String> {
        let n = self.s.len();
        if n < 2 {
            return Err(format!("{n} rows; at least 2 are needed (s = 0 and s = 1)"));
        }
        if self.s[0] != 0.0 {
            return Err(format!(
                "the first row has s = {}; the table must start at the nose, s = 0",
                self.s[0]
            ));
        }
        if self.s[n - 1] != 1.0 {
            return Err(format!(
                "the last row has s = {}; the table must end at the tail tip, s = 1",
                self.s[n - 1]
            ));
        }
        let thickest = self.head();
        if thickest.half_width * thickest.half_height == 0.0 {
            return Err("every section has zero area: the body has no volume".into());
        }
        Ok(())
    }

    /// Re-checks a table that did not come from [`BodyProfile::parse`] (a
    /// snapshot, a configuration file): the same rules, without line numbers.
    pub fn check(&self) -> Result<(), ProfileError> {
        let error = |problem: String| ProfileError {
            table: self.source.clone(),
            line: None,
            problem,
        };
        let n = self.s.len();
        if self.half_width.len() != n || self.half_height.len() != n {
            return Err(error("the columns have different lengths".into()));
        }
        let mut copy = BodyProfile {
            source: self.source.clone(),
            s: Vec::with_capacity(n),
            half_width: Vec::with_capacity(n),
            half_height: Vec::with_capacity(n),
        };
        for i in 0..n {
            let row = [self.s[i], self.half_width[i], self.half_height[i]];
            if let Some(k) = row.iter().position(|v| !v.is_finite()) {
                return Err(error(format!(
                    "row {}: {} = {} is not finite",
                    i + 1,
                    COLUMNS[k],
                    row[k]
                )));
            }
            copy.push_row(row)
                .map_err(|p| error(format!("row {}: {p}", i + 1)))?;
        }
        copy.check_ends().map_err(error)
    }

    /// (a/L, b/L) at s = X/L, linearly interpolated; s is clamped to [0, 1].
    pub fn half_axes_at(&self, s: f64) -> (f64, f64) {
        let s = s.clamp(0.0, 1.0);
        // The segment [s_i, s_i+1] holding s: i = (number of rows with s_j <= s) - 1.
        let i = self
            .s
            .partition_point(|&sj| sj <= s)
            .saturating_sub(1)
            .min(self.s.len() - 2);
        let t = (s - self.s[i]) / (self.s[i + 1] - self.s[i]);
        // This form returns a row's values exactly at t = 0 and t = 1.
        let lerp = |v: &[f64]| v[i] * (1.0 - t) + v[i + 1] * t;
        (lerp(&self.half_width), lerp(&self.half_height))
    }

    /// Where the section area a b is largest (the head's end, docs/model.md (2.5)). On
    /// each segment a b is a quadratic in s, so its maximum is at a row or at
    /// the vertex of a concave segment; the first maximum from the nose wins.
    pub fn head(&self) -> TabulatedHead {
        let area = |s: f64| {
            let (a, b) = self.half_axes_at(s);
            a * b
        };
        let mut best = 0.0;
        let mut best_area = area(0.0);
        for i in 0..self.s.len() - 1 {
            let mut candidates = vec![self.s[i + 1]];
            candidates.extend(concave_vertex(self, i));
            for s in candidates {
                let value = area(s);
                if value > best_area {
                    best = s;
                    best_area = value;
                }
            }
        }
        let (half_width, half_height) = self.half_axes_at(best);
        TabulatedHead {
            s: best,
            half_width,
            half_height,
        }
    }

    /// The largest half-height b/L of the table.
    pub fn max_half_height(&self) -> f64 {
        self.half_height.iter().copied().fold(0.0, f64::max)
    }
}

/// The vertex of a b on segment i when the product is concave there and the
/// vertex lies strictly inside.
fn concave_vertex(p: &BodyProfile, i: usize) -> Option<f64> {
    let ds = p.s[i + 1] - p.s[i];
    let (a0, b0) = (p.half_width[i], p.half_height[i]);
    let da = (p.half_width[i + 1] - a0) / ds;
    let db = (p.half_height[i + 1] - b0) / ds;
    // a b = a0 b0 + (a0 db + b0 da) t + da db t^2, t = s - s_i.
    let curvature = da * db;
    if curvature >= 0.0 {
        return None;
    }
    let t = -(a0 * db + b0 * da) / (2.0 * curvature);
    (t > 0.0 && t < ds).then(|| p.s[i] + t)
}

/// The text without its comment (`#`) and blank lines, and the 1-based file
/// line of each line kept.
fn without_comments(text: &str) -> (String, Vec<u64>) {
    let mut kept = String::with_capacity(text.len());
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        kept.push_str(line);
        kept.push('\n');
        lines.push(i as u64 + 1);
    }
    (kept, lines)
}

/// For each of [`COLUMNS`], its index in the header.
fn column_order(header: &csv::StringRecord) -> Result<[usize; 3], String> {
    let expected = COLUMNS.join(",");
    if let Some(unknown) = header.iter().find(|h| !COLUMNS.contains(h)) {
        return Err(format!(
            "unknown column '{unknown}' (the header must be {expected})"
        ));
    }
    let mut order = [0; 3];
    for (k, name) in COLUMNS.iter().enumerate() {
        let found: Vec<usize> = (0..header.len()).filter(|&i| &header[i] == *name).collect();
        match found[..] {
            [i] => order[k] = i,
            [] => {
                return Err(format!(
                    "missing column '{name}' (the header must be {expected})"
                ));
            }
            _ => return Err(format!("column '{name}' appears twice")),
        }
    }
    Ok(order)
}

fn number(column: &str, text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!("{column} = {v} is not finite")),
        Err(_) => Err(format!("{column} = '{text}' is not a number")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "# a comment\ns,half_width,half_height\n0,0,0\n0.5,0.04,0.06\n1,0.01,0.04\n";

    fn problem(text: &str) -> ProfileError {
        BodyProfile::parse("test.csv", text).unwrap_err()
    }

    #[test]
    fn a_good_table_parses_and_interpolates_linearly() {
        let p = BodyProfile::parse("test.csv", GOOD).unwrap();
        assert_eq!(p.s, [0.0, 0.5, 1.0]);
        assert_eq!(p.half_axes_at(0.5), (0.04, 0.06));
        let (a, b) = p.half_axes_at(0.75);
        assert!((a - 0.025).abs() < 1e-15 && (b - 0.05).abs() < 1e-15);
        assert_eq!(p.half_axes_at(1.0), (0.01, 0.04));
        assert_eq!(p.half_axes_at(0.0), (0.0, 0.0));
        p.check().unwrap();
    }

    #[test]
    fn columns_may_come_in_any_order_with_spaces() {
        let p = BodyProfile::parse(
            "t",
            "half_height , s, half_width\n0.0, 0, 0\n0.04 ,1, 0.01\n",
        )
        .unwrap();
        assert_eq!(p.half_width, [0.0, 0.01]);
        assert_eq!(p.half_height, [0.0, 0.04]);
    }

    #[test]
    fn every_error_names_the_file_the_line_and_the_problem() {
        let cases: &[(&str, Option<u64>, &str)] = &[
            (
                "s,half_width,half_height\n0,0,0\n0.6,1,1\n0.5,1,1\n1,0,0\n",
                Some(4),
                "does not increase",
            ),
            (
                "s,half_width,half_height\n0,0,0\n1.5,1,1\n",
                Some(3),
                "outside [0, 1]",
            ),
            (
                "s,half_width,half_height\n0,0,0\n0.5,-0.1,1\n1,0,0\n",
                Some(3),
                "half_width = -0.1 is negative",
            ),
            (
                "s,half_width,half_height\n0,0,0\n0.5,abc,1\n1,0,0\n",
                Some(3),
                "half_width = 'abc' is not a number",
            ),
            (
                "s,half_width,half_height\n0,0,0\n0.5,1\n1,0,0\n",
                Some(3),
                "2 values",
            ),
            (
                "# c\ns,half_widht,half_height\n0,0,0\n1,1,1\n",
                Some(2),
                "unknown column 'half_widht'",
            ),
            (
                "s,half_width\n0,0\n1,1\n",
                Some(1),
                "missing column 'half_height'",
            ),
            (
                "s,half_width,half_height\n0,0,0\n",
                None,
                "1 rows; at least 2",
            ),
            (
                "s,half_width,half_height\n0.1,1,1\n1,1,1\n",
                None,
                "must start at the nose",
            ),
            (
                "s,half_width,half_height\n0,1,1\n0.9,1,1\n",
                None,
                "must end at the tail tip",
            ),
            (
                "s,half_width,half_height\n0,0,1\n1,0,1\n",
                None,
                "no volume",
            ),
            ("", None, "no header line"),
            (
                "s,half_width,half_height\n0,0,0\n0.5,nan,1\n1,0,0\n",
                Some(3),
                "not finite",
            ),
            (
                "# c\ns,half_width,half_height\n0,0,0\n# mid\n\n0.5,-1,1\n1,0,0\n",
                Some(6),
                "negative",
            ),
        ];
        for (text, line, what) in cases {
            let e = problem(text);
            let message = e.to_string();
            assert_eq!(e.line, *line, "{text:?}: {message}");
            assert!(message.contains("test.csv"), "{message}");
            assert!(message.contains(what), "{text:?}: {message}");
            if let Some(l) = line {
                assert!(message.contains(&format!("line {l}")), "{message}");
            }
        }
    }

    #[test]
    fn an_unreadable_file_is_named() {
        let e = BodyProfile::read(Path::new("/nonexistent/body.csv")).unwrap_err();
        let message = e.to_string();
        assert!(
            message.contains("/nonexistent/body.csv") && message.contains("cannot read"),
            "{message}"
        );
    }

    #[test]
    fn the_head_ends_where_the_area_is_largest_even_inside_a_segment() {
        let p = BodyProfile::parse("t", GOOD).unwrap();
        let h = p.head();
        assert_eq!((h.s, h.half_width, h.half_height), (0.5, 0.04, 0.06));
        // a rises while b falls on one segment: a b = s (1 - s) peaks at s = 1/2.
        let q = BodyProfile::parse("t", "s,half_width,half_height\n0,0,1\n1,1,0\n").unwrap();
        let h = q.head();
        assert!((h.s - 0.5).abs() < 1e-15, "{h:?}");
        assert!((h.half_width - 0.5).abs() < 1e-15 && (h.half_height - 0.5).abs() < 1e-15);
    }

    #[test]
    fn check_refuses_what_parse_refuses() {
        let mut p = BodyProfile::parse("t", GOOD).unwrap();
        p.s[1] = 1.0;
        let e = p.check().unwrap_err().to_string();
        assert!(
            e.contains("row 3") && e.contains("does not increase"),
            "{e}"
        );
        let mut p = BodyProfile::parse("t", GOOD).unwrap();
        p.half_height.pop();
        assert!(p.check().is_err());
        let mut p = BodyProfile::parse("t", GOOD).unwrap();
        p.half_width[2] = f64::INFINITY;
        assert!(p.check().unwrap_err().to_string().contains("not finite"));
    }
}
