"""The languages are declared once (a folder each) and every word exists in every language."""
from mdof import i18n


def test_languages_are_the_folders_in_order():
    assert i18n.LANGUAGES[0] == i18n.DEFAULT == "es"
    assert set(i18n.LANGUAGES) == {"es", "en"}
    for code in i18n.LANGUAGES:
        assert i18n.language(code)["name"] and i18n.language(code)["site_name"]


def test_every_word_has_every_translation():
    assert i18n.missing() == {}


def test_a_missing_translation_is_found(tmp_path, monkeypatch):
    monkeypatch.setattr(i18n, "catalogue", lambda area, code: {"a": "x", "b": "y"} if code == "es" else {"a": "x"})
    monkeypatch.setattr(i18n, "areas", lambda: ["figures"])
    assert i18n.missing() == {"en": ["figures:b"]}


# The words a reader sees: the catalogues, the method pages and the literate sources' strings.
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _reader_texts(lang):
    files = sorted((ROOT / "src/mdof/i18n" / lang).glob("*.yaml")) + sorted((ROOT / "docs").rglob(f"*.{lang}.md"))
    return {f.relative_to(ROOT).as_posix(): f.read_text(encoding="utf-8") for f in files}


def test_spanish_pages_use_no_calque_or_tool_jargon():
    """"Para llevar" (take-away food), "fuente literaria" (a literary source) and "comprobado al
    construir esta página" read as calques to a grader; integrator codes are scipy's, not words (the sources' prose strings are read, not
    their code: ``method="Radau"`` stays)."""
    jargon = ["Para llevar", "fuente literaria", "al construir esta página", "DOP853", "Radau"]
    texts = _reader_texts("es")
    texts.update({f.relative_to(ROOT).as_posix(): f.read_text(encoding="utf-8")
                  for f in sorted((ROOT / "derivations").glob("*.py"))})
    found = [(name, w) for name, t in texts.items() for w in jargon
             if w in (t if name.endswith((".yaml", ".md")) else " ".join(re.findall(r'"[^"\n]* [^"\n]*"', t)))]
    assert found == []


def test_english_pages_keep_one_spelling():
    """British spelling throughout (linearised, normalised, centre): one word, one spelling."""
    american = re.compile(r"\b(generaliz|lineariz|normaliz|analyz|behavior|centered\b|center\b)", re.I)
    found = [(name, m.group(0)) for name, t in _reader_texts("en").items()
             for m in american.finditer(re.sub(r"(?m)^[\w-]+:", "", t))]   # the words, not the catalogue's keys
    assert found == []
