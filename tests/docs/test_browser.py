"""The built site as a reader sees it, in headless Chromium at 1280 × 800 px.

Every page renders its article, has no horizontal scrolling and decodes every image; the
search page finds "jump point".
"""

from __future__ import annotations

import json
from urllib.parse import quote

import pytest

from tests.browser import Browser, needs_chromium

pytestmark = needs_chromium

# One evaluation per page: the article's text, how far the page (or its article column)
# scrolls sideways and the images that do not decode (each made eager first: a lazy image
# off screen never loads).
PAGE_CHECK = """
(async () => {
  const article = document.querySelector("main article, main .bd-article, article");
  // The theme's article column, and each table's box, scroll by themselves: content wider
  // than them scrolls there (a code block may: its lines are not wrapped).
  const boxes = [document.documentElement, ...document.querySelectorAll(
    ".bd-article-container, .pst-scrollable-table-container, .table-wrapper")];
  const widest = Math.max(...boxes.map((box) =>
    box.scrollWidth - (box === document.documentElement ? window.innerWidth : box.clientWidth)));
  const images = [...document.images];
  images.forEach((image) => { image.loading = "eager"; });
  const failed = await Promise.all(images.map((image) =>
    image.decode().then(() => image.naturalWidth > 0 ? null : image.getAttribute("src"),
                        () => image.getAttribute("src"))));
  return {
    text: article ? article.innerText.trim().length : 0,
    overflow: widest,
    images: images.length,
    failed: failed.filter((src) => src !== null),
  };
})()
"""


@pytest.fixture(scope="module")
def browser():
    with Browser(width=1280, height=800) as opened:
        yield opened


def test_every_page_renders_without_sideways_scroll_and_its_images_decode(
    docs_site, docs_url, browser
):
    html = docs_site.require()
    pages = sorted(
        path.relative_to(html).as_posix()
        for path in html.rglob("*.html")
        if not path.relative_to(html).parts[0].startswith("_")
    )
    problems, images = [], 0
    for page in pages:
        browser.open(docs_url + quote(page))
        seen = browser.evaluate(PAGE_CHECK, wait=True)
        images += seen["images"]
        if page not in ("search.html", "genindex.html") and seen["text"] < 40:
            problems.append(f"{page}: no article text")
        if seen["overflow"] > 0:
            problems.append(f"{page}: scrolls {seen['overflow']} px sideways at 1280 px")
        problems += [f"{page}: image {src} does not decode" for src in seen["failed"]]
    assert not problems, "\n".join(problems)
    assert len(pages) > 100 and images >= 10, (len(pages), images)


def test_search_box_finds_jump_point(docs_url, browser):
    browser.open(docs_url + "index.html")
    # The theme's search box (a form that opens search.html?q=...), filled in and submitted.
    browser.evaluate(
        """(() => {
          const form = document.querySelector("form.bd-search");
          form.querySelector("input[name=q]").value = "jump point";
          form.requestSubmit();
        })()"""
    )
    found = browser.wait_for(
        """location.pathname.endsWith("/search.html")
           && document.querySelector("#search-results h2")?.innerText === "Search Results"
           && [...document.querySelectorAll("#search-results li a")]
                .map((a) => a.getAttribute("href"))""",
        timeout_s=60,
    )
    pages = json.dumps(found)
    # The planners' guide and JPS's own module are among the hits.
    assert "user-guide/architecture.html" in pages, pages
    assert "planners.search.jps.search.html" in pages, pages
