//! End to end in a real pseudo-terminal: the binary opens the workbench, shows the paper's
//! 8.649 Hz, takes an edit, saves, quits, and leaves the terminal as it found it; a SIGHUP (what
//! an SSH drop sends) after an unsaved edit restores the terminal and keeps the edit in a
//! recovery file that the next session offers; a 10,000-character bracketed paste and a burst of
//! 3,000 typed keys are taken at once.

#![cfg(all(feature = "tui", unix))]

use std::fs::File;
use std::io::{Read, Write};
use std::os::fd::{FromRawFd, OwnedFd};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};
use std::time::{Duration, Instant};

struct Session {
    parser: vt100::Parser,
    rx: mpsc::Receiver<Vec<u8>>,
    writer: File,
    child: Child,
    /// The terminal's own side, kept open to read its modes after the child exits.
    slave: OwnedFd,
    /// Tells the reader thread to close its end of the terminal.
    stop: Arc<AtomicBool>,
    reader: Option<std::thread::JoinHandle<()>>,
}

impl Session {
    /// The workbench on `model` in a 40 × 120 pseudo-terminal, its state directory `state`.
    fn start(model: &Path, state: &Path) -> Session {
        let (master, slave) = open_pty(40, 120);
        let mut cmd = Command::new(binary());
        cmd.arg(model);
        cmd.env("TERM", "xterm-256color");
        cmd.env("NO_COLOR", "1");
        cmd.env("XDG_STATE_HOME", state);
        let child = spawn_on(cmd, &slave);
        let writer = File::from(master.try_clone().unwrap());
        let mut reader = File::from(master);
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let stopped = stop.clone();
        let reader = std::thread::spawn(move || {
            use std::os::fd::AsRawFd;
            let mut buf = [0u8; 8192];
            while !stopped.load(Ordering::Relaxed) {
                let mut p = libc::pollfd {
                    fd: reader.as_raw_fd(),
                    events: libc::POLLIN,
                    revents: 0,
                };
                // SAFETY: one valid pollfd, a 50 ms timeout.
                if unsafe { libc::poll(&mut p, 1, 50) } <= 0 {
                    continue;
                }
                // Once the child has exited, reading fails (EIO).
                match reader.read(&mut buf) {
                    Ok(n) if n > 0 && tx.send(buf[..n].to_vec()).is_ok() => {}
                    _ => break,
                }
            }
        });
        Session {
            parser: vt100::Parser::new(40, 120, 0),
            rx,
            writer,
            child,
            slave,
            stop,
            reader: Some(reader),
        }
    }

    /// Close every descriptor of the terminal's master side, as sshd does when the
    /// connection drops: the kernel hangs the terminal up (SIGHUP, and reads fail).
    fn hang_up(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(r) = self.reader.take() {
            r.join().unwrap();
        }
        let null = File::open("/dev/null").unwrap();
        // Replace the writer by something harmless, closing the last master descriptor.
        self.writer = null;
    }

    /// Wait for the child to exit (feeding its last output to the screen model).
    fn wait_exit(&mut self) -> std::process::ExitStatus {
        let deadline = Instant::now() + Duration::from_secs(30);
        let status = loop {
            if let Some(st) = self.child.try_wait().unwrap() {
                break st;
            }
            assert!(Instant::now() < deadline, "the workbench did not exit");
            if let Ok(bytes) = self.rx.recv_timeout(Duration::from_millis(100)) {
                self.parser.process(&bytes);
            }
        };
        while let Ok(bytes) = self.rx.recv_timeout(Duration::from_millis(300)) {
            self.parser.process(&bytes);
        }
        status
    }

    /// The terminal is as the workbench found it: main screen, cursor shown, not raw.
    #[track_caller]
    fn assert_restored(&self) {
        let sc = self.parser.screen();
        assert!(!sc.alternate_screen(), "the alternate screen was left");
        assert!(!sc.hide_cursor(), "the cursor is visible again");
        assert!(!sc.bracketed_paste(), "bracketed paste is off again");
        let t = termios(&self.slave);
        assert!(
            t.c_lflag & libc::ICANON != 0 && t.c_lflag & libc::ECHO != 0,
            "raw mode is off (lflag {:o})",
            t.c_lflag
        );
    }

    /// Feed output to the screen model until `pred` holds (or fail after a timeout).
    fn wait_for(&mut self, what: &str, pred: impl Fn(&vt100::Screen) -> bool) {
        let deadline = Instant::now() + Duration::from_secs(30);
        while !pred(self.parser.screen()) {
            let left = deadline.saturating_duration_since(Instant::now());
            assert!(
                !left.is_zero(),
                "timed out waiting for {what}; screen:\n{}",
                self.parser.screen().contents()
            );
            if let Ok(bytes) = self.rx.recv_timeout(left.min(Duration::from_millis(200))) {
                self.parser.process(&bytes);
            }
        }
    }

    fn send(&mut self, bytes: &[u8]) {
        self.writer.write_all(bytes).unwrap();
        self.writer.flush().unwrap();
    }
}

impl Drop for Session {
    /// A failed test leaves no workbench behind.
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A pseudo-terminal pair `(master, slave)` of `rows × cols`.
fn open_pty(rows: u16, cols: u16) -> (OwnedFd, OwnedFd) {
    let (mut master, mut slave) = (-1, -1);
    let size = libc::winsize {
        ws_row: rows,
        ws_col: cols,
        ws_xpixel: 0,
        ws_ypixel: 0,
    };
    // SAFETY: openpty writes two descriptors into the provided ints; name and termios may be
    // null, and the winsize pointer is valid for the duration of the call.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            &size,
        )
    };
    assert_eq!(rc, 0, "openpty: {}", std::io::Error::last_os_error());
    // Not inherited by the child: only the slave copies given to it as its standard streams
    // are (a master in the child would keep the terminal up when the test closes its own).
    for fd in [master, slave] {
        // SAFETY: fcntl on descriptors this function just opened.
        assert_eq!(
            unsafe { libc::fcntl(fd, libc::F_SETFD, libc::FD_CLOEXEC) },
            0
        );
    }
    // SAFETY: both descriptors were just opened by openpty and are owned by nobody else.
    unsafe { (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave)) }
}

/// The binary under test: this build's, or `WINGMODES_TEST_BIN` (to show that a test fails on
/// an older build).
fn binary() -> std::path::PathBuf {
    std::env::var_os("WINGMODES_TEST_BIN")
        .map(Into::into)
        .unwrap_or_else(|| env!("CARGO_BIN_EXE_wingmodes").into())
}

fn termios(fd: &OwnedFd) -> libc::termios {
    use std::os::fd::AsRawFd;
    // SAFETY: tcgetattr fills the zeroed termios it is given; the descriptor is open.
    let mut t: libc::termios = unsafe { std::mem::zeroed() };
    assert_eq!(unsafe { libc::tcgetattr(fd.as_raw_fd(), &mut t) }, 0);
    t
}

/// Start `cmd` with the slave side as its controlling terminal and standard streams.
fn spawn_on(mut cmd: Command, slave: &OwnedFd) -> Child {
    let stdio = || Stdio::from(slave.try_clone().unwrap());
    cmd.stdin(stdio()).stdout(stdio()).stderr(stdio());
    // SAFETY: between fork and exec only async-signal-safe calls are made (setsid, ioctl).
    unsafe {
        cmd.pre_exec(|| {
            if libc::setsid() == -1 || libc::ioctl(0, libc::TIOCSCTTY, 0) == -1 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    cmd.spawn().unwrap()
}

fn model_file(dir: &Path) -> std::path::PathBuf {
    let path = dir.join("wing.yaml");
    std::fs::write(&path, wingmodes::model::EMBEDDED_EXAMPLE).unwrap();
    path
}

/// Root EI to 1.2e10 through the edit prompt.
fn edit_root_ei(s: &mut Session) {
    s.send(b"lll\r");
    s.wait_for("the edit prompt", |sc| {
        sc.contents().contains("edit stations[0].EI")
    });
    s.send(&[0x15]); // Ctrl-u: clear the field
    s.send(b"1.2e10\r");
    s.wait_for("the modified marker", |sc| {
        sc.contents().contains("[+] modified")
    });
}

#[test]
fn edit_save_quit_in_a_real_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let path = model_file(dir.path());
    let mut s = Session::start(&path, &dir.path().join("state"));
    s.wait_for("the paper's first frequency", |sc| {
        sc.contents().contains("8.649")
    });
    assert!(
        s.parser.screen().alternate_screen(),
        "the workbench uses the alternate screen"
    );
    assert!(s.parser.screen().bracketed_paste(), "bracketed paste is on");
    edit_root_ei(&mut s);
    s.send(b"s");
    s.wait_for("the save message", |sc| sc.contents().contains("saved to"));
    s.send(b"q");
    let status = s.wait_exit();
    assert!(status.success(), "exit status {status:?}");
    s.assert_restored();
    let saved = wingmodes::Model::load(&path).unwrap();
    assert_eq!(saved.stations[0].ei, 1.2e10);
    assert_eq!(saved.stations[1].ei, 8.0e9);
    // The comments of the file are still there.
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("# The airplane of NACA TN 1747"));
}

#[test]
fn sighup_restores_the_terminal_and_keeps_the_edit_for_the_next_session() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let state = dir.path().join("state");
    let path = model_file(dir.path());
    let mut s = Session::start(&path, &state);
    s.wait_for("the workbench", |sc| sc.contents().contains("8.649"));
    edit_root_ei(&mut s);
    // What an SSH drop sends, before any recovery write could have happened.
    // SAFETY: kill with a valid pid and signal.
    assert_eq!(unsafe { libc::kill(s.child.id() as i32, libc::SIGHUP) }, 0);
    let status = s.wait_exit();
    assert_eq!(status.code(), Some(128 + libc::SIGHUP), "{status:?}");
    assert_eq!(status.signal(), None);
    s.assert_restored();
    let recovery = dir.path().join(".wing.yaml.wingmodes-recovery");
    let kept = wingmodes::Model::load(&recovery).unwrap();
    assert_eq!(kept.stations[0].ei, 1.2e10);
    assert_eq!(
        wingmodes::Model::load(&path).unwrap().stations[0].ei,
        8.0e9,
        "the model file itself is untouched"
    );

    // The next session offers it; r brings the edit back; s saves it; the file goes.
    let mut s = Session::start(&path, &state);
    s.wait_for("the recovery question", |sc| {
        sc.contents().contains("Recovery file found") && sc.contents().contains("1 change")
    });
    s.send(b"c");
    s.wait_for("the comparison", |sc| {
        sc.contents().contains("stations[0].EI: 8e9 -> 1.2e10")
    });
    s.send(b"x");
    s.wait_for("the question again", |sc| {
        sc.contents().contains("Recovery file found")
    });
    s.send(b"r");
    s.wait_for("the recovered edit", |sc| {
        sc.contents().contains("recovered the unsaved edits")
            && sc.contents().contains("[+] modified")
    });
    s.send(b"s");
    s.wait_for("the save", |sc| sc.contents().contains("saved to"));
    s.send(b"q");
    assert!(s.wait_exit().success());
    s.assert_restored();
    assert_eq!(
        wingmodes::Model::load(&path).unwrap().stations[0].ei,
        1.2e10
    );
    assert!(
        !recovery.exists(),
        "a saved session removes its recovery file"
    );
}

#[test]
fn a_dropped_connection_keeps_the_edit() {
    // The terminal itself goes away (its master side closed, as sshd does on a drop): the
    // kernel sends SIGHUP and reads fail.
    let dir = tempfile::tempdir().unwrap();
    let path = model_file(dir.path());
    let mut s = Session::start(&path, &dir.path().join("state"));
    s.wait_for("the workbench", |sc| sc.contents().contains("8.649"));
    edit_root_ei(&mut s);
    s.hang_up();
    let deadline = Instant::now() + Duration::from_secs(30);
    let status = loop {
        if let Some(st) = s.child.try_wait().unwrap() {
            break st;
        }
        assert!(Instant::now() < deadline, "the workbench did not exit");
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(!status.success(), "{status:?}");
    let recovery = dir.path().join(".wing.yaml.wingmodes-recovery");
    assert_eq!(
        wingmodes::Model::load(&recovery).unwrap().stations[0].ei,
        1.2e10
    );
}

#[test]
fn a_10000_character_paste_is_taken_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let path = model_file(dir.path());
    let mut s = Session::start(&path, &dir.path().join("state"));
    s.wait_for("the workbench", |sc| sc.contents().contains("8.649"));
    s.send(b"lll\r");
    s.wait_for("the edit prompt", |sc| {
        sc.contents().contains("edit stations[0].EI")
    });
    s.send(&[0x15]);
    // 1.2e10 written with 9,988 more zeros after the point, pasted, and Enter: one write.
    let value = format!("12000000000.{}", "0".repeat(9988));
    assert_eq!(value.len(), 10_000);
    let mut bytes = b"\x1b[200~".to_vec();
    bytes.extend_from_slice(value.as_bytes());
    bytes.extend_from_slice(b"\x1b[201~\r");
    s.send(&bytes);
    // No other key is sent: the paste and its Enter must both be taken.
    s.wait_for("the pasted value accepted", |sc| {
        sc.contents().contains("stations[0].EI = 1.2e10")
    });
    s.send(b"qy");
    assert!(s.wait_exit().success());
    s.assert_restored();
}

#[test]
fn a_burst_of_3000_typed_keys_is_taken_at_once() {
    // A paste in a terminal without bracketed paste arrives as key presses. On main the
    // reader took 1 KB and left the rest in the terminal until the next key press.
    let dir = tempfile::tempdir().unwrap();
    let path = model_file(dir.path());
    let mut s = Session::start(&path, &dir.path().join("state"));
    s.wait_for("the workbench", |sc| sc.contents().contains("8.649"));
    s.send(b"w");
    s.wait_for("the save-as prompt", |sc| {
        sc.contents().contains("save as:")
    });
    s.send(&[0x15]);
    let mut keys = vec![b'a'; 3000];
    keys.extend_from_slice(b"xyz");
    s.send(&keys);
    s.wait_for("every key in the prompt", |sc| {
        sc.contents().contains("aaaxyz")
    });
    s.send(b"\x1b");
    s.wait_for("the prompt closed", |sc| {
        !sc.contents().contains("save as:")
    });
    s.send(b"q");
    assert!(s.wait_exit().success());
    s.assert_restored();
}

/// User and system CPU time of a process, in clock ticks (Linux `/proc`).
fn cpu_ticks(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let after = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = after.split_whitespace().collect();
    // Fields 14 and 15 of stat(5); `after` starts at field 3.
    Some(f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?)
}

#[test]
fn edits_reach_the_recovery_file_within_seconds_even_before_a_sigkill() {
    let dir = tempfile::tempdir().unwrap();
    let path = model_file(dir.path());
    let mut s = Session::start(&path, &dir.path().join("state"));
    s.wait_for("the workbench", |sc| sc.contents().contains("8.649"));
    edit_root_ei(&mut s);
    let recovery = dir.path().join(".wing.yaml.wingmodes-recovery");
    let deadline = Instant::now() + Duration::from_secs(20);
    while !recovery.exists() {
        assert!(
            Instant::now() < deadline,
            "no recovery file 20 s after the edit"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    // Idle with nothing pending: no CPU at all (a tick is 10 ms; allow two).
    let pid = s.child.id();
    if let Some(before) = cpu_ticks(pid) {
        std::thread::sleep(Duration::from_secs(2));
        let after = cpu_ticks(pid).unwrap();
        assert!(after - before <= 2, "{} ticks while idle", after - before);
    }
    s.child.kill().unwrap(); // SIGKILL: nothing can be written now
    s.child.wait().unwrap();
    let kept = wingmodes::Model::load(&recovery).unwrap();
    assert_eq!(kept.stations[0].ei, 1.2e10);
}

/// The status bar's flutter text (`flutter 137.3 m/s (+2.1%)`), and whether it is marked as
/// updating (`~`).
fn flutter_status(sc: &vt100::Screen) -> Option<(String, bool)> {
    let contents = sc.contents();
    let bar = contents.lines().rev().find(|l| l.contains(" | flutter "))?;
    let start = bar.find(" | flutter ")? + 3;
    let rest = bar[start..].trim_end();
    let rest = rest.strip_suffix("? help").unwrap_or(rest).trim_end();
    match rest.strip_suffix(" ~") {
        Some(stale) => Some((stale.to_string(), true)),
        None => Some((rest.to_string(), false)),
    }
}

/// Edit → current flutter panel with the real loop: GJ of the root station × 1.05 and back,
/// each time timed from the key's bytes to the frame whose status bar shows the new flutter
/// speed, unmarked (the background worker's result, through the app's waker). The medians are
/// printed (`cargo test --release tui_pty::edit_to -- --nocapture`); `docs/development.md`,
/// "Performance", quotes them. The bound asserted is loose (a loaded machine must not fail it); the target
/// is 100 ms.
#[test]
fn edit_to_current_flutter_panel_in_a_real_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("goland.yaml");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/goland_wing.yaml"),
        &path,
    )
    .unwrap();
    let mut s = Session::start(&path, dir.path());
    s.wait_for("the first flutter analysis", |sc| {
        flutter_status(sc).is_some_and(|(t, stale)| t == "flutter 137.3 m/s" && !stale)
    });
    s.send(b"fllll");
    s.wait_for("the flutter panel", |sc| {
        sc.contents().contains("Flutter V-g V-f")
    });
    let mut times = Vec::new();
    let mut before = "flutter 137.3 m/s".to_string();
    for i in 0..8 {
        let t0 = Instant::now();
        s.send(if i % 2 == 0 { b"+" } else { b"-" });
        s.wait_for("the new flutter speed", |sc| {
            flutter_status(sc).is_some_and(|(t, stale)| t != before && !stale)
        });
        times.push(t0.elapsed());
        before = flutter_status(s.parser.screen()).unwrap().0;
    }
    times.sort();
    let median = times[times.len() / 2];
    eprintln!(
        "edit -> current flutter panel (Goland, pty, real loop): median {median:?}, all {times:?}"
    );
    assert!(median < Duration::from_secs(5), "{times:?}");
    s.send(b"qy");
    s.wait_exit();
}

#[test]
fn bytes_a_terminal_sends_unasked_never_stop_the_keys() {
    // Each of these made the reader wait for the rest of a sequence for ever (crossterm's
    // parser): q, and even Ctrl-C, were never read again. Now unknown sequences are dropped
    // and unfinished ones end after a quiet time.
    let cases: [(&[u8], &[u8]); 5] = [
        (b"\x1b[200~", b"q"),
        (b"\x1b[?2004;1$y", b"q"),
        (b"\x1b[?1049h", b"q"),
        (b"\x1b]11;rgb:ffff/ffff/ffff", b"q"),
        (b"\x1b[200~", b"\x03"),
    ];
    for (unasked, quit) in cases {
        let dir = tempfile::tempdir().unwrap();
        let path = model_file(dir.path());
        let mut s = Session::start(&path, &dir.path().join("state"));
        s.wait_for("the first frame", |sc| sc.contents().contains("8.649"));
        s.send(unasked);
        std::thread::sleep(Duration::from_millis(400));
        s.send(quit);
        let status = s.wait_exit();
        assert!(
            status.success(),
            "{unasked:?} then {quit:?}: exit status {status:?}"
        );
        s.assert_restored();
    }
}
