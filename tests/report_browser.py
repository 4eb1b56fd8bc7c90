"""A ``snakemake --report`` page opened in headless Chromium as a reader opens it: the
result category clicked in the menu, then a result's eye button, then its table read
in the viewer's frame.

Debian's ``chromium`` and ``chromium-driver`` (``.ci/run`` installs them) and the
Python package ``selenium`` (the ``test`` extra) are needed; ``missing()`` says which
is not there, so that a test can skip.
"""

from __future__ import annotations

import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

CHROMIUM, DRIVER = "chromium", "chromedriver"
# as root, headless, with nothing that reaches out to the network
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)
WAIT = 30  # s for the page to show what was clicked


def missing() -> str | None:
    """What is missing to open a page, or None."""
    for program in (CHROMIUM, DRIVER):
        if shutil.which(program) is None:
            return f"no {program} (apt-get install chromium chromium-driver)"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "no selenium (pip install -e '.[test]')"
    return None


@contextmanager
def browser():
    """A headless Chromium with a fresh profile, driven by Debian's chromedriver."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    with tempfile.TemporaryDirectory(prefix="chromium-") as profile:
        options = webdriver.ChromeOptions()
        options.binary_location = shutil.which(CHROMIUM)
        for flag in (*FLAGS, f"--user-data-dir={profile}"):
            options.add_argument(flag)
        driver = webdriver.Chrome(service=Service(shutil.which(DRIVER)), options=options)
        driver.set_window_size(1400, 1000)
        try:
            yield driver
        finally:
            driver.quit()


def shown_table_rows(
    driver, report: Path, category: str, result: str, subcategory: str | None = None
) -> int:
    """The rows (header included) of the table the report's viewer shows for
    ``result`` (its path), reached through ``category`` (and ``subcategory``)."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support import expected_conditions as shown
    from selenium.webdriver.support.ui import WebDriverWait

    wait = WebDriverWait(driver, WAIT)
    driver.get(Path(report).resolve().as_uri())
    for entry in (category, subcategory):
        if entry is not None:
            wait.until(shown.element_to_be_clickable((By.XPATH, f"//*[text()='{entry}']"))).click()
    row = wait.until(shown.presence_of_element_located((By.XPATH, f"//tr[td[text()='{result}']]")))
    row.find_element(By.CSS_SELECTOR, "a[iconname='eye']").click()
    wait.until(shown.frame_to_be_available_and_switch_to_it((By.TAG_NAME, "iframe")))
    try:
        return len(wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, "table tr")))
    finally:
        driver.switch_to.default_content()
