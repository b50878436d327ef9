//! Curve files read in a child process: `pelage groom --guides` and `pelage render
//! --hair-curves` run `pelage read-curves FILE` (hidden) and take its hairs from its standard
//! output. openusd 0.6's binary (`.usdc`) reader sizes buffers by counts in the file before it
//! checks them, and a failed allocation aborts a Rust process (it is not a panic, so the reader
//! cannot catch it): a corrupt or crafted file would end the command with no word of which file
//! or why. In a child, an abort is the child's: the command reports it, naming the file, and
//! exits 1. The child's address space is capped (`ulimit -v`, where a POSIX shell is found) so
//! that a count the machine could satisfy is refused too instead of filling memory.
//!
//! The child writes one JSON line (the reader's notes, the prims read, the hair count), then
//! each hair as little-endian binary: point count (u32), points (3 x f32 each), widths (f32
//! each), flags (u8: 1 root UV, 2 colour, 4 guide), root UV (2 x f32), colour (3 x f32), group
//! (u32).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{Context, bail};
use clap::Args;
use glam::{Vec2, Vec3};
use pelage_curves::{Hair, HairSet, ReadOptions};

#[derive(Debug, Args)]
pub struct ReadCurvesArgs {
    /// The curve file (USD).
    pub file: PathBuf,
}

#[derive(serde::Serialize, serde::Deserialize)]
struct Header {
    notes: Vec<String>,
    prims: Vec<String>,
    hairs: u64,
}

/// The child: reads `args.file` and writes its hairs to standard output.
pub fn run(args: ReadCurvesArgs) -> anyhow::Result<()> {
    let set = pelage_curves::read_usd(&args.file, &ReadOptions::default())?;
    let mut out = Vec::new();
    let header = Header {
        notes: set.notes,
        prims: set.prims,
        hairs: set.hairs.len() as u64,
    };
    serde_json::to_writer(&mut out, &header)?;
    out.push(b'\n');
    for h in &set.hairs {
        out.extend((h.points.len() as u32).to_le_bytes());
        for p in &h.points {
            for c in p.to_array() {
                out.extend(c.to_le_bytes());
            }
        }
        for w in &h.widths {
            out.extend(w.to_le_bytes());
        }
        let flags = u8::from(h.root_uv.is_some())
            | (u8::from(h.color.is_some()) << 1)
            | (u8::from(h.guide) << 2);
        out.push(flags);
        for c in h.root_uv.unwrap_or_default().to_array() {
            out.extend(c.to_le_bytes());
        }
        for c in h.color.unwrap_or_default().to_array() {
            out.extend(c.to_le_bytes());
        }
        out.extend(h.group.to_le_bytes());
    }
    let mut stdout = std::io::stdout().lock();
    stdout.write_all(&out)?;
    stdout.flush()?;
    Ok(())
}

/// A cursor over the child's bytes; `None` past the end.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, rest) = self.0.split_at_checked(N)?;
        self.0 = rest;
        head.try_into().ok()
    }
    fn u32(&mut self) -> Option<u32> {
        self.take::<4>().map(u32::from_le_bytes)
    }
    fn f32(&mut self) -> Option<f32> {
        self.take::<4>().map(f32::from_le_bytes)
    }
}

/// The hairs the child wrote (`None`: not what a child writes).
fn decode(bytes: &[u8], source: &str) -> Option<HairSet> {
    let end = bytes.iter().position(|&b| b == b'\n')?;
    let header: Header = serde_json::from_slice(&bytes[..end]).ok()?;
    let mut b = Bytes(&bytes[end + 1..]);
    let mut hairs = Vec::new();
    for _ in 0..header.hairs {
        let n = b.u32()? as usize;
        // Each point is 16 bytes of what follows: a count past them is not the child's.
        if n > b.0.len() / 16 {
            return None;
        }
        let mut points = Vec::with_capacity(n);
        for _ in 0..n {
            points.push(Vec3::new(b.f32()?, b.f32()?, b.f32()?));
        }
        let widths = (0..n).map(|_| b.f32()).collect::<Option<Vec<f32>>>()?;
        let flags = b.take::<1>()?[0];
        let uv = Vec2::new(b.f32()?, b.f32()?);
        let color = Vec3::new(b.f32()?, b.f32()?, b.f32()?);
        hairs.push(Hair {
            points,
            widths,
            root_uv: (flags & 1 != 0).then_some(uv),
            color: (flags & 2 != 0).then_some(color),
            group: b.u32()?,
            guide: flags & 4 != 0,
        });
    }
    b.0.is_empty().then(|| HairSet {
        hairs,
        notes: header.notes,
        source: source.to_owned(),
        prims: header.prims,
    })
}

/// The most address space the child may take: 2 GiB, or 40 times the file where that is more.
fn memory_cap_kib(path: &Path) -> u64 {
    let size = std::fs::metadata(path).map_or(0, |m| m.len());
    (size.saturating_mul(40) / 1024).max(2 * 1024 * 1024)
}

/// Reads the curves of `path` in a child `pelage read-curves` (see the module's documentation).
pub fn read_curves(path: &Path) -> anyhow::Result<HairSet> {
    // A missing or unreadable file is said here, as any input is.
    std::fs::File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let exe = std::env::current_exe().context("finding pelage's own executable")?;
    let sh = Path::new("/bin/sh");
    let mut command = if sh.exists() {
        let mut c = Command::new(sh);
        c.arg("-c")
            .arg(r#"ulimit -v "$1" 2>/dev/null; shift; exec "$@""#)
            .arg("sh")
            .arg(memory_cap_kib(path).to_string())
            .arg(&exe);
        c
    } else {
        Command::new(&exe)
    };
    let output = command
        .arg("read-curves")
        .arg(path)
        .env("RUST_BACKTRACE", "0")
        .stdin(Stdio::null())
        .output()
        .context("starting the curve reader")?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() {
        // The child's own error names the file; an abort names nothing, so it is said here.
        if let Some(e) = stderr.lines().find_map(|l| l.strip_prefix("error: ")) {
            bail!("{e}");
        }
        let last =
            (stderr.lines().rev()).find(|l| !l.trim().is_empty() && !l.starts_with("note: "));
        bail!(
            "{}: the USD reader died on this file ({}{}): a corrupt or crafted file (openusd \
             0.6 sizes a binary .usdc's buffers by counts in the file before checking them)",
            path.display(),
            output.status,
            last.map(|l| format!("; {l}")).unwrap_or_default()
        );
    }
    decode(&output.stdout, &path.display().to_string()).with_context(|| {
        format!(
            "{}: the curve reader's output could not be read back",
            path.display()
        )
    })
}
