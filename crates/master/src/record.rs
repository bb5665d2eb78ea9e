//! Recording a run: an observer of the stepping loop ([`Observer`]) that keeps the chosen columns
//! at every n-th communication point and writes them as CSV (fmpy's layout) or Apache Parquet, by
//! the output's extension. A run that fails keeps what it computed: the master finishes every
//! observer either way.

use crate::run::Observer;
use crate::table::{self, Column};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Which values to record and how often.
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// Patterns of `component.variable` names (`*`, `?`, `[...]` as in shell globs); empty is all.
    pub variables: Vec<String>,
    /// Record every n-th communication point (0 or 1: every one).
    pub interval: usize,
}

impl Selection {
    /// The indices of `columns` the patterns select, in the columns' order; a pattern that matches
    /// nothing is refused with the columns there are.
    pub fn indices(&self, columns: &[String]) -> Result<Vec<usize>, String> {
        if self.variables.is_empty() {
            return Ok((0..columns.len()).collect());
        }
        let patterns = self
            .variables
            .iter()
            .map(|p| glob::Pattern::new(p).map_err(|e| format!("--variables {p}: {e}")))
            .collect::<Result<Vec<_>, _>>()?;
        if let Some((text, _)) = self
            .variables
            .iter()
            .zip(&patterns)
            .find(|(_, p)| !columns.iter().any(|c| p.matches(c)))
        {
            return Err(format!(
                "--variables {text} matches no output (outputs: {})",
                columns.join(", ")
            ));
        }
        Ok((0..columns.len())
            .filter(|&i| patterns.iter().any(|p| p.matches(&columns[i])))
            .collect())
    }
}

/// The columns a [`Selection`] keeps, written by a [`Table`] writer.
pub struct Recorder {
    selection: Selection,
    path: PathBuf,
    table: Option<Box<dyn Table>>,
    indices: Vec<usize>,
    row: Vec<f64>,
}

/// A file of rows: time first, then the selected columns.
trait Table {
    fn row(&mut self, row: &[f64]) -> Result<(), String>;
    fn finish(&mut self) -> Result<(), String>;
}

impl Recorder {
    /// A recorder to `path`: Parquet for `.parquet`, otherwise CSV. The file is made at the
    /// run's start.
    pub fn new(path: &Path, selection: Selection) -> Recorder {
        Recorder {
            selection,
            path: path.to_owned(),
            table: None,
            indices: Vec::new(),
            row: Vec::new(),
        }
    }

    fn error(&self, e: impl std::fmt::Display) -> String {
        format!("{}: {e}", self.path.display())
    }
}

fn is_parquet(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

impl Observer for Recorder {
    fn start(&mut self, columns: &[String]) -> Result<(), String> {
        self.indices = self.selection.indices(columns)?;
        let names: Vec<&str> = std::iter::once("time")
            .chain(self.indices.iter().map(|&i| columns[i].as_str()))
            .collect();
        let file = File::create(&self.path).map_err(|e| self.error(e))?;
        self.table = Some(if is_parquet(&self.path) {
            Box::new(Parquet::new(file, &names).map_err(|e| self.error(e))?)
        } else {
            Box::new(Csv::new(file, &names).map_err(|e| self.error(e))?)
        });
        Ok(())
    }

    fn every(&self) -> usize {
        self.selection.interval.max(1)
    }

    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), String> {
        self.row.clear();
        self.row.push(time);
        self.row.extend(self.indices.iter().map(|&i| values[i]));
        let table = self.table.as_mut().ok_or("recording before the start")?;
        let result = table.row(&self.row);
        result.map_err(|e| self.error(e))
    }

    fn finish(&mut self) -> Result<(), String> {
        match self.table.take() {
            Some(mut table) => table.finish().map_err(|e| self.error(e)),
            None => Ok(()),
        }
    }
}

/// CSV in fmpy's layout (quoted headers, time first); each number the shortest text that reads
/// back to the same double (zmij, the successor of ryu by its author, which serde_json uses),
/// built in one reused line buffer.
pub struct Csv<W: Write> {
    out: BufWriter<W>,
    line: Vec<u8>,
    digits: zmij::Buffer,
}

impl<W: Write> Csv<W> {
    pub fn new(out: W, names: &[&str]) -> std::io::Result<Csv<W>> {
        let mut out = BufWriter::with_capacity(1 << 16, out);
        let header: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
        writeln!(out, "{}", header.join(","))?;
        Ok(Csv {
            out,
            line: Vec::new(),
            digits: zmij::Buffer::new(),
        })
    }

    pub fn write_row(&mut self, row: &[f64]) -> std::io::Result<()> {
        self.line.clear();
        for (i, &x) in row.iter().enumerate() {
            if i > 0 {
                self.line.push(b',');
            }
            // NaN and infinities come out as "NaN", "inf", "-inf", which pandas reads
            self.line
                .extend_from_slice(self.digits.format(x).as_bytes());
        }
        self.line.push(b'\n');
        self.out.write_all(&self.line)
    }
}

impl<W: Write> Table for Csv<W> {
    fn row(&mut self, row: &[f64]) -> Result<(), String> {
        self.write_row(row).map_err(|e| e.to_string())
    }

    fn finish(&mut self) -> Result<(), String> {
        self.out.flush().map_err(|e| e.to_string())
    }
}

/// Rows kept in memory column by column before they are written as one Parquet row group: about
/// 8 MB for 100 columns.
const ROWS_PER_GROUP: usize = 10_000;

/// Apache Parquet ([`table::Parquet`]): one DOUBLE column per name, written a row group at a time.
pub struct Parquet<W: Write + Send> {
    writer: Option<table::Parquet<W>>,
    columns: Vec<Column>,
}

impl<W: Write + Send> Parquet<W> {
    pub fn new(out: W, names: &[&str]) -> parquet::errors::Result<Parquet<W>> {
        let columns = vec![Column::Float(Vec::with_capacity(ROWS_PER_GROUP)); names.len()];
        Ok(Parquet {
            writer: Some(table::Parquet::new(out, names, &columns)?),
            columns,
        })
    }

    pub fn write_row(&mut self, row: &[f64]) -> parquet::errors::Result<()> {
        for (column, &x) in self.columns.iter_mut().zip(row) {
            if let Column::Float(v) = column {
                v.push(x);
            }
        }
        if self.columns[0].len() >= ROWS_PER_GROUP {
            self.write_group()?;
        }
        Ok(())
    }

    fn write_group(&mut self) -> parquet::errors::Result<()> {
        let writer = self.writer.as_mut().expect("open until closed");
        writer.write_group(&self.columns)?;
        for column in &mut self.columns {
            if let Column::Float(v) = column {
                v.clear();
            }
        }
        Ok(())
    }

    /// Writes what is buffered and the footer.
    pub fn close(&mut self) -> parquet::errors::Result<()> {
        if !self.columns[0].is_empty() {
            self.write_group()?;
        }
        if let Some(writer) = self.writer.take() {
            writer.close()?;
        }
        Ok(())
    }
}

impl<W: Write + Send> Table for Parquet<W> {
    fn row(&mut self, row: &[f64]) -> Result<(), String> {
        self.write_row(row).map_err(|e| e.to_string())
    }

    fn finish(&mut self) -> Result<(), String> {
        self.close().map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn columns() -> Vec<String> {
        ["body.position.x", "body.position.y", "aero.force.z"]
            .map(String::from)
            .to_vec()
    }

    #[test]
    fn patterns_select_columns_in_order_and_a_pattern_matching_nothing_is_named() {
        let select = |v: &[&str]| {
            Selection {
                variables: v.iter().map(|s| s.to_string()).collect(),
                interval: 1,
            }
            .indices(&columns())
        };
        assert_eq!(select(&[]).unwrap(), vec![0, 1, 2]);
        assert_eq!(select(&["aero.*", "body.position.x"]).unwrap(), vec![0, 2]);
        assert_eq!(select(&["body.position.?"]).unwrap(), vec![0, 1]);
        let e = select(&["body.*", "wind.*"]).unwrap_err();
        assert!(e.contains("wind.*") && e.contains("aero.force.z"), "{e}");
        assert!(select(&["body.[x"]).unwrap_err().contains("body.[x"));
    }

    #[test]
    fn csv_numbers_read_back_exactly() {
        let values = [
            0.0,
            -1.5,
            1e-300,
            0.1 + 0.2,
            6.02214076e23,
            f64::MIN_POSITIVE,
            1.0 / 3.0,
        ];
        let mut out = Vec::new();
        let mut csv = Csv::new(&mut out, &["a"; 7]).unwrap();
        csv.write_row(&values).unwrap();
        csv.out.flush().unwrap();
        drop(csv);
        let text = String::from_utf8(out).unwrap();
        let line = text.lines().nth(1).unwrap();
        let back: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(back, values);
    }

    #[test]
    fn the_selected_columns_are_recorded() {
        let dir = std::env::temp_dir().join(format!("vifs-record-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("interval.csv");
        let selection = Selection {
            variables: vec!["aero.*".into()],
            interval: 3,
        };
        let mut recorder = Recorder::new(&path, selection);
        assert_eq!(recorder.every(), 3);
        recorder.start(&columns()).unwrap();
        for k in [0, 3, 6, 9] {
            recorder.observe(k as f64, &[1.0, 2.0, k as f64]).unwrap();
        }
        recorder.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines,
            [
                "\"time\",\"aero.force.z\"",
                "0.0,0.0",
                "3.0,3.0",
                "6.0,6.0",
                "9.0,9.0"
            ]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
