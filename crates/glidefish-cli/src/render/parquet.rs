//! Parquet output (feature `parquet`): a streaming writer of f64 tables, with the low-level
//! column writer of the `parquet` crate (no arrow).
//!
//! [`ParquetSink`] buffers at most one row group (`rows_per_group` rows) and writes it out
//! when full, so that memory stays flat however many rows are written (ensembles of millions
//! of rows). The file is written under a hidden temporary sibling `.<name>.tmp<pid>` and
//! renamed into place by [`ParquetSink::finish`]: it never exists half-written under its
//! final name, and a sink dropped without `finish` (an error on the way) removes its
//! temporary file.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::{Compression, Encoding, Repetition, Type as PhysicalType};
use parquet::data_type::DoubleType;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use super::csv::{trajectory_row, TRAJECTORY_COLUMNS};

/// Rows per row group of [`write_trajectory`]: 65,536 rows × 29 columns × 8 bytes ≈ 15 MB
/// buffered at most.
pub const TRAJECTORY_ROWS_PER_GROUP: usize = 65_536;

/// A Parquet file being written: all columns DOUBLE, REQUIRED, named at creation.
#[derive(Debug)]
pub struct ParquetSink {
    /// `None` once finished (or after a failed flush).
    writer: Option<SerializedFileWriter<BufWriter<File>>>,
    /// One buffer per column, each holding the rows of the current row group.
    columns: Vec<Vec<f64>>,
    rows_per_group: usize,
    tmp: PathBuf,
    path: PathBuf,
    /// Set when the temporary file has been renamed into place (nothing to clean up).
    done: bool,
}

impl ParquetSink {
    /// Start a file at `path` with the given column names (units in the names, as in the CSV)
    /// that writes a row group every `rows_per_group` rows.
    pub fn create(path: &Path, columns: &[&str], rows_per_group: usize) -> Result<Self, String> {
        let shown = path.display();
        if columns.is_empty() {
            return Err(format!("{shown}: a Parquet file needs at least one column"));
        }
        if rows_per_group == 0 {
            return Err(format!("{shown}: rows per row group must be at least 1"));
        }
        for (i, c) in columns.iter().enumerate() {
            if c.is_empty() {
                return Err(format!("{shown}: column {i} has an empty name"));
            }
            if columns[..i].contains(c) {
                return Err(format!("{shown}: column name {c:?} appears twice"));
            }
        }
        let name = path.file_name().ok_or_else(|| format!("{shown}: not a file name"))?;
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));

        let fields = columns
            .iter()
            .map(|c| {
                Type::primitive_type_builder(c, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::REQUIRED)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("{shown}: Parquet schema: {e}"))?;
        let schema = Type::group_type_builder("schema")
            .with_fields(fields)
            .build()
            .map_err(|e| format!("{shown}: Parquet schema: {e}"))?;
        // PLAIN + Snappy, no dictionary: for smooth f64 series a dictionary only adds size and
        // time (measured on a 600 s trajectory: 1.05 MB with the default dictionary, 0.88 MB
        // without, 1.40 MB raw), and PLAIN pages of format 1.0 are read by every Parquet reader.
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_dictionary_enabled(false)
            .set_encoding(Encoding::PLAIN)
            .build();

        let file = File::create(&tmp).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
        // From here on, `Drop` removes the temporary file if anything fails.
        let mut sink = ParquetSink {
            writer: None,
            columns: columns.iter().map(|_| Vec::with_capacity(rows_per_group)).collect(),
            rows_per_group,
            tmp,
            path: path.to_path_buf(),
            done: false,
        };
        let writer = SerializedFileWriter::new(BufWriter::new(file), Arc::new(schema), Arc::new(props))
            .map_err(|e| sink.io_error(e))?;
        sink.writer = Some(writer);
        Ok(sink)
    }

    /// Append one row (one value per column, in the order of the names given to
    /// [`create`](Self::create)); a full row group is written out.
    pub fn write_row(&mut self, values: &[f64]) -> Result<(), String> {
        if values.len() != self.columns.len() {
            return Err(format!(
                "{}: a row of {} values for {} columns",
                self.path.display(),
                values.len(),
                self.columns.len()
            ));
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
    pub fn finish(mut self) -> Result<(), String> {
        self.flush_group()?;
        let writer = self.writer.take().ok_or_else(|| self.closed())?;
        let file = writer.into_inner().map_err(|e| self.io_error(e))?;
        file.into_inner()
            .map_err(|e| e.into_error().to_string())
            .and_then(|f| f.sync_all().map_err(|e| e.to_string()))
            .map_err(|e| format!("cannot write {}: {e}", self.path.display()))?;
        std::fs::rename(&self.tmp, &self.path).map_err(|e| format!("cannot write {}: {e}", self.path.display()))?;
        self.done = true;
        Ok(())
    }

    /// Write the buffered rows (if any) as one row group.
    fn flush_group(&mut self) -> Result<(), String> {
        if self.columns[0].is_empty() {
            return Ok(());
        }
        let closed = self.closed();
        let writer = self.writer.as_mut().ok_or(closed)?;
        let result = (|| -> parquet::errors::Result<()> {
            let mut group = writer.next_row_group()?;
            for values in &self.columns {
                let mut col = group.next_column()?.expect("one column writer per schema column");
                col.typed::<DoubleType>().write_batch(values, None, None)?;
                col.close()?;
            }
            group.close()?;
            Ok(())
        })();
        if let Err(e) = result {
            // The file writer is in an unknown state: no further writes.
            self.writer = None;
            return Err(self.io_error(e));
        }
        for values in &mut self.columns {
            values.clear();
        }
        Ok(())
    }

    fn io_error(&self, e: impl std::fmt::Display) -> String {
        format!("cannot write {}: {e}", self.path.display())
    }

    fn closed(&self) -> String {
        format!("{}: Parquet writer closed after an earlier error", self.path.display())
    }
}

impl Drop for ParquetSink {
    fn drop(&mut self) {
        if !self.done {
            self.writer = None; // close the file before removing it
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Write a trajectory as Parquet: the same columns (with units) and the same values as the
/// CSV ([`trajectory_row`]).
pub fn write_trajectory(traj: &glidefish::sim::Trajectory, path: &Path) -> Result<(), String> {
    let rows = traj.samples.len().clamp(1, TRAJECTORY_ROWS_PER_GROUP);
    let mut sink = ParquetSink::create(path, TRAJECTORY_COLUMNS, rows)?;
    for smp in &traj.samples {
        sink.write_row(&trajectory_row(smp))?;
    }
    sink.finish()
}

/// Rows per row group of [`csv_to_parquet`].
pub const CSV_ROWS_PER_GROUP: usize = 65_536;

/// Convert a numeric CSV file (a header line of column names, then rows of numbers; `NaN`
/// and `inf` allowed) into a Parquet file at `out` with the same columns, streaming: memory
/// stays flat however long the CSV is. `out` appears only when complete.
pub fn csv_to_parquet(csv: &Path, out: &Path) -> Result<(), String> {
    use std::io::BufRead;
    let shown = csv.display();
    let mut lines = std::io::BufReader::new(File::open(csv).map_err(|e| format!("cannot read {shown}: {e}"))?).lines();
    let header = match lines.next() {
        Some(h) => h.map_err(|e| format!("cannot read {shown}: {e}"))?,
        None => return Err(format!("{shown}: empty file, no header line")),
    };
    let names: Vec<&str> = header.trim_end_matches('\r').split(',').collect();
    let mut sink = ParquetSink::create(out, &names, CSV_ROWS_PER_GROUP)?;
    let mut row = Vec::with_capacity(names.len());
    for (i, line) in lines.enumerate() {
        let line = line.map_err(|e| format!("cannot read {shown}: {e}"))?;
        let line = line.trim_end_matches('\r');
        if line.is_empty() {
            continue;
        }
        row.clear();
        for (j, cell) in line.split(',').enumerate() {
            let v = cell.trim().parse::<f64>().map_err(|_| {
                let col = names.get(j).copied().unwrap_or("(extra)");
                format!("{shown}, line {}, column {col}: {cell:?} is not a number", i + 2)
            })?;
            row.push(v);
        }
        if row.len() != names.len() {
            return Err(format!("{shown}, line {}: {} values for {} columns", i + 2, row.len(), names.len()));
        }
        sink.write_row(&row)?;
    }
    sink.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    use glidefish::dynamics::Controls;
    use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};
    use parquet::column::reader::get_typed_column_reader;
    use parquet::file::reader::{FileReader, SerializedFileReader};

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("glidefish-parquet-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Column names and the columns of a Parquet file, and its row-group sizes.
    fn read_back(path: &Path) -> (Vec<String>, Vec<Vec<f64>>, Vec<i64>) {
        let reader = SerializedFileReader::new(File::open(path).unwrap()).unwrap();
        let meta = reader.metadata();
        let schema = meta.file_metadata().schema_descr();
        let names: Vec<String> = schema.columns().iter().map(|c| c.name().to_string()).collect();
        for c in schema.columns() {
            assert_eq!(c.physical_type(), PhysicalType::DOUBLE);
            assert_eq!(c.self_type().get_basic_info().repetition(), Repetition::REQUIRED);
        }
        let mut cols = vec![Vec::new(); names.len()];
        let mut groups = Vec::new();
        for g in 0..reader.num_row_groups() {
            let rg = reader.get_row_group(g).unwrap();
            let n = rg.metadata().num_rows();
            groups.push(n);
            for (j, col) in cols.iter_mut().enumerate() {
                let mut r = get_typed_column_reader::<DoubleType>(rg.get_column_reader(j).unwrap());
                let mut buf = Vec::new();
                let (records, _, _) = r.read_records(n as usize, None, None, &mut buf).unwrap();
                assert_eq!(records, n as usize);
                col.extend(buf);
            }
        }
        (names, cols, groups)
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
    fn trajectory_round_trips_bit_for_bit_with_the_csv_columns() {
        let v = glidefish::vehicle::builtin::load("miniature-glider").unwrap();
        let init = InitialState::dissertation_spiral_start();
        let sched = ControlSchedule::constant(Controls { m0: 0.030, r_p1: 0.005, tail: 45f64.to_radians() });
        let config = SimConfig { duration: 20.0, ..SimConfig::default() };
        let traj = Simulator::new(&v).simulate(&init, &sched, &config).unwrap();

        let d = tmpdir("traj");
        let path = d.join("run.parquet");
        write_trajectory(&traj, &path).unwrap();
        let (names, cols, groups) = read_back(&path);
        assert_eq!(names, TRAJECTORY_COLUMNS);
        assert_eq!(groups, vec![traj.samples.len() as i64]);
        for (i, smp) in traj.samples.iter().enumerate() {
            let row = trajectory_row(smp);
            for (j, v) in row.iter().enumerate() {
                assert_eq!(cols[j][i].to_bits(), v.to_bits(), "row {i}, column {}", names[j]);
            }
        }
        no_temp_files(&d);
        // Overwriting an existing file is a rename over it.
        write_trajectory(&traj, &path).unwrap();
        assert_eq!(read_back(&path).1, cols);
        no_temp_files(&d);
    }

    #[test]
    fn many_rows_stream_in_row_groups_bit_for_bit() {
        let d = tmpdir("many");
        let path = d.join("ensemble.parquet");
        let names = ["k", "sin_rad", "tiny", "special"];
        let (n, per_group) = (200_000usize, 10_000usize);
        let row = |k: usize| {
            let special = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, f64::MIN_POSITIVE, f64::MAX];
            [k as f64, (k as f64 * 0.001).sin(), (k as f64) * 1e-300, special[k % special.len()]]
        };
        let mut sink = ParquetSink::create(&path, &names, per_group).unwrap();
        for k in 0..n {
            sink.write_row(&row(k)).unwrap();
            if k == n / 2 {
                assert!(!path.exists(), "the file must not exist under its final name before finish");
            }
        }
        sink.finish().unwrap();
        let (got_names, cols, groups) = read_back(&path);
        assert_eq!(got_names, names);
        assert_eq!(groups, vec![per_group as i64; n / per_group]);
        for k in 0..n {
            for (j, v) in row(k).iter().enumerate() {
                assert_eq!(cols[j][k].to_bits(), v.to_bits(), "row {k}, column {}", names[j]);
            }
        }
        no_temp_files(&d);

        // a last, partial row group
        let mut sink = ParquetSink::create(&path, &names, 7).unwrap();
        for k in 0..20 {
            sink.write_row(&row(k)).unwrap();
        }
        sink.finish().unwrap();
        assert_eq!(read_back(&path).2, vec![7, 7, 6]);
        no_temp_files(&d);
    }

    #[test]
    fn csv_converts_to_parquet_value_for_value() {
        let d = tmpdir("csv");
        let (csv, out) = (d.join(".run.parquet.partial"), d.join("run.parquet"));
        let mut text = String::from("index,x_m,outcome\n");
        let mut want = Vec::new();
        for k in 0..150_000u64 {
            let x = if k % 1000 == 7 { f64::NAN } else { (k as f64).sqrt() * 1e-3 };
            want.push([k as f64, x, (k % 4) as f64]);
            let xs = if x.is_nan() { "NaN".to_string() } else { format!("{x:?}") };
            text.push_str(&format!("{k},{xs},{}\n", k % 4));
        }
        std::fs::write(&csv, &text).unwrap();
        csv_to_parquet(&csv, &out).unwrap();
        let (names, cols, groups) = read_back(&out);
        assert_eq!(names, ["index", "x_m", "outcome"]);
        assert_eq!(groups, vec![65_536, 65_536, 150_000 - 2 * 65_536]);
        for (k, w) in want.iter().enumerate() {
            for j in 0..3 {
                assert_eq!(cols[j][k].to_bits(), w[j].to_bits(), "row {k} column {j}");
            }
        }
        std::fs::remove_file(&csv).unwrap();
        no_temp_files(&d);

        std::fs::write(&csv, "a_m,b_s\n1,2\n3,x\n").unwrap();
        let err = csv_to_parquet(&csv, &out).unwrap_err();
        assert!(err.contains("line 3, column b_s") && err.contains("\"x\""), "{err}");
        std::fs::write(&csv, "a_m,b_s\n1,2,3\n").unwrap();
        assert!(csv_to_parquet(&csv, &out).unwrap_err().contains("3 values for 2 columns"));
        std::fs::remove_file(&csv).unwrap();
        no_temp_files(&d);
        assert_eq!(read_back(&out).1.len(), 3, "a failed conversion leaves the earlier file alone");
    }

    #[test]
    fn bad_rows_and_abandoned_sinks_leave_nothing_behind() {
        let d = tmpdir("bad");
        let path = d.join("x.parquet");
        let mut sink = ParquetSink::create(&path, &["a_m", "b_s"], 4).unwrap();
        let err = sink.write_row(&[1.0]).unwrap_err();
        assert!(err.contains("1 values for 2 columns"), "{err}");
        for k in 0..10 {
            sink.write_row(&[k as f64, 0.0]).unwrap();
        }
        drop(sink); // abandoned: no footer, no file
        assert!(!path.exists());
        no_temp_files(&d);

        assert!(ParquetSink::create(&path, &[], 4).is_err());
        assert!(ParquetSink::create(&path, &["a", "a"], 4).unwrap_err().contains("twice"));
        assert!(ParquetSink::create(&path, &["a"], 0).is_err());
        assert!(ParquetSink::create(&d.join("no-such-dir/x.parquet"), &["a"], 4).unwrap_err().contains("cannot write"));
        no_temp_files(&d);

        // an empty table is a valid file with no row groups
        ParquetSink::create(&path, &["a_m"], 4).unwrap().finish().unwrap();
        let (names, cols, groups) = read_back(&path);
        assert_eq!((names, cols, groups), (vec!["a_m".to_string()], vec![vec![]], vec![]));
    }
}
