// view.js: the fgctl viewer's page (docs/viewer.md). Plain JavaScript on a
// canvas; everything comes from the program that serves it: /scene.json
// (world, bodies, sensors, trails), /events (a snapshot per update, as
// server-sent events), /path (shortest paths), POST /control.
'use strict';
const COLORS = ['#e17055', '#0984e3', '#00b894', '#fdcb6e', '#6c5ce7', '#e84393', '#636e72', '#d35400'];
const $ = (id) => document.getElementById(id);
const canvas = $('world');
const ctx = canvas.getContext('2d');
let scene = null, snap = null, paths = {}, trails = {};
let frames = 0, rate = 0, rateCount = 0, rateT0 = performance.now();
let drawn = [];

function color(i) { return COLORS[i % COLORS.length]; }
function fmt(v, d) { return v === null || v === undefined ? '–' : Number(v).toFixed(d); }
function deg(rad) { return rad === null ? null : rad * 180 / Math.PI; }

async function loadScene() {
  const r = await fetch('scene.json', {cache: 'no-store'});
  scene = await r.json();
  trails = {};
  for (const rb of scene.robots) trails[rb.name] = rb.trail.slice();
  if ($('paths').checked) loadPaths();
}

async function loadPaths() {
  paths = {};
  if (!scene || !$('paths').checked) return;
  for (const rb of scene.robots) {
    const r = await fetch('path?robot=' + encodeURIComponent(rb.name), {cache: 'no-store'});
    const j = await r.json();
    if (r.ok) paths[rb.name] = j; else say(j.error);
  }
  draw();
}

function say(text) { $('msg').textContent = text || ''; }

async function control(op, t) {
  const q = 'control?op=' + op + (t !== undefined ? '&t=' + t : '');
  const r = await fetch(q, {method: 'POST'});
  const j = await r.json();
  say(r.ok ? '' : j.error);
}

// The view's frame: the world's bounds, or (a real robot) what has been seen.
function bounds() {
  if (scene && scene.have_world && scene.width > 0) return [0, 0, scene.width, scene.height];
  let b = [Infinity, Infinity, -Infinity, -Infinity];
  const add = (x, y) => { b[0] = Math.min(b[0], x); b[1] = Math.min(b[1], y); b[2] = Math.max(b[2], x); b[3] = Math.max(b[3], y); };
  for (const n in trails) for (let k = 0; k < trails[n].length; k += 2) add(trails[n][k], trails[n][k + 1]);
  if (snap) for (const r of snap.robots) if (r.pose) add(r.pose[0], r.pose[1]);
  if (scene) for (const r of scene.robots) if (r.goal) add(r.goal[0], r.goal[1]);
  if (!isFinite(b[0])) b = [-2, -2, 2, 2];
  const m = 2;
  return [b[0] - m, b[1] - m, b[2] + m, b[3] + m];
}

function draw() {
  const w = canvas.clientWidth, h = canvas.clientHeight, dpr = window.devicePixelRatio || 1;
  if (canvas.width !== w * dpr || canvas.height !== h * dpr) { canvas.width = w * dpr; canvas.height = h * dpr; }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  if (!scene) return;
  const [x0, y0, x1, y1] = bounds();
  const s = Math.min((w - 20) / (x1 - x0), (h - 20) / (y1 - y0));
  const ox = (w - s * (x1 - x0)) / 2, oy = (h - s * (y1 - y0)) / 2;
  const P = (x, y) => [ox + (x - x0) * s, h - oy - (y - y0) * s];
  // the world
  ctx.strokeStyle = '#2d3436'; ctx.lineWidth = 2;
  if (scene.have_world) { const [a, b] = P(0, 0), [c, d] = P(scene.width, scene.height); ctx.strokeRect(a, d, c - a, b - d); }
  ctx.fillStyle = '#b2bec3';
  for (const o of scene.obstacles) {
    ctx.beginPath();
    if (o.circle) { const [cx, cy] = P(o.circle[0], o.circle[1]); ctx.arc(cx, cy, o.circle[2] * s, 0, 2 * Math.PI); ctx.fill(); continue; }
    const v = o.wall || o.poly;
    for (let k = 0; k < v.length; k += 2) { const [px, py] = P(v[k], v[k + 1]); k ? ctx.lineTo(px, py) : ctx.moveTo(px, py); }
    if (o.poly) { ctx.closePath(); ctx.fill(); ctx.stroke(); } else ctx.stroke();
  }
  const byName = {};
  if (snap) for (const r of snap.robots) byName[r.name] = r;
  drawn = [];
  scene.robots.forEach((rb, i) => {
    const c = color(i);
    // goal
    if (rb.goal) {
      const [gx, gy] = P(rb.goal[0], rb.goal[1]);
      ctx.strokeStyle = c; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(gx, gy, Math.max(4, rb.goal[2] * s), 0, 2 * Math.PI); ctx.stroke();
      ctx.beginPath(); ctx.moveTo(gx - 5, gy); ctx.lineTo(gx + 5, gy); ctx.moveTo(gx, gy - 5); ctx.lineTo(gx, gy + 5); ctx.stroke();
    }
    // trail
    const t = trails[rb.name] || [];
    ctx.strokeStyle = c; ctx.lineWidth = 1.5; ctx.beginPath();
    for (let k = 0; k < t.length; k += 2) { const [px, py] = P(t[k], t[k + 1]); k ? ctx.lineTo(px, py) : ctx.moveTo(px, py); }
    ctx.stroke();
    // shortest path, on request
    const sp = paths[rb.name];
    if (sp && $('paths').checked) {
      ctx.setLineDash([6, 5]); ctx.lineWidth = 1.5; ctx.beginPath();
      for (let k = 0; k < sp.points.length; k += 2) { const [px, py] = P(sp.points[k], sp.points[k + 1]); k ? ctx.lineTo(px, py) : ctx.moveTo(px, py); }
      ctx.stroke(); ctx.setLineDash([]);
    }
    const r = byName[rb.name];
    if (!r || !r.pose) return;
    ctx.save();
    if (scene.have_world) { // the cones end at the world's bounds
      const [a, b] = P(0, 0), [cc, d] = P(scene.width, scene.height);
      ctx.beginPath(); ctx.rect(a, d, cc - a, b - d); ctx.clip();
    }
    drawRobot(rb, r, c, P, s);
    ctx.restore();
    drawLabel(rb, r, P, s, i);
    const [px, py] = P(r.pose[0], r.pose[1]);
    drawn.push({name: rb.name, px: Math.round(px), py: Math.round(py), x: r.pose[0], y: r.pose[1],
                inside: px >= 0 && px <= w && py >= 0 && py <= h,
                base: r.state ? r.state.base : null, seq: r.state ? r.state.seq : null});
  });
}

function drawRobot(rb, r, c, P, s) {
  const [x, y, th] = r.pose;
  const [px, py] = P(x, y);
  ctx.save();
  ctx.translate(px, py); ctx.rotate(-th); ctx.scale(s, -s); // robot frame, metres, y left
  if ($('cones').checked) {
    rb.sensors.forEach((sn, k) => {
      if (sn.kind !== 'sonar' && sn.kind !== 'ir') return;
      const got = r.ranges[k];
      const reach = got === null ? sn.range_max : Math.min(got, sn.range_max);
      // near is dark red, far or nothing faint
      const a = got === null ? 0.05 : 0.12 + 0.5 * Math.max(0, 1 - got / sn.range_max);
      ctx.fillStyle = sn.kind === 'ir' ? `rgba(214,48,49,${a})` : `rgba(225,112,85,${a})`;
      ctx.beginPath(); ctx.moveTo(sn.x, sn.y);
      ctx.arc(sn.x, sn.y, reach, sn.heading - sn.beam / 2, sn.heading + sn.beam / 2);
      ctx.closePath(); ctx.fill();
    });
  }
  ctx.fillStyle = c; ctx.strokeStyle = '#2d3436'; ctx.lineWidth = 1 / s;
  ctx.beginPath();
  if (rb.footprint.length >= 6) {
    for (let k = 0; k < rb.footprint.length; k += 2) k ? ctx.lineTo(rb.footprint[k], rb.footprint[k + 1]) : ctx.moveTo(rb.footprint[k], rb.footprint[k + 1]);
    ctx.closePath();
  } else ctx.arc(0, 0, rb.radius, 0, 2 * Math.PI);
  ctx.fill(); ctx.stroke();
  ctx.strokeStyle = '#fff'; ctx.lineWidth = 3 / s; // heading
  ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(rb.radius * 1.1, 0); ctx.stroke();
  ctx.restore();
}

// Beside the robot: its name, base and speed.
function drawLabel(rb, r, P, s, i) {
  const [px, py] = P(r.pose[0], r.pose[1]);
  // every other robot's below it, so that two that meet stay readable
  const dy = i % 2 ? rb.radius * s + 12 : -rb.radius * s - 2;
  ctx.fillStyle = '#2d3436'; ctx.font = '12px system-ui, sans-serif';
  const st = r.state;
  ctx.fillText(rb.name + (st ? ' ' + st.base + ' ' + fmt(st.v, 2) + ' m/s' + (st.guard !== 'free' ? ' (guard)' : '') : ''),
               px + rb.radius * s + 4, py + dy);
}

function panel() {
  if (!scene || !snap) return;
  const box = $('robots');
  const html = scene.robots.map((rb, i) => {
    const r = snap.robots.find((q) => q.name === rb.name);
    if (!r) return '';
    const st = r.state;
    let rows = `<b>pose</b><span>${r.pose ? fmt(r.pose[0], 2) + ', ' + fmt(r.pose[1], 2) + ' m, ' + fmt(deg(r.pose[2]), 0) + '°' : '–'} <span class="muted">(${r.pose_from})</span></span>`;
    if (r.reached) rows += `<b>goal</b><span>reached</span>`;
    if (r.collisions) rows += `<b>collisions</b><span class="bind">${r.collisions}</span>`;
    let rules = '';
    if (st) {
      const sel = st.selector === 'distance'
        ? `distance memory ${st.primed ? fmt(st.mem_dist, 2) + ' m' : '(not set)'}${st.wall_steps ? ', ' + st.wall_steps + ' steps on the wall' : ''}`
        : st.selector === 'bearing' ? `bearing ${fmt(deg(st.goal_bearing), 0)}°` : 'fixed';
      const extra = [st.escaping ? 'escaping' : '', st.searching ? 'searching the other side (' + st.searching + ')' : '', st.range_halved ? 'narrow: range halved' : ''].filter(Boolean).join(', ');
      const guard = st.guard === 'free' ? (st.turn_held ? '<span class="bind">turn held</span>' : 'free')
        : `<span class="bind">${st.guard === 'limited' ? 'limits v to ' + fmt(st.v_limit, 2) + ' m/s' : 'backing off'}</span>`;
      rows += `<b>selector</b><span>${sel}${extra ? ' — ' + extra : ''}</span>` +
              `<b>goal</b><span>${fmt(st.goal_dist, 2)} m at ${fmt(deg(st.goal_bearing), 0)}°</span>` +
              `<b>v asked→cmd</b><span>${fmt(st.v_asked, 2)} → ${fmt(st.v, 2)} m/s</span>` +
              `<b>ω asked→cmd</b><span>${fmt(deg(st.w_asked), 0)} → ${fmt(deg(st.w), 0)} °/s</span>` +
              `<b>guard</b><span>${guard}</span>`;
      rules = st.fired.map(([d, text]) => `<div class="rule"><div class="bar"><i style="width:${(d * 100).toFixed(0)}%"></i></div><span>${d.toFixed(2)} ${escapeHtml(text)}</span></div>`).join('');
      if (st.status !== 'running') rules = `<div class="muted">${st.status}: no rule ran</div>`;
    } else rows += `<b>controller</b><span class="muted">no state heard (fgctl publishes it)</span>`;
    return `<div class="robot" style="--c:${color(i)}" data-robot="${escapeHtml(rb.name)}">` +
      `<h3>${escapeHtml(rb.name)} <span class="base ${st ? st.base : ''}" data-base>${st ? st.base : '?'}</span><span class="muted">${escapeHtml(rb.model)}</span></h3>` +
      `<div class="kv">${rows}</div><div class="rules">${rules}</div></div>`;
  }).join('');
  box.innerHTML = html;
}

function escapeHtml(s) { return String(s).replace(/[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c])); }

function header() {
  const live = snap.source !== 'log';
  $('where').textContent = (scene && scene.have_world ? scene.world : 'a robot without a map') + (scene ? ' · ' + scene.session : '');
  $('clock').textContent = `t ${fmt(snap.t, 1)} s · step ${snap.step} · ${snap.mode}`;
  $('rate').textContent = `${rate} Hz`;
  $('live-controls').hidden = !live || snap.mode !== 'lockstep';
  $('log-controls').hidden = live;
  if (!live) {
    const sl = $('slider');
    sl.max = snap.log.length;
    if (!sl.matches(':active')) sl.value = snap.log.t;
    $('logtime').textContent = `${fmt(snap.log.t, 1)} / ${fmt(snap.log.length, 1)} s`;
    $('play').textContent = snap.log.playing ? 'Pause' : 'Play';
  }
}

function probe() {
  // The page's own state, for tests (chromium --dump-dom) and the curious.
  const shown = [...document.querySelectorAll('.robot')].map((e) => ({name: e.dataset.robot, base: e.querySelector('[data-base]').textContent}));
  $('probe').textContent = JSON.stringify({frames, rate, t: snap ? snap.t : null, step: snap ? snap.step : null, drawn, shown});
}

function onSnapshot(s) {
  snap = s;
  frames++; rateCount++;
  const now = performance.now();
  if (now - rateT0 >= 1000) { rate = Math.round(rateCount * 1000 / (now - rateT0)); rateCount = 0; rateT0 = now; }
  if (!scene || s.scene !== scene.scene) { loadScene().then(update); return; }
  for (const r of s.robots) {
    if (!r.pose || r.pose[0] === null) continue;
    const t = trails[r.name] || (trails[r.name] = []);
    const n = t.length;
    if (n < 2 || Math.hypot(t[n - 2] - r.pose[0], t[n - 1] - r.pose[1]) >= 0.05) t.push(r.pose[0], r.pose[1]);
  }
  update();
}

function update() { if (!snap) return; header(); draw(); panel(); probe(); }

// ?frames=N: stop listening after N updates, leaving a still (headless
// captures: chromium --dump-dom waits for the network to go quiet);
// ?paths=1: the shortest paths shown from the start.
const query = new URLSearchParams(location.search);
const stopAfter = Number(query.get('frames')) || 0;
if (query.get('paths') === '1') $('paths').checked = true;

function connect() {
  const es = new EventSource('events');
  es.onmessage = (e) => {
    onSnapshot(JSON.parse(e.data));
    if (stopAfter && frames >= stopAfter) { es.close(); say('stopped after ' + frames + ' updates (?frames)'); }
  };
  es.onopen = () => say('');
  es.onerror = () => say('the viewer is not answering; retrying…');
}

$('pause').onclick = () => control('pause');
$('step').onclick = () => control('step');
$('resume').onclick = () => control('resume');
$('play').onclick = () => control(snap && snap.log && snap.log.playing ? 'pause' : 'play');
$('logstep').onclick = () => control('step');
$('slider').oninput = (e) => control('seek', e.target.value);
$('paths').onchange = () => { if ($('paths').checked) loadPaths(); else { paths = {}; draw(); } };
$('cones').onchange = () => draw();
window.addEventListener('resize', draw);
connect();
