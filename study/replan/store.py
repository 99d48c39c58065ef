"""A replanning results folder: episodes run one by one, each committed as it finishes.

The folder (``study replan``) holds

``replans.parquet``
    One row per configuration × episode × tick: ``map, episode, configuration, planner, tick,
    robot_x, robot_y`` (the robot's cell at the tick), ``changed_cells`` (cells the tick's
    events flipped), ``map_changed`` (whether any did), ``replanned``; on the ticks that
    replanned ``solved``, ``time_s`` (the planner's own search time, its repair of the changes
    included), ``expansions``,
    ``astar_expansions`` and ``astar_time_s`` (a fresh A* on the same query and map),
    ``kept`` (hysteresis kept the old path), ``moved`` (the path changed), ``frechet_m`` (the
    discrete Fréchet distance between the old remaining path and the new one, metres),
    ``switches`` (placed obstacles it switched sides of) and ``path`` (the new path's cells,
    ``x0, y0, x1, y1, ...``); ``path_length_m`` (the remaining path).
``replan_events.parquet``
    One row per event change: ``tick, event, kind, action`` (``block`` or ``free``),
    ``cells`` (as in ``path``), ``flipped``, ``shift_m`` (a cart pushed ahead off the robot),
    ``spared`` (cells left free under the robot or on the goal).
``episodes.parquet``
    One row per configuration × episode: ``reached``, ``ticks`` (the ticks it took, or the
    episode's last tick), ``replan`` (when it replanned: ``every-tick`` or ``on-change``),
    ``replans`` (after tick 0), ``latency_median_s, latency_p99_s, expansions,
    astar_expansions, path_moves``, ``path_moves_unchanged`` (the moves on ticks whose map did
    not change), ``frechet_median_m, frechet_max_m, switches, oscillations, executed_length_m,
    optimum_length_m, length_ratio, executed_time_s, optimum_time_s, time_ratio`` (the
    optimum: a fresh A* from start to goal on the episode's final map; times: the robot's
    trip under its limits, where the experiment's robot has them); ``map_source``,
    ``map_options``, ``resolution_m`` (what loads the map again) and ``cell_size_m``.
``manifest.json``
    The run's identity (experiment file and hash, narrowing, code) as ``study run`` writes it,
    and whether it is complete.

An episode counts as done when its summary part is in ``parts/``: it is written last, each part
under a temporary name and then renamed, so an interrupted run loses at most the episode in
flight and ``resume`` runs only the episodes not yet committed. The tables are rebuilt from
the parts at the end.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from collections.abc import Callable, Sequence
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

import planners
from study.errors import UsageError
from study.experiment import Experiment
from study.replan.episodes import Episode
from study.replan.runner import run_episode
from study.results import MANIFEST, atomic_write_parquet, atomic_write_text
from study.run.folder_lock import LOCK_NAME, writer_lock
from study.run.provenance import provenance
from study.run.runner import Narrowing, check_same_run, identity, stored_identity

TICKS, CHANGES, SUMMARIES = "replans.parquet", "replan_events.parquet", "episodes.parquet"
PARTS = "parts"
_KINDS = {"ticks": TICKS, "changes": CHANGES, "summary": SUMMARIES}


def _part(root: Path, episode: Episode, kind: str) -> Path:
    digest = hashlib.sha256(episode.key.encode("utf-8", "surrogateescape")).hexdigest()[:20]
    return root / PARTS / f"{digest}.{kind}.parquet"


def _check_folder(root: Path, wanted: dict, resume: bool) -> None:
    others = root.is_dir() and any(p.name != LOCK_NAME for p in root.iterdir())
    if not others:
        return
    if not resume:
        raise UsageError(
            f"{root} is not empty: pass --resume to continue the run there, or choose another --out"
        )
    if stored_identity(root) is None:
        raise UsageError(f"{root} has no {MANIFEST}: it is not a replanning run's results")
    check_same_run(root, wanted)


def run_replanning(
    experiment: Experiment,
    episodes: Sequence[Episode],
    out: str | os.PathLike,
    *,
    narrowing: Narrowing | None = None,
    resume: bool = False,
    progress: Callable[[Episode], None] | None = None,
) -> dict:
    """Run every episode not yet committed in ``out`` and write the tables.

    Parameters
    ----------
    experiment : Experiment
        The experiment the episodes are of.
    episodes : sequence of Episode
        From :func:`study.replan.episodes.build_episodes`.
    out : path
        The results folder: new or empty, or (with ``resume``) one of the same run.
    narrowing : Narrowing, optional
        What the command line narrowed, recorded in the manifest and checked on resume.
    resume : bool
        Continue the run in ``out``.
    progress : callable, optional
        Called with each episode as it is committed.

    Returns
    -------
    dict
        The manifest written.

    Raises
    ------
    UsageError
        ``out`` holds other files without ``resume``, or a different run.
    """
    root = Path(out)
    wanted = identity(experiment, narrowing or Narrowing())
    t0 = time.perf_counter()
    with writer_lock(root):
        _check_folder(root, wanted, resume)
        (root / PARTS).mkdir(exist_ok=True)
        manifest = {
            **wanted,
            "kind": "replanning",
            # Read by a results page's header, as a study run's are.
            "provenance": provenance(),
            "engine": "one process, each episode's configurations in turn",
            "started_at": datetime.now(UTC).isoformat(timespec="seconds"),
            "complete": False,
            "episodes_planned": len(episodes),
        }
        atomic_write_text(root / MANIFEST, json.dumps(manifest, indent=2, default=str) + "\n")
        grid = sorted({c.config.planner for e in episodes for c in e.configurations})
        # Kernels compiled (or loaded) before any clock starts, the fresh A*'s too.
        planners.warm_up(sorted({*grid, "astar"}))
        done = 0
        for episode in episodes:
            if _part(root, episode, "summary").exists():
                done += 1
                continue
            runs = [run_episode(episode, c) for c in episode.configurations]
            frames = {
                "ticks": pd.DataFrame([r for run in runs for r in run.ticks]),
                "changes": pd.DataFrame([r for run in runs for r in run.changes]),
                "summary": pd.DataFrame([run.summary for run in runs]).assign(
                    map_source=episode.unit.map_file,
                    map_options=json.dumps(dict(episode.unit.map_options), sort_keys=True),
                    resolution_m=episode.unit.resolution_m,
                    cell_size_m=episode.grid.resolution_m,
                ),
            }
            for kind, frame in frames.items():  # the summary last: it marks the episode done
                atomic_write_parquet(
                    frame.assign(experiment=experiment.name), _part(root, episode, kind)
                )
            if progress is not None:
                progress(episode)
        for kind, name in _KINDS.items():
            parts = [_part(root, e, kind) for e in episodes]
            frames = [pd.read_parquet(p) for p in parts if p.exists()]
            frames = [f for f in frames if len(f)]
            atomic_write_parquet(
                pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(), root / name
            )
        manifest.update(
            finished_at=datetime.now(UTC).isoformat(timespec="seconds"),
            complete=True,
            episodes_already_done=done,
            wall_s=round(time.perf_counter() - t0, 3),
        )
        atomic_write_text(root / MANIFEST, json.dumps(manifest, indent=2, default=str) + "\n")
    return manifest


def load_replanning(folder: str | os.PathLike) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The ticks, event changes and episode summaries of a replanning results folder."""
    root = Path(folder)
    return tuple(pd.read_parquet(root / name) for name in (TICKS, CHANGES, SUMMARIES))
