#!/usr/bin/env python3
"""fleet-web start-up errors (label web): each bad configuration exits 3 with a message
naming the file and key, a port already in use exits 1 naming the address, and
--help exits 0. Python standard library only; private DDS domain."""
import os
import socket
import subprocess
import sys
import tempfile


def main():
    web, src = sys.argv[1], sys.argv[2]
    env = dict(os.environ, ROADFLEET_DDS_DOMAIN=str((os.getpid() + 83) % 230))
    dds = os.path.join(src, "config/dds/dds.yaml")
    static = os.path.join(src, "services/fleet-web/web")
    failures = 0
    with tempfile.TemporaryDirectory(prefix="rf_web_cfg.") as tmp:
        def run(name, body, want_rc, want_text, extra=()):
            nonlocal failures
            path = os.path.join(tmp, name + ".yaml")
            with open(path, "w") as f:
                f.write("dds_config: %s\nfleet_web:\n  static_dir: %s\n%s" % (dds, static, body))
            r = subprocess.run([web, "--config", path, *extra], capture_output=True, text=True, env=env, timeout=60)
            out = r.stdout + r.stderr
            ok = r.returncode == want_rc and want_text in out
            print("%-14s exit %d %s %s" % (name, r.returncode, "ok  " if ok else "FAIL", out.strip().splitlines()[-1:] ))
            failures += not ok

        run("port", "  port: abc\n", 3, "fleet_web.port")
        run("port-range", "  port: 70000\n", 3, "fleet_web.port")
        run("unknown-key", "  prot: 8080\n", 3, "fleet_web.prot: unknown key")
        run("bands", "  iri_band_limits_m_per_km: [2, 1, 3, 4]\n", 3, "increasing")
        run("band-colours", "  iri_band_colours: [red]\n", 3, "colours")
        run("leaflet", "  leaflet_dir: %s\n" % tmp, 3, "fleet_web.leaflet_dir")
        run("roads", "  roads: %s/missing.geojson\n" % tmp, 3, "fleet_web.roads")
        with open(os.path.join(tmp, "static-none.yaml"), "w") as f:
            f.write("dds_config: %s\nfleet_web:\n  static_dir: %s\n" % (dds, tmp))
        r = subprocess.run([web, "--config", os.path.join(tmp, "static-none.yaml")], capture_output=True, text=True,
                           env=env, timeout=60)
        ok = r.returncode == 3 and "fleet_web.static_dir" in r.stdout + r.stderr
        print("%-14s exit %d %s" % ("static-dir", r.returncode, "ok" if ok else "FAIL"))
        failures += not ok
        busy = socket.socket()
        busy.bind(("127.0.0.1", 0))
        busy.listen(1)
        run("port-in-use", "  port: %d\n" % busy.getsockname()[1], 1, "cannot listen on 127.0.0.1:%d" % busy.getsockname()[1])
        busy.close()
        r = subprocess.run([web, "--help"], capture_output=True, text=True, env=env, timeout=60)
        print("%-14s exit %d" % ("--help", r.returncode))
        failures += r.returncode != 0
        r = subprocess.run([web, "--config"], capture_output=True, text=True, env=env, timeout=60)
        print("%-14s exit %d" % ("bad cmdline", r.returncode))
        failures += r.returncode != 2
    print("PASS" if not failures else "FAIL: %d case(s)" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
