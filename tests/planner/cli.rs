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
        for command in ["presets", "preset", "import", "plan", "bench"] {
            assert!(text.contains(&format!("  {command} ")), "{args:?} lists {command}:\n{text}");
        }
        assert!(text.contains("Exit codes: 0 done; 2 bad input"), "{text}");
    }
    let version = cartonfold(&["--version"]);
    assert_eq!(version.status.code(), Some(0));
    assert_eq!(stdout(&version).trim(), format!("cartonfold {}", cartonfold::VERSION));
    // Each command's help, both spellings, names its own options.
    let options: [(&str, &[&str]); 5] = [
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
    let args = ["plan", "preset:paper-tray", "--top", "1", "--rapid", rapid.to_str().unwrap()];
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
