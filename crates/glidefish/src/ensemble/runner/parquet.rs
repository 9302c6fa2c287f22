//! Parquet output (feature `parquet`): a streaming writer of f64 tables with the low-level
//! column writer of the `parquet` crate (no arrow), the sink that writes an ensemble's typed
//! rows with it, and a reader of such tables.
//!
//! [`ParquetFile`] buffers at most one row group (`rows_per_group` rows) and writes it out
//! when full, so that memory stays flat however many rows are written (ensembles of millions
//! of rows). The file is written through [`crate::files::output::OutputFile`]: under a hidden
//! temporary sibling `.<name>.tmp<pid>` renamed into place by [`ParquetFile::finish`] (so it
//! never exists half-written under its final name, and a writer dropped without `finish`
//! removes its temporary file), or straight into a device or FIFO.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, Repetition, Type as PhysicalType};
use parquet::column::reader::get_typed_column_reader;
use parquet::data_type::DoubleType;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::sink::Sink;
use super::table::TableRow;
use super::RunnerError;
use crate::files::output::{OutputError, OutputFile};

/// Rows per row group of an ensemble's Parquet output.
pub const ROWS_PER_GROUP: usize = 65_536;

/// A Parquet file that cannot be written or read.
#[derive(Debug, thiserror::Error)]
pub enum ParquetFileError {
    #[error("{}: a Parquet file needs at least one column", path.display())]
    NoColumns { path: PathBuf },
    #[error("{}: rows per row group must be at least 1", path.display())]
    NoRowsPerGroup { path: PathBuf },
    #[error("{}: column {index} has an empty name", path.display())]
    EmptyName { path: PathBuf, index: usize },
    #[error("{}: column name {name:?} appears twice", path.display())]
    Twice { path: PathBuf, name: String },
    #[error("{}: not a file name", path.display())]
    NotAFile { path: PathBuf },
    #[error("{}: a row of {found} values for {columns} columns", path.display())]
    RowLength { path: PathBuf, found: usize, columns: usize },
    #[error("{}: Parquet writer closed after an earlier error", path.display())]
    Closed { path: PathBuf },
    #[error("{}: column {name:?} is not a required DOUBLE", path.display())]
    NotDouble { path: PathBuf, name: String },
    #[error("cannot write {}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("cannot write {}: {source}", path.display())]
    Parquet { path: PathBuf, source: parquet::errors::ParquetError },
    #[error("cannot read {}: {source}", path.display())]
    Read { path: PathBuf, source: parquet::errors::ParquetError },
}

/// A Parquet file being written: all columns DOUBLE, OPTIONAL, named at creation. A
/// non-finite value (an absent quantity: the CSV's empty cell) is written as a null.
#[derive(Debug)]
pub struct ParquetFile {
    /// `None` once finished (or after a failed flush).
    writer: Option<SerializedFileWriter<BufWriter<OutputFile>>>,
    /// One buffer per column, each holding the rows of the current row group.
    columns: Vec<Vec<f64>>,
    rows_per_group: usize,
    path: PathBuf,
}

impl ParquetFile {
    /// Start a file at `path` with the given column names (units in the names, as in the CSV)
    /// that writes a row group every `rows_per_group` rows.
    pub fn create<S: AsRef<str>>(path: &Path, columns: &[S], rows_per_group: usize) -> Result<Self, ParquetFileError> {
        let p = || path.to_path_buf();
        if columns.is_empty() {
            return Err(ParquetFileError::NoColumns { path: p() });
        }
        if rows_per_group == 0 {
            return Err(ParquetFileError::NoRowsPerGroup { path: p() });
        }
        for (i, c) in columns.iter().enumerate() {
            let c = c.as_ref();
            if c.is_empty() {
                return Err(ParquetFileError::EmptyName { path: p(), index: i });
            }
            if columns[..i].iter().any(|d| d.as_ref() == c) {
                return Err(ParquetFileError::Twice { path: p(), name: c.to_string() });
            }
        }
        path.file_name().ok_or_else(|| ParquetFileError::NotAFile { path: p() })?;

        let schema_error = |source| ParquetFileError::Parquet { path: p(), source };
        let fields = columns
            .iter()
            .map(|c| {
                Type::primitive_type_builder(c.as_ref(), PhysicalType::DOUBLE)
                    .with_repetition(Repetition::OPTIONAL)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(schema_error)?;
        let schema = Type::group_type_builder("schema").with_fields(fields).build().map_err(schema_error)?;
        // PLAIN + Snappy, no dictionary: for smooth f64 series a dictionary only adds size and
        // time (measured on a 600 s trajectory: 1.05 MB with the default dictionary, 0.88 MB
        // without, 1.40 MB raw), and PLAIN pages of format 1.0 are read by every Parquet reader.
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_dictionary_enabled(false)
            .set_encoding(Encoding::PLAIN)
            .build();

        // From here on, the output file's `Drop` removes the temporary file if anything fails.
        let file = OutputFile::create(path)?;
        let writer = SerializedFileWriter::new(BufWriter::new(file), Arc::new(schema), Arc::new(props)).map_err(schema_error)?;
        Ok(ParquetFile { writer: Some(writer), columns: columns.iter().map(|_| Vec::with_capacity(rows_per_group)).collect(), rows_per_group, path: p() })
    }

    /// Append one row (one value per column, in the order of the names given to
    /// [`create`](Self::create)); a full row group is written out.
    pub fn write_row(&mut self, values: &[f64]) -> Result<(), ParquetFileError> {
        if values.len() != self.columns.len() {
            return Err(ParquetFileError::RowLength { path: self.path.clone(), found: values.len(), columns: self.columns.len() });
        }
        for (col, &v) in self.columns.iter_mut().zip(values) {
            col.push(v);
        }
        if self.columns[0].len() >= self.rows_per_group {
            self.flush_group()?;
        }
        Ok(())
    }

    /// Write the buffered rows, the footer, and rename the file into place.
    pub fn finish(mut self) -> Result<(), ParquetFileError> {
        self.flush_group()?;
        let writer = self.writer.take().ok_or_else(|| ParquetFileError::Closed { path: self.path.clone() })?;
        let file = writer.into_inner().map_err(|source| ParquetFileError::Parquet { path: self.path.clone(), source })?;
        let file = file.into_inner().map_err(|e| ParquetFileError::Io { path: self.path.clone(), source: e.into_error() })?;
        Ok(file.commit()?)
    }

    /// Write the buffered rows (if any) as one row group.
    fn flush_group(&mut self) -> Result<(), ParquetFileError> {
        if self.columns[0].is_empty() {
            return Ok(());
        }
        let writer = self.writer.as_mut().ok_or_else(|| ParquetFileError::Closed { path: self.path.clone() })?;
        let result = (|| -> parquet::errors::Result<()> {
            let mut group = writer.next_row_group()?;
            let (mut present, mut levels) = (Vec::new(), Vec::new());
            for values in &self.columns {
                present.clear();
                levels.clear();
                for &v in values {
                    if v.is_finite() {
                        present.push(v);
                        levels.push(1i16);
                    } else {
                        levels.push(0);
                    }
                }
                let mut col = group.next_column()?.expect("one column writer per schema column");
                col.typed::<DoubleType>().write_batch(&present, Some(&levels), None)?;
                col.close()?;
            }
            group.close()?;
            Ok(())
        })();
        if let Err(source) = result {
            // The file writer is in an unknown state: no further writes.
            self.writer = None;
            return Err(ParquetFileError::Parquet { path: self.path.clone(), source });
        }
        for values in &mut self.columns {
            values.clear();
        }
        Ok(())
    }
}

/// Writes an ensemble's typed rows to a Parquet file: the columns and values of its CSV
/// ([`TableRow::columns`], [`TableRow::write_values`]), [`ROWS_PER_GROUP`] rows per group.
pub struct ParquetSink<R> {
    file: Option<ParquetFile>,
    path: PathBuf,
    values: Vec<f64>,
    _rows: std::marker::PhantomData<fn(&R)>,
}

impl<R: TableRow> ParquetSink<R> {
    pub fn create(path: &Path, layout: &R::Layout) -> Result<Self, ParquetFileError> {
        let file = ParquetFile::create(path, &R::columns(layout), ROWS_PER_GROUP)?;
        Ok(ParquetSink { file: Some(file), path: path.to_path_buf(), values: Vec::new(), _rows: std::marker::PhantomData })
    }
}

impl<R: TableRow> Sink<R> for ParquetSink<R> {
    fn write_block(&mut self, _first: u64, rows: &[R]) -> Result<(), RunnerError> {
        let Some(file) = self.file.as_mut() else {
            return Err(ParquetFileError::Closed { path: self.path.clone() }.into());
        };
        for r in rows {
            self.values.clear();
            r.write_values(&mut self.values);
            // a NaN (an absent quantity) becomes a null, as the CSV's empty cell
            file.write_row(&self.values)?;
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(), RunnerError> {
        match self.file.take() {
            Some(f) => Ok(f.finish()?),
            None => Ok(()),
        }
    }
}

/// A table read back from a Parquet file of DOUBLE columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub names: Vec<String>,
    /// One vector per column.
    pub columns: Vec<Vec<f64>>,
    /// The number of rows of each row group.
    pub row_groups: Vec<i64>,
}

/// Read a Parquet file of DOUBLE columns (as [`ParquetFile`] writes them); a null reads as NaN.
pub fn read_table(path: &Path) -> Result<Table, ParquetFileError> {
    let read = |source| ParquetFileError::Read { path: path.to_path_buf(), source };
    let file = File::open(path).map_err(|source| ParquetFileError::Io { path: path.to_path_buf(), source })?;
    let reader = SerializedFileReader::new(file).map_err(read)?;
    let meta = reader.metadata();
    let schema = meta.file_metadata().schema_descr();
    let names: Vec<String> = schema.columns().iter().map(|c| c.name().to_string()).collect();
    for c in schema.columns() {
        let repetition = c.self_type().get_basic_info().repetition();
        if c.physical_type() != PhysicalType::DOUBLE || !matches!(repetition, Repetition::REQUIRED | Repetition::OPTIONAL) {
            return Err(ParquetFileError::NotDouble { path: path.to_path_buf(), name: c.name().to_string() });
        }
    }
    let mut columns = vec![Vec::new(); names.len()];
    let mut row_groups = Vec::new();
    for g in 0..reader.num_row_groups() {
        let rg = reader.get_row_group(g).map_err(read)?;
        let n = rg.metadata().num_rows();
        row_groups.push(n);
        for (j, col) in columns.iter_mut().enumerate() {
            let mut r = get_typed_column_reader::<DoubleType>(rg.get_column_reader(j).map_err(read)?);
            let (mut buf, mut levels) = (Vec::new(), Vec::new());
            r.read_records(n as usize, Some(&mut levels), None, &mut buf).map_err(read)?;
            if levels.is_empty() {
                col.extend(buf); // a REQUIRED column
            } else {
                let mut present = buf.into_iter();
                col.extend(levels.iter().map(|&l| if l > 0 { present.next().unwrap_or(f64::NAN) } else { f64::NAN }));
            }
        }
    }
    Ok(Table { names, columns, row_groups })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("glidefish-lib-parquet-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn no_temp_files(dir: &Path) {
        let left: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.'))
            .collect();
        assert!(left.is_empty(), "temporary files left: {left:?}");
    }

    #[test]
    fn many_rows_stream_in_row_groups_bit_for_bit_with_absent_values_null() {
        let d = tmpdir("many");
        let path = d.join("ensemble.parquet");
        let names = ["k", "sin_rad", "tiny", "special"];
        let (n, per_group) = (200_000usize, 10_000usize);
        let row = |k: usize| {
            let special = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, f64::MIN_POSITIVE, f64::MAX];
            [k as f64, (k as f64 * 0.001).sin(), (k as f64) * 1e-300, special[k % special.len()]]
        };
        let mut sink = ParquetFile::create(&path, &names, per_group).unwrap();
        for k in 0..n {
            sink.write_row(&row(k)).unwrap();
            if k == n / 2 {
                assert!(!path.exists(), "the file must not exist under its final name before finish");
            }
        }
        sink.finish().unwrap();
        let t = read_table(&path).unwrap();
        assert_eq!(t.names, names);
        assert_eq!(t.row_groups, vec![per_group as i64; n / per_group]);
        for k in 0..n {
            for (j, v) in row(k).iter().enumerate() {
                let got = t.columns[j][k];
                if v.is_finite() {
                    assert_eq!(got.to_bits(), v.to_bits(), "row {k}, column {}", names[j]);
                } else {
                    assert!(got.is_nan(), "row {k}, column {}: a non-finite value is a null, read as NaN, not {got}", names[j]);
                }
            }
        }
        // the nulls are real nulls in the file (what pandas and pyarrow read as missing)
        let reader = SerializedFileReader::new(File::open(&path).unwrap()).unwrap();
        let stats = reader.metadata().row_group(0).column(3).statistics().and_then(|s| s.null_count_opt());
        // rows 0..10,000 of group 0: k % 6 in {0, 1, 2} is non-finite, 1,666 × 3 + 3 of them
        assert_eq!(stats, Some(5001));
        no_temp_files(&d);

        // a last, partial row group
        let mut sink = ParquetFile::create(&path, &names, 7).unwrap();
        for k in 0..20 {
            sink.write_row(&row(k)).unwrap();
        }
        sink.finish().unwrap();
        assert_eq!(read_table(&path).unwrap().row_groups, vec![7, 7, 6]);
        no_temp_files(&d);
    }

    #[test]
    fn bad_rows_and_abandoned_writers_leave_nothing_behind() {
        let d = tmpdir("bad");
        let path = d.join("x.parquet");
        let mut sink = ParquetFile::create(&path, &["a_m", "b_s"], 4).unwrap();
        let err = sink.write_row(&[1.0]).unwrap_err().to_string();
        assert!(err.contains("1 values for 2 columns"), "{err}");
        for k in 0..10 {
            sink.write_row(&[k as f64, 0.0]).unwrap();
        }
        drop(sink); // abandoned: no footer, no file
        assert!(!path.exists());
        no_temp_files(&d);

        let none: [&str; 0] = [];
        assert!(ParquetFile::create(&path, &none, 4).is_err());
        assert!(ParquetFile::create(&path, &["a", "a"], 4).unwrap_err().to_string().contains("twice"));
        assert!(ParquetFile::create(&path, &["a"], 0).is_err());
        assert!(ParquetFile::create(&d.join("no-such-dir/x.parquet"), &["a"], 4).unwrap_err().to_string().contains("cannot write"));
        no_temp_files(&d);

        // an empty table is a valid file with no row groups
        ParquetFile::create(&path, &["a_m"], 4).unwrap().finish().unwrap();
        let t = read_table(&path).unwrap();
        assert_eq!((t.names, t.columns, t.row_groups), (vec!["a_m".to_string()], vec![vec![]], vec![]));
    }
}
