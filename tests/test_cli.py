"""The pacman-lab command."""
import subprocess
import sys

from pacman_lab import cli
from pacman_lab.core.chapters import CHAPTERS


def test_list_prints_one_line_per_chapter(capsys):
    assert cli.main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    for ch in CHAPTERS:
        line = next(l for l in lines if l.startswith(ch.name))
        assert f"{ch.section} {ch.annex}" in line and ch.reproduces in line


def test_unknown_chapter_is_a_clear_error(capsys):
    assert cli.main(["run", "nope", "--mode", "fast"]) == 2
    assert "unknown chapter 'nope': known chapters are softhand_grasping" in capsys.readouterr().err


def test_entry_point_is_installed():
    out = subprocess.run([sys.executable, "-m", "pacman_lab.cli", "list"], capture_output=True, text=True, check=True)
    assert "1.2.1 A.1" in out.stdout
