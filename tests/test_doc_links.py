"""The README and docs keep their promises: every relative link and every page they name exists,
every ``#anchor`` into a markdown page names one of its headings, and the gallery holds exactly the
scenarios the README names, each of which validates."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from swarmbt.cli.app import app
from tests.shipped import ROOT, SCENARIOS, sweep_files

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

FENCE = re.compile(r"^(```|~~~).*?^\1[ \t]*$", re.S | re.M)
CODE_SPAN = re.compile(r"(`+)(.+?)\1", re.S)
# [text](target) and ![alt](target), with an optional "title"; reference definitions [x]: target
INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE_LINK = re.compile(r"^ {0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+\"[^\"]*\")?\s*$", re.M)
# a markdown page named in prose or in code: docs/trees.md, calibration.md#the-shipped-sweeper
NAMED_PAGE = re.compile(r"(?<![\w/.#-])((?:\.\./|[\w.-]+/)*[\w-]+\.md)(#[\w-]+)?(?![\w/-])")
URL = re.compile(r"\b[a-z][a-z0-9+.-]*://\S+|\bmailto:\S+", re.I)
HEADING = re.compile(r"^ {0,3}(#{1,6})[ \t]+(.*?)(?:[ \t]+#+)?[ \t]*$", re.M)
HTML_ANCHOR = re.compile(r"<a\s[^>]*\b(?:id|name)\s*=\s*\"([^\"]+)\"", re.I)


def _without_code_blocks(text: str) -> str:
    """The page with its fenced code blocks blanked (their lines kept, so line numbers hold)."""
    return FENCE.sub(lambda m: "\n" * m.group(0).count("\n"), text)


def _rendered(heading: str) -> str:
    """A heading's text as GitHub renders it: links and images keep their text, code and emphasis
    marks go."""
    heading = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    heading = CODE_SPAN.sub(lambda m: m.group(2), heading)
    heading = re.sub(r"<[^>]+>", "", heading)
    return re.sub(r"(\*+|(?<!\w)_+|_+(?!\w))", "", heading)


def github_slug(text: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped (letters, digits, ``_`` and
    ``-`` stay), each space a hyphen."""
    return re.sub(r"[^\w\- ]", "", _rendered(text).strip().lower()).replace(" ", "-")


def anchors(page: Path) -> set[str]:
    """Every anchor a markdown page has: its headings' slugs (repeats numbered -1, -2, … as GitHub
    does) and any explicit ``<a id=…>`` / ``<a name=…>``."""
    text = _without_code_blocks(page.read_text(encoding="utf-8"))
    seen: dict[str, int] = {}
    found: set[str] = set()
    for match in HEADING.finditer(text):
        slug = github_slug(match.group(2))
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        found.add(slug if count == 0 else f"{slug}-{count}")
    found.update(HTML_ANCHOR.findall(text))
    return found


def links(page: Path) -> list[tuple[int, str]]:
    """(line, target) of every markdown link and image on a page, outside code."""
    text = _without_code_blocks(page.read_text(encoding="utf-8"))
    text = CODE_SPAN.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    found = [(m.start(), m.group(1)) for m in INLINE_LINK.finditer(text)]
    found += [(m.start(), m.group(1)) for m in REFERENCE_LINK.finditer(text)]
    return [(text.count("\n", 0, at) + 1, target) for at, target in sorted(found)]


def named_pages(page: Path) -> list[tuple[int, str]]:
    """(line, path#anchor) of every markdown page a page names outside a link: in prose or in
    inline code, as ``docs/decisions.md`` or ``experiments.md#performance``."""
    text = _without_code_blocks(page.read_text(encoding="utf-8"))
    text = INLINE_LINK.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    text = URL.sub(lambda m: " " * len(m.group(0)), text)
    return [(text.count("\n", 0, m.start()) + 1, m.group(1) + (m.group(2) or ""))
            for m in NAMED_PAGE.finditer(text)]


def _is_relative(target: str) -> bool:
    return not re.match(r"[a-z][a-z0-9+.-]*:", target, re.I) and not target.startswith("//")


def _problem(target: str, bases: list[Path], root: Path = ROOT) -> str | None:
    """Why ``target`` (path, path#anchor or #anchor) does not resolve against any of ``bases`` to a
    file inside ``root``, or None when it does."""
    path, _, anchor = target.partition("#")
    candidates = [(base / path).resolve() for base in bases] if path else [bases[0]]
    existing = [c for c in candidates if c.exists()]
    if not existing:
        return "no such file"
    file = existing[0]
    if root not in file.parents and file != root:
        return "outside the project"
    if anchor and file.suffix == ".md" and anchor not in anchors(file):
        return f"no heading with the anchor #{anchor} in {file.relative_to(root)}"
    return None


def _ids(pages: list[Path]) -> list[str]:
    return [p.relative_to(ROOT).as_posix() for p in pages]


@pytest.mark.parametrize("page", PAGES, ids=_ids(PAGES))
def test_every_relative_link_resolves(page: Path) -> None:
    bad = []
    for line, target in links(page):
        if not _is_relative(target):
            continue
        # a link is resolved against its own page's folder, as GitHub does; #x is its own page
        base = page if target.startswith("#") else page.parent
        why = _problem(target, [base])
        if why:
            bad.append(f"{page.relative_to(ROOT)}:{line}: ({target}) {why}")
    assert bad == []


@pytest.mark.parametrize("page", PAGES, ids=_ids(PAGES))
def test_every_page_named_in_the_text_exists(page: Path) -> None:
    bad = []
    for line, target in named_pages(page):
        # prose names a page from its own folder or from the project's root (docs/trees.md)
        why = _problem(target, [page.parent, ROOT])
        if why:
            bad.append(f"{page.relative_to(ROOT)}:{line}: {target}: {why}")
    assert bad == []


def test_the_link_checker_finds_what_is_broken(tmp_path: Path) -> None:
    """The checks above can fail: a broken link, a missing anchor, a page named in code."""
    (tmp_path / "other.md").write_text("# Other page\n\n## The `step` (once)\n\n## The `step` (once)\n")
    page = tmp_path / "page.md"
    page.write_text(
        "# Title\n\nSee [other](other.md#the-step-once-1), [gone](gone.md), ![img](img.png),\n"
        "[self](#title), [web](https://example.org/x.md), `not/here.md` and\n"
        "```\n[in code](nowhere.md)\n```\n"
    )
    assert anchors(tmp_path / "other.md") == {"other-page", "the-step-once", "the-step-once-1"}
    assert [t for _, t in links(page)] == [
        "other.md#the-step-once-1", "gone.md", "img.png", "#title", "https://example.org/x.md"]
    assert [t for _, t in named_pages(page)] == ["not/here.md"]
    assert _problem("other.md#the-step-once-1", [tmp_path], tmp_path) is None
    assert _problem("other.md#the-step-twice", [tmp_path], tmp_path) == (
        "no heading with the anchor #the-step-twice in other.md")
    assert _problem("gone.md", [tmp_path], tmp_path) == "no such file"
    assert _problem("#title", [page], tmp_path) is None
    assert _problem("other.md", [tmp_path], tmp_path / "sub") == "outside the project"


def test_github_slugs() -> None:
    assert github_slug("Results that reproduce on any machine (`swarmbt/pmath.py`)") == (
        "results-that-reproduce-on-any-machine-swarmbtpmathpy")
    assert github_slug("The executors (the paper's trees)") == "the-executors-the-papers-trees"
    assert github_slug("`adaptive_sweeper`: the *give-up* flood") == "adaptive_sweeper-the-give-up-flood"
    assert github_slug("1 × 20 — speed") == "1--20--speed"


# -- the gallery -----------------------------------------------------------------------------------

GALLERY = SCENARIOS / "gallery"


def _readme() -> str:
    return (ROOT / "README.md").read_text(encoding="utf-8")


def _gallery_paragraph() -> str:
    paragraphs = [p for p in _readme().split("\n\n") if "(scenarios/gallery)" in p]
    assert len(paragraphs) == 1, "the README describes the gallery in one paragraph"
    return paragraphs[0]


def test_the_gallery_holds_exactly_the_scenarios_the_readme_names() -> None:
    named = set(re.findall(r"`([\w-]+\.yaml)`", _gallery_paragraph()))
    assert named, "the README names the gallery's scenarios"
    assert named == {p.name for p in GALLERY.glob("*.yaml")}


def _scenarios_named_in_readme() -> list[str]:
    text = _readme()
    named = {f"scenarios/gallery/{n}" for n in re.findall(r"`([\w-]+\.yaml)`", _gallery_paragraph())}
    named |= set(re.findall(r"(?<![\w/.-])(scenarios/[\w/.-]+\.yaml)", text))
    return sorted(named)


def _extends(path: Path) -> Path | None:
    match = re.search(r"^extends:\s*(\S+)", path.read_text(encoding="utf-8"), re.M)
    return (path.parent / match.group(1)).resolve() if match else None


@pytest.mark.parametrize("name", _scenarios_named_in_readme())
def test_every_scenario_the_readme_names_exists_and_validates(name: str) -> None:
    path = (ROOT / name).resolve()
    assert path.is_file(), f"the README names {name}, which does not exist"
    if "include" in path.relative_to(SCENARIOS).parts:
        # a fragment, not a scenario: it validates as part of the scenarios that extend it
        users = [p for p in SCENARIOS.rglob("*.yaml") if _extends(p) == path]
        assert users, f"no shipped scenario extends {name}"
    elif path.name.endswith("-sweep.yaml"):
        # a sweep file: tests/experiments/test_sweepfile.py loads every shipped one
        assert path in sweep_files()
        return
    else:
        users = [path]
    for scenario in users:
        result = CliRunner().invoke(app, ["validate", str(scenario)])
        assert result.exit_code == 0, result.output
        assert result.output.startswith("OK ")


# -- the contracts live in the project ------------------------------------------------------------


def _project_text_files() -> list[Path]:
    folders = ("swarmbt", "behaviors", "cli", "tests", "benchmarks", "scripts", "docs", "scenarios")
    found = [ROOT / "README.md"]
    for folder in folders:
        found += [p for p in (ROOT / folder).rglob("*") if p.suffix in {".py", ".md", ".yaml", ".js"}]
    return found


def test_no_file_cites_a_design_document_outside_the_project() -> None:
    citing = [p.relative_to(ROOT) for p in _project_text_files() if b"DESIGN" + b".md" in p.read_bytes()]
    assert not citing, f"cite docs/contracts.md instead, in {citing}"


def test_the_contracts_page_names_every_command_the_cli_has() -> None:
    contracts = (ROOT / "docs" / "contracts.md").read_text(encoding="utf-8")
    result = CliRunner().invoke(app, ["--help"])
    commands = re.findall(r"^│ (\w+)\s", result.output, re.M)
    assert commands, result.output
    missing = [c for c in commands if f"swarmbt {c}" not in contracts]
    assert not missing, f"docs/contracts.md does not name: {missing}"


# -- the defaults the scenario format page quotes are the model's -----------------------------------

SECTION = re.compile(r"^### `(world|swarm|stop)`\n(.*?)(?=^#)", re.S | re.M)
ROW = re.compile(r"^\| `([\w.]+)` \| [^|]* \| `([^`]+)` \|", re.M)


def _quoted_defaults() -> list[tuple[str, str, str]]:
    page = (ROOT / "docs" / "scenario-format.md").read_text(encoding="utf-8")
    return [(section, key, default) for section, body in SECTION.findall(page) for key, default in ROW.findall(body)]


def test_every_default_the_scenario_format_page_quotes_is_the_models() -> None:
    import math

    import yaml

    from swarmbt.scenario.model import StopSpec, SwarmSpec, WorldSpec

    models = {"world": WorldSpec(), "swarm": SwarmSpec(), "stop": StopSpec()}
    quoted = _quoted_defaults()
    assert len(quoted) >= 15, "the page's key tables were not found"
    for section, key, default in quoted:
        value: object = models[section]
        for part in key.split("."):
            assert hasattr(value, part), f"docs/scenario-format.md quotes {section}.{key}, which the model lacks"
            value = getattr(value, part)
        shown = {"π/4": math.pi / 4}.get(default)
        if shown is None:
            shown = yaml.safe_load(default)
        if isinstance(value, tuple):
            value = list(value)
        assert shown == value, f"docs/scenario-format.md: {section}.{key} defaults to {default}; the model: {value!r}"


# -- figures the pages quote that the project holds elsewhere ---------------------------------------

GOLDEN = ROOT / "tests" / "golden" / "digests.json"
# "27 golden digests", "27 of 27 golden digests", "golden digests: 27 of 27", "21 of 21 digests"
DIGEST_COUNT = re.compile(
    r"\b(\d+)(?: of (\d+))?(?: [\w-]+)? (?:golden )?digests\b|\bgolden digests\W{1,3}(\d+)(?: of (\d+))?", re.I)


def _digest_counts(text: str) -> list[int]:
    """Every count of golden digests a page's text quotes (both numbers of an "N of N")."""
    return [int(n) for match in DIGEST_COUNT.finditer(text) for n in match.groups() if n]


def test_every_quoted_count_of_golden_digests_is_the_files() -> None:
    import json

    held = len(json.loads(GOLDEN.read_text(encoding="utf-8")))
    bad = [f"{page.relative_to(ROOT)}: {n}" for page in PAGES if page.name != "history.md"
           for n in _digest_counts(page.read_text(encoding="utf-8")) if n != held]
    assert bad == [], f"tests/golden/digests.json holds {held} digests"


def test_the_digest_count_check_finds_a_stale_count() -> None:
    assert _digest_counts("all 27 of 27 golden digests; 21 digests; golden digests: 5 of 27") == [
        27, 27, 21, 5, 27]
    assert _digest_counts("the state digests of 3 seeds") == []


# "`spring_a` (3.75)", "`spring_a` is 3.75", "`spring_a` defaults to 3.75", "`spring_a`: 3.75"
TREE_DEFAULT = re.compile(r"`(\w+)`(?: \(| is | defaults to |: )(-?\d+(?:\.\d+)?)\b")
# docs/behaviors.md's "Parameters: `nest_crowd` (1) · ..." quote a node's defaults, which
# tests/behaviors/test_registry_coverage.py checks against the node (a tree parameter may share the name)
NODE_PARAMETERS = re.compile(r"Parameters: .*?(?=\n\n|\Z)", re.S)


def test_every_tree_parameter_default_the_docs_quote_is_the_trees() -> None:
    import json

    result = CliRunner().invoke(app, ["trees", "--json"])
    assert result.exit_code == 0, result.output
    defaults: dict[str, set[float]] = {}
    for tree in json.loads(result.output)["trees"]:
        for name, param in tree["params"].items():
            defaults.setdefault(name, set()).add(float(param["default"]))
    assert "spring_a" in defaults
    bad, checked = [], 0
    for page in PAGES:
        if page.name == "history.md":  # dated entries quote the values of their day
            continue
        text = _without_code_blocks(page.read_text(encoding="utf-8"))
        if page.name == "behaviors.md":
            text = NODE_PARAMETERS.sub("", text)
        for name, value in TREE_DEFAULT.findall(text):
            if name in defaults:
                checked += 1
                if float(value) not in defaults[name]:
                    bad.append(f"{page.relative_to(ROOT)}: `{name}` {value}, the trees: {sorted(defaults[name])}")
    assert checked >= 5, "the quotes of tree-parameter defaults were not found"
    assert bad == []
