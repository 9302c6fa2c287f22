//! Parquet output of trajectories (feature `parquet`), with the library's f64 table writer
//! ([`glidefish::ensemble::runner::parquet::ParquetFile`]): the CSV's columns and values.

use std::path::Path;

use glidefish::ensemble::runner::parquet::{ParquetFile, ParquetFileError};

use crate::error::{CliError, CliResult};

use super::csv::{trajectory_row, TRAJECTORY_COLUMNS};

/// Rows per row group of [`write_trajectory`]: 65,536 rows × 29 columns × 8 bytes ≈ 15 MB
/// buffered at most.
pub const TRAJECTORY_ROWS_PER_GROUP: usize = 65_536;

/// Write a trajectory as Parquet: the same columns (with units) and the same values as the
/// CSV ([`trajectory_row`]).
pub fn write_trajectory(traj: &glidefish::sim::Trajectory, path: &Path) -> CliResult {
    let rows = traj.samples.len().clamp(1, TRAJECTORY_ROWS_PER_GROUP);
    let mut file = ParquetFile::create(path, &TRAJECTORY_COLUMNS[..], rows).map_err(parquet_error)?;
    for smp in &traj.samples {
        file.write_row(&trajectory_row(smp)).map_err(parquet_error)?;
    }
    file.finish().map_err(parquet_error)
}

/// A path that cannot be an output is bad input (exit 2); a failed write exit 1.
fn parquet_error(e: ParquetFileError) -> CliError {
    match e {
        ParquetFileError::Output(e) => super::output::output_error(e),
        e => CliError::failed(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use std::path::PathBuf;

    use glidefish::dynamics::Controls;
    use glidefish::ensemble::runner::parquet::read_table;
    use glidefish::sim::{ControlSchedule, InitialState, SimConfig, Simulator};

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("glidefish-parquet-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Column names and the columns of a Parquet file, and its row-group sizes.
    fn read_back(path: &Path) -> (Vec<String>, Vec<Vec<f64>>, Vec<i64>) {
        let t = read_table(path).unwrap();
        (t.names, t.columns, t.row_groups)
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
}
