// The DropD live viewer page: receives snapshots from /events (Server-Sent Events, JSON laid out
// as in docs/viewer.md) and shows the map points, keyframes, trajectory and current camera in
// three.js, and the current frame (keypoints and masks drawn by the server) beside them.
// When a snapshot's points are on screen, <body data-points> and the title say how many, which
// is what the end-to-end test reads back from headless Chromium.
'use strict';

(function () {
  const KEYFRAME_COLOR = 0x4da6ff;
  const TRAJECTORY_COLOR = 0xff9a30;
  const KEYFRAME_SIZE = 0.05;  // metres from centre to image plane of a drawn keyframe
  const CAMERA_SIZE = 0.12;

  const container = document.getElementById('scene');
  const message = document.getElementById('message');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  } catch (e) {
    message.textContent = 'WebGL is not available in this browser: ' + e.message;
    document.body.dataset.webgl = 'no';
    return;
  }
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x101418);
  // DropD's world is the first camera's frame (x right, y down, z forward); turned half a turn
  // about x, "up" on screen is the camera's up.
  const world = new THREE.Group();
  world.rotation.x = Math.PI;
  scene.add(world);
  const camera = new THREE.PerspectiveCamera(60, 1, 0.01, 1000);
  camera.position.set(0, 1.5, 3);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  let userMoved = false;  // once the user moves the view, stop fitting it to the map
  controls.addEventListener('start', () => { userMoved = true; });
  controls.addEventListener('change', render);

  const points = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial(
      {size: 3, sizeAttenuation: false, vertexColors: THREE.VertexColors}));
  const keyframes = new THREE.LineSegments(
      new THREE.BufferGeometry(), new THREE.LineBasicMaterial({color: KEYFRAME_COLOR}));
  const trajectory = new THREE.Line(
      new THREE.BufferGeometry(), new THREE.LineBasicMaterial({color: TRAJECTORY_COLOR}));
  const current = new THREE.LineSegments(
      new THREE.BufferGeometry(), new THREE.LineBasicMaterial({color: TRAJECTORY_COLOR}));
  world.add(points, keyframes, trajectory, current);

  function render() { renderer.render(scene, camera); }

  function resize() {
    const w = container.clientWidth, h = container.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    render();
  }
  window.addEventListener('resize', resize);
  resize();

  function setPositions(object, flat) {
    object.geometry.setAttribute('position',
        new THREE.BufferAttribute(new Float32Array(flat), 3));
    object.geometry.computeBoundingSphere();
  }

  // A camera as a pyramid: centre to the four image corners, and the image rectangle.
  // `pose` holds 12 numbers: rotation row-major, then translation (T_world_cam).
  function frustumLines(pose, size, out) {
    const corners = [[-1, -0.75], [1, -0.75], [1, 0.75], [-1, 0.75]].map(([x, y]) => {
      const p = [x * size, y * size, size];
      return [0, 1, 2].map((r) => pose[9 + r] +
          pose[3 * r] * p[0] + pose[3 * r + 1] * p[1] + pose[3 * r + 2] * p[2]);
    });
    const centre = pose.slice(9, 12);
    for (let i = 0; i < 4; ++i) {
      out.push(...centre, ...corners[i], ...corners[i], ...corners[(i + 1) % 4]);
    }
  }

  function posesToLines(flat, size) {
    const out = [];
    for (let i = 0; i + 12 <= flat.length; i += 12) frustumLines(flat.slice(i, i + 12), size, out);
    return out;
  }

  // Points the orbit at the middle of the map, far enough back to see all of it.
  function fitView() {
    const sphere = points.geometry.boundingSphere;
    if (!sphere || sphere.radius === 0) return;
    const centre = world.localToWorld(sphere.center.clone());
    const distance = Math.max(2.5 * sphere.radius, 0.5);
    controls.target.copy(centre);
    const back = new THREE.Vector3(0, 0.6, 1).normalize().multiplyScalar(distance);
    camera.position.copy(centre).add(back);
    controls.update();
  }

  function showMap(s) {
    setPositions(points, s.points);
    points.geometry.setAttribute('color',
        new THREE.BufferAttribute(new Float32Array(s.colors.map((c) => c / 255)), 3));
    setPositions(keyframes, posesToLines(s.keyframes, KEYFRAME_SIZE));
    setPositions(trajectory, s.trajectory);
    setPositions(current, s.pose.length === 12 ? posesToLines(s.pose, CAMERA_SIZE) : []);
    if (!userMoved) fitView();
    render();
    const drawn = s.points.length / 3;
    document.body.dataset.points = String(drawn);
    document.title = 'dropd viewer - ' + drawn + ' points';
  }

  const eventTimes = [];
  function showStatus(s) {
    const state = document.getElementById('state');
    state.textContent = s.state + (s.method ? ' (' + s.method + ')' : '') +
        (s.finished ? ', run finished' : '');
    state.className = s.state === 'ok' ? 'ok' : (s.state === 'weak' ? 'weak' : 'lost');
    document.getElementById('frame-index').textContent = s.frame + '  (t = ' +
        s.timestamp.toFixed(3) + ' s)';
    document.getElementById('fps').textContent = s.fps.toFixed(1) + ' FPS';
    document.getElementById('inliers').textContent = s.inliers + ' / ' + s.keypoints;
    document.getElementById('keyframes').textContent = String(s.keyframes.length / 12);
    document.getElementById('map-points').textContent = s.map_points +
        (s.points.length / 3 < s.map_points ? ' (' + s.points.length / 3 + ' shown)' : '');
    const now = performance.now();
    eventTimes.push(now);
    while (eventTimes.length > 0 && eventTimes[0] < now - 1000) eventTimes.shift();
    document.getElementById('rate').textContent = eventTimes.length + ' per second';
    if (s.image) document.getElementById('frame').src = s.image;
  }

  // Opened after the page has loaded: a stream opened earlier would keep the page "loading" for
  // as long as it is open (browsers would spin, headless Chromium would wait for ever).
  function connect() {
    const events = new EventSource('/events');
    events.addEventListener('snapshot', (e) => {
      const s = JSON.parse(e.data);
      showMap(s);
      showStatus(s);
      document.body.dataset.events = String(Number(document.body.dataset.events) + 1);
      // The final state of a finished run: nothing more will come, so the stream is closed (and
      // the page stops "loading" for tools that wait for the network to go idle).
      if (s.finished) events.close();
    });
    events.onerror = () => { message.textContent = 'connection lost, retrying...'; };
    events.onopen = () => { message.textContent = ''; };
  }
  if (document.readyState === 'complete') {
    connect();
  } else {
    window.addEventListener('load', () => setTimeout(connect, 0));
  }
})();
