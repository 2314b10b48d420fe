"""Every ``lfd-drake`` command the docs give is one the command line accepts, and the short
ones run as written.

The docs' shell blocks and inline commands are read as a user copies them: ``.venv/bin/``
and comments dropped, ``\\`` continuations joined, ``[--option VALUE]`` taken with its option
(placeholder numbers ``N`` as 1). Each is parsed by the real parser (an option renamed or
removed fails here), every repository path it names exists, and the shell blocks' ``list``,
``learn`` and ``inspect`` commands are run from a folder laid out like the repository's root
(the runs, sweeps, checks and the bench are the experiments' own tests and the bench's).
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from lfd_drake.cli import COMMANDS, _parser

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
RUN_AS_WRITTEN = ("list", "learn", "inspect")


def _shell_lines(text: str) -> list[str]:
    """The lines of the ```sh blocks, continuations joined, comments dropped."""
    lines = []
    for block in re.findall(r"^```sh\n(.*?)^```", text, flags=re.M | re.S):
        for line in block.replace("\\\n", " ").splitlines():
            line = line.split("  #")[0].split(" # ")[0].strip()
            if line:
                lines.append(line)
    return lines


def _argv(line: str) -> list[str]:
    """``lfd-drake …`` as the list of arguments after the program's name."""
    line = re.sub(r"\[([^\]]*)\]", r"\1", line)  # an optional part, taken
    words = shlex.split(line)
    words = [re.sub(r"^N$", "1", word) for word in words]
    return words[1:]


def _commands() -> list[tuple[str, str, bool]]:
    """(page, line, from a shell block) for every lfd-drake command in the docs."""
    found = []
    for page in PAGES:
        text = page.read_text()
        for line in _shell_lines(text):
            line = line.removeprefix(".venv/bin/")
            if line.startswith("lfd-drake "):
                found.append((page.name, line, True))
        for span in re.findall(r"`(lfd-drake [^`]+)`", text):
            found.append((page.name, span, False))
    return found


COMMAND_LINES = _commands()


def test_the_docs_give_commands_of_every_kind():
    """The scan finds what the docs hold (a broken scan would pass everything below)."""
    named = {_argv(line)[0] for _, line, _ in COMMAND_LINES}
    assert {"run", "learn", "inspect", "report", "sweep", "bench", "check", "list"} <= named
    assert sum(block for *_, block in COMMAND_LINES) >= 15


@pytest.mark.parametrize(("page", "line", "block"), COMMAND_LINES)
def test_each_documented_command_is_accepted(page, line, block, capsys):
    argv = _argv(line)
    assert argv[0] in COMMANDS, f"{page}: `{line}`: no command {argv[0]!r}"
    if len(argv) == 1 and not block:
        return  # the command's name in prose (`lfd-drake check`)
    try:
        _parser().parse_args(argv)
    except SystemExit:
        pytest.fail(f"{page}: `{line}` is refused: {capsys.readouterr().err.strip()}")
    for word in argv:
        if word.startswith(("diagrams/", "docs/", "models/")):
            assert (ROOT / word).exists(), f"{page}: `{line}` names {word}, which does not exist"


def test_the_short_commands_run_as_written(tmp_path):
    """In a folder laid out like the repository's root, each page's list, learn and inspect
    commands, in the page's order, exit 0 and write what they say."""
    (tmp_path / "diagrams").symlink_to(ROOT / "diagrams")
    (tmp_path / "results").mkdir()
    ran = []
    for page, line, block in COMMAND_LINES:
        argv = _argv(line)
        if not block or argv[0] not in RUN_AS_WRITTEN:
            continue
        done = subprocess.run(
            [sys.executable, "-m", "lfd_drake.cli", *argv],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert done.returncode == 0, f"{page}: `{line}`: {done.stderr.strip()}"
        for flag in ("-o", "--plot"):
            if flag in argv:
                assert (tmp_path / argv[argv.index(flag) + 1]).is_file(), f"{page}: `{line}`"
        ran.append(argv[0])
    assert {"list", "learn", "inspect"} <= set(ran)
