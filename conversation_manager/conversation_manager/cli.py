"""``./dec run conversation_manager ask [--knowledge FILE ...] "question"``: one answer as JSON, without ROS."""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Optional

from .core import ConversationCore, Settings
from .knowledge import KnowledgeError


def _default_knowledge() -> list[Path]:
    from dec_common.paths import config_dir

    from .conversation_manager_node import DEFAULT_KNOWLEDGE
    return [config_dir() / name for name in DEFAULT_KNOWLEDGE]


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="ask", description="Answer one question from a knowledge base and print "
                                     "JSON (intent, confidence, response, sources).")
    parser.add_argument("question", nargs="+", help="what the visitor says")
    parser.add_argument("--knowledge", action="append", default=[], metavar="FILE",
                        help="knowledge file or folder (repeatable; default: the project's exhibition)")
    parser.add_argument("--backend", choices=("extractive", "openai"), default="extractive")
    parser.add_argument("--base-url", default="http://127.0.0.1:8000/v1")
    parser.add_argument("--model", default="gpt-4o-mini")
    parser.add_argument("--api-key-env", default="OPENAI_API_KEY")
    parser.add_argument("--timeout", type=float, default=10.0)
    parser.add_argument("--mode", choices=("rag", "full_context"), default="rag")
    parser.add_argument("--top-k", type=int, default=5)
    parser.add_argument("--threshold", type=float, default=0.15)
    parser.add_argument("--max-sentences", type=int, default=3)
    parser.add_argument("--store", choices=("chroma", "numpy"), default="numpy",
                        help="numpy (default here: nothing written) or chroma (in --index-dir)")
    parser.add_argument("--index-dir", default="", help="chroma index folder (default: a temporary one)")
    parser.add_argument("--stream", action="store_true", help="print each sentence to stderr as it is finished")
    args = parser.parse_args(argv)
    files = [Path(k) for k in args.knowledge] or _default_knowledge()
    with tempfile.TemporaryDirectory(prefix="conversation_ask_") as tmp:
        settings = Settings(knowledge_files=files, index_dir=Path(args.index_dir or tmp), store=args.store,
                            top_k=args.top_k, similarity_threshold=args.threshold, retrieval_mode=args.mode,
                            max_response_sentences=args.max_sentences, backend=args.backend,
                            base_url=args.base_url, model=args.model, api_key_env=args.api_key_env,
                            timeout=args.timeout)
        try:
            core = ConversationCore(settings)
            core.load()
        except (KnowledgeError, ValueError, FileNotFoundError) as exc:
            print(f"ask: {exc}", file=sys.stderr)
            return 2
        on_sentence = (lambda s: print(f"[sentence] {s}", file=sys.stderr, flush=True)) if args.stream else None
        answer = core.answer(" ".join(args.question), on_sentence)
    out = answer.as_dict()
    print(json.dumps(out, ensure_ascii=False, indent=2))
    return 0 if answer.success else 1


if __name__ == "__main__":
    sys.exit(main())
