"""The shipped configuration file lists every parameter of the node with its default."""
from pathlib import Path

import yaml

from dec_common.parameters import with_common
from speech_event.speech_event_node import SpeechEventNode

CONFIG = Path(__file__).resolve().parents[1] / "config" / "speech_event_configuration.yaml"


def test_configuration_file_matches_the_parameter_table():
    values = yaml.safe_load(CONFIG.read_text())["speech_event"]["ros__parameters"]
    specs = {s.name: s for s in with_common(SpeechEventNode.PARAMETERS)}
    assert set(values) == set(specs)
    for name, spec in specs.items():
        assert values[name] == spec.default, name
        spec.validate(values[name])
