/* cditm scene renderer: draws a "cditm-scene" (cditm.viz.scene.Scene.to_json) on a canvas.
 *
 * Shared by the self-contained animation player (animation.html) and the explorer
 * (explore.html). Plain JavaScript, no libraries, no network. Geometry is computed in Python;
 * this file only places the ship-fixed points with each frame's rotation A and origin O
 * (p = A b + O), projects them with an orthographic camera and paints them back to front.
 */
(function (global) {
  "use strict";

  var STYLE = {
    pedestal: ["#464650", 5.0], jib: ["#284678", 4.5], knuckle: ["#c8781e", 3.5],
    bracket: ["#6e6e6e", 2.5], hoist: ["#3c3c3c", 1.6], tagline: ["#000000", 2.6]
  };
  var COLOURS = {
    background: "#fafaf7", water: "#d6e6f2", waterEdge: "#78a0c8", grid: "#bed4e6",
    deck: "#cdbea0", hull: "#96969e", edge: "#786446", text: "#1e1e1e", slack: "#969696",
    payload: "#961e28", trail: "#e19696", grip: "#282828", label: "#505050"
  };

  function basis(az, el) {
    var a = az * Math.PI / 180, e = el * Math.PI / 180;
    return [
      [-Math.sin(a), Math.cos(a), 0],
      [-Math.sin(e) * Math.cos(a), -Math.sin(e) * Math.sin(a), Math.cos(e)],
      [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)]
    ];
  }

  /* An array packed by cditm.viz.scene.packed: rows (subarray views) of a Float32Array, or the
     flat array itself for one dimension. Anything else is returned as it is. */
  function unpack(x) {
    if (!x || typeof x !== "object" || typeof x.f32 !== "string") { return x; }
    var bytes = atob(x.f32), buf = new ArrayBuffer(bytes.length), u8 = new Uint8Array(buf);
    for (var i = 0; i < bytes.length; i++) { u8[i] = bytes.charCodeAt(i); }
    var flat = new Float32Array(buf);
    if (x.shape.length < 2) { return flat; }
    var width = flat.length / x.shape[0], rows = [];
    for (var k = 0; k < x.shape[0]; k++) { rows.push(flat.subarray(k * width, (k + 1) * width)); }
    return rows;
  }

  function unpackScene(scene) {
    ["t", "A", "O", "moving", "T", "theta"].forEach(function (key) { scene[key] = unpack(scene[key]); });
    return scene;
  }

  function dot(r, p) { return r[0] * p[0] + r[1] * p[1] + r[2] * p[2]; }

  function tensionColour(scene, value) {
    var lo = scene.tension_range[0], hi = scene.tension_range[1], pal = scene.palette;
    var x = hi <= lo ? 0 : Math.min(Math.max((value - lo) / (hi - lo), 0), 1);
    return pal[Math.min(Math.floor(x * pal.length), pal.length - 1)];
  }

  function SceneView(canvas, options) {
    this.canvas = canvas;
    this.options = options || {};
    this.scene = null;
    this.frame = 0;
    this.az = -55;
    this.el = 22;
    this.viewName = "iso";
  }

  /* Every point of every frame, inertial: Float64Array [frame][point][xyz]. */
  SceneView.prototype.setScene = function (scene) {
    this.scene = unpackScene(scene);
    var n = scene.t.length, body = scene.body, m = body.length;
    var r = scene.moving.length ? scene.moving[0].length / 3 : 0;
    this.nPoints = m + r;
    var pts = new Float64Array(n * this.nPoints * 3);
    for (var k = 0; k < n; k++) {
      var A = scene.A[k], O = scene.O[k], base = k * this.nPoints * 3;
      for (var j = 0; j < m; j++) {
        var b = body[j], q = base + j * 3;
        pts[q] = A[0] * b[0] + A[1] * b[1] + A[2] * b[2] + O[0];
        pts[q + 1] = A[3] * b[0] + A[4] * b[1] + A[5] * b[2] + O[1];
        pts[q + 2] = A[6] * b[0] + A[7] * b[1] + A[8] * b[2] + O[2];
      }
      var mv = scene.moving[k];
      for (j = 0; j < r; j++) {
        q = base + (m + j) * 3;
        pts[q] = mv[3 * j]; pts[q + 1] = mv[3 * j + 1]; pts[q + 2] = mv[3 * j + 2];
      }
    }
    this.pts = pts;
    this.index = {};
    for (j = 0; j < scene.names.length; j++) { this.index[scene.names[j]] = j; }
    var dt = n > 1 ? (scene.t[n - 1] - scene.t[0]) / (n - 1) : 1;
    this.trailN = Math.max(0, Math.round((this.options.trail_s || scene.trail_s || 2) / dt));
    if (this.frame >= n) { this.frame = 0; }
    this.fit();
  };

  SceneView.prototype.setView = function (name) {
    var v = (this.scene && this.scene.views[name]) || [-55, 22];
    this.viewName = name;
    this.az = v[0];
    this.el = v[1];
    this.fit();
  };

  SceneView.prototype.setAngles = function (az, el) {
    this.az = az;
    this.el = Math.max(-89, Math.min(89, el));
    this.viewName = "custom";
    this.fit(true);
  };

  /* Point j of frame k, inertial [x, y, z]. */
  SceneView.prototype.pointAt = function (k, j) {
    var q = (k * this.nPoints + j) * 3;
    return [this.pts[q], this.pts[q + 1], this.pts[q + 2]];
  };

  SceneView.prototype.fit = function (keepScale) {
    if (!this.scene) { return; }
    this.B = basis(this.az, this.el);
    var B = this.B, pts = this.pts, lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    for (var q = 0; q < pts.length; q += 3) {
      var p = [pts[q], pts[q + 1], pts[q + 2]];
      var x = dot(B[0], p), y = dot(B[1], p);
      if (x < lo[0]) { lo[0] = x; } if (x > hi[0]) { hi[0] = x; }
      if (y < lo[1]) { lo[1] = y; } if (y > hi[1]) { hi[1] = y; }
    }
    var w = this.canvas.clientWidth || this.canvas.width;
    var h = this.canvas.clientHeight || this.canvas.height;
    var top = 56, bottom = 46, side = 24;
    var sx = Math.max(hi[0] - lo[0], 1e-6), sy = Math.max(hi[1] - lo[1], 1e-6);
    var scale = Math.min((w - 2 * side) / sx, (h - top - bottom) / sy);
    if (keepScale && this.fitScale) { scale = this.fitScale; }
    this.fitScale = scale;
    this.view = { scale: scale, cx: (lo[0] + hi[0]) / 2, cy: (lo[1] + hi[1]) / 2,
                  ox: w / 2, oy: top + (h - top - bottom) / 2, w: w, h: h };
  };

  SceneView.prototype.screen = function (p) {
    var v = this.view, B = this.B;
    return [v.ox + (dot(B[0], p) - v.cx) * v.scale, v.oy - (dot(B[1], p) - v.cy) * v.scale,
            dot(B[2], p)];
  };

  SceneView.prototype.resize = function () {
    var c = this.canvas, ratio = global.devicePixelRatio || 1;
    var w = c.clientWidth || c.width, h = c.clientHeight || c.height;
    c.width = Math.round(w * ratio);
    c.height = Math.round(h * ratio);
    this.ratio = ratio;
    this.fit(false);
  };

  SceneView.prototype.drawSea = function (ctx) {
    var s = this.scene, v = this.view, self = this;
    var water = s.water.map(function (p) { return self.screen(p); });
    ctx.fillStyle = COLOURS.water;
    if (Math.abs(this.el) < 5) {
      var y = (water[0][1] + water[1][1] + water[2][1] + water[3][1]) / 4;
      ctx.fillRect(0, y, v.w, v.h - y);
      ctx.strokeStyle = COLOURS.waterEdge;
      ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(0, y); ctx.lineTo(v.w, y); ctx.stroke();
      return;
    }
    ctx.beginPath();
    water.forEach(function (p, i) { if (i) { ctx.lineTo(p[0], p[1]); } else { ctx.moveTo(p[0], p[1]); } });
    ctx.closePath();
    ctx.fill();
    var lo = s.water[0], hi = s.water[2];
    var span = (hi[0] - lo[0]) / 12, e = Math.pow(10, Math.floor(Math.log10(span)));
    var step = [1, 2, 5, 10].map(function (m) { return m * e; }).find(function (x) { return x >= span; });
    ctx.strokeStyle = COLOURS.grid;
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (var axis = 0; axis < 2; axis++) {
      for (var c = Math.ceil(lo[axis] / step) * step; c < hi[axis]; c += step) {
        var a = lo.slice(), b = hi.slice();
        a[axis] = c; b[axis] = c;
        var pa = this.screen(a), pb = this.screen(b);
        ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]);
      }
    }
    ctx.stroke();
  };

  SceneView.prototype.draw = function (k) {
    var s = this.scene;
    if (!s) { return; }
    var n = s.t.length;
    k = Math.max(0, Math.min(n - 1, k | 0));
    this.frame = k;
    var ctx = this.canvas.getContext("2d"), ratio = this.ratio || 1, self = this;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    ctx.fillStyle = COLOURS.background;
    ctx.fillRect(0, 0, this.view.w, this.view.h);
    this.drawSea(ctx);
    var xy = [];
    for (var j = 0; j < this.nPoints; j++) { xy.push(this.screen(this.pointAt(k, j))); }
    var toward = this.B[2];
    s.faces.forEach(function (face) {
      var f = face[0];
      var p0 = self.pointAt(k, f[0]), p1 = self.pointAt(k, f[1]), p2 = self.pointAt(k, f[2]);
      var u = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
      var w = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
      var nrm = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
      if (dot(toward, nrm) <= 1e-12) { return; }
      ctx.beginPath();
      f.forEach(function (j, i) { if (i) { ctx.lineTo(xy[j][0], xy[j][1]); } else { ctx.moveTo(xy[j][0], xy[j][1]); } });
      ctx.closePath();
      ctx.fillStyle = face[1] === "deck" ? COLOURS.deck : COLOURS.hull;
      ctx.fill();
      ctx.strokeStyle = COLOURS.edge;
      ctx.lineWidth = 1;
      ctx.stroke();
    });
    var P = this.index.P;
    var j0 = Math.max(0, k - this.trailN);
    if (k > j0) {
      ctx.strokeStyle = COLOURS.trail;
      ctx.lineWidth = 2;
      ctx.beginPath();
      for (j = j0; j <= k; j++) {
        var pt = this.screen(this.pointAt(j, P));
        if (j === j0) { ctx.moveTo(pt[0], pt[1]); } else { ctx.lineTo(pt[0], pt[1]); }
      }
      ctx.stroke();
    }
    var segs = s.segments.slice().sort(function (a, b) {
      return (xy[a[0]][2] + xy[a[1]][2]) - (xy[b[0]][2] + xy[b[1]][2]);
    });
    ctx.lineCap = "round";
    segs.forEach(function (seg) {
      var a = xy[seg[0]], b = xy[seg[1]], st = STYLE[seg[2]], colour = st[0];
      ctx.setLineDash([]);
      if (seg[2] === "tagline") {
        var T = s.T[k][seg[3]];
        if (T <= s.slack_N) {
          ctx.setLineDash([8, 8]);
          colour = COLOURS.slack;
          ctx.fillStyle = "#787878";
          ctx.font = "11px sans-serif";
          ctx.fillText(s.taglines[seg[3]] + " slack", (a[0] + b[0]) / 2 + 6, (a[1] + b[1]) / 2);
        } else {
          colour = tensionColour(s, T);
        }
      }
      ctx.strokeStyle = colour;
      ctx.lineWidth = st[1];
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    });
    ctx.setLineDash([]);
    var grips = {};
    s.grips.forEach(function (g) { if (g !== P) { grips[g] = true; } });
    Object.keys(grips).forEach(function (g) {
      ctx.fillStyle = COLOURS.grip;
      ctx.fillRect(xy[g][0] - 4, xy[g][1] - 4, 8, 8);
    });
    ctx.beginPath();
    ctx.arc(xy[P][0], xy[P][1], 9, 0, 2 * Math.PI);
    ctx.fillStyle = COLOURS.payload;
    ctx.fill();
    ctx.font = "11px sans-serif";
    ctx.fillStyle = COLOURS.label;
    var labels = ["D", "P"].concat(s.anchors.map(function (a) { return s.names[a]; }));
    labels.filter(function (x, i) { return labels.indexOf(x) === i; }).forEach(function (name) {
      var p = xy[self.index[name]];
      ctx.fillText(name, p[0] + 8, p[1] - 6);
    });
    this.drawOverlay(ctx, k);
  };

  SceneView.prototype.drawOverlay = function (ctx, k) {
    var s = this.scene, v = this.view, th = s.theta[k];
    ctx.fillStyle = COLOURS.text;
    ctx.font = "11px sans-serif";
    var title = s.title || "";
    while (title && ctx.measureText(title).width > v.w - 190) { title = title.slice(0, -2) + "…"; }
    ctx.fillText(title, 10, 16);
    ctx.font = "14px sans-serif";
    var line = "t = " + s.t[k].toFixed(2) + " s    roll theta1y = " + fmt(th[1]) +
      " deg    pitch theta1x = " + fmt(th[0]) + " deg";
    if (th[2]) { line += "    yaw " + fmt(th[2]) + " deg"; }
    ctx.fillText(line, 10, 38);
    ctx.font = "11px sans-serif";
    ctx.fillStyle = "#5a5a5a";
    ctx.fillText("frame " + (k + 1) + "/" + s.t.length + "  view " + this.viewName, v.w - 170, 16);
    if (!s.segments.some(function (g) { return g[2] === "tagline"; })) { return; }
    var x0 = 12, y0 = v.h - 30, bw = 180, bh = 10, pal = s.palette;
    for (var j = 0; j < pal.length; j++) {
      ctx.fillStyle = pal[j];
      ctx.fillRect(x0 + j * bw / pal.length, y0, bw / pal.length + 0.5, bh);
    }
    ctx.fillStyle = COLOURS.text;
    ctx.fillText(s.tension_range[0].toFixed(0) + " N", x0, y0 + bh + 12);
    ctx.fillText(s.tension_range[1].toFixed(0) + " N", x0 + bw - 40, y0 + bh + 12);
    ctx.fillText("tagline tension (dashed grey: slack)", x0 + bw + 10, y0 + 9);
  };

  function fmt(x) { return (x >= 0 ? "+" : "") + x.toFixed(2); }

  /* Drag to orbit the camera. */
  SceneView.prototype.enableOrbit = function (onChange) {
    var self = this, start = null;
    this.canvas.addEventListener("pointerdown", function (e) {
      start = [e.clientX, e.clientY, self.az, self.el];
      self.canvas.setPointerCapture(e.pointerId);
    });
    this.canvas.addEventListener("pointermove", function (e) {
      if (!start) { return; }
      self.setAngles(start[2] - (e.clientX - start[0]) * 0.4, start[3] + (e.clientY - start[1]) * 0.4);
      self.draw(self.frame);
      if (onChange) { onChange(); }
    });
    this.canvas.addEventListener("pointerup", function () { start = null; });
  };

  global.CditmScene = { SceneView: SceneView, basis: basis, tensionColour: tensionColour,
                        unpack: unpack };
})(window);
