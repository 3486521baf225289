"""Knowledge passages from DEC's JSON knowledge files, Markdown/text files and the environment knowledge base.

DEC's JSON format: a top-level object whose values are one object or a list of objects. Every object with a
``text`` field is a passage titled by its ``name`` (or ``id``); its ``keywords`` and any other string fields
(location, status, regions, ...) are kept as metadata and are searchable too.
"""
from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Optional

import yaml

#: bump when the passage format or the indexed text changes, so old indexes are rebuilt
FORMAT_VERSION = "1"
SUFFIXES = (".json", ".md", ".markdown", ".txt", ".yaml", ".yml")


class KnowledgeError(ValueError):
    """A knowledge file that cannot be read (the message names the file and the problem)."""


@dataclass
class Passage:
    """One searchable piece of knowledge."""
    id: str
    title: str
    text: str
    keywords: list[str] = field(default_factory=list)
    metadata: dict[str, str] = field(default_factory=dict)
    source: str = ""
    category: str = ""

    def document(self) -> str:
        """The text that is embedded and searched: title, keywords, metadata and the passage."""
        parts = [self.title]
        if self.keywords:
            parts.append("Keywords: " + ", ".join(self.keywords))
        parts.extend(f"{k.replace('_', ' ').capitalize()}: {v}" for k, v in self.metadata.items())
        parts.append(self.text)
        return "\n".join(p for p in parts if p)


def _as_keywords(value) -> list[str]:
    if isinstance(value, str):
        return [k.strip() for k in re.split(r"[,;]", value) if k.strip()]
    if isinstance(value, list):
        return [str(k).strip() for k in value if str(k).strip()]
    return []


def _string_fields(obj: dict) -> dict[str, str]:
    meta = {}
    for key, value in obj.items():
        if key in ("text", "name", "id", "keywords"):
            continue
        if isinstance(value, str) and value.strip():
            meta[key] = value.strip()
        elif isinstance(value, list) and value and all(isinstance(v, str) for v in value):
            meta[key] = ", ".join(v.strip() for v in value)
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            meta[key] = str(value)
    return meta


def load_json(path: Path) -> list[Passage]:
    """Passages of a DEC knowledge JSON file."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise KnowledgeError(f"{path}: {exc}") from exc
    if not isinstance(data, dict):
        raise KnowledgeError(f"{path}: the top level must be an object (category -> object or list of objects)")
    passages = []
    for category, value in data.items():
        items = value if isinstance(value, list) else [value]
        for n, obj in enumerate(items):
            if not isinstance(obj, dict) or not isinstance(obj.get("text"), str) or not obj["text"].strip():
                continue
            title = str(obj.get("name") or obj.get("id") or f"{category} {n + 1}").strip()
            pid = str(obj.get("id") or f"{category}-{n + 1}")
            passages.append(Passage(id=f"{path.stem}:{category}:{pid}", title=title, text=obj["text"].strip(),
                                    keywords=_as_keywords(obj.get("keywords")), metadata=_string_fields(obj),
                                    source=str(path), category=str(category)))
    return passages


def load_markdown(path: Path) -> list[Passage]:
    """One passage per section (a heading line starts one); text before the first heading is one too.
    Plain text without headings: one passage per paragraph block separated by blank lines."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise KnowledgeError(f"{path}: {exc}") from exc
    sections: list[tuple[str, list[str]]] = []
    title, body = path.stem.replace("_", " "), []
    has_headings = any(re.match(r"#{1,6}\s", ln) for ln in lines)
    for line in lines + ["# end"]:
        m = re.match(r"(#{1,6})\s+(.*)", line)
        if m or (not has_headings and not line.strip()):
            if any(b.strip() for b in body):
                sections.append((title, body))
            body = []
            if m:
                title = m.group(2).strip()
            continue
        body.append(line)
    passages = []
    for n, (title, body) in enumerate(sections):
        text = " ".join(b.strip() for b in body if b.strip())
        passages.append(Passage(id=f"{path.stem}:section-{n + 1}", title=title, text=text, source=str(path),
                                category="document"))
    return passages


def load_environment(path: Path, language: str = "english") -> list[Passage]:
    """The exhibits of a DEC environment knowledge base (YAML): title = location description, text = its
    message in ``language``."""
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise KnowledgeError(f"{path}: {exc}") from exc
    locations = data.get("locations") if isinstance(data, dict) else None
    if not isinstance(locations, dict):
        raise KnowledgeError(f"{path}: no 'locations' mapping (not an environment knowledge base)")
    passages = []
    for key, loc in locations.items():
        if not isinstance(loc, dict):
            continue
        text = loc.get(f"gesture_message_{language}") or loc.get("gesture_message_english") or ""
        title = str(loc.get("robot_location_description") or f"location {key}")
        if text.strip():
            passages.append(Passage(id=f"{path.stem}:location-{key}", title=title, text=text.strip(),
                                    source=str(path), category="exhibit"))
    return passages


def load_file(path: Path) -> list[Passage]:
    """Passages of one knowledge file, by its suffix."""
    path = Path(path)
    if not path.is_file():
        raise KnowledgeError(f"{path}: no such knowledge file")
    suffix = path.suffix.lower()
    if suffix == ".json":
        return load_json(path)
    if suffix in (".yaml", ".yml"):
        return load_environment(path)
    if suffix in (".md", ".markdown", ".txt"):
        return load_markdown(path)
    raise KnowledgeError(f"{path}: unknown knowledge file type (use {', '.join(SUFFIXES)})")


def expand(paths: Iterable[Path]) -> list[Path]:
    """Files as given; folders become their knowledge files (sorted)."""
    out = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(sorted(f for f in p.iterdir() if f.suffix.lower() in SUFFIXES and f.is_file()))
        else:
            out.append(p)
    return out


@dataclass
class KnowledgeBase:
    """Every passage of a set of knowledge files, and a hash of their content."""
    passages: list[Passage]
    files: list[Path]
    content_hash: str

    @classmethod
    def load(cls, paths: Iterable[Path], extra_hash: str = "") -> "KnowledgeBase":
        files = expand(paths)
        passages, digest = [], hashlib.sha256(f"format {FORMAT_VERSION} {extra_hash}".encode())
        seen: dict[str, int] = {}
        for f in files:
            data = Path(f).read_bytes() if Path(f).is_file() else b""
            digest.update(f"{Path(f).name}\0{len(data)}\0".encode() + data)
            for p in load_file(f):
                if p.id in seen:    # two files with one stem: keep both
                    seen[p.id] += 1
                    p.id = f"{p.id}#{seen[p.id]}"
                else:
                    seen[p.id] = 0
                passages.append(p)
        if not passages:
            raise KnowledgeError("the knowledge files hold no passages: " + ", ".join(map(str, files)))
        return cls(passages, files, digest.hexdigest())

    def by_id(self) -> dict[str, Passage]:
        return {p.id: p for p in self.passages}

    def titles(self, category: Optional[str] = None) -> list[str]:
        return [p.title for p in self.passages if category is None or p.category == category]
