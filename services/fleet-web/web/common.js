// Shared by the fleet-web pages: fetching, formatting, the IRI bands, live updates.
"use strict";

const rf = {};

rf.fetchJson = async function (url) {
  const res = await fetch(url, { cache: "no-store" });
  const text = await res.text();
  let body;
  try { body = JSON.parse(text); } catch (e) { throw new Error(url + ": " + res.status + " " + text.slice(0, 200)); }
  if (!res.ok) throw new Error(body.error || (url + ": HTTP " + res.status));
  return body;
};

rf.fetchText = async function (url) {
  const res = await fetch(url, { cache: "no-store" });
  const text = await res.text();
  if (!res.ok) throw new Error(url + ": HTTP " + res.status + " " + text.slice(0, 200));
  return text;
};

rf.fmt = function (v, digits) {
  return v === null || v === undefined || !isFinite(v) ? "–" : Number(v).toFixed(digits);
};

rf.time = function (unixNs) {
  if (!unixNs) return "–";
  return new Date(unixNs / 1e6).toISOString().replace("T", " ").replace(/\.\d+Z$/, " UTC");
};

rf.esc = function (s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" }[c]));
};

rf.sectionUrl = function (id) { return "section.html?id=" + encodeURIComponent(id); };

// The band's colour and label (bands from /api/config; index -1: no IRI).
rf.bandColour = function (config, band) {
  return band >= 0 && band < config.iri_bands.length ? config.iri_bands[band].colour : "#9e9e9e";
};
rf.bandText = function (b) {
  const lo = rf.fmt(b.min_m_per_km, 1);
  return b.max_m_per_km === null ? "≥ " + lo : lo + " – " + rf.fmt(b.max_m_per_km, 1);
};

rf.setStatus = function (text, isError) {
  const el = document.getElementById("status");
  if (!el) return;
  el.textContent = text;
  el.className = isError ? "status error" : "status";
};

// Calls refresh() now and again whenever /api/version changes (polled every period_ms):
// updates appear without a reload. withHealth: also when a fleet/health sample arrived.
rf.live = async function (periodMs, refresh, withHealth) {
  let seen = null;
  const tick = async () => {
    try {
      const j = await rf.fetchJson("api/version");
      const v = withHealth ? j.version + "." + j.health_version : String(j.version);
      if (v !== seen) {
        seen = v;
        await refresh();
        // What the page shows and when it was drawn (the browser test watches them).
        document.body.dataset.dataVersion = v;
        document.body.dataset.refreshedUnixMs = Date.now();
        rf.setStatus("updated " + new Date().toLocaleTimeString() + " (data version " + v + ")", false);
      }
    } catch (e) {
      rf.setStatus("cannot reach fleet-web: " + e.message, true);
    }
    setTimeout(tick, periodMs);
  };
  await tick();
};

// A small SVG line/point plot: series [{x: [], y: [], lo: [], hi: [], colour, label}].
rf.svgPlot = function (opts) {
  const W = opts.width || 640, H = opts.height || 260, L = 56, R = 16, T = 24, B = 40;
  const xs = [], ys = [];
  for (const s of opts.series) {
    s.x.forEach((x) => xs.push(x));
    s.y.forEach((y, i) => { if (isFinite(y)) ys.push(y); if (s.lo && isFinite(s.lo[i])) ys.push(s.lo[i]); if (s.hi && isFinite(s.hi[i])) ys.push(s.hi[i]); });
  }
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  if (!(x1 > x0)) { x0 -= 1; x1 += 1; }
  if (!(y1 > y0)) { const d = Math.abs(y0) * 0.1 || 1; y0 -= d; y1 += d; }
  if (opts.yFromZero && y0 > 0) y0 = 0;
  const pad = (y1 - y0) * 0.08; y1 += pad; if (!opts.yFromZero) y0 -= pad;
  const px = (x) => L + (x - x0) / (x1 - x0) * (W - L - R);
  const py = (y) => T + (1 - (y - y0) / (y1 - y0)) * (H - T - B);
  const ticks = (a, b, n) => {
    const raw = (b - a) / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw);
    const out = [];
    for (let t = Math.ceil(a / step) * step; t <= b + step * 1e-9; t += step) out.push(+t.toPrecision(12));
    return out;
  };
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" class="${opts.cls || "rf-plot"}" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}">`;
  svg += `<rect x="${L}" y="${T}" width="${W - L - R}" height="${H - T - B}" fill="#fff" stroke="#999"/>`;
  const xt = opts.integerX ? ticks(x0, x1, Math.min(6, Math.max(1, x1 - x0))).filter((t) => Number.isInteger(t)) : ticks(x0, x1, 6);
  for (const t of xt) svg += `<line x1="${px(t)}" x2="${px(t)}" y1="${H - B}" y2="${H - B + 4}" stroke="#333"/><text x="${px(t)}" y="${H - B + 16}" text-anchor="middle" font-size="11">${t}</text>`;
  for (const t of ticks(y0, y1, 5)) svg += `<line x1="${L}" x2="${W - R}" y1="${py(t)}" y2="${py(t)}" stroke="#eee"/><text x="${L - 6}" y="${py(t) + 4}" text-anchor="end" font-size="11">${t}</text>`;
  svg += `<text x="${(L + W - R) / 2}" y="${H - 6}" text-anchor="middle" font-size="12">${rf.esc(opts.xLabel || "")}</text>`;
  svg += `<text x="14" y="${(T + H - B) / 2}" text-anchor="middle" font-size="12" transform="rotate(-90 14 ${(T + H - B) / 2})">${rf.esc(opts.yLabel || "")}</text>`;
  if (opts.title) svg += `<text x="${L}" y="16" font-size="13" font-weight="bold">${rf.esc(opts.title)}</text>`;
  for (const s of opts.series) {
    const c = s.colour || "#1f77b4";
    if (s.lo && s.hi)
      s.x.forEach((x, i) => { if (isFinite(s.lo[i]) && isFinite(s.hi[i])) svg += `<line class="rf-interval" x1="${px(x)}" x2="${px(x)}" y1="${py(s.lo[i])}" y2="${py(s.hi[i])}" stroke="${c}" stroke-width="2" opacity="0.5"/>`; });
    const pts = s.x.map((x, i) => isFinite(s.y[i]) ? `${px(x).toFixed(1)},${py(s.y[i]).toFixed(1)}` : null).filter((p) => p);
    if (pts.length > 1) svg += `<polyline class="rf-line" fill="none" stroke="${c}" stroke-width="2" points="${pts.join(" ")}"/>`;
    if (s.points) pts.forEach((p) => { const [a, b] = p.split(","); svg += `<circle class="rf-point" cx="${a}" cy="${b}" r="4" fill="${c}"/>`; });
  }
  return svg + "</svg>";
};
