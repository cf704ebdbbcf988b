"""The web page's Start (POST /api/start) refuses an operator name that is not one line of
printable text of at most 100 characters, as the control socket does (rigd checks it at
the top of Daemon::start_trial, which both transports reach): an operator sent with ESC,
CR and LF would be stored and later clear the screen or forge a line of `rig show`.
Nothing is started or stored. An abort from the web with such a reason is not refused.
Usage: web_start_text_test.py TOOLS_BINARY_DIR (rigd, rig, rig-emulate)."""
import json, os, sys, urllib.error, urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "browser"))
from rig_env import TOKEN, Rig  # noqa: E402


def post(rig, what, body):
    req = urllib.request.Request(rig.url + "/api/" + what, method="POST", data=json.dumps(body).encode(),
                                 headers={"Authorization": "Bearer " + TOKEN})
    try:
        with urllib.request.urlopen(req, timeout=5) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


def main():
    rig = Rig(sys.argv[1])
    try:
        cases = [("ESC", "kim\x1b[2J", "contains the control character ESC (0x1b) at character 4"),
                 ("CR LF", "kim\r\ntrial 9: completed", "contains the control character CR (0x0d) at character 4"),
                 ("right-to-left override", "kim\u202e", "contains the control character U+202E at character 4"),
                 ("101 characters", "k" * 101, "101 characters: at most 100")]
        for name, operator, want in cases:
            code, reply = post(rig, "start", {"specimen_id": rig.specimen, "method": "web-quick", "operator": operator})
            assert code == 409, f"{name}: HTTP {code} (wanted 409): {reply}"
            assert "operator: " + want in json.loads(reply)["error"], f"{name}: {reply}"
            print(f"{name}: refused: {json.loads(reply)['error']}")
        assert rig.status()["state"] == "idle", rig.status()
        trials = json.loads(rig.rig("trials", "--json"))
        assert trials == [], trials
        code, reply = post(rig, "abort", {"reason": "stop\x1b[2J"})
        assert code == 200, f"abort: HTTP {code}: {reply}"
        print("abort with a control character in its reason: not refused")
        return 0
    finally:
        rig.close()


if __name__ == "__main__":
    sys.exit(main())
