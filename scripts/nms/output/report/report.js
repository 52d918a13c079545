/* nms report viewer (scripts/nms/report.lua inlines this file into each page).
 * Plain JavaScript, no library, no network: the data come from the page's
 * <script id="nms-data">, the frames are relative links loaded one at a time.
 * nmsReport(data): one run. nmsIndex(data): the paper's four configurations.
 * The URL's #t=5.0 (or #phase=40 on the index) selects what is shown; the
 * hidden pre element nms-state holds what is on screen, for tests. */
'use strict';

/* the cursor: black, a colour no line of the plots has (SOL is red, the right leg red) */
var CURSOR = '#000000';

function $(id) { return document.getElementById(id); }

function clamp(x, a, b) { return x < a ? a : (x > b ? b : x); }

function hashParams() {
  var out = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var p = kv.split('=');
    if (p[0]) out[decodeURIComponent(p[0])] = decodeURIComponent(p[1] || '');
  });
  return out;
}

function setHash(s) {
  try { history.replaceState(null, '', '#' + s); } catch (e) { /* file:// in some browsers */ }
}

function pad5(k) { var s = String(k); while (s.length < 5) s = '0' + s; return s; }

/* frames: {dir, n, every_s, width, height}; the frame shown at time t is the
 * nearest one */
function frameIndex(fr, t) { return clamp(Math.round(t / fr.every_s), 0, fr.n - 1); }
function frameSrc(fr, k, prefix) { return (prefix || '') + fr.dir + '/frame_' + pad5(k) + '.png'; }

/* a small cache of images ahead of the playhead; only what is near is loaded */
var preload = (function () {
  var cache = [];
  return function (src) {
    for (var i = 0; i < cache.length; i++) if (cache[i].src_ === src) return;
    var im = new Image();
    im.decoding = 'async';
    im.src_ = src;
    im.src = src;
    cache.push(im);
    if (cache.length > 40) cache.shift();
  };
})();

function niceTicks(lo, hi, n) {
  var span = hi - lo;
  if (!(span > 0)) return [lo];
  var step = Math.pow(10, Math.floor(Math.log10(span / n)));
  var err = span / n / step;
  if (err >= 7.5) step *= 10; else if (err >= 3.5) step *= 5; else if (err >= 1.5) step *= 2;
  var out = [];
  for (var v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(Math.abs(v) < 1e-12 ? 0 : v);
  return out;
}

function fmtTick(v) {
  var a = Math.abs(v);
  if (a >= 100 || v === 0) return v.toFixed(0);
  if (a >= 10) return v.toFixed(0);
  if (a >= 1) return v.toFixed(1);
  return v.toFixed(2);
}

/* a line plot on a canvas: x in data units [x0, x1], series of {x(i), y[i]} */
function Plot(canvas, xlabel, ylabel) {
  this.c = canvas;
  this.xlabel = xlabel || ''; this.ylabel = ylabel || '';
  this.ml = ylabel ? 58 : 44; this.mr = 8; this.mt = 6; this.mb = xlabel ? 30 : 18;
}
Plot.prototype.begin = function (x0, x1, y0, y1) {
  var c = this.c;
  var w = Math.max(50, Math.round(c.clientWidth)), h = Math.max(40, Math.round(c.clientHeight));
  if (c.width !== w) c.width = w;
  if (c.height !== h) c.height = h;
  this.w = w; this.h = h; this.x0 = x0; this.x1 = x1; this.y0 = y0; this.y1 = y1;
  var g = this.g = c.getContext('2d');
  g.clearRect(0, 0, w, h);
  g.fillStyle = '#ffffff'; g.fillRect(0, 0, w, h);
  g.font = '10px sans-serif';
  g.strokeStyle = '#e3e8ee'; g.lineWidth = 1; g.fillStyle = '#5a6673';
  var self = this;
  niceTicks(y0, y1, h > 200 ? 6 : 3).forEach(function (v) {
    var y = Math.round(self.Y(v)) + 0.5;
    g.beginPath(); g.moveTo(self.ml, y); g.lineTo(w - self.mr, y); g.stroke();
    g.textAlign = 'right'; g.textBaseline = 'middle'; g.fillText(fmtTick(v), self.ml - 4, y);
  });
  niceTicks(x0, x1, 6).forEach(function (v) {
    var x = Math.round(self.X(v)) + 0.5;
    g.beginPath(); g.moveTo(x, self.mt); g.lineTo(x, h - self.mb); g.stroke();
    g.textAlign = 'center'; g.textBaseline = 'top'; g.fillText(fmtTick(v), x, h - self.mb + 3);
  });
  g.strokeStyle = '#9aa5b1';
  g.strokeRect(this.ml + 0.5, this.mt + 0.5, w - this.ml - this.mr - 1, h - this.mt - this.mb - 1);
  g.fillStyle = '#3a4652'; g.font = '11px sans-serif';
  if (this.xlabel) {
    g.textAlign = 'center'; g.textBaseline = 'bottom';
    g.fillText(this.xlabel, this.ml + (w - this.ml - this.mr) / 2, h - 1);
  }
  if (this.ylabel) {
    g.save(); g.translate(11, this.mt + (h - this.mt - this.mb) / 2); g.rotate(-Math.PI / 2);
    g.textAlign = 'center'; g.textBaseline = 'middle'; g.fillText(this.ylabel, 0, 0); g.restore();
  }
};
Plot.prototype.X = function (x) { return this.ml + (x - this.x0) / (this.x1 - this.x0) * (this.w - this.ml - this.mr); };
Plot.prototype.Y = function (y) { return this.mt + (this.y1 - y) / (this.y1 - this.y0) * (this.h - this.mt - this.mb); };
Plot.prototype.clip = function () {
  var g = this.g;
  /* inside the border, which stays visible */
  g.save(); g.beginPath(); g.rect(this.ml + 1, this.mt + 1, this.w - this.ml - this.mr - 2, this.h - this.mt - this.mb - 2); g.clip();
};
Plot.prototype.unclip = function () { this.g.restore(); };
Plot.prototype.line = function (xs, ys, i0, i1, colour, dash, width) {
  var g = this.g, started = false;
  g.strokeStyle = colour; g.lineWidth = width || 1.4; g.setLineDash(dash ? [5, 3] : []);
  g.beginPath();
  for (var i = i0; i <= i1; i++) {
    var y = ys[i];
    if (y === null || y === undefined) { started = false; continue; }
    var px = this.X(xs(i)), py = this.Y(y);
    if (started) g.lineTo(px, py); else { g.moveTo(px, py); started = true; }
  }
  g.stroke(); g.setLineDash([]);
};
Plot.prototype.band = function (xs, lo, hi) {
  var g = this.g, n = lo.length, i;
  g.fillStyle = '#d5dbe3';
  g.beginPath();
  for (i = 0; i < n; i++) { if (i) g.lineTo(this.X(xs(i)), this.Y(hi[i])); else g.moveTo(this.X(xs(i)), this.Y(hi[i])); }
  for (i = n - 1; i >= 0; i--) g.lineTo(this.X(xs(i)), this.Y(lo[i]));
  g.closePath(); g.fill();
};
/* the cursor: 2 px wide, pixels left = round(x) - 1 and round(x); returns that left pixel */
Plot.prototype.cursor = function (x) {
  var px = Math.round(this.X(x)) - 1;
  this.g.fillStyle = CURSOR;
  this.g.fillRect(px, this.mt + 1, 2, this.h - this.mt - this.mb - 2);
  return px;
};

function legend(el, items) {
  el.innerHTML = '';
  items.forEach(function (it) {
    var s = document.createElement('span');
    var i = document.createElement('i');
    if (it.band) i.className = 'band';
    else i.style.background = it.dash ? 'repeating-linear-gradient(90deg,' + it.colour + ' 0 5px,transparent 5px 8px)' : it.colour;
    s.appendChild(i);
    s.appendChild(document.createTextNode(it.label));
    el.appendChild(s);
  });
}

function pageRect(el) {
  var r = el.getBoundingClientRect();
  return [Math.round(r.left + window.scrollX), Math.round(r.top + window.scrollY), Math.round(r.width), Math.round(r.height)];
}

function bindPlay(btn, step) {
  var playing = false, last = 0;
  function frame(ts) {
    if (!playing) return;
    var dt = last ? (ts - last) / 1000 : 0;
    last = ts;
    if (step(dt) === false) { stop(); return; }
    requestAnimationFrame(frame);
  }
  function stop() { playing = false; btn.innerHTML = '&#9654; play'; }
  function toggle() {
    playing = !playing;
    btn.innerHTML = playing ? '&#10074;&#10074; pause' : '&#9654; play';
    last = 0;
    if (playing) requestAnimationFrame(frame);
  }
  btn.addEventListener('click', toggle);
  return { toggle: toggle, stop: stop, playing: function () { return playing; } };
}

/* ------------------------------------------------------------------ one run */
function nmsReport(D) {
  var fr = D.frames, S = D.series, T = D.duration_s || (S ? S.t0 + (S.n - 1) * S.h : 0);
  var step = fr ? fr.every_s : (S ? S.h : 0.01);
  var slider = $('slider'), img = $('frame'), state = $('nms-state');
  var t = 0;
  slider.max = String(T); slider.step = String(step);
  if (!fr) { img.hidden = true; $('noframes').hidden = false; }

  /* panels */
  var plots = [];
  if (S) {
    var host = $('plots');
    S.panels.forEach(function (p) {
      var div = document.createElement('div'); div.className = 'panel';
      var tt = document.createElement('div'); tt.className = 'ptitle'; tt.textContent = p.title + ' (' + p.unit + ')';
      var cv = document.createElement('canvas'); cv.id = 'plot-' + p.id;
      var lg = document.createElement('div'); lg.className = 'legend';
      div.appendChild(tt); div.appendChild(cv); div.appendChild(lg); host.appendChild(div);
      var lo = Infinity, hi = -Infinity;
      p.lines.forEach(function (l) { l.v.forEach(function (v) { if (v !== null) { if (v < lo) lo = v; if (v > hi) hi = v; } }); });
      if (p.band) p.band.lo.forEach(function (v, i) { lo = Math.min(lo, v); hi = Math.max(hi, p.band.hi[i]); });
      if (!(hi > lo)) { lo -= 1; hi += 1; }
      var pad = 0.05 * (hi - lo);
      var items = p.lines.map(function (l) { return { label: l.label, colour: l.colour, dash: l.dash }; });
      if (p.band) items.push({ label: p.band.label, band: true });
      items.push({ label: 'cursor', colour: CURSOR });
      legend(lg, items);
      plots.push({ p: p, plot: new Plot(cv, 'time (s)'), lo: lo - pad, hi: hi + pad });
    });
  } else {
    $('plots').innerHTML = '<p class="note">no time series in this report</p>';
  }
  var hs = S && S.heel_strikes && S.heel_strikes.l ? S.heel_strikes.l : [];

  function view() {
    var w = Number($('window').value);
    if (!(w > 0) || w >= T) return [0, T > 0 ? T : 1];
    var a = clamp(t - w / 2, 0, T - w);
    return [a, a + w];
  }

  function draw() {
    var v = view(), cur = null;
    plots.forEach(function (q, qi) {
      var P = q.plot, p = q.p;
      P.begin(v[0], v[1], q.lo, q.hi);
      P.clip();
      if (p.band) {
        /* the human band stretched over each left stride (heel strike to heel strike) */
        for (var k = 0; k + 1 < hs.length; k++) {
          var a = hs[k], b = hs[k + 1];
          if (b < v[0] || a > v[1] || b - a > 3) continue;
          var xs = function (i) { return a + p.band.pct[i] / 100 * (b - a); };
          P.band(xs, p.band.lo, p.band.hi);
          P.line(xs, p.band.mean, 0, p.band.mean.length - 1, '#8795a8', true, 1);
        }
      }
      var i0 = clamp(Math.floor((v[0] - S.t0) / S.h) - 1, 0, S.n - 1);
      var i1 = clamp(Math.ceil((v[1] - S.t0) / S.h) + 1, 0, S.n - 1);
      var tx = function (i) { return S.t0 + i * S.h; };
      p.lines.forEach(function (l) { P.line(tx, l.v, i0, i1, l.colour, l.dash); });
      P.unclip();
      var px = P.cursor(t);
      if (qi === 0) {
        var r = pageRect(P.c);
        /* area: the page x of the plot's left and right edges and the time window they span */
        cur = { panel: p.id, x: r[0] + px, top: r[1] + P.mt + 1, bottom: r[1] + P.h - P.mb - 2,
          area: { x0: r[0] + P.ml, x1: r[0] + P.w - P.mr, v0: v[0], v1: v[1] } };
      }
    });
    return cur;
  }

  function show(tnew, fromSlider) {
    t = clamp(tnew, 0, T);
    if (!fromSlider) slider.value = String(t);
    var k = null, tf = null;
    if (fr) {
      k = frameIndex(fr, t); tf = k * fr.every_s;
      var src = frameSrc(fr, k);
      if (img.getAttribute('src') !== src) img.setAttribute('src', src);
      img.setAttribute('data-frame', String(k));
      $('frameinfo').textContent = 'frame ' + k + ' of ' + fr.n + ' (t = ' + tf.toFixed(3) + ' s; one frame every ' +
        (1000 * fr.every_s).toFixed(3) + ' ms)';
    }
    $('time').textContent = 't = ' + t.toFixed(3) + ' s';
    var cur = draw();
    state.textContent = JSON.stringify({ t: Number(t.toFixed(6)), frame: k, frame_t: tf === null ? null : Number(tf.toFixed(6)),
      frame_src: fr ? frameSrc(fr, k) : null, frame_rect: fr ? pageRect(img) : null, cursor: cur,
      cursor_t: S ? Number(t.toFixed(6)) : null });
    state.setAttribute('data-t', t.toFixed(3));
  }

  slider.addEventListener('input', function () { show(Number(slider.value), true); });
  slider.addEventListener('change', function () { setHash('t=' + t.toFixed(3)); });
  ['window'].forEach(function (id) { $(id).addEventListener('change', function () { show(t); }); });
  window.addEventListener('resize', function () { show(t); });

  var player = bindPlay($('play'), function (dt) {
    var nt = t + dt * Number($('speed').value);
    if (fr) for (var j = 1; j <= 6; j++) preload(frameSrc(fr, frameIndex(fr, nt + j * fr.every_s)));
    if (nt >= T) { show(T); setHash('t=' + T.toFixed(3)); return false; }
    show(nt);
  });

  document.addEventListener('keydown', function (e) {
    if (e.target && (e.target.tagName === 'SELECT' || e.target.tagName === 'BUTTON') && e.key !== ' ') return;
    var big = e.shiftKey || e.key === 'PageUp' || e.key === 'PageDown';
    var d = null;
    if (e.key === 'ArrowRight' || e.key === 'PageUp') d = big ? 1 : step;
    else if (e.key === 'ArrowLeft' || e.key === 'PageDown') d = big ? -1 : -step;
    else if (e.key === 'Home') { show(0); d = 0; }
    else if (e.key === 'End') { show(T); d = 0; }
    else if (e.key === ' ') { player.toggle(); e.preventDefault(); return; }
    if (d === null) return;
    e.preventDefault();
    if (d !== 0) {
      /* step from frame to frame: snap to the frame grid first */
      var base = fr ? frameIndex(fr, t) * fr.every_s : t;
      show(base + d);
    }
    setHash('t=' + t.toFixed(3));
  });
  window.addEventListener('hashchange', function () {
    var h = hashParams();
    if (h.t !== undefined && Math.abs(Number(h.t) - t) > 1e-9) show(Number(h.t));
  });

  var h0 = hashParams();
  /* #window=0 (whole run), 3, 6 or 20 (s): the plots' window */
  if (h0.window !== undefined && $('window').querySelector('option[value="' + Number(h0.window) + '"]')) $('window').value = String(Number(h0.window));
  var t_start = h0.t !== undefined && isFinite(Number(h0.t)) ? Number(h0.t) : 0;
  show(t_start);
  pressKeys(h0.keys);
  var ready = performance.now();
  /* time ten redraws of the plots (a slider move; the frame loads apart) */
  for (var m = 0; m < 10; m++) { draw(); }
  perf(img, Number(((performance.now() - ready) / 10).toFixed(2)), ready);
}

/* #keys=ArrowRight,Shift+ArrowLeft,...: the keys pressed once the page is up
 * (what a test uses to step through frames in a headless browser) */
function pressKeys(list) {
  if (!list) return;
  list.split(',').forEach(function (k) {
    var shift = k.indexOf('Shift+') === 0;
    document.dispatchEvent(new KeyboardEvent('keydown', { key: shift ? k.slice(6) : k, shiftKey: shift, bubbles: true }));
  });
}

/* how long the page took (ms from navigation): its script done, the first
 * frame decoded, and one slider move (step_ms: redraw of frame and plots);
 * in the hidden pre element nms-perf (the load-time figures of docs/USAGE.md "The report page") */
function perf(img, step_ms, ready) {
  var el = document.createElement('pre');
  el.id = 'nms-perf'; el.hidden = true;
  var p = { script_ms: Math.round(ready || performance.now()), frame_ms: null, step_ms: step_ms === undefined ? null : step_ms };
  el.textContent = JSON.stringify(p);
  document.body.appendChild(el);
  if (img && img.getAttribute('src')) {
    var done = function () { p.frame_ms = Math.round(performance.now()); el.textContent = JSON.stringify(p); };
    if (img.complete && img.naturalWidth) done(); else img.addEventListener('load', done);
  }
}

/* ------------------------------------------------------------------ the paper */
function nmsIndex(D) {
  var C = D.configs, slider = $('slider'), state = $('nms-state'), mode = $('mode');
  var T = 0, fstep = 1 / 30;
  C.forEach(function (c) { T = Math.max(T, c.duration_s || 0); if (c.frames) fstep = c.frames.every_s; });
  var x = 0; /* time (s) or phase (%) */
  var plot = new Plot($('cycleplot'), '% of the analysed stride (heel strike to heel strike)', 'ankle power (W/kg)');
  var items = C.filter(function (c) { return c.cycle; }).map(function (c) { return { label: c.name, colour: c.colour }; });
  if (D.band) items.push({ label: 'human (Falisse 2019, mean +- SD)', band: true });
  items.push({ label: 'cursor (gait phase shown)', colour: CURSOR });
  legend($('cyclelegend'), items);
  var lo = Infinity, hi = -Infinity;
  C.forEach(function (c) { if (c.cycle) c.cycle.p.forEach(function (v) { if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }); });
  if (D.band) D.band.lo.forEach(function (v, i) { lo = Math.min(lo, v); hi = Math.max(hi, D.band.hi[i]); });
  if (!(hi > lo)) { lo = -1; hi = 1; }

  function setRange() {
    if (mode.value === 'phase') { slider.max = '100'; slider.step = '0.5'; }
    else { slider.max = String(T); slider.step = String(fstep); }
  }

  /* the time each configuration shows */
  function timeOf(c) {
    if (mode.value === 'phase') {
      if (!c.stride) return null;
      return c.stride.t_start_s + x / 100 * (c.stride.t_end_s - c.stride.t_start_s);
    }
    return x;
  }

  function show(nx, fromSlider) {
    x = clamp(nx, 0, mode.value === 'phase' ? 100 : T);
    if (!fromSlider) slider.value = String(x);
    $('time').textContent = mode.value === 'phase' ? ('phase = ' + x.toFixed(1) + ' % of the analysed stride') : ('t = ' + x.toFixed(3) + ' s');
    var shown = [];
    plot.begin(0, 100, lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo));
    plot.clip();
    if (D.band) {
      var bx = function (i) { return D.band.pct[i]; };
      plot.band(bx, D.band.lo, D.band.hi);
      plot.line(bx, D.band.mean, 0, D.band.mean.length - 1, '#8795a8', true, 1);
    }
    C.forEach(function (c) {
      if (c.cycle) plot.line(function (i) { return c.cycle.pct[i]; }, c.cycle.p, 0, c.cycle.p.length - 1, c.colour, false, 2);
    });
    plot.unclip();
    C.forEach(function (c, i) {
      var img = $('frame' + (i + 1)), info = $('info' + (i + 1));
      var tc = timeOf(c), k = null;
      if (c.frames && tc !== null && tc <= c.duration_s + 1e-9) {
        k = frameIndex(c.frames, tc);
        var src = frameSrc(c.frames, k, c.key + '/');
        if (img.getAttribute('src') !== src) img.setAttribute('src', src);
        img.setAttribute('data-frame', String(k));
        img.style.visibility = 'visible';
      } else {
        img.style.visibility = 'hidden';
      }
      /* a run without frames: no empty 4:3 box, only the line saying why */
      img.style.display = c.frames ? 'block' : 'none';
      var ph = null;
      if (c.stride && tc !== null) {
        ph = 100 * (tc - c.stride.t_start_s) / (c.stride.t_end_s - c.stride.t_start_s);
        if (ph < 0 || ph > 100) ph = null;
      }
      info.textContent = (c.frames ? '' : 'no frames (-D frames=1 records them); ') +
        (tc === null ? 'no analysed stride' : ('t = ' + tc.toFixed(3) + ' s')) +
        (k === null ? (tc !== null && tc > c.duration_s ? ' (after the run ended)' : '') : ', frame ' + k) +
        (ph === null ? '' : ', ' + ph.toFixed(1) + ' % of the analysed stride');
      if (ph !== null && c.cycle) {
        var j = clamp(Math.round(ph / 100 * (c.cycle.p.length - 1)), 0, c.cycle.p.length - 1);
        plot.g.fillStyle = c.colour;
        plot.g.beginPath(); plot.g.arc(plot.X(c.cycle.pct[j]), plot.Y(c.cycle.p[j]), 5, 0, 2 * Math.PI); plot.g.fill();
      }
      shown.push({ key: c.key, t: tc === null ? null : Number(tc.toFixed(6)), frame: k, phase: ph === null ? null : Number(ph.toFixed(3)) });
    });
    if (mode.value === 'phase') plot.cursor(x);
    state.textContent = JSON.stringify({ mode: mode.value, x: Number(x.toFixed(6)), shown: shown });
  }

  function hashNow() { setHash((mode.value === 'phase' ? 'phase=' : 't=') + x.toFixed(mode.value === 'phase' ? 1 : 3)); }
  slider.addEventListener('input', function () { show(Number(slider.value), true); });
  slider.addEventListener('change', hashNow);
  mode.addEventListener('change', function () { setRange(); show(0); hashNow(); });
  window.addEventListener('resize', function () { show(x); });
  var player = bindPlay($('play'), function (dt) {
    var sp = Number($('speed').value);
    if (mode.value === 'phase') {
      show((x + dt * sp * 100 / 1.2) % 100);  /* about one stride's time for 0-100 % */
      return;
    }
    var nx = x + dt * sp;
    C.forEach(function (c) {
      if (c.frames) for (var j = 1; j <= 4; j++) preload(frameSrc(c.frames, frameIndex(c.frames, nx + j * c.frames.every_s), c.key + '/'));
    });
    if (nx >= T) { show(T); hashNow(); return false; }
    show(nx);
  });
  document.addEventListener('keydown', function (e) {
    if (e.target && (e.target.tagName === 'SELECT' || e.target.tagName === 'BUTTON') && e.key !== ' ') return;
    var ph = mode.value === 'phase';
    var small = ph ? 1 : fstep, big = ph ? 10 : 1, d = null;
    if (e.key === 'ArrowRight') d = e.shiftKey ? big : small;
    else if (e.key === 'ArrowLeft') d = e.shiftKey ? -big : -small;
    else if (e.key === ' ') { player.toggle(); e.preventDefault(); return; }
    if (d === null) return;
    e.preventDefault();
    show((ph ? x : Math.round(x / fstep) * fstep) + d);
    hashNow();
  });
  var h = hashParams();
  if (h.phase !== undefined && isFinite(Number(h.phase))) { mode.value = 'phase'; setRange(); show(Number(h.phase)); }
  else { setRange(); show(h.t !== undefined && isFinite(Number(h.t)) ? Number(h.t) : 0); }
  perf($('frame1'));
}
