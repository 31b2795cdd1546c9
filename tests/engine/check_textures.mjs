// Reads envmap's .ktx2 and .dds files with readers envmap did not write and compares every
// face of every level with a float reference.
//
//   node check_textures.mjs CASES.json
//
// CASES.json: [{ "texture": "sky.ktx2", "format": "rgba16f", "faces": 6,
//                "levels": ["ref_0.pfm", ...] | "mips-of": "ref_0.pfm",
//                "keys": { "envmap:layout": "cube", ... } }, ...]
// References are float PFM files as envmap writes them: a cube as its gl hstrip (faces
// +X -X +Y -Y +Z -Z left to right), anything else as the 2D image. "mips-of" gives level 0
// only: level k is then computed here as the solid-angle-weighted 2x2 average of level
// k - 1 (exact texel solid angles of the cube, from the face-coordinate area formula
// F(a, b) = atan2(ab, sqrt(a^2 + b^2 + 1)), or of a lat-long's rows).
//
// KTX2: ktx-parse reads the container (header, level index, the Khronos data format
// descriptor, key/value data); its own writer must reproduce the file byte for byte; the
// descriptor's samples must be those of the KDFS 1.3 tables; the level data are decoded
// here from the Vulkan format definitions. DDS: Babylon.js' DDS reader parses the header
// (GetDDSInfo) and, for the float formats it supports, splits and decodes the payload
// into faces and mip levels (UploadDDSLevels, with an engine that records the uploads);
// for the packed formats, which it does not read, the payload is split and decoded here.
import fs from 'node:fs';
import { read as readKtx2, write as writeKtx2 } from 'ktx-parse';
import { DDSTools } from '@babylonjs/core/Misc/dds.pure.js';

const failures = [];
const fail = (what) => { failures.push(what); console.log('FAIL ' + what); };

// --- references ---
function readPfm(path) {
  const buf = fs.readFileSync(path);
  let pos = 0;
  const token = () => {
    while (/\s/.test(String.fromCharCode(buf[pos]))) pos++;
    let s = '';
    while (!/\s/.test(String.fromCharCode(buf[pos]))) s += String.fromCharCode(buf[pos++]);
    return s;
  };
  const magic = token(), w = +token(), h = +token(), scale = +token();
  pos++;  // the single whitespace byte before the raster
  const nc = magic === 'PF' ? 3 : 1;
  const le = scale < 0;
  const dv = new DataView(buf.buffer, buf.byteOffset + pos);
  const px = new Float64Array(w * h * 4);
  for (let row = 0; row < h; row++) {
    const j = h - 1 - row;  // PFM stores the bottom row first
    for (let i = 0; i < w; i++)
      for (let c = 0; c < 4; c++)
        px[(j * w + i) * 4 + c] =
          c < 3 ? dv.getFloat32(((row * w + i) * nc + Math.min(c, nc - 1)) * 4, le) : 1;
  }
  return { w, h, px };
}

function cropFace(img, f) {
  const n = img.h, out = new Float64Array(n * n * 4);
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++)
      for (let c = 0; c < 4; c++) out[(j * n + i) * 4 + c] = img.px[(j * img.w + f * n + i) * 4 + c];
  return { w: n, h: n, px: out };
}

const cubeArea = (a, b) => Math.atan2(a * b, Math.sqrt(a * a + b * b + 1));
function texelSolidAngle(kind, w, h, i, j) {
  if (kind === 'cube') {
    const a0 = 2 * i / w - 1, a1 = 2 * (i + 1) / w - 1, b0 = 2 * j / h - 1, b1 = 2 * (j + 1) / h - 1;
    return cubeArea(a1, b1) - cubeArea(a0, b1) - cubeArea(a1, b0) + cubeArea(a0, b0);
  }
  // lat-long (gl): row j spans latitudes pi (1/2 - j/h) .. pi (1/2 - (j+1)/h)
  return (2 * Math.PI / w) * (Math.sin(Math.PI * (0.5 - j / h)) - Math.sin(Math.PI * (0.5 - (j + 1) / h)));
}

function halve(face, kind) {
  const w = Math.max(1, face.w >> 1), h = Math.max(1, face.h >> 1), out = new Float64Array(w * h * 4);
  for (let J = 0; J < h; J++)
    for (let I = 0; I < w; I++) {
      const acc = [0, 0, 0, 0];
      let wsum = 0;
      for (let dj = 0; dj < 2; dj++)
        for (let di = 0; di < 2; di++) {
          const i = 2 * I + di, j = 2 * J + dj;
          const om = texelSolidAngle(kind, face.w, face.h, i, j);
          wsum += om;
          for (let c = 0; c < 4; c++) acc[c] += om * face.px[(j * face.w + i) * 4 + c];
        }
      for (let c = 0; c < 4; c++) out[(J * w + I) * 4 + c] = acc[c] / wsum;
    }
  return { w, h, px: out };
}

// references[level][face]
function references(cs) {
  const split = (img) => (cs.faces === 6 ? [0, 1, 2, 3, 4, 5].map((f) => cropFace(img, f)) : [img]);
  if (cs.levels) return cs.levels.map((p) => split(readPfm(p)));
  const out = [split(readPfm(cs['mips-of']))];
  const kind = cs.faces === 6 ? 'cube' : 'latlong';
  // down to 1 x 1 for a cube, 2 x 1 for a lat-long (the smallest lat-long envmap makes)
  while (out[out.length - 1][0].w > 1 && out[out.length - 1][0].h > 1)
    out.push(out[out.length - 1].map((f) => halve(f, kind)));
  return out;
}

// --- texel decoding (Vulkan spec, "Formats"; EXT_texture_shared_exponent) ---
function halfToFloat(h) {
  const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
  if (e === 0) return s * m * 2 ** -24;
  if (e === 31) return m ? NaN : s * Infinity;
  return s * (1 + m / 1024) * 2 ** (e - 15);
}
function smallFloat(bits, mbits) {
  const e = bits >> mbits, m = bits & ((1 << mbits) - 1);
  if (e === 0) return m * 2 ** (-14 - mbits);
  if (e === 31) return m ? NaN : Infinity;
  return (1 + m / 2 ** mbits) * 2 ** (e - 15);
}
const formats = {
  rgba32f: { bytes: 16, vk: 109, dxgi: 2, decode: (dv, o) => [0, 1, 2, 3].map((c) => dv.getFloat32(o + 4 * c, true)) },
  rgba16f: { bytes: 8, vk: 97, dxgi: 10, decode: (dv, o) => [0, 1, 2, 3].map((c) => halfToFloat(dv.getUint16(o + 2 * c, true))) },
  b10g11r11: {
    bytes: 4, vk: 122, dxgi: 26,
    decode: (dv, o) => {
      const w = dv.getUint32(o, true);
      return [smallFloat(w & 0x7ff, 6), smallFloat((w >>> 11) & 0x7ff, 6), smallFloat(w >>> 22, 5), 1];
    },
  },
  e5b9g9r9: {
    bytes: 4, vk: 123, dxgi: 67,
    decode: (dv, o) => {
      const w = dv.getUint32(o, true), scale = 2 ** ((w >>> 27) - 15 - 9);
      return [(w & 511) * scale, ((w >>> 9) & 511) * scale, ((w >>> 18) & 511) * scale, 1];
    },
  },
};

// The largest error rounding to the format can make on a texel with reference v (per
// channel), plus 1e-5 relative for the float reference's own rounding.
function tolerance(format, v, c) {
  const m = Math.max(Math.abs(v[0]), Math.abs(v[1]), Math.abs(v[2]));
  const x = Math.abs(v[c]);
  const own = 1e-5 * x + 1e-9;
  switch (format) {
    case 'rgba32f': return own;
    case 'rgba16f': return own + Math.max(x * 2 ** -11, 2 ** -25);
    case 'b10g11r11': return own + Math.max(x * 2 ** (c === 2 ? -6 : -7), 2 ** -20);
    case 'e5b9g9r9': return own + Math.max(m * 2 ** -9, 2 ** -25);
  }
}

function compareFace(label, format, data, ref) {
  // data: [r, g, b, a] per texel, row 0 first
  let worst = 0, bad = 0;
  for (let t = 0; t < ref.w * ref.h; t++)
    for (let c = 0; c < 3; c++) {
      const v = [ref.px[t * 4], ref.px[t * 4 + 1], ref.px[t * 4 + 2]];
      const want = format === 'b10g11r11' || format === 'e5b9g9r9' ? Math.max(0, v[c]) : v[c];
      const err = Math.abs(data[t][c] - want), tol = tolerance(format, v, c);
      worst = Math.max(worst, err / tol);
      if (!(err <= tol)) bad++;
    }
  if (bad) fail(`${label}: ${bad} channel values beyond the ${format} tolerance (worst ${worst.toFixed(2)}x)`);
  return worst;
}

function decodeTexels(format, bytes, offset, count) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset);
  const f = formats[format], out = [];
  for (let t = 0; t < count; t++) out.push(f.decode(dv, offset + t * f.bytes));
  return out;
}

// The KDFS 1.3 basic descriptor samples of each format: [channelType, bitOffset, bitLength
// - 1, lower, upper] (float 1.0 = 0x3F800000, -1.0 = 0xBF800000 as int32 -1082130432).
const dfdSamples = {
  rgba32f: [[0xc0, 0, 31, -1082130432, 0x3f800000], [0xc1, 32, 31, -1082130432, 0x3f800000],
            [0xc2, 64, 31, -1082130432, 0x3f800000], [0xcf, 96, 31, -1082130432, 0x3f800000]],
  rgba16f: [[0xc0, 0, 15, -1082130432, 0x3f800000], [0xc1, 16, 15, -1082130432, 0x3f800000],
            [0xc2, 32, 15, -1082130432, 0x3f800000], [0xcf, 48, 15, -1082130432, 0x3f800000]],
  b10g11r11: [[0x80, 0, 10, 0, 0x3f800000], [0x81, 11, 10, 0, 0x3f800000], [0x82, 22, 9, 0, 0x3f800000]],
  e5b9g9r9: [[0x00, 0, 8, 0, 8448], [0x20, 27, 4, 15, 31], [0x01, 9, 8, 0, 8448], [0x21, 27, 4, 15, 31],
             [0x02, 18, 8, 0, 8448], [0x22, 27, 4, 15, 31]],
};

function checkKtx2(cs, refs) {
  const bytes = new Uint8Array(fs.readFileSync(cs.texture));
  const k = readKtx2(bytes);
  const f = formats[cs.format];
  const expect = (what, got, want) => { if (got !== want) fail(`${cs.texture}: ${what} ${got}, expected ${want}`); };
  expect('vkFormat', k.vkFormat, f.vk);
  expect('faceCount', k.faceCount, cs.faces);
  expect('levelCount', k.levels.length, refs.length);
  expect('pixelWidth', k.pixelWidth, refs[0][0].w);
  expect('pixelHeight', k.pixelHeight, refs[0][0].h);
  expect('supercompression', k.supercompressionScheme, 0);
  const d = k.dataFormatDescriptor[0];
  expect('colour model', d.colorModel, 1);
  expect('transfer function (linear)', d.transferFunction, 1);
  expect('bytesPlane0', d.bytesPlane[0], f.bytes);
  const samples = d.samples.map((s) => [s.channelType, s.bitOffset, s.bitLength, s.sampleLower | 0, s.sampleUpper]);
  expect('descriptor samples', JSON.stringify(samples), JSON.stringify(dfdSamples[cs.format]));
  expect('KTXorientation', k.keyValue.KTXorientation, 'rd');
  // ktx-parse gives the values of keys it does not know as bytes (NUL-terminated text here)
  const text = (v) => (typeof v === 'string' ? v : new TextDecoder().decode(v).replace(/\0$/, ''));
  for (const [key, value] of Object.entries(cs.keys || {})) expect(key, k.keyValue[key] && text(k.keyValue[key]), value);
  const again = writeKtx2(k, { keepWriter: true });
  if (Buffer.compare(Buffer.from(again), Buffer.from(bytes)) !== 0)
    fail(`${cs.texture}: ktx-parse writes the parsed container back as different bytes`);
  let worst = 0;
  for (let l = 0; l < Math.min(k.levels.length, refs.length); l++) {
    const data = k.levels[l].levelData, n = refs[l][0].w * refs[l][0].h;
    expect(`level ${l} bytes`, data.byteLength, n * f.bytes * cs.faces);
    for (let face = 0; face < cs.faces; face++) {
      const texels = decodeTexels(cs.format, data, face * n * f.bytes, n);
      worst = Math.max(worst, compareFace(`${cs.texture} level ${l} face ${face}`, cs.format, texels, refs[l][face]));
    }
  }
  return worst;
}

function checkDds(cs, refs) {
  const bytes = new Uint8Array(fs.readFileSync(cs.texture));
  const info = DDSTools.GetDDSInfo(bytes);
  const f = formats[cs.format];
  const expect = (what, got, want) => { if (got !== want) fail(`${cs.texture}: ${what} ${got}, expected ${want}`); };
  expect('dxgiFormat', info.dxgiFormat, f.dxgi);
  expect('isCube', info.isCube, cs.faces === 6);
  expect('mipmapCount', info.mipmapCount, refs.length);
  expect('width', info.width, refs[0][0].w);
  expect('height', info.height, refs[0][0].h);
  const faces = []; // faces[face][level] = texels
  if (cs.format === 'rgba16f' || cs.format === 'rgba32f') {
    const uploads = [];
    const engine = {
      getCaps: () => ({ s3tc: null, textureFloat: true, textureFloatLinearFiltering: true, textureHalfFloat: false }),
      _getRGBABufferInternalSizedFormat: () => 0,
      _uploadDataToTextureDirectly: (tex, data, face, lod) => uploads.push({ data: Float32Array.from(data), face, lod }),
    };
    DDSTools.UploadDDSLevels(engine, {}, bytes, info, true, cs.faces, -1);
    expect('uploads', uploads.length, cs.faces * refs.length);
    for (const u of uploads) {
      const texels = [];
      for (let t = 0; t < u.data.length / 4; t++) texels.push(Array.from(u.data.subarray(4 * t, 4 * t + 4)));
      (faces[u.face] ||= [])[u.lod] = texels;
    }
  } else {
    // DX10 payload: face by face, each face's levels largest first, after 4 + 124 + 20 bytes.
    let at = 148;
    for (let face = 0; face < cs.faces; face++)
      for (let l = 0; l < refs.length; l++) {
        const n = refs[l][0].w * refs[l][0].h;
        (faces[face] ||= [])[l] = decodeTexels(cs.format, bytes, at, n);
        at += n * f.bytes;
      }
    expect('file size', bytes.byteLength, at);
  }
  let worst = 0;
  for (let face = 0; face < cs.faces; face++)
    for (let l = 0; l < refs.length; l++) {
      const texels = faces[face] && faces[face][l];
      if (!texels) { fail(`${cs.texture}: no data for face ${face} level ${l}`); continue; }
      worst = Math.max(worst, compareFace(`${cs.texture} face ${face} level ${l}`, cs.format, texels, refs[l][face]));
    }
  return worst;
}

const cases = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
for (const cs of cases) {
  const refs = references(cs);
  const worst = cs.texture.endsWith('.ktx2') ? checkKtx2(cs, refs) : checkDds(cs, refs);
  console.log(`${cs.texture}: ${cs.format}, ${cs.faces} face(s), ${refs.length} levels; worst error ${worst.toFixed(3)} of the format's rounding tolerance`);
}
if (failures.length) {
  console.log(`${failures.length} failure(s)`);
  process.exit(1);
}
console.log('all textures match');
