//! The crate's rooms import each other in one direction only (see
//! ARCHITECTURE.md, "Layers"): physics modules know nothing of cases or
//! flights, `case/` builds nothing, `flight/` knows nothing of the case file,
//! and only `build/` reads both the case and the physics. This test reads the
//! sources and fails on any `crate::<room>` path (in code, not in comments)
//! that crosses a layer the wrong way.

use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// `crate::<room>` paths used in the code of a room (comment lines skipped;
/// a grouped `use crate::{a, b}` counts each member).
fn imports(room: &str) -> Vec<(String, usize, String)> {
    let mut files = Vec::new();
    let dir = src().join(room);
    if dir.is_dir() {
        rust_files(&dir, &mut files);
    } else {
        files.push(src().join(format!("{room}.rs")));
    }
    let mut found = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let mut rest = code;
            while let Some(at) = rest.find("crate::") {
                rest = &rest[at + "crate::".len()..];
                let names: Vec<String> = if let Some(group) = rest.strip_prefix('{') {
                    group
                        .split(['}', ','])
                        .map(|s| s.trim().split("::").next().unwrap_or("").to_string())
                        .filter(|s| !s.is_empty())
                        .collect()
                } else {
                    vec![rest
                        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .next()
                        .unwrap_or("")
                        .to_string()]
                };
                for name in names {
                    found.push((file.display().to_string(), i + 1, name));
                }
            }
        }
    }
    found
}

fn forbid(room: &str, forbidden: &[&str], violations: &mut Vec<String>) {
    for (file, line, name) in imports(room) {
        if forbidden.contains(&name.as_str()) {
            violations.push(format!("{file}:{line}: {room} must not use crate::{name}"));
        }
    }
}

#[test]
fn rooms_import_in_one_direction() {
    let mut v = Vec::new();
    for physics in ["env", "integrate", "propulsion", "vehicle", "dynamics", "aero"] {
        forbid(
            physics,
            &["case", "build", "flight", "reports", "sim", "montecarlo"],
            &mut v,
        );
    }
    forbid("case", &["build", "flight", "reports", "sim", "montecarlo"], &mut v);
    forbid("flight", &["case", "build", "reports", "sim", "montecarlo"], &mut v);
    forbid("build", &["reports", "sim", "montecarlo"], &mut v);
    forbid("reports", &["sim", "montecarlo"], &mut v);
    assert!(v.is_empty(), "layering violations:\n{}", v.join("\n"));
}

#[test]
fn the_scan_sees_imports() {
    // The scanner itself: build/ does use the case and the physics.
    let names: Vec<String> = imports("build").into_iter().map(|x| x.2).collect();
    for expected in ["case", "flight", "vehicle", "propulsion"] {
        assert!(names.iter().any(|n| n == expected), "build/ uses crate::{expected}");
    }
}
