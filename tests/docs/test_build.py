"""The documentation builds with warnings as errors, and every internal link resolves."""

from __future__ import annotations

from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlsplit

# Every page a reader reaches from the front page: a deleted or renamed one fails here.
PAGES = (
    "index",
    "getting-started/install",
    "getting-started/quickstart",
    "getting-started/outputs",
    "user-guide/architecture",
    "user-guide/running",
    "user-guide/paper",
    "user-guide/buildings",
    "own-building",
    "tutorials/index",
    "tutorials/notebooks/01-paper-reproduction",
    "tutorials/notebooks/02-planner-comparison",
    "reference/planners",
    "reference/cli",
    "reference/columns",
    "reference/api",
    "reference/data",
    "results/index",
    "design/speed",
    "contributing",
)


def test_docs_build_with_warnings_as_errors(docs_site):
    # `make docs-html` runs Sphinx with -n -W --keep-going: any warning is a non-zero exit.
    assert docs_site.returncode == 0, docs_site.log[-6000:]


def test_every_page_is_built(docs_site):
    html = docs_site.require()
    missing = [page for page in PAGES if not (html / f"{page}.html").is_file()]
    assert not missing, missing


class _Page(HTMLParser):
    """The ids of a page and the local targets of its links, images, scripts and styles."""

    def __init__(self) -> None:
        super().__init__()
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        if tag == "a" and "name" in attrs:
            self.ids.add(attrs["name"])
        for key in ("href", "src"):
            value = attrs.get(key)
            if value and not urlsplit(value).scheme and not value.startswith("//"):
                self.links.append(value)


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    return page


def test_internal_links_resolve(docs_site):
    html = docs_site.require().resolve()
    # The site's pages: not the theme's templates that Sphinx copies into _static/.
    pages = {
        path.resolve(): _parse(path)
        for path in html.rglob("*.html")
        if not path.relative_to(html).parts[0].startswith("_")
    }
    broken = []
    for path, page in pages.items():
        for link in page.links:
            target, fragment = urldefrag(link)
            target = urlsplit(target).path  # a static file's ?digest= is no part of its name
            file = (path.parent / unquote(target)).resolve() if target else path
            if file.is_dir():
                file = file / "index.html"
            if not file.is_file() or html not in file.parents:
                broken.append(f"{path.relative_to(html)}: {link} (no such file)")
            elif fragment and file.suffix == ".html":
                ids = pages[file].ids if file in pages else _parse(file).ids
                if unquote(fragment) not in ids:
                    broken.append(f"{path.relative_to(html)}: {link} (no such anchor)")
    assert not broken, "\n".join(broken[:50])
    assert sum(len(p.links) for p in pages.values()) > 1000  # the links were found at all
