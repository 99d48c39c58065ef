"""report.html's interactive planner-choice plots: every configuration drawn, named on hover,
in one self-contained file that works offline, without console errors."""

from __future__ import annotations

import re
import time

import pandas as pd
from bokeh.models import ColumnDataSource, HoverTool

from study.figures.interactive import pareto_plot
from study.figures.pareto import QUALITY_METRICS, TIME_METRIC, pareto_points
from tests.browser import Browser, needs_chromium
from tests.study.report.planted import PAPER_MAPS

INTERACTIVE = [f"{kind}-{m}" for kind in ("pareto", "robot") for m in PAPER_MAPS]

# The screen position of one configuration's point in the interactive figure ``name``, the
# figure scrolled into view first: Bokeh's own scales map its data to the canvas.
POINT = """((name, config) => {
  const figure = document.querySelector(`figure[data-figure="${name}"]`);
  const roots = Bokeh.documents.flatMap(d => d.roots());
  const views = roots.map(r => Bokeh.index.get_by_id(r.id)).filter(v => figure.contains(v.el));
  const plots = views.flatMap(v => v.model.type === 'Row' ? v.child_views : [v]);
  for (const view of plots) {
    for (const r of view.model.renderers) {
      const data = r.data_source.data;
      const i = data.configuration ? data.configuration.indexOf(config) : -1;
      if (i < 0) continue;
      view.el.scrollIntoView({block: 'center'});
      const box = view.el.getBoundingClientRect();
      return [box.left + view.frame.x_scale.compute(data.x[i]),
              box.top + view.frame.y_scale.compute(data.y[i])];
    }
  }
  return null;
})"""
# The text of every hover tooltip shown, through Bokeh's shadow roots.
TOOLTIPS = """(() => { const texts = [];
  const walk = n => { if (n.shadowRoot) walk(n.shadowRoot);
    for (const c of n.children || []) walk(c);
    if (n.classList && n.classList.contains('bk-tooltip-content')) texts.push(n.textContent); };
  walk(document.body); return texts.filter(t => t.trim()).join(' | '); })()"""


def test_the_interactive_plot_draws_every_configuration_with_its_numbers(study_results):
    runs = pd.read_parquet(study_results / "paper" / "runs.parquet")
    on_map = runs[runs["map"] == PAPER_MAPS[2]]
    points = pareto_points(on_map, (TIME_METRIC, *QUALITY_METRICS))
    plot = pareto_plot(runs, PAPER_MAPS[2])
    for panel in plot.children:
        sources = [s for s in panel.select(type=ColumnDataSource) if "configuration" in s.data]
        drawn = [c for s in sources for c in s.data["configuration"]]
        assert sorted(drawn) == sorted(points.index)
        (hover,) = panel.select(type=HoverTool)
        fields = " ".join(value for _, value in hover.tooltips)
        assert "@configuration" in fields and "@time" in fields
        assert all(f"@{m}" in fields for m in QUALITY_METRICS)


def test_report_html_embeds_the_plots_and_their_library_inline(study_results):
    html = (study_results / "paper" / "report.html").read_text()
    shown = re.findall(r'<figure class="interactive" data-figure="([^"]+)">', html)
    assert sorted(shown) == sorted(INTERACTIVE)
    # No script or style is fetched: the library is inlined once, in the head.
    assert not re.search(r"<(script|link)[^>]+(src|href)=", html)
    head = html.split("</head>")[0]
    assert html.count("/* BEGIN bokeh.min.js */") == head.count("/* BEGIN bokeh.min.js */") == 1
    # Each interactive figure keeps its static PNG, for print and for readers without script.
    for name in INTERACTIVE:
        figure = html.split(f'data-figure="{name}">')[1].split("</figure>")[0]
        assert "<details><summary>The static figure" in figure
        assert "data:image/png;base64," in figure


@needs_chromium
def test_the_interactive_plots_render_offline_and_name_a_point_on_hover(study_results):
    html = (study_results / "paper" / "report.html").resolve()
    with Browser(width=1280, height=800) as browser:
        for domain in ("Runtime", "Log", "Network"):
            browser.send(f"{domain}.enable")
        browser.send(
            "Network.emulateNetworkConditions",
            offline=True,
            latency=0,
            downloadThroughput=-1,
            uploadThroughput=-1,
        )
        browser.open(html.as_uri())
        # Bokeh draws each embedded document once the page has loaded.
        browser.wait_for(
            f"window.Bokeh && Bokeh.documents.flatMap(d => d.roots()).length >= {len(INTERACTIVE)}"
        )
        roots = browser.evaluate("Bokeh.documents.flatMap(d => d.roots()).length")
        assert roots == len(INTERACTIVE)
        # Every plot has drawn its canvas at a real size.
        sizes = browser.evaluate(
            "[...document.querySelectorAll('figure.interactive')].map(f => "
            "f.getBoundingClientRect().width)"
        )
        assert len(sizes) == len(INTERACTIVE) and all(w > 400 for w in sizes), sizes
        assert browser.evaluate("document.documentElement.scrollWidth") <= 1280
        for name, config in (
            (f"pareto-{PAPER_MAPS[2]}", "improved-hybrid-astar"),
            (f"robot-{PAPER_MAPS[1]}", "astar"),
        ):
            x, y = browser.evaluate(f"{POINT}({name!r}, {config!r})")
            # Bokeh shows a tooltip on pointer moves over the point: come from beside it.
            for dx in (-20, -5, 0):
                browser.send("Input.dispatchMouseEvent", type="mouseMoved", x=x + dx, y=y)
                time.sleep(0.2)
            tip = browser.wait_for(TOOLTIPS, timeout_s=20)
            assert f"configuration: {config} (" in tip, tip
            assert "time to solution:" in tip
            browser.send("Input.dispatchMouseEvent", type="mouseMoved", x=1, y=1)
        events = browser.events
    errors = [
        e
        for e in events
        if e.get("method") == "Runtime.exceptionThrown"
        or (
            e.get("method") == "Runtime.consoleAPICalled"
            and e["params"]["type"] in ("error", "warning", "assert")
        )
        or (e.get("method") == "Log.entryAdded" and e["params"]["entry"]["level"] == "error")
    ]
    assert not errors, errors
    fetched = [
        e["params"]["request"]["url"]
        for e in events
        if e.get("method") == "Network.requestWillBeSent"
    ]
    assert fetched and all(url.startswith(("file:", "data:")) for url in fetched), fetched
