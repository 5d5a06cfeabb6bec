//! The house rules, executable: the layer map of `docs/architecture.md` (a module names only
//! modules of a lower rank, in code, `use` lines and doc links alike; every module of `src/` is in
//! the map) and the length of functions (none over 150 lines in `src/`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The layer map: module → rank, read from the table of `docs/architecture.md` (rows
/// `| rank | layer | `m1` `m2` |`).
fn layer_map(doc: &str) -> BTreeMap<String, usize> {
    let mut map = BTreeMap::new();
    let start = doc.find("## Layers").expect("a '## Layers' section");
    for line in doc[start..].lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 4 {
            continue;
        }
        let Ok(rank) = cells[1].parse::<usize>() else {
            continue;
        };
        for m in cells[3].split('`').skip(1).step_by(2) {
            assert!(
                map.insert(m.to_string(), rank).is_none(),
                "{m} twice in the map"
            );
        }
    }
    map
}

/// The module a file of `src/` belongs to: its first path component (file stem for top-level
/// files), `bin` for the binary's tree; `None` for the crate root.
fn module_of(rel: &Path) -> Option<String> {
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    if first == "lib.rs" {
        return None;
    }
    Some(first.strip_suffix(".rs").unwrap_or(&first).to_string())
}

/// Every top-level name a source text reaches by a path from the crate root: `crate::x`,
/// `flexspace::x`, `crate::{x, y::…}`, `$crate::x`. Comments and doc comments count (a doc link
/// is a dependency a reader follows).
fn named_roots(text: &str, prefixes: &[&str]) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        for &prefix in prefixes {
            let mut rest = line;
            while let Some(k) = rest.find(prefix) {
                let before = rest[..k].chars().last();
                let after = &rest[k + prefix.len()..];
                rest = after;
                // `xcrate::` or `my_flexspace::` are other names
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue;
                }
                if let Some(group) = after.strip_prefix('{') {
                    let mut depth = 1;
                    let mut item = String::new();
                    let mut items = Vec::new();
                    for c in group.chars() {
                        match c {
                            '{' => depth += 1,
                            '}' => depth -= 1,
                            _ => {}
                        }
                        if depth == 0 {
                            break;
                        }
                        if c == ',' && depth == 1 {
                            items.push(std::mem::take(&mut item));
                        } else {
                            item.push(c);
                        }
                    }
                    items.push(item);
                    for it in items {
                        let name: String = it
                            .trim()
                            .chars()
                            .take_while(|c| c.is_alphanumeric() || *c == '_')
                            .collect();
                        if !name.is_empty() {
                            out.push((ln + 1, name));
                        }
                    }
                } else {
                    let name: String = after
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if !name.is_empty() {
                        out.push((ln + 1, name));
                    }
                }
            }
        }
    }
    out
}

/// The violations of the layer map in one file of module `module`: `(line, named, why)`.
fn violations(
    map: &BTreeMap<String, usize>,
    module: &str,
    text: &str,
) -> Vec<(usize, String, String)> {
    let Some(&own) = map.get(module) else {
        return vec![(0, module.to_string(), "not in the layer map".into())];
    };
    let mut out = Vec::new();
    // the binary is a crate of its own: there `crate::` names its modules, `flexspace::` the
    // library
    let prefixes: &[&str] = if module == "bin" {
        &["flexspace::"]
    } else {
        &["crate::", "flexspace::"]
    };
    for (ln, name) in named_roots(text, prefixes) {
        if name == module {
            continue;
        }
        match map.get(&name) {
            // items of the crate root other than the modules and `Error` (e.g. macros)
            None if name.chars().next().is_some_and(char::is_lowercase) => {
                out.push((ln, name, "not in the layer map".into()));
            }
            None => {}
            Some(&r) if r >= own => out.push((
                ln,
                name.clone(),
                format!("rank {r} is not below {module}'s rank {own}"),
            )),
            Some(_) => {}
        }
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn src_files() -> Vec<(PathBuf, String)> {
    let src = Path::new(ROOT).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.strip_prefix(&src).unwrap().to_path_buf(), text)
        })
        .collect()
}

fn the_map() -> BTreeMap<String, usize> {
    let doc = std::fs::read_to_string(Path::new(ROOT).join("docs/architecture.md"))
        .expect("docs/architecture.md");
    layer_map(&doc)
}

#[test]
fn no_module_names_a_layer_above_it() {
    let map = the_map();
    assert!(map.len() >= 15, "{map:?}");
    let mut bad = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for (rel, text) in src_files() {
        let Some(module) = module_of(&rel) else {
            continue;
        };
        seen.insert(module.clone());
        for (ln, name, why) in violations(&map, &module, &text) {
            bad.push(format!("src/{}:{ln}: names `{name}`: {why}", rel.display()));
        }
    }
    assert!(
        bad.is_empty(),
        "{} violations:\n{}",
        bad.len(),
        bad.join("\n")
    );
    // every module of src/ is in the map, and the map names no module that is not there
    for m in map.keys().filter(|m| m.as_str() != "Error") {
        assert!(
            seen.contains(m),
            "the map names `{m}`, which src/ does not have"
        );
    }
}

/// The checker itself fails on each upward or sideways import the tree once had.
#[test]
fn the_layering_check_catches_upward_imports() {
    let map = the_map();
    let cases = [
        // the report's embedded data read by a kernel
        ("coupling", "use crate::report::data;"),
        // a kernel reading another kernel of its own rank
        ("fe", "use crate::coupling::table6_1::{table6_1, LB_TO_KG};"),
        // a kernel calling up into control
        (
            "linalg",
            "let (m, _) = crate::control::pbh_margin_at(a, b, z)?;",
        ),
        // a case study calling the command line's functions (no such module in the map)
        (
            "closed_loop",
            "let run = crate::app::fe_run(&path, modes, None)?;",
        ),
        // the report calling a case study is fine, a case study calling the report is not
        ("hoop_column", "let s = crate::report::reproduce_all()?;"),
        // a kernel returning the crate's union error
        ("control", "fn f() -> Result<(), crate::Error> { todo!() }"),
        // a doc link counts
        ("orbit", "/// See [`crate::closed_loop::run`]."),
        // grouped imports
        (
            "model",
            "use crate::{io::write_punch, linalg::check_finite};",
        ),
        // the library's own name counts as the crate root (doc examples)
        ("structure", "use flexspace::data::golden;"),
    ];
    for (module, text) in cases {
        assert!(
            !violations(&map, module, text).is_empty(),
            "not caught: {module}: {text}"
        );
    }
    // and allowed imports pass
    for (module, text) in [
        ("control", "use crate::linalg::{check_finite, LinalgError};"),
        ("report", "use crate::hoop_column::v3::modal_pattern;"),
        ("report", "fn f() -> Result<(), crate::Error> { todo!() }"),
        ("io", "use crate::model::{ModalData, GridDof};"),
        ("bin", "use flexspace::report::reproduce_all;"),
    ] {
        assert!(
            violations(&map, module, text).is_empty(),
            "wrongly flagged: {module}: {text}: {:?}",
            violations(&map, module, text)
        );
    }
    // a module missing from the map is itself a violation
    assert!(!violations(&map, "app", "fn f() {}").is_empty());
}

/// Lengths of the functions of one source text: `(name, first line, lines)`.
fn function_lengths(text: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        if t.starts_with("//") {
            continue;
        }
        let Some(k) = t.find("fn ") else {
            continue;
        };
        let head = &t[..k];
        let is_item = head.split_whitespace().all(|w| {
            matches!(w, "pub" | "const" | "unsafe" | "async" | "extern") || w.starts_with("pub(")
        });
        if !is_item {
            continue;
        }
        let name: String = t[k + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // from the signature to the brace that closes the body (strings and char literals
        // stripped of braces, comments ignored)
        let mut depth = 0i64;
        let mut started = false;
        for (j, line) in lines.iter().enumerate().skip(i) {
            let code = line.split("//").next().unwrap_or("");
            let mut in_str = false;
            let mut prev = ' ';
            for c in code.chars() {
                if c == '"' && prev != '\\' {
                    in_str = !in_str;
                }
                if !in_str {
                    match c {
                        '{' => {
                            depth += 1;
                            started = true;
                        }
                        '}' => depth -= 1,
                        ';' if !started && depth == 0 => break,
                        _ => {}
                    }
                }
                prev = c;
            }
            if !started && code.trim_end().ends_with(';') {
                break;
            }
            if started && depth <= 0 {
                out.push((name.clone(), i + 1, j - i + 1));
                break;
            }
        }
    }
    out
}

#[test]
fn no_function_is_longer_than_150_lines() {
    const LIMIT: usize = 150;
    // adapted third-party code, kept line for line beside its source (its header names it)
    const ADAPTED: &[&str] = &["linalg/real_schur/francis.rs"];
    let mut long = Vec::new();
    for (rel, text) in src_files() {
        if ADAPTED.iter().any(|a| rel == std::path::Path::new(a)) {
            assert!(
                text.contains("Adapted from"),
                "src/{} is listed as adapted code but does not say from what",
                rel.display()
            );
            continue;
        }
        for (name, line, n) in function_lengths(&text) {
            if n > LIMIT {
                long.push(format!(
                    "src/{}:{line}: fn {name}: {n} lines",
                    rel.display()
                ));
            }
        }
    }
    assert!(
        long.is_empty(),
        "{} functions over {LIMIT} lines:\n{}",
        long.len(),
        long.join("\n")
    );
    // the measure itself
    let f = "fn a() {\n    let s = \"}\";\n    if x { y(); }\n}\nfn b();\npub(crate) fn c() -> u8 { 1 }\n";
    assert_eq!(
        function_lengths(f),
        vec![("a".to_string(), 1, 4), ("c".to_string(), 6, 1)]
    );
}
