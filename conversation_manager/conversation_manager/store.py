"""Vector stores for knowledge passages: ChromaDB (persistent, cosine) and a numpy stand-in, one interface.

Both are keyed by the knowledge base's content hash: an index built from other content is rebuilt, so
edited knowledge files take effect (DEC built its collection only when it was empty)."""
from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Callable, Optional, Protocol, Sequence

import numpy as np

from .knowledge import Passage

Embed = Callable[[Sequence[str]], np.ndarray]
log = logging.getLogger(__name__)


class VectorStore(Protocol):
    rebuilt: bool     # whether the last sync built the index (False: it was reused)

    def sync(self, passages: Sequence[Passage], content_hash: str) -> None:
        """Make the index hold exactly these passages (rebuilding it when the hash differs)."""

    def query(self, vector: np.ndarray, k: int) -> list[tuple[str, float]]:
        """The ``k`` nearest passages as (passage id, cosine similarity), best first."""


class NumpyStore:
    """Brute-force cosine search over an in-memory matrix (no persistence)."""

    def __init__(self, embed: Embed):
        self.embed = embed
        self.ids: list[str] = []
        self.matrix = np.zeros((0, 1), np.float32)
        self.content_hash = ""
        self.rebuilt = False

    def sync(self, passages: Sequence[Passage], content_hash: str) -> None:
        self.rebuilt = content_hash != self.content_hash
        if self.rebuilt:
            self.ids = [p.id for p in passages]
            self.matrix = self.embed([p.document() for p in passages])
            self.content_hash = content_hash

    def query(self, vector: np.ndarray, k: int) -> list[tuple[str, float]]:
        if not self.ids:
            return []
        sims = self.matrix @ vector
        order = np.argsort(-sims)[:k]
        return [(self.ids[i], float(sims[i])) for i in order]


def _chroma_embedding_function(embed: Embed):
    """Our embedder as a chromadb EmbeddingFunction, so chroma never loads its default (downloaded) model."""
    from chromadb.api.types import Documents, EmbeddingFunction, Embeddings

    class MiniLMFunction(EmbeddingFunction[Documents]):
        def __init__(self) -> None:
            pass

        def __call__(self, input: Documents) -> Embeddings:   # noqa: A002 (chromadb's parameter name)
            return [row for row in embed(list(input))]

        @staticmethod
        def name() -> str:
            return "pepper_tour_minilm_numpy"

        def get_config(self) -> dict:
            return {}

        @staticmethod
        def build_from_config(config: dict) -> "MiniLMFunction":
            return MiniLMFunction()

        def is_legacy(self) -> bool:
            return False

    return MiniLMFunction()


class ChromaStore:
    """A ChromaDB PersistentClient collection in ``path`` (cosine space, telemetry off)."""

    PREFIX = "knowledge_"

    def __init__(self, path: Path, embed: Embed):
        os.environ.setdefault("ANONYMIZED_TELEMETRY", "False")
        import chromadb
        from chromadb.config import Settings

        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)
        self.embed = embed
        self.client = chromadb.PersistentClient(path=str(self.path), settings=Settings(anonymized_telemetry=False,
                                                                                      allow_reset=False))
        self.function = _chroma_embedding_function(embed)
        self.collection = None
        self.rebuilt = False

    def sync(self, passages: Sequence[Passage], content_hash: str) -> None:
        name = self.PREFIX + content_hash[:32]
        existing = {c.name if hasattr(c, "name") else str(c) for c in self.client.list_collections()}
        if name in existing:
            col = self.client.get_collection(name, embedding_function=self.function)
            if col.count() == len(passages):
                self.collection, self.rebuilt = col, False
                self._drop_others(existing, name)
                return
            self.client.delete_collection(name)
        col = self.client.create_collection(name, embedding_function=self.function,
                                            metadata={"hnsw:space": "cosine", "content_hash": content_hash})
        docs = [p.document() for p in passages]
        col.add(ids=[p.id for p in passages], documents=docs, embeddings=self.embed(docs),
                metadatas=[{"title": p.title, "source": Path(p.source).name, "category": p.category or "-"}
                           for p in passages])
        self.collection, self.rebuilt = col, True
        self._drop_others(existing, name)

    def _drop_others(self, existing: set, keep: str) -> None:
        for other in existing:
            if other.startswith(self.PREFIX) and other != keep:
                try:
                    self.client.delete_collection(other)
                except Exception as exc:   # another process may have removed it first
                    log.debug("could not delete %s: %s", other, exc)

    def query(self, vector: np.ndarray, k: int) -> list[tuple[str, float]]:
        if self.collection is None:
            return []
        k = min(k, self.collection.count())
        if k <= 0:
            return []
        res = self.collection.query(query_embeddings=[vector], n_results=k, include=["distances"])
        return [(pid, 1.0 - float(d)) for pid, d in zip(res["ids"][0], res["distances"][0])]


def make_store(kind: str, path: Optional[Path], embed: Embed):
    """``chroma`` (persistent in ``path``) or ``numpy``."""
    if kind == "chroma":
        if path is None:
            raise ValueError("the chroma store needs a folder")
        return ChromaStore(path, embed)
    if kind == "numpy":
        return NumpyStore(embed)
    raise ValueError(f"unknown vector store '{kind}' (chroma or numpy)")
