"""map_server: a Nav2 map file as the latched ``map`` topic, a keep-out filter mask beside it, load_map.

Configure loads the map (and the mask, when ``keepout_mask_yaml`` is set); activate publishes both
(transient local, so late subscribers get them); ``map_server/load_map`` (dec_interfaces/LoadMap, Nav2's
fields) replaces the map at run time and publishes it again.
"""
from __future__ import annotations

import threading
from pathlib import Path
from typing import Any, Optional

from nav_msgs.msg import OccupancyGrid
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup

from dec_common.lifecycle_node import DecLifecycleNode, spin_node
from dec_common.occupancy_map import MapError, OccupancyMap, load_map, resolve_map_yaml
from dec_common.parameters import ParamSpec
from dec_common.paths import config_dir
from dec_interfaces.srv import LoadMap

from .ros_convert import grid_to_msg

DEFAULT_MAP = "maps/dec_exhibition.yaml"


def resolve_map(value: str) -> Path:
    """A map YAML named by a parameter or request: a path, or a name under config/ (maps/...)."""
    return resolve_map_yaml(value)


class MapServerNode(DecLifecycleNode):
    PARAMETERS = [
        ParamSpec("yaml_filename", DEFAULT_MAP, "Nav2 map YAML (a path, or a name under config/)."),
        ParamSpec("keepout_mask_yaml", "", "Keep-out filter mask YAML in Nav2's format (empty: none)."),
        ParamSpec("frame_id", "map", "Frame of the published maps."),
    ]

    def __init__(self, **kwargs: Any):
        super().__init__("map_server", **kwargs)
        self.map_pub = self.mask_pub = self.load_srv = None
        self.occupancy: Optional[OccupancyMap] = None
        self.mask: Optional[OccupancyMap] = None
        self._lock = threading.Lock()

    def acquire(self, params: dict[str, Any]) -> None:
        try:
            self.occupancy = load_map(resolve_map(params["yaml_filename"]))
            self.mask = load_map(resolve_map(params["keepout_mask_yaml"])) if params["keepout_mask_yaml"] else None
        except (MapError, FileNotFoundError) as exc:
            raise ValueError(f"cannot load the map: {exc}") from exc
        self.map_pub = self.create_lifecycle_publisher(OccupancyGrid, self.interface("map"), self.interface_qos("map"))
        self.mask_pub = self.create_lifecycle_publisher(OccupancyGrid, self.interface("keepout_mask"),
                                                        self.interface_qos("keepout_mask"))
        self.load_srv = self.create_service(LoadMap, self.interface("load_map"), self._on_load_map,
                                            callback_group=MutuallyExclusiveCallbackGroup())
        size = self.occupancy.grid.shape
        self.get_logger().info(f"map {self.occupancy.source}: {size[1]}x{size[0]} cells at "
                               f"{self.occupancy.resolution} m" + (f", keep-out mask {self.mask.source}"
                                                                   if self.mask else ""))

    def start(self) -> None:
        self._publish()

    def stop(self) -> None:
        pass

    def release(self) -> None:
        if self.load_srv is not None:
            self.destroy_service(self.load_srv)
        for pub in (self.map_pub, self.mask_pub):
            if pub is not None:
                self.destroy_lifecycle_publisher(pub)
        self.map_pub = self.mask_pub = self.load_srv = None

    def _publish(self) -> Optional[OccupancyGrid]:
        stamp = self.get_clock().now().to_msg()
        with self._lock:
            msg = grid_to_msg(self.occupancy, self.params["frame_id"], stamp)
            self.map_pub.publish(msg)
            if self.mask is not None:
                self.mask_pub.publish(grid_to_msg(self.mask, self.params["frame_id"], stamp))
        return msg

    def _on_load_map(self, request: LoadMap.Request, response: LoadMap.Response) -> LoadMap.Response:
        try:
            path = resolve_map(request.map_url)
        except FileNotFoundError as exc:
            self.get_logger().warning(f"load_map: {exc}")
            response.result = LoadMap.Response.RESULT_MAP_DOES_NOT_EXIST
            return response
        try:
            occupancy = load_map(path)
        except MapError as exc:
            self.get_logger().warning(f"load_map: {exc}")
            image_problem = "image" in str(exc) and "cannot read map image" in str(exc)
            response.result = (LoadMap.Response.RESULT_INVALID_MAP_DATA if image_problem
                               else LoadMap.Response.RESULT_INVALID_MAP_METADATA)
            return response
        with self._lock:
            self.occupancy = occupancy
        self.get_logger().info(f"loaded map {path}")
        msg = self._publish() if self.map_pub is not None else None
        response.map = msg if msg is not None else grid_to_msg(occupancy, self.params["frame_id"],
                                                                self.get_clock().now().to_msg())
        response.result = LoadMap.Response.RESULT_SUCCESS
        return response


def main(args: Optional[list[str]] = None) -> None:
    spin_node(MapServerNode, args, threads=2)


__all__ = ["MapServerNode", "main", "config_dir"]


if __name__ == "__main__":
    main()
