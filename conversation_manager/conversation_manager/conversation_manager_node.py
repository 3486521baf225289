"""conversation_manager (lifecycle): the /conversation_manager action answers a visitor's utterance from the
knowledge base (offline extractive answers, or any OpenAI-compatible LLM), with its intent and confidence;
each finished sentence goes to text_to_speech/input while the answer is still being generated."""
from __future__ import annotations

import os
import threading
from pathlib import Path
from typing import Any, Optional

from rclpy.callback_groups import ReentrantCallbackGroup
from std_msgs.msg import String
from std_srvs.srv import Trigger

from dec_common.action_server import DecActionServer
from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.parameters import ParamSpec
from dec_common.paths import config_dir, resolve_config_path
from dec_interfaces.action import ConversationManager
from dec_interfaces.srv import SetLanguage

from .core import ConversationCore, Settings
from .knowledge import KnowledgeError

DEFAULT_KNOWLEDGE = ["knowledge/dec_exhibition.json", "tour/dec_environment.yaml"]


class ConversationManagerNode(DecLifecycleNode):
    PARAMETERS = (
        ParamSpec("knowledge_files", list(DEFAULT_KNOWLEDGE), "Knowledge files or folders (DEC JSON, Markdown, "
                  "text, environment YAML); relative names are looked up in config/.", list_of=str),
        ParamSpec("index_dir", "", "Where the ChromaDB index and sentence cache live (empty: "
                  "$DEC_RUN_DIR/conversation_index when launched, else ~/.cache/pepper-tour/conversation_manager)."),
        ParamSpec("vector_store", "chroma", "Vector store of the passages.", choices=("chroma", "numpy")),
        ParamSpec("retrieval_mode", "rag", "rag: the top_k passages above the threshold; full_context: all.",
                  choices=("rag", "full_context")),
        ParamSpec("top_k", 5, "Passages retrieved per question.", minimum=1, maximum=50),
        ParamSpec("similarity_threshold", 0.15, "Cosine similarity below which a passage is not relevant.",
                  minimum=-1.0, maximum=1.0),
        ParamSpec("answer_threshold", 0.4, "Extractive backend: a best sentence below this similarity (or a best "
                  "passage below 0.75 of it) means 'I don't know'.", minimum=-1.0, maximum=1.0),
        ParamSpec("max_response_sentences", 3, "Longest answer (sentences).", minimum=1, maximum=10),
        ParamSpec("max_history_turns", 15, "Conversation turns kept.", minimum=1, maximum=200),
        ParamSpec("context_turns", 10, "Turns of history sent to the LLM.", minimum=0, maximum=200),
        ParamSpec("stream_to_tts", False, "Publish each finished sentence to text_to_speech/input (a goal's "
                  "stream field overrides this). Off by default: the DEC mission speaks {answer} itself."),
        ParamSpec("language", "english", "Answer language (other than English needs llm.backend openai)."),
        ParamSpec("venue", "the Digital Experience Center", "The place the robot guides visitors through."),
        ParamSpec("load_wait", 60.0, "How long a goal waits for the index still loading after configure (s).",
                  minimum=0.0, maximum=600.0),
        ParamSpec("max_prompt_length", 1000, "Longer prompts are refused (characters).", minimum=1, maximum=100000),
        ParamSpec("llm.backend", "extractive", "extractive: offline answers from the passages; openai: any "
                  "OpenAI-compatible chat endpoint (falls back to extractive on errors).",
                  choices=("extractive", "openai")),
        ParamSpec("llm.base_url", "http://127.0.0.1:8000/v1", "OpenAI-compatible API base URL."),
        ParamSpec("llm.model", "gpt-4o-mini", "Model name sent to the endpoint."),
        ParamSpec("llm.api_key_env", "OPENAI_API_KEY", "Environment variable holding the API key (never logged)."),
        ParamSpec("llm.api_key_file", "", "File whose first line is the API key, used when llm.api_key_env is "
                  "unset (keys are never parameters: they would show in parameter dumps)."),
        ParamSpec("llm.timeout", 10.0, "Longest wait for the connection, the first token and each next one (s).",
                  minimum=0.1, maximum=300.0),
        ParamSpec("llm.max_duration", 60.0, "Longest whole answer (s).", minimum=1.0, maximum=600.0),
        ParamSpec("llm.temperature", 0.2, "Sampling temperature.", minimum=0.0, maximum=2.0),
        ParamSpec("llm.max_tokens", 400, "Longest reply (tokens).", minimum=16, maximum=8192),
        ParamSpec("llm.json_mode", False, "Ask for response_format json_object (for endpoints that support it)."),
        ParamSpec("llm.system_prompt", "", "System prompt template (empty: the built-in one; placeholders {venue}, "
                  "{language}, {max_sentences}, {intents}, {knowledge})."),
    )

    def __init__(self, **kwargs: Any):
        super().__init__("conversation_manager", **kwargs)
        self.core: Optional[ConversationCore] = None
        self.server: Optional[DecActionServer] = None
        self.tts_pub = None
        self.our_services: list = []
        self.active = False
        self._core_lock = threading.Lock()
        self.ready = threading.Event()    # set when the background load finished (load_error says how)
        self.load_error = ""
        self.loader: Optional[threading.Thread] = None

    # ------------------------------------------------------------------ lifecycle
    def _settings(self, p: dict[str, Any]) -> Settings:
        files = []
        for name in p["knowledge_files"]:
            path = Path(name).expanduser()
            if not path.exists():
                try:
                    path = resolve_config_path(name) if not (config_dir() / name).is_dir() else config_dir() / name
                except FileNotFoundError as exc:
                    raise KnowledgeError(f"knowledge file '{name}': {exc}") from exc
            files.append(path)
        index_dir = p["index_dir"] or (str(Path(os.environ["DEC_RUN_DIR"]) / "conversation_index")
                                       if os.environ.get("DEC_RUN_DIR") else "")
        return Settings(knowledge_files=files, index_dir=Path(index_dir) if index_dir else None,
                        store=p["vector_store"], top_k=p["top_k"], similarity_threshold=p["similarity_threshold"],
                        retrieval_mode=p["retrieval_mode"], max_response_sentences=p["max_response_sentences"],
                        answer_threshold=p["answer_threshold"], backend=p["llm.backend"],
                        base_url=p["llm.base_url"], model=p["llm.model"], api_key_env=p["llm.api_key_env"],
                        api_key_file=p["llm.api_key_file"],
                        timeout=p["llm.timeout"], max_duration=p["llm.max_duration"],
                        temperature=p["llm.temperature"], max_tokens=p["llm.max_tokens"],
                        json_mode=p["llm.json_mode"], system_prompt=p["llm.system_prompt"], venue=p["venue"],
                        max_history_turns=p["max_history_turns"], context_turns=p["context_turns"])

    def acquire(self, params: dict[str, Any]) -> None:
        settings = self._settings(params)
        core = ConversationCore(settings)
        reason = core.set_language(params["language"])
        if reason is not None:
            raise ValueError(f"parameter 'language': {reason}")
        core.read_knowledge()      # a bad knowledge file fails configure; the index is built in the background
        self.core = core
        self.ready.clear()
        self.load_error = ""
        self.loader = threading.Thread(target=self._load, args=(core,), name="knowledge-loader", daemon=True)
        self.loader.start()
        if settings.backend == "openai" and not core.api_key:
            self.get_logger().warning(f"${settings.api_key_env} is not set: calling {settings.base_url} without "
                                      f"an API key")
        group = ReentrantCallbackGroup()
        self.tts_pub = self.create_lifecycle_publisher(String, self.interface("tts_input"),
                                                       self.interface_qos("tts_input"))
        self.server = DecActionServer(self, ConversationManager, self.interface("conversation_action"), self._execute,
                                      validate=self._validate, callback_group=group)
        self.our_services = [
            self.create_service(Trigger, self.interface("conversation_clear_history"), self._clear_history,
                                callback_group=group),
            self.create_service(Trigger, self.interface("conversation_reload_knowledge"), self._reload,
                                callback_group=group),
            self.create_service(SetLanguage, self.interface("conversation_set_language"), self._set_language,
                                callback_group=group),
        ]
        self.get_logger().info(f"backend {settings.backend}" + (
            f" ({settings.model} at {settings.base_url})" if settings.backend == "openai" else "")
            + "; loading the knowledge index in the background")

    def _load(self, core: ConversationCore) -> None:
        """The embedder, intent examples and the index (seconds on a cold cache): after configure, so the
        launch does not wait; goals wait for it (load_wait)."""
        try:
            with self._core_lock:
                info = core.load()
        except Exception as exc:   # reported to every goal and in the log; the node keeps running
            self.load_error = f"{type(exc).__name__}: {exc}"
            self.get_logger().error(f"loading the knowledge failed: {self.load_error}")
        else:
            self.get_logger().info(
                f"{info['passages']} passages ({info['sentences']} sentences) from {len(info['files'])} file(s), "
                f"index {'built' if info['rebuilt'] else 'reused'}, ready {info['seconds']:.2f} s after configure")
        finally:
            self.ready.set()

    def start(self) -> None:
        self.active = True

    def stop(self) -> None:
        self.active = False
        if self.server is not None:
            self.server.stop_active()

    def release(self) -> None:
        self.active = False
        if self.loader is not None:
            self.loader.join(timeout=60.0)
            self.loader = None
        if self.server is not None:
            self.server.destroy()
            self.server = None
        for srv in self.our_services:
            self.destroy_service(srv)
        self.our_services = []
        if self.tts_pub is not None:
            self.destroy_lifecycle_publisher(self.tts_pub)
            self.tts_pub = None
        self.core = None

    # ------------------------------------------------------------------ requests
    def _validate(self, goal) -> Optional[str]:
        if not self.active or self.core is None:
            return "conversation_manager is not active"
        if not goal.prompt.strip():
            return "empty prompt: nothing to answer"
        if len(goal.prompt) > self.params["max_prompt_length"]:
            return f"prompt is {len(goal.prompt)} characters; max_prompt_length is {self.params['max_prompt_length']}"
        if goal.stream not in (ConversationManager.Goal.STREAM_DEFAULT, ConversationManager.Goal.STREAM_ON,
                               ConversationManager.Goal.STREAM_OFF):
            return f"stream must be 0 (parameter), 1 (on) or 2 (off), got {goal.stream}"
        return None

    def _execute(self, ctx):
        goal = ctx.goal
        stream = {ConversationManager.Goal.STREAM_ON: True, ConversationManager.Goal.STREAM_OFF: False}.get(
            goal.stream, self.params["stream_to_tts"])
        pub = self.tts_pub
        if not self.ready.is_set():
            ctx.feedback(force=True, status="searching")
            waited = 0.0
            while not self.ready.wait(0.05):
                waited += 0.05
                if ctx.stop_requested:
                    return False, "cancelled while the knowledge was loading", {}
                if waited > self.params["load_wait"]:
                    return False, f"the knowledge index is still loading after {self.params['load_wait']:g} s", {}
        if self.load_error:
            return False, f"the knowledge could not be loaded: {self.load_error}", {}

        def on_sentence(sentence: str) -> None:
            if pub is not None and not ctx.stop_requested:
                pub.publish(String(data=sentence))

        with self._core_lock:    # one answer at a time (history order); a pre-empted one stops quickly
            core = self.core
            if core is None:
                return False, "conversation_manager is not configured", {}
            answer = core.answer(goal.prompt, on_sentence if stream else None, lambda: ctx.stop_requested,
                                 lambda status: ctx.feedback(force=True, status=status))
        self.debug(f"{goal.prompt!r} -> {answer.intent} ({answer.confidence:.2f}): {answer.response!r} "
                   f"[{answer.message}]")
        if ctx.stop_requested and answer.success:
            answer.success, answer.message = False, "cancelled"
        return answer.success, answer.message, {"response": answer.response, "intent": answer.intent,
                                                "confidence": float(answer.confidence), "sources": answer.sources}

    def _clear_history(self, request, response):
        core = self.core
        if core is None:
            response.success, response.message = False, "conversation_manager is not configured"
            return response
        n = core.clear_history()
        response.success, response.message = True, f"cleared {n} turn(s) of history"
        return response

    def _reload(self, request, response):
        core = self.core
        if core is None:
            response.success, response.message = False, "conversation_manager is not configured"
            return response
        if not self.ready.is_set() or self.load_error:
            response.success, response.message = False, self.load_error or "the knowledge is still loading"
            return response
        try:
            with self._core_lock:
                info = core.load()
        except (KnowledgeError, OSError, ValueError) as exc:
            response.success, response.message = False, f"reload failed (the previous knowledge stays): {exc}"
            return response
        response.success = True
        response.message = (f"{info['passages']} passages from {len(info['files'])} file(s); index "
                            f"{'rebuilt' if info['rebuilt'] else 'unchanged'}")
        return response

    def _set_language(self, request, response):
        core = self.core
        if core is None:
            response.success, response.message = False, "conversation_manager is not configured"
            return response
        reason = core.set_language(request.language)
        response.success = reason is None
        response.message = reason or f"answering in {core.settings.language}"
        return response


def main(args: Optional[list[str]] = None) -> None:
    spin_node(ConversationManagerNode, args, threads=4)


if __name__ == "__main__":
    main()
