//! A long session's memory over time, for `scripts/soak`: with `PELAGE_SOAK_LOG=FILE` set,
//! `pelage view` and `pelage demo` append one line every `PELAGE_SOAK_EVERY` frames (default
//! 50): the frame number, the process's resident memory in KiB (Linux's `/proc/self/status`;
//! 0 elsewhere) and the GPU objects wgpu holds alive (buffers, textures, texture views, bind
//! groups, pipelines; `-` where the backend keeps no report). Without the variable nothing is
//! measured or written.

use std::io::Write;

use pelage_render::GpuContext;

/// Where the samples go, when asked for.
pub struct SoakLog {
    file: Option<std::fs::File>,
    every: u64,
}

impl SoakLog {
    /// The log `PELAGE_SOAK_LOG` names (created, or appended to), or none. A file that cannot
    /// be opened is said once on stderr and the session goes on without it.
    pub fn from_env() -> SoakLog {
        let every = std::env::var("PELAGE_SOAK_EVERY")
            .ok()
            .and_then(|v| v.parse::<u64>().ok())
            .filter(|&n| n > 0)
            .unwrap_or(50);
        let file = std::env::var_os("PELAGE_SOAK_LOG").and_then(|path| {
            let opened = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&path);
            match opened {
                Ok(mut f) => {
                    let _ = writeln!(
                        f,
                        "# frame rss_kib buffers textures texture_views bind_groups pipelines"
                    );
                    Some(f)
                }
                Err(e) => {
                    eprintln!("warning: PELAGE_SOAK_LOG {}: {e}", path.to_string_lossy());
                    None
                }
            }
        });
        SoakLog { file, every }
    }

    /// Records frame `frame` when it is one of the sampled ones.
    pub fn frame(&mut self, frame: u64, ctx: &GpuContext) {
        let Some(file) = self.file.as_mut() else {
            return;
        };
        if !frame.is_multiple_of(self.every) {
            return;
        }
        let gpu = match ctx.resources() {
            Some(r) => format!(
                "{} {} {} {} {}",
                r.buffers, r.textures, r.texture_views, r.bind_groups, r.pipelines
            ),
            None => "- - - - -".into(),
        };
        let _ = writeln!(file, "{frame} {} {gpu}", resident_kib().unwrap_or(0));
    }
}

impl SoakLog {
    /// Notes that a viewer script has done `steps` steps by frame `frame` (a `# steps` line),
    /// so that a soak can tell its warm-up from the session after it.
    pub fn steps_done(&mut self, steps: usize, frame: u64) {
        if let Some(file) = self.file.as_mut() {
            let _ = writeln!(file, "# steps {steps} at frame {frame}");
        }
    }
}

/// The process's resident memory, KiB (`VmRSS`), where the system says it.
fn resident_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
