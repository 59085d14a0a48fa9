//! CSV tables, written by the `csv` crate: the app's exports ([`Figure::csv`](super::Figure::csv),
//! [`HeatMap::csv`](super::HeatMap::csv)) and the CLI's tables (`crossvib sweep`, `assess --csv`,
//! `map --csv`, …). A field with a comma, a quote or a line break is quoted, quotes doubled
//! (RFC 4180); lines end in `\n`.

/// A CSV table written into memory, row by row.
pub struct CsvTable(::csv::Writer<Vec<u8>>);

impl CsvTable {
    /// A table that starts with this header row.
    pub fn new<S: AsRef<[u8]>>(header: impl IntoIterator<Item = S>) -> Self {
        let mut table = Self(::csv::WriterBuilder::new().flexible(true).from_writer(Vec::new()));
        table.row(header);
        table
    }

    /// One row of cells.
    pub fn row<S: AsRef<[u8]>>(&mut self, cells: impl IntoIterator<Item = S>) {
        // Writing into memory cannot fail, and `flexible` accepts rows of any length.
        let _ = self.0.write_record(cells);
    }

    /// The table's text.
    pub fn finish(self) -> String {
        let bytes = self.0.into_inner().unwrap_or_default();
        String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
    }
}

/// A number with `digits` decimals; empty when it is not finite.
pub fn fixed(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        String::new()
    }
}

/// A number at full precision (the shortest text that reads back the same); empty when it is not
/// finite.
pub fn shortest(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        String::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_quotes_and_line_breaks_are_quoted() {
        let mut t = CsvTable::new(["run", "level [dB]"]);
        t.row(["speed=22.2,44.4", "70.5"]);
        t.row(["a \"quoted\" label", ""]);
        t.row(["two\nlines", "x"]);
        t.row(["plain; with spaces ", "1"]);
        assert_eq!(
            t.finish(),
            "run,level [dB]\n\"speed=22.2,44.4\",70.5\n\"a \"\"quoted\"\" label\",\n\"two\nlines\",x\nplain; with spaces ,1\n"
        );
    }

    #[test]
    fn what_is_written_reads_back_cell_for_cell() {
        let cells = ["a,b", "\"", "", " x ", "line\r\nbreak", "ü — 1/3"];
        let mut t = CsvTable::new(["c1", "c2", "c3", "c4", "c5", "c6"]);
        t.row(cells);
        let text = t.finish();
        let mut reader = ::csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<::csv::StringRecord> = reader.records().map(|r| r.expect("a CSV record")).collect();
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].iter().collect::<Vec<_>>(), cells);
    }

    /// The app's export: a pinned scenario's label with a comma and quotes stays one cell.
    #[test]
    fn a_figure_with_a_quoted_label_reads_back() {
        use crate::plots::{Axis, Curve, Figure, LineKind, Scale};
        let curve = Curve { scenario: 1, series: "rail 1, crossing".into(), kind: LineKind::Solid, points: vec![(1.0, 2.5), (2.0, f64::NAN)], markers: false, reference: false };
        let fig = Figure {
            title: "t".into(),
            x: Axis::new("x", "x_m", Scale::Linear, (0.0, 1.0)),
            y: Axis::new("y", "force [kN]", Scale::Linear, (0.0, 1.0)),
            curves: vec![curve],
            empty_message: String::new(),
            scenario_labels: vec!["current".into(), "soft, \"wet\" soil".into()],
            subtitle: None,
        };
        let text = fig.csv();
        assert_eq!(text, "scenario,series,x_m,force [kN]\n\"soft, \"\"wet\"\" soil\",\"rail 1, crossing\",1,2.5\n\"soft, \"\"wet\"\" soil\",\"rail 1, crossing\",2,\n");
        let rows: Vec<::csv::StringRecord> = ::csv::Reader::from_reader(text.as_bytes()).records().map(|r| r.expect("a CSV record")).collect();
        assert_eq!(rows[0].iter().collect::<Vec<_>>(), ["soft, \"wet\" soil", "rail 1, crossing", "1", "2.5"]);
    }

    #[test]
    fn numbers_are_empty_when_not_finite() {
        assert_eq!(fixed(1.23456, 3), "1.235");
        assert_eq!(fixed(f64::NAN, 3), "");
        assert_eq!(shortest(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(shortest(f64::NEG_INFINITY), "");
    }
}
