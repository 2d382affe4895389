//! Key-to-frame time of the workbench: one edit (update + re-solve + determinant sweep) and a
//! full draw into a 120×40 buffer, on each shipped model at its own N and M (the paper's
//! airplane and the Goland wing with the cantilever basis; the transport wing and the stick
//! model with the enriched one, editing EI, which reshapes every static response and so
//! re-samples the basis).
//! The error estimates run on the background worker and are not part of the key path.
//! Target: ≤ 2 ms median, also with the sensitivity column on (`S`) and a baseline set (`b`).
//!
//! The station-count benches edit EI of the middle station of a tapered wing of 41 and of
//! 2,001 stations at N = M = 16 and N = M = 40 (cantilever basis): the cost of a key should
//! not grow with the station count (`docs/method.md` §"Incremental assembly").

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use wingmodes::Model;
use wingmodes::tui::action::Dir;
use wingmodes::tui::{Action, App, update, view};

/// One model's key-to-frame bench: the cursor `right` columns to the right of the first
/// editable one (3: EI), then ×1.05 and ÷1.05 in turn so the model stays where it started.
fn bench_model(c: &mut Criterion, name: &str, model: Model, right: usize) {
    bench_keys(
        c,
        &format!("key_to_frame_{name}_120x40"),
        model,
        right,
        false,
        (120, 40),
    );
}

/// [`bench_model`] with the flutter panel on or off (`flutter`): the key path submits the
/// flutter analysis to the worker (a copy of the model and the solution) and draws the panel
/// from the last result; the analysis itself runs on the worker thread, off the key path.
fn bench_keys(
    c: &mut Criterion,
    id: &str,
    model: Model,
    right: usize,
    flutter: bool,
    (w, h): (u16, u16),
) {
    let mut app = App::new(model, None, id.into());
    if flutter {
        update(&mut app, Action::ToggleFlutter);
        assert!(app.flutter_shown(), "{id}: the model has aero data");
        app.wait_background(Duration::from_secs(60));
    }
    for _ in 0..right {
        update(&mut app, Action::Move(Dir::Right));
    }
    let mut terminal = Terminal::new(TestBackend::new(w, h)).expect("test backend");
    let mut up = true;
    c.bench_function(id, |b| {
        b.iter(|| {
            let f = if up { 1.05 } else { 1.0 / 1.05 };
            up = !up;
            update(&mut app, Action::Scale(f));
            terminal
                .draw(|fr| view::draw(fr, black_box(&app)))
                .expect("draw");
        })
    });
}

fn shipped(name: &str) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../models")
        .join(name);
    Model::load(&path).expect("shipped model")
}

/// The transport wing with aero data (chord tapering 300 → 84 in, elastic axis at 38 %), as in
/// the flutter tests.
fn transport_with_aero() -> Model {
    let mut m = shipped("transport_wing.yaml");
    for s in &mut m.stations {
        s.chord = Some(300.0 * (1.0 - 0.72 * s.x));
        s.ea = Some(0.38);
    }
    m.aero = Some(wingmodes::model::Aero {
        density: 1.146e-7,
        speed_max: 12_000.0,
        speed_points: None,
        lift_slope: None,
        modes: None,
        structural_damping: None,
        speed_of_sound: None,
        conditions: Vec::new(),
    });
    m.validate().expect("valid");
    m
}

/// Edit → current flutter panel: one edit (×1.05, ÷1.05 in turn), then the loop's part of
/// waiting (taking the worker's outcomes as they arrive) until the analysis on screen is the
/// edited model's, then a frame. The worker's quiet time (40 ms) is part of it; target
/// ≤ 100 ms. Each edit is a lone one: the worker is left idle before the next (the error
/// estimates of the edit done, untimed), as after a user's edit and a look at the result. (A
/// stream of edits spaced just wider than the estimates' quiet time can find the worker busy
/// with the previous edit's estimates; `tests/all/tui_pty.rs` times edits in a row.)
fn edit_to_current_flutter(c: &mut Criterion, id: &str, model: Model, right: usize) {
    let mut app = App::new(model, None, id.into());
    update(&mut app, Action::ToggleFlutter);
    app.wait_background(Duration::from_secs(60));
    for _ in 0..right {
        update(&mut app, Action::Move(Dir::Right));
    }
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test backend");
    let mut up = true;
    c.bench_function(id, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let f = if up { 1.05 } else { 1.0 / 1.05 };
                up = !up;
                let t0 = Instant::now();
                update(&mut app, Action::Scale(f));
                while !app.flutter().is_some_and(|(_, current)| current) {
                    std::thread::sleep(Duration::from_micros(200));
                    app.receive_background();
                }
                terminal
                    .draw(|fr| view::draw(fr, black_box(&app)))
                    .expect("draw");
                total += t0.elapsed();
                app.wait_background(Duration::from_secs(60));
            }
            total
        })
    });
}

fn key_to_frame(c: &mut Criterion) {
    bench_model(c, "paper", Model::embedded_example(), 0);
    bench_model(c, "transport", shipped("transport_wing.yaml"), 3);
    bench_model(c, "stick", shipped("stick_model.yaml"), 3);
    bench_model(c, "goland", shipped("goland_wing.yaml"), 3);
    // The flutter panel on: Goland editing GJ (4 columns right), and the transport wing on
    // its fuselage with aero data (the tests' variant of the shipped model has none).
    let goland = || shipped("goland_wing.yaml");
    let id = "key_to_frame_goland_flutter_120x40";
    bench_keys(c, id, goland(), 4, true, (120, 40));
    let id = "key_to_frame_goland_flutter_80x24";
    bench_keys(c, id, goland(), 4, true, (80, 24));
    let id = "key_to_frame_transport_flutter_120x40";
    bench_keys(c, id, transport_with_aero(), 3, true, (120, 40));
    let id = "edit_to_current_flutter_goland_120x40";
    edit_to_current_flutter(c, id, goland(), 4);
    let id = "edit_to_current_flutter_transport_120x40";
    edit_to_current_flutter(c, id, transport_with_aero(), 3);
    let s = [Action::ToggleSensitivity, Action::Baseline];
    bench_setup(c, "paper_sens_baseline", Model::embedded_example(), 0, &s);
    bench_setup(
        c,
        "transport_sens_baseline",
        shipped("transport_wing.yaml"),
        3,
        &s,
    );
    bench_setup(c, "stick_sens_baseline", shipped("stick_model.yaml"), 3, &s);
    bench_setup(
        c,
        "goland_sens_baseline",
        shipped("goland_wing.yaml"),
        3,
        &s,
    );
    let app = App::new(Model::embedded_example(), None, "paper".into());
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test backend");
    c.bench_function("redraw_only_paper_120x40", |b| {
        b.iter(|| {
            terminal
                .draw(|fr| view::draw(fr, black_box(&app)))
                .expect("draw");
        })
    });
}

/// Key to frame after the actions `setup` (the cursor moves `right` come after them).
fn bench_setup(c: &mut Criterion, name: &str, model: Model, right: usize, setup: &[Action]) {
    let mut app = App::new(model, None, name.into());
    for a in setup {
        update(&mut app, *a);
    }
    for _ in 0..right {
        update(&mut app, Action::Move(Dir::Right));
    }
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test backend");
    let mut up = true;
    c.bench_function(&format!("key_to_frame_{name}_120x40"), |b| {
        b.iter(|| {
            let f = if up { 1.05 } else { 1.0 / 1.05 };
            up = !up;
            update(&mut app, Action::Scale(f));
            terminal
                .draw(|fr| view::draw(fr, black_box(&app)))
                .expect("draw");
        })
    });
}

/// A tapered wing (the transport wing's laws without its engine) with `n` stations, solved
/// with the cantilever basis at N = M = `terms`.
fn tapered(n: usize, terms: usize) -> Model {
    let mut rows = String::new();
    for i in 0..n {
        let x = i as f64 / (n - 1) as f64;
        let c = 1.0 - 0.72 * x;
        let m = 0.06 * c.powf(1.3);
        let e = -(8.0 + 10.0 * c);
        let k = 20.0 + 40.0 * c;
        let (ei, gj) = (6.0e10 * c.powf(3.6), 4.0e10 * c.powf(3.4));
        rows.push_str(&format!(
            "  - {{ x: {x}, m: {m}, me: {}, Im: {}, EI: {ei}, GJ: {gj} }}\n",
            m * e,
            m * (k * k + e * e)
        ));
    }
    let yaml = format!(
        "name: tapered\nsemispan: 600.0\nsweep_deg: 25.0\nstations:\n{rows}fuselage: {{ mass: 86.0, e: -50.0, pitch_inertia: 1.4e7, roll_inertia: 4.2e5 }}\nanalysis: {{ case: symmetric, coupling: coupled, bending_modes: {terms}, torsion_modes: {terms}, basis: cantilever }}\n"
    );
    Model::from_yaml_str(&yaml, "tapered").expect("tapered wing")
}

/// Key to frame at 41 and 2,001 stations: the cursor on EI of the middle station.
fn station_count(c: &mut Criterion) {
    for (n, terms) in [(41, 16), (2001, 16), (41, 40), (2001, 40)] {
        let mut app = App::new(tapered(n, terms), None, "tapered".into());
        for _ in 0..n / 2 {
            update(&mut app, Action::Move(Dir::Down));
        }
        for _ in 0..3 {
            update(&mut app, Action::Move(Dir::Right));
        }
        let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test backend");
        let mut up = true;
        c.bench_function(&format!("key_to_frame_{n}_stations_n{terms}_120x40"), |b| {
            b.iter(|| {
                let f = if up { 1.05 } else { 1.0 / 1.05 };
                up = !up;
                update(&mut app, Action::Scale(f));
                terminal
                    .draw(|fr| view::draw(fr, black_box(&app)))
                    .expect("draw");
            })
        });
    }
}

/// Key to frame on the 2,001-station table with two engines (the enriched basis, its default):
/// EI of the middle station ×1.05 and back, which reshapes the static responses.
fn long_table(c: &mut Criterion) {
    let stations = (0..2001)
        .map(|i| {
            let x = i as f64 / 2000.0;
            let c = 1.0 - 0.72 * x;
            let m = 0.060 * c.powf(1.3);
            let e = -(8.0 + 10.0 * c);
            let k = 20.0 + 40.0 * c;
            format!(
                "  - {{ x: {x}, m: {m}, me: {}, Im: {}, EI: {}, GJ: {} }}\n",
                m * e,
                m * (k * k + e * e),
                6.0e10 * c.powf(3.6),
                4.0e10 * c.powf(3.4)
            )
        })
        .collect::<String>();
    let yaml = format!(
        "name: table 2001\nunits: in-lb-s\nsemispan: 600.0\nsweep_deg: 20.0\nstations:\n{stations}fuselage: {{ mass: 86.0, e: -50.0, pitch_inertia: 1.4e7, roll_inertia: 4.2e5 }}\npoint_masses:\n  - {{ name: engine 1, x: 0.34, mass: 14.0, me: 1120.0, Im: 102200.0 }}\n  - {{ name: engine 2, x: 0.62, mass: 14.0, me: 1120.0, Im: 102200.0 }}\n"
    );
    let model = Model::from_yaml_str(&yaml, "table 2001").expect("table");
    let mut app = App::new(model, None, "table 2001".into());
    for _ in 0..1000 {
        update(&mut app, Action::Move(Dir::Down));
    }
    for _ in 0..3 {
        update(&mut app, Action::Move(Dir::Right));
    }
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test backend");
    let mut up = true;
    c.bench_function("key_to_frame_2001_station_table_two_engines_120x40", |b| {
        b.iter(|| {
            let f = if up { 1.05 } else { 1.0 / 1.05 };
            up = !up;
            update(&mut app, Action::Scale(f));
            terminal
                .draw(|fr| view::draw(fr, black_box(&app)))
                .expect("draw");
        })
    });
}

criterion_group! {
    name = workbench;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = key_to_frame, station_count, long_table
}
criterion_main!(workbench);
