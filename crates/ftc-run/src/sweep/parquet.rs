//! The sweep table as Parquet (one row group, plain encoding, no compression), written with
//! the `parquet` crate's column writers. Column names are the CSV's with every character
//! outside [A-Za-z0-9_] replaced by `_` (Parquet tools choke on dots in names).

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;

use super::table::{column_name, Layout, Row};
use crate::Error;

/// (values present, definition levels) of an optional column.
fn optional<T: Clone>(v: impl Iterator<Item = Option<T>>) -> (Vec<T>, Vec<i16>) {
    let mut vals = Vec::new();
    let mut defs = Vec::new();
    for x in v {
        defs.push(x.is_some() as i16);
        vals.extend(x);
    }
    (vals, defs)
}

/// results.parquet of these rows.
pub fn write(layout: &Layout, rows: &[Row], path: &Path) -> Result<(), Error> {
    let fail = |e: parquet::errors::ParquetError| Error::Table(format!("cannot write {}: {e}", path.display()));
    let mut fields = vec!["REQUIRED INT64 case;".to_string()];
    fields.extend(layout.axes.iter().map(|a| format!("REQUIRED DOUBLE {};", column_name(a))));
    fields.push("OPTIONAL BOOLEAN completed;".into());
    fields.push("OPTIONAL DOUBLE t_end;".into());
    fields.extend(layout.metrics.iter().map(|m| format!("OPTIONAL DOUBLE {};", column_name(m))));
    fields.push("OPTIONAL BYTE_ARRAY error (UTF8);".into());
    let schema = Arc::new(parse_message_type(&format!("message sweep {{ {} }}", fields.join(" "))).map_err(fail)?);
    let file = File::create(path).map_err(Error::io("write", path))?;
    let mut writer = SerializedFileWriter::new(file, schema, Arc::new(WriterProperties::builder().build())).map_err(fail)?;
    let mut group = writer.next_row_group().map_err(fail)?;
    let mut col = 0usize;
    let n_axes = layout.axes.len();
    while let Some(mut c) = group.next_column().map_err(fail)? {
        let m = col.wrapping_sub(n_axes + 3);
        if col == 0 {
            let v: Vec<i64> = rows.iter().map(|r| r.index as i64).collect();
            c.typed::<Int64Type>().write_batch(&v, None, None).map_err(fail)?;
        } else if col <= n_axes {
            let v: Vec<f64> = rows.iter().map(|r| r.values[col - 1]).collect();
            c.typed::<DoubleType>().write_batch(&v, None, None).map_err(fail)?;
        } else if col == n_axes + 1 {
            let (v, d) = optional(rows.iter().map(|r| r.completed));
            c.typed::<BoolType>().write_batch(&v, Some(&d), None).map_err(fail)?;
        } else if col == n_axes + 2 {
            let (v, d) = optional(rows.iter().map(|r| r.t_end));
            c.typed::<DoubleType>().write_batch(&v, Some(&d), None).map_err(fail)?;
        } else if m < layout.metrics.len() {
            let (v, d) = optional(rows.iter().map(|r| r.metrics[m]));
            c.typed::<DoubleType>().write_batch(&v, Some(&d), None).map_err(fail)?;
        } else {
            let (v, d) = optional(rows.iter().map(|r| r.error.as_deref().map(|e| ByteArray::from(e.as_bytes().to_vec()))));
            c.typed::<ByteArrayType>().write_batch(&v, Some(&d), None).map_err(fail)?;
        }
        c.close().map_err(fail)?;
        col += 1;
    }
    group.close().map_err(fail)?;
    writer.close().map_err(fail)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    #[test]
    fn parquet_holds_the_rows() {
        let l = Layout::new(vec!["faults[0].onset".into()], 3, 2, vec![]);
        let rows: Vec<Row> = (0..5)
            .map(|i| Row { index: i, values: vec![i as f64 * 0.5], completed: Some(i != 3), t_end: Some(40.0), metrics: (0..l.metrics.len()).map(|k| (k != 1).then_some(k as f64)).collect(), error: (i == 3).then(|| "diverged".to_string()) })
            .collect();
        let path = std::env::temp_dir().join(format!("ftc-parquet-{}.parquet", std::process::id()));
        write(&l, &rows, &path).unwrap();
        let reader = SerializedFileReader::new(File::open(&path).unwrap()).unwrap();
        assert_eq!(reader.metadata().file_metadata().num_rows(), 5);
        let got: Vec<_> = reader.get_row_iter(None).unwrap().map(|r| r.unwrap()).collect();
        let cols: Vec<(String, Field)> = got[3].get_column_iter().map(|(n, f)| (n.clone(), f.clone())).collect();
        assert_eq!(cols[0], ("case".to_string(), Field::Long(3)));
        assert_eq!(cols[1], ("faults_0__onset".to_string(), Field::Double(1.5)));
        assert_eq!(cols[2].1, Field::Bool(false));
        assert_eq!(cols[5].1, Field::Null);
        assert_eq!(cols.last().unwrap().1, Field::Str("diverged".into()));
        std::fs::remove_file(&path).ok();
    }
}
