#!/usr/bin/env python3
"""The HTML view in a real browser: `isopart match --html` writes a page, headless
Chromium opens it from the file system (DevTools protocol over a pipe), and the test
fails on any console error, warning or uncaught exception, when either 3D canvas is
blank (pixel variance of its screenshot), when the legend or a view's scale bar is
missing, when the scan's vertices are not coloured through the map (too few distinct
colours), or when turning one view does not turn the other alike. The screenshot is kept
as an artefact.

usage: check_html_view.py ISOPART MESH OUTDIR    (exit 77 = skipped: no browser)"""
import base64
import fcntl
import json
import os
import select
import shutil
import struct
import subprocess
import sys
import time
import zlib

SKIP = 77


def decode_png(data):
    """RGBA or RGB 8-bit PNG -> (width, height, channels, rows of bytes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, chunks, header = 8, [], None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at : at + 8])
        body = data[at + 8 : at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            chunks.append(body)
        at += 12 + length
    width, height, depth, color_type, _, _, interlace = header
    assert depth == 8 and interlace == 0 and color_type in (2, 6), header
    channels = 4 if color_type == 6 else 3
    raw = zlib.decompress(b"".join(chunks))
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append(bytes(line))
        previous = line
    return width, height, channels, rows


def luminance_variance(width, height, channels, rows):
    values = []
    for row in rows:
        for x in range(0, width * channels, channels):
            values.append(0.299 * row[x] + 0.587 * row[x + 1] + 0.114 * row[x + 2])
    mean = sum(values) / len(values)
    return sum((v - mean) ** 2 for v in values) / len(values)


class Browser:
    """Chromium driven through --remote-debugging-pipe (fd 3 in, fd 4 out, NUL-framed)."""

    def __init__(self, executable, profile):
        to_browser_read, self.to_browser = os.pipe()
        self.from_browser, from_browser_write = os.pipe()
        args = [executable, "--headless", "--no-sandbox", "--remote-debugging-pipe",
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-gpu-sandbox",
                "--disable-dev-shm-usage",
                "--no-first-run", "--no-default-browser-check", "--disable-extensions",
                f"--user-data-dir={profile}", "--window-size=1280,900", "about:blank"]

        def wire():  # in the child: the pipe ends at fds 3 and 4, copied via fds >= 10
            reading = fcntl.fcntl(to_browser_read, fcntl.F_DUPFD, 10)
            writing = fcntl.fcntl(from_browser_write, fcntl.F_DUPFD, 10)
            os.dup2(reading, 3)
            os.dup2(writing, 4)

        self.process = subprocess.Popen(args, preexec_fn=wire, close_fds=False,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        os.close(to_browser_read)
        os.close(from_browser_write)
        self.buffer, self.next_id, self.events = b"", 0, []

    def send(self, method, params=None, session=None, timeout=20):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            for reply in self.read(deadline):
                if reply.get("id") == self.next_id:
                    if "error" in reply:
                        raise RuntimeError(f"{method}: {reply['error']}")
                    return reply["result"]

    def read(self, deadline):
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            raise TimeoutError("no answer from the browser")
        ready, _, _ = select.select([self.from_browser], [], [], remaining)
        if not ready:
            raise TimeoutError("no answer from the browser")
        chunk = os.read(self.from_browser, 1 << 20)
        if not chunk:
            raise ConnectionError("the browser closed its pipe")
        self.buffer += chunk
        *messages, self.buffer = self.buffer.split(b"\0")
        replies = []
        for text in messages:
            message = json.loads(text)
            if "method" in message:
                self.events.append(message)
            replies.append(message)
        return replies

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self.process.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


def problems_in(events):
    """Console errors and warnings, uncaught exceptions and error log entries."""
    found = []
    for event in events:
        method, params = event["method"], event.get("params", {})
        if method == "Runtime.consoleAPICalled" and params["type"] in ("error", "warning", "assert"):
            found.append(params["type"] + ": " + " ".join(str(a.get("value", a.get("description")))
                                                          for a in params["args"]))
        elif method == "Runtime.exceptionThrown":
            details = params["exceptionDetails"]
            found.append("exception: " + details.get("exception", {}).get("description", details["text"]))
        elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
            found.append("log: " + params["entry"]["text"])
    return found


def page_elements(browser, session, evaluate, scan_box):
    """The legend, both scale bars, the scan's per-vertex colours and the linked views."""
    found = []
    legend = evaluate("document.querySelectorAll('#legend li').length") or 0
    if legend < 4:
        found.append(f"the legend has {legend} entries, not the 5 written")
    for view in ("scan", "hit"):
        bar = json.loads(evaluate(
            f"JSON.stringify((function () {{ var b = document.getElementById('{view}-scale');"
            " if (!b) return null; return [b.querySelector('.bar').getBoundingClientRect().width,"
            " b.querySelector('.length').textContent]; })())") or "null")
        if not bar or not bar[0] > 5 or "units" not in bar[1]:
            found.append(f"the {view} view has no scale bar ({bar!r})")
    colours = evaluate(
        "(function () { var v = window.isopartViews; if (!v || !v.scan.surface) return 0;"
        " var c = v.scan.surface.geometry.attributes.color.array, seen = {};"
        " for (var i = 0; i < c.length; i += 3) seen[c[i] + ',' + c[i + 1] + ',' + c[i + 2]] = 1;"
        " return Object.keys(seen).length; })()") or 0
    if colours < 200:
        found.append(f"the scan shows {colours} distinct colours, not one per mapped vertex")
    # Drag across the scan's view: the hit's view must turn to the same direction.
    left, top, width, height = scan_box
    x, y = left + width / 2, top + height / 2
    for kind, dx in (("mousePressed", 0), ("mouseMoved", 60), ("mouseMoved", 140),
                     ("mouseReleased", 140)):
        browser.send("Input.dispatchMouseEvent",
                     {"type": kind, "x": x + dx, "y": y + dx / 4, "button": "left",
                      "buttons": 0 if kind == "mouseReleased" else 1, "clickCount": 1},
                     session=session)
    directions = json.loads(evaluate(
        "JSON.stringify((function () { var v = window.isopartViews; if (!v) return null;"
        " return ['scan', 'hit'].map(function (n) { var c = v[n].camera, t = v[n].controls.target;"
        " var d = c.position.clone().sub(t).normalize(); return [d.x, d.y, d.z]; }); })())")
        or "null")
    if not directions:
        found.append("the views cannot be read")
    else:
        (a, b) = directions
        if a[2] > 0.99:
            found.append(f"dragging did not turn the scan's view ({a})")
        if sum(p * q for p, q in zip(a, b)) < 0.999:
            found.append(f"the hit's view did not follow the scan's ({a} against {b})")
    return found


def open_page(browser, page, screenshot):
    """Loads `page` in a new tab; returns (problems, luminance variance of each canvas)."""
    first_event = len(browser.events)
    target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})[
        "sessionId"]
    for domain in ("Page", "Runtime", "Log"):
        browser.send(domain + ".enable", session=session)
    browser.send("Emulation.setDeviceMetricsOverride",
                 {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False},
                 session=session)
    browser.send("Page.navigate", {"url": "file://" + page}, session=session)

    def evaluate(expression):
        return browser.send("Runtime.evaluate", {"expression": expression, "returnByValue": True},
                            session=session)["result"].get("value")

    deadline, rendered = time.monotonic() + 15, None
    while time.monotonic() < deadline and rendered is None:
        if evaluate("document.readyState") == "complete":
            rendered = evaluate("document.body.getAttribute('data-rendered')") or "no"
        else:
            time.sleep(0.1)
    time.sleep(0.3)  # let the compositor present the first frames
    boxes = json.loads(evaluate(
        "JSON.stringify(['scan-canvas','hit-canvas'].map(function (id) {"
        " var r = document.getElementById(id).getBoundingClientRect();"
        " return [r.left, r.top, r.width, r.height]; }))"))
    shot = base64.b64decode(browser.send("Page.captureScreenshot", {"format": "png"},
                                         session=session)["data"])
    with open(screenshot, "wb") as f:
        f.write(shot)  # the artefact: the whole page
    # Each canvas's own screenshot, at half scale (enough for a variance, quick to decode).
    variances = {}
    for name, (left, top, w, h) in zip(("scan", "hit"), boxes):
        clip = {"x": left + 2, "y": top + 2, "width": w - 4, "height": h - 4, "scale": 0.5}
        canvas_shot = base64.b64decode(browser.send(
            "Page.captureScreenshot", {"format": "png", "clip": clip}, session=session)["data"])
        variances[name] = luminance_variance(*decode_png(canvas_shot))
    elements = page_elements(browser, session, evaluate, boxes[0])
    browser.send("Target.closeTarget", {"targetId": target})
    problems = problems_in(browser.events[first_event:]) + elements
    if rendered != "1":
        problems.append(f"the page did not finish showing its hit (data-rendered = {rendered!r})")
    for name, variance in variances.items():
        if variance < 20:
            problems.append(f"the {name} canvas is blank (luminance variance {variance:.1f})")
    return problems, variances


def main():
    isopart, mesh, outdir = sys.argv[1:4]
    os.makedirs(outdir, exist_ok=True)
    page = os.path.abspath(os.path.join(outdir, "html_view_match.html"))
    subprocess.run([isopart, "match", mesh, mesh, "--html", page], check=True,
                   stdout=subprocess.DEVNULL)
    print(f"page {page}: {os.path.getsize(page) / 1e6:.2f} MB")
    # A control the check must fail: the same page with its first mesh's data corrupted.
    with open(page, encoding="utf-8") as f:
        html = f.read()
    broken = page.replace(".html", "_broken.html")
    with open(broken, "w", encoding="utf-8") as f:
        f.write(html.replace('"positions":"', '"positions":"!', 1))

    executable = shutil.which("chromium") or shutil.which("chromium-browser")
    if not executable:
        print("SKIPPED: no chromium on PATH (scripts/install-deps installs Debian's chromium)")
        return SKIP
    profile = os.path.join(outdir, "chromium-profile")
    shutil.rmtree(profile, ignore_errors=True)
    browser = Browser(executable, profile)
    try:
        try:
            version = browser.send("Browser.getVersion", timeout=30)["product"]
        except (TimeoutError, ConnectionError) as e:
            print(f"SKIPPED: chromium did not start ({e})")
            return SKIP
        print(f"{version} (headless, --no-sandbox, SwiftShader WebGL)")
        screenshot = os.path.join(outdir, "html_view_match.png")
        problems, variances = open_page(browser, page, screenshot)
        print(f"screenshot {screenshot}; canvas luminance variance: scan {variances['scan']:.0f}, "
              f"hit {variances['hit']:.0f}")
        control, _ = open_page(browser, broken, broken.replace(".html", ".png"))
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)
    failures = ["page: " + p for p in problems]
    print("control (corrupted data) caught:", "; ".join(control) or "nothing")
    if not any(p.startswith("exception") for p in control) or not any("blank" in p for p in control):
        failures.append("the corrupted control page was not caught as an exception and blank canvas")
    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
