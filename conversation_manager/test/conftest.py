"""Shared fixtures: one MiniLM embedder per test session, cores over the project's knowledge."""
from pathlib import Path

import pytest

from conversation_manager.core import ConversationCore, Settings
from conversation_manager.embedding import shared_embedder

ROOT = Path(__file__).resolve().parents[2]
KNOWLEDGE = [ROOT / "config" / "knowledge" / "dec_exhibition.json", ROOT / "config" / "tour" / "dec_environment.yaml"]
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def knowledge():
    """The project's exhibition knowledge file and the environment knowledge base."""
    return list(KNOWLEDGE)


@pytest.fixture(scope="session")
def data_dir():
    return DATA


@pytest.fixture(scope="session")
def embedder():
    return shared_embedder()


@pytest.fixture(scope="session")
def project_core(embedder, tmp_path_factory):
    """The extractive core over the project's knowledge (numpy store), shared by read-only tests."""
    core = ConversationCore(Settings(knowledge_files=KNOWLEDGE, index_dir=tmp_path_factory.mktemp("index"),
                                     store="numpy"), embedder=embedder, api_key="")
    core.load()
    return core


@pytest.fixture(scope="session")
def shared_index(tmp_path_factory):
    return tmp_path_factory.mktemp("shared_index")


@pytest.fixture
def make_core(embedder, shared_index):
    """A core over the project's knowledge (numpy store, sentence cache shared by the session)."""
    def make(**kw):
        kw.setdefault("knowledge_files", KNOWLEDGE)
        kw.setdefault("index_dir", shared_index)
        kw.setdefault("store", "numpy")
        api_key = kw.pop("api_key", "")
        core = ConversationCore(Settings(**kw), embedder=embedder, api_key=api_key)
        core.load()
        return core
    return make
