//! A table of named `f64` columns written as Parquet as it streams: rows are buffered into row
//! groups of [`ROWS_PER_GROUP`] and each full group is written out, so memory stays bounded by
//! one group whatever the number of rows.
//!
//! The file uses the `parquet` crate's core writer only (no Arrow, no compression codecs): every
//! column is a required `DOUBLE`, uncompressed, with the crate's default encodings and
//! statistics, which polars, pandas (pyarrow) and DuckDB read as a table of float64 columns.

use parquet::basic::{Repetition, Type as PhysicalType};
use parquet::data_type::DoubleType;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::io::Write;
use std::sync::Arc;

/// Rows per row group.
pub const ROWS_PER_GROUP: usize = 8192;

/// A Parquet table being written.
pub struct ParquetTable<W: Write + Send> {
    writer: SerializedFileWriter<W>,
    /// `[column][row]` of the group being filled.
    group: Vec<Vec<f64>>,
}

impl<W: Write + Send> ParquetTable<W> {
    /// Starts a table with the columns `names` on `sink`.
    pub fn new(sink: W, names: &[String]) -> parquet::errors::Result<Self> {
        let fields = names
            .iter()
            .map(|n| {
                Type::primitive_type_builder(n, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::REQUIRED)
                    .build()
                    .map(Arc::new)
            })
            .collect::<parquet::errors::Result<Vec<_>>>()?;
        let schema = Type::group_type_builder("ridespec")
            .with_fields(fields)
            .build()?;
        let props = WriterProperties::builder()
            .set_created_by(format!("ridespec {}", env!("CARGO_PKG_VERSION")))
            .build();
        let writer = SerializedFileWriter::new(sink, Arc::new(schema), Arc::new(props))?;
        Ok(ParquetTable {
            writer,
            group: vec![Vec::with_capacity(ROWS_PER_GROUP); names.len()],
        })
    }

    /// Appends one row (one value per column).
    pub fn push(&mut self, row: &[f64]) -> parquet::errors::Result<()> {
        if row.len() != self.group.len() {
            return Err(parquet::errors::ParquetError::General(format!(
                "a row of {} values for {} columns",
                row.len(),
                self.group.len()
            )));
        }
        for (col, &x) in self.group.iter_mut().zip(row) {
            col.push(x);
        }
        if self.group[0].len() >= ROWS_PER_GROUP {
            self.flush_group()?;
        }
        Ok(())
    }

    fn flush_group(&mut self) -> parquet::errors::Result<()> {
        if self.group.first().is_none_or(|c| c.is_empty()) {
            return Ok(());
        }
        let mut rg = self.writer.next_row_group()?;
        let mut k = 0;
        while let Some(mut col) = rg.next_column()? {
            col.typed::<DoubleType>()
                .write_batch(&self.group[k], None, None)?;
            col.close()?;
            k += 1;
        }
        rg.close()?;
        for c in &mut self.group {
            c.clear();
        }
        Ok(())
    }

    /// Writes the last group and the footer; returns the sink.
    pub fn finish(mut self) -> parquet::errors::Result<W> {
        self.flush_group()?;
        self.writer.into_inner()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::file::reader::{FileReader, SerializedFileReader};

    #[test]
    fn reads_back_what_was_written_across_row_groups() {
        let names: Vec<String> = ["a_m", "b_rad"].iter().map(|s| s.to_string()).collect();
        let mut t = ParquetTable::new(Vec::new(), &names).unwrap();
        let n = ROWS_PER_GROUP + 7;
        for i in 0..n {
            t.push(&[i as f64 * 0.5, -(i as f64) / 3.0]).unwrap();
        }
        let bytes = t.finish().unwrap();
        let mut file = tempfile::tempfile().unwrap();
        file.write_all(&bytes).unwrap();
        let reader = SerializedFileReader::new(file).unwrap();
        assert_eq!(reader.metadata().num_row_groups(), 2);
        let mut count = 0;
        for (i, row) in reader.get_row_iter(None).unwrap().enumerate() {
            let row = row.unwrap();
            let cols: Vec<(String, f64)> = row
                .get_column_iter()
                .map(|(name, f)| match f {
                    parquet::record::Field::Double(x) => (name.clone(), *x),
                    other => panic!("not a double: {other:?}"),
                })
                .collect();
            assert_eq!(cols[0], ("a_m".to_string(), i as f64 * 0.5));
            assert_eq!(cols[1], ("b_rad".to_string(), -(i as f64) / 3.0));
            count += 1;
        }
        assert_eq!(count, n);
    }
}
