// What a glTF viewer that knows no oris extension shows of a performance clip: loads the clip with
// glTF Transform (@gltf-transform/core, NodeIO), samples the "performance" animation's weights channel
// on the node at the given times (LINEAR or STEP interpolation of its sampler, implemented here from the
// input and output accessors, as the glTF 2.0 spec defines it), and evaluates the node's mesh:
// POSITION + sum_k w_k * target_k.POSITION, in float64. Writes frames x #V x 3 float64 (little-endian,
// metres, no header) to OUT and prints one JSON line: {"node", "vertices", "targets", "times", "frames"}.
//   node tests/interop/sample_clip.mjs CLIP.glb --out OUT.f64 [--node actor] --frames F1,F2,...
//   node tests/interop/sample_clip.mjs CLIP.glb --out OUT.f64 [--node actor] --times T1,T2,...
// --frames are capture frame numbers: time = (frame - time_origin_frame) / fps from extras.oris_clip.
// Exit status 0 on success, 1 when the clip lacks what is needed, 2 on bad usage.
import { writeFile } from 'node:fs/promises';
import { NodeIO } from '@gltf-transform/core';

function fail(message, code = 1) {
  console.error(`sample_clip: ${message}`);
  process.exit(code);
}

const args = process.argv.slice(2);
const options = { node: 'actor' };
const positional = [];
for (let i = 0; i < args.length; ++i) {
  const a = args[i];
  if (a === '--out' || a === '--node' || a === '--frames' || a === '--times') {
    if (i + 1 >= args.length) fail(`${a} needs a value`, 2);
    options[a.slice(2)] = args[++i];
  } else if (a.startsWith('--')) {
    fail(`unknown flag ${a}`, 2);
  } else {
    positional.push(a);
  }
}
if (positional.length !== 1 || !options.out || (!options.frames === !options.times))
  fail('usage: sample_clip.mjs CLIP.glb --out OUT.f64 [--node actor] (--frames F1,F2,... | --times T1,T2,...)', 2);
const numbers = (text, flag) =>
  text.split(',').map((s) => {
    const v = Number(s);
    if (s.trim() === '' || !Number.isFinite(v)) fail(`${flag}: "${s}" is not a number`, 2);
    return v;
  });

const io = new NodeIO();
let document;
try {
  document = await io.read(positional[0]);
} catch (e) {
  fail(`${positional[0]}: cannot read: ${e.message}`);
}
const root = document.getRoot();

const node = root.listNodes().find((n) => n.getName() === options.node);
if (!node) fail(`${positional[0]}: no node "${options.node}"`);
const mesh = node.getMesh();
if (!mesh) fail(`${positional[0]}: node "${options.node}" has no mesh`);
const primitives = mesh.listPrimitives();
if (primitives.length !== 1) fail(`${positional[0]}: expected one primitive, found ${primitives.length}`);
const primitive = primitives[0];
const position = primitive.getAttribute('POSITION');
if (!position) fail(`${positional[0]}: no POSITION`);
// getElement() denormalizes and expands sparse accessors: the values a viewer uses.
const vertexCount = position.getCount();
const targets = primitive.listTargets().map((t, k) => {
  const p = t.getAttribute('POSITION');
  if (!p || p.getCount() !== vertexCount) fail(`${positional[0]}: morph target ${k} has no POSITION of ${vertexCount}`);
  return p;
});

let times;
if (options.times) {
  times = numbers(options.times, '--times');
} else {
  const extras = root.getExtras()?.oris_clip;
  if (!extras || !(extras.fps > 0) || !Number.isFinite(extras.time_origin_frame))
    fail(`${positional[0]}: --frames needs extras.oris_clip.fps and time_origin_frame`);
  times = numbers(options.frames, '--frames').map((f) => (f - extras.time_origin_frame) / extras.fps);
}

const animation = root.listAnimations().find((a) => a.getName() === 'performance');
if (!animation) fail(`${positional[0]}: no animation "performance"`);
const channel = animation.listChannels().find((c) => c.getTargetNode() === node && c.getTargetPath() === 'weights');
if (!channel) fail(`${positional[0]}: animation "performance" has no weights channel on "${options.node}"`);
const sampler = channel.getSampler();
const interpolation = sampler.getInterpolation();
if (interpolation !== 'LINEAR' && interpolation !== 'STEP')
  fail(`${positional[0]}: sampler interpolation ${interpolation} (expected LINEAR or STEP)`);
const input = Array.from({ length: sampler.getInput().getCount() }, (_, i) => sampler.getInput().getScalar(i));
const output = sampler.getOutput();
const keys = input.length, weightCount = targets.length;
if (keys < 1 || output.getCount() !== keys * weightCount)
  fail(`${positional[0]}: sampler output holds ${output.getCount()} values, expected ${keys} x ${weightCount}`);
const key = (i, k) => output.getScalar(i * weightCount + k);

// The weights at time t (glTF 2.0 section 3.11 Animations): clamped before the first and after the
// last key; LINEAR mixes the two surrounding keys by (t - t_i) / (t_i+1 - t_i), STEP holds key i.
function sampleWeights(t) {
  const w = new Float64Array(weightCount);
  if (t <= input[0] || keys === 1) {
    for (let k = 0; k < weightCount; ++k) w[k] = key(0, k);
    return w;
  }
  if (t >= input[keys - 1]) {
    for (let k = 0; k < weightCount; ++k) w[k] = key(keys - 1, k);
    return w;
  }
  let lo = 0, hi = keys - 1;  // input[lo] <= t < input[hi]
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (input[mid] <= t) lo = mid; else hi = mid;
  }
  const s = interpolation === 'STEP' ? 0 : (t - input[lo]) / (input[hi] - input[lo]);
  for (let k = 0; k < weightCount; ++k) w[k] = (1 - s) * key(lo, k) + s * key(hi, k);
  return w;
}

const base = new Float64Array(vertexCount * 3);
const element = [0, 0, 0];
for (let v = 0; v < vertexCount; ++v) {
  position.getElement(v, element);
  base.set(element, v * 3);
}
const targetDeltas = targets.map((p) => {
  const d = new Float64Array(vertexCount * 3);
  for (let v = 0; v < vertexCount; ++v) {
    p.getElement(v, element);
    d.set(element, v * 3);
  }
  return d;
});

const result = new Float64Array(times.length * vertexCount * 3);
times.forEach((t, f) => {
  const w = sampleWeights(t);
  const out = result.subarray(f * vertexCount * 3, (f + 1) * vertexCount * 3);
  out.set(base);
  for (let k = 0; k < weightCount; ++k) {
    if (w[k] === 0) continue;
    const d = targetDeltas[k];
    for (let i = 0; i < out.length; ++i) out[i] += w[k] * d[i];
  }
});
const bytes = Buffer.from(result.buffer, result.byteOffset, result.byteLength);  // little-endian on x86/ARM
await writeFile(options.out, bytes);
console.log(JSON.stringify({ node: options.node, vertices: vertexCount, targets: weightCount, times, frames: times.length }));
