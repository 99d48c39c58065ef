"""Fixtures of the documentation tests: the built site served over HTTP on 127.0.0.1."""

from __future__ import annotations

import functools
import http.server
import threading
from collections.abc import Iterator

import pytest


@pytest.fixture(scope="session")
def docs_url(docs_site) -> Iterator[str]:
    """The base URL of the built site, served as `make docs` serves it (a static server)."""
    handler = functools.partial(_QuietHandler, directory=str(docs_site.require()))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):
        # No line per request in the tests' output.
        pass
