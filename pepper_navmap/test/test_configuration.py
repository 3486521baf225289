"""The package's configuration file holds every parameter of the three nodes with its default."""
from pathlib import Path

import yaml

from dec_common.parameters import with_common
from pepper_navmap.localization_node import LocalizationNode
from pepper_navmap.map_server_node import MapServerNode
from pepper_navmap.navigator_node import NavigatorNode

CONFIG = Path(__file__).resolve().parents[1] / "config" / "pepper_navmap_configuration.yaml"


def test_configuration_matches_the_parameter_tables():
    config = yaml.safe_load(CONFIG.read_text())
    for name, cls in (("map_server", MapServerNode), ("localization", LocalizationNode),
                      ("navigator", NavigatorNode)):
        values = config[name]["ros__parameters"]
        specs = {s.name: s.default for s in with_common(cls.PARAMETERS)}
        assert values == specs, name
