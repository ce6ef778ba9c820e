"""Screenshot the rerun web viewer showing a recording (.rrd) and save it as a PNG.

Why: to look at what a recording shows (image, plots, bird's-eye, 3-D panels) without a
display, e.g. when reviewing a change to ``fivepoint_sports/outputs/recording.py``.

How: the .rrd is served over http (stdlib, with CORS) and ``rerun --serve-web <that url>``
hosts the matching web viewer, which fetches the whole file (no streaming relay).  Headless
chromium (software WebGL via SwiftShader) opens it and is driven over the Chrome DevTools
protocol with a minimal stdlib websocket client.  Through the viewer's own control API
(``window._handle``: protobuf ``GetStateResponse`` / ``ViewerControlRequest`` of rerun 0.47)
we poll until the recording has finished loading, then pause the time cursor at ``--frame N``
on ``--timeline`` (default: the end of that timeline).  The canvas has no "rendered" signal,
so we wait until its animation frames have been cheap (nothing left to paint) for a few
seconds, at most ``--wait`` seconds, and capture the page.  Rendering with SwiftShader is
slow (a frame takes 1-2 s): expect 30-45 s in all, most of it loading.  The control API's
field numbers are rerun 0.47's (its proto promises no compatibility yet).  rerun and
chromium run in their own process groups, killed on exit, errors, timeouts and SIGTERM.

    python benchmarks/screenshot_recording.py RECORDING.rrd --out shot.png \
        [--frame N] [--timeline frame] [--size 1600x1000] [--wait 90]
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import functools
import http.server
import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
LOAD_TIMEOUT = 300.0  # s for the page and the recording to load
QUIET = 5.0  # s without an expensive frame before we call the viewer settled
# Wraps every animation frame, so we can tell the viewer painting (slow frames under
# SwiftShader) from idling (egui keeps requesting frames, but they are cheap).
RAF_PROBE = """(() => {
  const raf = window.requestAnimationFrame.bind(window);
  let last = performance.now();
  window.__lastSlowFrame = last;
  window.requestAnimationFrame = (cb) => raf((t) => {
    const now = performance.now();
    if (now - last > 250) window.__lastSlowFrame = now;
    last = now;
    cb(t);
  });
})();"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


# --- protobuf wire format, just what the viewer-control messages need -------------------


def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        out.append((n & 0x7F) | (0x80 if n > 0x7F else 0))
        n >>= 7
        if not n:
            return bytes(out)


def pb_msg(num: int, payload: bytes) -> bytes:
    return _varint(num << 3 | 2) + _varint(len(payload)) + payload


def pb_int(num: int, value: int) -> bytes:
    return _varint(num << 3) + _varint(value & (1 << 64) - 1)


def pb_decode(buf: bytes) -> dict[int, list[Any]]:
    """One message level: field number -> values (ints, or bytes for strings/submessages)."""
    fields: dict[int, list[Any]] = {}
    i = 0

    def varint() -> int:
        nonlocal i
        value = shift = 0
        while True:
            byte = buf[i]
            i += 1
            value |= (byte & 0x7F) << shift
            shift += 7
            if not byte & 0x80:
                return value

    while i < len(buf):
        key = varint()
        wire = key & 7
        if wire == 0:
            value: Any = varint()
        elif wire == 2:
            n = varint()
            value, i = buf[i:i + n], i + n
        else:  # fixed64 / fixed32: unused here
            n = 8 if wire == 1 else 4
            value, i = buf[i:i + n], i + n
        fields.setdefault(key >> 3, []).append(value)
    return fields


# --- minimal websocket + Chrome DevTools protocol -----------------------------------------


class WebSocket:
    """Just enough of RFC 6455 for CDP: masked client text frames, unmasked server frames."""

    def __init__(self, url: str, timeout: float) -> None:
        parts = urllib.parse.urlsplit(url)
        self.sock = socket.create_connection((parts.hostname, parts.port or 80), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall(
            f"GET {parts.path} HTTP/1.1\r\nHost: {parts.netloc}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
            "Sec-WebSocket-Version: 13\r\n\r\n".encode()
        )
        head = b""
        while b"\r\n\r\n" not in head:
            head += self._read(1)
        if b" 101 " not in head.split(b"\r\n", 1)[0]:
            raise ConnectionError(f"websocket handshake failed: {head!r}")

    def _read(self, n: int) -> bytes:
        buf = bytearray()
        while len(buf) < n:
            chunk = self.sock.recv(n - len(buf))
            if not chunk:
                raise ConnectionError("websocket closed")
            buf += chunk
        return bytes(buf)

    def _send_frame(self, opcode: int, payload: bytes) -> None:
        n = len(payload)
        head = bytes([0x80 | opcode])
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 1 << 16:
            head += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack(">Q", n)
        mask = os.urandom(4)
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def send(self, text: str) -> None:
        self._send_frame(0x1, text.encode())

    def recv(self) -> str:
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                (n,) = struct.unpack(">H", self._read(2))
            elif n == 127:
                (n,) = struct.unpack(">Q", self._read(8))
            mask = self._read(4) if b1 & 0x80 else b""
            payload = self._read(n)
            if mask:
                payload = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
            opcode = b0 & 0x0F
            if opcode == 0x8:
                raise ConnectionError("websocket closed by peer")
            if opcode == 0x9:
                self._send_frame(0xA, payload)
            elif opcode in (0x0, 0x1, 0x2):
                message += payload
                if b0 & 0x80:
                    return message.decode()


class Cdp:
    """Synchronous Chrome DevTools protocol calls over one page's websocket."""

    def __init__(self, ws: WebSocket) -> None:
        self.ws, self.next_id = ws, 0
        self.events: list[dict[str, Any]] = []

    def call(self, method: str, **params: Any) -> dict[str, Any]:
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return dict(msg.get("result", {}))
            self.events.append(msg)

    def js(self, expression: str) -> Any:
        """Evaluate in the page (awaiting promises) and return the value; raise on exceptions."""
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                      awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression[:60]}...: {r['exceptionDetails']}")
        return r["result"].get("value")

    def viewer(self, request: bytes | None = None) -> dict[int, list[Any]] | None:
        """The viewer's GetStateResponse, or its response to a ViewerControlRequest."""
        if request is None:
            expr = "window._handle ? Array.from(window._handle.viewer_state()) : null"
        else:
            expr = f"window._handle.viewer_control(new Uint8Array({list(request)}))" \
                   ".then(Array.from)"
        value = self.js(expr)
        return None if value is None else pb_decode(bytes(value))


# --- processes ------------------------------------------------------------------------------


@contextlib.contextmanager
def spawn(cmd: list[str], log: Path) -> Iterator[subprocess.Popen[bytes]]:
    """Run cmd in its own process group; kill the whole group on the way out."""
    with log.open("wb") as out:
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        yield proc
    finally:
        for sig in (signal.SIGTERM, signal.SIGKILL):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, sig)
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(5)
                break


def check_alive(procs: dict[subprocess.Popen[bytes], Path], what: str) -> None:
    for proc, log in procs.items():
        if proc.poll() is not None:
            raise RuntimeError(f"{what}: {proc.args[0]} exited:\n{log.read_text()[-3000:]}")


def poll(what: str, timeout: float, fn: Callable[[], Any],
         procs: dict[subprocess.Popen[bytes], Path]) -> Any:
    """Call fn until it returns something truthy; fail early if one of procs died."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        check_alive(procs, what)
        with contextlib.suppress(OSError, ValueError):
            if result := fn():
                return result
        time.sleep(0.5)
    raise TimeoutError(f"timed out after {timeout:.0f} s waiting for {what}")


class RrdHandler(http.server.SimpleHTTPRequestHandler):
    """Static files, with CORS so that the viewer (on another port) may fetch them."""

    def end_headers(self) -> None:
        self.send_header("Access-Control-Allow-Origin", "*")
        super().end_headers()

    def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - keep it quiet
        pass


@contextlib.contextmanager
def serve_file(rrd: Path, tmp: str) -> Iterator[str]:
    """Serve just rrd (a symlink to it in an otherwise empty directory) on a free port."""
    (root := Path(tmp, "www")).mkdir()
    (root / rrd.name).symlink_to(rrd)
    handler = functools.partial(RrdHandler, directory=str(root))
    with http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler) as server:
        threading.Thread(target=server.serve_forever, daemon=True).start()
        try:
            yield f"http://127.0.0.1:{server.server_port}/{urllib.parse.quote(rrd.name)}"
        finally:
            server.shutdown()


# --- the screenshot ---------------------------------------------------------------------------


def loaded_recording(cdp: Cdp) -> dict[int, list[Any]] | None:
    """The active recording (ViewerRecording) once nothing is loading any more."""
    state = cdp.viewer()
    if not state or state.get(7) or not state.get(3):  # 7: loading, 3: recordings
        return None
    return pb_decode(state[3][0])


def timeline_end(recording: dict[int, list[Any]], timeline: str) -> int:
    ends = {}
    for raw in recording.get(2, []):  # ViewerTimeline: 1 timeline{1 name}, 3 range{1 start, 2 end}
        tl = pb_decode(raw)
        name = pb_decode(tl[1][0])[1][0].decode()
        ends[name] = pb_decode(tl[3][0]).get(2, [0])[0] if 3 in tl else 0
    if timeline not in ends:
        raise SystemExit(f"no timeline {timeline!r} in the recording; it has {sorted(ends)}")
    return int(ends[timeline])


def screenshot(rrd: Path, out: Path, width: int, height: int, wait: float,
               frame: int | None, timeline: str) -> None:
    web_port, cdp_port = free_port(), free_port()
    with tempfile.TemporaryDirectory(prefix="rrshot-") as tmp, serve_file(rrd, tmp) as rrd_url:
        rerun_log, chrome_log = Path(tmp, "rerun.log"), Path(tmp, "chromium.log")
        # Given an http URL, `rerun --serve-web` only hosts the viewer (no gRPC relay).
        rerun_cmd = ["rerun", "--serve-web", "--bind", "127.0.0.1",
                     "--web-viewer-port", str(web_port), rrd_url]
        chrome_cmd = [CHROMIUM, "--headless=new", f"--remote-debugging-port={cdp_port}",
                      "--use-gl=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox",
                      f"--window-size={width},{height}", f"--user-data-dir={tmp}/profile",
                      "--no-first-run", "--no-default-browser-check", "about:blank"]
        url = f"http://127.0.0.1:{web_port}/?" + urllib.parse.urlencode(
            {"url": rrd_url, "renderer": "webgl", "persist": "0", "hide_welcome_screen": ""})
        with spawn(rerun_cmd, rerun_log) as rerun, spawn(chrome_cmd, chrome_log) as chrome:
            procs = {rerun: rerun_log, chrome: chrome_log}

            def viewer_up() -> bool:
                urllib.request.urlopen(f"http://127.0.0.1:{web_port}/", timeout=2).close()
                return True

            def page_ws() -> str | None:
                with urllib.request.urlopen(f"http://127.0.0.1:{cdp_port}/json", timeout=2) as r:
                    pages = [t for t in json.load(r) if t.get("type") == "page"]
                return pages[0]["webSocketDebuggerUrl"] if pages else None

            poll("the rerun web viewer", 60, viewer_up, procs)
            ws = WebSocket(poll("chromium's devtools", 60, page_ws, procs), 180)
            try:
                cdp = Cdp(ws)
                cdp.call("Page.enable")
                cdp.call("Page.addScriptToEvaluateOnNewDocument", source=RAF_PROBE)
                cdp.call("Emulation.setDeviceMetricsOverride", width=width, height=height,
                         deviceScaleFactor=1, mobile=False)
                print(f"opening {url}", file=sys.stderr)
                cdp.call("Page.navigate", url=url)
                recording = poll("the recording to load", LOAD_TIMEOUT,
                                 lambda: loaded_recording(cdp), procs)
                at = timeline_end(recording, timeline) if frame is None else frame
                print(f"loaded; pausing at {timeline}={at}", file=sys.stderr)
                # ViewerControlRequest.set_time_cursor(6): timeline(2){name(1)},
                # time(3){time(1)}, play_state(5) = PLAY_STATE_PAUSED(1)
                cdp.viewer(pb_msg(6, pb_msg(2, pb_msg(1, timeline.encode()))
                                  + pb_msg(3, pb_int(1, at)) + pb_int(5, 1)))
                start = time.monotonic()
                while time.monotonic() - start < wait:
                    since_slow = cdp.js("performance.now() - window.__lastSlowFrame") / 1000
                    if min(since_slow, time.monotonic() - start) >= QUIET:
                        break
                    check_alive(procs, "rendering")
                    time.sleep(1)
                else:
                    print(f"viewer still painting after {wait:.0f} s; capturing anyway",
                          file=sys.stderr)
                shot = cdp.call("Page.captureScreenshot", format="png")
            finally:
                with contextlib.suppress(OSError):
                    ws.sock.close()
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(base64.b64decode(shot["data"]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rrd", type=Path, help="recording (.rrd) to show")
    parser.add_argument("--out", type=Path, required=True, help="PNG to write")
    parser.add_argument("--frame", type=int, help="time cursor on --timeline (default: its end)")
    parser.add_argument("--timeline", default="frame", help="timeline for --frame (default frame)")
    parser.add_argument("--size", default="1600x1000", help="viewport WIDTHxHEIGHT")
    parser.add_argument("--wait", type=float, default=90.0,
                        help="max seconds to let the viewer finish painting (default 90)")
    args = parser.parse_args(argv)
    if not args.rrd.is_file():
        parser.error(f"no such file: {args.rrd}")
    width, height = (int(v) for v in args.size.lower().split("x"))
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # so the finally blocks run
    start = time.monotonic()
    screenshot(args.rrd.resolve(), args.out, width, height, args.wait, args.frame, args.timeline)
    print(f"wrote {args.out} in {time.monotonic() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
