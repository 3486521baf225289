"""Conversation manager: knowledge retrieval, answers, intents and sentence streaming."""
