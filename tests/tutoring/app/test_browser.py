"""End to end: the server on a free localhost port, driven by Debian's headless Chromium.

A person opens the page, sees the object's image (checked to be the image whose labels the
test answers from), teaches two objects in free text, asks the agent a question and sees its
reply, sees the confidences about the object change as it learns, sees a turn that does not
parse marked with the word that failed, has a broken photo refused in the middle of a
dialogue, uploads a photo and teaches a colour word the lexicon lacks, reloads the page and
finds the dialogue and the agent's mind still there, draws the DS tree of the last
utterance (``ds_grammar.tree_svg``), and opens the agent by its id (``/?agent=ID``) in a
browser that never saw it. The screenshot is saved under the test's temporary folder, and
as ``docs/img/app.png`` when ``DSTTR_SCREENSHOT`` names that path. Smaller tests: the page
behind the access token, the learning curve after 10 objects, and a new agent of another
condition made from the page.

Every wait is explicit (Selenium's ``WebDriverWait`` on a condition of the page), with
timeouts generous enough for a loaded two-core machine; a wait that runs out says what the
page showed.
"""

from __future__ import annotations

import os
import shutil
import socket
import tempfile
import threading
import time
import urllib.request
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tutoring.app.warm import truthful_reply as truthful

CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")
if (CHROMIUM is None or DRIVER is None) and os.environ.get("CI"):
    raise RuntimeError("CI must run the browser test: .ci/run installs Debian's chromium and "
                       "chromium-driver, but they are not on PATH")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None or DRIVER is None,
    reason="Debian's chromium and chromium-driver are not installed (.ci/run installs them)")

WAIT = 120.0
"""Seconds any one wait may take (a cold realiser on a loaded machine is slow)."""
NEW_COLOUR = "pink"
"""A colour word our lexicon lacks, taught through the page."""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def serve(make_app):  # type: ignore[no-untyped-def]
    """Start the server on a free localhost port (``token``: required on every request)."""
    import uvicorn

    from tutoring.app.server import make_app as asgi_app

    running: list[tuple[Any, threading.Thread]] = []

    def start(token: str | None = None) -> str:
        port = _free_port()
        srv = uvicorn.Server(uvicorn.Config(asgi_app(make_app(), token=token), host="127.0.0.1",
                                            port=port, log_level="warning"))
        thread = threading.Thread(target=srv.run, daemon=True)
        thread.start()
        running.append((srv, thread))
        deadline = time.monotonic() + WAIT
        while not srv.started:  # uvicorn offers no event to wait on; poll with a deadline
            assert thread.is_alive() and time.monotonic() < deadline, "the server did not start"
            time.sleep(0.05)
        return f"http://127.0.0.1:{port}/"

    yield start
    for srv, thread in running:
        srv.should_exit = True
        thread.join(10)


@pytest.fixture
def server(serve):  # type: ignore[no-untyped-def]
    return serve()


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
                 f"--user-data-dir={profile}", "--window-size=1500,1150"):
        opts.add_argument(flag)
    driver = webdriver.Chrome(service=Service(str(DRIVER)), options=opts)
    driver.set_page_load_timeout(WAIT)
    driver.set_script_timeout(WAIT)
    yield driver
    driver.quit()
    shutil.rmtree(profile, ignore_errors=True)


_TURNS_JS = """return [...document.querySelectorAll('#turns li')].map(li => [
  li.classList.contains('T') ? 'T' : 'L', li.querySelector('.text').textContent,
  [...li.querySelectorAll('.act')].map(a => a.textContent),
  li.classList.contains('failed'), (li.querySelector('.note') || {}).textContent || '']);"""
_CONFIDENCES_JS = """return Object.fromEntries([...document.querySelectorAll('#confidences .row')]
  .map(r => [r.dataset.concept, r.querySelector('.p').textContent]));"""
_IMAGE_JS = """const i = document.getElementById('object-image');
return i.complete && i.naturalWidth > 0 && i.getBoundingClientRect().width >= 200 ? i.src : null;"""

Turn = tuple[str, str, list[str], bool, str]
"""A turn on the page: speaker, text, speech acts, marked as failed, note."""


def _turns(driver: Any) -> list[Turn]:
    """The turns on the page, read in one go (the page may redraw between reads)."""
    return [(w, t, list(a), bool(f), n) for w, t, a, f, n in driver.execute_script(_TURNS_JS)]


def _confidences(driver: Any) -> dict[str, float]:
    return {w: float(p) for w, p in driver.execute_script(_CONFIDENCES_JS).items()}


def _text(driver: Any, ident: str) -> str:
    return str(driver.execute_script(f"return document.getElementById('{ident}').textContent"))


def _wait(driver: Any, check: Callable[[Any], Any], what: str) -> Any:
    """``check(driver)`` once it is true, else a failure naming ``what`` and the page's state."""
    from selenium.common.exceptions import TimeoutException
    from selenium.webdriver.support.ui import WebDriverWait

    try:
        return WebDriverWait(driver, WAIT, poll_frequency=0.05).until(check)
    except TimeoutException:
        raise AssertionError(f"waited {WAIT:.0f} s for {what}; status "
                             f"{_text(driver, 'status')!r}, turns {_turns(driver)}") from None


def _image_src(driver: Any) -> str | None:
    """The address of the image the page shows, once it is loaded and drawn large."""
    return driver.execute_script(_IMAGE_JS)  # type: ignore[no-any-return]


def _shown_image(driver: Any, other_than: str | None = None) -> tuple[str, bytes]:
    """The address and bytes of the image the page shows (one other than ``other_than``)."""
    src = _wait(driver, lambda d: (s := _image_src(d)) and s != other_than and s,
                "the object's image" + (" to change" if other_than else ""))
    with urllib.request.urlopen(src, timeout=WAIT) as r:
        return src, bytes(r.read())


def _say(driver: Any, text: str) -> list[Turn]:
    """Type ``text`` as the tutor and wait for the page to show it: the new turns."""
    from selenium.webdriver.common.by import By

    before = _turns(driver)
    box = driver.find_element(By.ID, "text")
    box.clear()
    box.send_keys(text)
    driver.find_element(By.ID, "send").click()
    after = _wait(driver, lambda d: t if len(t := _turns(d)) > len(before) else None,
                  f"the page to show the turn {text!r}")
    new: list[Turn] = after[len(before):]
    assert new[0][:2] == ("T", text), new
    return new


def _open(driver: Any) -> None:
    from selenium.webdriver.common.by import By

    _wait(driver, lambda d: _turns(d) and d.find_element(By.ID, "text").is_enabled(),
          "the learner's opening turn")


def _teach(driver: Any, truth: dict[str, str]) -> None:
    """Answer the learner truthfully until the object is done."""
    from selenium.webdriver.common.by import By

    for _ in range(8):
        if not driver.find_element(By.ID, "text").is_enabled():
            return
        learner = [t for t in _turns(driver) if t[0] == "L"]
        _say(driver, truthful(learner[-1][2] if learner else [], truth))
    raise AssertionError(f"the dialogue did not end: {_turns(driver)}")


def _page_screenshot(driver: Any) -> bytes:
    """The whole page as PNG, below the window's fold too (Chromium's DevTools protocol)."""
    import base64

    size = driver.execute_cdp_cmd("Page.getLayoutMetrics", {})["cssContentSize"]
    shot = driver.execute_cdp_cmd("Page.captureScreenshot", {
        "format": "png", "captureBeyondViewport": True,
        "clip": {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1}})
    return base64.b64decode(shot["data"])


def _photo(path: Path) -> Path:
    """A photo of a pink square on a light table, as a person might upload."""
    import cv2

    rng = np.random.default_rng(0)
    img = np.full((320, 320, 3), (222, 228, 230), np.uint8)
    img[80:240, 80:240] = (180, 105, 255)  # BGR: hot pink
    noisy = np.clip(img.astype(np.int16) + rng.integers(-12, 13, img.shape), 0, 255)
    cv2.imwrite(str(path), cv2.GaussianBlur(noisy.astype(np.uint8), (5, 5), 0))
    return path


def _first_object(driver: Any, truth: dict[str, str]) -> None:
    """A fresh agent: it opens by asking, knows no concept, and learns what it is told."""
    assert _confidences(driver) == {}
    first = _turns(driver)
    assert first[0][0] == "L" and first[0][2] == ["ask"], first  # "what is this ?"
    _teach(driver, truth)
    taught = _confidences(driver)
    assert min(taught.get(truth["color"], 0), taught.get(truth["shape"], 0)) > 0.5, taught
    assert _text(driver, "objects-seen") == "1"
    known = _text(driver, "concepts-known")
    assert f"{truth['color']} (1)" in known and f"{truth['shape']} (1)" in known, known


def _refused_upload(driver: Any, broken: Path) -> None:
    """A broken photo is refused, and the open dialogue goes on as it was."""
    from selenium.webdriver.common.by import By

    turns, shown = _turns(driver), _image_src(driver)
    driver.find_element(By.ID, "upload").send_keys(str(broken))
    _wait(driver, lambda d: "image" in _text(d, "status"), "the page to refuse a broken upload")
    assert _turns(driver) == turns and _image_src(driver) == shown
    assert driver.find_element(By.ID, "text").is_enabled()


def _second_object(driver: Any, truth: dict[str, str], known: str, broken: Path) -> None:
    """Tutor initiative, a turn that does not parse, a refused upload, then teaching; its
    confidences move."""
    opening = _confidences(driver)
    reply = _say(driver, "what colour is this?")
    assert len(reply) >= 2 and reply[1][0] == "L", reply  # the learner answers at once
    answer = reply[1]
    kinds = ("info(colour=", "polar(colour=", "dontknow")
    assert any(a.startswith(kinds) for a in answer[2]), reply
    if not any(a.startswith("dontknow") for a in answer[2]):
        assert known in answer[1], (known, reply)  # from its classifier of the colour it knows
    bad = _say(driver, "the the")
    assert len(bad) == 1 and bad[0][3] and "'the'" in bad[0][4], bad
    assert "'the'" in _text(driver, "status")
    _refused_upload(driver, broken)
    _teach(driver, truth)
    taught = _confidences(driver)
    assert taught.get(truth["color"]) not in (None, opening.get(truth["color"])), (opening, taught)
    assert _text(driver, "objects-seen") == "2"


def _new_colour_word(driver: Any, photo: Path) -> None:
    """An uploaded photo, and a colour word the agent's lexicon lacks taught in dialogue."""
    from selenium.webdriver.common.by import By

    from ds_grammar import DEFAULT_GRAMMAR

    lexicon = (Path(DEFAULT_GRAMMAR) / "lexicon.txt").read_text(encoding="utf-8").split()
    assert NEW_COLOUR not in lexicon, f"the lexicon has {NEW_COLOUR!r} now: teach another word"
    shown, _ = _shown_image(driver)
    driver.find_element(By.ID, "upload").send_keys(str(photo))
    _, data = _shown_image(driver, other_than=shown)
    assert data[:8] == b"\x89PNG\r\n\x1a\n"  # stored re-encoded, under a generated name
    _open(driver)
    assert NEW_COLOUR not in _confidences(driver)
    asked = _say(driver, f"this is a {NEW_COLOUR} square")
    assert asked[0][3] and NEW_COLOUR in asked[0][4], asked  # not parsed: a new word
    question = [t for t in asked[1:] if t[0] == "L"]
    assert question and NEW_COLOUR in question[-1][1], asked  # it asks about the word
    assert NEW_COLOUR in _text(driver, "status")  # "the agent is learning the word ..."
    polar = any(a.startswith("polar") for a in question[-1][2])
    answer = _say(driver, "yes" if polar else f"{NEW_COLOUR} is a colour")
    assert any(t[0] == "T" and t[1] == f"this is a {NEW_COLOUR} square" and not t[3]
               for t in answer), answer  # the first turn read again with the new word
    _teach(driver, {"color": NEW_COLOUR, "shape": "square"})
    assert _confidences(driver).get(NEW_COLOUR, 0) > 0.5, _confidences(driver)
    assert f"{NEW_COLOUR} (1)" in _text(driver, "concepts-known")


def test_teach_in_the_browser(server, browser, source,  # type: ignore[no-untyped-def]
                              tmp_path) -> None:
    from selenium.webdriver.common.by import By

    (first, truth1), (second, truth2) = source.train[0], source.train[1]
    browser.get(server)
    shown, data = _shown_image(browser)
    assert data == Path(first).read_bytes()  # the labels answered from
    _open(browser)
    _first_object(browser, truth1)

    browser.find_element(By.ID, "next-object").click()
    _, data = _shown_image(browser, other_than=shown)
    assert data == Path(second).read_bytes()
    _open(browser)
    broken = tmp_path / "broken.png"
    broken.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 4)
    _second_object(browser, truth2, truth1["color"], broken)

    _new_colour_word(browser, _photo(tmp_path / "pink-square.png"))
    assert _text(browser, "objects-seen") == "3"

    before, mind = _turns(browser), _confidences(browser)
    image = _shown_image(browser)
    browser.refresh()
    _wait(browser, lambda d: len(_turns(d)) == len(before), "the dialogue after a reload")
    assert _turns(browser) == before
    assert _confidences(browser) == mind
    assert _shown_image(browser) == image
    assert _text(browser, "objects-seen") == "3"

    browser.find_element(By.ID, "show-tree").click()  # the DS tree of the last utterance
    _wait(browser, lambda d: d.execute_script(
        "return document.querySelectorAll('#tree svg g[data-address]').length") > 0,
        "the DS tree")
    shot = tmp_path / "app.png"
    shot.write_bytes(_page_screenshot(browser))
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 10_000
    target = os.environ.get("DSTTR_SCREENSHOT")
    if target:
        Path(target).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, target)

    agent = _text(browser, "agent-label").split()[1]  # "agent ID · L+UC+CD"
    browser.execute_script("localStorage.clear()")  # as a browser that never saw it
    browser.get(f"{server}?agent={agent}")
    _shown_image(browser, other_than=image[0])  # its dialogue is over: the next object
    _open(browser)
    assert _text(browser, "agent-label").split()[1] == agent
    assert _text(browser, "objects-seen") == "3"
    assert f"{NEW_COLOUR} (1)" in _text(browser, "concepts-known")


def test_the_page_behind_a_token(serve, browser) -> None:  # type: ignore[no-untyped-def]
    """On an address other than loopback the server needs its token: the page without it
    gets a JSON 401; the URL the server prints (``/?token=...``) sets the cookie the page's
    own requests then carry."""
    import json

    url = serve(token="s3cret-token")
    browser.get(url)
    body = browser.execute_script("return document.body.innerText")
    answer = json.loads(body[body.index("{"):body.rindex("}") + 1])  # past a JSON viewer
    assert answer["status"] == 401 and "token" in answer["error"], body
    browser.get(f"{url}?token=s3cret-token")
    _wait(browser, _image_src, "the object's image, loaded with the cookie")
    _open(browser)
    assert _text(browser, "agent-label").startswith("agent ") and _text(browser, "status") == ""
    _say(browser, "what is this?")
    browser.get(url)  # the cookie, not the address, carries the token now
    _open(browser)
    assert any(t[1] == "what is this?" for t in _turns(browser))


def test_the_learning_panel_plots_held_out_accuracy(server, browser,  # type: ignore[no-untyped-def]
                                                    source) -> None:
    """After 10 objects the page shows the held-out accuracy and plots it."""
    from selenium.webdriver.common.by import By

    browser.get(server)
    assert _text(browser, "accuracy") in ("–", "after 10 objects")
    shown = None
    for i in range(10):
        if i:
            browser.find_element(By.ID, "next-object").click()
        shown, data = _shown_image(browser, other_than=shown)
        assert data == Path(source.train[i][0]).read_bytes()
        _open(browser)
        truth = source.train[i][1]
        _say(browser, f"this is a {truth['color']} {truth['shape']}")
    browser.find_element(By.ID, "next-object").click()  # the tenth is learned from when it ends
    _wait(browser, lambda d: _text(d, "objects-seen") == "10", "ten objects seen")
    accuracy = float(_text(browser, "accuracy"))
    assert 0.0 <= accuracy <= 1.0
    points = browser.execute_script(
        "return document.querySelector('#curve polyline').getAttribute('points')").split()
    assert len(points) == 2, points  # the origin and the accuracy after 10 objects
    assert f"{accuracy:.2f}" in browser.execute_script(
        "return document.querySelector('#curve text').textContent")


def test_a_new_agent_under_tutor_initiative(server,  # type: ignore[no-untyped-def]
                                            browser) -> None:
    """The condition chosen on the page makes the new agent: under tutor initiative the
    learner waits for the person's question and answers it."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select

    browser.get(server)
    _open(browser)
    first = _text(browser, "agent-label")
    Select(browser.find_element(By.ID, "condition")).select_by_visible_text("T-UC+CD")
    browser.find_element(By.ID, "new-agent").click()
    _wait(browser, lambda d: _text(d, "agent-label").endswith("T-UC+CD") and _image_src(d)
          and d.find_element(By.ID, "text").is_enabled(), "a T-UC+CD agent with its first object")
    assert _text(browser, "agent-label") != first and _turns(browser) == []
    reply = _say(browser, "what is this?")
    assert [t[0] for t in reply] == ["T", "L"] and reply[1][2] == ["dontknow"], reply
