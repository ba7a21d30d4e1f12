//! Session hygiene and meaningful results: invalid values refused on the line that
//! defines them (with the user's 1-based section numbers), results that could not mean
//! what they say refused, counts in words, sets deleted together, examples that do not
//! trip over the user's model, failed `source` saying it rolled back, quit and clear.

use guideway::lang::Diagnostic;
use guideway::session::{OutLine, Session};

fn run(s: &mut Session, text: &str) -> Result<Vec<String>, Diagnostic> {
    let mut lines = Vec::new();
    s.run_script(text, "t.gw", &mut |l| match l {
        OutLine::Result(r) | OutLine::Warning(r) | OutLine::Note(r) | OutLine::Info(r) => {
            lines.push(r.clone())
        }
    })?;
    Ok(lines)
}

fn err(text: &str) -> Diagnostic {
    run(&mut Session::new(), text).expect_err(text)
}

#[test]
fn invalid_values_are_refused_where_they_are_defined() {
    // (script, line of the error, column, words the message must have)
    let cases: &[(&str, usize, usize, &str)] = &[
        (
            "route R straight 10 m, transition sinusoid 0 m to radius=3300 m cant=12 deg",
            1,
            24,
            "section 2 (transition): length 0 m",
        ),
        (
            "route R straight 10 m, circular 0 m radius=300 m",
            1,
            24,
            "section 2 (circular)",
        ),
        (
            "preset sml\nset sml_straight[1] length=0 m",
            2,
            1,
            "section 1",
        ),
        ("preset sml\nset V f1=600 Hz f2=500 Hz", 2, 1, "f1 < f2"),
        ("preset sml\nset V e=0 GPa", 2, 9, "singular"),
        ("irregularity I lmin=100 m lmax=1 m", 1, 1, "lmin < lmax"),
        ("preset sml\nsolver tol=-1", 2, 12, "out of range"),
        (
            "preset sml\nset sml_straight[7] length=3 m",
            2,
            18,
            "1 section",
        ),
    ];
    for (text, line, col, words) in cases {
        let e = err(text);
        assert_eq!((e.line, e.col), (*line, *col), "{text}: {e}");
        assert!(e.message.contains(words), "{text}: {e}");
    }
}

#[test]
fn results_that_cannot_mean_what_they_say_are_refused() {
    let sig = "signal S sine amplitude=1 mm freq=2 Hz duration=1 s dt=1 ms\n";
    let e = err(&format!("{sig}expect max S min=3 mm max=1 mm"));
    assert!(e.message.contains("min is above max"), "{e}");
    let e = err(&format!("{sig}print max S from 0.8 s to 0.2 s"));
    assert!(e.message.contains("empty time window"), "{e}");
    let e = err(&format!("{sig}print max S from 0.1 s from 0.2 s"));
    assert!(e.message.contains("twice"), "{e}");
    let e = err("optimize curve speed=300 km/h deflection=0.255 rad pct0=10");
    assert!(e.message.contains("percentage"), "{e}");
    assert!(e.hint.unwrap().contains("1000 %"));
    let e = err("design table vs=pct0 values=4..16 step 2 speed=300 km/h deflection=0.255 rad");
    assert!(e.message.contains("percentage"), "{e}");
    // With the % sign both are accepted.
    run(
        &mut Session::new(),
        "design table vs=pct0 values=4..16 % step 2 speed=300 km/h deflection=0.255 rad",
    )
    .unwrap();
    // A rail probe off the modelled spans would record zeros: refused at the probe.
    let e = err("preset sml\nprobe rail.left.at(5000 m).uz");
    assert_eq!(e.line, 2);
    assert!(e.message.contains("off the spans"), "{e}");
    // A record interval longer than the run would keep one sample.
    let e = err("preset sml\nset T cars=1\nset V spans=1 start=20 m\nsolver record=100000\nrun");
    assert!(e.message.contains("record only the start"), "{e}");
}

#[test]
fn counts_and_ranges_read_as_a_user_writes_them() {
    let mut s = Session::new();
    let out = run(&mut s, "preset sml\nprobe car[1].az").unwrap();
    assert!(out.iter().any(|l| l == "1 probe"), "{out:?}");
    let out = run(&mut s, "probe car[1].ay").unwrap();
    assert!(out.iter().any(|l| l == "2 probes"), "{out:?}");
    let e = err("example 11");
    assert!(e.message.contains("1 to 10"), "{e}");
    let e = err("preset sml\nset T cars=1\nprobe pole[9999].gap\nsolver duration=0.01 s\nrun");
    assert!(e.message.contains("numbered 1 to"), "{e}");
    let e = err(
        "preset sml\nset T cars=1\nprobe magnet[999].lev.left.gap\nsolver duration=0.01 s\nrun",
    );
    assert!(e.message.contains("numbered 0 to 8"), "{e}");
}

#[test]
fn a_set_whose_references_are_internal_is_deleted_together() {
    let mut s = Session::new();
    run(&mut s, "preset sml").unwrap();
    let t = s.state.model.get("T").unwrap();
    let (vehicle, controller) = (t.word("vehicle").unwrap(), t.word("controller").unwrap());
    let e = run(&mut s, &format!("delete {vehicle}"))
        .map(|_| ())
        .unwrap_err();
    assert!(e.message.contains("is used by train T"), "{e}");
    // T is their only user: deleted together, the references are internal to the set.
    run(&mut s, &format!("delete {vehicle} T {controller}")).unwrap();
    for n in [vehicle.as_str(), "T", controller.as_str()] {
        assert!(s.state.model.get(n).is_none(), "{n} deleted");
    }
    assert!(err("preset sml\ndelete T T").message.contains("twice"));
}

#[test]
fn an_example_runs_on_its_own_model_and_says_it_replaced_yours() {
    let mut s = Session::new();
    // A probe the example's model does not have would break it if it ran on top.
    run(&mut s, "preset sml\nprobe pier[6].top.uz").unwrap();
    let out = run(&mut s, "example 4").unwrap();
    assert!(out.iter().any(|l| l.contains("replaced yours")), "{out:?}");
    assert!(s
        .state
        .model
        .probes
        .iter()
        .all(|p| p.channel != "pier[6].top.uz"));
}

#[test]
fn a_failed_source_says_the_session_was_rolled_back() {
    let dir = std::env::temp_dir().join(format!("gw_hygiene_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.gw");
    std::fs::write(&f, "preset sml\nset T speed=fast\n").unwrap();
    let mut s = Session::new();
    let e = run(&mut s, &format!("source \"{}\"", f.display())).unwrap_err();
    assert!(e.notes.iter().any(|n| n.contains("rolled back")), "{e}");
    assert!(s.state.model.objects.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn quit_ends_a_script_and_help_lists_quit_exit_and_clear() {
    let mut s = Session::new();
    let out = run(&mut s, "echo \"a\"\nquit\necho \"b\"").unwrap();
    assert_eq!(out, vec!["a".to_string()]);
    let help = run(&mut Session::new(), "help").unwrap();
    for c in ["quit", "exit", "clear"] {
        assert!(
            help.iter().any(|l| l.trim_start().starts_with(c)),
            "{c}: {help:?}"
        );
    }
}
