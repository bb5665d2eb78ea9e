// The VIFS viewer: plays a .glb written by `vifs animate` (three.js), with play/pause, speed, a
// time slider, a trajectory trail, and a slow-motion default so the wingbeat can be seen.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
document.body.prepend(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdfe8ef);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(1, 2, 1);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.0005, 50);
// behind, left of and above the insect, inside a tunnel (three.js is y-up: world x, z, -y)
camera.position.set(-0.035, 0.012, -0.02);
const controls = new OrbitControls(camera, renderer.domElement);
const $ = (id) => document.getElementById(id);

const state = { mixer: null, action: null, duration: 0, playing: true, speed: 0.02, insect: null, ready: false };
window.vifs = {
  get ready() { return state.ready; },
  get duration() { return state.duration; },
  get time() { return state.action ? state.action.time : 0; },
  setTime(t) { seek(t); },
  // fraction of insect-coloured pixels (the brown body, the red force arrows: red well above
  // blue, unlike the grey stripes and the blue-grey sky) in the middle of the picture, for tests
  insectPixelFraction() {
    const c = document.createElement('canvas');
    const w = renderer.domElement.width, h = renderer.domElement.height;
    c.width = w; c.height = h;
    const g = c.getContext('2d');
    g.drawImage(renderer.domElement, 0, 0);
    const d = g.getImageData(Math.floor(w * 0.3), Math.floor(h * 0.3), Math.floor(w * 0.4), Math.floor(h * 0.4)).data;
    let insect = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] > d[i + 2] + 20) insect++;
    return insect / (d.length / 4);
  },
};

function seek(t) {
  if (!state.action) return;
  state.action.time = Math.min(Math.max(t, 0), state.duration);
  state.mixer.update(0);
  render();
}

function trail(gltf) {
  // the insect's translation track, drawn in the same (z-up) world node it moves in
  const track = gltf.animations[0].tracks.find((t) => t.name === 'insect.position');
  if (!track) return;
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(track.values), 3));
  const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: 0x2266cc }));
  line.name = 'trail';
  gltf.scene.getObjectByName('world').add(line);
}

function show(gltf) {
  $('drop').style.display = 'none';
  scene.add(gltf.scene);
  state.insect = gltf.scene.getObjectByName('insect');
  state.mixer = new THREE.AnimationMixer(gltf.scene);
  const clip = gltf.animations[0];
  state.duration = clip.duration;
  state.action = state.mixer.clipAction(clip);
  state.action.play();
  $('time').max = String(clip.duration);
  trail(gltf);
  seek(0);
  state.ready = true;
}

function load(buffer) {
  new GLTFLoader().parse(buffer, '', show, (e) => console.error('cannot read the animation:', e.message || e));
}

const params = new URLSearchParams(location.search);
// a page from `vifs animate --html` carries its flight as base64
const embedded = document.getElementById('vifs-flight');
if (embedded) {
  load(Uint8Array.from(atob(embedded.textContent.trim()), (c) => c.charCodeAt(0)).buffer);
} else if (params.get('src')) {
  fetch(params.get('src')).then((r) => r.arrayBuffer()).then(load).catch((e) => console.error('cannot fetch', params.get('src'), e));
}
if (params.get('paused')) state.playing = false;
$('file').addEventListener('change', (e) => e.target.files[0].arrayBuffer().then(load));
document.body.addEventListener('dragover', (e) => e.preventDefault());
document.body.addEventListener('drop', (e) => { e.preventDefault(); e.dataTransfer.files[0].arrayBuffer().then(load); });
$('play').addEventListener('click', () => { state.playing = !state.playing; $('play').textContent = state.playing ? 'Pause' : 'Play'; });
$('play').textContent = state.playing ? 'Pause' : 'Play';
$('speed').addEventListener('change', (e) => { state.speed = Number(e.target.value); });
$('time').addEventListener('input', (e) => seek(Number(e.target.value)));
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

const clock = new THREE.Clock();
const target = new THREE.Vector3();
function render() {
  if (state.insect && $('follow').checked) {
    state.insect.getWorldPosition(target);
    camera.position.add(target.clone().sub(controls.target));
    controls.target.copy(target);
  }
  controls.update();
  renderer.render(scene, camera);
  if (state.action) {
    $('time').value = String(state.action.time);
    $('label').textContent = `t = ${state.action.time.toFixed(4)} s`;
  }
}
renderer.setAnimationLoop(() => {
  const dt = clock.getDelta();
  if (state.mixer && state.playing) {
    state.mixer.update(dt * state.speed);
    if (state.action.time >= state.duration) state.action.time = 0;
  }
  render();
});
