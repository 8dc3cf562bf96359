// Loads a .glb with three.js's GLTFLoader (npm three, pinned in package.json), as a web viewer
// would, plays its animation and prints what three.js makes of it:
//
//   meshes 11 triangles 67108 animations 1 duration 3
//   t 0.5 store 0:x,y,z 1:x,y,z 2:x,y,z 3:x,y,z
//
// one line per time given: the world positions of the store node's local points (0,0,0),
// (1,0,0), (0,1,0), (0,0,1) at that time (glTF axes). The tests of `jettison view`
// (tests/output/test_gltf.c) compare them with the stored trajectory. Exit 1 when three.js
// cannot load the file.
//
//   node tools/gltf-validator/three-load.mjs state.glb 0 0.5 1.0
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const [file, ...times] = process.argv.slice(2);
const buf = readFileSync(file);
const bytes = buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
new GLTFLoader().parse(bytes, '', (gltf) => {
    let meshes = 0, triangles = 0;
    gltf.scene.traverse((o) => {
        if (o.isMesh) {
            meshes++;
            triangles += o.geometry.index ? o.geometry.index.count / 3 : 0;
        }
    });
    const clip = gltf.animations[0];
    console.log(`meshes ${meshes} triangles ${triangles} animations ${gltf.animations.length} ` +
                `duration ${clip ? clip.duration : 0}`);
    const mixer = new THREE.AnimationMixer(gltf.scene);
    for (const c of gltf.animations) {
        // once, held at the end (a viewer's default loop would wrap the last sample to the first)
        const action = mixer.clipAction(c).setLoop(THREE.LoopOnce, 1);
        action.clampWhenFinished = true;
        action.play();
    }
    const store = gltf.scene.getObjectByName('store');
    for (const t of times) {
        mixer.setTime(Number(t));
        gltf.scene.updateMatrixWorld(true);
        const pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]].map((p, k) => {
            const w = new THREE.Vector3(...p).applyMatrix4(store.matrixWorld);
            return `${k}:${w.x},${w.y},${w.z}`;
        });
        console.log(`t ${t} store ${pts.join(' ')}`);
    }
}, (e) => {
    console.error(`${file}: three.js cannot load it: ${e.message ?? e}`);
    process.exitCode = 1;
});
