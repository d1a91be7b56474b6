// The walker on the canvas: a core Simulation stepped in real time or faster, drawn as a
// stick figure with a trail, the readouts under it.
"use strict";
scriptLoaded("view");

function resetWalker() {
  const seed = ($("perturb").checked ? (Date.now() % 100000) : 0) >>> 0;
  try {
    page.walker = new wasm_bindgen.Walker(new Float64Array(page.settings.theta), modelJson(), seed, $("perturb").checked);
  } catch (e) { showError(String(e.message || e)); return; }
  page.trail = [];
  page.owed = 0;
  updateReadouts();
  draw();
}

function stepWalker(n) {
  if (page.walker.fallen()) return;
  try { page.walker.step(n); } catch (e) { showError(String(e.message || e)); setPlaying(false); return; }
  const t = page.walker.time();
  if (page.trail.length === 0 || t - page.trail[page.trail.length - 1].t >= 0.1 - 1e-9) {
    page.trail.push({ t, joints: Array.from(page.walker.joints()) });
    if (page.trail.length > 40) page.trail.shift();
  }
}

function updateReadouts() {
  $("time").textContent = page.walker.time().toFixed(2);
  $("distance").textContent = page.walker.joints()[0].toFixed(2);
  const fallen = page.walker.fallen();
  $("status").textContent = fallen ? `fell at t = ${page.walker.fallTime().toFixed(2)} s, ${page.walker.fallCause()}` : (page.playing ? "walking" : "paused");
  $("status").dataset.fallen = fallen ? "1" : "0";
}

function setPlaying(on) {
  page.playing = on;
  $("play").textContent = on ? "Pause" : "Play";
  $("play").classList.toggle("playing", on);
  page.lastFrame = performance.now();
  page.owed = 0;
  updateReadouts();
}

function frame(now) {
  if (page.playing && page.walker) {
    const speed = $("speed").value;
    if (speed === "max") {
      const until = performance.now() + 12;
      while (performance.now() < until && !page.walker.fallen()) stepWalker(5);
    } else {
      page.owed += Math.min(0.25, (now - page.lastFrame) / 1000) * Number(speed) / CONTROL_DT;
      const n = Math.floor(page.owed);
      page.owed -= n;
      for (let i = 0; i < n && !page.walker.fallen(); i++) stepWalker(1);
    }
    if (page.walker.fallen()) {
      setPlaying(false);
      // While a learner runs, its best walker walks again from the start after a fall.
      if (page.replayWhileLearning) setTimeout(() => { if (page.replayWhileLearning && page.walker.fallen()) { resetWalker(); setPlaying(true); } }, 800);
    }
    updateReadouts();
    draw();
  }
  page.lastFrame = now;
  requestAnimationFrame(frame);
}

// ---------- drawing ----------
// The camera follows the ground under the hip. On an incline (gravity tilted in the model
// frame) the whole scene is turned by the slope angle, so that gravity points down.
function draw() {
  const c = $("scene");
  const ctx = c.getContext("2d");
  const W = c.width, H = c.height;
  const scale = 170; // px per m
  const j = page.walker.joints();
  const [sin, cos] = page.walker.gravityDirection();
  const turn = (x, y) => [x * cos - y * sin, x * sin + y * cos];
  const [camX, camY] = turn(j[0], page.walker.terrainHeight(j[0]));
  const groundY = H - 50;
  const P = (x, y) => { const [X, Y] = turn(x, y); return [W * 0.45 + (X - camX) * scale, groundY - (Y - camY) * scale]; };
  ctx.clearRect(0, 0, W, H);
  ctx.fillStyle = "#eef3fb"; // sky
  ctx.fillRect(0, 0, W, H);
  // ground
  const x0 = Math.floor(j[0] - W / scale), x1 = Math.ceil(j[0] + W / scale);
  const ground = [];
  for (let x = x0; x <= x1 + 1e-9; x += 0.1) ground.push(P(x, page.walker.terrainHeight(x)));
  ctx.beginPath();
  ctx.moveTo(ground[0][0], H + W);
  for (const [px, py] of ground) ctx.lineTo(px, py);
  ctx.lineTo(ground[ground.length - 1][0], H + W);
  ctx.closePath();
  ctx.fillStyle = "#d9cdb4";
  ctx.fill();
  ctx.strokeStyle = "#8a7a5a";
  ctx.lineWidth = 2;
  ctx.beginPath();
  ground.forEach(([px, py], i) => (i ? ctx.lineTo(px, py) : ctx.moveTo(px, py)));
  ctx.stroke();
  // metre ticks along the ground
  ctx.strokeStyle = "#6b768c";
  ctx.fillStyle = "#6b768c";
  ctx.lineWidth = 1;
  ctx.font = "12px sans-serif";
  for (let x = x0; x <= x1; x++) {
    const [px, py] = P(x, page.walker.terrainHeight(x));
    ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(px, py + 8); ctx.stroke();
    ctx.fillText(x + " m", px + 3, py + 20);
  }
  // stick-figure trail (paper Fig. 7, 9)
  page.trail.forEach((s, k) => {
    ctx.globalAlpha = 0.08 + 0.25 * (k / page.trail.length);
    drawFigure(ctx, s.joints, P, "#50607a", 1.5, false);
  });
  ctx.globalAlpha = 1;
  drawFigure(ctx, j, P, null, 5, true);
  // contact marks
  const contacts = page.walker.contacts();
  [[j[6], j[7]], [j[8], j[9]]].forEach(([x, y], k) => {
    if (contacts[k]) {
      const [px, py] = P(x, y);
      ctx.fillStyle = k === 0 ? "#d6452f" : "#2767d6";
      ctx.beginPath(); ctx.arc(px, py, 6, 0, 2 * Math.PI); ctx.fill();
    }
  });
  ctx.fillStyle = "#1d2330";
  ctx.font = "14px sans-serif";
  const form = sin !== 0 ? (page.settings.anglesFrom === "gravity" ? " (tilted gravity, angles from gravity)" : " (tilted gravity)")
    : page.settings.slope !== 0 ? ` from x = ${page.settings.slopeStart} m` : "";
  ctx.fillText(`t = ${page.walker.time().toFixed(2)} s   x = ${j[0].toFixed(2)} m   slope ${page.settings.slope}°${form}`, 12, 20);
  if (page.walker.fallen()) {
    ctx.fillStyle = "#8a1c1c";
    ctx.font = "bold 22px sans-serif";
    ctx.fillText("fell", W / 2 - 20, 60);
  }
}

/** A stick figure from the 10 joint coordinates (model frame); P maps them to the canvas. */
function drawFigure(ctx, j, P, color, width, detailed) {
  const seg = (a, b, col) => {
    ctx.strokeStyle = color || col;
    ctx.lineWidth = width;
    ctx.lineCap = "round";
    ctx.beginPath(); ctx.moveTo(...P(j[2 * a], j[2 * a + 1])); ctx.lineTo(...P(j[2 * b], j[2 * b + 1])); ctx.stroke();
  };
  // left leg behind, right leg in front
  seg(0, 2, "#7aa0e0"); seg(2, 4, "#7aa0e0");
  seg(0, 1, "#d6452f"); seg(1, 3, "#d6452f");
  if (detailed) {
    ctx.fillStyle = "#1d2330";
    ctx.beginPath(); ctx.arc(...P(j[0], j[1]), 11, 0, 2 * Math.PI); ctx.fill();
  }
}
