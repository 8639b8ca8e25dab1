#!/usr/bin/python3
"""A page in headless Chromium, driven over the DevTools protocol (CDP) on a
pipe: Python's standard library only, so that it runs where Debian's
chromium and python3 are all there is.

Chromium runs with --remote-debugging-pipe: it reads commands from its fd 3
and writes replies and events to its fd 4, each message one JSON text ended
by a NUL byte. The page is opened in a fresh profile; every console message,
exception and log entry is recorded, and so is every network request the
page makes (a file:// page that should reach nothing can be checked for any
request outside its own folder).

As a module:

    with Browser() as b:
        page = b.open("file:///tmp/r/index.html")
        ms = page.wait_for("window.__reportReady === true", timeout=30)
        n = page.evaluate("document.querySelectorAll('[data-plot]').length")
        page.screenshot("/tmp/r.png")
        print(page.errors(), page.offsite("/tmp/r"))

As a program (prints one JSON object; exit 1 when the page did not get ready):

    cdp.py FILE_OR_URL [--ready EXPR] [--eval NAME=EXPR ...] [--screenshot PNG]
           [--allow DIR] [--timeout S] [--size WxH] [--chromium PATH]
"""
import argparse
import base64
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import threading
import time

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--disable-default-apps", "--mute-audio", "--hide-scrollbars",
         "--no-default-browser-check", "--remote-debugging-pipe"]


class CDPError(Exception):
    pass


class Browser:
    """One headless Chromium with a fresh profile; a context manager."""

    def __init__(self, chromium="/usr/bin/chromium", size=(1280, 900), extra_flags=()):
        self.profile = tempfile.mkdtemp(prefix="cdp-profile-")
        # our ends: we write commands into `cmd_w` (its fd 3), read from `evt_r` (its fd 4)
        cmd_r, self._cmd_w = os.pipe()
        self._evt_r, evt_w = os.pipe()

        # In the child, before exec: its pipe ends onto fds 3 and 4 (dup'ed first, so that
        # one dup2 cannot clobber the other's source); pass_fds keeps them open. The four
        # pipe ends are made before Popen's own pipe, so that one never sits on 3 or 4.
        def child_fds():
            a, b = os.dup(cmd_r), os.dup(evt_w)
            os.dup2(a, 3)
            os.dup2(b, 4)

        args = [chromium, *FLAGS, *extra_flags, "--user-data-dir=" + self.profile,
                "--window-size=%d,%d" % size, "about:blank"]
        self.log = open(os.path.join(self.profile, "chromium.log"), "w+b")
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=self.log, stderr=self.log,
                                     preexec_fn=child_fds, pass_fds=(3, 4))
        os.close(cmd_r)
        os.close(evt_w)
        self._next = 0
        self._lock = threading.Lock()
        self._cond = threading.Condition(self._lock)
        self._replies = {}
        self._listeners = []  # (sessionId, callback(method, params))
        self._closed = False
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    # --- the pipe
    def _read(self):
        buf = b""
        try:
            while True:
                chunk = os.read(self._evt_r, 1 << 16)
                if not chunk:
                    break
                buf += chunk
                while b"\0" in buf:
                    raw, buf = buf.split(b"\0", 1)
                    msg = json.loads(raw)
                    if "id" in msg:
                        with self._cond:
                            self._replies[msg["id"]] = msg
                            self._cond.notify_all()
                    else:
                        for sid, cb in list(self._listeners):
                            if sid == msg.get("sessionId"):
                                cb(msg.get("method"), msg.get("params", {}))
        finally:
            with self._cond:
                self._closed = True
                self._cond.notify_all()

    def send(self, method, params=None, session=None, timeout=30):
        """Sends one command and returns its result (raises CDPError on an error reply)."""
        with self._lock:
            self._next += 1
            mid = self._next
        msg = {"id": mid, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self._cmd_w, data)
            data = data[n:]
        deadline = time.monotonic() + timeout
        with self._cond:
            while mid not in self._replies:
                left = deadline - time.monotonic()
                if self._closed:
                    raise CDPError("chromium went away during %s: %s" % (method, self.chromium_log()))
                if left <= 0:
                    raise CDPError("no reply to %s in %g s" % (method, timeout))
                self._cond.wait(left)
            reply = self._replies.pop(mid)
        if "error" in reply:
            raise CDPError("%s: %s" % (method, reply["error"].get("message")))
        return reply.get("result", {})

    def chromium_log(self):
        self.log.flush()
        self.log.seek(0)
        return self.log.read().decode(errors="replace")[-2000:]

    # --- pages
    def open(self, url, timeout=30):
        """A new tab on URL (a path is made a file:// URL), with its events recorded."""
        if "://" not in url:
            url = pathlib.Path(url).resolve().as_uri()
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        page = Page(self, session, target)
        self._listeners.append((session, page._event))
        for domain in ("Runtime", "Log", "Network", "Page"):
            self.send(domain + ".enable", session=session)
        page.navigate(url, timeout)
        return page

    def close(self):
        if self.proc.poll() is None:
            try:
                self.send("Browser.close", timeout=5)
            except CDPError:
                pass
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        for fd in (self._cmd_w,):
            try:
                os.close(fd)
            except OSError:
                pass
        self._reader.join(5)
        self.log.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Page:
    def __init__(self, browser, session, target):
        self.b, self.session, self.target = browser, session, target
        self.console = []     # {"level", "text", "source"}: console calls and log entries
        self.exceptions = []  # text of every uncaught exception
        self.requests = []    # URL of every request the page made
        self.loaded = threading.Event()
        self.t_navigate = None

    def _event(self, method, p):
        if method == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", a.get("type")))) for a in p.get("args", []))
            self.console.append({"level": p.get("type"), "text": text, "source": "console"})
        elif method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            exc = d.get("exception", {})
            self.exceptions.append("%s (%s:%s:%s)" % (exc.get("description") or d.get("text"), d.get("url", ""),
                                                      d.get("lineNumber"), d.get("columnNumber")))
        elif method == "Log.entryAdded":
            e = p.get("entry", {})
            self.console.append({"level": e.get("level"), "text": e.get("text", "") + (" " + e["url"] if e.get("url") else ""),
                                 "source": e.get("source")})
        elif method == "Network.requestWillBeSent":
            self.requests.append(p.get("request", {}).get("url", ""))
        elif method == "Page.loadEventFired":
            self.loaded.set()

    def send(self, method, params=None, timeout=30):
        return self.b.send(method, params, self.session, timeout)

    def navigate(self, url, timeout=30):
        self.loaded.clear()
        self.t_navigate = time.monotonic()
        r = self.send("Page.navigate", {"url": url})
        if r.get("errorText"):
            raise CDPError("cannot open %s: %s" % (url, r["errorText"]))
        if not self.loaded.wait(timeout):
            raise CDPError("%s did not load in %g s" % (url, timeout))

    def evaluate(self, expr, timeout=30):
        """The value of a JS expression (JSON-serialisable values only); raises on an exception."""
        r = self.send("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True}, timeout)
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise CDPError("%s: %s" % (expr[:80], d.get("exception", {}).get("description") or d.get("text")))
        return r.get("result", {}).get("value")

    def wait_for(self, expr, timeout=30, poll=0.02):
        """Waits until EXPR is truthy; returns the seconds since the navigation began (None on timeout)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.evaluate("!!(%s)" % expr):
                return time.monotonic() - self.t_navigate
            time.sleep(poll)
        return None

    def mouse_move(self, x, y):
        """Moves the mouse to (x, y), CSS pixels from the viewport's top left."""
        self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x, "y": y, "button": "none"})

    def click(self, x, y):
        for kind in ("mousePressed", "mouseReleased"):
            self.send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1})

    def screenshot(self, path, full_page=True, max_height=16000):
        """Saves a PNG of the page (the whole page, up to max_height CSS pixels)."""
        params = {"format": "png"}
        if full_page:
            m = self.send("Page.getLayoutMetrics")
            size = m.get("cssContentSize") or m["contentSize"]
            params.update(captureBeyondViewport=True,
                          clip={"x": 0, "y": 0, "width": size["width"], "height": min(size["height"], max_height), "scale": 1})
        data = self.send("Page.captureScreenshot", params, timeout=60)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))
        return path

    def errors(self):
        """Exceptions, console errors and assertions, and error log entries (CSP violations, failed loads)."""
        return self.exceptions + [c["text"] for c in self.console if c["level"] in ("error", "assert")]

    def offsite(self, folder):
        """Every request whose URL is not a file:// URL inside FOLDER."""
        prefix = pathlib.Path(folder).resolve().as_uri().rstrip("/") + "/"
        return [u for u in self.requests if not u.startswith(prefix)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("url", help="a file (opened as file://) or a URL")
    ap.add_argument("--ready", default="window.__reportReady === true", help="JS that is true once the page is ready")
    ap.add_argument("--ready-ms", default="window.__reportReadyMs",
                    help="JS giving the page's own time to ready in ms since navigation (performance.now()), or ''")
    ap.add_argument("--after", default="", help="JS to wait for after READY, before the evaluations and the screenshot")
    ap.add_argument("--eval", action="append", default=[], metavar="NAME=EXPR", help="a JS expression to report")
    ap.add_argument("--screenshot", help="save a full-page PNG here")
    ap.add_argument("--allow", help="folder whose file:// URLs the page may request (default: the page's folder)")
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--size", default="1280x900")
    ap.add_argument("--chromium", default=os.environ.get("CHROMIUM", "/usr/bin/chromium"))
    a = ap.parse_args()
    w, h = (int(v) for v in a.size.split("x"))
    out = {"url": a.url}
    rc = 0
    with Browser(a.chromium, (w, h)) as b:
        page = b.open(a.url, a.timeout)
        t = page.wait_for(a.ready, a.timeout)
        out["ready"] = t is not None
        out["ready_wall_ms"] = None if t is None else round(t * 1000, 1)
        if t is None:
            rc = 1
        elif a.ready_ms:
            out["ready_ms"] = page.evaluate(a.ready_ms)
        if t is not None and a.after:
            out["after"] = page.wait_for(a.after, a.timeout) is not None
            rc = rc if out["after"] else 1
        out["evals"] = {}
        for e in a.eval:
            name, _, expr = e.partition("=")
            try:
                out["evals"][name] = page.evaluate(expr)
            except CDPError as err:
                out["evals"][name] = {"exception": str(err)}
        if a.screenshot:
            out["screenshot"] = page.screenshot(a.screenshot)
        if "://" in a.url and not a.url.startswith("file://"):
            folder = None
        else:
            path = pathlib.Path(a.url[7:] if a.url.startswith("file://") else a.url).resolve()
            folder = a.allow or str(path.parent)
        out["errors"] = page.errors()
        out["console"] = page.console
        out["requests"] = page.requests
        out["offsite"] = page.offsite(folder) if folder else [u for u in page.requests]
    json.dump(out, sys.stdout, indent=1)
    print()
    return rc


if __name__ == "__main__":
    sys.exit(main())
