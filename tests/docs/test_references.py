"""Every section a file cites resolves, and the docs do not narrate their own history.

A citation is `docs/NAME.md §N` (or `NAME.md §N`, or a range `§N–M`) for the documents
below; inside one of them a bare `§N` is its own section N. The checks run on the files git
tracks.
"""

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
THIS_FILE = "tests/docs/test_references.py"
DOCS = {name: ROOT / "docs" / f"{name}.md" for name in ("model", "results", "ablations", "learners", "robustness")}
SECTION = r"(\d+(?:\.\d+)?)"
CITATION = re.compile(rf"(?:docs/)?(model|results|ablations|learners|robustness)\.md §{SECTION}(?:–{SECTION})?")
BARE = re.compile(rf"(?<![\w.]\.md )(?<!\.md's )§{SECTION}(?:–{SECTION})?")
# Words that narrate the order of the work rather than say what is.
HISTORY = re.compile(
    r"\b(?:sessions?|(?:first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|"
    r"eleventh|twelfth|[a-z]+teenth|twentieth|twenty-[a-z]+) (?:session|round)|this time|"
    r"later on|earlier sessions?|rounds of work)\b(?! limit)",
    re.IGNORECASE,
)


def tracked_text_files():
    names = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout.split()
    for name in names:
        path = ROOT / name
        if path.suffix in {".png", ".svg", ".wasm", ".fmu", ".ico"} or not path.is_file():
            continue
        try:
            yield name, path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue


def sections(path):
    """The section numbers of a document's headings (`## 2. Tables`, `### 2.1 Calibration`)."""
    found = set()
    for line in path.read_text(encoding="utf-8").splitlines():
        m = re.match(r"#{2,4} (\d+(?:\.\d+)?)\.?\s", line)
        if m:
            found.add(m.group(1))
    return found


HEADINGS = {name: sections(path) for name, path in DOCS.items()}
# Files whose bare § numbers are another document's sections.
OWN = {"experiments/ablations.sh": "ablations"}


def nearby_document(text, at):
    """The document named last within the 120 characters before `at` (`docs/model.md §1, §2`)."""
    names = re.findall(r"(model|results|ablations|learners)\.md", text[max(0, at - 120) : at])
    return names[-1] if names else None


def listed_after(text, at):
    """The document whose citation this one continues (`docs/ablations.md §5.2, §5.5`)."""
    m = re.search(
        r"(model|results|ablations|learners)\.md §[\d.–]+(?:(?:, | and | or )§[\d.–]+)*(?:, | and | or )$",
        text[max(0, at - 80) : at],
    )
    return m.group(1) if m else None


def unresolved():
    for name, text in tracked_text_files():
        if name == THIS_FILE:
            continue
        own = OWN.get(name) or next((doc for doc, p in DOCS.items() if p == ROOT / name), None)
        for m in CITATION.finditer(text):
            for number in filter(None, m.groups()[1:]):
                if number not in HEADINGS[m.group(1)]:
                    yield f"{name}: {m.group(0)} (no section {number} in docs/{m.group(1)}.md)"
        for m in BARE.finditer(text):
            doc = listed_after(text, m.start()) or own or nearby_document(text, m.start())
            if doc is None:
                yield f"{name}: bare {m.group(0)} (say which document: docs/NAME.md {m.group(0)})"
                continue
            for number in filter(None, m.groups()):
                if number not in HEADINGS[doc]:
                    yield f"{name}: {m.group(0)} (no section {number} in docs/{doc}.md)"


def test_every_cited_section_exists():
    problems = list(unresolved())
    assert not problems, "\n".join(problems)


def test_the_shared_spec_is_cited_through_docs_model_md():
    cites = [name for name, text in tracked_text_files() if "MODEL" + ".md" in text]
    assert not cites, f"cite docs/model.md instead in {cites}"


def test_no_file_narrates_the_order_of_the_work():
    lines = [
        f"{name}:{i + 1}: {line.strip()}"
        for name, text in tracked_text_files()
        if name != THIS_FILE
        for i, line in enumerate(text.splitlines())
        if HISTORY.search(line)
    ]
    assert not lines, "\n".join(lines)


def test_the_checker_sees_a_broken_citation():
    assert list(CITATION.finditer("see docs/results.md §99.9"))
    assert "99.9" not in HEADINGS["results"]
    assert HISTORY.search("as the twelfth session found")


def test_every_figure_is_shown_by_a_document():
    shown = "".join(p.read_text(encoding="utf-8") for p in (ROOT / "docs").glob("*.md"))
    shown += (ROOT / "README.md").read_text(encoding="utf-8")
    unshown = [p.name for p in (ROOT / "docs").glob("*.svg") if p.name not in shown]
    assert not unshown, f"no document shows {unshown}"
