//! The workbench's disk side, without the terminal: opening a model (and offering the recovery
//! file an earlier session left), carrying out the [`Effect`]s that touch the disk (save,
//! save-as, overwrite, reload, discard the recovery file), keeping the recovery file current,
//! and the guard that writes it when the session ends other than by the user's choice
//! ([`guard`]: a signal, a lost terminal, a panic). The terminal loop calls this; `render`
//! never does (it never writes).

use std::io;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use crate::model::{
    Expect, LoadedModel, SaveOutcome, load_for_edit, read_source, save, save_as_target, save_text,
};
use crate::model::{IoReason, LoadError};
use crate::tui::app::export::{Export, ExportError};
use crate::tui::app::{App, Effect, RecoveryOffer};
use crate::tui::recovery::{self, RecoveryError, RecoveryFile, Subject};

/// How a session ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Exit {
    /// The user quit.
    Quit,
    /// SIGHUP, SIGTERM, SIGINT or SIGQUIT (the number).
    Signal(i32),
    /// The terminal could not be read or written any more (the reason).
    TerminalLost(String),
    /// A bug: the program panicked (the message was printed by the panic hook).
    Panic,
}

/// What [`guard`] did about the unsaved edits.
#[derive(Debug, Clone, PartialEq)]
pub enum Kept {
    /// Nothing needed keeping (no unsaved edits).
    Nothing,
    /// Written to this recovery file.
    Written(PathBuf),
    /// Could not be written: why.
    Failed(RecoveryError),
}

/// The disk side of one workbench session.
///
/// Recovery files are per session: this session removes only the files it wrote and the one
/// whose edits it recovered, never another session's (`docs/method.md` has nothing on this;
/// `docs/workbench.md`, "The recovery file", says what a user sees).
pub struct Session {
    subject: Subject,
    /// The state directory recovery files fall back to.
    state_dir: Option<PathBuf>,
    recovery: RecoveryFile,
    /// Recovery files this session wrote: removed when its edits are saved, undone, or
    /// dropped by quitting without them.
    mine: Vec<PathBuf>,
    /// The recovery file offered at start and not answered yet.
    offered: Option<PathBuf>,
    /// The model's other recovery files, offered in turn after a discard.
    pending: Vec<recovery::Found>,
    /// The recovery file whose edits this session recovered: its edits are this session's
    /// now, so it goes with this session's own.
    adopted: Option<PathBuf>,
    /// The document revision the recovery file holds, and where it is.
    written: Option<(u64, PathBuf)>,
}

impl Session {
    /// A session on `subject`; recovery files fall back to `state_dir` (normally
    /// [`recovery::state_dir`]).
    pub fn new(subject: Subject, state_dir: Option<PathBuf>) -> Session {
        Session {
            recovery: RecoveryFile::of_in(&subject, state_dir.clone()),
            subject,
            state_dir,
            mine: Vec::new(),
            offered: None,
            pending: Vec::new(),
            adopted: None,
            written: None,
        }
    }

    /// Once the start's recovery question is answered by recovering, the offered file's
    /// edits are this session's.
    fn settle(&mut self, app: &App) {
        if self.offered.is_some() && app.recovery_offer().is_none() {
            self.adopted = self.offered.take();
        }
    }

    /// Remove this session's recovery files (what it wrote, what it recovered).
    fn drop_own(&mut self) {
        for p in std::mem::take(&mut self.mine) {
            if recovery::is_mine(&p) {
                let _ = self.recovery.remove_file(&p);
            }
        }
        if let Some(a) = self.adopted.take() {
            let _ = self.recovery.remove_file(&a);
        }
    }

    /// Whose edits this session's recovery file holds.
    pub fn subject(&self) -> &Subject {
        &self.subject
    }

    pub fn recovery(&self) -> &RecoveryFile {
        &self.recovery
    }

    /// Bring the recovery file up to date with the document: its unsaved edits, or no file
    /// when there are none. While the recovery question of a start is open nothing is
    /// written (that file is the earlier session's). Returns where the edits are.
    pub fn update_recovery(&mut self, app: &App) -> Kept {
        self.settle(app);
        if app.recovery_offer().is_some() {
            return Kept::Nothing;
        }
        if !app.modified() {
            self.drop_own();
            self.written = None;
            return Kept::Nothing;
        }
        // Up to date, unless the file is no longer the one this session wrote (another
        // workbench on the same model wrote over it).
        if let Some((revision, p)) = &self.written
            && *revision == app.revision()
            && recovery::is_mine(p)
        {
            return Kept::Written(p.clone());
        }
        let doc = app.document();
        if let Err(e) = doc.validate() {
            return Kept::Failed(RecoveryError::Invalid(e));
        }
        match self.recovery.write(&doc) {
            Ok(p) => {
                // This session's older files, and the one it recovered from, hold a part of
                // these edits: the new file has them all.
                for q in std::mem::take(&mut self.mine) {
                    if q != p && recovery::is_mine(&q) {
                        let _ = self.recovery.remove_file(&q);
                    }
                }
                if let Some(a) = self.adopted.take()
                    && a != p
                {
                    let _ = self.recovery.remove_file(&a);
                }
                self.mine.push(p.clone());
                self.written = Some((app.revision(), p.clone()));
                Kept::Written(p)
            }
            Err(e) => Kept::Failed(e),
        }
    }

    /// The user quit (after saving, or choosing to lose the edits), or the edits were saved or
    /// reloaded away: this session's recovery files go. Other sessions' stay.
    pub fn finish(&mut self, app: &App) {
        self.settle(app);
        self.drop_own();
    }

    /// Offer the next of the model's recovery files that can be used; false when none is left.
    fn offer_next(&mut self, app: &mut App) -> bool {
        while !self.pending.is_empty() {
            let found = self.pending.remove(0);
            match found.model {
                Ok(model) => {
                    let others = self
                        .pending
                        .iter()
                        .map(|f| (f.path.clone(), f.about.clone()))
                        .collect();
                    app.offer_recovery(RecoveryOffer {
                        file: found.path.clone(),
                        model,
                        about: found.about,
                        others,
                    });
                    self.offered = Some(found.path);
                    return true;
                }
                Err(e) => {
                    app.note_error(format!("ignored a recovery file that cannot be used: {e}"))
                }
            }
        }
        false
    }
}

/// Open the workbench on a model file, `-` (standard input), or the embedded example (`None`),
/// and offer the recovery file an earlier session left for it. `edit` also locates the text
/// for the patcher (the workbench); `render` passes false.
pub fn open(path: Option<&Path>, edit: bool) -> Result<(App, Session), LoadError> {
    open_in(path, edit, recovery::state_dir())
}

/// [`open`] with `state_dir` as the state directory for recovery files.
pub fn open_in(
    path: Option<&Path>,
    edit: bool,
    state_dir: Option<PathBuf>,
) -> Result<(App, Session), LoadError> {
    let (mut app, subject) = match path {
        None => (App::embedded(), Subject::Embedded),
        Some(p) => {
            let loaded = if edit {
                load_for_edit(p)?
            } else {
                let source = read_source(p)?;
                let model =
                    crate::model::Model::from_yaml_str(&source.text, &source.origin.name())?;
                LoadedModel { model, source }
            };
            let subject = if p.as_os_str() == "-" {
                Subject::Stdin
            } else {
                Subject::File(p.to_path_buf())
            };
            let name = match &subject {
                Subject::Stdin => crate::model::STDIN_NAME.to_string(),
                _ => p
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| p.display().to_string()),
            };
            (App::from_loaded(loaded, name), subject)
        }
    };
    let mut session = Session::new(subject, state_dir);
    session.pending = session.recovery.find_all();
    session.offer_next(&mut app);
    Ok((app, session))
}

/// Carry out an effect that touches the disk and report to the app; returns what is left to
/// do ([`Effect::Quit`] after "save, then quit"; [`Effect::None`] otherwise). `None` and `Quit`
/// come back as they are.
pub fn perform(app: &mut App, session: &mut Session, effect: Effect) -> Effect {
    session.settle(app);
    match effect {
        Effect::None | Effect::Quit => effect,
        Effect::Save(path) => {
            let id = app.identity().copied();
            let expect = match &id {
                Some(id) => Expect::Unchanged(id),
                // A document that came from no file (or whose file was never read).
                None => Expect::Overwrite,
            };
            save_to(app, session, path, expect)
        }
        Effect::SaveAs(text) => match save_as_target(&text) {
            Err(e) => {
                app.report_save_failed(e);
                Effect::None
            }
            Ok(t) if t.exists => {
                app.ask_overwrite(t.path);
                Effect::None
            }
            Ok(t) => save_to(app, session, t.path, Expect::New),
        },
        Effect::Overwrite(path) => save_to(app, session, path, Expect::Overwrite),
        Effect::Reload(path) => {
            match load_for_edit(&path) {
                Ok(loaded) => {
                    app.report_reloaded(loaded);
                    session.finish(app);
                    session.written = None;
                }
                Err(e) => app.report_save_failed(format!("cannot reload: {e}")),
            }
            Effect::None
        }
        Effect::DiscardRecovery => {
            // this file only: the model's other recovery files are other sessions'
            let r = match session.offered.take() {
                Some(p) => session.recovery.remove_file(&p),
                None => Ok(()),
            };
            let discarded = app.recovery_offer().map(|o| o.file.clone());
            if r.is_ok() && session.offer_next(app) {
                if let Some(f) = discarded {
                    app.note(format!(
                        "discarded the recovery file {}; the next one is offered",
                        f.display()
                    ));
                }
            } else {
                app.report_recovery_discarded(r);
            }
            Effect::None
        }
        Effect::Export(export) => {
            app.report_exported(write_export(&export));
            Effect::None
        }
    }
}

/// Write an export's files under the first names none of which exists, each atomically and
/// never over a file (one that appears meanwhile stops the export, with its name).
fn write_export(export: &Export) -> Result<Vec<PathBuf>, ExportError> {
    let dir = std::fs::canonicalize(&export.dir).map_err(|e| ExportError::Folder {
        dir: export.dir.clone(),
        reason: IoReason::of(&e),
    })?;
    let export = Export {
        dir,
        ..export.clone()
    };
    let paths = export.free_paths(|p| p.symlink_metadata().is_ok());
    for (path, file) in paths.iter().zip(&export.files) {
        match save(path, &file.text, Expect::New) {
            Ok(SaveOutcome::Saved(_)) => {}
            Ok(_) => {
                return Err(ExportError::Appeared(path.clone()));
            }
            Err(e) => return Err(ExportError::Save(e)),
        }
    }
    Ok(paths)
}

fn save_to(app: &mut App, session: &mut Session, path: PathBuf, expect: Expect) -> Effect {
    let doc = app.document();
    let text = match save_text(app.original(), app.saved_model(), &doc) {
        Ok(t) => t,
        Err(e) => {
            app.report_save_failed(e);
            return Effect::None;
        }
    };
    match save(&path, &text.text, expect) {
        Ok(SaveOutcome::Saved(saved)) => {
            let effect = app.report_saved(path.clone(), saved, text);
            // The edits are in the file now: this session's recovery file goes, and the
            // document's recovery file is the saved file's from now on.
            session.finish(app);
            session.written = None;
            let subject = Subject::File(path);
            if *session.subject() != subject {
                *session = Session::new(subject, session.state_dir.clone());
            }
            effect
        }
        Ok(SaveOutcome::ChangedOnDisk(c)) => {
            app.ask_changed_on_disk(&c);
            Effect::None
        }
        Ok(SaveOutcome::Exists(p)) => {
            app.ask_overwrite(p);
            Effect::None
        }
        Err(e) => {
            app.report_save_failed(e);
            Effect::None
        }
    }
}

/// Run a session's loop and keep its edits whatever happens: when the loop ends by a signal, a
/// lost terminal or a panic (caught here, after the panic hook has restored the terminal and
/// printed the message), the unsaved edits are written to the recovery file; when the user
/// quits, this session's recovery file is removed.
pub fn guard(
    app: &mut App,
    session: &mut Session,
    run: impl FnOnce(&mut App, &mut Session) -> io::Result<Exit>,
) -> (Exit, Kept) {
    let exit = match catch_unwind(AssertUnwindSafe(|| run(app, session))) {
        Ok(Ok(exit)) => exit,
        Ok(Err(e)) => Exit::TerminalLost(e.to_string()),
        Err(_) => Exit::Panic,
    };
    let kept = match exit {
        Exit::Quit => {
            session.finish(app);
            Kept::Nothing
        }
        _ => session.update_recovery(app),
    };
    (exit, kept)
}
