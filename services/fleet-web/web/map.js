// Map page: every stored section on its road geometry, coloured by IRI band; filters; live.
"use strict";

(async function () {
  const config = await rf.fetchJson("api/config");
  const map = L.map("map", { zoomControl: true, zoomSnap: 0.25 });  // fractional zoom: the network fills the view
  if (config.tiles_url) L.tileLayer(config.tiles_url, { maxZoom: 19, attribution: config.tiles_attribution }).addTo(map);
  L.control.scale({ metric: true, imperial: false }).addTo(map);

  // Legend from the configured bands.
  const legend = document.getElementById("legend");
  legend.innerHTML = config.iri_bands.map((b) =>
    `<li><span class="swatch" style="background:${b.colour}"></span>${rf.esc(b.label)} <span class="range">${rf.bandText(b)}</span></li>`).join("") +
    `<li><span class="swatch" style="background:#9e9e9e"></span>no IRI</li>`;
  const roadSelect = document.getElementById("f-road");
  for (const r of config.roads) roadSelect.insertAdjacentHTML("beforeend", `<option value="${rf.esc(r.road_id)}">${rf.esc(r.road_id + (r.name ? " – " + r.name : ""))}</option>`);

  const roads = await rf.fetchJson("api/roads.geojson");
  const roadLayer = L.geoJSON(roads, { style: { color: "#bbb", weight: 9, opacity: 0.8, className: "rf-road" }, interactive: false }).addTo(map);
  if (roads.features.length) map.fitBounds(roadLayer.getBounds(), { padding: [30, 30] });
  else map.setView([0, 0], 2);

  // Sections are offset by a few pixels to the right of travel so fwd and rev both show.
  const offsetPx = 6;
  const offsetLatLngs = (lls) => {
    const p = lls.map((ll) => map.latLngToLayerPoint(ll));
    return p.map((q, i) => {
      const a = p[Math.max(0, i - 1)], b = p[Math.min(p.length - 1, i + 1)];
      const dx = b.x - a.x, dy = b.y - a.y, n = Math.hypot(dx, dy) || 1;
      return map.layerPointToLatLng(L.point(q.x - dy / n * offsetPx, q.y + dx / n * offsetPx));
    });
  };
  const sectionLayer = L.layerGroup().addTo(map);
  let shapes = [];
  map.on("zoomend", () => shapes.forEach((s) => s.line.setLatLngs(offsetLatLngs(s.latlngs))));

  let features = [];
  const filters = () => ({
    road: roadSelect.value, dir: document.getElementById("f-dir").value,
    min: parseFloat(document.getElementById("f-iri-min").value), max: parseFloat(document.getElementById("f-iri-max").value),
  });
  const shown = (p, f) => (!f.road || p.road_id === f.road) && (!f.dir || p.direction === f.dir) &&
    (isNaN(f.min) || (p.iri_m_per_km !== null && p.iri_m_per_km >= f.min)) &&
    (isNaN(f.max) || (p.iri_m_per_km !== null && p.iri_m_per_km <= f.max));

  const draw = () => {
    sectionLayer.clearLayers();
    shapes = [];
    const f = filters();
    const rows = [];
    for (const feat of features) {
      const p = feat.properties;
      if (!shown(p, f)) continue;
      const latlngs = feat.geometry.coordinates.map((c) => L.latLng(c[1], c[0]));
      const line = L.polyline(offsetLatLngs(latlngs), {
        color: rf.bandColour(config, p.iri_band), weight: 6, opacity: 0.95,
        className: "rf-section rf-band-" + p.iri_band,
      });
      line.bindTooltip(`${rf.esc(p.section_id)}: IRI ${rf.fmt(p.iri_m_per_km, 2)} m/km, class ${rf.esc(p.iso8608_class || "–")}`, { sticky: true });
      line.on("click", () => { window.location.href = rf.sectionUrl(p.section_id); });
      line.addTo(sectionLayer);
      shapes.push({ line, latlngs });
      rows.push(`<tr><td><a href="${rf.sectionUrl(p.section_id)}">${rf.esc(p.section_id)}</a></td><td>${rf.fmt(p.iri_m_per_km, 2)}</td>` +
        `<td><span class="swatch" style="background:${rf.bandColour(config, p.iri_band)}"></span>${rf.esc(p.iso8608_class || "–")}</td><td>${p.n_vehicles}</td></tr>`);
    }
    document.querySelector("#section-list tbody").innerHTML = rows.join("");
    document.getElementById("count").textContent = `${shapes.length} of ${features.length} sections shown`;
    document.body.dataset.sectionsDrawn = shapes.length;
  };
  // Filters may come in the address (?road=R1&direction=fwd&iri_min=2&iri_max=4, as the
  // /api/sections parameters), so a filtered map can be linked; changes are written back.
  const inputs = { road: "f-road", direction: "f-dir", iri_min: "f-iri-min", iri_max: "f-iri-max" };
  const params = new URLSearchParams(window.location.search);
  for (const [k, id] of Object.entries(inputs)) if (params.has(k)) document.getElementById(id).value = params.get(k);
  const onFilter = () => {
    const p = new URLSearchParams();
    for (const [k, id] of Object.entries(inputs)) if (document.getElementById(id).value) p.set(k, document.getElementById(id).value);
    history.replaceState(null, "", p.toString() ? "?" + p : window.location.pathname);
    draw();
  };
  for (const id of Object.values(inputs)) document.getElementById(id).addEventListener("input", onFilter);

  rf.live(config.poll_period_ms, async () => {
    const fc = await rf.fetchJson("api/sections.geojson");
    features = fc.features;
    draw();
    if (fc.not_in_network && fc.not_in_network.length)
      document.getElementById("count").textContent += `; ${fc.not_in_network.length} not on the road network`;
  });
})().catch((e) => rf.setStatus("error: " + e.message, true));
