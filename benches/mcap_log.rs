//! Cost of logging one simulated second of a walking run at the rates the walking code uses:
//! `/contacts` and `/force_plate` at 1 kHz, `/joints` at 200 Hz, `/scene` and `/tf` at 50 Hz, two
//! strikes. Compare with the run's own cost per simulated second (the target: logging adds
//! ≤ 15 %). Opening
//! and finishing a log (with its fsync) is measured apart: it is paid once per run.

use criterion::{Criterion, criterion_group, criterion_main};
use heelstrike::impulse::ImpactSystem;
use heelstrike::log::scene::SurfaceView;
use heelstrike::log::tf::posture_frames;
use heelstrike::log::{
    ContactsMessage, ForcePlateMessage, ImpactLaws, ImpactMessage, JointsMessage, McapLog,
    SceneStyle, StickFigure, frame_transforms, scene_update,
};
use heelstrike::scenario::Scenario;
use std::path::Path;

fn one_simulated_second(c: &mut Criterion) {
    let s = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("gaits/paper_ground.toml"))
        .expect("scenario");
    let points = s.posture.points(&s.model);
    let system = ImpactSystem::new(&s.model, &s.posture, s.surface);
    let laws = ImpactLaws::evaluate(
        &system,
        s.relative_heel_velocity(),
        s.restitution,
        s.friction,
    );
    let dir = std::env::temp_dir().join("heelstrike-bench-mcap");
    std::fs::create_dir_all(&dir).unwrap();
    c.bench_function(
        "log 1 simulated s (2 × 1 kHz + 200 Hz + 2 × 50 Hz + 2 strikes)",
        |b| {
            let mut log = McapLog::create(dir.join("bench.mcap")).unwrap();
            let mut second = 0u64;
            b.iter(|| {
                for step in 0..1000u64 {
                    let t = (second * 1000 + step) as f64 * 1e-3;
                    if step % 5 == 0 {
                        let mut j = JointsMessage::default();
                        j.knee_r.angle = t;
                        log.write(t, &j).unwrap();
                    }
                    log.write(t, &ContactsMessage::default()).unwrap();
                    let f = ForcePlateMessage {
                        force_y: 800.0 + t,
                        ..Default::default()
                    };
                    log.write(t, &f).unwrap();
                    if step % 20 == 0 {
                        let figure = StickFigure::from_posture(&points, s.front, [t, 0.0]);
                        let surface = SurfaceView {
                            surface: s.surface,
                            x_range: [-1.0, 3.0],
                            belt_position: 0.0,
                        };
                        let scene = scene_update(t, &figure, &surface, &[], &SceneStyle::default())
                            .unwrap();
                        log.write(t, &scene).unwrap();
                        let frames = posture_frames(&s.model, &s.posture, s.front, [t, 0.0]);
                        log.write(t, &frame_transforms(t, &frames).unwrap())
                            .unwrap();
                    }
                    if step % 500 == 250 {
                        let m = ImpactMessage {
                            time: t,
                            laws,
                            ..Default::default()
                        };
                        log.write(t, &m).unwrap();
                    }
                }
                second += 1;
            });
            log.finish().unwrap();
        },
    );
    c.bench_function("create and finish an empty log (once per run)", |b| {
        b.iter(|| {
            McapLog::create(dir.join("empty.mcap"))
                .unwrap()
                .finish()
                .unwrap()
        })
    });
}

criterion_group!(benches, one_simulated_second);
criterion_main!(benches);
