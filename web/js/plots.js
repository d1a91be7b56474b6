// The learning panel's curves: the actor-critic's cost, steps and θ per episode, and the
// best walking time against episodes.
"use strict";
scriptLoaded("plots");

function drawCurves() {
  // The best walk so far: both kinds of learner.
  const step = Math.max(1, Math.floor(page.bestCurve.length / 300));
  const best = page.bestCurve.filter((_, i) => i % step === 0 || i === page.bestCurve.length - 1);
  if (best.length) best.push([Number($("episodes").textContent), page.bestWalk.walkS]); // on to now
  plot($("curve-best"), "best walk so far (s) against episodes", [best]);
  if (page.batch) {
    // A batch learner: one point per iteration.
    const rows = page.batch.rows;
    plot($("curve-cost"), "mean walk of each iteration's walks (s)", [rows.map((r) => [r.episode, r.mean])]);
    plot($("curve-steps"), "step size (CMA-ES: σ)", [rows.map((r) => [r.episode, r.stepSize])]);
    plot($("curve-theta"), "θ recommended", Array.from({ length: 9 }, (_, k) => rows.map((r) => [r.episode, r.theta[k]])));
    return;
  }
  const block = Math.max(1, Math.floor(page.curve.length / 300));
  const pts = [];
  for (let i = 0; i < page.curve.length; i += block) {
    const c = page.curve.slice(i, i + block);
    pts.push({
      e: c[c.length - 1].episode,
      cost: c.reduce((a, r) => a + r.cost, 0) / c.length,
      steps: c.reduce((a, r) => a + r.steps, 0) / c.length,
      theta: c[c.length - 1].theta,
    });
  }
  plot($("curve-cost"), "cost per step", [pts.map((p) => [p.e, p.cost])]);
  plot($("curve-steps"), "steps until failure", [pts.map((p) => [p.e, p.steps])]);
  plot($("curve-theta"), "θ", Array.from({ length: 9 }, (_, k) => pts.map((p) => [p.e, p.theta[k]])));
}

const COLORS = ["#d6452f", "#2767d6", "#2b9a48", "#9b4bc4", "#e08a1e", "#1aa3a3", "#7a5230", "#c43d83", "#555"];
function plot(canvas, title, series) {
  const ctx = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, L = 46, B = 18, T = 16;
  ctx.clearRect(0, 0, W, H);
  const all = series.flat();
  ctx.fillStyle = "#1d2330";
  ctx.font = "12px sans-serif";
  ctx.fillText(title, L, 12);
  if (all.length < 1) return;
  let [xmin, xmax] = [all[0][0], all[0][0]], [ymin, ymax] = [all[0][1], all[0][1]];
  for (const [x, y] of all) { xmin = Math.min(xmin, x); xmax = Math.max(xmax, x); ymin = Math.min(ymin, y); ymax = Math.max(ymax, y); }
  if (xmax === xmin) xmax = xmin + 1;
  if (ymax === ymin) { ymax += 0.5; ymin -= 0.5; }
  const px = (x) => L + (x - xmin) / (xmax - xmin) * (W - L - 8);
  const py = (y) => H - B - (y - ymin) / (ymax - ymin) * (H - B - T);
  ctx.strokeStyle = "#aab3c5"; ctx.lineWidth = 1;
  ctx.strokeRect(L, T, W - L - 8, H - B - T);
  ctx.fillStyle = "#5c667a";
  ctx.fillText(ymax.toPrecision(3), 2, T + 10);
  ctx.fillText(ymin.toPrecision(3), 2, H - B);
  ctx.fillText(String(xmax), W - 60, H - 4);
  series.forEach((s, k) => {
    ctx.strokeStyle = COLORS[k % COLORS.length]; ctx.lineWidth = 1.5;
    ctx.beginPath();
    s.forEach(([x, y], i) => (i ? ctx.lineTo(px(x), py(y)) : ctx.moveTo(px(x), py(y))));
    ctx.stroke();
  });
}
