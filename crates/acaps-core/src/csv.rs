//! The numeric CSV files acaps reads (atmosphere tables, aerodynamic
//! tables): lines starting with `#` are comments (provenance), blank lines
//! are ignored, the first other line is a header naming the columns from a
//! fixed list, and every later line is one row of numbers. Callers turn the
//! messages into their own error type.

/// A parsed file: its header and rows.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NumericCsv<'a> {
    /// Line number (1-based) of the header.
    pub header_line: usize,
    pub columns: Vec<&'a str>,
    /// (line number, values in column order), one per data row.
    pub rows: Vec<(usize, Vec<f64>)>,
}

impl<'a> NumericCsv<'a> {
    /// Parses `text`. Every column must be one of `allowed` and appear once;
    /// `example` is shown when there is no header. With `finite`, values
    /// that parse but are not finite (`inf`, `nan`) are errors too.
    /// Locations read "row R (line L)", R counting data rows from 1.
    pub fn parse(text: &'a str, allowed: &[&str], example: &str, finite: bool) -> Result<Self, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((header_line, header)) = lines.next() else {
            return Err(format!("no header line (expected e.g. `{example}`)"));
        };
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        for (j, c) in columns.iter().enumerate() {
            if !allowed.contains(c) {
                return Err(format!("line {header_line}: unknown column `{c}`; allowed columns are {}", allowed.join(", ")));
            }
            if columns[..j].contains(c) {
                return Err(format!("line {header_line}: column `{c}` appears twice"));
            }
        }
        let mut rows = Vec::new();
        for (row, (line_no, line)) in lines.enumerate() {
            let at = format!("row {} (line {line_no})", row + 1);
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != columns.len() {
                return Err(format!("{at}: expected {} values ({}), found {}", columns.len(), columns.join(","), fields.len()));
            }
            let mut values = Vec::with_capacity(fields.len());
            for (j, field) in fields.iter().enumerate() {
                match field.parse::<f64>() {
                    Ok(v) if v.is_finite() || !finite => values.push(v),
                    Ok(_) => return Err(format!("{at}, column {}: `{field}` is not a finite number", columns[j])),
                    Err(_) => return Err(format!("{at}, column {}: `{field}` is not a number", columns[j])),
                }
            }
            rows.push((line_no, values));
        }
        Ok(Self { header_line, columns, rows })
    }

    /// Index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| *c == name)
    }

    /// The values of column `j`, top to bottom.
    pub fn values(&self, j: usize) -> Vec<f64> {
        self.rows.iter().map(|(_, v)| v[j]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALLOWED: &[&str] = &["a", "b"];

    #[test]
    fn reads_comments_header_and_rows() {
        let t = NumericCsv::parse("# provenance\n\n a , b \n1,2\n# mid comment\n3, 4.5\n", ALLOWED, "a,b", true).unwrap();
        assert_eq!(t.header_line, 3);
        assert_eq!(t.columns, ["a", "b"]);
        assert_eq!(t.rows, [(4, vec![1.0, 2.0]), (6, vec![3.0, 4.5])]);
        assert_eq!(t.values(t.column("b").unwrap()), [2.0, 4.5]);
    }

    #[test]
    fn every_problem_is_named_with_its_place() {
        let e = |text: &str, finite: bool| NumericCsv::parse(text, ALLOWED, "a,b", finite).unwrap_err();
        assert!(e("# only comments\n", true).contains("no header line (expected e.g. `a,b`)"));
        assert!(e("a,c\n", true).contains("line 1: unknown column `c`; allowed columns are a, b"));
        assert!(e("a,a\n", true).contains("column `a` appears twice"));
        assert!(e("a,b\n1\n", true).contains("row 1 (line 2): expected 2 values (a,b), found 1"));
        assert!(e("a,b\n1,2\n3,x\n", true).contains("row 2 (line 3), column b: `x` is not a number"));
        assert!(e("a,b\n1,inf\n", true).contains("row 1 (line 2), column b: `inf` is not a finite number"));
        assert!(NumericCsv::parse("a,b\n1,inf\n", ALLOWED, "a,b", false).is_ok());
    }
}
