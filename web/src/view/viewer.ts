// The 3D view: a Three.js scene with orbit controls, lighting that reads shape well, smooth or
// flat shading, a wireframe overlay, point rendering for point clouds, scalar fields as
// colours, and fit-to-view. It renders on demand (after a change), not in a loop.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import type { FieldLocation, MeshArrays } from '../engine/types';
import type { DirectionOverlay, NetOverlay, PointPair, SceneModelDisplay, ViewSettings } from './display';
import type { OverlayLines } from './overlay_lines';

const DEFAULT_SETTINGS: ViewSettings = { shading: 'smooth', wireframe: false, pointSize: 2, checker: false };

const FRONT_COLOR = 0xaebbd0;
const BACK_COLOR = 0xb5654f; // back faces show where orientation is flipped or a hole opens
const WIRE_COLOR = 0x1c2430;
const POINT_COLOR = 0x8fb8ff;
const SEAM_COLOR = 0xff5a36;
const NET_COLOR = 0xffb347;
const LINE_COLOR = 0x7ee0a0; // a structure's boxes and planes, found segments
const MARKED_COLOR = 0xffb040; // what a query opened, rejected matches
const NET_SELECTED_COLOR = 0xffffff;
const CHECKER_SQUARES = 16; // squares along each side of the unit UV square

/** A checkerboard texture: 2x2 texels repeated, sampled without smoothing. */
function createCheckerTexture(): THREE.DataTexture {
  const light = [236, 238, 242, 255],
    dark = [70, 84, 110, 255];
  const texels = new Uint8Array([...light, ...dark, ...dark, ...light]);
  const texture = new THREE.DataTexture(texels, 2, 2, THREE.RGBAFormat);
  texture.wrapS = texture.wrapT = THREE.RepeatWrapping;
  texture.repeat.set(CHECKER_SQUARES / 2, CHECKER_SQUARES / 2);
  texture.magFilter = THREE.NearestFilter;
  texture.minFilter = THREE.NearestFilter;
  texture.colorSpace = THREE.SRGBColorSpace;
  texture.needsUpdate = true;
  return texture;
}

/**
 * One double-sided material for the surface; back faces get their own colour (in the shader,
 * from gl_FrontFacing) so flipped orientation and open boundaries stand out, at the cost of a
 * single draw.
 */
function createSurfaceMaterial(): THREE.MeshStandardMaterial {
  const material = new THREE.MeshStandardMaterial({
    color: FRONT_COLOR,
    roughness: 0.55,
    metalness: 0.0,
    side: THREE.DoubleSide,
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  });
  const back = new THREE.Color(BACK_COLOR);
  material.onBeforeCompile = (shader) => {
    shader.uniforms.backColor = { value: back };
    shader.fragmentShader = shader.fragmentShader
      .replace('#include <common>', '#include <common>\nuniform vec3 backColor;')
      .replace(
        'vec4 diffuseColor = vec4( diffuse, opacity );',
        'vec4 diffuseColor = vec4( gl_FrontFacing ? diffuse : backColor, opacity );',
      );
  };
  return material;
}

export class Viewer {
  readonly canvas: HTMLCanvasElement;
  private renderer: THREE.WebGLRenderer;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
  private controls: OrbitControls;
  private model = new THREE.Group();
  private sceneGroup = new THREE.Group(); // the other models of the scene
  private markers = new THREE.Group(); // picked point pairs
  private netGroup = new THREE.Group(); // the control net being edited
  private lines = new THREE.Group(); // what an operation drew: boxes, planes, segments
  private raycaster = new THREE.Raycaster();
  private surfaceMaterial = createSurfaceMaterial();
  private wireMaterial = new THREE.LineBasicMaterial({ color: WIRE_COLOR, transparent: true, opacity: 0.55 });
  private pointMaterial = new THREE.PointsMaterial({ color: POINT_COLOR, size: 2, sizeAttenuation: false });
  private surface: THREE.Mesh | THREE.Points | null = null;
  private wire: THREE.LineSegments | null = null;
  private seams: THREE.LineSegments | null = null;
  private seamMaterial = new THREE.LineBasicMaterial({ color: SEAM_COLOR });
  private checkerTexture = createCheckerTexture();
  private fieldColors: Float32Array | null = null;
  private fieldLocation: FieldLocation = 'vertex';
  private directions: THREE.LineSegments | null = null;
  private indexed: THREE.BufferGeometry | null = null; // the model's own geometry
  private arrays: MeshArrays | null = null;
  private settings: ViewSettings = { ...DEFAULT_SETTINGS };
  private frameRequested = false;
  /** The camera is where fitView put it: a resize frames the model again. */
  private framed = false;
  /** Called after the user moves the camera (for the link's view state). */
  onCameraChange: (() => void) | null = null;

  constructor(container: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setClearColor(0x20252d);
    this.renderer.toneMapping = THREE.ACESFilmicToneMapping;
    this.renderer.toneMappingExposure = 1.1;
    this.canvas = this.renderer.domElement;
    this.canvas.dataset.testid = 'viewport';
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute('aria-label', '3D view: drag to rotate, right-drag to pan, wheel to zoom');
    container.appendChild(this.canvas);

    this.scene.add(new THREE.HemisphereLight(0xe8eeff, 0x2a2420, 0.45));
    // Lights that follow the camera keep the lit side toward the viewer, as in MeshLab: a key
    // from the upper left for shape, a weak fill from the right, a rim from behind.
    const key = new THREE.DirectionalLight(0xfff6ea, 1.7);
    key.position.set(-0.5, 0.8, 0.7);
    const fill = new THREE.DirectionalLight(0xbcd0ff, 0.5);
    fill.position.set(0.8, -0.2, 0.5);
    const rim = new THREE.DirectionalLight(0xa8c0ff, 0.7);
    rim.position.set(0.2, 0.4, -1);
    // A directional light shines from its position toward its target; keep both in camera space.
    for (const light of [key, fill, rim]) this.camera.add(light, light.target);
    this.scene.add(this.camera, this.model, this.sceneGroup, this.markers, this.netGroup, this.lines);

    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.addEventListener('start', () => (this.framed = false));
    this.controls.addEventListener('end', () => this.onCameraChange?.());

    new ResizeObserver(() => this.resize(container)).observe(container);
    this.resize(container);
  }

  /** Frees the GPU side and takes the canvas out (a view that is no longer wanted). */
  dispose(): void {
    this.clearModel();
    this.controls.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();
    this.canvas.remove();
  }

  /** Replaces the shown model. Point clouds (no triangles) are drawn as points. */
  setModel(arrays: MeshArrays, keepCamera = false): void {
    this.clearModel();
    this.arrays = arrays;
    // What is drawn, for tests and tools outside: a preview's counts differ from the model's.
    this.canvas.dataset.triangles = String(arrays.triangles.length / 3);
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(arrays.positions, 3));
    if (arrays.normals.length === arrays.positions.length) {
      geometry.setAttribute('normal', new THREE.BufferAttribute(arrays.normals, 3));
    }
    if (arrays.triangles.length > 0) {
      geometry.setIndex(new THREE.BufferAttribute(arrays.triangles, 1));
      this.surface = new THREE.Mesh(geometry, this.surfaceMaterial);
      const wireGeometry = new THREE.BufferGeometry();
      wireGeometry.setAttribute('position', geometry.getAttribute('position'));
      wireGeometry.setIndex(new THREE.BufferAttribute(arrays.edges, 1));
      this.wire = new THREE.LineSegments(wireGeometry, this.wireMaterial);
      this.wire.visible = this.settings.wireframe;
      this.model.add(this.surface, this.wire);
      if (arrays.seams.length > 0) {
        // Seams show where the surface was cut for its UVs.
        const seamGeometry = new THREE.BufferGeometry();
        seamGeometry.setAttribute('position', geometry.getAttribute('position'));
        seamGeometry.setIndex(new THREE.BufferAttribute(arrays.seams, 1));
        this.seams = new THREE.LineSegments(seamGeometry, this.seamMaterial);
        this.model.add(this.seams);
      }
    } else {
      this.surface = new THREE.Points(geometry, this.pointMaterial);
      this.model.add(this.surface);
    }
    this.indexed = geometry;
    this.showColors(null, 'vertex');
    geometry.computeBoundingSphere();
    if (!keepCamera) this.fitView();
    this.requestRender();
  }

  /**
   * Shows the scene's other models beside the edited one, each in one flat colour (points for
   * clouds), semi-transparent surfaces so that the edited model shows through.
   */
  setScene(models: SceneModelDisplay[]): void {
    for (const child of [...this.sceneGroup.children]) {
      this.sceneGroup.remove(child);
      const object = child as THREE.Mesh | THREE.Points;
      object.geometry.dispose();
      (object.material as THREE.Material).dispose();
    }
    for (const m of models) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(m.arrays.positions, 3));
      let object: THREE.Mesh | THREE.Points;
      if (m.arrays.triangles.length > 0) {
        geometry.setAttribute('normal', new THREE.BufferAttribute(m.arrays.normals, 3));
        geometry.setIndex(new THREE.BufferAttribute(m.arrays.triangles, 1));
        object = new THREE.Mesh(
          geometry,
          new THREE.MeshStandardMaterial({
            color: m.color,
            roughness: 0.6,
            transparent: true,
            opacity: 0.55,
            side: THREE.DoubleSide,
            depthWrite: false,
          }),
        );
      } else {
        object = new THREE.Points(
          geometry,
          new THREE.PointsMaterial({
            color: m.color,
            size: this.settings.pointSize * this.renderer.getPixelRatio(),
            sizeAttenuation: false,
          }),
        );
      }
      object.visible = m.visible;
      this.sceneGroup.add(object);
    }
    this.requestRender();
  }

  /** The ray from the eye through a point of the canvas, in model coordinates. */
  rayAt(clientX: number, clientY: number): { origin: number[]; direction: number[] } {
    const rect = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.camera);
    const { origin, direction } = this.raycaster.ray;
    return { origin: origin.toArray(), direction: direction.toArray() };
  }

  /**
   * The point under a click on the edited model ('model') or on a visible scene model
   * ('scene'), or null; point clouds are hit within a few pixels of a point. (Picking on the
   * edited mesh goes through the core's BVH instead: see rayAt.)
   */
  pick(clientX: number, clientY: number, on: 'model' | 'scene'): number[] | null {
    const rect = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.camera);
    // A few pixels at the target's distance, for picking points.
    const distance = this.camera.position.distanceTo(this.controls.target);
    this.raycaster.params.Points = {
      threshold: (4 / rect.height) * 2 * distance * Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2),
    };
    const objects =
      on === 'model' ? (this.surface ? [this.surface] : []) : this.sceneGroup.children.filter((c) => c.visible);
    const hit = this.raycaster.intersectObjects(objects, false)[0];
    return hit ? [hit.point.x, hit.point.y, hit.point.z] : null;
  }

  /** Draws what an operation drew over the model (view/overlay_lines.ts), or nothing. */
  setLines(lines: OverlayLines | null): void {
    for (const child of [...this.lines.children]) {
      this.lines.remove(child);
      const object = child as THREE.LineSegments | THREE.Mesh;
      object.geometry.dispose();
      (object.material as THREE.Material).dispose();
    }
    const add = (positions: Float32Array, make: (g: THREE.BufferGeometry) => THREE.Object3D) => {
      if (positions.length === 0) return;
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      const object = make(geometry);
      object.renderOrder = 2;
      this.lines.add(object);
    };
    if (lines) {
      const material = (color: number, opacity: number, over = false) =>
        new THREE.LineBasicMaterial({ color, opacity, transparent: true, depthWrite: false, depthTest: !over });
      const fill = new THREE.MeshBasicMaterial({
        color: LINE_COLOR,
        opacity: 0.12,
        transparent: true,
        depthWrite: false,
      });
      fill.side = THREE.DoubleSide;
      add(lines.fill, (g) => new THREE.Mesh(g, fill));
      // Beside marked lines (what a query opened) the rest steps back; marked ones show through.
      add(lines.plain, (g) => new THREE.LineSegments(g, material(LINE_COLOR, lines.marked.length > 0 ? 0.25 : 0.55)));
      add(lines.marked, (g) => new THREE.LineSegments(g, material(MARKED_COLOR, 0.95, true)));
    }
    this.requestRender();
  }

  /** Draws a control net over everything: its edges, its points, the selected one in white. */
  setNet(net: NetOverlay | null): void {
    for (const child of [...this.netGroup.children]) {
      this.netGroup.remove(child);
      const object = child as THREE.LineSegments | THREE.Points;
      object.geometry.dispose();
      (object.material as THREE.Material).dispose();
    }
    if (net) {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(net.positions, 3));
      geometry.setIndex(new THREE.BufferAttribute(net.edges, 1));
      const lines = new THREE.LineSegments(
        geometry,
        new THREE.LineBasicMaterial({ color: NET_COLOR, depthTest: false, transparent: true, opacity: 0.8 }),
      );
      const points = new THREE.Points(
        geometry,
        new THREE.PointsMaterial({ color: NET_COLOR, size: 7, sizeAttenuation: false, depthTest: false }),
      );
      lines.renderOrder = points.renderOrder = 3;
      this.netGroup.add(lines, points);
      if (net.selected >= 0) {
        const one = new THREE.BufferGeometry();
        one.setAttribute(
          'position',
          new THREE.BufferAttribute(net.positions.slice(3 * net.selected, 3 * net.selected + 3), 3),
        );
        const selected = new THREE.Points(
          one,
          new THREE.PointsMaterial({ color: NET_SELECTED_COLOR, size: 11, sizeAttenuation: false, depthTest: false }),
        );
        selected.renderOrder = 4;
        this.netGroup.add(selected);
      }
    }
    this.requestRender();
  }

  /** Where a point shows on the page (client pixels), or null behind the camera. */
  screenPosition(point: ArrayLike<number>): { x: number; y: number } | null {
    const rect = this.canvas.getBoundingClientRect();
    const p = new THREE.Vector3(point[0], point[1], point[2]).project(this.camera);
    if (p.z > 1) return null;
    return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
  }

  /** The point of `positions` (3 per point) nearest a click, within `radius` CSS pixels, or -1. */
  pointNear(clientX: number, clientY: number, positions: Float32Array, radius = 10): number {
    let best = -1,
      bestDistance = radius;
    for (let i = 0; i < positions.length / 3; ++i) {
      const s = this.screenPosition(positions.subarray(3 * i, 3 * i + 3));
      if (!s) continue;
      const d = Math.hypot(s.x - clientX, s.y - clientY);
      if (d < bestDistance) {
        best = i;
        bestDistance = d;
      }
    }
    return best;
  }

  /** Where the ray under the pointer meets the plane through `anchor` facing the camera. */
  pointOnScreenPlane(clientX: number, clientY: number, anchor: number[]): number[] | null {
    const rect = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.camera);
    const normal = this.camera.getWorldDirection(new THREE.Vector3());
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(normal, new THREE.Vector3(...anchor));
    const hit = this.raycaster.ray.intersectPlane(plane, new THREE.Vector3());
    return hit ? [hit.x, hit.y, hit.z] : null;
  }

  /** Turns the camera controls off while something else (a dragged point) takes the pointer. */
  set orbiting(on: boolean) {
    this.controls.enabled = on;
  }

  /** Draws picked pairs: a dot on the model, a dot on the scene model, and a line between. */
  setPairMarkers(pairs: PointPair[], size: number): void {
    for (const child of [...this.markers.children]) {
      this.markers.remove(child);
      const object = child as THREE.Mesh | THREE.Line;
      object.geometry.dispose();
      (object.material as THREE.Material).dispose();
    }
    const dot = (p: number[], color: number) => {
      const mesh = new THREE.Mesh(
        new THREE.SphereGeometry(size, 12, 8),
        new THREE.MeshBasicMaterial({ color, depthTest: false }),
      );
      mesh.position.set(p[0], p[1], p[2]);
      mesh.renderOrder = 2;
      this.markers.add(mesh);
    };
    for (const pair of pairs) {
      dot(pair.from, 0x4fa8ff);
      if (!pair.to) continue;
      dot(pair.to, 0xf0a35e);
      const line = new THREE.Line(
        new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...pair.from), new THREE.Vector3(...pair.to)]),
        new THREE.LineBasicMaterial({ color: 0xffffff, depthTest: false }),
      );
      line.renderOrder = 2;
      this.markers.add(line);
    }
    this.requestRender();
  }

  /** True when the model has texture coordinates to show. */
  get hasUvs(): boolean {
    return (this.arrays?.uvs.length ?? 0) > 0;
  }

  /**
   * Colours the model: one RGB triple per vertex or per face (a scalar field through a colour
   * map), or null for the model's own colours.
   */
  showColors(colors: Float32Array | null, location: FieldLocation): void {
    this.fieldColors = colors;
    this.fieldLocation = location;
    this.refreshSurface();
  }

  /**
   * Rebuilds the surface's geometry for the current colours and texture. Per-face colours and
   * per-corner UVs (seams) need each triangle to have its own corners; otherwise the model's
   * indexed geometry is used as it is.
   */
  private refreshSurface(): void {
    if (!this.surface || !this.indexed || !this.arrays) return;
    const a = this.arrays;
    const colors = this.fieldColors,
      location = this.fieldLocation;
    const own = a.colors.length === a.positions.length && a.colors.length > 0 ? a.colors : null;
    const textured = this.settings.checker && a.uvs.length > 0 && a.triangles.length > 0;
    let geometry = this.indexed;
    const vertexColors = colors && location === 'vertex' ? colors : colors ? null : own;
    if ((colors && location === 'face' && a.triangles.length > 0) || textured) {
      const n = a.triangles.length;
      const positions = new Float32Array(3 * n),
        normals = new Float32Array(3 * n);
      const rgb = colors || vertexColors ? new Float32Array(3 * n) : null;
      for (let c = 0; c < n; ++c) {
        const v = a.triangles[c],
          f = a.triangleFaces[Math.floor(c / 3)];
        for (let k = 0; k < 3; ++k) {
          positions[3 * c + k] = a.positions[3 * v + k];
          normals[3 * c + k] = a.normals[3 * v + k];
          if (rgb) rgb[3 * c + k] = colors && location === 'face' ? colors[3 * f + k] : vertexColors![3 * v + k];
        }
      }
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      geometry.setAttribute('normal', new THREE.BufferAttribute(normals, 3));
      if (rgb) geometry.setAttribute('color', new THREE.BufferAttribute(rgb, 3));
      if (textured) geometry.setAttribute('uv', new THREE.BufferAttribute(a.uvs, 2));
    } else if (vertexColors) {
      geometry.setAttribute('color', new THREE.BufferAttribute(vertexColors, 3));
    } else {
      geometry.deleteAttribute('color');
    }
    if (this.surface.geometry !== this.indexed && this.surface.geometry !== geometry) this.surface.geometry.dispose();
    this.surface.geometry = geometry;
    const colored = geometry.getAttribute('color') !== undefined;
    for (const m of [this.surfaceMaterial, this.pointMaterial]) {
      m.vertexColors = colored;
      m.needsUpdate = true;
    }
    this.surfaceMaterial.map = textured ? this.checkerTexture : null;
    // Field colours and the checker are shown as they are, not tinted by the surface colour.
    this.surfaceMaterial.color.set(colored || textured ? 0xffffff : FRONT_COLOR);
    this.pointMaterial.color.set(colored ? 0xffffff : POINT_COLOR);
    this.requestRender();
  }

  /**
   * Draws vector fields as short segments at the vertices, one colour per field: centred for
   * directions (they have no sign), starting at the vertex for normals; at most `limit`
   * vertices, evenly spread, for large models.
   */
  showDirections(fields: DirectionOverlay[], limit = 60000): void {
    if (this.directions) {
      this.model.remove(this.directions);
      this.directions.geometry.dispose();
      (this.directions.material as THREE.Material).dispose();
      this.directions = null;
    }
    const a = this.arrays;
    if (!a || fields.length === 0) return this.requestRender();
    const n = a.positions.length / 3;
    const stride = Math.max(1, Math.ceil(n / limit));
    const positions: number[] = [],
      colors: number[] = [];
    const color = new THREE.Color();
    for (const field of fields) {
      color.set(field.color);
      for (let v = 0; v < n; v += stride) {
        const dx = field.directions[3 * v],
          dy = field.directions[3 * v + 1],
          dz = field.directions[3 * v + 2];
        if (dx === 0 && dy === 0 && dz === 0) continue;
        const length = field.length;
        for (const s of field.centred ? [-0.5, 0.5] : [0, 1]) {
          positions.push(
            a.positions[3 * v] + s * length * dx,
            a.positions[3 * v + 1] + s * length * dy,
            a.positions[3 * v + 2] + s * length * dz,
          );
          colors.push(color.r, color.g, color.b);
        }
      }
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
    this.directions = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
    this.model.add(this.directions);
    this.requestRender();
  }

  clearModel(): void {
    for (const child of [...this.model.children]) {
      this.model.remove(child);
      if (child instanceof THREE.Mesh || child instanceof THREE.LineSegments || child instanceof THREE.Points) {
        (child.geometry as THREE.BufferGeometry).dispose();
      }
    }
    this.indexed?.dispose();
    this.surface = this.wire = this.seams = this.indexed = this.directions = null;
    this.arrays = null;
    this.requestRender();
  }

  apply(settings: Partial<ViewSettings>): void {
    const checkerChanged = settings.checker !== undefined && settings.checker !== this.settings.checker;
    this.settings = { ...this.settings, ...settings };
    if (checkerChanged) this.refreshSurface();
    const flat = this.settings.shading === 'flat';
    if (this.surfaceMaterial.flatShading !== flat) {
      this.surfaceMaterial.flatShading = flat;
      this.surfaceMaterial.needsUpdate = true;
    }
    if (this.wire) this.wire.visible = this.settings.wireframe;
    this.pointMaterial.size = this.settings.pointSize * this.renderer.getPixelRatio();
    this.requestRender();
  }

  get view(): ViewSettings {
    return { ...this.settings };
  }

  /** Camera position, target and vertical field of view, for links. */
  getCamera(): number[] {
    const p = this.camera.position,
      t = this.controls.target;
    return [p.x, p.y, p.z, t.x, t.y, t.z, this.camera.fov];
  }

  setCamera(v: number[]): void {
    if (v.length !== 7) return;
    this.framed = false;
    this.camera.position.set(v[0], v[1], v[2]);
    this.controls.target.set(v[3], v[4], v[5]);
    this.camera.fov = v[6];
    const distance = this.camera.position.distanceTo(this.controls.target);
    this.camera.near = Math.max(distance / 1000, 1e-6);
    this.camera.far = distance * 100 + 1;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.requestRender();
  }

  /**
   * Frames the model: centred, its bounding sphere inside the view with a margin, whatever the
   * view's shape (the narrower of the vertical and horizontal fields of view decides).
   */
  fitView(): void {
    const box = new THREE.Box3().setFromObject(this.model);
    if (box.isEmpty()) return this.requestRender();
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    const radius = Math.max(sphere.radius, 1e-9);
    const vertical = THREE.MathUtils.degToRad(this.camera.fov);
    const horizontal = 2 * Math.atan(Math.tan(vertical / 2) * this.camera.aspect);
    const distance = (radius / Math.sin(Math.min(vertical, horizontal) / 2)) * 1.04;
    const direction = new THREE.Vector3(0.35, 0.25, 1).normalize();
    this.controls.target.copy(sphere.center);
    this.camera.position.copy(sphere.center).addScaledVector(direction, distance);
    this.camera.near = distance / 100;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.framed = true;
    this.requestRender();
  }

  /** The current picture as a PNG data URL. */
  screenshot(): string {
    this.render();
    return this.canvas.toDataURL('image/png');
  }

  /** Resolves once the frame that shows the latest changes has been drawn (and presented). */
  nextFrame(): Promise<void> {
    return new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve())));
  }

  requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      this.render();
    });
  }

  private render(): void {
    this.renderer.render(this.scene, this.camera);
  }

  private resize(container: HTMLElement): void {
    const w = Math.max(1, container.clientWidth),
      h = Math.max(1, container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.canvas.style.width = '100%';
    this.canvas.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (this.framed) this.fitView();
    this.requestRender();
  }
}
