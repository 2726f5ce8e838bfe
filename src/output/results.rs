//! The results table of a sweep (`[output] files` with `"table"`): one row per case of the run
//! (or shard), every number of its [`CaseRow`], as `results.csv` and, with the `arrow` cargo
//! feature (on by default), `results.arrow` (an Arrow IPC file of one record batch); a shard
//! writes `results.shard-i-of-n.csv` / `.arrow`, and `doublet sweep-summary` merges them.
//!
//! Columns, in this order (rows by case index):
//! - `index` (u64), `case` (text), one column per sweep parameter (its value),
//!   `max_real_eigenvalue`, `interrupted` (true / false);
//! - per output `<output>.max_abs`, `<output>.time_of_max_abs` (the peak |value| and its
//!   first time, s);
//! - per load station, quantity (shear, bending, torsion) and extreme (max, min), the
//!   correlated loads ([`crate::pipeline::correlated`]):
//!   `station.<name>.<quantity>.<extreme>.time`, `.shear`, `.bending`, `.torsion`;
//! - with `[trim]`, per station `station.<name>.steady.shear`, `.bending`, `.torsion`.
//!
//! Dynamic columns appear in the order of their first row that has them; a row without a
//! value (a station whose quantity was never finite) leaves the cell empty (null in Arrow).
//! Numbers are written in Rust's shortest round-trip form (`{:e}`), so the CSV reads back to
//! the same bits, and a merge of the shards' CSV tables equals the unsharded table. Units are
//! those of sweep_summary.json's `units` (outputs) and of the station outputs.

use std::fmt::Write as _;
use std::path::Path;

use crate::files::OutputError;
use crate::pipeline::sweep::CaseRow;

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Index(u64),
    Text(String),
    Flag(bool),
    Number(f64),
}

/// Column names and rows of cells (None: empty).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<Option<Cell>>>,
}

/// The kind of a column, from its name.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Index,
    Text,
    Flag,
    Number,
}

fn kind(column: &str) -> Kind {
    match column {
        "index" => Kind::Index,
        "case" => Kind::Text,
        "interrupted" => Kind::Flag,
        _ => Kind::Number,
    }
}

/// The table of `rows` (any order: sorted by index here).
pub fn table_of(parameters: &[String], rows: &[CaseRow]) -> Table {
    let mut sorted: Vec<&CaseRow> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let named: Vec<Vec<(String, Cell)>> = sorted
        .iter()
        .map(|r| {
            let mut cells = vec![
                ("index".to_string(), Cell::Index(r.index as u64)),
                ("case".to_string(), Cell::Text(r.name.clone())),
            ];
            let values = if r.values.is_empty() {
                vec![r.value]
            } else {
                r.values.clone()
            };
            for (p, v) in parameters.iter().zip(values) {
                cells.push((p.clone(), Cell::Number(v)));
            }
            cells.push((
                "max_real_eigenvalue".into(),
                Cell::Number(r.max_real_eigenvalue),
            ));
            cells.push(("interrupted".into(), Cell::Flag(r.interrupted)));
            for p in &r.peaks {
                cells.push((format!("{}.max_abs", p.output), Cell::Number(p.max_abs)));
                cells.push((
                    format!("{}.time_of_max_abs", p.output),
                    Cell::Number(p.time_of_max_abs),
                ));
            }
            for c in &r.correlated_loads {
                let stem = format!("station.{}.{}.{}", c.station, c.quantity, c.extreme);
                for (what, v) in [
                    ("time", c.time),
                    ("shear", c.shear),
                    ("bending", c.bending),
                    ("torsion", c.torsion),
                ] {
                    cells.push((format!("{stem}.{what}"), Cell::Number(v)));
                }
            }
            for s in &r.steady_loads {
                for (what, v) in [
                    ("shear", s.shear),
                    ("bending", s.bending),
                    ("torsion", s.torsion),
                ] {
                    cells.push((
                        format!("station.{}.steady.{what}", s.station),
                        Cell::Number(v),
                    ));
                }
            }
            cells
        })
        .collect();
    from_named(named)
}

/// Rows of (column, cell), in index order, to a table whose columns are in order of first
/// appearance.
fn from_named(rows: Vec<Vec<(String, Cell)>>) -> Table {
    let mut columns: Vec<String> = Vec::new();
    let mut position: std::collections::HashMap<String, usize> = Default::default();
    for row in &rows {
        for (c, _) in row {
            if !position.contains_key(c) {
                position.insert(c.clone(), columns.len());
                columns.push(c.clone());
            }
        }
    }
    let rows = rows
        .into_iter()
        .map(|row| {
            let mut cells = vec![None; columns.len()];
            for (c, v) in row {
                cells[position[&c]] = Some(v);
            }
            cells
        })
        .collect();
    Table { columns, rows }
}

/// results.csv: a header of the column names, then one line per row.
pub fn table_csv(table: &Table) -> String {
    let mut s = table.columns.join(",");
    s.push('\n');
    for row in &table.rows {
        for (i, cell) in row.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            match cell {
                None => {}
                Some(Cell::Index(v)) => {
                    let _ = write!(s, "{v}");
                }
                Some(Cell::Text(v)) => s.push_str(v),
                Some(Cell::Flag(v)) => {
                    let _ = write!(s, "{v}");
                }
                Some(Cell::Number(v)) => {
                    let _ = write!(s, "{v:e}");
                }
            }
        }
        s.push('\n');
    }
    s
}

/// Reads a results CSV written by [`table_csv`] (`path` names it in errors).
pub fn parse_csv(text: &str, path: &Path) -> Result<Table, OutputError> {
    let bad = |line: usize, what: String| {
        OutputError::Merge(format!("{} line {line}: {what}", path.display()))
    };
    let mut lines = text.lines();
    let columns: Vec<String> = lines
        .next()
        .ok_or_else(|| bad(1, "empty file, no header".into()))?
        .split(',')
        .map(str::to_string)
        .collect();
    if columns.first().map(String::as_str) != Some("index") {
        return Err(bad(1, "the header must start with `index`".into()));
    }
    let mut rows = Vec::new();
    for (l, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != columns.len() {
            return Err(bad(
                l + 2,
                format!("{} fields, the header has {}", fields.len(), columns.len()),
            ));
        }
        let mut row = Vec::with_capacity(fields.len());
        for (c, f) in columns.iter().zip(fields) {
            if f.is_empty() {
                row.push(None);
                continue;
            }
            let not = |what: &str| bad(l + 2, format!("column `{c}`: `{f}` is not {what}"));
            row.push(Some(match kind(c) {
                Kind::Index => Cell::Index(f.parse().map_err(|_| not("an index"))?),
                Kind::Text => Cell::Text(f.to_string()),
                Kind::Flag => Cell::Flag(f.parse().map_err(|_| not("true or false"))?),
                Kind::Number => Cell::Number(f.parse().map_err(|_| not("a number"))?),
            }));
        }
        rows.push(row);
    }
    Ok(Table { columns, rows })
}

/// The tables of the shards of one sweep as one: rows by index, columns in order of first
/// appearance over those rows (what [`table_of`] gives for all the rows at once).
pub fn merge_tables(parts: Vec<Table>) -> Table {
    let mut rows: Vec<Vec<(String, Cell)>> = Vec::new();
    for part in parts {
        for row in part.rows {
            rows.push(
                part.columns
                    .iter()
                    .zip(row)
                    .filter_map(|(c, v)| v.map(|v| (c.clone(), v)))
                    .collect(),
            );
        }
    }
    let index = |r: &Vec<(String, Cell)>| match r.first() {
        Some((_, Cell::Index(i))) => *i,
        _ => u64::MAX,
    };
    rows.sort_by_key(index);
    from_named(rows)
}

/// The case indices of a table's rows.
pub fn indices(table: &Table) -> Vec<u64> {
    table
        .rows
        .iter()
        .filter_map(|r| match r.first() {
            Some(Some(Cell::Index(i))) => Some(*i),
            _ => None,
        })
        .collect()
}

/// results.arrow: the table as an Arrow IPC file of one record batch (u64 `index`, utf8
/// `case`, bool `interrupted`, f64 the others; empty cells null).
#[cfg(feature = "arrow")]
pub fn table_arrow(table: &Table) -> Result<Vec<u8>, OutputError> {
    use std::sync::Arc;

    use arrow_array::{
        ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array,
    };
    use arrow_schema::{DataType, Field, Schema};

    let column = |i: usize| table.rows.iter().map(move |r| r[i].as_ref());
    let mut fields = Vec::new();
    let mut arrays: Vec<ArrayRef> = Vec::new();
    for (i, name) in table.columns.iter().enumerate() {
        let (t, a): (DataType, ArrayRef) = match kind(name) {
            Kind::Index => (
                DataType::UInt64,
                Arc::new(UInt64Array::from_iter(column(i).map(|c| match c {
                    Some(Cell::Index(v)) => Some(*v),
                    _ => None,
                }))),
            ),
            Kind::Text => (
                DataType::Utf8,
                Arc::new(StringArray::from_iter(column(i).map(|c| match c {
                    Some(Cell::Text(v)) => Some(v.as_str()),
                    _ => None,
                }))),
            ),
            Kind::Flag => (
                DataType::Boolean,
                Arc::new(BooleanArray::from_iter(column(i).map(|c| match c {
                    Some(Cell::Flag(v)) => Some(*v),
                    _ => None,
                }))),
            ),
            Kind::Number => (
                DataType::Float64,
                Arc::new(Float64Array::from_iter(column(i).map(|c| match c {
                    Some(Cell::Number(v)) => Some(*v),
                    _ => None,
                }))),
            ),
        };
        fields.push(Field::new(name, t, true));
        arrays.push(a);
    }
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(OutputError::encode)?;
    let mut bytes = Vec::new();
    let mut writer =
        arrow_ipc::writer::FileWriter::try_new(&mut bytes, &schema).map_err(OutputError::encode)?;
    writer.write(&batch).map_err(OutputError::encode)?;
    writer.finish().map_err(OutputError::encode)?;
    drop(writer);
    Ok(bytes)
}

/// Stages `<stem>.csv` (and `<stem>.arrow` with the `arrow` feature) of `table` in `dir`.
pub fn stage_table(
    staged: &mut crate::files::Staged,
    dir: &Path,
    stem: &str,
    table: &Table,
) -> Result<(), OutputError> {
    staged.write(
        &dir.join(format!("{stem}.csv")),
        table_csv(table).as_bytes(),
    )?;
    #[cfg(feature = "arrow")]
    staged.write(&dir.join(format!("{stem}.arrow")), &table_arrow(table)?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::correlated::CorrelatedLoads;
    use crate::pipeline::sweep::OutputPeak;

    fn row(index: usize, stations: bool) -> CaseRow {
        CaseRow {
            index,
            name: format!("a={index}"),
            value: index as f64 * 0.1,
            folder: format!("a={index}"),
            values: vec![index as f64 * 0.1, -0.0],
            max_real_eigenvalue: -1.0 / 3.0,
            interrupted: index == 2,
            peaks: vec![OutputPeak {
                output: "lift".into(),
                unit: "N".into(),
                max_abs: 1e-300 * index as f64,
                time_of_max_abs: 0.0005 * index as f64,
            }],
            correlated_loads: if stations {
                vec![CorrelatedLoads {
                    station: "root".into(),
                    quantity: "shear".into(),
                    extreme: "max".into(),
                    time: 0.1,
                    shear: f64::MAX,
                    bending: -f64::MIN_POSITIVE,
                    torsion: 2.0f64.sqrt(),
                }]
            } else {
                Vec::new()
            },
            steady_loads: Vec::new(),
        }
    }

    /// The CSV reads back to the same cells, bits included (-0.0, the extremes of f64); a
    /// row without a station point leaves its cells empty; shards merge to the whole table.
    #[test]
    fn csv_round_trips_and_shards_merge_to_the_whole() {
        let parameters = vec!["a".to_string(), "b".to_string()];
        let rows: Vec<CaseRow> = (0..5).map(|i| row(i, i != 0)).collect();
        let whole = table_of(&parameters, &rows);
        assert_eq!(
            whole.columns[..7],
            [
                "index",
                "case",
                "a",
                "b",
                "max_real_eigenvalue",
                "interrupted",
                "lift.max_abs"
            ]
        );
        assert_eq!(whole.rows[0][9], None);
        let text = table_csv(&whole);
        let back = parse_csv(&text, Path::new("results.csv")).unwrap();
        assert_eq!(format!("{back:?}"), format!("{whole:?}"));
        let shard = |i: usize| {
            let part: Vec<CaseRow> = rows.iter().filter(|r| r.index % 2 == i).cloned().collect();
            parse_csv(
                &table_csv(&table_of(&parameters, &part)),
                Path::new("s.csv"),
            )
            .unwrap()
        };
        // Shard 1 holds no row without stations; the merge still orders the columns as
        // the whole table does.
        let merged = merge_tables(vec![shard(1), shard(0)]);
        assert_eq!(table_csv(&merged), text);
        assert_eq!(indices(&merged), [0, 1, 2, 3, 4]);
        let e = parse_csv("index,case\n1,x,3\n", Path::new("r.csv")).unwrap_err();
        assert_eq!(e.to_string(), "r.csv line 2: 3 fields, the header has 2");
    }
}
