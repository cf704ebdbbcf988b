"""The emulated rig for the browser-view tests: rig-emulate on pseudo-terminals (the
end-to-end tests' quiet linear soil, tests/support rig_fixture.hpp), rigd with [web] on
a free loopback port and a control token, a specimen and a short method (5 mm at
500 mm/min). Standard library only."""
import json, os, shutil, socket, subprocess, sqlite3, tempfile, time, urllib.request

TOKEN = "browser-test-token-0123456789"
SOIL = ('[indicator]\nbaud = 115200\nnoise-steps = 0.0\n'
        '[soil]\nsurface-mm = -3.0\ncompressive-n = 40.0\nref-depth-mm = 10.0\nexponent = 1.0\nadhesive-n = 1.5\n')


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Rig:
    def __init__(self, bin_dir, extra_web=""):
        self.bin = bin_dir
        self.home = tempfile.mkdtemp(prefix="rig-web-")
        self.env = dict(os.environ, RIG_HOME=self.home)
        self.procs = []
        os.makedirs(self.home + "/dev")
        with open(self.home + "/emulate.toml", "w") as f:
            f.write(f'indicator-link = "{self.home}/dev/indicator"\nstand-link = "{self.home}/dev/stand"\n'
                    f'control = "{self.home}/emulate.sock"\n' + SOIL)
        out = open(self.home + "/emulate.out", "w")
        self.procs.append(subprocess.Popen([bin_dir + "/emulate/rig-emulate", "--config", self.home + "/emulate.toml"],
                                           stdout=out, stderr=subprocess.DEVNULL, env=self.env))
        self.wait(lambda: "READY" in open(self.home + "/emulate.out").read(), 10, "rig-emulate READY")
        self.port = free_port()
        with open(self.home + "/rigd.toml", "w") as f:
            f.write(f'[indicator]\nbaud = 115200\n[web]\nenabled = true\nlisten = "127.0.0.1:{self.port}"\n'
                    f'control_tokens = ["{TOKEN}"]\nstatic_dir = "{bin_dir}/rigd/web"\n' + extra_web.replace("{home}", self.home))
        self.procs.append(subprocess.Popen([bin_dir + "/rigd/rigd", "--config", self.home + "/rigd.toml"],
                                           stderr=open(self.home + "/rigd.log", "w"), env=self.env))
        self.url = f"http://127.0.0.1:{self.port}"
        self.wait(lambda: self.status()["indicator"]["frame_rate_hz"] > 0 and self.status()["stand"]["answering"], 15,
                  "rigd with both instruments answering")
        out = self.rig("specimen", "add", "--from-reference", "sandy loam", "--water", "20")
        self.specimen = int(out.split()[1])
        self.rig("method", "copy", "paper-500", "web-quick", "--set", "penetration_depth_mm=5",
                 "--set", "approach_speed_mm_min=300", "--set", "extraction_speed_mm_min=300",
                 "--set", "extraction_overtravel_mm=1", "--set", "return_speed_mm_min=500", "--set", "return_height_mm=3")

    def rig(self, *args):
        return subprocess.run([self.bin + "/rig/rig", *args], env=self.env, check=True, capture_output=True,
                              text=True).stdout

    @staticmethod
    def wait(cond, timeout_s, what):
        end = time.time() + timeout_s
        while time.time() < end:
            try:
                if cond():
                    return
            except Exception:
                pass
            time.sleep(0.1)
        raise AssertionError("timed out waiting for " + what)

    def status(self):
        # With the token: under [web] view_needs_token viewing needs one too.
        req = urllib.request.Request(self.url + "/api/status", headers={"Authorization": "Bearer " + TOKEN})
        with urllib.request.urlopen(req, timeout=5) as r:
            return json.load(r)

    def stored_force(self, trial_id):
        """(count, last force_n) of the trial's stored force samples."""
        db = sqlite3.connect(f"file:{self.home}/soilrig.db?mode=ro", uri=True)
        n, = db.execute("SELECT count(*) FROM force_samples WHERE trial_id = ?", (trial_id,)).fetchone()
        last, = db.execute("SELECT force_n FROM force_samples WHERE trial_id = ? ORDER BY seq DESC LIMIT 1",
                           (trial_id,)).fetchone()
        db.close()
        return n, last

    def close(self):
        for p in reversed(self.procs):
            p.terminate()
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(self.home, ignore_errors=True)
