// Fleet page: vehicles with their calibrations, services with their health; live.
"use strict";

(async function () {
  const config = await rf.fetchJson("api/config");
  const refresh = async () => {
    const [vehicles, services] = await Promise.all([rf.fetchJson("api/vehicles"), rf.fetchJson("api/services")]);
    document.querySelector("#vehicles tbody").innerHTML = vehicles.map((v) => {
      const params = v.parameter_names.map((n) => `<span class="param">${rf.esc(n)} = ${Number(v.parameters[n]).toPrecision(4)}</span>`).join(" ");
      return `<tr id="vehicle-${rf.esc(v.vehicle_id)}"><td>${rf.esc(v.vehicle_id)}</td><td>${rf.esc(v.model)}</td><td>${v.revision}</td>` +
        `<td>${v.n_sections}</td><td>${rf.fmt(v.objective, 4)}</td><td>${params}</td><td>${rf.time(v.updated_unix_ns)}</td></tr>`;
    }).join("") || `<tr><td colspan="7">no calibrations received</td></tr>`;
    document.querySelector("#services tbody").innerHTML = services.map((s) => {
      const counters = Object.entries(s.counters).map(([k, v]) => `<span class="param">${rf.esc(k)} = ${v === null ? "–" : +Number(v).toPrecision(6)}</span>`).join(" ");
      const stale = s.age_s > 10 * config.poll_period_ms / 1000;
      return `<tr class="state-${rf.esc(s.state)}${stale ? " stale" : ""}"><td>${rf.esc(s.service_id)}</td><td>${rf.esc(s.service_kind)}</td>` +
        `<td>${rf.esc(s.state)}${stale ? " (silent)" : ""}</td><td>${s.pid}</td><td>${rf.fmt(s.age_s, 1)} s ago</td><td>${counters}</td></tr>`;
    }).join("") || `<tr><td colspan="6">no services seen on fleet/health</td></tr>`;
  };
  rf.live(config.poll_period_ms, refresh, true);
})().catch((e) => rf.setStatus("error: " + e.message, true));
