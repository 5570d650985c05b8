//! The motor database: folders of thrust-curve files with an `index.csv`
//! (OpenRocket's bundled curves ship in this layout with the Python package,
//! `python/sdps/data/motors`, and a team may keep its own). A case names a
//! motor by `motor.designation` alone ("AeroTech J570W", "J570W" or a file
//! name such as "AeroTech_J570W_2"); the first folder that has it wins:
//! `$SDPS_MOTOR_DIR` (the user's), `$SDPS_MOTOR_DB` (set by the Python
//! package to its data folder), then the source tree's copy.

use std::path::{Path, PathBuf};

use crate::csv_file;
use crate::error::{SdpsError, SdpsResult};

/// The folders searched, in order, that hold an `index.csv`.
pub fn folders() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = ["SDPS_MOTOR_DIR", "SDPS_MOTOR_DB"]
        .iter()
        .filter_map(|k| std::env::var_os(k).map(PathBuf::from))
        .collect();
    out.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../python/sdps/data/motors"));
    out.into_iter().filter(|d| d.join("index.csv").is_file()).collect()
}

/// Letters and digits only, lower case: "AeroTech J570W" and "aerotech_j570w" match.
fn norm(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .flat_map(char::to_lowercase)
        .collect()
}

/// One row of an index: the names a motor is found by and its file.
struct Entry {
    manufacturer: String,
    designation: String,
    common_name: String,
    digest: String,
    file: PathBuf,
}

fn read_index(folder: &Path) -> SdpsResult<Vec<Entry>> {
    let path = folder.join("index.csv");
    let text = std::fs::read_to_string(&path).map_err(|e| SdpsError::file(&path, None, e.to_string()))?;
    let mut reader = csv_file::reader(&text);
    let headers = reader.headers().map_err(|e| csv_file::row_error(&path, e))?.clone();
    let column = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| SdpsError::file(&path, Some(1), format!("no column {name:?}")))
    };
    let (m, d, c, g, f) = (
        column("manufacturer")?,
        column("designation")?,
        column("common_name")?,
        column("digest")?,
        column("file")?,
    );
    let mut out = Vec::new();
    for record in reader.records() {
        let r = record.map_err(|e| csv_file::row_error(&path, e))?;
        let cell = |i: usize| r.get(i).unwrap_or("").to_string();
        out.push(Entry {
            manufacturer: cell(m),
            designation: cell(d),
            common_name: cell(c),
            digest: cell(g),
            file: folder.join(cell(f)),
        });
    }
    Ok(out)
}

/// The curve file of the motor a case names in `motor.designation`.
pub fn find(name: &str) -> SdpsResult<PathBuf> {
    let key = "motor.designation";
    let folders = folders();
    if folders.is_empty() {
        return Err(SdpsError::invalid(
            key,
            name,
            "a motor.file, or a motor database (set SDPS_MOTOR_DIR to a folder with an index.csv)",
        ));
    }
    let want = norm(name);
    let mut near = Vec::new();
    for folder in &folders {
        let entries = read_index(folder)?;
        let stem = |e: &Entry| norm(&e.file.file_stem().map(|s| s.to_string_lossy()).unwrap_or_default());
        if let Some(e) = entries.iter().find(|e| stem(e) == want) {
            return Ok(e.file.clone());
        }
        let named: Vec<&Entry> = entries
            .iter()
            .filter(|e| {
                [format!("{}{}", e.manufacturer, e.designation), e.designation.clone()]
                    .iter()
                    .any(|n| norm(n) == want)
            })
            .collect();
        if let Some(first) = named.first() {
            // Several curves of one name are one motor when they share the digest.
            if named.iter().all(|e| e.digest == first.digest) {
                return Ok(first.file.clone());
            }
            let files: Vec<String> = named
                .iter()
                .filter_map(|e| e.file.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect();
            return Err(SdpsError::invalid(
                key,
                name,
                format!("one of its {} curves by file name: {}", named.len(), files.join(", ")),
            ));
        }
        near.extend(
            entries
                .iter()
                .filter(|e| want.len() >= 2 && norm(&format!("{} {}", e.designation, e.common_name)).contains(&want))
                .take(5)
                .map(|e| format!("{} {}", e.manufacturer, e.designation)),
        );
    }
    let hint = if near.is_empty() {
        String::new()
    } else {
        format!(" (close: {})", near.join(", "))
    };
    Err(SdpsError::invalid(
        key,
        name,
        format!("a motor of the database (sdps motors search){hint}"),
    ))
}
