//! The summary files: `summary.csv` and `summary.json` from [`SummaryRow`]s, written
//! atomically, and CSV rows read back.
//!
//! Rows travel typed; a run's `rows.csv`, the sweep's `summary.csv` and the merged one are
//! written from the same [`SummaryRow::record`] cells (whose numbers read back to the same bits
//! and so print the same), and `summary.json` is rendered from those cells, so resumed, merged
//! and fresh summaries are byte-for-byte the same.

use super::row::{ColumnKind, SummaryRow, columns, header};
use crate::error::{Error, Result, read_text};
use std::path::Path;

/// The summary table's file name, in the sweep folder.
pub const SUMMARY_CSV: &str = "summary.csv";
/// The same rows as a JSON array of objects (column → value; empty cells are `null`).
pub const SUMMARY_JSON: &str = "summary.json";
/// Each run folder's own rows (same columns as the summary).
pub const ROWS_CSV: &str = "rows.csv";

/// CSV text: the header line, then `rows`; `\n` line ends, fields quoted only when needed.
pub fn csv_text<'a>(rows: impl IntoIterator<Item = &'a SummaryRow>) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(header())
        .expect("writing CSV to memory cannot fail");
    for r in rows {
        w.write_record(r.record())
            .expect("writing CSV to memory cannot fail");
    }
    w.into_inner().expect("writing CSV to memory cannot fail")
}

/// JSON text: an array with one object per row, keys in column order, text cells as strings,
/// number cells as the CSV's digits, empty cells as `null`. One row per line.
pub fn json_text<'a>(rows: impl IntoIterator<Item = &'a SummaryRow>) -> Vec<u8> {
    let cols = columns();
    let mut out = String::from("[");
    let mut first = true;
    for row in rows {
        let r = row.record();
        out.push_str(if first { "\n  {" } else { ",\n  {" });
        first = false;
        for (i, ((name, kind), value)) in cols.iter().zip(&r).enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            out.push_str(&serde_json::to_string(name).expect("a string serialises"));
            out.push_str(": ");
            match kind {
                _ if value.is_empty() && *kind == ColumnKind::Number => out.push_str("null"),
                ColumnKind::Number => out.push_str(value),
                ColumnKind::Text => {
                    out.push_str(&serde_json::to_string(value).expect("a string serialises"))
                }
            }
        }
        out.push('}');
    }
    out.push_str(if first { "]\n" } else { "\n]\n" });
    out.into_bytes()
}

/// Writes `bytes` to `file` atomically: to a temporary file beside it, then renamed over it, so a
/// reader (or a kill) never sees a half-written file.
pub fn write_atomic(file: &Path, bytes: &[u8]) -> Result<()> {
    let mut tmp = file.as_os_str().to_owned();
    tmp.push(format!(".tmp-{}", std::process::id()));
    let tmp = std::path::PathBuf::from(tmp);
    let err = |source| Error::Write {
        file: file.to_path_buf(),
        source,
    };
    std::fs::write(&tmp, bytes).map_err(err)?;
    std::fs::rename(&tmp, file).map_err(err)
}

/// Writes `summary.csv` and `summary.json` in `dir`, atomically, from `rows` in order.
/// Returns the bytes written.
pub fn write_summary<'a>(
    dir: &Path,
    rows: impl IntoIterator<Item = &'a SummaryRow> + Clone,
) -> Result<usize> {
    let csv = csv_text(rows.clone());
    let json = json_text(rows);
    write_atomic(&dir.join(SUMMARY_CSV), &csv)?;
    write_atomic(&dir.join(SUMMARY_JSON), &json)?;
    Ok(csv.len() + json.len())
}

/// Reads a summary-style CSV file: checks the header, and parses every row
/// ([`SummaryRow::from_record`]).
pub fn read_rows(file: &Path) -> Result<Vec<SummaryRow>> {
    let text = read_text(file)?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    let mut rows = Vec::new();
    let expected = header();
    let mut saw_header = false;
    for (i, r) in reader.records().enumerate() {
        let r = r.map_err(|e| Error::Parse {
            file: file.to_path_buf(),
            message: e.to_string(),
        })?;
        let cells: Vec<String> = r.iter().map(str::to_string).collect();
        if i == 0 {
            if cells != expected {
                return Err(Error::invalid(
                    file,
                    "header",
                    cells.join(","),
                    format!("expected {}", expected.join(",")),
                ));
            }
            saw_header = true;
            continue;
        }
        if cells.len() != expected.len() {
            return Err(Error::invalid(
                file,
                format!("row {i}"),
                cells.join(","),
                format!("has {} cells, expected {}", cells.len(), expected.len()),
            ));
        }
        rows.push(SummaryRow::from_record(file, &cells)?);
    }
    if !saw_header {
        return Err(Error::invalid(file, "header", "(none)", "empty file"));
    }
    Ok(rows)
}
