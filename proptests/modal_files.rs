//! Modal data files: the NASTRAN punch writer and reader against each other on random models
//! (values over 600 decades, signed zeros, subnormals, grid ids up to 10⁹), the writer's
//! fixed-column layout against its definition, CSV and Matrix Market against the punch reader
//! on the same model, and a corrupted field is an error naming its line.

use flexspace::io::modal::{parse_modal_csv, parse_modal_mtx, parse_modal_punch, ModalReadOptions};
use flexspace::io::{parse_punch, write_punch, PunchOptions};
use flexspace::model::ModalData;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::common::cases;

/// A random model: distinct grid ids, values of random sign and magnitude 10^[-300, 300],
/// some exact zeros (±0) and subnormals, frequencies with rigid modes.
fn model(points: usize, modes: usize, seed: u64) -> ModalData {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut grids: Vec<u32> = Vec::new();
    while grids.len() < points {
        let g = rng.random_range(0..1_000_000_000u32);
        if !grids.contains(&g) {
            grids.push(g);
        }
    }
    let shapes = faer::Mat::<f64>::from_fn(6 * points, modes, |_, _| {
        match rng.random_range(0..10) {
            0 => 0.0,
            1 => -0.0,
            2 => f64::from_bits(rng.random_range(1..1u64 << 52)), // subnormal
            _ => {
                let m: f64 = rng.random_range(1.0..10.0);
                let e: i32 = rng.random_range(-300..300);
                let s = if rng.random_bool(0.5) { -1.0 } else { 1.0 };
                s * m * 10f64.powi(e)
            }
        }
    });
    let w: Vec<f64> = (0..modes)
        .map(|i| {
            if i < modes / 3 {
                0.0
            } else {
                rng.random_range(0.0..1e3)
            }
        })
        .collect();
    ModalData::new(grids, shapes, w, vec![1.0; modes]).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    // 7 significant digits; subnormals keep fewer digits, so they get an absolute floor
    (a - b).abs() <= 5.000_001e-7 * a.abs() || (a - b).abs() <= 1e-320
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn punch_round_trip(points in 1usize..12, modes in 1usize..6, seed in any::<u64>()) {
        let d = model(points, modes, seed);
        let text = write_punch(&flexspace::io::modal::modal_data_to_punch(&d, "ROUND TRIP")).unwrap();
        // the layout: every card 80 columns, sequence numbers 1, 2, … in 73-80
        for (i, l) in text.lines().enumerate() {
            prop_assert_eq!(l.len(), 80);
            prop_assert_eq!(l[72..].trim().parse::<usize>().unwrap(), i + 1);
        }
        let back = parse_modal_punch(&text, "rt", &ModalReadOptions::default()).unwrap();
        prop_assert_eq!(back.data.grids(), d.grids());
        for c in 0..modes {
            let (w0, w1) = (d.frequencies[c], back.data.frequencies[c]);
            // λ = ω² printed with 8 digits, then √: relative error ≤ 2.5e-8
            prop_assert!((w0 - w1).abs() <= 3e-8 * w0, "{} {}", w0, w1);
            for r in 0..6 * points {
                prop_assert!(close(d.shapes[(r, c)], back.data.shapes[(r, c)]),
                    "row {} mode {}: {:e} vs {:e}", r, c, d.shapes[(r, c)], back.data.shapes[(r, c)]);
            }
        }
        // read-write is the identity on written text
        let again = write_punch(&parse_punch(&text, "rt", &PunchOptions::default()).unwrap()).unwrap();
        prop_assert_eq!(again, text);
    }

    #[test]
    fn a_corrupted_field_names_its_line(points in 1usize..6, modes in 1usize..4, seed in any::<u64>(), pick in any::<prop::sample::Index>(), field in 0usize..3) {
        let d = model(points, modes, seed);
        let text = write_punch(&flexspace::io::modal::modal_data_to_punch(&d, "X")).unwrap();
        let data_lines: Vec<usize> = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.starts_with('$'))
            .map(|(i, _)| i)
            .collect();
        let target = data_lines[pick.index(data_lines.len())];
        let bad: String = text
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i == target {
                    // a letter in the middle of a value field
                    let k = 18 * (field + 1) + 10;
                    format!("{}Q{}\n", &l[..k], &l[k + 1..])
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let e = parse_punch(&bad, "bad.pch", &PunchOptions::default()).unwrap_err().to_string();
        let needle = format!("line {}:", target + 1);
        prop_assert!(e.contains(&needle), "{}", e);
        prop_assert!(e.contains(&format!("field {}", field + 1)), "{}", e);
    }

    /// The same model as CSV, Matrix Market and punch reads the same (CSV and Matrix Market carry
    /// full precision: equal exactly; punch to 7 digits).
    #[test]
    fn csv_mtx_and_punch_agree(points in 1usize..6, modes in 1usize..4, seed in any::<u64>()) {
        let d = model(points, modes, seed);
        let mut csv = String::from("grid,dof");
        for n in 0..modes {
            csv.push_str(&format!(",mode{n}"));
        }
        csv.push_str("\nomega,");
        for w in &d.frequencies {
            csv.push_str(&format!(",{w:e}"));
        }
        csv.push('\n');
        // rows in a scrambled dof order: the reader places them by (grid, dof)
        for (p, g) in d.grids().iter().enumerate() {
            for dof in [3usize, 1, 6, 2, 5, 4] {
                csv.push_str(&format!("{g},{dof}"));
                for n in 0..modes {
                    csv.push_str(&format!(",{:e}", d.shapes[(6 * p + dof - 1, n)]));
                }
                csv.push('\n');
            }
        }
        let c = parse_modal_csv(&csv, "m.csv", &ModalReadOptions::default()).unwrap();
        prop_assert_eq!(c.data.grids(), d.grids());
        prop_assert!(c.data.shapes == d.shapes);
        prop_assert_eq!(&c.data.frequencies, &d.frequencies);
        let mut mtx = "%%MatrixMarket matrix array real general\n% grids:".to_string();
        for g in d.grids() {
            mtx.push_str(&format!(" {g}"));
        }
        mtx.push_str("\n% omega:");
        for w in &d.frequencies {
            mtx.push_str(&format!(" {w:e}"));
        }
        mtx.push_str(&format!("\n{} {}\n", 6 * points, modes));
        for n in 0..modes {
            for r in 0..6 * points {
                mtx.push_str(&format!("{:e}\n", d.shapes[(r, n)]));
            }
        }
        let m = parse_modal_mtx(&mtx, "m.mtx", &ModalReadOptions::default()).unwrap();
        prop_assert_eq!(m.data.grids(), d.grids());
        prop_assert!(m.data.shapes == d.shapes);
        prop_assert_eq!(&m.data.frequencies, &d.frequencies);
    }
}

#[test]
fn punch_reader_edge_cases() {
    let d = model(3, 3, 7);
    assert_eq!(d.frequencies[0], 0.0);
    let text = write_punch(&flexspace::io::modal::modal_data_to_punch(&d, "EDGE")).unwrap();
    let o = PunchOptions::default();
    // lines without the sequence numbers (72 columns) read the same
    let short: String = text
        .lines()
        .map(|l| format!("{}\n", l[..72].trim_end()))
        .collect();
    assert_eq!(
        parse_punch(&short, "s", &o).unwrap(),
        parse_punch(&text, "t", &o).unwrap()
    );
    // CRLF line ends
    let crlf = text.replace('\n', "\r\n");
    assert_eq!(
        parse_punch(&crlf, "s", &o).unwrap().shapes,
        parse_punch(&text, "t", &o).unwrap().shapes
    );
    // another result block in the file is skipped and listed
    let disp = "$TITLE   = STATIC\n$DISPLACEMENTS\n$REAL OUTPUT\n$SUBCASE ID =           2\n         5       G      1.000000E+00      0.000000E+00      0.000000E+00\n-CONT-                  0.000000E+00      0.000000E+00      0.000000E+00\n";
    let p = parse_punch(&format!("{disp}{text}"), "s", &o).unwrap();
    assert_eq!(p.skipped_blocks, vec!["DISPLACEMENTS".to_string()]);
    assert_eq!(p.grids, d.grids());
    // a mode listing a different grid set is an error naming its header line
    let swapped = text.replacen(
        &format!("{:>10}       G", d.grids()[2]),
        &format!("{:>10}       G", 4_000_000_000u32),
        1,
    );
    let e = parse_punch(&swapped, "s", &o).unwrap_err().to_string();
    assert!(e.contains("same grids"), "{e}");
    // repeated mode numbers (two subcases): an error, unless one subcase is selected
    let mut two = text.clone();
    two.push_str(&text.replace("$SUBCASE ID =           1", "$SUBCASE ID =           2"));
    let e = parse_punch(&two, "s", &o).unwrap_err().to_string();
    assert!(e.contains("already read"), "{e}");
    let mut o2 = PunchOptions::default();
    o2.subcase = Some(2);
    assert_eq!(parse_punch(&two, "s", &o2).unwrap().modes, vec![1, 2, 3]);
    // a scalar point between two grid records is skipped and counted; inside a G/-CONT- pair it
    // is an error naming the G line
    let sp = text.replacen("-CONT-", "\u{0}", 1);
    let (head, tail) = sp.split_once('\u{0}').unwrap();
    let (cont, rest) = tail.split_once('\n').unwrap();
    let good = format!("{head}-CONT-{cont}\n       777       S      1.000000E+00\n{rest}");
    let p = parse_punch(&good, "s", &o).unwrap();
    assert_eq!(p.skipped_scalar_points, 1);
    assert_eq!(p.grids, d.grids());
    let inside = format!("{head}       777       S      1.000000E+00\n-CONT-{cont}\n{rest}");
    let e = parse_punch(&inside, "s", &o).unwrap_err().to_string();
    assert!(e.contains("line 8") && e.contains("-CONT-"), "{e}");
    // non-numbers and overflowing values are errors naming the line and field
    let first_g = text.lines().position(|l| l.contains("       G")).unwrap();
    for (bad, needle) in [
        ("NaN", "not a number"),
        ("1.0E+999", "finite"),
        ("inf", "not a number"),
    ] {
        let t: String = text
            .lines()
            .enumerate()
            .map(|(i, l)| {
                if i == first_g {
                    format!("{}{:>18}{}\n", &l[..18], bad, &l[36..])
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let e = parse_punch(&t, "s", &o).unwrap_err().to_string();
        assert!(
            e.contains(&format!("line {}", first_g + 1)) && e.contains(needle),
            "{bad}: {e}"
        );
    }
    // a large negative eigenvalue is an error; a small one a rigid mode
    let neg = text.replacen(
        "$EIGENVALUE =  0.0000000E+00",
        "$EIGENVALUE = -1.0000000E+03",
        1,
    );
    assert!(parse_modal_punch(&neg, "s", &ModalReadOptions::default()).is_err());
    let small = text.replacen(
        "$EIGENVALUE =  0.0000000E+00",
        "$EIGENVALUE = -1.0000000E-09",
        1,
    );
    let f = parse_modal_punch(&small, "s", &ModalReadOptions::default()).unwrap();
    assert_eq!(f.rigid_clamped, vec![(0, -1e-9)]);
    assert_eq!(f.data.frequencies[0], 0.0);
}

/// Fuzz regression (`modal_files`): a dense `array` file declaring 60 100 000 rows and 0 columns
/// passes a size check on the entry count (60 100 000 · 0 = 0 entries) and would send a reader
/// through 6 · 10⁷ empty rows: a matrix with a zero dimension is rejected at once, for every
/// Matrix Market reader (`io::parse_matrix_market`).
#[test]
fn regression_array_with_a_zero_dimension_is_rejected_at_once() {
    let text = "%%MatrixMarket matrix array real general\n%%\u{10}ega: 0\n60100000 0";
    let t = std::time::Instant::now();
    let e = parse_modal_mtx(text, "fuzz.mtx", &ModalReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("60100000 x 0: empty"), "{e}");
    // not a timing test: the reader is not reached at all (it took 13 s before the fix)
    assert!(t.elapsed().as_secs() < 5);
    for (r, c) in [(0, 5), (5, 0), (0, 0)] {
        for fmt in ["array", "coordinate"] {
            let size = if fmt == "array" {
                format!("{r} {c}")
            } else {
                format!("{r} {c} 0")
            };
            let text = format!("%%MatrixMarket matrix {fmt} real general\n{size}\n");
            assert!(
                flexspace::io::parse_matrix_market(&text, "x.mtx").is_err(),
                "{fmt} {r} x {c}"
            );
        }
    }
}
