"""Hostile HTTP against rigd's browser view: malformed requests, oversized headers and
bodies, path traversal, a wrong token, another site's Host (DNS rebinding), a WebSocket
flood and a live client that never reads, viewing without a token under
[web] view_needs_token - each refused or dropped while rigd keeps serving and a trial
keeps running.
  hostile_http_test.py BIN_DIR"""
import base64, json, os, socket, sqlite3, struct, sys, tempfile, time, urllib.request

from rig_env import Rig, TOKEN


def raw(rig, data, unix=None):
    s = socket.socket(socket.AF_UNIX) if unix else socket.socket()
    s.connect(unix or ("127.0.0.1", rig.port))
    s.settimeout(1)  # a kept-alive connection: the reply is in well before
    s.sendall(data)
    out = b""
    try:
        while True:
            b = s.recv(65536)
            if not b:
                break
            out += b
    except (socket.timeout, ConnectionResetError):
        pass
    s.close()
    return out


def status_code(reply):
    return int(reply.split(b" ", 2)[1]) if reply.startswith(b"HTTP/1.1 ") else None


def ws_open(rig):
    s = socket.create_connection(("127.0.0.1", rig.port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall(f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
              f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode())
    head = s.recv(4096)
    assert b" 101 " in head, head
    return s


def ws_frame(payload):  # a masked text frame (clients must mask)
    mask = os.urandom(4)
    return bytes([0x81, 0x80 | len(payload)]) + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload))


def alive(rig):
    assert rig.status()["ok"], "rigd stopped answering"


def head_has_no_body(rig):
    """HEAD then GET of the same page on one kept-alive connection: the HEAD answer is the
    GET's header (its Content-Length) and no body, so the next bytes are the GET's answer."""
    get = raw(rig, b"GET /index.html HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")
    get_head, get_body = get.split(b"\r\n\r\n", 1)
    both = raw(rig, b"HEAD /index.html HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"
                    b"GET /index.html HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")
    head, rest = both.split(b"\r\n\r\n", 1)
    assert status_code(head) == 200, head
    assert f"Content-Length: {len(get_body)}".encode() in head.split(b"\r\n"), (head, len(get_body))
    assert rest.startswith(b"HTTP/1.1 200 "), f"HEAD sent a body: {rest[:80]!r}"
    assert rest.split(b"\r\n\r\n", 1)[1] == get_body
    print(f"HEAD: 200, Content-Length {len(get_body)}, no body")


ANNA = "anna-token-0123456789abcdef"


def stored_operator(rig, trial_id):
    """(operator, caller_user) of the trial's record."""
    db = sqlite3.connect(f"file:{rig.home}/soilrig.db?mode=ro", uri=True)
    row = db.execute("SELECT operator, caller_user FROM trials WHERE id = ?", (trial_id,)).fetchone()
    db.close()
    return row


def main():
    # anna's token in a token file ("USER TOKEN"); behind the Unix socket the proxy names
    # the user in X-Remote-User.
    tokens = tempfile.NamedTemporaryFile("w", suffix=".tokens", delete=False)
    tokens.write(f"# user token\nanna {ANNA}\n")
    tokens.close()
    rig = Rig(sys.argv[1], extra_web=f'unix = "{{home}}/web.sock"\ntoken_file = "{tokens.name}"\n'
                                     'proxy_user_header = "X-Remote-User"\n')
    try:
        cases = {
            "malformed request line": (b"GARBAGE\r\n\r\n", 400),
            "bad header": (b"GET / HTTP/1.1\r\nHost x\r\n\r\n", 400),
            "header over 8 KiB": (b"GET /api/status HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + b"a" * 20000 + b"\r\n\r\n", 431),
            "body over 64 KiB": (b"POST /api/start HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 200000\r\n\r\n" + b"{" * 200000, 413),
            "traversal": (b"GET /../../../../etc/passwd HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 404),
            "encoded traversal": (b"GET /%2e%2e/%2e%2e/etc/passwd HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 404),
            "download traversal": (b"GET /api/trials/1/..%2f..%2fetc%2fpasswd HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 404),
            "dot file": (b"GET /.git/config HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 404),
            "NUL in path": (b"GET /index.html%00.png HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 400),
            "bad escape": (b"GET /%zz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", 400),
            "wrong token": (b"POST /api/abort HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer wrong-token-wrong-token\r\n"
                            b"Content-Length: 2\r\n\r\n{}", 403),
            "wrong token on start": (b"POST /api/start HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " +
                                     ANNA[:-1].encode() + b"X\r\nContent-Length: 2\r\n\r\n{}", 403),
            "the proxy's header on TCP": (b"POST /api/abort HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Remote-User: anna\r\n"
                                          b"Content-Length: 2\r\n\r\n{}", 403),
            "anna's token, someone else's operator": (
                b"POST /api/start HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " + ANNA.encode() +
                b"\r\nContent-Length: 45\r\n\r\n" + b'{"specimen_id":1,"method":"x","operator":"b"}', 403),
            "another site's Host (DNS rebinding)": (b"GET /api/trials HTTP/1.1\r\nHost: evil.example\r\n\r\n", 421),
            "another site's Host, with the token": (b"POST /api/abort HTTP/1.1\r\nHost: evil.example:8080\r\n"
                                                   b"Authorization: Bearer " + ANNA.encode() +
                                                   b"\r\nContent-Length: 2\r\n\r\n{}", 421),
            "no Host": (b"GET /api/status HTTP/1.1\r\n\r\n", 400),
            "start not JSON": (b"POST /api/start HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " + TOKEN.encode() +
                               b"\r\nContent-Length: 3\r\n\r\n{{{", 400),
        }
        for name, (req, want) in cases.items():
            reply = raw(rig, req)
            got = status_code(reply)
            assert got == want, f"{name}: {got} (wanted {want}): {reply[:200]!r}"
            assert b"root:" not in reply, name
            alive(rig)
            print(f"{name}: {got}")
        head_has_no_body(rig)
        # Through the Unix socket (the reverse proxy's side) control needs no token but the
        # proxy's user header, since proxy_user_header is set.
        abort = b"POST /api/abort HTTP/1.1\r\nHost: 127.0.0.1\r\n%sContent-Length: 2\r\n\r\n{}"
        reply = raw(rig, abort % b"", unix=rig.home + "/web.sock")
        assert status_code(reply) == 403 and b"X-Remote-User" in reply, reply[:300]
        reply = raw(rig, abort % b"X-Remote-User: dora\r\n", unix=rig.home + "/web.sock")
        assert status_code(reply) == 200, reply[:300]
        print("abort through the Unix socket: 403 without X-Remote-User, 200 with it")

        # A flood of WebSocket messages closes that client only.
        flood = ws_open(rig)
        try:
            for _ in range(500):
                flood.sendall(ws_frame(b"x" * 100))
        except (BrokenPipeError, ConnectionResetError):
            pass
        flood.settimeout(5)
        closed = False
        try:
            while flood.recv(65536):
                pass
            closed = True
        except (ConnectionResetError, socket.timeout):
            closed = True
        assert closed, "the flooding client was not closed"
        print("WebSocket flood: closed")
        alive(rig)

        # A live client that never reads does not hold the trial (nor a reading client).
        dead = ws_open(rig)
        dead.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        # Started with anna's token (and a user header, which TCP ignores): stored as anna.
        req = urllib.request.Request(rig.url + "/api/start", method="POST",
                                     data=json.dumps({"specimen_id": rig.specimen, "method": "web-quick"}).encode(),
                                     headers={"Authorization": "Bearer " + ANNA, "X-Remote-User": "mallory"})
        trial = json.load(urllib.request.urlopen(req, timeout=5))["trial_id"]
        Rig.wait(lambda: rig.status()["state"] == "idle", 60, "the trial to end with a client that never reads")
        last = rig.status()["last_trial"]
        assert last["id"] == trial and last["status"] == "completed", last
        print("a live client that never reads: trial", trial, "completed")
        assert stored_operator(rig, trial) == ("anna", "anna (web)"), stored_operator(rig, trial)
        print("a start with anna's token: stored as operator anna, caller 'anna (web)'")
        dead.close()
        alive(rig)
        return 0
    finally:
        rig.close()
        os.unlink(tokens.name)


def viewing_needs_token(bin_dir):
    """[web] view_needs_token = true: the data (here the trial list and a raw CSV) needs the
    token, in the header or as ?token=; the page itself stays open."""
    rig = Rig(bin_dir, extra_web="view_needs_token = true\n")
    try:
        get = lambda target, extra=b"": status_code(raw(rig, b"GET " + target + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra +
                                                             b"Connection: close\r\n\r\n"))
        bearer = b"Authorization: Bearer " + TOKEN.encode() + b"\r\n"
        for target in (b"/api/trials", b"/api/status", b"/api/trials/1/csv"):
            assert get(target) == 403, target
        assert get(b"/api/trials", bearer) == 200
        assert get(b"/api/trials?token=" + TOKEN.encode()) == 200
        assert get(b"/api/trials/1/csv", bearer) == 404  # let in: there is no trial 1
        assert get(b"/") == 200
        print("view_needs_token: data 403 without the token, 200 with it (header or ?token=); the page 200")
    finally:
        rig.close()


if __name__ == "__main__":
    rc = main()
    if rc == 0:
        viewing_needs_token(sys.argv[1])
    sys.exit(rc)
