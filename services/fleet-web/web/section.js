// Section page: facts, profile plot (libs/export SVG), IRI over revisions; live.
"use strict";

(async function () {
  const id = new URLSearchParams(window.location.search).get("id");
  if (!id) throw new Error("no section id in the address (section.html?id=R1/fwd/0)");
  const q = "id=" + encodeURIComponent(id);
  const config = await rf.fetchJson("api/config");
  document.title = "roadfleet – " + id;
  document.getElementById("title").textContent = "Section " + id;
  document.getElementById("downloads").innerHTML = "data: " + [
    ["api/section?" + q, "JSON (with samples)"], ["api/section/profile.csv?" + q, "profile CSV"],
    ["api/section/plot.svg?" + q, "plot SVG"], ["api/section/history?" + q, "history JSON"],
  ].map(([u, t]) => `<a href="${u}">${t}</a>`).join(" ");
  // Profile exports as fleetctl export writes them (ERD, IRI at report intervals, lat/lon
  // points): the section's own and its lane's, links from api/section/downloads.
  const exportLinks = (list) => list.map((d) =>
    `<a class="rf-download" data-kind="${rf.esc(d.kind)}" href="${rf.esc(d.href)}" download="${rf.esc(d.file_name)}" ` +
    `title="${rf.esc(d.file_name)}">${rf.esc(d.label)}</a>`).join(" ");

  // RMS spread of the passes about the consensus (named band_uncertainty_m before pass_spread_rms_m).
  const spreadOf = (x) => x.pass_spread_rms_m !== undefined ? x.pass_spread_rms_m : x.band_uncertainty_m;
  const refresh = async () => {
    const s = await rf.fetchJson("api/section?" + q);
    const band = s.iri_band >= 0 ? config.iri_bands[s.iri_band] : null;
    const interval = s.iri_interval_m_per_km
      ? `${rf.fmt(s.iri_interval_m_per_km[0], 2)} – ${rf.fmt(s.iri_interval_m_per_km[1], 2)} m/km`
      : "not published by the solver";
    const vehicles = s.vehicle_ids.map((v) => `<a href="fleet.html#vehicle-${encodeURIComponent(v)}">${rf.esc(v)}</a>`).join(", ");
    const rows = [
      ["road", `${rf.esc(s.road_id)} (${rf.esc(s.direction)})`],
      ["chainage", `${rf.fmt(s.start_m, 1)} – ${rf.fmt(s.end_m, 1)} m (${s.n_samples} samples every ${rf.fmt(s.spacing_m * 1000, 0)} mm)`],
      ["IRI", `<span id="iri">${rf.fmt(s.iri_m_per_km, 2)}</span> m/km` +
        (band ? ` <span class="swatch" style="background:${band.colour}"></span>${rf.esc(band.label)}` : "")],
      ["IRI interval", `<span id="iri-interval">${interval}</span>`],
      ["pass spread", `${rf.fmt(spreadOf(s) * 1000, 2)} mm RMS of the passes about the consensus profile`],
      ["ISO 8608 class", rf.esc(s.iso8608_class || "–")],
      ["vehicles", `${s.n_vehicles}: ${vehicles}`],
      ["passes", String(s.n_passes)],
      ["revision", `<span id="revision">${s.revision}</span>, ${rf.time(s.updated_unix_ns)}`],
    ];
    document.getElementById("facts").innerHTML = rows.map(([k, v]) => `<tr><th>${k}</th><td>${v}</td></tr>`).join("");
    const d = await rf.fetchJson("api/section/downloads?" + q);
    document.getElementById("exports").innerHTML = d.section.length
      ? `section: ${exportLinks(d.section)}<br>road ${rf.esc(s.road_id)} ${rf.esc(s.direction)}: ${exportLinks(d.lane)}`
      : "no profile to export";
    if (s.n_samples > 0) document.getElementById("profile-plot").innerHTML = await rf.fetchText("api/section/plot.svg?" + q);
    else document.getElementById("profile-plot").textContent = "no profile samples";

    const h = await rf.fetchJson("api/section/history?" + q);
    const revs = h.revisions;
    // Interval bars where a revision carries one (iri_low/high_m_per_km; null: unknown).
    const num = (v) => (v === null || v === undefined ? NaN : v);
    const lo = revs.map((r) => num(r.iri_low_m_per_km)), hi = revs.map((r) => num(r.iri_high_m_per_km));
    document.getElementById("history-plot").innerHTML = rf.svgPlot({
      cls: "rf-history", xLabel: "revision", yLabel: "IRI (m/km)", integerX: true, yFromZero: true,
      series: [{ x: revs.map((r) => r.revision), y: revs.map((r) => r.iri_m_per_km), lo, hi, points: true, colour: "#d62728" }],
    });
    document.getElementById("history-source").textContent =
      `${revs.length} revision(s), from the ${h.source === "profile-store" ? "profile store" : "revisions fleet-web received"}` +
      (h.note ? " (" + h.note + ")" : "");
    document.querySelector("#history tbody").innerHTML = revs.slice().reverse().map((r) =>
      `<tr><td>${r.revision}</td><td>${rf.time(r.updated_unix_ns)}</td><td>${rf.fmt(r.iri_m_per_km, 3)}</td><td>${rf.esc(r.iso8608_class)}</td>` +
      `<td>${r.n_vehicles}</td><td>${r.n_passes}</td><td>${rf.fmt(spreadOf(r) * 1000, 2)}</td></tr>`).join("");
  };
  rf.live(config.poll_period_ms, refresh);
})().catch((e) => rf.setStatus("error: " + e.message, true));
