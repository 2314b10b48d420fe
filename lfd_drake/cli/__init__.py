"""The ``lfd-drake`` command line: one module per command, each with ``add_parser`` and
``main``; :func:`main` maps errors to exit codes."""

from __future__ import annotations

import argparse
import sys

from lfd_drake.cli import bench, campaign, check, inspect, learn, report, run, sweep
from lfd_drake.cli import list as list_command

COMMANDS = {
    "run": run,
    "list": list_command,
    "check": check,
    "campaign": campaign,
    "learn": learn,
    "inspect": inspect,
    "report": report,
    "sweep": sweep,
    "bench": bench,
}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="lfd-drake",
        description="Learning from demonstration for assist-as-needed therapy, in Drake.",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    for command in COMMANDS.values():
        command.add_parser(commands)
    return parser


def _warn(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"lfd-drake: warning: {message}", file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = _warn
        try:
            return COMMANDS[args.command].main(args)
        except ValueError as error:  # ConfigError and input validation: one clear line
            print(f"lfd-drake: error: {error}", file=sys.stderr)
            return 2
        except OSError as error:  # a path the system refused: say which and why
            where = f"{error.filename}: " if error.filename else ""
            print(f"lfd-drake: error: {where}{error.strerror or error}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            print("lfd-drake: interrupted", file=sys.stderr)
            return 130
