//! The measuring: medians, minima and maxima, the least-squares fit, FLIP scoring, per-pass
//! times from the renderer's profile, and the timing loop. Nothing here needs a scene.

use crate::report::PassTimes;
use pelage_render::FrameProfile;
use std::time::Instant;

/// Median of `v` (sorted in place); NaN when empty, the mean of the middle two for an even
/// count.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) * 0.5
    }
}

/// Median of the values present, `None` when some frame lacks one (or there are none).
pub fn median_of(v: &[Option<f64>]) -> Option<f64> {
    let mut all: Vec<f64> = v.iter().copied().collect::<Option<_>>()?;
    (!all.is_empty()).then(|| median(&mut all))
}

/// (minimum, maximum) of non-negative times; (`f64::MAX`, 0) when empty.
pub fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::MAX, 0f64), |(a, b), &t| (a.min(t), b.max(t)))
}

/// Least-squares line through (x, y): (slope, r^2). With no spread in x the slope is 0; with no
/// spread in x or y, r^2 is 1.
pub fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r2 = if sxx > 0.0 && syy > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        1.0
    };
    (slope, r2)
}

/// FLIP mean of `test` against `reference` (RGBA8 sRGB, same size).
pub fn flip_mean(width: u32, height: u32, reference: &[u8], test: &[u8]) -> f64 {
    let err = flip_image(width, height, reference, test);
    nv_flip::FlipPool::from_image(&err).mean() as f64
}

/// FLIP error of every pixel of `test` against `reference` (RGBA8 sRGB, same size; alpha is
/// ignored), row by row, 0..=1.
pub fn flip_map(width: u32, height: u32, reference: &[u8], test: &[u8]) -> Vec<f32> {
    flip_image(width, height, reference, test).to_vec()
}

/// The FLIP error map of `test` against `reference`, coloured by the magma scale (RGB8).
pub fn flip_heatmap(width: u32, height: u32, reference: &[u8], test: &[u8]) -> Vec<u8> {
    let err = flip_image(width, height, reference, test);
    err.apply_color_lut(&nv_flip::magma_lut()).to_vec()
}

fn flip_image(width: u32, height: u32, reference: &[u8], test: &[u8]) -> nv_flip::FlipImageFloat {
    let rgb = |rgba: &[u8]| -> Vec<u8> {
        rgba.chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    };
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE)
}

impl PassTimes {
    /// Median per-pass times of the frames profiled; no skinning time for the 2002 path
    /// (`legacy`: it skins in its vertex shaders), no simulation time unless it ran.
    pub fn of(profiles: &[FrameProfile], legacy: bool) -> PassTimes {
        let pick = |f: fn(&FrameProfile) -> Option<f64>| {
            median_of(&profiles.iter().map(f).collect::<Vec<_>>())
        };
        PassTimes {
            skin_wall: (!legacy).then(|| pick(|p| Some(p.skin_wall_ms))).flatten(),
            dynamics_wall: pick(|p| Some(p.dynamics_wall_ms)).filter(|&ms| ms > 0.0),
            shadow: pick(|p| p.shadow_ms),
            opaque: pick(|p| p.opaque_ms),
            fins: pick(|p| p.fins_ms),
            shells: pick(|p| p.shells_ms),
        }
    }
}

/// Median fragment-shader invocations of the fins and shells per frame, where every frame
/// counted them, in the driver's unit.
pub fn fur_fragments(profiles: &[FrameProfile]) -> Option<u64> {
    let fragments = median_of(
        &profiles
            .iter()
            .map(|p| p.fur_fragments().map(|n| n as f64))
            .collect::<Vec<_>>(),
    );
    fragments.map(|n| n.round() as u64)
}

/// How frames are timed: `warmup` frames first (not kept), then `frames` frames, each by the
/// GPU's clock where `gpu` (and the frame measured one) or else by the wall clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Clock {
    /// Frames drawn before the timed ones.
    pub warmup: usize,
    /// Frames timed.
    pub frames: usize,
    /// GPU timestamps are available (the report's clock is "gpu-timestamps").
    pub gpu: bool,
}

impl Clock {
    /// The suite's clock: 1 + 4 frames where `quick`, else 5 + 30.
    pub fn new(quick: bool, gpu: bool) -> Clock {
        let (warmup, frames) = if quick { (1, 4) } else { (5, 30) };
        Clock {
            warmup,
            frames,
            gpu,
        }
    }

    /// Draws `warmup + frames` frames with `frame` (given the frame's number, from 0) and keeps
    /// the times and samples of the last `frames`. A frame's wall time is the time `frame`
    /// takes (it waits for the GPU itself); its time is `gpu_ms` of its sample, read once the
    /// wall clock is stopped, where the clock is the GPU's and the frame has one, else the wall
    /// time.
    pub fn run<T, E>(
        &self,
        mut frame: impl FnMut(usize) -> Result<T, E>,
        gpu_ms: impl Fn(&T) -> Option<f64>,
    ) -> Result<Timed<T>, E> {
        let mut timed = Timed {
            times: Vec::with_capacity(self.frames),
            walls: Vec::with_capacity(self.frames),
            samples: Vec::with_capacity(self.frames),
        };
        for f in 0..self.warmup + self.frames {
            let start = Instant::now();
            let sample = frame(f)?;
            let wall = start.elapsed().as_secs_f64() * 1e3;
            if f >= self.warmup {
                timed.times.push(if self.gpu {
                    gpu_ms(&sample).unwrap_or(wall)
                } else {
                    wall
                });
                timed.walls.push(wall);
                timed.samples.push(sample);
            }
        }
        Ok(timed)
    }
}

/// The timed frames of one [`Clock::run`], in order.
#[derive(Debug, Clone)]
pub struct Timed<T> {
    /// Each frame's time in the clock's unit, ms.
    pub times: Vec<f64>,
    /// Each frame's wall time, ms.
    pub walls: Vec<f64>,
    /// What each frame returned.
    pub samples: Vec<T>,
}

impl<T> Timed<T> {
    /// (median, minimum, maximum) of the times, ms.
    pub fn spread(&self) -> (f64, f64, f64) {
        let (min, max) = min_max(&self.times);
        (median(&mut self.times.clone()), min, max)
    }

    /// Median wall time, ms.
    pub fn wall_median(&self) -> f64 {
        median(&mut self.walls.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(&mut [7.0]), 7.0);
        assert!(median(&mut []).is_nan());
        assert_eq!(median_of(&[Some(1.0), Some(5.0), Some(2.0)]), Some(2.0));
        assert_eq!(median_of(&[Some(1.0), None]), None);
        assert_eq!(median_of(&[]), None);
    }

    #[test]
    fn minima_and_maxima() {
        assert_eq!(min_max(&[2.0, 0.5, 9.0, 3.0]), (0.5, 9.0));
    }

    #[test]
    fn the_fit_recovers_a_known_slope() {
        let (slope, r2) = fit(&[(8.0, 10.0), (16.0, 18.0), (32.0, 34.0), (64.0, 66.0)]);
        assert!((slope - 1.0).abs() < 1e-9 && (r2 - 1.0).abs() < 1e-9);
        let points: Vec<(f64, f64)> = [2_500.0, 10_000.0, 40_000.0]
            .iter()
            .map(|&x| (x, 0.3 + 2.5e-5 * x))
            .collect();
        let (slope, r2) = fit(&points);
        assert!((slope - 2.5e-5).abs() < 1e-15, "{slope}");
        assert!((r2 - 1.0).abs() < 1e-12, "{r2}");
        // Noise lowers R^2 below 1.
        let (_, r2) = fit(&[(0.0, 0.0), (1.0, 2.0), (2.0, 1.0), (3.0, 3.0)]);
        assert!(r2 < 1.0 && r2 > 0.0, "{r2}");
    }

    #[test]
    fn the_clock_keeps_the_frames_after_the_warm_up() {
        let clock = Clock {
            warmup: 2,
            frames: 3,
            gpu: true,
        };
        let timed = clock
            .run(Ok::<usize, ()>, |&f| (f != 3).then_some(f as f64))
            .unwrap();
        assert_eq!(timed.samples, [2, 3, 4]);
        // Frame 3 has no GPU time: its wall time stands in.
        assert_eq!(timed.times[0], 2.0);
        assert_eq!(timed.times[1], timed.walls[1]);
        assert_eq!(timed.times[2], 4.0);
        let wall = Clock {
            gpu: false,
            ..clock
        };
        let timed = wall.run(Ok::<usize, ()>, |_| Some(1e9)).unwrap();
        assert_eq!(timed.times, timed.walls);
        assert_eq!(Clock::new(true, false).frames, 4);
        assert_eq!(Clock::new(false, false).frames, 30);
    }
}
