"""The message catalogue lookup: every GUI string comes from app/ui/locale/<lang>.py through `t`.

Keys are stable identifiers ("teach.title"); values are str.format templates. Technical symbols (θ, d, a, α, q1,
X/Y/Z, RPY, MoveJ/MoveL) stay as they are in every language. Numbers are formatted by the caller, identically in all
languages (a dot as decimal separator).
"""

from __future__ import annotations

from typing import ClassVar

from app.robotfile import errors

from .locale import en, zh, zh_errors

LANGUAGES: dict[str, dict[str, str]] = {"en": en.MESSAGES, "zh": zh.MESSAGES}
LANGUAGE_NAMES: dict[str, str] = {"en": "English", "zh": "中文"}
DEFAULT_LANGUAGE = "en"


def check_language(lang: str) -> str:
    """lang if it is a known language code, else a ValueError naming the allowed ones."""
    if lang not in LANGUAGES:
        raise ValueError(f"unknown language {lang!r}; allowed: {', '.join(LANGUAGES)}")
    return lang


def t(lang: str, key: str, /, **params: object) -> str:
    """The message `key` in `lang`, formatted with params; falls back to English, then to the key itself."""
    template = LANGUAGES.get(lang, en.MESSAGES).get(key) or en.MESSAGES.get(key)
    if template is None:
        return key
    return template.format(**params) if params else template


# Error explanations by code (robot, scene, URDF, MATLAB and program files). English lives beside the errors themselves
# (app.robotfile.errors.TEMPLATES); other languages translate the same codes.
ERROR_CATALOGUES: dict[str, tuple[dict[str, str], dict[str, str]]] = {
    "en": (errors.TEMPLATES, errors.HINTS),
    "zh": (zh_errors.ERRORS, zh_errors.HINTS),
}


def translate_error(error: errors.RobotFileError, lang: str) -> str:
    """The error as str() gives it, with the explanation in `lang`: the file:line: key part stays as it is."""
    if lang == "en" or lang not in ERROR_CATALOGUES:
        return str(error)
    templates, hints = ERROR_CATALOGUES[lang]
    template = templates.get(error.code)
    if template is None:
        return str(error)
    text = template.format(**error.params)
    if error.hint is not None and error.hint in hints:
        text = f"{text}；{hints[error.hint].format(**error.params)}"
    parts = [p for p in (error.location, error.path) if p]
    return ": ".join([*parts, text])


class Translator:
    """A bound `t` for one language, recording every key it was asked for (the catalogue-coverage test reads it)."""

    used: ClassVar[set[str]] = set()  # shared on purpose: the coverage test walks all sessions

    def __init__(self, lang: str) -> None:
        self.lang = check_language(lang)

    def __call__(self, key: str, /, **params: object) -> str:
        Translator.used.add(key)
        return t(self.lang, key, **params)
