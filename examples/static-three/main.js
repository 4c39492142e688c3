// Colours a polygon mesh by its vertex mean curvature and draws its real
// polygon edges (never the display triangulation).
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { init, Mesh, bufferGeometryArrays } from "polyddg";

const status = document.getElementById("status");
const url = new URLSearchParams(location.search).get("mesh") ?? "../spot_control_mesh.obj";

await init();
const mesh = Mesh.fromObj(await (await fetch(url)).text());
const g = bufferGeometryArrays(mesh);
const H = mesh.meanCurvature();

// Blue–white–red, symmetric about zero, clipped at the 95th percentile of |H|; grey where undefined.
const magnitudes = Float64Array.from(H.filter(Number.isFinite), Math.abs).sort();
const scale = magnitudes[Math.floor(0.95 * (magnitudes.length - 1))] || 1;
const colors = new Float32Array(3 * mesh.vertexCount);
H.forEach((h, v) => {
  const t = Math.max(-1, Math.min(1, h / scale));
  const rgb = !Number.isFinite(h) ? [0.6, 0.6, 0.6] : t > 0 ? [1, 1 - t, 1 - t] : [1 + t, 1 + t, 1];
  colors.set(rgb, 3 * v);
});

const geometry = new THREE.BufferGeometry();
geometry.setAttribute("position", new THREE.BufferAttribute(g.position, 3));
geometry.setAttribute("normal", new THREE.BufferAttribute(g.normal, 3));
geometry.setAttribute("color", new THREE.BufferAttribute(colors, 3));
geometry.setIndex(new THREE.BufferAttribute(g.index, 1));
const edges = new THREE.BufferGeometry().setAttribute("position", new THREE.BufferAttribute(g.edgePositions, 3));

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeef0f4);
scene.add(new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ vertexColors: true, side: THREE.DoubleSide })));
scene.add(new THREE.LineSegments(edges, new THREE.LineBasicMaterial({ color: 0x1c2330, transparent: true, opacity: 0.3 })));
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.5));
geometry.computeBoundingSphere();
const { center, radius } = geometry.boundingSphere;
const camera = new THREE.PerspectiveCamera(35, innerWidth / innerHeight, radius / 100, radius * 100);
camera.position.copy(center).add(new THREE.Vector3(-1, 0.5, -1.6).multiplyScalar(radius * 1.8));
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setSize(innerWidth, innerHeight);
document.body.append(renderer.domElement);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(center);
controls.addEventListener("change", () => renderer.render(scene, camera));
controls.update();
renderer.render(scene, camera);

status.textContent = `${mesh.vertexCount} vertices, ${mesh.faceCount} faces; mean curvature ±${scale.toPrecision(3)} (95th percentile)`;
mesh.free();
