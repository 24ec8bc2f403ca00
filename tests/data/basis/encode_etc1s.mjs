// Encodes the procedural test images of tests/unit/etc1s_test.cpp as Basis Universal
// ETC1S (BasisLZ) KTX2 files with the Basis Universal encoder that the `ktx2-encoder`
// npm package ships (WebAssembly): texel has no ETC1S encoder of its own, and the files
// come from the reference implementation that way.
//
//   npm install --prefix DIR ktx2-encoder@0.6.0
//   node encode_etc1s.mjs DIR OUT_DIR
//
// Writes OUT_DIR/etc1s_rgb.ktx2 (42x26 opaque, mips, sRGB) and OUT_DIR/etc1s_rgba.ktx2
// (36x20 with alpha, mips, linear) and OUT_DIR/etc1s_detail.ktx2 (64x64 with noise at
// the highest quality, for large codebooks). regenerate.sh then decodes them with the
// transcoder of three.js for the reference texels.
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';

const [dir, outDir] = process.argv.slice(2);
const entry = path.join(dir, 'node_modules/ktx2-encoder/dist/node/index.js');
const { encodeToKTX2 } = await import(pathToFileURL(entry).href);

// A colour ramp with a hard diagonal edge and rings; alpha a ramp crossed by a bar;
// `noise` adds a hashed texel-level noise of that amplitude (larger codebooks).
function pattern(w, h, withAlpha, noise = 0) {
  const data = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const i = (y * w + x) * 4;
      const r = Math.hypot(x - w / 3, y - h / 2);
      const ring = Math.sin(r * 0.9) > 0;
      const edge = x + y > (w + h) / 2;
      const n = noise * (((Math.imul(x * 73856093 ^ y * 19349663, 83492791) >>> 0) % 256) / 255 - 0.5);
      data[i] = Math.round((255 * x) / (w - 1));
      data[i + 1] = edge ? 40 : Math.round((255 * y) / (h - 1));
      data[i + 2] = Math.max(0, Math.min(255, Math.round((ring ? 220 : 30) + n)));
      data[i + 3] = withAlpha ? (Math.abs(y - h / 2) < 3 ? 255 : Math.round((255 * x) / (w - 1))) : 255;
    }
  }
  return { data, width: w, height: h };
}

async function encode(name, image, srgb, qualityLevel = 128) {
  const ktx2 = await encodeToKTX2(new Uint8Array(1), {
    isUASTC: false,
    generateMipmap: true,
    isSetKTX2SRGBTransferFunc: srgb,
    isPerceptual: srgb,
    qualityLevel,
    compressionLevel: 2,
    imageDecoder: async () => image,
  });
  fs.writeFileSync(path.join(outDir, name), ktx2);
  console.log(name, ktx2.length, 'bytes');
}

fs.mkdirSync(outDir, { recursive: true });
await encode('etc1s_rgb.ktx2', pattern(42, 26, false), true);
await encode('etc1s_rgba.ktx2', pattern(36, 20, true), false);
await encode('etc1s_detail.ktx2', pattern(64, 64, false, 160), true, 255);
