"""The browser view in a real browser: headless Debian chromium driven over WebDriver
(HTTP JSON to chromedriver) against rigd on the emulated instruments. A trial started
from the rig page runs to completion with the live plot receiving every point (count and
last point checked against the database; the end's event carries the trial as `rig trials
--json` lists it, the trial page and the trials list show its specimen), a user without
the token is refused, an abort
from the page stops the emulated stand within 1 s even with the web flooded to its
connection limit (64 idle connections), screenshots of the rig page mid-trial and of the
trial page are saved under the build dir, and the frame-arrival -> point-drawn latency
is printed (p99 < 250 ms). A missing chromium skips (exit 77), and fails under
RIG_REQUIRE_ALL=1 (CI).
  browser_test.py BIN_DIR ARTEFACT_DIR"""
import base64, json, os, shutil, socket, subprocess, sys, time, urllib.request

from rig_env import Rig, TOKEN, free_port


class WebDriver:
    def __init__(self, port):
        self.base = f"http://127.0.0.1:{port}"
        caps = {"capabilities": {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {
            "binary": shutil.which("chromium"),
            "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1280,900"]}}}}
        self.sid = self.call("POST", "/session", caps)["sessionId"]

    def call(self, method, path, body=None):
        data = json.dumps(body).encode() if body is not None else None
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.load(r)["value"] if path != "/session" else json.load(r)["value"]

    def s(self, method, path, body=None):
        return self.call(method, f"/session/{self.sid}{path}", body)

    def go(self, url): self.s("POST", "/url", {"url": url})
    def js(self, script, *args): return self.s("POST", "/execute/sync", {"script": script, "args": list(args)})

    def click(self, css):
        el = self.s("POST", "/element", {"using": "css selector", "value": css})
        self.s("POST", f"/element/{list(el.values())[0]}/click", {})

    def screenshot(self, path):
        with open(path, "wb") as f:
            f.write(base64.b64decode(self.s("GET", "/screenshot")))
        return os.path.getsize(path)

    def quit(self): self.s("DELETE", "")


def wait(cond, timeout_s, what):
    Rig.wait(cond, timeout_s, what)


def emu_request(rig, line):
    """One line to rig-emulate's control socket; its one-line reply."""
    with socket.socket(socket.AF_UNIX) as s:
        s.settimeout(3)
        s.connect(rig.home + "/emulate.sock")
        s.sendall(line.encode() + b"\n")
        out = b""
        while not out.endswith(b"\n"):
            b = s.recv(65536)
            if not b:
                break
            out += b
    return out.decode().strip()


def emu_status(rig):
    """rig-emulate's own status: the stand as the emulator moves it."""
    return json.loads(emu_request(rig, "status"))


def main():
    bin_dir, out_dir = sys.argv[1], sys.argv[2]
    if not shutil.which("chromium") or not shutil.which("chromedriver"):
        msg = "chromium/chromedriver not installed (tools/scripts/install-deps.sh installs them)"
        if os.environ.get("RIG_REQUIRE_ALL") == "1":
            print("FAIL (RIG_REQUIRE_ALL=1, so this skip fails): " + msg)
            return 1
        print("SKIP: " + msg)
        return 77
    os.makedirs(out_dir, exist_ok=True)
    rig = Rig(bin_dir)
    dport = free_port()
    driver_proc = subprocess.Popen(["chromedriver", f"--port={dport}"], stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
    wd = None
    try:
        wait(lambda: socket.create_connection(("127.0.0.1", dport), 1).close() or True, 10, "chromedriver")
        wd = WebDriver(dport)
        pick = ("document.getElementById('specimen').value = arguments[0];"
                "document.getElementById('method').value = 'web-quick';")
        # Without the token: refused with 403 and its reason on the page.
        wd.go(rig.url + "/")
        wait(lambda: wd.js("return document.getElementById('method').options.length") > 0, 10, "the catalogue")
        wd.js("localStorage.removeItem('rigToken')")
        wd.js(pick, rig.specimen)
        wd.click("#startButton")
        wait(lambda: "refused (403)" in wd.js("return document.getElementById('message').textContent"), 10,
             "the 403 message")
        assert rig.status()["state"] == "idle", "a start without the token must not start a trial"
        print("no token: refused:", wd.js("return document.getElementById('message').textContent"))

        # With the token: a trial runs to completion, the live plot receiving every point.
        wd.js("localStorage.setItem('rigToken', arguments[0])", TOKEN)
        wd.go(rig.url + "/")
        wait(lambda: wd.js("return document.getElementById('method').options.length") > 0, 10, "the catalogue")
        wait(lambda: wd.js("return document.getElementById('specimen').options.length") > 0, 10, "the specimens")
        wd.js(pick, rig.specimen)
        wd.click("#startButton")
        try:
            wait(lambda: wd.js("return window.rigLive.points") > 150, 20, "live points mid-trial")
        except AssertionError:
            print("page message:", wd.js("return document.getElementById('message').textContent"),
                  "live:", wd.js("return JSON.stringify(window.rigLive).slice(0, 300)"), "status:", rig.status())
            raise
        size = wd.screenshot(out_dir + "/rig-page-mid-trial.png")
        assert size > 20000, f"rig page screenshot only {size} bytes"
        wait(lambda: wd.js("return window.rigLive.finished != null"), 60, "the trial to finish")
        live = wd.js("return {trial: rigLive.trial, points: rigLive.points, last: rigLive.last,"
                     " finished: rigLive.finished, latencies: rigLive.latencies}")
        assert live["finished"]["status"] == "completed", live["finished"]
        # The end's event carries the trial's record in the form `rig trials --json` writes.
        listed = {t["id"]: t for t in json.loads(rig.rig("trials", "--json"))}
        assert live["finished"]["trial"] == listed[live["trial"]], (live["finished"]["trial"], listed[live["trial"]])
        n, last_force = rig.stored_force(live["trial"])
        print(f"trial {live['trial']}: {live['points']} points drawn, {n} force samples stored")
        assert live["points"] == n, (live["points"], n)
        assert abs(live["last"][2] - last_force) < 1e-9, (live["last"], last_force)
        lat = sorted(live["latencies"])
        med, p99 = lat[len(lat) // 2], lat[min(len(lat) - 1, int(0.99 * len(lat)))]
        print(f"frame arrival -> point drawn: median {med:.1f} ms, p99 {p99:.1f} ms over {len(lat)} batches")
        assert p99 < 250, p99

        # The trial page, with its curve and downloads.
        wd.go(f"{rig.url}/trial.html?id={live['trial']}")
        wait(lambda: wd.js("return document.querySelectorAll('#plot canvas').length") > 0, 10, "the trial plot")
        time.sleep(0.3)
        size = wd.screenshot(out_dir + "/trial-page.png")
        assert size > 20000, f"trial page screenshot only {size} bytes"
        meta = wd.js("return Object.fromEntries([...document.querySelectorAll('#meta tr')]"
                     ".map(r => [r.cells[0].textContent, r.cells[1].textContent]))")
        assert meta["specimen_id"] == str(rig.specimen) and meta["excluded"] == "false", meta
        # The trials page names the trial's specimen by its label.
        label = json.loads(rig.rig("specimen", "show", str(rig.specimen), "--json"))["label"]
        wd.go(f"{rig.url}/trials.html")
        wait(lambda: wd.js("return document.querySelectorAll('#list tr').length") > 1, 10, "the trial list")
        row = wd.js("return [...document.querySelectorAll('#list tr')].map(r => [...r.cells].map(c => c.textContent))"
                    ".find(c => c[0] === arguments[0])", str(live["trial"]))
        assert row and row[1] == label, (row, label)

        # An abort from the page stops the emulated stand (during the approach: no retreat;
        # the soil put 30 mm below the cone, 6 s of approach, so the flood below fits in it).
        emu_request(rig, "set surface-mm %f" % (emu_status(rig)["absolute_travel_mm"] - 30.0))
        wd.go(rig.url + "/")
        wait(lambda: wd.js("return document.getElementById('specimen').options.length") > 0, 10, "the specimens")
        wd.js(pick, rig.specimen)
        wd.click("#startButton")
        wait(lambda: rig.status().get("trial", {}).get("phase") == "approach", 20, "the approach")
        wait(lambda: emu_status(rig)["direction"] == "down", 10, "the stand moving down")
        # ... with the web flooded to its connection limit (64 idle connections): the page's
        # Abort still gets through (web_server.hpp: the longest idle makes room).
        flood = [socket.create_connection(("127.0.0.1", rig.port)) for _ in range(64)]
        time.sleep(0.3)
        t0 = time.monotonic()
        wd.click("#abortButton")
        wait(lambda: emu_status(rig)["direction"] == "stopped", 5, "the stand to stop")
        ms = (time.monotonic() - t0) * 1000
        print(f"abort from the page with the web flooded (64 idle connections): stand stopped in {ms:.0f} ms")
        assert ms < 1000, ms
        for f in flood:
            f.close()
        wait(lambda: rig.status()["state"] == "idle", 10, "the abort")
        assert rig.status()["last_trial"]["status"] == "aborted"
        time.sleep(0.5)
        a = rig.status()["stand"]["travel_mm"]
        time.sleep(1.0)
        b = rig.status()["stand"]["travel_mm"]
        assert abs(a - b) < 0.01, f"the stand still moves after the abort: {a} -> {b} mm"
        print("abort from the page: stand at rest at", b, "mm")
        return 0
    finally:
        if wd:
            try:
                wd.quit()
            except Exception:
                pass
        driver_proc.terminate()
        driver_proc.wait(5)
        rig.close()


if __name__ == "__main__":
    sys.exit(main())
