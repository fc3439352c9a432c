"""The live path: the chapters in JupyterLab, driven in a real browser (run by `make test`).

A JupyterLab server (the venv's, with jupyterlab-myst and the widgets manager) is started headless
on 127.0.0.1 at a free port with a random token, on a temporary copy of book/ (so that nothing the
browser does, autosave included, can change the chapters). Debian's chromium, through playwright,
opens each chapter with a live explorer (4, 5, 6, 11, 12 and 13) and checks, failing on the first
step that does not hold:

* the first screen renders its MyST markup (no raw ``{cite:p}``, ``{doc}``, ``{numref}``,
  ``{math}`` or ``:label:`` in the rendered markdown);
* Run All finishes without an error or a warning in any cell (no stderr output);
* the static explorer steps aside with its one line (no blank space, no failed request, no console
  error), and no cell shows a stray ``<function ...>`` value;
* the live explorer appears with its figure and does not redraw by itself (its starting values are
  on its sliders' grids, so the browser sends none back);
* moving one slider (``CHAPTERS``; its handle dragged with the mouse) recomputes and redraws the
  figure, with no error.

Screenshots of each chapter (first screen, explorer before and after the move) are left in
test-artifacts/lab/, with the server's log. The server is always stopped, its kernels with it.
Every wait has a timeout whose failure says which step did not finish (and leaves a screenshot).
The six chapters take about three minutes on an idle 2-core machine (their Run All alone
4-10 s each); ``RAILBEAM_LAB_CHAPTERS="04"`` runs only chapter 4.
"""

from __future__ import annotations

import functools
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest
from conftest import CHROMIUM, REPO_ROOT

ARTIFACTS = REPO_ROOT / "test-artifacts" / "lab"
#: chapter -> label of the slider the test moves
CHAPTERS = {
    "04_dispersion": "pad k_y [MN/m]",
    "05_forced_response": "pad k_y [MN/m]",
    "06_decay_rates": "pad k_z [MN/m]",
    "11_discrete_supports": "sleeper spacing [m]",
    "12_rail_dampers": "tuned mass [kg/m]",
    "13_rolling_noise": "train speed [km/h]",
}
#: RAILBEAM_LAB_CHAPTERS="04 11" limits the test to some chapters (default: all six)
SELECTED = [c for c in CHAPTERS if not os.environ.get("RAILBEAM_LAB_CHAPTERS", "").split()
            or c[:2] in os.environ["RAILBEAM_LAB_CHAPTERS"].split()]
SERVER_START_S = 90
RUN_ALL_S = 120
REDRAW_S = 60
#: MyST markup that must not be left raw in a rendered markdown cell
RAW_MYST = ("{cite:p}", "{cite:t}", "{doc}", "{numref}", "{eq}", "{math}", ":label:", "{func}")
#: JupyterLab settings for the test: no windowing (every cell is in the page), no news prompt
SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": '{"windowingMode": "none"}',
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings":
        '{"fetchNews": "false", "checkForUpdates": false}',
}


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _log_tail(path: Path, n: int = 30) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-n:])
    except OSError:
        return "(no log)"


def require_browser() -> None:
    """Fail (under `make test`, which sets RAILBEAM_REQUIRE_BOOK=1) or skip without chromium."""
    if not os.access(CHROMIUM, os.X_OK):
        required = os.environ.get("RAILBEAM_REQUIRE_BOOK") == "1"
        stop = functools.partial(pytest.fail, pytrace=False) if required else pytest.skip
        stop(f"{CHROMIUM} is missing: run `make browser` (apt-get install -y chromium)")


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """(base URL, token) of a JupyterLab server on a copy of book/, stopped afterwards."""
    require_browser()
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    for old in ARTIFACTS.glob("*.png"):
        old.unlink()
    work = tmp_path_factory.mktemp("lab")
    root = work / "book"
    shutil.copytree(REPO_ROOT / "book", root,
                    ignore=shutil.ignore_patterns(".ipynb_checkpoints", "_build"))
    settings = work / "settings"
    for name, text in SETTINGS.items():
        (settings / name).parent.mkdir(parents=True, exist_ok=True)
        (settings / name).write_text(text)
    port, token = _free_port(), secrets.token_hex(16)
    env = {**os.environ,
           "PYTHONPATH": os.pathsep.join([str(REPO_ROOT), os.environ.get("PYTHONPATH", "")]),
           "JUPYTERLAB_SETTINGS_DIR": str(settings),
           "JUPYTERLAB_WORKSPACES_DIR": str(work / "workspaces"),
           "JUPYTER_RUNTIME_DIR": str(work / "runtime"),
           "JUPYTER_CONFIG_DIR": str(work / "config"),
           "JUPYTER_DATA_DIR": str(work / "data"),
           "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--ServerApp.ip=127.0.0.1",
           f"--ServerApp.port={port}", "--ServerApp.port_retries=0",
           f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}"]
    if hasattr(os, "getuid") and os.getuid() == 0:
        cmd.append("--allow-root")
    log_path = ARTIFACTS / "jupyterlab.log"
    log = log_path.open("w")
    proc = subprocess.Popen(cmd, cwd=root, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + SERVER_START_S
        while True:
            if proc.poll() is not None:
                pytest.fail(f"JupyterLab exited with status {proc.returncode} before it served "
                            f"{base}; its log ends:\n{_log_tail(log_path)}", pytrace=False)
            try:
                with urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=5) as r:
                    if r.status == 200:
                        break
            except (urllib.error.URLError, OSError):
                pass
            if time.monotonic() > deadline:
                pytest.fail(f"JupyterLab did not answer on {base} within {SERVER_START_S} s; "
                            f"its log ends:\n{_log_tail(log_path)}", pytrace=False)
            time.sleep(0.5)
        yield base, token
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)  # the server shuts its kernels down
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=10)
        try:  # kernels left behind in the server's session, if any
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        log.close()


@pytest.fixture(scope="module")
def lab_context(lab, chromium_browser):
    """A browser context on the Lab server, with every request outside it blocked and recorded."""
    base, token = lab
    if chromium_browser is None:
        pytest.fail(f"{CHROMIUM} did not start", pytrace=False)
    context = chromium_browser.new_context(viewport={"width": 1280, "height": 1000})
    context.set_default_timeout(30_000)
    blocked: list[str] = []

    def route(r):
        url = r.request.url
        if url.startswith((base + "/", "data:", "blob:")) or url.startswith(
                base.replace("http", "ws") + "/"):
            r.continue_()
        else:
            blocked.append(url)
            r.abort("blockedbyclient")

    context.route("**/*", route)
    context.blocked = blocked
    try:
        yield context
    finally:
        context.close()


def _wait(page, predicate_js: str, timeout_s: float, what: str, arg=None):
    try:
        page.wait_for_function(predicate_js, arg=arg, timeout=timeout_s * 1000, polling=250)
    except Exception as exc:  # playwright's TimeoutError: say which step did not finish
        shot = ARTIFACTS / f"timeout-{int(time.time())}.png"
        page.screenshot(path=str(shot))
        pytest.fail(f"{what} (not within {timeout_s:.0f} s; screenshot {shot}): {exc}",
                    pytrace=False)


@pytest.mark.parametrize("chapter", SELECTED)
def test_chapter_runs_live_and_its_explorer_redraws_when_a_slider_moves(lab, lab_context,
                                                                        chapter):
    base, token = lab
    page = lab_context.new_page()
    console_errors: list[str] = []
    failed: list[str] = []
    page.on("console", lambda m: console_errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: console_errors.append(f"page error: {e}"))
    page.on("requestfailed", lambda r: failed.append(f"{r.url}: {r.failure}"))
    page.on("response", lambda r: failed.append(f"HTTP {r.status} {r.url}")
            if r.status >= 400 else None)
    try:
        # reset: a fresh workspace, only this chapter open
        page.goto(f"{base}/lab/tree/{chapter}.ipynb?token={token}&reset",
                  wait_until="load")
        _wait(page, "() => document.querySelectorAll('.jp-Notebook .jp-Cell').length > 5 && "
              "document.querySelector('.jp-Notebook-ExecutionIndicator') !== null", 60,
              f"{chapter}: the notebook did not open")
        # the kernel ready (the status bar says so) and the markdown rendered before Run All
        _wait(page, "() => document.body.innerText.includes('| Idle') && document"
              ".querySelectorAll('.jp-Notebook .jp-MarkdownCell.jp-mod-rendered').length > 2", 90,
              f"{chapter}: the kernel did not start or the markdown did not render")
        page.wait_for_timeout(500)
        page.screenshot(path=str(ARTIFACTS / f"{chapter}-1-first-screen.png"))
        raw = page.evaluate("""(raw) => Array.from(document.querySelectorAll(
              '.jp-MarkdownCell .jp-MarkdownOutput, .jp-MarkdownCell .jp-RenderedMarkdown'))
              .map(e => e.innerText).filter(t => raw.some(r => t.includes(r)))""",
                            list(RAW_MYST))
        assert not raw, f"{chapter}: MyST markup left raw in Lab: {raw[0][:300]!r}"

        # the stored output of the static explorer, as a reader finds it before running anything
        _check_static_explorer_steps_aside(page, chapter, "as stored")

        t0 = time.perf_counter()
        page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
        page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
        _wait(page, """() => {
              const ps = Array.from(document.querySelectorAll(
                '.jp-Notebook .jp-CodeCell .jp-InputArea-prompt')).map(p => p.textContent);
              const s = document.querySelector('.jp-Notebook-ExecutionIndicator');
              return ps.length > 0 && ps.every(p => /\\[\\d+\\]/.test(p)) &&
                     s && s.getAttribute('data-status') === 'idle'; }""", RUN_ALL_S,
              f"{chapter}: Run All did not finish")
        run_all_s = time.perf_counter() - t0
        errors = page.evaluate("""() => Array.from(document.querySelectorAll(
              '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]'))
              .map(e => e.innerText.slice(0, 400))""")
        assert not errors, f"{chapter}: error or warning output after Run All: {errors}"
        texts = page.evaluate("() => Array.from(document.querySelectorAll("
                              "'.jp-OutputArea-output')).map(e => e.innerText)")
        stray = [t for t in texts if "<function" in t]
        assert not stray, f"{chapter}: stray output {stray[0][:200]!r}"

        _check_static_explorer_steps_aside(page, chapter, "after Run All")

        live = page.locator(".jp-OutputArea-output .widget-vbox").last
        live.scroll_into_view_if_needed()
        _wait(page, "() => { const i = document.querySelectorAll("
              "'.jp-OutputArea-output .widget-image'); return i.length > 0 && "
              "i[i.length - 1].naturalWidth > 100; }", 60,
              f"{chapter}: the live explorer's figure did not appear")
        status = live.locator(".widget-html").last
        page.wait_for_timeout(1000)  # anything the browser would send back has arrived by now
        assert "move a control" in status.inner_text(), (
            f"{chapter}: the explorer redrew by itself after Run All ({status.inner_text()!r}):"
            " a starting value is off its slider's grid")
        page.screenshot(path=str(ARTIFACTS / f"{chapter}-2-explorer-before.png"))
        src_before = page.evaluate("() => { const i = document.querySelectorAll("
                                   "'.jp-OutputArea-output .widget-image');"
                                   " return i[i.length - 1].src; }")

        slider = live.locator(".widget-slider", has=page.locator(
            ".widget-label", has_text=CHAPTERS[chapter])).first
        readout_before = slider.locator(".widget-readout").inner_text()
        handle = slider.locator(".noUi-handle").first
        handle.scroll_into_view_if_needed()
        hb = handle.bounding_box()
        assert hb is not None, f"{chapter}: slider {CHAPTERS[chapter]!r} has no handle"
        x, y = hb["x"] + hb["width"] / 2, hb["y"] + hb["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + 20, y, steps=4)
        page.mouse.move(x + 40, y, steps=4)
        page.mouse.up()
        t1 = time.perf_counter()
        _wait(page, "(old) => { const i = document.querySelectorAll("
              "'.jp-OutputArea-output .widget-image'); const s = document.querySelectorAll("
              "'.jp-OutputArea-output .widget-vbox .widget-html');"
              " return i[i.length - 1].src !== old && s.length > 0 &&"
              " s[s.length - 1].innerText.includes('recomputed and redrawn'); }", REDRAW_S,
              f"{chapter}: the figure did not change after moving {CHAPTERS[chapter]!r}",
              arg=src_before)
        redraw_s = time.perf_counter() - t1
        readout_after = slider.locator(".widget-readout").inner_text()
        assert readout_after != readout_before, f"{chapter}: the slider did not move"
        page.wait_for_timeout(300)
        live.scroll_into_view_if_needed()
        page.screenshot(path=str(ARTIFACTS / f"{chapter}-3-explorer-after.png"))

        errors = page.evaluate("""() => Array.from(document.querySelectorAll(
              '.jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"]'))
              .map(e => e.innerText.slice(0, 400))""")
        assert not errors, f"{chapter}: error output after moving the slider: {errors}"
        mine = [e for e in console_errors if "plotly" in e.lower() or "railbeam" in e.lower()
                or "page error" in e]
        assert not mine, f"{chapter}: console errors: {mine}"
        assert not [f for f in failed if "plotly" in f or "_static" in f], failed
        assert not lab_context.blocked, f"requests outside the server: {lab_context.blocked}"
        print(f"\n{chapter}: Run All {run_all_s:.1f} s; {CHAPTERS[chapter]} "
              f"{readout_before} -> {readout_after}, redrawn in {redraw_s:.1f} s; "
              f"console errors {console_errors or 'none'}")
    finally:
        page.close()  # without saving (the copy is thrown away anyway); then stop its kernel
        _stop_kernels(base, token, f"{chapter}.ipynb")


def _check_static_explorer_steps_aside(page, chapter: str, when: str) -> None:
    """The static (Plotly) explorers show their one line in Lab: no blank space below them.

    The one beside the chapter's live explorer points to it; another (chapter 13's wheel
    explorer, which has no live twin) names the function to call instead."""
    static = page.locator(".jp-Notebook .railbeam-explorer")
    n = static.count()
    assert n >= 1, f"{chapter} ({when}): expected a static explorer output"
    live = 0
    for i in range(n):
        el = static.nth(i)
        el.scroll_into_view_if_needed()
        box = el.bounding_box()
        assert box is not None and box["height"] < 80, \
            f"{chapter} ({when}): static explorer {i} takes {box} in Lab (blank space)"
        text = el.inner_text()
        live += "live explorer below" in text
        assert "live explorer below" in text or "call the cell's function" in text, \
            f"{chapter} ({when}): {text!r}"
    assert live == 1, f"{chapter} ({when}): {live} static explorers point to a live one"


def _stop_kernels(base: str, token: str, path: str) -> None:
    """Shut down the sessions (and kernels) the server holds for a notebook."""
    import json

    headers = {"Authorization": f"token {token}"}
    try:
        with urllib.request.urlopen(urllib.request.Request(f"{base}/api/sessions",
                                                           headers=headers), timeout=10) as r:
            sessions = json.loads(r.read())
        for s in sessions:
            if s.get("path", "").endswith(path):
                req = urllib.request.Request(f"{base}/api/sessions/{s['id']}", method="DELETE",
                                             headers=headers)
                urllib.request.urlopen(req, timeout=20).close()
    except (urllib.error.URLError, OSError):
        pass  # the server is stopped at the end of the module anyway
