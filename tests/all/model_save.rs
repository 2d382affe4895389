//! Saving writes through the path the user opened, atomically: symlinks are followed (and stay
//! links), special files and read-only files are refused, permissions (and owner) are kept,
//! the temporary file cannot be hijacked, and a change made elsewhere is reported.

#![cfg(unix)]

use std::fs;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

use wingmodes::model::SaveError;
use wingmodes::model::{
    Expect, FileKind, SaveOutcome, expand_tilde, load_for_edit, save, save_as_target, save_text,
};

const MODEL: &str = "# my wing\nname: t\nsemispan: 1.0\nstations:\n  - { x: 0, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n  - { x: 1, m: 1, me: 0, Im: 1, EI: 1, GJ: 1 }\n";

fn setup() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("wing.yaml");
    fs::write(&path, MODEL).unwrap();
    (dir, path)
}

/// Load, change EI at the tip, and produce the text to save.
fn edited(path: &Path) -> (String, wingmodes::model::FileIdentity) {
    let loaded = load_for_edit(path).unwrap();
    let mut new = loaded.model.clone();
    new.stations[1].ei = 2.0;
    let text = save_text(Some(&loaded.source.text), &loaded.model, &new)
        .unwrap()
        .text
        .into_string();
    (text, loaded.source.identity.unwrap())
}

fn saved(outcome: SaveOutcome) -> wingmodes::model::Saved {
    match outcome {
        SaveOutcome::Saved(s) => s,
        other => panic!("not saved: {other:?}"),
    }
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_save_keeps_comments_and_leaves_no_temporary_file() {
    let (dir, path) = setup();
    let (text, id) = edited(&path);
    let s = saved(save(&path, &text, Expect::Unchanged(&id)).unwrap());
    assert_eq!(s.target, fs::canonicalize(&path).unwrap());
    let on_disk = fs::read_to_string(&path).unwrap();
    assert_eq!(
        on_disk,
        MODEL.replace(
            "{ x: 1, m: 1, me: 0, Im: 1, EI: 1,",
            "{ x: 1, m: 1, me: 0, Im: 1, EI: 2,"
        )
    );
    assert_eq!(names(dir.path()), ["wing.yaml"]);
    // the returned identity is what a later load sees
    assert_eq!(
        load_for_edit(&path).unwrap().source.identity.unwrap(),
        s.identity
    );
}

#[test]
fn a_symlinked_model_is_updated_through_the_link() {
    let (dir, real) = setup();
    let sub = dir.path().join("elsewhere");
    fs::create_dir(&sub).unwrap();
    let link = sub.join("link.yaml");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let (text, id) = edited(&link);
    let s = saved(save(&link, &text, Expect::Unchanged(&id)).unwrap());
    assert_eq!(s.target, fs::canonicalize(&real).unwrap());
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink(),
        "still a link"
    );
    assert_eq!(
        fs::read_to_string(&real).unwrap(),
        text,
        "the real file is updated"
    );
    assert_eq!(names(&sub), ["link.yaml"]);
    assert_eq!(names(dir.path()), ["elsewhere", "wing.yaml"]);
}

#[test]
fn permissions_are_kept() {
    for mode in [0o640, 0o600, 0o755, 0o604] {
        let (_dir, path) = setup();
        fs::set_permissions(&path, fs::Permissions::from_mode(mode)).unwrap();
        let (text, id) = edited(&path);
        saved(save(&path, &text, Expect::Unchanged(&id)).unwrap());
        let got = fs::metadata(&path).unwrap().permissions().mode() & 0o7777;
        assert_eq!(got, mode, "{mode:o} became {got:o}");
    }
}

#[test]
fn owner_and_group_are_kept_where_allowed() {
    // SAFETY: geteuid has no preconditions.
    if unsafe { libc::geteuid() } != 0 {
        return; // only root may give a file away
    }
    let (_dir, path) = setup();
    std::os::unix::fs::chown(&path, Some(1234), Some(4321)).unwrap();
    let (text, id) = edited(&path);
    saved(save(&path, &text, Expect::Unchanged(&id)).unwrap());
    let meta = fs::metadata(&path).unwrap();
    assert_eq!((meta.uid(), meta.gid()), (1234, 4321));
}

#[test]
fn a_read_only_file_is_refused() {
    let (dir, path) = setup();
    fs::set_permissions(&path, fs::Permissions::from_mode(0o444)).unwrap();
    let (text, id) = edited(&path);
    for expect in [Expect::Unchanged(&id), Expect::Overwrite] {
        let e = save(&path, &text, expect).unwrap_err();
        assert!(matches!(e, SaveError::ReadOnly { .. }), "{e}");
        let msg = e.to_string();
        assert!(msg.contains("read-only") && !msg.contains('\n'), "{msg}");
    }
    assert_eq!(fs::read_to_string(&path).unwrap(), MODEL, "untouched");
    assert_eq!(
        fs::metadata(&path).unwrap().permissions().mode() & 0o777,
        0o444
    );
    assert_eq!(names(dir.path()), ["wing.yaml"]);
}

#[test]
fn devices_fifos_and_directories_are_refused() {
    let e = save(Path::new("/dev/null"), MODEL, Expect::Overwrite).unwrap_err();
    assert!(
        matches!(
            e,
            SaveError::NotRegular {
                kind: FileKind::CharDevice,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(
        e.to_string(),
        "/dev/null: is a character device, not a regular file: save to another name"
    );
    assert!(
        fs::symlink_metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );

    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.yaml");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    let e = save(&fifo, MODEL, Expect::Overwrite).unwrap_err();
    assert!(
        matches!(
            e,
            SaveError::NotRegular {
                kind: FileKind::Fifo,
                ..
            }
        ),
        "{e}"
    );
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    // a link to a FIFO too
    let link = dir.path().join("link.yaml");
    std::os::unix::fs::symlink(&fifo, &link).unwrap();
    let e = save(&link, MODEL, Expect::Overwrite).unwrap_err();
    assert!(
        matches!(
            e,
            SaveError::NotRegular {
                kind: FileKind::Fifo,
                ..
            }
        ),
        "{e}"
    );

    let e = save(dir.path(), MODEL, Expect::Overwrite).unwrap_err();
    assert!(
        matches!(
            e,
            SaveError::NotRegular {
                kind: FileKind::Directory,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(names(dir.path()), ["fifo.yaml", "link.yaml"]);
}

#[test]
fn a_planted_symlink_at_a_temporary_name_is_never_followed() {
    let (dir, path) = setup();
    let victim = dir.path().join("victim.txt");
    fs::write(&victim, "precious\n").unwrap();
    fs::set_permissions(&victim, fs::Permissions::from_mode(0o600)).unwrap();
    // The old predictable name, and the same with a few other process ids.
    let pid = std::process::id();
    let mut planted = Vec::new();
    for p in [pid, pid + 1, pid.saturating_sub(1), 1, 0] {
        let name = dir.path().join(format!(".wing.yaml.{p}.tmp"));
        if !name.exists() {
            std::os::unix::fs::symlink(&victim, &name).unwrap();
            planted.push(name);
        }
    }
    let (text, _) = edited(&path);
    for _ in 0..5 {
        let id_now = load_for_edit(&path).unwrap().source.identity.unwrap();
        saved(save(&path, &text, Expect::Unchanged(&id_now)).unwrap());
    }
    assert_eq!(fs::read_to_string(&victim).unwrap(), "precious\n");
    assert_eq!(
        fs::metadata(&victim).unwrap().permissions().mode() & 0o777,
        0o600
    );
    for name in &planted {
        assert!(fs::symlink_metadata(name).unwrap().file_type().is_symlink());
    }
    assert_eq!(fs::read_to_string(&path).unwrap(), text);
    // exactly the model, the victim and the planted links: no temporary file is left
    assert_eq!(names(dir.path()).len(), 2 + planted.len());
}

#[test]
fn a_change_made_elsewhere_is_reported() {
    let (dir, path) = setup();
    let (text, id) = edited(&path);
    // another program edits the file after it was loaded
    let theirs = MODEL.replace("name: t", "name: theirs");
    fs::write(&path, &theirs).unwrap();
    match save(&path, &text, Expect::Unchanged(&id)).unwrap() {
        SaveOutcome::ChangedOnDisk(c) => {
            assert_eq!(c.expected, id);
            assert_eq!(c.now.unwrap().len, theirs.len() as u64);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        fs::read_to_string(&path).unwrap(),
        theirs,
        "not overwritten"
    );
    // the same size, different bytes: found by the hash
    let same_size = MODEL.replace("name: t", "name: u");
    fs::write(&path, &same_size).unwrap();
    assert!(matches!(
        save(&path, &text, Expect::Unchanged(&id)).unwrap(),
        SaveOutcome::ChangedOnDisk(_)
    ));
    // the user chooses to overwrite
    saved(save(&path, &text, Expect::Overwrite).unwrap());
    assert_eq!(fs::read_to_string(&path).unwrap(), text);
    // rewritten elsewhere with the very same bytes: nothing would be lost, so it saves
    let (text2, id2) = edited(&path);
    fs::write(&path, fs::read(&path).unwrap()).unwrap();
    saved(save(&path, &text2, Expect::Unchanged(&id2)).unwrap());
    // deleted elsewhere
    let id3 = load_for_edit(&path).unwrap().source.identity.unwrap();
    fs::remove_file(&path).unwrap();
    match save(&path, &text, Expect::Unchanged(&id3)).unwrap() {
        SaveOutcome::ChangedOnDisk(c) => assert!(c.now.is_none()),
        other => panic!("{other:?}"),
    }
    assert!(!path.exists());
    assert!(names(dir.path()).is_empty());
}

#[test]
fn save_as_onto_an_existing_file_is_reported_as_existing() {
    let (dir, path) = setup();
    let input = path.to_str().unwrap();
    let t = save_as_target(input).unwrap();
    assert!(t.exists);
    assert_eq!(t.path, path);
    // saving as new refuses to replace it
    assert_eq!(
        save(&path, "name: other\n", Expect::New).unwrap(),
        SaveOutcome::Exists(path.clone())
    );
    assert_eq!(fs::read_to_string(&path).unwrap(), MODEL);
    // a new name
    let fresh = dir.path().join("copy.yaml");
    let t = save_as_target(fresh.to_str().unwrap()).unwrap();
    assert!(!t.exists);
    saved(save(&t.path, MODEL, Expect::New).unwrap());
    // with the permissions a new file gets from the umask
    let reference = dir.path().join("reference");
    fs::File::create(&reference).unwrap();
    assert_eq!(
        fs::metadata(&fresh).unwrap().permissions().mode(),
        fs::metadata(&reference).unwrap().permissions().mode()
    );
    assert_eq!(fs::read_to_string(&fresh).unwrap(), MODEL);
    // refused destinations
    assert!(matches!(
        save_as_target(dir.path().to_str().unwrap()),
        Err(SaveError::NotRegular {
            kind: FileKind::Directory,
            ..
        })
    ));
    assert!(matches!(
        save_as_target("/dev/null"),
        Err(SaveError::NotRegular { .. })
    ));
    let missing = dir.path().join("no/such/dir/w.yaml");
    assert!(matches!(
        save_as_target(missing.to_str().unwrap()),
        Err(SaveError::NoDirectory { .. })
    ));
    let dangling = dir.path().join("dangling.yaml");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
    let e = save_as_target(dangling.to_str().unwrap()).unwrap_err();
    assert!(matches!(e, SaveError::DanglingSymlink { .. }), "{e}");
}

#[test]
fn tilde_expands_from_home() {
    let Some(home) = std::env::var_os("HOME").filter(|h| !h.is_empty()) else {
        return;
    };
    let home = PathBuf::from(home);
    assert_eq!(expand_tilde("~").unwrap(), home);
    assert_eq!(expand_tilde("~/").unwrap(), home);
    assert_eq!(expand_tilde("~/x.yaml").unwrap(), home.join("x.yaml"));
    assert_eq!(expand_tilde("~/a/b.yaml").unwrap(), home.join("a/b.yaml"));
    assert_eq!(expand_tilde("a/~/b").unwrap(), PathBuf::from("a/~/b"));
    assert_eq!(expand_tilde("/abs/x").unwrap(), PathBuf::from("/abs/x"));
    let e = expand_tilde("~bob/x.yaml").unwrap_err();
    assert!(matches!(e, SaveError::TildeUser { .. }), "{e}");
    let t = save_as_target("~/surely-not-here-wingmodes.yaml").unwrap();
    assert_eq!(t.path, home.join("surely-not-here-wingmodes.yaml"));
}

#[test]
fn a_failed_save_leaves_the_old_file() {
    let (dir, path) = setup();
    // a directory that cannot be written: the temporary file cannot be created
    // SAFETY: geteuid has no preconditions.
    if unsafe { libc::geteuid() } == 0 {
        return; // root writes anywhere
    }
    fs::set_permissions(dir.path(), fs::Permissions::from_mode(0o555)).unwrap();
    let e = save(&path, "name: x\n", Expect::Overwrite).unwrap_err();
    fs::set_permissions(dir.path(), fs::Permissions::from_mode(0o755)).unwrap();
    assert!(matches!(e, SaveError::Io { .. }), "{e}");
    assert_eq!(fs::read_to_string(&path).unwrap(), MODEL);
}
