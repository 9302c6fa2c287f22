//! Reading comma-separated data files: the dissertation's reference tables
//! (`../shared/reference/*.csv`) and observation files of `glidefish identify`.
//!
//! Lines starting with `#` and blank lines are comments; the first other line is the header;
//! every data line must have as many cells as the header. Cells are trimmed; a cell may be
//! double-quoted to hold commas (a quote inside doubled), as the commands write labels such as
//! `PI (K_p = 0.5, K_i = 0.1 1/s)`. Every row keeps its 1-based line number, so that a
//! message can name `file:line`.

use std::path::{Path, PathBuf};

use crate::error::{CliError, CliResult};

/// A data file: header and rows with their line numbers.
pub struct DataCsv {
    pub path: PathBuf,
    pub header: Vec<String>,
    /// (1-based line number, cells).
    pub rows: Vec<(usize, Vec<String>)>,
}

impl DataCsv {
    /// Read `dir/file`.
    pub fn read(dir: &Path, file: &str) -> CliResult<DataCsv> {
        Self::read_path(&dir.join(file))
    }

    /// Read a file. A missing or unreadable file, a file without header or data rows, and a
    /// row of the wrong width are bad input (exit 2), naming the file and line.
    pub fn read_path(path: &Path) -> CliResult<DataCsv> {
        let text = std::fs::read_to_string(path).map_err(|e| CliError::bad(format!("cannot read {}: {e}", path.display())))?;
        Self::parse(&text, path)
    }

    /// Parse the text of a file (`path` is used in messages).
    pub fn parse(text: &str, path: &Path) -> CliResult<DataCsv> {
        let path = path.to_path_buf();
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
                        return Err(CliError::bad(format!(
                            "{}:{}: {} cells, the header has {} ({})",
                            path.display(),
                            i + 1,
                            cells.len(),
                            h.len(),
                            h.join(",")
                        )));
                    }
                    rows.push((i + 1, cells));
                }
            }
        }
        let header = header.ok_or_else(|| CliError::bad(format!("{}: no header line", path.display())))?;
        if let Some((i, h)) = header.iter().enumerate().find(|(i, h)| header[..*i].contains(h)) {
            return Err(CliError::bad(format!("{}: column \"{h}\" appears twice in the header (column {})", path.display(), i + 1)));
        }
        if rows.is_empty() {
            return Err(CliError::bad(format!("{}: no data rows", path.display())));
        }
        Ok(DataCsv { path, header, rows })
    }

    /// The index of a column, or an error listing the columns.
    pub fn col(&self, name: &str) -> CliResult<usize> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| CliError::bad(format!("{}: no column \"{name}\" (columns: {})", self.path.display(), self.header.join(", "))))
    }

    /// `file:line` of a row, for messages.
    pub fn at(&self, row: &(usize, Vec<String>)) -> String {
        format!("{}:{}", self.path.display(), row.0)
    }

    /// A finite number in column `name` of `row`.
    pub fn num(&self, row: &(usize, Vec<String>), name: &str) -> CliResult<f64> {
        let c = self.col(name)?;
        let s = &row.1[c];
        parse_number(s).ok_or_else(|| CliError::bad(format!("{}: column {name}: \"{s}\" is not a number", self.at(row))))
    }

    /// The text in column `name` of `row`.
    pub fn text<'a>(&self, row: &'a (usize, Vec<String>), name: &str) -> CliResult<&'a str> {
        Ok(&row.1[self.col(name)?])
    }

    /// Column `name` as numbers, NaN where a cell is not a finite number (results files,
    /// where an empty or NaN cell means "not computed").
    pub fn nums(&self, name: &str) -> CliResult<Vec<f64>> {
        let c = self.col(name)?;
        Ok(self.rows.iter().map(|r| parse_number(&r.1[c]).unwrap_or(f64::NAN)).collect())
    }

    /// Column `name` as text.
    pub fn texts(&self, name: &str) -> CliResult<Vec<String>> {
        let c = self.col(name)?;
        Ok(self.rows.iter().map(|r| r.1[c].clone()).collect())
    }

    /// The index of the first row whose columns equal the values (to 1e-6).
    pub fn find(&self, at: &[(&str, f64)]) -> CliResult<Option<usize>> {
        let cols: Vec<(Vec<f64>, f64)> = at.iter().map(|(c, v)| self.nums(c).map(|n| (n, *v))).collect::<CliResult<_>>()?;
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
        let p = Path::new("t.csv");
        let d = DataCsv::parse("# c\n\na,b\n1,2\n# mid\n3, 4\n", p).unwrap();
        assert_eq!(d.header, ["a", "b"]);
        assert_eq!(d.rows.len(), 2);
        assert_eq!(d.rows[1].0, 6);
        assert_eq!(d.num(&d.rows[1], "b").unwrap(), 4.0);
        assert!(d.num(&d.rows[1], "c").unwrap_err().to_string().contains("columns: a, b"));
        let e = DataCsv::parse("a,b\n1,2,3\n", p).err().unwrap().to_string();
        assert!(e.starts_with("t.csv:2: 3 cells"), "{e}");
        assert!(DataCsv::parse("a,a\n1,2\n", p).err().unwrap().to_string().contains("appears twice"));
        assert!(DataCsv::parse("a,b\n", p).err().unwrap().to_string().contains("no data rows"));
        assert_eq!(parse_number("\u{2212}1.5"), Some(-1.5));
        assert_eq!(parse_number("inf"), None);
    }
}
