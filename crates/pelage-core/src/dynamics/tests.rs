//! The behaviour the dynamics promises, measured on the CPU reference.

use super::*;
use glam::Vec3;

/// No gravity, no wind: only the spring and inertia.
fn still_air() -> FurDynamics {
    FurDynamics {
        enabled: true,
        gravity: 0.0,
        ..Default::default()
    }
}

fn upright(root: Vec3, length: f32) -> HairInput {
    HairInput {
        root,
        normal: Vec3::Y,
        rest_dir: Vec3::Y,
        length,
    }
}

/// Runs one hair at `fps` for `seconds` with its input at time t given by `input`; returns
/// (time, tip offset) after every frame.
fn run(
    params: &FurDynamics,
    fps: f64,
    seconds: f64,
    input: impl Fn(f64) -> HairInput,
) -> Vec<(f64, Vec3)> {
    let mut sim = CpuFurSim::new(1);
    let frames = (seconds * fps).round() as u32;
    (0..=frames)
        .map(|f| {
            let t = f64::from(f) / fps;
            sim.step(params, t, &[input(t)]);
            (t, sim.hairs[0].offset())
        })
        .collect()
}

/// A root that moves along +X at `speed` from t = 0.5 s to `stop`, then stands.
fn start_stop(speed: f32, stop: f64) -> impl Fn(f64) -> HairInput {
    move |t| {
        let moving = (t.min(stop) - 0.5).max(0.0) as f32;
        upright(Vec3::new(speed * moving, 0.0, 0.0), 0.05)
    }
}

/// Overshoot and settling of the tip after the root stops: (peak swing past the rest position
/// in lengths, the next opposite peak over it, seconds until it stays within 5 % of the peak).
fn step_response(track: &[(f64, Vec3)], stop: f64, length: f32) -> (f32, f32, f64) {
    let after: Vec<(f64, f32)> = (track.iter())
        .filter(|(t, _)| *t >= stop)
        .map(|(t, o)| (*t, o.x / length))
        .collect();
    let peak = after.iter().map(|a| a.1).fold(f32::MIN, f32::max);
    let i_peak = after.iter().position(|a| a.1 == peak).unwrap();
    let rebound = after[i_peak..].iter().map(|a| a.1).fold(f32::MAX, f32::min);
    let settled = (after.iter().rev())
        .find(|a| a.1.abs() > 0.05 * peak)
        .map_or(stop, |a| a.0);
    (peak, -rebound / peak, settled - stop)
}

#[test]
fn a_started_and_stopped_root_lags_overshoots_and_settles() {
    let params = still_air();
    let stop = 1.5;
    let track = run(&params, 30.0, 4.0, start_stop(0.2, stop));
    // The start: the tip lags behind the root (negative x) within the first frames.
    let lag = (track.iter())
        .filter(|(t, _)| (0.5..0.7).contains(t))
        .map(|(_, o)| o.x)
        .fold(f32::MAX, f32::min);
    assert!(lag < -0.05 * 0.05, "lag {lag}");
    // Moving steadily, the fur has settled back to upright before the stop.
    let before_stop = track.iter().find(|(t, _)| *t >= stop - 1e-9).unwrap().1;
    assert!(before_stop.x.abs() < 0.02 * 0.05, "{before_stop}");
    // The stop: it swings past (positive x), rebounds less, settles.
    let (peak, rebound, settle) = step_response(&track, stop, 0.05);
    // A linear oscillator with damping ratio 0.3 rebounds by exp(-pi z / sqrt(1 - z^2)) = 0.37.
    let z = params.damping;
    let expected = (-std::f32::consts::PI * z / (1.0 - z * z).sqrt()).exp();
    println!(
        "step response (4 Hz at 5 cm, damping 0.3, 0.2 m/s stop, 30 fps): swing past {:.1} % of \
         the length, rebound {:.1} % of it (linear theory {:.1} %), settled within 5 % after \
         {settle:.2} s",
        peak * 100.0,
        rebound * 100.0,
        expected * 100.0
    );
    assert!(peak > 0.05, "peak {peak}");
    assert!(
        (rebound - expected).abs() < 0.08,
        "rebound {rebound} vs {expected}"
    );
    assert!(settle > 0.2 && settle < 1.5, "settle {settle}");
    // Critical damping does not overshoot.
    let critical = FurDynamics {
        damping: 1.0,
        ..still_air()
    };
    let track = run(&critical, 30.0, 4.0, start_stop(0.2, stop));
    let (_, rebound, _) = step_response(&track, stop, 0.05);
    assert!(rebound < 0.01, "critically damped rebound {rebound}");
}

/// Static droop angle of a hair of `length` growing sideways (+X) from a wall, under gravity.
fn droop(params: &FurDynamics, length: f32) -> f32 {
    let track = run(params, 30.0, 2.0, |_| HairInput {
        root: Vec3::ZERO,
        normal: Vec3::X,
        rest_dir: Vec3::X,
        length,
    });
    let o = track.last().unwrap().1;
    let tip = Vec3::X * length + o;
    (-tip.y / tip.length()).asin()
}

#[test]
fn gravity_droops_long_fur_more_than_short_and_soft_more_than_stiff() {
    let params = FurDynamics {
        enabled: true,
        ..Default::default()
    };
    let angles: Vec<f32> = [0.01, 0.03, 0.06]
        .iter()
        .map(|&l| droop(&params, l))
        .collect();
    println!("droop at 1, 3, 6 cm: {angles:?} rad");
    assert!(angles[0] > 0.0 && angles[0] < angles[1] && angles[1] < angles[2]);
    let stiff = FurDynamics {
        stiffness: 8.0,
        ..params.clone()
    };
    assert!(droop(&stiff, 0.03) < 0.5 * angles[1]);
    let none = FurDynamics {
        gravity: 0.0,
        ..params
    };
    assert!(droop(&none, 0.03).abs() < 1e-6);
}

#[test]
fn wind_bends_tips_downwind_and_varies_in_time_and_space() {
    for sign in [1.0f32, -1.0] {
        let params = FurDynamics {
            enabled: true,
            gravity: 0.0,
            wind: [4.0 * sign, 0.0, 0.0],
            ..Default::default()
        };
        let track = run(&params, 30.0, 3.0, |_| upright(Vec3::ZERO, 0.05));
        let mean_x: f32 = track.iter().map(|(_, o)| o.x).sum::<f32>() / track.len() as f32;
        assert!(
            mean_x * sign > 0.1 * 0.05,
            "wind {sign}: mean tip x {mean_x}"
        );
        // Gusts and turbulence: the tip does not sit still.
        let xs: Vec<f32> = track[30..].iter().map(|(_, o)| o.x).collect();
        let (lo, hi) = xs
            .iter()
            .fold((f32::MAX, f32::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(hi - lo > 0.02 * 0.05, "wind {sign}: tip range {lo}..{hi}");
    }
    // Two hairs a metre apart do not move in lock-step.
    let frame = SimFrame::new(
        &FurDynamics {
            wind: [4.0, 0.0, 0.0],
            ..Default::default()
        },
        Advance {
            frame_dt: 0.0,
            substeps: 0,
            reset: false,
        },
        0.0,
    );
    let a = wind_at(&frame, Vec3::ZERO, 2.0);
    let b = wind_at(&frame, Vec3::new(0.0, 0.0, 1.0), 2.0);
    assert!((a - b).length() > 0.05, "{a} vs {b}");
}

#[test]
fn no_tip_goes_below_its_skin() {
    // Gravity and wind push into the surface; the root whips about.
    let params = FurDynamics {
        enabled: true,
        gravity: 10.0,
        wind: [0.0, -50.0, 20.0],
        turbulence: 2.0,
        inertia: 10.0,
        ..Default::default()
    };
    let normal = Vec3::new(0.3, 1.0, -0.2).normalize();
    let track = run(&params, 30.0, 3.0, |t| HairInput {
        root: Vec3::new((t * 13.0).sin() as f32, 0.0, (t * 7.0).cos() as f32) * 0.3,
        normal,
        rest_dir: (normal + Vec3::X * 0.5).normalize(),
        length: 0.04,
    });
    for (t, o) in track {
        let q = (normal + Vec3::X * 0.5).normalize() * 0.04 + o;
        assert!(
            q.dot(normal) >= params.clearance * 0.04 - 1e-5,
            "t {t}: height {} below {}",
            q.dot(normal),
            params.clearance * 0.04
        );
        assert!(
            (q.length() - 0.04).abs() < 1e-4,
            "t {t}: length {}",
            q.length()
        );
    }
}

/// A root swaying and bobbing like a trotting body.
fn trot(t: f64) -> HairInput {
    let w = std::f64::consts::TAU * 1.8;
    let root = Vec3::new(
        (0.08 * (w * t).sin()) as f32,
        (0.03 * (2.0 * w * t).sin()) as f32,
        (0.5 * t) as f32,
    );
    HairInput {
        root,
        normal: Vec3::Y,
        rest_dir: Vec3::new(0.0, 1.0, -0.4).normalize(),
        length: 0.05,
    }
}

#[test]
fn the_motion_is_the_same_at_24_30_and_60_fps() {
    let params = FurDynamics {
        enabled: true,
        wind: [2.0, 0.0, 1.0],
        ..Default::default()
    };
    let at = |fps: f64| -> Vec<Vec3> {
        let track = run(&params, fps, 3.0, trot);
        // Every sixth of a second is a frame at all three rates.
        let every = (fps / 6.0).round() as usize;
        track.iter().step_by(every).map(|(_, o)| *o).collect()
    };
    let (a, b, c) = (at(24.0), at(30.0), at(60.0));
    assert_eq!(a.len(), c.len());
    let peak = c.iter().map(|o| o.length()).fold(0.0f32, f32::max);
    let worst = (a.iter().zip(&c).chain(b.iter().zip(&c)))
        .map(|(x, y)| (*x - *y).length())
        .fold(0.0f32, f32::max);
    println!(
        "frame rates: largest difference {:.2} % of the largest offset",
        worst / peak * 100.0
    );
    assert!(peak > 0.1 * 0.05, "the fur should move: peak {peak}");
    assert!(
        worst < 0.1 * peak,
        "24/30 vs 60 fps differ by {worst} (peak {peak})"
    );
}

#[test]
fn the_first_frame_and_a_jump_start_settled() {
    let params = FurDynamics {
        enabled: true,
        ..Default::default()
    };
    let side = |_: f64| HairInput {
        root: Vec3::ZERO,
        normal: Vec3::X,
        rest_dir: Vec3::X,
        length: 0.05,
    };
    let track = run(&params, 30.0, 2.0, side);
    let settled = track.last().unwrap().1;
    // Frame 0 already droops as far as the fur settles, and does not spring from there.
    let first = track[0].1;
    assert!(
        (first - settled).length() < 0.02 * 0.05,
        "{first} vs {settled}"
    );
    let mut sim = CpuFurSim::new(1);
    sim.step(&params, 0.0, &[side(0.0)]);
    sim.step(&params, 5.0, &[side(5.0)]);
    assert!((sim.hairs[0].offset() - settled).length() < 0.02 * 0.05);
    assert!(sim.hairs[0].velocity().length() < 1e-6);
}

#[test]
fn extreme_parameters_and_motion_give_no_nan_and_no_runaway() {
    let corners = [
        (0.2, 0.0, 10.0, 10.0),
        (50.0, 0.0, 10.0, 10.0),
        (50.0, 4.0, 0.0, 10.0),
        (0.2, 4.0, 10.0, 0.0),
    ];
    for (stiffness, damping, gravity, inertia) in corners {
        let params = FurDynamics {
            enabled: true,
            stiffness,
            damping,
            gravity,
            inertia,
            wind: [50.0, -50.0, 50.0],
            gust: 2.0,
            turbulence: 2.0,
            clearance: 0.9,
            ..Default::default()
        };
        params.validate().unwrap();
        // A root teleporting a metre a frame, and a hair of almost no length.
        for length in [0.05, 1e-5] {
            let track = run(&params, 60.0, 2.0, |t| HairInput {
                root: Vec3::splat(((t * 60.0) as i32 % 3) as f32),
                normal: Vec3::Y,
                rest_dir: Vec3::Y,
                length,
            });
            for (t, o) in track {
                assert!(o.is_finite(), "{stiffness} {damping}: NaN at {t}");
                assert!(o.length() <= 2.0 * length + 1e-6, "runaway {o} at {t}");
            }
        }
    }
    // Non-finite input resets instead of spreading.
    let mut sim = CpuFurSim::new(1);
    let p = still_air();
    sim.step(&p, 0.0, &[upright(Vec3::ZERO, 0.05)]);
    sim.step(&p, 1.0 / 30.0, &[upright(Vec3::splat(f32::NAN), 0.05)]);
    assert_eq!(sim.hairs[0].offset(), Vec3::ZERO);
    sim.step(&p, 2.0 / 30.0, &[upright(Vec3::ZERO, 0.05)]);
    assert!(sim.hairs[0].offset().is_finite());
}

#[test]
fn the_same_frames_give_the_same_bytes() {
    let params = FurDynamics {
        enabled: true,
        wind: [3.0, 0.0, 0.0],
        ..Default::default()
    };
    let a = run(&params, 30.0, 2.0, trot);
    let b = run(&params, 30.0, 2.0, trot);
    let bits = |t: &[(f64, Vec3)]| -> Vec<u32> {
        t.iter()
            .flat_map(|(_, o)| o.to_array().map(f32::to_bits))
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
}
