//! A table of named columns written as CSV and as Parquet, for the sweep's results (one row per
//! run) and whatever else the master writes as columns. Parquet through the `parquet` crate's
//! column writers (arrow-rs without its Arrow layer: the table is already columnar).

use std::path::Path;
use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::error::Error;

#[derive(Clone, Debug, PartialEq)]
pub enum Column {
    Float(Vec<f64>),
    Int(Vec<i64>),
    Text(Vec<String>),
}

impl Column {
    pub fn len(&self) -> usize {
        match self {
            Column::Float(v) => v.len(),
            Column::Int(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column as numbers (whole numbers exactly, far below 2^53), or None for text.
    /// The rows `rows` of the column, in that order.
    pub fn select(&self, rows: &[usize]) -> Column {
        match self {
            Column::Float(v) => Column::Float(rows.iter().map(|&r| v[r]).collect()),
            Column::Int(v) => Column::Int(rows.iter().map(|&r| v[r]).collect()),
            Column::Text(v) => Column::Text(rows.iter().map(|&r| v[r].clone()).collect()),
        }
    }

    pub fn numbers(&self) -> Option<Vec<f64>> {
        match self {
            Column::Float(v) => Some(v.clone()),
            Column::Int(v) => Some(v.iter().map(|&x| x as f64).collect()),
            Column::Text(_) => None,
        }
    }

    /// Row `i` as CSV text: numbers in their shortest exact form (`{:?}`), so they read back
    /// bit for bit.
    fn text(&self, i: usize) -> String {
        match self {
            Column::Float(v) => format!("{:?}", v[i]),
            Column::Int(v) => v[i].to_string(),
            Column::Text(v) => v[i].clone(),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    pub names: Vec<String>,
    pub columns: Vec<Column>,
}

/// Writes `path` through a temporary file beside it, renamed when complete: a reader never sees
/// half a table, and an interrupted write leaves the old one. The table gets the permissions of
/// the one it replaces, or those of any new file (0666 less the umask), not a temporary file's
/// 0600.
fn replace(
    path: &Path,
    write: impl FnOnce(&std::fs::File) -> Result<(), Error>,
) -> Result<(), Error> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let file = builder.tempfile_in(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })?;
    if let Ok(old) = std::fs::metadata(path) {
        // set, not masked by the umask as a file's creation is
        file.as_file()
            .set_permissions(old.permissions())
            .map_err(|source| Error::Io {
                path: path.to_owned(),
                source,
            })?;
    }
    write(file.as_file())?;
    file.persist(path).map_err(|e| Error::Io {
        path: path.to_owned(),
        source: e.error,
    })?;
    Ok(())
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    pub fn write_csv(&self, path: &Path) -> Result<(), Error> {
        replace(path, |file| {
            let mut w = csv::Writer::from_writer(std::io::BufWriter::new(file));
            let failed = |e: csv::Error| Error::io(path, e);
            w.write_record(&self.names).map_err(failed)?;
            for i in 0..self.rows() {
                w.write_record(self.columns.iter().map(|c| c.text(i)))
                    .map_err(failed)?;
            }
            w.flush().map_err(|e| Error::io(path, e))
        })
    }

    pub fn write_parquet(&self, path: &Path) -> Result<(), Error> {
        let failed = |e: parquet::errors::ParquetError| Error::io(path, e);
        replace(path, |file| {
            let file = file.try_clone().map_err(|e| Error::io(path, e))?;
            let mut writer = Parquet::new(file, &self.names, &self.columns).map_err(failed)?;
            writer.write_group(&self.columns).map_err(failed)?;
            writer.close().map_err(failed)
        })
    }

    /// A table as [`Table::write_csv`] or [`Table::write_parquet`] wrote it (by the name's
    /// extension): from CSV, a column of whole numbers is Int, of numbers Float, else Text. A
    /// file that cannot be read as a table is an [`Error::Io`] on it.
    pub fn load(path: &Path) -> Result<Table, Error> {
        if path.extension().is_some_and(|e| e == "parquet") {
            read_parquet(path)
        } else {
            read_csv(path)
        }
    }
}

/// A run's results by column name (`time` and `component.variable`), every value a number.
pub type Results = std::collections::BTreeMap<String, Vec<f64>>;

/// The results of a run as the master writes them (see [`crate::record`]): CSV in fmpy's layout
/// (quoted header, time first) or Parquet, by the name's extension. The one reader of results:
/// `vifs plot` and `vifs animate` read through it.
pub fn read_results(path: &Path) -> Result<Results, Error> {
    Table::load(path)?.into_results(path)
}

impl Table {
    /// The table as a run's results, every column numbers; `path` names it in errors.
    pub fn into_results(self, path: &Path) -> Result<Results, Error> {
        self.names
            .into_iter()
            .zip(self.columns)
            .map(|(name, column)| match column.numbers() {
                Some(v) => Ok((name, v)),
                None => Err(Error::io(
                    path,
                    format!("column {name} holds text, not numbers: not the results of a run"),
                )),
            })
            .collect()
    }
}

/// Apache Parquet, a row group at a time: one required column per name, of the kind of its
/// [`Column`], plain encoding, uncompressed (doubles of a simulation hardly compress, and the
/// codecs would add to the build).
pub struct Parquet<W: std::io::Write + Send> {
    writer: SerializedFileWriter<W>,
}

impl<W: std::io::Write + Send> Parquet<W> {
    /// A file of columns named `names`, each of the kind of its `kinds` column.
    pub fn new(
        out: W,
        names: &[impl AsRef<str>],
        kinds: &[Column],
    ) -> parquet::errors::Result<Parquet<W>> {
        let fields = names
            .iter()
            .zip(kinds)
            .map(|(name, column)| {
                let (physical, logical) = match column {
                    Column::Float(_) => (Physical::DOUBLE, None),
                    Column::Int(_) => (Physical::INT64, None),
                    Column::Text(_) => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
                };
                Type::primitive_type_builder(name.as_ref(), physical)
                    .with_repetition(Repetition::REQUIRED)
                    .with_logical_type(logical)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let schema = Type::group_type_builder("table")
            .with_fields(fields)
            .build()?;
        let properties = WriterProperties::builder()
            .set_dictionary_enabled(false)
            .set_created_by(format!("vifs {}", env!("CARGO_PKG_VERSION")))
            .build();
        let writer = SerializedFileWriter::new(out, Arc::new(schema), Arc::new(properties))?;
        Ok(Parquet { writer })
    }

    /// One row group of `columns`, of the kinds the file was made with.
    pub fn write_group(&mut self, columns: &[Column]) -> parquet::errors::Result<()> {
        let mut group = self.writer.next_row_group()?;
        for column in columns {
            let mut w = group.next_column()?.ok_or_else(|| {
                parquet::errors::ParquetError::General("more columns than in the schema".into())
            })?;
            match column {
                Column::Float(v) => w.typed::<DoubleType>().write_batch(v, None, None),
                Column::Int(v) => w.typed::<Int64Type>().write_batch(v, None, None),
                Column::Text(v) => {
                    let bytes: Vec<ByteArray> =
                        v.iter().map(|s| ByteArray::from(s.as_str())).collect();
                    w.typed::<ByteArrayType>().write_batch(&bytes, None, None)
                }
            }?;
            w.close()?;
        }
        group.close()?;
        Ok(())
    }

    /// Writes the footer.
    pub fn close(self) -> parquet::errors::Result<()> {
        self.writer.close().map(|_| ())
    }
}

/// A CSV table, each column parsed as it is read (whole numbers, else numbers); the columns
/// found to hold text are read again as text, a second pass over the file only where there are
/// any (a sweep's status and error, never a run's results).
fn read_csv(path: &Path) -> Result<Table, Error> {
    let failed = |e: csv::Error| Error::io(path, e);
    let mut reader = csv::Reader::from_path(path).map_err(failed)?;
    let names: Vec<String> = reader
        .headers()
        .map_err(failed)?
        .iter()
        .map(String::from)
        .collect();
    let mut floats: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut ints: Vec<Option<Vec<i64>>> = vec![Some(Vec::new()); names.len()];
    let mut text = vec![false; names.len()];
    let mut record = csv::ByteRecord::new();
    while reader.read_byte_record(&mut record).map_err(failed)? {
        for (i, field) in record.iter().enumerate() {
            if text[i] {
                continue;
            }
            let Ok(field) = std::str::from_utf8(field) else {
                text[i] = true;
                continue;
            };
            if let Some(v) = &mut ints[i] {
                match field.parse::<i64>() {
                    Ok(x) => v.push(x),
                    Err(_) => ints[i] = None,
                }
            }
            match field.parse::<f64>() {
                Ok(x) => floats[i].push(x),
                Err(_) => text[i] = true,
            }
        }
    }
    let mut texts = text_columns(path, &text)?;
    let columns = (0..names.len())
        .map(|i| match (text[i], ints[i].take()) {
            (true, _) => Column::Text(std::mem::take(&mut texts[i])),
            (false, Some(v)) => Column::Int(v),
            (false, None) => Column::Float(std::mem::take(&mut floats[i])),
        })
        .collect();
    Ok(Table { names, columns })
}

/// The columns `text` says hold text, read as text (empty for the others).
fn text_columns(path: &Path, text: &[bool]) -> Result<Vec<Vec<String>>, Error> {
    let mut columns = vec![Vec::new(); text.len()];
    if !text.contains(&true) {
        return Ok(columns);
    }
    let failed = |e: csv::Error| Error::io(path, e);
    let mut reader = csv::Reader::from_path(path).map_err(failed)?;
    for record in reader.records() {
        let record = record.map_err(failed)?;
        for (i, field) in record.iter().enumerate().filter(|(i, _)| text[*i]) {
            columns[i].push(field.to_owned());
        }
    }
    Ok(columns)
}

fn read_parquet(path: &Path) -> Result<Table, Error> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let failed = |e: parquet::errors::ParquetError| Error::io(path, e);
    let file = std::fs::File::open(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    let reader = SerializedFileReader::new(file).map_err(failed)?;
    let schema = reader.metadata().file_metadata().schema_descr();
    let names: Vec<String> = schema
        .columns()
        .iter()
        .map(|c| c.name().to_owned())
        .collect();
    let mut columns: Vec<Column> = schema
        .columns()
        .iter()
        .map(|c| match c.physical_type() {
            Physical::DOUBLE => Column::Float(Vec::new()),
            Physical::INT64 => Column::Int(Vec::new()),
            _ => Column::Text(Vec::new()),
        })
        .collect();
    for row in reader.get_row_iter(None).map_err(failed)? {
        let row = row.map_err(failed)?;
        for (column, (name, field)) in columns.iter_mut().zip(row.get_column_iter()) {
            match (column, field) {
                (Column::Float(v), Field::Double(x)) => v.push(*x),
                (Column::Int(v), Field::Long(x)) => v.push(*x),
                (Column::Text(v), Field::Str(x)) => v.push(x.clone()),
                (_, field) => {
                    return Err(Error::io(
                        path,
                        format!("column {name} holds {field}, not a number or text"),
                    ));
                }
            }
        }
    }
    Ok(Table { names, columns })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_reads_back_from_csv_and_parquet() {
        let table = Table {
            names: vec!["run".into(), "x".into(), "status".into()],
            columns: vec![
                Column::Int(vec![0, 1]),
                Column::Float(vec![0.1 + 0.2, f64::NAN]),
                Column::Text(vec!["ok".into(), "failed, badly".into()]),
            ],
        };
        let dir = tempfile::tempdir().unwrap();
        for name in ["t.csv", "t.parquet"] {
            let path = dir.path().join(name);
            if name.ends_with("csv") {
                table.write_csv(&path).unwrap();
            } else {
                table.write_parquet(&path).unwrap();
            }
            let back = Table::load(&path).unwrap();
            assert_eq!(back.names, table.names);
            assert_eq!(back.columns[0], table.columns[0]);
            assert_eq!(back.columns[2], table.columns[2]);
            let Column::Float(x) = &back.columns[1] else {
                panic!("{name}: {:?}", back.columns[1])
            };
            assert_eq!(x[0].to_bits(), (0.1f64 + 0.2).to_bits());
            assert!(x[1].is_nan());
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_table_has_the_permissions_of_any_new_file_or_of_the_one_it_replaces() {
        use std::os::unix::fs::PermissionsExt;
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let table = Table::default();
        let path = dir.path().join("t.csv");
        table.write_csv(&path).unwrap();
        assert_eq!(mode(&path), mode(&plain));
        for kept in [0o640, 0o666] {
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(kept)).unwrap();
            table.write_csv(&path).unwrap();
            assert_eq!(mode(&path), kept);
        }
    }
}
