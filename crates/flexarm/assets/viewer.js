// flexarm viewer: draws the arm of a run in 3-D on a canvas (perspective projection of
// the links' centre lines as tubes, the twist stripe, the joint-2 housing and the
// payload box) and the run's time plots with a cursor that follows the animation.
// Data: the JSON in each .flexarm-viewer's script.flexarm-data (see viewer/mod.rs).
// URL hash parameters (for links and tests): t (s), paused (1), exag (factor),
// speed, az and el (deg).
"use strict";
(function () {
  var errors = [];
  function noteError(msg) {
    errors.push(String(msg));
    document.documentElement.setAttribute("data-errors", String(errors.length));
    document.documentElement.setAttribute("data-error-text", errors.join(" | "));
  }
  window.addEventListener("error", function (e) { noteError(e.message); });
  var consoleError = console.error;
  console.error = function () { noteError(Array.prototype.join.call(arguments, " ")); consoleError.apply(console, arguments); };

  var COLORS = ["#005ac8", "#dc3220", "#00963c", "#963cb4", "#e68c00", "#00a0aa"];
  var LINK = ["#0066cc", "#cc3300"];

  function hashParams() {
    var p = {};
    location.hash.replace(/^#/, "").split("&").forEach(function (kv) {
      var i = kv.indexOf("=");
      if (i > 0) p[decodeURIComponent(kv.slice(0, i))] = decodeURIComponent(kv.slice(i + 1));
    });
    return p;
  }
  function el(tag, attrs, parent) {
    var e = document.createElement(tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function add(a, s, b) { return [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function unit(a) { var n = Math.sqrt(dot(a, a)); return [a[0] / n, a[1] / n, a[2] / n]; }
  function niceStep(span, n) {
    var raw = span / n, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
  }
  function fmt(v, step) {
    var d = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    var s = v.toFixed(Math.min(d, 6));
    return s === "-0" ? "0" : s;
  }

  // One frame's geometry at exaggeration x (positions in m).
  function frameGeometry(D, k, x) {
    var f = D.frames[k], n = D.nodes, links = [], o = 0;
    for (var i = 0; i < 2; i++) {
      var org = f.slice(o, o + 3), g = f.slice(o + 3, o + 6), xa = f.slice(o + 6, o + 9), za = f.slice(o + 9, o + 12);
      o += 12;
      var pts = [], ghost = [], stripe = [];
      for (var j = 0; j < n; j++) {
        var y = D.lengths[i] * j / (n - 1), r = add(org, y, g);
        var e = [f[o + 3 * j] * 1e-6, f[o + 3 * j + 1] * 1e-6, f[o + 3 * j + 2] * 1e-6];
        var tw = x * f[o + 3 * n + j] * 1e-6;
        var p = add(r, x, e);
        ghost.push(r); pts.push(p);
        stripe.push(add(add([0, 0, 0], Math.cos(tw), xa), -Math.sin(tw), za));
      }
      o += 4 * n;
      links.push({ pts: pts, ghost: ghost, stripe: stripe });
    }
    var pr = f.slice(o, o + 3), pe = f.slice(o + 3, o + 6).map(function (v) { return v * 1e-6; });
    var axes = [f.slice(o + 6, o + 9), f.slice(o + 9, o + 12), f.slice(o + 12, o + 15)];
    return { links: links, payload: add(pr, x, pe), axes: axes };
  }

  function Viewer(root) {
    var D = JSON.parse(root.querySelector("script.flexarm-data").textContent);
    var H = hashParams();
    var S = {
      k: 0, playing: !(H.paused === "1" || H.t !== undefined), speed: +(H.speed || 1),
      x: +(H.exag || D.exaggeration), az: +(H.az || -24), el: +(H.el || 27), zoom: 1, drawn: 0
    };
    var nf = D.frames.length;
    var left = el("div", { "class": "fv-left" }, root);
    var arm = el("canvas", { "class": "fv-arm", width: 640, height: 480 }, left);
    var ctl = el("div", { "class": "fv-controls" }, left);
    var play = el("button", { type: "button", "class": "fv-play" }, ctl);
    var slider = el("input", { type: "range", "class": "fv-time", min: 0, max: nf - 1, step: 1, value: 0 }, ctl);
    var ctl2 = el("div", { "class": "fv-controls" }, left);
    el("label", {}, ctl2).textContent = "speed";
    var speed = el("select", { "class": "fv-speed" }, ctl2);
    [0.1, 0.25, 0.5, 1, 2].forEach(function (v) {
      var op = el("option", { value: v }, speed); op.textContent = v + "x";
      if (v === S.speed) op.selected = true;
    });
    el("label", {}, ctl2).textContent = "exaggeration";
    var maxExp = Math.log10(Math.max(10, D.exaggeration * 10));
    var exag = el("input", { type: "range", "class": "fv-exag", min: 0, max: maxExp, step: 0.01, value: Math.log10(Math.max(1, S.x)) }, ctl2);
    var exagText = el("span", {}, ctl2);
    var info = el("div", { "class": "fv-info" }, left);
    var plots = el("canvas", { "class": "fv-plots", width: 560, height: 640 }, root);

    // Camera target and size: the bounds of every drawn point at the default exaggeration.
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (var k = 0; k < nf; k += Math.max(1, Math.floor(nf / 50))) {
      var G = frameGeometry(D, k, D.exaggeration);
      G.links.forEach(function (l) { l.pts.forEach(function (p) { for (var j = 0; j < 3; j++) { lo[j] = Math.min(lo[j], p[j]); hi[j] = Math.max(hi[j], p[j]); } }); });
    }
    for (var j = 0; j < 3; j++) { lo[j] = Math.min(lo[j], 0); hi[j] = Math.max(hi[j], 0); }
    var target = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
    var radius = Math.max(0.1, Math.sqrt(dot(add(hi, -1, lo), add(hi, -1, lo))));

    function camera() {
      var a = S.az * Math.PI / 180, e = S.el * Math.PI / 180;
      var back = [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)];
      var dist = 2.5 * radius / S.zoom;
      var eye = add(target, dist, back), fwd = [-back[0], -back[1], -back[2]];
      var right = unit(cross(fwd, [0, 0, 1])), up = cross(right, fwd);
      var f = 2.7 * Math.min(arm.width, arm.height);
      return {
        eye: eye, dist: dist,
        p: function (q) {
          var d = add(q, -1, eye), z = Math.max(1e-6, dot(d, fwd));
          return [arm.width / 2 + f * dot(d, right) / z, arm.height / 2 - f * dot(d, up) / z, z];
        },
        ppm: f / dist
      };
    }

    function drawArm() {
      var c = arm.getContext("2d"), cam = camera(), G = frameGeometry(D, S.k, S.x);
      c.fillStyle = "#fff"; c.fillRect(0, 0, arm.width, arm.height);
      c.lineCap = "round"; c.lineJoin = "round";
      // Floor grid under the arm (z at the lowest point), for orientation.
      var zf = lo[2] - 0.1 * radius, n = 6, s = radius / 3;
      c.strokeStyle = "#eee"; c.lineWidth = 1;
      for (var i = -n; i <= n; i++) {
        line(c, cam, [[target[0] + i * s / 2, target[1] - n * s / 2, zf], [target[0] + i * s / 2, target[1] + n * s / 2, zf]]);
        line(c, cam, [[target[0] - n * s / 2, target[1] + i * s / 2, zf], [target[0] + n * s / 2, target[1] + i * s / 2, zf]]);
      }
      c.strokeStyle = "#ddd"; c.lineWidth = 7;
      G.links.forEach(function (l) { line(c, cam, l.ghost); });
      var base = cam.p([0, 0, 0]);
      c.fillStyle = "#999"; c.beginPath(); c.moveTo(base[0], base[1]);
      c.lineTo(base[0] - 16, base[1] + 34); c.lineTo(base[0] + 16, base[1] + 34); c.fill();
      var width = [0.022, 0.018].map(function (w) { return w * radius; });
      G.links.forEach(function (l, i) {
        c.strokeStyle = LINK[i]; c.lineWidth = Math.max(2, width[i] * cam.ppm);
        line(c, cam, l.pts);
        var st = l.pts.map(function (p, j) { return add(p, 0.3 * width[i], l.stripe[j]); });
        c.strokeStyle = "#ffff99"; c.lineWidth = 2; line(c, cam, st);
        var j0 = cam.p(l.pts[0]);
        c.fillStyle = "#666"; c.beginPath(); c.arc(j0[0], j0[1], i === 0 ? 10 : 12, 0, 2 * Math.PI); c.fill();
      });
      var tip = G.links[1].pts[G.links[1].pts.length - 1];
      c.strokeStyle = "#666"; c.lineWidth = 3; line(c, cam, [tip, G.payload]);
      var faces = [], h = D.half, a = G.axes;
      for (var jj = 0; jj < 3; jj++) for (var sg = -1; sg <= 1; sg += 2) {
        var nrm = a[jj].map(function (v) { return sg * v; }), fc = add(G.payload, sg * h[jj], a[jj]);
        if (dot(nrm, add(cam.eye, -1, fc)) <= 0) continue;
        var u = (jj + 1) % 3, w = (jj + 2) % 3, quad = [];
        [[-1, -1], [1, -1], [1, 1], [-1, 1]].forEach(function (q) { quad.push(add(add(fc, q[0] * h[u], a[u]), q[1] * h[w], a[w])); });
        faces.push({ d: cam.p(fc)[2], j: jj, quad: quad });
      }
      faces.sort(function (p, q) { return q.d - p.d; });
      faces.forEach(function (fa) {
        c.fillStyle = ["#009933", "#006633", "#33cc66"][fa.j]; c.strokeStyle = "#003300"; c.lineWidth = 1;
        c.beginPath();
        fa.quad.forEach(function (q, i) { var p = cam.p(q); if (i) c.lineTo(p[0], p[1]); else c.moveTo(p[0], p[1]); });
        c.closePath(); c.fill(); c.stroke();
      });
      c.fillStyle = "#000"; c.font = "bold 17px sans-serif";
      c.fillText("t = " + D.t[S.k].toFixed(3) + " s", 12, 24);
      c.font = "15px sans-serif";
      c.fillText("elastic deflections drawn x" + (+S.x.toPrecision(3)), 12, 46);
      c.fillText("end-effector deviation " + (D.ee_dev_um[S.k] / 1000).toFixed(3) + " mm", 12, 66);
      c.fillText(D.title, 12, arm.height - 30);
      c.fillText("grey: rigid arm; yellow stripe: twist; drag: orbit, wheel: zoom", 12, arm.height - 10);
    }
    function line(c, cam, pts) {
      c.beginPath();
      pts.forEach(function (q, i) { var p = cam.p(q); if (i) c.lineTo(p[0], p[1]); else c.moveTo(p[0], p[1]); });
      c.stroke();
    }

    // Plot layout: one panel per D.panels entry, stacked.
    var PL = { left: 70, right: 12, top: 10, gap: 42, bottom: 34 };
    function panelBox(i) {
      var n = D.panels.length, h = (plots.height - PL.top - PL.bottom - (n - 1) * PL.gap) / n;
      return { x: PL.left, y: PL.top + i * (h + PL.gap) + 16, w: plots.width - PL.left - PL.right, h: h - 16 };
    }
    var t0 = D.plot_t[0], t1 = D.plot_t[D.plot_t.length - 1];
    function tx(t) { var b = panelBox(0); return b.x + b.w * (t - t0) / Math.max(1e-12, t1 - t0); }
    var ranges = D.panels.map(function (_, i) {
      var a = Infinity, b = -Infinity;
      D.series.forEach(function (s) { if (s.panel === i) s.y.forEach(function (v) { if (v !== null) { a = Math.min(a, v); b = Math.max(b, v); } }); });
      if (!(b > a)) { a -= 1; b += 1; }
      var pad = 0.06 * (b - a);
      return [a - pad, b + pad];
    });
    var plotImage = null;
    function drawPlotsBase() {
      var c = plots.getContext("2d");
      c.fillStyle = "#fff"; c.fillRect(0, 0, plots.width, plots.height);
      D.panels.forEach(function (title, i) {
        var b = panelBox(i), r = ranges[i];
        function ty(v) { return b.y + b.h * (r[1] - v) / (r[1] - r[0]); }
        c.strokeStyle = "#999"; c.lineWidth = 1; c.strokeRect(b.x, b.y, b.w, b.h);
        c.fillStyle = "#000"; c.font = "bold 13px sans-serif"; c.fillText(title, b.x, b.y - 5);
        c.font = "11px sans-serif"; c.textAlign = "right";
        var st = niceStep(r[1] - r[0], 4);
        for (var v = Math.ceil(r[0] / st) * st; v <= r[1]; v += st) {
          var y = ty(v);
          c.strokeStyle = "#eee"; c.beginPath(); c.moveTo(b.x, y); c.lineTo(b.x + b.w, y); c.stroke();
          c.fillText(fmt(v, st), b.x - 4, y + 4);
        }
        c.textAlign = "center";
        var ts = niceStep(t1 - t0, 8);
        for (var t = Math.ceil(t0 / ts) * ts; t <= t1 + 1e-9; t += ts) c.fillText(fmt(t, ts), tx(t), b.y + b.h + 13);
        c.textAlign = "left";
        c.font = "bold 13px sans-serif";
        var lx = b.x + c.measureText(title).width + 24;
        c.font = "11px sans-serif";
        D.series.forEach(function (s) {
          if (s.panel !== i) return;
          c.strokeStyle = COLORS[s.color % COLORS.length]; c.lineWidth = 1.5;
          c.setLineDash(s.dashed ? [8, 5] : []);
          c.beginPath();
          var on = false;
          s.y.forEach(function (v, j) {
            if (v === null) { on = false; return; }
            if (on) c.lineTo(tx(D.plot_t[j]), ty(v)); else c.moveTo(tx(D.plot_t[j]), ty(v));
            on = true;
          });
          c.stroke();
          c.beginPath(); c.moveTo(lx, b.y - 9); c.lineTo(lx + 18, b.y - 9); c.stroke();
          c.setLineDash([]);
          c.fillStyle = "#000"; c.fillText(s.label, lx + 22, b.y - 5);
          lx += 30 + c.measureText(s.label).width;
        });
      });
      var last = panelBox(D.panels.length - 1);
      c.textAlign = "center"; c.font = "12px sans-serif";
      c.fillText("time t (s)", last.x + last.w / 2, plots.height - 4);
      c.textAlign = "left";
      plotImage = c.getImageData(0, 0, plots.width, plots.height);
    }
    function drawCursor() {
      var c = plots.getContext("2d");
      c.putImageData(plotImage, 0, 0);
      var x = tx(D.t[S.k]);
      c.strokeStyle = "#000"; c.lineWidth = 1.5;
      D.panels.forEach(function (_, i) { var b = panelBox(i); c.beginPath(); c.moveTo(x, b.y); c.lineTo(x, b.y + b.h); c.stroke(); });
      root.setAttribute("data-cursor-x", x.toFixed(1));
    }

    function render() {
      drawArm(); drawCursor();
      slider.value = S.k;
      play.textContent = S.playing ? "pause" : "play";
      exagText.textContent = "x" + (+S.x.toPrecision(3));
      info.textContent = "frame " + (S.k + 1) + " of " + nf + ", " + D.fps.toFixed(1) + " frames per simulated second";
      S.drawn += 1;
      root.setAttribute("data-frames-drawn", String(S.drawn));
      root.setAttribute("data-frame", String(S.k));
      root.setAttribute("data-time", D.t[S.k].toFixed(4));
      document.documentElement.setAttribute("data-viewer-ready", "1");
    }
    function seekTime(t) {
      S.k = Math.max(0, Math.min(nf - 1, Math.round((t - D.t[0]) * D.fps)));
      simTime = D.t[S.k];
    }
    var simTime = D.t[0], lastWall = null;
    if (H.t !== undefined) seekTime(+H.t);
    function tick(now) {
      if (S.playing) {
        if (lastWall !== null) {
          simTime += (now - lastWall) / 1000 * S.speed;
          if (simTime > D.t[nf - 1]) simTime = D.t[0];
          S.k = Math.max(0, Math.min(nf - 1, Math.round((simTime - D.t[0]) * D.fps)));
          render();
        }
        lastWall = now;
      } else lastWall = null;
      requestAnimationFrame(tick);
    }
    play.addEventListener("click", function () { S.playing = !S.playing; render(); });
    slider.addEventListener("input", function () { S.k = +slider.value; simTime = D.t[S.k]; render(); });
    speed.addEventListener("change", function () { S.speed = +speed.value; });
    exag.addEventListener("input", function () { S.x = Math.pow(10, +exag.value); render(); });
    plots.addEventListener("click", function (e) {
      var r = plots.getBoundingClientRect();
      var x = (e.clientX - r.left) * plots.width / r.width, b = panelBox(0);
      seekTime(t0 + (x - b.x) / b.w * (t1 - t0)); render();
    });
    var drag = null;
    arm.addEventListener("mousedown", function (e) { drag = [e.clientX, e.clientY, S.az, S.el]; });
    window.addEventListener("mouseup", function () { drag = null; });
    window.addEventListener("mousemove", function (e) {
      if (!drag) return;
      S.az = drag[2] - (e.clientX - drag[0]) * 0.4;
      S.el = Math.max(-85, Math.min(85, drag[3] + (e.clientY - drag[1]) * 0.4));
      render();
    });
    arm.addEventListener("wheel", function (e) {
      e.preventDefault();
      S.zoom = Math.max(0.3, Math.min(8, S.zoom * Math.exp(-e.deltaY * 0.001)));
      render();
    }, { passive: false });
    drawPlotsBase();
    render();
    requestAnimationFrame(tick);
  }

  function start() {
    var roots = document.querySelectorAll(".flexarm-viewer");
    for (var i = 0; i < roots.length; i++) {
      try { Viewer(roots[i]); } catch (e) { noteError(e && e.stack ? e.stack : e); }
    }
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
