//! The `flexspace` binary: every bad input ends in a one-line error and exit code 2, never a
//! panic; good input gives the documented JSON keys.

use std::io::Write;
use std::process::Command;

use proptest::prelude::*;

use crate::common::cases;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexspace"))
}

fn tmp(name: &str, text: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("flexspace-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::File::create(&p).unwrap().write_all(text).unwrap();
    p
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn assert_clean_error(args: &[&str], needle: &str) {
    let (code, stdout, stderr) = run(args);
    assert_eq!(code, 2, "{args:?}: exit {code}, stderr {stderr}");
    assert!(stdout.is_empty(), "{args:?}: partial output {stdout}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert_eq!(
        stderr.trim().lines().count(),
        1,
        "{args:?}: not one line: {stderr}"
    );
    assert!(
        stderr.contains(needle),
        "{args:?}: '{needle}' not in {stderr}"
    );
}

const A3: &str = "%%MatrixMarket matrix coordinate real general\n3 3 3\n2 1 1.5\n3 2 -2\n2 3 4\n";

#[test]
fn structure_json_has_the_documented_keys() {
    let a = tmp("a3.mtx", A3.as_bytes());
    let b = tmp(
        "b3.mtx",
        b"%%MatrixMarket matrix coordinate real general\n3 1 1\n1 1 1\n",
    );
    let (code, out, err) = run(&[
        "structure",
        a.to_str().unwrap(),
        "--inputs",
        b.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "n",
        "term_rank",
        "blocks",
        "unreachable_states",
        "structurally_controllable",
        "min_inputs",
        "min_dedicated_inputs",
        "timings",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {out}");
    }
    assert_eq!(v["n"], 3);
    assert_eq!(v["blocks"], serde_json::json!([[0], [1, 2]]));
    assert_eq!(v["term_rank"], 2);
    assert_eq!(v["structurally_controllable"], true);
    assert_eq!(v["unreachable_states"], serde_json::json!([]));
    assert_eq!(v["min_inputs"], 1);
    for stage in ["read", "scc", "term_rank", "reachability"] {
        assert!(v["timings"][stage].is_number(), "timing {stage}");
    }
    for method in ["leverrier", "hessenberg", "eig"] {
        let (code, out, err) = run(&[
            "charpoly",
            a.to_str().unwrap(),
            "--method",
            method,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        // det(λI − A) for A3 = [[0,0,0],[1.5,0,4],[0,-2,0]]: λ³ + 8λ
        let c: Vec<f64> = v["coefficients"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let want = [1.0, 0.0, 8.0, 0.0];
        assert!(
            c.iter().zip(want).all(|(x, y)| (x - y).abs() < 1e-12),
            "{method}: {c:?}"
        );
    }
    let (code, out, _) = run(&["eig", a.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 3);
    assert_eq!(v["blocks"], serde_json::json!([[0], [1, 2]]));
}

#[test]
fn reproduce_json_records_have_the_documented_fields() {
    let (code, out, err) = run(&["reproduce", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let rows = v.as_array().unwrap();
    assert!(rows.len() >= 47);
    for key in [
        "id",
        "source",
        "quantity",
        "published",
        "kind",
        "reproduced",
        "rel_diff",
        "abs_diff",
        "ratio",
        "tolerance",
        "normwise",
        "pinned",
        "witness",
        "status",
        "note",
    ] {
        assert!(rows[0].get(key).is_some(), "missing {key}");
    }
    assert!(rows.iter().all(|r| r["status"] != "FAIL"));
    // an explained row carries its witness
    let explained: Vec<_> = rows
        .iter()
        .filter(|r| r["status"] == "differs, explained")
        .collect();
    assert!(!explained.is_empty());
    assert!(explained.iter().all(|r| r["witness"]["name"].is_string()));
}

#[test]
fn bad_inputs_are_one_line_errors() {
    let good = tmp("good.mtx", A3.as_bytes());
    let g = good.to_str().unwrap();
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty.mtx", b"".to_vec(), "empty input"),
        (
            "garbage.mtx",
            b"hello world\n".to_vec(),
            "expected '%%MatrixMarket",
        ),
        (
            "complex.mtx",
            b"%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n".to_vec(),
            "complex",
        ),
        (
            "truncated.mtx",
            b"%%MatrixMarket matrix coordinate real general\n3 3 3\n1 1 1\n".to_vec(),
            "entries",
        ),
        (
            "oob.mtx",
            b"%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1\n".to_vec(),
            "good.mtx".replace("good", "oob").leak(),
        ),
        (
            "zero.mtx",
            b"%%MatrixMarket matrix coordinate real general\n2 2 1\n0 1 1\n".to_vec(),
            "zero.mtx",
        ),
        (
            "nan.mtx",
            b"%%MatrixMarket matrix coordinate real general\n2 2 1\n1 2 NaN\n".to_vec(),
            "(1, 2)",
        ),
        (
            "inf.mtx",
            b"%%MatrixMarket matrix coordinate real general\n2 2 1\n2 1 -inf\n".to_vec(),
            "finite",
        ),
        (
            "huge.mtx",
            b"%%MatrixMarket matrix coordinate real general\n99999999999 99999999999 1\n1 1 1\n"
                .to_vec(),
            "exceeds the limit",
        ),
        (
            "hugedigits.mtx",
            b"%%MatrixMarket matrix coordinate real general\n999999999999999999999999 2 1\n1 1 1\n"
                .to_vec(),
            "non-negative integers",
        ),
        (
            "nonsquare.mtx",
            b"%%MatrixMarket matrix coordinate real general\n2 3 1\n1 1 1\n".to_vec(),
            "square",
        ),
        ("binary.mtx", vec![0xff, 0xfe, 0x00, 0x41], "UTF-8"),
    ];
    for (name, text, needle) in &cases {
        let p = tmp(name, text);
        assert_clean_error(&["structure", p.to_str().unwrap()], needle);
    }
    let missing = std::env::temp_dir().join("flexspace-does-not-exist.mtx");
    assert_clean_error(&["structure", missing.to_str().unwrap()], "does-not-exist");
    let b_wrong = tmp(
        "bwrong.mtx",
        b"%%MatrixMarket matrix coordinate real general\n2 1 1\n1 1 1\n",
    );
    assert_clean_error(
        &["structure", g, "--inputs", b_wrong.to_str().unwrap()],
        "B has 2 rows",
    );
    assert_clean_error(&["structure", g, "--zero-tol", "-1"], "zero tolerance");
    let pat = tmp(
        "pat.mtx",
        b"%%MatrixMarket matrix coordinate pattern general\n2 2 1\n1 2\n",
    );
    assert_clean_error(
        &["eig", pat.to_str().unwrap()],
        "pattern file has no values",
    );
    let (code, _, _) = run(&["structure", pat.to_str().unwrap()]);
    assert_eq!(code, 0, "pattern files are fine for structure");
}

proptest! {
    #![proptest_config(cases(24))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200), header in any::<bool>()) {
        let mut text = if header { b"%%MatrixMarket matrix coordinate real general\n".to_vec() } else { Vec::new() };
        text.extend(bytes);
        let p = tmp("fuzz.mtx", &text);
        let (code, _, stderr) = run(&["structure", p.to_str().unwrap()]);
        prop_assert!(code == 0 || code == 2, "exit {}", code);
        prop_assert!(!stderr.contains("panicked"), "{}", stderr);
    }
}

#[test]
fn controllability_json_has_the_documented_keys() {
    // two decoupled states, only the first driven: 1 of 2 reached, eigenvalue -2 uncontrollable
    let a = tmp(
        "ca.mtx",
        b"%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 -1\n2 2 -2\n",
    );
    let b = tmp(
        "cb.mtx",
        b"%%MatrixMarket matrix coordinate real general\n2 1 1\n1 1 1\n",
    );
    let (code, out, err) = run(&[
        "controllability",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "n",
        "controllable",
        "controllable_dim",
        "kalman_rank",
        "pbh_min_sv",
        "distance_estimate",
        "uncontrollable_eigenvalues",
    ] {
        assert!(v.get(k).is_some(), "key {k} missing in {out}");
    }
    assert_eq!(v["n"], 2);
    assert_eq!(v["controllable"], false);
    assert_eq!(v["controllable_dim"], 1);
    assert_eq!(v["kalman_rank"], 1);
    assert!(v["pbh_min_sv"].as_f64().unwrap() < 1e-12);
    assert!(v["distance_estimate"].as_f64().unwrap() < 1e-12);
    let ev = v["uncontrollable_eigenvalues"].as_array().unwrap();
    assert_eq!(ev.len(), 1);
    assert_eq!(ev[0][0].as_f64().unwrap(), -2.0);
    assert_eq!(ev[0][1].as_f64().unwrap(), 0.0);
    // text output and --no-pbh
    let (code, out, _) = run(&[
        "controllability",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--no-pbh",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("NOT controllable"), "{out}");
}

#[test]
fn controllability_bad_input_is_a_clean_error() {
    let a = tmp("cga.mtx", A3.as_bytes());
    let b2 = tmp(
        "cgb2.mtx",
        b"%%MatrixMarket matrix coordinate real general\n2 1 1\n1 1 1\n",
    );
    let rect = tmp(
        "cgr.mtx",
        b"%%MatrixMarket matrix coordinate real general\n3 2 1\n1 1 1\n",
    );
    let nan = tmp(
        "cgn.mtx",
        b"%%MatrixMarket matrix coordinate real general\n3 1 1\n2 1 NaN\n",
    );
    let pat = tmp(
        "cgp.mtx",
        b"%%MatrixMarket matrix coordinate pattern general\n3 1 1\n2 1\n",
    );
    let a_s = a.to_str().unwrap();
    assert_clean_error(
        &["controllability", "--a", a_s, "--b", b2.to_str().unwrap()],
        "rows",
    );
    assert_clean_error(
        &["controllability", "--a", rect.to_str().unwrap(), "--b", a_s],
        "square",
    );
    assert_clean_error(
        &["controllability", "--a", a_s, "--b", nan.to_str().unwrap()],
        "NaN",
    );
    assert_clean_error(
        &["controllability", "--a", a_s, "--b", pat.to_str().unwrap()],
        "pattern",
    );
    assert_clean_error(
        &["controllability", "--a", a_s, "--b", "/nonexistent/b.mtx"],
        "b.mtx",
    );
}

#[test]
fn beam_cli_json_and_bad_input() {
    let (code, out, err) = run(&["beam", "--mode", "1", "--points", "5", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v["beta_l"].as_f64().unwrap() - 4.730040744862704).abs() < 1e-15);
    assert_eq!(v["symmetry"], "symmetric");
    assert_eq!(v["samples"].as_array().unwrap().len(), 5);
    assert_clean_error(&["beam", "--mode", "0"], "mode");
    assert_clean_error(&["beam", "--mode", "3", "--points", "1"], "points");
    assert_clean_error(&["beam", "--mode", "99999999999"], "range");
}

#[test]
fn solar_cli_json_and_bad_input() {
    let base = [
        "solar",
        "--length",
        "100",
        "--mode",
        "1",
        "--tip-deflection",
        "1",
    ];
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--incidence", "45", "--reflectivity", "0.5", "--json"]);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "force",
        "moment",
        "illuminated_fraction",
        "quadrature_error",
    ] {
        assert!(v.get(k).is_some(), "key {k} missing: {out}");
    }
    // the closed form: absorbing M = h0 l δ0 / 2 at 45°, and F = h0 l c0 s
    let ma = v["absorbing"]["moment"].as_f64().unwrap();
    assert!((ma - 4.64e-6 * 100.0 * 0.5).abs() < 1e-15, "{ma}");
    let f = v["force"].as_array().unwrap();
    assert_eq!(f.len(), 2);
    assert_eq!(v["illuminated_fraction"].as_f64().unwrap(), 1.0);
    assert!(v["quadrature_error"]["moment"].as_f64().unwrap() < 1e-15);
    // a grazing angle shadows part of the beam
    let (code, out, _) = run(&[
        "solar",
        "--length",
        "100",
        "--mode",
        "3",
        "--tip-deflection",
        "10",
        "--incidence",
        "80",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let lit = v["illuminated_fraction"].as_f64().unwrap();
    assert!(lit > 0.3 && lit < 0.9, "{lit}");
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut a: Vec<&'static str> = vec!["solar", "--mode", "1", "--tip-deflection", "1"];
        a.extend_from_slice(extra);
        a
    };
    assert_clean_error(&with(&["--length", "-1", "--incidence", "10"]), "length");
    assert_clean_error(&with(&["--length", "nan", "--incidence", "10"]), "length");
    assert_clean_error(
        &with(&["--length", "100", "--incidence", "NaN"]),
        "incidence",
    );
    assert_clean_error(
        &with(&[
            "--length",
            "100",
            "--incidence",
            "10",
            "--reflectivity",
            "1.5",
        ]),
        "reflectivity",
    );
    assert_clean_error(
        &with(&[
            "--length",
            "100",
            "--incidence",
            "10",
            "--reflectivity",
            "-0.5",
        ]),
        "reflectivity",
    );
    assert_clean_error(
        &with(&["--length", "100", "--incidence", "10", "--h0", "0"]),
        "h0",
    );
    // a negative value is our one-line error, not clap's usage text
    assert_clean_error(
        &with(&["--length", "100", "--incidence", "10", "--h0", "-1e-6"]),
        "h0",
    );
    assert_clean_error(
        &[
            "solar",
            "--length",
            "100",
            "--mode",
            "0",
            "--tip-deflection",
            "1",
            "--incidence",
            "0",
        ],
        "mode",
    );
    assert_clean_error(
        &[
            "solar",
            "--length",
            "100",
            "--mode",
            "1",
            "--mode",
            "2",
            "--tip-deflection",
            "1",
            "--incidence",
            "0",
        ],
        "tip deflection per mode",
    );
    assert_clean_error(
        &[
            "solar",
            "--length",
            "100",
            "--mode",
            "1",
            "--tip-deflection",
            "inf",
            "--incidence",
            "0",
        ],
        "tip deflection",
    );
}

#[test]
fn reproduce_plots_writes_one_svg_per_figure() {
    let dir = std::env::temp_dir().join(format!("flexspace_plots_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (code, _, err) = run(&["reproduce", "--plots", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for id in [
        "fig4_2", "fig4_3", "fig4_4", "fig4_5", "fig4_6", "fig4_7", "fig4_8", "fig4_11", "fig4_12",
        "fig4_13", "fig4_14", "fig4_16",
    ] {
        let svg = std::fs::read_to_string(dir.join(format!("{id}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{id}");
        let fig = id.replace("fig4_", "Fig. 4.");
        assert!(svg.contains(&fig), "{id}: caption missing");
        assert!(
            svg.contains("mode 1")
                || svg.contains("gravity gradient")
                || svg.contains("theta")
                || svg.contains("drift"),
            "{id}: legend missing"
        );
        assert!(svg.contains("<polyline"), "{id}: no curves");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn lqr_cli_json_and_bad_input() {
    // CAREX 1.1: X = [[2, 1], [1, 2]], K = [1, 2]
    let a = tmp(
        "lqr_a.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n0\n1\n0\n",
    );
    let b = tmp(
        "lqr_b.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n0\n1\n",
    );
    let q = tmp(
        "lqr_q.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n1\n0\n0\n2\n",
    );
    let (code, out, err) = run(&[
        "lqr",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--q",
        q.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "n",
        "m",
        "alpha",
        "method",
        "x",
        "k",
        "closed_loop_eigenvalues",
        "relative_residual",
        "sign_iterations",
        "newton_steps",
        "max_real_part",
        "timings_ms",
    ] {
        assert!(v.get(k).is_some(), "key {k} missing");
    }
    let x = &v["x"];
    for (i, j, want) in [(0, 0, 2.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, 2.0)] {
        assert!((x[i][j].as_f64().unwrap() - want).abs() < 1e-13, "{x}");
    }
    // Newton–Kleinman gives the same
    let (code, out, _) = run(&[
        "lqr",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--q",
        q.to_str().unwrap(),
        "--newton",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v2: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!((v2["k"][0][1].as_f64().unwrap() - 2.0).abs() < 1e-12);
    // degree of stability: every closed-loop real part below −α
    let (code, out, _) = run(&[
        "lqr",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--alpha",
        "0.5",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v3: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v3["max_real_part"].as_f64().unwrap() < -0.5);
    // errors: undamped with no cost, R not positive definite, bad shapes, negative α
    let osc = tmp(
        "lqr_osc.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n-1\n1\n0\n",
    );
    let zero = tmp(
        "lqr_zero.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n0\n0\n0\n",
    );
    let rneg = tmp(
        "lqr_rneg.mtx",
        b"%%MatrixMarket matrix array real general\n1 1\n-1\n",
    );
    let b3 = tmp(
        "lqr_b3.mtx",
        b"%%MatrixMarket matrix array real general\n3 1\n0\n1\n1\n",
    );
    assert_clean_error(
        &[
            "lqr",
            "--a",
            osc.to_str().unwrap(),
            "--b",
            b.to_str().unwrap(),
            "--q",
            zero.to_str().unwrap(),
        ],
        "detectable",
    );
    assert_clean_error(
        &[
            "lqr",
            "--a",
            a.to_str().unwrap(),
            "--b",
            b.to_str().unwrap(),
            "--r",
            rneg.to_str().unwrap(),
        ],
        "positive definite",
    );
    assert_clean_error(
        &[
            "lqr",
            "--a",
            a.to_str().unwrap(),
            "--b",
            b3.to_str().unwrap(),
        ],
        "rows",
    );
    assert_clean_error(
        &[
            "lqr",
            "--a",
            a.to_str().unwrap(),
            "--b",
            b.to_str().unwrap(),
            "--alpha",
            "-1",
        ],
        "alpha",
    );
}

#[test]
fn care_cli_json_out_file_and_errors() {
    let a = tmp(
        "care_a.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n0\n1\n0\n",
    );
    let b = tmp(
        "care_b.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n0\n1\n",
    );
    let q = tmp(
        "care_q.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n1\n0\n0\n2\n",
    );
    let (code, out, err) = run(&[
        "care",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--q",
        q.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "method",
        "iterations",
        "residual_rel",
        "closed_loop_eigenvalues",
        "x",
    ] {
        assert!(v.get(k).is_some(), "key {k} missing");
    }
    assert!((v["x"][0][1].as_f64().unwrap() - 1.0).abs() < 1e-13);
    // every method gives CAREX 1.1's X = [[2, 1], [1, 2]]
    for method in ["sign", "newton", "schur"] {
        let (code, out, err) = run(&[
            "care",
            "--a",
            a.to_str().unwrap(),
            "--b",
            b.to_str().unwrap(),
            "--q",
            q.to_str().unwrap(),
            "--method",
            method,
            "--json",
        ]);
        assert_eq!(code, 0, "{method}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["method"], method);
        for (i, j, want) in [(0, 0, 2.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, 2.0)] {
            assert!(
                (v["x"][i][j].as_f64().unwrap() - want).abs() < 1e-13,
                "{method}: {}",
                v["x"]
            );
        }
    }
    // --out writes X and leaves it out of the JSON
    let dir = std::env::temp_dir().join(format!("flexspace-care-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xf = dir.join("x.mtx");
    let (code, out, _) = run(&[
        "care",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--q",
        q.to_str().unwrap(),
        "--method",
        "newton",
        "--out",
        xf.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.get("x").is_none());
    let x = flexspace::io::read_matrix_market(&xf).unwrap();
    let t = x.triplets();
    assert!(
        t.iter()
            .any(|&(i, j, v)| i == 1 && j == 1 && (v - 2.0).abs() < 1e-12),
        "{t:?}"
    );
    // no stabilizing solution: error, and no output file
    let osc = tmp(
        "care_osc.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n-1\n1\n0\n",
    );
    let zero = tmp(
        "care_zero.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n0\n0\n0\n",
    );
    let xf2 = dir.join("x2.mtx");
    assert_clean_error(
        &[
            "care",
            "--a",
            osc.to_str().unwrap(),
            "--b",
            b.to_str().unwrap(),
            "--q",
            zero.to_str().unwrap(),
            "--out",
            xf2.to_str().unwrap(),
        ],
        "no stabilizing solution",
    );
    assert!(!xf2.exists() && !dir.join("x2.mtx.partial").exists());
    // an ordered-Schur method is not offered (faer 0.24 keeps its Schur reduction private): clap
    // says which methods exist
    let (code, out, err) = run(&[
        "care",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--method",
        "laub",
    ]);
    assert!(
        code == 2 && out.is_empty() && err.contains("possible values: sign, newton, schur"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dare_cli_json_out_file_and_errors() {
    // DAREX 1.3: A = [[0, 1], [0, 0]], B = e2, Q = [[1, 2], [2, 4]], X = [[1, 2], [2, 2 + sqrt 5]]
    let a = tmp(
        "dare_a.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n0\n1\n0\n",
    );
    let b = tmp(
        "dare_b.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n0\n1\n",
    );
    let q = tmp(
        "dare_q.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n1\n2\n2\n4\n",
    );
    let (code, out, err) = run(&[
        "dare",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--q",
        q.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "method",
        "iterations",
        "doubling_iterations",
        "newton_steps",
        "residual_rel",
        "closed_loop_eigenvalues",
        "x",
        "k",
    ] {
        assert!(v.get(k).is_some(), "key {k} missing");
    }
    assert_eq!(v["method"], "sda");
    for (i, j, want) in [
        (0, 0, 1.0),
        (0, 1, 2.0),
        (1, 0, 2.0),
        (1, 1, 2.0 + 5f64.sqrt()),
    ] {
        assert!(
            (v["x"][i][j].as_f64().unwrap() - want).abs() < 1e-13,
            "{}",
            v["x"]
        );
    }
    // the text output names the method and prints X
    let (code, out, _) = run(&[
        "dare",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--q",
        q.to_str().unwrap(),
    ]);
    assert!(
        code == 0 && out.contains("DARE by sda") && out.contains("X:"),
        "{out}"
    );
    // --out writes X and leaves it out of the JSON
    let dir = std::env::temp_dir().join(format!("flexspace-dare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xf = dir.join("x.mtx");
    let (code, out, err) = run(&[
        "dare",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--q",
        q.to_str().unwrap(),
        "--out",
        xf.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.get("x").is_none());
    let x = flexspace::io::read_matrix_market(&xf).unwrap();
    assert!(
        x.triplets()
            .iter()
            .any(|&(i, j, v)| i == 0 && j == 1 && (v - 2.0).abs() < 1e-12),
        "{:?}",
        x.triplets()
    );
    // a rotation with no cost on it: no stabilizing solution, an error and no output file
    let rot = tmp(
        "dare_rot.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0.6\n0.8\n-0.8\n0.6\n",
    );
    let zero = tmp(
        "dare_zero.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n0\n0\n0\n",
    );
    let xf2 = dir.join("x2.mtx");
    assert_clean_error(
        &[
            "dare",
            "--a",
            rot.to_str().unwrap(),
            "--b",
            b.to_str().unwrap(),
            "--q",
            zero.to_str().unwrap(),
            "--out",
            xf2.to_str().unwrap(),
        ],
        "unit circle",
    );
    assert!(!xf2.exists() && !dir.join("x2.mtx.partial").exists());
    // clap names the methods that exist
    let (code, out, err) = run(&[
        "dare",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--method",
        "sign",
    ]);
    assert!(
        code == 2 && out.is_empty() && err.contains("possible values: sda"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn place_cli_json_and_bad_input() {
    // double integrator, poles -1 ± i: K = [2, 2]
    let a = tmp(
        "place_a.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n0\n1\n0\n",
    );
    let b = tmp(
        "place_b.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n0\n1\n",
    );
    let p = tmp("place_p.txt", b"# poles\n-1 1\n-1, -1\n");
    for method in ["knv", "ackermann"] {
        let (code, out, err) = run(&[
            "place",
            "--a",
            a.to_str().unwrap(),
            "--b",
            b.to_str().unwrap(),
            "--poles",
            p.to_str().unwrap(),
            "--method",
            method,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for key in [
            "n",
            "m",
            "method",
            "k",
            "requested",
            "achieved",
            "errors",
            "sensitivities",
            "eigenvector_condition",
            "sweeps",
            "tolerance",
            "max_error",
            "timings_ms",
        ] {
            assert!(v.get(key).is_some(), "key {key} missing");
        }
        assert_eq!(v["method"], method);
        for j in 0..2 {
            assert!(
                (v["k"][0][j].as_f64().unwrap() - 2.0).abs() < 1e-12,
                "{}",
                v["k"]
            );
        }
        assert!(v["max_error"].as_f64().unwrap() < 1e-12);
    }
    let (code, out, _) = run(&[
        "place",
        "--a",
        a.to_str().unwrap(),
        "--b",
        b.to_str().unwrap(),
        "--poles",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("K (row per input, 0-based)"));
    let args = |poles: &std::path::Path| {
        vec![
            "place".to_string(),
            "--a".into(),
            a.to_str().unwrap().into(),
            "--b".into(),
            b.to_str().unwrap().into(),
            "--poles".into(),
            poles.to_str().unwrap().into(),
        ]
    };
    for (name, text, needle) in [
        ("pp_bad.txt", &b"-1 x\n-2 0\n"[..], "line 1 (1-based)"),
        ("pp_three.txt", b"-1 0 0\n-2\n", "expected `re im`"),
        ("pp_empty.txt", b"# nothing\n", "no poles"),
        ("pp_count.txt", b"-1\n", "1 poles were given"),
        ("pp_unpaired.txt", b"-1 1\n-2 0\n", "no conjugate"),
        ("pp_repeat.txt", b"-1\n-1\n", "rank(B) = 1"),
        ("pp_inf.txt", b"-1\ninf\n", "not finite"),
    ] {
        let f = tmp(name, text);
        let v = args(&f);
        let refs: Vec<&str> = v.iter().map(|s| s.as_str()).collect();
        assert_clean_error(&refs, needle);
    }
    // an uncontrollable pair says so
    let b0 = tmp(
        "place_b0.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n1\n0\n",
    );
    let pr = tmp("place_pr.txt", b"-1\n-2\n");
    assert_clean_error(
        &[
            "place",
            "--a",
            a.to_str().unwrap(),
            "--b",
            b0.to_str().unwrap(),
            "--poles",
            pr.to_str().unwrap(),
        ],
        "not controllable",
    );
}

#[test]
fn simulate_cli_json_csv_and_bad_input() {
    let sc = format!("{}/scenarios/eq4_26.toml", env!("CARGO_MANIFEST_DIR"));
    let (code, out, err) = run(&["simulate", &sc, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "name",
        "model",
        "columns",
        "outputs",
        "stats",
        "wall_ms",
        "omega_c",
        "orbit_period_s",
        "max_abs",
        "max_pitch_deg",
        "series",
    ] {
        assert!(v.get(key).is_some(), "key {key} missing");
    }
    assert_eq!(v["stats"]["rhs_evaluations"], 46022);
    assert_eq!(v["series"]["tau"].as_array().unwrap().len(), 2001);
    let csv = std::env::temp_dir().join(format!("flexspace-sim-{}.csv", std::process::id()));
    let (code, out, err) = run(&["simulate", &sc, "--csv", csv.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.get("series").is_none());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("tau,t_s,theta,dtheta\n"));
    assert_eq!(text.lines().count(), 2002);
    let bad = tmp(
        "bad_scenario.toml",
        b"[model]\nkind = \"eq_4_26\"\neps0 = 0.1\nomega1 = 10\nfoo = 2\n[run]\norbits = 1\n",
    );
    assert_clean_error(&["simulate", bad.to_str().unwrap()], "unknown field `foo`");
    let bad2 = tmp(
        "bad_scenario2.toml",
        b"[model]\nkind = \"eq_4_26\"\neps0 = 5\nomega1 = 10\n[run]\norbits = 1\n",
    );
    assert_clean_error(&["simulate", bad2.to_str().unwrap()], "model.eps0");
    assert_clean_error(&["simulate", "/nonexistent/x.toml"], "x.toml");
}

#[test]
fn coupling_cli_json_and_bad_input() {
    let masses = tmp(
        "cpl_masses.csv",
        b"grid,x,y,z,mass\n1,1,0,0,1\n2,-1,0,0,1\n3,0,1,0,1\n4,0,-1,0,1\n",
    );
    // mode 0: translation along z; mode 1: rotation about z, phi = (-y, x, 0)
    let mut text = String::from("%%MatrixMarket matrix array real general\n12 2\n");
    let pts = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)];
    for _ in &pts {
        text.push_str("0\n0\n1\n");
    }
    for (x, y) in &pts {
        text.push_str(&format!("{}\n{}\n0\n", -y, x));
    }
    let modes = tmp("cpl_modes.mtx", text.as_bytes());
    let (code, out, err) = run(&[
        "coupling",
        modes.to_str().unwrap(),
        "--masses",
        masses.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "points",
        "modes",
        "total_mass",
        "center",
        "inertia",
        "h",
        "l_trace",
        "largest_intermodal",
    ] {
        assert!(v.get(key).is_some(), "key {key} missing");
    }
    let h = &v["h"];
    // translation about the centre of mass: zero first moment
    for a in 0..3 {
        assert_eq!(h[0][a][2].as_f64().unwrap(), 0.0);
    }
    // rotation about z: H_xy = sum x^2 m = 2, H_yx = -sum y^2 m = -2
    assert_eq!(h[1][0][1].as_f64().unwrap(), 2.0);
    assert_eq!(h[1][1][0].as_f64().unwrap(), -2.0);
    // trace L = modal masses: 4 and 4
    assert_eq!(v["l_trace"][0][0].as_f64().unwrap(), 4.0);
    assert_eq!(v["l_trace"][1][1].as_f64().unwrap(), 4.0);
    let bad = tmp("cpl_bad.csv", b"grid,x,y,z,mass\n1,1,0,0,1\n2,oops,0,0,1\n");
    assert_clean_error(
        &[
            "coupling",
            modes.to_str().unwrap(),
            "--masses",
            bad.to_str().unwrap(),
        ],
        "record 2",
    );
    let neg = tmp(
        "cpl_neg.csv",
        b"grid,x,y,z,mass\n1,1,0,0,1\n2,-1,0,0,-1\n3,0,1,0,1\n4,0,-1,0,1\n",
    );
    assert_clean_error(
        &[
            "coupling",
            modes.to_str().unwrap(),
            "--masses",
            neg.to_str().unwrap(),
        ],
        "mass 1 (0-based)",
    );
    let three = tmp(
        "cpl_three.csv",
        b"grid,x,y,z,mass\n1,1,0,0,1\n2,-1,0,0,1\n3,0,1,0,1\n",
    );
    assert_clean_error(
        &[
            "coupling",
            modes.to_str().unwrap(),
            "--masses",
            three.to_str().unwrap(),
        ],
        "3 or 6 rows each",
    );
}

/// The Hoop/Column modal model of Table 5.2 as a punch file
/// ([`flexspace::report::table5_2_modal_data`]).
fn table5_2_punch() -> std::path::PathBuf {
    let data = flexspace::hoop_column::v3::table5_2_modal_data(&[]).unwrap();
    let text = flexspace::io::write_punch(&flexspace::io::modal::modal_data_to_punch(
        &data,
        "HOOP/COLUMN",
    ))
    .unwrap();
    tmp("hoop_column.pch", text.as_bytes())
}

#[test]
fn actuators_cli_reproduces_section_v3_from_a_punch_file() {
    let pch = table5_2_punch();
    let p = pch.to_str().unwrap();
    let run_set = |set: &[&str]| {
        let mut args = vec!["actuators", p, "--json"];
        for a in set {
            args.push("--actuator");
            args.push(a);
        }
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    // (1 2 3 4 5 12): structurally controllable, numerically too (margin 2.8e-7, above the
    // default rank tolerance)
    let a = run_set(&["128:2", "129:1", "130:2", "131:1", "118:1", "99:1"]);
    assert_eq!(a["structural"]["controllable"], true);
    assert_eq!(a["numerical"]["controllable"], true);
    assert_eq!(a["numerical"]["staircase_controllable"], true);
    assert_eq!(a["numerical"]["margin_exceeds_zero_tol"], false);
    let margin = a["numerical"]["margin"].as_f64().unwrap();
    assert!((margin - 2.769e-7).abs() < 1e-9, "{margin}");
    assert_eq!(a["phi_t_bc"].as_array().unwrap().len(), 13);
    // (1 2 3 4 6 7): not enough; states 1 2 8 13 14 15 21 26 (1-based) unreachable
    let b = run_set(&["128:2", "129:1", "130:2", "131:T1", "118:2", "1101:2"]);
    assert_eq!(b["structural"]["controllable"], false);
    let un: Vec<u64> = b["structural"]["unreachable_states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(un, vec![0, 1, 7, 12, 13, 14, 20, 25]);
    assert_eq!(b["numerical"]["controllable"], false);
    assert_eq!(b["numerical"]["staircase_controllable"], false);
    // text output
    let (code, out, _) = run(&["actuators", p, "--actuator", "128:2"]);
    assert_eq!(code, 0);
    assert!(out.contains("NOT controllable"), "{out}");
    // bad input: unknown grid, bad dof, bad spec, no frequencies
    assert_clean_error(&["actuators", p, "--actuator", "5:1"], "grid 5");
    assert_clean_error(&["actuators", p, "--actuator", "128:7"], "dof");
    assert_clean_error(&["actuators", p, "--actuator", "128"], "GRID:DOF");
    let csv = tmp(
        "act_nofreq.csv",
        b"grid,dof,m1\n1,1,1\n1,2,0\n1,3,0\n1,4,0\n1,5,0\n1,6,0\n",
    );
    assert_clean_error(
        &["actuators", csv.to_str().unwrap(), "--actuator", "1:1"],
        "no frequencies",
    );
    let broken = tmp(
        "act_broken.pch",
        std::fs::read_to_string(&pch)
            .unwrap()
            .replacen("-CONT-", "-CONX-", 1)
            .as_bytes(),
    );
    assert_clean_error(
        &["actuators", broken.to_str().unwrap(), "--actuator", "128:2"],
        "line 8",
    );
}

#[test]
fn coupling_cli_reads_punch_and_cylindrical_points() {
    // the 4-point model of `coupling_cli_json_and_bad_input`, as a punch file with the grids in
    // another order and one massless grid, and the points in cylindrical coordinates
    use flexspace::model::ModalData;
    let pts = [
        (1u32, 1.0, 0.0),
        (2, -1.0, 0.0),
        (3, 0.0, 1.0),
        (4, 0.0, -1.0),
    ];
    let order = [3u32, 9, 1, 4, 2];
    let mut shapes = faer::Mat::<f64>::zeros(6 * order.len(), 2);
    for (p, g) in order.iter().enumerate() {
        if let Some(&(_, x, y)) = pts.iter().find(|q| q.0 == *g) {
            shapes[(6 * p + 2, 0)] = 1.0;
            shapes[(6 * p, 1)] = -y;
            shapes[(6 * p + 1, 1)] = x;
        } else {
            shapes[(6 * p + 2, 0)] = 7.0; // a massless grid: must not enter H or L
        }
    }
    let data = ModalData::new(order.to_vec(), shapes, vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
    let pch = tmp(
        "cpl.pch",
        flexspace::io::write_punch(&flexspace::io::modal::modal_data_to_punch(
            &data,
            "FOUR POINTS",
        ))
        .unwrap()
        .as_bytes(),
    );
    let masses = tmp(
        "cpl_cyl.csv",
        b"grid,r,theta,z,mass\n1,1,0,0,1\n2,1,180,0,1\n3,1,90,0,1\n4,1,270,0,1\n",
    );
    let (code, out, err) = run(&[
        "coupling",
        pch.to_str().unwrap(),
        "--masses",
        masses.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["matched_by"], "grid id");
    assert_eq!(v["model_grids"], 5);
    assert_eq!(v["massless_grids"], 1);
    let h = &v["h"];
    for a in 0..3 {
        assert!(h[0][a][2].as_f64().unwrap().abs() < 1e-15);
    }
    assert!((h[1][0][1].as_f64().unwrap() - 2.0).abs() < 1e-15);
    assert!((h[1][1][0].as_f64().unwrap() + 2.0).abs() < 1e-15);
    assert!((v["l_trace"][0][0].as_f64().unwrap() - 4.0).abs() < 1e-15);
    // a mass point the model does not have
    let extra = tmp(
        "cpl_extra.csv",
        b"grid,x,y,z,mass\n1,1,0,0,1\n2,-1,0,0,1\n3,0,1,0,1\n5,0,-1,0,1\n",
    );
    assert_clean_error(
        &[
            "coupling",
            pch.to_str().unwrap(),
            "--masses",
            extra.to_str().unwrap(),
        ],
        "grid 5",
    );
    assert_clean_error(&["coupling", pch.to_str().unwrap()], "--masses");
    let both = tmp("cpl_both.csv", b"grid,x,y,z,r,theta,mass\n1,1,0,0,1,0,1\n");
    assert_clean_error(
        &[
            "coupling",
            pch.to_str().unwrap(),
            "--masses",
            both.to_str().unwrap(),
        ],
        "not both",
    );
}

#[test]
fn fe_cli_cantilever_and_punch_pipeline() {
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/models/cantilever.toml"
    );
    let pch = std::env::temp_dir().join(format!("flexspace-fe-{}.pch", std::process::id()));
    let (code, out, err) = run(&[
        "fe",
        model,
        "--modes",
        "4",
        "--pch",
        pch.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w0 = v["modes"]["frequencies"][0].as_f64().unwrap();
    let exact =
        1.875_104_068_711_961_f64.powi(2) * (7.0e10 * 1e-6 / (2700.0 * 1e-3 * 4f64.powi(4))).sqrt();
    assert!(((w0 - exact) / exact).abs() < 1e-7, "{w0} vs {exact}");
    assert_eq!(v["active_dof"], 240);
    for key in [
        "nodes",
        "elements",
        "inactive_dof",
        "total_mass",
        "frequencies_hz",
        "timings_ms",
        "punch",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    // the punch file feeds the modal-data pipeline: a tip actuator in x and y controls the
    // first bending pair
    let (code, out, err) = run(&[
        "actuators",
        pch.to_str().unwrap(),
        "--actuator",
        "2:1",
        "--actuator",
        "2:2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let a: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(a["numerical"]["controllable"], true);
    // one actuator in x cannot control the repeated (x, y) bending pair
    let (_, out, _) = run(&[
        "actuators",
        pch.to_str().unwrap(),
        "--actuator",
        "2:1",
        "--json",
    ]);
    let a: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(a["numerical"]["controllable"], false);
    let _ = std::fs::remove_file(&pch);
    // bad models: one-line errors naming the item
    let bad = tmp("fe_bad.toml", b"[[node]]\nid = 1\nxyz = [0.0, 0.0, 0.0]\n[[frame]]\nnodes = [1, 2]\nsection = \"x\"\norientation = [1.0, 0.0, 0.0]\n");
    assert_clean_error(&["fe", bad.to_str().unwrap()], "node 2 is not defined");
    let unknown = tmp("fe_unknown.toml", b"colour = 3\n");
    assert_clean_error(&["fe", unknown.to_str().unwrap()], "unknown field");
    let empty = tmp("fe_empty.toml", b"");
    assert_clean_error(&["fe", empty.to_str().unwrap()], "nothing vibrates");
}

/// The modal-data and finite-element commands on a catalogue of bad files: every case a one-line
/// error naming the problem, exit code 2, no stdout, and no output file left behind.
#[test]
fn modal_and_fe_commands_reject_bad_files_cleanly() {
    let pch = table5_2_punch();
    let p = pch.to_str().unwrap();
    let punch = std::fs::read_to_string(&pch).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        ("empty.pch", String::new(), "no real eigenvectors"),
        ("garbage.pch", "hello\nworld\n".into(), "no real eigenvectors"),
        ("truncated.pch", punch.lines().take(8).collect::<Vec<_>>().join("\n"), "-CONT-"),
        ("badfield.pch", punch.replacen("E-", "Q-", 1), "not a number"),
        ("complex.pch", punch.replacen("$REAL OUTPUT", "$REAL-IMAGINARY OUTPUT", 1), "complex"),
        ("badtype.pch", punch.replacen("       G  ", "       X  ", 1), "point type"),
        ("negeig.pch", punch.replacen("$EIGENVALUE =  0.0000000E+00", "$EIGENVALUE = -5.0000000E+00", 1), "unstable"),
        ("empty.csv", String::new(), "header"),
        ("nodof.csv", "grid,x,m1\n1,1,2\n".into(), "grid,dof"),
        ("baddof.csv", "grid,dof,m1\nomega,,1\n1,7,1\n".into(), "dof '7'"),
        ("nan.csv", "grid,dof,m1\nomega,,1\n1,1,nan\n".into(), "finite"),
        ("ragged.csv", "grid,dof,m1\nomega,,1\n1,1,1,5\n".into(), "line 3"),
        ("rows.mtx", "%%MatrixMarket matrix array real general\n% omega: 1\n5 1\n1\n2\n3\n4\n5\n".into(), "6 rows per grid"),
        ("grids.mtx", "%%MatrixMarket matrix array real general\n% grids: 1 2\n% omega: 1\n6 1\n1\n2\n3\n4\n5\n6\n".into(), "grids"),
        ("model.txt", "x".into(), "unknown modal data format"),
    ];
    for (name, text, needle) in &cases {
        let f = tmp(name, text.as_bytes());
        assert_clean_error(
            &["actuators", f.to_str().unwrap(), "--actuator", "1:1"],
            needle,
        );
    }
    assert_clean_error(
        &["actuators", p, "--actuator", "128:2", "--zero-tol", "-1"],
        "zero-tol",
    );
    assert_clean_error(
        &["actuators", "/nonexistent/x.pch", "--actuator", "1:1"],
        "x.pch",
    );
    // finite-element models
    let fe_cases: Vec<(&str, &str, &str)> = vec![
        ("syntax.toml", "[[node]\n", "TOML"),
        ("nan.toml", "[[node]]\nid = 1\nxyz = [nan, 0.0, 0.0]\n", "not finite"),
        ("dup.toml", "[[node]]\nid = 1\nxyz = [0.0, 0.0, 0.0]\n[[node]]\nid = 1\nxyz = [1.0, 0.0, 0.0]\n", "defined twice"),
        ("negE.toml", "[[node]]\nid = 1\nxyz = [0.0, 0.0, 0.0]\n[[node]]\nid = 2\nxyz = [1.0, 0.0, 0.0]\n[[section]]\nname = \"s\"\ne = -1.0\ng = 1.0\narea = 1.0\niy = 1.0\niz = 1.0\nj = 1.0\ndensity = 1.0\n[[frame]]\nnodes = [1, 2]\nsection = \"s\"\norientation = [0.0, 1.0, 0.0]\n", "E = -1"),
        ("parallel.toml", "[[node]]\nid = 1\nxyz = [0.0, 0.0, 0.0]\n[[node]]\nid = 2\nxyz = [1.0, 0.0, 0.0]\n[[section]]\nname = \"s\"\ne = 1.0\ng = 1.0\narea = 1.0\niy = 1.0\niz = 1.0\nj = 1.0\ndensity = 1.0\n[[frame]]\nnodes = [1, 2]\nsection = \"s\"\norientation = [3.0, 0.0, 0.0]\n", "parallel"),
        ("support.toml", "[[node]]\nid = 1\nxyz = [0.0, 0.0, 0.0]\n[[support]]\nnode = 1\ndof = [7]\n", "dof 7"),
        ("mass.toml", "mass = \"heavy\"\n", "consistent"),
        ("elements.toml", "[[node]]\nid = 1\nxyz = [0.0, 0.0, 0.0]\n[[node]]\nid = 2\nxyz = [1.0, 0.0, 0.0]\n[[section]]\nname = \"s\"\ne = 1.0\ng = 1.0\narea = 1.0\niy = 1.0\niz = 1.0\nj = 1.0\ndensity = 1.0\n[[frame]]\nnodes = [1, 2]\nsection = \"s\"\norientation = [0.0, 1.0, 0.0]\nelements = 0\n", "elements = 0"),
    ];
    let out_pch = std::env::temp_dir().join(format!("flexspace-bad-{}.pch", std::process::id()));
    for (name, text, needle) in &fe_cases {
        let f = tmp(name, text.as_bytes());
        assert_clean_error(
            &[
                "fe",
                f.to_str().unwrap(),
                "--pch",
                out_pch.to_str().unwrap(),
            ],
            needle,
        );
        assert!(!out_pch.exists(), "{name}: an output file was left behind");
    }
    // a good model, an unwritable output path: an error, nothing left behind
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/models/cantilever.toml"
    );
    assert_clean_error(
        &["fe", model, "--pch", "/nonexistent/dir/out.pch"],
        "out.pch",
    );
    assert_clean_error(&["fe", model, "--modes", "0"], "0 modes");
    #[cfg(not(feature = "rerun"))]
    assert_clean_error(&["fe", model, "--rerun", "/tmp/x.rrd"], "rerun");
    assert_clean_error(&["fe", model, "--modes", "100000"], "modes requested");
}

/// `hoop-column`: the punch file it writes feeds `actuators` to the φᵀB_c it computed in memory,
/// within the punch format's 7 significant digits, and to the same verdicts; `--print-spec`
/// round-trips; bad specs and too few modes are one-line errors.
#[test]
fn hoop_column_cli_pipeline_and_bad_specs() {
    let dir = std::env::temp_dir().join(format!("flexspace-hc-{}", std::process::id()));
    let (code, out, err) = run(&[
        "hoop-column",
        "--modes",
        "16",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["study"]["min_count"], 6);
    assert_eq!(v["modes"].as_array().unwrap().len(), 16);
    let pch = dir.join("hoop_column.pch");
    assert!(pch.exists() && dir.join("hoop_column_masses.csv").exists());
    let (code, out2, err) = run(&[
        "actuators",
        pch.to_str().unwrap(),
        "--actuator",
        "128:2",
        "--actuator",
        "127:3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let a: serde_json::Value = serde_json::from_str(&out2).unwrap();
    for m in 0..16 {
        for (col, act) in [(0, 0), (1, 10)] {
            let x = a["phi_t_bc"][m][col].as_f64().unwrap();
            let y = v["actuators"]["phi_t_bc"][m][act].as_f64().unwrap();
            // write_punch prints 7 significant digits: half a unit of the 7th, relative
            assert!(
                (x - y).abs() <= 5e-7 * y.abs(),
                "mode {m} actuator {act}: {x} vs {y}"
            );
        }
    }
    // all 13 actuators through the file: the same verdicts as in memory
    let all: Vec<String> = [
        "128:2", "129:1", "130:2", "131:1", "118:1", "118:2", "1101:2", "98:6", "109:1", "109:2",
        "127:3", "99:1", "99:2",
    ]
    .iter()
    .flat_map(|s| ["--actuator".to_string(), s.to_string()])
    .collect();
    let mut cmd = vec!["actuators".to_string(), pch.to_str().unwrap().to_string()];
    cmd.extend(all);
    cmd.push("--json".into());
    let cmd: Vec<&str> = cmd.iter().map(String::as_str).collect();
    let (code, out3, err) = run(&cmd);
    assert_eq!(code, 0, "{err}");
    let f: serde_json::Value = serde_json::from_str(&out3).unwrap();
    for k in ["structural", "numerical"] {
        assert_eq!(
            f[k]["controllable"], v["actuators"][k]["controllable"],
            "{k} verdict through the punch file"
        );
    }
    // (the margins differ: a punch file holds no modal masses, so `actuators` reads 1 where the
    // in-memory model has 1/max|phi|^2)
    // the z translation (canonical rigid mode 2) is moved by the z force at 127 only
    assert_eq!(a["phi_t_bc"][2][0].as_f64().unwrap(), 0.0);
    assert!(a["phi_t_bc"][2][1].as_f64().unwrap().abs() > 0.1);
    let _ = std::fs::remove_dir_all(&dir);
    // the printed defaults read back
    let (code, spec, _) = run(&["hoop-column", "--print-spec"]);
    assert_eq!(code, 0);
    let back: flexspace::hoop_column::HoopColumnSpec = toml::from_str(&spec).unwrap();
    assert_eq!(back, flexspace::hoop_column::HoopColumnSpec::default());
    let unknown = tmp("hc_unknown.toml", b"hoop_radius = 61.0\nmast_colour = 3\n");
    assert_clean_error(
        &["hoop-column", "--spec", unknown.to_str().unwrap()],
        "unknown field",
    );
    let badval = tmp("hc_bad.toml", b"ring_radii = [48.8, 36.6, 50.0, 12.2]\n");
    assert_clean_error(
        &["hoop-column", "--spec", badval.to_str().unwrap()],
        "ring_radii[2]",
    );
    assert_clean_error(&["hoop-column", "--modes", "8"], "at least 13");
}

/// `closed-loop` on the shipped scenarios: the ideal-sensing design settles with no spillover,
/// the collocated one is flagged unstable; bad scenario files are one-line errors, no CSV left.
#[test]
fn closed_loop_cli_scenarios_and_bad_files() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let csv = std::env::temp_dir().join(format!("flexspace-cl-{}.csv", std::process::id()));
    let (code, out, err) = run(&[
        "closed-loop",
        &format!("{dir}/scenarios/closed_loop/hoop_column.toml"),
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["settling_time"].as_f64().is_some());
    assert_eq!(v["destabilised"].as_array().unwrap().len(), 0);
    assert_eq!(v["demand"].as_array().unwrap().len(), 13);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t,max_displacement,u_128_2"));
    assert_eq!(text.lines().count(), 2402);
    let _ = std::fs::remove_file(&csv);
    let (code, out, err) = run(&[
        "closed-loop",
        &format!("{dir}/scenarios/closed_loop/hoop_column_spillover.toml"),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(!v["destabilised"].as_array().unwrap().is_empty());
    assert!(v["unstable_stop"].as_f64().is_some());
    let unknown = tmp(
        "cl_unknown.toml",
        b"[controller]\nretained = 8\nactuators = [\"128:2\"]\ngain = 3\n[disturbance]\n",
    );
    assert_clean_error(&["closed-loop", unknown.to_str().unwrap()], "unknown field");
    let missing = tmp("cl_missing.toml", b"[model]\nmodes = 16\n");
    assert_clean_error(&["closed-loop", missing.to_str().unwrap()], "controller");
    let bad_csv = std::env::temp_dir().join(format!("flexspace-cl-bad-{}.csv", std::process::id()));
    let two = tmp(
        "cl_two.toml",
        b"[model]\nmodes = 16\n[controller]\nretained = 8\nactuators = [\"128:2\"]\n[disturbance]\nimpulse = { at = \"1101:2\", value = 1.0 }\nmode = { index = 7, amplitude = 0.1 }\n",
    );
    assert_clean_error(
        &[
            "closed-loop",
            two.to_str().unwrap(),
            "--csv",
            bad_csv.to_str().unwrap(),
        ],
        "exactly one",
    );
    assert!(!bad_csv.exists());
}

/// Work that cannot finish in reasonable time is refused up front, naming the reason; a long run
/// stops at once on Ctrl-C with exit code 130, no output and no partial file.
#[test]
fn unbounded_work_is_refused_and_ctrl_c_stops_cleanly() {
    // 401 decoupled states, an input each: the staircase runs, the O(n^4) PBH margins are
    // refused by default
    let n = 401;
    let mut a = format!("%%MatrixMarket matrix coordinate real general\n{n} {n} {n}\n");
    let mut b = format!("%%MatrixMarket matrix coordinate real general\n{n} {n} {n}\n");
    for i in 1..=n {
        a.push_str(&format!("{i} {i} -{}\n", 1.0 + i as f64 / n as f64));
        b.push_str(&format!("{i} {i} 1\n"));
    }
    let a = tmp("diag401.mtx", a.as_bytes());
    let b = tmp("b401.mtx", b.as_bytes());
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    assert_clean_error(&["controllability", "--a", a, "--b", b], "--no-pbh");
    let (code, out, err) = run(&["controllability", "--a", a, "--b", b, "--no-pbh"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("controllable"), "{out}");
    // a matrix beyond the dense limit
    let big = tmp(
        "big.mtx",
        b"%%MatrixMarket matrix coordinate real general\n4001 4001 1\n1 1 1\n",
    );
    assert_clean_error(&["charpoly", big.to_str().unwrap()], "dense limit");
    // Leverrier beyond its order
    let mid = tmp(
        "mid.mtx",
        b"%%MatrixMarket matrix coordinate real general\n300 300 1\n1 1 1\n",
    );
    assert_clean_error(
        &["charpoly", mid.to_str().unwrap(), "--method", "leverrier"],
        "256",
    );
    // Ctrl-C in the middle of a 400-state PBH run (minutes of work)
    let n = 400;
    let mut a4 = format!("%%MatrixMarket matrix array real general\n{n} {n}\n");
    for k in 0..n * n {
        a4.push_str(&format!("{}\n", ((k * 7919) % 1000) as f64 / 1000.0 - 0.5));
    }
    let a4 = tmp("a400.mtx", a4.as_bytes());
    let mut b4 = format!("%%MatrixMarket matrix array real general\n{n} 1\n");
    for k in 0..n {
        b4.push_str(&format!("{}\n", ((k * 104729) % 997) as f64 / 997.0));
    }
    let b4 = tmp("b400.mtx", b4.as_bytes());
    let child = bin()
        .args([
            "controllability",
            "--a",
            a4.to_str().unwrap(),
            "--b",
            b4.to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let started = std::time::Instant::now();
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "did not stop at once"
    );
    assert_eq!(out.status.code(), Some(130), "{out:?}");
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
}

/// `flexspace modes` on a fixed-fixed spring–mass chain of 400 masses (symmetric storage in the
/// file, above the dense limit: the block solver), against the closed form
/// λ_j = (2k/m)(1 − cos(jπ/(n+1))); the same on two threads; the shapes file read back.
#[test]
fn modes_cli_against_the_spring_mass_chain() {
    let (n, k, m) = (400usize, 3.0e4_f64, 2.0_f64);
    let mut kt = format!(
        "%%MatrixMarket matrix coordinate real symmetric\n{n} {n} {}\n",
        2 * n - 1
    );
    for i in 1..=n {
        kt += &format!("{i} {i} {:e}\n", 2.0 * k);
        if i < n {
            kt += &format!("{} {i} {:e}\n", i + 1, -k);
        }
    }
    let mut mt = format!("%%MatrixMarket matrix coordinate real general\n{n} {n} {n}\n");
    for i in 1..=n {
        mt += &format!("{i} {i} {m:e}\n");
    }
    let (kp, mp) = (
        tmp("chain_k.mtx", kt.as_bytes()),
        tmp("chain_m.mtx", mt.as_bytes()),
    );
    let shapes = std::env::temp_dir().join(format!("flexspace-chain-{}.mtx", std::process::id()));
    for threads in ["1", "2"] {
        let (code, out, err) = run(&[
            "--threads",
            threads,
            "modes",
            kp.to_str().unwrap(),
            mp.to_str().unwrap(),
            "--count",
            "5",
            "--shapes",
            shapes.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["dof"], n);
        assert_eq!(v["modes"]["method"], "block shift-invert");
        for j in 0..5 {
            let exact = 2.0 * k / m
                * (1.0 - (((j + 1) as f64) * std::f64::consts::PI / (n + 1) as f64).cos());
            let got = v["modes"]["eigenvalues"][j].as_f64().unwrap();
            assert!(
                ((got - exact) / exact).abs() < 1e-9,
                "mode {j}: {got} vs {exact}"
            );
        }
        let back = flexspace::io::read_matrix_market(&shapes).unwrap();
        assert_eq!((back.matrix.nrows(), back.matrix.ncols()), (n, 5));
    }
    let _ = std::fs::remove_file(&shapes);
    // a K that is not symmetric is refused by name, and nothing is written
    let bad = tmp(
        "chain_bad.mtx",
        b"%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n2 2 2\n2 1 -1\n",
    );
    let m2 = tmp(
        "chain_m2.mtx",
        b"%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n2 2 1\n",
    );
    assert_clean_error(
        &[
            "modes",
            bad.to_str().unwrap(),
            m2.to_str().unwrap(),
            "--shapes",
            shapes.to_str().unwrap(),
        ],
        "not symmetric",
    );
    assert!(!shapes.exists());
}

#[test]
fn lyapunov_and_sylvester_cli_json_out_file_and_errors() {
    // A = [[-1, 2], [0, -3]], B = [[-2, 0], [1, -4]], C = [[1, 0], [2, 1]]; X checked by the
    // definition here, residuals recomputed from the printed X
    let a = tmp(
        "ls_a.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n-1\n0\n2\n-3\n",
    );
    let b = tmp(
        "ls_b.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n-2\n1\n0\n-4\n",
    );
    let c = tmp(
        "ls_c.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n1\n2\n0\n1\n",
    );
    let q = tmp(
        "ls_q.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n2\n1\n1\n3\n",
    );
    let (am, bm, cm, qm) = (
        [[-1.0, 2.0], [0.0, -3.0]],
        [[-2.0, 0.0], [1.0, -4.0]],
        [[1.0, 0.0], [2.0, 1.0]],
        [[2.0, 1.0], [1.0, 3.0]],
    );
    let x_of = |v: &serde_json::Value| -> [[f64; 2]; 2] {
        let mut x = [[0.0; 2]; 2];
        for (i, row) in x.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = v["x"][i][j].as_f64().unwrap();
            }
        }
        x
    };
    let mul = |p: [[f64; 2]; 2], r: [[f64; 2]; 2]| -> [[f64; 2]; 2] {
        let mut o = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                o[i][j] = (0..2).map(|k| p[i][k] * r[k][j]).sum();
            }
        }
        o
    };
    let tr = |p: [[f64; 2]; 2]| [[p[0][0], p[1][0]], [p[0][1], p[1][1]]];
    let (a_s, b_s, c_s, q_s) = (
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        c.to_str().unwrap(),
        q.to_str().unwrap(),
    );
    for method in ["auto", "schur", "sign"] {
        let (code, out, err) = run(&[
            "sylvester",
            "--a",
            a_s,
            "--b",
            b_s,
            "--c",
            c_s,
            "--method",
            method,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for k in ["m", "n", "route", "residual_rel", "x", "timings_ms"] {
            assert!(v.get(k).is_some(), "sylvester: key {k} missing");
        }
        let x = x_of(&v);
        let (ax, xb) = (mul(am, x), mul(x, bm));
        for i in 0..2 {
            for j in 0..2 {
                let r = ax[i][j] + xb[i][j] - cm[i][j];
                assert!(
                    r.abs() < 1e-14,
                    "sylvester --method {method}: residual {r:e}"
                );
            }
        }
        let (code, out, err) = run(&[
            "lyapunov", "--a", a_s, "--q", q_s, "--method", method, "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for k in ["n", "route", "residual_rel", "x", "timings_ms"] {
            assert!(v.get(k).is_some(), "lyapunov: key {k} missing");
        }
        let x = x_of(&v);
        let (atx, xa) = (mul(tr(am), x), mul(x, am));
        for i in 0..2 {
            for j in 0..2 {
                let r = atx[i][j] + xa[i][j] + qm[i][j];
                assert!(
                    r.abs() < 1e-14,
                    "lyapunov --method {method}: residual {r:e}"
                );
            }
        }
    }
    // the text output names the route and prints X; --out writes X and leaves it out of JSON
    let (code, out, _) = run(&["sylvester", "--a", a_s, "--b", b_s, "--c", c_s]);
    assert!(
        code == 0 && out.contains("Sylvester equation of orders 2 and 2") && out.contains("X:"),
        "{out}"
    );
    let dir = std::env::temp_dir().join(format!("flexspace-sylv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xf = dir.join("x.mtx");
    let xs = xf.to_str().unwrap();
    let (code, out, err) = run(&[
        "sylvester",
        "--a",
        a_s,
        "--b",
        b_s,
        "--c",
        c_s,
        "--out",
        xs,
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v.get("x").is_none() && v["x_file"] == xs);
    assert!(flexspace::io::read_matrix_market(&xf).is_ok());
    // bad inputs: one-line errors naming the operand, and no output file
    let c3 = tmp(
        "ls_c3.mtx",
        b"%%MatrixMarket matrix array real general\n3 2\n1\n2\n3\n4\n5\n6\n",
    );
    let nan = tmp(
        "ls_nan.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n1\nnan\n0\n1\n",
    );
    let rect = tmp(
        "ls_rect.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n1\n2\n",
    );
    let xf2 = dir.join("x2.mtx");
    let xs2 = xf2.to_str().unwrap();
    let (c3s, nans, rects) = (
        c3.to_str().unwrap(),
        nan.to_str().unwrap(),
        rect.to_str().unwrap(),
    );
    for (args, needle) in [
        (
            vec![
                "sylvester",
                "--a",
                a_s,
                "--b",
                b_s,
                "--c",
                c3s,
                "--out",
                xs2,
            ],
            "Sylvester C",
        ),
        (
            vec![
                "sylvester",
                "--a",
                a_s,
                "--b",
                nans,
                "--c",
                c_s,
                "--out",
                xs2,
            ],
            "ls_nan.mtx: line 4",
        ),
        (
            vec![
                "sylvester",
                "--a",
                rects,
                "--b",
                b_s,
                "--c",
                c_s,
                "--out",
                xs2,
            ],
            "square",
        ),
        (
            vec!["lyapunov", "--a", a_s, "--q", c_s, "--out", xs2],
            "symmetric",
        ),
        (
            vec!["lyapunov", "--a", nans, "--q", q_s, "--out", xs2],
            "not finite",
        ),
    ] {
        assert_clean_error(&args, needle);
        assert!(!xf2.exists(), "{args:?} left an output file");
    }
    // A and −B share the eigenvalue 1 (A = 1, B = −1): singular, an error, not a wrong X
    let one = tmp(
        "ls_one.mtx",
        b"%%MatrixMarket matrix array real general\n1 1\n1\n",
    );
    let mone = tmp(
        "ls_mone.mtx",
        b"%%MatrixMarket matrix array real general\n1 1\n-1\n",
    );
    let (ones, mones) = (one.to_str().unwrap(), mone.to_str().unwrap());
    let (code, out, err) = run(&["sylvester", "--a", ones, "--b", mones, "--c", ones]);
    assert!(
        code == 2 && out.is_empty() && !err.contains("panicked"),
        "{err}"
    );
    // the sign route on a mixed pair refuses
    let (code, _, err) = run(&[
        "sylvester",
        "--a",
        ones,
        "--b",
        ones,
        "--c",
        ones,
        "--method",
        "sign",
    ]);
    assert_eq!(code, 0, "both anti-stable: the sign route applies ({err})");
    let (code, _, err) = run(&[
        "sylvester",
        "--a",
        a_s,
        "--b",
        tmp(
            "ls_pos.mtx",
            b"%%MatrixMarket matrix array real general\n2 2\n2\n0\n0\n-1\n",
        )
        .to_str()
        .unwrap(),
        "--c",
        c_s,
        "--method",
        "sign",
    ]);
    assert!(
        code == 2 && err.contains("sign-function Sylvester"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn schur_cli_json_out_files_and_errors() {
    // A with a complex pair and a real eigenvalue: U T Uᵀ = A, UᵀU = I and T quasi-triangular,
    // checked here on the printed factors; the eigenvalues against the characteristic
    // polynomial's roots (A = [[0, -2, 0], [1, 0, 0], [0, 0, 3]]: ±i√2 and 3)
    let a = tmp(
        "schur_a.mtx",
        b"%%MatrixMarket matrix array real general\n3 3\n0\n1\n0\n-2\n0\n0\n0\n0\n3\n",
    );
    let am = [[0.0, -2.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 3.0]];
    let a_s = a.to_str().unwrap();
    let (code, out, err) = run(&["schur", a_s, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "n",
        "eigenvalues",
        "residual_rel",
        "orthogonality",
        "u",
        "t",
        "timings_ms",
    ] {
        assert!(v.get(k).is_some(), "schur: key {k} missing");
    }
    let m = |key: &str| -> [[f64; 3]; 3] {
        let mut x = [[0.0; 3]; 3];
        for (i, row) in x.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = v[key][i][j].as_f64().unwrap();
            }
        }
        x
    };
    let (u, t) = (m("u"), m("t"));
    for i in 0..3 {
        for j in 0..3 {
            let utu: f64 = (0..3)
                .flat_map(|k| (0..3).map(move |l| (k, l)))
                .map(|(k, l)| u[i][k] * t[k][l] * u[j][l])
                .sum();
            assert!(
                (utu - am[i][j]).abs() < 1e-14,
                "(U T U^T)[{i}][{j}] = {utu}"
            );
            let g: f64 = (0..3).map(|k| u[k][i] * u[k][j]).sum();
            assert!((g - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14, "U^T U");
        }
    }
    assert_eq!(t[2][0], 0.0);
    let mut eig: Vec<(f64, f64)> = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|z| (z[0].as_f64().unwrap(), z[1].as_f64().unwrap()))
        .collect();
    eig.sort_by(|p, q| p.partial_cmp(q).unwrap());
    let want = [(0.0, -(2f64.sqrt())), (0.0, 2f64.sqrt()), (3.0, 0.0)];
    for (g, w) in eig.iter().zip(&want) {
        assert!(
            (g.0 - w.0).abs() < 1e-14 && (g.1 - w.1).abs() < 1e-14,
            "{eig:?}"
        );
    }
    assert!(v["residual_rel"].as_f64().unwrap() < 1e-15);
    // text output, and the factors to files (left out of the JSON)
    let (code, out, _) = run(&["schur", a_s]);
    assert!(
        code == 0 && out.contains("real Schur form of order 3") && out.contains("T:"),
        "{out}"
    );
    let dir = std::env::temp_dir().join(format!("flexspace-schur-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (uf, tf) = (dir.join("u.mtx"), dir.join("t.mtx"));
    let (code, out, err) = run(&[
        "schur",
        a_s,
        "--out-u",
        uf.to_str().unwrap(),
        "--out-t",
        tf.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let w: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(w.get("u").is_none() && w.get("t").is_none() && w["u_file"] == uf.to_str().unwrap());
    assert!(
        flexspace::io::read_matrix_market(&uf).is_ok()
            && flexspace::io::read_matrix_market(&tf).is_ok()
    );
    // bad inputs: a rectangular matrix and a NaN entry are errors naming the problem, and no
    // output file is left behind
    let rect = tmp(
        "schur_rect.mtx",
        b"%%MatrixMarket matrix array real general\n2 3\n1\n2\n3\n4\n5\n6\n",
    );
    let nan = tmp(
        "schur_nan.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n1\nnan\n3\n4\n",
    );
    for (bad, what) in [(&rect, "square"), (&nan, "")] {
        let f = dir.join("never.mtx");
        let (code, _, err) = run(&[
            "schur",
            bad.to_str().unwrap(),
            "--out-u",
            f.to_str().unwrap(),
        ]);
        assert_ne!(code, 0, "{}: {err}", bad.display());
        assert!(err.contains(what), "{err}");
        assert!(!f.exists(), "a failed run left {}", f.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn reduce_cli_json_and_errors() {
    // ẋ = diag(−1, −3) x + [1, 1]ᵀ u, y = [1, 1] x: W_c = W_o = [[1/2, 1/4], [1/4, 1/6]], so
    // σ = its eigenvalues 1/3 ± √13/12; G(0) = 1 + 1/3
    let a = tmp(
        "reduce_a.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n-1\n0\n0\n-3\n",
    );
    let b = tmp(
        "reduce_b.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n1\n1\n",
    );
    let c = tmp(
        "reduce_c.mtx",
        b"%%MatrixMarket matrix array real general\n1 2\n1\n1\n",
    );
    let (a_s, b_s, c_s) = (
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        c.to_str().unwrap(),
    );
    let s13 = 13f64.sqrt() / 12.0;
    for method in ["truncation", "spa"] {
        let (code, out, err) = run(&[
            "reduce", "--a", a_s, "--b", b_s, "--c", c_s, "--order", "1", "--method", method,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for k in [
            "n",
            "order",
            "method",
            "hankel_singular_values",
            "error_bound",
            "numerical_order",
            "balance_error",
            "gramian_residuals",
            "a",
            "b",
            "c",
            "d",
            "timings_ms",
        ] {
            assert!(v.get(k).is_some(), "reduce: key {k} missing");
        }
        let hsv: Vec<f64> = v["hankel_singular_values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!((hsv[0] - (1.0 / 3.0 + s13)).abs() < 1e-14, "{hsv:?}");
        assert!((hsv[1] - (1.0 / 3.0 - s13)).abs() < 1e-14, "{hsv:?}");
        let bound = v["error_bound"].as_f64().unwrap();
        assert!((bound - 2.0 * (1.0 / 3.0 - s13)).abs() < 1e-14);
        let f = |k: &str| v[k][0][0].as_f64().unwrap();
        let (ar, br, cr, dr) = (f("a"), f("b"), f("c"), f("d"));
        assert!(ar < 0.0);
        // the reduced steady-state gain: exact for singular perturbation; for truncation of
        // this state-space symmetric model (A = Aᵀ, C = Bᵀ) the bound 2σ₂ is attained at ω = 0
        let g0 = dr - cr * br / ar;
        if method == "spa" {
            assert!((g0 - 4.0 / 3.0).abs() < 1e-13, "G_r(0) = {g0}");
        } else {
            assert_eq!(dr, 0.0);
            assert!(
                ((4.0 / 3.0 - g0) - bound).abs() < 1e-13,
                "G_r(0) = {g0}, bound {bound}"
            );
        }
    }
    // the text output names the method and the bound
    let (code, out, _) = run(&["reduce", "--a", a_s, "--b", b_s, "--c", c_s]);
    assert_eq!(code, 0);
    assert!(
        out.contains("balanced truncation") && out.contains("<="),
        "{out}"
    );
    // errors: an unstable A, an order beyond the model, B of the wrong shape
    let unstable = tmp(
        "reduce_unstable.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n1\n0\n0\n-3\n",
    );
    assert_clean_error(
        &[
            "reduce",
            "--a",
            unstable.to_str().unwrap(),
            "--b",
            b_s,
            "--c",
            c_s,
        ],
        "not stable",
    );
    assert_clean_error(
        &["reduce", "--a", a_s, "--b", b_s, "--c", c_s, "--order", "3"],
        "reduced order",
    );
    assert_clean_error(&["reduce", "--a", a_s, "--b", c_s, "--c", c_s], "B:");
    // discrete time: A = diag(1/2, −1/4), B = Cᵀ = [1, 1]ᵀ: W_c = W_o = M, Mᵢⱼ = 1/(1 − aᵢaⱼ),
    // so σ are M's eigenvalues
    let ad = tmp(
        "reduce_ad.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0.5\n0\n0\n-0.25\n",
    );
    let (code, out, err) = run(&[
        "reduce",
        "--a",
        ad.to_str().unwrap(),
        "--b",
        b_s,
        "--c",
        c_s,
        "--order",
        "1",
        "--discrete",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (m11, m12, m22): (f64, f64, f64) = (4.0 / 3.0, 8.0 / 9.0, 16.0 / 15.0);
    let mid = 0.5 * (m11 + m22);
    let rad = (0.25 * (m11 - m22) * (m11 - m22) + m12 * m12).sqrt();
    let hsv = &v["hankel_singular_values"];
    assert!(
        (hsv[0].as_f64().unwrap() - (mid + rad)).abs() < 1e-14,
        "{hsv}"
    );
    assert!(
        (hsv[1].as_f64().unwrap() - (mid - rad)).abs() < 1e-14,
        "{hsv}"
    );
    // the continuous A of the first case has eigenvalue -3: not Schur stable
    assert_clean_error(
        &["reduce", "--a", a_s, "--b", b_s, "--c", c_s, "--discrete"],
        "Schur stable",
    );
}

#[test]
fn norm_and_freqresp_cli_json() {
    // G(s) = 1 / (s² + 2ζs + 1), ζ = 0.1: ‖G‖_∞ = 1/(2ζ√(1−ζ²)) at √(1 − 2ζ²), ‖G‖₂ = √(1/(4ζ)),
    // G(j) = 1/(2ζ j)
    let a = tmp(
        "norm_a.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n-1\n1\n-0.2\n",
    );
    let b = tmp(
        "norm_b.mtx",
        b"%%MatrixMarket matrix array real general\n2 1\n0\n1\n",
    );
    let c = tmp(
        "norm_c.mtx",
        b"%%MatrixMarket matrix array real general\n1 2\n1\n0\n",
    );
    let d = tmp(
        "norm_d.mtx",
        b"%%MatrixMarket matrix array real general\n1 1\n0.5\n",
    );
    let (a_s, b_s, c_s, d_s) = (
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        c.to_str().unwrap(),
        d.to_str().unwrap(),
    );
    let z: f64 = 0.1;
    let (code, out, err) = run(&["norm", "--a", a_s, "--b", b_s, "--c", c_s, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let hinf = v["hinf"].as_f64().unwrap();
    let exact = 1.0 / (2.0 * z * (1.0 - z * z).sqrt());
    assert!((hinf - exact).abs() < 1e-9 * exact, "{hinf} vs {exact}");
    let wp = v["peak_frequency"].as_f64().unwrap();
    assert!((wp - (1.0 - 2.0 * z * z).sqrt()).abs() < 1e-4, "{wp}");
    let upper = v["hinf_upper_bound"].as_f64().unwrap();
    assert!(upper >= exact && upper <= exact * (1.0 + 1e-9));
    let h2 = v["h2"].as_f64().unwrap();
    assert!((h2 - (0.25 / z).sqrt()).abs() < 1e-12, "{h2}");
    // with D ≠ 0 the H2 norm is infinite (null) and the H∞ norm moves
    let (code, out, err) = run(&[
        "norm", "--a", a_s, "--b", b_s, "--c", c_s, "--d", d_s, "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["h2"].is_null());
    assert!(v["hinf"].as_f64().unwrap() > exact);
    let (code, out, _) = run(&["norm", "--a", a_s, "--b", b_s, "--c", c_s]);
    assert_eq!(code, 0);
    assert!(
        out.contains("||G||_inf") && out.contains("||G||_2"),
        "{out}"
    );
    // the response on 0.1, 1, 10: |G(j)| = 5 at phase −90°, and the SVG plot
    let svg = std::env::temp_dir().join(format!("flexspace-fr-{}.svg", std::process::id()));
    let (code, out, err) = run(&[
        "freqresp",
        "--a",
        a_s,
        "--b",
        b_s,
        "--c",
        c_s,
        "--from",
        "0.1",
        "--to",
        "10",
        "--points",
        "3",
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let pts = v["response"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    let mid = &pts[1];
    assert!((mid["omega"].as_f64().unwrap() - 1.0).abs() < 1e-15);
    assert!((mid["magnitude"].as_f64().unwrap() - 5.0).abs() < 1e-13);
    assert!((mid["phase_deg"].as_f64().unwrap() + 90.0).abs() < 1e-11);
    assert!((mid["singular_values"][0].as_f64().unwrap() - 5.0).abs() < 1e-13);
    // at ω = 0.1: 1/(0.99 + 0.02 j)
    let lo = pts[0]["magnitude"].as_f64().unwrap();
    assert!(
        (lo - 1.0 / (0.99f64 * 0.99 + 0.0004).sqrt()).abs() < 1e-14,
        "{lo}"
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("sigma_1"));
    let _ = std::fs::remove_file(&svg);
    // errors: an unstable A for the norm, B of the wrong shape
    let unstable = tmp(
        "norm_unstable.mtx",
        b"%%MatrixMarket matrix array real general\n2 2\n0\n-1\n1\n0.2\n",
    );
    assert_clean_error(
        &[
            "norm",
            "--a",
            unstable.to_str().unwrap(),
            "--b",
            b_s,
            "--c",
            c_s,
        ],
        "not stable",
    );
    assert_clean_error(&["freqresp", "--a", a_s, "--b", c_s, "--c", c_s], "B:");
}
