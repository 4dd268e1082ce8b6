//! The command line by convention: help on stdout with exit 0 for the tool and each command,
//! `--version`, exit codes 2 (bad input) and 1 (anything else), and a progress line only when
//! stderr is a terminal.

use std::process::{Command, Output};

fn cartonfold(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cartonfold")).args(args).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn help_and_version_print_to_stdout_and_exit_0() {
    for args in [&["--help"][..], &["-h"], &["help"]] {
        let o = cartonfold(args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        let text = stdout(&o);
        for command in ["presets", "preset", "import", "plan", "suggest", "bench"] {
            assert!(text.contains(&format!("  {command} ")), "{args:?} lists {command}:\n{text}");
        }
        assert!(text.contains("Exit codes: 0 done; 2 bad input"), "{text}");
    }
    let version = cartonfold(&["--version"]);
    assert_eq!(version.status.code(), Some(0));
    assert_eq!(stdout(&version).trim(), format!("cartonfold {}", cartonfold::VERSION));
    // Each command's help, both spellings, names its own options.
    let options: [(&str, &[&str]); 6] = [
        ("presets", &[]),
        ("preset", &["--cf2", "--dxf", "--fold", "--L <MM>"]),
        ("import", &["--thickness", "--unit", "--flip", "--options"]),
        (
            "plan",
            &[
                "--rank",
                "--top",
                "--budget",
                "--no-count",
                "--cell",
                "--gofa",
                "--rapid",
                "--pick",
                "--draft",
                "--thickness",
            ],
        ),
        ("suggest", &["--rank", "--top", "--cell", "--write-cell"]),
        ("bench", &["--quick"]),
    ];
    for (command, flags) in options {
        for args in [vec!["help", command], vec![command, "--help"]] {
            let o = cartonfold(&args);
            assert_eq!(o.status.code(), Some(0), "{args:?}");
            let text = stdout(&o);
            assert!(text.contains(&format!("Usage: cartonfold {command}")), "{args:?}:\n{text}");
            for flag in flags {
                assert!(text.contains(flag), "{args:?} documents {flag}:\n{text}");
            }
        }
    }
}

#[test]
fn bad_input_exits_2_and_other_failures_1() {
    for args in [
        &["plan", "preset:paper-tray", "--top", "x"][..],
        &["plan", "preset:no-such-box"],
        &["plan", "preset:paper-tray", "--colour", "red"],
        &["plan", "preset:paper-tray", "--thickness", "2"],
        &["plan", "no-such-file.json"],
        &["frobnicate"],
        &[],
    ] {
        let o = cartonfold(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!o.stderr.is_empty(), "{args:?} says why");
    }
    let dir = std::env::temp_dir().join("cartonfold-cli-no-such-dir").join("p.json");
    let o =
        cartonfold(&["plan", "preset:paper-tray", "--top", "1", "--gofa", dir.to_str().unwrap(), "--draft"]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Paper-tray's first row is not safe for the tool: without `--draft` nothing is written and the
/// refusal names the fold; with it the program is written with its warning block.
#[test]
fn an_unsafe_export_is_refused_without_draft() {
    let dir = std::env::temp_dir().join(format!("cartonfold-cli-draft-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rapid = dir.join("p.mod");
    // The tray's best-ranked sequence has folds that do not run as motions with the paper's cell.
    let args = ["plan", "preset:tray", "--top", "1", "--rapid", rapid.to_str().unwrap()];
    let o = cartonfold(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("--pick 1: order[") && err.contains("is not verified safe"), "{err}");
    assert!(!rapid.exists(), "nothing is written");
    let o = cartonfold(&[&args[..], &["--draft"]].concat());
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&rapid).unwrap();
    assert!(text.lines().nth(1).unwrap().contains("WARNING: NOT VERIFIED SAFE"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_plan_is_silent_on_stderr_that_is_not_a_terminal() {
    let o = cartonfold(&["plan", "preset:lidded-tray", "--top", "1"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stderr.is_empty(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout(&o).contains("\"format\":\"cartonfold/plan@1\""));
}

#[test]
fn a_long_plan_shows_its_progress_on_a_terminal() {
    // util-linux `script` gives the command a terminal; skipped where it is missing.
    let bin = env!("CARGO_BIN_EXE_cartonfold");
    let line = format!("{bin} plan preset:hex-box --top 1 --budget 30000000000 > /dev/null");
    let Ok(o) = Command::new("script").args(["-qec", &line, "/dev/null"]).output() else {
        println!("skipped: no `script` to give the plan a terminal");
        return;
    };
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("folded sets,") && text.contains("% of the budget"), "{text}");
    assert!(text.contains('\r'), "the line is rewritten in place");
}

/// `suggest` tries 36 base placements around a one-wall blank, lists them best first with the
/// executable folds of each listed sequence, and writes the best as a cell file that `plan --cell`
/// reads and with which the motion check finds the count the table gave.
#[test]
fn suggest_ranks_base_placements_and_writes_the_best_cell() {
    let dir = std::env::temp_dir().join(format!("cartonfold-suggest-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let carton = dir.join("wall.json");
    let spec = serde_json::json!({
        "format": "cartonfold/carton@1", "name": "one wall", "thickness": 2, "base": "B",
        "panels": [
            { "id": "B", "outline": [[0, 0], [300, 0], [300, 200], [0, 200]] },
            { "id": "W", "outline": [[0, -150], [300, -150], [300, 0], [0, 0]] }
        ],
        "creases": [{ "id": "1", "parent": "B", "child": "W", "line": [[300, 0], [0, 0]], "final": 90 }]
    });
    std::fs::write(&carton, spec.to_string()).unwrap();
    let cell = dir.join("best-cell.json");
    let o = cartonfold(&["suggest", carton.to_str().unwrap(), "--write-cell", cell.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = stdout(&o);
    let rows: Vec<&str> = text.lines().filter(|l| l.contains(" base ")).collect();
    assert_eq!(rows.len(), 36, "{text}");
    let counts: Vec<usize> =
        rows.iter().map(|r| r.split_whitespace().last().unwrap().parse().unwrap()).collect();
    assert!(counts.windows(2).all(|w| w[0] >= w[1]), "best first:\n{text}");
    assert_eq!(counts[0], 1, "some placement folds the wall:\n{text}");
    assert!(counts.contains(&0), "and some cannot:\n{text}");
    assert!(text.lines().last().unwrap().starts_with("best: "), "{text}");
    // The written cell plans, and with it the wall's fold is executable as a motion.
    let o = cartonfold(&["plan", carton.to_str().unwrap(), "--cell", cell.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let c = cartonfold::Carton::from_json(&spec.to_string()).unwrap();
    let cell: cartonfold::CellSpec = cartonfold::from_json(&std::fs::read_to_string(&cell).unwrap()).unwrap();
    let c = c.with_cell(cell).unwrap();
    let order = cartonfold::parse_order(&c, &["1".to_owned()]).unwrap();
    let m = cartonfold::sequence_motion(&c, &order).unwrap();
    assert_eq!((m.executable, m.folds), (1, 1), "{:?}", m.first_failure);
    std::fs::remove_dir_all(&dir).unwrap();
}
