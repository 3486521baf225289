"""Knowledge files (DEC JSON, Markdown, text, environment YAML), the numpy MiniLM embedder, and the vector
stores: ChromaDB persistent across clients, rebuilt when the knowledge content changes."""
import json

import numpy as np
import pytest

from conversation_manager.knowledge import KnowledgeBase, KnowledgeError, load_file
from conversation_manager.store import ChromaStore, NumpyStore


def write(path, data):
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


def test_dec_json_passages_titles_keywords_and_metadata(tmp_path):
    f = write(tmp_path / "kb.json", {
        "center": {"id": "c1", "text": "The centre shows technology.", "location": "Kigali"},
        "exhibits": [
            {"name": "Solar kiosk", "id": "solar", "keywords": ["solar", "energy"], "status": "working",
             "regions": ["East", "West"], "floor": 2, "text": "Panels charge phones."},
            {"name": "No text here", "keywords": ["x"]},
            "not an object",
        ],
        "version": "3",
    })
    passages = load_file(f)
    assert [p.title for p in passages] == ["c1", "Solar kiosk"]
    solar = passages[1]
    assert solar.keywords == ["solar", "energy"] and solar.category == "exhibits"
    assert solar.metadata == {"status": "working", "regions": "East, West", "floor": "2"}
    doc = solar.document()
    assert "Keywords: solar, energy" in doc and "Status: working" in doc and doc.endswith("Panels charge phones.")
    assert passages[0].metadata == {"location": "Kigali"}


def test_markdown_sections_text_paragraphs_and_environment_yaml(tmp_path, knowledge):
    md = write(tmp_path / "notes.md", "Intro line.\n\n# Drone\nIt flies.\nFar.\n\n## Printer\nIt prints.\n")
    assert [(p.title, p.text) for p in load_file(md)] == [("notes", "Intro line."), ("Drone", "It flies. Far."),
                                                          ("Printer", "It prints.")]
    txt = write(tmp_path / "faq.txt", "Open daily.\nFree entry.\n\nNo pets.\n")
    assert [p.text for p in load_file(txt)] == ["Open daily. Free entry.", "No pets."]
    env = load_file(knowledge[1])
    assert "Smart farming kiosk" in [p.title for p in env] and all(p.category == "exhibit" for p in env)


@pytest.mark.parametrize("content, message", [
    ("{not json", "kb.json"), ("[1, 2]", "top level must be an object"), ('{"a": {"name": "x"}}', "no passages")])
def test_bad_knowledge_files_are_refused_naming_the_file(tmp_path, content, message):
    f = write(tmp_path / "kb.json", content)
    with pytest.raises(KnowledgeError, match=message):
        KnowledgeBase.load([f])
    with pytest.raises(KnowledgeError, match="no such knowledge file"):
        KnowledgeBase.load([tmp_path / "missing.json"])
    with pytest.raises(KnowledgeError, match="unknown knowledge file type"):
        KnowledgeBase.load([write(tmp_path / "kb.csv", "a,b")])


def test_the_project_knowledge_covers_every_exhibit_of_the_environment(knowledge):
    kb = KnowledgeBase.load(knowledge)
    json_titles = {p.title.lower() for p in kb.passages if p.source.endswith(".json")}
    exhibits = [p.title.lower() for p in kb.passages if p.category == "exhibit" and p.title != "Welcome point"]
    assert exhibits and set(exhibits) <= json_titles


def test_content_hash_follows_the_content(tmp_path):
    f = write(tmp_path / "kb.json", {"a": {"name": "A", "text": "One."}})
    h1 = KnowledgeBase.load([f]).content_hash
    assert KnowledgeBase.load([f]).content_hash == h1
    write(f, {"a": {"name": "A", "text": "Two."}})
    assert KnowledgeBase.load([f]).content_hash != h1


def test_minilm_embeddings_are_unit_deterministic_and_meaningful(embedder):
    texts = ["A man is eating food.", "A man is eating a piece of bread.", "The girl is carrying a baby.",
             "Stock markets fell sharply today."]
    v = embedder.embed(texts)
    assert v.shape == (4, 384) and v.dtype == np.float32
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0, atol=1e-5)
    sims = v @ v.T
    assert sims[0, 1] > 0.6 > 0.2 > max(sims[0, 2], sims[0, 3], sims[1, 3])
    assert np.array_equal(embedder.embed(texts), v)                      # deterministic
    single = np.stack([embedder.embed_one(t) for t in texts])           # padding in a batch changes nothing
    assert np.allclose(single, v, atol=1e-5)
    assert embedder.embed([]).shape == (0, 384)


def _passages(tmp_path, text):
    f = write(tmp_path / "kb.json", {"exhibits": [
        {"name": "Drone", "text": "The drone carries blood to clinics."},
        {"name": "Printer", "text": text}]})
    return KnowledgeBase.load([f])


@pytest.mark.parametrize("kind", ["chroma", "numpy"])
def test_store_is_reused_for_the_same_content_and_rebuilt_when_it_changes(embedder, tmp_path, kind):
    def store():
        return ChromaStore(tmp_path / "chroma", embedder.embed) if kind == "chroma" else NumpyStore(embedder.embed)

    kb = _passages(tmp_path, "The printer makes plastic parts.")
    s = store()
    s.sync(kb.passages, kb.content_hash)
    assert s.rebuilt
    q = embedder.embed_one("Which machine makes plastic parts?")
    hits = s.query(q, 5)
    assert [h[0].split(":")[-1] for h in hits][0] == "exhibits-2" and 0.3 < hits[0][1] <= 1.0 + 1e-6
    if kind == "chroma":            # a new client (as in the next run) finds the persisted index
        s = store()
    s.sync(kb.passages, kb.content_hash)
    assert not s.rebuilt
    kb2 = _passages(tmp_path, "The printer is broken today.")            # edited knowledge: rebuilt
    s.sync(kb2.passages, kb2.content_hash)
    assert s.rebuilt
    best = s.query(embedder.embed_one("Is the printer broken?"), 1)[0]
    assert best[0].endswith("exhibits-2") and best[1] > 0.5
    if kind == "chroma":
        assert [c.name for c in s.client.list_collections()] == ["knowledge_" + kb2.content_hash[:32]]
