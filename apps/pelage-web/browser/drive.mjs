// Drives the built page (out/web) in headless Chromium and writes what it saw to OUT:
//   node apps/pelage-web/browser/drive.mjs --dir out/web --out DIR [--glb FILE] [--docs PNG]
//       [--chromium PATH]
// It serves DIR on 127.0.0.1, loads the page with WebGPU (SwiftShader where there is no GPU),
// pauses the clip at 0 s, waits for frames, and takes the canvas: with fur (fur.png), without
// (nofur.png), after a density/curl re-bake through the sliders (rebaked.png), scrubbed to
// 0.5 s (scrubbed.png), dragged (orbited.png), wheeled (zoomed.png) and pinched
// (pinched.png), with a .glb opened through the file picker (glb.png), a length stroke on it
// (brushed.png) and its groomed .glb downloaded (report.brushed, OUT/groomed.glb), a broken file dropped
// on it (report.brokenDrop), the same .glb from a link (?model=, report.linked) and a link to
// nothing, the page without WebGPU (nowebgpu.png) or without an adapter, and
// compiles every shader on shaders.html (report.shaders). With --docs, first a picture of the
// whole page walking. The
// checks are made by the Rust test that runs this (apps/pelage-web/tests/browser.rs), from
// OUT/report.json and the PNGs. Exits non-zero when the page could not be driven.

import { chromium } from "playwright-core";
import http from "node:http";
import fs from "node:fs";
import path from "node:path";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => {
    if (a.startsWith("--")) acc.push([a.slice(2), all[i + 1]]);
    return acc;
  }, []),
);
const dir = path.resolve(args.dir ?? "out/web");
const out = path.resolve(args.out ?? "out/web-test");
const executablePath = args.chromium ?? "/usr/bin/chromium";
// Frames to wait for after each change (the first frames after a change compile pipelines).
const SETTLE_FRAMES = 3;
const TIMEOUT_MS = Number(args.timeout ?? 300000);
fs.mkdirSync(out, { recursive: true });

const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".wasm": "application/wasm" };
const server = http.createServer((req, res) => {
  const url = new URL(req.url, "http://localhost");
  // The --glb file is also served as /model/NAME (for the page's ?model=URL).
  const model = args.glb && url.pathname === `/model/${path.basename(args.glb)}`;
  const file = model
    ? path.resolve(args.glb)
    : path.join(dir, url.pathname === "/" ? "index.html" : decodeURIComponent(url.pathname));
  if ((!model && !file.startsWith(dir)) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
    res.writeHead(404).end();
    return;
  }
  res.writeHead(200, { "content-type": types[path.extname(file)] ?? "application/octet-stream" });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, "127.0.0.1", r));
const base = `http://127.0.0.1:${server.address().port}/`;

const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: [
    // WebGPU on SwiftShader's Vulkan where there is no GPU; without the Vulkan feature the
    // canvas never presents (it stays white).
    "--enable-features=Vulkan", "--use-vulkan=swiftshader", "--use-angle=swiftshader",
    "--enable-unsafe-webgpu", "--no-sandbox", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--disable-quic",
  ],
});
const report = { console: [] };
const log = (m) => console.log(`drive: ${m}`);

async function open(context, query = "") {
  const page = await context.newPage();
  page.on("console", (m) => report.console.push(`${m.type()}: ${m.text()}`));
  page.on("pageerror", (e) => report.console.push(`pageerror: ${e.message}`));
  const started = Date.now();
  await page.goto(`${base}${query}`);
  await page.waitForFunction(() => window.pelage && window.pelage.state !== "loading", null, { timeout: TIMEOUT_MS });
  return { page, started };
}

// Waits until `n` more frames were drawn than now, then a screenshot of the canvas to `name`.
async function settle(page, n = SETTLE_FRAMES) {
  const from = await page.evaluate(() => window.pelage.frames);
  await page.waitForFunction(
    (f) => window.pelage.frames >= f || window.pelage.state !== "running",
    from + n,
    { timeout: TIMEOUT_MS, polling: 100 },
  );
}
async function shot(page, name) {
  await page.locator("#canvas").screenshot({ path: path.join(out, name), timeout: TIMEOUT_MS });
}
async function setControl(page, id, value) {
  await page.evaluate(([id, value]) => {
    const el = document.getElementById(id);
    if (el.type === "checkbox") el.checked = value;
    else el.value = String(value);
    el.dispatchEvent(new Event("input"));
    el.dispatchEvent(new Event("change"));
  }, [id, value]);
}

let failed = null;
try {
  // 0. A picture of the page for the docs (--docs FILE): larger, full resolution, walking.
  if (args.docs) {
    const docs = await browser.newContext({ viewport: { width: 1200, height: 640 }, deviceScaleFactor: 1 });
    const { page } = await open(docs);
    await page.evaluate(() => {
      document.getElementById("scale").value = "1";
      document.getElementById("scale").dispatchEvent(new Event("change"));
    });
    await settle(page, 20);
    await page.screenshot({ path: args.docs, timeout: TIMEOUT_MS });
    log(`wrote ${args.docs}`);
    await docs.close();
  }

  // 1. The page with WebGPU: the creature walking, then paused at 0 s.
  const context = await browser.newContext({ viewport: { width: 800, height: 450 }, deviceScaleFactor: 1, hasTouch: true });
  const { page, started } = await open(context);
  const state = await page.evaluate(() => window.pelage.state);
  report.state = state;
  if (state !== "running") throw new Error(`the page did not start: ${await page.evaluate(() => window.pelage.error)}`);
  await page.waitForFunction(() => window.pelage.firstFrameMs !== null, null, { timeout: TIMEOUT_MS });
  report.firstFrameMs = await page.evaluate(() => window.pelage.firstFrameMs);
  report.wallToFirstFrameMs = Date.now() - started;
  log(`first frame drawn ${report.firstFrameMs.toFixed(0)} ms after the page was opened`);
  // The status line's figures over the first frames after it (where a negative frame time was
  // once seen): the mean frame time and the line itself, a few times.
  report.statusSamples = [];
  for (let i = 0; i < 4; i++) {
    await settle(page, 3);
    report.statusSamples.push(
      await page.evaluate(() => ({ meanFrameMs: window.pelage.meanFrameMs, text: document.getElementById("status").textContent })),
    );
  }
  await settle(page, 10);
  // Frame time walking, after the first frames (which compile the pipelines).
  const [f0, t0] = await page.evaluate(() => [window.pelage.frames, performance.now()]);
  await settle(page, 10);
  const [f1, t1] = await page.evaluate(() => [window.pelage.frames, performance.now()]);
  report.walkingFrameMs = (t1 - t0) / (f1 - f0);
  report.walking = await page.evaluate(() => JSON.parse(window.pelage.page.report()));
  report.defaultScale = await page.evaluate(() => document.getElementById("scale").value);
  log(`walking at ${report.defaultScale * 100}% resolution: ${report.walkingFrameMs.toFixed(0)} ms a frame`);
  await page.screenshot({ path: path.join(out, "page.png"), timeout: TIMEOUT_MS });
  await page.evaluate(() => {
    document.getElementById("scale").value = "1";
    document.getElementById("scale").dispatchEvent(new Event("change"));
    document.getElementById("play").click();
    window.pelage.page.seek(0);
  });
  await settle(page);
  report.canvas = await page.evaluate(() => [document.getElementById("canvas").width, document.getElementById("canvas").height]);
  report.paused = await page.evaluate(() => JSON.parse(window.pelage.page.report()));
  await shot(page, "fur.png");

  // 2. The fur switched off through the panel's checkboxes.
  for (const id of ["shells", "fins", "strands"]) await setControl(page, id, false);
  await settle(page);
  report.nofur = await page.evaluate(() => JSON.parse(window.pelage.page.report()));
  await shot(page, "nofur.png");
  for (const id of ["shells", "fins", "strands"]) await setControl(page, id, true);

  // 3. A re-bake through the sliders (density and curl are bake parameters).
  const bakes = await page.evaluate(() => window.pelage.bakes);
  await setControl(page, "density", 4000);
  await setControl(page, "curl", 3);
  await page.waitForFunction((b) => window.pelage.bakes >= b + 1, bakes, { timeout: TIMEOUT_MS });
  await settle(page);
  report.rebaked = await page.evaluate(() => JSON.parse(window.pelage.page.report()));
  report.bakeMs = await page.evaluate(() => window.pelage.lastBakeMs);
  log(`re-bake ${report.bakeMs.toFixed(0)} ms`);
  await shot(page, "rebaked.png");

  // 4. A person's hands: scrub the timeline, drag to orbit, wheel to zoom. At a quarter of
  // the resolution (the element's screenshots keep their size): close up, full-size frames
  // take seconds each on a software GPU.
  await setControl(page, "scale", "0.25");
  await setControl(page, "time", 0.5);
  await settle(page);
  report.scrubbed = await page.evaluate(() => JSON.parse(window.pelage.page.report()));
  await shot(page, "scrubbed.png");
  const box = await page.locator("#canvas").boundingBox();
  const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(cx + 16 * i, cy + 3 * i);
  await page.mouse.up();
  await settle(page);
  await shot(page, "orbited.png");
  await page.mouse.move(cx, cy);
  await page.mouse.wheel(0, -400);
  await settle(page);
  await shot(page, "zoomed.png");
  // Two fingers spreading apart (touch events through the DevTools protocol): a pinch zoom.
  const cdp = await context.newCDPSession(page);
  const touch = (type, spread) => cdp.send("Input.dispatchTouchEvent", {
    type,
    touchPoints: type === "touchEnd" ? [] : [
      { x: cx - spread, y: cy, id: 1 },
      { x: cx + spread, y: cy, id: 2 },
    ],
  });
  await touch("touchStart", 20);
  for (let i = 1; i <= 8; i++) await touch("touchMove", 20 + 12 * i);
  await touch("touchEnd", 0);
  await settle(page);
  await shot(page, "pinched.png");

  // 5. A .glb through the file picker; a length stroke on it and its groomed .glb downloaded
  // (the built-in creature has no file: its download button is disabled).
  report.downloadDisabledForCreature = await page.evaluate(() => document.getElementById("download").disabled);
  if (args.glb) {
    await page.locator("#file").setInputFiles(args.glb);
    const name = path.basename(args.glb);
    await page.waitForFunction((n) => JSON.parse(window.pelage.page.report()).subject === n, name, { timeout: TIMEOUT_MS });
    await settle(page);
    report.glb = await page.evaluate(() => JSON.parse(window.pelage.page.report()));
    await shot(page, "glb.png");
    await setControl(page, "brush", "length");
    await setControl(page, "brush_value", 0.3);
    await setControl(page, "brush_radius", 0.25);
    await page.mouse.move(cx - 60, cy);
    await page.mouse.down();
    for (let i = 1; i <= 12; i++) await page.mouse.move(cx - 60 + 10 * i, cy);
    await page.mouse.up();
    await setControl(page, "brush", "off");
    await settle(page);
    await shot(page, "brushed.png");
    const downloading = page.waitForEvent("download", { timeout: TIMEOUT_MS });
    await page.click("#download", { timeout: TIMEOUT_MS });
    const download = await downloading;
    const file = path.join(out, "groomed.glb");
    await download.saveAs(file);
    report.brushed = {
      report: await page.evaluate(() => JSON.parse(window.pelage.page.report())),
      downloads: await page.evaluate(() => window.pelage.downloads),
      name: download.suggestedFilename(),
      file,
    };
    log(`brushed: ${report.brushed.report.strokes} stroke(s), downloaded ${report.brushed.name}`);
  }
  report.errors = await page.evaluate(() => window.pelage.error);
  // A broken file dropped on the view: the page names it and keeps the subject.
  const dropped = await page.evaluateHandle(() => {
    const t = new DataTransfer();
    t.items.add(new File([new TextEncoder().encode("glTF not really a binary glTF")], "broken.glb"));
    return t;
  });
  await page.dispatchEvent("#view", "drop", { dataTransfer: dropped });
  await page.waitForFunction(() => !document.getElementById("message").hidden, null, { timeout: TIMEOUT_MS });
  report.brokenDrop = await page.evaluate(() => ({
    message: document.getElementById("message").textContent,
    subject: JSON.parse(window.pelage.page.report()).subject,
    state: window.pelage.state,
  }));
  await page.close();

  // 6. A model from a link (?model=URL), and a link to nothing.
  if (args.glb) {
    const name = path.basename(args.glb);
    const { page: linked } = await open(context, `?model=model/${name}`);
    await linked.waitForFunction(
      (n) => window.pelage && window.pelage.page && JSON.parse(window.pelage.page.report()).subject === n,
      name,
      { timeout: TIMEOUT_MS },
    );
    report.linked = await linked.evaluate(() => JSON.parse(window.pelage.page.report()));
    await linked.goto(`${base}?model=model/missing.glb`);
    await linked.waitForFunction(() => window.pelage && window.pelage.error, null, { timeout: TIMEOUT_MS });
    report.linkedMissing = await linked.evaluate(() => ({ message: window.pelage.error, state: window.pelage.state }));
    await linked.close();
  }

  // 7. Every shader pelage composes, compiled by the browser's WGSL compiler.
  const shaders = await context.newPage();
  await shaders.goto(`${base}shaders.html`);
  await shaders.waitForFunction(() => window.shaderCheck && window.shaderCheck.done, null, { timeout: TIMEOUT_MS });
  report.shaders = await shaders.evaluate(() => window.shaderCheck);
  log(`shaders: ${report.shaders.modules} modules, ${report.shaders.failures.length} failed`);
  await context.close();

  // 8. The page where the browser has no WebGPU.
  const bare = await browser.newContext({ viewport: { width: 800, height: 450 } });
  await bare.addInitScript(() => {
    Object.defineProperty(Navigator.prototype, "gpu", { get: () => undefined, configurable: true });
  });
  const { page: nogpu } = await open(bare);
  report.nowebgpu = await nogpu.evaluate(() => ({
    state: window.pelage.state,
    message: document.getElementById("message").textContent,
    visible: !document.getElementById("message").hidden,
  }));
  await nogpu.screenshot({ path: path.join(out, "nowebgpu.png"), timeout: TIMEOUT_MS });
  await bare.close();

  // 9. WebGPU there, but no adapter for it (a blocked or missing GPU).
  const blocked = await browser.newContext({ viewport: { width: 800, height: 450 } });
  await blocked.addInitScript(() => {
    if (navigator.gpu) navigator.gpu.requestAdapter = async () => null;
  });
  const { page: noadapter } = await open(blocked);
  report.noadapter = await noadapter.evaluate(() => ({
    state: window.pelage.state,
    message: document.getElementById("message").textContent,
    visible: !document.getElementById("message").hidden,
  }));
  await blocked.close();
} catch (e) {
  failed = e;
  report.failure = String(e.stack ?? e);
} finally {
  fs.writeFileSync(path.join(out, "report.json"), JSON.stringify(report, null, 2));
  await browser.close();
  server.close();
}
if (failed) {
  console.error(`drive: ${failed.stack ?? failed}`);
  console.error(report.console.slice(-20).join("\n"));
  process.exit(1);
}
log(`wrote ${out}`);
