//! The Matrix Market reader against the format's definition (the dense matrix the test builds
//! from what it wrote) and against nalgebra-sparse's reader (an independent implementation) on
//! every file that reader accepts; every variation the format allows (banner case, `integer`,
//! `pattern`, symmetric and skew-symmetric storage, `array`, comments and blank lines, CRLF,
//! tabs); the writer's round trip; and the refusals, each naming its line.

use flexspace::io::{matrix_market_text, parse_matrix_market, IoError, MtxField};
use proptest::prelude::*;

use crate::common::cases;

/// What a test file is made of.
#[derive(Clone, Debug)]
struct Spec {
    nrows: usize,
    ncols: usize,
    /// (row, col, value), 0-based, in file order (duplicates allowed for `general`).
    entries: Vec<(usize, usize, f64)>,
    array: bool,
    field: MtxField,
    symmetry: &'static str,
    crlf: bool,
    upper_banner: bool,
    comments: bool,
    tabs: bool,
}

/// The dense matrix a file stands for, by the format's definition.
fn dense_of(s: &Spec) -> Vec<Vec<f64>> {
    let mut a = vec![vec![0.0; s.ncols]; s.nrows];
    for &(i, j, v) in &s.entries {
        let v = if s.field == MtxField::Pattern { 1.0 } else { v };
        a[i][j] += v;
        match s.symmetry {
            "symmetric" if i != j => a[j][i] += v,
            "skew-symmetric" => a[j][i] -= v,
            _ => {}
        }
    }
    a
}

fn number(v: f64, field: MtxField) -> String {
    match field {
        MtxField::Integer => format!("{}", v as i64),
        _ => format!("{v:e}"),
    }
}

/// The text of a file.
fn text_of(s: &Spec) -> String {
    let nl = if s.crlf { "\r\n" } else { "\n" };
    let sep = if s.tabs { "\t " } else { " " };
    let field = match s.field {
        MtxField::Real => "real",
        MtxField::Integer => "integer",
        MtxField::Pattern => "pattern",
    };
    let format = if s.array { "array" } else { "coordinate" };
    let mut banner = format!("%%MatrixMarket matrix {format} {field} {}", s.symmetry);
    if s.upper_banner {
        banner = banner
            .to_uppercase()
            .replace("%%MATRIXMARKET", "%%MatrixMarket");
    }
    let mut t = banner + nl;
    if s.comments {
        t += &format!("% a comment{nl}{nl}%another{nl}");
    }
    let mut lines: Vec<String> = Vec::new();
    if s.array {
        t += &format!("{}{sep}{}{nl}", s.nrows, s.ncols);
        let a = dense_of(s);
        for j in 0..s.ncols {
            let first = match s.symmetry {
                "symmetric" => j,
                "skew-symmetric" => j + 1,
                _ => 0,
            };
            for row in a.iter().skip(first) {
                lines.push(number(row[j], s.field));
            }
        }
    } else {
        t += &format!("{}{sep}{}{sep}{}{nl}", s.nrows, s.ncols, s.entries.len());
        for &(i, j, v) in &s.entries {
            lines.push(if s.field == MtxField::Pattern {
                format!("{}{sep}{}", i + 1, j + 1)
            } else {
                format!("{}{sep}{}{sep}{}", i + 1, j + 1, number(v, s.field))
            });
        }
    }
    for (k, l) in lines.iter().enumerate() {
        t += l;
        t += nl;
        if s.comments && k % 3 == 1 {
            t += &format!("% between entries{nl}{nl}");
        }
    }
    t
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        1usize..7,
        1usize..7,
        prop::collection::vec((0usize..7, 0usize..7, -50i32..50), 0..20),
        any::<bool>(),
        0usize..3,
        0usize..3,
        any::<(bool, bool, bool, bool)>(),
    )
        .prop_map(
            |(nr, nc, raw, array, f, sym, (crlf, upper, comments, tabs))| {
                let symmetry = ["general", "symmetric", "skew-symmetric"][sym];
                let field = [MtxField::Real, MtxField::Integer, MtxField::Pattern][f];
                let field = if (array || symmetry == "skew-symmetric") && field == MtxField::Pattern
                {
                    MtxField::Real
                } else {
                    field
                };
                let (nrows, ncols) = if symmetry == "general" {
                    (nr, nc)
                } else {
                    (nr, nr)
                };
                let mut entries: Vec<(usize, usize, f64)> = raw
                    .into_iter()
                    .map(|(i, j, v)| {
                        let v = if field == MtxField::Integer {
                            f64::from(v)
                        } else {
                            f64::from(v) / 8.0
                        };
                        (i % nrows, j % ncols, v)
                    })
                    .collect();
                match symmetry {
                    // the stored triangle, no repeated positions (a mirrored duplicate would not be
                    // a duplicate of the file)
                    "symmetric" => entries.retain(|e| e.0 >= e.1),
                    "skew-symmetric" => entries.retain(|e| e.0 > e.1),
                    _ => {}
                }
                if symmetry != "general" || array {
                    let mut seen = std::collections::BTreeSet::new();
                    entries.retain(|e| seen.insert((e.0, e.1)));
                }
                Spec {
                    nrows,
                    ncols,
                    entries,
                    array,
                    field,
                    symmetry,
                    crlf,
                    upper_banner: upper,
                    comments,
                    tabs,
                }
            },
        )
}

/// The same file in the plainest spelling.
fn plain(s: &Spec) -> Spec {
    Spec {
        crlf: false,
        upper_banner: false,
        comments: false,
        tabs: false,
        ..s.clone()
    }
}

fn dense_read(text: &str) -> Result<Vec<Vec<f64>>, IoError> {
    let m = parse_matrix_market(text, "t.mtx")?;
    let mut a = vec![vec![0.0; m.matrix.ncols()]; m.matrix.nrows()];
    for (i, j, v) in m.triplets() {
        a[i][j] += v;
    }
    Ok(a)
}

/// nalgebra-sparse's reading of a text, densified (`None` when it refuses the text).
fn oracle(text: &str, field: MtxField) -> Option<Vec<Vec<f64>>> {
    let (r, c, t): (usize, usize, Vec<(usize, usize, f64)>) = if field == MtxField::Pattern {
        let m = nalgebra_sparse::io::load_coo_from_matrix_market_str::<()>(text).ok()?;
        let t = m.triplet_iter().map(|(i, j, _)| (i, j, 1.0)).collect();
        (m.nrows(), m.ncols(), t)
    } else if field == MtxField::Integer {
        // nalgebra-sparse reads an integer field only into an integer type
        let m = nalgebra_sparse::io::load_coo_from_matrix_market_str::<i64>(text).ok()?;
        let t = m
            .triplet_iter()
            .map(|(i, j, &v)| (i, j, v as f64))
            .collect();
        (m.nrows(), m.ncols(), t)
    } else {
        let m = nalgebra_sparse::io::load_coo_from_matrix_market_str::<f64>(text).ok()?;
        let t = m.triplet_iter().map(|(i, j, &v)| (i, j, v)).collect();
        (m.nrows(), m.ncols(), t)
    };
    let mut a = vec![vec![0.0; c]; r];
    for (i, j, v) in t {
        a[i][j] += v;
    }
    Some(a)
}

proptest! {
    #![proptest_config(cases(256))]

    /// Every storage the format allows reads as the matrix the file stands for; nalgebra-sparse
    /// reads the same matrix from every file it accepts, and from the plain spelling (LF, lower
    /// case, single spaces, no comments) of every other.
    #[test]
    fn files_read_as_their_definition(s in spec()) {
        let text = text_of(&s);
        let got = dense_read(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&got, &dense_of(&s), "{}", text);
        if let Some(o) = oracle(&text, s.field) {
            prop_assert_eq!(&got, &o, "nalgebra-sparse differs on\n{}", text);
        }
        if let Some(o) = oracle(&text_of(&plain(&s)), s.field) {
            prop_assert_eq!(&got, &o, "nalgebra-sparse differs on the plain form of\n{}", text);
        }
    }

    /// The writer's text reads back to the same entries, bit for bit.
    #[test]
    fn the_writer_round_trips(s in spec(), scale in -300i32..300) {
        let text = text_of(&s);
        let m = parse_matrix_market(&text, "t.mtx").unwrap();
        let scaled: Vec<(usize, usize, f64)> = m
            .triplets()
            .into_iter()
            .map(|(i, j, v)| (i, j, v * 2f64.powi(scale) / 3.0))
            .collect();
        let entries: Vec<_> = scaled.iter().map(|&(i, j, v)| faer::sparse::Triplet::new(i, j, v)).collect();
        let a = faer::sparse::SparseColMat::<usize, f64>::try_new_from_triplets(
            m.matrix.nrows(), m.matrix.ncols(), &entries).unwrap();
        let back = parse_matrix_market(&matrix_market_text(a.as_ref()), "w.mtx").unwrap();
        prop_assert_eq!(back.triplets(), flexspace::io::triplets(a.as_ref()));
        prop_assert_eq!(back.duplicates, 0);
    }
}

/// The variations the format allows, each on its own, and the reader's report of them.
#[test]
fn what_the_format_allows_is_read() {
    let cases = [
        // the banner's words in any case
        "%%MatrixMarket MATRIX Coordinate REAL General\n2 2 1\n2 1 3.5\n",
        // CRLF line ends, a comment and blank lines before the size line and between entries
        "%%MatrixMarket matrix coordinate real general\r\n% made by hand\r\n\r\n2 2 1\r\n\r\n2 1 3.5\r\n",
        // tabs and several spaces
        "%%MatrixMarket matrix coordinate real general\n2\t2   1\n  2\t1    3.5  \n",
        // integer field
        "%%MatrixMarket matrix coordinate integer general\n2 2 2\n2 1 3\n2 1 0\n",
        // exponents in every spelling
        "%%MatrixMarket matrix coordinate real general\n2 2 1\n2 1 0.35E+1\n",
        // no line end after the last entry
        "%%MatrixMarket matrix coordinate real general\n2 2 1\n2 1 3.5",
        // leading blank lines before the banner
        "\n\n%%MatrixMarket matrix coordinate real general\n2 2 1\n2 1 3.5\n",
    ];
    for text in cases {
        let m = parse_matrix_market(text, "t.mtx").unwrap_or_else(|e| panic!("{e}\n{text}"));
        let t = m.triplets();
        assert!(
            t.iter()
                .any(|&(i, j, v)| (i, j) == (1, 0) && (v == 3.5 || v == 3.0)),
            "{t:?}\n{text}"
        );
    }
    let m = parse_matrix_market(cases[3], "t.mtx").unwrap();
    assert_eq!((m.field, m.duplicates), (MtxField::Integer, 1));
    // symmetric and skew-symmetric storage expand; the array form is column by column
    let sym = "%%MatrixMarket matrix array real symmetric\n2 2\n1\n2\n3\n";
    assert_eq!(
        dense_read(sym).unwrap(),
        vec![vec![1.0, 2.0], vec![2.0, 3.0]]
    );
    let skew = "%%MatrixMarket matrix coordinate real skew-symmetric\n3 3 1\n3 1 2\n";
    let d = dense_read(skew).unwrap();
    assert_eq!((d[2][0], d[0][2]), (2.0, -2.0));
}

/// Everything else is refused, in one line naming where.
#[test]
fn what_the_format_does_not_allow_is_refused() {
    let h = "%%MatrixMarket matrix coordinate real general\n";
    let cases: Vec<(String, &str)> = vec![
        ("".into(), "empty"),
        (
            "%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n".into(),
            "complex",
        ),
        (
            "%%MatrixMarket matrix coordinate real hermitian\n1 1 1\n1 1 1\n".into(),
            "hermitian",
        ),
        (
            "%%MatrixMarket matrix array pattern general\n1 1\n".into(),
            "pattern",
        ),
        (
            "%%MatrixMarket matrix coordinate pattern skew-symmetric\n2 2 1\n2 1\n".into(),
            "pattern",
        ),
        (
            "%%MatrixMarket matrix coordinate real symmetric\n2 3 0\n".into(),
            "square",
        ),
        (
            "%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n1 1 1\n".into(),
            "line 3",
        ),
        (format!("{h}2 2 1\n1 1 1 7\n"), "line 3"),
        (format!("{h}2 2 1\n1 1\n"), "line 3"),
        (
            format!("{h}2 2 1\n3 1 1\n"),
            "line 3: row index 3 outside 1..=2",
        ),
        (format!("{h}2 2 1\n1 0 1\n"), "line 3: column index 0"),
        (format!("{h}2 2 1\n1 x 1\n"), "line 3"),
        (format!("{h}2 2 1\n1 1 1.0D+00\n"), "line 3"),
        (
            format!("{h}2 2 1\n1 1 nan\n"),
            "line 3: entry (1, 1) = 'nan' is not finite",
        ),
        (format!("{h}2 2 1\n1 1 1\n2 2 1\n"), "line 4: more entries"),
        (format!("{h}2 2 3\n1 1 1\n"), "1 entries found"),
        (format!("{h}2 2\n"), "line 2"),
        (format!("{h}0 0 0\n"), "empty"),
        (
            "%%MatrixMarket matrix coordinate integer general\n2 2 1\n1 1 1.5\n".into(),
            "integer",
        ),
        (
            "%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n".into(),
            "3 values found",
        ),
        (
            "%%MatrixMarket matrix array real general\n1 1\n1\n2\n".into(),
            "line 4: more values",
        ),
        (
            // CRLF after a trailing space: the extra value is counted on its own line
            "%%MatrixMarket matrix array real general\r\n1 1\r\n1 \r\n2 \r\n".into(),
            "line 4: more values",
        ),
        (format!("{h}100000000 1 0\n"), "100000000"),
    ];
    for (text, needle) in &cases {
        let e = parse_matrix_market(text, "t.mtx").unwrap_err().to_string();
        assert!(e.contains(needle), "'{needle}' not in '{e}'\n{text}");
        assert!(!e.contains('\n'), "{e}");
        assert!(e.starts_with("t.mtx"), "{e}");
    }
    // not UTF-8
    let e = flexspace::io::parse_matrix_market_bytes(
        b"%%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 \xff\n",
        "t.mtx",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("UTF-8"), "{e}");
}

/// The oracle must judge most files: on the files nalgebra-sparse accepts the two readers agree
/// (above); count how many those are, so that a generator drifting into files the oracle refuses
/// fails here instead of passing unchecked.
#[test]
fn the_oracle_judges_most_files() {
    use proptest::strategy::ValueTree;
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let (mut judged, total) = (0, 400);
    for _ in 0..total {
        let s = spec().new_tree(&mut runner).unwrap().current();
        let text = text_of(&s);
        if let Some(o) = oracle(&text_of(&plain(&s)), s.field) {
            assert_eq!(dense_read(&text).unwrap(), o, "{text}");
            judged += 1;
        }
    }
    assert!(
        judged * 10 >= total * 9,
        "the oracle judged {judged} of {total} files"
    );
}

/// The positions of the dense matrix a file stands for whose magnitude exceeds `tol`.
fn positions_of(s: &Spec, tol: f64) -> Vec<(usize, usize)> {
    let a = dense_of(s);
    let mut out = Vec::new();
    for (i, row) in a.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if v.abs() > tol {
                out.push((i, j));
            }
        }
    }
    out
}

/// The positions of a pattern, row by row.
fn positions(p: &flexspace::structure::Pattern) -> Vec<(usize, usize)> {
    (0..p.nrows())
        .flat_map(|i| p.row(i).iter().map(move |&j| (i, j as usize)))
        .collect()
}

proptest! {
    #![proptest_config(cases(256))]

    /// The pattern reader gives the positions of the file's matrix (its definition, summed in the
    /// test) above the threshold, and counts the duplicates like the matrix reader; the
    /// thresholds tried include the magnitude of an entry itself (which is then dropped).
    #[test]
    fn patterns_read_as_their_definition(s in spec(), pick in 0usize..64, kind in 0usize..3, by_rows in any::<bool>()) {
        let mut s = s;
        if by_rows && !s.array {
            // a file written row by row (the arrays' order then is the rows' order)
            s.entries.sort_by_key(|e| e.0);
        }
        let text = text_of(&s);
        let dense = dense_of(&s);
        let values: Vec<f64> = dense.iter().flatten().map(|v| v.abs()).filter(|&v| v > 0.0).collect();
        let tol = match kind {
            0 => 0.0,
            1 if !values.is_empty() => values[pick % values.len()],
            _ => 0.5,
        };
        let p = flexspace::io::parse_matrix_market_pattern(text.as_bytes(), "t.mtx", tol)
            .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(positions(&p.pattern), positions_of(&s, tol), "tol {}\n{}", tol, text);
        prop_assert_eq!((p.pattern.nrows(), p.pattern.ncols()), (s.nrows, s.ncols));
        let m = parse_matrix_market(&text, "t.mtx").unwrap();
        prop_assert_eq!(p.duplicates, m.duplicates);
        prop_assert_eq!(p.dropped, m.matrix.val().len() - p.pattern.nnz());
    }

    /// Decimal tokens in every spelling read bit for bit as the standard library reads them
    /// (the reader's quick path for short decimals and its fallback for the rest).
    #[test]
    fn values_read_bit_for_bit(bits in any::<u64>(), style in 0usize..8, digits in 0usize..20, small in -99_999i64..99_999, e in -30i32..30) {
        let x = f64::from_bits(bits);
        let tok = match style {
            0 if x.is_finite() => format!("{x:e}"),
            1 if x.is_finite() => format!("{x}"),
            2 if x.is_finite() => format!("{x:.digits$e}"),
            3 => format!("{small}e{e}"),
            4 => format!("{}.{:0>5}E{:+}", small / 1000, small.unsigned_abs() % 100_000, e),
            5 => format!("+{}.{}", small.unsigned_abs(), digits),
            6 => format!("-0.{:0>digits$}{}", 0, small.unsigned_abs()),
            _ => format!("{}.", small),
        };
        let want: f64 = tok.parse().unwrap();
        prop_assume!(want.is_finite());
        let text = format!("%%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 {tok}\n");
        let m = parse_matrix_market(&text, "t.mtx").map_err(|e| TestCaseError::fail(format!("{e}: {tok}")))?;
        prop_assert_eq!(m.matrix.val()[0].to_bits(), want.to_bits(), "{}", tok);
        let arr = format!("%%MatrixMarket matrix array real general\n1 1\n{tok}\n");
        let m = parse_matrix_market(&arr, "t.mtx").unwrap();
        prop_assert_eq!(m.matrix.val()[0].to_bits(), want.to_bits(), "{}", tok);
    }
}

/// A coordinate file of several blocks and parts (tens of megabytes of text), every spelling
/// of an entry line mixed with comments.
fn big_file(seed: u64, entries: usize, symmetric: bool) -> Vec<u8> {
    use rand::{Rng, SeedableRng};
    use std::fmt::Write as _;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = 50_000;
    let sym = if symmetric { "symmetric" } else { "general" };
    let mut s =
        format!("%%MatrixMarket matrix coordinate real {sym}\n% a comment\n{n} {n} {entries}\n");
    for k in 0..entries {
        let (mut i, mut j) = (rng.random_range(1..=n), rng.random_range(1..=n));
        if symmetric && i < j {
            std::mem::swap(&mut i, &mut j);
        }
        let v: f64 = rng.random_range(-1e3..1e3);
        match k % 5 {
            0 => writeln!(s, "{i} {j} {v:e}"),
            1 => writeln!(s, "{i}\t{j}  {v}"),
            2 => writeln!(s, "{i} {j} {:.3}", v),
            3 => writeln!(s, "{i} {j} {}\r", v.round()),
            _ => writeln!(s, "% comment {k}\n{i} {j} {v:.17e}"),
        }
        .unwrap();
    }
    s.into_bytes()
}

/// A matrix read: column pointers, row indices, the values' bits, the duplicates.
type ReadBack = (Vec<usize>, Vec<usize>, Vec<u64>, usize);

/// Reads a text from a file with `threads` threads: the matrix's arrays or the error's words.
fn read_threaded(path: &std::path::Path, threads: usize) -> Result<ReadBack, String> {
    let mut o = flexspace::io::MtxReadOptions::default();
    o.threads = flexspace::Threads::new(threads);
    let m = flexspace::io::read_matrix_market_with(path, &o).map_err(|e| e.to_string())?;
    let s = m.matrix.symbolic();
    Ok((
        s.col_ptr().to_vec(),
        s.row_idx().to_vec(),
        m.matrix.val().iter().map(|v| v.to_bits()).collect(),
        m.duplicates,
    ))
}

/// The reader's threads change nothing: on a file of several blocks, each split between
/// threads, the matrix is the same bit for bit with 1, 2 and 3 threads, and so is the error on
/// every damaged copy — a malformed line, a NaN, an entry too many, a line too few, a byte that
/// is not UTF-8 — whose line (and offset) the test knows from where it did the damage.
#[test]
fn threads_change_nothing_not_even_the_errors() {
    let dir = std::env::temp_dir().join(format!("flexspace-mtx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.mtx");
    for symmetric in [false, true] {
        let text = big_file(7 + u64::from(symmetric), 700_000, symmetric);
        assert!(
            text.len() > 20 << 20,
            "{} bytes: too few for several blocks",
            text.len()
        );
        std::fs::write(&path, &text).unwrap();
        let one = read_threaded(&path, 1).unwrap();
        for t in [2, 3] {
            assert!(
                read_threaded(&path, t).unwrap() == one,
                "{t} threads read another matrix"
            );
        }
        // the bytes from the start of each line, 1-based lines
        let starts: Vec<usize> = std::iter::once(0)
            .chain(
                text.iter()
                    .enumerate()
                    .filter(|(_, &b)| b == b'\n')
                    .map(|(k, _)| k + 1),
            )
            .filter(|&k| k < text.len())
            .collect();
        let lines = starts.len();
        let mut damaged: Vec<(Vec<u8>, String)> = Vec::new();
        for (k, line) in [
            (0usize, lines / 3),
            (1, lines / 2 + 1),
            (2, lines - 7),
            (3, 10),
            (4, 2 * lines / 3),
        ] {
            // the line to damage must be an entry line
            let line = (line..lines)
                .find(|&l| text[starts[l - 1]] != b'%')
                .unwrap();
            let (a, b) = (
                starts[line - 1],
                starts.get(line).copied().unwrap_or(text.len()),
            );
            let mut t = text.clone();
            let want = match k {
                0 => {
                    t.splice(a..b - 1, b"1 2 x".iter().copied());
                    format!("line {line}: entry (1, 2): 'x' is not a real number")
                }
                1 => {
                    t.splice(a..b - 1, b"3 3 nan".iter().copied());
                    format!("line {line}: entry (3, 3) = 'nan' is not finite")
                }
                2 => {
                    // the declared count one less: the last entry is one too many
                    let last = (1..=lines)
                        .rev()
                        .find(|&l| text[starts[l - 1]] != b'%')
                        .unwrap();
                    let sz = starts[2]; // the size line is line 3
                    let line3 = String::from_utf8(text[sz..starts[3]].to_vec()).unwrap();
                    let nums: Vec<usize> = line3
                        .split_whitespace()
                        .map(|x| x.parse().unwrap())
                        .collect();
                    let new = format!("{} {} {}\n", nums[0], nums[1], nums[2] - 1);
                    t.splice(sz..starts[3], new.bytes());
                    format!(
                        "line {last}: more entries than the {} the size line declares",
                        nums[2] - 1
                    )
                }
                3 => {
                    t.splice(a..b, std::iter::empty());
                    "entries found, the size line declares".to_string()
                }
                _ => {
                    t[a + 1] = 0xff;
                    format!("not UTF-8 text (invalid byte at offset {})", a + 1)
                }
            };
            damaged.push((t, want));
        }
        for (t, want) in &damaged {
            std::fs::write(&path, t).unwrap();
            let e1 = read_threaded(&path, 1).unwrap_err();
            assert!(e1.contains(want.as_str()), "'{want}' not in '{e1}'");
            for th in [2, 3] {
                assert_eq!(read_threaded(&path, th).unwrap_err(), e1, "{th} threads");
            }
            let ep =
                flexspace::io::parse_matrix_market_pattern(t, &path.display().to_string(), 0.0)
                    .unwrap_err()
                    .to_string();
            assert_eq!(ep, e1, "the pattern reader");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
