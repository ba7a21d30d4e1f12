//! The binary as a user meets it: batch replay, check, stdin, exit codes, messages.

use std::io::Write;
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_guideway"))
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("guideway-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run_script(dir: &std::path::Path, text: &str, extra: &[&str]) -> std::process::Output {
    let path = dir.join("s.gw");
    std::fs::write(&path, text).unwrap();
    bin()
        .args(extra)
        .arg("run")
        .arg(&path)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn a_script_runs_and_prints_name_value_unit_lines() {
    let d = tmpdir("ok");
    let out = run_script(
        &d,
        "signal S sine freq=5 Hz amplitude=2 mm duration=1 s dt=1 ms\nprint max abs S\n",
        &["--quiet"],
    );
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    // A sine of amplitude 2 mm sampled at its crest (t = 50 ms is a sample).
    assert_eq!(stdout.lines().next().unwrap(), "max abs S = 0.002 m");
    assert!(out.stderr.is_empty(), "--quiet must silence chatter");
}

#[test]
fn script_errors_exit_1_with_position_underline_and_hint() {
    let d = tmpdir("err");
    let out = run_script(&d, "# comment\ntrain T cars=5 \\\n  sped=430 km/h\n", &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("s.gw:3:3: error: unknown key 'sped' for train"),
        "{err}"
    );
    assert!(err.contains("\n    ^^^^\n"), "{err}");
    assert!(err.contains("did you mean 'speed'?"), "{err}");
}

#[test]
fn usage_errors_exit_2() {
    let out = bin().arg("--no-such-flag").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bin()
        .args(["run", "/nonexistent/file.gw"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn check_validates_without_writing() {
    let d = tmpdir("check");
    let path = d.join("c.gw");
    std::fs::write(&path, "signal S sine freq=5 Hz amplitude=1 mm\nplot S to \"out/p.svg\"\nexport csv \"out/c.csv\"\n").unwrap();
    let out = bin()
        .arg("check")
        .arg(&path)
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!d.join("out").exists(), "check must not write files");
    std::fs::write(&path, "signal S sine freq=5 km\n").unwrap();
    let out = bin().arg("check").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn stdin_is_a_script() {
    let mut child = bin()
        .args(["--quiet", "run", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"signal S step amplitude=3 N duration=1 s dt=0.1 s\nprint S at 0.95 s\n")
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8(out.stdout).unwrap().trim(),
        "S(0.95 s) = 3 N"
    );
}

#[test]
fn same_script_same_bytes() {
    let script = "signal N noise amplitude=1 m/s^2 duration=2 s dt=1 ms seed=7\nexport csv \"r.csv\"\nplot N to \"n.svg\"\n";
    let (a, b) = (tmpdir("det-a"), tmpdir("det-b"));
    assert!(run_script(&a, script, &["--quiet"]).status.success());
    assert!(run_script(&b, script, &["--quiet"]).status.success());
    for f in ["r.csv", "n.svg"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let csv = std::fs::read_to_string(a.join("r.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), "t [s],N [m/s^2]");
    assert_eq!(csv.lines().count(), 2002);
}
