"""End to end: the server on a free localhost port, driven by Debian's headless Chromium.

Opens the page, sees an image, teaches two objects in free text, sees the learner's replies
and its confidences change, reloads and finds the dialogue still there, and draws the DS
tree of the last utterance (``ds_grammar.tree_svg``). The screenshot is
saved under the test's temporary folder, and as ``docs/img/app.png`` when
``DSTTR_SCREENSHOT`` names a path.
"""

from __future__ import annotations

import os
import shutil
import socket
import tempfile
import threading
import time
from pathlib import Path

import pytest

from tests.tutoring.app.conftest import truthful

CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None or DRIVER is None,
    reason="Debian's chromium and chromium-driver are not installed (.ci/run installs them)")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def server(make_app):  # type: ignore[no-untyped-def]
    import uvicorn

    from tutoring.app.server import make_app as asgi_app

    port = _free_port()
    srv = uvicorn.Server(uvicorn.Config(asgi_app(make_app()), host="127.0.0.1", port=port,
                                        log_level="warning"))
    thread = threading.Thread(target=srv.run, daemon=True)
    thread.start()
    for _ in range(200):
        if srv.started:
            break
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}/"
    srv.should_exit = True
    thread.join(10)


@pytest.fixture
def browser():  # type: ignore[no-untyped-def]
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = str(CHROMIUM)
    profile = tempfile.mkdtemp(prefix="dsttr-chromium-")
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage",
                 f"--user-data-dir={profile}", "--window-size=1500,1000"):
        opts.add_argument(flag)
    driver = webdriver.Chrome(service=Service(str(DRIVER)), options=opts)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()
    shutil.rmtree(profile, ignore_errors=True)


def _wait(driver, check, timeout: float = 60.0):  # type: ignore[no-untyped-def]
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(driver, timeout).until(lambda d: check(d))


_TURNS_JS = """return [...document.querySelectorAll('#turns li')].map(li => [
  li.classList.contains('T') ? 'T' : 'L', li.querySelector('.text').textContent,
  [...li.querySelectorAll('.act')].map(a => a.textContent)]);"""
_CONFIDENCES_JS = """return Object.fromEntries([...document.querySelectorAll('#confidences .row')]
  .map(r => [r.dataset.concept, r.querySelector('.p').textContent]));"""


def _turns(driver) -> list[tuple[str, str, list[str]]]:  # type: ignore[no-untyped-def]
    """The turns on the page, read in one go (the page may redraw between reads)."""
    return [(w, t, list(a)) for w, t, a in driver.execute_script(_TURNS_JS)]


def _confidences(driver) -> dict[str, str]:  # type: ignore[no-untyped-def]
    return dict(driver.execute_script(_CONFIDENCES_JS))


def _teach(driver, truth: dict[str, str]) -> None:  # type: ignore[no-untyped-def]
    from selenium.webdriver.common.by import By

    for _ in range(8):
        if not driver.find_element(By.ID, "text").is_enabled():
            return
        turns = _turns(driver)
        learner = [t for t in turns if t[0] == "L"]
        text = truthful(learner[-1][2] if learner else [], truth)
        box = driver.find_element(By.ID, "text")
        box.send_keys(text)
        driver.find_element(By.ID, "send").click()
        _wait(driver, lambda d: len(_turns(d)) > len(turns))
    raise AssertionError("the dialogue did not end")


def test_teach_two_objects_in_the_browser(server, browser, source, tmp_path) -> None:  # type: ignore[no-untyped-def]
    from selenium.webdriver.common.by import By

    browser.get(server)
    _wait(browser, lambda d: d.execute_script(
        "const i = document.getElementById('object-image'); return i.complete && i.naturalWidth > 0"))
    _wait(browser, lambda d: len(_turns(d)) >= 1)
    assert _turns(browser)[0][0] == "L"  # the learner opens (learner initiative)
    _teach(browser, source.train[0][1])
    first = _confidences(browser)
    assert source.train[0][1]["color"] in first
    browser.find_element(By.ID, "next-object").click()
    _wait(browser, lambda d: len(_turns(d)) >= 1 and d.find_element(By.ID, "text").is_enabled())
    _teach(browser, source.train[1][1])
    second = _confidences(browser)
    assert any(second.get(k) != v for k, v in first.items()), (first, second)
    before = _turns(browser)
    assert any(t[0] == "T" for t in before) and any(t[0] == "L" for t in before)
    browser.refresh()
    _wait(browser, lambda d: len(_turns(d)) == len(before))
    assert _turns(browser) == before
    assert "objects" not in browser.find_element(By.ID, "objects-seen").text
    assert browser.find_element(By.ID, "objects-seen").text == "2"
    browser.find_element(By.ID, "show-tree").click()  # the DS tree of the last utterance
    _wait(browser, lambda d: d.execute_script(
        "return document.querySelectorAll('#tree svg g[data-address]').length") > 0)
    shot = tmp_path / "app.png"
    browser.save_screenshot(str(shot))
    assert shot.stat().st_size > 10_000
    target = os.environ.get("DSTTR_SCREENSHOT")
    if target:
        Path(target).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, target)
