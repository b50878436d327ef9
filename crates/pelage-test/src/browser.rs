//! What the browser test of the web page needs from the machine.

use crate::workspace_root;
use std::path::PathBuf;

/// The Chromium the browser test drives: `$PELAGE_CHROMIUM` when set and not empty, else
/// Debian's `/usr/bin/chromium`.
pub fn chromium() -> PathBuf {
    match std::env::var_os("PELAGE_CHROMIUM") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => PathBuf::from("/usr/bin/chromium"),
    }
}

/// What the browser test lacks on this machine, if anything: Chromium, Node.js, the page's
/// Playwright (`npm ci` in apps/pelage-web) or the built page (`out/web`, from scripts/web).
pub fn browser_missing() -> Option<String> {
    let root = workspace_root();
    let chromium = chromium();
    if !chromium.is_file() {
        return Some(format!(
            "no Chromium at {} (scripts/test installs Debian's chromium; PELAGE_CHROMIUM names another)",
            chromium.display()
        ));
    }
    let node = std::process::Command::new("node").arg("--version").output();
    if !node.is_ok_and(|o| o.status.success()) {
        return Some("no Node.js (`node`) to drive the browser".into());
    }
    let playwright = root.join("apps/pelage-web/node_modules/playwright-core");
    if !playwright.is_dir() {
        return Some(format!(
            "no Playwright at {} (bash scripts/web runs npm ci there)",
            playwright.display()
        ));
    }
    let page = root.join("out/web/index.html");
    if !page.is_file() {
        return Some(format!(
            "the page is not built: no {} (bash scripts/web)",
            page.display()
        ));
    }
    None
}
