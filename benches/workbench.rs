//! Key-to-frame time of the workbench: one edit (update + re-solve + determinant sweep) and a
//! full draw into a 120×40 buffer, on each shipped model at its own N and M (the paper's
//! airplane and the Goland wing with the cantilever basis; the transport wing and the stick
//! model with the enriched one, editing EI, which reshapes every static response and so
//! re-samples the basis).
//! The error estimates run on the background worker and are not part of the key path.
//! Target: ≤ 2 ms median.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use wingmodes::Model;
use wingmodes::tui::action::Dir;
use wingmodes::tui::{Action, App, update, view};

/// One model's key-to-frame bench: the cursor `right` columns to the right of the first
/// editable one (3: EI), then ×1.05 and ÷1.05 in turn so the model stays where it started.
fn bench_model(c: &mut Criterion, name: &str, model: Model, right: usize) {
    let mut app = App::new(model, None, name.into());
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

fn shipped(name: &str) -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../models")
        .join(name);
    Model::load(&path).expect("shipped model")
}

fn key_to_frame(c: &mut Criterion) {
    bench_model(c, "paper", Model::embedded_example(), 0);
    bench_model(c, "transport", shipped("transport_wing.yaml"), 3);
    bench_model(c, "stick", shipped("stick_model.yaml"), 3);
    bench_model(c, "goland", shipped("goland_wing.yaml"), 3);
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

criterion_group! {
    name = workbench;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30);
    targets = key_to_frame
}
criterion_main!(workbench);
