//! Parquet files through Arrow: writing tables one row group per batch (LeRobot writes one
//! per episode), reading them back, and the column shapes LeRobot's `datasets` features
//! become (a `List(Value, length=d)` is a fixed-size list, an `Image` a struct of PNG bytes
//! and a path).

use std::collections::HashMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::Arc;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, Float64Type, Int64Type, UInt64Type};
use arrow_array::{
    Array, ArrayRef, BinaryArray, FixedSizeListArray, Float32Array, Float64Array, Int64Array,
    ListArray, RecordBatch, StringArray, StructArray,
};
use arrow_buffer::OffsetBuffer;
use arrow_schema::{DataType, Field, Fields, Schema};
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;

use super::LerobotError;

/// Write `batches` (one schema) to a new file at `path`, one row group each, with
/// `metadata` added to the schema's key-value metadata. Returns the file's size.
pub fn write_table(
    path: &Path,
    batches: &[RecordBatch],
    metadata: HashMap<String, String>,
) -> Result<u64, LerobotError> {
    let err = |e: &dyn std::fmt::Display| LerobotError::at(path, format!("cannot write: {e}"));
    let Some(first) = batches.first() else {
        return Err(LerobotError::at(path, "nothing to write"));
    };
    let schema = Arc::new(first.schema().as_ref().clone().with_metadata(metadata));
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| err(&e))?;
    }
    let file = File::options()
        .write(true)
        .create_new(true)
        .open(path)
        .map_err(|e| err(&e))?;
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by(format!("redress {}", env!("CARGO_PKG_VERSION")))
        // A row group per batch, however long the episode.
        .set_max_row_group_row_count(None)
        .build();
    let mut w = ArrowWriter::try_new(BufWriter::new(file), schema.clone(), Some(props))
        .map_err(|e| err(&e))?;
    for b in batches {
        let b = b.clone().with_schema(schema.clone()).map_err(|e| err(&e))?;
        w.write(&b).map_err(|e| err(&e))?;
        w.flush().map_err(|e| err(&e))?;
    }
    w.close().map_err(|e| err(&e))?;
    std::fs::metadata(path)
        .map(|m| m.len())
        .map_err(|e| err(&e))
}

/// Read every row of the Parquet file at `path`, with its schema's key-value metadata.
pub fn read_table(path: &Path) -> Result<Vec<RecordBatch>, LerobotError> {
    let file = File::open(path).map_err(|e| LerobotError::at(path, format!("cannot read: {e}")))?;
    let bad = |e: &dyn std::fmt::Display| {
        LerobotError::at(path, format!("not a readable Parquet file: {e}"))
    };
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| bad(&e))?
        .with_batch_size(8192)
        .build()
        .map_err(|e| bad(&e))?;
    reader
        .map(|b| b.map_err(|e| bad(&e)))
        .collect::<Result<Vec<_>, _>>()
}

/// The list item field pyarrow and `datasets` name `item`.
fn item(dt: DataType) -> Arc<Field> {
    Arc::new(Field::new("item", dt, true))
}

/// A column of `d` float32 values per row (`values` row after row).
pub fn fixed_f32(values: Vec<f32>, d: usize) -> ArrayRef {
    Arc::new(FixedSizeListArray::new(
        item(DataType::Float32),
        d as i32,
        Arc::new(Float32Array::from(values)),
        None,
    ))
}

/// A column of `d` float64 values per row.
pub fn fixed_f64(values: Vec<f64>, d: usize) -> ArrayRef {
    Arc::new(FixedSizeListArray::new(
        item(DataType::Float64),
        d as i32,
        Arc::new(Float64Array::from(values)),
        None,
    ))
}

/// An `Image` column: a struct of the PNG `bytes` and a null `path` per row.
pub fn images(pngs: Vec<Vec<u8>>) -> ArrayRef {
    let n = pngs.len();
    let fields = Fields::from(vec![
        Field::new("bytes", DataType::Binary, true),
        Field::new("path", DataType::Utf8, true),
    ]);
    let bytes = BinaryArray::from_iter_values(pngs.iter());
    let paths = StringArray::new_null(n);
    Arc::new(StructArray::new(
        fields,
        vec![Arc::new(bytes), Arc::new(paths)],
        None,
    ))
}

/// A column whose rows are nested lists of float64 (`shape` per row), as pyarrow makes of
/// numpy arrays turned into Python lists.
pub fn nested_f64(rows: &[Vec<f64>], shape: &[usize]) -> ArrayRef {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    nest(Arc::new(Float64Array::from(flat)), shape)
}

/// As [`nested_f64`] for int64 rows.
pub fn nested_i64(rows: &[Vec<i64>], shape: &[usize]) -> ArrayRef {
    let flat: Vec<i64> = rows.iter().flatten().copied().collect();
    nest(Arc::new(Int64Array::from(flat)), shape)
}

fn nest(mut array: ArrayRef, shape: &[usize]) -> ArrayRef {
    for &d in shape.iter().rev() {
        let lists = array.len() / d.max(1);
        let offsets = OffsetBuffer::from_lengths(std::iter::repeat_n(d, lists));
        array = Arc::new(ListArray::new(
            item(array.data_type().clone()),
            offsets,
            array,
            None,
        ));
    }
    array
}

/// A column whose rows are lists of strings.
pub fn string_lists(rows: &[Vec<String>]) -> ArrayRef {
    let offsets = OffsetBuffer::from_lengths(rows.iter().map(Vec::len));
    let values = StringArray::from_iter_values(rows.iter().flatten());
    Arc::new(ListArray::new(
        item(DataType::Utf8),
        offsets,
        Arc::new(values),
        None,
    ))
}

/// A record batch of named columns.
pub fn batch(path: &Path, columns: Vec<(String, ArrayRef)>) -> Result<RecordBatch, LerobotError> {
    let fields: Vec<Field> = columns
        .iter()
        .map(|(n, a)| Field::new(n, a.data_type().clone(), true))
        .collect();
    RecordBatch::try_new(
        Arc::new(Schema::new(fields)),
        columns.into_iter().map(|(_, a)| a).collect(),
    )
    .map_err(|e| LerobotError::at(path, format!("cannot assemble the table: {e}")))
}

/// Reading one batch's columns, each error naming the file and the column.
pub struct Columns<'a> {
    /// The file the batch is from.
    pub path: &'a Path,
    /// The batch.
    pub batch: &'a RecordBatch,
}

impl<'a> Columns<'a> {
    fn bad(&self, name: &str, message: impl std::fmt::Display) -> LerobotError {
        LerobotError::at(self.path, format!("column \"{name}\": {message}"))
    }

    /// Whether the batch has the column.
    pub fn has(&self, name: &str) -> bool {
        self.batch.column_by_name(name).is_some()
    }

    fn get(&self, name: &str) -> Result<&'a ArrayRef, LerobotError> {
        let col = self
            .batch
            .column_by_name(name)
            .ok_or_else(|| LerobotError::at(self.path, format!("has no column \"{name}\"")))?;
        if col.null_count() > 0 {
            return Err(self.bad(name, "has null values"));
        }
        Ok(col)
    }

    /// An int64 column.
    pub fn i64s(&self, name: &str) -> Result<Vec<i64>, LerobotError> {
        let col = self.get(name)?;
        if let Some(a) = col.as_primitive_opt::<Int64Type>() {
            return Ok(a.values().to_vec());
        }
        Err(self.bad(name, format!("is {}, expected int64", col.data_type())))
    }

    /// A uint64 column (or an int64 one holding no negative value).
    pub fn u64s(&self, name: &str) -> Result<Vec<u64>, LerobotError> {
        let col = self.get(name)?;
        if let Some(a) = col.as_primitive_opt::<UInt64Type>() {
            return Ok(a.values().to_vec());
        }
        if let Some(a) = col.as_primitive_opt::<Int64Type>() {
            return a
                .values()
                .iter()
                .map(|v| u64::try_from(*v).map_err(|_| self.bad(name, format!("holds {v}"))))
                .collect();
        }
        Err(self.bad(name, format!("is {}, expected uint64", col.data_type())))
    }

    /// A float column (float32 or float64) of one value per row.
    pub fn f64s(&self, name: &str) -> Result<Vec<f64>, LerobotError> {
        let col = self.get(name)?;
        floats(col).ok_or_else(|| {
            self.bad(
                name,
                format!("is {}, expected float32 or float64", col.data_type()),
            )
        })
    }

    /// A column of `d` floats per row, row after row: a fixed-size list (as `datasets`
    /// writes a `List(length=d)`) or a list of `d` in every row.
    pub fn vectors(&self, name: &str, d: usize) -> Result<Vec<f64>, LerobotError> {
        let col = self.get(name)?;
        let expected = || {
            self.bad(
                name,
                format!(
                    "is {}, expected a list of {d} float32 (or float64) per row",
                    col.data_type()
                ),
            )
        };
        let values = if let Some(a) = col.as_fixed_size_list_opt() {
            if a.value_length() as usize != d {
                return Err(expected());
            }
            a.values().slice(a.offset() * d, a.len() * d)
        } else if let Some(a) = col.as_list_opt::<i32>() {
            if let Some(row) = a
                .value_offsets()
                .windows(2)
                .position(|w| w[1] - w[0] != d as i32)
            {
                return Err(self.bad(
                    name,
                    format!(
                        "row {row} holds {} values, expected {d}",
                        a.value_length(row)
                    ),
                ));
            }
            let start = a.value_offsets()[0] as usize;
            a.values().slice(start, a.len() * d)
        } else {
            return Err(expected());
        };
        if values.null_count() > 0 {
            return Err(self.bad(name, "has null values"));
        }
        floats(&values).ok_or_else(expected)
    }

    /// A string column.
    pub fn strings(&self, name: &str) -> Result<Vec<String>, LerobotError> {
        let col = self.get(name)?;
        if let Some(a) = col.as_string_opt::<i32>() {
            return Ok(a
                .iter()
                .map(|s| s.unwrap_or_default().to_string())
                .collect());
        }
        if let Some(a) = col.as_string_opt::<i64>() {
            return Ok(a
                .iter()
                .map(|s| s.unwrap_or_default().to_string())
                .collect());
        }
        Err(self.bad(name, format!("is {}, expected string", col.data_type())))
    }

    /// An `Image` column's embedded bytes, one image per row.
    pub fn image_bytes(&self, name: &str) -> Result<Vec<&'a [u8]>, LerobotError> {
        let col = self.get(name)?;
        let expected = || {
            self.bad(
                name,
                format!(
                    "is {}, expected an image struct {{bytes: binary, path: string}}",
                    col.data_type()
                ),
            )
        };
        let s = col.as_struct_opt().ok_or_else(expected)?;
        let bytes = s.column_by_name("bytes").ok_or_else(expected)?;
        let b = bytes.as_binary_opt::<i32>().ok_or_else(expected)?;
        (0..b.len())
            .map(|i| {
                if b.is_null(i) {
                    Err(self.bad(
                        name,
                        format!("row {i}: the image is not embedded (only its path is)"),
                    ))
                } else {
                    Ok(b.value(i))
                }
            })
            .collect()
    }
}

fn floats(a: &ArrayRef) -> Option<Vec<f64>> {
    if let Some(v) = a.as_primitive_opt::<Float64Type>() {
        return Some(v.values().to_vec());
    }
    a.as_primitive_opt::<Float32Type>()
        .map(|v| v.values().iter().map(|x| f64::from(*x)).collect())
}
