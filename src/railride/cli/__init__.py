"""The ``railride`` command-line interface (click).

Each command family lives in its own module and exposes ``COMMANDS``, a
list of click commands. The main group loads a family only when one of its
commands runs, so ``railride wz`` does not import the figure or study code,
and ``railride --help`` lists the commands from :data:`COMMAND_HELP` without
importing any command module (tests/cli check the table against the commands).
"""

from __future__ import annotations

import importlib
import sys

import click

from .. import __version__
from .common import run_main

__all__ = ["cli", "main", "COMMAND_MODULES", "COMMAND_HELP"]

COMMAND_MODULES: dict[str, str] = {
    "params": "core",
    "modes": "core",
    "wz": "core",
    "psd": "core",
    "frf": "core",
    "reproduce": "reproduce",
    "report": "reproduce",
    "simulate": "timedomain",
    "analyze": "timedomain",
    "sweep": "study",
    "sweep-report": "study",
    "optimize": "study",
    "track": "track",
    "explore": "explore",
    "map": "maps",
    "stability": "stability",
}
"""Command name → module of :mod:`railride.cli` that defines it."""

COMMAND_HELP: dict[str, str] = {
    "params": "Print the vehicle parameters as TOML, with units in comments.",
    "modes": "Natural frequencies, damped frequencies and damping ratios of all modes.",
    "wz": "Sperling Wz (RQ, RC) and the EN 12299 / ISO 2631-1 indices over speed, both planes.",
    "psd": "Carbody acceleration PSD [(m/s^2)^2/(rad/s)] at one point and speed.",
    "frf": "Magnitude of the carbody acceleration FRF [(m/s^2)/m] at one point and speed.",
    "reproduce": "Write the paper's Tables 1-2 and Figures 2-15, their data, findings and index.html.",
    "report": "The vehicle's ride verdict: max over speed per point and index, its rating, the worst position.",
    "simulate": "Simulate a run over a synthetic random track (exact discrete-time model).",
    "analyze": "Comfort of an acceleration record: Sperling Wz, EN 12299 Cc and N_MV, ISO 2631-1 a_w.",
    "sweep": "Run a resumable parameter study: Wz RQ/RC and RMS for every parameter set and speed.",
    "sweep-report": "Rank parameters by their effect on max Wz (OAT, Sobol'), maps and best/worst sets.",
    "optimize": "Find the bounded parameters that minimise the maximum of an index over speed and points.",
    "track": "Track spectra in four channels (library, tables, rational) and measured records: show, analyze.",
    "explore": "Interactive ride explorer in the browser: move a parameter, see every view update.",
    "map": "A comfort index over carbody position x speed: CSV, worst position per speed, PNG heat map.",
    "stability": "Hunting stability of a wheelset, bogie or vehicle: root locus, critical speed, conicity map.",
}
"""Command name → its one-line help: the one source of the short help, so that
``railride --help`` lists the commands without importing any command module."""


class _LazyGroup(click.Group):
    def list_commands(self, ctx):
        return list(COMMAND_MODULES)

    def get_command(self, ctx, name):
        module = COMMAND_MODULES.get(name)
        if module is None:
            return None
        commands = importlib.import_module(f"{__name__}.{module}").COMMANDS
        command = next(c for c in commands if c.name == name)
        command.short_help = COMMAND_HELP[name]
        return command

    def format_commands(self, ctx, formatter):
        with formatter.section("Commands"):
            formatter.write_dl([(name, COMMAND_HELP[name]) for name in COMMAND_MODULES])


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(version=__version__, prog_name="railride")
def cli():
    """railride: ride and stability of railway vehicles (vertical and lateral planes, Sperling Wz, EN 12299, ISO 2631,
    hunting)."""


def main(argv=None):
    """Console-script entry point: one clear line and status 2 on bad input.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments; ``sys.argv[1:]`` if None.
    """
    sys.exit(run_main(cli, argv))
