// three.js, as an application would use it, on envmap's outputs: a KTX2 cube (KTX2Loader)
// or a Radiance lat-long (HDRLoader, EquirectangularReflectionMapping) as the scene's
// background, seen by a perspective camera, optionally with a perfect mirror sphere
// (MeshBasicMaterial with the map as envMap). Renders into a float target and returns the
// linear RGB pixels, bottom row first (WebGL's order).
import * as THREE from 'three';
import { KTX2Loader } from 'three/addons/loaders/KTX2Loader.js';
import { HDRLoader } from 'three/addons/loaders/HDRLoader.js';

const renderer = new THREE.WebGLRenderer({ antialias: false });
const ktx2 = new KTX2Loader();
ktx2.detectSupport(renderer);

// KTX2Loader gives an uncompressed cube as one DataTexture whose levels hold the six faces
// one after the other (three r187 makes cube textures only from transcoded KTX2). The
// faces become a CubeTexture of DataTextures, as three's HDRCubeTextureLoader builds them.
function cubeFromKtx2(t) {
  const face = (level, f) => {
    const n = level.data.length / 6;
    const d = new THREE.DataTexture(level.data.subarray(f * n, (f + 1) * n), level.width, level.height, t.format, t.type);
    return d;
  };
  const levels = t.mipmaps;
  const cube = new THREE.CubeTexture([0, 1, 2, 3, 4, 5].map((f) => face(levels[0], f)));
  cube.mipmaps = levels.slice(1).map((level) => ({ image: [0, 1, 2, 3, 4, 5].map((f) => face(level, f)) }));
  cube.format = t.format;
  cube.type = t.type;
  cube.colorSpace = t.colorSpace;
  cube.generateMipmaps = false;
  cube.minFilter = levels.length > 1 ? THREE.LinearMipmapLinearFilter : THREE.LinearFilter;
  cube.magFilter = THREE.LinearFilter;
  cube.needsUpdate = true;
  return cube;
}

async function load(url, baseOnly) {
  if (url.endsWith('.ktx2')) {
    const t = await ktx2.loadAsync(url);
    if (baseOnly) t.mipmaps = t.mipmaps.slice(0, 1);
    return cubeFromKtx2(t);
  }
  const t = await new HDRLoader().setDataType(THREE.FloatType).loadAsync(url);
  t.mapping = THREE.EquirectangularReflectionMapping;
  return t;
}

// spec: { map, width, height, fov (vertical, degrees), yaw, pitch, roll (degrees, camera
// turned by Ry(yaw) Rx(pitch) Rz(roll)), eye: [x, y, z] with target the origin, sphere }
window.envmapRender = async (spec) => {
  const map = await load(spec.map, spec.baseOnly);
  const scene = new THREE.Scene();
  scene.background = map;
  const camera = new THREE.PerspectiveCamera(spec.fov, spec.width / spec.height, 0.01, 100);
  if (spec.eye) {
    camera.position.set(...spec.eye);
    camera.lookAt(0, 0, 0);
  } else {
    const r = Math.PI / 180;
    camera.rotation.set(spec.pitch * r, spec.yaw * r, spec.roll * r, 'YXZ');
  }
  if (spec.sphere) {
    const mirror = new THREE.MeshBasicMaterial({ envMap: map });
    scene.add(new THREE.Mesh(new THREE.SphereGeometry(1, 720, 360), mirror));
  }
  const target = new THREE.WebGLRenderTarget(spec.width, spec.height, { type: THREE.FloatType });
  renderer.setRenderTarget(target);
  renderer.render(scene, camera);
  const px = new Float32Array(spec.width * spec.height * 4);
  renderer.readRenderTargetPixels(target, 0, 0, spec.width, spec.height, px);
  renderer.setRenderTarget(null);
  target.dispose();
  map.dispose();
  return Array.from(px);
};
window.envmapReady = true;
