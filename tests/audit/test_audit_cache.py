"""The audit's entries kept on disk: read back only for the same code and paper, never trusted
blindly, and never in the way of a run."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

import mumodel.symbolic.audit.entries as entries_mod
from mumodel.numeric.cli import main
from mumodel.symbolic.audit import AuditEntry, cache, run_audit
from mumodel.symbolic.parsing.source import read_paper

FAKE = AuditEntry("eq:x", "eq. (x)", "$a$", "$a$", "agrees", "computed by the fake audit")


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A cache folder of the test's own, the cache on, and no entries kept in this process."""
    monkeypatch.delenv("MUMODEL_NO_CACHE", raising=False)
    monkeypatch.setenv("MUMODEL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(entries_mod, "_RUNS", {})
    return tmp_path / "cache" / "audit"


def _computed_by(monkeypatch: pytest.MonkeyPatch, entry: AuditEntry | None) -> list[int]:
    """Replace the audit's computation by one that returns ``entry`` (None: that fails the
    test); returns the list its calls are counted in."""
    calls: list[int] = []

    def part(source: Any, half: int | None) -> tuple[str, Any]:
        calls.append(1)
        if entry is None:
            pytest.fail("the audit was computed although the cache held it")
        return "entries", [(0, [entry])]

    monkeypatch.setattr(entries_mod, "_audit_part", part)
    return calls


def test_a_second_process_reads_the_entries_the_first_left(
    folder: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    calls = _computed_by(monkeypatch, FAKE)
    assert run_audit(cache=True) == [FAKE]
    assert calls == [1]
    assert len(list(folder.glob("audit-*.json"))) == 1
    monkeypatch.setattr(entries_mod, "_RUNS", {})  # as in a new process
    _computed_by(monkeypatch, None)
    assert run_audit(cache=True) == [FAKE]


def test_without_the_option_the_cache_is_neither_read_nor_written(
    folder: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    calls = _computed_by(monkeypatch, FAKE)
    assert run_audit() == [FAKE]
    assert not folder.exists()
    monkeypatch.setenv("MUMODEL_NO_CACHE", "1")
    monkeypatch.setattr(entries_mod, "_RUNS", {})
    assert run_audit(cache=True) == [FAKE]
    assert calls == [1, 1]
    assert not folder.exists()


def test_other_code_or_another_paper_is_another_key(
    folder: Path, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    sha = read_paper(None).sha256
    assert cache.store(sha, [FAKE])
    assert cache.load(sha) == [FAKE]
    assert cache.load("0" * 64) is None  # another paper
    with monkeypatch.context() as m:
        m.setattr(cache, "_versions", lambda: "sympy 0.1")  # another library under the code
        assert cache.load(sha) is None
    monkeypatch.setattr(cache, "code_digest", lambda: "another version of the package")
    assert cache.load(sha) is None


def test_a_damaged_or_foreign_file_is_a_miss_and_is_computed_again(
    folder: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    sha = read_paper(None).sha256
    cache.store(sha, [FAKE])
    (path,) = folder.glob("audit-*.json")
    good = json.loads(path.read_text(encoding="utf-8"))
    bad_rows = [{**good["entries"][0], "status": "trusted"}]  # not a status
    for text in (
        "{not json",
        json.dumps({**good, "key": "0" * 64}),
        json.dumps({**good, "entries": [{"id": 1}]}),
        json.dumps({**good, "entries": bad_rows}),
        json.dumps([1, 2]),
    ):
        path.write_text(text, encoding="utf-8")
        assert cache.load(sha) is None, text
    calls = _computed_by(monkeypatch, FAKE)
    assert run_audit(cache=True) == [FAKE]
    assert calls == [1]
    assert cache.load(sha) == [FAKE]  # and the file is whole again


def test_a_file_cut_short_to_valid_json_is_a_miss(folder: Path) -> None:
    sha = read_paper(None).sha256
    other = AuditEntry("eq:y", "eq. (y)", "$b$", "$b$", "differs", "a second entry")
    cache.store(sha, [FAKE, other])
    (path,) = folder.glob("audit-*.json")
    good = json.loads(path.read_text(encoding="utf-8"))
    assert cache.load(sha) == [FAKE, other]
    path.write_text(json.dumps({**good, "entries": good["entries"][:1]}), encoding="utf-8")
    assert cache.load(sha) is None  # was served as a one-entry audit


def test_a_folder_that_cannot_be_written_is_passed_over(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "a file"
    blocker.write_text("not a folder", encoding="utf-8")
    monkeypatch.delenv("MUMODEL_NO_CACHE", raising=False)
    monkeypatch.setenv("MUMODEL_CACHE_DIR", str(blocker / "cache"))
    monkeypatch.setattr(entries_mod, "_RUNS", {})
    _computed_by(monkeypatch, FAKE)
    assert run_audit(cache=True) == [FAKE]
    assert blocker.read_text(encoding="utf-8") == "not a folder"


def test_only_the_most_recent_audits_are_kept_and_no_other_file_is_touched(folder: Path) -> None:
    folder.mkdir(parents=True)
    theirs = folder / "audit-my-report.json"
    theirs.write_text("a user's file", encoding="utf-8")
    for k in range(cache.KEEP + 3):
        assert cache.store(f"{k:064x}", [FAKE])
    assert len([p for p in folder.glob("audit-*.json") if p != theirs]) == cache.KEEP
    assert cache.load(f"{cache.KEEP + 2:064x}") == [FAKE]
    assert cache.load(f"{0:064x}") is None
    assert theirs.read_text(encoding="utf-8") == "a user's file"
    assert sorted(p.name for p in folder.iterdir() if p.name.startswith(".")) == []


def test_a_target_that_cannot_be_replaced_is_passed_over(
    folder: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    sha = read_paper(None).sha256
    assert cache.store(sha, [FAKE])
    (path,) = folder.glob("audit-*.json")
    path.unlink()
    path.mkdir()  # a folder where the file goes: the rename fails
    calls = _computed_by(monkeypatch, FAKE)
    assert run_audit(cache=True) == [FAKE]
    assert calls == [1]
    assert path.is_dir()
    assert sorted(p.name for p in folder.iterdir() if p.name.startswith(".")) == []


def test_a_hostile_file_is_a_miss_not_a_crash(folder: Path) -> None:
    sha = read_paper(None).sha256
    cache.store(sha, [FAKE])
    (path,) = folder.glob("audit-*.json")
    good = json.loads(path.read_text(encoding="utf-8"))
    for text in ("[" * 200_000, json.dumps({**good, "entries": []})):
        path.write_text(text, encoding="utf-8")
        assert cache.load(sha) is None
    path.unlink()
    path.symlink_to(folder.parent / "elsewhere.json")
    (folder.parent / "elsewhere.json").write_text(json.dumps(good), encoding="utf-8")
    assert cache.load(sha) is None  # a link is not the cache's own file


def test_the_digest_changes_with_any_byte_or_file_of_either_package(tmp_path: Path) -> None:
    roots = {"numeric": tmp_path / "n", "symbolic": tmp_path / "s"}
    for root in roots.values():
        (root / "sub").mkdir(parents=True)
        (root / "a.py").write_text("x = 1\n", encoding="utf-8")
        (root / "sub" / "b.tex").write_text("\\relax\n", encoding="utf-8")
    first = cache.source_digest(roots)
    (roots["symbolic"] / "sub" / "b.tex").write_text("\\relax \n", encoding="utf-8")
    second = cache.source_digest(roots)
    (roots["numeric"] / "c.py").write_text("", encoding="utf-8")
    third = cache.source_digest(roots)
    (roots["numeric"] / "notes.txt").write_text("not source", encoding="utf-8")
    assert len({first, second, third}) == 3
    assert cache.source_digest(roots) == third
    assert cache.source_digest({"numeric": tmp_path / "empty"}) == ""
    # the package's own digest covers both of its packages
    import mumodel.numeric.io as nio

    both = {"numeric": Path(nio.__file__).parent, "symbolic": Path(cache.__file__).parents[1]}
    assert cache.code_digest() == cache.source_digest(both) != ""


def test_the_real_entries_come_back_equal_through_the_file(
    tmp_path: Path, audit_serial: tuple[AuditEntry, ...]
) -> None:
    real = list(audit_serial)
    sha = read_paper(None).sha256
    assert cache.store(sha, real, tmp_path)
    assert cache.load(sha, tmp_path) == real
    assert len(real) > 20


def test_verify_no_cache_computes_and_leaves_nothing(
    folder: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import mumodel.numeric.pool as pool

    monkeypatch.setattr(pool, "usable_cores", lambda: 1)  # the audit here, in one process
    calls = _computed_by(monkeypatch, FAKE)
    assert main(["verify", "--format", "json", "--no-cache"]) == 0
    assert json.loads(capsys.readouterr().out)[0]["detail"] == FAKE.detail
    assert not folder.exists()
    monkeypatch.setattr(entries_mod, "_RUNS", {})
    assert main(["verify", "--format", "json"]) == 0
    assert calls == [1, 1]
    assert len(list(folder.glob("audit-*.json"))) == 1
