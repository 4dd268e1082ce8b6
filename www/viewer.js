// The 3D view (three.js only): panels as extruded outlines posed by the planner, crease lines,
// the workbench, fixtures, the robot's base and reach envelope, the tool during a fold.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/addons/renderers/CSS2DRenderer.js';

const HIGHLIGHT = new THREE.Color(0xe5484d);
const VALLEY = 0x1f6feb;
const MOUNTAIN = 0xd92d20;
const PICKED = 0xf59e0b;

export class Viewer {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(0xe9edf2);
    container.appendChild(this.renderer.domElement);
    this.labels = new CSS2DRenderer();
    Object.assign(this.labels.domElement.style, { position: 'absolute', top: '0', left: '0', pointerEvents: 'none' });
    container.appendChild(this.labels.domElement);

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 1, 20000);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(-600, -900, 1500);
    this.scene.add(sun);

    this.table = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), new THREE.MeshStandardMaterial({ color: 0xc8ced6, roughness: 0.9 }));
    this.scene.add(this.table);
    this.cellGroup = new THREE.Group();
    this.scene.add(this.cellGroup);
    this.cartonGroup = new THREE.Group();
    this.scene.add(this.cartonGroup);
    this.tool = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), new THREE.MeshStandardMaterial({ color: 0x3a4757, transparent: true, opacity: 0.85 }));
    this.tool.matrixAutoUpdate = false;
    this.tool.visible = false;
    this.scene.add(this.tool);
    this.panels = [];

    // A click (not a drag) on a panel picks it: `onPick({ panel })`.
    const raycaster = new THREE.Raycaster();
    this.ray = new THREE.Raycaster();
    let down = null;
    this.renderer.domElement.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
    this.renderer.domElement.addEventListener('pointerup', (e) => {
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
      const r = this.renderer.domElement.getBoundingClientRect();
      raycaster.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), this.camera);
      const hit = raycaster.intersectObjects(this.panels, false)[0];
      if (hit) this.onPick?.({ panel: hit.object.userData.id });
    });
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
    // Rendered on demand: when a method below changed the scene, or the camera moved (the
    // controls report it, damping included). An idle page costs no frames, so it answers at once
    // (a software-GL frame of a large carton takes tens of milliseconds).
    this.dirty = true;
    const loop = () => {
      if (this.controls.update() || this.dirty) {
        this.dirty = false;
        this.renderer.render(this.scene, this.camera);
        this.labels.render(this.scene, this.camera);
        this.declutter();
      }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
    for (const name of ['resize', 'setCarton', 'layoutTable', 'frame', 'fit', 'setPoses', 'highlight', 'setCell', 'setTool', 'pickCrease']) {
      const method = this[name];
      this[name] = (...args) => { this.dirty = true; return method.apply(this, args); };
    }
  }

  resize() {
    const { clientWidth: w, clientHeight: h } = this.container;
    if (!w || !h) return;
    this.renderer.setSize(w, h);
    this.labels.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  /** Builds the panels: `outlines` [{id, outline}], `creases` [{id, child index, line, final}],
   *  thickness; the camera is framed on them unless `keepView`. */
  setCarton(outlines, creases, thickness, keepView = false) {
    // Clearing the group detaches the meshes only: the labels under them keep their DOM nodes
    // and the geometries their buffers unless released here.
    this.cartonGroup.traverse((o) => {
      if (o.isCSS2DObject) o.element.remove();
      o.geometry?.dispose();
      o.material?.dispose();
    });
    this.cartonGroup.clear();
    this.panels = outlines.map(({ id, outline }, i) => {
      const shape = new THREE.Shape(outline.map(([x, y]) => new THREE.Vector2(x, y)));
      const geometry = new THREE.ExtrudeGeometry(shape, { depth: thickness, bevelEnabled: false });
      const color = new THREE.Color().setHSL((i * 0.137) % 1, 0.45, 0.62);
      const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({ color, roughness: 0.8, side: THREE.DoubleSide }));
      mesh.matrixAutoUpdate = false;
      mesh.userData = { id, color };
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0x5b4a35 }));
      mesh.add(edges);
      const [cx, cy] = outline.reduce(([a, b], [x, y]) => [a + x / outline.length, b + y / outline.length], [0, 0]);
      const tag = document.createElement('div');
      tag.className = 'label3d';
      tag.textContent = id;
      const label = new CSS2DObject(tag);
      label.position.set(cx, cy, thickness + 1);
      mesh.add(label);
      this.cartonGroup.add(mesh);
      return mesh;
    });
    // Creases in Origami Simulator's colours: valley (positive) blue, mountain (negative) red,
    // each with its id at its middle, riding on the panel it turns.
    this.creases = new Map();
    for (const { id, child, line, final } of creases) {
      const valley = final >= 0;
      const g = new THREE.BufferGeometry().setFromPoints(line.map(([x, y]) => new THREE.Vector3(x, y, thickness + 0.3)));
      const material = valley
        ? new THREE.LineDashedMaterial({ color: VALLEY, dashSize: 6, gapSize: 4 })
        : new THREE.LineDashedMaterial({ color: MOUNTAIN, dashSize: 10, gapSize: 3 });
      const drawn = new THREE.Line(g, material).computeLineDistances();
      this.panels[child].add(drawn);
      const tag = document.createElement('div');
      tag.className = `label3d crease ${valley ? 'valley' : 'mountain'}`;
      tag.textContent = id;
      tag.dataset.crease = id;
      tag.addEventListener('click', () => this.onPick?.({ crease: id }));
      const label = new CSS2DObject(tag);
      label.position.set((line[0][0] + line[1][0]) / 2, (line[0][1] + line[1][1]) / 2, thickness + 1);
      this.panels[child].add(label);
      this.creases.set(id, { drawn, tag, colour: valley ? VALLEY : MOUNTAIN });
    }
    const box = new THREE.Box3();
    outlines.forEach(({ outline }) => outline.forEach(([x, y]) => box.expandByPoint(new THREE.Vector3(x, y, 0))));
    this.extent = box;
    this.layoutTable();
    if (!keepView) this.frame();
  }

  layoutTable() {
    const box = this.extent.clone();
    for (const m of this.cellGroup.children) if (m.userData.bench) box.union(new THREE.Box3().setFromObject(m));
    const size = box.getSize(new THREE.Vector3());
    const centre = box.getCenter(new THREE.Vector3());
    this.table.scale.set(size.x + 300, size.y + 300, 20);
    this.table.position.set(centre.x, centre.y, -10.2);
  }

  /** What the camera should frame: the blank, and with a cell its fixtures, cups, dispenser and
   *  robot base (not the reach envelope, which would dwarf the carton). */
  framed() {
    const box = this.extent.clone();
    for (const m of this.cellGroup.children) if (m.userData.bench) box.union(new THREE.Box3().setFromObject(m));
    return box;
  }

  /** The default view: from the front left, above, the whole of `framed()` in sight. */
  frame() {
    this.look(this.framed(), new THREE.Vector3(-0.3, -1, 0.85));
  }

  /** Keeps the viewing direction and fits what is shown now: the carton as posed, and the cell. */
  fit() {
    const box = this.framed();
    for (const mesh of this.panels) box.union(new THREE.Box3().setFromObject(mesh));
    this.look(box, this.camera.position.clone().sub(this.controls.target));
  }

  /** Aims at `box`'s centre from `direction`, far enough that its bounding sphere fits both ways. */
  look(box, direction) {
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(1, box.getSize(new THREE.Vector3()).length() / 2);
    const half = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const narrow = Math.min(half, Math.atan(Math.tan(half) * this.camera.aspect));
    const distance = (radius / Math.sin(narrow)) * 1.05;
    this.controls.target.copy(centre);
    this.camera.position.copy(centre).addScaledVector(direction.normalize(), distance);
    this.camera.far = Math.max(20000, distance * 4);
    this.camera.updateProjectionMatrix();
  }

  /** Hides labels that a panel hides or that overlap a label of higher rank (the picked crease,
   *  then panels, then creases), so that what is shown can be read. */
  declutter() {
    const labels = [];
    this.cartonGroup.traverse((o) => { if (o.isCSS2DObject && o.element.style.display !== 'none') labels.push(o); });
    const rank = (o) => (o.element.classList.contains('picked') ? 0 : o.element.classList.contains('crease') ? 2 : 1);
    labels.sort((a, b) => rank(a) - rank(b));
    const eye = this.camera.position;
    const placed = [];
    for (const o of labels) {
      const at = o.getWorldPosition(new THREE.Vector3());
      const towards = at.clone().sub(eye);
      const far = towards.length();
      this.ray.set(eye, towards.normalize());
      this.ray.far = far - 2;
      const hit = this.ray.intersectObjects(this.panels, false)[0];
      let hidden = Boolean(hit);
      const r = o.element.getBoundingClientRect();
      if (!hidden) hidden = placed.some((q) => q.left < r.right && r.left < q.right && q.top < r.bottom && r.top < q.bottom);
      if (!hidden) placed.push(r);
      o.element.classList.toggle('hidden-label', hidden);
    }
  }

  /** Marks crease `id` as the picked one, its label showing `angle` (degrees); null: none. */
  pickCrease(id, angle) {
    for (const [key, c] of this.creases ?? []) {
      const on = key === id;
      c.drawn.material.color.set(on ? PICKED : c.colour);
      c.tag.classList.toggle('picked', on);
      c.tag.textContent = on && angle !== undefined ? `${key}: ${Math.round(angle)}°` : key;
    }
  }

  /** Poses every panel: 16 numbers per panel, column-major. */
  setPoses(poses) {
    this.panels.forEach((mesh, i) => {
      mesh.matrix.fromArray(poses, 16 * i);
      mesh.matrixWorldNeedsUpdate = true;
    });
  }

  /** Colours the named bodies red (others back to their own colours). */
  highlight(ids) {
    const set = new Set(ids);
    for (const mesh of this.panels) mesh.material.color.copy(set.has(mesh.userData.id) ? HIGHLIGHT : mesh.userData.color);
    for (const m of this.cellGroup.children) if (m.userData.fixture) m.material.color.set(set.has(m.userData.fixture) ? HIGHLIGHT : 0x8d99a6);
  }

  /** Shows the cell (fixtures, robot base, reach envelope), or nothing for `null`. */
  setCell(cell, variant) {
    this.cellGroup.clear();
    for (const f of cell?.fixtures ?? []) {
      const size = f.max.map((v, k) => v - f.min[k]);
      const m = new THREE.Mesh(new THREE.BoxGeometry(...size), new THREE.MeshStandardMaterial({ color: 0x8d99a6 }));
      m.position.set(...f.min.map((v, k) => v + size[k] / 2));
      m.userData = { fixture: f.id, bench: true };
      this.cellGroup.add(m);
    }
    if (cell?.robot && variant) {
      const [x, y, z] = cell.robot.position;
      const base = new THREE.Mesh(new THREE.CylinderGeometry(90, 100, variant.shoulder, 32), new THREE.MeshStandardMaterial({ color: 0xf2f2f2 }));
      base.rotation.x = Math.PI / 2;
      base.position.set(x, y, z + variant.shoulder / 2);
      base.userData = { bench: true };
      this.cellGroup.add(base);
      const envelope = new THREE.Mesh(
        new THREE.SphereGeometry(variant.wristReach, 48, 24),
        new THREE.MeshBasicMaterial({ color: 0x1f6feb, transparent: true, opacity: 0.07, depthWrite: false }),
      );
      envelope.position.set(x, y, z + variant.shoulder);
      this.cellGroup.add(envelope);
      const rim = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.SphereGeometry(variant.wristReach, 24, 12)), new THREE.LineBasicMaterial({ color: 0x1f6feb, transparent: true, opacity: 0.15 }));
      rim.position.copy(envelope.position);
      this.cellGroup.add(rim);
    }
    if (cell?.dispenser) {
      // The L-support dispenser: a stack of supports the tool picks from the top.
      const [x, y, z] = cell.dispenser.position;
      const m = new THREE.Mesh(new THREE.BoxGeometry(60, 60, Math.max(1, z)), new THREE.MeshStandardMaterial({ color: 0xc9a66b }));
      m.position.set(x, y, Math.max(1, z) / 2);
      m.userData = { bench: true };
      this.cellGroup.add(m);
    }
    for (const s of cell?.stabilizers ?? []) {
      const cup = new THREE.Mesh(new THREE.CylinderGeometry(10, 10, 8, 16), new THREE.MeshStandardMaterial({ color: 0x2b2f36 }));
      cup.rotation.x = Math.PI / 2;
      cup.position.set(...s.position);
      this.cellGroup.add(cup);
    }
    this.layoutTable();
  }

  /** Places the tool body (a box `size` whose near face is `standoff` behind the TCP). */
  setTool(tcp, size, standoff) {
    if (!tcp) {
      this.tool.visible = false;
      return;
    }
    const [w, x, y, z] = tcp.orientation;
    const m = new THREE.Matrix4().compose(new THREE.Vector3(...tcp.position), new THREE.Quaternion(x, y, z, w), new THREE.Vector3(1, 1, 1));
    const offset = new THREE.Matrix4().makeTranslation(0, 0, -(standoff + size[2] / 2));
    this.tool.matrix.copy(m.multiply(offset).multiply(new THREE.Matrix4().makeScale(...size)));
    this.tool.matrixWorldNeedsUpdate = true;
    this.tool.visible = true;
  }
}
