"""detect --follow --serve: the live page in headless Chromium shows what the run's records say
(the faulty robot of the recorded swarm run flagged after its fault, the others as the detector
judged them), rebuilt whole after a reload; and the server refuses what it should (paths outside
its three files and stream, a port in use, a bad address, more streams than it serves).

Run by ctest (tests/CMakeLists.txt) with FORESIGHT_CLI (the command), FORESIGHT_SHARED_DIR
(../shared) and FORESIGHT_BUILD_DIR (where the screenshot goes). Outside CI (CI=true) a missing
data set, browser or driver is a skip saying so; in CI it is a failure.
"""

import http.client
import json
import os
import shlex
import signal
import socket
import subprocess
import tempfile
import time

import pytest

CLI = os.environ.get("FORESIGHT_CLI", "foresight")
SHARED = os.environ.get("FORESIGHT_SHARED_DIR", "")
BUILD = os.environ.get("FORESIGHT_BUILD_DIR", ".")
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RUN = os.path.join(SHARED, "data", "recorded", "swarm", "fault_epuck2_at_60s.tracking.csv")
BODIES = ["epuck1", "epuck2", "epuck3", "epuck4", "epuck5"]
# The robots of the run, scored with enough rollouts that the healthy ones are rarely flagged
# (the test holds whatever the detector decides: the page must show its records).
DETECT = ("detect --follow --swarm --tracking - " + " ".join("--body " + b for b in BODIES) +
          " --samples 400 --period 5 --false-alarm-rate 0.1 --onset 60 --json")


def absent(what):
    """Skips (outside CI) or fails (in CI) for a missing prerequisite."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} is absent (in CI a failure)")
    pytest.skip(f"{what} is absent (outside CI a skip; in CI a failure)")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_detect(serve, stdin):
    """The command `detect ... --serve serve`, its standard input `stdin`, its standard output
    and error into files (a pipe nobody reads while it runs would hold it back): read them with
    finish()."""
    out, err = tempfile.TemporaryFile("w+"), tempfile.TemporaryFile("w+")
    p = subprocess.Popen([CLI] + shlex.split(DETECT) + ["--serve", serve], stdin=stdin,
                         stdout=out, stderr=err)
    p.out_file, p.err_file = out, err
    return p


def output(f):
    f.seek(0)
    return f.read()


def finish(p, timeout_s):
    """Waits for `p` (from start_detect) and returns its standard output and error."""
    p.wait(timeout=timeout_s)
    return output(p.out_file), output(p.err_file)


def wait_for_port(port, process, timeout_s=20.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail("detect ended before serving: " + output(process.err_file))
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
            return
        except OSError:
            time.sleep(0.02)
    pytest.fail(f"nothing listens on port {port}")


def get(port, path, method="GET"):
    """Status and body of `path`, sent as it is written (no normalising of '..')."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    c.putrequest(method, path, skip_accept_encoding=True)
    c.endheaders()
    r = c.getresponse()
    body = r.read() if path != "/events" else b""
    c.close()
    return r.status, body


@pytest.fixture()
def waiting_run():
    """A served run whose stream has its header and first frames and then waits (a pipe that
    stays open): the server is up and the run goes on until the test ends it."""
    if not os.path.exists(RUN):
        absent("the recorded swarm run fault_epuck2_at_60s")
    with open(RUN) as f:
        head = "".join(f.readline() for _ in range(200))
    port = free_port()
    p = start_detect(f"127.0.0.1:{port}", subprocess.PIPE)
    p.stdin.write(head.encode())
    p.stdin.flush()
    wait_for_port(port, p)
    yield port, p
    p.send_signal(signal.SIGTERM)
    try:
        p.wait(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        pytest.fail("detect did not end at SIGTERM")
    p.stdin.close()
    assert p.returncode == 0, output(p.err_file)


def test_the_server_serves_its_page_files_and_stream_and_nothing_else(waiting_run):
    port, _ = waiting_run
    for path in ("/", "/live.js", "/live.css"):
        status, body = get(port, path)
        assert status == 200, path
        with open(os.path.join(SOURCE, "web", "live.html" if path == "/" else path[1:]),
                  "rb") as f:
            assert body == f.read(), path
    outside = ["/../etc/passwd", "/%2e%2e/etc/passwd", "/%2e%2e%2fetc%2fpasswd",
               "/..%2f..%2f..%2fetc%2fpasswd", "/web/live.js", "/share/foresight/web/live.js",
               "/live.js/../../CMakeLists.txt", "/nothing", "/index.html", "/events/x"]
    for path in outside:
        status, body = get(port, path)
        assert status == 404, path
        assert b"root:" not in body and b"cmake" not in body.lower(), path
    assert get(port, "/", "POST")[0] in (400, 404, 405)  # no other method is served


def test_more_event_streams_than_it_serves_are_refused_and_slots_come_back_when_clients_go(
        waiting_run):
    port, p = waiting_run
    streams = []
    for _ in range(8):  # LiveServerLimits::max_streams; they never read past the headers
        s = socket.create_connection(("127.0.0.1", port), timeout=5)
        s.sendall(b"GET /events HTTP/1.1\r\nHost: x\r\n\r\n")
        assert s.recv(12) == b"HTTP/1.1 200"
        streams.append(s)
    status, _ = get(port, "/events")
    assert status == 503
    assert get(port, "/")[0] == 200  # the page is still served beside the streams
    for s in streams:
        s.close()
    deadline = time.monotonic() + 10
    while get(port, "/events")[0] != 200:  # the slots come back once the clients are gone
        assert time.monotonic() < deadline
        time.sleep(0.1)
    assert p.poll() is None


def refused(args, stdin=subprocess.DEVNULL):
    r = subprocess.run([CLI] + args, stdin=stdin, capture_output=True, text=True, timeout=30)
    assert r.returncode == 2, r.stderr
    assert r.stdout == ""
    assert r.stderr.count("\n") == 1 and r.stderr.endswith("\n"), r.stderr
    assert "--serve" in r.stderr
    return r.stderr


@pytest.mark.parametrize("value", [
    "8080", "127.0.0.1", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536", "127.0.0.1:+80",
    "127.0.0.1:080", "127.0.0.1:80 ", "256.0.0.1:80", "1.2.3:80", "01.2.3.4:80", "host:80",
    "[::1]:80", "127.0.0.1:8x", ""])
def test_a_bad_serve_value_is_refused_naming_the_flag(value):
    refused(shlex.split(DETECT) + ["--serve", value])


def test_serve_without_follow_is_refused():
    refused(["detect", "--tracking", "x.csv", "--body", "epuck1", "--serve", "127.0.0.1:8080"])


def test_a_port_in_use_is_refused_in_one_line_before_any_frame_is_read():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        # Standard input is a pipe nobody writes to: a run that read before binding would wait.
        r, w = os.pipe()
        try:
            message = refused(shlex.split(DETECT) + ["--serve", f"127.0.0.1:{port}"], stdin=r)
        finally:
            os.close(r)
            os.close(w)
        assert "in use" in message


def chromium():
    """A headless Chromium driven by Selenium (Debian's chromium, chromium-driver and
    python3-selenium)."""
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        absent("Selenium (Debian python3-selenium)")
    for path in ("/usr/bin/chromium", "/usr/bin/chromedriver"):
        if not os.path.exists(path):
            absent(f"{path} (Debian chromium, chromium-driver)")
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,1000", "--no-first-run", "--disable-extensions"):
        options.add_argument(a)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def wait_until(driver, script, timeout_s=40.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if driver.execute_script(script):
            return
        time.sleep(0.05)
    pytest.fail("the page never satisfied: " + script)


def test_the_page_marks_the_faulty_robot_as_the_records_say_and_rebuilds_after_a_reload():
    if not os.path.exists(RUN):
        absent("the recorded swarm run fault_epuck2_at_60s")
    driver = chromium()  # started before the run: the run does not wait for the browser
    try:
        port = free_port()
        replay = subprocess.Popen([CLI, "replay", "--tracking", RUN, "--rate", "20"],
                                  stdout=subprocess.PIPE)
        detect = start_detect(f"127.0.0.1:{port}", replay.stdout)
        replay.stdout.close()
        wait_for_port(port, detect)
        opened = time.monotonic()
        driver.get(f"http://127.0.0.1:{port}/")
        wait_until(driver, "return window.liveStats.windows >= 10")
        driver.refresh()  # a reload mid-run: the page gets the history again and goes on
        wait_until(driver, "return document.getElementById('status').dataset.state === 'ended'")
        out, err = finish(detect, 60)
        replay.wait(timeout=10)
        assert detect.returncode == 0, err

        records = [json.loads(line) for line in out.splitlines()]
        windows = [r for r in records if r["event"] == "window"]
        assert len(windows) == 5 * 24
        stats = driver.execute_script("return window.liveStats")
        assert stats["windows"] == len(windows)  # all of them, after the reload
        for body in BODIES:
            mine = [w for w in windows if w["body"] == body]
            alarm = any(w["fault"] for w in mine)
            latest = [w for w in mine if not w["skipped"]][-1]
            marker = driver.find_element("css selector", f'[data-body="{body}"].marker')
            assert marker.get_attribute("data-alarm") == ("true" if alarm else "false"), body
            assert float(marker.get_attribute("data-p-value")) == latest["p_value"], body
            if body == "epuck2":  # the faulty robot: flagged after its onset at 60 s
                assert alarm and min(w["t1_s"] for w in mine if w["fault"]) > 60.0
        flagged = [b for b in BODIES if any(w["fault"] for w in windows if w["body"] == b)]
        print(f"flagged by the detector: {flagged}")

        os.makedirs(BUILD, exist_ok=True)
        driver.save_screenshot(os.path.join(BUILD, "live_page.png"))
        paint = driver.execute_script(
            "const e = performance.getEntriesByName('first-contentful-paint')[0];"
            "return e ? e.startTime : null")
        delays = sorted(stats["delaysMs"])
        timing = {
            "first_contentful_paint_ms": paint,
            "event_delay_ms_median": delays[len(delays) // 2] if delays else None,
            "event_delay_ms_max": delays[-1] if delays else None,
            "events_timed": len(delays),
            "open_to_end_s": time.monotonic() - opened,
        }
        with open(os.path.join(BUILD, "live_page_timing.json"), "w") as f:
            json.dump(timing, f, indent=1)
        print(json.dumps(timing))
    finally:
        driver.quit()
