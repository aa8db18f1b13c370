#!/usr/bin/python3
"""The web dashboard in a real browser (headless Chromium via Selenium).

Starts the real roboemu-server with TLS, a token file and --http-listen on a
free loopback port, then checks, as a person would see it: a new job shows
in the job list, its curve gains points while it trains, the stop button
ends it, its model page draws the scene, a wrong token gets no data, and a
controller job shows its validation rates and its model page its rollouts.

Usage: dashboard_test.py --server PATH/roboemu-server
"""

import argparse
import json
import os
import shutil
import socket
import ssl
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request

SETUP_HINT = ("dashboard_test needs chromium, chromium-driver and "
              "python3-selenium: run scripts/setup.sh")

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
TOKEN = "dashboard-trainer-token"
WRONG_TOKEN = "dashboard-wrong-token"

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait
except ImportError:
    webdriver = None

SERVER = None  # set from the command line


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def flag(help_text, name):
    """The server's spelling of a flag: --tls-cert, or --tls_cert before the
    flags were renamed to dashes."""
    dashed = "--" + name.replace("_", "-")
    return dashed if dashed in help_text else "--" + name.replace("-", "_")


class Dashboard(unittest.TestCase):
    """One server and one browser for the whole class; the tests run in name
    order, each building on the one before."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="dashboard_test.")
        cls.cert = os.path.join(cls.dir, "cert.pem")
        key = os.path.join(cls.dir, "key.pem")
        subprocess.run(
            ["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes",
             "-days", "1", "-subj", "/CN=localhost", "-addext",
             "subjectAltName=IP:127.0.0.1,DNS:localhost", "-keyout", key,
             "-out", cls.cert], check=True, capture_output=True)
        tokens = os.path.join(cls.dir, "tokens")
        with open(tokens, "w") as f:
            f.write(TOKEN + " trainer\n")
        help_text = subprocess.run([SERVER, "--help"], capture_output=True,
                                   text=True).stdout
        cls.port = free_port()
        cls.base = "https://127.0.0.1:%d" % cls.port
        cls.log = open(os.path.join(cls.dir, "server.log"), "w")
        cls.server = subprocess.Popen(
            [SERVER, "--listen=127.0.0.1:0", "--threads=1",
             "--db=" + os.path.join(cls.dir, "store.db"),
             flag(help_text, "tls_cert") + "=" + cls.cert,
             flag(help_text, "tls_key") + "=" + key,
             flag(help_text, "token_file") + "=" + tokens,
             "--http-listen=127.0.0.1:%d" % cls.port],
            stdout=cls.log, stderr=cls.log)
        cls.context = ssl.create_default_context(cafile=cls.cert)
        deadline = time.time() + 30
        while True:
            try:
                cls.api("/api/status")
                break
            except (urllib.error.URLError, ConnectionError, ssl.SSLError):
                if time.time() > deadline or cls.server.poll() is not None:
                    raise AssertionError("the server did not come up; see " +
                                         cls.log.name)
                time.sleep(0.1)
        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        for argument in ["--headless=new", "--disable-gpu",
                         "--window-size=1200,1000",
                         "--ignore-certificate-errors"]:
            options.add_argument(argument)
        if os.geteuid() == 0:
            options.add_argument("--no-sandbox")
        options.set_capability("acceptInsecureCerts", True)
        cls.browser = webdriver.Chrome(service=Service(CHROMEDRIVER),
                                       options=options)
        cls.job_id = None

    @classmethod
    def tearDownClass(cls):
        cls.browser.quit()
        cls.server.terminate()
        code = cls.server.wait(timeout=30)
        cls.log.close()
        shutil.rmtree(cls.dir, ignore_errors=True)
        assert code == 0, "roboemu-server exited %d" % code

    @classmethod
    def api(cls, path, body=None, token=TOKEN):
        """JSON of an HTTPS request to the HTTP port (POST with a body)."""
        request = urllib.request.Request(
            cls.base + path,
            data=None if body is None else json.dumps(body).encode(),
            headers={"Authorization": "Bearer " + token,
                     "Content-Type": "application/json"})
        with urllib.request.urlopen(request, context=cls.context,
                                    timeout=10) as response:
            return json.load(response)

    def open(self, path, token):
        """Opens `path`, enters `token` in the page's form and waits until the
        page has re-read its data with it."""
        self.browser.get(self.base + path)
        field = self.browser.find_element(By.ID, "token")
        field.clear()
        field.send_keys(token)
        self.browser.find_element(By.CSS_SELECTOR,
                                  "#token-form button").click()

    def script(self, code):
        return self.browser.execute_script(code)

    def wait(self, condition, seconds, message):
        WebDriverWait(self.browser, seconds, poll_frequency=0.05).until(
            lambda _: condition(), message)

    def test_1_new_job_appears_in_the_list(self):
        self.open("/", TOKEN)
        self.wait(lambda: self.browser.find_elements(By.CSS_SELECTOR,
                                                     "#jobs thead"), 10,
                  "the job list did not load")
        started = self.api("/api/jobs", {
            "preset": "en1v4", "display_name": "dashboard",
            "options": {"max_cycles": 100000, "report_every": 1,
                        "training_patterns": 200, "test_patterns": 100,
                        "max_seconds": 120}})
        type(self).job_id = started["job_id"]
        begin = time.time()
        # The page polls every second; the slack is for a loaded machine.
        self.wait(lambda: self.browser.find_elements(
            By.CSS_SELECTOR, 'tr[data-job="%s"]' % self.job_id), 2.0,
            "the new job did not show within the page's poll")
        print("job row shown after %.2f s" % (time.time() - begin))

    def test_2_curve_gains_points_while_training(self):
        self.browser.find_element(By.LINK_TEXT, self.job_id).click()
        count = ("return (window.dashboard.points || {})['%s'] || 0"
                 % self.job_id)
        self.wait(lambda: self.script(count) > 0, 20,
                  "no curve point arrived")
        first = self.script(count)
        chart_first = self.script("return window.dashboard.chartPoints()")
        self.assertEqual(
            self.api("/api/jobs/" + self.job_id)["state"], "JOB_STATE_RUNNING")
        self.wait(lambda: self.script(count) > first, 10,
                  "the curve gained no point while the job trained")
        self.wait(lambda: self.script("return window.dashboard.chartPoints()")
                  > chart_first, 10, "the chart drew no new point")

    def test_3_stop_button_ends_the_job(self):
        self.browser.find_element(By.CSS_SELECTOR, "button.stop").click()
        deadline = time.time() + 30
        while True:
            job = self.api("/api/jobs/" + self.job_id)
            if job["state"] == "JOB_STATE_STOPPED":
                break
            self.assertLess(time.time(), deadline,
                            "still %s after the stop button" % job["state"])
            time.sleep(0.1)
        self.wait(lambda: self.browser.find_element(
            By.CSS_SELECTOR, "section.job .state").text == "STOPPED", 10,
            "the page does not show the job STOPPED")
        self.assertTrue(job["model_id"], "a stopped job publishes its model")

    def test_4_model_page_renders_the_scene(self):
        model_id = self.api("/api/jobs/" + self.job_id)["model_id"]
        self.browser.get(self.base + "/model.html?id=" + model_id)
        beams = "return document.querySelectorAll('#scene svg line.beam')" \
                ".length"
        self.wait(lambda: self.script(beams) > 0, 20, "no scene was drawn")
        # en1: 34 sensors, each with its exact beam and the network's.
        self.assertEqual(self.script(beams), 68)
        self.assertEqual(self.script(
            "return document.querySelectorAll('#scene svg line.network')"
            ".length"), 34)
        self.assertEqual(len(self.browser.find_elements(
            By.CSS_SELECTOR, "#bars .bar")), 34)

    def test_5_wrong_token_gets_no_data(self):
        with self.assertRaises(urllib.error.HTTPError) as failure:
            self.api("/api/jobs", token=WRONG_TOKEN)
        self.assertEqual(failure.exception.code, 401)
        # The page was opened with the right token: typing a wrong one must
        # take the data away again.
        self.open("/", TOKEN)
        self.wait(lambda: self.browser.find_elements(
            By.CSS_SELECTOR, "#jobs tbody tr"), 10, "the jobs did not load")
        self.open("/", WRONG_TOKEN)
        error = self.browser.find_element(By.ID, "error")
        rows = lambda: self.browser.find_elements(By.CSS_SELECTOR,
                                                  "#jobs tbody tr")
        self.wait(lambda: error.is_displayed() and not rows(), 10,
                  "the page shows data, or no error, for a wrong token")
        self.assertIn("Not authorised", error.text)
        self.assertEqual(self.script("return window.dashboard.jobs.length"),
                         0)

    def test_6_controller_job_shows_its_rates_and_rollouts(self):
        started = self.api("/api/jobs", {
            "display_name": "dashboard controller",
            "controller": {"task": "follow_wall", "sensors": "analytical",
                           "dynamics": "analytical", "hidden_units": 8,
                           "scenes_per_batch": 8, "report_every": 5,
                           "validation_scenes": 20,
                           "stages": [{"adam_steps": 30,
                                       "rollout_steps": 40}]}})
        job_id = started["job_id"]
        self.open("/job.html?jobs=" + job_id, TOKEN)
        self.wait(lambda: self.script(
            "return (window.dashboard.points || {})['%s'] || 0" % job_id) > 0,
            60, "no controller curve point arrived")
        deadline = time.time() + 120
        while self.api("/api/jobs/" + job_id)["state"] != "JOB_STATE_SUCCEEDED":
            self.assertLess(time.time(), deadline, "the controller job runs on")
            time.sleep(0.2)
        job = self.api("/api/jobs/" + job_id)
        last = self.api("/api/jobs/%s/curve" % job_id)["points"][-1]
        self.assertGreater(last["cost"], 0)
        # 20 validation scenes: the rates are multiples of 5 %, printed
        # exactly with one decimal.
        shown = "success %.1f %%, collisions %.1f %% at step %s" % (
            100 * last["success_rate"], 100 * last["collision_rate"],
            last["cycle"])
        self.wait(lambda: shown in self.browser.find_element(
            By.CSS_SELECTOR, "section.job .validation").text, 10,
            "the page does not show the last point's rates (%s)" % shown)
        self.assertIn("controller, task follow_wall", self.browser.find_element(
            By.CSS_SELECTOR, "section.job .summary").text)

        self.browser.get(self.base + "/model.html?id=" + job["model_id"])
        paths = ("return document.querySelectorAll("
                 "'#rollout svg polyline.path').length")
        self.wait(lambda: self.script(paths) > 0, 30, "no rollout was drawn")
        self.assertIn("controller (task follow_wall, ",
                      self.browser.find_element(By.ID, "facts").text)
        self.assertEqual(self.script(paths), 6)  # 6 scenes, one vehicle each
        self.assertGreaterEqual(self.script(
            "return document.querySelectorAll('#rollout svg polygon.wall')"
            ".length"), 1)
        for section in ("scene-section", "bars-section"):
            self.assertTrue(self.browser.find_element(
                By.ID, section).get_attribute("hidden"), section)
        self.assertIn("task follow_wall · 6 scenes", self.browser.find_element(
            By.ID, "rollout-summary").text)
        # pass drives two vehicles per scene.
        form = self.browser.find_element(By.ID, "rollout-form")
        form.find_element(By.CSS_SELECTOR, "option[value=pass]").click()
        scenes = form.find_element(By.NAME, "scenes")
        scenes.clear()
        scenes.send_keys("3")
        form.find_element(By.TAG_NAME, "button").click()
        self.wait(lambda: "task pass · 3 scenes" in self.browser.find_element(
            By.ID, "rollout-summary").text, 30, "the pass rollout was not drawn")
        self.assertEqual(self.script(paths), 6)


def main():
    global SERVER
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", required=True)
    args, rest = parser.parse_known_args()
    SERVER = args.server
    missing = [path for path in (CHROMIUM, CHROMEDRIVER)
               if not os.path.exists(path)]
    if webdriver is None or missing:
        print("FAILED: %s (missing: %s)" %
              (SETUP_HINT, ", ".join(missing or ["python3-selenium"])))
        return 1
    result = unittest.main(argv=[sys.argv[0]] + rest, exit=False,
                           verbosity=2).result
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
