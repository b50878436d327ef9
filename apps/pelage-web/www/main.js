// The page's script: checks for WebGPU, starts the wasm viewer on the canvas, runs the frame
// loop and connects the pointer, the panel and the timeline to it. State for scripts and tests
// is on window.pelage: {state, frames, firstFrameMs, meanFrameMs, bakes, lastBakeMs, error,
// report, adapter, strokes, downloads}.

import init, { start } from "./pelage_web.js";

const $ = (id) => document.getElementById(id);
const canvas = $("canvas");
const pelage = (window.pelage = {
  state: "loading", // loading | running | unsupported | failed
  frames: 0,
  firstFrameMs: null, // since the page was opened, once the GPU has drawn the first frame
  adapter: null,
  meanFrameMs: null, // over the last 30 frames
  bakes: 0,
  lastBakeMs: null,
  error: null,
  report: null,
  strokes: 0, // brush drags that changed the groom
  downloads: 0, // groomed .glb files handed to the browser
});

function show(text, state) {
  pelage.state = state;
  pelage.error = text;
  loading(null);
  if (state !== "running") {
    // Nothing to drive: the panel and the timeline are switched off with the canvas.
    for (const el of document.querySelectorAll("#panel fieldset, #timeline button, #timeline input")) {
      el.disabled = true;
    }
  }
  const m = $("message");
  m.textContent = text;
  m.hidden = false;
  $("status").textContent = text;
}

function status(text) {
  $("status").textContent = text;
}

// The line over the canvas while the page gets ready (null hides it).
function loading(text) {
  const l = $("loading");
  l.hidden = text === null;
  if (text !== null) l.textContent = text;
}

const params = new URLSearchParams(location.search);

// The canvas's backing size: its CSS size times the device pixel ratio and the chosen scale.
function sizeCanvas() {
  const scale = Number($("scale").value) * (window.devicePixelRatio || 1);
  const w = Math.max(1, Math.round(canvas.clientWidth * scale));
  const h = Math.max(1, Math.round(canvas.clientHeight * scale));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
  }
}

async function main() {
  const t0 = performance.now();
  if (!("gpu" in navigator) || !navigator.gpu) {
    show(
      "This browser does not offer WebGPU, which pelage draws with.\n" +
        "Use a current Chrome, Edge or Safari, or Firefox 141 or later; " +
        "on Linux, Chrome needs chrome://flags/#enable-unsafe-webgpu.",
      "unsupported",
    );
    return;
  }
  const adapter = await navigator.gpu.requestAdapter().catch(() => null);
  if (!adapter) {
    show(
      "This browser has WebGPU but no adapter for it (the GPU is blocked, disabled or " +
        "missing).\nTry enabling hardware acceleration, or another browser.",
      "unsupported",
    );
    return;
  }
  const info = adapter.info ?? {};
  pelage.adapter = ["WebGPU:", info.vendor, info.architecture, info.description].filter(Boolean).join(" ");
  // A software adapter (no GPU) draws a quarter of the pixels unless asked otherwise.
  const software = info.isFallbackAdapter || /swiftshader|llvmpipe|lavapipe/i.test(pelage.adapter);
  if (software && !params.has("scale")) $("scale").value = "0.25";
  if (params.has("scale")) $("scale").value = params.get("scale");
  loading("loading the engine…");
  status("loading the engine…");
  await init();
  sizeCanvas();
  loading("baking the fur and building the pipelines…");
  status("baking the fur and building the pipelines…");
  // Let the status paint before the long synchronous start.
  await new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));
  let page;
  try {
    page = await start(canvas);
  } catch (e) {
    show(`pelage could not start: ${e.message ?? e}`, "failed");
    return;
  }
  pelage.state = "running";
  pelage.page = page;
  const startMs = performance.now() - t0;
  connect(page);

  // The time of the previous frame, as requestAnimationFrame gives it. Its timestamps are when
  // their frame began, which can precede a performance.now() read before the first of them: the
  // first frame only sets the baseline, so no interval is ever measured across the two clocks
  // (that gave negative frame times in the status line).
  let last = null;
  let playing = true;
  const intervals = [];
  const frame = (now) => {
    sizeCanvas();
    const step = last === null ? 0 : Math.max(0, now - last);
    const dt = Math.min(step / 1000, 0.25);
    if (last !== null) {
      intervals.push(step);
      if (intervals.length > 30) intervals.shift();
      pelage.meanFrameMs = intervals.reduce((a, b) => a + b, 0) / intervals.length;
    }
    last = now;
    try {
      page.frame(dt);
    } catch (e) {
      show(`rendering failed: ${e.message ?? e}`, "failed");
      return;
    }
    pelage.frames += 1;
    if (pelage.frames === 1) {
      // The first frame counts once the GPU has drawn it, not when it was submitted.
      page.watch_gpu();
      loading("compiling the shaders for this GPU…");
      const waited = () => {
        if (!page.gpu_caught_up()) return setTimeout(waited, 2);
        pelage.firstFrameMs = performance.now();
        loading(null);
        console.log(
          `pelage: script at ${t0.toFixed(0)} ms, engine started ${startMs.toFixed(0)} ms later, ` +
            `first frame drawn ${pelage.firstFrameMs.toFixed(0)} ms after the page was opened`,
        );
      };
      waited();
    }
    if (pelage.frames % 10 === 1) {
      const r = JSON.parse(page.report());
      pelage.report = r;
      pelage.bakes = r.bakes;
      pelage.strokes = r.strokes;
      $("download").disabled = !r.downloadable;
      const bake = pelage.lastBakeMs === null ? "" : `, last bake ${pelage.lastBakeMs.toFixed(0)} ms`;
      const first = pelage.firstFrameMs === null ? "…" : pelage.firstFrameMs.toFixed(0);
      status(
        `${r.subject}: ${r.triangles} triangles, ${r.shells} shells, ${r.fins} fins, ` +
          `${r.strands} strands\n${pelage.meanFrameMs === null ? "…" : pelage.meanFrameMs.toFixed(0)} ms a frame, first frame ${first} ms` +
          `${bake}\n${pelage.adapter}`,
      );
    }
    const r = pelage.report;
    if (r && r.duration > 0) {
      const time = $("time");
      time.max = r.duration;
      if (playing && document.activeElement !== time) {
        time.value = (Number(time.value) + dt) % r.duration;
      }
      $("clock").textContent = `${Number(time.value).toFixed(2)} s`;
    }
    requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);

  $("play").addEventListener("click", () => {
    playing = !playing;
    page.set_playing(playing);
    $("play").textContent = playing ? "❚❚" : "▶";
    $("play").setAttribute("aria-label", playing ? "pause" : "play");
  });
  $("time").addEventListener("input", () => page.seek(Number($("time").value)));
  window.addEventListener("keydown", (e) => {
    if (e.code === "Space" && e.target === document.body) {
      e.preventDefault();
      $("play").click();
    }
  });
  // ?model=URL: a .glb to show instead of the creature (a link to send someone).
  if (params.has("model")) openUrl(page, params.get("model"));
}

// Fetches the .glb at `url` (relative to the page) and shows it.
async function openUrl(page, url) {
  const name = decodeURIComponent(url.split("/").pop() || url);
  status(`fetching ${name}…`);
  try {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`${name}: ${response.status} ${response.statusText}`);
    page.load_gltf(name, new Uint8Array(await response.arrayBuffer()));
  } catch (e) {
    show(`${e.message ?? e}`, "running");
  }
}

// The panel's controls, the pointer and the file picker.
function connect(page) {
  const controls = JSON.parse(page.controls());
  const fields = {
    shells: "checked", fins: "checked", strands: "checked",
    shell_count: "value", length: "value", density: "value", curl: "value",
  };
  const label = (id) => {
    const out = document.querySelector(`output[for=${id}]`);
    if (out) out.textContent = $(id).value;
  };
  for (const [id, prop] of Object.entries(fields)) {
    $(id)[prop] = controls[id];
    label(id);
    $(id).addEventListener("input", () => label(id));
    // Sliders apply when let go ("change"); checkboxes at once.
    $(id).addEventListener("change", () => apply(page, fields));
  }
  $("scale").addEventListener("change", sizeCanvas);
  window.addEventListener("resize", sizeCanvas);

  // The brush: its value and radius, and the download of the groomed .glb.
  for (const id of ["brush_value", "brush_radius"]) {
    label(id);
    $(id).addEventListener("input", () => label(id));
  }
  $("brush").addEventListener("change", () => {
    $("brush_value").disabled = $("brush").value !== "length";
  });
  $("brush_value").disabled = $("brush").value !== "length";
  $("download").addEventListener("click", () => download(page));

  // Orbit (drag), pan (right- or shift-drag), zoom (wheel, two-finger pinch); with a brush
  // on, a left-drag paints.
  const pointers = new Map();
  let pinch = null;
  const ndc = (e) => {
    const r = canvas.getBoundingClientRect();
    return [((e.clientX - r.left) / r.width) * 2 - 1, 1 - ((e.clientY - r.top) / r.height) * 2];
  };
  const brushError = (e) => {
    status(`${e.message ?? e}`);
    for (const p of pointers.values()) p.paint = false;
  };
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointerdown", (e) => {
    canvas.setPointerCapture(e.pointerId);
    const brush = $("brush").value;
    const paint = brush !== "off" && e.button === 0 && !e.shiftKey && pointers.size === 0;
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, button: e.button, shift: e.shiftKey, paint });
    pinch = null;
    if (paint) {
      const [x, y] = ndc(e);
      try {
        page.brush_begin(brush, Number($("brush_value").value), Number($("brush_radius").value), x, y);
      } catch (err) {
        brushError(err);
      }
    }
  });
  canvas.addEventListener("pointermove", (e) => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX;
    p.y = e.clientY;
    if (p.paint) {
      const [x, y] = ndc(e);
      try {
        page.brush_move(x, y);
      } catch (err) {
        brushError(err);
      }
    } else if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const d = Math.hypot(a.x - b.x, a.y - b.y);
      if (pinch !== null && d > 0) page.zoom(Math.log(d / pinch) / Math.log(1 / 0.9));
      pinch = d;
    } else if (p.button === 2 || p.button === 1 || p.shift) {
      page.pan(dx, dy, canvas.clientHeight);
    } else {
      page.orbit(dx, dy);
    }
  });
  const up = (e) => {
    const p = pointers.get(e.pointerId);
    if (p && p.paint) {
      page.brush_end();
      pelage.strokes = JSON.parse(page.report()).strokes;
    }
    pointers.delete(e.pointerId);
    pinch = null;
  };
  canvas.addEventListener("pointerup", up);
  canvas.addEventListener("pointercancel", up);
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    page.zoom(-e.deltaY / 100);
  }, { passive: false });

  const open = async (file) => {
    status(`opening ${file.name}…`);
    try {
      const bytes = new Uint8Array(await file.arrayBuffer());
      const t = performance.now();
      page.load_gltf(file.name, bytes);
      pelage.lastBakeMs = performance.now() - t;
      $("message").hidden = true;
    } catch (e) {
      show(`${e.message ?? e}`, "running");
      setTimeout(() => { $("message").hidden = true; }, 4000);
    }
  };
  $("file").addEventListener("change", () => $("file").files[0] && open($("file").files[0]));
  const view = $("view");
  view.addEventListener("dragover", (e) => { e.preventDefault(); $("drop").hidden = false; });
  view.addEventListener("dragleave", () => { $("drop").hidden = true; });
  view.addEventListener("drop", (e) => {
    e.preventDefault();
    $("drop").hidden = true;
    const file = e.dataTransfer.files[0];
    if (file) open(file);
  });
}

// Hands the opened .glb, with the painted groom and the current fur, to the browser as a
// download (a temporary object URL clicked through a temporary link).
function download(page) {
  let bytes;
  try {
    bytes = page.groomed_glb();
  } catch (e) {
    status(`${e.message ?? e}`);
    return;
  }
  const subject = (pelage.report && pelage.report.subject) || "model";
  const name = `${subject.replace(/\.(glb|gltf)$/i, "")}-groomed.glb`;
  const url = URL.createObjectURL(new Blob([bytes], { type: "model/gltf-binary" }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
  pelage.downloads += 1;
  status(`${name}: ${bytes.length} bytes`);
}

function apply(page, fields) {
  const c = {};
  for (const [id, prop] of Object.entries(fields)) {
    c[id] = prop === "checked" ? $(id).checked : Number($(id).value);
  }
  c.shell_count = Math.round(c.shell_count);
  c.density = Math.round(c.density);
  const t = performance.now();
  try {
    if (page.set_controls(JSON.stringify(c))) {
      pelage.lastBakeMs = performance.now() - t;
      console.log(`pelage: re-baked in ${pelage.lastBakeMs.toFixed(0)} ms`);
    }
    pelage.bakes = JSON.parse(page.report()).bakes;
  } catch (e) {
    status(`${e.message ?? e}`);
  }
}

main().catch((e) => show(`pelage could not start: ${e.message ?? e}`, "failed"));
