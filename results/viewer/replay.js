// The replay page's viewer (inlined by `fingerbench view`, bench/src/replay_page.cpp): draws a
// trial's replay.bin (bench/include/fingerbench/bench/replay_file.hpp) with three.js: the hand's
// link boxes, the object's primitives, the table, and each tactel's pressure as a colour on its
// pad; a timeline with the phases and decisions, and the Figure-6 plot with a cursor.
// URL: #t=SECONDS starts paused at that time; &play=1 plays from there; &view=front|back|top
// picks the viewpoint; &probe=1 writes what was drawn where (screen positions of the object, palm
// and pads, the load time) into #probe for the browser test.
(function () {
  'use strict';
  const startMs = performance.now();
  const header = JSON.parse(document.getElementById('replay-header').textContent);
  const frames = decodeFrames(document.getElementById('replay-frames').textContent);
  const timing = { viewer_start_ms: startMs, decoded_ms: performance.now() };
  const FS = header.frame_size;
  const N = header.frame_count;
  const chan = {};
  header.channels.forEach(function (c) { chan[c.name] = c; });
  const sceneSpec = header.scene;
  const trial = header.trial;
  const PMAX = sceneSpec.pressure_range_kpa[1];
  const FINGER_COLOURS = ['#1f77b4', '#ff7f0e', '#2ca02c'];
  const PHASE_COLOURS = { close: '#e3ecf7', lift: '#e8f4e4', task: '#fdf1dc', hold: '#eeeeee' };
  const NO_PRESSURE = [0.60, 0.63, 0.66];
  // The heat map: saturated at every level, so that a pressed tactel stands out from the grey
  // hand, the beige object and the table.
  const COLOUR_STOPS = [
    [0.00, [0.19, 0.33, 0.98]], [0.25, [0.00, 0.80, 0.95]], [0.50, [0.10, 0.85, 0.20]],
    [0.75, [1.00, 0.85, 0.00]], [1.00, [0.90, 0.05, 0.05]]];

  function decodeFrames(text) {
    const bin = atob(text.trim());
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Float32Array(bytes.buffer);
  }
  function value(i, name, k) { return frames[i * FS + chan[name].offset + (k || 0)]; }
  function heat(p) {
    if (!(p > 0.35)) return NO_PRESSURE;  // below half a sensor step: no contact
    const t = Math.min(1, p / PMAX);
    for (let s = 1; s < COLOUR_STOPS.length; ++s) {
      const a = COLOUR_STOPS[s - 1], b = COLOUR_STOPS[s];
      if (t <= b[0]) {
        const u = (t - a[0]) / (b[0] - a[0]);
        return [0, 1, 2].map(function (k) { return a[1][k] + u * (b[1][k] - a[1][k]); });
      }
    }
    return COLOUR_STOPS[COLOUR_STOPS.length - 1][1];
  }
  function css(rgb) {
    return 'rgb(' + rgb.map(function (v) { return Math.round(255 * v); }).join(',') + ')';
  }

  // ---- per-frame series the plot and the timeline need ---------------------------------------
  const times = new Float64Array(N);
  const phases = new Uint8Array(N);
  const counts = [0, 1, 2].map(function () { return new Float64Array(N); });
  const fingerMax = [0, 1, 2].map(function () { return new Float64Array(N); });
  const tactels = chan['tactels_kpa'];
  for (let i = 0; i < N; ++i) {
    times[i] = value(i, 'time_s');
    phases[i] = value(i, 'phase');
    for (let f = 0; f < 3; ++f) counts[f][i] = value(i, 'counts', f);
    sceneSpec.pads.forEach(function (pad) {
      if (pad.finger < 1) return;
      let m = fingerMax[pad.finger - 1][i];
      for (let k = 0; k < pad.tactel_count; ++k)
        m = Math.max(m, frames[i * FS + tactels.offset + pad.tactel_offset + k]);
      fingerMax[pad.finger - 1][i] = m;
    });
  }
  const t0 = N > 0 ? times[0] : 0;
  const t1 = N > 0 ? times[N - 1] : 1;
  function frameAt(t) {  // the last frame at or before t (float32 times: a little slack)
    t += 1e-4;
    let lo = 0, hi = N - 1;
    if (t <= times[0]) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  const phaseStarts = [];  // [{name, t}]
  for (let i = 0; i < N; ++i)
    if (i === 0 || phases[i] !== phases[i - 1])
      phaseStarts.push({ name: header.phases[phases[i]] || '?', t: times[i] });

  // ---- the 3-D scene ----------------------------------------------------------------------------
  const canvas = document.getElementById('scene');
  let renderer = null;
  try {
    renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true,
                                         preserveDrawingBuffer: true });
  } catch (e) {
    window.fbReport('WebGL is not available: ' + e.message);
  }
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0.93, 0.945, 0.96);
  const camera = new THREE.PerspectiveCamera(38, 1, 0.005, 20);
  camera.up.set(0, 0, 1);  // the simulator's world is z-up
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.set(0.4, -0.6, 1.0);
  scene.add(sun);

  const vertexColours = THREE.VertexColors !== undefined ? THREE.VertexColors : true;
  const handMaterial = new THREE.MeshLambertMaterial({ color: 0x4a5260 });
  const knuckleMaterial = new THREE.MeshLambertMaterial({ color: 0x6b7280, transparent: true,
                                                          opacity: 0.5 });
  const objectMaterial = new THREE.MeshLambertMaterial({ color: 0xd9c7a0, transparent: true,
                                                         opacity: 0.5, depthWrite: false });
  const innerMaterial = new THREE.MeshLambertMaterial({ color: 0x3b4252 });
  const padMaterial = new THREE.MeshBasicMaterial({ color: new THREE.Color().fromArray(NO_PRESSURE),
                                                    side: THREE.DoubleSide });
  // Drawn after the half-transparent object (which writes no depth) and untinted by it: a pad
  // pressed against the object stays readable through it; the links still hide it.
  const tactelMaterial = new THREE.MeshBasicMaterial({ vertexColors: vertexColours,
                                                       side: THREE.DoubleSide, transparent: true,
                                                       opacity: 1 });

  function setPose(obj, p) {  // p = [x y z qw qx qy qz]
    obj.position.set(p[0], p[1], p[2]);
    obj.quaternion.set(p[4], p[5], p[6], p[3]);
  }
  function boxMesh(size, material) {
    return new THREE.Mesh(new THREE.BoxGeometry(size[0], size[1], size[2]), material);
  }

  if (sceneSpec.table.enabled) {
    const t = sceneSpec.table;
    const table = boxMesh([2 * t.half_extent_m, 2 * t.half_extent_m, t.thickness_m],
                          new THREE.MeshLambertMaterial({ color: 0xb0b4b8 }));
    table.position.set(t.centre_m[0], t.centre_m[1], t.top_z_m - 0.5 * t.thickness_m);
    scene.add(table);
  }

  const bodies = {};  // name -> THREE.Group posed each frame
  sceneSpec.bodies.forEach(function (b) {
    const g = new THREE.Group();
    g.name = b.name;
    if (b.box) {
      const m = boxMesh(b.box.size, b.box.collides ? handMaterial : knuckleMaterial);
      m.position.fromArray(b.box.centre);
      g.add(m);
    }
    scene.add(g);
    bodies[b.name] = g;
  });
  sceneSpec.object.shapes.forEach(function (s) {
    const r = s.size[0];
    let geometry;
    if (s.kind === 'box') geometry = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
    else if (s.kind === 'sphere') geometry = new THREE.SphereGeometry(r, 40, 20);
    else if (s.kind === 'cylinder' || s.kind === 'capsule')
      geometry = new THREE.CylinderGeometry(r, r, s.size[2], 48).rotateX(Math.PI / 2);
    else { window.fbReport('unknown object primitive ' + s.kind); return; }
    const part = new THREE.Group();
    setPose(part, s.pose);
    part.add(new THREE.Mesh(geometry, objectMaterial));
    if (s.kind === 'capsule') {
      [-0.5, 0.5].forEach(function (end) {
        const cap = new THREE.Mesh(new THREE.SphereGeometry(r, 32, 16), objectMaterial);
        cap.position.set(0, 0, end * s.size[2]);
        part.add(cap);
      });
    }
    bodies.object.add(part);
  });
  const innerBalls = sceneSpec.object.inner_masses.map(function (m) {
    const ball = new THREE.Mesh(new THREE.SphereGeometry(m.radius_m, 32, 16), innerMaterial);
    scene.add(ball);
    return ball;
  });

  // Pads: a grey plate under the tactel grid, and one quad per tactel coloured by its pressure,
  // lifted off the link face so that they never fight it for depth.
  const pads = sceneSpec.pads.map(function (pad) {
    const holder = new THREE.Group();
    setPose(holder, pad.pose);
    bodies[pad.body].add(holder);
    const along = pad.rows * pad.pitch_m[0], across = pad.cols * pad.pitch_m[1];
    const plate = new THREE.Mesh(new THREE.PlaneGeometry(along, across), padMaterial);
    plate.position.z = 0.0002;
    holder.add(plate);
    const n = pad.tactel_count;
    const positions = new Float32Array(12 * n), colours = new Float32Array(12 * n);
    const index = [];
    const ha = 0.5 * pad.cell_m[0], hc = 0.5 * pad.cell_m[1];
    for (let k = 0; k < n; ++k) {
      const c = pad.tactels_m[k];
      const corners = [[-ha, -hc], [ha, -hc], [ha, hc], [-ha, hc]];
      corners.forEach(function (d, j) {
        positions.set([c[0] + d[0], c[1] + d[1], 0.0004], 12 * k + 3 * j);
      });
      index.push(4 * k, 4 * k + 1, 4 * k + 2, 4 * k, 4 * k + 2, 4 * k + 3);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    geometry.setIndex(index);
    const grid = new THREE.Mesh(geometry, tactelMaterial);
    grid.renderOrder = 2;
    holder.add(grid);
    return { spec: pad, holder: holder, colours: geometry.attributes.color, pressed: 0, max: 0 };
  });

  function poseOf(i, name) {
    const o = i * FS + chan[name + '.pose'].offset;
    return frames.subarray(o, o + 7);
  }
  function showFrame(i) {
    Object.keys(bodies).forEach(function (name) { setPose(bodies[name], poseOf(i, name)); });
    innerBalls.forEach(function (ball, k) {
      const o = i * FS + chan['inner' + k + '.position'].offset;
      ball.position.set(frames[o], frames[o + 1], frames[o + 2]);
    });
    pads.forEach(function (pad) {
      const base = i * FS + tactels.offset + pad.spec.tactel_offset;
      pad.pressed = 0;
      pad.max = 0;
      for (let k = 0; k < pad.spec.tactel_count; ++k) {
        const p = frames[base + k];
        const rgb = heat(p);
        if (rgb !== NO_PRESSURE) pad.pressed += 1;
        pad.max = Math.max(pad.max, p);
        for (let j = 0; j < 4; ++j) pad.colours.array.set(rgb, 12 * k + 3 * j);
      }
      pad.colours.needsUpdate = true;
    });
  }

  // The camera looks at where the task starts (the object in the lifted hand), from an oblique
  // viewpoint that sees the pads' faces.
  const taskFrame = (function () {
    const task = header.phases.indexOf('task');
    for (let i = 0; i < N; ++i) if (phases[i] === task) return i;
    return 0;
  })();
  const focus = new THREE.Vector3().fromArray(poseOf(taskFrame, 'object'));
  // Three viewpoints (the #view select): oblique from -y, from +y (the other side of the grasp),
  // and from above.
  const VIEWS = { front: [0.24, -0.40, 0.20], back: [-0.24, 0.40, 0.20], top: [0.0, -0.02, 0.50] };
  function lookFrom(name) {
    camera.position.copy(focus).add(new THREE.Vector3().fromArray(VIEWS[name] || VIEWS.front));
    camera.lookAt(focus);
    if (controls) {
      controls.target.copy(focus);
      controls.update();
    }
    requestRender();
  }
  camera.position.copy(focus).add(new THREE.Vector3().fromArray(VIEWS.front));
  camera.lookAt(focus);
  let controls = null;
  if (renderer && THREE.OrbitControls) {
    controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(focus);
    controls.screenSpacePanning = true;
    controls.update();
    controls.addEventListener('change', requestRender);
  } else if (renderer) {
    window.fbReport('OrbitControls missing from libjs-three');
  }

  // ---- the Figure-6 plot (counts above, pressures below) with its cursor ------------------------
  const plot = document.getElementById('plot');
  const marks = document.getElementById('marks');
  let plotBase = null, marksBase = null;
  const events = header.events;
  const plotFrame = { left: 58, right: 12, top: 22, gap: 34, bottom: 30 };

  function sizeCanvas(c) {
    const r = c.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
    c.width = Math.max(1, Math.round(r.width * dpr));
    c.height = Math.max(1, Math.round(r.height * dpr));
    const ctx = c.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return { ctx: ctx, w: r.width, h: r.height };
  }
  function xOf(t, w) {
    return plotFrame.left + (t - t0) / Math.max(1e-9, t1 - t0) * (w - plotFrame.left - plotFrame.right);
  }
  function drawPanel(ctx, w, top, h, series, lo, hi, label, extra) {
    ctx.strokeStyle = '#999';
    ctx.lineWidth = 1;
    ctx.strokeRect(plotFrame.left, top, w - plotFrame.left - plotFrame.right, h);
    const y = function (v) { return top + h - (v - lo) / Math.max(1e-9, hi - lo) * h; };
    ctx.fillStyle = '#333';
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    [lo, (lo + hi) / 2, hi].forEach(function (v) {
      ctx.fillText(Math.abs(hi) >= 1000 ? Math.round(v / 1000) + 'k' : v.toFixed(0),
                   plotFrame.left - 4, y(v));
    });
    ctx.save();
    ctx.translate(12, top + h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText(label, 0, 0);
    ctx.restore();
    ctx.save();  // lines stay inside their panel
    ctx.beginPath();
    ctx.rect(plotFrame.left, top, w - plotFrame.left - plotFrame.right, h);
    ctx.clip();
    phaseStarts.forEach(function (p) {
      ctx.strokeStyle = '#bbb';
      ctx.beginPath();
      ctx.moveTo(xOf(p.t, w), top);
      ctx.lineTo(xOf(p.t, w), top + h);
      ctx.stroke();
    });
    if (extra) extra(y);
    series.forEach(function (s, f) {
      ctx.strokeStyle = FINGER_COLOURS[f];
      ctx.lineWidth = 1.3;
      ctx.beginPath();
      for (let i = 0; i < N; ++i) {
        const px = xOf(times[i], w), py = y(s[i]);
        if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
      }
      ctx.stroke();
    });
    ctx.restore();
    return y;
  }
  function drawPlot() {
    const { ctx, w, h } = sizeCanvas(plot);
    ctx.clearRect(0, 0, w, h);
    const panelH = (h - plotFrame.top - plotFrame.gap - plotFrame.bottom) / 2;
    let cmax = 1;
    counts.forEach(function (s) { s.forEach(function (v) { if (v > cmax) cmax = v; }); });
    ctx.font = '11px sans-serif';
    drawPanel(ctx, w, plotFrame.top, panelH, counts, 0, Math.ceil(cmax / 20000) * 20000,
              'motor counts');
    let pmax = 10;
    fingerMax.forEach(function (s) { s.forEach(function (v) { if (v > pmax) pmax = v; }); });
    Object.keys(trial.thresholds || {}).forEach(function (k) {  // the thresholds stay in view
      const t = trial.thresholds[k];
      if (t && t.readjust_kpa > pmax) pmax = t.readjust_kpa;
    });
    pmax = Math.min(PMAX, Math.ceil(pmax / 10) * 10);
    const top2 = plotFrame.top + panelH + plotFrame.gap;
    const y2 = drawPanel(ctx, w, top2, panelH, fingerMax, 0, pmax, 'max pressure (kPa)',
                         function (y) {
      const th = trial.thresholds || {};
      [1, 2, 3].forEach(function (f) {
        const t = th['F' + f];
        if (!t) return;
        ctx.strokeStyle = FINGER_COLOURS[f - 1];
        ctx.lineWidth = 0.8;
        [[t.readjust_kpa, [6, 4]], [t.safety_kpa, [2, 3]]].forEach(function (line) {
          ctx.setLineDash(line[1]);
          ctx.beginPath();
          ctx.moveTo(plotFrame.left, y(line[0]));
          ctx.lineTo(w - plotFrame.right, y(line[0]));
          ctx.stroke();
        });
        ctx.setLineDash([]);
      });
    });
    events.forEach(function (e) {
      if (e.finger < 1) return;
      const x = xOf(e.time_s, w), yy = y2(e.pressures_kpa[e.finger - 1]);
      if (e.action === 'readjust') {
        ctx.fillStyle = FINGER_COLOURS[e.finger - 1];
        ctx.beginPath();
        ctx.moveTo(x, yy - 4); ctx.lineTo(x - 3, yy + 2); ctx.lineTo(x + 3, yy + 2);
        ctx.fill();
      } else if (e.action === 'stop') {
        ctx.strokeStyle = '#d00';
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.moveTo(x - 5, yy - 5); ctx.lineTo(x + 5, yy + 5);
        ctx.moveTo(x - 5, yy + 5); ctx.lineTo(x + 5, yy - 5);
        ctx.stroke();
        ctx.fillStyle = '#d00';
        const label = 'stop F' + e.finger + ': ' + e.reason;
        const right = x + 6 + ctx.measureText(label).width > w - plotFrame.right;
        ctx.textAlign = right ? 'right' : 'left';
        ctx.fillText(label, right ? x - 6 : x + 6, yy - 8);
      }
    });
    ctx.fillStyle = '#333';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const axisY = top2 + panelH + 4;
    for (let k = 0; k <= 5; ++k) {
      const t = t0 + k * (t1 - t0) / 5;
      ctx.fillText(t.toFixed(1), xOf(t, w), axisY);
    }
    ctx.fillText('time (s)', w / 2, axisY + 13);
    ctx.textAlign = 'left';
    [0, 1, 2].forEach(function (f) {
      ctx.fillStyle = FINGER_COLOURS[f];
      ctx.fillText('F' + (f + 1), plotFrame.left + 30 * f, 4);
    });
    ctx.fillStyle = '#666';
    ctx.fillText('dashed: readjust, dotted: safety threshold', plotFrame.left + 100, 4);
    plotBase = snapshot(plot);
  }
  // The timeline strip: phases as bands, readjustments per finger as ticks on their row, stops
  // and the completion as full-height lines.
  function drawMarks() {
    const { ctx, w, h } = sizeCanvas(marks);
    ctx.clearRect(0, 0, w, h);
    ctx.font = '10px sans-serif';
    phaseStarts.forEach(function (p, k) {
      const end = k + 1 < phaseStarts.length ? phaseStarts[k + 1].t : t1;
      ctx.fillStyle = PHASE_COLOURS[p.name] || '#f4f4f4';
      ctx.fillRect(xOf(p.t, w), 0, xOf(end, w) - xOf(p.t, w), h);
      ctx.fillStyle = '#555';
      ctx.textAlign = 'left';
      ctx.textBaseline = 'top';
      ctx.fillText(p.name, xOf(p.t, w) + 3, 1);
    });
    const rowH = (h - 14) / 3;
    [1, 2, 3].forEach(function (f) {
      ctx.fillStyle = '#777';
      ctx.textAlign = 'right';
      ctx.textBaseline = 'middle';
      ctx.fillText('F' + f, plotFrame.left - 4, 14 + rowH * (f - 0.5));
    });
    events.forEach(function (e) {
      const x = xOf(e.time_s, w);
      if (e.action === 'stop' || e.action === 'complete') {
        ctx.strokeStyle = e.action === 'stop' ? '#d00' : '#080';
        ctx.lineWidth = 2;
        ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, h); ctx.stroke();
        ctx.fillStyle = ctx.strokeStyle;
        const label = e.action === 'stop' ? 'stop F' + e.finger + ' ' + e.reason : 'complete';
        const right = x + 3 + ctx.measureText(label).width > w - plotFrame.right;
        ctx.textAlign = right ? 'right' : 'left';
        ctx.textBaseline = 'bottom';
        ctx.fillText(label, right ? x - 3 : x + 3, h - 1);
      } else if (e.finger >= 1) {
        ctx.strokeStyle = FINGER_COLOURS[e.finger - 1];
        ctx.lineWidth = 1.5;
        const y = 14 + rowH * (e.finger - 1);
        ctx.beginPath(); ctx.moveTo(x, y + 1); ctx.lineTo(x, y + rowH - 1); ctx.stroke();
      }
    });
    marksBase = snapshot(marks);
  }
  function snapshot(c) {  // the static drawing, redrawn under each cursor position
    const copy = document.createElement('canvas');
    copy.width = c.width;
    copy.height = c.height;
    copy.getContext('2d').drawImage(c, 0, 0);
    return copy;
  }
  function drawCursor(c, base, t) {
    const ctx = c.getContext('2d');
    ctx.save();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, c.width, c.height);
    ctx.drawImage(base, 0, 0);
    ctx.restore();
    const w = c.getBoundingClientRect().width, h = c.getBoundingClientRect().height;
    ctx.strokeStyle = '#c00';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(xOf(t, w), 0);
    ctx.lineTo(xOf(t, w), h);
    ctx.stroke();
  }

  // ---- playback ----------------------------------------------------------------------------------
  const info = document.getElementById('info');
  const clock = document.getElementById('clock');
  const scrub = document.getElementById('scrub');
  const playButton = document.getElementById('play');
  const speed = document.getElementById('speed');
  scrub.max = String(Math.max(0, N - 1));
  let now = t0, frame = 0, playing = false, lastTick = null, renderPending = false;
  const params = new URLSearchParams(location.hash.replace(/^#/, ''));
  const probing = params.get('probe') === '1';

  info.innerHTML = '';
  [['scenario', trial.scenario], ['object', trial.object], ['policy', trial.policy],
   ['seed', trial.seed],
   ['outcome', trial.outcome + (trial.stop_finger ? ' (F' + trial.stop_finger + ')' : '')],
   ['simulated', (t1 - t0).toFixed(2) + ' s, ' + N + ' frames at ' + header.rate_hz + ' Hz']
  ].forEach(function (kv) {
    const s = document.createElement('span');
    s.innerHTML = '<b></b> ';
    s.firstChild.textContent = kv[0] + ':';
    s.appendChild(document.createTextNode(String(kv[1])));
    info.appendChild(s);
  });
  const legendBar = document.getElementById('legend-bar');
  legendBar.style.background = 'linear-gradient(to right, ' + COLOUR_STOPS.map(function (s) {
    return css(s[1]) + ' ' + (100 * s[0]) + '%';
  }).join(', ') + ')';
  document.getElementById('legend-none').style.background = css(NO_PRESSURE);

  function seek(t) {
    now = Math.min(t1, Math.max(t0, t));
    frame = frameAt(now);
    scrub.value = String(frame);
    requestRender();
  }
  function setPlaying(p) {
    playing = p && N > 1;
    playButton.textContent = playing ? 'pause' : 'play';
    lastTick = null;
    if (playing) requestAnimationFrame(tick);
  }
  function tick(ms) {
    if (!playing) return;
    if (lastTick !== null) {
      const t = now + (ms - lastTick) / 1000 * parseFloat(speed.value);
      if (t >= t1) { seek(t1); setPlaying(false); return; }
      seek(t);
    }
    lastTick = ms;
    requestAnimationFrame(tick);
  }
  function requestRender() {
    if (renderPending) return;
    renderPending = true;
    requestAnimationFrame(function () { renderPending = false; render(); });
  }
  function resize() {
    if (renderer) {
      const r = canvas.parentElement.getBoundingClientRect();
      renderer.setPixelRatio(window.devicePixelRatio || 1);
      renderer.setSize(r.width, r.height, false);
      camera.aspect = r.width / Math.max(1, r.height);
      camera.updateProjectionMatrix();
    }
    drawPlot();
    drawMarks();
  }
  function render() {
    if (N === 0) return;
    showFrame(frame);
    if (renderer) renderer.render(scene, camera);
    drawCursor(plot, plotBase, times[frame]);
    drawCursor(marks, marksBase, times[frame]);
    const pressures = [0, 1, 2].map(function (f) { return fingerMax[f][frame].toFixed(1); });
    clock.textContent = 't = ' + times[frame].toFixed(2) + ' s  (' +
        (header.phases[phases[frame]] || '?') + ')   max kPa F1 ' + pressures[0] + ', F2 ' +
        pressures[1] + ', F3 ' + pressures[2];
    if (probing) writeProbe();
  }
  function screenOf(v) {  // world point -> CSS pixels in the page
    const r = canvas.getBoundingClientRect();
    const p = v.clone().project(camera);
    return [r.left + (p.x + 1) / 2 * r.width, r.top + (1 - p.y) / 2 * r.height, p.z];
  }
  function writeProbe() {
    scene.updateMatrixWorld(true);
    const r = canvas.getBoundingClientRect();
    const palm = sceneSpec.bodies[0];
    const palmCentre = new THREE.Vector3().fromArray(palm.box.centre);
    const probe = {
      time_s: times[frame], frame: frame, phase: header.phases[phases[frame]],
      load_ms: loadMs, timing: timing, errors: window.fbErrors.slice(),
      canvas: [r.left, r.top, r.width, r.height], dpr: window.devicePixelRatio || 1,
      object: screenOf(bodies.object.getWorldPosition(new THREE.Vector3())),
      palm: screenOf(bodies.palm.localToWorld(palmCentre)),
      pads: pads.map(function (p) {
        return { name: p.spec.name, pressed: p.pressed, max_kpa: p.max,
                 at: screenOf(p.holder.getWorldPosition(new THREE.Vector3())) };
      })
    };
    document.getElementById('probe').textContent = JSON.stringify(probe);
  }

  playButton.addEventListener('click', function () { setPlaying(!playing); });
  document.getElementById('view').addEventListener('change', function (ev) {
    lookFrom(ev.target.value);
  });
  scrub.addEventListener('input', function () {
    setPlaying(false);
    seek(times[parseInt(scrub.value, 10)]);
  });
  marks.addEventListener('click', function (ev) {
    const r = marks.getBoundingClientRect();
    const u = (ev.clientX - r.left - plotFrame.left) / (r.width - plotFrame.left - plotFrame.right);
    seek(t0 + u * (t1 - t0));
  });
  window.addEventListener('keydown', function (ev) {
    if (ev.key === ' ') { setPlaying(!playing); ev.preventDefault(); }
    if (ev.key === 'ArrowRight' && ev.target === document.body) seek(now + 1 / header.rate_hz);
    if (ev.key === 'ArrowLeft' && ev.target === document.body) seek(now - 1 / header.rate_hz);
  });
  window.addEventListener('resize', function () { resize(); requestRender(); });
  window.addEventListener('hashchange', function () {
    const p = new URLSearchParams(location.hash.replace(/^#/, ''));
    if (p.has('t')) seek(parseFloat(p.get('t')));
  });

  timing.scene_built_ms = performance.now();
  // First frame synchronously, so that a screenshot taken at load shows it.
  resize();
  timing.plots_drawn_ms = performance.now();
  if (params.has('t')) {
    const t = parseFloat(params.get('t'));
    if (!isFinite(t)) window.fbReport('#t=' + params.get('t') + ': not a number of seconds');
    else seek(t);
  }
  if (params.has('view')) {
    document.getElementById('view').value = params.get('view');
    lookFrom(params.get('view'));
  }
  let loadMs = null;
  render();
  // Since navigation started: reading the page, three.js, decoding, building, the first frame.
  loadMs = performance.now();
  timing.first_render_ms = loadMs;
  document.getElementById('status').textContent =
      'loaded in ' + Math.round(loadMs) + ' ms (viewer ' + Math.round(loadMs - startMs) + ' ms)';
  if (probing) writeProbe();
  setPlaying(params.get('play') === '1');
})();
