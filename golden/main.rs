//! Golden tests: the report's published numbers (golden/data/*), reproduced.
//!
//! Every data file opens with its provenance. `reproduce_all` compares each golden row with the
//! computed value and fails on a row nothing computes (coverage); the tests below add the
//! evidence for the recorded transcription corrections and a coverage check of the golden rows
//! against the transcript itself.

mod carex;

use flexspace::data::{table1_k, table5_2_matrix};
use flexspace::io::{parse_fortran_lost_d, parse_matrix_market};
use flexspace::linalg::{eigenvalues_by_blocks, EigOptions};
use flexspace::report::{golden_entries, reproduce_all, Kind, Status, Value};

#[test]
fn no_row_fails_and_every_explained_row_has_its_witness() {
    let records = reproduce_all().expect("reproduce runs");
    let failed: Vec<_> = records
        .iter()
        .filter(|r| r.status == Status::Fail)
        .collect();
    assert!(failed.is_empty(), "failing rows: {failed:#?}");
    assert!(records.len() >= 140, "rows lost: {}", records.len());
    let named: std::collections::BTreeMap<String, String> = golden_entries()
        .unwrap()
        .into_iter()
        .map(|e| (e.id, e.witness))
        .collect();
    for r in &records {
        let column = named.get(&r.id).map(String::as_str).unwrap_or("");
        match r.status {
            Status::DiffersExplained => {
                // the witness was computed, is the one the golden row names, and gives the
                // reproduced value (the judge's rule, checked once more from the record)
                let w = r
                    .witness
                    .as_ref()
                    .unwrap_or_else(|| panic!("{} explained without a witness", r.id));
                assert!(
                    !column.is_empty() && w.name == column,
                    "{}: witness {} vs column '{column}'",
                    r.id,
                    w.name
                );
                assert_eq!(r.kind, Kind::Reproduction, "{}", r.id);
                match (&w.value, &r.reproduced, &r.published) {
                    (Value::Num(w), Value::Num(x), Value::Num(p)) => {
                        assert!((w - x).abs() < (p - x).abs(), "{}: the witness is not nearer the reproduced value than the published one", r.id);
                    }
                    (w, x, p) => {
                        assert_eq!(w, x, "{}", r.id);
                        assert_ne!(w, p, "{}", r.id);
                    }
                }
            }
            Status::Ok => assert_eq!(r.kind, Kind::Reproduction, "{}", r.id),
            _ => assert!(
                r.witness.is_none() || r.kind == Kind::Reproduction,
                "{}",
                r.id
            ),
        }
        // every row names no witness or a computed one
        if !column.is_empty() {
            assert!(
                r.witness.is_some() || r.status == Status::Ok,
                "{}: witness '{column}' named but not computed",
                r.id
            );
        }
    }
}

/// The README quotes the summary line of `reproduce`: it must be today's.
#[test]
fn the_readme_quotes_the_current_summary() {
    let summary = flexspace::report::format_table(&reproduce_all().unwrap());
    let line = summary.lines().last().unwrap();
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(
        readme.lines().any(|l| l == line),
        "README.md should quote the summary line: {line}"
    );
}

#[test]
fn table2_submatrix_column_is_reproduced_to_every_printed_digit() {
    let records = reproduce_all().unwrap();
    let worst_sub = records
        .iter()
        .filter(|r| r.id.ends_with(".sub"))
        .map(|r| r.rel_diff.or(r.abs_diff).unwrap())
        .fold(0.0, f64::max);
    // the whole-matrix column, normwise
    let worst_orig = records
        .iter()
        .filter(|r| r.id.ends_with(".orig"))
        .map(|r| r.abs_diff.unwrap() / r.normwise.expect("normwise tolerance"))
        .fold(0.0, f64::max);
    // 10 significant digits printed: rounding alone leaves up to 5e-10 relative.
    assert!(worst_sub <= 5e-10, "submatrix column worst {worst_sub:e}");
    // The whole-matrix column is single-precision accurate, no better: if it were reproduced to
    // 1e-9 the explanation in table2.csv would be wrong.
    assert!(
        worst_orig > 1e-8 && worst_orig < 1.2e-7,
        "original column worst {worst_orig:e}"
    );
}

#[test]
fn table1_correction_evidence() {
    let k = table1_k().unwrap();
    // (1) with K(6,6) the matrix is symmetric
    let t = flexspace::io::triplets(k.as_ref());
    for &(i, j, v) in &t {
        assert!(
            t.iter().any(|&(a, b, w)| a == j && b == i && w == v),
            "K({},{}) has no mirror",
            i + 1,
            j + 1
        );
    }
    // (2) the printed text (K(5,6) = 13.3938, no K(6,6)) does not reproduce S_6 of Table II
    let printed = flexspace::data::golden::TABLE1_K.replace("\n6 6 13.3938\n", "\n5 6 13.3938\n");
    assert_ne!(printed, flexspace::data::golden::TABLE1_K);
    let kp = parse_matrix_market(&printed, "printed").unwrap().matrix;
    let ev = s6_eigenvalues(&kp);
    assert!(
        (ev[0] - 12.21269086).abs() > 1.0,
        "printed K(5,6) would reproduce S_6: {ev:?}"
    );
    // and the corrected one does
    let ev = s6_eigenvalues(&k);
    assert!((ev[0] - 12.21269086).abs() < 1e-7);
}

/// The sorted eigenvalues of the block {6, 8, 14, 16} (S_6, 1-based) of a Table I variant.
fn s6_eigenvalues(k: &faer::sparse::SparseColMat<usize, f64>) -> Vec<f64> {
    let e = eigenvalues_by_blocks(k.as_ref(), &EigOptions::default()).unwrap();
    let s6 = e
        .blocks
        .iter()
        .position(|b| b == &vec![5, 7, 13, 15])
        .expect("S_6 is a block");
    let mut ev: Vec<f64> = e.eigenvalues[s6].iter().map(|z| z.re).collect();
    ev.sort_by(f64::total_cmp);
    ev
}

#[test]
fn table5_2_parses_completely() {
    let m = table5_2_matrix().unwrap();
    assert_eq!((m.nrows(), m.ncols()), (13, 13));
    // spot values, one per printed form
    assert_eq!(m[(0, 0)], 0.449003e-12);
    assert_eq!(m[(0, 4)], 0.635848);
    assert_eq!(m[(3, 4)], -0.209589e-4);
    assert_eq!(m[(0, 6)], 0.0);
    assert_eq!(m[(2, 6)], 1.0);
    // the eq 5.4 input pattern keeps exactly the entries above the report's threshold
    let above = (0..13)
        .flat_map(|i| (0..13).map(move |j| (i, j)))
        .filter(|&(i, j)| m[(i, j)].abs() > 1e-5)
        .count();
    let (_, b) = flexspace::hoop_column::v3::modal_pattern(&m, 6, 1e-5).unwrap();
    assert_eq!(b.nnz(), above);
    // mode 8 (0-based 7) has entries above the threshold in some columns, and its rate state
    // (13 + 7) has exactly those inputs
    let above8: Vec<u32> = (0..13u32)
        .filter(|&j| m[(7, j as usize)].abs() > 1e-5)
        .collect();
    assert!(!above8.is_empty());
    assert_eq!(b.row(13 + 7), above8.as_slice());
    assert!(
        parse_fortran_lost_d("0.4490O30-12").is_err(),
        "an OCR 'O' must not parse"
    );
}

/// The report's transcript: ../shared/seed beside the clone (as in CI), or `FLEXSPACE_SEED`.
/// Its absence is a failure: the coverage checks below are not optional.
fn transcript() -> String {
    let path = std::env::var("FLEXSPACE_SEED").unwrap_or_else(|_| {
        format!(
            "{}/../shared/seed/NASA-CR-169360.txt",
            env!("CARGO_MANIFEST_DIR")
        )
    });
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("the report's transcript is needed at {path} (or FLEXSPACE_SEED): {e}")
    })
}

/// Coverage against the transcript: every number printed in Table II must have a golden row.
#[test]
fn golden_rows_cover_every_number_printed_in_table_ii() {
    let text = transcript();
    let start = text
        .find("Eigenvalues of the K matrix")
        .expect("Table II in transcript");
    let end = start
        + text[start..]
            .find("The eigenvalues of the system")
            .expect("end of Table II");
    let mut printed: Vec<f64> = Vec::new();
    for tok in text[start..end].split_whitespace() {
        if tok.starts_with("S_") {
            continue;
        }
        if let Ok(v) = tok.parse::<f64>() {
            printed.push(v);
        }
    }
    assert_eq!(printed.len(), 32, "16 eigenvalues x 2 columns");
    let records = reproduce_all().unwrap();
    let mut golden: Vec<f64> = records
        .iter()
        .filter(|r| r.id.ends_with(".sub") || r.id.ends_with(".orig"))
        .map(|r| match r.published {
            Value::Num(x) => x,
            _ => f64::NAN,
        })
        .collect();
    let mut p = printed.clone();
    p.sort_by(f64::total_cmp);
    golden.sort_by(f64::total_cmp);
    assert_eq!(p, golden, "golden Table II rows differ from the transcript");
}

/// Coverage against the transcript for Table 5.2: the golden file holds exactly the printed tokens.
#[test]
fn table5_2_golden_tokens_match_the_transcript() {
    let text = transcript();
    let start = text.find("128,2\t129,1").expect("Table 5.2 header");
    let end = start + text[start..].find("Table 5.2").expect("Table 5.2 caption");
    // by position: the print's two halves (actuators 1-7, then 8-13), 13 mode rows each
    let rows: Vec<Vec<&str>> = text[start..end]
        .lines()
        .filter(|l| !l.contains(',') && !l.trim().is_empty())
        .map(|l| {
            l.split('\t')
                .map(str::trim)
                .filter(|t| !t.is_empty())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 26, "two halves of 13 rows");
    assert_eq!(rows.iter().map(Vec::len).sum::<usize>(), 169);
    let golden_rows: Vec<Vec<&str>> = flexspace::data::golden::TABLE5_2
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("mode"))
        .map(|l| l.split(',').skip(1).collect())
        .collect();
    assert_eq!(golden_rows.len(), 13);
    for (mode, g) in golden_rows.iter().enumerate() {
        let printed: Vec<&str> = rows[mode].iter().chain(&rows[13 + mode]).copied().collect();
        assert_eq!(g, &printed, "Table 5.2 mode {} (1-based)", mode + 1);
    }
}

/// Table I entry by entry: every `K(i,j) = v` the transcript prints is the golden matrix's
/// entry, but for the one recorded correction (printed K(5,6) = 13.3938 is K(6,6), see
/// `table1_correction_evidence`), and the golden matrix has no other entry.
#[test]
fn table1_entries_match_the_transcript() {
    let text = transcript();
    let start = text.find("TABLE I").expect("Table I");
    let end = start
        + text[start..]
            .find("TABLE II")
            .expect("Table II after Table I");
    let mut printed = Vec::new();
    for tok in text[start..end].split('\t').flat_map(|t| t.split('\n')) {
        let t = tok.trim();
        let Some(rest) = t.strip_prefix("K(") else {
            continue;
        };
        let (ij, v) = rest.split_once(") =").expect("K(i,j) = v");
        let (i, j) = ij.split_once(',').unwrap();
        let (i, j): (usize, usize) = (i.trim().parse().unwrap(), j.trim().parse().unwrap());
        let v: f64 = v.trim().parse().unwrap();
        printed.push(if (i, j, v) == (5, 6, 13.3938) {
            (6, 6, v)
        } else {
            (i, j, v)
        });
    }
    let k = table1_k().unwrap();
    let mut golden: Vec<(usize, usize, f64)> = flexspace::io::triplets(k.as_ref())
        .into_iter()
        .map(|(i, j, v)| (i + 1, j + 1, v))
        .collect();
    let key = |a: &(usize, usize, f64), b: &(usize, usize, f64)| (a.0, a.1).cmp(&(b.0, b.1));
    printed.sort_by(key);
    golden.sort_by(key);
    assert!(
        printed.len() >= 30,
        "Table I has {} printed entries",
        printed.len()
    );
    assert_eq!(printed, golden);
}

/// Every published value of every golden row is printed in the transcript where the row says:
/// the row's `quote` is verbatim transcript text, its `printed` token is in the quote, and the
/// token's value is the row's published value; Table II entries by block, line and column.
#[test]
fn every_published_value_is_at_its_place_in_the_transcript() {
    let text = transcript();
    let fold = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    let folded = fold(&text);
    let table2 = table2_cells(&text);
    let mut checked = 0;
    for e in golden_entries().unwrap() {
        if e.published == "-" {
            assert_eq!(e.kind, Kind::Computed, "{}", e.id);
            continue;
        }
        assert!(!e.printed.is_empty(), "{}: no printed token", e.id);
        if e.quote.is_empty() {
            // a Table II entry: T2.S_k.i.{sub,orig}
            let parts: Vec<&str> = e.id.split('.').collect();
            let cell = match parts.as_slice() {
                ["T2", block, line, col] => {
                    let line: usize = line.parse().unwrap();
                    let col = if *col == "sub" { 0 } else { 1 };
                    table2
                        .get(&(block.to_string(), line))
                        .map(|c| c[col].clone())
                }
                _ => None,
            };
            let cell = cell.unwrap_or_else(|| panic!("{}: no quote and not a Table II cell", e.id));
            assert_eq!(cell, e.printed, "{}", e.id);
        } else {
            assert!(
                folded.contains(&fold(&e.quote)),
                "{}: quote not in the transcript: {}",
                e.id,
                e.quote
            );
            if e.printed != "(absent)" {
                assert!(
                    e.quote.contains(&e.printed),
                    "{}: '{}' not in its quote",
                    e.id,
                    e.printed
                );
            }
        }
        if let Ok(p) = e.published.parse::<f64>() {
            let v = printed_value(&e.printed)
                .unwrap_or_else(|| panic!("{}: '{}' has no value", e.id, e.printed));
            let ok = v
                .iter()
                .any(|&x| x == p || (x - p).abs() <= 1e-12 * p.abs());
            assert!(
                ok,
                "{}: published {p} but the transcript prints '{}' ({v:?})",
                e.id, e.printed
            );
        }
        checked += 1;
    }
    assert!(checked >= 90, "only {checked} rows checked");
}

/// Table II's cells: (block label, 1-based line within the block) → [Submatrices, Original].
fn table2_cells(text: &str) -> std::collections::BTreeMap<(String, usize), [String; 2]> {
    let start = text.find("Submatrices\t").expect("Table II header");
    let mut out = std::collections::BTreeMap::new();
    let (mut block, mut line) = (String::new(), 0);
    for l in text[start..].lines().skip(1) {
        let f: Vec<&str> = l.split('\t').collect();
        if f.len() != 3 {
            break;
        }
        if !f[0].is_empty() {
            (block, line) = (f[0].to_string(), 0);
        }
        line += 1;
        out.insert((block.clone(), line), [f[1].to_string(), f[2].to_string()]);
    }
    assert_eq!(out.len(), 16);
    out
}

/// The values a printed token can stand for: a decimal, `a \times 10^{b}`, `\sqrt{n}`, a
/// percentage (as printed and as a fraction), a number word, `(absent)` (zero), or the first
/// number of `4x4`, `2°`.
fn printed_value(t: &str) -> Option<Vec<f64>> {
    let t = t.trim();
    if t == "(absent)" {
        return Some(vec![0.0]);
    }
    let words = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
    ];
    if let Some(k) = words.iter().position(|w| *w == t) {
        return Some(vec![k as f64]);
    }
    if let Some(n) = t.strip_prefix("$\\sqrt{").or(t.strip_prefix("\\sqrt{")) {
        let n: f64 = n.trim_end_matches(['}', '$']).parse().ok()?;
        return Some(vec![n.sqrt()]);
    }
    let compact: String = t.chars().filter(|c| !c.is_whitespace()).collect();
    let sign = if compact.starts_with('-') { -1.0 } else { 1.0 };
    let body = compact.trim_start_matches(['+', '-']);
    let end = body
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(body.len());
    let mantissa: f64 = body[..end].parse().ok()?;
    let rest = &body[end..];
    let mut x = sign * mantissa;
    if let Some(e) = rest.strip_prefix("\\times10^{") {
        let e: i32 = e.split('}').next()?.parse().ok()?;
        x *= 10f64.powi(e);
    }
    Some(if rest.starts_with('%') {
        vec![x, x / 100.0]
    } else {
        vec![x]
    })
}

/// Table I's K through the three characteristic-polynomial routes (Chapter II §III: "an
/// algorithm due to Leverrier"): the report prints no coefficients, so this is a consistency
/// check — the routes agree, and the polynomial vanishes at the Table II block eigenvalues.
#[test]
fn table1_characteristic_polynomial_by_every_method() {
    use flexspace::linalg::{charpoly, CharpolyMethod};
    let k = table1_k().unwrap();
    let a = k.to_dense();
    let h = charpoly(a.as_ref(), &CharpolyMethod::Hessenberg.into()).unwrap();
    let scale = h.coefficients.iter().map(|c| c.abs()).fold(0.0, f64::max);
    let eig = charpoly(a.as_ref(), &CharpolyMethod::Eig.into()).unwrap();
    let d = eig
        .coefficients
        .iter()
        .zip(&h.coefficients)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        d <= 1e-12 * scale,
        "eig route differs from Hessenberg by {d:e} of {scale:e}"
    );
    // Leverrier, the report's method, is right only in its leading coefficients here: its
    // rounding errors grow like eps ||K||^k (||K|| = 1.7e3), so c_13 keeps three digits and
    // c_14..c_16 (exactly 0: K has three zero rows) come out as -4.6e27, -7.0e30, -1.1e34.
    // Measured and documented (linalg::leverrier); asserted here: the leading coefficients.
    let lev = charpoly(a.as_ref(), &CharpolyMethod::Leverrier.into()).unwrap();
    for k in 1..=11 {
        let (x, y) = (lev.coefficients[k], h.coefficients[k]);
        assert!(
            ((x - y) / y).abs() < 1e-5,
            "c_{k}: leverrier {x:e}, hessenberg {y:e}"
        );
    }
    // three zero rows (states 1, 2, 5): λ³ divides p, so the last three coefficients vanish
    for c in &h.coefficients[14..] {
        assert!(c.abs() <= 1e-12 * scale, "{c:e}");
    }
    let e = eigenvalues_by_blocks(k.as_ref(), &EigOptions::default()).unwrap();
    for z in e.all() {
        let (v, terms) = h.eval(z);
        assert!(
            v.norm() <= 1e-11 * terms,
            "p({z}) = {:e} of {terms:e}",
            v.norm()
        );
    }
}

/// The free-free beam against 120-digit values (golden/data/beam_free_free_mp.csv, written by
/// golden/tools/beam_modes_mp.py): roots of cos x cosh x = 1 for modes 1–40 to 1 ulp, and
/// φ, φ′, φ″ of modes up to 40 to 4ε relative to their scale (1, x, x²) times 1 + x (the
/// rounding of the argument xξ); the textbook
/// cosh − cos form is measured beside it and must fail where the doc comment says it does.
#[test]
fn free_free_beam_against_high_precision_values() {
    use flexspace::beam::{free_free_root, textbook_shape, FreeFreeMode};
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/golden/data/beam_free_free_mp.csv"
    ))
    .unwrap();
    let mut worst_root: f64 = 0.0;
    let mut worst = [0.0f64; 3];
    let mut textbook: std::collections::BTreeMap<usize, f64> = Default::default();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("kind"))
    {
        let f: Vec<&str> = line.split(',').collect();
        let n: usize = f[1].parse().unwrap();
        let want: f64 = f[3].parse().unwrap();
        let x = free_free_root(n).unwrap();
        if f[0] == "root" {
            worst_root = worst_root.max((x - want).abs() / (want * f64::EPSILON));
            continue;
        }
        let xi: f64 = f[2].parse().unwrap();
        let v = FreeFreeMode::elastic(n).unwrap().shape(xi).unwrap();
        // the argument u = xξ carries a rounding of ε·x, so errors scale with 1 + x
        let (k, got, scale) = match f[0] {
            "phi" => (0, v.phi, 1.0 + x),
            "dphi" => (1, v.slope, x * (1.0 + x)),
            _ => (2, v.curvature, x * x * (1.0 + x)),
        };
        worst[k] = worst[k].max((got - want).abs() / scale);
        if k == 0 {
            let e = textbook.entry(n).or_insert(0.0);
            *e = e.max((textbook_shape(x, xi) - want).abs());
        }
    }
    eprintln!("root error {worst_root:.2} ulp; phi/dphi/ddphi scaled errors {worst:?}");
    eprintln!("textbook form, worst |error| per mode: {textbook:?}");
    assert!(worst_root <= 1.0, "roots off by {worst_root} ulp");
    assert!(worst.iter().all(|&w| w <= 4.0 * f64::EPSILON), "{worst:?}");
    // the textbook form: fine for the first modes, useless by mode 12 (measured in the doc)
    assert!(textbook[&1] <= 1e-13);
    assert!(textbook[&12] >= 1e-6);
}

/// Table 5.1 as read from Table 5.2's column names equals the transcript's Table 5.1.
#[test]
fn table5_1_actuators_match_the_transcript() {
    let acts = flexspace::data::table5_1_actuators().unwrap();
    assert_eq!(acts.len(), 13);
    assert_eq!(acts[0].to_string(), "128:2");
    assert_eq!(acts[7].to_string(), "98:6");
    let text = transcript();
    let end = text
        .find("Table 5.1 Location of Actuators.")
        .expect("Table 5.1 caption");
    let start = text[..end]
        .rfind("Actuator Number")
        .expect("Table 5.1 header");
    let printed: Vec<flexspace::model::GridDof> = text[start..end]
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            match f.as_slice() {
                [k, node, dof] if k.parse::<u32>().is_ok() => {
                    flexspace::model::GridDof::new(node.parse().ok()?, dof.parse().ok()?).ok()
                }
                _ => None,
            }
        })
        .collect();
    assert_eq!(printed, acts);
}

/// The §V.3 verdicts through the user's path: a modal model whose mode shapes hold Table 5.2's
/// rows at the Table 5.1 (grid, dof) locations (every other dof zero), written as a NASTRAN
/// punch file, read back, and addressed by (grid, dof) — φᵀB_c equals Table 5.2 to the punch
/// format's 7 digits (the table has 6), and the structural verdicts of both named sets are the
/// report's.
#[test]
fn section_v3_through_a_punch_file() {
    use flexspace::io::modal::{parse_modal_punch, ModalReadOptions};
    let phi = table5_2_matrix().unwrap();
    let acts = flexspace::data::table5_1_actuators().unwrap();
    let nm = phi.nrows();
    // one extra grid without actuators, as a real model has
    let data = flexspace::hoop_column::v3::table5_2_modal_data(&[1524]).unwrap();
    let text = flexspace::io::write_punch(&flexspace::io::modal::modal_data_to_punch(
        &data,
        "HOOP/COLUMN TABLE 5.2",
    ))
    .unwrap();
    let back = parse_modal_punch(&text, "table5_2.pch", &ModalReadOptions::default()).unwrap();
    let pb = back.data.modal_input(&acts).unwrap();
    for n in 0..nm {
        for j in 0..phi.ncols() {
            let v = phi[(n, j)];
            assert!(
                (pb[(n, j)] - v).abs() <= 5e-7 * v.abs(),
                "mode {n} actuator {j}: {} vs {v}",
                pb[(n, j)]
            );
        }
    }
    for (set, controllable) in [
        ([0usize, 1, 2, 3, 4, 11], true),
        ([0, 1, 2, 3, 5, 6], false),
    ] {
        let rows = faer::Mat::<f64>::from_fn(nm, set.len(), |n, j| pb[(n, set[j])]);
        let (a, b) = flexspace::hoop_column::v3::modal_pattern(&rows, 6, 1e-5).unwrap();
        let v = flexspace::structure::structural_controllability(&a, &b).unwrap();
        assert_eq!(v.controllable, controllable, "set {set:?}");
    }
}
