//! Comma-separated data with units in the column names: the dissertation's reference tables
//! ([`crate::reference`]) and the observation files of identification
//! ([`crate::identify::file`]). This module parses text; reading the file is the caller's.
//!
//! Lines starting with `#` and blank lines are comments; the first other line is the header;
//! every data line must have as many cells as the header. Cells are trimmed; a cell may be
//! double-quoted to hold commas (a quote inside doubled), as the commands write labels such as
//! `PI (K_p = 0.5, K_i = 0.1 1/s)`. Every row keeps its 1-based line number, so that a
//! message can name `origin:line` (the origin is the file's path, or a name for embedded text).
//!
//! ```
//! use glidefish::datafile::DataFile;
//! let d = DataFile::parse("# a comment\nm0_g,V_m_s\n25,0.264\n", "t.csv").unwrap();
//! assert_eq!(d.num(&d.rows[0], "V_m_s").unwrap(), 0.264);
//! assert_eq!(d.at(&d.rows[0]), "t.csv:3");
//! ```

/// One data line: its 1-based line number and its cells (trimmed, unquoted).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub line: usize,
    pub cells: Vec<String>,
}

/// A data file: where it comes from, its header and its rows.
#[derive(Debug, Clone, PartialEq)]
pub struct DataFile {
    /// The file's path or name, as messages show it.
    pub origin: String,
    pub header: Vec<String>,
    pub rows: Vec<Row>,
}

/// What is wrong with a data file; every variant names the origin (and the line where there
/// is one).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataFileError {
    #[error("{origin}:{line}: {cells} cells, the header has {} ({})", header.len(), header.join(","))]
    RowWidth { origin: String, line: usize, cells: usize, header: Vec<String> },
    #[error("{origin}: no header line")]
    NoHeader { origin: String },
    #[error("{origin}: column \"{name}\" appears twice in the header (column {column})")]
    DuplicateColumn { origin: String, name: String, column: usize },
    #[error("{origin}: no data rows")]
    NoRows { origin: String },
    #[error("{origin}: no column \"{name}\" (columns: {})", columns.join(", "))]
    NoColumn { origin: String, name: String, columns: Vec<String> },
    #[error("{origin}:{line}: column {column}: \"{text}\" is not a number")]
    NotANumber { origin: String, line: usize, column: String, text: String },
    /// A cell outside the values a table allows (e.g. Table 4.1's `wings`).
    #[error("{origin}:{line}: {column} must be {allowed} (got \"{text}\")")]
    NotAllowed { origin: String, line: usize, column: String, text: String, allowed: &'static str },
}

impl DataFile {
    /// Parse the text of a file (`origin` names it in messages). A file without header or
    /// data rows, a header naming a column twice, and a row of the wrong width are errors.
    pub fn parse(text: &str, origin: &str) -> Result<DataFile, DataFileError> {
        let origin = origin.to_string();
        let mut header: Option<Vec<String>> = None;
        let mut rows = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim().trim_start_matches('\u{feff}');
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let cells: Vec<String> = split_cells(line).into_iter().map(|c| c.trim().to_string()).collect();
            match header {
                None => header = Some(cells),
                Some(ref h) => {
                    if cells.len() != h.len() {
                        return Err(DataFileError::RowWidth { origin, line: i + 1, cells: cells.len(), header: h.clone() });
                    }
                    rows.push(Row { line: i + 1, cells });
                }
            }
        }
        let header = header.ok_or_else(|| DataFileError::NoHeader { origin: origin.clone() })?;
        if let Some((i, h)) = header.iter().enumerate().find(|(i, h)| header[..*i].contains(h)) {
            return Err(DataFileError::DuplicateColumn { origin, name: h.clone(), column: i + 1 });
        }
        if rows.is_empty() {
            return Err(DataFileError::NoRows { origin });
        }
        Ok(DataFile { origin, header, rows })
    }

    /// The index of a column, or an error listing the columns.
    pub fn col(&self, name: &str) -> Result<usize, DataFileError> {
        self.header.iter().position(|h| h == name).ok_or_else(|| DataFileError::NoColumn {
            origin: self.origin.clone(),
            name: name.to_string(),
            columns: self.header.clone(),
        })
    }

    /// `origin:line` of a row, for messages.
    pub fn at(&self, row: &Row) -> String {
        format!("{}:{}", self.origin, row.line)
    }

    /// The file name of the origin (its last path component), for labels.
    pub fn file_name(&self) -> &str {
        self.origin.rsplit(['/', '\\']).next().filter(|f| !f.is_empty()).unwrap_or(&self.origin)
    }

    /// A finite number in column `name` of `row`.
    pub fn num(&self, row: &Row, name: &str) -> Result<f64, DataFileError> {
        let s = &row.cells[self.col(name)?];
        parse_number(s).ok_or_else(|| self.not_a_number(row, name, s))
    }

    /// A finite number in column `name` of `row`, or `None` for an empty cell.
    pub fn opt_num(&self, row: &Row, name: &str) -> Result<Option<f64>, DataFileError> {
        let s = &row.cells[self.col(name)?];
        if s.is_empty() {
            return Ok(None);
        }
        parse_number(s).map(Some).ok_or_else(|| self.not_a_number(row, name, s))
    }

    /// The error for a cell that should be a number.
    pub fn not_a_number(&self, row: &Row, column: &str, text: &str) -> DataFileError {
        DataFileError::NotANumber { origin: self.origin.clone(), line: row.line, column: column.to_string(), text: text.to_string() }
    }

    /// The text in column `name` of `row`.
    pub fn text<'a>(&self, row: &'a Row, name: &str) -> Result<&'a str, DataFileError> {
        Ok(&row.cells[self.col(name)?])
    }

    /// Column `name` as numbers, NaN where a cell is not a finite number (results files,
    /// where an empty or NaN cell means "not computed").
    pub fn nums(&self, name: &str) -> Result<Vec<f64>, DataFileError> {
        let c = self.col(name)?;
        Ok(self.rows.iter().map(|r| parse_number(&r.cells[c]).unwrap_or(f64::NAN)).collect())
    }

    /// Column `name` as text.
    pub fn texts(&self, name: &str) -> Result<Vec<String>, DataFileError> {
        let c = self.col(name)?;
        Ok(self.rows.iter().map(|r| r.cells[c].clone()).collect())
    }

    /// The index of the first row whose columns equal the values (to 1e-6).
    pub fn find(&self, at: &[(&str, f64)]) -> Result<Option<usize>, DataFileError> {
        let cols: Vec<(Vec<f64>, f64)> = at.iter().map(|(c, v)| self.nums(c).map(|n| (n, *v))).collect::<Result<_, _>>()?;
        Ok((0..self.rows.len()).find(|&i| cols.iter().all(|(n, v)| (n[i] - v).abs() < 1e-6)))
    }
}

/// The cells of one CSV line: commas separate, double quotes protect commas, `""` inside
/// quotes is a quote.
pub fn split_cells(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    let mut cell = String::new();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                cell.push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(std::mem::take(&mut cell)),
            (c, _) => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// A finite decimal number (a Unicode minus sign is accepted).
pub fn parse_number(s: &str) -> Option<f64> {
    s.trim().replace('\u{2212}', "-").parse::<f64>().ok().filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_header_rows_and_errors() {
        let d = DataFile::parse("# c\n\na,b\n1,2\n# mid\n3, 4\n", "t.csv").unwrap();
        assert_eq!(d.header, ["a", "b"]);
        assert_eq!(d.rows.len(), 2);
        assert_eq!(d.rows[1].line, 6);
        assert_eq!(d.num(&d.rows[1], "b").unwrap(), 4.0);
        assert!(d.num(&d.rows[1], "c").unwrap_err().to_string().contains("columns: a, b"));
        let e = DataFile::parse("a,b\n1,2,3\n", "t.csv").err().unwrap().to_string();
        assert!(e.starts_with("t.csv:2: 3 cells, the header has 2 (a,b)"), "{e}");
        assert!(DataFile::parse("a,a\n1,2\n", "t.csv").err().unwrap().to_string().contains("appears twice"));
        assert!(DataFile::parse("a,b\n", "t.csv").err().unwrap().to_string().contains("no data rows"));
        assert_eq!(parse_number("\u{2212}1.5"), Some(-1.5));
        assert_eq!(parse_number("inf"), None);
    }

    #[test]
    fn quoted_cells_empty_cells_and_names() {
        let d = DataFile::parse("a,b,c\n1,\"x, \"\"y\"\"\",NaN\n2,z,\n", "dir/t.csv").unwrap();
        assert_eq!(d.texts("b").unwrap(), ["x, \"y\"", "z"]);
        assert!(d.nums("c").unwrap()[0].is_nan());
        assert_eq!(d.opt_num(&d.rows[1], "c").unwrap(), None);
        assert!(d.opt_num(&d.rows[0], "c").unwrap_err().to_string().contains("dir/t.csv:2: column c: \"NaN\" is not a number"));
        assert_eq!(d.find(&[("a", 2.0)]).unwrap(), Some(1));
        assert_eq!(d.file_name(), "t.csv");
    }
}
