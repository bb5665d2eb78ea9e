//! Recording a run: an observer of the stepping loop ([`Observer`]) that keeps the chosen columns
//! at every n-th communication point and writes them as CSV (fmpy's layout) or Apache Parquet, by
//! the output's extension. The stepping thread only copies each row into a block; a writer thread
//! beside it formats and writes the blocks, so recording costs the run little more than the copy
//! on a machine with a core to spare. A run that fails keeps what it computed: the master finishes
//! every observer either way. The file appears under its name only when complete (written as
//! `<name>.partial` till then); a recording that cannot be completed (its writes failed) leaves
//! nothing.

use crate::error::Error;
use crate::files::Partial;
use crate::names::did_you_mean;
use crate::run::Observer;
use crate::table::{self, Column};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, channel, sync_channel};
use std::thread::JoinHandle;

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
    /// nothing is refused with the columns there are: a pattern that is none an
    /// [`Error::Experiment`], one that matches nothing an [`Error::UnknownName`].
    pub fn indices(&self, columns: &[String]) -> Result<Vec<usize>, Error> {
        if self.variables.is_empty() {
            return Ok((0..columns.len()).collect());
        }
        let patterns = self
            .variables
            .iter()
            .map(|p| {
                glob::Pattern::new(p)
                    .map_err(|e| Error::Experiment(format!("--variables {p}: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some((text, _)) = self
            .variables
            .iter()
            .zip(&patterns)
            .find(|(_, p)| !columns.iter().any(|c| p.matches(c)))
        {
            let near = did_you_mean(text, columns.iter().map(String::as_str));
            return Err(Error::UnknownName(format!(
                "--variables {text} matches no output{}",
                if near.is_empty() {
                    " (`vifs info` on the package lists the outputs)".to_owned()
                } else {
                    near
                }
            )));
        }
        Ok((0..columns.len())
            .filter(|&i| patterns.iter().any(|p| p.matches(&columns[i])))
            .collect())
    }
}

/// Rows handed to the writer thread at a time: few hand-overs, blocks of some 90 KB at 110 columns.
const ROWS_PER_BLOCK: usize = 100;
/// Blocks on their way to the writer: a writer slower than the run holds the run back rather
/// than fill the memory.
const BLOCKS_IN_FLIGHT: usize = 4;

/// The columns a [`Selection`] keeps, written by a [`Table`] writer on its own thread.
pub struct Recorder {
    selection: Selection,
    path: PathBuf,
    writer: Option<Writer>,
    indices: Vec<usize>,
    /// Rows not yet handed over, one after the other: time, then the selected columns.
    block: Vec<f64>,
    /// The file being written, until it is complete.
    partial: Option<Partial>,
    /// The file is complete under its name.
    written: bool,
}

/// A file of rows: time first, then the selected columns.
trait Table: Send {
    fn row(&mut self, row: &[f64]) -> std::io::Result<()>;
    fn finish(&mut self) -> std::io::Result<()>;
}

/// The thread that writes a [`Table`]: full blocks go to it, emptied ones come back for reuse
/// (nothing is allocated per row).
struct Writer {
    full: SyncSender<Vec<f64>>,
    empty: Receiver<Vec<f64>>,
    thread: JoinHandle<std::io::Result<()>>,
}

impl Writer {
    fn spawn(mut table: Box<dyn Table>, width: usize) -> std::io::Result<Writer> {
        let (full, full_blocks) = sync_channel::<Vec<f64>>(BLOCKS_IN_FLIGHT);
        let (emptied, empty) = channel();
        let thread = std::thread::Builder::new()
            .name("vifs-recorder".into())
            .spawn(move || {
                // a failed write ends the thread, and with it the channel: the next hand-over
                // (or the finish) fails and joins it for the reason
                for mut block in full_blocks {
                    block
                        .chunks_exact(width)
                        .try_for_each(|row| table.row(row))?;
                    block.clear();
                    let _ = emptied.send(block); // the recorder may be finishing
                }
                table.finish()
            })?;
        Ok(Writer {
            full,
            empty,
            thread,
        })
    }

    /// Hands `block` over and leaves an empty one in its place.
    fn hand_over(&mut self, block: &mut Vec<f64>) -> Result<(), ()> {
        let capacity = block.capacity();
        let next = self
            .empty
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(capacity));
        self.full
            .send(std::mem::replace(block, next))
            .map_err(|_| ())
    }

    /// Waits for the thread to write what it has and close the file.
    fn finish(self) -> std::io::Result<()> {
        drop(self.full);
        self.thread
            .join()
            .unwrap_or_else(|_| Err(std::io::Error::other("the writer thread panicked")))
    }
}

impl Recorder {
    /// A recorder to `path`: Parquet for `.parquet`, otherwise CSV. The file is made at the
    /// run's start.
    pub fn new(path: &Path, selection: Selection) -> Recorder {
        Recorder {
            selection,
            path: path.to_owned(),
            writer: None,
            indices: Vec::new(),
            block: Vec::new(),
            partial: None,
            written: false,
        }
    }

    /// The recording is complete under its name (a run that failed half-way included).
    pub fn written(&self) -> bool {
        self.written
    }

    /// `source` as the failure to write the recording ([`Error::Io`] on its path).
    fn error(&self, source: std::io::Error) -> Error {
        Error::Io {
            path: self.path.clone(),
            source,
        }
    }

    /// The file the writer writes: `<path>.partial` (see [`Partial`]), renamed to the path when
    /// the recording finishes, so a run killed half-way leaves no half-written file under the
    /// name and two runs on one output never mix their rows (the second is refused). A path
    /// that exists and is not a plain file (a device, a pipe) is written in place.
    fn create(&mut self) -> Result<File, Error> {
        if self.path.metadata().is_ok_and(|m| !m.is_file()) {
            return File::create(&self.path).map_err(|e| self.error(e));
        }
        let partial = Partial::create(&self.path)?;
        let file = partial.file().try_clone().map_err(|e| self.error(e))?;
        self.partial = Some(partial);
        Ok(file)
    }

    /// Hands the rows kept so far to the writer; if it has stopped, its reason.
    fn hand_over(&mut self) -> Result<(), Error> {
        let writer = self.writer.as_mut().expect("started");
        if writer.hand_over(&mut self.block).is_ok() {
            return Ok(());
        }
        let stopped = self.writer.take().expect("handed over just now").finish();
        Err(self.error(
            stopped
                .err()
                .unwrap_or_else(|| std::io::Error::other("the writer stopped")),
        ))
    }
}

fn is_parquet(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"))
}

/// The extensions of the formats a recording is written in.
pub const EXTENSIONS: [&str; 2] = ["csv", "parquet"];

/// Refuses a recording named for a format it would not be written in (`run.xlsx`, `run.json`):
/// only `.csv` and `.parquet` name one; a name without an extension is CSV, and so is what an
/// existing device or pipe (`/dev/stdout`) gets ([`Error::Experiment`]).
pub fn check_output(path: &Path) -> Result<(), Error> {
    let device = path.metadata().is_ok_and(|m| !m.is_file());
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if !device && !EXTENSIONS.iter().any(|x| e.eq_ignore_ascii_case(x)) => {
            Err(Error::Experiment(format!(
                "{}: results are written as .{} (CSV) or .{} (Apache Parquet), not .{e}",
                path.display(),
                EXTENSIONS[0],
                EXTENSIONS[1]
            )))
        }
        _ => Ok(()),
    }
}

impl Observer for Recorder {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        self.indices = self.selection.indices(columns)?;
        let names: Vec<&str> = std::iter::once("time")
            .chain(self.indices.iter().map(|&i| columns[i].as_str()))
            .collect();
        let file = self.create()?;
        let table: Box<dyn Table> = if is_parquet(&self.path) {
            Box::new(Parquet::new(file, &names).map_err(|e| self.error(std::io::Error::other(e)))?)
        } else {
            Box::new(Csv::new(file, &names).map_err(|e| self.error(e))?)
        };
        self.block = Vec::with_capacity(ROWS_PER_BLOCK * names.len());
        self.writer = Some(Writer::spawn(table, names.len()).map_err(|e| self.error(e))?);
        Ok(())
    }

    fn every(&self) -> usize {
        self.selection.interval.max(1)
    }

    fn reads(&self) -> Option<Vec<usize>> {
        Some(self.indices.clone())
    }

    fn observe(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        if self.writer.is_none() {
            return Err(Error::Observer("recording before the start".into()));
        }
        self.block.push(time);
        if self.indices.len() == values.len() {
            // every column, in order (the indices are increasing): one copy
            self.block.extend_from_slice(values);
        } else {
            self.block.extend(self.indices.iter().map(|&i| values[i]));
        }
        if self.block.len() >= ROWS_PER_BLOCK * (1 + self.indices.len()) {
            self.hand_over()?;
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), Error> {
        if self.writer.is_none() {
            return Ok(()); // never started, or stopped with its reason already given
        }
        if !self.block.is_empty() {
            self.hand_over()?;
        }
        let writer = self.writer.take().expect("checked above");
        writer.finish().map_err(|e| self.error(e))?;
        if let Some(partial) = self.partial.take() {
            partial.persist()?;
        }
        self.written = true;
        Ok(())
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

impl<W: Write + Send> Table for Csv<W> {
    fn row(&mut self, row: &[f64]) -> std::io::Result<()> {
        self.write_row(row)
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.out.flush()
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
    fn row(&mut self, row: &[f64]) -> std::io::Result<()> {
        self.write_row(row).map_err(std::io::Error::other)
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.close().map_err(std::io::Error::other)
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
            .map_err(|e| (e.kind(), e.to_string()))
        };
        use crate::error::Kind;
        assert_eq!(select(&[]).unwrap(), vec![0, 1, 2]);
        assert_eq!(select(&["aero.*", "body.position.x"]).unwrap(), vec![0, 2]);
        assert_eq!(select(&["body.position.?"]).unwrap(), vec![0, 1]);
        // the nearest names, not every column
        let (kind, e) = select(&["body.*", "body.positon.x"]).unwrap_err();
        assert_eq!(kind, Kind::UnknownName);
        assert!(e.contains("(did you mean body.position.x?)"), "{e}");
        let (_, e) = select(&["body.*", "wind.*"]).unwrap_err();
        assert!(e.contains("wind.*") && !e.contains("aero.force.z"), "{e}");
        let (kind, e) = select(&["body.[x"]).unwrap_err();
        assert_eq!(kind, Kind::Experiment);
        assert!(e.contains("body.[x"), "{e}");
    }

    #[test]
    fn only_csv_and_parquet_names_are_recordings() {
        for ok in ["run.csv", "run.CSV", "run.parquet", "run", "/dev/null"] {
            assert!(check_output(Path::new(ok)).is_ok(), "{ok}");
        }
        let e = check_output(Path::new("run.xlsx")).unwrap_err();
        assert_eq!(e.kind(), crate::error::Kind::Experiment);
        let e = e.to_string();
        assert!(
            e.contains(".csv") && e.contains(".parquet") && e.contains(".xlsx"),
            "{e}"
        );
        assert!(check_output(Path::new("run.csv.gz")).is_err());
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

    #[test]
    fn every_row_reaches_the_file_across_blocks() {
        let dir = std::env::temp_dir().join(format!("vifs-record-blocks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["rows.csv", "rows.parquet"] {
            let path = dir.join(name);
            let mut recorder = Recorder::new(&path, Selection::default());
            recorder.start(&columns()).unwrap();
            let rows = 2 * ROWS_PER_BLOCK * BLOCKS_IN_FLIGHT + 7;
            for k in 0..rows {
                let x = k as f64;
                recorder.observe(1e-4 * x, &[x, -x, 0.5 * x]).unwrap();
            }
            recorder.finish().unwrap();
            let table = table::Table::load(&path).unwrap();
            assert_eq!(table.rows(), rows, "{name}");
            let last = rows as f64 - 1.0;
            let value = |c: usize| match &table.columns[c] {
                Column::Float(v) => v[rows - 1],
                Column::Int(v) => v[rows - 1] as f64,
                Column::Text(_) => f64::NAN,
            };
            assert_eq!([1, 2, 3].map(value), [last, -last, 0.5 * last], "{name}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_failed_write_stops_the_run_with_the_reason() {
        // /dev/full takes the file's creation and refuses every write (ENOSPC)
        let path = Path::new("/dev/full");
        let mut recorder = Recorder::new(path, Selection::default());
        recorder.start(&columns()).unwrap();
        let observed = (0..100_000).try_for_each(|k| recorder.observe(k as f64, &[1.0, 2.0, 3.0]));
        let e = observed.and_then(|()| recorder.finish()).unwrap_err();
        assert_eq!(e.kind(), crate::error::Kind::Io);
        let e = e.chain();
        assert!(e.starts_with("/dev/full: ") && e.contains("space"), "{e}");
        assert!(recorder.finish().is_ok(), "the reason is given once");
    }
}
