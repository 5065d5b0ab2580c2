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
