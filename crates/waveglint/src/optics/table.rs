//! The compiled-in numeric tables (CIE 1931, metals' IOR): one CSV reader.

/// The numeric rows of `text`, each with its line for messages: lines that
/// are empty, `#` comments or the `wavelength…` header are skipped. Panics on
/// a field that is not a number: the tables are compiled in, and the tests
/// parse every one.
pub(crate) fn rows<'a>(name: &'a str, text: &'a str) -> impl Iterator<Item = (&'a str, Vec<f64>)> {
    text.lines()
        .map(str::trim)
        .filter(|l| !(l.is_empty() || l.starts_with('#') || l.starts_with("wavelength")))
        .map(move |line| {
            let v = line
                .split(',')
                .map(|f| f.trim().parse::<f64>())
                .collect::<Result<Vec<f64>, _>>()
                .unwrap_or_else(|e| panic!("{name}: bad row {line:?}: {e}"));
            (line, v)
        })
}
