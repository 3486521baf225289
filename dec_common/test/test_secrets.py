"""Secrets come from the environment or a key file, with errors that name the place, never the value."""
import pytest

from dec_common.secrets import SecretError, read_secret, redact, where_to_put


def test_environment_first_then_file(tmp_path, monkeypatch):
    key_file = tmp_path / "key.txt"
    key_file.write_text("sk-from-file\nsecond line ignored\n")
    monkeypatch.setenv("MY_KEY", "  sk-from-env ")
    assert read_secret("API key", "MY_KEY", str(key_file)) == "sk-from-env"
    monkeypatch.delenv("MY_KEY")
    assert read_secret("API key", "MY_KEY", str(key_file)) == "sk-from-file"
    assert read_secret("API key", "MY_KEY", "") == ""


def test_a_named_file_must_exist_and_hold_a_key(tmp_path):
    with pytest.raises(SecretError, match="cannot read the key file .*missing.txt"):
        read_secret("API key", "", str(tmp_path / "missing.txt"))
    (tmp_path / "empty.txt").write_text("\n")
    with pytest.raises(SecretError, match="is empty"):
        read_secret("API key", "", str(tmp_path / "empty.txt"))


def test_messages_and_redaction():
    assert where_to_put("ElevenLabs API key", "ELEVENLABS_API_KEY", "elevenlabs_api_key_file") == \
        "no ElevenLabs API key: put it in the ELEVENLABS_API_KEY environment variable or a file named by the " \
        "elevenlabs_api_key_file parameter"
    assert redact("header xi-api-key: sk-123456 sent", "sk-123456", "") == "header xi-api-key: *** sent"
