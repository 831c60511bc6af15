#pragma once
/// @file
/// The style sheet and the script of the 3D viewer page (reports/viewer.h). The script reads
/// the JSON in `<script id="viewer-data">` (MakeViewerData) and draws it with three.js.

namespace vsg::reports::internal {

inline constexpr const char* kViewerCss = R"CSS(
html, body { margin: 0; padding: 0; overflow: hidden; background: #ffffff;
  font: 12px/1.35 sans-serif; color: #222; }
canvas { display: block; }
#legend { position: absolute; left: 6px; top: 6px; max-width: 330px; padding: 5px 7px;
  background: rgba(255,255,255,0.85); border: 1px solid #ccc; }
#legend .key { display: inline-block; width: 10px; height: 10px; margin-right: 5px; }
#legend table { border-collapse: collapse; margin-top: 4px; }
#legend td, #legend th { padding: 0 4px; text-align: right; font-size: 11px; }
#legend td:first-child, #legend th:first-child { text-align: left; }
#hud { margin-top: 4px; white-space: pre-wrap; font: 11px monospace; }
#controls { position: absolute; left: 6px; bottom: 6px; padding: 4px 7px;
  background: rgba(255,255,255,0.85); border: 1px solid #ccc; }
#scrub { width: 380px; vertical-align: middle; }
#labels div { position: absolute; top: 6px; padding: 2px 5px; background: rgba(255,255,255,0.85);
  border: 1px solid #ccc; max-width: 40%; }
)CSS";

inline constexpr const char* kViewerScript = R"JS(
(function () {
  'use strict';
  var stateEl = document.getElementById('viewer-state');
  function report(obj) { stateEl.textContent = JSON.stringify(obj); }
  window.addEventListener('error', function (e) { report({ error: String(e.message) }); });
  var D = JSON.parse(document.getElementById('viewer-data').textContent);
  var H = D.hand;
  function pose(a, i) {
    i = i || 0;
    var m = new THREE.Matrix4();
    m.compose(new THREE.Vector3(a[i], a[i + 1], a[i + 2]),
              new THREE.Quaternion(a[i + 4], a[i + 5], a[i + 6], a[i + 3]).normalize(),
              new THREE.Vector3(1, 1, 1));
    return m;
  }
  var jointX = H.joints.map(function (j) { return pose(j.X); });
  var jointAxis = H.joints.map(function (j) { return new THREE.Vector3().fromArray(j.a); });
  // Forward kinematics (model::HandKinematics): X_WL for every link.
  function linkPoses(palm, q) {
    var X = new Array(H.links.length);
    H.roots.forEach(function (r) { X[r] = palm.clone(); });
    H.joints.forEach(function (j, n) {
      var m = X[j.p].clone().multiply(jointX[n]);
      if (j.t !== 'f') {
        var th = j.m * q[j.k] + j.o;
        var a = jointAxis[n];
        m.multiply(j.t === 'p' ? new THREE.Matrix4().makeTranslation(a.x * th, a.y * th, a.z * th)
                               : new THREE.Matrix4().makeRotationAxis(a, th));
      }
      X[j.c] = m;
    });
    return X;
  }
  function tips(X) {
    return H.fingers.map(function (f) { return new THREE.Vector3().fromArray(f.s).applyMatrix4(X[f.tip]); });
  }
  function place(obj, m) { obj.matrix.copy(m); obj.matrixWorldNeedsUpdate = true; }
  function line(points, color) {
    var g = new THREE.BufferGeometry().setFromPoints(points);
    return new THREE.Line(g, new THREE.LineBasicMaterial({ color: color }));
  }

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    document.body.insertAdjacentHTML('beforeend', '<p style="position:absolute;top:45%;width:100%;' +
        'text-align:center">This page needs WebGL (' + String(e.message) + ').</p>');
    report({ error: 'no WebGL: ' + String(e.message) });
    return;
  }
  renderer.setPixelRatio(1);
  renderer.setSize(window.innerWidth, window.innerHeight);
  document.body.insertBefore(renderer.domElement, document.body.firstChild);
  renderer.domElement.id = 'viewer-canvas';
  var target = new THREE.Vector3().fromArray(D.camera.target);
  var camera = new THREE.PerspectiveCamera(D.camera.fov, window.innerWidth / window.innerHeight,
                                           0.002, 50);
  camera.up.set(0, 0, 1);
  camera.position.fromArray(D.camera.eye);
  camera.lookAt(target);

  var objectColor = new THREE.Color(D.colors.object), handColor = new THREE.Color(D.colors.hand);
  var objectGeometry = new THREE.BufferGeometry();
  objectGeometry.setAttribute('position', new THREE.Float32BufferAttribute(D.object.v, 3));
  objectGeometry.setIndex(D.object.f);
  objectGeometry.computeVertexNormals();
  var planPalm = pose(D.palm), planLinks = linkPoses(planPalm, D.q), planTips = tips(planLinks);

  // One world per shown track (or one for the plan alone): its own scene, object and hand.
  function makeWorld(label) {
    var w = { label: label, scene: new THREE.Scene(), parts: [], arrows: [], points: [], springs: [] };
    var s = w.scene;
    s.background = new THREE.Color(0xffffff);
    s.add(new THREE.AmbientLight(0xffffff, 0.5));
    w.light = new THREE.DirectionalLight(0xffffff, 0.6);
    s.add(w.light);
    var top = new THREE.DirectionalLight(0xffffff, 0.25);
    top.position.set(0, 0, 1);
    s.add(top);
    var size = Math.max(0.4, 4 * camera.position.distanceTo(target));
    var table = new THREE.Mesh(new THREE.PlaneBufferGeometry(size, size),
                               new THREE.MeshLambertMaterial({ color: 0xdddddd }));
    table.position.set(target.x, target.y, -0.0005);
    s.add(table);
    var grid = new THREE.GridHelper(size, Math.round(size / 0.05), 0xbbbbbb, 0xcccccc);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(target.x, target.y, -0.0003);
    s.add(grid);
    w.object = new THREE.Mesh(objectGeometry, new THREE.MeshPhongMaterial(
        { color: objectColor, flatShading: true, shininess: 10, specular: 0x111111 }));
    w.object.matrixAutoUpdate = false;
    s.add(w.object);
    var handMaterial = new THREE.MeshPhongMaterial({ color: handColor, shininess: 20, specular: 0x222222 });
    H.links.forEach(function (L, li) {
      L.shapes.forEach(function (sh) {
        var g;
        if (sh.k === 's') g = new THREE.SphereBufferGeometry(sh.r, 24, 16);
        else if (sh.k === 'b') g = new THREE.BoxBufferGeometry(sh.s[0], sh.s[1], sh.s[2]);
        else { g = new THREE.CylinderBufferGeometry(sh.r, sh.r, sh.l, 24); g.rotateX(Math.PI / 2); }
        var m = new THREE.Mesh(g, handMaterial);
        m.matrixAutoUpdate = false;
        s.add(m);
        w.parts.push({ link: li, mesh: m, X: pose(sh.X) });
      });
    });
    // The plan: contacts, normals, approach paths (at the grasp pose of the palm).
    D.contacts.forEach(function (c) {
      var p = new THREE.Vector3().fromArray(c.p), n = new THREE.Vector3().fromArray(c.n);
      var dot = new THREE.Mesh(new THREE.SphereBufferGeometry(0.0025, 12, 8),
                               new THREE.MeshBasicMaterial({ color: 0xc0208a }));
      dot.position.copy(p);
      s.add(dot);
      s.add(new THREE.ArrowHelper(n, p.clone().addScaledVector(n, -0.02), 0.02, 0xc0208a, 0.006, 0.004));
      var pts = [];
      for (var i = 0; i + 2 < c.path.length; i += 3) pts.push(new THREE.Vector3(c.path[i], c.path[i + 1], c.path[i + 2]));
      if (pts.length > 1) s.add(line(pts, 0x2ca02c));
    });
    D.springs.forEach(function () {
      var l = line([new THREE.Vector3(), new THREE.Vector3()], 0xa0307a);
      s.add(l);
      w.springs.push(l);
    });
    H.fingers.forEach(function () {
      var a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.01, 0xb00020, 0.005, 0.004);
      a.visible = false;
      s.add(a);
      w.arrows.push(a);
      var pt = new THREE.Mesh(new THREE.SphereBufferGeometry(0.0018, 10, 8),
                              new THREE.MeshBasicMaterial({ color: 0xb00020 }));
      pt.visible = false;
      s.add(pt);
      w.points.push(pt);
    });
    D.springs.forEach(function (sp, k) { w.springs[k].material.color.set(sp.col ? 0x888888 : 0xa0307a); });
    return w;
  }

  // Poses a world: palm, joints, object; per finger the contact and force (a track sample).
  function pose_world(w, palm, q, objX, sample) {
    var X = linkPoses(palm, q);
    w.parts.forEach(function (p) { place(p.mesh, new THREE.Matrix4().multiplyMatrices(X[p.link], p.X)); });
    place(w.object, objX);
    var T = tips(X);
    D.springs.forEach(function (sp, k) {
      var pos = w.springs[k].geometry.attributes.position;
      pos.setXYZ(0, T[sp.a].x, T[sp.a].y, T[sp.a].z);
      pos.setXYZ(1, T[sp.b].x, T[sp.b].y, T[sp.b].z);
      pos.needsUpdate = true;
      w.springs[k].geometry.computeBoundingSphere();
    });
    H.fingers.forEach(function (f, i) {
      var a = w.arrows[i], pt = w.points[i];
      if (!sample) { a.visible = false; pt.visible = false; return; }
      var F = new THREE.Vector3(sample.F[3 * i], sample.F[3 * i + 1], sample.F[3 * i + 2]);
      var p = new THREE.Vector3(sample.cp[3 * i], sample.cp[3 * i + 1], sample.cp[3 * i + 2]);
      var mag = F.length();
      a.visible = pt.visible = mag > 0.01;
      if (!a.visible) return;
      var len = Math.min(0.1, 0.005 * mag) + 0.004;
      a.setDirection(F.clone().divideScalar(mag));
      a.setLength(len, Math.min(0.006, 0.5 * len), 0.004);
      a.position.copy(p.clone().addScaledVector(F, -len / mag));
      pt.position.copy(p);
      pt.material.color.set(sample.det[i] ? 0xb00020 : 0xffffff);
    });
    return { obj: [objX.elements[12], objX.elements[13], objX.elements[14]],
             tips: T.map(function (v) { return [v.x, v.y, v.z]; }) };
  }

  // A stored track (analysis/pose_track.h): per channel zig-zag varint differences of the
  // values divided by their steps, decoded into the arrays of a track of D.tracks.
  function decodeTrack(e) {
    var bin = atob(e.b64), b = new Uint8Array(bin.length), at = 5, k, i, c;
    for (k = 0; k < bin.length; k++) b[k] = bin.charCodeAt(k);
    function varint() {
      var v = 0, mul = 1, x;
      do { x = b[at++]; v += (x & 127) * mul; mul *= 128; } while (x & 128);
      return v;
    }
    var phases = [], np = varint();
    for (k = 0; k < np; k++) {
      var len = varint();
      phases.push(new TextDecoder().decode(b.subarray(at, at + len)));
      at += len;
    }
    var n = varint(), nq = varint(), nf = varint(), ns = varint(), S = D.trackSteps;
    var steps = [S.t, 1], add = function (step, count) { for (var j = 0; j < count; j++) steps.push(step); };
    add(S.p, 3); add(S.a, 4); add(S.a, nq); add(S.p, 3); add(S.a, 4);
    add(S.f, 3 * nf); add(S.p, 3 * nf); add(1, nf); add(S.p, ns); add(S.f, ns);
    var m = steps.length, v = new Float64Array(n * m);
    for (c = 0; c < m; c++) {
      var prev = 0;
      for (i = 0; i < n; i++) { var z = varint(); prev += z % 2 ? -(z + 1) / 2 : z / 2; v[i * m + c] = prev; }
    }
    var tr = { controller: e.controller, outcome: e.outcome, phases: phases, t: [], ph: [], palm: [],
               q: [], obj: [], F: [], cp: [], det: [], sl: [], sf: [] };
    var order = [['t', 1], ['ph', 1], ['palm', 7], ['q', nq], ['obj', 7], ['F', 3 * nf], ['cp', 3 * nf],
                 ['det', nf], ['sl', ns], ['sf', ns]];
    for (i = 0; i < n; i++) {
      c = 0;
      order.forEach(function (o) {
        for (var j = 0; j < o[1]; j++, c++) tr[o[0]].push(steps[c] === 1 ? v[i * m + c] : +(v[i * m + c] * steps[c]).toFixed(6));
      });
    }
    return tr;
  }
  var sets = D.sets || [], currentSet = null;
  function findSet(id) { for (var k = 0; k < sets.length; k++) if (sets[k].id === id) return sets[k]; return null; }

  var hash = {};
  function parseHash(text, rename) {
    text.replace(/^#/, '').split('&').forEach(function (kv) {
      var i = kv.indexOf('=');
      if (i <= 0) return;
      var k = decodeURIComponent(kv.slice(0, i));
      hash[rename[k] || k] = decodeURIComponent(kv.slice(i + 1));
    });
  }
  parseHash(location.hash, {});
  // Embedded (the report's frame): the report's own `#cell=ID&t=…` picks the set at once.
  try {
    if (window.parent !== window) parseHash(window.parent.location.hash, { cell: 'set' });
  } catch (e) { /* another origin: the report sends a message instead */ }
  var tracks, worlds, shown, tEnd, time = 0;
  // Shows `trs` (one world each, or the plan alone when there is none).
  function load(trs) {
    tracks = trs;
    worlds = tracks.length ? tracks.map(function (t) { return makeWorld(t.controller); })
                           : [makeWorld('plan')];
    shown = worlds.map(function (w, i) { return i; });
    tEnd = 0;
    tracks.forEach(function (t) { if (t.t.length) tEnd = Math.max(tEnd, t.t[t.t.length - 1]); });
  }
  var first = D.initialSet !== undefined ? findSet(hash.set !== undefined && findSet(hash.set) ? hash.set : D.initialSet) : null;
  if (first) {
    currentSet = first.id;
    var firstLabel = document.getElementById('set-label');
    if (firstLabel) firstLabel.textContent = first.label;
  }
  load(first ? first.tracks.map(decodeTrack) : (D.tracks || []));
  if (hash.track !== undefined && worlds[+hash.track]) shown = [+hash.track];
  if (hash.t === 'end') time = tEnd;
  else if (hash.t !== undefined && isFinite(+hash.t)) time = Math.min(Math.max(+hash.t, 0), tEnd);

  function sampleAt(track, t) {
    var ts = track.t, lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return 0;
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (ts[mid] <= t) lo = mid; else hi = mid - 1; }
    return lo;
  }
  var shownState = [];
  function update() {
    shownState = [];
    var hud = [];
    worlds.forEach(function (w, i) {
      if (!tracks.length) {
        shownState.push(Object.assign({ label: 'plan' },
                        pose_world(w, planPalm, D.q, pose(D.object.X), null)));
        return;
      }
      var tr = tracks[i], k = sampleAt(tr, time), nq = D.q.length, nf = H.fingers.length;
      var ns = tr.sl.length / tr.t.length;
      var sample = { F: tr.F.slice(3 * nf * k, 3 * nf * (k + 1)), cp: tr.cp.slice(3 * nf * k, 3 * nf * (k + 1)),
                     det: tr.det.slice(nf * k, nf * (k + 1)) };
      var st = pose_world(w, pose(tr.palm, 7 * k), tr.q.slice(nq * k, nq * (k + 1)), pose(tr.obj, 7 * k), sample);
      st.label = tr.controller;
      st.t = tr.t[k];
      st.phase = tr.phases[tr.ph[k]];
      shownState.push(st);
      if (shown.indexOf(i) >= 0) {
        var lines = [tr.controller + ' t ' + tr.t[k].toFixed(3) + ' s, ' + st.phase];
        var forces = H.fingers.map(function (f, j) {
          var F = new THREE.Vector3(sample.F[3 * j], sample.F[3 * j + 1], sample.F[3 * j + 2]);
          return f.name + ' ' + F.length().toFixed(2) + ' N' + (sample.det[j] ? '*' : '');
        });
        lines.push('  ' + forces.join(', '));
        var si = 0;
        D.springs.forEach(function (sp) {
          if (sp.col) return;
          var len = tr.sl[ns * k + si];
          lines.push('  ' + H.fingers[sp.a].name + '\u2013' + H.fingers[sp.b].name + ' ' +
                     (len > 0 ? (1e3 * len).toFixed(1) + ' mm, ' + tr.sf[ns * k + si].toFixed(2) + ' N'
                              : 'not engaged'));
          si++;
        });
        hud.push(lines.join('\n'));
      }
    });
    var hudEl = document.getElementById('hud');
    if (hudEl) hudEl.textContent = hud.join('\n') + (hud.length ? '\n(* detected by the executor)' : '');
  }

  var labels = document.getElementById('labels');
  function render() {
    // The views share the window right of the legend (which keeps its own column, so it
    // never covers a view).
    var legendEl = document.getElementById('legend');
    var L = legendEl ? Math.ceil(legendEl.getBoundingClientRect().right) + 6 : 0;
    var W = window.innerWidth - L, Hh = window.innerHeight, n = shown.length;
    var views = [];
    renderer.setScissorTest(false);
    renderer.setClearColor(0xffffff, 1);
    renderer.clear();
    renderer.setScissorTest(true);
    if (labels) labels.innerHTML = '';
    shown.forEach(function (wi, i) {
      var x = L + Math.floor(i * W / n), ww = L + Math.floor((i + 1) * W / n) - x;
      views.push([x, 0, ww, Hh]);
      renderer.setViewport(x, 0, ww, Hh);
      renderer.setScissor(x, 0, ww, Hh);
      camera.aspect = ww / Hh;
      camera.updateProjectionMatrix();
      worlds[wi].light.position.copy(camera.position).sub(controls.target).normalize();
      renderer.render(worlds[wi].scene, camera);
      if (labels && tracks.length) {
        var div = document.createElement('div');
        div.style.left = (x + ww - Math.min(ww * 0.4, 420) - 8) + 'px';
        div.textContent = tracks[wi].controller + ': ' + tracks[wi].outcome;
        labels.appendChild(div);
      }
    });
    var resources = performance.getEntriesByType ? performance.getEntriesByType('resource').length : -1;
    var st = { time: time, end: tEnd, shown: shown, worlds: shownState, resources: resources,
               canvas: [renderer.domElement.width, renderer.domElement.height], views: views };
    if (legendEl) {
      var lr = legendEl.getBoundingClientRect();
      st.legend = [lr.left, lr.top, lr.width, lr.height];
    }
    if (currentSet !== null) { st.set = currentSet; st.setLabel = findSet(currentSet).label; }
    report(st);
    if (window.parent !== window) window.parent.postMessage({ vsgViewerState: st }, '*');
  }
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(target);
  controls.update();
  controls.addEventListener('change', render);
  window.addEventListener('resize', function () {
    renderer.setSize(window.innerWidth, window.innerHeight);
    render();
  });

  if (tracks.length) {
    var scrub = document.getElementById('scrub'), play = document.getElementById('play');
    var speed = document.getElementById('speed'), which = document.getElementById('which');
    var timeEl = document.getElementById('time');
    var fillControls = function () {
      scrub.max = String(Math.max(1, Math.round(tEnd * 1000)));
      which.innerHTML = '';
      var options = tracks.map(function (t, i) { return [String(i), t.controller]; });
      if (tracks.length > 1) options.unshift(['all', 'side by side']);
      options.forEach(function (o) {
        var e = document.createElement('option');
        e.value = o[0];
        e.textContent = o[1];
        which.appendChild(e);
      });
      which.value = shown.length === 1 && tracks.length > 1 ? String(shown[0]) : which.options[0].value;
    };
    fillControls();
    which.addEventListener('change', function () {
      shown = which.value === 'all' ? worlds.map(function (w, i) { return i; }) : [+which.value];
      update();
      render();
    });
    var setTime = function (t) {
      time = Math.min(Math.max(t, 0), tEnd);
      scrub.value = String(Math.round(time * 1000));
      timeEl.textContent = time.toFixed(3) + ' / ' + tEnd.toFixed(3) + ' s';
      update();
      render();
    };
    scrub.addEventListener('input', function () { playing = false; play.textContent = 'play'; setTime(+scrub.value / 1000); });
    var playing = false, last = 0;
    var tick = function (ts) {
      if (!playing) return;
      if (last) setTime(time + (ts - last) / 1000 * +speed.value);
      last = ts;
      if (time >= tEnd) { playing = false; play.textContent = 'play'; return; }
      requestAnimationFrame(tick);
    };
    play.addEventListener('click', function () {
      playing = !playing;
      play.textContent = playing ? 'pause' : 'play';
      if (playing) { if (time >= tEnd) setTime(0); last = 0; requestAnimationFrame(tick); }
    });
    setTime(time);
    // Another set of trials (the report: a map cell), on a message from the embedding page:
    // { vsgShowSet: id, t: 'end' | seconds }.
    window.addEventListener('message', function (e) {
      var m = e.data;
      if (!m || m.vsgShowSet === undefined) return;
      var set = findSet(m.vsgShowSet);
      if (!set) return;
      playing = false;
      play.textContent = 'play';
      currentSet = set.id;
      load(set.tracks.map(decodeTrack));
      fillControls();
      var setLabel = document.getElementById('set-label');
      if (setLabel) setLabel.textContent = set.label;
      setTime(m.t === 'end' ? tEnd : (isFinite(+m.t) ? +m.t : 0));
    });
  } else {
    update();
    render();
  }
})();
)JS";

}  // namespace vsg::reports::internal
