"""`make notebooks` starts JupyterLab on 127.0.0.1 over notebooks/, and it answers."""

from __future__ import annotations

import json
import os
import secrets
import signal
import socket
import subprocess
import time
import urllib.error
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
START_TIMEOUT_S = 120


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _get(url: str) -> tuple[int, str]:
    try:
        with urllib.request.urlopen(url, timeout=10) as reply:
            return reply.status, reply.read().decode()
    except urllib.error.HTTPError as error:
        return error.code, ""


def test_make_notebooks_serves_jupyterlab_on_the_loopback(tmp_path):
    port, token = _free_port(), secrets.token_hex(16)
    env = {
        **os.environ,
        "JUPYTER_TOKEN": token,
        # Jupyter's own state in the test's folder, not the user's home.
        "JUPYTER_RUNTIME_DIR": str(tmp_path / "runtime"),
        "JUPYTERLAB_WORKSPACES_DIR": str(tmp_path / "workspaces"),
    }
    server = subprocess.Popen(
        # -o: never rebuild the environment from inside a test.
        ["make", "-s", "-o", ".venv/.installed", "notebooks", f"NOTEBOOKS_PORT={port}"],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,  # make and JupyterLab in a group of their own, stopped together
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        status = None
        while time.monotonic() < deadline and server.poll() is None:
            try:
                status, body = _get(f"{base}/api/status?token={token}")
                break
            except OSError:
                time.sleep(0.5)
        if status != 200:
            server.terminate()
            printed = server.communicate(timeout=30)[0]
            raise AssertionError(f"JupyterLab did not answer on {base}:\n{printed[-3000:]}")
        assert "started" in json.loads(body)
        # Its root is notebooks/: the notebooks are listed at the top of the contents.
        status, body = _get(f"{base}/api/contents?token={token}")
        assert status == 200
        names = {item["name"] for item in json.loads(body)["content"]}
        assert {"01-paper-reproduction.ipynb", "02-planner-comparison.ipynb"} <= names
        status, body = _get(f"{base}/lab?token={token}")
        assert status == 200 and "JupyterLab" in body
        # Without the token the server refuses.
        assert _get(f"{base}/api/contents")[0] == 403
    finally:
        if server.poll() is None:
            os.killpg(server.pid, signal.SIGTERM)
            try:
                server.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(server.pid, signal.SIGKILL)
                server.communicate()
    # Stopped: nothing answers on the port any more.
    try:
        _get(f"{base}/api/status")
        answered = True
    except OSError:
        answered = False
    assert not answered
