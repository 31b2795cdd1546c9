// Compares two float images (PFM) pixel by pixel, optionally only where a mask is set, and
// prints one JSON line: the relative RMSE of the linear values, and the mean absolute
// difference after the tone curve v / (1 + v) (which weighs a sun like the sky around it).
//
//   node compare_images.mjs A.pfm B.pfm [--inside-circle cx,cy,r] [--outside-circle cx,cy,r]
//   node compare_images.mjs --batch FILE   (one comparison per line of FILE)
import fs from 'node:fs';

function readPfm(p) {
  const buf = fs.readFileSync(p);
  const head = buf.subarray(0, 64).toString('latin1').split(/\s+/);
  const w = +head[1], h = +head[2], le = +head[3] < 0;
  let pos = 0;
  for (let k = 0; k < 4; k++) { while (/\s/.test(String.fromCharCode(buf[pos]))) pos++; while (!/\s/.test(String.fromCharCode(buf[pos]))) pos++; }
  pos++;
  const nc = head[0] === 'PF' ? 3 : 1;
  const dv = new DataView(buf.buffer, buf.byteOffset + pos);
  const px = new Float64Array(w * h * 3);
  for (let row = 0; row < h; row++)
    for (let i = 0; i < w; i++)
      for (let c = 0; c < 3; c++)
        px[((h - 1 - row) * w + i) * 3 + c] = dv.getFloat32(((row * w + i) * nc + Math.min(c, nc - 1)) * 4, le);
  return { w, h, px };  // row 0 at the top
}

// argv-style arguments: A B [--inside-circle cx,cy,r] [--outside-circle cx,cy,r].
function compare(args) {
  const [a, b] = [readPfm(args[0]), readPfm(args[1])];
  if (a.w !== b.w || a.h !== b.h) return { error: 'sizes differ' };
  let mask = () => true;
  const arg = (name) => { const i = args.indexOf(name); return i > 0 ? args[i + 1].split(',').map(Number) : null; };
  const inside = arg('--inside-circle'), outside = arg('--outside-circle');
  if (inside) mask = (i, j) => Math.hypot(i + 0.5 - inside[0], j + 0.5 - inside[1]) < inside[2];
  if (outside) mask = (i, j) => Math.hypot(i + 0.5 - outside[0], j + 0.5 - outside[1]) > outside[2];
  let se = 0, ss = 0, td = 0, n = 0;
  for (let j = 0; j < a.h; j++)
    for (let i = 0; i < a.w; i++) {
      if (!mask(i, j)) continue;
      n++;
      for (let c = 0; c < 3; c++) {
        const x = a.px[(j * a.w + i) * 3 + c], y = b.px[(j * a.w + i) * 3 + c];
        se += (x - y) ** 2;
        ss += x * x;
        td += Math.abs(x / (1 + x) - y / (1 + y));
      }
    }
  return { pixels: n, relative_rmse: Math.sqrt(se / ss), tonemapped_mad: td / (3 * n) };
}

if (process.argv[2] === '--batch') {
  // One comparison per line of the file (its arguments, space-separated); one line out per
  // line in: "relative_rmse tonemapped_mad", or "error ..." (a single process for them all).
  for (const line of fs.readFileSync(process.argv[3], 'utf8').split('\n')) {
    if (!line.trim()) continue;
    const m = compare(line.trim().split(/\s+/));
    console.log(m.error ? 'error ' + m.error : m.relative_rmse.toFixed(4) + ' ' + m.tonemapped_mad.toFixed(4));
  }
} else {
  const m = compare(process.argv.slice(2));
  console.log(JSON.stringify(m));
  if (m.error) process.exit(1);
}
