//! The workbench's saves, through its keys and its disk side (`tui::session`) as the terminal
//! loop runs them: save-as asks before replacing a file, a change made elsewhere is detected
//! before a save and offered as overwrite / reload / cancel, saves go through symbolic links,
//! keep permissions, refuse read-only and special files, and change only the edited line of
//! every shipped model. Each of these lost or damaged work on main.

#![cfg(all(feature = "tui", unix))]

use std::fs;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use wingmodes::Model;
use wingmodes::tui::App;
use wingmodes::tui::app::InputMode;
use wingmodes::tui::session::{self, Session};

use crate::tui_common::{line_diff, message};

use crate::tui_common::press_session as press;

const MODEL: &str = "# my wing: comments are data too\nname: t   # the name\nsemispan: 1.0\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }   # root\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }   # tip\n";

/// The workbench on `path`, its recovery files kept in `state` (never the user's own).
fn open(path: &Path, state: &Path) -> (App, Session) {
    session::open_in(Some(path), true, Some(state.to_path_buf())).unwrap()
}

fn setup() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wing.yaml");
    fs::write(&path, MODEL).unwrap();
    let state = dir.path().join("state");
    (dir, path, state)
}

#[test]
fn s_keeps_comments_and_rewrites_only_the_edited_value() {
    let (_d, path, state) = setup();
    let (mut a, mut s) = open(&path, &state);
    // Root EI × 1.05, save.
    press(&mut a, &mut s, "lll+s");
    let text = fs::read_to_string(&path).unwrap();
    assert_eq!(
        line_diff(MODEL, &text),
        (
            vec!["  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }   # root".to_string()],
            vec!["  - { x: 0, m: 1, me: 0, Im: 1, EI: 1.05, GJ: 1 }   # root".to_string()]
        )
    );
    assert!(!a.modified());
    let m = message(&a);
    assert!(
        m.contains("saved to") && m.contains("1 value rewritten in place"),
        "{m}"
    );
    // The saved text is the original of the next save: a second edit changes one more line.
    press(&mut a, &mut s, "j+s");
    let text2 = fs::read_to_string(&path).unwrap();
    assert_eq!(line_diff(&text, &text2).1.len(), 1);
    assert!(text2.starts_with("# my wing"));
}

#[test]
fn save_as_over_an_existing_file_asks_first() {
    let (d, path, state) = setup();
    let other = d.path().join("other.yaml");
    fs::write(&other, "precious\n").unwrap();
    let (mut a, mut s) = open(&path, &state);
    press(&mut a, &mut s, "+w<C-u>");
    press(&mut a, &mut s, &format!("{}<Enter>", other.display()));
    assert!(
        matches!(a.mode(), InputMode::Overwrite { path } if *path == other),
        "{:?}",
        a.mode()
    );
    assert_eq!(fs::read_to_string(&other).unwrap(), "precious\n", "not yet");
    let q = wingmodes::tui::view::status::question(&a).unwrap();
    assert!(q.contains("exists") && q.contains("y replace it"), "{q}");
    // Only y replaces it; anything else but n/Esc does nothing.
    press(&mut a, &mut s, "qs<C-c>");
    assert!(matches!(a.mode(), InputMode::Overwrite { .. }));
    press(&mut a, &mut s, "n");
    assert!(matches!(a.mode(), InputMode::Normal));
    assert_eq!(fs::read_to_string(&other).unwrap(), "precious\n");
    assert!(a.modified());
    press(&mut a, &mut s, "w<C-u>");
    press(&mut a, &mut s, &format!("{}<Enter>y", other.display()));
    assert_eq!(Model::load(&other).unwrap(), a.document());
    assert_eq!(a.path(), Some(other.as_path()), "s now saves there");
    assert!(!a.modified());
    // The original file was not touched.
    assert_eq!(fs::read_to_string(&path).unwrap(), MODEL);
}

#[test]
fn save_as_to_a_new_file_keeps_the_comments_and_expands_tilde() {
    let (d, path, state) = setup();
    let (mut a, mut s) = open(&path, &state);
    let new = d.path().join("copy.yaml");
    press(&mut a, &mut s, "+w<C-u>");
    press(&mut a, &mut s, &format!("{}<Enter>", new.display()));
    let text = fs::read_to_string(&new).unwrap();
    assert!(
        text.starts_with("# my wing") && text.contains("# tip"),
        "{text}"
    );
    // `~` is the home directory (a folder that is not there, so nothing is written).
    let home = std::env::var("HOME").unwrap();
    press(
        &mut a,
        &mut s,
        "+w<C-u>~/no-such-folder-wingmodes/x.yaml<Enter>",
    );
    let m = message(&a);
    assert!(
        m.contains(&format!("{home}/no-such-folder-wingmodes")) && m.contains("does not exist"),
        "{m}"
    );
    assert!(a.modified(), "the edit is kept");
}

#[test]
fn a_change_made_elsewhere_is_detected_before_saving() {
    let (_d, path, state) = setup();
    let (mut a, mut s) = open(&path, &state);
    press(&mut a, &mut s, "+");
    let theirs = format!("{MODEL}# added by another program\n");
    fs::write(&path, &theirs).unwrap();
    press(&mut a, &mut s, "s");
    assert!(
        matches!(a.mode(), InputMode::ChangedOnDisk { .. }),
        "{:?}",
        a.mode()
    );
    let q = wingmodes::tui::view::status::question(&a).unwrap();
    assert!(
        q.contains("changed by another program")
            && q.contains("o overwrite")
            && q.contains("r reload")
            && q.contains("c Esc cancel"),
        "{q}"
    );
    assert_eq!(
        fs::read_to_string(&path).unwrap(),
        theirs,
        "not overwritten"
    );
    // Cancel: nothing written, the edits stay.
    press(&mut a, &mut s, "c");
    assert!(matches!(a.mode(), InputMode::Normal) && a.modified());
    assert_eq!(fs::read_to_string(&path).unwrap(), theirs);
    // Reload asks first; n keeps the edits.
    press(&mut a, &mut s, "sr");
    assert!(matches!(a.mode(), InputMode::ConfirmReload { .. }));
    press(&mut a, &mut s, "n");
    assert!(a.modified());
    // y reloads: their text, no edits.
    press(&mut a, &mut s, "sry");
    assert!(!a.modified());
    assert_eq!(a.model(), &Model::load(&path).unwrap());
    // A new edit after the reload saves over their version, keeping their comment.
    press(&mut a, &mut s, "+s");
    let text = fs::read_to_string(&path).unwrap();
    assert!(text.contains("# added by another program"), "{text}");
    assert!(!a.modified());
    // Overwrite: their change is lost, by the user's choice.
    press(&mut a, &mut s, "+");
    fs::write(&path, MODEL).unwrap();
    press(&mut a, &mut s, "so");
    assert!(!a.modified());
    assert_eq!(Model::load(&path).unwrap(), a.document());
    // Touching the file without changing it is not a change.
    let t = fs::read_to_string(&path).unwrap();
    press(&mut a, &mut s, "+");
    fs::write(&path, &t).unwrap();
    press(&mut a, &mut s, "s");
    assert!(matches!(a.mode(), InputMode::Normal) && !a.modified());
}

#[test]
fn a_deleted_file_is_reported_not_recreated_silently() {
    let (_d, path, state) = setup();
    let (mut a, mut s) = open(&path, &state);
    press(&mut a, &mut s, "+");
    fs::remove_file(&path).unwrap();
    press(&mut a, &mut s, "s");
    assert!(
        matches!(a.mode(), InputMode::ChangedOnDisk { what, .. } if what.contains("deleted")),
        "{:?}",
        a.mode()
    );
    press(&mut a, &mut s, "o");
    assert_eq!(Model::load(&path).unwrap(), a.document());
}

#[test]
fn a_symlinked_model_is_updated_through_the_link() {
    let (d, path, state) = setup();
    let link = d.path().join("link.yaml");
    std::os::unix::fs::symlink(&path, &link).unwrap();
    let (mut a, mut s) = open(&link, &state);
    press(&mut a, &mut s, "+s");
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(Model::load(&path).unwrap(), a.document(), "the target");
    assert!(
        message(&a).contains(&path.display().to_string()),
        "{}",
        message(&a)
    );
}

#[test]
fn permissions_are_kept() {
    let (_d, path, state) = setup();
    fs::set_permissions(&path, fs::Permissions::from_mode(0o640)).unwrap();
    let (mut a, mut s) = open(&path, &state);
    press(&mut a, &mut s, "+s");
    assert!(!a.modified());
    let mode = fs::metadata(&path).unwrap().permissions().mode() & 0o7777;
    assert_eq!(mode, 0o640, "{mode:o}");
}

#[test]
fn read_only_and_special_files_are_refused_and_save_as_remains() {
    let (d, path, state) = setup();
    fs::set_permissions(&path, fs::Permissions::from_mode(0o444)).unwrap();
    let (mut a, mut s) = open(&path, &state);
    press(&mut a, &mut s, "+s");
    let m = message(&a);
    assert!(m.contains("read-only") && m.contains("another name"), "{m}");
    assert!(a.modified(), "the edits stay");
    assert_eq!(fs::read_to_string(&path).unwrap(), MODEL);
    for target in ["/dev/null".to_string(), d.path().display().to_string()] {
        press(&mut a, &mut s, &format!("w<C-u>{target}<Enter>"));
        let m = message(&a);
        assert!(m.contains("not a regular file"), "{target}: {m}");
        assert!(a.modified());
    }
    let fifo = d.path().join("fifo");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    press(&mut a, &mut s, &format!("w<C-u>{}<Enter>", fifo.display()));
    assert!(message(&a).contains("FIFO"), "{}", message(&a));
    // Save-as to a writable name works.
    let ok = d.path().join("mine.yaml");
    press(&mut a, &mut s, &format!("w<C-u>{}<Enter>", ok.display()));
    assert!(!a.modified(), "{}", message(&a));
}

#[test]
fn on_every_shipped_model_one_edit_changes_one_line_and_an_insert_adds_one() {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut count = 0;
    for entry in fs::read_dir(models).unwrap() {
        let src = entry.unwrap().path();
        if src.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        count += 1;
        let original = fs::read_to_string(&src).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(src.file_name().unwrap());
        fs::write(&path, &original).unwrap();
        let (mut a, mut s) = open(&path, &dir.path().join("state"));
        let name = src.display();
        // One value: EI of the first station, × 1.05.
        press(&mut a, &mut s, "lll+s");
        let edited = fs::read_to_string(&path).unwrap();
        let (old, new) = line_diff(&original, &edited);
        assert_eq!((old.len(), new.len()), (1, 1), "{name}: {old:?} -> {new:?}");
        assert!(new[0].contains("EI:"), "{name}: {new:?}");
        // One station inserted after the first.
        press(&mut a, &mut s, "is");
        let inserted = fs::read_to_string(&path).unwrap();
        let (old, new) = line_diff(&edited, &inserted);
        assert_eq!((old.len(), new.len()), (0, 1), "{name}: {old:?} -> {new:?}");
        assert_eq!(
            inserted.lines().count(),
            original.lines().count() + 1,
            "{name}"
        );
        assert_eq!(Model::load(&path).unwrap(), a.document(), "{name}");
    }
    assert!(count >= 4);
}

#[test]
fn save_messages_say_what_was_written() {
    // Save-as of an unedited model onto a new file said "nothing changed; the file is as it
    // was"; an inserted station was counted as values rewritten.
    let (d, path, state) = setup();
    let (mut a, mut s) = open(&path, &state);
    let new = d.path().join("copy.yaml");
    press(&mut a, &mut s, &format!("w<C-u>{}<Enter>", new.display()));
    assert!(new.exists());
    let m = message(&a);
    assert!(m.contains("the model as it was loaded"), "{m}");
    press(&mut a, &mut s, "is");
    let m = message(&a);
    assert!(m.contains("1 entry inserted"), "{m}");
    assert!(!m.contains("values rewritten"), "{m}");
}

#[test]
fn the_first_point_mass_is_saved_as_one_entry_and_the_basis_follows() {
    // Adding a point mass to the Goland wing switched the model's default basis to enriched
    // while the session kept cantilever; the save pinned `basis: cantilever` and that insert
    // made the whole file rewritten, its comments lost. The session now follows the default
    // (a basis chosen with `e` stays) and the file gains exactly the new entry.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("goland.yaml");
    let original = fs::read_to_string(crate::common::model_path("goland_wing.yaml")).unwrap();
    fs::write(&path, &original).unwrap();
    let state = dir.path().join("state");
    let (mut a, mut s) = open(&path, &state);
    assert_eq!(a.analysis().basis.as_str(), "cantilever");
    press(&mut a, &mut s, "<Tab>i");
    assert_eq!(a.analysis().basis.as_str(), "enriched");
    press(&mut a, &mut s, "s");
    let m = message(&a);
    assert!(m.contains("the rest of the file kept"), "{m}");
    let saved = fs::read_to_string(&path).unwrap();
    let (gone, came) = line_diff(&original, &saved);
    assert!(gone.is_empty(), "{gone:?}");
    assert!(
        !came.is_empty() && came.iter().all(|l| !l.contains("basis")),
        "{came:?}"
    );
    assert_eq!(
        saved
            .lines()
            .filter(|l| l.trim_start().starts_with('#'))
            .count(),
        original
            .lines()
            .filter(|l| l.trim_start().starts_with('#'))
            .count()
    );
    // Undo takes the basis back with the mass.
    press(&mut a, &mut s, "u");
    assert_eq!(a.analysis().basis.as_str(), "cantilever");
    // A basis the user chose stays through an edit.
    press(&mut a, &mut s, "e");
    let chosen = a.analysis().basis;
    press(&mut a, &mut s, "i");
    assert_eq!(a.analysis().basis, chosen);
}

/// A copy of a shipped model in a temporary directory, opened in the workbench.
fn open_copy(name: &str) -> (tempfile::TempDir, PathBuf, String, App, Session) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    let original = fs::read_to_string(crate::common::model_path(name)).unwrap();
    fs::write(&path, &original).unwrap();
    let state = dir.path().join("state");
    let (a, s) = open(&path, &state);
    (dir, path, original, a, s)
}

#[test]
fn a_basis_chosen_with_e_is_saved_as_one_line_and_shown_as_a_change() {
    // `e` then `s` rewrote the whole file (its comments lost): the patcher had no
    // `analysis.basis`, so the patched text did not read back; and the recovery view's compare
    // called a basis-only difference "same model".
    let (_d, path, original, mut a, mut s) = open_copy("goland_wing.yaml");
    assert_eq!(a.analysis().basis.as_str(), "cantilever");
    press(&mut a, &mut s, "e");
    let diff: Vec<String> = wingmodes::model::changes(a.saved_model(), &a.document())
        .iter()
        .map(ToString::to_string)
        .collect();
    assert_eq!(diff, ["analysis.basis: inserted enriched"]);
    press(&mut a, &mut s, "s");
    let m = message(&a);
    assert!(m.contains("the rest of the file kept"), "{m}");
    let saved = fs::read_to_string(&path).unwrap();
    assert_eq!(
        line_diff(&original, &saved),
        (vec![], vec!["  basis: enriched".to_string()])
    );
    assert!(!a.modified());
}

#[test]
fn a_refused_edit_of_an_absent_aero_key_leaves_the_file_without_it() {
    // Refusing lift slope 0 on a file without `lift_slope` took the edit back by setting the
    // default, 2π, so the model gained the key and the next save added
    // `lift_slope: 6.283185307179586`.
    let (_d, path, original, mut a, mut s) = open_copy("goland_wing.yaml");
    let before = a.model().clone();
    press(&mut a, &mut s, "<Tab>jjjjjjjjjjj");
    assert_eq!(
        a.current_target(),
        Some(wingmodes::model::Field::Aero(
            wingmodes::model::AeroField::LiftSlope
        ))
    );
    press(&mut a, &mut s, "<Enter><C-u>0<Enter>");
    let m = message(&a);
    assert!(m.starts_with("refused"), "{m}");
    assert_eq!(a.model(), &before);
    assert!(!a.modified());
    // The next save of another edit changes that edit's line only.
    press(&mut a, &mut s, "kk<Enter><C-u>250<Enter>s");
    let saved = fs::read_to_string(&path).unwrap();
    assert_eq!(
        line_diff(&original, &saved),
        (
            vec!["  speed_max: 300".to_string()],
            vec!["  speed_max: 250".to_string()]
        )
    );
}
