//! The runner of pelage's `harness = false` test binaries: the GPU tests and the CLI tests that
//! render. Each test says what it needs ([`Needs`]); a test whose need this machine lacks (no
//! usable GPU adapter, no X display) is reported as *ignored*, with the reason, never as
//! passed; with `CI=true` it fails instead. Filters, `--list`, `--exact`, `--test-threads`,
//! `--format` and the summary line (`test result: ok. N passed; M failed; K ignored; ...`) are
//! libtest's, through libtest-mimic.
//!
//! A binary lists its tests with [`tests!`](crate::tests) and hands them to [`run`] with a
//! probe that tells whether an adapter is there: [`gpu_probe`] (the shared in-process device of
//! [`crate::with_gpu`]) or [`cli_probe`] (`pelage adapters`).

use libtest_mimic::{Arguments, Completion, Failed, Trial};
use std::process::ExitCode;
use std::sync::{Arc, OnceLock};

/// What a test needs from the machine besides the build.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// Runs anywhere.
    Nothing,
    /// A usable GPU adapter (a software one such as lavapipe counts).
    Adapter,
    /// An adapter and an X display (the viewer's window).
    Display,
    /// An adapter and a browser to drive: Chromium, Node.js with Playwright, and the built
    /// web page (see [`crate::browser_missing`]).
    Browser,
}

/// One test: its name (`module::function`, as libtest names them), what it needs, its body.
/// The body fails by panicking, as a `#[test]` does.
#[derive(Debug, Clone, Copy)]
pub struct Test {
    /// The function's full path (`module_path!()` and its name); reported without the crate.
    pub name: &'static str,
    /// What the machine must have for the test to run rather than be ignored.
    pub needs: Needs,
    /// The body; it fails by panicking.
    pub run: fn(),
}

/// `tests!(Adapter: a, b, c)`: the functions `a`, `b`, `c` of this module as a `&[Test]` that
/// need an adapter (`Nothing`, `Adapter` or `Display`, see [`Needs`]). A test function left
/// out of every list is dead code, which the lints refuse: no test is forgotten silently.
#[macro_export]
macro_rules! tests {
    ($needs:ident: $($f:ident),+ $(,)?) => {
        &[$($crate::harness::Test {
            name: concat!(module_path!(), "::", stringify!($f)),
            needs: $crate::harness::Needs::$needs,
            run: $f,
        }),+]
    };
}

/// A requirement a test found missing only once running: the glTF sample models, which live
/// beside the checkout ([`crate::gltf_assets`] raises it with `std::panic::panic_any`). The
/// harness reports the test as ignored with the reason, or with `CI=true` as failed, as it does
/// a test whose adapter is missing.
#[derive(Debug, Clone)]
pub struct Missing(pub String);

/// What a probe found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Adapter {
    /// An adapter, described.
    Found(String),
    /// None; why (the first line of the "no usable GPU adapter" message).
    Missing(String),
}

/// Runs `groups` of tests with the command line's libtest options and returns the exit code
/// (non-zero when a test failed). `probe` runs at most once, when the first test that needs an
/// adapter starts, so a run filtered down to tests that need nothing never touches the GPU.
pub fn run(probe: impl Fn() -> Adapter + Send + Sync + 'static, groups: &[&[Test]]) -> ExitCode {
    let args = Arguments::from_args();
    // A `Missing` requirement is reported by the harness, not as a panic.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if info.payload().downcast_ref::<Missing>().is_none() {
            default_hook(info);
        }
    }));
    let probe = Arc::new(Probe {
        found: OnceLock::new(),
        probe: Box::new(probe),
    });
    let trials = groups
        .iter()
        .flat_map(|g| g.iter())
        .map(|test| {
            let probe = probe.clone();
            let test = *test;
            Trial::ignorable_test(short_name(test.name), move || run_one(&probe, test))
        })
        .collect();
    libtest_mimic::run(&args, trials).exit_code()
}

/// `gpu::basic::lit_sphere` -> `basic::lit_sphere`: libtest leaves out the crate's name.
fn short_name(path: &str) -> &str {
    path.split_once("::").map_or(path, |(_, rest)| rest)
}

struct Probe {
    found: OnceLock<Adapter>,
    probe: Box<dyn Fn() -> Adapter + Send + Sync>,
}

impl Probe {
    fn adapter(&self) -> &Adapter {
        self.found.get_or_init(|| {
            let found = (self.probe)();
            match &found {
                Adapter::Found(a) => eprintln!("tests that need a GPU adapter run on {a}"),
                Adapter::Missing(why) => eprintln!(
                    "\n*** {why}: the tests that need one are IGNORED (with CI=true they fail). \
                     Install a driver (scripts/setup installs Mesa's lavapipe). ***\n"
                ),
            }
            found
        })
    }
}

/// What the machine lacks for `needs`, if anything.
fn missing(probe: &Probe, needs: Needs) -> Option<String> {
    if needs == Needs::Nothing {
        return None;
    }
    if let Adapter::Missing(why) = probe.adapter() {
        return Some(why.clone());
    }
    if needs == Needs::Browser {
        return crate::browser_missing();
    }
    let display = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty());
    (needs == Needs::Display && !display)
        .then(|| "no X display (DISPLAY is not set; scripts/test starts Xvfb)".to_owned())
}

fn run_one(probe: &Probe, test: Test) -> Result<Completion, Failed> {
    let lacking = |why: String| -> Result<Completion, Failed> {
        if crate::in_ci() {
            return Err(
                format!("CI is set, so a missing requirement fails the test: {why}").into(),
            );
        }
        Ok(Completion::ignored_with(why))
    };
    if let Some(why) = missing(probe, test.needs) {
        return lacking(why);
    }
    match std::panic::catch_unwind(test.run) {
        Ok(()) => Ok(Completion::Completed),
        Err(payload) => match payload.downcast::<Missing>() {
            Ok(m) => lacking(m.0),
            Err(other) => std::panic::resume_unwind(other),
        },
    }
}

/// The probe of the GPU test binary: the shared headless context of [`crate::with_gpu`],
/// made once (any failure other than a missing adapter panics, failing the test that asked).
pub fn gpu_probe() -> Adapter {
    match crate::shared_context() {
        Ok(ctx) => Adapter::Found(
            ctx.lock()
                .unwrap_or_else(|p| p.into_inner())
                .choice
                .to_string(),
        ),
        Err(why) => Adapter::Missing(why.clone()),
    }
}

/// The probe of the CLI test binaries: `pelage adapters`, so the tests see exactly the adapters
/// the command line sees (same environment, same choice). No adapter is its exit code 3 with
/// "no usable GPU adapter" on stderr; any other failure panics.
pub fn cli_probe(pelage: &str) -> Adapter {
    let o = std::process::Command::new(pelage)
        .arg("adapters")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {pelage} adapters: {e}"));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    if o.status.success() {
        // The first line is the preferred adapter, marked `*`.
        let first = stdout.lines().next().unwrap_or_default();
        return Adapter::Found(first.trim_start_matches(['*', ' ']).to_owned());
    }
    if is_no_adapter(o.status.code(), &stderr) {
        return Adapter::Missing(no_adapter_line(&stderr));
    }
    panic!("{pelage} adapters failed ({}):\n{stderr}", o.status);
}

/// True when a `pelage` run reports that there is no usable adapter: exit code 3 and the
/// message. Exit code 2 is also accepted while older builds are around: it was the code for
/// this case before it was moved off clap's usage-error code (which is 2).
pub fn is_no_adapter(code: Option<i32>, stderr: &str) -> bool {
    matches!(code, Some(3) | Some(2)) && stderr.contains("no usable GPU adapter")
}

/// The line of `stderr` that says there is no adapter (for the ignore reason).
fn no_adapter_line(stderr: &str) -> String {
    let line = stderr
        .lines()
        .find(|l| l.contains("no usable GPU adapter"))
        .unwrap_or("no usable GPU adapter");
    let line = line.trim();
    // `Error: no usable GPU adapter (...).` -> `no usable GPU adapter (...)`.
    let line = line.find("no usable").map_or(line, |i| &line[i..]);
    line.trim_end_matches('.').to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_lose_the_crate() {
        assert_eq!(short_name("gpu::basic::lit_sphere"), "basic::lit_sphere");
        assert_eq!(
            short_name("render_cli::help_and_version"),
            "help_and_version"
        );
    }

    #[test]
    fn no_adapter_is_exit_3_or_2_with_the_message() {
        let msg = "Error: no usable GPU adapter (searched all backends).\n  install ...";
        assert!(is_no_adapter(Some(3), msg));
        assert!(is_no_adapter(Some(2), msg));
        assert!(!is_no_adapter(Some(1), msg));
        assert!(!is_no_adapter(
            Some(2),
            "error: unexpected argument '--frob'"
        ));
        assert_eq!(
            no_adapter_line(msg),
            "no usable GPU adapter (searched all backends)"
        );
    }

    fn pass() {}

    fn lacks_the_models() {
        std::panic::panic_any(Missing("no glTF sample models at /x".into()));
    }

    fn fails() {
        panic!("a real failure");
    }

    #[test]
    fn a_requirement_found_missing_while_running_is_ignored_or_fails_under_ci() {
        let probe = Probe {
            found: OnceLock::from(Adapter::Found("lavapipe".into())),
            probe: Box::new(|| unreachable!("the probe result is given")),
        };
        let t = |run: fn()| Test {
            name: "x",
            needs: Needs::Nothing,
            run,
        };
        match run_one(&probe, t(lacks_the_models)) {
            Err(e) => {
                assert!(crate::in_ci(), "failed outside CI: {e:?}");
                assert!(
                    format!("{e:?}").contains("no glTF sample models at /x"),
                    "{e:?}"
                );
            }
            Ok(Completion::Ignored { reason }) => {
                assert!(!crate::in_ci(), "ignored under CI");
                assert!(reason.unwrap().contains("no glTF sample models at /x"));
            }
            Ok(Completion::Completed) => panic!("reported as passed"),
        }
        // Any other panic is the test's failure, passed on as it was.
        let other = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_one(&probe, t(fails)).is_ok()
        }));
        let payload = other.expect_err("the panic goes on");
        assert_eq!(payload.downcast_ref::<&str>(), Some(&"a real failure"));
    }

    #[test]
    fn a_missing_requirement_is_named() {
        let probe = |found: Adapter| Probe {
            found: OnceLock::from(found),
            probe: Box::new(|| unreachable!("the probe result is given")),
        };
        let none = probe(Adapter::Missing("no usable GPU adapter (x)".into()));
        assert_eq!(missing(&none, Needs::Nothing), None);
        assert_eq!(
            missing(&none, Needs::Adapter).as_deref(),
            Some("no usable GPU adapter (x)")
        );
        assert_eq!(
            missing(&none, Needs::Display).as_deref(),
            Some("no usable GPU adapter (x)")
        );
        let some = probe(Adapter::Found("lavapipe".into()));
        assert_eq!(missing(&some, Needs::Adapter), None);
        let t: &[Test] = crate::tests!(Adapter: pass);
        assert_eq!(t[0].name, "pelage_test::harness::tests::pass");
        assert_eq!(t[0].needs, Needs::Adapter);
    }
}
