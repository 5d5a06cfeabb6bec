//! The bad-input audit (issue: hardening): every `flexspace` subcommand driven with a catalogue
//! of bad inputs. Every case must end in exit code 2 with one line on stderr that names the file
//! or the item, nothing on stdout, no panic, no output file left behind — except the cases the
//! catalogue marks as legitimate input (each with its reason), which must succeed. Matrix files
//! are read under a 1 GiB address-space limit, so a declared size is never allocated before it
//! is validated. `FLEXSPACE_AUDIT_TABLE=FILE` writes the Markdown table of `docs/bad-input.md`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_flexspace");
const H: &str = "%%MatrixMarket matrix coordinate real general\n";

fn dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("flexspace-audit-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn file(name: &str, bytes: &[u8]) -> String {
    let p = dir().join(name);
    std::fs::File::create(&p).unwrap().write_all(bytes).unwrap();
    p.to_str().unwrap().to_string()
}

/// Runs the binary under a 1 GiB virtual-memory limit.
fn run(args: &[String]) -> (i32, String, String) {
    let mut cmd = String::from("ulimit -v 1048576; exec \"$0\"");
    for i in 0..args.len() {
        write!(cmd, " \"${{{}}}\"", i + 1).unwrap();
    }
    let out = Command::new("sh")
        .arg("-c")
        .arg(&cmd)
        .arg(BIN)
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

struct Outcome {
    command: String,
    case: String,
    result: String,
}

thread_local! {
    static FAILURES: std::cell::RefCell<Vec<String>> = const { std::cell::RefCell::new(Vec::new()) };
}

macro_rules! expect {
    ($cond:expr, $($msg:tt)*) => {
        if !$cond {
            FAILURES.with(|f| f.borrow_mut().push(format!($($msg)*)));
            return;
        }
    };
}

/// One audited case: `ok_reason` is `Some` for legitimate input that must succeed.
fn check(
    log: &mut Vec<Outcome>,
    command: &str,
    case: &str,
    args: Vec<String>,
    needle: &str,
    ok_reason: Option<&str>,
    leaves: Option<&std::path::Path>,
) {
    if let Some(p) = leaves {
        let _ = std::fs::remove_file(p);
        let _ = std::fs::remove_dir_all(p);
    }
    let (code, stdout, stderr) = run(&args);
    expect!(
        !stderr.contains("panicked"),
        "{command} / {case}: panic: {stderr}"
    );
    let result = if let Some(why) = ok_reason {
        expect!(
            code == 0,
            "{command} / {case}: expected success ({why}): {stderr}"
        );
        format!("accepted: {why}")
    } else {
        expect!(
            code == 2,
            "{command} / {case}: exit {code}, stderr {stderr}"
        );
        expect!(
            stdout.is_empty(),
            "{command} / {case}: partial output {stdout}"
        );
        let line = stderr.trim();
        expect!(line.lines().count() == 1, "{command} / {case}: {stderr}");
        expect!(
            line.contains(needle),
            "{command} / {case}: '{needle}' not in {line}"
        );
        if let Some(p) = leaves {
            expect!(
                !p.exists(),
                "{command} / {case}: {} left behind",
                p.display()
            );
            let partial = p.with_extension(format!(
                "{}.partial",
                p.extension().and_then(|e| e.to_str()).unwrap_or("")
            ));
            expect!(!partial.exists(), "{command} / {case}: partial file left");
        }
        let shown = line.strip_prefix("error: ").unwrap_or(line);
        let shown = shown
            .replace(&format!("{}/", dir().display()), "")
            .replace('|', "\\|");
        let short: String = shown.chars().take(110).collect();
        format!(
            "error: {}{}",
            short,
            if short.len() < shown.len() {
                " …"
            } else {
                ""
            }
        )
    };
    log.push(Outcome {
        command: command.to_string(),
        case: case.to_string(),
        result,
    });
}

fn s(v: &[&str]) -> Vec<String> {
    v.iter().map(|x| x.to_string()).collect()
}

#[test]
fn every_subcommand_rejects_a_catalogue_of_bad_inputs() {
    let mut log = Vec::new();
    // good companions
    let a2 = file("a2.mtx", format!("{H}2 2 2\n2 1 1\n1 2 -1\n").as_bytes());
    let b2 = file("b2.mtx", format!("{H}2 1 1\n2 1 1\n").as_bytes());
    let q2 = file("q2.mtx", format!("{H}2 2 2\n1 1 1\n2 2 1\n").as_bytes());
    let c2 = file("c2.mtx", format!("{H}1 2 1\n1 1 1\n").as_bytes());
    // the Matrix Market catalogue, as the square matrix A of every matrix command
    let mm: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty file", b"".to_vec(), "empty"),
        ("garbage text", b"hello world\n".to_vec(), "line 1"),
        (
            "truncated (3 entries declared, 1 given)",
            format!("{H}3 3 3\n1 1 1\n").into_bytes(),
            "entries",
        ),
        (
            "complex field",
            b"%%MatrixMarket matrix coordinate complex general\n2 2 1\n1 1 1 0\n".to_vec(),
            "complex",
        ),
        (
            "pattern field",
            b"%%MatrixMarket matrix coordinate pattern general\n2 2 2\n1 1\n2 1\n".to_vec(),
            "pattern",
        ),
        (
            "array format",
            b"%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n".to_vec(),
            "array",
        ),
        (
            "row index out of range",
            format!("{H}3 3 1\n4 1 1.0\n").into_bytes(),
            "line 3: row index 4 outside 1..=3",
        ),
        (
            "column index 0 (1-based format)",
            format!("{H}3 3 1\n1 0 1.0\n").into_bytes(),
            "line 3: column index 0",
        ),
        (
            "duplicate entries",
            format!("{H}2 2 3\n1 1 1\n1 1 2\n2 1 1\n").into_bytes(),
            "",
        ),
        (
            "NaN entry",
            format!("{H}2 2 1\n1 1 nan\n").into_bytes(),
            "line 3: entry (1, 1) = 'nan' is not finite",
        ),
        (
            "+Inf entry",
            format!("{H}2 2 1\n1 1 inf\n").into_bytes(),
            "'inf' is not finite",
        ),
        (
            "-Inf entry",
            format!("{H}2 2 1\n1 1 -Infinity\n").into_bytes(),
            "'-Infinity' is not finite",
        ),
        (
            "0 x 0 matrix",
            format!("{H}0 0 0\n").into_bytes(),
            "0 x 0: empty",
        ),
        (
            "1 x 1 matrix",
            format!("{H}1 1 1\n1 1 2.0\n").into_bytes(),
            "",
        ),
        (
            "non-square 2 x 3",
            format!("{H}2 3 1\n1 1 1\n").into_bytes(),
            "2 x 3",
        ),
        (
            "declared 10^8 x 10^8, one entry",
            format!("{H}100000000 100000000 1\n1 1 1.0\n").into_bytes(),
            "100000000",
        ),
        (
            "declared 10^9 entries, one given",
            format!("{H}3 3 1000000000\n1 1 1\n").into_bytes(),
            "1000000000",
        ),
        (
            "not UTF-8",
            [format!("{H}2 2 1\n1 1 ").as_bytes(), &[0xff, 0xfe, b'\n']].concat(),
            "UTF-8",
        ),
    ];
    // legitimate inputs among them, per command
    let accepted = |cmd: &str, case: &str| -> Option<&'static str> {
        match (cmd, case) {
            (_, "duplicate entries") => Some("duplicates are summed (Matrix Market convention)"),
            ("structure", "pattern field") => {
                Some("the pattern is all a structural analysis needs")
            }
            (_, "array format") => Some("dense array files are valid Matrix Market"),
            ("structure" | "eig" | "charpoly", "1 x 1 matrix") => Some("a 1 x 1 system is valid"),
            _ => None,
        }
    };
    for (case, bytes, needle) in &mm {
        let a = file("case.mtx", bytes);
        let commands: Vec<(&str, Vec<String>)> = vec![
            ("structure", s(&["structure", &a])),
            ("eig", s(&["eig", &a])),
            ("charpoly", s(&["charpoly", &a])),
            (
                "controllability",
                s(&["controllability", "--a", &a, "--b", &b2]),
            ),
            ("care", s(&["care", "--a", &a, "--b", &b2])),
            ("lqr", s(&["lqr", "--a", &a, "--b", &b2])),
            ("modes", s(&["modes", &a, &q2])),
            ("reduce", s(&["reduce", "--a", &a, "--b", &b2, "--c", &c2])),
            ("norm", s(&["norm", "--a", &a, "--b", &b2, "--c", &c2])),
            (
                "freqresp",
                s(&["freqresp", "--a", &a, "--b", &b2, "--c", &c2]),
            ),
        ];
        for (cmd, args) in commands {
            let mut ok = accepted(cmd, case);
            // a valid 1 x 1 A with the 2-row B is a shape error
            if matches!(cmd, "controllability" | "care" | "lqr") && *case == "1 x 1 matrix" {
                ok = None;
            }
            let needle = match (cmd, *case) {
                // K = [[3, 0], [1, 0]] and the array [[1, 3], [2, 4]] are not symmetric; a 1 x 1
                // K does not match the 2 x 2 M
                ("modes", "duplicate entries" | "array format") => {
                    ok = None;
                    "not symmetric"
                }
                ("modes", "1 x 1 matrix") => "square of one order",
                // the summed [[3, 0], [1, 0]] and the array [[1, 3], [2, 4]] are not stable;
                // a 1 x 1 A does not match the 2-row B
                ("reduce" | "norm", "duplicate entries" | "array format") => {
                    ok = None;
                    "not stable"
                }
                ("reduce" | "norm" | "freqresp", "1 x 1 matrix") => "B: expected 1 x m",
                // the summed entry 1 + 2 = 3 leaves state 1 unreachable from B = e2
                ("care" | "lqr", "duplicate entries") => {
                    ok = None;
                    "eigenvalue 3"
                }
                _ if ok.is_none() && needle.is_empty() => "rows",
                _ => needle,
            };
            // eig of a rectangular or pattern file: errors of their own
            check(&mut log, cmd, case, args, needle, ok, None);
        }
    }
    // pairs and data of the control commands
    let b3 = file("b3.mtx", format!("{H}3 1 1\n1 1 1\n").as_bytes());
    let r_indef = file("r_indef.mtx", format!("{H}1 1 1\n1 1 -1\n").as_bytes());
    let q_bad = file("q_bad.mtx", format!("{H}3 3 1\n1 1 1\n").as_bytes());
    let a_unstab = file("a_unstab.mtx", format!("{H}2 2 1\n1 1 1\n").as_bytes());
    let b_unstab = file("b_unstab.mtx", format!("{H}2 1 1\n2 1 1\n").as_bytes());
    let x_out = dir().join("x_out.mtx");
    let xo = x_out.to_str().unwrap().to_string();
    let svg_out = dir().join("fr_out.svg");
    let so = svg_out.to_str().unwrap().to_string();
    for (cmd, case, args, needle, leaves) in [
        (
            "controllability",
            "B with 3 rows for a 2 x 2 A",
            s(&["controllability", "--a", &a2, "--b", &b3]),
            "rows",
            None,
        ),
        (
            "freqresp",
            "a pole of A on the grid (A = [[0, -1], [1, 0]], w = 1)",
            s(&[
                "freqresp", "--a", &a2, "--b", &b2, "--c", &c2, "--from", "1", "--to", "2",
                "--points", "2", "--svg", &so,
            ]),
            "eigenvalue of A",
            Some(svg_out.as_path()),
        ),
        (
            "freqresp",
            "an empty grid (--from 2 --to 1)",
            s(&[
                "freqresp", "--a", &a2, "--b", &b2, "--c", &c2, "--from", "2", "--to", "1",
            ]),
            "0 < from < to",
            None,
        ),
        (
            "norm",
            "A with eigenvalues on the imaginary axis",
            s(&["norm", "--a", &a2, "--b", &b2, "--c", &c2]),
            "not stable",
            None,
        ),
        (
            "care",
            "R not positive definite",
            s(&[
                "care", "--a", &a2, "--b", &b2, "--r", &r_indef, "--out", &xo,
            ]),
            "positive definite",
            Some(x_out.as_path()),
        ),
        (
            "care",
            "Q 3 x 3 for n = 2",
            s(&["care", "--a", &a2, "--b", &b2, "--q", &q_bad, "--out", &xo]),
            "3",
            Some(x_out.as_path()),
        ),
        (
            "care",
            "unstabilizable (A, B)",
            s(&[
                "care", "--a", &a_unstab, "--b", &b_unstab, "--q", &q2, "--out", &xo,
            ]),
            "stabiliz",
            Some(x_out.as_path()),
        ),
        (
            "lqr",
            "unstabilizable (A, B)",
            s(&["lqr", "--a", &a_unstab, "--b", &b_unstab]),
            "stabiliz",
            None,
        ),
        (
            "lqr",
            "negative alpha",
            s(&["lqr", "--a", &a2, "--b", &b2, "--alpha", "-1"]),
            "alpha",
            None,
        ),
    ] {
        check(&mut log, cmd, case, args, needle, None, leaves);
    }
    for (case, text, needle) in [
        ("empty poles file", "", "pole"),
        ("garbage poles file", "one two\n", "line 1"),
        ("NaN pole", "nan\n-1\n", "not finite"),
        ("three poles for n = 2", "-1\n-2\n-3\n", "3"),
        ("unpaired complex pole", "-1 1\n-2\n", "conjugate"),
    ] {
        let p = file("poles.txt", text.as_bytes());
        check(
            &mut log,
            "place",
            case,
            s(&["place", "--a", &a2, "--b", &b2, "--poles", &p]),
            needle,
            None,
            None,
        );
    }
    // scalar arguments
    for (cmd, case, args, needle) in [
        ("beam", "mode 0", s(&["beam", "--mode", "0"]), "mode"),
        ("beam", "mode -1", s(&["beam", "--mode", "-1"]), "-1"),
        (
            "solar",
            "NaN length",
            s(&[
                "solar",
                "--length",
                "nan",
                "--mode",
                "1",
                "--tip-deflection",
                "0.1",
                "--incidence",
                "30",
            ]),
            "length",
        ),
        (
            "solar",
            "reflectivity 2",
            s(&[
                "solar",
                "--length",
                "100",
                "--mode",
                "1",
                "--tip-deflection",
                "1",
                "--incidence",
                "30",
                "--reflectivity",
                "2",
            ]),
            "reflectivity",
        ),
        (
            "solar",
            "deflection beyond the length",
            s(&[
                "solar",
                "--length",
                "10",
                "--mode",
                "1",
                "--tip-deflection",
                "20",
                "--incidence",
                "30",
            ]),
            "deflection",
        ),
    ] {
        check(&mut log, cmd, case, args, needle, None, None);
    }
    // scenario and model files
    let csv_out = dir().join("out.csv");
    let co = csv_out.to_str().unwrap().to_string();
    let good_sim = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/eq4_26.toml"
    ))
    .unwrap();
    for (case, text, needle) in [
        ("empty scenario", String::new(), ""),
        (
            "unknown field",
            format!("{good_sim}\ncolour = 3\n"),
            "unknown field",
        ),
        ("not TOML", "[[[\n".to_string(), "line 1"),
    ] {
        let p = file("sim.toml", text.as_bytes());
        check(
            &mut log,
            "simulate",
            case,
            s(&["simulate", &p, "--csv", &co]),
            needle,
            None,
            Some(csv_out.as_path()),
        );
    }
    let cl_good = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/closed_loop/hoop_column.toml"
    ))
    .unwrap();
    for (case, text, needle) in [
        ("empty scenario", String::new(), "controller"),
        (
            "unknown field",
            cl_good.replace("q_weight", "q_wait"),
            "unknown field",
        ),
        (
            "retained 3 < 6 rigid modes",
            cl_good.replace("retained = 13", "retained = 3"),
            "rigid",
        ),
        (
            "retained 40 > 34 modes",
            cl_good.replace("retained = 13", "retained = 40"),
            "retained",
        ),
        (
            "negative duration",
            cl_good.replace("duration = 120.0", "duration = -1.0"),
            "duration",
        ),
        (
            "damping 1.5",
            cl_good.replace("damping = 0.005", "damping = 1.5"),
            "damping",
        ),
        (
            "actuator at a missing grid",
            cl_good.replace("\"128:2\"", "\"4242:2\""),
            "4242",
        ),
        (
            "impulse dof 7",
            cl_good.replace("1101:2\", value", "1101:7\", value"),
            "dof",
        ),
    ] {
        let p = file("cl.toml", text.as_bytes());
        check(
            &mut log,
            "closed-loop",
            case,
            s(&["closed-loop", &p, "--csv", &co]),
            needle,
            None,
            Some(csv_out.as_path()),
        );
    }
    let hc_out = dir().join("hc_out");
    let ho = hc_out.to_str().unwrap().to_string();
    for (case, text, needle) in [
        ("unknown field", "hoop_radus = 61.0\n", "unknown field"),
        (
            "ring outside the hoop",
            "ring_radii = [70.0, 36.6, 24.4, 12.2]\n",
            "ring_radii[0]",
        ),
        ("NaN focal length", "focal_length = nan\n", "focal_length"),
        ("mast upside down", "mast_top_z = -50.0\n", "mast_top_z"),
        (
            "zero mast stiffness",
            "[mast]\ne = 0.0\ng = 2e10\narea = 0.01\niy = 1e-3\niz = 1e-3\nj = 2e-3\n",
            "E",
        ),
    ] {
        let p = file("hc.toml", text.as_bytes());
        check(
            &mut log,
            "hoop-column",
            case,
            s(&["hoop-column", "--spec", &p, "--out", &ho]),
            needle,
            None,
            Some(hc_out.as_path()),
        );
    }
    check(
        &mut log,
        "hoop-column",
        "--modes 5",
        s(&["hoop-column", "--modes", "5"]),
        "13",
        None,
        None,
    );
    let pch_out = dir().join("out.pch");
    let po = pch_out.to_str().unwrap().to_string();
    for (case, text, needle) in [
        ("empty model", "", "nothing vibrates"),
        ("unknown field", "colour = 3\n", "unknown field"),
        ("frame to a missing node", "[[node]]\nid = 1\nxyz = [0.0, 0.0, 0.0]\n[[frame]]\nnodes = [1, 2]\nsection = \"x\"\norientation = [1.0, 0.0, 0.0]\n", "node 2"),
        ("NaN coordinate", "[[node]]\nid = 1\nxyz = [nan, 0.0, 0.0]\n", "not finite"),
    ] {
        let p = file("fe.toml", text.as_bytes());
        check(&mut log, "fe", case, s(&["fe", &p, "--pch", &po]), needle, None, Some(pch_out.as_path()));
    }
    // modal data files
    let masses = file("masses.csv", b"grid,mass,x,y,z\n1,1,0,0,0\n2,1,1,0,0\n");
    for (case, name, text, needle) in [
        ("empty punch file", "m.pch", "", "no real eigenvectors"),
        ("punch G record without -CONT-", "m.pch", "$EIGENVECTOR\n$REAL OUTPUT\n$EIGENVALUE =  1.0000000E+00  MODE =     1\n         1       G      1.000000E+00      0.000000E+00      0.000000E+00       8\n", "CONT"),
        ("garbage CSV", "m.csv", "this,is\nnot,modes\n", "grid"),
        ("Matrix Market without % grids:", "m.mtx", &format!("{H}6 1 1\n1 1 1\n"), "grid"),
    ] {
        let p = file(name, text.as_bytes());
        let (an, cn, cok) = if case.starts_with("Matrix Market") {
            (
                "frequencies",
                needle,
                Some("6 rows for 2 mass points: 3 translations a point, matched by order (documented)"),
            )
        } else {
            (needle, needle, None)
        };
        check(&mut log, "actuators", case, s(&["actuators", &p, "--actuator", "1:1"]), an, None, None);
        check(&mut log, "coupling", case, s(&["coupling", &p, "--masses", &masses]), cn, cok, None);
    }
    check(
        &mut log,
        "actuators",
        "actuator 1:9",
        s(&["actuators", &file("m1.pch", b""), "--actuator", "1:9"]),
        "dof",
        None,
        None,
    );
    check(
        &mut log,
        "coupling",
        "no --masses",
        s(&["coupling", &file("m2.pch", b"")]),
        "masses",
        None,
        None,
    );
    check(
        &mut log,
        "coupling",
        "masses with NaN",
        s(&[
            "coupling",
            &file("m3.pch", b""),
            "--masses",
            &file("bad_masses.csv", b"grid,mass,x,y,z\n1,nan,0,0,0\n"),
        ]),
        "",
        None,
        None,
    );
    check(
        &mut log,
        "reproduce",
        "--plots into a file",
        s(&["reproduce", "--plots", &a2]),
        "",
        None,
        None,
    );
    // the table
    let mut table = String::from("| command | bad input | outcome |\n|---|---|---|\n");
    for o in &log {
        writeln!(table, "| `{}` | {} | {} |", o.command, o.case, o.result).unwrap();
    }
    if let Ok(path) = std::env::var("FLEXSPACE_AUDIT_TABLE") {
        std::fs::write(path, &table).unwrap();
    }
    let failures = FAILURES.with(|f| f.borrow().clone());
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(log.len() > 150, "{} cases", log.len());
    let _ = std::fs::remove_dir_all(dir());
}
