"""The ``study`` sub-commands, one module each, and their one-line summaries.

:data:`COMMANDS` is what ``study --help`` lists: the command line imports a command's module
(``study.commands.<name>``, whose ``register`` adds its parser with this summary) only when that
command runs, so that ``study --help`` and a quick command do not pay for the others' imports.
"""

# In the order of `study --help`.
COMMANDS = {
    "maps": "list and draw the shipped maps",
    "solve": "plan one path with a grid planner",
    "run": "run an experiment (OMPL Benchmarks) into a results folder",
    "replan": "run an experiment's replanning episodes and write their report",
    "report": "write report.md, report.html and figures for a results folder",
    "reproduce": "run the paper experiment and regenerate its Table II, figures and report",
    "arena": "open a results folder's database in Planner Arena (on 127.0.0.1)",
}
