//! [`PeakTable`] to and from Parquet and CSV, through polars. Nothing else in vtb
//! touches polars.

use super::{ColumnData, Interner, Numbers, PeakTable};
use crate::report::atomic::{with_suffix, write_atomically};
use polars::prelude::*;
use std::path::Path;

/// Rows of a table turned into one polars frame at a time when it is written: the frame
/// copies its rows (about 0.7 KB each), so a whole 100,000-case table would add 70 MB.
/// Each such chunk is one row group of the Parquet file, and all a writer holds of a
/// spilled table ([`super::rows::FilledTable::rows`]).
pub const ROWS_PER_WRITE: usize = 4_096;

/// The table as a polars frame.
pub fn to_frame(table: &PeakTable) -> PolarsResult<DataFrame> {
    let columns: Vec<Column> = table.columns.iter().map(|(name, data)| to_column(name, data)).collect();
    DataFrame::new_infer_height(columns)
}

/// One column of the table as a polars column (names and parameter values made).
fn to_column(name: &str, data: &ColumnData) -> Column {
    match data {
        ColumnData::Index(v) => Column::new(name.into(), v.as_slice()),
        ColumnData::Number(v) => Column::new(name.into(), v.iter().collect::<Vec<_>>()),
        ColumnData::Text(v) => Column::new(name.into(), v.iter().map(Option::as_deref).collect::<Vec<_>>()),
        ColumnData::Names(_) | ColumnData::Values { .. } => to_column(name, &data.materialized()),
    }
}

/// A frame read back (from Parquet or CSV) as a table.
pub fn from_frame(df: &DataFrame) -> PolarsResult<PeakTable> {
    let mut columns = vec![];
    for c in df.columns() {
        let name = c.name().to_string();
        let data = match c.dtype() {
            DataType::UInt64 => ColumnData::Index(c.u64()?.iter().map(|v| v.unwrap_or(0)).collect()),
            DataType::Int64 => ColumnData::Index(c.i64()?.iter().map(|v| v.unwrap_or(0) as u64).collect()),
            DataType::String => {
                let mut interned = Interner::default();
                ColumnData::Text(c.str()?.iter().map(|v| v.map(|v| interned.text(v))).collect())
            }
            DataType::Null => ColumnData::Number(Numbers::empty(c.len())),
            _ => ColumnData::Number(c.cast(&DataType::Float64)?.f64()?.iter().collect()),
        };
        columns.push((name, data));
    }
    Ok(PeakTable { columns })
}

/// The file-level key-value metadata of a table's Parquet file: who wrote it, of which
/// study, and what each column holds.
#[derive(Debug, Clone, Default)]
pub struct TableMetadata {
    pub study: String,
    pub study_fingerprint: String,
}

/// Keys of the metadata (README, "Output files").
pub const META_VERSION: &str = "vtb.version";
pub const META_STUDY: &str = "vtb.study";
pub const META_FINGERPRINT: &str = "vtb.study_fingerprint";
/// A JSON object: column name -> `{"unit": ..., "description": ...}`.
pub const META_COLUMNS: &str = "vtb.columns";

impl TableMetadata {
    pub fn of(study: &crate::study::Study) -> Self {
        Self { study: study.name.clone(), study_fingerprint: crate::study::fingerprint::study_fingerprint(study) }
    }

    /// The key-value pairs for `table`.
    pub fn pairs(&self, table: &PeakTable) -> Vec<(String, String)> {
        use super::column_meta::{describe, unit_of};
        let columns: serde_json::Map<String, serde_json::Value> = table
            .columns
            .iter()
            .map(|(name, data)| {
                // Words have no unit, whatever their name.
                let unit = if matches!(data, ColumnData::Text(_)) { "" } else { unit_of(name) };
                (name.clone(), serde_json::json!({ "unit": unit, "description": describe(name) }))
            })
            .collect();
        vec![
            (META_VERSION.into(), env!("CARGO_PKG_VERSION").into()),
            (META_STUDY.into(), self.study.clone()),
            (META_FINGERPRINT.into(), self.study_fingerprint.clone()),
            (META_COLUMNS.into(), serde_json::Value::Object(columns).to_string()),
        ]
    }
}

/// Writes `peaks.parquet` and `peaks.csv` into `dir`, each whole or not at all.
pub fn write_tables(dir: &Path, table: &PeakTable, meta: &TableMetadata) -> anyhow::Result<()> {
    write_named_tables(dir, "peaks", table, meta)
}

/// Writes `<stem>.parquet` (with `meta`) and `<stem>.csv` into `dir`, each whole or not
/// at all.
pub fn write_named_tables(dir: &Path, stem: &str, table: &PeakTable, meta: &TableMetadata) -> anyhow::Result<()> {
    write_tables_in_chunks(dir, stem, table.n_rows(), &|rows| Ok(table.slice(rows)), meta)
}

/// Writes `<stem>.parquet` (with `meta`) and `<stem>.csv` into `dir`, each whole or not
/// at all, from a table of `n_rows` rows that `rows` gives a chunk at a time: each
/// chunk of [`ROWS_PER_WRITE`] rows is one polars frame and one Parquet row group, and
/// no more of the table is held at once (its first chunk, of no rows, gives the columns).
pub fn write_tables_in_chunks(
    dir: &Path,
    stem: &str,
    n_rows: usize,
    rows: &dyn Fn(std::ops::Range<usize>) -> anyhow::Result<PeakTable>,
    meta: &TableMetadata,
) -> anyhow::Result<()> {
    let header = rows(0..0)?;
    let schema = to_frame(&header)?.schema().as_ref().clone();
    let kv = KeyValueMetadata::from_static(meta.pairs(&header));
    // One frame, empty, for a table without rows.
    let frames = || {
        (0..n_rows.max(1)).step_by(ROWS_PER_WRITE).map(move |start| -> anyhow::Result<DataFrame> {
            let chunk = rows(start..(start + ROWS_PER_WRITE).min(n_rows))?;
            Ok(to_frame(&chunk)?)
        })
    };
    write_atomically(&dir.join(format!("{stem}.parquet")), |f| {
        let mut writer = ParquetWriter::new(f).with_key_value_metadata(Some(kv)).batched(&schema)?;
        for frame in frames() {
            writer.write_batch(&frame?)?;
        }
        writer.finish()?;
        Ok(())
    })?;
    write_atomically(&dir.join(format!("{stem}.csv")), |f| {
        let mut writer = CsvWriter::new(f).include_header(true).batched(&schema)?;
        for frame in frames() {
            writer.write_batch(&frame?)?;
        }
        writer.finish()?;
        Ok(())
    })?;
    Ok(())
}

pub fn read_parquet(path: &Path) -> anyhow::Result<PeakTable> {
    let file = std::fs::File::open(path).map_err(|e| anyhow::anyhow!("cannot open {}: {e}", path.display()))?;
    let df = ParquetReader::new(file)
        .finish()
        .map_err(|e| anyhow::anyhow!("{} is not a peaks table: {e}", path.display()))?;
    Ok(from_frame(&df)?)
}

/// The file-level key-value metadata of a Parquet file.
pub fn read_parquet_metadata(path: &Path) -> anyhow::Result<Vec<(String, String)>> {
    let file = std::fs::File::open(path).map_err(|e| anyhow::anyhow!("cannot open {}: {e}", path.display()))?;
    let mut reader = ParquetReader::new(file);
    let meta = reader.get_metadata().map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(meta
        .key_value_metadata()
        .iter()
        .flatten()
        .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
        .collect())
}

/// Writes time histories (one column per signal) as `<base>.parquet` and `<base>.csv`.
pub fn write_histories(base: &Path, columns: &[(String, &[f64])]) -> anyhow::Result<()> {
    let cols: Vec<Column> = columns.iter().map(|(n, v)| Column::new(n.as_str().into(), *v)).collect();
    let mut df = DataFrame::new_infer_height(cols)?;
    write_atomically(&with_suffix(base, "parquet"), |f| {
        ParquetWriter::new(f).finish(&mut df)?;
        Ok(())
    })?;
    write_atomically(&with_suffix(base, "csv"), |f| {
        CsvWriter::new(f).include_header(true).finish(&mut df)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table longer than one write's rows, with empty cells of each kind.
    fn long_table(n: usize) -> PeakTable {
        PeakTable {
            columns: vec![
                ("case_index".into(), ColumnData::Index((0..n as u64).collect())),
                (
                    "case".into(),
                    ColumnData::Text((0..n).map(|i| (i % 7 != 3).then(|| format!("c{i}").into())).collect()),
                ),
                (
                    "bridge_acc_ms2".into(),
                    ColumnData::Number((0..n).map(|i| (i % 5 != 0).then(|| i as f64 / 3.0)).collect()),
                ),
            ],
        }
    }

    #[test]
    fn a_table_of_several_writes_reads_back_whole() {
        let n = 2 * ROWS_PER_WRITE + 123;
        let dir = std::env::temp_dir().join(format!("vtb-parquet-chunks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let table = long_table(n);
        write_named_tables(&dir, "t", &table, &TableMetadata::default()).unwrap();
        assert_eq!(read_parquet(&dir.join("t.parquet")).unwrap(), table);
        let csv = std::fs::read_to_string(dir.join("t.csv")).unwrap();
        assert_eq!(csv.lines().count(), n + 1, "one header, one line per row");
        assert_eq!(csv.lines().filter(|l| l.starts_with("case_index")).count(), 1);
        // A row of the second write with all its cells (row r is line r + 1).
        let r = (ROWS_PER_WRITE + 1..).find(|r| r % 5 != 0 && r % 7 != 3).unwrap();
        assert_eq!(csv.lines().nth(r + 1), Some(format!("{r},c{r},{:?}", r as f64 / 3.0)).as_deref());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_table_without_rows_has_its_header() {
        let dir = std::env::temp_dir().join(format!("vtb-parquet-empty-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let table = long_table(0);
        write_named_tables(&dir, "t", &table, &TableMetadata::default()).unwrap();
        assert_eq!(read_parquet(&dir.join("t.parquet")).unwrap().n_rows(), 0);
        assert_eq!(std::fs::read_to_string(dir.join("t.csv")).unwrap().trim(), "case_index,case,bridge_acc_ms2");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
