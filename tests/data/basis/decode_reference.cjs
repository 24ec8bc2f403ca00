// Decodes KTX2 Basis Universal textures with the Basis Universal transcoder that the
// `three` npm package ships (examples/jsm/libs/basis/, JavaScript + WebAssembly), to
// RGBA32, and writes 8-bit RGBA crops as raw bytes: the independent reference that
// texel's UASTC decoder is checked against (tests/unit/uastc_test.cpp).
//
//   npm install --prefix THREE_DIR three@0.187.0
//   node decode_reference.cjs THREE_DIR OUT_DIR FILE.ktx2[@X,Y,SIZE] ...
//
// Each job writes OUT_DIR/<file stem>.level<L>.x<X>y<Y>s<S>.rgba for every level: the
// S x S texels from (X, Y) (both halved per level, clipped to the level); without
// @X,Y,SIZE the whole level, as OUT_DIR/<file stem>.level<L>.rgba. regenerate.sh lists
// the jobs of the files kept here.
'use strict';
const fs = require('fs');
const path = require('path');

const [threeDir, outDir, ...jobs] = process.argv.slice(2);
const basisDir = path.join(threeDir, 'node_modules/three/examples/jsm/libs/basis');
// The package is an ES module package, so its CommonJS transcoder is evaluated directly.
const source = fs.readFileSync(path.join(basisDir, 'basis_transcoder.js'), 'utf8');
const shim = { exports: {} };
new Function('module', 'exports', 'require', '__filename', '__dirname', source)(
    shim, shim.exports, require, path.join(basisDir, 'basis_transcoder.js'), basisDir);
const BASIS = shim.exports;
const wasmBinary = fs.readFileSync(path.join(basisDir, 'basis_transcoder.wasm'));

BASIS({ wasmBinary }).then((m) => {
  m.initializeBasis();
  fs.mkdirSync(outDir, { recursive: true });
  for (const job of jobs) {
    const [file, where] = job.split('@');
    const [x0, y0, size] = where ? where.split(',').map(Number) : [0, 0, 0];
    const ktx = new m.KTX2File(new Uint8Array(fs.readFileSync(file)));
    if (!ktx.isValid() || !ktx.startTranscoding()) {
      throw new Error(file + ': not a KTX2 file the transcoder reads');
    }
    const stem = path.basename(file, '.ktx2');
    for (let level = 0; level < ktx.getLevels(); level++) {
      const info = ktx.getImageLevelInfo(level, 0, 0);
      const w = info.origWidth, h = info.origHeight;
      const dst = new Uint8Array(ktx.getImageTranscodedSizeInBytes(level, 0, 0, 13));
      if (!ktx.transcodeImage(dst, level, 0, 0, 13, 0, -1, -1)) {
        throw new Error(file + ': level ' + level + ' does not transcode');
      }
      let name = `${stem}.level${level}.rgba`;
      if (where) {
        const cx = Math.min(x0 >> level, w - 1), cy = Math.min(y0 >> level, h - 1);
        const cs = Math.min(size, w - cx, h - cy);
        const crop = Buffer.alloc(cs * cs * 4);
        for (let y = 0; y < cs; y++) {
          Buffer.from(dst.buffer, dst.byteOffset + ((cy + y) * w + cx) * 4, cs * 4).copy(crop, y * cs * 4);
        }
        name = `${stem}.level${level}.x${cx}y${cy}s${cs}.rgba`;
        fs.writeFileSync(path.join(outDir, name), crop);
      } else {
        fs.writeFileSync(path.join(outDir, name), dst);
      }
      console.log(name, w + 'x' + h, ktx.isUASTC() ? 'UASTC' : 'ETC1S');
    }
    ktx.close();
    ktx.delete();
  }
});
