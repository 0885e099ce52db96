#!/usr/bin/python3
"""The labelling page in a real headless Chromium (Debian's chromium, chromedriver and
python3-selenium): vqgrasp_label serves copies of real Cornell images with the fixture GGCNN2's
proposals; the script draws a rectangle with mouse events (a drag along the opening, a move and
a click for the jaw), accepts a proposal with its key, checks both in pcdNNNNcpos.txt on disk and
through the Cornell reader (cornell_info), sees the page report a conflict when the file changed
under it, and goes to the next image with the keyboard. With --timing N it is the scripted user of
docs/labelling.md instead: on N images it accepts the first proposal and corrects it (a drag),
and prints the time per image. --screenshot PNG keeps a picture of the page.
Exit status 0: passed; 1: failed; 77: skipped (no browser, no selenium or no Cornell samples)."""
import argparse
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

SKIP = 77


def skip(why):
    print("label.browser: skipped: " + why)
    sys.exit(SKIP)


try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import WebDriverWait
except ImportError:
    skip("python3-selenium is not installed (scripts/setup_debian.sh with VQG_FOR_TESTS=1)")

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


def read_rectangles(path):
    """Cornell's rectangle file as lists of four (x, y) corners."""
    points = [tuple(map(float, line.split())) for line in open(path, newline="") if line.strip()]
    assert len(points) % 4 == 0, path
    return [points[i:i + 4] for i in range(0, len(points), 4)]


def near(a, b, tolerance):
    return all(math.dist(p, q) <= tolerance for p, q in zip(a, b))


def start_tool(tool, data, checkpoint):
    server = subprocess.Popen([tool, "--data", data, "--checkpoint", checkpoint, "--port", "0"],
                              stderr=subprocess.PIPE, text=True)
    for line in server.stderr:
        sys.stderr.write(line)
        if " at http://" in line:
            # Its log (refusals, saves) keeps flowing to ours, so that its pipe never fills.
            threading.Thread(target=lambda: [sys.stderr.write(l) for l in server.stderr],
                             daemon=True).start()
            return server, line.split(" at ")[-1].strip()
    raise AssertionError("vqgrasp_label did not start")


def start_browser(profile):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--user-data-dir=" + profile, "--window-size=1920,1000"]:
        options.add_argument(flag)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


class Page:
    def __init__(self, driver, url):
        self.driver, self.url = driver, url
        self.wait = WebDriverWait(driver, 30, poll_frequency=0.02)
        self.canvas = driver.find_element(By.ID, "image")

    def js(self, script):
        return self.driver.execute_script("return " + script)

    def wait_for(self, script, what):
        self.wait.until(lambda d: self.js(script), what)

    def loaded(self, name):
        self.wait_for("window.labelState.current && window.labelState.current.name === '%s' && "
                      "window.labelState.picture.complete && document.body.dataset.proposals "
                      "=== '%s'" % (name, name), "image %s and its proposals" % name)

    def rectangles(self, count):
        self.wait_for("window.labelState.current.rects.length === %d" % count,
                      "%d rectangles on the page" % count)

    def saved(self):
        self.wait_for("document.body.dataset.status === 'saved' && !window.labelState.saving && "
                      "!window.labelState.pending", "the save")

    def at(self, x, y):
        """An action chain with the pointer at image pixel (x, y): selenium's offsets are CSS
        pixels from the element's centre, and the page may show the image scaled."""
        width, height, shown_width, shown_height = self.js(
            "(c => [c.width, c.height, c.getBoundingClientRect().width, "
            "c.getBoundingClientRect().height])(document.getElementById('image'))")
        return ActionChains(self.driver, duration=10).move_to_element_with_offset(
            self.canvas, (x / width - 0.5) * shown_width, (y / height - 0.5) * shown_height)

    def drag(self, a, b, steps=5):
        chain = self.at(*a).click_and_hold()
        for k in range(1, steps + 1):
            chain.move_by_offset((b[0] - a[0]) / steps, (b[1] - a[1]) / steps)
        chain.release().perform()

    def key(self, key):
        ActionChains(self.driver).send_keys(key).perform()

    def proposals(self, name):
        with urllib.request.urlopen(self.url + "api/images/" + name + "/proposals") as r:
            return json.load(r)["grasps"]


def functional_test(page, data, cornell_info):
    cpos = os.path.join(data, "01", "pcd0100cpos.txt")
    page.loaded("pcd0100")
    proposals = page.proposals("pcd0100")
    assert proposals, "the fixture network proposes nothing on pcd0100: nothing to accept"
    # Draw: a drag along the opening from (250, 200) to (330, 200), then a move 20 px off the
    # line and a click set the jaw to 40 px. The pointer lands on whole CSS pixels, so the page
    # sees each point up to a pixel off: the rectangle is checked exactly against the points the
    # page received (recorded in image pixels by a listener of the test's own), and those against
    # the points asked for.
    page.driver.execute_script("window.testPoints = []; const c = document.getElementById('image'); "
            "for (const t of ['mousedown', 'mouseup']) c.addEventListener(t, (e) => { "
            "const b = c.getBoundingClientRect(); window.testPoints.push(["
            "(e.clientX - b.left) * c.width / b.width, (e.clientY - b.top) * c.height / b.height]);"
            " }, true);")
    page.drag((250, 200), (330, 200))
    page.at(290, 220).click().perform()
    page.saved()
    drawn = read_rectangles(cpos)
    assert len(drawn) == 1, drawn
    a, b, c, _ = page.js("window.testPoints")
    assert near([a, b, c], [(250, 200), (330, 200), (290, 220)], 1.5), (a, b, c)
    d = (b[0] - a[0], b[1] - a[1])
    length = math.hypot(*d)
    half = abs(d[0] * (c[1] - a[1]) - d[1] * (c[0] - a[0])) / length  # c's distance from the line
    n = (-d[1] / length * half, d[0] / length * half)
    expected = [(a[0] + n[0], a[1] + n[1]), (b[0] + n[0], b[1] + n[1]),
                (b[0] - n[0], b[1] - n[1]), (a[0] - n[0], a[1] - n[1])]
    assert near(drawn[0], expected, 2e-3), (drawn[0], expected)
    # Accept the first proposal with its key: saved exactly as proposed (to the file's 3 decimals).
    page.key("1")
    page.rectangles(2)
    page.saved()
    rectangles = read_rectangles(cpos)
    assert len(rectangles) == 2, rectangles
    assert near(rectangles[1], [tuple(c) for c in proposals[0]["corners"]], 1e-3), rectangles[1]
    assert page.js("document.getElementById('stat-unchanged').textContent") == "1"
    # The Cornell reader reads what the page wrote.
    summary = json.loads(subprocess.run([cornell_info, data, "--json"], check=True,
                                        capture_output=True, text=True).stdout)
    assert summary["images"] == 1 and summary["grasps"] == 2, summary
    # Another program changes the file: the next change is refused and the page says so.
    with open(cpos, "a", newline="") as f:
        f.write("1 1 \r\n9 1 \r\n9 9 \r\n1 9\r\n")
    page.key("n")  # the selected (accepted) rectangle becomes negative
    page.wait_for("!document.getElementById('banner').hidden", "the conflict banner")
    banner = page.js("document.getElementById('banner').textContent")
    assert "changed elsewhere" in banner, banner
    assert len(read_rectangles(cpos)) == 3
    # The keyboard goes to the next image.
    page.key(Keys.ARROW_RIGHT)
    page.loaded("pcd0101")


def scripted_user(page, names):
    """Accept the first proposal and correct it by a drag (or draw one when there is none)."""
    start = time.monotonic()
    corrected = 0
    for i, name in enumerate(names):
        page.loaded(name)
        grasps = page.proposals(name)
        if grasps:
            page.key(Keys.ENTER)
            page.rectangles(1)
            page.saved()
            c = grasps[0]["corners"]
            centre = (sum(p[0] for p in c) / 4, sum(p[1] for p in c) / 4)
            page.drag(centre, (centre[0] + 6, centre[1] + 4), steps=2)
            page.wait_for("window.labelState.current.rects[0].modified", "the correction")
            corrected += 1
        else:
            page.drag((280, 220), (360, 220))
            page.at(320, 240).click().perform()
            page.rectangles(1)
        page.saved()
        if i + 1 < len(names):
            page.key(Keys.ARROW_RIGHT)
    return (time.monotonic() - start) / len(names), corrected


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tool", required=True)
    parser.add_argument("--cornell-info", required=True)
    parser.add_argument("--cornell", required=True, help="folder of Cornell samples to copy")
    parser.add_argument("--checkpoint", required=True)
    parser.add_argument("--timing", type=int, default=0, help="be the scripted user on N images")
    parser.add_argument("--screenshot", help="save a PNG of the page at the end")
    args = parser.parse_args()
    for program in (CHROMIUM, CHROMEDRIVER):
        if not os.access(program, os.X_OK):
            skip(program + " is missing (scripts/setup_debian.sh with VQG_FOR_TESTS=1)")
    if not os.path.isdir(args.cornell):
        skip("the real Cornell samples are not at " + args.cornell)

    work = tempfile.mkdtemp(prefix="vqgrasp_label_browser_")
    server = driver = None
    try:
        data = os.path.join(work, "data", "01")
        os.makedirs(data)
        # Unlabelled copies (pictures and depth, no labels): the page labels them from scratch.
        names = sorted(f[:-5] for f in os.listdir(args.cornell) if f.endswith("r.png"))
        names = names[:max(3, args.timing + 1)]
        for name in names:
            for kind in ("r.png", "d.tiff"):
                if os.path.exists(os.path.join(args.cornell, name + kind)):
                    shutil.copy(os.path.join(args.cornell, name + kind), data)
        server, url = start_tool(args.tool, os.path.dirname(data), args.checkpoint)
        driver = start_browser(os.path.join(work, "profile"))
        driver.get(url)
        page = Page(driver, url)
        if args.timing:
            per_image, corrected = scripted_user(page, names[:args.timing])
            print("label.browser: scripted user: %.2f s per image over %d images (%d proposals "
                  "accepted and corrected, %d drawn where there was none)"
                  % (per_image, args.timing, corrected, args.timing - corrected))
        else:
            functional_test(page, os.path.dirname(data), args.cornell_info)
            print("label.browser: passed")
        if args.screenshot:
            if args.timing:  # the next image as it comes, with a negative drawn beside the object
                page.key(Keys.ARROW_RIGHT)
                page.loaded(names[args.timing])
                page.drag((120, 380), (200, 380))
                page.at(160, 395).click().perform()
                page.saved()
                page.key("n")
                page.saved()
                page.drag((238, 303), (298, 297))  # a positive across the object of pcd0104
                page.at(268, 310).click().perform()
                page.saved()
            driver.set_window_size(1600, 700)  # the page and no more (the images unscaled)
            driver.save_screenshot(args.screenshot)
    finally:
        if driver:
            driver.quit()
        if server:
            server.send_signal(signal.SIGTERM)
            server.wait(timeout=10)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
