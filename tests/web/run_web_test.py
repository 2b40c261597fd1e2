#!/usr/bin/env python3
"""Browser test of fleet-web (label web): headless Chromium against services running a campaign.

Starts profile-store, fleet-solver, fleet-web and one vehicle-agent per vehicle of
tests/services/e2e/small_scenario.yaml (500 m road, 4 half-cars) on a private loopback
DDS domain, waits for the stored sections, asks the solver to re-solve one section (so
its history has at least two revisions) while the section page and the map are open in headless
Chromium (DevTools protocol over a pipe, cdp.py), then loads the pages again and checks what
the browser rendered (the DOM after the scripts ran):
  0. live: the open section page shows the new revision and one more history point, the open
     map a new data version, without a reload (the same document; they poll /api/version);
  1. map: one section shape (path.rf-section) per section of /api/sections.geojson, as
     many as the sections stored, the legend, the section list; filtered by IRI through
     its address (?iri_min=median), as many shapes as /api/sections?iri_min= returns;
  2. section page: the profile plot (libs/export SVG: consensus path) and the IRI
     history plot with one point per revision (>= 2), the IRI shown as the API gives it;
     its export links (ERD, IRI 10 m / 100 m / 0.1 mi, points; section and lane), each
     answering with its format;
  3. fleet page: one row per calibrated vehicle, a row per service on fleet/health;
  4. clean shutdown (every service exits 0 on SIGTERM).
Screenshots of the three pages, and of the live section page after the update
(section_live.png), are kept in --artefacts (the build tree).
Exit 77 (CTest SKIP_RETURN_CODE) when Chromium cannot start, with the reason.
Python standard library only.
"""
import argparse
import atexit
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

import cdp

SKIP = 77


def main():
    ap = argparse.ArgumentParser()
    for name in ("fleetctl", "store", "solver", "agent", "web", "source-dir", "artefacts"):
        ap.add_argument("--" + name, required=True)
    ap.add_argument("--chromium", default=shutil.which("chromium") or "chromium")
    a = ap.parse_args()
    os.makedirs(a.artefacts, exist_ok=True)
    work = tempfile.mkdtemp(prefix="rf_web.")
    procs = []  # (name, Popen)
    browsers = []
    ok = False
    try:
        ok = run(a, work, procs, browsers)
    finally:
        for b in browsers:
            b.close()
        for _, p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for _, p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        if ok:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print("logs kept in", work)
    return 0 if ok else 1


class Fail(Exception):
    pass


def chromium(a, profile_dir, url, dump=True, screenshot=None, budget_ms=8000, height=860):
    cmd = [a.chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-extensions",
           "--disable-background-networking", "--disable-sync", "--hide-scrollbars", "--window-size=1280,%d" % height,
           "--user-data-dir=" + profile_dir, "--virtual-time-budget=%d" % budget_ms]
    if screenshot:
        cmd.append("--screenshot=" + screenshot)
    if dump:
        cmd.append("--dump-dom")
    cmd.append(url)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    return r


def get(url, timeout=5):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return json.loads(r.read().decode())


def reserve_dds_domain(salt):
    """A DDS domain no other test on this machine holds (as tests/harness.sh's
    reserve_dds_domain, same lock directories); released at exit."""
    d0 = (os.getpid() + salt) % 230
    for i in range(230):
        d = (d0 + i) % 230
        lock = "/tmp/roadfleet-dds-domain-%d.lock" % d
        try:
            os.kill(int(open(os.path.join(lock, "pid")).read()), 0)
        except ProcessLookupError:
            shutil.rmtree(lock, ignore_errors=True)  # its holder is gone
        except (OSError, ValueError):
            pass  # free, or being taken (no pid written yet)
        try:
            os.mkdir(lock)
        except FileExistsError:
            continue
        with open(os.path.join(lock, "pid"), "w") as f:
            f.write(str(os.getpid()))
        atexit.register(shutil.rmtree, lock, True)
        return d
    sys.exit("no free DDS domain (230 held: /tmp/roadfleet-dds-domain-*.lock)")


def run(a, work, procs, browsers):
    # 0. Can Chromium start at all?
    profile_dir = os.path.join(work, "chromium")
    try:
        r = chromium(a, profile_dir, "data:text/html,<p id=x>ok</p>")
        if r.returncode != 0 or 'id="x"' not in r.stdout:
            print("SKIP: headless chromium did not start (exit %d): %s" % (r.returncode, r.stderr.strip()[-400:]))
            sys.exit(SKIP)
    except (OSError, subprocess.TimeoutExpired) as e:
        print("SKIP: headless chromium cannot be run (%s): %s" % (a.chromium, e))
        sys.exit(SKIP)

    env = dict(os.environ)
    env["ROADFLEET_DDS_DOMAIN"] = str(reserve_dds_domain(57))
    env["ROADFLEET_DDS_PROFILE"] = "rf_participant_udp_loopback"
    src = a.source_dir
    scenario = os.path.join(src, "tests/services/e2e/small_scenario.yaml")
    print("domain", env["ROADFLEET_DDS_DOMAIN"], "work dir", work)

    def start(name, *cmd):
        log = open(os.path.join(work, name + ".log"), "w")
        p = subprocess.Popen(list(cmd), stdout=log, stderr=subprocess.STDOUT, env=env)
        procs.append((name, p))
        return p

    def fail(msg):
        for name, _ in procs:
            path = os.path.join(work, name + ".log")
            if os.path.exists(path):
                lines = [l for l in open(path) if "partly covered" not in l]
                print("==", path)
                print("".join(lines[-12:]), end="")
        raise Fail(msg)

    subprocess.run([a.fleetctl, "simulate", "--out", work + "/sc", "--config", scenario], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    roads = work + "/sc/roads.geojson"
    cfg = os.path.join(src, "config/services")
    start("profile-store", a.store, "--config", cfg + "/profile-store.yaml", "--db", work + "/store.sqlite",
          "--roads", roads)
    start("fleet-solver", a.solver, "--config", cfg + "/fleet-solver.yaml", "--roads", roads, "--state",
          work + "/solver.sqlite")
    web = start("fleet-web", a.web, "--config", cfg + "/fleet-web.yaml", "--roads", roads, "--port", "0")
    port = None
    for _ in range(300):
        m = re.search(r"serving http://127\.0\.0\.1:(\d+)/", open(work + "/fleet-web.log").read())
        if m:
            port = int(m.group(1))
            break
        if web.poll() is not None:
            fail("fleet-web exited with %d before serving" % web.returncode)
        time.sleep(0.1)
    if not port:
        fail("fleet-web did not log its URL within 30 s")
    base = "http://127.0.0.1:%d/" % port
    agents = [start("agent-" + v, a.agent, "--config", cfg + "/vehicle-agent.yaml", "--vehicle-id", v, "--source",
                    "simulate", "--scenario", scenario, "--spool", "%s/agent-%s.sqlite" % (work, v),
                    "--exit-when-done") for v in ("veh-01", "veh-02", "veh-03", "veh-04")]
    for p in agents:
        if p.wait(timeout=120) != 0:
            fail("a vehicle agent exited with %d" % p.returncode)

    # Stored sections as fleet-web received them (a late-joining subscriber of the state
    # topics): at least the 3 inner sections with 4 vehicles, and no change for 3 s.
    last, stable, sections = None, 0, []
    deadline = time.time() + 90
    while time.time() < deadline:
        sections = get(base + "api/sections")
        full = sum(s["n_vehicles"] == 4 for s in sections)
        key = tuple((s["section_id"], s["revision"]) for s in sections)
        stable = stable + 1 if key == last else 0
        last = key
        if full >= 3 and stable >= 3:
            break
        time.sleep(1)
    else:
        fail("3 sections with 4 vehicles not seen by fleet-web within 90 s: %s" % [s["section_id"] for s in sections])
    sid = sorted(s["section_id"] for s in sections if s["n_vehicles"] == 4)[0]
    rev1 = next(s["revision"] for s in sections if s["section_id"] == sid)
    print("fleet-web holds %d section(s); re-solving %s (revision %d)" % (len(sections), sid, rev1))

    # Live pages: the section page and the map stay open in one browser (DevTools protocol
    # over a pipe, cdp.py) while the section gets a new revision; they must show it without
    # a reload (the pages poll /api/version).
    live = cdp.Browser(a.chromium, os.path.join(work, "chromium-live"))
    browsers.append(live)
    q = "id=" + urllib.parse.quote(sid, safe="")
    n_revs1 = len(get(base + "api/section/history?" + q)["revisions"])
    points_js = "document.querySelectorAll('#history-plot .rf-point').length"
    sec_tab = live.open(base + "section.html?" + q, height=1500)
    if not live.wait_for(sec_tab, "(document.getElementById('revision') || {}).textContent === '%d' && %s === %d"
                         % (rev1, points_js, n_revs1), 60):
        fail("live section page: revision %d with %d history point(s) not rendered within 60 s" % (rev1, n_revs1))
    map_tab = live.open(base)
    if not live.wait_for(map_tab, "document.body.dataset.sectionsDrawn === '%d'" % len(sections), 60):
        fail("live map: %d sections not drawn within 60 s" % len(sections))
    map_version1 = live.eval(map_tab, "document.body.dataset.dataVersion")
    for tab in (sec_tab, map_tab):  # a reload would lose this
        live.eval(tab, "window.rfSameDocument = true")

    # A second revision of one section: the history plot then has two points.
    r = subprocess.run([a.fleetctl, "resolve", sid, "--timeout", "60"], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        fail("fleetctl resolve %s: %s %s" % (sid, r.stdout, r.stderr))
    for _ in range(100):
        s = get(base + "api/section?" + q)
        if s["revision"] > rev1:
            break
        time.sleep(0.2)
    else:
        fail("the re-solved revision of %s did not reach fleet-web" % sid)
    # The solver may publish once more right after (a solve queued meanwhile): wait until the
    # revision held no change for 3 s; t_api is when fleet-web got the last one.
    t_api, stable = time.time(), 0
    while stable < 6:
        time.sleep(0.5)
        s2 = get(base + "api/section?" + q)
        if s2["revision"] != s["revision"]:
            s, t_api, stable = s2, time.time(), 0
        else:
            stable += 1
    n_revs2 = len(get(base + "api/section/history?" + q)["revisions"])
    shown = live.wait_for(sec_tab, "window.rfSameDocument === true && document.getElementById('revision').textContent"
                          " === '%d' && %s === %d" % (s["revision"], points_js, n_revs2), 30)
    t_sec = float(live.eval(sec_tab, "document.body.dataset.refreshedUnixMs")) / 1000 - t_api
    live.screenshot(sec_tab, os.path.join(a.artefacts, "section_live.png"))
    if not shown:
        fail("live section page: revision %d (%d history points) not shown within 30 s without a reload; shows %s"
             % (s["revision"], n_revs2, live.eval(sec_tab, "[window.rfSameDocument, document.getElementById('revision')"
                                                           ".textContent, %s]" % points_js)))
    map_version2 = live.wait_for(map_tab, "window.rfSameDocument === true && document.body.dataset.dataVersion !== '%s'"
                                 " && document.body.dataset.sectionsDrawn === '%d' && document.body.dataset.dataVersion"
                                 % (map_version1, len(sections)), 30)
    t_map = float(live.eval(map_tab, "document.body.dataset.refreshedUnixMs")) / 1000 - t_api
    if not map_version2:
        fail("live map: data version still %s 30 s after the new revision (no reload)" % map_version1)
    print("live pages (no reload): section page showed revision %d -> %d, history points %d -> %d, drawn %.1f s after "
          "the test saw fleet-web have it (0.5 s polling); map data version %s -> %s, drawn after %.1f s"
          % (rev1, s["revision"], n_revs1, n_revs2, t_sec, map_version1, map_version2, t_map))
    live.close()
    history = get(base + "api/section/history?" + q)
    revs = [r["revision"] for r in history["revisions"]]
    if revs != list(range(1, s["revision"] + 1)) or history["source"] != "profile-store" or len(revs) < 2:
        fail("history of %s: expected revisions 1..%d from the profile store, got %s" % (sid, s["revision"], history))
    sections = get(base + "api/sections")
    geo = get(base + "api/sections.geojson")
    vehicles = get(base + "api/vehicles")
    services = get(base + "api/services")

    # 1. The map.
    r = chromium(a, profile_dir, base, screenshot=os.path.join(a.artefacts, "map.png"))
    dom = r.stdout
    open(os.path.join(a.artefacts, "map.html"), "w").write(dom)
    shapes = len(re.findall(r'<path[^>]*class="[^"]*\brf-section\b', dom))
    legend = len(re.findall(r"<li><span class=\"swatch\"", dom))
    rows = len(re.findall(r'<a href="section\.html\?id=', dom))
    drawn = re.search(r'data-sections-drawn="(\d+)"', dom)
    print("map: %d section shapes drawn (%d in sections.geojson, %d stored), %d legend entries, %d list rows"
          % (shapes, len(geo["features"]), len(sections), legend, rows))
    if not (shapes == len(geo["features"]) == len(sections) and shapes >= 3):
        fail("map: %d shapes, %d GeoJSON features, %d sections" % (shapes, len(geo["features"]), len(sections)))
    if not drawn or int(drawn.group(1)) != shapes:
        fail("map: page reports %s sections drawn" % (drawn.group(1) if drawn else "no"))
    if legend != 6 or rows != len(sections):
        fail("map: %d legend entries (expected 5 bands + no IRI), %d list rows" % (legend, rows))
    if len(re.findall(r'class="[^"]*\brf-road\b', dom)) != 1:
        fail("map: road network not drawn")

    # 1b. The map filtered through its address: the shapes the API's filter keeps.
    iris = sorted(x["iri_m_per_km"] for x in sections)
    cut = "%.4f" % ((iris[len(iris) // 2 - 1] + iris[len(iris) // 2]) / 2 if len(iris) % 2 == 0 else iris[len(iris) // 2])
    want_n = len(get(base + "api/sections?iri_min=" + cut))
    r = chromium(a, profile_dir, base + "?iri_min=" + cut)
    got_n = len(re.findall(r'<path[^>]*class="[^"]*\brf-section\b', r.stdout))
    print("map filtered to IRI >= %s m/km: %d shapes (API: %d sections)" % (cut, got_n, want_n))
    if got_n != want_n or not 0 < want_n < len(sections):
        fail("filtered map: %d shapes, API %d of %d sections" % (got_n, want_n, len(sections)))

    # 2. A section page.
    r = chromium(a, profile_dir, base + "section.html?" + q, screenshot=os.path.join(a.artefacts, "section.png"),
                 height=1500)
    dom = r.stdout
    open(os.path.join(a.artefacts, "section.html"), "w").write(dom)
    prof = re.search(r'<div id="profile-plot"[^>]*>(.*?)</div>', dom, re.S)
    hist = re.search(r'<div id="history-plot"[^>]*>(.*?)</div>', dom, re.S)
    if not prof or "<svg" not in prof.group(1):
        fail("section page: no profile plot SVG")
    consensus = len(re.findall(r'<path d="\s*M[^"]+" fill="none"', prof.group(1)))
    points = len(re.findall(r'class="rf-point"', hist.group(1))) if hist else 0
    iri = re.search(r'<span id="iri">([^<]*)</span>', dom)
    want = "%.2f" % s["iri_m_per_km"]
    print("section %s: profile plot with %d line path(s), history plot with %d point(s), IRI shown %s (API %s)"
          % (sid, consensus, points, iri.group(1) if iri else None, want))
    if consensus < 1 or points != len(revs) or not iri or iri.group(1) != want:
        fail("section page: %d profile paths, %d history points, IRI %s" % (consensus, points, iri and iri.group(1)))
    # 2b. Its profile exports: every link the page rendered answers with its file.
    downloads = get(base + "api/section/downloads?" + q)
    links = re.findall(r'<a class="rf-download" data-kind="(\w+)" href="([^"]+)"', dom)
    kinds = {}
    for kind, href in links:
        with urllib.request.urlopen(base + href.replace("&amp;", "&"), timeout=10) as resp:
            body = resp.read().decode()
        first = body.split("\n", 1)[0]
        expect = "ERDFILEV2.00" if kind == "erd" else ("road_id,direction,interval_m" if kind == "iri" else "section_id,chainage_m,lat_deg")
        if not first.startswith(expect):
            fail("section page export %s (%s): first line %r" % (href, kind, first[:80]))
        kinds[kind] = kinds.get(kind, 0) + 1
    print("section page: %d export links (%s), each answered with its format" % (len(links), kinds))
    if len(links) != len(downloads["section"]) + len(downloads["lane"]) or kinds != {"erd": 2, "iri": 6, "points": 2}:
        fail("section page: %d export links %s, API lists %d + %d" % (len(links), kinds, len(downloads["section"]),
                                                                      len(downloads["lane"])))

    # 3. The fleet page.
    r = chromium(a, profile_dir, base + "fleet.html", screenshot=os.path.join(a.artefacts, "fleet.png"))
    dom = r.stdout
    open(os.path.join(a.artefacts, "fleet.html"), "w").write(dom)
    vrows = len(re.findall(r'<tr id="vehicle-', dom))
    kinds = set(re.findall(r'<td>(profile-store|fleet-solver|fleet-web|vehicle-agent)</td>', dom))
    print("fleet page: %d vehicle row(s) (%d calibrations), service kinds %s" % (vrows, len(vehicles), sorted(kinds)))
    if vrows != len(vehicles) or vrows < 1 or not {"profile-store", "fleet-solver", "fleet-web"} <= kinds:
        fail("fleet page: %d vehicle rows for %d calibrations, kinds %s" % (vrows, len(vehicles), kinds))

    # 4. Clean shutdown.
    for name, p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                rc = p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                fail("%s did not stop within 20 s of SIGTERM" % name)
            if rc != 0:
                fail("%s exited with %d after SIGTERM" % (name, rc))
    print("screenshots in", a.artefacts)
    print("PASS")
    return True


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (Fail, cdp.CdpError) as e:
        print("FAIL:", e)
        sys.exit(1)
