"""``study run`` on a Dask cluster secured with TLS, through Dask's own configuration.

A throwaway certificate authority signs one certificate for every role (the scheduler, the
workers, the driver); the cluster (:class:`tests.study.run.test_dask_faults.Cluster`, on
127.0.0.1) takes them from ``DASK_DISTRIBUTED__COMM__TLS__…`` variables and requires
encryption, so it listens on ``tls://`` only. The driver is given only its own keys, in its
environment: ``distributed.Client`` reads them from Dask's configuration.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import dask
import pytest

from study.cli import main
from study.results import ResultStore
from study.run.backends import BackendError, DaskBackend, _environment_variable
from tests.study.run.test_dask_faults import RUN_S, cluster, write_experiment
from tests.study.run.test_unit_isolation import TINY

pytestmark = pytest.mark.skipif(not shutil.which("openssl"), reason="needs the openssl command")

REQUIRE_ENCRYPTION = "distributed.comm.require-encryption"
# The driver's certificate authority, certificate and key, as the README names them.
CLIENT_KEYS = (
    "distributed.comm.tls.ca-file",
    "distributed.comm.tls.client.cert",
    "distributed.comm.tls.client.key",
)
# The driver's configuration with no TLS at all, whatever this process's environment says.
NO_TLS = {REQUIRE_ENCRYPTION: None, **dict.fromkeys(CLIENT_KEYS)}


def make_certificates(folder: Path) -> tuple[Path, Path, Path]:
    """A new certificate authority's certificate, and a certificate and key that it signed."""

    def openssl(command: str) -> None:
        subprocess.run(
            ["openssl", *command.split()], cwd=folder, check=True, capture_output=True, timeout=60
        )

    new_key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes"
    openssl(f"req -x509 {new_key} -keyout ca.key -out ca.pem -days 1 -subj /CN=study-test-ca")
    openssl(f"req {new_key} -keyout node.key -out node.csr -subj /CN=node")
    openssl("x509 -req -in node.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out node.pem -days 1")
    return folder / "ca.pem", folder / "node.pem", folder / "node.key"


def environment(config: dict[str, object]) -> dict[str, str]:
    """The environment variables that set the Dask configuration ``config``."""
    return {_environment_variable(key): str(value) for key, value in config.items()}


@pytest.fixture(scope="module")
def certificates(tmp_path_factory) -> tuple[Path, Path, Path]:
    return make_certificates(tmp_path_factory.mktemp("certificates"))


@pytest.fixture(scope="module")
def client_config(certificates) -> dict[str, object]:
    """The driver's TLS configuration: only the certificate authority and its own keys."""
    return dict(zip(CLIENT_KEYS, map(str, certificates), strict=True))


@pytest.fixture(scope="module")
def tls_cluster(certificates, client_config, tmp_path_factory):
    _, cert, key = map(str, certificates)
    config: dict[str, object] = {REQUIRE_ENCRYPTION: True, **client_config}
    for role in ("scheduler", "worker"):
        config |= {
            f"distributed.comm.tls.{role}.cert": cert,
            f"distributed.comm.tls.{role}.key": key,
        }
    folder = tmp_path_factory.mktemp("tls-cluster")
    # This process's client (waiting for the workers) reads the same configuration.
    with dask.config.set(config), cluster(folder, env=environment(config)) as started:
        yield started


@pytest.fixture(scope="module")
def tiny_file(tmp_path_factory) -> Path:
    return write_experiment(tmp_path_factory.mktemp("tiny"), TINY)


def run_refused(tiny_file: Path, out: Path, scheduler: str, capsys) -> str:
    """``study run`` on ``scheduler``: exit status 2, one line on stderr (returned), no files."""
    assert main(["run", str(tiny_file), "--out", str(out), "--scheduler", scheduler]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("study run: error: ") and not out.exists()
    return line


def test_a_study_runs_on_a_tls_cluster_that_refuses_plain_tcp(
    tls_cluster, client_config, tiny_file, tmp_path, capsys
):
    address = tls_cluster.address
    assert address.startswith("tls://127.0.0.1:")
    with dask.config.set(NO_TLS):
        line = run_refused(tiny_file, tmp_path / "refused", address, capsys)
        assert f"the Dask scheduler at {address} uses TLS, and no certificates" in line
        assert "DASK_DISTRIBUTED__COMM__TLS__CLIENT__CERT" in line
        # A plain client reaches the port, and the scheduler drops it.
        plain = address.replace("tls://", "tcp://", 1)
        refused = re.escape(f"cannot reach the Dask scheduler at {plain}: ")
        with pytest.raises(BackendError, match=refused):
            DaskBackend(plain, connect_timeout_s=5.0)
    out = tmp_path / "out"
    command = ["run", str(tiny_file), "--out", str(out), "--scheduler", address]
    driver = subprocess.run(
        [sys.executable, "-m", "study.cli", *command],
        env={**os.environ, **environment(client_config)},
        capture_output=True,
        text=True,
        timeout=RUN_S,
        check=False,
    )
    assert driver.returncode == 0, driver.stderr[-2000:]
    assert len(ResultStore(out).committed_keys()) == 1
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["engine"].startswith(f"dask, scheduler {address}, ")


def test_tls_certificates_that_do_not_load_are_one_line_naming_them(tiny_file, tmp_path, capsys):
    missing = tmp_path / "missing.pem"
    with dask.config.set({**NO_TLS, **dict.fromkeys(CLIENT_KEYS, str(missing))}):
        line = run_refused(tiny_file, tmp_path / "out", "tls://127.0.0.1:9", capsys)
    assert f"do not load (distributed.comm.tls.ca-file {missing}, " in line


def test_a_tcp_address_where_encryption_is_required_is_one_line(tiny_file, tmp_path, capsys):
    with dask.config.set({**NO_TLS, REQUIRE_ENCRYPTION: True}):
        line = run_refused(tiny_file, tmp_path / "out", "tcp://127.0.0.1:9", capsys)
    assert "requires encryption (distributed.comm.require-encryption)" in line
