//! What the subcommands share on the command line: the `WxH`, `X,Y,Z`, `R,G,B` and `A..B`
//! parsers, the `--lod` switch, one progress-bar style, and the fur bake behind a progress bar.

use anyhow::Context;
use glam::Vec3;
use indicatif::{ProgressBar, ProgressStyle};
use pelage_asset::fur_preset::FurPreset;
use pelage_core::fur::FurBake;

/// The fur's level of detail (`--lod`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Lod {
    /// As many shells as the fur's length on screen needs (the look's `shell_lod`), fins
    /// dropped where the fur is under a pixel long.
    On,
    /// Every shell and fin at every size (for comparisons and benchmarks).
    Off,
}

impl Lod {
    /// Turns `look`'s level of detail off when `self` is [`Lod::Off`].
    pub fn apply(self, look: &mut pelage_core::fur_look::FurLook) {
        if self == Lod::Off {
            look.shell_lod = 0.0;
        }
    }
}

/// An image size written WIDTHxHEIGHT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    /// Pixels across.
    pub width: u32,
    /// Pixels down.
    pub height: u32,
}

/// Largest side `--size` accepts.
pub const MAX_SIDE: u32 = 16384;

/// Parses "WIDTHxHEIGHT" with both sides in 1..=16384.
pub fn parse_size(s: &str) -> Result<Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT (for example 256x256)"))?;
    let side = |v: &str, what: &str| -> Result<u32, String> {
        let n: u64 = v
            .trim()
            .parse()
            .map_err(|_| format!("{what} '{v}' in '{s}' is not a whole number"))?;
        if n == 0 || n > MAX_SIDE as u64 {
            return Err(format!(
                "{what} {n} in '{s}' is out of range 1..={MAX_SIDE}"
            ));
        }
        Ok(n as u32)
    };
    Ok(Size {
        width: side(w, "width")?,
        height: side(h, "height")?,
    })
}

/// Parses "A,B,C" as three finite numbers; `example` shows the form in the error.
fn parse_triple(s: &str, form: &str, example: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not {form} (for example {example})"));
    }
    let mut v = [0f32; 3];
    for (i, p) in parts.iter().enumerate() {
        v[i] = p
            .trim()
            .parse()
            .map_err(|_| format!("'{p}' in '{s}' is not a number"))?;
        if !v[i].is_finite() {
            return Err(format!("'{p}' in '{s}' is not finite"));
        }
    }
    Ok(Vec3::from(v))
}

/// Parses "X,Y,Z" as a non-zero direction.
pub fn parse_direction(s: &str) -> Result<Vec3, String> {
    parse_triple(s, "X,Y,Z", "-0.4,0.8,0.6")?
        .try_normalize()
        .ok_or_else(|| format!("direction '{s}' has zero length"))
}

/// Parses "X,Y,Z" as any finite vector (the zero vector included).
pub fn parse_vector(s: &str) -> Result<Vec3, String> {
    parse_triple(s, "X,Y,Z", "4,0,0")
}

/// Parses "R,G,B" as a linear colour, each channel 0..=100 (above 1 is a brighter light).
pub fn parse_color(s: &str) -> Result<Vec3, String> {
    let c = parse_triple(s, "R,G,B", "1.0,0.9,0.8")?;
    if c.cmplt(Vec3::ZERO).any() || c.cmpgt(Vec3::splat(100.0)).any() {
        return Err(format!("colour '{s}' is out of range 0..=100"));
    }
    Ok(c)
}

/// A frame range "A..B" (B exclusive) of frame numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRange {
    /// First frame.
    pub start: u32,
    /// One past the last frame.
    pub end: u32,
}

/// One of `count` shards of a frame range: frames `start + index`, `start + index + count`, ...
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, 0-based (a Kubernetes Indexed Job's `JOB_COMPLETION_INDEX`).
    pub index: u32,
    /// How many shards split the range.
    pub count: u32,
}

impl Shard {
    /// Whether frame `f` of a range starting at `start` is this shard's.
    pub fn holds(&self, start: u32, f: u32) -> bool {
        (f - start) % self.count == self.index
    }
}

/// Parses "I/N": shard I (0-based) of N, N at most 10,000.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("'{s}' is not I/N (for example 0/4: the first of four shards)"))?;
    let num = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{v}' in '{s}' is not a whole number"))
    };
    let (index, count) = (num(i)?, num(n)?);
    if !(1..=10_000).contains(&count) {
        return Err(format!("'{s}': the shard count must be 1..=10000"));
    }
    if index >= count {
        return Err(format!(
            "'{s}': shards are numbered from 0, so the index must be below {count}"
        ));
    }
    Ok(Shard { index, count })
}

/// Most frames one `--frames` run may write.
pub const MAX_FRAMES: u32 = 100_000;

/// Parses "A..B" (B exclusive, at most [`MAX_FRAMES`] frames).
pub fn parse_frames(s: &str) -> Result<FrameRange, String> {
    let (a, b) = s
        .split_once("..")
        .ok_or_else(|| format!("'{s}' is not A..B (for example 0..30)"))?;
    let num = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{v}' in '{s}' is not a frame number"))
    };
    let (start, end) = (num(a)?, num(b)?);
    if end <= start {
        return Err(format!("'{s}' is empty: the end must be past the start"));
    }
    if end - start > MAX_FRAMES {
        return Err(format!(
            "'{s}' has {} frames; at most {MAX_FRAMES}",
            end - start
        ));
    }
    Ok(FrameRange { start, end })
}

/// A progress bar on stderr for `len` steps: `what` before the bar, `unit` after the count
/// (e.g. "frames"); indicatif hides it when stderr is not a terminal.
pub fn progress(len: u64, what: &str, unit: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    let template = format!("{what} {{bar:30}} {{pos}}/{{len}} {unit} {{msg}} {{eta}}");
    bar.set_style(
        ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Bakes the preset's volume with a progress bar on stderr.
pub fn bake(preset: &FurPreset) -> anyhow::Result<FurBake> {
    let bar = progress(preset.params.bake_steps(), "baking fur", "steps");
    bar.set_message(preset.source.clone());
    let result = pelage_core::fur::bake_with_progress(&preset.params, &|_| bar.inc(1));
    bar.finish_and_clear();
    result.with_context(|| format!("{}: invalid fur parameters", preset.source))
}

/// Creature parameters from a TOML file (`pelage-core::creature::CreatureParams`; unset fields
/// keep their defaults), with errors that name the file.
pub fn creature_params(
    path: &std::path::Path,
) -> anyhow::Result<pelage_core::creature::CreatureParams> {
    use anyhow::Context;
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read creature parameters", path.display()))?;
    toml::from_str(&text)
        .with_context(|| format!("{}: not valid creature parameters", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_say_why() {
        assert_eq!(
            parse_size("256x128"),
            Ok(Size {
                width: 256,
                height: 128
            })
        );
        assert!(parse_size("256").unwrap_err().contains("WIDTHxHEIGHT"));
        assert!(parse_size("0x5").unwrap_err().contains("out of range"));
        assert!(
            parse_size("99999999999x5")
                .unwrap_err()
                .contains("out of range")
        );
        assert!(
            parse_size("ax5")
                .unwrap_err()
                .contains("not a whole number")
        );
    }

    #[test]
    fn frame_ranges_parse() {
        assert_eq!(parse_frames("0..30"), Ok(FrameRange { start: 0, end: 30 }));
        assert!(parse_frames("5..5").unwrap_err().contains("empty"));
        assert!(
            parse_frames("0..999999999")
                .unwrap_err()
                .contains("at most")
        );
        assert!(parse_frames("x").is_err());
    }

    #[test]
    fn directions_parse_normalised() {
        let d = parse_direction("0,2,0").unwrap();
        assert!((d - Vec3::Y).length() < 1e-6);
        assert!(
            parse_direction("0,0,0")
                .unwrap_err()
                .contains("zero length")
        );
        assert!(parse_direction("1,2").is_err());
        assert!(parse_direction("1,nan,2").is_err());
    }

    #[test]
    fn colours_parse_within_range() {
        assert_eq!(parse_color("1.5, 0.9,0").unwrap(), Vec3::new(1.5, 0.9, 0.0));
        assert!(
            parse_color("1,-0.1,0")
                .unwrap_err()
                .contains("out of range")
        );
        assert!(parse_color("1,1,1e9").unwrap_err().contains("out of range"));
        assert!(parse_color("1,1").unwrap_err().contains("R,G,B"));
        assert!(parse_color("1,x,1").unwrap_err().contains("not a number"));
    }
}
