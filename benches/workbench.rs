//! Key-to-frame time of the workbench: one edit (update + re-solve + determinant sweep) and a
//! full draw into a 120×40 buffer, on the paper's airplane at its own N = M = 12.
//! Target: ≤ 2 ms median.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use wingmodes::Model;
use wingmodes::tui::{Action, App, update, view};

fn key_to_frame(c: &mut Criterion) {
    let mut app = App::new(Model::embedded_example(), None, "paper".into());
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).expect("test backend");
    let mut up = true;
    c.bench_function("key_to_frame_paper_120x40", |b| {
        b.iter(|| {
            // Alternate ×1.05 and ÷1.05 so the model stays where it started.
            let f = if up { 1.05 } else { 1.0 / 1.05 };
            up = !up;
            update(&mut app, Action::Scale(f));
            terminal
                .draw(|fr| view::draw(fr, black_box(&app)))
                .expect("draw");
        })
    });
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
