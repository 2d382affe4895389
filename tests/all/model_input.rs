//! One input path for every model source: regular files and `-` only, a size cap, a nesting
//! and alias budget; every refusal is one line that names the source, and none takes long.

#![cfg(unix)]

use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;

use wingmodes::model::{
    FileKind, Layout, MAX_FILE_BYTES, deserialize_model, load_for_edit, save_text,
};
use wingmodes::model::{LoadError, LoadProblem, PreScanErrorKind};

/// Run `f` on another thread; fail if it has not finished after a generous time (a hang, not
/// a measurement).
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs))
        .expect("did not finish: it hangs")
}

#[track_caller]
fn one_line(e: &LoadError, origin: &str) -> String {
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    assert!(
        msg.starts_with(&format!("{origin}: ")),
        "names the source: {msg}"
    );
    assert!(msg.len() < 200, "short: {msg}");
    msg
}

#[test]
fn dev_zero_is_refused_unopened() {
    let e = within(30, || load_for_edit(Path::new("/dev/zero")).unwrap_err());
    assert_eq!(e.problem, LoadProblem::NotRegular(FileKind::CharDevice));
    let msg = one_line(&e, "/dev/zero");
    assert!(msg.contains("character device"), "{msg}");
}

#[test]
fn a_fifo_without_a_writer_does_not_block() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("wing.yaml");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    let f = fifo.clone();
    let e = within(30, move || load_for_edit(&f).unwrap_err());
    assert_eq!(e.problem, LoadProblem::NotRegular(FileKind::Fifo));
    let msg = one_line(&e, &fifo.display().to_string());
    assert!(msg.contains("FIFO"), "{msg}");
}

#[test]
fn directories_and_missing_files() {
    let dir = tempfile::tempdir().unwrap();
    let e = load_for_edit(dir.path()).unwrap_err();
    assert_eq!(e.problem, LoadProblem::NotRegular(FileKind::Directory));
    assert!(one_line(&e, &dir.path().display().to_string()).contains("is a directory"));
    let missing = dir.path().join("none.yaml");
    let e = load_for_edit(&missing).unwrap_err();
    assert!(one_line(&e, &missing.display().to_string()).contains("no such file"));
}

#[test]
fn a_file_over_the_cap_is_refused_by_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.yaml");
    let f = std::fs::File::create(&path).unwrap();
    f.set_len(MAX_FILE_BYTES as u64 + 1).unwrap(); // sparse: nothing is written
    let e = load_for_edit(&path).unwrap_err();
    assert!(matches!(e.problem, LoadProblem::TooLarge { .. }));
    let msg = one_line(&e, &path.display().to_string());
    assert!(msg.contains("16 MiB"), "{msg}");
}

#[test]
fn a_symlink_to_a_device_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("wing.yaml");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    let e = within(30, move || load_for_edit(&link).unwrap_err());
    assert_eq!(e.problem, LoadProblem::NotRegular(FileKind::CharDevice));
}

#[test]
fn a_hundred_thousand_deep_file_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("deep.yaml");
    let text = format!("name: {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    assert_eq!(text.len(), 200_007);
    std::fs::write(&path, &text).unwrap();
    let p = path.clone();
    let e = within(60, move || load_for_edit(&p).unwrap_err());
    let msg = one_line(&e, &path.display().to_string());
    assert!(
        matches!(e.problem, LoadProblem::PreScan(ref p) if p.kind == PreScanErrorKind::TooDeep { limit: 64 }),
        "{msg}"
    );
    assert!(
        msg.contains("line 1, column 70: nesting deeper than 64 levels"),
        "{msg}"
    );
    // Deep block nesting (`- - - …`) too.
    std::fs::write(&path, format!("{}x\n", "- ".repeat(100_000))).unwrap();
    let p = path.clone();
    let e = within(60, move || load_for_edit(&p).unwrap_err());
    assert!(one_line(&e, &path.display().to_string()).contains("nesting deeper"));
}

#[test]
fn billion_laughs_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lol.yaml");
    let mut text = String::from("a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n");
    let names = ["a", "b", "c", "d", "e", "f", "g", "h", "i", "j"];
    for w in names.windows(2) {
        let refs = vec![format!("*{}", w[0]); 10].join(", ");
        text.push_str(&format!("{}: &{} [{refs}]\n", w[1], w[1]));
    }
    text.push_str("name: *j\n");
    std::fs::write(&path, &text).unwrap();
    let p = path.clone();
    let e = within(60, move || load_for_edit(&p).unwrap_err());
    let msg = one_line(&e, &path.display().to_string());
    assert!(msg.contains("aliases stand for more than"), "{msg}");
}

#[test]
fn numbers_in_messages_are_short() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.yaml");
    // A validation message: x decreases, and the x is tiny (its full decimal form has 300
    // digits).
    std::fs::write(
        &path,
        "name: t\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 0.5, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1e-300, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n",
    )
    .unwrap();
    let e = load_for_edit(&path).unwrap_err();
    let msg = one_line(&e, &path.display().to_string());
    assert!(msg.contains("got 1e-300 after 0.5"), "{msg}");
    // A serde message about a huge number where a count is expected.
    std::fs::write(
        &path,
        "name: t\nsemispan: 1\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\nanalysis:\n  bending_modes: 1e300\n",
    )
    .unwrap();
    let e = load_for_edit(&path).unwrap_err();
    let msg = one_line(&e, &path.display().to_string());
    assert!(msg.contains("bending_modes"), "{msg}");
}

#[test]
fn not_utf8_names_the_place() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.yaml");
    std::fs::write(&path, b"name: t\nunits: caf\xe9\n").unwrap();
    let e = load_for_edit(&path).unwrap_err();
    assert_eq!(
        e.problem,
        LoadProblem::NotUtf8 {
            line: 2,
            column: 11
        }
    );
    one_line(&e, &path.display().to_string());
}

#[test]
fn shipped_models_load_with_their_identity() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/transport_wing.yaml");
    let loaded = load_for_edit(&path).unwrap();
    let meta = std::fs::metadata(&path).unwrap();
    let id = loaded.source.identity.unwrap();
    assert_eq!(id.len, meta.len());
    assert_eq!(id.modified, meta.modified().ok());
    assert_eq!(loaded.model, wingmodes::Model::load(&path).unwrap());
}

#[test]
fn a_hundred_thousand_station_model_loads() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.yaml");
    let n = 100_000;
    let mut text = String::from("name: big\nsemispan: 100.0\nstations:\n");
    for i in 0..n {
        let x = i as f64 / (n - 1) as f64;
        text.push_str(&format!(
            "  - {{ x: {x}, m: 0.0544, me: -0.94, Im: 193.9, EI: 4.58e10, GJ: 3.1e10 }}\n"
        ));
    }
    assert!(text.len() < MAX_FILE_BYTES);
    std::fs::write(&path, &text).unwrap();
    let m = load_for_edit(&path).unwrap().model;
    assert_eq!(m.stations.len(), n);
    // for editing, the text is located too, and a save's text is located for the next save
    let loaded = load_for_edit(&path).unwrap();
    assert_eq!(loaded.model, m);
    assert!(loaded.source.text.is_prepared());
    let mut new = m.clone();
    new.stations[7].gj = 1.0;
    let out = save_text(Some(&loaded.source.text), &m, &new).unwrap();
    assert_eq!(out.layout, Layout::Preserved);
    assert!(out.text.is_prepared());
    let mut newer = new.clone();
    newer.stations[8].gj = 2.0;
    let out2 = save_text(Some(&out.text), &new, &newer).unwrap();
    assert_eq!(out2.layout, Layout::Preserved);
    assert_eq!(deserialize_model(&out2.text, "t").unwrap(), newer);
}
