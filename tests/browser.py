"""The report in a real browser: headless Chromium driven by selenium, with the network off.

selenium drives the system's browser (Debian ``chromium`` and ``chromium-driver``, which .ci/run
installs) through the system's chromedriver, passed explicitly so that selenium-manager never
downloads one. Tests that need it are skipped where either is missing. The network is off in
three independent ways, each of which alone blocks every http(s) request, loopback included:
no host name (IP literals included) resolves, every request goes through a proxy on a closed
port, and DevTools' offline emulation (it leaves file:// and data: URLs working).
``check_report_in_browser`` opens a report from file:// and checks that it works, and that it
opens on its Answer part (``check_answer``)."""

from __future__ import annotations

import http.server
import json
import shutil
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from PIL import Image
from selenium import webdriver
from selenium.common.exceptions import TimeoutException, WebDriverException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.remote.webdriver import WebDriver
from selenium.webdriver.support.ui import WebDriverWait

WINDOW = (1400, 1000)
NETWORK_OFF = [
    "--host-resolver-rules=MAP * ~NOTFOUND",  # no DNS; it maps IP literals too
    "--proxy-server=127.0.0.1:9",  # the discard port: nothing listens there
    "--proxy-bypass-list=<-loopback>",  # through the proxy even for localhost
]
TIMEOUT_S = 20
# What the report may load: itself and what it inlines.
LOCAL = ("file:", "data:", "blob:")
# The map's graph div: the plotly figure with an update menu (the experiment selector).
MAP_JS = """return Array.from(document.querySelectorAll('.js-plotly-plot'))
    .find(gd => gd.layout && (gd.layout.updatemenus || []).length > 0) || null;"""
# Each trace's `visible` (true, false or "legendonly"; plotly's default is true).
VISIBLE = "arguments[0].data.map(t => t.visible === undefined ? true : t.visible)"


def browser_paths() -> tuple[str, str]:
    """The paths of chromium and chromedriver; skips the test where either is missing."""
    chromium, driver = shutil.which("chromium"), shutil.which("chromedriver")
    if chromium is None or driver is None:
        pytest.skip(
            "headless browser test: chromium and chromedriver are not installed "
            "(Debian: apt-get install chromium chromium-driver; .ci/run installs them)"
        )
    return chromium, driver


@contextmanager
def offline_chromium() -> Iterator[WebDriver]:
    """Headless Chromium with the network off (checked on a loopback server before use), its
    console and DevTools network events recorded (``driver.get_log("browser" | "performance")``).
    """
    chromium, driver_path = browser_paths()
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in [
        "--headless=new",
        "--no-sandbox",  # CI runs as root
        "--disable-dev-shm-usage",
        f"--window-size={WINDOW[0]},{WINDOW[1]}",
        *NETWORK_OFF,
    ]:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=driver_path), options=options)
    try:
        driver.set_page_load_timeout(TIMEOUT_S)
        driver.set_network_conditions(
            offline=True, latency=0, download_throughput=0, upload_throughput=0
        )
        assert_network_off(driver)
        yield driver
    finally:
        driver.quit()


def assert_network_off(driver: WebDriver) -> None:
    """The browser cannot reach a live HTTP server on loopback; then empties its logs."""
    reached: list[str] = []

    class Handler(http.server.BaseHTTPRequestHandler):
        def do_GET(self):
            reached.append(self.path)
            self.send_response(204)
            self.end_headers()

        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        driver.get(f"http://127.0.0.1:{server.server_address[1]}/canary")
        error = ""
    except WebDriverException as exc:  # the navigation failed: net::ERR_...
        error = exc.msg or ""
    finally:
        server.shutdown()
        server.server_close()
    assert not reached, "the browser's network is not off: it reached a server on loopback"
    assert "net::ERR_" in error, f"the request to loopback did not fail as blocked: {error!r}"
    driver.get_log("browser")
    driver.get_log("performance")


def requested_urls(driver: WebDriver) -> list[str]:
    """Every URL the page requested (or tried to) since the last call, from DevTools' network
    events, blocked requests included."""
    urls = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            urls.append(message["params"]["request"]["url"])
    return urls


def assert_nothing_fetched(driver: WebDriver, urls: list[str]) -> None:
    """Only the file itself and inlined data among ``urls``; no error in the browser's console
    (a blocked request logs one too) since the last call."""
    fetched = [u for u in urls if not u.startswith(LOCAL)]
    assert not fetched, f"the report requested {fetched}"
    errors = [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, f"errors in the browser's console: {errors}"


def wait_for(driver: WebDriver, script: str, message: str, *args) -> None:
    """Waits until the JavaScript ``script`` returns true; fails with ``message`` after
    TIMEOUT_S."""
    try:
        WebDriverWait(driver, TIMEOUT_S).until(lambda d: d.execute_script(script, *args))
    except TimeoutException:
        raise AssertionError(f"{message} (after {TIMEOUT_S} s)") from None


# The report's headings in page order: [level, text], the "¶" anchors dropped.
HEADINGS_JS = """return Array.from(document.querySelectorAll('h1, h2'))
    .map(h => [Number(h.tagName[1]), h.textContent.replace('\u00b6', '').trim()]);"""
# The Answer's table of hours: its header cells and the text of each body row's cells.
HOURS_TABLE_JS = """const t = Array.from(document.querySelectorAll('table'))
    .find(t => t.caption && t.caption.textContent.startsWith('Hours and local times'));
if (!t) return null;
return {caption: t.caption.textContent,
        header: Array.from(t.querySelectorAll('thead th')).map(c => c.textContent.trim()),
        rows: Array.from(t.querySelectorAll('tbody tr'))
            .map(r => Array.from(r.querySelectorAll('td')).map(c => c.textContent.trim()))};"""


def expected_hours(summary: pd.DataFrame, source: str) -> tuple[list[str], list[list[str]]]:
    """The Answer's table of hours as summary.csv gives it for ``source``: header cells and
    rows (all bases first, then each base; hours to 2 decimals or "not reached", local clock
    time as "21 Sep 12:17")."""
    targets = [  # hours_to_<t>, not the campaign's without the deliveries (_no_deliveries)
        c.removeprefix("hours_to_")
        for c in summary.columns
        if c.startswith("hours_to_") and c.removeprefix("hours_to_").isdigit()
    ]
    header = ["scope"] + [f"{t} %: {what}" for t in targets for what in ("hours", "local time")]
    rows = []
    mine = summary[(summary["source"] == source) & (summary["scope"] != "island")]
    for r in sorted(mine.to_dict("records"), key=lambda r: (r["scope"] != "all", r["scope"])):
        row = ["all bases" if r["scope"] == "all" else r["scope"]]
        for t in targets:
            hours, clock = r[f"hours_to_{t}"], r[f"clock_to_{t}"]
            row.append("not reached" if pd.isna(hours) else f"{hours:.2f}")
            moment = pd.Timestamp(clock) if isinstance(clock, str) else None
            row.append("" if moment is None else f"{moment.day} {moment:%b %H:%M}")
        rows.append(row)
    return header, rows


def check_answer(
    driver: WebDriver, summary_csv: Path, parts: tuple[str, ...], answer: tuple[str, ...]
) -> None:
    """The open report starts with the Answer part (the level-1 heading ``parts[0]`` first
    after the title, its sections ``answer`` the first level-2 headings, then ``parts[1]``
    before any other section), and its table of hours shows summary.csv's planner rows."""
    headings = [tuple(h) for h in driver.execute_script(HEADINGS_JS)]
    assert headings[0][0] == 1 and headings[0][1].startswith("DroneGo report"), headings[:2]
    assert headings[1] == (1, parts[0]), f"the report opens on {headings[1]}, not the Answer"
    following = [text for _, text in headings[2 : 2 + len(answer)]]
    assert following == list(answer), following
    assert headings[2 + len(answer)] == (1, parts[1]), headings[2 + len(answer)]
    table = driver.execute_script(HOURS_TABLE_JS)
    assert table is not None, "no table of hours in the Answer"
    summary = pd.read_csv(summary_csv)
    source = "planner" if "planner" in set(summary["source"]) else summary["source"].iloc[0]
    assert source in table["caption"], table["caption"]
    header, rows = expected_hours(summary, source)
    assert table["header"] == header
    assert table["rows"] == rows


def check_report_in_browser(
    html_path: Path,
    screenshot_path: Path,
    summary_csv: Path | None = None,
    parts: tuple[str, ...] = (),
    answer: tuple[str, ...] = (),
) -> None:
    """Opens the report ``html_path`` from file:// in headless Chromium with the network off and
    checks that it loads with no request over the network and no error, that it opens on its
    Answer part whose table of hours matches ``summary_csv`` (:func:`check_answer`, when
    given), that the interactive map is drawn (its screenshot, saved to ``screenshot_path``, is
    not blank) and that a real click on another entry of the map's experiment menu shows that
    entry's traces."""
    with offline_chromium() as driver:
        driver.get(Path(html_path).resolve().as_uri())
        wait_for(driver, "return document.readyState === 'complete'", "the page did not load")
        assert driver.title.startswith("DroneGo report"), f"title {driver.title!r}"
        if summary_csv is not None:
            check_answer(driver, summary_csv, parts, answer)

        # Self-contained: no script from elsewhere, nothing requested over the network.
        sources = driver.execute_script(
            "return Array.from(document.querySelectorAll('script[src]')).map(s => s.src);"
        )
        assert not sources, f"scripts from elsewhere: {sources}"
        urls = requested_urls(driver)
        assert urls, "no request recorded: DevTools' network log is empty"
        assert_nothing_fetched(driver, urls)

        # The map is drawn: a plotly graph div with its SVG, the traces and the field image on it.
        wait_for(
            driver,
            """const gd = document.querySelector('.js-plotly-plot');
            return !!gd && !!gd._fullLayout && !!gd.querySelector('.main-svg')
                && gd.querySelectorAll('.scatterlayer .trace').length > 0;""",
            "no plotly figure with drawn traces",
        )
        gd = driver.execute_script(MAP_JS)
        assert gd is not None, "no plotly figure with an experiment menu"
        images = driver.execute_script(
            """return Array.from(arguments[0].querySelectorAll('.imagelayer image'))
                .map(i => i.getAttribute('href') || i.getAttribute('xlink:href') || '');""",
            gd,
        )
        assert images, "no background image on the map"
        assert all(href.startswith("data:image/") for href in images), "map image not inlined"

        # Not blank: the map's screenshot has many colours, contrast and little white.
        driver.execute_script("arguments[0].scrollIntoView({block: 'start'});", gd)
        gd.screenshot(str(screenshot_path))
        pixels = np.asarray(Image.open(screenshot_path).convert("RGB"))
        assert pixels.shape[0] >= 300 and pixels.shape[1] >= 600, f"map size {pixels.shape}"
        colours = len(np.unique(pixels.reshape(-1, 3), axis=0))
        white = float(np.all(pixels >= 250, axis=2).mean())
        assert colours > 1000 and pixels.std() > 20 and white < 0.8, (
            f"blank map: {colours} colours, std {pixels.std():.1f}, {white:.0%} white"
        )

        # The experiment menu: the map opens on its active entry; a click on the header opens
        # it, a click on another entry (one that shows other traces) shows that entry's traces.
        menu = driver.execute_script("return arguments[0].layout.updatemenus[0];", gd)
        buttons = menu["buttons"]
        active = menu.get("active") or 0
        visible = driver.execute_script(f"return {VISIBLE};", gd)
        assert visible == buttons[active]["args"][0]["visible"], "the map opens on no menu entry"
        shown = {i for i, v in enumerate(visible) if v is True}
        others = [
            i
            for i, b in enumerate(buttons)
            if {j for j, v in enumerate(b["args"][0]["visible"]) if v is True} != shown
        ]
        assert others, "every entry of the experiment menu shows the same traces"
        target = others[-1]
        label, expected = buttons[target]["label"], buttons[target]["args"][0]["visible"]
        header = gd.find_element(By.CSS_SELECTOR, ".updatemenu-header-group")
        ActionChains(driver).move_to_element(header).click().perform()
        wait_for(
            driver,
            "return arguments[0].querySelectorAll('.updatemenu-dropdown-button').length"
            " === arguments[1];",
            "the experiment menu did not open",
            gd,
            len(buttons),
        )
        entries = gd.find_elements(By.CSS_SELECTOR, ".updatemenu-dropdown-button")
        assert [e.text for e in entries] == [b["label"] for b in buttons]
        ActionChains(driver).move_to_element(entries[target]).click().perform()
        wait_for(
            driver,
            f"const v = {VISIBLE}; return v.length === arguments[1].length"
            " && v.every((x, i) => x === arguments[1][i]);",
            f"the menu entry {label!r} did not show its traces",
            gd,
            expected,
        )
        header_text = gd.find_element(By.CSS_SELECTOR, ".updatemenu-header .updatemenu-item-text")
        assert header_text.text == label
        drawn = driver.execute_script(
            "return arguments[0].querySelectorAll('.scatterlayer .trace').length;", gd
        )
        assert drawn == sum(v is True for v in expected), f"{drawn} traces drawn for {label!r}"

        # Still nothing from the network, by then or in the browser's own resource timing.
        timed = driver.execute_script(
            "return performance.getEntriesByType('resource').map(e => e.name);"
        )
        assert_nothing_fetched(driver, requested_urls(driver) + timed)
