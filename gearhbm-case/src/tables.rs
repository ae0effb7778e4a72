//! Tables of numbers: inline arrays of the case file, or a CSV file beside it.

use std::path::Path;

use gearhbm_core::error::Error;

use crate::numbers::value_numbers;

/// The named columns, from inline arrays or from `file`, but not both.
pub(crate) fn columns(
    t: &toml::Table,
    base: &Path,
    names: &[&str],
) -> Result<Vec<Vec<f64>>, Error> {
    if t.contains_key("file") {
        if let Some(n) = names.iter().find(|n| t.contains_key(**n)) {
            return Err(Error::invalid(
                format!("mesh.stiffness.{n}"),
                "give the values inline or in file = \"...\", not both",
            ));
        }
        let (header, data) = read_csv(t, base)?;
        if header != names {
            return Err(Error::invalid(
                "mesh.stiffness.file",
                format!(
                    "the CSV header must be {} (got {})",
                    names.join(","),
                    header.join(",")
                ),
            ));
        }
        return Ok(data);
    }
    names
        .iter()
        .map(|n| {
            let key = format!("mesh.stiffness.{n}");
            let v = t.get(*n).ok_or_else(|| Error::invalid(&key, "missing"))?;
            value_numbers(&key, v)
        })
        .collect()
}

/// Reads `file = "..."` (relative to the case file): a header line of column names,
/// then one row of numbers per node.
pub(crate) fn read_csv(
    t: &toml::Table,
    base: &Path,
) -> Result<(Vec<String>, Vec<Vec<f64>>), Error> {
    let key = "mesh.stiffness.file";
    let name = match t.get("file") {
        Some(toml::Value::String(s)) => s,
        _ => {
            return Err(Error::invalid(
                key,
                "must be a string (a path relative to the case file)",
            ));
        }
    };
    let path = base.join(name);
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(&path)
        .map_err(|e| Error::invalid(key, format!("cannot read {}: {e}", path.display())))?;
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| Error::invalid(key, format!("{}: {e}", path.display())))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut data = vec![Vec::new(); header.len()];
    for (line, rec) in rdr.records().enumerate() {
        // refuse an oversized file while reading it, not after holding all of it
        gearhbm_core::limits::check_nodes(key, line + 1)?;
        let rec = rec.map_err(|e| Error::invalid(key, format!("{}: {e}", path.display())))?;
        for (j, field) in rec.iter().enumerate() {
            let v: f64 = field.parse().map_err(|_| {
                Error::invalid(
                    key,
                    format!(
                        "{} row {}: \"{field}\" is not a number",
                        path.display(),
                        line + 2
                    ),
                )
            })?;
            data[j].push(v);
        }
    }
    // the columns' own check ("the table is empty") would name a key the file has not
    if data.first().is_none_or(Vec::is_empty) {
        let what = if header.iter().all(String::is_empty) {
            "is empty"
        } else {
            "has a header and no rows of numbers"
        };
        return Err(Error::invalid(key, format!("{} {what}", path.display())));
    }
    Ok((header, data))
}
