// The ssgi lab page: runs a technique's own interface-v1 WGSL (the prelude and source that
// `gpu/` composes, from lab.json) on the site's G-buffer through WebGPU, and has a worker
// (metrics.js) measure it against the ray-traced truth. Everything about a technique — its
// bindings, its parameter block's offsets, its patterns, its settings' ranges, its truth —
// comes from lab.json, which `ssgi lab` wrote from the registry and naga's reading of the
// shader; this file restates none of it.
//
// The page's state is mirrored as JSON in <pre id="lab-state"> for tests and scripts; URL
// parameters set the start: ?view=1&technique=gtao&set=radius=1&set=steps=4&probe=40,60
// (and &timeout=S, the seconds after which a pass is reported as hung; 20 by default).

const SENTINEL = 0x7fa55a5a;
// The most storage buffers a lab module binds (see main).
const NEEDED_STORAGE_BUFFERS = 10;
// A pass that has not finished after this long is reported as hung (`?timeout=S` sets it).
let PASS_TIMEOUT_MS = 20000;

const $ = (id) => document.getElementById(id);
const state = {
  done: false, ready: false, adapter: null, view: 0, technique: null, settings: {},
  truth: null, metrics: null, gpu_ms: null, runs: 0, errors: [], probe: null, message: null,
  edited: false, sequence: null,
};
let lab = null, device = null, worker = null;
const cache = new Map();
let current = null; // { technique, source }
let lastRun = null;  // { tested: Float32Array (RGB per pixel), truth, view }
let running = false, again = false, runId = 0;
let rsmFlux = null; // the maps' flux (the same for every view), for the probe's map

function publish() { $('lab-state').textContent = JSON.stringify(state); }

function fail(message) {
  state.message = message;
  state.done = true;
  const m = $('message');
  m.textContent = message;
  m.hidden = false;
  publish();
}

async function fetchOk(url) {
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new Error(`cannot load ${url} (${e.message}).`);
  }
  if (!response.ok) {
    throw new Error(`${url} is missing (${response.status}): this folder is not a complete lab site. Write it again with \`ssgi lab --scene S --out DIR\`.`);
  }
  return response;
}
const bytes = async (url) => {
  if (!cache.has(url)) cache.set(url, fetchOk(url).then((r) => r.arrayBuffer()));
  return cache.get(url);
};
const text = async (url) => (await fetchOk(url)).text();

function technique() { return lab.techniques.find((t) => t.name === state.technique); }
function view() {
  const q = state.sequence;
  return q && q.frame !== null ? lab.sequence.frames[q.frame] : lab.views[state.view];
}

// The matched truth of the current settings: the kind whose flags agree, at the occlusion
// radius where the kind depends on it (the site keys the others `any`).
function truthOf(t) {
  const choice = t.truths.find((c) => Object.entries(c.flags).every(([k, v]) => (state.settings[k] ? 1 : 0) === v));
  const byRadius = view().truths[choice.kind] ?? {};
  if (byRadius.any) return { kind: choice.kind, radius: null, files: byRadius.any };
  // The registry says what the truth is at: a radius fixed for the technique, or the value of
  // the setting it shares with the truth.
  const radius = choice.radius ?? (t.radius_setting ? state.settings[t.radius_setting] : undefined);
  return { kind: choice.kind, radius, files: byRadius[String(radius)] };
}

// The parameter block packed at naga's offsets, little-endian.
function packParams(t) {
  const data = new DataView(new ArrayBuffer(t.params_size));
  for (const p of t.params) {
    const v = state.settings[p.name] ?? p.value;
    const x = typeof v === 'boolean' ? (v ? 1 : 0) : Number(v);
    if (p.type === 'f32') data.setFloat32(p.offset, x, true);
    else if (p.type === 'u32') data.setUint32(p.offset, x >>> 0, true);
    else data.setInt32(p.offset, x | 0, true);
  }
  return data.buffer;
}

function buffer(data, usage) {
  const b = device.createBuffer({ size: Math.max(16, Math.ceil(data.byteLength / 4) * 4), usage: usage | GPUBufferUsage.COPY_DST });
  device.queue.writeBuffer(b, 0, data);
  return b;
}

async function texture(url) {
  const { width, height } = lab;
  const t = device.createTexture({ size: [width, height], format: 'rgba32uint', usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST });
  device.queue.writeTexture({ texture: t }, await bytes(url), { bytesPerRow: width * 16 }, [width, height]);
  return t;
}

// The reflective shadow maps as the interface's rsm_maps: three layers per view (positions,
// normals, fluxes), each resolution² texels of four u32.
async function mapLayers(url) {
  const side = lab.rsm.resolution;
  const layers = 3 * Math.max(1, lab.rsm.views);
  const t = device.createTexture({ size: [side, side, layers], format: 'rgba32uint', usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST });
  const data = await bytes(url);
  if (data.byteLength) device.queue.writeTexture({ texture: t }, data, { bytesPerRow: side * 16, rowsPerImage: side }, [side, side, layers]);
  return t;
}

// Compile prelude + source; compile errors placed on the user's lines.
async function compile(prelude, preludeLines, source) {
  const code = prelude + source;
  device.pushErrorScope('validation');
  const module = device.createShaderModule({ code });
  const info = await module.getCompilationInfo();
  await device.popErrorScope();
  const errors = info.messages.filter((m) => m.type === 'error').map((m) => {
    const line = m.lineNum - preludeLines;
    return line > 0
      ? { line, column: m.linePos, message: m.message }
      : { line: null, column: null, message: `(in the interface's prelude, line ${m.lineNum}) ${m.message}` };
  });
  return { module, errors };
}

async function run() {
  if (running) { again = true; return; }
  running = true;
  try {
    do {
      again = false;
      await runOnce();
    } while (again);
  } catch (e) {
    fail(`The pass failed: ${e.message}`);
  } finally {
    running = false;
  }
}

// A compute pipeline of prelude + source with the layout naga read from that composition
// (a shader may use any subset of the interface): { pipeline, layout, bindings } or { errors }.
async function pipelineOf(prelude, preludeLines, bindings, source) {
  const { module, errors } = await compile(prelude, preludeLines, source);
  if (errors.length) return { errors };
  const entries = bindings.map((b) => {
    const e = { binding: b.binding, visibility: GPUShaderStage.COMPUTE };
    if (b.kind === 'uniform') e.buffer = { type: 'uniform' };
    else if (b.kind === 'storage-read') e.buffer = { type: 'read-only-storage' };
    else if (b.kind === 'storage-read-write') e.buffer = { type: 'storage' };
    else e.texture = { sampleType: 'uint', viewDimension: b.kind === 'texture-uint-array' ? '2d-array' : '2d' };
    return e;
  });
  device.pushErrorScope('validation');
  const layout = device.createBindGroupLayout({ entries });
  let pipeline;
  try {
    pipeline = await device.createComputePipelineAsync({
      layout: device.createPipelineLayout({ bindGroupLayouts: [layout] }),
      compute: { module, entryPoint: 'main' },
    });
  } catch (e) {
    await device.popErrorScope();
    return { errors: [{ line: null, column: null, message: e.message }] };
  }
  const layoutError = await device.popErrorScope();
  if (layoutError) return { errors: [{ line: null, column: null, message: layoutError.message }] };
  return { pipeline, layout, bindings, errors: [] };
}

// Run a pipeline on the current view and settings; `extra` adds buffers by binding name (the
// probe log). Returns the output's bits, the extra buffers' bytes by name, and the wall time.
async function dispatch(t, built, extra = {}) {
  const v = view();
  const n = lab.width * lab.height;
  const comps = t.output === 'ao' ? 1 : 4;
  const out = device.createBuffer({ size: n * comps * 4, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST });
  device.queue.writeBuffer(out, 0, new Uint32Array(n * comps).fill(SENTINEL));
  const resources = {
    camera: buffer(await bytes(v.camera), GPUBufferUsage.UNIFORM),
    params: buffer(packParams(t), GPUBufferUsage.UNIFORM),
    output: out,
    environment: buffer(await bytes(lab.environment), GPUBufferUsage.STORAGE),
  };
  for (const [name, url] of Object.entries(v.gbuffer)) resources[name] = await texture(url);
  // Pass interface v2's frame before: the lab shows one still frame, so there is no history
  // (zeros, and every reprojected depth 0) and the frame before's G-buffer is this one.
  resources.history = buffer(new ArrayBuffer(n * comps * 4), GPUBufferUsage.STORAGE);
  resources.motion = buffer(new ArrayBuffer(n * 32), GPUBufferUsage.STORAGE);
  resources.history_position = resources.gbuffer_position;
  resources.history_normal = resources.gbuffer_normal;
  // The scene's reflective shadow maps (the lights' views, the same for every camera view).
  for (const [name, url] of Object.entries(lab.rsm.files)) {
    resources[name] = name === 'rsm_maps' ? await mapLayers(url) : buffer(await bytes(url), GPUBufferUsage.STORAGE);
  }
  for (const p of t.patterns) {
    const key = p.reads.map((r) => `${r}=${Number(state.settings[r] ?? t.params.find((q) => q.name === r).value)}`).join(',');
    const url = p.files[key];
    if (!url) throw new Error(`no ${p.pattern} pattern for ${key} in this site`);
    // A pattern is a uniform array of p.capacity vec4s: the file's entries, then zeros.
    const padded = new Uint8Array(p.capacity * 16);
    padded.set(new Uint8Array(await bytes(url)));
    resources[p.binding] = buffer(padded.buffer, GPUBufferUsage.UNIFORM);
  }
  const reads = [['output', out, n * comps * 4]];
  for (const [name, data] of Object.entries(extra)) {
    const b = buffer(data, GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC);
    resources[name] = b;
    reads.push([name, b, data.byteLength]);
  }
  const used = reads.filter(([name]) => built.bindings.some((b) => b.name === name));
  const group = device.createBindGroup({
    layout: built.layout,
    entries: built.bindings.map((b) => {
      const r = resources[b.name];
      if (!r) throw new Error(`the site has nothing for binding ${b.name}`);
      const texture = b.kind === 'texture-uint' || b.kind === 'texture-uint-array';
      return { binding: b.binding, resource: texture ? r.createView({ dimension: b.kind === 'texture-uint' ? '2d' : '2d-array' }) : { buffer: r } };
    }),
  });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginComputePass();
  pass.setPipeline(built.pipeline);
  pass.setBindGroup(0, group);
  pass.dispatchWorkgroups(Math.ceil(lab.width / 8), Math.ceil(lab.height / 8));
  pass.end();
  const staging = used.map(([name, b, size]) => {
    const s = device.createBuffer({ size, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
    encoder.copyBufferToBuffer(b, 0, s, 0, size);
    return [name, s];
  });
  const start = performance.now();
  device.queue.submit([encoder.finish()]);
  let timer;
  const hung = new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(`the pass did not finish within ${PASS_TIMEOUT_MS / 1000} s (a loop that never ends?). Reload the page to start again.`)), PASS_TIMEOUT_MS);
  });
  await Promise.race([Promise.all(staging.map(([, s]) => s.mapAsync(GPUMapMode.READ))), hung]);
  clearTimeout(timer);
  const ms = performance.now() - start;
  const data = {};
  for (const [name, s] of staging) {
    data[name] = s.getMappedRange().slice(0);
    s.unmap();
  }
  return { bits: new Uint32Array(data.output), comps, data, ms };
}

async function runOnce() {
  const t = technique();
  const id = ++runId;
  const source = $('source').value;
  const built = await pipelineOf(current.prelude, t.prelude_lines, t.bindings, source);
  state.errors = built.errors;
  showErrors(built.errors);
  if (built.errors.length) { state.done = true; publish(); return; }
  const v = view();
  const n = lab.width * lab.height;
  const run = await dispatch(t, built);
  const { comps, ms } = run;
  let bits = run.bits;
  if (state.sequence && state.sequence.frame !== null && state.sequence.accumulate) {
    bits = await accumulateStep(bits, comps, t);
  }
  state.gpu_ms = ms;
  const truth = truthOf(t);
  if (!truth.files) throw new Error(`this site has no ${truth.kind} truth at radius ${truth.radius}`);
  const position = new Float32Array(await bytes(v.gbuffer.gbuffer_position));
  const covered = new Uint8Array(n);
  for (let k = 0; k < n; k++) covered[k] = position[k * 4 + 3] > 0 ? 1 : 0;
  const truthMean = new Float32Array(await bytes(truth.files.mean));
  const truthQVar = new Float32Array(await bytes(truth.files.quantity_var));
  const plainBits = bits.slice(0);
  const result = await measure({ id, bits, comps, truthMean, truthQVar, channels: truth.files.channels, covered, width: lab.width, height: lab.height });
  if (id !== runId) return;
  lastRun = { tested: result.tested, bits: plainBits, comps, truthMean, truthQVar, channels: truth.files.channels, covered, position, source };
  draw('tested', result.testedPx);
  draw('truth', result.truthPx);
  draw('error', result.errorPx);
  $('truth-caption').textContent = `truth: ${truth.kind}${truth.radius === null ? '' : `, R = ${truth.radius} m`}, ${lab.spp} rays per pixel`;
  state.truth = { kind: truth.kind, radius: truth.radius, spp: lab.spp };
  state.metrics = result.metrics;
  state.runs += 1;
  if (state.sequence && state.sequence.frame !== null) {
    await sequenceFigures(result.tested, truthMean, truthQVar, truth.files.channels, position);
  }
  showMetrics(result.metrics);
  if (state.probe) await probe(state.probe.pixel[0], state.probe.pixel[1]);
  state.done = true;
  publish();
}

// The scene's motion, played (docs/lab.md "Sequences"): frame k is the site's view
// `frame-k` (its camera carries the frame index, its truths seed k); with accumulation on,
// the technique's output goes through the accumulation stage's own WGSL
// (temporal/accumulate.wgsl, the GPU crate's twin of the CPU reference) with its history kept
// in a GPU buffer from frame to frame.
let seqPipeline = null, seqHistory = null, seqTimer = null, seqPrev = null;

async function accumulateStep(bits, comps, t) {
  const q = state.sequence, k = q.frame, v = view();
  const n = lab.width * lab.height;
  if (!seqPipeline) {
    const module = device.createShaderModule({ code: lab.sequence.accumulate });
    seqPipeline = await device.createComputePipelineAsync({ layout: 'auto', compute: { module, entryPoint: 'main' } });
  }
  // The technique's output as one vec4 per pixel (AO in x); unwritten pixels as 0.
  const f = new Float32Array(bits.buffer.slice(0));
  const current = new Float32Array(n * 4);
  for (let i = 0; i < n; i++) {
    for (let c = 0; c < Math.min(comps, 3); c++) {
      const x = f[i * comps + c];
      current[i * 4 + c] = Number.isFinite(x) ? x : 0;
    }
  }
  const s = lab.sequence.temporal;
  const has = k > 0 && seqHistory !== null && seqHistory.frame === k - 1;
  const params = new ArrayBuffer(48);
  new Uint32Array(params, 0, 4).set([lab.width, lab.height, comps === 1 ? 1 : 3, has ? 1 : 0]);
  new Float32Array(params, 16, 4).set([s.alpha, s.gamma, s.depth_tolerance, s.normal_threshold]);
  new Uint32Array(params, 32, 4).set([s.clip ? 1 : 0, 0, 0, 0]);
  const out = device.createBuffer({ size: n * 16, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC });
  const position = await texture(v.gbuffer.gbuffer_position);
  const past = has ? seqHistory : { value: buffer(new ArrayBuffer(16), GPUBufferUsage.STORAGE), position, normal: await texture(v.gbuffer.gbuffer_normal) };
  const entries = [
    ['params', buffer(params, GPUBufferUsage.UNIFORM)], ['gbuffer_position', position],
    ['current', buffer(current.buffer, GPUBufferUsage.STORAGE)],
    ['reprojection', buffer(await bytes(lab.sequence.motion[k]), GPUBufferUsage.STORAGE)],
    ['history', past.value], ['history_position', past.position], ['history_normal', past.normal],
    ['accumulated', out],
  ];
  const slot = { params: 0, gbuffer_position: 1, current: 2, reprojection: 3, history: 4, history_position: 5, history_normal: 6, accumulated: 7 };
  const group = device.createBindGroup({
    layout: seqPipeline.getBindGroupLayout(0),
    entries: entries.map(([name, r]) => ({ binding: slot[name], resource: r instanceof GPUTexture ? r.createView() : { buffer: r } })),
  });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginComputePass();
  pass.setPipeline(seqPipeline);
  pass.setBindGroup(0, group);
  pass.dispatchWorkgroups(Math.ceil(lab.width / 8), Math.ceil(lab.height / 8));
  pass.end();
  const staging = device.createBuffer({ size: n * 16, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
  encoder.copyBufferToBuffer(out, 0, staging, 0, n * 16);
  device.queue.submit([encoder.finish()]);
  await staging.mapAsync(GPUMapMode.READ);
  const acc = new Float32Array(staging.getMappedRange().slice(0));
  staging.unmap();
  seqHistory = { frame: k, value: out, position, normal: await texture(v.gbuffer.gbuffer_normal) };
  // Back into the output's layout: covered pixels take the accumulated value.
  const result = new Uint32Array(bits.length);
  result.set(bits);
  const accBits = new Uint32Array(acc.buffer);
  const pos = new Float32Array(await bytes(v.gbuffer.gbuffer_position));
  for (let i = 0; i < n; i++) {
    if (!(pos[i * 4 + 3] > 0)) continue;
    for (let c = 0; c < comps; c++) result[i * comps + c] = c < 3 ? accBits[i * 4 + c] : 0;
  }
  return result;
}

// Per frame its RMSE; over the frames the instability of the error on pixels seen in both
// frames (nearest pixel, depth and normal agreeing as the stage's tolerances say) beside the
// truth's noise, as ssgi_reference::temporal::figures defines them (docs/truth.md).
async function sequenceFigures(tested, truthMean, truthQVar, channels, position) {
  const q = state.sequence, k = q.frame, n = lab.width * lab.height, v = view();
  const normal = new Float32Array(await bytes(v.gbuffer.gbuffer_normal));
  const motion = new Float32Array(await bytes(lab.sequence.motion[k]));
  const quantity = (arr, i, m) => { let x = 0; for (let c = 0; c < m; c++) x += arr[i * m + c]; return x / m; };
  const error = new Float64Array(n);
  let sum = 0, count = 0;
  for (let i = 0; i < n; i++) {
    if (!(position[i * 4 + 3] > 0)) continue;
    error[i] = quantity(tested, i, 3) - quantity(truthMean, i, channels);
    sum += error[i] * error[i]; count += 1;
  }
  const s = lab.sequence.temporal;
  let d2 = 0, noise = 0, pairs = 0;
  if (seqPrev && seqPrev.frame === k - 1) {
    for (let i = 0; i < n; i++) {
      const d = motion[i * 8 + 2];
      if (!(position[i * 4 + 3] > 0) || !(d > 0)) continue;
      const x = Math.floor((i % lab.width) + 0.5 + motion[i * 8]);
      const y = Math.floor(Math.floor(i / lab.width) + 0.5 + motion[i * 8 + 1]);
      if (x < 0 || y < 0 || x >= lab.width || y >= lab.height) continue;
      const j = y * lab.width + x;
      const pd = seqPrev.position[j * 4 + 3];
      const dot = seqPrev.normal[j * 4] * motion[i * 8 + 4] + seqPrev.normal[j * 4 + 1] * motion[i * 8 + 5] + seqPrev.normal[j * 4 + 2] * motion[i * 8 + 6];
      if (!(pd > 0) || Math.abs(pd - d) > s.depth_tolerance * d || dot < s.normal_threshold) continue;
      const de = error[i] - seqPrev.error[j];
      d2 += de * de; noise += truthQVar[i] + seqPrev.qvar[j]; pairs += 1;
    }
    q.pairs_sum += d2; q.noise_sum += noise; q.pairs += pairs;
  } else {
    q.pairs_sum = 0; q.noise_sum = 0; q.pairs = 0; q.figures = [];
  }
  q.figures.push({ frame: k, rmse: Math.sqrt(sum / Math.max(count, 1)), paired: pairs });
  q.instability = q.pairs ? Math.sqrt(q.pairs_sum / q.pairs) : null;
  q.truth_noise = q.pairs ? Math.sqrt(q.noise_sum / q.pairs) : null;
  seqPrev = { frame: k, error, position, normal, qvar: truthQVar };
  $('seq-frame').textContent = `frame ${k} of ${lab.sequence.frames.length}, t = ${(k / lab.sequence.fps).toFixed(3)} s${q.accumulate ? ', accumulated' : ''}`;
  $('seq-figures').tBodies[0].innerHTML = [
    ['RMSE, this frame', fmt(q.figures[q.figures.length - 1].rmse)],
    ['instability so far', q.instability === null ? '—' : fmt(q.instability)],
    ["the truth's noise", q.truth_noise === null ? '—' : fmt(q.truth_noise)],
  ].map(([a, b]) => `<tr><td>${a}</td><td>${b}</td></tr>`).join('');
}

// Step to the next frame (wrapping to 0: the history and the figures start again).
function sequenceStep() {
  const q = state.sequence;
  q.frame = q.frame === null ? 0 : (q.frame + 1) % lab.sequence.frames.length;
  if (q.frame === 0) { seqHistory = null; seqPrev = null; }
  state.done = false;
  publish();
  return run();
}

function sequenceStart(accumulate) {
  state.sequence = { frame: null, accumulate, playing: false, figures: [], instability: null, truth_noise: null, pairs: 0, pairs_sum: 0, noise_sum: 0 };
  seqHistory = null; seqPrev = null;
}

function measure(message) {
  return new Promise((resolve) => {
    const listener = (event) => {
      if (event.data.id !== message.id) return;
      worker.removeEventListener('message', listener);
      resolve(event.data);
    };
    worker.addEventListener('message', listener);
    worker.postMessage(message, [message.bits.buffer]);
  });
}

function draw(id, px) {
  const c = $(id);
  c.width = lab.width; c.height = lab.height;
  c.getContext('2d').putImageData(new ImageData(px, lab.width, lab.height), 0, 0);
}

const fmt = (x) => (Math.abs(x) < 1e-3 && x !== 0 ? x.toExponential(2) : x.toFixed(4));

function showMetrics(m) {
  const rows = [
    ['RMSE', fmt(m.rmse)], ['RMSE − σ (truth noise removed)', fmt(m.rmse_noise_corrected)],
    ['bias', (m.bias >= 0 ? '+' : '') + fmt(m.bias)], ['SSIM', m.ssim.toFixed(3)],
    ['max |error|', fmt(m.max_abs)], ['pixels', m.pixels],
    ['unwritten', m.unwritten], ['NaN/inf', m.non_finite], ['written outside', m.written_uncovered],
    ['GPU ms (wall, with readback)', state.gpu_ms.toFixed(1)],
  ];
  $('metrics').tBodies[0].innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('');
}

function showErrors(errors) {
  $('errors').innerHTML = '';
  for (const e of errors) {
    const li = document.createElement('li');
    li.textContent = e.line ? `line ${e.line}, column ${e.column}: ${e.message}` : e.message;
    $('errors').appendChild(li);
  }
}

// What the technique wrote at one pixel, beside the truth and its 95% interval there, and what
// its estimator did there: the pass run again in probe mode (the same source after the probe
// prelude, docs/lab.md), its records drawn and listed.
let probeId = 0;
async function probe(x, y) {
  if (!lastRun || x < 0 || y < 0 || x >= lab.width || y >= lab.height) return;
  const id = ++probeId;
  const k = y * lab.width + x;
  const { tested, truthMean, truthQVar, channels, covered, position } = lastRun;
  const q = (arr, s) => (s === 1 ? arr[k] : (arr[k * s] + arr[k * s + 1] + arr[k * s + 2]) / 3);
  const value = channels === 1 ? tested[k * 3] : (tested[k * 3] + tested[k * 3 + 1] + tested[k * 3 + 2]) / 3;
  const truth = q(truthMean, channels);
  // The variance of the quantity's mean, as metrics.js counts it (the truth's own).
  const variance = truthQVar[k];
  const half = 1.96 * Math.sqrt(variance);
  state.probe = {
    pixel: [x, y], covered: !!covered[k], value, truth, ci95: [truth - half, truth + half],
    error: value - truth, depth: position[k * 4 + 3],
    rgb: channels === 1 ? null : [tested[k * 3], tested[k * 3 + 1], tested[k * 3 + 2]],
    records: [], made: 0, agrees: null, probe_error: null,
  };
  const p = state.probe;
  $('probe').innerHTML = p.covered
    ? `<table><tr><td>pixel</td><td>(${x}, ${y})</td></tr>
       <tr><td>technique</td><td>${fmt(value)}</td></tr>
       <tr><td>truth</td><td>${fmt(truth)} (95%: ${fmt(p.ci95[0])} … ${fmt(p.ci95[1])})</td></tr>
       <tr><td>error</td><td>${fmt(p.error)}</td></tr>
       <tr><td>depth</td><td>${p.depth.toFixed(3)} m</td></tr></table>`
    : `<p>pixel (${x}, ${y}): no surface seen.</p>`;
  if (p.covered) await probeRecords(p, id);
  drawProbe(p);
  publish();
}

// Run the probe-mode pass and read probe_log at naga's offsets.
async function probeRecords(p, id) {
  const t = technique();
  const m = t.probe;
  const built = await pipelineOf(current.probePrelude, m.prelude_lines, m.bindings, lastRun.source);
  if (built.errors.length) {
    p.probe_error = built.errors.map((e) => e.message).join('; ');
    return;
  }
  const log = new ArrayBuffer(m.header + m.capacity * m.record_size);
  new Uint32Array(log, 0, 2).set(p.pixel);
  const { bits, comps, data } = await dispatch(t, built, { probe_log: log });
  if (id !== probeId) return;
  // The probe run writes the same image: its bits at this pixel are the shown run's.
  const k = p.pixel[1] * lab.width + p.pixel[0];
  p.agrees = Array.from({ length: comps }, (_, c) => bits[k * comps + c] === lastRun.bits[k * comps + c]).every(Boolean);
  const words = new DataView(data.probe_log);
  p.made = words.getUint32(8, true);
  const names = Object.fromEntries(Object.entries(m.tags).map(([n, v]) => [v, n]));
  for (let i = 0; i < Math.min(p.made, m.capacity); i++) {
    const at = m.header + i * m.record_size;
    const f4 = (o) => [0, 1, 2, 3].map((j) => words.getFloat32(at + o + 4 * j, true));
    const tag = words.getUint32(at + m.record.tag, true);
    p.records.push({ tag, kind: names[tag] ?? String(tag), a: f4(m.record.a), b: f4(m.record.b) });
  }
}

const OPEN = '#1a9a1a', SHUT = '#d02020';
function drawProbe(p) {
  const o = $('overlay');
  const c = o.getContext('2d');
  c.clearRect(0, 0, o.width, o.height);
  const plot = $('probe-plot');
  const pc = plot.getContext('2d');
  pc.clearRect(0, 0, plot.width, plot.height);
  plot.hidden = true;
  const s = o.width / lab.width;
  const [px, py] = [(p.pixel[0] + 0.5) * s, (p.pixel[1] + 0.5) * s];
  const points = p.records.filter((r) => (r.kind === 'sample' || r.kind === 'light') && r.a[0] >= 0);
  c.lineWidth = 1;
  for (const r of points) {
    c.strokeStyle = 'rgba(255,255,0,0.35)';
    c.beginPath(); c.moveTo(px, py); c.lineTo(r.a[0] * s, r.a[1] * s); c.stroke();
  }
  for (const r of points) {
    c.beginPath(); c.arc(r.a[0] * s, r.a[1] * s, 4, 0, 2 * Math.PI);
    c.fillStyle = r.kind === 'light' ? rgbCss(r.b) : (r.a[2] === 1 ? OPEN : SHUT);
    c.fill();
    c.lineWidth = 2; c.strokeStyle = r.a[2] === 1 ? OPEN : SHUT; c.stroke();
  }
  c.strokeStyle = '#ff0'; c.lineWidth = 2;
  c.strokeRect(px - s / 2 - 2, py - s / 2 - 2, s + 4, s + 4);
  const horizons = p.records.filter((r) => r.kind === 'horizon');
  if (horizons.length) {
    plot.hidden = false;
    polar(pc, plot.width, horizons);
  }
  const vpls = p.records.filter((r) => r.kind === 'vpl');
  if (vpls.length) {
    plot.hidden = false;
    rsmMap(pc, plot.width, vpls);
  }
  $('probe-records').innerHTML = recordsTable(p);
}

// The horizons as a polar plot: direction φ around (y up), the elevation h outwards (centre
// 0°, rim 90°), the region below the horizon shaded.
function polar(c, size, horizons) {
  const [cx, cy, R] = [size / 2, size / 2, size / 2 - 14];
  c.strokeStyle = '#bbb'; c.lineWidth = 1;
  for (const f of [1 / 3, 2 / 3, 1]) { c.beginPath(); c.arc(cx, cy, R * f, 0, 2 * Math.PI); c.stroke(); }
  c.fillStyle = '#777'; c.font = '10px sans-serif';
  c.fillText('30°', cx + 2, cy - R / 3 + 10); c.fillText('60°', cx + 2, cy - 2 * R / 3 + 10); c.fillText('90°', cx + 2, cy - R + 10);
  const pts = horizons
    .map((r) => ({ phi: ((r.a[0] % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI), r: Math.min(1, Math.max(0, r.a[1] / (Math.PI / 2))) }))
    .sort((u, v) => u.phi - v.phi);
  const xy = (q) => [cx + R * q.r * Math.cos(q.phi), cy - R * q.r * Math.sin(q.phi)];
  c.fillStyle = 'rgba(208,32,32,0.25)'; c.strokeStyle = SHUT; c.lineWidth = 2;
  c.beginPath();
  pts.forEach((q, i) => { const [x, y] = xy(q); if (i) c.lineTo(x, y); else c.moveTo(x, y); });
  c.closePath(); c.fill(); c.stroke();
  for (const q of pts) {
    const [x, y] = xy(q);
    c.strokeStyle = '#444'; c.lineWidth = 1;
    c.beginPath(); c.moveTo(cx, cy); c.lineTo(cx + R * Math.cos(q.phi), cy - R * Math.sin(q.phi)); c.stroke();
    c.fillStyle = SHUT; c.beginPath(); c.arc(x, y, 3, 0, 2 * Math.PI); c.fill();
  }
}

// The gathered pixel lights on the reflective shadow map of the view they came from: the
// map's flux as an image, each gathered texel a dot whose area follows its contribution, the
// largest ringed.
function rsmMap(c, size, vpls) {
  const side = lab.rsm.resolution;
  const flux = rsmFlux;
  const view = vpls[0].a[2];
  const img = c.createImageData(side, side);
  let peak = 0;
  for (let i = 0; i < side * side; i++) {
    const t = (view * side * side + i) * 4;
    peak = Math.max(peak, flux[t] + flux[t + 1] + flux[t + 2]);
  }
  for (let i = 0; i < side * side; i++) {
    const t = (view * side * side + i) * 4;
    for (let ch = 0; ch < 3; ch++) img.data[4 * i + ch] = Math.round(255 * Math.min(1, flux[t + ch] / (peak / 3 || 1)) ** (1 / 2.2));
    img.data[4 * i + 3] = 255;
  }
  const off = new OffscreenCanvas(side, side);
  off.getContext('2d').putImageData(img, 0, 0);
  c.imageSmoothingEnabled = false;
  c.drawImage(off, 0, 0, size, size);
  const s = size / side;
  const lum = (r) => r.b[0] + r.b[1] + r.b[2];
  const top = Math.max(...vpls.map(lum)) || 1;
  const largest = [...vpls].sort((u, v) => lum(v) - lum(u)).slice(0, 5);
  for (const r of vpls.filter((r) => r.a[2] === view)) {
    c.beginPath();
    c.arc((r.a[0] + 0.5) * s, (r.a[1] + 0.5) * s, 1 + 5 * Math.sqrt(lum(r) / top), 0, 2 * Math.PI);
    c.fillStyle = 'rgba(255,255,0,0.7)';
    c.fill();
  }
  c.strokeStyle = '#f0f'; c.lineWidth = 2;
  for (const r of largest) {
    c.beginPath(); c.arc((r.a[0] + 0.5) * s, (r.a[1] + 0.5) * s, 8, 0, 2 * Math.PI); c.stroke();
  }
}

function rgbCss(b) {
  const g = (v) => Math.round(255 * Math.min(1, Math.max(0, v)) ** (1 / 2.2));
  return `rgb(${g(b[0])},${g(b[1])},${g(b[2])})`;
}

function recordsTable(p) {
  if (p.probe_error) return `<p class="errors">probe mode did not compile: ${p.probe_error}</p>`;
  if (!p.covered) return '';
  if (!p.made) return '<p class="doc">This shader makes no probe() calls, so there is nothing more to show at this pixel.</p>';
  const count = (kind) => p.records.filter((r) => r.kind === kind);
  const lines = [];
  const samples = count('sample');
  if (samples.length) {
    const open = samples.filter((r) => r.a[2] === 1).length;
    lines.push(`${samples.length} kernel samples: ${open} open, ${samples.length - open} occluded (drawn on the technique's image: green open, red occluded).`);
  }
  const lights = count('light');
  if (lights.length) {
    const open = lights.filter((r) => r.a[2] === 1).length;
    lines.push(`${lights.length} directions: ${open} open, letting their sky colour through (the dots' fill; ring green open, red blocked).`);
  }
  const horizons = count('horizon');
  if (horizons.length) lines.push(`${horizons.length} horizons (the polar plot: direction around, elevation out, centre 0°, rim 90°).`);
  const slices = count('sectors');
  if (slices.length) {
    // a.w holds the 32-bit mask of occluded sectors as f32 bits; bit 0 first (from the side
    // of the slice's direction φ + π).
    const bits = new Uint32Array(new Float32Array(slices.map((r) => r.a[3])).buffer);
    const marks = Array.from(bits, (m) => Array.from({ length: 32 }, (_, k) => ((m >>> k) & 1 ? '█' : '·')).join(''));
    lines.push(`${slices.length} slices of the visibility bitmask, their occluded sectors (█) from one side of the hemisphere to the other: ${marks.map((m, i) => `<code>${m}</code> (${(100 * slices[i].b[0] / (slices[i].b[1] || 1)).toFixed(0)} % open)`).join('; ')}.`);
  }
  const vpls = count('vpl');
  if (vpls.length) {
    const lum = (r) => r.b[0] + r.b[1] + r.b[2];
    const total = vpls.reduce((a, r) => a + lum(r), 0) || 1;
    const largest = [...vpls].sort((u, v) => lum(v) - lum(u)).slice(0, 5);
    lines.push(`${vpls.length} pixel lights gathered (the map: its flux, a dot per gathered texel sized by its contribution, the five largest ringed). Largest: ${largest.map((r) => `texel (${r.a[0]}, ${r.a[1]}) of view ${r.a[2]}: ${(100 * lum(r) / total).toFixed(1)} %`).join('; ')}.`);
  }
  const agree = p.agrees === null ? '' : p.agrees ? ' The probe run wrote the same bits here as the shown run.' : ' <strong>The probe run wrote different bits here from the shown run.</strong>';
  const f = (v) => v.map((x) => x.toFixed(3)).join(', ');
  const rows = p.records.slice(0, 64).map((r, i) => `<tr><td>${i}</td><td>${r.kind}</td><td>${f(r.a)}</td><td>${f(r.b)}</td></tr>`).join('');
  const more = p.made > 64 ? `<p class="doc">… ${p.made - 64} more records.</p>` : '';
  return `<p>${lines.join('<br>')}${agree}</p><table class="records"><thead><tr><td>#</td><td>tag</td><td>a</td><td>b</td></tr></thead><tbody>${rows}</tbody></table>${more}`;
}

function settingControls(t) {
  const box = $('settings');
  box.innerHTML = '';
  for (const p of t.params.filter((q) => q.control)) {
    const c = p.control;
    const div = document.createElement('div');
    div.className = 'setting';
    const label = document.createElement('label');
    label.innerHTML = `<span class="name">${p.name}</span> <span class="value"></span>`;
    const shown = label.querySelector('.value');
    let input;
    const set = (v) => {
      state.settings[p.name] = v;
      // f32 defaults arrive widened to f64 (0.019999999552965164): show 6 significant digits.
      shown.textContent = typeof v === 'boolean' ? String(v) : `${Number(Number(v).toPrecision(6))}${c.unit ? ' ' + c.unit : ''}`;
    };
    if (c.kind === 'flag') {
      input = document.createElement('input');
      input.type = 'checkbox';
      input.checked = !!state.settings[p.name];
      input.onchange = () => { set(input.checked); run(); };
    } else {
      input = document.createElement('input');
      input.type = 'range';
      if (c.kind === 'choice') {
        input.min = 0; input.max = c.values.length - 1; input.step = 1;
        input.value = Math.max(0, c.values.indexOf(Number(state.settings[p.name])));
        input.oninput = () => { set(c.values[Number(input.value)]); run(); };
      } else {
        input.min = c.min; input.max = c.max; input.step = c.step;
        input.value = state.settings[p.name];
        input.oninput = () => { set(Number(input.value)); run(); };
      }
    }
    input.id = `setting-${p.name}`;
    input.title = c.doc;
    set(state.settings[p.name]);
    div.append(label, input);
    const doc = document.createElement('div');
    doc.className = 'doc';
    doc.textContent = c.doc;
    div.append(doc);
    box.append(div);
  }
}

async function selectTechnique(name, sets = []) {
  state.technique = name;
  const t = technique();
  state.settings = {};
  for (const p of t.params.filter((q) => q.control)) {
    state.settings[p.name] = p.control.kind === 'flag' ? p.value !== 0 : p.value;
  }
  for (const s of sets) {
    const [k, v] = s.split('=');
    const p = t.params.find((q) => q.name === k && q.control);
    if (!p) { fail(`?set=${s}: ${name} has no setting ${k} in the lab (it has: ${t.params.filter((q) => q.control).map((q) => q.name).join(', ')})`); return; }
    state.settings[k] = p.control.kind === 'flag' ? (v === 'true' || v === '1') : Number(v);
  }
  $('technique-doc').textContent = `${t.doc} — ${t.family}`;
  $('shader-path').textContent = t.path;
  current = { prelude: await text(t.prelude), probePrelude: await text(t.probe.prelude), source: await text(t.source) };
  $('source').value = current.source;
  state.edited = false;
  settingControls(t);
  // Another technique's history is not this one's: the sequence starts again.
  if (state.sequence && state.sequence.frame !== null) sequenceStart(state.sequence.accumulate);
  await run();
}

const BLANK = `// A shader of your own on the pass interface v1: one value per pixel.
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if !covered(vec2<i32>(id.xy)) {
        return;
    }
    // Write your estimate here (AO: a float; light: vec4<f32>(rgb, 0.0)).
    output[output_index(id.xy)] = OUTPUT;
}
`;

async function main() {
  if (!navigator.gpu) {
    fail('This browser has no WebGPU (navigator.gpu is missing), so the lab cannot run the shaders. Use a browser with WebGPU (Chrome or Edge 113+, or Chromium with --enable-unsafe-webgpu).');
    return;
  }
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) {
    fail('WebGPU is present but offered no adapter: the GPU or its driver is not available to the browser.');
    return;
  }
  const info = adapter.info ?? {};
  state.adapter = { vendor: info.vendor ?? '', architecture: info.architecture ?? '', description: info.description ?? '' };
  $('adapter').textContent = `WebGPU adapter: ${[info.vendor, info.architecture, info.description].filter(Boolean).join(' ')}`;
  // Every interface module declares the optional inputs (environment, back layer, the RSM's
  // four buffers, v2's history and motion) and, in probe mode, the probe log: with a pass's
  // output that is 9 storage buffers, above WebGPU's default of 8 per stage. Ask for what the
  // adapter has.
  const storage = adapter.limits.maxStorageBuffersPerShaderStage;
  state.storage_buffers = storage;
  if (storage < NEEDED_STORAGE_BUFFERS) {
    fail(`This WebGPU adapter allows ${storage} storage buffers per shader stage; the lab's passes bind up to ${NEEDED_STORAGE_BUFFERS}.`);
    return;
  }
  device = await adapter.requestDevice({ requiredLimits: { maxStorageBuffersPerShaderStage: storage } });
  device.lost.then((l) => { if (l.reason !== 'destroyed') fail(`The GPU device was lost: ${l.message}`); });
  try {
    lab = await (await fetchOk('lab.json')).json();
    rsmFlux = new Float32Array(await bytes(lab.rsm.files.rsm_flux));
  } catch (e) {
    fail(e.message);
    return;
  }
  worker = new Worker('metrics.js');
  $('scene-name').textContent = `— ${lab.scene}, ${lab.width}×${lab.height}`;
  lab.views.forEach((v, k) => $('view').add(new Option(`${v.name}: ${v.doc}`, k)));
  lab.techniques.forEach((t) => $('technique').add(new Option(`${t.name} (${t.family})`, t.name)));
  const params = new URLSearchParams(location.search);
  if (params.has('timeout')) {
    const t = Number(params.get('timeout'));
    if (!(t > 0)) { fail(`?timeout=${params.get('timeout')}: a number of seconds above 0`); return; }
    PASS_TIMEOUT_MS = 1000 * t;
  }
  state.view = Number(params.get('view') ?? 0);
  if (!(state.view >= 0 && state.view < lab.views.length)) { fail(`?view=${params.get('view')}: the site has views 0..${lab.views.length - 1}`); return; }
  $('view').value = state.view;
  $('view-doc').textContent = view().doc;
  const name = params.get('technique') ?? lab.techniques[0].name;
  if (!lab.techniques.some((t) => t.name === name)) { fail(`?technique=${name}: not in the lab (it has: ${lab.techniques.map((t) => t.name).join(', ')})`); return; }
  $('technique').value = name;
  $('view').onchange = () => { state.view = Number($('view').value); $('view-doc').textContent = view().doc; run(); };
  $('technique').onchange = () => selectTechnique($('technique').value);
  let typing;
  $('source').oninput = () => { state.edited = true; clearTimeout(typing); typing = setTimeout(run, 300); };
  $('reset').onclick = () => { $('source').value = current.source; state.edited = false; run(); };
  $('blank').onclick = () => {
    $('source').value = BLANK.replace('OUTPUT', technique().output === 'ao' ? '1.0' : 'vec4<f32>(0.0)');
    state.edited = true; run();
  };
  for (const id of ['tested', 'truth', 'error']) {
    $(id).onclick = (e) => {
      const c = e.currentTarget;
      probe(Math.floor(e.offsetX * lab.width / c.clientWidth), Math.floor(e.offsetY * lab.height / c.clientHeight));
    };
  }
  if (lab.sequence) {
    $('sequence').hidden = false;
    sequenceStart(params.get('accumulate') === '1');
    $('seq-accumulate').checked = state.sequence.accumulate;
    $('seq-accumulate').onchange = () => { sequenceStart($('seq-accumulate').checked); sequenceStep(); };
    $('seq-step').onclick = () => { state.sequence.playing = false; clearInterval(seqTimer); sequenceStep(); };
    $('seq-play').onclick = () => {
      state.sequence.playing = true;
      clearInterval(seqTimer);
      seqTimer = setInterval(() => { if (!running) sequenceStep(); }, 1000 / lab.sequence.fps);
    };
    $('seq-pause').onclick = () => { state.sequence.playing = false; clearInterval(seqTimer); publish(); };
    $('seq-views').onclick = () => { clearInterval(seqTimer); sequenceStart($('seq-accumulate').checked); run(); };
  }
  $('lab').hidden = false;
  state.ready = true;
  // A probe asked for in the URL is made by the first run, before it says it is done.
  const at = params.get('probe');
  if (at) state.probe = { pixel: at.split(',').map(Number) };
  await selectTechnique(name, params.getAll('set'));
}

main().catch((e) => fail(`The lab stopped: ${e.message}`));

// For tests and scripts: the last run's tested values (RGB per pixel, row-major).
window.labOutput = () => (lastRun ? Array.from(lastRun.tested) : null);
