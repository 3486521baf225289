"""The lifecycle node every pepper-tour module is built on.

A subclass lists its parameters once in ``PARAMETERS`` and implements four hooks:

* ``acquire(params)``  - on_configure: create publishers, servers, clients, load files
* ``start()``          - on_activate: subscriptions, timers (lifecycle publishers are enabled by the base)
* ``stop()``           - on_deactivate: cancel what ``start`` began
* ``release()``        - on_cleanup and on_shutdown: destroy what ``acquire`` created

In verbose mode every subscription and lifecycle publisher also logs what it receives and publishes, one line
per topic every 2 s (``dec_common.verbose``). Plain (non-lifecycle) nodes derive from ``DecNode``: the same
parameter table and traffic log, the parameters read once at start-up.

Cross-node names come from the interface registry (config/interfaces.yaml): ``self.interface("tts_action")``
gives the ROS name for this node (camera topics by its ``camera_type`` parameter, per-node
``interface_overrides`` applied) and ``self.interface_qos(...)`` its QoS profile.

A bad parameter value makes ``configure`` fail with a log line naming the key and the allowed values; an
exception in a hook makes the transition fail (not the process), and a failed ``acquire`` releases what it
made so configure can be retried.
"""
from __future__ import annotations

import traceback
from typing import Any, Callable, Optional, Sequence

from lifecycle_msgs.msg import Transition
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.node import Node
from rclpy.parameter import Parameter

from .interfaces import InterfaceError, InterfaceRegistry
from .log_levels import log_at
from .parameters import ParameterError, ParamSpec, validate_all, with_common
from .qos import profile as qos_profile
from .verbose import TrafficLog

_TRANSITION_IDS = {
    Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_CLEANUP, Transition.TRANSITION_ACTIVATE,
    Transition.TRANSITION_DEACTIVATE, Transition.TRANSITION_UNCONFIGURED_SHUTDOWN,
    Transition.TRANSITION_INACTIVE_SHUTDOWN, Transition.TRANSITION_ACTIVE_SHUTDOWN,
}


def descriptor_for(spec: ParamSpec) -> ParameterDescriptor:
    """A ROS parameter descriptor carrying the spec's description and allowed values.

    Typing is dynamic and ranges live in ``additional_constraints`` on purpose: rclpy would raise while the
    node is constructed for a wrong value in a params file, and the contract here is that ``configure``
    fails with a message naming the key instead.
    """
    text = f"{spec.description} Allowed: {spec.allowed_text()}."
    return ParameterDescriptor(description=text, read_only=spec.read_only,
                               additional_constraints=spec.allowed_text(), dynamic_typing=True)


def _ros_type(spec: ParamSpec) -> Parameter.Type:
    if spec.value_type is list:
        return {str: Parameter.Type.STRING_ARRAY, int: Parameter.Type.INTEGER_ARRAY,
                float: Parameter.Type.DOUBLE_ARRAY, bool: Parameter.Type.BOOL_ARRAY}[spec.list_of or str]
    return {bool: Parameter.Type.BOOL, int: Parameter.Type.INTEGER, float: Parameter.Type.DOUBLE,
            str: Parameter.Type.STRING}[spec.value_type]


def declare_typed(node, spec: ParamSpec) -> None:
    """Declare one parameter of a table on any rclpy node."""
    default = list(spec.default) if spec.value_type is list else spec.default
    declared = node.declare_parameter(spec.name, default, descriptor_for(spec))
    if spec.value_type is list and declared.value in (None, []) and declared.type_ != _ros_type(spec):
        # an empty list has no element type (a params file's [] even arrives unset): type it
        node.set_parameters([Parameter(spec.name, _ros_type(spec), [])])


#: rclpy keeps the node's entities in these attributes; a subclass that assigns one silently
#: disconnects its services or timers from the executor
_RCLPY_ENTITY_LISTS = frozenset({"_publishers", "_subscriptions", "_clients", "_services", "_timers",
                                 "_guards", "_waitables"})


class _VerboseSubscriptions:
    """Verbose mode's traffic log for subscriptions: what arrives is logged, throttled per topic, when
    ``self.verbose`` is set before the subscription is made."""

    verbose = False

    def create_subscription(self, msg_type, topic, callback, qos_profile, **kwargs):
        """rclpy's, with what arrives logged (throttled per topic) in verbose mode."""
        if self.verbose:
            callback = self._traffic().wrap_callback(self.resolve_topic_name(topic), callback)
        return super().create_subscription(msg_type, topic, callback, qos_profile, **kwargs)

    def _traffic(self) -> TrafficLog:
        if getattr(self, "_traffic_log", None) is None:
            self._traffic_log = TrafficLog(lambda text: self.get_logger().info(text))
        return self._traffic_log


class DecLifecycleNode(_VerboseSubscriptions, LifecycleNode):
    """Lifecycle node with a typed parameter table, verbose mode and guarded transitions."""

    #: the node's parameters; ``verbose_mode`` is added automatically
    PARAMETERS: Sequence[ParamSpec] = ()

    def __init__(self, node_name: str, **kwargs: Any):
        kwargs.setdefault("allow_undeclared_parameters", False)
        super().__init__(node_name, **kwargs)
        self.param_specs = {s.name: s for s in with_common(self.PARAMETERS)}
        for spec in self.param_specs.values():
            declare_typed(self, spec)
        self.params: dict[str, Any] = {}
        self.verbose = False
        self.interfaces: Optional[NodeInterfaces] = None
        self._configured = False
        self._guard_change_state()
        self.add_on_set_parameters_callback(self._check_parameter_update)
        self._dec_initialised = True

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _RCLPY_ENTITY_LISTS and getattr(self, "_dec_initialised", False):
            raise AttributeError(f"'{name}' is rclpy's own list of this node's entities; "
                                 f"use another attribute name")
        super().__setattr__(name, value)

    # ------------------------------------------------------------------ parameters
    def _check_parameter_update(self, params: list[Parameter]) -> SetParametersResult:
        for param in params:
            spec = self.param_specs.get(param.name)
            if spec is None:
                continue
            try:
                spec.validate(param.value)
            except ParameterError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def read_parameters(self) -> dict[str, Any]:
        """Current values of every declared parameter, validated; raises ParameterError naming keys."""
        values = {}
        for name in self.param_specs:
            values[name] = self.get_parameter(name).value
        return validate_all(self.param_specs.values(), values)

    def interface(self, logical: str, compressed: bool = False) -> str:
        """The ROS name of a registry entry for this node (relative names follow its namespace)."""
        if self.interfaces is None:
            raise RuntimeError("interface() is available from configure on")
        return self.interfaces.name(logical, compressed)

    # ------------------------------------------------------------------ verbose mode's traffic log
    def create_lifecycle_publisher(self, *args, **kwargs):
        """rclpy's, with what is published logged (throttled per topic) in verbose mode."""
        publisher = super().create_lifecycle_publisher(*args, **kwargs)
        return self._traffic().wrap_publisher(publisher) if self.verbose else publisher

    def interface_qos(self, logical: str):
        """The QoS profile the registry gives a topic."""
        if self.interfaces is None:
            raise RuntimeError("interface_qos() is available from configure on")
        return self.interfaces.qos(logical)

    def debug(self, message: str) -> None:
        """Log at info level in verbose mode, else at debug level."""
        log_at(self.get_logger(), "info" if self.verbose else "debug", message)

    # ------------------------------------------------------------------ hooks for subclasses
    def acquire(self, params: dict[str, Any]) -> None:
        """Create the node's resources (on_configure)."""

    def start(self) -> None:
        """Begin work (on_activate)."""

    def stop(self) -> None:
        """Stop work (on_deactivate)."""

    def release(self) -> None:
        """Destroy the resources made by ``acquire`` (on_cleanup, on_shutdown)."""

    # ------------------------------------------------------------------ transitions
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        """SUCCESS when parameters are valid and resources were made; FAILURE (resources freed) otherwise."""
        try:
            self.params = self.read_parameters()
            self.interfaces = NodeInterfaces.from_params(self.params)
        except (ParameterError, InterfaceError) as exc:
            self.get_logger().error(f"configure failed: {exc}")
            return TransitionCallbackReturn.FAILURE
        self.verbose = bool(self.params["verbose_mode"])
        if not self._run_hook("acquire", lambda: self.acquire(self.params)):
            self._run_hook("release", self.release)
            return TransitionCallbackReturn.FAILURE
        self._configured = True
        self.get_logger().info("configured")
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """SUCCESS when ``start`` ran; FAILURE leaves the node inactive."""
        ret = super().on_activate(state)
        if not self._run_hook("start", self.start):
            self._run_hook("stop", self.stop)
            super().on_deactivate(state)
            return TransitionCallbackReturn.FAILURE
        self.get_logger().info("activated")
        return ret

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Always SUCCESS: stopping must not leave the node half active."""
        self._run_hook("stop", self.stop)
        self.get_logger().info("deactivated")
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Always SUCCESS once resources are released."""
        self._run_hook("release", self.release)
        self._configured = False
        self.get_logger().info("cleaned up")
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Stop and release whatever is held, from any primary state."""
        if state.label == "active":
            self._run_hook("stop", self.stop)
        if self._configured:
            self._run_hook("release", self.release)
            self._configured = False
        self.get_logger().info("shut down")
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Release everything and go back to unconfigured."""
        self.get_logger().error(f"error during a transition from '{state.label}'; releasing resources")
        self._run_hook("stop", self.stop)
        if self._configured:
            self._run_hook("release", self.release)
            self._configured = False
        return TransitionCallbackReturn.SUCCESS

    def _run_hook(self, name: str, hook: Callable[[], None]) -> bool:
        try:
            hook()
            return True
        except Exception as exc:  # a hook error fails the transition, never the process
            self.get_logger().error(f"{name} failed: {type(exc).__name__}: {exc}")
            if self.verbose:
                self.get_logger().error(traceback.format_exc())
            return False

    # ------------------------------------------------------------------ rclpy 7.1.6 guard
    def _guard_change_state(self) -> None:
        """An invalid transition id in a change_state request kills rclpy 7.1.6 nodes (ros2/rclpy#1209):
        answer it with success=False instead."""
        service = getattr(self, "_service_change_state", None)
        if service is None:
            return
        original = service.callback

        def guarded(request, response):
            if not request.transition.label:
                available = {t[0] for t in self._state_machine.available_transitions}
                if request.transition.id not in available:
                    known = "known" if request.transition.id in _TRANSITION_IDS else "unknown"
                    self.get_logger().warning(
                        f"change_state refused: {known} transition id {request.transition.id} is not "
                        f"available from state '{self._state_machine.current_state[1]}'")
                    response.success = False
                    return response
            try:
                return original(request, response)
            except Exception as exc:
                self.get_logger().error(f"change_state failed: {exc}")
                response.success = False
                return response

        service.callback = guarded

    @property
    def state_label(self) -> str:
        """Label of the current primary or transition state (e.g. 'active')."""
        return self._state_machine.current_state[1]


class NodeInterfaces:
    """The registry as one node sees it: its overrides applied, camera topics for its camera_type."""

    def __init__(self, registry: InterfaceRegistry, camera_type: str = "pepper"):
        self.registry = registry
        self.camera_type = camera_type

    @classmethod
    def from_params(cls, params: dict[str, Any]) -> "NodeInterfaces":
        """From a node's common parameters (interfaces_file, interface_overrides) and its camera_type."""
        registry = InterfaceRegistry.load(params["interfaces_file"] or None)
        return cls(registry.with_overrides(params["interface_overrides"]), params.get("camera_type", "pepper"))

    def name(self, logical: str, compressed: bool = False) -> str:
        return self.registry.resolve(logical, self.camera_type, compressed)

    def qos(self, logical: str):
        entry = self.registry.get(logical)
        if entry.qos is None:
            raise InterfaceError(f"'{logical}' is a {entry.kind}, not a topic: it has no QoS profile")
        return qos_profile(entry.qos, entry.depth)


def declare_parameter_table(node, specs: Sequence[ParamSpec]) -> dict[str, Any]:
    """For plain (non-lifecycle) nodes: declare the table (plus the common parameters) and return the validated
    values; a bad value raises ParameterError naming the key, which stops the node at start-up."""
    table = with_common(specs)
    for spec in table:
        declare_typed(node, spec)
    return validate_all(table, {spec.name: node.get_parameter(spec.name).value for spec in table})


class DecNode(_VerboseSubscriptions, Node):
    """A plain (non-lifecycle) node: ``PARAMETERS`` (plus the common keys) declared and validated into
    ``self.params`` at start-up (a bad value stops the node with a fatal line naming the key), and in
    verbose mode what its subscriptions receive and its publishers send logged, throttled per topic."""

    PARAMETERS: Sequence[ParamSpec] = ()

    def __init__(self, node_name: str, **kwargs: Any):
        super().__init__(node_name, **kwargs)
        try:
            self.params = declare_parameter_table(self, self.PARAMETERS)
        except ParameterError as exc:
            self.get_logger().fatal(str(exc))
            raise
        self.verbose = bool(self.params["verbose_mode"])
        self.interfaces = NodeInterfaces.from_params(self.params)

    def create_publisher(self, *args, **kwargs):
        """rclpy's, with what is published logged (throttled per topic) in verbose mode."""
        publisher = super().create_publisher(*args, **kwargs)
        return self._traffic().wrap_publisher(publisher) if self.verbose else publisher


def spin_node(node_factory: Callable[[], LifecycleNode], args: Optional[list[str]] = None,
              threads: int = 0) -> Optional[LifecycleNode]:
    """main() body of every node: init, spin on a :class:`~dec_common.executor.DecExecutor` (a thread pool
    for blocking work, cheap subscriptions inline), shut down cleanly on Ctrl-C (or when the node shuts its
    context down itself); returns the node, destroyed."""
    import rclpy
    from rclpy.executors import ExternalShutdownException

    from .executor import DecExecutor

    rclpy.init(args=args)
    node = None
    try:
        node = node_factory()
        executor = DecExecutor(num_threads=threads or None)
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            _shutdown_lifecycle(node)
            node.destroy_node()
        if rclpy.ok():
            rclpy.try_shutdown()
    return node


def _shutdown_lifecycle(node: LifecycleNode) -> None:
    """Run the shutdown transition so resources are released even when the process is interrupted. After
    Ctrl-C the context is already shut down and rclpy refuses the transition: then the hooks run directly
    (so files are written, devices and sessions closed)."""
    if not isinstance(node, LifecycleNode):
        return
    try:
        label = node._state_machine.current_state[1]
    except Exception:
        label = "unknown"
    if label not in ("unconfigured", "inactive", "active"):
        return
    try:
        node.trigger_shutdown()
        return
    except Exception:
        pass
    if isinstance(node, DecLifecycleNode):
        if label == "active":
            node._run_hook("stop", node.stop)
        if node._configured:
            node._run_hook("release", node.release)
            node._configured = False
