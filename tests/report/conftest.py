"""A headless browser for the report and procedure pages: Chromium (installed with apt-get when
missing and this runs as root; the tests skip otherwise) over a local HTTP server."""

from __future__ import annotations

import http.server
import json
import os
import shutil
import socketserver
import subprocess
import threading
from pathlib import Path

import pytest


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    if os.geteuid() == 0 and shutil.which("apt-get"):
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update", "-qq"], env=env, capture_output=True, timeout=600)
        subprocess.run(["apt-get", "install", "-y", "-qq", "chromium"], env=env,
                       capture_output=True, timeout=900)
        return shutil.which("chromium")
    return None


FRAME = """<!DOCTYPE html><html><body><pre id="result">pending</pre>
<iframe id="f" src="index.html" width="1200" height="900"></iframe>
<script>
const f = document.getElementById('f');
f.onload = () => {
  const d = f.contentDocument;
  const imgs = Array.from(d.images);
  const wait = () => {
    if (!imgs.every(i => i.complete)) { setTimeout(wait, 50); return; }
    const measure = () => { MEASURE };
    document.getElementById('result').textContent = JSON.stringify(measure());
  };
  wait();
};
</script></body></html>"""
"""A page that loads ``index.html`` in a frame, waits for its images and writes what the
JavaScript body MEASURE returns (it sees the frame's document ``d`` and its images ``imgs``)."""


class Browser:
    """``check(folder, measure)``: what the JavaScript ``measure`` (a function body over ``d``,
    the page's document, and ``imgs``, its loaded images) returns for ``folder/index.html``, as
    JSON; ``screenshot(folder, png, size)``: ``folder/index.html`` rendered to ``png``."""

    def __init__(self, exe: str):
        self.exe = exe

    def _run(self, folder: Path, args: list[str], path: str) -> str:
        class Quiet(http.server.SimpleHTTPRequestHandler):
            def __init__(self, *a, **k):
                super().__init__(*a, directory=str(folder), **k)

            def log_message(self, *a):
                pass

        with socketserver.TCPServer(("127.0.0.1", 0), Quiet) as srv:
            port = srv.server_address[1]
            th = threading.Thread(target=srv.serve_forever, daemon=True)
            th.start()
            try:
                cmd = [self.exe, "--headless", "--no-sandbox", "--disable-gpu",
                       "--disable-quic", "--no-first-run", "--disable-background-networking",
                       "--disable-component-update", "--disable-sync",
                       f"--user-data-dir={Path(folder) / '_chrome'}",
                       "--virtual-time-budget=20000", *args, f"http://127.0.0.1:{port}/{path}"]
                return subprocess.run(cmd, capture_output=True, text=True, timeout=180).stdout
            finally:
                srv.shutdown()

    def check(self, folder: Path, measure: str) -> dict:
        (Path(folder) / "_check.html").write_text(FRAME.replace("MEASURE", measure))
        dom = self._run(folder, ["--dump-dom"], "_check.html")
        start = dom.index('<pre id="result">') + len('<pre id="result">')
        return json.loads(dom[start : dom.index("</pre>", start)])

    def screenshot(self, folder: Path, png: Path, size=(1200, 2400)) -> Path:
        self._run(folder, [f"--screenshot={png}", f"--window-size={size[0]},{size[1]}",
                           "--hide-scrollbars"], "index.html")
        return png


@pytest.fixture(scope="session")
def browser():
    exe = _chromium()
    if exe is None:
        pytest.skip("no Chromium and no way to install it (needs root and apt-get)")
    return Browser(exe)
