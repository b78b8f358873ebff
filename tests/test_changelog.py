"""CHANGELOG.md records the releases: an "Unreleased" section on top naming the version in
progress (the package's own), then every release with its date, newest first."""

from __future__ import annotations

import re
from datetime import date
from pathlib import Path

import fullcar

CHANGELOG = Path(__file__).resolve().parents[1] / "CHANGELOG.md"


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(x) for x in text.split("."))


def test_changelog_records_releases_newest_first():
    heads = re.findall(r"^## (.+)$", CHANGELOG.read_text(), flags=re.M)
    assert heads and heads[0] == f"Unreleased ({fullcar.__version__})", heads[:1]
    releases = [re.fullmatch(r"(\d+\.\d+\.\d+) \((\d{4}-\d{2}-\d{2})\)", h) for h in heads[1:]]
    assert releases and all(releases), heads
    versions = [_version(m[1]) for m in releases]
    dates = [date.fromisoformat(m[2]) for m in releases]
    assert versions == sorted(versions, reverse=True) and len(set(versions)) == len(versions)
    assert dates == sorted(dates, reverse=True)
    assert _version(fullcar.__version__) > versions[0]  # the one in progress is newer


def test_the_version_is_declared_once():
    pyproject = (CHANGELOG.parent / "pyproject.toml").read_text()
    assert 'dynamic = ["version"]' in pyproject and "fullcar._version.__version__" in pyproject
    assert not re.search(r'^version = "', pyproject, flags=re.M)
