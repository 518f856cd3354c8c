/* cditm animation player: plays the scene embedded in the page (script#scene-data). */
(function () {
  "use strict";
  var scene = JSON.parse(document.getElementById("scene-data").textContent);
  var canvas = document.getElementById("view");
  var view = new CditmScene.SceneView(canvas, { trail_s: scene.trail_s });
  view.setScene(scene);
  view.setView(scene.view || "iso");
  view.resize();
  view.enableOrbit();
  var n = scene.t.length, fps = scene.fps || 20;
  var counter = document.getElementById("frame-counter");
  var scrub = document.getElementById("scrub");
  var play = document.getElementById("play");
  var rate = document.getElementById("rate");
  scrub.max = String(n - 1);
  var playing = true, origin = null, startFrame = 0;

  function show(k) {
    view.draw(k);
    counter.textContent = "frame " + (k + 1) + " / " + n + "   t = " + scene.t[k].toFixed(2) + " s";
    counter.dataset.frame = String(k);
    scrub.value = String(k);
  }

  function tick(now) {
    if (playing) {
      if (origin === null) { origin = now; startFrame = view.frame; }
      var k = startFrame + Math.floor((now - origin) / 1000 * fps * Number(rate.value));
      show(((k % n) + n) % n);
    }
    window.requestAnimationFrame(tick);
  }

  play.addEventListener("click", function () {
    playing = !playing;
    origin = null;
    play.textContent = playing ? "pause" : "play";
  });
  scrub.addEventListener("input", function () {
    playing = false;
    play.textContent = "play";
    show(Number(scrub.value));
  });
  rate.addEventListener("change", function () { origin = null; });
  Array.prototype.forEach.call(document.querySelectorAll("[data-view]"), function (b) {
    b.addEventListener("click", function () { view.setView(b.dataset.view); show(view.frame); });
  });
  window.addEventListener("resize", function () { view.resize(); show(view.frame); });
  window.cditmPlayer = { view: view, show: show, scene: scene };
  show(0);
  window.requestAnimationFrame(tick);
})();
