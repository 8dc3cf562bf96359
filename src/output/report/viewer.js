/* A state page's 3D view: the report's shared helicopter and the state's store (each a glTF
 * file that a script put in window.JT_GLB as base64: a page opened from disk may not read
 * files), played over the stored flight. Uses three.js r111 (Debian's libjs-three) as classic
 * scripts: THREE, THREE.GLTFLoader, THREE.OrbitControls. window.jtViewer is its interface, for
 * the controls below and for the browser tests (tests/report/). */
(function () {
  "use strict";
  var api = window.jtViewer = { ready: false, error: null, duration: 0, time: 0 };
  var canvas = document.getElementById("view3d");
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true,
                                           preserveDrawingBuffer: true });
  renderer.setClearColor(0xeef1f4);
  var scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x777777, 1.0));
  var sun = new THREE.DirectionalLight(0xffffff, 0.5);
  sun.position.set(2, 4, 3);
  scene.add(sun);
  var camera = new THREE.PerspectiveCamera(35, canvas.width / canvas.height, 0.05, 2000);
  var controls = new THREE.OrbitControls(camera, canvas);
  var mixer = null, action = null, store = null, heli = null;
  var follow = false, playing = false, speed = 0.25;
  var last = 0, offset = new THREE.Vector3();

  function buffer(b64) {
    var s = atob(b64), a = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) a[i] = s.charCodeAt(i);
    return a.buffer;
  }

  function load(key) {
    return new Promise(function (ok, fail) {
      if (!window.JT_GLB || !window.JT_GLB[key]) { fail(new Error("no " + key + " data")); return; }
      new THREE.GLTFLoader().parse(buffer(window.JT_GLB[key]), "", ok, fail);
    });
  }

  /* The closest points and the contact stay visible through the meshes. */
  function onTop(root) {
    ["closest-points", "contact"].forEach(function (name) {
      var node = root.getObjectByName(name);
      if (!node) return;
      node.traverse(function (o) {
        if (o.material) { o.material.depthTest = false; o.material.transparent = true; }
        o.renderOrder = 10;
      });
    });
  }

  function render() {
    if (follow && store) {
      var p = new THREE.Vector3();
      store.getWorldPosition(p);
      camera.position.copy(p).add(offset);
      controls.target.copy(p);
    }
    controls.update();
    renderer.render(scene, camera);
  }

  function show(t) {
    api.time = Math.max(0, Math.min(api.duration, t));
    if (mixer) { action.paused = false; mixer.setTime(api.time); }
    scene.updateMatrixWorld(true);
    document.getElementById("time").textContent = api.time.toFixed(3) + " s";
    document.getElementById("scrub").value = String(Math.round(1000 * api.time /
                                                               (api.duration || 1)));
    render();
  }

  function frame(now) {
    if (!playing) return;
    var dt = last ? (now - last) / 1000 : 0;
    last = now;
    var t = api.time + dt * speed;
    show(t > api.duration ? 0 : t);
    requestAnimationFrame(frame);
  }

  function home() {
    var box = new THREE.Box3().setFromObject(heli), c = new THREE.Vector3();
    box.getCenter(c);
    var r = box.getSize(new THREE.Vector3()).length() / 2;
    camera.position.set(c.x - 1.6 * r, c.y + 0.7 * r, c.z + 0.2 * r); /* from the right, above */
    controls.target.copy(c);
    camera.near = r / 100;
    camera.far = 50 * r;
    camera.updateProjectionMatrix();
  }

  function wire() {
    var play = document.getElementById("play");
    play.addEventListener("click", function () {
      playing = !playing;
      play.textContent = playing ? "Pause" : "Play";
      last = 0;
      if (playing) requestAnimationFrame(frame);
    });
    document.getElementById("scrub").addEventListener("input", function (e) {
      show(api.duration * Number(e.target.value) / 1000);
    });
    document.getElementById("speed").addEventListener("change", function (e) {
      speed = Number(e.target.value);
    });
    document.getElementById("camera").addEventListener("change", function (e) {
      follow = e.target.value === "store";
      if (follow && store) {
        var p = new THREE.Vector3();
        store.getWorldPosition(p);
        offset.copy(camera.position).sub(controls.target);
      } else if (heli) {
        home();
      }
      render();
    });
    controls.addEventListener("change", function () {
      if (follow) offset.copy(camera.position).sub(controls.target);
      if (!playing) renderer.render(scene, camera);
    });
  }

  /* For the tests: a camera of known pose, the helicopter hidden or shown, a time, and where a
   * point of glTF's axes lands in the canvas' pixels. */
  api.setTime = show;
  api.setCamera = function (position, target, fov) {
    follow = false;
    camera.fov = fov;
    camera.near = 0.05;
    camera.far = 2000;
    camera.position.fromArray(position);
    controls.target.fromArray(target);
    camera.updateProjectionMatrix();
    render();
  };
  api.showHelicopter = function (on) { if (heli) heli.visible = on; render(); };
  api.storePosition = function () {
    var p = new THREE.Vector3();
    store.getWorldPosition(p);
    return p.toArray();
  };

  wire();
  Promise.all([load("helicopter"), load("store")]).then(function (g) {
    heli = g[0].scene;
    /* translucent discs must not hide what lies behind them from the depth test */
    heli.traverse(function (o) {
      if (o.material && o.material.transparent) o.material.depthWrite = false;
    });
    scene.add(heli);
    scene.add(g[1].scene);
    onTop(g[1].scene);
    store = g[1].scene.getObjectByName("store");
    var clip = g[1].animations[0];
    mixer = new THREE.AnimationMixer(g[1].scene);
    /* once, held at the end: the flight's last sample shows at the slider's end, not the
     * release again */
    action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    api.duration = clip.duration;
    home();
    show(0);
    api.ready = true;
  }).catch(function (e) {
    api.error = String(e && e.message ? e.message : e);
    console.error("jettison 3D view: " + api.error);
  });
})();
