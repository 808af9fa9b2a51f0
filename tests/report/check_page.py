#!/usr/bin/env python3
"""Checks a run's index.html the way a reader's browser sees it: headless Chromium, offline.

    check_page.py [--chromium PATH] [--timeout SECONDS] [--quiet] PAGE.html

Fails (exit 1) unless
  * the page logs no console errors while loading: console.error/assert calls, uncaught
    exceptions and browser log entries of level "error" (a missing image shows up there as
    "Failed to load resource: net::ERR_FILE_NOT_FOUND"),
  * every <img> has finished loading with naturalWidth > 0 and naturalHeight > 0, and, where it
    declares width/height attributes, its natural size equals them (the page's layout promise),
  * at least one <table> exists,
and, read statically with Python's html.parser before the browser starts, unless
  * the file starts with <!DOCTYPE html>, has <html lang>, <meta charset="utf-8"> and a non-empty
    <title>, and every non-void element is closed in order (the page generator closes them all),
  * it loads nothing from outside its folder: no <script>, no <link>, no src= on http(s)/"//"
    URLs, no url(...) outside the folder in its styles (links with <a href> may point anywhere),
  * every local src= and <a href> (not "#anchors") names a file that exists.
Exit 2: bad usage or the page file is missing; exit 77 (the Automake "skipped" code): no Chromium.

How: Chromium runs with --headless=new --remote-debugging-pipe, which speaks the DevTools
protocol (CDP) as NUL-terminated JSON over file descriptors 3 (commands to the browser) and 4
(replies and events), so plain Python 3 drives it: no Node, puppeteer or websocket module. The
script creates a page target, attaches to it (flatten mode: one pipe, messages carry a
sessionId), enables Runtime, Log and Page, navigates to the file:// URL, waits for
Page.loadEventFired, then evaluates a small expression that waits for every image to settle and
reports their sizes and the table count. Console errors are collected from Runtime.consoleAPICalled
(type error/assert), Runtime.exceptionThrown and Log.entryAdded (level error) up to that point.

Robustness: a fresh temporary profile per run (--user-data-dir, removed afterwards), no first-run
UI, extensions, sync or background networking; one deadline (--timeout, default 30 s) covers the
whole exchange; Chromium runs in its own process group and is closed through Browser.close, then
killed with its group if it lingers. Chromium's own stderr (D-Bus and GPU chatter on a server) is
kept in a temporary log and printed only when the browser fails. Runtime: 2-4 s on a shared
2-core machine, nearly all of it Chromium's start.
"""

import argparse
import fcntl
import html.parser
import json
import os
import pathlib
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.parse

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}
SKIP = 77


# ---------------------------------------------------------------------------------------------
# Static checks.

class Structure(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.problems = []
        self.stack = []
        self.doctype = None
        self.first_thing = None
        self.html_lang = False
        self.charset = False
        self.title = None
        self.in_title = False
        self.in_style = False
        self.styles = []
        self.local_refs = []  # (attribute, value)

    def problem(self, msg):
        line, col = self.getpos()
        self.problems.append(f"line {line}:{col + 1}: {msg}")

    def handle_decl(self, decl):
        if self.first_thing is None:
            self.first_thing = "doctype"
        self.doctype = decl

    def handle_starttag(self, tag, attrs):
        if self.first_thing is None:
            self.first_thing = tag
        a = dict(attrs)
        if tag == "html" and a.get("lang"):
            self.html_lang = True
        if tag == "meta" and (a.get("charset") or "").lower() == "utf-8":
            self.charset = True
        if tag == "title":
            self.in_title, self.title = True, ""
        if tag == "style":
            self.in_style = True
        if tag == "script":
            self.problem("<script> present: the page must work without scripts")
        if tag == "link":
            self.problem(f"<link href={a.get('href')!r}>: stylesheets and icons must be inline")
        for name in ("src", "srcset", "poster", "data"):
            if name in a:
                self.check_resource(tag, name, a[name] or "")
        if tag == "a" and "href" in a:
            href = a["href"] or ""
            if not href.startswith("#") and not external(href):
                self.local_refs.append(("href", href))
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID and self.stack and self.stack[-1][0] == tag:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            self.problem(f"end tag </{tag}> of a void element")
            return
        if not self.stack:
            self.problem(f"</{tag}> closes nothing")
            return
        open_tag, pos = self.stack[-1]
        if open_tag != tag:
            self.problem(f"</{tag}> closes <{open_tag}> opened at line {pos[0]}")
            return
        self.stack.pop()
        if tag == "title":
            self.in_title = False
        if tag == "style":
            self.in_style = False

    def handle_data(self, data):
        if self.in_title:
            self.title += data
        if self.in_style:
            self.styles.append(data)

    def check_resource(self, tag, name, value):
        if external(value) or value.startswith("//"):
            self.problem(f"<{tag} {name}={value!r}> loads from outside the page's folder")
        elif not value.startswith("data:"):
            self.local_refs.append((name, value))


def external(url):
    return urllib.parse.urlsplit(url).scheme in ("http", "https", "ftp", "ws", "wss") or url.startswith("//")


def static_problems(page):
    text = page.read_text(encoding="utf-8")
    s = Structure()
    s.feed(text)
    s.close()
    problems = list(s.problems)
    if not text.lstrip().lower().startswith("<!doctype html>"):
        problems.append("the file does not start with <!DOCTYPE html>")
    if not s.html_lang:
        problems.append("<html> has no lang attribute")
    if not s.charset:
        problems.append('no <meta charset="utf-8">')
    if not (s.title or "").strip():
        problems.append("no non-empty <title>")
    for tag, pos in s.stack:
        problems.append(f"<{tag}> opened at line {pos[0]} is never closed")
    for style in s.styles:
        for chunk in style.split("url(")[1:]:
            target = chunk.split(")", 1)[0].strip().strip("'\"")
            if external(target) or target.startswith("//"):
                problems.append(f"stylesheet loads url({target}) from outside the page's folder")
    for name, ref in s.local_refs:
        parts = urllib.parse.urlsplit(ref)
        if parts.scheme and parts.scheme != "file":
            continue  # mailto: and the like
        target = (page.parent / urllib.parse.unquote(parts.path)).resolve()
        if parts.path and not target.exists():
            problems.append(f"{name}={ref!r} names a missing file ({target})")
    return problems


# ---------------------------------------------------------------------------------------------
# The browser over --remote-debugging-pipe.

class Browser:
    def __init__(self, chromium, deadline):
        self.deadline = deadline
        self.profile = tempfile.mkdtemp(prefix="check_page_profile_")
        self.log = tempfile.TemporaryFile(mode="w+")
        # Chromium reads commands on fd 3 and writes replies and events on fd 4.
        cmd_r, self.cmd_w = os.pipe()
        self.res_r, res_w = os.pipe()

        def child_fds():
            # Park both ends above 10 first, so that moving one onto 3 or 4 cannot overwrite the
            # other wherever the parent happened to get them; then 3 and 4 (pass_fds keeps those
            # two open when subprocess closes the rest after this function).
            cmd, res = fcntl.fcntl(cmd_r, fcntl.F_DUPFD, 10), fcntl.fcntl(res_w, fcntl.F_DUPFD, 10)
            os.dup2(cmd, 3)
            os.dup2(res, 4)

        args = [chromium, "--headless=new", "--disable-gpu", "--no-sandbox", "--remote-debugging-pipe",
                f"--user-data-dir={self.profile}", "--no-first-run", "--no-default-browser-check",
                "--disable-extensions", "--disable-sync", "--disable-background-networking",
                "--disable-component-update", "--disable-default-apps", "--mute-audio",
                "about:blank"]
        self.proc = subprocess.Popen(args, pass_fds=(3, 4), preexec_fn=child_fds,
                                     stdin=subprocess.DEVNULL, stdout=self.log, stderr=self.log,
                                     start_new_session=True)
        os.close(cmd_r)
        os.close(res_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []

    def send(self, method, params=None, session=None):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self.cmd_w, data)
            data = data[n:]
        return self.next_id

    def receive(self):
        """The next message, or an exception at the deadline or when Chromium closes the pipe."""
        while b"\0" not in self.buffer:
            left = self.deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("Chromium did not answer before the deadline")
            ready, _, _ = select.select([self.res_r], [], [], left)
            if ready:
                chunk = os.read(self.res_r, 1 << 16)
                if not chunk:
                    raise ConnectionError("Chromium closed the DevTools pipe")
                self.buffer += chunk
        msg, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, params=None, session=None):
        """Sends a command and returns its result; events arriving meanwhile are kept."""
        want = self.send(method, params, session)
        while True:
            msg = self.receive()
            if msg.get("id") == want:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def wait_for(self, method, session):
        for i, ev in enumerate(self.events):
            if ev.get("method") == method and ev.get("sessionId") == session:
                return self.events.pop(i)
        while True:
            msg = self.receive()
            if "method" in msg:
                if msg["method"] == method and msg.get("sessionId") == session:
                    return msg
                self.events.append(msg)

    def chromium_log(self):
        self.log.seek(0)
        return self.log.read()

    def close(self):
        try:
            if self.proc.poll() is None:
                try:
                    self.send("Browser.close")
                    self.proc.wait(timeout=5)
                except (OSError, subprocess.TimeoutExpired):
                    pass
            if self.proc.poll() is None:
                os.killpg(self.proc.pid, signal.SIGKILL)  # our own process group only
                self.proc.wait(timeout=5)
        finally:
            for fd in (self.cmd_w, self.res_r):
                try:
                    os.close(fd)
                except OSError:
                    pass
            shutil.rmtree(self.profile, ignore_errors=True)


# Waits until every image has settled (loaded or failed), then reports what the reader sees.
PROBE = """
(async () => {
  const imgs = [...document.images];
  await Promise.all(imgs.map(img => img.complete ? null : new Promise(done => {
    img.addEventListener('load', done, {once: true});
    img.addEventListener('error', done, {once: true});
  })));
  return JSON.stringify({
    tables: document.querySelectorAll('table').length,
    images: imgs.map(img => ({src: img.getAttribute('src'), w: img.naturalWidth, h: img.naturalHeight,
                              attr_w: img.getAttribute('width'), attr_h: img.getAttribute('height')}))
  });
})()
"""


def console_errors(events, session):
    out = []
    for ev in events:
        if ev.get("sessionId") != session:
            continue
        p = ev.get("params", {})
        if ev["method"] == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            args = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            out.append(f"console.{p['type']}: {args}")
        elif ev["method"] == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            out.append(f"uncaught exception: {d.get('exception', {}).get('description') or d.get('text')}")
        elif ev["method"] == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            e = p["entry"]
            out.append(f"{e.get('source', 'log')} error: {e.get('text')} {e.get('url', '')}".rstrip())
    return out


def browser_problems(page, chromium, timeout):
    browser = Browser(chromium, time.monotonic() + timeout)
    try:
        target = browser.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Runtime", "Log", "Page"):
            browser.call(f"{domain}.enable", session=session)
        nav = browser.call("Page.navigate", {"url": page.as_uri()}, session=session)
        if nav.get("errorText"):
            return [f"navigation failed: {nav['errorText']}"], {}
        browser.wait_for("Page.loadEventFired", session)
        result = browser.call("Runtime.evaluate", {"expression": PROBE, "awaitPromise": True,
                                                   "returnByValue": True}, session=session)
        if "exceptionDetails" in result:
            return [f"probe failed: {result['exceptionDetails']}"], {}
        report = json.loads(result["result"]["value"])
        problems = console_errors(browser.events, session)
        if report["tables"] < 1:
            problems.append("no <table> on the page")
        for img in report["images"]:
            if img["w"] <= 0 or img["h"] <= 0:
                problems.append(f"<img src={img['src']!r}> did not load (natural size {img['w']} x {img['h']})")
            elif (img["attr_w"] is not None and img["attr_w"] != str(img["w"])) or \
                 (img["attr_h"] is not None and img["attr_h"] != str(img["h"])):
                problems.append(f"<img src={img['src']!r}> declares {img['attr_w']} x {img['attr_h']} "
                                f"but its file is {img['w']} x {img['h']}")
        return problems, report
    except (TimeoutError, ConnectionError, RuntimeError, OSError) as e:
        log = browser.chromium_log().strip().splitlines()[-20:]
        return [f"browser: {e}"] + [f"  chromium: {line}" for line in log], {}
    finally:
        browser.close()


def find_chromium(given):
    if given:
        return given if os.access(given, os.X_OK) else None
    for name in (os.environ.get("CHROMIUM"), "chromium", "chromium-browser", "google-chrome"):
        if name:
            path = shutil.which(name)
            if path:
                return path
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("page", type=pathlib.Path)
    ap.add_argument("--chromium", help="browser binary (default: $CHROMIUM, then chromium on PATH)")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds for the whole browser exchange")
    ap.add_argument("--quiet", action="store_true", help="print only problems")
    args = ap.parse_args()
    page = args.page.resolve()
    if not page.is_file():
        print(f"check_page: {args.page}: no such file", file=sys.stderr)
        return 2
    chromium = find_chromium(args.chromium)
    if not chromium:
        print("check_page: SKIPPED: no Chromium found (install Debian's chromium or pass --chromium)",
              file=sys.stderr)
        return SKIP
    start = time.monotonic()
    problems = static_problems(page)
    browser, report = browser_problems(page, chromium, args.timeout)
    problems += browser
    seconds = time.monotonic() - start
    if problems:
        print(f"check_page: {page}: FAILED ({len(problems)} problems, {seconds:.1f} s)")
        for p in problems:
            print(f"  - {p}")
        return 1
    if not args.quiet:
        print(f"check_page: {page}: ok: {report.get('tables', 0)} tables, {len(report.get('images', []))} "
              f"images loaded, no console errors ({seconds:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
